//! Root loci of SISO loops: branches, asymptotes, breakaway points, critical gains
//! ([`root_locus`], [`gain_for_pole`], [`closed_loop_poles`]).

use num_complex::Complex64;

use super::FrequencyDomain;
use super::margins::margins_of;
use super::phase::turn;
use crate::error::{Error, Result};
use crate::poly::Poly;
use crate::tf::TransferFunction;

/// A root moves by at most 5 % of its scale between two gains of the locus
/// (`max(|r|, 1 % of the largest pole or zero)`): smooth curves, and matching by nearest
/// neighbour cannot swap two branches that are farther apart than that.
const LOCUS_STEP: f64 = 0.05;

/// Halvings of one gain step at most (a step of `2⁻²⁴` of a decade is far below any feature).
const LOCUS_BISECTIONS: usize = 24;

/// Gains at most on an adaptive locus.
const LOCUS_MAX_GAINS: usize = 20_000;

/// Gains a decade on the locus' base grid, before refinement.
const GAINS_PER_DECADE: usize = 20;

/// A breakaway point's gain `K = −D/N` is real when its imaginary part is below `1e-8 |K|`:
/// at a simple root of `N D' − N' D` computed to rounding, `Im K` is `O(ε)` relative.
const REAL_GAIN: f64 = 1e-8;

/// A point is on the locus when the angle condition `arg L(s) = 180°` holds to `1e-6` rad
/// (points taken from computed branches satisfy it to `1e-12`).
const ON_LOCUS: f64 = 1e-6;

/// The asymptotes of the branches that go to infinity.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Asymptotes {
    /// Their meeting point on the real axis `σ = (Σ p − Σ z)/(n − m)` (NaN without any).
    pub centroid: f64,
    /// Their angles (degrees), `(2k + 1) 180°/(n − m)`, `k = 0 … n − m − 1`.
    pub angles_deg: Vec<f64>,
}

/// A breakaway or break-in point: two or more branches meet at `s` for the gain `gain`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BreakPoint {
    /// The meeting point.
    pub s: Complex64,
    /// The gain K there (≥ 0).
    pub gain: f64,
}

/// A crossing of the imaginary axis by a branch (in discrete time: of the unit circle, at
/// `z = e^{jωTs}`): a critical gain.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AxisCrossing {
    /// The gain K at the crossing.
    pub gain: f64,
    /// The crossing point `jω` (rad/s; 0 for a real root through the origin); in discrete time
    /// the point `e^{jωTs}` (0 at `z = 1`, `π/Ts` at `z = −1`).
    pub w: f64,
    /// The crossing point itself (with `Im ≥ 0`): `jω`, in discrete time `e^{jωTs}`.
    pub point: Complex64,
}

/// A root locus (see [`root_locus`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RootLocus {
    /// Gains, increasing from 0.
    pub gains: Vec<f64>,
    /// `roots[k][b]`: branch `b` at `gains[k]` (each branch continuous along k).
    pub roots: Vec<Vec<Complex64>>,
    /// Open-loop poles (where the branches start).
    pub poles: Vec<Complex64>,
    /// Open-loop zeros (where `m` branches end).
    pub zeros: Vec<Complex64>,
    /// Asymptotes of the `n − m` other branches.
    pub asymptotes: Asymptotes,
    /// Breakaway and break-in points, by gain.
    pub breakaway: Vec<BreakPoint>,
    /// Imaginary-axis crossings (critical gains), by gain.
    pub crossings: Vec<AxisCrossing>,
    /// The ranges `(K_lo, K_hi)` of gains where the closed loop is stable (`K_hi` may be ∞).
    pub stable_gains: Vec<(f64, f64)>,
}

impl RootLocus {
    /// Branch `b` as a curve (one point per gain).
    pub fn branch(&self, b: usize) -> Vec<Complex64> {
        self.roots.iter().map(|r| r[b]).collect()
    }

    /// Number of branches (the order of the loop).
    pub fn n_branches(&self) -> usize {
        self.poles.len()
    }
}

