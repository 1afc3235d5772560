//! `StateSpace`: the one LTI type every model of the crate builds into.
//!
//! `dx/dt = A x + B u`, `y = C x + D u`, dense real matrices, any number of states, inputs and
//! outputs (the dc motor of (4-208) has two inputs, voltage and load torque) — or, in discrete
//! time with sample time Ts, `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]` (the model
//! knows its [`TimeDomain`]).

use approx::{AbsDiffEq, RelativeEq};
use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::error::{Error, Result, check_finite_matrix, check_index};
use crate::format::{Digits, labelled_matrix};
use crate::linalg::balance::balanced_similarity;
use crate::linalg::condition::invert_checked;
use crate::linalg::eigen::eigenvalues;
use crate::lti::{FeedbackSign, Operand, TimeDomain, joint_domain};

/// An LTI model in state-space form, MIMO, dense, continuous or discrete in time.
///
/// Validated once by [`StateSpace::new`] (continuous time, `dx/dt = A x + B u`) or
/// [`StateSpace::new_discrete`] (sample time Ts, `x[k+1] = A x[k] + B u[k]`); every method
/// may then rely on the shapes `A: n×n, B: n×m, C: p×n, D: p×m`, finite entries and a valid
/// [`TimeDomain`]. A model without states (`n = 0`) is a static gain `y = D u` (and joins
/// models of either domain). The methods read the model in its domain: [`poles`](Self::poles)
/// are in `s` or `z`, [`is_stable`](Self::is_stable) asks for the left half-plane or the unit
/// disc, [`freq_response`](Self::freq_response) evaluates on `s = jω` or `z = e^{jωTs}`.
///
/// ```
/// use dynsys::prelude::*;
/// use nalgebra::dmatrix;
/// // dc motor (4-208): states (ia, wm, theta), inputs (ea, TL)
/// let (ra, la, ki, kb, jm, bm) = (1.0, 0.01, 0.05, 0.05, 1e-4, 1e-4);
/// let a = dmatrix![-ra / la, -kb / la, 0.0; ki / jm, -bm / jm, 0.0; 0.0, 1.0, 0.0];
/// let b = dmatrix![1.0 / la, 0.0; 0.0, -1.0 / jm; 0.0, 0.0];
/// let c = dmatrix![0.0, 0.0, 1.0];
/// let d = dmatrix![0.0, 0.0];
/// let motor = StateSpace::new(a, b, c, d)?;
/// assert_eq!((motor.n_states(), motor.n_inputs(), motor.n_outputs()), (3, 2, 1));
/// let theta_ea = motor.transfer_function(0, 0)?;          // (4-209)
/// let want = TransferFunction::new(&[ki], &[la * jm, ra * jm + bm * la, kb * ki + ra * bm, 0.0])?;
/// assert!(theta_ea.approx_eq(&want, 1e-12));
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// Deserialisation (feature `serde`) goes through [`StateSpace::new`]: each matrix's declared
/// shape is checked against its data before it is built, then the shapes against each other
/// and the entries for finiteness; a discrete model's sample time is checked.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawStateSpace"))]
pub struct StateSpace {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
    /// continuous, or discrete with a sample time (absent in data written before it existed:
    /// continuous)
    #[cfg_attr(feature = "serde", serde(default))]
    domain: TimeDomain,
}

fn shape(m: &DMatrix<f64>) -> (usize, usize) {
    (m.nrows(), m.ncols())
}

fn mismatch(what: &str, expected: (usize, usize), found: (usize, usize)) -> Error {
    Error::DimensionMismatch {
        what: what.to_string(),
        expected,
        found,
    }
}

