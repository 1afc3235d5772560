//! The H2 norm from the controllability Gramian: `‖G‖₂² = trace(C P Cᵀ)`,
//! `A P + P Aᵀ + B Bᵀ = 0`.
//!
//! The Lyapunov equation is solved here by a small private Bartels–Stewart solver (real Schur
//! form `A = Q T Qᵀ`, then `T X + X Tᵀ = −Qᵀ B Bᵀ Q` block by block from the bottom right, each
//! 1×1 or 2×2 block a Sylvester equation of at most four unknowns), until the crate's structure
//! module (Gramians, Lyapunov and Riccati solvers) provides one.

use nalgebra::DMatrix;

use super::FrequencyDomain;
use crate::error::{Error, Result};
use crate::linalg::eigen::schur_budget;
use crate::linalg::tolerance::SCHUR_CONVERGENCE;
use crate::ss::StateSpace;

/// A subdiagonal entry of the real Schur form below `ε (|t_ii| + |t_{i+1,i+1}|)` is zero (the
/// Schur iteration's own deflation criterion, [`SCHUR_CONVERGENCE`]): the block there is 1×1.
const DEFLATED: f64 = SCHUR_CONVERGENCE;

/// The H2 norm `‖G‖₂ = √(trace(C P Cᵀ))` of a continuous-time model, P the controllability
/// Gramian; `∞` for an unstable model (a pole with `Re p ≥ 0`, hidden modes included, as
/// python-control) or one with a direct feedthrough `D ≠ 0`. python-control `norm(sys, 2)`,
/// MATLAB `norm(sys, 2)`.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::h2_norm;
/// // 1 / (s + a): ‖G‖₂² = 1 / (2a)
/// let g = TransferFunction::new(&[1.0], &[1.0, 4.0])?;
/// assert!((h2_norm(&g)? - (1.0f64 / 8.0).sqrt()).abs() < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::Invalid`] for a model with delays (not supported); [`Error::Improper`] for an
/// improper transfer function; [`Error::NotConverged`] if the Schur form of A cannot be
/// computed.
pub fn h2_norm<M: FrequencyDomain + ?Sized>(sys: &M) -> Result<f64> {
    let model = sys.freq_model()?;
    let Some(ss) = model.state_space()? else {
        return Err(Error::Invalid {
            what: "h2_norm: a model with delays has no Gramian here; take its Padé \
                   approximation (DelayedSystem::pade)"
                .into(),
        });
    };
    if ss.d().iter().any(|v| *v != 0.0) {
        return Ok(f64::INFINITY);
    }
    if ss.n_states() == 0 {
        return Ok(0.0);
    }
    if ss.poles()?.iter().any(|p| p.re >= 0.0) {
        return Ok(f64::INFINITY);
    }
    let p = controllability_gramian(&ss)?;
    let trace = (ss.c() * &p * ss.c().transpose()).trace();
    Ok(trace.max(0.0).sqrt())
}

/// The controllability Gramian `P`: `A P + P Aᵀ + B Bᵀ = 0` for a stable A.
///
/// # Errors
/// [`Error::NotConverged`] if the Schur form fails; [`Error::Singular`] if a block equation is
/// singular (eigenvalues `λ_i + λ_j = 0`, impossible for a stable A).
pub(crate) fn controllability_gramian(ss: &StateSpace) -> Result<DMatrix<f64>> {
    let w = ss.b() * ss.b().transpose();
    let x = lyapunov(ss.a(), &w)?;
    Ok((&x + x.transpose()) * 0.5)
}

/// `X` with `A X + X Aᵀ + W = 0` (Bartels–Stewart, see the [module docs](self)).
fn lyapunov(a: &DMatrix<f64>, w: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    let schur = nalgebra::linalg::Schur::try_new(a.clone(), SCHUR_CONVERGENCE, schur_budget(n))
        .ok_or_else(|| Error::NotConverged {
            what: "real Schur form of A (Lyapunov equation)".into(),
            iterations: schur_budget(n),
            residual: f64::NAN,
        })?;
    let (q, t) = schur.unpack();
    let f = -(q.transpose() * w * &q);
    // blocks of the quasi-triangular T: (start, size)
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < n {
        let two = i + 1 < n
            && t[(i + 1, i)].abs() > DEFLATED * (t[(i, i)].abs() + t[(i + 1, i + 1)].abs());
        let size = if two { 2 } else { 1 };
        blocks.push((i, size));
        i += size;
    }
    let mut x = DMatrix::<f64>::zeros(n, n);
    for bi in (0..blocks.len()).rev() {
        let (r0, rs) = blocks[bi];
        for bj in (0..blocks.len()).rev() {
            let (c0, cs) = blocks[bj];
            // F_IJ − Σ_{K>I} T_IK X_KJ − Σ_{L>J} X_IL T_JLᵀ
            let mut rhs = f.view((r0, c0), (rs, cs)).into_owned();
            let below = r0 + rs;
            if below < n {
                rhs -= t.view((r0, below), (rs, n - below)) * x.view((below, c0), (n - below, cs));
            }
            let right = c0 + cs;
            if right < n {
                rhs -= x.view((r0, right), (rs, n - right))
                    * t.view((c0, right), (cs, n - right)).transpose();
            }
            let tii = t.view((r0, r0), (rs, rs)).into_owned();
            let tjj = t.view((c0, c0), (cs, cs)).into_owned();
            let sol = small_sylvester(&tii, &tjj, &rhs)?;
            x.view_mut((r0, c0), (rs, cs)).copy_from(&sol);
        }
    }
    Ok(&q * x * q.transpose())
}

/// `Y` with `T1 Y + Y T2ᵀ = R` for blocks of at most 2×2: the Kronecker form
/// `(I ⊗ T1 + T2 ⊗ I) vec Y = vec R` (at most 4×4).
fn small_sylvester(t1: &DMatrix<f64>, t2: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let (p, q) = (t1.nrows(), t2.nrows());
    let k = nalgebra::DMatrix::<f64>::identity(q, q).kronecker(t1)
        + t2.kronecker(&DMatrix::<f64>::identity(p, p));
    let rhs = nalgebra::DVector::from_column_slice(r.as_slice());
    let y = k.lu().solve(&rhs).ok_or_else(|| Error::Singular {
        what: "a block of the Lyapunov equation (eigenvalues λ_i + λ_j = 0)".into(),
    })?;
    Ok(DMatrix::from_column_slice(p, q, y.as_slice()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn lyapunov_residual_with_complex_and_real_blocks() {
        // eigenvalues -1 ± 3j, -2, -0.5 ± 0.1j: 2x2, 1x1 and 2x2 blocks
        let a = dmatrix![
            -1.0, 3.0, 0.5, 0.0, 0.2;
            -3.0, -1.0, 0.0, 1.0, 0.0;
            0.0, 0.0, -2.0, 0.3, 0.0;
            0.1, 0.0, 0.0, -0.5, 0.1;
            0.0, 0.2, 0.0, -0.1, -0.5
        ];
        let b = dmatrix![1.0, 0.0; 0.0, 1.0; 1.0, 1.0; 0.5, 0.0; 0.0, 2.0];
        let w = &b * b.transpose();
        let x = lyapunov(&a, &w).unwrap();
        let res = &a * &x + &x * a.transpose() + &w;
        assert!(res.norm() < 1e-13 * w.norm(), "{}", res.norm());
    }
}
