//! Bad input to the LTI core: every constructor and conversion returns the right `Err` variant
//! (matched on the variant and its fields), and nothing panics — also for arbitrary f64 values
//! including NaN, ±∞, subnormals and values near f64::MAX (proptest).

use dynsys::analysis::{damp, second_order, time_constants};
use dynsys::prelude::*;
use nalgebra::dmatrix;
use proptest::prelude::*;

fn ss(
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
) -> dynsys::Result<StateSpace> {
    StateSpace::new(a, b, c, d)
}

fn good_ss() -> StateSpace {
    ss(
        dmatrix![-1.0, 0.5; 0.0, -2.0],
        dmatrix![1.0; 1.0],
        dmatrix![1.0, 0.0],
        dmatrix![0.0],
    )
    .unwrap()
}

// ------------------------------------------------------------------ Poly

#[test]
fn poly_new_rejects_non_finite_naming_index_and_value() {
    for (bad, index) in [(f64::NAN, 1), (f64::INFINITY, 0), (f64::NEG_INFINITY, 2)] {
        let mut c = vec![1.0, 2.0, 3.0];
        c[index] = bad;
        match Poly::new(&c) {
            Err(Error::NonFinite {
                what,
                index: i,
                value,
            }) => {
                assert_eq!(i, index);
                assert!(value.is_nan() && bad.is_nan() || value == bad);
                assert!(what.contains("polynomial"), "{what}");
            }
            other => panic!("{c:?}: {other:?}"),
        }
    }
    // empty and all-zero are the zero polynomial, not an error
    assert!(Poly::new(&[]).unwrap().is_zero());
}

#[test]
fn poly_from_roots_bad_roots() {
    let nan = Complex64::new(f64::NAN, 0.0);
    assert!(matches!(
        Poly::from_roots(&[Complex64::new(1.0, 0.0), nan]),
        Err(Error::NonFinite { index: 1, .. })
    ));
    let inf_im = Complex64::new(0.0, f64::INFINITY);
    assert!(matches!(
        Poly::from_roots(&[inf_im]),
        Err(Error::NonFinite { index: 0, value, .. }) if value == f64::INFINITY
    ));
    // a complex root without its conjugate, and two that are not conjugates
    assert!(matches!(
        Poly::from_roots(&[Complex64::new(-1.0, 2.0)]),
        Err(Error::Invalid { .. })
    ));
    assert!(matches!(
        Poly::from_roots(&[Complex64::new(-1.0, 2.0), Complex64::new(-3.0, -2.0)]),
        Err(Error::Invalid { .. })
    ));
    // roots whose product overflows f64
    let big = Complex64::new(-1e200, 0.0);
    assert!(matches!(
        Poly::from_roots(&[big, big]),
        Err(Error::NonFinite { .. })
    ));
}

#[test]
fn poly_roots_bad_cases() {
    assert!(matches!(Poly::zero().roots(), Err(Error::Invalid { .. })));
    // coefficients that overflowed in arithmetic
    let p = Poly::new(&[1e300, 1.0]).unwrap() * Poly::new(&[1e300, 1.0]).unwrap();
    assert!(!p.is_finite());
    assert!(matches!(p.roots(), Err(Error::NonFinite { .. })));
    // a constant has no roots, and that is not an error
    assert!(Poly::constant(3.0).roots().unwrap().is_empty());
}

// ------------------------------------------------------------------ TransferFunction

#[test]
fn tf_new_bad_values() {
    assert!(matches!(
        TransferFunction::new(&[1.0], &[]),
        Err(Error::Empty { what }) if what == "denominator"
    ));
    assert!(matches!(
        TransferFunction::new(&[1.0], &[0.0, 0.0]),
        Err(Error::ZeroDenominator)
    ));
    assert!(matches!(
        TransferFunction::new(&[1.0, f64::NAN], &[1.0, 1.0]),
        Err(Error::NonFinite { what, index: 1, value }) if what == "numerator" && value.is_nan()
    ));
    assert!(matches!(
        TransferFunction::new(&[1.0], &[f64::NEG_INFINITY, 1.0]),
        Err(Error::NonFinite { what, index: 0, value })
            if what == "denominator" && value == f64::NEG_INFINITY
    ));
    // an empty numerator is the zero transfer function
    assert!(TransferFunction::new(&[], &[1.0]).unwrap().num().is_zero());
}

