//! Control design and analysis: structure (Lyapunov and Riccati equations, Gramians, minimal
//! realisations, zeros, balanced truncation) and state feedback (pole placement, LQR, Kalman
//! gains, closed loops), against reference data from python-control + slycot, closed forms
//! and independent algorithms. Files are prefixed by topic (`structure_`, `design_`).
//!
//! `design_feedback.rs` installs this binary's one `#[global_allocator]` (a per-thread
//! counting wrapper of the system allocator) for its allocation test.

/// The files of `tests/common/` this suite uses (each suite lists its own, so no helper is
/// dead code in it).
#[path = "../common"]
mod common {
    pub mod json;
    pub mod proptest_config;
}

mod design_feedback;
mod design_lqr;
mod design_place;
mod structure_balanced;
mod structure_controllability;
mod structure_lyapunov;
mod structure_minreal;
mod structure_properties;
mod structure_riccati;
