//! Input signals and step-response figures against closed forms; superposition and time
//! invariance as properties.
use dynsys::prelude::*;
use dynsys::sim::{
    Constant, FnInputs, Hold, Input, Inputs, OnInput, Pulse, Ramp, Sampled, Sine, StepInfo,
    StepInfoOptions,
};
use proptest::prelude::*;

use crate::common::lti::{Rng, dc_motor, max_abs_diff, random_stable};

fn at<I: Input>(u: &I, t: f64) -> Vec<f64> {
    let mut v = vec![0.0; u.n_inputs()];
    u.eval(t, &mut v);
    v
}

#[test]
fn single_signals() {
    let s = StepInput {
        amplitude: 2.0,
        start: 1.0,
    };
    assert_eq!(at(&s, 0.999), [0.0]);
    assert_eq!(at(&s, 1.0), [2.0]);
    let r = Ramp {
        slope: 3.0,
        start: 1.0,
    };
    assert_eq!(at(&r, 0.5), [0.0]);
    assert_eq!(at(&r, 3.0), [6.0]);
    let w = Sine {
        amplitude: 2.0,
        omega: 3.0,
        phase: 0.5,
    };
    assert!((at(&w, 0.7)[0] - 2.0 * (2.1f64 + 0.5).sin()).abs() < 1e-15);
    let p = Pulse {
        amplitude: 5.0,
        start: 1.0,
        width: 0.5,
    };
    assert_eq!(at(&p, 0.9), [0.0]);
    assert_eq!(at(&p, 1.0), [5.0]);
    assert_eq!(at(&p, 1.49), [5.0]);
    assert_eq!(at(&p, 1.5), [0.0]);
    assert_eq!(at(&Constant(vec![1.0, -2.0]), 7.0), [1.0, -2.0]);
    assert_eq!(at(&|t: f64| t * t, 3.0), [9.0]);
}

#[test]
fn sampled_hold_and_interpolation() {
    let t = vec![0.0, 1.0, 3.0];
    let zoh = Sampled::new(t.clone(), vec![1.0, 4.0, -2.0], Hold::Zoh).unwrap();
    let lin = Sampled::new(t.clone(), vec![1.0, 4.0, -2.0], Hold::Linear).unwrap();
    assert_eq!(at(&zoh, -1.0), [1.0]);
    assert_eq!(at(&zoh, 0.5), [1.0]);
    assert_eq!(at(&zoh, 1.0), [4.0]);
    assert_eq!(at(&zoh, 2.9), [4.0]);
    assert_eq!(at(&zoh, 9.0), [-2.0]);
    assert_eq!(at(&lin, 0.5), [2.5]);
    assert_eq!(at(&lin, 2.0), [1.0]);
    assert_eq!(at(&lin, 9.0), [-2.0]);
    let two = Sampled::multi(
        t.clone(),
        vec![vec![0.0, 1.0, 3.0], vec![0.0, -1.0, -3.0]],
        Hold::Linear,
    )
    .unwrap();
    assert_eq!(at(&two, 2.0), [2.0, -2.0]);
    // bad data
    assert!(Sampled::new(vec![0.0, 0.0], vec![1.0, 2.0], Hold::Zoh).is_err());
    assert!(Sampled::new(vec![0.0, 1.0], vec![1.0], Hold::Zoh).is_err());
    assert!(Sampled::new(vec![], vec![], Hold::Zoh).is_err());
    assert!(Sampled::new(vec![0.0, f64::NAN], vec![1.0, 2.0], Hold::Zoh).is_err());
    // a linearly interpolated ramp drives a model exactly like the ramp itself
    let ss = dc_motor().select_inputs(&[0]).unwrap();
    let ts: Vec<f64> = (0..=100).map(|k| k as f64 * 1e-4).collect();
    let us: Vec<f64> = ts.iter().map(|t| 50.0 * t).collect();
    let sampled = Sampled::new(ts, us, Hold::Linear).unwrap();
    let sim = Rk4::new(1e-5).unwrap();
    let a = sim.forced_response(&ss, &sampled, &[0.0; 3], 0.01).unwrap();
    let b = sim
        .forced_response(
            &ss,
            &Ramp {
                slope: 50.0,
                start: 0.0,
            },
            &[0.0; 3],
            0.01,
        )
        .unwrap();
    assert!(max_abs_diff(a.state(1), b.state(1)) < 1e-12);
}