#[test]
fn tf_from_polys_bad_values() {
    assert!(matches!(
        TransferFunction::from_polys(Poly::constant(1.0), Poly::zero()),
        Err(Error::ZeroDenominator)
    ));
    let inf = Poly::new(&[1e300]).unwrap() * Poly::new(&[1e300]).unwrap();
    assert!(matches!(
        TransferFunction::from_polys(inf.clone(), Poly::constant(1.0)),
        Err(Error::NonFinite { what, .. }) if what == "numerator"
    ));
    assert!(matches!(
        TransferFunction::from_polys(Poly::constant(1.0), inf),
        Err(Error::NonFinite { what, .. }) if what == "denominator"
    ));
}

#[test]
fn improper_tf_has_no_state_space() {
    // Maclaurin delay approximation (4-222): 1 − Td s + Td² s² / 2
    let td = 0.1;
    let g = TransferFunction::new(&[td * td / 2.0, -td, 1.0], &[1.0]).unwrap();
    assert!(matches!(
        g.to_state_space(),
        Err(Error::Improper {
            num_degree: 2,
            den_degree: 0
        })
    ));
    assert!(matches!(
        StateSpace::try_from(&g),
        Err(Error::Improper { .. })
    ));
    // but it is a value: evaluation, poles, zeros work
    assert_eq!(g.eval(Complex64::new(0.0, 0.0)), Complex64::new(1.0, 0.0));
    assert!(g.poles().unwrap().is_empty());
    assert_eq!(g.zeros().unwrap().len(), 2);
}

#[test]
fn division_by_the_zero_transfer_function() {
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
    let zero = TransferFunction::gain(0.0);
    assert!(matches!(g.checked_div(&zero), Err(Error::ZeroDenominator)));
    let q = &g / &zero;
    assert!(!q.is_finite());
    assert!(matches!(q.poles(), Err(Error::NonFinite { .. })));
    assert!(matches!(q.zeros(), Err(Error::NonFinite { .. })));
    assert!(matches!(q.to_state_space(), Err(Error::NonFinite { .. })));
    assert!(matches!(q.feedback(&g), Err(Error::NonFinite { .. })));
    assert!(matches!(g.feedback(&q), Err(Error::NonFinite { .. })));
    assert!(q.dc_gain().is_nan());
    assert!(q.eval(Complex64::new(0.0, 1.0)).re.is_nan());
    // the zero transfer function divided by itself, and 0 / 0 in every operand order
    let _ = &zero / &zero;
    let _ = 0.0 / &zero;
    let _ = &zero / 0.0;
    assert!(matches!(
        zero.checked_div(&zero),
        Err(Error::ZeroDenominator)
    ));
}

#[test]
fn zeros_of_the_zero_transfer_function() {
    let zero = TransferFunction::gain(0.0);
    assert!(matches!(zero.zeros(), Err(Error::Invalid { .. })));
    assert_eq!(zero.dc_gain(), 0.0);
    assert!(zero.poles().unwrap().is_empty());
}

