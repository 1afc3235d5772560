//! [`DelayedSystem`]: the one delay model — an LTI core with pure delays fed back around it
//! (linear-fractional form), closed under series, parallel and feedback, so delays sit
//! anywhere: at inputs and outputs, in forward and feedback paths, several of them.
//!
//! ```text
//!        ┌──────────────┐
//!  u ───►│              ├───► y        dx/dt = A x + B1 u + B2 w
//!        │   core  P    │              y     = C1 x + D11 u + D12 w
//!  w ───►│              ├───► z        z     = C2 x + D21 u + D22 w
//!   ▲    └──────────────┘     │
//!   └──── w_i(t) = z_i(t − τ_i) ◄─┘
//! ```
//!
//! This is the form of ControlSystems.jl's `DelayLtiSystem`. The transfer matrix is the lower
//! linear-fractional transformation `G(s) = P11 + P12 Δ (I − P22 Δ)⁻¹ P21` with
//! `Δ = diag(e^{−τ_i s})`, evaluated exactly by [`DelayedSystem::eval`]; [`DelayedSystem::pade`]
//! replaces every delay by its Padé approximation and returns a plain
//! [`StateSpace`]; the RK4 integrator simulates the delays exactly (the method of steps, see
//! [`sim`](crate::sim)); [`connect`](crate::connect) takes delayed blocks.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::pade_state_space;
use crate::error::{Error, Result, check_non_negative};
use crate::interconnect::{Wiring, append, close};
use crate::lti::{FeedbackSign, TimeDomain};
use crate::sim::Input;
use crate::sim::plumbing::{Dims, RunRk4, Sink, Start};
use crate::sim::stability::ModesMatrix;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// An LTI system with internal delays in linear-fractional form: a core `P` from `[u; w]` to
/// `[y; z]` and delays `τ_i ≥ 0` with `w_i(t) = z_i(t − τ_i)`.
///
/// ```text
///        ┌──────────────┐
///  u ───►│              ├───► y        dx/dt = A x + B1 u + B2 w
///        │   core  P    │              y     = C1 x + D11 u + D12 w
///  w ───►│              ├───► z        z     = C2 x + D21 u + D22 w
///   ▲    └──────────────┘     │
///   └──── w_i(t) = z_i(t − τ_i) ◄─┘
/// ```
///
///
/// Closed under [`series`](Self::series), [`parallel`](Self::parallel) and
/// [`feedback`](Self::feedback), so delays sit anywhere; the transfer matrix is the lower
/// linear-fractional transformation `G(s) = P11 + P12 Δ (I − P22 Δ)⁻¹ P21` with
/// `Δ = diag(e^{−τ_i s})` ([`eval`](Self::eval), exact); [`pade`](Self::pade) replaces every
/// delay by its Padé approximation; [`Rk4`](crate::sim::Rk4) simulates the delays exactly (the
/// method of steps); [`Block::delayed`](crate::connect::Block::delayed) puts one in a block
/// diagram. This is the form of ControlSystems.jl's `DelayLtiSystem`.
///
/// Before `t = 0` the system rests at its initial state: `x = x0`, `u = 0` and `w = 0`, so a
/// delayed signal reads `z = C2 x0` before the run (an output delay holds the output at `C x0`,
/// a delay in a feedback path feeds back `C x0`).
///
/// ```
/// use dynsys::prelude::*;
/// // mixing tank: first-order mixing (tau = 2 s) seen 5 s later at the measuring point
/// let g = TransferFunction::new(&[1.0], &[2.0, 1.0])?;
/// let sys = DelayedSystem::from_transfer_function(&g, 0.0, dynsys::delay::transport_lag(20.0, 4.0)?)?;
/// let r = Rk4::new(0.01)?.step_response(&sys, 0, 10.0)?;
/// let y = r.output(0);
/// assert_eq!(y[499], 0.0);                                  // t = 4.99 s: nothing yet
/// let want = 1.0 - (-(10.0 - 5.0) / 2.0f64).exp();        // t = 10 s
/// assert!((y[1000] - want).abs() < 1e-9);
/// let approx = sys.pade(3)?;                                // G · Padé(3), a plain StateSpace
/// assert_eq!(approx.n_states(), 4);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// A delay in the forward path of a loop, and a second one in its feedback path:
/// ```
/// use dynsys::prelude::*;
/// let plant = DelayedSystem::new(TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?, 0.3, 0.0)?;
/// let sensor = DelayedSystem::pure_delay(0.2, 1)?;
/// let cl = plant.feedback(&sensor)?;               // y = G e^{-0.3 s} / (1 + G e^{-0.5 s}) r
/// assert_eq!(cl.delays(), &[0.3, 0.2][..]);
/// let w = 2.0;
/// let s = Complex64::new(0.0, w);
/// let g = 1.0 / (s + 1.0);
/// let want = g * (-0.3 * s).exp() / (1.0 + g * (-0.5 * s).exp());
/// assert!((cl.eval(s)[(0, 0)] - want).norm() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DelayedSystem {
    core: StateSpace,
    n_inputs: usize,
    n_outputs: usize,
    delays: Vec<f64>,
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for DelayedSystem {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(serde::Deserialize)]
        struct Raw {
            core: StateSpace,
            n_inputs: usize,
            n_outputs: usize,
            delays: Vec<f64>,
        }
        let r = Raw::deserialize(d)?;
        DelayedSystem::from_parts(r.core, r.n_inputs, r.n_outputs, r.delays)
            .map_err(serde::de::Error::custom)
    }
}

