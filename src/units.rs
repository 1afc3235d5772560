//! Unit conversions the chapter uses: oz-in, ft-lb, lb, in, hp, rpm, degrees Rankine and
//! Kelvin, and the gas constant of air in both unit systems.
//!
//! Every constant is "how many SI units make one of the named unit", so a value in the named
//! unit times the constant is the SI value: `torque_n_m = torque_oz_in * OZ_IN`.
//! The exact definitions (international inch, foot and pound, standard gravity) are used; where
//! the chapter rounds (4.45 N per lbf, 0.4536 kg per lb, 746 W per hp) the rounded value is
//! given separately and named as the chapter's.
//!
//! ```
//! use dynsys::units;
//! // The fin servo's torque constant, 9.0 oz-in/A (Example 4-11-1), in N-m/A, equals its
//! // back-emf constant 0.0636 V/rad/s to the digits printed: Ki = Kb in SI (4-213).
//! let ki_si = units::oz_in_to_n_m(9.0);
//! assert!((ki_si - 0.0636).abs() < 0.5e-4);
//! // Kb = (746/550) Ki with Ki in ft-lb/A (4-217)
//! assert!((units::KB_PER_KI_FT_LB_CHAPTER - 1.356).abs() < 0.5e-3);
//! ```

use crate::error::{Result, check_finite};

/// One inch in metres (exact).
pub const INCH: f64 = 0.0254;
/// One foot in metres (exact).
pub const FOOT: f64 = 0.3048;
/// One pound-mass in kilograms (exact).
pub const POUND_MASS: f64 = 0.453_592_37;
/// Standard gravity g0 in m/s² (exact), used to define the pound-force and ounce-force.
pub const STANDARD_GRAVITY: f64 = 9.806_65;
/// One pound-force in newtons: `POUND_MASS · STANDARD_GRAVITY` = 4.448 221 615 260 5 N.
pub const POUND_FORCE: f64 = POUND_MASS * STANDARD_GRAVITY;
/// One ounce-force in newtons: a sixteenth of a pound-force.
pub const OUNCE_FORCE: f64 = POUND_FORCE / 16.0;
/// One ounce-inch (torque) in N-m: 7.061 551 8 × 10⁻³ N-m.
pub const OZ_IN: f64 = OUNCE_FORCE * INCH;
/// One foot-pound (torque, or energy) in N-m (J): 1.355 817 948 N-m.
pub const FT_LB: f64 = POUND_FORCE * FOOT;
/// One horsepower in watts as the chapter uses it, 746 W (4-214); this is the electrical
/// horsepower.
pub const HP_WATTS_CHAPTER: f64 = 746.0;
/// One horsepower in ft-lb/s, 550 (4-215); the exact mechanical horsepower.
pub const HP_FT_LB_PER_S: f64 = 550.0;
/// The mechanical horsepower in watts, `550 · FT_LB` = 745.699 871 6 W.
pub const HP_WATTS_MECHANICAL: f64 = HP_FT_LB_PER_S * FT_LB;
/// `Kb / Ki` when Kb is in V/rad/s and Ki in ft-lb/A, as the chapter computes it:
/// 746/550 = 1.356 (4-217).
pub const KB_PER_KI_FT_LB_CHAPTER: f64 = HP_WATTS_CHAPTER / HP_FT_LB_PER_S;
/// One revolution per minute in rad/s: 2π/60.
pub const RPM: f64 = std::f64::consts::TAU / 60.0;
/// Kelvin per degree Rankine: 5/9 (a temperature *difference* of 1 °R is 5/9 K).
pub const KELVIN_PER_RANKINE: f64 = 5.0 / 9.0;
/// Specific gas constant of dry air in J/(kg K) (= m²/(s² K)): 287.05.
pub const R_AIR_SI: f64 = 287.05;
/// Specific gas constant of dry air in ft-lbf/(lbm °R): 53.35, the value the chapter takes
/// from its reference \[1\] (Example 4-10-3).
pub const R_AIR_ENGLISH: f64 = 53.35;
/// The chapter's rounded pound-force, 4.45 N (Example 4-10-3).
pub const POUND_FORCE_CHAPTER: f64 = 4.45;
/// The chapter's rounded pound-mass, 0.4536 kg (Example 4-10-3).
pub const POUND_MASS_CHAPTER: f64 = 0.4536;

/// Torque in oz-in to N-m.
pub fn oz_in_to_n_m(t: f64) -> f64 {
    t * OZ_IN
}

/// Torque in N-m to oz-in.
pub fn n_m_to_oz_in(t: f64) -> f64 {
    t / OZ_IN
}

/// Torque in ft-lb to N-m.
pub fn ft_lb_to_n_m(t: f64) -> f64 {
    t * FT_LB
}

/// Torque in N-m to ft-lb.
pub fn n_m_to_ft_lb(t: f64) -> f64 {
    t / FT_LB
}

/// Inertia in oz-in-s² to kg-m² (an oz-in-s² is an oz-in of torque per rad/s²).
pub fn oz_in_s2_to_kg_m2(j: f64) -> f64 {
    j * OZ_IN
}

/// Viscous friction in oz-in-s (oz-in per rad/s) to N-m-s.
pub fn oz_in_s_to_n_m_s(b: f64) -> f64 {
    b * OZ_IN
}