#[test]
fn feedback_algebraic_loop() {
    // G = 1, H = −1: 1 + G H ≡ 0
    let one = TransferFunction::gain(1.0);
    assert!(matches!(
        one.feedback(&TransferFunction::gain(-1.0)),
        Err(Error::AlgebraicLoop { .. })
    ));
    assert!(matches!(
        one.feedback_with_sign(&one, FeedbackSign::Positive),
        Err(Error::AlgebraicLoop { .. })
    ));
    // in state space: I − σ D2 D1 singular
    let g = StateSpace::from_gain(dmatrix![1.0]).unwrap();
    assert!(matches!(
        g.feedback_with_sign(&g, FeedbackSign::Positive),
        Err(Error::AlgebraicLoop { .. })
    ));
    let h = StateSpace::from_gain(dmatrix![-1.0]).unwrap();
    assert!(matches!(g.feedback(&h), Err(Error::AlgebraicLoop { .. })));
    // a biproper forward path with D = 2 and feedback D = −0.5
    let g2 = TransferFunction::new(&[2.0, 1.0], &[1.0, 3.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    let h2 = StateSpace::from_gain(dmatrix![-0.5]).unwrap();
    assert!(matches!(g2.feedback(&h2), Err(Error::AlgebraicLoop { .. })));
}

#[test]
fn second_order_bad_input() {
    for c in [
        vec![1.0, 2.0],           // not quadratic
        vec![1.0, 2.0, 3.0, 4.0], // cubic
        vec![1.0, 2.0, 0.0],      // w_n = 0
        vec![1.0, 2.0, -3.0],     // c / a < 0
        vec![-1.0, 2.0, 3.0],
    ] {
        let p = Poly::new(&c).unwrap();
        assert!(
            matches!(second_order(&p), Err(Error::Invalid { .. })),
            "{c:?}"
        );
    }
    let inf = Poly::new(&[1e300, 1.0, 1.0]).unwrap() * 1e300;
    assert!(matches!(second_order(&inf), Err(Error::Invalid { .. })));
}

// ------------------------------------------------------------------ StateSpace

fn expect_mismatch(
    r: dynsys::Result<StateSpace>,
    matrix: &str,
    expected: (usize, usize),
    found: (usize, usize),
) {
    match r {
        Err(Error::DimensionMismatch {
            what,
            expected: e,
            found: f,
        }) => {
            assert!(what.contains(matrix), "{what} should name {matrix}");
            assert_eq!((e, f), (expected, found), "{what}");
        }
        other => panic!("expected a dimension mismatch of {matrix}, got {other:?}"),
    }
}

#[test]
fn state_space_wrong_shapes() {
    let z = DMatrix::<f64>::zeros;
    expect_mismatch(
        ss(z(2, 3), z(2, 1), z(1, 2), z(1, 1)),
        "matrix A",
        (2, 2),
        (2, 3),
    );
    expect_mismatch(
        ss(z(2, 2), z(3, 1), z(1, 2), z(1, 1)),
        "matrix B",
        (2, 1),
        (3, 1),
    );
    expect_mismatch(
        ss(z(2, 2), z(2, 1), z(1, 3), z(1, 1)),
        "matrix C",
        (1, 2),
        (1, 3),
    );
    expect_mismatch(
        ss(z(2, 2), z(2, 1), z(1, 2), z(2, 1)),
        "matrix D",
        (1, 1),
        (2, 1),
    );
    expect_mismatch(
        ss(z(2, 2), z(2, 2), z(1, 2), z(1, 1)),
        "matrix D",
        (1, 2),
        (1, 1),
    );
    // zero-size pieces are fine: no states, no inputs, no outputs
    assert!(ss(z(0, 0), z(0, 2), z(1, 0), z(1, 2)).is_ok());
    assert!(ss(z(2, 2), z(2, 0), z(0, 2), z(0, 0)).is_ok());
}

#[test]
fn state_space_non_finite_entries() {
    for (k, name) in ["A", "B", "C", "D"].iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut m = [
                dmatrix![-1.0, 0.0; 0.0, -2.0],
                dmatrix![1.0, 0.0; 0.0, 1.0],
                dmatrix![1.0, 0.0; 0.0, 1.0],
                dmatrix![0.0, 0.0; 0.0, 0.0],
            ];
            m[k][(1, 0)] = bad; // row 1, column 0
            let [a, b, c, d] = m;
            match ss(a, b, c, d) {
                Err(Error::NonFiniteEntry {
                    what,
                    row,
                    column,
                    value,
                }) => {
                    assert!(what.contains(&format!("matrix {name}")), "{what}");
                    assert_eq!((row, column), (1, 0));
                    assert!(value.is_nan() == bad.is_nan() && (bad.is_nan() || value == bad));
                }
                other => panic!("{name} with {bad}: {other:?}"),
            }
        }
    }
    assert!(matches!(
        StateSpace::from_gain(dmatrix![1.0, f64::NAN]),
        Err(Error::NonFiniteEntry {
            row: 0,
            column: 1,
            ..
        })
    ));
}

