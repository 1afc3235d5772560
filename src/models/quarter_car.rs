//! Quarter-car suspension (Example 4-11-3, Fig. 4-84 … 4-86).
//!
//! * [`QuarterCar`]: the passive 1-DOF model of Fig. 4-84 (c) under base excitation,
//!   `m x'' + c x' + k x = c y' + k y` (4-322); with `z = x − y` and `a = y''`,
//!   `z'' + 2ζω_n z' + ω_n² z = −a` (4-323), `Z/A = −1 / (s² + 2ζω_n s + ω_n²)` (4-324),
//!   `ω_n = sqrt(k/m)`, `ζ = c / (2 sqrt(k m))`.
//! * [`ActiveQuarterCar`]: the dc motor of [`crate::models::dc_motor`] drives the mass
//!   through a rack and pinion of radius r, `z = θ r` (Fig. 4-85):
//!   `Z = r / (J s² + B s + K) [T − m r A]` with `J = m r² + Jm`, `B = c r² + Bm`,
//!   `K = k r²` (4-328) — the base acceleration acts as a disturbance torque `m r A`; with the
//!   armature circuit, (4-329).
//!   (The chapter's (4-325) prints `c y` on the right where (4-322) has `c y'`; the damper
//!   acts on the relative velocity, and (4-326) follows only with `c y'`.)
//! * [`QuarterCar2Dof`]: sprung and unsprung masses on suspension and tyre springs
//!   (Fig. 4-84 b), driven by the road profile.
//!
//! ```
//! use dynsys::models::quarter_car::QuarterCar;
//! let car = QuarterCar::default();              // m = 10 kg, k = 2.7135 N/m, c = 0.9135 N-s/m
//! let g = car.relative_state_space()?.transfer_function(0, 0)?;
//! assert!(g.approx_eq(&car.relative_over_acceleration()?, 1e-9));     // (4-324)
//! assert!((g.dc_gain() + car.m / car.k).abs() < 1e-9);                // static sag −1/ω_n²
//! # Ok::<(), dynsys::Error>(())
//! ```

use nalgebra::{DMatrix, dmatrix};

use crate::error::{Result, check_non_negative, check_positive};
use crate::models::dc_motor::DcMotor;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// Passive 1-DOF quarter car (Fig. 4-84 c), SI. The [`Default`] is the chapter's table:
/// `m = 10 kg`, `k = 2.7135 N/m`, `c = 0.9135 N-s/m` (the chapter writes the unit of c as
/// "N-m/s⁻¹"; a damping coefficient is N-s/m).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QuarterCar {
    /// Effective quarter-car mass m (kg), positive.
    pub m: f64,
    /// Effective stiffness k (N/m), positive.
    pub k: f64,
    /// Effective damping c (N-s/m), not negative.
    pub c: f64,
}

impl Default for QuarterCar {
    fn default() -> Self {
        QuarterCar {
            m: 10.0,
            k: 2.7135,
            c: 0.9135,
        }
    }
}

impl QuarterCar {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for `m`, `k` not finite and positive or `c`
    /// negative.
    pub fn validate(&self) -> Result<()> {
        check_positive("m", self.m)?;
        check_positive("k", self.k)?;
        check_non_negative("c", self.c)
    }

