//! Many runs at once on rayon's thread pool (feature `rayon`): one result per variant, in the
//! order of the variants.
//!
//! [`Rk4::run_batch`] runs variants of one system — the same input and initial state for all,
//! or one each with [`Each`] — on one time grid; where the samples go is again the last
//! argument:
//!
//! | destination | made by | `run_batch` returns |
//! |---|---|---|
//! | a new [`Response`] per variant | [`Record::all()`], [`Record::every(k)`](Record::every) | `Vec<Result<Response>>` |
//! | existing responses, reused | [`.reuse_each(&mut v)`](Record::reuse_each) | `Vec<Result<()>>` |
//! | one summary value per variant | [`.summary(f)`](Record::summary) | `Vec<Result<R>>` |
//! | a closure `f(variant, t, x, y)`, nothing stored | [`.stream_each(f)`](Record::stream_each) | `Vec<Result<()>>` |
//!
//! **Lanes.** Continuous LTI variants ([`StateSpace`](crate::StateSpace)) of equal sizes with
//! 1–4 states run several in lockstep, one lane each of the fixed-size stepper (4 or 8 lanes, as fill the
//! vector registers the build targets: build with `RUSTFLAGS="-C target-cpu=native"` for the
//! widest the machine has), so a core steps several variants for little more than the cost
//! of one: a single run of a small model is a chain of dependent multiply-adds that leaves most
//! of the core idle. Each lane does the operations of its single run in the same order, so a
//! variant's results are those of [`Rk4::run`], bit for bit, whatever its neighbours; a
//! variant that diverges fails alone. Other systems (larger models, where a single run already
//! has several independent row sums and lanes measured slower; discrete-time models, on their
//! own samples; nonlinear models) run one by one.
//!
//! Nonlinear models have no lanes: a lane group of a [`Dynamics`](super::Dynamics) model
//! would evaluate its `derivatives` once on a vector of lanes, a [`Scalar`](super::Scalar)
//! made of several numbers. But `Scalar` is num-dual's `DualNum`, whose real part (`re()`)
//! and comparisons are those of one number: a model that branches on its state (a
//! saturation, a dead zone, `if x[0].re() > 0.0`) would take the first lane's branch in every
//! lane, silently; branch-free models written with selects instead would make the trait
//! harder to implement, which it must not be. Batches of nonlinear variants run one variant
//! a task, as many at once as the pool has threads.
//!
//! Runs go to the current rayon pool; to choose the number of threads, run inside
//! `rayon::ThreadPoolBuilder::new().num_threads(k).build()?.install(|| ...)`.

use rayon::prelude::*;

use super::grid::Grid;
use super::plumbing::Method;
use super::plumbing::{self, Sink, Start};
use super::record::{NewResponse, Record};
use super::response::non_finite_output;
use super::simulator::{blame_the_input, check_dims, check_input_at};
use super::{Input, Response, Rk4, Simulate};
use crate::error::{Error, Result};
use sealed::Batch;

/// One value per variant of a batch: `Each(&inputs)` gives variant `i` the input `inputs[i]`,
/// `Each(&x0s)` the initial state `x0s[i]` (in place of one input or one initial state for
/// all).
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::sim::Each;
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let models = vec![g.clone(), g.clone(), g];
/// let steps = [0.5, 1.0, 2.0].map(|a| StepInput { amplitude: a, start: 0.0 });
/// let x0s = [[0.0], [1.0], [2.0]];
/// let finals = Rk4::new(1e-3)?.run_batch(&models, Each(&steps), Each(&x0s), 1.0,
///     Record::every(1000).summary(|r| *r.output(0).last().unwrap()));
/// // x(1) = a (1 − e⁻¹) + x0 e⁻¹
/// let e = (-1.0f64).exp();
/// for ((f, a), x0) in finals.iter().zip([0.5, 1.0, 2.0]).zip([0.0, 1.0, 2.0]) {
///     assert!((f.as_ref().unwrap() - (a * (1.0 - e) + x0 * e)).abs() < 1e-12);
/// }
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Each<'a, T>(pub &'a [T]);

/// Batch destination: existing responses, one per variant (made by [`Record::reuse_each`]).
#[derive(Debug)]
pub struct ReuseEach<'a>(&'a mut Vec<Response>);

/// Batch destination: a summary value per variant, computed from its response by a closure
/// (made by [`Record::summary`]).
pub struct Summary<F>(F);

