//! The fin position servo of Example 4-11-1: closed-loop unit-step responses for several
//! preamplifier gains K, third-order model (4-306) against the model with La neglected
//! (4-S-2), with the step-response figures of each (`Response::step_info`); `-` marks a
//! figure the run does not show (no peak of an overdamped loop, no settling yet). Pictures:
//! the step responses, third order against La neglected with their difference, the Bode plot
//! of the forward path and the closed-loop poles.
//!
//! Run with `cargo run --release --features plot --example fin_servo`; writes SVG plots into
//! the folder it prints. `DYNSYS_FAST=1` shortens the run.
mod common;

use dynsys::format::{number, roots};
use dynsys::models::fin_servo::FinServo;
use dynsys::plot::{BodePlot, Plot, PoleZeroMap, Signal};
use dynsys::prelude::*;
use dynsys::sim::StepInfoOptions;

/// A figure for the table: `-` where the run does not show it.
fn figure(x: f64, unit: &str) -> String {
    if x.is_nan() {
        "-".into()
    } else {
        format!("{:.4}{unit}", number(x))
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("fin_servo");
    let fin = FinServo::default();
    let t_end = if common::fast() { 0.1 } else { 0.4 };
    let sim = Rk4::new(1e-5)?;
    let kc = fin.critical_gain()?;
    println!(
        "fin servo: tau_a = {} s (4-307), tau_t = {:.4} s (4-308), critical damping at K = {:.4}",
        number(fin.tau_a()),
        number(fin.tau_t()),
        number(kc)
    );
    println!(
        "forward path (4-306), K = 1:\n{}",
        fin.forward_path_closed_form(1.0)?
    );
    println!(
        "{:>8} {:>9} {:>7} | {:>9} {:>9} {:>10} {:>10} | model",
        "K", "w_n", "zeta", "overshoot", "peak t", "rise 10-90", "settle 2%"
    );
    let gains = [1.0, kc, 30.0, 100.0];
    let label = |k: f64| {
        if k == kc {
            format!("K = {:.4} (critical damping)", number(k))
        } else {
            format!("K = {}", number(k))
        }
    };
    let mut steps =
        Plot::new("Fin servo: closed-loop unit-step responses, third-order model (4-306)")
            .y_label("fin angle θy (rad)")
            .x_range(0.0, 0.1)
            .hline(1.0, "set point")
            .caption("The first 0.1 s (the K = 1 response is slow; its figures are in the table).");
    let mut k100 = Plot::new("Fin servo, K = 100: third order (4-306) vs La neglected (4-S-2)")
        .y_label("fin angle θy (rad)")
        .x_range(0.0, 0.04);
    let mut pz = PoleZeroMap::new("Fin servo: closed-loop poles of the third-order model");
    for k in gains {
        let (wn, zeta) = fin.reduced_wn_zeta(k)?;
        for (name, model) in [
            ("third order", fin.closed_loop(k)?),
            ("La neglected", fin.reduced_closed_loop(k)?),
        ] {
            let r = sim.step_response(&model, 0, t_end)?;
            let y_end = model.dc_gain()?[(0, 0)]; // 1: a type-1 loop follows a step
            let info = r.step_info_with(0, Some(y_end), &StepInfoOptions::default())?;
            // a peak time only where there is a peak (above rounding: 0.01 %)
            let tp = if info.overshoot > 0.01 {
                info.peak_time
            } else {
                f64::NAN
            };
            println!(
                "{:>8.4} {:>9.4} {:>7.4} | {:>9} {:>9} {:>10} {:>10} | {name}",
                number(k),
                number(wn),
                number(zeta),
                figure(info.overshoot, " %"),
                figure(tp, ""),
                figure(info.rise_time, ""),
                figure(info.settling_time, ""),
            );
            if name == "third order" {
                steps = steps.response(label(k), &r, Signal::Output(0));
            }
            if k == 100.0 {
                k100 = k100.response(format!("K = 100, {name}"), &r, Signal::Output(0));
            }
        }
        let poles = fin.closed_loop_poles(k)?;
        println!(
            "{:>8} third-order closed-loop poles: {:.4}",
            "",
            roots(&poles)
        );
        pz = pz.add(label(k), &poles, &[]);
    }
    let w = logspace(0.0, 5.0, 600)?;
    let written = [
        steps.save_svg(dir.join("steps.svg"))?,
        k100.difference(0, "θy, La neglected − third order (rad)")
            .caption(
                "At K = 100 the armature's time constant (0.3 ms) is no longer negligible: the \
                 third-order loop overshoots more.",
            )
            .save_svg(dir.join("third_order_vs_reduced.svg"))?,
        BodePlot::new("Fin servo forward path G(s) = Θy/Θe, K = 1")
            .transfer_function(
                "third order (4-306)",
                &fin.forward_path_closed_form(1.0)?,
                &w,
            )
            .transfer_function("La neglected (4-S-2)", &fin.reduced_forward_path(1.0)?, &w)
            .caption(
                "The two agree up to about 1000 rad/s; above, the armature pole at 1/τa bends \
                 the third-order curve down to −270°.",
            )
            .save_svg(dir.join("bode.svg"))?,
        pz.caption(
            "One pole stays near −3000 1/s (the armature). The other two are real at K = 1 and at \
             the gain that damps the model with La neglected critically, and a complex pair at \
             K = 30 and K = 100.",
        )
        .save_svg(dir.join("closed_loop_poles.svg"))?,
    ];
    for p in &written {
        common::wrote(p);
    }
    println!("output folder: {}", dir.display());
    Ok(())
}
