//! Sampled time: c2d and d2c against python-control / scipy reference data and exact
//! references, discrete analysis, the time domain of models and its errors, discrete
//! simulation and the exact zero- and first-order-hold steppers, allocation counts.
//!
//! `common/alloc.rs` installs a counting global allocator for the whole binary; its counters are per
//! thread, so the other tests of this suite, running in parallel, do not disturb its counts.

/// The files of `tests/common/` this suite uses (each suite lists its own, so no helper is
/// dead code in it).
#[path = "../common"]
mod common {
    pub mod alloc;
    pub mod chain;
    pub mod proptest_config;
}

mod alloc;
mod analysis;
mod data;
mod domain;
mod reference;
mod roundtrip;
mod sim;
