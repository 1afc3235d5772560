//! Peak gain (the L∞ norm) and the H∞ norm with the frequency of the peak ([`peak_gain`],
//! [`hinf_norm`]).

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::FrequencyDomain;
use super::cayley;
use super::grid::{channel_roots, grid_from_features};
use super::model::Model;
use super::solve::{bracket_around, brent_max, brent_root};
use crate::error::{Error, Result};
use crate::linalg::eigen::eigenvalues;
use crate::ss::StateSpace;

/// Relative gap `2·10⁻¹²` of the level `(1 + gap) γ` above the lower bound `γ` at which the
/// Hamiltonian is tested (Bruinsma–Steinbuch's `2ε` with `ε = 10⁻¹²`): the norm found is within
/// that of the true peak before the polishing, far below the 1e-10 the tests ask.
const LEVEL_GAP: f64 = 2e-12;

/// An eigenvalue of the Hamiltonian is on the imaginary axis when its real part is below
/// `1e-8 ‖H‖`: rounding leaves imaginary eigenvalues off the axis by `O(ε ‖H‖)`, double ones
/// near a tangency by `O(√ε ‖H‖)` (1.5e-8); a level `2·10⁻¹²` above a peak splits the pair
/// there by `O(√(2·10⁻¹²)) ≈ 1.4e-6` of the curvature's scale, which is kept off the axis.
const IMAGINARY: f64 = 1e-8;

/// Iterations of the level-set loop at most (it converges quadratically, in 3–6 for the
/// systems of the tests).
const LEVEL_ITERATIONS: usize = 60;

/// A pole is on the imaginary axis (an infinite peak) when its real part is below `1e-12` of
/// its magnitude (as [`nyquist`](super::nyquist())).
const ON_AXIS: f64 = 1e-12;

/// Samples at most of a delay model's peak search (a delay `τ` sampled up to `ω` needs
/// `8 ω τ / π`).
const SAMPLED_MAX_POINTS: usize = 400_000;

/// The largest gain of a model over frequency and where it is reached.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Peak {
    /// `max_ω σ_max(G(jω))` (∞ for a pole on the axis or an improper model); in discrete time
    /// `max σ_max(G(e^{jωTs}))` over `0 ≤ ω ≤ π/Ts` (∞ for a pole on the unit circle).
    pub value: f64,
    /// The frequency of the peak (rad/s; `∞` when the supremum is the limit `ω → ∞`, in
    /// discrete time at most `π/Ts`; NaN when the value is infinite because the model is
    /// unstable).
    pub frequency: f64,
}