/// The gain that puts a closed-loop pole at a point (see [`gain_for_pole`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LocusGain {
    /// `|D(s)/N(s)|`: the magnitude condition (MATLAB's `rlocfind`).
    pub gain: f64,
    /// True when the angle condition holds too (the point is on the locus for K ≥ 0).
    pub on_locus: bool,
    /// `arg L(s) − 180°`, wrapped to (−180°, 180°]: 0 on the locus.
    pub angle_error_deg: f64,
    /// The closed-loop poles for `gain`.
    pub poles: Vec<Complex64>,
}

/// The loop's transfer function for the locus (rational, proper).
fn loop_tf<M: FrequencyDomain + ?Sized>(l: &M, what: &str) -> Result<TransferFunction> {
    let ch = l.freq_model()?.siso(what)?;
    // in the loop's own variable: s, or z in discrete time
    let Some(g) = ch.own_rational() else {
        return Err(Error::Invalid {
            what: format!(
                "{what} needs a rational loop (delays give infinitely many branches); take its \
                 Padé approximation (DelayedSystem::pade)"
            ),
        });
    };
    if !g.is_proper() {
        return Err(Error::Improper {
            num_degree: g.num().degree(),
            den_degree: g.den().degree(),
        });
    }
    if g.num().is_zero() {
        return Err(Error::Invalid {
            what: format!("{what}: the loop is zero (every gain leaves the poles in place)"),
        });
    }
    Ok(g.clone())
}

/// The closed-loop poles `D + K N = 0` for each gain (python-control `root_locus_map`), each
/// list sorted by real part, then imaginary part (not matched into branches: see
/// [`root_locus`]).
///
/// # Errors
/// [`Error::InvalidParameter`] for a negative or non-finite gain; as [`root_locus`].
pub fn closed_loop_poles<M: FrequencyDomain + ?Sized>(
    l: &M,
    gains: &[f64],
) -> Result<Vec<Vec<Complex64>>> {
    let g = loop_tf(l, "closed_loop_poles")?;
    gains
        .iter()
        .enumerate()
        .map(|(k, &kk)| {
            crate::error::check_non_negative(&format!("gain K[{k}]"), kk)?;
            let mut r = char_roots(&g, kk)?;
            r.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
            Ok(r)
        })
        .collect()
}

/// Roots of `D + K N`, padded with NaN to `deg D` where the degree drops.
fn char_roots(g: &TransferFunction, k: f64) -> Result<Vec<Complex64>> {
    let n = g.den().degree();
    let p = g.den() + &g.num().scale(k);
    let mut r = if p.degree() == 0 { vec![] } else { p.roots()? };
    r.resize(n, Complex64::new(f64::NAN, f64::NAN));
    Ok(r)
}

