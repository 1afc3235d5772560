//! Pendulum of Examples 4-9-1 and 4-9-2 (4-241 … 4-265): the chapter's results, the slips of
//! (4-243)/(4-258)/(4-264), exact Jacobians against the closed form, and physics.

use std::f64::consts::PI;

use dynsys::models::pendulum::{Pendulum, PendulumParams, STANDARD_GRAVITY};
use dynsys::prelude::*;
use nalgebra::{DMatrix, dmatrix};
use num_dual::{Dual64, DualNum, second_derivative};
use proptest::prelude::*;

use crate::common::jacobians::{
    RICHARDSON_TOL, assert_close, assert_rel_eq, central_difference_a, f, richardson_jacobians,
};

/// The linearisation (4-256), (4-257) at any angle, written out here with friction and the
/// torque input: x1' = x2, m l^2 x2' = -m g l sin x1 - b x2 + tau, so
/// A* = [[0, 1], [-(g/l) cos th, -b/(m l^2)]], B* = [[0], [1/(m l^2)]]; the outputs are the
/// states.
fn closed_form(m: f64, l: f64, b: f64, th: f64) -> [DMatrix<f64>; 4] {
    let j = m * l * l;
    [
        dmatrix![0.0, 1.0; -(STANDARD_GRAVITY / l) * th.cos(), -b / j],
        dmatrix![0.0; 1.0 / j],
        DMatrix::identity(2, 2),
        DMatrix::zeros(2, 1),
    ]
}

fn pendulum(m: f64, l: f64, b: f64) -> Pendulum {
    Pendulum::new(PendulumParams {
        m,
        l,
        g: STANDARD_GRAVITY,
        b,
    })
    .unwrap()
}

#[test]
fn linearised_at_rest_is_4_256_with_a_minus_g_over_l() {
    for l in [0.25, 1.0, 2.0, 9.80665] {
        let p = pendulum(1.0, l, 0.0);
        let lin = p.linearized_at(0.0).unwrap();
        // (4-256), (4-257): [[0, 1], [a, 0]], a = -g/l
        let want = dmatrix![0.0, 1.0; -STANDARD_GRAVITY / l, 0.0];
        assert_eq!(lin.a(), &want);
        // (4-258) in the seed says a = K (copied from 4-S9); for the pendulum a is negative
        assert!(lin.a()[(1, 0)] < 0.0);
    }
}

#[test]
fn four_253_is_the_state_form_of_4_252() {
    // x1' = x2, x2' = -(g/l) sin x1 (4-253), unforced
    let p = pendulum(2.0, 0.5, 0.0);
    for (th, om) in [(0.3, -1.2), (2.0, 0.4), (-3.0, 5.0)] {
        let dx = f(&p, 0.0, &[th, om], &[0.0]);
        assert_eq!(dx[0], om);
        let want = -(STANDARD_GRAVITY / 0.5) * th.sin();
        assert!((dx[1] - want).abs() <= 1e-15 * want.abs());
    }
}

#[test]
fn jacobian_equals_closed_form_at_rest_inverted_and_anywhere() {
    let p = pendulum(0.7, 1.3, 0.2);
    for th in [0.0, PI, -PI, 0.5, 2.5, -1.0, 7.0] {
        for om in [0.0, 3.0] {
            let [a, b, c, d] = closed_form(0.7, 1.3, 0.2, th);
            let lin = p.linearized_at(th).unwrap();
            assert_rel_eq("A*", &a, lin.a(), 1e-14);
            assert_rel_eq("B*", &b, lin.b(), 1e-14);
            assert_rel_eq("C", &c, lin.c(), 1e-14);
            assert_rel_eq("D", &d, lin.d(), 1e-14);
            // the model's equations, differentiated numerically (Richardson)
            let u = [p.holding_torque(th)];
            let rj = richardson_jacobians(&p, 0.0, &[th, om], &u, &[1.0; 3]);
            assert_close("A* (Richardson)", &rj.a, lin.a(), RICHARDSON_TOL);
            assert_close("B* (Richardson)", &rj.b, lin.b(), RICHARDSON_TOL);
            assert_rel_eq("C (Richardson)", &rj.c, lin.c(), 0.0);
            assert_rel_eq("D (Richardson)", &rj.d, lin.d(), 0.0);
            // and a third, independent opinion: central differences
            let fd = central_difference_a(&p, 0.0, &[th, om], &[0.0], 1e-5);
            assert_rel_eq("A* (central differences)", &fd, lin.a(), 1e-8);
        }
    }
}

