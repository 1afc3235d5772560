//! Lyapunov, Stein and Sylvester equations, and the Cholesky factors of their solutions.
//!
//! | equation | function |
//! |---|---|
//! | `A X + X Aᵀ + Q = 0` (continuous Lyapunov) | [`lyap`] |
//! | `A X Aᵀ − X + Q = 0` (discrete Lyapunov, Stein) | [`dlyap`] |
//! | `A X + X B + C = 0` (Sylvester) | [`sylvester`] |
//! | `A X + X Aᵀ + B Bᵀ = 0`, `X = Rᵀ R` | [`lyapchol`] |
//! | `A X Aᵀ − X + B Bᵀ = 0`, `X = Rᵀ R` | [`dlyapchol`] |
//!
//! The conventions are python-control's (`lyap(A, Q)`, `dlyap(A, Q)`, `lyap(A, B, C)` for the
//! Sylvester equation) and MATLAB's (`lyapchol`, `dlyapchol`).
//!
//! **Method.** Bartels–Stewart: `A = U S Uᴴ` with `S` upper triangular (the complex Schur form,
//! made from nalgebra's real Schur form by one rotation per complex pair), the transformed
//! equation solved by back substitution one column at a time (only 1×1 blocks, so no small
//! Kronecker systems), and `X = U Y Uᴴ`, whose imaginary part is rounding. The factored
//! solvers use Hammarling's method on the same triangular form: the Cholesky factor is
//! computed directly, row by row from the last, without ever forming `X`, so small
//! singular values of a Gramian (and Hankel singular values) keep their relative accuracy.
//! References: R. H. Bartels, G. W. Stewart, *Solution of the matrix equation AX + XB = C*,
//! CACM 15 (1972); S. J. Hammarling, *Numerical solution of the stable, non-negative definite
//! Lyapunov equation*, IMA J. Numer. Anal. 2 (1982).

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::error::{Error, Result, check_finite};
use crate::linalg::schur::complex_schur;
use crate::linalg::tolerance::{SYMMETRY, rounding_bound};

type CMatrix = DMatrix<Complex64>;

const ZERO: Complex64 = Complex64::new(0.0, 0.0);

/// Solves the continuous Lyapunov equation `A X + X Aᵀ + Q = 0` (python-control's
/// `lyap(A, Q)`); `X` is symmetric.
///
/// A unique solution exists when no two eigenvalues of A satisfy `λᵢ + conj(λⱼ) = 0` — in
/// particular when A is stable, and then `X ⪰ 0` for `Q ⪰ 0`.
///
/// # Errors
/// [`Error::DimensionMismatch`] unless A and Q are square of the same size;
/// [`Error::NonFinite`] for a non-finite entry; [`Error::NotSymmetric`] if Q is not symmetric
/// (beyond rounding); [`Error::Singular`] naming the two eigenvalues when no unique solution
/// exists; [`Error::NotConverged`] if the Schur iteration fails.
///
/// ```
/// use dynsys::structure::lyap;
/// use nalgebra::dmatrix;
/// let a = dmatrix![-1.0, 2.0; 0.0, -3.0];
/// let q = dmatrix![1.0, 0.0; 0.0, 1.0];
/// let x = lyap(&a, &q)?;
/// let residual = &a * &x + &x * a.transpose() + &q;
/// assert!(residual.norm() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn lyap(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let q = symmetric_rhs("lyap", a, q)?;
    let (u, s) = schur_of("lyap: A", a)?;
    let c = -(u.adjoint() * q.map(real) * &u);
    let y = solve_continuous(&s, &c, a.norm())?;
    overflow_checked(
        "lyap",
        symmetric_part(&(&u * y * u.adjoint()).map(|z| z.re)),
    )
}

