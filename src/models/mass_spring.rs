//! Mass-spring-friction system with the force applied at the spring's free end
//! (Example 4-10-2, Fig. 4-9).
//!
//! The spring has two ends: `y1` where the force acts and `y2` at the mass.
//! ```text
//! f = K (y1 − y2)                          (4-292)
//! M d²y2/dt² + B dy2/dt = K (y1 − y2) = f   (4-293)
//! ```
//! A massless spring passes the force on unchanged, so the system is second order in
//! `(y2, dy2/dt)` (4-296, 4-297), and `y1 = y2 + f/K` (4-294) is an output with a direct
//! feedthrough from f, not a state.
//!
//! In the (v, f_k) choice of state variables (4-298, 4-299) the spring force is not a state at
//! all: `f_k = f` is fixed by the input, as the capacitor of the analogous network (Fig. 4-76)
//! sits directly across the voltage source. Only one state equation remains.
//!
//! ```
//! use dynsys::models::mass_spring::{MassSpring, Y1, Y2};
//! let m = MassSpring::default();
//! let ss = m.state_space()?;
//! assert!(ss.transfer_function(Y2, 0)?.approx_eq(&m.y2_over_f()?, 1e-9));   // (4-300)
//! assert!(ss.transfer_function(Y1, 0)?.approx_eq(&m.y1_over_f()?, 1e-9));   // (4-301)
//! # Ok::<(), dynsys::Error>(())
//! ```

use nalgebra::dmatrix;

use crate::error::{Result, check_non_negative, check_positive};
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// Output index of `y1`, the displacement of the spring's driven end (m).
pub const Y1: usize = 0;
/// Output index of `y2`, the displacement of the mass (m).
pub const Y2: usize = 1;
/// Output index of `v = dy2/dt`, the velocity of the mass (m/s).
pub const V: usize = 2;

/// Parameters, SI. The chapter gives only symbols; the [`Default`] (our choice) is
/// `M = 1 kg`, `B = 0.5 N-s/m`, `K = 10 N/m`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MassSpring {
    /// Mass M (kg), positive.
    pub m: f64,
    /// Viscous friction B (N-s/m), not negative.
    pub b: f64,
    /// Spring constant K (N/m), positive.
    pub k: f64,
}

impl Default for MassSpring {
    fn default() -> Self {
        MassSpring {
            m: 1.0,
            b: 0.5,
            k: 10.0,
        }
    }
}

impl MassSpring {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for `M` or `K` not finite and positive, or `B`
    /// not finite and not negative.
    pub fn validate(&self) -> Result<()> {
        check_positive("M", self.m)?;
        check_non_negative("B", self.b)?;
        check_positive("K", self.k)
    }

    /// State equations (4-296, 4-297): states `x1 = y2` (m), `x2 = dy2/dt` (m/s), input f
    /// (N), outputs `(y1, y2, v)` (indices [`Y1`], [`Y2`], [`V`]) with `y1 = y2 + f/K`
    /// (4-294).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn state_space(&self) -> Result<StateSpace> {
        self.validate()?;
        let MassSpring { m, b, k } = *self;
        StateSpace::new(
            dmatrix![0.0, 1.0; 0.0, -b / m],
            dmatrix![0.0; 1.0 / m],
            dmatrix![1.0, 0.0; 1.0, 0.0; 0.0, 1.0],
            dmatrix![1.0 / k; 0.0; 0.0],
        )
    }

    /// The one-state model in the (v, f_k) variables (4-298, 4-299): state v (m/s),
    /// `dv/dt = −(B/M) v + (1/M) f_k` with `f_k = f` the input (N), output v.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn velocity_state_space(&self) -> Result<StateSpace> {
        self.validate()?;
        let MassSpring { m, b, .. } = *self;
        StateSpace::new(
            dmatrix![-b / m],
            dmatrix![1.0 / m],
            dmatrix![1.0],
            dmatrix![0.0],
        )
    }

    /// `Y2(s)/F(s) = 1 / (s (M s + B))` (4-300).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn y2_over_f(&self) -> Result<TransferFunction> {
        self.validate()?;
        TransferFunction::new(&[1.0], &[self.m, self.b, 0.0])
    }

    /// `Y1(s)/F(s) = (M s² + B s + K) / (K s (M s + B))` (4-301).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn y1_over_f(&self) -> Result<TransferFunction> {
        self.validate()?;
        let MassSpring { m, b, k } = *self;
        TransferFunction::new(&[m, b, k], &[k * m, k * b, 0.0])
    }

    /// `V(s)/F(s) = 1 / (M s + B)`.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn v_over_f(&self) -> Result<TransferFunction> {
        self.validate()?;
        TransferFunction::new(&[1.0], &[self.m, self.b])
    }
}
