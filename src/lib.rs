//! # dynsys — modelling of dynamic systems for control engineers
//!
//! Write the physics of a component, get its state equations and transfer function, linearise
//! what is nonlinear, approximate what is delayed, and simulate it with a fast fixed-step RK4
//! integrator. Everything builds into one LTI type, [`StateSpace`].
//!
//! Polynomial coefficients are written **highest power first** everywhere (as in MATLAB,
//! python-control and scipy). Time is in seconds and units are SI unless a model says otherwise.
//! Equation numbers like (4-208) refer to the source chapter, "modelling of dynamic systems".
//!
//! Coming from python-control or MATLAB? [`guide`] maps their functions to dynsys's, function by
//! function, with the conventions that differ. Numbers print as people write them
//! ([`format`](mod@crate::format)); plots are SVG files (feature `plot`, [`plot`](mod@crate::plot) when enabled).
//!
//! ## Map: chapter topic → module
//! | topic | module |
//! |---|---|
//! | polynomials | [`poly`] |
//! | transfer functions (4-209, 4-300, …) | [`tf`] |
//! | state equations (4-208, 4-239) | [`ss`] |
//! | damping, natural frequency, time constants (4-S-3, 4-S-4, 4-307) | [`analysis`] |
//! | controllability, observability, Lyapunov and Riccati equations, Gramians, zeros, zero-pole-gain form, minimal realisations, balanced reduction | [`structure`] |
//! | pole placement, LQR, Kalman gains, state-feedback loops around linear and nonlinear models | [`design`] |
//! | RK4 simulation of LTI and nonlinear models `dx/dt = f(t, x, u)` (4-229); the exact zero- and first-order-hold steppers [`Zoh`](sim::Zoh), [`Foh`](sim::Foh) | [`sim`] |
//! | sampled time: discrete models (a [`TimeDomain`] on every model), `c2d` / `d2c` (zoh, foh, Tustin, prewarping, matched, impulse invariance), discrete delays `z^{-k}` | [`discrete`] |
//! | Bode and Nyquist data, gain/phase/delay margins, bandwidth, H∞ and H2 norms, sensitivity functions, root locus (the fin servo's K = 7.248, (4-S-4), (4-S-5)) | [`freq`] |
//! | linearisation: Taylor (4-225 … 4-228), exact Jacobians `A*`, `B*` (4-239, 4-240), equilibria, trajectories (4-275) | [`linearize`] |
//! | transport delay: `Td = d / v`, Maclaurin and Padé approximations, phase error; the delay model [`DelayedSystem`](delay::DelayedSystem) with delays anywhere, simulated exactly (4-218 … 4-224) | [`delay`] |
//! | block diagrams, named-signal interconnection, delayed blocks (Fig. 4-72, 4-79, 4-83, 4-86) | [`connect`] |
//! | signal-flow graphs, state diagrams, Mason's gain formula (Fig. 4-71, 4-10) | [`sfg`] |
//! | dc motor (4-200 … 4-217) | [`models::dc_motor`] |
//! | fin position servo, Example 4-11-1 (4-305 … 4-S-5) | [`models::fin_servo`] |
//! | pendulum, Examples 4-9-1, 4-9-2 (4-241 … 4-265) | [`models::pendulum`] |
//! | saturation nonlinearity (4-S1 … 4-S9) | [`models::saturation`] |
//! | example nonlinear systems (4-230), Example 4-9-3 (4-266 … 4-275) | [`models::nonlinear_examples`] |
//! | magnetic-levitation ball, Example 4-9-4 (4-276 … 4-286) | [`models::maglev`] |
//! | mechanical, fluid, thermal ↔ electrical analogies (4-287 … 4-291, Table 4-8) | [`models::analogies`] |
//! | mass-spring-friction, force at the spring's end (Example 4-10-2, 4-292 … 4-301) or on the mass (4-287 … 4-289) | [`models::mass_spring`] |
//! | pneumatic and liquid-level tanks, Examples 4-10-3, 4-10-4 (4-302 … 4-304) | [`models::tanks`] |
//! | sun tracker (4-309 … 4-321) | [`models::sun_tracker`] |
//! | quarter car, Example 4-11-3 (4-322 … 4-329) | [`models::quarter_car`] |
//! | unit conversions: oz-in, ft-lb, hp, rpm, °R, gas constant; Kb = 1.356 Ki (4-217) | [`units`] |
//!
//! Every model is a parameter struct with the chapter's numbers as its `Default` and a model
//! validated once by `new`, whose methods that need nothing but the parameters then cannot
//! fail; its docs list its states, inputs and outputs with units ([`models`] says more):
//!
//! ```
//! use dynsys::models::dc_motor::{DcMotor, DcMotorParams};
//! let motor = DcMotor::new(DcMotorParams { jm: 4e-5, ..DcMotorParams::default() })?;
//! let speed = motor.voltage_to_speed();               // ea [V] -> wm [rad/s]
//! let p = motor.params();
//! let want = p.ki / (p.ra * p.bm + p.ki * p.kb);      // steady speed per volt
//! assert!((speed.transfer_function(0, 0)?.dc_gain() - want).abs() < 1e-9 * want);
//! # Ok::<(), dynsys::Error>(())
//! ```
//!
//! Runnable tours of each topic are in `examples/` (`cargo run --release --example textbook`
//! prints every number of the chapter next to the computed one).
//!
//! ## How the crate is built
//! The files read bottom-up, each using only what stands below it:
//! `error` ← `linalg` (private numerics: eigenvalues, polynomial roots, balancing,
//! double-double, conjugate pairing, phase unwrapping, and every tolerance of the crate, named
//! with its reason) ← [`poly`] ← `lti` ([`FeedbackSign`]) ← [`tf`], [`ss`] ← the tf ↔ ss
//! conversions (one file) ← the one interconnection routine (stacked blocks wired by
//! `u = M y + N w`, behind [`connect`] and the delay model's series/parallel/feedback)
//! ← [`analysis`] ← [`structure`] ← [`sim`] ← [`design`], [`linearize`], [`delay`],
//! [`connect`], [`sfg`] ← [`models`], [`units`]. Every simulation goes through one RK4 stage kernel and one time-loop driver (see
//! [`sim`]); what runs is [`sim::Simulate`]: a [`StateSpace`], any [`sim::Dynamics`] model, a
//! [`delay::DelayedSystem`].
//!
//! ## A taste
//! ```
//! use dynsys::prelude::*;
//! // fin servo forward path with La neglected, K = 1 (4-S-2)
//! let g = TransferFunction::new(&[9.0], &[0.002, 0.7224, 0.0])?;
//! let cl = g.feedback(&TransferFunction::gain(1.0))?;   // s^2 + 361.2 s + 4500 (4-S-5)
//! let (wn, zeta) = dynsys::analysis::second_order(cl.normalized().den())?;
//! assert!((wn - 4500f64.sqrt()).abs() < 1e-9);          // (4-S-3)
//! assert!((zeta - 2.692).abs() < 1e-3);                  // (4-S-4)
//! let ss = cl.to_state_space()?;
//! assert!(ss.transfer_function(0, 0)?.approx_eq(&cl, 1e-12));
//! # Ok::<(), dynsys::Error>(())
//! ```
#![deny(missing_docs)]
#![forbid(unsafe_code)]

