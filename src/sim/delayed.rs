//! Exact simulation of the delay model ([`DelayedSystem`](crate::delay::DelayedSystem)): the
//! delay-differential equation
//!
//! ```text
//! dx/dt = A x + B1 u + B2 w,   y = C1 x + D11 u + D12 w,   z = C2 x + D21 u + D22 w,
//! w_i(t) = z_i(t − τ_i)   (all τ_i > 0; zero delays are closed into the core before)
//! ```
//!
//! by the method of steps on the crate's one RK4 stage kernel and its one time-loop driver.
//!
//! **Grid.** The integration runs on an inner grid of step `dt' ≤ min τ_i`, so every delayed
//! read falls in the stored past. If the run's step `dt` (or `dt / r` for a small integer `r`)
//! makes every delay a whole number of steps (within 1e-9 steps), that grid is
//! used and every read is at a node or a mid-step point the integration itself visited: the
//! delayed signal is the undelayed one shifted, to the bit, and the breaking points of the
//! solution (a jump at 0 repeated at τ, 2τ, …) fall on nodes. Otherwise the inner grid is
//! aligned with the delays — `dt' = τ_min / j` for the least `j ≥ τ_min / dt` (up to 64 times
//! that) that makes every delay a whole number of steps, else with the shortest delay alone,
//! the others then read by interpolation (their breaking points fall inside steps, which costs
//! accuracy there: `O(h³)` locally) — and the run's samples are interpolated from the inner
//! grid (cubic Hermite, `O(h⁴)`).
//!
//! **Reads.** The past state between nodes is the cubic Hermite interpolant through the node
//! values and the state derivatives at both ends of the step (error `O(h⁴)`, RK4's order); the
//! input is evaluated at the delayed time itself; past values of `w` (needed when `D22 ≠ 0`)
//! are stored at the nodes and mid-step points and interpolated by the parabola through the
//! three of a step. Before `t = 0`: `x = x0`, `u = 0`, `w = 0`.
//!
//! **Memory.** The history of the whole run is kept (n + 4q values a node, 2n derivatives and q
//! mid-step values a step), checked against
//! [`MAX_STORED_VALUES`](crate::limits::MAX_STORED_VALUES) and allocated before the loop.

use super::driver::{Stepper, drive};
use super::grid::Grid;
use super::input::Input;
use super::lti::{self, LtiStepper, WithStepper};
use super::plumbing::Sink;
use crate::error::{Error, Result};
use crate::limits::try_vec;
use crate::linalg::tolerance::DELAY_STEP_ROUNDING;
use crate::ss::StateSpace;

/// What the history's allocations are called in an error.
const HISTORY: &str = "history of the delayed run";

/// Largest integer refinement `r` of the run's step tried to make every delay a whole number
/// of steps.
const MAX_REFINEMENT: usize = 64;

/// Largest number of inner steps of a delayed run (the history is kept whole):
/// [`crate::limits::MAX_INNER_STEPS`].
const MAX_INNER_STEPS: f64 = crate::limits::MAX_INNER_STEPS as f64;

/// How a delay maps onto the inner grid.
#[derive(Debug, Clone, Copy)]
enum Shift {
    /// a whole number of steps (reads land on nodes and mid-step points)
    Steps(usize),
    /// any other delay (reads interpolated)
    Time(f64),
}

/// A position on the inner grid: before the run, at node `j`, or inside step `j` at
/// `θ ∈ (0, 1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pos {
    Before,
    Node(usize),
    Inside(usize, f64),
}

/// `n` rows of `m` values, row-major.
struct Rows {
    v: Vec<f64>,
    cols: usize,
}

impl Rows {
    fn of(m: &nalgebra::DMatrixView<'_, f64>) -> Rows {
        let (r, c) = m.shape();
        let mut v = Vec::with_capacity(r * c);
        for i in 0..r {
            for j in 0..c {
                v.push(m[(i, j)]);
            }
        }
        Rows { v, cols: c }
    }
    #[inline(always)]
    fn row(&self, i: usize) -> &[f64] {
        &self.v[i * self.cols..(i + 1) * self.cols]
    }
    /// `out = self · v`
    #[inline(always)]
    fn apply(&self, v: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = dot(self.row(i), v);
        }
    }
    /// `out += self · v`
    #[inline(always)]
    fn apply_add(&self, v: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o += dot(self.row(i), v);
        }
    }
}

