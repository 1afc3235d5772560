//! The chapter's two small nonlinear state equations used to explain linearisation:
//! the example system (4-230), (4-231) and Example 4-9-3 (4-266 … 4-275).
//!
//! Both are dimensionless; their parameters are fixed by the chapter, so they are unit structs
//! (valid by construction: nothing to validate) named by their form: [`QuadraticSystem`]
//! (`x1' = x1 + x2²`, (4-230)) and [`InverseSquareSystem`] (`x1' = −1/x2²`, Example 4-9-3).
//!
//! # Signals
//! Both have the states `(x1, x2)`, one input (`r`, `u`) and the state as their output.
//!
//! ```
//! use dynsys::models::nonlinear_examples::{InverseSquareSystem, QuadraticSystem};
//! let lin = QuadraticSystem.linearized_at(&[-4.0, 2.0])?;       // A* = [[1, 2 x02], [1, 0]]
//! assert_eq!(lin.a()[(0, 1)], 4.0);
//! let (a, b) = InverseSquareSystem.nominal_jacobians(0.25);     // (4-275)
//! assert_eq!((a[(0, 1)], b[(1, 0)]), (2.0, 0.75));
//! # Ok::<(), dynsys::Error>(())
//! ```

use nalgebra::{DMatrix, dmatrix};

use crate::error::{Error, Result, check_finite};
use crate::sim::{Dynamics, Scalar};
use crate::ss::StateSpace;

/// The example nonlinear system (4-230), (4-231), named for its quadratic term:
///
/// ```text
/// x1' = x1 + x2^2        (4-230)
/// x2' = x1 + r           (4-231)
/// ```
///
/// **States** `(x1, x2)`, **input** `r`, **outputs** the state. The chapter does not linearise
/// it; by (4-239), (4-240) its linearisation about `(x0, r0)` is
/// `A* = [[1, 2 x02], [1, 0]]`, `B* = [[0], [1]]` ([`linearized_at`](Self::linearized_at)).
/// Equilibria exist for `r0 >= 0`: `x1 = -r0`, `x2 = ±sqrt(r0)`
/// ([`equilibria`](Self::equilibria)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[doc(alias = "System4_230")]
#[doc(alias = "4-230")]
pub struct QuadraticSystem;

impl QuadraticSystem {
    /// The closed-form linearisation about the state `x0 = (x01, x02)` (any input):
    /// `A* = [[1, 2 x02], [1, 0]]`, `B* = [[0], [1]]`, `C = I`, `D = 0`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] unless `x0` has 2 entries; [`Error::NonFinite`] for a
    /// non-finite entry.
    pub fn linearized_at(&self, x0: &[f64]) -> Result<StateSpace> {
        check_state_len("operating state x0 of (4-230)", x0, 2)?;
        check_finite("operating state x0 of (4-230)", x0)?;
        StateSpace::new(
            dmatrix![1.0, 2.0 * x0[1]; 1.0, 0.0],
            dmatrix![0.0; 1.0],
            DMatrix::identity(2, 2),
            DMatrix::zeros(2, 1),
        )
    }

    /// The equilibria for the constant input `r0`: `(-r0, sqrt(r0))` and `(-r0, -sqrt(r0))`
    /// (one point when `r0 = 0`, none when `r0 < 0`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] if `r0` is not finite.
    pub fn equilibria(&self, r0: f64) -> Result<Vec<[f64; 2]>> {
        check_finite("input r0 of (4-231)", &[r0])?;
        Ok(if r0 > 0.0 {
            let s = r0.sqrt();
            vec![[-r0, s], [-r0, -s]]
        } else if r0 == 0.0 {
            vec![[0.0, 0.0]]
        } else {
            Vec::new()
        })
    }
}

impl Dynamics for QuadraticSystem {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        1
    }
    /// (4-230), (4-231).
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        dx[0] = x[0] + x[1] * x[1];
        dx[1] = x[0] + u[0];
    }
}

