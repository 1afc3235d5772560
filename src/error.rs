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
    /// A signal is driven by more than one block output.
    DuplicateSignal {
        /// The name.
        name: String,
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

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite { what, index, value } => {
                write!(f, "{what}: value {value} at index {index} is not finite")
            }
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
            Error::IndexOutOfRange { what, index, len } => {
                write!(f, "{what} index {index} out of range (there are {len})")
            }
            Error::InvalidParameter {
                name,
                value,
                reason,
            } => write!(f, "parameter {name} = {value}: {reason}"),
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
                "simulation diverged: state {state} is not finite at t = {time} (step {step})"
            ),
            Error::UnknownSignal { name } => write!(f, "unknown signal or node `{name}`"),
            Error::DuplicateSignal { name } => {
                write!(f, "signal `{name}` is driven by more than one output")
            }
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
}
