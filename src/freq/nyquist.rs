//! Nyquist data of a loop and its encirclement count ([`nyquist`]).

use std::f64::consts::{FRAC_PI_2, PI};

use num_complex::Complex64;

use super::FrequencyDomain;
use super::crossings::limit_at_infinity;
use super::grid::{channel_roots, grid_from_features};
use super::model::Channel;
use super::phase::turn;
use crate::error::{Error, Result};

/// A pole is on the imaginary axis when its real part is below `1e-12` of its magnitude:
/// computed imaginary-axis poles are off by rounding (`1e-16` relative); a pole that far
/// inside the half-plane could not be told from one on the axis by any evaluation.
const ON_AXIS: f64 = 1e-12;

/// The indentation's radius, relative to the pole's frequency (python-control's
/// `indent_radius` is `1e-4` absolute).
const INDENT: f64 = 1e-4;

/// Largest turn of `arg(1 + L)` between two samples of the curve (22.5°), so that a turn is
/// never mistaken for its complement.
const CURVE_STEP: f64 = PI / 8.0;

/// Largest change of `ln |L|` between two samples (a factor 1.65), for a smooth picture.
const CURVE_LOG_STEP: f64 = 0.5;

/// Bisections of one step at most.
const CURVE_BISECTIONS: usize = 40;

/// Points of a curve at most (beyond, the count is an error, not a guess): a loop's curve
/// needs a few thousand; a delay of `τ` up to `ω` about `8 ω τ / π` more.
const CURVE_MAX_POINTS: usize = 200_000;

/// The curve passes through −1 when `|1 + L| ≤ 1e-10 (1 + |L|)`: a closed-loop pole on the
/// axis (within rounding of the evaluation, `1e-15`, with margin) — no count exists.
const THROUGH_MINUS_ONE: f64 = 1e-10;

/// The count's half-turns must come out within 0.05 of a whole number (python-control warns
/// beyond its `encirclement_threshold` of 0.05).
const WHOLE_COUNT: f64 = 0.05;

/// Points of the base sampling of each indentation (before refinement).
const ARC_POINTS: usize = 48;

/// Nyquist data of a loop (see [`nyquist`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Nyquist {
    /// Points `s` of the upper half of the contour, in order: from `s = 0` (or the origin's
    /// indentation) up the imaginary axis, around the indented poles. For a discrete loop,
    /// points `z` of the upper half of the unit circle from `z = 1` to `z = −1`, indented
    /// outwards around poles on the circle.
    pub contour: Vec<Complex64>,
    /// `L(s)` at each point of `contour` (the lower half is its complex conjugate).
    pub response: Vec<Complex64>,
    /// Clockwise encirclements `N` of −1 by the whole curve (negative: counter-clockwise).
    pub encirclements: i64,
    /// Open-loop poles in the open right half-plane, `P` (poles on the axis are indented
    /// around and not counted); for a discrete loop, outside the unit circle.
    pub open_loop_unstable: usize,
    /// Closed-loop poles in the right half-plane by the criterion, `Z = N + P`.
    pub closed_loop_unstable: usize,
    /// The poles on the imaginary axis (with `Im ≥ 0`) the contour is indented around; for a
    /// discrete loop the poles on the unit circle (`Im z ≥ 0`).
    pub indented: Vec<Complex64>,
}

impl Nyquist {
    /// True when the criterion says the closed loop `L / (1 + L)` is stable (`Z = 0`).
    pub fn closed_loop_stable(&self) -> bool {
        self.closed_loop_unstable == 0
    }

    /// The curve for negative frequencies (the mirror image, in the order of the contour from
    /// `−j∞` up to `0`): `(s̄, L(s̄))`, reversed.
    pub fn mirror(&self) -> (Vec<Complex64>, Vec<Complex64>) {
        (
            self.contour.iter().rev().map(|s| s.conj()).collect(),
            self.response.iter().rev().map(|v| v.conj()).collect(),
        )
    }
}

