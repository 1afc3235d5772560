//! Discrete simulation and the exact holds: discrete step, impulse and forced responses
//! against python-control's, the zero-order hold against the matrix-exponential solution at a
//! step where RK4 is unstable, the first-order hold exact for ramps and piecewise-linear
//! inputs, and every method running a discrete model by its own recursion.

use super::data::{data, discrete, f, matrices, matrix, vec_f};
use dynsys::prelude::*;
use dynsys::sim::Grid;
use serde_json::Value;

/// Discrete responses against python-control's (the same recursion, the same order of
/// operations up to the matrix–vector products): 1e-12 relative to the largest output, the
/// issue's target. Measured: 3.2e-15.
const RESPONSE_TOL: f64 = 1e-12;

/// The exact holds against the matrix-exponential solution (one exponential per sample
/// time, scipy): the stepper multiplies by `e^{A h}` k times, which adds a few ulp a step
/// relative to the state's size; 1e-13 relative to the largest state over 200 steps is the
/// issue's target. Measured: 1.9e-14 (zero-order hold, stiff motor), 1.9e-15 (first-order
/// hold).
const EXACT_TOL: f64 = 1e-13;

/// Largest |a − b| over the largest |b| (a signal against its reference).
fn rel_signal(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "lengths");
    let scale = b
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Rows of a matrix value as vectors.
fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vec_f).collect()
}

#[test]
fn discrete_responses_match_python_control() {
    let mut worst = 0.0f64;
    for case in data()["responses"].as_array().unwrap() {
        let ts = f(&case["ts"]);
        let g = discrete(case, ts);
        let name = case["name"].as_str().unwrap();
        let n_samples = rows(&case["step"][0])[0].len();
        let t_end = (n_samples - 1) as f64 * ts;
        let sim = Rk4::new(1e-3).unwrap();
        for j in 0..g.n_inputs() {
            let step = sim.step_response(&g, j, t_end).unwrap();
            let imp = sim.impulse_response(&g, j, t_end).unwrap();
            assert_eq!(
                step.n_samples(),
                n_samples,
                "{name}: samples k Ts up to t_end"
            );
            for (i, want) in rows(&case["step"][j]).iter().enumerate() {
                let e = rel_signal(step.output(i), want);
                assert!(e <= RESPONSE_TOL, "{name} step u{j} -> y{i}: {e:e}");
                worst = worst.max(e);
            }
            for (i, want) in rows(&case["impulse"][j]).iter().enumerate() {
                let e = rel_signal(imp.output(i), want);
                assert!(e <= RESPONSE_TOL, "{name} impulse u{j} -> y{i}: {e:e}");
                worst = worst.max(e);
            }
        }
        // a random input sequence from a random state: the samples held between sample times
        let u = rows(&case["u"]);
        let times: Vec<f64> = (0..n_samples).map(|k| k as f64 * ts).collect();
        let input = Sampled::multi(times, u, Hold::Zoh).unwrap();
        let x0 = vec_f(&case["x0"]);
        let r = Zoh::new(0.1)
            .unwrap()
            .forced_response(&g, &input, &x0, t_end)
            .unwrap();
        for (i, want) in rows(&case["forced_y"]).iter().enumerate() {
            let e = rel_signal(r.output(i), want);
            assert!(e <= RESPONSE_TOL, "{name} forced y{i}: {e:e}");
            worst = worst.max(e);
        }
        for (i, want) in rows(&case["forced_x"]).iter().enumerate() {
            let e = rel_signal(r.state(i), want);
            assert!(e <= RESPONSE_TOL, "{name} forced x{i}: {e:e}");
        }
        assert!((r.times()[n_samples - 1] - t_end).abs() <= 4.0 * f64::EPSILON * t_end);
        assert!(
            r.times()
                .iter()
                .enumerate()
                .all(|(k, &t)| t == k as f64 * ts)
        );
    }
    println!("discrete responses vs python-control: worst {worst:.2e}");
}

/// The dc motor with La = 0.2 mH (electrical pole near −1e4 1/s): at h = 1 ms, `h |λ| ≈ 10`,
/// far outside RK4's stability interval [−2.78, 0]. The zero-order hold follows the exact
/// step response (a matrix exponential per sample time, scipy) to 1e-13.
#[test]
fn zero_order_hold_is_exact_where_rk4_is_unstable() {
    let m = &data()["stiff_motor"];
    let [a, b, c, d] = matrices(m);
    let motor = StateSpace::new(a, b, c, d).unwrap();
    let (h, n) = (f(&m["h"]), m["n_steps"].as_u64().unwrap() as usize);
    let fastest = motor
        .poles()
        .unwrap()
        .iter()
        .fold(0.0f64, |w, p| w.max(p.norm()));
    assert!(
        h * fastest > 2.79,
        "RK4 is unstable at this step: h |λ| = {}",
        h * fastest
    );
    let r = Zoh::new(h)
        .unwrap()
        .step_response(&motor, 0, n as f64 * h)
        .unwrap();
    assert_eq!(r.n_samples(), n + 1);
    let want = rows(&m["x"]);
    let mut worst = 0.0f64;
    for i in 0..3 {
        let col: Vec<f64> = want.iter().map(|x| x[i]).collect();
        let e = rel_signal(r.state(i), &col);
        assert!(e <= EXACT_TOL, "state {i}: {e:e}");
        worst = worst.max(e);
    }
    println!("zoh stepper vs exact (stiff motor, h = 1 ms): {worst:.2e}");
    // RK4 at the same step diverges (or refuses the step)
    match Rk4::new(h).unwrap().step_response(&motor, 0, n as f64 * h) {
        Err(_) => {}
        Ok(r) => {
            let peak = r.output(0).iter().fold(0.0f64, |w, v| w.max(v.abs()));
            assert!(
                peak > 1e6,
                "RK4 at h |λ| = 10 should blow up, peak {peak:e}"
            );
        }
    }
}

