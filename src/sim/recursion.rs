//! The linear recursion steppers: `x+ = Φ x + Γ0 u(t)` — the exact zero-order hold of a
//! continuous model, and the recursion of a discrete-time model (`Φ = A`, `Γ0 = B`) — and
//! `x+ = Φ x + Γ0 u(t) + Γ1 u(t + dt)`, the exact first-order hold. Outputs `y = C x + D u(t)`.
//!
//! One input sample a step (at `t + dt`, kept as the next step's `u(t)`), one or two input
//! terms: less work than the RK4 fast path's two samples and three terms. Small models (1–4
//! states, 1–2 inputs, 1–4 outputs) run in fixed-size steppers (`nalgebra::SMatrix`, sizes
//! chosen once per run, as the RK4 fast path does); larger ones stack `[Φ Γ0 Γ1]` into one
//! matrix and take one matrix–vector product a step. Nothing allocates inside the loop.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use super::driver::{Schedule, Stepper, drive, first_non_finite, steps, times};
use super::grid::Grid;
use super::input::Input;
use super::plumbing::{Sink, Start};
use crate::error::Result;
use crate::ss::StateSpace;

/// The matrices of a recursion: `x+ = Φ x + Γ0 u0 (+ Γ1 u1)`, `y = C x + D u0`.
pub(crate) struct Recursion<'a> {
    pub phi: &'a DMatrix<f64>,
    pub g0: &'a DMatrix<f64>,
    /// `Some` for the first-order hold
    pub g1: Option<&'a DMatrix<f64>>,
    pub c: &'a DMatrix<f64>,
    pub d: &'a DMatrix<f64>,
}

/// Largest sizes run by the fixed-size steppers.
const MAX_FIXED_N: usize = 4;
const MAX_FIXED_M: usize = 2;
const MAX_FIXED_P: usize = 4;

/// Runs the recursion `r` from `x0` over `grid` under `input` into `sink` (sizes validated).
///
/// # Errors
/// [`Error::Diverged`](crate::Error::Diverged) when the state stops being finite.
pub(crate) fn run<I: Input + ?Sized, S: Sink>(
    r: &Recursion<'_>,
    x0: &[f64],
    input: &I,
    grid: &Grid,
    sink: &mut S,
) -> Result<()> {
    let (n, m, p) = (r.phi.nrows(), r.g0.ncols(), r.c.nrows());
    let fixed = (1..=MAX_FIXED_N).contains(&n)
        && (1..=MAX_FIXED_M).contains(&m)
        && (1..=MAX_FIXED_P).contains(&p);
    if !fixed {
        return match r.g1 {
            None => drive(&mut General::<false>::new(r, x0), input, grid, sink),
            Some(_) => drive(&mut General::<true>::new(r, x0), input, grid, sink),
        };
    }
    macro_rules! dispatch {
        ($foh:literal; $(($nn:literal, $mm:literal, $pp:literal)),*) => {
            match (n, m, p) {
                $( ($nn, $mm, $pp) => drive(
                    &mut Fixed::<$nn, $mm, $pp, $foh>::new(r, x0), input, grid, sink), )*
                _ => drive(&mut General::<$foh>::new(r, x0), input, grid, sink),
            }
        };
    }
    macro_rules! sizes {
        ($foh:literal) => {
            dispatch!(
                $foh;
                (1, 1, 1), (1, 1, 2), (1, 1, 3), (1, 1, 4), (1, 2, 1), (1, 2, 2), (1, 2, 3),
                (1, 2, 4), (2, 1, 1), (2, 1, 2), (2, 1, 3), (2, 1, 4), (2, 2, 1), (2, 2, 2),
                (2, 2, 3), (2, 2, 4), (3, 1, 1), (3, 1, 2), (3, 1, 3), (3, 1, 4), (3, 2, 1),
                (3, 2, 2), (3, 2, 3), (3, 2, 4), (4, 1, 1), (4, 1, 2), (4, 1, 3), (4, 1, 4),
                (4, 2, 1), (4, 2, 2), (4, 2, 3), (4, 2, 4)
            )
        };
    }
    match r.g1 {
        None => sizes!(false),
        Some(_) => sizes!(true),
    }
}

