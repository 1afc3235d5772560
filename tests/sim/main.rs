//! The RK4 integrator: the core against an independent RK4 and the exact solution, input
//! signals, reference data from scipy and python-control, batch runs (feature `rayon`) and
//! allocation counts.
//!
//! `common/alloc.rs` installs a counting global allocator for the whole binary; its counters are per
//! thread, so the other tests of this suite, running in parallel, do not disturb its counts.

/// The files of `tests/common/` this suite uses (each suite lists its own, so no helper is
/// dead code in it).
#[path = "../common"]
mod common {
    pub mod alloc;
    pub mod chain;
    pub mod lti;
    pub mod proptest_config;
}

mod alloc;
mod batch;
mod core;
mod display;
mod hostile;
mod hostile_props;
mod inputs;
mod lanes;
mod reference;
mod rounding;
