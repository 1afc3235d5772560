//! Frequency grids: the checks every user-given grid passes, and the automatic grid that
//! resolves every pole and zero ([`frequency_grid`]).

use num_complex::Complex64;

use super::FrequencyDomain;
use super::model::Model;
use crate::error::{Error, Result};

/// Points a decade of the automatic grid's logarithmic base (before the refinement around
/// lightly damped poles and zeros): smooth Bode and Nyquist curves of well-damped factors, whose
/// phase turns by at most 90° a decade (under 1° a step).
const POINTS_PER_DECADE: f64 = 100.0;

/// A pole or zero pair with damping `|ζ|` below 0.3 gets the refinement of [`frequency_grid`]: its
/// resonance (the band `ω_n e^{±2ζ}` where its phase turns) is narrower than 0.6 in `ln ω`,
/// which 100 points a decade (0.023 apart) resolve for `ζ ≥ 0.3` only roughly.
const LIGHT_DAMPING: f64 = 0.3;

/// Grid points closer than `1e-13` relative are merged (rounding of `exp` and `powf`, 500 ulp).
const SAME_FREQUENCY: f64 = 1e-13;

/// The checks of a frequency grid given by the user: at least one point, every point finite and
/// not negative, strictly increasing (the phase is followed along the grid).
///
/// # Errors
/// [`Error::Empty`] for an empty grid; [`Error::NonFinite`] naming the index and value of a NaN
/// or infinite frequency; [`Error::InvalidParameter`] for a negative one; [`Error::Invalid`]
/// when a frequency is not above the one before it.
pub(crate) fn check_grid(w: &[f64]) -> Result<()> {
    if w.is_empty() {
        return Err(Error::Empty {
            what: "frequency grid".into(),
        });
    }
    crate::error::check_finite("frequency grid", w)?;
    for (k, &wk) in w.iter().enumerate() {
        if wk < 0.0 {
            return Err(Error::InvalidParameter {
                name: format!("frequency w[{k}]"),
                value: wk,
                reason: "must not be negative (give ω ≥ 0 in rad/s; negative frequencies are \
                         the mirror image)"
                    .into(),
            });
        }
        if k > 0 && wk <= w[k - 1] {
            return Err(Error::Invalid {
                what: format!(
                    "frequency grid must be strictly increasing: w[{k}] = {wk} follows w[{}] = {}",
                    k - 1,
                    w[k - 1]
                ),
            });
        }
    }
    Ok(())
}

/// The automatic frequency grid of a model (rad/s, increasing): python-control's range, denser,
/// resolving every lightly damped pole and zero.
///
/// The automatic range is python-control's rule of thumb (`_default_frequency_range`): one
/// decade beyond the smallest and the largest non-zero pole or zero magnitude, rounded to whole
/// decades (`logspace(-1, 1)` without features). python-control then spaces 1 000 points evenly
/// in log ω, which misses a lightly damped peak by tens of dB: at `ζ = 1e-4` the resonance is
/// `2ζω_n` wide, a hundred times narrower than the grid's spacing. Here, on top of 100 points a
/// decade, every pole or zero pair with `ζ < 0.3` gets 65 more points spaced `ζ/4` apart in
/// `ln ω` across `ω_n e^{±8ζ}` (the phase of the pair then turns by at most 14° a step, its
/// magnitude peak is sampled to 0.07 dB) plus the pair's own peak frequency `ω_n √(1 − 2ζ²)`;
/// pairs on the imaginary axis get points at relative distances `1e-6 … 0.3` on both sides of
/// `ω_n` (never `ω_n` itself, where the response is infinite). A delay `τ` adds the feature
/// `1/τ`, where its phase lag reaches one radian.
///
/// A discrete model's range is python-control 0.10.2's for discrete time: one decade beyond
/// `|ln |z|| / Ts` of its poles and zeros (not at 0, not on the unit circle), rounded, widened
/// to contain `0.9 π/Ts`; its lightly damped roots are refined as those of their continuous
/// equivalents `ln(z)/Ts`; the grid ends at the Nyquist frequency `π/Ts` (python-control's
/// stops below it), or just below it (`(1 − 10⁻⁶) π/Ts`) when a pole sits at `z = −1`.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::{frequency_grid, peak_gain};
/// // a resonance with zeta = 1e-4 at 10 rad/s: the grid samples its peak to 0.1 %
/// let g = TransferFunction::new(&[100.0], &[1.0, 2e-3, 100.0])?;
/// let w = frequency_grid(&g)?;
/// assert_eq!((w[0], *w.last().unwrap()), (1.0, 100.0));    // a decade beyond the feature
/// let best = w.iter().map(|&w| g.eval(Complex64::new(0.0, w)).norm()).fold(0.0, f64::max);
/// let peak = peak_gain(&g)?.value;                            // 1 / (2 zeta) = 5000
/// assert!((best / peak - 1.0).abs() < 1e-3);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// As the poles and zeros of the model's channels ([`TransferFunction::poles`],
/// [`StateSpace::transfer_function`]).
///
/// [`TransferFunction::poles`]: crate::tf::TransferFunction::poles
/// [`StateSpace::transfer_function`]: crate::ss::StateSpace::transfer_function
pub fn frequency_grid<M: FrequencyDomain + ?Sized>(sys: &M) -> Result<Vec<f64>> {
    model_grid(&sys.freq_model()?)
}

