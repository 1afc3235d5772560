//! Lane batches (feature `rayon`): LTI variants of equal sizes run several in lockstep, and
//! every variant's results equal its single run (`Rk4::run`), bit for bit — whatever its
//! neighbours, its input (held or smooth, switching at its own times), its initial state,
//! where the samples go, or whether a neighbour diverges. (Single runs of a held input that
//! keep every sample step in loops of their own — through the sink, or straight into a
//! response's storage — and lane groups in the general loop, so these tests hold each
//! against the other.)
#![cfg(feature = "rayon")]
use dynsys::prelude::*;
use dynsys::sim::{Each, FnInputs, OnInput, Pulse, Sine};
use nalgebra::DMatrix;

use crate::common::lti::{Rng, random_stable};

/// Bit-for-bit equality of two responses (NaN-free here, so `==` on the bits is `==`).
fn same_bits(a: &Response, b: &Response) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    a.n_samples() == b.n_samples()
        && bits(a.times()) == bits(b.times())
        && (0..a.n_states()).all(|i| bits(a.state(i)) == bits(b.state(i)))
        && (0..a.n_outputs()).all(|i| bits(a.output(i)) == bits(b.output(i)))
}

/// A signal per variant: held (steps and pulses at their own times) or smooth, on input 0.
enum Signal {
    Step(StepInput),
    Pulse(Pulse),
    Sine(Sine),
}

impl dynsys::sim::Input for Signal {
    fn n_inputs(&self) -> usize {
        1
    }
    fn eval(&self, t: f64, u: &mut [f64]) {
        match self {
            Signal::Step(s) => s.eval(t, u),
            Signal::Pulse(p) => p.eval(t, u),
            Signal::Sine(s) => s.eval(t, u),
        }
    }
    fn constant_until(&self, t: f64) -> f64 {
        match self {
            Signal::Step(s) => s.constant_until(t),
            Signal::Pulse(p) => p.constant_until(t),
            Signal::Sine(s) => s.constant_until(t),
        }
    }
}

fn signal(k: usize) -> Signal {
    let s = k as f64;
    match k % 3 {
        0 => Signal::Step(StepInput {
            amplitude: 1.0 + 0.1 * s,
            start: 0.013 * s,
        }),
        1 => Signal::Pulse(Pulse {
            amplitude: -0.5 - s,
            start: 0.007 * s,
            width: 0.05 + 0.01 * s,
        }),
        _ => Signal::Sine(Sine {
            amplitude: 1.0,
            omega: 3.0 + s,
            phase: 0.1 * s,
        }),
    }
}

