//! Hostile input to the simulator (issue 11, "no silent wrong answers"): careless steps
//! beyond RK4's stability region, step_info of responses that are no single-output step
//! response from rest, non-finite inputs and outputs, sizes beyond the documented limits, and
//! malformed JSON for the run's serde types. Nothing here may panic, hang past a second,
//! allocate past its documented limit, or return `Ok` with a wrong or non-finite value.

use dynsys::models::dc_motor::{DcMotor, DcMotorParams};
use dynsys::prelude::*;
use dynsys::sim::{StepInfo, StepInfoOptions};

fn lag3() -> StateSpace {
    TransferFunction::new(&[1.0], &[1.0, 3.0, 3.0, 1.0])
        .unwrap()
        .to_state_space()
        .unwrap()
}

/// The unit-step response of 1/(s+1)³, `1 − e^{−t} (1 + t + t²/2)`, and the time it reaches
/// `level` (Newton on the closed form; the response is increasing).
fn lag3_crossing(level: f64) -> f64 {
    let y = |t: f64| 1.0 - (-t).exp() * (1.0 + t + 0.5 * t * t);
    let dy = |t: f64| 0.5 * t * t * (-t).exp();
    let mut t = 2.0;
    for _ in 0..100 {
        t -= (y(t) - level) / dy(t);
    }
    assert!((y(t) - level).abs() < 1e-15);
    t
}

// ------------------------------------------------------------------ step_info

/// The case: 1/(s+1)³ run to t = 10 s reported y_ss = 0.9972 (the last sample), a
/// rise time 0.034 s and a settling time 0.17 s off the exact ones. With the dc gain as the
/// steady state, interpolated rise and settling times are within 1e-4 of the exact ones on a
/// grid of t_end / 20 000.
#[test]
fn step_info_takes_the_models_dc_gain() {
    let t_end = 10.0;
    let r = Rk4::new(t_end / 20_000.0)
        .unwrap()
        .step_response(&lag3(), 0, t_end)
        .unwrap();
    let info = r.step_info().unwrap();
    assert_eq!(info.steady_state, 1.0);
    let rise = lag3_crossing(0.9) - lag3_crossing(0.1);
    let settle = lag3_crossing(0.98);
    assert!(
        (info.rise_time - rise).abs() < 1e-4,
        "{} vs {rise}",
        info.rise_time
    );
    assert!(
        (info.settling_time - settle).abs() < 1e-4,
        "{} vs {settle}",
        info.settling_time
    );
    // the bare signal's figures are still there, by asking for them
    let bare =
        StepInfo::from_signal(r.times(), r.output(0), None, &StepInfoOptions::default()).unwrap();
    assert!((bare.steady_state - 0.9972).abs() < 1e-4);
}

/// `DcMotor::state_space()` has three outputs, output 0 the armature current: its step_info
/// reported 11 475 % overshoot. A MIMO response never silently gives output 0's figures.
#[test]
fn step_info_of_a_mimo_response_names_its_output() {
    let motor = DcMotor::default().state_space();
    let r = Rk4::new(1e-5)
        .unwrap()
        .step_response(&motor, 0, 0.1)
        .unwrap();
    let e = r.step_info().unwrap_err();
    assert!(e.to_string().contains("3 outputs"), "{e}");
    // the speed: its steady state is the dc gain Ki / (Ra Bm + Ki Kb)
    let p = DcMotorParams::default();
    let info = r.step_info_of(dynsys::models::dc_motor::WM).unwrap();
    let want = p.ki / (p.ra * p.bm + p.ki * p.kb);
    assert!(((info.steady_state - want) / want).abs() < 1e-12);
    // the angle integrates the step: no steady state
    let e = r.step_info_of(dynsys::models::dc_motor::THETA).unwrap_err();
    assert!(e.to_string().contains("integrates"), "{e}");
    // the current settles to the dc gain Bm / (Ra Bm + Ki Kb), not its peak
    let i = r.step_info_of(dynsys::models::dc_motor::IA).unwrap();
    assert!(((i.steady_state - p.bm / (p.ra * p.bm + p.ki * p.kb)) / i.steady_state).abs() < 1e-12);
}

