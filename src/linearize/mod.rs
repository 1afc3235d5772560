//! Linearisation of nonlinear models (4-225 … 4-240): exact Jacobians by forward-mode automatic
//! differentiation, finite differences for plain closures, Taylor coefficients of a scalar
//! function, equilibria by Newton's method, linear time-varying models along a trajectory, and a
//! linear-versus-nonlinear comparison.
//!
//! ## The chapter's recipe
//! A nonlinear state equation `dx/dt = f(x, r)` (4-229) expanded in a Taylor series about an
//! operating point `(x0, r0)` and cut after the first-order terms (4-232) gives
//!
//! ```text
//! dx/dt ≈ f(x0, r0) + A* (x − x0) + B* (r − r0),   A* = ∂f/∂x (4-239),  B* = ∂f/∂r (4-240).
//! ```
//!
//! When `x0(t)` is the solution for the nominal input `r0(t)`, `f(x0, r0) = dx0/dt` (4-236) and
//! the deviations obey `Δẋ = A* Δx + B* Δr` (4-238). At an **equilibrium** `f(x0, r0) = 0` and
//! `(A*, B*)` is an LTI model. Elsewhere the constant term `f(x0, r0)` — the *drift* — does not
//! vanish: the state moves away from `x0` even with `Δx = Δr = 0`, and the linear model only
//! describes the deviation from that moving solution. [`linearize`] reports it
//! ([`Linearization::drift`]) rather than hiding it.
//!
//! ## What lives here
//! | task | item |
//! |---|---|
//! | `A*, B*` (and `C*, D*` of the outputs) at a point, exact (4-239, 4-240) | [`linearize`], [`linearize_at`] |
//! | the same by central differences, for plain `f64` closures | [`linearize_numeric`] |
//! | AD versus finite differences, the largest mismatch | [`check_jacobians`] |
//! | Taylor coefficients `c_0 … c_3` of a scalar `f` (4-225 … 4-228) | [`taylor`], [`Taylor`] |
//! | equilibria `f(x0, r0) = 0` for chosen unknowns (4-284) | [`equilibrium`], [`Unknown`] |
//! | along a nominal trajectory: `A*(t)`, `B*(t)` (4-275) and RK4-step Jacobians | [`linearize_trajectory`], [`Ltv`] |
//! | one RK4 step written over any [`Scalar`](crate::sim::Scalar) | [`Rk4::step`](crate::sim::Rk4::step) |
//! | where the linear model stops matching the nonlinear one | [`compare_linear`] |
//!
//! Models are written once against [`Dynamics`]; the Jacobians come from evaluating the same
//! code with num-dual's `Dual64`, one direction per evaluation (`n + m` evaluations), and are
//! exact to rounding — no step size to choose.
//!
//! ```
//! use dynsys::linearize::linearize;
//! use dynsys::sim::{Dynamics, Scalar};
//! /// (4-230), (4-231): x1' = x1 + x2^2, x2' = x1 + r
//! struct Example;
//! impl Dynamics for Example {
//!     fn n_states(&self) -> usize { 2 }
//!     fn n_inputs(&self) -> usize { 1 }
//!     fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
//!         dx[0] = x[0] + x[1] * x[1];
//!         dx[1] = x[0] + u[0];
//!     }
//! }
//! let lin = linearize(&Example, &[-4.0, 2.0], &[4.0])?;      // an equilibrium
//! assert_eq!(lin.a().as_slice(), &[1.0, 1.0, 4.0, 0.0]);       // column-major [[1, 4], [1, 0]]
//! assert_eq!(lin.b().as_slice(), &[0.0, 1.0]);
//! assert!(lin.is_equilibrium(0.0));
//! # Ok::<(), dynsys::Error>(())
//! ```

mod compare;
mod equilibrium;
mod numeric;
mod taylor;
mod trajectory;

pub use compare::{LinearComparison, compare_linear};
pub use equilibrium::{Equilibrium, EquilibriumOptions, Unknown, equilibrium, equilibrium_with};
pub use numeric::{
    JacobianCheck, Mismatch, central_difference_step, check_jacobians, linearize_numeric,
};
pub use taylor::{Taylor, taylor};
pub use trajectory::{Ltv, TrajectoryLinearization, linearize_trajectory};

use nalgebra::DMatrix;
use num_dual::Dual64;

#[cfg(doc)]
use crate::error::Error;
use crate::error::{Result, check_finite};
use crate::sim::Dynamics;
use crate::ss::StateSpace;

