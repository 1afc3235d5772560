//! The eigenvalue-0 part of a square matrix split off by orthogonal similarities and a
//! decoupling Sylvester equation: `Qᵀ A Q = [[N, X], [0, M]]` with `N` (k×k) strictly upper
//! triangular — the k eigenvalues at 0 — and `M` the rest, then `Y` with `Y M − N Y = X`, so
//! that `S⁻¹ Qᵀ A Q S = diag(N, M)` for `S = [[I, Y], [0, I]]`.
//!
//! Each of the k stages takes the right singular vector of the smallest singular value of the
//! trailing block (a null vector when 0 is an eigenvalue of it) as the first vector of a
//! Householder reflection, which puts a zero column in front. `Y` comes from the fixed point
//! `Y = (X + N Y) M⁻¹`, exact after k steps since `N^k = 0`.

use nalgebra::{DMatrix, DVector};

use super::condition::invert_checked;

/// The split of [`zero_part`].
#[derive(Debug, Clone)]
pub(crate) struct ZeroPart {
    /// The orthogonal `Q`.
    pub q: DMatrix<f64>,
    /// `N`, k×k strictly upper triangular.
    pub n: DMatrix<f64>,
    /// `M⁻¹`, (n−k)×(n−k).
    pub m_inv: DMatrix<f64>,
    /// `Y`, k×(n−k).
    pub y: DMatrix<f64>,
}

/// The Householder reflection `H = I − 2 u uᵀ / uᵀu` whose first column is `±v` (`v` a unit
/// vector), `u = v + sign(v₀) e₀`.
fn reflection_onto(v: &DVector<f64>) -> DMatrix<f64> {
    let n = v.len();
    let mut u = v.clone();
    u[0] += if v[0] >= 0.0 { 1.0 } else { -1.0 };
    let uu = u.norm_squared();
    let mut h = DMatrix::identity(n, n);
    if uu > 0.0 {
        h -= &u * u.transpose() * (2.0 / uu);
    }
    h
}

/// Splits off `k ≥ 1` eigenvalues at 0 of `a` (n×n, k ≤ n); `None` if `M` is singular to
/// working precision (0 has more than k eigenvalues after all) or an SVD fails.
pub(crate) fn zero_part(a: &DMatrix<f64>, k: usize) -> Option<ZeroPart> {
    let n = a.nrows();
    let mut z = a.clone();
    let mut q = DMatrix::<f64>::identity(n, n);
    for stage in 0..k {
        let r = n - stage;
        let trailing = z.view((stage, stage), (r, r)).clone_owned();
        let svd = nalgebra::linalg::SVD::try_new(trailing, false, true, f64::EPSILON, 0)?;
        let v_t = svd.v_t?;
        let (imin, _) =
            svd.singular_values
                .iter()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |best, (i, &s)| if s < best.1 { (i, s) } else { best },
                );
        let v: DVector<f64> = v_t.row(imin).transpose();
        let h = reflection_onto(&v);
        let mut full = DMatrix::<f64>::identity(n, n);
        full.view_mut((stage, stage), (r, r)).copy_from(&h);
        z = full.transpose() * &z * &full;
        q *= &full;
        // the new leading column of the trailing block is M v ≈ 0: make it exactly 0
        for i in stage..n {
            z[(i, stage)] = 0.0;
        }
    }
    let nb = z.view((0, 0), (k, k)).clone_owned();
    let x = z.view((0, k), (k, n - k)).clone_owned();
    let m = z.view((k, k), (n - k, n - k)).clone_owned();
    let m_inv = invert_checked(m)?;
    let mut y = &x * &m_inv;
    for _ in 1..k {
        y = (&x + &nb * &y) * &m_inv;
    }
    Some(ZeroPart { q, n: nb, m_inv, y })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn splits_a_double_integrator_with_a_lag() {
        // x1' = x2, x2' = x3, x3' = −2 x3: two eigenvalues at 0, one at −2
        let a = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; 0.0, 0.0, -2.0];
        let z = zero_part(&a, 2).unwrap();
        let qtaq = z.q.transpose() * &a * &z.q;
        // N strictly upper triangular, the block below it zero, M = −2
        assert!(
            qtaq[(0, 0)].abs() < 1e-15 && qtaq[(1, 1)].abs() < 1e-15,
            "{qtaq}"
        );
        assert!(
            qtaq[(1, 0)].abs() < 1e-15 && qtaq[(2, 0)].abs() < 1e-15 && qtaq[(2, 1)].abs() < 1e-15
        );
        assert!((z.m_inv[(0, 0)] + 0.5).abs() < 1e-15);
        // Y M − N Y = X
        let x = qtaq.view((0, 2), (2, 1)).clone_owned();
        let m = qtaq.view((2, 2), (1, 1)).clone_owned();
        let res = &z.y * m - &z.n * &z.y - x;
        assert!(res.amax() < 1e-14, "{res}");
    }
}
