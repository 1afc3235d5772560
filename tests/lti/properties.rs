//! Laws of the LTI core, checked by proptest on well-conditioned random cases.
//!
//! Generated polynomials have **separated roots**: magnitudes m0 · 1.6^k (k = 0, 1, …), each a
//! real root (either half plane) or a complex pair at an angle 0.2 … 1.3 rad from the real axis,
//! so two roots are never closer than about a third of their magnitude. Their coefficients are
//! then well conditioned functions of the roots and back, and the tolerances below are a few
//! orders of magnitude above the rounding errors measured (stated at each property).
//!
//! "Relative" for coefficient vectors means normwise, ‖a − b‖₂ / ‖b‖₂, after normalising the
//! denominator monic; for roots |r − r_ref| / max(1, |r_ref|); for frequency responses
//! |g − g_ref| / max(|g_ref|, scale) with `scale` stated.

use dynsys::prelude::*;
use proptest::prelude::*;

/// One root "slot": (complex pair?, angle from the real axis, right half plane?).
type Slot = (bool, f64, bool);

fn slots(max_deg: usize) -> impl Strategy<Value = Vec<Slot>> {
    prop::collection::vec(
        (any::<bool>(), 0.2f64..1.3, prop::bool::weighted(0.25)),
        0..=max_deg,
    )
}

/// Roots of separated magnitude m0 · 1.6^k, starting with slot `first` (so two root sets built
/// from disjoint slot ranges stay separated from each other too).
fn roots_from(m0: f64, first: usize, slots: &[Slot], max_deg: usize) -> Vec<Complex64> {
    let mut out = Vec::new();
    for (k, &(pair, angle, rhp)) in slots.iter().enumerate() {
        let m = m0 * 1.6f64.powi((first + k) as i32);
        let sign = if rhp { 1.0 } else { -1.0 };
        if pair && out.len() + 2 <= max_deg {
            let z = Complex64::new(sign * m * angle.cos(), m * angle.sin());
            out.push(z);
            out.push(z.conj());
        } else if out.len() < max_deg {
            out.push(Complex64::new(sign * m, 0.0));
        }
    }
    out
}

/// Coefficients of k · prod (s − r), computed independently of `Poly` (complex convolution).
fn coeffs_from_roots(k: f64, roots: &[Complex64]) -> Vec<f64> {
    let mut c = vec![Complex64::new(1.0, 0.0)];
    for r in roots {
        let mut next = vec![Complex64::new(0.0, 0.0); c.len() + 1];
        for (i, x) in c.iter().enumerate() {
            next[i] += x;
            next[i + 1] -= x * r;
        }
        c = next;
    }
    c.iter().map(|z| k * z.re).collect()
}

fn horner(c: &[f64], s: Complex64) -> Complex64 {
    c.iter()
        .fold(Complex64::new(0.0, 0.0), |acc, &x| acc * s + x)
}

fn normwise(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let n: f64 = b.iter().map(|y| y * y).sum();
    (d / n).sqrt()
}

fn root_error(got: &[Complex64], want: &[Complex64]) -> f64 {
    if got.len() != want.len() {
        return f64::INFINITY;
    }
    let mut used = vec![false; got.len()];
    let mut worst = 0.0f64;
    for w in want {
        let (k, d) = got
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, g)| (k, (g - w).norm()))
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        used[k] = true;
        worst = worst.max(d / w.norm().max(1.0));
    }
    worst
}

/// A transfer function with separated poles and separated zeros (each set on its own
/// geometric ladder of magnitudes), biproper or strictly proper.
#[derive(Debug, Clone)]
struct RandTf {
    num: Vec<f64>,
    den: Vec<f64>,
    poles: Vec<Complex64>,
}

fn rand_tf(max_deg: usize) -> impl Strategy<Value = RandTf> {
    (
        0.2f64..2.0,
        0.2f64..2.0,
        slots(max_deg),
        slots(max_deg),
        0.5f64..5.0,
        prop_oneof![0.5f64..5.0, -5.0f64..-0.5],
        any::<bool>(),
    )
        .prop_map(move |(mp, mz, ps, zs, kd, kn, biproper)| {
            let mut poles = roots_from(mp, 0, &ps, max_deg);
            if poles.is_empty() {
                poles.push(Complex64::new(-mp, 0.0));
            }
            let nd = poles.len();
            let nz_max = if biproper { nd } else { nd - 1 };
            let zeros = roots_from(mz, 0, &zs, nz_max);
            RandTf {
                num: coeffs_from_roots(kn, &zeros),
                den: coeffs_from_roots(kd, &poles),
                poles,
            }
        })
}

