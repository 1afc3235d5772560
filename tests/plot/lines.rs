//! Line plots: responses, several runs, the difference panel, marks, captions, ticks.

use dynsys::models::dc_motor::DcMotor;
use dynsys::plot::{LineStyle, Plot, Signal};
use dynsys::prelude::*;

use crate::svg::{count_in, has_text, numbers, polylines, texts, unclean};

fn motor_runs() -> (Response, Response) {
    let motor = DcMotor::default().voltage_to_speed();
    let sim = Rk4::new(1e-4).unwrap();
    let full = sim.step_response(&motor, 0, 0.5).unwrap();
    let half = sim
        .forced_response(&motor, &Constant(vec![0.5]), &[0.0; 3], 0.5)
        .unwrap();
    (full, half)
}

/// `#RRGGBB` of the k-th default style.
fn hex(k: usize) -> String {
    let c = LineStyle::nth(k).colour;
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

#[test]
fn a_response_plot_holds_its_title_axes_legend_and_caption() {
    let (full, half) = motor_runs();
    let svg = Plot::new("dc motor speed")
        .x_label("time t (s)")
        .y_label("speed ωm (rad/s)")
        .response("ea = 1 V", &full, Signal::Output(0))
        .response("ea = 0.5 V", &half, Signal::Output(0))
        .caption("Half the voltage gives half the speed.")
        .to_svg()
        .unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..40]);
    for t in [
        "dc motor speed",
        "time t (s)",
        "speed ωm (rad/s)",
        "ea = 1 V",
        "ea = 0.5 V",
        "Half the voltage gives half the speed.",
    ] {
        assert!(has_text(&svg, t), "{t} missing from {:?}", texts(&svg));
    }
    // both runs drawn, each in its own colour; the second dashed (many short polylines)
    let (a, b) = (count_in(&svg, &hex(0)), count_in(&svg, &hex(1)));
    assert!(a >= 2 && b > 10, "solid {a}, dashed {b}");
}

#[test]
fn every_series_gets_its_own_colour_and_the_later_ones_are_broken_lines() {
    let t: Vec<f64> = (0..=200).map(|k| k as f64 * 0.05).collect();
    let mut p = Plot::new("eight identical curves");
    for k in 0..8 {
        p = p.line(format!("curve {k}"), &t, &t);
    }
    let svg = p.to_svg().unwrap();
    for k in 0..8 {
        assert!(has_text(&svg, &format!("curve {k}")));
        // the data line plus the legend sample
        assert!(count_in(&svg, &hex(k)) >= 2, "series {k}");
        if k > 0 {
            assert!(
                count_in(&svg, &hex(k)) > 10,
                "series {k} is not a broken line"
            );
        }
    }
}

#[test]
fn tick_labels_are_clean() {
    // values whose ranges make naive labels such as 150.0, -0.0 or 0.30000000000000004
    let x: Vec<f64> = (0..=100).map(|k| k as f64 * 0.003).collect();
    let y: Vec<f64> = x.iter().map(|x| 150.0 * (x * 10.0).sin() - 0.1).collect();
    let svg = Plot::new("ticks").line("y", &x, &y).to_svg().unwrap();
    let labels = numbers(&svg);
    assert!(labels.len() >= 8, "{labels:?}");
    assert!(labels.iter().all(|l| !unclean(l)), "{labels:?}");
    assert!(labels.contains(&"0".to_string()) && labels.contains(&"150".to_string()));
}

#[test]
fn the_difference_panel_shows_each_curve_minus_the_reference() {
    let (full, half) = motor_runs();
    let svg = Plot::new("difference")
        .y_label("ωm (rad/s)")
        .response("full", &full, Signal::Output(0))
        .response("half", &half, Signal::Output(0))
        .difference(0, "ωm − ωm,full (rad/s)")
        .to_svg()
        .unwrap();
    assert!(has_text(&svg, "ωm − ωm,full (rad/s)"), "{:?}", texts(&svg));
    // the second series appears in two panels: more polylines than in the plain plot
    let plain = Plot::new("difference")
        .response("full", &full, Signal::Output(0))
        .response("half", &half, Signal::Output(0))
        .to_svg()
        .unwrap();
    assert!(count_in(&svg, &hex(1)) > count_in(&plain, &hex(1)) + 5);
    let log = Plot::new("magnitude")
        .response("full", &full, Signal::Output(0))
        .response("half", &half, Signal::Output(0))
        .difference_magnitude(0, "|ωm − ωm,full| (rad/s)")
        .to_svg()
        .unwrap();
    assert!(has_text(&log, "|ωm − ωm,full| (rad/s)"));
}

#[test]
fn marks_and_ranges() {
    let t: Vec<f64> = (0..=400).map(|k| k as f64 * 0.1).collect();
    let y: Vec<f64> = t.iter().map(|t| 1.0 - (-t).exp()).collect();
    let svg = Plot::new("marks")
        .line("1 - exp(-t)", &t, &y)
        .x_range(0.0, 6.0)
        .vline(3.0, "t = 3τ")
        .hline(0.95, "95 %")
        .point(1.0, 1.0 - (-1.0f64).exp(), "t = τ: 63 %")
        .to_svg()
        .unwrap();
    for t in ["t = 3τ", "95 %", "t = τ: 63 %"] {
        assert!(has_text(&svg, t), "{t}");
    }
    // the x axis ends at 6 (the data beyond is clipped): no tick beyond it
    let ticks: Vec<f64> = crate::svg::numbers(&svg)
        .iter()
        .map(|l| l.parse().unwrap())
        .collect();
    assert!(
        ticks.contains(&6.0) && !ticks.iter().any(|&v| v > 6.0),
        "{ticks:?}"
    );
}

#[test]
fn a_response_plots_itself_and_saves_to_a_file() {
    let (full, _) = motor_runs();
    let dir = std::env::temp_dir().join(format!("dynsys-plot-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = full
        .plot()
        .y_label("speed (rad/s)")
        .save_svg(dir.join("speed.svg"))
        .unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(has_text(&text, "y0") && has_text(&text, "speed (rad/s)"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn gaps_split_a_curve() {
    let x = [0.0, 1.0, 2.0, 3.0, 4.0];
    let y = [0.0, 1.0, f64::NAN, 1.0, 0.0];
    let svg = Plot::new("gap").line("y", &x, &y).to_svg().unwrap();
    let lines: Vec<usize> = polylines(&svg)
        .into_iter()
        .filter(|(c, _)| *c == hex(0))
        .map(|(_, n)| n)
        .collect();
    // two pieces of two points each, and the legend sample
    assert_eq!(lines.iter().filter(|&&n| n == 2).count(), 3, "{lines:?}");
}