/// `Φ x + g` summed pairwise: the products of `Φ`'s columns with the state's components and
/// the input term `g` added as a balanced tree over the `N + 1` terms (2 dependent additions
/// a step for 2–3 states, 3 for 4), where a matrix–vector product adds the columns one after
/// another and then `g` (`N + 1` additions). The additions of this sum are the chain each
/// step waits on; the columns vectorise over the rows as before.
#[inline(always)]
fn affine<const N: usize>(
    phi: &SMatrix<f64, N, N>,
    x: &SVector<f64, N>,
    g: &SVector<f64, N>,
) -> SVector<f64, N> {
    let p = |j: usize| -> SVector<f64, N> { phi.column(j) * x[j] };
    match N {
        1 => p(0) + g,
        2 => (p(0) + g) + p(1),
        3 => (p(0) + p(2)) + (p(1) + g),
        4 => ((p(0) + p(1)) + (p(2) + p(3))) + g,
        _ => phi * x + g,
    }
}

/// The input term of a step, `Γ0 u0` (`+ Γ1 u1` for the first-order hold): the terms are
/// added before they join `Φ x` (off the step's chain: the inputs are known before the state),
/// so a held input's term is one vector, the same bits as a general step's with equal samples.
#[inline(always)]
fn input_term<const N: usize, const M: usize, const FOH: bool>(
    g0: &SMatrix<f64, N, M>,
    g1: &SMatrix<f64, N, M>,
    u0: &SVector<f64, M>,
    u1: &SVector<f64, M>,
) -> SVector<f64, N> {
    if FOH { g0 * u0 + g1 * u1 } else { g0 * u0 }
}

/// `src` as a fixed-size matrix (the caller guarantees the sizes match).
fn fixed<const R: usize, const C: usize>(src: &DMatrix<f64>) -> SMatrix<f64, R, C> {
    SMatrix::<f64, R, C>::from_fn(|i, j| src[(i, j)])
}

/// Fixed-size stepper: N states, M inputs, P outputs; `FOH` adds the term `Γ1 u(t + dt)`.
struct Fixed<const N: usize, const M: usize, const P: usize, const FOH: bool> {
    phi: SMatrix<f64, N, N>,
    g0: SMatrix<f64, N, M>,
    g1: SMatrix<f64, N, M>,
    c: SMatrix<f64, P, N>,
    d: SMatrix<f64, P, M>,
    x: SVector<f64, N>,
    /// the input at the start of the step (after a step: at its end)
    u0: SVector<f64, M>,
    /// `Γ0 u0 (+ Γ1 u0)` of a held input (the input term of a held step)
    held: SVector<f64, N>,
    /// `x`, `u0` saved for a replay
    saved: (SVector<f64, N>, SVector<f64, M>),
}

impl<const N: usize, const M: usize, const P: usize, const FOH: bool> Fixed<N, M, P, FOH> {
    fn new(r: &Recursion<'_>, x0: &[f64]) -> Self {
        Fixed {
            phi: fixed(r.phi),
            g0: fixed(r.g0),
            g1: r.g1.map(fixed).unwrap_or_else(SMatrix::zeros),
            c: fixed(r.c),
            d: fixed(r.d),
            x: SVector::<f64, N>::from_column_slice(x0),
            u0: SVector::zeros(),
            held: SVector::zeros(),
            saved: (SVector::zeros(), SVector::zeros()),
        }
    }
}

