//! Frequency-domain analysis of discrete-time models (issue 13 on the time domains of issue
//! 12): margins, Bode data, norms, bandwidth, Nyquist counts and root loci of sampled loops
//! against `tests/data/freq_reference.json` section `"discrete"` (`tests/data/gen_freq.py`:
//! python-control 0.10.2 next to 60-digit values found directly on the unit circle, in
//! `θ = ωTs`, without the bilinear map the crate uses), the Tustin map (exact: a continuous
//! model and its Tustin image have the same margins at mapped frequencies), and the rules of
//! the time domains (a discrete model never meets a continuous one).
//!
//! Where python-control 0.10.2 is off, the test says so and checks the exact value: its
//! z-polynomial margins keep only `0 ≤ ωTs < π` (the phase crossover at the Nyquist frequency,
//! where `L(−1) < 0`, is missed: the integrator loop's gain margin 4 is reported as ∞) and
//! lose the sampled fin servo's gain crossover (its squared polynomial at Ts = 0.5 ms is too
//! ill-conditioned); its bandwidth fails on discrete models (no bracket: its grid runs past
//! π/Ts); its Nyquist count for loops with an integrator at z = 1 is off by one.

use std::f64::consts::PI;

use dynsys::freq::{
    bandwidth, bode, frequency_grid, h2_norm, hinf_norm, nyquist, peak_gain, root_locus,
    sensitivity, stability_margins,
};
use dynsys::prelude::*;
use serde_json::Value;

use super::freq_data::{assert_close, cplx, data, f, fs, matrix};

/// Crossover frequencies, phase and gain margins against the 60-digit roots: the issue's
/// accuracy for margins (found by Brent's method to `4 ε` on the response; `1e-9` leaves room
/// for the conditioning of the crossing, `1/|d ln|L|/dω|`).
const MARGIN: f64 = 1e-9;

/// The distance to −1 at its minimum is second-order flat: the value to `1e-9`, the frequency
/// (a stationary point, known only to `√ε` from the value) to `1e-6`.
const STATIONARY_W: f64 = 1e-6;

/// Bode data against the exact response: the issue's `1e-12` (evaluation at `e^{jωTs}` in
/// f64 rounds to `~1e-15` relative, times the conditioning of a lightly damped pair).
const BODE: f64 = 1e-12;

/// H∞ norms to the issue's `1e-10` relative; the peak frequency to `1e-8` (the peak is a
/// maximum: the frequency is a root of the slope, polished to `~1e-12`, and the 60-digit
/// reference maximises a numerical derivative).
const HINF: f64 = 1e-10;
const HINF_W: f64 = 1e-8;

/// H2 norms from the Stein equation to `1e-12` relative (a Schur-based Hammarling solve of a
/// 2–3 state model, rounding `~1e-15` times the conditioning `1/(1 − |λ|²)`).
const H2: f64 = 1e-12;

/// Phase crossovers with a gain margin above `1e6` are crossings where `|L|` is at the
/// rounding of its sampled coefficients (zeros at `z = −1` that Tustin leaves only to
/// rounding): their frequency is rounding noise in both references, not compared.
const NOISE_GAIN_MARGIN: f64 = 1e6;

fn discrete(name: &str) -> &'static [Value] {
    data()["discrete"][name]
        .as_array()
        .expect("a discrete section")
}

fn loop_tf(case: &Value) -> TransferFunction {
    TransferFunction::new_discrete(&fs(&case["num"]), &fs(&case["den"]), f(&case["ts"]))
        .expect("a valid discrete case")
}

/// `|a − b| / |b|` (the larger of it and `worst`).
fn worse(worst: f64, a: f64, b: f64) -> f64 {
    worst.max(((a - b) / b).abs())
}

