//! The LTI core against reference data from trusted tools.
//!
//! `tests/data/lti_reference.json` is made by `tests/data/gen_lti.py` (python-control 0.10.2,
//! scipy 1.17, numpy; seeded). The ss → tf coefficients there are computed exactly in rational
//! arithmetic and rounded once, so they are correct to half an ulp; everything else is what
//! python-control / numpy return. Each test states its tolerance and how "relative" is measured;
//! run with `--nocapture` to see the worst errors found.

use dynsys::prelude::*;
use serde_json::Value;

fn data() -> Value {
    let text = include_str!("../data/lti_reference.json");
    serde_json::from_str(text).expect("reference JSON parses")
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

fn vec_f(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(f).collect()
}

fn cplx(v: &Value) -> Complex64 {
    let a = v.as_array().expect("[re, im]");
    Complex64::new(f(&a[0]), f(&a[1]))
}

fn vec_c(v: &Value) -> Vec<Complex64> {
    v.as_array().expect("array").iter().map(cplx).collect()
}

fn matrix(v: &Value, rows: usize, cols: usize) -> DMatrix<f64> {
    let r = v.as_array().expect("rows");
    let mut m = DMatrix::zeros(rows, cols);
    for (i, row) in r.iter().enumerate().take(rows) {
        for (j, x) in row.as_array().expect("row").iter().enumerate() {
            m[(i, j)] = f(x);
        }
    }
    m
}

/// A state-space model from `{"A", "B", "C", "D"}`; sizes from B (n×m) and C (p×n).
fn ss(v: &Value) -> StateSpace {
    let n = v["A"].as_array().unwrap().len();
    let p = v["C"].as_array().unwrap().len();
    let m = v["D"].as_array().unwrap()[0].as_array().unwrap().len();
    StateSpace::new(
        matrix(&v["A"], n, n),
        matrix(&v["B"], n, m),
        matrix(&v["C"], p, n),
        matrix(&v["D"], p, m),
    )
    .expect("reference model is valid")
}

fn tf(v: &Value) -> TransferFunction {
    TransferFunction::new(&vec_f(&v["num"]), &vec_f(&v["den"])).expect("valid tf")
}

/// Normwise relative error ‖a − b‖₂ / ‖b‖₂ of coefficient vectors (infinite for different
/// lengths, i.e. different degrees).
fn normwise(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let n: f64 = b.iter().map(|y| y * y).sum();
    (d / n).sqrt()
}

/// Largest per-coefficient relative error |a_k − b_k| / |b_k| over the coefficients with
/// |b_k| ≥ `floor` · max|b| (smaller ones are the result of cancellation and carry no
/// relative accuracy of their own).
fn per_coeff(a: &[f64], b: &[f64], floor: f64) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    let big = b.iter().fold(0.0f64, |m, y| m.max(y.abs()));
    a.iter()
        .zip(b)
        .filter(|(_, y)| y.abs() >= floor * big)
        .map(|(x, y)| (x - y).abs() / y.abs())
        .fold(0.0, f64::max)
}

/// Matches every reference root to the closest unused computed root; returns the largest
/// |r − r_ref| / max(1, |r_ref|) (absolute for roots of magnitude below one).
fn root_error(got: &[Complex64], want: &[Complex64]) -> f64 {
    assert_eq!(
        got.len(),
        want.len(),
        "root count: got {got:?}, want {want:?}"
    );
    let mut used = vec![false; got.len()];
    let mut worst = 0.0f64;
    for w in want {
        let (k, d) = got
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, g)| (k, (g - w).norm()))
            .fold(
                (usize::MAX, f64::INFINITY),
                |a, b| if b.1 < a.1 { b } else { a },
            );
        used[k] = true;
        worst = worst.max(d / w.norm().max(1.0));
    }
    worst
}

