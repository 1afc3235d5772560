//! Nyquist data (`dynsys::freq::nyquist`): encirclement counts against python-control 0.10.2's
//! `nyquist_response(...).count` (its test systems from control/tests/nyquist_test.py) and,
//! independently, against the closed-loop poles (`Z = N + P`); delayed loops against a dense
//! argument-principle count in gen_freq.py.

use dynsys::freq::nyquist;
use dynsys::prelude::*;

use crate::freq_data::{f, section, tf};

#[test]
fn counts_match_the_closed_loop_poles_and_python_control() {
    for case in section("nyquist") {
        let name = case["name"].as_str().unwrap();
        let g = tf(case);
        let n = nyquist(&g).unwrap_or_else(|e| panic!("{name}: {e}"));
        let p = case["P"].as_u64().unwrap() as usize;
        let z = case["Z"].as_u64().unwrap() as usize;
        assert_eq!(n.open_loop_unstable, p, "{name}");
        assert_eq!(n.closed_loop_unstable, z, "{name}: N = {}", n.encirclements);
        assert_eq!(n.encirclements, z as i64 - p as i64, "{name}");
        // python-control agrees except where its contour misses the poles on the axis
        // ("axis_poles", (s + 1)(s^2 + 4): it counts 0 and warns, Z = 2)
        let pc = case["pc_count"].as_i64().unwrap();
        if name != "axis_poles" {
            assert_eq!(n.encirclements, pc, "{name}");
        } else {
            assert_ne!(
                pc + p as i64,
                z as i64,
                "python-control's count is fixed now?"
            );
        }
        // the curve starts at s = 0 (or on the origin's indentation) and is L(s) there
        for (s, v) in n.contour.iter().zip(&n.response).step_by(37) {
            assert!((g.eval(*s) - v).norm() <= 1e-12 * v.norm().max(1.0));
        }
    }
}

#[test]
fn indentations_go_around_poles_on_the_axis() {
    // FBS Fig. 10.10: 3 (s + 6)^2 / (s (s + 1)^2): one quarter circle at the origin
    let g = TransferFunction::new(&[3.0, 36.0, 108.0], &[1.0, 2.0, 1.0, 0.0]).unwrap();
    let n = nyquist(&g).unwrap();
    assert_eq!(n.indented, vec![Complex64::new(0.0, 0.0)]);
    let first = n.contour[0];
    assert!(
        first.im == 0.0 && first.re > 0.0 && first.re < 1e-3,
        "{first}"
    );
    assert!(n.contour.iter().all(|s| s.re >= 0.0));
    // (s + 1)(s^2 + 4): a half circle to the right of 2j, the pole not counted in P
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0, 4.0, 4.0]).unwrap();
    let n = nyquist(&g).unwrap();
    assert_eq!(n.indented, vec![Complex64::new(0.0, 2.0)]);
    assert_eq!(n.open_loop_unstable, 0);
    let near: Vec<&Complex64> = n
        .contour
        .iter()
        .filter(|s| (*s - Complex64::new(0.0, 2.0)).norm() < 1e-2)
        .collect();
    assert!(
        near.iter()
            .all(|s| s.re >= 0.0 && (*s - Complex64::new(0.0, 2.0)).norm() > 0.0)
    );
    assert!(near.iter().any(|s| s.re > 1e-5));
    // the mirror image is the conjugate, in reverse
    let (s, v) = n.mirror();
    assert_eq!(s.len(), n.contour.len());
    assert_eq!(s[0], n.contour.last().unwrap().conj());
    assert_eq!(v[0], n.response.last().unwrap().conj());
}

#[test]
fn unstable_open_loop_stabilised() {
    // 2 (s + 1) / (s (s - 1)): P = 1, one counter-clockwise encirclement, Z = 0
    let g = TransferFunction::new(&[2.0, 2.0], &[1.0, -1.0, 0.0]).unwrap();
    let n = nyquist(&g).unwrap();
    assert_eq!((n.open_loop_unstable, n.encirclements), (1, -1));
    assert!(n.closed_loop_stable());
    // a quarter of that gain is unstable: s^2 - 0.5 s + 0.5 (at half the gain the closed-loop
    // poles sit on the axis at ±j, the curve through -1): N = 1, Z = 2
    let n = nyquist(&TransferFunction::new(&[0.5, 0.5], &[1.0, -1.0, 0.0]).unwrap()).unwrap();
    assert_eq!((n.encirclements, n.closed_loop_unstable), (1, 2));
}

#[test]
fn delayed_loops_are_counted_with_the_exact_delay() {
    for case in section("delayed_margins") {
        let name = case["name"].as_str().unwrap();
        let d = DelayedSystem::from_transfer_function(&tf(case), f(&case["delay"]), 0.0).unwrap();
        let n = nyquist(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
        let z = case["closed_loop_unstable"].as_u64().unwrap() as usize;
        assert_eq!(n.closed_loop_unstable, z, "{name}: N = {}", n.encirclements);
    }
    // an integrator behind a delay, k e^{-sT}/s: stable exactly for k T < π/2
    for (k, stable) in [(1.5, true), (1.6, false)] {
        let g = TransferFunction::new(&[k], &[1.0, 0.0]).unwrap();
        let d = DelayedSystem::from_transfer_function(&g, 1.0, 0.0).unwrap();
        let n = nyquist(&d).unwrap();
        assert_eq!(
            n.closed_loop_stable(),
            stable,
            "k = {k}: {}",
            n.encirclements
        );
        assert_eq!(n.indented.len(), 1);
    }
}

#[test]
fn delays_in_a_loop_of_their_own_are_refused() {
    // an open loop that is itself a delayed feedback loop: its unstable poles are the roots
    // of a quasi-polynomial, which the count would need
    let g = TransferFunction::new(&[2.0], &[1.0, 1.0]).unwrap();
    let inner = DelayedSystem::delayed_feedback(&g.to_state_space().unwrap(), 0.5).unwrap();
    assert!(matches!(
        nyquist(&inner),
        Err(dynsys::Error::Invalid { .. })
    ));
    // margins say they cannot decide stability, but still find the crossovers
    let m = dynsys::freq::stability_margins(&inner).unwrap();
    assert_eq!(m.stable, None);
}