/// Batch destination: a closure called with `(variant, t, x, y)` at every kept sample of every
/// variant (made by [`Record::stream_each`]).
pub struct StreamEach<F>(F);

impl<F> std::fmt::Debug for Summary<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Summary(..)")
    }
}

impl<F> std::fmt::Debug for StreamEach<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("StreamEach(..)")
    }
}

impl Record<NewResponse> {
    /// For [`Rk4::run_batch`]: the samples of variant `i` into `responses[i]` (the vector is
    /// resized to the number of variants), reusing their storage.
    pub fn reuse_each(self, responses: &mut Vec<Response>) -> Record<ReuseEach<'_>> {
        Record {
            every: self.every,
            dest: ReuseEach(responses),
        }
    }

    /// For [`Rk4::run_batch`]: keep only `f(&response)` of every variant. Each worker thread
    /// reuses a few responses (one per lane), so the batch needs memory for a few responses,
    /// not for all of them, and stays in cache (a sweep over 1000 variants of 10⁴ steps stores
    /// 400 MB when every response is kept, and then runs at memory speed). Keep only the
    /// samples the summary reads: `Record::every(n_steps)` for final values.
    pub fn summary<R: Send, F: Fn(&Response) -> R + Sync>(self, f: F) -> Record<Summary<F>> {
        Record {
            every: self.every,
            dest: Summary(f),
        }
    }

    /// For [`Rk4::run_batch`]: hand every kept sample of variant `i` to `f(i, t, x, y)`,
    /// storing nothing (called from the pool's threads, several variants at a time; the
    /// samples of one variant come in order). A variant's samples are all finite: one that
    /// diverges stops before its first non-finite state, with its error in its place.
    pub fn stream_each<F: Fn(usize, f64, &[f64], &[f64]) + Sync>(
        self,
        f: F,
    ) -> Record<StreamEach<F>> {
        Record {
            every: self.every,
            dest: StreamEach(f),
        }
    }
}

pub(crate) mod sealed {
    use super::*;

    /// The inputs of a batch: one for all (`&input`) or one each ([`Each`]).
    pub trait Inputs: Sync {
        /// The signal type.
        type Signal: Input + Sync + ?Sized;
        /// Variant `i`'s input (`None` past the end of an [`Each`]).
        fn get(&self, i: usize) -> Option<&Self::Signal>;
        /// How many there are (`None`: one for all).
        fn count(&self) -> Option<usize>;
    }

    impl<I: Input + Sync + ?Sized> Inputs for &I {
        type Signal = I;
        fn get(&self, _i: usize) -> Option<&I> {
            Some(*self)
        }
        fn count(&self) -> Option<usize> {
            None
        }
    }