#[test]
fn every_discrete_crossover_matches_the_exact_roots() {
    let mut worst = [0.0f64; 3]; // frequencies, margins, stability margin
    for case in discrete("loops") {
        let name = case["name"].as_str().unwrap_or("?");
        let ex = &case["exact"];
        let m = stability_margins(&loop_tf(case)).expect("margins");
        let (wgc, pm, dm) = (fs(&ex["wgc"]), fs(&ex["pm"]), fs(&ex["dm"]));
        assert_eq!(m.gain_crossovers.len(), wgc.len(), "{name}: {m:?}");
        for (k, g) in m.gain_crossovers.iter().enumerate() {
            assert_close(g.w, wgc[k], MARGIN, &format!("{name} wgc[{k}]"));
            assert_close(g.phase_margin, pm[k], MARGIN, &format!("{name} pm[{k}]"));
            assert_close(g.delay_margin, dm[k], MARGIN, &format!("{name} dm[{k}]"));
            worst[0] = worse(worst[0], g.w, wgc[k]);
            worst[1] = worse(
                worse(worst[1], g.phase_margin, pm[k]),
                g.delay_margin,
                dm[k],
            );
        }
        let keep = |gm: f64| gm < NOISE_GAIN_MARGIN;
        let exact_pc: Vec<(f64, f64)> = fs(&ex["wpc"])
            .into_iter()
            .zip(fs(&ex["gm"]))
            .filter(|(_, gm)| keep(*gm))
            .collect();
        let ours: Vec<_> = m
            .phase_crossovers
            .iter()
            .filter(|c| keep(c.gain_margin))
            .collect();
        assert_eq!(
            ours.len(),
            exact_pc.len(),
            "{name}: {:?}",
            m.phase_crossovers
        );
        for (k, (c, (w, gm))) in ours.iter().zip(&exact_pc).enumerate() {
            assert_close(c.w, *w, MARGIN, &format!("{name} wpc[{k}]"));
            assert_close(c.gain_margin, *gm, MARGIN, &format!("{name} gm[{k}]"));
            worst[0] = worse(worst[0], c.w, *w);
            worst[1] = worse(worst[1], c.gain_margin, *gm);
        }
        assert_close(
            m.stability_margin,
            f(&ex["sm"]),
            MARGIN,
            &format!("{name} sm"),
        );
        worst[2] = worse(worst[2], m.stability_margin, f(&ex["sm"]));
        assert_close(
            m.stability_margin_frequency,
            f(&ex["wms"]),
            STATIONARY_W,
            &format!("{name} wms"),
        );
        assert_eq!(m.stable, ex["stable"].as_bool(), "{name}");
        // every frequency on the unit circle's upper half
        let nyquist = PI / f(&case["ts"]);
        assert!(
            m.gain_crossovers
                .iter()
                .all(|g| g.w > 0.0 && g.w <= nyquist)
        );
        assert!(
            m.phase_crossovers
                .iter()
                .all(|c| c.w >= 0.0 && c.w <= nyquist)
        );
    }
    eprintln!(
        "discrete margins vs exact: worst relative error of crossover frequencies {:.1e}, of \
         gain, phase and delay margins {:.1e}, of the stability margin {:.1e}",
        worst[0], worst[1], worst[2]
    );
}

#[test]
fn where_python_control_agrees_it_agrees_to_its_rounding() {
    // python-control's z-polynomial roots are good to ~1e-9 where it finds them
    const PC: f64 = 1e-9;
    for case in discrete("loops") {
        let name = case["name"].as_str().unwrap_or("?");
        let pc = &case["pc"]["all"];
        let m = stability_margins(&loop_tf(case)).expect("margins");
        for (w, pm) in fs(&pc["wgc"]).into_iter().zip(fs(&pc["pm"])) {
            let g = m
                .gain_crossovers
                .iter()
                .find(|g| (g.w - w).abs() <= PC * w)
                .unwrap_or_else(|| panic!("{name}: python-control's wgc {w} not found"));
            assert_close(
                g.phase_margin,
                pm,
                PC,
                &format!("{name} pm vs python-control"),
            );
        }
        for w in fs(&pc["wpc"]) {
            assert!(
                m.phase_crossovers.iter().any(|c| (c.w - w).abs() <= PC * w),
                "{name}: python-control's wpc {w}"
            );
        }
    }
}