/// Solves the discrete Lyapunov (Stein) equation `A X Aᵀ − X + Q = 0` (python-control's
/// `dlyap(A, Q)`); `X` is symmetric.
///
/// A unique solution exists when no two eigenvalues of A satisfy `λᵢ conj(λⱼ) = 1` — in
/// particular when every eigenvalue is inside the unit circle.
///
/// # Errors
/// As [`lyap`], with the condition `λᵢ conj(λⱼ) = 1` for [`Error::Singular`].
///
/// ```
/// use dynsys::structure::dlyap;
/// use nalgebra::dmatrix;
/// let a = dmatrix![0.5, 1.0; 0.0, -0.25];
/// let q = dmatrix![2.0, 0.5; 0.5, 1.0];
/// let x = dlyap(&a, &q)?;
/// let residual = &a * &x * a.transpose() - &x + &q;
/// assert!(residual.norm() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn dlyap(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let q = symmetric_rhs("dlyap", a, q)?;
    let (u, s) = schur_of("dlyap: A", a)?;
    let c = u.adjoint() * q.map(real) * &u;
    let y = solve_discrete(&s, &c, a.norm())?;
    overflow_checked(
        "dlyap",
        symmetric_part(&(&u * y * u.adjoint()).map(|z| z.re)),
    )
}

/// Solves the Sylvester equation `A X + X B + C = 0` for X (n×m) with A n×n, B m×m and C n×m
/// (python-control's `lyap(A, B, C)` with `Q = B`).
///
/// A unique solution exists when A and −B have no common eigenvalue.
///
/// # Errors
/// [`Error::DimensionMismatch`] for sizes that do not fit; [`Error::NonFinite`];
/// [`Error::Singular`] naming an eigenvalue of A and one of B that add to zero;
/// [`Error::NotConverged`] if a Schur iteration fails.
///
/// ```
/// use dynsys::structure::sylvester;
/// use nalgebra::dmatrix;
/// let a = dmatrix![-1.0, 1.0; 0.0, -2.0];
/// let b = dmatrix![-3.0];
/// let c = dmatrix![1.0; 2.0];
/// let x = sylvester(&a, &b, &c)?;
/// assert!((&a * &x + &x * &b + &c).norm() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn sylvester(a: &DMatrix<f64>, b: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let (n, m) = (a.nrows(), b.nrows());
    square("sylvester: matrix A", a)?;
    square("sylvester: matrix B", b)?;
    if c.shape() != (n, m) {
        return Err(Error::DimensionMismatch {
            what: "sylvester: matrix C (must have A's rows and B's columns)".into(),
            expected: (n, m),
            found: c.shape(),
        });
    }
    for (name, mat) in [("A", a), ("B", b), ("C", c)] {
        finite(&format!("sylvester: matrix {name}"), mat)?;
    }
    let (u, s) = schur_of("sylvester: A", a)?;
    let (v, t) = schur_of("sylvester: B", b)?;
    // S Y + Y T = −Uᴴ C V, T upper triangular: columns of Y in increasing order
    let rhs = -(u.adjoint() * c.map(real) * &v);
    let tol = rounding_bound(n.max(m).max(1), a.norm() + b.norm());
    let mut y = CMatrix::zeros(n, m);
    for j in 0..m {
        let mut r = rhs.column(j).into_owned();
        for l in 0..j {
            let t_lj = t[(l, j)];
            if t_lj != ZERO {
                r.axpy(-t_lj, &y.column(l), Complex64::new(1.0, 0.0));
            }
        }
        let shift = t[(j, j)];
        let col = back_substitute(
            &s,
            &r,
            |sii| sii + shift,
            tol,
            |sii| Error::Singular {
                what: format!(
                    "Sylvester equation A X + X B + C = 0 has no unique solution: A has the \
                     eigenvalue {} and B the eigenvalue {} (they add to 0)",
                    fmt_c(sii),
                    fmt_c(shift)
                ),
            },
        )?;
        y.set_column(j, &col);
    }
    overflow_checked("sylvester", (&u * y * v.adjoint()).map(|z| z.re))
}

