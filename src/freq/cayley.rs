//! The Cayley (bilinear) map `z = (1 + s)/(1 − s)` that lets the continuous-time algorithms of
//! [`freq`](super) analyse a discrete-time model.
//!
//! The map sends the imaginary axis onto the unit circle, `s = jν ↦ z = e^{jωTs}` with
//! `ν = tan(ωTs/2)` (`ν = 0` at `ω = 0`, `ν → ∞` at the Nyquist frequency `π/Ts`), the open left
//! half-plane onto the inside of the unit circle and the right half-plane onto its outside.
//! So `G_c(s) = G((1 + s)/(1 − s))` is a rational model in `s` whose response on the axis is
//! the discrete response on the unit circle, whose poles in the right half-plane are the
//! discrete poles outside the unit circle, and whose level crossings, real-axis crossings,
//! peaks and Nyquist count are the discrete ones at `ω = 2 atan(ν)/Ts`. Everything found is
//! then evaluated on the discrete model itself at `z = e^{jωTs}`.
//!
//! A pole at `z = −1` (infinite gain at the Nyquist frequency) is a pole of `G_c` at `s = ∞`:
//! the map of a realisation then does not exist (`A + I` singular) and the callers say so
//! ([`pole_at_minus_one`], [`realisation_pole_at_minus_one`]) rather than divide by zero.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::hessenberg::cdiv;
use crate::error::{Error, Result};
use crate::poly::Poly;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// A denominator has a root at `z = −1` when `|D(−1)| ≤ 1e-13 Σ |d_k|`: a polynomial within
/// `1e-13` relative of its coefficients (rounding of coefficients computed from a realisation
/// or by sampling, `~1e-16` each, with margin for a few dozen of them) has the root exactly.
const AT_MINUS_ONE: f64 = 1e-13;

/// `z = (1 + s)/(1 − s)`, without overflow for large `|s|` (`z → −1`).
pub(crate) fn to_z(s: Complex64) -> Complex64 {
    cdiv(Complex64::new(1.0, 0.0) + s, Complex64::new(1.0, 0.0) - s)
}

/// `s = (z − 1)/(z + 1)` (`∞` at `z = −1`).
pub(crate) fn to_s(z: Complex64) -> Complex64 {
    let den = z + 1.0;
    if den.norm() == 0.0 {
        return Complex64::new(f64::INFINITY, 0.0);
    }
    cdiv(z - 1.0, den)
}

/// The frequency `ω = 2 atan(ν)/Ts` (rad/s) of the point `jν` of the mapped axis; `π/Ts` for
/// `ν = ∞`.
pub(crate) fn to_frequency(nu: f64, ts: f64) -> f64 {
    2.0 * nu.atan() / ts
}

/// The point `ν = tan(ωTs/2)` of the mapped axis for a frequency `0 ≤ ω ≤ π/Ts`.
pub(crate) fn to_nu(w: f64, ts: f64) -> f64 {
    (0.5 * w * ts).tan()
}

/// True when the polynomial `d` (in `z`) has a root at `z = −1` to within rounding of its
/// coefficients (see [`AT_MINUS_ONE`]).
pub(crate) fn pole_at_minus_one(d: &Poly) -> bool {
    let size: f64 = d.coeffs().iter().map(|c| c.abs()).sum();
    d.eval(-1.0).abs() <= AT_MINUS_ONE * size
}

/// True when `A` has an eigenvalue at `−1` to within rounding: `σ_min(A + I) ≤ 1e-13 ‖A + I‖`
/// (a matrix that close to `A` has the eigenvalue exactly).
pub(crate) fn realisation_pole_at_minus_one(a: &DMatrix<f64>) -> bool {
    let n = a.nrows();
    if n == 0 {
        return false;
    }
    let api = a + DMatrix::<f64>::identity(n, n);
    let sv = api.singular_values();
    sv.min() <= AT_MINUS_ONE * sv.max().max(f64::MIN_POSITIVE)
}

/// `(1 − s)^n p((1 + s)/(1 − s))` for a polynomial `p` in `z` of degree at most `n`.
fn map_poly(p: &Poly, n: usize) -> Poly {
    let plus = Poly::from_vec_unchecked(vec![1.0, 1.0]); // 1 + s
    let minus = Poly::from_vec_unchecked(vec![-1.0, 1.0]); // 1 − s
    let mut plus_pow = vec![Poly::constant(1.0)];
    let mut minus_pow = vec![Poly::constant(1.0)];
    for k in 1..=n {
        plus_pow.push(&plus_pow[k - 1] * &plus);
        minus_pow.push(&minus_pow[k - 1] * &minus);
    }
    let d = p.degree();
    let mut out = Poly::zero();
    for (i, &c) in p.coeffs().iter().enumerate() {
        let k = d - i; // c multiplies z^k
        if c != 0.0 {
            out = &out + &(&plus_pow[k] * &minus_pow[n - k]).scale(c);
        }
    }
    out
}

