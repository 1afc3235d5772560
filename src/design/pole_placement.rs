//! Pole placement by state feedback: find K so that `A − B K` has the requested eigenvalues.
//!
//! | inputs | method | function |
//! |---|---|---|
//! | one | Ackermann's formula `K = e_nᵀ 𝒞⁻¹ φ(A)`, evaluated in controller-Hessenberg coordinates | [`acker`] (and [`place`] for one input) |
//! | several | robust placement by Tits and Yang (scipy's `place_poles(method="YT")`, python-control's `place`) | [`place`] |
//!
//! **Ackermann's formula, well evaluated.** `𝒞 = [b, A b, …, A^{n−1} b]` is never formed. An
//! orthogonal `Q` brings `(A, b)` to controller-Hessenberg form `H = Qᵀ A Q` upper Hessenberg,
//! `Qᵀ b = β e₁` (a Householder reflection, then nalgebra's Hessenberg reduction, which keeps
//! `e₁`); there `𝒞_H` is upper triangular with last diagonal entry `β Π hᵢ₊₁,ᵢ`, so
//! `K_H = e_nᵀ φ(H) / (β Π hᵢ₊₁,ᵢ)` — a row vector times n factors `H − pᵢ I` (a conjugate pair as
//! one real quadratic) — and `K = K_H Qᵀ`. Repeated poles are fine.
//!
//! **Robust MIMO placement** (A. L. Tits, Y. Yang, *Globally convergent algorithms for robust
//! pole assignment by state feedback*, IEEE TAC 41, 1996): with `B = [U₀ U₁] [Z; 0]`, each
//! closed-loop eigenvector `xⱼ` must lie in the null space of `U₁ᵀ (A − pⱼ I)`; the vectors are
//! chosen there, a pair at a time, to maximise `|det X|` (well-conditioned eigenvectors make the
//! placed poles insensitive), and then `K = Z⁻¹ U₀ᵀ (A − X Λ X⁻¹)`. This follows scipy's
//! implementation (update order, tolerances `rtol = 1e-3`, `maxiter = 30`) step by step.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::error::{Error, Result, check_finite};
use crate::linalg::eigen::eigenvalues;
use crate::linalg::orthogonal::{complement, full_qr, full_svd};
use crate::linalg::tolerance::{CONJUGATE_PAIRING, REAL_ROOT, rounding_bound};
use crate::structure::controllable_staircase;

/// The gain K of the state feedback `u = −K x` that gives `A − B K` the eigenvalues `poles`
/// (python-control's `place(A, B, p)`): Ackermann's formula ([`acker`]) for one input, the
/// robust method of Tits and Yang for several (see the [module docs](self)).
///
/// # Errors
/// [`Error::DimensionMismatch`] for bad shapes or a wrong number of poles;
/// [`Error::NonFinite`]; [`Error::Invalid`] if the complex poles do not come in conjugate pairs
/// or (several inputs) a pole is repeated more often than `rank B`;
/// [`Error::Uncontrollable`] naming a mode B cannot move; [`Error::Singular`] if the
/// eigenvector matrix is singular (the poles cannot be placed with this B).
///
/// ```
/// use dynsys::design::place;
/// use dynsys::prelude::*;
/// use nalgebra::dmatrix;
/// // two inputs, three states: poles at −3, −2, −1 (sorted as `poles()` sorts them)
/// let a = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; 1.0, 2.0, 3.0];
/// let b = dmatrix![0.0, 1.0; 1.0, 0.0; 0.0, 1.0];
/// let want = [-3.0, -2.0, -1.0].map(|p| Complex64::new(p, 0.0));
/// let k = place(&a, &b, &want)?;
/// let poles = StateSpace::new(&a - &b * &k, b.clone(), dmatrix![1.0, 0.0, 0.0], dmatrix![0.0, 0.0])?.poles()?;
/// for (p, w) in poles.iter().zip(&want) {
///     assert!((p - w).norm() < 1e-10);
/// }
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn place(a: &DMatrix<f64>, b: &DMatrix<f64>, poles: &[Complex64]) -> Result<DMatrix<f64>> {
    check("place", a, b, poles)?;
    if b.ncols() == 1 {
        return acker(a, b, poles);
    }
    check_controllable("place", a, b)?;
    let poles = ordered(poles)?;
    robust(a, b, &poles)
}

