//! Exact-delay simulation tests of `dynsys::delay` against independent references: closed-form
//! responses of first-order models with a delay, the method of steps worked by hand for a loop
//! with a delay, the undelayed RK4 run shifted, and convergence orders.

use dynsys::delay::{self, DelayedSystem};
use dynsys::prelude::*;

fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|e| format!("{e:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn first_order() -> TransferFunction {
    TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap() // 1 / (s + 1)
}

#[test]
fn delay_of_whole_steps_is_the_undelayed_run_shifted_to_the_bit() {
    let g = TransferFunction::new(&[2.0, 3.0], &[1.0, 0.8, 4.0]).unwrap();
    let ss = g.to_state_space().unwrap();
    let sim = Rk4::new(0.01).unwrap();
    let t_end = 3.0;
    let base = sim.step_response(&ss, 0, t_end).unwrap();
    let y0 = base.output(0);
    // grid: 300 steps of 0.01; the delays are whole numbers of steps
    for (ti, to) in [(0.37, 0.0), (0.0, 0.37), (0.2, 0.17), (3.5, 0.0)] {
        let sys = DelayedSystem::new(ss.clone(), ti, to).unwrap();
        let r = sim.step_response(&sys, 0, t_end).unwrap();
        assert_eq!(r.times(), base.times());
        let y = r.output(0);
        let j = ((ti + to) / 0.01f64).round() as usize;
        for k in 0..y.len() {
            let want = if k < j { 0.0 } else { y0[k - j] };
            assert_eq!(y[k], want, "(ti, to) = ({ti}, {to}), k = {k}");
        }
    }
}

#[test]
fn delay_between_nodes_is_within_the_interpolation_bound() {
    // y(t) = 1 − e^{−(t − Td)} for t >= Td; RK4 and the Hermite read-back are both O(h^4)
    let ss = first_order().to_state_space().unwrap();
    let td = 0.7234;
    let sys = DelayedSystem::new(ss, td, 0.0).unwrap();
    let mut errs = Vec::new();
    for h in [0.04, 0.02, 0.01] {
        let r = Rk4::new(h).unwrap().step_response(&sys, 0, 4.0).unwrap();
        let mut worst: f64 = 0.0;
        for (t, y) in r.times().iter().zip(r.output(0)) {
            let want = if *t < td {
                0.0
            } else {
                1.0 - (-(t - td)).exp()
            };
            worst = worst.max((y - want).abs());
        }
        errs.push(worst);
    }
    println!("open loop, Td between nodes: max errors {}", sci(&errs));
    // h^4 / 24 bounds the Hermite remainder of e^{−t} (max |y''''| = 1), RK4's error is smaller
    for (e, h) in errs.iter().zip([0.04f64, 0.02, 0.01]) {
        assert!(*e <= h.powi(4) / 24.0, "h = {h}: {e:e}");
    }
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order > 3.5, "order {order}");
    }
}

#[test]
fn input_and_output_delays_differ_from_a_non_zero_initial_state() {
    let ss = first_order().to_state_space().unwrap();
    let x0 = [0.5];
    let (t_end, h, td) = (3.0, 1e-3, 0.8);
    let sim = Rk4::new(h).unwrap();
    let step = |t: f64| if t >= 0.0 { 1.0 } else { 0.0 };
    let input_delayed = DelayedSystem::new(ss.clone(), td, 0.0).unwrap();
    let output_delayed = DelayedSystem::new(ss.clone(), 0.0, td).unwrap();
    let ri = sim
        .forced_response(&input_delayed, &step, &x0, t_end)
        .unwrap();
    let ro = sim
        .forced_response(&output_delayed, &step, &x0, t_end)
        .unwrap();
    for k in 0..ri.n_samples() {
        let t = ri.times()[k];
        let forced = |s: f64| if s < 0.0 { 0.0 } else { 1.0 - (-s).exp() };
        // input delay: the free response is seen at once
        let want_i = 0.5 * (-t).exp() + forced(t - td);
        // output delay: the output holds C x0 until To, then the whole response follows
        let want_o = if t < td {
            0.5
        } else {
            0.5 * (-(t - td)).exp() + forced(t - td)
        };
        assert!((ri.output(0)[k] - want_i).abs() < 1e-12, "t = {t}");
        assert!((ro.output(0)[k] - want_o).abs() < 1e-12, "t = {t}");
    }
}

