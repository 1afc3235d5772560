//! Hankel singular values, balanced realisations and balanced model reduction.
//!
//! | task | item |
//! |---|---|
//! | Hankel singular values `σᵢ = √λᵢ(Wc Wo)`, largest first | [`hsvd`] |
//! | the balanced realisation (`Wc = Wo = diag σ`) | [`balreal`], [`BalancedRealization`] |
//! | balanced truncation or residualisation to a given order | [`balred`], [`Reduction`], [`ReducedModel`] |
//!
//! **Method.** The square-root method: the Cholesky factors `Wc = Rcᵀ Rc`, `Wo = Roᵀ Ro` come
//! straight from Hammarling's solver ([`lyapchol`]), the Hankel
//! singular values are the singular values of `Ro Rcᵀ = U Σ Vᵀ` (never the square roots of the
//! eigenvalues of `Wc Wo`, which lose the small ones), and the balancing transformation is
//! `T = Rcᵀ V Σ^{−1/2}`, `T⁻¹ = Σ^{−1/2} Uᵀ Ro` (Laub, Heath, Paige, Ward, IEEE TAC 32, 1987;
//! Tombs, Postlethwaite, Int. J. Control 46, 1987). Truncation keeps only the leading
//! columns, so it works on non-minimal models too. A model with unstable poles is split first
//! into a stable and an unstable part (`G = G_s + G_u`, by the matrix sign function of A and a
//! Sylvester equation); the unstable part is kept and the stable part reduced, as
//! python-control's `balred` (SLICOT `AB09MD`) does.
//!
//! **Discrete time.** For a discrete-time model the Gramians are those of the Stein equations
//! ([`dlyapchol`]), residualisation keeps the steady state of the dropped states
//! (`x₂ = A₂₁ x₁ + A₂₂ x₂ + B₂ u`), and the bound below holds as well (Al-Saggaf, Franklin,
//! IEEE TAC 32, 1987). The unstable/stable split is of continuous-time models only: [`balred`] of
//! a discrete model with a pole on or outside the unit circle is an error.
//!
//! **A-priori bound.** Balanced truncation and residualisation to order r both satisfy
//! `‖G − G_r‖∞ ≤ 2 Σ_{i>r} σᵢ` ([`ReducedModel::error_bound`]).

use nalgebra::DMatrix;

use super::lyapunov::{dlyapchol, lyapchol, sylvester};
use crate::error::{Error, Result};
use crate::linalg::eigen::eigenvalues;
use crate::linalg::orthogonal::{left_singular, svd};
use crate::linalg::sign::matrix_sign;
use crate::linalg::tolerance::{SPECTRAL_SPLIT, rounding_bound};
use crate::ss::StateSpace;

/// How [`balred`] removes states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Reduction {
    /// Balanced truncation: drop the weakly controllable and observable states (python-control's
    /// `method='truncate'`). Exact at infinite frequency (D is kept).
    #[default]
    Truncate,
    /// Balanced residualisation (singular perturbation): set the derivatives of the dropped
    /// states to zero (python-control's `method='matchdc'`). Exact at zero frequency.
    MatchDc,
}

/// A balanced realisation: `Wc = Wo = diag(σ)`.
#[derive(Debug, Clone, PartialEq)]
pub struct BalancedRealization {
    /// The balanced model `(T⁻¹ A T, T⁻¹ B, C T, D)`.
    pub system: StateSpace,
    /// The Hankel singular values, largest first (the diagonal of both Gramians).
    pub hsv: Vec<f64>,
    /// The transformation T (`x = T z`, z the balanced state).
    pub transform: DMatrix<f64>,
    /// Its inverse `T⁻¹`.
    pub inverse: DMatrix<f64>,
}

/// A reduced model, with what the reduction can have cost.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedModel {
    /// The reduced model (unstable part first when there is one, then the reduced stable part).
    pub system: StateSpace,
    /// The Hankel singular values of the stable part, largest first.
    pub hsv: Vec<f64>,
    /// The a-priori bound `2 Σ_{i>r} σᵢ` on `‖G − G_r‖∞` (r the reduced order of the stable
    /// part).
    pub error_bound: f64,
    /// Number of unstable poles kept as they are.
    pub n_unstable: usize,
}

