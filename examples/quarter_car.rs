//! The quarter car (Example 4-11-3) over a road bump: the passive 1-DOF suspension (4-323)
//! against the active one, where the dc motor and rack (4-329) push with
//! `Va = −(kp z + kd z')`. The bump is one cosine hump of height 5 cm and length 1 s; its
//! acceleration `a = y''` drives both models (the base acceleration is the input of (4-324)
//! and the disturbance of (4-328)).
//!
//! Run with `cargo run --release --features plot --example quarter_car`; writes SVG plots
//! into the folder it prints. `DYNSYS_FAST=1` shortens the run.
mod common;

use std::f64::consts::TAU;

use dynsys::format::number;
use dynsys::models::quarter_car::{ActiveQuarterCar, QuarterCar};
use dynsys::plot::{Plot, Signal};
use dynsys::prelude::*;

const HEIGHT: f64 = 0.05; // m
const LENGTH: f64 = 1.0; // s

/// Road height y(t): one cosine hump.
fn road(t: f64) -> f64 {
    if (0.0..=LENGTH).contains(&t) {
        0.5 * HEIGHT * (1.0 - (TAU * t / LENGTH).cos())
    } else {
        0.0
    }
}

/// Base acceleration a = y''(t).
fn road_acceleration(t: f64) -> f64 {
    if (0.0..=LENGTH).contains(&t) {
        0.5 * HEIGHT * (TAU / LENGTH).powi(2) * (TAU * t / LENGTH).cos()
    } else {
        0.0
    }
}

fn peak_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("quarter_car");
    let t_end = if common::fast() { 10.0 } else { 40.0 };
    let car = QuarterCar::default();
    let active = ActiveQuarterCar::default();
    let (kp, kd) = (20.0, 10.0);

    let passive_ss = car.relative_state_space();
    let active_ss = active.closed_loop_pd(kp, kd)?;
    let sim = Rk4::new(2e-4)?; // the armature pole is at -Ra/La = -2000 1/s
    let passive = sim.forced_response(&passive_ss, &road_acceleration, &[0.0; 2], t_end)?;
    let act = sim.forced_response(&active_ss, &road_acceleration, &[0.0; 3], t_end)?;

    println!(
        "passive: m = {} kg, k = {} N/m, c = {} N-s/m: w_n = {:.4} rad/s, zeta = {:.4}",
        car.params().m,
        car.params().k,
        car.params().c,
        car.natural_frequency(),
        car.damping_ratio()
    );
    let slow = active_ss
        .damp()?
        .into_iter()
        .min_by(|a, b| a.wn.total_cmp(&b.wn))
        .ok_or("no poles")?;
    println!(
        "active (kp = {kp} V/m, kd = {kd} V-s/m, r = {} m): slowest pole w_n = {:.4} rad/s, \
         zeta = {:.4}",
        active.params().r,
        slow.wn,
        slow.zeta
    );
    let z_p = passive.output(0);
    let z_a = act.output(0);
    println!(
        "peak suspension deflection |z|: passive {:.4} m, active {:.4} m",
        peak_abs(z_p),
        peak_abs(z_a)
    );
    let n = z_p.len();
    let tail = n - n / 4;
    println!(
        "largest |z| over the last quarter of the run: passive {:.2e} m, active {:.2e} m",
        peak_abs(&z_p[tail..]),
        peak_abs(&z_a[tail..])
    );
    println!(
        "active: peak armature current {:.3} A, peak voltage {:.3} V",
        peak_abs(act.output(1)),
        peak_abs(act.output(2))
    );

    // the body height x = z + y on each run's grid
    let body = |r: &Response| -> (Vec<f64>, Vec<f64>) {
        let t = r.times().to_vec();
        let x = t
            .iter()
            .zip(r.output(0))
            .map(|(&t, z)| z + road(t))
            .collect();
        (t, x)
    };
    let (t, xp) = body(&passive);
    let (ta, xa) = body(&act);
    let y: Vec<f64> = t.iter().map(|&t| road(t)).collect();
    let peak = |x: &[f64]| 100.0 * x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // the active car has settled by 6 s; 12 s show a whole swing of the passive one
    let shown = 12.0f64.min(t_end);
    let wd = car.natural_frequency() * (1.0 - car.damping_ratio().powi(2)).sqrt();
    let passive_note = format!(
        "The passive car is lightly damped (ζ = {:.2}): it swings on with a period of {:.3} s, \
         e-fold every {:.3} s, past the {} s shown.",
        number(car.damping_ratio()),
        number(TAU / wd),
        number(1.0 / (car.damping_ratio() * car.natural_frequency())),
        number(shown)
    );
    let written = [
        Plot::new("Quarter car over a 5 cm bump: suspension deflection z = x − y")
            .y_label("deflection z (m)")
            .response("passive (4-324)", &passive, Signal::Output(0))
            .response(
                "active, dc motor + rack, PD (4-329)",
                &act,
                Signal::Output(0),
            )
            .x_range(0.0, shown)
            .caption(passive_note.clone())
            .save_svg(dir.join("deflection.svg"))?,
        Plot::new("Quarter car over a 5 cm bump: body height")
            .y_label("height (m)")
            .line("road y", &t, &y)
            .line("body x, passive", &t, &xp)
            .line("body x, active", &ta, &xa)
            .x_range(0.0, shown)
            .caption(format!(
                "The active suspension acts on the deflection z = x − y: it keeps z small (peak \
                 {:.2} cm against {:.2} cm), so its body follows the bump more closely and rises \
                 higher ({:.2} cm against {:.2} cm), then settles within 6 s. {passive_note}",
                number(100.0 * peak_abs(z_a)),
                number(100.0 * peak_abs(z_p)),
                number(peak(&xa)),
                number(peak(&xp)),
            ))
            .save_svg(dir.join("body.svg"))?,
        Plot::new("Active quarter car: armature voltage Va = −(kp z + kd z')")
            .y_label("voltage Va (V)")
            .response("Va", &act, Signal::Output(2))
            .x_range(0.0, shown)
            .save_svg(dir.join("voltage.svg"))?,
    ];
    for p in &written {
        common::wrote(p);
    }
    println!("output folder: {}", dir.display());
    Ok(())
}
