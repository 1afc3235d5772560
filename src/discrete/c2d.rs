//! `c2d`: sampling a continuous-time model (the formulas of scipy's `cont2discrete`, which
//! python-control's `sample` calls, and python-control's matched pole-zero mapping).

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::C2d;
use crate::error::{Error, Result, check_positive};
use crate::linalg::condition::invert_checked;
use crate::linalg::eigen::eigenvalues;
use crate::linalg::expm::expm;
use crate::linalg::tolerance::rounding_bound;
use crate::lti::TimeDomain;
use crate::poly::Poly;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// `e^{M}` for `M` scaled by the sample time (or step) `ts`, or the error saying it overflows.
fn exp_or_err(m: &DMatrix<f64>, ts: f64) -> Result<DMatrix<f64>> {
    expm(m).ok_or_else(|| Error::InvalidParameter {
        name: "sample time Ts (or step h)".into(),
        value: ts,
        reason: "e^{A Ts} (or the hold's block exponential) overflows f64: an unstable model \
                 sampled too slowly, or entries too large"
            .into(),
    })
}

/// `(Φ, Γ)` of the zero-order hold with step `h`: `Φ = e^{A h}`, `Γ = ∫₀ʰ e^{A s} ds B`, the
/// blocks of `e^{[[A, B], [0, 0]] h}`.
///
/// # Errors
/// [`Error::InvalidParameter`] if the exponential overflows.
pub(crate) fn zoh_blocks(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    h: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let (n, m) = (a.nrows(), b.ncols());
    let mut em = DMatrix::zeros(n + m, n + m);
    em.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    em.view_mut((0, n), (n, m)).copy_from(&(b * h));
    let e = exp_or_err(&em, h)?;
    Ok((
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    ))
}

/// `(Φ, Γ, Γ1)` of the first-order hold with step `h`: with `u` linear from `u0` at `t` to
/// `u1` at `t + h`, `x(t + h) = Φ x(t) + (Γ − Γ1) u0 + Γ1 u1`, where `Γ = ∫₀ʰ e^{A s} ds B` and
/// `Γ1 = ∫₀ʰ e^{A s} (1 − s/h) ds B` — the blocks (1,1), (1,2), (1,3) of
/// `e^{[[A h, B h, 0], [0, 0, I], [0, 0, 0]]}` (scipy's `ms11`, `ms12`, `ms13`).
///
/// # Errors
/// [`Error::InvalidParameter`] if the exponential overflows.
pub(crate) fn foh_blocks(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    h: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
    let (n, m) = (a.nrows(), b.ncols());
    let mut em = DMatrix::zeros(n + 2 * m, n + 2 * m);
    em.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    em.view_mut((0, n), (n, m)).copy_from(&(b * h));
    em.view_mut((n, n + m), (m, m))
        .copy_from(&DMatrix::identity(m, m));
    let e = exp_or_err(&em, h)?;
    Ok((
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
        e.view((0, n + m), (n, m)).into_owned(),
    ))
}

/// Checks that `model` is continuous-time, for `c2d`.
fn check_continuous(domain: TimeDomain) -> Result<()> {
    if domain.is_discrete() {
        return Err(Error::Invalid {
            what: format!("c2d samples a continuous-time model; this one is {domain} already"),
        });
    }
    Ok(())
}

/// The step `Ts` of a Tustin transform prewarped at `omega`: `2 tan(ω Ts / 2) / ω`.
///
/// # Errors
/// [`Error::InvalidParameter`] unless `0 < omega < π / Ts`.
pub(super) fn prewarped_step(ts: f64, omega: f64) -> Result<f64> {
    let nyquist = std::f64::consts::PI / ts;
    if !(omega.is_finite() && omega > 0.0 && omega < nyquist) {
        return Err(Error::InvalidParameter {
            name: "prewarp frequency".into(),
            value: omega,
            reason: format!(
                "must be positive and below the Nyquist frequency π / Ts = {nyquist} rad/s"
            ),
        });
    }
    Ok(2.0 * (omega * ts / 2.0).tan() / omega)
}