#[test]
fn what_python_control_misses_is_found() {
    let by_name = |n: &str| {
        discrete("loops")
            .iter()
            .find(|c| c["name"] == n)
            .expect("case")
    };
    // 0.5 / (z - 1), Ts = 0.1: L(-1) = -0.25, a phase crossover at pi/Ts with GM = 4 (the
    // closed-loop pole 1 - 0.5 K leaves the unit circle at z = -1 for K = 4); python-control
    // reports GM = inf
    let case = by_name("integrator_0.5_over_z_minus_1");
    assert_eq!(f(&case["pc"]["summary"][0]), f64::INFINITY);
    let m = stability_margins(&loop_tf(case)).expect("margins");
    assert_eq!((m.gain_margin, m.phase_crossover), (4.0, PI / 0.1));
    let rl = root_locus(&loop_tf(case)).expect("locus");
    assert_eq!(rl.crossings.len(), 1);
    assert_eq!((rl.crossings[0].gain, rl.crossings[0].w), (4.0, PI / 0.1));
    assert_eq!(rl.stable_gains, vec![(0.0, 4.0)]);
    assert!((rl.crossings[0].point + 1.0).norm() < 1e-15); // the branch leaves at z = -1
    // the sampled fin servo: python-control finds no gain crossover at all
    let case = by_name("fin_servo_K2_zoh_0.5ms");
    assert!(fs(&case["pc"]["all"]["wgc"]).is_empty());
    let m = stability_margins(&loop_tf(case)).expect("margins");
    assert_close(
        m.gain_crossover,
        f(&case["exact"]["wgc"][0]),
        MARGIN,
        "fin servo wgc",
    );
}

#[test]
fn the_delay_margin_counts_samples_of_delay() {
    // 0.5 / (z - 1) at Ts = 0.1: DM = PM / wgc = 0.2608 s, 2.6 samples: z^-2 keeps the loop
    // stable, z^-3 does not (z^-k is e^{-j w k Ts} on the unit circle)
    let l = TransferFunction::new_discrete(&[0.5], &[1.0, -1.0], 0.1).expect("loop");
    let m = stability_margins(&l).expect("margins");
    let samples = m.delay_margin / 0.1;
    assert!(samples > 2.0 && samples < 3.0, "{samples}");
    for (k, stable) in [(2, true), (3, false)] {
        let lk = l
            .series(&TransferFunction::delay_samples(k, 0.1).expect("delay"))
            .expect("series");
        assert_eq!(
            stability_margins(&lk).expect("margins").stable,
            Some(stable),
            "z^-{k}"
        );
    }
}

#[test]
fn discrete_bode_matches_the_exact_response() {
    let mut worst: f64 = 0.0;
    for case in discrete("bode") {
        let name = case["name"].as_str().unwrap_or("?");
        let g = loop_tf(case);
        let w = fs(&case["w"]);
        let b = g.bode(&w).expect("bode");
        let pc_mag = fs(&case["pc_mag"]);
        let pc_phase = fs(&case["pc_phase"]);
        let exact: Vec<Complex64> = case["exact"]
            .as_array()
            .expect("list")
            .iter()
            .map(cplx)
            .collect();
        for k in 0..w.len() {
            let err = (b.response[k] - exact[k]).norm() / exact[k].norm();
            worst = worst.max(err);
            assert!(err <= BODE, "{name} at w = {}: {err:.1e}", w[k]);
            assert_close(
                b.magnitude()[k],
                pc_mag[k],
                BODE,
                &format!("{name} |G| vs pc"),
            );
            // the phase is the exact argument up to whole turns (python-control's np.unwrap
            // of its principal values skips a turn across the resonance of 37 coarse points;
            // the continuity of this one is tested from the factors below)
            let d = b.phase_rad()[k] - exact[k].arg();
            let off = d - 2.0 * PI * (d / (2.0 * PI)).round();
            assert!(off.abs() <= 1e-12, "{name} phase at {}: {off}", w[k]);
            let d = b.phase_rad()[k] - pc_phase[k];
            let off = d - 2.0 * PI * (d / (2.0 * PI)).round();
            assert!(off.abs() <= 1e-10, "{name} phase vs pc at {}: {off}", w[k]);
        }
        // continuous: no step of the phase larger than the response can turn between samples
        assert!(
            b.phase_deg.windows(2).all(|p| (p[1] - p[0]).abs() < 180.0),
            "{name}"
        );
    }
    eprintln!("discrete Bode: worst relative error vs exact {worst:.1e}");
}

