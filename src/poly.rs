//! Real polynomials in `s`, coefficients written highest power first.
//!
//! `Poly` is the building block of [`TransferFunction`](crate::tf::TransferFunction). The
//! coefficient order is the one of MATLAB, python-control and scipy: `[1.0, 361.2, 4500.0, 0.0]`
//! is `s^3 + 361.2 s^2 + 4500 s`.

use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use num_complex::Complex64;

use crate::error::{Error, Result, check_finite};
use crate::format::{Digits, pad, real};
use crate::linalg::conjugate::{pair_conjugates, symmetric};
use crate::linalg::roots;
use crate::linalg::tolerance::{REAL_ROOT, rounding_bound};

/// A real polynomial, coefficients highest power first, leading zeros trimmed.
///
/// The zero polynomial is a value (`Poly::zero()`, degree 0, [`is_zero`](Poly::is_zero) true),
/// not an error.
///
/// ```
/// use dynsys::Poly;
/// let p = Poly::new(&[0.0, 1.0, 361.2, 4500.0, 0.0])?; // leading zero trimmed
/// assert_eq!(p.degree(), 3);
/// assert_eq!(p.to_string(), "s^3 + 361.2 s^2 + 4500 s");
/// assert_eq!(p.eval(1.0), 1.0 + 361.2 + 4500.0);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// Deserialisation (feature `serde`) goes through [`Poly::new`] (finite coefficients, leading
/// zeros trimmed, `[]` the zero polynomial).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawPoly"))]
pub struct Poly {
    /// Highest power first; never empty; first entry non-zero unless the polynomial is zero.
    coeffs: Vec<f64>,
}

/// A [`Poly`] as serialised, validated by [`Poly::new`] on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawPoly {
    coeffs: Vec<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawPoly> for Poly {
    type Error = Error;
    fn try_from(r: RawPoly) -> Result<Poly> {
        Poly::new(&r.coeffs)
    }
}

impl Poly {
    /// Builds a polynomial from coefficients given highest power first.
    ///
    /// Leading zeros are trimmed; an empty slice or all zeros gives the zero polynomial.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if a coefficient is NaN or infinite.
    pub fn new(coeffs: &[f64]) -> Result<Poly> {
        check_finite("polynomial coefficients", coeffs)?;
        Ok(Poly::from_vec_unchecked(coeffs.to_vec()))
    }

