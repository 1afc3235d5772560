//! The truncated Maclaurin series of `e^{−Td s}` (4-222) and its reciprocal form (4-223), any
//! order.

use super::check_delay;
#[cfg(doc)]
use crate::error::Error;
use crate::error::Result;
use crate::tf::TransferFunction;

/// Checks a series order against [`MAX_SERIES_ORDER`](crate::limits::MAX_SERIES_ORDER).
fn check_order(order: usize) -> Result<()> {
    crate::error::check_limit(
        "order of the Maclaurin series",
        order as f64,
        crate::limits::MAX_SERIES_ORDER as f64,
    )
}

/// `c_k = (sign td)^k / k!` for `k = 0 … order`, highest power first.
fn series_coeffs(td: f64, order: usize, sign: f64) -> Vec<f64> {
    // c_k = (sign td)^k / k!, highest power first
    let mut c = vec![1.0; order + 1];
    for k in 1..=order {
        c[k] = c[k - 1] * sign * td / k as f64;
    }
    c.reverse();
    c
}

/// The Maclaurin polynomial `1 − Td s + Td² s²/2 − … + (−Td s)^order / order!` of
/// `e^{−Td s}`; order 2 is (4-222).
///
/// The result is an improper transfer function (denominator 1): a value you can evaluate and
/// compare, but it has no state-space realisation ([`TransferFunction::to_state_space`] returns
/// [`Error::Improper`] for `order ≥ 1`).
///
/// # Errors
/// [`Error::InvalidParameter`] for a negative or non-finite `td`; [`Error::TooLarge`] for an
/// order beyond [`MAX_SERIES_ORDER`](crate::limits::MAX_SERIES_ORDER) (refused before any
/// allocation); [`Error::NonFinite`] if a coefficient overflows.
///
/// ```
/// let p = dynsys::delay::maclaurin(2.0, 2)?;               // 1 − 2 s + 2 s²  (4-222)
/// assert_eq!(p.num().coeffs(), &[2.0, -2.0, 1.0]);
/// assert!(p.to_state_space().is_err());
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn maclaurin(td: f64, order: usize) -> Result<TransferFunction> {
    check_delay("delay Td", td)?;
    check_order(order)?;
    if td == 0.0 {
        return Ok(TransferFunction::gain(1.0));
    }
    TransferFunction::new(&series_coeffs(td, order, -1.0), &[1.0])
}

/// The reciprocal Maclaurin approximation `1 / (1 + Td s + Td² s²/2 + … + (Td s)^order /
/// order!)` of `e^{−Td s} = 1 / e^{Td s}`; order 2 is (4-223).
///
/// Strictly proper, but **stable only for `order ≤ 4`**: the partial sums of the exponential
/// series have roots in the right half-plane from degree 5 on. Prefer [`pade`](super::pade()).
///
/// # Errors
/// As [`maclaurin`].
///
/// ```
/// let p = dynsys::delay::maclaurin_reciprocal(2.0, 2)?;    // 1 / (1 + 2 s + 2 s²)  (4-223)
/// assert_eq!(p.den().coeffs(), &[2.0, 2.0, 1.0]);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn maclaurin_reciprocal(td: f64, order: usize) -> Result<TransferFunction> {
    check_delay("delay Td", td)?;
    check_order(order)?;
    if td == 0.0 {
        return Ok(TransferFunction::gain(1.0));
    }
    TransferFunction::new(&[1.0], &series_coeffs(td, order, 1.0))
}
