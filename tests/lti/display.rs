//! How the LTI values print: the fewest digits that give each number back to 15 significant
//! digits, exponent form for the very small and very large, the formatter's precision as
//! significant digits, complex roots as `a ± bj`, matrices as aligned blocks. The expected
//! strings are written by hand, as a person writes the numbers.

use dynsys::format::{complex, matrix, number, roots};
use dynsys::models::fin_servo::FinServo;
use dynsys::prelude::*;
use nalgebra::dmatrix;

#[test]
fn the_fin_servo_forward_path_prints_as_written() {
    // (4-306), K = 1: its coefficients come out of products with rounding in the last bit
    let g = FinServo::default().forward_path_closed_form(1.0).unwrap();
    assert_eq!(
        g.den().coeffs()[1],
        0.002045000000000001,
        "the test's premise"
    );
    assert_eq!(g.den().to_string(), "6e-7 s^3 + 0.002045 s^2 + 0.7224 s");
    assert_eq!(
        format!("{:.3}", g.den()),
        "6e-7 s^3 + 0.00205 s^2 + 0.722 s"
    );
    assert_eq!(
        format!("{:#}", g.den()),
        "6.000000000000001e-7 s^3 + 0.002045000000000001 s^2 + 0.7224 s"
    );
    let text = g.to_string();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0].trim(), "9");
    assert_eq!(lines[2], "6e-7 s^3 + 0.002045 s^2 + 0.7224 s");
}

#[test]
fn numbers_in_all_their_forms() {
    let cases = [
        (4500.0, "4500"),
        (361.2, "361.2"),
        (-0.0, "0"),
        (150.0, "150"),
        (0.5050000000000001, "0.505"),
        (2.6e-112, "2.6e-112"),
        (1.5e7, "1.5e7"),
        (123456.0, "123456"),
        (0.00012, "0.00012"),
        (0.000012, "1.2e-5"),
    ];
    for (x, want) in cases {
        assert_eq!(number(x).to_string(), want, "{x:e}");
    }
    assert_eq!(format!("{:.2}", number(0.7224)), "0.72");
    assert_eq!(format!("{:.1}", number(-361.2)), "-400");
    assert_eq!(format!("{:>7.3}|", number(1.23456)), "   1.23|");
}

#[test]
fn complex_poles_print_once_a_pair() {
    // 1 / (s^2 + 0.2 s + 1): poles -0.1 ± j sqrt(0.99)
    let g = TransferFunction::new(&[1.0], &[1.0, 0.2, 1.0]).unwrap();
    let p = g.poles().unwrap();
    assert_eq!(format!("{:.3}", roots(&p)), "-0.1 ± 0.995j");
    assert_eq!(
        format!("{:.3}", complex(p[0])),
        format!("-0.1 {} 0.995j", if p[0].im > 0.0 { '+' } else { '-' })
    );
    // the fin servo's closed loop at K = 1: three real poles
    let cl = FinServo::default().closed_loop_poles(1.0).unwrap();
    let shown = format!("{:.4}", roots(&cl));
    assert_eq!(shown.matches(", ").count(), 2, "{shown}");
    assert!(
        !shown.contains('j') && !shown.contains("Complex"),
        "{shown}"
    );
    // an undamped pair and a pole at the origin
    let g = TransferFunction::new(&[1.0], &[1.0, 0.0, 4.0, 0.0]).unwrap();
    let mut p = g.poles().unwrap();
    p.sort_by(|a, b| a.im.total_cmp(&b.im));
    assert_eq!(roots(&p).to_string(), "±2j, 0");
}

#[test]
fn state_space_prints_aligned_blocks() {
    let ss = StateSpace::new(
        dmatrix![0.0, 1.0; -4500.0, -361.2],
        dmatrix![0.0; 4500.0],
        dmatrix![1.0, 0.0],
        dmatrix![0.0],
    )
    .unwrap();
    let want = "\
A = [     0       1 ]
    [ -4500  -361.2 ]

B = [    0 ]
    [ 4500 ]

C = [ 1  0 ]

D = [ 0 ]";
    assert_eq!(ss.to_string(), want);
    // a tiny entry in exponent form, not 115 digits
    let m = dmatrix![1.0, 2.6e-112; 0.1 + 0.2, -1.0];
    assert_eq!(
        matrix(&m).to_string(),
        "[   1  2.6e-112 ]\n[ 0.3        -1 ]"
    );
    // a static gain shows D alone
    let g = StateSpace::from_gain(dmatrix![2.0, 0.5]).unwrap();
    assert_eq!(g.to_string(), "D = [ 2  0.5 ]");
}

#[test]
fn polynomials_in_z() {
    let p = Poly::new(&[1.0, -1.8, 0.81]).unwrap();
    assert_eq!(p.display_in("z").to_string(), "z^2 - 1.8 z + 0.81");
    assert_eq!(p.to_string_in("z"), "z^2 - 1.8 z + 0.81");
    let g = TransferFunction::new(&[0.01, 0.0], &[1.0, -1.8, 0.81]).unwrap();
    assert_eq!(
        g.display_in("z").to_string(),
        "      0.01 z\n------------------\nz^2 - 1.8 z + 0.81"
    );
}

#[test]
fn discrete_models_print_in_z_with_their_sample_time() {
    // 1 / (s + 1) sampled with a zero-order hold at Ts = 0.1 s: (1 − e^{−0.1}) / (z − e^{−0.1})
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0])
        .unwrap()
        .c2d(0.1, C2d::Zoh)
        .unwrap();
    let text = format!("{g:.4}");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[2], "z - 0.9048"); // e^{−0.1} = 0.904837…
    assert_eq!(lines[0].trim(), "0.09516"); // 1 − e^{−0.1} = 0.0951626…
    let ss = StateSpace::new_discrete(
        dmatrix![0.5],
        dmatrix![1.0],
        dmatrix![1.0],
        dmatrix![0.0],
        1e-3,
    )
    .unwrap();
    assert!(
        ss.to_string().ends_with("D = [ 0 ]\n\nTs = 0.001 s"),
        "{ss}"
    );
}

#[test]
fn zpk_prints_factored() {
    use dynsys::structure::Zpk;
    let c = |re: f64, im: f64| Complex64::new(re, im);
    // 2 (s + 3) / (s^2 (s^2 + 2 s + 5)): poles 0, 0, -1 ± 2j
    let g = Zpk::new(
        &[c(-3.0, 0.0)],
        &[c(0.0, 0.0), c(0.0, 0.0), c(-1.0, 2.0), c(-1.0, -2.0)],
        2.0,
    )
    .unwrap();
    let text = g.to_string();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0].trim(), "2 (s + 3)");
    assert_eq!(lines[2], "s^2 (s^2 + 2 s + 5)");
    // no poles: one line; a unit gain is left out, a gain of -1 is a sign
    let z = Zpk::new(&[c(1.0, 0.0)], &[], -1.0).unwrap();
    assert_eq!(z.to_string(), "-(s - 1)");
}
