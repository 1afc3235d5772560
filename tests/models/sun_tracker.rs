//! Sun tracker (Fig. 4-80 … 4-83, (4-309) … (4-321)): the discriminator's characteristic
//! against the chapter's four regions, its symmetry and continuity, the loop equations, and the
//! linearisation at alpha = 0.

use dynsys::models::sun_tracker::{SunTracker, SunTrackerParams};
use dynsys::prelude::*;
use num_dual::Dual64;
use proptest::prelude::*;

use crate::common::jacobians::{
    RICHARDSON_TOL, assert_close, assert_rel_eq, f, richardson_jacobians,
};

/// The chapter's piecewise description of cell A's and B's currents for tan(alpha) >= 0,
/// written from the text after (4-313), independently of the model's geometric code.
fn chapter_currents(p: &SunTrackerParams, tan_a: f64) -> (f64, f64) {
    let (w, l, c, i) = (p.w, p.l, p.c, p.i);
    if tan_a <= w / (2.0 * l) {
        (i + 2.0 * l * i / w * tan_a, i - 2.0 * l * i / w * tan_a) // (4-312), (4-313)
    } else if tan_a <= (c - w / 2.0) / l {
        (2.0 * i, 0.0)
    } else if tan_a <= (c + w / 2.0) / l {
        // from 2I at (C - W/2)/L linearly to 0 at (C + W/2)/L
        let lo = (c - w / 2.0) / l;
        (2.0 * i * (1.0 - (tan_a - lo) / (w / l)), 0.0)
    } else {
        (0.0, 0.0)
    }
}

fn params_variants() -> Vec<SunTrackerParams> {
    let d = SunTrackerParams::default();
    vec![
        d,
        SunTrackerParams {
            w: 2e-3,
            l: 5e-3,
            c: 6e-3,
            ..d
        },
        SunTrackerParams {
            w: 1e-3,
            l: 20e-3,
            c: 1e-3,
            i: 5e-3,
            ..d
        }, // C = W: no flat part
    ]
}

#[test]
fn alignment_gives_equal_currents_i() {
    for p in params_variants() {
        let st = SunTracker::new(p).unwrap();
        assert_eq!(st.cell_currents(0.0), (p.i, p.i));
        assert_eq!(st.current_difference(0.0), 0.0);
    }
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(128))]

    #[test]
    fn discriminator_is_the_chapters_four_regions(frac in 0.0f64..1.3, which in 0usize..3) {
        let p = params_variants()[which];
        let st = SunTracker::new(p).unwrap();
        let tan_a = frac * (p.c + p.w / 2.0) / p.l;
        let alpha = tan_a.atan();
        let (ia, ib) = st.cell_currents(alpha);
        let (wa, wb) = chapter_currents(&p, tan_a);
        prop_assert!((ia - wa).abs() <= 1e-12 * p.i, "i_a {} vs {}", ia, wa);
        prop_assert!((ib - wb).abs() <= 1e-12 * p.i, "i_b {} vs {}", ib, wb);
        // odd symmetry: the cells swap roles for -alpha (Fig. 4-82)
        let (na, nb) = st.cell_currents(-alpha);
        prop_assert!((na - ib).abs() <= 1e-15 && (nb - ia).abs() <= 1e-15);
        prop_assert_eq!(st.current_difference(-alpha), -st.current_difference(alpha));
    }

    #[test]
    fn loop_jacobian_at_alignment_equals_the_closed_form(theta_r in -3.0f64..3.0, which in 0usize..3) {
        let p = params_variants()[which];
        let st = SunTracker::new(p).unwrap();
        let lin = st.linearized();
        // (4-309) … (4-321) at alpha = 0, written out here: i_a - i_b = (4 L I / W) alpha, so
        // e_o = -k_s alpha with k_s = R_F 4 L I / W, e_a = -K (e_o + K_t w),
        // J w' = K_i (e_a - K_b w) / R_a - B w, theta_o' = w / n, and alpha = theta_r - theta_o
        let ks = p.r_f * 4.0 * p.l * p.i / p.w;
        let g = p.k * ks * p.k_i / (p.r_a * p.j);
        let damping = p.b / p.j + p.k_i * (p.k_b + p.k * p.k_t) / (p.r_a * p.j);
        let a = nalgebra::dmatrix![0.0, 1.0 / p.n; -g, -damping];
        let b = nalgebra::dmatrix![0.0; g];
        let c = nalgebra::dmatrix![1.0, 0.0; -1.0, 0.0];
        let d = nalgebra::dmatrix![0.0; 1.0];
        assert_rel_eq("A", &a, lin.a(), 1e-14);
        assert_rel_eq("B", &b, lin.b(), 1e-14);
        assert_rel_eq("C", &c, lin.c(), 0.0);
        assert_rel_eq("D", &d, lin.d(), 0.0);
        // the model's equations, differentiated numerically (steps of at most 3e-3 rad keep
        // alpha inside the linear region, |tan alpha| <= W / (2 L) >= 0.025)
        let rj = richardson_jacobians(&st, 0.0, &[theta_r, 0.0], &[theta_r], &[1.0; 3]);
        assert_close("A (Richardson)", &rj.a, lin.a(), RICHARDSON_TOL);
        assert_close("B (Richardson)", &rj.b, lin.b(), RICHARDSON_TOL);
        assert_close("C (Richardson)", &rj.c, lin.c(), RICHARDSON_TOL);
        assert_close("D (Richardson)", &rj.d, lin.d(), RICHARDSON_TOL);
    }
}