#[test]
fn vectors_of_signals() {
    let u = Inputs::new()
        .with(StepInput::unit())
        .with(Constant(vec![7.0, 8.0]))
        .with(|t: f64| -t);
    assert_eq!(u.n_inputs(), 4);
    assert_eq!(at(&u, 2.0), [1.0, 7.0, 8.0, -2.0]);
    let pair = (
        Ramp {
            slope: 1.0,
            start: 0.0,
        },
        StepInput::unit(),
    );
    assert_eq!(at(&pair, 3.0), [3.0, 1.0]);
    let triple = (StepInput::unit(), |t: f64| t, Constant(vec![4.0]));
    assert_eq!(at(&triple, 2.0), [1.0, 2.0, 4.0]);
    let on = OnInput {
        signal: StepInput::unit(),
        index: 1,
        n: 3,
    };
    assert_eq!(at(&on, 1.0), [0.0, 1.0, 0.0]);
    let f = FnInputs::new(2, |t, u: &mut [f64]| {
        u[0] = t;
        u[1] = 2.0 * t;
    });
    assert_eq!(at(&f, 1.5), [1.5, 3.0]);
}

#[test]
fn step_info_closed_forms() {
    // first order 1 - e^-t: rise ln 9, settling ln 50; custom limits 5-95 %, 5 % band
    let t: Vec<f64> = (0..=20_000).map(|k| k as f64 * 1e-3).collect();
    let y: Vec<f64> = t.iter().map(|t| 1.0 - (-t).exp()).collect();
    let i = StepInfo::from_signal(&t, &y, Some(1.0), &StepInfoOptions::default()).unwrap();
    // linear interpolation of a curve with |y''| <= 1: error <= h^2 / 8 / |y'|
    assert!((i.rise_time - 9f64.ln()).abs() < 1e-6);
    assert!((i.settling_time - 50f64.ln()).abs() < 1e-5);
    assert_eq!((i.overshoot, i.undershoot), (0.0, 0.0));
    let o = StepInfoOptions {
        rise_limits: (0.05, 0.95),
        settling_threshold: 0.05,
    };
    let i = StepInfo::from_signal(&t, &y, Some(1.0), &o).unwrap();
    assert!((i.rise_time - 19f64.ln()).abs() < 1e-6);
    assert!((i.settling_time - 20f64.ln()).abs() < 1e-5);
    // underdamped second order, w_n = 2, zeta = 0.3, simulated
    let (wn, z) = (2.0f64, 0.3f64);
    let g = TransferFunction::new(&[wn * wn], &[1.0, 2.0 * z * wn, wn * wn])
        .unwrap()
        .to_state_space()
        .unwrap();
    let r = Rk4::new(0.01).unwrap().step_response(&g, 0, 30.0).unwrap();
    let i = r
        .step_info_with(0, Some(1.0), &StepInfoOptions::default())
        .unwrap();
    let wd = wn * (1.0 - z * z).sqrt();
    let os = 100.0 * (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp();
    // the parabola through three samples finds the peak to O(h^2) in time, O(h^3) in value:
    // far better than the sample grid (0.01)
    assert!(
        (i.peak_time - std::f64::consts::PI / wd).abs() < 1e-4,
        "{}",
        i.peak_time
    );
    assert!((i.overshoot - os).abs() < 1e-4, "{} vs {os}", i.overshoot);
    assert!((i.peak - (1.0 + os / 100.0)).abs() < 1e-6);
    // errors
    assert!(StepInfo::from_signal(&t, &y[..10], None, &StepInfoOptions::default()).is_err());
    assert!(StepInfo::from_signal(&t, &y, Some(0.0), &StepInfoOptions::default()).is_err());
    let bad = StepInfoOptions {
        rise_limits: (0.9, 0.1),
        ..Default::default()
    };
    assert!(StepInfo::from_signal(&t, &y, None, &bad).is_err());
    let bad = StepInfoOptions {
        settling_threshold: 0.0,
        ..Default::default()
    };
    assert!(StepInfo::from_signal(&t, &y, None, &bad).is_err());
    assert!(matches!(
        r.step_info_with(3, None, &StepInfoOptions::default()),
        Err(Error::IndexOutOfRange { .. })
    ));
}

#[test]
fn undershoot_of_a_non_minimum_phase_system() {
    // (1 - s) / (s + 1)^2: y = 1 - e^-t - 2 t e^-t, minimum at t = 1/2 where y = 1 - 2 e^-1/2
    let g = TransferFunction::new(&[-1.0, 1.0], &[1.0, 2.0, 1.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let r = Rk4::new(0.01).unwrap().step_response(&g, 0, 40.0).unwrap();
    let i = r
        .step_info_with(0, Some(1.0), &StepInfoOptions::default())
        .unwrap();
    let want = -100.0 * (1.0 - 2.0 * (-0.5f64).exp());
    assert!(
        (i.undershoot - want).abs() < 1e-4,
        "{} vs {want}",
        i.undershoot
    );
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(16))]

    /// Response to a·u1 + b·u2 equals a·y1 + b·y2 (from rest).
    #[test]
    fn superposition(seed in 0u64..1000, a in -3.0f64..3.0, b in -3.0f64..3.0) {
        let mut rng = Rng::new(seed);
        let ss = random_stable(&mut rng, 3, 2, 2, 0.3);
        let sim = Rk4::new(5e-3).unwrap();
        let u1 = FnInputs::new(2, |t, u: &mut [f64]| { u[0] = (2.0 * t).sin(); u[1] = 1.0; });
        let u2 = FnInputs::new(2, |t, u: &mut [f64]| { u[0] = t; u[1] = (-t).exp(); });
        let both = FnInputs::new(2, |t, u: &mut [f64]| {
            u[0] = a * (2.0 * t).sin() + b * t;
            u[1] = a + b * (-t).exp();
        });
        let x0 = [0.0; 3];
        let r1 = sim.forced_response(&ss, &u1, &x0, 5.0).unwrap();
        let r2 = sim.forced_response(&ss, &u2, &x0, 5.0).unwrap();
        let r = sim.forced_response(&ss, &both, &x0, 5.0).unwrap();
        for i in 0..2 {
            let scale = 1.0 + r.output(i).iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for k in 0..r.n_samples() {
                let want = a * r1.output(i)[k] + b * r2.output(i)[k];
                prop_assert!((r.output(i)[k] - want).abs() <= 1e-12 * scale);
            }
        }
    }

    /// Delaying the input by s steps delays the output by s samples (from rest).
    #[test]
    fn time_invariance(seed in 0u64..1000, shift in 1usize..200) {
        let mut rng = Rng::new(seed);
        let ss = random_stable(&mut rng, 4, 1, 1, 0.3);
        let h = 1e-2;
        let sim = Rk4::new(h).unwrap();
        let tau = shift as f64 * h;
        let u = |t: f64| if t > 0.0 { 1.0 - t.cos() } else { 0.0 };
        let r = sim.forced_response(&ss, &u, &[0.0; 4], 6.0).unwrap();
        let rs = sim.forced_response(&ss, &|t: f64| u(t - tau), &[0.0; 4], 6.0 + tau).unwrap();
        let scale = 1.0 + r.output(0).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for k in 0..r.n_samples() {
            prop_assert!((rs.output(0)[k + shift] - r.output(0)[k]).abs() <= 1e-10 * scale);
        }
        for k in 0..shift {
            prop_assert_eq!(rs.output(0)[k], 0.0);
        }
    }
}

#[test]
fn signals_never_panic_on_slices_of_another_length() {
    let mut empty: [f64; 0] = [];
    let mut long = [9.0; 5];
    let sampled = Sampled::new(vec![0.0, 1.0], vec![1.0, 2.0], Hold::Linear).unwrap();
    let signals: Vec<Box<dyn Input>> = vec![
        Box::new(StepInput::unit()),
        Box::new(Ramp {
            slope: 1.0,
            start: 0.0,
        }),
        Box::new(Sine {
            amplitude: 1.0,
            omega: 1.0,
            phase: 0.0,
        }),
        Box::new(Pulse {
            amplitude: 1.0,
            start: 0.0,
            width: 1.0,
        }),
        Box::new(Constant(vec![1.0, 2.0])),
        Box::new(sampled),
        Box::new(|t: f64| t),
        Box::new(
            Inputs::new()
                .with(StepInput::unit())
                .with(Constant(vec![3.0, 4.0])),
        ),
        Box::new((StepInput::unit(), Constant(vec![2.0, 3.0]))),
        Box::new((StepInput::unit(), StepInput::unit(), StepInput::unit())),
    ];
    for s in &signals {
        s.eval(0.5, &mut empty);
        s.eval(0.5, &mut long);
    }
    // the last signal (three unit steps) wrote its three values, the rest is from earlier ones
    assert_eq!(&long[..3], &[1.0, 1.0, 1.0]);
}

/// The signal of `.0` without its promise to keep its value ([`Input::constant_until`]'s
/// default), so every step of a run on it is a general step.
struct Unheld<'a, I>(&'a I);

