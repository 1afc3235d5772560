//! Padé, Maclaurin and phase-error tests of `dynsys::delay` against independent references:
//! Vajta's table (as python-control's test suite has it), python-control's `pade` output and
//! exact rational arithmetic (tests/data/delay_pade.json, made by tests/data/gen_delay.py),
//! closed forms, and properties every order must have.

use dynsys::delay::{self, pade, pade_with_degrees};
use dynsys::prelude::*;

/// ulp distance between two doubles of the same sign (0 for equal values).
fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    if a.signum() != b.signum() {
        return u64::MAX;
    }
    (a.abs().to_bits() as i64 - b.abs().to_bits() as i64).unsigned_abs()
}

fn coeffs(tf: &TransferFunction) -> (Vec<f64>, Vec<f64>) {
    (tf.num().coeffs().to_vec(), tf.den().coeffs().to_vec())
}

/// Vajta, "Some remarks on Padé-approximations", 3rd TEMPUS-INTCOM Symposium, Table 1 with the
/// corrections python-control applies (control/tests/delay_test.py, `TestPade.ref`):
/// (den_deg, num_deg, den, num), all for T = 1, unnormalised integers.
const VAJTA: &[(usize, usize, &[f64], &[f64])] = &[
    (1, 1, &[1., 2.], &[-1., 2.]),
    (1, 0, &[1., 1.], &[1.]),
    (2, 2, &[1., 6., 12.], &[1., -6., 12.]),
    (2, 1, &[1., 4., 6.], &[-2., 6.]),
    (3, 3, &[1., 12., 60., 120.], &[-1., 12., -60., 120.]),
    (3, 2, &[1., 9., 36., 60.], &[3., -24., 60.]),
    (
        4,
        4,
        &[1., 20., 180., 840., 1680.],
        &[1., -20., 180., -840., 1680.],
    ),
    (4, 3, &[1., 16., 120., 480., 840.], &[-4., 60., -360., 840.]),
    (
        5,
        5,
        &[1., 30., 420., 3360., 15120., 30240.],
        &[-1., 30., -420., 3360., -15120., 30240.],
    ),
    (
        5,
        4,
        &[1., 25., 300., 2100., 8400., 15120.],
        &[5., -120., 1260., -6720., 15120.],
    ),
];

#[test]
fn vajta_table_at_t_1_is_exact() {
    // integers: our coefficients are rounded once from the exact value, so they must be equal
    for &(dd, nd, den, num) in VAJTA {
        let (n, d) = coeffs(&pade_with_degrees(1.0, nd, dd).unwrap());
        assert_eq!(d, den, "den ({nd},{dd})");
        assert_eq!(n, num, "num ({nd},{dd})");
    }
}

#[test]
fn vajta_table_scaled_to_other_delays() {
    // python-control's testTvalues: ref_k = T^(deg−k) base_k / (T^dendeg), 4 ulp there; the
    // reference itself is computed in floats (a few roundings), so allow 4 ulp as they do.
    let mut worst = 0;
    for t in [1.0f64 / 53.0, 21.95] {
        for &(dd, nd, den, num) in VAJTA {
            let lead = t.powf(dd as f64) * den[0];
            let rd: Vec<f64> = (0..=dd)
                .map(|i| t.powf((dd - i) as f64) * den[i] / lead)
                .collect();
            let rn: Vec<f64> = (0..=nd)
                .map(|i| t.powf((nd - i) as f64) * num[i] / lead)
                .collect();
            let (n, d) = coeffs(&pade_with_degrees(t, nd, dd).unwrap());
            for (a, b) in n.iter().zip(&rn).chain(d.iter().zip(&rd)) {
                worst = worst.max(ulps(*a, *b));
            }
        }
    }
    println!("worst ulp distance to the scaled Vajta table: {worst}");
    assert!(worst <= 4, "worst {worst} ulp");
}

struct Case {
    t: f64,
    m: usize,
    n: usize,
    num: Vec<f64>,
    den: Vec<f64>,
}

