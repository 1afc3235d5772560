//! [`Response`]: the samples of a run, each signal a contiguous slice.

use std::io::Write;

use super::plumbing::{Sink, Storage};
use super::step_info::{StepInfo, StepInfoOptions};
use crate::error::{Error, Result};
use crate::format::{Digits, real};
use crate::ss::StateSpace;

/// The result of a run: times, states and outputs on the grid (or every k-th sample of it,
/// see [`Record::every`](super::Record::every)), each signal a contiguous slice.
///
/// Storage is signal-major: state `i` is one slice over time, as is output `i`. A response can
/// be reused by a run with [`Record::reuse`](super::Record::reuse), which keeps its
/// allocations.
///
/// ```
/// use dynsys::prelude::*;
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let r = Rk4::new(0.01)?.step_response(&g, 0, 1.0)?;
/// assert_eq!(r.times().len(), r.n_samples());
/// assert_eq!(r.output(0).len(), 101);
/// assert_eq!(r.state(0).len(), 101);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// A step response of an LTI or delay model ([`Rk4::step_response`](super::Rk4::step_response))
/// remembers the model it came from, so that [`step_info`](Self::step_info) takes the model's
/// dc gain as the steady state (as python-control's and MATLAB's `stepinfo(sys)` do), not the
/// last sample.
///
/// Two responses are equal (`==`) when their samples are: the model a step response
/// remembers is where the samples came from, not part of them.
///
/// Deserialisation (feature `serde`) checks the lengths against the declared sizes (without
/// overflow), that every value is finite and that the times increase.
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawResponse"))]
pub struct Response {
    pub(crate) t: Vec<f64>,
    /// signal-major: state i occupies `x[i * n_samples .. (i + 1) * n_samples]`
    pub(crate) x: Vec<f64>,
    pub(crate) y: Vec<f64>,
    n_states: usize,
    n_outputs: usize,
    n_samples: usize,
    /// the model whose step response this is, if it is one
    #[cfg_attr(feature = "serde", serde(default))]
    pub(crate) step_of: Option<Box<StepOf>>,
}

impl PartialEq for Response {
    fn eq(&self, other: &Response) -> bool {
        (self.n_states, self.n_outputs, self.n_samples)
            == (other.n_states, other.n_outputs, other.n_samples)
            && self.t == other.t
            && self.x == other.x
            && self.y == other.y
    }
}

/// The model a step response came from: its stepped input alone, the step's height, and
/// whether its poles decide if there is a steady state.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct StepOf {
    /// The model from the stepped input to the outputs (the delay-free form of a delay model:
    /// the same dc gain).
    pub(crate) model: StateSpace,
    /// The height of the step.
    pub(crate) amplitude: f64,
    /// True when the model's poles are the response's (not for a delay model's delay-free
    /// form): a pole off the origin with `Re p >= 0` then means there is no steady state.
    pub(crate) check_poles: bool,
}

/// A [`Response`] as serialised, checked on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawResponse {
    t: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    n_states: usize,
    n_outputs: usize,
    n_samples: usize,
    #[serde(default)]
    step_of: Option<Box<StepOf>>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawResponse> for Response {
    type Error = Error;
    fn try_from(r: RawResponse) -> Result<Response> {
        let ns = r.n_samples;
        crate::error::check_length("sample times of a response", r.t.len(), ns)?;
        // the signal counts are bounded even without samples (a response of 0 samples and
        // usize::MAX states is no response a run makes)
        crate::limits::check_storage(
            "signals of a response (states + outputs)",
            r.n_states as f64 + r.n_outputs as f64,
        )?;
        for (what, v, k) in [("states", &r.x, r.n_states), ("outputs", &r.y, r.n_outputs)] {
            let want = k.checked_mul(ns).ok_or_else(|| Error::TooLarge {
                what: format!("{what} of a response ({k} signals of {ns} samples)"),
                requested: k as f64 * ns as f64,
                limit: usize::MAX as f64,
            })?;
            crate::error::check_length(
                &format!("{what} of a response (signals × samples)"),
                v.len(),
                want,
            )?;
            crate::error::check_finite(&format!("{what} of a response"), v)?;
        }
        crate::error::check_finite("sample times of a response", &r.t)?;
        if let Some(k) = r.t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::Invalid {
                what: format!(
                    "sample times of a response must increase: t[{k}] = {} is followed by {}",
                    crate::error::num(r.t[k]),
                    crate::error::num(r.t[k + 1])
                ),
            });
        }
        if let Some(s) = &r.step_of {
            crate::error::check_length("inputs of a step response's model", s.model.n_inputs(), 1)?;
            crate::error::check_length(
                "outputs of a step response's model",
                s.model.n_outputs(),
                r.n_outputs,
            )?;
            if !s.amplitude.is_finite() {
                return Err(Error::InvalidParameter {
                    name: "step amplitude".into(),
                    value: s.amplitude,
                    reason: "must be finite".into(),
                });
            }
        }
        Ok(Response {
            t: r.t,
            x: r.x,
            y: r.y,
            n_states: r.n_states,
            n_outputs: r.n_outputs,
            n_samples: ns,
            step_of: r.step_of,
        })
    }
}