#[test]
fn inverted_pendulum_has_plus_g_over_l_and_a_right_half_plane_pole() {
    let p = pendulum(1.0, 0.5, 0.0);
    let lin = p.linearized_at(PI).unwrap();
    assert!((lin.a()[(1, 0)] - STANDARD_GRAVITY / 0.5).abs() < 1e-14);
    assert_eq!(p.holding_torque(0.0), 0.0);
    assert!(p.holding_torque(PI).abs() < 1e-15); // an equilibrium too
    let poles = lin.poles().unwrap();
    let rate = (STANDARD_GRAVITY / 0.5).sqrt();
    let max_re = poles.iter().map(|s| s.re).fold(f64::MIN, f64::max);
    assert!((max_re - rate).abs() < 1e-12 * rate);
    assert!(!lin.is_stable().unwrap());
}

#[test]
fn small_angle_period_from_the_poles_is_2_pi_sqrt_l_over_g() {
    for l in [0.1, 1.0, 4.0] {
        let p = pendulum(1.0, l, 0.0);
        let poles = p.linearized_at(0.0).unwrap().poles().unwrap();
        assert_eq!(poles.len(), 2);
        for s in &poles {
            assert!(s.re.abs() < 1e-12, "undamped: poles on the imaginary axis");
        }
        let w = poles[0].im.abs();
        let period = 2.0 * PI / w;
        let want = 2.0 * PI * (l / STANDARD_GRAVITY).sqrt();
        assert!((period - want).abs() < 1e-12 * want);
        assert!((p.small_angle_period() - want).abs() < 1e-15 * want);
        // (4-265): w_n = sqrt(g/l)
        assert!((p.natural_frequency() - (STANDARD_GRAVITY / l).sqrt()).abs() < 1e-15);
    }
}

#[test]
fn linearised_equation_uses_theta_not_sin_theta_4_264() {
    // The seed's (4-264) "theta'' + w_n^2 sin theta = 0" is the nonlinear equation again; the
    // linearised one is theta'' + w_n^2 theta = 0. A* x must give -w_n^2 theta exactly.
    let p = pendulum(1.0, 1.0, 0.0);
    let lin = p.linearized_at(0.0).unwrap();
    let wn2 = p.natural_frequency().powi(2);
    for th in [1e-3, 0.1, 0.5] {
        let lin_rate = (lin.a() * nalgebra::dvector![th, 0.0])[1];
        assert!((lin_rate + wn2 * th).abs() < 1e-15 * wn2 * th);
        // and the nonlinear rate differs by w_n^2 theta^3 / 6 to leading order
        let nl_rate = f(&p, 0.0, &[th, 0.0], &[0.0])[1];
        let gap = nl_rate - lin_rate;
        assert!((gap / (wn2 * th.powi(3) / 6.0) - 1.0).abs() < th * th);
    }
}

#[test]
fn transfer_function_theta_over_torque() {
    // theta/tau = 1 / (m l^2 s^2 + b s + m g l) at theta0 = 0 (from (4-261) with b and tau)
    let (m, l, b) = (0.5, 0.8, 0.1);
    let p = pendulum(m, l, b);
    let tf = p
        .linearized_at(0.0)
        .unwrap()
        .transfer_function(0, 0)
        .unwrap();
    let want = TransferFunction::new(&[1.0], &[m * l * l, b, m * STANDARD_GRAVITY * l]).unwrap();
    assert!(tf.approx_eq(&want, 1e-12), "{tf} vs {want}");
}