/// A model linearised at an operating point `(t, x0, u0)`: the LTI model
/// `Δẋ = A* Δx + B* Δu`, `Δy = C* Δx + D* Δu` (4-238), together with the operating point, the
/// drift `f(t, x0, u0)` and the output there `g(t, x0, u0)`.
///
/// The full first-order model about a point that is not an equilibrium is affine:
/// `dx/dt ≈ f(x0, u0) + A* Δx + B* Δu` (4-232); see [`predict_derivative`](Self::predict_derivative).
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    system: StateSpace,
    t: f64,
    x0: Vec<f64>,
    u0: Vec<f64>,
    drift: Vec<f64>,
    y0: Vec<f64>,
}

impl Linearization {
    /// The LTI model `(A*, B*, C*, D*)` of the deviations.
    pub fn state_space(&self) -> &StateSpace {
        &self.system
    }
    /// The LTI model, by value.
    pub fn into_state_space(self) -> StateSpace {
        self.system
    }
    /// `A* = ∂f/∂x` at the operating point (4-239), n×n.
    pub fn a(&self) -> &DMatrix<f64> {
        self.system.a()
    }
    /// `B* = ∂f/∂u` at the operating point (4-240), n×m.
    pub fn b(&self) -> &DMatrix<f64> {
        self.system.b()
    }
    /// `C* = ∂g/∂x` of the outputs (the identity for the default output `y = x`), p×n.
    pub fn c(&self) -> &DMatrix<f64> {
        self.system.c()
    }
    /// `D* = ∂g/∂u` of the outputs, p×m.
    pub fn d(&self) -> &DMatrix<f64> {
        self.system.d()
    }
    /// The time the model was evaluated at.
    pub fn time(&self) -> f64 {
        self.t
    }
    /// The operating state `x0`.
    pub fn operating_state(&self) -> &[f64] {
        &self.x0
    }
    /// The operating input `u0`.
    pub fn operating_input(&self) -> &[f64] {
        &self.u0
    }
    /// The output at the operating point, `g(t, x0, u0)`.
    pub fn operating_output(&self) -> &[f64] {
        &self.y0
    }
    /// The drift `f(t, x0, u0)`: zero at an equilibrium. Where it is not zero, the operating
    /// point is not a rest point — the nonlinear state leaves `x0` at this rate even without a
    /// perturbation, and `(A*, B*)` describes deviations from that moving solution (4-236).
    pub fn drift(&self) -> &[f64] {
        &self.drift
    }
    /// Largest `|f_i(t, x0, u0)|`.
    pub fn drift_norm(&self) -> f64 {
        self.drift.iter().fold(0.0, |m, v| m.max(v.abs()))
    }
    /// True if every `|f_i(t, x0, u0)| <= tol`.
    pub fn is_equilibrium(&self, tol: f64) -> bool {
        self.drift_norm() <= tol
    }
    /// The first-order prediction of `dx/dt` at `(x, u)`:
    /// `f(x0, u0) + A* (x − x0) + B* (u − u0)` (4-232).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] for wrong lengths of `x` or `u`.
    pub fn predict_derivative(&self, x: &[f64], u: &[f64]) -> Result<Vec<f64>> {
        check_len("state x", x.len(), self.x0.len())?;
        check_len("input u", u.len(), self.u0.len())?;
        let (a, b) = (self.a(), self.b());
        Ok((0..self.x0.len())
            .map(|i| {
                let mut v = self.drift[i];
                for j in 0..x.len() {
                    v += a[(i, j)] * (x[j] - self.x0[j]);
                }
                for j in 0..u.len() {
                    v += b[(i, j)] * (u[j] - self.u0[j]);
                }
                v
            })
            .collect())
    }
}

/// Linearises `model` at `(x0, u0)` at time 0: exact `A* = ∂f/∂x` (4-239), `B* = ∂f/∂u`
/// (4-240), and `C* = ∂g/∂x`, `D* = ∂g/∂u` of its outputs, by forward-mode automatic
/// differentiation (num-dual's `Dual64`, one seeded direction per evaluation).
///
/// The point need not be an equilibrium: the drift `f(x0, u0)` is reported by
/// [`Linearization::drift`]. Linearising a [`StateSpace`] returns it unchanged.
///
/// ```
/// use dynsys::linearize::linearize;
/// use dynsys::sim::{Dynamics, Scalar};
/// /// pendulum (4-253): x1' = x2, x2' = -(g/l) sin x1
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
/// let down = linearize(&p, &[0.0, 0.0], &[])?;                 // (4-256), a = -g/l (4-257)
/// assert_eq!(down.a()[(1, 0)], -9.81);
/// let up = linearize(&p, &[std::f64::consts::PI, 0.0], &[])?;  // inverted: a = +g/l
/// assert!((up.a()[(1, 0)] - 9.81).abs() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::LengthMismatch`] if `x0` or `u0` does not have the model's length;
/// [`Error::NonFinite`] for a non-finite `x0`/`u0`, a non-finite `f(x0, u0)` or `g(x0, u0)`
/// (e.g. `1/x` at `x = 0`); [`Error::NonFiniteEntry`] for a non-finite Jacobian entry (e.g.
/// `sqrt(x²)` at `x = 0`), naming the matrix, row and column.
pub fn linearize<D: Dynamics + ?Sized>(model: &D, x0: &[f64], u0: &[f64]) -> Result<Linearization> {
    linearize_at(model, 0.0, x0, u0)
}