/// Offsets of the signals of the parts in a stacked system: per part, where its external
/// inputs `u`, delay inputs `w`, outputs `y` and delay outputs `z` start.
struct Layout {
    u: Vec<usize>,
    w: Vec<usize>,
    y: Vec<usize>,
    z: Vec<usize>,
}

impl Layout {
    fn of(parts: &[&DelayedSystem]) -> Layout {
        let (mut u, mut w, mut y, mut z) = (vec![], vec![], vec![], vec![]);
        let (mut ui, mut yo) = (0, 0);
        for p in parts {
            u.push(ui);
            w.push(ui + p.n_inputs);
            ui += p.n_inputs + p.n_delays();
            y.push(yo);
            z.push(yo + p.n_outputs);
            yo += p.n_outputs + p.n_delays();
        }
        Layout { u, w, y, z }
    }
}

impl DelayedSystem {
    /// A delay model from its core `P` (inputs `[u; w]`, outputs `[y; z]`) with `n_inputs`
    /// external inputs, `n_outputs` external outputs and one delay `τ_i` per remaining
    /// input/output pair.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if the core does not have `n_inputs + delays.len()` inputs
    /// and `n_outputs + delays.len()` outputs; [`Error::InvalidParameter`] naming a negative or
    /// non-finite delay; [`Error::Invalid`] for a discrete-time core with states and delays (delays in discrete time are `z^{-k}`:
    /// [`TransferFunction::delay_samples`]). A delay model without delays may be discrete: it
    /// is its core.
    pub fn from_parts(
        core: StateSpace,
        n_inputs: usize,
        n_outputs: usize,
        delays: Vec<f64>,
    ) -> Result<DelayedSystem> {
        let q = delays.len();
        if core.n_inputs() != n_inputs + q || core.n_outputs() != n_outputs + q {
            return Err(Error::DimensionMismatch {
                what: format!(
                    "core of a delay model (outputs, inputs) = (outputs + delays, inputs + \
                     delays) for {n_outputs} outputs, {n_inputs} inputs and {q} delays"
                ),
                expected: (n_outputs + q, n_inputs + q),
                found: (core.n_outputs(), core.n_inputs()),
            });
        }
        for (i, &t) in delays.iter().enumerate() {
            check_non_negative(&format!("delay {i}"), t)?;
        }
        if q > 0 && core.is_discrete() && core.n_states() > 0 {
            // in discrete time a delay of k samples is z^-k, rational and exact
            return Err(Error::Invalid {
                what: format!(
                    "a delay model has a continuous-time core; this one is {}: in discrete \
                     time a delay of k samples is z^-k, exact (TransferFunction::delay_samples, \
                     StateSpace::delay_samples)",
                    core.domain()
                ),
            });
        }
        // delays live in continuous time; a static core joins it
        let core = if q > 0 && core.n_states() == 0 {
            core.in_domain(TimeDomain::Continuous)
        } else {
            core
        };
        Ok(DelayedSystem {
            core,
            n_inputs,
            n_outputs,
            delays,
        })
    }

