//! Orthogonal bases: the full (square) `Q` of a QR decomposition, orthonormal complements, and
//! numerical rank from singular values — what the staircase reductions, the zeros of the
//! system pencil and robust pole placement build on.

use nalgebra::{ComplexField, DMatrix};

use super::tolerance::MATRIX_RANK;

/// `(Q, R)` with `M = Q R`, `Q` square unitary (n×n) and `R` n×k upper trapezoidal, for any
/// shape of `M` (n×k). nalgebra's QR gives the thin `Q` (n×min(n, k)); padding `M` with zero
/// columns to n×n makes the Householder QR return the full `Q`, whose first `rank M` columns
/// span the columns of `M` when `M` has full column rank.
pub(crate) fn full_qr<T: ComplexField + Copy>(m: &DMatrix<T>) -> (DMatrix<T>, DMatrix<T>) {
    let (n, k) = (m.nrows(), m.ncols());
    if n == 0 {
        return (DMatrix::zeros(0, 0), DMatrix::zeros(0, k));
    }
    let mut padded = DMatrix::<T>::zeros(n, n.max(k));
    padded.view_mut((0, 0), (n, k)).copy_from(m);
    let q = padded.qr().q();
    let r = q.adjoint() * m;
    (q, r)
}

/// An orthonormal basis (as columns) of the orthogonal complement of the columns of `M`
/// (n×k, full column rank assumed): the last `n − k` columns of the full `Q` of [`full_qr`].
pub(crate) fn complement<T: ComplexField + Copy>(m: &DMatrix<T>) -> DMatrix<T> {
    let (n, k) = (m.nrows(), m.ncols().min(m.nrows()));
    let (q, _) = full_qr(m);
    q.columns(k, n - k).into_owned()
}

/// The tolerance below which a singular value of an r×c matrix with largest singular value
/// `sigma_max` counts as zero: `max(r, c) ε σ_max` ([`MATRIX_RANK`]).
pub(crate) fn rank_tolerance(rows: usize, cols: usize, sigma_max: f64) -> f64 {
    MATRIX_RANK * rows.max(cols) as f64 * f64::EPSILON * sigma_max
}

/// Iteration budget of nalgebra's SVD for an r×c matrix: `30 max(10, r, c)²` implicit-shift
/// sweeps (LAPACK's `dbdsqr` allows `6 n²` QR steps; the margin costs nothing on matrices that
/// converge and bounds the work on those that do not).
fn svd_budget(rows: usize, cols: usize) -> usize {
    let n = rows.max(cols).max(10);
    30 * n * n
}

/// Singular values of a real or complex matrix, largest first (empty for an empty matrix);
/// `None` if an entry is not finite or the SVD iteration fails.
pub(crate) fn singular_values<T: ComplexField<RealField = f64> + Copy>(
    m: &DMatrix<T>,
) -> Option<Vec<f64>> {
    if m.is_empty() {
        return Some(Vec::new());
    }
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let budget = svd_budget(m.nrows(), m.ncols());
    let svd =
        nalgebra::linalg::SVD::try_new_unordered(m.clone(), false, false, f64::EPSILON, budget)?;
    let mut s: Vec<f64> = svd.singular_values.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    Some(s)
}

/// The left singular vectors `U` (n×n, full, orthogonal) and singular values (largest first,
/// n of them, zeros included) of a real n×k matrix M: `Uᵀ M` has mutually orthogonal rows of
/// decreasing norms σᵢ, so the rows beyond the numerical rank are zero to within the
/// tolerance. By the one-sided Jacobi method on the columns of `Mᵀ` ([`jacobi`]): nalgebra's
/// SVD with singular vectors returns wrong decompositions for some rank-deficient inputs
/// (a 3×2 matrix of rank 1 came back with `‖U Σ Vᵀ − M‖ = 0.25 ‖M‖`; nalgebra issue #1172),
/// and rank decisions on rank-deficient blocks are this function's whole purpose. `None` if an
/// entry is not finite or the sweeps do not converge.
pub(crate) fn left_singular(m: &DMatrix<f64>) -> Option<(DMatrix<f64>, Vec<f64>)> {
    let n = m.nrows();
    if n == 0 {
        return Some((DMatrix::zeros(0, 0), Vec::new()));
    }
    let (g, w) = jacobi(&m.transpose())?;
    // Mᵀ W = G with orthogonal columns: Wᵀ M = Gᵀ, rows of norms ‖gⱼ‖
    let norms: Vec<f64> = (0..n).map(|j| g.column(j).norm()).collect();
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| norms[b].total_cmp(&norms[a]));
    Some((
        w.select_columns(&idx),
        idx.iter().map(|&i| norms[i]).collect(),
    ))
}

/// The thin SVD `M = U Σ Vᵀ` of a real r×c matrix by one-sided Jacobi: `(U, σ, V)` with U r×c
/// (columns `m vⱼ / σⱼ`, zero where σⱼ = 0), σ (c values, largest first) and V c×c orthogonal.
/// `None` as [`left_singular`].
pub(crate) fn svd(m: &DMatrix<f64>) -> Option<(DMatrix<f64>, Vec<f64>, DMatrix<f64>)> {
    let c = m.ncols();
    let (g, v) = jacobi(m)?;
    let norms: Vec<f64> = (0..c).map(|j| g.column(j).norm()).collect();
    let mut idx: Vec<usize> = (0..c).collect();
    idx.sort_by(|&a, &b| norms[b].total_cmp(&norms[a]));
    let mut u = DMatrix::zeros(m.nrows(), c);
    for (k, &j) in idx.iter().enumerate() {
        if norms[j] > 0.0 {
            u.set_column(k, &(g.column(j) / norms[j]));
        }
    }
    Some((
        u,
        idx.iter().map(|&i| norms[i]).collect(),
        v.select_columns(&idx),
    ))
}

