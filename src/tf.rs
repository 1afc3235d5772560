//! SISO transfer functions: ratios of real polynomials in `s` — or in `z` for discrete-time
//! models (the transfer function knows its [`TimeDomain`]).

use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

use approx::RelativeEq;
use num_complex::Complex64;

use crate::error::{Error, Result};
use crate::format::Digits;
use crate::linalg::wide::cdiv;
pub use crate::lti::FeedbackSign;
use crate::lti::{Operand, TimeDomain, joint_domain, mismatch};
use crate::poly::{Poly, forward_ops};

/// A SISO transfer function `G(s) = N(s) / D(s)`, coefficients highest power first.
///
/// Improper transfer functions (numerator degree above the denominator's) are values — the
/// Maclaurin delay approximation (4-222) is one — but have no state-space realisation.
/// Nothing cancels silently: `series`, `parallel` and `feedback` keep every factor.
///
/// Arithmetic reads like the book:
/// ```
/// use dynsys::prelude::*;
/// let s = TransferFunction::s();
/// let g = 9.0 / (&s * (0.002 * &s + 0.7224));            // fin servo, La neglected (4-S-2)
/// let same = TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?;
/// assert!(g.approx_eq(&same, 1e-12));
/// let cl = g.feedback(&TransferFunction::gain(1.0))?;     // unity negative feedback
/// approx::assert_relative_eq!(cl.normalized().den(), &Poly::new(&[1.0, 361.2, 4500.0])?,
///     max_relative = 1e-12);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// Dividing by the zero transfer function with `/` gives a value with non-finite
/// coefficients (as `1.0 / 0.0` gives `inf` for `f64`); every method that computes from the
/// coefficients then returns [`Error::NonFinite`]. [`checked_div`](Self::checked_div) returns
/// the error at once.
///
/// **Discrete time.** [`new_discrete`](Self::new_discrete) (or [`z`](Self::z) in expressions)
/// makes `G(z) = N(z) / D(z)` with a sample time; poles and zeros are then in `z`,
/// [`dc_gain`](Self::dc_gain) is `G(1)`, [`freq_response`](Self::freq_response) is read on
/// `z = e^{jωTs}`. [`series`](Self::series), [`parallel`](Self::parallel) and
/// [`feedback`](Self::feedback) of different domains (or sample times) are an
/// [`Error::TimeDomainMismatch`] naming both; the operators `+ − × ÷`, which cannot return
/// an error, give a value that remembers the mismatch: every method that computes from it
/// then returns that error (and `eval` gives NaN). A constant transfer function (a static
/// gain, as `2.0` in `2.0 * &g`) joins either domain.
///
/// ```
/// use dynsys::prelude::*;
/// let z = TransferFunction::z(0.1)?;
/// let g = 0.5 / (&z - 0.5);                        // 0.5 / (z - 0.5), Ts = 0.1 s
/// assert_eq!(g.dc_gain(), 1.0);                    // G(1)
/// let s = TransferFunction::s();
/// let mixed = &g * &s;                             // continuous × discrete
/// assert!(matches!(mixed.poles(), Err(Error::TimeDomainMismatch { .. })));
/// assert!(g.series(&s).is_err());
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// Deserialisation (feature `serde`) goes through [`TransferFunction::from_polys`] (finite
/// coefficients, a non-zero denominator); the time domain's sample time is checked.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawTransferFunction"))]
pub struct TransferFunction {
    num: Poly,
    den: Poly,
    /// continuous, or discrete with a sample time (absent in data written before it existed:
    /// continuous)
    #[cfg_attr(feature = "serde", serde(default))]
    domain: TimeDomain,
    /// the two domains an operator mixed (the value is then unusable, see the type's docs)
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    mixed: Option<(TimeDomain, TimeDomain)>,
}