fn load(section: &str) -> Vec<Case> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/delay_pade.json"
    ))
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // floats are stored as repr strings: parse them with Rust's correctly rounded parser
    let f = |x: &serde_json::Value| x.as_str().unwrap().parse::<f64>().unwrap();
    v[section]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Case {
            t: f(&c["T"]),
            m: c["num_deg"].as_u64().unwrap() as usize,
            n: c["den_deg"].as_u64().unwrap() as usize,
            num: c["num"].as_array().unwrap().iter().map(f).collect(),
            den: c["den"].as_array().unwrap().iter().map(f).collect(),
        })
        .collect()
}

#[test]
fn exact_rationals_up_to_order_20_within_one_ulp() {
    // the generator rounds the exact rational once; we round a double-double once: <= 1 ulp
    let cases = load("exact");
    assert!(cases.iter().any(|c| c.n == 20));
    let mut worst = 0;
    for c in &cases {
        let (n, d) = coeffs(&pade_with_degrees(c.t, c.m, c.n).unwrap());
        assert_eq!((n.len(), d.len()), (c.num.len(), c.den.len()));
        for (a, b) in n.iter().zip(&c.num).chain(d.iter().zip(&c.den)) {
            worst = worst.max(ulps(*a, *b));
        }
    }
    println!("worst ulp distance to exact rationals (n <= 20): {worst}");
    assert!(worst <= 1, "worst {worst} ulp");
}

#[test]
fn python_control_pade_within_1e_14_relative() {
    // python-control multiplies n ratios in floats and divides by den[0]: its own rounding
    // error grows with the order (about n ulp); 1e-14 relative covers n <= 10.
    let cases = load("python_control");
    let mut worst: f64 = 0.0;
    for c in &cases {
        let (n, d) = coeffs(&pade_with_degrees(c.t, c.m, c.n).unwrap());
        for (a, b) in n.iter().zip(&c.num).chain(d.iter().zip(&c.den)) {
            worst = worst.max(((a - b) / b).abs());
        }
    }
    println!("worst relative difference to python-control (n <= 10): {worst:e}");
    assert!(worst <= 1e-14, "worst {worst:e}");
}

#[test]
fn zero_delay_and_order_zero_give_one() {
    for n in 0..6 {
        for m in 0..=n {
            let p = pade_with_degrees(0.0, m, n).unwrap();
            assert_eq!(coeffs(&p), (vec![1.0], vec![1.0]));
        }
    }
    assert_eq!(coeffs(&pade(0.3, 0).unwrap()), (vec![1.0], vec![1.0]));
}

#[test]
fn bad_input_is_an_error_naming_the_culprit() {
    for td in [-1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = pade(td, 2).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidParameter { name, .. } if name == "delay Td"),
            "{e}"
        );
        assert!(delay::maclaurin(td, 2).is_err());
        assert!(delay::maclaurin_reciprocal(td, 2).is_err());
        assert!(delay::pade_state_space(td, 2).is_err());
        assert!(delay::pade_phase_error(td, 2, 1.0).is_err());
        assert!(delay::pade_order_for_phase(td, 1.0, 0.1).is_err());
    }
    let e = pade_with_degrees(1.0, 3, 2).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { name, value, .. } if name == "numerator degree" && *value == 3.0),
        "{e}"
    );
    assert!(pade(1.0, 1 << 21).is_err());
    assert!(delay::pade_state_space(1.0, 1 << 21).is_err());
    // coefficients beyond f64: (2n)!/n!/td^n overflows for tiny td at order 20
    let e = pade(1e-300, 20).unwrap_err();
    assert!(e.to_string().contains("overflow"), "{e}");
    assert!(delay::pade_order_for_phase(1.0, -1.0, 0.1).is_err());
    assert!(delay::pade_order_for_phase(1.0, 1.0, 0.0).is_err());
    assert!(delay::pade_order_for_phase(1.0, 1.0, f64::NAN).is_err());
    assert!(delay::pade_phase_error(1.0, 2, f64::NAN).is_err());
    assert!(delay::transport_lag(-1.0, 2.0).is_err());
    assert!(delay::transport_lag(1.0, 0.0).is_err());
    assert!(delay::transport_lag(1.0, f64::NAN).is_err());
    assert!(delay::transport_lag(1e300, 1e-300).is_err());
}