/// scipy's generalised bilinear transform with weight `alpha` and step `t`:
/// `I − α t A` inverted, `Φ = (I − α t A)⁻¹ (I + (1 − α) t A)`, `Γ = (I − α t A)⁻¹ t B`,
/// `C' = C (I − α t A)⁻¹`, `D' = D + α C Γ`.
fn gbt(model: &StateSpace, t: f64, alpha: f64) -> Result<[DMatrix<f64>; 4]> {
    let n = model.n_states();
    let (a, b, c, d) = (model.a(), model.b(), model.c(), model.d());
    let eye = DMatrix::<f64>::identity(n, n);
    let ima = &eye - a * (alpha * t);
    let inv = invert_checked(ima).ok_or_else(|| Error::Singular {
        what: format!(
            "I − α Ts A in c2d (α = {alpha}, Ts = {t}: a pole at s = 1 / (α Ts) maps to z = ∞)"
        ),
    })?;
    let ad = &inv * (&eye + a * ((1.0 - alpha) * t));
    let bd = &inv * b * t;
    let cd = c * &inv;
    let dd = d + c * &bd * alpha;
    Ok([ad, bd, cd, dd])
}

/// The weight α and step of a method of the bilinear family, `None` for the others.
///
/// # Errors
/// As [`prewarped_step`]; [`Error::InvalidParameter`] for `alpha` outside [0, 1].
pub(super) fn bilinear_family(method: C2d, ts: f64) -> Result<Option<(f64, f64)>> {
    Ok(match method {
        C2d::Tustin => Some((0.5, ts)),
        C2d::TustinPrewarp { omega } => Some((0.5, prewarped_step(ts, omega)?)),
        C2d::ForwardEuler => Some((0.0, ts)),
        C2d::BackwardEuler => Some((1.0, ts)),
        C2d::Gbt { alpha } => {
            check_alpha(alpha)?;
            Some((alpha, ts))
        }
        _ => None,
    })
}

/// Refuses a weight of the generalised bilinear transform outside [0, 1].
fn check_alpha(alpha: f64) -> Result<()> {
    if !(0.0..=1.0).contains(&alpha) {
        return Err(Error::InvalidParameter {
            name: "alpha of the generalised bilinear transform".into(),
            value: alpha,
            reason: "must be in [0, 1]".into(),
        });
    }
    Ok(())
}

/// A transfer function through the generalised bilinear transform by substitution:
/// `s = (z − 1) / q(z)` with `q(z) = t (α z + 1 − α)`, numerator and denominator multiplied by
/// `q^n` (`n` the larger degree): `Σ_k c_k (z − 1)^k q^{n−k}` for each polynomial
/// `Σ_k c_k s^k`. The same transfer function as through the state-space formulas, computed
/// from the coefficients directly: no cancellation between a small direct feedthrough and the
/// rest (the state-space route loses digits in `D + α C Γ` when a fast-sampled model's
/// numerator is small).
pub(super) fn bilinear_tf(
    g: &TransferFunction,
    ts: f64,
    alpha: f64,
    t: f64,
) -> Result<TransferFunction> {
    let n = g.num().degree().max(g.den().degree());
    let r = Poly::new(&[1.0, -1.0])?;
    let q = Poly::new(&[t * alpha, t * (1.0 - alpha)])?;
    // r^k and q^k for k = 0..=n
    let powers = |p: &Poly| {
        let mut v = vec![Poly::constant(1.0)];
        for k in 1..=n {
            let next = &v[k - 1] * p;
            v.push(next);
        }
        v
    };
    let (rp, qp) = (powers(&r), powers(&q));
    let map = |p: &Poly| {
        let mut acc = Poly::zero();
        for k in 0..=p.degree() {
            let c = p.coeff(k);
            if c != 0.0 {
                acc = &acc + &(&rp[k] * &qp[n - k]).scale(c);
            }
        }
        acc
    };
    let (num, den) = (map(g.num()), map(g.den()));
    // a pole at s = 1 / (α Ts) goes to z = ∞: the z^n coefficient of the denominator,
    // (α Ts)^n D(1 / (α Ts)), vanishes (to rounding) — the singular I − α Ts A of the
    // state-space route
    let size = den.coeffs().iter().fold(0.0f64, |m, c| m.max(c.abs()));
    let lost = den.is_zero()
        || (g.is_proper()
            && (den.degree() < n || den.leading().abs() <= rounding_bound(n.max(1), size)));
    if lost {
        return Err(Error::Singular {
            what: format!(
                "I − α Ts A in c2d (α = {alpha}, Ts = {t}: a pole at s = 1 / (α Ts) maps to z = ∞)"
            ),
        });
    }
    Ok(TransferFunction::from_polys(num, den)?.in_domain(TimeDomain::discrete(ts)?))
}