/// Ackermann's formula for a single-input model (python-control's `acker(A, B, p)`), evaluated
/// in controller-Hessenberg coordinates (see the [module docs](self)): the gain K with
/// `eig(A − B K) = poles`, repeated poles allowed.
///
/// # Errors
/// As [`place`]; [`Error::Invalid`] if B has more than one column.
///
/// ```
/// use dynsys::design::acker;
/// use dynsys::prelude::*;
/// use nalgebra::dmatrix;
/// // a double integrator with both poles at −2: K = [4, 4] (s² + 4 s + 4)
/// let k = acker(&dmatrix![0.0, 1.0; 0.0, 0.0], &dmatrix![0.0; 1.0], &[Complex64::new(-2.0, 0.0); 2])?;
/// assert!((k - dmatrix![4.0, 4.0]).norm() < 1e-14);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn acker(a: &DMatrix<f64>, b: &DMatrix<f64>, poles: &[Complex64]) -> Result<DMatrix<f64>> {
    check("acker", a, b, poles)?;
    if b.ncols() != 1 {
        return Err(Error::Invalid {
            what: format!(
                "acker: Ackermann's formula needs a single input, B has {} columns (use place)",
                b.ncols()
            ),
        });
    }
    let poles = ordered(poles)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(DMatrix::zeros(1, 0));
    }
    // H₀ b = β e₁ (Householder), then the Hessenberg form of H₀ A H₀ (its Q keeps e₁)
    let bv = b.column(0).into_owned();
    let beta = -bv[0].signum() * bv.norm();
    let mut v = bv.clone();
    v[0] -= beta;
    let vv = v.norm_squared();
    let h0 = if vv == 0.0 {
        DMatrix::identity(n, n)
    } else {
        DMatrix::identity(n, n) - &v * v.transpose() * (2.0 / vv)
    };
    let (qh, h) = nalgebra::linalg::Hessenberg::new(&h0 * a * &h0).unpack();
    let q = &h0 * qh;
    // controllable iff every subdiagonal entry is non-zero (and b ≠ 0)
    let scale = (a.norm_squared() + b.norm_squared()).sqrt();
    let tol = crate::linalg::tolerance::staircase_tolerance(n, scale);
    let mut pivot = beta.abs();
    for i in 0..n - 1 {
        pivot = pivot.min(h[(i + 1, i)].abs());
    }
    if pivot <= tol {
        check_controllable("acker", a, b)?;
    }
    // e_nᵀ φ(H), φ(s) = Π (s − pᵢ), pairs as s² − 2 Re p s + |p|²
    let mut row = DVector::<f64>::zeros(n).transpose();
    row[n - 1] = 1.0;
    let mut k = 0;
    while k < poles.len() {
        let p = poles[k];
        if p.im == 0.0 {
            row = &row * &h - &row * p.re;
            k += 1;
        } else {
            let rh = &row * &h;
            row = &rh * &h - &rh * (2.0 * p.re) + &row * p.norm_sqr();
            k += 2;
        }
    }
    let mut denom = beta;
    for i in 0..n - 1 {
        denom *= h[(i + 1, i)];
    }
    let kh = row / denom;
    let gain = kh * q.transpose();
    finite_gain("acker", DMatrix::from_row_slice(1, n, gain.as_slice()))
}