#[test]
fn out_of_range_output_and_input() {
    let g = good_ss();
    assert!(matches!(
        g.transfer_function(1, 0),
        Err(Error::IndexOutOfRange { what, index: 1, len: 1 }) if what == "output"
    ));
    assert!(matches!(
        g.transfer_function(0, 5),
        Err(Error::IndexOutOfRange { what, index: 5, len: 1 }) if what == "input"
    ));
    assert!(matches!(
        g.transfer_function(usize::MAX, usize::MAX),
        Err(Error::IndexOutOfRange { .. })
    ));
    assert!(matches!(
        g.select_outputs(&[0, 1]),
        Err(Error::IndexOutOfRange { what, index: 1, len: 1 }) if what == "output"
    ));
    assert!(matches!(
        g.select_inputs(&[3]),
        Err(Error::IndexOutOfRange { what, index: 3, len: 1 }) if what == "input"
    ));
    // a model without inputs or outputs has no transfer function
    let none = ss(
        DMatrix::zeros(1, 1),
        DMatrix::zeros(1, 0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(0, 0),
    )
    .unwrap();
    assert!(matches!(
        none.transfer_function(0, 0),
        Err(Error::IndexOutOfRange { len: 0, .. })
    ));
    assert!(none.transfer_functions().unwrap().is_empty());
    assert_eq!(none.dc_gain().unwrap().shape(), (0, 0));
}

#[test]
fn interconnection_shape_mismatch() {
    let g = good_ss(); // 1 input, 1 output
    let two_in = ss(
        dmatrix![-1.0],
        dmatrix![1.0, 1.0],
        dmatrix![1.0],
        dmatrix![0.0, 0.0],
    )
    .unwrap(); // 2 inputs, 1 output
    assert!(matches!(
        g.series(&two_in),
        Err(Error::LengthMismatch {
            expected: 1,
            found: 2,
            ..
        })
    ));
    assert!(matches!(
        g.parallel(&two_in),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        g.feedback(&two_in),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        two_in.feedback(&two_in),
        Err(Error::DimensionMismatch { .. })
    ));
}

// ------------------------------------------------------------------ arbitrary values

/// Any f64, with the awkward ones made frequent.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0f64..10.0,
        1 => any::<f64>(),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::MAX),
        1 => Just(-f64::MAX),
        1 => Just(1e200),
        1 => Just(-1e-300),
        1 => Just(f64::MIN_POSITIVE),
        1 => Just(5e-324),
    ]
}

fn wild_vec(max: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(wild(), 0..=max)
}

