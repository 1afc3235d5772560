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
//! Small models (1–4 states, 1–2 inputs, 1–4 outputs) run in a fixed-size stepper
//! (`nalgebra::SMatrix`, sizes known at compile time, chosen once per run);
//! larger ones stack `[M N0 N1 N2]` into one matrix and take one matrix–vector product a
//! step. Each stepper samples the input straight into the vector it multiplies.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use super::driver::{Stepper, drive, first_non_finite};
use super::grid::Grid;
use super::input::Input;
use super::kernel::{Stages, increment, stages};
use super::plumbing::Sink;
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
        let f = |_t: f64, x: &[f64], u: &[f64], dx: &mut [f64]| {
            for (i, d) in dx.iter_mut().enumerate() {
                let mut acc = 0.0;
                for (j, xj) in x.iter().enumerate() {
                    acc += a[(i, j)] * xj;
                }
                for (j, uj) in u.iter().enumerate() {
                    acc += b[(i, j)] * uj;
                }
                *d = acc;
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

/// Largest sizes run by the fixed-size steppers.
const MAX_FIXED_N: usize = 4;
const MAX_FIXED_M: usize = 2;
const MAX_FIXED_P: usize = 4;

/// An LTI stepper whose state and outputs can be read, and which can be stepped with input
/// samples given from outside (by the exact-delay runs, which step the core of a delay model
/// with inputs `[u; w]` they compute themselves).
pub(crate) trait LtiStepper: Stepper {
    /// The current state.
    fn state(&self) -> &[f64];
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

/// Builds the stepper of `model` for step `h` from `x0` — a fixed-size one for small models —
/// and hands it to `job`.
pub(crate) fn with_stepper<W: WithStepper>(
    model: &StateSpace,
    h: f64,
    x0: &[f64],
    job: W,
) -> W::Out {
    let (n, m, p) = (model.n_states(), model.n_inputs(), model.n_outputs());
    let prop = LtiPropagator::compute(model, h);
    if (1..=MAX_FIXED_N).contains(&n)
        && (1..=MAX_FIXED_M).contains(&m)
        && (1..=MAX_FIXED_P).contains(&p)
    {
        macro_rules! dispatch {
            ($(($nn:literal, $mm:literal, $pp:literal)),*) => {
                match (n, m, p) {
                    $( ($nn, $mm, $pp) => job.with(Fixed::<$nn, $mm, $pp>::new(&prop, model, x0)), )*
                    _ => job.with(General::new(&prop, model, x0)),
                }
            };
        }
        dispatch!(
            (1, 1, 1),
            (1, 1, 2),
            (1, 1, 3),
            (1, 1, 4),
            (1, 2, 1),
            (1, 2, 2),
            (1, 2, 3),
            (1, 2, 4),
            (2, 1, 1),
            (2, 1, 2),
            (2, 1, 3),
            (2, 1, 4),
            (2, 2, 1),
            (2, 2, 2),
            (2, 2, 3),
            (2, 2, 4),
            (3, 1, 1),
            (3, 1, 2),
            (3, 1, 3),
            (3, 1, 4),
            (3, 2, 1),
            (3, 2, 2),
            (3, 2, 3),
            (3, 2, 4),
            (4, 1, 1),
            (4, 1, 2),
            (4, 1, 3),
            (4, 1, 4),
            (4, 2, 1),
            (4, 2, 2),
            (4, 2, 3),
            (4, 2, 4)
        )
    } else {
        job.with(General::new(&prop, model, x0))
    }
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

/// Fixed-size stepper: N states, M inputs, P outputs, all known at compile time.
struct Fixed<const N: usize, const M: usize, const P: usize> {
    m: SMatrix<f64, N, N>,
    n0: SMatrix<f64, N, M>,
    n1: SMatrix<f64, N, M>,
    n2: SMatrix<f64, N, M>,
    c: SMatrix<f64, P, N>,
    d: SMatrix<f64, P, M>,
    x: SVector<f64, N>,
    /// the input at the start of the step (after a step: at its end)
    u0: SVector<f64, M>,
}

/// `src` as a fixed-size matrix (the caller guarantees the sizes match); also the exact holds'
/// fixed-size stepper's (`recursion.rs`).
pub(super) fn fixed<const R: usize, const C: usize>(src: &DMatrix<f64>) -> SMatrix<f64, R, C> {
    SMatrix::<f64, R, C>::from_fn(|i, j| src[(i, j)])
}

impl<const N: usize, const M: usize, const P: usize> Fixed<N, M, P> {
    fn new(prop: &LtiPropagator, model: &StateSpace, x0: &[f64]) -> Self {
        Fixed {
            m: fixed(&prop.m),
            n0: fixed(&prop.n0),
            n1: fixed(&prop.n1),
            n2: fixed(&prop.n2),
            c: fixed(model.c()),
            d: fixed(model.d()),
            x: SVector::<f64, N>::from_column_slice(x0),
            u0: SVector::zeros(),
        }
    }

    #[inline(always)]
    fn step(&mut self, um: &SVector<f64, M>, u1: &SVector<f64, M>) {
        self.x = self.m * self.x + self.n0 * self.u0 + self.n1 * um + self.n2 * u1;
        self.u0 = *u1;
    }
}

impl<const N: usize, const M: usize, const P: usize> Stepper for Fixed<N, M, P> {
    #[inline(always)]
    fn begin<I: Input + ?Sized>(&mut self, input: &I, t0: f64) {
        input.eval(t0, self.u0.as_mut_slice());
    }
    #[inline(always)]
    fn advance<I: Input + ?Sized>(&mut self, input: &I, _t: f64, tm: f64, t1: f64, _dt: f64) {
        let (mut um, mut u1) = (SVector::<f64, M>::zeros(), SVector::<f64, M>::zeros());
        input.eval(tm, um.as_mut_slice());
        input.eval(t1, u1.as_mut_slice());
        self.step(&um, &u1);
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
}

impl<const N: usize, const M: usize, const P: usize> LtiStepper for Fixed<N, M, P> {
    fn state(&self) -> &[f64] {
        self.x.as_slice()
    }
    fn advance_with(&mut self, u0: &[f64], um: &[f64], u1: &[f64]) {
        self.u0.copy_from_slice(u0);
        let um = SVector::<f64, M>::from_column_slice(um);
        let u1 = SVector::<f64, M>::from_column_slice(u1);
        self.step(&um, &u1);
    }
    fn output_into(&mut self, u: &[f64], y: &mut [f64]) {
        let v = self.c * self.x + self.d * SVector::<f64, M>::from_column_slice(u);
        y.copy_from_slice(v.as_slice());
    }
}

/// General stepper: `z = [x; u0; um; u1]`, `x+ = [M N0 N1 N2] z` (one matrix–vector product),
/// `y = [C D] [x; u0]` (`cd` holds `[C D]ᵀ`, a column per output). The input is sampled
/// straight into `z`.
struct General {
    mn: DMatrix<f64>,
    cd: DMatrix<f64>,
    n: usize,
    m: usize,
    z: DVector<f64>,
    /// the next state
    xn: Vec<f64>,
    y: DVector<f64>,
}

impl General {
    fn new(prop: &LtiPropagator, model: &StateSpace, x0: &[f64]) -> Self {
        let (n, m, p) = (model.n_states(), model.n_inputs(), model.n_outputs());
        let mut mn = DMatrix::zeros(n, n + 3 * m);
        mn.columns_mut(0, n).copy_from(&prop.m);
        mn.columns_mut(n, m).copy_from(&prop.n0);
        mn.columns_mut(n + m, m).copy_from(&prop.n1);
        mn.columns_mut(n + 2 * m, m).copy_from(&prop.n2);
        // stored transposed, (n + m) × p, so the output is p dot products (gemv_tr)
        let mut cd = DMatrix::zeros(n + m, p);
        cd.rows_mut(0, n).copy_from(&model.c().transpose());
        cd.rows_mut(n, m).copy_from(&model.d().transpose());
        let mut z = DVector::<f64>::zeros(n + 3 * m);
        z.as_mut_slice()[..n].copy_from_slice(x0);
        General {
            mn,
            cd,
            n,
            m,
            z,
            xn: vec![0.0; n],
            y: DVector::zeros(p),
        }
    }

    /// `x+ = [M N0 N1 N2] z`; then the end sample becomes the next start sample.
    #[inline(always)]
    fn step(&mut self) {
        let (n, m) = (self.n, self.m);
        let zs = self.z.as_mut_slice();
        matvec(&mut self.xn, self.mn.as_slice(), zs);
        zs[..n].copy_from_slice(&self.xn);
        zs.copy_within(n + 2 * m..n + 3 * m, n);
    }

    /// `y = [C D] [x; u0]` into `self.y`.
    #[inline(always)]
    fn outputs(&mut self) {
        let (n, m) = (self.n, self.m);
        self.y.gemv_tr(1.0, &self.cd, &self.z.rows(0, n + m), 0.0);
    }
}

impl Stepper for General {
    #[inline(always)]
    fn begin<I: Input + ?Sized>(&mut self, input: &I, t0: f64) {
        let (n, m) = (self.n, self.m);
        input.eval(t0, &mut self.z.as_mut_slice()[n..n + m]);
    }
    #[inline(always)]
    fn advance<I: Input + ?Sized>(&mut self, input: &I, _t: f64, tm: f64, t1: f64, _dt: f64) {
        let (n, m) = (self.n, self.m);
        let zs = self.z.as_mut_slice();
        input.eval(tm, &mut zs[n + m..n + 2 * m]);
        input.eval(t1, &mut zs[n + 2 * m..n + 3 * m]);
        self.step();
    }
    #[inline(always)]
    fn first_non_finite(&self) -> Option<usize> {
        first_non_finite(&self.z.as_slice()[..self.n])
    }
    #[inline(always)]
    fn record<S: Sink>(&mut self, sink: &mut S, t: f64) {
        self.outputs();
        sink.record(t, &self.z.as_slice()[..self.n], self.y.as_slice());
    }
}

impl LtiStepper for General {
    fn state(&self) -> &[f64] {
        &self.z.as_slice()[..self.n]
    }
    fn advance_with(&mut self, u0: &[f64], um: &[f64], u1: &[f64]) {
        let (n, m) = (self.n, self.m);
        let zs = self.z.as_mut_slice();
        zs[n..n + m].copy_from_slice(u0);
        zs[n + m..n + 2 * m].copy_from_slice(um);
        zs[n + 2 * m..n + 3 * m].copy_from_slice(u1);
        self.step();
    }
    fn output_into(&mut self, u: &[f64], y: &mut [f64]) {
        let (n, m) = (self.n, self.m);
        self.z.as_mut_slice()[n..n + m].copy_from_slice(u);
        self.outputs();
        y.copy_from_slice(self.y.as_slice());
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