fn finite_gain(what: &str, k: DMatrix<f64>) -> Result<DMatrix<f64>> {
    if k.iter().all(|v| v.is_finite()) {
        Ok(k)
    } else {
        Err(Error::Singular {
            what: format!("{what}: the gain overflows (the model is nearly uncontrollable)"),
        })
    }
}

// ---------------------------------------------------------------------------------------------
// checks

fn check(what: &str, a: &DMatrix<f64>, b: &DMatrix<f64>, poles: &[Complex64]) -> Result<()> {
    crate::structure::controllability::check_pair(what, a, b, "B")?;
    let n = a.nrows();
    if poles.len() != n {
        return Err(Error::DimensionMismatch {
            what: format!("{what}: the requested poles (one per state)"),
            expected: (n, 1),
            found: (poles.len(), 1),
        });
    }
    for (i, p) in poles.iter().enumerate() {
        check_finite(&format!("{what}: pole {i} (re, im)"), &[p.re, p.im])?;
    }
    Ok(())
}

fn check_controllable(what: &str, a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<()> {
    let st = controllable_staircase(a, b)?;
    match st.uncontrollable_modes()?.first() {
        Some(&pole) => Err(Error::Uncontrollable {
            what: format!("{what}: B cannot move every eigenvalue of A"),
            pole,
        }),
        None => Ok(()),
    }
}

/// Poles in scipy's order: the real ones sorted, then each complex pair as (p, p̄) with
/// `Im p < 0`, the pairs sorted by real then imaginary part; pairs made exactly conjugate.
fn ordered(poles: &[Complex64]) -> Result<Vec<Complex64>> {
    let scale = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let is_real = |p: &Complex64| p.im.abs() <= REAL_ROOT * scale.max(f64::MIN_POSITIVE);
    let mut real: Vec<f64> = poles.iter().filter(|p| is_real(p)).map(|p| p.re).collect();
    real.sort_by(f64::total_cmp);
    let mut lower: Vec<Complex64> = poles
        .iter()
        .filter(|p| !is_real(p) && p.im < 0.0)
        .copied()
        .collect();
    let mut upper: Vec<Complex64> = poles
        .iter()
        .filter(|p| !is_real(p) && p.im > 0.0)
        .copied()
        .collect();
    lower.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    let mut out: Vec<Complex64> = real.into_iter().map(|r| Complex64::new(r, 0.0)).collect();
    for p in lower {
        let partner = upper
            .iter()
            .position(|q| (q.conj() - p).norm() <= CONJUGATE_PAIRING * p.norm())
            .ok_or_else(|| Error::Invalid {
                what: format!(
                    "pole placement: the complex pole {} {:+}j has no conjugate partner",
                    p.re, p.im
                ),
            })?;
        let q = upper.remove(partner);
        let mid = Complex64::new(0.5 * (p.re + q.re), 0.5 * (p.im - q.im));
        out.push(mid);
        out.push(mid.conj());
    }
    if let Some(q) = upper.first() {
        return Err(Error::Invalid {
            what: format!(
                "pole placement: the complex pole {} {:+}j has no conjugate partner",
                q.re, q.im
            ),
        });
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Tits–Yang

type CMatrix = DMatrix<Complex64>;

fn to_c(m: &DMatrix<f64>) -> CMatrix {
    m.map(|v| Complex64::new(v, 0.0))
}

/// numpy's `allclose(x, 0)`: every entry within `1e-8` (its default `atol`).
fn near_zero<T: nalgebra::ComplexField<RealField = f64>>(x: &DMatrix<T>) -> bool {
    x.iter().all(|v| v.clone().modulus() <= ALLCLOSE_ATOL)
}

/// numpy's `allclose(a, b)` for two non-negative numbers: `|a − b| ≤ 1e-8 + 1e-5 |b|`.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= ALLCLOSE_ATOL + ALLCLOSE_RTOL * b.abs()
}

/// numpy's `allclose` defaults, which scipy's `place_poles` uses for its decisions (a kernel
/// projection that vanishes, two singular values that coincide).
const ALLCLOSE_ATOL: f64 = 1e-8;
const ALLCLOSE_RTOL: f64 = 1e-5;

/// scipy's `place_poles` defaults: stop when `|det X|` changes by less than 1e-3 (relative)
/// over a sweep, at most 30 sweeps; the sweeps only improve the conditioning of X, the poles
/// are placed exactly either way.
const YT_RTOL: f64 = 1e-3;
const YT_MAX_SWEEPS: usize = 30;

fn robust(a: &DMatrix<f64>, b: &DMatrix<f64>, poles: &[Complex64]) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    let (u, z) = full_qr(b);
    let rank = crate::structure::numerical_rank(b)?.rank;
    for p in poles {
        let mult = poles.iter().filter(|q| *q == p).count();
        if mult > rank {
            return Err(Error::Invalid {
                what: format!(
                    "place: the pole {} {:+}j is requested {mult} times, more than rank B = {rank}",
                    p.re, p.im
                ),
            });
        }
    }
    let cannot = || Error::Singular {
        what: "place: the closed-loop eigenvector matrix is singular (the poles cannot be \
               placed with this B)"
            .into(),
    };
    let k = if rank == n {
        // B has full row rank: A − B K = D, D the real block-diagonal form of the poles,
        // K = Bᵀ (B Bᵀ)⁻¹ (A − D), the least-norm solution (scipy's lstsq)
        let d = real_block_diagonal(poles);
        let bbt = b * b.transpose();
        let y = bbt.lu().solve(&(a - d)).ok_or_else(cannot)?;
        b.transpose() * y
    } else {
        let u0 = u.columns(0, rank).into_owned();
        let u1 = u.columns(rank, n - rank).into_owned();
        let z = z.rows(0, rank).into_owned();
        let (ker, mut x) = kernels(a, &u1, poles);
        if rank > 1 {
            yt_loop(&ker, &mut x, poles);
        }
        gain_from_eigenvectors(a, &u0, &z, &x, poles).ok_or_else(cannot)?
    };
    let k = finite_gain("place", k)?;
    // the poles placed must be the poles asked for
    let got = eigenvalues(&(a - b * &k))?;
    let scale = poles.iter().fold(1.0f64, |m, p| m.max(p.norm()));
    for p in poles {
        let d = got.iter().fold(f64::INFINITY, |m, g| m.min((g - p).norm()));
        if d > PLACEMENT_CHECK * scale {
            return Err(cannot());
        }
    }
    Ok(k)
}

/// `K = Z⁻¹ U₀ᵀ (A − X Λ X⁻¹)` (a pair's columns `(x_r, x_i)` of X become `x_r ∓ i x_i`);
/// `None` if X or Z is singular. For `rank B < m`, `Z⁻¹` is the least-norm `Zᵀ (Z Zᵀ)⁻¹`.
fn gain_from_eigenvectors(
    a: &DMatrix<f64>,
    u0: &DMatrix<f64>,
    z: &DMatrix<f64>,
    x: &DMatrix<f64>,
    poles: &[Complex64],
) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let mut xc = to_c(x);
    let mut j = 0;
    while j < n {
        if poles[j].im != 0.0 && j + 1 < n {
            for i in 0..n {
                let (re, im) = (x[(i, j)], x[(i, j + 1)]);
                xc[(i, j)] = Complex64::new(re, -im);
                xc[(i, j + 1)] = Complex64::new(re, im);
            }
            j += 2;
        } else {
            j += 1;
        }
    }
    // M = X Λ X⁻¹ (solve Xᵀ Mᵀ = Λ Xᵀ)
    let lambda = DMatrix::from_diagonal(&DVector::from_column_slice(poles));
    let lu = xc.transpose().full_piv_lu();
    let umin = lu
        .u()
        .diagonal()
        .iter()
        .fold(f64::INFINITY, |m, v| m.min(v.norm()));
    if umin <= rounding_bound(n, xc.norm()) {
        return None;
    }
    let m = lu.solve(&(&lambda * xc.transpose()))?.transpose();
    let rhs = to_c(&u0.transpose()) * (to_c(a) - m);
    let zc = to_c(z);
    let k = if z.nrows() == z.ncols() {
        zc.lu().solve(&rhs)?
    } else {
        zc.transpose() * (&zc * zc.transpose()).lu().solve(&rhs)?
    };
    Some(k.map(|v| v.re))
}

