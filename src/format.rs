//! How numbers print: as a person writes them, not as a machine stores them.
//!
//! Every `Display` of the crate ([`Poly`](crate::Poly),
//! [`TransferFunction`](crate::TransferFunction), [`StateSpace`](crate::StateSpace),
//! [`Response`](crate::sim::Response), [`StepInfo`](crate::sim::StepInfo)) writes its numbers
//! by one rule, which the wrappers of this module offer for numbers of your own:
//!
//! - **`{}`**: the fewest digits that give the value back to 15 significant digits, the
//!   precision every `f64` keeps through a decimal round trip. The last bit or two of a
//!   computed value, rounding noise, is not shown: `0.1 + 0.2` prints `0.3`, the fin servo's
//!   `0.002045000000000001` prints `0.002045`.
//! - **`{:.4}`**: 4 *significant* digits (as C's `%.4g`, python-control's and MATLAB's
//!   displays), trailing zeros dropped — coefficients span many decades, so a count of
//!   decimals would show `0.0000` for the `6e-7` of the fin servo.
//! - **`{:#}`**: the exact shortest round trip (Rust's own `{}` of an `f64`, up to 17 digits).
//! - **Exponent form** below `1e-4` and from `1e6` on, as Rust writes it: `6e-7`, `2.6e-112`,
//!   `1.5e6`; positional between: `0.002045`, `4500`, `361.2`. Zero is `0` (never `-0`).
//! - Widths and alignment (`{:>10}`) apply to the whole number; numbers align right by
//!   default.
//!
//! ```
//! use dynsys::format::{complex, number, roots};
//! use num_complex::Complex64;
//! assert_eq!(number(0.1 + 0.2).to_string(), "0.3");
//! assert_eq!(format!("{:#}", number(0.1 + 0.2)), "0.30000000000000004");
//! assert_eq!(number(6.000000000000001e-7).to_string(), "6e-7");
//! assert_eq!(format!("{:.4}", number(0.5050000000000001)), "0.505");
//! assert_eq!(format!("{:.3}", number(2.0f64.sqrt())), "1.41");
//! assert_eq!(number(-0.0).to_string(), "0");
//! assert_eq!(format!("[{:>6}]", number(4500.0)), "[  4500]");
//! assert_eq!(complex(Complex64::new(-0.1, -0.995)).to_string(), "-0.1 - 0.995j");
//! let p = [Complex64::new(-0.1, 0.995), Complex64::new(-0.1, -0.995), Complex64::new(-3.0, 0.0)];
//! assert_eq!(roots(&p).to_string(), "-0.1 ± 0.995j, -3");
//! ```

use std::fmt;

use nalgebra::DMatrix;
use num_complex::Complex64;

/// Significant digits of the default `{}`: 15, the most that every `f64` keeps through a
/// decimal round trip (`f64::DIGITS`).
pub const DEFAULT_DIGITS: usize = f64::DIGITS as usize;

/// Decimal exponents below this print in exponent form (`1e-5`, not `0.00001`), as Python's
/// `repr`.
const EXPONENT_BELOW: i32 = -4;

/// Decimal exponent from which magnitudes print in exponent form (`1e6`, `1.5e6`): a control
/// engineer's coefficients reach thousands routinely, millions rarely.
const EXPONENT_FROM: i32 = 6;

/// How many digits a number shows: a count of significant digits, or the exact shortest
/// round trip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Digits {
    /// Rounded to this many significant digits (1 ..= 17), trailing zeros dropped.
    Significant(usize),
    /// Rust's shortest representation that reads back to the same `f64`.
    RoundTrip,
}

impl Digits {
    /// The digits a formatter asks for: `{:#}` the round trip, `{:.n}` `n` significant digits,
    /// else [`DEFAULT_DIGITS`].
    pub(crate) fn of(f: &fmt::Formatter<'_>) -> Digits {
        if f.alternate() {
            Digits::RoundTrip
        } else {
            Digits::Significant(f.precision().unwrap_or(DEFAULT_DIGITS).clamp(1, 17))
        }
    }
}

