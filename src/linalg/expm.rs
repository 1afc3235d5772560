//! The matrix exponential `e^M` and the matrix logarithm `log M` of real square matrices — the
//! numerics behind sampling a model (`e^{A Ts}`, the block-triangular forms of the
//! zero- and first-order holds) and its inverse.
//!
//! **Exponential.** nalgebra's `exp` (the scaling-and-squaring Padé method of Al-Mohy &
//! Higham, "A new scaling and squaring algorithm for the matrix exponential", SIAM J. Matrix
//! Anal. Appl. 31, 2009 — the algorithm of scipy's `expm`, which nalgebra ports), applied to a
//! diagonally balanced similar matrix `T⁻¹ M T` (`T` a diagonal of powers of two, so the
//! similarity is exact): `e^M = T e^{T⁻¹ M T} T⁻¹`. Balancing lowers the norm the scaling
//! step sees and keeps the small entries of badly scaled models (the dc motor's `A` spans
//! 1e-1 … 1e4) relatively accurate. Measured against 40-digit references (mpmath) on the 72
//! zero-order holds of `tests/data/discrete.json`: within 4e-16 normwise relative (scipy's
//! `expm`, unbalanced: 2.3e-15).
//!
//! **Logarithm.** Inverse scaling and squaring (Kenney & Laub; Higham, *Functions of
//! Matrices*, SIAM 2008, §11.5) on the balanced similar matrix: square roots `M ← M^{1/2}`
//! by the product form of the Denman–Beavers iteration with determinant scaling (ibid.
//! (6.29)) until `‖M − I‖₁ ≤ 1/4`,
//! then the `[8/8]` Padé approximant of `log(I + X)` as the 8-point Gauss–Legendre rule of
//! `log(I + X) = ∫₀¹ X (I + t X)⁻¹ dt` (ibid. (11.18); its error at `‖X‖ = 1/4` is below the
//! unit roundoff, Table 11.1: θ₈ = 0.34), times `2^k` for `k` square roots. The caller makes
//! sure no eigenvalue lies on the closed negative real axis (there is no real logarithm).

use nalgebra::DMatrix;

use super::balance::balanced_similarity;
use super::condition::invert_checked;
use super::tolerance::{LOG_SERIES_RADIUS, SQRT_CONVERGED};

/// Largest 1-norm of the (balanced) matrix handed to nalgebra's `exp` (2⁴⁰ ≈ 1e12): its norm
/// estimates of powers up to the 10th stay far from overflow (1e120); beyond, the matrix is
/// scaled down by a power of two first and the result squared back. Below it — every model
/// sampled in the tests, the dc motor's `A Ts` reaches 1e4 — nalgebra's choice of scaling is
/// kept unchanged.
const EXPM_PRESCALE: f64 = 1099511627776.0;

/// Largest number of square roots the logarithm takes (`‖M − I‖` halves at least each time
/// once it is below 1; 64 would take any finite matrix far below 1/4).
const MAX_SQUARE_ROOTS: usize = 64;

/// Largest number of Denman–Beavers iterations for one square root (quadratic convergence
/// takes a handful once scaled).
const MAX_SQRT_ITERATIONS: usize = 100;

