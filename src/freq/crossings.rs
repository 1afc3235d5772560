//! Where a SISO frequency response crosses a level, the negative real axis, or comes closest to
//! −1: every such frequency, each found by root finding from a bracket or a seed.
//!
//! Candidates come from two sources, whose union is refined:
//! * **a scan** of the response on the automatic grid from `ω = 0`, extended by decades until
//!   the response has settled at both ends and bisected wherever a step turns the phase by more
//!   than 22.5° or changes the magnitude by more than a factor `e^{0.5}` (or lets a delay turn
//!   the phase by more than 22.5°): a sign change between two samples is a bracket;
//! * for a rational channel `N/D`, **polynomials in ω** whose real positive roots are every
//!   candidate (python-control's method, `margins.py`): `|N(jω)|² − ℓ²|D(jω)|²` for the level
//!   `ℓ`, `Im N(jω) conj D(jω)` for the real axis, the derivative of `|N + D|²/|D|²` for the
//!   distance to −1 (up to order 12). Their roots, computed in f64 from squared coefficients, are seeds only:
//!   each is bracketed and refined on the response itself.
//!
//! Every root is then polished by Brent's method on a smooth function of the response
//! (`ln |G| − ln ℓ`, `Im G / |G|`) to `4 ε` relative, a minimum of `|1 + G|` by Brent's search.

use num_complex::Complex64;

use super::grid::{channel_roots, grid_from_features};
use super::model::Channel;
use super::phase::turn;
use super::solve::{bracket_around, brent_max, brent_root};
use crate::error::Result;
use crate::linalg::balance::power_of_two_below;
use crate::poly::Poly;

/// Largest phase change between two samples of a scan (22.5°): a crossing of the negative real
/// axis is then a sign change of `Im G` between two samples with `Re G < 0`.
const SCAN_PHASE_STEP: f64 = std::f64::consts::PI / 8.0;

/// Largest change of `ln |G|` between two samples of a scan: a factor `e^{0.5} ≈ 1.65`
/// (4.3 dB), so that a level is crossed and crossed back within one step only by a response
/// with a sharper feature than the grid's refinement already resolves.
const SCAN_LOG_GAIN_STEP: f64 = 0.5;

/// Bisections of one scan step at most (a step `2⁻³⁰` of the grid's spacing is far below any
/// feature the grid resolves).
const SCAN_BISECTIONS: usize = 30;

/// The scan stops bisecting when it has this many samples (a delay of `τ` s scanned up to
/// `ω` rad/s needs about `8 ω τ / π` samples; 400 000 covers `ωτ ≈ 1.5e5`).
const SCAN_MAX_SAMPLES: usize = 400_000;

/// The scan's range grows by decades, at most this many each way, until the response has
/// settled: at the top within `1e-3` of the level of its limit `G(j∞)` (three decades at
/// most when there is no limit), at the bottom farther than a factor `1e3` from 1 when the
/// channel has roots at the origin.
const SCAN_DECADES: usize = 20;

/// A channel's response has settled at the top of the scan when `|G(jω) − G(j∞)|` is below
/// `1e-3` (of 1, of the level, or of `|G(j∞)|`): no crossing of a level above that is left.
const SETTLED: f64 = 1e-3;

/// A root of a seed polynomial is real when its imaginary part is below `1e-6` of its
/// magnitude: simple real roots come out real to `1e-15`, double ones (tangencies) to `√ε`;
/// a spurious seed costs only a failed bracket.
const REAL_SEED: f64 = 1e-6;

/// The stationary points of `|1 + G|²` are seeded from their polynomial (degree `4n` in ω,
/// `2n` in ω²) for loops up to order 12, where its companion matrix is still cheap and its
/// roots meaningful; beyond, from the scan's local minima alone, which the scan's resolution of
/// the phase (22.5° a step) and the gain (4.3 dB a step) keeps apart.
const MAX_STATIONARY_ORDER: usize = 12;