/// `x` written by the module's rule (see the [module docs](self)).
pub(crate) fn real(x: f64, digits: Digits) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    if x == 0.0 {
        return "0".into();
    }
    // scientific form first: it rounds to the digits asked for, carries included (9.99 -> 1e1)
    let sci = match digits {
        Digits::RoundTrip => format!("{x:e}"),
        Digits::Significant(n) => format!("{:.*e}", n - 1, x),
    };
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let all: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let digits = all.trim_end_matches('0');
    let digits = if digits.is_empty() { "0" } else { digits };
    let sign = if x < 0.0 { "-" } else { "" };
    if !(EXPONENT_BELOW..EXPONENT_FROM).contains(&exp) {
        let (lead, rest) = digits.split_at(1);
        let dot = if rest.is_empty() { "" } else { "." };
        return format!("{sign}{lead}{dot}{rest}e{exp}");
    }
    if exp >= 0 {
        let int_len = exp as usize + 1;
        if digits.len() <= int_len {
            format!("{sign}{digits}{}", "0".repeat(int_len - digits.len()))
        } else {
            let (int, frac) = digits.split_at(int_len);
            format!("{sign}{int}.{frac}")
        }
    } else {
        format!("{sign}0.{}{digits}", "0".repeat((-exp - 1) as usize))
    }
}

/// `z` as `a + bj`, `a - bj`, `bj` or `a` (a zero part is left out).
pub(crate) fn complex_string(z: Complex64, digits: Digits) -> String {
    if z.im == 0.0 || z.im.is_nan() && z.re.is_nan() {
        return real(z.re, digits);
    }
    if z.re == 0.0 {
        return format!("{}j", real(z.im, digits));
    }
    let sign = if z.im < 0.0 { '-' } else { '+' };
    format!(
        "{} {sign} {}j",
        real(z.re, digits),
        real(z.im.abs(), digits)
    )
}

/// Writes `s` padded to the formatter's width and alignment (right by default), without the
/// truncation `Formatter::pad` applies to strings with a precision.
pub(crate) fn pad(f: &mut fmt::Formatter<'_>, s: &str) -> fmt::Result {
    let len = s.chars().count();
    let width = f.width().unwrap_or(0);
    if len >= width {
        return f.write_str(s);
    }
    let n = width - len;
    let (left, right) = match f.align() {
        Some(fmt::Alignment::Left) => (0, n),
        Some(fmt::Alignment::Center) => (n / 2, n - n / 2),
        Some(fmt::Alignment::Right) | None => (n, 0),
    };
    let fill = f.fill();
    for _ in 0..left {
        write!(f, "{fill}")?;
    }
    f.write_str(s)?;
    for _ in 0..right {
        write!(f, "{fill}")?;
    }
    Ok(())
}

/// A real number that prints by the module's rule (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

/// `x` as a [`Number`]: `format!("{:.4}", number(x))`.
pub fn number(x: f64) -> Number {
    Number(x)
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        pad(f, &real(self.0, Digits::of(f)))
    }
}

/// A complex number that prints as `-0.1 + 0.995j` (`j` as python-control and electrical
/// engineers write it), each part by the module's rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexNumber(pub Complex64);

/// `z` as a [`ComplexNumber`].
pub fn complex(z: Complex64) -> ComplexNumber {
    ComplexNumber(z)
}

impl fmt::Display for ComplexNumber {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        pad(f, &complex_string(self.0, Digits::of(f)))
    }
}

/// A list of roots (poles, zeros) that prints comma-separated, each complex-conjugate pair
/// once as `-0.1 ± 0.995j` (a pair: the two print the same real part and the same imaginary
/// magnitude at the digits asked for), `none` for an empty list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roots<'a>(pub &'a [Complex64]);

/// `r` as [`Roots`]: `println!("poles {}", roots(&g.poles()?))`.
pub fn roots(r: &[Complex64]) -> Roots<'_> {
    Roots(r)
}

/// The roots written as [`Roots`] prints them, one string each (a pair is one string).
pub(crate) fn root_strings(r: &[Complex64], digits: Digits) -> Vec<String> {
    let key = |z: &Complex64| (real(z.re, digits), real(z.im.abs(), digits));
    let mut used = vec![false; r.len()];
    let mut out = Vec::new();
    for i in 0..r.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let z = r[i];
        if z.im != 0.0 && z.im.is_finite() {
            let k = key(&z);
            let partner = (i + 1..r.len())
                .find(|&j| !used[j] && (r[j].im < 0.0) == (z.im > 0.0) && key(&r[j]) == k);
            if let Some(j) = partner {
                used[j] = true;
                out.push(if z.re == 0.0 {
                    format!("±{}j", k.1)
                } else {
                    format!("{} ± {}j", k.0, k.1)
                });
                continue;
            }
        }
        out.push(complex_string(z, digits));
    }
    out
}