/// The upper-triangular Cholesky factor `R` (non-negative diagonal) of the solution
/// `X = Rᵀ R` of `A X + X Aᵀ + B Bᵀ = 0`, for a stable A (MATLAB's `lyapchol(A, B)`), by
/// Hammarling's method. The controllability Gramian of `(A, B)` is `Rᵀ R`.
///
/// # Errors
/// [`Error::DimensionMismatch`] unless A is square and B has A's rows;
/// [`Error::NonFinite`]; [`Error::Unstable`] naming a pole with `Re λ ≥ 0`;
/// [`Error::NotConverged`] if the Schur iteration fails.
///
/// ```
/// use dynsys::structure::lyapchol;
/// use nalgebra::dmatrix;
/// let a = dmatrix![-1.0, 2.0; 0.0, -3.0];
/// let b = dmatrix![1.0; 1.0];
/// let r = lyapchol(&a, &b)?;
/// let x = r.transpose() * &r;
/// assert!((&a * &x + &x * a.transpose() + &b * b.transpose()).norm() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn lyapchol(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    factor_input("lyapchol", a, b)?;
    let (u, s) = schur_of("lyapchol: A", a)?;
    if let Some(k) = (0..s.nrows()).find(|&k| s[(k, k)].re >= 0.0) {
        return Err(Error::Unstable {
            what: "lyapchol (A X + X Aᵀ + B Bᵀ = 0 with X ⪰ 0)".into(),
            pole: s[(k, k)],
        });
    }
    let bt = compress(u.adjoint() * b.map(real));
    let r = hammarling_continuous(&s, bt);
    overflow_checked("lyapchol", real_factor(&(&u * r)))
}

/// The upper-triangular Cholesky factor `R` (non-negative diagonal) of the solution
/// `X = Rᵀ R` of `A X Aᵀ − X + B Bᵀ = 0`, for A with every eigenvalue inside the unit circle
/// (MATLAB's `dlyapchol(A, B)`), by Hammarling's method. The discrete-time controllability
/// Gramian of `(A, B)` is `Rᵀ R`.
///
/// # Errors
/// As [`lyapchol`], [`Error::Unstable`] naming an eigenvalue with `|λ| ≥ 1`.
///
/// ```
/// use dynsys::structure::dlyapchol;
/// use nalgebra::dmatrix;
/// let a = dmatrix![0.5, 1.0; 0.0, -0.25];
/// let b = dmatrix![1.0, 0.0; 0.0, 2.0];
/// let r = dlyapchol(&a, &b)?;
/// let x = r.transpose() * &r;
/// assert!((&a * &x * a.transpose() - &x + &b * b.transpose()).norm() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn dlyapchol(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    factor_input("dlyapchol", a, b)?;
    let (u, s) = schur_of("dlyapchol: A", a)?;
    if let Some(k) = (0..s.nrows()).find(|&k| s[(k, k)].norm() >= 1.0) {
        return Err(Error::Unstable {
            what: "dlyapchol (A X Aᵀ − X + B Bᵀ = 0 with X ⪰ 0, |λ| < 1)".into(),
            pole: s[(k, k)],
        });
    }
    let bt = compress(u.adjoint() * b.map(real));
    let r = hammarling_discrete(&s, bt);
    overflow_checked("dlyapchol", real_factor(&(&u * r)))
}

// ---------------------------------------------------------------------------------------------
// validation

/// The solution, or [`Error::NonFinite`] naming its first non-finite entry (the data were
/// finite, so the solution overflowed: an equation this close to singular has no usable
/// solution in `f64`).
fn overflow_checked(what: &str, x: DMatrix<f64>) -> Result<DMatrix<f64>> {
    check_finite(
        &format!("{what}: the solution (overflow; row-major)"),
        x.transpose().as_slice(),
    )?;
    Ok(x)
}

fn real(v: f64) -> Complex64 {
    Complex64::new(v, 0.0)
}

fn fmt_c(z: Complex64) -> String {
    format!("{} {:+}j", z.re, z.im)
}

