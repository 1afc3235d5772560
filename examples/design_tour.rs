//! Design tour: from a model to a controller. The inverted pendulum (Examples 4-9-1, 4-9-2 at
//! θ = π) and the maglev ball (Example 4-9-4 at 10 mm) are linearised at their equilibria
//! (exact Jacobians), checked for controllability, given a pole-placement and an LQR gain, and
//! the loops are closed around the *nonlinear* models and simulated from a disturbed start.
//! Then a connected block diagram — the fin servo with La neglected (4-S-2) behind a lead
//! compensator whose zero cancels its pole, measured by two identical sensors — is reduced by
//! `minreal`, with its Hankel singular values before and after, and by `balred` with the
//! a-priori bound 2 Σ σ checked.
//!
//! Run with `cargo run --release --features plot --example design_tour`; `DYNSYS_FAST=1` for a short run.
//! SVG plots go to the output folder printed at the end; the last line is a summary.
mod common;

use std::f64::consts::PI;

use dynsys::design::{StateFeedback, acker, lqr, place, state_feedback};
use dynsys::models::maglev::Maglev;
use dynsys::models::pendulum::Pendulum;
use dynsys::prelude::*;
use dynsys::sim::Dynamics;
use dynsys::structure::{Reduction, balred, ctrb, hsvd, numerical_rank, pbh};
use nalgebra::dmatrix;

use common::Series;

/// Samples per curve in the plots (the runs have thousands; a plot needs no more).
const PLOT_POINTS: usize = 600;