    /// A pure delay `y(t) = u(t − td)` on each of `channels` signals.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite delay; [`Error::TooLarge`]
    /// when its core's `(2 channels)²` entries exceed
    /// [`MAX_STORED_VALUES`](crate::limits::MAX_STORED_VALUES).
    pub fn pure_delay(td: f64, channels: usize) -> Result<DelayedSystem> {
        check_non_negative("delay Td", td)?;
        let k = channels;
        crate::limits::check_storage(
            format_args!("entries of the core of a pure delay on {k} channels ((2k)²)"),
            4.0 * k as f64 * k as f64,
        )?;
        let mut d = DMatrix::zeros(2 * k, 2 * k);
        for i in 0..k {
            d[(i, k + i)] = 1.0; // y = w
            d[(k + i, i)] = 1.0; // z = u
        }
        let core = StateSpace::from_gain(d)?;
        DelayedSystem::from_parts(core, k, k, vec![td; k])
    }

    /// `model` with a delay `input_delay` on every input and `output_delay` on every output
    /// (s): `G(s) e^{−(Ti + To) s}`. A zero delay adds no delay channel.
    ///
    /// In the time domain the model's state is driven by `u(t − Ti)` and the output seen is
    /// `y(t − To)`; with a non-zero `x0` the two placements differ: an input delay lets the
    /// free response through at once, an output delay holds the output at `C x0` until `To`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the delay that is negative or not finite.
    pub fn new(model: StateSpace, input_delay: f64, output_delay: f64) -> Result<DelayedSystem> {
        check_non_negative("input delay", input_delay)?;
        check_non_negative("output delay", output_delay)?;
        let (m, p) = (model.n_inputs(), model.n_outputs());
        let mut sys = DelayedSystem::from(model);
        if input_delay > 0.0 {
            sys = DelayedSystem::pure_delay(input_delay, m)?.series(&sys)?;
        }
        if output_delay > 0.0 {
            sys = sys.series(&DelayedSystem::pure_delay(output_delay, p)?)?;
        }
        Ok(sys)
    }

    /// `G(s)` (a proper transfer function) with input and output delays, as
    /// [`new`](Self::new).
    ///
    /// # Errors
    /// As [`new`](Self::new); [`Error::Improper`] for an improper `g`.
    pub fn from_transfer_function(
        g: &TransferFunction,
        input_delay: f64,
        output_delay: f64,
    ) -> Result<DelayedSystem> {
        DelayedSystem::new(g.to_state_space()?, input_delay, output_delay)
    }

    /// The unity negative-feedback loop `u(t) = r(t) − y(t − td)` around `forward` — the
    /// measured value of the chapter's mixing tank or thickness gauge (Fig. 4-73),
    /// `b(t) = y(t − Td)` (4-219), fed back to a controller that is part of the forward model
    /// (e.g. `plant · controller`). The forward model must be square; it may have a direct
    /// feedthrough (`D ≠ 0`): the delay breaks the algebraic loop.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // plant 1/(s + 1) with gain 0.5, delay 1 s, unity feedback
    /// let g = TransferFunction::new(&[0.5], &[1.0, 1.0])?.to_state_space()?;
    /// let lp = DelayedSystem::delayed_feedback(&g, 1.0)?;
    /// let r = Rk4::new(0.01)?.step_response(&lp, 0, 2.0)?;
    /// // method of steps by hand on [1, 2]: y = K(1−K) + (K²(t−1) + K(K − e^{−1})) e^{−(t−1)}
    /// let k: f64 = 0.5;
    /// let want = k * (1.0 - k) + (k * k + k * (k - (-1.0f64).exp())) * (-1.0f64).exp();
    /// assert!((r.output(0)[200] - want).abs() < 1e-10);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite delay;
    /// [`Error::DimensionMismatch`] if `forward` is not square.
    pub fn delayed_feedback(forward: &StateSpace, td: f64) -> Result<DelayedSystem> {
        check_non_negative("loop delay Td", td)?;
        let p = forward.n_outputs();
        if forward.n_inputs() != p {
            return Err(Error::DimensionMismatch {
                what: "forward model of a unity-feedback loop (outputs must equal inputs)".into(),
                expected: (p, p),
                found: (p, forward.n_inputs()),
            });
        }
        DelayedSystem::from(forward.clone()).feedback(&DelayedSystem::pure_delay(td, p)?)
    }

