//! Algebraic Riccati equations, continuous and discrete, with their stabilising solutions.
//!
//! | equation | function |
//! |---|---|
//! | `Aᵀ X + X A − (X B + S) R⁻¹ (Bᵀ X + Sᵀ) + Q = 0` | [`care`] |
//! | `Aᵀ X A − X − (Aᵀ X B + S)(Bᵀ X B + R)⁻¹(Bᵀ X A + Sᵀ) + Q = 0` | [`dare`] |
//!
//! The conventions are python-control's `care(A, B, Q, R, S)` and `dare(A, B, Q, R, S)`: the
//! result carries the solution X, the gain `G = R⁻¹(Bᵀ X + Sᵀ)` (continuous) or
//! `(Bᵀ X B + R)⁻¹(Bᵀ X A + Sᵀ)` (discrete), the closed-loop eigenvalues of `A − B G` and the
//! residual of X.
//!
//! **Methods.** Continuous: the matrix sign function of the Hamiltonian
//! `H = [[Ã, −G], [−Q̃, −Ãᵀ]]` (`Ã = A − B R⁻¹ Sᵀ`, `G = B R⁻¹ Bᵀ`, `Q̃ = Q − S R⁻¹ Sᵀ`),
//! whose stable invariant subspace gives X by the least-squares solution of
//! `[W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁]`, `W = sign H` (Roberts 1971, Byers 1987). Discrete:
//! the structure-preserving doubling algorithm on the symplectic pencil (Chu, Fan, Lin, Wang,
//! *Structure-preserving algorithms for periodic discrete-time algebraic Riccati equations*,
//! Int. J. Control 77, 2004), which needs no inverse of A. Both results are refined by Newton's
//! method on the equation itself (Kleinman's iteration for the continuous equation, Hewer's for
//! the discrete one: one Lyapunov or Stein equation per step), and accepted only if the
//! relative residual is at most `1e-10` and the closed loop is stable.
//!
//! **Errors that say why.** Before solving, `(A, B)` is checked for stabilisability (the
//! staircase of [`controllability`](super::controllability)); R must be symmetric positive
//! definite; and when `Q̃ ⪰ 0`, a mode of A that Q̃ does not see on the stability boundary
//! (imaginary axis, unit circle) is reported: in both cases no stabilising solution exists.

use nalgebra::{DMatrix, Dyn, FullPivLU};
use num_complex::Complex64;

use super::controllability::{check_pair, controllable_staircase};
use super::lyapunov::{dlyap, lyap, symmetric};
use crate::error::{Error, Result, check_finite};
use crate::linalg::eigen::eigenvalues;
use crate::linalg::sign::matrix_sign;
use crate::linalg::tolerance::{
    DOUBLING_MAX_ITERATIONS, RICCATI_NEWTON_STEPS, RICCATI_RESIDUAL, SIGN_CONVERGED, rounding_bound,
};

/// The stabilising solution of an algebraic Riccati equation and what comes with it.
#[derive(Debug, Clone, PartialEq)]
pub struct RiccatiSolution {
    /// The symmetric solution X.
    pub x: DMatrix<f64>,
    /// The gain `G` (m×n): `R⁻¹(Bᵀ X + Sᵀ)` (continuous), `(Bᵀ X B + R)⁻¹(Bᵀ X A + Sᵀ)`
    /// (discrete); the optimal state feedback is `u = −G x`.
    pub gain: DMatrix<f64>,
    /// Eigenvalues of the closed loop `A − B G`, sorted by real part.
    pub poles: Vec<Complex64>,
    /// Relative residual: `‖R(X)‖_F` divided by the sum of the Frobenius norms of the terms
    /// of the equation (`‖Q‖ + ‖Aᵀ X‖ + ‖X A‖ + ‖(X B + S) G‖` for the continuous one,
    /// `‖Q‖ + ‖Aᵀ X A‖ + ‖X‖ + ‖(Aᵀ X B + S) G‖` for the discrete one).
    pub residual: f64,
}

/// Time domain of an equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Domain {
    Continuous,
    Discrete,
}

