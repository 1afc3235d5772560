//! The time domain of a model, and bad input: mixing domains or sample times in series,
//! parallel, feedback and connect is an `Err` naming both; static gains join either domain;
//! the operators remember a mismatch; c2d/d2c refuse what they cannot do, naming the culprit.

use dynsys::connect::{Block, connect};
use dynsys::prelude::*;
use nalgebra::dmatrix;

fn lag() -> TransferFunction {
    TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap()
}

fn sampled(ts: f64) -> TransferFunction {
    lag().c2d(ts, C2d::Zoh).unwrap()
}

/// The error names both domains (and where).
fn names_both(e: &Error, first: Option<f64>, second: Option<f64>) {
    match e {
        Error::TimeDomainMismatch {
            first: a,
            second: b,
            ..
        } => assert_eq!((*a, *b), (first, second), "{e}"),
        other => panic!("expected a time-domain mismatch, got {other}"),
    }
    let text = e.to_string();
    for ts in [first, second] {
        match ts {
            None => assert!(text.contains("continuous-time"), "{text}"),
            Some(ts) => assert!(text.contains(&format!("Ts = {ts} s")), "{text}"),
        }
    }
}

#[test]
fn mixing_domains_is_an_error_naming_both() {
    let (c, d1, d2) = (lag(), sampled(0.1), sampled(0.2));
    // transfer functions
    names_both(&c.series(&d1).unwrap_err(), None, Some(0.1));
    names_both(&d1.parallel(&d2).unwrap_err(), Some(0.1), Some(0.2));
    names_both(&d2.feedback(&c).unwrap_err(), Some(0.2), None);
    assert!(d1.feedback(&sampled(0.1)).is_ok());
    // state space
    let (cs, ds1, ds2) = (
        c.to_state_space().unwrap(),
        d1.to_state_space().unwrap(),
        d2.to_state_space().unwrap(),
    );
    assert_eq!(ds1.sample_time(), Some(0.1));
    names_both(&cs.series(&ds1).unwrap_err(), None, Some(0.1));
    names_both(&ds1.parallel(&ds2).unwrap_err(), Some(0.1), Some(0.2));
    names_both(
        &ds2.feedback_with_sign(&cs, FeedbackSign::Positive)
            .unwrap_err(),
        Some(0.2),
        None,
    );
    let e = cs.series(&ds1).unwrap_err();
    assert!(e.to_string().starts_with("series"), "{e}");
    // sample times equal to rounding are the same: 3 × 0.1 and 0.3
    let a = lag().c2d(3.0 * 0.1, C2d::Zoh).unwrap();
    let b = lag().c2d(0.3, C2d::Tustin).unwrap();
    assert!(a.series(&b).is_ok());
    // connect names the two blocks
    let e = connect(
        &[
            Block::sum(&["r", "-y"], "e").unwrap(),
            Block::from_tf(&d1, "e", "u").unwrap(),
            Block::from_tf(&c, "u", "y").unwrap(),
        ],
        &["r"],
        &["y"],
    )
    .unwrap_err();
    names_both(&e, Some(0.1), None);
    let text = e.to_string();
    assert!(
        text.contains("block 1") && text.contains("block 2"),
        "{text}"
    );
    // a sampled loop connects, and keeps its sample time
    let cl = connect(
        &[
            Block::sum(&["r", "-y"], "e").unwrap(),
            Block::gain(2.0, "e", "u").unwrap(),
            Block::from_tf(&d1, "u", "y").unwrap(),
        ],
        &["r"],
        &["y"],
    )
    .unwrap();
    assert_eq!(cl.sample_time(), Some(0.1));
    let want = d1.series(&TransferFunction::gain(2.0)).unwrap();
    let want = want.feedback(&TransferFunction::gain(1.0)).unwrap();
    assert!(cl.transfer_function(0, 0).unwrap().approx_eq(&want, 1e-12));
}

#[test]
fn static_gains_join_either_domain() {
    let d = sampled(0.05);
    let k = TransferFunction::gain(3.0);
    let s = k.series(&d).unwrap();
    assert_eq!(s.sample_time(), Some(0.05));
    let p = d.parallel(&k).unwrap();
    assert_eq!(p.sample_time(), Some(0.05));
    // operators with numbers: 2 · G, 1 + G, G / 4
    let e = 2.0 * &d + 1.0;
    assert_eq!(e.sample_time(), Some(0.05));
    assert!(e.poles().is_ok());
    // a state-space gain in a discrete loop
    let ds = d.to_state_space().unwrap();
    let gain = StateSpace::from_gain(dmatrix![0.5]).unwrap();
    let cl = ds.feedback(&gain).unwrap();
    assert_eq!(cl.sample_time(), Some(0.05));
    // a discrete static gain and a continuous model: continuous
    let dg = StateSpace::from_gain(dmatrix![2.0])
        .unwrap()
        .with_domain(TimeDomain::discrete(0.1).unwrap())
        .unwrap();
    let cs = lag().to_state_space().unwrap();
    assert_eq!(dg.series(&cs).unwrap().sample_time(), None);
}

