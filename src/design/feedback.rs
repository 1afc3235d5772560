//! Closing a state-feedback loop `u = u₀ + r − K (x − x₀)`: around a [`StateSpace`] (a new LTI
//! model) and around a nonlinear [`Dynamics`] model (a new `Dynamics` model the integrator runs
//! and [`linearize`](crate::linearize) differentiates), so that a gain designed on the
//! linearisation is tried on the nonlinear plant without a hand-written wrapper.

use nalgebra::DMatrix;

use crate::error::{Error, Result, check_finite};
use crate::sim::{Dynamics, Scalar};
use crate::ss::StateSpace;

/// The closed loop of `u = r − K x` around `sys`: `(A − B K, B, C − D K, D)`, input the new
/// reference r (one per plant input), the plant's outputs.
///
/// # Errors
/// [`Error::DimensionMismatch`] unless K is m×n (inputs × states); [`Error::NonFinite`].
///
/// ```
/// use dynsys::design::{place, state_feedback};
/// use dynsys::prelude::*;
/// use dynsys::models::maglev::Maglev;
/// // the maglev ball at 10 mm: unstable open loop, three placed poles closed
/// let ball = Maglev::default().linearized_at(0.01)?;
/// let want = [-20.0, -30.0, -40.0].map(|p| Complex64::new(p, 0.0));
/// let k = place(ball.a(), ball.b(), &want)?;
/// let closed = state_feedback(&ball, &k)?;
/// assert!(closed.is_stable()?);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn state_feedback(sys: &StateSpace, k: &DMatrix<f64>) -> Result<StateSpace> {
    check_gain(k, sys.n_inputs(), sys.n_states())?;
    Ok(StateSpace::new(
        sys.a() - sys.b() * k,
        sys.b().clone(),
        sys.c() - sys.d() * k,
        sys.d().clone(),
    )?
    .in_domain(sys.domain()))
}

fn check_gain(k: &DMatrix<f64>, m: usize, n: usize) -> Result<()> {
    if k.shape() != (m, n) {
        return Err(Error::DimensionMismatch {
            what: "state-feedback gain K (must be inputs × states)".into(),
            expected: (m, n),
            found: k.shape(),
        });
    }
    check_finite(
        "state-feedback gain K (row-major)",
        k.transpose().as_slice(),
    )
}

/// Up to this many plant inputs the control `u` of [`StateFeedback`] is assembled in an array
/// on the stack, so the four stage evaluations of an RK4 step allocate nothing; more inputs
/// use a vector.
const STACK_INPUTS: usize = 8;

/// A nonlinear model under the state feedback `u = u₀ + r − K (x − x₀)` about an operating
/// point `(x₀, u₀)` — usually the equilibrium the gain was designed at. Its inputs are the
/// reference deviations r (as many as the plant's inputs; hold them at 0 to regulate to the
/// operating point), its states and outputs the plant's.
///
/// It is itself a [`Dynamics`] model: [`Rk4::run`](crate::sim::Rk4::run) simulates the closed
/// loop, and [`linearize`](crate::linearize::linearize) at `(x₀, 0)` gives `A − B K` of the
/// plant's linearisation.
///
/// ```
/// use dynsys::design::{lqr, StateFeedback};
/// use dynsys::models::pendulum::Pendulum;
/// use dynsys::prelude::*;
/// use nalgebra::dmatrix;
/// // the inverted pendulum (θ = π), LQR on its linearisation, from 0.3 rad off upright
/// let pend = Pendulum::default();
/// let up = [std::f64::consts::PI, 0.0];
/// let lin = linearize(&pend, &up, &[0.0])?;
/// let k = lqr(lin.a(), lin.b(), &dmatrix![10.0, 0.0; 0.0, 1.0], &dmatrix![1.0])?.gain;
/// let closed = StateFeedback::new(&pend, k, &up, &[0.0])?;
/// let run = Rk4::new(1e-3)?.initial_response(&closed, &[up[0] + 0.3, 0.0], 5.0)?;
/// let last = run.n_samples() - 1;
/// assert!((run.state(0)[last] - up[0]).abs() < 1e-3);
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct StateFeedback<'a, D: Dynamics + ?Sized> {
    model: &'a D,
    gain: DMatrix<f64>,
    x0: Vec<f64>,
    u0: Vec<f64>,
}