    /// Internal constructor: trims, accepts any values (arithmetic may overflow to inf).
    pub(crate) fn from_vec_unchecked(mut coeffs: Vec<f64>) -> Poly {
        let first = coeffs.iter().position(|&c| c != 0.0);
        match first {
            Some(i) => {
                coeffs.drain(..i);
            }
            None => coeffs = vec![0.0],
        }
        Poly { coeffs }
    }

    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly { coeffs: vec![0.0] }
    }

    /// The constant polynomial `c`.
    pub fn constant(c: f64) -> Poly {
        Poly::from_vec_unchecked(vec![c])
    }

    /// The polynomial `s`.
    pub fn s() -> Poly {
        Poly {
            coeffs: vec![1.0, 0.0],
        }
    }

    /// The monic polynomial with the given roots, `(s - r1)(s - r2)…`.
    ///
    /// Complex roots must come in conjugate pairs so that the coefficients are real; each root
    /// with positive imaginary part is paired with the closest root of negative imaginary part,
    /// which must be its conjugate to within `1e-6` relative. A root whose imaginary part is
    /// within `1e-10` of the largest root's magnitude counts as real.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite root, or when the coefficients overflow f64;
    /// [`Error::Invalid`] when the complex roots do not pair up into conjugates.
    ///
    /// ```
    /// use dynsys::Poly;
    /// use num_complex::Complex64;
    /// let p = Poly::from_roots(&[Complex64::new(-1.0, 2.0), Complex64::new(-1.0, -2.0)])?;
    /// assert_eq!(p.coeffs(), &[1.0, 2.0, 5.0]);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn from_roots(roots: &[Complex64]) -> Result<Poly> {
        for (index, r) in roots.iter().enumerate() {
            if !(r.re.is_finite() && r.im.is_finite()) {
                return Err(Error::NonFinite {
                    what: "root".into(),
                    index,
                    value: if r.re.is_finite() { r.im } else { r.re },
                });
            }
        }
        let scale = roots.iter().map(|r| r.norm()).fold(0.0, f64::max);
        let tol = REAL_ROOT * scale.max(f64::MIN_POSITIVE);
        let conj = pair_conjugates(roots, |r| r.im.abs() <= tol);
        if conj.n_upper != conj.n_lower {
            return Err(Error::Invalid {
                what: format!(
                    "complex roots do not come in conjugate pairs ({} with positive and {} with \
                     negative imaginary part)",
                    conj.n_upper, conj.n_lower
                ),
            });
        }
        if let Some(&i) = conj.unpaired.first() {
            return Err(Error::Invalid {
                what: format!("root {} has no complex-conjugate partner", roots[i]),
            });
        }
        let mut coeffs = vec![1.0];
        for &i in &conj.reals {
            coeffs = convolve(&coeffs, &[1.0, -roots[i].re]);
        }
        for &(i, j) in &conj.pairs {
            // the mean of the pair, so that the quadratic is exactly real
            let z = symmetric(roots[i], roots[j]);
            coeffs = convolve(&coeffs, &[1.0, -2.0 * z.re, z.re * z.re + z.im * z.im]);
        }
        check_finite(
            "coefficients of the polynomial from roots (overflow)",
            &coeffs,
        )?;
        Ok(Poly::from_vec_unchecked(coeffs))
    }

    /// Coefficients, highest power first (`[0.0]` for the zero polynomial).
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }

    /// Degree (0 for constants and for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.coeffs.len() - 1
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.len() == 1 && self.coeffs[0] == 0.0
    }

    /// Leading (highest-power) coefficient.
    pub fn leading(&self) -> f64 {
        self.coeffs[0]
    }

    /// Coefficient of `s^k` (0 beyond the degree).
    pub fn coeff(&self, k: usize) -> f64 {
        let n = self.degree();
        if k > n { 0.0 } else { self.coeffs[n - k] }
    }

    /// True if every coefficient is finite.
    pub fn is_finite(&self) -> bool {
        self.coeffs.iter().all(|c| c.is_finite())
    }

    /// Value at a real `s` (Horner's scheme).
    pub fn eval(&self, s: f64) -> f64 {
        self.coeffs.iter().fold(0.0, |acc, &c| acc * s + c)
    }

    /// Value at a complex `s` (Horner's scheme).
    pub fn eval_complex(&self, s: Complex64) -> Complex64 {
        roots::horner(&self.coeffs, s)
    }

    /// The derivative `dp/ds`.
    pub fn derivative(&self) -> Poly {
        Poly::from_vec_unchecked(roots::derivative(&self.coeffs))
    }

    /// Multiplies every coefficient by `k`.
    pub fn scale(&self, k: f64) -> Poly {
        Poly::from_vec_unchecked(self.coeffs.iter().map(|c| c * k).collect())
    }

    /// The monic polynomial (leading coefficient 1); the zero polynomial stays zero. A
    /// subnormal leading coefficient is divided by directly (its reciprocal overflows); where
    /// the monic coefficients themselves overflow they are infinite, as `f64` arithmetic gives.
    pub fn monic(&self) -> Poly {
        if self.is_zero() {
            return self.clone();
        }
        let lead = self.leading();
        let k = 1.0 / lead;
        if k.is_finite() {
            self.scale(k)
        } else {
            Poly::from_vec_unchecked(self.coeffs.iter().map(|c| c / lead).collect())
        }
    }

    /// Number of roots at the origin (trailing zero coefficients); 0 for the zero polynomial.
    pub fn zeros_at_origin(&self) -> usize {
        if self.is_zero() {
            return 0;
        }
        self.coeffs.iter().rev().take_while(|&&c| c == 0.0).count()
    }

    /// Divides by `s^k` (drops `k` trailing coefficients); `k` must not exceed
    /// [`zeros_at_origin`](Poly::zeros_at_origin) for an exact result.
    pub(crate) fn shift_down(&self, k: usize) -> Poly {
        let n = self.coeffs.len();
        if k >= n {
            return Poly::zero();
        }
        Poly::from_vec_unchecked(self.coeffs[..n - k].to_vec())
    }

    /// `p(w + 1)` as a polynomial in `w` (a Taylor shift by Horner's scheme), its lowest
    /// coefficients that lie within their rounding error of zero set to exactly zero (from
    /// the lowest up, while they do): a root at 1 becomes a root at `w = 0` that
    /// [`zeros_at_origin`](Poly::zeros_at_origin) counts — the limits `z → 1` of discrete-time
    /// gains need it.
    pub(crate) fn shifted_by_one(&self) -> Poly {
        let n = self.coeffs.len();
        // lowest power first; repeated synthetic division by (z - 1): t[j] is the j-th Taylor
        // coefficient at 1, bound[j] the sum of the magnitudes it was accumulated from
        let mut c: Vec<f64> = self.coeffs.iter().rev().copied().collect();
        let mut mag: Vec<f64> = c.iter().map(|v| v.abs()).collect();
        for j in 0..n {
            for i in (j..n - 1).rev() {
                c[i] += c[i + 1];
                mag[i] += mag[i + 1];
            }
        }
        for j in 0..n.saturating_sub(1) {
            if c[j].abs() <= rounding_bound(n, mag[j]) {
                c[j] = 0.0;
            } else {
                break;
            }
        }
        c.reverse();
        Poly::from_vec_unchecked(c)
    }

    /// The roots, each with its multiplicity (complex conjugate pairs for complex roots).
    ///
    /// Roots at the origin are taken out exactly. Then the variable is scaled, `s = σ t` with σ
    /// a power of two near the geometric mean of the roots' magnitudes (exact), so that
    /// coefficients over a wide range do not cost the small roots. Degree 1 and 2 use closed
    /// forms written the numerically stable way (no cancellation in the quadratic formula).
    /// Higher degrees: the eigenvalues of the balanced companion matrix (real Schur form),
    /// refined by Newton steps on the polynomial; should a root's backward error
    /// `|p(r)| / Σ |c_k| |r|^k` exceed `16 (n + 1) ε` (the companion matrix of
    /// `s³ + 1e32 s² + 1e32 s + 1e32` loses `−½ ± 0.87j` next to `−1e32`), all roots come
    /// from Aberth's iteration started on the circles of the Newton polygon. Every root
    /// returned has a backward error within `16 (n + 1) ε`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for non-finite coefficients, [`Error::Invalid`] for the zero
    /// polynomial (every number is a root) and when a root lies beyond the range of f64,
    /// [`Error::NotConverged`] if no method gives every root a small backward error.
    ///
    /// ```
    /// use dynsys::Poly;
    /// let r = Poly::new(&[1.0, 361.2, 4500.0])?.roots()?;
    /// assert!((r[0].re * r[1].re - 4500.0).abs() < 1e-9);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn roots(&self) -> Result<Vec<Complex64>> {
        check_finite("polynomial coefficients", &self.coeffs)?;
        roots::roots(&self.coeffs, || self.to_string())
    }
}

