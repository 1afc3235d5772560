//! Lyapunov, Stein and Sylvester equations and Gramians against python-control 0.10.2 + slycot
//! (`tests/data/structure.json`, made by `tests/data/gen_structure.py`: `control.lyap`,
//! `control.dlyap`, `control.gram(sys, 'c' | 'o' | 'cf' | 'of')`, i.e. SLICOT's sb03md, sb03od,
//! sb04md), against closed forms and against the Kronecker-product solution (a different
//! algorithm). Run with `--nocapture` to see the residuals.

use crate::common::json::{matrix, parse, rel_err, ss};
use dynsys::Error;
use dynsys::structure::{Gramian, dlyap, dlyapchol, gram, gram_factor, lyap, lyapchol, sylvester};
use nalgebra::{DMatrix, dmatrix};
use serde_json::Value;

/// Solutions agree with slycot's to 1e-10 relative (Frobenius): the target. Both
/// solvers are backward stable, so they differ by the condition number of the equation times
/// ε; the reference cases are conditioned well enough for that to stay far below 1e-10.
const SOLUTION_TOL: f64 = 1e-10;

/// The relative residual of our solution is at the level of rounding: `1e-13` allows `n ε`
/// times a modest constant for n ≤ 10.
const RESIDUAL_TOL: f64 = 1e-13;

fn data() -> Value {
    parse(include_str!("../data/structure.json"))
}

fn continuous_residual(a: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    (a * x + x * a.transpose() + q).norm() / (2.0 * a.norm() * x.norm() + q.norm())
}

fn discrete_residual(a: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    (a * x * a.transpose() - x + q).norm() / (a.norm().powi(2) * x.norm() + x.norm() + q.norm())
}

#[test]
fn lyap_matches_slycot() {
    let d = data();
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (k, case) in d["lyap"].as_array().unwrap().iter().enumerate() {
        let (a, q, want) = (matrix(&case["A"]), matrix(&case["Q"]), matrix(&case["X"]));
        let x = lyap(&a, &q).unwrap();
        let err = rel_err(&x, &want);
        let (ours, theirs) = (
            continuous_residual(&a, &q, &x),
            continuous_residual(&a, &q, &want),
        );
        println!(
            "lyap case {k} (n = {}): rel. error {err:.1e}, residual ours {ours:.1e}, slycot {theirs:.1e}",
            a.nrows()
        );
        assert!(err <= SOLUTION_TOL, "case {k}: {err:e}");
        assert!(ours <= RESIDUAL_TOL, "case {k}: residual {ours:e}");
        assert_eq!(x, x.transpose(), "X is symmetric");
        worst = (worst.0.max(err), worst.1.max(ours), worst.2.max(theirs));
    }
    println!(
        "lyap worst: error {:.1e}, residual ours {:.1e}, slycot {:.1e}",
        worst.0, worst.1, worst.2
    );
}

#[test]
fn dlyap_matches_slycot() {
    let d = data();
    for (k, case) in d["dlyap"].as_array().unwrap().iter().enumerate() {
        let (a, q, want) = (matrix(&case["A"]), matrix(&case["Q"]), matrix(&case["X"]));
        let x = dlyap(&a, &q).unwrap();
        let err = rel_err(&x, &want);
        let (ours, theirs) = (
            discrete_residual(&a, &q, &x),
            discrete_residual(&a, &q, &want),
        );
        println!(
            "dlyap case {k} (n = {}): rel. error {err:.1e}, residual ours {ours:.1e}, slycot {theirs:.1e}",
            a.nrows()
        );
        assert!(err <= SOLUTION_TOL, "case {k}: {err:e}");
        assert!(ours <= RESIDUAL_TOL, "case {k}: residual {ours:e}");
    }
}

#[test]
fn sylvester_matches_slycot() {
    let d = data();
    for (k, case) in d["sylvester"].as_array().unwrap().iter().enumerate() {
        let (a, b, c) = (matrix(&case["A"]), matrix(&case["B"]), matrix(&case["C"]));
        let want = matrix(&case["X"]);
        let x = sylvester(&a, &b, &c).unwrap();
        let err = rel_err(&x, &want);
        let res = (&a * &x + &x * &b + &c).norm() / ((a.norm() + b.norm()) * x.norm() + c.norm());
        println!(
            "sylvester case {k} {:?}: rel. error {err:.1e}, residual {res:.1e}",
            x.shape()
        );
        assert!(err <= SOLUTION_TOL, "case {k}: {err:e}");
        assert!(res <= RESIDUAL_TOL, "case {k}: residual {res:e}");
    }
}

