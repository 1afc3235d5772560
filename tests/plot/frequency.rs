//! Bode and Nyquist plots.

use dynsys::plot::{BodePlot, MarginMarks, NyquistPlot};
use dynsys::prelude::*;

use crate::svg::{anchor_of, has_text, numbers, texts, unclean};

/// The fin servo's loop with La neglected, K = 1 (4-S-2): 4500 / (s (s + 361.2)).
fn fin_loop() -> TransferFunction {
    TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0]).unwrap()
}

#[test]
fn a_bode_plot_has_both_panels_every_system_and_clean_decades() {
    let w = logspace(-1.0, 4.0, 300).unwrap();
    let l = fin_loop();
    let svg = BodePlot::new("fin servo loop")
        .transfer_function("K = 1", &l, &w)
        .transfer_function("K = 10", &(10.0 * &l), &w)
        .to_svg()
        .unwrap();
    for t in [
        "fin servo loop",
        "magnitude |G(jω)| (dB)",
        "phase arg G(jω) (°)",
        "frequency ω (rad/s)",
        "K = 1",
        "K = 10",
    ] {
        assert!(has_text(&svg, t), "{t} missing from {:?}", texts(&svg));
    }
    let labels = numbers(&svg);
    for decade in ["0.1", "1", "10", "100", "1000", "10000"] {
        assert!(labels.contains(&decade.to_string()), "{decade}: {labels:?}");
    }
    // phase ticks at multiples of 45°: the loop's phase runs from -90° to -180°
    assert!(labels.contains(&"-90".to_string()) && labels.contains(&"-180".to_string()));
    assert!(labels.iter().all(|l| !unclean(l)), "{labels:?}");
}

#[test]
fn margins_are_marked_with_their_values() {
    // L = 2 / (s + 1)^3: phase -180° at w = sqrt(3), |L| = 2 / 8 there, GM = 4 (12.04 dB);
    // |L| = 1 at w = sqrt(2^(2/3) - 1), phase margin 180° - 3 atan(w)
    let l = TransferFunction::new(&[2.0], &[1.0, 3.0, 3.0, 1.0]).unwrap();
    let wgc = (2f64.powf(2.0 / 3.0) - 1.0).sqrt();
    let pm = 180.0 - 3.0 * wgc.atan().to_degrees();
    let svg = BodePlot::new("margins")
        .transfer_function("L", &l, &logspace(-2.0, 2.0, 400).unwrap())
        .margins(MarginMarks {
            gain_margin: 4.0,
            phase_margin: pm,
            phase_crossover: 3f64.sqrt(),
            gain_crossover: wgc,
        })
        .to_svg()
        .unwrap();
    let t = texts(&svg);
    assert!(
        t.iter().any(|s| s == "GM = 12 dB at ω = 1.73 rad/s"),
        "{t:?}"
    );
    assert!(
        t.iter().any(|s| s.starts_with("PM = 67.6° at ω = 0.766")),
        "{t:?}"
    );
    assert!(has_text(&svg, "-180°") && has_text(&svg, "0 dB"), "{t:?}");
}

#[test]
fn margins_from_the_frequency_analysis_are_the_closed_form_ones() {
    // the loop of the test above through dynsys::freq: the automatic grid, the computed
    // margins (GM = 4 at √3, PM at √(2^(2/3) − 1)) give the same marks
    let l = TransferFunction::new(&[2.0], &[1.0, 3.0, 3.0, 1.0]).unwrap();
    let m = dynsys::freq::stability_margins(&l).unwrap();
    let svg = BodePlot::new("margins")
        .system("L", &l)
        .margins(&m)
        .to_svg()
        .unwrap();
    let t = texts(&svg);
    assert!(
        t.iter().any(|s| s == "GM = 12 dB at ω = 1.73 rad/s"),
        "{t:?}"
    );
    assert!(
        t.iter().any(|s| s.starts_with("PM = 67.6° at ω = 0.766")),
        "{t:?}"
    );
}

#[test]
fn a_margin_note_goes_to_the_side_of_its_segment_where_no_curve_passes() {
    // the fin servo's third-order loop at K = 100 (4-306): the phase falls through −160° at
    // the gain crossover and through −180° just above it, so right of the phase-margin
    // segment the curve runs through the note's place; left of it the phase is above −160°.
    // The magnitude falls to the right of the gain-margin segment: its note stays right.
    let l = dynsys::models::fin_servo::FinServo::default()
        .forward_path_closed_form(100.0)
        .unwrap();
    let m = dynsys::freq::stability_margins(&l).unwrap();
    let svg = BodePlot::new("K = 100")
        .system("L", &l)
        .margins(&m)
        .to_svg()
        .unwrap();
    let t = texts(&svg);
    let pm = t.iter().find(|s| s.starts_with("PM = ")).expect("PM note");
    let gm = t.iter().find(|s| s.starts_with("GM = ")).expect("GM note");
    assert_eq!(anchor_of(&svg, pm).as_deref(), Some("end"), "{pm}");
    assert_eq!(anchor_of(&svg, gm).as_deref(), Some("start"), "{gm}");
}

#[test]
fn a_nyquist_plot_of_a_model_carries_the_criterion_count() {
    // an unstable plant stabilised: L = 2 (s + 1) / (s (s − 1)): P = 1, one counter-clockwise
    // encirclement (N = −1), Z = 0 (closed loop s² + s + 2)
    let l = TransferFunction::new(&[2.0, 2.0], &[1.0, -1.0, 0.0]).unwrap();
    let svg = NyquistPlot::new("Nyquist")
        .system("L", &l)
        .to_svg()
        .unwrap();
    assert!(
        has_text(&svg, "L: N = -1, P = 1, Z = 0 (ω > 0)"),
        "{:?}",
        texts(&svg)
    );
}

#[test]
fn margins_without_a_crossover_draw_nothing() {
    let l = fin_loop();
    let svg = BodePlot::new("no phase crossover")
        .transfer_function("L", &l, &logspace(0.0, 3.0, 100).unwrap())
        .margins(MarginMarks {
            gain_margin: f64::INFINITY,
            phase_margin: f64::NAN,
            phase_crossover: f64::NAN,
            gain_crossover: f64::NAN,
        })
        .to_svg()
        .unwrap();
    assert!(
        !texts(&svg)
            .iter()
            .any(|t| t.starts_with("GM") || t.starts_with("PM"))
    );
}

#[test]
fn a_nyquist_plot_marks_minus_one_and_mirrors_the_curve() {
    let l = TransferFunction::new(&[2.0], &[1.0, 3.0, 3.0, 1.0]).unwrap();
    let w = logspace(-2.0, 2.0, 300).unwrap();
    let svg = NyquistPlot::new("Nyquist")
        .transfer_function("L", &l, &w)
        .to_svg()
        .unwrap();
    for t in [
        "L (ω > 0)",
        "−1",
        "real part Re G(jω)",
        "imaginary part Im G(jω)",
    ] {
        assert!(has_text(&svg, t), "{t} missing from {:?}", texts(&svg));
    }
    // the mirror image: thin lines of the same colour
    assert!(svg.contains("stroke-width=\"1\" points"));
}
