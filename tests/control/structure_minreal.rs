//! Minimal realisations and invariant zeros against python-control 0.10.2 + slycot
//! (`StateSpace.minreal()` = SLICOT tb01pd, `TransferFunction.minreal()`, `zeros()` = ab08nd;
//! `tests/data/structure.json`), and the cancellations the issue found in connected models.

use crate::common::json::{cplx, matrix, parse, ss, vec_f};
use dynsys::prelude::*;
use dynsys::structure::Zpk;
use nalgebra::dmatrix;
use serde_json::Value;

/// Frequency responses of the minimal realisations agree with python-control's to 1e-10
/// relative to the largest gain (the issue's target): the reduction is a similarity plus a
/// truncation of parts that contribute nothing, so only rounding separates them.
const FREQ_TOL: f64 = 1e-10;

/// Invariant zeros to 1e-9 relative to `max(1, |z|)`: eigenvalues of a reduced pencil, each
/// off by its condition number times ε; the random models here keep that below 1e-11.
const ZERO_TOL: f64 = 1e-9;

fn data() -> Value {
    parse(include_str!("../data/structure.json"))
}

/// max over frequencies and entries of |G(jω) − G_ref(jω)| / max |G_ref|.
fn freq_error(sys: &StateSpace, w: &[f64], want: &Value) -> f64 {
    let got = sys.freq_response(w);
    let mut scale = 0.0f64;
    let mut err = 0.0f64;
    for (k, g) in got.iter().enumerate() {
        for i in 0..g.nrows() {
            for j in 0..g.ncols() {
                let r = cplx(&want[k][i][j]);
                scale = scale.max(r.norm());
                err = err.max((g[(i, j)] - r).norm());
            }
        }
    }
    err / scale
}

/// Greedy matching: the largest distance from a computed value to its nearest unused
/// reference value, relative to `max(1, |ref|)`; `None` if the counts differ.
fn match_error(got: &[Complex64], want: &[Complex64]) -> Option<f64> {
    if got.len() != want.len() {
        return None;
    }
    let mut used = vec![false; want.len()];
    let mut worst = 0.0f64;
    for z in got {
        let (i, d) = want
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, w)| (i, (z - w).norm() / w.norm().max(1.0)))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        used[i] = true;
        worst = worst.max(d);
    }
    Some(worst)
}

#[test]
fn state_space_minreal_matches_slycot() {
    let d = data();
    let w = vec_f(&d["w"]);
    for case in d["minreal_ss"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let sys = ss(&case["sys"]);
        let min = sys.minreal().unwrap();
        let order = case["order"].as_u64().unwrap() as usize;
        let err = freq_error(&min.system, &w, &case["freq"]);
        let err_orig = freq_error(&sys, &w, &case["freq"]);
        println!(
            "{name}: {} -> {} states (slycot {order}), removed uncontrollable {:?}, \
             unobservable {:?}; freq. error {err:.1e} (the unreduced model: {err_orig:.1e})",
            sys.n_states(),
            min.system.n_states(),
            min.uncontrollable
                .iter()
                .map(|z| format!("{:.4}", z))
                .collect::<Vec<_>>(),
            min.unobservable
                .iter()
                .map(|z| format!("{:.4}", z))
                .collect::<Vec<_>>(),
        );
        assert_eq!(min.system.n_states(), order, "{name}");
        assert_eq!(min.n_removed(), sys.n_states() - order, "{name}");
        assert!(err <= FREQ_TOL, "{name}: {err:e}");
        assert!(min.system.is_controllable().unwrap() && min.system.is_observable().unwrap());
        // minimal already: nothing more to remove
        assert_eq!(min.system.minreal().unwrap().n_removed(), 0, "{name}");
    }
}

#[test]
fn hidden_parts_are_reported_by_kind() {
    let d = data();
    // "hidden 4+2+1": 2 uncontrollable, 1 unobservable state
    let case = d["minreal_ss"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "hidden 4+2+1")
        .unwrap();
    let min = ss(&case["sys"]).minreal().unwrap();
    assert_eq!((min.uncontrollable.len(), min.unobservable.len()), (2, 1));
    assert!(
        min.uncontrollable
            .iter()
            .chain(&min.unobservable)
            .all(|p| p.re < 0.0)
    );
}

