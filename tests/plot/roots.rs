//! Pole-zero maps and root loci.

use dynsys::plot::{PoleZeroMap, RootLocusPlot};
use dynsys::prelude::*;

use crate::svg::{has_text, texts};

#[test]
fn a_pole_zero_map_lists_poles_and_zeros_of_each_system() {
    let g = TransferFunction::new(&[1.0, 2.0], &[1.0, 0.2, 1.0]).unwrap();
    let h = TransferFunction::new(&[1.0], &[1.0, 3.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let svg = PoleZeroMap::new("map")
        .transfer_function("G", &g)
        .state_space("H", &h)
        .to_svg()
        .unwrap();
    for t in [
        "G: poles",
        "G: zeros",
        "H: poles",
        "real part σ (1/s)",
        "imaginary part ω (rad/s)",
    ] {
        assert!(has_text(&svg, t), "{t} missing from {:?}", texts(&svg));
    }
    assert!(!has_text(&svg, "H: zeros"));
    // the zero of G as a circle (and the legend's sample)
    assert_eq!(svg.matches("<circle").count(), 2);
}

#[test]
fn a_root_locus_draws_branches_and_marks_a_gain() {
    // L = 1 / (s (s + 2)): closed-loop poles -1 ± sqrt(1 - K); at K = 5: -1 ± 2j; the
    // branches meet at -1 for K = 1 (the breakaway point, marked with its gain)
    let l = TransferFunction::new(&[1.0], &[1.0, 2.0, 0.0]).unwrap();
    let svg = RootLocusPlot::new("locus")
        .system("L", &l)
        .mark_gain(5.0, "K = 5")
        .to_svg()
        .unwrap();
    for t in ["L", "L: open-loop poles", "K = 5", "K = 1"] {
        assert!(has_text(&svg, t), "{t} missing from {:?}", texts(&svg));
    }
    assert!(!has_text(&svg, "L: open-loop zeros"));
    // the two marked closed-loop poles as squares (and the white legend box, a rect too)
    assert!(svg.matches("<rect").count() >= 3);
}

#[test]
fn branches_from_elsewhere() {
    let c = |re: f64, im: f64| Complex64::new(re, im);
    let up: Vec<Complex64> = (0..10).map(|k| c(-1.0, k as f64 * 0.1)).collect();
    let down: Vec<Complex64> = up.iter().map(|z| z.conj()).collect();
    let svg = RootLocusPlot::new("given")
        .branches("data", &[up, down], &[c(-1.0, 0.0)], &[])
        .to_svg()
        .unwrap();
    assert!(has_text(&svg, "data") && has_text(&svg, "data: open-loop poles"));
}

#[test]
fn a_root_locus_marks_the_critical_gain_where_branches_cross_the_axis() {
    // L = 1 / (s (s + 1) (s + 2)): Routh gives K = 6 at s = ±j√2
    let l = TransferFunction::new(&[1.0], &[1.0, 3.0, 2.0, 0.0]).unwrap();
    let svg = RootLocusPlot::new("third order")
        .system("L", &l)
        .to_svg()
        .unwrap();
    assert!(has_text(&svg, "K = 6 (axis)"), "{:?}", texts(&svg));
}

#[test]
fn a_pole_zero_map_of_a_zpk_model_and_of_state_space_zeros() {
    use dynsys::structure::Zpk;
    let c = |re: f64, im: f64| Complex64::new(re, im);
    let g = Zpk::new(&[c(-3.0, 0.0)], &[c(-1.0, 1.0), c(-1.0, -1.0)], 2.0).unwrap();
    // (s + 3)(s - 1) / ((s + 1)(s + 2)(s + 4)): two invariant zeros
    let h = TransferFunction::new(&[1.0, 2.0, -3.0], &[1.0, 7.0, 14.0, 8.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let svg = PoleZeroMap::new("zpk and ss")
        .zpk("G", &g)
        .state_space("H", &h)
        .to_svg()
        .unwrap();
    for t in ["G: poles", "G: zeros", "H: poles", "H: zeros"] {
        assert!(has_text(&svg, t), "{t} missing from {:?}", texts(&svg));
    }
}
