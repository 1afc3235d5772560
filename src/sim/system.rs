//! [`Simulate`]: what the integrator runs.

use std::borrow::Cow;

use super::input::Input;
use super::nonlinear::Dynamics;
use super::plumbing::{Dims, RunRk4, Sink, Start};
use super::stability::{ModesMatrix, jacobian};
use super::{lti, nonlinear, recursion};
use crate::error::Result;
use crate::ss::StateSpace;

/// Something the integrators of this module can run: an LTI model ([`StateSpace`], on the
/// fast path of [`lti`](super::lti); a discrete-time one by its own recursion), any nonlinear
/// model implementing [`Dynamics`] (the four RK4 stages), and — with its exact delays — the
/// delay model of [`delay`](crate::delay).
///
/// Sealed: to run a model of your own, implement [`Dynamics`] for it; it is then `Simulate`.
/// A [`StateSpace`] is not a `Dynamics` (it has its own fast path); wrap it in
/// [`AsDynamics`](super::AsDynamics) to run it through the general path.
pub trait Simulate: RunRk4 {}

impl<T: RunRk4 + ?Sized> Simulate for T {}

impl RunRk4 for StateSpace {
    fn dims(&self) -> Dims {
        Dims::of(self.n_states(), self.n_inputs(), self.n_outputs())
    }
    fn run_rk4<I: Input + ?Sized, K: Sink>(&self, start: Start<'_, I>, sink: &mut K) -> Result<()> {
        if self.is_discrete() {
            // a difference equation: its own exact recursion on its samples
            return recursion::run_discrete(self, start, sink);
        }
        lti::run(self, start.input, start.x0, start.grid, sink)
    }
    fn group_width(&self) -> usize {
        if self.is_discrete() {
            // its own recursion, one variant at a time
            1
        } else {
            lti::group_width(self.n_states())
        }
    }
    fn run_rk4_group<I: Input + ?Sized, K: Sink>(
        systems: &[&Self],
        starts: &[Start<'_, I>],
        sinks: &mut [K],
        status: &mut [Result<()>],
    ) {
        if systems.iter().any(|s| s.is_discrete()) {
            // difference equations run their own recursion, one variant at a time
            for (((s, start), sink), st) in systems.iter().zip(starts).zip(sinks).zip(status) {
                *st = s.run_rk4(*start, sink);
            }
            return;
        }
        lti::run_group(systems, starts, sinks, status)
    }
    fn modes_matrix<I: Input + ?Sized>(&self, _x0: &[f64], _input: &I) -> ModesMatrix<'_> {
        Some(Cow::Borrowed(self.a()))
    }
    fn step_source(&self, input: usize) -> Option<(StateSpace, bool)> {
        Some((self.select_inputs(&[input]).ok()?, true))
    }
    fn sample_time(&self) -> Option<f64> {
        StateSpace::sample_time(self)
    }
}

impl<D: Dynamics + ?Sized> RunRk4 for D {
    fn dims(&self) -> Dims {
        Dims::of(self.n_states(), self.n_inputs(), self.n_outputs())
    }
    fn run_rk4<I: Input + ?Sized, K: Sink>(&self, start: Start<'_, I>, sink: &mut K) -> Result<()> {
        nonlinear::run(self, start.input, start.x0, start.grid, sink)
    }
    fn modes_matrix<I: Input + ?Sized>(&self, x0: &[f64], input: &I) -> ModesMatrix<'_> {
        let mut u = vec![0.0; self.n_inputs()];
        input.eval(0.0, &mut u);
        if !u.iter().all(|v| v.is_finite()) {
            return None;
        }
        jacobian(self, 0.0, x0, &u).map(Cow::Owned)
    }
}
