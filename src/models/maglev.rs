//! The magnetic-levitation ball of Example 4-9-4 (Fig. 4-75): a steel ball of mass `M` held
//! below an electromagnet by the coil current `i`, driven by the voltage `e`.
//!
//! ```text
//! M y'' = M g - i^2 / y          (4-276)
//! e = R i + L di/dt              (4-277)
//! ```
//!
//! # Signals
//! **States** (4-278 … 4-280): `x1 = y`, the distance of the ball below the magnet \[m\];
//! `x2 = y'` \[m/s\] (positive downwards, along gravity); `x3 = i` \[A\].
//! **Input**: the coil voltage `e` \[V\]. **Outputs**: the state, `(y [m], y' [m/s], i [A])`,
//! so output 0 is the ball's position.
//!
//! The magnetic force `i^2 / y` carries an implicit force constant of 1 N·m/A² (the chapter's
//! equation has no coefficient); the model keeps the chapter's form.
//!
//! Equilibrium at `y0 = x01` (4-281 … 4-284): `x02 = 0`, `i0 = x03 = sqrt(M g x01)`,
//! `e0 = R i0`. Linearised there (4-285), (4-286):
//!
//! ```text
//! A* = [[0, 1, 0], [g/x01, 0, -2 sqrt(g/(M x01))], [0, 0, -R/L]],   B* = [[0], [0], [1/L]]
//! ```
//!
//! with poles `±sqrt(g/x01)` and `-R/L`: the open loop is unstable.
//!
//! The chapter prints no numbers for this example. The defaults are a 50 g steel ball
//! (about 23 mm in diameter), standard gravity, and a coil of 10 Ω and 0.5 H, the order of
//! magnitude of laboratory maglev electromagnets (time constant `L/R` = 50 ms). With the unit
//! force constant, a ball held 10 mm below the magnet needs `i0 = 70 mA`.
//!
//! Slips in the seed: equation (4-283) is missing (the text "substituting (4-282) into (4-276)"
//! stands after (4-284), which it derives), and `g` is glossed as "動加速度" where gravitational
//! acceleration is meant.
//!
//! ```
//! use dynsys::models::maglev::Maglev;
//! let ball = Maglev::default();
//! let eq = ball.equilibrium(0.01)?;                        // (4-284)
//! assert!((eq.current - (0.05 * 9.80665 * 0.01f64).sqrt()).abs() < 1e-15);
//! let lin = ball.linearized_at(0.01)?;                     // (4-285), (4-286)
//! assert!(!lin.is_stable()?);
//! # Ok::<(), dynsys::Error>(())
//! ```

use nalgebra::{DMatrix, dmatrix};

use crate::error::{Result, check_finite, check_non_negative, check_positive};
use crate::sim::{Dynamics, Scalar};
use crate::ss::StateSpace;
use crate::units::STANDARD_GRAVITY;

/// Parameters of the [`Maglev`] ball (SI units); the chapter gives none, see the
/// [module docs](self) for why these defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MaglevParams {
    /// Ball mass `M` \[kg\] (default 0.05).
    pub m: f64,
    /// Gravity `g` \[m/s²\] (default [`STANDARD_GRAVITY`]).
    pub g: f64,
    /// Coil resistance `R` \[Ω\] (default 10).
    pub r: f64,
    /// Coil inductance `L` \[H\] (default 0.5).
    pub l: f64,
}

impl Default for MaglevParams {
    fn default() -> Self {
        MaglevParams {
            m: 0.05,
            g: STANDARD_GRAVITY,
            r: 10.0,
            l: 0.5,
        }
    }
}

impl MaglevParams {
    /// Checks the parameters: `M`, `g`, `L` finite and positive, `R` finite and not negative.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        check_positive("ball mass M", self.m)?;
        check_positive("gravity g", self.g)?;
        check_non_negative("coil resistance R", self.r)?;
        check_positive("coil inductance L", self.l)
    }
}

/// An equilibrium of the ball (4-281 … 4-284).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaglevEquilibrium {
    /// The equilibrium state `(x01, 0, i0)`.
    pub state: [f64; 3],
    /// The current `i0 = sqrt(M g x01)` \[A\] (4-284).
    pub current: f64,
    /// The voltage `e0 = R i0` \[V\] that holds it.
    pub voltage: f64,
}

