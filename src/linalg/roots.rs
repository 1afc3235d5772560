//! Roots of real polynomials given by their coefficients: closed forms for degrees 1 and 2,
//! eigenvalues of the companion matrix polished by Newton steps above, and a double-double
//! Aberth iteration for roots that must be accurate to a few ulp at high degree.
//!
//! Coefficients are slices, highest power first, as in [`Poly`](crate::poly::Poly), except for
//! the double-double ones (lowest power first, as the Padé recurrences produce them).

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::conjugate::{pair_conjugates, symmetrize_conjugates};
use super::dd::Dd;
use super::eigen::schur_eigenvalues;
use super::tolerance::{
    ABERTH_ACCEPTED, ABERTH_CONVERGED, DD_REAL_ROOT, DISTINCT_ROOTS, ROOT_BACKWARD_ERROR,
};
use super::wide::{aberth, backward_error, ldexp, polish, scale_variable};
use crate::error::{Error, Result, check_finite};

/// Beyond `1e150` (or below `1e-150`) `b² − 4c` of a quadratic over- or underflows, and
/// [`quadratic_roots`] rescales first (`√f64::MAX ≈ 1.3e154`).
const QUADRATIC_RANGE: f64 = 1e150;

/// Newton steps polishing each companion eigenvalue (each kept only if it reduces its backward
/// error):
/// one or two take a backward-stable eigenvalue to the root's own conditioning; a third is
/// a margin.
const POLISH_STEPS: usize = 3;

/// Iterations of the Aberth method at most; it converges cubically from the companion
/// eigenvalues, in a handful of iterations.
const ABERTH_ITERATIONS: usize = 500;

/// The Aberth iteration's starting points are rotated apart by `1e-3 (k + 1) / n` rad, so that
/// no two of them coincide (a double eigenvalue would stall the iteration).
const ABERTH_START_ROTATION: f64 = 1e-3;

/// `c[0] z^n + … + c[n]` (Horner's scheme).
pub(crate) fn horner(c: &[f64], z: Complex64) -> Complex64 {
    c.iter()
        .fold(Complex64::new(0.0, 0.0), |acc, &c| acc * z + c)
}

/// The coefficients of the derivative of `c[0] s^n + … + c[n]` (empty for a constant).
pub(crate) fn derivative(c: &[f64]) -> Vec<f64> {
    let n = c.len().saturating_sub(1);
    c[..n]
        .iter()
        .enumerate()
        .map(|(i, &c)| c * (n - i) as f64)
        .collect()
}

/// Roots of `c[0] s^n + … + c[n]` (finite, `c[0] ≠ 0`), each with its multiplicity, complex
/// roots in conjugate pairs, each with a small backward error.
///
/// Roots at the origin (trailing zero coefficients) are taken out exactly. The rest:
/// * degree 1: `−c1 / c0`;
/// * degree ≥ 2: the variable is scaled first, `s = σ t` with σ a power of two near the
///   geometric mean of the roots' magnitudes, and the coefficients by a power of two (both
///   exact, [`scale_variable`](super::wide::scale_variable)); degree 2 by the closed form
///   ([`quadratic_roots`]); higher degrees by the eigenvalues of the companion matrix
///   (balanced, real Schur form, refined on its characteristic function), each polished by
///   Newton steps on the polynomial and made exactly conjugate again. When a root's backward
///   error `|p(r)| / Σ |c_k| |r|^k` exceeds [`ROOT_BACKWARD_ERROR`] — a companion matrix
///   loses the small roots next to a large one — all roots come from Aberth's iteration
///   started on the circles of the Newton polygon ([`aberth`]).
///
/// # Errors
/// [`Error::Invalid`] for the zero polynomial and when a root lies beyond the range of f64
/// (`what()` names the polynomial in the message); [`Error::NotConverged`] if no method gives
/// every root a backward error within [`ROOT_BACKWARD_ERROR`].
pub(crate) fn roots(c: &[f64], what: impl FnOnce() -> String) -> Result<Vec<Complex64>> {
    let k0 = c.iter().rev().take_while(|&&v| v == 0.0).count();
    if k0 == c.len() {
        return Err(Error::Invalid {
            what: "the zero polynomial has no finite set of roots".into(),
        });
    }
    let mut roots = vec![Complex64::new(0.0, 0.0); k0];
    let rest = &c[..c.len() - k0];
    let n = rest.len() - 1;
    let beyond = |what: String| Error::Invalid {
        what: format!("roots of {what}: a root lies beyond the range of f64"),
    };
    match n {
        0 => {}
        1 => {
            let r = -rest[1] / rest[0];
            if !r.is_finite() {
                return Err(beyond(what()));
            }
            roots.push(Complex64::new(r, 0.0));
        }
        _ => {
            let (q, e) = scale_variable(rest);
            if q[0] == 0.0 || q[n] == 0.0 {
                return Err(beyond(what()));
            }
            let scaled = if n == 2 {
                let (b, c) = (q[1] / q[0], q[2] / q[0]);
                if !(b.is_finite() && c.is_finite()) {
                    return Err(beyond(what()));
                }
                quadratic_roots(b, c).to_vec()
            } else {
                scaled_roots(&q, n)?
            };
            for z in scaled {
                let r = Complex64::new(ldexp(z.re, e), ldexp(z.im, e));
                if !(r.re.is_finite() && r.im.is_finite()) {
                    return Err(beyond(what()));
                }
                roots.push(r);
            }
        }
    }
    Ok(roots)
}

