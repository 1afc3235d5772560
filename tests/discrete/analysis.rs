//! Discrete analysis: poles in z, damping and natural frequency through `ln z / Ts`, the dc
//! gain at z = 1, the frequency response on `z = e^{jωTs}`, stability inside the unit circle
//! — against python-control's values for the zero-order-hold models of the reference data
//! (the dc gain against the continuous model's, which the hold keeps), against the continuous
//! model they sample, and in closed form; exact discrete delays.

use super::data::{continuous, cplx, each_case, f, vec_f};
use dynsys::analysis::damp_discrete;
use dynsys::prelude::*;
use serde_json::Value;

/// Sampled-model analysis against python-control (LAPACK eigenvalues and solves against
/// dynsys's): 1e-10 relative. Eigenvalues of `e^{A Ts}` near `z = 1` are good to about
/// `ε ‖Φ‖ / separation`; ln z / Ts divides by `|ln z|`, as small as 1e-5 for the stiff system
/// at its fast rate, which costs up to five digits in ω_n of its slow pole: ω_n and ζ are
/// compared to 1e-10 relative to `max(ω_n, 1e-4 / Ts)`. Measured: see the printed maxima.
const ANALYSIS_TOL: f64 = 1e-10;

/// Frequency-response values far below the channel's largest (the sixth-order model's
/// `|G|` falls to 2e-7 of its peak towards Nyquist at its fast rate) are the small difference
/// of terms of the peak's size in `C (zI − Φ)⁻¹ Γ`, so they carry the rounding of those
/// terms, a few ulp of the peak: errors are measured relative to `max(|G|, 1e-4 · max_ω |G|)`
/// (at the tolerance, 1e-14 of the peak absolute). Measured there: 2e-16 of the peak.
const FREQ_FLOOR: f64 = 1e-4;

/// Poles of each sampled model compared through their characteristic polynomial (a triple
/// pole is resolved to `ε^{1/3}` by any eigenvalue solver, its polynomial to rounding):
/// 1e-12 normwise relative.
const CHARPOLY_TOL: f64 = 1e-12;

fn poles_of(v: &Value) -> Vec<Complex64> {
    v.as_array().unwrap().iter().map(cplx).collect()
}

/// Smallest distance between two poles (0 for repeated poles).
fn separation(p: &[Complex64]) -> f64 {
    let mut s = f64::INFINITY;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            s = s.min((p[i] - p[j]).norm());
        }
    }
    s
}