    /// Natural frequency `ω_n = sqrt(k/m)` (rad/s).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn natural_frequency(&self) -> Result<f64> {
        self.validate()?;
        Ok((self.k / self.m).sqrt())
    }

    /// Damping ratio `ζ = c / (2 sqrt(k m))`.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn damping_ratio(&self) -> Result<f64> {
        self.validate()?;
        Ok(self.c / (2.0 * (self.k * self.m).sqrt()))
    }

    /// Relative motion under base acceleration (4-323): states `(z [m], z' [m/s])`, input
    /// `a = y''` (m/s²), output z.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn relative_state_space(&self) -> Result<StateSpace> {
        self.validate()?;
        let QuarterCar { m, k, c } = *self;
        StateSpace::new(
            dmatrix![0.0, 1.0; -k / m, -c / m],
            dmatrix![0.0; -1.0],
            dmatrix![1.0, 0.0],
            dmatrix![0.0],
        )
    }

    /// `Z(s)/A(s) = −1 / (s² + 2ζω_n s + ω_n²)` (4-324), from ω_n and ζ.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn relative_over_acceleration(&self) -> Result<TransferFunction> {
        let (wn, zeta) = (self.natural_frequency()?, self.damping_ratio()?);
        TransferFunction::new(&[-1.0], &[1.0, 2.0 * zeta * wn, wn * wn])
    }

    /// Displacement transmissibility `X(s)/Y(s) = (c s + k) / (m s² + c s + k)`, from (4-322).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn transmissibility(&self) -> Result<TransferFunction> {
        self.validate()?;
        TransferFunction::new(&[self.c, self.k], &[self.m, self.c, self.k])
    }
}

/// Output index of z in [`ActiveQuarterCar::voltage_state_space`].
pub const Z: usize = 0;
/// Output index of the armature current in [`ActiveQuarterCar::voltage_state_space`].
pub const CURRENT: usize = 1;
/// Input index of the armature voltage (or motor torque) of the active model.
pub const DRIVE: usize = 0;
/// Input index of the base acceleration of the active model.
pub const BASE_ACCELERATION: usize = 1;

/// Active 1-DOF quarter car: a dc motor and rack (Fig. 4-85, 4-86). The [`Default`] is the
/// chapter's car, our [`DcMotor::default`] (the chapter's motor has no numbers) and a pinion
/// radius `r = 0.02 m` (our choice). The motor's `Ki` is the chapter's `Km` in (4-329).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ActiveQuarterCar {
    /// The passive car.
    pub car: QuarterCar,
    /// The motor.
    pub motor: DcMotor,
    /// Pinion radius r (m), positive.
    pub r: f64,
}

impl Default for ActiveQuarterCar {
    fn default() -> Self {
        ActiveQuarterCar::standard()
    }
}

impl ActiveQuarterCar {
    /// Pinion radius of the default active car (m).
    pub const DEFAULT_RADIUS: f64 = 0.02;

