//! Frequency-domain tour on the chapter's plants (`dynsys::freq`):
//!
//! 1. the fin servo's root locus in the preamplifier gain K (Example 4-11-1): the reduced loop
//!    (4-S-2) is critically damped at K = 7.248 (its branches meet, (4-S-4) with ζ = 1); the
//!    third-order loop (4-306) crosses the imaginary axis at the Routh gain K = 273.6;
//! 2. Bode and Nyquist of the fin servo's loop at K = 100 with its margins, the margins of the
//!    same loop sampled by a zero-order hold, and the Nyquist count of −1 at K = 400 (unstable);
//! 3. a PI speed loop around the chapter's dc motor with 20 ms of transport delay: the margins
//!    with the exact delay against Padé approximations of growing order;
//! 4. a summary figure of the four pictures.
//!
//! Run with `cargo run --release --features plot --example frequency_tour`; writes SVG plots
//! (`dynsys::plot`: RootLocusPlot, BodePlot, NyquistPlot, Plot) into the folder it prints (its
//! last line names the summary figure).
mod common;

use dynsys::freq::{Margins, frequency_grid, nyquist, root_locus, sensitivity, stability_margins};
use dynsys::models::dc_motor::DcMotor;
use dynsys::models::fin_servo::FinServo;
use dynsys::plot::{BodePlot, NyquistPlot, Plot, RootLocusPlot};
use dynsys::prelude::*;

type Failure = Box<dyn std::error::Error>;

