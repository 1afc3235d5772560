//! The zero-pole-gain form of SISO models, `G(s) = k Π(s − zᵢ) / Π(s − pⱼ)`, and its
//! conversions to and from transfer functions and state space (all in this file, so the type
//! files never import each other).
//!
//! The gain k is the ratio of the leading coefficients (python-control's and MATLAB's `zpk`
//! convention), not the dc gain.

use nalgebra::DMatrix;
use num_complex::Complex64;

use std::fmt;

use crate::error::{Error, Result, check_index};
use crate::format::{Digits, real};
use crate::linalg::conjugate::pair_conjugates;
use crate::linalg::tolerance::REAL_ROOT;
use crate::poly::Poly;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// A SISO model in zero-pole-gain form, `G(s) = k Π(s − zᵢ) / Π(s − pⱼ)`.
///
/// Validated by [`Zpk::new`] (deserialisation too): finite values, complex zeros and poles in conjugate pairs (so
/// that G is real). Zeros and poles are kept sorted by real part, then imaginary part, with
/// each pair exactly conjugate.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::Zpk;
/// // fin servo with La neglected, K = 1: G(s) = 4500 / (s (s + 361.2)) (4-S-2)
/// let g = Zpk::new(&[], &[Complex64::new(0.0, 0.0), Complex64::new(-361.2, 0.0)], 4500.0)?;
/// let tf = g.to_tf()?;
/// assert!(tf.approx_eq(&TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?, 1e-14));
/// let back = tf.to_zpk()?;
/// assert!((back.poles()[0].re + 361.2).abs() < 1e-12 && back.gain() == 4500.0);
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawZpk"))]
pub struct Zpk {
    zeros: Vec<Complex64>,
    poles: Vec<Complex64>,
    gain: f64,
}

/// A [`Zpk`] as serialised, validated by [`Zpk::new`] on deserialisation (finite values,
/// conjugate pairs).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawZpk {
    zeros: Vec<Complex64>,
    poles: Vec<Complex64>,
    gain: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<RawZpk> for Zpk {
    type Error = crate::error::Error;
    fn try_from(r: RawZpk) -> Result<Zpk> {
        Zpk::new(&r.zeros, &r.poles, r.gain)
    }
}

/// The factors of roots sorted as [`Zpk`] keeps them: `s` for a root at the origin,
/// `(s + 2)` for a real root, `(s^2 + 0.2 s + 1)` for a conjugate pair (MATLAB's `zpk`
/// display), a repeated factor once with its power; the origin's factors first.
fn factors(roots: &[Complex64], digits: Digits) -> String {
    let (origin, rest): (Vec<Complex64>, Vec<Complex64>) =
        roots.iter().partition(|r| r.norm() == 0.0);
    let roots: Vec<Complex64> = origin.into_iter().chain(rest).collect();
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < roots.len() {
        let r = roots[i];
        let (factor, used) = if r.im == 0.0 {
            let f = if r.re == 0.0 {
                "s".to_string()
            } else {
                let sign = if r.re < 0.0 { '+' } else { '-' };
                format!("(s {sign} {})", real(r.re.abs(), digits))
            };
            (f, 1)
        } else {
            // a pair: (s - z)(s - z̄) = s^2 - 2 Re z s + |z|^2
            let (b, c) = (-2.0 * r.re, r.norm_sqr());
            let mid = match b {
                0.0 => String::new(),
                b if b < 0.0 => format!(" - {} s", real(-b, digits)),
                b => format!(" + {} s", real(b, digits)),
            };
            (format!("(s^2{mid} + {})", real(c, digits)), 2)
        };
        parts.push(factor);
        i += used.min(roots.len() - i);
    }
    let mut out: Vec<String> = Vec::new();
    let mut k = 0;
    while k < parts.len() {
        let n = parts[k..].iter().take_while(|p| **p == parts[k]).count();
        out.push(if n > 1 {
            format!("{}^{n}", parts[k])
        } else {
            parts[k].clone()
        });
        k += n;
    }
    out.join(" ")
}

