//! Control design and analysis: structure (Lyapunov and Riccati equations, Gramians, minimal
//! realisations, zeros, balanced truncation) and state feedback (pole placement, LQR, Kalman
//! gains, closed loops), against reference data from python-control + slycot, closed forms
//! and independent algorithms. Files are prefixed by topic (`structure_`, `design_`).

/// The files of `tests/common/` this suite uses (each suite lists its own, so no helper is
/// dead code in it).
#[path = "../common"]
mod common {
    pub mod json;
}

mod structure_lyapunov;