/// Example 4-9-3, named for its inverse-square term: the nonlinear system
///
/// ```text
/// x1' = -1 / x2^2        (4-266)
/// x2' = u x1             (4-267)
/// ```
///
/// **States** `(x1, x2)`, **input** `u`, **outputs** the state. With `x1(0) = x2(0) = 1` and
/// `u = 0` its solution is the nominal trajectory `x01 = 1 - t`, `x02 = 1` (4-268 … 4-271);
/// linearised along it (4-272 … 4-275): `A*(t) = [[0, 2], [0, 0]]`, `B*(t) = [[0], [1 - t]]`,
/// a linear **time-varying** model.
///
/// `derivatives` divides by `x2^2`: at `x2 = 0` it returns an infinite or NaN value (no panic).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[doc(alias = "Example4_9_3")]
#[doc(alias = "Example 4-9-3")]
pub struct InverseSquareSystem;

impl InverseSquareSystem {
    /// The initial state of the example, `x1(0) = x2(0) = 1`.
    pub const INITIAL_STATE: [f64; 2] = [1.0, 1.0];
    /// The nominal input of the example, `u0 = 0`.
    pub const NOMINAL_INPUT: f64 = 0.0;

    /// The nominal trajectory `(x01(t), x02(t)) = (1 - t, 1)` (4-270), (4-271).
    pub fn nominal_trajectory(&self, t: f64) -> [f64; 2] {
        [1.0 - t, 1.0]
    }

    /// The Jacobians at any `(x, u)` (4-272): `A* = [[0, 2 / x2^3], [u, 0]]`,
    /// `B* = [[0], [x1]]`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] unless `x` has 2 entries; [`Error::NonFinite`] for a
    /// non-finite entry or `u`; [`Error::Invalid`] when `x2 = 0` (the model is singular there).
    pub fn jacobians_at(&self, x: &[f64], u: f64) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        check_state_len("state x of Example 4-9-3", x, 2)?;
        check_finite("state x of Example 4-9-3", x)?;
        check_finite("input u of Example 4-9-3", &[u])?;
        if x[1] == 0.0 {
            return Err(Error::Invalid {
                what: "Example 4-9-3 is singular at x2 = 0 (x1' = -1/x2^2)".to_string(),
            });
        }
        Ok((
            dmatrix![0.0, 2.0 / (x[1] * x[1] * x[1]); u, 0.0],
            dmatrix![0.0; x[0]],
        ))
    }

    /// `A*(t)`, `B*(t)` along the nominal trajectory (4-275): `[[0, 2], [0, 0]]` and
    /// `[[0], [1 - t]]`.
    pub fn nominal_jacobians(&self, t: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        (dmatrix![0.0, 2.0; 0.0, 0.0], dmatrix![0.0; 1.0 - t])
    }

    /// The frozen-time linearisation at time `t` on the nominal trajectory, as a
    /// [`StateSpace`] with `A*(t)`, `B*(t)` of (4-275), `C = I`, `D = 0`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if `t` is not finite.
    pub fn linearized_on_nominal(&self, t: f64) -> Result<StateSpace> {
        check_finite("time t", &[t])?;
        let (a, b) = self.nominal_jacobians(t);
        StateSpace::new(a, b, DMatrix::identity(2, 2), DMatrix::zeros(2, 1))
    }
}

impl Dynamics for InverseSquareSystem {
    fn n_states(&self) -> usize {
        2
    }
    fn n_inputs(&self) -> usize {
        1
    }
    /// (4-266), (4-267).
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        dx[0] = -(x[1] * x[1]).recip();
        dx[1] = u[0] * x[0];
    }
}

fn check_state_len(what: &str, x: &[f64], n: usize) -> Result<()> {
    if x.len() == n {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            what: what.to_string(),
            expected: n,
            found: x.len(),
        })
    }
}
