//! Speed of the RK4 core against hand-written loops (the practical limit on this machine).
//!
//! For each case: ns per step of dynsys (`Rk4::run` reusing its response with
//! `Record::all().reuse(..)`, and the allocating `step_response` for the dc motor) and of a hand-written loop doing the same work
//! (same signals stored into buffers reused across runs), and their ratio. Figures are medians
//! of several interleaved repetitions. `DYNSYS_FAST=1` runs a few thousand steps a case (CI).
//! Build with `--release`, and `--features rayon` for the batch rows (columns there: ns per
//! step on 1 thread, on 2 threads, and the speed-up). The cases (models and
//! hand-written loops) live in `benches/cases/mod.rs`, shared with the criterion benches.
use std::hint::black_box;
use std::time::Instant;

use dynsys::prelude::*;
use dynsys::sim::{Constant, Zero};

#[path = "../benches/cases/mod.rs"]
mod cases;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Runs `f` and `g` (each doing `steps` steps) `reps` times, interleaved, after one warm-up
/// each; medians in ns per step.
fn race(reps: usize, steps: usize, mut f: impl FnMut(), mut g: impl FnMut()) -> (f64, f64) {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    f();
    g();
    for _ in 0..reps {
        let t = Instant::now();
        f();
        a.push(t.elapsed().as_nanos() as f64 / steps as f64);
        let t = Instant::now();
        g();
        b.push(t.elapsed().as_nanos() as f64 / steps as f64);
    }
    (median(a), median(b))
}

