//! Roots of polynomials whose coefficients span a wide range: the scaling of the variable, the
//! evaluation that cannot overflow, the backward error of a root, and the Aberth–Ehrlich
//! iteration started from the Newton polygon (Bini, *Numer. Algorithms* 13, 1996: the
//! starting points of MPSolve).
//!
//! Coefficients are slices, highest power first.
//!
//! Prescaling by the largest coefficient alone makes the companion matrix of
//! `s³ + 1e32 s² + 1e32 s + 1e32` lose its roots `−½ ± 0.87j` next to `−1e32`: its eigenvalues
//! are good to `ε · 1e32` absolute. The variable is scaled first (`s = σ t`, σ the power of
//! two near the geometric mean of the roots' magnitudes, exact), every root is judged by its
//! backward error `|p(r)| / Σ |c_k| |r|^k`, and roots the companion matrix gets wrong are
//! found by Aberth's iteration from starting points on circles whose radii the Newton polygon
//! of `log |c_k|` gives — one circle per group of roots of one magnitude.

use num_complex::Complex64;

use super::conjugate::symmetrize_conjugates;
#[cfg(test)]
use super::roots::horner;
use super::tolerance::{DD_REAL_ROOT, REFINE_ISOLATION, REFINE_NOISE, rounding_bound};

/// Iterations of the f64 Aberth method at most (it converges cubically once the roots are
/// separated; the Newton polygon's circles take it there in tens of iterations).
const ABERTH_ITERATIONS: usize = 500;

/// Bini's rotation of the starting circle of each group of roots (rad): keeps the starting
/// points of different circles off each other's rays.
const CIRCLE_ROTATION: f64 = 0.7;

/// `a / b` by Smith's algorithm (*CACM* 5, 1962): no overflow or underflow of `|b|²`, which
/// num-complex's division forms (`1 / z` is 0 for `|z| > 1.3e154` there).
pub(crate) fn cdiv(a: Complex64, b: Complex64) -> Complex64 {
    if b.re.abs() >= b.im.abs() {
        let r = b.im / b.re;
        let den = b.re + b.im * r;
        Complex64::new((a.re + a.im * r) / den, (a.im - a.re * r) / den)
    } else {
        let r = b.re / b.im;
        let den = b.re * r + b.im;
        Complex64::new((a.re * r + a.im) / den, (a.im * r - a.re) / den)
    }
}

/// `1 / b` ([`cdiv`]).
pub(crate) fn cinv(b: Complex64) -> Complex64 {
    cdiv(Complex64::new(1.0, 0.0), b)
}

/// `x · 2^k` without overflow of `2^k` itself (in steps of at most `2^1000`, all of the
/// sign of `k`, so an intermediate value lies between `x` and the result).
pub(crate) fn ldexp(mut x: f64, mut k: i64) -> f64 {
    while k != 0 {
        let step = k.clamp(-1000, 1000);
        x *= 2f64.powi(step as i32);
        k -= step;
    }
    x
}

/// The variable scaled: `q(t) = p(2^e t) · 2^{−E}` (coefficients highest power first) with
/// `2^e` near the geometric mean `|c_n / c_0|^{1/n}` of the roots' magnitudes and `2^{−E}`
/// bringing the largest coefficient to `[1, 2)`; the roots of `p` are `2^e` times those of
/// `q`. `p` has finite coefficients, `p[0] ≠ 0`, `p[n] ≠ 0`, degree ≥ 1. Coefficients below
/// the range of f64 after the scaling become 0 (they are below `2^-1074` of the largest).
pub(crate) fn scale_variable(p: &[f64]) -> (Vec<f64>, i64) {
    let n = p.len() - 1;
    let lg = |v: f64| v.abs().log2();
    let e = ((lg(p[n]) - lg(p[0])) / n as f64).round() as i64;
    let big = p
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(k, v)| lg(*v).floor() as i64 + e * (n - k) as i64)
        .max()
        .unwrap_or(0);
    let q = p
        .iter()
        .enumerate()
        .map(|(k, &v)| ldexp(v, e * (n - k) as i64 - big))
        .collect();
    (q, e)
}

