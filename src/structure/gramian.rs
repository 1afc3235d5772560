//! Controllability and observability Gramians of a stable continuous-time model, and their
//! Cholesky factors.
//!
//! `Wc = ∫₀^∞ e^{At} B Bᵀ e^{Aᵀt} dt` solves `A Wc + Wc Aᵀ + B Bᵀ = 0`;
//! `Wo = ∫₀^∞ e^{Aᵀt} Cᵀ C e^{At} dt` solves `Aᵀ Wo + Wo A + Cᵀ C = 0` (python-control's
//! `gram(sys, 'c')`, `gram(sys, 'o')`; the factors are `gram(sys, 'cf')`, `gram(sys, 'of')`:
//! `W = Rᵀ R`). The H2 norm of a strictly proper stable model is `√trace(C Wc Cᵀ)`.
//!
//! For a model read as discrete time (`x[k+1] = A x[k] + B u[k]`) the Gramians solve the Stein
//! equations `A Wc Aᵀ − Wc + B Bᵀ = 0`, `Aᵀ Wo A − Wo + Cᵀ C = 0`: [`dlyap`] and [`dlyapchol`]
//! of [`lyapunov`](super::lyapunov) on the matrices, e.g. `dlyap(a, &(b * b.transpose()))`.
//!
//! [`dlyap`]: super::lyapunov::dlyap
//! [`dlyapchol`]: super::lyapunov::dlyapchol

use nalgebra::DMatrix;

use super::lyapunov::{lyap, lyapchol};
use crate::error::{Error, Result};
use crate::ss::StateSpace;

/// Which Gramian.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gramian {
    /// `Wc`: `A Wc + Wc Aᵀ + B Bᵀ = 0`.
    Controllability,
    /// `Wo`: `Aᵀ Wo + Wo A + Cᵀ C = 0`.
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

/// The Gramian of a stable continuous-time model (python-control's `gram(sys, 'c' | 'o')`),
/// by the Bartels–Stewart solver [`lyap`].
///
/// # Errors
/// [`Error::Unstable`] naming a pole with `Re p ≥ 0` (the integral diverges);
/// [`Error::NotConverged`] if an eigenvalue or Schur iteration fails.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::{gram, Gramian};
/// // G(s) = 1 / (s + 2): Wc = 1/4, Wo = 1/4 (python-control's docstring example)
/// let g = TransferFunction::new(&[1.0], &[1.0, 2.0])?.to_state_space()?;
/// let wc = gram(&g, Gramian::Controllability)?;
/// assert!((wc[(0, 0)] - 0.25).abs() < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn gram(sys: &StateSpace, which: Gramian) -> Result<DMatrix<f64>> {
    check_stable(sys, which.name())?;
    match which {
        Gramian::Controllability => lyap(sys.a(), &(sys.b() * sys.b().transpose())),
        Gramian::Observability => lyap(&sys.a().transpose(), &(sys.c().transpose() * sys.c())),
    }
}

/// The upper-triangular Cholesky factor `R` (non-negative diagonal) of a Gramian, `W = Rᵀ R`
/// (python-control's `gram(sys, 'cf' | 'of')`), computed directly by Hammarling's method
/// ([`lyapchol`]) so that small singular values of W keep their relative accuracy.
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
    match which {
        Gramian::Controllability => lyapchol(sys.a(), sys.b()),
        Gramian::Observability => lyapchol(&sys.a().transpose(), &sys.c().transpose()),
    }
}

/// [`Error::Unstable`] naming the first pole with `Re p ≥ 0` (poles from the robust eigenvalue
/// routine of [`StateSpace::poles`], which keeps integrators exactly at 0).
pub(crate) fn check_stable(sys: &StateSpace, what: &str) -> Result<()> {
    if sys.is_discrete() {
        // the continuous-time Gramians of a difference equation would be silently wrong
        return Err(Error::Invalid {
            what: format!(
                "{what} here is of a continuous-time model; this one is {}: its Gramians solve \
                 the Stein equations (dlyap, dlyapchol)",
                sys.domain()
            ),
        });
    }
    match sys.poles()?.into_iter().find(|p| p.re >= 0.0) {
        Some(pole) => Err(Error::Unstable {
            what: what.to_string(),
            pole,
        }),
        None => Ok(()),
    }
}