fn first_non_finite(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

/// Exercises every method of a transfer function; none may panic, and errors must be the
/// documented variants.
fn exercise_tf(g: &TransferFunction, other: &TransferFunction) {
    let finite = g.is_finite();
    match g.poles() {
        Ok(p) => {
            assert!(finite);
            assert_eq!(p.len(), g.den().degree());
            assert!(
                p.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
                "{p:?}"
            );
        }
        Err(e) => assert!(
            matches!(
                e,
                Error::NonFinite { .. }
                    | Error::NotConverged { .. }
                    | Error::Invalid { .. }
                    | Error::ZeroDenominator
            ),
            "{e:?}"
        ),
    }
    match g.zeros() {
        Ok(z) => {
            assert_eq!(z.len(), g.num().degree());
            assert!(
                z.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
                "{z:?}"
            );
        }
        Err(e) => assert!(
            matches!(
                e,
                Error::NonFinite { .. }
                    | Error::NotConverged { .. }
                    | Error::Invalid { .. }
                    | Error::ZeroDenominator
            ),
            "{e:?}"
        ),
    }
    let _ = g.dc_gain();
    let _ = g.eval(Complex64::new(0.0, 1.0));
    let _ = g.eval(Complex64::new(f64::NAN, f64::INFINITY));
    let _ = g.freq_response(&[0.0, 1.0, f64::INFINITY, f64::NAN]);
    let _ = g.normalized();
    let _ = g.approx_eq(other, 1e-9);
    let _ = g.to_string();
    let _ = g.bode(&[0.1, 1.0]);
    let _ = g.damp();
    let _ = g.time_constants();
    match g.to_state_space() {
        Ok(s) => {
            assert!(g.is_proper());
            assert_eq!(s.n_states(), g.den().degree());
            let _ = s.transfer_function(0, 0);
            let _ = s.poles();
            let _ = s.dc_gain();
        }
        Err(e) => assert!(
            matches!(
                e,
                Error::Improper { .. } | Error::NonFinite { .. } | Error::NonFiniteEntry { .. }
            ),
            "{e:?}"
        ),
    }
    let _ = g.series(other);
    let _ = g.parallel(other);
    for sign in [FeedbackSign::Negative, FeedbackSign::Positive] {
        if let Err(e) = g.feedback_with_sign(other, sign) {
            assert!(
                matches!(e, Error::NonFinite { .. } | Error::AlgebraicLoop { .. }),
                "{e:?}"
            );
        }
    }
    let _ = g + other;
    let _ = g - other;
    let _ = g * other;
    let _ = g / other;
    let _ = -g;
    let _ = g / 0.0;
    let _ = 0.0 / g;
    if let Err(e) = g.checked_div(other) {
        assert!(matches!(e, Error::ZeroDenominator));
        assert!(other.num().is_zero());
    }
}

fn exercise_ss(s: &StateSpace, other: &StateSpace) {
    match s.poles() {
        Ok(p) => {
            assert_eq!(p.len(), s.n_states());
            assert!(
                p.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
                "{p:?}"
            );
        }
        Err(e) => assert!(matches!(e, Error::NotConverged { .. }), "{e:?}"),
    }
    let _ = s.is_stable();
    let _ = s.damp();
    let _ = s.time_constants();
    match s.dc_gain() {
        Ok(g) => assert_eq!(g.shape(), (s.n_outputs(), s.n_inputs())),
        Err(e) => assert!(
            matches!(
                e,
                Error::NotConverged { .. }
                    | Error::NonFinite { .. }
                    | Error::NonFiniteEntry { .. }
                    | Error::Singular { .. }
            ),
            "{e:?}"
        ),
    }
    let _ = s.eval(Complex64::new(0.0, 1.0));
    let _ = s.eval(Complex64::new(0.0, 0.0));
    let _ = s.freq_response(&[0.0, 1.0, f64::INFINITY]);
    for i in 0..=s.n_outputs() {
        for j in 0..=s.n_inputs() {
            match s.transfer_function(i, j) {
                Ok(g) => {
                    assert!(i < s.n_outputs() && j < s.n_inputs());
                    assert!(g.is_finite());
                    assert_eq!(g.den().degree(), s.n_states());
                }
                Err(Error::IndexOutOfRange { .. }) => {
                    assert!(i >= s.n_outputs() || j >= s.n_inputs())
                }
                Err(e) => assert!(
                    matches!(e, Error::NotConverged { .. } | Error::NonFinite { .. }),
                    "{e:?}"
                ),
            }
        }
    }
    let _ = s.series(other);
    let _ = s.parallel(other);
    let _ = s.feedback(other);
    let _ = s.feedback_with_sign(other, FeedbackSign::Positive);
    let _ = s.select_outputs(&[0, 7]);
    let _ = s.select_inputs(&[0]);
}

/// A (possibly invalid) model: shapes usually consistent, sometimes not; entries wild or tame.
fn wild_ss() -> impl Strategy<Value = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
    (0usize..4, 0usize..3, 0usize..3, 0usize..6, any::<bool>()).prop_flat_map(
        |(n, m, p, skew, tame)| {
            // occasionally one dimension is off by one
            let (na, mb, pc, nd) = match skew {
                0 => (n + 1, m, p, n),
                1 => (n, m + 1, p, n),
                2 => (n, m, p + 1, n),
                _ => (n, m, p, n),
            };
            let entry = if tame {
                (-3.0f64..3.0).boxed()
            } else {
                wild().boxed()
            };
            let mat = move |r: usize, c: usize| {
                prop::collection::vec(entry.clone(), r * c)
                    .prop_map(move |v| DMatrix::from_row_slice(r, c, &v))
            };
            (mat(na, nd), mat(nd, m), mat(p, n), mat(pc, mb))
        },
    )
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(128))]

    #[test]
    fn poly_new_and_roots_never_panic(c in wild_vec(7)) {
        match Poly::new(&c) {
            Ok(p) => {
                prop_assert!(first_non_finite(&c).is_none());
                match p.roots() {
                    Ok(r) => {
                        prop_assert_eq!(r.len(), p.degree());
                        prop_assert!(r.iter().all(|z| z.re.is_finite() && z.im.is_finite()), "{:?}", r);
                    }
                    Err(e) => prop_assert!(
                        matches!(e, Error::Invalid { .. } | Error::NotConverged { .. }),
                        "{:?}", e
                    ),
                }
                let _ = p.eval(1.0);
                let _ = p.derivative();
                let _ = p.monic();
                let _ = &p * &p;
                let _ = p.to_string();
            }
            Err(Error::NonFinite { index, .. }) => {
                prop_assert_eq!(Some(index), first_non_finite(&c));
            }
            Err(e) => prop_assert!(false, "unexpected {:?}", e),
        }
    }

    #[test]
    fn from_roots_never_panics(re in wild_vec(5), im in wild_vec(5)) {
        let roots: Vec<Complex64> = re.iter().zip(&im).map(|(a, b)| Complex64::new(*a, *b)).collect();
        if let Ok(p) = Poly::from_roots(&roots) {
            prop_assert!(p.is_finite());
        }
        // with conjugates added, only non-finite values may fail
        let mut with_conj = roots.clone();
        with_conj.extend(roots.iter().filter(|z| z.im != 0.0).map(|z| z.conj()));
        match Poly::from_roots(&with_conj) {
            Ok(p) => prop_assert!(p.is_finite()),
            Err(e) => prop_assert!(matches!(e, Error::NonFinite { .. } | Error::Invalid { .. }), "{:?}", e),
        }
    }

    #[test]
    fn tf_new_and_every_method_never_panic(num in wild_vec(5), den in wild_vec(5), num2 in wild_vec(3), den2 in wild_vec(3)) {
        let g = TransferFunction::new(&num, &den);
        match &g {
            Ok(g) => prop_assert!(g.is_finite()),
            Err(Error::Empty { .. }) => prop_assert!(den.is_empty()),
            Err(Error::ZeroDenominator) => prop_assert!(den.iter().all(|&x| x == 0.0)),
            Err(Error::NonFinite { what, index, .. }) => {
                let culprit = if what == "numerator" { &num } else { &den };
                prop_assert_eq!(Some(*index), first_non_finite(culprit));
            }
            Err(e) => prop_assert!(false, "unexpected {:?}", e),
        }
        let tame = TransferFunction::new(&[1.0, 2.0], &[1.0, 3.0, 2.0]).unwrap();
        let other = TransferFunction::new(&num2, &den2).unwrap_or(tame.clone());
        if let Ok(g) = &g {
            exercise_tf(g, &other);
            exercise_tf(&other, g);
            // values that overflowed or divided by zero in arithmetic
            exercise_tf(&(g / &TransferFunction::gain(0.0)), &other);
            exercise_tf(&(g * 1e300 * 1e300), &tame);
        }
    }

    #[test]
    fn state_space_new_and_every_method_never_panic((a, b, c, d) in wild_ss(), (a2, b2, c2, d2) in wild_ss()) {
        let all_finite = [&a, &b, &c, &d].iter().all(|m| m.iter().all(|v| v.is_finite()));
        let n = a.nrows();
        let shapes_ok = a.ncols() == n && b.nrows() == n && c.ncols() == n
            && d.nrows() == c.nrows() && d.ncols() == b.ncols();
        match StateSpace::new(a, b, c, d) {
            Ok(s) => {
                prop_assert!(all_finite && shapes_ok);
                let other = StateSpace::new(a2, b2, c2, d2).unwrap_or_else(|_| good_ss());
                exercise_ss(&s, &other);
                exercise_ss(&other, &s);
            }
            Err(Error::DimensionMismatch { .. }) => prop_assert!(!shapes_ok),
            Err(Error::NonFiniteEntry { .. }) => prop_assert!(shapes_ok && !all_finite),
            Err(e) => prop_assert!(false, "unexpected {:?}", e),
        }
    }

    #[test]
    fn analysis_never_panics(re in wild_vec(4), im in wild_vec(4), c in wild_vec(4)) {
        let poles: Vec<Complex64> = re.iter().zip(&im).map(|(a, b)| Complex64::new(*a, *b)).collect();
        let _ = damp(&poles);
        let _ = time_constants(&poles);
        if let Ok(p) = Poly::new(&c)
            && let Ok((wn, zeta)) = second_order(&p)
        {
            prop_assert!(wn.is_finite() && wn > 0.0 && zeta.is_finite());
        }
    }
}