impl<I: Input> Input for Unheld<'_, I> {
    fn n_inputs(&self) -> usize {
        self.0.n_inputs()
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        self.0.eval(t, u)
    }
}

/// Held segments are speed only: every method (RK4 on the fixed-size and the general
/// stepper, the exact holds, the recursion of a discrete model) gives the numbers of its
/// general steps, bit for bit, on a pulse with switches inside the run and samples kept
/// every step and sparsely.
#[test]
fn held_inputs_give_the_numbers_of_general_steps() {
    let bits = |r: &Response| {
        let mut v: Vec<u64> = r.times().iter().map(|x| x.to_bits()).collect();
        for i in 0..r.n_states() {
            v.extend(r.state(i).iter().map(|x| x.to_bits()));
        }
        for i in 0..r.n_outputs() {
            v.extend(r.output(i).iter().map(|x| x.to_bits()));
        }
        v
    };
    let mut rng = Rng::new(41);
    let h = 1e-3;
    for &(n, m, p) in &[(3, 1, 1), (3, 2, 2), (4, 1, 3), (20, 1, 1)] {
        let ss = random_stable(&mut rng, n, m, p, 0.5);
        let sampled = ss.c2d(h, C2d::Zoh).unwrap();
        let pulse = OnInput {
            signal: Pulse {
                amplitude: 2.5,
                start: 0.1234,
                width: 0.3,
            },
            index: m - 1,
            n: m,
        };
        let x0: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
        // the four methods on the same model and input
        fn runs<U: Input>(
            h: f64,
            (ss, sampled): (&StateSpace, &StateSpace),
            u: &U,
            x0: &[f64],
            every: usize,
        ) -> [Response; 4] {
            let rk4 = Rk4::new(h).unwrap();
            let (zoh, foh) = (Zoh::new(h).unwrap(), Foh::new(h).unwrap());
            [
                rk4.run(ss, u, x0, 1.0, Record::every(every)).unwrap(),
                zoh.run(ss, u, x0, 1.0, Record::every(every)).unwrap(),
                foh.run(ss, u, x0, 1.0, Record::every(every)).unwrap(),
                rk4.run(sampled, u, x0, 1.0, Record::every(every)).unwrap(),
            ]
        }
        for every in [1, 7] {
            let held = runs(h, (&ss, &sampled), &pulse, &x0, every);
            let general = runs(h, (&ss, &sampled), &Unheld(&pulse), &x0, every);
            for (k, (a, b)) in held.iter().zip(&general).enumerate() {
                assert_eq!(
                    a.n_samples(),
                    1000 / every + 1 + usize::from(1000 % every != 0)
                );
                assert!(
                    bits(a) == bits(b),
                    "method {k} (rk4, zoh, foh, discrete), size {n}/{m}/{p}, every {every}"
                );
            }
        }
    }
}
