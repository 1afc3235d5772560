//! Hyman's method: the characteristic function `f(μ) = ± det(H − μ I) / Π h_{k+1,k}` of an
//! unreduced upper Hessenberg matrix `H` by back substitution, with its derivative and a
//! running rounding-error bound, and the Newton refinement of eigenvalues on it.
//!
//! Back substitution on the rows 2 … n of `(H − μ I) x = 0` with `x_n = 1` leaves the first
//! row's residual `f(μ) = Σ_j (H − μ I)_{1j} x_j`, zero exactly at the eigenvalues (Wilkinson,
//! *The Algebraic Eigenvalue Problem*, §7.11: a remarkably stable evaluation). On a companion
//! matrix it is the evaluation of the polynomial itself, so a Newton step on `f` refines an
//! eigenvalue to the accuracy its coefficients allow — the small poles of a stiff realisation
//! to full relative accuracy, where the Schur form alone gives them to `ε ‖A‖` absolute.
//!
//! The running bound repeats the recursion on absolute values (`x̄`), so
//! `|f̂(μ) − f(μ)| ≤ c n ε f̄(μ)` (as Horner's rule's bound: Higham, *Accuracy and Stability of
//! Numerical Algorithms*, §5.1); the values are rescaled by powers of two as they grow, so
//! nothing overflows.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::tolerance::{REFINE_ISOLATION, REFINE_NOISE, rounding_bound};
use super::wide::cdiv;

/// Newton steps refining an eigenvalue: one or two take a backward-stable Schur eigenvalue to
/// the accuracy of the characteristic function; a third is a margin.
const REFINE_STEPS: usize = 3;

/// Values beyond `2^RESCALE_EXP` are scaled down by that power of two (exactly); the matrices
/// refined here are prescaled to entries of about 1, so products of an entry and a value stay
/// far from overflow.
const RESCALE_EXP: i32 = 500;

/// `f(μ)`, `f'(μ)` and the rounding bound of `f(μ)`, all scaled by `2^-exp`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Value {
    pub f: Complex64,
    pub df: Complex64,
    pub bound: f64,
    pub exp: i32,
}

impl Value {
    /// `log2 |f(μ)|` (−∞ at an exact zero).
    fn log2_abs(&self) -> f64 {
        self.f.norm().log2() + self.exp as f64
    }
    /// First-order error radius `bound / |f'|` of a zero of `f` at μ (∞ where `f' = 0`).
    pub fn radius(&self) -> f64 {
        let d = self.df.norm();
        if d == 0.0 || !d.is_finite() {
            f64::INFINITY
        } else {
            self.bound / d
        }
    }
}

/// True if `h` is upper Hessenberg (zeros below the subdiagonal) with a non-zero subdiagonal.
pub(crate) fn is_unreduced_hessenberg(h: &DMatrix<f64>) -> bool {
    let n = h.nrows();
    (1..n).all(|i| h[(i, i - 1)] != 0.0) && (2..n).all(|i| (0..i - 1).all(|j| h[(i, j)] == 0.0))
}

/// Hyman's `f(μ)`, `f'(μ)` and rounding bound for an unreduced upper Hessenberg `h` (n ≥ 1).
pub(crate) fn evaluate(h: &DMatrix<f64>, mu: Complex64) -> Value {
    let n = h.nrows();
    let zero = Complex64::new(0.0, 0.0);
    let mut x = vec![zero; n];
    let mut dx = vec![zero; n];
    let mut xa = vec![0.0f64; n];
    x[n - 1] = Complex64::new(1.0, 0.0);
    xa[n - 1] = 1.0;
    let mut exp = 0;
    let entry = |i: usize, j: usize| {
        let v = Complex64::new(h[(i, j)], 0.0);
        if i == j { v - mu } else { v }
    };
    let row = |k: usize, x: &[Complex64], dx: &[Complex64], xa: &[f64]| {
        let (mut s, mut ds, mut sa) = (zero, zero, 0.0);
        for j in k..n {
            let e = entry(k, j);
            s += e * x[j];
            ds += e * dx[j];
            sa += e.norm() * xa[j];
        }
        (s, ds - x[k], sa)
    };
    for k in (1..n).rev() {
        let (s, ds, sa) = row(k, &x, &dx, &xa);
        let sub = h[(k, k - 1)];
        x[k - 1] = -s / sub;
        dx[k - 1] = -ds / sub;
        xa[k - 1] = sa / sub.abs();
        let big = xa[k - 1].max(dx[k - 1].norm());
        if big > 2f64.powi(RESCALE_EXP) || !big.is_finite() {
            let down = 2f64.powi(-RESCALE_EXP);
            for j in k - 1..n {
                x[j] *= down;
                dx[j] *= down;
                xa[j] *= down;
            }
            exp += RESCALE_EXP;
        }
    }
    let (f, df, fa) = row(0, &x, &dx, &xa);
    Value {
        f,
        df,
        bound: rounding_bound(2 * n + 2, fa),
        exp,
    }
}