/// Two refined roots within `1e-10` relative are one crossing found twice (by the scan and by a
/// seed); refined roots are good to `4 ε`.
const SAME_ROOT: f64 = 1e-10;

/// Samples of a channel's response along the frequency axis, from `ω = 0` (see the
/// [module docs](self)).
pub(crate) struct Scan {
    /// Frequencies (rad/s), increasing, from 0.
    pub w: Vec<f64>,
    /// `G(jω)` at each.
    pub v: Vec<Complex64>,
}

impl Scan {
    /// The scan of `ch` (see the [module docs](self)).
    ///
    /// # Errors
    /// As the poles and zeros of the channel's delay-free part; [`Error::TooComplex`] when the
    /// scan would need more than 400 000 samples (a long delay scanned far up).
    ///
    /// [`Error::TooComplex`]: crate::error::Error::TooComplex
    ///
    /// `level` is the smallest magnitude of interest (1 for margins, the −3 dB level for the
    /// bandwidth): the top of the scan is settled below `1e-3` of it.
    pub(crate) fn of(ch: &Channel, level: f64) -> Result<Scan> {
        let g0 = ch.delay_free();
        let roots = channel_roots(g0)?;
        let extra: Vec<f64> = if ch.total_delay() > 0.0 {
            vec![1.0 / ch.total_delay()]
        } else {
            vec![]
        };
        let mut base = grid_from_features(&roots, &extra);
        let at_origin = g0.num().zeros_at_origin() + g0.den().zeros_at_origin() > 0;
        let limit = limit_at_infinity(ch);
        let settled_top = |w: f64| {
            let v = ch.at(w);
            match limit {
                Some(l) => (v - l).norm() <= SETTLED * level.min(1.0).max(l.norm().min(1.0)),
                None => false,
            }
        };
        let mut top = *base.last().unwrap_or(&10.0);
        // a response without a limit at infinity (improper, or a delay on a direct
        // feedthrough) never settles: three decades beyond its features, then stop
        let decades = if limit.is_some() { SCAN_DECADES } else { 3 };
        for _ in 0..decades {
            if settled_top(top) && settled_top(10.0 * top) {
                break;
            }
            let next = top * 10.0;
            base.extend(
                crate::analysis::log_points(top.log10(), next.log10(), 101)
                    .into_iter()
                    .skip(1),
            );
            top = next;
        }
        let mut bottom = base[0];
        if at_origin {
            for _ in 0..SCAN_DECADES {
                if ch.at(bottom).norm().ln().abs() > 3.0 * 10f64.ln() {
                    break;
                }
                let next = bottom / 10.0;
                let mut low = crate::analysis::log_points(next.log10(), bottom.log10(), 101);
                low.pop();
                low.extend(base);
                base = low;
                bottom = next;
            }
        }
        let rate = ch.total_delay();
        let too_many = || crate::error::Error::TooComplex {
            what: format!(
                "samples scanning a response up to ω = {top} rad/s (with delays Στ = {rate} s)"
            ),
            limit: SCAN_MAX_SAMPLES,
        };
        if top * rate / SCAN_PHASE_STEP > SCAN_MAX_SAMPLES as f64 {
            return Err(too_many());
        }
        let f = |w: f64| ch.at(w);
        let mut w = vec![0.0];
        let mut v = vec![f(0.0)];
        for &b in &base {
            let (a, va) = (*w.last().unwrap_or(&0.0), *v.last().unwrap_or(&f(0.0)));
            let vb = f(b);
            refine(&f, (a, va), (b, vb), rate, 0, &mut w, &mut v);
        }
        if w.len() >= SCAN_MAX_SAMPLES {
            return Err(too_many());
        }
        Ok(Scan { w, v })
    }
}

