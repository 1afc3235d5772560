//! RK4's stability region, the check of a run's step against it, and the advice: the largest
//! stable step and a step for a requested accuracy.
//!
//! One RK4 step multiplies a mode `e^{λt}` of a linear model by the stability polynomial
//! `R(hλ) = 1 + z + z²/2 + z³/6 + z⁴/24` (`z = hλ`, the degree-4 Taylor polynomial of `e^z`).
//! A mode that decays (`Re λ < 0`) or oscillates (`Re λ = 0`) in the model stays bounded in the
//! run only where `|R(hλ)| ≤ 1`: up to `h |λ| = 2.785` for a real mode, `2.828` (`2√2`) on the
//! imaginary axis, and at least `2.6155` in every direction of the left half plane (the
//! radius of the largest half disc inside the region). Beyond, the run returns numbers like
//! 1e123 for a model whose response is bounded by 1 — python-control's `lsim` is exact at any
//! step, so a user coming from it picks `dt = 1 ms` without a thought.
//!
//! **The check.** Before every run, [`Rk4::run`](super::Rk4::run) checks the model's modes —
//! for LTI models the eigenvalues of `A` (of the core's `A` at the inner step for delay
//! models), for nonlinear models those of the exact Jacobian `∂f/∂x` at the start `(x0, u(0))`
//! (num-dual) — and refuses a step that turns a stable or marginal mode unstable with
//! [`Error::UnstableStep`]: the mode, its growth per step, the largest stable step, and the
//! pointer to the exact zero-order-hold stepper, which is exact for LTI models at any step.
//! It costs a norm of the matrix when `h ‖A‖ ≤ 2.6` (every mode inside the half disc — the
//! common case, far below 2 % of a run), an eigenvalue decomposition otherwise, once per run.
//!
//! **Its limits.** A nonlinear model is checked at its start only: it may stiffen along the
//! run (the finiteness check of every step then still ends a run that overflows). Modes that
//! grow in the model are not judged (RK4's region reaches a little into the right half
//! plane, so a step may also damp a growing mode: compare with a smaller step). A Jacobian
//! that is not finite at the start (`√x` at `x = 0`) is not checked.

use nalgebra::DMatrix;
use num_complex::Complex64;

use num_dual::Dual64;

use super::nonlinear::Dynamics;
use crate::error::{Error, Result};
use crate::linalg::eigen::eigenvalues;
use crate::linalg::tolerance::{MARGINAL_MODE, STEP_GROWTH};

/// Every `z` with `Re z ≤ 0` and `|z| ≤ 2.6` lies in RK4's stability region (the largest such
/// half disc has radius 2.6155…, reached near `arg z = 123°`): a step with `h ‖A‖ ≤ 2.6` needs
/// no eigenvalues.
pub const HALF_DISC_RADIUS: f64 = 2.6;

/// RK4's region lies within `|z| < 2.9`; the scan for the first exit stops there.
const REGION_EXTENT: f64 = 3.0;

/// Scan step of the search for a mode's first exit from the region (then bisection).
const SCAN_STEP: f64 = 0.01;

/// RK4's stability polynomial `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`: one step multiplies the
/// mode `e^{λt}` by `R(hλ)`.
pub fn rk4_factor(z: Complex64) -> Complex64 {
    1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)))
}

/// The mode as the check judges it: a real part within [`MARGINAL_MODE`] of `|λ|` above 0
/// (a marginal mode blurred by rounding) counts as 0. `None` for a growing mode.
fn judged(mode: Complex64) -> Option<Complex64> {
    if mode.re <= 0.0 {
        Some(mode)
    } else if mode.re <= MARGINAL_MODE * mode.norm() {
        Some(Complex64::new(0.0, mode.im))
    } else {
        None
    }
}

