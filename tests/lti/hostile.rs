//! Hostile input to the LTI core (issue 11, "no silent wrong answers"): stiff and badly scaled
//! models, polynomials with wide coefficient ranges, dc gains with cancellations at s = 0,
//! evaluation at a pole, overflow in arithmetic, and malformed JSON for every serde type.
//! Nothing here may panic, hang, or return `Ok` with a wrong or non-finite value.

use dynsys::prelude::*;

/// Relative error of `got` against `want`.
fn rel(got: f64, want: f64) -> f64 {
    ((got - want) / want).abs()
}

// ------------------------------------------------------------------ stiff realisations

/// The case: 1 / ((s + 1e8)(s + 1e6)(s + 1)) in controllable canonical form. Before:
/// poles [−1e8, −1e6, 0], unstable, dc gain ∞, the round trip growing a factor s.
#[test]
fn stiff_realisation_keeps_its_slow_pole() {
    let want = [-1e8, -1e6, -1.0];
    let den = Poly::from_roots(&want.map(|r| Complex64::new(r, 0.0))).unwrap();
    let g = TransferFunction::from_polys(Poly::constant(1.0), den.clone()).unwrap();
    let ss = g.to_state_space().unwrap();
    let poles = ss.poles().unwrap();
    for (p, w) in poles.iter().zip(want) {
        // the poles are well conditioned (relative condition about 1): rounding only
        assert!(rel(p.re, w) < 1e-13, "{p} vs {w}");
        assert_eq!(p.im, 0.0);
    }
    assert!(ss.is_stable().unwrap());
    let dc = ss.dc_gain().unwrap()[(0, 0)];
    assert!(rel(dc, 1e-14) < 1e-12, "dc gain {dc:e}");
    let back = ss.transfer_function(0, 0).unwrap();
    assert_eq!(back.den().degree(), 3);
    assert_eq!(back.num().degree(), 0);
    assert!(rel(back.dc_gain(), 1e-14) < 1e-12);
    approx::assert_relative_eq!(back, g, max_relative = 1e-13);
}

/// Poles spread over 16 decades, well conditioned after balancing: each to 1e-10 relative.
#[test]
fn poles_over_sixteen_decades() {
    let want = [-1e8, -1e4, -1.0, -1e-4, -1e-8];
    let den = Poly::from_roots(&want.map(|r| Complex64::new(r, 0.0))).unwrap();
    let g = TransferFunction::from_polys(Poly::constant(1.0), den).unwrap();
    let ss = g.to_state_space().unwrap();
    for (p, w) in ss.poles().unwrap().iter().zip(want) {
        assert!(rel(p.re, w) < 1e-10, "{p} vs {w}");
    }
    // the same system as a series connection of first-order lags: exact (1×1 blocks)
    let mut chain = StateSpace::from_gain(nalgebra::dmatrix![1.0]).unwrap();
    for w in want {
        let lag = TransferFunction::new(&[1.0], &[1.0, -w]).unwrap();
        chain = chain.series(&lag.to_state_space().unwrap()).unwrap();
    }
    let mut got: Vec<f64> = chain.poles().unwrap().iter().map(|p| p.re).collect();
    got.sort_by(f64::total_cmp);
    assert_eq!(got, want.to_vec());
}

/// Entries around 1e154 and up: a Frobenius norm overflows; the poles must not all become 0.
#[test]
fn huge_entries_keep_their_poles() {
    for k in [1e100f64, 1e154, 1e200] {
        let a = nalgebra::dmatrix![-2.0 * k, -k * k.sqrt(); k.sqrt(), 0.0];
        let ss = StateSpace::new(
            a,
            nalgebra::dmatrix![1.0; 0.0],
            nalgebra::dmatrix![0.0, 1.0],
            nalgebra::dmatrix![0.0],
        )
        .unwrap();
        // s² + 2k s + k² = (s + k)²
        for p in ss.poles().unwrap() {
            assert!((p.norm() - k).abs() < 1e-7 * k, "k = {k:e}: {p}");
        }
    }
}

/// A pole at −1e-20 of a companion form is not 0; an integrator is.
#[test]
fn tiny_poles_are_not_snapped_to_zero() {
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0 + 1e-20, 1e-20]).unwrap();
    let p = g.to_state_space().unwrap().poles().unwrap();
    assert!(rel(p[1].re, -1e-20) < 1e-14, "{p:?}");
    let i = TransferFunction::new(&[1.0], &[1.0, 1.0, 0.0]).unwrap();
    assert_eq!(
        i.to_state_space().unwrap().poles().unwrap()[1],
        Complex64::new(0.0, 0.0)
    );
}

// ------------------------------------------------------------------ wide coefficient ranges

