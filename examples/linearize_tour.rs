//! Linearisation tour: the chapter's Jacobians (4-S7, 4-230, 4-256, 4-275, 4-285) computed by
//! automatic differentiation next to their closed forms, the maglev equilibrium found by
//! Newton, Taylor terms of sin, and the pendulum's linear-versus-nonlinear deviation for a few
//! amplitudes, drawn into SVG files.
//!
//! Run with `cargo run --release --features plot --example linearize_tour`.
mod common;

use dynsys::format::{number, roots};
use dynsys::linearize::{
    Unknown, check_jacobians, compare_linear, equilibrium, linearize, linearize_trajectory, taylor,
};
use dynsys::models::maglev::Maglev;
use dynsys::models::nonlinear_examples::{InverseSquareSystem, QuadraticSystem};
use dynsys::models::pendulum::Pendulum;
use dynsys::models::saturation::{SaturationParams, SaturationSystem};
use dynsys::plot::Plot;
use dynsys::prelude::*;
use dynsys::sim::Zero;
use num_dual::DualNum;

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs().max(1e-300)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fast = common::fast();
    let dir = common::out_dir("linearize_tour");

    println!("== Saturation (4-S7, 4-S8): a = K e^(-K |x01|)");
    let k = 2.0;
    let sat = SaturationSystem::new(SaturationParams { k })?;
    for x01 in [0.0, 0.25, 1.0, 3.0, 10.0] {
        let a = linearize(&sat, &[x01, 0.0], &[])?.a()[(1, 0)];
        let want = k * (-k * x01).exp();
        println!(
            "  x01 = {x01:>5}: AD a = {a:<24e} closed form {want:<24e} rel. error {:.1e}",
            rel(a, want)
        );
    }

    println!("\n== Example system (4-230, 4-231) at x0 = (1, 2), r0 = 0");
    let lin = linearize(&QuadraticSystem, &[1.0, 2.0], &[0.0])?;
    println!("  A* (AD) = {}", fmt_matrix(lin.a()));
    println!("  A* closed form [[1, 2 x02], [1, 0]] = [[1, 4], [1, 0]]");
    println!(
        "  B* (AD) = {}   closed form [[0], [1]]",
        fmt_matrix(lin.b())
    );
    println!(
        "  drift f(x0, r0) = {:?} (not an equilibrium: the state leaves x0 at this rate)",
        lin.drift()
    );

    // the model's default: l = 1 m, standard gravity, no friction, torque input held at 0
    let pend = Pendulum::default();
    let g_over_l = pend.params().g / pend.params().l;
    println!("\n== Pendulum (4-256, 4-257), g/l = {g_over_l}");
    for (name, th) in [("theta = 0 ", 0.0), ("theta = pi", std::f64::consts::PI)] {
        let lin = linearize(&pend, &[th, 0.0], &[0.0])?;
        let poles = lin.state_space().poles()?;
        println!(
            "  {name}: A* = {}  a = {:+.15} (closed form -(g/l) cos theta = {:+.15}), poles {:.5}",
            fmt_matrix(lin.a()),
            lin.a()[(1, 0)],
            -g_over_l * th.cos(),
            roots(&poles)
        );
    }

    println!("\n== Example 4-9-3 along its RK4 trajectory (4-270, 4-271, 4-275)");
    let sim = Rk4::new(0.01)?;
    let tl = linearize_trajectory(&InverseSquareSystem, &sim, &|_t: f64| 0.0, &[1.0, 1.0], 1.0)?;
    let (mut ex, mut eb, mut ea) = (0.0f64, 0.0f64, 0.0f64);
    for (kk, &t) in tl.times().iter().enumerate() {
        ex = ex.max((tl.nominal_state(0)[kk] - (1.0 - t)).abs());
        let a = &tl.ltv().a_samples()[kk];
        ea = ea.max((a[(0, 1)] - 2.0).abs() + a[(1, 0)].abs());
        eb = eb.max((tl.ltv().b_samples()[kk][(1, 0)] - (1.0 - t)).abs());
    }
    for kk in [0, 25, 50, 100] {
        let t = tl.times()[kk];
        println!(
            "  t = {t:.2}: x01 = {:.15} (1 - t = {:.15}), A* = {}, B* = {}",
            tl.nominal_state(0)[kk],
            1.0 - t,
            fmt_matrix(&tl.ltv().a_samples()[kk]),
            fmt_matrix(&tl.ltv().b_samples()[kk])
        );
    }
    println!(
        "  over all {} grid points: max |x01 - (1 - t)| = {ex:.1e}, max |A* - [[0,2],[0,0]]| = {ea:.1e}, max |B*_2 - (1 - t)| = {eb:.1e}",
        tl.times().len()
    );
    println!(
        "  RK4-step Jacobian at t = 0: dx1/dx0 = {}, dx1/du0 = {}",
        fmt_matrix(&tl.step_a()[0]),
        fmt_matrix(&tl.step_b()[0])
    );

    let ball_model = Maglev::default();
    let ball = *ball_model.params();
    println!(
        "\n== Maglev ball (4-284 … 4-286): M = {} kg, R = {} ohm, L = {} H, x01 = 0.01 m",
        ball.m, ball.r, ball.l
    );
    let x01 = 0.01;
    let free = [Unknown::State(1), Unknown::State(2), Unknown::Input(0)];
    let eq = equilibrium(&ball_model, &[x01, 0.0, 1.0], &[0.0], &free)?;
    let i0 = (ball.m * ball.g * x01).sqrt();
    println!(
        "  Newton ({} iterations): i0 = {:.15} A, closed form sqrt(M g x01) = {i0:.15} A; e0 = {:.15} V (R i0 = {:.15})",
        eq.iterations,
        eq.state[2],
        eq.input[0],
        ball.r * i0
    );
    let a = eq.linearization.a();
    println!("  A* (AD) = {}", fmt_matrix(a));
    println!(
        "  closed form: g/x01 = {:.12}, -2 sqrt(g/(M x01)) = {:.12}, -R/L = {}",
        ball.g / x01,
        -2.0 * (ball.g / (ball.m * x01)).sqrt(),
        -ball.r / ball.l
    );
    println!(
        "  B* (AD) = {}   closed form 1/L = {}",
        fmt_matrix(eq.linearization.b()),
        1.0 / ball.l
    );
    let poles = eq.linearization.state_space().poles()?;
    let unstable = poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max);
    println!(
        "  unstable pole {unstable:.12} (closed form +sqrt(g/x01) = {:.12})",
        (ball.g / x01).sqrt()
    );
    let check = check_jacobians(&ball_model, &eq.state, &eq.input)?;
    if let Some(w) = check.worst {
        println!(
            "  check mode: worst AD-vs-central-difference entry {}[{}, {}]: {:e} vs {:e} (scaled error {:.1e})",
            w.matrix,
            w.row,
            w.col,
            w.exact,
            w.numeric,
            w.scaled_error()
        );
    }

    println!("\n== Taylor terms of sin about 0 (4-226 … 4-228): stopping after two terms");
    let t = taylor(|x| x.sin(), 0.0)?;
    println!("  c = {:?}", t.coefficients());
    for x in [0.05, 0.1, 0.3, 0.6] {
        println!(
            "  x = {x:<4}: sin x - (c0 + c1 x) = {:+.3e}, next terms c2 x^2 + c3 x^3 = {:+.3e}",
            x.sin() - t.linear(x),
            t.remainder_estimate(x)
        );
    }

    println!("\n== Pendulum: linear (theta = 0) versus nonlinear from rest at theta0, one period");
    let omega = g_over_l.sqrt();
    let period = 2.0 * std::f64::consts::PI / omega;
    let h = if fast { 1e-2 } else { 1e-3 };
    let sim = Rk4::new(h)?;
    let amps: &[f64] = if fast {
        &[0.1, 0.5, 1.0]
    } else {
        &[0.05, 0.1, 0.2, 0.5, 1.0, 2.0]
    };
    let mut curves = Vec::new();
    let mut big = None;
    for &a0 in amps {
        let c = compare_linear(
            &pend,
            &sim,
            &[0.0, 0.0],
            &[0.0],
            &[a0, 0.0],
            &Zero(1),
            period,
        )?;
        println!(
            "  theta0 = {a0:<4} rad: max |theta_lin - theta_nl| = {:.3e} rad = {:6.3} % of theta0 (period formula 0.3009 theta0^2 = {:6.3} %); 1 % (any state) valid until t = {}",
            c.max_deviation(0),
            100.0 * c.relative_deviation(0),
            100.0 * 0.3009 * a0 * a0,
            c.valid_until(0.01)
                .map_or("end".to_string(), |t| format!("{t:.3} s"))
        );
        let dev: Vec<f64> = c.deviation(0).iter().map(|d| d / a0).collect();
        curves.push((a0, c.times().to_vec(), dev));
        if (a0 - 1.0).abs() < 1e-12 {
            big = Some(c);
        }
    }
    let deviation = curves.iter().fold(
        Plot::new("Pendulum: (θlin − θnl) / θ0 over one linear period")
            .y_label("relative deviation (θlin − θnl) / θ0")
            .caption(
                "The linear model's relative error grows with the amplitude (about 0.3 θ0² a \
                 period): the nonlinear pendulum swings slower, so the curves drift apart.",
            ),
        |p, (a0, t, d)| p.line(format!("θ0 = {a0} rad"), t, d),
    );
    common::wrote(&deviation.save_svg(dir.join("pendulum_linear_deviation.svg"))?);
    if let Some(c) = big {
        let p2 = Plot::new("Pendulum from rest at 1 rad: nonlinear vs linear")
            .y_label("angle θ (rad)")
            .line("nonlinear (4-252)", c.times(), c.nonlinear_state(0))
            .line("linearised at 0 (4-256)", c.times(), c.linear_state(0))
            .difference(0, "θlin − θnl (rad)")
            .save_svg(dir.join("pendulum_1rad.svg"))?;
        common::wrote(&p2);
    }
    println!("output folder: {}", dir.display());
    Ok(())
}

fn fmt_matrix(m: &DMatrix<f64>) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| {
            let r: Vec<String> = (0..m.ncols())
                .map(|j| format!("{:.7}", number(m[(i, j)])))
                .collect();
            format!("[{}]", r.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}