/// True when the polynomial `p` (in `z`) has a root at `z = 1` to within rounding of its
/// coefficients (see [`AT_MINUS_ONE`]): the integrator of a sampled model, whose coefficients
/// sum to zero only to rounding.
pub(crate) fn root_at_one(p: &Poly) -> bool {
    let size: f64 = p.coeffs().iter().map(|c| c.abs()).sum();
    p.eval(1.0).abs() <= AT_MINUS_ONE * size
}

/// The continuous-time transfer function `G_c(s) = G((1 + s)/(1 − s))` of a discrete one
/// (numerator and denominator multiplied by `(1 − s)^n`, `n` the larger degree). Roots at
/// `z = 1` to rounding ([`root_at_one`], tested again after each is divided out) become roots
/// exactly at `s = 0`, `p = (z − 1)^k q ↦ (2s)^k (1 − s)^{n−k} q((1 + s)/(1 − s))`, so
/// integrators stay integrators.
///
/// # Errors
/// As [`TransferFunction::from_polys`] (a zero denominator).
pub(crate) fn map_tf(g: &TransferFunction) -> Result<TransferFunction> {
    let n = g.num().degree().max(g.den().degree());
    let mapped = |p: &Poly| {
        let mut q = p.clone();
        let mut k = 0;
        while q.degree() > 0 && root_at_one(&q) {
            q = divide_by_z_minus_one(&q);
            k += 1;
        }
        let mut out = map_poly(&q, n - k);
        for _ in 0..k {
            out = &out * &Poly::from_vec_unchecked(vec![2.0, 0.0]);
        }
        out
    };
    TransferFunction::from_polys(mapped(g.num()), mapped(g.den()))
}

/// The quotient of `p` by `z − 1` (synthetic division, the remainder `p(1)` dropped).
fn divide_by_z_minus_one(p: &Poly) -> Poly {
    let c = p.coeffs();
    let mut q = Vec::with_capacity(c.len() - 1);
    let mut acc = 0.0;
    for &ck in &c[..c.len() - 1] {
        acc += ck;
        q.push(acc);
    }
    Poly::from_vec_unchecked(q)
}

/// The continuous-time realisation of `G((1 + s)/(1 − s))`: with `F = (A + I)⁻¹`,
/// `A_c = F (A − I)`, `B_c = √2 F B`, `C_c = √2 C F`, `D_c = D − C F B`.
///
/// # Errors
/// [`Error::Invalid`] when `A + I` is singular (a pole at `z = −1`, the Nyquist frequency).
pub(crate) fn map_ss(g: &StateSpace) -> Result<StateSpace> {
    let n = g.n_states();
    if n == 0 {
        return Ok(g.clone().in_domain(crate::lti::TimeDomain::Continuous));
    }
    let id = DMatrix::<f64>::identity(n, n);
    let lu = (g.a() + &id).lu();
    let singular = || Error::Invalid {
        what: "a pole at z = −1 (infinite gain at the Nyquist frequency π/Ts): the bilinear \
               map of the realisation does not exist"
            .into(),
    };
    if realisation_pole_at_minus_one(g.a()) {
        return Err(singular());
    }
    let fa = lu.solve(&(g.a() - &id)).ok_or_else(singular)?;
    let fb = lu.solve(g.b()).ok_or_else(singular)?;
    // C F = (Fᵀ Cᵀ)ᵀ, Fᵀ = (A + I)ᵀ⁻¹
    let cf = (g.a() + &id)
        .transpose()
        .lu()
        .solve(&g.c().transpose())
        .ok_or_else(singular)?
        .transpose();
    let r2 = std::f64::consts::SQRT_2;
    let d = g.d() - g.c() * &fb;
    StateSpace::new(fa, fb * r2, cf * r2, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mapped_models_agree_on_the_circle() {
        // G(z) = (z + 0.5) / (z^2 - 1.2 z + 0.72): G_c(j nu) = G(e^{j w Ts})
        let g = TransferFunction::new_discrete(&[1.0, 0.5], &[1.0, -1.2, 0.72], 0.1).unwrap();
        let gc = map_tf(&g).unwrap();
        let gs = map_ss(&g.to_state_space().unwrap()).unwrap();
        for &w in &[0.0, 0.3, 3.0, 20.0, 31.0] {
            let nu = to_nu(w, 0.1);
            let z = Complex64::from_polar(1.0, w * 0.1);
            let want = g.eval(z);
            let s = Complex64::new(0.0, nu);
            assert!(
                (gc.eval(s) - want).norm() <= 1e-13 * want.norm(),
                "tf at {w}"
            );
            assert!(
                (gs.eval(s)[(0, 0)] - want).norm() <= 1e-13 * want.norm(),
                "ss at {w}"
            );
            assert!((to_z(s) - z).norm() <= 1e-15);
            assert!((to_frequency(nu, 0.1) - w).abs() <= 1e-13 * w.max(1.0));
        }
        let at = TransferFunction::new_discrete(&[1.0], &[1.0, 1.0], 0.1).unwrap();
        assert!(pole_at_minus_one(at.den()));
        assert!(map_ss(&at.to_state_space().unwrap()).is_err());
        assert!(!pole_at_minus_one(g.den()));
    }
}
