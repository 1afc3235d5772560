//! Stability margins (`dynsys::freq::stability_margins`) against exact crossovers (60-digit
//! roots, tests/data/gen_freq.py), python-control 0.10.2's `stability_margins` (its test systems
//! from control/tests/margin_test.py, Bavafi-Toosi's tricky systems), MATLAB's documented
//! `allmargin` example, and for delays the exact `e^{-jωT}`, python-control's grid-based FRD
//! margins and its Padé approximations.

use dynsys::freq::{Margins, stability_margins};
use dynsys::prelude::*;
use serde_json::Value;

use crate::freq_data::{assert_close, close, f, fs, section, ss, tf};

/// Crossover frequencies against the exact ones: found by Brent's method to `4 ε` relative on
/// the response itself, so within `1e-12` of the exact root for the well-conditioned crossings
/// of these systems (the evaluation of `L(jω)` is good to `1e-15`, the slope is not small).
const EXACT_ROOT: f64 = 1e-12;

/// The target against python-control's own crossovers (np.roots of the squared
/// polynomials, which gen_freq.py finds within `5e-15` of exact here).
const PYTHON_CONTROL: f64 = 1e-9;

/// Phase margins (degrees), absolute: `arg L` at a crossover good to `1e-15` rad, times
/// `180/π`, with the crossover's own error times the phase slope — `1e-10°` covers both.
const PHASE_DEG: f64 = 1e-10;

/// The frequency of the smallest distance to −1 of a rational loop: polished as a root of the
/// derivative of `|1 + L|²` (an explicit formula), so good to about `1e-13`; `1e-10` is the
/// margin for a flat minimum.
const STATIONARY: f64 = 1e-10;

/// With delays the distance to −1 is minimised by Brent's search without a derivative: the
/// frequency is good to `√ε ≈ 1.5e-8` relative (the value to rounding).
const DELAYED_STATIONARY: f64 = 1e-7;

/// python-control reads margins with delays from a grid of 2 000 points (an FRD, interpolated
/// by splines and refined by brentq): gen_freq.py finds it within `2e-9` of exact; `1e-6` says
/// "grid-limited", and ours are asserted to `EXACT_ROOT`.
const PYTHON_CONTROL_FRD: f64 = 1e-6;

fn margins_of(case: &Value) -> Margins {
    let m = if case.get("A").is_some() {
        stability_margins(&ss(case))
    } else {
        stability_margins(&tf(case))
    };
    m.unwrap_or_else(|e| panic!("{}: {e}", case["name"]))
}

#[test]
fn every_crossover_matches_the_exact_roots() {
    for case in section("margins") {
        let name = case["name"].as_str().unwrap();
        let m = margins_of(case);
        let ex = &case["exact"];
        let wgc = fs(&ex["wgc"]);
        assert_eq!(
            m.gain_crossovers.len(),
            wgc.len(),
            "{name}: gain crossovers {m:?}"
        );
        for (g, (w, pm)) in m.gain_crossovers.iter().zip(wgc.iter().zip(fs(&ex["pm"]))) {
            assert_close(g.w, *w, EXACT_ROOT, &format!("{name} gain crossover"));
            assert!(
                (g.phase_margin - pm).abs() < PHASE_DEG,
                "{name}: PM {} vs {pm}",
                g.phase_margin
            );
            // the delay margin: the least added delay that turns the crossover onto -1
            let dm = pm.rem_euclid(360.0).to_radians() / w;
            assert_close(
                g.delay_margin,
                dm,
                EXACT_ROOT,
                &format!("{name} delay margin"),
            );
        }
        let wpc = fs(&ex["wpc"]);
        assert_eq!(
            m.phase_crossovers.len(),
            wpc.len(),
            "{name}: phase crossovers {m:?}"
        );
        for (p, (w, gm)) in m.phase_crossovers.iter().zip(wpc.iter().zip(fs(&ex["gm"]))) {
            assert_close(p.w, *w, EXACT_ROOT, &format!("{name} phase crossover"));
            assert_close(
                p.gain_margin,
                gm,
                EXACT_ROOT,
                &format!("{name} gain margin"),
            );
        }
        assert_close(
            m.stability_margin,
            f(&ex["sm"]),
            EXACT_ROOT,
            &format!("{name} sm"),
        );
        assert_close(
            m.stability_margin_frequency,
            f(&ex["wms"]),
            STATIONARY,
            &format!("{name} wms"),
        );
        assert_eq!(m.stable, Some(ex["stable"].as_bool().unwrap()), "{name}");
    }
}