#[test]
fn corrected_bob_acceleration_is_the_second_derivative_of_the_position() {
    // position (l cos theta, l sin theta), theta(t) = th + om t + al t^2 / 2, at t = 0
    let l = 1.7;
    let p = pendulum(1.0, l, 0.0);
    for (th, om, al) in [(0.3, 1.1, -2.0), (2.4, -0.7, 0.5), (-1.2, 2.0, 3.0)] {
        let theta = |t: num_dual::Dual2_64| t * t * (al / 2.0) + t * om + th;
        let (_, _, ax) = second_derivative(|t| theta(t).cos() * l, 0.0);
        let (_, _, ay) = second_derivative(|t| theta(t).sin() * l, 0.0);
        let (gx, gy) = p.bob_acceleration(th, om, al);
        assert!((gx - ax).abs() < 1e-14 * ax.abs().max(1.0));
        assert!((gy - ay).abs() < 1e-14 * ay.abs().max(1.0));
        // the seed's (4-244), (4-245) differ (its centripetal term of a_x has sin for cos, and
        // the sign of a_y's tangential term is flipped)
        let seed_ax = -l * al * th.sin() - l * om * om * th.sin();
        let seed_ay = -l * al * th.cos() - l * om * om * th.sin();
        assert!((seed_ax - ax).abs() > 1e-3 || (seed_ay - ay).abs() > 1e-3);
    }
}

#[test]
fn the_derivation_4_248_to_4_250_needs_the_corrected_accelerations() {
    // With theta'' from (4-252): -sin*(4-248) + cos*(4-249) must give -m g sin = m l theta''.
    let (m, l) = (2.0, 0.9);
    let p = pendulum(m, l, 0.0);
    let g = STANDARD_GRAVITY;
    let (th, om): (f64, f64) = (0.8, 1.5);
    let al = -(g / l) * th.sin();
    let ft = p.rod_tension(th, om);
    // Newton's law in x and y with the corrected accelerations and this tension holds exactly
    let (ax, ay) = p.bob_acceleration(th, om, al);
    assert!((-ft * th.cos() + m * g - m * ax).abs() < 1e-12); // (4-246), (4-241)
    assert!((-ft * th.sin() - m * ay).abs() < 1e-12); // (4-247), (4-242)
    // the seed's accelerations make the combination fail: residual of (4-250)
    let seed_ax = -l * al * th.sin() - l * om * om * th.sin();
    let seed_ay = -l * al * th.cos() - l * om * om * th.sin();
    let lhs = -th.sin() * (m * g); // -sin*(-F_T cos + m g) + cos*(-F_T sin) = -m g sin
    let rhs_seed = m * (-th.sin() * seed_ax + th.cos() * seed_ay);
    let rhs_ok = m * (-th.sin() * ax + th.cos() * ay);
    assert!((lhs - rhs_ok).abs() < 1e-12);
    assert!((rhs_ok - m * l * al).abs() < 1e-12); // = m l theta'' (4-250)
    assert!((lhs - rhs_seed).abs() > 0.1);
}