/// Backward error `|p(r)| / Σ |c_k| |r|^k` of a root, evaluated on the reversed polynomial
/// for `|r| > 1` (no overflow): independent of the crate's root finder.
fn backward_error(c: &[f64], r: Complex64) -> f64 {
    let (z, coeffs): (Complex64, Vec<f64>) = if r.norm() <= 1.0 {
        (r, c.to_vec())
    } else {
        // 1 / r by the conjugate over |r|², scaled first (num-complex's `1 / r` overflows)
        let m = r.norm();
        let u = r / m;
        (u.conj() / m, c.iter().rev().copied().collect())
    };
    let (mut f, mut fa) = (Complex64::new(0.0, 0.0), 0.0);
    for &k in &coeffs {
        f = f * z + k;
        fa = fa * z.norm() + k.abs();
    }
    f.norm() / fa
}

/// The cases: `s³ + 1e32 s² + 1e32 s + 1e32` gave [−1e32, 0, 0] (true: −1e32 and
/// −½ ± 0.866j); `−8.2 s³ + 1e300` gave three zeros.
#[test]
fn wide_coefficient_ranges_keep_every_root() {
    let c = [1.0, 1e32, 1e32, 1e32];
    let r = Poly::new(&c).unwrap().roots().unwrap();
    assert_eq!(r.len(), 3);
    let half = Complex64::new(-0.5, 0.75f64.sqrt());
    assert!(
        r.iter().any(|z| rel(z.re, -1e32) < 1e-15 && z.im == 0.0),
        "{r:?}"
    );
    assert!(r.iter().any(|z| (z - half).norm() < 1e-15), "{r:?}");
    assert!(r.iter().any(|z| (z - half.conj()).norm() < 1e-15), "{r:?}");
    for z in &r {
        assert!(backward_error(&c, *z) < 1e-15, "{z}");
    }
    // −8.2 s³ + 1e300: three roots of magnitude (1e300 / 8.2)^(1/3), one real
    let c = [-8.2, 0.0, 0.0, 1e300];
    let r = Poly::new(&c).unwrap().roots().unwrap();
    let m = (1e300f64 / 8.2).cbrt();
    assert_eq!(r.len(), 3);
    for z in &r {
        assert!(rel(z.norm(), m) < 1e-14, "{z} vs {m:e}");
        assert!(backward_error(&c, *z) < 1e-15, "{z}");
    }
    assert!(r.iter().any(|z| z.im == 0.0 && rel(z.re, m) < 1e-14));
}

/// Random polynomials with coefficients spread over ±150 decades: every root carries a small
/// backward error (or the call is an error, never a wrong root).
#[test]
fn every_root_carries_a_small_backward_error() {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for trial in 0..300 {
        let n = 3 + trial % 8;
        let c: Vec<f64> = (0..=n)
            .map(|_| (2.0 * uniform() - 1.0) * 10f64.powf(300.0 * uniform() - 150.0))
            .collect();
        let p = Poly::new(&c).unwrap();
        match p.roots() {
            Ok(r) => {
                assert_eq!(r.len(), n);
                for z in &r {
                    let eta = backward_error(&c, *z);
                    assert!(eta < 1e-13, "{c:?}: root {z} has backward error {eta:e}");
                }
            }
            Err(e) => assert!(
                matches!(e, Error::Invalid { .. } | Error::NotConverged { .. }),
                "{e}"
            ),
        }
    }
}

// ------------------------------------------------------------------ structural dc gains

/// python-control's `test_dc_gain_integrator` system (`control/tests/statesp_test.py`): A
/// upper triangular, first column 0, 2 elsewhere on and above the diagonal, B = C = I, D = 0.
/// Worked by hand: with u on input j, `s x0 = 2 (x1 + … + x4)` and `(s − 2) x1` equal
/// `2 (x2 + … + x4)`, so x0 = x1 for j ≥ 2: G(0,2) = 2/(s−2)², G(0,3) = 2s/(s−2)³,
/// G(0,4) = 2s²/(s−2)⁴ have finite gains ½, 0, 0 where the mode at 0 cannot be seen;
/// G(0,0) = 1/s and G(0,1) = 2/(s(s−2)) are ±∞. (python-control answers ∞ for every entry:
/// its test asks for that; the limits are these.) Before: (0,3) was −∞, (0,4) −5.9e-17.
#[test]
fn dc_gain_with_an_integrator_that_some_entries_cannot_see() {
    let n = 5;
    let mut a = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        for j in i..n {
            a[(i, j)] = 2.0;
        }
    }
    a[(0, 0)] = 0.0;
    let ss = StateSpace::new(
        a,
        DMatrix::identity(n, n),
        DMatrix::identity(n, n),
        DMatrix::zeros(n, n),
    )
    .unwrap();
    let g = ss.dc_gain().unwrap();
    assert_eq!(g[(0, 0)], f64::INFINITY);
    assert_eq!(g[(0, 1)], f64::NEG_INFINITY);
    assert!((g[(0, 2)] - 0.5).abs() < 1e-14, "{g}");
    assert!(g[(0, 3)].abs() < 1e-14, "{g}");
    assert!(g[(0, 4)].abs() < 1e-14, "{g}");
    // rows 1 … 4 see no integrator: the inverse of the lower-right block, −A22⁻¹
    let a22 = ss.a().view((1, 1), (4, 4)).clone_owned();
    let want = -a22.try_inverse().unwrap();
    for i in 1..n {
        assert_eq!(g[(i, 0)], 0.0, "{g}");
        for j in 1..n {
            assert!((g[(i, j)] - want[(i - 1, j - 1)]).abs() < 1e-14, "{g}");
        }
    }
}

