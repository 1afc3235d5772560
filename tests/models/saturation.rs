//! Saturation system of the supplementary example (4-S1 … 4-S9).

use dynsys::linearize::linearize;
use dynsys::models::saturation::{SaturationParams, SaturationSystem};
use dynsys::prelude::*;
use nalgebra::{DMatrix, dmatrix};
use num_dual::Dual64;
use proptest::prelude::*;

use crate::common::jacobians::{
    RICHARDSON_TOL, assert_close, assert_rel_eq, central_difference_a, f, richardson_jacobians,
};

#[test]
fn a_equals_k_at_the_origin_4_s9() {
    for k in [0.5, 1.0, 3.0, 40.0] {
        let s = SaturationSystem::new(SaturationParams { k }).unwrap();
        assert_eq!(s.linear_gain(0.0), k);
        let lin = s.linearized_at(0.0).unwrap();
        assert_eq!(lin.a(), &dmatrix![0.0, 1.0; k, 0.0]); // (4-S7) with a = K
        assert_eq!(lin.n_inputs(), 0);
    }
}

#[test]
fn exact_jacobian_at_the_kink_is_k_from_both_zeros() {
    // |x1| has a kink at 0 but u does not: one-sided derivatives are both K (4-S9), and the
    // crate's exact Jacobian of the model's equations and its closed form give K from +0 and -0
    let s = SaturationSystem::new(SaturationParams { k: 2.5 }).unwrap();
    for zero in [0.0f64, -0.0] {
        let exact = linearize(&s, &[zero, 0.0], &[]).unwrap();
        assert_eq!(exact.a(), &dmatrix![0.0, 1.0; 2.5, 0.0], "x1 = {zero:?}");
        assert_eq!(exact.b().ncols(), 0);
        let closed = s.linearized_at(zero).unwrap();
        assert_eq!(closed.a(), &dmatrix![0.0, 1.0; 2.5, 0.0], "x1 = {zero:?}");
        assert_eq!(s.nonlinearity(zero), 0.0);
    }
    // one-sided difference quotients from the right and the left tend to K
    for h in [1e-4f64, 1e-6, 1e-8] {
        let right = s.nonlinearity(h) / h;
        let left = s.nonlinearity(-h) / -h;
        assert!(
            (right - 2.5).abs() < 2.5 * 2.5 * h,
            "right quotient {right}"
        );
        assert!((left - 2.5).abs() < 2.5 * 2.5 * h, "left quotient {left}");
    }
}

#[test]
fn deep_in_saturation_a_vanishes() {
    let s = SaturationSystem::new(SaturationParams { k: 1.0 }).unwrap();
    // a = K e^{-K |x01|} (4-S8): the chapter's "a = 0" for large x01
    assert!(s.linear_gain(40.0) < 1e-17);
    assert!(s.linear_gain(-40.0) < 1e-17);
    let a = linearize(&s, &[40.0, 0.0], &[]).unwrap().a()[(1, 0)];
    assert!(a.abs() < 1e-17); // e^-40 = 4.2e-18
    // and the nonlinearity is saturated at ±1
    assert!((s.nonlinearity(40.0f64) - 1.0).abs() < 1e-15);
    assert!((s.nonlinearity(-40.0f64) + 1.0).abs() < 1e-15);
}

#[test]
fn nonlinearity_is_the_printed_formula_4_s3() {
    let s = SaturationSystem::new(SaturationParams { k: 1.7 }).unwrap();
    for x in [-3.0f64, -0.4, -1e-3, 1e-3, 0.2, 5.0] {
        let printed = (1.0 - (-1.7 * x.abs()).exp()) * x.signum();
        assert!((s.nonlinearity(x) - printed).abs() < 1e-15);
        let dx = f(&s, 0.0, &[x, 0.7], &[]);
        assert_eq!(dx[0], 0.7); // (4-S1)
        assert_eq!(dx[1], s.nonlinearity(x)); // (4-S2)
    }
}