#[test]
fn every_order_is_stable_all_pass_with_unit_dc_gain() {
    for td in [1e-3, 0.37, 1.0, 40.0] {
        for n in 1..=20 {
            let p = pade(td, n).unwrap();
            assert_eq!(p.dc_gain(), 1.0, "dc gain, n = {n}");
            let ss = delay::pade_state_space(td, n).unwrap();
            assert!(ss.is_stable().unwrap(), "n = {n}, td = {td}");
            for x in [0.01, 0.3, 1.0, 3.0, 10.0, 30.0] {
                let w = x / td;
                let g = p.eval(Complex64::new(0.0, w));
                assert!((g.norm() - 1.0).abs() < 1e-13, "|P(jw)| n = {n} w = {w}");
            }
        }
    }
    // unequal degrees: stable and dc gain 1, |P| < 1 at high frequency
    for n in 1..=12 {
        for m in 0..n {
            let p = pade_with_degrees(0.5, m, n).unwrap();
            assert!((p.dc_gain() - 1.0).abs() < 1e-15);
            // Ehle: the (m, n) Padé approximants with n − 2 <= m <= n are A-acceptable, so
            // their poles lie in the left half-plane; (0, n) is the reciprocal Taylor
            // polynomial, Hurwitz only up to n = 4
            let stable = p.poles().unwrap().iter().all(|z| z.re < 0.0);
            if m + 2 >= n {
                assert!(stable, "({m},{n})");
            }
            if m == 0 {
                assert_eq!(stable, n <= 4, "({m},{n})");
            }
        }
    }
}

/// Leading term of the Padé(n, n) phase error at small ω td: (n!)² / ((2n)! (2n+1)!) x^{2n+1}.
fn leading_phase_error(n: usize, x: f64) -> f64 {
    let fact = |k: usize| (1..=k).map(|i| i as f64).product::<f64>();
    fact(n).powi(2) / (fact(2 * n) * fact(2 * n + 1)) * x.powi(2 * n as i32 + 1)
}

#[test]
fn phase_error_closed_forms_and_asymptotics() {
    let td = 0.8;
    for x in [0.1, 0.5, 1.0, 2.0, 5.0, 20.0] {
        let w = x / td;
        // Padé(1): −2 atan(x/2); Padé(2): D(jx) = 12 − x² + 6jx, phase −2 arg D (unwrapped)
        let e1 = delay::pade_phase_error(td, 1, w).unwrap();
        assert!((e1 - (x - 2.0 * (x / 2.0).atan())).abs() < 1e-14 * x.max(1.0));
        let arg2 = (6.0 * x).atan2(12.0 - x * x);
        let e2 = delay::pade_phase_error(td, 2, w).unwrap();
        assert!((e2 - (x - 2.0 * arg2)).abs() < 1e-14 * x.max(1.0), "{e2}");
        // the generic root-based phase agrees
        let g = delay::phase_error(&pade(td, 2).unwrap(), td, w).unwrap();
        assert!((g - e2).abs() < 1e-13 * x.max(1.0));
    }
    // small ω td: the error is the leading term of the series, tightening with the order
    for n in 1..=4 {
        for x in [0.25, 0.5] {
            let e = delay::pade_phase_error(td, n, x / td).unwrap();
            let lead = leading_phase_error(n, x);
            assert!(e > 0.0, "Padé lags less than the delay at low frequency");
            assert!(
                (e / lead - 1.0).abs() < 0.1,
                "n = {n} x = {x}: {e:e} vs {lead:e}"
            );
        }
    }
    // at a fixed frequency the error falls with every order
    let x = 3.0;
    let mut last = f64::INFINITY;
    for n in 1..=12 {
        let e = delay::pade_phase_error(td, n, x / td).unwrap().abs();
        if last > 1e-13 {
            // until the error reaches the rounding level of the phase itself
            assert!(e < last, "n = {n}: {e:e} !< {last:e}");
        }
        assert!(e < 10.0 * leading_phase_error(n, x).max(1e-14), "n = {n}");
        last = e;
    }
}