#[test]
fn huge_but_finite_entries_do_not_hang_or_panic() {
    // column norms that overflow f64 inside the eigenvalue balancing
    let s = ss(
        dmatrix![1e200, 1.0; -1e200, 1e-200],
        dmatrix![1.0; 1e200],
        dmatrix![1e200, 1.0],
        dmatrix![0.0],
    )
    .unwrap();
    let _ = s.poles();
    let _ = s.transfer_function(0, 0);
    let _ = s.dc_gain();
    let p = Poly::new(&[1e-300, 1.0, 1e300]).unwrap();
    let _ = p.roots();
    let p = Poly::new(&[1.0, 1e200, 1.0, 1e200]).unwrap();
    let _ = p.roots();
    // quadratics at the ends of the range: finite roots, product c and sum −b
    for (b, c) in [
        (f64::MAX, 1.0),
        (1.0, f64::MAX),
        (-f64::MAX, -f64::MAX),
        (5e-324, 5e-324),
    ] {
        let r = Poly::new(&[1.0, b, c]).unwrap().roots().unwrap();
        assert!(
            r.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
            "{b} {c}: {r:?}"
        );
    }
    let r = Poly::new(&[1.0, f64::MAX, 1.0]).unwrap().roots().unwrap();
    let (small, large) = if r[0].norm() < r[1].norm() {
        (r[0], r[1])
    } else {
        (r[1], r[0])
    };
    assert_eq!(large.re, -f64::MAX);
    assert_eq!(small.re, 1.0 / -f64::MAX); // subnormal, from the product of the roots
    // a matrix with an entry at f64::MAX still has eigenvalues
    let s = ss(
        dmatrix![-f64::MAX, 1.0; 1.0, -1.0],
        dmatrix![1.0; 0.0],
        dmatrix![1.0, 0.0],
        dmatrix![0.0],
    )
    .unwrap();
    let p = s.poles().unwrap();
    assert!(p.iter().all(|z| z.re.is_finite()), "{p:?}");
}