/// A [`TransferFunction`] as serialised, validated by [`TransferFunction::from_polys`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawTransferFunction {
    num: Poly,
    den: Poly,
    #[serde(default)]
    domain: TimeDomain,
    #[serde(default)]
    mixed: Option<(TimeDomain, TimeDomain)>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawTransferFunction> for TransferFunction {
    type Error = Error;
    fn try_from(r: RawTransferFunction) -> Result<TransferFunction> {
        // the domains are validated as they are read (TimeDomain's own deserialisation)
        let mut g = TransferFunction::from_polys(r.num, r.den)?.in_domain(r.domain);
        g.mixed = r.mixed;
        Ok(g)
    }
}

impl TransferFunction {
    /// `num / den`, both given highest power first.
    ///
    /// # Errors
    /// [`Error::Empty`] for an empty denominator, [`Error::ZeroDenominator`] for an all-zero
    /// one, [`Error::NonFinite`] for NaN or infinite coefficients.
    pub fn new(num: &[f64], den: &[f64]) -> Result<TransferFunction> {
        if den.is_empty() {
            return Err(Error::Empty {
                what: "denominator".into(),
            });
        }
        let num = Poly::new(num).map_err(|e| rename(e, "numerator"))?;
        let den = Poly::new(den).map_err(|e| rename(e, "denominator"))?;
        TransferFunction::from_polys(num, den)
    }

    /// `num / den` from polynomials.
    ///
    /// # Errors
    /// [`Error::ZeroDenominator`] if `den` is zero; [`Error::NonFinite`] if a coefficient is
    /// not finite.
    pub fn from_polys(num: Poly, den: Poly) -> Result<TransferFunction> {
        let g = TransferFunction::continuous(num, den);
        g.check()?;
        Ok(g)
    }

    /// `num / den` in `z`, both given highest power first, with sample time `ts`:
    /// `G(z) = (b0 z^m + … + bm) / (a0 z^n + … + an)`.
    ///
    /// # Errors
    /// As [`new`](Self::new); [`Error::InvalidParameter`] unless `ts` is finite and positive.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // a moving average of two samples: (z + 1) / (2 z)
    /// let g = TransferFunction::new_discrete(&[1.0, 1.0], &[2.0, 0.0], 0.01)?;
    /// assert_eq!(g.dc_gain(), 1.0);
    /// let nyquist = g.freq_response(&[std::f64::consts::PI / 0.01])[0];
    /// assert!(nyquist.norm() < 1e-15);                        // zero at z = -1
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn new_discrete(num: &[f64], den: &[f64], ts: f64) -> Result<TransferFunction> {
        let domain = TimeDomain::discrete(ts)?;
        Ok(TransferFunction::new(num, den)?.in_domain(domain))
    }

    /// The same coefficients read in `domain` — a relabelling, not a conversion (for that see
    /// [`c2d`](Self::c2d) and [`d2c`](Self::d2c)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a sample time that is not finite and positive.
    pub fn with_domain(self, domain: TimeDomain) -> Result<TransferFunction> {
        Ok(self.in_domain(domain.checked()?))
    }

    /// The same transfer function in `domain` (already validated).
    pub(crate) fn in_domain(mut self, domain: TimeDomain) -> TransferFunction {
        self.domain = domain;
        self
    }

    /// A continuous-time `num / den` (not validated).
    fn continuous(num: Poly, den: Poly) -> TransferFunction {
        TransferFunction {
            num,
            den,
            domain: TimeDomain::Continuous,
            mixed: None,
        }
    }

    /// The time domain: continuous (`s`), or discrete (`z`) with its sample time. (A value an
    /// operator made from two domains reports its left operand's; see the type's docs.)
    pub fn domain(&self) -> TimeDomain {
        self.domain
    }

    /// `Some(Ts)` for a transfer function in `z`, `None` for one in `s`.
    pub fn sample_time(&self) -> Option<f64> {
        self.domain.sample_time()
    }

    /// True for a transfer function in `z`.
    pub fn is_discrete(&self) -> bool {
        self.domain.is_discrete()
    }

