//! The LTI fast path: one RK4 step of `dx/dt = A x + B u` as a fixed linear map.
//!
//! # Derivation
//! Classic RK4 with step h on `f(x, u) = A x + B u`, inputs `u0 = u(t)`, `um = u(t + h/2)`,
//! `u1 = u(t + h)`:
//! ```text
//! k1 = A x + B u0
//! k2 = A (x + h/2 k1) + B um = (A + h/2 A²) x + h/2 A B u0 + B um
//! k3 = A (x + h/2 k2) + B um = (A + h/2 A² + h²/4 A³) x + h²/4 A² B u0 + (I + h/2 A) B um
//! k4 = A (x + h k3) + B u1   = (A + h A² + h²/2 A³ + h³/4 A⁴) x + h³/4 A³ B u0
//!                              + (h A + h²/2 A²) B um + B u1
//! x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//! Collecting terms (write `H = h A`):
//! ```text
//! x+ = M x + N0 u0 + N1 um + N2 u1
//! M  = I + H + H²/2 + H³/6 + H⁴/24
//! N0 = h/6 (I + H + H²/2 + H³/4) B
//! N1 = h/6 (4 I + 2 H + H²/2) B
//! N2 = h/6 B
//! ```
//! `M` is the degree-4 Taylor polynomial of `e^{hA}`, and `N0 + N1 + N2` that of
//! `∫₀ʰ e^{As} ds B` — for constant input the step is the exact discretisation to O(h⁵).
//! The matrices depend only on A, B and the step, so a run computes them once — by the
//! crate's one RK4 stage kernel (`sim/kernel.rs`, see [`Rk4::step`](super::Rk4::step)) applied to the columns of the
//! identity, so the map is the four-stage step to rounding by construction.
//!
//! The kernel gives `M − I` directly (the increment of a step from `x = e_j`), without the
//! cancellation of forming `M` and subtracting the identity; [`LtiPropagator::m`] is
//! `I + (M − I)` rounded.
//!
//! # The steppers
//! Runs step in increment form, `x⁺ = x + (M − I) x + g` with `g = N0 u(t) + N1 u(t + h/2) +
//! N2 u(t + h)` (one term `g` a step while the input is held), the state split into a large
//! part that changes every few steps and a small part that takes the increments, so that long
//! runs with small steps do not drift by rounding (the split form, `sim/lanes.rs`). Models of
//! 1–16 states run in the fixed-size stepper of `sim/lanes.rs` (sizes known at compile time,
//! chosen once per run; the lane batches of `Rk4::run_batch` are the same stepper with several
//! variants in lockstep, for 1–4 states), larger ones in the general stepper (the same
//! arithmetic on heap vectors, a matrix–vector product four columns at a time).

use nalgebra::DMatrix;

use super::driver::{Stepper, drive, drive_lanes};
use super::grid::Grid;
use super::input::Input;
use super::kernel::{Stages, increment, stages};
use super::lanes::{LaneParts, Lanes, MAX_FIXED_N};
use super::plumbing::{LaneSinks, Sink, Start};
use super::sampler::{Driven, PerLane, Sampler};
use super::split::{FOLD_EVERY, two_sum};
use crate::error::{Error, Result};
use crate::ss::StateSpace;

/// The RK4 step of an LTI model as a linear map: `x+ = M x + N0 u(t) + N1 u(t + h/2)
/// + N2 u(t + h)` (derivation in the [module docs](self)).
///
/// Equal to the four-stage RK4 step to rounding. Useful to anyone stepping an LTI model by
/// hand (e.g. with a delay buffer feeding the inputs).
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::sim::LtiPropagator;
/// use nalgebra::dmatrix;
/// // dx/dt = -x + u, one step of h = 0.1 from x = 1 with u = 0: the Taylor polynomial of e^-h
/// let ss = StateSpace::new(dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0], dmatrix![0.0])?;
/// let p = LtiPropagator::new(&ss, 0.1)?;
/// let mut x = [0.0];
/// p.step(&[1.0], &[0.0], &[0.0], &[0.0], &mut x)?;
/// let h: f64 = 0.1;
/// let taylor = 1.0 - h + h * h / 2.0 - h.powi(3) / 6.0 + h.powi(4) / 24.0;
/// assert!((x[0] - taylor).abs() <= 2.0 * f64::EPSILON); // equal to rounding
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LtiPropagator {
    h: f64,
    mi: DMatrix<f64>,
    m: DMatrix<f64>,
    n0: DMatrix<f64>,
    n1: DMatrix<f64>,
    n2: DMatrix<f64>,
}