/// A pair of transfer functions whose poles together are separated (disjoint magnitude slots).
fn rand_tf_pair(max_deg: usize) -> impl Strategy<Value = (RandTf, RandTf)> {
    (
        0.2f64..2.0,
        slots(max_deg),
        slots(max_deg),
        rand_tf(max_deg),
        rand_tf(max_deg),
    )
        .prop_map(move |(m0, s1, s2, mut g, mut h)| {
            let mut p1 = roots_from(m0, 0, &s1, max_deg);
            if p1.is_empty() {
                p1.push(Complex64::new(-m0, 0.0));
            }
            let mut p2 = roots_from(m0, s1.len().max(1), &s2, max_deg);
            if p2.is_empty() {
                p2.push(Complex64::new(
                    -m0 * 1.6f64.powi(s1.len().max(1) as i32),
                    0.0,
                ));
            }
            // keep the numerators, trimmed to a proper degree
            let k1 = g.den[0];
            let k2 = h.den[0];
            g.den = coeffs_from_roots(k1, &p1);
            h.den = coeffs_from_roots(k2, &p2);
            let trim = |num: &mut Vec<f64>, nd: usize| {
                while num.len() > nd {
                    num.remove(0);
                }
            };
            trim(&mut g.num, p1.len());
            trim(&mut h.num, p2.len());
            g.poles = p1;
            h.poles = p2;
            (g, h)
        })
}

fn build(t: &RandTf) -> TransferFunction {
    TransferFunction::new(&t.num, &t.den).unwrap()
}

/// Random stable MIMO model: entries of A, B, C, D in [−1, 1], A shifted left by its largest
/// Gershgorin radius plus a margin (so every eigenvalue has real part ≤ −margin).
fn rand_ss(max_n: usize) -> impl Strategy<Value = StateSpace> {
    (
        1..=max_n,
        1usize..=3,
        1usize..=3,
        0.1f64..1.0,
        any::<bool>(),
    )
        .prop_flat_map(|(n, m, p, margin, with_d)| {
            (
                prop::collection::vec(-1.0f64..1.0, n * n),
                prop::collection::vec(-1.0f64..1.0, n * m),
                prop::collection::vec(-1.0f64..1.0, p * n),
                prop::collection::vec(-1.0f64..1.0, p * m),
            )
                .prop_map(move |(a, b, c, d)| {
                    let mut a = DMatrix::from_row_slice(n, n, &a);
                    let radius = (0..n)
                        .map(|i| {
                            a[(i, i)]
                                + (0..n)
                                    .filter(|&j| j != i)
                                    .map(|j| a[(i, j)].abs())
                                    .sum::<f64>()
                        })
                        .fold(f64::NEG_INFINITY, f64::max);
                    for i in 0..n {
                        a[(i, i)] -= radius + margin;
                    }
                    let d = if with_d {
                        DMatrix::from_row_slice(p, m, &d)
                    } else {
                        DMatrix::zeros(p, m)
                    };
                    StateSpace::new(
                        a,
                        DMatrix::from_row_slice(n, m, &b),
                        DMatrix::from_row_slice(p, n, &c),
                        d,
                    )
                    .unwrap()
                })
        })
}