/// Names used in error messages, so that the estimator designs (which solve the dual
/// equation with `Aᵀ, Cᵀ`) report `(A, C)` and their own weights.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Names<'a> {
    /// The function, e.g. `"care"`, `"lqe"`.
    pub what: &'a str,
    /// Names of B, Q, R and S as the caller knows them.
    pub b: &'a str,
    pub q: &'a str,
    pub r: &'a str,
    pub s: &'a str,
    /// True for the dual (estimator) equation: an unstabilisable pair is an undetectable one.
    pub dual: bool,
}

const CARE: Names<'static> = Names {
    what: "care",
    b: "B",
    q: "Q",
    r: "R",
    s: "S",
    dual: false,
};

const DARE: Names<'static> = Names {
    what: "dare",
    ..CARE
};

/// Solves the continuous algebraic Riccati equation
/// `Aᵀ X + X A − (X B + S) R⁻¹ (Bᵀ X + Sᵀ) + Q = 0` for its stabilising solution
/// (python-control's `care(A, B, Q, R, S)`); `s = None` means `S = 0`.
///
/// # Errors
/// [`Error::DimensionMismatch`] for sizes that do not fit (Q n×n, R m×m, S n×m);
/// [`Error::NonFinite`]; [`Error::NotSymmetric`] for Q or R;
/// [`Error::NotDefinite`] unless R is positive definite;
/// [`Error::Uncontrollable`] naming a mode with `Re λ ≥ 0` that B cannot reach (not
/// stabilisable); [`Error::Unobservable`] naming a mode on the imaginary axis that Q̃ does not
/// see (when `Q̃ = Q − S R⁻¹ Sᵀ ⪰ 0`); [`Error::NotConverged`] if the sign iteration fails or
/// the residual stays above `1e-10`; [`Error::Unstable`] if the solution found does not
/// stabilise `A − B G`.
///
/// ```
/// use dynsys::structure::care;
/// use nalgebra::dmatrix;
/// // double integrator, Q = I, R = 1: X = [[√3, 1], [1, √3]], G = [1, √3]
/// let a = dmatrix![0.0, 1.0; 0.0, 0.0];
/// let b = dmatrix![0.0; 1.0];
/// let sol = care(&a, &b, &dmatrix![1.0, 0.0; 0.0, 1.0], &dmatrix![1.0], None)?;
/// let s3 = 3f64.sqrt();
/// assert!((sol.x.clone() - dmatrix![s3, 1.0; 1.0, s3]).norm() < 1e-14);
/// assert!((sol.gain.clone() - dmatrix![1.0, s3]).norm() < 1e-14);
/// assert!(sol.residual < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<RiccatiSolution> {
    solve(Domain::Continuous, a, b, q, r, s, CARE)
}

/// Solves the discrete algebraic Riccati equation
/// `Aᵀ X A − X − (Aᵀ X B + S)(Bᵀ X B + R)⁻¹(Bᵀ X A + Sᵀ) + Q = 0` for its stabilising
/// solution (python-control's `dare(A, B, Q, R, S)`); `s = None` means `S = 0`. A may be
/// singular.
///
/// # Errors
/// As [`care`], with the unit circle for the imaginary axis.
///
/// ```
/// use dynsys::structure::dare;
/// use nalgebra::dmatrix;
/// // scalar: x = a² x − (a x b)² / (b² x + r) + q with a = 2, b = q = r = 1: x = 2 + √5
/// let sol = dare(&dmatrix![2.0], &dmatrix![1.0], &dmatrix![1.0], &dmatrix![1.0], None)?;
/// assert!((sol.x[(0, 0)] - (2.0 + 5f64.sqrt())).abs() < 1e-14);
/// assert!(sol.poles[0].norm() < 1.0);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<RiccatiSolution> {
    solve(Domain::Discrete, a, b, q, r, s, DARE)
}

/// The data of a checked Riccati problem.
struct Problem {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    s: DMatrix<f64>,
}

