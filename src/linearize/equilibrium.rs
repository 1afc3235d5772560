//! Equilibria `f(x0, u0) = 0` by damped Newton with the exact Jacobian.

use nalgebra::{DMatrix, DVector};

use super::{Linearization, ad_jacobians, check_point, linearize_at};
use crate::error::{Error, Result, check_finite};
use crate::sim::Dynamics;

/// One unknown of an equilibrium search: a state or an input the search may change. All the
/// others are held at their given values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Unknown {
    /// State `x[i]`.
    State(usize),
    /// Input `u[j]`.
    Input(usize),
}

/// Settings of the Newton search of [`equilibrium_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumOptions {
    /// Converged when `max_i |f_i| <= tolerance · max(1, max_i |f_i(guess)|)` (default
    /// `1e-12`): relative to the scale of `f` at the guess, absolute for `f` of order 1 and
    /// below. The result is then polished to rounding, and checked to be an equilibrium (see
    /// [`equilibrium`]).
    pub tolerance: f64,
    /// Newton iterations at most (default 50).
    pub max_iterations: usize,
    /// Time at which `f(t, x, u)` is evaluated (default 0).
    pub time: f64,
}

impl Default for EquilibriumOptions {
    fn default() -> Self {
        EquilibriumOptions {
            tolerance: crate::linalg::tolerance::NEWTON_TOLERANCE,
            max_iterations: 50,
            time: 0.0,
        }
    }
}

/// A solution of `f(x0, u0) = 0` and the model linearised there.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// The equilibrium state `x0`.
    pub state: Vec<f64>,
    /// The equilibrium input `u0`.
    pub input: Vec<f64>,
    /// Newton iterations taken.
    pub iterations: usize,
    /// `max_i |f_i(x0, u0)|` at the solution.
    pub residual: f64,
    /// The exact linearisation at the equilibrium (4-238).
    pub linearization: Linearization,
}

/// Solves `f(x, u) = 0` for the `unknowns` (as many as the model has states), starting from
/// `x_guess`, `u_guess` and holding every other entry at its guess, with the default
/// [`EquilibriumOptions`].
///
/// Newton's method with the exact Jacobian (AD) of `f` with respect to the unknowns, damped by
/// halving the step until `‖f‖₂` decreases. The solution found depends on the guess when there
/// are several (the maglev current `±sqrt(M g x01)`: start from a positive current).
///
/// ```
/// use dynsys::linearize::{equilibrium, Unknown};
/// use dynsys::sim::{Dynamics, Scalar};
/// /// Maglev ball (4-278 … 4-280): states (y, y', i), input e
/// struct Maglev { m: f64, g: f64, r: f64, l: f64 }
/// impl Dynamics for Maglev {
///     fn n_states(&self) -> usize { 3 }
///     fn n_inputs(&self) -> usize { 1 }
///     fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
///         dx[0] = x[1];
///         dx[1] = T::from(self.g) - x[2] * x[2] / (x[0] * self.m);
///         dx[2] = (u[0] - x[2] * self.r) / self.l;
///     }
/// }
/// let ball = Maglev { m: 0.05, g: 9.80665, r: 10.0, l: 0.5 };
/// let x01 = 0.01;   // the position is given; speed, current and voltage are found
/// let free = [Unknown::State(1), Unknown::State(2), Unknown::Input(0)];
/// let eq = equilibrium(&ball, &[x01, 0.0, 1.0], &[0.0], &free)?;
/// let i0 = (0.05 * 9.80665 * x01).sqrt();                        // (4-284)
/// assert!((eq.state[2] - i0).abs() < 1e-14);
/// assert!((eq.input[0] - 10.0 * i0).abs() < 1e-12);               // e0 = R i0
/// assert!((eq.linearization.a()[(1, 0)] - 9.80665 / x01).abs() < 1e-9); // (4-285)
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::LengthMismatch`] for wrong guess lengths or a number of unknowns other than the
/// number of states; [`Error::IndexOutOfRange`] / [`Error::Invalid`] for a bad or repeated
/// unknown; [`Error::NonFinite`] for a non-finite guess or `f`;
/// [`Error::Singular`] when the Jacobian with respect to the unknowns is (numerically)
/// singular at an iterate; [`Error::NotConverged`] when the iterations run out, no damped
/// step reduces the residual, or the point reached is no equilibrium (`|f|` small but the next
/// Newton step not negligible against the unknowns: `x' = 1/x` tends to 0 only at infinity).
pub fn equilibrium<D: Dynamics + ?Sized>(
    model: &D,
    x_guess: &[f64],
    u_guess: &[f64],
    unknowns: &[Unknown],
) -> Result<Equilibrium> {
    equilibrium_with(
        model,
        x_guess,
        u_guess,
        unknowns,
        &EquilibriumOptions::default(),
    )
}

