//! d2c ∘ c2d = id: the zero-order hold (matrix logarithm) and Tustin (with and without
//! prewarping) brought back to continuous time give the model that was sampled — on every
//! reference system at both its sample times (which sample faster than its fastest
//! oscillation, `|λ| Ts ≤ 1`), and on random stable systems compared by frequency response.

use super::data::{continuous, each_case, monic, normwise, rel, vec_f};
use dynsys::prelude::*;
use proptest::prelude::*;

/// The target for d2c ∘ c2d: 1e-10 normwise relative per matrix. The logarithm's
/// square roots cost `κ ε` each, times `2^k` for `k` roots; measured: see the printed maximum.
const ROUND_TRIP_TOL: f64 = 1e-10;

/// The round trip of a transfer function goes through the coefficients of `z`, which fix the
/// continuous poles `s_i = ln z_i / Ts` only to `ε κ`, with
/// `κ = max_i Σ_k |d_k| |z_i|^k / (|D'(z_i)| |z_i| Ts max(|s_i|, 1))` (`D` the monic discrete
/// denominator: the relative condition of its roots, times `1 / (|z| Ts)` for the map to s),
/// whatever d2c does: the stiff system's slow pole sampled at Ts = 1e-5 sits 0.095 from the
/// other at `z = 1 − 1e-5` (κ = 4e6), the sixth-order system's six poles sampled at 0.025 s
/// lie within 0.1 of each other (κ = 8e9). The forward error is held to
/// `max(1e-10, 10 ε κ)`; the backward error — sampling the result again gives the discrete
/// transfer function back — to 1e-12 everywhere.
fn tf_round_trip_tol(d: &TransferFunction, ts: f64) -> f64 {
    let den = d.den().monic();
    let dd = den.derivative();
    let kappa = d
        .poles()
        .unwrap()
        .iter()
        .map(|z| {
            let size: f64 = den
                .coeffs()
                .iter()
                .rev()
                .enumerate()
                .map(|(k, c)| c.abs() * z.norm().powi(k as i32))
                .sum();
            let s = z.ln() / ts;
            size / (dd.eval_complex(*z).norm() * z.norm() * ts * s.norm().max(1.0))
        })
        .fold(0.0f64, |m, k| if k.is_finite() { m.max(k) } else { m });
    ROUND_TRIP_TOL.max(10.0 * f64::EPSILON * kappa)
}

/// Sampling the d2c result again gives the discrete transfer function back (the backward
/// error of d2c): 1e-12 normwise relative.
const BACKWARD_TOL: f64 = 1e-12;

