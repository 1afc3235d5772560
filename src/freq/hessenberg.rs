//! Fast evaluation of `G(s) = C (sI − A)⁻¹ B + D` at many points: the realisation is balanced
//! and reduced once to upper Hessenberg form `H = Qᵀ A Q` (an orthogonal similarity, the same
//! transfer function), after which each point costs one Gaussian elimination of the Hessenberg
//! matrix `sI − H` with partial pivoting between neighbouring rows, `O(n²)` instead of the
//! `O(n³)` of a full LU (Laub, "Efficient multivariable frequency response computations", IEEE
//! Trans. Automatic Control 26(2), 1981 — the method of SLICOT's `tb05ad`). Root finding
//! evaluates a response thousands of times; this is what it evaluates.

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::ss::StateSpace;

/// A realisation in upper Hessenberg form (see the [module docs](self)).
#[derive(Debug, Clone)]
pub(crate) struct Hessenberg {
    n: usize,
    /// `H`, row-major, entries below the first subdiagonal zero.
    h: Vec<f64>,
    /// `Qᵀ B` (n×m), column-major.
    b: DMatrix<f64>,
    /// `C Q` (p×n).
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

impl Hessenberg {
    /// The Hessenberg form of a (balanced) realisation.
    pub(crate) fn of(g: &StateSpace) -> Hessenberg {
        let n = g.n_states();
        if n == 0 {
            return Hessenberg {
                n,
                h: vec![],
                b: g.b().clone(),
                c: g.c().clone(),
                d: g.d().clone(),
            };
        }
        let (q, hm) = nalgebra::linalg::Hessenberg::new(g.a().clone()).unpack();
        let mut h = vec![0.0; n * n];
        for i in 0..n {
            for j in i.saturating_sub(1)..n {
                h[i * n + j] = hm[(i, j)];
            }
        }
        Hessenberg {
            n,
            h,
            b: q.transpose() * g.b(),
            c: g.c() * &q,
            d: g.d().clone(),
        }
    }

    /// `G(s)` (outputs × inputs); infinite entries where `sI − H` is singular (a pole).
    pub(crate) fn eval(&self, s: Complex64) -> DMatrix<Complex64> {
        let (p, m) = (self.d.nrows(), self.d.ncols());
        let mut g = self.d.map(|v| Complex64::new(v, 0.0));
        let n = self.n;
        if n == 0 {
            return g;
        }
        let mut a: Vec<Complex64> = self.h.iter().map(|&v| Complex64::new(-v, 0.0)).collect();
        for i in 0..n {
            a[i * n + i] += s;
        }
        let mut x: Vec<Complex64> = (0..n * m)
            .map(|k| Complex64::new(self.b[(k / m, k % m)], 0.0))
            .collect();
        // elimination of the subdiagonal, rows k and k + 1 swapped when that pivots better
        for k in 0..n.saturating_sub(1) {
            if a[(k + 1) * n + k].norm() > a[k * n + k].norm() {
                for j in k..n {
                    a.swap(k * n + j, (k + 1) * n + j);
                }
                for j in 0..m {
                    x.swap(k * m + j, (k + 1) * m + j);
                }
            }
            let piv = a[k * n + k];
            if piv.norm() == 0.0 {
                return infinite(p, m);
            }
            let l = cdiv(a[(k + 1) * n + k], piv);
            if l.norm() != 0.0 {
                for j in k..n {
                    let v = a[k * n + j];
                    a[(k + 1) * n + j] -= l * v;
                }
                for j in 0..m {
                    let v = x[k * m + j];
                    x[(k + 1) * m + j] -= l * v;
                }
            }
        }
        for k in (0..n).rev() {
            let piv = a[k * n + k];
            if piv.norm() == 0.0 {
                return infinite(p, m);
            }
            for j in 0..m {
                let mut v = x[k * m + j];
                for i in k + 1..n {
                    v -= a[k * n + i] * x[i * m + j];
                }
                x[k * m + j] = cdiv(v, piv);
            }
        }
        for o in 0..p {
            for j in 0..m {
                let mut v = g[(o, j)];
                for k in 0..n {
                    v += x[k * m + j] * self.c[(o, k)];
                }
                g[(o, j)] = v;
            }
        }
        g
    }
}

/// `a / b` by Smith's algorithm (Comm. ACM 5(8), 1962): scaled by the larger part of `b`, so
/// it neither overflows nor underflows where the quotient is representable (the textbook
/// formula divides by `|b|²`, infinite for `|b| > 1e154`).
pub(crate) fn cdiv(a: Complex64, b: Complex64) -> Complex64 {
    if b.re.abs() >= b.im.abs() {
        if b.re == 0.0 {
            return a / b;
        }
        let r = b.im / b.re;
        let den = b.re + b.im * r;
        Complex64::new((a.re + a.im * r) / den, (a.im - a.re * r) / den)
    } else {
        let r = b.re / b.im;
        let den = b.im + b.re * r;
        Complex64::new((a.re * r + a.im) / den, (a.im * r - a.re) / den)
    }
}

fn infinite(p: usize, m: usize) -> DMatrix<Complex64> {
    DMatrix::from_element(p, m, Complex64::new(f64::INFINITY, 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn same_response_as_the_full_solve() {
        let a = dmatrix![-1.0, 2.0, 0.5, 0.0; -3.0, -0.5, 1.0, 2.0; 0.2, 0.0, -4.0, 1.0; 1.0, 1.0, 0.0, -2.0];
        let b = dmatrix![1.0, 0.0; 0.0, 2.0; 1.0, -1.0; 0.5, 0.0];
        let c = dmatrix![1.0, 0.0, 2.0, 0.0; 0.0, 1.0, 0.0, -1.0; 1.0, 1.0, 1.0, 1.0];
        let d = dmatrix![0.0, 1.0; 0.5, 0.0; 0.0, 0.0];
        let g = StateSpace::new(a, b, c, d).unwrap();
        let h = Hessenberg::of(&g);
        for w in [0.0, 0.3, 1.0, 7.0, 1e3] {
            let s = Complex64::new(0.0, w);
            let (x, y) = (h.eval(s), g.eval(s));
            assert!((&x - &y).norm() <= 1e-14 * y.norm(), "w = {w}");
        }
    }
}