#[test]
fn delay_longer_than_the_run_leaves_the_output_at_its_initial_value() {
    let ss = first_order().to_state_space().unwrap();
    let sim = Rk4::new(0.01).unwrap();
    let sys = DelayedSystem::new(ss.clone(), 2.0, 3.0).unwrap();
    let r = sim.step_response(&sys, 0, 1.0).unwrap();
    assert!(r.output(0).iter().all(|y| *y == 0.0));
    let sys = DelayedSystem::new(ss, 0.0, 5.0).unwrap();
    let step = |_t: f64| 1.0;
    let r = sim.forced_response(&sys, &step, &[0.25], 1.0).unwrap();
    assert!(r.output(0).iter().all(|y| *y == 0.25));
    // a loop whose delay exceeds the run: open-loop response of the forward path
    let lp =
        DelayedSystem::delayed_feedback(&first_order().to_state_space().unwrap(), 5.0).unwrap();
    let r = sim.step_response(&lp, 0, 2.0).unwrap();
    let last = *r.output(0).last().unwrap();
    assert!((last - (1.0 - (-2.0f64).exp())).abs() < 1e-9);
}

/// The chapter's remark after (4-224): behind a first-order Padé the step response starts in
/// the wrong direction. For 1/(τ s + 1) · (1 − Td s/2)/(1 + Td s/2), with a = 1/τ, b = 2/Td:
/// y(t) = 1 − (a + b)/(b − a) e^{−a t} + 2a/(b − a) e^{−b t}, least at
/// t* = ln(2b/(a + b)) / (b − a).
#[test]
fn pade_1_undershoot_and_the_exact_delay_that_has_none() {
    let (tau, td) = (1.0f64, 0.5f64);
    let (a, b) = (1.0 / tau, 2.0 / td);
    let t_star = (2.0 * b / (a + b)).ln() / (b - a);
    let y_min =
        1.0 - (a + b) / (b - a) * (-a * t_star).exp() + 2.0 * a / (b - a) * (-b * t_star).exp();
    let g = TransferFunction::new(&[1.0], &[tau, 1.0]).unwrap();
    let sys = DelayedSystem::from_transfer_function(&g, td, 0.0).unwrap();
    let sim = Rk4::new(1e-4).unwrap();
    let approx = sim.step_response(&sys.pade(1).unwrap(), 0, 5.0).unwrap();
    let (k_min, &got) = approx
        .output(0)
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .unwrap();
    println!(
        "Padé(1) undershoot {:.6} % at t = {:.4} s (closed form {:.6} % at {t_star:.4} s)",
        -100.0 * got,
        approx.times()[k_min],
        -100.0 * y_min
    );
    assert!((got - y_min).abs() < 1e-8, "{got} vs {y_min}");
    assert!((approx.times()[k_min] - t_star).abs() < 2e-4);
    // the exact delay: exactly 0 until Td, never negative
    let exact = sim.step_response(&sys, 0, 5.0).unwrap();
    for (t, y) in exact.times().iter().zip(exact.output(0)) {
        if *t < td {
            assert_eq!(*y, 0.0);
        }
        assert!(*y >= 0.0);
    }
    // the same figures with step_info (percent of the final value)
    let info = approx.step_info().unwrap();
    println!(
        "step_info: Padé(1) undershoot {:.6} %, exact undershoot {} %",
        info.undershoot,
        exact.step_info().unwrap().undershoot
    );
    assert!((info.undershoot + 100.0 * y_min / info.steady_state).abs() < 1e-6);
    let ex = exact.step_info().unwrap();
    assert_eq!(ex.undershoot, 0.0);
    // a delay shifts the response: rise time (10-90 %) ln 9 as without it, settling (2 %)
    // Td + ln 50 (closed forms of 1 − e^{−(t − Td)}; the final value is e^{−4.5} short of 1)
    let opts = dynsys::sim::StepInfoOptions::default();
    let ex = exact.step_info_with(0, Some(1.0), &opts).unwrap();
    assert!((ex.rise_time - 9f64.ln()).abs() < 1e-6, "{}", ex.rise_time);
    assert!(
        (ex.settling_time - (td + 50f64.ln())).abs() < 1e-6,
        "{}",
        ex.settling_time
    );
    assert_eq!(ex.overshoot, 0.0);
    assert!(exact.step_info_with(1, None, &opts).is_err());
    // higher orders: smaller undershoot, in order
    let mut last = -y_min;
    for n in [2, 3, 4, 8] {
        let r = sim.step_response(&sys.pade(n).unwrap(), 0, 5.0).unwrap();
        let us = -r.output(0).iter().copied().fold(f64::INFINITY, f64::min);
        println!("Padé({n}) undershoot {:.4} %", 100.0 * us);
        assert!(us > 0.0 && us < last, "n = {n}: {us}");
        last = us;
    }
}

