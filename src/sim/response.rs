//! [`Response`]: the samples of a run, each signal a contiguous slice.

use std::io::Write;
use std::mem::MaybeUninit;

use super::plumbing::Sink;
use super::step_info::{StepInfo, StepInfoOptions};
use crate::error::{Error, Result};
use crate::format::{Digits, real};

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
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Response {
    pub(crate) t: Vec<f64>,
    /// signal-major: state i occupies `x[i * n_samples .. (i + 1) * n_samples]`
    pub(crate) x: Vec<f64>,
    pub(crate) y: Vec<f64>,
    n_states: usize,
    n_outputs: usize,
    n_samples: usize,
}

/// Writes samples into the storage of a [`Response`] (its vectors' spare capacity, written
/// once: never filled first). Holds the buffers as slices (not the response) so the compiler
/// can keep their addresses in registers inside the loop.
///
/// Invariant: samples `0..j` are written in full — `t[k]`, `x[i·ns + k]` for every `i < n`
/// and `y[i·ns + k]` for every `i < p` — for each `k < j`.
pub(crate) struct Recorder<'a> {
    t: &'a mut [MaybeUninit<f64>],
    x: &'a mut [MaybeUninit<f64>],
    y: &'a mut [MaybeUninit<f64>],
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
    fn record(&mut self, t: f64, x: &[f64], y: &[f64]) {
        let (j, ns) = (self.j, self.ns);
        // cannot happen (a run records exactly n_samples samples of n states and p
        // outputs), but the invariant must not depend on the caller
        if j >= ns || x.len() != self.n || y.len() != self.p {
            return;
        }
        self.t[j].write(t);
        for (i, v) in x.iter().enumerate() {
            self.x[i * ns + j].write(*v);
        }
        for (i, v) in y.iter().enumerate() {
            self.y[i * ns + j].write(*v);
        }
        self.j = j + 1;
    }
}

