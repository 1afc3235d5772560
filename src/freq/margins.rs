//! Stability margins of a loop under negative unity feedback ([`stability_margins`]).

use std::f64::consts::PI;

use num_complex::Complex64;

use super::FrequencyDomain;
use super::crossings::{Scan, closest_to_minus_one, level_crossings, real_axis_crossings};
use super::model::Channel;
use super::nyquist::{THROUGH_MINUS_ONE_MESSAGE, nyquist_of};
use crate::error::Result;

/// A crossing found within `1e-12` relative of the Nyquist frequency is the crossing there
/// (found twice: by root finding near `ν = ∞` and as `G(−1)`).
const SAME: f64 = 1e-12;

/// A phase crossover: `L(jω)` real and not positive.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PhaseCrossover {
    /// Frequency ω (rad/s).
    pub w: f64,
    /// `L(jω)`, real and ≤ 0.
    pub gain: f64,
    /// `1 / |L(jω)|` (∞ where `L(jω) = 0`).
    pub gain_margin: f64,
}

/// A gain crossover: `|L(jω)| = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GainCrossover {
    /// Frequency ω (rad/s).
    pub w: f64,
    /// `arg L(jω) + 180°` in `[−180°, 180°)`.
    pub phase_margin: f64,
    /// `(phase_margin mod 360°) / ω` (s): the least added delay that puts −1 on the curve here.
    pub delay_margin: f64,
}

/// Stability margins of a loop (see [`stability_margins`] for their definitions).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Margins {
    /// The gain margin closest to 0 dB (absolute, not dB); `∞` without a phase crossover.
    pub gain_margin: f64,
    /// Its phase-crossover frequency (rad/s); NaN without one.
    pub phase_crossover: f64,
    /// The phase margin smallest in magnitude (degrees); `∞` without a gain crossover.
    pub phase_margin: f64,
    /// Its gain-crossover frequency (rad/s); NaN without one.
    pub gain_crossover: f64,
    /// The smallest delay margin (s); `∞` without a gain crossover, 0 for an unstable closed
    /// loop.
    pub delay_margin: f64,
    /// Its gain-crossover frequency (rad/s); NaN without one.
    pub delay_margin_frequency: f64,
    /// `min |1 + L(jω)|` over `0 ≤ ω ≤ ∞`.
    pub stability_margin: f64,
    /// Where it is reached (rad/s; `∞` at the limit `ω → ∞`).
    pub stability_margin_frequency: f64,
    /// Every phase crossover, by frequency.
    pub phase_crossovers: Vec<PhaseCrossover>,
    /// Every gain crossover, by frequency.
    pub gain_crossovers: Vec<GainCrossover>,
    /// Whether the closed loop `L / (1 + L)` is stable; `None` when it cannot be decided (delays
    /// inside the open loop's own loops).
    pub stable: Option<bool>,
}

