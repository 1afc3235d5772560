//! Criterion benches of the RK4 core, each next to its hand-written limit (see
//! `benches/cases/mod.rs`); they need the feature `bench`. Quick runs:
//! `cargo bench --features bench --bench sim -- --warm-up-time 1 --measurement-time 2`.
//! For a table with ratios, `cargo run --release --example bench_report`.
use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use dynsys::prelude::*;
use dynsys::sim::{Constant, Sine, Zero};

mod cases;
use cases::{HeapHand, StackHand, Store};

fn dc_motor(c: &mut Criterion) {
    let motor = cases::dc_motor();
    let h = 1e-5;
    let sim = Rk4::new(h).unwrap();
    let mut g = c.benchmark_group("dc_motor_step");
    g.sample_size(10);
    let step = StepInput::unit();
    let sine = Sine {
        amplitude: 1.0,
        omega: 50.0,
        phase: 0.0,
    };
    for steps in [10_000usize, 100_000, 1_000_000] {
        let t_end = steps as f64 * h;
        g.throughput(Throughput::Elements(steps as u64));
        let mut resp = Response::default();
        let mut hand = StackHand::<3>::new(&motor, h, steps);
        g.bench_with_input(BenchmarkId::new("run_reuse", steps), &steps, |b, _| {
            b.iter(|| {
                sim.run(
                    &motor,
                    &step,
                    &[0.0; 3],
                    t_end,
                    Record::all().reuse(&mut resp),
                )
                .unwrap();
                black_box(&resp);
            })
        });
        g.bench_with_input(BenchmarkId::new("hand_reuse", steps), &steps, |b, _| {
            b.iter(|| hand.run_step(Store::Reused(1), |_, _, _| {}))
        });
        // the same work as run_reuse, split state X + x~ included (bench_report's Info row)
        g.bench_with_input(
            BenchmarkId::new("hand_split_reuse", steps),
            &steps,
            |b, _| b.iter(|| hand.run_split()),
        );
        g.bench_with_input(
            BenchmarkId::new("step_allocating", steps),
            &steps,
            |b, _| b.iter(|| black_box(sim.step_response(&motor, 0, t_end).unwrap())),
        );
        g.bench_with_input(BenchmarkId::new("hand_fresh", steps), &steps, |b, _| {
            b.iter(|| hand.run_step(Store::Fresh, |_, _, _| {}))
        });
        g.bench_with_input(
            BenchmarkId::new("every_100_reuse", steps),
            &steps,
            |b, _| {
                b.iter(|| {
                    sim.run(
                        &motor,
                        &step,
                        &[0.0; 3],
                        t_end,
                        Record::every(100).reuse(&mut resp),
                    )
                    .unwrap();
                    black_box(&resp);
                })
            },
        );
        g.bench_with_input(BenchmarkId::new("hand_every_100", steps), &steps, |b, _| {
            b.iter(|| hand.run_step(Store::Reused(100), |_, _, _| {}))
        });
        g.bench_with_input(BenchmarkId::new("streamed", steps), &steps, |b, _| {
            b.iter(|| {
                let mut s = 0.0;
                let f = |t: f64, x: &[f64], y: &[f64]| s += t + x[0] + y[0];
                sim.run(&motor, &step, &[0.0; 3], t_end, Record::all().stream(f))
                    .unwrap();
                black_box(s)
            })
        });
        g.bench_with_input(BenchmarkId::new("hand_streamed", steps), &steps, |b, _| {
            b.iter(|| {
                let mut s = 0.0;
                hand.run_step(Store::Streamed, |t, x, y| s += t + x[0] + y);
                black_box(s)
            })
        });
        g.bench_with_input(BenchmarkId::new("sine_reuse", steps), &steps, |b, _| {
            b.iter(|| {
                sim.run(
                    &motor,
                    &sine,
                    &[0.0; 3],
                    t_end,
                    Record::all().reuse(&mut resp),
                )
                .unwrap();
                black_box(&resp);
            })
        });
        g.bench_with_input(BenchmarkId::new("hand_sine", steps), &steps, |b, _| {
            b.iter(|| hand.run_smooth(Store::Reused(1), |t| (50.0 * t).sin()))
        });
    }
    g.finish();
}

