//! Conversions between the LTI types: the controllable canonical realisation of a transfer
//! function (tf → ss), and the transfer functions of a state-space model by eigenvalues and
//! zero dynamics (ss → tf).
//!
//! Both directions live here, next to the types, so that `tf.rs` and `ss.rs` never import each
//! other (as ControlSystemsBase keeps every conversion in `types/conversion.jl`).

use nalgebra::{DMatrix, DVector, RowDVector};

use crate::error::{Error, Result, check_index};
use crate::linalg::balance::frobenius;
use crate::linalg::eigen::{eigenvalues, eigenvalues_scaled};
use crate::linalg::tolerance::{DEPENDENT_VECTOR, rounding_bound};
use crate::poly::Poly;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

impl TransferFunction {
    /// A state-space realisation in controllable canonical form, in the transfer function's
    /// time domain.
    ///
    /// With `D(s) = s^n + a1 s^{n−1} + … + an` (after dividing by the leading coefficient) and
    /// `N(s) = b0 s^n + … + bn`: `A` has `−a1 … −an` in its first row and ones on the
    /// subdiagonal, `B = e1`, `C = [b1 − a1 b0, …, bn − an b0]`, `D = b0` (non-zero only for
    /// biproper transfer functions). A constant transfer function gives a model with no states.
    ///
    /// # Errors
    /// [`Error::Improper`] if `deg N > deg D`; [`Error::NonFinite`] for non-finite
    /// coefficients.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[1.0, 3.0], &[1.0, 3.0, 2.0])?;
    /// let ss = g.to_state_space()?;
    /// assert_eq!(ss.n_states(), 2);
    /// assert!(ss.transfer_function(0, 0)?.approx_eq(&g, 1e-12));
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn to_state_space(&self) -> Result<StateSpace> {
        self.check()?;
        if !self.is_proper() {
            return Err(Error::Improper {
                num_degree: self.num().degree(),
                den_degree: self.den().degree(),
            });
        }
        let n = self.den().degree();
        let lead = self.den().leading();
        let a: Vec<f64> = self.den().coeffs().iter().map(|c| c / lead).collect();
        // numerator padded to n + 1 coefficients
        let mut b = vec![0.0; n + 1];
        let nc = self.num().coeffs();
        if !self.num().is_zero() {
            for (i, &c) in nc.iter().enumerate() {
                b[n + 1 - nc.len() + i] = c / lead;
            }
        }
        let b0 = b[0];
        let mut am = DMatrix::<f64>::zeros(n, n);
        let mut bm = DMatrix::<f64>::zeros(n, 1);
        let mut cm = DMatrix::<f64>::zeros(1, n);
        for j in 0..n {
            am[(0, j)] = -a[j + 1];
            cm[(0, j)] = b[j + 1] - a[j + 1] * b0;
        }
        for i in 1..n {
            am[(i, i - 1)] = 1.0;
        }
        if n > 0 {
            bm[(0, 0)] = 1.0;
        }
        let dm = DMatrix::from_element(1, 1, b0);
        Ok(StateSpace::new(am, bm, cm, dm)?.in_domain(self.domain()))
    }
}

impl TryFrom<&TransferFunction> for StateSpace {
    type Error = Error;
    fn try_from(g: &TransferFunction) -> Result<StateSpace> {
        g.to_state_space()
    }
}

impl StateSpace {
    /// The transfer function from input `input` to output `output`.
    ///
    /// The denominator is `det(sI − A)`, the monic polynomial of A's eigenvalues (computed as in
    /// [`poles`](StateSpace::poles)). The numerator `N(s) = c adj(sI − A) b + d det(sI − A)` (c the
    /// row of C, b the column of B, d the entry of D) is computed from its roots, the zeros,
    /// never as a difference of two characteristic polynomials (scipy's `ss2tf` method, which
    /// loses all accuracy when ‖N‖ is small against ‖det(sI − A)‖):
    /// * `|d| ‖A‖ ≥ ‖b‖ ‖c‖`: `N(s) = d det(sI − (A − b c / d))`, the zeros being the
    ///   eigenvalues of `A − b c / d`;
    /// * otherwise `N = N₀ + d det(sI − A)` with `N₀ = c adj(sI − A) b` from the zero dynamics:
    ///   with the relative degree r (the first Markov parameter `m = c A^{r−1} b` above its
    ///   rounding error; exactly zero ones stay zero, so the dc motor's angle keeps relative
    ///   degree 3), `N₀(s) = m det(sI − X)`, where X is `A − b c A^r / m` restricted to
    ///   `ker [c; c A; …; c A^{r−1}]` (an orthonormal basis of it). If every Markov parameter
    ///   up to `c A^{n−1} b` is negligible, `N₀ = 0`.
    ///
    /// Against exact (rational-arithmetic) coefficients of random stable systems up to order 10,
    /// the coefficients are within 1e-13 normwise relative (`tests/lti_reference.rs`).
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad output or input index; [`Error::NotConverged`] if
    /// the eigenvalue iteration fails.
    pub fn transfer_function(&self, output: usize, input: usize) -> Result<TransferFunction> {
        check_index("output", output, self.n_outputs())?;
        check_index("input", input, self.n_inputs())?;
        let n = self.n_states();
        let d = self.d()[(output, input)];
        if n == 0 {
            return Ok(TransferFunction::new(&[d], &[1.0])?.in_domain(self.domain()));
        }
        let b: DVector<f64> = self.b().column(input).into_owned();
        let c: RowDVector<f64> = self.c().row(output).into_owned();
        let den = Poly::from_roots(&eigenvalues(self.a())?)?;
        let norm_a = frobenius(self.a().as_slice());
        let (nb, nc) = (frobenius(b.as_slice()), frobenius(c.as_slice()));
        let num = if d != 0.0 && d.abs() * norm_a >= nb * nc {
            let m = self.a() - &b * &c / d;
            Poly::from_roots(&eigenvalues(&m)?)?.scale(d)
        } else {
            let n0 = zero_dynamics_numerator(self.a(), &b, &c)?;
            &n0 + &den.scale(d)
        };
        if !num.is_finite() {
            return Err(Error::NotConverged {
                what: "transfer-function numerator (non-finite coefficients)".into(),
                iterations: 0,
                residual: f64::NAN,
            });
        }
        Ok(TransferFunction::from_polys(num, den)?.in_domain(self.domain()))
    }