impl LtiPropagator {
    /// The propagator of `model` for step `h`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `h <= 0`, NaN or infinite.
    pub fn new(model: &StateSpace, h: f64) -> Result<LtiPropagator> {
        crate::error::check_positive("step size h", h)?;
        Ok(Self::compute(model, h))
    }

    /// The matrices by the RK4 stage kernel: column j of `M − I` is the increment of one
    /// step from `x = e_j` without input, column j of `N0` (`N1`, `N2`) the increment from
    /// `x = 0` with input `e_j` at `t` (at `t + h/2`, at `t + h`) only.
    pub(crate) fn compute(model: &StateSpace, h: f64) -> LtiPropagator {
        let (n, m) = (model.n_states(), model.n_inputs());
        let (a, b) = (model.a(), model.b());
        // `dx = A x + B u`, each row's sum from 0 in increasing column order (x, then u),
        // computed a column at a time: the same operations on every row as the row-by-row
        // sum, over contiguous memory (column-major) without an index test per entry —
        // 64 states: 15.1 → 5.3 million instructions a propagator (callgrind)
        // (columns of A and B: n entries each; with n = 0 there are none, chunks of 1 of
        // nothing)
        let rows = n.max(1);
        let axpy = |dx: &mut [f64], col: &[f64], w: f64| {
            for (d, c) in dx.iter_mut().zip(col) {
                *d += c * w;
            }
        };
        let f = |_t: f64, x: &[f64], u: &[f64], dx: &mut [f64]| {
            dx.fill(0.0);
            for (col, xj) in a.as_slice().chunks_exact(rows).zip(x) {
                axpy(dx, col, *xj);
            }
            for (col, uj) in b.as_slice().chunks_exact(rows).zip(u) {
                axpy(dx, col, *uj);
            }
        };
        let mut buf = vec![0.0; 5 * n];
        let mut x = vec![0.0; n];
        let mut inc = vec![0.0; n];
        let zero = vec![0.0; m];
        let mut unit = vec![0.0; m];
        let mut mi = DMatrix::zeros(n, n);
        for j in 0..n {
            x.fill(0.0);
            x[j] = 1.0;
            let mut s = Stages::split(&mut buf, n);
            stages(f, 0.0, h, &x, &zero, &zero, &zero, &mut s);
            increment(&mut inc, h, &s);
            mi.column_mut(j).copy_from_slice(&inc);
        }
        x.fill(0.0);
        let mut ns = [
            DMatrix::zeros(n, m),
            DMatrix::zeros(n, m),
            DMatrix::zeros(n, m),
        ];
        for (which, nk) in ns.iter_mut().enumerate() {
            for j in 0..m {
                unit.fill(0.0);
                unit[j] = 1.0;
                let (u0, um, u1) = match which {
                    0 => (&unit, &zero, &zero),
                    1 => (&zero, &unit, &zero),
                    _ => (&zero, &zero, &unit),
                };
                let mut s = Stages::split(&mut buf, n);
                stages(f, 0.0, h, &x, u0, um, u1, &mut s);
                increment(&mut inc, h, &s);
                nk.column_mut(j).copy_from_slice(&inc);
            }
        }
        let [n0, n1, n2] = ns;
        let m_full = &mi + DMatrix::<f64>::identity(n, n);
        LtiPropagator {
            h,
            mi,
            m: m_full,
            n0,
            n1,
            n2,
        }
    }

