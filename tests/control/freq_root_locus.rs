//! Root loci (`dynsys::freq::root_locus`): the chapter's fin servo (K = 7.248 where the
//! reduced loop is critically damped, (4-S-4), (4-S-5)), breakaway points and critical gains
//! against exact values (60-digit roots, gen_freq.py), closed-loop poles against
//! python-control 0.10.2's `root_locus_map`, continuity of the branches, Evans' asymptotes.

use dynsys::freq::{closed_loop_poles, gain_for_pole, root_locus};
use dynsys::models::fin_servo::FinServo;
use dynsys::prelude::*;

use crate::freq_data::{assert_close, cplx, f, fs, section, tf};

/// Breakaway points and their gains against the exact ones: simple roots of `N D' − N' D`,
/// found by the companion matrix and polished by Newton steps to about `1e-15`; `1e-9` is the
/// issue's target.
const BREAKAWAY: f64 = 1e-9;

/// Closed-loop poles against python-control's (np.roots of the same `D + K N`): both backward
/// stable, well-separated roots agree to `1e-12` relative to the largest root; at a breakaway
/// gain a double root agrees only to `√ε`, so the gains near one get `1e-6`.
const POLES: f64 = 1e-10;

#[test]
fn fin_servo_is_critically_damped_at_k_7248() {
    // (4-S-5): s^2 + 361.2 s + 4500 K = 0 has a double root at s = -180.6 for
    // K = 361.2^2 / (4 * 4500) = 2.692^2 (4-S-4): the branches meet there and leave the axis
    let fin = FinServo::default();
    let l = fin.reduced_forward_path(1.0).unwrap();
    let rl = root_locus(&l).unwrap();
    assert_eq!(rl.breakaway.len(), 1);
    let b = rl.breakaway[0];
    assert_close(b.s.re, -361.2 / 2.0, 1e-12, "breakaway point");
    assert_eq!(b.s.im, 0.0);
    assert_close(
        b.gain,
        fin.critical_gain().unwrap(),
        1e-12,
        "the model's critical gain",
    );
    assert_close(b.gain, 7.24808, 1e-6, "361.2^2 / 18000");
    let (_, zeta) = fin.reduced_wn_zeta(b.gain).unwrap();
    assert_close(zeta, 1.0, 1e-12, "critical damping");
    // the reduced loop is stable for every K: no crossing of the axis
    assert!(rl.crossings.is_empty());
    assert_eq!(rl.stable_gains, vec![(0.0, f64::INFINITY)]);
    // the breakaway gain is on the adaptive grid, where the two branches meet
    let k = rl.gains.iter().position(|g| *g == b.gain).unwrap();
    assert!((rl.roots[k][0] - rl.roots[k][1]).norm() < 1e-5 * 180.6);
}

#[test]
fn fin_servo_third_order_crosses_the_axis_at_the_routh_gain() {
    // with La (4-306) the locus has three branches: it breaks away near the reduced one's
    // point and crosses the imaginary axis at K = a2 a1 / (a3 c) (Routh), ω = √(a1/a3)
    let fin = FinServo::default();
    let l = fin.forward_path_closed_form(1.0).unwrap();
    let rl = root_locus(&l).unwrap();
    let d = l.den().coeffs().to_vec();
    let c = l.num().coeffs()[0];
    assert_eq!(rl.crossings.len(), 1);
    assert_close(
        rl.crossings[0].gain,
        d[1] * d[2] / (d[0] * c),
        1e-12,
        "Routh gain",
    );
    assert_close(
        rl.crossings[0].w,
        (d[2] / d[0]).sqrt(),
        1e-12,
        "Routh frequency",
    );
    assert_eq!(rl.stable_gains, vec![(0.0, rl.crossings[0].gain)]);
    assert_eq!(rl.asymptotes.angles_deg, vec![60.0, 180.0, 300.0]);
    assert_close(
        rl.asymptotes.centroid,
        -d[1] / d[0] / 3.0,
        1e-12,
        "centroid",
    );
    // the breakaway gain moves from 7.248 (La neglected) to 7.507
    assert_eq!(rl.breakaway.len(), 1);
    assert!((rl.breakaway[0].gain - 7.5069).abs() < 1e-3);
}

