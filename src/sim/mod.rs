//! Simulation: the fixed-step RK4 integrator, the exact zero- and first-order-hold steppers,
//! and their one run surface.
//!
//! **What runs.** Anything [`Simulate`]: an LTI model ([`StateSpace`](crate::StateSpace)), any
//! nonlinear model `dx/dt = f(t, x, u)` (4-229) implementing [`Dynamics`], and the delay model
//! of [`delay`](crate::delay) with its exact delays. A discrete-time model runs its own
//! recursion `x[k+1] = A x[k] + B u[k]` on its samples `k Ts`, whatever the method.
//!
//! **Which method.** [`Rk4`] for everything; [`Zoh`] and [`Foh`] for continuous LTI models,
//! exact at any step for inputs held (or linear) over each step — the step for a stiff model,
//! where RK4 needs `h |λ| < 2.78`. They share one run surface, the [`Simulator`] trait (in the
//! prelude), so code written for one runs with another.
//!
//! **One entry point.** [`Simulator::run`]`(system, input, x0, t_end, record)` (for RK4 also
//! [`Rk4::run`]); the last argument,
//! a [`Record`], says where the samples go — a new [`Response`] ([`Record::all`], decimated
//! with [`Record::every`]), a reused one ([`Record::reuse`]), or a closure
//! ([`Record::stream`]). The conveniences are named as python-control names them:
//! [`Rk4::step_response`], [`Rk4::impulse_response`], [`Rk4::initial_response`],
//! [`Rk4::forced_response`]; "step" means one integration step only ([`Rk4::step`]); the
//! step *signal* is [`StepInput`]. Batches of variants on a thread pool (feature `rayon`):
//! [`Rk4::run_batch`].
//!
//! **One kernel, one driver.** Every RK4 computation goes through the one stage kernel,
//! `sim/kernel.rs` (`stages`, then `apply` or `increment`; public as [`Rk4::step`]), and every
//! run through the one time-loop driver, `sim/driver.rs` (`drive`: grid, input samples,
//! finiteness check, decimation, recording), which drives a *stepper*: the LTI fast path of
//! [`lti`] (the RK4 step as a fixed linear map built once per run by the kernel, fixed-size
//! steppers for small models), the nonlinear stages of [`nonlinear`], the exact-delay method
//! of steps, or the linear recursion `x+ = Φ x + Γ0 u(t) (+ Γ1 u(t + dt))` of the holds and of
//! discrete models (`sim/recursion.rs`: one input sample a step, fixed-size for small models).
//!
//! **Time grid** ([`Grid`]). A run from 0 to `t_end` takes `n = ceil(t_end / h)` steps of
//! exactly `dt = t_end / n`; the k-th time is `k·dt`, one multiplication, and the last sample
//! is exactly `t_end`. **Inputs** are sampled at `t`, `t + dt/2` and `t + dt`; the sample at
//! `t + dt` is reused as the next step's `u(t)`.
//!
//! **Failure.** A state that stops being finite ends the run with
//! [`Error::Diverged`](crate::Error::Diverged) (time, step, state index); sizes of model,
//! input and `x0` are checked before the loop. Nothing allocates inside the stepping loop.
//!
//! ```
//! use dynsys::prelude::*;
//! /// The pendulum theta'' = -(g/l) sin theta (4-252), states (theta, theta').
//! struct Pendulum;
//! impl Dynamics for Pendulum {
//!     fn n_states(&self) -> usize { 2 }
//!     fn n_inputs(&self) -> usize { 0 }
//!     fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
//!         dx[0] = x[1];
//!         dx[1] = -(x[0].sin() * 9.81);
//!     }
//! }
//! let r = Rk4::new(1e-3)?.initial_response(&Pendulum, &[0.1, 0.0], 3.0)?;
//! // energy is conserved to the method's accuracy
//! let energy = |k: usize| 0.5 * r.state(1)[k].powi(2) + 9.81 * (1.0 - r.state(0)[k].cos());
//! assert!((energy(r.n_samples() - 1) - energy(0)).abs() < 1e-10);
//! # Ok::<(), dynsys::Error>(())
//! ```

#[cfg(feature = "rayon")]
pub mod batch;
pub(crate) mod delayed;
mod driver;
pub mod grid;
mod hold;
pub mod input;
mod kernel;
mod lanes;
pub mod lti;
pub mod nonlinear;
mod outputs;
pub(crate) mod plumbing;
pub mod record;
mod recursion;
pub mod response;
mod rk4;
mod sampler;
mod scalar;
mod simulator;
mod split;
pub mod stability;
pub mod step_info;
mod system;

#[cfg(feature = "rayon")]
pub use batch::{BatchDestination, BatchInputs, BatchStates, Each, ReuseEach, StreamEach, Summary};
pub use grid::Grid;
pub use hold::{Foh, Zoh};
pub use input::{
    Constant, FnInputs, Hold, Input, Inputs, OnInput, Pulse, Ramp, Sampled, Sine, StepInput, Zero,
};
pub use lti::LtiPropagator;
pub use nonlinear::{AsDynamics, Dynamics, Rk4Work, Scalar};
pub use record::{Destination, NewResponse, Record, Reuse, Stream};
pub use response::Response;
pub use rk4::Rk4;
pub use simulator::Simulator;
pub use step_info::{StepInfo, StepInfoOptions};
pub use system::Simulate;
