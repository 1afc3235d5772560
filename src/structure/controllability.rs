//! Controllability and observability: the matrices `[B, AB, …, A^{n−1}B]` and their numerical
//! rank, the controllability staircase (the controllable part of the Kalman decomposition, by
//! orthogonal transformations), and the PBH test of every mode.
//!
//! The staircase is the reliable test: `rank ctrb(A, B)` is decided on a matrix whose columns
//! grow like `‖A‖^k` (the dc motor's span ten orders of magnitude), while the staircase
//! compresses one block at a time with orthogonal transformations, each rank decided by an SVD
//! against `max(n², 16n) ε ‖[A, B]‖` (SLICOT's default). The PBH test reports, per mode, how far
//! `[λI − A, B]` is from losing rank.
//!
//! Reference: P. Van Dooren, *The generalized eigenstructure problem in linear system theory*,
//! IEEE TAC 26 (1981); the staircase algorithm as in SLICOT's `AB01ND`.

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::error::{Error, Result, check_finite};
use crate::linalg::eigen::eigenvalues;
use crate::linalg::orthogonal::{left_singular, rank_tolerance, singular_values};
use crate::linalg::tolerance::{PBH_RANK, staircase_tolerance};
use crate::ss::StateSpace;

/// The controllability matrix `[B, AB, A²B, …, A^{n−1}B]` (n × nm), python-control's
/// `ctrb(A, B)`.
///
/// # Errors
/// [`Error::DimensionMismatch`] unless A is square and B has A's rows; [`Error::NonFinite`].
///
/// ```
/// use dynsys::structure::{ctrb, numerical_rank};
/// use nalgebra::dmatrix;
/// // a double integrator driven by a force is controllable
/// let c = ctrb(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0])?;
/// assert_eq!(c, dmatrix![0.0, 1.0; 1.0, 0.0]);
/// assert_eq!(numerical_rank(&c)?.rank, 2);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn ctrb(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    check_pair("ctrb", a, b, "B")?;
    let (n, m) = b.shape();
    let mut out = DMatrix::zeros(n, n * m);
    let mut block = b.clone();
    for k in 0..n {
        out.view_mut((0, k * m), (n, m)).copy_from(&block);
        block = a * block;
    }
    Ok(out)
}

/// The observability matrix `[C; CA; …; CA^{n−1}]` (np × n), python-control's `obsv(A, C)`.
///
/// # Errors
/// [`Error::DimensionMismatch`] unless A is square and C has A's columns; [`Error::NonFinite`].
pub fn obsv(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    check_pair("obsv", a, &c.transpose(), "Cᵀ")?;
    Ok(ctrb(&a.transpose(), &c.transpose())?.transpose())
}

/// The numerical rank of a matrix with its singular values and the tolerance used.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericalRank {
    /// Number of singular values above the tolerance.
    pub rank: usize,
    /// All singular values, largest first.
    pub singular_values: Vec<f64>,
    /// The tolerance a singular value had to exceed.
    pub tolerance: f64,
}

/// Numerical rank with numpy's and MATLAB's default tolerance `max(r, c) ε σ_max` (r×c).
///
/// # Errors
/// [`Error::NonFinite`] for a non-finite entry; [`Error::NotConverged`] if the SVD fails.
pub fn numerical_rank(m: &DMatrix<f64>) -> Result<NumericalRank> {
    finite("matrix", m)?;
    let s = svd("numerical rank", m)?;
    let tol = rank_tolerance(m.nrows(), m.ncols(), s.first().copied().unwrap_or(0.0));
    Ok(rank_from(s, tol))
}

/// Numerical rank with a given absolute tolerance (singular values `> tol` count).
///
/// # Errors
/// As [`numerical_rank`]; [`Error::InvalidParameter`] for a negative or non-finite `tol`.
pub fn numerical_rank_with(m: &DMatrix<f64>, tol: f64) -> Result<NumericalRank> {
    crate::error::check_non_negative("rank tolerance", tol)?;
    finite("matrix", m)?;
    Ok(rank_from(svd("numerical rank", m)?, tol))
}

fn rank_from(s: Vec<f64>, tol: f64) -> NumericalRank {
    NumericalRank {
        rank: s.iter().filter(|&&v| v > tol).count(),
        singular_values: s,
        tolerance: tol,
    }
}

