//! The continuous phase of a channel along a frequency grid, continuous from `ω → 0+`.
//!
//! * A rational channel: the phase of each sample is its principal argument moved by the whole
//!   turns that bring it nearest to the phase from the factors,
//!   `arg k0 + Σ arg(1 − jω/z) − Σ arg(1 − jω/p)` (continuous in ω, no unwrapping, so no grid
//!   is too coarse for it). Roots at the origin add `±90°` each; roots on the imaginary axis
//!   count as the limit from the left half-plane (a pole pair `±jω0` turns the phase by −180°
//!   at `ω0`, a zero pair by +180°). So `1/s³` starts at −270° (python-control's `np.unwrap`
//!   of the principal values starts it at +90°), a negative gain at +180°.
//! * A channel with delays: the samples are followed from a frequency so low that the delays
//!   have turned the phase by under 1 mrad (where the delay-free channel's factor phase gives
//!   the branch) up through the grid, each step bisected until the principal argument moves by
//!   at most 45° — continuation, as fine as the response needs between two grid points.
//! * A discrete channel: up to the Nyquist frequency `π/Ts` the factor phase of its Cayley
//!   image `G((1 + s)/(1 − s))` at `ν = tan(ωTs/2)` (the same continuous phase, from the
//!   factors); beyond `π/Ts`, where the response repeats, by continuation from `π/Ts`.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use num_complex::Complex64;

use super::model::Channel;
use crate::error::{Error, Result};
use crate::poly::Poly;
use crate::tf::TransferFunction;

/// Largest change of the principal argument accepted between two samples followed by
/// continuation: 45°, far from the 180° at which an increment becomes ambiguous, so that a
/// response smooth at the scale of the step is followed without skipping a turn.
pub(crate) const MAX_PHASE_STEP: f64 = PI / 4.0;

/// Bisections of one step at most when following the phase: `2⁻⁶⁰` of a step is below the
/// rounding of ω; a step still turning by more than 45° there straddles a pole or zero on the
/// axis, whose half turn is then taken as it comes.
const MAX_BISECTIONS: usize = 60;

/// Evaluations at most when following the phase along one grid: a delay of `τ` up to `ω` needs
/// about `4 ω τ / π` (200 000 cover `ω τ ≈ 1.5e5` rad); beyond, the phase is an error rather
/// than a guess (a response not finite over a stretch would otherwise be bisected without end).
const MAX_FOLLOW_EVALUATIONS: usize = 200_000;

/// The delays have turned the phase by at most `1e-3` rad at the frequency where continuation
/// starts (`ω = 1e-3 / Σ τ`): the delayed and the delay-free responses differ there by far less
/// than the half turn that would make the branch ambiguous.
const DELAY_START_PHASE: f64 = 1e-3;

/// The factor phase of a rational channel: its zeros, poles and the sign of its low-frequency
/// gain.
pub(crate) struct FactorPhase {
    negative: bool,
    zeros: Vec<Complex64>,
    poles: Vec<Complex64>,
}

impl FactorPhase {
    /// The factors of `g`.
    ///
    /// # Errors
    /// As [`TransferFunction::poles`] and [`TransferFunction::zeros`].
    pub(crate) fn of(g: &TransferFunction) -> Result<FactorPhase> {
        let zeros = if g.num().degree() > 0 {
            g.zeros()?
        } else {
            vec![]
        };
        let poles = if g.den().degree() > 0 {
            g.poles()?
        } else {
            vec![]
        };
        Ok(FactorPhase {
            negative: lowest(g.num()) / lowest(g.den()) < 0.0,
            zeros,
            poles,
        })
    }

    /// The continuous phase (rad) at `ω ≥ 0`.
    pub(crate) fn at(&self, w: f64) -> f64 {
        let mut ph = if self.negative { PI } else { 0.0 };
        for z in &self.zeros {
            ph += term(*z, w);
        }
        for p in &self.poles {
            ph -= term(*p, w);
        }
        ph
    }
}

/// The lowest non-zero coefficient of `p` (its value's sign as `s → 0+`); 1 for zero.
fn lowest(p: &Poly) -> f64 {
    p.coeffs()
        .iter()
        .rev()
        .find(|c| **c != 0.0)
        .copied()
        .unwrap_or(1.0)
}

