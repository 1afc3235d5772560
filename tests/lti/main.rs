//! The LTI core (`Poly`, `TransferFunction`, `StateSpace`, analysis): the chapter's numbers,
//! reference data from python-control, algebraic laws by proptest, and bad input.

/// The files of `tests/common/` this suite uses (each suite lists its own, so no helper is
/// dead code in it).
#[path = "../common"]
mod common {
    pub mod proptest_config;
}

mod bad_input;
mod chapter;
mod display;
mod hostile;
mod properties;
mod reference;
mod serde_hostile;
