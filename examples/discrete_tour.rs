//! The chapter in sampled time: the dc motor (4-208) and the fin servo loop (4-S-2, 4-S-5)
//! discretised at several rates with each method, step responses of continuous and sampled
//! models, where Tustin's frequency warping shows, and the exact zero-order-hold stepper
//! against RK4 on a stiff dc motor at h = 1 ms. Pictures go to the output folder printed at
//! the end.
//!
//! Run with `cargo run --release --features plot --example discrete_tour`.
mod common;

use common::{Series, plot};
use dynsys::models::dc_motor::{DcMotor, DcMotorParams};
use dynsys::models::fin_servo::FinServo;
use dynsys::prelude::*;

/// A sampled signal drawn as a staircase (each sample held until the next).
fn staircase(t: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for k in 0..t.len() {
        xs.push(t[k]);
        ys.push(y[k]);
        if k + 1 < t.len() {
            xs.push(t[k + 1]);
            ys.push(y[k]);
        }
    }
    (xs, ys)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = common::out_dir("discrete_tour");
    let fast = common::fast();

    // ---------------------------------------------------------------------------- dc motor
    let motor = DcMotor::default();
    let speed = motor.voltage_to_speed(); // ea [V] -> wm [rad/s]
    println!(
        "dc motor (4-208), speed per volt: continuous poles {:?}",
        speed.poles()?
    );
    println!(
        "\nsampled dc motor, ea -> wm: poles in z, dc gain G(1), damping of the poles via ln z / Ts"
    );
    println!(
        "  {:<10} {:<10} {:<44} {:>10}",
        "rate", "method", "poles (the state theta keeps z = 1)", "dc gain"
    );
    let methods: [(&str, C2d); 5] = [
        ("zoh", C2d::Zoh),
        ("foh", C2d::Foh),
        ("tustin", C2d::Tustin),
        ("matched", C2d::Matched),
        ("impulse", C2d::Impulse),
    ];
    for rate in [10_000.0, 1_000.0, 250.0] {
        let ts = 1.0 / rate;
        for (name, m) in methods {
            let d = speed.c2d(ts, m)?;
            let poles: Vec<String> = d.poles()?.iter().map(|z| format!("{:.6}", z.re)).collect();
            println!(
                "  {:<10} {:<10} {:<44} {:>10.4}",
                format!("{rate} Hz"),
                name,
                poles.join(", "),
                d.dc_gain()?[(0, 0)]
            );
        }
    }
    let d = speed.c2d(1e-3, C2d::Zoh)?;
    let (cont, disc) = (speed.damp()?, d.damp()?);
    println!(
        "  1 kHz zoh: z = e^(s Ts), so ln z / Ts gives back w_n {:.3}, {:.3} rad/s (continuous \
         {:.3}, {:.3}); Tustin's pole at 250 Hz is negative (the map of s = -1935 is -0.589): \
         an oscillating sample sequence the motor does not have",
        disc[0].wn, disc[1].wn, cont[0].wn, cont[1].wn
    );

    // step responses of the continuous motor and the zoh-sampled ones
    let t_end = 0.06;
    let exact = Zoh::new(1e-5)?.step_response(&speed, 0, t_end)?;
    let (tc, yc) = (
        common::thin(exact.times(), 600),
        common::thin(exact.output(0), 600),
    );
    let mut curves = vec![(tc, yc, "continuous".to_string())];
    for rate in [1_000.0, 200.0] {
        let d = speed.c2d(1.0 / rate, C2d::Zoh)?;
        let r = Rk4::new(1.0)?.step_response(&d, 0, t_end)?; // a discrete model runs its samples
        let (x, y) = staircase(r.times(), r.output(0));
        curves.push((x, y, format!("zoh {rate} Hz (samples held)")));
    }
    let series: Vec<Series> = curves
        .iter()
        .map(|(x, y, l)| Series::new(l.clone(), x, y))
        .collect();
    plot(
        &dir,
        "motor_step.svg",
        "dc motor speed, 1 V step: continuous and sampled (zero-order hold)",
        "t [s]",
        "wm [rad/s]",
        &series,
    )?;

    // ------------------------------------------------------------------- fin servo loop
    // forward path with La neglected, K = 10 (4-S-2): 45000 / (s (s + 361.2)); the sampled-data
    // loop samples the error, holds the drive: zoh of the forward path, closed in z
    let servo = FinServo::default();
    let k = 10.0;
    let g = servo.reduced_forward_path(k)?;
    let one = TransferFunction::gain(1.0);
    let cl = g.feedback(&one)?;
    let (wn, zeta) = dynsys::analysis::second_order(cl.normalized().den())?;
    println!(
        "\nfin servo loop, K = {k}: continuous w_n = {wn:.1} rad/s, zeta = {zeta:.3} (4-S-3, 4-S-4)"
    );
    println!(
        "  {:<10} {:>10} {:>12} {:>12} {:>10}",
        "rate", "max |z|", "overshoot %", "w_n rad/s", "zeta"
    );
    let (t_end, t_plot) = (0.5, 0.1);
    let reference = Zoh::new(1e-5)?.step_response(&cl.to_state_space()?, 0, t_plot)?;
    let mut loops = vec![(
        common::thin(reference.times(), 600),
        common::thin(reference.output(0), 600),
        "continuous loop".to_string(),
    )];
    let mut unstable_from = None;
    for rate in [5_000.0, 1_000.0, 400.0, 200.0, 100.0, 50.0, 25.0] {
        let ts = 1.0 / rate;
        let gd = g.c2d(ts, C2d::Zoh)?;
        let cld = gd.feedback(&one)?;
        let p = cld.poles()?;
        let rmax = p.iter().fold(0.0f64, |m, z| m.max(z.norm()));
        let info = cld.damp()?;
        let r = Rk4::new(1.0)?.step_response(&cld.to_state_space()?, 0, t_end)?;
        let overshoot = if cld.is_stable()? {
            format!("{:.2}", r.step_info()?.overshoot)
        } else {
            unstable_from.get_or_insert(rate);
            "unstable".into()
        };
        println!(
            "  {:<10} {rmax:>10.4} {overshoot:>12} {:>12.1} {:>10.3}",
            format!("{rate} Hz"),
            info[0].wn,
            info[0].zeta
        );
        if [1_000.0, 200.0, 50.0].contains(&rate) {
            let keep = r
                .times()
                .iter()
                .take_while(|&&t| t <= t_plot + 1e-12)
                .count();
            let (x, y) = staircase(&r.times()[..keep], &r.output(0)[..keep]);
            loops.push((x, y, format!("sampled loop {rate} Hz")));
        }
    }
    let series: Vec<Series> = loops
        .iter()
        .map(|(x, y, l)| Series::new(l.clone(), x, y))
        .collect();
    plot(
        &dir,
        "fin_servo_loop.svg",
        "fin servo loop, K = 10, unit step: continuous vs sampled-data (zoh plant, closed in z)",
        "t [s]",
        "theta_y [rad]",
        &series,
    )?;
    // each method on the closed loop itself, at 1 kHz
    println!(
        "  the continuous loop discretised by each method at 1 kHz, y after 10 ms (zoh is exact \
         for a step: its samples are the continuous response; foh and Tustin read the step as a \
         ramp over the sample before it):"
    );
    let y_c = reference.output(0)[reference.times().iter().position(|&t| t >= 0.01).unwrap()];
    for (name, m) in methods
        .iter()
        .chain(&[("prewarp wn", C2d::TustinPrewarp { omega: wn })])
    {
        let d = cl.c2d(1e-3, *m)?.to_state_space()?;
        let r = Rk4::new(1.0)?.step_response(&d, 0, 0.01)?;
        let y = *r.output(0).last().unwrap();
        println!(
            "    {name:<12} {y:.6}   (continuous {y_c:.6}, difference {:+.2e})",
            y - y_c
        );
    }

    // ------------------------------------------------------------- Tustin's warping
    // a lightly damped loop, K = 100: w_n = 670.8 rad/s, zeta = 0.27, sampled at 500 Hz
    let k = 100.0;
    let cl = servo.reduced_forward_path(k)?.feedback(&one)?;
    let (wn, zeta) = dynsys::analysis::second_order(cl.normalized().den())?;
    let ts = 1.0 / 500.0;
    let nyquist = std::f64::consts::PI / ts;
    let n_w = if fast { 200 } else { 800 };
    // up to 0.97 of Nyquist: Tustin's zeros at z = −1 send |G| to 0 at Nyquist itself
    let w = dynsys::analysis::logspace(2.0, (0.97 * nyquist).log10(), n_w)?;
    let db = |g: &[Complex64]| -> Vec<f64> { g.iter().map(|z| 20.0 * z.norm().log10()).collect() };
    let peak = |g: &[Complex64]| -> f64 {
        let (mut best, mut at) = (0.0, 0.0);
        for (z, &wk) in g.iter().zip(&w) {
            if z.norm() > best {
                best = z.norm();
                at = wk;
            }
        }
        at
    };
    let w_peak = peak(&cl.freq_response(&w));
    let bode: Vec<(String, Vec<Complex64>)> = vec![
        ("continuous".to_string(), cl.freq_response(&w)),
        ("zoh".to_string(), cl.c2d(ts, C2d::Zoh)?.freq_response(&w)),
        (
            "tustin".to_string(),
            cl.c2d(ts, C2d::Tustin)?.freq_response(&w),
        ),
        (
            format!("tustin prewarped at {w_peak:.0} rad/s"),
            cl.c2d(ts, C2d::TustinPrewarp { omega: w_peak })?
                .freq_response(&w),
        ),
        (
            "matched".to_string(),
            cl.c2d(ts, C2d::Matched)?.freq_response(&w),
        ),
    ];
    println!(
        "\nTustin's warping: fin servo loop K = {k} (w_n = {wn:.1} rad/s, zeta = {zeta:.3}) at 500 Hz \
         (Nyquist {nyquist:.0} rad/s)"
    );
    let warped = 2.0 / ts * (w_peak * ts / 2.0).atan();
    println!("  resonance peak (grid of {n_w} frequencies):");
    for (name, g) in &bode {
        println!("    {name:<32} {:8.1} rad/s", peak(g));
    }
    println!(
        "  Tustin maps w to (2/Ts) atan(w Ts / 2): the peak at {w_peak:.1} rad/s lands at \
         {warped:.1} rad/s; prewarping at {w_peak:.1} rad/s puts it back"
    );
    // on a logarithmic frequency axis, the resonance and Nyquist marked
    let mut warping = dynsys::plot::Plot::new(
        "fin servo loop K = 100 sampled at 500 Hz: |G| up to Nyquist (1571 rad/s)",
    )
    .x_label("frequency w [rad/s]")
    .y_label("|G| [dB]")
    .log_x();
    for (name, g) in &bode {
        warping = warping.line(name.clone(), &w, &db(g));
    }
    warping
        .vline(w_peak, format!("resonance {w_peak:.0} rad/s"))
        .save_svg(dir.join("tustin_warping.svg"))?;

    // --------------------------------------------- the zoh stepper against RK4, stiff
    let stiff = DcMotor::new(DcMotorParams {
        la: 2e-4,
        ..DcMotorParams::default()
    })?
    .voltage_to_speed();
    let fastest = stiff.poles()?.iter().fold(0.0f64, |m, p| m.max(p.norm()));
    let h = 1e-3;
    let t_end = 0.1;
    println!(
        "\nstiff dc motor (La = 0.2 mH): fastest pole {fastest:.0} 1/s, h |lambda| = {:.1} at h = 1 ms \
         (RK4 is stable for h |lambda| < 2.79)",
        h * fastest
    );
    let fine = if fast { 1e-5 } else { 1e-6 };
    let truth = Rk4::new(fine)?.step_response(&stiff, 0, t_end)?;
    let zoh = Zoh::new(h)?.step_response(&stiff, 0, t_end)?;
    let stride = (h / fine).round() as usize;
    let zoh_err = zoh
        .output(0)
        .iter()
        .enumerate()
        .map(|(k, y)| (y - truth.output(0)[k * stride]).abs())
        .fold(0.0f64, f64::max);
    let y_final = *truth.output(0).last().unwrap();
    println!(
        "  Zoh at h = 1 ms vs RK4 at h = {fine:e}: max difference {zoh_err:.2e} rad/s \
         ({:.1e} of the final speed {y_final:.2} rad/s)",
        zoh_err / y_final
    );
    let rk4_note = match Rk4::new(h)?.step_response(&stiff, 0, t_end) {
        Ok(r) => {
            let peak = r.output(0).iter().fold(0.0f64, |m, y| m.max(y.abs()));
            format!("RK4 at h = 1 ms runs away: |wm| reaches {peak:.1e} rad/s")
        }
        Err(e) => format!("RK4 at h = 1 ms refuses or diverges: {e}"),
    };
    println!("  {rk4_note}");
    // the error against the reference on each method's own samples
    let error_of = |r: &Response, step: f64| -> (Vec<f64>, Vec<f64>) {
        let stride = (step / fine).round() as usize;
        let t = r.times().to_vec();
        let e = r
            .output(0)
            .iter()
            .enumerate()
            .map(|(k, y)| (y - truth.output(0)[k * stride]).abs().max(1e-17).log10())
            .collect();
        (t, e)
    };
    let rk4_stable = Rk4::new(2e-4)?.step_response(&stiff, 0, t_end)?;
    // beyond RK4's stability region (h |lambda| = 3.0 > 2.785) the run is refused, naming the
    // mode and the largest stable step
    let rk4_past = Rk4::new(3e-4)?.step_response(&stiff, 0, 0.03);
    if let Err(e) = &rk4_past {
        println!("  RK4 at h = 0.3 ms is refused: {e}");
    }
    let (tz, ez) = error_of(&zoh, h);
    let (ts2, es2) = error_of(&rk4_stable, 2e-4);
    let past = rk4_past.as_ref().ok().map(|r| error_of(r, 3e-4));
    let (tx, ty) = (
        common::thin(truth.times(), 800),
        common::thin(truth.output(0), 800),
    );
    plot(
        &dir,
        "stiff_motor.svg",
        "stiff dc motor (La = 0.2 mH), 1 V step: the exact hold at h = 1 ms",
        "t [s]",
        "wm [rad/s]",
        &[
            Series::new(format!("RK4 h = {fine:e} (reference)"), &tx, &ty),
            Series::new(
                "Zoh h = 1 ms (its samples, exact)",
                zoh.times(),
                zoh.output(0),
            ),
            Series::new(
                "RK4 h = 0.2 ms (h |lambda| = 2.0, stable)",
                rk4_stable.times(),
                rk4_stable.output(0),
            ),
        ],
    )?;
    plot(
        &dir,
        "stiff_motor_error.svg",
        "stiff dc motor: log10 of the error against the reference, at each method's samples",
        "t [s]",
        "log10 |error| [rad/s]",
        &[
            Series::new("Zoh h = 1 ms (h |lambda| = 9.9)", &tz, &ez),
            Series::new("RK4 h = 0.2 ms (h |lambda| = 2.0)", &ts2, &es2),
        ]
        .into_iter()
        .chain(
            past.as_ref()
                .map(|(t, e)| Series::new("RK4 h = 0.3 ms (h |lambda| = 3.0: unstable)", t, e)),
        )
        .collect::<Vec<_>>(),
    )?;

    // d2c brings the sampled motor back
    let back = speed.c2d(1e-3, C2d::Zoh)?.d2c(D2c::Zoh)?;
    let e = (back.a() - speed.a()).norm() / speed.a().norm();
    println!("\nd2c(c2d(motor, zoh, 1 ms), zoh) = motor to {e:.1e} (normwise relative, A)");

    println!("\npictures: {}", dir.display());
    println!(
        "summary: Zoh at h = 1 ms (h|lambda| = {:.0}) follows the stiff motor to {:.0e} of its \
         speed where RK4 is refused (its step unstable); the sampled fin-servo loop (K = 10) {}; Tustin at 500 Hz \
         moves the K = 100 resonance from {w_peak:.0} to {warped:.0} rad/s, prewarping puts it \
         back",
        h * fastest,
        zoh_err / y_final,
        unstable_from.map_or("stays stable at every rate tried".to_string(), |r| format!(
            "goes unstable at {r} Hz"
        ))
    );
    Ok(())
}
