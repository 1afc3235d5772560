//! Magnetic-levitation ball (Example 4-9-4): open-loop divergence from near the equilibrium,
//! nonlinear model (4-278 … 4-280) against its linearisation (4-285), (4-286).
//!
//! Run with `cargo run --release --features plot --example maglev`; writes an SVG plot into
//! the folder it prints. `DYNSYS_FAST=1` for a short run.
mod common;

use dynsys::format::{matrix, roots};
use dynsys::linearize::{Unknown, equilibrium, linearize};
use dynsys::models::maglev::Maglev;
use dynsys::plot::Plot;
use dynsys::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("maglev");
    let fast = common::fast();
    let ball = Maglev::default();
    let p = *ball.params();
    let x01 = 0.01; // 10 mm below the magnet
    let eq = ball.equilibrium(x01)?;
    let lin = ball.linearized_at(x01)?;
    let lam = ball.unstable_pole(x01)?;
    println!(
        "ball M = {} kg, coil R = {} ohm, L = {} H, g = {} m/s^2",
        p.m, p.r, p.l, p.g
    );
    println!(
        "equilibrium y0 = {x01} m: i0 = sqrt(M g y0) = {:.5} A (4-284), e0 = R i0 = {:.4} V",
        eq.current, eq.voltage
    );
    println!(
        "A* (4-285) =\n{}\nB* (4-286) =\n{}",
        matrix(lin.a()),
        matrix(lin.b())
    );
    // the same by the crate's generic tools: Newton for (y', i, e) at the given y, then AD
    let free = [Unknown::State(1), Unknown::State(2), Unknown::Input(0)];
    let newton = equilibrium(&ball, &[x01, 0.0, 1.0], &[0.0], &free)?;
    let ad = linearize(&ball, &eq.state, &[eq.voltage])?;
    println!(
        "Newton: i0 = {:.12} A, e0 = {:.12} V in {} iterations; max |A*_AD - A*_(4-285)| / max |A*| = {:.1e}",
        newton.state[2],
        newton.input[0],
        newton.iterations,
        (ad.a() - lin.a()).abs().max() / lin.a().abs().max()
    );
    println!("open-loop poles: {:.6}", roots(&lin.poles()?));
    println!(
        "unstable pole +sqrt(g/y0) = {lam:.4} 1/s: deviations grow e-fold every {:.2} ms",
        1e3 / lam
    );

    let sim = Rk4::new(if fast { 1e-4 } else { 1e-5 })?;
    let t_end = 0.2;
    let e0 = eq.voltage;
    let mut curves = Vec::new();
    for (label, dy0) in [("0.1 mm below", 1e-4), ("0.1 mm above", -1e-4)] {
        let x0 = [x01 + dy0, 0.0, eq.current];
        let nl = sim.forced_response(&ball, &|_t: f64| e0, &x0, t_end)?;
        let li = sim.forced_response(&lin, &|_t: f64| 0.0, &[dy0, 0.0, 0.0], t_end)?;
        // stop the curves where the ball reaches the magnet (y = 0) or falls 10 mm further
        let keep = nl
            .state(0)
            .iter()
            .position(|&y| !(0.0..=2.0 * x01).contains(&y))
            .unwrap_or(nl.n_samples());
        let t: Vec<f64> = nl.times()[..keep].to_vec();
        let y_nl: Vec<f64> = nl.state(0)[..keep].iter().map(|y| 1e3 * y).collect();
        let y_li: Vec<f64> = li.state(0)[..keep]
            .iter()
            .map(|d| 1e3 * (x01 + d))
            .collect();
        // where the two differ by 10 % of the deviation
        let split = (0..keep).find(|&k| {
            let (a, b) = (y_nl[k] - 1e3 * x01, y_li[k] - 1e3 * x01);
            (a - b).abs() > 0.1 * b.abs()
        });
        match split {
            Some(k) => println!(
                "start {label}: linear and nonlinear deviations differ by 10 % at t = {:.1} ms, \
                 deviation then {:.2} mm",
                1e3 * t[k],
                y_nl[k] - 1e3 * x01
            ),
            None => println!("start {label}: linear and nonlinear agree to 10 % over the run"),
        }
        if keep < nl.n_samples() {
            println!(
                "start {label}: the ball leaves 0 <= y <= {} mm at t = {:.1} ms",
                2e3 * x01,
                1e3 * nl.times()[keep]
            );
        }
        let t_ms: Vec<f64> = t.iter().map(|t| 1e3 * t).collect();
        curves.push((format!("nonlinear, {label}"), t_ms.clone(), y_nl));
        curves.push((format!("linearised, {label}"), t_ms, y_li));
    }
    let plot = curves.iter().fold(
        Plot::new("Maglev ball, open loop at e = e0: divergence from y0 = 10 mm")
            .x_label("time t (ms)")
            .y_label("ball position y below the magnet (mm)")
            .caption(
                "Curves end where the ball reaches the magnet (y = 0) or has fallen 10 mm below \
                 the equilibrium. The linearisation follows the nonlinear ball while the \
                 deviation is small and misses where it is not.",
            ),
        |p, (label, t, y)| p.line(label.clone(), t, y),
    );
    common::wrote(&plot.save_svg(dir.join("maglev_open_loop.svg"))?);
    println!("output folder: {}", dir.display());
    Ok(())
}
