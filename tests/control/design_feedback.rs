//! State-feedback loops: around a state-space model (against the crate's general feedback
//! interconnection, a different code path) and around the chapter's nonlinear models (the
//! exact Jacobian of the closed loop is `A − B K`, regulation from a disturbed start, agreement
//! with the linear closed loop for small disturbances, and no allocation per step).

use std::f64::consts::PI;

use dynsys::design::{StateFeedback, lqr, place, state_feedback};
use dynsys::models::maglev::Maglev;
use dynsys::models::pendulum::Pendulum;
use dynsys::prelude::*;
use nalgebra::dmatrix;

use crate::common::alloc::allocs_of;

#[test]
fn state_feedback_equals_the_general_feedback_interconnection() {
    // the dc motor (two inputs): y = x through the static gain K in negative feedback, built by
    // StateSpace::feedback, is A − B K
    let motor = dynsys::models::dc_motor::DcMotor::default().state_space();
    let k = dmatrix![0.5, 0.01, 2.0; -0.1, 0.0, 0.3];
    let closed = state_feedback(&motor, &k).unwrap();
    let n = motor.n_states();
    let states = StateSpace::new(
        motor.a().clone(),
        motor.b().clone(),
        DMatrix::identity(n, n),
        DMatrix::zeros(n, 2),
    )
    .unwrap();
    let via_feedback = states
        .feedback(&StateSpace::from_gain(k.clone()).unwrap())
        .unwrap();
    assert!((closed.a() - via_feedback.a()).norm() < 1e-12 * motor.a().norm());
    // and the outputs: C − D K with D = 0 is C
    for w in [0.1, 10.0, 1e3] {
        let s = Complex64::new(0.0, w);
        let g = closed.eval(s);
        let x = via_feedback.eval(s);
        let c = motor.c().map(|v| Complex64::new(v, 0.0));
        assert!((c * x - &g).norm() < 1e-10 * g.norm());
    }
    assert!(matches!(
        state_feedback(&motor, &dmatrix![1.0, 2.0]),
        Err(Error::DimensionMismatch { .. })
    ));
}

#[test]
fn linearising_the_nonlinear_closed_loop_gives_a_minus_bk() {
    // the inverted pendulum and the maglev ball at their equilibria: the exact Jacobian of
    // f(x, u₀ − K(x − x₀)) is A − B K of the plant's linearisation
    let pend = Pendulum::default();
    let up = [PI, 0.0];
    let lin = linearize(&pend, &up, &[0.0]).unwrap();
    let k = place(
        lin.a(),
        lin.b(),
        &[Complex64::new(-4.0, 3.0), Complex64::new(-4.0, -3.0)],
    )
    .unwrap();
    let closed = StateFeedback::new(&pend, k.clone(), &up, &[0.0]).unwrap();
    let cl = linearize(&closed, &up, &[0.0]).unwrap();
    assert!((cl.a() - (lin.a() - lin.b() * &k)).norm() < 1e-12);
    assert!(cl.is_equilibrium(1e-12));

    let ball = Maglev::default();
    let eq = ball.equilibrium(0.01).unwrap();
    let lin = linearize(&ball, &eq.state, &[eq.voltage]).unwrap();
    let sol = lqr(
        lin.a(),
        lin.b(),
        &DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[1e4, 1.0, 1e-2])),
        &dmatrix![1e-2],
    )
    .unwrap();
    let closed = StateFeedback::new(&ball, sol.gain.clone(), &eq.state, &[eq.voltage]).unwrap();
    let cl = linearize(&closed, &eq.state, &[0.0]).unwrap();
    let want = lin.a() - lin.b() * &sol.gain;
    assert!((cl.a() - &want).norm() < 1e-10 * want.norm());
    assert!(cl.state_space().is_stable().unwrap());
}

