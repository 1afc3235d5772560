//! Characterisation of LTI models: natural frequency and damping of every pole (`damp`),
//! time constants of first-order factors and steady-state gains — each read in the model's time
//! domain (discrete poles through the `s`-plane pole `ln z / Ts` they sample, as python-control's
//! `damp`; the steady state at `z = 1`). Frequency-domain analysis (Bode data, margins, norms) is
//! in [`freq`](crate::freq).

use nalgebra::{DMatrix, FullPivLU};
use num_complex::Complex64;

use crate::error::{Error, Result, check_finite_matrix};
use crate::linalg::balance::balanced_similarity;
use crate::linalg::deflate::zero_part;
use crate::linalg::tolerance::rounding_bound;
use crate::lti::TimeDomain;
use crate::poly::Poly;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// Natural frequency, damping ratio and time constant of one pole. For a discrete-time pole
/// `z` they are those of the continuous-time pole `s = ln z / Ts` that `z = e^{s Ts}` samples
/// (principal logarithm, as python-control's `damp`); `pole` is then `z`.
///
/// Deserialisation (feature `serde`) reads the pole (finite) and recomputes the rest as
/// [`damp`] does, so the undefined and infinite values (ζ of a pole at 0, τ of a pole on the
/// imaginary axis — `null` in JSON) come back as they were.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawPoleInfo"))]
pub struct PoleInfo {
    /// The pole.
    pub pole: Complex64,
    /// Natural frequency `ω_n = |p|` (rad/s).
    pub wn: f64,
    /// Damping ratio `ζ = −Re p / |p|`; 1 for a stable real pole, negative for unstable
    /// poles, NaN for a pole at the origin (undefined there, as in python-control).
    pub zeta: f64,
    /// Time constant `τ = −1 / Re p` of a pole (the envelope's for a complex pair); infinite
    /// for poles on the imaginary axis, negative for unstable poles.
    pub time_constant: f64,
}

/// A [`PoleInfo`] as serialised: only the pole is read.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawPoleInfo {
    pole: Complex64,
}

#[cfg(feature = "serde")]
impl TryFrom<RawPoleInfo> for PoleInfo {
    type Error = Error;
    fn try_from(r: RawPoleInfo) -> Result<PoleInfo> {
        crate::error::check_finite("pole", &[r.pole.re, r.pole.im])?;
        Ok(damp(&[r.pole])[0])
    }
}

/// `ω_n`, `ζ` and `τ` of every pole, in the order given.
///
/// For a pole pair of `s² + 2ζω_n s + ω_n²` this returns that `ω_n` and `ζ` for both poles.
///
/// ```
/// use dynsys::analysis::damp;
/// use dynsys::Poly;
/// // fin servo closed loop, La neglected, K = 100: s^2 + 361.2 s + 4500 K (4-S-5)
/// let poles = Poly::new(&[1.0, 361.2, 450_000.0])?.roots()?;
/// let info = damp(&poles);
/// assert!((info[0].wn - 450_000f64.sqrt()).abs() < 1e-9);       // (4-S-3)
/// assert!((info[0].zeta - 2.692 / 100f64.sqrt()).abs() < 1e-4);  // (4-S-4)
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn damp(poles: &[Complex64]) -> Vec<PoleInfo> {
    poles
        .iter()
        .map(|&p| {
            let wn = p.norm();
            let zeta = if wn == 0.0 { f64::NAN } else { -p.re / wn };
            PoleInfo {
                pole: p,
                wn,
                zeta,
                time_constant: -1.0 / p.re,
            }
        })
        .collect()
}

/// `ω_n`, `ζ` and `τ` of every discrete-time pole `z` with sample time `ts`, through
/// `s = ln z / Ts` (python-control's `damp` for discrete systems); `pole` keeps `z`.
///
/// A pole at `z = 0` (a pure delay, infinitely fast) gives `ω_n = ∞`, `ζ` NaN and `τ = 0`; a
/// pole at `z = 1` (an integrator) `ω_n = 0` and `ζ` NaN; a negative real pole the Nyquist
/// frequency `π / Ts` as its imaginary part.
///
/// ```
/// use dynsys::analysis::damp_discrete;
/// use dynsys::prelude::*;
/// // the pair s = −1 ± 2j (ζ = 1/√5, ω_n = √5) sampled at Ts = 0.1 s: z = e^{s Ts}
/// let ts = 0.1;
/// let z = (Complex64::new(-1.0, 2.0) * ts).exp();
/// let info = damp_discrete(&[z, z.conj()], ts);
/// assert!((info[0].wn - 5f64.sqrt()).abs() < 1e-14);
/// assert!((info[1].zeta - 1.0 / 5f64.sqrt()).abs() < 1e-14);
/// assert!((info[0].time_constant - 1.0).abs() < 1e-14);
/// ```
pub fn damp_discrete(poles: &[Complex64], ts: f64) -> Vec<PoleInfo> {
    poles
        .iter()
        .map(|&z| {
            let s = z.ln() / ts;
            PoleInfo {
                pole: z,
                ..damp(&[s])[0]
            }
        })
        .collect()
}