impl StateSpace {
    /// Builds `dx/dt = A x + B u, y = C x + D u`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] naming the matrix whose size does not fit (A must be square,
    /// B must have A's rows, C A's columns, D C's rows and B's columns);
    /// [`Error::NonFiniteEntry`] naming the matrix and the (row, column) of a NaN or infinite
    /// entry.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<StateSpace> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(mismatch("matrix A (must be square)", (n, n), shape(&a)));
        }
        if b.nrows() != n {
            return Err(mismatch(
                "matrix B (must have as many rows as A)",
                (n, b.ncols()),
                shape(&b),
            ));
        }
        if c.ncols() != n {
            return Err(mismatch(
                "matrix C (must have as many columns as A)",
                (c.nrows(), n),
                shape(&c),
            ));
        }
        if d.nrows() != c.nrows() || d.ncols() != b.ncols() {
            return Err(mismatch(
                "matrix D (must have C's rows and B's columns)",
                (c.nrows(), b.ncols()),
                shape(&d),
            ));
        }
        for (name, m) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            check_finite_matrix(&format!("matrix {name}"), m)?;
        }
        Ok(StateSpace {
            a,
            b,
            c,
            d,
            domain: TimeDomain::Continuous,
        })
    }

    /// Builds the discrete-time model `x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]` with
    /// sample time `ts` (seconds between samples).
    ///
    /// # Errors
    /// As [`new`](Self::new); [`Error::InvalidParameter`] unless `ts` is finite and positive.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// use nalgebra::dmatrix;
    /// // a sampled first-order lag: x[k+1] = 0.9 x[k] + 0.1 u[k]
    /// let g = StateSpace::new_discrete(dmatrix![0.9], dmatrix![0.1], dmatrix![1.0], dmatrix![0.0], 0.01)?;
    /// assert_eq!(g.sample_time(), Some(0.01));
    /// assert!(g.is_stable()?);                                   // |0.9| < 1
    /// assert!((g.dc_gain()?[(0, 0)] - 1.0).abs() < 1e-15);      // at z = 1
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn new_discrete(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
        ts: f64,
    ) -> Result<StateSpace> {
        let domain = TimeDomain::discrete(ts)?;
        Ok(StateSpace::new(a, b, c, d)?.in_domain(domain))
    }

    /// The same matrices read in `domain` — a relabelling, not a conversion (for that see
    /// [`c2d`](Self::c2d) and [`d2c`](Self::d2c)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a sample time that is not finite and positive.
    pub fn with_domain(self, domain: TimeDomain) -> Result<StateSpace> {
        Ok(self.in_domain(domain.checked()?))
    }

    /// The same model in `domain` (already validated).
    pub(crate) fn in_domain(mut self, domain: TimeDomain) -> StateSpace {
        self.domain = domain;
        self
    }

    /// The time domain: continuous, or discrete with its sample time.
    pub fn domain(&self) -> TimeDomain {
        self.domain
    }

    /// `Some(Ts)` for a discrete-time model, `None` for a continuous-time one.
    pub fn sample_time(&self) -> Option<f64> {
        self.domain.sample_time()
    }

    /// True for a discrete-time model.
    pub fn is_discrete(&self) -> bool {
        self.domain.is_discrete()
    }

    /// This model as an operand of an interconnection.
    pub(crate) fn operand(&self) -> Operand {
        Operand {
            domain: self.domain,
            is_static: self.n_states() == 0,
        }
    }

    /// A static gain `y = D u` (no states).
    ///
    /// # Errors
    /// [`Error::NonFiniteEntry`] for a non-finite entry.
    pub fn from_gain(d: DMatrix<f64>) -> Result<StateSpace> {
        let (p, m) = shape(&d);
        StateSpace::new(
            DMatrix::zeros(0, 0),
            DMatrix::zeros(0, m),
            DMatrix::zeros(p, 0),
            d,
        )
    }

    /// Matrix A (n×n).
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// Matrix B (n×m).
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }
    /// Matrix C (p×n).
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }
    /// Matrix D (p×m).
    pub fn d(&self) -> &DMatrix<f64> {
        &self.d
    }
    /// The four matrices, consuming the model.
    pub fn into_matrices(self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        (self.a, self.b, self.c, self.d)
    }
    /// Number of states n.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs m.
    pub fn n_inputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs p.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Poles: eigenvalues of A, sorted by real part, then imaginary part.
    ///
    /// A is split into the diagonal blocks of its block-triangular form (a series connection,
    /// an integrator's column in a companion form); a 1×1 block is an eigenvalue exactly. Each
    /// larger block is scaled, balanced, reduced to real Schur form, and every eigenvalue
    /// refined by Newton steps on the block's characteristic function (Hyman's method), so
    /// the poles of a stiff realisation are as accurate as their conditioning after balancing
    /// allows: the slow pole −1 of `1 / ((s + 1e8)(s + 1e6)(s + 1))` to rounding. A pole is
    /// returned as exactly 0 only when 0 is an eigenvalue of its block to working precision
    /// and the pole lies within its own rounding-error radius of 0 — integrators stay
    /// integrators, a pole at −1e-20 stays −1e-20.
    ///
    /// # Errors
    /// [`Error::NotConverged`] if the Schur iteration fails.
    pub fn poles(&self) -> Result<Vec<Complex64>> {
        eigenvalues(&self.a)
    }

    /// True if every pole has a negative real part (continuous time) or lies strictly inside
    /// the unit circle, `|z| < 1` (discrete time).
    ///
    /// # Errors
    /// As [`poles`](Self::poles).
    pub fn is_stable(&self) -> Result<bool> {
        let poles = self.poles()?;
        Ok(match self.domain {
            TimeDomain::Continuous => poles.iter().all(|p| p.re < 0.0),
            TimeDomain::Discrete { .. } => poles.iter().all(|p| p.norm() < 1.0),
        })
    }

    /// `G(s) = C (sI − A)⁻¹ B + D` at a complex `s` (p×m) — in discrete time
    /// `G(z) = C (zI − A)⁻¹ B + D` at a complex `z`. At a pole the entries are infinite.
    ///
    /// Evaluated on a diagonally balanced realisation (the same transfer function), so a badly
    /// scaled A — entries from 1e-2 to 1e5, as physical units give — does not cost digits in
    /// the LU solve of `(sI − A) X = B`.
    pub fn eval(&self, s: Complex64) -> DMatrix<Complex64> {
        self.balanced_for_eval().eval(s, &self.d)
    }

    /// `G(jω)` for every ω (rad/s) — in discrete time `G(e^{jωTs})`, meaningful up to the
    /// Nyquist frequency `π / Ts` (beyond it the response repeats: `e^{jωTs}` is periodic in
    /// ω, as python-control evaluates it, with a warning there). The realisation is balanced
    /// once for all frequencies (see [`eval`](Self::eval)).
    pub fn freq_response(&self, w: &[f64]) -> Vec<DMatrix<Complex64>> {
        let bal = self.balanced_for_eval();
        w.iter()
            .map(|&w| bal.eval(frequency_point(self.domain, w), &self.d))
            .collect()
    }

    /// The similar realisation `(T⁻¹ A T, T⁻¹ B, C T)` with `T` the diagonal power-of-two
    /// balancing of A (Parlett–Reinsch, after an exact power-of-two prescaling that keeps the
    /// balancing's norms finite).
    fn balanced_for_eval(&self) -> BalancedRealisation {
        let (a, t) = balanced_similarity(&self.a);
        let mut b = self.b.clone();
        let mut c = self.c.clone();
        for i in 0..self.n_states() {
            b.row_mut(i).unscale_mut(t[i]);
            c.column_mut(i).scale_mut(t[i]);
        }
        BalancedRealisation { a, b, c }
    }

    /// Series connection: the outputs of `self` drive the inputs of `other`
    /// (`G = G_other · G_self`). States are `self`'s then `other`'s.
    ///
    /// `A = [[A1, 0], [B2 C1, A2]]`, `B = [[B1], [B2 D1]]`, `C = [D2 C1, C2]`, `D = D2 D1`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if `other` has not as many inputs as `self` has outputs;
    /// [`Error::TimeDomainMismatch`] if the two are of different time domains (a static gain
    /// joins either).
    pub fn series(&self, other: &StateSpace) -> Result<StateSpace> {
        let domain = joint_domain("series", self.operand(), other.operand())?;
        if other.n_inputs() != self.n_outputs() {
            return Err(Error::LengthMismatch {
                what: "series: inputs of the second system (must equal outputs of the first)"
                    .into(),
                expected: self.n_outputs(),
                found: other.n_inputs(),
            });
        }
        let (n1, n2) = (self.n_states(), other.n_states());
        let m = self.n_inputs();
        let p = other.n_outputs();
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&other.a);
        a.view_mut((n1, 0), (n2, n1))
            .copy_from(&(&other.b * &self.c));
        let mut b = DMatrix::zeros(n1 + n2, m);
        b.view_mut((0, 0), (n1, m)).copy_from(&self.b);
        b.view_mut((n1, 0), (n2, m))
            .copy_from(&(&other.b * &self.d));
        let mut c = DMatrix::zeros(p, n1 + n2);
        c.view_mut((0, 0), (p, n1)).copy_from(&(&other.d * &self.c));
        c.view_mut((0, n1), (p, n2)).copy_from(&other.c);
        let d = &other.d * &self.d;
        Ok(StateSpace::new(a, b, c, d)?.in_domain(domain))
    }

    /// Parallel connection: shared inputs, summed outputs (`G = G_self + G_other`).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if the input or output counts differ;
    /// [`Error::TimeDomainMismatch`] as [`series`](Self::series).
    pub fn parallel(&self, other: &StateSpace) -> Result<StateSpace> {
        let domain = joint_domain("parallel", self.operand(), other.operand())?;
        if other.n_inputs() != self.n_inputs() || other.n_outputs() != self.n_outputs() {
            return Err(mismatch(
                "parallel: the second system's (outputs, inputs) must equal the first's",
                (self.n_outputs(), self.n_inputs()),
                (other.n_outputs(), other.n_inputs()),
            ));
        }
        let (n1, n2) = (self.n_states(), other.n_states());
        let (p, m) = (self.n_outputs(), self.n_inputs());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&self.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&other.a);
        let mut b = DMatrix::zeros(n1 + n2, m);
        b.view_mut((0, 0), (n1, m)).copy_from(&self.b);
        b.view_mut((n1, 0), (n2, m)).copy_from(&other.b);
        let mut c = DMatrix::zeros(p, n1 + n2);
        c.view_mut((0, 0), (p, n1)).copy_from(&self.c);
        c.view_mut((0, n1), (p, n2)).copy_from(&other.c);
        Ok(StateSpace::new(a, b, c, &self.d + &other.d)?.in_domain(domain))
    }

    /// Negative feedback of `self` (forward path G1) through `h` (feedback path G2):
    /// `u1 = r − y2`, `y2 = G2 y1`; inputs r, outputs y1, states G1's then G2's.
    ///
    /// # Errors
    /// As [`feedback_with_sign`](Self::feedback_with_sign).
    pub fn feedback(&self, h: &StateSpace) -> Result<StateSpace> {
        self.feedback_with_sign(h, FeedbackSign::Negative)
    }

    /// Feedback with a chosen sign, `u1 = r + σ y2` (σ = −1 negative, +1 positive), computed in
    /// state space for MIMO models.
    ///
    /// With `F = (I − σ D2 D1)⁻¹`, `K1 = σ F D2 C1`, `K2 = σ F C2`: `u1 = F r + K1 x1 + K2 x2`,
    /// `A = [[A1 + B1 K1, B1 K2], [B2 (C1 + D1 K1), A2 + B2 D1 K2]]`,
    /// `B = [[B1 F], [B2 D1 F]]`, `C = [C1 + D1 K1, D1 K2]`, `D = D1 F`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `h` does not map `self`'s outputs to its inputs;
    /// [`Error::AlgebraicLoop`] if `I − σ D2 D1` is singular; [`Error::TimeDomainMismatch`]
    /// as [`series`](Self::series).
    pub fn feedback_with_sign(&self, h: &StateSpace, sign: FeedbackSign) -> Result<StateSpace> {
        let domain = joint_domain("feedback", self.operand(), h.operand())?;
        let (p1, m1) = (self.n_outputs(), self.n_inputs());
        if h.n_inputs() != p1 || h.n_outputs() != m1 {
            return Err(mismatch(
                "feedback: the feedback system's (outputs, inputs) must be the forward system's \
                 (inputs, outputs)",
                (m1, p1),
                (h.n_outputs(), h.n_inputs()),
            ));
        }
        let sg = sign.value();
        let (n1, n2) = (self.n_states(), h.n_states());
        let e = DMatrix::<f64>::identity(m1, m1) - (&h.d * &self.d) * sg;
        let f = invert_checked(e).ok_or_else(|| Error::AlgebraicLoop {
            what: "I − σ D2 D1 is singular in feedback".into(),
        })?;
        let k1 = (&f * &h.d * &self.c) * sg;
        let k2 = (&f * &h.c) * sg;
        let c1 = &self.c + &self.d * &k1;
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1))
            .copy_from(&(&self.a + &self.b * &k1));
        a.view_mut((0, n1), (n1, n2)).copy_from(&(&self.b * &k2));
        a.view_mut((n1, 0), (n2, n1)).copy_from(&(&h.b * &c1));
        a.view_mut((n1, n1), (n2, n2))
            .copy_from(&(&h.a + &h.b * &self.d * &k2));
        let mut b = DMatrix::zeros(n1 + n2, m1);
        b.view_mut((0, 0), (n1, m1)).copy_from(&(&self.b * &f));
        b.view_mut((n1, 0), (n2, m1))
            .copy_from(&(&h.b * &self.d * &f));
        let mut c = DMatrix::zeros(p1, n1 + n2);
        c.view_mut((0, 0), (p1, n1)).copy_from(&c1);
        c.view_mut((0, n1), (p1, n2)).copy_from(&(&self.d * &k2));
        let d = &self.d * &f;
        Ok(StateSpace::new(a, b, c, d)?.in_domain(domain))
    }

    /// The same model with outputs chosen by row indices of C and D (a selection, not a copy
    /// of signals: rows may repeat).
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad index.
    pub fn select_outputs(&self, outputs: &[usize]) -> Result<StateSpace> {
        for &i in outputs {
            check_index("output", i, self.n_outputs())?;
        }
        let c = self.c.select_rows(outputs);
        let d = self.d.select_rows(outputs);
        Ok(StateSpace::new(self.a.clone(), self.b.clone(), c, d)?.in_domain(self.domain))
    }

    /// The same model with inputs chosen by column indices of B and D.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad index.
    pub fn select_inputs(&self, inputs: &[usize]) -> Result<StateSpace> {
        for &j in inputs {
            check_index("input", j, self.n_inputs())?;
        }
        let b = self.b.select_columns(inputs);
        let d = self.d.select_columns(inputs);
        Ok(StateSpace::new(self.a.clone(), b, self.c.clone(), d)?.in_domain(self.domain))
    }
}