#[test]
fn breakaway_points_and_crossings_match_the_exact_ones() {
    for case in section("root_locus") {
        let name = case["name"].as_str().unwrap();
        let rl = root_locus(&tf(case)).unwrap();
        let ex = case["breakaway"].as_array().unwrap();
        assert_eq!(rl.breakaway.len(), ex.len(), "{name}: {:?}", rl.breakaway);
        for (b, e) in rl.breakaway.iter().zip(ex) {
            let e = fs(e);
            assert_close(b.s.re, e[0], BREAKAWAY, &format!("{name} breakaway point"));
            assert!((b.s.im - e[1]).abs() <= BREAKAWAY * e[0].abs());
            assert_close(b.gain, e[2], BREAKAWAY, &format!("{name} breakaway gain"));
        }
        let ex = case["crossings"].as_array().unwrap();
        assert_eq!(rl.crossings.len(), ex.len(), "{name}: {:?}", rl.crossings);
        for (c, e) in rl.crossings.iter().zip(ex) {
            assert_close(
                c.gain,
                f(&e[0]),
                BREAKAWAY,
                &format!("{name} critical gain"),
            );
            assert_close(c.w, f(&e[1]), BREAKAWAY, &format!("{name} crossing"));
        }
    }
}

#[test]
fn closed_loop_poles_match_python_control() {
    for case in section("root_locus") {
        let name = case["name"].as_str().unwrap();
        let gains = fs(&case["gains"]);
        let ours = closed_loop_poles(&tf(case), &gains).unwrap();
        let breakaway: Vec<f64> = case["breakaway"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| f(&b[2]))
            .collect();
        for (k, (row, want)) in ours
            .iter()
            .zip(case["pc_poles"].as_array().unwrap())
            .enumerate()
        {
            let want: Vec<Complex64> = want.as_array().unwrap().iter().map(cplx).collect();
            let scale = want.iter().map(|z| z.norm()).fold(1.0, f64::max);
            let near = breakaway.iter().any(|b| (gains[k] - b).abs() < 0.1 * b);
            let tol = if near { 1e-6 } else { POLES };
            assert_eq!(row.len(), want.len(), "{name}");
            for (a, b) in row.iter().zip(&want) {
                assert!(
                    (a - b).norm() <= tol * scale,
                    "{name} K = {}: {a} vs {b}",
                    gains[k]
                );
            }
        }
    }
}

#[test]
fn branches_are_continuous_and_end_where_evans_says() {
    // three poles and a zero: (s + 2) / (s (s^2 + 2 s + 2)): one branch to the zero, two along
    // the asymptotes at ±90 degrees from (0 - 1 - 1 + 2) / 2 = 0
    let l = TransferFunction::new(&[1.0, 2.0], &[1.0, 2.0, 2.0, 0.0]).unwrap();
    let rl = root_locus(&l).unwrap();
    assert_eq!(rl.n_branches(), 3);
    assert_eq!(rl.asymptotes.angles_deg, vec![90.0, 270.0]);
    assert!(rl.asymptotes.centroid.abs() < 1e-15);
    for k in 1..rl.gains.len() {
        for b in 0..3 {
            let (p, q) = (rl.roots[k - 1][b], rl.roots[k][b]);
            // no jump: a step of at most 5 % of the root's scale (the adaptive grid's rule)
            assert!(
                (p - q).norm() <= 0.05 * p.norm().max(q.norm()).max(0.02) + 1e-12,
                "K = {}",
                rl.gains[k]
            );
        }
    }
    let last = rl.roots.last().unwrap();
    assert!(
        last.iter()
            .any(|r| (r - Complex64::new(-2.0, 0.0)).norm() < 1e-2)
    );
    assert!(rl.gains.windows(2).all(|g| g[1] > g[0]) && rl.gains[0] == 0.0);
    // branch b starts at pole b
    for b in 0..3 {
        assert!(
            rl.poles
                .iter()
                .any(|p| (p - rl.branch(b)[0]).norm() < 1e-12)
        );
    }
}

#[test]
fn gain_for_a_chosen_pole() {
    // fin servo (4-S-2): ζ = 0.5 at K = (361.2)^2 / 4500 (ω_n = 361.2); the pole there
    let l = FinServo::default().reduced_forward_path(1.0).unwrap();
    let wn: f64 = 361.2;
    let s = Complex64::new(-0.5 * wn, wn * 0.75f64.sqrt());
    let g = gain_for_pole(&l, s).unwrap();
    assert!(g.on_locus && g.angle_error_deg.abs() < 1e-9, "{g:?}");
    assert_close(g.gain, wn * wn / 4500.0, 1e-12, "gain");
    assert!(g.poles.iter().any(|p| (p - s).norm() < 1e-9 * wn));
    // a point off the locus: the magnitude condition's gain, and how far off the angle is
    let off = gain_for_pole(&l, Complex64::new(-100.0, 100.0)).unwrap();
    assert!(!off.on_locus && off.angle_error_deg.abs() > 1.0);
}