#[test]
fn summary_values_follow_python_control() {
    for case in section("margins") {
        let name = case["name"].as_str().unwrap();
        let m = margins_of(case);
        let pc = &case["pc"];
        assert_close(
            m.gain_margin,
            f(&pc["gm"]),
            PYTHON_CONTROL,
            &format!("{name} gm"),
        );
        assert_close(
            m.phase_margin,
            f(&pc["pm"]),
            PYTHON_CONTROL,
            &format!("{name} pm"),
        );
        assert_close(
            m.phase_crossover,
            f(&pc["wpc"]),
            PYTHON_CONTROL,
            &format!("{name} wpc"),
        );
        assert_close(
            m.gain_crossover,
            f(&pc["wgc"]),
            PYTHON_CONTROL,
            &format!("{name} wgc"),
        );
        // every crossover python-control lists, in its order by frequency
        let all = &pc["all"];
        let mut ours: Vec<f64> = m.gain_crossovers.iter().map(|g| g.w).collect();
        ours.sort_by(f64::total_cmp);
        let mut theirs = fs(&all["wgc"]);
        theirs.sort_by(f64::total_cmp);
        assert_eq!(ours.len(), theirs.len(), "{name}");
        for (a, b) in ours.iter().zip(&theirs) {
            assert_close(*a, *b, PYTHON_CONTROL, &format!("{name} every wgc"));
        }
        let ours: Vec<f64> = m.phase_crossovers.iter().map(|p| p.w).collect();
        let mut theirs = fs(&all["wpc"]);
        theirs.sort_by(f64::total_cmp);
        assert_eq!(ours.len(), theirs.len(), "{name}: {ours:?} vs {theirs:?}");
        for (a, b) in ours.iter().zip(&theirs) {
            assert!(
                close(*a, *b, PYTHON_CONTROL) || (*b == 0.0 && *a == 0.0),
                "{name}"
            );
        }
        // the stability margin: python-control keeps only stationary minima at 0 < ω < ∞
        // (∞ when there is none); here the ends ω = 0 and ω → ∞ count too, so ours is never
        // larger, and equal whenever the minimum is inside
        let pc_sm = f(&pc["sm"]);
        assert!(m.stability_margin <= pc_sm * (1.0 + 1e-12), "{name}");
        if m.stability_margin_frequency.is_finite() && m.stability_margin_frequency > 0.0 {
            assert_close(
                m.stability_margin,
                pc_sm,
                PYTHON_CONTROL,
                &format!("{name} sm"),
            );
            assert_close(
                m.stability_margin_frequency,
                f(&pc["wms"]),
                PYTHON_CONTROL,
                name,
            );
        }
    }
}

#[test]
fn matlab_allmargin_documentation_example() {
    // L = 25 / (s^3 + 10 s^2 + 10 s + 10): MATLAB prints GainMargin 3.6000 at 3.1623,
    // PhaseMargin 29.1104 at 1.7844, DelayMargin 0.2847 at 1.7844, Stable 1
    let l = TransferFunction::new(&[25.0], &[1.0, 10.0, 10.0, 10.0]).unwrap();
    let m = stability_margins(&l).unwrap();
    let four = |x: f64| (x * 1e4).round() / 1e4;
    assert_eq!(
        [
            four(m.gain_margin),
            four(m.phase_crossover),
            four(m.phase_margin)
        ],
        [3.6, 3.1623, 29.1104]
    );
    assert_eq!(
        [four(m.gain_crossover), four(m.delay_margin)],
        [1.7844, 0.2847]
    );
    assert_eq!(m.delay_margin_frequency, m.gain_crossover);
    assert_eq!(m.stable, Some(true));
    // closed forms: the phase crossover is at sqrt(10) where L = 25 / (10 - 100) exactly
    assert_close(m.phase_crossover, 10f64.sqrt(), 4.0 * f64::EPSILON, "wpc");
    assert_close(m.gain_margin, 90.0 / 25.0, 4.0 * f64::EPSILON, "gm");
}