fn main() -> Result<(), Failure> {
    let dir = common::out_dir("frequency_tour");
    let fin = FinServo::default();

    // 1. root locus in K
    let reduced = fin.reduced_forward_path(1.0)?;
    let full = fin.forward_path_closed_form(1.0)?;
    let rl2 = root_locus(&reduced)?;
    let rl3 = root_locus(&full)?;
    let b2 = rl2.breakaway[0];
    let b3 = rl3.breakaway[0];
    let x3 = rl3.crossings[0];
    println!("fin servo root locus in K (Example 4-11-1):");
    println!(
        "  La neglected (4-S-2): branches meet at s = {:.2} for K = {:.4} (critical damping; \
         FinServo::critical_gain = {:.4}); stable for every K",
        b2.s.re,
        b2.gain,
        fin.critical_gain()?
    );
    println!(
        "  third order (4-306):  branches meet at s = {:.2} for K = {:.4}; cross the axis at \
         ±{:.1}j for K = {:.3} (Routh), stable for K < {:.3}",
        b3.s.re, b3.gain, x3.w, x3.gain, rl3.stable_gains[0].1
    );
    println!(
        "  asymptotes: centroid {:.1}, angles {:?}°; {} gains on the adaptive grid",
        rl3.asymptotes.centroid,
        rl3.asymptotes.angles_deg,
        rl3.gains.len()
    );
    let locus = RootLocusPlot::new(
        "Fin servo: root locus in K (third pole at -3008 off to the left)",
    )
    .locus("third order (4-306)", &rl3)
    .locus("La neglected (4-S-2)", &rl2)
    .x_range(-1500.0, 500.0)
    .y_range(-1500.0, 1500.0)
    .caption(format!(
        "Triangles: where branches meet (La neglected: K = {:.3}, ζ = 1) and where the third-order \
             branches cross the imaginary axis (K = {:.1}: unstable beyond).",
        b2.gain, x3.gain
    ))
    .to_svg()?;

    // 2. Bode and Nyquist at K = 100
    let k = 100.0;
    let l = fin.forward_path_closed_form(k)?;
    let m = stability_margins(&l)?;
    print_margins(&format!("fin servo loop, K = {k}"), &m);
    let ny = nyquist(&l)?;
    println!(
        "  Nyquist: N = {} encirclements of -1, P = {}, Z = {} (closed loop stable: {})",
        ny.encirclements,
        ny.open_loop_unstable,
        ny.closed_loop_unstable,
        ny.closed_loop_stable()
    );
    let unstable = nyquist(&fin.forward_path_closed_form(400.0)?)?;
    println!(
        "  at K = 400: N = {}, Z = {} closed-loop poles in the right half-plane",
        unstable.encirclements, unstable.closed_loop_unstable
    );
    // the same loop behind a zero-order hold: the margins shrink as the sample time grows
    for ts in [1e-4, 1e-3, 2e-3] {
        let md = stability_margins(&l.c2d(ts, C2d::Zoh)?)?;
        println!(
            "  sampled (ZOH, Ts = {:.1} ms): GM = {:.3} at {:.1} rad/s, PM = {:.2}° at {:.1} \
             rad/s, DM = {:.3} ms ({:.2} samples), stable: {}",
            ts * 1e3,
            md.gain_margin,
            md.phase_crossover,
            md.phase_margin,
            md.gain_crossover,
            md.delay_margin * 1e3,
            md.delay_margin / ts,
            md.stable == Some(true)
        );
    }
    let s = sensitivity(&l, &TransferFunction::gain(1.0))?;
    let ms = dynsys::freq::peak_gain(&s)?;
    println!(
        "  sensitivity peak Ms = {:.4} at {:.1} rad/s = 1 / stability margin {:.4}",
        ms.value, ms.frequency, m.stability_margin
    );
    let w = frequency_grid(&l)?;
    let bode = BodePlot::new(format!(
        "Fin servo loop L(s), K = {k}: Bode plot with margins"
    ))
    .system_on(format!("K = {k}"), &l, &w)
    .margins(&m)
    .to_svg()?;
    let nyq = NyquistPlot::new("Fin servo loop: Nyquist, K = 100 (stable) and K = 400 (unstable)")
        .nyquist(format!("K = {k}"), &ny)
        .nyquist("K = 400", &unstable)
        .max_magnitude(2.0)
        .to_svg()?;

    // 3. a delayed loop: PI around the dc motor's speed, 20 ms of delay
    let motor = DcMotor::default();
    let plant = motor.speed_over_ea();
    let slow = plant
        .poles()?
        .iter()
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let pi = TransferFunction::new(&[0.02, -0.02 * slow], &[1.0, 0.0])?; // 0.02 (s + 65.1) / s
    let td = 0.02;
    let delayed = DelayedSystem::from_transfer_function(&pi.series(&plant)?, td, 0.0)?;
    let exact = stability_margins(&delayed)?;
    print_margins("PI + dc motor speed + 20 ms delay (exact e^{-sT})", &exact);
    println!(
        "  {:>6} {:>12} {:>12} {:>12} {:>12}",
        "Padé n", "PM (deg)", "PM error", "GM error", "DM error (s)"
    );
    let mut errors = Vec::new();
    for n in 1..=8 {
        let mp = stability_margins(&delayed.pade(n)?)?;
        let (epm, egm, edm) = (
            mp.phase_margin - exact.phase_margin,
            mp.gain_margin / exact.gain_margin - 1.0,
            mp.delay_margin - exact.delay_margin,
        );
        println!(
            "  {n:>6} {:>12.6} {epm:>12.3e} {egm:>12.3e} {edm:>12.3e}",
            mp.phase_margin
        );
        errors.push((n as f64, epm.abs(), egm.abs()));
    }
    // an error of 0 (rounding) is drawn at 1e-16, the log axis's floor
    let floor = |x: f64| x.max(1e-16);
    let orders: Vec<f64> = errors.iter().map(|e| e.0).collect();
    let pm_err: Vec<f64> = errors.iter().map(|e| floor(e.1)).collect();
    let gm_err: Vec<f64> = errors.iter().map(|e| floor(e.2)).collect();
    let pade =
        Plot::new("Motor PI loop, 20 ms delay: margins with Padé(n) against the exact delay")
            .x_label("Padé order n")
            .y_label("error (an error of 0 drawn at 1e-16)")
            .log_y()
            .line("phase margin error (degrees)", &orders, &pm_err)
            .line("gain margin, relative error", &orders, &gm_err)
            .to_svg()?;

    // the pictures, one file each, then the summary of all four
    let mut written = Vec::new();
    for (file, svg) in [
        ("root_locus.svg", &locus),
        ("bode.svg", &bode),
        ("nyquist.svg", &nyq),
        ("pade_margins.svg", &pade),
    ] {
        let path = dir.join(file);
        std::fs::write(&path, svg)?;
        written.push(path);
    }
    let summary = dir.join("summary.svg");
    std::fs::write(&summary, common::svg_grid(&[&locus, &bode, &nyq, &pade], 2))?;
    for p in &written {
        println!("wrote {}", p.display());
    }
    println!("output folder: {}", dir.display());
    println!(
        "summary figure: {} (fin servo: critical damping at K = {:.3}, unstable beyond K = {:.1}; \
         K = {k}: GM = {:.2}, PM = {:.1}°; motor loop with 20 ms delay: PM = {:.1}°, DM = {:.1} ms)",
        summary.display(),
        b2.gain,
        x3.gain,
        m.gain_margin,
        m.phase_margin,
        exact.phase_margin,
        1e3 * exact.delay_margin
    );
    Ok(())
}

fn print_margins(what: &str, m: &Margins) {
    println!("{what}:");
    println!(
        "  gain margin {:.4} ({:.2} dB) at {:.2} rad/s; phase margin {:.3}° at {:.2} rad/s",
        m.gain_margin,
        20.0 * m.gain_margin.log10(),
        m.phase_crossover,
        m.phase_margin,
        m.gain_crossover
    );
    println!(
        "  delay margin {:.4e} s; stability margin {:.4} at {:.2} rad/s; {} phase and {} gain \
         crossovers; closed loop stable: {:?}",
        m.delay_margin,
        m.stability_margin,
        m.stability_margin_frequency,
        m.phase_crossovers.len(),
        m.gain_crossovers.len(),
        m.stable
    );
}