#[test]
fn first_order_hold_is_exact_for_ramps_and_piecewise_linear_inputs() {
    let m = &data()["fin_servo_foh"];
    let [a, b, c, d] = matrices(m);
    let servo = StateSpace::new(a, b, c, d).unwrap();
    let (h, n) = (f(&m["h"]), m["n_steps"].as_u64().unwrap() as usize);
    let t_end = n as f64 * h;
    let sim = Foh::new(h).unwrap();
    let ramp = sim
        .forced_response(
            &servo,
            &Ramp {
                slope: 1.0,
                start: 0.0,
            },
            &[0.0; 2],
            t_end,
        )
        .unwrap();
    let knots_t = vec_f(&m["knots_t"]);
    let knots_v = vec_f(&m["knots_v"]);
    let pl = Sampled::new(knots_t, knots_v, Hold::Linear).unwrap();
    let piecewise = sim.forced_response(&servo, &pl, &[0.0; 2], t_end).unwrap();
    let mut worst = 0.0f64;
    for (r, key) in [(&ramp, "ramp_x"), (&piecewise, "pl_x")] {
        let want = rows(&m[key]);
        for i in 0..2 {
            let col: Vec<f64> = want.iter().map(|x| x[i]).collect();
            let e = rel_signal(r.state(i), &col);
            assert!(e <= EXACT_TOL, "{key} state {i}: {e:e}");
            worst = worst.max(e);
        }
    }
    println!("foh stepper vs exact (fin servo, ramp and piecewise linear): {worst:.2e}");
    // the zero-order hold is of first order only for the ramp: visibly off at this step
    let zoh = Zoh::new(h)
        .unwrap()
        .forced_response(
            &servo,
            &Ramp {
                slope: 1.0,
                start: 0.0,
            },
            &[0.0; 2],
            t_end,
        )
        .unwrap();
    let want: Vec<f64> = rows(&m["ramp_x"]).iter().map(|x| x[1]).collect();
    assert!(rel_signal(zoh.state(1), &want) > 1e-4);
}

/// A discrete model runs its recursion, whatever the method and its step: the same samples
/// from Rk4 (any h), Zoh and Foh, and the recursion written out by hand.
#[test]
fn every_method_runs_a_discrete_model_by_its_recursion() {
    let g = TransferFunction::new(&[4.0], &[1.0, 1.2, 4.0])
        .unwrap()
        .to_state_space()
        .unwrap()
        .c2d(0.1, C2d::Zoh)
        .unwrap();
    let t_end = 3.05; // 30 samples: the last at 3.0, at or before t_end
    let u = Sine {
        amplitude: 1.0,
        omega: 2.0,
        phase: 0.3,
    };
    let x0 = [0.2, -0.1];
    let a = Rk4::new(1e-4)
        .unwrap()
        .forced_response(&g, &u, &x0, t_end)
        .unwrap();
    let b = Zoh::new(7.0)
        .unwrap()
        .forced_response(&g, &u, &x0, t_end)
        .unwrap();
    let c = Foh::new(0.01)
        .unwrap()
        .forced_response(&g, &u, &x0, t_end)
        .unwrap();
    assert_eq!(a.n_samples(), 31);
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert!((a.times()[30] - 3.0).abs() < 1e-15);
    // x[k+1] = A x[k] + B u(k Ts), y[k] = C x[k] + D u(k Ts)
    let (am, bm, cm, dm) = (g.a(), g.b(), g.c(), g.d());
    let mut x = DVector::from_column_slice(&x0);
    for k in 0..=30 {
        let t = a.times()[k];
        let uk = (2.0 * t + 0.3).sin();
        let y = (cm * &x)[0] + dm[(0, 0)] * uk;
        assert!(
            (a.output(0)[k] - y).abs() <= 1e-14 * (1.0 + y.abs()),
            "k = {k}"
        );
        x = am * &x + bm.column(0) * uk;
    }
    // the grid of a discrete model: its samples
    assert_eq!(Grid::sampled(0.1, 0.0, t_end).unwrap().n_steps, 30);
}