#[test]
fn order_search_is_the_lowest_that_meets_the_bound() {
    for (td, w_max, tol) in [(1.0, 2.0, 0.01), (0.05, 100.0, 1e-3), (2.0, 10.0, 0.05)] {
        let n = delay::pade_order_for_phase(td, w_max, tol).unwrap();
        assert!(n >= 1);
        // checked independently with the generic, root-based phase of the transfer function
        let e = |k: usize| {
            delay::phase_error(&pade(td, k).unwrap(), td, w_max)
                .unwrap()
                .abs()
        };
        assert!(e(n) <= tol * 1.000001, "n = {n}");
        if n > 1 {
            assert!(e(n - 1) > tol, "n − 1 = {} also meets it", n - 1);
        }
        println!("td = {td}, w_max = {w_max}, tol = {tol}: order {n}");
    }
    assert_eq!(delay::pade_order_for_phase(0.0, 10.0, 1e-3).unwrap(), 0);
    // beyond the search range
    assert!(matches!(
        delay::pade_order_for_phase(1.0, 1000.0, 1e-6),
        Err(Error::NotConverged { .. })
    ));
}

#[test]
fn maclaurin_any_order_against_the_series() {
    let td = 0.7;
    // (4-222) and (4-223) at order 2
    assert_eq!(
        delay::maclaurin(td, 2).unwrap().num().coeffs(),
        &[td * td / 2.0, -td, 1.0]
    );
    assert_eq!(
        delay::maclaurin_reciprocal(td, 2).unwrap().den().coeffs(),
        &[td * td / 2.0, td, 1.0]
    );
    for order in 0..=15 {
        let p = delay::maclaurin(td, order).unwrap();
        let fact: f64 = (1..=order).map(|i| i as f64).product();
        // leading coefficient (−td)^order / order!
        let lead = (-td).powi(order as i32) / fact;
        assert!((p.num().coeffs()[0] - lead).abs() <= 1e-15 * lead.abs());
        assert_eq!(p.num().degree(), order);
        if order >= 1 {
            assert!(matches!(p.to_state_space(), Err(Error::Improper { .. })));
        }
        // converges to e^{−td s} at a fixed s
        let s = Complex64::new(0.3, 0.9);
        let err = (p.eval(s) - (-s * td).exp()).norm();
        let bound = (s.norm() * td).powi(order as i32 + 1) / (fact * (order + 1) as f64) * 2.0;
        assert!(err <= bound.max(1e-15), "order {order}: {err:e}");
    }
    // the partial sums of e^z are Hurwitz up to degree 4 only
    for order in 1..=8 {
        let r = delay::maclaurin_reciprocal(td, order).unwrap();
        let stable = r.poles().unwrap().iter().all(|p| p.re < 0.0);
        assert_eq!(stable, order <= 4, "order {order}");
    }
    // Padé beats the reciprocal Maclaurin form of the same order in phase
    for order in 1..=4 {
        let w = 0.5 / td;
        let ep = delay::pade_phase_error(td, order, w).unwrap().abs();
        let em = delay::phase_error(&delay::maclaurin_reciprocal(td, order).unwrap(), td, w)
            .unwrap()
            .abs();
        assert!(ep < em, "order {order}: Padé {ep:e} vs Maclaurin {em:e}");
    }
}