/// |g − g_ref| / max(|g_ref|, scale): relative to the entry, or to `scale` (the largest
/// entry of the matrix at that frequency) where the entry itself is small.
fn freq_error(g: Complex64, want: Complex64, scale: f64) -> f64 {
    (g - want).norm() / want.norm().max(scale)
}

fn freq_matrix(v: &Value) -> Vec<Vec<Complex64>> {
    v.as_array().unwrap().iter().map(vec_c).collect()
}

/// Worst relative error of a MIMO frequency response against `[k][i][j]` reference data.
fn mimo_freq_error(sys: &StateSpace, w: &[f64], want: &Value) -> f64 {
    let mut worst = 0.0f64;
    for (k, wk) in w.iter().enumerate() {
        let g = sys.eval(Complex64::new(0.0, *wk));
        let r = freq_matrix(&want[k]);
        let scale = r.iter().flatten().fold(0.0f64, |m, z| m.max(z.norm()));
        assert_eq!((g.nrows(), g.ncols()), (r.len(), r[0].len()));
        for (i, row) in r.iter().enumerate() {
            for (j, z) in row.iter().enumerate() {
                worst = worst.max(freq_error(g[(i, j)], *z, scale));
            }
        }
    }
    worst
}

/// `StateSpace::transfer_function` on random stable systems up to order 10 (SISO and MIMO,
/// A scaled by 0.1 … 10, D zero or random) against the exact coefficients.
///
///
/// Relative error after normalising the denominator monic (the reference is monic):
/// * normwise ‖a − b‖₂ / ‖b‖₂ over each polynomial's coefficients: must be ≤ 1e-9 (the
///   requirement of SPEC §1);
/// * per coefficient for the denominator (a stable polynomial has only positive coefficients,
///   no cancellation, so every coefficient has a relative accuracy of its own): ≤ 1e-9;
/// * per coefficient for the numerator over the coefficients at least 1e-3 of the largest one
///   (smaller ones come out of cancellation): ≤ 1e-9.
///
/// Also structured cases: banded A with b = e1, c = e_n (relative degree 3 … 5, exactly zero
/// Markov parameters) and non-minimal models (uncontrollable or unobservable blocks, so poles
/// cancel against zeros).
///
/// The degree must match exactly (no spurious leading terms, no lost ones — python-control's
/// ss2tf gets this wrong on the banded cases, returning noise leading coefficients). Measured
/// worst over the 71 transfer functions: normwise 4e-14 (numerator) and 6e-14 (denominator),
/// per coefficient 4e-13 and 6e-14; python-control's own ss2tf is at 1.8e-13 normwise on the
/// random cases.
#[test]
fn ss_to_tf_coefficients_match_exact_reference() {
    let d = data();
    let (mut w_num, mut w_den, mut w_num_pc, mut w_den_pc) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut count = 0;
    for case in d["ss2tf"].as_array().unwrap() {
        let sys = ss(case);
        let name = case["name"].as_str().unwrap();
        for (i, row) in case["tf_exact"].as_array().unwrap().iter().enumerate() {
            for (j, want) in row.as_array().unwrap().iter().enumerate() {
                let g = sys.transfer_function(i, j).unwrap().normalized();
                let (num, den) = (vec_f(&want["num"]), vec_f(&want["den"]));
                let e = [
                    normwise(g.num().coeffs(), &num),
                    normwise(g.den().coeffs(), &den),
                    per_coeff(g.num().coeffs(), &num, 1e-3),
                    per_coeff(g.den().coeffs(), &den, 0.0),
                ];
                assert!(
                    e.iter().all(|&x| x <= 1e-9),
                    "{name} ({i},{j}): errors {e:?}\n got {g:?}\n want {num:?} / {den:?}"
                );
                w_num = w_num.max(e[0]);
                w_den = w_den.max(e[1]);
                w_num_pc = w_num_pc.max(e[2]);
                w_den_pc = w_den_pc.max(e[3]);
                count += 1;
            }
        }
    }
    assert!(count >= 40);
    eprintln!(
        "ss->tf over {count} transfer functions: worst normwise num {w_num:.2e}, den {w_den:.2e}; \
         per coefficient num {w_num_pc:.2e}, den {w_den_pc:.2e}"
    );
}

