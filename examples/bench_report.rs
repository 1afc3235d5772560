//! Speed of the RK4 core against hand-written loops (the practical limit on this machine).
//!
//! For each case: ns per step of dynsys (in-place `_into` run reusing its response, and the
//! allocating convenience where it applies) and of a hand-written loop doing the same work
//! (same signals stored into a buffer reused across runs), and their ratio. Figures are
//! medians of several interleaved repetitions. `DYNSYS_FAST=1` runs a few thousand steps a
//! case (CI). Build with `--release` (and `--features rayon` for the batch row).
//!
//! Models (SI): dc motor (SPEC 5.1, 4-208) with Ra = 1 Ω, La = 1 mH, Ki = Kb = 0.05,
//! Jm = 1e-5 kg m², Bm = 1e-5 N m s, states (ia, wm, theta), input ea, output theta;
//! pendulum theta'' = -(g/l) sin theta (4-252), g/l = 9.81; maglev ball
//! M y'' = M g - i²/y, L di/dt = e - R i (4-276, 4-277), M = 0.05, L = 0.01, R = 1, at its
//! equilibrium y0 = 0.01 (i0 = sqrt(M g y0), e0 = R i0).
use std::hint::black_box;
use std::time::Instant;

use dynsys::prelude::*;
use dynsys::sim::{Constant, LtiPropagator, Zero};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

fn fast() -> bool {
    std::env::var_os("DYNSYS_FAST").is_some()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Times `f` (which runs `steps` steps) `reps` times interleaved with `g`; medians in ns/step.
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

fn dc_motor() -> StateSpace {
    let (ra, la, ki, kb, jm, bm) = (1.0, 1e-3, 0.05, 0.05, 1e-5, 1e-5);
    StateSpace::new(
        DMatrix::from_row_slice(
            3,
            3,
            &[
                -ra / la,
                -kb / la,
                0.0,
                ki / jm,
                -bm / jm,
                0.0,
                0.0,
                1.0,
                0.0,
            ],
        ),
        DMatrix::from_row_slice(3, 1, &[1.0 / la, 0.0, 0.0]),
        DMatrix::from_row_slice(1, 3, &[0.0, 0.0, 1.0]),
        DMatrix::zeros(1, 1),
    )
    .expect("valid dc motor")
}

/// A random stable system (seeded): A with entries in [-1, 1], shifted left of its spectrum.
fn random_stable(n: usize, seed: u64) -> StateSpace {
    let mut s = seed;
    let mut rnd = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let a = DMatrix::from_fn(n, n, |_, _| rnd());
    let b = DMatrix::from_fn(n, 1, |_, _| rnd());
    let c = DMatrix::from_fn(1, n, |_, _| rnd());
    let shift = a
        .clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
        + 0.5;
    let a = a - DMatrix::identity(n, n) * shift;
    StateSpace::new(a, b, c, DMatrix::zeros(1, 1)).expect("valid random system")
}

struct Pendulum;
impl Dynamics for Pendulum {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
        dx[0] = x[1];
        dx[1] = -(x[0].sin() * 9.81);
    }
}