#[test]
fn approximation_frequency_response_approaches_the_delay() {
    let g = TransferFunction::new(&[3.0], &[1.0, 2.0, 3.0]).unwrap();
    let sys = DelayedSystem::from_transfer_function(&g, 0.3, 0.2).unwrap();
    let w = Complex64::new(0.0, 2.0);
    let exact = sys.eval(w)[(0, 0)];
    assert!((exact - g.eval(w) * (-w * 0.5).exp()).norm() < 1e-15);
    let mut last = f64::INFINITY;
    for n in 1..=6 {
        let e = (sys.pade(n).unwrap().eval(w)[(0, 0)] - exact).norm();
        assert!(e < last, "n = {n}");
        last = e;
    }
    assert!(last < 1e-8);
    assert_eq!(sys.pade(3).unwrap().n_states(), 2 + 3 + 3);
    assert_eq!(sys.pade(0).unwrap(), g.to_state_space().unwrap());
}

/// Plant K/(s + 1), delay Td in the loop, unity feedback: dy/dt = −y + K (1 − y(t − Td)).
/// Method of steps by hand: y = K (1 − e^{−t}) on [0, Td], and on [Td, 2 Td]
/// y = K (1 − K) + (K² (t − Td) + K (K − e^{−Td})) e^{−(t − Td)}.
fn loop_by_hand(k: f64, td: f64, t: f64) -> f64 {
    if t <= td {
        k * (1.0 - (-t).exp())
    } else {
        k * (1.0 - k) + (k * k * (t - td) + k * (k - (-td).exp())) * (-(t - td)).exp()
    }
}

#[test]
fn loop_converges_at_fourth_order_when_the_delay_is_whole_steps() {
    let (k, td) = (0.8, 1.0);
    let lp = DelayedSystem::delayed_feedback(
        &TransferFunction::new(&[k], &[1.0, 1.0])
            .unwrap()
            .to_state_space()
            .unwrap(),
        td,
    )
    .unwrap();
    let mut errs = Vec::new();
    for h in [0.1, 0.05, 0.025, 0.0125] {
        let r = Rk4::new(h).unwrap().step_response(&lp, 0, 2.0).unwrap();
        let worst = r
            .times()
            .iter()
            .zip(r.output(0))
            .map(|(t, y)| (y - loop_by_hand(k, td, *t)).abs())
            .fold(0.0f64, f64::max);
        errs.push(worst);
    }
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!(
        "loop, Td = 10..80 h: errors {}, orders {orders:.3?}",
        sci(&errs)
    );
    for o in &orders {
        assert!((3.8..=4.2).contains(o), "order {o}");
    }
}

