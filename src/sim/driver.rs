//! The one time-loop driver of every run: the grid, the input samples, the finiteness check,
//! the decimation countdown and the recording.
//!
//! A run is a [`Stepper`] (what advances the state by one step: the LTI fast path, the
//! nonlinear RK4 stages, the exact-delay method of steps, …) driven by [`drive`] on a
//! [`Grid`]; a lane group (several LTI variants stepped in lockstep, see `sim/lti.rs`) is one
//! stepper with several lanes, driven by [`drive_lanes`] — the same loop, one result a lane.
//! The driver computes the times — `t_k = t0 + k·dt`, the last exactly `t_end` — and has the
//! stepper sample the input at `t`, `t + dt/2` and `t + dt` (reusing the sample at `t + dt` as
//! the next step's `u(t)`, so a step evaluates the input twice), and has the stepper record
//! the samples it keeps (every `sink.every()`-th step, and always the last).
//!
//! **Held inputs.** Where the input says it keeps its value
//! ([`Input::constant_until`]) over whole steps, a stepper that can use it
//! ([`Stepper::HOLDS`]) is told once ([`Stepper::hold`]) and then steps without sampling
//! ([`Stepper::advance_held`]): one input term a step instead of two evaluations and three
//! terms. Steppers give the same numbers either way (a held step is the general step with
//! equal samples), so this is speed only.
//!
//! **Finiteness.** A state that stops being finite ends the run with [`Error::Diverged`] at
//! the first step whose state is not finite. Steppers whose non-finite states stay non-finite
//! ([`Stepper::ABSORBING`], the LTI steppers and the recursions of the holds) are checked
//! every [`CHECK_EVERY`] steps and at the end; on failure the block is replayed exactly from
//! a saved state, step by step, to the first non-finite step. Other steppers, and every run
//! into a strict sink (a closure, which must not see a state past the divergence), are
//! checked after every step, inside the stepping loop, before the step's sample.

use super::grid::{Grid, index_f64};
use super::input::Input;
use super::plumbing::Sink;
use crate::error::{Error, Result};

/// Steps between two finiteness checks of an absorbing stepper: the length of a block of the
/// driver. A block costs the state's save for the replay, a pass over the state and the plan
/// of the next block, about 430 instructions (callgrind, dc motor: 6.7 a step at 64 steps a
/// block, 0.4 at 1024); the replay after a failure redoes at most this many steps, once.
pub(crate) const CHECK_EVERY: usize = 1024;