/// [`damp`] or [`damp_discrete`], as the domain says.
fn damp_in(poles: &[Complex64], domain: TimeDomain) -> Vec<PoleInfo> {
    match domain {
        TimeDomain::Continuous => damp(poles),
        TimeDomain::Discrete { ts } => damp_discrete(poles, ts),
    }
}

/// [`time_constants`] of the poles in `domain`: in discrete time those of the real poles
/// `0 < z`, `z ≠ 1` (`τ = −Ts / ln z`), the poles `ln z / Ts` they sample.
fn time_constants_in(poles: &[Complex64], domain: TimeDomain) -> Vec<f64> {
    match domain {
        TimeDomain::Continuous => time_constants(poles),
        TimeDomain::Discrete { ts } => {
            let s: Vec<Complex64> = poles
                .iter()
                .filter(|z| z.im == 0.0 && z.re > 0.0)
                .map(|z| Complex64::new(z.re.ln() / ts, 0.0))
                .collect();
            time_constants(&s)
        }
    }
}

/// `ω_n` and `ζ` of the quadratic `a s² + b s + c = a (s² + 2ζω_n s + ω_n²)`, whatever its
/// roots: for an overdamped pair (ζ > 1) this is the pair's `ω_n = sqrt(p1 p2)` and
/// `ζ = −(p1 + p2) / (2 ω_n)`, which [`damp`] (one real pole at a time) does not show.
///
/// # Errors
/// [`Error::Invalid`] unless `p` has degree 2 with `c / a > 0` (ω_n real and non-zero) and
/// ω_n and ζ are finite (no overflow).
///
/// ```
/// use dynsys::{analysis::second_order, Poly};
/// // fin servo closed loop, K = 1 (4-S-5): w_n = sqrt(4500 K), zeta = 2.692 / sqrt(K)
/// let (wn, zeta) = second_order(&Poly::new(&[1.0, 361.2, 4500.0])?)?;
/// assert!((wn - 4500f64.sqrt()).abs() < 1e-12);
/// assert!((zeta - 2.692).abs() < 1e-3);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn second_order(p: &Poly) -> Result<(f64, f64)> {
    let c = p.coeffs();
    if p.degree() != 2
        || !p.is_finite()
        || (c[2] / c[0]).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
    {
        return Err(Error::Invalid {
            what: format!("second_order needs a quadratic with c / a > 0, got {p}"),
        });
    }
    let wn = (c[2] / c[0]).sqrt();
    let zeta = c[1] / c[0] / (2.0 * wn);
    if !(wn.is_finite() && zeta.is_finite()) {
        return Err(Error::Invalid {
            what: format!("second_order: w_n or zeta of {p} overflows f64"),
        });
    }
    Ok((wn, zeta))
}

/// Time constants `τ = −1/p` of the real, non-zero poles, largest first. Negative values
/// belong to unstable poles; integrators (poles at 0) have none.
pub fn time_constants(poles: &[Complex64]) -> Vec<f64> {
    let mut t: Vec<f64> = poles
        .iter()
        .filter(|p| p.im == 0.0 && p.re != 0.0)
        .map(|p| -1.0 / p.re)
        .collect();
    t.sort_by(|a, b| b.total_cmp(a));
    t
}

/// `n` frequencies spaced evenly in log10 from `10^lo` to `10^hi` (inclusive).
///
/// # Errors
/// [`Error::TooLarge`] for more than [`MAX_POINTS`](crate::limits::MAX_POINTS) points (refused
/// before any allocation: `logspace(0, 1, usize::MAX)` overflowed); [`Error::InvalidParameter`]
/// when `lo` or `hi` is not finite or `10^lo`, `10^hi` leave the range of f64 (0 or ∞).
///
/// ```
/// let w = dynsys::analysis::logspace(-1.0, 2.0, 4)?;
/// assert_eq!(w, vec![0.1, 1.0, 10.0, 100.0]);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn logspace(lo: f64, hi: f64, n: usize) -> Result<Vec<f64>> {
    crate::error::check_limit(
        "points of logspace",
        n as f64,
        crate::limits::MAX_POINTS as f64,
    )?;
    for (name, v) in [
        ("logspace lower exponent lo", lo),
        ("logspace upper exponent hi", hi),
    ] {
        let p = 10f64.powf(v);
        if !(p.is_finite() && p > 0.0) {
            return Err(Error::InvalidParameter {
                name: name.into(),
                value: v,
                reason: "10^value must be a positive finite f64 (|value| below about 307)".into(),
            });
        }
    }
    Ok(log_points(lo, hi, n))
}