    /// The shift `z` with sample time `ts`, for writing discrete transfer functions as
    /// expressions (`0.5 / (&z - 0.5)`).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `ts` is finite and positive.
    pub fn z(ts: f64) -> Result<TransferFunction> {
        Ok(TransferFunction::continuous(Poly::s(), Poly::constant(1.0))
            .in_domain(TimeDomain::discrete(ts)?))
    }

    /// The delay of `k` samples `z^{-k} = 1 / z^k` with sample time `ts` — exact in discrete
    /// time (no Padé approximation needed).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `ts` is finite and positive.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let d = TransferFunction::delay_samples(3, 0.01)?;
    /// assert_eq!(d.poles()?.len(), 3);                        // three poles at z = 0
    /// let w = 20.0;                                            // rad/s
    /// let g = d.freq_response(&[w])[0];
    /// assert!((g.arg() + 3.0 * w * 0.01).abs() < 1e-12);      // phase −k ω Ts
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn delay_samples(k: usize, ts: f64) -> Result<TransferFunction> {
        let mut den = vec![0.0; k + 1];
        den[0] = 1.0;
        TransferFunction::new_discrete(&[1.0], &den, ts)
    }

    /// This transfer function as an operand of an interconnection.
    fn operand(&self) -> Operand {
        Operand {
            domain: self.domain,
            is_static: self.num.degree() == 0 && self.den.degree() == 0,
        }
    }

    /// The domain of `self` connected with `other`, or the mismatch an operator records.
    fn joint(&self, other: &TransferFunction) -> (TimeDomain, Option<(TimeDomain, TimeDomain)>) {
        let mixed = self.mixed.or(other.mixed);
        match joint_domain("", self.operand(), other.operand()) {
            Ok(d) => (d, mixed),
            Err(_) => (self.domain, mixed.or(Some((self.domain, other.domain)))),
        }
    }

    /// `num / den` in the joint domain of `self` and `other` (the mismatch recorded).
    fn combined(&self, other: &TransferFunction, num: Poly, den: Poly) -> TransferFunction {
        let (domain, mixed) = self.joint(other);
        TransferFunction {
            num,
            den,
            domain,
            mixed,
        }
    }

    /// [`Error::TimeDomainMismatch`] if `self` and `other` cannot be connected in `what`, or
    /// either remembers a mismatch.
    fn check_joint(&self, other: &TransferFunction, what: &str) -> Result<()> {
        self.check_domain()?;
        other.check_domain()?;
        joint_domain(what, self.operand(), other.operand()).map(|_| ())
    }

    /// [`Error::TimeDomainMismatch`] if an operator mixed two domains into this value.
    fn check_domain(&self) -> Result<()> {
        match self.mixed {
            Some((a, b)) => Err(mismatch(
                "transfer function made by an operator from two time domains",
                a,
                b,
            )),
            None => Ok(()),
        }
    }

    /// The static gain `k` (`k / 1`; continuous, joins either domain).
    pub fn gain(k: f64) -> TransferFunction {
        TransferFunction::continuous(Poly::constant(k), Poly::constant(1.0))
    }

    /// The differentiator `s`, for writing transfer functions as expressions.
    pub fn s() -> TransferFunction {
        TransferFunction::continuous(Poly::s(), Poly::constant(1.0))
    }

    /// The integrator `1 / s`.
    pub fn integrator() -> TransferFunction {
        TransferFunction::continuous(Poly::constant(1.0), Poly::s())
    }

    /// Numerator polynomial.
    pub fn num(&self) -> &Poly {
        &self.num
    }

    /// Denominator polynomial.
    pub fn den(&self) -> &Poly {
        &self.den
    }

    /// True if every coefficient is finite, the denominator is not zero, and no operator
    /// mixed two time domains into the value.
    pub fn is_finite(&self) -> bool {
        self.num.is_finite() && self.den.is_finite() && !self.den.is_zero() && self.mixed.is_none()
    }

