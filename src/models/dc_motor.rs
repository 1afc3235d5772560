//! Armature-controlled permanent-magnet dc motor (4-200 … 4-217, Fig. 4-70 … 4-72).
//!
//! ```text
//! La dia/dt = ea − Ra ia − eb,   eb = Kb wm            (4-204, 4-206)
//! Jm dwm/dt = Tm − TL − Bm wm,   Tm = Ki ia            (4-205, 4-207)
//! dθm/dt   = wm
//! ```
//! States `x = (ia [A], wm [rad/s], θm [rad])`, inputs `u = (ea [V], TL [N-m])`, outputs
//! the three states (indices [`IA`], [`WM`], [`THETA`]; inputs [`EA`], [`TL`]), as in (4-208).
//!
//! The motor is an integrator from voltage to angle: Θm/Ea (4-209) has a pole at the origin,
//! so a constant voltage makes the angle grow linearly, while the speed has the finite gain
//! `Ki / (Ra Bm + Ki Kb)`. The back emf is an internal feedback ("electronic friction").
//!
//! ```
//! use dynsys::models::dc_motor::{DcMotor, EA, THETA, WM};
//! let m = DcMotor::default();
//! let ss = m.state_space()?;
//! let theta = ss.transfer_function(THETA, EA)?;
//! assert!(theta.approx_eq(&m.theta_over_ea()?, 1e-9));         // (4-209)
//! let w = ss.transfer_function(WM, EA)?.dc_gain();
//! assert!((w - m.ki / (m.ra * m.bm + m.ki * m.kb)).abs() < 1e-9 * w);
//! # Ok::<(), dynsys::Error>(())
//! ```

use nalgebra::{DMatrix, dmatrix};

use crate::error::{Result, check_non_negative, check_positive};
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// Index of the armature current `ia` among the states and outputs.
pub const IA: usize = 0;
/// Index of the rotor speed `wm` among the states and outputs.
pub const WM: usize = 1;
/// Index of the rotor angle `θm` among the states and outputs.
pub const THETA: usize = 2;
/// Index of the armature voltage `ea` among the inputs.
pub const EA: usize = 0;
/// Index of the load torque `TL` among the inputs.
pub const TL: usize = 1;

/// Parameters of a permanent-magnet dc motor, SI units.
///
/// The chapter gives only symbols. The [`Default`] is a small permanent-magnet motor of about
/// 12 V and 0.3 N-m stall torque (our choice, documented here):
/// `Ra = 2 Ω`, `La = 1 mH` (electrical time constant 0.5 ms), `Ki = Kb = 0.05` (N-m/A and
/// V/rad/s, equal in SI (4-213)), `Jm = 2e-5 kg m²`, `Bm = 1e-5 N-m-s`; mechanical time
/// constant `Ra Jm / (Ra Bm + Ki Kb)` ≈ 15.9 ms, no-load speed ≈ 238 rad/s (2270 rpm) at
/// 12 V.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DcMotor {
    /// Armature resistance Ra (Ω), positive.
    pub ra: f64,
    /// Armature inductance La (H), positive (use [`DcMotor::reduced_state_space`] to
    /// neglect it).
    pub la: f64,
    /// Torque constant Ki (N-m/A), positive (4-203).
    pub ki: f64,
    /// Back-emf constant Kb (V/rad/s), positive (4-206).
    pub kb: f64,
    /// Rotor inertia Jm (kg m²), positive.
    pub jm: f64,
    /// Viscous friction Bm (N-m-s), not negative.
    pub bm: f64,
}

impl Default for DcMotor {
    fn default() -> Self {
        DcMotor {
            ra: 2.0,
            la: 1e-3,
            ki: 0.05,
            kb: 0.05,
            jm: 2e-5,
            bm: 1e-5,
        }
    }
}

impl DcMotor {
    /// Checks every parameter.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the first parameter out of range: `Ra`,
    /// `La`, `Ki`, `Kb`, `Jm` must be finite and positive, `Bm` finite and not negative.
    pub fn validate(&self) -> Result<()> {
        check_positive("Ra", self.ra)?;
        check_positive("La", self.la)?;
        check_positive("Ki", self.ki)?;
        check_positive("Kb", self.kb)?;
        check_positive("Jm", self.jm)?;
        check_non_negative("Bm", self.bm)
    }

    fn validate_reduced(&self) -> Result<()> {
        check_positive("Ra", self.ra)?;
        check_positive("Ki", self.ki)?;
        check_positive("Kb", self.kb)?;
        check_positive("Jm", self.jm)?;
        check_non_negative("Bm", self.bm)
    }

