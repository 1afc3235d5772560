//! Nonlinear state equations `dx/dt = f(t, x, u)` (4-229), written once, generic over the
//! scalar so the same code runs with `f64` for simulation and with dual numbers for exact
//! Jacobians (see [`linearize`](crate::linearize)).

use super::driver::{Stepper, drive, first_non_finite};
use super::grid::Grid;
use super::input::Input;
use super::kernel::{Stages, apply, stages};
use super::plumbing::Sink;
pub use super::scalar::Scalar;
use crate::error::Result;
use crate::ss::StateSpace;

/// A nonlinear model `dx/dt = f(t, x, u)`, `y = g(t, x, u)` (the chapter's (4-229)).
///
/// Implement [`derivatives`](Dynamics::derivatives) once, generic over [`Scalar`]; write
/// constants as `T::from(c)` and use the methods of num-dual's `DualNum` (`sin`, `exp`, `powi`,
/// `sqrt`, …). The default output is the whole state.
///
/// ```
/// use dynsys::sim::{Dynamics, Scalar};
/// /// The pendulum theta'' + (g/l) sin theta = 0 (4-252), states (theta, theta').
/// struct Pendulum { g_over_l: f64 }
/// impl Dynamics for Pendulum {
///     fn n_states(&self) -> usize { 2 }
///     fn n_inputs(&self) -> usize { 0 }
///     fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
///         dx[0] = x[1];
///         dx[1] = -(x[0].sin() * self.g_over_l);
///     }
/// }
/// let p = Pendulum { g_over_l: 9.81 };
/// let mut dx = [0.0; 2];
/// p.derivatives(0.0, &[0.1, 0.0], &[], &mut dx);
/// assert!((dx[1] + 9.81 * 0.1f64.sin()).abs() < 1e-15);
/// ```
pub trait Dynamics {
    /// Number of states n (length of `x` and `dx`).
    fn n_states(&self) -> usize;
    /// Number of inputs m (length of `u`).
    fn n_inputs(&self) -> usize;
    /// Number of outputs p (length of `y`); the default is n (y = x).
    fn n_outputs(&self) -> usize {
        self.n_states()
    }
    /// Writes `f(t, x, u)` into `dx`. Slices have exactly the lengths above.
    fn derivatives<T: Scalar>(&self, t: f64, x: &[T], u: &[T], dx: &mut [T]);
    /// Writes `g(t, x, u)` into `y`; the default copies the state. A model with more outputs
    /// than states must implement it: the default writes NaN into the outputs beyond the
    /// states, and a run ends with an error naming the output.
    fn outputs<T: Scalar>(&self, t: f64, x: &[T], u: &[T], y: &mut [T]) {
        let _ = (t, u);
        let k = x.len().min(y.len());
        y[..k].copy_from_slice(&x[..k]);
        for v in &mut y[k..] {
            *v = T::from(f64::NAN);
        }
    }
}

/// An LTI model seen as a [`Dynamics`] model (`f = A x + B u`, `g = C x + D u`), so it runs
/// through the general four-stage RK4 path instead of the LTI fast path, or is linearised by
/// the tools of [`linearize`](crate::linearize) — useful to check one against the other.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::sim::AsDynamics;
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let sim = Rk4::new(1e-3)?;
/// let fast = sim.step_response(&g, 0, 1.0)?;
/// let general = sim.run(&AsDynamics(&g), &StepInput::unit(), &[0.0], 1.0, Record::all())?;
/// assert!((fast.output(0)[1000] - general.output(0)[1000]).abs() < 1e-13); // to rounding
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct AsDynamics<'a>(pub &'a StateSpace);

impl Dynamics for AsDynamics<'_> {
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    fn n_inputs(&self) -> usize {
        self.0.n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.0.n_outputs()
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        affine(self.0.a(), self.0.b(), x, u, dx);
    }
    fn outputs<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], y: &mut [T]) {
        affine(self.0.c(), self.0.d(), x, u, y);
    }
}

/// `out = P x + Q u` over any scalar.
fn affine<T: Scalar>(
    p: &nalgebra::DMatrix<f64>,
    q: &nalgebra::DMatrix<f64>,
    x: &[T],
    u: &[T],
    out: &mut [T],
) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = T::from(0.0);
        for (j, xj) in x.iter().enumerate() {
            acc += *xj * p[(i, j)];
        }
        for (j, uj) in u.iter().enumerate() {
            acc += *uj * q[(i, j)];
        }
        *o = acc;
    }
}

/// Scratch space of one RK4 step of an `n`-state model (the four stages and a trial state),
/// made once and reused so stepping allocates nothing. `T` is the scalar (`f64`, or a dual
/// number to differentiate a step).
#[derive(Debug, Clone, PartialEq)]
pub struct Rk4Work<T = f64> {
    pub(crate) k: Vec<T>,
    pub(crate) n: usize,
}

impl<T: Scalar> Rk4Work<T> {
    /// Scratch space for models with `n` states (5 n values). A size beyond
    /// [`MAX_STORED_VALUES`](crate::limits::MAX_STORED_VALUES), or one the machine cannot
    /// allocate, gives an empty work space that [`Rk4::step`](super::Rk4::step) refuses with
    /// an error (no panic, no abort).
    pub fn new(n: usize) -> Rk4Work<T> {
        let k = n
            .checked_mul(5)
            .filter(|&len| len <= crate::limits::MAX_STORED_VALUES)
            .and_then(|len| {
                let mut v = Vec::new();
                v.try_reserve_exact(len).ok()?;
                v.resize(len, T::from(0.0));
                Some(v)
            })
            .unwrap_or_default();
        Rk4Work { k, n }
    }
    /// The number of states it was made for.
    pub fn n_states(&self) -> usize {
        self.n
    }
}