/// `q(z) / q'(z)` and the backward error `|q(z)| / Σ |q_k| |z|^{n−k}` of `z` as a root, by
/// Horner's rule for `|z| ≤ 1` and on the reversed polynomial `t^n q(1/t)` beyond (so neither
/// overflows when the coefficients are about 1).
pub(crate) fn newton_ratio(q: &[f64], z: Complex64) -> (Complex64, f64) {
    let n = q.len() - 1;
    let zero = Complex64::new(0.0, 0.0);
    if z.norm() <= 1.0 {
        let (mut f, mut df, mut fa) = (zero, zero, 0.0);
        let za = z.norm();
        for &c in q {
            df = df * z + f;
            f = f * z + c;
            fa = fa * za + c.abs();
        }
        (cdiv(f, df), f.norm() / fa)
    } else {
        // r(w) = Σ q_k w^k, w = 1/z: q(z) = z^n r(w), q/q' = z / (n − w r'(w) / r(w))
        let w = cinv(z);
        let wa = w.norm();
        let (mut r, mut dr, mut ra) = (zero, zero, 0.0);
        for &c in q.iter().rev() {
            dr = dr * w + r;
            r = r * w + c;
            ra = ra * wa + c.abs();
        }
        (cdiv(z, n as f64 - w * cdiv(dr, r)), r.norm() / ra)
    }
}

/// Backward error of `z` as a root of `q` (see [`newton_ratio`]).
pub(crate) fn backward_error(q: &[f64], z: Complex64) -> f64 {
    newton_ratio(q, z).1
}

