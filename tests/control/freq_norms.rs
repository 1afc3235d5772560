//! Peak gain, H∞ and H2 norms and the bandwidth against python-control 0.10.2 (slycot's
//! `ab13dd` and `ab13bd`, `bandwidth`), exact values (60-digit roots of the derivative of
//! `|G(jω)|²`, gen_freq.py), scipy's Lyapunov solver, MATLAB's norms of python-control's
//! sysnorm_test.py system, and closed forms.

use dynsys::freq::{bandwidth, h2_norm, hinf_norm, peak_gain};
use dynsys::prelude::*;

use crate::freq_data::{assert_close, f, fs, section, ss, tf};

/// The target for H∞ norms: the value is `σ_max` at the polished peak frequency,
/// good to rounding (`1e-15`); `1e-10` relative against every reference.
const HINF: f64 = 1e-10;

/// The peak frequency against the exact one: polished as the root of `dσ/dω` (an explicit
/// formula) to about `1e-13`; `1e-10` relative leaves margin for the flatter peaks.
const PEAK_FREQUENCY: f64 = 1e-10;

/// slycot's `ab13dd` returns the peak frequency less accurately than the norm (its own
/// tolerance is on the value; gen_freq.py finds its frequency up to `7.5e-9` from exact for the
/// two-peak case): `1e-7` relative.
const AB13DD_FREQUENCY: f64 = 1e-7;

/// H2 norms: trace(C P Cᵀ) from a backward-stable Lyapunov solve, against slycot and scipy's
/// solvers, `1e-12` relative (conditioning of these small, well-damped systems ~10).
const H2: f64 = 1e-12;

/// Bandwidths against the exact crossing (60 digits): Brent's method on `|G| − ℓ` to `4 ε`.
const BANDWIDTH_EXACT: f64 = 1e-13;

/// python-control's bandwidth bisects to an absolute `xtol = 2e-12`: within `2e-12 / ω_b` of
/// exact (up to `1e-12` relative here); `1e-9` is the target.
const BANDWIDTH_PC: f64 = 1e-9;

#[test]
fn peak_gains_match_slycot_and_the_exact_peaks() {
    for case in section("norms") {
        let name = case["name"].as_str().unwrap();
        let p = match case["kind"].as_str().unwrap() {
            "tf" => peak_gain(&tf(case)).unwrap(),
            _ => peak_gain(&ss(case)).unwrap(),
        };
        let pc = fs(&case["pc_linf"]);
        assert_close(p.value, pc[0], HINF, &format!("{name} vs ab13dd"));
        if let Some(ex) = case.get("exact_peak") {
            let ex = fs(ex);
            assert_close(p.value, ex[0], HINF, &format!("{name} vs exact"));
            assert_close(
                p.frequency,
                ex[1],
                PEAK_FREQUENCY,
                &format!("{name} frequency"),
            );
            assert_close(
                pc[1],
                ex[1],
                AB13DD_FREQUENCY,
                &format!("{name}: ab13dd frequency"),
            );
        }
        if let Some(sp) = case.get("scipy_peak") {
            let sp = fs(sp);
            assert_close(p.value, sp[0], HINF, &format!("{name} vs scipy"));
            assert_eq!(p.frequency, sp[1], "{name}: the peak is at ω = 0");
        }
    }
}

#[test]
fn matlabs_norms_of_python_controls_mimo_system() {
    // control/tests/sysnorm_test.py: "Comparison to norm computed in MATLAB"
    let case = section("norms")
        .iter()
        .find(|c| c["name"] == "mimo_sysnorm")
        .unwrap();
    let g = ss(case);
    assert_close(hinf_norm(&g).unwrap().value, 4.276759162964244, 1e-12, "H∞");
    assert_close(h2_norm(&g).unwrap(), 2.237461821810309, 1e-12, "H2");
}

