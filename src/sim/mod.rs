//! The fixed-step RK4 core: LTI and nonlinear simulation.
//!
//! Classic fourth-order Runge–Kutta with a fixed step. A run from `t0` to `t_end` takes
//! `n = ceil((t_end − t0) / h)` steps of exactly `(t_end − t0) / n` (never larger than `h`), and
//! the k-th time is computed as `t0 + k (t_end − t0) / n` — so the run lands exactly on `t_end`
//! and times do not drift by repeated addition. Inputs are sampled at `t`, `t + h/2` and
//! `t + h`.

pub mod input;
pub mod nonlinear;

pub use input::{FnInputs, Input, OnInput, Step, Zero};
pub use nonlinear::{Dynamics, Scalar};

use crate::error::{Error, Result};
use crate::ss::StateSpace;

/// The time grid of a run: `n_steps` steps of `dt` from `t0`, `t_k = t0 + k (t_end − t0) / n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Start time.
    pub t0: f64,
    /// End time (the last sample lands exactly here).
    pub t_end: f64,
    /// Number of steps (samples are `n_steps + 1`).
    pub n_steps: usize,
}

impl Grid {
    /// Step actually taken: `(t_end − t0) / n_steps` (0 for an empty run).
    pub fn dt(&self) -> f64 {
        if self.n_steps == 0 {
            0.0
        } else {
            (self.t_end - self.t0) / self.n_steps as f64
        }
    }
    /// Time of sample `k`, `t0 + k (t_end − t0) / n` (exactly `t_end` for `k = n`).
    pub fn time(&self, k: usize) -> f64 {
        if k >= self.n_steps {
            self.t_end
        } else {
            self.t0 + (self.t_end - self.t0) * (k as f64 / self.n_steps as f64)
        }
    }
}

/// Fixed-step classic RK4 integrator.
///
/// ```
/// use dynsys::prelude::*;
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let r = Rk4::new(1e-3)?.step(&g, 5.0)?;
/// let y_end = *r.output(0).last().unwrap();
/// assert!((y_end - (1.0 - (-5.0f64).exp())).abs() < 1e-12);
/// assert_eq!(*r.times().last().unwrap(), 5.0);
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    h: f64,
}

impl Rk4 {
    /// An integrator with (maximum) step `h`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `h <= 0`, NaN or infinite.
    pub fn new(h: f64) -> Result<Rk4> {
        crate::error::check_positive("step size h", h)?;
        Ok(Rk4 { h })
    }

