//! Scaling by powers of two: the exact prescaling of a matrix to entries of about 1, and the
//! diagonal (Parlett–Reinsch) balancing of a square matrix, both without rounding error (but
//! for entries pushed below the normal range).

use nalgebra::{DMatrix, DVector};

/// The power of two `2^⌊log2 x⌋` (clamped to the normal range `2^-1022 … 2^1023`): dividing by
/// it brings `x` into `[1, 2)` exactly.
pub(crate) fn power_of_two_below(x: f64) -> f64 {
    2f64.powi((x.log2().floor() as i32).clamp(-1022, 1023))
}

/// The Frobenius (2-) norm of a matrix or vector's entries computed without overflow or
/// underflow (scaled by a power of two near the largest entry first): finite for finite
/// entries.
pub(crate) fn frobenius(values: &[f64]) -> f64 {
    let big = values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if big == 0.0 || !big.is_finite() {
        return big;
    }
    let sigma = power_of_two_below(big);
    values
        .iter()
        .map(|v| (v / sigma).powi(2))
        .sum::<f64>()
        .sqrt()
        * sigma
}

/// Sweeps of [`balance`] at most. Each accepted scaling lowers the sum of the off-diagonal row
/// and column norms by at least 5 %, so the iteration ends by itself; the cap only bounds the
/// work on pathological matrices.
const MAX_BALANCING_SWEEPS: usize = 200;

/// Balances `a` in place by a diagonal similarity `T⁻¹ A T`, `T = diag(t)` with powers of two
/// `t`, and returns `t` (Parlett & Reinsch, *Numer. Math.* 13, 1969, with LAPACK `gebal`'s
/// off-diagonal 1-norms).
///
/// For each index in turn, the off-diagonal norms `c` of its column and `r` of its row are
/// equalised by the power of two `f ≈ √(r / c)` (taken from the exponents, so a ratio of
/// `1e600` costs one step, and no norm is squared: nalgebra's `balance_parlett_reinsch`
/// squares them, and a column of `1e-301` then counts as zero), kept when it lowers `c + r` by
/// at least 5 %; sweeps repeat until none is kept.
pub(crate) fn balance(a: &mut DMatrix<f64>) -> DVector<f64> {
    let n = a.nrows();
    let mut t = DVector::from_element(n, 1.0);
    for _ in 0..MAX_BALANCING_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0f64, 0.0f64);
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let k = (0.5 * (r.log2() - c.log2())).round() as i32;
            if k == 0 {
                continue;
            }
            let k = k.clamp(-1000, 1000);
            let f = 2f64.powi(k);
            if c * f + r / f < 0.95 * (c + r) {
                changed = true;
                t[i] *= f;
                a.column_mut(i).scale_mut(f);
                a.row_mut(i).unscale_mut(f);
            }
        }
        if !changed {
            break;
        }
    }
    t
}

/// The similar matrix `T⁻¹ A T` with `T = diag(t)` the power-of-two balancing of `A`
/// ([`balance`]), and `t`.
///
/// Balanced as it is (the sums of absolute values cannot overflow for entries below
/// `f64::MAX / n`); when an entry is larger, balanced once more after dividing by the power of
/// two just below its largest entry (exact) and multiplying back. An empty matrix is returned
/// as it is, with `t` empty.
pub(crate) fn balanced_similarity(a: &DMatrix<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let n = a.nrows();
    let mut a = a.clone();
    let mut t = DVector::from_element(n, 1.0);
    if n == 0 {
        return (a, t);
    }
    // unscaled first: dividing by the largest entry first pushed tiny entries next to huge
    // ones below the subnormal range (5e-324 / 2^997 = 0), losing their product
    t = balance(&mut a);
    let amax = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if amax > f64::MAX / (n as f64) {
        // sums of absolute values may have overflowed: again on the prescaled matrix
        let sigma = power_of_two_below(amax);
        a /= sigma;
        t.component_mul_assign(&balance(&mut a));
        a *= sigma;
    }
    (a, t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn balancing_is_an_exact_similarity() {
        let a = dmatrix![1.0, 1e6; 1e-6, 2.0];
        let (b, t) = balanced_similarity(&a);
        for i in 0..2 {
            for j in 0..2 {
                // T⁻¹ A T entrywise, exact: t are powers of two
                assert_eq!(b[(i, j)], a[(i, j)] * t[j] / t[i]);
            }
            assert_eq!(t[i].log2().fract(), 0.0);
        }
        assert!(b.amax() < 1e3, "{b}");
        assert_eq!(power_of_two_below(3.0), 2.0);
        // a range nalgebra's balancing (squared norms) cannot see: 1e-301 squares to 0
        let mut c = dmatrix![-1e-200, -2e-100, -1.0; 2e-301, 0.0, 0.0; 0.0, 2e-301, 0.0];
        let before = c.clone();
        let t = balance(&mut c);
        assert!(c.amax() < 1e-50, "{c:e}");
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(c[(i, j)], before[(i, j)] * t[j] / t[i]);
            }
        }
        assert_eq!(power_of_two_below(f64::MAX), 2f64.powi(1023));
    }
}
