//! Pole placement against python-control 0.10.2 (`place` = scipy's `place_poles` YT, `acker`;
//! `tests/data/design.json`, made by `tests/data/gen_design.py`), closed forms, and the errors
//! for what cannot be placed.

use crate::common::json::{cplx, matrix, parse, rel_err};
use dynsys::design::{acker, place};
use dynsys::prelude::*;
use dynsys::structure::controllable_staircase;
use nalgebra::dmatrix;
use serde_json::Value;

/// Single-input gains are unique: ours (Ackermann in Hessenberg coordinates) agree with
/// python-control's to 1e-9 relative (the target).
const GAIN_TOL: f64 = 1e-9;

/// Multi-input gains are not unique (the robust method chooses the eigenvectors); the
/// closed-loop poles are, to 1e-8 relative to the largest (the target).
const POLE_TOL: f64 = 1e-8;

fn data() -> Value {
    parse(include_str!("../data/design.json"))
}

fn poles_of(v: &Value) -> Vec<Complex64> {
    v.as_array().unwrap().iter().map(cplx).collect()
}

fn closed_loop_poles(a: &DMatrix<f64>, b: &DMatrix<f64>, k: &DMatrix<f64>) -> Vec<Complex64> {
    let n = a.nrows();
    StateSpace::new(
        a - b * k,
        b.clone(),
        DMatrix::zeros(1, n),
        DMatrix::zeros(1, b.ncols()),
    )
    .unwrap()
    .poles()
    .unwrap()
}

/// Largest distance from a requested pole to the nearest unused computed one, relative to the
/// largest requested magnitude.
fn pole_error(got: &[Complex64], want: &[Complex64]) -> f64 {
    let scale = want.iter().fold(1.0f64, |m, p| m.max(p.norm()));
    let mut used = vec![false; got.len()];
    let mut worst = 0.0f64;
    for w in want {
        let (i, d) = got
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, g)| (i, (g - w).norm()))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        used[i] = true;
        worst = worst.max(d / scale);
    }
    worst
}

#[test]
fn single_input_gains_match_python_control() {
    let d = data();
    for case in d["siso_place"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (a, b) = (matrix(&case["A"]), matrix(&case["B"]));
        let want = poles_of(&case["poles"]);
        let k_place = place(&a, &b, &want).unwrap();
        let k_acker = acker(&a, &b, &want).unwrap();
        let e_place = rel_err(&k_place, &matrix(&case["K_place"]));
        let e_acker = rel_err(&k_acker, &matrix(&case["K_acker"]));
        let e_poles = pole_error(&closed_loop_poles(&a, &b, &k_acker), &want);
        println!(
            "{name}: K = {:?}; vs python-control place {e_place:.1e}, acker {e_acker:.1e}; \
             closed-loop poles {e_poles:.1e}",
            k_acker.as_slice()
        );
        assert!(e_place <= GAIN_TOL, "{name}: {e_place:e}");
        assert!(e_acker <= GAIN_TOL, "{name}: {e_acker:e}");
        assert!(e_poles <= POLE_TOL, "{name}: {e_poles:e}");
    }
}

#[test]
fn multi_input_poles_are_placed() {
    let d = data();
    for (k, case) in d["mimo_place"].as_array().unwrap().iter().enumerate() {
        let (a, b) = (matrix(&case["A"]), matrix(&case["B"]));
        let want = poles_of(&case["poles"]);
        let gain = place(&a, &b, &want).unwrap();
        let got = closed_loop_poles(&a, &b, &gain);
        let err = pole_error(&got, &want);
        let theirs = pole_error(&poles_of(&case["closed_loop_poles_python_control"]), &want);
        let kpc = matrix(&case["K_python_control"]);
        println!(
            "place case {k} ({}x{}): closed-loop poles {err:.1e} (python-control {theirs:.1e}); \
             ‖K‖ {:.3e} (python-control {:.3e}), K differs by {:.1e}",
            a.nrows(),
            b.ncols(),
            gain.norm(),
            kpc.norm(),
            rel_err(&gain, &kpc)
        );
        assert!(err <= POLE_TOL, "case {k}: {err:e}");
    }
}

#[test]
fn ackermann_closed_forms() {
    // the fin servo with La neglected (4-S-2), x = (θ, θ'), θ'' = −361.2 θ' + 4500 u:
    // A − b K has s² + (361.2 + 4500 k₂) s + 4500 k₁, so poles at −100 ± 100j
    // (s² + 200 s + 20000) need K = [20000/4500, (200 − 361.2)/4500]
    let a = dmatrix![0.0, 1.0; 0.0, -361.2];
    let b = dmatrix![0.0; 4500.0];
    let want = [
        Complex64::new(-100.0, 100.0),
        Complex64::new(-100.0, -100.0),
    ];
    let k = acker(&a, &b, &want).unwrap();
    let exact = dmatrix![20000.0 / 4500.0, (200.0 - 361.2) / 4500.0];
    assert!(rel_err(&k, &exact) < 1e-14, "{k}");
    // a triple pole on a chain of integrators: K = [p³, 3p², 3p] for (s + p)³
    let a = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; 0.0, 0.0, 0.0];
    let b = dmatrix![0.0; 0.0; 1.0];
    let k = place(&a, &b, &[Complex64::new(-2.0, 0.0); 3]).unwrap();
    assert!(rel_err(&k, &dmatrix![8.0, 12.0, 6.0]) < 1e-14, "{k}");
}

