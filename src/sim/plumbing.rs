//! Private plumbing of the run surface: the sink a run writes into, the part of a run that
//! does not depend on where its samples go, and the sealed traits behind [`Simulate`] and
//! [`Destination`](super::record::Destination). The items are `pub` only so the sealed public
//! traits may name them; this module is not reachable from outside the crate.
//!
//! [`Simulate`]: super::system::Simulate

use std::borrow::Cow;

use nalgebra::DMatrix;

use super::grid::Grid;
use super::input::Input;
use crate::error::Result;
use crate::ss::StateSpace;

/// The matrix whose eigenvalues are a system's modes, borrowed for LTI models.
pub type ModesMatrix<'a> = Option<Cow<'a, DMatrix<f64>>>;

/// Receives the recorded samples of a run (a response being filled, or a closure).
pub trait Sink {
    /// Steps between recorded samples (>= 1); the last sample is always recorded.
    fn every(&self) -> usize;
    /// One recorded sample.
    fn record(&mut self, t: f64, x: &[f64], y: &[f64]);
    /// Whether every sample it receives must have a finite state (a closure sees what it is
    /// handed; a response that a failed run leaves unspecified may receive a few samples
    /// past the divergence, which lets the driver check the state every few steps instead of
    /// every step).
    fn strict(&self) -> bool {
        true
    }
    /// The storage of a sink that stores its samples (a response), for a stepping loop that
    /// writes a stretch of samples into it itself and then says how many
    /// ([`stored`](Self::stored)); `None` (the default) for the others.
    #[inline(always)]
    fn storage(&mut self) -> Option<Storage<'_>> {
        None
    }
    /// `count` samples were written into [`storage`](Self::storage) from its `next` on.
    #[inline(always)]
    fn stored(&mut self, count: usize) {
        let _ = count;
    }
    /// One recorded sample of lane `lane` of a lane group (the sink of one lane, or the sinks
    /// of a group, one per lane).
    #[inline(always)]
    fn record_lane(&mut self, lane: usize, t: f64, x: &[f64], y: &[f64]) {
        let _ = lane;
        self.record(t, x, y)
    }
}

/// The storage of a sink that stores its samples ([`Sink::storage`]): times, states and
/// outputs, each state and output a row of `ns` samples.
pub struct Storage<'a> {
    /// sample times (`ns`)
    pub t: &'a mut [f64],
    /// states, row after row (`n · ns`)
    pub x: &'a mut [f64],
    /// outputs, row after row (`p · ns`)
    pub y: &'a mut [f64],
    /// samples a row
    pub ns: usize,
    /// the number of the next sample (the samples before it are recorded)
    pub next: usize,
}

impl<'a> Storage<'a> {
    /// The samples `first..first + len`: their times and their state and output rows, each
    /// `len` long, for a loop that writes them itself (sliced once: the loop holds their
    /// addresses in registers and tests no bounds). `None` when the storage is not at sample
    /// `first` (its `next`), or has not the room or `N` state and `P` output rows.
    #[inline(always)]
    pub(crate) fn stretch<const N: usize, const P: usize>(
        self,
        first: usize,
        len: usize,
    ) -> Option<Stretch<'a, N, P>> {
        let (ns, end) = (self.ns, first.checked_add(len)?);
        if self.next != first || ns == 0 {
            return None;
        }
        let t = self.t.get_mut(first..end)?;
        let x: [&mut [f64]; N] = rows(self.x, ns, first, end);
        let y: [&mut [f64]; P] = rows(self.y, ns, first, end);
        if x.iter().chain(&y).any(|r| r.len() != len) {
            return None;
        }
        Some(Stretch { t, x, y })
    }
}

/// The columns `first..end` of the first `R` rows of `ns` values in `v` (empty past its
/// rows).
#[inline(always)]
fn rows<const R: usize>(v: &mut [f64], ns: usize, first: usize, end: usize) -> [&mut [f64]; R] {
    let mut it = v.chunks_exact_mut(ns);
    std::array::from_fn(|_| {
        it.next()
            .and_then(|r| r.get_mut(first..end))
            .unwrap_or_default()
    })
}

/// A stretch of samples of a [`Storage`] ([`Storage::stretch`]).
pub(crate) struct Stretch<'a, const N: usize, const P: usize> {
    /// their times
    pub t: &'a mut [f64],
    /// their states, a row a state
    pub x: [&'a mut [f64]; N],
    /// their outputs, a row an output
    pub y: [&'a mut [f64]; P],
}

impl<const N: usize, const P: usize> Stretch<'_, N, P> {
    /// Writes sample `i` of the stretch: its time, state and outputs.
    #[inline(always)]
    pub fn put(&mut self, i: usize, t: f64, x: [f64; N], y: [f64; P]) {
        self.t[i] = t;
        for (r, v) in self.x.iter_mut().zip(x) {
            r[i] = v;
        }
        for (r, v) in self.y.iter_mut().zip(y) {
            r[i] = v;
        }
    }
}

/// Whether some value of `y` may not be finite: `v − v` is 0 for a finite `v` and NaN for ±∞
/// and NaN, summed branch-free (one subtraction and one addition a value, where a test of the
/// exponent bits moves each value into an integer register). Exact: a sum of zeros and NaNs,
/// from −0 (the identity of +, so the compiler drops the first addition), tested for NaN by
/// one self-comparison.
#[inline(always)]
#[allow(clippy::eq_op)] // v − v is the test (0 or NaN)
pub(crate) fn maybe_not_finite(y: &[f64]) -> bool {
    y.iter().fold(-0.0, |d, v| d + (v - v)).is_nan()
}