    /// Finite coefficients, a non-zero denominator and one time domain (what
    /// [`from_polys`](Self::from_polys) validates; values made by `/` or by an operator on two
    /// domains may lack them).
    pub(crate) fn check(&self) -> Result<()> {
        self.check_domain()?;
        crate::error::check_finite("numerator", self.num.coeffs())?;
        crate::error::check_finite("denominator", self.den.coeffs())?;
        if self.den.is_zero() {
            return Err(Error::ZeroDenominator);
        }
        Ok(())
    }

    /// Relative degree `deg D − deg N` (negative for improper transfer functions; the zero
    /// transfer function counts as degree 0 in the numerator).
    pub fn relative_degree(&self) -> isize {
        self.den.degree() as isize - self.num.degree() as isize
    }

    /// `deg N <= deg D`.
    pub fn is_proper(&self) -> bool {
        self.relative_degree() >= 0
    }

    /// `deg N < deg D` (the zero transfer function is strictly proper).
    pub fn is_strictly_proper(&self) -> bool {
        self.num.is_zero() || self.relative_degree() > 0
    }

    /// Roots of the denominator.
    ///
    /// # Errors
    /// As [`Poly::roots`].
    pub fn poles(&self) -> Result<Vec<Complex64>> {
        self.check()?;
        self.den.roots()
    }

    /// Roots of the numerator (empty for a constant numerator).
    ///
    /// # Errors
    /// As [`Poly::roots`]; the zero transfer function is an [`Error::Invalid`].
    pub fn zeros(&self) -> Result<Vec<Complex64>> {
        self.check()?;
        self.num.roots()
    }

    /// Steady-state gain `lim_{s→0} G(s)` — in discrete time `lim_{z→1} G(z)`.
    ///
    /// Common factors `s` (in discrete time `z − 1`) of numerator and denominator are taken
    /// out first, so `s / s` has gain one. A pole at the origin (at `z = 1`) gives ±∞, the
    /// sign of the limit from `s → 0+` (`z → 1+`; python-control returns `inf` there too); NaN
    /// coefficients, and a value that mixed two time domains, give NaN.
    pub fn dc_gain(&self) -> f64 {
        if self.mixed.is_some() {
            return f64::NAN;
        }
        if self.num.is_zero() {
            return 0.0;
        }
        // in discrete time, the same limit at w = 0 of the polynomials in w = z − 1
        let (num, den) = match self.domain {
            TimeDomain::Continuous => (self.num.clone(), self.den.clone()),
            TimeDomain::Discrete { .. } => (self.num.shifted_by_one(), self.den.shifted_by_one()),
        };
        let k = num.zeros_at_origin().min(den.zeros_at_origin());
        let num = num.shift_down(k);
        let den = den.shift_down(k);
        let n0 = num.coeff(0);
        let d0 = den.coeff(0);
        if d0 != 0.0 {
            return n0 / d0;
        }
        if n0 == 0.0 {
            return f64::NAN;
        }
        // lowest non-zero coefficient of den decides the sign of G(0+)
        let lowest = den
            .coeffs()
            .iter()
            .rev()
            .find(|&&c| c != 0.0)
            .copied()
            .unwrap_or(f64::NAN);
        f64::INFINITY.copysign(n0 * lowest)
    }