/// [`linearize`] at time `t` (for models whose `f` depends on time).
///
/// # Errors
/// As [`linearize`]; [`Error::NonFinite`] for a non-finite `t`.
pub fn linearize_at<D: Dynamics + ?Sized>(
    model: &D,
    t: f64,
    x0: &[f64],
    u0: &[f64],
) -> Result<Linearization> {
    let j = ad_jacobians(model, t, x0, u0)?;
    let system = StateSpace::new(j.a, j.b, j.c, j.d)?;
    Ok(Linearization {
        system,
        t,
        x0: x0.to_vec(),
        u0: u0.to_vec(),
        drift: j.f0,
        y0: j.y0,
    })
}

/// Jacobians of `f` and `g` and their values at one point.
pub(crate) struct Jacobians {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    pub f0: Vec<f64>,
    pub y0: Vec<f64>,
}

pub(crate) fn check_len(what: &str, found: usize, expected: usize) -> Result<()> {
    crate::error::check_length(
        &format!("{what} (length must equal the model's)"),
        found,
        expected,
    )
}

/// Checks lengths and finiteness of an operating point.
pub(crate) fn check_point<D: Dynamics + ?Sized>(
    model: &D,
    t: f64,
    x0: &[f64],
    u0: &[f64],
) -> Result<()> {
    check_len("operating state x0", x0.len(), model.n_states())?;
    check_len("operating input u0", u0.len(), model.n_inputs())?;
    check_finite("time t", &[t])?;
    check_finite("operating state x0", x0)?;
    check_finite("operating input u0", u0)
}

/// Errors on the first non-finite entry of a matrix, naming matrix, row and column.
pub(crate) fn check_matrix(name: &str, m: &DMatrix<f64>) -> Result<()> {
    crate::error::check_finite_matrix(name, m)
}

/// Exact Jacobians by forward-mode AD, one direction at a time.
pub(crate) fn ad_jacobians<D: Dynamics + ?Sized>(
    model: &D,
    t: f64,
    x0: &[f64],
    u0: &[f64],
) -> Result<Jacobians> {
    check_point(model, t, x0, u0)?;
    let (n, m, p) = (model.n_states(), model.n_inputs(), model.n_outputs());
    let mut f0 = vec![0.0; n];
    model.derivatives(t, x0, u0, &mut f0);
    check_finite(
        "f(t, x0, u0) (the state derivative at the operating point)",
        &f0,
    )?;
    let mut y0 = vec![0.0; p];
    model.outputs(t, x0, u0, &mut y0);
    check_finite("g(t, x0, u0) (the output at the operating point)", &y0)?;

    let mut xd: Vec<Dual64> = x0.iter().map(|&v| Dual64::new(v, 0.0)).collect();
    let mut ud: Vec<Dual64> = u0.iter().map(|&v| Dual64::new(v, 0.0)).collect();
    let mut fd = vec![Dual64::new(0.0, 0.0); n];
    let mut yd = vec![Dual64::new(0.0, 0.0); p];
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, m);
    let mut c = DMatrix::zeros(p, n);
    let mut d = DMatrix::zeros(p, m);
    for j in 0..n + m {
        if j < n {
            xd[j].eps = 1.0;
        } else {
            ud[j - n].eps = 1.0;
        }
        model.derivatives(t, &xd, &ud, &mut fd);
        model.outputs(t, &xd, &ud, &mut yd);
        for i in 0..n {
            if j < n {
                a[(i, j)] = fd[i].eps;
            } else {
                b[(i, j - n)] = fd[i].eps;
            }
        }
        for i in 0..p {
            if j < n {
                c[(i, j)] = yd[i].eps;
            } else {
                d[(i, j - n)] = yd[i].eps;
            }
        }
        if j < n {
            xd[j].eps = 0.0;
        } else {
            ud[j - n].eps = 0.0;
        }
    }
    check_matrix("Jacobian A* = ∂f/∂x (4-239)", &a)?;
    check_matrix("Jacobian B* = ∂f/∂u (4-240)", &b)?;
    check_matrix("output Jacobian C* = ∂g/∂x", &c)?;
    check_matrix("output Jacobian D* = ∂g/∂u", &d)?;
    Ok(Jacobians { a, b, c, d, f0, y0 })
}
