//! One-dimensional root finding and maximisation along the frequency axis: Brent's method for a
//! root in a bracket (Brent, *Algorithms for Minimization without Derivatives*, 1973, ch. 4,
//! `zeroin`), a bracket grown around a seed, and Brent's parabolic / golden-section search for
//! a maximum (ch. 5, `localmin`).
//!
//! Every crossover frequency, bandwidth and peak of the module is found by these from a bracket
//! or a seed — never read from a grid.

/// Iterations of [`brent_root`] at most: bisection alone halves a bracket of `[1e-300, 1e300]`
/// to `ε` relative in about 2 100 steps; Brent's method never needs more than a small multiple
/// of the bisection count and usually a dozen.
const ROOT_ITERATIONS: usize = 4_000;

/// Iterations of [`brent_max`] at most (golden-section steps shrink the bracket by 0.618; 500
/// of them shrink any bracket below rounding).
const MAX_ITERATIONS: usize = 500;

/// Relative steps tried, smallest first, by [`bracket_around`] to find a sign change around a
/// seed: a seed from a polynomial root is within `1e-10` of the root when the root is simple
/// and well conditioned, within `√ε ≈ 1e-8` when double; the larger steps catch seeds from a
/// grid.
const BRACKET_STEPS: [f64; 7] = [1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2];

/// A root of `f` in `[a, b]`, where `fa = f(a)` and `fb = f(b)` have opposite signs (or one is
/// zero), to within `4 ε |x|` (Brent's `zeroin` with `tol = 0`).
pub(crate) fn brent_root(f: impl Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..ROOT_ITERATIONS {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + f64::MIN_POSITIVE;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            // a pole inside the bracket: fall back to bisection of the part with a sign change
            return bisect(&f, a, c, fa, fc);
        }
    }
    b
}

/// Plain bisection of `[a, b]` (signs of `fa`, `fb` opposite), non-finite values counted with
/// the sign of the end they replace.
fn bisect(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64, fa: f64, _fb: f64) -> f64 {
    let sa = fa > 0.0;
    for _ in 0..ROOT_ITERATIONS {
        let m = 0.5 * (a + b);
        if m == a || m == b {
            break;
        }
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if (fm > 0.0) == sa || !fm.is_finite() {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// A bracket `(a, b, f(a), f(b))` with a sign change around the seed `x0 > 0`, from the
/// smallest relative step of [`BRACKET_STEPS`] that shows one, kept within `[lo, hi]`; `None`
/// if no step does (a root of even multiplicity, or a spurious seed).
pub(crate) fn bracket_around(
    f: &impl Fn(f64) -> f64,
    x0: f64,
    lo: f64,
    hi: f64,
) -> Option<(f64, f64, f64, f64)> {
    let f0 = f(x0);
    if f0 == 0.0 {
        return Some((x0, x0, 0.0, 0.0));
    }
    for step in BRACKET_STEPS {
        let a = (x0 * (1.0 - step)).max(lo);
        let b = (x0 * (1.0 + step)).min(hi);
        let (fa, fb) = (f(a), f(b));
        if fa.is_finite() && (fa > 0.0) != (f0 > 0.0) {
            return Some((a, x0, fa, f0));
        }
        if fb.is_finite() && (fb > 0.0) != (f0 > 0.0) {
            return Some((x0, b, f0, fb));
        }
    }
    None
}

/// The maximum of `f` on `[a, b]` found by Brent's parabolic interpolation / golden-section
/// search: `(x, f(x))`, `x` to about `√ε` relative (a smooth maximum is that flat), `f(x)` to
/// rounding. A unimodal `f` gives its maximum; otherwise a local one.
pub(crate) fn brent_max(f: impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let g = |x: f64| {
        let v = -f(x);
        if v.is_nan() { f64::INFINITY } else { v }
    };
    let golden = 0.5 * (3.0 - 5f64.sqrt());
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut x = a + golden * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = g(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let eps = f64::EPSILON.sqrt();
    for _ in 0..MAX_ITERATIONS {
        let m = 0.5 * (a + b);
        let tol = eps * x.abs() + 1e-300;
        let t2 = 2.0 * tol;
        if (x - m).abs() <= t2 - 0.5 * (b - a) {
            break;
        }
        let mut take_golden = true;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let r = e;
            e = d;
            if p.abs() < (0.5 * q * r).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < t2 || b - u < t2 {
                    d = tol.copysign(m - x);
                }
                take_golden = false;
            }
        }
        if take_golden {
            e = if x < m { b - x } else { a - x };
            d = golden * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else {
            x + tol.copysign(d)
        };
        let fu = g(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    (x, -fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_of_a_cubic_to_rounding() {
        // x^3 - 2: the root is 2^(1/3)
        let f = |x: f64| x * x * x - 2.0;
        let r = brent_root(f, 0.0, 2.0, f(0.0), f(2.0));
        assert!((r - 2f64.cbrt()).abs() <= 4.0 * f64::EPSILON);
    }

    #[test]
    fn bracket_and_maximum() {
        let f = |x: f64| (x - 3.0).ln();
        let (a, b, fa, fb) = bracket_around(&f, 4.0 * (1.0 + 1e-9), 3.5, 10.0).unwrap();
        assert!(a <= 4.0 && b >= 4.0 && fa * fb <= 0.0);
        // sin has its maximum at pi/2
        let (x, fx) = brent_max(f64::sin, 0.0, 3.0);
        assert!((x - std::f64::consts::FRAC_PI_2).abs() < 1e-7);
        assert!((fx - 1.0).abs() < 1e-15);
    }
}
