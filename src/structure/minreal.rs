//! Minimal realisations: cancelling common roots of a transfer function, and removing the
//! uncontrollable and unobservable parts of a state-space model (the Kalman decomposition by
//! orthogonal staircases) — with what was removed.
//!
//! Models built by connecting blocks carry states that cancel: the unity-feedback loop
//! `L / (1 + L)` written with transfer-function arithmetic has `L`'s denominator in both its
//! numerator and denominator, and its poles then include `L`'s open-loop poles (an integrator
//! among them makes `is_stable` say no). `minreal` takes them out.

use num_complex::Complex64;

use super::controllability::{controllable_staircase, controllable_staircase_with};
use crate::error::{Error, Result};
use crate::linalg::tolerance::{TF_CANCELLATION, TF_CANCELLATION_FLOOR};
use crate::poly::Poly;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// A minimal realisation of a state-space model and the modes removed to get it.
#[derive(Debug, Clone, PartialEq)]
pub struct MinimalRealization {
    /// The minimal model (the same transfer functions, `n_states` at most the original's).
    pub system: StateSpace,
    /// Eigenvalues of the uncontrollable part, removed first.
    pub uncontrollable: Vec<Complex64>,
    /// Eigenvalues of the unobservable part of what was controllable, removed second.
    pub unobservable: Vec<Complex64>,
}

impl MinimalRealization {
    /// Number of states removed.
    pub fn n_removed(&self) -> usize {
        self.uncontrollable.len() + self.unobservable.len()
    }
}

/// A transfer function with its common pole-zero pairs cancelled.
#[derive(Debug, Clone, PartialEq)]
pub struct PoleZeroCancellation {
    /// The reduced transfer function (the same gain at high frequency).
    pub system: TransferFunction,
    /// The cancelled roots, one per pole-zero pair: the common value the factor was built
    /// from.
    pub cancelled: Vec<Complex64>,
}

impl StateSpace {
    /// A minimal realisation (python-control's `minreal`, MATLAB's `minreal`): the
    /// controllability staircase of `(A, B)` removes the uncontrollable part, then the staircase
    /// of the dual `(A_cᵀ, C_cᵀ)` the unobservable part of the rest. Both use orthogonal
    /// transformations and the default rank tolerance `max(n², 16 n) ε ‖[A, B]‖_F` (SLICOT's
    /// for `tb01pd`, which python-control calls). D is unchanged.
    ///
    /// # Errors
    /// [`Error::NotConverged`] if an SVD or eigenvalue iteration fails.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // L = 10 / (s (s + 2)): the loop L / (1 + L) built with transfer functions has order 4
    /// let l = TransferFunction::new(&[10.0], &[1.0, 2.0, 0.0])?;
    /// let cl = &l / (1.0 + &l);
    /// let ss = cl.to_state_space()?;
    /// assert_eq!(ss.n_states(), 4);
    /// assert!(!ss.is_stable()?);                     // L's integrator is still a pole
    /// let min = ss.minreal()?;
    /// assert_eq!(min.system.n_states(), 2);          // s² + 2 s + 10
    /// assert!(min.system.is_stable()?);
    /// assert_eq!(min.n_removed(), 2);                // the poles 0 and −2 of L
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn minreal(&self) -> Result<MinimalRealization> {
        let ctrb = controllable_staircase(self.a(), self.b())?;
        let part = controllable_part(self, &ctrb)?;
        let obsv = controllable_staircase(&part.a().transpose(), &part.c().transpose())?;
        finish(self, ctrb, part, obsv)
    }

    /// [`minreal`](Self::minreal) with a relative rank tolerance: a singular value of a
    /// staircase block counts as zero when it is at most `tol ‖[A, B]‖_F` (`‖[Aᵀ, Cᵀ]‖_F` for
    /// the observability step).
    ///
    /// # Errors
    /// As [`minreal`](Self::minreal); [`Error::InvalidParameter`] for a negative `tol`.
    pub fn minreal_with(&self, tol: f64) -> Result<MinimalRealization> {
        let ctrb = controllable_staircase_with(self.a(), self.b(), tol)?;
        let part = controllable_part(self, &ctrb)?;
        let obsv = controllable_staircase_with(&part.a().transpose(), &part.c().transpose(), tol)?;
        finish(self, ctrb, part, obsv)
    }
}

