//! The proptest configuration of every suite: a number of cases, and failures persisted next
//! to the test's source file, as `tests/<suite>/<module>.proptest-regressions` (where the
//! committed regressions are, and where they are read back before any new case runs).
//!
//! proptest's default persistence (`SourceParallel`) looks for the directory of the
//! `main.rs` above the source file — the suite's — and would use
//! `tests/proptest-regressions/<module>.txt` instead: one file for the `properties.rs` of three
//! suites, and none of the committed files.
//!
//! **Case budget.** CI (`.ci/run`) runs the tests twice, without and with `--all-features`;
//! the properties of both runs together draw at least 100 000 cases (issue 11), and `.ci/run`
//! fails when they draw fewer. The counts are set by cost: [`CHEAP`], [`MEDIUM`] and [`SLOW`]
//! by the time of a case in a debug build; a property of tens of milliseconds a case (scans of
//! a frequency response, Mason's rule on state diagrams, Padé models of high order) is given
//! to [`heavy`], which runs its full count only in a build with the feature `serde` (CI's
//! second run): with a fixed seed the first run would only repeat the same cases. With
//! `DYNSYS_PROPTEST_LOG` set to a file, every property that runs appends its suite, name and
//! case count there (`.ci/run` sums them: the cases of a CI run).

use proptest::test_runner::{Config, FileFailurePersistence, RngSeed, contextualize_config};

/// The seed of every property's random cases: CI runs the same cases every time, so a red run
/// is reproducible (change it to explore new cases locally).
const SEED: u64 = 0x00D1_5C0F_FEE5;

/// Cases of a property that costs under 0.2 ms a case in a debug build (closed forms of the
/// models, automatic against numerical derivatives, Padé coefficients).
#[allow(dead_code)]
pub const CHEAP: u32 = 2_000;

/// Cases of a property that costs up to about 2 ms a case in a debug build (constructors and
/// every method on hostile values, round trips and interconnections of small models, the
/// structure and design tools on hostile models).
#[allow(dead_code)]
pub const MEDIUM: u32 = 1_000;

/// Cases of a property that costs up to about 10 ms a case in a debug build (realisations of
/// order 7, discretisation round trips, balanced truncation, Gramians).
#[allow(dead_code)]
pub const SLOW: u32 = 250;

/// The share of a [`heavy`] property's cases that runs in a build without the feature `serde`
/// (CI's first run, and a plain local `cargo test`): a smoke test of one case in eight.
const HEAVY_SMOKE_DIVISOR: u32 = 8;

/// `Config::with_cases(cases)`, with failures persisted next to the source file and the cases
/// drawn from [`SEED`].
pub fn with_cases(cases: u32) -> Config {
    // what proptest will run: `PROPTEST_CASES` and `PROPTEST_RNG_SEED` override the count and
    // the seed, as they do for every config (the macro applies them again, to the same effect)
    let config = contextualize_config(Config {
        rng_seed: RngSeed::Fixed(SEED),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..Config::with_cases(cases)
    });
    log_cases(config.cases);
    config
}

/// [`with_cases`] for a property of tens of milliseconds a case: `cases` in a build with the
/// feature `serde` (CI's `--all-features` run), `cases / 8` (at least one) otherwise.
#[allow(dead_code)]
pub fn heavy(cases: u32) -> Config {
    if cfg!(feature = "serde") {
        with_cases(cases)
    } else {
        with_cases((cases / HEAVY_SMOKE_DIVISOR).max(1))
    }
}

/// Appends `<test name> <cases>` to the file named by `DYNSYS_PROPTEST_LOG`, when set (the
/// test harness names each test's thread after the test).
fn log_cases(cases: u32) {
    use std::io::Write;
    let Some(path) = std::env::var_os("DYNSYS_PROPTEST_LOG") else {
        return;
    };
    let name = std::thread::current()
        .name()
        .unwrap_or("unnamed")
        .to_owned();
    let line = format!("{} {name} {cases}\n", env!("CARGO_CRATE_NAME"));
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path);
    // one short write to a file opened for appending: lines of parallel tests do not mix
    if let Ok(mut f) = file {
        let _ = f.write_all(line.as_bytes());
    }
}