/// The peak gain `‖G‖∞ = max_ω σ_max(G(jω))` over `0 ≤ ω ≤ ∞` — the L∞ norm, finite for an
/// unstable model without poles on the imaginary axis (MATLAB `getPeakGain`, python-control
/// `linfnorm`).
///
/// For a rational model the level-set method of Bruinsma and Steinbuch (*A fast algorithm to
/// compute the H∞-norm of a transfer function matrix*, Systems & Control Letters 14, 1990): `γ`
/// is a singular value of `G(jω)` exactly when `jω` is an eigenvalue of the Hamiltonian
///
/// ```text
/// H(γ) = [ A + B R⁻¹ Dᵀ C          B R⁻¹ Bᵀ          ]     R = γ² I − Dᵀ D
///        [ −Cᵀ (I + D R⁻¹ Dᵀ) C    −(A + B R⁻¹ Dᵀ C)ᵀ ]
/// ```
///
/// so from a lower bound `γ` (the largest `σ_max` at `ω = 0`, `∞` and the pole magnitudes) the
/// imaginary eigenvalues of `H((1 + 2·10⁻¹²) γ)` cut the axis into intervals where `σ_max`
/// exceeds the level; the largest `σ_max` at their midpoints is the next bound, quadratically
/// convergent, until no imaginary eigenvalue is left. The peak is then polished as the root of
/// `dσ_max/dω = Re(uᴴ dG/dω v)`, `dG/dω = −j C (jωI − A)⁻² B` (Brent's method), so the norm is
/// `σ_max` at that frequency, to rounding, and the frequency to about `1e-12` relative.
///
/// A model with delays has no such Hamiltonian: its peak is the largest `σ_max` on the
/// automatic grid extended by a decade (two beyond the features and the delays' corner `1/T`),
/// spaced so that no step lets a delay turn the phase by more than 22.5°, refined by Brent's
/// search (frequency to `√ε`).
///
/// A discrete model's peak over `0 ≤ ω ≤ π/Ts` is the same iteration on the Cayley image of
/// its realisation, `A_c = (A + I)⁻¹(A − I)`, `B_c = √2 (A + I)⁻¹B`, `C_c = √2 C(A + I)⁻¹`,
/// `D_c = D − C(A + I)⁻¹B` (its response at `jν` is the discrete one at `ω = 2 atan(ν)/Ts`),
/// the value then taken on the model itself at `e^{jωTs}`; a pole at `z = −1` gives `∞` at
/// `π/Ts` (the map does not exist there), a pole on the unit circle `∞` at its frequency.
/// python-control: `linfnorm` (slycot `ab13dd`).
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::peak_gain;
/// // resonance: 1 / (s^2 + 2 zeta s + 1) peaks at sqrt(1 - 2 zeta^2) with 1 / (2 zeta sqrt(1 - zeta^2))
/// let z: f64 = 0.05;
/// let p = peak_gain(&TransferFunction::new(&[1.0], &[1.0, 2.0 * z, 1.0])?)?;
/// assert!((p.value - 1.0 / (2.0 * z * (1.0 - z * z).sqrt())).abs() < 1e-12);
/// assert!((p.frequency - (1.0 - 2.0 * z * z).sqrt()).abs() < 1e-12);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::NotConverged`] if an eigenvalue computation fails; [`Error::NonFinite`] for a
/// transfer function with non-finite coefficients; [`Error::Improper`] for an improper
/// discrete transfer function (not causal: no realisation).
pub fn peak_gain<M: FrequencyDomain + ?Sized>(sys: &M) -> Result<Peak> {
    let model = sys.freq_model()?;
    if let Some(ts) = model.domain().sample_time() {
        return discrete_peak(&model, ts);
    }
    match model.state_space() {
        Ok(Some(ss)) => level_set_peak(&ss),
        Ok(None) => sampled_peak(&model),
        Err(Error::Improper { .. }) => Ok(Peak {
            value: f64::INFINITY,
            frequency: f64::INFINITY,
        }),
        Err(e) => Err(e),
    }
}

/// The H∞ norm: the peak gain of a stable model, `∞` for an unstable one (frequency NaN). A
/// model with delays is stable here when its delay-free core is (delays in series keep the
/// poles; delays inside loops of the model are not examined).
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::hinf_norm;
/// let unstable = TransferFunction::new(&[1.0], &[1.0, -1.0])?;
/// assert_eq!(hinf_norm(&unstable)?.value, f64::INFINITY);
/// assert!((dynsys::freq::peak_gain(&unstable)?.value - 1.0).abs() < 1e-15); // L∞ = 1 at ω = 0
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// As [`peak_gain`].
pub fn hinf_norm<M: FrequencyDomain + ?Sized>(sys: &M) -> Result<Peak> {
    let model = sys.freq_model()?;
    if model.has_unstable_pole()? {
        return Ok(Peak {
            value: f64::INFINITY,
            frequency: f64::NAN,
        });
    }
    peak_gain(sys)
}

/// `σ_max(M)` of a complex matrix (`|m|` for 1×1).
fn sigma_max(m: &DMatrix<Complex64>) -> f64 {
    if m.len() == 1 {
        return m[(0, 0)].norm();
    }
    if m.is_empty() {
        return 0.0;
    }
    // nalgebra's SVD panics on a NaN ("Singular value was NaN"): an entry that overflowed at
    // a hostile model's frequency point is an infinite gain, a NaN an undefined one
    if m.iter().any(|z| z.re.is_nan() || z.im.is_nan()) {
        return f64::NAN;
    }
    if m.iter().any(|z| z.re.is_infinite() || z.im.is_infinite()) {
        return f64::INFINITY;
    }
    m.clone().singular_values().max()
}