impl StateSpace {
    /// The model sampled with sample time `ts` by `method` (see the
    /// [module docs](crate::discrete) for the methods): a discrete-time `StateSpace`, the same
    /// realisation python-control's `sample` (scipy's `cont2discrete`) returns.
    ///
    /// The holds keep the state (`x[k] = x(k Ts)`) and `C`, `D`, except the first-order hold,
    /// whose state is scipy's `x[k] − Γ1 u[k]`; the bilinear transforms keep neither.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a sample time that is not finite and positive, a
    /// prewarp frequency outside `(0, π / Ts)`, `alpha` outside [0, 1], or an exponential that
    /// overflows; [`Error::Invalid`] for a model already discrete; [`Error::Singular`] if a bilinear transform meets a pole at `s = 1 / (α Ts)`;
    /// [`Error::Invalid`] also for impulse invariance of a model with `D ≠ 0` or the matched
    /// mapping of a MIMO model (it maps the poles and zeros of one transfer function).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// use nalgebra::dmatrix;
    /// // the double integrator at Ts = 0.5 s: Φ = [[1, Ts], [0, 1]], Γ = [Ts²/2, Ts]
    /// let g = StateSpace::new(dmatrix![0.0, 1.0; 0.0, 0.0], dmatrix![0.0; 1.0],
    ///     dmatrix![1.0, 0.0], dmatrix![0.0])?;
    /// let d = g.c2d(0.5, C2d::Zoh)?;
    /// approx::assert_relative_eq!(d.a(), &dmatrix![1.0, 0.5; 0.0, 1.0], epsilon = 1e-15);
    /// approx::assert_relative_eq!(d.b(), &dmatrix![0.125; 0.5], epsilon = 1e-15);
    /// assert!(g.c2d(0.5, C2d::TustinPrewarp { omega: 7.0 }).is_err());   // π/Ts = 6.28 rad/s
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn c2d(&self, ts: f64, method: C2d) -> Result<StateSpace> {
        check_positive("sample time Ts", ts)?;
        check_continuous(self.domain())?;
        let (a, b, c, d) = (self.a(), self.b(), self.c(), self.d());
        let [ad, bd, cd, dd] = match method {
            C2d::Zoh => {
                let (phi, gamma) = zoh_blocks(a, b, ts)?;
                [phi, gamma, c.clone(), d.clone()]
            }
            C2d::Foh => {
                let (phi, gamma, gamma1) = foh_blocks(a, b, ts)?;
                let bd = &gamma - &gamma1 + &phi * &gamma1;
                let dd = d + c * &gamma1;
                [phi, bd, c.clone(), dd]
            }
            C2d::Impulse => {
                if let Some(k) = d.iter().position(|&v| v != 0.0) {
                    let (i, j) = (k % d.nrows(), k / d.nrows());
                    return Err(Error::Invalid {
                        what: format!(
                            "impulse invariance samples an impulse response, which has no \
                             value at t = 0 with a direct feedthrough: D[({i}, {j})] = {} \
                             (strictly proper models only)",
                            d[(i, j)]
                        ),
                    });
                }
                let phi = exp_or_err(&(a * ts), ts)?;
                let bd = &phi * b * ts;
                let dd = c * b * ts;
                [phi, bd, c.clone(), dd]
            }
            C2d::Tustin
            | C2d::TustinPrewarp { .. }
            | C2d::ForwardEuler
            | C2d::BackwardEuler
            | C2d::Gbt { .. } => {
                let (alpha, t) = bilinear_family(method, ts)?.unwrap_or((0.5, ts));
                gbt(self, t, alpha)?
            }
            C2d::Matched => {
                if self.n_inputs() != 1 || self.n_outputs() != 1 {
                    return Err(Error::Invalid {
                        what: format!(
                            "the matched pole-zero mapping is for SISO models; this one has \
                             {} outputs and {} inputs",
                            self.n_outputs(),
                            self.n_inputs()
                        ),
                    });
                }
                let g = matched(&self.transfer_function(0, 0)?, ts)?;
                return g.to_state_space();
            }
        };
        StateSpace::new_discrete(ad, bd, cd, dd, ts)
    }
}