#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Cubic Hermite on one step: values `y0, y1`, derivatives `d0, d1` (per unit time), step
/// `dt`, position `theta` in [0, 1].
#[inline(always)]
fn hermite(y0: f64, y1: f64, d0: f64, d1: f64, dt: f64, theta: f64) -> f64 {
    let t2 = theta * theta;
    let om = 1.0 - theta;
    let h00 = (1.0 + 2.0 * theta) * om * om;
    let h10 = theta * om * om;
    let h01 = t2 * (3.0 - 2.0 * theta);
    let h11 = t2 * (theta - 1.0);
    h00 * y0 + h01 * y1 + dt * (h10 * d0 + h11 * d1)
}

/// The parabola through `(0, a)`, `(1/2, b)`, `(1, c)` at `theta`.
#[inline(always)]
fn parabola(a: f64, b: f64, c: f64, theta: f64) -> f64 {
    // Lagrange basis on 0, 1/2, 1
    let l0 = 2.0 * (theta - 0.5) * (theta - 1.0);
    let l1 = -4.0 * theta * (theta - 1.0);
    let l2 = 2.0 * theta * (theta - 0.5);
    l0 * a + l1 * b + l2 * c
}

/// The inner grid of a run and how each delay maps onto it; `refine = Some(r)` when the inner
/// grid is the run's grid refined `r` times (run sample k = inner node k·r).
fn inner_grid(grid: &Grid, delays: &[f64]) -> Result<(Grid, Option<usize>, Vec<Shift>)> {
    let dt = grid.dt();
    let tau_min = delays.iter().cloned().fold(f64::INFINITY, f64::min);
    let whole = |d: f64, step: f64| -> Option<usize> {
        let s = d / step;
        let j = s.round();
        ((s - j).abs() <= DELAY_STEP_ROUNDING * j.max(1.0) && (1.0..1e15).contains(&j))
            .then_some(j as usize)
    };
    let r_min = (dt / tau_min).ceil().max(1.0);
    let r_min = match whole(dt, tau_min) {
        Some(j) if (j as f64) < r_min => j as f64,
        _ => r_min,
    };
    let span = grid.t_end - grid.t0;
    let too_many = |steps: f64, what: &str| Error::InvalidParameter {
        name: "shortest delay".into(),
        value: tau_min,
        reason: format!(
            "too short for a run of {span:e} s ({what}): the inner grid would need {steps:e} \
             steps (at most {MAX_INNER_STEPS:e})"
        ),
    };
    if r_min <= MAX_REFINEMENT as f64 {
        for r in (r_min as usize)..=MAX_REFINEMENT {
            let step = dt / r as f64;
            let shifts: Option<Vec<Shift>> = delays
                .iter()
                .map(|&d| whole(d, step).map(Shift::Steps))
                .collect();
            if let Some(shifts) = shifts {
                let steps = grid.n_steps as f64 * r as f64;
                if steps > MAX_INNER_STEPS {
                    return Err(too_many(steps, "delays a whole number of steps"));
                }
                let inner = Grid {
                    t0: grid.t0,
                    t_end: grid.t_end,
                    n_steps: grid.n_steps * r,
                };
                return Ok((inner, Some(r), shifts));
            }
        }
    }
    // a grid aligned with every delay (commensurate delays), else with the shortest one; at
    // most as coarse as the run's
    let j_min = (tau_min / dt).ceil().max(1.0);
    let mut step = tau_min / j_min;
    if j_min <= MAX_INNER_STEPS {
        let j_max = (j_min * MAX_REFINEMENT as f64).min(MAX_INNER_STEPS);
        let mut j = j_min;
        while j <= j_max {
            let g = tau_min / j;
            if delays.iter().all(|&d| whole(d, g).is_some()) {
                step = g;
                break;
            }
            j += 1.0;
        }
    }
    let steps = (span / step).ceil().max(1.0);
    if steps > MAX_INNER_STEPS {
        return Err(too_many(steps, "grid aligned with the delays"));
    }
    let n = steps as usize;
    let inner = Grid {
        t0: grid.t0,
        t_end: grid.t0 + n as f64 * step,
        n_steps: n,
    };
    let shifts = delays
        .iter()
        .map(|&d| match whole(d, step) {
            Some(j) => Shift::Steps(j),
            None => Shift::Time(d),
        })
        .collect();
    Ok((inner, None, shifts))
}

