//! Where the samples of a run go: [`Record`].
//!
//! A run's samples `(t, x, y)` go to one destination, chosen by the last argument of the run:
//!
//! | destination | made by | the run returns |
//! |---|---|---|
//! | a new [`Response`] | [`Record::all()`], [`Record::every(k)`](Record::every) | `Response` |
//! | an existing [`Response`], its storage reused | [`.reuse(&mut r)`](Record::reuse) | `()` |
//! | a closure `FnMut(t, x, y)`, nothing stored | [`.stream(f)`](Record::stream) | `()` |
//!
//! `every(k)` keeps samples 0, k, 2k, … and always the last one, so a long run needs little
//! memory; the step is unchanged. Streaming keeps memory O(1) in the number of steps.
//!
//! ```
//! use dynsys::prelude::*;
//! let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
//! let sim = Rk4::new(0.01)?;
//! let u = StepInput::unit();
//! let r = sim.run(&g, &u, &[0.0], 1.0, Record::every(30))?;     // 100 steps
//! assert_eq!(r.times(), &[0.0, 0.3, 0.6, 0.9, 1.0][..]);
//! let mut reused = Response::default();
//! sim.run(&g, &u, &[0.0], 1.0, Record::all().reuse(&mut reused))?;
//! assert_eq!(reused.n_samples(), 101);
//! let mut peak = 0.0f64;
//! sim.run(&g, &u, &[0.0], 1.0, Record::all().stream(|_t, _x, y| peak = peak.max(y[0])))?;
//! assert_eq!(peak, reused.output(0)[100]);
//! # Ok::<(), dynsys::Error>(())
//! ```

use super::plumbing::{self, Runner, Shape, Sink};
use super::response::Response;
use crate::error::{Error, Result};

/// Where the samples of a run go, and which of them are kept (see the [module docs](self)).
#[derive(Debug)]
pub struct Record<D = NewResponse> {
    pub(crate) every: usize,
    pub(crate) dest: D,
}

/// Destination: a new [`Response`] (made by [`Record::all`] and [`Record::every`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NewResponse;

/// Destination: an existing [`Response`] whose storage is reused (made by [`Record::reuse`]).
#[derive(Debug)]
pub struct Reuse<'a>(&'a mut Response);

/// Destination: a closure called with `(t, x, y)` at every kept sample (made by
/// [`Record::stream`]).
pub struct Stream<F>(F);

impl<F> std::fmt::Debug for Stream<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Stream(..)")
    }
}

impl Record<NewResponse> {
    /// Every sample, into a new [`Response`].
    pub fn all() -> Record<NewResponse> {
        Record {
            every: 1,
            dest: NewResponse,
        }
    }

    /// Every `k`-th sample (samples 0, k, 2k, … and always the last one), into a new
    /// [`Response`]. `k = 0` is refused by the run ([`Error::InvalidParameter`]).
    pub fn every(k: usize) -> Record<NewResponse> {
        Record {
            every: k,
            dest: NewResponse,
        }
    }

    /// The same samples into `response`, reusing its storage (no allocation when it already
    /// has room, e.g. from a previous run of the same size). On error its contents are
    /// unspecified.
    pub fn reuse(self, response: &mut Response) -> Record<Reuse<'_>> {
        Record {
            every: self.every,
            dest: Reuse(response),
        }
    }

    /// The same samples handed to `f(t, x, y)` instead of being stored (memory O(1) in the
    /// number of steps).
    pub fn stream<F: FnMut(f64, &[f64], &[f64])>(self, f: F) -> Record<Stream<F>> {
        Record {
            every: self.every,
            dest: Stream(f),
        }
    }
}

impl<D> Record<D> {
    /// The decimation: every `k`-th sample is kept (1 = every sample).
    pub fn kept_every(&self) -> usize {
        self.every
    }

    /// Refuses a decimation of 0.
    pub(crate) fn check(&self) -> Result<()> {
        if self.every == 0 {
            return Err(Error::InvalidParameter {
                name: "decimation k of Record::every".into(),
                value: 0.0,
                reason: "must keep every k-th sample with k >= 1".into(),
            });
        }
        Ok(())
    }
}

/// A destination of a run's samples (a new or reused [`Response`], or a closure); see
/// [`Record`]. Sealed: implemented by this module's destinations only.
pub trait Destination: plumbing::Destination {}
impl<T: plumbing::Destination> Destination for T {}

impl plumbing::Destination for NewResponse {
    type Output = Response;
    fn receive<R: Runner>(self, every: usize, shape: Shape, runner: R) -> Result<Response> {
        let mut r = Response::default();
        Reuse(&mut r).receive(every, shape, runner)?;
        Ok(r)
    }
}

impl plumbing::Destination for Reuse<'_> {
    type Output = ();
    fn receive<R: Runner>(self, every: usize, shape: Shape, runner: R) -> Result<()> {
        let ns = shape.grid.n_recorded(every);
        let sizes = (shape.n_states, shape.n_outputs, ns, every);
        self.0.record_with(sizes, |rec| runner.run(rec))
    }
}

/// An observer called with `(t, x, y)` at every recorded sample; it notes the first output
/// sample that is not finite (the run then ends with an error).
struct Observer<F> {
    every: usize,
    f: F,
    bad: Option<(usize, f64, f64)>,
}

impl<F: FnMut(f64, &[f64], &[f64])> Sink for Observer<F> {
    fn every(&self) -> usize {
        self.every
    }
    #[inline(always)]
    fn record(&mut self, t: f64, x: &[f64], y: &[f64]) {
        // (the arithmetic test first: `bad` sits in memory, which the closure's stores might
        // change, and testing it first reloads it every sample)
        if plumbing::maybe_not_finite(y) && self.bad.is_none() {
            self.bad = plumbing::first_not_finite(t, y);
        }
        (self.f)(t, x, y)
    }
}

impl<F: FnMut(f64, &[f64], &[f64])> plumbing::Destination for Stream<F> {
    type Output = ();
    fn receive<R: Runner>(self, every: usize, _shape: Shape, runner: R) -> Result<()> {
        let mut obs = Observer {
            every,
            f: self.0,
            bad: None,
        };
        runner.run(&mut obs)?;
        match obs.bad {
            Some((i, t, v)) => Err(super::response::non_finite_output(i, t, v)),
            None => Ok(()),
        }
    }
}

impl<D: Destination> Record<D> {
    /// Runs `runner` into this destination.
    pub(crate) fn receive<R: Runner>(self, shape: Shape, runner: R) -> Result<D::Output> {
        self.check()?;
        self.dest.receive(self.every, shape, runner)
    }
}