/// Force in lbf to N.
pub fn lbf_to_n(f: f64) -> f64 {
    f * POUND_FORCE
}

/// Mass in lbm to kg.
pub fn lbm_to_kg(m: f64) -> f64 {
    m * POUND_MASS
}

/// Length in inches to metres.
pub fn in_to_m(x: f64) -> f64 {
    x * INCH
}

/// Length in feet to metres.
pub fn ft_to_m(x: f64) -> f64 {
    x * FOOT
}

/// Power in watts to horsepower as the chapter counts it, `P / 746` (4-214).
pub fn watts_to_hp(p: f64) -> f64 {
    p / HP_WATTS_CHAPTER
}

/// Power in ft-lb/s to horsepower, `P / 550` (4-215).
pub fn ft_lb_per_s_to_hp(p: f64) -> f64 {
    p / HP_FT_LB_PER_S
}

/// Speed in rpm to rad/s.
pub fn rpm_to_rad_s(w: f64) -> f64 {
    w * RPM
}

/// Speed in rad/s to rpm.
pub fn rad_s_to_rpm(w: f64) -> f64 {
    w / RPM
}

/// Absolute temperature in °R to K (`T_K = T_R · 5/9`).
pub fn rankine_to_kelvin(t: f64) -> f64 {
    t * KELVIN_PER_RANKINE
}

/// Absolute temperature in K to °R (`T_R = T_K · 9/5`).
pub fn kelvin_to_rankine(t: f64) -> f64 {
    t / KELVIN_PER_RANKINE
}

/// Temperature in °C to K.
pub fn celsius_to_kelvin(t: f64) -> f64 {
    t + 273.15
}

/// A specific gas constant in ft-lbf/(lbm °R) to J/(kg K).
///
/// `R_SI = R_E · FOOT · POUND_FORCE / POUND_MASS · 9/5`: a kelvin is 9/5 of a degree Rankine,
/// so a constant *per degree* grows by 9/5 when the degree becomes a kelvin. The chapter
/// divides by 9/5 instead (Example 4-10-3), which gives 88.63 where 287.0 is right; see
/// [`crate::models::tanks`].
///
/// ```
/// use dynsys::units;
/// let r = units::gas_constant_english_to_si(units::R_AIR_ENGLISH);
/// assert!((r - units::R_AIR_SI).abs() < 0.05);
/// ```
pub fn gas_constant_english_to_si(r: f64) -> f64 {
    r * FOOT * POUND_FORCE / POUND_MASS / KELVIN_PER_RANKINE
}

/// A specific gas constant in J/(kg K) to ft-lbf/(lbm °R) (inverse of
/// [`gas_constant_english_to_si`]).
pub fn gas_constant_si_to_english(r: f64) -> f64 {
    r / (FOOT * POUND_FORCE / POUND_MASS / KELVIN_PER_RANKINE)
}

/// Back-emf constant in V/rad/s of a motor whose torque constant is `ki` N-m/A: the same
/// number, `Kb = Ki` (4-213), because `eb ia = Tm wm` (4-210, 4-211) when no power is lost
/// in the conversion.
///
/// # Errors
/// [`crate::Error::NonFinite`] for a NaN or infinite `ki`.
pub fn kb_from_ki_si(ki: f64) -> Result<f64> {
    check_finite("Ki (N-m/A)", &[ki])?;
    Ok(ki)
}

/// Back-emf constant in V/rad/s of a motor whose torque constant is `ki` ft-lb/A:
/// `Kb = FT_LB · Ki` = 1.3558 Ki, exactly. The chapter's (4-217) writes
/// `(746/550) Ki = 1.356 Ki` ([`KB_PER_KI_FT_LB_CHAPTER`]), the two agreeing to the four
/// digits printed (746 W is the rounded horsepower, 745.7 W the exact one).
///
/// # Errors
/// [`crate::Error::NonFinite`] for a NaN or infinite `ki`.
pub fn kb_from_ki_ft_lb(ki: f64) -> Result<f64> {
    check_finite("Ki (ft-lb/A)", &[ki])?;
    Ok(ki * FT_LB)
}

/// Back-emf constant in V/rad/s of a motor whose torque constant is `ki` oz-in/A:
/// `Kb = OZ_IN · Ki`.
///
/// # Errors
/// [`crate::Error::NonFinite`] for a NaN or infinite `ki`.
pub fn kb_from_ki_oz_in(ki: f64) -> Result<f64> {
    check_finite("Ki (oz-in/A)", &[ki])?;
    Ok(ki * OZ_IN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        for x in [-3.0, 0.0, 1.0, 1234.5] {
            assert!((n_m_to_oz_in(oz_in_to_n_m(x)) - x).abs() <= 1e-12 * x.abs().max(1.0));
            assert!((n_m_to_ft_lb(ft_lb_to_n_m(x)) - x).abs() <= 1e-12 * x.abs().max(1.0));
            assert!((rad_s_to_rpm(rpm_to_rad_s(x)) - x).abs() <= 1e-12 * x.abs().max(1.0));
            assert!(
                (kelvin_to_rankine(rankine_to_kelvin(x)) - x).abs() <= 1e-12 * x.abs().max(1.0)
            );
            let r = gas_constant_si_to_english(gas_constant_english_to_si(x));
            assert!((r - x).abs() <= 1e-12 * x.abs().max(1.0));
        }
    }
}