fn large(c: &mut Criterion) {
    let mut g = c.benchmark_group("random_stable");
    g.sample_size(10);
    let steps = 20_000usize;
    let h = 1e-3;
    let sim = Rk4::new(h).unwrap();
    let t_end = steps as f64 * h;
    g.throughput(Throughput::Elements(steps as u64));
    macro_rules! stack {
        ($($n:literal),*) => {$({
            let model = cases::random_stable($n, 42 + $n);
            let mut resp = Response::default();
            g.bench_with_input(BenchmarkId::new("run_reuse", $n), &$n, |b, _| {
                b.iter(|| {
                    sim.run(&model, &StepInput::unit(), &[0.0; $n], t_end,
                        Record::all().reuse(&mut resp))
                        .unwrap();
                    black_box(&resp);
                })
            });
            let mut hand = StackHand::<$n>::new(&model, h, steps);
            g.bench_with_input(BenchmarkId::new("hand_stack", $n), &$n, |b, _| {
                b.iter(|| hand.run_step(Store::Reused(1), |_, _, _| {}))
            });
        })*};
    }
    stack!(5, 8, 16);
    let model = cases::random_stable(64, 42 + 64);
    let x0 = vec![0.1; 64];
    let mut resp = Response::default();
    g.bench_with_input(BenchmarkId::new("run_reuse", 64), &64, |b, _| {
        b.iter(|| {
            sim.run(
                &model,
                &StepInput::unit(),
                &x0,
                t_end,
                Record::all().reuse(&mut resp),
            )
            .unwrap();
            black_box(&resp);
        })
    });
    let mut hand = HeapHand::new(&model, h, steps);
    g.bench_with_input(BenchmarkId::new("hand_heap", 64), &64, |b, _| {
        b.iter(|| hand.run())
    });
    g.finish();
}

fn nonlinear(c: &mut Criterion) {
    let mut g = c.benchmark_group("nonlinear");
    g.sample_size(10);
    let steps = 100_000usize;
    let h = 1e-5;
    let sim = Rk4::new(h).unwrap();
    let t_end = steps as f64 * h;
    let dt = sim.grid(0.0, t_end).unwrap().dt();
    g.throughput(Throughput::Elements(steps as u64));
    let mut resp = Response::default();
    let pendulum = cases::pendulum();
    g.bench_function("pendulum_dynamics", |b| {
        b.iter(|| {
            sim.run(
                &pendulum,
                &Zero(1),
                &[0.5, 0.0],
                t_end,
                Record::all().reuse(&mut resp),
            )
            .unwrap();
            black_box(&resp);
        })
    });
    let mut buf = vec![0.0; 5 * (steps + 1)];
    g.bench_function("pendulum_hand", |b| {
        b.iter(|| cases::pendulum_hand(steps, dt, &mut buf))
    });
    let (x0, e0) = cases::maglev_equilibrium();
    let u = Constant(vec![e0]);
    let maglev = cases::maglev();
    g.bench_function("maglev_dynamics", |b| {
        b.iter(|| {
            sim.run(&maglev, &u, &x0, t_end, Record::all().reuse(&mut resp))
                .unwrap();
            black_box(&resp);
        })
    });
    let mut buf = vec![0.0; 7 * (steps + 1)];
    g.bench_function("maglev_hand", |b| {
        b.iter(|| cases::maglev_hand(steps, dt, &mut buf))
    });
    g.finish();
}