    /// The step the matrices were computed for.
    pub fn h(&self) -> f64 {
        self.h
    }
    /// `M = I + hA + (hA)²/2 + (hA)³/6 + (hA)⁴/24` (n×n).
    pub fn m(&self) -> &DMatrix<f64> {
        &self.m
    }
    /// `M − I = hA + (hA)²/2 + (hA)³/6 + (hA)⁴/24` (n×n), computed directly by the stage
    /// kernel (not as `M` minus the identity, which would lose the digits of `hA` when the
    /// step is small).
    pub fn m_minus_identity(&self) -> &DMatrix<f64> {
        &self.mi
    }
    /// `N0 = h/6 (I + hA + (hA)²/2 + (hA)³/4) B` (n×m), multiplies `u(t)`.
    pub fn n0(&self) -> &DMatrix<f64> {
        &self.n0
    }
    /// `N1 = h/6 (4I + 2hA + (hA)²/2) B` (n×m), multiplies `u(t + h/2)`.
    pub fn n1(&self) -> &DMatrix<f64> {
        &self.n1
    }
    /// `N2 = h/6 B` (n×m), multiplies `u(t + h)`.
    pub fn n2(&self) -> &DMatrix<f64> {
        &self.n2
    }

    /// One step: writes `x + ((M − I) x + N0 u0 + N1 um + N2 u1)` into `out` (the increment
    /// first, then one addition).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] naming the slice whose length does not fit.
    pub fn step(
        &self,
        x: &[f64],
        u0: &[f64],
        um: &[f64],
        u1: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        let (n, m) = (self.m.nrows(), self.n0.ncols());
        for (what, len, want) in [
            ("state x", x.len(), n),
            ("input u0", u0.len(), m),
            ("input um", um.len(), m),
            ("input u1", u1.len(), m),
            ("output slice out", out.len(), n),
        ] {
            if len != want {
                return Err(Error::LengthMismatch {
                    what: what.into(),
                    expected: want,
                    found: len,
                });
            }
        }
        for (i, o) in out.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (j, xj) in x.iter().enumerate() {
                acc += self.mi[(i, j)] * xj;
            }
            for (j, ((a, b), c)) in u0.iter().zip(um).zip(u1).enumerate() {
                acc += self.n0[(i, j)] * a + self.n1[(i, j)] * b + self.n2[(i, j)] * c;
            }
            *o = x[i] + acc;
        }
        Ok(())
    }
}

/// An LTI stepper whose state and outputs can be read, and which can be stepped with input
/// samples given from outside (by the exact-delay runs, which step the core of a delay model
/// with inputs `[u; w]` they compute themselves).
pub(crate) trait LtiStepper: Stepper {
    /// The current state.
    fn state(&mut self) -> &[f64];
    /// One step with the given samples `u(t)`, `u(t + dt/2)`, `u(t + dt)`.
    fn advance_with(&mut self, u0: &[f64], um: &[f64], u1: &[f64]);
    /// `C x + D u` at the current state.
    fn output_into(&mut self, u: &[f64], y: &mut [f64]);
}

/// Something to do with the stepper of an LTI model (a generic callback: the stepper's type
/// depends on the model's sizes).
pub(crate) trait WithStepper {
    /// What it returns.
    type Out;
    /// Does it.
    fn with<K: LtiStepper>(self, stepper: K) -> Self::Out;
}

/// The parts of the lane of `model` with propagator `prop`, from `x0`.
pub(crate) fn lane_parts<'a>(
    prop: &'a LtiPropagator,
    model: &'a StateSpace,
    x0: &'a [f64],
) -> LaneParts<'a> {
    LaneParts {
        mi: &prop.mi,
        n0: &prop.n0,
        n1: &prop.n1,
        n2: &prop.n2,
        c: model.c(),
        d: model.d(),
        x0,
    }
}

/// Evaluates `$body` with `$N` a constant equal to the model size `$n` when it is in
/// `1..=MAX_FIXED_N` (the fixed-size stepper's sizes), `$other` otherwise: the one dispatch
/// from a run-time size to the fixed-size stepper.
macro_rules! with_fixed_size {
    ($n:expr, $N:ident => $body:expr, _ => $other:expr) => {
        match $n {
            1 => {
                const $N: usize = 1;
                $body
            }
            2 => {
                const $N: usize = 2;
                $body
            }
            3 => {
                const $N: usize = 3;
                $body
            }
            4 => {
                const $N: usize = 4;
                $body
            }
            5 => {
                const $N: usize = 5;
                $body
            }
            6 => {
                const $N: usize = 6;
                $body
            }
            7 => {
                const $N: usize = 7;
                $body
            }
            8 => {
                const $N: usize = 8;
                $body
            }
            9 => {
                const $N: usize = 9;
                $body
            }
            10 => {
                const $N: usize = 10;
                $body
            }
            11 => {
                const $N: usize = 11;
                $body
            }
            12 => {
                const $N: usize = 12;
                $body
            }
            13 => {
                const $N: usize = 13;
                $body
            }
            14 => {
                const $N: usize = 14;
                $body
            }
            15 => {
                const $N: usize = 15;
                $body
            }
            16 => {
                const $N: usize = 16;
                $body
            }
            _ => $other,
        }
    };
}
const _: () = assert!(MAX_FIXED_N == 16);

