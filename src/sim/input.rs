//! Input signals `u(t)` for simulation. RK4 samples them at `t`, `t + h/2` and `t + h`.
//!
//! Single signals: [`StepInput`], [`Ramp`], [`Sine`], [`Pulse`], [`Sampled`] (zero-order hold or
//! linear interpolation), [`Constant`], [`Zero`] and any closure `Fn(f64) -> f64`. Several
//! inputs at once: [`FnInputs`] (a closure `Fn(f64, &mut [f64])`), [`Inputs`] (a vector of
//! signals, one after the other), tuples `(a, b)` and `(a, b, c)` of signals, [`OnInput`] (one
//! signal on one input, the others zero).
//!
//! Discontinuous signals ([`StepInput`], [`Pulse`], zero-order hold) take their new value *at* the
//! switching time (`u(start) = amplitude`).
//!
//! **Piecewise-constant signals say so.** [`Input::constant_until`] tells a run how long the
//! input keeps its present value; over such an interval an LTI run takes one input term a step
//! instead of evaluating the input twice a step and applying three input terms. It changes the
//! speed only: a run gives the same numbers, bit for bit, whether its input says it or not.

use crate::error::{Error, Result};

/// An input signal: writes `u(t)` (one value per model input) into `u`.
///
/// Implemented by the signal types of this module and by any closure `Fn(f64) -> f64`
/// (a single input). For several inputs from one closure use [`FnInputs`].
pub trait Input {
    /// Number of values written (must equal the model's number of inputs).
    fn n_inputs(&self) -> usize;
    /// Writes `u(t)` into `u`, whose length the simulator makes `self.n_inputs()`. The
    /// signals of this module write what fits into a slice of another length and never panic.
    fn eval(&self, t: f64, u: &mut [f64]);
    /// A time `τ ≥ t` up to which the input keeps the value it has at `t`: `u(s) = u(t)`, bit
    /// for bit, for every `s` in `[t, τ)` (`f64::INFINITY`: from `t` on). The default, `t`,
    /// says nothing; a run then samples the input at every stage time.
    ///
    /// A run asks at the start of an interval and, while `τ` lies ahead, steps with the value
    /// at `t` without evaluating the input again: a `τ` that is too late makes it use a wrong
    /// input. The signals of this module answer exactly (a step, a pulse, a constant, zero,
    /// zero-order-hold samples and a ramp before it starts; combinations of them).
    ///
    /// ```
    /// use dynsys::sim::{Input, StepInput};
    /// let u = StepInput { amplitude: 2.0, start: 1.0 };
    /// assert_eq!(u.constant_until(0.25), 1.0);            // 0 until the step
    /// assert_eq!(u.constant_until(1.0), f64::INFINITY);   // 2 from then on
    /// assert_eq!((|t: f64| t.sin()).constant_until(0.5), 0.5); // a closure says nothing
    /// ```
    #[inline(always)]
    fn constant_until(&self, t: f64) -> f64 {
        t
    }
    /// Checks that the signal is well formed; a run calls it before any step (the default
    /// accepts every signal; [`OnInput`] refuses an index beyond its inputs, which would drop
    /// the signal silently).
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for an [`OnInput`] whose `index` is not below `n`.
    fn check(&self) -> Result<()> {
        Ok(())
    }
}

/// `τ` for a signal with the value `before` on `(-∞, start)` and something else from `start`
/// on, at `t < start`: constant until `start`.
#[inline(always)]
fn until_switch(t: f64, start: f64) -> f64 {
    if start > t { start } else { t }
}

impl<F: Fn(f64) -> f64> Input for F {
    fn n_inputs(&self) -> usize {
        1
    }
    #[inline(always)]
    fn eval(&self, t: f64, u: &mut [f64]) {
        if let Some(v) = u.first_mut() {
            *v = self(t);
        }
    }
}

/// No input at all, or all inputs held at zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Zero(pub usize);