/// The holds run every destination of the one run surface: decimated, reused, streamed, with
/// the same samples as a full run.
#[test]
fn the_holds_share_the_run_surface() {
    let g = TransferFunction::new(&[1.0, 3.0], &[1.0, 3.0, 2.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let sim = Zoh::new(0.01).unwrap();
    let full = sim.step_response(&g, 0, 1.0).unwrap();
    let every = sim
        .run(&g, &StepInput::unit(), &[0.0; 2], 1.0, Record::every(10))
        .unwrap();
    assert_eq!(every.n_samples(), 11);
    assert_eq!(every.output(0)[5], full.output(0)[50]);
    let mut reused = Response::default();
    sim.run(
        &g,
        &StepInput::unit(),
        &[0.0; 2],
        1.0,
        Record::all().reuse(&mut reused),
    )
    .unwrap();
    assert_eq!(reused, full);
    let mut last = 0.0;
    sim.run(
        &g,
        &StepInput::unit(),
        &[0.0; 2],
        1.0,
        Record::all().stream(|_, _, y| last = y[0]),
    )
    .unwrap();
    assert_eq!(last, *full.output(0).last().unwrap());
    // the exact step response: 1.5 − 2 e^{−t} + 0.5 e^{−2t}
    for (k, &t) in full.times().iter().enumerate() {
        let want = 1.5 - 2.0 * (-t).exp() + 0.5 * (-2.0 * t).exp();
        assert!((full.output(0)[k] - want).abs() < 1e-14, "t = {t}");
    }
    // impulse: x(0+) = B, then the free response: 2 e^{−2t} − e^{−t} ... y = C e^{At} B
    let imp = Foh::new(0.05)
        .unwrap()
        .impulse_response(&g, 0, 1.0)
        .unwrap();
    for (k, &t) in imp.times().iter().enumerate() {
        let want = 2.0 * (-t).exp() - (-2.0 * t).exp();
        assert!((imp.output(0)[k] - want).abs() < 1e-14, "t = {t}");
    }
    // bad input is refused before the loop, as for Rk4
    assert!(matches!(
        sim.step_response(&g, 3, 1.0),
        Err(Error::IndexOutOfRange { .. })
    ));
    assert!(matches!(
        sim.initial_response(&g, &[0.0], 1.0),
        Err(Error::LengthMismatch { .. })
    ));
    assert!(Zoh::new(0.0).is_err() && Foh::new(f64::NAN).is_err());
}

/// Larger models run the general (heap-matrix) stepper: the same answer as the fixed-size
/// path gives for each of their decoupled parts.
#[test]
fn general_stepper_equals_the_fixed_size_one() {
    let blocks: Vec<StateSpace> = (0..3)
        .map(|k| {
            TransferFunction::new(
                &[1.0 + k as f64],
                &[1.0, 1.0 + 0.5 * k as f64, 2.0 + k as f64],
            )
            .unwrap()
            .to_state_space()
            .unwrap()
        })
        .collect();
    // block-diagonal 6 states, 3 inputs, 3 outputs
    let (mut a, mut b, mut c) = (
        DMatrix::zeros(6, 6),
        DMatrix::zeros(6, 3),
        DMatrix::zeros(3, 6),
    );
    for (k, blk) in blocks.iter().enumerate() {
        a.view_mut((2 * k, 2 * k), (2, 2)).copy_from(blk.a());
        b.view_mut((2 * k, k), (2, 1)).copy_from(blk.b());
        c.view_mut((k, 2 * k), (1, 2)).copy_from(blk.c());
    }
    let big = StateSpace::new(a, b, c, DMatrix::zeros(3, 3)).unwrap();
    for sim_foh in [false, true] {
        for (k, blk) in blocks.iter().enumerate() {
            let (whole, part) = if sim_foh {
                let s = Foh::new(0.05).unwrap();
                (
                    s.step_response(&big, k, 2.0).unwrap(),
                    s.step_response(blk, 0, 2.0).unwrap(),
                )
            } else {
                let s = Zoh::new(0.05).unwrap();
                (
                    s.step_response(&big, k, 2.0).unwrap(),
                    s.step_response(blk, 0, 2.0).unwrap(),
                )
            };
            let e = rel_signal(whole.output(k), part.output(0));
            assert!(e < 1e-14, "block {k} (foh: {sim_foh}): {e:e}");
        }
    }
    // and the discrete recursion of the big model
    let d = big.c2d(0.05, C2d::Zoh).unwrap();
    let r = Rk4::new(1.0).unwrap().step_response(&d, 1, 2.0).unwrap();
    let z = Zoh::new(0.05).unwrap().step_response(&big, 1, 2.0).unwrap();
    assert!(rel_signal(r.output(1), z.output(1)) < 1e-14);
    // an empty grid and a state-less model run too
    let gain = StateSpace::from_gain(matrix(&serde_json::json!([[2.0]]), 1, 1)).unwrap();
    let r = Zoh::new(0.1).unwrap().step_response(&gain, 0, 0.0).unwrap();
    assert_eq!((r.n_samples(), r.output(0)[0]), (1, 2.0));
}
