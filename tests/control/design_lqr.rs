//! LQR and Kalman gains against python-control 0.10.2 + slycot (`lqr`, `dlqr`, `lqe`, `dlqe`;
//! `tests/data/design.json`), closed forms, and the errors for non-definite weights and
//! unstabilisable / undetectable models. Run with `--nocapture` for the residuals.

use crate::common::json::{cplx, matrix, parse, rel_err};
use dynsys::design::{dlqe, dlqr, dlqr_cross, lqe, lqr, lqr_cross};
use dynsys::prelude::*;
use dynsys::structure::RiccatiSolution;
use nalgebra::dmatrix;
use serde_json::Value;

/// Gains to 1e-9 relative (the target for lqr and lqe); the Riccati solutions to 1e-10
/// (the target for Riccati solutions).
const GAIN_TOL: f64 = 1e-9;
const RICCATI_TOL: f64 = 1e-10;

/// Closed-loop poles as the coefficients of `Π (s − pᵢ)`, to 1e-9 normwise relative, against
/// numpy's eigenvalues of `A − B K` with python-control's gain: a pair of nearly equal poles
/// moves by `√ε` under a change of the gain by ε, the polynomial they are the roots of by ε.
/// (python-control's own `E` is good to single precision only in some cases, e.g. the inverted
/// pendulum's −3.2472546100616455; the generator keeps it as `E_python_control`.)
const POLE_TOL: f64 = 1e-9;

fn pole_polynomial_error(got: &[Complex64], want: &[Complex64]) -> f64 {
    let (g, w) = (
        Poly::from_roots(got).unwrap(),
        Poly::from_roots(want).unwrap(),
    );
    let scale = w.coeffs().iter().fold(0.0f64, |m, c| m.max(c.abs()));
    g.coeffs()
        .iter()
        .zip(w.coeffs())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / scale))
}

fn data() -> Value {
    parse(include_str!("../data/design.json"))
}

fn optional(v: &Value) -> Option<DMatrix<f64>> {
    if v.is_null() { None } else { Some(matrix(v)) }
}

fn check(kind: &str, name: &str, sol: &RiccatiSolution, k: &Value, s: &Value, e: &Value) {
    let ek = rel_err(&sol.gain, &matrix(k));
    let es = rel_err(&sol.x, &matrix(s));
    let want: Vec<Complex64> = e.as_array().unwrap().iter().map(cplx).collect();
    assert_eq!(sol.poles.len(), want.len());
    let ep = pole_polynomial_error(&sol.poles, &want);
    println!(
        "{kind} {name}: gain {ek:.1e}, Riccati solution {es:.1e}, poles {ep:.1e}, residual {:.1e}",
        sol.residual
    );
    assert!(ek <= GAIN_TOL, "{kind} {name}: gain {ek:e}");
    assert!(es <= RICCATI_TOL, "{kind} {name}: X {es:e}");
    assert!(ep <= POLE_TOL, "{kind} {name}: poles {ep:e}");
}

#[test]
fn lqr_matches_python_control() {
    let d = data();
    for case in d["lqr"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (a, b, q, r) = (
            matrix(&case["A"]),
            matrix(&case["B"]),
            matrix(&case["Q"]),
            matrix(&case["R"]),
        );
        let sol = match optional(&case["N"]) {
            None => lqr(&a, &b, &q, &r).unwrap(),
            Some(n) => lqr_cross(&a, &b, &q, &r, &n).unwrap(),
        };
        check("lqr", name, &sol, &case["K"], &case["S"], &case["E"]);
    }
}

#[test]
fn dlqr_matches_python_control() {
    let d = data();
    for (k, case) in d["dlqr"].as_array().unwrap().iter().enumerate() {
        let (a, b, q, r) = (
            matrix(&case["A"]),
            matrix(&case["B"]),
            matrix(&case["Q"]),
            matrix(&case["R"]),
        );
        let sol = match optional(&case["N"]) {
            None => dlqr(&a, &b, &q, &r).unwrap(),
            Some(n) => dlqr_cross(&a, &b, &q, &r, &n).unwrap(),
        };
        check(
            "dlqr",
            &format!("case {k}"),
            &sol,
            &case["K"],
            &case["S"],
            &case["E"],
        );
        assert!(sol.poles.iter().all(|p| p.norm() < 1.0));
    }
}

