//! Speed of the RK4 core against the tightest hand-written loops (the practical limit on this
//! machine), the figure of record for the speed goals.
//!
//! Each row: ns per step of dynsys, of the hand-written loop doing the same work for the same
//! input class and storage (`benches/cases/mod.rs`: the precomputed RK4 map on stack arrays,
//! one input term for a held input or three for a smooth one, t, x and y stored the same way),
//! their ratio, and the goal. Lane rows: ns per variant-step, and the speed-up over the
//! single-run limit. Figures are medians of interleaved repetitions, after a warm-up.
//! `DYNSYS_FAST=1` runs a few thousand steps a case (CI). Build with `--release`, with
//! `--features rayon` for the batch rows, and once more with
//! `RUSTFLAGS="-C target-cpu=native"` for the widest lanes the machine has.
use std::hint::black_box;
use std::time::Instant;

use dynsys::prelude::*;
use dynsys::sim::{Constant, Sine, Zero};

#[path = "../benches/cases/mod.rs"]
mod cases;
use cases::{HeapHand, StackHand, Store};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Runs `f` and `g` (each `work` steps or variant-steps) `reps` times, interleaved, after one
/// warm-up each; medians in ns per step.
fn race(reps: usize, work: usize, mut f: impl FnMut(), mut g: impl FnMut()) -> (f64, f64) {
    let (mut a, mut b) = (Vec::new(), Vec::new());
    f();
    g();
    for _ in 0..reps {
        let t = Instant::now();
        f();
        a.push(t.elapsed().as_nanos() as f64 / work as f64);
        let t = Instant::now();
        g();
        b.push(t.elapsed().as_nanos() as f64 / work as f64);
    }
    (median(a), median(b))
}

/// The most f64 multiply–add pairs this core does per ns: 7 independent chains of
/// multiplications and 7 of additions, a vector register each, the widest the build
/// targets (SSE2, AVX or AVX-512). Steps of independent rows or lanes can go no faster than
/// their multiplications and additions at this rate, however they are laid out.
#[cfg(all(target_arch = "x86_64", feature = "rayon"))] // (the lane rows' bound)
fn mul_add_peak() -> f64 {
    use std::arch::x86_64::*;
    // (a multiplication by 1 and an addition of 0 keep every value 1 and 0: no overflow, no
    // subnormals; the factors come through black_box, so nothing is folded)
    let (one, zero) = (black_box(1.0f64), black_box(0.0f64));
    let trips = 2_000_000usize;
    macro_rules! chains {
        ($v:ty, $w:expr, $set:ident, $mul:ident, $add:ident) => {{
            // SAFETY: the intrinsics of the widest vector set this build enables at compile
            // time (`cfg(target_feature)`), so the instructions exist on every CPU the build
            // runs on; they take and return registers only (no pointers).
            unsafe {
                let (a, b) = ($set(one), $set(zero));
                let mut m: [$v; 7] = [a; 7];
                let mut s: [$v; 7] = [b; 7];
                let t = Instant::now();
                for _ in 0..black_box(trips) {
                    for k in 0..7 {
                        m[k] = $mul(m[k], a);
                        s[k] = $add(s[k], b);
                    }
                }
                let ns = t.elapsed().as_nanos() as f64;
                black_box((m, s));
                (7 * $w * trips) as f64 / ns
            }
        }};
    }
    let once = || {
        #[cfg(target_feature = "avx512f")]
        let rate = chains!(__m512d, 8, _mm512_set1_pd, _mm512_mul_pd, _mm512_add_pd);
        #[cfg(all(target_feature = "avx", not(target_feature = "avx512f")))]
        let rate = chains!(__m256d, 4, _mm256_set1_pd, _mm256_mul_pd, _mm256_add_pd);
        #[cfg(not(target_feature = "avx"))]
        let rate = chains!(__m128d, 2, _mm_set1_pd, _mm_mul_pd, _mm_add_pd);
        rate
    };
    (0..5).map(|_| once()).fold(0.0, f64::max)
}

/// What a row is held to.
#[derive(Clone, Copy)]
#[cfg_attr(not(feature = "rayon"), allow(dead_code))] // (speed-ups and ns: the lane rows')
enum Goal {
    /// dynsys / limit at most this
    Ratio(f64),
    /// limit / dynsys at least this (a speed-up)
    Faster(f64),
    /// dynsys at most this many ns (no limit)
    Ns(f64),
    /// shown, not a goal
    Info,
}