    /// An active car from its parts.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn new(car: QuarterCar, motor: DcMotor, r: f64) -> Result<ActiveQuarterCar> {
        let a = ActiveQuarterCar { car, motor, r };
        a.validate()?;
        Ok(a)
    }

    /// The chapter's car with the default motor and a 0.02 m pinion.
    pub fn standard() -> ActiveQuarterCar {
        ActiveQuarterCar {
            car: QuarterCar::default(),
            motor: DcMotor::default(),
            r: Self::DEFAULT_RADIUS,
        }
    }

    /// Checks the car, the motor and `r > 0`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        self.car.validate()?;
        self.motor.validate()?;
        check_positive("r (pinion radius)", self.r)
    }

    /// Equivalent `(J, B, K) = (m r² + Jm, c r² + Bm, k r²)` at the motor shaft (Fig. 4-86).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn equivalent(&self) -> Result<(f64, f64, f64)> {
        self.validate()?;
        let r2 = self.r * self.r;
        Ok((
            self.car.m * r2 + self.motor.jm,
            self.car.c * r2 + self.motor.bm,
            self.car.k * r2,
        ))
    }

    /// Torque-driven model (4-328): states `(z [m], z' [m/s])`, inputs `(T [N-m], a [m/s²])`,
    /// output z.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn torque_state_space(&self) -> Result<StateSpace> {
        let (j, b, k) = self.equivalent()?;
        let (r, m) = (self.r, self.car.m);
        // J θ'' + B θ' + K θ = T − m r a,  z = r θ
        StateSpace::new(
            dmatrix![0.0, 1.0; -k / j, -b / j],
            dmatrix![0.0, 0.0; r / j, -m * r * r / j],
            dmatrix![1.0, 0.0],
            dmatrix![0.0, 0.0],
        )
    }

    /// `Z(s)/T(s) = r / (J s² + B s + K)` (4-328).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn z_over_torque(&self) -> Result<TransferFunction> {
        let (j, b, k) = self.equivalent()?;
        TransferFunction::new(&[self.r], &[j, b, k])
    }

    /// Voltage-driven model with the armature circuit: states `(z [m], z' [m/s], ia [A])`,
    /// inputs `(Va [V], a [m/s²])`, outputs `(z, ia)` (indices [`Z`], [`CURRENT`]).
    /// `La ia' = Va − Ra ia − Kb z'/r`, `J z''/r + B z'/r + K z/r = Ki ia − m r a`.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn voltage_state_space(&self) -> Result<StateSpace> {
        let (j, b, k) = self.equivalent()?;
        let (r, m) = (self.r, self.car.m);
        let DcMotor { ra, la, ki, kb, .. } = self.motor;
        StateSpace::new(
            dmatrix![
                0.0, 1.0, 0.0;
                -k / j, -b / j, ki * r / j;
                0.0, -kb / (la * r), -ra / la
            ],
            dmatrix![0.0, 0.0; 0.0, -m * r * r / j; 1.0 / la, 0.0],
            dmatrix![1.0, 0.0, 0.0; 0.0, 0.0, 1.0],
            DMatrix::zeros(2, 2),
        )
    }

    fn den_4_329(&self) -> Result<(TransferFunction, TransferFunction)> {
        let (j, b, k) = self.equivalent()?;
        let DcMotor { ra, la, ki, kb, .. } = self.motor;
        let s = TransferFunction::s();
        let lag = (la / ra) * &s + 1.0;
        let mech = TransferFunction::new(&[j, b, k], &[1.0])?;
        let den = &(&lag * &mech) + &((ki * kb / ra) * &s);
        Ok((lag, den))
    }

    /// `Z(s)/Va(s) = (Km r / Ra) / ((La/Ra s + 1)(J s² + B s + K) + Km Kb s / Ra)` (4-329).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn z_over_voltage(&self) -> Result<TransferFunction> {
        let (_, den) = self.den_4_329()?;
        let num = TransferFunction::gain(self.motor.ki * self.r / self.motor.ra);
        num.checked_div(&den)
    }

    /// `Z(s)/A(s) = −(La/Ra s + 1) r m r / ((La/Ra s + 1)(J s² + B s + K) + Km Kb s / Ra)`
    /// (4-329), the base acceleration as a disturbance.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn z_over_acceleration(&self) -> Result<TransferFunction> {
        let (lag, den) = self.den_4_329()?;
        let m_r_r = self.car.m * self.r * self.r;
        ((-m_r_r) * &lag).checked_div(&den)
    }

    /// The voltage-driven car under proportional-derivative feedback of the suspension
    /// deflection, `Va = −(kp z + kd z')` (kp in V/m, kd in V-s/m): states as
    /// [`voltage_state_space`](Self::voltage_state_space), input a (m/s²), outputs
    /// `(z, ia, Va)`.
    ///
    /// # Errors
    /// As [`validate`](Self::validate); [`crate::Error::InvalidParameter`] for negative or
    /// non-finite gains.
    pub fn closed_loop_pd(&self, kp: f64, kd: f64) -> Result<StateSpace> {
        check_non_negative("kp", kp)?;
        check_non_negative("kd", kd)?;
        let open = self.voltage_state_space()?;
        let (a, b, _, _) = open.into_matrices();
        let kgain = dmatrix![kp, kd, 0.0];
        let b_va = b.columns(DRIVE, 1).into_owned();
        let a_cl = &a - &b_va * &kgain;
        let b_a = b.columns(BASE_ACCELERATION, 1).into_owned();
        let c = dmatrix![1.0, 0.0, 0.0; 0.0, 0.0, 1.0; -kp, -kd, 0.0];
        StateSpace::new(a_cl, b_a, c, DMatrix::zeros(3, 1))
    }
}