/// Checks and solves either equation (see [`care`], [`dare`]); `names` say what to call the
/// matrices in errors.
pub(crate) fn solve(
    domain: Domain,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    names: Names<'_>,
) -> Result<RiccatiSolution> {
    let p = check(a, b, q, r, s, names)?;
    // R = L Lᵀ; B̂ = B L⁻ᵀ, G = B̂ B̂ᵀ = B R⁻¹ Bᵀ; Ã = A − B R⁻¹ Sᵀ; Q̃ = Q − S R⁻¹ Sᵀ
    let chol = nalgebra::Cholesky::new(p.r.clone()).ok_or_else(|| not_definite(&p.r, names))?;
    let l = chol.l();
    let l_inv_t = l
        .clone()
        .try_inverse()
        .ok_or_else(|| not_definite(&p.r, names))?
        .transpose();
    let bh = &p.b * &l_inv_t; // B L⁻ᵀ
    let sh = &p.s * &l_inv_t; // S L⁻ᵀ
    let g = &bh * bh.transpose();
    let at = &p.a - &bh * sh.transpose();
    let qt = sym(&(&p.q - &sh * sh.transpose()));
    check_stabilisable(domain, &p.a, &p.b, names)?;
    check_boundary_observability(domain, &at, &qt, names)?;
    let x0 = match domain {
        Domain::Continuous => hamiltonian_sign(&at, &g, &qt, names)?,
        Domain::Discrete => doubling(&at, &g, &qt, names)?,
    };
    let x = newton_refine(domain, &p, x0);
    finish(domain, &p, x, names)
}

fn check(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    names: Names<'_>,
) -> Result<Problem> {
    let what = names.what;
    check_pair(what, a, b, names.b)?;
    let (n, m) = b.shape();
    let fits = |name: &str, mat: &DMatrix<f64>, shape: (usize, usize), rule: &str| {
        if mat.shape() == shape {
            check_finite(
                &format!("{what}: matrix {name} (row-major)"),
                mat.transpose().as_slice(),
            )
        } else {
            Err(Error::DimensionMismatch {
                what: format!("{what}: matrix {name} ({rule})"),
                expected: shape,
                found: mat.shape(),
            })
        }
    };
    fits(names.q, q, (n, n), "must be n×n, n the number of states")?;
    fits(names.r, r, (m, m), "must be m×m, m the number of inputs")?;
    let s = match s {
        Some(s) => {
            fits(names.s, s, (n, m), "must be n×m")?;
            s.clone()
        }
        None => DMatrix::zeros(n, m),
    };
    let q = symmetric(&format!("{what}: weight {}", names.q), q)?;
    let r = symmetric(&format!("{what}: weight {}", names.r), r)?;
    Ok(Problem {
        a: a.clone(),
        b: b.clone(),
        q,
        r,
        s,
    })
}

fn not_definite(r: &DMatrix<f64>, names: Names<'_>) -> Error {
    Error::NotDefinite {
        name: format!("{}: weight {}", names.what, names.r),
        required: "positive definite".into(),
        eigenvalue: min_eigenvalue(r),
    }
}

/// The smallest eigenvalue of a symmetric matrix (NaN for an empty or non-finite one, or if
/// the iteration does not converge within the Schur budget).
pub(crate) fn min_eigenvalue(m: &DMatrix<f64>) -> f64 {
    if m.is_empty() || m.iter().any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    let budget = crate::linalg::eigen::schur_budget(m.nrows());
    match nalgebra::SymmetricEigen::try_new(m.clone(), f64::EPSILON, budget) {
        Some(e) => e
            .eigenvalues
            .iter()
            .fold(f64::INFINITY, |acc, &v| acc.min(v)),
        None => f64::NAN,
    }
}