#[test]
fn lane_batches_equal_single_runs_bit_for_bit() {
    let mut rng = Rng::new(1616);
    let sim = Rk4::new(1e-3).unwrap();
    let t_end = 0.3; // 300 steps: several folds of the split state, held and smooth spans
    for &(n, m, p) in &[
        (1, 1, 1),
        (2, 1, 2),
        (3, 1, 1),
        (3, 2, 3),
        (4, 1, 1),
        (5, 2, 1),
        (8, 1, 2),
        (11, 1, 1),
        (16, 1, 1),
        (20, 1, 1), // above the fixed sizes: one by one, still equal
    ] {
        // 13 variants: not a multiple of any lane width, so the last group is partial
        let models: Vec<StateSpace> = (0..13)
            .map(|_| random_stable(&mut rng, n, m, p, 0.5))
            .collect();
        let signals: Vec<OnInput<Signal>> = (0..13)
            .map(|k| OnInput {
                signal: signal(k),
                index: 0,
                n: m,
            })
            .collect();
        // some variants start at rest (their fold count starts when they move), some not
        let x0s: Vec<Vec<f64>> = (0..13)
            .map(|k| {
                if k % 4 == 0 {
                    vec![0.0; n]
                } else {
                    (0..n).map(|_| rng.uniform()).collect()
                }
            })
            .collect();
        for every in [1, 7] {
            let single: Vec<Response> = (0..13)
                .map(|k| {
                    sim.run(
                        &models[k],
                        &signals[k],
                        &x0s[k],
                        t_end,
                        Record::every(every),
                    )
                    .unwrap()
                })
                .collect();
            let fresh = sim.run_batch(
                &models,
                Each(&signals),
                Each(&x0s),
                t_end,
                Record::every(every),
            );
            let mut reused = Vec::new();
            let status = sim.run_batch(
                &models,
                Each(&signals),
                Each(&x0s),
                t_end,
                Record::every(every).reuse_each(&mut reused),
            );
            let finals = sim.run_batch(
                &models,
                Each(&signals),
                Each(&x0s),
                t_end,
                Record::every(every).summary(|r| r.clone()),
            );
            let streamed = std::sync::Mutex::new(vec![Vec::new(); 13]);
            let stream_status = sim.run_batch(
                &models,
                Each(&signals),
                Each(&x0s),
                t_end,
                Record::every(every).stream_each(|i, t, x, y| {
                    let mut s = streamed.lock().unwrap();
                    s[i].push(t.to_bits());
                    s[i].extend(x.iter().chain(y).map(|v| v.to_bits()));
                }),
            );
            let streamed = streamed.into_inner().unwrap();
            for k in 0..13 {
                let what = format!("n={n} m={m} p={p} every={every} variant {k}");
                assert!(
                    same_bits(fresh[k].as_ref().unwrap(), &single[k]),
                    "{what}: new"
                );
                assert!(
                    status[k].is_ok() && same_bits(&reused[k], &single[k]),
                    "{what}: reused"
                );
                assert!(
                    same_bits(finals[k].as_ref().unwrap(), &single[k]),
                    "{what}: summary"
                );
                assert!(stream_status[k].is_ok());
                let want: Vec<u64> = (0..single[k].n_samples())
                    .flat_map(|j| {
                        let r = &single[k];
                        std::iter::once(r.times()[j])
                            .chain((0..n).map(move |i| r.state(i)[j]))
                            .chain((0..p).map(move |i| r.output(i)[j]))
                            .map(f64::to_bits)
                    })
                    .collect();
                assert_eq!(streamed[k], want, "{what}: streamed");
            }
        }
    }
}

#[test]
fn shared_input_and_state_batches_equal_single_runs() {
    // run_batch's first form (one input and one initial state for all), the dc motor variants
    let base = crate::common::lti::dc_motor();
    let models: Vec<StateSpace> = (0..10)
        .map(|k| {
            let mut a = base.a().clone();
            a[(0, 0)] *= 1.0 + 0.05 * k as f64;
            StateSpace::new(a, base.b().clone(), base.c().clone(), base.d().clone()).unwrap()
        })
        .collect();
    let sim = Rk4::new(1e-5).unwrap();
    let u = OnInput {
        signal: StepInput::unit(),
        index: 0,
        n: 2,
    };
    let batch = sim.run_batch(&models, &u, &[0.0; 3], 0.01, Record::all());
    for (m, r) in models.iter().zip(&batch) {
        let one = sim.run(m, &u, &[0.0; 3], 0.01, Record::all()).unwrap();
        assert!(same_bits(r.as_ref().unwrap(), &one));
    }
    // a closure input (it says nothing about being constant) gives the same numbers too
    let closure = FnInputs::new(2, |t, u: &mut [f64]| {
        u[0] = if t >= 0.0 { 1.0 } else { 0.0 };
        u[1] = 0.0;
    });
    let by_closure = sim.run_batch(&models, &closure, &[0.0; 3], 0.01, Record::all());
    for (a, b) in by_closure.iter().zip(&batch) {
        assert!(same_bits(a.as_ref().unwrap(), b.as_ref().unwrap()));
    }
}

