//! The fixed-size LTI stepper: `L` variants of one size (`N` states, known at compile time)
//! stepped in lockstep, structure of arrays (`[state][lane]`), so each operation of a step
//! is one operation over the lanes and the compiler vectorises it. A single run is the same
//! stepper with one lane, so a variant in a lane group gives the numbers of its single run,
//! bit for bit: every lane does the same operations in the same order.
//!
//! # The step
//! Every lane takes the RK4 step in split form `x = X + x̃` (module [`split`](super::split):
//! the state, the kernel, the quick finiteness test, the folds), the same operations in the
//! same order in every lane.
//!
//! A held input (the driver says so) computes `g` once with `u(t) = u(t + h/2) = u(t + h)`:
//! the numbers of the general step with equal samples, one input term a step.

use nalgebra::DMatrix;

use super::driver::{Schedule, Stepper, fail_now, times};
use super::grid::{Grid, index_f64};
use super::input::Input;
use super::outputs::{Outputs, lane_state, row_times};
use super::plumbing::{Sink, Storage};
use super::sampler::Sampler;
use super::split::{
    Cols, FOLD_EVERY, State, add, after_step, after_step_local, any_bad, fold, kernel, scale,
};
use crate::error::Result;

/// Largest model whose single runs write their samples straight into a response's storage
/// (`Lanes::store_run`). Measured (`bench_report`, default target, reused response):
/// 5, 8 and 16 states ran at 10.6, 19.0 and 62 ns a step through the sink and at 12.4, 23.4
/// and 102 straight into the storage (the state, its copies and the rows' addresses no
/// longer fit in the registers); the dc motor (3 states) at 9.2 instead of 10–11 ns
/// (73.7 instead of 98.7 instructions a step, callgrind).
const MAX_STORE_N: usize = 4;

/// Largest model whose matrix `P` a stepping loop that hands its samples to a sink copies
/// into a local first (`Lanes::held_each`; measured there).
const MAX_COPY_N: usize = 8;

/// Largest number of states run by the fixed-size stepper.
pub(crate) const MAX_FIXED_N: usize = 16;

/// The matrices of one lane: `M − I`, `N0`, `N1`, `N2` of its propagator, `C`, `D` of its
/// model, and its initial state.
pub(crate) struct LaneParts<'a> {
    pub mi: &'a DMatrix<f64>,
    pub n0: &'a DMatrix<f64>,
    pub n1: &'a DMatrix<f64>,
    pub n2: &'a DMatrix<f64>,
    pub c: &'a DMatrix<f64>,
    pub d: &'a DMatrix<f64>,
    pub x0: &'a [f64],
}

/// The fixed-size stepper of `L` lanes of `N` states (module docs, and the split form of
/// [`split`](super::split)). Inputs and outputs are
/// any number (their terms are off the critical path of a step).
pub(crate) struct Lanes<const N: usize, const L: usize, S> {
    /// `P = M − I`, `[column j][row i][lane]`
    p: [[[f64; L]; N]; N],
    /// columns of `N0`, `N1`, `N2`, one per input: `[input j][row i][lane]`
    n0: Vec<[[f64; L]; N]>,
    n1: Vec<[[f64; L]; N]>,
    n2: Vec<[[f64; L]; N]>,
    /// rows of `C`, one per output: `[output r][state j][lane]`
    c: Vec<[[f64; L]; N]>,
    /// `D`, `[output r · m + input j][lane]`
    d: Vec<[f64; L]>,
    m: usize,
    /// `g` of a held input, and its `D u`
    g: [[f64; L]; N],
    du: Vec<[f64; L]>,
    st: State<N, L>,
    saved: State<N, L>,
    /// the input samples at the start, middle and end of a step, `[input j][lane]`
    u0: Vec<[f64; L]>,
    um: Vec<[f64; L]>,
    u1: Vec<[f64; L]>,
    saved_u0: Vec<[f64; L]>,
    /// one lane's input samples, state and outputs (scratch)
    ubuf: Vec<f64>,
    x_out: [f64; N],
    y_out: Vec<f64>,
    /// lanes still recorded (real lanes that did not fail)
    live: [bool; L],
    sampler: S,
}