/// The real block-diagonal matrix with the given (ordered) eigenvalues: `Re p` on the diagonal,
/// `[[Re p, −Im p], [Im p, Re p]]` for a pair `(p, p̄)`.
fn real_block_diagonal(poles: &[Complex64]) -> DMatrix<f64> {
    let n = poles.len();
    let mut d = DMatrix::zeros(n, n);
    let mut j = 0;
    while j < n {
        let p = poles[j];
        d[(j, j)] = p.re;
        if p.im != 0.0 && j + 1 < n {
            d[(j, j + 1)] = -p.im;
            d[(j + 1, j + 1)] = p.re;
            d[(j + 1, j)] = p.im;
            j += 2;
        } else {
            j += 1;
        }
    }
    d
}

/// A computed closed-loop pole must be within `1e-6` (relative to the largest requested) of
/// the requested one, else the placement failed: well-placed poles are off by the eigenvector
/// conditioning times ε, far below that.
const PLACEMENT_CHECK: f64 = 1e-6;

/// Orthonormal bases of the null spaces of `U₁ᵀ(A − pⱼ I)` (computed as scipy does, as the
/// complement of the columns of `(U₁ᵀ(A − pⱼ I))ᵀ` — for a complex pole that is the null
/// space at its conjugate) and the initial X: each kernel's normalised column sum, a complex
/// one split into real and imaginary parts.
fn kernels(
    a: &DMatrix<f64>,
    u1: &DMatrix<f64>,
    poles: &[Complex64],
) -> (Vec<CMatrix>, DMatrix<f64>) {
    let n = a.nrows();
    let mut ker = Vec::with_capacity(n);
    let mut x = DMatrix::<f64>::zeros(n, n);
    let mut j = 0;
    while j < n {
        let p = poles[j];
        let mut shifted = to_c(a);
        for i in 0..n {
            shifted[(i, i)] -= p;
        }
        let space = (to_c(&u1.transpose()) * shifted).transpose();
        let kj = complement(&space);
        let sum = DVector::from_fn(n, |i, _| kj.row(i).sum());
        let t = &sum / Complex64::new(sum.norm(), 0.0);
        if p.im != 0.0 {
            x.set_column(j, &t.map(|v| v.re));
            x.set_column(j + 1, &t.map(|v| v.im));
            ker.push(kj.clone());
            ker.push(kj);
            j += 2;
        } else {
            x.set_column(j, &t.map(|v| v.re));
            ker.push(kj);
            j += 1;
        }
    }
    (ker, x)
}