/// The point of the complex plane where the frequency ω (rad/s) is read: `s = jω` in
/// continuous time, `z = e^{jωTs}` in discrete time.
pub(crate) fn frequency_point(domain: TimeDomain, w: f64) -> Complex64 {
    match domain {
        TimeDomain::Continuous => Complex64::new(0.0, w),
        TimeDomain::Discrete { ts } => Complex64::from_polar(1.0, w * ts),
    }
}

/// A [`StateSpace`] as serialised, validated by [`StateSpace::new`] on deserialisation.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct RawStateSpace {
    a: crate::linalg::shape::RawMatrix,
    b: crate::linalg::shape::RawMatrix,
    c: crate::linalg::shape::RawMatrix,
    d: crate::linalg::shape::RawMatrix,
    /// validated as it is read (TimeDomain's own deserialisation)
    #[serde(default)]
    domain: TimeDomain,
}

#[cfg(feature = "serde")]
impl TryFrom<RawStateSpace> for StateSpace {
    type Error = Error;
    fn try_from(r: RawStateSpace) -> Result<StateSpace> {
        StateSpace::new(
            r.a.into_matrix("matrix A")?,
            r.b.into_matrix("matrix B")?,
            r.c.into_matrix("matrix C")?,
            r.d.into_matrix("matrix D")?,
        )
        .map(|g| g.in_domain(r.domain))
    }
}