fn residual<D: Dynamics + ?Sized>(model: &D, t: f64, x: &[f64], u: &[f64], f: &mut [f64]) {
    model.derivatives(t, x, u, f);
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// [`equilibrium`] with explicit [`EquilibriumOptions`].
///
/// # Errors
/// As [`equilibrium`]; [`Error::InvalidParameter`] for a tolerance that is not positive and
/// finite or zero iterations.
pub fn equilibrium_with<D: Dynamics + ?Sized>(
    model: &D,
    x_guess: &[f64],
    u_guess: &[f64],
    unknowns: &[Unknown],
    options: &EquilibriumOptions,
) -> Result<Equilibrium> {
    let t = options.time;
    check_point(model, t, x_guess, u_guess)?;
    crate::error::check_positive("equilibrium tolerance", options.tolerance)?;
    if options.max_iterations == 0 {
        return Err(Error::InvalidParameter {
            name: "max_iterations".into(),
            value: 0.0,
            reason: "at least one Newton iteration is needed".into(),
        });
    }
    let (n, m) = (model.n_states(), model.n_inputs());
    if unknowns.len() != n {
        return Err(Error::LengthMismatch {
            what: "unknowns of the equilibrium search (one per state equation f_i = 0)".into(),
            expected: n,
            found: unknowns.len(),
        });
    }
    for (k, uk) in unknowns.iter().enumerate() {
        match *uk {
            Unknown::State(i) if i >= n => {
                return Err(Error::IndexOutOfRange {
                    what: "unknown state".into(),
                    index: i,
                    len: n,
                });
            }
            Unknown::Input(j) if j >= m => {
                return Err(Error::IndexOutOfRange {
                    what: "unknown input".into(),
                    index: j,
                    len: m,
                });
            }
            _ => {}
        }
        if unknowns[..k].contains(uk) {
            return Err(Error::Invalid {
                what: format!("unknown {uk:?} is listed twice in the equilibrium search"),
            });
        }
    }

    let mut x = x_guess.to_vec();
    let mut u = u_guess.to_vec();
    let mut f = vec![0.0; n];
    residual(model, t, &x, &u, &mut f);
    check_finite("f(x, u) at the initial guess of the equilibrium search", &f)?;
    let mut r_inf = norm_inf(&f);
    // the tolerance relative to the scale of f (at the guess)
    let tolerance = options.tolerance * r_inf.max(1.0);
    let mut iterations = 0;
    let (mut xt, mut ut, mut ft) = (x.clone(), u.clone(), f.clone());
    while r_inf > tolerance {
        if iterations == options.max_iterations {
            return Err(Error::NotConverged {
                what: "Newton equilibrium search".into(),
                iterations,
                residual: r_inf,
            });
        }
        iterations += 1;
        let dz = newton_step(model, t, &x, &u, &f, unknowns, iterations)?;
        // damped step: halve until the 2-norm of f decreases (Armijo with c = 1e-4)
        let r2 = norm2(&f);
        let mut alpha = 1.0;
        loop {
            apply(unknowns, &x, &u, &dz, alpha, &mut xt, &mut ut);
            residual(model, t, &xt, &ut, &mut ft);
            let rt = norm2(&ft);
            if rt.is_finite()
                && rt <= (1.0 - crate::linalg::tolerance::ARMIJO_DECREASE * alpha) * r2
            {
                break;
            }
            alpha *= 0.5;
            if alpha < crate::linalg::tolerance::MIN_NEWTON_DAMPING {
                return Err(Error::NotConverged {
                    what: "Newton equilibrium search (no damped step reduces |f|)".into(),
                    iterations,
                    residual: r_inf,
                });
            }
        }
        std::mem::swap(&mut x, &mut xt);
        std::mem::swap(&mut u, &mut ut);
        std::mem::swap(&mut f, &mut ft);
        r_inf = norm_inf(&f);
    }
    // polish: full Newton steps while they still reduce the residual (at most two), so the
    // result is good to rounding and not just to the tolerance
    for _ in 0..2 {
        if r_inf == 0.0 {
            break;
        }
        let Ok(dz) = newton_step(model, t, &x, &u, &f, unknowns, iterations) else {
            break;
        };
        apply(unknowns, &x, &u, &dz, 1.0, &mut xt, &mut ut);
        residual(model, t, &xt, &ut, &mut ft);
        if norm2(&ft).partial_cmp(&norm2(&f)) != Some(std::cmp::Ordering::Less) {
            break;
        }
        std::mem::swap(&mut x, &mut xt);
        std::mem::swap(&mut u, &mut ut);
        std::mem::swap(&mut f, &mut ft);
        r_inf = norm_inf(&f);
    }
    // an equilibrium, not a point where f merely became small: the next Newton step must be
    // negligible against the unknowns (x' = 1/x "converged" at x = 4.4e12, each step doubling x)
    if r_inf > 0.0
        && let Ok(dz) = newton_step(model, t, &x, &u, &f, unknowns, iterations)
    {
        let z: Vec<f64> = unknowns
            .iter()
            .map(|uk| match *uk {
                Unknown::State(i) => x[i],
                Unknown::Input(i) => u[i],
            })
            .collect();
        let (step, scale) = (norm_inf(&dz), norm_inf(&z).max(1.0));
        if step.is_nan() || step > crate::linalg::tolerance::EQUILIBRIUM_STEP * scale {
            return Err(Error::NotConverged {
                what: format!(
                    "Newton equilibrium search: |f| = {} at the end, yet the next Newton step                      ({}) is not negligible against the unknowns ({}) — f tends to 0 without                      a root here (at infinity?), so this is no equilibrium",
                    crate::error::num(r_inf),
                    crate::error::num(step),
                    crate::error::num(scale)
                ),
                iterations,
                residual: r_inf,
            });
        }
    }
    let linearization = linearize_at(model, t, &x, &u)?;
    Ok(Equilibrium {
        state: x,
        input: u,
        iterations,
        residual: r_inf,
        linearization,
    })
}

/// `(xt, ut) = (x, u) + alpha dz` on the unknowns.
fn apply(
    unknowns: &[Unknown],
    x: &[f64],
    u: &[f64],
    dz: &[f64],
    alpha: f64,
    xt: &mut [f64],
    ut: &mut [f64],
) {
    xt.copy_from_slice(x);
    ut.copy_from_slice(u);
    for (k, uk) in unknowns.iter().enumerate() {
        match *uk {
            Unknown::State(i) => xt[i] = x[i] + alpha * dz[k],
            Unknown::Input(i) => ut[i] = u[i] + alpha * dz[k],
        }
    }
}

/// The Newton correction `dz = −J⁻¹ f` with `J` the exact Jacobian of `f` with respect to the
/// unknowns; `Singular` when `J` is numerically singular.
fn newton_step<D: Dynamics + ?Sized>(
    model: &D,
    t: f64,
    x: &[f64],
    u: &[f64],
    f: &[f64],
    unknowns: &[Unknown],
    iterations: usize,
) -> Result<Vec<f64>> {
    let n = x.len();
    let jac = ad_jacobians(model, t, x, u)?;
    let mut j = DMatrix::zeros(n, n);
    for (k, uk) in unknowns.iter().enumerate() {
        let col = match *uk {
            Unknown::State(i) => jac.a.column(i).clone_owned(),
            Unknown::Input(i) => jac.b.column(i).clone_owned(),
        };
        j.set_column(k, &col);
    }
    let svd = j.svd(true, true);
    let (smax, smin) = (svd.singular_values.max(), svd.singular_values.min());
    let threshold = smax * (n as f64) * f64::EPSILON * crate::linalg::tolerance::ROUNDING_FACTOR;
    if n > 0 && smin.partial_cmp(&threshold) != Some(std::cmp::Ordering::Greater) {
        return Err(Error::Singular {
            what: format!(
                "Jacobian of f with respect to the unknowns {unknowns:?} at iteration \
                 {iterations} (x = {x:?}, u = {u:?}; singular values from {smax:e} down to \
                 {smin:e})"
            ),
        });
    }
    let rhs = DVector::from_iterator(n, f.iter().map(|v| -v));
    let dz = svd.solve(&rhs, 0.0).map_err(|e| Error::Singular {
        what: format!("Newton step of the equilibrium search: {e}"),
    })?;
    Ok(dz.iter().copied().collect())
}