/// An unstable or oscillating model has no steady state: an error, not figures.
#[test]
fn step_info_of_a_model_without_steady_state_is_an_error() {
    let sim = Rk4::new(1e-3).unwrap();
    let unstable = TransferFunction::new(&[1.0], &[1.0, -1.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let e = sim
        .step_response(&unstable, 0, 1.0)
        .unwrap()
        .step_info()
        .unwrap_err();
    assert!(e.to_string().contains("no steady state"), "{e}");
    let oscillator = TransferFunction::new(&[1.0], &[1.0, 0.0, 1.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    assert!(
        sim.step_response(&oscillator, 0, 1.0)
            .unwrap()
            .step_info()
            .is_err()
    );
    // ... unless the caller says what the figures refer to
    let r = sim.step_response(&oscillator, 0, 10.0).unwrap();
    let info = r
        .step_info_with(0, Some(1.0), &StepInfoOptions::default())
        .unwrap();
    assert!((info.peak - 2.0).abs() < 1e-6);
}

/// `StepInfo::from_signal` with times out of order panicked in `clamp`.
#[test]
fn step_info_of_times_out_of_order_is_an_error() {
    let o = StepInfoOptions::default();
    for t in [
        [0.0, 2.0, 1.0, 3.0],
        [0.0, 1.0, 1.0, 2.0],
        [3.0, 2.0, 1.0, 0.0],
    ] {
        let y = [0.0, 0.5, 1.2, 1.0];
        let e = StepInfo::from_signal(&t, &y, None, &o).unwrap_err();
        assert!(e.to_string().contains("increase"), "{t:?}: {e}");
    }
}

// ------------------------------------------------------------------ the step-size trap

/// The case: `x' = −1e4 x + 1e4 u` with h = 1e-3 returned `Ok` and −1.6e123 after
/// 0.05 s (R(−10) = 291 per step). Now an error naming the mode and the largest stable step,
/// and pointing to the exact zero-order-hold stepper.
#[test]
fn a_step_beyond_the_stability_region_is_refused() {
    let g = StateSpace::new(
        nalgebra::dmatrix![-1e4],
        nalgebra::dmatrix![1e4],
        nalgebra::dmatrix![1.0],
        nalgebra::dmatrix![0.0],
    )
    .unwrap();
    let e = Rk4::new(1e-3)
        .unwrap()
        .step_response(&g, 0, 0.05)
        .unwrap_err();
    match &e {
        Error::UnstableStep {
            step,
            mode,
            growth,
            largest_stable_step,
        } => {
            assert_eq!(*step, 1e-3);
            assert_eq!(*mode, Complex64::new(-1e4, 0.0));
            assert!((growth - 291.0).abs() < 1e-9);
            // the real-axis limit of RK4, h |λ| = 2.7853
            assert!((largest_stable_step * 1e4 - 2.785293563405282).abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
    let text = e.to_string();
    assert!(
        text.contains("-10000") && text.contains("2.785e-4 s"),
        "{text}"
    );
    assert!(text.contains("Zoh"), "{text}");
    // below the limit the run is accurate to RK4's error
    let r = Rk4::new(2e-4).unwrap().step_response(&g, 0, 0.05).unwrap();
    assert!((r.output(0).last().unwrap() - 1.0).abs() < 1e-12);
    // the advice functions
    let h = Rk4::largest_stable_step(&g, &StepInput::unit(), &[0.0]).unwrap();
    assert!((h * 1e4 - 2.785293563405282).abs() < 1e-9);
    let h = Rk4::step_for_accuracy(&g, &StepInput::unit(), &[0.0], 1e-10).unwrap();
    assert!(h < 1e-5 && h > 1e-6, "{h}");
}

/// The dc motor: a 1 ms step on a motor with an electrical time constant of 0.1 ms.
#[test]
fn the_dc_motor_with_a_careless_step_is_refused() {
    let motor = DcMotor::new(DcMotorParams {
        la: 1e-4,
        ..DcMotorParams::default()
    })
    .unwrap();
    let sim = Rk4::new(1e-3).unwrap();
    for r in [
        sim.step_response(&motor.voltage_to_speed(), 0, 1.0),
        sim.step_response(&motor.state_space(), 0, 1.0),
    ] {
        match r {
            Err(Error::UnstableStep {
                mode,
                largest_stable_step,
                ..
            }) => {
                assert!(mode.re < -1e4, "{mode}");
                assert!(largest_stable_step < 2e-4 && largest_stable_step > 1e-4);
            }
            other => panic!("{other:?}"),
        }
    }
}

/// Marginal modes (an undamped oscillator) are stable under RK4 up to h ω = 2√2; a step
/// beyond makes them grow: refused. Integrators never limit the step.
#[test]
fn marginal_modes_and_integrators() {
    let osc = TransferFunction::new(&[1.0], &[1.0, 0.0, 100.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let limit = 8f64.sqrt() / 10.0;
    // runs of exactly 20 steps (the grid's step is the step asked for)
    let (below, above) = (0.99 * limit, 1.01 * limit);
    assert!(
        Rk4::new(below)
            .unwrap()
            .initial_response(&osc, &[1.0, 0.0], 20.0 * below)
            .is_ok()
    );
    assert!(matches!(
        Rk4::new(above)
            .unwrap()
            .initial_response(&osc, &[1.0, 0.0], 20.0 * above),
        Err(Error::UnstableStep { .. })
    ));
    let double_integrator = TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    assert!(
        Rk4::new(10.0)
            .unwrap()
            .step_response(&double_integrator, 0, 100.0)
            .is_ok()
    );
}

/// A nonlinear model is checked at its start with the exact Jacobian: the pendulum
/// `θ'' = −(g/l) sin θ` with g/l = 1e6 at h = 0.01 (|hλ| = 10 on the imaginary axis).
#[test]
fn a_nonlinear_model_is_checked_with_its_jacobian_at_the_start() {
    struct Stiff;
    impl Dynamics for Stiff {
        fn n_states(&self) -> usize {
            2
        }
        fn n_inputs(&self) -> usize {
            0
        }
        fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
            dx[0] = x[1];
            dx[1] = -(x[0].sin() * 1e6);
        }
    }
    let e = Rk4::new(1e-2)
        .unwrap()
        .initial_response(&Stiff, &[0.1, 0.0], 1.0)
        .unwrap_err();
    match e {
        Error::UnstableStep { mode, .. } => {
            assert!((mode.im.abs() - 1e3 * 0.1f64.cos().sqrt()).abs() < 1e-6)
        }
        other => panic!("{other:?}"),
    }
    let h = Rk4::largest_stable_step(&Stiff, &Zero(0), &[0.1, 0.0]).unwrap();
    assert!(
        Rk4::new(0.9 * h)
            .unwrap()
            .initial_response(&Stiff, &[0.1, 0.0], 0.01)
            .is_ok()
    );
    // a model whose Jacobian is not finite at the start is run unchecked (√x at 0)
    struct Tank;
    impl Dynamics for Tank {
        fn n_states(&self) -> usize {
            1
        }
        fn n_inputs(&self) -> usize {
            0
        }
        fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
            dx[0] = -(x[0].abs().sqrt());
        }
    }
    assert!(
        Rk4::new(1e-3)
            .unwrap()
            .initial_response(&Tank, &[0.0], 0.01)
            .is_ok()
    );
    assert!(Rk4::largest_stable_step(&Tank, &Zero(0), &[0.0]).is_err());
}

/// A delay model is checked at the step its run takes (the inner grid), with its core's A.
#[test]
fn a_delay_model_is_checked_at_its_inner_step() {
    let fast = TransferFunction::new(&[1e4], &[1.0, 1e4])
        .unwrap()
        .to_state_space()
        .unwrap();
    let d = DelayedSystem::new(fast, 0.05, 0.0).unwrap();
    assert!(matches!(
        Rk4::new(1e-3).unwrap().step_response(&d, 0, 0.2),
        Err(Error::UnstableStep { .. })
    ));
    assert!(Rk4::new(2e-4).unwrap().step_response(&d, 0, 0.2).is_ok());
}

// ------------------------------------------------------------------ bounded work

fn lag() -> StateSpace {
    TransferFunction::new(&[1.0], &[1.0, 1.0])
        .unwrap()
        .to_state_space()
        .unwrap()
}

/// Runs `f` and checks that it returned within a second (generous for a debug build).
fn quick<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let t = std::time::Instant::now();
    let out = f();
    assert!(
        t.elapsed() < std::time::Duration::from_secs(1),
        "{what}: {:?}",
        t.elapsed()
    );
    out
}

/// `step(&g, 1e12)` with h = 1e-3 tried to allocate petabytes and aborted; `every(1e9)` over
/// such a span ran for days. Both are refused before any work: more than 10⁹ steps.
#[test]
fn sizes_beyond_the_documented_limits_are_refused_at_once() {
    use dynsys::limits::{MAX_STEPS, MAX_STORED_VALUES};
    let sim = Rk4::new(1e-3).unwrap();
    let g = lag();
    for e in [
        quick("step 1e12", || sim.step_response(&g, 0, 1e12).unwrap_err()),
        quick("every 1e9", || {
            sim.run(
                &g,
                &StepInput::unit(),
                &[0.0],
                1e12,
                Record::every(1_000_000_000),
            )
            .unwrap_err()
        }),
        quick("stream", || {
            sim.run(
                &g,
                &StepInput::unit(),
                &[0.0],
                1e12,
                Record::all().stream(|_, _, _| {}),
            )
            .unwrap_err()
        }),
        quick("nonlinear", || {
            sim.initial_response(&dynsys::sim::AsDynamics(&g), &[1.0], 1e12)
                .unwrap_err()
        }),
    ] {
        match e {
            Error::TooLarge { limit, .. } => assert_eq!(limit, MAX_STEPS as f64),
            other => panic!("{other:?}"),
        }
    }
    // storage: 10⁸ steps are allowed, 10⁸ samples of 3 values are not stored
    let e = quick("storage", || sim.step_response(&g, 0, 1e5).unwrap_err());
    match e {
        Error::TooLarge {
            limit, requested, ..
        } => {
            assert_eq!(limit, MAX_STORED_VALUES as f64);
            assert_eq!(requested, 3.0 * (1e8 + 1.0));
        }
        other => panic!("{other:?}"),
    }
    // ... unless they are decimated or streamed
    let r = quick("decimated", || {
        Rk4::new(1e-2)
            .unwrap()
            .run(&g, &StepInput::unit(), &[0.0], 100.0, Record::every(1_000))
            .unwrap()
    });
    assert_eq!(r.n_samples(), 11);
    // the message reads: counts as counts, the step in scientific notation
    let e = sim.step_response(&g, 0, 1e12).unwrap_err().to_string();
    assert!(
        e.contains("1000000000000000") && e.contains("h = 0.001"),
        "{e}"
    );
    assert!(!e.contains("000000000000000000000"), "{e}");
    // a work space too large for memory is an error at its use, not an abort
    let mut w = dynsys::sim::Rk4Work::<f64>::new(usize::MAX);
    let e = Rk4::step(
        &dynsys::sim::AsDynamics(&g),
        0.0,
        0.1,
        &mut [0.0],
        &[1.0],
        &[1.0],
        &[1.0],
        &mut w,
    );
    assert!(e.is_err());
    // logspace and maclaurin of absurd sizes
    assert!(matches!(
        quick("logspace", || logspace(0.0, 1.0, usize::MAX)),
        Err(Error::TooLarge { .. })
    ));
    assert!(matches!(
        quick("maclaurin", || dynsys::delay::maclaurin(1.0, usize::MAX)),
        Err(Error::TooLarge { .. })
    ));
    assert!(logspace(f64::NAN, 1.0, 3).is_err());
    assert!(logspace(0.0, 400.0, 3).is_err());
}

/// `Rk4::new(1e13)` then a 1 s run took 0 steps and returned t = 0 only.
#[test]
fn a_step_longer_than_the_run_is_one_step() {
    let r = Rk4::new(1e13)
        .unwrap()
        .step_response(&dynsys::sim::AsDynamics(&lag()), 0, 1.0);
    // one step of 1 s of 1/(s+1): stable (hλ = −1), the RK4 value of the step response
    let r = r.unwrap();
    assert_eq!(r.times(), &[0.0, 1.0]);
    let rk4 = 1.0 - (1.0 - 1.0 + 0.5 - 1.0 / 6.0 + 1.0 / 24.0);
    assert!((r.output(0)[1] - rk4).abs() < 1e-15, "{}", r.output(0)[1]);
}

// ------------------------------------------------------------------ non-finite signals

/// `OnInput { index: 3, n: 1 }` dropped the signal silently.
#[test]
fn on_input_beyond_its_inputs_is_an_error() {
    let u = OnInput {
        signal: StepInput::unit(),
        index: 3,
        n: 1,
    };
    let e = Rk4::new(0.1)
        .unwrap()
        .run(&lag(), &u, &[0.0], 1.0, Record::all())
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::IndexOutOfRange {
                index: 3,
                len: 1,
                ..
            }
        ),
        "{e}"
    );
}

/// A NaN input was reported as "diverged" (or flowed into an `Ok` response through D); a NaN
/// user output flowed into an `Ok` response.
#[test]
fn non_finite_inputs_and_outputs_are_named() {
    let sim = Rk4::new(0.1).unwrap();
    let e = sim
        .run(&lag(), &|_t: f64| f64::NAN, &[0.0], 1.0, Record::all())
        .unwrap_err();
    assert!(
        matches!(e, Error::NonFinite { .. }) && e.to_string().contains("input"),
        "{e}"
    );
    // NaN from t = 0.5 on: the step that diverges names the input and its time
    let late = |t: f64| if t >= 0.5 { f64::NAN } else { 1.0 };
    let e = sim
        .run(&lag(), &late, &[0.0], 1.0, Record::all())
        .unwrap_err();
    assert!(e.to_string().contains("input signal at t = 0.5"), "{e}");
    // through D only (a static gain, no state to diverge): the output is not finite
    let d_only = StateSpace::from_gain(nalgebra::dmatrix![1.0, 2.0]).unwrap();
    let u = dynsys::sim::FnInputs::new(2, |t, u: &mut [f64]| {
        u[0] = if t > 0.3 { f64::INFINITY } else { 0.0 };
        u[1] = 1.0;
    });
    for e in [
        sim.run(&d_only, &u, &[], 1.0, Record::all()).unwrap_err(),
        sim.run(&d_only, &u, &[], 1.0, Record::all().stream(|_, _, _| {}))
            .unwrap_err(),
    ] {
        assert!(e.to_string().contains("output 0"), "{e}");
    }
    // a model whose outputs are NaN
    struct NanOut;
    impl Dynamics for NanOut {
        fn n_states(&self) -> usize {
            1
        }
        fn n_inputs(&self) -> usize {
            0
        }
        fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
            dx[0] = -x[0];
        }
        fn outputs<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], y: &mut [T]) {
            y[0] = x[0].ln();
        }
    }
    let e = sim.initial_response(&NanOut, &[-1.0], 1.0).unwrap_err();
    assert!(matches!(e, Error::NonFinite { index: 0, .. }), "{e}");
    // more outputs than states with the default outputs panicked
    struct Wide;
    impl Dynamics for Wide {
        fn n_states(&self) -> usize {
            1
        }
        fn n_inputs(&self) -> usize {
            0
        }
        fn n_outputs(&self) -> usize {
            3
        }
        fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
            dx[0] = -x[0];
        }
    }
    let e = sim.initial_response(&Wide, &[1.0], 1.0).unwrap_err();
    assert!(e.to_string().contains("must implement outputs"), "{e}");
}