#[test]
fn loops_without_crossovers_have_infinite_margins() {
    for (num, den) in [
        (vec![0.5], vec![1.0, 1.0]),
        (vec![1.0, 2.0], vec![1.0, 2.0, 3.0]),
        (vec![3.0, 30.0], vec![1.0, 2.0]),
    ] {
        let m = stability_margins(&TransferFunction::new(&num, &den).unwrap()).unwrap();
        assert_eq!(m.gain_margin, f64::INFINITY);
        assert_eq!(m.phase_margin, f64::INFINITY);
        assert_eq!(m.delay_margin, f64::INFINITY);
        assert!(m.phase_crossover.is_nan() && m.gain_crossover.is_nan());
        assert!(m.delay_margin_frequency.is_nan());
        assert!(m.gain_crossovers.is_empty() && m.phase_crossovers.is_empty());
        assert_eq!(m.stable, Some(true));
    }
    // a static gain below one: nothing crosses, the distance to -1 is 1 + k everywhere
    let m = stability_margins(&TransferFunction::gain(0.5)).unwrap();
    assert_eq!(
        (m.gain_margin, m.phase_margin),
        (f64::INFINITY, f64::INFINITY)
    );
    assert_close(m.stability_margin, 1.5, 1e-15, "static sm");
}

#[test]
fn an_unstable_closed_loop_has_no_delay_margin() {
    // fin servo (4-306) at K = 400, beyond the Routh limit K = 273.6
    let case = section("margins")
        .iter()
        .find(|c| c["name"] == "fin_servo_K400")
        .unwrap();
    let m = margins_of(case);
    assert_eq!(m.stable, Some(false));
    assert!(m.gain_margin < 1.0 && m.phase_margin < 0.0);
    assert_eq!(m.delay_margin, 0.0);
    assert!(m.delay_margin_frequency.is_nan());
    // each crossover still says how much delay would put -1 on the curve there
    assert!(m.gain_crossovers[0].delay_margin > 0.0);
}

#[test]
fn exact_delays_match_the_exact_margins() {
    for case in section("delayed_margins") {
        let name = case["name"].as_str().unwrap();
        let t = f(&case["delay"]);
        let sys = DelayedSystem::from_transfer_function(&tf(case), t, 0.0).unwrap();
        let m = stability_margins(&sys).unwrap();
        let ex = &case["exact"];
        let wgc = fs(&ex["wgc"]);
        assert_eq!(m.gain_crossovers.len(), wgc.len(), "{name}");
        for (k, g) in m.gain_crossovers.iter().enumerate() {
            assert_close(g.w, wgc[k], EXACT_ROOT, &format!("{name} wgc"));
            assert!(
                (g.phase_margin - fs(&ex["pm"])[k]).abs() < PHASE_DEG,
                "{name} pm"
            );
            assert_close(
                g.delay_margin,
                fs(&ex["dm"])[k],
                EXACT_ROOT,
                &format!("{name} dm"),
            );
        }
        // every phase crossover where |L| > 1e-3 (the delay makes infinitely many); each of
        // ours below the reference's range is one of the exact ones
        let (wpc, gm) = (fs(&ex["wpc"]), fs(&ex["gm"]));
        let w_max = f(&ex["w_max"]);
        for (w, g) in wpc.iter().zip(&gm) {
            if *g <= 1e3 {
                let ours = m
                    .phase_crossovers
                    .iter()
                    .find(|p| close(p.w, *w, EXACT_ROOT))
                    .unwrap_or_else(|| panic!("{name}: no phase crossover at {w}: {m:?}"));
                assert_close(ours.gain_margin, *g, EXACT_ROOT, &format!("{name} gm"));
            }
        }
        for p in m.phase_crossovers.iter().filter(|p| p.w <= w_max) {
            assert!(
                wpc.iter().any(|w| close(p.w, *w, EXACT_ROOT)),
                "{name}: {p:?}"
            );
        }
        assert_close(
            m.stability_margin,
            f(&ex["sm"]),
            EXACT_ROOT,
            &format!("{name} sm"),
        );
        assert_close(
            m.stability_margin_frequency,
            f(&ex["wms"]),
            DELAYED_STATIONARY,
            &format!("{name} wms"),
        );
        let unstable = case["closed_loop_unstable"].as_u64().unwrap();
        assert_eq!(m.stable, Some(unstable == 0), "{name}");
        // python-control has no exact delay: its FRD margins are grid-limited
        let frd = &case["pc_frd"];
        assert_close(
            f(&frd["pm"]),
            fs(&ex["pm"])[0],
            PYTHON_CONTROL_FRD,
            "python-control FRD",
        );
        assert_close(m.phase_margin, f(&frd["pm"]), PYTHON_CONTROL_FRD, name);
    }
}

