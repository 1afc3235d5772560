//! c2d against python-control 0.10.2 / scipy 1.17 (`tests/data/discrete.json`, made by
//! `tests/data/gen_discrete.py`): 36 continuous systems — integrators up to the triple one,
//! complex and lightly damped pairs, an undamped oscillator, non-minimum phase, biproper and
//! unstable models, MIMO, stiff and badly scaled ones — each at two sample times, by every
//! method. Run with `--nocapture` to see the worst errors found per method.

use super::data::{continuous, each_case, matrices, monic, normwise, rel, vec_f};
use dynsys::prelude::*;
use serde_json::Value;

/// The accuracy target for sampled models against python-control: 1e-12 normwise
/// relative per matrix (and per coefficient vector). Measured: below 3e-15 for the matrices,
/// 9e-15 for the transfer functions against 40 digits (see the printed maxima): two
/// rounding-level implementations of the same formulas.
const TOL: f64 = 1e-12;

/// dynsys's zero-order hold against 40-digit values (mpmath): the balanced Padé exponential
/// is accurate to a few ulp normwise; 1e-13 leaves a margin of 250×. Measured: 4e-16 (scipy's
/// expm: 2.3e-15).
const EXACT_TOL: f64 = 1e-13;

/// The method of the data's name (`prewarp` at the case's frequency).
fn method(name: &str, case: &Value, alpha: f64) -> C2d {
    match name {
        "zoh" => C2d::Zoh,
        "foh" => C2d::Foh,
        "tustin" => C2d::Tustin,
        "prewarp" => C2d::TustinPrewarp {
            omega: case["prewarp"].as_f64().unwrap(),
        },
        "impulse" => C2d::Impulse,
        "euler" => C2d::ForwardEuler,
        "backward_diff" => C2d::BackwardEuler,
        "gbt" => C2d::Gbt { alpha },
        "matched" => C2d::Matched,
        other => panic!("unknown method {other}"),
    }
}

fn alpha() -> f64 {
    super::data::data()["gbt_alpha"].as_f64().unwrap()
}

/// Worst errors per method, printed at the end of a test.
#[derive(Default)]
struct Worst(Vec<(String, f64, String)>);

impl Worst {
    fn see(&mut self, method: &str, e: f64, at: String) {
        match self.0.iter_mut().find(|w| w.0 == method) {
            Some(w) if e > w.1 => {
                w.1 = e;
                w.2 = at;
            }
            Some(_) => {}
            None => self.0.push((method.to_string(), e, at)),
        }
    }
    fn print(&self, what: &str) {
        for (m, e, at) in &self.0 {
            println!("{what} {m:<14} worst {e:.2e} ({at})");
        }
    }
}

/// The largest normwise relative error of the four matrices of a sampled model against the
/// reference; `D` relative to `max(‖D‖, ‖C‖ ‖B‖)`: the sampled `D` is `D + C X` with `X` of
/// `B`'s size (first-order hold, impulse invariance, the bilinear family), so it carries the
/// rounding of that product, `ε ‖C‖ ‖B‖`, however small it is itself (the sixth-order system
/// at its fast rate has `‖D‖ = 8e-7` against `‖C‖ ‖B‖ = 0.17`: relative to `‖D‖` alone,
/// scipy and dynsys differ by 2e-9 there).
fn model_error(ours: &[&DMatrix<f64>; 4], want: &[DMatrix<f64>; 4]) -> f64 {
    let scale = want[0].norm() + want[1].norm() + want[2].norm();
    let d_floor = want[2].norm() * want[1].norm();
    let e_d = (ours[3] - &want[3]).norm() / want[3].norm().max(d_floor).max(f64::MIN_POSITIVE);
    (0..3)
        .map(|k| rel(ours[k], &want[k], scale))
        .fold(e_d, f64::max)
}