impl<const N: usize, const L: usize, S: Sampler> Lanes<N, L, S> {
    /// The stepper of `parts.len()` lanes (at most `L`; lanes past them repeat the first and
    /// are not recorded). Sizes are the caller's guarantee: `N` states, equal inputs and
    /// outputs in every lane.
    pub(crate) fn new(parts: &[LaneParts<'_>], sampler: S) -> Self {
        let first = &parts[0];
        let (m, p) = (first.n0.ncols(), first.c.nrows());
        let lane = |l: usize| &parts[l.min(parts.len() - 1)];
        let mut st = State {
            xhi: std::array::from_fn(|i| std::array::from_fn(|l| lane(l).x0[i])),
            xlo: [[0.0; L]; N],
            q: [[0.0; L]; N],
            gq: [[0.0; L]; N],
            steps: 0,
            fold_at: [FOLD_EVERY; L],
            next_fold: FOLD_EVERY,
            resting: std::array::from_fn(|l| lane(l).x0.iter().all(|v| *v == 0.0)),
            any_resting: false,
        };
        st.any_resting = st.resting.iter().any(|r| *r);
        let pm: [[[f64; L]; N]; N] = std::array::from_fn(|j| {
            std::array::from_fn(|i| std::array::from_fn(|l| lane(l).mi[(i, j)]))
        });
        let cols = |which: usize| -> Vec<[[f64; L]; N]> {
            let mat = |l: usize| match which {
                0 => lane(l).n0,
                1 => lane(l).n1,
                _ => lane(l).n2,
            };
            (0..m)
                .map(|j| std::array::from_fn(|i| std::array::from_fn(|l| mat(l)[(i, j)])))
                .collect()
        };
        let g = [[0.0; L]; N];
        fold(&pm, &g, &mut st, [true; L]);
        Lanes {
            p: pm,
            n0: cols(0),
            n1: cols(1),
            n2: cols(2),
            c: (0..p)
                .map(|r| std::array::from_fn(|j| std::array::from_fn(|l| lane(l).c[(r, j)])))
                .collect(),
            d: (0..p * m)
                .map(|rj| std::array::from_fn(|l| lane(l).d[(rj / m, rj % m)]))
                .collect(),
            m,
            g,
            du: vec![[0.0; L]; p],
            st,
            saved: st,
            u0: vec![[0.0; L]; m],
            um: vec![[0.0; L]; m],
            u1: vec![[0.0; L]; m],
            saved_u0: vec![[0.0; L]; m],
            ubuf: vec![0.0; m],
            x_out: [0.0; N],
            y_out: vec![0.0; p],
            live: std::array::from_fn(|l| l < parts.len()),
            sampler,
        }
    }

    /// `g = Σ_j ((N0_j u0_j + N1_j um_j) + N2_j u1_j)` of the samples `u0`, `um`, `u1`.
    #[inline(always)]
    fn input_term(&self, u0: &[[f64; L]], um: &[[f64; L]], u1: &[[f64; L]]) -> Cols<N, L> {
        let mut g = [[0.0; L]; N];
        for j in 0..self.m {
            let t = add(
                &add(&scale(&self.n0[j], &u0[j]), &scale(&self.n1[j], &um[j])),
                &scale(&self.n2[j], &u1[j]),
            );
            g = if j == 0 { t } else { add(&g, &t) };
        }
        g
    }

    /// `D u` of the samples `u` into `du`.
    #[inline(always)]
    fn feedthrough(d: &[[f64; L]], m: usize, u: &[[f64; L]], du: &mut [[f64; L]]) {
        for (r, dr) in du.iter_mut().enumerate() {
            for l in 0..L {
                let mut acc = 0.0;
                for (k, uk) in u.iter().enumerate() {
                    let t = d[r * m + k][l] * uk[l];
                    acc = if k == 0 { t } else { acc + t };
                }
                dr[l] = acc;
            }
        }
    }

    /// Samples every lane's input at `t` into `u` (`[input][lane]`).
    #[inline(always)]
    fn sample<I: Input + ?Sized>(
        sampler: &S,
        ubuf: &mut [f64],
        input: &I,
        t: f64,
        u: &mut [[f64; L]],
    ) {
        for l in 0..L {
            sampler.eval(l, input, t, ubuf);
            for (uj, v) in u.iter_mut().zip(ubuf.iter()) {
                uj[l] = *v;
            }
        }
    }

    /// A general step of `st` with the samples in `u0`, `um`, `u1` (then `u0 ← u1`).
    #[inline(always)]
    fn general_step(&mut self, st: &mut State<N, L>) {
        let gq = add(&self.input_term(&self.u0, &self.um, &self.u1), &st.q);
        st.xlo = kernel(&self.p, &st.xlo, &gq);
        after_step(&self.p, &self.g, st);
        std::mem::swap(&mut self.u0, &mut self.u1);
    }

    /// A held step of `st`.
    #[inline(always)]
    fn held_step(&self, st: &mut State<N, L>) {
        st.xlo = kernel(&self.p, &st.xlo, &st.gq);
        after_step(&self.p, &self.g, st);
    }

    /// Hands the live lanes' samples of `st` (with `D u` in `du`) to `sink`.
    #[inline(always)]
    fn record_from<K: Sink>(&mut self, st: &State<N, L>, du: &[[f64; L]], sink: &mut K, t: f64) {
        let mut out = Outputs::new(&self.c, du, &mut self.y_out, &self.live);
        out.emit(&st.xhi, &st.xlo, sink, t);
    }

    /// Records `st` with the kept sample `u0` (its `D u` computed now).
    #[inline(always)]
    fn record_general<K: Sink>(&mut self, st: &State<N, L>, sink: &mut K, t: f64) {
        let mut du = std::mem::take(&mut self.du);
        Self::feedthrough(&self.d, self.m, &self.u0, &mut du);
        self.record_from(st, &du, sink, t);
        self.du = du;
    }

    /// Every lane's `u(t)` of a model with one input.
    #[inline(always)]
    fn sample_one<I: Input + ?Sized>(&self, input: &I, t: f64) -> [f64; L] {
        std::array::from_fn(|l| {
            let mut u = [0.0];
            self.sampler.eval(l, input, t, &mut u);
            u[0]
        })
    }

    /// [`run_steps`](Stepper::run_steps) of general (not held) steps of a model with one
    /// input: the samples and the input columns in local variables of sizes the compiler
    /// knows (the general loop keeps them in vectors of any length: 570 instead of 350
    /// instructions a step for the dc motor under a sine, callgrind). The same operations in
    /// the same order as [`general_step`](Self::general_step) and
    /// [`record_general`](Self::record_general) with `m = 1`, so the same numbers.
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn smooth_one_input<I: Input + ?Sized, K: Sink>(
        &mut self,
        input: &I,
        grid: &Grid,
        dt: f64,
        (k, end): (usize, usize),
        mut rec: Option<(&mut Schedule, &mut K)>,
        mut check: Option<(&mut [Result<()>], &mut usize)>,
    ) -> bool {
        if let Some((schedule, sink)) = rec.as_mut()
            && check.is_none()
            && schedule.every() == 1
            && schedule.next == k + 1
            && let Some(count) = self.smooth_store(input, grid, dt, (k, end), *sink)
        {
            sink.stored(count);
            schedule.recorded_through(end);
            return false;
        }
        let mut st = self.st;
        let mut xlo = st.xlo;
        let (n0, n1, n2) = (self.n0[0], self.n1[0], self.n2[0]);
        let mut u0 = self.u0[0];
        let mut du = std::mem::take(&mut self.du);
        for j in k..end {
            let t1 = self.smooth_step(
                input,
                (grid, dt, j),
                (&n0, &n1, &n2),
                &mut st,
                &mut xlo,
                &mut u0,
            );
            if let Some((status, live)) = check.as_mut()
                && any_bad(&self.live, &st.xhi, &xlo)
            {
                // the slow path: everything back into `self` for the driver
                st.xlo = xlo;
                self.st = st;
                self.u0[0] = u0;
                self.du = std::mem::take(&mut du);
                if fail_now(self, grid, status, live, j) && **live == 0 {
                    return true;
                }
                du = std::mem::take(&mut self.du);
            }
            if let Some((schedule, sink)) = rec.as_mut()
                && j + 1 == schedule.next
            {
                st.xlo = xlo;
                for (dr, d) in du.iter_mut().zip(&self.d) {
                    *dr = std::array::from_fn(|l| d[l] * u0[l]);
                }
                self.record_from(&st, &du, *sink, t1);
                schedule.advance();
            }
        }
        st.xlo = xlo;
        self.st = st;
        self.u0[0] = u0;
        self.du = du;
        false
    }

    /// Step `j` of a model with one input under a smooth input, on local copies (the loops of
    /// [`smooth_one_input`](Self::smooth_one_input) and [`smooth_store`](Self::smooth_store)):
    /// the input sampled at the step's middle and end (`u0`, its start, kept from the step
    /// before, then advanced), the input term `N0 u0 + N1 um + N2 u1`, the kernel, and the
    /// fold when due. Returns the step's end time. The operations of
    /// [`general_step`](Self::general_step) with `m = 1`, in the same order.
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn smooth_step<I: Input + ?Sized>(
        &self,
        input: &I,
        (grid, dt, j): (&Grid, f64, usize),
        (n0, n1, n2): (&Cols<N, L>, &Cols<N, L>, &Cols<N, L>),
        st: &mut State<N, L>,
        xlo: &mut Cols<N, L>,
        u0: &mut [f64; L],
    ) -> f64 {
        let (_, tm, t1) = times(grid, dt, j);
        let um = self.sample_one(input, tm);
        let u1 = self.sample_one(input, t1);
        let g = add(&add(&scale(n0, u0), &scale(n1, &um)), &scale(n2, &u1));
        *xlo = kernel(&self.p, xlo, &add(&g, &st.q));
        *u0 = u1;
        after_step_local(&self.p, &self.g, st, xlo);
        t1
    }

    /// The steps `k..end` of [`smooth_one_input`](Self::smooth_one_input) of a single run of
    /// few states with one output that records every step into a response: the samples
    /// written straight into its storage (rows sliced once: addresses in registers, no
    /// bounds tests, where the sink tests its bounds and reloads its rows every sample).
    /// Returns how many samples it wrote, `None` (nothing done) when the sink has no storage
    /// or not the room. The same operations in the same order, so the same numbers.
    #[inline(always)]
    fn smooth_store<I: Input + ?Sized, K: Sink>(
        &mut self,
        input: &I,
        grid: &Grid,
        dt: f64,
        (k, end): (usize, usize),
        sink: &mut K,
    ) -> Option<usize> {
        if L != 1 || N > MAX_STORE_N {
            return None;
        }
        let (&[row], &[d]) = (&self.c[..], &self.d[..]) else {
            return None;
        };
        let mut stretch = sink
            .storage()?
            .stretch::<N, 1>(k + 1, end.checked_sub(k)?)?;
        let mut st = self.st;
        let mut xlo = st.xlo;
        let (n0, n1, n2) = (self.n0[0], self.n1[0], self.n2[0]);
        let mut u0 = self.u0[0];
        for (i, j) in (k..end).enumerate() {
            let t1 = self.smooth_step(
                input,
                (grid, dt, j),
                (&n0, &n1, &n2),
                &mut st,
                &mut xlo,
                &mut u0,
            );
            let x = lane_state(&st.xhi, &xlo, 0);
            stretch.put(i, t1, x, [row_times(&row, &x, 0) + d[0] * u0[0]]);
        }
        st.xlo = xlo;
        self.st = st;
        self.u0[0] = u0;
        // `D u` of the last sample, as the general loop leaves it
        for (dr, dd) in self.du.iter_mut().zip(&self.d) {
            *dr = std::array::from_fn(|l| dd[l] * u0[l]);
        }
        Some(stretch.t.len())
    }

    /// [`run_steps`](Stepper::run_steps) of held steps, nothing checked inside, samples kept
    /// sparsely (not every step): the steps between two events (a fold, a sample, the
    /// block's end) are the kernel alone, without the step count, the fold test or the
    /// schedule in the loop (callgrind, a batch of dc motors in 4 lanes: 20 instead of 27
    /// instructions a variant-step). The same operations in the same order as the general
    /// loop, so the same numbers.
    #[inline(always)]
    fn held_sparse<K: Sink>(
        &mut self,
        grid: &Grid,
        dt: f64,
        (k, end): (usize, usize),
        mut rec: Option<(&mut Schedule, &mut K)>,
    ) {
        let mut st = self.st;
        let mut xlo = st.xlo;
        let du = std::mem::take(&mut self.du);
        let mut j = k;
        while j < end {
            if !st.any_resting {
                let next_event = rec.as_ref().map_or(end, |(s, _)| s.next.min(end));
                let free = next_event.saturating_sub(j + 1).min(st.plain_steps());
                for _ in 0..free {
                    xlo = kernel(&self.p, &xlo, &st.gq);
                }
                st.steps += free;
                j += free;
            }
            xlo = kernel(&self.p, &xlo, &st.gq);
            after_step_local(&self.p, &self.g, &mut st, &mut xlo);
            if let Some((schedule, sink)) = rec.as_mut()
                && j + 1 == schedule.next
            {
                st.xlo = xlo;
                let (_, _, t1) = times(grid, dt, j);
                self.record_from(&st, &du, *sink, t1);
                schedule.advance();
            }
            j += 1;
        }
        st.xlo = xlo;
        self.du = du;
        self.st = st;
    }

    /// [`run_steps`](Stepper::run_steps) of held steps of a single run that records every
    /// step (into a `Response`, or a stream, whose state each step is checked first): between
    /// two folds a step is the kernel, the check of a strict sink and the sample, with no
    /// step count, fold test or schedule in the loop, the sample's parts in registers
    /// ([`Outputs`]). The steps that need more — a fold, a resting state, the grid's last step
    /// (whose time is `t_end`), a state the quick test flags — are the general loop's. The
    /// same operations in the same order, so the same numbers.
    #[inline(always)]
    fn held_each<K: Sink>(
        &mut self,
        grid: &Grid,
        dt: f64,
        (k, end): (usize, usize),
        schedule: &mut Schedule,
        sink: &mut K,
        mut check: Option<(&mut [Result<()>], &mut usize)>,
    ) -> bool {
        let mut st = self.st;
        let mut xlo = st.xlo;
        let du = std::mem::take(&mut self.du);
        let strict = check.is_some();
        // plain steps end one step before the grid's last (t_end, not t0 + n dt)
        let plain_end = end.min(grid.n_steps.saturating_sub(1));
        let mut j = k;
        while j < end {
            if !st.any_resting {
                // straight into a response's storage (one output, few states), folds
                // included, up to the grid's last step; else through the sink
                let direct = match (&self.c[..], &du[..]) {
                    ([row], [d]) if L == 1 && N <= MAX_STORE_N && !strict => {
                        sink.storage().and_then(|s| {
                            let parts = (&self.p, &self.g, row, d[0]);
                            Self::store_run(
                                parts,
                                &mut st,
                                &mut xlo,
                                s,
                                (j, plain_end),
                                grid.t0,
                                dt,
                            )
                        })
                    }
                    _ => None,
                };
                if let Some(count) = direct {
                    sink.stored(count);
                    j += count;
                }
                // steps j.. up to the step before the next fold
                let stop = plain_end.min(j.saturating_add(st.plain_steps()));
                let start = j;
                // local copies of what a step reads (and `Outputs` copies one output's
                // row): the sink (a stream's closure) stores through pointers the compiler
                // cannot tell apart from the stepper's fields, which it would then reload
                // after every sample. `P` is copied for up to
                // `MAX_COPY_N` states only (callgrind, reused response, instructions a step:
                // 3 states streamed 73.3 → 66.4, 8 states 247.6 → 228.2; at 16 the copy, 2 KiB
                // a stretch, cost 691.3 → 704.2)
                let p_copy;
                let p = if N <= MAX_COPY_N {
                    p_copy = self.p;
                    &p_copy
                } else {
                    &self.p
                };
                let (hi, gq, t0) = (st.xhi, st.gq, grid.t0);
                let mut out = Outputs::new(&self.c, &du, &mut self.y_out, &self.live);
                while j < stop {
                    let next = kernel(p, &xlo, &gq);
                    if strict && any_bad(out.live, &hi, &next) {
                        break; // the general step below redoes it, with the failure handling
                    }
                    xlo = next;
                    j += 1;
                    out.emit(&hi, &xlo, sink, t0 + index_f64(j) * dt);
                }
                st.steps += j - start;
            }
            if j == end {
                break;
            }
            // the general loop's step (`run_steps`)
            xlo = kernel(&self.p, &xlo, &st.gq);
            after_step_local(&self.p, &self.g, &mut st, &mut xlo);
            if let Some((status, live)) = check.as_mut()
                && any_bad(&self.live, &st.xhi, &xlo)
            {
                st.xlo = xlo;
                self.st = st;
                if fail_now(self, grid, status, live, j) && **live == 0 {
                    self.du = du;
                    schedule.recorded_through(j);
                    return true;
                }
            }
            st.xlo = xlo;
            let (_, _, t1) = times(grid, dt, j);
            self.record_from(&st, &du, sink, t1);
            j += 1;
        }
        schedule.recorded_through(j);
        st.xlo = xlo;
        self.du = du;
        self.st = st;
        false
    }

    /// The steps `j..stop` of [`held_each`](Self::held_each) of a model with one output,
    /// written straight into a response's storage: its rows sliced once for the whole run of
    /// steps, so the loop holds their addresses in registers and tests no bounds (through the
    /// sink, a response reloads its fields after every sample's stores, which might alias
    /// them). Between two folds a step is the kernel and the sample; the step of a fold is
    /// the general loop's (kernel, [`after_step_local`], sample). The same numbers as
    /// [`Outputs::emit`] after the same steps. `None` when the storage is not at sample
    /// `j + 1` or has not the room (the caller then records through the sink). `st` must not
    /// be resting (its steps then count to its next fold).
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn store_run(
        (p, g, row, d): (&[Cols<N, L>; N], &Cols<N, L>, &Cols<N, L>, f64),
        st: &mut State<N, L>,
        xlo: &mut Cols<N, L>,
        s: Storage<'_>,
        (j, stop): (usize, usize),
        t0: f64,
        dt: f64,
    ) -> Option<usize> {
        let first = j + 1;
        let mut stretch = s.stretch::<N, 1>(first, stop.checked_sub(j)?)?;
        let len = stretch.t.len();
        // local copies: the stores below might alias what the references point to, and the
        // state would go through memory every step
        let (mut lo, row) = (*xlo, *row);
        let mut k = 0;
        while k < len {
            // the plain steps before the next fold
            let plain = st.plain_steps().min(len - k);
            let (hi, gq) = (st.xhi, st.gq);
            for i in k..k + plain {
                lo = kernel(p, &lo, &gq);
                let x = lane_state(&hi, &lo, 0);
                let t = t0 + index_f64(first + i) * dt;
                stretch.put(i, t, x, [row_times(&row, &x, 0) + d]);
            }
            st.steps += plain;
            k += plain;
            if k == len {
                break;
            }
            // the step of the fold
            lo = kernel(p, &lo, &st.gq);
            after_step_local(p, g, st, &mut lo);
            let x = lane_state(&st.xhi, &lo, 0);
            let t = t0 + index_f64(first + k) * dt;
            stretch.put(k, t, x, [row_times(&row, &x, 0) + d]);
            k += 1;
        }
        *xlo = lo;
        st.xlo = lo;
        Some(len)
    }

    /// One lane's state, materialised into `out`.
    fn state_into(&self, l: usize, out: &mut [f64]) {
        let x = lane_state(&self.st.xhi, &self.st.xlo, l);
        for (o, xi) in out.iter_mut().zip(x) {
            *o = xi;
        }
    }

    /// One general step of every lane with the given samples (a single run stepped from
    /// outside).
    pub(crate) fn advance_with(&mut self, u0: &[f64], um: &[f64], u1: &[f64]) {
        for (dst, src) in [(&mut self.u0, u0), (&mut self.um, um), (&mut self.u1, u1)] {
            for (d, s) in dst.iter_mut().zip(src) {
                *d = [*s; L];
            }
        }
        let mut st = self.st;
        self.general_step(&mut st);
        self.st = st;
    }

    /// `C x + D u` of lane 0 at its current state, for the given input.
    pub(crate) fn output_into(&mut self, u: &[f64], y: &mut [f64]) {
        let uu: Vec<[f64; L]> = Vec::new();
        let mut um = std::mem::replace(&mut self.um, uu);
        for (d, s) in um.iter_mut().zip(u) {
            *d = [*s; L];
        }
        let mut du = std::mem::take(&mut self.du);
        Self::feedthrough(&self.d, self.m, &um, &mut du);
        let mut x = [0.0; N];
        self.state_into(0, &mut x);
        for ((yr, row), dr) in y.iter_mut().zip(&self.c).zip(&du) {
            *yr = row_times(row, &x, 0) + dr[0];
        }
        self.du = du;
        self.um = um;
    }

    /// Lane 0's state, materialised.
    pub(crate) fn state_of_first(&mut self) -> &[f64] {
        let mut x = [0.0; N];
        self.state_into(0, &mut x);
        self.x_out = x;
        &self.x_out
    }
}

impl<const N: usize, const L: usize, S: Sampler> Stepper for Lanes<N, L, S> {
    const ABSORBING: bool = true;
    const HOLDS: bool = true;

