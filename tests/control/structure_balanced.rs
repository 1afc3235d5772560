//! Hankel singular values, balanced realisations and balanced reduction against python-control
//! 0.10.2 + slycot (`hsvd`, `balred`; SLICOT ab09ad / ab09md / ab09nd; `tests/data/
//! structure.json`), with the a-priori error bound `‖G − G_r‖∞ ≤ 2 Σ σ_removed` checked on a
//! dense frequency grid.

use crate::common::json::{cplx, parse, ss, vec_f};
use dynsys::prelude::*;
use dynsys::structure::{Gramian, Reduction, balreal, balred, gram, hsvd};
use serde_json::Value;

/// Hankel singular values to 1e-10 relative, each (the target), against the exact
/// values (60-digit arithmetic in the generator) and against SLICOT's square-root values where
/// σ ≥ 1e-6 σ₁; below that SLICOT's are off by up to 1.2e-10 themselves (σ₈ = 3.3e-9 of case
/// 6), so they are compared relative to σ₁. python-control's own `hsvd` (square roots of the
/// eigenvalues of `Wo Wc`) is compared relative to σ₁ only: it loses the small values (case 6
/// gives NaN for σ₈).
const HSV_TOL: f64 = 1e-10;

/// Reduced models agree with python-control's as transfer functions to 1e-10 relative to the
/// largest gain: a balanced truncation is unique as a transfer function when σ_r > σ_{r+1}.
const FREQ_TOL: f64 = 1e-10;

fn data() -> Value {
    parse(include_str!("../data/structure.json"))
}

#[test]
fn hankel_singular_values_match_slicot() {
    let d = data();
    for (k, case) in d["hsvd"].as_array().unwrap().iter().enumerate() {
        let sys = ss(&case["sys"]);
        let hsv = hsvd(&sys).unwrap();
        let want = vec_f(&case["hsv_slicot"]);
        let exact = vec_f(&case["hsv_exact"]);
        assert_eq!(hsv.len(), want.len());
        let worst_exact = hsv
            .iter()
            .zip(&exact)
            .map(|(h, w)| (h - w).abs() / w)
            .fold(0.0f64, f64::max);
        let worst = hsv
            .iter()
            .zip(&want)
            .map(|(h, w)| (h - w).abs() / w.max(1e-6 * hsv[0]))
            .fold(0.0f64, f64::max);
        let pc: Vec<Option<f64>> = case["hsv_python_control"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64())
            .collect();
        let pc_worst = pc
            .iter()
            .zip(&hsv)
            .filter_map(|(p, h)| p.map(|p| (p - h).abs() / hsv[0]))
            .fold(0.0f64, f64::max);
        println!(
            "hsvd case {k} (n = {}): σ from {:.3e} to {:.3e}, worst rel. error vs exact \
             {worst_exact:.1e}, vs SLICOT {worst:.1e}, vs python-control (rel. to σ₁) \
             {pc_worst:.1e}{}",
            sys.n_states(),
            hsv[0],
            hsv[hsv.len() - 1],
            if pc.iter().any(|p| p.is_none()) {
                " (python-control: NaN)"
            } else {
                ""
            }
        );
        assert!(worst_exact <= HSV_TOL, "case {k}: {worst_exact:e}");
        assert!(worst <= HSV_TOL, "case {k}: {worst:e}");
        if pc.iter().all(|p| p.is_some()) {
            assert!(pc_worst <= HSV_TOL, "case {k}: {pc_worst:e}");
        }
        assert!(hsv.windows(2).all(|w| w[0] >= w[1]), "largest first");
    }
}

/// max over ω of |G(jω) − H(jω)| (largest entry) on a logarithmic grid of 400 points from
/// 1e-3 to 1e3 rad/s: a lower estimate of ‖G − H‖∞.
fn hinf_estimate(g: &StateSpace, h: &StateSpace) -> f64 {
    let w = logspace(-3.0, 3.0, 400).unwrap();
    let (gr, hr) = (g.freq_response(&w), h.freq_response(&w));
    gr.iter()
        .zip(&hr)
        .map(|(x, y)| (x - y).iter().fold(0.0f64, |m, z| m.max(z.norm())))
        .fold(0.0f64, f64::max)
}

