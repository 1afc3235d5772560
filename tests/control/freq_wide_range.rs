//! The frequency-domain scans on models whose poles sit anywhere from `1e-300` to `1e300`
//! rad/s (issue 11, "bounded work"): each answer within a second, and right — the closed forms
//! of a first-order lag, two lags a factor `p` apart, a resonance and a third-order loop, all
//! scaled by `p`, so the answer scales with `p`.

use std::time::{Duration, Instant};

use dynsys::freq::{bandwidth, frequency_grid, nyquist, peak_gain, stability_margins};
use dynsys::prelude::*;
use nalgebra::dmatrix;

/// Each call answers within this (a debug build; the scans bound their work, see the
/// `crossings` module's limits).
const ONE_SECOND: Duration = Duration::from_secs(1);

/// Scaled closed forms are met to `1e-12` relative: the crossings are polished to `4 ε`, the
/// closed forms and the realisations' rounding add a few ulp each.
const CLOSED_FORM: f64 = 1e-12;

/// `p = 10^k` for `k` from −300 to 300 in steps of 25.
/// The frequency of a peak is polished as the root of `dσ/dω`, to about `1e-13`; `1e-10`
/// relative leaves margin for the flatness of the peak (as in `freq_norms`).
const PEAK_FREQUENCY: f64 = 1e-10;

fn scales() -> impl Iterator<Item = f64> {
    (-12..=12).map(|k| 10f64.powi(25 * k))
}

fn timed<T>(what: &str, p: f64, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let out = f();
    let took = t.elapsed();
    assert!(took < ONE_SECOND, "{what} at p = {p:e} took {took:?}");
    out
}

fn close(got: f64, want: f64, what: &str, p: f64) {
    close_to(got, want, CLOSED_FORM, what, p);
}

fn close_to(got: f64, want: f64, tol: f64, what: &str, p: f64) {
    assert!(
        (got - want).abs() <= tol * want.abs(),
        "{what} at p = {p:e}: {got:e}, want {want:e}"
    );
}

/// `|G|² = 10^{−3/10} |G(0)|²` at the bandwidth: the square of the level's ratio.
fn l3() -> f64 {
    10f64.powf(0.3)
}

#[test]
fn first_order_lag_at_any_scale() {
    // p / (s + p): bandwidth p sqrt(10^0.3 - 1), peak 1 at ω = 0
    let want = (l3() - 1.0).sqrt();
    for p in scales() {
        let tf = TransferFunction::new(&[p], &[1.0, p]).unwrap();
        let ss = StateSpace::new(dmatrix![-p], dmatrix![1.0], dmatrix![p], dmatrix![0.0]).unwrap();
        close(
            timed("bandwidth (tf)", p, || bandwidth(&tf)).unwrap(),
            want * p,
            "bandwidth",
            p,
        );
        close(
            timed("bandwidth (ss)", p, || bandwidth(&ss)).unwrap(),
            want * p,
            "bandwidth",
            p,
        );
        for (what, peak) in [
            ("peak (tf)", timed("peak_gain (tf)", p, || peak_gain(&tf))),
            ("peak (ss)", timed("peak_gain (ss)", p, || peak_gain(&ss))),
        ] {
            close(peak.unwrap().value, 1.0, what, p);
        }
        let m = timed("stability_margins", p, || stability_margins(&tf)).unwrap();
        assert_eq!(
            (m.gain_margin, m.phase_margin),
            (f64::INFINITY, f64::INFINITY),
            "{p:e}"
        );
        let n = timed("nyquist", p, || nyquist(&ss)).unwrap();
        assert_eq!(n.closed_loop_unstable, 0, "{p:e}");
        let w = timed("frequency_grid", p, || frequency_grid(&ss)).unwrap();
        assert!(
            w[0] < p && *w.last().unwrap() > p,
            "{p:e}: {} … {}",
            w[0],
            w.last().unwrap()
        );
    }
}