/// Stability margins of the SISO loop `l` under negative unity feedback, for rational loops and
/// loops with exact delays; python-control `stability_margins`, MATLAB `allmargin`.
///
/// Every crossover frequency is a root of the frequency response found by root finding (a scan
/// of the response bisected where it turns fast, and for rational loops the real roots of
/// polynomials in ω, each polished by Brent's method on the response itself), never a grid
/// point. The summary values follow python-control's `stability_margins` and MATLAB's
/// `margin` / `allmargin`:
///
/// * **gain margin** `1 / |L(jω)|` at each phase crossover (where `L(jω)` is real and ≤ 0,
///   `ω = 0` included when `L(0) ≤ 0`); the summary is the one closest to 0 dB (smallest
///   `|ln GM|`), as both do; `∞` (frequency NaN) without a phase crossover.
/// * **phase margin** `arg L(jω) + 180°`, in `[−180°, 180°)`, at each gain crossover
///   (`|L(jω)| = 1`); the summary is the smallest in magnitude; `∞` (frequency NaN) without a
///   gain crossover.
/// * **delay margin** at each gain crossover: the least added delay that puts −1 on the curve
///   there, `(PM mod 360°) / ω` in seconds — `PM / ω` of MATLAB's `allmargin` for a positive
///   phase margin (python-control has none). The summary is the smallest, 0 when the closed loop
///   is already unstable.
/// * **stability margin** `min |1 + L(jω)|` over `0 ≤ ω ≤ ∞`, ends included (`1/‖S‖∞`).
///   python-control returns only stationary minima at `0 < ω < ∞` (and `∞` when there is none,
///   e.g. for `1/(s + 1)`, whose distance falls to 1 as `ω → ∞`); here the ends count.
/// * **stable**: the closed loop's poles (rational loops: roots of `D + N`, eigenvalues of the
///   closed-loop realisation) or the Nyquist count (delays), as MATLAB's `Stable` field.
///
/// **Discrete loops** (`L(z)`, sample time `Ts`): the same on `L(e^{jωTs})`, `0 ≤ ω ≤ π/Ts`,
/// the roots found on the Cayley image (see [`freq`](super)) and reported in rad/s. `ω = π/Ts`
/// is a phase crossover when `L(−1) < 0` (python-control keeps `ωTs < π` only and misses it);
/// the stability margin's end is `π/Ts` instead of `∞`; the delay margin is
/// in seconds, `PM/ω` — the delay `k Ts` of `z^{−k}` that equals it puts −1 on the curve
/// (MATLAB's `allmargin` reports `PM/(ω Ts)` sample periods; python-control reports none);
/// stable means every root of `D(z) + N(z)` inside the unit circle.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::stability_margins;
/// // MATLAB's allmargin example: L = 25 / (s^3 + 10 s^2 + 10 s + 10)
/// let l = TransferFunction::new(&[25.0], &[1.0, 10.0, 10.0, 10.0])?;
/// let m = stability_margins(&l)?;
/// assert!((m.gain_margin - 3.6).abs() < 1e-12 && (m.phase_crossover - 10f64.sqrt()).abs() < 1e-12);
/// assert!((m.phase_margin - 29.1104).abs() < 1e-4 && (m.gain_crossover - 1.7844).abs() < 1e-4);
/// assert!((m.delay_margin - 0.2847).abs() < 1e-4 && m.stable == Some(true));
/// // the same loop behind a 0.1 s transport delay: the delay margin shrinks by 0.1 s
/// let d = DelayedSystem::from_transfer_function(&l, 0.1, 0.0)?;
/// let md = stability_margins(&d)?;
/// assert!((md.delay_margin - (m.delay_margin - 0.1)).abs() < 1e-12);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// A loop without crossovers has infinite margins:
/// ```
/// # use dynsys::prelude::*;
/// let m = dynsys::freq::stability_margins(&TransferFunction::new(&[0.5], &[1.0, 1.0])?)?;
/// assert_eq!((m.gain_margin, m.phase_margin), (f64::INFINITY, f64::INFINITY));
/// assert!(m.gain_crossover.is_nan() && m.stable == Some(true));
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) for a model that is not SISO;
/// as the poles and zeros of the loop and of its closed loop.
pub fn stability_margins<M: FrequencyDomain + ?Sized>(l: &M) -> Result<Margins> {
    let ch = l.freq_model()?.siso("stability_margins")?;
    margins_of(&ch)
}