    /// The core `P` from `[u; w]` to `[y; z]`.
    pub fn core(&self) -> &StateSpace {
        &self.core
    }
    /// The delays `τ_i` (s), one per delay channel.
    pub fn delays(&self) -> &[f64] {
        &self.delays
    }
    /// Number of delay channels.
    pub fn n_delays(&self) -> usize {
        self.delays.len()
    }
    /// Number of states (the core's).
    pub fn n_states(&self) -> usize {
        self.core.n_states()
    }
    /// Number of external inputs.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }
    /// Number of external outputs.
    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// The transfer matrix at a complex `s` with the exact delays:
    /// `P11 + P12 Δ (I − P22 Δ)⁻¹ P21`, `Δ = diag(e^{−τ_i s})` (p×m). Where `I − P22 Δ` is
    /// singular (a pole of the delay loop) the entries are infinite.
    pub fn eval(&self, s: Complex64) -> DMatrix<Complex64> {
        let (m, p, q) = (self.n_inputs, self.n_outputs, self.n_delays());
        let g = self.core.eval(s);
        let p11 = g.view((0, 0), (p, m)).into_owned();
        if q == 0 {
            return p11;
        }
        let delta: Vec<Complex64> = self.delays.iter().map(|t| (-s * *t).exp()).collect();
        let p12d = DMatrix::from_fn(p, q, |i, j| g[(i, m + j)] * delta[j]);
        let p22d = DMatrix::from_fn(q, q, |i, j| g[(p + i, m + j)] * delta[j]);
        let p21 = g.view((p, 0), (q, m)).into_owned();
        let e = DMatrix::<Complex64>::identity(q, q) - p22d;
        match e.lu().solve(&p21) {
            Some(x) if x.iter().all(|v| v.is_finite()) => p11 + p12d * x,
            _ => DMatrix::from_element(p, m, Complex64::new(f64::INFINITY, 0.0)),
        }
    }

    /// [`eval`](Self::eval) on the imaginary axis, `G(jω)` for every ω of `w` (rad/s).
    pub fn freq_response(&self, w: &[f64]) -> Vec<DMatrix<Complex64>> {
        w.iter()
            .map(|&wi| self.eval(Complex64::new(0.0, wi)))
            .collect()
    }

    /// A delay-free approximation: every delay replaced by its Padé approximation of equal
    /// degrees `order` (the balanced realisation of [`pade_state_space`]; a zero delay or
    /// order 0 by a unit gain), the loop `w = Padé(z)` closed. States: the core's, then the
    /// Padé sections' channel by channel.
    ///
    /// # Errors
    /// As [`pade_state_space`]; [`Error::AlgebraicLoop`] if closing the loop of direct
    /// feedthroughs is singular.
    pub fn pade(&self, order: usize) -> Result<StateSpace> {
        let blocks = self
            .delays
            .iter()
            .map(|&t| pade_state_space(t, order))
            .collect::<Result<Vec<_>>>()?;
        self.close_delays(&blocks.iter().collect::<Vec<_>>())
            .map(|d| d.core)
    }

    /// The system with delay channel `i` replaced by the SISO block `blocks[i]`
    /// (`w_i = block_i(z_i)`) for every channel given (`blocks.len() == n_delays`), as a delay
    /// model without those delays.
    fn close_delays(&self, blocks: &[&StateSpace]) -> Result<DelayedSystem> {
        let (m, p, q) = (self.n_inputs, self.n_outputs, self.n_delays());
        let mut parts: Vec<&StateSpace> = vec![&self.core];
        parts.extend_from_slice(blocks);
        let stacked = append(&parts)?;
        // stacked inputs: [u; w; block inputs], outputs [y; z; block outputs]
        let mut wiring = Wiring::zeros(m + 2 * q, p + 2 * q, m, p);
        for j in 0..m {
            wiring.n[(j, j)] = 1.0;
        }
        for i in 0..q {
            wiring.m[(m + i, p + q + i)] = 1.0; // w_i ← block output i
            wiring.m[(m + q + i, p + i)] = 1.0; // block input i ← z_i
        }
        for i in 0..p {
            wiring.sy[(i, i)] = 1.0;
        }
        let core = close(&stacked, &wiring, |_| {
            "the loop of direct feedthroughs through the delays is singular".into()
        })?;
        DelayedSystem::from_parts(core, m, p, vec![])
    }

