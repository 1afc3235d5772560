//! How responses and step-response figures print: aligned, with units, no `NaN`.

use dynsys::prelude::*;
use dynsys::sim::StepInfoOptions;

#[test]
fn step_figures_say_what_a_run_does_not_show() {
    // 1 / (s + 1) for 1 s: the 90 % level is never reached, the band never entered
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let r = Rk4::new(1e-3).unwrap().step_response(&g, 0, 1.0).unwrap();
    let info = r
        .step_info_with(0, Some(1.0), &StepInfoOptions::default())
        .unwrap();
    let text = format!("{info:.4}");
    assert!(text.contains("rise time      not reached"), "{text}");
    assert!(text.contains("settling time  not settled"), "{text}");
    assert!(!text.contains("NaN"), "{text}");
    // the same system for 10 s: 10-90 % rise ln 9 = 2.197 s, settling ln 50 = 3.912 s
    let r = Rk4::new(1e-3).unwrap().step_response(&g, 0, 10.0).unwrap();
    let text = format!(
        "{:.4}",
        r.step_info_with(0, Some(1.0), &StepInfoOptions::default())
            .unwrap()
    );
    assert!(text.contains("rise time      2.197 s"), "{text}");
    assert!(text.contains("settling time  3.912 s"), "{text}");
    assert!(text.contains("steady state   1"), "{text}");
}

#[test]
fn a_response_prints_a_summary() {
    let g = TransferFunction::new(&[2.0], &[1.0, 2.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let r = Rk4::new(0.01).unwrap().step_response(&g, 0, 5.0).unwrap();
    let text = format!("{r:.3}");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "501 samples, t = 0 … 5 s");
    assert_eq!(lines.len(), 4, "{text}");
    // the output ends at the dc gain 1 (to 3 digits: 1 - exp(-10))
    assert!(
        lines[3].starts_with("y0") && lines[3].ends_with("  1"),
        "{text}"
    );
}
