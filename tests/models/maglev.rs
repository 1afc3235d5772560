//! Magnetic-levitation ball of Example 4-9-4 (4-276 … 4-286).

use dynsys::models::maglev::{Maglev, MaglevParams};
use dynsys::models::pendulum::STANDARD_GRAVITY;
use dynsys::prelude::*;
use nalgebra::DMatrix;
use proptest::prelude::*;

use crate::common::jacobians::{
    RICHARDSON_TOL, assert_close, assert_rel_eq, central_difference_a, f, richardson_jacobians,
};

fn ball(m: f64, r: f64, l: f64) -> Maglev {
    Maglev::new(MaglevParams {
        m,
        g: STANDARD_GRAVITY,
        r,
        l,
    })
    .unwrap()
}

#[test]
fn state_equations_are_4_278_to_4_280() {
    let b = ball(0.2, 4.0, 0.1);
    let (y, v, i, e) = (0.02, -0.3, 0.5, 3.0);
    let dx = f(&b, 0.0, &[y, v, i], &[e]);
    assert_eq!(dx[0], v);
    assert!((dx[1] - (STANDARD_GRAVITY - i * i / (0.2 * y))).abs() < 1e-13);
    assert!((dx[2] - (-4.0 / 0.1 * i + e / 0.1)).abs() < 1e-13);
    // (4-276) and (4-277) themselves: M y'' = M g - i^2 / y, e = R i + L di/dt
    assert!((0.2 * dx[1] - (0.2 * STANDARD_GRAVITY - i * i / y)).abs() < 1e-13);
    assert!((4.0 * i + 0.1 * dx[2] - e).abs() < 1e-13);
}

#[test]
fn equilibrium_current_is_4_284_and_holds_the_ball() {
    let b = ball(0.05, 10.0, 0.5);
    for x01 in [0.005, 0.01, 0.03] {
        let eq = b.equilibrium(x01).unwrap();
        let i0 = (0.05 * STANDARD_GRAVITY * x01).sqrt();
        assert!((eq.current - i0).abs() <= 1e-15 * i0);
        assert_eq!(eq.state[0], x01);
        assert_eq!(eq.state[1], 0.0); // (4-281)
        assert!((eq.voltage - 10.0 * i0).abs() <= 1e-15 * 10.0 * i0);
        // (4-282): y0'' = 0, and the current is steady
        let dx = f(&b, 0.0, &eq.state, &[eq.voltage]);
        assert!(dx.iter().all(|v| v.abs() < 1e-14), "{dx:?}");
    }
}

#[test]
fn both_forms_of_4_285_agree_and_equal_the_exact_jacobian() {
    for (m, r, l) in [(0.05, 10.0, 0.5), (1.0, 2.0, 0.01), (0.01, 30.0, 2.0)] {
        let b = ball(m, r, l);
        for x01 in [0.002, 0.01, 0.1] {
            let eq = b.equilibrium(x01).unwrap();
            let lin = b.linearized_at(x01).unwrap();
            // first form of (4-285) with x03 = i0 equals the second
            let (a1, b1) = b.jacobians_at(&eq.state).unwrap();
            assert_rel_eq("A* first vs second form", &a1, lin.a(), 1e-14);
            assert_rel_eq("B* (4-286)", &b1, lin.b(), 0.0);
            // the generic model's equations, differentiated numerically (Richardson); the
            // outputs are the states, so C and D come out exact
            let fd = richardson_jacobians(&b, 0.0, &eq.state, &[eq.voltage], &[x01, 1.0, 1.0, 1.0]);
            assert_close("A*", &fd.a, lin.a(), RICHARDSON_TOL);
            assert_close("B*", &fd.b, lin.b(), RICHARDSON_TOL);
            assert_rel_eq("C", &fd.c, &DMatrix::identity(3, 3), 0.0);
            assert_rel_eq("D", &fd.d, &DMatrix::zeros(3, 1), 0.0);
            // the printed entries
            assert!(
                (lin.a()[(1, 0)] - STANDARD_GRAVITY / x01).abs() < 1e-14 * STANDARD_GRAVITY / x01
            );
            let a23 = -2.0 * (STANDARD_GRAVITY / (m * x01)).sqrt();
            assert!((lin.a()[(1, 2)] - a23).abs() < 1e-14 * a23.abs());
            assert_eq!(lin.a()[(2, 2)], -r / l);
            assert_eq!(lin.b()[(2, 0)], 1.0 / l);
        }
    }
}