/// The controllability staircase form of `(A, B)`: an orthogonal `Q` with
///
/// ```text
/// Qᵀ A Q = [[A_c, A₁₂], [0, A_u]],   Qᵀ B = [[B_c], [0]],
/// ```
///
/// `(A_c, B_c)` controllable with `n_controllable` states and `A_c` block upper Hessenberg
/// (the staircase), `A_u` the uncontrollable part, its eigenvalues the uncontrollable modes.
/// The blocks below the staircase are exactly zero (what they held was below the tolerance).
#[derive(Debug, Clone, PartialEq)]
pub struct Staircase {
    /// The orthogonal transformation `Q` (new coordinates `z = Qᵀ x`).
    pub transform: DMatrix<f64>,
    /// `Qᵀ A Q`.
    pub a: DMatrix<f64>,
    /// `Qᵀ B`.
    pub b: DMatrix<f64>,
    /// Dimension of the controllable subspace.
    pub n_controllable: usize,
    /// Ranks of the staircase steps (they add up to `n_controllable`).
    pub steps: Vec<usize>,
    /// The absolute tolerance of the rank decisions.
    pub tolerance: f64,
}

impl Staircase {
    /// The controllable part `(A_c, B_c)`.
    pub fn controllable(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let k = self.n_controllable;
        (
            self.a.view((0, 0), (k, k)).into_owned(),
            self.b.rows(0, k).into_owned(),
        )
    }

    /// The uncontrollable modes: eigenvalues of `A_u`, sorted by real part.
    ///
    /// # Errors
    /// [`Error::NotConverged`] if the eigenvalue iteration fails.
    pub fn uncontrollable_modes(&self) -> Result<Vec<Complex64>> {
        let k = self.n_controllable;
        let n = self.a.nrows();
        eigenvalues(&self.a.view((k, k), (n - k, n - k)).into_owned())
    }
}

/// The controllability staircase of `(A, B)` with the default tolerance
/// `max(n², 16 n) ε ‖[A, B]‖_F` (see [`Staircase`]).
///
/// # Errors
/// [`Error::DimensionMismatch`], [`Error::NonFinite`] for bad matrices;
/// [`Error::NotConverged`] if an SVD fails.
///
/// ```
/// use dynsys::structure::controllable_staircase;
/// use nalgebra::dmatrix;
/// // two identical first-order lags driven by one input: their difference is uncontrollable
/// let st = controllable_staircase(&dmatrix![-1.0, 0.0; 0.0, -1.0], &dmatrix![1.0; 1.0])?;
/// assert_eq!(st.n_controllable, 1);
/// assert!((st.uncontrollable_modes()?[0].re + 1.0).abs() < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn controllable_staircase(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<Staircase> {
    check_pair("controllability staircase", a, b, "B")?;
    let tol = staircase_tolerance(a.nrows(), pair_norm(a, b));
    staircase(a, b, tol)
}

/// [`controllable_staircase`] with a relative tolerance: a singular value of a staircase block
/// counts as zero when it is at most `tol ‖[A, B]‖_F`.
///
/// # Errors
/// As [`controllable_staircase`]; [`Error::InvalidParameter`] for a negative `tol`.
pub fn controllable_staircase_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    tol: f64,
) -> Result<Staircase> {
    crate::error::check_non_negative("staircase tolerance", tol)?;
    check_pair("controllability staircase", a, b, "B")?;
    staircase(a, b, tol * pair_norm(a, b))
}

fn pair_norm(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a.norm_squared() + b.norm_squared()).sqrt()
}

