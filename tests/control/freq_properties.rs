//! Properties on random systems (a seeded generator, ControlSystems' `ssrand` recipe of random
//! A shifted to be stable): the H∞ norm against an independent dense search, every crossover a
//! root of what it claims, the Nyquist count against the closed-loop poles, `Ms = 1/sm`.

use dynsys::freq::{nyquist, peak_gain, sensitivity, stability_margins};
use dynsys::prelude::*;

/// A small seeded generator (LCG), uniform in [-1, 1).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
    fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.uniform())
    }
    /// Random A (n×n) shifted so its rightmost eigenvalue is at `-margin`.
    fn stable(&mut self, n: usize, m: usize, p: usize, margin: f64) -> StateSpace {
        let a = self.matrix(n, n) * 2.0;
        let right = a
            .clone()
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max);
        let a = a - DMatrix::identity(n, n) * (right + margin);
        StateSpace::new(a, self.matrix(n, m), self.matrix(p, n), self.matrix(p, m)).unwrap()
    }
}

/// `σ_max(G(jω))`, independently of the crate's own evaluation (nalgebra's LU and SVD).
fn sigma(g: &StateSpace, w: f64) -> f64 {
    let n = g.n_states();
    let c = |m: &DMatrix<f64>| m.map(|v| Complex64::new(v, 0.0));
    let si = DMatrix::<Complex64>::identity(n, n) * Complex64::new(0.0, w) - c(g.a());
    let x = si.lu().solve(&c(g.b())).unwrap();
    (c(g.c()) * x + c(g.d())).singular_values().max()
}

/// A dense logarithmic search with a golden-section refinement of its best point: a lower bound
/// of the peak, equal to it to rounding when the grid sees the peak's hill.
fn dense_peak(g: &StateSpace) -> f64 {
    let w: Vec<f64> = (0..=1200)
        .map(|k| 10f64.powf(-3.0 + 6.0 * k as f64 / 1200.0))
        .collect();
    let (k, mut best) = w
        .iter()
        .map(|&x| sigma(g, x))
        .enumerate()
        .fold((0, 0.0), |acc, (k, v)| if v > acc.1 { (k, v) } else { acc });
    let (mut a, mut b) = (w[k.saturating_sub(1)], w[(k + 1).min(w.len() - 1)]);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (x1, x2) = (b - r * (b - a), a + r * (b - a));
        if sigma(g, x1) > sigma(g, x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    best = best.max(sigma(g, 0.5 * (a + b))).max(sigma(g, 0.0));
    best.max(
        g.d()
            .map(|v| Complex64::new(v, 0.0))
            .singular_values()
            .max(),
    )
}

#[test]
fn hinf_norm_against_a_dense_search() {
    let mut rng = Rng(0x5eed_f00d);
    for case in 0..16 {
        let n = 1 + case % 6;
        let (m, p) = if case % 3 == 0 { (2, 2) } else { (1, 1) };
        let g = rng.stable(n, m, p, 0.05 + 0.1 * (case % 4) as f64);
        let peak = peak_gain(&g).unwrap();
        let dense = dense_peak(&g);
        // never below a value the response reaches; equal to the refined dense value to 1e-10
        assert!(
            peak.value >= dense * (1.0 - 1e-12),
            "case {case}: {} < {dense}",
            peak.value
        );
        assert!(
            (peak.value - dense).abs() <= 1e-10 * dense,
            "case {case}: {} vs {dense}",
            peak.value
        );
        if peak.frequency.is_finite() {
            assert!((sigma(&g, peak.frequency) - peak.value).abs() <= 1e-13 * peak.value);
        }
    }
}

#[test]
fn crossovers_are_roots_and_nyquist_counts_the_closed_loop_poles() {
    let mut rng = Rng(0xc0ffee);
    for case in 0..30 {
        let n = 2 + case % 5;
        let plant = rng.stable(n, 1, 1, 0.02 + 0.05 * (case % 3) as f64);
        // a gain that makes some loops unstable, with an integrator every third case
        let k = 0.5 + 4.0 * (rng.uniform() + 1.0);
        let mut l = plant
            .transfer_function(0, 0)
            .unwrap()
            .series(&TransferFunction::gain(k))
            .unwrap();
        if case % 3 == 0 {
            l = l
                .series(&TransferFunction::new(&[1.0, 1.0], &[1.0, 0.0]).unwrap())
                .unwrap();
        }
        let m = stability_margins(&l).unwrap();
        for g in &m.gain_crossovers {
            let v = l.eval(Complex64::new(0.0, g.w));
            assert!(
                (v.norm() - 1.0).abs() < 1e-12,
                "case {case}: |L| = {}",
                v.norm()
            );
        }
        for p in &m.phase_crossovers {
            let v = l.eval(Complex64::new(0.0, p.w));
            assert!(
                v.im.abs() <= 1e-12 * v.norm() && v.re <= 0.0,
                "case {case}: {v}"
            );
        }
        let cl = (l.num() + l.den()).roots().unwrap();
        let z = cl.iter().filter(|r| r.re > 0.0).count();
        let ny = nyquist(&l).unwrap();
        assert_eq!(
            ny.closed_loop_unstable, z,
            "case {case}: N = {}",
            ny.encirclements
        );
        assert_eq!(m.stable, Some(z == 0), "case {case}");
        // the sensitivity peak is the inverse of the smallest distance to -1
        let s = sensitivity(&l, &TransferFunction::gain(1.0)).unwrap();
        let ms = peak_gain(&s).unwrap().value;
        assert!(
            (ms * m.stability_margin - 1.0).abs() < 1e-9,
            "case {case}: {ms} vs {}",
            m.stability_margin
        );
    }
}

#[test]
fn bode_phase_is_the_principal_argument_made_continuous() {
    let mut rng = Rng(0xb0de);
    for case in 0..12 {
        let g = rng.stable(1 + case % 7, 1, 1, 0.01 + 0.2 * (case % 2) as f64);
        let w = dynsys::freq::frequency_grid(&g).unwrap();
        let b = g.bode(&w).unwrap();
        let ch = b.channel(0, 0).unwrap();
        for (k, wk) in w.iter().enumerate() {
            let turns =
                (ch.phase_deg[k].to_radians() - ch.response[k].arg()) / std::f64::consts::TAU;
            assert!((turns - turns.round()).abs() < 1e-9, "case {case} w = {wk}");
            if k > 0 {
                // the automatic grid resolves the phase: no step of a half turn or more
                assert!(
                    (ch.phase_deg[k] - ch.phase_deg[k - 1]).abs() < 90.0,
                    "case {case}"
                );
            }
        }
    }
}