#[test]
fn full_row_rank_b_and_rank_deficient_b() {
    // B square and invertible: A − B K = the real block-diagonal form of the poles
    let a = dmatrix![1.0, 2.0; 3.0, 4.0];
    let b = dmatrix![1.0, 0.0; 1.0, 1.0];
    let want = [Complex64::new(-1.0, 2.0), Complex64::new(-1.0, -2.0)];
    let k = place(&a, &b, &want).unwrap();
    assert!(pole_error(&closed_loop_poles(&a, &b, &k), &want) < 1e-14);
    // B with two equal columns (rank 1 of 2): single-input freedom, still placeable
    let a = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; -1.0, -2.0, -3.0];
    let b = dmatrix![0.0, 0.0; 0.0, 0.0; 1.0, 1.0];
    let want = [-1.0, -2.0, -4.0].map(|p| Complex64::new(p, 0.0));
    let k = place(&a, &b, &want).unwrap();
    assert!(pole_error(&closed_loop_poles(&a, &b, &k), &want) < 1e-12);
}

#[test]
fn what_cannot_be_placed_is_a_clear_error() {
    // an uncontrollable mode (the second state is not driven and not coupled)
    let a = dmatrix![-1.0, 0.0; 0.0, 2.0];
    let b = dmatrix![1.0; 0.0];
    let want = [Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)];
    for e in [
        place(&a, &b, &want).unwrap_err(),
        acker(&a, &b, &want).unwrap_err(),
    ] {
        match &e {
            Error::Uncontrollable { pole, .. } => assert_eq!(pole.re, 2.0, "{e}"),
            other => panic!("{other}"),
        }
    }
    let b2 = dmatrix![1.0, 0.0; 0.0, 0.0];
    assert!(matches!(
        place(&a, &b2, &want),
        Err(Error::Uncontrollable { .. })
    ));
    assert_eq!(controllable_staircase(&a, &b2).unwrap().n_controllable, 1);
    // a pole repeated more often than rank B
    let a3 = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; 1.0, 2.0, 3.0];
    let b3 = dmatrix![0.0, 1.0; 1.0, 0.0; 0.0, 1.0];
    let e = place(&a3, &b3, &[Complex64::new(-1.0, 0.0); 3]).unwrap_err();
    assert!(
        matches!(e, Error::Invalid { .. }) && e.to_string().contains("rank B"),
        "{e}"
    );
    // wrong count, unpaired complex pole, non-finite pole, acker with two inputs
    let e = place(&a3, &b3, &[Complex64::new(-1.0, 0.0)]).unwrap_err();
    assert!(matches!(e, Error::DimensionMismatch { .. }), "{e}");
    let e = acker(
        &dmatrix![0.0, 1.0; 0.0, 0.0],
        &dmatrix![0.0; 1.0],
        &[Complex64::new(-1.0, 1.0), Complex64::new(-2.0, 0.0)],
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::Invalid { .. }) && e.to_string().contains("conjugate"),
        "{e}"
    );
    let e = place(
        &a,
        &dmatrix![1.0; 1.0],
        &[Complex64::new(f64::NAN, 0.0), Complex64::new(-1.0, 0.0)],
    )
    .unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
    let e = acker(&a3, &b3, &[Complex64::new(-1.0, 0.0); 3]).unwrap_err();
    assert!(
        matches!(e, Error::Invalid { .. }) && e.to_string().contains("single input"),
        "{e}"
    );
}

#[test]
fn extreme_poles_give_errors_or_finite_gains_never_panics() {
    let a = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; 1.0, 2.0, 3.0];
    let b1 = dmatrix![0.0; 0.0; 1.0];
    let b2 = dmatrix![0.0, 1.0; 1.0, 0.0; 0.0, 1.0];
    for scale in [1e-300, 1e150, 1e300] {
        let want = [-1.0, -2.0, -3.0].map(|p| Complex64::new(p * scale, 0.0));
        for b in [&b1, &b2] {
            match place(&a, b, &want) {
                Ok(k) => assert!(k.iter().all(|v| v.is_finite())),
                Err(e) => assert!(!e.to_string().is_empty()),
            }
        }
    }
}
