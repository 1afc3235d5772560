//! `d2c`: the continuous-time model of a sampled one — the inverse of the zero-order hold (a
//! matrix logarithm) and of Tustin's transform.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::c2d::prewarped_step;
use super::{C2d, D2c};
use crate::error::{Error, Result};
use crate::linalg::condition::invert_checked;
use crate::linalg::expm::logm;
use crate::linalg::tolerance::rounding_bound;
use crate::lti::TimeDomain;
use crate::poly::Poly;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

impl StateSpace {
    /// The continuous-time model of this discrete one by `method`: for [`D2c::Zoh`] the model
    /// whose zero-order-hold sampling at this sample time is this model (`A = log(Φ) / Ts`,
    /// `B` from the logarithm of `[[Φ, Γ], [0, I]]`), for [`D2c::Tustin`] the inverse bilinear
    /// transform `A = (2/Ts)(Φ + I)⁻¹(Φ − I)`, `B = (2/Ts)(Φ + I)⁻¹ Γ`,
    /// `C = 2 C_d (Φ + I)⁻¹`, `D = D_d − C Γ / 2` (the inverse of scipy's formulas, so
    /// `d2c(c2d(g))` returns `g`'s own realisation).
    ///
    /// The logarithm is the principal one: a model sampled slower than twice its fastest
    /// oscillation (`|Im s| Ts ≥ π`) comes back with that oscillation aliased below the
    /// Nyquist frequency — as with MATLAB's `d2c`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a continuous-time model; for `Zoh`,
    /// [`Error::Invalid`] naming a pole at `z = 0` or on the negative real axis (no real
    /// logarithm: no continuous model samples to it with a hold); for Tustin,
    /// [`Error::Singular`] for a pole at `z = −1` (it maps to `s = ∞`);
    /// [`Error::InvalidParameter`] for a prewarp frequency outside `(0, π / Ts)`;
    /// [`Error::NotConverged`] if the logarithm's iteration fails.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[4.0], &[1.0, 1.2, 4.0])?.to_state_space()?;
    /// let back = g.c2d(0.05, C2d::Zoh)?.d2c(D2c::Zoh)?;
    /// approx::assert_relative_eq!(back.a(), g.a(), max_relative = 1e-12, epsilon = 1e-12);
    /// approx::assert_relative_eq!(back.b(), g.b(), max_relative = 1e-12, epsilon = 1e-12);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn d2c(&self, method: D2c) -> Result<StateSpace> {
        let ts = match self.domain() {
            TimeDomain::Discrete { ts } => ts,
            TimeDomain::Continuous => {
                return Err(Error::Invalid {
                    what: "d2c brings a discrete-time model to continuous time; this one is \
                           continuous-time already"
                        .into(),
                });
            }
        };
        let [a, b, c, d] = match method {
            D2c::Zoh => inverse_zoh(self, ts)?,
            D2c::Tustin => inverse_tustin(self, ts)?,
            D2c::TustinPrewarp { omega } => inverse_tustin(self, prewarped_step(ts, omega)?)?,
        };
        StateSpace::new(a, b, c, d)
    }
}

/// `A`, `B` from the logarithm of `[[Φ, Γ], [0, I]]` divided by `Ts`; `C`, `D` unchanged.
fn inverse_zoh(model: &StateSpace, ts: f64) -> Result<[DMatrix<f64>; 4]> {
    let (n, m) = (model.n_states(), model.n_inputs());
    let phi = model.a();
    let scale = phi.norm().max(1.0);
    for z in model.poles()? {
        check_loggable(z, n, scale)?;
    }
    let mut em = DMatrix::<f64>::identity(n + m, n + m);
    em.view_mut((0, 0), (n, n)).copy_from(phi);
    em.view_mut((0, n), (n, m)).copy_from(model.b());
    let l = logm(&em).ok_or_else(|| Error::NotConverged {
        what: "matrix logarithm of d2c (inverse scaling and squaring)".into(),
        iterations: 0,
        residual: f64::NAN,
    })? / ts;
    Ok([
        l.view((0, 0), (n, n)).into_owned(),
        l.view((0, n), (n, m)).into_owned(),
        model.c().clone(),
        model.d().clone(),
    ])
}