/// python-control's `TransferFunction.minreal()` rebuilds the result from the remaining roots;
/// where a double zero meets a simple pole its remaining zero is good to `√ε` only, so the
/// frequency responses are compared with the exact reduced transfer function (known factors),
/// and python-control's result gives the order (and its distance from the exact one is printed).
#[test]
fn transfer_function_minreal_matches_python_control() {
    let d = data();
    let w = vec_f(&d["w"]);
    for (k, case) in d["minreal_tf"].as_array().unwrap().iter().enumerate() {
        let g = TransferFunction::new(&vec_f(&case["num"]), &vec_f(&case["den"])).unwrap();
        let r = g.minreal().unwrap();
        let want =
            TransferFunction::new(&vec_f(&case["reduced_num"]), &vec_f(&case["reduced_den"]))
                .unwrap();
        let exact =
            TransferFunction::new(&vec_f(&case["exact_num"]), &vec_f(&case["exact_den"])).unwrap();
        assert_eq!(r.system.den().degree(), want.den().degree(), "case {k}");
        assert_eq!(
            r.cancelled.len(),
            g.den().degree() - want.den().degree(),
            "case {k}"
        );
        let err = freq_error(&r.system.to_state_space().unwrap(), &w, &case["freq_exact"]);
        let theirs = freq_error(&want.to_state_space().unwrap(), &w, &case["freq_exact"]);
        println!(
            "tf case {k}: degree {} -> {}, cancelled {:?}, freq. error {err:.1e} \
             (python-control's result: {theirs:.1e})",
            g.den().degree(),
            r.system.den().degree(),
            r.cancelled
        );
        assert!(err <= FREQ_TOL, "case {k}: {err:e}");
        assert!(
            r.system.approx_eq(&exact, 1e-13),
            "case {k}: {:?} vs {exact:?}",
            r.system
        );
    }
}

#[test]
fn the_issue_s_closed_loop_loses_its_spurious_pole() {
    // `&l / (1.0 + &l)` came out with degree 6 and a pole at s = 0 for a stable loop
    let l = TransferFunction::new(&[5.0, 10.0], &[1.0, 3.0, 2.0, 0.0]).unwrap(); // 5(s+2)/(s(s+1)(s+2))
    let cl = &l / (1.0 + &l);
    assert_eq!(cl.den().degree(), 6);
    assert!(
        cl.poles().unwrap().iter().any(|p| p.norm() < 1e-9),
        "the spurious pole at 0"
    );
    let r = cl.minreal().unwrap();
    // 5 / (s² + s + 5) after all cancellations (s + 2 cancels too)
    let want = TransferFunction::new(&[5.0], &[1.0, 1.0, 5.0]).unwrap();
    assert!(r.system.approx_eq(&want, 1e-9), "{:?}", r.system);
    assert_eq!(r.cancelled.len(), 4);
    assert!(r.system.to_state_space().unwrap().is_stable().unwrap());
    // the same through state space: the realisation of degree 6 reduces to 2 states
    let m = cl.to_state_space().unwrap().minreal().unwrap();
    assert_eq!(m.system.n_states(), 2);
    let s = Complex64::new(0.3, 2.0);
    assert!((m.system.eval(s)[(0, 0)] - want.eval(s)).norm() < 1e-12);
}