    impl<I: Input + Sync> Inputs for Each<'_, I> {
        type Signal = I;
        fn get(&self, i: usize) -> Option<&I> {
            self.0.get(i)
        }
        fn count(&self) -> Option<usize> {
            Some(self.0.len())
        }
    }

    /// The initial states of a batch: one for all (`&x0`) or one each ([`Each`]).
    pub trait States: Sync {
        /// Variant `i`'s initial state (`None` past the end of an [`Each`]).
        fn get(&self, i: usize) -> Option<&[f64]>;
        /// How many there are (`None`: one for all).
        fn count(&self) -> Option<usize>;
    }

    impl<T: AsRef<[f64]> + Sync + ?Sized> States for &T {
        fn get(&self, _i: usize) -> Option<&[f64]> {
            Some((*self).as_ref())
        }
        fn count(&self) -> Option<usize> {
            None
        }
    }

    impl<T: AsRef<[f64]> + Sync> States for Each<'_, T> {
        fn get(&self, i: usize) -> Option<&[f64]> {
            self.0.get(i).map(|x| x.as_ref())
        }
        fn count(&self) -> Option<usize> {
            Some(self.0.len())
        }
    }

    /// The part of a batch shared by its variants.
    pub struct Batch<'a, S, V, X> {
        /// the integrator (its run checks: the step against RK4's stability region)
        pub(crate) sim: Rk4,
        pub(crate) systems: &'a [S],
        pub(crate) inputs: V,
        pub(crate) x0: X,
        /// the grid of the continuous variants, or why there is none
        pub(crate) grid: Result<Grid>,
        /// the end time (discrete variants run on their own samples up to it)
        pub(crate) t_end: f64,
        pub(crate) every: usize,
    }

    impl<S: Simulate + Sync, V: Inputs, X: States> Batch<'_, S, V, X> {
        /// The validated start of variant `i`, or its error.
        fn start<'b>(&'b self, i: usize, grid: &'b Grid) -> Result<Start<'b, V::Signal>> {
            let n_variants = self.systems.len();
            let count_error = |what: &str, count: usize| Error::DimensionMismatch {
                what: format!("{what} per variant (Each: one per system)"),
                expected: (n_variants, 1),
                found: (count, 1),
            };
            if let Some(c) = self.inputs.count().filter(|c| *c != n_variants) {
                return Err(count_error("inputs", c));
            }
            if let Some(c) = self.x0.count().filter(|c| *c != n_variants) {
                return Err(count_error("initial states", c));
            }
            let (input, x0) = match (self.inputs.get(i), self.x0.get(i)) {
                (Some(u), Some(x)) => (u, x),
                _ => unreachable!("counts checked"),
            };
            let system = &self.systems[i];
            let dims = system.dims();
            // the checks of a single run (Simulator::run), so a variant fails as it would alone
            check_dims(dims.n, dims.m, input.n_inputs(), x0)?;
            input.check()?;
            check_input_at(input, dims.m, 0.0)?;
            Method::<S>::check_run(&self.sim, system, grid, x0, input)?;
            Ok(Start { input, x0, grid })
        }

        /// The grid of variant `i`: the batch's, or a discrete model's own samples.
        fn grid_of(&self, i: usize) -> Result<Grid> {
            let grid = self.grid.clone()?;
            match self.systems[i].sample_time() {
                Some(ts) => Grid::sampled(ts, 0.0, self.t_end),
                None => Ok(grid),
            }
        }

        /// The number of variants a task runs: the lane width of the first system (so a
        /// task's responses stay few and in cache), at least 1.
        pub(crate) fn chunk(&self) -> usize {
            self.systems.first().map_or(1, |s| s.group_width()).max(1)
        }

        /// Runs variants `first..first + sinks.len()` into `sinks` (lane groups where the
        /// system has them), one result each.
        pub(crate) fn run_chunk<K: Sink>(&self, first: usize, sinks: &mut [K]) -> Vec<Result<()>> {
            let len = sinks.len();
            let grids: Vec<Result<Grid>> = (first..first + len).map(|i| self.grid_of(i)).collect();
            let mut status: Vec<Result<()>> = Vec::with_capacity(len);
            let starts: Vec<Result<Start<'_, V::Signal>>> = grids
                .iter()
                .enumerate()
                .map(|(k, g)| match g {
                    Ok(g) => self.start(first + k, g),
                    Err(e) => Err(e.clone()),
                })
                .collect();
            // the valid variants, in runs of consecutive ones
            let mut k = 0;
            while k < len {
                let run = starts[k..].iter().take_while(|s| s.is_ok()).count();
                if run == 0 {
                    status.push(Err(starts[k].as_ref().err().cloned().expect("an error")));
                    k += 1;
                    continue;
                }
                let systems: Vec<&S> = self.systems[first + k..first + k + run].iter().collect();
                let group: Vec<Start<'_, V::Signal>> = starts[k..k + run]
                    .iter()
                    .map(|s| *s.as_ref().expect("valid"))
                    .collect();
                let mut out = vec![Ok(()); run];
                S::run_rk4_group(&systems, &group, &mut sinks[k..k + run], &mut out);
                // a variant that diverged through its input blames the input, as a single run
                status.extend(out.into_iter().zip(&group).map(|(r, st)| {
                    r.map_err(|e| blame_the_input(e, st.input, st.input.n_inputs(), st.grid))
                }));
                k += run;
            }
            status
        }

        /// What variant `i` records: `(n, p, samples, every)`.
        pub(crate) fn sizes(&self, i: usize) -> (usize, usize, usize, usize) {
            let d = self.systems[i].dims();
            let ns = self.grid_of(i).map_or(1, |g| g.n_recorded(self.every));
            (d.n, d.p, ns, self.every)
        }
    }

    /// What a batch destination does with the variants (sealed).
    pub trait BatchDestination {
        /// One result per variant.
        type Output;
        /// Runs every variant of `batch`.
        fn run_all<S: Simulate + Sync, V: Inputs, X: States>(
            self,
            batch: Batch<'_, S, V, X>,
        ) -> Self::Output;
    }
}

