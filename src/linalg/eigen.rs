//! Eigenvalues of real square matrices: the block-triangular structure, exact prescaling,
//! balancing, the real Schur form (with one retry), Newton refinement on Hyman's
//! characteristic function, and the snapping of eigenvalues indistinguishable from 0.

use nalgebra::{DMatrix, DVector, Dyn, FullPivLU};
use num_complex::Complex64;

use super::balance::{balance, power_of_two_below};
use super::blocks::diagonal_blocks;
use super::condition::well_conditioned;
use super::hyman::{self, is_unreduced_hessenberg};
use super::tolerance::{SCHUR_CONVERGENCE, rounding_bound};
use crate::error::{Error, Result};

/// Iteration budget of the real Schur iteration for an n×n matrix: LAPACK's `30 max(10, n)`.
pub(crate) fn schur_budget(n: usize) -> usize {
    30 * n.max(10)
}

/// One computed eigenvalue with what the snapping to 0 needs.
#[derive(Debug, Clone, Copy)]
struct Computed {
    value: Complex64,
    /// Error radius: 0 lies within it when `|value| <= radius`.
    radius: f64,
    /// Whether 0 is an eigenvalue of the value's diagonal block to working precision.
    block_singular: bool,
}

/// The largest absolute entry (never overflows, unlike a norm).
fn amax(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

/// Eigenvalues of the diagonal blocks of `m` (see [`eigenvalues_scaled`]), refined, with their
/// error radii; `None` if an iteration fails or a result is not finite.
fn computed(m: &DMatrix<f64>, scale: f64) -> Option<Vec<Computed>> {
    let n = m.nrows();
    let mut out = Vec::with_capacity(n);
    for block in diagonal_blocks(m) {
        if let [i] = block[..] {
            // a 1×1 block is an eigenvalue without rounding
            let v = m[(i, i)];
            out.push(Computed {
                value: Complex64::new(v, 0.0),
                radius: rounding_bound(n, scale),
                block_singular: v.abs() <= rounding_bound(n, scale),
            });
            continue;
        }
        out.extend(block_eigenvalues(
            m.select_rows(&block).select_columns(&block),
            scale,
        )?);
    }
    out.iter()
        .all(|c| c.value.re.is_finite() && c.value.im.is_finite())
        .then_some(out)
}

/// The eigenvalues of one irreducible diagonal block (k ≥ 2).
///
/// Balanced ([`balance`]: powers of two, exact), scaled by the power of two below its largest
/// entry (exact but for entries pushed below the normal range, negligible by then) and balanced
/// again, reduced to real Schur form (retried once after a fixed Householder reflection,
/// which breaks exact structures the unshifted iteration stalls on), and each eigenvalue
/// refined by Newton steps on Hyman's characteristic function of the balanced block when that
/// is Hessenberg (a companion form, its transpose), else of its orthogonal Hessenberg form.
fn block_eigenvalues(b: DMatrix<f64>, scale: f64) -> Option<Vec<Computed>> {
    let k = b.nrows();
    let big = amax(&b);
    if !big.is_finite() || big == 0.0 {
        return (big == 0.0).then(|| {
            vec![
                Computed {
                    value: Complex64::new(0.0, 0.0),
                    radius: 0.0,
                    block_singular: true,
                };
                k
            ]
        });
    }
    // balanced first (its sums of absolute values cannot overflow for finite entries below
    // f64::MAX / k, and an index whose sums would is left alone), then scaled: scaling first
    // pushed tiny entries below the subnormal range (5e-324 / 2^997 = 0) next to huge ones
    // (1e300), losing their product — every eigenvalue of such a block became 0
    let mut bs = b;
    balance(&mut bs);
    let sigma = power_of_two_below(amax(&bs));
    bs /= sigma;
    balance(&mut bs);
    let schur =
        |x: DMatrix<f64>| nalgebra::linalg::Schur::try_new(x, SCHUR_CONVERGENCE, schur_budget(k));
    let eig: Vec<Complex64> = match schur(bs.clone()) {
        Some(t) => t.complex_eigenvalues().iter().copied().collect(),
        None => {
            // H = I − 2 v vᵀ / (vᵀ v), v = (1, 2, …, k): orthogonal and symmetric
            let v = DVector::from_fn(k, |i, _| (i + 1) as f64);
            let h = DMatrix::identity(k, k) - &v * v.transpose() * (2.0 / v.norm_squared());
            schur(&h * &bs * &h)?
                .complex_eigenvalues()
                .iter()
                .copied()
                .collect()
        }
    };
    // the Hessenberg matrix the refinement evaluates, and whether it came from an orthogonal
    // reduction (rounding error of the reduction: `16 k ε ‖B‖`)
    let (hess, reduced) = if is_unreduced_hessenberg(&bs) {
        (Some(bs.clone()), false)
    } else if is_unreduced_hessenberg(&bs.transpose()) {
        (Some(bs.transpose()), false)
    } else {
        let h = nalgebra::linalg::Hessenberg::new(bs.clone()).h();
        (is_unreduced_hessenberg(&h).then_some(h), true)
    };
    let normwise = rounding_bound(k, bs.norm());
    let floor = rounding_bound(k, scale / sigma);
    let extra = if reduced || hess.is_none() {
        normwise.max(floor)
    } else {
        floor
    };
    let block_singular = match &hess {
        Some(h) => {
            let v0 = hyman::evaluate(h, Complex64::new(0.0, 0.0));
            v0.f.norm() <= v0.bound + extra * v0.df.norm()
        }
        None => !well_conditioned(&FullPivLU::<f64, Dyn, Dyn>::new(bs.clone())),
    };
    let mut out = Vec::with_capacity(k);
    for (i, &mu) in eig.iter().enumerate() {
        let (value, radius) = match &hess {
            Some(h) => {
                // refine the upper one of a pair and conjugate: exactly conjugate results
                let lower = mu.im < 0.0;
                let start = if lower { mu.conj() } else { mu };
                let others: Vec<Complex64> = eig
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, &o)| if lower { o.conj() } else { o })
                    .collect();
                let (r, v) = hyman::refine(h, start, &others);
                (if lower { r.conj() } else { r }, v.radius().max(extra))
            }
            None => (mu, extra),
        };
        out.push(Computed {
            value: value * sigma,
            radius: radius * sigma,
            block_singular,
        });
    }
    Some(out)
}

