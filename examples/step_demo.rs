//! The RK4 core on the fin servo's closed loop (La neglected): unit-step responses for several
//! K, drawn into an SVG file.
mod common;

use dynsys::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("step_demo");
    let t_end = if common::fast() { 0.05 } else { 0.1 };
    let sim = Rk4::new(1e-5)?;
    let mut curves = Vec::new();
    for k in [1.0, 10.0, 100.0] {
        // G = 4500 K / (s (s + 361.2)) (4-S-2) under unity feedback (4-S-5)
        let g = TransferFunction::new(&[4500.0 * k], &[1.0, 361.2, 0.0])?;
        let cl = g.feedback(&TransferFunction::gain(1.0))?.to_state_space()?;
        let r = sim.step(&cl, t_end)?;
        println!(
            "K = {k:>5}: y(t_end) = {:.6}",
            r.output(0).last().copied().unwrap_or(f64::NAN)
        );
        curves.push((
            k,
            common::thin(r.times(), 2000),
            common::thin(r.output(0), 2000),
        ));
    }
    let series: Vec<common::Series> = curves
        .iter()
        .map(|(k, t, y)| common::Series::new(format!("K = {k}"), t, y))
        .collect();
    let path = common::plot(
        &dir,
        "fin_servo_steps.svg",
        "Fin servo, unit-step responses (La neglected)",
        "time t (s)",
        "fin angle theta_y (rad)",
        &series,
    )?;
    println!("wrote {}", path.display());
    println!("output folder: {}", dir.display());
    Ok(())
}