/// The pairs (i, j) each sweep updates, in scipy's order (`_YT_loop`), 0-based; `(0, 0)` is a
/// rank-one (KNV method 0) update of the first, real, pole.
fn update_order(poles: &[Complex64]) -> Vec<(usize, usize)> {
    let n = poles.len();
    let nb_real = poles.iter().filter(|p| p.im == 0.0).count();
    let hnb = nb_real / 2;
    let odd = nb_real % 2;
    let first_real = poles.first().is_some_and(|p| p.im == 0.0);
    let r_comp: Vec<usize> = (nb_real + 1..=n).step_by(2).collect();
    let mut order: Vec<(usize, usize)> = Vec::new();
    if nb_real > 0 {
        order.push((nb_real, 1));
    }
    for r in 1..(hnb + odd).max(1) {
        order.push((2 * r, 2 * r + 1));
    }
    let comp = |order: &mut Vec<(usize, usize)>| {
        for &r in &r_comp {
            order.push((r, r + 1));
        }
    };
    comp(&mut order);
    for r in 1..=hnb {
        order.push((2 * r - 1, 2 * r));
    }
    if hnb == 0 && first_real {
        order.push((1, 1));
    }
    comp(&mut order);
    for j in 2..(hnb + odd).max(2) {
        for i in 1..=hnb {
            order.push((i, i + j));
        }
    }
    if hnb == 0 && first_real {
        order.push((1, 1));
    }
    comp(&mut order);
    for j in 2..(hnb + odd).max(2) {
        for i in hnb + 1..=nb_real {
            let mut idx = i + j;
            if idx > nb_real {
                idx = i + j - nb_real;
            }
            order.push((i, idx));
        }
    }
    if hnb == 0 && first_real {
        order.push((1, 1));
    }
    comp(&mut order);
    for i in 1..=hnb {
        order.push((i, i + hnb));
    }
    if hnb == 0 && first_real {
        order.push((1, 1));
    }
    comp(&mut order);
    order.into_iter().map(|(i, j)| (i - 1, j - 1)).collect()
}

