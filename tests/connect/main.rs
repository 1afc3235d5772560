//! Block diagrams (`connect`) and signal-flow graphs (`sfg`, Mason's gain formula): the
//! chapter's diagrams against closed forms and against the component models, textbook graphs,
//! properties, and bad input.

/// The files of `tests/common/` this suite uses (each suite lists its own, so no helper is
/// dead code in it).
#[path = "../common"]
mod common {
    pub mod proptest_config;
}

mod chapter;
mod errors;
mod hostile;
mod models;
mod properties;
mod sfg_errors;
mod sfg_properties;
mod sfg_textbook;