/// `(M + Mᵀ)/2`.
fn sym(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

fn outside(domain: Domain, p: Complex64) -> bool {
    match domain {
        Domain::Continuous => p.re >= 0.0,
        Domain::Discrete => p.norm() >= 1.0,
    }
}

/// Every uncontrollable mode of `(A, B)` must be stable.
fn check_stabilisable(
    domain: Domain,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    names: Names<'_>,
) -> Result<()> {
    let modes = controllable_staircase(a, b)?.uncontrollable_modes()?;
    match modes.into_iter().find(|&p| outside(domain, p)) {
        None => Ok(()),
        Some(pole) if names.dual => Err(Error::Unobservable {
            what: format!(
                "{}: (A, C) is not detectable (no stabilising solution)",
                names.what
            ),
            pole,
        }),
        Some(pole) => Err(Error::Uncontrollable {
            what: format!(
                "{}: (A, {}) is not stabilisable (no stabilising solution)",
                names.what, names.b
            ),
            pole,
        }),
    }
}

/// When `Q̃ ⪰ 0`: no mode of Ã on the stability boundary may be unobservable from Q̃ (such a
/// mode gives the Hamiltonian an eigenvalue on the imaginary axis).
fn check_boundary_observability(
    domain: Domain,
    at: &DMatrix<f64>,
    qt: &DMatrix<f64>,
    names: Names<'_>,
) -> Result<()> {
    let n = at.nrows();
    let scale = qt.norm().max(f64::MIN_POSITIVE);
    if n == 0 || min_eigenvalue(qt) < -rounding_bound(n, scale) {
        return Ok(());
    }
    let modes = controllable_staircase(&at.transpose(), qt)?.uncontrollable_modes()?;
    let tol = rounding_bound(n, at.norm().max(1.0));
    let on_boundary = |p: &Complex64| match domain {
        Domain::Continuous => p.re.abs() <= tol,
        Domain::Discrete => (p.norm() - 1.0).abs() <= tol,
    };
    match modes.into_iter().find(on_boundary) {
        None => Ok(()),
        Some(pole) if names.dual => Err(Error::Uncontrollable {
            what: format!(
                "{}: a mode on the stability boundary is not driven by the process noise \
                 (G {} Gᵀ does not reach it): no stabilising solution",
                names.what, names.q
            ),
            pole,
        }),
        Some(pole) => Err(Error::Unobservable {
            what: format!(
                "{}: a mode on the stability boundary is not seen by the weight {} \
                 (no stabilising solution)",
                names.what, names.q
            ),
            pole,
        }),
    }
}

/// X from the matrix sign of the Hamiltonian `[[Ã, −G], [−Q̃, −Ãᵀ]]`.
fn hamiltonian_sign(
    at: &DMatrix<f64>,
    g: &DMatrix<f64>,
    qt: &DMatrix<f64>,
    names: Names<'_>,
) -> Result<DMatrix<f64>> {
    let n = at.nrows();
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(at);
    h.view_mut((0, n), (n, n)).copy_from(&-g);
    h.view_mut((n, 0), (n, n)).copy_from(&-qt);
    h.view_mut((n, n), (n, n)).copy_from(&-at.transpose());
    let (w, _iterations) = matrix_sign(&h).ok_or_else(|| Error::NotConverged {
        what: format!(
            "{}: sign iteration on the Hamiltonian matrix (an eigenvalue on or near the \
             imaginary axis: no stabilising solution)",
            names.what
        ),
        iterations: crate::linalg::tolerance::SIGN_MAX_ITERATIONS,
        residual: f64::NAN,
    })?;
    // [W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁]
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&w.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(w.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&-(w.view((0, 0), (n, n)) + &eye));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&-w.view((n, 0), (n, n)));
    let x = least_squares(lhs, &rhs).ok_or_else(|| Error::Singular {
        what: format!(
            "{}: the stable invariant subspace of the Hamiltonian has no graph form \
             (no stabilising solution)",
            names.what
        ),
    })?;
    Ok(sym(&x))
}

/// Least squares `min ‖L X − R‖` for a tall L of full column rank (QR); `None` if R of the
/// QR is singular to working precision.
fn least_squares(l: DMatrix<f64>, rhs: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = l.ncols();
    let qr = l.qr();
    let (q, r) = (qr.q(), qr.r());
    let diag_max = (0..n).fold(0.0f64, |m, i| m.max(r[(i, i)].abs()));
    if (0..n).any(|i| r[(i, i)].abs() <= rounding_bound(n, diag_max)) {
        return None;
    }
    let qtb = q.transpose() * rhs;
    r.solve_upper_triangular(&qtb)
}