/// The first value of the sample `y` at `t` that is not finite, as `(index, t, value)` (the
/// rare path of [`maybe_not_finite`]; inlined, as a call inside a stepping loop makes the
/// compiler keep the loop's state in memory across it).
#[inline(always)]
pub(crate) fn first_not_finite(t: f64, y: &[f64]) -> Option<(usize, f64, f64)> {
    y.iter().position(|v| !v.is_finite()).map(|i| (i, t, y[i]))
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
#[derive(Debug)]
pub struct Start<'a, I: ?Sized> {
    /// The input signal (as many values as the system has inputs).
    pub input: &'a I,
    /// The initial state.
    pub x0: &'a [f64],
    /// The grid.
    pub grid: &'a Grid,
}

impl<I: ?Sized> Clone for Start<'_, I> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<I: ?Sized> Copy for Start<'_, I> {}

/// The sealed part of [`Simulate`](super::system::Simulate): sizes, and a run with RK4.
pub trait RunRk4 {
    /// The system's sizes.
    fn dims(&self) -> Dims;
    /// Runs with RK4 from `start` into `sink`.
    fn run_rk4<I: Input + ?Sized, K: Sink>(&self, start: Start<'_, I>, sink: &mut K) -> Result<()>;
    /// How many variants of this system's kind run together (lanes of an LTI model, 1 else).
    fn group_width(&self) -> usize {
        1
    }
    /// The matrix whose eigenvalues are the system's modes at the start of a run from `x0`
    /// under `input` (`A`; the Jacobian `∂f/∂x` at `(0, x0, u(0))`); `None` when it is not
    /// finite.
    fn modes_matrix<I: Input + ?Sized>(&self, x0: &[f64], input: &I) -> ModesMatrix<'_>;
    /// True for a model that checks its step against RK4's stability region in its run (the
    /// delay model, at its inner step); otherwise RK4 checks the step on
    /// [`modes_matrix`](Self::modes_matrix) before the run (see [`stability`](super::stability)).
    fn checks_own_step(&self) -> bool {
        false
    }
    /// The LTI model whose dc gain is the steady state of a step on `input`, and whether its
    /// poles are the system's (`None` for nonlinear models: no dc gain).
    fn step_source(&self, input: usize) -> Option<(StateSpace, bool)> {
        let _ = input;
        None
    }
    /// `Some(Ts)` for a discrete-time model (which runs its own recursion on the grid of its
    /// samples, whatever the integrator), `None` for a continuous one.
    fn sample_time(&self) -> Option<f64> {
        None
    }
    /// Runs the variants `systems[i]` from `starts[i]` (validated, on one grid) into
    /// `sinks[i]`, `status[i]` their results: one after the other by default; LTI models of
    /// equal size in lanes (`sim/lanes.rs`), with the numbers of their single runs.
    fn run_rk4_group<I: Input + ?Sized, K: Sink>(
        systems: &[&Self],
        starts: &[Start<'_, I>],
        sinks: &mut [K],
        status: &mut [Result<()>],
    ) {
        for (((s, start), sink), st) in systems.iter().zip(starts).zip(sinks).zip(status) {
            *st = s.run_rk4(*start, sink);
        }
    }
}

/// The sinks of a lane group, one a lane: lane `l`'s samples go to `sinks[l]`.
pub struct LaneSinks<'a, K>(pub &'a mut [K]);

impl<K: Sink> Sink for LaneSinks<'_, K> {
    fn every(&self) -> usize {
        self.0.first().map_or(1, |k| k.every())
    }
    fn strict(&self) -> bool {
        self.0.iter().any(|k| k.strict())
    }
    fn record(&mut self, t: f64, x: &[f64], y: &[f64]) {
        self.record_lane(0, t, x, y)
    }
    #[inline(always)]
    fn record_lane(&mut self, lane: usize, t: f64, x: &[f64], y: &[f64]) {
        if let Some(k) = self.0.get_mut(lane) {
            k.record(t, x, y);
        }
    }
}

/// The sealed part of [`Simulator`](super::simulator::Simulator): how one simulation method
/// (RK4, the exact holds) runs a system of type `S`.
pub trait Method<S: ?Sized> {
    /// The system's sizes.
    fn dims(&self, system: &S) -> Dims;
    /// The grid of a run from 0 to `t_end`: the method's step for continuous models, the
    /// model's samples for discrete ones.
    fn grid(&self, system: &S, t_end: f64) -> Result<Grid>;
    /// Runs from `start` (validated) into `sink`.
    fn run_start<I: Input + ?Sized, K: Sink>(
        &self,
        system: &S,
        start: Start<'_, I>,
        sink: &mut K,
    ) -> Result<()>;
    /// Checks a run before it starts, beyond its sizes: RK4 checks its step against its
    /// stability region (see [`stability`](super::stability)); the exact holds have no limit.
    ///
    /// # Errors
    /// [`Error::UnstableStep`](crate::Error::UnstableStep).
    fn check_run<I: Input + ?Sized>(
        &self,
        system: &S,
        grid: &Grid,
        x0: &[f64],
        input: &I,
    ) -> Result<()> {
        let _ = (system, grid, x0, input);
        Ok(())
    }
    /// The LTI model whose dc gain is the steady state of a step on `input`, and whether its
    /// poles are the system's (`None` for nonlinear models: no dc gain).
    fn step_source(&self, system: &S, input: usize) -> Option<(StateSpace, bool)> {
        let _ = (system, input);
        None
    }
}