/// `e^M` of a square matrix with finite entries; `None` if the result is not finite (an
/// overflow: `M` too large).
pub(crate) fn expm(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = m.nrows();
    if n == 0 {
        return Some(DMatrix::zeros(0, 0));
    }
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    let (bal, t) = balanced_similarity(m);
    // nalgebra's norm estimates take powers of M unscaled: beyond about 1e30 they overflow
    // and its number of squarings saturates (a run with A h ~ 1e300 never ended). Larger
    // matrices are halved here first, e^M = (e^{M / 2^j})^{2^j}, and squared back below.
    let norm = one_norm(&bal);
    let j = if norm > EXPM_PRESCALE {
        (norm / EXPM_PRESCALE).log2().ceil() as i32
    } else {
        0
    };
    let mut e = (bal * 2f64.powi(-j)).exp();
    for _ in 0..j {
        e = &e * &e;
        if !e.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    // e^M = T e^{T⁻¹ M T} T⁻¹: row i times t_i, column j divided by t_j (exact)
    for i in 0..n {
        for j in 0..n {
            e[(i, j)] *= t[i] / t[j];
        }
    }
    e.iter().all(|v| v.is_finite()).then_some(e)
}

/// The principal logarithm of a square matrix with finite entries and no eigenvalue on the
/// closed negative real axis; `None` if an inverse needed on the way is singular to working
/// precision or the iteration does not converge.
pub(crate) fn logm(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = m.nrows();
    if n == 0 {
        return Some(DMatrix::zeros(0, 0));
    }
    let eye = DMatrix::<f64>::identity(n, n);
    // log M = T log(T⁻¹ M T) T⁻¹ for the power-of-two balancing T (exact similarity)
    let (mut x, t) = balanced_similarity(m);
    let mut k = 0;
    while one_norm(&(&x - &eye)) > LOG_SERIES_RADIUS {
        if k == MAX_SQUARE_ROOTS {
            return None;
        }
        x = sqrtm(&x)?;
        k += 1;
    }
    let e = &x - &eye;
    // 8-point Gauss–Legendre on [0, 1]: nodes (1 + ξ_j) / 2, weights w_j / 2
    let mut log = DMatrix::<f64>::zeros(n, n);
    for (xi, w) in GAUSS_LEGENDRE_8 {
        let t = 0.5 * (1.0 + xi);
        let lhs = &eye + &e * t;
        let z = lhs.lu().solve(&e)?;
        log += z * (0.5 * w);
    }
    let mut scaled = log * 2f64.powi(k as i32);
    for i in 0..n {
        for j in 0..n {
            scaled[(i, j)] *= t[i] / t[j];
        }
    }
    scaled.iter().all(|v| v.is_finite()).then_some(scaled)
}

/// `max_j Σ_i |m_ij|`.
fn one_norm(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The principal square root by the product form of the Denman–Beavers iteration
/// (`M₀ = Y₀ = A`, `M_{k+1} = (I + (μ² M_k + μ⁻² M_k⁻¹) / 2) / 2`,
/// `Y_{k+1} = μ Y_k (I + μ⁻² M_k⁻¹) / 2`, `μ = |det M_k|^{−1/(2n)}` while far from
/// convergence, then 1): `Y_k → A^{1/2}`, `M_k → I`.
fn sqrtm(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    let mut m = a.clone();
    let mut y = a.clone();
    let mut last = false;
    for _ in 0..MAX_SQRT_ITERATIONS {
        let dist = one_norm(&(&m - &eye));
        if last || dist == 0.0 {
            return Some(y);
        }
        // quadratic convergence: one more step from here reaches rounding level
        last = dist <= SQRT_CONVERGED;
        let minv = invert_checked(m.clone())?;
        let mu = if dist > 1e-2 {
            let det = m.determinant().abs();
            let mu = det.powf(-1.0 / (2.0 * n as f64));
            if mu.is_finite() && mu > 0.0 { mu } else { 1.0 }
        } else {
            1.0
        };
        let (mu2, imu2) = (mu * mu, 1.0 / (mu * mu));
        y = (&y * (&eye + &minv * imu2)) * (0.5 * mu);
        m = (&eye + (&m * mu2 + &minv * imu2) * 0.5) * 0.5;
        if !y.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// Nodes ξ_j on [−1, 1] and weights of the 8-point Gauss–Legendre rule (Abramowitz & Stegun,
/// Table 25.4).
const GAUSS_LEGENDRE_8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> bool {
        (a - b).norm() <= tol * b.norm().max(1.0)
    }

    #[test]
    fn exponential_of_a_rotation_and_a_jordan_block() {
        // e^{[[0, w], [-w, 0]]} = [[cos w, sin w], [-sin w, cos w]]
        let w: f64 = 2.5;
        let e = expm(&dmatrix![0.0, w; -w, 0.0]).unwrap();
        let want = dmatrix![w.cos(), w.sin(); -w.sin(), w.cos()];
        assert!(close(&e, &want, 1e-15), "{e}");
        // e^{[[a, 1], [0, a]]} = e^a [[1, 1], [0, 1]]
        let a: f64 = -3.0;
        let e = expm(&dmatrix![a, 1.0; 0.0, a]).unwrap();
        assert!(close(&e, &(dmatrix![1.0, 1.0; 0.0, 1.0] * a.exp()), 1e-15));
        assert!(expm(&dmatrix![1e300, 0.0; 0.0, 1.0]).is_none());
    }

    #[test]
    fn logarithm_inverts_the_exponential() {
        // a defective matrix (the sampled double integrator), a rotation, a stiff pair
        for m in [
            dmatrix![0.0, 1.0; 0.0, 0.0],
            dmatrix![0.0, 2.5; -2.5, 0.0],
            dmatrix![-10.0, 3.0; 0.5, -0.01],
        ] {
            let back = logm(&expm(&m).unwrap()).unwrap();
            assert!(close(&back, &m, 1e-13), "{m} -> {back}");
        }
        // the square root on the way: sqrt(diag(4, 9)) = diag(2, 3)
        let r = sqrtm(&dmatrix![4.0, 0.0; 0.0, 9.0]).unwrap();
        assert!(close(&r, &dmatrix![2.0, 0.0; 0.0, 3.0], 1e-15));
    }
}