/// A root is on the imaginary axis when its real part is below `1e-12` of its magnitude: a
/// computed root of `s² + 4` may come out `±1e-16` off the axis, on either side, which would
/// decide the direction of its half turn by rounding.
const ON_AXIS: f64 = 1e-12;

/// `arg(1 − jω/r)`, continuous in ω ≥ 0; `π/2` for a root at the origin; for a root on the
/// imaginary axis the limit from the left half-plane (a step of π at `ω = |Im r|` for the root
/// with positive imaginary part, half of it at the root).
fn term(r: Complex64, w: f64) -> f64 {
    if r.re == 0.0 && r.im == 0.0 {
        return FRAC_PI_2;
    }
    if r.re.abs() <= ON_AXIS * r.norm() {
        if r.im < 0.0 {
            return 0.0;
        }
        return match w.partial_cmp(&r.im) {
            Some(std::cmp::Ordering::Greater) => PI,
            Some(std::cmp::Ordering::Equal) => FRAC_PI_2,
            _ => 0.0,
        };
    }
    (1.0 - Complex64::new(0.0, w) / r).arg()
}

/// The turn `arg b − arg a` in `(−π, π]`: the angle `arg(b / a)` without forming the quotient,
/// whose naive complex division overflows for `|a| > 1e154`.
pub(crate) fn turn(a: Complex64, b: Complex64) -> f64 {
    let d = b.arg() - a.arg();
    if d > PI {
        d - TAU
    } else if d <= -PI {
        d + TAU
    } else {
        d
    }
}

/// `x` moved by whole turns to within half a turn of `near`.
pub(crate) fn nearest_branch(x: f64, near: f64) -> f64 {
    x + TAU * ((near - x) / TAU).round()
}

/// The principal argument of `v` as a branch near `near`; `near` itself where `v` is zero or
/// not finite (its argument is then undefined).
fn branch_of(v: Complex64, near: f64) -> f64 {
    if v.norm() > 0.0 && v.re.is_finite() && v.im.is_finite() {
        nearest_branch(v.arg(), near)
    } else {
        near
    }
}

/// The continuous phase (rad) of a channel at the frequencies `w` (checked: increasing, not
/// negative), `values[k] = G(j w[k])` (see the [module docs](self)).
///
/// # Errors
/// As the channel's poles and zeros; [`Error::TooComplex`] when a delay turns the phase so
/// often over the grid that following it needs more than 200 000 evaluations.
pub(crate) fn continuous_phase(ch: &Channel, w: &[f64], values: &[Complex64]) -> Result<Vec<f64>> {
    let factors = FactorPhase::of(ch.delay_free())?;
    if let Some(ts) = ch.sample_time() {
        return Ok(sampled_phase(ch, &factors, ts, w, values));
    }
    if ch.rational().is_some() {
        return Ok(w
            .iter()
            .zip(values)
            .map(|(&wk, &v)| branch_of(v, factors.at(wk)))
            .collect());
    }
    let f = |x: f64| ch.at(x);
    let top = w[w.len() - 1];
    let too_many = || Error::TooComplex {
        what: format!(
            "evaluations following the phase of a delay model up to ω = {top} rad/s \
             (ω Στ = {:.3e} rad)",
            top * ch.total_delay()
        ),
        limit: MAX_FOLLOW_EVALUATIONS,
    };
    if top * ch.total_delay() / MAX_PHASE_STEP > MAX_FOLLOW_EVALUATIONS as f64 {
        return Err(too_many());
    }
    let mut out = Vec::with_capacity(w.len());
    let start = (DELAY_START_PHASE / ch.total_delay()).min(w[0]);
    let mut prev = (start, f(start));
    let mut budget = MAX_FOLLOW_EVALUATIONS;
    let mut phase = branch_of(prev.1, factors.at(start));
    for (&wk, &v) in w.iter().zip(values) {
        phase = follow(&f, prev, phase, (wk, v), ch.total_delay(), (0, &mut budget));
        if budget == 0 {
            return Err(Error::TooComplex {
                what: format!(
                    "evaluations following the phase of a delay model up to ω = {} rad/s                      (ω Στ = {:.3e} rad)",
                    w[w.len() - 1],
                    w[w.len() - 1] * ch.total_delay()
                ),
                limit: MAX_FOLLOW_EVALUATIONS,
            });
        }
        out.push(phase);
        prev = (wk, v);
    }
    Ok(out)
}