    /// Every transfer function, `[output][input]`.
    ///
    /// # Errors
    /// As [`transfer_function`](Self::transfer_function).
    pub fn transfer_functions(&self) -> Result<Vec<Vec<TransferFunction>>> {
        (0..self.n_outputs())
            .map(|i| {
                (0..self.n_inputs())
                    .map(|j| self.transfer_function(i, j))
                    .collect()
            })
            .collect()
    }
}

/// `c adj(sI − A) b` of a SISO triple, from the Markov parameters and the zero dynamics (see
/// [`StateSpace::transfer_function`]).
fn zero_dynamics_numerator(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &RowDVector<f64>,
) -> Result<Poly> {
    let n = a.nrows();
    let abs_a = a.abs();
    let abs_b = b.abs();
    // rows c A^k (k < r) and the Markov parameters c A^k b, with a running rounding-error bound
    // 16 (n + 1)(k + 1) ε |c| |A|^k |b|
    let mut rows: Vec<RowDVector<f64>> = Vec::new();
    let mut w = c.clone();
    let mut w_abs = c.abs();
    let mut found = None;
    for k in 0..n {
        let mk = w.dot(&b.transpose());
        let bound = rounding_bound((n + 1) * (k + 1), w_abs.dot(&abs_b.transpose()));
        rows.push(w.clone());
        if mk != 0.0 && mk.abs() > bound {
            found = Some(mk);
            break;
        }
        w = &w * a;
        w_abs = &w_abs * &abs_a;
    }
    let Some(m) = found else {
        return Ok(Poly::zero());
    };
    let r = rows.len();
    if r == n {
        return Ok(Poly::constant(m));
    }
    // w_r = c A^r
    let wr = &rows[r - 1] * a;
    let basis = orthonormal_complement(&rows);
    let pa = a - b * &wr / m;
    let x = basis.transpose() * &pa * &basis;
    // zeros indistinguishable from 0 at the scale of A − b c A^r / m are exactly 0 (a motor's
    // speed output has the factor s of its angle's integrator)
    Ok(Poly::from_roots(&eigenvalues_scaled(&x, frobenius(pa.as_slice()))?)?.scale(m))
}

/// An orthonormal basis (as columns) of the vectors orthogonal to every given row: modified
/// Gram-Schmidt (twice) on the normalised rows, then completed greedily with the unit vectors
/// of largest residual.
fn orthonormal_complement(rows: &[RowDVector<f64>]) -> DMatrix<f64> {
    let n = rows[0].len();
    let mut q: Vec<DVector<f64>> = Vec::with_capacity(n);
    let project_out = |q: &[DVector<f64>], mut x: DVector<f64>| {
        for _ in 0..2 {
            for e in q {
                let t = e.dot(&x);
                x.axpy(-t, e, 1.0);
            }
        }
        x
    };
    for row in rows {
        let x = project_out(&q, row.transpose());
        let nx = x.norm();
        let scale = row.norm();
        if nx > DEPENDENT_VECTOR * scale && nx > 0.0 {
            q.push(x / nx);
        }
    }
    while q.len() < n {
        let (best, nbest) = (0..n)
            .map(|i| {
                let x = project_out(
                    &q,
                    DVector::from_fn(n, |k, _| if k == i { 1.0 } else { 0.0 }),
                );
                let nx = x.norm();
                (x, nx)
            })
            .fold((DVector::zeros(n), -1.0), |acc, cand| {
                if cand.1 > acc.1 { cand } else { acc }
            });
        q.push(best / nbest);
    }
    // the kernel has dimension n − r (the rows are independent when the Markov parameters
    // before the last are zero); should rounding have dropped a row, keep the last n − r
    let dim = n - rows.len().min(n);
    let cols = &q[n - dim..];
    let mut out = DMatrix::zeros(n, dim);
    for (j, col) in cols.iter().enumerate() {
        out.set_column(j, col);
    }
    out
}