#[test]
fn pade_approximations_converge_to_the_exact_delay() {
    for case in section("delayed_margins") {
        let name = case["name"].as_str().unwrap();
        let t = f(&case["delay"]);
        let sys = DelayedSystem::from_transfer_function(&tf(case), t, 0.0).unwrap();
        let exact = stability_margins(&sys).unwrap();
        let mut last_error = f64::INFINITY;
        for p in case["pade"].as_array().unwrap() {
            let n = p["order"].as_u64().unwrap() as usize;
            let m = stability_margins(&sys.pade(n).unwrap()).unwrap();
            // the same Padé loop as python-control's G * pade(T, n)
            let what = format!("{name} Padé({n})");
            assert_close(m.phase_margin, f(&p["pm"]), PYTHON_CONTROL, &what);
            assert_close(m.gain_crossover, f(&p["wgc"]), PYTHON_CONTROL, &what);
            assert_close(m.gain_margin, f(&p["gm"]), PYTHON_CONTROL, &what);
            assert_close(m.phase_crossover, f(&p["wpc"]), PYTHON_CONTROL, &what);
            // the all-pass approximation keeps the gain crossover; the phase margin converges
            assert_close(m.gain_crossover, exact.gain_crossover, EXACT_ROOT, &what);
            let error = (m.phase_margin - exact.phase_margin).abs();
            // (down to rounding: the last orders agree to 1e-13 degrees)
            assert!(
                error <= last_error + 1e-12,
                "{what}: {error} after {last_error}"
            );
            last_error = error;
        }
        assert!(
            last_error < 1e-6,
            "{name}: Padé(8) phase margin off by {last_error}"
        );
    }
}

#[test]
fn pi_motor_loop_with_a_20_ms_delay_in_a_few_lines() {
    // the example: a PI loop around a motor with a 20 ms delay (gen_freq.py's
    // pi_motor_T0.02: PI 0.8 + 2/s, motor speed 2 / (0.5 s + 1))
    let motor = TransferFunction::new(&[2.0], &[0.5, 1.0]).unwrap();
    let pi = TransferFunction::new(&[0.8, 2.0], &[1.0, 0.0]).unwrap();
    let l = DelayedSystem::from_transfer_function(&pi.series(&motor).unwrap(), 0.02, 0.0).unwrap();
    let m = stability_margins(&l).unwrap();
    let case = section("delayed_margins")
        .iter()
        .find(|c| c["name"] == "pi_motor_T0.02")
        .unwrap();
    assert_close(m.phase_margin, fs(&case["exact"]["pm"])[0], 1e-12, "pm");
    assert_close(
        m.delay_margin,
        fs(&case["exact"]["dm"])[0],
        EXACT_ROOT,
        "dm",
    );
    // the delay margin is the delay that may be added: with it, the loop is marginal
    let marginal = DelayedSystem::from_transfer_function(
        &pi.series(&motor).unwrap(),
        0.02 + m.delay_margin,
        0.0,
    )
    .unwrap();
    let mm = stability_margins(&marginal).unwrap();
    assert!(
        mm.phase_margin.abs() < 1e-9 && mm.delay_margin < 1e-9,
        "{mm:?}"
    );
}

#[test]
fn state_space_and_transfer_function_loops_agree() {
    // the fin servo's forward path from its physical states (4-306) and as a transfer function
    let fin = dynsys::models::fin_servo::FinServo::default();
    let ss = fin.forward_path_physical(100.0).unwrap();
    let g = fin.forward_path_closed_form(100.0).unwrap();
    let (a, b) = (
        stability_margins(&ss).unwrap(),
        stability_margins(&g).unwrap(),
    );
    assert_close(a.gain_margin, b.gain_margin, 1e-12, "gm");
    assert_close(a.phase_margin, b.phase_margin, 1e-12, "pm");
    assert_close(a.gain_crossover, b.gain_crossover, 1e-12, "wgc");
    // the Routh limit: 6e-7 s^3 + 0.002045 s^2 + 0.7224 s + 9 K is marginal at
    // K = 0.002045 * 0.7224 / (6e-7 * 9) = 273.58: the gain margin of K = 100 is that / 100
    let p = fin.params();
    let (jt, bt) = (p.jt(), p.bt());
    let a2 = p.ra * jt + p.la * bt + p.k1 * p.k2 * jt;
    let a1 = p.ra * bt + p.k1 * p.k2 * bt + p.ki * p.kb;
    let k_crit = a2 * a1 / (p.la * jt * p.ks * p.k1 * p.ki * p.n);
    assert_close(a.gain_margin * 100.0, k_crit, 1e-12, "Routh");
    assert_close(
        a.phase_crossover,
        (a1 / (p.la * jt)).sqrt(),
        1e-12,
        "Routh frequency",
    );
}