fn fmt_poles(p: &[Complex64]) -> String {
    p.iter()
        .map(|z| {
            if z.im == 0.0 {
                format!("{:.4}", z.re)
            } else {
                format!("{:.4}{:+.4}j", z.re, z.im)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn fmt_row(k: &DMatrix<f64>) -> String {
    k.iter()
        .map(|v| format!("{v:.5}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// First time after which |signal − target| stays below tol (the end of the run if never).
fn settles(t: &[f64], y: &[f64], target: f64, tol: f64) -> f64 {
    let last_out = y.iter().rposition(|v| (v - target).abs() >= tol);
    match last_out {
        None => t[0],
        Some(k) if k + 1 < t.len() => t[k + 1],
        Some(_) => f64::INFINITY,
    }
}

/// The control signal of a closed loop along a simulated run (reference held at 0).
fn control_along<D: Dynamics>(loop_: &StateFeedback<'_, D>, run: &Response) -> Vec<f64> {
    let n = run.n_states();
    (0..run.n_samples())
        .map(|k| {
            let x: Vec<f64> = (0..n).map(|i| run.state(i)[k]).collect();
            loop_.control(&x, &[0.0]).map(|u| u[0]).unwrap_or(f64::NAN)
        })
        .collect()
}

fn controllability_report(name: &str, sys: &StateSpace) -> Result<(), Box<dyn std::error::Error>> {
    let c = ctrb(sys.a(), sys.b())?;
    let rank = numerical_rank(&c)?;
    let modes = pbh(sys)?;
    println!(
        "  {name}: open-loop poles {}; controllable: {} (staircase), rank ctrb = {} of {} \
         (singular values {:.2e} … {:.2e})",
        fmt_poles(&sys.poles()?),
        sys.is_controllable()?,
        rank.rank,
        sys.n_states(),
        rank.singular_values[0],
        rank.singular_values[rank.singular_values.len() - 1]
    );
    for m in modes {
        println!(
            "    PBH mode {}: controllability margin {:.2e}",
            fmt_poles(&[m.pole]),
            m.controllability_margin
        );
    }
    Ok(())
}

struct Outcome {
    settle_place: f64,
    settle_lqr: f64,
}

fn pendulum(dir: &std::path::Path, fast: bool) -> Result<Outcome, Box<dyn std::error::Error>> {
    println!(
        "== Inverted pendulum (Examples 4-9-1, 4-9-2 at θ = π), l = 1 m, m = 1 kg, torque input"
    );
    let pend = Pendulum::default();
    let up = [PI, 0.0];
    let lin = linearize(&pend, &up, &[0.0])?;
    println!("  A* = {}  B* = {}", lin.a(), lin.b());
    controllability_report("pendulum", lin.state_space())?;
    let want = [Complex64::new(-3.0, 2.0), Complex64::new(-3.0, -2.0)];
    let k_place = acker(lin.a(), lin.b(), &want)?;
    let q = dmatrix![10.0, 0.0; 0.0, 1.0];
    let r = dmatrix![1.0];
    let sol = lqr(lin.a(), lin.b(), &q, &r)?;
    println!(
        "  place (Ackermann) at {}: K = [{}]; closed-loop poles {}",
        fmt_poles(&want),
        fmt_row(&k_place),
        fmt_poles(&state_feedback(lin.state_space(), &k_place)?.poles()?)
    );
    println!(
        "  LQR Q = diag(10, 1), R = 1: K = [{}], Riccati residual {:.1e}, closed-loop poles {}",
        fmt_row(&sol.gain),
        sol.residual,
        fmt_poles(&sol.poles)
    );
    let theta0 = 0.5;
    let sim = Rk4::new(if fast { 2e-3 } else { 5e-4 })?;
    let t_end = if fast { 3.0 } else { 5.0 };
    let mut curves = Vec::new();
    let mut torques = Vec::new();
    let mut settle = Vec::new();
    for (label, k) in [("place", &k_place), ("LQR", &sol.gain)] {
        let closed = StateFeedback::new(&pend, k.clone(), &up, &[0.0])?;
        let run = sim.initial_response(&closed, &[PI + theta0, 0.0], t_end)?;
        let dev: Vec<f64> = run
            .state(0)
            .iter()
            .map(|th| (th - PI).to_degrees())
            .collect();
        let u = control_along(&closed, &run);
        let ts = settles(run.times(), run.state(0), PI, 1e-3);
        println!(
            "  nonlinear closed loop ({label}) from θ = π + {theta0} rad: peak torque {:.2} N·m, \
             |θ − π| < 1e-3 rad after {ts:.3} s",
            u.iter().fold(0.0f64, |m, v| m.max(v.abs()))
        );
        settle.push(ts);
        let t = common::thin(run.times(), PLOT_POINTS);
        curves.push((
            label.to_string(),
            t.clone(),
            common::thin(&dev, PLOT_POINTS),
        ));
        torques.push((label.to_string(), t, common::thin(&u, PLOT_POINTS)));
    }
    let series: Vec<Series> = curves
        .iter()
        .map(|(l, t, y)| Series::new(l.clone(), t, y))
        .collect();
    let p = common::plot(
        dir,
        "pendulum_angle.svg",
        "Inverted pendulum, nonlinear model under state feedback from θ = π + 0.5 rad",
        "t [s]",
        "θ − π [deg]",
        &series,
    )?;
    println!("  wrote {}", p.display());
    let series: Vec<Series> = torques
        .iter()
        .map(|(l, t, y)| Series::new(l.clone(), t, y))
        .collect();
    let p = common::plot(
        dir,
        "pendulum_torque.svg",
        "Inverted pendulum: torque u = −K (x − x₀)",
        "t [s]",
        "u [N·m]",
        &series,
    )?;
    println!("  wrote {}", p.display());
    Ok(Outcome {
        settle_place: settle[0],
        settle_lqr: settle[1],
    })
}

fn maglev(dir: &std::path::Path, fast: bool) -> Result<Outcome, Box<dyn std::error::Error>> {
    println!("\n== Maglev ball (Example 4-9-4) at y0 = 10 mm, M = 50 g, R = 10 Ω, L = 0.5 H");
    let ball = Maglev::default();
    let eq = ball.equilibrium(0.01)?;
    let lin = linearize(&ball, &eq.state, &[eq.voltage])?;
    println!(
        "  equilibrium i0 = {:.5} A, e0 = {:.4} V (4-284); A* = {}  B* = {}",
        eq.current,
        eq.voltage,
        lin.a(),
        lin.b()
    );
    controllability_report("maglev", lin.state_space())?;
    let want = [
        Complex64::new(-40.0, 30.0),
        Complex64::new(-40.0, -30.0),
        Complex64::new(-80.0, 0.0),
    ];
    let k_place = place(lin.a(), lin.b(), &want)?;
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[1e5, 1.0, 1.0]));
    let r = dmatrix![1e-1];
    let sol = lqr(lin.a(), lin.b(), &q, &r)?;
    println!(
        "  place at {}: K = [{}]",
        fmt_poles(&want),
        fmt_row(&k_place)
    );
    println!(
        "  LQR Q = diag(1e5, 1, 1), R = 0.1: K = [{}], Riccati residual {:.1e}, poles {}",
        fmt_row(&sol.gain),
        sol.residual,
        fmt_poles(&sol.poles)
    );
    let sim = Rk4::new(if fast { 1e-4 } else { 2e-5 })?;
    let t_end = if fast { 0.3 } else { 0.5 };
    let dy = 0.002;
    let mut curves = Vec::new();
    let mut volts = Vec::new();
    let mut settle = Vec::new();
    for (label, k) in [("place", &k_place), ("LQR", &sol.gain)] {
        let closed = StateFeedback::new(&ball, k.clone(), &eq.state, &[eq.voltage])?;
        let run = sim.initial_response(&closed, &[0.01 + dy, 0.0, eq.current], t_end)?;
        let y: Vec<f64> = run.state(0).iter().map(|y| y * 1e3).collect();
        let e = control_along(&closed, &run);
        let ts = settles(run.times(), run.state(0), 0.01, 1e-6);
        println!(
            "  nonlinear closed loop ({label}) from y = 12 mm: coil voltage {:.2} … {:.2} V, \
             |y − 10 mm| < 1 µm after {ts:.3} s",
            e.iter().fold(f64::INFINITY, |m, v| m.min(*v)),
            e.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
        );
        settle.push(ts);
        let t = common::thin(run.times(), PLOT_POINTS);
        curves.push((label.to_string(), t.clone(), common::thin(&y, PLOT_POINTS)));
        volts.push((label.to_string(), t, common::thin(&e, PLOT_POINTS)));
    }
    let series: Vec<Series> = curves
        .iter()
        .map(|(l, t, y)| Series::new(l.clone(), t, y))
        .collect();
    let p = common::plot(
        dir,
        "maglev_position.svg",
        "Maglev ball, nonlinear model under state feedback from 2 mm below the equilibrium",
        "t [s]",
        "y [mm]",
        &series,
    )?;
    println!("  wrote {}", p.display());
    let series: Vec<Series> = volts
        .iter()
        .map(|(l, t, y)| Series::new(l.clone(), t, y))
        .collect();
    let p = common::plot(
        dir,
        "maglev_voltage.svg",
        "Maglev ball: coil voltage e = e₀ − K (x − x₀)",
        "t [s]",
        "e [V]",
        &series,
    )?;
    println!("  wrote {}", p.display());
    Ok(Outcome {
        settle_place: settle[0],
        settle_lqr: settle[1],
    })
}

struct Reduced {
    n_full: usize,
    n_min: usize,
    removed: Vec<Complex64>,
    bound: f64,
    actual: f64,
}

fn diagram(dir: &std::path::Path) -> Result<Reduced, Box<dyn std::error::Error>> {
    println!(
        "\n== A connected diagram: fin servo (4-S-2, K = 1) behind a pole-cancelling lead, two sensors"
    );
    let s = TransferFunction::s();
    let g = TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?; // (4-S-2)
    let lead = 40.0 * (&s + 361.2) / (&s + 1000.0);
    let sensor = 1.0 / (0.002 * &s + 1.0);
    let blocks = [
        Block::sum(&["r", "-ym"], "e")?,
        Block::from_tf(&lead, "e", "ea")?,
        Block::from_tf(&g, "ea", "θ")?,
        Block::from_tf(&sensor, "θ", "y1")?,
        Block::from_tf(&sensor, "θ", "y2")?,
        Block::gain(0.5, "y1", "h1")?,
        Block::gain(0.5, "y2", "h2")?,
        Block::sum(&["h1", "h2"], "ym")?,
    ];
    let full = connect(&blocks, &["r"], &["θ"])?;
    let min = full.minreal()?;
    println!(
        "  connect: {} states, poles {}",
        full.n_states(),
        fmt_poles(&full.poles()?)
    );
    println!(
        "  minreal: {} states; removed uncontrollable [{}] and unobservable [{}]",
        min.system.n_states(),
        fmt_poles(&min.uncontrollable),
        fmt_poles(&min.unobservable)
    );
    let hsv_full = hsvd(&full)?;
    let hsv_min = hsvd(&min.system)?;
    println!(
        "  Hankel singular values before: [{}]",
        hsv_full
            .iter()
            .map(|v| format!("{v:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "  Hankel singular values after:  [{}]",
        hsv_min
            .iter()
            .map(|v| format!("{v:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    // the same loop with transfer-function arithmetic: the factors show up in the degree
    let h = 0.5 * &sensor + 0.5 * &sensor;
    let open = lead.series(&g)?;
    let closed_tf = open.feedback(&h)?;
    let cancelled = closed_tf.minreal()?;
    println!(
        "  with transfer functions: degree {} -> {} after minreal (cancelled {})",
        closed_tf.den().degree(),
        cancelled.system.den().degree(),
        fmt_poles(&cancelled.cancelled)
    );
    let red = balred(&min.system, 2, Reduction::Truncate)?;
    let w = logspace(-1.0, 5.0, 600)?;
    let (gf, gr, gm) = (
        full.freq_response(&w),
        red.system.freq_response(&w),
        min.system.freq_response(&w),
    );
    let actual = gf
        .iter()
        .zip(&gr)
        .map(|(a, b)| (a[(0, 0)] - b[(0, 0)]).norm())
        .fold(0.0f64, f64::max);
    let same = gf
        .iter()
        .zip(&gm)
        .map(|(a, b)| (a[(0, 0)] - b[(0, 0)]).norm() / a[(0, 0)].norm())
        .fold(0.0f64, f64::max);
    println!(
        "  minimal vs connected model: largest relative difference of G(jω) {same:.1e} (ω = 0.1 … 1e5 rad/s)"
    );
    println!(
        "  balred to 2 states: max |G − G_r|(jω) = {actual:.3e} ≤ 2 Σ σ_removed = {:.3e}: {}",
        red.error_bound,
        // (truncating the last state of a SISO model can meet the bound: compare with rounding)
        if actual <= red.error_bound * (1.0 + 1e-9) {
            "bound holds"
        } else {
            "BOUND VIOLATED"
        }
    );
    // step responses: connected, minimal, reduced
    let sim = Rk4::new(1e-5)?;
    let t_end = 0.05;
    let runs = [
        (
            "connected (5 states, under the minreal curve)",
            sim.step_response(&full, 0, t_end)?,
        ),
        (
            "minreal (3 states)",
            sim.step_response(&min.system, 0, t_end)?,
        ),
        (
            "balred (2 states)",
            sim.step_response(&red.system, 0, t_end)?,
        ),
    ];
    let thinned: Vec<(String, Vec<f64>, Vec<f64>)> = runs
        .iter()
        .map(|(l, r)| {
            let t = common::thin(r.times(), PLOT_POINTS);
            (l.to_string(), t, common::thin(r.output(0), PLOT_POINTS))
        })
        .collect();
    let series: Vec<Series> = thinned
        .iter()
        .map(|(l, t, y)| Series::new(l.clone(), t, y))
        .collect();
    let p = common::plot(
        dir,
        "diagram_step.svg",
        "Fin servo loop with a cancelling lead: step responses of the connected, minimal and reduced models",
        "t [s]",
        "θ [rad]",
        &series,
    )?;
    println!("  wrote {}", p.display());
    let idx_full: Vec<f64> = (1..=hsv_full.len()).map(|i| i as f64).collect();
    let log_full: Vec<f64> = hsv_full.iter().map(|v| v.max(1e-20).log10()).collect();
    let idx_min: Vec<f64> = (1..=hsv_min.len()).map(|i| i as f64).collect();
    let log_min: Vec<f64> = hsv_min.iter().map(|v| v.log10()).collect();
    let p = common::plot(
        dir,
        "diagram_hsv.svg",
        "Hankel singular values of the connected diagram, before and after minreal",
        "index i",
        "log10 σᵢ",
        &[
            Series::new(
                "connected (5 states; σ = 0 drawn at 1e-20)",
                &idx_full,
                &log_full,
            ),
            Series::new("minreal (3 states)", &idx_min, &log_min),
        ],
    )?;
    println!("  wrote {}", p.display());
    let mut removed = min.uncontrollable.clone();
    removed.extend(&min.unobservable);
    Ok(Reduced {
        n_full: full.n_states(),
        n_min: min.system.n_states(),
        removed,
        bound: red.error_bound,
        actual,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("design_tour");
    let fast = common::fast();
    let p = pendulum(&dir, fast)?;
    let m = maglev(&dir, fast)?;
    let d = diagram(&dir)?;
    println!("\noutput folder: {}", dir.display());
    println!(
        "summary: pendulum from π+0.5 rad settles (1e-3 rad) in {:.2} s (place) / {:.2} s (LQR); \
         maglev from +2 mm settles (1 µm) in {:.3} s / {:.3} s; diagram {} -> {} states by minreal \
         (removed {}), balred to 2 states off by {:.2e} ≤ bound {:.2e}",
        p.settle_place,
        p.settle_lqr,
        m.settle_place,
        m.settle_lqr,
        d.n_full,
        d.n_min,
        fmt_poles(&d.removed),
        d.actual,
        d.bound
    );
    Ok(())
}