/// X of the discrete equation in its form `X = Ãᵀ X (I + G X)⁻¹ Ã + Q̃` by the
/// structure-preserving doubling algorithm: `A₀ = Ã, G₀ = G, H₀ = Q̃`,
/// `W = I + G_k H_k`, `A_{k+1} = A_k W⁻¹ A_k`, `G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ`,
/// `H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k`; `H_k → X` quadratically.
fn doubling(
    at: &DMatrix<f64>,
    g: &DMatrix<f64>,
    qt: &DMatrix<f64>,
    names: Names<'_>,
) -> Result<DMatrix<f64>> {
    let n = at.nrows();
    if n == 0 {
        return Ok(DMatrix::zeros(0, 0));
    }
    let (mut ak, mut gk, mut hk) = (at.clone(), g.clone(), qt.clone());
    let eye = DMatrix::<f64>::identity(n, n);
    let mut settled = 0;
    let fail = |k: usize, res: f64| Error::NotConverged {
        what: format!(
            "{}: doubling iteration on the symplectic pencil (an eigenvalue on or near the \
             unit circle: no stabilising solution)",
            names.what
        ),
        iterations: k,
        residual: res,
    };
    for k in 1..=DOUBLING_MAX_ITERATIONS {
        let w = &eye + &gk * &hk;
        let lu = FullPivLU::<f64, Dyn, Dyn>::new(w);
        if !crate::linalg::condition::well_conditioned(&lu) {
            return Err(fail(k, f64::NAN));
        }
        let wa = lu.solve(&ak).ok_or_else(|| fail(k, f64::NAN))?;
        let wg = lu.solve(&gk).ok_or_else(|| fail(k, f64::NAN))?;
        let a_next = &ak * &wa;
        let g_next = sym(&(&gk + &ak * wg * ak.transpose()));
        let h_next = sym(&(&hk + ak.transpose() * &hk * &wa));
        let change = (&h_next - &hk).norm() / h_next.norm().max(f64::MIN_POSITIVE);
        if !h_next.iter().all(|v| v.is_finite()) {
            return Err(fail(k, change));
        }
        ak = a_next;
        gk = g_next;
        hk = h_next;
        if change < SIGN_CONVERGED {
            settled += 1;
            if settled == 2 {
                return Ok(hk);
            }
        }
        if k == DOUBLING_MAX_ITERATIONS {
            return Err(fail(k, change));
        }
    }
    Err(fail(DOUBLING_MAX_ITERATIONS, f64::NAN))
}

/// The residual `R(X)` of the equation, the gain, and the sum of the norms of its terms.
fn residual(
    domain: Domain,
    p: &Problem,
    x: &DMatrix<f64>,
) -> Option<(DMatrix<f64>, DMatrix<f64>, f64)> {
    match domain {
        Domain::Continuous => {
            let xb_s = x * &p.b + &p.s;
            let gain = p.r.clone().lu().solve(&xb_s.transpose())?;
            let atx = p.a.transpose() * x;
            let xa = x * &p.a;
            let quad = &xb_s * &gain;
            let res = sym(&(&atx + &xa - &quad + &p.q));
            let scale = p.q.norm() + atx.norm() + xa.norm() + quad.norm();
            Some((res, gain, scale))
        }
        Domain::Discrete => {
            let xa = x * &p.a;
            let atxb_s = p.a.transpose() * x * &p.b + &p.s;
            let m = &p.r + p.b.transpose() * x * &p.b;
            let gain = m.lu().solve(&(p.b.transpose() * &xa + p.s.transpose()))?;
            let atxa = p.a.transpose() * &xa;
            let quad = &atxb_s * &gain;
            let res = sym(&(&atxa - x - &quad + &p.q));
            let scale = p.q.norm() + atxa.norm() + x.norm() + quad.norm();
            Some((res, gain, scale))
        }
    }
}

fn relative(norm: f64, scale: f64) -> f64 {
    if norm == 0.0 {
        0.0
    } else {
        norm / scale.max(f64::MIN_POSITIVE)
    }
}