/// Builds the stepper of `model` for step `h` from `x0` — the fixed-size one for 1–16 states —
/// and hands it to `job`.
pub(crate) fn with_stepper<W: WithStepper>(
    model: &StateSpace,
    h: f64,
    x0: &[f64],
    job: W,
) -> W::Out {
    let prop = LtiPropagator::compute(model, h);
    let parts = [lane_parts(&prop, model, x0)];
    with_fixed_size!(model.n_states(),
        N => job.with(Lanes::<N, 1, Driven>::new(&parts, Driven)),
        _ => job.with(General::new(&prop, model, x0)))
}

/// Drives an LTI stepper over a grid into a sink.
struct Drive<'a, I: ?Sized, S> {
    input: &'a I,
    grid: &'a Grid,
    sink: &'a mut S,
}

impl<I: Input + ?Sized, S: Sink> WithStepper for Drive<'_, I, S> {
    type Out = Result<()>;
    fn with<K: LtiStepper>(self, mut stepper: K) -> Result<()> {
        drive(&mut stepper, self.input, self.grid, self.sink)
    }
}

/// Runs an LTI model on `grid` (already validated: dimensions fit, x0 finite).
pub(crate) fn run<I: Input + ?Sized, S: Sink>(
    model: &StateSpace,
    input: &I,
    x0: &[f64],
    grid: &Grid,
    sink: &mut S,
) -> Result<()> {
    let h = if grid.n_steps == 0 { 1.0 } else { grid.dt() };
    with_stepper(model, h, x0, Drive { input, grid, sink })
}

/// Lanes a group of `n`-state models runs in: as many as fill the vector registers the build
/// targets (8 f64 with AVX-512, else 4 — two SSE2 or one AVX register a row — for up to 4
/// states, where a single run leaves the core mostly idle; 4 above, where one lane already has
/// several independent sums). Measured with the default target (dc motor, 1 thread, best of
/// 6): 1.48 ns a variant-step with 4 lanes, 1.54 with 8 (fewer instructions, 23 instead of
/// 27 a variant-step, but the 16 SSE2 registers no longer hold a step's temporaries). The
/// numbers do not depend on it.
pub(crate) const fn lanes_for(n: usize) -> usize {
    if cfg!(target_feature = "avx512f") && n <= 4 {
        8
    } else {
        4
    }
}

/// Largest model run in lane groups. Measured on this crate's bench machine (`bench_report`,
/// default target): at 16 states four lanes ran at 0.5–0.6× the speed of single runs (the
/// lane kernel's 16 × 16 × 4 matrix and its temporaries leave the registers; a single run of
/// that size already has 16 independent row sums), so above this size variants run alone,
/// several a task, each on the fixed-size stepper.
const MAX_LANE_N: usize = 4;
const _: () = assert!(MAX_LANE_N == 4, "run_group instantiates the sizes 1..=4");

/// The lane width of a group of `n`-state models (1: they run alone).
pub(crate) fn group_width(n: usize) -> usize {
    if (1..=MAX_LANE_N.min(MAX_FIXED_N)).contains(&n) {
        lanes_for(n)
    } else {
        1
    }
}