/// The same cases: poles (numpy's eig, tolerance 1e-9 relative to max(1, |p|) — the random
/// matrices have well-conditioned eigenvalues, measured worst 2e-14), dc gains (python-control,
/// 1e-9 relative to the largest entry) and frequency responses of the model and of its
/// transfer functions (python-control, 1e-9 relative as [`freq_error`]).
#[test]
fn ss_poles_dc_gain_and_freq_response_match_python_control() {
    let d = data();
    let (mut wp, mut wdc, mut wf_ss, mut wf_tf) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for case in d["ss2tf"].as_array().unwrap() {
        let sys = ss(case);
        let name = case["name"].as_str().unwrap();
        let e = root_error(&sys.poles().unwrap(), &vec_c(&case["poles"]));
        assert!(e <= 1e-9, "{name}: poles error {e:e}");
        wp = wp.max(e);

        let dc = sys.dc_gain().unwrap();
        let want = matrix(&case["dcgain"], sys.n_outputs(), sys.n_inputs());
        let scale = want.amax();
        let e = (&dc - &want).amax() / scale;
        assert!(e <= 1e-9, "{name}: dc gain {dc} vs {want}");
        wdc = wdc.max(e);

        let w = vec_f(&case["w"]);
        let e = mimo_freq_error(&sys, &w, &case["freq"]);
        assert!(e <= 1e-9, "{name}: ss freq response error {e:e}");
        wf_ss = wf_ss.max(e);

        let tfs = sys.transfer_functions().unwrap();
        for (k, wk) in w.iter().enumerate() {
            let r = freq_matrix(&case["freq"][k]);
            let scale = r.iter().flatten().fold(0.0f64, |m, z| m.max(z.norm()));
            for (i, row) in r.iter().enumerate() {
                for (j, z) in row.iter().enumerate() {
                    let g = tfs[i][j].eval(Complex64::new(0.0, *wk));
                    let e = freq_error(g, *z, scale);
                    assert!(e <= 1e-9, "{name}: tf({i},{j}) at w = {wk}: {g} vs {z}");
                    wf_tf = wf_tf.max(e);
                }
            }
        }
    }
    eprintln!(
        "ss cases: worst poles {wp:.2e}, dc gain {wdc:.2e}, freq response of ss {wf_ss:.2e}, \
         of its transfer functions {wf_tf:.2e}"
    );
}