/// Product of two coefficient vectors (highest power first).
pub(crate) fn convolve(a: &[f64], b: &[f64]) -> Vec<f64> {
    if a.is_empty() || b.is_empty() {
        return vec![0.0];
    }
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// Sum of two coefficient vectors (highest power first), aligned at the constant term.
fn add_coeffs(a: &[f64], b: &[f64], sign: f64) -> Vec<f64> {
    let n = a.len().max(b.len());
    let mut out = vec![0.0; n];
    for (i, &x) in a.iter().enumerate() {
        out[n - a.len() + i] += x;
    }
    for (i, &y) in b.iter().enumerate() {
        out[n - b.len() + i] += sign * y;
    }
    out
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        Poly::from_vec_unchecked(add_coeffs(&self.coeffs, &rhs.coeffs, 1.0))
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        Poly::from_vec_unchecked(add_coeffs(&self.coeffs, &rhs.coeffs, -1.0))
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        Poly::from_vec_unchecked(convolve(&self.coeffs, &rhs.coeffs))
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

/// The owned and `f64` forms of binary operators of a type `T` (`T op T`, `T op &T`,
/// `&T op T`, `T op f64`, `&T op f64`, `f64 op T`, `f64 op &T`) from its `&T op &T`; the
/// `f64` is lifted to a `T` by the associated function `lift` (`Poly::constant`,
/// `TransferFunction::gain`).
macro_rules! forward_ops {
    ($t:ident, $lift:ident; $($tr:ident $m:ident),*) => {$(
        impl $tr for $t {
            type Output = $t;
            fn $m(self, rhs: $t) -> $t { (&self).$m(&rhs) }
        }
        impl $tr<&$t> for $t {
            type Output = $t;
            fn $m(self, rhs: &$t) -> $t { (&self).$m(rhs) }
        }
        impl $tr<$t> for &$t {
            type Output = $t;
            fn $m(self, rhs: $t) -> $t { self.$m(&rhs) }
        }
        impl $tr<f64> for $t {
            type Output = $t;
            fn $m(self, rhs: f64) -> $t { (&self).$m(&$t::$lift(rhs)) }
        }
        impl $tr<f64> for &$t {
            type Output = $t;
            fn $m(self, rhs: f64) -> $t { self.$m(&$t::$lift(rhs)) }
        }
        impl $tr<$t> for f64 {
            type Output = $t;
            fn $m(self, rhs: $t) -> $t { (&$t::$lift(self)).$m(&rhs) }
        }
        impl $tr<&$t> for f64 {
            type Output = $t;
            fn $m(self, rhs: &$t) -> $t { (&$t::$lift(self)).$m(rhs) }
        }
    )*};
}
pub(crate) use forward_ops;

forward_ops!(Poly, constant; Add add, Sub sub, Mul mul);

impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

impl Poly {
    /// Formats the polynomial in the variable `var` (e.g. `"s"` or `"z"`), numbers as
    /// [`Display`](fmt::Display) writes them.
    pub fn to_string_in(&self, var: &str) -> String {
        self.display_in(var).to_string()
    }

    /// The polynomial in the variable `var`, for `format!`: honours the precision
    /// (`{:.4}`: 4 significant digits) as [`Display`](fmt::Display) does.
    ///
    /// ```
    /// use dynsys::Poly;
    /// let p = Poly::new(&[0.5, -2.0, 1.0 / 3.0])?;
    /// assert_eq!(format!("{:.3}", p.display_in("z")), "0.5 z^2 - 2 z + 0.333");
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn display_in<'a>(&'a self, var: &'a str) -> PolyDisplay<'a> {
        PolyDisplay { poly: self, var }
    }

    /// The terms as written, highest power first: the sign (`-` or `+`) and the term without
    /// it (`0.002 s^2`, `s`, `9`).
    pub(crate) fn terms(&self, var: &str, digits: Digits) -> Vec<(char, String)> {
        let n = self.degree();
        let mut out = Vec::new();
        for (i, &c) in self.coeffs.iter().enumerate() {
            if c == 0.0 {
                continue;
            }
            let power = n - i;
            let mag = real(c.abs(), digits);
            let sign = if c < 0.0 { '-' } else { '+' };
            let term = match power {
                0 => mag,
                1 if mag == "1" => var.to_string(),
                1 => format!("{mag} {var}"),
                _ if mag == "1" => format!("{var}^{power}"),
                _ => format!("{mag} {var}^{power}"),
            };
            out.push((sign, term));
        }
        out
    }

    /// The polynomial as one line: `-2 s^2 - 1`, `0` for the zero polynomial.
    pub(crate) fn line(&self, var: &str, digits: Digits) -> String {
        if self.is_zero() {
            return "0".to_string();
        }
        let mut out = String::new();
        for (sign, term) in self.terms(var, digits) {
            if out.is_empty() {
                if sign == '-' {
                    out.push('-');
                }
            } else {
                out.push_str(if sign == '-' { " - " } else { " + " });
            }
            out.push_str(&term);
        }
        out
    }
}

/// A polynomial in a named variable, for `format!` (from [`Poly::display_in`]).
#[derive(Debug, Clone, Copy)]
pub struct PolyDisplay<'a> {
    poly: &'a Poly,
    var: &'a str,
}

impl fmt::Display for PolyDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        pad(f, &self.poly.line(self.var, Digits::of(f)))
    }
}