fn square(what: &str, m: &DMatrix<f64>) -> Result<()> {
    if m.nrows() == m.ncols() {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            what: format!("{what} (must be square)"),
            expected: (m.nrows(), m.nrows()),
            found: m.shape(),
        })
    }
}

fn finite(what: &str, m: &DMatrix<f64>) -> Result<()> {
    check_finite(&format!("{what} (row-major)"), m.transpose().as_slice())
}

/// Checks A square, Q of A's size, both finite, Q symmetric; returns `(Q + Qᵀ)/2`.
fn symmetric_rhs(what: &str, a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    square(&format!("{what}: matrix A"), a)?;
    if q.shape() != a.shape() {
        return Err(Error::DimensionMismatch {
            what: format!("{what}: matrix Q (must have A's size)"),
            expected: a.shape(),
            found: q.shape(),
        });
    }
    finite(&format!("{what}: matrix A"), a)?;
    finite(&format!("{what}: matrix Q"), q)?;
    symmetric(&format!("{what}: matrix Q"), q)
}

/// `(M + Mᵀ)/2` if M (square, finite) is symmetric within [`SYMMETRY`].
///
/// # Errors
/// [`Error::NotSymmetric`] otherwise.
pub(crate) fn symmetric(name: &str, m: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let scale = m.amax();
    let asym = (m - m.transpose()).amax();
    if asym > SYMMETRY * scale {
        return Err(Error::NotSymmetric {
            name: name.to_string(),
            asymmetry: asym / scale,
        });
    }
    Ok(symmetric_part(m))
}

