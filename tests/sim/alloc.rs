//! No heap allocation inside the stepping loop: with a counting global allocator, the number of
//! allocations of a run does not depend on its number of steps (in-place runs reusing a
//! response, observer runs, nonlinear runs), and reusing a response of the right size
//! allocates nothing for its samples.
use dynsys::models::pendulum::Pendulum;
use dynsys::prelude::*;
use dynsys::sim::Zero;

use crate::common::alloc::allocs_of;
use crate::common::chain::chain as system;

/// A 12-state nonlinear model (the heap-buffer path).
struct Chain;
impl Dynamics for Chain {
    fn n_states(&self) -> usize {
        12
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        dx[0] = u[0] - x[0];
        for i in 1..12 {
            dx[i] = x[i - 1].tanh() - x[i];
        }
    }
}

#[test]
fn allocations_do_not_grow_with_the_number_of_steps() {
    let h = 1e-3;
    for (n, m, p) in [(3, 1, 1), (4, 2, 4), (3, 3, 1), (20, 2, 3)] {
        let ss = system(n, m, p);
        let sim = Rk4::new(h).unwrap();
        let x0 = vec![0.1; n];
        let u = Zero(m);
        for t_end in [0.01, 10.0] {
            // in place, response sized by a first run of the same length: the same count of
            // (per-run, constant) allocations whatever the length
            let mut r = Response::default();
            sim.run(&ss, &u, &x0, t_end, Record::all().reuse(&mut r))
                .unwrap();
            let short = allocs_of(|| {
                sim.run(&ss, &u, &x0, 0.01, Record::all().reuse(&mut r))
                    .unwrap()
            });
            sim.run(&ss, &u, &x0, t_end, Record::all().reuse(&mut r))
                .unwrap();
            let long = allocs_of(|| {
                sim.run(&ss, &u, &x0, t_end, Record::all().reuse(&mut r))
                    .unwrap()
            });
            assert_eq!(short, long, "n={n} t_end={t_end}: {short} vs {long}");
            // observer runs: O(1) memory
            let mut acc = 0.0;
            let obs_short = allocs_of(|| {
                sim.run(
                    &ss,
                    &u,
                    &x0,
                    0.01,
                    Record::all().stream(|_, x, _| acc += x[0]),
                )
                .unwrap()
            });
            let obs_long = allocs_of(|| {
                sim.run(
                    &ss,
                    &u,
                    &x0,
                    t_end,
                    Record::all().stream(|_, x, _| acc += x[0]),
                )
                .unwrap()
            });
            assert_eq!(obs_short, obs_long);
            // the allocating run: a constant number of allocations (its buffers), not per step
            let a_short = allocs_of(|| drop(sim.forced_response(&ss, &u, &x0, 0.01).unwrap()));
            let a_long = allocs_of(|| drop(sim.forced_response(&ss, &u, &x0, t_end).unwrap()));
            assert_eq!(a_short, a_long);
        }
    }
}

#[test]
fn nonlinear_runs_do_not_allocate_per_step() {
    let sim = Rk4::new(1e-3).unwrap();
    let u = StepInput::unit();
    let mut r = Response::default();
    let pendulum = Pendulum::default();
    for (model_runs, x0) in [(0usize, vec![0.1, 0.0]), (1, vec![0.0; 12])] {
        let run = |t_end: f64, r: &mut Response| {
            if model_runs == 0 {
                sim.run(&pendulum, &u, &x0, t_end, Record::all().reuse(r))
                    .unwrap()
            } else {
                sim.run(&Chain, &u, &x0, t_end, Record::all().reuse(r))
                    .unwrap()
            }
        };
        run(20.0, &mut r);
        let long = allocs_of(|| run(20.0, &mut r));
        run(0.01, &mut r);
        let short = allocs_of(|| run(0.01, &mut r));
        assert_eq!(short, long);
        // the decimated, observed variant never stores samples
        let mut last = 0.0;
        let a = allocs_of(|| {
            sim.run(
                &pendulum,
                &u,
                &[0.1, 0.0],
                0.01,
                Record::every(1000).stream(|t, _, _| last = t),
            )
            .unwrap()
        });
        let b = allocs_of(|| {
            sim.run(
                &pendulum,
                &u,
                &[0.1, 0.0],
                20.0,
                Record::every(1000).stream(|t, _, _| last = t),
            )
            .unwrap()
        });
        assert_eq!(a, b);
        assert_eq!(last, 20.0);
    }
}

#[test]
fn a_fixed_size_in_place_run_allocates_only_its_propagator() {
    // the small-model path allocates a bounded, small number of times per run (the propagator
    // matrices), none for the samples when the response already has room
    let ss = system(3, 1, 1);
    let sim = Rk4::new(1e-4).unwrap();
    let mut r = Response::default();
    let u = StepInput::unit();
    sim.run(&ss, &u, &[0.0; 3], 1.0, Record::all().reuse(&mut r))
        .unwrap();
    let n = allocs_of(|| {
        sim.run(&ss, &u, &[0.0; 3], 1.0, Record::all().reuse(&mut r))
            .unwrap()
    });
    assert!(n < 40, "{n} allocations");
    // and the counter sees them: the allocator is installed for the whole suite, and counts
    // per thread, whatever the suite's other tests do in parallel
    assert!(n > 0, "the counting allocator saw no allocation");
}

#[cfg(feature = "rayon")]
#[test]
fn lane_batches_do_not_allocate_per_step() {
    // on a one-thread pool every task runs on the thread that counts: a batch allocates per
    // run (propagators, responses), never per step, whatever destination
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let sim = Rk4::new(1e-3).unwrap();
    for (n, variants) in [(3usize, 9usize), (16, 5)] {
        let models: Vec<StateSpace> = (0..variants)
            .map(|k| {
                let mut ss = system(n, 1, 1);
                let a = ss.a() * (1.0 + 0.1 * k as f64);
                ss = StateSpace::new(a, ss.b().clone(), ss.c().clone(), ss.d().clone()).unwrap();
                ss
            })
            .collect();
        let u = StepInput::unit();
        let x0 = vec![0.0; n];
        let count = |t_end: f64, every: usize| {
            pool.install(|| {
                let summary = allocs_of(|| {
                    let r = sim.run_batch(
                        &models,
                        &u,
                        &x0[..],
                        t_end,
                        Record::every(every).summary(|r| r.n_samples()),
                    );
                    assert!(r.iter().all(|r| r.is_ok()));
                });
                let streamed = allocs_of(|| {
                    let r = sim.run_batch(
                        &models,
                        &u,
                        &x0[..],
                        t_end,
                        Record::every(every).stream_each(|_, _, x, _| {
                            std::hint::black_box(x);
                        }),
                    );
                    assert!(r.iter().all(|r| r.is_ok()));
                });
                (summary, streamed)
            })
        };
        // decimated so the summary's responses hold the same number of samples both times
        let (short, long) = (count(0.1, 100), count(100.0, 100_000));
        assert_eq!(short.1, long.1, "n = {n}: streamed batch");
        assert_eq!(short.0, long.0, "n = {n}: summary batch");
    }
}