#[test]
fn balred_matches_python_control_and_respects_the_bound() {
    let d = data();
    let w = vec_f(&d["w"]);
    for (k, case) in d["balred"].as_array().unwrap().iter().enumerate() {
        let sys = ss(&case["sys"]);
        let order = case["order"].as_u64().unwrap() as usize;
        let method = match case["method"].as_str().unwrap() {
            "truncate" => Reduction::Truncate,
            _ => Reduction::MatchDc,
        };
        let red = balred(&sys, order, method).unwrap();
        assert_eq!(
            red.system.n_states(),
            case["reduced_order"].as_u64().unwrap() as usize
        );
        assert_eq!(
            red.n_unstable,
            case["n_unstable"].as_u64().unwrap() as usize
        );
        let got = red.system.freq_response(&w);
        let (mut err, mut scale) = (0.0f64, 0.0f64);
        for (kk, g) in got.iter().enumerate() {
            for i in 0..g.nrows() {
                for j in 0..g.ncols() {
                    let r = cplx(&case["freq"][kk][i][j]);
                    scale = scale.max(r.norm());
                    err = err.max((g[(i, j)] - r).norm());
                }
            }
        }
        let rel = err / scale;
        let actual = hinf_estimate(&sys, &red.system);
        println!(
            "balred case {k} ({:?}, n = {} -> {}, {} unstable): vs python-control {rel:.1e}; \
             ‖G − G_r‖∞ ≥ {actual:.3e}, bound 2Σσ = {:.3e}",
            method,
            sys.n_states(),
            red.system.n_states(),
            red.n_unstable,
            red.error_bound
        );
        assert!(rel <= FREQ_TOL, "case {k}: {rel:e}");
        // the bound holds (with rounding slack) and is not vacuous
        assert!(actual <= red.error_bound * (1.0 + 1e-9) + 1e-14, "case {k}");
        if method == Reduction::MatchDc && red.n_unstable == 0 {
            let (g0, r0) = (sys.dc_gain().unwrap(), red.system.dc_gain().unwrap());
            assert!(
                (&g0 - r0).norm() <= 1e-10 * g0.norm(),
                "matchdc keeps the dc gain"
            );
        }
    }
}

#[test]
fn balanced_realisation_has_equal_diagonal_gramians() {
    let d = data();
    let case = &d["hsvd"][5];
    let sys = ss(&case["sys"]);
    let bal = balreal(&sys).unwrap();
    let wc = gram(&bal.system, Gramian::Controllability).unwrap();
    let wo = gram(&bal.system, Gramian::Observability).unwrap();
    let sigma = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&bal.hsv));
    assert!(
        (&wc - &sigma).norm() < 1e-12 * bal.hsv[0],
        "{}",
        (&wc - &sigma).norm()
    );
    assert!((&wo - &sigma).norm() < 1e-12 * bal.hsv[0]);
    assert!((&bal.transform * &bal.inverse - DMatrix::identity(6, 6)).norm() < 1e-12);
    // the same system
    let s = Complex64::new(0.2, 1.3);
    assert!((sys.eval(s) - bal.system.eval(s)).norm() < 1e-12 * sys.eval(s).norm());
}

#[test]
fn reduction_of_a_non_minimal_model_and_errors() {
    // a model with a cancelling pair: truncation removes it (σ = 0) at no cost
    let l = TransferFunction::new(&[10.0], &[1.0, 2.0, 0.0]).unwrap();
    let cl = (&l / (1.0 + &l)).to_state_space().unwrap();
    // L's integrator is a pole of this realisation: not stable, so split first…
    let e = balred(&cl, 2, Reduction::Truncate).unwrap_err();
    assert!(matches!(e, Error::Unstable { .. }), "{e}");
    // …or remove it with minreal and reduce what is left
    let min = cl.minreal().unwrap().system;
    let red = balred(&min, 5, Reduction::Truncate).unwrap();
    assert_eq!(red.system.n_states(), 2, "capped at the minimal order");
    assert!(red.error_bound < 1e-14);
    // balreal needs a minimal model
    let g = TransferFunction::new(&[1.0, 1.0], &[1.0, 3.0, 2.0])
        .unwrap()
        .to_state_space()
        .unwrap();
    assert!(matches!(balreal(&g), Err(Error::Invalid { .. })));
    // orders below the number of unstable poles
    let ball = dynsys::models::maglev::Maglev::default()
        .linearized_at(0.01)
        .unwrap();
    let e = balred(&ball, 0, Reduction::Truncate).unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { .. }), "{e}");
    assert!(matches!(hsvd(&ball), Err(Error::Unstable { .. })));
    // the maglev ball reduced to 2 states: the unstable pole stays
    let red = balred(&ball, 2, Reduction::Truncate).unwrap();
    assert_eq!(red.n_unstable, 1);
    let w = (9.80665f64 / 0.01).sqrt();
    assert!(
        red.system
            .poles()
            .unwrap()
            .iter()
            .any(|p| (p.re - w).abs() < 1e-9 * w)
    );
}