/// Nyquist data of the SISO loop `l` with negative unity feedback: the curve along the
/// Nyquist contour, indented around poles on the imaginary axis, and the number of
/// encirclements of −1 the Nyquist criterion counts; MATLAB `nyquist`, python-control
/// `nyquist_response`.
///
/// The contour runs up the imaginary axis from `s = 0` to `j∞` and closes through the right
/// half-plane; around a pole on the axis (the origin included) it takes a half circle (a quarter
/// at the origin) of small radius to the right, so the pole counts as stable, as python-control
/// indents by default (`indent_direction = 'right'`). The radius is `1e-4` of the pole's
/// frequency (or of the smallest other feature for the origin), shrunk below half the distance
/// to the nearest other root and closed-loop pole, so that no closed-loop pole is skipped.
///
/// The count is the change of `arg(1 + L(s))` along the upper half of the contour, each step of
/// the curve bisected until that argument turns by at most 22.5° (and a delay `τ` by at most as
/// much, `Δω τ ≤ π/8`), beyond the last sample the small turn to `1 + L(j∞)`: by symmetry the
/// whole contour turns twice as much. Both ends of the half are real, so the count is a whole
/// number; a curve through −1 (a closed-loop pole on the axis) is an error, not a count.
/// Clockwise encirclements `N`, open-loop poles in the right half-plane `P`, closed-loop poles
/// there `Z = N + P`: python-control's `nyquist_response(...).count` is `N`.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::nyquist;
/// // an unstable plant stabilised: L = 2 (s + 1) / (s (s - 1)); P = 1, one counter-clockwise turn
/// let l = TransferFunction::new(&[2.0, 2.0], &[1.0, -1.0, 0.0])?;
/// let n = nyquist(&l)?;
/// assert_eq!((n.open_loop_unstable, n.encirclements, n.closed_loop_unstable), (1, -1, 0));
/// assert_eq!(n.indented.len(), 1);                         // the integrator
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// **Discrete time.** The contour is the unit circle `z = e^{jωTs}`, `0 ≤ ω ≤ π/Ts` (the
/// lower half by symmetry), closing around the outside of the circle, indented outwards around
/// poles on the circle (an integrator `z = 1` counts as stable, as in continuous time); `P`
/// counts the poles outside the circle, `Z` the closed-loop poles there. The count is made on
/// the Cayley image `G((1 + s)/(1 − s))` (the same curve, see [`freq`](super)). A loop with a
/// pole at `z = −1` (infinite at `π/Ts`) is an error.
///
/// # Errors
/// [`Error::DimensionMismatch`] for a model that is not SISO; [`Error::Invalid`] for an
/// improper loop or a delayed one whose response does not settle as `ω → ∞` (the contour does
/// not close), for a curve through −1 (a closed-loop pole on the imaginary axis), and for a
/// loop with delays inside loops of its own (see the open-loop poles); [`Error::NotConverged`]
/// if the turns do not add up to whole encirclements; [`Error::TooComplex`] when the curve
/// needs more than 200 000 points (a long delay); as the poles of the loop.
pub fn nyquist<M: FrequencyDomain + ?Sized>(l: &M) -> Result<Nyquist> {
    let ch = l.freq_model()?.siso("nyquist")?;
    nyquist_of(&ch)
}