#[test]
fn linearised_poles_are_plus_minus_sqrt_a() {
    let s = SaturationSystem::new(SaturationParams { k: 4.0 }).unwrap();
    let x01 = 0.3;
    let a = 4.0 * (-4.0f64 * 0.3).exp();
    let poles = s.linearized_at(x01).unwrap().poles().unwrap();
    let mut re: Vec<f64> = poles.iter().map(|p| p.re).collect();
    re.sort_by(f64::total_cmp);
    assert!((re[0] + a.sqrt()).abs() < 1e-12 && (re[1] - a.sqrt()).abs() < 1e-12);
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::CHEAP))]

    #[test]
    fn closed_form_is_4_s7_and_matches_central_differences(x1 in -20.0f64..20.0, x2 in -5.0f64..5.0, k in 0.1f64..10.0) {
        let s = SaturationSystem::new(SaturationParams { k }).unwrap();
        // (4-S7), (4-S8) written out here: A* = [[0, 1], [K e^{-K |x01|}, 0]], outputs the states
        let a = dmatrix![0.0, 1.0; k * (-k * x1.abs()).exp(), 0.0];
        let c = DMatrix::identity(2, 2);
        let lin = s.linearized_at(x1).unwrap();
        assert_rel_eq("A*", &a, lin.a(), 1e-14);
        assert_rel_eq("C", &c, lin.c(), 0.0);
        // the model's own equations, differentiated numerically, with steps that stay on one
        // side of the kink
        if x1.abs() > 1e-3 {
            let rj = richardson_jacobians(&s, 0.0, &[x1, x2], &[], &[0.1, 1.0]);
            assert_close("A* (Richardson)", &rj.a, lin.a(), RICHARDSON_TOL);
            assert_rel_eq("C (Richardson)", &rj.c, lin.c(), 0.0);
        }
        if x1.abs() > 1e-3 && k * x1.abs() < 10.0 {
            let fd = central_difference_a(&s, 0.0, &[x1, x2], &[], 1e-6);
            assert_rel_eq("A* (central differences)", &fd, lin.a(), 1e-6);
        }
    }

    #[test]
    fn nonlinearity_is_odd_bounded_and_increasing(x in 0.0f64..30.0, dx in 1e-6f64..1.0, k in 0.1f64..10.0) {
        let s = SaturationSystem::new(SaturationParams { k }).unwrap();
        prop_assert_eq!(s.nonlinearity(-x), -s.nonlinearity(x));
        prop_assert!(s.nonlinearity(x).abs() <= 1.0);
        prop_assert!(s.nonlinearity(x + dx) >= s.nonlinearity(x));
        // its slope is the linear gain a(x)
        let slope = s.nonlinearity(Dual64::new(x, 1.0)).eps;
        prop_assert!((slope - s.linear_gain(x)).abs() <= 1e-14 * k);
    }
}

#[test]
fn bad_k_is_rejected() {
    for k in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = SaturationSystem::new(SaturationParams { k }).unwrap_err();
        assert!(matches!(err, Error::InvalidParameter { .. }));
        assert!(err.to_string().contains("saturation constant K"), "{err}");
    }
    assert!(SaturationSystem::default().linearized_at(f64::NAN).is_err());
    let dx = f(&SaturationSystem::default(), 0.0, &[f64::NAN, 0.0], &[]);
    assert!(dx[1].is_nan());
}

/// `H = x2^2 / 2 - U(x1)`, `U(x1) = |x1| - (1 - e^{-K |x1|}) / K` (the integral of u from 0):
/// conserved, since `d/dt x2^2/2 = x2 u(x1) = d/dt U(x1)`.
fn invariant(k: f64, x1: f64, x2: f64) -> f64 {
    0.5 * x2 * x2 - (x1.abs() - (1.0 - (-k * x1.abs()).exp()) / k)
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::CHEAP))]

    #[test]
    fn the_flow_is_tangent_to_the_level_sets_of_h(
        x1 in -10.0f64..10.0, x2 in -5.0f64..5.0, k in 0.1f64..10.0,
    ) {
        let s = SaturationSystem::new(SaturationParams { k }).unwrap();
        let dx = f(&s, 0.0, &[x1, x2], &[]);
        // dH/dx1 = -u(x1) (written from the formula of U, independently of the model), dH/dx2 = x2
        let dh1 = -(1.0 - (-k * x1.abs()).exp()) * x1.signum();
        let rate = dh1 * dx[0] + x2 * dx[1];
        prop_assert!(rate.abs() <= 1e-14 * (dh1 * dx[0]).abs().max(1e-300));
    }
}

#[test]
fn rk4_run_conserves_h() {
    let k = 2.0;
    let s = SaturationSystem::new(SaturationParams { k }).unwrap();
    let x0 = [0.0, 0.5]; // leaves the origin, which is a saddle of the printed equations
    let r = Rk4::new(1e-3)
        .unwrap()
        .forced_response(&s, &dynsys::sim::Zero(0), &x0, 3.0)
        .unwrap();
    let h0 = invariant(k, x0[0], x0[1]);
    for (a, b) in r.state(0).iter().zip(r.state(1)) {
        assert!((invariant(k, *a, *b) - h0).abs() < 1e-9, "H drifted");
    }
    assert!(*r.state(0).last().unwrap() > 1.0, "the saddle repels");
}