/// A balanced realisation used for evaluating `C (sI − A)⁻¹ B + D` (see
/// [`StateSpace::eval`]).
struct BalancedRealisation {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    c: DMatrix<f64>,
}

impl BalancedRealisation {
    fn eval(&self, s: Complex64, d: &DMatrix<f64>) -> DMatrix<Complex64> {
        let n = self.a.nrows();
        let dc = d.map(|v| Complex64::new(v, 0.0));
        if n == 0 {
            return dc;
        }
        let mut m = self.a.map(|v| Complex64::new(-v, 0.0));
        for i in 0..n {
            m[(i, i)] += s;
        }
        let bc = self.b.map(|v| Complex64::new(v, 0.0));
        match m.lu().solve(&bc) {
            Some(x) => self.c.map(|v| Complex64::new(v, 0.0)) * x + dc,
            None => DMatrix::from_element(
                d.nrows(),
                d.ncols(),
                Complex64::new(f64::INFINITY, f64::INFINITY),
            ),
        }
    }
}

/// Entrywise on the four matrices (the same shapes, every entry within `epsilon`), and the
/// same [`TimeDomain`].
///
/// This compares **realisations**, not systems: a change of state coordinates gives the same
/// system with other matrices. Compare systems by their frequency responses
/// ([`eval`](StateSpace::eval), [`freq_response`](StateSpace::freq_response)) or their
/// transfer functions.
///
/// ```
/// use approx::assert_abs_diff_eq;
/// use dynsys::prelude::*;
/// let g = TransferFunction::new(&[1.0], &[1.0, 3.0, 2.0])?.to_state_space()?;
/// let h = StateSpace::new(g.a() * (1.0 + 1e-12), g.b().clone(), g.c().clone(), g.d().clone())?;
/// assert_abs_diff_eq!(g, h, epsilon = 1e-11);
/// # Ok::<(), dynsys::Error>(())
/// ```
impl AbsDiffEq for StateSpace {
    type Epsilon = f64;

