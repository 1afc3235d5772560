//! Bode data (`dynsys::freq::bode`) against python-control 0.10.2's frequency responses
//! (tests/data/freq_reference.json), the continuous phase against closed forms, and the
//! automatic grid against python-control's rule near a lightly damped pair.

use std::f64::consts::PI;

use dynsys::freq::{BodeMatrix, bode, frequency_grid, peak_gain};
use dynsys::prelude::*;

use crate::freq_data::{cplx, fs, section, ss, tf};

/// Frequency responses against python-control's (np.polyval for transfer functions, a linear
/// solve for state space): both evaluate the same formula to rounding, `1e-12` relative is the
/// issue's target (about 10⁴ ulp for these well-conditioned evaluations).
const RESPONSE: f64 = 1e-12;

fn bode_of(case: &serde_json::Value) -> BodeMatrix {
    let w = fs(&case["w"]);
    match case["kind"].as_str().unwrap() {
        "tf" => bode(&tf(case), &w).unwrap(),
        _ => bode(&ss(case), &w).unwrap(),
    }
}

#[test]
fn responses_match_python_control() {
    for case in section("bode") {
        let name = case["name"].as_str().unwrap();
        let b = bode_of(case);
        let resp = case["response"].as_array().unwrap();
        assert_eq!(b.n_outputs(), resp.len(), "{name}");
        for (o, row) in resp.iter().enumerate() {
            let row = row.as_array().unwrap();
            assert_eq!(b.n_inputs(), row.len(), "{name}");
            for (i, values) in row.iter().enumerate() {
                let ch = b.channel(o, i).unwrap();
                for (k, v) in values.as_array().unwrap().iter().enumerate() {
                    let want = cplx(v);
                    let got = ch.response[k];
                    if !want.norm().is_finite() {
                        assert!(!got.norm().is_finite(), "{name} ({o},{i}) w[{k}]");
                        continue;
                    }
                    assert!(
                        (got - want).norm() <= RESPONSE * want.norm(),
                        "{name} ({o},{i}) w = {}: {got} vs {want}",
                        ch.w[k]
                    );
                    // magnitude and phase say the same as the complex value
                    let db = 20.0 * want.norm().log10();
                    assert!((ch.magnitude_db[k] - db).abs() <= 1e-11 * db.abs().max(1.0));
                    let turns = (ch.phase_deg[k].to_radians() - want.arg()) / (2.0 * PI);
                    assert!(
                        (turns - turns.round()).abs() < 1e-12,
                        "{name} phase mod 360"
                    );
                }
            }
        }
    }
}

#[test]
fn phase_is_continuous_from_low_frequency() {
    // the fin servo's forward path (4-306): an integrator and two lags, -90 -> -270 degrees,
    // from the closed form -90 - atan(w / p1) - atan(w / p2), p1, p2 the lags' poles
    let fin = dynsys::models::fin_servo::FinServo::default();
    let g = fin.forward_path_closed_form(1.0).unwrap();
    let poles: Vec<f64> = g
        .poles()
        .unwrap()
        .iter()
        .filter(|p| p.norm() > 0.0)
        .map(|p| -p.re)
        .collect();
    let w = [1e-3, 1.0, 361.2, 1e4, 1e7];
    let b = g.bode(&w).unwrap();
    for (k, &wk) in w.iter().enumerate() {
        let want = -90.0
            - poles
                .iter()
                .map(|p| (wk / p).atan().to_degrees())
                .sum::<f64>();
        assert!(
            (b.phase_deg[k] - want).abs() < 1e-10,
            "{} vs {want}",
            b.phase_deg[k]
        );
    }
    // 1/s^3 starts at -270 (python-control's np.unwrap of principal values starts at +90)
    let g = TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0, 0.0]).unwrap();
    assert!((g.bode(&[1.0]).unwrap().phase_deg[0] + 270.0).abs() < 1e-12);
    // a negative gain starts at +180
    let g = TransferFunction::new(&[2.0, 1.0, -3.0], &[1.0, 4.0, 5.0]).unwrap();
    assert!((g.bode(&[0.0]).unwrap().phase_deg[0] - 180.0).abs() < 1e-12);
    // a single grid point far above a non-minimum-phase zero and two lags: (1 - s) / ((s+1)(s+2))
    let g = TransferFunction::new(&[-1.0, 1.0], &[1.0, 3.0, 2.0]).unwrap();
    let wk: f64 = 1e3;
    let want = -(wk.atan() + wk.atan() + (wk / 2.0).atan()).to_degrees();
    assert!((g.bode(&[wk]).unwrap().phase_deg[0] - want).abs() < 1e-10);
}