#[test]
fn invariant_zeros_match_slycot() {
    let d = data();
    let mut worst = 0.0f64;
    for (k, case) in d["zeros"].as_array().unwrap().iter().enumerate() {
        let sys = ss(&case["sys"]);
        let want: Vec<Complex64> = case["zeros"].as_array().unwrap().iter().map(cplx).collect();
        let got = sys.zeros().unwrap();
        let err = match_error(&got, &want)
            .unwrap_or_else(|| panic!("case {k}: {} zeros, slycot {}", got.len(), want.len()));
        println!(
            "zeros case {k} ({}x{}, n = {}): {} zeros, error {err:.1e}",
            sys.n_outputs(),
            sys.n_inputs(),
            sys.n_states(),
            got.len()
        );
        assert!(err <= ZERO_TOL, "case {k}: {err:e}");
        worst = worst.max(err);
        // an independent check for square models: the system pencil loses rank at each zero
        if sys.n_inputs() == sys.n_outputs() {
            for z in &got {
                let n = sys.n_states();
                let m = sys.n_inputs();
                let pencil = DMatrix::<Complex64>::from_fn(n + m, n + m, |i, j| {
                    // [[A − zI, B], [C, D]]
                    let v = match (i < n, j < n) {
                        (true, true) => sys.a()[(i, j)],
                        (true, false) => sys.b()[(i, j - n)],
                        (false, true) => sys.c()[(i - n, j)],
                        (false, false) => sys.d()[(i - n, j - n)],
                    };
                    let v = Complex64::new(v, 0.0);
                    if i == j && i < n { v - z } else { v }
                });
                let s = pencil.singular_values();
                let smin = s.iter().fold(f64::INFINITY, |a, &b| a.min(b));
                assert!(
                    smin <= 1e-9 * s.max(),
                    "case {k}: pencil at {z} has σ_min {smin:e}"
                );
            }
        }
    }
    println!("worst zero error {worst:.1e}");
}

#[test]
fn zeros_of_siso_models_are_their_numerator_roots() {
    // the dc motor's speed has no zero, its current one (at −Bm/Jm); the fin servo none
    let model = dynsys::models::dc_motor::DcMotor::default();
    let motor = model.state_space();
    let current = motor
        .select_outputs(&[0])
        .unwrap()
        .select_inputs(&[0])
        .unwrap();
    let z = current.zeros().unwrap();
    let p = model.params();
    assert_eq!(z.len(), 2, "{z:?}"); // −Bm/Jm and the angle's integrator (unobservable from ia)
    assert!(
        z.iter()
            .any(|z| (z.re + p.bm / p.jm).abs() < 1e-9 * (p.bm / p.jm))
    );
    assert!(z.iter().any(|z| z.norm() < 1e-9));
    let tz = current.transmission_zeros().unwrap();
    assert_eq!(tz.len(), 1);
    // a static gain has no zeros
    assert!(
        StateSpace::from_gain(dmatrix![2.0])
            .unwrap()
            .zeros()
            .unwrap()
            .is_empty()
    );
}

#[test]
fn zpk_round_trips() {
    let c = |re, im| Complex64::new(re, im);
    let g = Zpk::new(
        &[c(-1.0, 0.0), c(-0.5, 4.0), c(-0.5, -4.0)],
        &[
            c(0.0, 0.0),
            c(-2.0, 1.0),
            c(-2.0, -1.0),
            c(-10.0, 0.0),
            c(-30.0, 0.0),
        ],
        12.0,
    )
    .unwrap();
    let tf = g.to_tf().unwrap();
    let ss = g.to_state_space().unwrap();
    assert_eq!(ss.n_states(), 5);
    for w in [0.1, 1.0, 4.0, 30.0] {
        let s = c(0.0, w);
        let want = g.eval(s);
        assert!((tf.eval(s) - want).norm() <= 1e-13 * want.norm());
        assert!((ss.eval(s)[(0, 0)] - want).norm() <= 1e-13 * want.norm());
    }
    // back from the transfer function and from state space: the same factors
    for back in [tf.to_zpk().unwrap(), ss.to_zpk(0, 0).unwrap()] {
        assert!((back.gain() - 12.0).abs() < 1e-10);
        assert!(match_error(back.zeros(), g.zeros()).unwrap() < 1e-10);
        assert!(match_error(back.poles(), g.poles()).unwrap() < 1e-10);
    }
    assert_eq!(g.dc_gain(), f64::INFINITY);
    let h = Zpk::new(&[c(-3.0, 0.0)], &[c(-1.0, 0.0), c(-2.0, 0.0)], 2.0).unwrap();
    assert!((h.dc_gain() - 3.0).abs() < 1e-15);
    assert!((h.dc_gain() - h.to_tf().unwrap().dc_gain()).abs() < 1e-15);
    // bad input
    assert!(matches!(
        Zpk::new(&[c(1.0, 1.0)], &[], 1.0),
        Err(Error::Invalid { .. })
    ));
    assert!(matches!(
        Zpk::new(&[], &[c(f64::NAN, 0.0)], 1.0),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        Zpk::new(&[c(1.0, 0.0)], &[], 1.0).unwrap().to_state_space(),
        Err(Error::Improper { .. })
    ));
    let zero = TransferFunction::new(&[0.0], &[1.0, 1.0])
        .unwrap()
        .to_zpk()
        .unwrap();
    assert_eq!(zero.gain(), 0.0);
    assert_eq!(
        zero.to_state_space().unwrap().eval(c(0.0, 1.0))[(0, 0)],
        c(0.0, 0.0)
    );
}

