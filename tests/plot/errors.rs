//! What is wrong with a plot's input is an error that names it, not a panic or an empty
//! picture.

use dynsys::plot::{BodePlot, NyquistPlot, Plot, PoleZeroMap, RootLocusPlot, Signal};
use dynsys::prelude::*;

fn response() -> Response {
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    Rk4::new(0.1).unwrap().step_response(&g, 0, 1.0).unwrap()
}

#[test]
fn line_plot_errors() {
    let e = Plot::new("p")
        .line("y", &[0.0, 1.0], &[1.0])
        .to_svg()
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::DimensionMismatch {
                expected: (2, 1),
                found: (1, 1),
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("`y`"), "{e}");
    let e = Plot::new("p")
        .response("r", &response(), Signal::Output(3))
        .to_svg()
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::IndexOutOfRange {
                index: 3,
                len: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = Plot::new("p")
        .response("r", &response(), Signal::State(1))
        .to_svg()
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::IndexOutOfRange {
                index: 1,
                len: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = Plot::new("nothing").to_svg().unwrap_err();
    assert!(
        matches!(e, Error::Empty { .. }) && e.to_string().contains("nothing"),
        "{e}"
    );
    let e = Plot::new("p")
        .line("y", &[0.0, 1.0], &[0.0, 1.0])
        .x_range(1.0, 1.0)
        .to_svg();
    assert!(matches!(e, Err(Error::Invalid { .. })));
    let e = Plot::new("p")
        .log_x()
        .line("y", &[1.0, 2.0], &[0.0, 1.0])
        .x_range(0.0, 1.0)
        .to_svg();
    assert!(matches!(e, Err(Error::Invalid { .. })));
    let e = Plot::new("p")
        .line("y", &[0.0, 1.0], &[0.0, 1.0])
        .difference(2, "d")
        .to_svg();
    assert!(matches!(
        e,
        Err(Error::IndexOutOfRange {
            index: 2,
            len: 1,
            ..
        })
    ));
    let e = Plot::new("p")
        .line("y", &[1.0, 0.0], &[0.0, 1.0])
        .difference(0, "d")
        .to_svg()
        .unwrap_err();
    assert!(e.to_string().contains("must increase"), "{e}");
    // the first error is the one reported
    let e = Plot::new("p")
        .line("a", &[0.0], &[])
        .line("b", &[0.0], &[0.0, 1.0])
        .to_svg()
        .unwrap_err();
    assert!(e.to_string().contains("`a`"), "{e}");
}

#[test]
fn writing_to_a_missing_folder_is_an_io_error() {
    let e = Plot::new("p")
        .line("y", &[0.0, 1.0], &[0.0, 1.0])
        .save_svg("/nonexistent-dynsys-folder/p.svg")
        .unwrap_err();
    assert!(
        matches!(&e, Error::Io { path, .. } if path.contains("nonexistent")),
        "{e}"
    );
}

#[test]
fn other_plots_errors() {
    assert!(matches!(
        BodePlot::new("b").to_svg(),
        Err(Error::Empty { .. })
    ));
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
    let e = BodePlot::new("b")
        .margins(dynsys::plot::MarginMarks {
            gain_margin: 2.0,
            phase_margin: 30.0,
            phase_crossover: 1.0,
            gain_crossover: 0.5,
        })
        .transfer_function("g", &g, &[1.0])
        .to_svg();
    assert!(matches!(e, Err(Error::Invalid { .. })));
    let e = NyquistPlot::new("n")
        .transfer_function("g", &g, &[1.0])
        .max_magnitude(-1.0)
        .to_svg();
    assert!(matches!(e, Err(Error::InvalidParameter { .. })));
    assert!(matches!(
        NyquistPlot::new("n").to_svg(),
        Err(Error::Empty { .. })
    ));
    assert!(matches!(
        PoleZeroMap::new("m").to_svg(),
        Err(Error::Empty { .. })
    ));
    let zero_den = TransferFunction::gain(1.0) / TransferFunction::gain(0.0);
    assert!(
        PoleZeroMap::new("m")
            .transfer_function("bad", &zero_den)
            .to_svg()
            .is_err()
    );
    let e = RootLocusPlot::new("r")
        .system("g", &g)
        .mark_gain(-1.0, "k")
        .to_svg()
        .unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { value, .. } if *value == -1.0),
        "{e}"
    );
    // a loop with a delay has infinitely many branches: freq::root_locus refuses it
    let delayed = DelayedSystem::from_transfer_function(&g, 0.1, 0.0).unwrap();
    let e = RootLocusPlot::new("r").system("d", &delayed).to_svg();
    assert!(matches!(e, Err(Error::Invalid { .. })));
    // a Bode plot of one channel only
    let two = StateSpace::new(
        DMatrix::from_element(1, 1, -1.0),
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::from_element(2, 1, 1.0),
        DMatrix::zeros(2, 1),
    )
    .unwrap();
    let e = BodePlot::new("b").system("two outputs", &two).to_svg();
    assert!(
        matches!(e, Err(Error::DimensionMismatch { found: (2, 1), .. })),
        "{e:?}"
    );
    let e = RootLocusPlot::new("r").mark_gain(1.0, "k").to_svg();
    assert!(matches!(e, Err(Error::Invalid { .. })));
    let e = RootLocusPlot::new("r")
        .branches("b", &[vec![Complex64::new(-1.0, 0.0)]], &[], &[])
        .mark_gain(1.0, "k")
        .to_svg();
    assert!(matches!(e, Err(Error::Invalid { .. })));
}