/// Writes samples into the storage of a [`Response`], sized beforehand without filling what
/// the run writes (see [`Response::record_many`]). Holds the buffers as slices (not the
/// response) so the compiler can keep their addresses in registers inside the loop.
pub(crate) struct Recorder<'a> {
    t: &'a mut [f64],
    x: &'a mut [f64],
    y: &'a mut [f64],
    n: usize,
    p: usize,
    ns: usize,
    j: usize,
    every: usize,
}

impl Sink for Recorder<'_> {
    fn every(&self) -> usize {
        self.every
    }
    fn strict(&self) -> bool {
        false // a failed run leaves the response unspecified
    }
    #[inline(always)]
    fn storage(&mut self) -> Option<Storage<'_>> {
        Some(Storage {
            t: self.t,
            x: self.x,
            y: self.y,
            ns: self.ns,
            next: self.j,
        })
    }
    #[inline(always)]
    fn stored(&mut self, count: usize) {
        self.j = (self.j + count).min(self.ns);
    }
    #[inline(always)]
    fn record(&mut self, t: f64, x: &[f64], y: &[f64]) {
        let (j, ns) = (self.j, self.ns);
        if j >= ns {
            return; // cannot happen: a run records exactly n_samples samples
        }
        self.t[j] = t;
        for (i, v) in x.iter().enumerate() {
            self.x[i * ns + j] = *v;
        }
        for (i, v) in y.iter().enumerate() {
            self.y[i * ns + j] = *v;
        }
        self.j = j + 1;
    }
}