/// `(A_c, B_c, C Q₁[:, ..n_c], D)` of the controllability staircase.
fn controllable_part(
    sys: &StateSpace,
    st: &super::controllability::Staircase,
) -> Result<StateSpace> {
    let k = st.n_controllable;
    let (a, b) = st.controllable();
    let c = (sys.c() * &st.transform).columns(0, k).into_owned();
    Ok(StateSpace::new(a, b, c, sys.d().clone())?.in_domain(sys.domain()))
}

fn finish(
    sys: &StateSpace,
    ctrb: super::controllability::Staircase,
    part: StateSpace,
    obsv: super::controllability::Staircase,
) -> Result<MinimalRealization> {
    let uncontrollable = ctrb.uncontrollable_modes()?;
    let unobservable = obsv.uncontrollable_modes()?;
    // the staircase of (A_cᵀ, C_cᵀ) with Q₂: (Q₂ᵀ A_c Q₂)ᵀ's leading block is the observable part
    let k = obsv.n_controllable;
    let q2 = &obsv.transform;
    let a = obsv.a.transpose().view((0, 0), (k, k)).into_owned();
    let b = (q2.transpose() * part.b()).rows(0, k).into_owned();
    let c = obsv.b.transpose().columns(0, k).into_owned();
    let system = StateSpace::new(a, b, c, sys.d().clone())?.in_domain(sys.domain());
    Ok(MinimalRealization {
        system,
        uncontrollable,
        unobservable,
    })
}

impl TransferFunction {
    /// Cancels common roots of numerator and denominator (python-control's `minreal` for
    /// transfer functions): a zero z cancels the nearest remaining pole within
    /// `max(1000 √ε |z|, 1000 ε)` (python-control's default). With nothing to cancel, the
    /// transfer function comes back unchanged; otherwise numerator and denominator are both
    /// divided by the common factor (least squares on the convolution matrix), built from the
    /// roots of the clusters the pairs belong to, refined by Newton's method on the derivative
    /// that has them as simple roots — accurate to ε even where a root is double and the
    /// computed roots are good to `√ε` only.
    ///
    /// # Errors
    /// As [`poles`](Self::poles) and [`zeros`](Self::zeros).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let l = TransferFunction::new(&[10.0], &[1.0, 2.0, 0.0])?;
    /// let cl = (&l / (1.0 + &l)).minreal()?;
    /// assert_eq!(cl.cancelled.len(), 2);                     // 0 and −2
    /// assert!(cl.system.approx_eq(&TransferFunction::new(&[10.0], &[1.0, 2.0, 10.0])?, 1e-12));
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn minreal(&self) -> Result<PoleZeroCancellation> {
        self.cancel(|z| (TF_CANCELLATION * z.norm()).max(TF_CANCELLATION_FLOOR))
    }

    /// [`minreal`](Self::minreal) with an absolute tolerance: a zero cancels a pole within
    /// `tol` of it.
    ///
    /// # Errors
    /// As [`minreal`](Self::minreal); [`Error::InvalidParameter`] for a negative `tol`.
    pub fn minreal_with(&self, tol: f64) -> Result<PoleZeroCancellation> {
        crate::error::check_non_negative("minreal tolerance", tol)?;
        self.cancel(|_| tol)
    }

