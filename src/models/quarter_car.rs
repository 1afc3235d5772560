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
//! # Signals
//! | model | states `x` | inputs `u` | outputs `y` |
//! |---|---|---|---|
//! | [`QuarterCar::relative_state_space`] (4-323) | `z` \[m\], `z'` \[m/s\] | base acceleration `a = y''` \[m/s²\] | `z` \[m\] |
//! | [`ActiveQuarterCar::torque_state_space`] (4-328) | `z` \[m\], `z'` \[m/s\] | motor torque `T` \[N·m\] ([`DRIVE`]), `a` \[m/s²\] ([`BASE_ACCELERATION`]) | `z` \[m\] |
//! | [`ActiveQuarterCar::voltage_state_space`] (4-329) | `z` \[m\], `z'` \[m/s\], `ia` \[A\] | armature voltage `Va` \[V\] ([`DRIVE`]), `a` \[m/s²\] ([`BASE_ACCELERATION`]) | `z` \[m\] ([`Z`]), `ia` \[A\] ([`CURRENT`]) |
//! | [`ActiveQuarterCar::closed_loop_pd`] | as `voltage_state_space` | `a` \[m/s²\] | `z` \[m\], `ia` \[A\], `Va` \[V\] |
//! | [`QuarterCar2Dof::state_space`] | `xs` \[m\], `xs'` \[m/s\], `xu` \[m\], `xu'` \[m/s\] | road height `y` \[m\] | see [`outputs_2dof`] |
//!
//! The suspension deflection `z` comes first wherever it is an output.
//!
//! ```
//! use dynsys::models::quarter_car::QuarterCar;
//! let car = QuarterCar::default();              // m = 10 kg, k = 2.7135 N/m, c = 0.9135 N-s/m
//! let g = car.relative_state_space().transfer_function(0, 0)?;
//! assert!(g.approx_eq(&car.relative_over_acceleration(), 1e-9));       // (4-324)
//! let p = car.params();
//! assert!((g.dc_gain() + p.m / p.k).abs() < 1e-9);                     // static sag −1/ω_n²
//! # Ok::<(), dynsys::Error>(())
//! ```

use nalgebra::{DMatrix, dmatrix};

use crate::error::{Result, check_non_negative, check_positive};
use crate::models::dc_motor::DcMotorParams;
use crate::models::validated::{built, check_builds};
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// Parameters of the passive 1-DOF quarter car (Fig. 4-84 c, (4-322)), SI. The [`Default`]
/// is the chapter's table: `m = 10 kg`, `k = 2.7135 N/m`, `c = 0.9135 N-s/m` (the chapter
/// writes the unit of c as "N-m/s⁻¹"; a damping coefficient is N-s/m).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QuarterCarParams {
    /// Effective quarter-car mass m (kg), positive.
    pub m: f64,
    /// Effective stiffness k (N/m), positive.
    pub k: f64,
    /// Effective damping c (N-s/m), not negative.
    pub c: f64,
}

impl Default for QuarterCarParams {
    fn default() -> Self {
        QuarterCarParams {
            m: 10.0,
            k: 2.7135,
            c: 0.9135,
        }
    }
}

impl QuarterCarParams {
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
}

/// The passive 1-DOF quarter car (4-322 … 4-324), validated; signals in the
/// [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "QuarterCarParams", into = "QuarterCarParams")
)]
pub struct QuarterCar {
    params: QuarterCarParams,
}

validated_model!(QuarterCar, QuarterCarParams);

impl QuarterCar {
    /// Builds the car from validated parameters.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the bad parameter (see
    /// [`QuarterCarParams::validate`]); [`crate::Error::Invalid`] if the parameters, each in
    /// range, combine into a coefficient that overflows.
    pub fn new(params: QuarterCarParams) -> Result<QuarterCar> {
        params.validate()?;
        let car = QuarterCar { params };
        check_builds("quarter car", &params, car.builds())?;
        Ok(car)
    }

    fn builds(&self) -> Result<()> {
        self.try_relative_state_space()?;
        self.try_relative_over_acceleration()?;
        self.try_transmissibility().map(drop)
    }

    /// Natural frequency `ω_n = sqrt(k/m)` (rad/s).
    pub fn natural_frequency(&self) -> f64 {
        (self.params.k / self.params.m).sqrt()
    }