#[test]
fn the_phase_is_continuous_from_the_factors() {
    // 0.5 / (z - 1): arg G(e^{jθ}) = -90° - θ/2 exactly (θ = ωTs), -180° at π/Ts
    let g = TransferFunction::new_discrete(&[0.5], &[1.0, -1.0], 0.1).expect("tf");
    let w = [1e-3, 1.0, 10.0, 31.0, PI / 0.1];
    let b = g.bode(&w).expect("bode");
    for (k, &wk) in w.iter().enumerate() {
        let want = -90.0 - (wk * 0.1 / 2.0).to_degrees();
        assert!(
            (b.phase_deg[k] - want).abs() < 1e-10,
            "{} vs {want}",
            b.phase_deg[k]
        );
    }
    // beyond the Nyquist frequency the response repeats and the phase goes on continuously
    // (up to the pole again at 2π/Ts)
    let b = g.bode(&[30.0, 40.0, 50.0, 60.0]).expect("bode");
    for (k, wk) in [30.0f64, 40.0, 50.0, 60.0].iter().enumerate() {
        let want = -90.0 - (wk * 0.1 / 2.0).to_degrees();
        assert!(
            (b.phase_deg[k] - want).abs() < 1e-9,
            "{} vs {want}",
            b.phase_deg[k]
        );
    }
    // z^-3 (three samples of delay): -3 ωTs, continuous over the whole half circle
    let g = TransferFunction::delay_samples(3, 0.02).expect("delay");
    let b = g.bode(&[1.0, 100.0, 150.0]).expect("bode");
    for (k, wk) in [1.0f64, 100.0, 150.0].iter().enumerate() {
        assert!((b.phase_deg[k] + (3.0 * wk * 0.02).to_degrees()).abs() < 1e-9);
    }
}

#[test]
fn discrete_grids_end_at_the_nyquist_frequency() {
    for case in discrete("bode") {
        let name = case["name"].as_str().unwrap_or("?");
        let g = loop_tf(case);
        let ts = f(&case["ts"]);
        let w = frequency_grid(&g).expect("grid");
        let pc = fs(&case["pc_grid"]);
        // python-control's range (its grid stops below pi/Ts); this one ends there
        assert_close(w[0], pc[0], 1e-15, &format!("{name} first point"));
        assert_eq!(*w.last().unwrap_or(&0.0), PI / ts, "{name}");
        assert!(w.windows(2).all(|p| p[1] > p[0]));
        assert!(pc.iter().all(|x| *x < PI / ts));
    }
    // the lightly damped pair's resonance is sampled to 0.1 % of its peak
    let case = &discrete("norms")[0];
    let g = dynsys::StateSpace::new_discrete(
        matrix(&case["a"]),
        matrix(&case["b"]),
        matrix(&case["c"]),
        matrix(&case["d"]),
        f(&case["ts"]),
    )
    .expect("ss");
    let w = frequency_grid(&g).expect("grid");
    let best = w
        .iter()
        .map(|&x| g.freq_response(&[x])[0][(0, 0)].norm())
        .fold(0.0, f64::max);
    assert!(best / f(&case["exact"]["hinf"]) > 0.999, "{best}");
    // a pole at z = -1: infinite at pi/Ts, the grid stops just below it
    let at = TransferFunction::new_discrete(&[1.0], &[1.0, 0.5, -0.5], 0.1).expect("tf");
    let w = frequency_grid(&at).expect("grid");
    let last = *w.last().unwrap_or(&0.0);
    assert!(last < PI / 0.1 && last > 0.99 * PI / 0.1);
}

