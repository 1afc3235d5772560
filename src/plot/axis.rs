//! Axes: scale (linear, logarithmic, degrees), range, and clean ticks — round values at
//! 1, 2 or 5 times a power of ten (multiples of 15°, 30°, 45° or 90° for phase, decades on a
//! log axis), labelled by the crate's number rule: `150`, not `150.0`; `0`, never `-0.0`.

use crate::format::{Digits, real};

/// How values map onto an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Scale {
    /// Linear, ticks at 1, 2, 5 × 10^k.
    Linear,
    /// Linear in degrees, ticks at multiples of 15°, 30°, 45°, 90°, 180°, …
    Degrees,
    /// Logarithmic (base 10), ticks at decades.
    Log,
}

/// Digits of a tick label: ticks are round numbers, the digits only remove the rounding noise
/// of `k · step` (`3 · 0.1 = 0.30000000000000004`).
const TICK_DIGITS: Digits = Digits::Significant(12);

/// Up to this many decades a log axis has light lines at 2 … 9 times each decade.
const MINOR_DECADES: f64 = 6.0;

/// Ticks closer than this fraction of the axis span count as equal (finding a tick's label).
const TICK_MATCH: f64 = 1e-9;

/// One axis of a panel.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis {
    /// Description with its unit, e.g. `time t (s)`.
    pub label: String,
    pub scale: Scale,
    /// Range in data units, if chosen; else the data's range.
    pub range: Option<(f64, f64)>,
    /// Padding added on each side of the data's range, as a fraction of its span.
    pub pad: f64,
    /// Tick labels shown (false for the upper of panels sharing an x axis).
    pub tick_labels: bool,
}

impl Axis {
    pub fn new(label: impl Into<String>, scale: Scale, pad: f64) -> Axis {
        Axis {
            label: label.into(),
            scale,
            range: None,
            pad,
            tick_labels: true,
        }
    }

    /// A data value in the axis's plotting coordinate (log10 for a log axis; NaN where the
    /// axis has no place for it).
    pub fn to_plot(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Log if v > 0.0 => v.log10(),
            Scale::Log => f64::NAN,
            _ => v,
        }
    }

    /// The plotting range for data spanning `lo ..= hi` (data units, finite or not).
    pub fn resolve(&self, lo: f64, hi: f64) -> (f64, f64) {
        if let Some((a, b)) = self.range {
            let (a, b) = (self.to_plot(a), self.to_plot(b));
            if a.is_finite() && b.is_finite() && a < b {
                return (a, b);
            }
        }
        let (lo, hi) = (self.to_plot(lo), self.to_plot(hi));
        if !(lo.is_finite() && hi.is_finite()) {
            return (0.0, 1.0);
        }
        let span = hi - lo;
        if span <= 0.0 {
            let half = match self.scale {
                Scale::Log => 0.5,
                _ if lo == 0.0 => 1.0,
                _ => 0.1 * lo.abs(),
            };
            return (lo - half, hi + half);
        }
        (lo - self.pad * span, hi + self.pad * span)
    }
}

/// Tick positions (plotting coordinates) and their labels, and the positions of the light
/// grid lines between them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ticks {
    pub bold: Vec<(f64, String)>,
    pub light: Vec<f64>,
}

impl Ticks {
    /// The label of the tick at `v` (empty if `v` is no tick).
    pub fn label(&self, v: f64, span: f64) -> String {
        self.bold
            .iter()
            .find(|(t, _)| (t - v).abs() <= TICK_MATCH * span)
            .map(|(_, l)| l.clone())
            .unwrap_or_default()
    }

    pub fn positions(&self) -> Vec<f64> {
        self.bold.iter().map(|(t, _)| *t).collect()
    }
}

/// `k · 10^e` without the rounding of multiplying by an inexact power of ten.
fn times_power_of_ten(k: f64, e: i32) -> f64 {
    if e >= 0 {
        k * 10f64.powi(e)
    } else {
        k / 10f64.powi(-e)
    }
}

/// Multiples of `base · 10^e` within `lo ..= hi`.
fn multiples(lo: f64, hi: f64, base: f64, e: i32) -> Vec<f64> {
    let step = times_power_of_ten(base, e);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| times_power_of_ten(k as f64 * base, e))
        .collect()
}