#[test]
fn kalman_gains_match_python_control() {
    let d = data();
    for (kind, key) in [("lqe", "lqe"), ("dlqe", "dlqe")] {
        for (k, case) in d[key].as_array().unwrap().iter().enumerate() {
            let (a, g, c) = (matrix(&case["A"]), matrix(&case["G"]), matrix(&case["C"]));
            let (qn, rn) = (matrix(&case["QN"]), matrix(&case["RN"]));
            let sol = if kind == "lqe" {
                lqe(&a, &g, &c, &qn, &rn).unwrap()
            } else {
                dlqe(&a, &g, &c, &qn, &rn).unwrap()
            };
            assert_eq!(sol.gain.shape(), (a.nrows(), c.nrows()), "L is n×p");
            check(
                kind,
                &format!("case {k}"),
                &sol,
                &case["L"],
                &case["P"],
                &case["E"],
            );
        }
    }
}

#[test]
fn kalman_filter_of_a_random_walk_closed_form() {
    // ẋ = w, y = x + v: P = √(QN RN), L = √(QN / RN)
    for (qn, rn) in [(1.0f64, 0.25f64), (4.0, 1.0), (0.01, 9.0)] {
        let sol = lqe(
            &dmatrix![0.0],
            &dmatrix![1.0],
            &dmatrix![1.0],
            &dmatrix![qn],
            &dmatrix![rn],
        )
        .unwrap();
        assert!((sol.x[(0, 0)] - (qn * rn).sqrt()).abs() < 1e-14 * (qn * rn).sqrt());
        assert!((sol.gain[(0, 0)] - (qn / rn).sqrt()).abs() < 1e-14 * (qn / rn).sqrt());
    }
    // discrete: x[k+1] = x[k] + w, y = x + v: P² − QN P − QN RN = 0, L = P / (P + RN)
    let (qn, rn) = (1.0f64, 2.0f64);
    let sol = dlqe(
        &dmatrix![1.0],
        &dmatrix![1.0],
        &dmatrix![1.0],
        &dmatrix![qn],
        &dmatrix![rn],
    )
    .unwrap();
    let p = 0.5 * (qn + (qn * qn + 4.0 * qn * rn).sqrt());
    assert!((sol.x[(0, 0)] - p).abs() < 1e-14 * p);
    assert!((sol.gain[(0, 0)] - p / (p + rn)).abs() < 1e-14);
}

#[test]
fn lqr_of_the_chapter_models_stabilises_them() {
    // (4-256) at θ = π and (4-285): unstable open loops, stable LQR closed loops
    let pend = dynsys::models::pendulum::Pendulum::default()
        .linearized_at(std::f64::consts::PI)
        .unwrap();
    let ball = dynsys::models::maglev::Maglev::default()
        .linearized_at(0.01)
        .unwrap();
    for sys in [pend, ball] {
        assert!(!sys.is_stable().unwrap());
        let n = sys.n_states();
        let sol = lqr(sys.a(), sys.b(), &DMatrix::identity(n, n), &dmatrix![1.0]).unwrap();
        let closed = dynsys::design::state_feedback(&sys, &sol.gain).unwrap();
        assert!(closed.is_stable().unwrap());
        // the return difference: LQR loops have |1 + K (jωI − A)⁻¹ B| ≥ 1 (Kalman's inequality)
        let loop_tf = StateSpace::new(
            sys.a().clone(),
            sys.b().clone(),
            sol.gain.clone(),
            dmatrix![0.0],
        )
        .unwrap();
        for w in logspace(-2.0, 3.0, 60).unwrap() {
            let l = loop_tf.eval(Complex64::new(0.0, w))[(0, 0)];
            assert!(
                (1.0 + l).norm() >= 1.0 - 1e-10,
                "ω = {w}: |1 + L| = {}",
                (1.0 + l).norm()
            );
        }
    }
}

