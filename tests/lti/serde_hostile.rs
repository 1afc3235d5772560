//! Deserialising the LTI values (`Poly`, `TransferFunction`, `StateSpace`, `TimeDomain`,
//! `Zpk`, `PoleInfo`) from malformed and hostile JSON: each an `Err`, never a panic, an abort
//! or a value that breaks its own invariants; valid values round-trip exactly. The shapes a
//! `StateSpace` declares are checked before any matrix is built (2³² × 2³² entries over an
//! empty data array segfaulted in release, through nalgebra's unchecked product).
#![cfg(feature = "serde")]

use dynsys::TimeDomain;
use dynsys::analysis::PoleInfo;
use dynsys::prelude::*;
use dynsys::structure::Zpk;
use proptest::prelude::*;

/// Every string must fail to deserialise as `T`, quickly and without a panic.
fn all_refused<T: serde::de::DeserializeOwned + std::fmt::Debug>(what: &str, cases: &[&str]) {
    for text in cases {
        let t = std::time::Instant::now();
        let r = serde_json::from_str::<T>(text);
        assert!(r.is_err(), "{what} {text}: {r:?}");
        assert!(
            t.elapsed() < std::time::Duration::from_secs(1),
            "{what} {text}"
        );
    }
}

#[test]
fn malformed_polynomials_are_errors() {
    all_refused::<Poly>(
        "Poly",
        &[
            r#"{"coeffs":null}"#,
            r#"{"coeffs":[1.0,"x"]}"#,
            r#"{"coeffs":[1e999]}"#,
            r#"{}"#,
            r#"[]"#,
            r#""s""#,
        ],
    );
    // no coefficients (panicked before): the zero polynomial, as Poly::new(&[]) gives
    let p: Poly = serde_json::from_str(r#"{"coeffs":[]}"#).unwrap();
    assert!(p.is_zero());
    let p: Poly = serde_json::from_str(r#"{"coeffs":[0.0,0.0,2.0,1.0]}"#).unwrap();
    assert_eq!(p.coeffs(), &[2.0, 1.0]); // leading zeros dropped, as Poly::new does
}

#[test]
fn malformed_transfer_functions_are_errors() {
    all_refused::<TransferFunction>(
        "TransferFunction",
        &[
            r#"{"num":{"coeffs":[1.0]},"den":{"coeffs":[0.0]}}"#,
            r#"{"num":{"coeffs":[1.0]},"den":{"coeffs":[]}}"#,
            r#"{"num":{"coeffs":[1.0]}}"#,
            r#"{"num":{"coeffs":[1.0]},"den":{"coeffs":[1.0,1.0]},"domain":{"Discrete":{"ts":0.0}}}"#,
            r#"{"num":{"coeffs":[1.0]},"den":{"coeffs":[1.0,1.0]},"domain":{"Discrete":{"ts":-1.0}}}"#,
            r#"{"num":{"coeffs":[1.0]},"den":{"coeffs":[1.0,1.0]},"domain":"Sampled"}"#,
        ],
    );
    // written before the time domain existed: continuous
    let g: TransferFunction =
        serde_json::from_str(r#"{"num":{"coeffs":[1.0]},"den":{"coeffs":[1.0,1.0]}}"#).unwrap();
    assert_eq!(g.domain(), TimeDomain::Continuous);
}

#[test]
fn malformed_state_space_models_are_errors() {
    let huge = 1u64 << 32;
    let hostile = [
        // B with 2 rows for a 1-state A
        r#"{"a":[[-1.0],1,1],"b":[[1.0,2.0],2,1],"c":[[1.0],1,1],"d":[[0.0],1,1]}"#.to_string(),
        // declared 2³² × 2³² over no data (segfaulted in release)
        format!(r#"{{"a":[[],{huge},{huge}],"b":[[],{huge},0],"c":[[],0,{huge}],"d":[[],0,0]}}"#),
        // declared shapes whose product overflows usize
        format!(
            r#"{{"a":[[1.0],{},{}],"b":[[1.0],1,1],"c":[[1.0],1,1],"d":[[0.0],1,1]}}"#,
            u64::MAX,
            u64::MAX
        ),
        // data longer than the shape
        r#"{"a":[[-1.0,2.0],1,1],"b":[[1.0],1,1],"c":[[1.0],1,1],"d":[[0.0],1,1]}"#.to_string(),
        r#"{"a":[[1e999],1,1],"b":[[1.0],1,1],"c":[[1.0],1,1],"d":[[0.0],1,1]}"#.to_string(),
        r#"{"a":[[-1.0],1,-1],"b":[[1.0],1,1],"c":[[1.0],1,1],"d":[[0.0],1,1]}"#.to_string(),
        r#"{"a":[[-1.0],1,1],"b":[[1.0],1,1],"c":[[1.0],1,1]}"#.to_string(),
        r#"{"a":[[-1.0],1,1],"b":[[1.0],1,1],"c":[[1.0],1,1],"d":[[0.0],1,1],"domain":{"Discrete":{"ts":0.0}}}"#.to_string(),
    ];
    let refs: Vec<&str> = hostile.iter().map(String::as_str).collect();
    all_refused::<StateSpace>("StateSpace", &refs);
    // the mismatch names the matrix and reads as a shape
    let e = serde_json::from_str::<StateSpace>(&hostile[1])
        .unwrap_err()
        .to_string();
    assert!(e.contains("matrix A"), "{e}");
}

#[test]
fn malformed_zeros_poles_gains_and_pole_infos_are_errors() {
    all_refused::<Zpk>(
        "Zpk",
        &[
            // a complex pole without its conjugate
            r#"{"zeros":[],"poles":[[-1.0,2.0]],"gain":1.0}"#,
            r#"{"zeros":[],"poles":[[-1.0,0.0]],"gain":1e999}"#,
            r#"{"zeros":[],"poles":[[-1.0]],"gain":1.0}"#,
            r#"{"zeros":[],"gain":1.0}"#,
        ],
    );
    let z: Zpk =
        serde_json::from_str(r#"{"zeros":[],"poles":[[-1.0,2.0],[-1.0,-2.0]],"gain":5.0}"#)
            .unwrap();
    assert_eq!(z.poles().len(), 2);
    all_refused::<PoleInfo>(
        "PoleInfo",
        &[
            r#"{"pole":[1e999,0.0],"wn":1.0,"zeta":1.0,"time_constant":1.0}"#,
            r#"{"pole":[-1.0],"wn":1.0,"zeta":1.0,"time_constant":1.0}"#,
            r#"{"wn":1.0}"#,
        ],
    );
}

/// A (possibly invalid) serialised matrix: its declared shape off by one now and then, or
/// absurd, over data of any length.
fn raw_matrix() -> impl Strategy<Value = String> {
    (
        prop::collection::vec(-1e3f64..1e3, 0..5),
        prop_oneof![4 => 0u64..3, 1 => Just(1u64 << 32), 1 => Just(u64::MAX)],
        prop_oneof![4 => 0u64..3, 1 => Just(1u64 << 33), 1 => Just(u64::MAX / 2)],
    )
        .prop_map(|(data, r, c)| format!("[{},{r},{c}]", serde_json::to_string(&data).unwrap()))
}

fn domain() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        Just(r#","domain":"Continuous""#.to_string()),
        prop_oneof![Just(0.1), Just(0.0), Just(-1.0), Just(1e308), Just(5e-324)]
            .prop_map(|ts: f64| format!(r#","domain":{{"Discrete":{{"ts":{ts:e}}}}}"#)),
    ]
}

fn poly_json() -> impl Strategy<Value = String> {
    prop::collection::vec(
        prop_oneof![
            3 => -10.0f64..10.0,
            1 => Just(0.0),
            1 => Just(1e300),
            1 => Just(-1e-300),
            1 => Just(f64::MAX),
        ],
        0..5,
    )
    .prop_map(|c| format!(r#"{{"coeffs":{}}}"#, serde_json::to_string(&c).unwrap()))
}

proptest! {
    // cheap cases (a parse and a validation each): many of them
    #![proptest_config(crate::common::proptest_config::with_cases(6_000))]

    /// Whatever the JSON, a `StateSpace` deserialises to a valid model (it round-trips and
    /// its methods run) or to an error; never a panic, an abort or a huge allocation.
    #[test]
    fn state_space_from_hostile_json(
        a in raw_matrix(), b in raw_matrix(), c in raw_matrix(), d in raw_matrix(),
        dom in domain()
    ) {
        let text = format!(r#"{{"a":{a},"b":{b},"c":{c},"d":{d}{dom}}}"#);
        if let Ok(g) = serde_json::from_str::<StateSpace>(&text) {
            let again = StateSpace::new(g.a().clone(), g.b().clone(), g.c().clone(), g.d().clone())
                .unwrap()
                .with_domain(g.domain())
                .unwrap();
            prop_assert_eq!(&again, &g);
            let back: StateSpace = serde_json::from_str(&serde_json::to_string(&g).unwrap()).unwrap();
            prop_assert_eq!(&back, &g);
            let _ = g.poles();
            let _ = g.dc_gain();
        }
    }

    /// A `TransferFunction` or `Poly` from hostile JSON: valid (finite coefficients, non-zero
    /// denominator, a valid sample time) or an error.
    #[test]
    fn transfer_function_from_hostile_json(num in poly_json(), den in poly_json(), dom in domain()) {
        let text = format!(r#"{{"num":{num},"den":{den}{dom}}}"#);
        if let Ok(g) = serde_json::from_str::<TransferFunction>(&text) {
            prop_assert!(g.is_finite() && !g.den().is_zero(), "{}", text);
            prop_assert!(g.domain().checked().is_ok());
            let back: TransferFunction =
                serde_json::from_str(&serde_json::to_string(&g).unwrap()).unwrap();
            prop_assert_eq!(&back, &g);
            let _ = g.poles();
            let _ = g.eval(Complex64::new(0.0, 1.0));
        }
        if let Ok(p) = serde_json::from_str::<Poly>(&num) {
            prop_assert!(!p.coeffs().is_empty() && p.is_finite());
            let _ = p.roots();
        }
    }
}