#[test]
fn exact_period_tends_to_small_angle_period_and_matches_the_elliptic_table() {
    let p = pendulum(1.0, 1.0, 0.0);
    let t0 = p.small_angle_period();
    assert!((p.period(1e-6).unwrap() / t0 - 1.0).abs() < 1e-12);
    // series T/T0 = 1 + th^2/16 + 11 th^4/3072 for small th
    let th: f64 = 0.1;
    let series = 1.0 + th * th / 16.0 + 11.0 * th.powi(4) / 3072.0;
    assert!((p.period(th).unwrap() / t0 - series).abs() < 1e-8);
    // K(k) for k = sin(45°) = 1.8540746773013719 (Abramowitz & Stegun 17.3): T = 4 sqrt(l/g) K
    let want = 4.0 * (1.0 / STANDARD_GRAVITY).sqrt() * 1.854_074_677_301_371_9;
    assert!((p.period(PI / 2.0).unwrap() - want).abs() < 1e-12 * want);
    assert!(p.period(PI).is_err());
    assert!(p.period(f64::NAN).is_err());
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::CHEAP))]

    #[test]
    fn undamped_unforced_motion_conserves_energy(
        th in -10.0f64..10.0, om in -10.0f64..10.0, m in 0.1f64..10.0, l in 0.1f64..10.0,
    ) {
        let p = pendulum(m, l, 0.0);
        // gradient of E via dual numbers, dot f
        let x = [th, om];
        let fx = f(&p, 0.0, &x, &[0.0]);
        let de_dth = p.energy(Dual64::new(th, 1.0), Dual64::from(om)).eps;
        let de_dom = p.energy(Dual64::from(th), Dual64::new(om, 1.0)).eps;
        let rate = de_dth * fx[0] + de_dom * fx[1];
        let scale = de_dth.abs() * fx[0].abs() + de_dom.abs() * fx[1].abs();
        prop_assert!(rate.abs() <= 1e-14 * scale.max(1e-300), "dE/dt = {rate}");
    }

    #[test]
    fn friction_dissipates_and_torque_supplies_power(
        th in -4.0f64..4.0, om in -5.0f64..5.0, b in 0.0f64..2.0, tau in -3.0f64..3.0,
    ) {
        // dE/dt = -b w^2 + tau w
        let p = pendulum(1.3, 0.6, b);
        let fx = f(&p, 0.0, &[th, om], &[tau]);
        let de_dth = p.energy(Dual64::new(th, 1.0), Dual64::from(om)).eps;
        let de_dom = p.energy(Dual64::from(th), Dual64::new(om, 1.0)).eps;
        let rate = de_dth * fx[0] + de_dom * fx[1];
        let want = -b * om * om + tau * om;
        prop_assert!((rate - want).abs() <= 1e-12 * (1.0 + want.abs()));
    }

    #[test]
    fn jacobian_matches_closed_form_at_random_angles(th in -7.0f64..7.0, om in -3.0f64..3.0) {
        let p = pendulum(0.9, 1.1, 0.05);
        let [a, b, _, _] = closed_form(0.9, 1.1, 0.05, th);
        let lin = p.linearized_at(th).unwrap();
        assert_rel_eq("A*", &a, lin.a(), 1e-14);
        assert_rel_eq("B*", &b, lin.b(), 1e-14);
        let rj = richardson_jacobians(&p, 0.0, &[th, om], &[0.3], &[1.0; 3]);
        assert_close("A* (Richardson)", &rj.a, lin.a(), RICHARDSON_TOL);
        assert_close("B* (Richardson)", &rj.b, lin.b(), RICHARDSON_TOL);
    }
}

#[test]
fn bad_parameters_are_rejected_with_their_name_and_value() {
    let d = PendulumParams::default();
    let cases = [
        (PendulumParams { m: 0.0, ..d }, "mass m = 0"),
        (PendulumParams { m: -1.0, ..d }, "mass m = -1"),
        (PendulumParams { l: -0.5, ..d }, "length l = -0.5"),
        (
            PendulumParams {
                l: f64::INFINITY,
                ..d
            },
            "length l = inf",
        ),
        (PendulumParams { g: f64::NAN, ..d }, "gravity g = NaN"),
        (PendulumParams { b: -0.1, ..d }, "friction b = -0.1"),
    ];
    for (params, msg) in cases {
        let err = Pendulum::new(params).unwrap_err();
        assert!(matches!(err, Error::InvalidParameter { .. }), "{err:?}");
        assert!(
            err.to_string().contains(msg),
            "`{err}` should contain `{msg}`"
        );
    }
    assert!(Pendulum::new(d).is_ok());
    assert!(Pendulum::default().linearized_at(f64::NAN).is_err());
}

#[test]
fn derivatives_do_not_panic_on_odd_states() {
    let p = Pendulum::default();
    let dx = f(&p, 0.0, &[f64::NAN, f64::INFINITY], &[f64::NAN]);
    assert!(dx[1].is_nan());
}