/// The root locus of the SISO loop `K l(s)`, `l = N/D`, under negative feedback for `K` from 0
/// to ∞: the closed-loop poles, roots of `D(s) + K N(s)`, with the points and gains that
/// describe it (Evans' rules); MATLAB `rlocus`, python-control `root_locus_map` /
/// `root_locus_plot`.
///
///
/// * **branches** on an adaptive gain grid: between two gains the roots are matched to the
///   nearest (so each branch is one continuous curve) and the step is halved until no root moves
///   by more than 5 % of its distance scale; the breakaway and crossing gains are on the grid, so
///   branches meet where they meet;
/// * **asymptotes** of the `n − m` branches that go to infinity: centroid
///   `σ = (Σ p − Σ z)/(n − m)`, angles `(2k + 1) 180°/(n − m)`;
/// * **breakaway / break-in points**: the roots `s` of `N D' − N' D = 0` (where `dK/ds = 0`) at
///   which `K = −D(s)/N(s)` is real and not negative — real or complex;
/// * **imaginary-axis crossings**: the gains `K = 1/|L(jω)|` at the phase crossovers of `L`
///   (`L(jω)` real and negative, `ω = 0` included): the critical gains, and the ranges of `K`
///   between them where the closed loop is stable;
/// * **discrete time**: the same in the z-plane (`D(z) + K N(z) = 0`, MATLAB's `rlocus` of a
///   discrete model), the critical gains where a branch crosses the unit circle — the gain
///   margins at the loop's phase crossovers on `0 ≤ ω ≤ π/Ts`, `z = −1` included — and the
///   stable ranges those with every root inside the circle;
/// * the gain that places a pole at a chosen point (`K = −D(s)/N(s)`, the magnitude condition)
///   and how far the point is from the locus (the angle condition).
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::root_locus;
/// // the fin servo with La neglected (4-S-2), L = 4500 / (s (s + 361.2)): the two branches
/// // meet at s = -180.6 for K = 361.2^2 / (4 * 4500) = 7.248 (critical damping, zeta = 1)
/// let l = TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?;
/// let rl = root_locus(&l)?;
/// let b = rl.breakaway[0];
/// assert!((b.s.re + 180.6).abs() < 1e-12 && (b.gain - 7.24808).abs() < 1e-5);
/// assert_eq!(rl.asymptotes.angles_deg, vec![90.0, 270.0]);
/// assert!(rl.crossings.is_empty() && rl.stable_gains == vec![(0.0, f64::INFINITY)]);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::DimensionMismatch`] for a model that is not SISO; [`Error::Invalid`] for a loop
/// with delays or a zero loop; [`Error::Improper`] for an improper loop; as the roots of the
/// polynomials involved.
pub fn root_locus<M: FrequencyDomain + ?Sized>(l: &M) -> Result<RootLocus> {
    let g = loop_tf(l, "root_locus")?;
    let poles = char_roots(&g, 0.0)?;
    let zeros = if g.num().degree() > 0 {
        g.zeros()?
    } else {
        vec![]
    };
    let asymptotes = asymptotes(&poles, &zeros);
    let breakaway = breakaway_points(&g)?;
    let crossings = axis_crossings(l)?;
    let stable_gains = stable_ranges(&g, &crossings)?;

    let scale = poles
        .iter()
        .chain(&zeros)
        .map(|r| r.norm())
        .filter(|m| m.is_finite())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut special: Vec<f64> = breakaway.iter().map(|b| b.gain).collect();
    special.extend(crossings.iter().map(|c| c.gain));
    special.retain(|k| *k > 0.0 && k.is_finite());
    // a typical gain: |D/N| at the scale of the features, on the negative real axis
    let probe = Complex64::new(-scale, 0.37 * scale);
    let typical = (g.den().eval_complex(probe) / g.num().eval_complex(probe)).norm();
    let mut lo = typical;
    let mut hi = typical;
    for k in &special {
        lo = lo.min(*k);
        hi = hi.max(*k);
    }
    if !(lo.is_finite() && lo > 0.0) {
        lo = 1.0;
        hi = hi.max(1.0);
    }
    let (lo, hi) = ((lo * 1e-3).log10().floor(), (hi * 1e3).log10().ceil());
    let decades = (hi - lo).max(1.0) as usize;
    let mut base = vec![0.0];
    base.extend(crate::analysis::log_points(
        lo,
        hi,
        decades * GAINS_PER_DECADE + 1,
    ));
    base.extend(&special);
    base.sort_by(f64::total_cmp);
    base.dedup();

    let mut gains = vec![0.0];
    let mut roots = vec![poles.clone()];
    for &k in &base[1..] {
        let prev_k = *gains.last().unwrap_or(&0.0);
        let prev = roots.last().cloned().unwrap_or_default();
        let next = matched(&prev, char_roots(&g, k)?);
        refine_step(
            &g,
            (prev_k, prev),
            (k, next),
            scale,
            0,
            &mut gains,
            &mut roots,
        )?;
    }
    Ok(RootLocus {
        gains,
        roots,
        poles,
        zeros,
        asymptotes,
        breakaway,
        crossings,
        stable_gains,
    })
}