/// A destination of [`Rk4::run_batch`] (see the [module docs](self)). Sealed.
pub trait BatchDestination: sealed::BatchDestination {}
impl<T: sealed::BatchDestination> BatchDestination for T {}

/// The inputs of [`Rk4::run_batch`]: `&input` (one for all) or [`Each`]`(&inputs)`. Sealed.
pub trait BatchInputs: sealed::Inputs {}
impl<T: sealed::Inputs> BatchInputs for T {}

/// The initial states of [`Rk4::run_batch`]: `&x0` (one for all) or [`Each`]`(&x0s)`. Sealed.
pub trait BatchStates: sealed::States {}
impl<T: sealed::States> BatchStates for T {}

/// Runs `batch` in tasks of `chunk()` variants, each recorded into fresh or reused responses
/// `responses(task)`, handing each task's responses and results to `done`.
fn chunked<S, V, X, R, F>(b: &Batch<'_, S, V, X>, task: F) -> Vec<R>
where
    S: Simulate + Sync,
    V: sealed::Inputs,
    X: sealed::States,
    R: Send,
    F: Fn(usize, usize) -> Vec<R> + Sync,
{
    let (n, chunk) = (b.systems.len(), b.chunk());
    (0..n.div_ceil(chunk))
        .into_par_iter()
        .flat_map_iter(|c| {
            let first = c * chunk;
            task(first, chunk.min(n - first))
        })
        .collect()
}

impl sealed::BatchDestination for NewResponse {
    type Output = Vec<Result<Response>>;
    fn run_all<S: Simulate + Sync, V: sealed::Inputs, X: sealed::States>(
        self,
        b: Batch<'_, S, V, X>,
    ) -> Self::Output {
        chunked(&b, |first, len| {
            let mut rs: Vec<Response> = (0..len).map(|_| Response::default()).collect();
            let status = Response::record_many(
                &mut rs,
                |k| b.sizes(first + k),
                |recs| b.run_chunk(first, recs),
            );
            rs.into_iter()
                .zip(status)
                .map(|(r, s)| s.map(|()| r))
                .collect()
        })
    }
}

impl sealed::BatchDestination for ReuseEach<'_> {
    type Output = Vec<Result<()>>;
    fn run_all<S: Simulate + Sync, V: sealed::Inputs, X: sealed::States>(
        self,
        b: Batch<'_, S, V, X>,
    ) -> Self::Output {
        let n = b.systems.len();
        self.0.resize_with(n, Response::default);
        let chunk = b.chunk();
        self.0
            .par_chunks_mut(chunk)
            .enumerate()
            .flat_map_iter(|(c, rs)| {
                let first = c * chunk;
                Response::record_many(rs, |k| b.sizes(first + k), |recs| b.run_chunk(first, recs))
            })
            .collect()
    }
}

impl<R: Send, F: Fn(&Response) -> R + Sync> sealed::BatchDestination for Summary<F> {
    type Output = Vec<Result<R>>;
    fn run_all<S: Simulate + Sync, V: sealed::Inputs, X: sealed::States>(
        self,
        b: Batch<'_, S, V, X>,
    ) -> Self::Output {
        let (n, chunk) = (b.systems.len(), b.chunk());
        let tasks = n.div_ceil(chunk);
        // at most ~4 runs of tasks a thread, so few sets of responses are made (each first
        // run into one pays for fresh pages) and the load still balances
        let min_len = tasks.div_ceil(4 * rayon::current_num_threads()).max(1);
        let f = &self.0;
        (0..tasks)
            .into_par_iter()
            .with_min_len(min_len)
            .map_init(
                || -> Vec<Response> { (0..chunk).map(|_| Response::default()).collect() },
                |rs, c| {
                    let first = c * chunk;
                    let rs = &mut rs[..chunk.min(n - first)];
                    let status = Response::record_many(
                        rs,
                        |k| b.sizes(first + k),
                        |recs| b.run_chunk(first, recs),
                    );
                    rs.iter()
                        .zip(status)
                        .map(|(r, s)| s.map(|()| f(r)))
                        .collect::<Vec<_>>()
                },
            )
            .flat_map_iter(|v| v)
            .collect()
    }
}

/// The sink of one variant of a streamed batch; it notes the first output sample that is not
/// finite (the variant then ends with an error, as a single streamed run).
struct Variant<'a, F> {
    i: usize,
    every: usize,
    f: &'a F,
    bad: Option<(usize, f64, f64)>,
}