// in the order the files build on each other (no file imports one above it):
// format <- error <- limits <- linalg <- poly <- lti <- tf, ss <- conversions <- interconnect
//       <- analysis, discrete
//       <- structure <- sim
//       <- design, linearize, delay, connect, sfg <- freq (needs DelayedSystem) <- models, units
//       <- plot (feature `plot`: draws freq, sim and analysis results), guide (docs only)
pub mod analysis;
pub mod connect;
mod conversions;
pub mod delay;
pub mod design;
pub mod discrete;
pub mod error;
pub mod format;
pub mod freq;
pub mod guide;
mod interconnect;
pub mod limits;
mod linalg;
pub mod linearize;
mod lti;
pub mod models;
#[cfg(feature = "plot")]
pub mod plot;
pub mod poly;
pub mod sfg;
pub mod sim;
pub mod ss;
pub mod structure;
pub mod tf;
pub mod units;

pub use error::{Error, Result};
pub use lti::{FeedbackSign, TimeDomain};
pub use poly::Poly;
pub use ss::StateSpace;
pub use tf::TransferFunction;

/// What a user types: the LTI types, the integrator and its input signals, nonlinear models,
/// linearisation, delays and block diagrams. The chapter's models stay under
/// [`dynsys::models`](crate::models).
pub mod prelude {
    pub use crate::analysis::{PoleInfo, damp, logspace};
    pub use crate::connect::{Block, BlockDiagram, connect, connect_delayed};
    pub use crate::delay::{DelayedSystem, pade, transport_lag};
    pub use crate::discrete::{C2d, D2c};
    pub use crate::error::Error;
    pub use crate::linearize::{
        Linearization, Ltv, Unknown, compare_linear, equilibrium, linearize, linearize_numeric,
        linearize_trajectory,
    };
    pub use crate::lti::{FeedbackSign, TimeDomain};
    pub use crate::poly::Poly;
    pub use crate::sfg::{MasonGain, SignalFlowGraph};
    pub use crate::sim::{
        AsDynamics, Constant, Dynamics, FnInputs, Foh, Hold, Input, Inputs, OnInput, Pulse, Ramp,
        Record, Response, Rk4, Sampled, Scalar, Simulate, Simulator, Sine, StepInput, Zero, Zoh,
    };
    pub use crate::ss::StateSpace;
    pub use crate::tf::TransferFunction;
    pub use nalgebra::{DMatrix, DVector};
    pub use num_complex::Complex64;
}

/// The README's code blocks, compiled and run as doc tests so they cannot rot.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
