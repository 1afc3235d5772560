//! Controllability and observability Gramians of a stable model, continuous or discrete, and
//! their Cholesky factors.
//!
//! `Wc = ∫₀^∞ e^{At} B Bᵀ e^{Aᵀt} dt` solves `A Wc + Wc Aᵀ + B Bᵀ = 0`;
//! `Wo = ∫₀^∞ e^{Aᵀt} Cᵀ C e^{At} dt` solves `Aᵀ Wo + Wo A + Cᵀ C = 0` (python-control's
//! `gram(sys, 'c')`, `gram(sys, 'o')`; the factors are `gram(sys, 'cf')`, `gram(sys, 'of')`:
//! `W = Rᵀ R`). The H2 norm of a strictly proper stable model is `√trace(C Wc Cᵀ)`.
//!
//! For a discrete-time model (`x[k+1] = A x[k] + B u[k]`, [`TimeDomain::Discrete`]) the
//! Gramians are the sums `Wc = Σ Aᵏ B Bᵀ (Aᵀ)ᵏ`, `Wo = Σ (Aᵀ)ᵏ Cᵀ C Aᵏ`, solving the Stein
//! equations `A Wc Aᵀ − Wc + B Bᵀ = 0`, `Aᵀ Wo A − Wo + Cᵀ C = 0` ([`dlyap`], [`dlyapchol`]);
//! [`gram`] and [`gram_factor`] choose by the model's time domain, as python-control's `gram`.
//!
//! [`TimeDomain::Discrete`]: crate::lti::TimeDomain::Discrete
//!
//! [`dlyap`]: super::lyapunov::dlyap
//! [`dlyapchol`]: super::lyapunov::dlyapchol

use nalgebra::DMatrix;

use super::lyapunov::{dlyap, dlyapchol, lyap, lyapchol};
use crate::error::{Error, Result};
use crate::ss::StateSpace;

/// Which Gramian.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gramian {
    /// `Wc`: `A Wc + Wc Aᵀ + B Bᵀ = 0` (discrete: `A Wc Aᵀ − Wc + B Bᵀ = 0`).
    Controllability,
    /// `Wo`: `Aᵀ Wo + Wo A + Cᵀ C = 0` (discrete: `Aᵀ Wo A − Wo + Cᵀ C = 0`).
    Observability,
}

impl Gramian {
    fn name(self) -> &'static str {
        match self {
            Gramian::Controllability => "controllability Gramian",
            Gramian::Observability => "observability Gramian",
        }
    }
}

/// The Gramian of a stable model (python-control's `gram(sys, 'c' | 'o')`), by the
/// Bartels–Stewart solver [`lyap`] in continuous time and [`dlyap`] in discrete time.
///
/// # Errors
/// [`Error::Unstable`] naming a pole with `Re p ≥ 0` (continuous) or `|p| ≥ 1` (discrete): the
/// integral or sum diverges;
/// [`Error::NotConverged`] if an eigenvalue or Schur iteration fails.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::{gram, Gramian};
/// use nalgebra::dmatrix;
/// // G(s) = 1 / (s + 2): Wc = 1/4, Wo = 1/4 (python-control's docstring example)
/// let g = TransferFunction::new(&[1.0], &[1.0, 2.0])?.to_state_space()?;
/// let wc = gram(&g, Gramian::Controllability)?;
/// assert!((wc[(0, 0)] - 0.25).abs() < 1e-15);
/// // x[k+1] = 0.5 x[k] + u[k]: Wc = Σ 0.25ᵏ = 4/3
/// let d = StateSpace::new_discrete(dmatrix![0.5], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0], 0.1)?;
/// assert!((gram(&d, Gramian::Controllability)?[(0, 0)] - 4.0 / 3.0).abs() < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn gram(sys: &StateSpace, which: Gramian) -> Result<DMatrix<f64>> {
    check_stable(sys, which.name())?;
    let solve = if sys.is_discrete() { dlyap } else { lyap };
    match which {
        Gramian::Controllability => solve(sys.a(), &(sys.b() * sys.b().transpose())),
        Gramian::Observability => solve(&sys.a().transpose(), &(sys.c().transpose() * sys.c())),
    }
}

/// The upper-triangular Cholesky factor `R` (non-negative diagonal) of a Gramian, `W = Rᵀ R`
/// (python-control's `gram(sys, 'cf' | 'of')`), computed directly by Hammarling's method
/// ([`lyapchol`], [`dlyapchol`] in discrete time) so that small singular values of W keep
/// their relative accuracy.
///
/// # Errors
/// As [`gram`].
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::{gram, gram_factor, Gramian};
/// let g = TransferFunction::new(&[1.0, 3.0], &[1.0, 3.0, 2.0])?.to_state_space()?;
/// let r = gram_factor(&g, Gramian::Observability)?;
/// let wo = gram(&g, Gramian::Observability)?;
/// assert!((r.transpose() * &r - wo).norm() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn gram_factor(sys: &StateSpace, which: Gramian) -> Result<DMatrix<f64>> {
    check_stable(sys, which.name())?;
    let factor = if sys.is_discrete() {
        dlyapchol
    } else {
        lyapchol
    };
    match which {
        Gramian::Controllability => factor(sys.a(), sys.b()),
        Gramian::Observability => factor(&sys.a().transpose(), &sys.c().transpose()),
    }
}

/// [`Error::Unstable`] naming the first pole with `Re p ≥ 0` (continuous time) or `|p| ≥ 1`
/// (discrete time); poles from the robust eigenvalue routine of [`StateSpace::poles`], which
/// keeps integrators exactly at 0 (and at 1 in discrete time).
pub(crate) fn check_stable(sys: &StateSpace, what: &str) -> Result<()> {
    let discrete = sys.is_discrete();
    let unstable = |p: &num_complex::Complex64| {
        if discrete {
            p.norm() >= 1.0
        } else {
            p.re >= 0.0
        }
    };
    match sys.poles()?.into_iter().find(unstable) {
        Some(pole) => Err(Error::Unstable {
            what: what.to_string(),
            pole,
        }),
        None => Ok(()),
    }
}