/// The automatic grid of a model (see [`frequency_grid`]).
pub(crate) fn model_grid(model: &Model) -> Result<Vec<f64>> {
    if let Some(ts) = model.domain().sample_time() {
        return sampled_grid(model, ts);
    }
    let mut roots = Vec::new();
    for o in 0..model.n_outputs() {
        for i in 0..model.n_inputs() {
            roots.extend(channel_roots(model.channel(o, i)?.delay_free())?);
        }
    }
    let extra = delay_features(model);
    Ok(grid_from_features(&roots, &extra))
}

/// The poles and zeros of a transfer function (none for a constant part).
pub(crate) fn channel_roots(g: &crate::tf::TransferFunction) -> Result<Vec<Complex64>> {
    let mut r = Vec::new();
    if g.den().degree() > 0 {
        r.extend(g.poles()?);
    }
    if g.num().degree() > 0 {
        r.extend(g.zeros()?);
    }
    Ok(r)
}

/// `1/τ` of every positive delay of the model.
fn delay_features(model: &Model) -> Vec<f64> {
    let t = model.total_delay();
    if t > 0.0 { vec![1.0 / t] } else { vec![] }
}

/// A root of a discrete channel is left out of python-control's range when its magnitude is
/// within `1e-10` of 1 (python-control's test; on the unit circle `ln |z|` is 0).
const PC_AT_ONE: f64 = 1e-10;

/// The automatic grid of a discrete model (see [`frequency_grid`]).
fn sampled_grid(model: &Model, ts: f64) -> Result<Vec<f64>> {
    let nyquist = std::f64::consts::PI / ts;
    let mut roots = Vec::new();
    let mut at_minus_one = false;
    for o in 0..model.n_outputs() {
        for i in 0..model.n_inputs() {
            let ch = model.channel(o, i)?;
            at_minus_one |= ch.pole_at_nyquist();
            if let Some(g) = ch.own_rational() {
                roots.extend(channel_roots(g)?);
            }
        }
    }
    // python-control 0.10.2's range: |ln |z|| / Ts of the roots (not at 0, not on the unit
    // circle), a decade beyond, rounded, and 0.9 π/Ts inside
    let mags: Vec<f64> = roots
        .iter()
        .map(|z| z.norm())
        .filter(|m| *m > 0.0 && (m - 1.0).abs() >= PC_AT_ONE)
        .map(|m| (m.ln() / ts).abs())
        .filter(|m| m.is_finite() && *m > 0.0)
        .collect();
    let interesting = (0.9 * nyquist).log10();
    let (lo, hi) = decade_range(&mags);
    let (lo, hi) = (lo.min(interesting), hi.max(interesting));
    // the resonances of the continuous equivalents s = ln(z) / Ts
    let equivalents: Vec<Complex64> = roots.iter().map(|z| z.ln() / ts).collect();
    let mut w = fill_grid(lo, hi, &equivalents);
    w.retain(|x| *x < nyquist);
    // ending at the Nyquist frequency, or just below it at a pole z = −1 (infinite there)
    w.push(if at_minus_one {
        nyquist * (1.0 - 1e-6)
    } else {
        nyquist
    });
    w.dedup_by(|b, a| (*b - *a).abs() <= SAME_FREQUENCY * a.abs());
    Ok(w)
}

