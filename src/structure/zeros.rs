//! Invariant zeros of a MIMO state-space model: the finite values of λ where the system
//! pencil `[[A − λI, B], [C, D]]` loses rank (the Rosenbrock pencil). For a minimal model they
//! are the transmission zeros; a non-minimal one adds its decoupling zeros (uncontrollable or
//! unobservable modes), as python-control's `zeros()` (SLICOT `AB08ND`) and MATLAB's `tzero`.
//!
//! **Method** (A. Emami-Naeini, P. Van Dooren, *Computation of zeros of linear multivariable
//! systems*, Automatica 18, 1982): the model is balanced by an exact power-of-two diagonal
//! similarity, then reduced by orthogonal transformations (`REDUCE`, applied to the model and
//! to its dual) until D has full row and column rank and the infinite zeros are gone; the
//! columns of `[C D]` are compressed to `[0 D_f]`, and the zeros are the eigenvalues of the
//! remaining regular pencil `A_f − λ B_f`, computed as those of `B_f⁻¹ A_f` (`B_f` is
//! invertible after the reduction, and well conditioned for the models met in practice: the
//! check below turns a singular one into an error rather than into wrong zeros).

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::error::{Error, Result};
use crate::linalg::balance::balanced_similarity;
use crate::linalg::eigen::eigenvalues;
use crate::linalg::orthogonal::left_singular;
use crate::linalg::tolerance::rounding_bound;
use crate::ss::StateSpace;

impl StateSpace {
    /// The invariant zeros, sorted by real part then imaginary part (python-control's
    /// `sys.zeros()`, MATLAB's `tzero`; for a SISO model the zeros of its transfer function
    /// together with any cancelled pole-zero pairs). See the [module docs](self) for the method.
    ///
    /// # Errors
    /// [`Error::NotConverged`] if an SVD or eigenvalue iteration fails; [`Error::Singular`]
    /// if the reduced pencil is singular to working precision.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // G(s) = (s + 3)(s − 1) / ((s + 1)(s + 2)(s + 4))
    /// let g = TransferFunction::new(&[1.0, 2.0, -3.0], &[1.0, 7.0, 14.0, 8.0])?.to_state_space()?;
    /// let z = g.zeros()?;
    /// assert!((z[0].re + 3.0).abs() < 1e-12 && (z[1].re - 1.0).abs() < 1e-12);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn zeros(&self) -> Result<Vec<Complex64>> {
        invariant_zeros(self)
    }

    /// The transmission zeros: the invariant zeros of a minimal realisation
    /// ([`minreal`](Self::minreal)), so cancelled pole-zero pairs are left out.
    ///
    /// # Errors
    /// As [`zeros`](Self::zeros) and [`minreal`](Self::minreal).
    pub fn transmission_zeros(&self) -> Result<Vec<Complex64>> {
        self.minreal()?.system.zeros()
    }
}