/// Pushes the samples of `(a, b]` onto `w`, `v`: `b` itself, after the bisection points its
/// step needs (see [`SCAN_PHASE_STEP`], [`SCAN_LOG_GAIN_STEP`]).
fn refine(
    f: &impl Fn(f64) -> Complex64,
    (a, va): (f64, Complex64),
    (b, vb): (f64, Complex64),
    rate: f64,
    depth: usize,
    w: &mut Vec<f64>,
    v: &mut Vec<Complex64>,
) {
    let ok = |z: Complex64| z.re.is_finite() && z.im.is_finite() && z.norm() > 0.0;
    let smooth = ok(va) && ok(vb) && {
        let dphase = turn(va, vb).abs();
        let dgain = (vb.norm() / va.norm()).ln().abs();
        dphase <= SCAN_PHASE_STEP && dgain <= SCAN_LOG_GAIN_STEP
    };
    let delay_ok = (b - a) * rate <= SCAN_PHASE_STEP;
    let m = if a > 0.0 && delay_ok {
        (a * b).sqrt()
    } else {
        0.5 * (a + b)
    };
    if (smooth && delay_ok)
        || depth >= SCAN_BISECTIONS
        || w.len() >= SCAN_MAX_SAMPLES
        // also stops at a NaN end or midpoint: every comparison with NaN is false, and a
        // bisection that never pushes a sample would run all 2^SCAN_BISECTIONS branches
        || !(m > a && m < b)
    {
        if b > a {
            w.push(b);
            v.push(vb);
        }
        return;
    }
    let vm = f(m);
    refine(f, (a, va), (m, vm), rate, depth + 1, w, v);
    refine(f, (m, vm), (b, vb), rate, depth + 1, w, v);
}

/// `G(j∞)` when the channel has a limit there: the ratio of leading coefficients of a proper
/// rational channel (0 when strictly proper); for a channel with delays the value at a very
/// high frequency when the response has settled there (checked at two frequencies a decade
/// apart); `None` for an improper channel or a delayed one that does not settle.
pub(crate) fn limit_at_infinity(ch: &Channel) -> Option<Complex64> {
    let g = ch.delay_free();
    match ch.rational() {
        Some(g) => {
            let rd = g.relative_degree();
            if rd > 0 {
                Some(Complex64::new(0.0, 0.0))
            } else if rd == 0 {
                Some(Complex64::new(g.num().leading() / g.den().leading(), 0.0))
            } else {
                None
            }
        }
        None => {
            if g.relative_degree() < 0 {
                return None;
            }
            let big = channel_roots(g)
                .ok()?
                .iter()
                .map(|r| r.norm())
                .fold(1.0 / ch.total_delay(), f64::max)
                * 1e8;
            let (v1, v2) = (ch.at(big), ch.at(10.0 * big));
            ((v1 - v2).norm() <= SETTLED * SETTLED * (1.0 + v1.norm())).then_some(v2)
        }
    }
}

/// The real and imaginary parts of `p(jω)` as polynomials in ω (highest power first).
fn poly_jw(p: &Poly) -> (Poly, Poly) {
    let c = p.coeffs();
    let n = c.len() - 1;
    let mut re = vec![0.0; n + 1];
    let mut im = vec![0.0; n + 1];
    for (i, &ck) in c.iter().enumerate() {
        let k = n - i; // power of s
        match k % 4 {
            0 => re[i] = ck,
            1 => im[i] = ck,
            2 => re[i] = -ck,
            _ => im[i] = -ck,
        }
    }
    (Poly::from_vec_unchecked(re), Poly::from_vec_unchecked(im))
}