#[test]
fn discrete_norms_match_the_exact_values() {
    let mut worst: (f64, f64, f64) = (0.0, 0.0, 0.0);
    for case in discrete("norms") {
        let name = case["name"].as_str().unwrap_or("?");
        let g = dynsys::StateSpace::new_discrete(
            matrix(&case["a"]),
            matrix(&case["b"]),
            matrix(&case["c"]),
            matrix(&case["d"]),
            f(&case["ts"]),
        )
        .expect("ss");
        let ex = &case["exact"];
        let p = hinf_norm(&g).expect("hinf");
        assert_close(p.value, f(&ex["hinf"]), HINF, &format!("{name} hinf"));
        let fw = f(&ex["fpeak"]);
        if fw == 0.0 {
            assert!(p.frequency.abs() <= 1e-6, "{name}: {}", p.frequency);
        } else {
            assert_close(p.frequency, fw, HINF_W, &format!("{name} fpeak"));
        }
        assert_close(
            p.value,
            f(&case["pc"]["hinf"]),
            HINF,
            &format!("{name} vs pc"),
        );
        let h2 = h2_norm(&g).expect("h2");
        assert_close(h2, f(&ex["h2"]), H2, &format!("{name} h2"));
        assert_close(h2, f(&case["pc"]["h2"]), H2, &format!("{name} h2 vs pc"));
        worst.0 = worst
            .0
            .max(((p.value - f(&ex["hinf"])) / f(&ex["hinf"])).abs());
        worst.1 = worst.1.max(((h2 - f(&ex["h2"])) / f(&ex["h2"])).abs());
        if fw != 0.0 {
            worst.2 = worst.2.max(((p.frequency - fw) / fw).abs());
        }
    }
    eprintln!(
        "discrete norms: worst relative error H∞ {:.1e} (its frequency {:.1e}), H2 {:.1e}",
        worst.0, worst.2, worst.1
    );
}

#[test]
fn discrete_h2_includes_the_feedthrough() {
    // G(z) = 1 + 0.5 / (z - 0.5): impulse response 1, 0.5, 0.25, ... : ‖G‖₂² = 1 + 1/3
    let g = TransferFunction::new_discrete(&[1.0, 0.0], &[1.0, -0.5], 1.0).expect("tf");
    assert!((h2_norm(&g).expect("h2") - (4.0f64 / 3.0).sqrt()).abs() < 1e-15);
    // unstable, or a pole on the circle: infinite
    let g = TransferFunction::new_discrete(&[1.0], &[1.0, -1.0], 1.0).expect("tf");
    assert_eq!(h2_norm(&g).expect("h2"), f64::INFINITY);
    assert_eq!(hinf_norm(&g).expect("hinf").value, f64::INFINITY);
    let g = TransferFunction::new_discrete(&[1.0], &[1.0, -1.5], 1.0).expect("tf");
    assert_eq!(h2_norm(&g).expect("h2"), f64::INFINITY);
    // L∞ of an unstable model is finite: 1 / |e^{jθ} - 1.5| peaks at θ = 0 with 2
    let p = peak_gain(&g).expect("peak");
    assert!(
        (p.value - 2.0).abs() < 1e-14 && p.frequency.abs() < 1e-6,
        "{p:?}"
    );
}

