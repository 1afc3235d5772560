//! Linear-quadratic regulators and estimators: the optimal state-feedback gain (`lqr`,
//! `dlqr`) and the Kalman gain of the optimal state estimator (`lqe`, `dlqe`), with the
//! Riccati solution and the closed-loop poles, as python-control returns them.
//!
//! | design | cost or noise model | equation solved | function |
//! |---|---|---|---|
//! | regulator, continuous | `∫ xᵀQx + uᵀRu + 2xᵀNu dt` | [`care`](crate::structure::care)`(A, B, Q, R, N)` | [`lqr`], [`lqr_cross`] |
//! | regulator, discrete | `Σ x[k]ᵀQx[k] + u[k]ᵀRu[k] + 2x[k]ᵀNu[k]` | [`dare`](crate::structure::dare)`(A, B, Q, R, N)` | [`dlqr`], [`dlqr_cross`] |
//! | estimator, continuous | `ẋ = Ax + Bu + Gw`, `y = Cx + v`, `E wwᵀ = QN`, `E vvᵀ = RN` | `care(Aᵀ, Cᵀ, G QN Gᵀ, RN)` | [`lqe`] |
//! | estimator, discrete | the same in discrete time | `dare(Aᵀ, Cᵀ, G QN Gᵀ, RN)` | [`dlqe`] |
//!
//! The weights must be what the problem means: Q (and `Q − N R⁻¹ Nᵀ`) positive semidefinite, R
//! positive definite; QN positive semidefinite, RN positive definite. Anything else is an
//! [`Error::NotDefinite`] naming the matrix and its smallest eigenvalue; an unstabilisable
//! `(A, B)` (undetectable `(A, C)`) is an [`Error::Uncontrollable`] ([`Error::Unobservable`])
//! naming the mode. The discrete designs take matrices: a state-space model of this crate is
//! continuous-time until discrete models land.

use nalgebra::DMatrix;

use crate::error::{Error, Result};
use crate::linalg::tolerance::rounding_bound;
use crate::structure::riccati::{Domain, Names, min_eigenvalue, solve};
use crate::structure::{RiccatiSolution, lyapunov::symmetric};

/// The continuous-time LQR (python-control's `lqr(A, B, Q, R)`): the gain K of `u = −K x`
/// minimising `∫ xᵀQx + uᵀRu dt`, `K = R⁻¹ Bᵀ X`, X the stabilising solution of the CARE, and
/// the closed-loop poles `eig(A − B K)` (fields `gain`, `x`, `poles` of the result).
///
/// # Errors
/// [`Error::NotDefinite`] unless Q ⪰ 0 and R ≻ 0; [`Error::NotSymmetric`];
/// [`Error::Uncontrollable`] for an unstable mode B cannot reach; [`Error::Unobservable`] for
/// a mode on the imaginary axis that Q does not weight; otherwise as
/// [`care`](crate::structure::care).
///
/// ```
/// use dynsys::design::lqr;
/// use nalgebra::dmatrix;
/// // ẍ = u with Q = I, R = 1: K = [1, √3], the closed loop has ζ = √3/2
/// let sol = lqr(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0],
///               &dmatrix![1.0, 0.0; 0.0, 1.0], &dmatrix![1.0])?;
/// assert!((sol.gain.clone() - dmatrix![1.0, 3f64.sqrt()]).norm() < 1e-14);
/// assert!(sol.poles.iter().all(|p| p.re < 0.0));
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    regulator(Domain::Continuous, "lqr", a, b, q, r, None)
}

/// [`lqr`] with the cross weight N: cost `∫ xᵀQx + uᵀRu + 2xᵀNu dt`, `K = R⁻¹(BᵀX + Nᵀ)`
/// (python-control's `lqr(A, B, Q, R, N)`). Needs `Q − N R⁻¹ Nᵀ ⪰ 0`.
///
/// # Errors
/// As [`lqr`], [`Error::NotDefinite`] naming `Q − N R⁻¹ Nᵀ` when it is not ⪰ 0.
pub fn lqr_cross(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    regulator(Domain::Continuous, "lqr", a, b, q, r, Some(n))
}