/// The real roots `ω ≥ 0` of a seed polynomial (none for the zero polynomial or when its roots
/// cannot be computed).
///
/// The polynomials of the [module docs](self) are even or odd in ω (`p(−ω) = ±p(ω)`, as
/// `|N(jω)|²` is): an odd one loses its root at 0, and an even one is a polynomial in
/// `x = ω²` of half the degree, whose positive real roots are `ω²`. That polynomial is
/// scaled, `x = σ y` with `σ` the power of two nearest `|r0/rn|^{1/n}`, so its coefficients —
/// spread over dozens of decades for a loop whose poles span a few — are balanced before the
/// companion matrix sees them.
fn real_seeds(p: &Poly) -> Vec<f64> {
    if p.is_zero() || p.degree() == 0 {
        return vec![];
    }
    let c = p.coeffs();
    let n = p.degree();
    let power = |i: usize| n - i;
    let odd = c
        .iter()
        .enumerate()
        .all(|(i, v)| *v == 0.0 || power(i) % 2 == 1);
    let even = c
        .iter()
        .enumerate()
        .all(|(i, v)| *v == 0.0 || power(i) % 2 == 0);
    if !(odd || even) {
        return general_real_seeds(p);
    }
    // coefficients of x^k, highest first: from the powers ω^(2k) (even) or ω^(2k+1) (odd)
    let shift = usize::from(odd);
    let mut x: Vec<f64> = c
        .iter()
        .enumerate()
        .filter(|(i, _)| (power(*i) + shift) % 2 == 0 && power(*i) >= shift)
        .map(|(_, v)| *v)
        .collect();
    while x.len() > 1 && *x.last().unwrap_or(&1.0) == 0.0 {
        // roots at x = 0 (ω = 0): not crossings at positive frequencies
        x.pop();
    }
    let m = x.len() - 1;
    if m == 0 {
        return vec![];
    }
    let sigma = power_of_two(((x[m] / x[0]).abs()).powf(1.0 / m as f64));
    let scaled: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, v)| v * sigma.powi((m - i) as i32))
        .collect();
    let Ok(q) = Poly::new(&scaled) else {
        return vec![];
    };
    let Ok(r) = q.roots() else {
        return vec![];
    };
    r.iter()
        .filter(|z| z.re > 0.0 && z.im.abs() <= REAL_SEED * z.norm())
        .map(|z| (z.re * sigma).sqrt())
        .filter(|w| w.is_finite())
        .collect()
}

/// The real roots of a polynomial without parity (absolute values).
fn general_real_seeds(p: &Poly) -> Vec<f64> {
    let Ok(r) = p.roots() else {
        return vec![];
    };
    r.iter()
        .filter(|z| z.im.abs() <= REAL_SEED * z.norm())
        .map(|z| z.re.abs())
        .filter(|x| x.is_finite())
        .collect()
}

/// The power of two nearest `x` (1 for zero or non-finite `x`): scaling by it is exact.
fn power_of_two(x: f64) -> f64 {
    if x.is_finite() && x > 0.0 {
        power_of_two_below(x * std::f64::consts::SQRT_2)
    } else {
        1.0
    }
}

/// Sorted, with roots within [`SAME_ROOT`] merged.
fn dedup(mut r: Vec<f64>) -> Vec<f64> {
    r.sort_by(f64::total_cmp);
    r.dedup_by(|b, a| (*b - *a).abs() <= SAME_ROOT * a.abs().max(f64::MIN_POSITIVE));
    r
}

/// Every `ω > 0` where `h` changes sign: sign changes between consecutive samples of the scan
/// (`hs[k] = h(w[k])`, precomputed) and around the seeds, each refined by Brent's method.
fn roots_of(h: &impl Fn(f64) -> f64, scan_w: &[f64], hs: &[f64], seeds: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for k in 1..scan_w.len() {
        let (a, b) = (scan_w[k - 1], scan_w[k]);
        let (ha, hb) = (hs[k - 1], hs[k]);
        if ha.is_finite() && hb.is_finite() && (ha > 0.0) != (hb > 0.0) {
            out.push(brent_root(h, a, b, ha, hb));
        } else if hb == 0.0 && ha != 0.0 {
            out.push(b);
        }
    }
    out.retain(|w| *w > 0.0);
    let top = scan_w.last().copied().unwrap_or(1.0).max(1.0) * 1e10;
    for &s in seeds {
        if s > 0.0
            && let Some((a, b, fa, fb)) = bracket_around(h, s, 0.0, top)
        {
            out.push(brent_root(h, a, b, fa, fb));
        }
    }
    dedup(out)
}