/// Transfer functions with separated roots (degree ≤ 8, zeros also in the right half plane):
/// * frequency response of the tf and of its controllable-canonical realisation against
///   python-control's `G(jω)` (and against its own `tf2ss` realisation): 1e-12 relative —
///   Horner on well-scaled coefficients and an n ≤ 8 linear solve lose only a few ulps (for
///   the realisation relative to max(|G|, |D|), see below);
/// * poles and zeros against numpy's `roots`: 1e-9 relative to max(1, |r|) (separated
///   roots; both sides are backward-stable companion eigenvalues, measured 4e-14);
/// * dc gain: 1e-12 relative (the realisation's relative to max(|G(0)|, |D|)).
#[test]
fn tf_freq_response_poles_zeros_dc_gain_match_python_control() {
    let d = data();
    let (mut wf, mut wss, mut wp, mut wz, mut wdc) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for case in d["tf"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let g = tf(case);
        let real = g.to_state_space().unwrap();
        assert_eq!(real.n_states(), g.den().degree());
        let w = vec_f(&case["w"]);
        let want = vec_c(&case["freq"]);
        let want_tf2ss = vec_c(&case["freq_tf2ss"]);
        for (k, wk) in w.iter().enumerate() {
            let s = Complex64::new(0.0, *wk);
            let e = freq_error(g.eval(s), want[k], 0.0);
            assert!(e <= 1e-12, "{name}: tf at w = {wk}: {e:e}");
            wf = wf.max(e);
            // relative to max(|G|, |D|): a realisation computes D + C (sI − A)⁻¹ B, so where
            // |G| ≪ |D| (a biproper G near a zero) the rounding of that sum is relative to |D|
            // (python-control's own tf2ss realisation shows the same 1e-12 there)
            let gs = real.eval(s)[(0, 0)];
            let dd = real.d()[(0, 0)].abs();
            let e = freq_error(gs, want[k], dd).max(freq_error(gs, want_tf2ss[k], dd));
            assert!(e <= 1e-12, "{name}: realisation at w = {wk}: {e:e}");
            wss = wss.max(e);
        }
        let fr = g.freq_response(&w);
        assert!(
            fr.iter()
                .zip(&w)
                .all(|(z, wk)| *z == g.eval(Complex64::new(0.0, *wk)))
        );

        let e = root_error(&g.poles().unwrap(), &vec_c(&case["poles"]));
        assert!(e <= 1e-9, "{name}: poles {e:e}");
        wp = wp.max(e);
        let want_z = vec_c(&case["zeros"]);
        let e = root_error(&g.zeros().unwrap(), &want_z);
        assert!(e <= 1e-9, "{name}: zeros {e:e}");
        wz = wz.max(e);
        // the realisation has the same poles
        let e = root_error(&real.poles().unwrap(), &vec_c(&case["poles"]));
        assert!(e <= 1e-9, "{name}: realisation poles {e:e}");

        let want_dc = f(&case["dcgain"]);
        let e = (g.dc_gain() - want_dc).abs() / want_dc.abs();
        assert!(e <= 1e-12, "{name}: dc gain {} vs {want_dc}", g.dc_gain());
        // the realisation's −C A⁻¹ B + D: relative to max(|G(0)|, |D|) as above
        let scale = want_dc.abs().max(real.d()[(0, 0)].abs());
        let e_ss = (real.dc_gain().unwrap()[(0, 0)] - want_dc).abs() / scale;
        assert!(e_ss <= 1e-12, "{name}: realisation dc gain {e_ss:e}");
        wdc = wdc.max(e).max(e_ss);
    }
    eprintln!(
        "tf cases: worst freq response tf {wf:.2e}, realisation {wss:.2e}; poles {wp:.2e}, \
         zeros {wz:.2e}, dc gain {wdc:.2e}"
    );
}

/// SISO series / parallel / feedback (both signs) against python-control's transfer-function
/// results, which (like ours) multiply out without cancelling: normalised coefficients
/// normwise within 1e-12 relative (products and sums of a few well-scaled polynomials), the
/// same degree, frequency responses within 1e-12, closed-loop poles within 1e-9 as above;
/// and the state-space interconnection of the realisations gives the same frequency response.
#[test]
fn siso_interconnections_match_python_control() {
    let d = data();
    let (mut wc, mut wf, mut wp, mut wss) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for case in d["siso_interconnect"].as_array().unwrap() {
        let g = tf(&case["g"]);
        let h = tf(&case["h"]);
        let (gs, hs) = (g.to_state_space().unwrap(), h.to_state_space().unwrap());
        let w = vec_f(&case["w"]);
        let results = [
            ("series", g.series(&h).unwrap(), gs.series(&hs).unwrap()),
            (
                "parallel",
                g.parallel(&h).unwrap(),
                gs.parallel(&hs).unwrap(),
            ),
            (
                "feedback_negative",
                g.feedback(&h).unwrap(),
                gs.feedback(&hs).unwrap(),
            ),
            (
                "feedback_positive",
                g.feedback_with_sign(&h, FeedbackSign::Positive).unwrap(),
                gs.feedback_with_sign(&hs, FeedbackSign::Positive).unwrap(),
            ),
        ];
        for (name, got, got_ss) in results {
            let want = tf(&case[name]).normalized();
            let got = got.normalized();
            let e = normwise(got.num().coeffs(), want.num().coeffs())
                .max(normwise(got.den().coeffs(), want.den().coeffs()));
            assert!(e <= 1e-12, "{name}: {got:?} vs {want:?}");
            wc = wc.max(e);
            let wantf = vec_c(&case[name]["freq"]);
            for (k, wk) in w.iter().enumerate() {
                let s = Complex64::new(0.0, *wk);
                let e = freq_error(got.eval(s), wantf[k], 0.0);
                assert!(e <= 1e-12, "{name} at w = {wk}: {e:e}");
                wf = wf.max(e);
                let e = freq_error(got_ss.eval(s)[(0, 0)], wantf[k], 0.0);
                assert!(e <= 1e-12, "{name} in state space at w = {wk}: {e:e}");
                wss = wss.max(e);
            }
            let e = root_error(&got.poles().unwrap(), &vec_c(&case[name]["poles"]));
            assert!(e <= 1e-9, "{name}: poles {e:e}");
            wp = wp.max(e);
        }
    }
    eprintln!(
        "SISO interconnections: worst coefficients {wc:.2e}, freq response {wf:.2e}, in state \
         space {wss:.2e}, poles {wp:.2e}"
    );
}

