//! Step-response figures: rise time, settling time, overshoot, undershoot, peak, steady state.
//!
//! Definitions are python-control's `step_info` (0.10), with one difference: where
//! python-control snaps a crossing or an extremum to a sample, this module interpolates
//! between samples —
//! - **level crossings** (rise time limits, settling band edge): linear interpolation between
//!   the two samples around the crossing;
//! - **extrema** (peak, overshoot, undershoot): the vertex of the parabola through the extreme
//!   sample and its two neighbours (the sample itself at either end of the signal).
//!
//! So the figures converge to those of the continuous response as the step shrinks, and agree
//! with python-control's on the same grid to within one step (times) or the change of the
//! signal over one step (values).

use crate::error::{Error, Result};
use crate::format::{Digits, real};

/// Options of [`StepInfo`]: the rise-time limits and the settling band.
///
/// Deserialisation (feature `serde`) goes through [`validate`](Self::validate).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawStepInfoOptions"))]
pub struct StepInfoOptions {
    /// Rise time from `rise_limits.0 · y_ss` to `rise_limits.1 · y_ss`; default (0.1, 0.9).
    pub rise_limits: (f64, f64),
    /// Settled once `|y / y_ss − 1|` stays below this; default 0.02 (2 %).
    pub settling_threshold: f64,
}

/// [`StepInfoOptions`] as serialised, validated on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawStepInfoOptions {
    rise_limits: (f64, f64),
    settling_threshold: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<RawStepInfoOptions> for StepInfoOptions {
    type Error = Error;
    fn try_from(r: RawStepInfoOptions) -> Result<StepInfoOptions> {
        let o = StepInfoOptions {
            rise_limits: r.rise_limits,
            settling_threshold: r.settling_threshold,
        };
        o.validate()?;
        Ok(o)
    }
}

impl StepInfoOptions {
    /// Checks the options: rise limits `0 <= lo < hi <= 1`, a threshold in (0, 1).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the option.
    pub fn validate(&self) -> Result<()> {
        let (lo, hi) = self.rise_limits;
        if !((0.0..1.0).contains(&lo) && hi > lo && hi <= 1.0) {
            return Err(Error::InvalidParameter {
                name: "rise_limits".into(),
                value: if (0.0..1.0).contains(&lo) { hi } else { lo },
                reason: format!(
                    "need 0 <= lo < hi <= 1, got ({}, {})",
                    crate::error::num(lo),
                    crate::error::num(hi)
                ),
            });
        }
        let thr = self.settling_threshold;
        if !(thr > 0.0 && thr < 1.0) {
            return Err(Error::InvalidParameter {
                name: "settling_threshold".into(),
                value: thr,
                reason: "must be in (0, 1)".into(),
            });
        }
        Ok(())
    }
}

impl Default for StepInfoOptions {
    fn default() -> Self {
        StepInfoOptions {
            rise_limits: (0.1, 0.9),
            settling_threshold: 0.02,
        }
    }
}

/// Step-response figures of one signal (python-control's `step_info`, interpolated between
/// samples: see the [module docs](self)). Let `y_ss` be the steady-state value and
/// `s = sign(y_ss)`.
///
/// With feature `serde`, a NaN figure (a level never reached) is written as JSON's `null` and
/// read back as NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepInfo {
    /// Time from the first crossing of `lo · y_ss` to the first crossing of `hi · y_ss`
    /// (crossing: `s (y − level) >= 0`); NaN if a level is never reached.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "f64_or_nan"))]
    pub rise_time: f64,
    /// Time after which `|y / y_ss − 1|` stays below the threshold (measured from t = 0, as
    /// python-control does, i.e. absolute time); the first time if always inside; NaN if the
    /// last sample is still outside.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "f64_or_nan"))]
    pub settling_time: f64,
    /// Minimum of `y` from the upper rise crossing on (and of `y_ss`); sample-based.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "f64_or_nan"))]
    pub settling_min: f64,
    /// Maximum of `y` from the upper rise crossing on (and of `y_ss`); sample-based.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "f64_or_nan"))]
    pub settling_max: f64,
    /// `100 (|max s y| − |y_ss|) / |y_ss|` if positive, else 0 (percent).
    pub overshoot: f64,
    /// `−100 y_us / y_ss` where `y_us` is the value of least `s y`, if `s y_us < 0`
    /// (a start in the wrong direction, as behind a Padé delay), else 0 (percent).
    pub undershoot: f64,
    /// `max |y|`.
    pub peak: f64,
    /// Time of `max |y|`.
    pub peak_time: f64,
    /// `y_ss`.
    pub steady_state: f64,
}