/// `σ_max(G(jω))` and `dσ_max/dω` of a realisation (see [`peak_gain`]).
fn sigma_and_slope(ss: &StateSpace, w: f64) -> (f64, f64) {
    let n = ss.n_states();
    let s = Complex64::new(0.0, w);
    let to_c = |m: &DMatrix<f64>| m.map(|v| Complex64::new(v, 0.0));
    let mut si_a = -to_c(ss.a());
    for i in 0..n {
        si_a[(i, i)] += s;
    }
    let lu = si_a.lu();
    let Some(x) = lu.solve(&to_c(ss.b())) else {
        return (f64::INFINITY, f64::NAN);
    };
    let Some(y) = lu.solve(&x) else {
        return (f64::INFINITY, f64::NAN);
    };
    let c = to_c(ss.c());
    let g = &c * &x + to_c(ss.d());
    let dg = (&c * &y) * Complex64::new(0.0, -1.0);
    if g.len() == 1 {
        let v = g[(0, 0)];
        let slope = (v.conj() * dg[(0, 0)]).re / v.norm();
        return (v.norm(), slope);
    }
    let svd = g.svd(true, true);
    let k = svd.singular_values.imax();
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return (svd.singular_values[k], f64::NAN);
    };
    let uk = u.column(k);
    let vk = vt.row(k).adjoint();
    let slope = (uk.adjoint() * dg * vk)[(0, 0)].re;
    (svd.singular_values[k], slope)
}

/// The Hamiltonian `H(γ)` of [`peak_gain`]; `None` when `γ² I − DᵀD` is singular.
fn hamiltonian(ss: &StateSpace, gamma: f64) -> Option<DMatrix<f64>> {
    let (a, b, c, d) = (ss.a(), ss.b(), ss.c(), ss.d());
    let n = a.nrows();
    let m = b.ncols();
    let p = c.nrows();
    let r = DMatrix::<f64>::identity(m, m) * (gamma * gamma) - d.transpose() * d;
    let ri = r.try_inverse()?;
    let a1 = a + b * &ri * d.transpose() * c;
    let h12 = b * &ri * b.transpose();
    let h21 = -(c.transpose() * (DMatrix::<f64>::identity(p, p) + d * &ri * d.transpose()) * c);
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(&a1);
    h.view_mut((0, n), (n, n)).copy_from(&h12);
    h.view_mut((n, 0), (n, n)).copy_from(&h21);
    h.view_mut((n, n), (n, n)).copy_from(&(-a1.transpose()));
    Some(h)
}

/// Bruinsma–Steinbuch on a realisation (see [`peak_gain`]).
fn level_set_peak(ss: &StateSpace) -> Result<Peak> {
    let n = ss.n_states();
    let sigma = |w: f64| sigma_max(&ss.eval(Complex64::new(0.0, w)));
    let at_infinity = sigma_max(&ss.d().map(|v| Complex64::new(v, 0.0)));
    if n == 0 {
        return Ok(Peak {
            value: at_infinity,
            frequency: 0.0,
        });
    }
    let poles = ss.poles()?;
    if let Some(p) = poles.iter().find(|p| p.re.abs() <= ON_AXIS * p.norm()) {
        return Ok(Peak {
            value: f64::INFINITY,
            frequency: p.im.abs(),
        });
    }
    // the lower bound: ω = ∞, 0 and the pole magnitudes
    let mut best = (at_infinity, f64::INFINITY);
    let consider = |w: f64, best: &mut (f64, f64)| {
        let v = sigma(w);
        if v.is_finite() && v > best.0 {
            *best = (v, w);
        }
    };
    consider(0.0, &mut best);
    for p in &poles {
        consider(p.norm(), &mut best);
        consider(p.im.abs(), &mut best);
    }
    for _ in 0..LEVEL_ITERATIONS {
        let gamma = (1.0 + LEVEL_GAP) * best.0;
        if gamma == 0.0 {
            break;
        }
        let Some(h) = hamiltonian(ss, gamma) else {
            break;
        };
        let hnorm = h.norm();
        let mut ws: Vec<f64> = eigenvalues(&h)?
            .iter()
            .filter(|l| l.re.abs() <= IMAGINARY * hnorm && l.im >= 0.0)
            .map(|l| l.im)
            .collect();
        if ws.is_empty() {
            break;
        }
        ws.sort_by(f64::total_cmp);
        let before = best.0;
        if ws.len() == 1 {
            consider(ws[0], &mut best);
        }
        for pair in ws.windows(2) {
            consider(0.5 * (pair[0] + pair[1]), &mut best);
        }
        if best.0 <= before {
            break;
        }
    }
    // polish: the root of dσ/dω next to the best frequency
    let (value, w) = best;
    if w.is_finite() && w > 0.0 {
        let slope = |x: f64| sigma_and_slope(ss, x).1;
        if let Some((a, b, fa, fb)) = bracket_around(&slope, w, 0.0, f64::MAX) {
            let wp = brent_root(slope, a, b, fa, fb);
            let vp = sigma(wp);
            if vp >= value * (1.0 - LEVEL_GAP) {
                return Ok(Peak {
                    value: vp.max(value),
                    frequency: if vp >= value { wp } else { w },
                });
            }
        }
    }
    Ok(Peak {
        value,
        frequency: w,
    })
}