impl<F: Fn(usize, f64, &[f64], &[f64])> Sink for Variant<'_, F> {
    fn every(&self) -> usize {
        self.every
    }
    #[inline(always)]
    fn record(&mut self, t: f64, x: &[f64], y: &[f64]) {
        if self.bad.is_none() && plumbing::maybe_not_finite(y) {
            self.bad = plumbing::first_not_finite(t, y);
        }
        (self.f)(self.i, t, x, y)
    }
}

impl<F: Fn(usize, f64, &[f64], &[f64]) + Sync> sealed::BatchDestination for StreamEach<F> {
    type Output = Vec<Result<()>>;
    fn run_all<S: Simulate + Sync, V: sealed::Inputs, X: sealed::States>(
        self,
        b: Batch<'_, S, V, X>,
    ) -> Self::Output {
        let f = &self.0;
        chunked(&b, |first, len| {
            let mut sinks: Vec<Variant<'_, F>> = (first..first + len)
                .map(|i| Variant {
                    i,
                    every: b.every,
                    f,
                    bad: None,
                })
                .collect();
            let status = b.run_chunk(first, &mut sinks);
            status
                .into_iter()
                .zip(&sinks)
                .map(|(s, v)| match (s, v.bad) {
                    (Ok(()), Some((i, t, y))) => Err(non_finite_output(i, t, y)),
                    (s, _) => s,
                })
                .collect()
        })
    }
}

impl Rk4 {
    /// Simulates every system of `systems` (variants of one system: LTI or nonlinear) on one
    /// time grid, in parallel: under one input for all (`&input`) or one each
    /// ([`Each`]`(&inputs)`), from one initial state for all (`&x0`) or one each
    /// ([`Each`]`(&x0s)`); `record` says what is kept of each run (see the
    /// [module docs](self)). `results[i]` belongs to `systems[i]`, and equals what
    /// [`run`](Self::run) gives for it, bit for bit (LTI variants of equal sizes run in lanes).
    ///
    /// # Errors
    /// Per variant, as [`run`](Self::run); [`Error::DimensionMismatch`] for every variant if
    /// an [`Each`] does not hold one value per system.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let models: Vec<StateSpace> = [1.0, 2.0, 4.0]
    ///     .iter()
    ///     .map(|&a| TransferFunction::new(&[a], &[1.0, a])?.to_state_space())
    ///     .collect::<Result<_, _>>()?;
    /// let sim = Rk4::new(1e-3)?;
    /// let runs = sim.run_batch(&models, &StepInput::unit(), &[0.0], 1.0, Record::all());
    /// for (a, r) in [1.0f64, 2.0, 4.0].iter().zip(&runs) {
    ///     let y = *r.as_ref().unwrap().output(0).last().unwrap();
    ///     assert!((y - (1.0 - (-a).exp())).abs() < 1e-10);
    /// }
    /// let finals = sim.run_batch(&models, &StepInput::unit(), &[0.0], 1.0,
    ///     Record::all().summary(|r| *r.output(0).last().unwrap()));
    /// assert!((finals[1].as_ref().unwrap() - (1.0 - (-2.0f64).exp())).abs() < 1e-10);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn run_batch<S, V, X, D>(
        &self,
        systems: &[S],
        inputs: V,
        x0: X,
        t_end: f64,
        record: Record<D>,
    ) -> D::Output
    where
        S: Simulate + Sync,
        V: BatchInputs,
        X: BatchStates,
        D: sealed::BatchDestination,
    {
        let grid = record.check().and_then(|()| self.grid(0.0, t_end));
        let batch = Batch {
            sim: *self,
            systems,
            inputs,
            x0,
            grid,
            t_end,
            every: record.every.max(1),
        };
        record.dest.run_all(batch)
    }
}

/// Maps `run` over `variants` in parallel, results in the order of `variants` — for variants
/// that differ in more than the model, input and initial state (end time, step, …).
///
/// ```
/// use dynsys::prelude::*;
/// let sim = Rk4::new(1e-3)?;
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let amps = [1.0, 2.0, 3.0];
/// let runs = dynsys::sim::batch::map(&amps, |&a| {
///     sim.forced_response(&g, &StepInput { amplitude: a, start: 0.0 }, &[0.0], 1.0)
/// });
/// assert_eq!(runs.len(), 3);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn map<P: Sync, R: Send, F: Fn(&P) -> R + Sync>(variants: &[P], run: F) -> Vec<R> {
    variants.par_iter().map(&run).collect()
}