/// What advances a run by one step. Its state and its input samples live inside it, so each
/// stepper samples the input straight into the storage its arithmetic reads (the LTI fast
/// path into the vector it multiplies); the driver says when.
pub(crate) trait Stepper {
    /// Whether a non-finite state stays non-finite from step to step, so the state may be
    /// checked every few steps (with an exact replay to the first non-finite step).
    const ABSORBING: bool = false;
    /// Whether the stepper gains from held inputs ([`hold`](Self::hold)).
    const HOLDS: bool = false;
    /// Samples `u(t0)`, the start of the first step (before the first record).
    fn begin<I: Input + ?Sized>(&mut self, input: &I, t0: f64);
    /// One step from `t` to `t1 = t + dt`: samples `u(tm)` (`tm = t + dt/2`) and `u(t1)`,
    /// advances the state with `u(t)`, `u(tm)`, `u(t1)`, and keeps `u(t1)` as the next step's
    /// `u(t)` (so a step evaluates the input twice).
    fn advance<I: Input + ?Sized>(&mut self, input: &I, t: f64, tm: f64, t1: f64, dt: f64);
    /// The input keeps its value `u(t)` (the kept sample) over the next steps: prepares
    /// [`advance_held`](Self::advance_held).
    fn hold(&mut self) {}
    /// One step with the input held at the kept sample (after [`hold`](Self::hold)); the same
    /// numbers as [`advance`](Self::advance) with equal samples.
    #[inline(always)]
    fn advance_held<I: Input + ?Sized>(&mut self, input: &I, t: f64, tm: f64, t1: f64, dt: f64) {
        self.advance(input, t, tm, t1, dt)
    }
    /// Saves the state (of an absorbing stepper) for a replay.
    fn save(&mut self) {}
    /// Restores the state saved last.
    fn restore(&mut self) {}
    /// Index of the first state that is not finite, if any.
    fn first_non_finite(&self) -> Option<usize>;
    /// Whether a state of any lane is not finite (the quick test before
    /// [`first_non_finite_in`](Self::first_non_finite_in) for each lane).
    #[inline(always)]
    fn any_non_finite(&self) -> bool {
        self.first_non_finite().is_some()
    }
    /// Index of the first state of lane `lane` that is not finite, if any.
    fn first_non_finite_in(&self, lane: usize) -> Option<usize> {
        let _ = lane;
        self.first_non_finite()
    }
    /// Stops recording lane `lane` (it failed).
    fn drop_lane(&mut self, lane: usize) {
        let _ = lane;
    }
    /// Computes the outputs at the current time (state and kept input sample) and hands
    /// `(t, x, y)` to `sink` (`sink.record_lane` for each live lane of a lane group).
    fn record<S: Sink>(&mut self, sink: &mut S, t: f64);
    /// Steps `k..end` (held or not), recording on schedule when `rec` is given, checking
    /// every step when `check` is given; returns `true` when the last live lane failed. The
    /// default is the driver's loop ([`steps`]); a stepper may run the same loop on a copy of
    /// its state in local variables (registers), which the compiler cannot do for the
    /// stepper's own fields.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn run_steps<const HELD: bool, I: Input + ?Sized, S: Sink>(
        &mut self,
        input: &I,
        grid: &Grid,
        dt: f64,
        range: (usize, usize),
        rec: Option<(&mut Schedule, &mut S)>,
        check: Option<(&mut [Result<()>], &mut usize)>,
    ) -> bool
    where
        Self: Sized,
    {
        steps::<HELD, _, _, _>(self, input, grid, dt, range, rec, check)
    }
}

/// Index of the first value that is not finite; branch-free over the slice in the common case
/// (all finite, [`plumbing::maybe_not_finite`](super::plumbing::maybe_not_finite)).
#[inline(always)]
pub(crate) fn first_non_finite(x: &[f64]) -> Option<usize> {
    if super::plumbing::maybe_not_finite(x) {
        x.iter().position(|v| !v.is_finite())
    } else {
        None
    }
}

/// Runs `stepper` over `grid` under `input`, recording into `sink`.
///
/// # Errors
/// [`Error::Diverged`] (time, step, state) at the first step whose state is not finite.
#[inline(always)]
pub(crate) fn drive<K: Stepper, I: Input + ?Sized, S: Sink>(
    stepper: &mut K,
    input: &I,
    grid: &Grid,
    sink: &mut S,
) -> Result<()> {
    let mut status = [Ok(())];
    drive_lanes(stepper, input, grid, sink, &mut status);
    let [s] = status;
    s
}

/// The times of step `j`: `(t, t + dt/2, t1)`.
#[inline(always)]
pub(crate) fn times(grid: &Grid, dt: f64, j: usize) -> (f64, f64, f64) {
    let t = grid.t0 + index_f64(j) * dt;
    let t1 = if j + 1 == grid.n_steps {
        grid.t_end
    } else {
        grid.t0 + index_f64(j + 1) * dt
    };
    (t, t + 0.5 * dt, t1)
}

