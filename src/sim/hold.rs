//! [`Zoh`] and [`Foh`]: exact steppers for continuous LTI models beside [`Rk4`](super::Rk4),
//! on the same run surface ([`Simulator`](super::Simulator)).
//!
//! Over a step of `h` the solution of `dx/dt = A x + B u` is
//! `x(t + h) = e^{A h} x(t) + ∫₀ʰ e^{A s} B u(t + h − s) ds`. With the input held at `u(t)`
//! (zero-order hold) that is `Φ x + Γ u(t)`, `Φ = e^{A h}`, `Γ = ∫₀ʰ e^{A s} ds B`; with the
//! input linear from `u(t)` to `u(t + h)` (first-order hold) it is
//! `Φ x + (Γ − Γ1) u(t) + Γ1 u(t + h)`, `Γ1 = ∫₀ʰ e^{A s} (1 − s/h) ds B`. Both are computed
//! once per run from one matrix exponential of a block-triangular matrix (the zero- and
//! first-order holds of [`c2d`](crate::StateSpace::c2d)), so the step is exact — to the
//! rounding of that exponential — at any `h`, including steps where RK4 is unstable (a mode
//! with `h |λ| > 2.78`): the answer for a model that is stiff or a step chosen for the
//! sampling rate of a controller rather than for the fastest pole.

use super::grid::Grid;
use super::input::Input;
use super::plumbing::{Dims, Method, Sink, Start};
use super::recursion::{self, Recursion, run_discrete};
use crate::discrete::{foh_blocks, zoh_blocks};
use crate::error::Result;
use crate::ss::StateSpace;

/// The exact zero-order-hold stepper for continuous LTI models: `x+ = e^{A h} x + Γ u(t)`,
/// exact for inputs constant over each step (steps, constants, zero-order-hold samples on the
/// grid: they switch at grid times), at any step `h`. Runs [`StateSpace`] models through the
/// run surface every method shares ([`Simulator`](super::Simulator): `run`,
/// `step_response`, …); one input sample and one input term a step. A discrete-time model
/// runs its own recursion on its samples (the step `h` plays no part there).
///
/// For smooth inputs the hold is an approximation of first order in `h` (the input is a
/// staircase); [`Foh`] is exact for piecewise-linear inputs, [`Rk4`](super::Rk4) of fourth
/// order for smooth ones where its step is stable.
///
/// ```
/// use dynsys::prelude::*;
/// // x' = -1e4 x + 1e4 u: RK4 needs h < 2.8e-4; the hold is exact at h = 1 ms
/// let g = TransferFunction::new(&[1e4], &[1.0, 1e4])?.to_state_space()?;
/// let r = Zoh::new(1e-3)?.step_response(&g, 0, 0.01)?;
/// let y = r.output(0);
/// assert!((y[1] - (1.0 - (-10.0f64).exp())).abs() < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zoh {
    h: f64,
}

/// The exact first-order-hold stepper for continuous LTI models:
/// `x+ = e^{A h} x + (Γ − Γ1) u(t) + Γ1 u(t + h)`, exact for inputs linear over each step
/// (ramps, piecewise-linear signals with their breakpoints on the grid, [`Sampled`] with
/// [`Hold::Linear`] on the grid's times), at any step `h`; the same run surface as
/// [`Zoh`]. Of second order in `h` for smooth inputs.
///
/// [`Sampled`]: super::Sampled
/// [`Hold::Linear`]: super::Hold::Linear
///
/// ```
/// use dynsys::prelude::*;
/// // an integrator under the ramp u = t: y = t²/2 exactly, at a coarse step
/// let g = TransferFunction::integrator().to_state_space()?;
/// let r = Foh::new(0.25)?.forced_response(&g, &Ramp { slope: 1.0, start: 0.0 }, &[0.0], 2.0)?;
/// assert!((r.output(0)[8] - 2.0).abs() < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foh {
    h: f64,
}

macro_rules! hold_common {
    ($t:ident) => {
        impl $t {
            /// A stepper with (maximum) step `h`; runs take `ceil(t_end / h)` steps of
            /// exactly `t_end / n` (see [`Grid`]).
            ///
            /// # Errors
            /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for `h <= 0`, NaN
            /// or infinite.
            pub fn new(h: f64) -> Result<$t> {
                crate::error::check_positive("step size h", h)?;
                Ok($t { h })
            }

            /// The step size given to [`new`](Self::new).
            pub fn h(&self) -> f64 {
                self.h
            }

            /// The grid of a run of a continuous model from `t0` to `t_end` ([`Grid::new`]
            /// with this step).
            ///
            /// # Errors
            /// As [`Grid::new`].
            pub fn grid(&self, t0: f64, t_end: f64) -> Result<Grid> {
                Grid::new(self.h, t0, t_end)
            }
        }

        impl Method<StateSpace> for $t {
            fn dims(&self, system: &StateSpace) -> Dims {
                Dims::of(system.n_states(), system.n_inputs(), system.n_outputs())
            }
            fn grid(&self, system: &StateSpace, t_end: f64) -> Result<Grid> {
                match system.sample_time() {
                    Some(ts) => Grid::sampled(ts, 0.0, t_end),
                    None => Grid::new(self.h, 0.0, t_end),
                }
            }
            fn run_start<I: Input + ?Sized, K: Sink>(
                &self,
                system: &StateSpace,
                start: Start<'_, I>,
                sink: &mut K,
            ) -> Result<()> {
                if system.is_discrete() {
                    return run_discrete(system, start, sink);
                }
                self.run_continuous(system, start, sink)
            }
            // no check_run: the hold is exact at any step, it has no stability limit
            fn step_source(&self, system: &StateSpace, input: usize) -> Option<(StateSpace, bool)> {
                Some((system.select_inputs(&[input]).ok()?, true))
            }
        }
    };
}

hold_common!(Zoh);
hold_common!(Foh);

/// The step of a run on `grid` (the method's `h` for an empty run, whose matrices are never
/// used).
fn step_of(grid: &Grid, h: f64) -> f64 {
    if grid.n_steps == 0 { h } else { grid.dt() }
}

impl Zoh {
    fn run_continuous<I: Input + ?Sized, K: Sink>(
        &self,
        model: &StateSpace,
        start: Start<'_, I>,
        sink: &mut K,
    ) -> Result<()> {
        let (phi, gamma) = zoh_blocks(model.a(), model.b(), step_of(start.grid, self.h))?;
        let r = Recursion {
            phi: &phi,
            g0: &gamma,
            g1: None,
            c: model.c(),
            d: model.d(),
        };
        recursion::run(&r, start.x0, start.input, start.grid, sink)
    }
}

impl Foh {
    fn run_continuous<I: Input + ?Sized, K: Sink>(
        &self,
        model: &StateSpace,
        start: Start<'_, I>,
        sink: &mut K,
    ) -> Result<()> {
        let (phi, gamma, gamma1) = foh_blocks(model.a(), model.b(), step_of(start.grid, self.h))?;
        let g0 = &gamma - &gamma1;
        let r = Recursion {
            phi: &phi,
            g0: &g0,
            g1: Some(&gamma1),
            c: model.c(),
            d: model.d(),
        };
        recursion::run(&r, start.x0, start.input, start.grid, sink)
    }
}