#[test]
fn operators_remember_a_mismatch() {
    let (c, d) = (lag(), sampled(0.1));
    for mixed in [&c * &d, &c + &d, &d - &c, &c / &d] {
        assert!(!mixed.is_finite());
        assert!(mixed.eval(Complex64::new(0.5, 0.0)).re.is_nan());
        assert!(mixed.dc_gain().is_nan());
        for e in [
            mixed.poles().unwrap_err(),
            mixed.zeros().unwrap_err(),
            mixed.to_state_space().unwrap_err(),
            mixed.series(&c).unwrap_err(),
        ] {
            assert!(matches!(e, Error::TimeDomainMismatch { .. }), "{e}");
        }
        // and the mismatch survives more arithmetic
        let more = 2.0 * &mixed * &c;
        assert!(matches!(
            more.poles(),
            Err(Error::TimeDomainMismatch { .. })
        ));
    }
}

#[test]
fn bad_sample_times_and_frequencies_are_errors() {
    let g = lag();
    let gs = g.to_state_space().unwrap();
    for ts in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        for e in [
            g.c2d(ts, C2d::Zoh).unwrap_err(),
            gs.c2d(ts, C2d::Tustin).unwrap_err(),
            g.c2d(ts, C2d::Matched).unwrap_err(),
            TransferFunction::new_discrete(&[1.0], &[1.0, 0.5], ts).unwrap_err(),
            StateSpace::new_discrete(
                dmatrix![0.5],
                dmatrix![1.0],
                dmatrix![1.0],
                dmatrix![0.0],
                ts,
            )
            .unwrap_err(),
            TimeDomain::discrete(ts).unwrap_err(),
            TransferFunction::z(ts).unwrap_err(),
            TransferFunction::delay_samples(2, ts).unwrap_err(),
        ] {
            assert!(
                matches!(&e, Error::InvalidParameter { name, .. } if name == "sample time Ts"),
                "Ts = {ts}: {e}"
            );
        }
    }
    // a domain built from the public variant is checked where it is used
    assert!(
        gs.clone()
            .with_domain(TimeDomain::Discrete { ts: -1.0 })
            .is_err()
    );
    // prewarp frequency at or past Nyquist (π / Ts = 31.4 rad/s at Ts = 0.1), or not positive
    for omega in [10.0 * std::f64::consts::PI, 40.0, 0.0, -1.0, f64::NAN] {
        let m = C2d::TustinPrewarp { omega };
        for e in [g.c2d(0.1, m).unwrap_err(), gs.c2d(0.1, m).unwrap_err()] {
            match &e {
                Error::InvalidParameter {
                    name,
                    value,
                    reason,
                } => {
                    assert_eq!(name, "prewarp frequency");
                    assert!(value.is_nan() || *value == omega);
                    assert!(reason.contains("Nyquist"), "{reason}");
                }
                other => panic!("omega = {omega}: {other}"),
            }
        }
        let d = sampled(0.1).to_state_space().unwrap();
        assert!(d.d2c(D2c::TustinPrewarp { omega }).is_err());
    }
    assert!(g.c2d(0.1, C2d::TustinPrewarp { omega: 31.0 }).is_ok());
    // the weight of the generalised bilinear transform
    for alpha in [-0.1, 1.5, f64::NAN] {
        assert!(g.c2d(0.1, C2d::Gbt { alpha }).is_err());
        assert!(gs.c2d(0.1, C2d::Gbt { alpha }).is_err());
    }
}