#[test]
fn state_space_c2d_matches_python_control() {
    let mut worst = Worst::default();
    let mut count = 0;
    each_case(|s, case| {
        let g = continuous(s);
        let ts = case["ts"].as_f64().unwrap();
        for (name, want) in case["ss"].as_object().unwrap() {
            let got = g.c2d(ts, method(name, case, alpha()));
            let at = format!("{} Ts = {ts:e}", s["name"]);
            if want.get("error").is_some() {
                // scipy's "singular matrix": I − Ts A with a pole at s = 1 / Ts
                assert!(
                    matches!(got, Err(Error::Singular { .. })),
                    "{at} {name}: scipy failed, dynsys gave {got:?}"
                );
                continue;
            }
            let got = got.unwrap_or_else(|e| panic!("{at} {name}: {e}"));
            assert_eq!(got.sample_time(), Some(ts));
            let want = matrices(want);
            let ours = [got.a(), got.b(), got.c(), got.d()];
            let e = model_error(&ours, &want);
            worst.see(name, e, at.clone());
            assert!(e <= TOL, "{at} {name}: {e:e}");
            count += 1;
        }
    });
    worst.print("ss c2d");
    assert!(count >= 500, "{count} sampled models compared");
}

#[test]
fn zero_order_hold_against_forty_digits() {
    let (mut ours, mut scipy) = (0.0f64, 0.0f64);
    each_case(|s, case| {
        let g = continuous(s);
        let ts = case["ts"].as_f64().unwrap();
        let d = g.c2d(ts, C2d::Zoh).unwrap();
        let n = g.n_states();
        let m = g.n_inputs();
        let exact_a = super::data::matrix(&case["zoh_mp"]["a"], n, n);
        let exact_b = super::data::matrix(&case["zoh_mp"]["b"], n, m);
        let sc = matrices(&case["ss"]["zoh"]);
        let e = rel(d.a(), &exact_a, 1.0).max(rel(d.b(), &exact_b, 1.0));
        assert!(e <= EXACT_TOL, "{} Ts = {ts}: {e:e}", s["name"]);
        ours = ours.max(e);
        scipy = scipy.max(rel(&sc[0], &exact_a, 1.0).max(rel(&sc[1], &exact_b, 1.0)));
    });
    println!("zoh vs 40 digits: dynsys worst {ours:.2e}, scipy worst {scipy:.2e}");
}

/// Sampled transfer functions against the same sampling in 40-digit arithmetic (python-control's
/// own `tf.sample` goes through scipy's `ss2tf` and is off by up to 4e-6 on the stiff system:
/// printed, not asserted).
#[test]
fn transfer_function_c2d_matches_exact_coefficients() {
    let mut worst = Worst::default();
    let mut worst_control = Worst::default();
    each_case(|s, case| {
        if s.get("num").is_none() {
            return;
        }
        let g = TransferFunction::new(&vec_f(&s["num"]), &vec_f(&s["den"])).unwrap();
        let ts = case["ts"].as_f64().unwrap();
        for (name, want) in case["tf"].as_object().unwrap() {
            if name == "matched" {
                continue;
            }
            let at = format!("{} Ts = {ts:e}", s["name"]);
            let got = g
                .c2d(ts, method(name, case, alpha()))
                .unwrap_or_else(|e| panic!("{at} {name}: {e}"));
            assert_eq!(got.sample_time(), Some(ts));
            let (num, den) = monic(&got);
            let (nm, dm) = (vec_f(&want["num_mp"]), vec_f(&want["den_mp"]));
            let e = normwise(&num, &nm).max(normwise(&den, &dm));
            worst.see(name, e, at.clone());
            assert!(e <= TOL, "{at} {name}: {e:e}\n{got}");
            let ec = normwise(&vec_f(&want["num_control"]), &nm)
                .max(normwise(&vec_f(&want["den_control"]), &dm));
            worst_control.see(name, ec, at);
        }
    });
    worst.print("tf c2d, dynsys vs 40 digits");
    worst_control.print("tf c2d, python-control vs 40 digits");
}