impl Input for Zero {
    fn n_inputs(&self) -> usize {
        self.0
    }
    #[inline(always)]
    fn eval(&self, _t: f64, u: &mut [f64]) {
        u.fill(0.0);
    }
    #[inline(always)]
    fn constant_until(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
}

/// A step of `amplitude` at time `start` on one input: `u(t) = amplitude` for `t >= start`,
/// 0 before. (Named `Step` before 0.2; "step" now means one integration step,
/// [`Rk4::step`](super::Rk4::step).)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInput {
    /// Height of the step.
    pub amplitude: f64,
    /// Time of the step (s).
    pub start: f64,
}

impl StepInput {
    /// The unit step at t = 0.
    pub fn unit() -> StepInput {
        StepInput {
            amplitude: 1.0,
            start: 0.0,
        }
    }
}

impl Input for StepInput {
    fn n_inputs(&self) -> usize {
        1
    }
    #[inline(always)]
    fn eval(&self, t: f64, u: &mut [f64]) {
        if let Some(v) = u.first_mut() {
            *v = if t >= self.start { self.amplitude } else { 0.0 };
        }
    }
    #[inline(always)]
    fn constant_until(&self, t: f64) -> f64 {
        if t >= self.start {
            f64::INFINITY
        } else {
            until_switch(t, self.start)
        }
    }
}

/// A ramp of `slope` starting at `start`: `u(t) = slope (t − start)` for `t >= start`, 0 before.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ramp {
    /// Slope (units of u per second).
    pub slope: f64,
    /// Time the ramp starts (s).
    pub start: f64,
}

impl Input for Ramp {
    fn n_inputs(&self) -> usize {
        1
    }
    #[inline(always)]
    fn eval(&self, t: f64, u: &mut [f64]) {
        if let Some(v) = u.first_mut() {
            *v = if t >= self.start {
                self.slope * (t - self.start)
            } else {
                0.0
            };
        }
    }
    #[inline(always)]
    fn constant_until(&self, t: f64) -> f64 {
        if t >= self.start {
            t // rising (a zero slope still gives 0 · (t − start), whose sign may change)
        } else {
            until_switch(t, self.start)
        }
    }
}

/// A sinusoid `u(t) = amplitude · sin(omega t + phase)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sine {
    /// Amplitude.
    pub amplitude: f64,
    /// Angular frequency ω (rad/s).
    pub omega: f64,
    /// Phase (rad).
    pub phase: f64,
}

impl Input for Sine {
    fn n_inputs(&self) -> usize {
        1
    }
    #[inline(always)]
    fn eval(&self, t: f64, u: &mut [f64]) {
        if let Some(v) = u.first_mut() {
            *v = self.amplitude * (self.omega * t + self.phase).sin();
        }
    }
}

/// A rectangular pulse: `u(t) = amplitude` for `start <= t < start + width`, 0 elsewhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    /// Height of the pulse.
    pub amplitude: f64,
    /// Time the pulse starts (s).
    pub start: f64,
    /// Duration (s).
    pub width: f64,
}

impl Input for Pulse {
    fn n_inputs(&self) -> usize {
        1
    }
    #[inline(always)]
    fn eval(&self, t: f64, u: &mut [f64]) {
        if let Some(v) = u.first_mut() {
            *v = if t >= self.start && t < self.start + self.width {
                self.amplitude
            } else {
                0.0
            };
        }
    }
    #[inline(always)]
    fn constant_until(&self, t: f64) -> f64 {
        let end = self.start + self.width;
        if t < self.start {
            until_switch(t, self.start)
        } else if t < end {
            end
        } else if t >= end {
            f64::INFINITY
        } else {
            t // NaN times or bounds: say nothing
        }
    }
}

/// Constant inputs: `u(t) = values` (one value per input).
#[derive(Debug, Clone, PartialEq)]
pub struct Constant(pub Vec<f64>);

impl Input for Constant {
    fn n_inputs(&self) -> usize {
        self.0.len()
    }
    #[inline(always)]
    fn eval(&self, _t: f64, u: &mut [f64]) {
        for (v, c) in u.iter_mut().zip(&self.0) {
            *v = *c;
        }
    }
    #[inline(always)]
    fn constant_until(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
}

/// How [`Sampled`] fills the time between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    /// Zero-order hold: the value of the latest sample at or before t.
    Zoh,
    /// Linear interpolation between the samples around t.
    Linear,
}

