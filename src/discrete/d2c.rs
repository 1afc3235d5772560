//! `d2c`: the continuous-time model of a sampled one — the inverse of the zero-order hold (a
//! matrix logarithm) and of Tustin's transform.

use nalgebra::DMatrix;

use super::D2c;
use super::c2d::prewarped_step;
use crate::error::{Error, Result};
use crate::linalg::condition::invert_checked;
use crate::linalg::expm::logm;
use crate::linalg::tolerance::rounding_bound;
use crate::lti::TimeDomain;
use crate::ss::StateSpace;

impl StateSpace {
    /// The continuous-time model of this discrete one by `method`: for [`D2c::Zoh`] the model
    /// whose zero-order-hold sampling at this sample time is this model (`A = log(Φ) / Ts`,
    /// `B` from the logarithm of `[[Φ, Γ], [0, I]]`), for [`D2c::Tustin`] the inverse bilinear
    /// transform `A = (2/Ts)(Φ + I)⁻¹(Φ − I)`, `B = (2/Ts)(Φ + I)⁻¹ Γ`,
    /// `C = 2 C_d (Φ + I)⁻¹`, `D = D_d − C Γ / 2` (the inverse of scipy's formulas, so
    /// `d2c(c2d(g))` returns `g`'s own realisation).
    ///
    /// The logarithm is the principal one: a model sampled slower than twice its fastest
    /// oscillation (`|Im s| Ts ≥ π`) comes back with that oscillation aliased below the
    /// Nyquist frequency — as with MATLAB's `d2c`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a continuous-time model; for `Zoh`,
    /// [`Error::Invalid`] naming a pole at `z = 0` or on the negative real axis (no real
    /// logarithm: no continuous model samples to it with a hold); for Tustin,
    /// [`Error::Singular`] for a pole at `z = −1` (it maps to `s = ∞`);
    /// [`Error::InvalidParameter`] for a prewarp frequency outside `(0, π / Ts)`;
    /// [`Error::NotConverged`] if the logarithm's iteration fails.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[4.0], &[1.0, 1.2, 4.0])?.to_state_space()?;
    /// let back = g.c2d(0.05, C2d::Zoh)?.d2c(D2c::Zoh)?;
    /// approx::assert_relative_eq!(back.a(), g.a(), max_relative = 1e-12, epsilon = 1e-12);
    /// approx::assert_relative_eq!(back.b(), g.b(), max_relative = 1e-12, epsilon = 1e-12);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn d2c(&self, method: D2c) -> Result<StateSpace> {
        let ts = match self.domain() {
            TimeDomain::Discrete { ts } => ts,
            TimeDomain::Continuous => {
                return Err(Error::Invalid {
                    what: "d2c brings a discrete-time model to continuous time; this one is \
                           continuous-time already"
                        .into(),
                });
            }
        };
        let [a, b, c, d] = match method {
            D2c::Zoh => inverse_zoh(self, ts)?,
            D2c::Tustin => inverse_tustin(self, ts)?,
            D2c::TustinPrewarp { omega } => inverse_tustin(self, prewarped_step(ts, omega)?)?,
        };
        StateSpace::new(a, b, c, d)
    }
}

/// `A`, `B` from the logarithm of `[[Φ, Γ], [0, I]]` divided by `Ts`; `C`, `D` unchanged.
fn inverse_zoh(model: &StateSpace, ts: f64) -> Result<[DMatrix<f64>; 4]> {
    let (n, m) = (model.n_states(), model.n_inputs());
    let phi = model.a();
    let scale = phi.norm().max(1.0);
    for z in model.poles()? {
        if z.norm() <= rounding_bound(n, scale) {
            return Err(Error::Invalid {
                what: format!(
                    "d2c by zero-order hold: pole at z = {z} (z = 0, a pure delay) has no \
                     logarithm: no continuous model samples to it with a hold"
                ),
            });
        }
        if z.re < 0.0 && z.im.abs() <= rounding_bound(n, scale) {
            return Err(Error::Invalid {
                what: format!(
                    "d2c by zero-order hold: pole at z = {z} on the negative real axis has no \
                     real logarithm: no continuous model samples to it with a hold"
                ),
            });
        }
    }
    let mut em = DMatrix::<f64>::identity(n + m, n + m);
    em.view_mut((0, 0), (n, n)).copy_from(phi);
    em.view_mut((0, n), (n, m)).copy_from(model.b());
    let l = logm(&em).ok_or_else(|| Error::NotConverged {
        what: "matrix logarithm of d2c (inverse scaling and squaring)".into(),
        iterations: 0,
        residual: f64::NAN,
    })? / ts;
    Ok([
        l.view((0, 0), (n, n)).into_owned(),
        l.view((0, n), (n, m)).into_owned(),
        model.c().clone(),
        model.d().clone(),
    ])
}

/// The inverse of scipy's bilinear transform with step `t` (see [`StateSpace::d2c`]).
fn inverse_tustin(model: &StateSpace, t: f64) -> Result<[DMatrix<f64>; 4]> {
    let n = model.n_states();
    let (phi, gamma, cd, dd) = (model.a(), model.b(), model.c(), model.d());
    let eye = DMatrix::<f64>::identity(n, n);
    let inv = invert_checked(phi + &eye).ok_or_else(|| Error::Singular {
        what: "Φ + I in Tustin's d2c (a pole at z = −1 maps to s = ∞)".into(),
    })?;
    let a = &inv * (phi - &eye) * (2.0 / t);
    let b = &inv * gamma * (2.0 / t);
    let c = cd * &inv * 2.0;
    let d = dd - &c * gamma * 0.5;
    Ok([a, b, c, d])
}