/// Rows scaled so the diagonal is non-negative (a Cholesky factor is unique up to these signs).
fn sign_normalised(r: &DMatrix<f64>) -> DMatrix<f64> {
    let mut r = r.clone();
    for i in 0..r.nrows() {
        if r[(i, i)] < 0.0 {
            r.row_mut(i).neg_mut();
        }
    }
    r
}

#[test]
fn gramians_and_factors_match_slycot() {
    let d = data();
    for (k, case) in d["gram"].as_array().unwrap().iter().enumerate() {
        let sys = ss(&case["sys"]);
        for (which, w_key, r_key) in [
            (Gramian::Controllability, "Wc", "Rc"),
            (Gramian::Observability, "Wo", "Ro"),
        ] {
            let w = gram(&sys, which).unwrap();
            let r = gram_factor(&sys, which).unwrap();
            let (w_want, r_want) = (matrix(&case[w_key]), matrix(&case[r_key]));
            let ew = rel_err(&w, &w_want);
            let er = rel_err(&r, &sign_normalised(&r_want));
            let from_factor = rel_err(&(r.transpose() * &r), &w);
            println!(
                "gram case {k} (n = {}) {w_key}: rel. error {ew:.1e}, factor {er:.1e}, \
                 RᵀR vs W {from_factor:.1e}",
                sys.n_states()
            );
            assert!(ew <= SOLUTION_TOL, "case {k} {w_key}: {ew:e}");
            assert!(er <= SOLUTION_TOL, "case {k} {r_key}: {er:e}");
            for i in 0..r.nrows() {
                for j in 0..i {
                    assert_eq!(r[(i, j)], 0.0, "factor is upper triangular");
                }
            }
        }
    }
}

