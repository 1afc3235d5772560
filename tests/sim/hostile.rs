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
