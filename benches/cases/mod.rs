//! The benchmark cases shared by `benches/sim.rs` (criterion) and `examples/bench_report.rs`:
//! the models and the hand-written loops that are the practical limit on this machine.
//!
//! Models (SI), the library's own (`dynsys::models`): dc motor (SPEC 5.1, (4-208)) with
//! Ra = 1 ohm, La = 1 mH, Ki = Kb = 0.05, Jm = 1e-5 kg m^2, Bm = 1e-5 N m s, states
//! (ia, wm, theta), input ea, output theta; pendulum theta'' = -(g/l) sin theta (4-252) with
//! g = 9.81, l = 1 (g/l = 9.81), m = 1 and no friction, its torque input held at zero; maglev
//! ball M y'' = M g - i^2/y, L di/dt = e - R i (4-276, 4-277), M = 0.05, g = 9.81, L = 0.01,
//! R = 1, held at its equilibrium y0 = 0.01 (i0 = sqrt(M g y0), e0 = R i0).
//!
//! Every hand-written loop stores the same signals as the dynsys run it is compared with
//! (times, states, outputs, signal-major) into buffers reused across runs.
//! The nonlinear loops evaluate the same equations with the parameters as constants (the
//! pendulum without its torque and friction terms, which are zero here); the library's models
//! compute theirs from their parameter structs, which is part of what the ratio measures.
// the hand-written loops index their stack arrays on purpose (the form the limit is)
#![allow(clippy::needless_range_loop)]

use std::hint::black_box;

use dynsys::models::dc_motor::{DcMotor, DcMotorParams};
use dynsys::models::maglev::{Maglev, MaglevParams};
use dynsys::models::pendulum::{Pendulum, PendulumParams};
use dynsys::prelude::*;
use dynsys::sim::LtiPropagator;
use nalgebra::DMatrix;

pub fn dc_motor() -> StateSpace {
    DcMotor::new(DcMotorParams {
        ra: 1.0,
        la: 1e-3,
        ki: 0.05,
        kb: 0.05,
        jm: 1e-5,
        bm: 1e-5,
    })
    .expect("valid dc motor")
    .voltage_to_angle()
}

/// 1000 (or `count`) dc-motor variants: Ra from 1 to 1.5 ohm.
#[cfg_attr(not(feature = "rayon"), allow(dead_code))] // for the batch cases only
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

/// The pendulum: g/l = 9.81, J = m l^2 = 1, no friction.
pub fn pendulum() -> Pendulum {
    Pendulum::new(PendulumParams {
        m: 1.0,
        l: 1.0,
        g: 9.81,
        b: 0.0,
    })
    .expect("valid pendulum")
}

/// The maglev ball: M = 0.05 kg, g = 9.81, L = 0.01 H, R = 1 ohm.
pub const MAGLEV: MaglevParams = MaglevParams {
    m: 0.05,
    g: 9.81,
    r: 1.0,
    l: 0.01,
};

/// The maglev ball's resting position y0 [m].
pub const MAGLEV_Y0: f64 = 0.01;

/// The maglev ball with [`MAGLEV`].
pub fn maglev() -> Maglev {
    Maglev::new(MAGLEV).expect("valid maglev ball")
}

/// Equilibrium state and voltage of the maglev ball at [`MAGLEV_Y0`].
pub fn maglev_equilibrium() -> ([f64; 3], f64) {
    let eq = maglev().equilibrium(MAGLEV_Y0).expect("valid position");
    (eq.state, eq.voltage)
}

/// Where a hand-written loop puts its samples (the same storage class as the dynsys run it is
/// the limit of).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Store {
    /// buffers made once and reused across runs, every `k`-th sample
    Reused(usize),
    /// fresh vectors each run (capacity reserved, filled by `push`: written once)
    Fresh,
    /// handed to a closure, nothing stored
    Streamed,
}

/// The tightest hand-written loop for an LTI model of `N` states on stack arrays: the
/// precomputed RK4 map `x+ = M x + g` (M and the input columns from [`LtiPropagator`]), with
/// `M x + g` summed as a pairwise tree (the shortest chain of dependent additions), one input
/// term `g = (N0 + N1 + N2) u` for a piecewise-constant input or three terms for a smooth one
/// (sampled at t + dt/2 and t + dt, the end sample reused), `t_k = k dt`, and t, x and the
/// output `y = c x` stored. No finiteness check inside the loop (one at the end).
pub struct StackHand<const N: usize> {
    /// M by columns
    m: [[f64; N]; N],
    /// P = M − I by columns (computed directly, as dynsys has it)
    p: [[f64; N]; N],
    n0: [f64; N],
    n1: [f64; N],
    n2: [f64; N],
    c: [f64; N],
    pub steps: usize,
    t_end: f64,
    dt: f64,
    tb: Vec<f64>,
    xb: Vec<f64>,
    yb: Vec<f64>,
}

