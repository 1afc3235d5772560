//! State feedback and estimation: pole placement, linear-quadratic regulators and Kalman gains,
//! and closing a state-feedback loop around linear and nonlinear models.
//!
//! | task | item |
//! |---|---|
//! | pole placement, one input (Ackermann) or several (Tits–Yang) | [`place`], [`acker`] |
//! | LQR, continuous and discrete, with or without a cross weight | [`lqr`], [`lqr_cross`], [`dlqr`], [`dlqr_cross`] |
//! | Kalman gain of the optimal estimator, continuous and discrete | [`lqe`], [`dlqe`] |
//! | the closed loop `u = r − K x` around a state-space model | [`state_feedback`] |
//! | the closed loop `u = u₀ + r − K (x − x₀)` around a nonlinear model | [`StateFeedback`] |
//!
//! The gains are python-control's (`place`, `acker`, `lqr`, `dlqr`, `lqe`, `dlqe`), with the
//! Riccati solution and closed-loop poles in a [`RiccatiSolution`](crate::structure::RiccatiSolution).
//! Inputs that no gain can serve — an uncontrollable mode to move, an unstabilisable pair,
//! weights that are not (semi)definite — are errors that name the culprit.

pub mod feedback;
pub mod linear_quadratic;
pub mod pole_placement;

pub use feedback::{StateFeedback, state_feedback};
pub use linear_quadratic::{dlqe, dlqr, dlqr_cross, lqe, lqr, lqr_cross};
pub use pole_placement::{acker, place};