/// The Hankel singular values of a stable model, largest first (python-control's `hsvd`):
/// the singular values of `Ro Rcᵀ`, the Gramians' Cholesky factors from Hammarling's method.
///
/// # Errors
/// [`Error::Unstable`] naming a pole with `Re p ≥ 0` (`|p| ≥ 1` in discrete time); [`Error::NotConverged`] if a Schur or SVD
/// iteration fails.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::hsvd;
/// // python-control's docstring example: G(s) = 1 / (s + 2) has the single value 1/4
/// let g = TransferFunction::new(&[1.0], &[1.0, 2.0])?.to_state_space()?;
/// assert!((hsvd(&g)?[0] - 0.25).abs() < 1e-16);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn hsvd(sys: &StateSpace) -> Result<Vec<f64>> {
    super::gramian::check_stable(sys, "Hankel singular values")?;
    Ok(square_root(sys)?.1)
}

/// The balanced realisation of a stable, minimal model (MATLAB's `balreal`).
///
/// # Errors
/// [`Error::Unstable`] for an unstable model; [`Error::Invalid`] if the model is not minimal
/// (a Hankel singular value below `n ε σ₁`: use [`minreal`](crate::StateSpace::minreal) or
/// [`balred`] first); [`Error::NotConverged`] as [`hsvd`].
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::{balreal, gram, Gramian};
/// let g = TransferFunction::new(&[1.0, 3.0], &[1.0, 3.0, 2.0])?.to_state_space()?;
/// let bal = balreal(&g)?;
/// let wc = gram(&bal.system, Gramian::Controllability)?;
/// let wo = gram(&bal.system, Gramian::Observability)?;
/// assert!((wc[(0, 0)] - bal.hsv[0]).abs() < 1e-14 && (wo[(1, 1)] - bal.hsv[1]).abs() < 1e-14);
/// assert!(wc[(0, 1)].abs() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn balreal(sys: &StateSpace) -> Result<BalancedRealization> {
    super::gramian::check_stable(sys, "balreal")?;
    let (sr, hsv) = square_root(sys)?;
    let n = sys.n_states();
    let nmin = minimal_order(&hsv);
    if nmin < n {
        return Err(Error::Invalid {
            what: format!(
                "balreal: the model is not minimal (Hankel singular value σ{} = {:e} of σ1 = {:e}); \
                 use minreal or balred",
                nmin + 1,
                hsv[nmin],
                hsv[0]
            ),
        });
    }
    let (t, ti) = sr.transforms(n);
    let system = transform(sys, &t, &ti)?;
    Ok(BalancedRealization {
        system,
        hsv,
        transform: t,
        inverse: ti,
    })
}

/// A reduced model of the given order by balanced truncation or residualisation
/// (python-control's `balred(sys, orders, method)`, SLICOT `AB09AD` / `AB09MD` / `AB09ND`).
///
/// Unstable poles are kept: the model is split into `G_s + G_u`, and `G_s` is reduced to
/// `order − n_unstable` states. The order is capped at the minimal order of the stable part
/// (Hankel singular values above `n ε σ₁`, SLICOT's rule), so asking for more than a minimal
/// realisation returns one.
///
/// # Errors
/// [`Error::InvalidParameter`] if `order` is below the number of unstable poles;
/// [`Error::Unstable`] for a pole on (or within rounding of) the imaginary axis, which belongs
/// to neither part; [`Error::NotConverged`] or [`Error::Singular`] if a decomposition fails.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::{balred, Reduction};
/// // two well-separated modes: dropping the fast one costs little
/// let g = TransferFunction::new(&[1.0, 101.0], &[1.0, 101.0, 100.0])?.to_state_space()?;
/// let red = balred(&g, 1, Reduction::MatchDc)?;
/// assert_eq!(red.system.n_states(), 1);
/// assert!((red.system.dc_gain()?[(0, 0)] - g.dc_gain()?[(0, 0)]).abs() < 1e-12);
/// let w = Complex64::new(0.0, 3.0);
/// assert!((red.system.eval(w)[(0, 0)] - g.eval(w)[(0, 0)]).norm() <= red.error_bound);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn balred(sys: &StateSpace, order: usize, method: Reduction) -> Result<ReducedModel> {
    let (stable, unstable) = additive_split(sys)?;
    let nu = unstable.n_states();
    if order < nu {
        return Err(Error::InvalidParameter {
            name: "balred order".into(),
            value: order as f64,
            reason: format!("must be at least the number of unstable poles, {nu}"),
        });
    }
    let (sr, hsv) = square_root(&stable)?;
    let ns = stable.n_states();
    let nmin = minimal_order(&hsv);
    let r = (order - nu).min(nmin);
    let error_bound = 2.0 * hsv[r.min(ns)..].iter().sum::<f64>();
    let reduced = match method {
        Reduction::Truncate => {
            let (t, ti) = sr.transforms(r);
            transform(&stable, &t, &ti)?
        }
        Reduction::MatchDc => {
            let (t, ti) = sr.transforms(nmin);
            let bal = transform(&stable, &t, &ti)?;
            residualise(&bal, r)?
        }
    };
    let system = if nu == 0 {
        reduced
    } else {
        unstable.parallel(&reduced)?
    };
    Ok(ReducedModel {
        system,
        hsv,
        error_bound,
        n_unstable: nu,
    })
}