impl<'a> Recorder<'a> {
    /// A recorder on `r`'s vectors, which `record_many` has sized for `sizes`.
    fn on(r: &'a mut Response, (n, p, ns, every): Sizes) -> Recorder<'a> {
        Recorder {
            t: &mut r.t[..ns],
            x: &mut r.x[..n * ns],
            y: &mut r.y[..p * ns],
            n,
            p,
            ns,
            j: 0,
            every,
        }
    }

    /// Writes NaN into the samples `j..ns` a run did not record (it failed).
    fn fill_rest(&mut self) {
        let (ns, j) = (self.ns, self.j);
        self.t[j..].fill(f64::NAN);
        for i in 0..self.n {
            self.x[i * ns + j..(i + 1) * ns].fill(f64::NAN);
        }
        for i in 0..self.p {
            self.y[i * ns + j..(i + 1) * ns].fill(f64::NAN);
        }
        self.j = ns;
    }
}

/// Whether every value is finite: `v · 0` is `±0` for a finite `v` and NaN for ±∞ and NaN,
/// summed in eight independent lanes (whole vector registers: about half an instruction a
/// value, where a test per value with its branch costs several).
fn all_finite(v: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let mut chunks = v.chunks_exact(8);
    for c in &mut chunks {
        for (a, x) in acc.iter_mut().zip(c) {
            *a += x * 0.0;
        }
    }
    let rest: f64 = chunks.remainder().iter().map(|x| x * 0.0).sum();
    acc.iter().sum::<f64>() + rest == 0.0
}

/// The error of a non-finite output `i` at time `t`.
pub(crate) fn non_finite_output(i: usize, t: f64, value: f64) -> Error {
    Error::NonFinite {
        what: format!(
            "output {i} of the run at t = {} (a non-finite input through D, or the model's \
             outputs; a Dynamics model with more outputs than states must implement outputs)",
            crate::error::num(t)
        ),
        index: i,
        value,
    }
}

/// States, outputs, samples and decimation of what a run records.
pub(crate) type Sizes = (usize, usize, usize, usize);

/// `v` with `len` values, none of them written twice by sizing and the run: kept values are
/// overwritten by the run; new storage comes zeroed from the allocator (`vec![0.0; len]`:
/// `calloc`, whose large blocks are fresh pages the system zeroes anyway — nothing written
/// before the run writes it), the allocation tried first so that a failure is an error, not an
/// abort. Only a vector that shrank within its capacity and grows back is filled first.
fn size_for_run(what: &str, v: &mut Vec<f64>, len: usize) -> Result<()> {
    if len <= v.len() {
        v.truncate(len);
    } else if len <= v.capacity() {
        v.resize(len, 0.0);
    } else {
        *v = Vec::new();
        let mut probe: Vec<f64> = Vec::new();
        probe.try_reserve_exact(len).map_err(|_| Error::TooLarge {
            what: format!("{what} of the response (the allocation failed: not enough memory)"),
            requested: len as f64,
            limit: crate::limits::MAX_STORED_VALUES as f64,
        })?;
        drop(probe);
        *v = vec![0.0; len];
    }
    Ok(())
}

impl Response {
    /// Sizes the storage for `ns` samples of `n` states and `p` outputs (keeping allocations,
    /// never writing twice what the run writes: see [`size_for_run`]) and runs `fill` with a recorder writing
    /// into it. Samples a failed run did not record are NaN. The sizes were checked against
    /// [`MAX_STORED_VALUES`](crate::limits::MAX_STORED_VALUES) first.
    ///
    /// # Errors
    /// `fill`'s error; [`Error::TooLarge`] beyond the limit or when the allocation fails; [`Error::NonFinite`]
    /// for the first output sample that is not finite.
    pub(crate) fn record_with(
        &mut self,
        sizes: Sizes,
        fill: impl FnOnce(&mut Recorder<'_>) -> Result<()>,
    ) -> Result<()> {
        self.prepare(sizes)?;
        // the recorder a local of this function (not in an array handed to a closure, as in
        // record_many), so the compiler keeps its fields in registers in the stepping loop
        let mut rec = Recorder::on(self, sizes);
        let status = fill(&mut rec);
        rec.fill_rest();
        self.n_samples = sizes.2;
        status?;
        self.check_outputs()
    }

    /// Sizes the storage of a run recording `sizes` (see [`size_for_run`]), no samples until
    /// the run is done.
    ///
    /// # Errors
    /// [`Error::TooLarge`] beyond [`MAX_STORED_VALUES`](crate::limits::MAX_STORED_VALUES) or
    /// when the allocation fails.
    fn prepare(&mut self, (n, p, ns, _): Sizes) -> Result<()> {
        // no samples until filled (if the run panics, no samples are left)
        (self.n_states, self.n_outputs, self.n_samples) = (n, p, 0);
        self.step_of = None;
        crate::limits::check_storage(
            format_args!(
                "values the run would store ({ns} samples of t, {n} states and {p} outputs)"
            ),
            ns as f64 * (1 + n + p) as f64,
        )?;
        size_for_run("times", &mut self.t, ns)?;
        size_for_run("states", &mut self.x, n * ns)?;
        size_for_run("outputs", &mut self.y, p * ns)
    }

    /// [`record_with`](Self::record_with) for several responses at once (`sizes(i)` those
    /// of `responses[i]`, `recs[i]` writing into it, `fill` one result each).
    #[cfg_attr(not(feature = "rayon"), allow(dead_code))] // the batches' (feature rayon)
    pub(crate) fn record_many(
        responses: &mut [Response],
        sizes: impl Fn(usize) -> Sizes,
        fill: impl FnOnce(&mut [Recorder<'_>]) -> Vec<Result<()>>,
    ) -> Vec<Result<()>> {
        let count = responses.len();
        for (i, r) in responses.iter_mut().enumerate() {
            if let Err(e) = r.prepare(sizes(i)) {
                return vec![Err(e); count];
            }
        }
        let mut status = if let [one] = responses {
            let mut recs = [Recorder::on(one, sizes(0))];
            let out = fill(&mut recs);
            recs[0].fill_rest();
            out
        } else {
            let mut recs: Vec<Recorder<'_>> = (responses.iter_mut().enumerate())
                .map(|(i, r)| Recorder::on(r, sizes(i)))
                .collect();
            let out = fill(&mut recs);
            for rec in &mut recs {
                rec.fill_rest();
            }
            out
        };
        status.resize_with(count, || Ok(()));
        for (i, (r, st)) in responses.iter_mut().zip(&mut status).enumerate() {
            r.n_samples = sizes(i).2;
            if st.is_ok() {
                *st = r.check_outputs();
            }
        }
        status
    }

    /// The first output sample that is not finite, as an error naming its index and time (a
    /// NaN input through D, a NaN or overflowing user `outputs`). One pass over the outputs
    /// after the run, branch-free while they are finite (it vectorises), instead of a test in
    /// every recorded sample; the exact sample is then found in the stored values.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for the first non-finite output sample.
    fn check_outputs(&self) -> Result<()> {
        if all_finite(&self.y) {
            return Ok(());
        }
        let ns = self.n_samples;
        for j in 0..ns {
            for i in 0..self.n_outputs {
                let v = self.y[i * ns + j];
                if !v.is_finite() {
                    return Err(non_finite_output(i, self.t[j], v));
                }
            }
        }
        Ok(())
    }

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

    /// Step-response figures of the response's one output with the default options (rise time
    /// 10–90 %, settling band 2 %). See [`StepInfo`].
    ///
    /// The steady state is the model's dc gain times the step when the response is a step
    /// response of an LTI or delay model ([`Rk4::step_response`](super::Rk4::step_response)),
    /// as python-control's and MATLAB's `stepinfo(sys)` take it — not the last sample, which
    /// a run short of the settling misjudges (1/(s+1)³ to t = 10 s reports 0.9972). For any
    /// other response (a nonlinear model, a forced response, a response read from data) it is
    /// the last sample: figures of a bare signal.
    ///
    /// # Errors
    /// [`Error::Invalid`] unless the response has exactly one output (a MIMO response never
    /// silently gives output 0's figures: name the output with
    /// [`step_info_of`](Self::step_info_of)); otherwise as
    /// [`step_info_with`](Self::step_info_with).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // w_n = 1, zeta = 0.5: overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 16.3 %
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0, 1.0])?.to_state_space()?;
    /// let info = Rk4::new(1e-3)?.step_response(&g, 0, 30.0)?.step_info()?;
    /// let want = 100.0 * (-std::f64::consts::PI * 0.5 / 0.75f64.sqrt()).exp();
    /// assert!((info.overshoot - want).abs() < 1e-3);
    /// assert!((info.peak_time - std::f64::consts::PI / 0.75f64.sqrt()).abs() < 1e-3);
    /// assert_eq!(info.steady_state, 1.0); // the dc gain
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn step_info(&self) -> Result<StepInfo> {
        if self.n_outputs != 1 {
            return Err(Error::Invalid {
                what: format!(
                    "step_info of a response with {} outputs: say which one with \
                     step_info_of(output) (or step_info_with)",
                    self.n_outputs
                ),
            });
        }
        self.step_info_with(0, None, &StepInfoOptions::default())
    }

    /// Step-response figures of output `output` with the default options; the steady state as
    /// [`step_info`](Self::step_info) takes it.
    ///
    /// # Errors
    /// As [`step_info_with`](Self::step_info_with).
    pub fn step_info_of(&self, output: usize) -> Result<StepInfo> {
        self.step_info_with(output, None, &StepInfoOptions::default())
    }

    /// The steady state of output `output` under the step, when the response is a step
    /// response of an LTI or delay model: its dc gain times the step. `None` for a bare
    /// signal.
    ///
    /// # Errors
    /// [`Error::Invalid`] when the model has no steady state: a pole off the origin with
    /// `Re p >= 0` (in discrete time `|z| >= 1`: it grows or oscillates for ever), or an output that integrates the step
    /// (a dc gain of ±∞); as [`StateSpace::dc_gain`] otherwise.
    pub fn steady_state(&self, output: usize) -> Result<Option<f64>> {
        crate::error::check_index("output", output, self.n_outputs)?;
        let Some(s) = &self.step_of else {
            return Ok(None);
        };
        if s.check_poles
            && let Some(p) = s.model.poles()?.into_iter().find(|p| {
                // an integrator (s = 0, z = 1) shows in the dc gain instead
                if s.model.is_discrete() {
                    p.norm() >= 1.0 && (p.re != 1.0 || p.im != 0.0)
                } else {
                    p.re >= 0.0 && (p.re != 0.0 || p.im != 0.0)
                }
            })
        {
            return Err(Error::Invalid {
                what: format!(
                    "the model has no steady state: its pole {} does not decay; pass the \
                     value the figures are to refer to to step_info_with",
                    crate::error::complex(p)
                ),
            });
        }
        let g = s.model.dc_gain()?[(output, 0)] * s.amplitude;
        if !g.is_finite() {
            return Err(Error::Invalid {
                what: format!(
                    "output {output} has no steady state: it integrates the step (dc gain {})",
                    crate::error::num(g)
                ),
            });
        }
        Ok(Some(g))
    }

    /// Step-response figures of output `output`, with steady-state value `y_final` (if
    /// `None`: the model's dc gain times the step for a step response of an LTI or delay
    /// model, see [`steady_state`](Self::steady_state); the last sample otherwise) and the
    /// given options.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad output index; as
    /// [`steady_state`](Self::steady_state); otherwise as [`StepInfo::from_signal`].
    pub fn step_info_with(
        &self,
        output: usize,
        y_final: Option<f64>,
        options: &StepInfoOptions,
    ) -> Result<StepInfo> {
        crate::error::check_index("output", output, self.n_outputs)?;
        let y_final = match y_final {
            Some(v) => Some(v),
            None => self.steady_state(output)?,
        };
        StepInfo::from_signal(self.times(), self.output(output), y_final, options)
    }

    /// Writes the response as CSV: a header `t,x0,…,y0,…` and one line per sample, values
    /// in Rust's shortest round-trip form.
    ///
    /// # Errors
    /// The writer's I/O errors.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
    /// let r = Rk4::new(0.5)?.step_response(&g, 0, 1.0)?;
    /// let mut csv = Vec::new();
    /// r.write_csv(&mut csv).unwrap();
    /// let text = String::from_utf8(csv).unwrap();
    /// assert_eq!(text.lines().next(), Some("t,x0,y0"));
    /// assert_eq!(text.lines().count(), 4);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn write_csv<W: Write>(&self, writer: W) -> std::io::Result<()> {
        let mut w = std::io::BufWriter::new(writer);
        write!(w, "t")?;
        for i in 0..self.n_states {
            write!(w, ",x{i}")?;
        }
        for i in 0..self.n_outputs {
            write!(w, ",y{i}")?;
        }
        writeln!(w)?;
        for k in 0..self.n_samples {
            write!(w, "{}", self.t[k])?;
            for i in 0..self.n_states {
                write!(w, ",{}", self.x[i * self.n_samples + k])?;
            }
            for i in 0..self.n_outputs {
                write!(w, ",{}", self.y[i * self.n_samples + k])?;
            }
            writeln!(w)?;
        }
        w.flush()
    }
}

/// A summary: the number of samples and the time span, then one aligned line per state and
/// output with its initial, final, least and greatest value. Numbers by the crate's rule
/// ([`dynsys::format`](mod@crate::format): `{:.4}` shows 4 significant digits). The samples
/// themselves are in [`times`](Response::times), [`state`](Response::state),
/// [`output`](Response::output) and [`write_csv`](Response::write_csv).
///
/// ```
/// use dynsys::prelude::*;
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let r = Rk4::new(0.01)?.step_response(&g, 0, 1.0)?;
/// assert_eq!(format!("{r:.4}"), "\
/// 101 samples, t = 0 … 1 s
///     initial   final  min     max
/// x0        0  0.6321    0  0.6321
/// y0        0  0.6321    0  0.6321");
/// # Ok::<(), dynsys::Error>(())
/// ```
impl std::fmt::Display for Response {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let d = Digits::of(f);
        let ns = self.n_samples;
        let (t0, t1) = match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) => (*a, *b),
            _ => return write!(f, "0 samples"),
        };
        write!(f, "{ns} samples, t = {} … {} s", real(t0, d), real(t1, d))?;
        let mut rows: Vec<[String; 5]> = vec![[
            String::new(),
            "initial".into(),
            "final".into(),
            "min".into(),
            "max".into(),
        ]];
        let signals = (0..self.n_states)
            .map(|i| (format!("x{i}"), self.state(i)))
            .chain((0..self.n_outputs).map(|i| (format!("y{i}"), self.output(i))));
        for (name, v) in signals {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            rows.push([
                name,
                real(v[0], d),
                real(v[ns - 1], d),
                real(lo, d),
                real(hi, d),
            ]);
        }
        let widths: Vec<usize> = (0..5)
            .map(|j| rows.iter().map(|r| r[j].chars().count()).max().unwrap_or(0))
            .collect();
        for row in &rows {
            let mut line = format!("{:<w$}", row[0], w = widths[0]);
            for j in 1..5 {
                line.push_str(&format!("  {:>w$}", row[j], w = widths[j]));
            }
            write!(f, "\n{}", line.trim_end())?;
        }
        Ok(())
    }
}
