//! [`Simulator`]: the one run surface every simulation method shares — [`Rk4`](super::Rk4),
//! the exact holds [`Zoh`](super::Zoh) and [`Foh`](super::Foh) — with its conveniences named
//! as python-control names them.

use super::grid::Grid;
use super::input::{Input, OnInput, StepInput, Zero};
use super::plumbing::{Dims, Method, Runner, Shape, Sink, Start};
use super::record::{Destination, Record};
use super::response::{Response, StepOf};
use crate::error::{Error, Result};
use crate::ss::StateSpace;

/// A simulation method that runs systems of type `S`: [`Rk4`](super::Rk4) runs anything
/// [`Simulate`](super::Simulate) (LTI models, [`Dynamics`](super::Dynamics) models, the delay
/// model), [`Zoh`](super::Zoh) and [`Foh`](super::Foh) run [`StateSpace`] models exactly.
///
/// One entry point, [`run`](Self::run), whose last argument says where the samples go
/// ([`Record`]), and the conveniences [`forced_response`](Self::forced_response),
/// [`step_response`](Self::step_response), [`initial_response`](Self::initial_response),
/// [`impulse_response`](Self::impulse_response) — the same for every method, so code written
/// for one runs with another (generic over `M: Simulator<StateSpace>`).
///
/// **Discrete-time models** run their own recursion `x[k+1] = A x[k] + B u[k]`,
/// `y[k] = C x[k] + D u[k]` on the grid of their samples `t_k = k Ts` (up to the last sample
/// at or before `t_end`), `u[k] = u(k Ts)`, whatever the method: the recursion is the model,
/// exact, and the method's step plays no part. The response is a [`Response`] as any other.
///
/// Sealed: the methods are this module's.
///
/// ```
/// use dynsys::prelude::*;
/// /// The step response of `g` by any method.
/// fn final_value<M: Simulator<StateSpace>>(m: &M, g: &StateSpace) -> Result<f64, Error> {
///     Ok(*m.step_response(g, 0, 8.0)?.output(0).last().unwrap())
/// }
/// let g = TransferFunction::new(&[1.0], &[1.0, 1.0])?.to_state_space()?;
/// let exact = 1.0 - (-8.0f64).exp();
/// assert!((final_value(&Rk4::new(1e-2)?, &g)? - exact).abs() < 1e-10);
/// assert!((final_value(&Zoh::new(0.5)?, &g)? - exact).abs() < 1e-15);   // exact at any step
/// let sampled = g.c2d(0.5, C2d::Zoh)?;                              // 17 samples, k Ts
/// assert!((final_value(&Rk4::new(1e-2)?, &sampled)? - exact).abs() < 1e-15);
/// # Ok::<(), dynsys::Error>(())
/// ```
pub trait Simulator<S: ?Sized>: Method<S> {
    /// Simulates `system` from `x0` at t = 0 to `t_end` under `input`; the samples go where
    /// `record` says (see [`Record`]): `Record::all()` returns a new [`Response`],
    /// `Record::every(k)` every k-th sample, `.reuse(&mut r)` fills `r` and returns `()`,
    /// `.stream(f)` hands `(t, x, y)` to `f`.
    ///
    /// Before the loop the method checks the run: [`Rk4`](super::Rk4) its step against its
    /// stability region (see [`stability`](super::stability)) for continuous models; the exact
    /// holds have no stability limit.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the input or `x0` do not fit the system (checked before
    /// the loop); [`Error::NonFinite`] for a non-finite `x0`, for an input that is not finite
    /// (at t = 0, or at a step that then diverged) and for an output that is not finite (a
    /// non-finite input through D, a model's `outputs`); [`Error::IndexOutOfRange`] for an
    /// [`OnInput`] beyond its inputs; [`Error::UnstableStep`] for an RK4 step beyond its
    /// stability region; [`Error::TooLarge`] for more steps than
    /// [`MAX_STEPS`](crate::limits::MAX_STEPS) or more values to store than
    /// [`MAX_STORED_VALUES`](crate::limits::MAX_STORED_VALUES); [`Error::Diverged`] if the
    /// state stops being finite; [`Error::InvalidParameter`] for `Record::every(0)`; bad times
    /// as [`Grid::new`].
    fn run<I, D>(
        &self,
        system: &S,
        input: &I,
        x0: &[f64],
        t_end: f64,
        record: Record<D>,
    ) -> Result<D::Output>
    where
        I: Input + ?Sized,
        D: Destination,
    {
        let Dims { n, m, p } = self.dims(system);
        check_dims(n, m, input.n_inputs(), x0)?;
        input.check()?;
        record.check()?;
        let grid = self.grid(system, t_end)?;
        check_input_at(input, m, 0.0)?;
        self.check_run(system, &grid, x0, input)?;
        let shape = Shape {
            n_states: n,
            n_outputs: p,
            grid,
        };
        record
            .receive(
                shape,
                Job {
                    method: self,
                    system,
                    input,
                    x0,
                    grid,
                },
            )
            .map_err(|e| blame_the_input(e, input, m, &grid))
    }

    /// The response to `input` from `x0`, every sample kept (python-control's
    /// `forced_response`): [`run`](Self::run) with [`Record::all`].
    ///
    /// # Errors
    /// As [`run`](Self::run).
    fn forced_response<I: Input + ?Sized>(
        &self,
        system: &S,
        input: &I,
        x0: &[f64],
        t_end: f64,
    ) -> Result<Response> {
        self.run(system, input, x0, t_end, Record::all())
    }