#[test]
fn discrete_bandwidth_matches_the_exact_crossing() {
    for case in discrete("bandwidth") {
        let name = case["name"].as_str().unwrap_or("?");
        let bw = bandwidth(&loop_tf(case)).expect("bandwidth");
        assert_close(bw, f(&case["exact"]), MARGIN, &format!("{name} bandwidth"));
        // python-control 0.10.2 fails on discrete models (see the module docs)
        assert!(f(&case["pc"]).is_nan());
    }
}

#[test]
fn discrete_nyquist_counts_the_poles_outside_the_circle() {
    for case in discrete("loops") {
        let name = case["name"].as_str().unwrap_or("?");
        let n = nyquist(&loop_tf(case)).expect("nyquist");
        let outside = case["pc"]["closed_loop_poles"]
            .as_array()
            .expect("poles")
            .iter()
            .filter(|p| cplx(p).norm() > 1.0)
            .count();
        assert_eq!(n.closed_loop_unstable, outside, "{name}");
        assert_eq!(
            n.open_loop_unstable as u64,
            case["pc"]["open_loop_unstable"].as_u64().unwrap_or(99),
            "{name}"
        );
        // python-control's count where it is right (no integrator on the circle)
        if n.indented.is_empty() {
            assert_eq!(
                n.encirclements,
                case["pc"]["nyquist_count"].as_i64().unwrap_or(99),
                "{name}"
            );
        }
        // the contour is on (or, around a pole, just outside) the unit circle
        assert!(n.contour.iter().all(|z| (z.norm() - 1.0).abs() < 1e-3));
        assert!(n.indented.iter().all(|z| (z.norm() - 1.0).abs() < 1e-12));
    }
    // an unstable open loop stabilised: L = K (z + 0.5) / ((z - 1.5)(z - 0.2)), P = 1
    let l = TransferFunction::new_discrete(&[1.2, 0.6], &[1.0, -1.7, 0.3], 0.1).expect("tf");
    let n = nyquist(&l).expect("nyquist");
    let cl = (l.num() + l.den()).roots().expect("roots");
    let z = cl.iter().filter(|p| p.norm() > 1.0).count();
    assert_eq!((n.open_loop_unstable, n.closed_loop_unstable), (1, z));
}

#[test]
fn discrete_root_locus_breakaway_points_and_critical_gains() {
    for case in discrete("loops") {
        let name = case["name"].as_str().unwrap_or("?");
        let l = loop_tf(case);
        let rl = root_locus(&l).expect("locus");
        let exact = case["breakaway"].as_array().expect("list");
        assert_eq!(
            rl.breakaway.len(),
            exact.len(),
            "{name}: {:?}",
            rl.breakaway
        );
        for (b, e) in rl.breakaway.iter().zip(exact) {
            let z = cplx(&e["z"]);
            assert!(
                (b.s - z).norm() <= 1e-9 * z.norm(),
                "{name}: {} vs {z}",
                b.s
            );
            assert_close(
                b.gain,
                f(&e["gain"]),
                1e-9,
                &format!("{name} breakaway gain"),
            );
        }
        // the critical gains are the gain margins; at each a closed-loop pole is on the circle
        for c in &rl.crossings {
            if c.gain > NOISE_GAIN_MARGIN {
                continue;
            }
            let poles = dynsys::freq::closed_loop_poles(&l, &[c.gain]).expect("poles");
            let nearest = poles[0]
                .iter()
                .map(|p| (p.norm() - 1.0).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-9, "{name}: K = {} leaves {nearest}", c.gain);
        }
    }
}