#[test]
fn loop_between_nodes_is_fourth_order_too() {
    let (k, td) = (0.8, 0.93);
    let lp = DelayedSystem::delayed_feedback(
        &TransferFunction::new(&[k], &[1.0, 1.0])
            .unwrap()
            .to_state_space()
            .unwrap(),
        td,
    )
    .unwrap();
    // t_end = 1.8 with h = 1.8 / n: Td / h = 0.5167 n is never whole
    let t_end = 1.8;
    let mut errs = Vec::new();
    for n in [36, 72, 144, 288] {
        let r = Rk4::new(t_end / n as f64)
            .unwrap()
            .step_response(&lp, 0, t_end)
            .unwrap();
        errs.push((r.output(0).last().unwrap() - loop_by_hand(k, td, t_end)).abs());
    }
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!(
        "loop, step, Td between nodes: errors {}, orders {orders:.3?}",
        sci(&errs)
    );
    // integrated on a grid aligned with Td (so the kink of y(t − Td) at t = Td is a node)
    // and read back by Hermite interpolation: O(h^4), though not a clean power law, since the
    // read-back position within a step changes with h; so check the bound and the overall rate
    for (e, n) in errs.iter().zip([36, 72, 144, 288]) {
        let h = t_end / n as f64;
        assert!(*e <= 5e-3 * h.powi(4), "n = {n}: {e:e}");
    }
    // the rate over the halvings whose errors stand clear of rounding (the finest is at a few
    // ulp of y ≈ 0.2, where the rate says nothing)
    let clear: Vec<f64> = errs.iter().copied().take_while(|e| *e > 1e-14).collect();
    let overall = (clear[0] / clear[clear.len() - 1]).log2() / (clear.len() - 1) as f64;
    assert!(clear.len() >= 3, "{}", sci(&errs));
    assert!((3.6..=4.6).contains(&overall), "overall order {overall}");
    // a reference that starts smoothly (r = sin^4 t: r, r', r'', r''' vanish at 0) has no kink
    let r_smooth = |t: f64| if t <= 0.0 { 0.0 } else { t.sin().powi(4) };
    let t_end = 4.0;
    let runs = |lp: &DelayedSystem| -> Vec<f64> {
        [50, 100, 200, 400]
            .iter()
            .map(|&n| {
                let r = Rk4::new(t_end / n as f64)
                    .unwrap()
                    .forced_response(lp, &r_smooth, &[0.0], t_end)
                    .unwrap();
                *r.output(0).last().unwrap()
            })
            .collect()
    };
    // Td = 0.93 is a whole number of steps of 0.01 = h / r for every one of these h (r = 8, 4,
    // 2, 1): all four runs integrate on that same inner grid and agree to the bit
    let ys = runs(&lp);
    assert!(ys.windows(2).all(|w| w[0] == w[1]), "{ys:?}");
    // Td = 0.9317 is a whole number of no refinement up to 64: integrated on a grid aligned
    // with Td and read back by Hermite interpolation
    let lp2 = DelayedSystem::delayed_feedback(
        &TransferFunction::new(&[k], &[1.0, 1.0])
            .unwrap()
            .to_state_space()
            .unwrap(),
        0.9317,
    )
    .unwrap();
    let ys = runs(&lp2);
    let d: Vec<f64> = ys.windows(2).map(|w| (w[0] - w[1]).abs()).collect();
    let orders: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("loop, smooth reference, Td between nodes: Richardson orders {orders:.3?}");
    // the same read-back effect: judge the rate over the two halvings together
    let overall = (d[0] / d[2]).log2() / 2.0;
    assert!((3.6..=4.6).contains(&overall), "overall order {overall}");
}

#[test]
fn pade_loops_of_rising_order_approach_the_exact_loop() {
    // mixing tank (4-218): concentration lag 1/(2 s + 1), measured 4 in downstream of a 4 in/s
    // flow (Td = 1 s), PI controller 0.8 (1 + 1 / (2 s))
    let td = delay::transport_lag(4.0, 4.0).unwrap();
    let plant = TransferFunction::new(&[1.0], &[2.0, 1.0]).unwrap();
    let pi = TransferFunction::new(&[0.8, 0.4], &[1.0, 0.0]).unwrap();
    let lp =
        DelayedSystem::delayed_feedback(&plant.series(&pi).unwrap().to_state_space().unwrap(), td)
            .unwrap();
    let (h, t_end) = (1e-3, 20.0);
    let sim = Rk4::new(h).unwrap();
    let exact = sim.step_response(&lp, 0, t_end).unwrap();
    // the exact run itself is converged far below the Padé errors (h^4 ~ 1e-12)
    let coarse = Rk4::new(2.0 * h)
        .unwrap()
        .step_response(&lp, 0, t_end)
        .unwrap();
    let self_err = (coarse.output(0).last().unwrap() - exact.output(0).last().unwrap()).abs();
    assert!(self_err < 1e-11, "{self_err:e}");
    assert!(
        (exact.output(0).last().unwrap() - 1.0).abs() < 1e-3,
        "integral action"
    );
    let mut last = f64::INFINITY;
    for n in [1, 2, 4, 8] {
        let cl = lp.pade(n).unwrap();
        let r = sim.step_response(&cl, 0, t_end).unwrap();
        let e = r
            .output(0)
            .iter()
            .zip(exact.output(0))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f64, f64::max);
        println!("Padé({n}) loop: max |y − y_exact| = {e:.3e}");
        assert!(e < last, "n = {n}: {e:e} !< {last:e}");
        last = e;
    }
    assert!(last < 1e-2);
}

