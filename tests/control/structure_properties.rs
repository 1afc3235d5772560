//! Properties of the structure and design tools on random stable models (ControlSystems'
//! `ssrand` recipe: a random A shifted so its rightmost eigenvalue sits at −margin), checked
//! against what the theory says rather than against a copy of the code: Lyapunov residuals,
//! Hankel singular values invariant under a change of coordinates, `minreal` of a model in
//! parallel with itself, the balanced-truncation bound, pole placement and LQR closed loops.

use dynsys::design::{lqr, place};
use dynsys::prelude::*;
use dynsys::structure::{Gramian, Reduction, balred, gram, hsvd};
use proptest::prelude::*;

/// A random stable model from a seed: n states, m inputs, p outputs.
fn model(seed: u64, n: usize, m: usize, p: usize) -> StateSpace {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let a = DMatrix::from_fn(n, n, |_, _| 2.0 * next());
    let right = a
        .clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let margin = 0.2 + 0.5 * (next() + 1.0);
    let a = a - DMatrix::identity(n, n) * (right + margin);
    let b = DMatrix::from_fn(n, m, |_, _| next());
    let c = DMatrix::from_fn(p, n, |_, _| next());
    StateSpace::new(a, b, c, DMatrix::zeros(p, m)).unwrap()
}

fn orthogonal(seed: u64, n: usize) -> DMatrix<f64> {
    model(seed ^ 0xABCD, n, n, 1).b().clone().qr().q()
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(32))]

    /// The Gramians solve their Lyapunov equations to rounding (relative residual ≤ 1e-12).
    #[test]
    fn gramians_solve_their_equations(seed in any::<u64>(), n in 1usize..7, m in 1usize..3) {
        let sys = model(seed, n, m, 2);
        let wc = gram(&sys, Gramian::Controllability).unwrap();
        let (a, b) = (sys.a(), sys.b());
        let res = (a * &wc + &wc * a.transpose() + b * b.transpose()).norm()
            / (2.0 * a.norm() * wc.norm() + (b * b.transpose()).norm());
        prop_assert!(res <= 1e-12, "residual {res:e}");
    }

    /// Hankel singular values do not depend on the state coordinates (an orthogonal change of
    /// coordinates keeps the conditioning): 1e-9 relative to σ₁.
    #[test]
    fn hankel_singular_values_are_invariant(seed in any::<u64>(), n in 1usize..7) {
        let sys = model(seed, n, 1, 1);
        let t = orthogonal(seed, n);
        let other = StateSpace::new(t.transpose() * sys.a() * &t, t.transpose() * sys.b(),
            sys.c() * &t, sys.d().clone()).unwrap();
        let (h1, h2) = (hsvd(&sys).unwrap(), hsvd(&other).unwrap());
        for (x, y) in h1.iter().zip(&h2) {
            prop_assert!((x - y).abs() <= 1e-9 * h1[0], "{h1:?} vs {h2:?}");
        }
    }

    /// G in parallel with itself has 2n states and the transfer function 2G: minreal finds the
    /// n duplicated states (their difference is neither driven nor seen) and keeps 2G to 1e-9.
    #[test]
    fn minreal_of_a_duplicated_model(seed in any::<u64>(), n in 1usize..6) {
        let g = model(seed, n, 1, 1);
        let twice = g.parallel(&g).unwrap();
        let min = twice.minreal().unwrap();
        prop_assert_eq!(min.system.n_states(), n);
        for w in [0.01, 0.3, 1.0, 7.0, 100.0] {
            let s = Complex64::new(0.0, w);
            let (x, y) = (min.system.eval(s)[(0, 0)], g.eval(s)[(0, 0)] * 2.0);
            prop_assert!((x - y).norm() <= 1e-9 * y.norm().max(1e-12), "ω = {w}: {x} vs {y}");
        }
    }

    /// Balanced truncation to any order stays within its a-priori bound 2 Σ σ_removed on a
    /// grid of frequencies (a lower estimate of the H∞ norm of the error).
    #[test]
    fn balanced_truncation_respects_its_bound(seed in any::<u64>(), n in 2usize..8, r in 1usize..7) {
        let g = model(seed, n, 1, 1);
        let r = r.min(n - 1);
        let red = balred(&g, r, Reduction::Truncate).unwrap();
        prop_assert_eq!(red.system.n_states(), r);
        let w = logspace(-3.0, 3.0, 120).unwrap();
        let (gf, rf) = (g.freq_response(&w), red.system.freq_response(&w));
        let err = gf.iter().zip(&rf).map(|(x, y)| (x[(0, 0)] - y[(0, 0)]).norm()).fold(0.0f64, f64::max);
        prop_assert!(err <= red.error_bound * (1.0 + 1e-8) + 1e-13, "{err:e} > {:e}", red.error_bound);
    }

    /// Pole placement with one or two inputs puts the closed-loop poles where they were asked
    /// (distinct real poles −1 … −n scaled, 1e-8 relative), and LQR stabilises with a residual
    /// at rounding.
    #[test]
    fn placement_and_lqr_close_stable_loops(seed in any::<u64>(), n in 1usize..6, m in 1usize..3) {
        let sys = model(seed, n, m, 1);
        let want: Vec<Complex64> = (1..=n).map(|k| Complex64::new(-(k as f64), 0.0)).collect();
        let k = place(sys.a(), sys.b(), &want).unwrap();
        let poles = StateSpace::new(sys.a() - sys.b() * &k, sys.b().clone(), sys.c().clone(),
            sys.d().clone()).unwrap().poles().unwrap();
        for (p, w) in poles.iter().rev().zip(&want) {
            prop_assert!((p - w).norm() <= 1e-8 * n as f64, "{poles:?} vs {want:?}");
        }
        let sol = lqr(sys.a(), sys.b(), &DMatrix::identity(n, n), &DMatrix::identity(m, m)).unwrap();
        prop_assert!(sol.poles.iter().all(|p| p.re < 0.0));
        prop_assert!(sol.residual <= 1e-12);
    }
}
