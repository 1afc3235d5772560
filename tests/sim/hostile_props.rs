//! "Nothing panics, nothing is `Ok` and wrong" for the run surface of every method (issue 11),
//! by proptest: random small models with tame, stiff and wild entries, continuous or sampled,
//! careless steps and spans, every destination — an `Ok` run has finite samples on its grid,
//! an `Err` is one of the documented variants. And the run's serde types from hostile JSON.

use dynsys::prelude::*;
use nalgebra::DMatrix;
use proptest::prelude::*;

/// An entry of a model: mostly tame, sometimes stiff or wild (never NaN: the constructor
/// refuses those, as the LTI suite checks).
fn entry() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -5.0f64..5.0,
        1 => Just(-1e4),
        1 => Just(1e6),
        1 => Just(-1e300),
        1 => Just(5e-324),
        1 => Just(0.0),
    ]
}

/// A valid model with 0–3 states, 1–2 inputs, 1–2 outputs; continuous, or sampled at `ts`.
fn model() -> impl Strategy<Value = StateSpace> {
    (
        0usize..4,
        1usize..3,
        1usize..3,
        prop_oneof![3 => Just(None), 1 => Just(Some(0.25))],
    )
        .prop_flat_map(|(n, m, p, ts)| {
            let mat = |r: usize, c: usize| {
                prop::collection::vec(entry(), r * c)
                    .prop_map(move |v| DMatrix::from_row_slice(r, c, &v))
            };
            (mat(n, n), mat(n, m), mat(p, n), mat(p, m), Just(ts))
        })
        .prop_map(|(a, b, c, d, ts)| {
            let g = StateSpace::new(a, b, c, d).unwrap();
            match ts {
                Some(ts) => g.with_domain(TimeDomain::discrete(ts).unwrap()).unwrap(),
                None => g,
            }
        })
}

/// Steps and spans a careless caller might give (a few steps at most where the run is
/// allowed, so each case is cheap).
fn step() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.05),
        Just(0.3),
        Just(1e13),
        Just(1e-300),
        Just(f64::NAN),
        Just(-1.0)
    ]
}

fn span() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(1.0),
        Just(1e12),
        Just(-1.0),
        Just(f64::INFINITY),
        Just(f64::NAN)
    ]
}

/// The documented errors of a run.
fn documented(e: &Error) -> bool {
    matches!(
        e,
        Error::InvalidParameter { .. }
            | Error::UnstableStep { .. }
            | Error::TooLarge { .. }
            | Error::Diverged { .. }
            | Error::NonFinite { .. }
            | Error::LengthMismatch { .. }
            | Error::IndexOutOfRange { .. }
            | Error::NotConverged { .. }
            | Error::Singular { .. }
    )
}

fn check<T>(
    r: Result<T, Error>,
    ok: impl FnOnce(T) -> Result<(), TestCaseError>,
) -> Result<(), TestCaseError> {
    match r {
        Ok(v) => ok(v),
        Err(e) => {
            prop_assert!(documented(&e), "{:?}", e);
            prop_assert!(!e.to_string().is_empty());
            Ok(())
        }
    }
}