#[test]
fn discrete_variants_in_a_batch_run_their_own_recursion_as_alone() {
    // discrete models (their own samples, whatever the step) mixed with continuous ones:
    // every result is its single run, bit for bit
    let base = crate::common::lti::dc_motor();
    let mut models = Vec::new();
    for k in 0..6 {
        let mut a = base.a().clone();
        a[(0, 0)] *= 1.0 + 0.05 * k as f64;
        let c = StateSpace::new(a, base.b().clone(), base.c().clone(), base.d().clone()).unwrap();
        models.push(if k % 2 == 0 {
            c.c2d(1e-4 * (1 + k) as f64, C2d::Zoh).unwrap()
        } else {
            c
        });
    }
    let sim = Rk4::new(1e-5).unwrap();
    let u = OnInput {
        signal: StepInput::unit(),
        index: 0,
        n: 2,
    };
    let batch = sim.run_batch(&models, &u, &[0.0; 3], 0.01, Record::all());
    for (m, r) in models.iter().zip(&batch) {
        let one = sim.run(m, &u, &[0.0; 3], 0.01, Record::all()).unwrap();
        assert!(same_bits(r.as_ref().unwrap(), &one));
    }
    assert_eq!(batch[0].as_ref().unwrap().n_samples(), 101);
}

#[test]
fn a_diverging_variant_fails_alone_at_its_own_step() {
    // unstable variants among stable ones: each unstable one fails at the step its single run
    // fails, naming the same state; the others are unaffected
    let sim = Rk4::new(0.05).unwrap();
    let models: Vec<StateSpace> = (0..9)
        .map(|k| {
            let growth = if k % 3 == 1 {
                40.0 + k as f64
            } else {
                -1.0 - k as f64
            };
            StateSpace::new(
                DMatrix::from_row_slice(2, 2, &[growth, 1.0, 0.0, -2.0]),
                DMatrix::from_row_slice(2, 1, &[1.0, 1.0]),
                DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
                DMatrix::zeros(1, 1),
            )
            .unwrap()
        })
        .collect();
    let u = StepInput::unit();
    for record in [1, 5] {
        let batch = sim.run_batch(&models, &u, &[1.0, 0.0], 400.0, Record::every(record));
        let streamed = sim.run_batch(
            &models,
            &u,
            &[1.0, 0.0],
            400.0,
            Record::every(record)
                .stream_each(|_, _, x, _| assert!(x.iter().all(|v| v.is_finite()))),
        );
        for (k, m) in models.iter().enumerate() {
            let one = sim.run(m, &u, &[1.0, 0.0], 400.0, Record::every(record));
            match (&one, &batch[k], &streamed[k]) {
                (Ok(a), Ok(b), Ok(())) => assert!(same_bits(a, b), "variant {k}"),
                (Err(e), Err(f), Err(g)) => {
                    assert!(matches!(e, dynsys::Error::Diverged { .. }), "{e}");
                    assert_eq!(e, f, "variant {k}");
                    assert_eq!(e, g, "variant {k}");
                }
                other => panic!("variant {k}: {other:?}"),
            }
        }
        assert!(batch.iter().filter(|r| r.is_err()).count() == 3);
    }
}

#[test]
fn batch_errors_are_per_variant() {
    let mut rng = Rng::new(3);
    let sim = Rk4::new(1e-2).unwrap();
    let mut models: Vec<StateSpace> = (0..6)
        .map(|_| random_stable(&mut rng, 3, 1, 1, 0.5))
        .collect();
    models.insert(2, random_stable(&mut rng, 4, 1, 1, 0.5)); // the wrong size for x0
    let out = sim.run_batch(&models, &StepInput::unit(), &[0.0; 3], 1.0, Record::all());
    for (k, r) in out.iter().enumerate() {
        assert_eq!(r.is_err(), k == 2, "variant {k}");
    }
    // an Each of the wrong length is an error for every variant, naming it
    let x0s = vec![vec![0.0; 3]; 3];
    let out = sim.run_batch(&models, &StepInput::unit(), Each(&x0s), 1.0, Record::all());
    assert!(
        out.iter()
            .all(|r| matches!(r, Err(dynsys::Error::DimensionMismatch { .. })))
    );
    // Record::every(0) and a bad end time are errors for all
    let out = sim.run_batch(
        &models,
        &StepInput::unit(),
        &[0.0; 3],
        1.0,
        Record::every(0),
    );
    assert!(out.iter().all(|r| r.is_err()));
    let out = sim.run_batch(
        &models,
        &StepInput::unit(),
        &[0.0; 3],
        f64::NAN,
        Record::all(),
    );
    assert!(out.iter().all(|r| r.is_err()));
}