/// The factors and SVD of the square-root method.
struct SquareRoot {
    rc: DMatrix<f64>,
    ro: DMatrix<f64>,
    u: DMatrix<f64>,
    s: Vec<f64>,
    v: DMatrix<f64>,
}

impl SquareRoot {
    /// `T_r = Rcᵀ V_r Σ_r^{−1/2}` and `T_r⁻¹ = Σ_r^{−1/2} U_rᵀ Ro` (the first r of σ > 0).
    fn transforms(&self, r: usize) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.rc.nrows();
        let mut t = DMatrix::zeros(n, r);
        let mut ti = DMatrix::zeros(r, n);
        let rct = self.rc.transpose();
        for j in 0..r {
            let w = 1.0 / self.s[j].sqrt();
            t.set_column(j, &(&rct * self.v.column(j) * w));
            ti.set_row(j, &((self.u.column(j).transpose() * &self.ro) * w));
        }
        (t, ti)
    }
}

/// Cholesky factors of the Gramians, the SVD of `Ro Rcᵀ`, and the Hankel singular values.
fn square_root(sys: &StateSpace) -> Result<(SquareRoot, Vec<f64>)> {
    let n = sys.n_states();
    let factor = if sys.is_discrete() {
        dlyapchol
    } else {
        lyapchol
    };
    let rc = factor(sys.a(), sys.b())?;
    let ro = factor(&sys.a().transpose(), &sys.c().transpose())?;
    if n == 0 {
        let empty = DMatrix::zeros(0, 0);
        let sr = SquareRoot {
            rc,
            ro,
            u: empty.clone(),
            s: Vec::new(),
            v: empty,
        };
        return Ok((sr, Vec::new()));
    }
    let (u, s, v) = svd(&(&ro * rc.transpose())).ok_or_else(|| Error::NotConverged {
        what: "Hankel singular values: Jacobi SVD of Ro Rcᵀ".into(),
        iterations: n,
        residual: f64::NAN,
    })?;
    let hsv = s.clone();
    Ok((SquareRoot { rc, ro, u, s, v }, hsv))
}

/// Number of Hankel singular values above `n ε σ₁` (SLICOT's minimal order).
fn minimal_order(hsv: &[f64]) -> usize {
    let n = hsv.len();
    let Some(&s1) = hsv.first() else { return 0 };
    let tol = n as f64 * f64::EPSILON * s1;
    hsv.iter().filter(|&&s| s > tol && s > 0.0).count()
}

/// `(T⁻¹ A T, T⁻¹ B, C T, D)` for a (possibly rectangular, truncating) pair, in the model's
/// time domain.
fn transform(sys: &StateSpace, t: &DMatrix<f64>, ti: &DMatrix<f64>) -> Result<StateSpace> {
    Ok(
        StateSpace::new(ti * sys.a() * t, ti * sys.b(), sys.c() * t, sys.d().clone())?
            .in_domain(sys.domain()),
    )
}

/// Singular perturbation of a (balanced) model: keep the first r states, set the derivatives
/// of the rest to zero: `A_r = A₁₁ − A₁₂ A₂₂⁻¹ A₂₁`, `B_r = B₁ − A₁₂ A₂₂⁻¹ B₂`,
/// `C_r = C₁ − C₂ A₂₂⁻¹ A₂₁`, `D_r = D − C₂ A₂₂⁻¹ B₂`. In discrete time the dropped states
/// are held at their steady state `x₂ = A₂₁ x₁ + A₂₂ x₂ + B₂ u`: the same formulas with
/// `A₂₂ − I` in place of `A₂₂`.
fn residualise(sys: &StateSpace, r: usize) -> Result<StateSpace> {
    let n = sys.n_states();
    if r == n {
        return Ok(sys.clone());
    }
    let k = n - r;
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let a11 = a.view((0, 0), (r, r));
    let a12 = a.view((0, r), (r, k));
    let a21 = a.view((r, 0), (k, r)).into_owned();
    let mut a22 = a.view((r, r), (k, k)).into_owned();
    if sys.is_discrete() {
        for i in 0..k {
            a22[(i, i)] -= 1.0;
        }
    }
    let (b1, b2) = (b.rows(0, r), b.rows(r, k).into_owned());
    let (c1, c2) = (c.columns(0, r), c.columns(r, k));
    let lu = a22.lu();
    let singular = || Error::Singular {
        what: "balred (matchdc): A₂₂ of the balanced realisation".into(),
    };
    let x = lu.solve(&a21).ok_or_else(singular)?; // A₂₂⁻¹ A₂₁
    let y = lu.solve(&b2).ok_or_else(singular)?; // A₂₂⁻¹ B₂
    Ok(
        StateSpace::new(a11 - a12 * &x, b1 - a12 * &y, c1 - c2 * &x, d - c2 * &y)?
            .in_domain(sys.domain()),
    )
}