#[test]
fn poles_on_the_axis_turn_the_phase_by_half_a_turn() {
    // (s + 1)(s^2 + 4): from the left half-plane, the pair at ±2j turns -180 at ω = 2
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0, 4.0, 4.0]).unwrap();
    let b = g.bode(&[1.9, 2.1]).unwrap();
    let want = |w: f64, pair: f64| -(w.atan().to_degrees()) + pair;
    assert!((b.phase_deg[0] - want(1.9, 0.0)).abs() < 1e-10);
    assert!((b.phase_deg[1] - want(2.1, -180.0)).abs() < 1e-10);
}

#[test]
fn delay_phase_falls_without_bound() {
    // G e^{-sT} with the exact delay: the phase is -atan(w) - w T at every w, however coarse
    // the grid (continuation between the points)
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
    let t = 0.02;
    let d = DelayedSystem::new(g.to_state_space().unwrap(), 0.0, t).unwrap();
    let w = [0.0, 1.0, 50.0, 2e3, 1e5];
    let b = d.bode(&w).unwrap();
    let ch = b.channel(0, 0).unwrap();
    for (k, &wk) in w.iter().enumerate() {
        let want = -(wk.atan() + wk * t).to_degrees();
        assert!(
            (ch.phase_deg[k] - want).abs() < 1e-9 * want.abs().max(1.0),
            "w = {wk}: {} vs {want}",
            ch.phase_deg[k]
        );
        assert!((ch.magnitude_db[k] + 10.0 * (1.0 + wk * wk).log10()).abs() < 1e-10);
    }
}

#[test]
fn mimo_channels_and_responses() {
    let case = section("bode")
        .iter()
        .find(|c| c["name"] == "dc_motor_4_208")
        .unwrap();
    let sys = ss(case);
    let w = fs(&case["w"]);
    let b = sys.bode(&w).unwrap();
    assert_eq!((b.n_outputs(), b.n_inputs()), (2, 2));
    assert!(b.channel(2, 0).is_err() && b.channel(0, 2).is_err());
    // speed from voltage: the motor's type-0 response starts at 0 degrees; angle: at -90
    assert!(b.channel(0, 0).unwrap().phase_deg[0].abs() < 1.0);
    assert!((b.channel(1, 0).unwrap().phase_deg[0] + 90.0).abs() < 1.0);
    // the load torque acts with the opposite sign: +180 at low frequency
    assert!((b.channel(0, 1).unwrap().phase_deg[0] - 180.0).abs() < 1.0);
    let r = b.responses();
    for (k, m) in r.iter().enumerate() {
        let want = sys.eval(Complex64::new(0.0, w[k]));
        assert!((m - &want).norm() <= 1e-14 * want.norm());
    }
}

#[test]
fn automatic_grid_resolves_a_lightly_damped_pair() {
    // python-control's rule: the decades around the features, 1000 points; for a pair with
    // zeta = 1e-4 at 1 rad/s its points miss the peak 1/(2 zeta) = 5000 by a factor of tens
    let zeta = 1e-4;
    let g = TransferFunction::new(&[1.0], &[1.0, 2.0 * zeta, 1.0]).unwrap();
    let peak = peak_gain(&g).unwrap().value;
    let best = |w: &[f64]| {
        w.iter()
            .map(|&w| g.eval(Complex64::new(0.0, w)).norm())
            .fold(0.0, f64::max)
    };
    let python_control = dynsys::analysis::logspace(-1.0, 1.0, 1000).unwrap();
    assert!(best(&python_control) < peak / 5.0);
    let ours = frequency_grid(&g).unwrap();
    assert_eq!((ours[0], *ours.last().unwrap()), (0.1, 10.0));
    assert!(
        (best(&ours) / peak - 1.0).abs() < 1e-3,
        "{} vs {peak}",
        best(&ours)
    );
    // and the phase turns by at most 15 degrees between two of its points
    let b = g.bode(&ours).unwrap();
    let worst = b
        .phase_deg
        .windows(2)
        .map(|p| (p[1] - p[0]).abs())
        .fold(0.0, f64::max);
    assert!(worst < 15.0, "{worst}");
}

#[test]
fn automatic_grid_of_the_chapters_models() {
    // every pole and zero of the dc motor's channels inside (python-control's rule rounds the
    // decades, so the margin is between half a decade and one and a half)
    let case = section("bode")
        .iter()
        .find(|c| c["name"] == "dc_motor_4_208")
        .unwrap();
    let sys = ss(case);
    let w = frequency_grid(&sys).unwrap();
    assert!(w.windows(2).all(|p| p[1] > p[0]));
    for p in sys.poles().unwrap().iter().filter(|p| p.norm() > 0.0) {
        assert!(w[0] <= p.norm() / 10f64.sqrt() && *w.last().unwrap() >= p.norm() * 10f64.sqrt());
    }
    // a delay adds its corner 1/T
    let lag = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
    let d = DelayedSystem::from_transfer_function(&lag, 1e-3, 0.0).unwrap();
    assert!(*frequency_grid(&d).unwrap().last().unwrap() >= 1e4);
}