/// In `s`, highest power first, zero terms left out, numbers by the crate's rule
/// ([`dynsys::format`](mod@crate::format)): the fewest digits that give the coefficient back to
/// 15 significant digits, exponent form below `1e-4` and from `1e6`; `{:.4}` shows 4
/// significant digits, `{:#}` the exact round trip.
///
/// ```
/// use dynsys::Poly;
/// // the fin servo's forward path as a product computes it (4-306)
/// let p = Poly::new(&[6.000000000000001e-7, 0.002045000000000001, 0.7224, 0.0])?;
/// assert_eq!(p.to_string(), "6e-7 s^3 + 0.002045 s^2 + 0.7224 s");
/// assert_eq!(format!("{:.2}", p), "6e-7 s^3 + 0.002 s^2 + 0.72 s");
/// assert_eq!(format!("{:#}", p), "6.000000000000001e-7 s^3 + 0.002045000000000001 s^2 + 0.7224 s");
/// # Ok::<(), dynsys::Error>(())
/// ```
impl fmt::Display for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        pad(f, &self.line("s", Digits::of(f)))
    }
}

/// Coefficientwise: the same degree and every coefficient within `epsilon` of the other's.
///
/// ```
/// use approx::assert_abs_diff_eq;
/// use dynsys::Poly;
/// let p = Poly::new(&[1.0, 0.1 + 0.2])?;
/// assert_abs_diff_eq!(p, Poly::new(&[1.0, 0.3])?);              // within ε
/// assert_abs_diff_eq!(p, Poly::new(&[1.0, 0.31])?, epsilon = 0.02);
/// assert!(!approx::abs_diff_eq!(p, Poly::new(&[0.3])?, epsilon = 10.0)); // degrees differ
/// # Ok::<(), dynsys::Error>(())
/// ```
impl approx::AbsDiffEq for Poly {
    type Epsilon = f64;

