//! Central finite differences, for models available only as plain `f64` closures, and the check
//! of exact (AD) Jacobians against them.

use nalgebra::DMatrix;

use super::{Linearization, check_matrix, check_point};
use crate::error::{Result, check_finite};
use crate::sim::Dynamics;
use crate::ss::StateSpace;

/// The relative step of the central differences: `h = ∛ε · (1 + |x|)` with `ε` the machine
/// epsilon (`∛ε ≈ 6.06e-6`).
///
/// It balances the truncation error `h² |f'''| / 6` against the rounding error `ε |f| / h` of
/// `(f(x + h) − f(x − h)) / (2h)`, so the derivative is good to about `ε^(2/3) ≈ 4e-11`
/// relative for smooth, well-scaled `f`.
///
/// ```
/// let h = dynsys::linearize::central_difference_step(0.0);
/// assert!((h - f64::EPSILON.cbrt()).abs() < 1e-20);
/// assert!((dynsys::linearize::central_difference_step(-9.0) - 10.0 * h).abs() < 1e-18);
/// ```
pub fn central_difference_step(x: f64) -> f64 {
    f64::EPSILON.cbrt() * (1.0 + x.abs())
}

/// `A ≈ ∂f/∂x`, `B ≈ ∂f/∂u` and `f(x0, u0)` by central differences.
fn fd_jacobians<F>(f: &F, x0: &[f64], u0: &[f64]) -> Result<(DMatrix<f64>, DMatrix<f64>, Vec<f64>)>
where
    F: Fn(&[f64], &[f64], &mut [f64]) + ?Sized,
{
    let (n, m) = (x0.len(), u0.len());
    let mut f0 = vec![0.0; n];
    f(x0, u0, &mut f0);
    check_finite(
        "f(x0, u0) (the state derivative at the operating point)",
        &f0,
    )?;
    let mut x = x0.to_vec();
    let mut u = u0.to_vec();
    let mut fp = vec![0.0; n];
    let mut fm = vec![0.0; n];
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, m);
    for j in 0..n + m {
        let v = if j < n { x0[j] } else { u0[j - n] };
        let h = central_difference_step(v);
        // evaluate at representable points and divide by their true distance
        let (vp, vm) = (v + h, v - h);
        let set = |x: &mut Vec<f64>, u: &mut Vec<f64>, w: f64| {
            if j < n {
                x[j] = w;
            } else {
                u[j - n] = w;
            }
        };
        set(&mut x, &mut u, vp);
        f(&x, &u, &mut fp);
        set(&mut x, &mut u, vm);
        f(&x, &u, &mut fm);
        set(&mut x, &mut u, v);
        let which = if j < n { "x" } else { "u" };
        let k = if j < n { j } else { j - n };
        check_finite(&format!("f at {which}[{k}] + h (central difference)"), &fp)?;
        check_finite(&format!("f at {which}[{k}] - h (central difference)"), &fm)?;
        for i in 0..n {
            let dij = (fp[i] - fm[i]) / (vp - vm);
            if j < n {
                a[(i, j)] = dij;
            } else {
                b[(i, j - n)] = dij;
            }
        }
    }
    check_matrix("finite-difference A ≈ ∂f/∂x", &a)?;
    check_matrix("finite-difference B ≈ ∂f/∂u", &b)?;
    Ok((a, b, f0))
}