    /// The state equations (4-208): states `(ia, wm, θm)`, inputs `(ea, TL)`, outputs the
    /// three states.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn state_space(&self) -> Result<StateSpace> {
        self.validate()?;
        let DcMotor {
            ra,
            la,
            ki,
            kb,
            jm,
            bm,
        } = *self;
        let a = dmatrix![
            -ra / la, -kb / la, 0.0;
            ki / jm, -bm / jm, 0.0;
            0.0, 1.0, 0.0
        ];
        let b = dmatrix![
            1.0 / la, 0.0;
            0.0, -1.0 / jm;
            0.0, 0.0
        ];
        StateSpace::new(a, b, DMatrix::identity(3, 3), DMatrix::zeros(3, 2))
    }

    /// The model with the armature inductance neglected (`La = 0`, for an electrical time
    /// constant much shorter than the mechanical one): `ia = (ea − Kb wm) / Ra`,
    /// `Jm dwm/dt = Ki ia − TL − Bm wm`. States `(wm, θm)`, inputs `(ea, TL)`, outputs
    /// `(ia, wm, θm)` — the same output indices as [`state_space`](Self::state_space); the
    /// current has a direct feedthrough `1/Ra` from `ea`.
    ///
    /// # Errors
    /// As [`validate`](Self::validate), except that `La` is not used.
    pub fn reduced_state_space(&self) -> Result<StateSpace> {
        self.validate_reduced()?;
        let DcMotor {
            ra, ki, kb, jm, bm, ..
        } = *self;
        let a = dmatrix![
            -(bm + ki * kb / ra) / jm, 0.0;
            1.0, 0.0
        ];
        let b = dmatrix![
            ki / (ra * jm), -1.0 / jm;
            0.0, 0.0
        ];
        let c = dmatrix![
            -kb / ra, 0.0;
            1.0, 0.0;
            0.0, 1.0
        ];
        let d = dmatrix![
            1.0 / ra, 0.0;
            0.0, 0.0;
            0.0, 0.0
        ];
        StateSpace::new(a, b, c, d)
    }

    /// `Θm(s)/Ea(s) = Ki / (La Jm s³ + (Ra Jm + Bm La) s² + (Kb Ki + Ra Bm) s)` with `TL = 0`
    /// (4-209), the chapter's closed form.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn theta_over_ea(&self) -> Result<TransferFunction> {
        self.validate()?;
        let DcMotor {
            ra,
            la,
            ki,
            kb,
            jm,
            bm,
        } = *self;
        TransferFunction::new(&[ki], &[la * jm, ra * jm + bm * la, kb * ki + ra * bm, 0.0])
    }

    /// `Ωm(s)/Ea(s) = Ki / (La Jm s² + (Ra Jm + Bm La) s + Kb Ki + Ra Bm)`: (4-209) times s.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn speed_over_ea(&self) -> Result<TransferFunction> {
        self.validate()?;
        let DcMotor {
            ra,
            la,
            ki,
            kb,
            jm,
            bm,
        } = *self;
        TransferFunction::new(&[ki], &[la * jm, ra * jm + bm * la, kb * ki + ra * bm])
    }

    /// `Ωm(s)/TL(s) = −(La s + Ra) / (La Jm s² + (Ra Jm + Bm La) s + Kb Ki + Ra Bm)` with
    /// `ea = 0`: a load torque slows the motor.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn speed_over_tl(&self) -> Result<TransferFunction> {
        self.validate()?;
        let DcMotor {
            ra,
            la,
            ki,
            kb,
            jm,
            bm,
        } = *self;
        TransferFunction::new(
            &[-la, -ra],
            &[la * jm, ra * jm + bm * la, kb * ki + ra * bm],
        )
    }

    /// `Θm(s)/Ea(s)` with La neglected: `Ki / (s (Ra Jm s + Ra Bm + Ki Kb))`.
    ///
    /// # Errors
    /// As [`reduced_state_space`](Self::reduced_state_space).
    pub fn reduced_theta_over_ea(&self) -> Result<TransferFunction> {
        self.validate_reduced()?;
        let DcMotor {
            ra, ki, kb, jm, bm, ..
        } = *self;
        TransferFunction::new(&[ki], &[ra * jm, ra * bm + ki * kb, 0.0])
    }

    /// Steady-state speed per volt, `Ki / (Ra Bm + Ki Kb)` (rad/s per V): the dc gain of
    /// Ωm/Ea.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn speed_dc_gain(&self) -> Result<f64> {
        self.validate_reduced()?;
        Ok(self.ki / (self.ra * self.bm + self.ki * self.kb))
    }

    /// Electrical time constant `La / Ra` (s).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn electrical_time_constant(&self) -> Result<f64> {
        self.validate()?;
        Ok(self.la / self.ra)
    }

    /// Mechanical time constant with La neglected, `Ra Jm / (Ra Bm + Ki Kb)` (s).
    ///
    /// # Errors
    /// As [`reduced_state_space`](Self::reduced_state_space).
    pub fn mechanical_time_constant(&self) -> Result<f64> {
        self.validate_reduced()?;
        Ok(self.ra * self.jm / (self.ra * self.bm + self.ki * self.kb))
    }

    /// Motor torque `Tm = Ki ia` (N-m) (4-205).
    pub fn torque(&self, ia: f64) -> f64 {
        self.ki * ia
    }

    /// Back emf `eb = Kb wm` (V) (4-206).
    pub fn back_emf(&self, wm: f64) -> f64 {
        self.kb * wm
    }

    /// Power converted, seen electrically: `P = eb ia` (W) (4-210).
    pub fn electrical_power(&self, ia: f64, wm: f64) -> f64 {
        self.back_emf(wm) * ia
    }

    /// Power converted, seen mechanically: `P = Tm wm` (W) (4-211). Equal to
    /// [`electrical_power`](Self::electrical_power) exactly when `Ki = Kb` (4-213).
    pub fn mechanical_power(&self, ia: f64, wm: f64) -> f64 {
        self.torque(ia) * wm
    }

    /// A motor with `Kb = Ki` (N-m/A = V/rad/s), the lossless conversion of (4-213).
    pub fn with_kb_equal_ki(mut self) -> DcMotor {
        self.kb = self.ki;
        self
    }
}