/// The peak of a discrete model: Bruinsma–Steinbuch on the Cayley image of its realisation
/// (see [`peak_gain`]), the value then evaluated on the model itself at `z = e^{jωTs}`.
fn discrete_peak(model: &Model, ts: f64) -> Result<Peak> {
    let nyquist = std::f64::consts::PI / ts;
    let Some(ss) = model.state_space()? else {
        return Err(Error::Invalid {
            what: "peak gain: a discrete model must be rational".into(),
        });
    };
    if cayley::realisation_pole_at_minus_one(ss.a()) {
        // infinite gain at the Nyquist frequency, where the map has no realisation
        return Ok(Peak {
            value: f64::INFINITY,
            frequency: nyquist,
        });
    }
    let p = level_set_peak(&cayley::map_ss(&ss)?)?;
    let w = cayley::to_frequency(p.frequency, ts);
    if !p.value.is_finite() {
        return Ok(Peak {
            value: p.value,
            frequency: w,
        });
    }
    Ok(Peak {
        value: sigma_max(&model.response(w)),
        frequency: w,
    })
}

/// The peak of a delay model, sampled and refined (see [`peak_gain`]).
fn sampled_peak(model: &Model) -> Result<Peak> {
    let mut roots = Vec::new();
    for o in 0..model.n_outputs() {
        for i in 0..model.n_inputs() {
            roots.extend(channel_roots(model.channel(o, i)?.delay_free())?);
        }
    }
    let t = model.total_delay();
    let extra = if t > 0.0 { vec![1.0 / t] } else { vec![] };
    let grid = grid_from_features(&roots, &extra);
    let top = grid.last().copied().unwrap_or(10.0) * 10.0;
    // the grid and one more decade (two beyond the features and the delays' corner 1/T), no
    // step turning a delay by over 22.5°
    let mut w = vec![0.0];
    let mut base = grid.clone();
    base.extend(crate::analysis::log_points(
        grid.last().copied().unwrap_or(10.0).log10(),
        top.log10(),
        101,
    ));
    base.sort_by(f64::total_cmp);
    let max_step = if t > 0.0 {
        std::f64::consts::PI / 8.0 / t
    } else {
        f64::INFINITY
    };
    let needed: f64 = (top / max_step).ceil() + base.len() as f64;
    if needed > SAMPLED_MAX_POINTS as f64 {
        return Err(Error::TooComplex {
            what: format!("samples of a delay model's gain up to ω = {top} rad/s (Στ = {t} s)"),
            limit: SAMPLED_MAX_POINTS,
        });
    }
    for &b in &base {
        let a = *w.last().unwrap_or(&0.0);
        let k = ((b - a) / max_step).ceil().max(1.0) as usize;
        for j in 1..=k {
            w.push(a + (b - a) * j as f64 / k as f64);
        }
    }
    let sigma = |x: f64| sigma_max(&model.eval(Complex64::new(0.0, x)));
    let vals: Vec<f64> = w.iter().map(|&x| sigma(x)).collect();
    let (k, &v) = vals
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
        .ok_or_else(|| Error::Invalid {
            what: "peak gain: the response is not finite anywhere on the grid".into(),
        })?;
    let lo = w[k.saturating_sub(1)];
    let hi = w[(k + 1).min(w.len() - 1)];
    let (wp, vp) = brent_max(sigma, lo, hi);
    Ok(if vp >= v {
        Peak {
            value: vp,
            frequency: wp,
        }
    } else {
        Peak {
            value: v,
            frequency: w[k],
        }
    })
}
