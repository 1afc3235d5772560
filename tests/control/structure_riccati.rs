//! Algebraic Riccati equations against python-control 0.10.2 + slycot (`control.care`,
//! `control.dare`: SLICOT's Schur method, sb02md / sg02ad), against closed forms, and the clear
//! errors for problems without a stabilising solution. Run with `--nocapture` for residuals.

use crate::common::json::{cplx, matrix, parse, rel_err};
use dynsys::Error;
use dynsys::structure::{RiccatiSolution, care, dare};
use nalgebra::{DMatrix, dmatrix};
use num_complex::Complex64;
use serde_json::Value;

/// Solutions and gains agree with slycot's to 1e-10 relative (the target for Riccati
/// solutions; its 1e-9 for gains is looser). Both are backward stable; the difference is the
/// equation's condition number times ε, far below 1e-10 on these cases.
const SOLUTION_TOL: f64 = 1e-10;

/// Closed-loop poles to 1e-9 relative to the largest: eigenvalues of `A − B G` inherit the
/// gain's relative error times the eigenvalue condition numbers.
const POLE_TOL: f64 = 1e-9;

fn data() -> Value {
    parse(include_str!("../data/structure.json"))
}

fn optional(v: &Value) -> Option<DMatrix<f64>> {
    if v.is_null() { None } else { Some(matrix(v)) }
}

fn compare(kind: &str, k: usize, sol: &RiccatiSolution, case: &Value) {
    let (x_want, g_want) = (matrix(&case["X"]), matrix(&case["G"]));
    let ex = rel_err(&sol.x, &x_want);
    let eg = rel_err(&sol.gain, &g_want);
    let want: Vec<Complex64> = case["poles"].as_array().unwrap().iter().map(cplx).collect();
    let scale = want.iter().fold(0.0f64, |m, p| m.max(p.norm()));
    let ep = sol
        .poles
        .iter()
        .zip(&want)
        .fold(0.0f64, |m, (p, w)| m.max((p - w).norm() / scale));
    println!(
        "{kind} case {k} (n = {}): X rel. error {ex:.1e}, gain {eg:.1e}, poles {ep:.1e}, \
         residual {:.1e}",
        sol.x.nrows(),
        sol.residual
    );
    assert!(ex <= SOLUTION_TOL, "{kind} case {k}: X {ex:e}");
    assert!(eg <= SOLUTION_TOL, "{kind} case {k}: G {eg:e}");
    assert!(ep <= POLE_TOL, "{kind} case {k}: poles {ep:e}");
    assert_eq!(sol.poles.len(), want.len());
    assert!(
        sol.residual <= 1e-13,
        "{kind} case {k}: residual {:e}",
        sol.residual
    );
    assert_eq!(sol.x, sol.x.transpose(), "X symmetric");
}

#[test]
fn care_matches_slycot() {
    let d = data();
    for (k, case) in d["care"].as_array().unwrap().iter().enumerate() {
        let (a, b, q, r) = (
            matrix(&case["A"]),
            matrix(&case["B"]),
            matrix(&case["Q"]),
            matrix(&case["R"]),
        );
        let s = optional(&case["S"]);
        let sol = care(&a, &b, &q, &r, s.as_ref()).unwrap();
        compare("care", k, &sol, case);
        assert!(sol.poles.iter().all(|p| p.re < 0.0));
    }
}

#[test]
fn dare_matches_slycot() {
    let d = data();
    for (k, case) in d["dare"].as_array().unwrap().iter().enumerate() {
        let (a, b, q, r) = (
            matrix(&case["A"]),
            matrix(&case["B"]),
            matrix(&case["Q"]),
            matrix(&case["R"]),
        );
        let s = optional(&case["S"]);
        let sol = dare(&a, &b, &q, &r, s.as_ref()).unwrap();
        compare("dare", k, &sol, case);
        assert!(sol.poles.iter().all(|p| p.norm() < 1.0));
    }
}

