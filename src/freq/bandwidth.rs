//! Bandwidth: the first frequency where the gain falls a given number of dB below its DC value.

use super::FrequencyDomain;
use super::crossings::{Scan, level_crossings};
use crate::error::{Error, Result};

/// The bandwidth: the first frequency where `|G(jω)|` falls below the DC gain by 3 dB
/// (`|G(0)| · 10^{−3/20}`, python-control's and MATLAB's `bandwidth(sys)`); `∞` if it never
/// does (in discrete time: below `|G(1)|`, on `0 < ω ≤ π/Ts`). Found by root finding from a scan of the response and, for a rational model, from the
/// real roots of `|N(jω)|² − ℓ²|D(jω)|²` (ℓ the level), each polished by Brent's method, so a
/// crossing between grid points is not missed.
///
/// ```
/// use dynsys::prelude::*;
/// // first-order lag a / (s + a): |G| = 10^(-3/20) at a sqrt(10^(3/10) - 1)
/// let g = TransferFunction::new(&[5.0], &[1.0, 5.0])?;
/// let want = 5.0 * (10f64.powf(0.3) - 1.0).sqrt();
/// assert!((dynsys::freq::bandwidth(&g)? - want).abs() < 1e-13 * want);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// As [`bandwidth_with_drop`].
pub fn bandwidth<M: FrequencyDomain + ?Sized>(sys: &M) -> Result<f64> {
    bandwidth_with_drop(sys, -3.0)
}

/// The first frequency where `|G(jω)|` falls `|db_drop|` dB below the DC gain
/// (python-control's `bandwidth(sys, dbdrop)`); `∞` if it never does.
///
/// # Errors
/// [`Error::InvalidParameter`] unless `db_drop` is finite and negative;
/// [`Error::DimensionMismatch`] for a model that is not SISO; [`Error::Invalid`] when the DC
/// gain is zero or infinite (an integrator or a differentiator has no bandwidth); as the poles
/// and zeros of the model.
pub fn bandwidth_with_drop<M: FrequencyDomain + ?Sized>(sys: &M, db_drop: f64) -> Result<f64> {
    if !(db_drop.is_finite() && db_drop < 0.0) {
        return Err(Error::InvalidParameter {
            name: "db_drop".into(),
            value: db_drop,
            reason: "must be finite and negative (dB below the DC gain)".into(),
        });
    }
    let ch = sys.freq_model()?.siso("bandwidth")?;
    let dc = ch.delay_free().dc_gain().abs();
    if !(dc.is_finite() && dc > 0.0) {
        return Err(Error::Invalid {
            what: format!("bandwidth needs a finite, non-zero DC gain; |G(0)| = {dc}"),
        });
    }
    let level = dc * 10f64.powf(db_drop / 20.0);
    let scan = Scan::of(&ch, level)?;
    Ok(level_crossings(&ch, &scan, level)
        .first()
        .map_or(f64::INFINITY, |x| ch.frequency(*x)))
}
