//! Sun tracker (Fig. 4-80 … 4-83): the error discriminator's characteristic, and the closed
//! loop acquiring the sun from a large initial error through the saturated region, compared
//! with its linearisation at alpha = 0.
//!
//! Run with `cargo run --release --features plot --example sun_tracker`; writes SVG plots into
//! the folder it prints. `DYNSYS_FAST=1` for a short run.
mod common;

use dynsys::format::{complex, matrix, number};
use dynsys::linearize::linearize;
use dynsys::models::sun_tracker::SunTracker;
use dynsys::plot::Plot;
use dynsys::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("sun_tracker");
    let fast = common::fast();
    let st = SunTracker::default();
    let p = *st.params();
    let [b1, b2, b3] = st.region_boundaries();
    println!(
        "slit W = {} mm at L = {} mm, cells C = {} mm, I = {} mA",
        1e3 * p.w,
        1e3 * p.l,
        1e3 * p.c,
        1e3 * p.i
    );
    println!(
        "discriminator regions: linear to {:.2}°, saturated to {:.2}°, signal ends at {:.2}°",
        b1.atan().to_degrees(),
        b2.atan().to_degrees(),
        b3.atan().to_degrees()
    );
    println!(
        "sensor gain k_s = R_F 4 L I / W = {:.1} V/rad",
        st.sensor_gain()
    );
    let lin = st.linearized();
    let ad = linearize(&st, &[0.0, 0.0], &[0.0])?;
    println!(
        "exact AD Jacobian at alpha = 0 vs the closed form: max difference / largest entry = {:.1e}",
        (ad.a() - lin.a()).abs().max() / lin.a().abs().max()
    );
    println!("linearised loop at alpha = 0: A =\n{}", matrix(lin.a()));
    for info in lin.damp()? {
        println!(
            "  pole {:.5}: w_n = {:.4} rad/s, zeta = {:.3}",
            complex(info.pole),
            number(info.wn),
            number(info.zeta)
        );
    }
    println!("forward path G(s) =\n{}", st.forward_path());

    // 1. the characteristic of Fig. 4-82
    let n = 1201;
    let amax = 60f64.to_radians();
    let alpha: Vec<f64> = (0..n)
        .map(|k| -amax + 2.0 * amax * k as f64 / (n - 1) as f64)
        .collect();
    let deg: Vec<f64> = alpha.iter().map(|a| a.to_degrees()).collect();
    let (mut ia, mut ib, mut diff) = (Vec::new(), Vec::new(), Vec::new());
    for &a in &alpha {
        let (x, y) = st.cell_currents(a);
        ia.push(1e3 * x);
        ib.push(1e3 * y);
        diff.push(1e3 * (x - y));
    }
    common::wrote(
        &Plot::new("Error discriminator (Fig. 4-82): cell currents vs pointing error")
            .x_label("pointing error α (°)")
            .y_label("current (mA)")
            .line("ia − ib (to the op-amp)", &deg, &diff)
            .line("ia (cell A)", &deg, &ia)
            .line("ib (cell B)", &deg, &ib)
            .caption(format!(
                "Linear up to {:.3}°, saturated up to {:.3}°, falling to zero at {:.3}°, beyond \
                 which no light reaches the cells.",
                number(b1.atan().to_degrees()),
                number(b2.atan().to_degrees()),
                number(b3.atan().to_degrees())
            ))
            .save_svg(dir.join("sun_tracker_discriminator.svg"))?,
    );

    // 2. acquisition from several initial errors (theta_r constant, vehicle at rest at 0)
    let sim = Rk4::new(if fast { 2e-4 } else { 2e-5 })?;
    let t_end = if fast { 0.5 } else { 0.8 };
    let mut curves = Vec::new();
    let mut volts = Vec::new();
    for a0_deg in [2.0f64, 20.0, 40.0, 45.0, 50.0] {
        let a0 = a0_deg.to_radians();
        let r = sim.forced_response(&st, &|_t: f64| a0, &[0.0, 0.0], t_end)?;
        let err: Vec<f64> = r.output(1).iter().map(|a| a.to_degrees()).collect();
        let acquired = r
            .times()
            .iter()
            .zip(&err)
            .rev()
            .take_while(|(_, e)| e.abs() < 0.1)
            .last()
            .map(|(t, _)| *t);
        match acquired {
            Some(t) => println!(
                "initial error {a0_deg:>4}°: within 0.1° of the sun from t = {:.0} ms on, \
                 peak motor speed {:.1} rad/s",
                1e3 * t,
                r.state(1).iter().copied().fold(0.0, f64::max)
            ),
            None => println!(
                "initial error {a0_deg:>4}°: not acquired (final error {:.1}°: beyond {:.1}° the \
                 cells see no light)",
                err.last().copied().unwrap_or(f64::NAN),
                b3.atan().to_degrees()
            ),
        }
        let t_ms: Vec<f64> = r.times().iter().map(|t| 1e3 * t).collect();
        if a0_deg == 40.0 {
            let li = sim.forced_response(&lin, &|_t: f64| a0, &[0.0, 0.0], t_end)?;
            let lerr: Vec<f64> = li.output(1).iter().map(|a| a.to_degrees()).collect();
            curves.push((format!("linearised, {a0_deg}°"), t_ms.clone(), lerr.clone()));
            let ea: Vec<f64> = r
                .times()
                .iter()
                .zip(r.state(0).iter().zip(r.state(1)))
                .map(|(_, (&th, &w))| st.signals(&[th, w], a0).e_a)
                .collect();
            volts.push((format!("nonlinear, {a0_deg}°"), t_ms.clone(), ea.clone()));
        }
        curves.push((format!("nonlinear, {a0_deg}°"), t_ms.clone(), err.clone()));
    }
    let acquisition = curves.iter().fold(
        Plot::new("Sun tracker acquiring the sun: pointing error α(t)")
            .x_label("time t (ms)")
            .y_label("pointing error α (°)")
            .caption(
                "From 50° the cells see no light and the tracker never moves; from 20° to 45° the \
                 saturated discriminator limits the motor voltage, so the error falls at a \
                 limited rate. The linearised loop (from 40°) knows no saturation.",
            ),
        |p, (label, t, y)| p.line(label.clone(), t, y),
    );
    common::wrote(&acquisition.save_svg(dir.join("sun_tracker_acquisition.svg"))?);
    let voltage = volts.iter().fold(
        Plot::new("Motor voltage ea while acquiring from 40° (saturated discriminator)")
            .x_label("time t (ms)")
            .y_label("motor voltage ea (V)"),
        |p, (label, t, y)| p.line(label.clone(), t, y),
    );
    common::wrote(&voltage.save_svg(dir.join("sun_tracker_motor_voltage.svg"))?);
    println!("output folder: {}", dir.display());
    Ok(())
}