#[test]
fn diagonal_lyapunov_closed_form() {
    // A = diag(λ): X_ij = −Q_ij / (λ_i + λ_j)
    let lam = [-1.0, -2.5, -0.1, -7.0];
    let a = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&lam));
    let q = dmatrix![
        4.0, 1.0, 0.5, -1.0;
        1.0, 3.0, 0.0, 2.0;
        0.5, 0.0, 1.0, 0.25;
        -1.0, 2.0, 0.25, 5.0
    ];
    let x = lyap(&a, &q).unwrap();
    let xd = dlyap(&(&a * 0.1), &q).unwrap();
    for i in 0..4 {
        for j in 0..4 {
            let want = -q[(i, j)] / (lam[i] + lam[j]);
            assert!((x[(i, j)] - want).abs() <= 1e-15 * want.abs().max(1.0));
            // A X Aᵀ − X + Q = 0: X_ij = Q_ij / (1 − μ_i μ_j), μ = λ / 10
            let want_d = q[(i, j)] / (1.0 - 0.01 * lam[i] * lam[j]);
            assert!((xd[(i, j)] - want_d).abs() <= 1e-15 * want_d.abs().max(1.0));
        }
    }
    // G(s) = 1 / (s + a) in state space (A = −a, B = C = 1): Wc = Wo = 1 / (2a)
    let g = dynsys::TransferFunction::new(&[1.0], &[1.0, 3.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let wc = gram(&g, Gramian::Controllability).unwrap()[(0, 0)];
    assert!((wc - 1.0 / 6.0).abs() < 1e-16);
}

/// The Kronecker form `(I ⊗ A + A ⊗ I) vec X = −vec Q` solved by LU: an algorithm that shares
/// nothing with the Schur-based solver.
fn kronecker_lyap(a: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    let k = eye.kronecker(a) + a.kronecker(&eye);
    let rhs = -nalgebra::DVector::from_column_slice(q.as_slice());
    let v = k.lu().solve(&rhs).expect("non-singular");
    DMatrix::from_column_slice(n, n, v.as_slice())
}

#[test]
fn agrees_with_the_kronecker_solution_on_non_normal_matrices() {
    // a Jordan-like block with strong coupling, a rotation, and a repeated eigenvalue
    let cases = [
        dmatrix![-1.0, 50.0, 0.0; 0.0, -1.0, 50.0; 0.0, 0.0, -1.0],
        dmatrix![-0.5, 4.0, 0.0, 0.0; -4.0, -0.5, 1.0, 0.0; 0.0, 0.0, -2.0, 3.0; 0.0, 0.0, 0.0, -2.0],
        dmatrix![-3.0, 1.0; -1.0, -3.0],
    ];
    for a in cases {
        let n = a.nrows();
        let q = DMatrix::from_fn(n, n, |i, j| 1.0 / (1.0 + i as f64 + j as f64));
        let x = lyap(&a, &q).unwrap();
        let want = kronecker_lyap(&a, &q);
        assert!(rel_err(&x, &want) <= 1e-12, "{}", rel_err(&x, &want));
        let r = lyapchol(&a, &DMatrix::identity(n, n)).unwrap();
        let x_eye = lyap(&a, &DMatrix::identity(n, n)).unwrap();
        assert!(rel_err(&(r.transpose() * &r), &x_eye) <= 1e-12);
    }
}

#[test]
fn factor_of_a_singular_gramian() {
    // an uncontrollable mode: Wc has rank 1; the factor is still exact (no Cholesky of a
    // numerically indefinite matrix)
    let a = dmatrix![-1.0, 0.0; 0.0, -2.0];
    let b = dmatrix![1.0; 0.0];
    let r = lyapchol(&a, &b).unwrap();
    // to a couple of ulp (the Schur form and the square root each round once)
    assert!((r[(0, 0)] - 0.5f64.sqrt()).abs() <= 2.0 * f64::EPSILON);
    assert_eq!(r[(1, 1)], 0.0);
    let rd = dlyapchol(&(&a * 0.4), &b).unwrap();
    assert!((rd[(0, 0)] - (1.0f64 / 0.84).sqrt()).abs() <= 4.0 * f64::EPSILON);
}

#[test]
fn bad_input_is_an_error_naming_the_culprit() {
    let a = dmatrix![-1.0, 0.0; 0.0, -2.0];
    let e = lyap(&a, &DMatrix::identity(3, 3)).unwrap_err();
    assert!(
        matches!(e, Error::DimensionMismatch { .. }) && e.to_string().contains("Q"),
        "{e}"
    );
    let e = lyap(
        &dmatrix![-1.0, f64::NAN; 0.0, -1.0],
        &DMatrix::identity(2, 2),
    )
    .unwrap_err();
    assert!(matches!(e, Error::NonFinite { index: 1, .. }), "{e}");
    let e = lyap(&a, &dmatrix![1.0, 2.0; 0.0, 1.0]).unwrap_err();
    assert!(
        matches!(e, Error::NotSymmetric { .. }) && e.to_string().contains("Q"),
        "{e}"
    );
    let e = lyap(&dmatrix![0.0, 1.0; -1.0, 0.0], &DMatrix::identity(2, 2)).unwrap_err();
    assert!(matches!(e, Error::Singular { .. }), "{e}");
    let e = dlyap(&dmatrix![1.0, 0.0; 0.0, 0.5], &DMatrix::identity(2, 2)).unwrap_err();
    assert!(matches!(e, Error::Singular { .. }), "{e}");
    let e = sylvester(&a, &dmatrix![1.0], &dmatrix![1.0; 1.0]).unwrap_err();
    assert!(matches!(e, Error::Singular { .. }), "{e}");
    let e = sylvester(&a, &dmatrix![1.0], &dmatrix![1.0, 1.0]).unwrap_err();
    assert!(matches!(e, Error::DimensionMismatch { .. }), "{e}");
    let e = lyapchol(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0]).unwrap_err();
    assert!(matches!(e, Error::Unstable { .. }), "{e}");
    let e = dlyapchol(&dmatrix![1.0], &dmatrix![1.0]).unwrap_err();
    assert!(matches!(e, Error::Unstable { .. }), "{e}");
    // a Gramian of an unstable model (the maglev ball) names the unstable pole
    let ball = dynsys::models::maglev::Maglev::default()
        .linearized_at(0.01)
        .unwrap();
    let e = gram(&ball, Gramian::Controllability).unwrap_err();
    match e {
        Error::Unstable { pole, .. } => {
            assert!((pole.re - (9.80665f64 / 0.01).sqrt()).abs() < 1e-9)
        }
        other => panic!("{other}"),
    }
}

#[test]
fn extreme_magnitudes_give_errors_or_finite_answers_never_panics() {
    // entries near the overflow threshold: the answer is finite or an error
    let big = dmatrix![-1e300, 1e300; 0.0, -1e300];
    match lyap(&big, &DMatrix::identity(2, 2)) {
        Ok(x) => assert!(x.iter().all(|v| v.is_finite())),
        Err(e) => assert!(
            matches!(
                e,
                Error::NonFinite { .. } | Error::NotConverged { .. } | Error::Singular { .. }
            ),
            "{e}"
        ),
    }
    // a nearly singular equation: λ1 + λ2 = −1e-300 overflows the solution
    let near = dmatrix![1.0, 0.0; 0.0, -1.0 - 1e-15];
    match lyap(&near, &dmatrix![1.0, 1e300; 1e300, 1.0]) {
        Ok(x) => assert!(x.iter().all(|v| v.is_finite())),
        Err(e) => assert!(
            matches!(e, Error::NonFinite { .. } | Error::Singular { .. }),
            "{e}"
        ),
    }
    let tiny = dmatrix![-1e-300, 0.0; 0.0, -2e-300];
    let x = lyap(&tiny, &DMatrix::identity(2, 2));
    assert!(x.is_err() || x.unwrap().iter().all(|v| v.is_finite()));
}