/// python-control's range of decades: one beyond the smallest and the largest of `mags`,
/// rounded to whole decades; `(−1, 1)` without any.
fn decade_range(mags: &[f64]) -> (f64, f64) {
    if mags.is_empty() {
        return (-1.0, 1.0);
    }
    let min = mags.iter().copied().fold(f64::INFINITY, f64::min);
    let max = mags.iter().copied().fold(0.0, f64::max);
    (
        (min.log10() - 1.0).round_ties_even(),
        (max.log10() + 1.0).round_ties_even(),
    )
}

/// The grid of [`frequency_grid`] for poles and zeros `roots` and extra feature
/// frequencies `extra` (rad/s).
pub(crate) fn grid_from_features(roots: &[Complex64], extra: &[f64]) -> Vec<f64> {
    let mags: Vec<f64> = roots
        .iter()
        .map(|r| r.norm())
        .chain(extra.iter().copied())
        .filter(|m| m.is_finite() && *m > 0.0)
        .collect();
    let (lo, hi) = decade_range(&mags);
    fill_grid(lo, hi, roots)
}

/// 100 points a decade from `10^lo` to `10^hi` with the refinement around the lightly damped
/// `roots` inside that range, sorted, duplicates merged.
fn fill_grid(lo: f64, hi: f64, roots: &[Complex64]) -> Vec<f64> {
    let n = ((hi - lo) * POINTS_PER_DECADE).round() as usize + 1;
    let mut w = crate::analysis::log_points(lo, hi, n.max(2));
    for r in roots {
        w.extend(resonance_points(*r));
    }
    let (wlo, whi) = (10f64.powf(lo), 10f64.powf(hi));
    w.retain(|x| *x >= wlo && *x <= whi);
    w.sort_by(f64::total_cmp);
    w.dedup_by(|b, a| (*b - *a).abs() <= SAME_FREQUENCY * a.abs());
    w
}

/// The refinement points of a lightly damped pole or zero `r` (see [`frequency_grid`]);
/// none for a real root or a well-damped one, and one of each conjugate pair is enough.
pub(crate) fn resonance_points(r: Complex64) -> Vec<f64> {
    let wn = r.norm();
    if r.im <= 0.0 || !wn.is_finite() {
        return vec![];
    }
    let zeta = -r.re / wn;
    if zeta.abs() >= LIGHT_DAMPING {
        return vec![];
    }
    if zeta == 0.0 {
        let mut out = Vec::new();
        for k in 0..=11 {
            // 1e-6, 3.2e-6, 1e-5, …, 0.32 (half decades)
            let d = 10f64.powf(-6.0 + 0.5 * k as f64);
            out.push(wn * (1.0 - d));
            out.push(wn * (1.0 + d));
        }
        return out;
    }
    let z = zeta.abs();
    let mut out: Vec<f64> = (-32..=32)
        .map(|k| wn * (z * 0.25 * k as f64).exp())
        .collect();
    if z * z < 0.5 {
        out.push(wn * (1.0 - 2.0 * z * z).sqrt());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_grids_are_named() {
        assert!(matches!(check_grid(&[]), Err(Error::Empty { .. })));
        assert!(matches!(
            check_grid(&[1.0, f64::NAN]),
            Err(Error::NonFinite { index: 1, .. })
        ));
        let e = check_grid(&[-1.0, 1.0]).unwrap_err();
        assert!(e.to_string().contains("w[0] = -1"), "{e}");
        assert!(matches!(
            check_grid(&[1.0, 1.0]),
            Err(Error::Invalid { .. })
        ));
        assert!(check_grid(&[0.0, 1.0]).is_ok());
    }

    #[test]
    fn range_is_python_controls() {
        // poles at 1 and 200: decades -1 .. rint(log10(200) + 1) = 3
        let w = grid_from_features(
            &[Complex64::new(-1.0, 0.0), Complex64::new(-200.0, 0.0)],
            &[],
        );
        assert_eq!(w[0], 0.1);
        assert!((w.last().unwrap() - 1000.0).abs() < 1e-9);
        assert_eq!(w.len(), 401);
        assert_eq!(grid_from_features(&[], &[]).len(), 201);
    }
}
