//! The crate's one error type.
//!
//! Every variant says what was wrong and carries the offending values, so a caller can match on
//! it and a person reading the message can see the culprit. Numerical failure (a singular matrix,
//! an iteration that did not converge, a simulation that diverged) is an error too, never a panic.

use std::fmt;

use num_complex::Complex64;

/// Result type of every fallible function of the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in `dynsys`.
///
/// The type is `Send + Sync + 'static`, implements [`std::error::Error`], and is
/// `#[non_exhaustive]`: match with a wildcard arm.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite is NaN or infinite.
    NonFinite {
        /// What the value belongs to, e.g. `"matrix A"` or `"denominator"`.
        what: String,
        /// Position of the value (row-major index for matrices, coefficient index for
        /// polynomials, sample index for signals).
        index: usize,
        /// The value itself.
        value: f64,
    },
    /// An entry of a matrix that must be finite is NaN or infinite.
    NonFiniteEntry {
        /// The matrix, e.g. `"matrix A"`.
        what: String,
        /// Row of the entry (from 0).
        row: usize,
        /// Column of the entry (from 0).
        column: usize,
        /// The value itself.
        value: f64,
    },
    /// A list of coefficients or samples is empty where at least one value is needed.
    Empty {
        /// What was empty.
        what: String,
    },
    /// A transfer function's denominator is the zero polynomial.
    ZeroDenominator,
    /// An improper transfer function (numerator degree above the denominator's) was asked for
    /// something only proper ones have, such as a state-space realisation.
    Improper {
        /// Degree of the numerator.
        num_degree: usize,
        /// Degree of the denominator.
        den_degree: usize,
    },
    /// Matrix or vector sizes do not fit together.
    DimensionMismatch {
        /// Which value has the wrong size, and what it must fit, e.g.
        /// `"matrix B (must have as many rows as A)"`.
        what: String,
        /// The size it must have (rows, columns); vectors use (length, 1).
        expected: (usize, usize),
        /// The size it has.
        found: (usize, usize),
    },
    /// A vector or slice has the wrong length, or a count (of inputs, outputs, states) does not
    /// fit.
    LengthMismatch {
        /// Which value has the wrong length, and what it must fit, e.g.
        /// `"initial state x0 (one value per state)"`.
        what: String,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// An index (output, input, state, node, …) is out of range.
    IndexOutOfRange {
        /// What was indexed, e.g. `"output"`.
        what: String,
        /// The index given.
        index: usize,
        /// The number of valid indices.
        len: usize,
    },
    /// A parameter has a value outside its valid range.
    InvalidParameter {
        /// Name of the parameter, e.g. `"La"` or `"step size h"`.
        name: String,
        /// The value given.
        value: f64,
        /// What the value must be, e.g. `"must be positive"`.
        reason: String,
    },
    /// A matrix that must be inverted is singular (or numerically so).
    Singular {
        /// What was being inverted or solved, e.g. `"I + D1 D2 in feedback"`.
        what: String,
    },
    /// An algebraic loop in an interconnection has no unique solution.
    AlgebraicLoop {
        /// Where the loop is.
        what: String,
    },
    /// An iterative method did not converge.
    NotConverged {
        /// Which method, e.g. `"Newton equilibrium search"`.
        what: String,
        /// Iterations performed.
        iterations: usize,
        /// Size of the residual (or of the last correction) when it stopped.
        residual: f64,
    },
    /// A simulation's state stopped being finite.
    Diverged {
        /// Time at which a non-finite value appeared.
        time: f64,
        /// Index of the step that produced it.
        step: usize,
        /// Index of the first non-finite state.
        state: usize,
    },
    /// A named signal or node that does not exist was referenced.
    UnknownSignal {
        /// The name.
        name: String,
    },
    /// A signal is driven more than once: by two block outputs, or by a block output and as an
    /// external input.
    DuplicateSignal {
        /// The name.
        name: String,
    },
    /// The same name is listed twice among the external inputs of an interconnection.
    DuplicateInput {
        /// The name.
        name: String,
    },
    /// A fixed RK4 step that makes a stable or marginally stable mode of the model unstable:
    /// `|R(h λ)| > 1` for the RK4 stability polynomial `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`.
    UnstableStep {
        /// The step of the run (s).
        step: f64,
        /// The mode λ (an eigenvalue of A, or of the Jacobian at the start of a nonlinear run)
        /// with `Re λ ≤ 0` that the step turns unstable.
        mode: num_complex::Complex64,
        /// The growth `|R(h λ)|` of that mode per step (above 1).
        growth: f64,
        /// The largest step at which every stable and marginal mode stays stable (s).
        largest_stable_step: f64,
    },
    /// A size a caller asked for (steps of a run, samples to store, points, an order) is beyond
    /// its documented limit; refused before any work starts.
    TooLarge {
        /// What was asked for, e.g. `"steps of the run"`.
        what: String,
        /// The size asked for (a count; a float because it may exceed `usize`).
        requested: f64,
        /// The documented limit.
        limit: f64,
    },
    /// Anything else that is invalid, with an explanation.
    Invalid {
        /// What was wrong.
        what: String,
    },
    /// A combinatorial enumeration (loops, paths, loop combinations of Mason's gain formula)
    /// would exceed its documented limit.
    TooComplex {
        /// What was being enumerated.
        what: String,
        /// The limit that was exceeded.
        limit: usize,
    },
    /// A model that must be stable has a pole on or beyond the stability boundary (Gramians,
    /// Hankel singular values, Lyapunov factors).
    Unstable {
        /// What needs stability, e.g. `"controllability Gramian"`.
        what: String,
        /// The offending pole.
        pole: Complex64,
    },
    /// A mode (an eigenvalue of A) that a design must move is not controllable from the
    /// inputs (PBH test): pole placement, or stabilisation by LQR for a mode that is not stable.
    Uncontrollable {
        /// What was being designed, e.g. `"place"`.
        what: String,
        /// The uncontrollable mode.
        pole: Complex64,
    },
    /// A mode that an estimator must see is not observable from the outputs (PBH test),
    /// e.g. an undetectable mode in a Kalman filter design.
    Unobservable {
        /// What was being designed, e.g. `"lqe"`.
        what: String,
        /// The unobservable mode.
        pole: Complex64,
    },
    /// A matrix that must be symmetric is not.
    NotSymmetric {
        /// Which matrix, e.g. `"weight Q"`.
        name: String,
        /// The largest `|Mᵢⱼ − Mⱼᵢ|` relative to the largest `|Mᵢⱼ|`.
        asymmetry: f64,
    },
    /// A symmetric matrix that must be positive (semi)definite is not.
    NotDefinite {
        /// Which matrix, e.g. `"weight R"`.
        name: String,
        /// What it must be, e.g. `"positive definite"`.
        required: String,
        /// Its smallest eigenvalue.
        eigenvalue: f64,
    },
    /// Writing output (a plot's SVG file) failed.
    Io {
        /// The file, or what was being written.
        path: String,
        /// The reason the system or the drawing library gave.
        reason: String,
    },
    /// Two models of different time domains (continuous and discrete, or two sample times)
    /// were connected.
    TimeDomainMismatch {
        /// Where, e.g. `"series"` or `"connect: block 2"`.
        what: String,
        /// The first model's sample time (s); `None` for continuous time.
        first: Option<f64>,
        /// The second model's (or the required) sample time; `None` for continuous time.
        second: Option<f64>,
    },
}