#[test]
fn minreal_bad_input() {
    let g = TransferFunction::new(&[1.0], &[1.0, 1.0]).unwrap();
    assert!(g.minreal_with(-1.0).is_err());
    assert!(
        StateSpace::from_gain(dmatrix![1.0])
            .unwrap()
            .minreal_with(f64::NAN)
            .is_err()
    );
    let zero = TransferFunction::new(&[0.0], &[1.0, 1.0])
        .unwrap()
        .minreal()
        .unwrap();
    assert!(zero.system.num().is_zero());
    let _ = matrix;
}

/// The fin servo's closed loop of Fig. 4-79 (K = 1, the chapter's values) read as a
/// signal-flow graph: Mason's gain formula, reduced by `minreal`, has the order of the minimal
/// realisation of the same diagram built by `connect`, and the same frequency response (the
/// crate's Mason gain is already minimal here; `minreal` must then leave it alone).
#[test]
fn mason_gain_of_the_fin_servo_reduces_to_the_minimal_order() {
    use dynsys::models::fin_servo::{FinServo, FinServoParams};
    let fin = FinServo::default();
    let FinServoParams {
        ks,
        k1,
        k2,
        kt,
        ra,
        la,
        ki,
        kb,
        n,
        ..
    } = *fin.params();
    let (jt, bt) = (fin.params().jt(), fin.params().bt());
    let s = TransferFunction::s();
    let k = 1.0;
    let blocks = vec![
        Block::gain(ks, "θe", "e1").unwrap(),
        Block::sum(&["e1", "-et"], "e2").unwrap(),
        Block::gain(k, "e2", "e3").unwrap(),
        Block::sum(&["e3", "-ec"], "e4").unwrap(),
        Block::gain(k1, "e4", "ea").unwrap(),
        Block::sum(&["ea", "-eb"], "v").unwrap(),
        Block::from_tf(&(1.0 / (la * &s + ra)), "v", "ia").unwrap(),
        Block::gain(ki, "ia", "tm").unwrap(),
        Block::from_tf(&(1.0 / (jt * &s + bt)), "tm", "ωm").unwrap(),
        Block::from_tf(&TransferFunction::integrator(), "ωm", "θm").unwrap(),
        Block::gain(n, "θm", "θy").unwrap(),
        Block::gain(kt, "ωm", "et").unwrap(),
        Block::gain(k2, "ia", "ec").unwrap(),
        Block::gain(kb, "ωm", "eb").unwrap(),
        Block::sum(&["θr", "-θy"], "θe").unwrap(),
    ];
    let graph = BlockDiagram::from_blocks(blocks.clone())
        .to_signal_flow_graph()
        .unwrap();
    let mason = graph.mason("θr", "θy").unwrap().gain().clone();
    let minimal = connect(&blocks, &["θr"], &["θy"])
        .unwrap()
        .minreal()
        .unwrap()
        .system;
    let reduced = mason.minreal().unwrap();
    println!(
        "Mason: degree {} -> {} after minreal ({} pairs cancelled); connect + minreal: {} states",
        mason.den().degree(),
        reduced.system.den().degree(),
        reduced.cancelled.len(),
        minimal.n_states()
    );
    assert!(mason.den().degree() >= minimal.n_states());
    assert_eq!(reduced.system.den().degree(), minimal.n_states());
    for w in [1.0, 30.0, 300.0, 3e3, 3e4] {
        let z = Complex64::new(0.0, w);
        let (a, b) = (reduced.system.eval(z), minimal.eval(z)[(0, 0)]);
        assert!((a - b).norm() <= 1e-9 * b.norm(), "ω = {w}: {a} vs {b}");
    }
}