const W: [f64; 4] = [0.07, 0.6, 2.5, 13.0];

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(96))]

    /// Poly::from_roots(p.roots()) == p / lead(p) for separated roots, degree ≤ 8; and the
    /// roots found are the generating ones. Tolerances: coefficients 1e-10 normwise (measured
    /// worst 3e-14 over 1500 cases), roots 1e-9.
    #[test]
    fn from_roots_of_roots_is_identity(m0 in 0.2f64..2.0, s in slots(8), k in 0.5f64..5.0) {
        let want = roots_from(m0, 0, &s, 8);
        let c = coeffs_from_roots(k, &want);
        let p = Poly::new(&c).unwrap();
        let r = p.roots().unwrap();
        prop_assert!(root_error(&r, &want) <= 1e-9, "roots {r:?} vs {want:?}");
        let q = Poly::from_roots(&r).unwrap();
        let monic: Vec<f64> = c.iter().map(|x| x / k).collect();
        let e = normwise(q.coeffs(), &monic);
        prop_assert!(e <= 1e-10, "{q} vs {p}: {e:e}");
    }

    /// tf → ss → tf gives the same normalised transfer function (same degrees, coefficients
    /// normwise relative), strictly proper and biproper.
    ///
    /// Tolerance: denominator 1e-9 (SPEC's bound for ss → tf). Numerator 1e-9 plus
    /// 1e-12 · |b0| ‖a‖ / ‖b‖ (monic a = denominator, b = numerator, b0 = D): the canonical
    /// realisation stores C = b − a b0, whose rounding is relative to ‖a b0‖, not to ‖b‖, so
    /// a biproper G whose numerator is small against b0 × its denominator loses those digits
    /// in tf → ss already (measured, over 3000 cases: strictly proper worst 2e-11, biproper
    /// worst 1.6e-10 at |b0| ‖a‖ / ‖b‖ ≈ 3e4). Before the numerator was computed from its
    /// zeros, the committed regression (0.5 s + 0.1 over a seventh-order denominator with
    /// coefficients up to 5e5) was off by 1.1e-8.
    #[test]
    fn tf_ss_tf_round_trip(t in rand_tf(7)) {
        let g = build(&t);
        let ss = g.to_state_space().unwrap();
        prop_assert_eq!(ss.n_states(), g.den().degree());
        let back = ss.transfer_function(0, 0).unwrap().normalized();
        let g = g.normalized();
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (a, b) = (g.den().coeffs(), g.num().coeffs());
        let b0 = if b.len() == a.len() { b[0] } else { 0.0 };
        let tol_num = 1e-9 + 1e-12 * b0.abs() * norm(a) / norm(b);
        let en = normwise(back.num().coeffs(), b);
        let ed = normwise(back.den().coeffs(), a);
        prop_assert!(en <= tol_num && ed <= 1e-9, "{back:?}\nvs {g:?}: {en:e} {ed:e}");
    }

    /// The frequency response of a state-space model and of its transfer functions agree:
    /// 1e-9 relative to max(|g|, largest entry at that ω) (measured worst 4e-14); and
    /// ss → tf → ss gives the same frequency response (the realisations differ; measured 5e-14).
    #[test]
    fn ss_and_its_transfer_functions_agree(sys in rand_ss(7)) {
        let tfs = sys.transfer_functions().unwrap();
        for (i, row) in tfs.iter().enumerate() {
            for (j, g) in row.iter().enumerate() {
                let again = g.to_state_space().unwrap();
                prop_assert_eq!(again.n_states(), sys.n_states());
                for w in W {
                    let s = Complex64::new(0.0, w);
                    let want = sys.eval(s);
                    let scale = want.iter().fold(0.0f64, |m, z| m.max(z.norm()));
                    let e = (again.eval(s)[(0, 0)] - want[(i, j)]).norm() / scale;
                    prop_assert!(e <= 1e-9, "ss -> tf -> ss ({i},{j}) at w = {w}: {e:e}");
                }
            }
        }
        for w in W {
            let s = Complex64::new(0.0, w);
            let g = sys.eval(s);
            let scale = g.iter().fold(0.0f64, |m, z| m.max(z.norm()));
            for i in 0..sys.n_outputs() {
                for j in 0..sys.n_inputs() {
                    let z = tfs[i][j].eval(s);
                    let e = (z - g[(i, j)]).norm() / g[(i, j)].norm().max(scale);
                    prop_assert!(e <= 1e-9, "({i},{j}) at w = {w}: {z} vs {}", g[(i, j)]);
                }
            }
            // and with a complex s off the axis
            let s = Complex64::new(0.3, w);
            let g = sys.eval(s);
            let scale = g.iter().fold(0.0f64, |m, z| m.max(z.norm()));
            let z = tfs[0][0].eval(s);
            prop_assert!((z - g[(0, 0)]).norm() <= 1e-9 * scale.max(g[(0, 0)].norm()));
        }
    }

    /// Poles of a series connection are the union of the parts' poles (tf and state space;
    /// 1e-8 relative — the parts' poles are separated from each other; measured 2e-13).
    #[test]
    fn series_poles_are_the_union((g, h) in rand_tf_pair(4)) {
        let (gt, ht) = (build(&g), build(&h));
        let mut want = g.poles.clone();
        want.extend(&h.poles);
        let e = root_error(&gt.series(&ht).unwrap().poles().unwrap(), &want);
        prop_assert!(e <= 1e-8, "tf series poles: {e:e}");
        let ss = gt.to_state_space().unwrap().series(&ht.to_state_space().unwrap()).unwrap();
        let e = root_error(&ss.poles().unwrap(), &want);
        prop_assert!(e <= 1e-8, "ss series poles: {e:e}");
        // parallel has the same poles
        let e = root_error(&gt.parallel(&ht).unwrap().poles().unwrap(), &want);
        prop_assert!(e <= 1e-8, "tf parallel poles: {e:e}");
    }

    /// Feedback: the closed-loop denominator is d1 d2 + n1 n2 (negative) or d1 d2 − n1 n2
    /// (positive), numerator n1 d2 — checked by evaluating at complex points against products
    /// of the parts' values (1e-12 relative to the sum of the two terms' magnitudes), and the
    /// closed-loop value against G / (1 ∓ G H) both from the transfer function and in state
    /// space (1e-9 relative: near a closed-loop pole the value is large and sensitive;
    /// measured 1e-14 and 5e-14); the state-space loop's transfer function is the
    /// transfer-function loop (1e-9 normwise; measured 4e-14).
    #[test]
    fn feedback_denominator_is_d1d2_plus_n1n2((g, h) in rand_tf_pair(4), re in -1.0f64..1.0, im in 0.1f64..10.0) {
        let (gt, ht) = (build(&g), build(&h));
        let s = Complex64::new(re, im);
        let (n1, d1, n2, d2) = (horner(&g.num, s), horner(&g.den, s), horner(&h.num, s), horner(&h.den, s));
        let (gs, hs) = (gt.to_state_space().unwrap(), ht.to_state_space().unwrap());
        for (sign, sg) in [(FeedbackSign::Negative, 1.0), (FeedbackSign::Positive, -1.0)] {
            let cl = gt.feedback_with_sign(&ht, sign).unwrap();
            let den = cl.den().eval_complex(s);
            let want = d1 * d2 + sg * n1 * n2;
            let mag = (d1 * d2).norm() + (n1 * n2).norm();
            prop_assert!((den - want).norm() <= 1e-12 * mag, "{sign:?}: {den} vs {want}");
            let num = cl.num().eval_complex(s);
            prop_assert!((num - n1 * d2).norm() <= 1e-12 * (n1 * d2).norm());

            let gv = n1 / d1;
            let hv = n2 / d2;
            let t = gv / (1.0 + sg * gv * hv);
            let e = (cl.eval(s) - t).norm() / t.norm();
            prop_assert!(e <= 1e-9, "{sign:?}: closed loop {e:e}");
            let ssc = gs.feedback_with_sign(&hs, sign).unwrap();
            prop_assert_eq!(ssc.n_states(), cl.den().degree());
            let e = (ssc.eval(s)[(0, 0)] - t).norm() / t.norm();
            prop_assert!(e <= 1e-9, "{sign:?}: state-space closed loop {e:e}");
            // and back to a transfer function: the same closed loop, same degrees
            let back = ssc.transfer_function(0, 0).unwrap().normalized();
            let want = cl.normalized();
            let en = normwise(back.num().coeffs(), want.num().coeffs());
            let ed = normwise(back.den().coeffs(), want.den().coeffs());
            prop_assert!(en <= 1e-9 && ed <= 1e-9, "{sign:?}: {back:?} vs {want:?}: {en:e} {ed:e}");
        }
    }

    /// Series and parallel in state space agree with the transfer-function products and sums,
    /// for MIMO models too (series: G2 G1; parallel: G1 + G2), 1e-9 relative to the largest
    /// entry at that ω (measured 3e-14).
    #[test]
    fn mimo_series_parallel_match_matrix_products(s1 in rand_ss(4), s2 in rand_ss(4)) {
        // give s2 the right number of inputs for series by selecting/repeating its inputs
        let cols: Vec<usize> = (0..s1.n_outputs()).map(|k| k % s2.n_inputs()).collect();
        let s2 = s2.select_inputs(&cols).unwrap();
        let ser = s1.series(&s2).unwrap();
        for w in W {
            let s = Complex64::new(0.0, w);
            let want = s2.eval(s) * s1.eval(s);
            let got = ser.eval(s);
            let scale = want.iter().fold(0.0f64, |m, z| m.max(z.norm()));
            prop_assert!((got - &want).iter().all(|z| z.norm() <= 1e-9 * scale));
        }
        let rows: Vec<usize> = (0..s1.n_outputs()).map(|k| k % s2.n_outputs()).collect();
        let s3 = s2.select_outputs(&rows).unwrap();
        let cols: Vec<usize> = (0..s1.n_inputs()).map(|k| k % s3.n_inputs()).collect();
        let s3 = s3.select_inputs(&cols).unwrap();
        let par = s1.parallel(&s3).unwrap();
        for w in W {
            let s = Complex64::new(0.0, w);
            let want = s1.eval(s) + s3.eval(s);
            let got = par.eval(s);
            let scale = want.iter().fold(0.0f64, |m, z| m.max(z.norm()));
            prop_assert!((got - &want).iter().all(|z| z.norm() <= 1e-9 * scale));
        }
    }
}