    /// `G(s)` at a complex `s` (in discrete time `G(z)` at a complex `z`); NaN for a value
    /// that mixed two time domains.
    ///
    /// At a pole — a root of the denominator that the numerator does not share — the value is
    /// `inf + inf j` (infinite magnitude), as [`StateSpace::eval`](crate::StateSpace::eval)
    /// gives there. At a root the numerator shares, the value is the limit (the quotient of the
    /// first derivatives that do not both vanish there, l'Hôpital), so `(s + 1) / (s + 1)` is 1
    /// at `s = −1`. The quotient is taken without overflow of `|D(s)|²` (Smith's algorithm).
    pub fn eval(&self, s: Complex64) -> Complex64 {
        if self.mixed.is_some() {
            return Complex64::new(f64::NAN, f64::NAN);
        }
        let (mut num, mut den) = (self.num.clone(), self.den.clone());
        loop {
            let (n, d) = (num.eval_complex(s), den.eval_complex(s));
            if d != Complex64::new(0.0, 0.0) {
                return cdiv(n, d);
            }
            if n != Complex64::new(0.0, 0.0) {
                return Complex64::new(f64::INFINITY, f64::INFINITY);
            }
            if num.is_zero() || den.is_zero() || den.degree() == 0 {
                // 0 / 0 with nothing left to differentiate: the zero transfer function
                return if num.is_zero() && !den.is_zero() {
                    Complex64::new(0.0, 0.0)
                } else {
                    Complex64::new(f64::NAN, f64::NAN)
                };
            }
            num = num.derivative();
            den = den.derivative();
        }
    }

    /// `G(jω)` for every ω (rad/s) — in discrete time `G(e^{jωTs})`, meaningful up to the
    /// Nyquist frequency `π / Ts` (beyond it the response repeats).
    pub fn freq_response(&self, w: &[f64]) -> Vec<Complex64> {
        w.iter()
            .map(|&w| self.eval(crate::ss::frequency_point(self.domain, w)))
            .collect()
    }

    /// `other ∘ self`: the output of `self` drives `other`; `G = other · self`.
    ///
    /// # Errors
    /// [`Error::TimeDomainMismatch`] if the two are of different time domains (a constant
    /// joins either).
    pub fn series(&self, other: &TransferFunction) -> Result<TransferFunction> {
        self.check_joint(other, "series")?;
        Ok(self.series_unchecked(other))
    }

    /// `self + other` with the inputs shared and the outputs summed.
    ///
    /// # Errors
    /// As [`series`](Self::series).
    pub fn parallel(&self, other: &TransferFunction) -> Result<TransferFunction> {
        self.check_joint(other, "parallel")?;
        Ok(self.parallel_unchecked(other))
    }

    /// `other · self` (a domain mismatch recorded, see the type's docs).
    fn series_unchecked(&self, other: &TransferFunction) -> TransferFunction {
        self.combined(other, &self.num * &other.num, &self.den * &other.den)
    }

    /// `self + other` (a domain mismatch recorded).
    fn parallel_unchecked(&self, other: &TransferFunction) -> TransferFunction {
        let num = &(&self.num * &other.den) + &(&other.num * &self.den);
        self.combined(other, num, &self.den * &other.den)
    }

    /// Negative feedback `G / (1 + G H)`: numerator `n1 d2`, denominator `d1 d2 + n1 n2`.
    ///
    /// # Errors
    /// [`Error::AlgebraicLoop`] if the closed-loop denominator is the zero polynomial;
    /// [`Error::NonFinite`] for non-finite coefficients, of the loops given or of the closed
    /// loop (an overflow); [`Error::TimeDomainMismatch`] as [`series`](Self::series).
    pub fn feedback(&self, h: &TransferFunction) -> Result<TransferFunction> {
        self.feedback_with_sign(h, FeedbackSign::Negative)
    }

    /// Feedback with a chosen sign: denominator `d1 d2 ∓ n1 n2` for `u = r ± H y`.
    ///
    /// # Errors
    /// As [`feedback`](Self::feedback).
    pub fn feedback_with_sign(
        &self,
        h: &TransferFunction,
        sign: FeedbackSign,
    ) -> Result<TransferFunction> {
        self.check()?;
        h.check()?;
        self.check_joint(h, "feedback")?;
        let num = &self.num * &h.den;
        let dd = &self.den * &h.den;
        let nn = &self.num * &h.num;
        let den = match sign {
            FeedbackSign::Negative => &dd + &nn,
            FeedbackSign::Positive => &dd - &nn,
        };
        if den.is_zero() {
            return Err(Error::AlgebraicLoop {
                what: "1 ∓ G H is identically zero in feedback".into(),
            });
        }
        let g = self.combined(h, num, den);
        g.check().map_err(|e| match e {
            Error::NonFinite { what, index, value } => Error::NonFinite {
                what: format!("closed-loop {what} of feedback (the coefficients overflow f64)"),
                index,
                value,
            },
            other => other,
        })?;
        Ok(g)
    }