    fn cancel(&self, tol: impl Fn(Complex64) -> f64) -> Result<PoleZeroCancellation> {
        self.check()?;
        if self.num().is_zero() {
            return Ok(PoleZeroCancellation {
                system: TransferFunction::new(&[0.0], &[1.0])?.in_domain(self.domain()),
                cancelled: Vec::new(),
            });
        }
        let zeros = self.zeros()?;
        let poles = self.poles()?;
        let mut free = vec![true; poles.len()];
        // (zero index, pole index) of each cancelling pair
        let mut pairs = Vec::new();
        for (iz, z) in zeros.iter().enumerate() {
            let nearest = poles
                .iter()
                .enumerate()
                .filter(|(i, _)| free[*i])
                .map(|(i, p)| (i, (p - z).norm()))
                .min_by(|x, y| x.1.total_cmp(&y.1));
            if let Some((ip, dist)) = nearest
                && dist <= tol(*z)
            {
                free[ip] = false;
                pairs.push((iz, ip));
            }
        }
        if pairs.is_empty() {
            return Ok(PoleZeroCancellation {
                system: self.clone(),
                cancelled: Vec::new(),
            });
        }
        // the common factor: a simple root is accurate to ε, the roots of a k-fold cluster
        // only to ε^(1/k) (and a root finder's polishing may leave their centroid off too);
        // the cluster's root is a simple root of the (k−1)-th derivative, so each value is its
        // cluster's centroid refined by Newton's method on that derivative, on both sides
        let refined = |p: &Poly, v: &[Complex64], x: Complex64| {
            let near: Vec<&Complex64> = v.iter().filter(|y| (*y - x).norm() <= tol(x)).collect();
            let sum = near
                .iter()
                .fold(Complex64::new(0.0, 0.0), |acc, y| acc + **y);
            let centroid = sum / near.len().max(1) as f64;
            refine_cluster(p, centroid, near.len(), tol(x))
        };
        let common: Vec<Complex64> = pairs
            .iter()
            .map(|&(iz, ip)| {
                let cz = refined(self.num(), &zeros, zeros[iz]);
                let cp = refined(self.den(), &poles, poles[ip]);
                (cz + cp) * 0.5
            })
            .collect();
        let factor = Poly::from_roots(&common)?;
        let num = divide(self.num(), &factor);
        let den = divide(self.den(), &factor);
        let system = TransferFunction::from_polys(num, den).map_err(|e| match e {
            Error::NonFinite { .. } => Error::Invalid {
                what: "minreal: the reduced transfer function overflows".into(),
            },
            other => other,
        })?;
        let system = system.in_domain(self.domain());
        Ok(PoleZeroCancellation {
            system,
            cancelled: common,
        })
    }
}

/// The root of a k-fold cluster of `p` near `x`: Newton's method on `p^(k−1)`, for which it is
/// a simple root; `x` itself if Newton leaves the cluster (`|step| > radius`) or stalls.
fn refine_cluster(p: &Poly, x: Complex64, k: usize, radius: f64) -> Complex64 {
    let mut q = p.clone();
    for _ in 1..k {
        q = q.derivative();
    }
    let dq = q.derivative();
    let mut y = x;
    for _ in 0..CLUSTER_NEWTON_STEPS {
        let d = dq.eval_complex(y);
        if d.norm() == 0.0 {
            break;
        }
        let step = q.eval_complex(y) / d;
        if !(step.re.is_finite() && step.im.is_finite()) || (y - step - x).norm() > radius {
            return x;
        }
        y -= step;
        if step.norm() <= f64::EPSILON * y.norm() {
            break;
        }
    }
    // a real cluster stays real
    if x.im == 0.0 {
        Complex64::new(y.re, 0.0)
    } else {
        y
    }
}

/// Newton steps of [`refine_cluster`]: it starts within `√ε` of a simple root of the derivative
/// and converges quadratically, so three steps reach rounding; eight leave room.
const CLUSTER_NEWTON_STEPS: usize = 8;

/// The quotient q of `p ≈ f q` in the least-squares sense (QR of the convolution matrix of f):
/// deflating by an accurate common factor keeps the remaining coefficients as accurate as the
/// original ones, where rebuilding them from computed roots would not (a double root is only
/// good to `√ε`).
fn divide(p: &Poly, f: &Poly) -> Poly {
    let (pc, fc) = (p.coeffs(), f.coeffs());
    let dq = p.degree() - f.degree();
    let rows = pc.len();
    let t = nalgebra::DMatrix::from_fn(rows, dq + 1, |i, j| {
        if i >= j && i - j < fc.len() {
            fc[i - j]
        } else {
            0.0
        }
    });
    let rhs = nalgebra::DVector::from_column_slice(pc);
    let qr = t.qr();
    let q = qr
        .r()
        .solve_upper_triangular(&(qr.q().transpose() * rhs))
        .map(|q| q.iter().copied().collect::<Vec<f64>>())
        .unwrap_or_else(|| vec![f64::NAN]);
    Poly::from_vec_unchecked(q)
}