/// The first `t > 0` (up to [`REGION_EXTENT`]) where `f(t)` becomes true, by a scan and a
/// bisection; `REGION_EXTENT` if never.
fn first_exit(f: impl Fn(f64) -> bool) -> f64 {
    let mut lo = 0.0;
    let mut t = SCAN_STEP;
    while t <= REGION_EXTENT {
        if f(t) {
            let mut hi = t;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if f(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return lo;
        }
        lo = t;
        t += SCAN_STEP;
    }
    REGION_EXTENT
}

/// The largest step at which the mode `λ` (decaying or marginal) stays stable under RK4: the
/// first `h` with `|R(hλ)| > 1` (beyond a growth of 1e-12, rounding). `∞` for `λ = 0` (RK4 integrates a
/// constant exactly) and for growing modes (not judged).
///
/// ```
/// use dynsys::sim::stability::largest_stable_step_of;
/// use num_complex::Complex64;
/// let h = largest_stable_step_of(Complex64::new(-1e4, 0.0));
/// assert!((h * 1e4 - 2.785293563405282).abs() < 1e-9);      // the real-axis limit
/// let h = largest_stable_step_of(Complex64::new(0.0, 100.0));
/// assert!((h * 100.0 - 8f64.sqrt()).abs() < 1e-9);           // 2√2 on the imaginary axis
/// ```
pub fn largest_stable_step_of(mode: Complex64) -> f64 {
    let Some(l) = judged(mode) else {
        return f64::INFINITY;
    };
    let r = l.norm();
    if r == 0.0 {
        return f64::INFINITY;
    }
    let dir = l / r;
    first_exit(|t| rk4_factor(dir * t).norm() > 1.0 + STEP_GROWTH) / r
}

/// The largest step at which every decaying and marginal mode of `modes` stays stable (the
/// least of [`largest_stable_step_of`]); `∞` if none limits it.
pub fn largest_stable_step_of_modes(modes: &[Complex64]) -> f64 {
    modes
        .iter()
        .map(|m| largest_stable_step_of(*m))
        .fold(f64::INFINITY, f64::min)
}

/// Relative error of the RK4 approximation of the mode over its own time scale `1/|λ|` (one
/// time constant, one radian of an oscillation), at `z = hλ`:
/// `|(R(z) e^{−z})^{1/|z|} − 1|`, about `|z|⁴ / 120`.
fn mode_error(z: Complex64) -> f64 {
    let r = z.norm();
    let w = (rk4_factor(z).ln() - z) / r;
    if w.norm() < 1e-3 {
        (w + w * w * 0.5).norm()
    } else {
        (w.exp() - 1.0).norm()
    }
}

/// The largest step at which every mode of `modes` (other than 0) is followed by RK4 to the
/// relative error `rel_tol` over its own time scale `1/|λ|` — one time constant of a real
/// mode, one radian of an oscillation (about `h |λ| ≤ (120 rel_tol)^{1/4}`) — and every
/// decaying or marginal mode stays stable. `∞` if no mode limits it. The input's own time
/// scales come on top.
///
/// # Errors
/// [`Error::InvalidParameter`] unless `1e-15 <= rel_tol < 1`.
///
/// ```
/// use dynsys::sim::stability::step_for_accuracy_of_modes;
/// use num_complex::Complex64;
/// let h = step_for_accuracy_of_modes(&[Complex64::new(-1.0, 0.0)], 1e-6)?;
/// assert!((h - (120.0 * 1e-6f64).powf(0.25)).abs() < 0.05 * h);  // the leading term
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn step_for_accuracy_of_modes(modes: &[Complex64], rel_tol: f64) -> Result<f64> {
    if !(1e-15..1.0).contains(&rel_tol) {
        return Err(Error::InvalidParameter {
            name: "relative accuracy rel_tol".into(),
            value: rel_tol,
            reason: "must be in [1e-15, 1)".into(),
        });
    }
    let mut h = largest_stable_step_of_modes(modes);
    for m in modes {
        let r = m.norm();
        if r == 0.0 || !r.is_finite() {
            continue;
        }
        let dir = m / r;
        let t = first_exit(|t| mode_error(dir * t) > rel_tol);
        h = h.min(t / r);
    }
    Ok(h)
}

/// Checks the step `h` of a run against the modes of `m` (the matrix whose eigenvalues they
/// are: `A`, or the Jacobian at the start): a norm first, the eigenvalues only when
/// `h min(‖m‖₁, ‖m‖∞) > 2.6`; an eigenvalue iteration that fails leaves the run unchecked.
///
/// # Errors
/// [`Error::UnstableStep`] for the first decaying or marginal mode with `|R(hλ)| > 1`.
pub(crate) fn check_step(h: f64, m: &DMatrix<f64>) -> Result<()> {
    let n = m.nrows();
    if n == 0 || !h.is_finite() || h <= 0.0 {
        return Ok(());
    }
    let (mut col, mut row) = (0.0f64, vec![0.0f64; n]);
    for j in 0..n {
        let mut c = 0.0;
        for (i, r) in row.iter_mut().enumerate() {
            let a = m[(i, j)].abs();
            c += a;
            *r += a;
        }
        col = col.max(c);
    }
    let row = row.iter().fold(0.0f64, |a, &b| a.max(b));
    if h * col.min(row) <= HALF_DISC_RADIUS {
        return Ok(());
    }
    let Ok(modes) = eigenvalues(m) else {
        return Ok(());
    };
    for mode in &modes {
        let Some(l) = judged(*mode) else { continue };
        let growth = rk4_factor(l * h).norm();
        if growth > 1.0 + STEP_GROWTH {
            return Err(Error::UnstableStep {
                step: h,
                mode: *mode,
                growth,
                largest_stable_step: largest_stable_step_of_modes(&modes),
            });
        }
    }
    Ok(())
}

pub(crate) use super::plumbing::ModesMatrix;

/// The exact Jacobian `∂f/∂x` of a nonlinear model at `(t, x, u)` (forward-mode AD, one
/// direction at a time); `None` if an entry is not finite.
pub(crate) fn jacobian<D: Dynamics + ?Sized>(
    model: &D,
    t: f64,
    x: &[f64],
    u: &[f64],
) -> Option<DMatrix<f64>> {
    let n = x.len();
    let mut xd: Vec<Dual64> = x.iter().map(|&v| Dual64::new(v, 0.0)).collect();
    let ud: Vec<Dual64> = u.iter().map(|&v| Dual64::new(v, 0.0)).collect();
    let mut f = vec![Dual64::new(0.0, 0.0); n];
    let mut j = DMatrix::zeros(n, n);
    for k in 0..n {
        xd[k].eps = 1.0;
        model.derivatives(t, &xd, &ud, &mut f);
        for i in 0..n {
            j[(i, k)] = f[i].eps;
        }
        xd[k].eps = 0.0;
    }
    j.iter().all(|v| v.is_finite()).then_some(j)
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn region_limits() {
        // the real-axis and imaginary-axis limits, and the half disc
        assert!(
            (largest_stable_step_of(Complex64::new(-1.0, 0.0)) - 2.785293563405282).abs() < 1e-9
        );
        assert!((largest_stable_step_of(Complex64::new(0.0, -1.0)) - 8f64.sqrt()).abs() < 1e-9);
        let worst = (0..=2000)
            .map(|k| {
                let th = std::f64::consts::FRAC_PI_2 * (1.0 + k as f64 / 2000.0);
                largest_stable_step_of(Complex64::from_polar(1.0, th))
            })
            .fold(f64::INFINITY, f64::min);
        assert!(worst > HALF_DISC_RADIUS && worst < 2.62, "{worst}");
        assert_eq!(
            largest_stable_step_of(Complex64::new(0.0, 0.0)),
            f64::INFINITY
        );
        assert_eq!(
            largest_stable_step_of(Complex64::new(1.0, 0.0)),
            f64::INFINITY
        );
        // a marginal mode blurred by rounding is marginal
        let blurred = Complex64::new(1e-15, 10.0);
        assert!((largest_stable_step_of(blurred) * 10.0 - 8f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn the_check_refuses_the_issues_step() {
        // x' = −1e4 x + 1e4 u with h = 1e-3: R(−10) = 291 per step
        let a = DMatrix::from_element(1, 1, -1e4);
        match check_step(1e-3, &a) {
            Err(Error::UnstableStep {
                growth,
                largest_stable_step,
                ..
            }) => {
                assert!((growth - 291.0).abs() < 1e-9, "{growth}"); // R(−10) = 1 − 10 + 50 − 166.7 + 416.7
                assert!((largest_stable_step - 2.785293563405282e-4).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert!(check_step(2.7e-4, &a).is_ok());
        // an integrator never limits the step
        assert!(check_step(1e6, &DMatrix::zeros(2, 2)).is_ok());
    }

    #[test]
    fn accuracy_step_meets_its_tolerance() {
        for tol in [1e-3, 1e-8, 1e-12] {
            let h = step_for_accuracy_of_modes(&[Complex64::new(-2.0, 0.0)], tol).unwrap();
            let e = mode_error(Complex64::new(-2.0 * h, 0.0));
            assert!(e <= tol && e > 0.5 * tol, "{tol}: {e}");
        }
        assert!(step_for_accuracy_of_modes(&[], 0.0).is_err());
    }
}