/// The companion matrix of `p` (first row `−p_1/p_0 … −p_n/p_0`, ones below the diagonal),
/// whose eigenvalues are the roots of `p`.
fn companion(p: &Poly) -> Result<DMatrix<f64>> {
    let n = p.degree();
    let c = p.coeffs();
    let mut a = DMatrix::zeros(n, n);
    for j in 0..n {
        a[(0, j)] = -c[j + 1] / c[0];
    }
    for i in 1..n {
        a[(i, i - 1)] = 1.0;
    }
    if !a.iter().all(|v| v.is_finite()) {
        return Err(Error::Invalid {
            what: format!("roots of {p}: dividing by the leading coefficient overflows"),
        });
    }
    Ok(a)
}

/// The roots of `p` mapped by `z = e^{s Ts}`: the eigenvalues of its companion matrix
/// (balanced real Schur form, backward stable as a set), mapped. A cluster such as the triple
/// pole of `(s + 1)³` keeps its symmetric functions — the coefficients of the mapped
/// polynomial `Π (z − e^{s_i Ts})` — to rounding, where roots polished one by one (good to
/// `ε^{1/3}` each) move them by 2e-6.
fn mapped_roots(p: &Poly, ts: f64) -> Result<Vec<Complex64>> {
    if p.degree() == 0 {
        return Ok(Vec::new());
    }
    Ok(eigenvalues(&companion(p)?)?
        .iter()
        .map(|r| (r * ts).exp())
        .collect())
}

/// `det ∫₀^Ts e^{A s} ds` for the companion matrix `A` of `p` (1 for a constant): with
/// `e^{A Ts} − I = A ∫₀^Ts e^{A s} ds`, this gives `Π (1 − e^{s_i Ts}) = (p(0)/p_0) · det(…)`
/// without the cancellation of `1 − e^{s_i Ts}` for `|s_i| Ts ≪ 1`.
fn det_integral(p: &Poly, ts: f64) -> Result<f64> {
    let n = p.degree();
    if n == 0 {
        return Ok(1.0);
    }
    let (_, psi) = zoh_blocks(&companion(p)?, &DMatrix::identity(n, n), ts)?;
    Ok(psi.determinant())
}

/// python-control's matched pole-zero mapping (`_c2d_matched`): poles and zeros by
/// `z = e^{s Ts}` (no zeros added at `z = −1` for the zeros at infinity), the gain chosen so
/// that the dc gains agree. With poles or zeros at `s = 0` (where python-control's gain is
/// NaN) the gain matches the low-frequency asymptote instead: with `G(s) = s^{−k} G0(s)`,
/// `G0(0)` finite and non-zero, `Gd(z) = ((z − 1) / Ts)^{−k} Gd0(z)` with `Gd0(1) = G0(0)`
/// (the same `|G|` as `ω → 0` on both sides).
///
/// With `N = s^{k_N} N1`, `D = s^{k_D} D1` (leading coefficients `b0`, `a0`) that gain is
/// `K = Ts^{k_D − k_N} (b0 / a0) det Ψ_{D1} / det Ψ_{N1}`, `Ψ_P = ∫₀^Ts e^{A_P s} ds` of the
/// companion matrix of `P` ([`det_integral`]) — no root enters it, and no difference
/// `1 − e^{s Ts}`.
pub(super) fn matched(g: &TransferFunction, ts: f64) -> Result<TransferFunction> {
    check_positive("sample time Ts", ts)?;
    g.check()?;
    check_continuous(g.domain())?;
    if g.num().is_zero() {
        return TransferFunction::new_discrete(&[0.0], &[1.0], ts);
    }
    let (kn, kd) = (g.num().zeros_at_origin(), g.den().zeros_at_origin());
    let (n1, d1) = (g.num().shift_down(kn), g.den().shift_down(kd));
    let k = ts.powi(kd as i32 - kn as i32) * (n1.leading() / d1.leading()) * det_integral(&d1, ts)?
        / det_integral(&n1, ts)?;
    let one = Complex64::new(1.0, 0.0);
    let mut zeros = mapped_roots(&n1, ts)?;
    zeros.extend(std::iter::repeat_n(one, kn));
    let mut poles = mapped_roots(&d1, ts)?;
    poles.extend(std::iter::repeat_n(one, kd));
    let num = Poly::from_roots(&zeros)?.scale(k);
    let den = Poly::from_roots(&poles)?;
    if !(num.is_finite() && den.is_finite() && k != 0.0) {
        return Err(Error::InvalidParameter {
            name: "sample time Ts".into(),
            value: ts,
            reason: "the matched mapping z = e^{s Ts} overflows f64".into(),
        });
    }
    Ok(TransferFunction::from_polys(num, den)?.in_domain(TimeDomain::discrete(ts)?))
}