/// Sampled data, one or several channels on common sample times, held or interpolated
/// between samples ([`Hold`]). Before the first sample the first value holds, after the last
/// the last value.
///
/// ```
/// use dynsys::sim::{Hold, Input, Sampled};
/// let u = Sampled::new(vec![0.0, 1.0, 2.0], vec![0.0, 10.0, 0.0], Hold::Linear)?;
/// let mut v = [0.0];
/// u.eval(0.25, &mut v);
/// assert_eq!(v[0], 2.5);
/// let u = Sampled::new(vec![0.0, 1.0, 2.0], vec![0.0, 10.0, 0.0], Hold::Zoh)?;
/// u.eval(1.5, &mut v);
/// assert_eq!(v[0], 10.0);
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Sampled {
    times: Vec<f64>,
    /// channel-major: channel c is `values[c * len .. (c + 1) * len]`
    values: Vec<f64>,
    channels: usize,
    hold: Hold,
}

impl Sampled {
    /// One channel: `values[k]` at `times[k]`.
    ///
    /// # Errors
    /// As [`multi`](Self::multi).
    pub fn new(times: Vec<f64>, values: Vec<f64>, hold: Hold) -> Result<Sampled> {
        Sampled::multi(times, vec![values], hold)
    }

    /// Several channels (one per model input) on common times: `channels[c][k]` at `times[k]`.
    ///
    /// # Errors
    /// [`Error::Empty`] without samples or channels; [`Error::LengthMismatch`] if a channel's
    /// length differs from the times'; [`Error::NonFinite`] for a non-finite time or value;
    /// [`Error::Invalid`] if the times are not strictly increasing.
    pub fn multi(times: Vec<f64>, channels: Vec<Vec<f64>>, hold: Hold) -> Result<Sampled> {
        if times.is_empty() {
            return Err(Error::Empty {
                what: "sample times".into(),
            });
        }
        if channels.is_empty() {
            return Err(Error::Empty {
                what: "sampled channels".into(),
            });
        }
        crate::error::check_finite("sample times", &times)?;
        if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::Invalid {
                what: format!(
                    "sample times must increase strictly: t[{}] = {} is followed by t[{}] = {}",
                    k,
                    times[k],
                    k + 1,
                    times[k + 1]
                ),
            });
        }
        let mut values = Vec::with_capacity(times.len() * channels.len());
        for (c, ch) in channels.iter().enumerate() {
            if ch.len() != times.len() {
                return Err(Error::LengthMismatch {
                    what: format!("sampled channel {c} (one value per sample time)"),
                    expected: times.len(),
                    found: ch.len(),
                });
            }
            crate::error::check_finite(&format!("sampled channel {c}"), ch)?;
            values.extend_from_slice(ch);
        }
        Ok(Sampled {
            times,
            values,
            channels: channels.len(),
            hold,
        })
    }
}

impl Input for Sampled {
    fn n_inputs(&self) -> usize {
        self.channels
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        let len = self.times.len();
        // number of samples at or before t
        let k = self.times.partition_point(|&s| s <= t);
        for (c, uc) in u.iter_mut().enumerate().take(self.channels) {
            let v = &self.values[c * len..(c + 1) * len];
            *uc = if k == 0 {
                v[0]
            } else if k == len {
                v[len - 1]
            } else {
                match self.hold {
                    Hold::Zoh => v[k - 1],
                    Hold::Linear => {
                        let (t0, t1) = (self.times[k - 1], self.times[k]);
                        v[k - 1] + (v[k] - v[k - 1]) * ((t - t0) / (t1 - t0))
                    }
                }
            };
        }
    }
    fn constant_until(&self, t: f64) -> f64 {
        // number of samples at or before t, as `eval` counts them
        let k = self.times.partition_point(|&s| s <= t);
        if k == self.times.len() {
            f64::INFINITY // the last value holds
        } else if k == 0 || self.hold == Hold::Zoh {
            until_switch(t, self.times[k]) // held until the next sample time
        } else {
            t // interpolating
        }
    }
}

