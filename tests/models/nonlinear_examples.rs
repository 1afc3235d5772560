//! The example system (4-230), (4-231) and Example 4-9-3 (4-266 … 4-275).

use dynsys::models::nonlinear_examples::{InverseSquareSystem, QuadraticSystem};
use dynsys::prelude::*;
use nalgebra::{DMatrix, dmatrix};
use proptest::prelude::*;

use crate::common::jacobians::{
    RICHARDSON_TOL, assert_close, assert_rel_eq, central_difference_a, f, richardson_jacobians,
};

#[test]
fn system_4_230_is_the_printed_equations() {
    for (x1, x2, r) in [(1.0, 2.0, 3.0), (-0.5, 0.25, -1.0)] {
        let dx = f(&QuadraticSystem, 0.0, &[x1, x2], &[r]);
        assert_eq!(dx, vec![x1 + x2 * x2, x1 + r]);
    }
}

#[test]
fn system_4_230_equilibria() {
    for r0 in [0.0, 0.5, 4.0] {
        let eqs = QuadraticSystem.equilibria(r0).unwrap();
        assert_eq!(eqs.len(), if r0 == 0.0 { 1 } else { 2 });
        for x0 in eqs {
            let dx = f(&QuadraticSystem, 0.0, &x0, &[r0]);
            assert!(dx.iter().all(|v| v.abs() < 1e-15), "{dx:?}");
        }
    }
    assert!(QuadraticSystem.equilibria(-1.0).unwrap().is_empty());
    assert!(QuadraticSystem.equilibria(f64::NAN).is_err());
    // at (-4, 2), r0 = 4: A* = [[1, 4], [1, 0]], eigenvalues (1 ± sqrt(17)) / 2
    let lin = QuadraticSystem.linearized_at(&[-4.0, 2.0]).unwrap();
    assert_eq!(lin.a(), &dmatrix![1.0, 4.0; 1.0, 0.0]);
    assert_eq!(lin.b(), &dmatrix![0.0; 1.0]);
    let mut re: Vec<f64> = lin.poles().unwrap().iter().map(|p| p.re).collect();
    re.sort_by(f64::total_cmp);
    let s17 = 17f64.sqrt();
    assert!((re[0] - (1.0 - s17) / 2.0).abs() < 1e-12);
    assert!((re[1] - (1.0 + s17) / 2.0).abs() < 1e-12);
}

#[test]
fn nominal_trajectory_solves_example_4_9_3() {
    // (4-268) … (4-271): x(0) = (1, 1), u = 0 gives x01 = 1 - t, x02 = 1
    assert_eq!(
        InverseSquareSystem.nominal_trajectory(0.0),
        InverseSquareSystem::INITIAL_STATE
    );
    for t in [0.0, 0.3, 0.9, 2.0] {
        let x0 = InverseSquareSystem.nominal_trajectory(t);
        assert_eq!(x0, [1.0 - t, 1.0]);
        // d/dt (1 - t, 1) = (-1, 0) = f(x0(t), 0)
        let dx = f(
            &InverseSquareSystem,
            t,
            &x0,
            &[InverseSquareSystem::NOMINAL_INPUT],
        );
        assert_eq!(dx, vec![-1.0, 0.0]);
    }
}