#[test]
fn discriminator_is_continuous_at_every_region_boundary() {
    for p in params_variants() {
        let st = SunTracker::new(p).unwrap();
        let slope = 2.0 * p.l * p.i / p.w; // largest |d i / d tan(alpha)| of any region
        for b in st.region_boundaries() {
            for sign in [1.0, -1.0] {
                let eps = 1e-9 * b;
                let (l, r) = ((sign * (b - eps)).atan(), (sign * (b + eps)).atan());
                let (la, lb) = st.cell_currents(l);
                let (ra, rb) = st.cell_currents(r);
                let jump_bound = 2.0 * slope * eps * 1.0001 + 1e-18;
                assert!(
                    (la - ra).abs() <= jump_bound,
                    "i_a jumps at tan = {b}: {la} {ra}"
                );
                assert!(
                    (lb - rb).abs() <= jump_bound,
                    "i_b jumps at tan = {b}: {lb} {rb}"
                );
            }
        }
    }
}

#[test]
fn discriminator_rises_saturates_falls_and_vanishes() {
    let p = SunTrackerParams::default();
    let st = SunTracker::new(p).unwrap();
    let [b1, b2, b3] = st.region_boundaries();
    let d = |t: f64| st.current_difference(t.atan());
    let n = 400;
    let mut prev = d(0.0);
    for k in 1..=n {
        let t = b3 * 1.2 * k as f64 / n as f64;
        let v = d(t);
        if t <= b1 {
            assert!(v > prev, "strictly increasing in the linear region");
            assert!(
                (st.cell_currents(t.atan()).0 + st.cell_currents(t.atan()).1 - 2.0 * p.i).abs()
                    < 1e-15
            );
        } else if t <= b2 {
            assert!((v - 2.0 * p.i).abs() < 1e-12 * p.i, "saturated at 2I: {v}");
        } else if t <= b3 {
            assert!(v < prev || v == 0.0, "falling");
        } else {
            assert_eq!(v, 0.0, "no light beyond (C + W/2)/L");
        }
        prev = v;
    }
    // the slope at 0 is 4 L I / W (from (4-312) - (4-313), d tan / d alpha = 1 at 0)
    let slope = st.current_difference(Dual64::new(0.0, 1.0)).eps;
    assert!((slope - 4.0 * p.l * p.i / p.w).abs() < 1e-15 * slope);
    assert_eq!(slope, st.discriminator_gain());
    // a sun behind the sensor lights nothing; whole turns do not matter
    assert_eq!(st.cell_currents(2.0), (0.0, 0.0));
    assert_eq!(st.cell_currents(std::f64::consts::PI), (0.0, 0.0));
    let a = 0.01;
    let (ia, ib) = st.cell_currents(a);
    let (ja, jb) = st.cell_currents(a + 4.0 * std::f64::consts::PI);
    assert!((ia - ja).abs() < 1e-12 * p.i && (ib - jb).abs() < 1e-12 * p.i);
}