/// The inverse of scipy's bilinear transform with step `t` (see [`StateSpace::d2c`]).
fn inverse_tustin(model: &StateSpace, t: f64) -> Result<[DMatrix<f64>; 4]> {
    let n = model.n_states();
    let (phi, gamma, cd, dd) = (model.a(), model.b(), model.c(), model.d());
    let eye = DMatrix::<f64>::identity(n, n);
    let inv = invert_checked(phi + &eye).ok_or_else(|| Error::Singular {
        what: "Φ + I in Tustin's d2c (a pole at z = −1 maps to s = ∞)".into(),
    })?;
    let a = &inv * (phi - &eye) * (2.0 / t);
    let b = &inv * gamma * (2.0 / t);
    let c = cd * &inv * 2.0;
    let d = dd - &c * gamma * 0.5;
    Ok([a, b, c, d])
}

/// Two poles closer than `1e-3` of the larger magnitude (or of 1) count as a cluster: the
/// modal form of [`zoh_tf`] needs residues `N(z_i) / D'(z_i)`, which lose a digit per decade
/// of that separation.
const MODAL_SEPARATION: f64 = 1e-3;

/// `d2c` of a transfer function by `method`.
///
/// Tustin (with or without prewarping) by substitution: `z = (1 + s t/2) / (1 − s t/2)`,
/// numerator and denominator multiplied by `(1 − s t/2)^n`. The zero-order hold through a
/// realisation: the controllable canonical one, and for simple poles also the real modal one
/// (a block per real pole or complex pair, its logarithm block by block in closed form) —
/// the one whose own sampling reproduces `g` more closely is kept.
pub(super) fn tf_d2c(g: &TransferFunction, method: D2c) -> Result<TransferFunction> {
    g.check()?;
    let ts = match g.domain() {
        TimeDomain::Discrete { ts } => ts,
        TimeDomain::Continuous => return g.to_state_space()?.d2c(method)?.transfer_function(0, 0),
    };
    match method {
        D2c::Tustin => inverse_bilinear(g, ts),
        D2c::TustinPrewarp { omega } => inverse_bilinear(g, prewarped_step(ts, omega)?),
        D2c::Zoh => {
            let canonical = g.to_state_space()?.d2c(method)?.transfer_function(0, 0)?;
            let Some(modal) = zoh_modal(g, ts)? else {
                return Ok(canonical);
            };
            let modal = modal.transfer_function(0, 0)?;
            // keep the one whose sampling gives `g` back more closely (the smaller backward
            // error): the modal form is better conditioned unless clustered poles make its
            // residues large and cancelling
            let miss = |c: &TransferFunction| -> Result<f64> {
                let back = c.c2d(ts, C2d::Zoh)?;
                Ok(coefficient_distance(&back, g))
            };
            Ok(if miss(&modal)? <= miss(&canonical)? {
                modal
            } else {
                canonical
            })
        }
    }
}

/// The larger normwise relative distance of the monic numerators and denominators of `a` and
/// `b` (infinite for different degrees).
fn coefficient_distance(a: &TransferFunction, b: &TransferFunction) -> f64 {
    let (a, b) = (a.normalized(), b.normalized());
    let dist = |x: &Poly, y: &Poly| {
        if x.degree() != y.degree() {
            return f64::INFINITY;
        }
        let d: f64 = x
            .coeffs()
            .iter()
            .zip(y.coeffs())
            .map(|(u, v)| (u - v) * (u - v))
            .sum();
        let n: f64 = y.coeffs().iter().map(|v| v * v).sum();
        (d / n.max(f64::MIN_POSITIVE)).sqrt()
    };
    dist(a.num(), b.num()).max(dist(a.den(), b.den()))
}

/// Tustin's inverse by substitution with step `t` (see [`tf_d2c`]).
fn inverse_bilinear(g: &TransferFunction, t: f64) -> Result<TransferFunction> {
    let n = g.num().degree().max(g.den().degree());
    let plus = Poly::new(&[t / 2.0, 1.0])?;
    let minus = Poly::new(&[-t / 2.0, 1.0])?;
    let powers = |p: &Poly| {
        let mut v = vec![Poly::constant(1.0)];
        for k in 1..=n {
            let next = &v[k - 1] * p;
            v.push(next);
        }
        v
    };
    let (pp, mp) = (powers(&plus), powers(&minus));
    let map = |p: &Poly| {
        let mut acc = Poly::zero();
        for k in 0..=p.degree() {
            let c = p.coeff(k);
            if c != 0.0 {
                acc = &acc + &(&pp[k] * &mp[n - k]).scale(c);
            }
        }
        acc
    };
    let (num, den) = (map(g.num()), map(g.den()));
    let size = den.coeffs().iter().fold(0.0f64, |m, c| m.max(c.abs()));
    if den.is_zero()
        || (g.is_proper()
            && (den.degree() < n || den.leading().abs() <= rounding_bound(n.max(1), size)))
    {
        return Err(Error::Singular {
            what: "Φ + I in Tustin's d2c (a pole at z = −1 maps to s = ∞)".into(),
        });
    }
    TransferFunction::from_polys(num, den)
}