#[test]
fn tustin_images_have_the_continuous_margins() {
    // Tustin: G_d(e^{jωTs}) = G(j (2/Ts) tan(ωTs/2)) exactly, so the margins are the same and
    // the frequencies map: a test of the whole discrete path against the continuous one
    let ts = 0.05;
    let warp = |w: f64| 2.0 / ts * (w * ts / 2.0).tan();
    let l = TransferFunction::new(&[25.0], &[1.0, 10.0, 10.0, 10.0]).expect("tf");
    let ld = l.c2d(ts, C2d::Tustin).expect("tustin");
    let (mc, md) = (
        stability_margins(&l).expect("margins"),
        stability_margins(&ld).expect("margins"),
    );
    assert_close(md.gain_margin, mc.gain_margin, MARGIN, "gm");
    assert_close(md.phase_margin, mc.phase_margin, MARGIN, "pm");
    assert_close(warp(md.phase_crossover), mc.phase_crossover, MARGIN, "wpc");
    assert_close(warp(md.gain_crossover), mc.gain_crossover, MARGIN, "wgc");
    assert_close(md.stability_margin, mc.stability_margin, MARGIN, "sm");
    assert_eq!(md.stable, mc.stable);
    // the H∞ norm of a resonance, and its frequency
    let g = TransferFunction::new(&[1.0], &[1.0, 0.02, 1.0]).expect("tf");
    let gd = g.c2d(ts, C2d::Tustin).expect("tustin");
    let (pc, pd) = (hinf_norm(&g).expect("hinf"), hinf_norm(&gd).expect("hinf"));
    assert_close(pd.value, pc.value, HINF, "hinf");
    assert_close(warp(pd.frequency), pc.frequency, HINF_W, "hinf frequency");
    // an unstable open loop: the same Nyquist count
    let lu = TransferFunction::new(&[2.0, 2.0], &[1.0, -1.0, 0.0]).expect("tf");
    let (nc, nd) = (
        nyquist(&lu).expect("nyquist"),
        nyquist(&lu.c2d(ts, C2d::Tustin).expect("tustin")).expect("nyquist"),
    );
    assert_eq!(
        (
            nd.encirclements,
            nd.open_loop_unstable,
            nd.closed_loop_unstable
        ),
        (
            nc.encirclements,
            nc.open_loop_unstable,
            nc.closed_loop_unstable
        )
    );
    // Bode: the same response at the warped frequencies
    let w = [0.1, 1.0, 10.0, 50.0];
    let (bc, bd) = (
        l.bode(&w.map(warp)).expect("bode"),
        ld.bode(&w).expect("bode"),
    );
    for k in 0..w.len() {
        assert!((bc.response[k] - bd.response[k]).norm() <= 1e-12 * bc.response[k].norm());
        assert!((bc.phase_deg[k] - bd.phase_deg[k]).abs() <= 1e-9);
    }
}

#[test]
fn state_space_and_mimo_discrete_models() {
    // the same loop as a transfer function and as a realisation: the same margins
    let case = &discrete("loops")[0];
    let l = loop_tf(case);
    let (mt, ms) = (
        stability_margins(&l).expect("margins"),
        stability_margins(&l.to_state_space().expect("ss")).expect("margins"),
    );
    assert_close(ms.gain_margin, mt.gain_margin, MARGIN, "gm ss");
    assert_close(ms.phase_margin, mt.phase_margin, MARGIN, "pm ss");
    // MIMO Bode: each channel is its transfer function at e^{jωTs}
    let case = discrete("norms")
        .iter()
        .find(|c| c["name"] == "mimo_3x2x2")
        .expect("mimo");
    let g = dynsys::StateSpace::new_discrete(
        matrix(&case["a"]),
        matrix(&case["b"]),
        matrix(&case["c"]),
        matrix(&case["d"]),
        f(&case["ts"]),
    )
    .expect("ss");
    let w = [0.1, 3.0, 31.0];
    let b = bode(&g, &w).expect("bode");
    for o in 0..2 {
        for i in 0..2 {
            let t = g.transfer_function(o, i).expect("tf");
            let ch = b.channel(o, i).expect("channel");
            for (k, &wk) in w.iter().enumerate() {
                let want = t.eval(Complex64::from_polar(1.0, wk * 0.1));
                assert!((ch.response[k] - want).norm() <= BODE * want.norm());
            }
        }
    }
}