/// Runs the delay model `(core, m, p, delays)` — core from `[u; w]` to `[y; z]`, `m` external
/// inputs, `p` external outputs, delays all positive — on `grid` (validated: dimensions fit,
/// x0 finite).
pub(crate) fn run<I: Input + ?Sized, S: Sink>(
    (core, m, p, delays): (&StateSpace, usize, usize, &[f64]),
    input: &I,
    x0: &[f64],
    grid: &Grid,
    sink: &mut S,
) -> Result<()> {
    let q = delays.len();
    if q == 0 {
        // no delays: the core from u to y on the LTI fast path
        let g = core
            .select_inputs(&(0..m).collect::<Vec<_>>())?
            .select_outputs(&(0..p).collect::<Vec<_>>())?;
        if grid.n_steps > 0 {
            super::stability::check_step(grid.dt(), g.a())?;
        }
        return lti::run(&g, input, x0, grid, sink);
    }
    let (inner, refine, shifts) = if grid.n_steps == 0 {
        (*grid, Some(1), vec![Shift::Time(f64::INFINITY); q])
    } else {
        inner_grid(grid, delays)?
    };
    let h = if inner.n_steps == 0 { 1.0 } else { inner.dt() };
    if inner.n_steps > 0 {
        // RK4's stability at the step taken: the delayed signals are inputs of the core
        super::stability::check_step(h, core.a())?;
    }
    // the history the method of steps keeps: states, their derivatives at both ends of every
    // step, the delay channels' values at nodes, ends and mid-steps
    let (n, nodes) = (core.n_states(), inner.n_steps as f64 + 1.0);
    crate::limits::check_storage(
        format_args!(
            "history of the delayed run ({} inner steps of {n} states and {q} delays)",
            inner.n_steps
        ),
        (3 * n + 5 * q) as f64 * nodes,
    )?;
    let job = Job {
        core,
        m,
        p,
        shifts,
        input,
        x0,
        user: grid,
        inner,
        refine,
        sink,
    };
    lti::with_stepper(core, h, x0, job)
}

/// The run, waiting for the core's stepper.
struct Job<'a, I: ?Sized, S> {
    core: &'a StateSpace,
    m: usize,
    p: usize,
    shifts: Vec<Shift>,
    input: &'a I,
    x0: &'a [f64],
    user: &'a Grid,
    inner: Grid,
    refine: Option<usize>,
    sink: &'a mut S,
}

impl<I: Input + ?Sized, S: Sink> WithStepper for Job<'_, I, S> {
    type Out = Result<()>;
    fn with<K: LtiStepper>(self, core_stepper: K) -> Result<()> {
        let Job {
            core,
            m,
            p,
            shifts,
            input,
            x0,
            user,
            inner,
            refine,
            sink,
        } = self;
        let (n, q) = (core.n_states(), shifts.len());
        let ns = inner.n_steps;
        let (a, b, c, d) = (core.a(), core.b(), core.c(), core.d());
        let ua = [vec![0.0; m + q], vec![0.0; m + q], vec![0.0; m + q]];
        let mut st = Delayed {
            a: Rows::of(&a.columns(0, n)),
            b: Rows::of(&b.columns(0, m + q)),
            c1: Rows::of(&c.view((0, 0), (p, n))),
            d11: Rows::of(&d.view((0, 0), (p, m))),
            d12: Rows::of(&d.view((0, m), (p, q))),
            c2: Rows::of(&c.view((p, 0), (q, n))),
            d21: Rows::of(&d.view((p, 0), (q, m))),
            d22: Rows::of(&d.view((p, m), (q, q))),
            d22_zero: d.view((p, m), (q, q)).iter().all(|v| *v == 0.0),
            n,
            m,
            p,
            q,
            shifts,
            input,
            inner,
            dt: inner.dt(),
            x0: x0.to_vec(),
            core: core_stepper,
            ua,
            us: [vec![0.0; m], vec![0.0; m], vec![0.0; m]],
            xs: try_vec(HISTORY, n * (ns + 1), 0.0)?,
            dx0: try_vec(HISTORY, n * ns.max(1), 0.0)?,
            dx1: try_vec(HISTORY, n * ns.max(1), 0.0)?,
            zn: try_vec(HISTORY, q * (ns + 1), 0.0)?,
            ze: try_vec(HISTORY, q * (ns + 1), 0.0)?,
            wn: try_vec(HISTORY, q * (ns + 1), 0.0)?,
            we: try_vec(HISTORY, q * (ns + 1), 0.0)?,
            wm: try_vec(HISTORY, q * ns.max(1), 0.0)?,
            wstage: [vec![0.0; q], vec![0.0; q], vec![0.0; q]],
            yz: vec![0.0; p + q],
            xh: vec![0.0; n],
            uh: vec![0.0; m],
            wh: vec![0.0; q],
            y: vec![0.0; p],
            k: 0,
            user: *user,
            refine,
            every: sink.every().max(1),
            next_user: 0,
        };
        st.xs[..n].copy_from_slice(x0);
        let user_dt = user.dt();
        let t0 = user.t0;
        match drive(&mut st, input, &inner, &mut EveryStep(sink)) {
            Err(Error::Diverged { time, state, .. }) => Err(Error::Diverged {
                time,
                step: if user_dt > 0.0 {
                    ((time - t0) / user_dt).ceil() as usize
                } else {
                    0
                },
                state,
            }),
            other => other,
        }
    }
}

