//! Property tests over random parameters: each linear model's state equations give the
//! chapter's closed-form transfer functions, whatever the (valid) parameters.
//! The state equations are compared through their frequency response `C (sI - A)^-1 B + D`
//! evaluated directly (`StateSpace::eval`), not through the ss -> tf conversion, so the check
//! is of the model and not of the conversion. Tolerance: relative 1e-6 at a few points. Both
//! evaluations lose digits as the point nears a pole or as the poles spread (the complex solve
//! by about log10 cond(sI - A), the expanded closed form by cancellation between its terms):
//! drawn cases reached 5e-9 (poles at -6478 and -0.11) and 1.8e-7 (s = 290 + 2900i, a pole
//! at -2901). A wrong or missing term of the size of the others shows at 1e-3 or above.

use dynsys::models::analogies::SeriesRlc;
use dynsys::models::dc_motor::{DcMotor, DcMotorParams, EA, THETA};
use dynsys::models::fin_servo::{FinServo, FinServoParams};
use dynsys::models::mass_spring::{MassSpring, MassSpringParams};
use dynsys::models::quarter_car::{
    ActiveQuarterCar, ActiveQuarterCarParams, BASE_ACCELERATION, DRIVE, QuarterCar,
    QuarterCarParams, Z,
};
use dynsys::models::tanks::{PneumaticTank, PneumaticTankParams};
use dynsys::prelude::*;
use proptest::prelude::*;

/// Does output `out` / input `inp` of `ss` have the frequency response of `h`?
fn close(ss: &StateSpace, out: usize, inp: usize, h: &TransferFunction) -> bool {
    [0.37, 3.1, 29.0, 310.0, 2900.0].iter().all(|&w| {
        let s = Complex64::new(0.1 * w, w);
        let (a, b) = (ss.eval(s)[(out, inp)], h.eval(s));
        (a - b).norm() <= 1e-6 * b.norm()
    })
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

/// Motors from a few-watt to a few-hundred-watt size (the span of real ones: electrical
/// time constants 1e-5 ... 0.1 s).
fn motor() -> impl Strategy<Value = DcMotorParams> {
    (
        log_uniform(0.2, 20.0),
        log_uniform(1e-4, 1e-1),
        log_uniform(5e-3, 1.0),
        log_uniform(5e-3, 1.0),
        log_uniform(1e-6, 1e-2),
        log_uniform(1e-6, 1e-2),
    )
        .prop_map(|(ra, la, ki, kb, jm, bm)| DcMotorParams {
            ra,
            la,
            ki,
            kb,
            jm,
            bm,
        })
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(crate::common::proptest_config::MEDIUM))]

    #[test]
    fn dc_motor_ss_matches_4_209(m in motor()) {
        let motor = DcMotor::new(m).unwrap();
        let ss = motor.state_space();
        prop_assert!(close(&ss, THETA, EA, &motor.theta_over_ea()));
        let red = motor.reduced_state_space();
        prop_assert!(close(&red, THETA, EA, &motor.reduced_theta_over_ea()));
        let w = motor.speed_over_ea().dc_gain();
        prop_assert!((w - m.ki / (m.ra * m.bm + m.ki * m.kb)).abs() <= 1e-12 * w);
        // with Ki = Kb the converted power balances for any operating point
        let m2 = DcMotor::new(m.with_kb_equal_ki()).unwrap();
        let (pe, pm) = (m2.electrical_power(1.7, 33.0), m2.mechanical_power(1.7, 33.0));
        prop_assert!((pe - pm).abs() <= 1e-12 * pe.abs());
    }

    #[test]
    fn fin_servo_parts_match_4_306(
        k in log_uniform(0.01, 1000.0),
        kt in 0.0..0.05f64,
        n in log_uniform(0.01, 1.0),
        la in log_uniform(1e-4, 1e-2),
    ) {
        let p = FinServoParams { kt, n, la, ..FinServoParams::default() };
        let f = FinServo::new(p).unwrap();
        let want = f.forward_path_closed_form(k).unwrap();
        prop_assert!(close(&f.forward_path(k).unwrap(), 0, 0, &want));
        prop_assert!(close(&f.forward_path_physical(k).unwrap(), 0, 0, &want));
        // zeta * sqrt(K) is independent of K when Kt = 0 (4-S-4)
        let f0 = FinServo::new(FinServoParams { kt: 0.0, ..p }).unwrap();
        let (_, z1) = f0.reduced_wn_zeta(1.0).unwrap();
        let (_, zk) = f0.reduced_wn_zeta(k).unwrap();
        prop_assert!((zk * k.sqrt() - z1).abs() <= 1e-9 * z1);
    }

    #[test]
    fn quarter_car_matches_4_324_and_4_329(
        m in log_uniform(1.0, 500.0),
        kk in log_uniform(1.0, 1e5),
        c in log_uniform(0.1, 1e4),
        r in log_uniform(5e-3, 0.1),
        motor in motor(),
    ) {
        let params = QuarterCarParams { m, k: kk, c };
        let car = QuarterCar::new(params).unwrap();
        let rel = car.relative_state_space();
        prop_assert!(close(&rel, 0, 0, &car.relative_over_acceleration()));
        let act = ActiveQuarterCar::new(ActiveQuarterCarParams { car: params, motor, r }).unwrap();
        let ss = act.voltage_state_space();
        prop_assert!(close(&ss, Z, DRIVE, &act.z_over_voltage()));
        prop_assert!(close(&ss, Z, BASE_ACCELERATION, &act.z_over_acceleration()));
        let ts = act.torque_state_space();
        prop_assert!(close(&ts, 0, DRIVE, &act.z_over_torque()));
    }

    #[test]
    fn analogous_circuit_has_the_same_transfer_functions(
        m in log_uniform(1e-3, 1e3),
        b in 0.0..100.0f64,
        k in log_uniform(1e-2, 1e5),
    ) {
        let mech = MassSpring::new(MassSpringParams { m, b, k }).unwrap();
        let rlc = SeriesRlc::from_mechanical(&mech).unwrap();
        let (ms, es) = (mech.force_on_mass_state_space(), rlc.state_space());
        // displacement / force = charge / voltage = 1 / (M s^2 + B s + K) (4-289)
        let y = mech.force_on_mass_y_over_f();
        prop_assert!(close(&ms, 1, 0, &y));
        prop_assert!(close(&es, 1, 0, &y));
        // velocity / force = current / voltage = s / (M s^2 + B s + K)
        let v = TransferFunction::new(&[1.0, 0.0], &[m, b, k]).unwrap();
        prop_assert!(close(&ms, 0, 0, &v));
        prop_assert!(close(&es, 0, 0, &v));
    }

    #[test]
    fn pneumatic_tau_scales_as_r_v_over_t(
        r in log_uniform(1.0, 1e4),
        v in log_uniform(1e-3, 10.0),
        t in 200.0..400.0f64,
    ) {
        let base = PneumaticTankParams { resistance: r, volume: v, temperature: t, ..PneumaticTankParams::default() };
        let tau = PneumaticTank::new(base).unwrap().time_constant();
        let doubled = PneumaticTankParams { resistance: 2.0 * r, volume: 3.0 * v, temperature: 1.5 * t, ..base };
        prop_assert!((PneumaticTank::new(doubled).unwrap().time_constant() - 4.0 * tau).abs() <= 1e-12 * tau);
    }
}