#[test]
fn open_loop_is_unstable_with_pole_sqrt_g_over_x01() {
    let b = Maglev::default();
    for x01 in [0.005, 0.01, 0.05] {
        let lin = b.linearized_at(x01).unwrap();
        assert!(!lin.is_stable().unwrap());
        let mut poles: Vec<f64> = lin.poles().unwrap().iter().map(|p| p.re).collect();
        poles.sort_by(f64::total_cmp);
        let rate = (STANDARD_GRAVITY / x01).sqrt();
        let rl = b.params().r / b.params().l;
        // poles -R/L, -sqrt(g/x01), +sqrt(g/x01) (characteristic polynomial (s + R/L)(s^2 - g/x01))
        let mut want = [-rl, -rate, rate];
        want.sort_by(f64::total_cmp);
        for (p, w) in poles.iter().zip(want) {
            assert!((p - w).abs() < 1e-9 * w.abs(), "{poles:?} vs {want:?}");
        }
        assert!((b.unstable_pole(x01).unwrap() - rate).abs() < 1e-15 * rate);
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::CHEAP))]

    #[test]
    fn general_jacobian_matches_4_285_and_central_differences(
        y in 1e-3f64..0.1, v in -1.0f64..1.0, i in 0.0f64..2.0, e in -10.0f64..10.0,
    ) {
        let b = Maglev::default();
        let (a, bm) = b.jacobians_at(&[y, v, i]).unwrap();
        // the first form of (4-285) and (4-286) at any state, written out here
        let p = b.params();
        let want_a = nalgebra::dmatrix![
            0.0, 1.0, 0.0;
            i * i / (p.m * y * y), 0.0, -2.0 * i / (p.m * y);
            0.0, 0.0, -p.r / p.l
        ];
        assert_rel_eq("A*", &a, &want_a, 1e-14);
        assert_rel_eq("B*", &bm, &nalgebra::dmatrix![0.0; 0.0; 1.0 / p.l], 1e-14);
        // and the generic model's equations, differentiated numerically
        let rj = richardson_jacobians(&b, 0.0, &[y, v, i], &[e], &[1e-3, 1.0, 1.0, 1.0]);
        assert_close("A* (Richardson)", &rj.a, &a, RICHARDSON_TOL);
        assert_close("B* (Richardson)", &rj.b, &bm, RICHARDSON_TOL);
        let fd = central_difference_a(&b, 0.0, &[y, v, i], &[e], 1e-7);
        for r in 0..3 {
            for c in 0..3 {
                prop_assert!((fd[(r, c)] - a[(r, c)]).abs() <= 1e-5 * (1.0 + a[(r, c)].abs()));
            }
        }
    }
}

#[test]
fn bad_parameters_and_positions_are_rejected() {
    let d = MaglevParams::default();
    let cases = [
        (MaglevParams { m: 0.0, ..d }, "mass M = 0"),
        (MaglevParams { g: -9.8, ..d }, "gravity g = -9.8"),
        (MaglevParams { r: -1.0, ..d }, "resistance R = -1"),
        (MaglevParams { l: 0.0, ..d }, "inductance L = 0"),
        (MaglevParams { l: f64::NAN, ..d }, "inductance L = NaN"),
    ];
    for (p, msg) in cases {
        let err = Maglev::new(p).unwrap_err();
        assert!(matches!(err, Error::InvalidParameter { .. }));
        assert!(
            err.to_string().contains(msg),
            "`{err}` should contain `{msg}`"
        );
    }
    assert!(Maglev::new(MaglevParams { r: 0.0, ..d }).is_ok()); // a superconducting coil
    let b = Maglev::default();
    for y0 in [0.0, -0.01, f64::NAN] {
        assert!(b.equilibrium(y0).is_err());
        assert!(b.linearized_at(y0).is_err());
        assert!(b.unstable_pole(y0).is_err());
    }
    assert!(b.jacobians_at(&[0.01, 0.0]).is_err());
    assert!(b.jacobians_at(&[0.0, 0.0, 1.0]).is_err());
    // the model returns non-finite values at y = 0 instead of panicking
    let dx = f(&b, 0.0, &[0.0, 0.0, 1.0], &[0.0]);
    assert!(!dx[1].is_finite());
}

#[test]
fn from_near_equilibrium_the_ball_diverges_like_cosh_of_the_unstable_pole() {
    let b = Maglev::default();
    let x01 = 0.01;
    let eq = b.equilibrium(x01).unwrap();
    let lam = b.unstable_pole(x01).unwrap();
    let sim = Rk4::new(1e-4).unwrap();
    let e0 = eq.voltage;
    // exactly at equilibrium it stays there
    let r = sim
        .forced_response(&b, &|_t: f64| e0, &eq.state, 0.2)
        .unwrap();
    assert!(r.state(0).iter().all(|y| (y - x01).abs() < 1e-15));
    // a small downward offset: the current stays i0, and the linearised position deviation is
    // dy(t) = dy0 cosh(sqrt(g/x01) t)
    let dy0 = 1e-7;
    let lin = b.linearized_at(x01).unwrap();
    let t_end = 0.3;
    let rl = sim
        .forced_response(&lin, &|_t: f64| 0.0, &[dy0, 0.0, 0.0], t_end)
        .unwrap();
    let rn = sim
        .forced_response(&b, &|_t: f64| e0, &[x01 + dy0, 0.0, eq.current], t_end)
        .unwrap();
    for (k, &t) in rl.times().iter().enumerate() {
        let want = dy0 * (lam * t).cosh();
        assert!(
            (rl.state(0)[k] - want).abs() < 1e-9 * want,
            "linear, t = {t}"
        );
        let dn = rn.state(0)[k] - x01;
        // nonlinear and linear agree while the deviation is small against x01
        assert!(
            (dn - want).abs() < 2.0 * want * want / x01 + 1e-12 * want,
            "t = {t}: {dn} vs {want}"
        );
    }
    assert!(
        rn.state(0).last().unwrap() - x01 > 100.0 * dy0,
        "it diverges"
    );
}