/// A number as a person reads it in a message: Rust's shortest round-trip form between `1e-3`
/// and `1e7` (and for 0), scientific notation outside (`1e-300`, not 300 digits; `1.8e19`, not
/// `18446744073709552000`); `NaN`, `inf`, `-inf` as such.
pub(crate) fn num(x: f64) -> String {
    Num(x).to_string()
}

/// [`num`] formatted when displayed (in `format_args!` of a message made only on failure).
pub(crate) struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-3..1e7).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// A derived figure (an advice, a growth factor) to four significant digits, in the form of
/// [`num`].
pub(crate) fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return num(x);
    }
    let rounded: f64 = format!("{x:.3e}").parse().unwrap_or(x);
    num(rounded)
}

/// A count (steps, samples, an order) given as a float: the integer when it is one and below
/// `2^53` (exact), scientific notation otherwise.
pub(crate) fn count(x: f64) -> String {
    if x.is_finite() && x.fract() == 0.0 && x.abs() < 9_007_199_254_740_992.0 {
        format!("{}", x as i64)
    } else {
        num(x)
    }
}

/// A complex number `a + bj` in the form of [`num`] (just `a` when it is real).
pub(crate) fn complex(z: num_complex::Complex64) -> String {
    if z.im == 0.0 {
        num(z.re)
    } else {
        let sign = if z.im < 0.0 { '-' } else { '+' };
        format!("{} {sign} {}j", num(z.re), num(z.im.abs()))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite { what, index, value } => {
                write!(
                    f,
                    "{what}: value {} at index {index} is not finite",
                    num(*value)
                )
            }
            Error::NonFiniteEntry {
                what,
                row,
                column,
                value,
            } => write!(
                f,
                "{what}: entry ({row}, {column}) = {} is not finite",
                num(*value)
            ),
            Error::Empty { what } => write!(f, "{what} is empty"),
            Error::ZeroDenominator => write!(f, "the denominator is the zero polynomial"),
            Error::Improper {
                num_degree,
                den_degree,
            } => write!(
                f,
                "improper transfer function: numerator degree {num_degree} exceeds denominator \
                 degree {den_degree}"
            ),
            Error::DimensionMismatch {
                what,
                expected,
                found,
            } => write!(
                f,
                "{what}: expected {}x{}, found {}x{}",
                expected.0, expected.1, found.0, found.1
            ),
            Error::LengthMismatch {
                what,
                expected,
                found,
            } => write!(f, "{what}: expected length {expected}, found {found}"),
            Error::IndexOutOfRange { what, index, len } => {
                write!(f, "{what} index {index} out of range (there are {len})")
            }
            Error::InvalidParameter {
                name,
                value,
                reason,
            } => write!(f, "parameter {name} = {}: {reason}", num(*value)),
            Error::Singular { what } => write!(f, "singular matrix: {what}"),
            Error::AlgebraicLoop { what } => {
                write!(f, "algebraic loop without a unique solution: {what}")
            }
            Error::NotConverged {
                what,
                iterations,
                residual,
            } => write!(
                f,
                "{what} did not converge after {iterations} iterations (residual {residual:e})"
            ),
            Error::Diverged { time, step, state } => write!(
                f,
                "simulation diverged: state {state} is not finite at t = {} (step {step})",
                num(*time)
            ),
            Error::UnknownSignal { name } => write!(f, "unknown signal or node `{name}`"),
            Error::DuplicateSignal { name } => write!(
                f,
                "signal `{name}` is driven more than once (by two block outputs, or by a block \
                 output and as an external input)"
            ),
            Error::DuplicateInput { name } => write!(
                f,
                "external input `{name}` is listed more than once (each external input is \
                 named once; several blocks may read it)"
            ),
            Error::UnstableStep {
                step,
                mode,
                growth,
                largest_stable_step,
            } => write!(
                f,
                "RK4 step h = {} s is unstable for the mode {} of the model (stable or \
                 marginal in the model, but growing by a factor {} per step); the largest \
                 stable step is {} s: take a smaller step, or the exact zero-order-hold \
                 stepper `Zoh` (exact for LTI models at any step)",
                num(*step),
                complex(*mode),
                short(*growth),
                short(*largest_stable_step)
            ),
            Error::TooLarge {
                what,
                requested,
                limit,
            } => write!(
                f,
                "{what}: {} is beyond the documented limit of {}",
                count(*requested),
                count(*limit)
            ),
            Error::Invalid { what } => write!(f, "{what}"),
            Error::TooComplex { what, limit } => {
                write!(f, "too complex: more {what} than the limit of {limit}")
            }
            Error::Unstable { what, pole } => write!(
                f,
                "{what} needs a stable model, but it has the pole {} {:+}j",
                pole.re, pole.im
            ),
            Error::Uncontrollable { what, pole } => write!(
                f,
                "{what}: the mode at {} {:+}j is not controllable from the inputs",
                pole.re, pole.im
            ),
            Error::Unobservable { what, pole } => write!(
                f,
                "{what}: the mode at {} {:+}j is not observable from the outputs",
                pole.re, pole.im
            ),
            Error::NotSymmetric { name, asymmetry } => write!(
                f,
                "{name} must be symmetric, but max |M_ij - M_ji| is {asymmetry:e} of its largest \
                 entry"
            ),
            Error::NotDefinite {
                name,
                required,
                eigenvalue,
            } => write!(
                f,
                "{name} must be {required}, but its smallest eigenvalue is {eigenvalue:e}"
            ),
            Error::Io { path, reason } => write!(f, "cannot write {path}: {reason}"),
            Error::TimeDomainMismatch {
                what,
                first,
                second,
            } => {
                let domain = |ts: &Option<f64>| match ts {
                    None => "continuous-time".to_string(),
                    Some(ts) => format!("discrete-time (Ts = {ts} s)"),
                };
                write!(
                    f,
                    "{what}: a {} and a {} model do not mix (use c2d or d2c to bring one to \
                     the other's domain)",
                    domain(first),
                    domain(second)
                )
            }
        }
    }
}