impl<'a> Recorder<'a> {
    /// A recorder on the spare capacity of `r`'s vectors, which `record_many` has cleared and
    /// reserved for the sizes.
    fn on(r: &'a mut Response, (n, p, ns, every): Sizes) -> Recorder<'a> {
        Recorder {
            t: &mut r.t.spare_capacity_mut()[..ns],
            x: &mut r.x.spare_capacity_mut()[..n * ns],
            y: &mut r.y.spare_capacity_mut()[..p * ns],
            n,
            p,
            ns,
            j: 0,
            every,
        }
    }

    /// Writes NaN into the samples `j..ns` a run did not record (it failed).
    fn fill_rest(&mut self) {
        let ns = self.ns;
        for k in self.j..ns {
            self.t[k].write(f64::NAN);
            for i in 0..self.n {
                self.x[i * ns + k].write(f64::NAN);
            }
            for i in 0..self.p {
                self.y[i * ns + k].write(f64::NAN);
            }
        }
        self.j = ns;
    }
}

/// States, outputs, samples and decimation of what a run records.
pub(crate) type Sizes = (usize, usize, usize, usize);

impl Response {
    /// Sizes the storage for `ns` samples of `n` states and `p` outputs (keeping allocations,
    /// never filling what is about to be written) and runs `fill` with a recorder writing
    /// into it. Samples a failed run did not record are NaN.
    pub(crate) fn record_with<R>(
        &mut self,
        sizes: Sizes,
        fill: impl FnOnce(&mut Recorder<'_>) -> R,
    ) -> R {
        Response::record_many(
            std::slice::from_mut(self),
            |_| sizes,
            |recs| fill(&mut recs[0]),
        )
    }

    /// [`record_with`](Self::record_with) for several responses at once (`sizes(i)` those
    /// of `responses[i]`, `recs[i]` writing into it).
    #[allow(unsafe_code)]
    pub(crate) fn record_many<R>(
        responses: &mut [Response],
        sizes: impl Fn(usize) -> Sizes,
        fill: impl FnOnce(&mut [Recorder<'_>]) -> R,
    ) -> R {
        for (i, r) in responses.iter_mut().enumerate() {
            let (n, p, ns, _) = sizes(i);
            let (nx, ny) = (n * ns, p * ns);
            for (v, len) in [(&mut r.t, ns), (&mut r.x, nx), (&mut r.y, ny)] {
                v.clear();
                v.reserve_exact(len);
            }
            // empty until filled (if `fill` panics, an empty response is left)
            (r.n_states, r.n_outputs, r.n_samples) = (n, p, 0);
        }
        // each recorder's (n, p, ns): the lengths its slices were cut to
        let mut one_dims = [(0, 0, 0)];
        let mut many_dims = Vec::new();
        let out = if let [one] = responses {
            let mut recs = [Recorder::on(one, sizes(0))];
            let out = fill(&mut recs);
            recs[0].fill_rest();
            one_dims[0] = (recs[0].n, recs[0].p, recs[0].ns);
            out
        } else {
            let mut recs: Vec<Recorder<'_>> = (responses.iter_mut().enumerate())
                .map(|(i, r)| Recorder::on(r, sizes(i)))
                .collect();
            let out = fill(&mut recs);
            for rec in &mut recs {
                rec.fill_rest();
            }
            many_dims = recs.iter().map(|r| (r.n, r.p, r.ns)).collect();
            out
        };
        let dims: &[(usize, usize, usize)] = if responses.len() == 1 {
            &one_dims
        } else {
            &many_dims
        };
        for (r, &(n, p, ns)) in responses.iter_mut().zip(dims) {
            // SAFETY: the recorder made on this response by `Recorder::on` cut its slices
            // `t`, `x`, `y` to the first ns, n·ns, p·ns elements of the vectors' spare
            // capacity (the vectors were cleared, so those are elements 0..ns, 0..n·ns,
            // 0..p·ns, all within capacity: slicing checked it), and every element of them
            // is initialised: samples 0..j were written in full (the recorder's invariant) and
            // `fill_rest` wrote samples j..ns, that is every `t[k]` (k < ns), `x[i·ns + k]`
            // (i < n) and `y[i·ns + k]` (i < p). The recorders (the only borrows of the spare
            // capacity) are dead here.
            unsafe {
                r.t.set_len(ns);
                r.x.set_len(n * ns);
                r.y.set_len(p * ns);
            }
            (r.n_states, r.n_outputs, r.n_samples) = (n, p, ns);
        }
        out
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

    /// Step-response figures of output 0 with the default options (rise time 10–90 %,
    /// settling band 2 %), the steady-state value taken as the last sample. See [`StepInfo`].
    ///
    /// # Errors
    /// As [`StepInfo::from_signal`]; [`Error::IndexOutOfRange`] for a response without outputs.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // w_n = 1, zeta = 0.5: overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 16.3 %
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0, 1.0])?.to_state_space()?;
    /// let info = Rk4::new(1e-3)?.step_response(&g, 0, 30.0)?.step_info()?;
    /// let want = 100.0 * (-std::f64::consts::PI * 0.5 / 0.75f64.sqrt()).exp();
    /// assert!((info.overshoot - want).abs() < 1e-3);
    /// assert!((info.peak_time - std::f64::consts::PI / 0.75f64.sqrt()).abs() < 1e-3);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn step_info(&self) -> Result<StepInfo> {
        self.step_info_with(0, None, &StepInfoOptions::default())
    }

    /// Step-response figures of output `output`, with steady-state value `y_final` (the last
    /// sample if `None`; pass the dc gain times the step to match python-control's
    /// `step_info(sys)`) and the given options.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad output index; otherwise as
    /// [`StepInfo::from_signal`].
    pub fn step_info_with(
        &self,
        output: usize,
        y_final: Option<f64>,
        options: &StepInfoOptions,
    ) -> Result<StepInfo> {
        if output >= self.n_outputs {
            return Err(Error::IndexOutOfRange {
                what: "output".into(),
                index: output,
                len: self.n_outputs,
            });
        }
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