/// Eigenvalues of a real square matrix with finite entries, unsorted and not snapped: the
/// eigenvalues of its diagonal blocks (see [`eigenvalues_scaled`]). `None` if the Schur
/// iteration fails or a result is not finite.
pub(crate) fn schur_eigenvalues(m: DMatrix<f64>) -> Option<Vec<Complex64>> {
    Some(computed(&m, 0.0)?.iter().map(|c| c.value).collect())
}

/// Eigenvalues of a real square matrix, sorted by real part, then imaginary part, those
/// indistinguishable from 0 snapped to 0 (see [`eigenvalues_scaled`]).
///
/// # Errors
/// [`Error::NotConverged`] if the Schur iteration fails or gives a non-finite result.
pub(crate) fn eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex64>> {
    eigenvalues_scaled(m, 0.0)
}

/// Eigenvalues of a real square matrix (finite entries), sorted by real part, then imaginary
/// part.
///
/// 1. **Structure.** The matrix is split into the diagonal blocks of its block-triangular form
///    (the strongly connected components of its non-zero pattern); a 1×1 block is an
///    eigenvalue exactly (integrators of companion forms and of the chapter's models, a
///    triangular matrix), and each larger block is solved at its own scale.
/// 2. **Each block** is scaled by a power of two to entries of about 1, balanced, and reduced
///    to real Schur form; each eigenvalue is then refined by Newton steps on Hyman's
///    characteristic function of the balanced block (Hessenberg already for companion forms).
///    On a companion form this is Newton on the polynomial: the small poles of a stiff
///    realisation come out to their own relative accuracy, not to `ε ‖A‖`.
/// 3. **Snapping.** An eigenvalue is returned as exactly 0 only when 0 is an eigenvalue of its
///    block to working precision (the block's characteristic function at 0 is within its
///    rounding-error bound) *and* the eigenvalue is within its own error radius of 0 (the
///    rounding bound of the characteristic function over its derivative; for blocks not in
///    Hessenberg form at least the reduction's `16 k ε ‖B‖`; and at least `16 n ε scale` — the
///    caller's bound for a matrix computed with that much error). A pole at −1e-20 of a
///    companion form stays −1e-20; an integrator blurred to 1e-17 by a similarity becomes 0.
///
/// # Errors
/// [`Error::NotConverged`] if the Schur iteration fails or gives a non-finite result.
pub(crate) fn eigenvalues_scaled(m: &DMatrix<f64>, scale: f64) -> Result<Vec<Complex64>> {
    let n = m.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    let fail = || Error::NotConverged {
        what: "eigenvalues (real Schur iteration)".into(),
        iterations: schur_budget(n),
        residual: f64::NAN,
    };
    let scale = if scale.is_finite() { scale } else { 0.0 };
    let mut out: Vec<Complex64> = computed(m, scale)
        .ok_or_else(fail)?
        .iter()
        .map(|c| {
            if c.block_singular && c.value.norm() <= c.radius {
                Complex64::new(0.0, 0.0)
            } else {
                c.value
            }
        })
        .collect();
    out.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    /// The companion matrix of the monic polynomial with the given real roots.
    fn companion(roots: &[f64]) -> DMatrix<f64> {
        let mut c = vec![1.0];
        for r in roots {
            let mut next = vec![0.0; c.len() + 1];
            for (i, v) in c.iter().enumerate() {
                next[i] += v;
                next[i + 1] -= r * v;
            }
            c = next;
        }
        let n = roots.len();
        let mut m = DMatrix::zeros(n, n);
        for j in 0..n {
            m[(0, j)] = -c[j + 1];
        }
        for i in 1..n {
            m[(i, i - 1)] = 1.0;
        }
        m
    }

    #[test]
    fn stiff_companion_keeps_its_slow_pole() {
        // 1 / ((s + 1e8)(s + 1e6)(s + 1)): the old snapping made −1 a 0
        let e = eigenvalues(&companion(&[-1e8, -1e6, -1.0])).unwrap();
        for (got, want) in e.iter().zip([-1e8, -1e6, -1.0]) {
            assert!(((got.re - want) / want).abs() < 1e-14, "{got} vs {want}");
            assert_eq!(got.im, 0.0);
        }
    }

    #[test]
    fn poles_over_sixteen_decades() {
        let want = [-1e8, -1e4, -1.0, -1e-4, -1e-8];
        let e = eigenvalues(&companion(&want)).unwrap();
        for (got, want) in e.iter().zip(want) {
            assert!(((got.re - want) / want).abs() < 1e-10, "{got} vs {want}");
        }
    }

    #[test]
    fn tiny_poles_are_not_zeros_but_blurred_integrators_are() {
        let e = eigenvalues(&companion(&[-1.0, -1e-20])).unwrap();
        assert!((e[1].re + 1e-20).abs() < 1e-34, "{e:?}");
        // T diag(0, −1) T⁻¹ with T = [[1, 1], [0.1, 1]]: the zero is blurred by rounding
        let t = dmatrix![1.0, 1.0; 0.1, 1.0];
        let ti = t.clone().try_inverse().unwrap();
        let a = &t * dmatrix![0.0, 0.0; 0.0, -1.0] * &ti;
        let e = eigenvalues(&a).unwrap();
        assert_eq!(e[1], Complex64::new(0.0, 0.0), "{e:?}");
        assert!((e[0].re + 1.0).abs() < 1e-14);
    }

    #[test]
    fn huge_entries_do_not_make_every_pole_zero() {
        // entries around 1e200: the Frobenius norm overflows, the poles must not vanish
        let a = companion(&[-1e100, -2e100, -3e100]);
        assert!(!a.norm().is_finite());
        let e = eigenvalues(&a).unwrap();
        for (got, want) in e.iter().zip([-3e100, -2e100, -1e100]) {
            assert!(((got.re - want) / want).abs() < 1e-14, "{e:?}");
        }
    }

    #[test]
    fn structure_gives_exact_eigenvalues() {
        let a = dmatrix![-1.0, 2.0, 0.0; -3.0, -4.0, 0.0; 7.0, 1.0, -5.0];
        let e = eigenvalues(&a).unwrap();
        assert!(e.contains(&Complex64::new(-5.0, 0.0)));
        // a nilpotent shift (1/s³ realised): exact zeros, no Schur iteration
        let z = dmatrix![0.0, 0.0, 0.0; 1.0, 0.0, 0.0; 0.0, 1.0, 0.0];
        assert_eq!(eigenvalues(&z).unwrap(), vec![Complex64::new(0.0, 0.0); 3]);
        // complex pairs stay exact conjugates
        let c = companion(&[-1.0, -2.0]);
        let r = dmatrix![0.0, -5.0; 1.0, -2.0];
        let e = eigenvalues(&r).unwrap();
        assert_eq!(e[0], e[1].conj());
        assert!((e[1] - Complex64::new(-1.0, 2.0)).norm() < 1e-15, "{e:?}");
        assert_eq!(eigenvalues(&c).unwrap().len(), 2);
    }
}
