//! The matrix sign function by the Newton iteration with determinantal scaling:
//! `Z ← (c Z + (c Z)⁻¹) / 2`, `c = |det Z|^{−1/N}` (R. Byers, *Solving the algebraic Riccati
//! equation with the matrix sign function*, Lin. Alg. Appl. 85, 1987; N. J. Higham, *Functions
//! of Matrices*, ch. 5). `sign(M)` has the eigenvalues ±1 of the signs of M's real parts and
//! M's invariant subspaces: `(I − sign M)/2` projects onto the stable one.

use nalgebra::{DMatrix, Dyn, FullPivLU};

use super::condition::well_conditioned;
use super::tolerance::{SIGN_CONVERGED, SIGN_MAX_ITERATIONS, SIGN_SCALING_OFF};

/// `sign(M)` and the number of iterations, or `None` when M has an eigenvalue on (or within
/// rounding of) the imaginary axis — an iterate becomes singular — or the iteration does not
/// settle within [`SIGN_MAX_ITERATIONS`].
pub(crate) fn matrix_sign(m: &DMatrix<f64>) -> Option<(DMatrix<f64>, usize)> {
    let n = m.nrows();
    if n == 0 {
        return Some((DMatrix::zeros(0, 0), 0));
    }
    let mut z = m.clone();
    let mut scaling = true;
    let mut settled = 0;
    for it in 1..=SIGN_MAX_ITERATIONS {
        let lu = FullPivLU::<f64, Dyn, Dyn>::new(z.clone());
        if !well_conditioned(&lu) {
            return None;
        }
        let inv = lu.try_inverse()?;
        let c = if scaling {
            // |det Z|^{-1/n} from the pivots, in logarithms (no overflow)
            let u = lu.u();
            let log_det: f64 = (0..n).map(|i| u[(i, i)].abs().ln()).sum();
            (-log_det / n as f64).exp()
        } else {
            1.0
        };
        let next = (&z * c + &inv / c) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if !z.iter().all(|v| v.is_finite()) {
            return None;
        }
        if change < SIGN_SCALING_OFF {
            scaling = false;
        }
        if change < SIGN_CONVERGED {
            // quadratic convergence: one more step takes the change to rounding
            settled += 1;
            if settled == 2 {
                return Some((z, it));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn sign_of_a_split_spectrum() {
        // eigenvalues −1, 2 and a pair 3 ± 4j: sign has eigenvalues −1, 1, 1, 1
        let t = dmatrix![1.0, 2.0, 0.0, 1.0; 0.0, 1.0, 1.0, 0.0; 1.0, 0.0, 1.0, 0.0; 0.0, 0.0, 1.0, 1.0];
        let d = dmatrix![-1.0, 5.0, 0.0, 0.0; 0.0, 2.0, 0.0, 0.0; 0.0, 0.0, 3.0, 4.0; 0.0, 0.0, -4.0, 3.0];
        let ti = t.clone().try_inverse().unwrap();
        let m = &t * d * &ti;
        let (s, it) = matrix_sign(&m).unwrap();
        assert!(it < 20);
        assert!(
            (&s * &s - DMatrix::identity(4, 4)).norm() < 1e-12,
            "sign² = I"
        );
        assert!(
            (&s * &m - &m * &s).norm() < 1e-11 * m.norm(),
            "commutes with M"
        );
        assert!((s.trace() - 2.0).abs() < 1e-12, "one −1 and three +1");
        // an eigenvalue on the imaginary axis has no sign
        assert!(matrix_sign(&dmatrix![0.0, 1.0; -1.0, 0.0]).is_none());
    }
}