/// Factored, as MATLAB's `zpk` displays it: the gain and the zeros' factors over the poles'
/// (`(s + 2)`, `s` for a root at the origin, `(s^2 + 0.2 s + 1)` for a conjugate pair), numbers
/// as [`Poly`] writes them (`{:.4}`: 4 significant digits, `{:#}` the exact round trip); one
/// line without poles.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::Zpk;
/// let c = |re: f64, im: f64| Complex64::new(re, im);
/// // fin servo with La neglected, K = 1 (4-S-2)
/// let g = Zpk::new(&[], &[c(0.0, 0.0), c(-361.2, 0.0)], 4500.0)?;
/// assert_eq!(g.to_string(), "    4500\n-------------\ns (s + 361.2)");
/// // 0.1² + 0.995² = 1.000025
/// let h = Zpk::new(&[c(-1.0, 0.0)], &[c(-0.1, 0.995), c(-0.1, -0.995), c(-2.0, 0.0)], 2.0)?;
/// assert_eq!(h.to_string().lines().last(), Some("(s + 2) (s^2 + 0.2 s + 1.000025)"));
/// assert_eq!(format!("{h:.3}").lines().last(), Some("(s + 2) (s^2 + 0.2 s + 1)"));
/// # Ok::<(), dynsys::Error>(())
/// ```
impl fmt::Display for Zpk {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let digits = Digits::of(f);
        let z = factors(&self.zeros, digits);
        let num = match (z.is_empty(), self.gain) {
            (true, k) => real(k, digits),
            (false, 1.0) => z,
            (false, -1.0) => format!("-{z}"),
            (false, k) => format!("{} {z}", real(k, digits)),
        };
        let den = factors(&self.poles, digits);
        if den.is_empty() {
            return f.write_str(&num);
        }
        let w = num.chars().count().max(den.chars().count());
        let centre = |s: &str| format!("{}{s}", " ".repeat((w - s.chars().count()) / 2));
        write!(f, "{}\n{}\n{}", centre(&num), "-".repeat(w), centre(&den))
    }
}

impl Zpk {
    /// `k Π(s − zᵢ) / Π(s − pⱼ)`.
    ///
    /// A value whose imaginary part is within `1e-10` of the largest magnitude of its list is
    /// taken as real (as [`Poly::from_roots`] does); complex values must pair with their
    /// conjugates to within `1e-6` relative, and each pair is made exactly conjugate.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite zero, pole or gain; [`Error::Invalid`] for a
    /// complex value without its conjugate.
    pub fn new(zeros: &[Complex64], poles: &[Complex64], gain: f64) -> Result<Zpk> {
        crate::error::check_finite("zpk gain", &[gain])?;
        Ok(Zpk {
            zeros: conjugate_closed("zeros", zeros)?,
            poles: conjugate_closed("poles", poles)?,
            gain,
        })
    }

    /// The zeros, sorted by real part then imaginary part.
    pub fn zeros(&self) -> &[Complex64] {
        &self.zeros
    }

    /// The poles, sorted by real part then imaginary part.
    pub fn poles(&self) -> &[Complex64] {
        &self.poles
    }

    /// The gain k (ratio of the leading coefficients of numerator and denominator).
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// `deg D − deg N` (negative for an improper model).
    pub fn relative_degree(&self) -> isize {
        if self.gain == 0.0 {
            return self.poles.len() as isize;
        }
        self.poles.len() as isize - self.zeros.len() as isize
    }

    /// `G(s)` from the factors (no polynomial coefficients: accurate near clustered roots).
    pub fn eval(&self, s: Complex64) -> Complex64 {
        let num = self
            .zeros
            .iter()
            .fold(Complex64::new(self.gain, 0.0), |acc, z| acc * (s - z));
        self.poles.iter().fold(num, |acc, p| acc / (s - p))
    }

    /// `G(jω)` for every ω (rad/s).
    pub fn freq_response(&self, w: &[f64]) -> Vec<Complex64> {
        w.iter()
            .map(|&w| self.eval(Complex64::new(0.0, w)))
            .collect()
    }