/// Output indices of [`QuarterCar2Dof::state_space`].
pub mod outputs_2dof {
    /// Sprung-mass (body) displacement x_s (m).
    pub const BODY: usize = 0;
    /// Unsprung-mass (wheel) displacement x_u (m).
    pub const WHEEL: usize = 1;
    /// Suspension deflection x_s − x_u (m).
    pub const SUSPENSION: usize = 2;
    /// Tyre deflection x_u − y (m).
    pub const TYRE: usize = 3;
    /// Body acceleration x_s'' (m/s²).
    pub const BODY_ACCELERATION: usize = 4;
}

/// 2-DOF quarter car (Fig. 4-84 b), SI: body (sprung mass) on the suspension spring and
/// damper, wheel (unsprung mass) on the tyre spring, driven by the road height y.
/// The chapter gives no numbers for it; the [`Default`] is a typical passenger-car corner
/// (our choice, in the range used in suspension studies): `ms = 250 kg`, `mu = 40 kg`,
/// `ks = 16 000 N/m`, `cs = 1 000 N-s/m`, `kt = 160 000 N/m`; tyre damping neglected.
/// Body bounce ≈ 1.2 Hz, wheel hop ≈ 10.5 Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QuarterCar2Dof {
    /// Sprung mass ms (kg), positive.
    pub ms: f64,
    /// Unsprung mass mu (kg), positive.
    pub mu: f64,
    /// Suspension stiffness ks (N/m), positive.
    pub ks: f64,
    /// Suspension damping cs (N-s/m), not negative.
    pub cs: f64,
    /// Tyre stiffness kt (N/m), positive.
    pub kt: f64,
}

impl Default for QuarterCar2Dof {
    fn default() -> Self {
        QuarterCar2Dof {
            ms: 250.0,
            mu: 40.0,
            ks: 16_000.0,
            cs: 1_000.0,
            kt: 160_000.0,
        }
    }
}

impl QuarterCar2Dof {
    /// Checks the parameters.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        check_positive("ms (sprung mass)", self.ms)?;
        check_positive("mu (unsprung mass)", self.mu)?;
        check_positive("ks", self.ks)?;
        check_non_negative("cs", self.cs)?;
        check_positive("kt", self.kt)
    }

    /// `ms xs'' = −ks (xs − xu) − cs (xs' − xu')`,
    /// `mu xu'' = ks (xs − xu) + cs (xs' − xu') − kt (xu − y)`:
    /// states `(xs [m], xs' [m/s], xu [m], xu' [m/s])`, input y (m), outputs as in
    /// [`outputs_2dof`].
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn state_space(&self) -> Result<StateSpace> {
        self.validate()?;
        let QuarterCar2Dof { ms, mu, ks, cs, kt } = *self;
        let a = dmatrix![
            0.0, 1.0, 0.0, 0.0;
            -ks / ms, -cs / ms, ks / ms, cs / ms;
            0.0, 0.0, 0.0, 1.0;
            ks / mu, cs / mu, -(ks + kt) / mu, -cs / mu
        ];
        let b = dmatrix![0.0; 0.0; 0.0; kt / mu];
        let c = dmatrix![
            1.0, 0.0, 0.0, 0.0;
            0.0, 0.0, 1.0, 0.0;
            1.0, 0.0, -1.0, 0.0;
            0.0, 0.0, 1.0, 0.0;
            -ks / ms, -cs / ms, ks / ms, cs / ms
        ];
        let d = dmatrix![0.0; 0.0; 0.0; -1.0; 0.0];
        StateSpace::new(a, b, c, d)
    }
}