/// [`logspace`] unchecked, for the crate's own grids (sizes and exponents it bounds itself).
pub(crate) fn log_points(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![10f64.powf(lo)],
        _ => (0..n)
            .map(|k| 10f64.powf(lo + (hi - lo) * k as f64 / (n - 1) as f64))
            .collect(),
    }
}

impl TransferFunction {
    /// `ω_n`, `ζ`, `τ` of every pole ([`damp`]; in discrete time [`damp_discrete`]).
    ///
    /// # Errors
    /// As [`TransferFunction::poles`].
    pub fn damp(&self) -> Result<Vec<PoleInfo>> {
        Ok(damp_in(&self.poles()?, self.domain()))
    }

    /// Time constants of the real non-zero poles ([`time_constants`]; in discrete time those
    /// of the real poles `0 < z ≠ 1`, `−Ts / ln z`).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // fin servo armature with current feedback: 1 / (La s + Ra + K1 K2), tau_a (4-307)
    /// let arm = TransferFunction::new(&[1.0], &[0.003, 5.0 + 10.0 * 0.5])?;
    /// assert!((arm.time_constants()?[0] - 0.0003).abs() < 1e-15);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`TransferFunction::poles`].
    pub fn time_constants(&self) -> Result<Vec<f64>> {
        Ok(time_constants_in(&self.poles()?, self.domain()))
    }

    /// True if every pole has a negative real part (continuous time) or lies strictly inside
    /// the unit circle (discrete time).
    ///
    /// # Errors
    /// As [`TransferFunction::poles`].
    pub fn is_stable(&self) -> Result<bool> {
        let poles = self.poles()?;
        Ok(match self.domain() {
            TimeDomain::Continuous => poles.iter().all(|p| p.re < 0.0),
            TimeDomain::Discrete { .. } => poles.iter().all(|p| p.norm() < 1.0),
        })
    }
}

impl StateSpace {
    /// Steady-state gain matrix `−C A⁻¹ B + D` (p×m), each entry the limit `s → 0+` of its
    /// transfer function — in discrete time `C (I − A)⁻¹ B + D`, the gain at `z = 1`, each
    /// entry the limit `z → 1+` (computed as below on `A − I`, whose poles at the origin are
    /// those of A at 1).
    ///
    /// Without a pole at the origin, `A X = B` is solved on the balanced realisation (full
    /// pivoting). With `k` poles at the origin ([`poles`](StateSpace::poles) exactly 0), the
    /// result is computed **structurally**: the eigenvalue-0 part is split off by orthogonal
    /// similarities and a decoupling Sylvester equation, `G(s) = Ĉ1 (sI − N)⁻¹ B̂1 +
    /// Ĉ2 (sI − M)⁻¹ B̂2 + D` with `N` nilpotent and `M` invertible. The first term is purely
    /// polar, `Σ_l Ĉ1 N^l B̂1 / s^{l+1}`: an entry is ±∞ (the sign of its limit from
    /// `s → 0+`, as [`TransferFunction::dc_gain`]) where one of its polar coefficients is
    /// above its rounding-error bound, and `D − Ĉ2 M⁻¹ B̂2` elsewhere. So an integrator that an
    /// entry cannot see — uncontrollable from its input or unobservable from its output —
    /// gives that entry its finite gain, without the rounded numerator of its transfer
    /// function having to keep an exact zero at the origin (python-control's
    /// `test_dc_gain_integrator` system: entry (0, 3) is `2 s / (s − 2)³`, gain 0).
    ///
    /// # Errors
    /// As [`poles`](StateSpace::poles); [`Error::Singular`] if the part without the poles at
    /// the origin is singular to working precision after all; [`Error::NonFiniteEntry`] if a
    /// finite gain overflows f64.
    pub fn dc_gain(&self) -> Result<DMatrix<f64>> {
        let n = self.n_states();
        if n == 0 {
            return Ok(self.d().clone());
        }
        match self.domain() {
            TimeDomain::Continuous => structural_dc_gain(self.a(), self.b(), self.c(), self.d()),
            // G(1) = D + C (I − A)⁻¹ B = D − C (A − I)⁻¹ B, and z → 1+ is s = z − 1 → 0+
            TimeDomain::Discrete { .. } => structural_dc_gain(
                &(self.a() - DMatrix::<f64>::identity(n, n)),
                self.b(),
                self.c(),
                self.d(),
            ),
        }
    }
    /// `ω_n`, `ζ`, `τ` of every pole ([`damp`]; in discrete time [`damp_discrete`]).
    ///
    /// # Errors
    /// As [`StateSpace::poles`].
    pub fn damp(&self) -> Result<Vec<PoleInfo>> {
        Ok(damp_in(&self.poles()?, self.domain()))
    }