/// Pushes the gains of `(k0, k1]` with their matched roots, halving the step (in log K) until
/// no root moves by more than [`LOCUS_STEP`] of its scale.
fn refine_step(
    g: &TransferFunction,
    (k0, r0): (f64, Vec<Complex64>),
    (k1, r1): (f64, Vec<Complex64>),
    scale: f64,
    depth: usize,
    gains: &mut Vec<f64>,
    roots: &mut Vec<Vec<Complex64>>,
) -> Result<()> {
    let moved = r0.iter().zip(&r1).any(|(a, b)| {
        let d = (a - b).norm();
        d.is_finite() && d > LOCUS_STEP * a.norm().max(b.norm()).max(0.01 * scale)
    });
    let km = if k0 > 0.0 { (k0 * k1).sqrt() } else { 0.5 * k1 };
    if !moved || depth >= LOCUS_BISECTIONS || gains.len() >= LOCUS_MAX_GAINS || km <= k0 || km >= k1
    {
        gains.push(k1);
        roots.push(r1);
        return Ok(());
    }
    let rm = matched(&r0, char_roots(g, km)?);
    let r1 = matched(&rm, r1);
    refine_step(
        g,
        (k0, r0),
        (km, rm.clone()),
        scale,
        depth + 1,
        gains,
        roots,
    )?;
    refine_step(g, (km, rm), (k1, r1), scale, depth + 1, gains, roots)
}