#[test]
fn regulation_from_a_disturbed_start() {
    // the inverted pendulum from 0.4 rad off upright with an LQR gain: back within 1e-4 rad in 4 s
    let pend = Pendulum::default();
    let up = [PI, 0.0];
    let lin = linearize(&pend, &up, &[0.0]).unwrap();
    let sol = lqr(
        lin.a(),
        lin.b(),
        &dmatrix![10.0, 0.0; 0.0, 1.0],
        &dmatrix![1.0],
    )
    .unwrap();
    let closed = StateFeedback::new(&pend, sol.gain.clone(), &up, &[0.0]).unwrap();
    let sim = Rk4::new(1e-3).unwrap();
    let run = sim
        .initial_response(&closed, &[PI + 0.4, 0.0], 4.0)
        .unwrap();
    let last = run.n_samples() - 1;
    assert!(
        (run.state(0)[last] - PI).abs() < 1e-4,
        "{}",
        run.state(0)[last]
    );
    // the torque the controller asked for at t = 0
    let u = closed.control(&[PI + 0.4, 0.0], &[0.0]).unwrap();
    assert!((u[0] + sol.gain[(0, 0)] * 0.4).abs() < 1e-12);

    // for a small disturbance the nonlinear loop follows the linear one to second order
    let lin_cl = state_feedback(lin.state_space(), &sol.gain).unwrap();
    let d = 1e-3;
    let nl = sim.initial_response(&closed, &[PI + d, 0.0], 2.0).unwrap();
    let li = sim.initial_response(&lin_cl, &[d, 0.0], 2.0).unwrap();
    let dev = (0..nl.n_samples())
        .map(|k| (nl.state(0)[k] - PI - li.state(0)[k]).abs())
        .fold(0.0f64, f64::max);
    assert!(dev < 10.0 * d * d, "deviation {dev:e} vs d² = {:e}", d * d);

    // the maglev ball 2 mm below its equilibrium at 10 mm comes back
    let ball = Maglev::default();
    let eq = ball.equilibrium(0.01).unwrap();
    let lin = linearize(&ball, &eq.state, &[eq.voltage]).unwrap();
    let poles = [-30.0, -40.0, -50.0].map(|p| Complex64::new(p, 0.0));
    let k = place(lin.a(), lin.b(), &poles).unwrap();
    let closed = StateFeedback::new(&ball, k, &eq.state, &[eq.voltage]).unwrap();
    let start = [eq.state[0] + 0.002, 0.0, eq.state[2]];
    let run = sim.initial_response(&closed, &start, 1.0).unwrap();
    let last = run.n_samples() - 1;
    assert!(
        (run.state(0)[last] - 0.01).abs() < 1e-6,
        "{}",
        run.state(0)[last]
    );
}

#[test]
fn the_closed_loop_allocates_nothing_per_step() {
    let pend = Pendulum::default();
    let up = [PI, 0.0];
    let closed = StateFeedback::new(&pend, dmatrix![30.0, 6.0], &up, &[0.0]).unwrap();
    let sim = Rk4::new(1e-3).unwrap();
    let mut out = sim
        .initial_response(&closed, &[PI + 0.1, 0.0], 1.0)
        .unwrap();
    let short = allocs_of(|| {
        sim.run(
            &closed,
            &dynsys::sim::Zero(1),
            &[PI + 0.1, 0.0],
            1.0,
            Record::all().reuse(&mut out),
        )
        .unwrap();
    });
    let mut long_out = sim
        .initial_response(&closed, &[PI + 0.1, 0.0], 10.0)
        .unwrap();
    let long = allocs_of(|| {
        sim.run(
            &closed,
            &dynsys::sim::Zero(1),
            &[PI + 0.1, 0.0],
            10.0,
            Record::all().reuse(&mut long_out),
        )
        .unwrap();
    });
    assert_eq!(
        short, long,
        "allocations do not grow with the number of steps"
    );
}

#[test]
fn bad_gains_and_operating_points_are_errors() {
    let pend = Pendulum::default();
    let e = StateFeedback::new(&pend, dmatrix![1.0], &[PI, 0.0], &[0.0]).unwrap_err();
    assert!(
        matches!(e, Error::DimensionMismatch { .. }) && e.to_string().contains("gain"),
        "{e}"
    );
    let e = StateFeedback::new(&pend, dmatrix![1.0, 1.0], &[PI], &[0.0]).unwrap_err();
    assert!(e.to_string().contains("x0"), "{e}");
    let e = StateFeedback::new(&pend, dmatrix![1.0, f64::NAN], &[PI, 0.0], &[0.0]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
    let ok = StateFeedback::new(&pend, dmatrix![1.0, 1.0], &[PI, 0.0], &[0.0]).unwrap();
    assert!(ok.control(&[1.0], &[0.0]).is_err());
}
