//! Many runs at once on rayon's thread pool (feature `rayon`): one result per variant, in the
//! order of the variants.
//!
//! Runs go to the current rayon pool; to choose the number of threads, run inside
//! `rayon::ThreadPoolBuilder::new().num_threads(k).build()?.install(|| ...)`.

use rayon::prelude::*;

use super::{Dynamics, Input, Response, Rk4};
use crate::error::Result;
use crate::ss::StateSpace;

impl Rk4 {
    /// Simulates every model of `models` (parameter variants of one system) under the same
    /// input and initial state, in parallel. `results[i]` belongs to `models[i]`.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let models: Vec<StateSpace> = [1.0, 2.0, 4.0]
    ///     .iter()
    ///     .map(|&a| TransferFunction::new(&[a], &[1.0, a])?.to_state_space())
    ///     .collect::<Result<_, _>>()?;
    /// let runs = Rk4::new(1e-3)?.simulate_batch(&models, &Step::unit(), &[0.0], 1.0);
    /// for (a, r) in [1.0f64, 2.0, 4.0].iter().zip(&runs) {
    ///     let y = *r.as_ref().unwrap().output(0).last().unwrap();
    ///     assert!((y - (1.0 - (-a).exp())).abs() < 1e-10);
    /// }
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn simulate_batch<I: Input + Sync + ?Sized>(
        &self,
        models: &[StateSpace],
        input: &I,
        x0: &[f64],
        t_end: f64,
    ) -> Vec<Result<Response>> {
        models
            .par_iter()
            .map(|m| self.simulate(m, input, x0, t_end))
            .collect()
    }

    /// [`simulate_batch`](Self::simulate_batch) into existing responses (one per model,
    /// resized if needed), reusing their storage.
    pub fn simulate_batch_into<I: Input + Sync + ?Sized>(
        &self,
        models: &[StateSpace],
        input: &I,
        x0: &[f64],
        t_end: f64,
        responses: &mut Vec<Response>,
    ) -> Vec<Result<()>> {
        responses.resize_with(models.len(), Response::default);
        models
            .par_iter()
            .zip(responses.par_iter_mut())
            .map(|(m, r)| self.simulate_into(m, input, x0, t_end, r))
            .collect()
    }

    /// Runs every model and hands its response to `summary`, keeping only what it returns:
    /// `results[i] = summary(&response of models[i])`. Each worker thread reuses one response,
    /// so the batch needs memory for a few responses, not for all of them, and stays in cache
    /// (a sweep over 1000 variants of 10⁴ steps stores 400 MB with
    /// [`simulate_batch`](Self::simulate_batch), which then runs at memory speed).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let models: Vec<StateSpace> = [1.0, 2.0]
    ///     .iter()
    ///     .map(|&a| TransferFunction::new(&[a], &[1.0, a])?.to_state_space())
    ///     .collect::<Result<_, _>>()?;
    /// let finals = Rk4::new(1e-3)?.simulate_batch_with(&models, &Step::unit(), &[0.0], 1.0, |r| {
    ///     *r.output(0).last().unwrap()
    /// });
    /// assert!((finals[1].as_ref().unwrap() - (1.0 - (-2.0f64).exp())).abs() < 1e-10);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn simulate_batch_with<I, R, F>(
        &self,
        models: &[StateSpace],
        input: &I,
        x0: &[f64],
        t_end: f64,
        summary: F,
    ) -> Vec<Result<R>>
    where
        I: Input + Sync + ?Sized,
        R: Send,
        F: Fn(&Response) -> R + Sync,
    {
        // at most ~4 jobs a thread, so few responses are made (each first run of one pays
        // for fresh pages) and the load still balances
        let min_len = models
            .len()
            .div_ceil(4 * rayon::current_num_threads())
            .max(1);
        models
            .par_iter()
            .with_min_len(min_len)
            .map_init(Response::default, |r, m| {
                self.simulate_into(m, input, x0, t_end, r)
                    .map(|()| summary(r))
            })
            .collect()
    }

    /// Nonlinear variants: every model of `models` from `x0` under `input`, in parallel,
    /// results in order.
    pub fn simulate_nonlinear_batch<D: Dynamics + Sync, I: Input + Sync + ?Sized>(
        &self,
        models: &[D],
        input: &I,
        x0: &[f64],
        t_end: f64,
    ) -> Vec<Result<Response>> {
        models
            .par_iter()
            .map(|m| self.simulate_nonlinear(m, input, x0, t_end))
            .collect()
    }
}

/// Maps `run` over `variants` in parallel, results in the order of `variants` — for variants
/// that differ in more than the model (input, initial state, end time).
///
/// ```
/// use dynsys::prelude::*;
/// let sim = Rk4::new(1e-3)?;
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let amps = [1.0, 2.0, 3.0];
/// let runs = dynsys::sim::batch::map(&amps, |&a| {
///     sim.simulate(&g, &Step { amplitude: a, start: 0.0 }, &[0.0], 1.0)
/// });
/// assert_eq!(runs.len(), 3);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn map<P: Sync, R: Send, F: Fn(&P) -> R + Sync>(variants: &[P], run: F) -> Vec<R> {
    variants.par_iter().map(&run).collect()
}
