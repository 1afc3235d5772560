//! Control design and analysis: structure (Lyapunov and Riccati equations, Gramians, minimal
//! realisations, zeros, balanced truncation) and state feedback (pole placement, LQR, Kalman
//! gains, closed loops), against reference data from python-control + slycot, closed forms
//! and independent algorithms; frequency-domain analysis (`dynsys::freq`: Bode and Nyquist
//! data, margins, norms, sensitivity functions, root loci) against python-control 0.10.2 and
//! exact references (tests/data/freq_reference.json, made by tests/data/gen_freq.py), closed
//! forms and the chapter's fin servo. Files are prefixed by topic (`structure_`, `design_`,
//! `freq_`).
//!
//! `common/alloc.rs` installs this binary's one `#[global_allocator]` (a per-thread counting
//! wrapper of the system allocator) for the allocation test of `design_feedback.rs`.

/// The files of `tests/common/` this suite uses (each suite lists its own, so no helper is
/// dead code in it).
#[path = "../common"]
mod common {
    pub mod alloc;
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

// issue 13: frequency-domain analysis
mod freq_bad_input;
mod freq_bode;
mod freq_data;
mod freq_discrete;
mod freq_margins;
mod freq_norms;
mod freq_nyquist;
mod freq_properties;
mod freq_root_locus;
mod freq_sensitivity;

// issue 11: hostile input to the tools of issues 13 and 14
mod hostile_properties;