#[test]
fn h2_norms_match_slycot_and_scipy() {
    for case in section("norms") {
        let name = case["name"].as_str().unwrap();
        let h = match case["kind"].as_str().unwrap() {
            "tf" => h2_norm(&tf(case)).unwrap(),
            _ => h2_norm(&ss(case)).unwrap(),
        };
        assert_close(h, f(&case["pc_h2"]), H2, &format!("{name} vs slycot"));
        if let Some(s) = case.get("scipy_h2") {
            assert_close(h, f(s), H2, &format!("{name} vs scipy"));
        }
    }
    // closed form: ‖1/(s^2 + 2ζs + 1)‖₂² = 1/(4ζ)
    let zeta: f64 = 0.05;
    let g = TransferFunction::new(&[1.0], &[1.0, 2.0 * zeta, 1.0]).unwrap();
    assert_close(
        h2_norm(&g).unwrap(),
        (1.0 / (4.0 * zeta)).sqrt(),
        1e-13,
        "closed form",
    );
}

#[test]
fn infinite_norms() {
    // python-control's sysnorm_test.py cases: 1/(1 - s) has L∞ = 1 (at ω = 0), H2 = ∞;
    // 1/(s^2 + 1) has poles on the axis: both infinite
    let g = TransferFunction::new(&[1.0], &[-1.0, 1.0]).unwrap();
    let p = peak_gain(&g).unwrap();
    assert_close(p.value, 1.0, 1e-15, "L∞ of an unstable lag");
    assert_eq!(hinf_norm(&g).unwrap().value, f64::INFINITY);
    assert_eq!(h2_norm(&g).unwrap(), f64::INFINITY);
    let g = TransferFunction::new(&[1.0], &[1.0, 0.0, 1.0]).unwrap();
    let p = peak_gain(&g).unwrap();
    assert_eq!((p.value, p.frequency), (f64::INFINITY, 1.0));
    assert_eq!(h2_norm(&g).unwrap(), f64::INFINITY);
    // a direct feedthrough: H2 infinite, the peak at ω → ∞ for a high-pass
    let g = TransferFunction::new(&[2.0, 1.0], &[1.0, 1.0]).unwrap();
    assert_eq!(h2_norm(&g).unwrap(), f64::INFINITY);
    let p = peak_gain(&g).unwrap();
    assert_eq!((p.value, p.frequency), (2.0, f64::INFINITY));
    // a static gain
    let p = peak_gain(&StateSpace::from_gain(DMatrix::from_element(1, 2, 3.0)).unwrap()).unwrap();
    assert_close(p.value, 18f64.sqrt(), 1e-15, "static");
}

#[test]
fn delayed_peak_is_the_delay_free_peak_for_a_series_delay() {
    // |G e^{-jωT}| = |G(jω)|: the same peak, found by sampling and Brent's search
    let case = section("norms")
        .iter()
        .find(|c| c["name"] == "resonance_0.05")
        .unwrap();
    let g = tf(case);
    let d = DelayedSystem::from_transfer_function(&g, 0.3, 0.0).unwrap();
    let (a, b) = (peak_gain(&d).unwrap(), peak_gain(&g).unwrap());
    assert_close(a.value, b.value, 1e-14, "value");
    assert_close(
        a.frequency,
        b.frequency,
        1e-7,
        "frequency (Brent's search, √ε)",
    );
    assert_close(hinf_norm(&d).unwrap().value, b.value, 1e-14, "stable core");
}

#[test]
fn bandwidths_match_python_control_and_the_exact_crossing() {
    for case in section("bandwidth") {
        let name = case["name"].as_str().unwrap();
        let g = tf(case);
        let b = bandwidth(&g).unwrap();
        assert_close(
            b,
            f(&case["exact"]),
            BANDWIDTH_EXACT,
            &format!("{name} vs exact"),
        );
        assert_close(
            b,
            f(&case["pc"]),
            BANDWIDTH_PC,
            &format!("{name} vs python-control"),
        );
        // the same as a state-space model and behind a delay (|e^{-jωT}| = 1)
        let s = bandwidth(&g.to_state_space().unwrap()).unwrap();
        assert_close(s, b, 1e-12, &format!("{name} state space"));
        let d = DelayedSystem::from_transfer_function(&g, 0.01, 0.0).unwrap();
        assert_close(bandwidth(&d).unwrap(), b, 1e-12, &format!("{name} delayed"));
    }
}
