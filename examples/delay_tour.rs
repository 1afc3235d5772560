//! Transport delay (4-218 … 4-224): rational approximations of e^{−Td s}, their phase errors,
//! the undershoot the chapter remarks on after (4-224), and exact-delay simulation compared with
//! Padé approximations — open loop (mixing tank) and in a feedback loop (steel-rolling
//! thickness control, Fig. 4-73(b)). Pictures go to the output folder printed at the end.
//!
//! Run with `cargo run --release --features plot --example delay_tour`.
mod common;

use dynsys::delay::{self, DelayedSystem};
use dynsys::plot::{Plot, Signal};
use dynsys::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("delay_tour");
    let fast = common::fast();

    // (4-218): Td = d / v
    let td_tank = delay::transport_lag(10.0, 20.0)?; // 10 in downstream, 20 in/s
    let td_mill = delay::transport_lag(1.5, 3.0)?; // gauge 1.5 m after the rolls, strip 3 m/s
    println!("transport lags (4-218): mixing tank Td = {td_tank} s, rolling mill Td = {td_mill} s");

    // the approximations, Td = 1 for readable coefficients
    println!("\nrational approximations of e^(-s) (highest power first):");
    let show = |name: &str, g: &TransferFunction| {
        println!(
            "  {name:<28} num {:.6}\n  {:<28} den {:.6}",
            g.num(),
            "",
            g.den()
        );
    };
    show("Maclaurin (4-222), order 2", &delay::maclaurin(1.0, 2)?);
    show(
        "reciprocal (4-223), order 2",
        &delay::maclaurin_reciprocal(1.0, 2)?,
    );
    for n in [1, 2, 3, 4] {
        let name = format!("Padé({n},{n}){}", if n == 1 { " (4-224)" } else { "" });
        show(&name, &delay::pade(1.0, n)?);
    }
    show("Padé(2,3)", &delay::pade_with_degrees(1.0, 2, 3)?);

    // phase errors against −ω Td
    println!("\nphase error (rad) against -w Td, by w Td:");
    let xs = [0.5, 1.0, 2.0, 5.0, 10.0];
    print!("  {:<22}", "approximation");
    for x in xs {
        print!("{:>12}", format!("wTd = {x}"));
    }
    println!();
    for n in [1usize, 2, 4, 8] {
        print!("  {:<22}", format!("Padé({n},{n})"));
        for x in xs {
            print!("{:>12.3e}", delay::pade_phase_error(1.0, n, x)?);
        }
        println!();
    }
    for order in [1usize, 2, 4] {
        let r = delay::maclaurin_reciprocal(1.0, order)?;
        print!("  {:<22}", format!("reciprocal order {order}"));
        for x in xs {
            print!("{:>12.3e}", delay::phase_error(&r, 1.0, x)?);
        }
        println!();
    }
    for (w_max, tol) in [(2.0, 0.01), (5.0, 0.01), (10.0, 1e-3)] {
        let n = delay::pade_order_for_phase(1.0, w_max, tol)?;
        println!("  lowest Padé order with |phase error| <= {tol} rad up to w Td = {w_max}: {n}");
    }

    // open loop: mixing 1/(tau s + 1) seen Td later; the chapter's undershoot of Padé(1)
    let tau = 1.0;
    let g = TransferFunction::new(&[1.0], &[tau, 1.0])?;
    let tank = DelayedSystem::from_transfer_function(&g, 0.0, td_tank)?;
    let h = if fast { 1e-3 } else { 2e-4 };
    let t_end = 5.0;
    let sim = Rk4::new(h)?;
    let exact = sim.step_response(&tank, 0, t_end)?;
    let last_zero = exact
        .times()
        .iter()
        .zip(exact.output(0))
        .take_while(|(_, y)| **y == 0.0)
        .last()
        .map(|(t, _)| *t)
        .unwrap_or(f64::NAN);
    let exact_min = exact
        .output(0)
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    // step-response figures (python-control's step_info), final value 1 = the dc gain
    let opts = dynsys::sim::StepInfoOptions::default();
    let ex = exact.step_info_with(0, Some(1.0), &opts)?;
    println!(
        "\nmixing tank step, tau = {tau} s, Td = {td_tank} s (h = {h}):\n  exact delay: output \
         exactly 0 up to t = {last_zero:.4} s, minimum {exact_min}; step_info: undershoot {} %, \
         rise {:.4} s, settling {:.4} s (Td + ln 50 = {:.4} s)",
        ex.undershoot,
        ex.rise_time,
        ex.settling_time,
        td_tank + 50f64.ln()
    );
    let mut open =
        Plot::new("Mixing tank, concentration at the measuring point: exact delay vs Padé")
            .y_label("measured concentration b(t) (per unit)")
            .response("exact delay", &exact, Signal::Output(0));
    for n in [1usize, 2, 4, 8] {
        let r = sim.step_response(&tank.pade(n)?, 0, t_end)?;
        let (k, y_min) =
            r.output(0)
                .iter()
                .copied()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |b, (k, y)| if y < b.1 { (k, y) } else { b },
                );
        let err = r
            .output(0)
            .iter()
            .zip(exact.output(0))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f64, f64::max);
        let info = r.step_info_with(0, Some(1.0), &opts)?;
        println!(
            "  Padé({n}): undershoot {:.3} % (least y = {y_min:.5} at t = {:.4} s), rise {:.4} s, \
             settling {:.4} s, max |y - y_exact| = {err:.3e}",
            info.undershoot,
            r.times()[k],
            info.rise_time,
            info.settling_time
        );
        open = open.response(format!("Padé({n})"), &r, Signal::Output(0));
    }
    let p1 = open
        .difference_magnitude(0, "|b − b exact| (per unit)")
        .caption(
            "The exact output stays 0 until Td; each Padé approximation answers at once and \
             undershoots (a right-half-plane zero); the error falls with the order.",
        )
        .save_svg(dir.join("open_loop_step.svg"))?;

    // feedback loop: thickness control of a rolling mill, screw-down 1/(s (0.2 s + 1)),
    // proportional gain K, thickness gauge Td downstream: u = r − y(t − Td)
    let k = 1.5;
    let mill = TransferFunction::new(&[k], &[0.2, 1.0, 0.0])?;
    let lp = DelayedSystem::delayed_feedback(&mill.to_state_space()?, td_mill)?;
    let t_end = if fast { 8.0 } else { 12.0 };
    let exact = sim.step_response(&lp, 0, t_end)?;
    let coarse = Rk4::new(2.0 * h)?.step_response(&lp, 0, t_end)?;
    let fine_err = exact
        .output(0)
        .iter()
        .step_by(2)
        .zip(coarse.output(0))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f64, f64::max);
    let peak = exact
        .output(0)
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    println!(
        "\nrolling-mill thickness loop, K = {k}, Td = {td_mill} s: exact (method of steps), \
         overshoot {:.2} %, |y_h - y_2h| <= {fine_err:.1e}",
        100.0 * (peak - 1.0)
    );
    let mut closed = Plot::new("Rolling-mill thickness loop with gauge delay: exact vs Padé")
        .y_label("strip thickness y(t) (per unit of the set point)")
        .response("exact delay", &exact, Signal::Output(0));
    for n in [1usize, 2, 4, 8] {
        let r = sim.step_response(&lp.pade(n)?, 0, t_end)?;
        let err = r
            .output(0)
            .iter()
            .zip(exact.output(0))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f64, f64::max);
        println!("  Padé({n}) in the loop: max |y - y_exact| = {err:.3e}");
        closed = closed.response(format!("Padé({n})"), &r, Signal::Output(0));
    }
    let p2 = closed
        .difference_magnitude(0, "|y − y exact|")
        .caption(
            "From Padé(2) on the curves coincide to the eye (the dashed and dotted lines lie on \
             the exact one); the panel below shows how far each is from the exact delay.",
        )
        .save_svg(dir.join("feedback_loop_step.svg"))?;
    println!();
    common::wrote(&p1);
    common::wrote(&p2);
    println!("output folder: {}", dir.display());
    Ok(())
}