/// [`stability_margins`] of a channel.
pub(crate) fn margins_of(ch: &Channel) -> Result<Margins> {
    let scan = Scan::of(ch, 1.0)?;
    // found at points x of the working axis (x = ω, or ν = tan(ωTs/2) in discrete time),
    // reported at ω
    let mut real = real_axis_crossings(ch, &scan);
    if let Some(ts) = ch.sample_time() {
        // G(e^{jπ}) = G(−1) is real: the curve crosses the real axis at the Nyquist
        // frequency (ν = ∞), unless a pole sits there
        let at_nyquist = ch.response(PI / ts);
        let found = real
            .last()
            .is_some_and(|x| ch.frequency(*x) >= (1.0 - SAME) * PI / ts);
        if !ch.pole_at_nyquist() && at_nyquist.re.is_finite() && !found {
            real.push(f64::INFINITY);
        }
    }
    let phase_crossovers: Vec<PhaseCrossover> = real
        .into_iter()
        .filter_map(|x| {
            let w = ch.frequency(x);
            let v = ch.response(w);
            (v.re <= 0.0).then(|| PhaseCrossover {
                w,
                gain: v.re,
                gain_margin: 1.0 / v.re.abs(),
            })
        })
        .collect();
    let gain_crossovers: Vec<GainCrossover> = level_crossings(ch, &scan, 1.0)
        .into_iter()
        .map(|x| {
            let v = ch.at(x);
            let w = ch.frequency(x);
            let pm = (v.arg().to_degrees()).rem_euclid(360.0) - 180.0;
            GainCrossover {
                w,
                phase_margin: pm,
                delay_margin: pm.rem_euclid(360.0).to_radians() / w,
            }
        })
        .collect();
    let (stability_margin, x_ms) = closest_to_minus_one(ch, &scan);
    let stability_margin_frequency = ch.frequency(x_ms);
    let stable = closed_loop_stable(ch)?;

    let (gain_margin, phase_crossover) = phase_crossovers
        .iter()
        .filter(|c| c.gain_margin.is_finite())
        .min_by(|a, b| {
            a.gain_margin
                .ln()
                .abs()
                .total_cmp(&b.gain_margin.ln().abs())
        })
        .map_or((f64::INFINITY, f64::NAN), |c| (c.gain_margin, c.w));
    let (phase_margin, gain_crossover) = gain_crossovers
        .iter()
        .min_by(|a, b| a.phase_margin.abs().total_cmp(&b.phase_margin.abs()))
        .map_or((f64::INFINITY, f64::NAN), |c| (c.phase_margin, c.w));
    let (mut delay_margin, mut delay_margin_frequency) = gain_crossovers
        .iter()
        .min_by(|a, b| a.delay_margin.total_cmp(&b.delay_margin))
        .map_or((f64::INFINITY, f64::NAN), |c| (c.delay_margin, c.w));
    if stable == Some(false) {
        delay_margin = 0.0;
        delay_margin_frequency = f64::NAN;
    }
    Ok(Margins {
        gain_margin,
        phase_crossover,
        phase_margin,
        gain_crossover,
        delay_margin,
        delay_margin_frequency,
        stability_margin,
        stability_margin_frequency,
        phase_crossovers,
        gain_crossovers,
        stable,
    })
}

/// Closed-loop stability of `L / (1 + L)`: from the closed-loop poles of a rational loop (the
/// roots of `D + N`), from the Nyquist count with delays (`None` where the open loop's unstable
/// poles cannot be counted).
fn closed_loop_stable(ch: &Channel) -> Result<Option<bool>> {
    if ch.sample_time().is_some() {
        // the roots of D(z) + N(z) inside the unit circle
        let Some(g) = ch.own_rational() else {
            return Ok(None);
        };
        let cl = g.num() + g.den();
        if cl.degree() == 0 {
            return Ok(Some(!cl.is_zero()));
        }
        return Ok(Some(cl.roots()?.iter().all(|p| p.norm() < 1.0)));
    }
    match ch.rational() {
        Some(g) => {
            let cl = g.num() + g.den();
            if cl.degree() == 0 {
                return Ok(Some(!cl.is_zero()));
            }
            let poles: Vec<Complex64> = cl.roots()?;
            Ok(Some(poles.iter().all(|p| p.re < 0.0)))
        }
        None => match nyquist_of(ch) {
            Ok(n) => Ok(Some(n.closed_loop_stable())),
            // a closed-loop pole on the axis: not asymptotically stable
            Err(crate::Error::Invalid { what }) if what.contains(THROUGH_MINUS_ONE_MESSAGE) => {
                Ok(Some(false))
            }
            Err(crate::Error::Invalid { .. }) => Ok(None),
            Err(e) => Err(e),
        },
    }
}