/// A vector of input signals, each writing its own inputs one after the other (a MIMO input
/// made of SISO pieces).
///
/// ```
/// use dynsys::sim::{Input, Inputs, Sine, StepInput};
/// let u = Inputs::new()
///     .with(StepInput { amplitude: 12.0, start: 0.0 })   // armature voltage
///     .with(|t: f64| if t > 1.0 { 0.01 } else { 0.0 }); // load torque
/// let mut v = [0.0; 2];
/// u.eval(2.0, &mut v);
/// assert_eq!(v, [12.0, 0.01]);
/// assert_eq!(u.n_inputs(), 2);
/// ```
#[derive(Default)]
pub struct Inputs {
    parts: Vec<Box<dyn Input + Send + Sync>>,
}

impl std::fmt::Debug for Inputs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Inputs({} parts, {} inputs)",
            self.parts.len(),
            self.n_inputs()
        )
    }
}

impl Inputs {
    /// No signals yet.
    pub fn new() -> Inputs {
        Inputs::default()
    }
    /// Appends a signal (its values follow those of the signals before it).
    pub fn with<I: Input + Send + Sync + 'static>(mut self, signal: I) -> Inputs {
        self.parts.push(Box::new(signal));
        self
    }
}

impl Input for Inputs {
    fn n_inputs(&self) -> usize {
        self.parts.iter().map(|p| p.n_inputs()).sum()
    }
    fn check(&self) -> Result<()> {
        self.parts.iter().try_for_each(|p| p.check())
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        let mut at = 0;
        for p in &self.parts {
            let k = p.n_inputs();
            if let Some(part) = u.get_mut(at..at + k) {
                p.eval(t, part);
            }
            at += k;
        }
    }
    fn constant_until(&self, t: f64) -> f64 {
        self.parts
            .iter()
            .map(|p| p.constant_until(t))
            .fold(f64::INFINITY, f64::min)
    }
}

impl<A: Input, B: Input> Input for (A, B) {
    fn n_inputs(&self) -> usize {
        self.0.n_inputs() + self.1.n_inputs()
    }
    fn check(&self) -> Result<()> {
        self.0.check()?;
        self.1.check()
    }
    #[inline(always)]
    fn eval(&self, t: f64, u: &mut [f64]) {
        let (a, b) = u.split_at_mut(self.0.n_inputs().min(u.len()));
        self.0.eval(t, a);
        self.1.eval(t, b);
    }
    #[inline(always)]
    fn constant_until(&self, t: f64) -> f64 {
        self.0.constant_until(t).min(self.1.constant_until(t))
    }
}

impl<A: Input, B: Input, C: Input> Input for (A, B, C) {
    fn n_inputs(&self) -> usize {
        self.0.n_inputs() + self.1.n_inputs() + self.2.n_inputs()
    }
    fn check(&self) -> Result<()> {
        self.0.check()?;
        self.1.check()?;
        self.2.check()
    }
    #[inline(always)]
    fn eval(&self, t: f64, u: &mut [f64]) {
        let (a, rest) = u.split_at_mut(self.0.n_inputs().min(u.len()));
        let (b, c) = rest.split_at_mut(self.1.n_inputs().min(rest.len()));
        self.0.eval(t, a);
        self.1.eval(t, b);
        self.2.eval(t, c);
    }
    #[inline(always)]
    fn constant_until(&self, t: f64) -> f64 {
        let ab = self.0.constant_until(t).min(self.1.constant_until(t));
        ab.min(self.2.constant_until(t))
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
    fn check(&self) -> Result<()> {
        crate::error::check_index("input of OnInput", self.index, self.n)?;
        crate::error::check_length(
            "values of the signal of OnInput (it drives one input)",
            self.signal.n_inputs(),
            1,
        )?;
        self.signal.check()
    }
    #[inline(always)]
    fn eval(&self, t: f64, u: &mut [f64]) {
        u.fill(0.0);
        if self.index < u.len() {
            self.signal.eval(t, &mut u[self.index..self.index + 1]);
        }
    }
    #[inline(always)]
    fn constant_until(&self, t: f64) -> f64 {
        self.signal.constant_until(t)
    }
}
