//! Sensitivity functions and the gang of four (`dynsys::freq::gang_of_four`) against
//! python-control 0.10.2's `feedback` (S = feedback(1, PC), T = feedback(PC, 1),
//! PS = feedback(P, C), CS = feedback(C, P)), SISO and MIMO, and with a delay against the
//! closed form `1 / (1 + L(jω))`.

use dynsys::freq::{
    complementary_sensitivity, gang_of_four, peak_gain, sensitivity, stability_margins,
};
use dynsys::prelude::*;

use crate::freq_data::{assert_close, cplx, fs, matrix, section};

/// Closed-loop frequency responses against python-control's: the same interconnection
/// evaluated to rounding (`1e-15`) on either side; `1e-12` relative is the target.
const RESPONSE: f64 = 1e-12;

#[test]
fn siso_gang_of_four_matches_python_control() {
    for case in section("sensitivity").iter().filter(|c| c["kind"] == "tf") {
        let name = case["name"].as_str().unwrap();
        let p = TransferFunction::new(&fs(&case["P"][0]), &fs(&case["P"][1])).unwrap();
        let c = TransferFunction::new(&fs(&case["C"][0]), &fs(&case["C"][1])).unwrap();
        let four = gang_of_four(&p, &c).unwrap();
        let w = fs(&case["w"]);
        for (key, g) in [
            ("S", &four.s),
            ("T", &four.t),
            ("PS", &four.ps),
            ("CS", &four.cs),
        ] {
            for (k, v) in case[key].as_array().unwrap().iter().enumerate() {
                let want = cplx(v);
                let got = g.eval(Complex64::new(0.0, w[k]));
                assert!(
                    (got - want).norm() <= RESPONSE * want.norm().max(1e-300),
                    "{name} {key}"
                );
            }
        }
        // S + T = 1 (same denominator, numerators add up)
        for &wk in &w {
            let s = Complex64::new(0.0, wk);
            assert!((four.s.eval(s) + four.t.eval(s) - 1.0).norm() < 1e-12);
        }
        // Ms = 1 / (stability margin): the sensitivity peak is the distance to -1 reversed
        let ms = peak_gain(&four.s).unwrap().value;
        let sm = stability_margins(&p.series(&c).unwrap())
            .unwrap()
            .stability_margin;
        assert_close(ms, 1.0 / sm, 1e-10, &format!("{name}: Ms"));
    }
}

#[test]
fn mimo_gang_of_four_matches_python_control() {
    let case = section("sensitivity")
        .iter()
        .find(|c| c["kind"] == "ss")
        .unwrap();
    let p = StateSpace::new(
        matrix(&case["A"]),
        matrix(&case["B"]),
        matrix(&case["C"]),
        DMatrix::zeros(2, 2),
    )
    .unwrap();
    let c = StateSpace::from_gain(matrix(&case["K"])).unwrap();
    let four = gang_of_four(&p, &c).unwrap();
    let w = fs(&case["w"]);
    for (key, g) in [
        ("S", &four.s),
        ("T", &four.t),
        ("PS", &four.ps),
        ("CS", &four.cs),
    ] {
        for (k, v) in case[key].as_array().unwrap().iter().enumerate() {
            let want: Vec<Complex64> = v[0].as_array().unwrap().iter().map(cplx).collect();
            let got = g.eval(Complex64::new(0.0, w[k]));
            // row-major, as numpy's ravel
            let got: Vec<Complex64> = (0..2)
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|ij| got[ij])
                .collect();
            let scale = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for (a, b) in got.iter().zip(&want) {
                assert!(
                    (a - b).norm() <= RESPONSE * scale,
                    "{key} at w = {}: {a} vs {b}",
                    w[k]
                );
            }
        }
    }
    // a controller of the wrong size is named
    let bad = StateSpace::from_gain(DMatrix::zeros(1, 2)).unwrap();
    assert!(matches!(
        sensitivity(&p, &bad),
        Err(dynsys::Error::DimensionMismatch { .. })
    ));
}

#[test]
fn a_plants_delay_stays_exact() {
    // PI around the motor with 20 ms of delay: S(jω) = 1 / (1 + C P e^{-jωT}) exactly
    let motor = TransferFunction::new(&[2.0], &[0.5, 1.0]).unwrap();
    let pi = TransferFunction::new(&[0.8, 2.0], &[1.0, 0.0]).unwrap();
    let t = 0.02;
    let plant = DelayedSystem::from_transfer_function(&motor, t, 0.0).unwrap();
    let ctrl = DelayedSystem::from(pi.to_state_space().unwrap());
    let s = sensitivity(&plant, &ctrl).unwrap();
    let tt = complementary_sensitivity(&plant, &ctrl).unwrap();
    for w in [0.1, 1.0, 10.0, 78.0, 300.0] {
        let jw = Complex64::new(0.0, w);
        let l = pi.eval(jw) * motor.eval(jw) * (-jw * t).exp();
        let want = 1.0 / (1.0 + l);
        assert!((s.eval(jw)[(0, 0)] - want).norm() <= 1e-13 * want.norm());
        assert!((tt.eval(jw)[(0, 0)] - l * want).norm() <= 1e-13 * (l * want).norm());
    }
    // and its peak is 1 / the stability margin of the delayed loop
    let l = DelayedSystem::from_transfer_function(&pi.series(&motor).unwrap(), t, 0.0).unwrap();
    let sm = stability_margins(&l).unwrap().stability_margin;
    assert_close(
        peak_gain(&s).unwrap().value,
        1.0 / sm,
        1e-12,
        "Ms with a delay",
    );
}
