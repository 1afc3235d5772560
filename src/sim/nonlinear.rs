//! Nonlinear state equations `dx/dt = f(t, x, u)` (4-229), written once, generic over the
//! scalar so the same code runs with `f64` for simulation and with dual numbers for exact
//! Jacobians (see [`linearize`](crate::linearize)).

use num_dual::DualNum;

use super::input::Input;
use super::{Grid, Sink, diverged};
use crate::error::{Error, Result};
use crate::ss::StateSpace;

/// The scalars a [`Dynamics`] model is evaluated with: `f64` for simulation, num-dual's dual
/// numbers (`Dual64`, `Dual2_64`, `HyperDual64`, `DualSVec64<N>`, …) for exact derivatives.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}

impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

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
    /// Writes `g(t, x, u)` into `y`; the default copies the state.
    fn outputs<T: Scalar>(&self, t: f64, x: &[T], u: &[T], y: &mut [T]) {
        let _ = (t, u);
        y.copy_from_slice(&x[..y.len()]);
    }
}

/// An LTI model is a (linear) nonlinear model too: `f = A x + B u`, `g = C x + D u`.
impl Dynamics for StateSpace {
    fn n_states(&self) -> usize {
        StateSpace::n_states(self)
    }
    fn n_inputs(&self) -> usize {
        StateSpace::n_inputs(self)
    }
    fn n_outputs(&self) -> usize {
        StateSpace::n_outputs(self)
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        let (a, b) = (self.a(), self.b());
        for (i, dxi) in dx.iter_mut().enumerate() {
            let mut acc = T::from(0.0);
            for (j, xj) in x.iter().enumerate() {
                acc += *xj * a[(i, j)];
            }
            for (j, uj) in u.iter().enumerate() {
                acc += *uj * b[(i, j)];
            }
            *dxi = acc;
        }
    }
    fn outputs<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], y: &mut [T]) {
        let (c, d) = (self.c(), self.d());
        for (i, yi) in y.iter_mut().enumerate() {
            let mut acc = T::from(0.0);
            for (j, xj) in x.iter().enumerate() {
                acc += *xj * c[(i, j)];
            }
            for (j, uj) in u.iter().enumerate() {
                acc += *uj * d[(i, j)];
            }
            *yi = acc;
        }
    }
}

/// Scratch space of one RK4 step of an `n`-state model (the four stages and a trial state),
/// made once and reused so stepping allocates nothing. `T` is the scalar (`f64`, or a dual
/// number to differentiate a step).
#[derive(Debug, Clone, PartialEq)]
pub struct Rk4Work<T = f64> {
    k: Vec<T>,
    n: usize,
}

impl<T: Scalar> Rk4Work<T> {
    /// Scratch space for models with `n` states.
    pub fn new(n: usize) -> Rk4Work<T> {
        Rk4Work {
            k: vec![T::from(0.0); 5 * n],
            n,
        }
    }
    /// The number of states it was made for.
    pub fn n_states(&self) -> usize {
        self.n
    }
}