#[test]
fn zero_order_hold_models_match_python_control_analysis() {
    let (mut w_poly, mut w_damp, mut w_freq) = (0.0f64, 0.0f64, 0.0f64);
    let (mut w_dc, mut w_dc_control, mut w_freq_control) = (0.0f64, 0.0f64, 0.0f64);
    each_case(|s, case| {
        let ts = f(&case["ts"]);
        let at = format!("{} Ts = {ts:e}", s["name"]);
        let d = continuous(s).c2d(ts, C2d::Zoh).unwrap();
        let an = &case["analysis"];
        // poles, by their polynomial
        let ours = d.poles().unwrap();
        let theirs = poles_of(&an["poles"]);
        let pa = Poly::from_roots(&ours).unwrap();
        let pb = Poly::from_roots(&theirs).unwrap();
        let e = super::data::normwise(pa.coeffs(), pb.coeffs());
        assert!(e <= CHARPOLY_TOL, "{at}: poles {e:e}");
        w_poly = w_poly.max(e);
        // damping through ln z / Ts, where the poles are simple (a repeated pole is split
        // by rounding into a cluster 1e-5 wide, differently by each solver)
        if separation(&theirs) > 1e-3 {
            let info = d.damp().unwrap();
            let (wn, zeta) = (vec_f(&an["wn"]), vec_f(&an["zeta"]));
            for (k, pi) in info.iter().enumerate() {
                let scale = wn[k].max(1e-4 / ts);
                let e = (pi.wn - wn[k]).abs() / scale;
                assert!(e <= ANALYSIS_TOL, "{at}: wn[{k}] {} vs {}", pi.wn, wn[k]);
                w_damp = w_damp.max(e);
                if zeta[k].is_finite() {
                    let e = (pi.zeta - zeta[k]).abs() * wn[k] / scale;
                    assert!(
                        e <= ANALYSIS_TOL,
                        "{at}: zeta[{k}] {} vs {}",
                        pi.zeta,
                        zeta[k]
                    );
                } else {
                    assert!(pi.zeta.is_nan(), "{at}: zeta[{k}] {} (integrator)", pi.zeta);
                }
            }
        }
        // dc gain at z = 1: the hold keeps the dc gain, so the continuous model's is the
        // reference (python-control solves (I − Φ) x = Γ unbalanced: 2.6e-9 off on the badly
        // scaled system, 1.6e-4 on the dc motor's current, whose I − Φ is singular)
        let g = d.dc_gain().unwrap();
        let g_cont = continuous(s).dc_gain().unwrap();
        for (i, row) in an["dc_gain"].as_array().unwrap().iter().enumerate() {
            for (j, v) in row.as_array().unwrap().iter().enumerate() {
                let (want, got) = (g_cont[(i, j)], g[(i, j)]);
                if want.is_finite() {
                    let e = (got - want).abs() / want.abs().max(1.0);
                    assert!(
                        e <= ANALYSIS_TOL,
                        "{at}: dc gain ({i}, {j}) {got} vs {want}"
                    );
                    w_dc = w_dc.max(e);
                    let pc = f(v);
                    if pc.is_finite() {
                        w_dc_control = w_dc_control.max((pc - want).abs() / want.abs().max(1.0));
                    }
                } else {
                    assert_eq!(got, want, "{at}: dc gain ({i}, {j})");
                }
            }
        }
        // frequency response on the unit circle up to Nyquist, against 40 digits
        // (python-control's, from the unbalanced realisation, is printed)
        let w = vec_f(&an["w"]);
        let fr = d.freq_response(&w);
        let theirs = &an["freq"];
        for (i, per_in) in an["freq_mp"].as_array().unwrap().iter().enumerate() {
            for (j, vals) in per_in.as_array().unwrap().iter().enumerate() {
                let want: Vec<Complex64> = vals.as_array().unwrap().iter().map(cplx).collect();
                let peak = want.iter().fold(0.0f64, |m, g| m.max(g.norm()));
                if peak == 0.0 {
                    continue;
                }
                for (k, want) in want.iter().enumerate() {
                    let floor = want.norm().max(FREQ_FLOOR * peak);
                    let e = (fr[k][(i, j)] - want).norm() / floor;
                    assert!(
                        e <= ANALYSIS_TOL,
                        "{at}: G(e^jwTs) ({i},{j}) w = {}: {e:e}",
                        w[k]
                    );
                    w_freq = w_freq.max(e);
                    let pc = cplx(&theirs[i][j][k]);
                    w_freq_control = w_freq_control.max((pc - want).norm() / floor);
                }
            }
        }
        assert_eq!(
            d.is_stable().unwrap(),
            an["stable"].as_bool().unwrap(),
            "{at}"
        );
    });
    println!(
        "analysis vs python-control: poles {w_poly:.1e}, damp {w_damp:.1e}; freq response vs \
         40 digits {w_freq:.1e} (python-control's {w_freq_control:.1e}); dc gain vs the \
         continuous model's {w_dc:.1e} (python-control's {w_dc_control:.1e})"
    );
}