/// The four matrices of `got` against those of `want`, normwise relative (`D` and zero
/// matrices against the model's size).
fn model_error(got: &StateSpace, want: &StateSpace) -> f64 {
    let scale = want.a().norm() + want.b().norm() + want.c().norm() + want.d().norm();
    [
        rel(got.a(), want.a(), scale),
        rel(got.b(), want.b(), scale),
        rel(got.c(), want.c(), scale),
        (got.d() - want.d()).norm()
            / want
                .d()
                .norm()
                .max(want.c().norm() * want.b().norm())
                .max(1e-300),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

#[test]
fn d2c_inverts_c2d_on_the_reference_systems() {
    let mut worst = [0.0f64; 3];
    let mut at = [String::new(), String::new(), String::new()];
    let (mut worst_tf, mut worst_backward) = (0.0f64, 0.0f64);
    each_case(|s, case| {
        let g = continuous(s);
        let ts = case["ts"].as_f64().unwrap();
        let w = case["prewarp"].as_f64().unwrap();
        let pairs = [
            (C2d::Zoh, D2c::Zoh),
            (C2d::Tustin, D2c::Tustin),
            (
                C2d::TustinPrewarp { omega: w },
                D2c::TustinPrewarp { omega: w },
            ),
        ];
        for (k, (there, back)) in pairs.into_iter().enumerate() {
            let sampled = match g.c2d(ts, there) {
                Ok(d) => d,
                Err(e) => panic!("{} Ts = {ts}: {e}", s["name"]),
            };
            let again = sampled
                .d2c(back)
                .unwrap_or_else(|e| panic!("{} Ts = {ts} {back:?}: {e}", s["name"]));
            assert_eq!(again.sample_time(), None);
            let e = model_error(&again, &g);
            assert!(
                e <= ROUND_TRIP_TOL,
                "{} Ts = {ts} {back:?}: {e:e}",
                s["name"]
            );
            if e > worst[k] {
                worst[k] = e;
                at[k] = format!("{} Ts = {ts:e}", s["name"]);
            }
        }
        // transfer functions: the coefficients of the monic forms, normwise relative
        if s.get("num").is_some() {
            let tf = TransferFunction::new(&vec_f(&s["num"]), &vec_f(&s["den"])).unwrap();
            let (num, den) = monic(&tf);
            for (there, back) in [(C2d::Zoh, D2c::Zoh), (C2d::Tustin, D2c::Tustin)] {
                let d = tf.c2d(ts, there).unwrap();
                let again = d.d2c(back).unwrap();
                let (n2, d2) = monic(&again);
                let e = normwise(&n2, &num).max(normwise(&d2, &den));
                let tol = tf_round_trip_tol(&d, ts);
                assert!(
                    e <= tol,
                    "{} Ts = {ts} tf {back:?}: {e:e} > {tol:e}",
                    s["name"]
                );
                worst_tf = worst_tf.max(e / tol);
                let (nd, dd) = monic(&d);
                let (n3, d3) = monic(&again.c2d(ts, there).unwrap());
                let eb = normwise(&n3, &nd).max(normwise(&d3, &dd));
                assert!(
                    eb <= BACKWARD_TOL,
                    "{} Ts = {ts} tf {back:?} backward: {eb:e}",
                    s["name"]
                );
                worst_backward = worst_backward.max(eb);
            }
        }
    });
    for (k, name) in ["zoh", "tustin", "prewarp"].iter().enumerate() {
        println!("d2c(c2d) {name}: worst {:.2e} ({})", worst[k], at[k]);
    }
    println!(
        "d2c(c2d) transfer functions (zoh, tustin): forward error at most {worst_tf:.2} of its \
         bound max(1e-10, 10 ε κ); c2d(d2c) backward {worst_backward:.2e}"
    );
}

/// The principal logarithm: sampled slower than twice its oscillation (`ω Ts > π`), a pair
/// comes back aliased below the Nyquist frequency, as MATLAB's `d2c` does.
#[test]
fn d2c_gives_the_alias_below_nyquist() {
    let (w0, ts) = (10.0, 0.5); // ω Ts = 5 > π: aliased to 5 − 2π
    let g = TransferFunction::new(&[w0 * w0], &[1.0, 0.2, w0 * w0 + 0.01])
        .unwrap()
        .to_state_space()
        .unwrap();
    let back = g.c2d(ts, C2d::Zoh).unwrap().d2c(D2c::Zoh).unwrap();
    let p = back.poles().unwrap();
    let nyquist = std::f64::consts::PI / ts;
    assert!(p.iter().all(|z| z.im.abs() < nyquist));
    let alias = (w0 * ts - 2.0 * std::f64::consts::PI).abs() / ts;
    assert!(p.iter().any(|z| (z.im.abs() - alias).abs() < 1e-9), "{p:?}");
    // and sampling that again gives the same discrete model
    let d1 = g.c2d(ts, C2d::Zoh).unwrap();
    let d2 = back.c2d(ts, C2d::Zoh).unwrap();
    let w = [0.3, 1.0, 3.0, 6.0];
    for (x, y) in d1.freq_response(&w).iter().zip(d2.freq_response(&w)) {
        assert!((x[(0, 0)] - y[(0, 0)]).norm() < 1e-10 * x[(0, 0)].norm().max(1.0));
    }
}

/// A random stable system: entries uniform in [−1, 1], shifted left of its spectrum
/// (ControlSystems' `ssrand` idea).
fn random_stable(n: usize, seed: u64) -> StateSpace {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut rnd = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let a = DMatrix::from_fn(n, n, |_, _| rnd());
    let b = DMatrix::from_fn(n, 2, |_, _| rnd());
    let c = DMatrix::from_fn(2, n, |_, _| rnd());
    let d = DMatrix::from_fn(2, 2, |_, _| rnd());
    let right = a
        .clone()
        .complex_eigenvalues()
        .iter()
        .fold(f64::NEG_INFINITY, |m, z| m.max(z.re));
    StateSpace::new(a - DMatrix::identity(n, n) * (right + 0.3), b, c, d).unwrap()
}

proptest! {
    #![proptest_config(crate::common::proptest_config::with_cases(48))]

    /// Random stable 2×2 MIMO systems of 1–6 states at a sample time below `1 / |λ|max`:
    /// the round trips reproduce the frequency response to 1e-9 of its peak.
    #[test]
    fn round_trips_keep_the_frequency_response(n in 1usize..=6, seed in any::<u64>(), f in 0.05f64..1.0) {
        let g = random_stable(n, seed);
        let fastest = g.poles().unwrap().iter().fold(0.0f64, |m, p| m.max(p.norm()));
        let ts = f / fastest;
        let w: Vec<f64> = (0..12).map(|k| 0.01 * 2f64.powi(k) * fastest).collect();
        let want = g.freq_response(&w);
        let peak = want.iter().fold(0.0f64, |m, g| m.max(g.norm()));
        for (there, back) in [(C2d::Zoh, D2c::Zoh), (C2d::Tustin, D2c::Tustin)] {
            let again = g.c2d(ts, there).unwrap().d2c(back).unwrap();
            for (x, y) in again.freq_response(&w).iter().zip(&want) {
                prop_assert!((x - y).norm() <= 1e-9 * peak, "{back:?}: {}", (x - y).norm() / peak);
            }
        }
    }
}