#[test]
fn loop_equations_4_314_to_4_321() {
    let p = SunTrackerParams::default();
    let st = SunTracker::new(p).unwrap();
    let (theta_o, wm, theta_r) = (0.1, 30.0, 0.12);
    let s = st.signals(&[theta_o, wm], theta_r);
    assert_eq!(s.alpha, theta_r - theta_o); // (4-309)
    assert!((s.e_o + p.r_f * (s.i_a - s.i_b)).abs() < 1e-15); // (4-314)
    assert_eq!(s.e_t, p.k_t * wm); // (4-316)
    assert!((s.e_a + p.k * (s.e_o + s.e_t)).abs() < 1e-12); // (4-315)
    assert!((s.e_a - (p.r_a * s.armature_current + p.k_b * wm)).abs() < 1e-12); // (4-318), (4-319)
    assert!((s.torque - p.k_i * s.armature_current).abs() < 1e-15); // (4-320)
    let dx = f(&st, 0.0, &[theta_o, wm], &[theta_r]);
    assert!((p.j * dx[1] + p.b * wm - s.torque).abs() < 1e-12); // (4-321)
    assert_eq!(dx[0], wm / p.n); // (4-317)
    // negative feedback: a positive error accelerates the motor towards the sun from rest
    let dx = f(&st, 0.0, &[0.0, 0.0], &[0.02]);
    assert!(dx[1] > 0.0);
    let mut y = [0.0; 2];
    st.outputs(0.0, &[theta_o, wm], &[theta_r], &mut y);
    assert_eq!(y, [theta_o, theta_r - theta_o]);
}

#[test]
fn linearised_loop_is_the_unity_feedback_of_the_forward_path() {
    for p in params_variants() {
        let st = SunTracker::new(p).unwrap();
        let lin = st.linearized();
        let cl = st
            .forward_path()
            .feedback(&TransferFunction::gain(1.0))
            .unwrap();
        let from_ss = lin.transfer_function(0, 0).unwrap();
        assert!(from_ss.approx_eq(&cl, 1e-9), "{from_ss} vs {cl}");
        // characteristic polynomial s^2 + a1 s + a0 from the parameters, written out
        let ks = p.r_f * 4.0 * p.l * p.i / p.w;
        let a1 = p.b / p.j + p.k_i * (p.k_b + p.k * p.k_t) / (p.r_a * p.j);
        let a0 = p.k * ks * p.k_i / (p.r_a * p.j * p.n);
        let poles = lin.poles().unwrap();
        let sum: f64 = poles.iter().map(|s| s.re).sum();
        let prod = poles[0] * poles[1];
        assert!((sum + a1).abs() < 1e-9 * a1);
        assert!((prod.re - a0).abs() < 1e-9 * a0 && prod.im.abs() < 1e-9 * a0);
        assert!(lin.is_stable().unwrap());
        // alpha = theta_r - theta_o: zero steady-state error to a step (type-1 loop)
        let dc = lin.dc_gain().unwrap();
        assert!((dc[(0, 0)] - 1.0).abs() < 1e-12 && dc[(1, 0)].abs() < 1e-12);
    }
}

#[test]
fn bad_parameters_are_rejected() {
    let d = SunTrackerParams::default();
    let cases = [
        (SunTrackerParams { w: 0.0, ..d }, "slit width W = 0"),
        (SunTrackerParams { l: -1.0, ..d }, "slit distance L = -1"),
        (SunTrackerParams { c: 0.5e-3, ..d }, "cell width C = 5e-4"),
        (
            SunTrackerParams { i: f64::NAN, ..d },
            "cell current I = NaN",
        ),
        (SunTrackerParams { r_f: 0.0, ..d }, "R_F = 0"),
        (SunTrackerParams { k: -5.0, ..d }, "gain K = -5"),
        (SunTrackerParams { k_t: -0.1, ..d }, "K_t = -0.1"),
        (SunTrackerParams { n: 0.0, ..d }, "gear ratio n = 0"),
        (SunTrackerParams { r_a: 0.0, ..d }, "R_a = 0"),
        (SunTrackerParams { k_b: -1.0, ..d }, "K_b = -1"),
        (SunTrackerParams { k_i: 0.0, ..d }, "K_i = 0"),
        (SunTrackerParams { j: 0.0, ..d }, "inertia J = 0"),
        (SunTrackerParams { b: -1e-3, ..d }, "friction B = -0.001"),
    ];
    for (p, msg) in cases {
        let err = SunTracker::new(p).unwrap_err();
        assert!(matches!(err, Error::InvalidParameter { .. }));
        assert!(
            err.to_string().contains(msg),
            "`{err}` should contain `{msg}`"
        );
    }
    assert!(
        SunTracker::new(SunTrackerParams {
            k_t: 0.0,
            b: 0.0,
            ..d
        })
        .is_ok()
    );
    let st = SunTracker::default();
    assert_eq!(SunTracker::new(d).unwrap(), st);
    // odd inputs propagate instead of panicking
    let dx = f(&st, 0.0, &[0.0, f64::NAN], &[0.0]);
    assert!(dx[0].is_nan() && dx[1].is_nan());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (ia, ib) = st.cell_currents(bad);
        assert!(ia.is_nan() && ib.is_nan(), "alpha = {bad}: ({ia}, {ib})");
        let dx = f(&st, 0.0, &[0.0, 0.0], &[bad]);
        assert!(dx[1].is_nan());
    }
}

