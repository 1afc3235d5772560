//! The reference data of the frequency-domain tests: `tests/data/freq_reference.json` (made by
//! `tests/data/gen_freq.py`: python-control 0.10.2 next to exact values in 60-digit arithmetic),
//! floats stored as repr strings and parsed correctly rounded.

use std::sync::OnceLock;

use dynsys::prelude::*;
use serde_json::Value;

/// The whole reference file, parsed once.
pub fn data() -> &'static Value {
    static DATA: OnceLock<Value> = OnceLock::new();
    DATA.get_or_init(|| {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/freq_reference.json"
        );
        let text = std::fs::read_to_string(path).expect("tests/data/freq_reference.json");
        serde_json::from_str(&text).expect("valid JSON")
    })
}

/// The cases of one section (`"margins"`, `"bode"`, …).
pub fn section(name: &str) -> &'static [Value] {
    data()[name].as_array().expect("a section of cases")
}

/// A float stored as its repr string (`"inf"`, `"nan"` included).
pub fn f(v: &Value) -> f64 {
    v.as_str()
        .expect("a float as a string")
        .parse()
        .expect("a float")
}

/// A list of floats.
pub fn fs(v: &Value) -> Vec<f64> {
    v.as_array().expect("a list").iter().map(f).collect()
}

/// A complex number `[re, im]`.
pub fn cplx(v: &Value) -> Complex64 {
    Complex64::new(f(&v[0]), f(&v[1]))
}

/// A matrix as a list of rows.
pub fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().expect("rows").iter().map(fs).collect();
    let (r, c) = (rows.len(), rows.first().map_or(0, |x| x.len()));
    DMatrix::from_fn(r, c, |i, j| rows[i][j])
}

/// The transfer function of a case's `num` and `den`.
pub fn tf(case: &Value) -> TransferFunction {
    TransferFunction::new(&fs(&case["num"]), &fs(&case["den"])).expect("a valid case")
}

/// The state-space model of a case's `A`, `B`, `C`, `D`.
pub fn ss(case: &Value) -> StateSpace {
    StateSpace::new(
        matrix(&case["A"]),
        matrix(&case["B"]),
        matrix(&case["C"]),
        matrix(&case["D"]),
    )
    .expect("a valid case")
}

/// `|a − b| ≤ tol |b|`, or both infinite with the same sign, or both NaN.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    if b.is_nan() {
        return a.is_nan();
    }
    if b.is_infinite() {
        return a == b;
    }
    (a - b).abs() <= tol * b.abs().max(f64::MIN_POSITIVE)
}

/// Asserts [`close`], naming the case and the quantity.
#[track_caller]
pub fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        close(a, b, tol),
        "{what}: {a} vs {b} (relative {:.1e}, tolerance {tol:.0e})",
        ((a - b) / b).abs()
    );
}
