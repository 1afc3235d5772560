//! Bad input to the linearisation functions: each a clear `Err` naming the culprit, never a
//! panic.
use dynsys::Error;
use dynsys::linearize::{
    Ltv, check_jacobians, compare_linear, linearize, linearize_at, linearize_numeric,
    linearize_trajectory, taylor,
};
use dynsys::models::maglev::Maglev;
use dynsys::models::nonlinear_examples::InverseSquareSystem;
use dynsys::models::saturation::{SaturationParams, SaturationSystem};
use dynsys::prelude::*;
use dynsys::sim::{Rk4Work, Zero};

use crate::common::nl_models::*;
use nalgebra::{DMatrix, dmatrix};
use num_dual::DualNum;

#[test]
fn wrong_lengths_of_the_operating_point() {
    let ball = Maglev::default();
    let e = linearize(&ball, &[0.01, 0.0], &[0.0]).unwrap_err();
    assert!(
        matches!(
            e,
            Error::LengthMismatch {
                expected: 3,
                found: 2,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("x0"), "{e}");
    let e = linearize(&ball, &[0.01, 0.0, 0.07], &[]).unwrap_err();
    assert!(matches!(
        e,
        Error::LengthMismatch {
            expected: 1,
            found: 0,
            ..
        }
    ));
    assert!(e.to_string().contains("u0"), "{e}");
    assert!(check_jacobians(&ball, &[0.01], &[0.0]).is_err());
}

#[test]
fn non_finite_points() {
    let p = pendulum();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = linearize(&p, &[0.0, bad], &[0.0]).unwrap_err();
        assert!(matches!(e, Error::NonFinite { index: 1, .. }), "{e}");
        let e = linearize(&p, &[0.0, 0.0], &[bad]).unwrap_err();
        assert!(matches!(e, Error::NonFinite { index: 0, .. }), "{e}");
        assert!(linearize_at(&p, bad, &[0.0, 0.0], &[0.0]).is_err());
        let f = |x: &[f64], _u: &[f64], dx: &mut [f64]| dx[0] = x[0];
        assert!(matches!(
            linearize_numeric(f, &[bad], &[]),
            Err(Error::NonFinite { .. })
        ));
        assert!(taylor(|x| x.sin(), bad).is_err());
    }
}

#[test]
fn non_finite_f_at_the_point() {
    // 1/x at x = 0: f itself is infinite
    let e = linearize(&Reciprocal, &[0.0], &[]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
    assert!(e.to_string().contains("f(t, x0, u0)"), "{e}");
    let f = |x: &[f64], _u: &[f64], dx: &mut [f64]| dx[0] = 1.0 / x[0];
    assert!(matches!(
        linearize_numeric(f, &[0.0], &[]),
        Err(Error::NonFinite { .. })
    ));
}

#[test]
fn non_finite_jacobian_at_the_kink_names_the_entry() {
    // |x1| written as sqrt(x1²): the derivative is 0/0 at x1 = 0
    let e = linearize(&SaturationSqrt { k: 2.0 }, &[0.0, 0.0], &[]).unwrap_err();
    match &e {
        Error::NonFiniteEntry {
            what,
            row,
            column,
            value,
        } => {
            assert!(what.contains("A*"), "{what}");
            assert!(e.to_string().contains("entry (1, 0)"), "{e}");
            assert_eq!((*row, *column), (1, 0));
            assert!(value.is_nan());
        }
        other => panic!("expected NonFiniteEntry, got {other}"),
    }
    // a step away from the kink it is fine
    assert!(linearize(&SaturationSqrt { k: 2.0 }, &[1e-3, 0.0], &[]).is_ok());
    // sqrt at 0 in a Taylor expansion: the derivative is infinite
    let e = taylor(|x| x.sqrt(), 0.0).unwrap_err();
    assert!(e.to_string().contains("c_1"), "{e}");
}

#[test]
fn check_mode_flags_the_literal_saturation_at_its_kink() {
    // (1 - e^{-K|x1|}) sgn x1 written with abs and signum: num-dual's abs and signum branch
    // on the sign bit of the real part, and signum(±0) = 0. At x1 = +0.0 AD happens to give K;
    // at x1 = -0.0 it gives a = 0 while the function's slope is K (4-S9). The check reports
    // the mismatch at A[1, 0]. The branch-wise model gives K at both zeros.
    let k = 2.0;
    let plus = check_jacobians(&SaturationLiteral { k }, &[0.0, 0.0], &[]).unwrap();
    assert_eq!(plus.exact.a()[(1, 0)], k);
    let lit = check_jacobians(&SaturationLiteral { k }, &[-0.0, 0.0], &[]).unwrap();
    let w = lit.worst.unwrap();
    assert_eq!((w.matrix, w.row, w.col), ('A', 1, 0));
    assert_eq!(w.exact, 0.0);
    assert!((w.numeric - k).abs() < 1e-4, "{}", w.numeric);
    assert!(!lit.agrees(1e-3));
    let neg0 = linearize(
        &SaturationSystem::new(SaturationParams { k }).unwrap(),
        &[-0.0, 0.0],
        &[],
    )
    .unwrap();
    assert_eq!(neg0.a()[(1, 0)], k);
    let good = check_jacobians(
        &SaturationSystem::new(SaturationParams { k }).unwrap(),
        &[0.0, 0.0],
        &[],
    )
    .unwrap();
    assert_eq!(good.exact.a()[(1, 0)], k);
    // the central difference straddles the kink: off by about K² h / 2
    assert!(good.agrees(1e-4) && !good.agrees(1e-8));
    // away from the kink both forms agree with the differences
    let away = check_jacobians(&SaturationLiteral { k }, &[0.4, 0.0], &[]).unwrap();
    assert!(away.agrees(1e-9));
}

#[test]
fn bad_time_varying_models() {
    let a = vec![dmatrix![0.0]; 2];
    let b = vec![dmatrix![1.0]; 2];
    let c = vec![dmatrix![1.0]; 2];
    let d = vec![dmatrix![0.0]; 2];
    assert!(matches!(
        Ltv::new(vec![], vec![], vec![], vec![], vec![]),
        Err(Error::Empty { .. })
    ));
    assert!(matches!(
        Ltv::new(vec![0.0, 0.0], a.clone(), b.clone(), c.clone(), d.clone()),
        Err(Error::Invalid { .. })
    ));
    assert!(matches!(
        Ltv::new(
            vec![0.0, f64::NAN],
            a.clone(),
            b.clone(),
            c.clone(),
            d.clone()
        ),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        Ltv::new(vec![0.0], a.clone(), b.clone(), c.clone(), d.clone()),
        Err(Error::LengthMismatch { .. })
    ));
    let wrong = vec![dmatrix![0.0], dmatrix![0.0, 1.0; 2.0, 3.0]];
    let e = Ltv::new(vec![0.0, 1.0], wrong, b.clone(), c.clone(), d.clone()).unwrap_err();
    assert!(e.to_string().contains("sample 1"), "{e}");
    let nan = vec![dmatrix![0.0], dmatrix![f64::NAN]];
    assert!(matches!(
        Ltv::new(vec![0.0, 1.0], nan, b.clone(), c.clone(), d.clone()),
        Err(Error::NonFiniteEntry { .. })
    ));
    let ltv = Ltv::new(vec![0.0, 1.0], a, b, c, d).unwrap();
    assert!(matches!(ltv.at(1.5), Err(Error::InvalidParameter { .. })));
    assert!(matches!(
        ltv.at(f64::NAN),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(ltv.sample(2), Err(Error::IndexOutOfRange { .. })));
    let sim = Rk4::new(0.1).unwrap();
    assert!(ltv.simulate(&sim, &|_t: f64| 0.0, &[0.0], 2.0).is_err());
    assert!(
        ltv.simulate(&sim, &|_t: f64| 0.0, &[0.0, 1.0], 1.0)
            .is_err()
    );
}

#[test]
fn bad_trajectory_requests() {
    let sim = Rk4::new(0.01).unwrap();
    // wrong initial-state length, wrong input width, negative end time
    assert!(linearize_trajectory(&InverseSquareSystem, &sim, &|_t: f64| 0.0, &[1.0], 1.0).is_err());
    assert!(linearize_trajectory(&InverseSquareSystem, &sim, &Zero(2), &[1.0, 1.0], 1.0).is_err());
    assert!(
        linearize_trajectory(
            &InverseSquareSystem,
            &sim,
            &|_t: f64| 0.0,
            &[1.0, 1.0],
            -1.0
        )
        .is_err()
    );
    // a nominal input that is not finite
    let e = linearize_trajectory(
        &InverseSquareSystem,
        &sim,
        &|t: f64| if t > 0.5 { f64::NAN } else { 0.0 },
        &[1.0, 1.0],
        1.0,
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::NonFinite { .. } | Error::Diverged { .. }),
        "{e}"
    );
    // Example 4-9-3 started at x2 = 0: 1/x2² is infinite at once
    let e = linearize_trajectory(&InverseSquareSystem, &sim, &|_t: f64| 0.0, &[1.0, 0.0], 1.0)
        .unwrap_err();
    assert!(
        matches!(e, Error::Diverged { .. } | Error::NonFinite { .. }),
        "{e}"
    );
}

#[test]
fn bad_step_and_comparison_arguments() {
    let mut work = Rk4Work::new(2);
    let e = Rk4::step(
        &InverseSquareSystem,
        0.0,
        0.1,
        &mut [1.0],
        &[0.0],
        &[0.0],
        &[0.0],
        &mut work,
    )
    .unwrap_err();
    assert!(matches!(e, Error::LengthMismatch { .. }));
    let e = Rk4::step(
        &InverseSquareSystem,
        0.0,
        0.1,
        &mut [1.0, 1.0],
        &[0.0],
        &[],
        &[0.0],
        &mut work,
    )
    .unwrap_err();
    assert!(e.to_string().contains("um"), "{e}");
    let mut small = Rk4Work::new(1);
    let e = Rk4::step(
        &InverseSquareSystem,
        0.0,
        0.1,
        &mut [1.0, 1.0],
        &[0.0],
        &[0.0],
        &[0.0],
        &mut small,
    )
    .unwrap_err();
    assert!(e.to_string().contains("work"), "{e}");
    let p = pendulum();
    let sim = Rk4::new(0.01).unwrap();
    assert!(compare_linear(&p, &sim, &[0.0, 0.0], &[0.0], &[0.1], &Zero(1), 1.0).is_err());
    assert!(compare_linear(&p, &sim, &[0.0, 0.0], &[0.0], &[0.1, 0.0], &Zero(2), 1.0).is_err());
    assert!(
        compare_linear(
            &p,
            &sim,
            &[0.0, 0.0],
            &[0.0],
            &[f64::NAN, 0.0],
            &Zero(1),
            1.0
        )
        .is_err()
    );
    assert!(compare_linear(&p, &sim, &[0.0], &[0.0], &[0.1, 0.0], &Zero(1), 1.0).is_err());
    let lin = linearize(&p, &[0.0, 0.0], &[0.0]).unwrap();
    assert!(lin.predict_derivative(&[0.0], &[0.0]).is_err());
    assert!(lin.predict_derivative(&[0.0, 0.0], &[]).is_err());
    let _ = DMatrix::<f64>::zeros(1, 1);
}

// ------------------------------------------------------------------------------------------
// Deliberately bad ways of writing the chapter's models, which the library (rightly) does not
// have: the saturation of `dynsys::models::saturation` written with `abs`/`signum` and with
// sqrt(x1²) instead of its branch-wise form, and a right-hand side that is infinite at the
// operating point. The tests above need them to show what linearize reports for such code.

/// The saturation written literally as (1 − e^{−K|x1|}) · sgn x1 with `abs` and `signum`.
struct SaturationLiteral {
    k: f64,
}

impl Dynamics for SaturationLiteral {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
        dx[0] = x[1];
        dx[1] = (T::from(1.0) - (-(x[0].abs() * self.k)).exp()) * x[0].signum();
    }
}

/// The saturation with |x1| written as sqrt(x1²): its derivative is 0/0 at x1 = 0.
struct SaturationSqrt {
    k: f64,
}

impl Dynamics for SaturationSqrt {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
        dx[0] = x[1];
        let abs = (x[0] * x[0]).sqrt();
        dx[1] = T::from(1.0) - (-(abs * self.k)).exp();
    }
}