#[test]
fn example_4_9_3_jacobians_on_the_trajectory_are_4_275() {
    for t in [0.0, 0.25, 0.5, 1.0, 1.5] {
        let (a, b) = InverseSquareSystem.nominal_jacobians(t);
        assert_eq!(a, dmatrix![0.0, 2.0; 0.0, 0.0]); // (4-275)
        assert_eq!(b, dmatrix![0.0; 1.0 - t]);
        let x0 = InverseSquareSystem.nominal_trajectory(t);
        // the model's equations along the trajectory, differentiated numerically
        let fd = richardson_jacobians(&InverseSquareSystem, t, &x0, &[0.0], &[1.0; 3]);
        assert_close("A*(t)", &fd.a, &a, RICHARDSON_TOL);
        assert_close("B*(t)", &fd.b, &b, RICHARDSON_TOL);
        let ss = InverseSquareSystem.linearized_on_nominal(t).unwrap();
        assert_eq!((ss.a(), ss.b()), (&a, &b));
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(64))]

    #[test]
    fn system_4_230_jacobian_matches_closed_form(
        x1 in -5.0f64..5.0, x2 in -5.0f64..5.0, r in -5.0f64..5.0,
    ) {
        // by (4-239), (4-240), written out here: A* = [[1, 2 x02], [1, 0]], B* = [[0], [1]],
        // outputs the states
        let (a, b) = (dmatrix![1.0, 2.0 * x2; 1.0, 0.0], dmatrix![0.0; 1.0]);
        let (c, d) = (DMatrix::identity(2, 2), DMatrix::zeros(2, 1));
        let lin = QuadraticSystem.linearized_at(&[x1, x2]).unwrap();
        assert_rel_eq("A*", &a, lin.a(), 1e-14);
        assert_rel_eq("B*", &b, lin.b(), 1e-14);
        assert_rel_eq("C", &c, lin.c(), 0.0);
        assert_rel_eq("D", &d, lin.d(), 0.0);
        // the model's equations, differentiated numerically (f is quadratic: central
        // differences are exact but for rounding); the outputs are the states, so C and D come
        // out exact
        let fd = richardson_jacobians(&QuadraticSystem, 0.0, &[x1, x2], &[r], &[1.0; 3]);
        assert_close("A* (Richardson)", &fd.a, &a, RICHARDSON_TOL);
        assert_close("B* (Richardson)", &fd.b, &b, RICHARDSON_TOL);
        assert_rel_eq("C (Richardson)", &fd.c, &c, 0.0);
        assert_rel_eq("D (Richardson)", &fd.d, &d, 0.0);
    }

    #[test]
    fn example_4_9_3_general_jacobians_are_4_272(
        x1 in -3.0f64..3.0, x2 in 0.2f64..3.0, u in -2.0f64..2.0, neg in proptest::bool::ANY,
    ) {
        let x2 = if neg { -x2 } else { x2 };
        let (a, b) = InverseSquareSystem.jacobians_at(&[x1, x2], u).unwrap();
        // (4-272): df1/dx2 = 2 / x2^3, df2/dx1 = u, df2/du = x1
        prop_assert_eq!(a[(0, 0)], 0.0);
        prop_assert!((a[(0, 1)] - 2.0 / x2.powi(3)).abs() <= 1e-14 * a[(0, 1)].abs());
        prop_assert_eq!((a[(1, 0)], a[(1, 1)], b[(0, 0)], b[(1, 0)]), (u, 0.0, 0.0, x1));
        // the model's equations, differentiated numerically (|x2| >= 0.2, so its step is
        // 1e-3 |x2|)
        let rj = richardson_jacobians(&InverseSquareSystem, 0.0, &[x1, x2], &[u], &[1.0, 0.1, 1.0]);
        assert_close("A* (Richardson)", &rj.a, &a, RICHARDSON_TOL);
        assert_close("B* (Richardson)", &rj.b, &b, RICHARDSON_TOL);
        let fd = central_difference_a(&InverseSquareSystem, 0.0, &[x1, x2], &[u], 1e-6);
        assert_rel_eq("A* (central differences)", &fd, &a, 1e-6);
    }
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    assert!(matches!(
        QuadraticSystem.linearized_at(&[1.0]).unwrap_err(),
        Error::LengthMismatch { .. }
    ));
    assert!(QuadraticSystem.linearized_at(&[1.0, f64::NAN]).is_err());
    let err = InverseSquareSystem
        .jacobians_at(&[1.0, 0.0], 0.0)
        .unwrap_err();
    assert!(err.to_string().contains("x2 = 0"), "{err}");
    assert!(
        InverseSquareSystem
            .jacobians_at(&[1.0, 1.0, 1.0], 0.0)
            .is_err()
    );
    assert!(
        InverseSquareSystem
            .jacobians_at(&[1.0, 1.0], f64::NAN)
            .is_err()
    );
    assert!(
        InverseSquareSystem
            .linearized_on_nominal(f64::INFINITY)
            .is_err()
    );
    // the model itself returns a non-finite value at x2 = 0 instead of panicking
    let dx = f(&InverseSquareSystem, 0.0, &[1.0, 0.0], &[0.0]);
    assert!(!dx[0].is_finite());
}

#[test]
fn rk4_from_the_initial_state_follows_the_nominal_trajectory() {
    let r = Rk4::new(1e-3)
        .unwrap()
        .forced_response(
            &InverseSquareSystem,
            &|_t: f64| 0.0,
            &InverseSquareSystem::INITIAL_STATE,
            0.9,
        )
        .unwrap();
    for (k, &t) in r.times().iter().enumerate() {
        let want = InverseSquareSystem.nominal_trajectory(t);
        assert!((r.state(0)[k] - want[0]).abs() < 1e-12, "t = {t}");
        assert_eq!(r.state(1)[k], want[1]);
    }
}

#[test]
fn small_input_perturbation_follows_the_time_varying_linearisation() {
    // u = eps: x2' = eps x1 ~ eps (1 - t) to first order, so dx2(t) = eps (t - t^2 / 2), and
    // dx1' = 2 dx2 gives dx1(t) = eps (t^2 - t^3 / 3): the solution of (4-275)
    let eps = 1e-6;
    let r = Rk4::new(1e-3)
        .unwrap()
        .forced_response(
            &InverseSquareSystem,
            &|_t: f64| eps,
            &InverseSquareSystem::INITIAL_STATE,
            0.8,
        )
        .unwrap();
    for (k, &t) in r.times().iter().enumerate() {
        let x0 = InverseSquareSystem.nominal_trajectory(t);
        let (d1, d2) = (r.state(0)[k] - x0[0], r.state(1)[k] - x0[1]);
        let (w1, w2) = (eps * (t * t - t.powi(3) / 3.0), eps * (t - t * t / 2.0));
        assert!((d1 - w1).abs() < 1e-10, "t = {t}: {d1} vs {w1}");
        assert!((d2 - w2).abs() < 1e-10, "t = {t}: {d2} vs {w2}");
    }
}