/// `x+ = M x + g`: up to four partial sums of every fourth column, then pairs with `g` (the
/// shortest chain of dependent additions for small N; vectorises over the rows).
#[inline(always)]
fn map<const N: usize>(m: &[[f64; N]; N], x: &[f64; N], g: &[f64; N]) -> [f64; N] {
    let k = N.min(4);
    let mut acc = [[0.0; N]; 4];
    for c in 0..k {
        for i in 0..N {
            acc[c][i] = m[c][i] * x[c];
        }
    }
    for j in k..N {
        for i in 0..N {
            acc[j % k][i] += m[j][i] * x[j];
        }
    }
    std::array::from_fn(|i| {
        let a = |c: usize| acc[c][i];
        match k {
            1 => a(0) + g[i],
            2 => (a(0) + g[i]) + a(1),
            3 => (a(0) + a(1)) + (a(2) + g[i]),
            _ => ((a(0) + a(3)) + a(2)) + (a(1) + g[i]),
        }
    })
}

impl<const N: usize> StackHand<N> {
    /// The loop for `model` (single input, single output, `N` states) with step `h` for
    /// `steps` steps.
    pub fn new(model: &StateSpace, h: f64, steps: usize) -> StackHand<N> {
        assert!(N <= 16 && model.n_states() == N);
        let t_end = steps as f64 * h;
        let dt = Rk4::new(h).unwrap().grid(0.0, t_end).unwrap().dt();
        let p = LtiPropagator::new(model, dt).unwrap();
        StackHand {
            m: std::array::from_fn(|j| std::array::from_fn(|i| p.m()[(i, j)])),
            p: std::array::from_fn(|j| std::array::from_fn(|i| p.m_minus_identity()[(i, j)])),
            n0: std::array::from_fn(|i| p.n0()[(i, 0)]),
            n1: std::array::from_fn(|i| p.n1()[(i, 0)]),
            n2: std::array::from_fn(|i| p.n2()[(i, 0)]),
            c: std::array::from_fn(|i| model.c()[(0, i)]),
            steps,
            t_end,
            dt,
            tb: Vec::new(),
            xb: Vec::new(),
            yb: Vec::new(),
        }
    }

    /// The loop of the exact zero-order hold of a model of `N` states: `x+ = Φ x + Γ u` with
    /// `Φ`, `Γ` of the sampled model `sampled` (`c2d(h, C2d::Zoh)`), for `steps` steps of `h`
    /// ([`run_step`](Self::run_step) then takes the one input term `Γ u`).
    #[allow(dead_code)] // bench_report only
    pub fn zoh(sampled: &StateSpace, h: f64, steps: usize) -> StackHand<N> {
        assert!(N <= 16 && sampled.n_states() == N);
        StackHand {
            m: std::array::from_fn(|j| std::array::from_fn(|i| sampled.a()[(i, j)])),
            p: std::array::from_fn(|j| {
                std::array::from_fn(|i| sampled.a()[(i, j)] - if i == j { 1.0 } else { 0.0 })
            }),
            n0: std::array::from_fn(|i| sampled.b()[(i, 0)]),
            n1: [0.0; N],
            n2: [0.0; N],
            c: std::array::from_fn(|i| sampled.c()[(0, i)]),
            steps,
            t_end: steps as f64 * h,
            dt: h,
            tb: Vec::new(),
            xb: Vec::new(),
            yb: Vec::new(),
        }
    }

    /// The time of sample k (the last exactly t_end).
    #[inline(always)]
    fn time(&self, k: usize) -> f64 {
        if k == self.steps {
            self.t_end
        } else {
            k as f64 * self.dt
        }
    }

    #[inline(always)]
    fn output(&self, x: &[f64; N]) -> f64 {
        let mut y = self.c[0] * x[0];
        for i in 1..N {
            y += self.c[i] * x[i];
        }
        y
    }

    /// A unit step from rest (held: one input term), samples to `store`; `f` sees streamed
    /// samples.
    pub fn run_step(&mut self, store: Store, mut f: impl FnMut(f64, &[f64], f64)) {
        let g: [f64; N] = std::array::from_fn(|i| self.n0[i] + self.n1[i] + self.n2[i]);
        self.run(store, &mut f, |_, x, m| map(m, x, &g));
    }