/// A figure that may be NaN: JSON writes NaN as `null`, read back as NaN.
#[cfg(feature = "serde")]
fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Index of the first sample with `s (y − level) >= 0`, and the interpolated crossing time.
fn first_crossing(t: &[f64], y: &[f64], level: f64, s: f64) -> Option<(usize, f64)> {
    let i = y.iter().position(|v| s * (v - level) >= 0.0)?;
    if i == 0 {
        return Some((0, t[0]));
    }
    let (y0, y1) = (y[i - 1], y[i]);
    let frac = if y1 == y0 {
        1.0
    } else {
        ((level - y0) / (y1 - y0)).clamp(0.0, 1.0)
    };
    Some((i, t[i - 1] + frac * (t[i] - t[i - 1])))
}

/// Vertex (time, value) of the parabola through samples i-1, i, i+1 of `g`.
fn vertex(t: &[f64], g: &[f64], i: usize) -> (f64, f64) {
    if i == 0 || i + 1 >= g.len() {
        return (t[i], g[i]);
    }
    let (t0, t1, t2) = (t[i - 1], t[i], t[i + 1]);
    let (g0, g1, g2) = (g[i - 1], g[i], g[i + 1]);
    // divided differences: g(t) = g1 + d1 (t - t1) + d2 (t - t1)(t - t0) ...
    let d01 = (g1 - g0) / (t1 - t0);
    let d12 = (g2 - g1) / (t2 - t1);
    let a = (d12 - d01) / (t2 - t0);
    if a == 0.0 || !a.is_finite() {
        return (t1, g1);
    }
    // g(t) = g1 + b (t - t1) + a (t - t1)^2 with b = d01 + a (t1 - t0)
    let b = d01 + a * (t1 - t0);
    let dt = (-b / (2.0 * a)).clamp(t0 - t1, t2 - t1);
    (t1 + dt, g1 + b * dt + a * dt * dt)
}

fn argmax(g: impl Iterator<Item = f64>) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, v) in g.enumerate() {
        if v > best.1 {
            best = (i, v);
        }
    }
    best.0
}

impl StepInfo {
    /// Figures of the signal `y` sampled at times `t`; `y_final` is the steady-state value
    /// (the last sample if `None`).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if `t` and `y` differ in length; [`Error::Empty`] for no
    /// samples; [`Error::NonFinite`] for a non-finite sample or time; [`Error::Invalid`] for
    /// times that do not increase strictly;
    /// [`Error::InvalidParameter`] for a zero or non-finite steady-state value, rise limits not
    /// in `0 <= lo < hi <= 1`, or a threshold not in (0, 1).
    ///
    /// ```
    /// use dynsys::sim::{StepInfo, StepInfoOptions};
    /// // y = 1 - exp(-t): rise time ln 9, settling time ln 50
    /// let t: Vec<f64> = (0..=10_000).map(|k| k as f64 * 1e-3).collect();
    /// let y: Vec<f64> = t.iter().map(|t| 1.0 - (-t).exp()).collect();
    /// let info = StepInfo::from_signal(&t, &y, Some(1.0), &StepInfoOptions::default())?;
    /// assert!((info.rise_time - 9f64.ln()).abs() < 1e-6);
    /// assert!((info.settling_time - 50f64.ln()).abs() < 1e-6);
    /// assert_eq!(info.overshoot, 0.0);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn from_signal(
        t: &[f64],
        y: &[f64],
        y_final: Option<f64>,
        options: &StepInfoOptions,
    ) -> Result<StepInfo> {
        if t.len() != y.len() {
            return Err(Error::LengthMismatch {
                what: "signal y (must have one value per time)".into(),
                expected: t.len(),
                found: y.len(),
            });
        }
        if y.is_empty() {
            return Err(Error::Empty {
                what: "signal for step_info".into(),
            });
        }
        crate::error::check_finite("times for step_info", t)?;
        crate::error::check_finite("signal for step_info", y)?;
        if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::Invalid {
                what: format!(
                    "times for step_info must increase: t[{k}] = {} is followed by t[{}] = {}",
                    crate::error::num(t[k]),
                    k + 1,
                    crate::error::num(t[k + 1])
                ),
            });
        }
        options.validate()?;
        let (lo, hi) = options.rise_limits;
        let thr = options.settling_threshold;
        let yss = y_final.unwrap_or(y[y.len() - 1]);
        if !yss.is_finite() || yss == 0.0 {
            return Err(Error::InvalidParameter {
                name: "steady-state value".into(),
                value: yss,
                reason: "step_info needs a finite, non-zero steady-state value".into(),
            });
        }
        let s = yss.signum();

        let lower = first_crossing(t, y, lo * yss, s);
        let upper = first_crossing(t, y, hi * yss, s);
        let rise_time = match (lower, upper) {
            (Some((_, a)), Some((_, b))) => b - a,
            _ => f64::NAN,
        };

        let outside = |v: f64| (v / yss - 1.0).abs() >= thr;
        let settling_time = match y.iter().rposition(|v| outside(*v)) {
            None => t[0],
            Some(last) if last + 1 == y.len() => f64::NAN,
            Some(last) => {
                let (y0, y1) = (y[last], y[last + 1]);
                let edge = if y0 > yss {
                    yss + thr * yss.abs()
                } else {
                    yss - thr * yss.abs()
                };
                let frac = if y1 == y0 {
                    1.0
                } else {
                    ((edge - y0) / (y1 - y0)).clamp(0.0, 1.0)
                };
                t[last] + frac * (t[last + 1] - t[last])
            }
        };

        let from = upper.map(|(i, _)| i).unwrap_or(y.len());
        let (mut settling_min, mut settling_max) = (f64::NAN, f64::NAN);
        if from < y.len() {
            let tail = &y[from..];
            settling_min = tail.iter().cloned().fold(yss, f64::min);
            settling_max = tail.iter().cloned().fold(yss, f64::max);
        }

        let sy: Vec<f64> = y.iter().map(|v| s * v).collect();
        let i_os = argmax(sy.iter().copied());
        let (_, y_os) = vertex(t, &sy, i_os);
        let dy = y_os.abs() - yss.abs();
        let overshoot = if dy > 0.0 {
            (100.0 * dy / yss).abs()
        } else {
            0.0
        };

        let neg: Vec<f64> = sy.iter().map(|v| -v).collect();
        let i_us = argmax(neg.iter().copied());
        let (_, neg_us) = vertex(t, &neg, i_us);
        let sy_us = -neg_us; // s * y_us
        let undershoot = if sy_us < 0.0 {
            -100.0 * (s * sy_us) / yss
        } else {
            0.0
        };

        let abs: Vec<f64> = y.iter().map(|v| v.abs()).collect();
        let i_pk = argmax(abs.iter().copied());
        let (peak_time, peak) = vertex(t, &abs, i_pk);

        Ok(StepInfo {
            rise_time,
            settling_time,
            settling_min,
            settling_max,
            overshoot,
            undershoot,
            peak,
            peak_time,
            steady_state: yss,
        })
    }
}

