//! The H2 norm from the controllability Gramian ([`h2_norm`]).

use super::FrequencyDomain;
use crate::error::{Error, Result};
use crate::ss::StateSpace;
use crate::structure::{Gramian, gram_factor};

/// `‖G‖₂ = √trace(D Dᵀ + C P Cᵀ)` of a discrete model, `A P Aᵀ − P + B Bᵀ = 0` (see
/// [`h2_norm`]), of a model with its poles inside the unit circle.
fn discrete_h2(ss: &StateSpace) -> Result<f64> {
    let d2 = ss.d().norm_squared();
    if ss.n_states() == 0 {
        return Ok(d2.sqrt());
    }
    // the discrete controllability Gramian's factor (gram_factor picks dlyapchol)
    let r = gram_factor(ss, Gramian::Controllability)?;
    Ok(((r * ss.c().transpose()).norm_squared() + d2).sqrt())
}

/// The H2 norm `‖G‖₂ = √trace(C Wc Cᵀ)` of a continuous-time model, `Wc` the controllability
/// Gramian (`A Wc + Wc Aᵀ + B Bᵀ = 0`); `∞` for an unstable model (a pole with `Re p ≥ 0`,
/// hidden modes included, as python-control) or one with a direct feedthrough `D ≠ 0`.
/// python-control `norm(sys, 2)`, MATLAB `norm(sys, 2)`.
///
/// A discrete model: `‖G‖₂² = Σ_k ‖g_k‖_F² = trace(D Dᵀ + C P Cᵀ)` (the impulse response
/// `g_0 = D`, `g_k = C A^{k−1} B`), `P` the discrete controllability Gramian
/// (`A P Aᵀ − P + B Bᵀ = 0`, [`dlyapchol`](crate::structure::dlyapchol)): finite with a direct
/// feedthrough; `∞` for a pole with `|p| ≥ 1` (to within `10⁻¹²`: a pole on the circle
/// computed with rounding; python-control's and MATLAB's `norm(sys, 2)`).
///
/// Computed as `‖R Cᵀ‖_F` from the Cholesky factor `Wc = Rᵀ R`
/// ([`gram_factor`](crate::structure::gram_factor), Hammarling's method): a sum of squares,
/// never negative by rounding.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::h2_norm;
/// // 1 / (s + a): ‖G‖₂² = 1 / (2a)
/// let g = TransferFunction::new(&[1.0], &[1.0, 4.0])?;
/// assert!((h2_norm(&g)? - (1.0f64 / 8.0).sqrt()).abs() < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::Invalid`] for a model with delays (not supported); [`Error::Improper`] for an
/// improper transfer function; as [`gram_factor`](crate::structure::gram_factor) (a Schur
/// iteration that fails).
pub fn h2_norm<M: FrequencyDomain + ?Sized>(sys: &M) -> Result<f64> {
    let model = sys.freq_model()?;
    let Some(ss) = model.state_space()? else {
        return Err(Error::Invalid {
            what: "h2_norm: a model with delays has no Gramian here; take its Padé \
                   approximation (DelayedSystem::pade)"
                .into(),
        });
    };
    if ss.is_discrete() {
        if model.has_unstable_pole()? {
            return Ok(f64::INFINITY);
        }
        return discrete_h2(&ss);
    }
    if ss.d().iter().any(|v| *v != 0.0) {
        return Ok(f64::INFINITY);
    }
    if ss.n_states() == 0 {
        return Ok(0.0);
    }
    if ss.poles()?.iter().any(|p| p.re >= 0.0) {
        return Ok(f64::INFINITY);
    }
    let r = gram_factor(&ss, Gramian::Controllability)?;
    Ok((r * ss.c().transpose()).norm())
}