    /// [`run_step`](Self::run_step) into reused storage, every step, with the state as
    /// dynsys keeps it (`sim/split.rs`): `x = X + x̃`, the small part stepped by
    /// `x̃⁺ = P x̃ + ((g + P X) + x̃)` (`P = M − I`), `X` absorbing it exactly (two-sum) every
    /// 64 steps. The same work as dynsys's run, not the tightest loop: the gap between the
    /// two is the price of the split state (no drift by rounding over long runs).
    #[allow(dead_code)] // bench_report and the sim bench only
    pub fn run_split(&mut self) {
        let (steps, ns) = (self.steps, self.steps + 1);
        let g: [f64; N] = std::array::from_fn(|i| self.n0[i] + self.n1[i] + self.n2[i]);
        self.tb.resize(ns, 0.0);
        self.xb.resize(N * ns, 0.0);
        self.yb.resize(ns, 0.0);
        let (p, c, dt, t_end) = (self.p, self.c, self.dt, self.t_end);
        let (tb, yb) = (&mut self.tb[..], &mut self.yb[..]);
        let mut rows = self.xb.chunks_exact_mut(ns);
        let xb: [&mut [f64]; N] = std::array::from_fn(|_| rows.next().unwrap());
        let (mut hi, mut lo) = ([0.0; N], [0.0; N]);
        tb[0] = 0.0;
        yb[0] = 0.0;
        // the kernel row by row, the tree of `map` (partial sums of every fourth column)
        let k4 = N.min(4);
        let kernel = |lo: &[f64; N], gq: &[f64; N]| -> [f64; N] {
            std::array::from_fn(|i| {
                let a = |c: usize| {
                    let mut s = p[c][i] * lo[c];
                    let mut j = c + k4;
                    while j < N {
                        s += p[j][i] * lo[j];
                        j += k4;
                    }
                    s
                };
                let leaf = gq[i] + lo[i];
                match k4 {
                    1 => a(0) + leaf,
                    2 => (a(0) + leaf) + a(1),
                    3 => (a(0) + a(1)) + (a(2) + leaf),
                    _ => ((a(0) + a(3)) + a(2)) + (a(1) + leaf),
                }
            })
        };
        let mut k = 0;
        while k < steps {
            for i in 0..N {
                let s = hi[i] + lo[i];
                let bb = s - hi[i];
                (hi[i], lo[i]) = (s, (hi[i] - (s - bb)) + (lo[i] - bb));
            }
            let gq: [f64; N] = std::array::from_fn(|i| {
                let mut q = p[0][i] * hi[0];
                for j in 1..N {
                    q += p[j][i] * hi[j];
                }
                g[i] + q
            });
            let stop = (k + 64).min(steps);
            while k < stop {
                lo = kernel(&lo, &gq);
                k += 1;
                let x: [f64; N] = std::array::from_fn(|i| hi[i] + lo[i]);
                tb[k] = if k == steps { t_end } else { k as f64 * dt };
                for i in 0..N {
                    xb[i][k] = x[i];
                }
                let mut y = c[0] * x[0];
                for i in 1..N {
                    y += c[i] * x[i];
                }
                yb[k] = y;
            }
        }
        black_box((tb, xb, yb));
    }

    /// From rest under the smooth input `u` (three input terms, two evaluations a step).
    pub fn run_smooth(&mut self, store: Store, u: impl Fn(f64) -> f64) {
        let (n0, n1, n2, dt) = (self.n0, self.n1, self.n2, self.dt);
        let mut u0 = u(0.0);
        self.run(store, &mut |_, _, _| {}, |k, x, m| {
            let t = k as f64 * dt;
            let (um, u1) = (u(t + 0.5 * dt), u(t + dt));
            let g = std::array::from_fn(|i| (n0[i] * u0 + n1[i] * um) + n2[i] * u1);
            u0 = u1;
            map(m, x, &g)
        });
    }

    #[inline(always)]
    fn run(
        &mut self,
        store: Store,
        f: &mut impl FnMut(f64, &[f64], f64),
        mut step: impl FnMut(usize, &[f64; N], &[[f64; N]; N]) -> [f64; N],
    ) {
        let steps = self.steps;
        let m = self.m;
        let mut x = [0.0; N];
        match store {
            Store::Reused(every) => {
                let ns = steps / every + 1 + usize::from(!steps.is_multiple_of(every));
                self.tb.resize(ns, 0.0);
                self.xb.resize(N * ns, 0.0);
                self.yb.resize(ns, 0.0);
                let (tb, xb, yb) = (&mut self.tb, &mut self.xb, &mut self.yb);
                let c = self.c;
                let out = |x: &[f64; N]| {
                    let mut y = c[0] * x[0];
                    for i in 1..N {
                        y += c[i] * x[i];
                    }
                    y
                };
                tb[0] = 0.0;
                yb[0] = out(&x);
                let mut j = 1;
                let mut countdown = every;
                for k in 0..steps {
                    x = step(k, &x, &m);
                    countdown -= 1;
                    if countdown == 0 || k + 1 == steps {
                        countdown = every;
                        tb[j] = if k + 1 == steps {
                            self.t_end
                        } else {
                            (k + 1) as f64 * self.dt
                        };
                        for i in 0..N {
                            xb[i * ns + j] = x[i];
                        }
                        yb[j] = out(&x);
                        j += 1;
                    }
                }
                black_box((tb, xb, yb));
            }
            Store::Fresh => {
                let ns = steps + 1;
                let mut tb = Vec::with_capacity(ns);
                let mut xb: [Vec<f64>; N] = std::array::from_fn(|_| Vec::with_capacity(ns));
                let mut yb = Vec::with_capacity(ns);
                tb.push(0.0);
                for v in &mut xb {
                    v.push(0.0);
                }
                yb.push(0.0);
                for k in 0..steps {
                    x = step(k, &x, &m);
                    tb.push(self.time(k + 1));
                    for (v, xi) in xb.iter_mut().zip(&x) {
                        v.push(*xi);
                    }
                    yb.push(self.output(&x));
                }
                black_box((&tb, &xb, &yb));
            }
            Store::Streamed => {
                f(0.0, &x, self.output(&x));
                for k in 0..steps {
                    x = step(k, &x, &m);
                    f(self.time(k + 1), &x, self.output(&x));
                }
            }
        }
        assert!(x.iter().all(|v| v.is_finite()), "diverged");
    }
}