#[test]
fn double_integrator_closed_form() {
    // ẍ = u, J = ∫ q x² + r u²: X = [[√(q) √(2√(q r)), √(q r)], [√(q r), √r √(2√(q r))]]
    let (q, r) = (4.0f64, 0.25f64);
    let a = dmatrix![0.0, 1.0; 0.0, 0.0];
    let b = dmatrix![0.0; 1.0];
    let sol = care(&a, &b, &dmatrix![q, 0.0; 0.0, 0.0], &dmatrix![r], None).unwrap();
    let w = (q * r).sqrt();
    let want = dmatrix![q.sqrt() * (2.0 * w).sqrt(), w; w, r.sqrt() * (2.0 * w).sqrt()];
    assert!(rel_err(&sol.x, &want) < 1e-14, "{}", rel_err(&sol.x, &want));
    // closed loop s² + √(2) (q/r)^¼ s + √(q/r): poles with ζ = 1/√2
    for p in &sol.poles {
        assert!((-p.re / p.norm() - 0.5f64.sqrt()).abs() < 1e-13);
        assert!((p.norm() - (q / r).sqrt().sqrt()).abs() < 1e-13);
    }
}

#[test]
fn no_stabilising_solution_is_a_clear_error() {
    // an unstable mode the input cannot reach
    let a = dmatrix![1.0, 0.0; 0.0, -1.0];
    let b = dmatrix![0.0; 1.0];
    let eye = DMatrix::<f64>::identity(2, 2);
    let e = care(&a, &b, &eye, &dmatrix![1.0], None).unwrap_err();
    match &e {
        Error::Uncontrollable { pole, what } => {
            assert!(
                (pole.re - 1.0).abs() < 1e-15 && what.contains("stabilisable"),
                "{e}"
            )
        }
        other => panic!("{other}"),
    }
    let e = dare(&(&a * 2.0), &b, &eye, &dmatrix![1.0], None).unwrap_err();
    assert!(matches!(e, Error::Uncontrollable { .. }), "{e}");
    // a stable uncontrollable mode is fine
    assert!(care(&-&a, &b, &eye, &dmatrix![1.0], None).is_ok());
    // an undamped oscillator that Q does not see: the Hamiltonian has eigenvalues ±j
    let osc = dmatrix![0.0, 1.0; -1.0, 0.0];
    let e = care(&osc, &b, &DMatrix::zeros(2, 2), &dmatrix![1.0], None).unwrap_err();
    assert!(matches!(e, Error::Unobservable { .. }), "{e}");
    // weights
    let e = care(&a, &eye, &eye, &dmatrix![1.0, 0.0; 0.0, -1.0], None).unwrap_err();
    match e {
        Error::NotDefinite {
            eigenvalue,
            ref name,
            ..
        } => {
            assert_eq!(eigenvalue, -1.0);
            assert!(name.contains('R'));
        }
        other => panic!("{other}"),
    }
    let e = care(&a, &b, &dmatrix![1.0, 2.0; 0.0, 1.0], &dmatrix![1.0], None).unwrap_err();
    assert!(matches!(e, Error::NotSymmetric { .. }), "{e}");
    let e = care(&a, &b, &eye, &dmatrix![1.0, 0.0], None).unwrap_err();
    assert!(
        matches!(e, Error::DimensionMismatch { .. }) && e.to_string().contains("R"),
        "{e}"
    );
    let e = care(&a, &b, &eye, &dmatrix![f64::NAN], None).unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
}

#[test]
fn extreme_weights_give_errors_or_finite_answers_never_panics() {
    let a = dmatrix![0.0, 1.0; 0.0, 0.0];
    let b = dmatrix![0.0; 1.0];
    for (q, r) in [
        (1e300, 1.0),
        (1.0, 1e-300),
        (1e-300, 1e300),
        (1e200, 1e-200),
    ] {
        let qm = DMatrix::identity(2, 2) * q;
        for res in [
            care(&a, &b, &qm, &dmatrix![r], None),
            dare(&a, &b, &qm, &dmatrix![r], None),
        ] {
            match res {
                Ok(sol) => {
                    assert!(sol.x.iter().chain(sol.gain.iter()).all(|v| v.is_finite()));
                    assert!(sol.residual <= 1e-10);
                }
                Err(e) => assert!(!e.to_string().is_empty()),
            }
        }
    }
}