#[test]
fn two_lags_a_factor_p_apart() {
    // p / ((s + 1)(s + p)): (1 + ω²)(1 + ω²/p²) = 10^0.3 at the bandwidth; with m = min(p, 1)
    // and u = min(p, 1/p), ω = m sqrt(2 (L − 1) / ((1 + u²) + sqrt((1 + u²)² + 4 u² (L − 1))))
    let l = l3();
    for p in scales() {
        let (m, u) = (p.min(1.0), p.min(1.0 / p));
        let q = 1.0 + u * u;
        let want = m * (2.0 * (l - 1.0) / (q + (q * q + 4.0 * u * u * (l - 1.0)).sqrt())).sqrt();
        // x1' = −x1 + x2, x2' = −p x2 + u, y = p x1
        let ss = StateSpace::new(
            dmatrix![-1.0, 1.0; 0.0, -p],
            dmatrix![0.0; 1.0],
            dmatrix![p, 0.0],
            dmatrix![0.0],
        )
        .unwrap();
        let tf = TransferFunction::new(&[p], &[1.0, 1.0 + p, p]).unwrap();
        close(
            timed("bandwidth (ss)", p, || bandwidth(&ss)).unwrap(),
            want,
            "bandwidth ss",
            p,
        );
        close(
            timed("bandwidth (tf)", p, || bandwidth(&tf)).unwrap(),
            want,
            "bandwidth tf",
            p,
        );
        // the peak (1, at ω = 0): right, or — for poles 1e175 and more apart, where the
        // level-set iteration's Hamiltonian has entries of p² — an error, never a wrong value
        match timed("peak_gain", p, || peak_gain(&ss)) {
            Ok(peak) => close(peak.value, 1.0, "peak", p),
            Err(e) => assert!(
                matches!(e, Error::NotConverged { .. }) && !(1e-150..=1e150).contains(&p),
                "{p:e}: {e}"
            ),
        }
        let m = timed("stability_margins", p, || stability_margins(&tf)).unwrap();
        assert!(
            m.gain_margin.is_infinite() && m.phase_margin.is_infinite(),
            "{p:e}: {m:?}"
        );
    }
}

#[test]
fn resonance_at_any_scale() {
    // p² / (s² + 2ζ p s + p²), ζ = 0.1, realised with entries of size p: peak
    // 1 / (2ζ sqrt(1 − ζ²)) at p sqrt(1 − 2ζ²); bandwidth p sqrt(y),
    // y = (1 − 2ζ²) + sqrt((1 − 2ζ²)² + L − 1)
    let z: f64 = 0.1;
    let k = 1.0 - 2.0 * z * z;
    let y = k + (k * k + l3() - 1.0).sqrt();
    for p in scales() {
        let ss = StateSpace::new(
            dmatrix![0.0, p; -p, -2.0 * z * p],
            dmatrix![0.0; p],
            dmatrix![1.0, 0.0],
            dmatrix![0.0],
        )
        .unwrap();
        close(
            timed("bandwidth", p, || bandwidth(&ss)).unwrap(),
            p * y.sqrt(),
            "bandwidth",
            p,
        );
        let peak = timed("peak_gain", p, || peak_gain(&ss)).unwrap();
        close(
            peak.value,
            1.0 / (2.0 * z * (1.0 - z * z).sqrt()),
            "peak",
            p,
        );
        close_to(
            peak.frequency,
            p * k.sqrt(),
            PEAK_FREQUENCY,
            "peak frequency",
            p,
        );
        let n = timed("nyquist", p, || nyquist(&ss)).unwrap();
        assert_eq!(n.closed_loop_unstable, 0, "{p:e}");
    }
}

#[test]
fn third_order_loop_margins_at_any_scale() {
    // L = 4 p³ / (s + p)³: phase crossover at √3 p with |L| = 4/8 (gain margin 2); gain
    // crossover where (1 + r²)^{3/2} = 4, r = sqrt(4^{2/3} − 1), phase margin 180° − 3 atan r
    let r = (4f64.powf(2.0 / 3.0) - 1.0).sqrt();
    let pm = 180.0 - 3.0 * r.atan().to_degrees();
    for p in scales() {
        let l = StateSpace::new(
            dmatrix![-p, 0.0, 0.0; p, -p, 0.0; 0.0, p, -p],
            dmatrix![p; 0.0; 0.0],
            dmatrix![0.0, 0.0, 4.0],
            dmatrix![0.0],
        )
        .unwrap();
        let m = timed("stability_margins", p, || stability_margins(&l)).unwrap();
        close(m.gain_margin, 2.0, "gain margin", p);
        close(m.phase_crossover, 3f64.sqrt() * p, "phase crossover", p);
        close(m.gain_crossover, r * p, "gain crossover", p);
        close(m.phase_margin, pm, "phase margin", p);
        assert_eq!(m.stable, Some(true), "{p:e}");
        let n = timed("nyquist", p, || nyquist(&l)).unwrap();
        assert_eq!(n.closed_loop_unstable, 0, "{p:e}");
        if p.abs().log10().abs() <= 100.0 {
            // p³ is representable: the transfer function too
            let tf =
                TransferFunction::new(&[4.0 * p * p * p], &[1.0, 3.0 * p, 3.0 * p * p, p * p * p])
                    .unwrap();
            let m = timed("stability_margins (tf)", p, || stability_margins(&tf)).unwrap();
            close(m.gain_margin, 2.0, "gain margin (tf)", p);
            close(m.phase_margin, pm, "phase margin (tf)", p);
        }
    }
}