impl std::error::Error for Error {}

/// Checks that every value of a slice is finite; names the first culprit otherwise.
///
/// # Errors
/// [`Error::NonFinite`] with `what`, the index and the value of the first non-finite entry.
pub fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(Error::NonFinite {
            what: what.to_string(),
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Checks that every entry of a matrix is finite; names the first culprit (in row-major
/// order) by its row and column otherwise.
///
/// # Errors
/// [`Error::NonFiniteEntry`] with `what`, the row, the column and the value.
pub(crate) fn check_finite_matrix(what: &str, m: &nalgebra::DMatrix<f64>) -> Result<()> {
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(Error::NonFiniteEntry {
                    what: what.to_string(),
                    row: i,
                    column: j,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Checks that a length (or count) is the expected one.
///
/// # Errors
/// [`Error::LengthMismatch`] naming `what`.
pub(crate) fn check_length(what: &str, found: usize, expected: usize) -> Result<()> {
    if found == expected {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            what: what.to_string(),
            expected,
            found,
        })
    }
}

/// Checks that a size a caller asked for is within its documented limit.
///
/// # Errors
/// [`Error::TooLarge`] naming `what`, the size and the limit.
pub(crate) fn check_limit(what: impl std::fmt::Display, requested: f64, limit: f64) -> Result<()> {
    // `what` is formatted only for the error (callers pass `format_args!` and `Num`, so a
    // run within its limits formats nothing: a 3-state run's set-up took 19.4k
    // instructions with the text made up front, 14.8k without, callgrind)
    if requested <= limit {
        Ok(())
    } else {
        Err(Error::TooLarge {
            what: what.to_string(),
            requested,
            limit,
        })
    }
}

/// Checks that `index` is below `len`.
///
/// # Errors
/// [`Error::IndexOutOfRange`] naming `what` (e.g. `"output"`), the index and `len`.
pub(crate) fn check_index(what: &str, index: usize, len: usize) -> Result<()> {
    if index < len {
        Ok(())
    } else {
        Err(Error::IndexOutOfRange {
            what: what.to_string(),
            index,
            len,
        })
    }
}

/// Checks that a parameter is finite and strictly positive (for model parameters).
///
/// # Errors
/// [`Error::InvalidParameter`] naming the parameter and its value.
pub fn check_positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: name.to_string(),
            value,
            reason: "must be finite and positive".to_string(),
        })
    }
}

