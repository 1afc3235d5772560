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