/// One classic RK4 step in place, no checks (lengths: `x`, `k1..k4`, `tmp` = n).
///
/// Operation order (relied on by code that reproduces a run step by step):
/// `tmp = x + k1·(h/2)`, `tmp = x + k2·(h/2)`, `tmp = x + k3·h`,
/// `x = x + (k1 + k2·2 + k3·2 + k4)·(h/6)`; stage times `t`, `t + h/2`, `t + h/2`, `t + h`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn rk4_step_raw<D: Dynamics + ?Sized, T: Scalar>(
    model: &D,
    t: f64,
    h: f64,
    x: &mut [T],
    u0: &[T],
    um: &[T],
    u1: &[T],
    k1: &mut [T],
    k2: &mut [T],
    k3: &mut [T],
    k4: &mut [T],
    tmp: &mut [T],
) {
    let n = x.len();
    let hh = 0.5 * h;
    let tm = t + hh;
    model.derivatives(t, x, u0, k1);
    for i in 0..n {
        tmp[i] = x[i] + k1[i] * hh;
    }
    model.derivatives(tm, tmp, um, k2);
    for i in 0..n {
        tmp[i] = x[i] + k2[i] * hh;
    }
    model.derivatives(tm, tmp, um, k3);
    for i in 0..n {
        tmp[i] = x[i] + k3[i] * h;
    }
    model.derivatives(t + h, tmp, u1, k4);
    let h6 = h / 6.0;
    for i in 0..n {
        x[i] += (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * h6;
    }
}

impl crate::sim::Rk4 {
    /// One classic RK4 step of `dx/dt = f(t, x, u)` from `(t, x)` with step `h`, in place:
    /// `x ← x + h/6 (k1 + 2 k2 + 2 k3 + k4)` with
    /// `k1 = f(t, x, u0)`, `k2 = f(t + h/2, x + h/2 k1, um)`, `k3 = f(t + h/2, x + h/2 k2, um)`,
    /// `k4 = f(t + h, x + h k3, u1)` — `f` is called exactly 4 times.
    ///
    /// The building block of every nonlinear run of [`Rk4`](crate::sim::Rk4) (with `f64`, the
    /// same operations in the same order, so stepping by hand on the run's grid —
    /// `t_k = `[`Grid::time`](crate::sim::Grid::time)`(k)`, `h = `[`Grid::dt`](crate::sim::Grid::dt)
    /// — reproduces a run bit for bit), public for code that steps a model itself (e.g.
    /// feeding delayed inputs from a history buffer) and generic over [`Scalar`] so a step can
    /// be differentiated with dual numbers. It does not check that the new state is finite.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `x`, `work` or an input slice does not fit the model.
    ///
    /// ```
    /// use dynsys::sim::{Dynamics, Rk4, Rk4Work, Scalar};
    /// /// dx/dt = t^3: RK4 integrates it exactly.
    /// struct Cubic;
    /// impl Dynamics for Cubic {
    ///     fn n_states(&self) -> usize { 1 }
    ///     fn n_inputs(&self) -> usize { 0 }
    ///     fn derivatives<T: Scalar>(&self, t: f64, _x: &[T], _u: &[T], dx: &mut [T]) {
    ///         dx[0] = T::from(t * t * t);
    ///     }
    /// }
    /// let mut x = [0.0];
    /// let mut work = Rk4Work::new(1);
    /// Rk4::step_dynamics(&Cubic, 0.0, 2.0, &mut x, &[], &[], &[], &mut work)?;
    /// assert_eq!(x[0], 4.0); // 2^4 / 4
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn step_dynamics<D: Dynamics + ?Sized, T: Scalar>(
        model: &D,
        t: f64,
        h: f64,
        x: &mut [T],
        u0: &[T],
        um: &[T],
        u1: &[T],
        work: &mut Rk4Work<T>,
    ) -> Result<()> {
        let (n, m) = (model.n_states(), model.n_inputs());
        for (what, len, want) in [
            ("state x", x.len(), n),
            ("work space (Rk4Work::new(n))", work.n, n),
            ("input u0", u0.len(), m),
            ("input um", um.len(), m),
            ("input u1", u1.len(), m),
        ] {
            if len != want {
                return Err(Error::DimensionMismatch {
                    what: what.into(),
                    expected: (want, 1),
                    found: (len, 1),
                });
            }
        }
        let (k1, rest) = work.k.split_at_mut(n);
        let (k2, rest) = rest.split_at_mut(n);
        let (k3, rest) = rest.split_at_mut(n);
        let (k4, tmp) = rest.split_at_mut(n);
        rk4_step_raw(model, t, h, x, u0, um, u1, k1, k2, k3, k4, tmp);
        Ok(())
    }
}

/// Largest number of states run with stack arrays (sizes known at compile time).
const MAX_FIXED_N: usize = 6;
/// Inputs are sampled into stack buffers up to this many, heap buffers (made once) above.
const MAX_STACK_M: usize = 8;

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
                $( $nn => run_fixed::<$nn, D, I, S>(model, input, x0, grid, sink), )*
                _ => run_dyn(model, input, x0, grid, sink),
            }
        };
    }
    const _: () = assert!(MAX_FIXED_N == 6);
    fixed!(1, 2, 3, 4, 5, 6)
}

