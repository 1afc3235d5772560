//! Frequency-domain tour on the chapter's plants (`dynsys::freq`):
//!
//! 1. the fin servo's root locus in the preamplifier gain K (Example 4-11-1): the reduced loop
//!    (4-S-2) is critically damped at K = 7.248 (its branches meet, (4-S-4) with ζ = 1); the
//!    third-order loop (4-306) crosses the imaginary axis at the Routh gain K = 273.6;
//! 2. Bode and Nyquist of the fin servo's loop at K = 100 with its margins, and the Nyquist
//!    count of −1 at K = 400 (unstable);
//! 3. a PI speed loop around the chapter's dc motor with 20 ms of transport delay: the margins
//!    with the exact delay against Padé approximations of growing order;
//! 4. a summary figure of the four pictures.
//!
//! Run with `cargo run --release --example frequency_tour`; writes SVG plots into the folder it
//! prints (its last line names the summary figure).
mod common;

use dynsys::freq::{
    Margins, bode, frequency_grid, nyquist, root_locus, sensitivity, stability_margins,
};
use dynsys::models::dc_motor::DcMotor;
use dynsys::models::fin_servo::FinServo;
use dynsys::prelude::*;
use plotters::coord::Shift;
use plotters::prelude::*;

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
    let locus = locus_panel(&rl2, &rl3);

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
    let s = sensitivity(&l, &TransferFunction::gain(1.0))?;
    let ms = dynsys::freq::peak_gain(&s)?;
    println!(
        "  sensitivity peak Ms = {:.4} at {:.1} rad/s = 1 / stability margin {:.4}",
        ms.value, ms.frequency, m.stability_margin
    );
    let w = frequency_grid(&l)?;
    let b = bode(&l, &w)?;
    let ch = b.channel(0, 0)?;
    let (mag, phase) = bode_panels(&ch.w, &ch.magnitude_db, &ch.phase_deg, &m, k);
    let nyq = nyquist_panel(&ny, &m);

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
    let pade = pade_panel(&errors);

    // the pictures, one file each, then the summary of all four
    let mut written = Vec::new();
    for (file, panel) in [
        ("root_locus.svg", &locus),
        ("bode_magnitude.svg", &mag),
        ("bode_phase.svg", &phase),
        ("nyquist.svg", &nyq),
        ("pade_margins.svg", &pade),
    ] {
        let path = dir.join(file);
        {
            let root = SVGBackend::new(&path, (900, 600)).into_drawing_area();
            root.fill(&WHITE).map_err(text)?;
            draw(&root, panel)?;
            root.present().map_err(text)?;
        }
        written.push(path);
    }
    let summary = dir.join("summary.svg");
    {
        let root = SVGBackend::new(&summary, (1400, 1000)).into_drawing_area();
        root.fill(&WHITE).map_err(text)?;
        let areas = root.split_evenly((2, 2));
        for (area, panel) in areas.iter().zip([&locus, &mag, &nyq, &pade]) {
            draw(area, panel)?;
        }
        root.present().map_err(text)?;
    }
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

// ------------------------------------------------------------------------------------------
// the pictures: a panel is curves and marks in a window, drawn into any drawing area

/// Line colours (blue, vermilion, green, black, purple, orange).
const COLORS: [RGBColor; 6] = [
    RGBColor(0, 90, 181),
    RGBColor(213, 94, 0),
    RGBColor(0, 140, 70),
    RGBColor(0, 0, 0),
    RGBColor(150, 60, 170),
    RGBColor(230, 159, 0),
];

struct Curve {
    label: Option<String>,
    pts: Vec<(f64, f64)>,
    color: RGBColor,
    width: u32,
}

struct Mark {
    at: (f64, f64),
    text: String,
    color: RGBColor,
    /// Where the text starts, in pixels from the point (x right, y down).
    offset: (i32, i32),
}