fn symmetric_part(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

fn factor_input(what: &str, a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<()> {
    square(&format!("{what}: matrix A"), a)?;
    if b.nrows() != a.nrows() {
        return Err(Error::DimensionMismatch {
            what: format!("{what}: matrix B (must have as many rows as A)"),
            expected: (a.nrows(), b.ncols()),
            found: b.shape(),
        });
    }
    finite(&format!("{what}: matrix A"), a)?;
    finite(&format!("{what}: matrix B"), b)
}

/// The complex Schur form of A, or [`Error::NotConverged`].
pub(crate) fn schur_of(what: &str, a: &DMatrix<f64>) -> Result<(CMatrix, CMatrix)> {
    complex_schur(a).ok_or_else(|| Error::NotConverged {
        what: format!("{what}: real Schur iteration"),
        iterations: crate::linalg::eigen::schur_budget(a.nrows()),
        residual: f64::NAN,
    })
}

// ---------------------------------------------------------------------------------------------
// triangular solvers (S upper triangular)

/// Solves `(f(S) ) y = r` where `f` changes only the diagonal: `y_i = (r_i − Σ_{k>i} s_ik y_k) /
/// f(s_ii)` for i from the last; `err(s_ii)` when `|f(s_ii)| ≤ tol`.
fn back_substitute(
    s: &CMatrix,
    r: &nalgebra::DVector<Complex64>,
    diag: impl Fn(Complex64) -> Complex64,
    tol: f64,
    err: impl Fn(Complex64) -> Error,
) -> Result<nalgebra::DVector<Complex64>> {
    let n = s.nrows();
    let mut y = r.clone();
    for i in (0..n).rev() {
        let mut acc = y[i];
        for k in i + 1..n {
            acc -= s[(i, k)] * y[k];
        }
        let d = diag(s[(i, i)]);
        if d.norm() <= tol {
            return Err(err(s[(i, i)]));
        }
        y[i] = acc / d;
    }
    Ok(y)
}

/// `S Y + Y Sᴴ = C`: column j (from the last) solves
/// `(S + conj(s_jj) I) y_j = c_j − Σ_{l>j} y_l conj(s_jl)`.
fn solve_continuous(s: &CMatrix, c: &CMatrix, norm_a: f64) -> Result<CMatrix> {
    let n = s.nrows();
    let tol = rounding_bound(n.max(1), norm_a);
    let mut y = CMatrix::zeros(n, n);
    for j in (0..n).rev() {
        let mut r = c.column(j).into_owned();
        for l in j + 1..n {
            let w = s[(j, l)].conj();
            if w != ZERO {
                r.axpy(-w, &y.column(l), Complex64::new(1.0, 0.0));
            }
        }
        let lj = s[(j, j)];
        let col = back_substitute(
            s,
            &r,
            |sii| sii + lj.conj(),
            tol,
            |li| Error::Singular {
                what: format!(
                    "Lyapunov equation A X + X Aᵀ + Q = 0 has no unique solution: A has the \
                 eigenvalues {} and {} with λ1 + conj(λ2) = 0",
                    fmt_c(li),
                    fmt_c(lj)
                ),
            },
        )?;
        y.set_column(j, &col);
    }
    Ok(y)
}

/// `S Y Sᴴ − Y = −C`: column j (from the last) solves
/// `(conj(s_jj) S − I) y_j = −c_j − S w_j`, `w_j = Σ_{l>j} y_l conj(s_jl)`.
fn solve_discrete(s: &CMatrix, c: &CMatrix, norm_a: f64) -> Result<CMatrix> {
    let n = s.nrows();
    let tol = rounding_bound(n.max(1), 1.0 + norm_a * norm_a);
    let mut y = CMatrix::zeros(n, n);
    for j in (0..n).rev() {
        let mut w = nalgebra::DVector::<Complex64>::zeros(n);
        for l in j + 1..n {
            let t = s[(j, l)].conj();
            if t != ZERO {
                w.axpy(t, &y.column(l), Complex64::new(1.0, 0.0));
            }
        }
        let lj = s[(j, j)].conj();
        // (conj(s_jj) S − I) y = rhs: scale rows so the diagonal is conj(s_jj) s_ii − 1
        let rhs = -c.column(j) - s * w;
        let mut y_j = rhs.clone();
        for i in (0..n).rev() {
            let mut acc = y_j[i];
            for k in i + 1..n {
                acc -= lj * s[(i, k)] * y_j[k];
            }
            let d = lj * s[(i, i)] - 1.0;
            if d.norm() <= tol {
                return Err(Error::Singular {
                    what: format!(
                        "Stein equation A X Aᵀ − X + Q = 0 has no unique solution: A has the \
                         eigenvalues {} and {} with λ1 conj(λ2) = 1",
                        fmt_c(s[(i, i)]),
                        fmt_c(s[(j, j)])
                    ),
                });
            }
            y_j[i] = acc / d;
        }
        y.set_column(j, &y_j);
    }
    Ok(y)
}

/// An n×min(n, m) matrix `B̂` with `B̂ B̂ᴴ = B Bᴴ` (B n×m): B itself when m ≤ n, else `Rᴴ` from
/// the QR decomposition `Bᴴ = Q R`.
fn compress(b: CMatrix) -> CMatrix {
    let (n, m) = b.shape();
    if m <= n {
        return b;
    }
    let r = b.adjoint().qr().r(); // n×n
    r.adjoint()
}

/// Hammarling, continuous: `S X + X Sᴴ + B Bᴴ = 0`, `X = R Rᴴ`, R upper triangular, S stable
/// upper triangular. With `S = [[S₁, a], [0, λ]]`, `B = [B₁; b]` (b the last row):
/// `τ = ‖b‖ / √(−2 Re λ)`, `(S₁ + conj(λ) I) u = −(a τ² + B₁ bᴴ)/τ`, and the leading block
/// solves the same equation with `B₁ − u b / τ` (exactly `X₁₁ − u uᴴ`'s right-hand side).
fn hammarling_continuous(s: &CMatrix, mut b: CMatrix) -> CMatrix {
    let n = s.nrows();
    let mut r = CMatrix::zeros(n, n);
    for k in (0..n).rev() {
        let lambda = s[(k, k)];
        let row = b.row(k).into_owned();
        let nb = row.norm();
        let tau = nb / (-2.0 * lambda.re).sqrt();
        r[(k, k)] = real(tau);
        if k == 0 || tau == 0.0 {
            continue;
        }
        let s1 = s.view((0, 0), (k, k));
        let a = s.view((0, k), (k, 1));
        let b1 = b.view((0, 0), (k, b.ncols())).into_owned();
        let rhs = -(a * real(tau * tau) + &b1 * row.adjoint()) / real(tau);
        let u = triangular_shifted(&s1.into_owned(), &rhs.column(0).into_owned(), lambda.conj());
        r.view_mut((0, k), (k, 1)).copy_from(&u);
        let update = &u * (row / real(tau));
        b.view_mut((0, 0), (k, b.ncols())).copy_from(&(b1 - update));
    }
    r
}

/// Hammarling, discrete: `S X Sᴴ − X + B Bᴴ = 0`, `X = R Rᴴ`, |λ| < 1. With the partition of
/// [`hammarling_continuous`]: `τ = ‖b‖ / √(1 − |λ|²)`,
/// `(conj(λ) S₁ − I) u = −(a conj(λ) τ² + B₁ bᴴ)/τ`, `w = S₁ u + a τ`, and the leading block
/// solves the same equation with `B̂ = [w, B₁] P₂`, where the unitary `P = [p₁, P₂]` has
/// `p₁ = [λ τ, b]ᴴ / τ` (a Householder reflection), so that `[w, B₁](I − p₁p₁ᴴ)[w, B₁]ᴴ =
/// w wᴴ + B₁ B₁ᴴ − u uᴴ`.
fn hammarling_discrete(s: &CMatrix, mut b: CMatrix) -> CMatrix {
    let n = s.nrows();
    let m = b.ncols();
    let mut r = CMatrix::zeros(n, n);
    for k in (0..n).rev() {
        let lambda = s[(k, k)];
        let row = b.row(k).into_owned();
        let nb = row.norm();
        let tau = nb / (1.0 - lambda.norm_sqr()).sqrt();
        r[(k, k)] = real(tau);
        if k == 0 || tau == 0.0 {
            continue;
        }
        let s1 = s.view((0, 0), (k, k)).into_owned();
        let a = s.view((0, k), (k, 1)).into_owned();
        let b1 = b.view((0, 0), (k, m)).into_owned();
        let rhs = -(&a * (lambda.conj() * tau * tau) + &b1 * row.adjoint()) / real(tau);
        // (conj(λ) S₁ − I) u = rhs
        let mut u = rhs.column(0).into_owned();
        for i in (0..k).rev() {
            let mut acc = u[i];
            for j in i + 1..k {
                acc -= lambda.conj() * s1[(i, j)] * u[j];
            }
            u[i] = acc / (lambda.conj() * s1[(i, i)] - 1.0);
        }
        r.view_mut((0, k), (k, 1)).copy_from(&u);
        let w = &s1 * &u + a.column(0) * real(tau);
        // p₁ = [λτ, b]ᴴ / τ, unit; Householder z = p₁ + e^{iθ} e₁ maps p₁ to −e^{iθ} e₁
        let mut p1 = nalgebra::DVector::<Complex64>::zeros(m + 1);
        p1[0] = (lambda * tau).conj() / tau;
        for j in 0..m {
            p1[j + 1] = row[j].conj() / tau;
        }
        let phase = if p1[0] == ZERO {
            real(1.0)
        } else {
            p1[0] / p1[0].norm()
        };
        let mut z = p1.clone();
        z[0] += phase;
        let zz = z.norm_squared();
        // M = [w, B₁] (k × (m+1)); M P = M − 2 (M z) zᴴ / zᴴz; keep columns 1..=m
        let mut mat = CMatrix::zeros(k, m + 1);
        mat.set_column(0, &w);
        mat.view_mut((0, 1), (k, m)).copy_from(&b1);
        let mz = &mat * &z;
        let mp = &mat - (&mz * z.adjoint()) * real(2.0 / zz);
        b.view_mut((0, 0), (k, m))
            .copy_from(&mp.view((0, 1), (k, m)));
    }
    r
}

/// Solves `(S + σ I) u = r` for an upper-triangular S whose shifted diagonal is non-zero (the
/// factored solvers call it for a stable S and `σ = conj(λ)`, `Re(sᵢᵢ + σ) < 0`).
fn triangular_shifted(
    s: &CMatrix,
    r: &nalgebra::DVector<Complex64>,
    sigma: Complex64,
) -> nalgebra::DVector<Complex64> {
    let n = s.nrows();
    let mut u = r.clone();
    for i in (0..n).rev() {
        let mut acc = u[i];
        for k in i + 1..n {
            acc -= s[(i, k)] * u[k];
        }
        u[i] = acc / (s[(i, i)] + sigma);
    }
    u
}

/// A real upper-triangular `R` (non-negative diagonal) with `Rᵀ R = Re(L Lᴴ)`: the QR
/// decomposition of `[Re L, Im L]ᵀ` (2n×n), since `[Re L, Im L][Re L, Im L]ᵀ = Re(L Lᴴ)`.
fn real_factor(l: &CMatrix) -> DMatrix<f64> {
    let n = l.nrows();
    let mut f = DMatrix::<f64>::zeros(2 * n, n);
    for i in 0..n {
        for j in 0..n {
            f[(j, i)] = l[(i, j)].re;
            f[(n + j, i)] = l[(i, j)].im;
        }
    }
    if n == 0 {
        return DMatrix::zeros(0, 0);
    }
    let mut r = f.qr().r();
    for i in 0..n {
        if r[(i, i)] < 0.0 {
            r.row_mut(i).neg_mut();
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn hammarling_factor_matches_bartels_stewart() {
        let a = dmatrix![-1.0, 3.0, 0.0; -3.0, -1.0, 1.0; 0.0, 0.5, -2.0];
        let b = dmatrix![1.0, 0.0; 0.0, 0.0; 1.0, 2.0];
        let x = lyap(&a, &(&b * b.transpose())).unwrap();
        let r = lyapchol(&a, &b).unwrap();
        assert!((r.transpose() * &r - &x).norm() < 1e-13 * x.norm());
        let ad = &a * 0.2;
        let xd = dlyap(&ad, &(&b * b.transpose())).unwrap();
        let rd = dlyapchol(&ad, &b).unwrap();
        assert!((rd.transpose() * &rd - &xd).norm() < 1e-13 * xd.norm());
        // more inputs than states: B is compressed first
        let wide = dmatrix![1.0, 2.0, 0.0, 1.0; 0.0, 1.0, 1.0, 0.0; 3.0, 0.0, 1.0, 1.0];
        let x = lyap(&a, &(&wide * wide.transpose())).unwrap();
        let r = lyapchol(&a, &wide).unwrap();
        assert!((r.transpose() * &r - &x).norm() < 1e-13 * x.norm());
    }

    #[test]
    fn no_unique_solution_is_an_error() {
        let a = dmatrix![1.0, 0.0; 0.0, -1.0];
        let e = lyap(&a, &DMatrix::identity(2, 2)).unwrap_err();
        assert!(matches!(e, Error::Singular { .. }), "{e}");
        let e = dlyap(&dmatrix![2.0, 0.0; 0.0, 0.5], &DMatrix::identity(2, 2)).unwrap_err();
        assert!(matches!(e, Error::Singular { .. }), "{e}");
        let e = lyapchol(&a, &dmatrix![1.0; 1.0]).unwrap_err();
        assert!(matches!(e, Error::Unstable { .. }), "{e}");
        let e = lyap(&-&a, &dmatrix![1.0, 2.0; 0.0, 1.0]).unwrap_err();
        assert!(matches!(e, Error::NotSymmetric { .. }), "{e}");
    }
}