fn row(name: &str, ours: f64, limit: f64, goal: Goal) {
    let (ratio, goal) = match goal {
        Goal::Ratio(g) => {
            let r = ours / limit;
            (format!("{r:.2}x"), format!("<= {g}x {}", mark(r <= g)))
        }
        Goal::Faster(g) => {
            let r = limit / ours;
            (
                format!("{r:.2}x faster"),
                format!(">= {g}x {}", mark(r >= g)),
            )
        }
        Goal::Ns(g) => ("".into(), format!("<= {g} ns {}", mark(ours <= g))),
        Goal::Info if limit.is_nan() => (String::new(), String::new()),
        Goal::Info => (format!("{:.2}x", ours / limit), String::new()),
    };
    let limit = if limit.is_nan() {
        "-".to_string()
    } else {
        format!("{limit:.2}")
    };
    println!("{name:<58} {ours:>9.2} {limit:>9} {ratio:>13}  {goal}");
}

fn mark(ok: bool) -> &'static str {
    if ok { "ok" } else { "MISSED" }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fast = std::env::var_os("DYNSYS_FAST").is_some();
    let reps = if fast { 3 } else { 11 };
    println!(
        "dynsys RK4 bench_report ({} mode; ns per step, medians of {reps} interleaved runs)",
        if fast { "DYNSYS_FAST" } else { "full" }
    );
    println!("build: {}", features());
    println!("load average before: {}", load());
    println!(
        "{:<58} {:>9} {:>9} {:>13}  goal",
        "case", "dynsys", "limit", "ratio"
    );
    single_runs(fast, reps)?;
    sizes(fast, reps)?;
    nonlinear(fast, reps)?;
    holds(fast, reps)?;
    batch(fast, reps)?;
    println!("load average after: {}", load());
    Ok(())
}

/// The dc motor (3 states), h = 1e-5, every path of the run surface.
fn single_runs(fast: bool, reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let motor = cases::dc_motor();
    let h = 1e-5;
    let sim = Rk4::new(h)?;
    let sizes: &[usize] = if fast {
        &[2_000]
    } else {
        &[10_000, 100_000, 1_000_000]
    };
    let sine = Sine {
        amplitude: 1.0,
        omega: 50.0,
        phase: 0.0,
    };
    println!("-- dc motor, 3 states, h = 1e-5; unit step (held: one input term) unless said");
    for &steps in sizes {
        let t_end = steps as f64 * h;
        let r = if steps >= 1_000_000 {
            reps.min(7)
        } else {
            reps
        };
        let mut hand = StackHand::<3>::new(&motor, h, steps);
        let mut resp = Response::default();
        let step = StepInput::unit();
        // dynsys's run into reused storage (against two limits at 10⁵ steps)
        let mut reused = || {
            sim.run(
                &motor,
                &step,
                &[0.0; 3],
                t_end,
                Record::all().reuse(&mut resp),
            )
            .expect("run");
            black_box(&resp);
        };
        let (a, b) = race(r, steps, &mut reused, || {
            hand.run_step(Store::Reused(1), |_, _, _| {})
        });
        row(
            &format!("{steps} steps, reused Response"),
            a,
            b,
            Goal::Ratio(1.2),
        );
        if steps == 100_000 {
            // the same run against a loop doing dynsys's work, split state included
            let (a, b) = race(r, steps, &mut reused, || hand.run_split());
            row(
                "  the same vs a loop of the split state X + x~ (same work)",
                a,
                b,
                Goal::Info,
            );
        }
        let (a, b) = race(
            r,
            steps,
            || {
                black_box(sim.step_response(&motor, 0, t_end).expect("run"));
            },
            || hand.run_step(Store::Fresh, |_, _, _| {}),
        );
        row(
            &format!("{steps} steps, new Response (step_response)"),
            a,
            b,
            Goal::Ratio(1.2),
        );
        let (a, b) = race(
            r,
            steps,
            || {
                sim.run(
                    &motor,
                    &step,
                    &[0.0; 3],
                    t_end,
                    Record::every(100).reuse(&mut resp),
                )
                .expect("run");
                black_box(&resp);
            },
            || hand.run_step(Store::Reused(100), |_, _, _| {}),
        );
        row(
            &format!("{steps} steps, Record::every(100), reused"),
            a,
            b,
            Goal::Ratio(1.2),
        );
        let (mut s1, mut s2) = (0.0, 0.0);
        let (a, b) = race(
            r,
            steps,
            || {
                let f = |t: f64, x: &[f64], y: &[f64]| s1 += t + x[0] + y[0];
                sim.run(&motor, &step, &[0.0; 3], t_end, Record::all().stream(f))
                    .expect("run");
            },
            || hand.run_step(Store::Streamed, |t, x, y| s2 += t + x[0] + y),
        );
        black_box((s1, s2));
        row(
            &format!("{steps} steps, streamed to a closure"),
            a,
            b,
            Goal::Ratio(1.2),
        );
        let (a, b) = race(
            r,
            steps,
            || {
                sim.run(
                    &motor,
                    &sine,
                    &[0.0; 3],
                    t_end,
                    Record::all().reuse(&mut resp),
                )
                .expect("run");
                black_box(&resp);
            },
            || hand.run_smooth(Store::Reused(1), |t| (50.0 * t).sin()),
        );
        row(
            &format!("{steps} steps, sine (three input terms), reused"),
            a,
            b,
            Goal::Ratio(1.2),
        );
    }
    Ok(())
}

