//! The benchmark cases shared by `benches/sim.rs` (criterion) and `examples/bench_report.rs`:
//! the models and the hand-written loops that are the practical limit on this machine.
//!
//! Models (SI): dc motor (SPEC 5.1, (4-208)) with Ra = 1 ohm, La = 1 mH, Ki = Kb = 0.05,
//! Jm = 1e-5 kg m^2, Bm = 1e-5 N m s, states (ia, wm, theta), input ea, output theta;
//! pendulum theta'' = -(g/l) sin theta (4-252), g/l = 9.81; maglev ball
//! M y'' = M g - i^2/y, L di/dt = e - R i (4-276, 4-277), M = 0.05, L = 0.01, R = 1, held at
//! its equilibrium y0 = 0.01 (i0 = sqrt(M g y0), e0 = R i0).
//!
//! Every hand-written loop stores the same signals as the dynsys run it is compared with
//! (times, states, outputs, signal-major) into buffers reused across runs.
#![allow(dead_code)]

use std::hint::black_box;

use dynsys::prelude::*;
use dynsys::sim::LtiPropagator;
use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector3};

pub fn dc_motor() -> StateSpace {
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

/// 1000 (or `count`) dc-motor variants: Ra from 1 to 1.5 ohm.
pub fn dc_motor_variants(count: usize) -> Vec<StateSpace> {
    let base = dc_motor();
    (0..count)
        .map(|k| {
            let mut a = base.a().clone();
            a[(0, 0)] *= 1.0 + 0.5 * k as f64 / count as f64;
            StateSpace::new(a, base.b().clone(), base.c().clone(), base.d().clone())
                .expect("valid variant")
        })
        .collect()
}

/// A random stable single-input single-output system (seeded), A with entries in [-1, 1]
/// shifted left of its spectrum.
pub fn random_stable(n: usize, seed: u64) -> StateSpace {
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

pub struct Pendulum;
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

/// M, g, L, R, y0 of the maglev ball.
pub const MAGLEV: (f64, f64, f64, f64, f64) = (0.05, 9.81, 0.01, 1.0, 0.01);

pub struct Maglev;
impl Dynamics for Maglev {
    fn n_states(&self) -> usize {
        3
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        let (m, g, l, r, _) = MAGLEV;
        dx[0] = x[1];
        dx[1] = T::from(g) - x[2] * x[2] / (x[0] * m);
        dx[2] = (u[0] - x[2] * r) / l;
    }
}

/// Equilibrium state and voltage of the maglev ball.
pub fn maglev_equilibrium() -> ([f64; 3], f64) {
    let (m, g, _, r, y0) = MAGLEV;
    let i0 = (m * g * y0).sqrt();
    ([y0, 0.0, i0], r * i0)
}

/// The practical limit for the dc motor: precomputed propagator in `SMatrix<f64, 3, 3>`, step
/// input sampled inline at t + dt/2 and t + dt, times, states and output stored.
pub struct DcMotorHand {
    m: SMatrix<f64, 3, 3>,
    n0: SVector<f64, 3>,
    n1: SVector<f64, 3>,
    n2: SVector<f64, 3>,
    c: Vector3<f64>,
    steps: usize,
    t_end: f64,
    dt: f64,
    tb: Vec<f64>,
    xb: Vec<f64>,
    yb: Vec<f64>,
}

impl DcMotorHand {
    pub fn new(motor: &StateSpace, h: f64, steps: usize) -> DcMotorHand {
        let t_end = steps as f64 * h;
        let dt = Rk4::new(h).unwrap().grid(0.0, t_end).unwrap().dt();
        let p = LtiPropagator::new(motor, dt).unwrap();
        let ns = steps + 1;
        DcMotorHand {
            m: SMatrix::from_fn(|i, j| p.m()[(i, j)]),
            n0: SVector::from_fn(|i, _| p.n0()[(i, 0)]),
            n1: SVector::from_fn(|i, _| p.n1()[(i, 0)]),
            n2: SVector::from_fn(|i, _| p.n2()[(i, 0)]),
            c: Vector3::from_fn(|i, _| motor.c()[(0, i)]),
            steps,
            t_end,
            dt,
            tb: vec![0.0; ns],
            xb: vec![0.0; 3 * ns],
            yb: vec![0.0; ns],
        }
    }

    pub fn run(&mut self) {
        let (steps, dt, t_end, ns) = (self.steps, self.dt, self.t_end, self.steps + 1);
        let u = |t: f64| if t >= 0.0 { 1.0 } else { 0.0 };
        let mut x = SVector::<f64, 3>::zeros();
        let mut u0 = u(0.0);
        self.tb[0] = 0.0;
        for i in 0..3 {
            self.xb[i * ns] = x[i];
        }
        self.yb[0] = self.c.dot(&x);
        for k in 0..steps {
            let t = k as f64 * dt;
            let t1 = if k + 1 == steps {
                t_end
            } else {
                (k + 1) as f64 * dt
            };
            let (um, u1) = (u(t + 0.5 * dt), u(t1));
            x = self.m * x + self.n0 * u0 + self.n1 * um + self.n2 * u1;
            assert!(x.iter().all(|v| v.is_finite()), "diverged");
            u0 = u1;
            self.tb[k + 1] = t1;
            for i in 0..3 {
                self.xb[i * ns + k + 1] = x[i];
            }
            self.yb[k + 1] = self.c.dot(&x);
        }
        black_box((&self.tb, &self.xb, &self.yb));
    }
}

/// The practical limit for large models: one in-place `gemv` a step with the precomputed M;
/// times, states and output stored.
pub struct GemvHand {
    m: DMatrix<f64>,
    c: DVector<f64>,
    steps: usize,
    dt: f64,
    x: DVector<f64>,
    xn: DVector<f64>,
    tb: Vec<f64>,
    xb: Vec<f64>,
    yb: Vec<f64>,
}

impl GemvHand {
    pub fn new(model: &StateSpace, h: f64, steps: usize) -> GemvHand {
        let n = model.n_states();
        let dt = Rk4::new(h)
            .unwrap()
            .grid(0.0, steps as f64 * h)
            .unwrap()
            .dt();
        let p = LtiPropagator::new(model, dt).unwrap();
        let ns = steps + 1;
        GemvHand {
            m: p.m().clone(),
            c: DVector::from_iterator(n, model.c().iter().copied()),
            steps,
            dt,
            x: DVector::zeros(n),
            xn: DVector::zeros(n),
            tb: vec![0.0; ns],
            xb: vec![0.0; n * ns],
            yb: vec![0.0; ns],
        }
    }

    pub fn run(&mut self) {
        let (n, ns) = (self.x.len(), self.steps + 1);
        self.x.fill(0.1);
        for k in 0..self.steps {
            self.xn.gemv(1.0, &self.m, &self.x, 0.0);
            std::mem::swap(&mut self.x, &mut self.xn);
            for i in 0..n {
                self.xb[i * ns + k + 1] = self.x[i];
            }
            self.yb[k + 1] = self.c.dot(&self.x);
            self.tb[k + 1] = (k + 1) as f64 * self.dt;
        }
        black_box((&self.tb, &self.xb, &self.yb));
    }
}

/// Hand-written RK4 of the pendulum on `[f64; 2]`; times, states and outputs (= states)
/// stored into `buf` (length `5 (steps + 1)`).
pub fn pendulum_hand(steps: usize, dt: f64, buf: &mut [f64]) {
    let ns = steps + 1;
    let f = |x: &[f64; 2]| [x[1], -(x[0].sin() * 9.81)];
    let mut x = [0.5, 0.0];
    for k in 0..steps {
        let k1 = f(&x);
        let k2 = f(&[x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]]);
        let k3 = f(&[x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]]);
        let k4 = f(&[x[0] + dt * k3[0], x[1] + dt * k3[1]]);
        for i in 0..2 {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        assert!(x.iter().all(|v| v.is_finite()), "diverged");
        for i in 0..2 {
            buf[i * ns + k + 1] = x[i];
            buf[(2 + i) * ns + k + 1] = x[i];
        }
        buf[4 * ns + k + 1] = (k + 1) as f64 * dt;
    }
    black_box(&buf);
}

/// Hand-written RK4 of the maglev ball on `[f64; 3]`, constant voltage; times, states and
/// outputs (= states) stored into `buf` (length `7 (steps + 1)`).
pub fn maglev_hand(steps: usize, dt: f64, buf: &mut [f64]) {
    let ns = steps + 1;
    let (m, g, l, r, _) = MAGLEV;
    let (x0, e0) = maglev_equilibrium();
    let f = |x: &[f64; 3], u: f64| [x[1], g - x[2] * x[2] / (x[0] * m), (u - x[2] * r) / l];
    let mut x = x0;
    for k in 0..steps {
        let k1 = f(&x, e0);
        let k2 = f(&std::array::from_fn(|i| x[i] + 0.5 * dt * k1[i]), e0);
        let k3 = f(&std::array::from_fn(|i| x[i] + 0.5 * dt * k2[i]), e0);
        let k4 = f(&std::array::from_fn(|i| x[i] + dt * k3[i]), e0);
        for i in 0..3 {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        assert!(x.iter().all(|v| v.is_finite()), "diverged");
        for i in 0..3 {
            buf[i * ns + k + 1] = x[i];
            buf[(3 + i) * ns + k + 1] = x[i];
        }
        buf[6 * ns + k + 1] = (k + 1) as f64 * dt;
    }
    black_box(&buf);
}