#[test]
fn transport_lag_is_distance_over_speed() {
    // mixing tank: 20 in at 4 in/s (4-218)
    assert_eq!(delay::transport_lag(20.0, 4.0).unwrap(), 5.0);
    assert_eq!(delay::transport_lag(0.0, 4.0).unwrap(), 0.0);
    assert_eq!(delay::transport_lag(1.5, 3.0).unwrap(), 0.5);
}

fn allpass_defect(g: &StateSpace, td: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for x in dynsys::analysis::logspace(-2.0, 2.0, 41).unwrap() {
        let v = g.eval(Complex64::new(0.0, x / td))[(0, 0)];
        worst = worst.max((v.norm() - 1.0).abs());
    }
    worst
}

#[test]
fn balanced_realisation_against_companion_form() {
    for n in 1..=20 {
        let td = 0.25;
        let b = delay::pade_state_space(td, n).unwrap();
        assert_eq!(b.n_states(), n);
        assert_eq!(b.d()[(0, 0)], if n % 2 == 0 { 1.0 } else { -1.0 });
        // both Gramians are the identity: A + Aᵀ + B Bᵀ = 0 and Aᵀ + A + Cᵀ C = 0
        let (a, bb, c) = (b.a(), b.b(), b.c());
        let scale = a.amax();
        assert!((a + a.transpose() + bb * bb.transpose()).amax() < 1e-13 * scale);
        assert!((a.transpose() + a + c.transpose() * c).amax() < 1e-13 * scale);
        // same transfer function as the coefficients, compared by frequency response
        let p = pade(td, n).unwrap();
        if n <= 10 {
            for x in [0.1, 1.0, 5.0, 20.0] {
                let s = Complex64::new(0.0, x / td);
                assert!(
                    (b.eval(s)[(0, 0)] - p.eval(s)).norm() < 1e-11,
                    "n = {n} x = {x}"
                );
            }
        }
        // the balanced cascade stays all-pass at every order; the companion form does not
        let comp = p.to_state_space().unwrap();
        let (db, dc) = (allpass_defect(&b, td), allpass_defect(&comp, td));
        if n % 4 == 0 {
            println!(
                "n = {n:2}: ||G(jw)| − 1| balanced {db:.1e}, companion {dc:.1e}; \
                 max |A| balanced {:.1e}, companion {:.1e}",
                b.a().amax(),
                comp.a().amax()
            );
        }
        assert!(db < 1e-14, "balanced n = {n}: {db:e}");
        if n >= 16 {
            // 20x before issue 11; its balancing (no squared norms) made the companion form's
            // evaluation better, still 10x off the balanced cascade at n = 17
            assert!(dc > 10.0 * db, "companion n = {n}: {dc:e} vs {db:e}");
        }
        // poles: the eigenvalues of the balanced A are the roots of the denominator; so are
        // those of the companion A (entries up to 1e22 at n = 12), since its eigenvalues are
        // refined on its characteristic function (they were lost to rounding, 0.1 off at
        // n = 12, before issue 11)
        if (8..=12).contains(&n) {
            let want = p.poles().unwrap();
            let far = |got: &[Complex64]| {
                want.iter()
                    .map(|z| {
                        got.iter()
                            .map(|q| (q - z).norm())
                            .fold(f64::INFINITY, f64::min)
                            / z.norm()
                    })
                    .fold(0.0f64, f64::max)
            };
            let (eb, ec) = (far(&b.poles().unwrap()), far(&comp.poles().unwrap()));
            println!("n = {n:2}: pole error balanced {eb:.1e}, companion {ec:.1e}");
            assert!(eb < 1e-9, "balanced poles n = {n}: {eb:e}");
            assert!(ec < 1e-9, "companion poles n = {n}: {ec:e}");
        }
    }
}