#[test]
fn what_c2d_and_d2c_cannot_do_is_an_error() {
    let ts = 0.1;
    // d2c by zero-order hold of a pole at z = 0 (a delay) or on the negative real axis
    for (pole, what) in [(0.0, "z = 0"), (-0.5, "negative real axis")] {
        let d = StateSpace::new_discrete(
            dmatrix![pole],
            dmatrix![1.0],
            dmatrix![1.0],
            dmatrix![0.0],
            ts,
        )
        .unwrap();
        let e = d.d2c(D2c::Zoh).unwrap_err();
        assert!(matches!(e, Error::Invalid { .. }), "{e}");
        let text = e.to_string();
        assert!(text.contains(what) && text.contains("pole"), "{text}");
        assert!(
            TransferFunction::new_discrete(&[1.0], &[1.0, -pole], ts)
                .unwrap()
                .d2c(D2c::Zoh)
                .is_err()
        );
    }
    // a delay z^-2 has two poles at z = 0
    let delay = StateSpace::delay_samples(2, 1, ts).unwrap();
    assert!(delay.d2c(D2c::Zoh).is_err());
    // Tustin's d2c of a pole at z = −1 (it maps to s = ∞)
    let d = StateSpace::new_discrete(
        dmatrix![-1.0],
        dmatrix![1.0],
        dmatrix![1.0],
        dmatrix![0.0],
        ts,
    )
    .unwrap();
    assert!(matches!(d.d2c(D2c::Tustin), Err(Error::Singular { .. })));
    // impulse invariance needs D = 0
    let biproper = TransferFunction::new(&[1.0, 3.0], &[1.0, 1.0]).unwrap();
    let e = biproper.c2d(ts, C2d::Impulse).unwrap_err();
    assert!(e.to_string().contains("D[(0, 0)] = 1"), "{e}");
    // the matched mapping of a MIMO model
    let mimo = StateSpace::new(
        dmatrix![-1.0, 0.0; 0.0, -2.0],
        dmatrix![1.0, 0.0; 0.0, 1.0],
        dmatrix![1.0, 1.0],
        dmatrix![0.0, 0.0],
    )
    .unwrap();
    let e = mimo.c2d(ts, C2d::Matched).unwrap_err();
    assert!(e.to_string().contains("1 outputs and 2 inputs"), "{e}");
    // backward Euler at the pole s = 1 / Ts: I − Ts A singular
    let unstable = TransferFunction::new(&[1.0], &[1.0, -10.0]).unwrap();
    assert!(matches!(
        unstable
            .to_state_space()
            .unwrap()
            .c2d(ts, C2d::BackwardEuler),
        Err(Error::Singular { .. })
    ));
    assert!(matches!(
        unstable.c2d(ts, C2d::BackwardEuler),
        Err(Error::Singular { .. })
    ));
    // c2d of a discrete model, d2c of a continuous one
    let d = sampled(ts);
    let e = d.c2d(ts, C2d::Zoh).unwrap_err();
    assert!(e.to_string().contains("already"), "{e}");
    assert!(d.c2d(ts, C2d::Matched).is_err());
    assert!(d.c2d(ts, C2d::Tustin).is_err());
    assert!(lag().d2c(D2c::Zoh).is_err());
    // an unstable model sampled so slowly that e^{A Ts} overflows
    let fast = TransferFunction::new(&[1.0], &[1.0, -1.0]).unwrap();
    let e = fast.c2d(1e3, C2d::Zoh).unwrap_err();
    assert!(e.to_string().contains("overflows"), "{e}");
    // a delay model has a continuous core: a discrete one with delays is refused
    let ds = sampled(ts).to_state_space().unwrap();
    assert!(DelayedSystem::new(ds.clone(), 0.2, 0.0).is_err());
    // without delays it is its core, and runs its recursion
    let nodelay = DelayedSystem::from(ds.clone());
    let a = Rk4::new(1e-3)
        .unwrap()
        .step_response(&nodelay, 0, 1.0)
        .unwrap();
    let b = Rk4::new(1e-3).unwrap().step_response(&ds, 0, 1.0).unwrap();
    assert_eq!(a, b);
}