/// `mu` refined by up to [`REFINE_STEPS`] Newton steps on Hyman's `f`, each kept only if it
/// reduces `|f|` and moves `mu` by less than half its distance to the nearest of `others`
/// (so that it cannot jump to another eigenvalue); with the final value of `f` there. A
/// value whose first step is not below [`REFINE_ISOLATION`] of that distance is a member of a
/// cluster (a multiple eigenvalue split by rounding) and is returned unrefined; so is a value
/// that the steps moved by less than its error radius at the end (`bound / |f'|`) when that
/// radius is above [`REFINE_NOISE`] of its magnitude.
pub(crate) fn refine(h: &DMatrix<f64>, mu: Complex64, others: &[Complex64]) -> (Complex64, Value) {
    let gap = others
        .iter()
        .map(|o| (o - mu).norm())
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let (mu0, v0) = (mu, evaluate(h, mu));
    let (mut mu, mut v) = (mu0, v0);
    let mut first = true;
    for _ in 0..REFINE_STEPS {
        if v.f.norm() == 0.0 || v.df.norm() == 0.0 {
            break;
        }
        let step = cdiv(v.f, v.df);
        let moved = (mu - step - mu).norm();
        if !(step.re.is_finite() && step.im.is_finite()) || moved >= 0.5 * gap {
            break;
        }
        if first && moved >= REFINE_ISOLATION * gap {
            break;
        }
        first = false;
        let cand = mu - step;
        let vc = evaluate(h, cand);
        if vc.log2_abs() < v.log2_abs() {
            mu = cand;
            v = vc;
        } else {
            break;
        }
        if step.norm() <= f64::EPSILON * mu.norm() {
            break;
        }
    }
    if (mu - mu0).norm() <= v.radius() && v.radius() > REFINE_NOISE * mu0.norm() {
        // moved within its own (large) error radius: noise, not a correction, and it would
        // break the backward stability of the set of Schur eigenvalues (a cluster of roots of
        // a badly conditioned characteristic polynomial)
        return (mu0, v0);
    }
    (mu, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn companion_matrix_evaluates_its_polynomial() {
        // s³ + 6 s² + 11 s + 6 = (s + 1)(s + 2)(s + 3)
        let h = dmatrix![-6.0, -11.0, -6.0; 1.0, 0.0, 0.0; 0.0, 1.0, 0.0];
        assert!(is_unreduced_hessenberg(&h));
        for s in [0.0, 1.0, -1.0, 2.5] {
            let v = evaluate(&h, Complex64::new(s, 0.0));
            let p = s * s * s + 6.0 * s * s + 11.0 * s + 6.0;
            let dp = 3.0 * s * s + 12.0 * s + 11.0;
            assert!(
                (v.f.re.abs() - p.abs()).abs() < 1e-12,
                "{s}: {:?} vs {p}",
                v.f
            );
            assert!(
                (v.df.re.abs() - dp.abs()).abs() < 1e-12,
                "{s}: {:?} vs {dp}",
                v.df
            );
        }
        let (mu, v) = refine(&h, Complex64::new(-2.01, 0.0), &[Complex64::new(-1.0, 0.0)]);
        assert!((mu.re + 2.0).abs() < 1e-15, "{mu}");
        assert!(v.radius() < 1e-11, "{}", v.radius());
    }

    #[test]
    fn no_overflow_with_a_tiny_subdiagonal() {
        // x_0 = 1 / 1e-200 is scaled down as it is computed
        let h = dmatrix![-1.0, -1.0; 1e-200, 0.0];
        let v = evaluate(&h, Complex64::new(1.0, 0.0));
        assert!(v.f.re.is_finite() && v.exp > 0, "{v:?}");
        // x_1 = 1, x_0 = 1 / 1e-200, f(1) = (−1 − 1) x_0 − x_1
        let want = -2e200 - 1.0;
        let got = v.f.re * 2f64.powi(v.exp);
        assert!((got - want).abs() < 1e-14 * want.abs(), "{got} vs {want}");
    }
}