/// The maglev ball (4-276 … 4-280); see the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "MaglevParams", into = "MaglevParams")
)]
pub struct Maglev {
    params: MaglevParams,
}

validated_model!(Maglev, MaglevParams);

impl Maglev {
    /// Builds the model from validated parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter), see
    /// [`MaglevParams::validate`].
    ///
    /// ```
    /// use dynsys::models::maglev::{Maglev, MaglevParams};
    /// let bad = MaglevParams { l: -0.1, ..MaglevParams::default() };
    /// assert!(Maglev::new(bad).unwrap_err().to_string().contains("inductance L = -0.1"));
    /// ```
    pub fn new(params: MaglevParams) -> Result<Maglev> {
        params.validate()?;
        Ok(Maglev { params })
    }

    /// The equilibrium with the ball at rest at `y0 = x01` \[m\]: `i0 = sqrt(M g x01)` (4-284),
    /// `e0 = R i0`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) unless `x01` is finite and
    /// positive (the ball hangs below the magnet).
    pub fn equilibrium(&self, x01: f64) -> Result<MaglevEquilibrium> {
        check_positive("ball position y0 = x01", x01)?;
        let p = &self.params;
        let i0 = (p.m * p.g * x01).sqrt();
        Ok(MaglevEquilibrium {
            state: [x01, 0.0, i0],
            current: i0,
            voltage: p.r * i0,
        })
    }

    /// The unstable open-loop pole `+sqrt(g/x01)` \[1/s\] at the equilibrium `x01`.
    ///
    /// # Errors
    /// As [`equilibrium`](Self::equilibrium).
    pub fn unstable_pole(&self, x01: f64) -> Result<f64> {
        check_positive("ball position y0 = x01", x01)?;
        Ok((self.params.g / x01).sqrt())
    }

    /// The Jacobians at any state `x = (y, y', i)`, the first form of (4-285):
    /// `A* = [[0, 1, 0], [x3^2/(M x1^2), 0, -2 x3/(M x1)], [0, 0, -R/L]]`, `B* = [[0],[0],[1/L]]`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`](crate::Error::LengthMismatch) unless `x` has 3 entries;
    /// [`Error::NonFinite`](crate::Error::NonFinite) for a non-finite entry;
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) unless `x1 > 0`.
    pub fn jacobians_at(&self, x: &[f64]) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        if x.len() != 3 {
            return Err(crate::Error::LengthMismatch {
                what: "maglev state x".to_string(),
                expected: 3,
                found: x.len(),
            });
        }
        check_finite("maglev state x", x)?;
        check_positive("ball position x1", x[0])?;
        let p = &self.params;
        let a = dmatrix![
            0.0, 1.0, 0.0;
            x[2] * x[2] / (p.m * x[0] * x[0]), 0.0, -2.0 * x[2] / (p.m * x[0]);
            0.0, 0.0, -p.r / p.l
        ];
        Ok((a, dmatrix![0.0; 0.0; 1.0 / p.l]))
    }

    /// The closed-form linearisation at the equilibrium `y0 = x01` (4-285), (4-286), second
    /// form: `A* = [[0, 1, 0], [g/x01, 0, -2 sqrt(g/(M x01))], [0, 0, -R/L]]`,
    /// `B* = [[0], [0], [1/L]]`, `C = I`, `D = 0`, in deviations from the equilibrium.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) unless `x01` is finite and
    /// positive.
    pub fn linearized_at(&self, x01: f64) -> Result<StateSpace> {
        check_positive("ball position y0 = x01", x01)?;
        let p = &self.params;
        let a = dmatrix![
            0.0, 1.0, 0.0;
            p.g / x01, 0.0, -2.0 * (p.g / (p.m * x01)).sqrt();
            0.0, 0.0, -p.r / p.l
        ];
        StateSpace::new(
            a,
            dmatrix![0.0; 0.0; 1.0 / p.l],
            DMatrix::identity(3, 3),
            DMatrix::zeros(3, 1),
        )
    }
}

impl Dynamics for Maglev {
    fn n_states(&self) -> usize {
        3
    }
    fn n_inputs(&self) -> usize {
        1
    }
    /// (4-278), (4-279), (4-280).
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        let p = &self.params;
        dx[0] = x[1];
        dx[1] = T::from(p.g) - x[2] * x[2] / (x[0] * p.m);
        dx[2] = x[2] * (-p.r / p.l) + u[0] * (1.0 / p.l);
    }
}