    /// The step size given to [`new`](Self::new).
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The grid of a run from `t0` to `t_end`: `n = ceil((t_end − t0) / h)` steps.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if a time is not finite or `t_end < t0`, or if the run
    /// would need more than `usize::MAX / 2` steps.
    pub fn grid(&self, t0: f64, t_end: f64) -> Result<Grid> {
        for (name, v) in [("start time t0", t0), ("end time t_end", t_end)] {
            if !v.is_finite() {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    value: v,
                    reason: "must be finite".into(),
                });
            }
        }
        if t_end < t0 {
            return Err(Error::InvalidParameter {
                name: "end time t_end".into(),
                value: t_end,
                reason: format!("must not be before the start time {t0}"),
            });
        }
        let steps = ((t_end - t0) / self.h).ceil();
        if steps.partial_cmp(&((usize::MAX / 2) as f64)) != Some(std::cmp::Ordering::Less) {
            return Err(Error::InvalidParameter {
                name: "end time t_end".into(),
                value: t_end,
                reason: format!("needs {steps} steps of h = {}", self.h),
            });
        }
        Ok(Grid {
            t0,
            t_end,
            n_steps: steps as usize,
        })
    }

    /// Simulates an LTI model from `x0` at t = 0 to `t_end` under `input`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if the input or `x0` do not fit the model (checked before
    /// the loop); [`Error::Diverged`] if the state stops being finite; bad times as
    /// [`grid`](Self::grid).
    pub fn simulate<I: Input + ?Sized>(
        &self,
        model: &StateSpace,
        input: &I,
        x0: &[f64],
        t_end: f64,
    ) -> Result<Response> {
        self.simulate_nonlinear(model, input, x0, t_end)
    }

    /// Unit-step response on input 0 from rest.
    ///
    /// # Errors
    /// As [`simulate`](Self::simulate); a model without inputs is a
    /// [`Error::DimensionMismatch`].
    pub fn step(&self, model: &StateSpace, t_end: f64) -> Result<Response> {
        self.step_on(model, 0, t_end)
    }

    /// Unit-step response on input `input` from rest.
    ///
    /// # Errors
    /// As [`step`](Self::step); [`Error::IndexOutOfRange`] for a bad input index.
    pub fn step_on(&self, model: &StateSpace, input: usize, t_end: f64) -> Result<Response> {
        check_input_index(model, input)?;
        let u = OnInput {
            signal: Step::unit(),
            index: input,
            n: model.n_inputs(),
        };
        self.simulate(model, &u, &vec![0.0; model.n_states()], t_end)
    }

    /// Unit-impulse response on input `input` from rest, exact for LTI: the impulse moves
    /// the state to `x(0+) = B e_input` at t = 0, then the free response follows. The sample
    /// at t = 0 is `y(0+) = C B e_input` (the `D δ(t)` part of the output is not a sample).
    ///
    /// # Errors
    /// As [`step_on`](Self::step_on).
    pub fn impulse(&self, model: &StateSpace, input: usize, t_end: f64) -> Result<Response> {
        check_input_index(model, input)?;
        let x0: Vec<f64> = model.b().column(input).iter().copied().collect();
        self.simulate(model, &Zero(model.n_inputs()), &x0, t_end)
    }

    /// Free response from the initial state `x0`.
    ///
    /// # Errors
    /// As [`simulate`](Self::simulate).
    pub fn initial(&self, model: &StateSpace, x0: &[f64], t_end: f64) -> Result<Response> {
        self.simulate(model, &Zero(model.n_inputs()), x0, t_end)
    }

    /// Simulates a nonlinear model `dx/dt = f(t, x, u)` (4-229) from `x0` at t = 0.
    ///
    /// # Errors
    /// As [`simulate`](Self::simulate).
    pub fn simulate_nonlinear<D: Dynamics + ?Sized, I: Input + ?Sized>(
        &self,
        model: &D,
        input: &I,
        x0: &[f64],
        t_end: f64,
    ) -> Result<Response> {
        let n = model.n_states();
        let m = model.n_inputs();
        let p = model.n_outputs();
        check_dims(n, m, input.n_inputs(), x0)?;
        let grid = self.grid(0.0, t_end)?;
        let ns = grid.n_steps + 1;
        let mut resp = Response {
            t: Vec::with_capacity(ns),
            x: vec![0.0; n * ns],
            y: vec![0.0; p * ns],
            n_states: n,
            n_outputs: p,
            n_samples: ns,
        };
        let h = grid.dt();
        let mut x = x0.to_vec();
        let mut u0 = vec![0.0; m];
        let mut um = vec![0.0; m];
        let mut u1 = vec![0.0; m];
        let mut k1 = vec![0.0; n];
        let mut k2 = vec![0.0; n];
        let mut k3 = vec![0.0; n];
        let mut k4 = vec![0.0; n];
        let mut tmp = vec![0.0; n];
        let mut y = vec![0.0; p];
        input.eval(0.0, &mut u0);
        for k in 0..ns {
            let t = grid.time(k);
            model.outputs(t, &x, &u0, &mut y);
            resp.t.push(t);
            for (i, xi) in x.iter().enumerate() {
                resp.x[i * ns + k] = *xi;
            }
            for (i, yi) in y.iter().enumerate() {
                resp.y[i * ns + k] = *yi;
            }
            if k + 1 == ns {
                break;
            }
            let t1 = grid.time(k + 1);
            input.eval(t + 0.5 * h, &mut um);
            input.eval(t1, &mut u1);
            model.derivatives(t, &x, &u0, &mut k1);
            for i in 0..n {
                tmp[i] = x[i] + 0.5 * h * k1[i];
            }
            model.derivatives(t + 0.5 * h, &tmp, &um, &mut k2);
            for i in 0..n {
                tmp[i] = x[i] + 0.5 * h * k2[i];
            }
            model.derivatives(t + 0.5 * h, &tmp, &um, &mut k3);
            for i in 0..n {
                tmp[i] = x[i] + h * k3[i];
            }
            model.derivatives(t1, &tmp, &u1, &mut k4);
            for i in 0..n {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if let Some(state) = x.iter().position(|v| !v.is_finite()) {
                return Err(Error::Diverged {
                    time: t1,
                    step: k + 1,
                    state,
                });
            }
            std::mem::swap(&mut u0, &mut u1);
        }
        Ok(resp)
    }
}

fn check_input_index(model: &StateSpace, input: usize) -> Result<()> {
    if input >= model.n_inputs() {
        return Err(Error::IndexOutOfRange {
            what: "input".into(),
            index: input,
            len: model.n_inputs(),
        });
    }
    Ok(())
}

fn check_dims(n: usize, m: usize, input_len: usize, x0: &[f64]) -> Result<()> {
    if input_len != m {
        return Err(Error::DimensionMismatch {
            what: "input signal (values per time must equal the model's inputs)".into(),
            expected: (m, 1),
            found: (input_len, 1),
        });
    }
    if x0.len() != n {
        return Err(Error::DimensionMismatch {
            what: "initial state x0 (length must equal the model's states)".into(),
            expected: (n, 1),
            found: (x0.len(), 1),
        });
    }
    crate::error::check_finite("initial state x0", x0)
}

/// The result of a run: times, states and outputs on the grid, each signal a contiguous slice.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Response {
    t: Vec<f64>,
    /// signal-major: state i occupies `x[i * n_samples .. (i + 1) * n_samples]`
    x: Vec<f64>,
    y: Vec<f64>,
    n_states: usize,
    n_outputs: usize,
    n_samples: usize,
}

impl Response {
    /// Sample times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }
    /// Number of samples.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }
    /// Number of states recorded.
    pub fn n_states(&self) -> usize {
        self.n_states
    }
    /// Number of outputs recorded.
    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }
    /// State `i` over time (empty slice for a bad index).
    pub fn state(&self, i: usize) -> &[f64] {
        if i >= self.n_states {
            return &[];
        }
        &self.x[i * self.n_samples..(i + 1) * self.n_samples]
    }
    /// Output `i` over time (empty slice for a bad index).
    pub fn output(&self, i: usize) -> &[f64] {
        if i >= self.n_outputs {
            return &[];
        }
        &self.y[i * self.n_samples..(i + 1) * self.n_samples]
    }
}