/// [`nyquist`] of a channel.
pub(crate) fn nyquist_of(ch: &Channel) -> Result<Nyquist> {
    let poles = ch.open_loop_poles()?;
    let Some(l_inf) = limit_at_infinity(ch) else {
        return Err(Error::Invalid {
            what: "nyquist: the loop has no limit as ω → ∞ (improper, or a delay on a direct \
                   feedthrough): the contour does not close"
                .into(),
        });
    };
    if (l_inf + 1.0).norm() <= THROUGH_MINUS_ONE {
        return Err(through_minus_one(ch.frequency(f64::INFINITY)));
    }
    let on_axis = |p: &Complex64| p.re.abs() <= ON_AXIS * p.norm();
    let open_loop_unstable = poles.iter().filter(|p| p.re > 0.0 && !on_axis(p)).count();
    let mut indented: Vec<Complex64> = poles
        .iter()
        .filter(|p| on_axis(p) && p.im >= 0.0)
        .map(|p| Complex64::new(0.0, p.im))
        .collect();
    indented.sort_by(|a, b| a.im.total_cmp(&b.im));
    indented.dedup_by(|b, a| (b.im - a.im).abs() <= ON_AXIS * a.im.abs().max(1.0) * 1e3);
    let radii = indent_radii(ch, &indented)?;

    let roots = channel_roots(ch.delay_free())?;
    let extra: Vec<f64> = if ch.total_delay() > 0.0 {
        vec![1.0 / ch.total_delay()]
    } else {
        vec![]
    };
    let mut grid = grid_from_features(&roots, &extra);
    let settled = |w: f64| (ch.at(w) - l_inf).norm() <= 1e-3 * (1.0 + l_inf).norm().min(1.0);
    let mut top = *grid.last().unwrap_or(&10.0);
    for _ in 0..20 {
        if settled(top) && settled(10.0 * top) {
            break;
        }
        grid.extend(
            crate::analysis::log_points(top.log10(), top.log10() + 1.0, 101)
                .into_iter()
                .skip(1),
        );
        top *= 10.0;
    }

    let too_many = || Error::TooComplex {
        what: format!(
            "points of a Nyquist curve up to ω = {top} rad/s (with delays Στ = {} s)",
            ch.total_delay()
        ),
        limit: CURVE_MAX_POINTS,
    };
    if top * ch.total_delay() / CURVE_STEP > CURVE_MAX_POINTS as f64 {
        return Err(too_many());
    }
    let mut curve = Curve::new(ch);
    let mut w_from = 0.0;
    for (k, p) in indented.iter().enumerate() {
        let r = radii[k];
        if p.im == 0.0 {
            // quarter circle from s = r to s = jr
            curve.arc(Complex64::new(0.0, 0.0), r, 0.0, FRAC_PI_2)?;
            w_from = r;
        } else {
            let w_to = p.im - r;
            curve.axis(w_from, w_to, &grid)?;
            curve.arc(*p, r, -FRAC_PI_2, FRAC_PI_2)?;
            w_from = p.im + r;
        }
    }
    curve.axis(w_from, top, &grid)?;
    // the tail: from L(j top) to L(j∞), a small turn
    let last = *curve.response.last().unwrap_or(&l_inf);
    curve.turn += turn(last + 1.0, l_inf + 1.0);

    if curve.contour.len() >= CURVE_MAX_POINTS {
        return Err(too_many());
    }
    let half_turns = -curve.turn / PI;
    let n = half_turns.round();
    if (half_turns - n).abs() > WHOLE_COUNT {
        return Err(Error::NotConverged {
            what: "Nyquist encirclement count (the turns of 1 + L add up to no whole number)"
                .into(),
            iterations: curve.contour.len(),
            residual: (half_turns - n).abs(),
        });
    }
    let encirclements = n as i64;
    let z = encirclements + open_loop_unstable as i64;
    if z < 0 {
        return Err(Error::NotConverged {
            what: format!(
                "Nyquist count: N = {encirclements} with P = {open_loop_unstable} gives a negative \
                 number of unstable closed-loop poles"
            ),
            iterations: curve.contour.len(),
            residual: z as f64,
        });
    }
    // a discrete loop's contour and poles as points of the z-plane
    Ok(Nyquist {
        contour: curve.contour.iter().map(|s| ch.own_point(*s)).collect(),
        response: curve.response,
        encirclements,
        open_loop_unstable,
        closed_loop_unstable: z as usize,
        indented: indented.iter().map(|s| ch.own_point(*s)).collect(),
    })
}

/// What the error of a curve through −1 says (matched by the margins' stability test).
pub(crate) const THROUGH_MINUS_ONE_MESSAGE: &str = "the curve passes through −1";

fn through_minus_one(w: f64) -> Error {
    Error::Invalid {
        what: format!(
            "nyquist: {THROUGH_MINUS_ONE_MESSAGE} at ω = {w} (a closed-loop pole on the \
             imaginary axis): the encirclements are not defined"
        ),
    }
}

/// The indentation radius of each axis pole: [`INDENT`] of its frequency (of the smallest
/// non-zero root for the origin, or of `1/τ`), below half the distance to any other root of the
/// loop and to any closed-loop pole of a rational loop.
fn indent_radii(ch: &Channel, indented: &[Complex64]) -> Result<Vec<f64>> {
    let g = ch.delay_free();
    let mut others: Vec<Complex64> = channel_roots(g)?;
    if let Some(r) = ch.rational() {
        let cl = r.num() + r.den();
        if cl.degree() > 0 && !cl.is_zero() {
            others.extend(cl.roots()?);
        }
    }
    let smallest = others
        .iter()
        .map(|r| r.norm())
        .filter(|m| *m > 0.0)
        .chain((ch.total_delay() > 0.0).then(|| 1.0 / ch.total_delay()))
        .fold(f64::INFINITY, f64::min);
    let smallest = if smallest.is_finite() { smallest } else { 1.0 };
    Ok(indented
        .iter()
        .map(|p| {
            let base = if p.im == 0.0 { smallest } else { p.im };
            let near = others
                .iter()
                .map(|r| (r - p).norm())
                .filter(|d| *d > ON_AXIS * base.max(1.0) * 1e3)
                .fold(f64::INFINITY, f64::min);
            (INDENT * base).min(0.5 * near)
        })
        .collect())
}