/// Every frequency `ω > 0` where `|G(jω)|` crosses `level` (gain crossovers for `level = 1`).
pub(crate) fn level_crossings(ch: &Channel, scan: &Scan, level: f64) -> Vec<f64> {
    let ln_level = level.ln();
    let h = |w: f64| ch.at(w).norm().ln() - ln_level;
    let hs: Vec<f64> = scan.v.iter().map(|v| v.norm().ln() - ln_level).collect();
    let seeds = match ch.rational() {
        Some(g) => {
            let (nr, ni) = poly_jw(g.num());
            let (dr, di) = poly_jw(g.den());
            let n2 = &(&nr * &nr) + &(&ni * &ni);
            let d2 = &(&dr * &dr) + &(&di * &di);
            real_seeds(&(&n2 - &d2.scale(level * level)))
        }
        None => vec![],
    };
    roots_of(&h, &scan.w, &hs, &seeds)
}

/// Every frequency `ω ≥ 0` where `G(jω)` is real and finite: the real-axis crossings (`ω = 0`
/// first when `G(0)` is finite).
pub(crate) fn real_axis_crossings(ch: &Channel, scan: &Scan) -> Vec<f64> {
    let sin_phase = |v: Complex64| v.im / v.norm();
    let h = |w: f64| sin_phase(ch.at(w));
    let hs: Vec<f64> = scan.v.iter().map(|v| sin_phase(*v)).collect();
    let seeds = match ch.rational() {
        Some(g) => {
            let (nr, ni) = poly_jw(g.num());
            let (dr, di) = poly_jw(g.den());
            let q = &(&ni * &dr) - &(&nr * &di);
            if q.is_zero() {
                // G(jω) is real at every ω: the curve lies on the real axis and crosses it
                // nowhere (python-control finds no crossing either)
                return vec![];
            }
            real_seeds(&q)
        }
        None => vec![],
    };
    let mut out = roots_of(&h, &scan.w, &hs, &seeds);
    // at a pole on the axis the phase jumps without a crossing of finite points
    out.retain(|&w| {
        let v = ch.at(w);
        v.re.is_finite() && v.im.is_finite() && v.norm() < f64::MAX.sqrt()
    });
    let g0 = ch.at(0.0);
    if g0.re.is_finite() && g0.im.is_finite() {
        out.insert(0, 0.0);
    }
    out
}