/// Random stable systems against stack-array loops of their size (5–16 states) and a heap
/// loop (64 states); unit step, reused storage.
fn sizes(fast: bool, reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let steps = if fast { 2_000 } else { 20_000 };
    let h = 1e-3;
    let sim = Rk4::new(h)?;
    let t_end = steps as f64 * h;
    println!("-- random stable systems, {steps} steps, unit step, reused Response");
    macro_rules! stack {
        ($($n:literal),*) => {$({
            let model = cases::random_stable($n, 42 + $n);
            let mut hand = StackHand::<$n>::new(&model, h, steps);
            let mut resp = Response::default();
            let (a, b) = race(
                reps,
                steps,
                || {
                    sim.run(&model, &StepInput::unit(), &[0.0; $n], t_end, Record::all().reuse(&mut resp))
                        .expect("run");
                    black_box(&resp);
                },
                || hand.run_step(Store::Reused(1), |_, _, _| {}),
            );
            row(&format!("{} states vs stack arrays", $n), a, b, Goal::Ratio(1.3));
        })*};
    }
    stack!(5, 8, 16);
    let model = cases::random_stable(64, 42 + 64);
    let mut hand = HeapHand::new(&model, h, steps);
    let x0 = vec![0.1; 64];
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
    row("64 states vs heap loop", a, b, Goal::Ratio(1.2));
    Ok(())
}

/// Nonlinear models through `Dynamics` against hand-written RK4 of the same equations.
fn nonlinear(fast: bool, reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let steps = if fast { 2_000 } else { 100_000 };
    let h = 1e-5;
    let sim = Rk4::new(h)?;
    let t_end = steps as f64 * h;
    let dt = sim.grid(0.0, t_end)?.dt();
    println!("-- nonlinear models (Dynamics), {steps} steps, reused Response");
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
    row("pendulum", a, b, Goal::Ratio(1.2));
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
    row("maglev", a, b, Goal::Ratio(1.2));
    Ok(())
}

/// The exact holds and the discrete recursion on the dc motor, against the same loop shape
/// `x+ = Φ x + Γ u` on stack arrays (one input term: the step is held), reused storage.
fn holds(fast: bool, reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let motor = cases::dc_motor();
    let h = 1e-5;
    let steps = if fast { 2_000 } else { 100_000 };
    let t_end = steps as f64 * h;
    let sampled = motor.c2d(h, C2d::Zoh)?;
    let (zoh, foh, rk4) = (Zoh::new(h)?, Foh::new(h)?, Rk4::new(h)?);
    let u = StepInput::unit();
    let mut resp = Response::default();
    let mut hand = StackHand::<3>::zoh(&sampled, h, steps);
    println!("-- exact holds, dc motor, {steps} steps of 1e-5, unit step, reused Response");
    let mut one = |name: &str, run: &mut dyn FnMut(&mut Response)| {
        let (a, b) = race(
            reps,
            steps,
            || {
                run(&mut resp);
                black_box(&resp);
            },
            || hand.run_step(Store::Reused(1), |_, _, _| {}),
        );
        row(name, a, b, Goal::Ratio(1.2));
    };
    one("Zoh vs stack loop x+ = Phi x + Gamma u", &mut |r| {
        zoh.run(&motor, &u, &[0.0; 3], t_end, Record::all().reuse(r))
            .expect("run")
    });
    one("Foh (held input) vs the same loop", &mut |r| {
        foh.run(&motor, &u, &[0.0; 3], t_end, Record::all().reuse(r))
            .expect("run")
    });
    one(
        "discrete recursion (c2d zoh model) vs the same loop",
        &mut |r| {
            rk4.run(&sampled, &u, &[0.0; 3], t_end, Record::all().reuse(r))
                .expect("run")
        },
    );
    Ok(())
}