#[test]
fn a_delayed_static_gain_is_the_input_shifted() {
    let gain = StateSpace::from_gain(DMatrix::from_element(1, 1, 2.0)).unwrap();
    let sim = Rk4::new(0.1).unwrap();
    for td in [0.3, 0.25] {
        let sys = DelayedSystem::new(gain.clone(), td, 0.0).unwrap();
        let r = sim.step_response(&sys, 0, 1.0).unwrap();
        for (t, y) in r.times().iter().zip(r.output(0)) {
            let want = if *t + 1e-12 >= td { 2.0 } else { 0.0 };
            assert_eq!(*y, want, "td = {td}, t = {t}");
        }
    }
}

#[test]
fn loop_step_may_exceed_the_delay() {
    // h = 0.1 > Td = 0.03: integrated internally with steps of 0.03, sampled every 0.1
    let (k, td) = (0.8, 0.03);
    let g = TransferFunction::new(&[k], &[1.0, 1.0]).unwrap();
    let lp = DelayedSystem::delayed_feedback(&g.to_state_space().unwrap(), td).unwrap();
    let r = Rk4::new(0.1).unwrap().step_response(&lp, 0, 0.06).unwrap();
    assert_eq!(r.times(), &[0.0, 0.06]);
    let want = loop_by_hand(k, td, 0.06);
    assert!(
        (r.output(0)[1] - want).abs() < 1e-9,
        "{} vs {want}",
        r.output(0)[1]
    );
}

#[test]
fn zero_delay_loop_is_the_ordinary_closed_loop() {
    let g = TransferFunction::new(&[2.0], &[1.0, 3.0, 0.0]).unwrap();
    let lp = DelayedSystem::delayed_feedback(&g.to_state_space().unwrap(), 0.0).unwrap();
    let sim = Rk4::new(0.01).unwrap();
    let r = sim.step_response(&lp, 0, 2.0).unwrap();
    let cl = g.feedback(&TransferFunction::gain(1.0)).unwrap();
    let want = sim
        .step_response(&cl.to_state_space().unwrap(), 0, 2.0)
        .unwrap();
    for (a, b) in r.output(0).iter().zip(want.output(0)) {
        assert!((a - b).abs() < 1e-12);
    }
    assert_eq!(lp.pade(3).unwrap().n_states(), 2);
}