/// Text right of and above its point.
const ABOVE: (i32, i32) = (6, -18);
/// Text right of and below its point.
const BELOW: (i32, i32) = (6, 6);

struct Panel {
    title: String,
    legend: SeriesLabelPosition,
    x_label: String,
    y_label: String,
    x: (f64, f64),
    y: (f64, f64),
    log_x: bool,
    curves: Vec<Curve>,
    marks: Vec<Mark>,
}

fn text(e: impl std::fmt::Display) -> Failure {
    e.to_string().into()
}

fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<(), Failure> {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&p.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70);
    if p.log_x {
        let mut chart = builder
            .build_cartesian_2d((p.x.0..p.x.1).log_scale(), p.y.0..p.y.1)
            .map_err(text)?;
        chart
            .configure_mesh()
            .x_desc(&p.x_label)
            .y_desc(&p.y_label)
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(text)?;
        fill(&mut chart, p)
    } else {
        let mut chart = builder
            .build_cartesian_2d(p.x.0..p.x.1, p.y.0..p.y.1)
            .map_err(text)?;
        chart
            .configure_mesh()
            .x_desc(&p.x_label)
            .y_desc(&p.y_label)
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(text)?;
        fill(&mut chart, p)
    }
}

fn fill<'a, DB: DrawingBackend + 'a, X: Ranged<ValueType = f64>>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, plotters::coord::types::RangedCoordf64>>,
    p: &Panel,
) -> Result<(), Failure> {
    let inside = |(x, y): (f64, f64)| {
        x.is_finite() && y.is_finite() && x >= p.x.0 && x <= p.x.1 && y >= p.y.0 && y <= p.y.1
    };
    for c in &p.curves {
        // split the curve where it leaves the window, so no line crosses the frame
        let mut pieces: Vec<Vec<(f64, f64)>> = vec![vec![]];
        for &pt in &c.pts {
            if inside(pt) {
                if let Some(last) = pieces.last_mut() {
                    last.push(pt);
                }
            } else if pieces.last().is_some_and(|l| !l.is_empty()) {
                pieces.push(vec![]);
            }
        }
        let style = c.color.stroke_width(c.width);
        for (i, piece) in pieces.into_iter().filter(|v| v.len() > 1).enumerate() {
            let series = chart
                .draw_series(LineSeries::new(piece, style))
                .map_err(text)?;
            if let (Some(label), 0) = (&c.label, i) {
                let color = c.color;
                series.label(label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
        }
    }
    for m in p.marks.iter().filter(|m| inside(m.at)) {
        // a dot at the point, its text a little right of and above it
        let color = m.color;
        let mark = EmptyElement::at(m.at)
            + Circle::new((0, 0), 5, color.filled())
            + Text::new(
                m.text.clone(),
                m.offset,
                ("sans-serif", 14).into_font().color(&color),
            );
        chart.draw_series(std::iter::once(mark)).map_err(text)?;
    }
    if p.curves.iter().any(|c| c.label.is_some()) {
        chart
            .configure_series_labels()
            .position(p.legend.clone())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(text)?;
    }
    Ok(())
}

fn locus_panel(rl2: &dynsys::freq::RootLocus, rl3: &dynsys::freq::RootLocus) -> Panel {
    let mut curves = Vec::new();
    for (rl, color, name) in [
        (rl3, COLORS[0], "third order (4-306)"),
        (rl2, COLORS[1], "La neglected (4-S-2)"),
    ] {
        for b in 0..rl.n_branches() {
            curves.push(Curve {
                label: (b == 0).then(|| name.to_string()),
                pts: rl.branch(b).iter().map(|z| (z.re, z.im)).collect(),
                color,
                width: 2,
            });
        }
    }
    // the imaginary axis
    curves.push(Curve {
        label: None,
        pts: vec![(0.0, -1500.0), (0.0, 1500.0)],
        color: RGBColor(150, 150, 150),
        width: 1,
    });
    let mut marks = Vec::new();
    for p in rl3.poles.iter().chain(&rl2.poles) {
        marks.push(Mark {
            at: (p.re, p.im),
            text: String::new(),
            color: BLACK,
            offset: ABOVE,
        });
    }
    let b2 = rl2.breakaway[0];
    marks.push(Mark {
        at: (b2.s.re, 0.0),
        text: format!("K = {:.3}: ζ = 1", b2.gain),
        color: COLORS[1],
        offset: BELOW,
    });
    let b3 = rl3.breakaway[0];
    marks.push(Mark {
        at: (b3.s.re, 0.0),
        text: format!("K = {:.3}", b3.gain),
        color: COLORS[0],
        offset: (-70, -20),
    });
    for c in &rl3.crossings {
        for sign in [1.0, -1.0] {
            marks.push(Mark {
                at: (0.0, sign * c.w),
                text: format!("  K = {:.1} (unstable beyond)", c.gain),
                color: COLORS[4],
                offset: ABOVE,
            });
        }
    }
    Panel {
        title: "Fin servo: root locus in K (third pole at -3008 off to the left)".into(),
        legend: SeriesLabelPosition::LowerLeft,
        x_label: "Re s (1/s)".into(),
        y_label: "Im s (rad/s)".into(),
        x: (-1500.0, 500.0),
        y: (-1500.0, 1500.0),
        log_x: false,
        curves,
        marks,
    }
}

/// `(lo, hi)` of the finite values, widened to whole multiples of `step`.
fn range(v: &[f64], step: f64) -> (f64, f64) {
    let finite = v.iter().copied().filter(|x| x.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, f64::min);
    let hi = finite.fold(f64::NEG_INFINITY, f64::max);
    ((lo / step).floor() * step, (hi / step).ceil() * step)
}

fn bode_panels(w: &[f64], db: &[f64], ph: &[f64], m: &Margins, k: f64) -> (Panel, Panel) {
    let (w0, w1) = (w[0], *w.last().unwrap_or(&1.0));
    let mag = Panel {
        title: format!("Fin servo loop, K = {k}: magnitude"),
        legend: SeriesLabelPosition::UpperRight,
        x_label: "ω (rad/s)".into(),
        y_label: "|L(jω)| (dB)".into(),
        x: (w0, w1),
        y: range(db, 10.0),
        log_x: true,
        curves: vec![
            Curve {
                label: Some("|L(jω)|".into()),
                pts: w.iter().copied().zip(db.iter().copied()).collect(),
                color: COLORS[0],
                width: 2,
            },
            Curve {
                label: None,
                pts: vec![(w0, 0.0), (w1, 0.0)],
                color: RGBColor(150, 150, 150),
                width: 1,
            },
        ],
        marks: vec![
            Mark {
                at: (m.gain_crossover, 0.0),
                text: format!(
                    "  ω_gc = {:.1}: PM = {:.1}°",
                    m.gain_crossover, m.phase_margin
                ),
                color: COLORS[2],
                offset: ABOVE,
            },
            Mark {
                at: (m.phase_crossover, -20.0 * m.gain_margin.log10()),
                text: format!(
                    "  ω_pc = {:.0}: GM = {:.1} dB",
                    m.phase_crossover,
                    20.0 * m.gain_margin.log10()
                ),
                color: COLORS[1],
                offset: ABOVE,
            },
        ],
    };
    let phase = Panel {
        title: format!("Fin servo loop, K = {k}: phase"),
        legend: SeriesLabelPosition::UpperRight,
        x_label: "ω (rad/s)".into(),
        y_label: "arg L(jω) (degrees)".into(),
        x: (w0, w1),
        y: range(ph, 30.0),
        log_x: true,
        curves: vec![
            Curve {
                label: Some("arg L(jω), continuous".into()),
                pts: w.iter().copied().zip(ph.iter().copied()).collect(),
                color: COLORS[0],
                width: 2,
            },
            Curve {
                label: None,
                pts: vec![(w0, -180.0), (w1, -180.0)],
                color: RGBColor(150, 150, 150),
                width: 1,
            },
        ],
        marks: vec![
            Mark {
                at: (m.gain_crossover, m.phase_margin - 180.0),
                text: format!("  PM = {:.1}°", m.phase_margin),
                color: COLORS[2],
                offset: ABOVE,
            },
            Mark {
                at: (m.phase_crossover, -180.0),
                text: format!("  GM = {:.2}", m.gain_margin),
                color: COLORS[1],
                offset: ABOVE,
            },
        ],
    };
    (mag, phase)
}

fn nyquist_panel(n: &dynsys::freq::Nyquist, m: &Margins) -> Panel {
    let (_, mirror) = n.mirror();
    let circle: Vec<(f64, f64)> = (0..=200)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 200.0;
            (t.cos(), t.sin())
        })
        .collect();
    let pc = m.phase_crossovers.iter().find(|p| p.w > 0.0);
    let mut marks = vec![Mark {
        at: (-1.0, 0.0),
        text: format!(
            "-1: N = {}, Z = {}",
            n.encirclements, n.closed_loop_unstable
        ),
        color: BLACK,
        offset: (-130, 8),
    }];
    if let Some(p) = pc {
        marks.push(Mark {
            at: (p.gain, 0.0),
            text: format!("  1/GM = {:.3}", -p.gain),
            color: COLORS[1],
            offset: ABOVE,
        });
    }
    let pm = m.phase_margin.to_radians();
    marks.push(Mark {
        at: (-pm.cos(), -pm.sin()),
        text: format!("  PM = {:.1}°", m.phase_margin),
        color: COLORS[2],
        offset: ABOVE,
    });
    Panel {
        title: "Fin servo loop, K = 100: Nyquist".into(),
        legend: SeriesLabelPosition::UpperRight,
        x_label: "Re L".into(),
        y_label: "Im L".into(),
        // about equal scales on both axes (the unit circle round) in a 3:2 picture
        x: (-3.0, 1.5),
        y: (-1.6, 1.6),
        log_x: false,
        curves: vec![
            Curve {
                label: Some("L(jω), ω ≥ 0".into()),
                pts: n.response.iter().map(|z| (z.re, z.im)).collect(),
                color: COLORS[0],
                width: 2,
            },
            Curve {
                label: Some("ω ≤ 0".into()),
                pts: mirror.iter().map(|z| (z.re, z.im)).collect(),
                color: COLORS[5],
                width: 1,
            },
            Curve {
                label: Some("unit circle".into()),
                pts: circle,
                color: RGBColor(150, 150, 150),
                width: 1,
            },
        ],
        marks,
    }
}

fn pade_panel(errors: &[(f64, f64, f64)]) -> Panel {
    let lg = |x: f64| x.max(1e-16).log10();
    Panel {
        title: "Motor PI loop, 20 ms delay: Padé(n) vs the exact delay".into(),
        legend: SeriesLabelPosition::UpperRight,
        x_label: "Padé order n".into(),
        y_label: "log10 of the error (-16: rounding)".into(),
        x: (0.5, 8.5),
        y: (-16.0, 1.0),
        log_x: false,
        curves: vec![
            Curve {
                label: Some("phase margin error (degrees)".into()),
                pts: errors.iter().map(|e| (e.0, lg(e.1))).collect(),
                color: COLORS[0],
                width: 2,
            },
            Curve {
                label: Some("gain margin, relative error".into()),
                pts: errors.iter().map(|e| (e.0, lg(e.2))).collect(),
                color: COLORS[1],
                width: 2,
            },
        ],
        marks: errors
            .iter()
            .map(|e| Mark {
                at: (e.0, lg(e.1)),
                text: String::new(),
                color: COLORS[0],
                offset: ABOVE,
            })
            .collect(),
    }
}