// ------------------------------------------------------------------ closed forms

/// Chains of integrators 1/s^k and k integrators in front of a first-order lag (the
/// realisations of the chapter's double integrator (4-S1) and motor angle are of this kind):
/// poles exactly 0 (not ε^{1/k}-scattered, not a failed iteration — nalgebra's Schur iteration
/// alone does not converge on the 3×3 shift matrix), and the round trip exact.
#[test]
fn integrator_chains_have_exact_zero_poles() {
    for k in 1..=8 {
        let mut den = vec![1.0];
        den.extend(std::iter::repeat_n(0.0, k));
        let g = TransferFunction::new(&[2.0], &den).unwrap();
        let ss = g.to_state_space().unwrap();
        let p = ss.poles().unwrap();
        assert_eq!(p.len(), k);
        assert!(p.iter().all(|z| z.norm() == 0.0), "1/s^{k}: {p:?}");
        assert!(g.poles().unwrap().iter().all(|z| z.norm() == 0.0));
        let back = ss.transfer_function(0, 0).unwrap();
        assert_eq!(back.normalized().den().coeffs(), &den[..], "1/s^{k}");
        assert_eq!(back.normalized().num().coeffs(), &[2.0], "1/s^{k}");
        assert_eq!(ss.dc_gain().unwrap()[(0, 0)], f64::INFINITY);

        // s^k (s + 3): k exact zeros and −3
        let mut den = vec![1.0, 3.0];
        den.extend(std::iter::repeat_n(0.0, k));
        let g = TransferFunction::new(&[1.0, 1.0], &den).unwrap();
        let ss = g.to_state_space().unwrap();
        let mut p = ss.poles().unwrap();
        p.sort_by(|a, b| a.re.total_cmp(&b.re));
        assert!((p[0].re + 3.0).abs() <= 1e-14 && p[0].im == 0.0, "{p:?}");
        assert!(p[1..].iter().all(|z| z.norm() == 0.0), "{p:?}");
        let back = ss.transfer_function(0, 0).unwrap();
        assert!(back.approx_eq(&g, 1e-14), "{back}");
    }
}

