//! Nonlinear state equations `dx/dt = f(t, x, u)` (4-229), written once, generic over the
//! scalar so the same code runs with `f64` for simulation and with dual numbers for exact
//! Jacobians (see [`linearize`](crate::linearize)).

use num_dual::DualNum;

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