/// Linearises a model given only as a plain `f64` closure `f(x, u, dx)` (writing
/// `dx = f(x, u)`, `dx.len() == x0.len()`) by central differences with the relative step
/// [`central_difference_step`]: `∂f/∂v ≈ (f(v + h) − f(v − h)) / (2h)`, `2 (n + m) + 1`
/// evaluations. The outputs are the states (`C* = I`, `D* = 0`).
///
/// Prefer [`linearize`](super::linearize) (exact) for models written against
/// [`Dynamics`]; this is for code you cannot make generic.
///
/// ```
/// use dynsys::linearize::linearize_numeric;
/// // (4-230), (4-231) as a plain closure, at x0 = (1, 2), r0 = 0
/// let f = |x: &[f64], r: &[f64], dx: &mut [f64]| {
///     dx[0] = x[0] + x[1] * x[1];
///     dx[1] = x[0] + r[0];
/// };
/// let lin = linearize_numeric(f, &[1.0, 2.0], &[0.0])?;
/// assert!((lin.a()[(0, 1)] - 4.0).abs() < 1e-9);   // ∂f1/∂x2 = 2 x2
/// assert_eq!(lin.drift(), &[5.0, 1.0]);             // not an equilibrium
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::NonFinite`](crate::Error::NonFinite) for a non-finite `x0`/`u0` or a non-finite
/// value of `f` at or next to the point; [`Error::NonFiniteEntry`](crate::Error::NonFiniteEntry)
/// for a non-finite difference quotient (naming the matrix, row and column).
pub fn linearize_numeric<F>(f: F, x0: &[f64], u0: &[f64]) -> Result<Linearization>
where
    F: Fn(&[f64], &[f64], &mut [f64]),
{
    check_finite("operating state x0", x0)?;
    check_finite("operating input u0", u0)?;
    let (a, b, f0) = fd_jacobians(&f, x0, u0)?;
    let n = x0.len();
    let m = u0.len();
    let system = StateSpace::new(a, b, DMatrix::identity(n, n), DMatrix::zeros(n, m))?;
    Ok(Linearization {
        system,
        t: 0.0,
        x0: x0.to_vec(),
        u0: u0.to_vec(),
        drift: f0,
        y0: x0.to_vec(),
    })
}

/// One Jacobian entry where the exact and the numeric Jacobian differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mismatch {
    /// `'A'` (∂f/∂x) or `'B'` (∂f/∂u).
    pub matrix: char,
    /// Row (which `f_i`).
    pub row: usize,
    /// Column (which state or input).
    pub col: usize,
    /// The exact (AD) value.
    pub exact: f64,
    /// The central-difference value.
    pub numeric: f64,
}

impl Mismatch {
    /// `|numeric − exact|`.
    pub fn abs_error(&self) -> f64 {
        (self.numeric - self.exact).abs()
    }
    /// `|numeric − exact| / (1 + |exact|)`: relative for large entries, absolute for small.
    pub fn scaled_error(&self) -> f64 {
        self.abs_error() / (1.0 + self.exact.abs())
    }
}

/// The result of [`check_jacobians`]: both Jacobians and the largest mismatch.
#[derive(Debug, Clone, PartialEq)]
pub struct JacobianCheck {
    /// The exact linearisation (AD).
    pub exact: Linearization,
    /// Central-difference `A ≈ ∂f/∂x`.
    pub numeric_a: DMatrix<f64>,
    /// Central-difference `B ≈ ∂f/∂u`.
    pub numeric_b: DMatrix<f64>,
    /// The entry with the largest [`Mismatch::scaled_error`] (`None` for a model without
    /// states).
    pub worst: Option<Mismatch>,
    /// Largest `|numeric − exact|` over all entries of A and B.
    pub max_abs_error: f64,
}

impl JacobianCheck {
    /// Largest scaled error `|numeric − exact| / (1 + |exact|)` (0 without entries).
    pub fn max_scaled_error(&self) -> f64 {
        self.worst.map_or(0.0, |w| w.scaled_error())
    }
    /// True if the largest scaled error is at most `tol`.
    pub fn agrees(&self, tol: f64) -> bool {
        self.max_scaled_error() <= tol
    }
}

/// Check mode: computes the exact Jacobians of `model` at `(x0, u0)` (time 0) by AD and
/// by central differences of its `f64` evaluation, and reports the largest mismatch.
///
/// A large mismatch means the model is not smooth at the point (a kink such as `|x|`), the
/// generic code does something the `f64` code does not, or the model is badly scaled.
///
/// ```
/// use dynsys::linearize::check_jacobians;
/// use dynsys::sim::{Dynamics, Scalar};
/// /// saturation, 4-S1 … 4-S3: x1' = x2, x2' = (1 - e^{-K|x1|}) sgn x1
/// struct Saturation { k: f64 }
/// impl Dynamics for Saturation {
///     fn n_states(&self) -> usize { 2 }
///     fn n_inputs(&self) -> usize { 0 }
///     fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], _u: &[T], dx: &mut [T]) {
///         dx[0] = x[1];
///         dx[1] = (-(x[0].abs() * self.k)).exp_m1() * (-x[0].signum());
///     }
/// }
/// let check = check_jacobians(&Saturation { k: 2.0 }, &[0.3, 0.0], &[])?;
/// assert!(check.agrees(1e-9));
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// As [`linearize`](super::linearize) and [`linearize_numeric`].
pub fn check_jacobians<D: Dynamics + ?Sized>(
    model: &D,
    x0: &[f64],
    u0: &[f64],
) -> Result<JacobianCheck> {
    check_point(model, 0.0, x0, u0)?;
    let exact = super::linearize(model, x0, u0)?;
    let n = model.n_states();
    let f = |x: &[f64], u: &[f64], dx: &mut [f64]| model.derivatives(0.0, x, u, dx);
    let (na, nb, _) = fd_jacobians(&f, x0, u0)?;
    let mut worst: Option<Mismatch> = None;
    let mut max_abs_error: f64 = 0.0;
    for (name, ex, nu) in [('A', exact.a(), &na), ('B', exact.b(), &nb)] {
        for i in 0..n {
            for j in 0..ex.ncols() {
                let mm = Mismatch {
                    matrix: name,
                    row: i,
                    col: j,
                    exact: ex[(i, j)],
                    numeric: nu[(i, j)],
                };
                max_abs_error = max_abs_error.max(mm.abs_error());
                if worst.is_none_or(|w| mm.scaled_error() > w.scaled_error()) {
                    worst = Some(mm);
                }
            }
        }
    }
    Ok(JacobianCheck {
        exact,
        numeric_a: na,
        numeric_b: nb,
        worst,
        max_abs_error,
    })
}