impl fmt::Display for Roots<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = root_strings(self.0, Digits::of(f));
        if list.is_empty() {
            return pad(f, "none");
        }
        pad(f, &list.join(", "))
    }
}

/// A matrix that prints as an aligned block, one row a line, each column right-aligned:
///
/// ```
/// use dynsys::format::matrix;
/// use nalgebra::dmatrix;
/// let a = dmatrix![0.0, 1.0; -4500.0, -361.2];
/// assert_eq!(matrix(&a).to_string(), "[     0       1 ]\n[ -4500  -361.2 ]");
/// assert_eq!(format!("{:.2}", matrix(&dmatrix![2.6e-112, 1.0 / 3.0])), "[ 2.6e-112  0.33 ]");
/// ```
///
/// A matrix without rows or columns prints its size, `[] (0×2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Matrix<'a>(pub &'a DMatrix<f64>);

/// `m` as a [`Matrix`].
pub fn matrix(m: &DMatrix<f64>) -> Matrix<'_> {
    Matrix(m)
}

/// The rows of `m` as aligned lines `[ a  b ]`, or `[] (r×c)` for an empty matrix.
pub(crate) fn matrix_lines(m: &DMatrix<f64>, digits: Digits) -> Vec<String> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return vec![format!("[] ({}×{})", m.nrows(), m.ncols())];
    }
    let cells: Vec<Vec<String>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| real(m[(i, j)], digits)).collect())
        .collect();
    let widths: Vec<usize> = (0..m.ncols())
        .map(|j| {
            cells
                .iter()
                .map(|r| r[j].chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    cells
        .iter()
        .map(|row| {
            let body: Vec<String> = row
                .iter()
                .zip(&widths)
                .map(|(c, &w)| format!("{c:>w$}"))
                .collect();
            format!("[ {} ]", body.join("  "))
        })
        .collect()
}

/// `name = ` before the first line of `m`'s block, the other lines indented to match.
pub(crate) fn labelled_matrix(name: &str, m: &DMatrix<f64>, digits: Digits) -> String {
    let head = format!("{name} = ");
    let indent = " ".repeat(head.chars().count());
    matrix_lines(m, digits)
        .iter()
        .enumerate()
        .map(|(i, l)| format!("{}{l}", if i == 0 { &head } else { &indent }))
        .collect::<Vec<_>>()
        .join("\n")
}

impl fmt::Display for Matrix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&matrix_lines(self.0, Digits::of(f)).join("\n"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(x: f64) -> String {
        real(x, Digits::Significant(DEFAULT_DIGITS))
    }

    #[test]
    fn positional_and_exponent_forms() {
        // the fin servo's forward path, as its product computes it
        assert_eq!(s(0.002045000000000001), "0.002045");
        assert_eq!(s(6.000000000000001e-7), "6e-7");
        assert_eq!(s(0.7224), "0.7224");
        assert_eq!(s(4500.0), "4500");
        assert_eq!(s(150.0), "150");
        assert_eq!(s(-361.2), "-361.2");
        assert_eq!(s(0.0001), "0.0001");
        assert_eq!(s(0.00001), "1e-5");
        assert_eq!(s(999999.0), "999999");
        assert_eq!(s(1e6), "1e6");
        assert_eq!(s(-1.5e6), "-1.5e6");
        assert_eq!(s(2.6e-112), "2.6e-112");
        assert_eq!(s(1.0), "1");
        assert_eq!(s(10.0), "10");
        assert_eq!(s(0.5), "0.5");
        assert_eq!(s(-0.0), "0");
        assert_eq!(s(f64::NAN), "NaN");
        assert_eq!(s(f64::NEG_INFINITY), "-inf");
        assert_eq!(s(f64::MAX), "1.79769313486232e308");
        assert_eq!(s(f64::MIN_POSITIVE), "2.2250738585072e-308");
    }

    #[test]
    fn significant_digits_round_and_carry() {
        let n = |x: f64, d: usize| real(x, Digits::Significant(d));
        assert_eq!(n(0.5050000000000001, 4), "0.505");
        assert_eq!(n(9.996, 3), "10");
        assert_eq!(n(99999.7, 5), "100000");
        assert_eq!(n(999999.7, 6), "1e6");
        assert_eq!(n(0.000099996, 4), "0.0001");
        assert_eq!(n(0.0000099996, 4), "1e-5");
        assert_eq!(n(2.0f64.sqrt(), 1), "1");
        assert_eq!(n(1234.5678, 2), "1200");
        // 17 digits and the round trip: every f64 reads back exactly
        for x in [0.1 + 0.2, 1.0 / 3.0, 6.000000000000001e-7, 123456.789e-10] {
            assert_eq!(n(x, 17).parse::<f64>().unwrap(), x);
            assert_eq!(real(x, Digits::RoundTrip).parse::<f64>().unwrap(), x);
        }
        assert_eq!(real(0.1 + 0.2, Digits::RoundTrip), "0.30000000000000004");
    }

    #[test]
    fn default_digits_read_back_to_fifteen_digits() {
        // an independent check: the printed value agrees with the value to 15 significant
        // digits (relative 5e-15 covers the rounding of the 15th digit)
        const FIFTEEN_DIGITS: f64 = 5e-15;
        let mut x = 0.123_456_789_012_345_68_f64;
        for _ in 0..400 {
            x *= -1.7;
            let back: f64 = s(x).parse().unwrap();
            assert!(
                (back - x).abs() <= FIFTEEN_DIGITS * x.abs(),
                "{x} -> {}",
                s(x)
            );
        }
    }

    #[test]
    fn complex_and_root_lists() {
        let c = |re: f64, im: f64| Complex64::new(re, im);
        let d = Digits::Significant(DEFAULT_DIGITS);
        assert_eq!(complex_string(c(-0.1, 0.995), d), "-0.1 + 0.995j");
        assert_eq!(complex_string(c(0.0, -2.0), d), "-2j");
        assert_eq!(complex_string(c(-3.0, 0.0), d), "-3");
        let r = [
            c(-3.0, 0.0),
            c(-0.1, -0.995),
            c(0.0, 2.0),
            c(-0.1, 0.995),
            c(0.0, -2.0),
        ];
        assert_eq!(root_strings(&r, d), ["-3", "-0.1 ± 0.995j", "±2j"]);
        // not conjugates: printed apart
        let r = [c(-1.0, 1.0), c(-2.0, -1.0)];
        assert_eq!(root_strings(&r, d), ["-1 + 1j", "-2 - 1j"]);
        // conjugates at 4 digits, not at 15
        let r = [c(-1.0, 1.0 + 1e-9), c(-1.0, -1.0)];
        assert_eq!(root_strings(&r, Digits::Significant(4)), ["-1 ± 1j"]);
        assert_eq!(root_strings(&r, d).len(), 2);
        assert_eq!(Roots(&[]).to_string(), "none");
    }

    #[test]
    fn matrices_align() {
        let m = DMatrix::from_row_slice(2, 3, &[1.0, -0.5, 1e-7, 100.0, 2.0, 0.0]);
        assert_eq!(
            Matrix(&m).to_string(),
            "[   1  -0.5  1e-7 ]\n[ 100     2     0 ]"
        );
        assert_eq!(
            labelled_matrix("B", &m, Digits::Significant(3)),
            "B = [   1  -0.5  1e-7 ]\n    [ 100     2     0 ]"
        );
        assert_eq!(Matrix(&DMatrix::zeros(0, 2)).to_string(), "[] (0×2)");
    }

    #[test]
    fn width_and_alignment() {
        assert_eq!(format!("{:>8.3}|", Number(1.23456)), "    1.23|");
        assert_eq!(format!("{:<8}|", Number(-2.0)), "-2      |");
        assert_eq!(format!("{:^7}|", Number(1.5)), "  1.5  |");
        assert_eq!(format!("{:*>5}", Number(7.0)), "****7");
    }
}