/// The discrete-time LQR (python-control's `dlqr(A, B, Q, R)`) for `x[k+1] = A x[k] + B u[k]`:
/// `K = (BᵀXB + R)⁻¹ BᵀXA`, X the stabilising solution of the DARE, poles `eig(A − B K)` inside
/// the unit circle.
///
/// # Errors
/// As [`lqr`], with the unit circle for the imaginary axis.
///
/// ```
/// use dynsys::design::dlqr;
/// use nalgebra::dmatrix;
/// // x[k+1] = 2 x[k] + u[k], Q = R = 1: X = 2 + √5, K = 2X / (X + 1)
/// let sol = dlqr(&dmatrix![2.0], &dmatrix![1.0], &dmatrix![1.0], &dmatrix![1.0])?;
/// let x = 2.0 + 5f64.sqrt();
/// assert!((sol.gain[(0, 0)] - 2.0 * x / (x + 1.0)).abs() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn dlqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    regulator(Domain::Discrete, "dlqr", a, b, q, r, None)
}

/// [`dlqr`] with the cross weight N (python-control's `dlqr(A, B, Q, R, N)`).
///
/// # Errors
/// As [`lqr_cross`].
pub fn dlqr_cross(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    regulator(Domain::Discrete, "dlqr", a, b, q, r, Some(n))
}

/// The continuous-time Kalman gain (python-control's `lqe(A, G, C, QN, RN)`) for
/// `ẋ = A x + B u + G w`, `y = C x + v`, `E{wwᵀ} = QN`, `E{vvᵀ} = RN`: the estimator
/// `x̂' = A x̂ + B u + L (y − C x̂)` with `L = P Cᵀ RN⁻¹`, P the stabilising solution of the
/// dual CARE `A P + P Aᵀ − P Cᵀ RN⁻¹ C P + G QN Gᵀ = 0`. The result's `gain` is L (n×p), `x`
/// is P and `poles` are `eig(A − L C)`.
///
/// # Errors
/// [`Error::NotDefinite`] unless QN ⪰ 0 and RN ≻ 0; [`Error::Unobservable`] for an unstable mode
/// C does not see (not detectable); [`Error::Uncontrollable`] for a mode on the imaginary axis
/// the noise does not drive; [`Error::DimensionMismatch`] for G (n×g), QN (g×g), C (p×n),
/// RN (p×p) that do not fit; otherwise as [`care`](crate::structure::care).
///
/// ```
/// use dynsys::design::lqe;
/// use nalgebra::dmatrix;
/// // a random walk seen in white noise: ẋ = w, y = x + v, QN = 1, RN = 0.25: P = 0.5, L = 2
/// let sol = lqe(&dmatrix![0.0], &dmatrix![1.0], &dmatrix![1.0], &dmatrix![1.0], &dmatrix![0.25])?;
/// assert!((sol.x[(0, 0)] - 0.5).abs() < 1e-15 && (sol.gain[(0, 0)] - 2.0).abs() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn lqe(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    c: &DMatrix<f64>,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    estimator(Domain::Continuous, "lqe", a, g, c, qn, rn)
}

/// The discrete-time Kalman gain (python-control's `dlqe(A, G, C, QN, RN)`): P the stabilising
/// solution of `A P Aᵀ − P − A P Cᵀ (C P Cᵀ + RN)⁻¹ C P Aᵀ + G QN Gᵀ = 0` and, as
/// python-control returns it, the gain of the one-step *predictor*
/// `x̂[k+1] = A x̂[k] + B u[k] + L (y[k] − C x̂[k])`, `L = A P Cᵀ (C P Cᵀ + RN)⁻¹`
/// (MATLAB's `dlqe` returns the filter gain `P Cᵀ (C P Cᵀ + RN)⁻¹` instead); `poles` are
/// `eig(A − L C)`.
///
/// # Errors
/// As [`lqe`], with the unit circle for the imaginary axis.
pub fn dlqe(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    c: &DMatrix<f64>,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    estimator(Domain::Discrete, "dlqe", a, g, c, qn, rn)
}