/// Runs LTI variants (validated, one grid) into one sink each: variants of equal sizes with
/// 1–[`MAX_LANE_N`] states in lane groups of [`lanes_for`] (each lane the numbers of its single run), the
/// others one by one.
pub(crate) fn run_group<I: Input + ?Sized, K: Sink>(
    models: &[&StateSpace],
    starts: &[Start<'_, I>],
    sinks: &mut [K],
    status: &mut [Result<()>],
) {
    let dims = |m: &StateSpace| (m.n_states(), m.n_inputs(), m.n_outputs());
    let mut i = 0;
    while i < models.len() {
        let (n, grid) = (models[i].n_states(), starts[i].grid);
        let h = if grid.n_steps == 0 { 1.0 } else { grid.dt() };
        let width = group_width(n);
        let same = models[i..]
            .iter()
            .zip(&starts[i..])
            .take(width)
            .take_while(|(m, s)| dims(m) == dims(models[i]) && s.grid == grid)
            .count();
        if same < 2 {
            let st = starts[i];
            status[i] = run(models[i], st.input, st.x0, st.grid, &mut sinks[i]);
            i += 1;
            continue;
        }
        let j = i + same;
        let props: Vec<LtiPropagator> = models[i..j]
            .iter()
            .map(|m| LtiPropagator::compute(m, h))
            .collect();
        let parts: Vec<LaneParts<'_>> = props
            .iter()
            .zip(&models[i..j])
            .zip(&starts[i..j])
            .map(|((p, m), s)| lane_parts(p, m, s.x0))
            .collect();
        let (group, sinks, status) = (&starts[i..j], &mut sinks[i..j], &mut status[i..j]);
        let shared = group.iter().all(|s| std::ptr::eq(s.input, group[0].input));
        macro_rules! group {
            ($N:literal) => {{
                const L: usize = lanes_for($N);
                let inputs = PerLane::<I, L> {
                    inputs: std::array::from_fn(|l| group[l.min(same - 1)].input),
                    shared,
                };
                let mut stepper = Lanes::<$N, L, _>::new(&parts, inputs);
                drive_lanes(&mut stepper, &inputs, grid, &mut LaneSinks(sinks), status);
            }};
        }
        // only the sizes of lane groups are instantiated (compile time)
        match n {
            1 => group!(1),
            2 => group!(2),
            3 => group!(3),
            4 => group!(4),
            _ => unreachable!("lane groups have 1 to {MAX_LANE_N} states"),
        }
        i = j;
    }
}

impl<const N: usize, S: Sampler> LtiStepper for Lanes<N, 1, S> {
    fn state(&mut self) -> &[f64] {
        self.state_of_first()
    }
    fn advance_with(&mut self, u0: &[f64], um: &[f64], u1: &[f64]) {
        Lanes::advance_with(self, u0, um, u1)
    }
    fn output_into(&mut self, u: &[f64], y: &mut [f64]) {
        Lanes::output_into(self, u, y)
    }
}

/// The stepper of models of any size (above the fixed sizes, and static gains): the split
/// form of `sim/lanes.rs` on heap vectors, `x̃⁺ = P x̃ + ((g + q) + x̃)` with `P = M − I`
/// (a matrix–vector product four columns at a time), a fold of `x̃` into `X` every
/// [`FOLD_EVERY`] steps.
struct General {
    /// `M − I`, column-major
    p: DMatrix<f64>,
    n0: DMatrix<f64>,
    n1: DMatrix<f64>,
    n2: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    st: GeneralState,
    saved: GeneralState,
    /// `g` of a held input
    g: Vec<f64>,
    /// `g + q` of the current general step
    gq: Vec<f64>,
    um: Vec<f64>,
    u1: Vec<f64>,
    /// the next small part (scratch)
    next: Vec<f64>,
    x_out: Vec<f64>,
    y_out: Vec<f64>,
}

/// What a replay of [`General`] restores.
#[derive(Clone)]
struct GeneralState {
    xhi: Vec<f64>,
    xlo: Vec<f64>,
    /// `P X`
    q: Vec<f64>,
    /// `g + q` of a held input
    gq: Vec<f64>,
    /// steps done, the step after which the next fold comes, and whether the state is still
    /// exactly at rest since the start (the fold count then has not begun: `sim/lanes.rs`)
    steps: usize,
    fold_at: usize,
    resting: bool,
    /// the input at the start of the step
    u0: Vec<f64>,
}

impl GeneralState {
    fn copy_from(&mut self, o: &GeneralState) {
        self.xhi.copy_from_slice(&o.xhi);
        self.xlo.copy_from_slice(&o.xlo);
        self.q.copy_from_slice(&o.q);
        self.gq.copy_from_slice(&o.gq);
        (self.steps, self.fold_at, self.resting) = (o.steps, o.fold_at, o.resting);
        self.u0.copy_from_slice(&o.u0);
    }
}

impl General {
    fn new(prop: &LtiPropagator, model: &StateSpace, x0: &[f64]) -> Self {
        let (n, m, p) = (model.n_states(), model.n_inputs(), model.n_outputs());
        let st = GeneralState {
            xhi: x0.to_vec(),
            xlo: vec![0.0; n],
            q: vec![0.0; n],
            gq: vec![0.0; n],
            steps: 0,
            fold_at: FOLD_EVERY,
            resting: x0.iter().all(|v| *v == 0.0),
            u0: vec![0.0; m],
        };
        let mut s = General {
            p: prop.mi.clone(),
            n0: prop.n0.clone(),
            n1: prop.n1.clone(),
            n2: prop.n2.clone(),
            c: model.c().clone(),
            d: model.d().clone(),
            saved: st.clone(),
            st,
            g: vec![0.0; n],
            gq: vec![0.0; n],
            um: vec![0.0; m],
            u1: vec![0.0; m],
            next: vec![0.0; n],
            x_out: vec![0.0; n],
            y_out: vec![0.0; p],
        };
        s.fold();
        s
    }

    /// `X, x̃ ← two_sum(X, x̃)`, `q = P X`, `g + q`.
    fn fold(&mut self) {
        let st = &mut self.st;
        for (hi, lo) in st.xhi.iter_mut().zip(st.xlo.iter_mut()) {
            (*hi, *lo) = two_sum(*hi, *lo);
        }
        matvec(&mut st.q, self.p.as_slice(), &st.xhi);
        for ((gq, g), q) in st.gq.iter_mut().zip(&self.g).zip(&st.q) {
            *gq = g + q;
        }
    }

    /// `g = Σ_j ((N0_j u0_j + N1_j um_j) + N2_j u1_j)` into `g`.
    fn input_term(&self, u0: &[f64], um: &[f64], u1: &[f64], g: &mut [f64]) {
        let n = g.len();
        for (j, ((a, b), c)) in u0.iter().zip(um).zip(u1).enumerate() {
            let cols = (
                &self.n0.as_slice()[j * n..(j + 1) * n],
                &self.n1.as_slice()[j * n..(j + 1) * n],
                &self.n2.as_slice()[j * n..(j + 1) * n],
            );
            for (i, gi) in g.iter_mut().enumerate() {
                let t = (cols.0[i] * a + cols.1[i] * b) + cols.2[i] * c;
                *gi = if j == 0 { t } else { *gi + t };
            }
        }
        if u0.is_empty() {
            g.fill(0.0);
        }
    }

    /// `x̃ ← P x̃ + (gq + x̃)` (`gq` the held one, or `self.gq` of this step), then a fold on
    /// schedule.
    #[inline(always)]
    fn kernel(&mut self, held: bool) {
        let st = &mut self.st;
        matvec(&mut self.next, self.p.as_slice(), &st.xlo);
        let gq = if held { &st.gq } else { &self.gq };
        for ((v, g), lo) in self.next.iter_mut().zip(gq).zip(&st.xlo) {
            *v += g + lo;
        }
        std::mem::swap(&mut st.xlo, &mut self.next);
        st.steps += 1;
        if st.resting {
            if st.xlo.iter().all(|v| *v == 0.0) {
                st.fold_at = st.steps + FOLD_EVERY;
            } else {
                st.resting = false;
            }
        }
        if st.steps == st.fold_at {
            st.fold_at += FOLD_EVERY;
            self.fold();
        }
    }

    /// A general step with the samples `st.u0`, `um`, `u1`; then `u0 ← u1`.
    #[inline(always)]
    fn general_step(&mut self) {
        let mut g = std::mem::take(&mut self.gq);
        self.input_term(&self.st.u0, &self.um, &self.u1, &mut g);
        for (gi, q) in g.iter_mut().zip(&self.st.q) {
            *gi += q;
        }
        self.gq = g;
        self.kernel(false);
        std::mem::swap(&mut self.st.u0, &mut self.u1);
    }

    fn materialize(&mut self) {
        for ((x, hi), lo) in self.x_out.iter_mut().zip(&self.st.xhi).zip(&self.st.xlo) {
            *x = hi + lo;
        }
    }

    /// `y = C x + D u` (state in `x_out`) into `y_out`.
    fn outputs(&mut self, u: &[f64]) {
        let (p, n) = (self.y_out.len(), self.x_out.len());
        for r in 0..p {
            let mut acc = if n == 0 {
                0.0
            } else {
                self.c[(r, 0)] * self.x_out[0]
            };
            for j in 1..n {
                acc += self.c[(r, j)] * self.x_out[j];
            }
            for (k, uk) in u.iter().enumerate() {
                acc += self.d[(r, k)] * uk;
            }
            self.y_out[r] = acc;
        }
    }
}

impl Stepper for General {
    const ABSORBING: bool = true;
    const HOLDS: bool = true;

    #[inline(always)]
    fn begin<I: Input + ?Sized>(&mut self, input: &I, t0: f64) {
        input.eval(t0, &mut self.st.u0);
    }
    #[inline(always)]
    fn advance<I: Input + ?Sized>(&mut self, input: &I, _t: f64, tm: f64, t1: f64, _dt: f64) {
        input.eval(tm, &mut self.um);
        input.eval(t1, &mut self.u1);
        self.general_step();
    }
    fn hold(&mut self) {
        let mut g = std::mem::take(&mut self.g);
        let u0 = &self.st.u0;
        self.input_term(u0, u0, u0, &mut g);
        for ((gq, gi), q) in self.st.gq.iter_mut().zip(&g).zip(&self.st.q) {
            *gq = gi + q;
        }
        self.g = g;
    }
    #[inline(always)]
    fn advance_held<I: Input + ?Sized>(&mut self, _: &I, _: f64, _: f64, _: f64, _: f64) {
        self.kernel(true);
    }
    fn save(&mut self) {
        self.saved.copy_from(&self.st);
    }
    fn restore(&mut self) {
        self.st.copy_from(&self.saved);
    }
    fn first_non_finite(&self) -> Option<usize> {
        (0..self.st.xhi.len()).find(|&i| !(self.st.xhi[i] + self.st.xlo[i]).is_finite())
    }
    #[inline(always)]
    fn record<S: Sink>(&mut self, sink: &mut S, t: f64) {
        self.materialize();
        let u0 = std::mem::take(&mut self.st.u0);
        self.outputs(&u0);
        self.st.u0 = u0;
        sink.record(t, &self.x_out, &self.y_out);
    }
}

impl LtiStepper for General {
    fn state(&mut self) -> &[f64] {
        self.materialize();
        &self.x_out
    }
    fn advance_with(&mut self, u0: &[f64], um: &[f64], u1: &[f64]) {
        self.st.u0.copy_from_slice(u0);
        self.um.copy_from_slice(um);
        self.u1.copy_from_slice(u1);
        self.general_step();
    }
    fn output_into(&mut self, u: &[f64], y: &mut [f64]) {
        self.materialize();
        self.outputs(u);
        y.copy_from_slice(&self.y_out);
    }
}

/// `out = A z` for a column-major `A` (`out.len()` rows, `z.len()` columns), four columns at a
/// time so `out` is read and written once per four columns; the inner loops vectorise.
#[inline]
fn matvec(out: &mut [f64], a: &[f64], z: &[f64]) {
    let n = out.len();
    out.fill(0.0);
    if n == 0 {
        return;
    }
    let mut cols = a.chunks_exact(4 * n);
    let mut zs = z.chunks_exact(4);
    for (c, w) in (&mut cols).zip(&mut zs) {
        let (c0, rest) = c.split_at(n);
        let (c1, rest) = rest.split_at(n);
        let (c2, c3) = rest.split_at(n);
        let (w0, w1, w2, w3) = (w[0], w[1], w[2], w[3]);
        for i in 0..n {
            out[i] += w0 * c0[i] + w1 * c1[i] + w2 * c2[i] + w3 * c3[i];
        }
    }
    for (c, w) in cols.remainder().chunks_exact(n).zip(zs.remainder()) {
        for (o, ci) in out.iter_mut().zip(c) {
            *o += w * ci;
        }
    }
}