    #[inline(always)]
    fn begin<I: Input + ?Sized>(&mut self, input: &I, t0: f64) {
        Self::sample(&self.sampler, &mut self.ubuf, input, t0, &mut self.u0);
    }
    #[inline(always)]
    fn advance<I: Input + ?Sized>(&mut self, input: &I, _t: f64, tm: f64, t1: f64, _dt: f64) {
        Self::sample(&self.sampler, &mut self.ubuf, input, tm, &mut self.um);
        Self::sample(&self.sampler, &mut self.ubuf, input, t1, &mut self.u1);
        let mut st = self.st;
        self.general_step(&mut st);
        self.st = st;
    }
    fn hold(&mut self) {
        self.g = self.input_term(&self.u0, &self.u0, &self.u0);
        for i in 0..N {
            for l in 0..L {
                self.st.gq[i][l] = self.g[i][l] + self.st.q[i][l];
            }
        }
        Self::feedthrough(&self.d, self.m, &self.u0, &mut self.du);
    }
    #[inline(always)]
    fn advance_held<I: Input + ?Sized>(&mut self, _: &I, _: f64, _: f64, _: f64, _: f64) {
        let mut st = self.st;
        self.held_step(&mut st);
        self.st = st;
    }
    fn save(&mut self) {
        self.saved = self.st;
        self.saved_u0.copy_from_slice(&self.u0);
    }
    fn restore(&mut self) {
        self.st = self.saved;
        self.u0.copy_from_slice(&self.saved_u0);
    }
    fn first_non_finite(&self) -> Option<usize> {
        self.first_non_finite_in(0)
    }
    fn any_non_finite(&self) -> bool {
        any_bad(&self.live, &self.st.xhi, &self.st.xlo)
    }
    fn first_non_finite_in(&self, l: usize) -> Option<usize> {
        (0..N).find(|&i| !(self.st.xhi[i][l] + self.st.xlo[i][l]).is_finite())
    }
    fn drop_lane(&mut self, lane: usize) {
        self.live[lane] = false;
    }
    fn record<K: Sink>(&mut self, sink: &mut K, t: f64) {
        let st = self.st;
        self.record_general(&st, sink, t);
    }
    #[inline(always)]
    fn run_steps<const HELD: bool, I: Input + ?Sized, K: Sink>(
        &mut self,
        input: &I,
        grid: &Grid,
        dt: f64,
        (k, end): (usize, usize),
        mut rec: Option<(&mut Schedule, &mut K)>,
        mut check: Option<(&mut [Result<()>], &mut usize)>,
    ) -> bool {
        if !HELD && self.m == 1 {
            return self.smooth_one_input(input, grid, dt, (k, end), rec, check);
        }
        if HELD && check.is_none() && rec.as_ref().is_none_or(|(s, _)| s.every() > 1) {
            self.held_sparse(grid, dt, (k, end), rec);
            return false;
        }
        if let Some((schedule, sink)) = rec.as_mut()
            && HELD
            && L == 1
            && schedule.every() == 1
        {
            return self.held_each(grid, dt, (k, end), schedule, *sink, check);
        }
        // the driver's loop (`steps`), on a copy of the state in local variables (the small
        // part x̃, the only one every step changes, as a value of its own); absorbing, so
        // never checked inside
        let mut st = self.st;
        let mut xlo = st.xlo;
        // D u of the held input (moved out of `self` for the loop; empty, unallocated, else)
        let du = if HELD {
            std::mem::take(&mut self.du)
        } else {
            Vec::new()
        };
        for j in k..end {
            if HELD {
                xlo = kernel(&self.p, &xlo, &st.gq);
            } else {
                let (_, tm, t1) = times(grid, dt, j);
                Self::sample(&self.sampler, &mut self.ubuf, input, tm, &mut self.um);
                Self::sample(&self.sampler, &mut self.ubuf, input, t1, &mut self.u1);
                let gq = add(&self.input_term(&self.u0, &self.um, &self.u1), &st.q);
                xlo = kernel(&self.p, &xlo, &gq);
                std::mem::swap(&mut self.u0, &mut self.u1);
            }
            after_step_local(&self.p, &self.g, &mut st, &mut xlo);
            if let Some((status, live)) = check.as_mut()
                && any_bad(&self.live, &st.xhi, &xlo)
            {
                // the slow path: the state back into `self` for the driver's failure handling
                st.xlo = xlo;
                self.st = st;
                if fail_now(self, grid, status, live, j) && **live == 0 {
                    if HELD {
                        self.du = du;
                    }
                    return true;
                }
            }
            if let Some((schedule, sink)) = rec.as_mut()
                && j + 1 == schedule.next
            {
                st.xlo = xlo;
                // the sample's time, computed only for the samples kept
                let (_, _, t1) = times(grid, dt, j);
                if HELD {
                    self.record_from(&st, &du, *sink, t1);
                } else {
                    self.record_general(&st, *sink, t1);
                }
                schedule.advance();
            }
        }
        st.xlo = xlo;
        if HELD {
            self.du = du;
        }
        self.st = st;
        false
    }
}