/// The curve being traced, with the accumulated turn of `arg(1 + L)`.
struct Curve<'a> {
    ch: &'a Channel,
    contour: Vec<Complex64>,
    response: Vec<Complex64>,
    turn: f64,
}

impl<'a> Curve<'a> {
    fn new(ch: &'a Channel) -> Curve<'a> {
        Curve {
            ch,
            contour: vec![],
            response: vec![],
            turn: 0.0,
        }
    }

    /// Appends the point `s` (with `L(s)`), after the bisection points its step from the last
    /// point needs; `path(t)` is the contour between the last parameter `t0` and `t`.
    fn push(
        &mut self,
        path: &impl Fn(f64) -> Complex64,
        (t0, v0): (f64, Complex64),
        (t1, v1): (f64, Complex64),
        rate: f64,
        depth: usize,
    ) -> Result<()> {
        let finite = |v: Complex64| v.re.is_finite() && v.im.is_finite();
        if !finite(v1) {
            return Err(Error::Invalid {
                what: format!(
                    "nyquist: the loop is infinite at s = {} on the contour",
                    path(t1)
                ),
            });
        }
        if (v1 + 1.0).norm() <= THROUGH_MINUS_ONE * (1.0 + v1.norm()) {
            return Err(through_minus_one(self.ch.frequency(path(t1).im)));
        }
        let step = turn(v0 + 1.0, v1 + 1.0);
        let dlog = (v1.norm() / v0.norm()).ln().abs();
        let smooth = step.abs() <= CURVE_STEP
            && (dlog.is_nan() || dlog <= CURVE_LOG_STEP)
            && (t1 - t0).abs() * rate <= CURVE_STEP;
        let tm = 0.5 * (t0 + t1);
        let full = self.contour.len() >= CURVE_MAX_POINTS;
        if smooth || full || depth >= CURVE_BISECTIONS || tm == t0 || tm == t1 {
            self.turn += step;
            self.contour.push(path(t1));
            self.response.push(v1);
            return Ok(());
        }
        let vm = self.ch.eval(path(tm));
        self.push(path, (t0, v0), (tm, vm), rate, depth + 1)?;
        self.push(path, (tm, vm), (t1, v1), rate, depth + 1)
    }

    /// Traces `path(t)` through the parameters `ts` (increasing), starting from the last point
    /// of the curve (or at `ts[0]` for the first piece); `rate` bounds how fast a delay turns
    /// the phase per unit of `t`.
    fn trace(&mut self, path: impl Fn(f64) -> Complex64, ts: &[f64], rate: f64) -> Result<()> {
        let Some(&t_first) = ts.first() else {
            return Ok(());
        };
        let mut prev = (t_first, self.ch.eval(path(t_first)));
        if self.contour.is_empty() {
            let v = prev.1;
            if !(v.re.is_finite() && v.im.is_finite()) {
                return Err(Error::Invalid {
                    what: format!("nyquist: the loop is infinite at s = {}", path(t_first)),
                });
            }
            self.contour.push(path(t_first));
            self.response.push(v);
        } else {
            // continue from the last point (the pieces meet where the last one ended)
            let last = *self.response.last().unwrap_or(&prev.1);
            self.turn += turn(last + 1.0, prev.1 + 1.0);
        }
        for &t in &ts[1..] {
            let next = (t, self.ch.eval(path(t)));
            self.push(&path, prev, next, rate, 0)?;
            prev = next;
        }
        Ok(())
    }

    /// The imaginary axis from `jω0` to `jω1`, through the grid points between.
    fn axis(&mut self, w0: f64, w1: f64, grid: &[f64]) -> Result<()> {
        if w1 <= w0 {
            return Ok(());
        }
        let mut ts = vec![w0];
        ts.extend(grid.iter().copied().filter(|w| *w > w0 && *w < w1));
        ts.push(w1);
        let rate = self.ch.total_delay();
        self.trace(|w| Complex64::new(0.0, w), &ts, rate)
    }

    /// The arc `center + r e^{jθ}` from `θ0` to `θ1`.
    fn arc(&mut self, center: Complex64, r: f64, th0: f64, th1: f64) -> Result<()> {
        let ts: Vec<f64> = (0..=ARC_POINTS)
            .map(|k| th0 + (th1 - th0) * k as f64 / ARC_POINTS as f64)
            .collect();
        let rate = r * self.ch.total_delay();
        self.trace(|t| center + Complex64::from_polar(r, t), &ts, rate)
    }
}