#[cfg(feature = "rayon")]
fn batch(fast: bool, reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let variants = if fast { 100 } else { 1000 };
    let steps = if fast { 1_000 } else { 10_000 };
    let h = 1e-5;
    let t_end = steps as f64 * h;
    let models = cases::dc_motor_variants(variants);
    let sim = Rk4::new(h)?;
    // one pool alive at a time: the workers of a pool that has just finished spin a while
    // looking for work, which takes a core from the other pool's run (2 cores here)
    let pool = |k: usize| rayon::ThreadPoolBuilder::new().num_threads(k).build();
    let work = variants * steps;
    println!("-- lane batches: {variants} dc-motor variants x {steps} steps; ns per variant-step");
    let final_angle = |r: &Response| *r.state(2).last().unwrap_or(&0.0);
    let u = StepInput::unit();
    let summary = |p: &rayon::ThreadPool, every: usize| {
        p.install(|| {
            black_box(sim.run_batch(
                &models,
                &u,
                &[0.0; 3],
                t_end,
                Record::every(every).summary(final_angle),
            ))
        });
    };
    {
        let pool1 = pool(1)?;
        // the single-run limit: the hand-written loop, nothing stored
        let mut hand = StackHand::<3>::new(&cases::dc_motor(), h, steps);
        let mut acc = 0.0;
        let (lanes1, limit) = race(
            reps,
            work,
            || summary(&pool1, steps),
            // on the pool's thread too: both sides of a 1-thread row on one thread (the two
            // cores of a shared machine are not always equally fast)
            || {
                pool1.install(|| {
                    for _ in 0..variants {
                        hand.run_step(Store::Streamed, |_, _, y| acc += y);
                    }
                })
            },
        );
        black_box(acc);
        let goal = if cfg!(target_feature = "avx512f") || cfg!(target_feature = "avx2") {
            5.0
        } else {
            3.0
        };
        row(
            "3 states, 1 thread, final angle kept, vs single-run limit",
            lanes1,
            limit,
            Goal::Faster(goal),
        );
        // 16 states: lanes against single runs, per core
        let n16 = if fast { 16 } else { 64 };
        let steps16 = if fast { 500 } else { 5_000 };
        let t16 = steps16 as f64 * 1e-3;
        let sim16 = Rk4::new(1e-3)?;
        let models16: Vec<StateSpace> = (0..n16)
            .map(|k| cases::random_stable(16, 1000 + k as u64))
            .collect();
        let last = |r: &Response| *r.output(0).last().unwrap_or(&0.0);
        let (lanes, singles) = race(
            reps,
            n16 * steps16,
            || {
                pool1.install(|| {
                    black_box(sim16.run_batch(
                        &models16,
                        &u,
                        &[0.0; 16],
                        t16,
                        Record::every(steps16).summary(last),
                    ))
                });
            },
            || {
                pool1.install(|| {
                    for m in &models16 {
                        black_box(
                            sim16
                                .run(m, &u, &[0.0; 16], t16, Record::every(steps16))
                                .expect("run"),
                        );
                    }
                })
            },
        );
        row(
            &format!("16 states, {n16} variants, 1 thread, vs single runs"),
            lanes,
            singles,
            Goal::Faster(2.0),
        );
        // what any layout of lanes could gain: a step of 16 states is 256 multiplications
        // and 272 additions (split.rs's kernel: 16 rows of 16 products, 12 additions in the
        // four partial sums, 5 more with the leaf), a variant's whatever the lanes
        #[cfg(target_arch = "x86_64")]
        row(
            "16 states, single run vs this core's mul/add peak",
            singles,
            272.0 / pool1.install(mul_add_peak),
            Goal::Info,
        );
    }
    {
        let pool2 = pool(2)?;
        let (two, all2) = race(reps, work, || summary(&pool2, steps), || summary(&pool2, 1));
        row(
            "3 states, 2 threads, final angle kept",
            two,
            f64::NAN,
            Goal::Ns(1.0),
        );
        row(
            "3 states, 2 threads, every sample kept for the summary",
            all2,
            f64::NAN,
            Goal::Info,
        );
    }
    // all responses kept: memory speed (two pools, one after the other)
    let (mut r1, mut r2) = (Vec::new(), Vec::new());
    let (pool1, pool2) = (pool(1)?, pool(2)?);
    let (one, two) = race(
        reps.min(5),
        work,
        || {
            pool1.install(|| {
                black_box(sim.run_batch(
                    &models,
                    &u,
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
                    &u,
                    &[0.0; 3],
                    t_end,
                    Record::all().reuse_each(&mut r2),
                ))
            });
        },
    );
    drop((r1, r2));
    row(
        "3 states, all responses kept, 1 thread (limit: 2 threads)",
        one,
        two,
        Goal::Info,
    );
    Ok(())
}

#[cfg(not(feature = "rayon"))]
fn batch(_fast: bool, _reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    println!("-- lane batches: build with --features rayon");
    Ok(())
}

fn features() -> String {
    let f = [
        ("sse2", cfg!(target_feature = "sse2")),
        ("avx2", cfg!(target_feature = "avx2")),
        ("fma", cfg!(target_feature = "fma")),
        ("avx512f", cfg!(target_feature = "avx512f")),
    ];
    let on: Vec<&str> = f.iter().filter(|(_, b)| *b).map(|(n, _)| *n).collect();
    format!(
        "target features {} ({})",
        on.join(" "),
        if cfg!(target_feature = "avx2") {
            "target-cpu=native or similar"
        } else {
            "default target"
        }
    )
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}