/// One figure a line, aligned, with units (times in s, overshoot in %); a figure the run does
/// not show says so instead of `NaN` (`not reached` for a rise level never crossed and for
/// the settling extremes, taken after the rise; `not settled` when the last sample is still
/// outside the band). Numbers by the crate's rule
/// ([`dynsys::format`](mod@crate::format): `{:.4}` shows 4 significant digits).
///
/// ```
/// use dynsys::sim::{StepInfo, StepInfoOptions};
/// let t: Vec<f64> = (0..=10_000).map(|k| k as f64 * 1e-3).collect();
/// let y: Vec<f64> = t.iter().map(|t| 1.0 - (-t).exp()).collect();
/// let info = StepInfo::from_signal(&t, &y, Some(1.0), &StepInfoOptions::default())?;
/// let text = format!("{info:.4}");
/// assert!(text.contains("rise time      2.197 s"), "{text}");
/// assert!(text.contains("overshoot      0 %"), "{text}");
/// let short = StepInfo::from_signal(&t[..500], &y[..500], Some(1.0), &StepInfoOptions::default())?;
/// assert!(short.to_string().contains("settling time  not settled"));
/// # Ok::<(), dynsys::Error>(())
/// ```
impl std::fmt::Display for StepInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let d = Digits::of(f);
        let time = |t: f64, missing: &str| {
            if t.is_nan() {
                missing.to_string()
            } else {
                format!("{} s", real(t, d))
            }
        };
        // settling min and max are taken after the rise: none without one
        let value = |v: f64| {
            if v.is_nan() {
                "not reached".to_string()
            } else {
                real(v, d)
            }
        };
        let lines = [
            ("rise time", time(self.rise_time, "not reached")),
            ("settling time", time(self.settling_time, "not settled")),
            ("settling min", value(self.settling_min)),
            ("settling max", value(self.settling_max)),
            ("overshoot", format!("{} %", real(self.overshoot, d))),
            ("undershoot", format!("{} %", real(self.undershoot, d))),
            (
                "peak",
                format!(
                    "{} at t = {}",
                    real(self.peak, d),
                    time(self.peak_time, "-")
                ),
            ),
            ("steady state", real(self.steady_state, d)),
        ];
        let text: Vec<String> = lines
            .iter()
            .map(|(name, value)| format!("{name:<15}{value}"))
            .collect();
        f.write_str(&text.join("\n"))
    }
}