    /// Unit-step response on input `input` from rest (python-control's `step_response` for
    /// one input). For an LTI or delay model the response remembers the model, so that
    /// [`Response::step_info`] takes its dc gain as the steady state.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad input index; otherwise as [`run`](Self::run).
    fn step_response(&self, system: &S, input: usize, t_end: f64) -> Result<Response> {
        let Dims { n, m, .. } = self.dims(system);
        check_input_index(input, m)?;
        let u = OnInput {
            signal: StepInput::unit(),
            index: input,
            n: m,
        };
        let mut r = self.forced_response(system, &u, &vec![0.0; n], t_end)?;
        r.step_of = self.step_source(system, input).map(|(model, check_poles)| {
            Box::new(StepOf {
                model,
                amplitude: 1.0,
                check_poles,
            })
        });
        Ok(r)
    }

    /// Free response from the initial state `x0` (python-control's `initial_response`).
    ///
    /// # Errors
    /// As [`run`](Self::run).
    fn initial_response(&self, system: &S, x0: &[f64], t_end: f64) -> Result<Response> {
        self.forced_response(system, &Zero(self.dims(system).m), x0, t_end)
    }

    /// Unit-impulse response on input `input` from rest.
    ///
    /// Continuous time: exact for LTI, the impulse moves the state to `x(0+) = B e_input` (the
    /// jump B·area, area 1) at t = 0, then the free response follows; the sample at t = 0 is
    /// `y(0+) = C B e_input` (the `D δ(t)` part of the output is not a sample).
    /// Discrete time (as python-control): the unit-area pulse `u[0] = 1 / Ts` on the input,
    /// zero after, so `y[0] = D e_input / Ts`.
    ///
    /// # Errors
    /// [`Error::IndexOutOfRange`] for a bad input index; otherwise as [`run`](Self::run).
    fn impulse_response(&self, model: &StateSpace, input: usize, t_end: f64) -> Result<Response>
    where
        Self: Simulator<StateSpace>,
    {
        let (n, m) = (model.n_states(), model.n_inputs());
        check_input_index(input, m)?;
        match model.sample_time() {
            None => {
                let x0: Vec<f64> = model.b().column(input).iter().copied().collect();
                Simulator::<StateSpace>::initial_response(self, model, &x0, t_end)
            }
            Some(ts) => {
                // sample 0 at t = 0, sample 1 at Ts: the pulse is the sample at t = 0 only
                let pulse = move |t: f64| if t < 0.5 * ts { 1.0 / ts } else { 0.0 };
                let u = OnInput {
                    signal: pulse,
                    index: input,
                    n: m,
                };
                Simulator::<StateSpace>::forced_response(self, model, &u, &vec![0.0; n], t_end)
            }
        }
    }
}

impl<S: ?Sized, M: Method<S>> Simulator<S> for M {}

/// The part of a run that does not depend on where its samples go.
struct Job<'a, M: ?Sized, S: ?Sized, I: ?Sized> {
    method: &'a M,
    system: &'a S,
    input: &'a I,
    x0: &'a [f64],
    grid: Grid,
}

impl<M: Method<S> + ?Sized, S: ?Sized, I: Input + ?Sized> Runner for Job<'_, M, S, I> {
    fn run<K: Sink>(self, sink: &mut K) -> Result<()> {
        let start = Start {
            input: self.input,
            x0: self.x0,
            grid: &self.grid,
        };
        self.method.run_start(self.system, start, sink)
    }
}

/// Checks an input index against the number of inputs `m`.
pub(crate) fn check_input_index(input: usize, m: usize) -> Result<()> {
    if input >= m {
        return Err(Error::IndexOutOfRange {
            what: "input".into(),
            index: input,
            len: m,
        });
    }
    Ok(())
}

/// Checks that an input signal and an initial state fit a model with `n` states and `m`
/// inputs, and that `x0` is finite.
pub(crate) fn check_dims(n: usize, m: usize, input_len: usize, x0: &[f64]) -> Result<()> {
    if input_len != m {
        return Err(Error::LengthMismatch {
            what: "input signal (values per time must equal the model's inputs)".into(),
            expected: m,
            found: input_len,
        });
    }
    if x0.len() != n {
        return Err(Error::LengthMismatch {
            what: "initial state x0 (length must equal the model's states)".into(),
            expected: n,
            found: x0.len(),
        });
    }
    crate::error::check_finite("initial state x0", x0)
}

/// Checks that the input is finite at `t`.
pub(crate) fn check_input_at<I: Input + ?Sized>(input: &I, m: usize, t: f64) -> Result<()> {
    let mut u = [0.0; 8];
    let mut heap;
    let u: &mut [f64] = if m <= u.len() {
        &mut u[..m]
    } else {
        heap = vec![0.0; m];
        &mut heap
    };
    input.eval(t, u);
    match u.iter().position(|v| !v.is_finite()) {
        Some(j) => Err(Error::NonFinite {
            what: format!("input signal at t = {} (input {j})", crate::error::num(t)),
            index: j,
            value: u[j],
        }),
        None => Ok(()),
    }
}

/// A run that diverged because its input stopped being finite says so: the input is sampled
/// again at the times of the step that diverged.
pub(crate) fn blame_the_input<I: Input + ?Sized>(
    e: Error,
    input: &I,
    m: usize,
    grid: &Grid,
) -> Error {
    if let Error::Diverged { step, .. } = e
        && step > 0
    {
        let (t0, t1) = (grid.time(step - 1), grid.time(step));
        for t in [t0, 0.5 * (t0 + t1), t1] {
            if let Err(blame) = check_input_at(input, m, t) {
                return blame;
            }
        }
    }
    e
}