/// The full SVD `M = U Σ Vᵀ` of a square real matrix with U and V both orthogonal even where
/// σ = 0 (the columns of U for zero singular values complete an orthonormal basis). `None` as
/// [`left_singular`].
pub(crate) fn full_svd(m: &DMatrix<f64>) -> Option<(DMatrix<f64>, Vec<f64>, DMatrix<f64>)> {
    let n = m.nrows();
    let (u, s, v) = svd(m)?;
    let smax = s.first().copied().unwrap_or(0.0);
    let k = s
        .iter()
        .filter(|&&x| x > f64::EPSILON * smax * n as f64 && x > 0.0)
        .count();
    if k == n {
        return Some((u, s, v));
    }
    let mut full = DMatrix::zeros(n, n);
    full.columns_mut(0, k).copy_from(&u.columns(0, k));
    let rest = complement(&u.columns(0, k).into_owned());
    full.columns_mut(k, n - k).copy_from(&rest);
    Some((full, s, v))
}

/// One-sided Jacobi (Hestenes): plane rotations of the columns of M (r×c) until every pair is
/// orthogonal to `ε` relative (columns below `ε ‖M‖_F` count as zero); returns `(M V, V)`, V c×c orthogonal (a product of rotations).
/// The columns of `M V` are orthogonal; their norms are the singular values. At most
/// [`JACOBI_SWEEPS`] sweeps.
fn jacobi(m: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    if m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (r, c) = m.shape();
    let mut g = m.clone();
    let mut v = DMatrix::<f64>::identity(c, c);
    // a column below ε ‖M‖_F is zero to working precision: its direction is rounding noise, and
    // rotating it against the others would never settle (a wide M has c − r such columns)
    let negligible = (f64::EPSILON * m.norm()).powi(2);
    for _ in 0..JACOBI_SWEEPS {
        let mut rotated = false;
        for p in 0..c {
            for q in p + 1..c {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for i in 0..r {
                    let (x, y) = (g[(i, p)], g[(i, q)]);
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                if gamma == 0.0
                    || alpha <= negligible
                    || beta <= negligible
                    || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt()
                {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let cs = 1.0 / (1.0 + t * t).sqrt();
                let sn = cs * t;
                for i in 0..r {
                    let (x, y) = (g[(i, p)], g[(i, q)]);
                    g[(i, p)] = cs * x - sn * y;
                    g[(i, q)] = sn * x + cs * y;
                }
                for i in 0..c {
                    let (x, y) = (v[(i, p)], v[(i, q)]);
                    v[(i, p)] = cs * x - sn * y;
                    v[(i, q)] = sn * x + cs * y;
                }
            }
        }
        if !rotated {
            return Some((g, v));
        }
    }
    None
}

/// Sweep budget of the one-sided Jacobi SVD: it converges quadratically once the columns are
/// nearly orthogonal, typically in 6–10 sweeps for the sizes met here; 60 bounds the work.
const JACOBI_SWEEPS: usize = 60;

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn full_q_of_a_tall_matrix() {
        let m = dmatrix![1.0; 2.0; 2.0];
        let (q, r) = full_qr(&m);
        assert_eq!(q.shape(), (3, 3));
        // to a few ulp of the 3×3 products
        assert!((q.transpose() * &q - DMatrix::identity(3, 3)).norm() < 1e-14);
        assert!((&q * &r - &m).norm() < 1e-14);
        let c = complement(&m);
        assert_eq!(c.shape(), (3, 2));
        assert!((c.transpose() * &m).norm() < 1e-14);
    }

    #[test]
    fn left_singular_vectors_of_a_rank_one_block() {
        // the 3×2 rank-one block nalgebra's SVD with vectors decomposes wrongly
        let m = DMatrix::from_column_slice(
            3,
            2,
            &[
                0.17758449547245606,
                0.37234980392728434,
                -0.3090855148490529,
                -0.619954612503718,
                -1.2998881337891297,
                1.0790299574237212,
            ],
        );
        let (u, s) = left_singular(&m).unwrap();
        assert!((u.transpose() * &u - DMatrix::identity(3, 3)).norm() < 1e-15);
        let ut_m = u.transpose() * &m;
        assert!(ut_m.rows(1, 2).norm() < 1e-15 * m.norm(), "{ut_m}");
        assert!((s[0] - m.norm()).abs() < 1e-15 * m.norm() && s[1] < 1e-15);
        let (uu, ss, v) = svd(&m).unwrap();
        let back = uu.columns(0, 1) * ss[0] * v.column(0).transpose();
        assert!((back - &m).norm() < 1e-15 * m.norm());
    }

    #[test]
    fn left_singular_vectors_are_sorted() {
        let m = dmatrix![1e-3, 0.0; 0.0, 5.0; 0.0, 0.0];
        let (u, s) = left_singular(&m).unwrap();
        assert_eq!(u.shape(), (3, 3));
        assert!((s[0] - 5.0).abs() < 1e-15 && (s[1] - 1e-3).abs() < 1e-18 && s[2] == 0.0);
        assert!((u[(1, 0)].abs() - 1.0).abs() < 1e-15);
    }
}