/// Starting points of Aberth's iteration: for each edge of the upper convex hull of the
/// points `(k, log2 |c_k|)` (`c_k` the coefficient of `t^k`) from `k1` to `k2`, `k2 − k1`
/// points on the circle of radius `(|c_{k1}| / |c_{k2}|)^{1/(k2 − k1)}`, evenly spaced and
/// rotated by [`CIRCLE_ROTATION`] per circle.
fn newton_polygon_starts(q: &[f64]) -> Vec<Complex64> {
    let n = q.len() - 1;
    // (power, log2 |coefficient|) of the non-zero coefficients, lowest power first
    let pts: Vec<(usize, f64)> = (0..=n)
        .filter(|&k| q[n - k] != 0.0)
        .map(|k| (k, q[n - k].abs().log2()))
        .collect();
    let mut hull: Vec<(usize, f64)> = Vec::with_capacity(pts.len());
    for &p in &pts {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            // b lies on or below the segment from a to p: not on the upper hull
            let cross =
                (b.0 as f64 - a.0 as f64) * (p.1 - a.1) - (b.1 - a.1) * (p.0 as f64 - a.0 as f64);
            if cross >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    let mut out = Vec::with_capacity(n);
    for (circle, w) in hull.windows(2).enumerate() {
        let ((k1, l1), (k2, l2)) = (w[0], w[1]);
        let m = k2 - k1;
        let radius = 2f64.powf((l1 - l2) / m as f64);
        for j in 0..m {
            let angle = std::f64::consts::TAU * j as f64 / m as f64
                + CIRCLE_ROTATION * circle as f64
                + std::f64::consts::FRAC_PI_2 / n as f64;
            out.push(Complex64::from_polar(radius, angle));
        }
    }
    out
}

/// Roots of `q` (highest power first, `q[0] ≠ 0`, `q[n] ≠ 0`, degree ≥ 1, coefficients of
/// about 1 at most) by Aberth's iteration from the Newton polygon, each root stopped once its
/// correction is below rounding or its backward error below `accept`. Real roots are made
/// exactly real when their real part alone is a root to within `accept`; conjugate pairs
/// exactly conjugate. Returns the roots and the worst backward error.
pub(crate) fn aberth(q: &[f64], accept: f64) -> (Vec<Complex64>, f64) {
    let n = q.len() - 1;
    let mut z = newton_polygon_starts(q);
    let mut done = vec![false; n];
    for _ in 0..ABERTH_ITERATIONS {
        let mut all = true;
        for i in 0..n {
            if done[i] {
                continue;
            }
            let (ratio, eta) = newton_ratio(q, z[i]);
            if eta <= accept || !(ratio.re.is_finite() && ratio.im.is_finite()) {
                done[i] = true;
                continue;
            }
            let mut sum = Complex64::new(0.0, 0.0);
            for (j, zj) in z.iter().enumerate() {
                if j != i {
                    sum += cinv(z[i] - zj);
                }
            }
            let w = cdiv(ratio, 1.0 - ratio * sum);
            if !(w.re.is_finite() && w.im.is_finite()) {
                done[i] = true;
                continue;
            }
            z[i] -= w;
            if w.norm() <= f64::EPSILON * z[i].norm() {
                done[i] = true;
            } else {
                all = false;
            }
        }
        if all {
            break;
        }
    }
    finish(q, &mut z, accept);
    let worst = z.iter().map(|r| backward_error(q, *r)).fold(0.0, f64::max);
    (z, worst)
}

/// Real roots exactly real (an imaginary part within [`DD_REAL_ROOT`] of the magnitude, with
/// the real part alone a root to within `accept`), conjugate pairs exactly conjugate.
fn finish(q: &[f64], z: &mut [Complex64], accept: f64) {
    for r in z.iter_mut() {
        if r.im != 0.0
            && r.im.abs() <= DD_REAL_ROOT * r.norm()
            && backward_error(q, Complex64::new(r.re, 0.0)) <= accept
        {
            *r = Complex64::new(r.re, 0.0);
        }
    }
    symmetrize_conjugates(z);
}

/// Newton steps on `q` from `z` (with [`newton_ratio`], no overflow), each kept only if it
/// lowers the backward error; at most `steps`. None when the first step is not below
/// [`REFINE_ISOLATION`] of `gap`, the distance from `z` to the nearest other root: `z` is then
/// a member of a cluster (a multiple root split by rounding) and Newton would bias it.
///
/// The polished root is reverted when it moved by less than its error radius
/// `c n ε Σ |q_k| |z|^{n−k} / |q'(z)|` (the rounding bound of Horner's rule) and that radius
/// is above [`REFINE_NOISE`] of its magnitude: the move is then noise of the evaluation, which
/// would break the backward stability of the set of companion eigenvalues (clustered roots of
/// a badly conditioned polynomial).
pub(crate) fn polish(q: &[f64], mut z: Complex64, steps: usize, gap: f64) -> Complex64 {
    let z0 = z;
    let (mut ratio, mut eta) = newton_ratio(q, z);
    if ratio.norm() >= REFINE_ISOLATION * gap {
        return z;
    }
    for _ in 0..steps {
        if eta == 0.0 || !(ratio.re.is_finite() && ratio.im.is_finite()) {
            break;
        }
        let cand = z - ratio;
        let (r2, e2) = newton_ratio(q, cand);
        if e2 < eta {
            z = cand;
            ratio = r2;
            eta = e2;
        } else {
            break;
        }
    }
    let radius = if eta > 0.0 {
        rounding_bound(2 * q.len(), ratio.norm() / eta)
    } else {
        0.0
    };
    if (z - z0).norm() <= radius && radius > REFINE_NOISE * z0.norm() {
        z0
    } else {
        z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn division_without_overflow() {
        let z = Complex64::new(3e200, 4e200);
        let w = cinv(z);
        assert!(
            (w - Complex64::new(1.2e-201, -1.6e-201)).norm() < 1e-216,
            "{w}"
        );
        assert_eq!(1.0 / z, Complex64::new(0.0, -0.0)); // num-complex's
        let q = cdiv(Complex64::new(1e-300, 0.0), Complex64::new(0.0, 1e-300));
        assert_eq!(q, Complex64::new(0.0, -1.0));
    }

    #[test]
    fn variable_scaling_is_exact_in_powers_of_two() {
        let (q, e) = scale_variable(&[1.0, 0.0, 0.0, 8.0]);
        assert_eq!(e, 1); // |8 / 1|^(1/3) = 2
        assert_eq!(q, vec![1.0, 0.0, 0.0, 1.0]);
        assert_eq!(ldexp(1.0, 2000), f64::INFINITY);
        assert_eq!(ldexp(2f64.powi(-1000), 2000), 2f64.powi(1000));
        assert_eq!(horner(&[1.0, 2.0], Complex64::new(1.0, 0.0)).re, 3.0);
    }

    #[test]
    fn newton_polygon_finds_the_magnitudes() {
        // t³ + 1e32 t² + 1e32 t + 1e32 ≈ (t + 1e32)(t² + t + 1)
        let s = newton_polygon_starts(&[1.0, 1e32, 1e32, 1e32]);
        let mut m: Vec<f64> = s.iter().map(|z| z.norm()).collect();
        m.sort_by(f64::total_cmp);
        assert!(
            (m[0] - 1.0).abs() < 1e-12 && (m[1] - 1.0).abs() < 1e-12,
            "{m:?}"
        );
        assert!((m[2] / 1e32 - 1.0).abs() < 1e-12, "{m:?}");
    }

    #[test]
    fn aberth_on_a_wide_cubic() {
        let q = [1.0, 1e32, 1e32, 1e32];
        let (z, worst) = aberth(&q, 1e-14);
        assert!(worst < 1e-15, "{worst:e} {z:?}");
        assert!(z.iter().any(|r| ((r.re + 1e32) / 1e32).abs() < 1e-15));
        assert!(
            z.iter()
                .any(|r| (r - Complex64::new(-0.5, 0.75f64.sqrt())).norm() < 1e-15)
        );
    }
}
