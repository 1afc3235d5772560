//! Vocabulary shared by the LTI types ([`TransferFunction`](crate::tf::TransferFunction),
//! [`StateSpace`](crate::ss::StateSpace)): what both of them, and the functions that connect
//! them, need to say: the sign of a feedback connection, and the time domain of a model
//! (continuous, or discrete with a sample time) with the rule for connecting two of them.

use crate::error::{Error, Result, check_positive};
use crate::linalg::tolerance::SAMPLE_TIME_MATCH;

/// Sign of a feedback connection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FeedbackSign {
    /// `u = r - H y` (the default, as in every textbook block diagram).
    #[default]
    Negative,
    /// `u = r + H y`.
    Positive,
}

impl FeedbackSign {
    /// −1 for negative feedback, +1 for positive.
    pub fn value(self) -> f64 {
        match self {
            FeedbackSign::Negative => -1.0,
            FeedbackSign::Positive => 1.0,
        }
    }
}

/// The time domain of an LTI model: continuous time (`dx/dt = A x + B u`, transfer functions
/// in `s`) or discrete time with sample time `Ts` (`x[k+1] = A x[k] + B u[k]`, transfer
/// functions in `z`, sample `k` at `t = k Ts`).
///
/// Every [`StateSpace`](crate::StateSpace) and [`TransferFunction`](crate::TransferFunction)
/// carries one (python-control's `dt`: 0 for continuous, `Ts` for discrete); models built
/// without one are continuous. Connecting models of different domains, or of different sample
/// times, is an [`Error::TimeDomainMismatch`] naming both — except that a static gain (no
/// states, or a constant transfer function) joins either domain, as python-control lets a
/// constant join any timebase.
///
/// ```
/// use dynsys::prelude::*;
/// let g = TransferFunction::new_discrete(&[0.5], &[1.0, -0.5], 0.1)?;   // 0.5 / (z - 0.5)
/// assert_eq!(g.domain(), TimeDomain::Discrete { ts: 0.1 });
/// assert_eq!(g.domain().sample_time(), Some(0.1));
/// assert!(TimeDomain::discrete(0.0).is_err());                        // Ts must be > 0
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawTimeDomain"))]
pub enum TimeDomain {
    /// Continuous time: the variable is `s`, the model a differential equation.
    #[default]
    Continuous,
    /// Discrete time: the variable is `z`, the model a difference equation advancing by one
    /// sample every `ts` seconds.
    Discrete {
        /// Sample time Ts (s), finite and positive.
        ts: f64,
    },
}

/// The unvalidated form of [`TimeDomain`] that deserialisation reads before it checks Ts.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
enum RawTimeDomain {
    Continuous,
    Discrete { ts: f64 },
}

#[cfg(feature = "serde")]
impl TryFrom<RawTimeDomain> for TimeDomain {
    type Error = Error;
    fn try_from(raw: RawTimeDomain) -> Result<TimeDomain> {
        match raw {
            RawTimeDomain::Continuous => Ok(TimeDomain::Continuous),
            RawTimeDomain::Discrete { ts } => TimeDomain::discrete(ts),
        }
    }
}

impl TimeDomain {
    /// Discrete time with sample time `ts`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `ts` is finite and positive.
    pub fn discrete(ts: f64) -> Result<TimeDomain> {
        check_positive("sample time Ts", ts)?;
        Ok(TimeDomain::Discrete { ts })
    }

    /// The same domain, its sample time checked (finite and positive) — for a value built
    /// with the public variant directly.
    ///
    /// # Errors
    /// As [`discrete`](Self::discrete).
    pub fn checked(self) -> Result<TimeDomain> {
        match self {
            TimeDomain::Continuous => Ok(self),
            TimeDomain::Discrete { ts } => TimeDomain::discrete(ts),
        }
    }

    /// `Some(Ts)` in discrete time, `None` in continuous time.
    pub fn sample_time(self) -> Option<f64> {
        match self {
            TimeDomain::Continuous => None,
            TimeDomain::Discrete { ts } => Some(ts),
        }
    }

    /// True in continuous time.
    pub fn is_continuous(self) -> bool {
        self == TimeDomain::Continuous
    }

    /// True in discrete time.
    pub fn is_discrete(self) -> bool {
        !self.is_continuous()
    }

    /// The Nyquist frequency `π / Ts` (rad/s) in discrete time, `None` in continuous time.
    pub fn nyquist_frequency(self) -> Option<f64> {
        self.sample_time().map(|ts| std::f64::consts::PI / ts)
    }

    /// The same domain: both continuous, or both discrete with sample times equal to within
    /// `1e-12` relative (`3 × 0.1` and `0.3` are the same sample time).
    pub fn same_as(self, other: TimeDomain) -> bool {
        match (self, other) {
            (TimeDomain::Continuous, TimeDomain::Continuous) => true,
            (TimeDomain::Discrete { ts: a }, TimeDomain::Discrete { ts: b }) => {
                (a - b).abs() <= SAMPLE_TIME_MATCH * a.abs().max(b.abs())
            }
            _ => false,
        }
    }
}

impl std::fmt::Display for TimeDomain {
    /// `continuous-time` or `discrete-time (Ts = 0.001 s)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TimeDomain::Continuous => f.write_str("continuous-time"),
            TimeDomain::Discrete { ts } => write!(f, "discrete-time (Ts = {ts} s)"),
        }
    }
}

/// One operand of an interconnection: its domain, and whether it is a static gain (no
/// dynamics, so it joins either domain).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Operand {
    pub domain: TimeDomain,
    pub is_static: bool,
}

/// The domain of `first` connected with `second` in `what` ("series", "feedback", "connect:
/// block 2", …): the common one; a static gain takes the other's.
///
/// # Errors
/// [`Error::TimeDomainMismatch`] naming `what` and both domains if they differ and neither
/// is a static gain.
pub(crate) fn joint_domain(what: &str, first: Operand, second: Operand) -> Result<TimeDomain> {
    if first.domain.same_as(second.domain) {
        return Ok(first.domain);
    }
    match (first.is_static, second.is_static) {
        // both static: keep the one that says more (a sample time)
        (true, true) if first.domain.is_continuous() => Ok(second.domain),
        (true, true) | (false, true) => Ok(first.domain),
        (true, false) => Ok(second.domain),
        (false, false) => Err(mismatch(what, first.domain, second.domain)),
    }
}

/// The error of connecting a `first` and a `second` model of different domains.
pub(crate) fn mismatch(what: &str, first: TimeDomain, second: TimeDomain) -> Error {
    Error::TimeDomainMismatch {
        what: what.to_string(),
        first: first.sample_time(),
        second: second.sample_time(),
    }
}