impl<const N: usize, const M: usize, const P: usize, const FOH: bool> Stepper
    for Fixed<N, M, P, FOH>
{
    // A non-finite state stays non-finite: every new component is a dense sum over the old
    // ones (`Φ x`, no product skipped), and `0 · ±∞`, `∞ − ∞` and every operation on NaN
    // are NaN; so the driver checks every few steps and replays from `save` on failure.
    const ABSORBING: bool = true;
    // A held input's term `Γ0 u0 (+ Γ1 u0)` is computed once ([`hold`](Stepper::hold)) and a
    // held step adds it: the numbers of the general step with equal samples (the same input
    // term, summed with `Φ x` in the same order: [`affine`]), without evaluating the input or
    // multiplying by it (callgrind, dc motor, samples kept every step: 91 instead of 102
    // instructions a step for Zoh and a discrete model's recursion, 93 instead of 108 for Foh,
    // when this was added).
    const HOLDS: bool = true;
    fn hold(&mut self) {
        self.held = input_term::<N, M, FOH>(&self.g0, &self.g1, &self.u0, &self.u0);
    }
    #[inline(always)]
    fn advance_held<I: Input + ?Sized>(&mut self, _: &I, _: f64, _: f64, _: f64, _: f64) {
        self.x = affine(&self.phi, &self.x, &self.held);
    }
    fn save(&mut self) {
        self.saved = (self.x, self.u0);
    }
    fn restore(&mut self) {
        (self.x, self.u0) = self.saved;
    }
    #[inline(always)]
    fn begin<I: Input + ?Sized>(&mut self, input: &I, t0: f64) {
        input.eval(t0, self.u0.as_mut_slice());
    }
    #[inline(always)]
    fn advance<I: Input + ?Sized>(&mut self, input: &I, _t: f64, _tm: f64, t1: f64, _dt: f64) {
        let mut u1 = SVector::<f64, M>::zeros();
        input.eval(t1, u1.as_mut_slice());
        let g = input_term::<N, M, FOH>(&self.g0, &self.g1, &self.u0, &u1);
        self.x = affine(&self.phi, &self.x, &g);
        self.u0 = u1;
    }
    #[inline(always)]
    fn first_non_finite(&self) -> Option<usize> {
        first_non_finite(self.x.as_slice())
    }
    #[inline(always)]
    fn record<S: Sink>(&mut self, sink: &mut S, t: f64) {
        let y = self.c * self.x + self.d * self.u0;
        sink.record(t, self.x.as_slice(), y.as_slice());
    }
    /// The driver's loop (`steps`) on copies of the state and the matrices in local variables
    /// (registers: the state is not stored and loaded back every step, which lengthened the
    /// chain of a step), the same operations as [`advance`](Stepper::advance) and
    /// [`record`](Stepper::record).
    #[inline(always)]
    fn run_steps<const HELD: bool, I: Input + ?Sized, S: Sink>(
        &mut self,
        input: &I,
        grid: &Grid,
        dt: f64,
        (k, end): (usize, usize),
        mut rec: Option<(&mut Schedule, &mut S)>,
        check: Option<(&mut [Result<()>], &mut usize)>,
    ) -> bool {
        if check.is_some() {
            return steps::<HELD, _, _, _>(self, input, grid, dt, (k, end), rec, check);
        }
        let (phi, g0, g1, c, d) = (self.phi, self.g0, self.g1, self.c, self.d);
        let (mut x, mut u0) = (self.x, self.u0);
        let g = self.held;
        // `D u` of a held input, once
        let du = d * u0;
        // a held input recorded every step: step and sample, without consulting the schedule
        if HELD
            && let Some((schedule, sink)) = rec.as_mut()
            && schedule.every() == 1
            && schedule.next == k + 1
        {
            for j in k..end {
                x = affine(&phi, &x, &g);
                let (_, _, t1) = times(grid, dt, j);
                let y = c * x + du;
                sink.record(t1, x.as_slice(), y.as_slice());
            }
            schedule.recorded_through(end);
            (self.x, self.u0) = (x, u0);
            return false;
        }
        for j in k..end {
            if HELD {
                x = affine(&phi, &x, &g);
            } else {
                let (_, _, t1) = times(grid, dt, j);
                let mut u1 = SVector::<f64, M>::zeros();
                input.eval(t1, u1.as_mut_slice());
                x = affine(&phi, &x, &input_term::<N, M, FOH>(&g0, &g1, &u0, &u1));
                u0 = u1;
            }
            if let Some((schedule, sink)) = rec.as_mut()
                && j + 1 == schedule.next
            {
                let (_, _, t1) = times(grid, dt, j);
                let y = c * x + if HELD { du } else { d * u0 };
                sink.record(t1, x.as_slice(), y.as_slice());
                schedule.advance();
            }
        }
        (self.x, self.u0) = (x, u0);
        false
    }
}