    /// `self / other`, with an error for the zero divisor.
    ///
    /// # Errors
    /// [`Error::ZeroDenominator`] if `other` is zero.
    pub fn checked_div(&self, other: &TransferFunction) -> Result<TransferFunction> {
        if other.num.is_zero() {
            return Err(Error::ZeroDenominator);
        }
        Ok(self / other)
    }

    /// The same transfer function with a monic denominator (leading coefficient 1).
    ///
    /// A subnormal leading coefficient is divided by directly (its reciprocal overflows). Where
    /// the monic form itself overflows f64 (`5e-324 s + 1` is `s + 2e323`), numerator and
    /// denominator are instead scaled by the power of two that brings the largest coefficient
    /// to about 1: the same transfer function, with finite coefficients, but not monic. A
    /// value with non-finite coefficients is returned as it is.
    pub fn normalized(&self) -> TransferFunction {
        if self.den.is_zero() || !self.is_finite() {
            return self.clone();
        }
        let lead = self.den.leading();
        let k = 1.0 / lead;
        let (num, den) = if k.is_finite() {
            (self.num.scale(k), self.den.scale(k))
        } else {
            let div =
                |p: &Poly| Poly::from_vec_unchecked(p.coeffs().iter().map(|c| c / lead).collect());
            (div(&self.num), div(&self.den))
        };
        if num.is_finite() && den.is_finite() {
            return TransferFunction {
                num,
                den,
                ..self.clone()
            };
        }
        let big = self
            .num
            .coeffs()
            .iter()
            .chain(self.den.coeffs())
            .fold(0.0f64, |m, c| m.max(c.abs()));
        let sigma = crate::linalg::balance::power_of_two_below(big);
        let sign = lead.signum();
        TransferFunction {
            num: self.num.scale(sign / sigma),
            den: self.den.scale(sign / sigma),
            ..self.clone()
        }
    }

    /// Compares normalised coefficients: same degrees and every coefficient within
    /// `rel_tol · max(1, largest coefficient)` of the other's — the
    /// [`RelativeEq`] comparison with `epsilon = max_relative = rel_tol`.
    pub fn approx_eq(&self, other: &TransferFunction, rel_tol: f64) -> bool {
        self.relative_eq(other, rel_tol, rel_tol)
    }
}

fn rename(e: Error, what: &str) -> Error {
    match e {
        Error::NonFinite { index, value, .. } => Error::NonFinite {
            what: what.to_string(),
            index,
            value,
        },
        other => other,
    }
}

impl From<f64> for TransferFunction {
    fn from(k: f64) -> TransferFunction {
        TransferFunction::gain(k)
    }
}

impl Add for &TransferFunction {
    type Output = TransferFunction;
    fn add(self, rhs: &TransferFunction) -> TransferFunction {
        self.parallel_unchecked(rhs)
    }
}

impl Mul for &TransferFunction {
    type Output = TransferFunction;
    fn mul(self, rhs: &TransferFunction) -> TransferFunction {
        self.series_unchecked(rhs)
    }
}

impl Sub for &TransferFunction {
    type Output = TransferFunction;
    fn sub(self, rhs: &TransferFunction) -> TransferFunction {
        self + &-rhs
    }
}

impl Div for &TransferFunction {
    type Output = TransferFunction;
    fn div(self, rhs: &TransferFunction) -> TransferFunction {
        let num = &self.num * &rhs.den;
        let mut den = &self.den * &rhs.num;
        if den.is_zero() {
            den = Poly::from_vec_unchecked(vec![f64::NAN]);
        }
        self.combined(rhs, num, den)
    }
}