#[test]
fn bad_weights_and_unstabilisable_models_are_clear_errors() {
    let a = dmatrix![0.0, 1.0; 0.0, 0.0];
    let b = dmatrix![0.0; 1.0];
    let eye = DMatrix::<f64>::identity(2, 2);
    // Q indefinite, R not positive, Q not symmetric
    let e = lqr(&a, &b, &dmatrix![1.0, 0.0; 0.0, -1.0], &dmatrix![1.0]).unwrap_err();
    match &e {
        Error::NotDefinite {
            name,
            eigenvalue,
            required,
        } => {
            assert!(
                name.contains('Q') && *eigenvalue == -1.0 && required.contains("semidefinite"),
                "{e}"
            )
        }
        other => panic!("{other}"),
    }
    let e = lqr(&a, &b, &eye, &dmatrix![0.0]).unwrap_err();
    assert!(
        matches!(e, Error::NotDefinite { .. }) && e.to_string().contains('R'),
        "{e}"
    );
    let e = dlqr(&a, &b, &eye, &dmatrix![-2.0]).unwrap_err();
    assert!(matches!(e, Error::NotDefinite { .. }), "{e}");
    let e = lqr(&a, &b, &dmatrix![1.0, 1.0; 0.0, 1.0], &dmatrix![1.0]).unwrap_err();
    assert!(matches!(e, Error::NotSymmetric { .. }), "{e}");
    // a cross weight that makes the joint weight indefinite
    let e = lqr_cross(&a, &b, &eye, &dmatrix![1.0], &dmatrix![2.0; 0.0]).unwrap_err();
    assert!(
        matches!(e, Error::NotDefinite { .. }) && e.to_string().contains("N R"),
        "{e}"
    );
    // an unstable mode the input cannot reach
    let e = lqr(&dmatrix![1.0, 0.0; 0.0, -1.0], &b, &eye, &dmatrix![1.0]).unwrap_err();
    assert!(matches!(e, Error::Uncontrollable { .. }), "{e}");
    // an unstable mode the output does not see: not detectable
    let e = lqe(
        &dmatrix![1.0, 0.0; 0.0, -1.0],
        &eye,
        &dmatrix![0.0, 1.0],
        &eye,
        &dmatrix![1.0],
    )
    .unwrap_err();
    match &e {
        Error::Unobservable { pole, what } => {
            assert!(pole.re == 1.0 && what.contains("detectable"), "{e}")
        }
        other => panic!("{other}"),
    }
    let e = dlqe(
        &dmatrix![2.0, 0.0; 0.0, 0.5],
        &eye,
        &dmatrix![0.0, 1.0],
        &eye,
        &dmatrix![1.0],
    )
    .unwrap_err();
    assert!(matches!(e, Error::Unobservable { .. }), "{e}");
    // noise covariances
    let e = lqe(
        &a,
        &eye,
        &dmatrix![1.0, 0.0],
        &dmatrix![1.0, 0.0; 0.0, -1.0],
        &dmatrix![1.0],
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::NotDefinite { .. }) && e.to_string().contains("QN"),
        "{e}"
    );
    let e = lqe(&a, &eye, &dmatrix![1.0, 0.0], &eye, &dmatrix![-1.0]).unwrap_err();
    assert!(
        matches!(e, Error::NotDefinite { .. }) && e.to_string().contains("RN"),
        "{e}"
    );
    let e = lqe(
        &a,
        &dmatrix![1.0; 0.0; 0.0],
        &dmatrix![1.0, 0.0],
        &eye,
        &dmatrix![1.0],
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::DimensionMismatch { .. }) && e.to_string().contains('G'),
        "{e}"
    );
}