/// Passes every inner step to the stepper's recording, which emits the run's own samples.
struct EveryStep<'a, S>(&'a mut S);

impl<S: Sink> Sink for EveryStep<'_, S> {
    fn every(&self) -> usize {
        1
    }
    #[inline(always)]
    fn record(&mut self, t: f64, x: &[f64], y: &[f64]) {
        self.0.record(t, x, y)
    }
}

/// The method-of-steps stepper: the core's LTI stepper fed with `[u; w]`, `w` read from the
/// history.
struct Delayed<'a, I: ?Sized, K: LtiStepper> {
    a: Rows,
    /// `[B1 B2]`
    b: Rows,
    c1: Rows,
    d11: Rows,
    d12: Rows,
    c2: Rows,
    d21: Rows,
    d22: Rows,
    d22_zero: bool,
    n: usize,
    m: usize,
    p: usize,
    q: usize,
    shifts: Vec<Shift>,
    input: &'a I,
    inner: Grid,
    dt: f64,
    x0: Vec<f64>,
    core: K,
    /// `[u; w]` at the three stage positions of the current step
    ua: [Vec<f64>; 3],
    /// `u` at the three stage positions of the current step (after a step: at its end)
    us: [Vec<f64>; 3],
    /// states at the nodes, node-major
    xs: Vec<f64>,
    /// state derivatives at the start and the end of each step, step-major
    dx0: Vec<f64>,
    dx1: Vec<f64>,
    /// z and w at the nodes as the next step starts from them (`zn`, `wn`) and as the step
    /// before ended on them (`ze`, `we`; at node 0 the values before the run), w at the
    /// mid-step points
    zn: Vec<f64>,
    ze: Vec<f64>,
    wn: Vec<f64>,
    we: Vec<f64>,
    wm: Vec<f64>,
    /// w at the three stage positions of the current step
    wstage: [Vec<f64>; 3],
    /// `[y; z]` of the core
    yz: Vec<f64>,
    xh: Vec<f64>,
    uh: Vec<f64>,
    wh: Vec<f64>,
    y: Vec<f64>,
    /// steps done
    k: usize,
    user: Grid,
    refine: Option<usize>,
    every: usize,
    next_user: usize,
}