    /// The steady-state gain `lim_{s→0} G(s)`: zeros and poles at the origin cancel first; a
    /// remaining pole there gives ±∞ (the sign of `G(0+)`), as [`TransferFunction::dc_gain`].
    pub fn dc_gain(&self) -> f64 {
        if self.gain == 0.0 {
            return 0.0;
        }
        let at_origin = |v: &[Complex64]| v.iter().filter(|z| z.norm() == 0.0).count();
        let (nz, np) = (at_origin(&self.zeros), at_origin(&self.poles));
        let prod = |v: &[Complex64]| {
            v.iter()
                .filter(|z| z.norm() != 0.0)
                .fold(Complex64::new(1.0, 0.0), |acc, z| acc * -z)
        };
        let value = self.gain * (prod(&self.zeros) / prod(&self.poles)).re;
        match nz.cmp(&np) {
            std::cmp::Ordering::Equal => value,
            std::cmp::Ordering::Greater => 0.0,
            std::cmp::Ordering::Less => f64::INFINITY.copysign(value),
        }
    }

    /// The transfer function `k Π(s − zᵢ) / Π(s − pⱼ)` with the polynomials multiplied out.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if the coefficients overflow.
    pub fn to_tf(&self) -> Result<TransferFunction> {
        let num = Poly::from_roots(&self.zeros)?.scale(self.gain);
        TransferFunction::from_polys(num, Poly::from_roots(&self.poles)?)
    }

    /// A state-space realisation as a cascade of first- and second-order sections (each a
    /// conjugate pair or two real poles, with at most as many zeros), better conditioned than
    /// one companion form of the whole polynomial. The gain sits in the first section.
    ///
    /// # Errors
    /// [`Error::Improper`] for more zeros than poles.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// use dynsys::structure::Zpk;
    /// let c = |re, im| Complex64::new(re, im);
    /// let g = Zpk::new(&[c(-1.0, 0.0)], &[c(-2.0, 3.0), c(-2.0, -3.0), c(-5.0, 0.0)], 7.0)?;
    /// let ss = g.to_state_space()?;
    /// let s = c(0.0, 1.5);
    /// assert!((ss.eval(s)[(0, 0)] - g.eval(s)).norm() < 1e-14);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn to_state_space(&self) -> Result<StateSpace> {
        if self.relative_degree() < 0 {
            return Err(Error::Improper {
                num_degree: self.zeros.len(),
                den_degree: self.poles.len(),
            });
        }
        if self.gain == 0.0 {
            // the zero system with the poles as (unobservable) states
            let tf = TransferFunction::from_polys(Poly::zero(), Poly::from_roots(&self.poles)?)?;
            return tf.to_state_space();
        }
        let pole_groups = groups(&self.poles);
        let mut zero_groups = groups(&self.zeros);
        // quadratic zero groups first, into quadratic pole sections; then single zeros
        zero_groups.sort_by_key(|g| std::cmp::Reverse(g.len()));
        let mut sections: Vec<(Vec<Complex64>, Vec<Complex64>)> =
            pole_groups.into_iter().map(|p| (p, Vec::new())).collect();
        sections.sort_by_key(|s| std::cmp::Reverse(s.0.len()));
        // (a proper model always has room: k zero pairs need k of its ⌊n/2⌋ quadratic sections)
        let no_room = || Error::Invalid {
            what: "zpk to state space: no section left for a zero".into(),
        };
        for zg in zero_groups {
            let slot = if zg.len() == 2 {
                sections
                    .iter_mut()
                    .find(|s| s.0.len() == 2 && s.1.is_empty())
            } else {
                sections.iter_mut().find(|s| s.1.len() < s.0.len())
            };
            slot.ok_or_else(no_room)?.1.extend(zg);
        }
        let mut out = StateSpace::from_gain(DMatrix::from_element(1, 1, self.gain))?;
        for (poles, zeros) in sections {
            let tf =
                TransferFunction::from_polys(Poly::from_roots(&zeros)?, Poly::from_roots(&poles)?)?;
            out = out.series(&tf.to_state_space()?)?;
        }
        Ok(out)
    }
}

/// Zeros or poles split into groups of one real value, two real values, or a conjugate pair
/// (each a factor of degree ≤ 2 with real coefficients); the input is conjugate-closed.
fn groups(v: &[Complex64]) -> Vec<Vec<Complex64>> {
    let mut out = Vec::new();
    let mut reals: Vec<Complex64> = Vec::new();
    for &z in v {
        if z.im == 0.0 {
            reals.push(z);
        } else if z.im > 0.0 {
            out.push(vec![z, z.conj()]);
        }
    }
    for pair in reals.chunks(2) {
        out.push(pair.to_vec());
    }
    out
}