#[cfg(feature = "serde")]
#[test]
fn the_domain_round_trips_through_serde_and_is_validated() {
    let d = sampled(0.25).to_state_space().unwrap();
    let text = serde_json::to_string(&d).unwrap();
    let back: StateSpace = serde_json::from_str(&text).unwrap();
    assert_eq!(back, d);
    let g = sampled(0.25);
    let back: TransferFunction = serde_json::from_str(&serde_json::to_string(&g).unwrap()).unwrap();
    assert_eq!(back, g);
    // data written before the domain existed is continuous
    let old = r#"{"num":{"coeffs":[1.0]},"den":{"coeffs":[1.0,1.0]}}"#;
    let g: TransferFunction = serde_json::from_str(old).unwrap();
    assert_eq!(g.sample_time(), None);
    // a bad sample time is refused
    assert!(text.contains(r#""ts":0.25"#), "{text}");
    let bad = text.replace(r#""ts":0.25"#, r#""ts":-0.25"#);
    assert!(serde_json::from_str::<StateSpace>(&bad).is_err());
    let dom: TimeDomain = serde_json::from_str(r#"{"Discrete":{"ts":0.5}}"#).unwrap();
    assert_eq!(dom, TimeDomain::Discrete { ts: 0.5 });
    assert!(serde_json::from_str::<TimeDomain>(r#"{"Discrete":{"ts":0.0}}"#).is_err());
}

/// The structure and design tools keep a discrete model discrete (minreal, state feedback),
/// and compute in discrete time what differs there (the Gramians of the Stein equations and the
/// reductions built on them), instead of reading a difference equation as a differential one.
#[test]
fn structure_and_design_keep_the_domain() {
    use dynsys::design::{dlqr, state_feedback};
    use dynsys::structure::{Gramian, Reduction, balred, gram, hsvd};
    let ts = 0.1;
    let d = TransferFunction::new(&[1.0], &[1.0, 3.0, 2.0])
        .unwrap()
        .c2d(ts, C2d::Zoh)
        .unwrap()
        .to_state_space()
        .unwrap();
    // a duplicated part cancels and the rest stays sampled
    let twice = d.parallel(&d).unwrap();
    let min = twice.minreal().unwrap();
    assert_eq!(
        (min.system.n_states(), min.system.sample_time()),
        (2, Some(ts))
    );
    let tf = d.transfer_function(0, 0).unwrap();
    let cancelled = (&tf
        * &TransferFunction::new_discrete(&[1.0, -0.5], &[1.0, -0.5], ts).unwrap())
        .minreal()
        .unwrap();
    assert_eq!(cancelled.system.sample_time(), Some(ts));
    // discrete LQR on the sampled model, closed in z: stable inside the unit circle
    let (q, r) = (DMatrix::identity(2, 2), DMatrix::identity(1, 1));
    let k = dlqr(d.a(), d.b(), &q, &r).unwrap().gain;
    let closed = state_feedback(&d, &k).unwrap();
    assert_eq!(closed.sample_time(), Some(ts));
    assert!(closed.is_stable().unwrap());
    // the discrete Gramians are the sums Σ Aᵏ B Bᵀ (Aᵀ)ᵏ and Σ (Aᵀ)ᵏ Cᵀ C Aᵏ (summed here
    // until the terms are below rounding: the poles are e^{-0.1}, e^{-0.2})
    let (mut wc, mut wo) = (DMatrix::zeros(2, 2), DMatrix::zeros(2, 2));
    let (mut ak, bbt, ctc) = (
        DMatrix::<f64>::identity(2, 2),
        d.b() * d.b().transpose(),
        d.c().transpose() * d.c(),
    );
    for _ in 0..2000 {
        wc += &ak * &bbt * ak.transpose();
        wo += ak.transpose() * &ctc * &ak;
        ak = d.a() * ak;
    }
    let wc_ours = gram(&d, Gramian::Controllability).unwrap();
    let wo_ours = gram(&d, Gramian::Observability).unwrap();
    assert!(
        (&wc_ours - &wc).norm() <= GRAMIAN_TOL * wc.norm(),
        "{wc_ours} vs {wc}"
    );
    assert!(
        (&wo_ours - &wo).norm() <= GRAMIAN_TOL * wo.norm(),
        "{wo_ours} vs {wo}"
    );
    // Hankel singular values are invariant under the bilinear map: those of the sampled model
    // equal those of its Tustin inverse (a continuous model, continuous Gramians)
    let hd = hsvd(&d).unwrap();
    let hc = hsvd(&d.d2c(D2c::Tustin).unwrap()).unwrap();
    for (a, b) in hd.iter().zip(&hc) {
        assert!((a - b).abs() <= GRAMIAN_TOL * hd[0], "{hd:?} vs {hc:?}");
    }
    // balanced reduction in z: the a-priori bound on the unit circle, the dc gain at z = 1 kept
    // by residualisation
    for method in [Reduction::Truncate, Reduction::MatchDc] {
        let red = balred(&d, 1, method).unwrap();
        assert_eq!(
            (red.system.n_states(), red.system.sample_time()),
            (1, Some(ts))
        );
        for k in 0..=200 {
            let z = Complex64::from_polar(1.0, std::f64::consts::PI * k as f64 / 200.0);
            let e = (red.system.eval(z)[(0, 0)] - d.eval(z)[(0, 0)]).norm();
            assert!(
                e <= red.error_bound * (1.0 + GRAMIAN_TOL),
                "{method:?}: {e} at {z}"
            );
        }
        if method == Reduction::MatchDc {
            let (g0, r0) = (
                d.dc_gain().unwrap()[(0, 0)],
                red.system.dc_gain().unwrap()[(0, 0)],
            );
            assert!((g0 - r0).abs() <= GRAMIAN_TOL * g0.abs(), "{r0} vs {g0}");
        }
    }
    // a discrete model outside the unit circle has no Gramian
    let unstable = StateSpace::new_discrete(
        dmatrix![1.5],
        dmatrix![1.0],
        dmatrix![1.0],
        dmatrix![0.0],
        ts,
    )
    .unwrap();
    assert!(matches!(
        gram(&unstable, Gramian::Controllability),
        Err(Error::Unstable { .. })
    ));
    assert!(balred(&unstable, 1, Reduction::Truncate).is_err());
}

/// Gramians, Hankel singular values and reductions of a well-conditioned 2-state model agree
/// with independent sums and the bilinear invariance to a few hundred roundings (the sums
/// themselves accumulate ~2000 terms).
const GRAMIAN_TOL: f64 = 1e-12;
