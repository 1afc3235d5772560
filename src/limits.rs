//! The documented limits on the work a call may do: every size a caller can ask for (the
//! steps of a run, the values it stores, the points of a frequency grid, the order of a series)
//! is checked against one of these before any work starts, and refused with
//! [`Error::TooLarge`] beyond it — instead of allocating petabytes (an abort) or running for
//! days.
//!
//! | limit | value | what it bounds |
//! |---|---|---|
//! | [`MAX_STEPS`] | 10⁹ | steps of one simulation run ([`Rk4::run`](crate::sim::Rk4::run) and its conveniences, nonlinear, delayed and trajectory runs) — seconds to minutes of work |
//! | [`MAX_STORED_VALUES`] | 2²⁸ ≈ 2.7·10⁸ | f64 values one call stores: a run's recorded samples `(1 + n + p)` per sample, a delayed run's history, a trajectory linearisation's matrices, a matrix built from a size — 2 GiB |
//! | [`MAX_POINTS`] | 2²⁴ ≈ 1.7·10⁷ | points of a grid asked for by count ([`logspace`](crate::analysis::logspace)) |
//! | [`MAX_SERIES_ORDER`] | 10⁴ | order of a truncated series ([`maclaurin`](crate::delay::maclaurin())); beyond a few hundred its coefficients leave f64's range anyway |
//! | [`MAX_INNER_STEPS`] | 10⁸ | steps of the inner grid of a delayed run (the method of steps keeps the whole history) |
//!
//! Others live with what they bound: the Padé degree (2²⁰, [`pade`](crate::delay::pade())),
//! and the enumerations of Mason's gain formula ([`sfg`](crate::sfg#limits)).
//!
//! Storage is checked against what the call would allocate; should the machine have less
//! memory than the limit allows, the allocation is tried first (`try_reserve`) and its failure
//! is an error too, not an abort.

#[cfg(doc)]
use crate::error::Error;
use crate::error::{Result, check_limit};

/// Steps of one simulation run, at most.
pub const MAX_STEPS: usize = 1_000_000_000;

/// f64 values one call may store, at most (2 GiB).
pub const MAX_STORED_VALUES: usize = 1 << 28;

/// Points of a grid asked for by count, at most.
pub const MAX_POINTS: usize = 1 << 24;

/// Steps of the inner grid of a delayed run, at most.
pub const MAX_INNER_STEPS: usize = 100_000_000;

/// Order of a truncated series, at most.
pub const MAX_SERIES_ORDER: usize = 10_000;

/// Checks that storing `count` values (a product of sizes, computed without overflow by the
/// caller as an f64) is within [`MAX_STORED_VALUES`].
///
/// # Errors
/// [`Error::TooLarge`] naming `what`.
pub(crate) fn check_storage(what: impl std::fmt::Display, count: f64) -> Result<()> {
    check_limit(what, count, MAX_STORED_VALUES as f64)
}

/// A vector of `len` copies of `value`, its allocation tried first: [`Error::TooLarge`] if the
/// machine cannot provide it (instead of an abort).
///
/// # Errors
/// [`Error::TooLarge`] naming `what` when the allocation fails.
pub(crate) fn try_vec<T: Clone>(what: &str, len: usize, value: T) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| crate::error::Error::TooLarge {
            what: format!("{what} (the allocation failed: not enough memory)"),
            requested: len as f64,
            limit: MAX_STORED_VALUES as f64,
        })?;
    v.resize(len, value);
    Ok(v)
}