/// The continuous model of a discrete transfer function with simple poles, in real modal
/// form: `G(z) = d + Σ ρ_i / (z − z_i)`; a real pole `z` gives the block `A = ln z / Ts`,
/// `B = ln z / (Ts (z − 1))` (the divided difference of the logarithm at `z` and 1, as in
/// `log [[z, 1], [0, 1]]`), `C = ρ`; a complex pair `p, p̄` with residue `ρ = c + jd` the
/// 2×2 block of `L = ln p / Ts`, `A = [[Re L, Im L], [−Im L, Re L]]`, `B = [Re f; −Im f]`
/// with `f = ln p / (Ts (p − 1))`, `C = [2c, 2d]`. `None` for repeated or clustered poles.
///
/// # Errors
/// As [`StateSpace::d2c`] for a pole at `z = 0` or on the negative real axis.
fn zoh_modal(g: &TransferFunction, ts: f64) -> Result<Option<StateSpace>> {
    if !g.is_proper() {
        return Err(Error::Improper {
            num_degree: g.num().degree(),
            den_degree: g.den().degree(),
        });
    }
    let den = g.den().monic();
    let n = den.degree();
    let num = g.num().scale(1.0 / g.den().leading());
    // d = lim G(z) as z → ∞; the strictly proper rest N − d D over D
    let d0 = if num.degree() == n && n > 0 {
        num.leading()
    } else if n == 0 {
        num.coeff(0)
    } else {
        0.0
    };
    if n == 0 {
        let s = StateSpace::from_gain(DMatrix::from_element(1, 1, d0))?;
        return Ok(Some(s));
    }
    let rest = &num - &den.scale(d0);
    let poles = den.roots()?;
    let big = poles.iter().fold(1.0f64, |m, p| m.max(p.norm()));
    for (i, p) in poles.iter().enumerate() {
        check_loggable(*p, n, big)?;
        if poles[i + 1..]
            .iter()
            .any(|q| (p - q).norm() <= MODAL_SEPARATION * big)
        {
            return Ok(None);
        }
    }
    let dden = den.derivative();
    let (mut a, mut b, mut c) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, 1),
        DMatrix::zeros(1, n),
    );
    let mut k = 0;
    for p in poles.iter().filter(|p| p.im >= 0.0) {
        let rho = rest.eval_complex(*p) / dden.eval_complex(*p);
        let l = p.ln() / ts;
        // ln z / (z − 1), → 1 at z = 1
        let w = p - 1.0;
        let f = if w.norm() == 0.0 {
            Complex64::new(1.0, 0.0)
        } else {
            p.ln() / w
        } / ts;
        if p.im == 0.0 {
            a[(k, k)] = l.re;
            b[(k, 0)] = f.re;
            c[(0, k)] = rho.re;
            k += 1;
        } else {
            a[(k, k)] = l.re;
            a[(k, k + 1)] = l.im;
            a[(k + 1, k)] = -l.im;
            a[(k + 1, k + 1)] = l.re;
            b[(k, 0)] = f.re;
            b[(k + 1, 0)] = -f.im;
            c[(0, k)] = 2.0 * rho.re;
            c[(0, k + 1)] = 2.0 * rho.im;
            k += 2;
        }
    }
    if k != n {
        // the roots did not come in exact conjugate pairs: the general route
        return Ok(None);
    }
    Ok(Some(StateSpace::new(
        a,
        b,
        c,
        DMatrix::from_element(1, 1, d0),
    )?))
}

/// [`Error::Invalid`] for a pole with no real logarithm (at `z = 0`, or on the negative real
/// axis), `scale` the size of the poles.
fn check_loggable(z: Complex64, n: usize, scale: f64) -> Result<()> {
    if z.norm() <= rounding_bound(n, scale) {
        return Err(Error::Invalid {
            what: format!(
                "d2c by zero-order hold: pole at z = {z} (z = 0, a pure delay) has no \
                 logarithm: no continuous model samples to it with a hold"
            ),
        });
    }
    if z.re < 0.0 && z.im.abs() <= rounding_bound(n, scale) {
        return Err(Error::Invalid {
            what: format!(
                "d2c by zero-order hold: pole at z = {z} on the negative real axis has no \
                 real logarithm: no continuous model samples to it with a hold"
            ),
        });
    }
    Ok(())
}