fn row(name: &str, ours: f64, limit: f64) {
    println!(
        "{name:<46} {ours:>10.2} {limit:>10.2} {:>7.2}x",
        ours / limit
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fast = std::env::var_os("DYNSYS_FAST").is_some();
    let reps = if fast { 3 } else { 11 };
    println!(
        "dynsys RK4 bench_report ({} mode; ns per step, medians of {reps} interleaved runs)",
        if fast { "DYNSYS_FAST" } else { "full" }
    );
    println!("load average before: {}", load());
    println!(
        "{:<46} {:>10} {:>10} {:>8}",
        "case", "dynsys", "limit", "ratio"
    );

    // dc motor, unit step on ea, h = 1e-5, vs the precomputed SMatrix<3, 3> loop
    let motor = cases::dc_motor();
    let h = 1e-5;
    let sim = Rk4::new(h)?;
    let sizes: &[usize] = if fast {
        &[2_000]
    } else {
        &[10_000, 100_000, 1_000_000]
    };
    for &steps in sizes {
        let t_end = steps as f64 * h;
        let mut hand = cases::DcMotorHand::new(&motor, h, steps);
        let mut resp = Response::default();
        let r = if steps >= 1_000_000 {
            reps.min(7)
        } else {
            reps
        };
        let (a, b) = race(
            r,
            steps,
            || {
                sim.run(
                    &motor,
                    &StepInput::unit(),
                    &[0.0; 3],
                    t_end,
                    Record::all().reuse(&mut resp),
                )
                .expect("run");
                black_box(&resp);
            },
            || hand.run(),
        );
        row(
            &format!("dc motor {steps} steps, run, reused Response"),
            a,
            b,
        );
        let (a, b) = race(
            r,
            steps,
            || {
                black_box(sim.step_response(&motor, 0, t_end).expect("run"));
            },
            || hand.run(),
        );
        row(&format!("dc motor {steps} steps, step_response, new"), a, b);
    }

    // random stable systems vs one bare gemv a step
    for n in [16usize, 64] {
        let steps = if fast { 2_000 } else { 20_000 };
        let model = cases::random_stable(n, 42 + n as u64);
        let h = 1e-3;
        let sim = Rk4::new(h)?;
        let t_end = steps as f64 * h;
        let mut hand = cases::GemvHand::new(&model, h, steps);
        let x0 = vec![0.1; n];
        let mut resp = Response::default();
        let (a, b) = race(
            reps,
            steps,
            || {
                sim.run(
                    &model,
                    &StepInput::unit(),
                    &x0,
                    t_end,
                    Record::all().reuse(&mut resp),
                )
                .expect("run");
                black_box(&resp);
            },
            || hand.run(),
        );
        row(&format!("random {n} states {steps} steps vs gemv"), a, b);
    }

    // nonlinear models through Dynamics vs hand-written RK4 of the same equations
    let steps = if fast { 2_000 } else { 100_000 };
    let h = 1e-5;
    let sim = Rk4::new(h)?;
    let t_end = steps as f64 * h;
    let dt = sim.grid(0.0, t_end)?.dt();
    let mut resp = Response::default();
    let mut buf = vec![0.0; 5 * (steps + 1)];
    let pendulum = cases::pendulum();
    let (a, b) = race(
        reps,
        steps,
        || {
            sim.run(
                &pendulum,
                &Zero(1),
                &[0.5, 0.0],
                t_end,
                Record::all().reuse(&mut resp),
            )
            .expect("run");
            black_box(&resp);
        },
        || cases::pendulum_hand(steps, dt, &mut buf),
    );
    row(&format!("pendulum {steps} steps (Dynamics)"), a, b);
    let (x0, e0) = cases::maglev_equilibrium();
    let u = Constant(vec![e0]);
    let maglev = cases::maglev();
    let mut buf = vec![0.0; 7 * (steps + 1)];
    let (a, b) = race(
        reps,
        steps,
        || {
            sim.run(&maglev, &u, &x0, t_end, Record::all().reuse(&mut resp))
                .expect("run");
            black_box(&resp);
        },
        || cases::maglev_hand(steps, dt, &mut buf),
    );
    row(&format!("maglev {steps} steps (Dynamics)"), a, b);

    holds(fast, reps)?;
    batch(fast, reps)?;
    println!("load average after: {}", load());
    Ok(())
}

/// The exact holds and the discrete recursion against the RK4 fast path (the "limit" column
/// is RK4's own run on the same model, step and storage: a ratio at or below 1 is as fast).
fn holds(fast: bool, reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let motor = cases::dc_motor();
    let h = 1e-5;
    let steps = if fast { 2_000 } else { 100_000 };
    let t_end = steps as f64 * h;
    let sampled = motor.c2d(h, C2d::Zoh)?;
    let (rk4, zoh, foh) = (Rk4::new(h)?, Zoh::new(h)?, Foh::new(h)?);
    let u = StepInput::unit();
    let (mut a, mut b) = (Response::default(), Response::default());
    println!(
        "{:<46} {:>10} {:>10} {:>8}",
        "exact holds vs RK4", "method", "RK4", "ratio"
    );
    let mut rk4_run = || {
        rk4.run(&motor, &u, &[0.0; 3], t_end, Record::all().reuse(&mut b))
            .expect("run");
        black_box(&b);
    };
    let (x, y) = race(
        reps,
        steps,
        || {
            zoh.run(&motor, &u, &[0.0; 3], t_end, Record::all().reuse(&mut a))
                .expect("run");
            black_box(&a);
        },
        &mut rk4_run,
    );
    row(&format!("dc motor {steps} steps, Zoh, reused"), x, y);
    let (x, y) = race(
        reps,
        steps,
        || {
            foh.run(&motor, &u, &[0.0; 3], t_end, Record::all().reuse(&mut a))
                .expect("run");
            black_box(&a);
        },
        &mut rk4_run,
    );
    row(&format!("dc motor {steps} steps, Foh, reused"), x, y);
    let (x, y) = race(
        reps,
        steps,
        || {
            rk4.run(&sampled, &u, &[0.0; 3], t_end, Record::all().reuse(&mut a))
                .expect("run");
            black_box(&a);
        },
        &mut rk4_run,
    );
    row(
        &format!("dc motor {steps} samples, discrete recursion"),
        x,
        y,
    );
    Ok(())
}

#[cfg(feature = "rayon")]
fn batch(fast: bool, reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let variants = if fast { 100 } else { 1000 };
    let steps = if fast { 1_000 } else { 10_000 };
    let h = 1e-5;
    let models = cases::dc_motor_variants(variants);
    let sim = Rk4::new(h)?;
    let t_end = steps as f64 * h;
    let pool1 = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let pool2 = rayon::ThreadPoolBuilder::new().num_threads(2).build()?;
    let (mut r1, mut r2) = (Vec::new(), Vec::new());
    let (one, two) = race(
        reps,
        variants * steps,
        || {
            pool1.install(|| {
                black_box(sim.run_batch(
                    &models,
                    &StepInput::unit(),
                    &[0.0; 3],
                    t_end,
                    Record::all().reuse_each(&mut r1),
                ))
            });
        },
        || {
            pool2.install(|| {
                black_box(sim.run_batch(
                    &models,
                    &StepInput::unit(),
                    &[0.0; 3],
                    t_end,
                    Record::all().reuse_each(&mut r2),
                ))
            });
        },
    );
    println!(
        "{:<46} {one:>10.2} {two:>10.2} {:>7.2}x speed-up (1 thread / 2 threads)",
        format!("batch {variants}x{steps}, all responses kept"),
        one / two
    );
    drop((r1, r2));
    // the same sweep keeping one figure per variant (responses reused per worker, in cache)
    let summary = |r: &Response| *r.state(2).last().unwrap_or(&0.0);
    let (one, two) = race(
        reps,
        variants * steps,
        || {
            pool1.install(|| {
                black_box(sim.run_batch(
                    &models,
                    &StepInput::unit(),
                    &[0.0; 3],
                    t_end,
                    Record::all().summary(summary),
                ))
            });
        },
        || {
            pool2.install(|| {
                black_box(sim.run_batch(
                    &models,
                    &StepInput::unit(),
                    &[0.0; 3],
                    t_end,
                    Record::all().summary(summary),
                ))
            });
        },
    );
    println!(
        "{:<46} {one:>10.2} {two:>10.2} {:>7.2}x speed-up (1 thread / 2 threads)",
        format!("batch {variants}x{steps}, final angle kept"),
        one / two
    );
    Ok(())
}

#[cfg(not(feature = "rayon"))]
fn batch(_fast: bool, _reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    println!("batch: build with --features rayon to measure 1 vs 2 threads");
    Ok(())
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}
