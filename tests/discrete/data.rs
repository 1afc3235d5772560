//! Reading `tests/data/discrete.json` (made by `tests/data/gen_discrete.py`: python-control
//! 0.10.2, slycot, scipy 1.17, mpmath; seeded) and the error measures the tests use.

use dynsys::prelude::*;
use serde_json::Value;
use std::sync::OnceLock;

/// The reference data, parsed once.
pub fn data() -> &'static Value {
    static DATA: OnceLock<Value> = OnceLock::new();
    DATA.get_or_init(|| {
        serde_json::from_str(include_str!("../data/discrete.json")).expect("reference JSON parses")
    })
}

/// A number; the data writes non-finite ones as the strings `"nan"`, `"inf"`, `"-inf"`.
pub fn f(v: &Value) -> f64 {
    match v.as_str() {
        Some("nan") => f64::NAN,
        Some("inf") => f64::INFINITY,
        Some("-inf") => f64::NEG_INFINITY,
        _ => v.as_f64().expect("number"),
    }
}

pub fn vec_f(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(f).collect()
}

pub fn cplx(v: &Value) -> Complex64 {
    let a = v.as_array().expect("[re, im]");
    Complex64::new(f(&a[0]), f(&a[1]))
}

/// A matrix from a list of rows (`rows × cols`; an empty list gives zeros).
pub fn matrix(v: &Value, rows: usize, cols: usize) -> DMatrix<f64> {
    let r = v.as_array().expect("rows");
    let mut m = DMatrix::zeros(rows, cols);
    for (i, row) in r.iter().enumerate().take(rows) {
        for (j, x) in row.as_array().expect("row").iter().enumerate().take(cols) {
            m[(i, j)] = f(x);
        }
    }
    m
}

/// Rows of a list of rows (0 for an empty list).
pub fn rows(v: &Value) -> usize {
    v.as_array().expect("rows").len()
}

/// The four matrices of `{"a", "b", "c", "d"}` (sizes from a, b and c).
pub fn matrices(v: &Value) -> [DMatrix<f64>; 4] {
    let n = rows(&v["a"]);
    let p = rows(&v["c"]);
    let m = v["d"].as_array().unwrap()[0].as_array().unwrap().len();
    [
        matrix(&v["a"], n, n),
        matrix(&v["b"], n, m),
        matrix(&v["c"], p, n),
        matrix(&v["d"], p, m),
    ]
}

/// The continuous model `{"a", "b", "c", "d"}`.
pub fn continuous(v: &Value) -> StateSpace {
    let [a, b, c, d] = matrices(v);
    StateSpace::new(a, b, c, d).expect("valid reference model")
}

/// The discrete model `{"a", "b", "c", "d"}` with sample time `ts`.
pub fn discrete(v: &Value, ts: f64) -> StateSpace {
    let [a, b, c, d] = matrices(v);
    StateSpace::new_discrete(a, b, c, d, ts).expect("valid reference model")
}

/// Normwise relative error `‖x − r‖_F / ‖r‖_F` of a matrix against its reference; against a
/// zero reference, `‖x‖_F / scale` (`scale`: the size of the model the matrix belongs to).
pub fn rel(x: &DMatrix<f64>, r: &DMatrix<f64>, scale: f64) -> f64 {
    assert_eq!(x.shape(), r.shape(), "shapes");
    let rn = r.norm();
    let d = (x - r).norm();
    if rn > 0.0 { d / rn } else { d / scale.max(1.0) }
}

/// Normwise relative error of coefficient vectors (the shorter padded with leading zeros).
pub fn normwise(a: &[f64], b: &[f64]) -> f64 {
    let k = a.len().max(b.len());
    let pad = |v: &[f64]| {
        let mut out = vec![0.0; k - v.len()];
        out.extend_from_slice(v);
        out
    };
    let (a, b) = (pad(a), pad(b));
    let d: f64 = a.iter().zip(&b).map(|(x, y)| (x - y) * (x - y)).sum();
    let n: f64 = b.iter().map(|y| y * y).sum();
    if n == 0.0 { d.sqrt() } else { (d / n).sqrt() }
}

/// The coefficient vectors of `g` with a monic denominator.
pub fn monic(g: &TransferFunction) -> (Vec<f64>, Vec<f64>) {
    let g = g.normalized();
    (g.num().coeffs().to_vec(), g.den().coeffs().to_vec())
}

/// Runs over every (system, sample time) case of the data: `f(system, case)`.
pub fn each_case(mut f: impl FnMut(&Value, &Value)) {
    for s in data()["systems"].as_array().unwrap() {
        for c in s["cases"].as_array().unwrap() {
            f(s, c);
        }
    }
}