/// Checks finiteness and conjugate pairing; returns the values sorted with exact pairs.
fn conjugate_closed(what: &str, v: &[Complex64]) -> Result<Vec<Complex64>> {
    for (index, z) in v.iter().enumerate() {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(Error::NonFinite {
                what: format!("zpk {what}"),
                index,
                value: if z.re.is_finite() { z.im } else { z.re },
            });
        }
    }
    let scale = v.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tol = REAL_ROOT * scale.max(f64::MIN_POSITIVE);
    let conj = pair_conjugates(v, |z| z.im.abs() <= tol);
    if let Some(&i) = conj.unpaired.first() {
        return Err(Error::Invalid {
            what: format!(
                "zpk {what}: {} {:+}j has no complex-conjugate partner",
                v[i].re, v[i].im
            ),
        });
    }
    let mut out: Vec<Complex64> = conj
        .reals
        .iter()
        .map(|&i| Complex64::new(v[i].re, 0.0))
        .collect();
    for &(i, j) in &conj.pairs {
        let z = crate::linalg::conjugate::symmetric(v[i], v[j]);
        out.push(z);
        out.push(z.conj());
    }
    out.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Ok(out)
}

impl TransferFunction {
    /// The zero-pole-gain form: roots of numerator and denominator, gain the ratio of their
    /// leading coefficients (0 for the zero transfer function, which then has no zeros).
    ///
    /// # Errors
    /// As [`poles`](Self::poles) and [`zeros`](Self::zeros).
    pub fn to_zpk(&self) -> Result<Zpk> {
        self.check()?;
        let poles = self.poles()?;
        if self.num().is_zero() {
            return Zpk::new(&[], &poles, 0.0);
        }
        Zpk::new(
            &self.zeros()?,
            &poles,
            self.num().leading() / self.den().leading(),
        )
    }
}

impl StateSpace {
    /// The zero-pole-gain form of the transfer function from `input` to `output`: the poles
    /// are the eigenvalues of A, the zeros the invariant zeros of the SISO subsystem
    /// ([`zeros`](Self::zeros); nothing is cancelled — use [`minreal`](Self::minreal) first
    /// for that), and the gain is `d` when `d ≠ 0`, else the first non-zero Markov parameter
    /// `c A^{r−1} b`, r the relative degree `n − #zeros`.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad index; as [`zeros`](Self::zeros).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[2.0, 6.0], &[1.0, 3.0, 2.0])?;   // 2 (s + 3) / ((s + 1)(s + 2))
    /// let z = g.to_state_space()?.to_zpk(0, 0)?;
    /// assert!((z.gain() - 2.0).abs() < 1e-14 && (z.zeros()[0].re + 3.0).abs() < 1e-13);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn to_zpk(&self, output: usize, input: usize) -> Result<Zpk> {
        check_index("output", output, self.n_outputs())?;
        check_index("input", input, self.n_inputs())?;
        let sub = self.select_outputs(&[output])?.select_inputs(&[input])?;
        let poles = sub.poles()?;
        let d = sub.d()[(0, 0)];
        let zeros = sub.zeros()?;
        if d != 0.0 {
            return Zpk::new(&zeros, &poles, d);
        }
        let n = sub.n_states();
        let r = n.saturating_sub(zeros.len());
        if r == 0 {
            return Zpk::new(&[], &poles, 0.0);
        }
        // c A^{r−1} b
        let mut v = sub.b().column(0).into_owned();
        for _ in 1..r {
            v = sub.a() * v;
        }
        let gain = (sub.c().row(0) * v)[(0, 0)];
        if gain == 0.0 {
            return Zpk::new(&[], &poles, 0.0);
        }
        Zpk::new(&zeros, &poles, gain)
    }
}

impl TryFrom<&Zpk> for TransferFunction {
    type Error = Error;
    fn try_from(z: &Zpk) -> Result<TransferFunction> {
        z.to_tf()
    }
}

impl TryFrom<&Zpk> for StateSpace {
    type Error = Error;
    fn try_from(z: &Zpk) -> Result<StateSpace> {
        z.to_state_space()
    }
}

impl TryFrom<&TransferFunction> for Zpk {
    type Error = Error;
    fn try_from(g: &TransferFunction) -> Result<Zpk> {
        g.to_zpk()
    }
}