impl<I: Input + ?Sized, K: LtiStepper> Delayed<'_, I, K> {
    /// `pos − delay` for a delay of `shift`.
    fn back(&self, pos: Pos, shift: Shift) -> Pos {
        match shift {
            Shift::Steps(j) => match pos {
                Pos::Before => Pos::Before,
                Pos::Node(i) if i >= j => Pos::Node(i - j),
                Pos::Inside(i, th) if i >= j => Pos::Inside(i - j, th),
                _ => Pos::Before,
            },
            Shift::Time(d) => {
                let t = match pos {
                    Pos::Before => return Pos::Before,
                    Pos::Node(i) => self.inner.time(i),
                    Pos::Inside(i, th) => self.inner.time(i) + th * self.dt,
                };
                self.locate(t - d)
            }
        }
    }

    /// The position of time `t` on the inner grid.
    fn locate(&self, t: f64) -> Pos {
        let s = (t - self.inner.t0) / self.dt;
        if s.is_nan() || s < 0.0 {
            return Pos::Before;
        }
        let i = s.floor();
        let th = s - i;
        let i = i as usize;
        if th <= DELAY_STEP_ROUNDING {
            Pos::Node(i)
        } else if th >= 1.0 - DELAY_STEP_ROUNDING {
            Pos::Node(i + 1)
        } else {
            Pos::Inside(i, th)
        }
    }

    /// The state at a past `pos` into `xh`.
    fn x_at(&mut self, pos: Pos) {
        let n = self.n;
        match pos {
            Pos::Before => self.xh.copy_from_slice(&self.x0),
            Pos::Node(i) => self.xh.copy_from_slice(&self.xs[i * n..(i + 1) * n]),
            Pos::Inside(i, th) => {
                for j in 0..n {
                    self.xh[j] = hermite(
                        self.xs[i * n + j],
                        self.xs[(i + 1) * n + j],
                        self.dx0[i * n + j],
                        self.dx1[i * n + j],
                        self.dt,
                        th,
                    );
                }
            }
        }
    }

    /// The input at `pos` into `uh` (0 before the run), sampled as the driver samples it.
    fn u_at(&mut self, pos: Pos) {
        match pos {
            Pos::Before => self.uh.fill(0.0),
            Pos::Node(i) => self.input.eval(self.inner.time(i), &mut self.uh),
            Pos::Inside(i, th) => {
                let t = self.inner.time(i) + th * self.dt;
                self.input.eval(t, &mut self.uh)
            }
        }
    }

    /// The stored w at a past `pos` into `wh`.
    fn w_at(&mut self, pos: Pos) {
        let q = self.q;
        match pos {
            Pos::Before => self.wh.fill(0.0),
            Pos::Node(i) => self.wh.copy_from_slice(&self.wn[i * q..(i + 1) * q]),
            Pos::Inside(i, th) => {
                for l in 0..q {
                    let (a, b, c) = (
                        self.wn[i * q + l],
                        self.wm[i * q + l],
                        self.we[(i + 1) * q + l],
                    );
                    self.wh[l] = if th == 0.5 { b } else { parabola(a, b, c, th) };
                }
            }
        }
    }

    /// `z_l` at a past position: the stored node value (as the next step started from it, or
    /// as the step before ended on it), else `C2 x + D21 u + D22 w` there.
    fn z_at(&mut self, l: usize, pos: Pos, end_of_step: bool) -> f64 {
        match pos {
            Pos::Before => dot(self.c2.row(l), &self.x0),
            Pos::Node(i) if end_of_step => self.ze[i * self.q + l],
            Pos::Node(i) => self.zn[i * self.q + l],
            Pos::Inside(..) => {
                self.x_at(pos);
                self.u_at(pos);
                let mut z = dot(self.c2.row(l), &self.xh) + dot(self.d21.row(l), &self.uh);
                if !self.d22_zero {
                    self.w_at(pos);
                    z += dot(self.d22.row(l), &self.wh);
                }
                z
            }
        }
    }

    /// `w` at the stage position `pos` of the current step, into `wstage[slot]`. A read that
    /// lands on a node is the value the integration took there: for the end of a step
    /// (`end_of_step`), the value as the step before it ended on it — at node 0, the value
    /// before the run — so a delay of whole steps sees a jump of the input at t = 0 one delay
    /// later exactly as the undelayed run sees it at 0, through any chain of delays.
    fn w_at_stage(&mut self, pos: Pos, slot: usize, end_of_step: bool) {
        for l in 0..self.q {
            let back = self.back(pos, self.shifts[l]);
            let z = self.z_at(l, back, end_of_step);
            self.wstage[slot][l] = z;
        }
    }

    /// `ua[slot] = [us[slot]; wstage[slot]]`.
    fn fill(&mut self, slot: usize) {
        let m = self.m;
        let buf = &mut self.ua[slot];
        buf[..m].copy_from_slice(&self.us[slot]);
        buf[m..].copy_from_slice(&self.wstage[slot]);
    }

    /// `[y; z]` at the current state with `ua[slot]`; stores z as node `node`'s.
    fn node_outputs(&mut self, node: usize, slot: usize) {
        self.core.output_into(&self.ua[slot], &mut self.yz);
        let (p, q) = (self.p, self.q);
        self.zn[node * q..(node + 1) * q].copy_from_slice(&self.yz[p..]);
    }

    /// Emits the run's samples up to inner node `k` (the last step done); `u` is the input at
    /// that node and `ua_slot` holds `[u; w]` there.
    fn emit<S: Sink>(&mut self, sink: &mut S, ua_slot: usize) {
        let n_user = self.user.n_steps;
        while self.next_user <= n_user {
            let ku = self.next_user;
            let kept = ku.is_multiple_of(self.every) || ku == n_user;
            match self.refine {
                Some(r) => {
                    let node = ku * r;
                    if node > self.k {
                        return;
                    }
                    if kept {
                        // a node: the core's own outputs, as an undelayed run records them
                        self.core.output_into(&self.ua[ua_slot], &mut self.yz);
                        let x = self.core.state();
                        sink.record(self.user.time(ku), x, &self.yz[..self.p]);
                    }
                }
                None => {
                    let t_user = self.user.time(ku);
                    let pos = self.locate(t_user);
                    let done = match pos {
                        Pos::Before => true,
                        Pos::Node(i) => i <= self.k,
                        Pos::Inside(i, _) => i < self.k,
                    };
                    if !done {
                        return;
                    }
                    if kept {
                        self.x_at(pos);
                        self.input.eval(t_user, &mut self.uh);
                        self.w_at(pos);
                        self.c1.apply(&self.xh, &mut self.y);
                        self.d11.apply_add(&self.uh, &mut self.y);
                        self.d12.apply_add(&self.wh, &mut self.y);
                        sink.record(t_user, &self.xh, &self.y);
                    }
                }
            }
            self.next_user += 1;
        }
    }
}