fn finite_response(r: &Response) -> Result<(), TestCaseError> {
    prop_assert!(r.n_samples() >= 1);
    prop_assert!(r.times().iter().all(|t| t.is_finite()));
    prop_assert!(r.times().windows(2).all(|w| w[0] < w[1]));
    for i in 0..r.n_outputs() {
        prop_assert!(r.output(i).iter().all(|v| v.is_finite()), "output {}", i);
    }
    Ok(())
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(3_000))]

    /// Rk4, Zoh and Foh on any model, step, span, input and destination: a finite response on
    /// an increasing grid, or a documented error — never a panic or a hang.
    #[test]
    fn runs_never_panic_and_ok_is_finite(
        g in model(),
        h in step(),
        t_end in span(),
        method in 0usize..3,
        input in 0usize..3,
        every in prop_oneof![Just(0usize), Just(1), Just(3)],
    ) {
        let start = std::time::Instant::now();
        let x0 = vec![0.5; g.n_states()];
        let m = g.n_inputs();
        let u = dynsys::sim::FnInputs::new(m, move |t, u: &mut [f64]| {
            for (j, v) in u.iter_mut().enumerate() {
                *v = match input {
                    0 => 1.0,
                    1 => (t + j as f64).sin(),
                    _ => if t > 0.5 { f64::NAN } else { 0.0 },
                };
            }
        });
        macro_rules! exercise {
            ($sim:expr) => {{
                let sim = $sim;
                check(sim.run(&g, &u, &x0, t_end, Record::every(every)), |r| finite_response(&r))?;
                let mut seen = 0usize;
                let mut finite = true;
                check(
                    sim.run(&g, &u, &x0, t_end, Record::all().stream(|_, _, y: &[f64]| {
                        seen += 1;
                        finite &= y.iter().all(|v| v.is_finite());
                    })),
                    |()| { prop_assert!(seen >= 1 && finite); Ok(()) },
                )?;
                check(sim.step_response(&g, 0, t_end), |r| {
                    finite_response(&r)?;
                    // a step response remembers its model: step_info never panics
                    let _ = r.step_info();
                    Ok(())
                })?;
                check(sim.impulse_response(&g, m - 1, t_end), |r| finite_response(&r))?;
            }};
        }
        match method {
            0 => match Rk4::new(h) {
                Ok(s) => exercise!(s),
                Err(e) => prop_assert!(matches!(e, Error::InvalidParameter { .. }), "{:?}", e),
            },
            1 => match Zoh::new(h) {
                Ok(s) => exercise!(s),
                Err(e) => prop_assert!(matches!(e, Error::InvalidParameter { .. }), "{:?}", e),
            },
            _ => match Foh::new(h) {
                Ok(s) => exercise!(s),
                Err(e) => prop_assert!(matches!(e, Error::InvalidParameter { .. }), "{:?}", e),
            },
        }
        prop_assert!(start.elapsed() < std::time::Duration::from_secs(2), "{:?}", start.elapsed());
    }

    /// The exact holds have no stability limit: on a continuous stable model at any step,
    /// they run where RK4 refuses (the step-size check is RK4's only).
    #[test]
    fn holds_run_where_rk4_refuses(pole in 10.0f64..1e6, h in 1e-2f64..1.0) {
        let g = TransferFunction::new(&[pole], &[1.0, pole]).unwrap().to_state_space().unwrap();
        let rk4 = Rk4::new(h).unwrap().step_response(&g, 0, 4.0 * h);
        prop_assert!(matches!(rk4, Err(Error::UnstableStep { .. })), "{:?}", rk4);
        for r in [
            Zoh::new(h).unwrap().step_response(&g, 0, 4.0 * h).unwrap(),
            Foh::new(h).unwrap().step_response(&g, 0, 4.0 * h).unwrap(),
        ] {
            // y(t) = 1 − e^{−pole t} at the samples, to rounding of e^{A h}
            for (t, y) in r.times().iter().zip(r.output(0)) {
                let want = 1.0 - (-pole * t).exp();
                prop_assert!((y - want).abs() <= 1e-12, "t = {}: {} vs {}", t, y, want);
            }
        }
    }
}

#[cfg(feature = "serde")]
mod json {
    use super::*;
    use dynsys::sim::{Grid, StepInfo, StepInfoOptions};

    /// Whether a text is refused as the type it is read as.
    type Refused = fn(&str) -> bool;