/// A zero-order-hold model's poles are `e^{p Ts}` of the continuous ones, so `damp` through
/// `ln z / Ts` gives back the continuous ω_n and ζ — the chapter's fin servo loop (4-S-3,
/// 4-S-4) at 1 kHz.
#[test]
fn sampled_damping_is_the_continuous_damping() {
    // fin servo closed loop with La neglected, K = 1: s² + 361.2 s + 4500 (4-S-5)
    for k in [1.0, 100.0] {
        let cl = TransferFunction::new(&[4500.0 * k], &[1.0, 361.2, 4500.0 * k]).unwrap();
        let d = cl.c2d(1e-3, C2d::Zoh).unwrap();
        let (wn, zeta) = ((4500.0 * k).sqrt(), 2.692 / k.sqrt());
        for p in d.damp().unwrap() {
            let cont = cl.damp().unwrap();
            assert!(
                cont.iter()
                    .any(|c| (c.wn - p.wn).abs() < 1e-9 * c.wn && (c.zeta - p.zeta).abs() < 1e-9)
            );
            if k == 100.0 {
                // an underdamped pair: both poles carry the pair's ω_n and ζ
                assert!((p.wn - wn).abs() < 1e-9 * wn, "wn {}", p.wn);
                assert!((p.zeta - zeta).abs() < 1e-3, "zeta {}", p.zeta);
            }
        }
        assert!(d.is_stable().unwrap());
    }
    // the free function: a pair sampled at Ts
    let ts = 0.05;
    let s = Complex64::new(-3.0, 4.0);
    let info = damp_discrete(&[(s * ts).exp()], ts);
    assert!((info[0].wn - 5.0).abs() < 1e-13 && (info[0].zeta - 0.6).abs() < 1e-13);
    assert!((info[0].time_constant - 1.0 / 3.0).abs() < 1e-13);
    // python-control's conventions at z = 0 and z = 1
    let edge = damp_discrete(&[Complex64::new(0.0, 0.0), Complex64::new(1.0, 0.0)], ts);
    assert!(edge[0].wn.is_infinite() && edge[0].zeta.is_nan() && edge[0].time_constant == 0.0);
    assert!(edge[1].wn == 0.0 && edge[1].zeta.is_nan());
    // a negative real pole samples a pole at the Nyquist frequency
    let neg = damp_discrete(&[Complex64::new(-0.5, 0.0)], ts);
    let want = Complex64::new(0.5f64.ln(), std::f64::consts::PI) / ts;
    assert!((neg[0].wn - want.norm()).abs() < 1e-12 * want.norm());
}

#[test]
fn discrete_dc_gain_and_stability_in_closed_form() {
    let ts = 0.1;
    // 0.5 / (z - 0.5): G(1) = 1; a discrete integrator Ts / (z - 1): +inf from z -> 1+
    let g = TransferFunction::new_discrete(&[0.5], &[1.0, -0.5], ts).unwrap();
    assert_eq!(g.dc_gain(), 1.0);
    assert!(g.is_stable().unwrap());
    let int = TransferFunction::new_discrete(&[ts], &[1.0, -1.0], ts).unwrap();
    assert_eq!(int.dc_gain(), f64::INFINITY);
    assert_eq!((-&int).dc_gain(), f64::NEG_INFINITY);
    assert!(!int.is_stable().unwrap());
    // (z - 1) / (z - 1)(z - 0.5): the common factor z - 1 cancels in the limit, 1 / 0.5
    let c = TransferFunction::new_discrete(&[1.0, -1.0], &[1.0, -1.5, 0.5], ts).unwrap();
    assert!((c.dc_gain() - 2.0).abs() < 1e-15);
    // a pole at z = -1.2 is outside the unit circle although its real part is negative
    let u = TransferFunction::new_discrete(&[1.0], &[1.0, 1.2], ts).unwrap();
    assert!(!u.is_stable().unwrap());
    assert!(!u.to_state_space().unwrap().is_stable().unwrap());
    // state space: the sampled dc motor keeps its speed gain Ki / (Ra Bm + Ki Kb) at z = 1
    let motor = dynsys::models::dc_motor::DcMotor::default();
    let p = motor.params();
    let want = p.ki / (p.ra * p.bm + p.ki * p.kb);
    let d = motor.voltage_to_speed().c2d(1e-3, C2d::Zoh).unwrap();
    assert!((d.dc_gain().unwrap()[(0, 0)] - want).abs() < 1e-10 * want);
    // and its angle has the sampled integrator: infinite gain, as the continuous one
    let a = motor.voltage_to_angle().c2d(1e-3, C2d::Zoh).unwrap();
    assert_eq!(a.dc_gain().unwrap()[(0, 0)], f64::INFINITY);
    // time constants of real poles 0 < z < 1: −Ts / ln z, those of the continuous model
    let lag = TransferFunction::new(&[1.0], &[0.2, 1.0]).unwrap();
    let tc = lag.c2d(0.01, C2d::Zoh).unwrap().time_constants().unwrap();
    assert!((tc[0] - 0.2).abs() < 1e-13, "{tc:?}");
}