    fn default_epsilon() -> f64 {
        f64::EPSILON
    }

    fn abs_diff_eq(&self, other: &StateSpace, epsilon: f64) -> bool {
        self.matrices_all(other, |x, y| x.abs_diff_eq(y, epsilon))
    }
}

/// Entrywise relative on the four matrices, as nalgebra compares matrices: the same shapes,
/// and every entry within `epsilon` or within `max_relative` of the larger of the two entries.
///
/// As for [`AbsDiffEq`], this compares realisations: a similar realisation of the same system
/// is not `relative_eq`, its transfer functions are.
///
/// ```
/// use approx::assert_relative_eq;
/// use dynsys::prelude::*;
/// use nalgebra::dmatrix;
/// let g = TransferFunction::new(&[1.0, 3.0], &[1.0, 3.0, 2.0])?.to_state_space()?;
/// // the same system in other coordinates x' = T x, T = diag(1, 2)
/// let (t, ti) = (dmatrix![1.0, 0.0; 0.0, 2.0], dmatrix![1.0, 0.0; 0.0, 0.5]);
/// let h = StateSpace::new(&t * g.a() * &ti, &t * g.b(), g.c() * &ti, g.d().clone())?;
/// assert!(!approx::relative_eq!(g, h));
/// assert_relative_eq!(g.transfer_function(0, 0)?, h.transfer_function(0, 0)?, max_relative = 1e-14);
/// assert_relative_eq!(g, g.series(&StateSpace::from_gain(dmatrix![1.0])?)?);
/// # Ok::<(), dynsys::Error>(())
/// ```
impl RelativeEq for StateSpace {
    fn default_max_relative() -> f64 {
        f64::EPSILON
    }

