//! Bad input to `connect`: every error names the culprit.

use dynsys::prelude::*;
use nalgebra::dmatrix;

fn g() -> TransferFunction {
    TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap()
}

#[test]
fn unknown_block_input() {
    let e = connect(
        &[
            Block::sum(&["r", "-y"], "e").unwrap(),
            Block::from_tf(&g(), "err", "y").unwrap(), // typo: "err" for "e"
        ],
        &["r"],
        &["y"],
    )
    .unwrap_err();
    assert_eq!(e, Error::UnknownSignal { name: "err".into() });
    assert!(e.to_string().contains("`err`"));
}

#[test]
fn unknown_output() {
    let e = connect(&[Block::from_tf(&g(), "u", "y").unwrap()], &["u"], &["z"]).unwrap_err();
    assert_eq!(e, Error::UnknownSignal { name: "z".into() });
}

#[test]
fn unused_external_input() {
    let e = connect(
        &[Block::from_tf(&g(), "u", "y").unwrap()],
        &["u", "w"],
        &["y"],
    )
    .unwrap_err();
    assert!(
        matches!(&e, Error::UnknownSignal { name } if name.starts_with('w')),
        "{e}"
    );
}

#[test]
fn doubly_driven_signals() {
    // two blocks drive y
    let e = connect(
        &[
            Block::from_tf(&g(), "u", "y").unwrap(),
            Block::gain(2.0, "u", "y").unwrap(),
        ],
        &["u"],
        &["y"],
    )
    .unwrap_err();
    assert_eq!(e, Error::DuplicateSignal { name: "y".into() });
    // a block output that is also an external input
    let e = connect(
        &[Block::from_tf(&g(), "u", "y").unwrap()],
        &["u", "y"],
        &["y"],
    )
    .unwrap_err();
    assert_eq!(e, Error::DuplicateSignal { name: "y".into() });
    // an external input listed twice
    let e = connect(
        &[Block::from_tf(&g(), "u", "y").unwrap()],
        &["u", "u"],
        &["y"],
    )
    .unwrap_err();
    assert_eq!(e, Error::DuplicateInput { name: "u".into() });
    assert!(e.to_string().contains("listed more than once"), "{e}");
}

#[test]
fn singular_algebraic_loop() {
    // e = r + y, y = e: (1 − 1) y = r has no solution
    let e = connect(
        &[
            Block::sum(&["r", "+y"], "e").unwrap(),
            Block::gain(1.0, "e", "y").unwrap(),
        ],
        &["r"],
        &["y"],
    )
    .unwrap_err();
    match &e {
        Error::AlgebraicLoop { what } => {
            assert!(what.contains('e') && what.contains('y'), "{what}");
        }
        other => panic!("expected AlgebraicLoop, got {other}"),
    }
    // the same loop through a biproper block, D = 1: still singular
    let biproper = TransferFunction::new(&[1.0, 2.0], &[1.0, 3.0]).unwrap(); // D = 1
    let e = connect(
        &[
            Block::sum(&["r", "y"], "e").unwrap(),
            Block::from_tf(&biproper, "e", "y").unwrap(),
        ],
        &["r"],
        &["y"],
    )
    .unwrap_err();
    assert!(matches!(e, Error::AlgebraicLoop { .. }), "{e}");
    // but negative feedback of the same block is a solvable algebraic loop: y/r = G/(1+G)
    let ok = connect(
        &[
            Block::sum(&["r", "-y"], "e").unwrap(),
            Block::from_tf(&biproper, "e", "y").unwrap(),
        ],
        &["r"],
        &["y"],
    )
    .unwrap();
    let want = biproper.feedback(&TransferFunction::gain(1.0)).unwrap();
    assert!(ok.transfer_function(0, 0).unwrap().approx_eq(&want, 1e-12));
}

#[test]
fn dimension_mismatches() {
    let mimo = StateSpace::new(
        dmatrix![-1.0],
        dmatrix![1.0, 2.0],
        dmatrix![1.0],
        dmatrix![0.0, 0.0],
    )
    .unwrap();
    let e = Block::new(mimo.clone(), &["u"], &["y"]).unwrap_err();
    assert!(
        matches!(
            e,
            Error::LengthMismatch {
                expected: 2,
                found: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = Block::new(mimo, &["u1", "u2"], &["y", "z"]).unwrap_err();
    assert!(e.to_string().contains("output names"), "{e}");
}

#[test]
fn bad_names_and_blocks() {
    assert!(matches!(
        Block::sum(&[], "e").unwrap_err(),
        Error::Empty { .. }
    ));
    assert!(matches!(
        Block::sum(&["r", "-"], "e").unwrap_err(),
        Error::Invalid { .. }
    ));
    assert!(matches!(
        Block::gain(1.0, " ", "y").unwrap_err(),
        Error::Invalid { .. }
    ));
    assert!(matches!(
        Block::gain(f64::NAN, "u", "y").unwrap_err(),
        Error::NonFinite { .. }
    ));
    // the back emf Kb s θ is improper: no block of its own (use ω instead)
    let kbs = 0.05 * TransferFunction::s();
    assert!(matches!(
        Block::from_tf(&kbs, "theta", "eb").unwrap_err(),
        Error::Improper {
            num_degree: 1,
            den_degree: 0
        }
    ));
    let e = connect(&[Block::gain(1.0, "u", "y").unwrap()], &[""], &["y"]).unwrap_err();
    assert!(matches!(e, Error::Invalid { .. }), "{e}");
}