/// The smallest distance `min |1 + G(jω)|` over `0 ≤ ω ≤ ∞` and where it is reached: the
/// global minimum of the local minima of the scan and of the seeds, each refined by Brent's
/// search (and, for a rational channel, polished to rounding as a root of the derivative of
/// `|1 + G(jω)|²`), and the ends `ω = 0` and `ω → ∞` (frequency `∞`).
pub(crate) fn closest_to_minus_one(ch: &Channel, scan: &Scan) -> (f64, f64) {
    let d = |w: f64| (ch.at(w) + 1.0).norm();
    let ds: Vec<f64> = scan.v.iter().map(|v| (v + 1.0).norm()).collect();
    let slope = ch.rational().map(|g| {
        let dn = g.num().derivative();
        let dd = g.den().derivative();
        let (num, den) = (g.num().clone(), g.den().clone());
        move |w: f64| {
            // d|1 + G(jω)|²/dω = 2 Re(conj(1 + G) j G'(jω)), G' = (N'D − N D') / D²
            let s = Complex64::new(0.0, w);
            let (n, dv) = (num.eval_complex(s), den.eval_complex(s));
            let gp = (dn.eval_complex(s) * dv - n * dd.eval_complex(s)) / (dv * dv);
            ((n / dv + 1.0).conj() * Complex64::new(0.0, 1.0) * gp).re
        }
    });
    let mut best = (f64::INFINITY, f64::NAN);
    let mut consider = |w: f64| {
        let value = if w.is_infinite() {
            limit_at_infinity(ch).map_or(f64::NAN, |l| (l + 1.0).norm())
        } else {
            d(w)
        };
        if value.is_finite() && value < best.0 {
            best = (value, w);
        }
    };
    consider(f64::INFINITY);
    consider(0.0);
    let polish = |w: f64| match &slope {
        Some(f) if w > 0.0 => bracket_around(f, w, 0.0, f64::MAX)
            .map_or(w, |(a, b, fa, fb)| brent_root(f, a, b, fa, fb)),
        _ => w,
    };
    let n = scan.w.len();
    for k in 1..n {
        let left = ds[k - 1];
        let right = if k + 1 < n { ds[k + 1] } else { f64::INFINITY };
        // strictly below the left neighbour: a flat stretch (|1 + G| = 1 to rounding far
        // above the features) is not a row of minima
        if ds[k] < left && ds[k] <= right {
            let hi = if k + 1 < n { scan.w[k + 1] } else { scan.w[k] };
            let (w, _) = brent_max(|w| -d(w), scan.w[k - 1], hi);
            // at a flat minimum rounding decides between nearby values: the polished
            // stationary point is taken, not the smaller of the two
            consider(polish(w));
        }
    }
    if let Some(g) = ch
        .rational()
        .filter(|g| g.den().degree() <= MAX_STATIONARY_ORDER)
    {
        let (nr, ni) = poly_jw(g.num());
        let (dr, di) = poly_jw(g.den());
        let (sr, si) = (&nr + &dr, &ni + &di);
        let s2 = &(&sr * &sr) + &(&si * &si);
        let d2 = &(&dr * &dr) + &(&di * &di);
        let stat = &(&s2.derivative() * &d2) - &(&s2 * &d2.derivative());
        for s in real_seeds(&stat) {
            if s > 0.0 {
                consider(polish(s));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::model::FreqModel;
    use crate::tf::TransferFunction;

    fn channel(num: &[f64], den: &[f64]) -> Channel {
        let g = TransferFunction::new(num, den).unwrap();
        g.freq_model().unwrap().siso("test").unwrap()
    }

    #[test]
    fn crossings_of_matlabs_allmargin_example() {
        // L = 25 / (s^3 + 10 s^2 + 10 s + 10): phase crossover at sqrt(10) with L = -25/90
        let ch = channel(&[25.0], &[1.0, 10.0, 10.0, 10.0]);
        let scan = Scan::of(&ch, 1.0).unwrap();
        let x = real_axis_crossings(&ch, &scan);
        assert_eq!(x.len(), 2, "{x:?}");
        assert_eq!(x[0], 0.0);
        assert!((x[1] - 10f64.sqrt()).abs() <= 4.0 * f64::EPSILON * x[1]);
        let g = level_crossings(&ch, &scan, 1.0);
        assert_eq!(g.len(), 1);
        assert!((ch.at(g[0]).norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bisection_stops_at_a_nan_end() {
        // a NaN end once made every comparison false and the bisection ran 2^30 branches
        // without pushing a sample (found by the hostile-model property test)
        let calls = std::cell::Cell::new(0usize);
        let f = |_: f64| {
            calls.set(calls.get() + 1);
            Complex64::new(1.0, 0.0)
        };
        let (mut w, mut v) = (vec![0.0], vec![Complex64::new(1.0, 0.0)]);
        let one = Complex64::new(1.0, 0.0);
        refine(&f, (0.0, one), (f64::NAN, one), 1.0, 0, &mut w, &mut v);
        refine(&f, (f64::NAN, one), (1.0, one), 1.0, 0, &mut w, &mut v);
        assert_eq!(calls.get(), 0);
        assert!(w.iter().all(|w| !w.is_nan()), "{w:?}");
    }
}