    /// Damping ratio `ζ = c / (2 sqrt(k m))`.
    pub fn damping_ratio(&self) -> f64 {
        let p = &self.params;
        p.c / (2.0 * (p.k * p.m).sqrt())
    }

    fn try_relative_state_space(&self) -> Result<StateSpace> {
        let QuarterCarParams { m, k, c } = self.params;
        StateSpace::new(
            dmatrix![0.0, 1.0; -k / m, -c / m],
            dmatrix![0.0; -1.0],
            dmatrix![1.0, 0.0],
            dmatrix![0.0],
        )
    }

    /// Relative motion under base acceleration (4-323): states `(z [m], z' [m/s])`, input
    /// `a = y''` (m/s²), output z (m).
    pub fn relative_state_space(&self) -> StateSpace {
        built(self.try_relative_state_space())
    }

    fn try_relative_over_acceleration(&self) -> Result<TransferFunction> {
        let (wn, zeta) = (self.natural_frequency(), self.damping_ratio());
        TransferFunction::new(&[-1.0], &[1.0, 2.0 * zeta * wn, wn * wn])
    }

    /// `Z(s)/A(s) = −1 / (s² + 2ζω_n s + ω_n²)` (4-324), from ω_n and ζ.
    pub fn relative_over_acceleration(&self) -> TransferFunction {
        built(self.try_relative_over_acceleration())
    }

    fn try_transmissibility(&self) -> Result<TransferFunction> {
        let QuarterCarParams { m, k, c } = self.params;
        TransferFunction::new(&[c, k], &[m, c, k])
    }

    /// Displacement transmissibility `X(s)/Y(s) = (c s + k) / (m s² + c s + k)`, from (4-322).
    pub fn transmissibility(&self) -> TransferFunction {
        built(self.try_transmissibility())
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

/// Parameters of the active 1-DOF quarter car: a dc motor and rack (Fig. 4-85, 4-86). The
/// [`Default`] is the chapter's car, our [`DcMotorParams::default`] (the chapter's motor has
/// no numbers) and a pinion radius `r = 0.02 m` (our choice). The motor's `Ki` is the
/// chapter's `Km` in (4-329).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ActiveQuarterCarParams {
    /// The passive car.
    pub car: QuarterCarParams,
    /// The motor.
    pub motor: DcMotorParams,
    /// Pinion radius r (m), positive.
    pub r: f64,
}

impl ActiveQuarterCarParams {
    /// Pinion radius of the default active car (m).
    pub const DEFAULT_RADIUS: f64 = 0.02;

    /// Checks the car, the motor and `r > 0`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        self.car.validate()?;
        self.motor.validate()?;
        check_positive("r (pinion radius)", self.r)
    }
}

impl Default for ActiveQuarterCarParams {
    fn default() -> Self {
        ActiveQuarterCarParams {
            car: QuarterCarParams::default(),
            motor: DcMotorParams::default(),
            r: Self::DEFAULT_RADIUS,
        }
    }
}

/// The active 1-DOF quarter car (4-328, 4-329), validated; signals in the
/// [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "ActiveQuarterCarParams", into = "ActiveQuarterCarParams")
)]
pub struct ActiveQuarterCar {
    params: ActiveQuarterCarParams,
}

validated_model!(ActiveQuarterCar, ActiveQuarterCarParams);

impl ActiveQuarterCar {
    /// Builds the active car from validated parameters.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the first bad parameter (see
    /// [`ActiveQuarterCarParams::validate`]); [`crate::Error::Invalid`] if the parameters,
    /// each in range, combine into a coefficient that overflows.
    ///
    /// ```
    /// use dynsys::models::quarter_car::{ActiveQuarterCar, ActiveQuarterCarParams};
    /// let bad = ActiveQuarterCarParams { r: 0.0, ..ActiveQuarterCarParams::default() };
    /// assert!(ActiveQuarterCar::new(bad).unwrap_err().to_string().contains("pinion radius"));
    /// ```
    pub fn new(params: ActiveQuarterCarParams) -> Result<ActiveQuarterCar> {
        params.validate()?;
        let car = ActiveQuarterCar { params };
        check_builds("active quarter car", &params, car.builds())?;
        Ok(car)
    }