#[test]
fn bad_input_is_an_error() {
    let ss = first_order().to_state_space().unwrap();
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let e = DelayedSystem::new(ss.clone(), bad, 0.0).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidParameter { name, .. } if name == "input delay"),
            "{e}"
        );
        let e = DelayedSystem::new(ss.clone(), 0.0, bad).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidParameter { name, .. } if name == "output delay"),
            "{e}"
        );
        let e = DelayedSystem::delayed_feedback(&ss.clone(), bad).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidParameter { name, .. } if name == "loop delay Td"),
            "{e}"
        );
    }
    // improper transfer functions have no state-space form
    let improper = TransferFunction::new(&[1.0, 0.0], &[1.0]).unwrap();
    assert!(matches!(
        DelayedSystem::from_transfer_function(&improper, 0.1, 0.0),
        Err(Error::Improper { .. })
    ));
    // a loop needs a square forward model; a direct feedthrough is fine (the delay breaks the
    // algebraic loop): G / (1 + G e^{-0.1 s}) exactly
    let biproper = TransferFunction::new(&[1.0, 2.0], &[1.0, 3.0]).unwrap();
    let lp = DelayedSystem::delayed_feedback(&biproper.to_state_space().unwrap(), 0.1).unwrap();
    let s = Complex64::new(0.0, 3.0);
    let g = biproper.eval(s);
    let want = g / (1.0 + g * (-0.1 * s).exp());
    assert!((lp.eval(s)[(0, 0)] - want).norm() < 1e-14);
    let two_in = ss.select_inputs(&[0, 0]).unwrap();
    assert!(matches!(
        DelayedSystem::delayed_feedback(&two_in, 0.1),
        Err(Error::DimensionMismatch { .. })
    ));
    // a delay so short that a grid aligned with it would be enormous
    let lp = DelayedSystem::delayed_feedback(&ss.clone(), 1e-12).unwrap();
    let e = Rk4::new(0.1)
        .unwrap()
        .step_response(&lp, 0, 1.0)
        .unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { name, .. } if name == "shortest delay"),
        "{e}"
    );
    let lp = DelayedSystem::delayed_feedback(&ss.clone(), 0.05).unwrap();
    // sizes of x0 and of the input
    let sys = DelayedSystem::new(ss.clone(), 0.1, 0.0).unwrap();
    let sim = Rk4::new(0.01).unwrap();
    let step = |_t: f64| 1.0;
    assert!(matches!(
        sim.forced_response(&sys, &step, &[0.0, 0.0], 1.0),
        Err(Error::LengthMismatch { .. })
    ));
    assert!(matches!(
        sim.forced_response(&sys, &dynsys::sim::Zero(2), &[0.0], 1.0),
        Err(Error::LengthMismatch { .. })
    ));
    assert!(matches!(
        sim.forced_response(&lp, &step, &[f64::NAN], 1.0),
        Err(Error::NonFinite { .. })
    ));
    assert!(sim.step_response(&sys, 0, -1.0).is_err());
    assert!(
        sim.step_response(
            &DelayedSystem::delayed_feedback(&ss, 0.5).unwrap(),
            0,
            f64::NAN
        )
        .is_err()
    );
}

#[test]
fn zero_delays_reproduce_the_plain_simulation() {
    let g = TransferFunction::new(&[1.0, 2.0, 3.0], &[1.0, 0.5, 4.0, 1.0]).unwrap();
    let ss = g.to_state_space().unwrap();
    let sim = Rk4::new(0.005).unwrap();
    let u = |t: f64| (3.0 * t).sin();
    let x0 = [0.1, -0.2, 0.3];
    let want = sim.forced_response(&ss, &u, &x0, 2.0).unwrap();
    let got = sim
        .forced_response(&DelayedSystem::new(ss, 0.0, 0.0).unwrap(), &u, &x0, 2.0)
        .unwrap();
    for (a, b) in got.output(0).iter().zip(want.output(0)) {
        assert!((a - b).abs() <= 1e-14 * b.abs().max(1.0), "{a} vs {b}");
    }
    for i in 0..3 {
        for (a, b) in got.state(i).iter().zip(want.state(i)) {
            assert!((a - b).abs() <= 1e-14 * b.abs().max(1.0));
        }
    }
}

/// The first-order loop K/(s + 1) with a delay τ1 in the forward path and τ2 in the feedback
/// path: around a SISO loop delays add up, so from rest under a unit step it is the loop with
/// the one delay D = τ1 + τ2 in its feedback path, shifted by τ1 — `loop_by_hand(K, D, t − τ1)`
/// (0 before τ1), worked by the method of steps up to t − τ1 = 2 D.
fn two_delay_loop_by_hand(k: f64, t1: f64, t2: f64, t: f64) -> f64 {
    if t < t1 {
        0.0
    } else {
        loop_by_hand(k, t1 + t2, t - t1)
    }
}

fn first_order_gain(k: f64) -> DelayedSystem {
    DelayedSystem::from(
        TransferFunction::new(&[k], &[1.0, 1.0])
            .unwrap()
            .to_state_space()
            .unwrap(),
    )
}

