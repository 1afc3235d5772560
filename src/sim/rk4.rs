//! [`Rk4`]: the fixed-step classic RK4 integrator and its run surface.

use super::grid::Grid;
use super::input::Input;
use super::kernel::{Stages, apply, stages};
use super::nonlinear::{Dynamics, Rk4Work, Scalar};
use super::plumbing::{Dims, Method, Sink, Start};
use super::record::{Destination, Record};
use super::response::Response;
use super::simulator::{Simulator, check_dims};
use super::stability::{largest_stable_step_of_modes, step_for_accuracy_of_modes};
use super::system::Simulate;
use crate::error::{Error, Result};
use crate::ss::StateSpace;

/// Fixed-step classic RK4 integrator.
///
/// One entry point, [`run`](Self::run), whose last argument says where the samples go
/// ([`Record`]: a new or reused [`Response`], decimated, or streamed to a closure), and the
/// conveniences named as python-control names them: [`step_response`](Self::step_response),
/// [`impulse_response`](Self::impulse_response), [`initial_response`](Self::initial_response),
/// [`forced_response`](Self::forced_response) — the run surface of every method
/// ([`Simulator`]; these are its methods for RK4). Anything [`Simulate`] runs: [`StateSpace`]
/// (the LTI fast path), any [`Dynamics`] model, the delay model; a discrete-time
/// [`StateSpace`] runs its own exact recursion on its samples `k Ts` (the step `h` plays no
/// part there, see [`Simulator`]). [`Rk4::step`] is one integration step, for code that steps
/// a model itself.
///
/// ```
/// use dynsys::prelude::*;
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let r = Rk4::new(1e-3)?.step_response(&g, 0, 5.0)?;
/// let y_end = *r.output(0).last().unwrap();
/// assert!((y_end - (1.0 - (-5.0f64).exp())).abs() < 1e-12);
/// assert_eq!(*r.times().last().unwrap(), 5.0);
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    h: f64,
}

impl<S: Simulate + ?Sized> Method<S> for Rk4 {
    fn dims(&self, system: &S) -> Dims {
        system.dims()
    }
    fn grid(&self, system: &S, t_end: f64) -> Result<Grid> {
        match system.sample_time() {
            Some(ts) => Grid::sampled(ts, 0.0, t_end),
            None => Grid::new(self.h, 0.0, t_end),
        }
    }
    fn run_start<I: Input + ?Sized, K: Sink>(
        &self,
        system: &S,
        start: Start<'_, I>,
        sink: &mut K,
    ) -> Result<()> {
        system.run_rk4(start, sink)
    }
    fn check_run<I: Input + ?Sized>(
        &self,
        system: &S,
        grid: &Grid,
        x0: &[f64],
        input: &I,
    ) -> Result<()> {
        // RK4's stability region against the modes at the start (sim::stability); a
        // discrete-time model runs its own recursion, the step plays no part
        if system.sample_time().is_none()
            && grid.n_steps > 0
            && !system.checks_own_step()
            && let Some(m) = system.modes_matrix(x0, input)
        {
            super::stability::check_step(grid.dt(), &m)?;
        }
        Ok(())
    }
    fn step_source(&self, system: &S, input: usize) -> Option<(StateSpace, bool)> {
        system.step_source(input)
    }
}

impl Rk4 {
    /// An integrator with (maximum) step `h`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `h <= 0`, NaN or infinite.
    pub fn new(h: f64) -> Result<Rk4> {
        crate::error::check_positive("step size h", h)?;
        Ok(Rk4 { h })
    }

    /// The step size given to [`new`](Self::new).
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The grid of a run from `t0` to `t_end` ([`Grid::new`] with this step).
    ///
    /// # Errors
    /// As [`Grid::new`].
    pub fn grid(&self, t0: f64, t_end: f64) -> Result<Grid> {
        Grid::new(self.h, t0, t_end)
    }