/// The end of the held segment starting at step `k`: the largest `J` with every step
/// `k..J` inside `[t_k, τ)` (`τ` from [`Input::constant_until`]), or `None` for not one step.
#[inline]
fn held_segment<I: Input + ?Sized>(input: &I, grid: &Grid, dt: f64, k: usize) -> Option<usize> {
    let n = grid.n_steps;
    let until = input.constant_until(grid.time(k));
    // the step's mid point and end must both lie before τ
    let fits = |j: usize| {
        let (_, tm, t1) = times(grid, dt, j);
        tm < until && t1 < until
    };
    if !fits(k) {
        return None;
    }
    if until == f64::INFINITY {
        return Some(n);
    }
    // an estimate, then exact by the grid's own times (steps k..j fit iff step j − 1 fits)
    let guess = ((until - grid.t0) / dt).floor();
    let mut j = if guess.is_finite() && guess > k as f64 {
        (guess as usize).min(n)
    } else {
        k + 1
    };
    while j > k + 1 && !fits(j - 1) {
        j -= 1;
    }
    while j < n && fits(j) {
        j += 1;
    }
    Some(j)
}

/// The recording schedule of a run: the next sample index to record (multiples of `every`,
/// and always the last step `n`).
pub(crate) struct Schedule {
    /// the index of the next sample to record
    pub next: usize,
    every: usize,
    n: usize,
}

impl Schedule {
    /// Steps between two recorded samples (1: every step is recorded).
    #[inline(always)]
    pub(crate) fn every(&self) -> usize {
        self.every
    }

    /// Moves on after the samples `..=i` were recorded one by one (`every` = 1, the
    /// schedule of a loop that records every step without consulting it).
    #[inline(always)]
    pub(crate) fn recorded_through(&mut self, i: usize) {
        debug_assert_eq!(self.every, 1);
        self.next = if i >= self.n { usize::MAX } else { i + 1 };
    }

    /// Moves on after recording sample `next`.
    #[inline(always)]
    pub(crate) fn advance(&mut self) {
        self.next = if self.next == self.n {
            usize::MAX
        } else {
            (self.next + self.every).min(self.n)
        };
    }
}

/// Steps `k..end` (held or not), recording on schedule when `rec` is given, checking every
/// step when `check` (returns `true` when the last live lane failed).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn steps<const HELD: bool, K: Stepper, I: Input + ?Sized, S: Sink>(
    stepper: &mut K,
    input: &I,
    grid: &Grid,
    dt: f64,
    (k, end): (usize, usize),
    mut rec: Option<(&mut Schedule, &mut S)>,
    check: Option<(&mut [Result<()>], &mut usize)>,
) -> bool {
    let mut check = check;
    for j in k..end {
        let (t, tm, t1) = times(grid, dt, j);
        if HELD {
            stepper.advance_held(input, t, tm, t1, dt);
        } else {
            stepper.advance(input, t, tm, t1, dt);
        }
        if let Some((status, live)) = check.as_mut()
            && stepper.any_non_finite()
            && fail_now(stepper, grid, status, live, j)
            && **live == 0
        {
            return true;
        }
        if let Some((schedule, sink)) = rec.as_mut()
            && j + 1 == schedule.next
        {
            stepper.record(*sink, t1);
            schedule.advance();
        }
    }
    false
}

/// Fails the live lanes whose state is not finite after step `j`; returns whether any was.
#[cold]
pub(crate) fn fail_now<K: Stepper>(
    stepper: &mut K,
    grid: &Grid,
    status: &mut [Result<()>],
    live: &mut usize,
    j: usize,
) -> bool {
    let mut any = false;
    for (l, s) in status.iter_mut().enumerate() {
        if s.is_ok()
            && let Some(state) = stepper.first_non_finite_in(l)
        {
            *s = Err(Error::Diverged {
                time: grid.time(j + 1),
                step: j + 1,
                state,
            });
            stepper.drop_lane(l);
            *live -= 1;
            any = true;
        }
    }
    any
}