/// Newton's method on the equation: with `A_k = A − B G(X)`, the correction Δ solves
/// `A_kᵀ Δ + Δ A_k + R(X) = 0` (Kleinman) or `A_kᵀ Δ A_k − Δ + R(X) = 0` (Hewer). Stops when
/// a step no longer lowers the residual.
fn newton_refine(domain: Domain, p: &Problem, mut x: DMatrix<f64>) -> DMatrix<f64> {
    let Some((mut res, mut gain, scale)) = residual(domain, p, &x) else {
        return x;
    };
    let mut rel = relative(res.norm(), scale);
    for _ in 0..RICCATI_NEWTON_STEPS {
        if rel <= f64::EPSILON {
            break;
        }
        let ak = &p.a - &p.b * &gain;
        let delta = match domain {
            Domain::Continuous => lyap(&ak.transpose(), &res),
            Domain::Discrete => dlyap(&ak.transpose(), &res),
        };
        let Ok(delta) = delta else { break };
        let candidate = sym(&(&x + delta));
        let Some((res_c, gain_c, scale_c)) = residual(domain, p, &candidate) else {
            break;
        };
        let rel_c = relative(res_c.norm(), scale_c);
        if rel_c.is_nan() || rel_c >= rel {
            break;
        }
        x = candidate;
        res = res_c;
        gain = gain_c;
        rel = rel_c;
    }
    x
}

/// Residual and stability checks, gain and poles.
fn finish(
    domain: Domain,
    p: &Problem,
    x: DMatrix<f64>,
    names: Names<'_>,
) -> Result<RiccatiSolution> {
    let (res, gain, scale) = residual(domain, p, &x).ok_or_else(|| Error::Singular {
        what: format!("{}: Bᵀ X B + R (or R) in the gain", names.what),
    })?;
    let rel = relative(res.norm(), scale);
    if rel.is_nan() || rel > RICCATI_RESIDUAL || !x.iter().all(|v| v.is_finite()) {
        return Err(Error::NotConverged {
            what: format!(
                "{}: the Riccati residual stays above {RICCATI_RESIDUAL:e} (relative)",
                names.what
            ),
            iterations: RICCATI_NEWTON_STEPS,
            residual: rel,
        });
    }
    let poles = eigenvalues(&(&p.a - &p.b * &gain))?;
    if let Some(&pole) = poles.iter().find(|&&z| outside(domain, z)) {
        return Err(Error::Unstable {
            what: format!(
                "{}: the closed loop A − B G of the solution found (no stabilising solution)",
                names.what
            ),
            pole,
        });
    }
    Ok(RiccatiSolution {
        x,
        gain,
        poles,
        residual: rel,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn scalar_closed_forms() {
        // a x + x a − x² b²/r + q = 0: x = (a + √(a² + b² q / r)) r / b²
        for (a, b, q, r) in [
            (1.0, 1.0, 1.0, 1.0),
            (-2.0, 0.5, 3.0, 0.1),
            (0.0, 2.0, 1.0, 4.0),
        ] {
            let sol = care(&dmatrix![a], &dmatrix![b], &dmatrix![q], &dmatrix![r], None).unwrap();
            let want = (a + (a * a + b * b * q / r).sqrt()) * r / (b * b);
            assert!(
                (sol.x[(0, 0)] - want).abs() <= 1e-14 * want.abs(),
                "{a} {b} {q} {r}"
            );
        }
    }

    #[test]
    fn cross_term_is_the_same_as_shifting_a() {
        // S shifts A by B R⁻¹ Sᵀ and Q by S R⁻¹ Sᵀ
        let a = dmatrix![0.0, 1.0; -2.0, -0.5];
        let b = dmatrix![0.0; 1.0];
        let q = dmatrix![4.0, 1.0; 1.0, 2.0];
        let r = dmatrix![2.0];
        let s = dmatrix![0.5; -0.25];
        let with = care(&a, &b, &q, &r, Some(&s)).unwrap();
        let a2 = &a - &b * s.transpose() / 2.0;
        let q2 = &q - &s * s.transpose() / 2.0;
        let without = care(&a2, &b, &q2, &r, None).unwrap();
        assert!((with.x.clone() - without.x).norm() < 1e-13);
        let dwith = dare(&(&a * 0.3), &b, &q, &r, Some(&s)).unwrap();
        assert!(dwith.residual < 1e-14);
    }
}