    #[test]
    fn malformed_run_values_are_errors() {
        let cases: [(&str, Refused); 12] = [
            // Response: lengths that do not fit the counts
            (
                r#"{"t":[0.0,1.0],"x":[0.0],"y":[0.0,1.0],"n_states":1,"n_outputs":1,"n_samples":2}"#,
                |s| serde_json::from_str::<Response>(s).is_err(),
            ),
            (
                r#"{"t":[1.0,0.0],"x":[0.0,0.0],"y":[0.0,1.0],"n_states":1,"n_outputs":1,"n_samples":2}"#,
                |s| serde_json::from_str::<Response>(s).is_err(),
            ),
            (
                r#"{"t":[0.0],"x":[],"y":[],"n_states":18446744073709551615,"n_outputs":2,"n_samples":1}"#,
                |s| serde_json::from_str::<Response>(s).is_err(),
            ),
            (
                r#"{"t":[0.0,1.0],"x":[0.0,0.0],"y":[0.0,1e999],"n_states":1,"n_outputs":1,"n_samples":2}"#,
                |s| serde_json::from_str::<Response>(s).is_err(),
            ),
            // Grid: steps that do not fit the span
            (r#"{"t0":0.0,"t_end":1.0,"n_steps":0}"#, |s| {
                serde_json::from_str::<Grid>(s).is_err()
            }),
            (r#"{"t0":1.0,"t_end":0.0,"n_steps":2}"#, |s| {
                serde_json::from_str::<Grid>(s).is_err()
            }),
            (
                r#"{"t0":0.0,"t_end":1.0,"n_steps":18446744073709551615}"#,
                |s| serde_json::from_str::<Grid>(s).is_err(),
            ),
            // options out of range
            (
                r#"{"rise_limits":[0.9,0.1],"settling_threshold":0.02}"#,
                |s| serde_json::from_str::<StepInfoOptions>(s).is_err(),
            ),
            (
                r#"{"rise_limits":[0.1,0.9],"settling_threshold":-1.0}"#,
                |s| serde_json::from_str::<StepInfoOptions>(s).is_err(),
            ),
            (r#"{"rise_limits":[0.1]}"#, |s| {
                serde_json::from_str::<StepInfoOptions>(s).is_err()
            }),
            (r#"[]"#, |s| serde_json::from_str::<StepInfo>(s).is_err()),
            (r#"{"t":null}"#, |s| {
                serde_json::from_str::<Response>(s).is_err()
            }),
        ];
        for (text, refused) in cases {
            assert!(refused(text), "{text}");
        }
        // a valid response round-trips exactly, its model with it
        let g = TransferFunction::new(&[1.0], &[1.0, 1.0])
            .unwrap()
            .to_state_space()
            .unwrap();
        let r = Rk4::new(0.1).unwrap().step_response(&g, 0, 1.0).unwrap();
        let back: Response = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
        assert_eq!(back, r);
        // (NaN figures: compared as printed)
        assert_eq!(
            format!("{:?}", back.step_info().unwrap()),
            format!("{:?}", r.step_info().unwrap())
        );
    }

    proptest! {
        #![proptest_config(crate::common::proptest_config::with_cases(6_000))]

        /// A `Response` from hostile counts and data: valid (its accessors work) or an error.
        #[test]
        fn response_from_hostile_json(
            t in prop::collection::vec(prop_oneof![Just(0.0), Just(0.5), Just(1.0), Just(-1.0), Just(1e308)], 0..4),
            x in prop::collection::vec(-1.0f64..1.0, 0..6),
            y in prop::collection::vec(-1.0f64..1.0, 0..6),
            ns in prop_oneof![0u64..3, Just(u64::MAX), Just(1 << 40)],
            no in prop_oneof![0u64..3, Just(u64::MAX)],
            nsam in prop_oneof![0u64..4, Just(u64::MAX)],
        ) {
            let text = format!(
                r#"{{"t":{},"x":{},"y":{},"n_states":{ns},"n_outputs":{no},"n_samples":{nsam}}}"#,
                serde_json::to_string(&t).unwrap(),
                serde_json::to_string(&x).unwrap(),
                serde_json::to_string(&y).unwrap(),
            );
            if let Ok(r) = serde_json::from_str::<Response>(&text) {
                prop_assert!(r.n_states() + r.n_outputs() <= dynsys::limits::MAX_STORED_VALUES);
                prop_assert_eq!(r.times().len(), r.n_samples());
                for i in 0..r.n_outputs() {
                    prop_assert_eq!(r.output(i).len(), r.n_samples());
                }
                for i in 0..r.n_states() {
                    prop_assert_eq!(r.state(i).len(), r.n_samples());
                }
                let _ = r.step_info();
            }
        }
    }
}