/// Checks that a parameter is finite and not negative (for model parameters).
///
/// # Errors
/// [`Error::InvalidParameter`] naming the parameter and its value.
pub fn check_non_negative(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name: name.to_string(),
            value,
            reason: "must be finite and not negative".to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_is_send_sync_static() {
        fn assert_bounds<T: Send + Sync + 'static + std::error::Error>() {}
        assert_bounds::<Error>();
    }

    #[test]
    fn messages_name_the_culprit() {
        let e = Error::DimensionMismatch {
            what: "matrix B".into(),
            expected: (3, 1),
            found: (2, 1),
        };
        assert_eq!(e.to_string(), "matrix B: expected 3x1, found 2x1");
        let e = check_length("initial state x0", 2, 3).unwrap_err();
        assert_eq!(
            e.to_string(),
            "initial state x0: expected length 3, found 2"
        );
        let m = nalgebra::dmatrix![1.0, 2.0; f64::NAN, 4.0];
        let e = check_finite_matrix("matrix A", &m).unwrap_err();
        assert_eq!(e.to_string(), "matrix A: entry (1, 0) = NaN is not finite");
        let e = check_finite("denominator", &[1.0, f64::NAN]).unwrap_err();
        assert!(e.to_string().contains("denominator"));
        assert!(e.to_string().contains("index 1"));
        assert!(
            check_positive("La", -1.0)
                .unwrap_err()
                .to_string()
                .contains("La = -1")
        );
        assert!(check_non_negative("Kt", 0.0).is_ok());
    }

    #[test]
    fn numbers_read_in_scientific_notation_when_large_or_small() {
        assert_eq!(num(1e-300), "1e-300");
        assert_eq!(num(-2.5e-7), "-2.5e-7");
        assert_eq!(num(0.001), "0.001");
        assert_eq!(short(0.0002785293563405944), "2.785e-4");
        assert_eq!(short(291.0000001), "291");
        assert_eq!(num(4500.0), "4500");
        assert_eq!(num(1e7), "1e7");
        assert_eq!(num(usize::MAX as f64), "1.8446744073709552e19");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "NaN");
        assert_eq!(count(1e9), "1000000000");
        assert_eq!(count(1e20), "1e20");
        let e = check_positive("step size h", -1e-300).unwrap_err();
        assert_eq!(
            e.to_string(),
            "parameter step size h = -1e-300: must be finite and positive"
        );
        let e = check_limit("steps of the run", 1e15, 1e9).unwrap_err();
        assert_eq!(
            e.to_string(),
            "steps of the run: 1000000000000000 is beyond the documented limit of 1000000000"
        );
        let z = num_complex::Complex64::new(-500.0, -22.0);
        assert_eq!(complex(z), "-500 - 22j");
    }
}
