//! Bad input to `dynsys::freq`: empty, non-finite, negative and unordered grids, MIMO models
//! given to SISO functions, improper loops, delays where only rational models work — each a
//! clear `Err` naming the culprit, never a panic.

use dynsys::Error;
use dynsys::freq::{
    Bode, bandwidth, bandwidth_with_drop, bode, frequency_grid, gain_for_pole, h2_norm, nyquist,
    peak_gain, root_locus, stability_margins,
};
use dynsys::prelude::*;

fn lag() -> TransferFunction {
    TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap()
}

#[test]
fn grids_are_checked() {
    let g = lag();
    assert!(matches!(bode(&g, &[]), Err(Error::Empty { .. })));
    let e = bode(&g, &[0.1, f64::NAN]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { index: 1, .. }), "{e:?}");
    let e = bode(&g, &[0.1, f64::INFINITY]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { index: 1, .. }), "{e:?}");
    let e = bode(&g, &[-1.0, 1.0]).unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { .. }), "{e:?}");
    assert!(e.to_string().contains("w[0] = -1"), "{e}");
    let e = bode(&g, &[1.0, 0.5]).unwrap_err();
    assert!(e.to_string().contains("increasing"), "{e}");
    assert!(g.bode(&[]).is_err());
    assert!(Bode::from_response(&[1.0, 2.0], &[Complex64::new(1.0, 0.0)]).is_err());
    assert!(Bode::from_response(&[-1.0], &[Complex64::new(1.0, 0.0)]).is_err());
    // ω = 0 is a frequency like any other (an integrator is infinite there, not an error)
    let b = TransferFunction::integrator().bode(&[0.0, 1.0]).unwrap();
    assert!(b.magnitude_db[0].is_infinite() && (b.phase_deg[1] + 90.0).abs() < 1e-12);
}

#[test]
fn siso_functions_name_the_size_of_a_mimo_model() {
    let m = StateSpace::from_gain(DMatrix::from_element(2, 2, 1.0)).unwrap();
    for e in [
        stability_margins(&m).unwrap_err(),
        nyquist(&m).unwrap_err(),
        bandwidth(&m).unwrap_err(),
        root_locus(&m).unwrap_err(),
    ] {
        match e {
            Error::DimensionMismatch { found, .. } => assert_eq!(found, (2, 2)),
            other => panic!("{other:?}"),
        }
    }
    // MIMO is fine where it means something
    assert!(peak_gain(&m).is_ok() && bode(&m, &[1.0]).is_ok() && frequency_grid(&m).is_ok());
}

#[test]
fn rational_only_functions_refuse_delays_clearly() {
    let d = DelayedSystem::from_transfer_function(&lag(), 0.1, 0.0).unwrap();
    assert!(matches!(root_locus(&d), Err(Error::Invalid { .. })));
    assert!(matches!(h2_norm(&d), Err(Error::Invalid { .. })));
    assert!(gain_for_pole(&d, Complex64::new(-1.0, 0.0)).is_err());
    // everything else takes the exact delay
    assert!(stability_margins(&d).is_ok() && nyquist(&d).is_ok() && bandwidth(&d).is_ok());
}

#[test]
fn improper_and_degenerate_loops() {
    let improper = TransferFunction::new(&[1.0, 0.0, 0.0], &[1.0, 1.0]).unwrap();
    assert!(matches!(root_locus(&improper), Err(Error::Improper { .. })));
    assert!(matches!(nyquist(&improper), Err(Error::Invalid { .. })));
    assert!(matches!(h2_norm(&improper), Err(Error::Improper { .. })));
    assert_eq!(peak_gain(&improper).unwrap().value, f64::INFINITY);
    let zero = TransferFunction::gain(0.0);
    assert!(matches!(root_locus(&zero), Err(Error::Invalid { .. })));
    // a curve through -1 (closed-loop poles at ±j) has no encirclement count
    let through = TransferFunction::new(&[1.0], &[1.0, 0.0, 0.0]).unwrap(); // 1 + 1/s^2 = 0 at ±j
    let e = nyquist(&through).unwrap_err();
    assert!(e.to_string().contains("passes through −1"), "{e}");
    assert_eq!(stability_margins(&through).unwrap().stable, Some(false));
}

#[test]
fn bandwidth_needs_a_finite_dc_gain_and_a_negative_drop() {
    assert!(matches!(
        bandwidth(&TransferFunction::integrator()),
        Err(Error::Invalid { .. })
    ));
    assert!(matches!(
        bandwidth(&TransferFunction::s()),
        Err(Error::Invalid { .. })
    ));
    for bad in [0.0, 3.0, f64::NAN, f64::NEG_INFINITY] {
        assert!(matches!(
            bandwidth_with_drop(&lag(), bad),
            Err(Error::InvalidParameter { .. })
        ));
    }
    // a gain that never drops has an infinite bandwidth
    assert_eq!(
        bandwidth(&TransferFunction::gain(2.0)).unwrap(),
        f64::INFINITY
    );
}

#[test]
fn non_finite_pole_locations_and_zeros_of_the_loop() {
    let l = TransferFunction::new(&[1.0, 2.0], &[1.0, 1.0, 0.0]).unwrap();
    assert!(matches!(
        gain_for_pole(&l, Complex64::new(f64::NAN, 0.0)),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        gain_for_pole(&l, Complex64::new(-2.0, 0.0)),
        Err(Error::Invalid { .. })
    ));
    assert!(matches!(
        dynsys::freq::closed_loop_poles(&l, &[1.0, -1.0]),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn hostile_models_give_errors_or_values_never_panics() {
    // a transfer function divided by zero has non-finite coefficients
    let nan = &lag() / &TransferFunction::gain(0.0);
    assert!(bode(&nan, &[1.0]).is_err() && stability_margins(&nan).is_err());
    assert!(nyquist(&nan).is_err() && peak_gain(&nan).is_err() && frequency_grid(&nan).is_err());
    // models without inputs or outputs: empty channels, zero gain
    let no_inputs = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::zeros(1, 0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 0),
    )
    .unwrap();
    let b = bode(&no_inputs, &[0.5, 1.0]).unwrap();
    assert_eq!((b.n_outputs(), b.n_inputs(), b.w().len()), (1, 0, 2));
    assert!(b.responses().iter().all(|m| m.is_empty()));
    assert_eq!(peak_gain(&no_inputs).unwrap().value, 0.0);
    assert!(stability_margins(&no_inputs).is_err());
    // extreme but finite coefficients
    let wide = TransferFunction::new(&[1e150], &[1.0, 1e-150]).unwrap();
    let _ = stability_margins(&wide);
    let _ = nyquist(&wide);
    let _ = bode(&wide, &[1e-300, 1e300]);
    let _ = peak_gain(&wide);
    // a delay so long that following its phase, scanning or tracing it would take millions of
    // evaluations: a clear error, at once
    let long = DelayedSystem::from_transfer_function(&lag(), 1e6, 0.0).unwrap();
    for e in [
        bode(&long, &[1.0, 10.0]).unwrap_err(),
        stability_margins(&long).unwrap_err(),
        nyquist(&long).unwrap_err(),
        peak_gain(&long).unwrap_err(),
    ] {
        assert!(matches!(e, Error::TooComplex { .. }), "{e:?}");
    }
}