/// `next` reordered so that root `b` is the one nearest to `prev[b]` (greedy on the sorted
/// pair distances; NaN roots last).
fn matched(prev: &[Complex64], next: Vec<Complex64>) -> Vec<Complex64> {
    let n = prev.len();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(n * n);
    for (i, a) in prev.iter().enumerate() {
        for (j, b) in next.iter().enumerate() {
            let d = (a - b).norm();
            pairs.push((if d.is_nan() { f64::INFINITY } else { d }, i, j));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out = vec![Complex64::new(f64::NAN, f64::NAN); n];
    let (mut used_i, mut used_j) = (vec![false; n], vec![false; next.len()]);
    for (_, i, j) in pairs {
        if !used_i[i] && !used_j[j] {
            out[i] = next[j];
            used_i[i] = true;
            used_j[j] = true;
        }
    }
    out
}

/// The asymptotes of `n − m` branches (see [`root_locus`]).
fn asymptotes(poles: &[Complex64], zeros: &[Complex64]) -> Asymptotes {
    let q = poles.len().saturating_sub(zeros.len());
    if q == 0 {
        return Asymptotes {
            centroid: f64::NAN,
            angles_deg: vec![],
        };
    }
    let sum = |r: &[Complex64]| r.iter().map(|z| z.re).sum::<f64>();
    Asymptotes {
        centroid: (sum(poles) - sum(zeros)) / q as f64,
        angles_deg: (0..q)
            .map(|k| (2 * k + 1) as f64 * 180.0 / q as f64)
            .collect(),
    }
}

/// Breakaway and break-in points (see [`root_locus`]), by gain.
fn breakaway_points(g: &TransferFunction) -> Result<Vec<BreakPoint>> {
    let (n, d) = (g.num(), g.den());
    let p: Poly = &(n * &d.derivative()) - &(&n.derivative() * d);
    if p.is_zero() || p.degree() == 0 {
        return Ok(vec![]);
    }
    let mut out: Vec<BreakPoint> = p
        .roots()?
        .into_iter()
        .filter_map(|s| {
            let k = -d.eval_complex(s) / n.eval_complex(s);
            let real = k.im.abs() <= REAL_GAIN * k.norm();
            (k.re.is_finite() && real && k.re >= 0.0).then(|| BreakPoint {
                s: if s.im.abs() <= REAL_GAIN * s.norm() {
                    Complex64::new(s.re, 0.0)
                } else {
                    s
                },
                gain: k.re,
            })
        })
        .collect();
    out.sort_by(|a, b| a.gain.total_cmp(&b.gain).then(a.s.im.total_cmp(&b.s.im)));
    Ok(out)
}

/// Imaginary-axis crossings: the gain margins at the phase crossovers of the loop.
fn axis_crossings<M: FrequencyDomain + ?Sized>(l: &M) -> Result<Vec<AxisCrossing>> {
    let ch = l.freq_model()?.siso("root_locus")?;
    let m = margins_of(&ch)?;
    let point = |w: f64| match ch.sample_time() {
        Some(ts) => Complex64::from_polar(1.0, w * ts),
        None => Complex64::new(0.0, w),
    };
    let mut out: Vec<AxisCrossing> = m
        .phase_crossovers
        .iter()
        .filter(|c| c.gain_margin.is_finite())
        .map(|c| AxisCrossing {
            gain: c.gain_margin,
            w: c.w,
            point: point(c.w),
        })
        .collect();
    out.sort_by(|a, b| a.gain.total_cmp(&b.gain));
    Ok(out)
}

/// The ranges of K where every root of `D + K N` has a negative real part (in discrete time:
/// is inside the unit circle), from a test inside
/// each interval between critical gains (merged where neighbours are both stable).
fn stable_ranges(g: &TransferFunction, crossings: &[AxisCrossing]) -> Result<Vec<(f64, f64)>> {
    let mut edges = vec![0.0];
    edges.extend(crossings.iter().map(|c| c.gain));
    edges.push(f64::INFINITY);
    edges.dedup();
    let mut out: Vec<(f64, f64)> = Vec::new();
    for w in edges.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mid = match (a > 0.0, b.is_finite()) {
            (true, true) => (a * b).sqrt(),
            (false, true) => 0.5 * b,
            (true, false) => 2.0 * a,
            (false, false) => 1.0,
        };
        let roots = char_roots(g, mid)?;
        let stable = if g.is_discrete() {
            roots.iter().all(|r| r.norm() < 1.0)
        } else {
            roots.iter().all(|r| r.re < 0.0)
        };
        if stable {
            match out.last_mut() {
                Some(last) if last.1 == a => last.1 = b,
                _ => out.push((a, b)),
            }
        }
    }
    Ok(out)
}

/// The gain that puts a closed-loop pole of `K L` at `s`: `K = |D(s)/N(s)|` (the magnitude
/// condition, MATLAB `rlocfind`), whether `s` is on the locus (the angle condition
/// `arg L(s) = 180°`), and the closed-loop poles for that gain.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::gain_for_pole;
/// // the fin servo (4-S-2): poles at -180.6 ± 180.6 j (zeta = 0.707) need K = 2 * 180.6^2 / 4500
/// let l = TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?;
/// let g = gain_for_pole(&l, Complex64::new(-180.6, 180.6))?;
/// assert!(g.on_locus && (g.gain - 2.0 * 180.6 * 180.6 / 4500.0).abs() < 1e-12);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite point; [`Error::Invalid`] at a zero of the loop (no
/// finite gain) and as [`root_locus`].
pub fn gain_for_pole<M: FrequencyDomain + ?Sized>(l: &M, s: Complex64) -> Result<LocusGain> {
    crate::error::check_finite("pole location", &[s.re, s.im])?;
    let g = loop_tf(l, "gain_for_pole")?;
    let nv = g.num().eval_complex(s);
    let dv = g.den().eval_complex(s);
    if nv.norm() == 0.0 {
        return Err(Error::Invalid {
            what: format!("gain_for_pole: s = {s} is a zero of the loop (no finite gain)"),
        });
    }
    let gain = dv.norm() / nv.norm();
    // arg L(s) − 180° = arg(−N/D), in (−180°, 180°]
    let angle = turn(dv, -nv);
    Ok(LocusGain {
        gain,
        on_locus: angle.abs() <= ON_LOCUS,
        angle_error_deg: angle.to_degrees(),
        poles: char_roots(&g, gain)?,
    })
}
