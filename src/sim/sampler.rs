//! Where the input samples of a lane come from: the driver's input (a single run) or each
//! lane's own (a lane group), and a group's inputs seen as one [`Input`] by the driver.

use super::input::Input;

/// Where a lane's input samples come from: the input the driver hands the stepper (a single
/// run), or the lane's own input (a lane group).
pub(crate) trait Sampler {
    /// Writes lane `lane`'s `u(t)` into `u`; `input` is the driver's.
    fn eval<I: Input + ?Sized>(&self, lane: usize, input: &I, t: f64, u: &mut [f64]);
}

/// Samples the driver's input (a single run, one lane).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Driven;

impl Sampler for Driven {
    #[inline(always)]
    fn eval<I: Input + ?Sized>(&self, _lane: usize, input: &I, t: f64, u: &mut [f64]) {
        input.eval(t, u);
    }
}

/// The inputs of the lanes of a group (the same signal for all, or one each). As an
/// [`Input`] it is what the driver plans held segments with: constant while every lane's is.
pub(crate) struct PerLane<'a, J: ?Sized, const L: usize> {
    /// lane `l`'s input
    pub inputs: [&'a J; L],
    /// whether all lanes share one input
    pub shared: bool,
}

impl<J: ?Sized, const L: usize> Clone for PerLane<'_, J, L> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<J: ?Sized, const L: usize> Copy for PerLane<'_, J, L> {}

impl<J: Input + ?Sized, const L: usize> Sampler for PerLane<'_, J, L> {
    #[inline(always)]
    fn eval<I: Input + ?Sized>(&self, lane: usize, _input: &I, t: f64, u: &mut [f64]) {
        self.inputs[lane].eval(t, u);
    }
}

impl<J: Input + ?Sized, const L: usize> Input for PerLane<'_, J, L> {
    fn n_inputs(&self) -> usize {
        self.inputs[0].n_inputs()
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        self.inputs[0].eval(t, u);
    }
    fn constant_until(&self, t: f64) -> f64 {
        if self.shared {
            return self.inputs[0].constant_until(t);
        }
        self.inputs
            .iter()
            .map(|i| i.constant_until(t))
            .fold(f64::INFINITY, f64::min)
    }
}