#[test]
fn a_delay_in_the_forward_path_of_a_loop_simulates_exactly() {
    let (k, td) = (0.8, 0.5);
    let forward = DelayedSystem::pure_delay(td, 1)
        .unwrap()
        .series(&first_order_gain(k))
        .unwrap();
    let unity =
        DelayedSystem::from(StateSpace::from_gain(DMatrix::from_element(1, 1, 1.0)).unwrap());
    let cl = forward.feedback(&unity).unwrap();
    assert_eq!(cl.delays(), &[td][..]);
    let t_end = 3.0 * td; // the hand solution holds up to t − τ = 2τ
    let mut errs = Vec::new();
    for h in [0.05, 0.025, 0.0125] {
        let r = Rk4::new(h).unwrap().step_response(&cl, 0, t_end).unwrap();
        let worst = r
            .times()
            .iter()
            .zip(r.output(0))
            .map(|(t, y)| (y - two_delay_loop_by_hand(k, td, 0.0, *t)).abs())
            .fold(0.0f64, f64::max);
        errs.push(worst);
    }
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!(
        "forward-path delay: errors {}, orders {orders:.3?}",
        sci(&errs)
    );
    assert!(errs[2] < 1e-9, "{}", sci(&errs));
    for o in &orders {
        assert!((3.8..=4.2).contains(o), "order {o}");
    }
}

#[test]
fn a_loop_with_two_different_delays_simulates_exactly() {
    let k = 0.8;
    // whole numbers of steps (read at nodes); commensurate delays between the run's nodes (a
    // finer grid aligned with both); incommensurate delays (a grid aligned with the shorter,
    // the longer read by interpolation: its breaking points fall inside steps, O(h³) there)
    for (t1, t2, tol) in [
        (0.3, 0.45, 1e-11),
        (0.3, 0.4567, 1e-11),
        (0.3, 0.3 * std::f64::consts::SQRT_2, 1e-8),
    ] {
        let plant = DelayedSystem::pure_delay(t1, 1)
            .unwrap()
            .series(&first_order_gain(k))
            .unwrap();
        let sensor = DelayedSystem::pure_delay(t2, 1).unwrap();
        let cl = plant.feedback(&sensor).unwrap();
        assert_eq!(cl.delays(), &[t1, t2][..]);
        let t_end = t1 + 2.0 * (t1 + t2);
        let r = Rk4::new(1e-3)
            .unwrap()
            .step_response(&cl, 0, t_end)
            .unwrap();
        let worst = r
            .times()
            .iter()
            .zip(r.output(0))
            .map(|(t, y)| (y - two_delay_loop_by_hand(k, t1, t2, *t)).abs())
            .fold(0.0f64, f64::max);
        println!("loop with delays {t1} and {t2}: worst error {worst:.3e}");
        assert!(worst < tol, "{worst:e}");
        // and Padé loops of growing order approach it
        let mut last = f64::INFINITY;
        for n in [1, 2, 4, 8] {
            let rp = Rk4::new(1e-3)
                .unwrap()
                .step_response(&cl.pade(n).unwrap(), 0, t_end)
                .unwrap();
            let e = rp
                .output(0)
                .iter()
                .zip(r.output(0))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0f64, f64::max);
            assert!(e < last, "Padé({n}): {e:e} !< {last:e}");
            last = e;
        }
        assert!(last < 1e-2, "{last:e}");
    }
}