impl<I: Input + ?Sized, K: LtiStepper> Stepper for Delayed<'_, I, K> {
    fn begin<J: Input + ?Sized>(&mut self, input: &J, t0: f64) {
        // w and z at node 0 (w reads before the run: z = C2 x0)
        let q = self.q;
        input.eval(t0, &mut self.us[0]);
        self.w_at_stage(Pos::Node(0), 0, false);
        self.wn[..q].copy_from_slice(&self.wstage[0]);
        for l in 0..q {
            self.ze[l] = dot(self.c2.row(l), &self.x0);
        }
        self.fill(0);
        self.node_outputs(0, 0);
    }
    fn advance<J: Input + ?Sized>(&mut self, input: &J, _t: f64, tm: f64, t1: f64, _dt: f64) {
        let (n, q, k) = (self.n, self.q, self.k);
        input.eval(tm, &mut self.us[1]);
        input.eval(t1, &mut self.us[2]);
        // w at the three stage positions — reads of the past only (every delay >= dt): at the
        // start node (stored when the previous step ended), mid-step, and at the end node as
        // the end of this step sees it
        self.wstage[0].copy_from_slice(&self.wn[k * q..(k + 1) * q]);
        self.w_at_stage(Pos::Inside(k, 0.5), 1, false);
        self.wm[k * q..(k + 1) * q].copy_from_slice(&self.wstage[1]);
        self.w_at_stage(Pos::Node(k + 1), 2, true);
        self.fill(0);
        self.fill(1);
        self.fill(2);
        // the derivative at the start of the step, for the Hermite interpolant
        let start = &mut self.dx0[k * n..(k + 1) * n];
        self.a.apply(&self.xs[k * n..(k + 1) * n], start);
        self.b.apply_add(&self.ua[0], start);
        // one RK4 step of the core with inputs [u; w]: the LTI fast path
        let [ua0, uam, ua1] = &self.ua;
        self.core.advance_with(ua0, uam, ua1);
        let x = self.core.state();
        self.xs[(k + 1) * n..(k + 2) * n].copy_from_slice(x);
        let end = &mut self.dx1[k * n..(k + 1) * n];
        self.a.apply(x, end);
        self.b.apply_add(&self.ua[2], end);
        self.k = k + 1;
        // the new node as this step ended on it ...
        self.we[(k + 1) * q..(k + 2) * q].copy_from_slice(&self.wstage[2]);
        self.core.output_into(&self.ua[2], &mut self.yz);
        self.ze[(k + 1) * q..(k + 2) * q].copy_from_slice(&self.yz[self.p..]);
        // ... and as the next step starts from it
        self.w_at_stage(Pos::Node(k + 1), 2, false);
        self.wn[(k + 1) * q..(k + 2) * q].copy_from_slice(&self.wstage[2]);
        self.fill(2);
        self.node_outputs(k + 1, 2);
        let [u0, _, u1] = &mut self.us;
        u0.copy_from_slice(u1);
    }
    fn first_non_finite(&self) -> Option<usize> {
        self.core.first_non_finite()
    }
    fn record<S: Sink>(&mut self, sink: &mut S, _t: f64) {
        // after a step ua[2] holds [u; w] at the new node; before the first, ua[0] at node 0
        let slot = if self.k == 0 { 0 } else { 2 };
        self.emit(sink, slot);
    }
}
