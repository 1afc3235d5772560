//! Input signals `u(t)` for simulation. RK4 samples them at `t`, `t + h/2` and `t + h`.

/// An input signal: writes `u(t)` (one value per model input) into `u`.
///
/// Implemented by the signal types of this module and by any closure `Fn(f64) -> f64`
/// (a single input). For several inputs from one closure use [`FnInputs`].
pub trait Input {
    /// Number of values written (must equal the model's number of inputs).
    fn n_inputs(&self) -> usize;
    /// Writes `u(t)`; `u.len() == self.n_inputs()`.
    fn eval(&self, t: f64, u: &mut [f64]);
}

impl<F: Fn(f64) -> f64> Input for F {
    fn n_inputs(&self) -> usize {
        1
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        u[0] = self(t);
    }
}

/// No input at all, or all inputs held at zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Zero(pub usize);

impl Input for Zero {
    fn n_inputs(&self) -> usize {
        self.0
    }
    fn eval(&self, _t: f64, u: &mut [f64]) {
        u.fill(0.0);
    }
}

/// A step of `amplitude` at time `start` on one input: `u(t) = amplitude` for `t >= start`,
/// 0 before.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Height of the step.
    pub amplitude: f64,
    /// Time of the step (s).
    pub start: f64,
}

impl Step {
    /// The unit step at t = 0.
    pub fn unit() -> Step {
        Step {
            amplitude: 1.0,
            start: 0.0,
        }
    }
}

impl Input for Step {
    fn n_inputs(&self) -> usize {
        1
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        u[0] = if t >= self.start { self.amplitude } else { 0.0 };
    }
}

/// Several inputs from one closure `f(t, u)`.
pub struct FnInputs<F: Fn(f64, &mut [f64])> {
    n: usize,
    f: F,
}

impl<F: Fn(f64, &mut [f64])> FnInputs<F> {
    /// `n` inputs written by `f(t, u)`.
    pub fn new(n: usize, f: F) -> FnInputs<F> {
        FnInputs { n, f }
    }
}

impl<F: Fn(f64, &mut [f64])> Input for FnInputs<F> {
    fn n_inputs(&self) -> usize {
        self.n
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        (self.f)(t, u)
    }
}

/// One input signal placed on input `index` of a model with `n` inputs, the others zero.
#[derive(Debug, Clone)]
pub struct OnInput<I: Input> {
    /// The signal (a single-input signal).
    pub signal: I,
    /// Which input it drives.
    pub index: usize,
    /// Number of model inputs.
    pub n: usize,
}

impl<I: Input> Input for OnInput<I> {
    fn n_inputs(&self) -> usize {
        self.n
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        u.fill(0.0);
        if self.index < u.len() {
            self.signal.eval(t, &mut u[self.index..self.index + 1]);
        }
    }
}