/// Roots of the scaled polynomial `q` of degree `n ≥ 3` (see [`roots`]).
fn scaled_roots(q: &[f64], n: usize) -> Result<Vec<Complex64>> {
    let accept = ROOT_BACKWARD_ERROR * (n + 1) as f64;
    let lead = q[0];
    let p: Vec<f64> = q.iter().map(|v| v / lead).collect();
    if p.iter().all(|v| v.is_finite()) {
        let mut comp = DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            comp[(0, j)] = -p[j + 1];
        }
        for i in 1..n {
            comp[(i, i - 1)] = 1.0;
        }
        if let Some(eig) = schur_eigenvalues(comp) {
            let gap = |i: usize| {
                eig.iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, o)| (o - eig[i]).norm())
                    .fold(f64::INFINITY, f64::min)
            };
            let mut r: Vec<Complex64> = eig
                .iter()
                .enumerate()
                .map(|(i, z)| polish(q, *z, POLISH_STEPS, gap(i)))
                .collect();
            // polishing may break exact conjugacy; restore it
            symmetrize_conjugates(&mut r);
            let worst = r.iter().map(|z| backward_error(q, *z)).fold(0.0, f64::max);
            if worst <= accept && r.len() == n {
                return Ok(r);
            }
        }
    }
    let (r, worst) = aberth(q, accept);
    if worst > accept {
        return Err(Error::NotConverged {
            what: format!("roots of a degree-{n} polynomial (companion matrix, then Aberth)"),
            iterations: 0,
            residual: worst,
        });
    }
    Ok(r)
}

/// Roots of s^2 + b s + c without cancellation (and without overflow: b and c are scaled by
/// a power of two `σ ≈ max(|b|, √|c|)` first, the roots scaled back).
pub(crate) fn quadratic_roots(b: f64, c: f64) -> [Complex64; 2] {
    let big = b.abs().max(c.abs().sqrt());
    if big > QUADRATIC_RANGE || (big < 1.0 / QUADRATIC_RANGE && big > 0.0) {
        let sigma = super::balance::power_of_two_below(big);
        let r = quadratic_roots(b / sigma, c / sigma / sigma);
        let (r0, r1) = (r[0] * sigma, r[1] * sigma);
        if r0.im == 0.0 && r1.im == 0.0 {
            // the smaller real root from the product c (c / sigma^2 may have underflowed)
            let (large, _) = if r0.norm() >= r1.norm() {
                (r0, r1)
            } else {
                (r1, r0)
            };
            if large.re != 0.0 {
                return [large, Complex64::new(c / large.re, 0.0)];
            }
        }
        return [r0, r1];
    }
    let disc = b * b - 4.0 * c;
    if disc >= 0.0 {
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        if q == 0.0 {
            // b = 0 and c = 0
            return [Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0)];
        }
        let (r1, r2) = (q, c / q);
        [Complex64::new(r1, 0.0), Complex64::new(r2, 0.0)]
    } else {
        let re = -0.5 * b;
        let im = 0.5 * (-disc).sqrt();
        [Complex64::new(re, im), Complex64::new(re, -im)]
    }
}