/// About `target` ticks on `lo ..= hi` (plotting coordinates) for the scale.
pub(crate) fn ticks(scale: Scale, lo: f64, hi: f64, target: usize) -> Ticks {
    let label = |v: f64| real(v, TICK_DIGITS);
    match scale {
        Scale::Log => log_ticks(lo, hi),
        Scale::Linear | Scale::Degrees => {
            let raw = (hi - lo) / target.max(1) as f64;
            let (bold, light) = if scale == Scale::Degrees && raw >= 10.0 {
                let step = [15.0, 30.0, 45.0, 90.0, 180.0, 360.0, 720.0, 1440.0]
                    .into_iter()
                    .find(|s| *s >= raw)
                    .unwrap_or(1440.0);
                let sub = if step == 45.0 { 15.0 } else { step / 3.0 };
                (multiples(lo, hi, step, 0), multiples(lo, hi, sub, 0))
            } else {
                // the step 1, 2 or 5 × 10^e whose tick count is closest to the target
                let e0 = raw.log10().floor() as i32;
                let (base, e) = (e0 - 1..=e0 + 1)
                    .flat_map(|e| [(1.0, e), (2.0, e), (5.0, e)])
                    .min_by(|a, b| {
                        let miss = |(base, e): (f64, i32)| {
                            (multiples(lo, hi, base, e).len() as f64 - target as f64).abs()
                        };
                        // ties: the larger step
                        miss(*a).total_cmp(&miss(*b)).then(
                            times_power_of_ten(b.0, b.1).total_cmp(&times_power_of_ten(a.0, a.1)),
                        )
                    })
                    .unwrap_or((1.0, e0));
                let (sub, sub_e) = if base == 2.0 {
                    (5.0, e - 1)
                } else {
                    (base * 2.0, e - 1)
                };
                (multiples(lo, hi, base, e), multiples(lo, hi, sub, sub_e))
            };
            Ticks {
                bold: bold.iter().map(|&v| (v, label(v))).collect(),
                light: light
                    .into_iter()
                    .filter(|v| !bold.iter().any(|b| (b - v).abs() <= TICK_MATCH * (hi - lo)))
                    .collect(),
            }
        }
    }
}

/// Decades (every other, or fewer, over many decades; with 2 and 5 over less than two).
fn log_ticks(lo: f64, hi: f64) -> Ticks {
    let (first, last) = ((lo - 1e-9).ceil() as i32, (hi + 1e-9).floor() as i32);
    let decades = (hi - lo).max(0.0);
    let stride = ((decades / 8.0).ceil() as i32).max(1);
    let mut bold: Vec<(f64, String)> = (first..=last)
        .filter(|k| k.rem_euclid(stride) == 0)
        .map(|k| (k as f64, real(times_power_of_ten(1.0, k), TICK_DIGITS)))
        .collect();
    let within = |v: f64| v >= lo - 1e-9 && v <= hi + 1e-9;
    // over many decades, the decades without a label are the light lines
    if decades > MINOR_DECADES {
        return Ticks {
            light: (first..=last)
                .filter(|k| k.rem_euclid(stride) != 0)
                .map(f64::from)
                .collect(),
            bold,
        };
    }
    let mut light = Vec::new();
    for k in (lo.floor() as i32)..=(hi.ceil() as i32) {
        for m in 2..=9 {
            let v = (m as f64).log10() + k as f64;
            if !within(v) {
                continue;
            }
            let value = times_power_of_ten(m as f64, k);
            if decades < 2.0 && (m == 2 || m == 5 || decades < 1.0) {
                bold.push((v, real(value, TICK_DIGITS)));
            } else if decades <= MINOR_DECADES {
                light.push(v);
            }
        }
    }
    bold.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ticks { bold, light }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(t: &Ticks) -> Vec<String> {
        t.bold.iter().map(|(_, l)| l.clone()).collect()
    }

    #[test]
    fn linear_ticks_are_round_and_clean() {
        let t = ticks(Scale::Linear, 0.0, 6.0, 7);
        assert_eq!(labels(&t), ["0", "1", "2", "3", "4", "5", "6"]);
        let t = ticks(Scale::Linear, -0.05, 0.32, 7);
        assert_eq!(
            labels(&t),
            ["-0.05", "0", "0.05", "0.1", "0.15", "0.2", "0.25", "0.3"]
        );
        let t = ticks(Scale::Linear, 100.0, 180.0, 6);
        assert_eq!(labels(&t), ["100", "120", "140", "160", "180"]);
        let t = ticks(Scale::Linear, -1.0, 1.0, 5);
        assert!(labels(&t).contains(&"0".to_string()));
        assert!(!labels(&t).iter().any(|l| l == "-0" || l.ends_with(".0")));
        assert!(!t.light.is_empty());
    }

    #[test]
    fn degree_and_log_ticks() {
        let t = ticks(Scale::Degrees, -270.0, 0.0, 6);
        assert_eq!(
            labels(&t),
            ["-270", "-225", "-180", "-135", "-90", "-45", "0"]
        );
        let t = ticks(Scale::Log, -2.0, 3.0, 6);
        assert_eq!(labels(&t), ["0.01", "0.1", "1", "10", "100", "1000"]);
        assert_eq!(t.light.len(), 5 * 8);
        assert_eq!(ticks(Scale::Log, -16.0, 0.0, 6).light.len(), 8);
        let t = ticks(Scale::Log, 0.0, 1.0, 6);
        assert_eq!(labels(&t), ["1", "2", "5", "10"]);
        let t = ticks(Scale::Log, -12.0, 12.0, 6);
        assert_eq!(
            labels(&t),
            [
                "1e-12", "1e-9", "1e-6", "0.001", "1", "1000", "1e6", "1e9", "1e12"
            ]
        );
    }

    #[test]
    fn ranges() {
        let a = Axis::new("t", Scale::Linear, 0.0);
        assert_eq!(a.resolve(0.0, 6.0), (0.0, 6.0));
        assert_eq!(a.resolve(2.0, 2.0), (1.8, 2.2));
        let mut b = Axis::new("w", Scale::Log, 0.0);
        assert_eq!(b.resolve(0.01, 1000.0), (-2.0, 3.0));
        b.range = Some((1.0, 10.0));
        assert_eq!(b.resolve(0.01, 1000.0), (0.0, 1.0));
    }
}
