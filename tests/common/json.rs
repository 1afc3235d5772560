//! Reading reference data (`tests/data/*.json`, made by the scripts next to them): numbers,
//! complex numbers as `[re, im]`, matrices as lists of rows, state-space models as
//! `{"A", "B", "C", "D"}`.
#![allow(dead_code)]

use dynsys::StateSpace;
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde_json::Value;

/// Parses the text of a reference file.
pub fn parse(text: &str) -> Value {
    serde_json::from_str(text).expect("reference JSON parses")
}

pub fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

pub fn vec_f(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(f).collect()
}

pub fn cplx(v: &Value) -> Complex64 {
    let a = v.as_array().expect("[re, im]");
    Complex64::new(f(&a[0]), f(&a[1]))
}

pub fn vec_c(v: &Value) -> Vec<Complex64> {
    v.as_array().expect("array").iter().map(cplx).collect()
}

/// A matrix from a list of rows; `[]` is 0×0, `[[]]`-style empty rows give r×0.
pub fn matrix(v: &Value) -> DMatrix<f64> {
    let rows = v.as_array().expect("rows");
    let r = rows.len();
    let c = rows
        .first()
        .map_or(0, |row| row.as_array().expect("row").len());
    DMatrix::from_fn(r, c, |i, j| f(&rows[i][j]))
}

/// A model from `{"A", "B", "C", "D"}`; sizes taken from B (n×m) and C (p×n) where A is empty.
pub fn ss(v: &Value) -> StateSpace {
    let a = matrix(&v["A"]);
    let b = matrix(&v["B"]);
    let c = matrix(&v["C"]);
    let d = matrix(&v["D"]);
    let n = a.nrows();
    let (p, m) = (d.nrows(), d.ncols());
    let b = if n == 0 { DMatrix::zeros(0, m) } else { b };
    let c = if n == 0 { DMatrix::zeros(p, 0) } else { c };
    StateSpace::new(a, b, c, d).expect("reference model is valid")
}

/// `‖x − y‖_F / ‖y‖_F` (0 when both are zero).
pub fn rel_err(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    assert_eq!(x.shape(), y.shape(), "shapes differ");
    let ny = y.norm();
    let d = (x - y).norm();
    if d == 0.0 {
        0.0
    } else {
        d / ny.max(f64::MIN_POSITIVE)
    }
}