#[test]
fn delays_in_series_add_up_through_the_direct_feedthrough_of_the_core() {
    // two pure delays in series: the second one reads the first's output directly (D22 != 0)
    let (t1, t2) = (0.25, 0.4);
    let chain = DelayedSystem::pure_delay(t1, 1)
        .unwrap()
        .series(&DelayedSystem::pure_delay(t2, 1).unwrap())
        .unwrap()
        .series(&first_order_gain(1.0))
        .unwrap();
    assert!(chain.core().d().iter().any(|v| *v != 0.0));
    let r = Rk4::new(0.01)
        .unwrap()
        .step_response(&chain, 0, 3.0)
        .unwrap();
    let td = t1 + t2;
    for (t, y) in r.times().iter().zip(r.output(0)) {
        let want = if *t < td - 1e-12 {
            0.0
        } else {
            1.0 - (-(t - td)).exp()
        };
        assert!((y - want).abs() < 1e-9, "t = {t}: {y} vs {want}");
    }
    // between nodes too (the inner grid is refined to make both delays whole steps)
    let r = Rk4::new(0.03)
        .unwrap()
        .step_response(&chain, 0, 3.0)
        .unwrap();
    let worst = r
        .times()
        .iter()
        .zip(r.output(0))
        .map(|(t, y)| {
            (y - if *t < td {
                0.0
            } else {
                1.0 - (-(t - td)).exp()
            })
            .abs()
        })
        .fold(0.0f64, f64::max);
    assert!(worst < 1e-8, "{worst:e}");
}

#[test]
fn delayed_loops_as_blocks_in_connect() {
    use dynsys::connect::{Block, connect_delayed};
    let (k, t1, t2) = (0.8, 0.3, 0.45);
    let g = TransferFunction::new(&[k], &[1.0, 1.0]).unwrap();
    let blocks = [
        Block::sum(&["r", "-m"], "e").unwrap(),
        Block::delayed(&DelayedSystem::pure_delay(t1, 1).unwrap(), &["e"], &["ed"]).unwrap(),
        Block::from_tf(&g, "ed", "y").unwrap(),
        Block::delayed(&DelayedSystem::pure_delay(t2, 1).unwrap(), &["y"], &["m"]).unwrap(),
    ];
    let cl = connect_delayed(&blocks, &["r"], &["y", "e"]).unwrap();
    assert_eq!(cl.delays(), &[t1, t2][..]);
    // exact frequency response: y/r = L / (1 + L e^{−τ2 s}), L = G e^{−τ1 s}
    for w in [0.1, 1.0, 7.0] {
        let s = Complex64::new(0.0, w);
        let l = g.eval(s) * (-t1 * s).exp();
        let want = l / (1.0 + l * (-t2 * s).exp());
        assert!((cl.eval(s)[(0, 0)] - want).norm() < 1e-14, "w = {w}");
    }
    // the same simulation as the loop built with series and feedback, and the hand solution
    let r = Rk4::new(1e-3).unwrap().step_response(&cl, 0, 2.0).unwrap();
    let built = DelayedSystem::pure_delay(t1, 1)
        .unwrap()
        .series(&first_order_gain(k))
        .unwrap()
        .feedback(&DelayedSystem::pure_delay(t2, 1).unwrap())
        .unwrap();
    let rb = Rk4::new(1e-3)
        .unwrap()
        .step_response(&built, 0, 2.0)
        .unwrap();
    for (j, (a, b)) in r.output(0).iter().zip(rb.output(0)).enumerate() {
        assert!((a - b).abs() < 1e-14, "sample {j}");
        let t = r.times()[j];
        if t <= t1 + 2.0 * (t1 + t2) {
            // where the hand solution holds
            assert!(
                (a - two_delay_loop_by_hand(k, t1, t2, t)).abs() < 1e-11,
                "t = {t}"
            );
        }
    }
    // the error signal e = r − y(t − τ2)
    for (j, e) in r.output(1).iter().enumerate() {
        let t = r.times()[j];
        if t - t2 <= t1 + 2.0 * (t1 + t2) {
            let fed = if t < t2 {
                0.0
            } else {
                two_delay_loop_by_hand(k, t1, t2, t - t2)
            };
            assert!((e - (1.0 - fed)).abs() < 1e-11, "t = {t}");
        }
    }
    // connect refuses delayed blocks (it returns a StateSpace); a delayed diagram has no SFG
    assert!(matches!(
        dynsys::connect::connect(&blocks, &["r"], &["y"]),
        Err(Error::Invalid { .. })
    ));
    let diagram = BlockDiagram::from_blocks(blocks.to_vec());
    assert!(diagram.to_signal_flow_graph().is_err());
    assert_eq!(diagram.connect_delayed(&["r"], &["y", "e"]).unwrap(), cl);
}
