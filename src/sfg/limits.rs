//! The documented limits of the enumerations of Mason's formula, beyond which they stop with
//! [`Error::TooComplex`] instead of running for hours.

use crate::error::Error;

/// Largest number of loops enumerated before [`Error::TooComplex`].
pub const MAX_LOOPS: usize = 10_000;
/// Largest number of forward paths enumerated before [`Error::TooComplex`].
pub const MAX_FORWARD_PATHS: usize = 10_000;
/// Largest number of sets of mutually non-touching loops (of any size, singles included)
/// before [`Error::TooComplex`].
pub const MAX_LOOP_SETS: usize = 100_000;
/// Largest number of depth-first-search steps (branches tried, or loops tried against a set of
/// non-touching loops) of one enumeration before [`Error::TooComplex`].
pub const MAX_SEARCH_STEPS: usize = 10_000_000;
/// Largest number of entries stored for the sets of non-touching loops (every set's loop
/// indices and the words of its node set, summed) before [`Error::TooComplex`]: 8 MB. 2 000
/// disjoint self-loops used 1.5 GB before the count of sets stopped them.
pub const MAX_LOOP_SET_ENTRIES: usize = 1_000_000;
/// Largest number of coefficient multiply-adds of the polynomial arithmetic of one gain
/// (`Δ`, the cofactors and `Σ P_k Δ_k`, estimated before it starts) before
/// [`Error::TooComplex`]: a fraction of a second. 16 disjoint loops of dynamic branches took
/// 2.6–16 s.
pub const MAX_GAIN_WORK: usize = 10_000_000;

pub(super) fn too_complex(what: &str, limit: usize) -> Error {
    Error::TooComplex {
        what: what.to_string(),
        limit,
    }
}