/// The motor's speed sees none of its angle's integrator; its angle does (a double check
/// against the transfer functions' own dc gains).
#[test]
fn dc_gain_of_the_motor_entry_by_entry() {
    let motor = dynsys::models::dc_motor::DcMotor::default().state_space();
    let g = motor.dc_gain().unwrap();
    for i in 0..3 {
        for j in 0..2 {
            let want = motor.transfer_function(i, j).unwrap().dc_gain();
            if want.is_finite() {
                assert!(
                    (g[(i, j)] - want).abs() <= 1e-12 * want.abs().max(1e-12),
                    "({i},{j}): {g}"
                );
            } else {
                assert_eq!(g[(i, j)], want, "({i},{j})");
            }
        }
    }
    assert_eq!(g[(2, 0)], f64::INFINITY);
}

// ------------------------------------------------------------------ poles, overflow, subnormals

/// `TransferFunction::eval` at a pole was NaN + NaN j while `StateSpace::eval` said ∞: both are
/// infinite now; at a root the numerator shares, the limit.
#[test]
fn eval_at_a_pole_is_infinite_in_both_forms() {
    let g = TransferFunction::new(&[2.0], &[1.0, 3.0, 2.0]).unwrap(); // 2 / ((s + 1)(s + 2))
    let ss = g.to_state_space().unwrap();
    for p in [-1.0, -2.0] {
        let s = Complex64::new(p, 0.0);
        let (a, b) = (g.eval(s), ss.eval(s)[(0, 0)]);
        assert!(a.norm().is_infinite(), "{a}");
        assert!(b.norm().is_infinite(), "{b}");
        assert!(!a.re.is_nan() && !a.im.is_nan());
    }
    // (s + 1) / ((s + 1)(s + 2)) at s = −1: the limit 1 / (s + 2) = 1
    let h = TransferFunction::new(&[1.0, 1.0], &[1.0, 3.0, 2.0]).unwrap();
    assert_eq!(h.eval(Complex64::new(-1.0, 0.0)), Complex64::new(1.0, 0.0));
    // the integrator at 0
    assert!(
        TransferFunction::integrator()
            .eval(Complex64::new(0.0, 0.0))
            .norm()
            .is_infinite()
    );
    // |D(jω)|² beyond f64 (num-complex's quotient is 0 there): still the quotient
    let v = TransferFunction::new(&[1e200], &[1.0, 0.0])
        .unwrap()
        .eval(Complex64::new(0.0, 1e160));
    assert!((v - Complex64::new(0.0, -1e40)).norm() < 1e26, "{v}");
}

/// A closed loop whose coefficients overflow was `Ok` with inf coefficients.
#[test]
fn feedback_that_overflows_is_an_error() {
    let g = TransferFunction::new(&[1e200], &[1.0, 1.0]).unwrap();
    match g.feedback(&g) {
        Err(Error::NonFinite { what, .. }) => assert!(what.contains("overflow"), "{what}"),
        other => panic!("{other:?}"),
    }
    let ss = g.to_state_space().unwrap();
    assert!(
        ss.feedback(&ss).is_err() || ss.feedback(&ss).unwrap().a().iter().all(|v| v.is_finite())
    );
}

/// `normalized()` of a subnormal leading coefficient gave inf coefficients.
#[test]
fn normalized_with_a_subnormal_leading_coefficient() {
    // 5e-324 s + 1e-300: monic form s + 2e23, representable
    let g = TransferFunction::new(&[1e-310], &[5e-324, 1e-300]).unwrap();
    let n = g.normalized();
    assert_eq!(n.den().leading(), 1.0);
    assert!(n.is_finite(), "{n:?}");
    assert!(rel(n.den().coeffs()[1], 1e-300 / 5e-324) < 1e-15);
    // 5e-324 s + 1: the monic form overflows; the same function with finite coefficients
    let g = TransferFunction::new(&[1.0], &[5e-324, 1.0]).unwrap();
    let n = g.normalized();
    assert!(n.is_finite(), "{n:?}");
    for w in [1e-3, 1.0, 1e3] {
        let s = Complex64::new(0.0, w);
        assert!((n.eval(s) - g.eval(s)).norm() < 1e-15, "{w}");
    }
    assert!(Poly::new(&[5e-324, 1e-300]).unwrap().monic().is_finite());
}