/// Roots of `Σ c_k z^k` (c lowest power first, double-double, `c[n] ≠ 0`) by the
/// Aberth–Ehrlich simultaneous iteration, the residual evaluated in double-double: started
/// from the companion eigenvalues (slightly rotated apart, so that no two coincide), it
/// converges to roots accurate to a few ulp up to order 25 (where the f64 eigenvalues alone
/// lose 7 digits at order 20); the double-double residual itself limits it beyond (about 1e-10
/// at order 30, still accepted; not at all by order 35, an error).
///
/// Real roots are returned first (exactly real), then each complex root with its conjugate.
///
/// # Errors
/// [`Error::NonFinite`] for non-finite coefficients; [`Error::NotConverged`] (naming the
/// polynomial as "roots of a degree-n `what`") if the iteration does not settle on distinct
/// roots that come in conjugate pairs.
pub(crate) fn roots_dd(c: &[Dd], what: &str) -> Result<Vec<Complex64>> {
    let n = c.len() - 1;
    let hi: Vec<f64> = c.iter().rev().map(|v| v.to_f64()).collect();
    check_finite("polynomial coefficients", &hi)?;
    let dp = derivative(&hi);
    let scale = (hi[n] / hi[0]).abs().powf(1.0 / n as f64);
    let start = if hi[0] != 0.0 {
        roots(&hi, String::new).ok()
    } else {
        None
    };
    let mut z: Vec<Complex64> = match start {
        Some(r) if r.len() == n && r.iter().all(|v| v.re.is_finite() && v.im.is_finite()) => r,
        _ => (0..n)
            .map(|k| {
                Complex64::from_polar(
                    scale,
                    std::f64::consts::PI * (k as f64 + 0.5) / n as f64 + 0.5,
                )
            })
            .collect(),
    };
    for (k, v) in z.iter_mut().enumerate() {
        *v *= Complex64::from_polar(1.0, ABERTH_START_ROTATION * (k as f64 + 1.0) / n as f64);
    }
    let mut iterations = 0;
    let mut worst = f64::INFINITY;
    while iterations < ABERTH_ITERATIONS {
        iterations += 1;
        worst = 0.0;
        for i in 0..n {
            let (re, im) = horner_dd(c, z[i]);
            let d = horner(&dp, z[i]);
            let ratio = Complex64::new(re, im) / d;
            let mut sum = Complex64::new(0.0, 0.0);
            for (j, zj) in z.iter().enumerate() {
                if j != i {
                    sum += 1.0 / (z[i] - zj);
                }
            }
            let w = ratio / (1.0 - ratio * sum);
            if w.re.is_finite() && w.im.is_finite() {
                z[i] -= w;
                worst = worst.max(w.norm() / z[i].norm());
            }
        }
        if worst <= ABERTH_CONVERGED {
            break;
        }
    }
    // real roots exactly real, each upper root with its conjugate partner
    let conj = pair_conjugates(&z, |v| v.im.abs() <= DD_REAL_ROOT * v.norm());
    let mut out: Vec<Complex64> = conj
        .reals
        .iter()
        .map(|&i| Complex64::new(z[i].re, 0.0))
        .collect();
    for &(i, _) in &conj.pairs {
        out.push(z[i]);
        out.push(z[i].conj());
    }
    let distinct = out.iter().enumerate().all(|(i, a)| {
        out[i + 1..]
            .iter()
            .all(|b| (a - b).norm() > DISTINCT_ROOTS * a.norm().max(b.norm()))
    });
    if worst > ABERTH_ACCEPTED || !conj.unpaired.is_empty() || out.len() != n || !distinct {
        return Err(Error::NotConverged {
            what: format!("roots of a degree-{n} {what} (Aberth iteration)"),
            iterations,
            residual: worst,
        });
    }
    Ok(out)
}

/// `Σ c_k z^k` for c in double-double (lowest power first), z in f64, returned rounded.
fn horner_dd(c: &[Dd], z: Complex64) -> (f64, f64) {
    let (mut re, mut im) = (Dd::new(0.0), Dd::new(0.0));
    for ck in c.iter().rev() {
        let nre = re.mul_f(z.re).sub(im.mul_f(z.im)).add(*ck);
        let nim = re.mul_f(z.im).add(im.mul_f(z.re));
        re = nre;
        im = nim;
    }
    (re.to_f64(), im.to_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn companion_roots_are_polished_and_conjugate() {
        // (s + 1)(s² + 2 s + 5)(s − 3) = s⁴ − 2 s² − 16 s − 15
        let c = [1.0, 0.0, -2.0, -16.0, -15.0];
        let mut r = roots(&c, String::new).unwrap();
        r.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        let want = [
            Complex64::new(-1.0, -2.0),
            Complex64::new(-1.0, 0.0),
            Complex64::new(-1.0, 2.0),
            Complex64::new(3.0, 0.0),
        ];
        for (got, want) in r.iter().zip(want) {
            assert!((got - want).norm() < 1e-14, "{got} vs {want}");
        }
        assert_eq!(r[0], r[2].conj());
    }

    #[test]
    fn double_double_roots_of_a_cubic() {
        // (z + 1)(z² + z + 1) = z³ + 2 z² + 2 z + 1, lowest power first
        let c: Vec<Dd> = [1.0, 2.0, 2.0, 1.0].iter().map(|&v| Dd::new(v)).collect();
        let r = roots_dd(&c, "cubic").unwrap();
        assert_eq!(r[0], Complex64::new(-1.0, 0.0));
        let s3 = 3f64.sqrt() / 2.0;
        assert!((r[1] - Complex64::new(-0.5, s3)).norm() < 1e-15, "{}", r[1]);
        assert_eq!(r[2], r[1].conj());
    }
}