/// Largest number of states run with stack arrays (sizes known at compile time).
const MAX_FIXED_N: usize = 6;
/// Inputs are sampled into fixed-size arrays up to this many, a heap buffer (made once) above.
const MAX_FIXED_M: usize = 2;

/// Runs a nonlinear model on `grid` (dimensions already validated, x0 finite).
pub(crate) fn run<D: Dynamics + ?Sized, I: Input + ?Sized, S: Sink>(
    model: &D,
    input: &I,
    x0: &[f64],
    grid: &Grid,
    sink: &mut S,
) -> Result<()> {
    let n = model.n_states();
    macro_rules! fixed {
        ($($nn:literal),*) => {
            match n {
                $( $nn => {
                    let mut x = [0.0; $nn];
                    x.copy_from_slice(x0);
                    run_with(model, input, grid, sink, x, [[0.0; $nn]; 5])
                } )*
                _ => run_with(model, input, grid, sink, x0.to_vec(), vec![0.0; 5 * n]),
            }
        };
    }
    const _: () = assert!(MAX_FIXED_N == 6);
    fixed!(1, 2, 3, 4, 5, 6)
}

/// Chooses the input buffers — fixed-size arrays for up to [`MAX_FIXED_M`] inputs (their
/// length known at compile time, so sampling and copying them costs a few moves), a `Vec`
/// (made once) above — and drives the stepper.
fn run_with<D, I, S, X, W>(
    model: &D,
    input: &I,
    grid: &Grid,
    sink: &mut S,
    x: X,
    work: W,
) -> Result<()>
where
    D: Dynamics + ?Sized,
    I: Input + ?Sized,
    S: Sink,
    X: AsRef<[f64]> + AsMut<[f64]>,
    W: Work,
{
    let y = vec![0.0; model.n_outputs()];
    macro_rules! with_u {
        ($u:expr) => {
            drive(
                &mut Nonlinear {
                    model,
                    x,
                    work,
                    y,
                    u: $u,
                },
                input,
                grid,
                sink,
            )
        };
    }
    const _: () = assert!(MAX_FIXED_M == 2);
    match model.n_inputs() {
        0 => with_u!([[0.0; 0]; 3]),
        1 => with_u!([[0.0; 1]; 3]),
        2 => with_u!([[0.0; 2]; 3]),
        m => with_u!([vec![0.0; m], vec![0.0; m], vec![0.0; m]]),
    }
}

/// Storage of the four stages and the trial state: stack arrays or one `Vec` of 5 n.
trait Work {
    fn stages(&mut self, n: usize) -> Stages<'_, f64>;
}

impl<const N: usize> Work for [[f64; N]; 5] {
    #[inline(always)]
    fn stages(&mut self, _n: usize) -> Stages<'_, f64> {
        let [k1, k2, k3, k4, tmp] = self;
        Stages {
            k1,
            k2,
            k3,
            k4,
            tmp,
        }
    }
}

impl Work for Vec<f64> {
    #[inline(always)]
    fn stages(&mut self, n: usize) -> Stages<'_, f64> {
        Stages::split(self, n)
    }
}

/// The nonlinear stepper: the RK4 stages of [`Dynamics::derivatives`]. `X` holds the state,
/// `W` the stages, `u` the input samples at the start, middle and end of a step (fixed-size
/// arrays for few inputs).
struct Nonlinear<'a, D: ?Sized, X, W, U> {
    model: &'a D,
    x: X,
    work: W,
    y: Vec<f64>,
    u: [U; 3],
}

impl<D, X, W, U> Stepper for Nonlinear<'_, D, X, W, U>
where
    D: Dynamics + ?Sized,
    X: AsRef<[f64]> + AsMut<[f64]>,
    W: Work,
    U: AsRef<[f64]> + AsMut<[f64]>,
{
    #[inline(always)]
    fn begin<I: Input + ?Sized>(&mut self, input: &I, t0: f64) {
        input.eval(t0, self.u[0].as_mut());
    }
    #[inline(always)]
    fn advance<I: Input + ?Sized>(&mut self, input: &I, t: f64, tm: f64, t1: f64, dt: f64) {
        let [u0, um, u1] = &mut self.u;
        input.eval(tm, um.as_mut());
        input.eval(t1, u1.as_mut());
        let x = self.x.as_mut();
        let mut s = self.work.stages(x.len());
        let model = self.model;
        stages(
            |t, x, u, dx| model.derivatives(t, x, u, dx),
            t,
            dt,
            x,
            u0.as_ref(),
            um.as_ref(),
            u1.as_ref(),
            &mut s,
        );
        apply(x, dt, &s);
        u0.as_mut().copy_from_slice(u1.as_ref());
    }
    #[inline(always)]
    fn first_non_finite(&self) -> Option<usize> {
        first_non_finite(self.x.as_ref())
    }
    #[inline(always)]
    fn record<S: Sink>(&mut self, sink: &mut S, t: f64) {
        let x = self.x.as_ref();
        self.model.outputs(t, x, self.u[0].as_ref(), &mut self.y);
        sink.record(t, x, &self.y);
    }
}