/// Time of the first downward zero crossing of `theta` after release from rest at
/// `theta_max > 0` (a quarter period), by linear interpolation (theta'' = 0 at a crossing, so
/// the interpolation error is of higher order).
fn quarter_period(p: &Pendulum, theta_max: f64, h: f64) -> f64 {
    let t_end = 0.5 * p.period(theta_max).unwrap();
    let r = Rk4::new(h)
        .unwrap()
        .forced_response(p, &|_t: f64| 0.0, &[theta_max, 0.0], t_end)
        .unwrap();
    let (t, th) = (r.times(), r.state(0));
    let k = th.iter().position(|&v| v <= 0.0).expect("crosses zero");
    t[k - 1] + (t[k] - t[k - 1]) * th[k - 1] / (th[k - 1] - th[k])
}

#[test]
fn rk4_swing_period_matches_the_elliptic_integral_at_large_amplitude() {
    // an independent check of both the model and `period`: simulated period vs
    // T = 2 pi sqrt(l/g) / AGM(1, cos(theta_max / 2))
    let p = pendulum(1.0, 0.8, 0.0);
    for theta_max in [0.05, 1.0, 2.5, 3.0] {
        let sim = 4.0 * quarter_period(&p, theta_max, 1e-4);
        let want = p.period(theta_max).unwrap();
        assert!(
            (sim / want - 1.0).abs() < 1e-7,
            "amplitude {theta_max}: {sim} vs {want}"
        );
    }
    // the linear model's period 2 pi sqrt(l/g) is right only for small swings
    let t0 = p.small_angle_period();
    assert!((4.0 * quarter_period(&p, 0.05, 1e-4) / t0 - 1.0).abs() < 2e-4);
    assert!(4.0 * quarter_period(&p, 2.5, 1e-4) / t0 > 1.5);
}

#[test]
fn linear_and_nonlinear_agree_for_small_swings_only() {
    let p = Pendulum::default();
    let lin = p.linearized_at(0.0).unwrap();
    let sim = Rk4::new(1e-3).unwrap();
    let t_end = 2.0 * p.small_angle_period();
    let mut gaps = Vec::new();
    for theta0 in [0.01, 0.3, 1.5] {
        let nl = sim
            .forced_response(&p, &|_t: f64| 0.0, &[theta0, 0.0], t_end)
            .unwrap();
        let li = sim
            .forced_response(&lin, &|_t: f64| 0.0, &[theta0, 0.0], t_end)
            .unwrap();
        // the linear solution is theta0 cos(w_n t)
        let wn = p.natural_frequency();
        for (t, th) in li.times().iter().zip(li.state(0)) {
            assert!((th - theta0 * (wn * t).cos()).abs() < 1e-9 * theta0);
        }
        let gap = nl
            .state(0)
            .iter()
            .zip(li.state(0))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / theta0;
        gaps.push(gap);
    }
    // relative gap grows like theta0^2 (the period error is theta0^2 / 16)
    assert!(gaps[0] < 1e-4, "{gaps:?}");
    assert!(gaps[1] > 10.0 * gaps[0] && gaps[2] > 0.5, "{gaps:?}");
}

#[test]
fn rk4_run_of_the_undamped_pendulum_keeps_its_energy() {
    let p = pendulum(0.5, 1.2, 0.0);
    let x0 = [2.5, 0.0];
    let r = Rk4::new(1e-3)
        .unwrap()
        .forced_response(&p, &|_t: f64| 0.0, &x0, 10.0)
        .unwrap();
    let e0 = p.energy(x0[0], x0[1]);
    // at rest at theta0 the energy is the potential m g l (1 - cos theta0)
    assert!((e0 - 0.5 * STANDARD_GRAVITY * 1.2 * (1.0 - 2.5f64.cos())).abs() < 1e-12 * e0);
    for (th, om) in r.state(0).iter().zip(r.state(1)) {
        assert!((p.energy(*th, *om) / e0 - 1.0).abs() < 1e-9);
    }
}