    fn default_epsilon() -> f64 {
        f64::EPSILON
    }

    fn abs_diff_eq(&self, other: &Poly, epsilon: f64) -> bool {
        self.degree() == other.degree()
            && self
                .coeffs
                .iter()
                .zip(&other.coeffs)
                .all(|(a, b)| (a - b).abs() <= epsilon)
    }
}

/// Normwise relative: the same degree and every coefficient within
/// `max(epsilon, max_relative · m)` of the other's, `m` the largest coefficient magnitude of
/// the two polynomials.
///
/// A small coefficient next to large ones is compared at the scale of the large ones — the
/// accuracy that products, sums and polynomials from roots have (an entrywise relative
/// comparison would ask a coefficient produced by cancellation for digits it cannot have).
///
/// ```
/// use approx::assert_relative_eq;
/// use dynsys::Poly;
/// // (s + 1e-3)(s + 1e3) = s² + 1000.001 s + 1, the constant from the product
/// let p = Poly::new(&[1.0, 1e-3])? * Poly::new(&[1.0, 1e3])?;
/// assert_relative_eq!(p, Poly::new(&[1.0, 1000.001, 1.0])?, max_relative = 1e-15);
/// // 1 + 1e-13 in the constant term is within 1e-15 of the largest coefficient (1000.001),
/// // although not within 1e-15 of itself
/// assert_relative_eq!(p, Poly::new(&[1.0, 1000.001, 1.0 + 1e-13])?, max_relative = 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
impl approx::RelativeEq for Poly {
    fn default_max_relative() -> f64 {
        f64::EPSILON
    }

