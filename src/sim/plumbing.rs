//! Private plumbing of the run surface: the sink a run writes into, the part of a run that
//! does not depend on where its samples go, and the sealed traits behind [`Simulate`] and
//! [`Destination`](super::record::Destination). The items are `pub` only so the sealed public
//! traits may name them; this module is not reachable from outside the crate.
//!
//! [`Simulate`]: super::system::Simulate

use super::grid::Grid;
use super::input::Input;
use super::stability::ModesMatrix;
use crate::error::Result;
use crate::ss::StateSpace;

/// Receives the recorded samples of a run (a response being filled, or a closure).
pub trait Sink {
    /// Steps between recorded samples (>= 1); the last sample is always recorded.
    fn every(&self) -> usize;
    /// One recorded sample.
    fn record(&mut self, t: f64, x: &[f64], y: &[f64]);
}

/// Runs a system into a sink (the part of a run that does not depend on the destination).
pub trait Runner {
    /// Runs, handing every recorded sample to `sink`.
    fn run<K: Sink>(self, sink: &mut K) -> Result<()>;
}

/// The shape of what a run records: states, outputs, and the grid.
#[derive(Debug, Clone, Copy)]
pub struct Shape {
    pub n_states: usize,
    pub n_outputs: usize,
    pub grid: Grid,
}

/// What a destination does with a run (sealed: the destinations of `record` only).
pub trait Destination {
    /// What the run returns: a `Response` or `()`.
    type Output;
    /// Makes the sink for `shape`, runs `runner` into it, returns the output.
    fn receive<R: Runner>(self, every: usize, shape: Shape, runner: R) -> Result<Self::Output>;
}

/// The sizes of a system: states, inputs, outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dims {
    /// Number of states n.
    pub n: usize,
    /// Number of inputs m.
    pub m: usize,
    /// Number of outputs p.
    pub p: usize,
}

impl Dims {
    /// `n` states, `m` inputs, `p` outputs.
    pub fn of(n: usize, m: usize, p: usize) -> Dims {
        Dims { n, m, p }
    }
}

/// A validated run: the input, the initial state (of the system's length, finite) and the
/// grid.
pub struct Start<'a, I: ?Sized> {
    /// The input signal (as many values as the system has inputs).
    pub input: &'a I,
    /// The initial state.
    pub x0: &'a [f64],
    /// The grid.
    pub grid: &'a Grid,
}

/// The sealed part of [`Simulate`](super::system::Simulate): sizes, and a run with RK4.
pub trait RunRk4 {
    /// The system's sizes.
    fn dims(&self) -> Dims;
    /// Runs with RK4 from `start` into `sink`.
    fn run_rk4<I: Input + ?Sized, K: Sink>(&self, start: Start<'_, I>, sink: &mut K) -> Result<()>;
    /// The matrix whose eigenvalues are the system's modes at the start of a run from `x0`
    /// under `input` (`A`; the Jacobian `∂f/∂x` at `(0, x0, u(0))`); `None` when it is not
    /// finite.
    fn modes_matrix<I: Input + ?Sized>(&self, x0: &[f64], input: &I) -> ModesMatrix<'_>;
    /// Checks a run's step `h` against RK4's stability region (see
    /// [`stability`](super::stability)); delay models check their inner step in their run.
    ///
    /// # Errors
    /// [`Error::UnstableStep`](crate::Error::UnstableStep).
    fn check_step<I: Input + ?Sized>(&self, h: f64, x0: &[f64], input: &I) -> Result<()> {
        match self.modes_matrix(x0, input) {
            Some(m) => super::stability::check_step(h, &m),
            None => Ok(()),
        }
    }
    /// The LTI model whose dc gain is the steady state of a step on `input`, and whether its
    /// poles are the system's (`None` for nonlinear models: no dc gain).
    fn step_source(&self, input: usize) -> Option<(StateSpace, bool)> {
        let _ = input;
        None
    }
}