#[test]
fn phase_error_against_80_digit_roots() {
    // tests/data/delay_pade.json "phase_error": from the poles in 80-digit arithmetic. Ours
    // come from double-double polished poles; the phase is a sum of n arguments of size up to
    // π plus ω td, so allow a few ulp of ω td.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/delay_pade.json"
    ))
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut worst: f64 = 0.0;
    for c in v["phase_error"].as_array().unwrap() {
        let n = c["n"].as_u64().unwrap() as usize;
        let x: f64 = c["x"].as_str().unwrap().parse().unwrap();
        let want: f64 = c["error"].as_str().unwrap().parse().unwrap();
        for td in [1.0, 0.01] {
            let got = delay::pade_phase_error(td, n, x / td).unwrap();
            let d = (got - want).abs();
            assert!(
                d <= 8.0 * f64::EPSILON * x.max(1.0),
                "n = {n} x = {x}: {got:e} vs {want:e}"
            );
            worst = worst.max(d / x.max(1.0));
        }
    }
    println!("phase error vs 80-digit roots: worst {worst:.1e} · max(1, ω td)");
}

#[test]
fn high_orders_work_to_25_and_fail_loudly_beyond_reach() {
    let p = delay::pade_state_space(1.0, 25).unwrap();
    let (a, b) = (p.a(), p.b());
    assert!((a + a.transpose() + b * b.transpose()).amax() < 1e-13 * a.amax());
    // order 40: the coefficients are still fine, the poles are out of double-double's reach
    assert!(pade(1.0, 40).is_ok());
    assert!(matches!(
        delay::pade_state_space(1.0, 40),
        Err(Error::NotConverged { .. })
    ));
}

#[test]
fn unequal_degree_cascade_against_exact_frequency_response() {
    // tests/data/delay_pade.json "response": P(jw) of Padé(m, n) of e^{-s} in exact rationals
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/delay_pade.json"
    ))
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let f = |x: &serde_json::Value| x.as_str().unwrap().parse::<f64>().unwrap();
    let (mut worst_cascade, mut worst_companion): (f64, f64) = (0.0, 0.0);
    for c in v["response"].as_array().unwrap() {
        let m = c["num_deg"].as_u64().unwrap() as usize;
        let n = c["den_deg"].as_u64().unwrap() as usize;
        let w = f(&c["w"]);
        let want = Complex64::new(f(&c["re"]), f(&c["im"]));
        let s = Complex64::new(0.0, w);
        let cascade = delay::pade_state_space_with_degrees(1.0, m, n).unwrap();
        assert_eq!(cascade.n_states(), n);
        let e = (cascade.eval(s)[(0, 0)] - want).norm() / want.norm();
        assert!(e < 1e-13, "cascade ({m},{n}) w = {w}: {e:e}");
        worst_cascade = worst_cascade.max(e);
        if n >= 16 {
            let comp = pade_with_degrees(1.0, m, n)
                .unwrap()
                .to_state_space()
                .unwrap();
            let ec = (comp.eval(s)[(0, 0)] - want).norm() / want.norm();
            worst_companion = worst_companion.max(ec);
        }
    }
    println!(
        "Padé(m, n) frequency response vs exact rationals: cascade {worst_cascade:.1e}, \
         companion (n >= 16) {worst_companion:.1e}"
    );
    assert!(worst_companion > 10.0 * worst_cascade);
    // stable and unit dc gain where Ehle's theorem says stable
    for n in 1usize..=16 {
        for m in n.saturating_sub(2)..n {
            let c = delay::pade_state_space_with_degrees(0.3, m, n).unwrap();
            assert!(c.is_stable().unwrap(), "({m},{n})");
            assert!(
                (c.dc_gain().unwrap()[(0, 0)] - 1.0).abs() < 1e-12,
                "({m},{n})"
            );
        }
    }
    assert!(delay::pade_state_space_with_degrees(1.0, 3, 2).is_err());
    assert!(delay::pade_state_space_with_degrees(-1.0, 1, 2).is_err());
    assert_eq!(
        delay::pade_state_space_with_degrees(0.0, 1, 2)
            .unwrap()
            .n_states(),
        0
    );
}