/// Runs `stepper` (with `status.len()` lanes) over `grid`, recording into `sink`; `status[l]`
/// becomes [`Error::Diverged`] for a lane whose state stops being finite (the other lanes run
/// on). `input` plans held segments (for a lane group: the lanes' inputs as one signal).
#[inline(always)]
pub(crate) fn drive_lanes<K: Stepper, I: Input + ?Sized, S: Sink>(
    stepper: &mut K,
    input: &I,
    grid: &Grid,
    sink: &mut S,
    status: &mut [Result<()>],
) {
    if !K::ABSORBING && !K::HOLDS && status.len() == 1 {
        // nothing to plan (no held segments, a check every step): the plain loop
        status[0] = drive_each_step(stepper, input, grid, sink);
        return;
    }
    let (n, dt) = (grid.n_steps, grid.dt());
    stepper.begin(input, grid.t0);
    stepper.record(sink, grid.t0);
    let strict = sink.strict();
    let every = sink.every().max(1);
    let mut schedule = Schedule {
        next: every.min(n),
        every,
        n,
    };
    let mut live = status.len();
    let mut k = 0;
    while k < n && live > 0 {
        // a held segment, or general steps up to the next plan
        let held = if K::HOLDS {
            held_segment(input, grid, dt, k)
        } else {
            None
        };
        let seg_end = match held {
            Some(j) => {
                stepper.hold();
                j
            }
            None => n.min(k + CHECK_EVERY),
        };
        // a strict sink sees no sample past the divergence: every step checked in the loop
        // (before its sample), as for a stepper that is not absorbing
        let per_step = !K::ABSORBING || strict;
        while k < seg_end && live > 0 {
            let end = seg_end.min(k + CHECK_EVERY);
            let replay = !per_step && end - k > 1;
            if replay {
                stepper.save();
            }
            let rec = Some((&mut schedule, &mut *sink));
            let check = per_step.then_some((&mut *status, &mut live));
            let stop = match held {
                Some(_) => stepper.run_steps::<true, _, _>(input, grid, dt, (k, end), rec, check),
                None => stepper.run_steps::<false, _, _>(input, grid, dt, (k, end), rec, check),
            };
            if stop {
                return;
            }
            if !per_step
                && (0..status.len())
                    .any(|l| status[l].is_ok() && stepper.first_non_finite_in(l).is_some())
            {
                if replay {
                    // redo the block step by step to the first non-finite step of each
                    // failing lane (the other lanes repeat their numbers)
                    stepper.restore();
                    let check = Some((&mut *status, &mut live));
                    let none = None::<(&mut Schedule, &mut S)>;
                    match held {
                        Some(_) => {
                            steps::<true, _, _, _>(stepper, input, grid, dt, (k, end), none, check)
                        }
                        None => {
                            steps::<false, _, _, _>(stepper, input, grid, dt, (k, end), none, check)
                        }
                    };
                } else {
                    fail_now(stepper, grid, status, &mut live, end - 1);
                }
                if live == 0 {
                    return;
                }
            }
            k = end;
        }
    }
}

/// The plain loop of a single run of a stepper that is neither absorbing nor holds inputs
/// (nonlinear models, the delay model): every step checked, then recorded on schedule — what
/// [`drive_lanes`] does for such a stepper, without its segments and replays (measured: 164
/// instead of 217 instructions a step for the maglev, callgrind).
#[inline(always)]
fn drive_each_step<K: Stepper, I: Input + ?Sized, S: Sink>(
    stepper: &mut K,
    input: &I,
    grid: &Grid,
    sink: &mut S,
) -> Result<()> {
    let (t0, n_steps, dt) = (grid.t0, grid.n_steps, grid.dt());
    stepper.begin(input, t0);
    stepper.record(sink, t0);
    let every = sink.every().max(1);
    let mut countdown = every;
    for k in 0..n_steps {
        let t = t0 + index_f64(k) * dt;
        let t1 = if k + 1 == n_steps {
            grid.t_end
        } else {
            t0 + index_f64(k + 1) * dt
        };
        stepper.advance(input, t, t + 0.5 * dt, t1, dt);
        if let Some(state) = stepper.first_non_finite() {
            return Err(Error::Diverged {
                time: t1,
                step: k + 1,
                state,
            });
        }
        countdown -= 1;
        if countdown == 0 || k + 1 == n_steps {
            stepper.record(sink, t1);
            countdown = every;
        }
    }
    Ok(())
}