    fn builds(&self) -> Result<()> {
        self.try_torque_state_space()?;
        self.try_z_over_torque()?;
        self.try_voltage_state_space()?;
        self.try_z_over_voltage()?;
        self.try_z_over_acceleration().map(drop)
    }

    /// Equivalent `(J, B, K) = (m r² + Jm, c r² + Bm, k r²)` at the motor shaft (Fig. 4-86).
    pub fn equivalent(&self) -> (f64, f64, f64) {
        let ActiveQuarterCarParams { car, motor, r } = self.params;
        let r2 = r * r;
        (car.m * r2 + motor.jm, car.c * r2 + motor.bm, car.k * r2)
    }

    fn try_torque_state_space(&self) -> Result<StateSpace> {
        let (j, b, k) = self.equivalent();
        let (r, m) = (self.params.r, self.params.car.m);
        // J θ'' + B θ' + K θ = T − m r a,  z = r θ
        StateSpace::new(
            dmatrix![0.0, 1.0; -k / j, -b / j],
            dmatrix![0.0, 0.0; r / j, -m * r * r / j],
            dmatrix![1.0, 0.0],
            dmatrix![0.0, 0.0],
        )
    }

    /// Torque-driven model (4-328): states `(z [m], z' [m/s])`, inputs `(T [N-m], a [m/s²])`,
    /// output z (m).
    pub fn torque_state_space(&self) -> StateSpace {
        built(self.try_torque_state_space())
    }

    fn try_z_over_torque(&self) -> Result<TransferFunction> {
        let (j, b, k) = self.equivalent();
        TransferFunction::new(&[self.params.r], &[j, b, k])
    }

    /// `Z(s)/T(s) = r / (J s² + B s + K)` (4-328).
    pub fn z_over_torque(&self) -> TransferFunction {
        built(self.try_z_over_torque())
    }