/// The exact holds and the discrete recursion on the dc motor, next to the RK4 fast path at
/// the same step: one input sample and one (Zoh, recursion) or two (Foh) input terms a step
/// against RK4's two samples and three terms.
fn holds(c: &mut Criterion) {
    let motor = cases::dc_motor();
    let h = 1e-5;
    let steps = 100_000usize;
    let t_end = steps as f64 * h;
    let sampled = motor.c2d(h, C2d::Zoh).unwrap();
    let mut g = c.benchmark_group("dc_motor_holds");
    g.sample_size(10);
    g.throughput(Throughput::Elements(steps as u64));
    let mut resp = Response::default();
    let rk4 = Rk4::new(h).unwrap();
    let zoh = Zoh::new(h).unwrap();
    let foh = Foh::new(h).unwrap();
    let u = StepInput::unit();
    g.bench_function("rk4_run_reuse", |b| {
        b.iter(|| {
            rk4.run(&motor, &u, &[0.0; 3], t_end, Record::all().reuse(&mut resp))
                .unwrap();
            black_box(&resp);
        })
    });
    g.bench_function("zoh_run_reuse", |b| {
        b.iter(|| {
            zoh.run(&motor, &u, &[0.0; 3], t_end, Record::all().reuse(&mut resp))
                .unwrap();
            black_box(&resp);
        })
    });
    let mut hand = StackHand::<3>::zoh(&sampled, h, steps);
    g.bench_function("hand_zoh_reuse", |b| {
        b.iter(|| hand.run_step(Store::Reused(1), |_, _, _| {}))
    });
    g.bench_function("foh_run_reuse", |b| {
        b.iter(|| {
            foh.run(&motor, &u, &[0.0; 3], t_end, Record::all().reuse(&mut resp))
                .unwrap();
            black_box(&resp);
        })
    });
    g.bench_function("discrete_recursion_run_reuse", |b| {
        b.iter(|| {
            rk4.run(
                &sampled,
                &u,
                &[0.0; 3],
                t_end,
                Record::all().reuse(&mut resp),
            )
            .unwrap();
            black_box(&resp);
        })
    });
    g.finish();
}

#[cfg(feature = "rayon")]
fn batch(c: &mut Criterion) {
    let mut g = c.benchmark_group("batch_1000_dc_motors");
    g.sample_size(10);
    let (variants, steps, h) = (1000usize, 10_000usize, 1e-5);
    let models = cases::dc_motor_variants(variants);
    let sim = Rk4::new(h).unwrap();
    g.throughput(Throughput::Elements((variants * steps) as u64));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_with_input(
            BenchmarkId::new("final_angle_threads", threads),
            &threads,
            |b, _| {
                b.iter(|| {
                    pool.install(|| {
                        black_box(sim.run_batch(
                            &models,
                            &StepInput::unit(),
                            &[0.0; 3],
                            steps as f64 * h,
                            Record::every(steps).summary(|r| *r.state(2).last().unwrap()),
                        ))
                    })
                })
            },
        );
        let mut out = Vec::new();
        g.bench_with_input(
            BenchmarkId::new("all_kept_threads", threads),
            &threads,
            |b, _| {
                b.iter(|| {
                    pool.install(|| {
                        black_box(sim.run_batch(
                            &models,
                            &StepInput::unit(),
                            &[0.0; 3],
                            steps as f64 * h,
                            Record::all().reuse_each(&mut out),
                        ))
                    })
                })
            },
        );
    }
    g.finish();
    // 16 states: lanes against single runs, one thread
    let mut g = c.benchmark_group("batch_64_random_16_states");
    g.sample_size(10);
    let (variants, steps, h) = (64usize, 5_000usize, 1e-3);
    let models: Vec<StateSpace> = (0..variants)
        .map(|k| cases::random_stable(16, 1000 + k as u64))
        .collect();
    let sim = Rk4::new(h).unwrap();
    let t_end = steps as f64 * h;
    let u = StepInput::unit();
    g.throughput(Throughput::Elements((variants * steps) as u64));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    g.bench_function("lanes_1_thread", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(sim.run_batch(
                    &models,
                    &u,
                    &[0.0; 16],
                    t_end,
                    Record::every(steps).summary(|r| *r.output(0).last().unwrap()),
                ))
            })
        })
    });
    g.bench_function("single_runs", |b| {
        b.iter(|| {
            for m in &models {
                black_box(
                    sim.run(m, &u, &[0.0; 16], t_end, Record::every(steps))
                        .unwrap(),
                );
            }
        })
    });
    g.finish();
}

#[cfg(not(feature = "rayon"))]
fn batch(_c: &mut Criterion) {}

criterion_group!(benches, dc_motor, large, nonlinear, holds, batch);
criterion_main!(benches);