/// The quadruple being reduced.
struct Quad {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

fn invariant_zeros(sys: &StateSpace) -> Result<Vec<Complex64>> {
    let n = sys.n_states();
    if n == 0 {
        return Ok(Vec::new());
    }
    // exact power-of-two balancing of A, carried to B and C
    let (a, t) = balanced_similarity(sys.a());
    let mut b = sys.b().clone();
    let mut c = sys.c().clone();
    for i in 0..n {
        b.row_mut(i).unscale_mut(t[i]);
        c.column_mut(i).scale_mut(t[i]);
    }
    let d = sys.d().clone();
    let norm = (a.norm_squared() + b.norm_squared() + c.norm_squared() + d.norm_squared()).sqrt();
    let tol = rounding_bound(n + sys.n_inputs().max(sys.n_outputs()), norm);
    // step 1: REDUCE on the model; step 2: on the dual of the result
    let Some(r) = reduce(Quad { a, b, c, d }, tol)? else {
        return Ok(Vec::new());
    };
    let dual = Quad {
        a: r.a.transpose(),
        b: r.c.transpose(),
        c: r.b.transpose(),
        d: r.d.transpose(),
    };
    let Some(r) = reduce(dual, tol)? else {
        return Ok(Vec::new());
    };
    let nf = r.a.nrows();
    if nf == 0 {
        return Ok(Vec::new());
    }
    // step 3: [C D] W = [0 D_f]; A_f = ([A B] W)[:, ..nf], B_f = ([I 0] W)[:, ..nf]
    let cd = hcat(&r.c, &r.d);
    let (w, _) = null_first(&cd, tol)?;
    let ab = hcat(&r.a, &r.b);
    let af = (ab * &w).columns(0, nf).into_owned();
    let bf = w.view((0, 0), (nf, nf)).into_owned();
    let lu = nalgebra::FullPivLU::new(bf);
    if !crate::linalg::condition::well_conditioned(&lu) {
        return Err(Error::Singular {
            what: "invariant zeros: the reduced pencil A_f − λ B_f has a singular B_f".into(),
        });
    }
    let m_f = lu.solve(&af).ok_or_else(|| Error::Singular {
        what: "invariant zeros: B_f⁻¹ A_f".into(),
    })?;
    // the balancing was a similarity: the eigenvalues need no correction
    eigenvalues(&m_f)
}

/// `REDUCE` of Emami-Naeini and Van Dooren: repeatedly compress the rows of D (σ = its rank);
/// if D has full row rank, stop; otherwise compress the columns of the rows of C below D's
/// rank (ρ = their rank) and drop the ρ states they determine. `None` when the model has no
/// finite zeros at all (ν = 0).
fn reduce(mut q: Quad, tol: f64) -> Result<Option<Quad>> {
    loop {
        let n = q.a.nrows();
        let (p, m) = q.d.shape();
        // compress the rows of D: Uᵀ D = [D̄; 0]
        let (u, s) = svd_left(&q.d)?;
        let sigma = s.iter().filter(|&&v| v > tol).count();
        let d = u.transpose() * &q.d;
        let c = u.transpose() * &q.c;
        let dbar = d.rows(0, sigma).into_owned();
        let cbar = c.rows(0, sigma).into_owned();
        if sigma == p || n == 0 {
            return Ok(Some(Quad {
                a: q.a,
                b: q.b,
                c: cbar,
                d: dbar,
            }));
        }
        let ctilde = c.rows(sigma, p - sigma).into_owned();
        // compress the columns of C̃: C̃ V = [0, S], S of full column rank ρ
        let (v, rho) = null_first(&ctilde, tol)?;
        if rho == 0 {
            return Ok(Some(Quad {
                a: q.a,
                b: q.b,
                c: cbar,
                d: dbar,
            }));
        }
        let nu = n - rho;
        if nu == 0 {
            return Ok(None);
        }
        // [[Vᵀ, 0], [0, I_σ]] [[A, B], [C̄, D̄]] [[V, 0], [0, I_m]]
        let av = v.transpose() * &q.a * &v;
        let bv = v.transpose() * &q.b;
        let cv = &cbar * &v;
        let a_new = av.view((0, 0), (nu, nu)).into_owned();
        let b_new = bv.rows(0, nu).into_owned();
        let mut c_new = DMatrix::zeros(rho + sigma, nu);
        c_new
            .rows_mut(0, rho)
            .copy_from(&av.view((nu, 0), (rho, nu)));
        c_new.rows_mut(rho, sigma).copy_from(&cv.columns(0, nu));
        let mut d_new = DMatrix::zeros(rho + sigma, m);
        d_new.rows_mut(0, rho).copy_from(&bv.rows(nu, rho));
        d_new.rows_mut(rho, sigma).copy_from(&dbar);
        q = Quad {
            a: a_new,
            b: b_new,
            c: c_new,
            d: d_new,
        };
    }
}

/// Left singular vectors (full, square) and singular values of M, largest first.
fn svd_left(m: &DMatrix<f64>) -> Result<(DMatrix<f64>, Vec<f64>)> {
    left_singular(m).ok_or_else(|| Error::NotConverged {
        what: "invariant zeros: SVD iteration".into(),
        iterations: m.nrows().max(m.ncols()),
        residual: f64::NAN,
    })
}

/// An orthogonal W (k×k, M is r×k) whose first columns span the null space of M and whose last
/// `rank M` columns its row space, so that `M W = [0, S]` with S of full column rank; and the
/// rank.
fn null_first(m: &DMatrix<f64>, tol: f64) -> Result<(DMatrix<f64>, usize)> {
    let k = m.ncols();
    // right singular vectors of M = left singular vectors of Mᵀ
    let (v, s) = svd_left(&m.transpose())?;
    let rank = s.iter().filter(|&&x| x > tol).count();
    let order: Vec<usize> = (rank..k).chain(0..rank).collect();
    Ok((v.select_columns(&order), rank))
}

fn hcat(x: &DMatrix<f64>, y: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(x.nrows(), x.ncols() + y.ncols());
    out.view_mut((0, 0), x.shape()).copy_from(x);
    out.view_mut((0, x.ncols()), y.shape()).copy_from(y);
    out
}