/// The tightest hand-written loop for a large LTI model: `x+ = M x + g` with `M` on the heap,
/// the product four columns at a time (each row read and written once per four columns), one
/// input term, t, x and y stored into reused buffers.
pub struct HeapHand {
    m: Vec<f64>,
    g: Vec<f64>,
    c: Vec<f64>,
    n: usize,
    steps: usize,
    dt: f64,
    x: Vec<f64>,
    xn: Vec<f64>,
    tb: Vec<f64>,
    xb: Vec<f64>,
    yb: Vec<f64>,
}

impl HeapHand {
    pub fn new(model: &StateSpace, h: f64, steps: usize) -> HeapHand {
        let n = model.n_states();
        assert!(n.is_multiple_of(4), "four columns at a time");
        let dt = Rk4::new(h)
            .unwrap()
            .grid(0.0, steps as f64 * h)
            .unwrap()
            .dt();
        let p = LtiPropagator::new(model, dt).unwrap();
        let g = (p.n0() + p.n1() + p.n2())
            .column(0)
            .iter()
            .copied()
            .collect();
        let ns = steps + 1;
        HeapHand {
            m: p.m().as_slice().to_vec(),
            g,
            c: model.c().iter().copied().collect(),
            n,
            steps,
            dt,
            x: vec![0.0; n],
            xn: vec![0.0; n],
            tb: vec![0.0; ns],
            xb: vec![0.0; n * ns],
            yb: vec![0.0; ns],
        }
    }

    /// A unit step from `x0 = 0.1` everywhere.
    pub fn run(&mut self) {
        let (n, ns) = (self.n, self.steps + 1);
        self.x.fill(0.1);
        for k in 0..self.steps {
            let (x, xn) = (&self.x, &mut self.xn);
            xn.copy_from_slice(&self.g);
            for (cols, w) in self.m.chunks_exact(4 * n).zip(x.chunks_exact(4)) {
                let (c0, rest) = cols.split_at(n);
                let (c1, rest) = rest.split_at(n);
                let (c2, c3) = rest.split_at(n);
                for i in 0..n {
                    xn[i] += (w[0] * c0[i] + w[1] * c1[i]) + (w[2] * c2[i] + w[3] * c3[i]);
                }
            }
            std::mem::swap(&mut self.x, &mut self.xn);
            for i in 0..n {
                self.xb[i * ns + k + 1] = self.x[i];
            }
            self.yb[k + 1] = self.c.iter().zip(&self.x).map(|(a, b)| a * b).sum();
            self.tb[k + 1] = (k + 1) as f64 * self.dt;
        }
        assert!(self.x.iter().all(|v| v.is_finite()), "diverged");
        black_box((&self.tb, &self.xb, &self.yb));
    }
}

/// Hand-written RK4 of the pendulum on `[f64; 2]`; times, states and outputs (= states)
/// stored into `buf` (length `5 (steps + 1)`).
pub fn pendulum_hand(steps: usize, dt: f64, buf: &mut [f64]) {
    let ns = steps + 1;
    // the library's equation (4-253) with its precomputed coefficients g/l, b/J, 1/J (J = 1,
    // b = 0) and the input held at 0, as `pendulum()` runs it
    let (g_over_l, b_over_j, one_over_j, u) =
        (black_box(9.81), black_box(0.0), black_box(1.0), 0.0);
    let f = |x: &[f64; 2]| {
        [
            x[1],
            -(x[0].sin() * g_over_l) - x[1] * b_over_j + u * one_over_j,
        ]
    };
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
    let MaglevParams { m, g, l, r } = MAGLEV;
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