fn det_abs(x: &DMatrix<f64>) -> f64 {
    x.clone().lu().determinant().abs()
}

fn without(x: &DMatrix<f64>, cols: &[usize]) -> DMatrix<f64> {
    let keep: Vec<usize> = (0..x.ncols()).filter(|c| !cols.contains(c)).collect();
    x.select_columns(&keep)
}

fn yt_loop(ker: &[CMatrix], x: &mut DMatrix<f64>, poles: &[Complex64]) {
    let order = update_order(poles);
    let floor = f64::EPSILON.sqrt();
    for _ in 0..YT_MAX_SWEEPS {
        let before = det_abs(x);
        for &(i, j) in &order {
            if i == j {
                knv0(ker, x, i);
            } else {
                let (q, _) = full_qr(&without(x, &[i, j]));
                if poles[i].im == 0.0 {
                    yt_real(ker, &q, x, i, j);
                } else {
                    yt_complex(ker, &q, x, i, j);
                }
            }
        }
        let after = det_abs(x).max(floor);
        if ((after - before) / after).abs() < YT_RTOL && after > floor {
            return;
        }
    }
}

/// Kautsky–Nichols–Van Dooren method 0 for column j (real pole): the projection onto the
/// kernel of the direction orthogonal to the other columns.
fn knv0(ker: &[CMatrix], x: &mut DMatrix<f64>, j: usize) {
    let n = x.nrows();
    let (q, _) = full_qr(&without(x, &[j]));
    let kr = ker[j].map(|v| v.re);
    let yj = &kr * kr.transpose() * q.column(n - 1);
    if !near_zero(&DMatrix::from_column_slice(n, 1, yj.as_slice())) {
        x.set_column(j, &(&yj / yj.norm()));
    }
}