#[test]
fn a_pole_at_minus_one_is_handled_explicitly() {
    // 1 / ((z + 1)(z - 0.5)): infinite gain at the Nyquist frequency
    let g = TransferFunction::new_discrete(&[1.0], &[1.0, 0.5, -0.5], 0.1).expect("tf");
    let p = peak_gain(&g).expect("peak");
    assert_eq!((p.value, p.frequency), (f64::INFINITY, PI / 0.1));
    let e = nyquist(&g).unwrap_err();
    assert!(e.to_string().contains("z = −1"), "{e}");
    assert_eq!(h2_norm(&g).expect("h2"), f64::INFINITY);
    // the margins still exist (the scan stops short of π/Ts); the closed loop
    // z^2 + 0.5 z + 0.5 has |z|^2 = 0.5: stable
    let m = stability_margins(&g).expect("margins");
    assert_eq!(m.stable, Some(true));
    let ss = g.to_state_space().expect("ss");
    assert_eq!(peak_gain(&ss).expect("peak").value, f64::INFINITY);
}

#[test]
fn discrete_and_continuous_models_never_meet() {
    let pd = TransferFunction::new_discrete(&[0.5], &[1.0, -0.5], 0.1).expect("tf");
    let c = TransferFunction::new(&[1.0], &[1.0, 1.0]).expect("tf");
    let e = sensitivity(&pd, &c).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, Error::TimeDomainMismatch { .. }), "{e}");
    assert!(
        msg.contains("discrete-time") && msg.contains("continuous-time"),
        "{msg}"
    );
    // two sample times
    let pd2 = TransferFunction::new_discrete(&[0.5], &[1.0, -0.5], 0.2).expect("tf");
    assert!(matches!(
        sensitivity(&pd, &pd2),
        Err(Error::TimeDomainMismatch { .. })
    ));
    // a delay model cannot hold a discrete model with delays, and a discrete one (no delays)
    // does not meet a continuous delayed one
    assert!(DelayedSystem::from_transfer_function(&pd, 0.1, 0.0).is_err());
    let dd = DelayedSystem::from(pd.to_state_space().expect("ss"));
    let dc = DelayedSystem::from_transfer_function(&c, 0.1, 0.0).expect("delayed");
    let e = sensitivity(&dd, &dc).unwrap_err();
    assert!(matches!(e, Error::TimeDomainMismatch { .. }), "{e}");
    // the discrete delay model without delays is analysed as the discrete model it is
    let m1 = stability_margins(&dd).expect("margins");
    let m2 = stability_margins(&pd).expect("margins");
    assert_eq!(m1.stable, m2.stable);
    assert_close(m1.stability_margin, m2.stability_margin, 1e-12, "sm");
}

#[test]
fn discrete_sensitivity_peaks_at_the_stability_margin() {
    // Ms = ‖S‖∞ = 1 / min |1 + L(e^{jωTs})|: the level-set peak against the margins' minimum
    for case in discrete("loops") {
        let name = case["name"].as_str().unwrap_or("?");
        if case["exact"]["stable"] != true {
            continue;
        }
        let l = loop_tf(case);
        let s = sensitivity(&l, &TransferFunction::gain(1.0)).expect("S");
        assert_eq!(s.domain(), l.domain(), "{name}");
        let p = hinf_norm(&s).expect("hinf");
        assert_close(
            p.value,
            1.0 / f(&case["exact"]["sm"]),
            HINF,
            &format!("{name} Ms"),
        );
        assert_close(
            p.frequency,
            f(&case["exact"]["wms"]),
            STATIONARY_W,
            &format!("{name} Ms frequency"),
        );
    }
}