/// General stepper: `z = [x; u0; u1]` (`u1` for the first-order hold only),
/// `x+ = [Φ Γ0 Γ1] z` (one matrix–vector product), `y = [C D] [x; u0]` (`cd` holds
/// `[C D]ᵀ`). The input is sampled straight into `z`.
struct General<const FOH: bool> {
    mn: DMatrix<f64>,
    cd: DMatrix<f64>,
    n: usize,
    m: usize,
    z: DVector<f64>,
    /// the next state
    xn: DVector<f64>,
    y: DVector<f64>,
    /// `z` saved for a replay
    saved: DVector<f64>,
}

impl<const FOH: bool> General<FOH> {
    fn new(r: &Recursion<'_>, x0: &[f64]) -> Self {
        let (n, m, p) = (r.phi.nrows(), r.g0.ncols(), r.c.nrows());
        let terms = if FOH { 2 } else { 1 };
        let mut mn = DMatrix::zeros(n, n + terms * m);
        mn.columns_mut(0, n).copy_from(r.phi);
        mn.columns_mut(n, m).copy_from(r.g0);
        if let (true, Some(g1)) = (FOH, r.g1) {
            mn.columns_mut(n + m, m).copy_from(g1);
        }
        let mut cd = DMatrix::zeros(n + m, p);
        cd.rows_mut(0, n).copy_from(&r.c.transpose());
        cd.rows_mut(n, m).copy_from(&r.d.transpose());
        let mut z = DVector::<f64>::zeros(n + terms * m);
        z.as_mut_slice()[..n].copy_from_slice(x0);
        General {
            mn,
            cd,
            n,
            m,
            z,
            xn: DVector::zeros(n),
            y: DVector::zeros(p),
            saved: DVector::zeros(n + terms * m),
        }
    }
}

impl<const FOH: bool> Stepper for General<FOH> {
    // as for `Fixed`: `gemv` is a dense sum (no product skipped), so non-finite stays
    const ABSORBING: bool = true;
    fn save(&mut self) {
        self.saved.copy_from(&self.z);
    }
    fn restore(&mut self) {
        self.z.copy_from(&self.saved);
    }
    #[inline(always)]
    fn begin<I: Input + ?Sized>(&mut self, input: &I, t0: f64) {
        let (n, m) = (self.n, self.m);
        input.eval(t0, &mut self.z.as_mut_slice()[n..n + m]);
    }
    #[inline(always)]
    fn advance<I: Input + ?Sized>(&mut self, input: &I, _t: f64, _tm: f64, t1: f64, _dt: f64) {
        let (n, m) = (self.n, self.m);
        if FOH {
            input.eval(t1, &mut self.z.as_mut_slice()[n + m..n + 2 * m]);
            self.xn.gemv(1.0, &self.mn, &self.z, 0.0);
            let zs = self.z.as_mut_slice();
            zs[..n].copy_from_slice(self.xn.as_slice());
            zs.copy_within(n + m..n + 2 * m, n);
        } else {
            self.xn.gemv(1.0, &self.mn, &self.z, 0.0);
            let zs = self.z.as_mut_slice();
            zs[..n].copy_from_slice(self.xn.as_slice());
            input.eval(t1, &mut zs[n..n + m]);
        }
    }
    #[inline(always)]
    fn first_non_finite(&self) -> Option<usize> {
        first_non_finite(&self.z.as_slice()[..self.n])
    }
    #[inline(always)]
    fn record<S: Sink>(&mut self, sink: &mut S, t: f64) {
        let (n, m) = (self.n, self.m);
        self.y.gemv_tr(1.0, &self.cd, &self.z.rows(0, n + m), 0.0);
        sink.record(t, &self.z.as_slice()[..n], self.y.as_slice());
    }
}

/// The recursion `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]` of a discrete-time
/// model on the grid of its samples.
///
/// # Errors
/// [`Error::Diverged`](crate::Error::Diverged) when the state stops being finite.
pub(crate) fn run_discrete<I: Input + ?Sized, K: Sink>(
    model: &StateSpace,
    start: Start<'_, I>,
    sink: &mut K,
) -> Result<()> {
    let r = Recursion {
        phi: model.a(),
        g0: model.b(),
        g1: None,
        c: model.c(),
        d: model.d(),
    };
    run(&r, start.x0, start.input, start.grid, sink)
}