/// The staircase with an absolute tolerance (inputs checked).
fn staircase(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> Result<Staircase> {
    let n = a.nrows();
    let m = b.ncols();
    let mut a = a.clone();
    let mut b = b.clone();
    let mut q = DMatrix::<f64>::identity(n, n);
    let mut steps = Vec::new();
    let mut k = 0;
    let mut prev = 0;
    while k < n {
        // the block to compress: B's rows below k first, then A's columns of the last step
        let (col0, width) = if steps.is_empty() {
            (None, m)
        } else {
            (Some(prev), k - prev)
        };
        let block = match col0 {
            None => b.rows(k, n - k).into_owned(),
            Some(c0) => a.view((k, c0), (n - k, width)).into_owned(),
        };
        if width == 0 {
            break;
        }
        let (u, s) = left_singular(&block).ok_or_else(|| not_converged("staircase SVD", n))?;
        let r = s.iter().filter(|&&v| v > tol).count();
        if r == 0 {
            // the rest is uncontrollable: the block is zero to within the tolerance
            zero_block(&mut a, &mut b, col0, k, width, n);
            break;
        }
        // rows and columns k.. in the coordinates of U
        let rows = u.transpose() * a.rows(k, n - k);
        a.rows_mut(k, n - k).copy_from(&rows);
        let cols = a.columns(k, n - k) * &u;
        a.columns_mut(k, n - k).copy_from(&cols);
        let rows_b = u.transpose() * b.rows(k, n - k);
        b.rows_mut(k, n - k).copy_from(&rows_b);
        let cols_q = q.columns(k, n - k) * &u;
        q.columns_mut(k, n - k).copy_from(&cols_q);
        // what lies below rank r in the compressed block is zero to within the tolerance
        zero_block(&mut a, &mut b, col0, k + r, width, n);
        steps.push(r);
        prev = k;
        k += r;
    }
    Ok(Staircase {
        transform: q,
        a,
        b,
        n_controllable: k,
        steps,
        tolerance: tol,
    })
}

/// Sets rows `from..n` of the block (B's columns, or A's columns `c0..c0 + width`) to 0.
fn zero_block(
    a: &mut DMatrix<f64>,
    b: &mut DMatrix<f64>,
    col0: Option<usize>,
    from: usize,
    width: usize,
    n: usize,
) {
    if from >= n {
        return;
    }
    match col0 {
        None => b.rows_mut(from, n - from).fill(0.0),
        Some(c0) => a.view_mut((from, c0), (n - from, width)).fill(0.0),
    }
}

/// One mode of a model and its PBH (Popov–Belevitch–Hautus) tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeTest {
    /// The mode (eigenvalue of A).
    pub pole: Complex64,
    /// `σ_min([λI − A, B]) / ‖[A, B]‖_F`: how far the inputs are from losing this mode.
    pub controllability_margin: f64,
    /// `σ_min([λI − A; C]) / ‖[A; C]‖_F`.
    pub observability_margin: f64,
    /// `controllability_margin > 2⁻²⁶` (√ε, see the crate's PBH tolerance).
    pub controllable: bool,
    /// `observability_margin > 2⁻²⁶`.
    pub observable: bool,
}

/// The PBH test of every mode of a model: for each eigenvalue λ of A (sorted by real part),
/// the smallest singular values of `[λI − A, B]` and `[λI − A; C]`, relative to the size of
/// the data. A mode is uncontrollable when `[λI − A, B]` loses rank, unobservable when
/// `[λI − A; C]` does.
///
/// # Errors
/// [`Error::NotConverged`] if an eigenvalue or SVD iteration fails.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::structure::pbh;
/// use nalgebra::dmatrix;
/// // (s + 1) / ((s + 1)(s + 2)) in controllable form: the mode −1 is unobservable
/// let g = TransferFunction::new(&[1.0, 1.0], &[1.0, 3.0, 2.0])?.to_state_space()?;
/// let modes = pbh(&g)?;
/// assert!(modes[0].controllable && !modes[1].observable);   // −2, then −1
/// assert!((modes[1].pole.re + 1.0).abs() < 1e-12);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn pbh(sys: &StateSpace) -> Result<Vec<ModeTest>> {
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let n = a.nrows();
    let norm_c = pair_norm(a, b);
    let norm_o = pair_norm(a, &c.transpose());
    let mut out = Vec::with_capacity(n);
    for pole in eigenvalues(a)? {
        let shifted = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
            let v = Complex64::new(-a[(i, j)], 0.0);
            if i == j { v + pole } else { v }
        });
        let cm = hcat(&shifted, &b.map(|v| Complex64::new(v, 0.0)));
        let om = hcat(
            &shifted.adjoint(),
            &c.transpose().map(|v| Complex64::new(v, 0.0)),
        );
        let sc = smallest_for_rank(&cm, n)?;
        let so = smallest_for_rank(&om, n)?;
        let mc = relative(sc, norm_c);
        let mo = relative(so, norm_o);
        out.push(ModeTest {
            pole,
            controllability_margin: mc,
            observability_margin: mo,
            controllable: mc > PBH_RANK,
            observable: mo > PBH_RANK,
        });
    }
    Ok(out)
}

fn relative(s: f64, norm: f64) -> f64 {
    if norm == 0.0 { 0.0 } else { s / norm }
}

fn hcat(x: &DMatrix<Complex64>, y: &DMatrix<Complex64>) -> DMatrix<Complex64> {
    let mut out = DMatrix::zeros(x.nrows(), x.ncols() + y.ncols());
    out.view_mut((0, 0), x.shape()).copy_from(x);
    out.view_mut((0, x.ncols()), y.shape()).copy_from(y);
    out
}