#[test]
fn acquires_the_sun_from_the_saturated_region_at_the_slew_speed() {
    let p = SunTrackerParams::default();
    let st = SunTracker::new(p).unwrap();
    let alpha0 = 30f64.to_radians(); // tan 30° = 0.577: inside the saturated region
    let [b1, b2, _] = st.region_boundaries();
    assert!(alpha0.tan() > b1 && alpha0.tan() < b2);
    let r = Rk4::new(1e-4)
        .unwrap()
        .forced_response(&st, &|_t: f64| alpha0, &[0.0, 0.0], 1.0)
        .unwrap();
    // in saturation e_a = K (R_F 2I - K_t w), so the speed settles at
    // w = K_i K R_F 2I / (R_a B + K_i (K_b + K K_t))
    let slew = p.k_i * p.k * p.r_f * 2.0 * p.i / (p.r_a * p.b + p.k_i * (p.k_b + p.k * p.k_t));
    let tau = p.j * p.r_a / (p.r_a * p.b + p.k_i * (p.k_b + p.k * p.k_t));
    let (t, alpha, w) = (r.times(), r.output(1), r.state(1));
    let mut checked = 0;
    for k in 0..t.len() {
        if t[k] > 12.0 * tau && alpha[k].tan() > b1 * 1.5 {
            assert!(
                (w[k] / slew - 1.0).abs() < 1e-4,
                "t = {}: w = {} vs {slew}",
                t[k],
                w[k]
            );
            checked += 1;
        }
    }
    assert!(checked > 100);
    // it gets there: the error ends near zero, and never reverses far past the sun
    let last = *alpha.last().unwrap();
    assert!(last.abs() < 1e-6, "final error {last}");
    let min = alpha.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(min > -b1, "overshoot {min} stays in the linear region");
}

#[test]
fn small_errors_follow_the_linearisation() {
    let st = SunTracker::default();
    let lin = st.linearized();
    let sim = Rk4::new(1e-4).unwrap();
    let a0 = 1e-3; // well inside the linear region (tan alpha <= 0.05)
    let rn = sim
        .forced_response(&st, &|_t: f64| a0, &[0.0, 0.0], 0.2)
        .unwrap();
    let rl = sim
        .forced_response(&lin, &|_t: f64| a0, &[0.0, 0.0], 0.2)
        .unwrap();
    for k in 0..rn.n_samples() {
        // tan alpha = alpha (1 + alpha^2 / 3 + ...): relative gap of order a0^2
        assert!((rn.output(1)[k] - rl.output(1)[k]).abs() < 1e-6 * a0);
        assert!((rn.output(0)[k] - rl.output(0)[k]).abs() < 1e-6 * a0);
    }
}

#[test]
fn block_diagram_of_fig_4_83_gives_the_linearised_loop() {
    // Built stage by stage with the signs of (4-314) … (4-321) and compared with the closed
    // form: sensor e_o = -k_s alpha; amplifier e_a = -K (e_o + e_t); motor with La neglected
    // w/e_a = K_i / (R_a J s + R_a B + K_i K_b); tachometer e_t = K_t w; gear theta_o = w / (n s).
    let p = SunTrackerParams::default();
    let st = SunTracker::new(p).unwrap();
    let ks = p.r_f * 4.0 * p.l * p.i / p.w;
    let motor =
        TransferFunction::new(&[p.k_i], &[p.r_a * p.j, p.r_a * p.b + p.k_i * p.k_b]).unwrap();
    // w = -K M (e_o + K_t w): the tachometer enters the amplifier's sum with a plus sign
    let amp_motor = TransferFunction::gain(-p.k).series(&motor).unwrap();
    let inner = amp_motor
        .feedback_with_sign(&TransferFunction::gain(p.k_t), FeedbackSign::Positive)
        .unwrap();
    let gear = TransferFunction::new(&[1.0], &[p.n, 0.0]).unwrap();
    let forward = TransferFunction::gain(-ks)
        .series(&inner)
        .unwrap()
        .series(&gear)
        .unwrap();
    assert!(forward.approx_eq(&st.forward_path(), 1e-12), "{forward}");
    // alpha = theta_r - theta_o: unity negative feedback (4-309)
    let closed = forward.feedback(&TransferFunction::gain(1.0)).unwrap();
    let lin = st.linearized().transfer_function(0, 0).unwrap();
    assert!(closed.approx_eq(&lin, 1e-9), "{closed} vs {lin}");
}