/// `G = G_s + G_u`: the stable part (with D) and the unstable part (strictly proper), by an
/// orthogonal basis of the stable invariant subspace (the range of `(I − sign A)/2`) and the
/// Sylvester equation that decouples the two blocks.
fn additive_split(sys: &StateSpace) -> Result<(StateSpace, StateSpace)> {
    let n = sys.n_states();
    if sys.is_discrete() {
        super::gramian::check_stable(sys, "balred of a discrete-time model (stable ones only)")?;
        let (m, p) = (sys.n_inputs(), sys.n_outputs());
        let empty = StateSpace::new(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, m),
            DMatrix::zeros(p, 0),
            DMatrix::zeros(p, m),
        )?
        .in_domain(sys.domain());
        return Ok((sys.clone(), empty));
    }
    let poles = eigenvalues(sys.a())?;
    let scale = sys.a().norm().max(f64::MIN_POSITIVE);
    if let Some(&p) = poles
        .iter()
        .find(|p| p.re.abs() <= rounding_bound(n.max(1), scale))
    {
        return Err(Error::Unstable {
            what: "balred: a pole on the imaginary axis belongs to neither the stable nor the \
                   unstable part"
                .into(),
            pole: p,
        });
    }
    let nu = poles.iter().filter(|p| p.re > 0.0).count();
    let empty = |m: usize, p: usize| {
        StateSpace::new(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, m),
            DMatrix::zeros(p, 0),
            DMatrix::zeros(p, m),
        )
    };
    let (m, p) = (sys.n_inputs(), sys.n_outputs());
    if nu == 0 {
        return Ok((sys.clone(), empty(m, p)?));
    }
    let fail = |what: &str| Error::NotConverged {
        what: format!("balred: stable/unstable split ({what})"),
        iterations: crate::linalg::tolerance::SIGN_MAX_ITERATIONS,
        residual: f64::NAN,
    };
    let ns = n - nu;
    let (sign, _) = matrix_sign(sys.a()).ok_or_else(|| fail("sign iteration"))?;
    let projector = (DMatrix::<f64>::identity(n, n) - sign) * 0.5;
    let (u, _) = left_singular(&projector).ok_or_else(|| fail("SVD of the projector"))?;
    let a = u.transpose() * sys.a() * &u;
    // the block below the stable one must vanish
    let below = a.view((ns, 0), (nu, ns)).norm();
    if below > SPECTRAL_SPLIT * scale {
        return Err(fail("invariant subspace"));
    }
    let a_s = a.view((0, 0), (ns, ns)).into_owned();
    let a_u = a.view((ns, ns), (nu, nu)).into_owned();
    let a_12 = a.view((0, ns), (ns, nu)).into_owned();
    // A_s X − X A_u + A₁₂ = 0
    let x = sylvester(&a_s, &(-&a_u), &a_12)?;
    let b = u.transpose() * sys.b();
    let c = sys.c() * &u;
    // T = U [[I, X], [0, I]]: B̂ = [[I, −X], [0, I]] Uᵀ B, Ĉ = C U [[I, X], [0, I]]
    let b_s = b.rows(0, ns) - &x * b.rows(ns, nu);
    let b_u = b.rows(ns, nu).into_owned();
    let c_s = c.columns(0, ns).into_owned();
    let c_u = c.columns(ns, nu) + c.columns(0, ns) * &x;
    let stable = StateSpace::new(a_s, b_s, c_s, sys.d().clone())?;
    let unstable = StateSpace::new(a_u, b_u, c_u, DMatrix::zeros(p, m))?;
    Ok((stable, unstable))
}
