//! The dc motor (4-208) under a 12 V step: the current settles, the speed settles at
//! `Ki/(Ra Bm + Ki Kb)` per volt, and the angle grows linearly — the motor is an integrator
//! from voltage to angle (4-209). The model with La neglected is drawn beside the full one.
//!
//! Run with `cargo run --release --features plot --example dc_motor`; writes SVG plots into
//! the folder it prints (`DYNSYS_OUT` or the system temp dir). `DYNSYS_FAST=1` shortens the
//! run.
mod common;

use dynsys::format::number;
use dynsys::models::dc_motor::{DcMotor, IA, THETA, WM};
use dynsys::plot::{Plot, Signal};
use dynsys::prelude::*;
use dynsys::sim::FnInputs;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("dc_motor");
    let motor = DcMotor::default();
    let ea = 12.0;
    let t_end = if common::fast() { 0.05 } else { 0.12 };
    let sim = Rk4::new(1e-5)?;
    // inputs (ea, TL): a 12 V step, no load
    let input = FnInputs::new(2, |_t, u: &mut [f64]| {
        u[0] = ea;
        u[1] = 0.0;
    });
    let full = sim.forced_response(&motor.state_space(), &input, &[0.0; 3], t_end)?;
    let reduced = sim.forced_response(&motor.reduced_state_space(), &input, &[0.0; 2], t_end)?;

    let w_ss = ea * motor.speed_dc_gain();
    let t = full.times();
    let n = t.len();
    let theta = full.output(THETA);
    let k0 = n - n / 10;
    let slope = (theta[n - 1] - theta[k0]) / (t[n - 1] - t[k0]);
    println!("dc motor (defaults: {:?})", motor.params());
    println!(
        "  electrical time constant La/Ra          = {:.3e} s",
        motor.electrical_time_constant()
    );
    println!(
        "  mechanical time constant Ra Jm/(Ra Bm + Ki Kb) = {:.3e} s",
        motor.mechanical_time_constant()
    );
    println!(
        "  steady speed Ki ea/(Ra Bm + Ki Kb)       = {w_ss:.3} rad/s ({:.0} rpm)",
        dynsys::units::rad_s_to_rpm(w_ss)
    );
    println!(
        "  simulated speed at t_end                 = {:.3} rad/s",
        full.output(WM)[n - 1]
    );
    println!("  slope of the angle over the last 10 %    = {slope:.3} rad/s (integrator)");
    let i_peak = full.output(IA).iter().copied().fold(f64::MIN, f64::max);
    println!(
        "  peak current {i_peak:.3} A (stall current ea/Ra = {:.3} A), final {:.4} A",
        ea / motor.params().ra,
        full.output(IA)[n - 1]
    );

    // the angle's asymptote: w_ss (t - sum of the time constants)
    let lag: f64 = motor.state_space().time_constants()?.iter().sum();
    let asymptote: Vec<f64> = t.iter().map(|&t| (w_ss * (t - lag)).max(0.0)).collect();
    let full_label = "full model (4-208)";
    let dw_max = full
        .output(WM)
        .iter()
        .zip(reduced.output(WM))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let written = [
        Plot::new("dc motor: speed after a 12 V step")
            .y_label("speed ωm (rad/s)")
            .response(full_label, &full, Signal::Output(WM))
            .response("La neglected", &reduced, Signal::Output(WM))
            .difference(0, "ωm − ωm,full (rad/s)")
            .caption(format!(
                "Neglecting La changes the speed by at most {:.2} rad/s ({:.2} % of its final \
                 value), while the current builds up: La/Ra is {:.2} % of the mechanical time \
                 constant.",
                number(dw_max),
                number(100.0 * dw_max / w_ss),
                number(100.0 * motor.electrical_time_constant() / motor.mechanical_time_constant())
            ))
            .save_svg(dir.join("speed.svg"))?,
        Plot::new("dc motor: the angle grows linearly (an integrator)")
            .y_label("angle θm (rad)")
            .response(full_label, &full, Signal::Output(THETA))
            .response("La neglected", &reduced, Signal::Output(THETA))
            .line("asymptote ωss (t − Σ time constants)", t, &asymptote)
            .save_svg(dir.join("angle.svg"))?,
        Plot::new("dc motor: armature current after a 12 V step")
            .y_label("current ia (A)")
            .response(full_label, &full, Signal::Output(IA))
            .response(
                "La neglected (jumps to ea/Ra)",
                &reduced,
                Signal::Output(IA),
            )
            .x_range(0.0, 0.02)
            .caption("The first 20 ms; the current then decays to what friction needs.")
            .save_svg(dir.join("current.svg"))?,
    ];
    for p in &written {
        common::wrote(p);
    }
    println!("output folder: {}", dir.display());
    Ok(())
}