/// The continuous phase of a discrete channel (see the [module docs](self)).
fn sampled_phase(
    ch: &Channel,
    factors: &FactorPhase,
    ts: f64,
    w: &[f64],
    values: &[Complex64],
) -> Vec<f64> {
    let nyquist = PI / ts;
    let f = |x: f64| ch.response(x);
    let mut out = Vec::with_capacity(w.len());
    let mut prev: Option<((f64, Complex64), f64)> = None;
    let mut budget = MAX_FOLLOW_EVALUATIONS;
    for (&wk, &v) in w.iter().zip(values) {
        let phase = if wk <= nyquist {
            branch_of(v, factors.at(ch.working(wk)))
        } else {
            let (a, phase_a) = prev.unwrap_or_else(|| {
                let top = (nyquist, f(nyquist));
                (top, branch_of(top.1, factors.at(ch.working(nyquist))))
            });
            follow(&f, a, phase_a, (wk, v), 0.0, (0, &mut budget))
        };
        out.push(phase);
        prev = Some(((wk, v), phase));
    }
    out
}

/// The continuous phase at `b` from the phase `phase_a` at `a`, bisecting the step (in log ω
/// when `a > 0`) until the principal argument moves by at most [`MAX_PHASE_STEP`] and the
/// delays (`rate = Σ τ`, the most they turn the phase per rad/s) by at most as much — else a
/// delay could turn the phase by whole turns between two samples that look close.
pub(crate) fn follow(
    f: &impl Fn(f64) -> Complex64,
    a: (f64, Complex64),
    phase_a: f64,
    b: (f64, Complex64),
    rate: f64,
    (depth, budget): (usize, &mut usize),
) -> f64 {
    let (wa, va) = a;
    let (wb, vb) = b;
    if wb == wa {
        return branch_of(vb, phase_a);
    }
    let step = branch_of(vb, phase_a) - phase_a;
    let finite = |v: Complex64| v.re.is_finite() && v.im.is_finite() && v.norm() > 0.0;
    let small = step.abs() <= MAX_PHASE_STEP && (wb - wa) * rate <= MAX_PHASE_STEP;
    if (small && finite(va) && finite(vb)) || depth >= MAX_BISECTIONS || *budget == 0 {
        return phase_a + step;
    }
    *budget -= 1;
    let wm = if wa > 0.0 && (wb - wa) * rate <= MAX_PHASE_STEP {
        (wa * wb).sqrt()
    } else {
        0.5 * (wa + wb)
    };
    if wm <= wa || wm >= wb {
        return phase_a + step;
    }
    let m = (wm, f(wm));
    let phase_m = follow(f, a, phase_a, m, rate, (depth + 1, budget));
    follow(f, m, phase_m, b, rate, (depth + 1, budget))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_phase_of_integrators_and_axis_poles() {
        // 1/s^3: -270 degrees; -1/(s+1) starts at +180
        let g = TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0, 0.0]).unwrap();
        let f = FactorPhase::of(&g).unwrap();
        assert!((f.at(1.0) + 1.5 * PI).abs() < 1e-15);
        let g = TransferFunction::new(&[-1.0], &[1.0, 1.0]).unwrap();
        assert!((FactorPhase::of(&g).unwrap().at(0.0) - PI).abs() < 1e-15);
        // 1/(s^2 + 1): 0 below 1 rad/s, -180 above (the limit from the left half-plane)
        let g = TransferFunction::new(&[1.0], &[1.0, 0.0, 1.0]).unwrap();
        let f = FactorPhase::of(&g).unwrap();
        assert_eq!(f.at(0.5), 0.0);
        assert!((f.at(2.0) + PI).abs() < 1e-15);
    }
}
