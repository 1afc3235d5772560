//! Schur forms for the matrix-equation solvers: nalgebra's real Schur form `A = Q T Qᵀ` with
//! its orthogonal `Q` (one retry after an orthogonal similarity), and the complex Schur form
//! `A = U S Uᴴ`, `S` upper triangular, made from it by one unitary rotation per 2×2 block
//! (the method of MATLAB's `rsf2csf`). The triangular form turns Lyapunov, Sylvester and Stein
//! equations into back substitutions with 1×1 blocks only.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::eigen::schur_budget;
use super::tolerance::SCHUR_CONVERGENCE;

/// `(Q, T)` with `A = Q T Qᵀ`, `Q` orthogonal and `T` quasi upper triangular (1×1 blocks for
/// real eigenvalues, 2×2 blocks only for complex pairs, the entries below them exactly 0).
///
/// Should nalgebra's iteration fail (it stalls on exact structures such as the nilpotent shift
/// matrix), it is retried once on `H A H` with the fixed Householder reflection
/// `H = I − 2 v vᵀ / vᵀv`, `v = (1, 2, …, n)`, and `Q = H Q'`. `None` if that fails too or an
/// entry is not finite.
pub(crate) fn real_schur(a: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    let n = a.nrows();
    if n == 0 {
        return Some((DMatrix::zeros(0, 0), DMatrix::zeros(0, 0)));
    }
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let budget = schur_budget(n);
    let attempt = |m: DMatrix<f64>| {
        nalgebra::linalg::Schur::try_new(m, SCHUR_CONVERGENCE, budget).map(|s| s.unpack())
    };
    let (q, t) = match attempt(a.clone()) {
        Some(qt) => qt,
        None => {
            let v = DVector::from_fn(n, |i, _| (i + 1) as f64);
            let h = DMatrix::identity(n, n) - &v * v.transpose() * (2.0 / v.norm_squared());
            let (q, t) = attempt(&h * a * &h)?;
            (h * q, t)
        }
    };
    (q.iter().chain(t.iter()).all(|v| v.is_finite())).then_some((q, t))
}

/// `(U, S)` with `A = U S Uᴴ`, `U` unitary and `S` upper triangular (complex), from the real
/// Schur form of [`real_schur`]: each 2×2 block with a complex pair is made triangular by the
/// rotation `G = [[c̄, s], [−s, c]]`, `c = (μ − t₂₂)/r`, `s = t₂₁/r`, `r = |(μ − t₂₂, t₂₁)|`,
/// `μ` one eigenvalue of the block. `None` as [`real_schur`].
pub(crate) fn complex_schur(a: &DMatrix<f64>) -> Option<(DMatrix<Complex64>, DMatrix<Complex64>)> {
    let (q, t) = real_schur(a)?;
    let n = t.nrows();
    let mut u = q.map(|v| Complex64::new(v, 0.0));
    let mut s = t.map(|v| Complex64::new(v, 0.0));
    for m in (1..n).rev() {
        let k = m - 1;
        if t[(m, k)] == 0.0 {
            continue;
        }
        let (a11, a12, a21, a22) = (t[(k, k)], t[(k, m)], t[(m, k)], t[(m, m)]);
        let half = 0.5 * (a11 - a22);
        let disc = half * half + a12 * a21;
        // complex pair: disc < 0 (nalgebra splits blocks with real eigenvalues); a block with
        // real eigenvalues is triangularised by the same rotation with a real μ
        let mu = if disc < 0.0 {
            Complex64::new(0.5 * (a11 + a22), (-disc).sqrt())
        } else {
            Complex64::new(0.5 * (a11 + a22) + disc.sqrt(), 0.0)
        };
        let x = mu - a22;
        let r = (x.norm_sqr() + a21 * a21).sqrt();
        let c = x / r;
        let sn = Complex64::new(a21 / r, 0.0);
        // rows k, m of S from column k on: G S
        for j in k..n {
            let (p, w) = (s[(k, j)], s[(m, j)]);
            s[(k, j)] = c.conj() * p + sn * w;
            s[(m, j)] = -sn * p + c * w;
        }
        // columns k, m of S (rows up to m) and of U: · Gᴴ, Gᴴ = [[c, −s], [s, c̄]]
        let rotate_cols = |x: &mut DMatrix<Complex64>, rows: usize| {
            for i in 0..rows {
                let (p, w) = (x[(i, k)], x[(i, m)]);
                x[(i, k)] = p * c + w * sn;
                x[(i, m)] = -p * sn + w * c.conj();
            }
        };
        rotate_cols(&mut s, m + 1);
        rotate_cols(&mut u, n);
        s[(m, k)] = Complex64::new(0.0, 0.0);
    }
    Some((u, s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    fn check(a: &DMatrix<f64>) {
        let (u, s) = complex_schur(a).unwrap();
        let n = a.nrows();
        let ac = a.map(|v| Complex64::new(v, 0.0));
        let back = &u * &s * u.adjoint();
        assert!(
            (back - &ac).norm() <= 1e-13 * a.norm().max(1.0),
            "A = U S U^H"
        );
        let eye = DMatrix::<Complex64>::identity(n, n);
        assert!((u.adjoint() * &u - eye).norm() <= 1e-13, "U unitary");
        for j in 0..n {
            for i in j + 1..n {
                assert_eq!(s[(i, j)], Complex64::new(0.0, 0.0), "S upper triangular");
            }
        }
    }

    #[test]
    fn complex_schur_of_rotations_and_nilpotent_shifts() {
        check(&dmatrix![0.0, 1.0; -4.0, -0.4]);
        check(&dmatrix![1.0, 2.0, 3.0; -2.0, 1.0, 0.5; 0.0, 0.3, -1.0]);
        // the shift matrix the unshifted iteration stalls on (realisation of 1/s^3)
        check(&dmatrix![0.0, 0.0, 0.0; 1.0, 0.0, 0.0; 0.0, 1.0, 0.0]);
        // a rotation block next to a real pole, then a second pair
        check(&dmatrix![
            -1.0, 3.0, 0.0, 1.0, 0.0;
            -3.0, -1.0, 2.0, 0.0, 0.0;
            0.0, 0.0, -0.5, 0.0, 1.0;
            0.0, 0.0, 0.0, -2.0, 5.0;
            0.0, 1.0, 0.0, -5.0, -2.0
        ]);
        assert!(complex_schur(&DMatrix::zeros(0, 0)).unwrap().0.is_empty());
    }
}