/// Roots of s^n ∓ 1 are the n-th roots of ±1, e^{iπ(2j + [1])/n}. Their companion matrix is a
/// (signed) cyclic permutation, an orthogonal matrix on which the unshifted QR iteration makes
/// no progress — the case the eigenvalue routine's retry after a Householder similarity is for.
/// Tolerance 1e-12 absolute (|r| = 1).
#[test]
fn roots_of_unity() {
    for n in 3..=9 {
        for sign in [1.0f64, -1.0] {
            let mut c = vec![1.0];
            c.extend(std::iter::repeat_n(0.0, n - 1));
            c.push(-sign); // s^n − sign
            let offset = if sign > 0.0 { 0.0 } else { 1.0 };
            let want: Vec<Complex64> = (0..n)
                .map(|j| {
                    Complex64::from_polar(
                        1.0,
                        std::f64::consts::PI * (2.0 * j as f64 + offset) / n as f64,
                    )
                })
                .collect();
            let r = Poly::new(&c).unwrap().roots().unwrap();
            assert!(root_error(&r, &want) <= 1e-12, "s^{n} - {sign}: {r:?}");
            let ss = TransferFunction::new(&[1.0], &c)
                .unwrap()
                .to_state_space()
                .unwrap();
            let p = ss.poles().unwrap();
            assert!(
                root_error(&p, &want) <= 1e-12,
                "poles of 1/(s^{n} - {sign}): {p:?}"
            );
        }
    }
}