    fn try_voltage_state_space(&self) -> Result<StateSpace> {
        let (j, b, k) = self.equivalent();
        let (r, m) = (self.params.r, self.params.car.m);
        let DcMotorParams { ra, la, ki, kb, .. } = self.params.motor;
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

    /// Voltage-driven model with the armature circuit: states `(z [m], z' [m/s], ia [A])`,
    /// inputs `(Va [V], a [m/s²])`, outputs `(z [m], ia [A])` (indices [`Z`], [`CURRENT`]).
    /// `La ia' = Va − Ra ia − Kb z'/r`, `J z''/r + B z'/r + K z/r = Ki ia − m r a`.
    pub fn voltage_state_space(&self) -> StateSpace {
        built(self.try_voltage_state_space())
    }

    /// The armature lag `La/Ra s + 1` and the denominator of (4-329).
    fn den_4_329(&self) -> Result<(TransferFunction, TransferFunction)> {
        let (j, b, k) = self.equivalent();
        let DcMotorParams { ra, la, ki, kb, .. } = self.params.motor;
        let s = TransferFunction::s();
        let lag = (la / ra) * &s + 1.0;
        let mech = TransferFunction::new(&[j, b, k], &[1.0])?;
        let den = &(&lag * &mech) + &((ki * kb / ra) * &s);
        Ok((lag, den))
    }

    fn try_z_over_voltage(&self) -> Result<TransferFunction> {
        let (_, den) = self.den_4_329()?;
        let DcMotorParams { ra, ki, .. } = self.params.motor;
        TransferFunction::gain(ki * self.params.r / ra).checked_div(&den)
    }

    /// `Z(s)/Va(s) = (Km r / Ra) / ((La/Ra s + 1)(J s² + B s + K) + Km Kb s / Ra)` (4-329).
    pub fn z_over_voltage(&self) -> TransferFunction {
        built(self.try_z_over_voltage())
    }

    fn try_z_over_acceleration(&self) -> Result<TransferFunction> {
        let (lag, den) = self.den_4_329()?;
        let r = self.params.r;
        ((-self.params.car.m * r * r) * &lag).checked_div(&den)
    }

    /// `Z(s)/A(s) = −(La/Ra s + 1) r m r / ((La/Ra s + 1)(J s² + B s + K) + Km Kb s / Ra)`
    /// (4-329), the base acceleration as a disturbance.
    pub fn z_over_acceleration(&self) -> TransferFunction {
        built(self.try_z_over_acceleration())
    }

    /// The voltage-driven car under proportional-derivative feedback of the suspension
    /// deflection, `Va = −(kp z + kd z')` (kp in V/m, kd in V-s/m): states as
    /// [`voltage_state_space`](Self::voltage_state_space), input a (m/s²), outputs
    /// `(z [m], ia [A], Va [V])`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for negative or non-finite gains;
    /// [`crate::Error::NonFiniteEntry`] if a gain is so large that a closed-loop entry
    /// overflows.
    pub fn closed_loop_pd(&self, kp: f64, kd: f64) -> Result<StateSpace> {
        check_non_negative("kp", kp)?;
        check_non_negative("kd", kd)?;
        let (a, b, _, _) = self.voltage_state_space().into_matrices();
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

/// Parameters of the 2-DOF quarter car (Fig. 4-84 b), SI: body (sprung mass) on the
/// suspension spring and damper, wheel (unsprung mass) on the tyre spring, driven by the road
/// height y. The chapter gives no numbers for it; the [`Default`] is a typical passenger-car
/// corner (our choice, in the range used in suspension studies): `ms = 250 kg`, `mu = 40 kg`,
/// `ks = 16 000 N/m`, `cs = 1 000 N-s/m`, `kt = 160 000 N/m`; tyre damping neglected.
/// Body bounce ≈ 1.2 Hz, wheel hop ≈ 10.5 Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QuarterCar2DofParams {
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

impl Default for QuarterCar2DofParams {
    fn default() -> Self {
        QuarterCar2DofParams {
            ms: 250.0,
            mu: 40.0,
            ks: 16_000.0,
            cs: 1_000.0,
            kt: 160_000.0,
        }
    }
}

impl QuarterCar2DofParams {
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
}

/// The 2-DOF quarter car, validated; signals in the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "QuarterCar2DofParams", into = "QuarterCar2DofParams")
)]
pub struct QuarterCar2Dof {
    params: QuarterCar2DofParams,
}

validated_model!(QuarterCar2Dof, QuarterCar2DofParams);

impl QuarterCar2Dof {
    /// Builds the car from validated parameters.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the first bad parameter (see
    /// [`QuarterCar2DofParams::validate`]); [`crate::Error::Invalid`] if the parameters,
    /// each in range, combine into a coefficient that overflows.
    pub fn new(params: QuarterCar2DofParams) -> Result<QuarterCar2Dof> {
        params.validate()?;
        let car = QuarterCar2Dof { params };
        check_builds(
            "2-DOF quarter car",
            &params,
            car.try_state_space().map(drop),
        )?;
        Ok(car)
    }

    fn try_state_space(&self) -> Result<StateSpace> {
        let QuarterCar2DofParams { ms, mu, ks, cs, kt } = self.params;
        let body = [-ks / ms, -cs / ms, ks / ms, cs / ms];
        let a = dmatrix![
            0.0, 1.0, 0.0, 0.0;
            body[0], body[1], body[2], body[3];
            0.0, 0.0, 0.0, 1.0;
            ks / mu, cs / mu, -(ks + kt) / mu, -cs / mu
        ];
        let b = dmatrix![0.0; 0.0; 0.0; kt / mu];
        let c = dmatrix![
            1.0, 0.0, 0.0, 0.0;
            0.0, 0.0, 1.0, 0.0;
            1.0, 0.0, -1.0, 0.0;
            0.0, 0.0, 1.0, 0.0;
            body[0], body[1], body[2], body[3]
        ];
        let d = dmatrix![0.0; 0.0; 0.0; -1.0; 0.0];
        StateSpace::new(a, b, c, d)
    }

    /// `ms xs'' = −ks (xs − xu) − cs (xs' − xu')`,
    /// `mu xu'' = ks (xs − xu) + cs (xs' − xu') − kt (xu − y)`:
    /// states `(xs [m], xs' [m/s], xu [m], xu' [m/s])`, input y (m), outputs as in
    /// [`outputs_2dof`] (body, wheel, suspension and tyre deflections \[m\], body
    /// acceleration \[m/s²\]).
    pub fn state_space(&self) -> StateSpace {
        built(self.try_state_space())
    }
}