/// x' = 1/x: f itself is infinite at x = 0.
struct Reciprocal;

impl Dynamics for Reciprocal {
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
        dx[0] = x[0].recip();
    }
}

/// `equilibrium` of x' = 1/x returned `Ok(x = 4.4e12)`: |f| = 2.3e-13 passed the absolute
/// tolerance while every Newton step doubled x. No root: an error saying so.
#[test]
fn a_point_where_f_only_becomes_small_is_no_equilibrium() {
    use dynsys::linearize::{Unknown, equilibrium};
    let e = equilibrium(&Reciprocal, &[1.0], &[], &[Unknown::State(0)]).unwrap_err();
    assert!(matches!(e, Error::NotConverged { .. }), "{e}");
    assert!(e.to_string().contains("no equilibrium"), "{e}");
    // a true root is still found, to rounding: x' = 1e6 (x − 2) scaled up, f of order 1e6
    struct Big;
    impl Dynamics for Big {
        fn n_states(&self) -> usize {
            1
        }
        fn n_inputs(&self) -> usize {
            0
        }
        fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
            dx[0] = (x[0] * x[0] - T::from(4.0)) * T::from(1e6);
        }
    }
    let eq = equilibrium(&Big, &[100.0], &[], &[Unknown::State(0)]).unwrap();
    assert!(
        (eq.state[0] - 2.0).abs() <= 4.0 * f64::EPSILON,
        "{}",
        eq.state[0]
    );
}