    /// The same system with the zero delays closed into the core (`w_i = z_i` where
    /// `τ_i = 0`), so every remaining delay is positive.
    ///
    /// # Errors
    /// [`Error::AlgebraicLoop`] if the zero-delay loop of direct feedthroughs is singular.
    pub fn without_zero_delays(&self) -> Result<DelayedSystem> {
        if self.delays.iter().all(|t| *t > 0.0) {
            return Ok(self.clone());
        }
        let (m, p, q) = (self.n_inputs, self.n_outputs, self.n_delays());
        let keep: Vec<usize> = (0..q).filter(|&i| self.delays[i] > 0.0).collect();
        let k = keep.len();
        let mut wiring = Wiring::zeros(m + q, p + q, m + k, p + k);
        for j in 0..m {
            wiring.n[(j, j)] = 1.0;
        }
        for (i, &t) in self.delays.iter().enumerate() {
            if t == 0.0 {
                wiring.m[(m + i, p + i)] = 1.0;
            }
        }
        for (c, &i) in keep.iter().enumerate() {
            wiring.n[(m + i, m + c)] = 1.0;
            wiring.sy[(p + c, p + i)] = 1.0;
        }
        for i in 0..p {
            wiring.sy[(i, i)] = 1.0;
        }
        let core = close(&self.core, &wiring, |_| {
            "the loop of direct feedthroughs through zero delays is singular".into()
        })?;
        DelayedSystem::from_parts(core, m, p, keep.iter().map(|&i| self.delays[i]).collect())
    }

    /// Interconnects `parts` (stacked, their delays kept): `external` says which part input
    /// each external input drives (`(part, input, gain)`, several entries may share an external
    /// input), `links` which part output drives which part input (`(from part, output, to
    /// part, input, gain)`), `outputs` which part outputs sum into each external output.
    fn interconnect(
        parts: &[&DelayedSystem],
        n_ext_in: usize,
        external: &[(usize, usize, usize, f64)],
        links: &[(usize, usize, usize, usize, f64)],
        outputs: &[(usize, usize, usize)],
        n_ext_out: usize,
    ) -> Result<DelayedSystem> {
        let lay = Layout::of(parts);
        let q: usize = parts.iter().map(|p| p.n_delays()).sum();
        let stacked = append(&parts.iter().map(|p| &p.core).collect::<Vec<_>>())?;
        let mut w = Wiring::zeros(
            stacked.n_inputs(),
            stacked.n_outputs(),
            n_ext_in + q,
            n_ext_out + q,
        );
        for &(e, part, j, g) in external {
            w.n[(lay.u[part] + j, e)] += g;
        }
        for &(from, i, to, j, g) in links {
            w.m[(lay.u[to] + j, lay.y[from] + i)] += g;
        }
        for &(o, part, i) in outputs {
            w.sy[(o, lay.y[part] + i)] += 1.0;
        }
        let mut c = 0;
        let mut delays = Vec::with_capacity(q);
        for (k, part) in parts.iter().enumerate() {
            for (i, &t) in part.delays.iter().enumerate() {
                w.n[(lay.w[k] + i, n_ext_in + c)] = 1.0;
                w.sy[(n_ext_out + c, lay.z[k] + i)] = 1.0;
                delays.push(t);
                c += 1;
            }
        }
        let core = close(&stacked, &w, |_| {
            "I − D M is singular: an algebraic loop of direct feedthroughs".into()
        })?;
        DelayedSystem::from_parts(core, n_ext_in, n_ext_out, delays)
    }

    /// Series connection, `self` first: `y = other(self(u))`. Delays: `self`'s, then
    /// `other`'s.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if `other` has not as many inputs as `self` has outputs.
    pub fn series(&self, other: &DelayedSystem) -> Result<DelayedSystem> {
        if other.n_inputs != self.n_outputs {
            return Err(Error::LengthMismatch {
                what: "series: inputs of the second system (must equal outputs of the first)"
                    .into(),
                expected: self.n_outputs,
                found: other.n_inputs,
            });
        }
        let ext: Vec<_> = (0..self.n_inputs).map(|j| (j, 0, j, 1.0)).collect();
        let links: Vec<_> = (0..self.n_outputs).map(|i| (0, i, 1, i, 1.0)).collect();
        let outs: Vec<_> = (0..other.n_outputs).map(|i| (i, 1, i)).collect();
        DelayedSystem::interconnect(
            &[self, other],
            self.n_inputs,
            &ext,
            &links,
            &outs,
            other.n_outputs,
        )
    }