fn run_fixed<const N: usize, D: Dynamics + ?Sized, I: Input + ?Sized, S: Sink>(
    model: &D,
    input: &I,
    x0: &[f64],
    grid: &Grid,
    sink: &mut S,
) -> Result<()> {
    let mut x = [0.0; N];
    x.copy_from_slice(x0);
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) =
        ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
    let m = model.n_inputs();
    let mut y = vec![0.0; model.n_outputs()];
    if m <= MAX_STACK_M {
        let mut u = [[0.0; MAX_STACK_M]; 3];
        let [u0, um, u1] = &mut u;
        nl_loop(
            model,
            input,
            grid,
            sink,
            &mut x,
            &mut k1,
            &mut k2,
            &mut k3,
            &mut k4,
            &mut tmp,
            &mut u0[..m],
            &mut um[..m],
            &mut u1[..m],
            &mut y,
        )
    } else {
        let mut u = vec![0.0; 3 * m];
        let (u0, rest) = u.split_at_mut(m);
        let (um, u1) = rest.split_at_mut(m);
        nl_loop(
            model, input, grid, sink, &mut x, &mut k1, &mut k2, &mut k3, &mut k4, &mut tmp, u0, um,
            u1, &mut y,
        )
    }
}

fn run_dyn<D: Dynamics + ?Sized, I: Input + ?Sized, S: Sink>(
    model: &D,
    input: &I,
    x0: &[f64],
    grid: &Grid,
    sink: &mut S,
) -> Result<()> {
    let (n, m) = (model.n_states(), model.n_inputs());
    let mut buf = vec![0.0; 6 * n + 3 * m + model.n_outputs()];
    let (x, rest) = buf.split_at_mut(n);
    x.copy_from_slice(x0);
    let (k1, rest) = rest.split_at_mut(n);
    let (k2, rest) = rest.split_at_mut(n);
    let (k3, rest) = rest.split_at_mut(n);
    let (k4, rest) = rest.split_at_mut(n);
    let (tmp, rest) = rest.split_at_mut(n);
    let (u0, rest) = rest.split_at_mut(m);
    let (um, rest) = rest.split_at_mut(m);
    let (u1, y) = rest.split_at_mut(m);
    nl_loop(
        model, input, grid, sink, x, k1, k2, k3, k4, tmp, u0, um, u1, y,
    )
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn nl_loop<D: Dynamics + ?Sized, I: Input + ?Sized, S: Sink>(
    model: &D,
    input: &I,
    grid: &Grid,
    sink: &mut S,
    x: &mut [f64],
    k1: &mut [f64],
    k2: &mut [f64],
    k3: &mut [f64],
    k4: &mut [f64],
    tmp: &mut [f64],
    u0: &mut [f64],
    um: &mut [f64],
    u1: &mut [f64],
    y: &mut [f64],
) -> Result<()> {
    let (t0, n_steps, dt) = (grid.t0, grid.n_steps, grid.dt());
    input.eval(t0, u0);
    model.outputs(t0, x, u0, y);
    sink.record(t0, x, y);
    let every = sink.every();
    let mut countdown = every;
    for k in 0..n_steps {
        let t = t0 + k as f64 * dt;
        let t1 = if k + 1 == n_steps {
            grid.t_end
        } else {
            t0 + (k + 1) as f64 * dt
        };
        input.eval(t + 0.5 * dt, um);
        input.eval(t1, u1);
        rk4_step_raw(model, t, dt, x, u0, um, u1, k1, k2, k3, k4, tmp);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(diverged(t1, k + 1, x));
        }
        u0.copy_from_slice(u1);
        countdown -= 1;
        if countdown == 0 || k + 1 == n_steps {
            model.outputs(t1, x, u0, y);
            sink.record(t1, x, y);
            countdown = every;
        }
    }
    Ok(())
}