/// Tits–Yang, a pair of real poles (their section 6.1).
fn yt_real(ker: &[CMatrix], q: &DMatrix<f64>, x: &mut DMatrix<f64>, i: usize, j: usize) {
    let n = x.nrows();
    let u = q.column(n - 2).into_owned();
    let v = q.column(n - 1).into_owned();
    let (ki, kj) = (ker[i].map(|c| c.re), ker[j].map(|c| c.re));
    let m = ki.transpose() * (&u * v.transpose() - &v * u.transpose()) * &kj;
    let Some((um, sm, vm)) = full_svd(&m) else {
        return;
    };
    let (mu1, mu2) = (um.column(0).into_owned(), um.column(1).into_owned());
    let (nu1, nu2) = (vm.column(0).into_owned(), vm.column(1).into_owned());
    let mut xij = DVector::zeros(2 * n);
    xij.rows_mut(0, n).copy_from(&x.column(i));
    xij.rows_mut(n, n).copy_from(&x.column(j));
    let kmn = if !close(sm[0], sm[1]) {
        let mut k = DMatrix::zeros(2 * n, 1);
        k.view_mut((0, 0), (n, 1)).copy_from(&(&ki * &mu1));
        k.view_mut((n, 0), (n, 1)).copy_from(&(&kj * &nu1));
        k
    } else {
        let mut k = DMatrix::zeros(2 * n, 2);
        k.view_mut((0, 0), (n, 1)).copy_from(&(&ki * &mu1));
        k.view_mut((0, 1), (n, 1)).copy_from(&(&ki * &mu2));
        k.view_mut((n, 0), (n, 1)).copy_from(&(&kj * &nu1));
        k.view_mut((n, 1), (n, 1)).copy_from(&(&kj * &nu2));
        k
    };
    let t = &kmn * (kmn.transpose() * &xij);
    if !near_zero(&DMatrix::from_column_slice(2 * n, 1, t.as_slice())) {
        let scale = 2f64.sqrt() / t.norm();
        let t = t * scale;
        x.set_column(i, &t.rows(0, n));
        x.set_column(j, &t.rows(n, n));
    } else {
        x.set_column(i, &kmn.column(0).rows(0, n));
        x.set_column(j, &kmn.column(0).rows(n, n));
    }
}

/// Tits–Yang, a complex pair (their section 6.2).
fn yt_complex(ker: &[CMatrix], q: &DMatrix<f64>, x: &mut DMatrix<f64>, i: usize, j: usize) {
    let n = x.nrows();
    let s2 = 2f64.sqrt();
    let u = DVector::from_fn(n, |r, _| {
        Complex64::new(s2 * q[(r, n - 2)], s2 * q[(r, n - 1)])
    });
    let kij = &ker[i];
    let uu = &u * u.adjoint() - u.conjugate() * u.transpose();
    let m = kij.adjoint() * uu * kij;
    // m is Hermitian: eigenvalues real, sorted by magnitude
    let hermitian = (&m + m.adjoint()) * Complex64::new(0.5, 0.0);
    if hermitian
        .iter()
        .any(|v| !(v.re.is_finite() && v.im.is_finite()))
    {
        return;
    }
    let budget = crate::linalg::eigen::schur_budget(hermitian.nrows());
    let Some(eig) = nalgebra::SymmetricEigen::try_new(hermitian, f64::EPSILON, budget) else {
        return;
    };
    let mut idx: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    idx.sort_by(|&a, &b| {
        eig.eigenvalues[a]
            .abs()
            .total_cmp(&eig.eigenvalues[b].abs())
    });
    let last = idx[idx.len() - 1];
    let kmu = if idx.len() < 2
        || !close(
            eig.eigenvalues[last].abs(),
            eig.eigenvalues[idx[idx.len() - 2]].abs(),
        ) {
        let v = kij * eig.eigenvectors.column(last);
        CMatrix::from_column_slice(n, 1, v.as_slice())
    } else {
        let second = idx[idx.len() - 2];
        let mut mu = CMatrix::zeros(kij.ncols(), 2);
        mu.set_column(0, &eig.eigenvectors.column(last));
        mu.set_column(1, &eig.eigenvectors.column(second));
        kij * mu
    };
    let tm = DVector::from_fn(n, |r, _| Complex64::new(x[(r, i)], x[(r, j)]));
    let t = &kmu * (kmu.adjoint() * tm);
    if !near_zero(&CMatrix::from_column_slice(n, 1, t.as_slice())) {
        let t = &t / Complex64::new(t.norm(), 0.0);
        x.set_column(i, &t.map(|v| v.re));
        x.set_column(j, &t.map(|v| v.im));
    } else {
        x.set_column(i, &kmu.column(0).map(|v| v.re));
        x.set_column(j, &kmu.column(0).map(|v| v.im));
    }
}