const MG: (f64, f64, f64, f64, f64) = (0.05, 9.81, 0.01, 1.0, 0.01); // M, g, L, R, y0
struct Maglev;
impl Dynamics for Maglev {
    fn n_states(&self) -> usize {
        3
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        let (m, g, l, r, _) = MG;
        dx[0] = x[1];
        dx[1] = T::from(g) - x[2] * x[2] / (x[0] * m);
        dx[2] = (u[0] - x[2] * r) / l;
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fast = fast();
    let reps = if fast { 3 } else { 9 };
    println!(
        "dynsys RK4 bench_report ({} mode, medians of {reps} interleaved runs, ns per step)",
        if fast { "FAST" } else { "full" }
    );
    println!(
        "{:<44} {:>10} {:>10} {:>8}",
        "case", "dynsys", "limit", "ratio"
    );
    let row = |name: &str, ours: f64, limit: f64| {
        println!(
            "{name:<44} {ours:>10.2} {limit:>10.2} {:>7.2}x",
            ours / limit
        );
    };

    // ---- dc motor, step input, h = 1e-5 ----
    let motor = dc_motor();
    let h = 1e-5;
    let sim = Rk4::new(h)?;
    let sizes: &[usize] = if fast {
        &[2_000]
    } else {
        &[10_000, 100_000, 1_000_000]
    };
    for &steps in sizes {
        let t_end = steps as f64 * h;
        let grid = sim.grid(0.0, t_end)?;
        let dt = grid.dt();
        let prop = LtiPropagator::new(&motor, dt)?;
        let m3: SMatrix<f64, 3, 3> = SMatrix::from_fn(|i, j| prop.m()[(i, j)]);
        let n0: SVector<f64, 3> = SVector::from_fn(|i, _| prop.n0()[(i, 0)]);
        let n1: SVector<f64, 3> = SVector::from_fn(|i, _| prop.n1()[(i, 0)]);
        let n2: SVector<f64, 3> = SVector::from_fn(|i, _| prop.n2()[(i, 0)]);
        let c = nalgebra::Vector3::new(0.0, 0.0, 1.0);
        let ns = steps + 1;
        let (mut tb, mut xb, mut yb) = (vec![0.0; ns], vec![0.0; 3 * ns], vec![0.0; ns]);
        let step_u = Step::unit();
        let mut hand = || {
            let u = |t: f64| {
                if t >= step_u.start {
                    step_u.amplitude
                } else {
                    0.0
                }
            };
            let mut x = SVector::<f64, 3>::zeros();
            let mut u0 = u(0.0);
            tb[0] = 0.0;
            for i in 0..3 {
                xb[i * ns] = x[i];
            }
            yb[0] = c.dot(&x);
            for k in 0..steps {
                let t = k as f64 * dt;
                let t1 = if k + 1 == steps {
                    t_end
                } else {
                    (k + 1) as f64 * dt
                };
                let (um, u1) = (u(t + 0.5 * dt), u(t1));
                x = m3 * x + n0 * u0 + n1 * um + n2 * u1;
                if !x.iter().all(|v| v.is_finite()) {
                    panic!("diverged");
                }
                u0 = u1;
                tb[k + 1] = t1;
                for i in 0..3 {
                    xb[i * ns + k + 1] = x[i];
                }
                yb[k + 1] = c.dot(&x);
            }
            black_box((&tb, &xb, &yb));
        };
        let mut resp = Response::default();
        let mut ours = || {
            sim.simulate_into(&motor, &step_u, &[0.0; 3], t_end, &mut resp)
                .expect("run");
            black_box(&resp);
        };
        let r = if steps >= 1_000_000 {
            reps.min(5)
        } else {
            reps
        };
        let (a, b) = race(r, steps, &mut ours, &mut hand);
        row(&format!("dc motor {steps} steps, simulate_into"), a, b);
        let mut alloc = || {
            black_box(sim.step(&motor, t_end).expect("run"));
        };
        let (a, b) = race(r, steps, &mut alloc, &mut hand);
        row(
            &format!("dc motor {steps} steps, step() (allocating)"),
            a,
            b,
        );
    }

    // ---- random stable systems vs a bare gemv loop ----
    for n in [16usize, 64] {
        let steps = if fast { 2_000 } else { 20_000 };
        let model = random_stable(n, 42 + n as u64);
        let sim = Rk4::new(1e-3)?;
        let t_end = steps as f64 * 1e-3;
        let dt = sim.grid(0.0, t_end)?.dt();
        let prop = LtiPropagator::new(&model, dt)?;
        let m = prop.m().clone();
        let c = DVector::from_iterator(n, model.c().iter().copied());
        let ns = steps + 1;
        let (mut xb, mut yb) = (vec![0.0; n * ns], vec![0.0; ns]);
        let mut hand = || {
            let mut x = DVector::<f64>::from_element(n, 0.1);
            let mut xn = DVector::<f64>::zeros(n);
            for k in 0..steps {
                xn.gemv(1.0, &m, &x, 0.0);
                std::mem::swap(&mut x, &mut xn);
                for i in 0..n {
                    xb[i * ns + k + 1] = x[i];
                }
                yb[k + 1] = c.dot(&x);
            }
            black_box((&xb, &yb));
        };
        let x0 = vec![0.1; n];
        let mut resp = Response::default();
        let mut ours = || {
            sim.simulate_into(&model, &Step::unit(), &x0, t_end, &mut resp)
                .expect("run");
            black_box(&resp);
        };
        let (a, b) = race(reps, steps, &mut ours, &mut hand);
        row(&format!("random {n} states, simulate_into vs gemv"), a, b);
    }

    // ---- nonlinear models through Dynamics vs hand-written RK4 ----
    {
        let steps = if fast { 2_000 } else { 100_000 };
        let sim = Rk4::new(1e-5)?;
        let t_end = steps as f64 * 1e-5;
        let dt = sim.grid(0.0, t_end)?.dt();
        let ns = steps + 1;
        let mut buf = vec![0.0; 4 * ns];
        let f = |x: &[f64; 2]| [x[1], -(x[0].sin() * 9.81)];
        let mut hand = || {
            let mut x = [0.5, 0.0];
            for k in 0..steps {
                let k1 = f(&x);
                let k2 = f(&[x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]]);
                let k3 = f(&[x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]]);
                let k4 = f(&[x[0] + dt * k3[0], x[1] + dt * k3[1]]);
                for i in 0..2 {
                    x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                if !x.iter().all(|v| v.is_finite()) {
                    panic!("diverged");
                }
                for i in 0..2 {
                    buf[i * ns + k + 1] = x[i];
                    buf[(2 + i) * ns + k + 1] = x[i];
                }
            }
            black_box(&buf);
        };
        let mut resp = Response::default();
        let mut ours = || {
            sim.simulate_nonlinear_into(&Pendulum, &Zero(0), &[0.5, 0.0], t_end, &mut resp)
                .expect("run");
            black_box(&resp);
        };
        let (a, b) = race(reps, steps, &mut ours, &mut hand);
        row(&format!("pendulum {steps} steps (Dynamics)"), a, b);

        let (mm, g, l, r, y0) = MG;
        let i0 = (mm * g * y0).sqrt();
        let e0 = r * i0;
        let fm = |x: &[f64; 3], u: f64| [x[1], g - x[2] * x[2] / (x[0] * mm), (u - x[2] * r) / l];
        let mut buf = vec![0.0; 6 * ns];
        let mut hand = || {
            let mut x = [y0, 0.0, i0];
            for k in 0..steps {
                let (u0, um, u1) = (e0, e0, e0);
                let k1 = fm(&x, u0);
                let k2 = fm(&std::array::from_fn(|i| x[i] + 0.5 * dt * k1[i]), um);
                let k3 = fm(&std::array::from_fn(|i| x[i] + 0.5 * dt * k2[i]), um);
                let k4 = fm(&std::array::from_fn(|i| x[i] + dt * k3[i]), u1);
                for i in 0..3 {
                    x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                if !x.iter().all(|v| v.is_finite()) {
                    panic!("diverged");
                }
                for i in 0..3 {
                    buf[i * ns + k + 1] = x[i];
                    buf[(3 + i) * ns + k + 1] = x[i];
                }
            }
            black_box(&buf);
        };
        let u = Constant(vec![e0]);
        let mut ours = || {
            sim.simulate_nonlinear_into(&Maglev, &u, &[y0, 0.0, i0], t_end, &mut resp)
                .expect("run");
            black_box(&resp);
        };
        let (a, b) = race(reps, steps, &mut ours, &mut hand);
        row(&format!("maglev {steps} steps (Dynamics)"), a, b);
    }

    batch(fast, reps)?;
    println!("load: {}", load());
    Ok(())
}

#[cfg(feature = "rayon")]
fn batch(fast: bool, reps: usize) -> Result<(), Box<dyn std::error::Error>> {
    let variants = if fast { 100 } else { 1000 };
    let steps = if fast { 1_000 } else { 10_000 };
    let h = 1e-5;
    let base = dc_motor();
    let models: Vec<StateSpace> = (0..variants)
        .map(|k| {
            let mut a = base.a().clone();
            a[(0, 0)] *= 1.0 + 0.5 * k as f64 / variants as f64; // Ra varied
            StateSpace::new(a, base.b().clone(), base.c().clone(), base.d().clone())
        })
        .collect::<Result<_, _>>()?;
    let sim = Rk4::new(h)?;
    let t_end = steps as f64 * h;
    let pool1 = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    let pool2 = rayon::ThreadPoolBuilder::new().num_threads(2).build()?;
    let mut r1 = Vec::new();
    let mut r2 = Vec::new();
    let total = variants * steps;
    let (one, two) = race(
        reps,
        total,
        || {
            pool1.install(|| {
                black_box(sim.simulate_batch_into(
                    &models,
                    &Step::unit(),
                    &[0.0; 3],
                    t_end,
                    &mut r1,
                ))
            });
        },
        || {
            pool2.install(|| {
                black_box(sim.simulate_batch_into(
                    &models,
                    &Step::unit(),
                    &[0.0; 3],
                    t_end,
                    &mut r2,
                ))
            });
        },
    );
    println!(
        "{:<44} {one:>10.2} {two:>10.2} {:>7.2}x speed-up",
        format!("batch {variants} x {steps} steps, 1 vs 2 threads"),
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