    /// Time constants of the real non-zero poles ([`time_constants`]; in discrete time those
    /// of the real poles `0 < z ≠ 1`, `−Ts / ln z`).
    ///
    /// # Errors
    /// As [`StateSpace::poles`].
    pub fn time_constants(&self) -> Result<Vec<f64>> {
        Ok(time_constants_in(&self.poles()?, self.domain()))
    }
}

/// `−C A⁻¹ B + D`, each entry the limit `s → 0+` (see [`StateSpace::dc_gain`]); `n ≥ 1`.
fn structural_dc_gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    let k = crate::linalg::eigen::eigenvalues(a)?
        .iter()
        .filter(|p| p.re == 0.0 && p.im == 0.0)
        .count();
    if k == 0 {
        // on the balanced realisation: (T⁻¹ A T)(T⁻¹ X) = T⁻¹ B, C X = (C T)(T⁻¹ X)
        let (a, t) = balanced_similarity(a);
        let mut b = b.clone();
        let mut c = c.clone();
        for i in 0..n {
            b.row_mut(i).unscale_mut(t[i]);
            c.column_mut(i).scale_mut(t[i]);
        }
        let lu = FullPivLU::new(a);
        if let Some(x) = lu.solve(&b) {
            let g = d - c * x;
            check_finite_matrix("dc gain (it overflows f64)", &g)?;
            return Ok(g);
        }
        return Err(Error::Singular {
            what: "A in the dc gain −C A⁻¹ B + D (no pole at the origin, yet A is \
                   singular to working precision)"
                .into(),
        });
    }
    let zp = zero_part(a, k).ok_or_else(|| Error::Singular {
        what: format!("the part of A without its {k} poles at the origin, in the dc gain"),
    })?;
    let (q1, q2) = (zp.q.columns(0, k), zp.q.columns(k, n - k));
    let (b1, b2) = (q1.transpose() * b, q2.transpose() * b);
    let c1 = c * q1;
    let c2 = c * q2 + &c1 * &zp.y;
    let bh1 = &b1 - &zp.y * &b2;
    let finite = d - &c2 * &zp.m_inv * &b2;
    // magnitudes for the rounding bounds of the polar coefficients Ĉ1 N^l B̂1
    let (abs_c1, abs_n) = ((c.abs()) * q1.abs(), zp.n.abs());
    let abs_b1 = q1.abs().transpose() * b.abs() + zp.y.abs() * (q2.abs().transpose() * b.abs());
    check_finite_matrix("dc gain (it overflows f64)", &finite)?;
    let mut g = finite;
    let (mut coef, mut mag) = (c1.clone() * &bh1, abs_c1.clone() * &abs_b1);
    let mut nl = DMatrix::<f64>::identity(k, k);
    let mut nl_abs = DMatrix::<f64>::identity(k, k);
    let mut polar: Vec<(DMatrix<f64>, DMatrix<f64>)> = Vec::with_capacity(k);
    for l in 0..k {
        if l > 0 {
            nl = &nl * &zp.n;
            nl_abs = &nl_abs * &abs_n;
            coef = &c1 * &nl * &bh1;
            mag = &abs_c1 * &nl_abs * &abs_b1;
        }
        polar.push((coef.clone(), mag.clone()));
    }
    for i in 0..c.nrows() {
        for j in 0..b.ncols() {
            // the highest power of 1/s with a coefficient above its rounding bound
            let lead = polar
                .iter()
                .rev()
                .find(|(c, m)| c[(i, j)].abs() > rounding_bound(2 * n + 2, m[(i, j)]));
            if let Some((c, _)) = lead {
                g[(i, j)] = f64::INFINITY.copysign(c[(i, j)]);
            }
        }
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damp_of_real_and_origin_poles() {
        let d = damp(&[Complex64::new(-2.0, 0.0), Complex64::new(0.0, 0.0)]);
        assert_eq!(d[0].wn, 2.0);
        assert_eq!(d[0].zeta, 1.0);
        assert_eq!(d[0].time_constant, 0.5);
        assert!(d[1].zeta.is_nan());
        assert_eq!(
            time_constants(&[Complex64::new(0.0, 0.0)]),
            Vec::<f64>::new()
        );
    }
}