/// `z^{-k}` is exact in discrete time: a pure delay of k samples, with the phase `−k ω Ts`
/// at every frequency, and its step response the step k samples later.
#[test]
fn discrete_delays_are_exact() {
    let ts = 0.01;
    for k in [1usize, 3, 7] {
        let d = TransferFunction::delay_samples(k, ts).unwrap();
        let ss = StateSpace::delay_samples(k, 2, ts).unwrap();
        assert_eq!(ss.n_states(), 2 * k);
        for w in [1.0, 50.0, 300.0] {
            let g = d.freq_response(&[w])[0];
            assert!((g.norm() - 1.0).abs() < 1e-14);
            let phase = (g / Complex64::from_polar(1.0, -(k as f64) * w * ts)).arg();
            assert!(phase.abs() < 1e-12, "k = {k}, w = {w}: {phase}");
            let m = ss.freq_response(&[w]).remove(0);
            assert!((m[(1, 1)] - g).norm() < 1e-13 && m[(0, 1)].norm() == 0.0);
        }
        let r = Rk4::new(1.0).unwrap().step_response(&ss, 1, 0.2).unwrap();
        for (n, &y) in r.output(1).iter().enumerate() {
            assert_eq!(y, if n >= k { 1.0 } else { 0.0 }, "k = {k}, sample {n}");
        }
        assert!(r.output(0).iter().all(|&y| y == 0.0));
        // a delay in series with a sampled plant: the plant's response k samples later
        let plant = TransferFunction::new(&[1.0], &[1.0, 1.0])
            .unwrap()
            .c2d(ts, C2d::Zoh)
            .unwrap();
        let late = plant.series(&d).unwrap().to_state_space().unwrap();
        let now = plant.to_state_space().unwrap();
        let sim = Rk4::new(1.0).unwrap();
        let (a, b) = (
            sim.step_response(&late, 0, 0.5).unwrap(),
            sim.step_response(&now, 0, 0.5).unwrap(),
        );
        for n in k..a.n_samples() {
            assert!((a.output(0)[n] - b.output(0)[n - k]).abs() < 1e-14);
        }
    }
    // a delay of no samples is the identity
    let id = StateSpace::delay_samples(0, 3, ts).unwrap();
    assert_eq!((id.n_states(), id.d()[(2, 2)]), (0, 1.0));
}

/// Discrete transfer functions print in z; evaluating and the frequency response agree with
/// the state-space form.
#[test]
fn discrete_transfer_functions_print_and_evaluate_in_z() {
    let z = TransferFunction::z(0.1).unwrap();
    let g = (&z - 0.5) / (&z * &z - 1.2 * &z + 0.5);
    assert_eq!(g.sample_time(), Some(0.1));
    let text = g.to_string();
    assert!(
        text.contains("z^2 - 1.2 z + 0.5") && !text.contains('s'),
        "{text}"
    );
    let ss = g.to_state_space().unwrap();
    assert_eq!(ss.sample_time(), Some(0.1));
    let w = [0.5, 3.0, 10.0, 31.0];
    let a = g.freq_response(&w);
    let b = ss.freq_response(&w);
    for k in 0..w.len() {
        let zk = Complex64::from_polar(1.0, w[k] * 0.1);
        let want = (zk - 0.5) / (zk * zk - 1.2 * zk + 0.5);
        assert!((a[k] - want).norm() < 1e-14 * want.norm());
        assert!((b[k][(0, 0)] - want).norm() < 1e-13 * want.norm());
    }
    assert!((g.eval(Complex64::new(1.0, 0.0)) - g.dc_gain()).norm() < 1e-15);
    assert!(ss.transfer_function(0, 0).unwrap().approx_eq(&g, 1e-14));
    assert_eq!(
        g.domain().nyquist_frequency(),
        Some(std::f64::consts::PI / 0.1)
    );
}