    fn relative_eq(&self, other: &Poly, epsilon: f64, max_relative: f64) -> bool {
        if self.degree() != other.degree() {
            return false;
        }
        let scale = self
            .coeffs
            .iter()
            .chain(&other.coeffs)
            .fold(0.0f64, |m, c| m.max(c.abs()));
        let tol = epsilon.max(max_relative * scale);
        self.coeffs
            .iter()
            .zip(&other.coeffs)
            .all(|(a, b)| (a - b).abs() <= tol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn trims_and_formats() {
        let p = Poly::new(&[0.0, 0.0, 1.0, 361.2, 4500.0, 0.0]).unwrap();
        assert_eq!(p.coeffs(), &[1.0, 361.2, 4500.0, 0.0]);
        assert_eq!(p.to_string(), "s^3 + 361.2 s^2 + 4500 s");
        assert_eq!(
            Poly::new(&[-2.0, 0.0, -1.0]).unwrap().to_string(),
            "-2 s^2 - 1"
        );
        assert!(Poly::new(&[]).unwrap().is_zero());
        assert!(Poly::new(&[0.0, 0.0]).unwrap().is_zero());
        assert_eq!(Poly::zero().to_string(), "0");
        assert!(Poly::new(&[1.0, f64::NAN]).is_err());
    }

    #[test]
    fn arithmetic_and_derivative() {
        let a = Poly::new(&[1.0, 2.0]).unwrap();
        let b = Poly::new(&[1.0, -2.0]).unwrap();
        assert_eq!((&a * &b).coeffs(), &[1.0, 0.0, -4.0]);
        assert_eq!((&a + &b).coeffs(), &[2.0, 0.0]);
        assert_eq!((&a - &a).coeffs(), &[0.0]);
        assert_eq!((2.0 * &a).coeffs(), &[2.0, 4.0]);
        let p = Poly::new(&[3.0, 0.0, 2.0, 1.0]).unwrap();
        assert_eq!(p.derivative().coeffs(), &[9.0, 0.0, 2.0]);
        assert_eq!(p.coeff(3), 3.0);
        assert_eq!(p.coeff(0), 1.0);
        assert_eq!(p.coeff(7), 0.0);
    }

    #[test]
    fn quadratic_is_stable() {
        // roots 1e8 and 1e-8: the naive formula loses the small one entirely
        let p = Poly::new(&[1.0, -(1e8 + 1e-8), 1.0]).unwrap();
        let mut r: Vec<f64> = p.roots().unwrap().iter().map(|z| z.re).collect();
        r.sort_by(f64::total_cmp);
        assert!((r[0] - 1e-8).abs() < 1e-22);
        assert!((r[1] - 1e8).abs() < 1e-6);
    }

    #[test]
    fn cubic_roots_and_origin() {
        let p = Poly::new(&[1.0, 361.2, 4500.0, 0.0]).unwrap();
        let r = p.roots().unwrap();
        assert_eq!(r.len(), 3);
        assert_eq!(r[0], Complex64::new(0.0, 0.0));
        let p = Poly::new(&[1.0, -6.0, 11.0, -6.0]).unwrap();
        let mut r: Vec<f64> = p.roots().unwrap().iter().map(|z| z.re).collect();
        r.sort_by(f64::total_cmp);
        for (got, want) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((got - want).abs() < 1e-13, "{got} vs {want}");
        }
        assert!(Poly::zero().roots().is_err());
        // and back: the polynomial of the computed roots
        let back = Poly::from_roots(&p.roots().unwrap()).unwrap();
        assert_relative_eq!(back, p, max_relative = 1e-14);
    }
}