impl<'a, D: Dynamics + ?Sized> StateFeedback<'a, D> {
    /// `u = u₀ + r − K (x − x₀)` around `model`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] unless K is m×n, `x₀` has n entries and `u₀` m
    /// (the model's states and inputs); [`Error::NonFinite`] for a non-finite entry.
    pub fn new(model: &'a D, gain: DMatrix<f64>, x0: &[f64], u0: &[f64]) -> Result<Self> {
        let (n, m) = (model.n_states(), model.n_inputs());
        check_gain(&gain, m, n)?;
        for (what, v, len) in [("operating state x0", x0, n), ("operating input u0", u0, m)] {
            if v.len() != len {
                return Err(Error::DimensionMismatch {
                    what: format!("state feedback: {what}"),
                    expected: (len, 1),
                    found: (v.len(), 1),
                });
            }
            check_finite(&format!("state feedback: {what}"), v)?;
        }
        Ok(StateFeedback {
            model,
            gain,
            x0: x0.to_vec(),
            u0: u0.to_vec(),
        })
    }

    /// The gain K.
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }

    /// The control `u = u₀ + r − K (x − x₀)` the plant receives at state x and reference r.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for slices of the wrong length.
    pub fn control(&self, x: &[f64], r: &[f64]) -> Result<Vec<f64>> {
        let (n, m) = (self.x0.len(), self.u0.len());
        if x.len() != n || r.len() != m {
            return Err(Error::DimensionMismatch {
                what: "state feedback: (x, r)".into(),
                expected: (n, m),
                found: (x.len(), r.len()),
            });
        }
        let mut u = vec![0.0; m];
        self.write_control(x, r, &mut u);
        Ok(u)
    }

    fn write_control<T: Scalar>(&self, x: &[T], r: &[T], u: &mut [T]) {
        for (i, ui) in u.iter_mut().enumerate() {
            let mut acc = r[i] + T::from(self.u0[i]);
            for (j, xj) in x.iter().enumerate() {
                acc -= (*xj - T::from(self.x0[j])) * self.gain[(i, j)];
            }
            *ui = acc;
        }
    }

    /// Runs `f` with the control u for `(x, r)` in a buffer on the stack (or on the heap for
    /// more than [`STACK_INPUTS`] inputs).
    fn with_control<T: Scalar>(&self, x: &[T], r: &[T], f: impl FnOnce(&[T])) {
        let m = self.u0.len();
        if m <= STACK_INPUTS {
            let mut buf = [T::from(0.0); STACK_INPUTS];
            self.write_control(x, r, &mut buf[..m]);
            f(&buf[..m]);
        } else {
            let mut buf = vec![T::from(0.0); m];
            self.write_control(x, r, &mut buf);
            f(&buf);
        }
    }
}

impl<D: Dynamics + ?Sized> Dynamics for StateFeedback<'_, D> {
    fn n_states(&self) -> usize {
        self.model.n_states()
    }
    fn n_inputs(&self) -> usize {
        self.model.n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.model.n_outputs()
    }
    fn derivatives<T: Scalar>(&self, t: f64, x: &[T], r: &[T], dx: &mut [T]) {
        self.with_control(x, r, |u| self.model.derivatives(t, x, u, dx));
    }
    fn outputs<T: Scalar>(&self, t: f64, x: &[T], r: &[T], y: &mut [T]) {
        self.with_control(x, r, |u| self.model.outputs(t, x, u, y));
    }
}