/// The n-th singular value of an n×(n+k) matrix (0 if it has fewer).
fn smallest_for_rank(m: &DMatrix<Complex64>, n: usize) -> Result<f64> {
    if n == 0 {
        return Ok(0.0);
    }
    let s = singular_values(m).ok_or_else(|| not_converged("PBH SVD", n))?;
    Ok(s.get(n - 1).copied().unwrap_or(0.0))
}

impl StateSpace {
    /// True if `(A, B)` is controllable: the staircase of [`controllable_staircase`] reaches
    /// every state.
    ///
    /// # Errors
    /// [`Error::NotConverged`] if an SVD fails.
    ///
    /// ```
    /// use dynsys::models::maglev::Maglev;
    /// let ball = Maglev::default().linearized_at(0.01)?;
    /// assert!(ball.is_controllable()? && ball.is_observable()?);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn is_controllable(&self) -> Result<bool> {
        Ok(controllable_staircase(self.a(), self.b())?.n_controllable == self.n_states())
    }

    /// True if `(A, C)` is observable (the staircase of `(Aᵀ, Cᵀ)`).
    ///
    /// # Errors
    /// As [`is_controllable`](Self::is_controllable).
    pub fn is_observable(&self) -> Result<bool> {
        let st = controllable_staircase(&self.a().transpose(), &self.c().transpose())?;
        Ok(st.n_controllable == self.n_states())
    }

    /// The uncontrollable modes (eigenvalues of the uncontrollable part of the staircase).
    ///
    /// # Errors
    /// As [`is_controllable`](Self::is_controllable), or a failed eigenvalue iteration.
    pub fn uncontrollable_modes(&self) -> Result<Vec<Complex64>> {
        controllable_staircase(self.a(), self.b())?.uncontrollable_modes()
    }

    /// The unobservable modes (eigenvalues of the unobservable part of the staircase of
    /// `(Aᵀ, Cᵀ)`).
    ///
    /// # Errors
    /// As [`uncontrollable_modes`](Self::uncontrollable_modes).
    pub fn unobservable_modes(&self) -> Result<Vec<Complex64>> {
        controllable_staircase(&self.a().transpose(), &self.c().transpose())?.uncontrollable_modes()
    }

    /// True if every uncontrollable mode is stable (`Re λ < 0`): state feedback can stabilise
    /// the model.
    ///
    /// # Errors
    /// As [`uncontrollable_modes`](Self::uncontrollable_modes).
    pub fn is_stabilizable(&self) -> Result<bool> {
        Ok(self.uncontrollable_modes()?.iter().all(|p| p.re < 0.0))
    }

    /// True if every unobservable mode is stable (`Re λ < 0`): an observer can estimate the
    /// state with a decaying error.
    ///
    /// # Errors
    /// As [`unobservable_modes`](Self::unobservable_modes).
    pub fn is_detectable(&self) -> Result<bool> {
        Ok(self.unobservable_modes()?.iter().all(|p| p.re < 0.0))
    }
}

// ---------------------------------------------------------------------------------------------

fn finite(what: &str, m: &DMatrix<f64>) -> Result<()> {
    check_finite(&format!("{what} (row-major)"), m.transpose().as_slice())
}

/// A square, B with A's rows, both finite.
pub(crate) fn check_pair(
    what: &str,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    bname: &str,
) -> Result<()> {
    if a.nrows() != a.ncols() {
        return Err(Error::DimensionMismatch {
            what: format!("{what}: matrix A (must be square)"),
            expected: (a.nrows(), a.nrows()),
            found: a.shape(),
        });
    }
    if b.nrows() != a.nrows() {
        return Err(Error::DimensionMismatch {
            what: format!("{what}: matrix {bname} (must have as many rows as A)"),
            expected: (a.nrows(), b.ncols()),
            found: b.shape(),
        });
    }
    finite(&format!("{what}: matrix A"), a)?;
    finite(&format!("{what}: matrix {bname}"), b)
}

fn svd(what: &str, m: &DMatrix<f64>) -> Result<Vec<f64>> {
    singular_values(m).ok_or_else(|| not_converged(what, m.nrows().max(m.ncols())))
}

fn not_converged(what: &str, n: usize) -> Error {
    Error::NotConverged {
        what: format!("{what} (SVD iteration)"),
        iterations: n,
        residual: f64::NAN,
    }
}