    fn relative_eq(&self, other: &StateSpace, epsilon: f64, max_relative: f64) -> bool {
        self.matrices_all(other, |x, y| x.relative_eq(y, epsilon, max_relative))
    }
}

impl StateSpace {
    /// The same numbers of states, inputs and outputs, and `close` true for A, B, C and D
    /// with their counterparts.
    fn matrices_all(
        &self,
        other: &StateSpace,
        close: impl Fn(&DMatrix<f64>, &DMatrix<f64>) -> bool,
    ) -> bool {
        let sizes = |g: &StateSpace| (g.n_states(), g.n_inputs(), g.n_outputs());
        sizes(self) == sizes(other)
            && self.domain.same_as(other.domain)
            && [
                (&self.a, &other.a),
                (&self.b, &other.b),
                (&self.c, &other.c),
                (&self.d, &other.d),
            ]
            .iter()
            .all(|(x, y)| close(x, y))
    }
}

/// The four matrices as aligned blocks (`A = [ … ]`, each column right-aligned), numbers by
/// the crate's rule ([`dynsys::format`](mod@crate::format): `{:.4}` shows 4 significant digits);
/// a model without states shows `D` alone; a discrete-time model ends with its sample time
/// (`Ts = 0.001 s`).
///
/// ```
/// use dynsys::prelude::*;
/// let g = TransferFunction::new(&[4500.0], &[1.0, 361.2, 4500.0])?.to_state_space()?;
/// assert_eq!(g.to_string(), "\
/// A = [ -361.2  -4500 ]
///     [      1      0 ]
///
/// B = [ 1 ]
///     [ 0 ]
///
/// C = [ 0  4500 ]
///
/// D = [ 0 ]");
/// # Ok::<(), dynsys::Error>(())
/// ```
impl std::fmt::Display for StateSpace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let digits = Digits::of(f);
        let blocks: Vec<String> = if self.n_states() == 0 {
            vec![labelled_matrix("D", &self.d, digits)]
        } else {
            [
                ("A", &self.a),
                ("B", &self.b),
                ("C", &self.c),
                ("D", &self.d),
            ]
            .iter()
            .map(|(name, m)| labelled_matrix(name, m, digits))
            .collect()
        };
        f.write_str(&blocks.join("\n\n"))?;
        match self.sample_time() {
            Some(ts) => write!(f, "\n\nTs = {} s", crate::format::real(ts, digits)),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tf::TransferFunction;
    use approx::assert_relative_eq;
    use nalgebra::dmatrix;

    #[test]
    fn validation_names_the_matrix() {
        // C 1×2 and D 1×1 fit every A and B below but the first
        let fail = |a: DMatrix<f64>, b: DMatrix<f64>| {
            StateSpace::new(a, b, DMatrix::zeros(1, 2), DMatrix::zeros(1, 1)).unwrap_err()
        };
        let e = fail(DMatrix::zeros(2, 3), DMatrix::zeros(2, 1));
        assert!(e.to_string().contains("matrix A"), "{e}");
        let e = fail(DMatrix::zeros(2, 2), DMatrix::zeros(3, 1));
        assert!(e.to_string().contains("matrix B"), "{e}");
        let e = fail(dmatrix![0.0, f64::NAN; 0.0, 0.0], DMatrix::zeros(2, 1));
        assert!(
            matches!(
                e,
                Error::NonFiniteEntry {
                    row: 0,
                    column: 1,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn eval_is_accurate_on_badly_scaled_realisations() {
        // G(s) = (s + 3) / ((s + 1)(s + 2000)) in controllable form, then a diagonal
        // similarity T = diag(1, 1e7) of the states: the same G, entries from 1e-7 to 1e10
        let g = TransferFunction::new(&[1.0, 3.0], &[1.0, 2001.0, 2000.0]).unwrap();
        let ss = g.to_state_space().unwrap();
        let t = [1.0, 1e7];
        let mut a = ss.a().clone();
        let mut b = ss.b().clone();
        let mut c = ss.c().clone();
        for i in 0..2 {
            for j in 0..2 {
                a[(i, j)] *= t[j] / t[i];
            }
            b[(i, 0)] /= t[i];
            c[(0, i)] *= t[i];
        }
        let scaled = StateSpace::new(a, b, c, ss.d().clone()).unwrap();
        for w in [1e-2, 1.0, 1e2, 1e3, 2e3, 1e4, 1e6] {
            let s = Complex64::new(0.0, w);
            let want = (s + 3.0) / ((s + 1.0) * (s + 2000.0));
            let got = scaled.eval(s)[(0, 0)];
            assert!(
                (got - want).norm() <= 1e-14 * want.norm(),
                "w = {w}: {got} vs {want}"
            );
        }
        // another realisation of the same system: the matrices differ, the transfer function
        // does not
        assert!(!approx::relative_eq!(scaled, ss, max_relative = 1e-6));
        assert_relative_eq!(
            scaled.transfer_function(0, 0).unwrap(),
            g,
            max_relative = 1e-14
        );
    }

    #[test]
    fn static_gain_model() {
        let g = StateSpace::from_gain(dmatrix![2.0, 3.0]).unwrap();
        assert_eq!(g.n_states(), 0);
        assert_eq!(g.dc_gain().unwrap(), dmatrix![2.0, 3.0]);
        assert_eq!(g.transfer_function(0, 1).unwrap().dc_gain(), 3.0);
    }
}