/// MIMO series / parallel / feedback (both signs, D matrices zero and non-zero) in state space
/// against python-control: frequency responses at three frequencies within 1e-10 relative to
/// the largest entry (an (n1+n2)-state complex solve; measured 3e-15), the state count, and
/// the poles within 1e-9 relative to max(1, |p|).
#[test]
fn mimo_interconnections_match_python_control() {
    let d = data();
    let (mut wf, mut wp) = (0.0f64, 0.0f64);
    for (k, case) in d["mimo_interconnect"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let (s1, s2, s3, s4) = (
            ss(&case["sys1"]),
            ss(&case["sys2"]),
            ss(&case["sys3"]),
            ss(&case["sys4"]),
        );
        let w = vec_f(&case["w"]);
        let results = [
            ("series", s1.series(&s2).unwrap()),
            ("parallel", s1.parallel(&s3).unwrap()),
            ("feedback_negative", s1.feedback(&s4).unwrap()),
            (
                "feedback_positive",
                s1.feedback_with_sign(&s4, FeedbackSign::Positive).unwrap(),
            ),
        ];
        for (name, sys) in results {
            let want = &case[name];
            assert_eq!(
                sys.n_states() as u64,
                want["n_states"].as_u64().unwrap(),
                "case {k} {name}"
            );
            let e = mimo_freq_error(&sys, &w, &want["freq"]);
            assert!(e <= 1e-10, "case {k} {name}: freq response error {e:e}");
            wf = wf.max(e);
            let e = root_error(&sys.poles().unwrap(), &vec_c(&want["poles"]));
            assert!(e <= 1e-9, "case {k} {name}: poles error {e:e}");
            wp = wp.max(e);
        }
    }
    eprintln!("MIMO interconnections: worst freq response {wf:.2e}, poles {wp:.2e}");
}

/// The script's own check, repeated here so a regenerated file cannot silently be worse:
/// python-control's ss2tf (scipy) agrees with the exact coefficients to 1e-9 normwise.
#[test]
fn reference_is_self_consistent() {
    let d = data();
    for case in d["ss2tf"].as_array().unwrap() {
        let exact = case["tf_exact"].as_array().unwrap();
        let pc = case["tf_control"].as_array().unwrap();
        for (re, rp) in exact.iter().zip(pc) {
            for (e, p) in re.as_array().unwrap().iter().zip(rp.as_array().unwrap()) {
                let err = normwise(&vec_f(&p["den"]), &vec_f(&e["den"]));
                assert!(err <= 1e-9, "{}: {err:e}", case["name"]);
            }
        }
    }
}