#[test]
fn matched_matches_python_control() {
    let (mut worst, mut worst_control) = (0.0f64, 0.0f64);
    let mut count = 0;
    each_case(|s, case| {
        let Some(want) = case["tf"].get("matched") else {
            return;
        };
        let g = TransferFunction::new(&vec_f(&s["num"]), &vec_f(&s["den"])).unwrap();
        let ts = case["ts"].as_f64().unwrap();
        let got = g.c2d(ts, C2d::Matched).unwrap();
        let (num, den) = monic(&got);
        let e =
            normwise(&num, &vec_f(&want["num_mp"])).max(normwise(&den, &vec_f(&want["den_mp"])));
        assert!(e <= TOL, "{} Ts = {ts}: {e:e}\n{got}", s["name"]);
        worst = worst.max(e);
        // python-control itself, where its roots are accurate (all but the triple pole)
        let ec = normwise(&num, &vec_f(&want["num_control"]))
            .max(normwise(&den, &vec_f(&want["den_control"])));
        worst_control = worst_control.max(ec);
        if s["name"] != "triple_pole" {
            assert!(
                ec <= TOL,
                "{} Ts = {ts} vs python-control: {ec:e}",
                s["name"]
            );
        }
        count += 1;
        // and the state-space form of a SISO model maps the same transfer function
        let viass = g.to_state_space().unwrap().c2d(ts, C2d::Matched).unwrap();
        let back = viass.transfer_function(0, 0).unwrap();
        assert!(back.approx_eq(&got, 1e-10), "{} via ss", s["name"]);
    });
    println!(
        "matched: dynsys vs 40 digits worst {worst:.2e}, vs python-control {worst_control:.2e} \
         (its numpy roots of (s + 1)^3), over {count} cases"
    );
    assert!(count >= 20);
}

/// Where python-control's matched gain is NaN (poles or zeros at s = 0), dynsys matches the
/// low-frequency asymptote: `G(s) = s^{−k} G0(s)` becomes `((z − 1)/Ts)^{−k} Gd0(z)` with
/// `Gd0(1) = G0(0)`. Closed forms: `1/s → Ts / (z − 1)`, `1/(s(s + a)) →
/// k (z − 1)^{-1} / (z − e^{−a Ts})` with `k = Ts (1 − e^{−a Ts}) / a`, and the zero at the
/// origin of `s / (s² + 3 s + 2)`.
#[test]
fn matched_with_integrators_keeps_the_low_frequency_asymptote() {
    let ts = 0.1;
    let g = TransferFunction::integrator()
        .c2d(ts, C2d::Matched)
        .unwrap();
    let want = TransferFunction::new_discrete(&[ts], &[1.0, -1.0], ts).unwrap();
    assert!(g.approx_eq(&want, 1e-15), "{g}");
    let a: f64 = 2.0;
    let g = TransferFunction::new(&[1.0], &[1.0, a, 0.0])
        .unwrap()
        .c2d(ts, C2d::Matched)
        .unwrap();
    let p = (-a * ts).exp();
    let k = ts * (1.0 - p) / a;
    let want = TransferFunction::new_discrete(&[k], &[1.0, -(1.0 + p), p], ts).unwrap();
    assert!(g.approx_eq(&want, 1e-14), "{g}");
    // s / ((s + 1)(s + 2)) = s · G0 with G0(0) = 1/2: ((z − 1)/Ts) Gd0, Gd0(1) = 1/2
    let g = TransferFunction::new(&[1.0, 0.0], &[1.0, 3.0, 2.0])
        .unwrap()
        .c2d(ts, C2d::Matched)
        .unwrap();
    let (p1, p2) = ((-ts).exp(), (-2.0 * ts).exp());
    let k = 0.5 * (1.0 - p1) * (1.0 - p2) / ts;
    let want = TransferFunction::new_discrete(&[k, -k], &[1.0, -(p1 + p2), p1 * p2], ts).unwrap();
    assert!(g.approx_eq(&want, 1e-14), "{g}");
}