    /// Simulates `system` from `x0` at t = 0 to `t_end` under `input`; the samples go where
    /// `record` says (see [`Record`]): `Record::all()` returns a new [`Response`],
    /// `Record::every(k)` every k-th sample, `.reuse(&mut r)` fills `r` and returns `()`,
    /// `.stream(f)` hands `(t, x, y)` to `f`.
    ///
    /// LTI models take the fast path (the RK4 step as a fixed linear map); nonlinear models
    /// the four stages, calling `f` exactly 4 times a step (the chapter's (4-229)), and n
    /// times more at the start (with dual numbers, for the Jacobian of the step check). Inputs are
    /// sampled at `t`, `t + dt/2` and `t + dt`. A discrete-time model runs its recursion on
    /// its samples (see [`Simulator`]).
    ///
    /// Before the loop, the step is checked against RK4's stability region (see
    /// [`stability`](super::stability)): a step that makes a decaying or marginal mode of the
    /// model grow — the eigenvalues of A, of a nonlinear model's Jacobian at the start — is
    /// refused, naming the mode and the largest stable step.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the input or `x0` do not fit the system (checked before
    /// the loop); [`Error::NonFinite`] for a non-finite `x0`, for an input that is not finite
    /// (at t = 0, or at a step that then diverged) and for an output that is not finite (a
    /// non-finite input through D, a model's `outputs`); [`Error::IndexOutOfRange`] for an
    /// [`OnInput`](super::OnInput) beyond its inputs; [`Error::UnstableStep`] for a
    /// step beyond RK4's stability region; [`Error::TooLarge`] for more steps than
    /// [`MAX_STEPS`](crate::limits::MAX_STEPS) or more values to store than
    /// [`MAX_STORED_VALUES`](crate::limits::MAX_STORED_VALUES); [`Error::Diverged`] if the
    /// state stops being finite; [`Error::InvalidParameter`] for `Record::every(0)`; bad times
    /// as [`Grid::new`].
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// // first-order lag 1 / (s + 1) driven by a sine
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
    /// let u = Sine { amplitude: 1.0, omega: 2.0, phase: 0.0 };
    /// let r = Rk4::new(1e-3)?.run(&g, &u, &[0.0], 12.0, Record::all())?;
    /// assert_eq!(r.n_samples(), 12_001);
    /// // steady state amplitude |G(2j)| = 1/sqrt(5), seen over more than a period
    /// let peak = r.output(0)[8000..].iter().cloned().fold(0.0, f64::max);
    /// assert!((peak - 1.0 / 5f64.sqrt()).abs() < 1e-3);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn run<S, I, D>(
        &self,
        system: &S,
        input: &I,
        x0: &[f64],
        t_end: f64,
        record: Record<D>,
    ) -> Result<D::Output>
    where
        S: Simulate + ?Sized,
        I: Input + ?Sized,
        D: Destination,
    {
        Simulator::run(self, system, input, x0, t_end, record)
    }

    /// The largest step at which RK4 keeps every decaying and marginal mode of `system` stable,
    /// the modes taken at the start of a run from `x0` under `input` (the eigenvalues of A, of
    /// a delay model's core, of a nonlinear model's Jacobian `∂f/∂x` at `(0, x0, u(0))`); `∞`
    /// when no mode limits the step. A run with a larger step is refused with
    /// [`Error::UnstableStep`].
    ///
    /// # Errors
    /// As [`run`](Self::run) for the sizes and `x0`; [`Error::Invalid`] when the modes cannot
    /// be computed (a Jacobian that is not finite at the start, an eigenvalue iteration that
    /// fails).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// use dynsys::models::dc_motor::DcMotor;
    /// let motor = DcMotor::default().voltage_to_speed();
    /// let x0 = vec![0.0; motor.n_states()];
    /// let h = Rk4::largest_stable_step(&motor, &StepInput::unit(), &x0)?;
    /// assert!(h > 1e-3 && h < 2e-3);                 // the electrical pole near −1935 rad/s
    /// assert!(Rk4::new(1.1 * h)?.step_response(&motor, 0, 0.1).is_err());
    /// assert!(Rk4::new(0.9 * h)?.step_response(&motor, 0, 0.1).is_ok());
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn largest_stable_step<S: Simulate + ?Sized, I: Input + ?Sized>(
        system: &S,
        input: &I,
        x0: &[f64],
    ) -> Result<f64> {
        Ok(largest_stable_step_of_modes(&modes_at(system, input, x0)?))
    }

    /// The largest step at which RK4 follows every mode of `system` (at the start of a run
    /// from `x0` under `input`, as [`largest_stable_step`](Self::largest_stable_step)) to the
    /// relative error `rel_tol` over the mode's own time scale `1/|λ|` — about
    /// `h |λ| ≤ (120 rel_tol)^{1/4}` — and keeps it stable (see
    /// [`step_for_accuracy_of_modes`](super::stability::step_for_accuracy_of_modes)). The
    /// input's own time scales come on top.
    ///
    /// # Errors
    /// As [`largest_stable_step`](Self::largest_stable_step); [`Error::InvalidParameter`]
    /// unless `1e-15 <= rel_tol < 1`.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
    /// let h = Rk4::step_for_accuracy(&g, &StepInput::unit(), &[0.0], 1e-8)?;
    /// let r = Rk4::new(h)?.step_response(&g, 0, 1.0)?;
    /// let exact = 1.0 - (-1.0f64).exp();
    /// assert!((r.output(0).last().unwrap() - exact).abs() < 1e-8);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn step_for_accuracy<S: Simulate + ?Sized, I: Input + ?Sized>(
        system: &S,
        input: &I,
        x0: &[f64],
        rel_tol: f64,
    ) -> Result<f64> {
        step_for_accuracy_of_modes(&modes_at(system, input, x0)?, rel_tol)
    }

    /// The response to `input` from `x0`, every sample kept (python-control's
    /// `forced_response`): [`run`](Self::run) with [`Record::all`].
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn forced_response<S: Simulate + ?Sized, I: Input + ?Sized>(
        &self,
        system: &S,
        input: &I,
        x0: &[f64],
        t_end: f64,
    ) -> Result<Response> {
        Simulator::forced_response(self, system, input, x0, t_end)
    }

    /// Unit-step response on input `input` from rest (python-control's `step_response` for
    /// one input). For an LTI or delay model the response remembers the model, so that
    /// [`Response::step_info`] takes its dc gain as the steady state.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad input index; otherwise as [`run`](Self::run).
    pub fn step_response<S: Simulate + ?Sized>(
        &self,
        system: &S,
        input: usize,
        t_end: f64,
    ) -> Result<Response> {
        Simulator::step_response(self, system, input, t_end)
    }

    /// Free response from the initial state `x0` (python-control's `initial_response`).
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn initial_response<S: Simulate + ?Sized>(
        &self,
        system: &S,
        x0: &[f64],
        t_end: f64,
    ) -> Result<Response> {
        Simulator::initial_response(self, system, x0, t_end)
    }

    /// Unit-impulse response on input `input` from rest, exact for LTI: the impulse moves
    /// the state to `x(0+) = B e_input` (the jump B·area, area 1) at t = 0, then the free
    /// response follows. The sample at t = 0 is `y(0+) = C B e_input` (the `D δ(t)` part of
    /// the output is not a sample). A discrete-time model gets the unit-area pulse
    /// `u[0] = 1 / Ts` (as python-control).
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad input index; otherwise as [`run`](Self::run).
    pub fn impulse_response(
        &self,
        model: &StateSpace,
        input: usize,
        t_end: f64,
    ) -> Result<Response> {
        Simulator::<StateSpace>::impulse_response(self, model, input, t_end)
    }

    /// One classic RK4 step of `dx/dt = f(t, x, u)` from `(t, x)` with step `h`, in place:
    /// `x ← x + h/6 (k1 + 2 k2 + 2 k3 + k4)` with
    /// `k1 = f(t, x, u0)`, `k2 = f(t + h/2, x + h/2 k1, um)`, `k3 = f(t + h/2, x + h/2 k2, um)`,
    /// `k4 = f(t + h, x + h k3, u1)` — `f` is called exactly 4 times.
    ///
    /// The crate's one RK4 stage kernel (`sim/kernel.rs`), as every nonlinear run
    /// takes it (with `f64`, the same operations in the same order, so stepping by hand on the
    /// run's grid — `t_k = `[`Grid::time`]`(k)`, `h = `[`Grid::dt`] — reproduces a run bit for
    /// bit), public for code that steps a model itself and generic over [`Scalar`] so a step
    /// can be differentiated with dual numbers. It does not check that the new state is
    /// finite.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if `x`, `work` or an input slice does not fit the model;
    /// [`Error::TooLarge`] for a work space that could not be allocated.
    ///
    /// ```
    /// use dynsys::sim::{Dynamics, Rk4, Rk4Work, Scalar};
    /// /// dx/dt = t^3: RK4 integrates it exactly.
    /// struct Cubic;
    /// impl Dynamics for Cubic {
    ///     fn n_states(&self) -> usize { 1 }
    ///     fn n_inputs(&self) -> usize { 0 }
    ///     fn derivatives<T: Scalar>(&self, t: f64, _x: &[T], _u: &[T], dx: &mut [T]) {
    ///         dx[0] = T::from(t * t * t);
    ///     }
    /// }
    /// let mut x = [0.0];
    /// let mut work = Rk4Work::new(1);
    /// Rk4::step(&Cubic, 0.0, 2.0, &mut x, &[], &[], &[], &mut work)?;
    /// assert_eq!(x[0], 4.0); // 2^4 / 4
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn step<D: Dynamics + ?Sized, T: Scalar>(
        model: &D,
        t: f64,
        h: f64,
        x: &mut [T],
        u0: &[T],
        um: &[T],
        u1: &[T],
        work: &mut Rk4Work<T>,
    ) -> Result<()> {
        let (n, m) = (model.n_states(), model.n_inputs());
        for (what, len, want) in [
            ("state x", x.len(), n),
            ("work space (Rk4Work::new(n))", work.n, n),
            ("input u0", u0.len(), m),
            ("input um", um.len(), m),
            ("input u1", u1.len(), m),
        ] {
            if len != want {
                return Err(Error::LengthMismatch {
                    what: what.into(),
                    expected: want,
                    found: len,
                });
            }
        }
        if work.k.len() < 5 * n {
            return Err(Error::TooLarge {
                what: "work space of Rk4Work::new(n) (5 n values: it could not be allocated)"
                    .into(),
                requested: 5.0 * n as f64,
                limit: crate::limits::MAX_STORED_VALUES as f64,
            });
        }
        let mut s = Stages::split(&mut work.k, n);
        stages(
            |t, x, u, dx| model.derivatives(t, x, u, dx),
            t,
            h,
            x,
            u0,
            um,
            u1,
            &mut s,
        );
        apply(x, h, &s);
        Ok(())
    }
}

/// The modes of `system` at the start of a run from `x0` under `input`.
fn modes_at<S: Simulate + ?Sized, I: Input + ?Sized>(
    system: &S,
    input: &I,
    x0: &[f64],
) -> Result<Vec<num_complex::Complex64>> {
    let Dims { n, m, .. } = system.dims();
    check_dims(n, m, input.n_inputs(), x0)?;
    let Some(a) = system.modes_matrix(x0, input) else {
        return Err(Error::Invalid {
            what: "the modes at the start cannot be computed: the Jacobian ∂f/∂x at (x0, u(0)) \
                   is not finite"
                .into(),
        });
    };
    crate::linalg::eigen::eigenvalues(&a).map_err(|e| Error::Invalid {
        what: format!("the modes at the start cannot be computed: {e}"),
    })
}
