//! Pendulum (Examples 4-9-1, 4-9-2): the nonlinear model (4-252) against its linearisation at
//! theta = 0 (4-256) as the swing grows, and where the linear model stops matching.
//!
//! Run with `cargo run --release --features plot --example pendulum`; writes SVG plots into
//! the folder it prints. `DYNSYS_FAST=1` for a short run.
mod common;

use dynsys::format::{matrix, number, roots};
use dynsys::linearize::linearize;
use dynsys::models::pendulum::Pendulum;
use dynsys::plot::Plot;
use dynsys::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("pendulum");
    let fast = common::fast();
    let p = Pendulum::default();
    let lin = p.linearized_at(0.0)?;
    let t0 = p.small_angle_period();
    println!(
        "pendulum m = {} kg, l = {} m, g = {} m/s^2",
        p.params().m,
        p.params().l,
        p.params().g
    );
    println!("linearised at theta = 0 (4-256): A* =\n{}", matrix(lin.a()));
    println!(
        "small-angle period 2 pi sqrt(l/g) = {t0:.6} s, from the poles: {:.6} s",
        2.0 * std::f64::consts::PI / lin.poles()?[0].im.abs()
    );
    let inverted = p.linearized_at(std::f64::consts::PI)?;
    let ad = linearize(&p, &[std::f64::consts::PI, 0.0], &[0.0])?;
    println!(
        "exact AD Jacobian at theta = pi vs the closed form: max difference / largest entry = {:.1e}",
        (ad.a() - inverted.a()).abs().max() / inverted.a().abs().max()
    );
    println!(
        "linearised at theta = pi (inverted): a = {:.4} 1/s^2, poles {:.4}",
        number(inverted.a()[(1, 0)]),
        roots(&inverted.poles()?)
    );

    let sim = Rk4::new(if fast { 2e-3 } else { 5e-4 })?;
    let t_end = 3.0 * t0;

    // 1. time responses at three amplitudes, nonlinear vs linear
    let mut curves = Vec::new();
    for deg in [10.0f64, 60.0, 150.0] {
        let th0 = deg.to_radians();
        let nl = sim.forced_response(&p, &|_t: f64| 0.0, &[th0, 0.0], t_end)?;
        let li = sim.forced_response(&lin, &|_t: f64| 0.0, &[th0, 0.0], t_end)?;
        let to_deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<_>>();
        curves.push((
            format!("nonlinear, {deg}°"),
            nl.times().to_vec(),
            to_deg(nl.state(0)),
        ));
        curves.push((
            format!("linear, {deg}°"),
            li.times().to_vec(),
            to_deg(li.state(0)),
        ));
    }
    let plot = curves.iter().fold(
        Plot::new("Pendulum released from rest: nonlinear (4-252) vs linearised (4-256)")
            .y_label("angle θ (°)")
            .caption(
                "At 10° the linear curve (dashed) lies on the nonlinear one; at 60° the \
                 nonlinear swing lags a little, at 150° it is far slower and flatter-topped.",
            ),
        |p, (label, t, y)| p.line(label.clone(), t, y),
    );
    common::wrote(&plot.save_svg(dir.join("pendulum_time_responses.svg"))?);

    let n = if fast { 30 } else { 120 };
    let (mut amp, mut gap, mut t_exact, mut t_sim, mut t_lin) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut threshold = None;
    println!("\namplitude   max|theta_nl - theta_lin| / amplitude   period / small-angle period");
    for k in 1..=n {
        let th0 = 3.0 * k as f64 / n as f64; // up to 3 rad (172°)
        let nl = sim.forced_response(&p, &|_t: f64| 0.0, &[th0, 0.0], t_end)?;
        let li = sim.forced_response(&lin, &|_t: f64| 0.0, &[th0, 0.0], t_end)?;
        let g = nl
            .state(0)
            .iter()
            .zip(li.state(0))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / th0;
        // simulated period: twice the time between the first two sign changes of theta'
        let w = nl.state(1);
        let ts = nl.times();
        let mut crossings = Vec::new();
        for i in 1..w.len() {
            if w[i - 1] != 0.0 && w[i - 1].signum() != w[i].signum() {
                crossings.push(ts[i - 1] + (ts[i] - ts[i - 1]) * w[i - 1] / (w[i - 1] - w[i]));
            }
        }
        let period_sim = if crossings.len() >= 2 {
            2.0 * (crossings[1] - crossings[0])
        } else {
            f64::NAN
        };
        let exact = p.period(th0)?;
        if threshold.is_none() && g > 0.05 {
            threshold = Some(th0);
        }
        if k % (n / 10) == 0 {
            println!(
                "{:7.1}°   {:10.4}                               {:.5} (simulated {:.5})",
                th0.to_degrees(),
                g,
                exact / t0,
                period_sim / t0
            );
        }
        amp.push(th0.to_degrees());
        gap.push(100.0 * g);
        t_exact.push(exact);
        t_sim.push(period_sim);
        t_lin.push(t0);
    }
    // the period error T/T0 - 1 = theta^2/16 + ... passes 1 % near 0.4 rad
    let mut one_percent = 0.0;
    while p.period(one_percent)? / t0 < 1.01 {
        one_percent += 1e-3;
    }
    println!(
        "\nThe period of the nonlinear swing is 1 % longer than 2 pi sqrt(l/g) from {:.1}° on.",
        one_percent.to_degrees()
    );
    if let Some(th) = threshold {
        println!(
            "The linear model stops matching (gap > 5 % of the amplitude within three periods) \
             above about {:.1}° ({th:.3} rad).",
            th.to_degrees()
        );
    }
    let rk4_error = t_sim
        .iter()
        .zip(&t_exact)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let written = [
        Plot::new("Swing period vs amplitude")
            .x_label("amplitude θmax (°)")
            .y_label("period T (s)")
            .line("exact, 2π √(l/g) / AGM(1, cos(θmax/2))", &amp, &t_exact)
            .line("RK4 of the nonlinear model", &amp, &t_sim)
            .line("linearised model, 2π √(l/g)", &amp, &t_lin)
            .difference_magnitude(0, "|T − T exact| (s)")
            .caption(format!(
                "RK4's period (from the zero crossings of the speed) is within {:.2} s of the exact \
                 one at every amplitude; the linear model's error grows without bound as θmax → \
                 180°.",
                number(rk4_error)
            ))
            .save_svg(dir.join("pendulum_period_vs_amplitude.svg"))?,
        Plot::new("How far the linearised pendulum drifts from the nonlinear one (three periods)")
            .x_label("amplitude θmax (°)")
            .y_label("max |θnl − θlin| / θmax (%)")
            .line("relative gap", &amp, &gap)
            .save_svg(dir.join("pendulum_linear_gap.svg"))?,
    ];
    for p in &written {
        common::wrote(p);
    }
    println!("output folder: {}", dir.display());
    Ok(())
}