impl Neg for &TransferFunction {
    type Output = TransferFunction;
    fn neg(self) -> TransferFunction {
        TransferFunction {
            num: -&self.num,
            ..self.clone()
        }
    }
}

impl Neg for TransferFunction {
    type Output = TransferFunction;
    fn neg(self) -> TransferFunction {
        -&self
    }
}

forward_ops!(TransferFunction, gain; Add add, Sub sub, Mul mul, Div div);

impl TransferFunction {
    /// The transfer function in the variable `var` (`"s"`, or `"z"` for a sampled one), for
    /// `format!`: honours the precision as [`Display`](fmt::Display) does.
    ///
    /// ```
    /// use dynsys::TransferFunction;
    /// let g = TransferFunction::new(&[0.1], &[1.0, -0.9])?;
    /// assert_eq!(g.display_in("z").to_string(), "  0.1\n-------\nz - 0.9");
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn display_in<'a>(&'a self, var: &'a str) -> TfDisplay<'a> {
        TfDisplay { tf: self, var }
    }

    /// Numerator and denominator centred over a bar (one line for a denominator `1`).
    fn fraction(&self, var: &str, digits: Digits) -> String {
        let n = self.num.line(var, digits);
        let d = self.den.line(var, digits);
        if d == "1" {
            return n;
        }
        let w = n.chars().count().max(d.chars().count());
        let pad = |s: &str| {
            let l = s.chars().count();
            format!("{}{}", " ".repeat((w - l) / 2), s)
        };
        format!("{}\n{}\n{}", pad(&n), "-".repeat(w), pad(&d))
    }
}

/// A transfer function in a named variable, for `format!` (from
/// [`TransferFunction::display_in`]).
#[derive(Debug, Clone, Copy)]
pub struct TfDisplay<'a> {
    tf: &'a TransferFunction,
    var: &'a str,
}

impl fmt::Display for TfDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.tf.fraction(self.var, Digits::of(f)))
    }
}

/// A fraction on three lines in `s` (in `z` for a discrete-time one), numerator and denominator
/// centred over a bar, numbers as [`Poly`] writes them (`{:.4}`: 4 significant digits, `{:#}`:
/// the exact round trip).
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::models::fin_servo::FinServo;
/// let g = FinServo::default().forward_path_closed_form(1.0)?; // (4-306), K = 1
/// let text = g.to_string();
/// let lines: Vec<&str> = text.lines().collect();
/// assert_eq!(lines[2], "6e-7 s^3 + 0.002045 s^2 + 0.7224 s");
/// assert_eq!((lines[0].trim(), lines[1]), ("9", "-".repeat(lines[2].len()).as_str()));
/// assert_eq!(format!("{g:.3}").lines().last(), Some("6e-7 s^3 + 0.00205 s^2 + 0.722 s"));
/// # Ok::<(), dynsys::Error>(())
/// ```
impl fmt::Display for TransferFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let var = if self.is_discrete() { "z" } else { "s" };
        f.write_str(&self.fraction(var, Digits::of(f)))
    }
}

/// On normalised coefficients (monic denominators, as [`approx_eq`](TransferFunction::approx_eq)):
/// the same time domain, the same degrees and every coefficient of numerator and denominator
/// within `epsilon` of the other's. The same transfer function written with a scaled numerator and denominator
/// compares equal.
///
/// ```
/// use approx::assert_abs_diff_eq;
/// use dynsys::TransferFunction;
/// let g = TransferFunction::new(&[2.0], &[2.0, 4.0])?;      // 1 / (s + 2)
/// assert_abs_diff_eq!(g, TransferFunction::new(&[1.0], &[1.0, 2.0])?);
/// assert_abs_diff_eq!(g, TransferFunction::new(&[1.0], &[1.0, 2.001])?, epsilon = 1e-3);
/// # Ok::<(), dynsys::Error>(())
/// ```
impl approx::AbsDiffEq for TransferFunction {
    type Epsilon = f64;

