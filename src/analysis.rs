//! Characterisation of LTI models: natural frequency and damping of every pole (`damp`),
//! time constants of first-order factors and steady-state gains — each read in the model's time
//! domain (discrete poles through the `s`-plane pole `ln z / Ts` they sample, as python-control's
//! `damp`; the steady state at `z = 1`). Frequency-domain analysis (Bode data, margins, norms) is
//! in [`freq`](crate::freq).

use nalgebra::{DMatrix, FullPivLU};
use num_complex::Complex64;

use crate::error::{Error, Result};
use crate::linalg::condition::well_conditioned;
use crate::lti::TimeDomain;
use crate::poly::Poly;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// Natural frequency, damping ratio and time constant of one pole. For a discrete-time pole
/// `z` they are those of the continuous-time pole `s = ln z / Ts` that `z = e^{s Ts}` samples
/// (principal logarithm, as python-control's `damp`); `pole` is then `z`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
pub fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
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
    /// Steady-state gain matrix `−C A⁻¹ B + D` (p×m) — in discrete time `C (I − A)⁻¹ B + D`,
    /// the gain at `z = 1`.
    ///
    /// Where A (in discrete time `I − A`) is singular, each entry is the limit `s → 0+`
    /// (`z → 1+`) of its transfer function (as [`TransferFunction::dc_gain`]): ±∞ where an
    /// integrator reaches the output, finite where it does not (the dc motor's speed has a
    /// finite gain although its A is singular).
    ///
    /// # Errors
    /// As [`transfer_function`](Self::transfer_function), used for singular A.
    pub fn dc_gain(&self) -> Result<DMatrix<f64>> {
        let n = self.n_states();
        if n == 0 {
            return Ok(self.d().clone());
        }
        // G(0) = D − C A⁻¹ B; G(1) = D − C (A − I)⁻¹ B
        let shifted = match self.domain() {
            TimeDomain::Continuous => self.a().clone(),
            TimeDomain::Discrete { .. } => self.a() - DMatrix::<f64>::identity(n, n),
        };
        let lu = FullPivLU::new(shifted);
        if well_conditioned(&lu)
            && let Some(x) = lu.solve(self.b())
        {
            return Ok(self.d() - self.c() * x);
        }
        let mut g = DMatrix::zeros(self.n_outputs(), self.n_inputs());
        for i in 0..self.n_outputs() {
            for j in 0..self.n_inputs() {
                g[(i, j)] = self.transfer_function(i, j)?.dc_gain();
            }
        }
        Ok(g)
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