/// Q ⪰ 0 (within rounding of its size).
fn check_semidefinite(name: &str, m: &DMatrix<f64>) -> Result<()> {
    if m.is_empty() {
        return Ok(());
    }
    let lmin = min_eigenvalue(m);
    let tol = rounding_bound(m.nrows(), m.amax());
    if lmin < -tol {
        return Err(Error::NotDefinite {
            name: name.to_string(),
            required: "positive semidefinite".into(),
            eigenvalue: lmin,
        });
    }
    Ok(())
}

fn regulator(
    domain: Domain,
    what: &str,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
) -> Result<RiccatiSolution> {
    let names = Names {
        what,
        b: "B",
        q: "Q",
        r: "R",
        s: "N",
        dual: false,
    };
    // shapes, finiteness and symmetry first (the solver's checks, with these names), then the
    // weights' definiteness, then the solve
    if q.shape() == (a.nrows(), a.nrows()) && q.iter().all(|v| v.is_finite()) {
        let qs = symmetric(&format!("{what}: weight Q"), q)?;
        check_semidefinite(&format!("{what}: weight Q"), &qs)?;
        if let Some(n) = n
            && n.shape() == b.shape()
            && r.shape() == (b.ncols(), b.ncols())
        {
            let rs = symmetric(&format!("{what}: weight R"), r)?;
            if let Some(y) = rs.clone().cholesky().map(|c| c.solve(&n.transpose())) {
                let qt = &qs - n * y;
                check_semidefinite(
                    &format!("{what}: Q − N R⁻¹ Nᵀ"),
                    &((&qt + qt.transpose()) * 0.5),
                )?;
            }
        }
    }
    solve(domain, a, b, q, r, n, names)
}

#[allow(clippy::too_many_arguments)]
fn estimator(
    domain: Domain,
    what: &str,
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    c: &DMatrix<f64>,
    qn: &DMatrix<f64>,
    rn: &DMatrix<f64>,
) -> Result<RiccatiSolution> {
    let nstates = a.nrows();
    if g.nrows() != nstates {
        return Err(Error::DimensionMismatch {
            what: format!("{what}: matrix G (must have as many rows as A)"),
            expected: (nstates, g.ncols()),
            found: g.shape(),
        });
    }
    if c.ncols() != nstates {
        return Err(Error::DimensionMismatch {
            what: format!("{what}: matrix C (must have as many columns as A)"),
            expected: (c.nrows(), nstates),
            found: c.shape(),
        });
    }
    if qn.shape() != (g.ncols(), g.ncols()) {
        return Err(Error::DimensionMismatch {
            what: format!("{what}: covariance QN (must be g×g, g the columns of G)"),
            expected: (g.ncols(), g.ncols()),
            found: qn.shape(),
        });
    }
    for (name, m) in [("G", g), ("C", c), ("QN", qn)] {
        crate::error::check_finite(
            &format!("{what}: matrix {name} (row-major)"),
            m.transpose().as_slice(),
        )?;
    }
    let qns = symmetric(&format!("{what}: covariance QN"), qn)?;
    check_semidefinite(&format!("{what}: covariance QN"), &qns)?;
    let names = Names {
        what,
        b: "Cᵀ",
        q: "QN",
        r: "RN",
        s: "NN",
        dual: true,
    };
    let w = g * &qns * g.transpose();
    let w = (&w + w.transpose()) * 0.5;
    let mut sol = solve(domain, &a.transpose(), &c.transpose(), &w, rn, None, names)?;
    // the dual gain Gᵀ-shaped (p×n) is Lᵀ; eig(Aᵀ − Cᵀ Lᵀ) = eig(A − L C)
    sol.gain = sol.gain.transpose();
    Ok(sol)
}