    fn default_epsilon() -> f64 {
        f64::EPSILON
    }

    fn abs_diff_eq(&self, other: &TransferFunction, epsilon: f64) -> bool {
        let (a, b) = (self.normalized(), other.normalized());
        self.domain.same_as(other.domain)
            && a.num.abs_diff_eq(&b.num, epsilon)
            && a.den.abs_diff_eq(&b.den, epsilon)
    }
}

/// On normalised coefficients (monic denominators), numerator and denominator each compared
/// normwise relative as [`Poly`]'s [`RelativeEq`]: every coefficient
/// within `max(epsilon, max_relative · m)`, `m` the largest coefficient of the two
/// polynomials. [`approx_eq(other, tol)`](TransferFunction::approx_eq) is
/// `relative_eq(other, tol, tol)`.
///
/// This compares coefficients; two realisations of one system are better compared by their
/// frequency responses where the coefficients are badly scaled.
///
/// ```
/// use approx::assert_relative_eq;
/// use dynsys::prelude::*;
/// // a motor's angle: the round trip through state space keeps the coefficients to rounding
/// let g = TransferFunction::new(&[50.0], &[1.0, 62.5, 0.0])?;
/// let back = g.to_state_space()?.transfer_function(0, 0)?;
/// assert_relative_eq!(back, g, max_relative = 1e-14);
/// assert!(!approx::relative_eq!(back, g.series(&TransferFunction::gain(1.01))?));
/// # Ok::<(), dynsys::Error>(())
/// ```
impl approx::RelativeEq for TransferFunction {
    fn default_max_relative() -> f64 {
        f64::EPSILON
    }

    fn relative_eq(&self, other: &TransferFunction, epsilon: f64, max_relative: f64) -> bool {
        let (a, b) = (self.normalized(), other.normalized());
        self.domain.same_as(other.domain)
            && a.num.relative_eq(&b.num, epsilon, max_relative)
            && a.den.relative_eq(&b.den, epsilon, max_relative)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_fraction() {
        let g = TransferFunction::new(&[9.0], &[0.002, 0.7224, 0.0]).unwrap();
        let text = g.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[1], "-".repeat("0.002 s^2 + 0.7224 s".len()));
        assert_eq!(lines[2], "0.002 s^2 + 0.7224 s");
        assert_eq!(lines[0].trim(), "9");
    }

    #[test]
    fn dc_gain_cases() {
        let g = TransferFunction::new(&[9.0], &[0.002, 0.7224, 0.0]).unwrap();
        assert_eq!(g.dc_gain(), f64::INFINITY);
        assert_eq!((-&g).dc_gain(), f64::NEG_INFINITY);
        let s = TransferFunction::s();
        assert_eq!((&s / &s).dc_gain(), 1.0);
        let h = TransferFunction::new(&[2.0], &[1.0, 4.0]).unwrap();
        assert_eq!(h.dc_gain(), 0.5);
    }

    #[test]
    fn division_by_zero_does_not_panic() {
        let g = TransferFunction::gain(1.0) / TransferFunction::gain(0.0);
        assert!(!g.is_finite());
        assert!(g.poles().is_err());
        assert!(g.to_state_space().is_err());
        assert!(
            TransferFunction::gain(1.0)
                .checked_div(&TransferFunction::gain(0.0))
                .is_err()
        );
    }

    #[test]
    fn properness() {
        let g = TransferFunction::new(&[1.0, 0.0, 0.0], &[1.0, 1.0]).unwrap();
        assert!(!g.is_proper());
        assert!(matches!(
            g.to_state_space(),
            Err(Error::Improper {
                num_degree: 2,
                den_degree: 1
            })
        ));
        let b = TransferFunction::new(&[2.0, 1.0], &[1.0, 3.0]).unwrap();
        assert!(b.is_proper() && !b.is_strictly_proper());
        let ss = b.to_state_space().unwrap();
        assert_eq!(ss.d()[(0, 0)], 2.0);
    }
}
