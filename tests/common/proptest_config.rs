//! The proptest configuration of every suite: a number of cases, and failures persisted next
//! to the test's source file, as `tests/<suite>/<module>.proptest-regressions` (where the
//! committed regressions are, and where they are read back before any new case runs).
//!
//! proptest's default persistence (`SourceParallel`) looks for the directory of the
//! `main.rs` above the source file — the suite's — and would use
//! `tests/proptest-regressions/<module>.txt` instead: one file for the `properties.rs` of three
//! suites, and none of the committed files.

use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};

/// The seed of every property's random cases: CI runs the same cases every time, so a red run
/// is reproducible (change it to explore new cases locally).
const SEED: u64 = 0x00D1_5C0F_FEE5;

/// `Config::with_cases(cases)`, with failures persisted next to the source file and the cases
/// drawn from [`SEED`].
pub fn with_cases(cases: u32) -> Config {
    Config {
        rng_seed: RngSeed::Fixed(SEED),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..Config::with_cases(cases)
    }
}