    /// Parallel connection: shared inputs, summed outputs.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if the input or output counts differ.
    pub fn parallel(&self, other: &DelayedSystem) -> Result<DelayedSystem> {
        if other.n_inputs != self.n_inputs || other.n_outputs != self.n_outputs {
            return Err(Error::DimensionMismatch {
                what: "parallel: the second system's (outputs, inputs) must equal the first's"
                    .into(),
                expected: (self.n_outputs, self.n_inputs),
                found: (other.n_outputs, other.n_inputs),
            });
        }
        let (m, p) = (self.n_inputs, self.n_outputs);
        let ext: Vec<_> = (0..m)
            .flat_map(|j| [(j, 0, j, 1.0), (j, 1, j, 1.0)])
            .collect();
        let outs: Vec<_> = (0..p).flat_map(|i| [(i, 0, i), (i, 1, i)]).collect();
        DelayedSystem::interconnect(&[self, other], m, &ext, &[], &outs, p)
    }

    /// Negative feedback of `self` (forward path) through `h` (feedback path):
    /// `u = r − h(y)`; inputs r, outputs y. Delays: `self`'s, then `h`'s.
    ///
    /// # Errors
    /// As [`feedback_with_sign`](Self::feedback_with_sign).
    pub fn feedback(&self, h: &DelayedSystem) -> Result<DelayedSystem> {
        self.feedback_with_sign(h, FeedbackSign::Negative)
    }

    /// Feedback with a chosen sign, `u = r + σ h(y)` (σ = −1 negative, +1 positive).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `h` does not map `self`'s outputs to its inputs;
    /// [`Error::AlgebraicLoop`] if the loop of direct (undelayed) feedthroughs is singular.
    pub fn feedback_with_sign(
        &self,
        h: &DelayedSystem,
        sign: FeedbackSign,
    ) -> Result<DelayedSystem> {
        let (m, p) = (self.n_inputs, self.n_outputs);
        if h.n_inputs != p || h.n_outputs != m {
            return Err(Error::DimensionMismatch {
                what: "feedback: the feedback system's (outputs, inputs) must be the forward \
                       system's (inputs, outputs)"
                    .into(),
                expected: (m, p),
                found: (h.n_outputs, h.n_inputs),
            });
        }
        let s = sign.value();
        let ext: Vec<_> = (0..m).map(|j| (j, 0, j, 1.0)).collect();
        let mut links: Vec<_> = (0..m).map(|j| (1, j, 0, j, s)).collect();
        links.extend((0..p).map(|i| (0, i, 1, i, 1.0)));
        let outs: Vec<_> = (0..p).map(|i| (i, 0, i)).collect();
        DelayedSystem::interconnect(&[self, h], m, &ext, &links, &outs, p)
    }
}

impl From<StateSpace> for DelayedSystem {
    /// A delay model without delays.
    fn from(core: StateSpace) -> DelayedSystem {
        let (m, p) = (core.n_inputs(), core.n_outputs());
        DelayedSystem {
            core,
            n_inputs: m,
            n_outputs: p,
            delays: vec![],
        }
    }
}

impl RunRk4 for DelayedSystem {
    fn dims(&self) -> Dims {
        Dims::of(self.n_states(), self.n_inputs, self.n_outputs)
    }
    fn sample_time(&self) -> Option<f64> {
        self.core.sample_time()
    }
    fn run_rk4<I: Input + ?Sized, K: Sink>(&self, start: Start<'_, I>, sink: &mut K) -> Result<()> {
        if self.core.is_discrete() {
            // no delays (a discrete core has none): the core's own recursion
            return self.core.run_rk4(start, sink);
        }
        let sys = self.without_zero_delays()?;
        let parts = (&sys.core, sys.n_inputs, sys.n_outputs, &sys.delays[..]);
        crate::sim::delayed::run(parts, start.input, start.x0, start.grid, sink)
    }
    fn modes_matrix<I: Input + ?Sized>(&self, _x0: &[f64], _input: &I) -> ModesMatrix<'_> {
        // the core the run steps (zero delays closed into it), the delays as its inputs
        Some(std::borrow::Cow::Owned(
            self.without_zero_delays().ok()?.core.a().clone(),
        ))
    }
    fn checks_own_step(&self) -> bool {
        // checked in the run, at the inner step
        true
    }
    fn step_source(&self, input: usize) -> Option<(StateSpace, bool)> {
        // every delay replaced by 1 (Padé of order 0): the same dc gain; its poles are not
        // the delayed loop's
        let free = self.pade(0).ok()?;
        Some((free.select_inputs(&[input]).ok()?, false))
    }
}
