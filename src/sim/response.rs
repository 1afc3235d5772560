//! [`Response`]: the samples of a run, each signal a contiguous slice.

use std::io::Write;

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

/// Writes samples into a [`Response`] sized beforehand. Holds the buffers as slices (not the
/// response) so the compiler can keep their addresses in registers inside the loop.
pub(crate) struct Recorder<'a> {
    t: &'a mut [f64],
    x: &'a mut [f64],
    y: &'a mut [f64],
    ns: usize,
    j: usize,
    every: usize,
}

impl Sink for Recorder<'_> {
    fn every(&self) -> usize {
        self.every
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

impl Response {
    /// Sizes the storage for `ns` samples of `n` states and `p` outputs (keeping allocations)
    /// and returns a recorder writing into it.
    pub(crate) fn recorder(&mut self, n: usize, p: usize, ns: usize, every: usize) -> Recorder<'_> {
        self.n_states = n;
        self.n_outputs = p;
        self.n_samples = ns;
        self.t.resize(ns, 0.0);
        self.x.resize(n * ns, 0.0);
        self.y.resize(p * ns, 0.0);
        Recorder {
            t: &mut self.t,
            x: &mut self.x,
            y: &mut self.y,
            ns,
            j: 0,
            every,
        }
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
