//! # Coming from python-control or MATLAB
//!
//! The functions a control engineer reaches for, function by function, with their dynsys
//! equivalents; then the conventions that differ, and what dynsys has that the two lack.
//! Names follow python-control where Rust allows: most functions are methods of the model
//! (`g.feedback(&h)` for `feedback(g, h)`), simulation is a method of the integrator
//! (`Rk4::new(h)?.step_response(&g, 0, t_end)`), and every fallible call returns a
//! [`Result`](crate::Result) instead of raising or warning.
//!
//! ## Function by function
//!
//! Rows marked *(issue 12)*, *(issue 13)* or *(issue 14)* name functions being added by the
//! issues on discrete time, frequency-domain analysis and structure/state feedback; they are
//! not in this build yet.
//!
//! | python-control | MATLAB | dynsys | notes |
//! |---|---|---|---|
//! | `tf(num, den)`, `tf('s')` | `tf(num, den)`, `tf('s')` | [`TransferFunction::new`](crate::TransferFunction::new), [`TransferFunction::s`](crate::TransferFunction::s) | coefficients highest power first in all three; SISO (MIMO lives in [`StateSpace`](crate::StateSpace)) |
//! | `ss(A, B, C, D)` | `ss(A, B, C, D)` | [`StateSpace::new`](crate::StateSpace::new) | nalgebra `DMatrix`; sizes and finiteness checked, the culprit named |
//! | `tf2ss`, `ss(G)` | `ss(G)` | [`TransferFunction::to_state_space`](crate::TransferFunction::to_state_space) | controllable canonical form; improper `G` is an `Err` |
//! | `ss2tf`, `tf(sys)` | `tf(sys)` | [`StateSpace::transfer_function`](crate::StateSpace::transfer_function)`(out, in)`, [`transfer_functions`](crate::StateSpace::transfer_functions) | indices `(output, input)`, from 0 |
//! | `series(g1, g2)`, `g2 * g1` | `series(g1, g2)` | [`g1.series(&g2)`](crate::TransferFunction::series), `&g2 * &g1`; [`StateSpace::series`](crate::StateSpace::series) | the signal goes through `g1` first, as in both |
//! | `parallel(g1, g2)`, `g1 + g2` | `parallel` | [`TransferFunction::parallel`](crate::TransferFunction::parallel), `+`; [`StateSpace::parallel`](crate::StateSpace::parallel) | |
//! | `feedback(g, h, sign=-1)` | `feedback(g, h)` | [`g.feedback(&h)`](crate::TransferFunction::feedback), [`feedback_with_sign`](crate::TransferFunction::feedback_with_sign); [`StateSpace::feedback`](crate::StateSpace::feedback) | negative feedback by default; [`FeedbackSign`](crate::FeedbackSign) for positive |
//! | `interconnect`, `connect` | `connect` | [`connect::connect`](crate::connect::connect), [`BlockDiagram`](crate::connect::BlockDiagram) | signals by name; algebraic loops solved once or reported |
//! | `pole(sys)`, `zeros(sys)` | `pole`, `zero` | [`TransferFunction::poles`](crate::TransferFunction::poles), [`zeros`](crate::TransferFunction::zeros), [`StateSpace::poles`](crate::StateSpace::poles) | `Vec<Complex64>`; print them with [`format::roots`](crate::format::roots) |
//! | `damp(sys)` | `damp` | [`analysis::damp`](crate::analysis::damp), [`TransferFunction::damp`](crate::TransferFunction::damp) | |
//! | `dcgain(sys)` | `dcgain` | [`TransferFunction::dc_gain`](crate::TransferFunction::dc_gain), [`StateSpace::dc_gain`](crate::StateSpace::dc_gain) | a limit `s → 0+`, see below |
//! | `step_response(sys, T)` | `step` | [`Rk4::step_response`](crate::sim::Rk4::step_response)`(&sys, input, t_end)` | fixed-step RK4 with the step `h` you choose, see below |
//! | `impulse_response` | `impulse` | [`Rk4::impulse_response`](crate::sim::Rk4::impulse_response) | |
//! | `initial_response(sys, T, X0)` | `initial` | [`Rk4::initial_response`](crate::sim::Rk4::initial_response) | |
//! | `forced_response(sys, T, U, X0)` | `lsim` | [`Rk4::forced_response`](crate::sim::Rk4::forced_response)`(&sys, &input, &x0, t_end)` | the input is a function of time ([`Input`](crate::sim::Input): closures, [`Constant`](crate::sim::Constant), [`Sine`](crate::sim::Sine), [`Sampled`](crate::sim::Sampled) for arrays) |
//! | `input_output_response` (nonlinear) | `ode45`, Simulink | [`Rk4::forced_response`](crate::sim::Rk4::forced_response) of a [`Dynamics`](crate::sim::Dynamics) model | one run surface for LTI, nonlinear and delayed models: [`Rk4::run`](crate::sim::Rk4::run) |
//! | `step_info(sys)` | `stepinfo` | [`Response::step_info`](crate::sim::Response::step_info), [`step_info_with`](crate::sim::Response::step_info_with) | interpolated between samples; pass `Some(dc gain)` as `y_final` to match, see below |
//! | `linearize(sys, xeq, ueq)` | `linearize`, `linmod` | [`linearize::linearize`](crate::linearize::linearize)`(&model, &x0, &u0)` | exact Jacobians by automatic differentiation, not finite differences ([`linearize_numeric`](crate::linearize::linearize_numeric) for those) |
//! | `find_eqpt`, `find_operating_point` | `trim`, `findop` | [`linearize::equilibrium`](crate::linearize::equilibrium) | Newton on the unknowns you name ([`Unknown`](crate::linearize::Unknown)) |
//! | `pade(T, n)` | `pade(T, n)` | [`delay::pade`](crate::delay::pade)`(td, n)`, [`pade_with_degrees`](crate::delay::pade_with_degrees) | returns a `TransferFunction`, not `(num, den)` |
//! | (none: delays only as Padé) | `exp(-T*s)`, `InputDelay` | [`DelayedSystem`](crate::delay::DelayedSystem) | the exact delay in simulation and interconnection |
//! | `logspace(a, b, n)` (numpy) | `logspace` | [`analysis::logspace`](crate::analysis::logspace) | exponents, as numpy's |
//! | `c2d(sys, Ts, method)`, `sample_system` | `c2d` | `dynsys::discrete::c2d` *(issue 12)* | |
//! | `d2c` | `d2c` | `dynsys::discrete::d2c` *(issue 12)* | |
//! | `frequency_response`, `bode(sys)` data | `bode` data | [`TransferFunction::bode`](crate::TransferFunction::bode) today; `dynsys::freq::bode` *(issue 13)* | magnitude in dB, phase in degrees unwrapped from low frequency |
//! | `bode_plot` | `bode` | [`plot::BodePlot`](crate::plot::BodePlot) (feature `plot`) | SVG; margins marked from [`MarginMarks`](crate::plot::MarginMarks) |
//! | `nyquist_plot` | `nyquist` | [`plot::NyquistPlot`](crate::plot::NyquistPlot); data: `dynsys::freq::nyquist` *(issue 13)* | |
//! | `margin`, `stability_margins` | `margin`, `allmargin` | `dynsys::freq::stability_margins` *(issue 13)* | |
//! | `root_locus`, `root_locus_plot` | `rlocus` | [`plot::RootLocusPlot`](crate::plot::RootLocusPlot); data: `dynsys::freq::root_locus` *(issue 13)* | |
//! | `pzmap`, `pole_zero_plot` | `pzmap` | [`plot::PoleZeroMap`](crate::plot::PoleZeroMap) | |
//! | `step_response(...).plot()`, `time_response_plot` | `step` (plot) | [`Response::plot`](crate::sim::Response::plot), [`plot::Plot`](crate::plot::Plot) | several runs overlaid, a difference panel on request |
//! | `zpk(z, p, k)` | `zpk` | `dynsys::structure::Zpk` *(issue 14)* | |
//! | `minreal` | `minreal` | `minreal` of `TransferFunction` and `StateSpace` *(issue 14)* | |
//! | `ctrb`, `obsv` | `ctrb`, `obsv` | `dynsys::structure::ctrb`, `obsv` *(issue 14)* | |
//! | `lyap`, `dlyap`, `gram` | `lyap`, `dlyap`, `gram` | [`structure::lyap`](crate::structure::lyap), [`dlyap`](crate::structure::dlyap), [`gram`](crate::structure::gram) | |
//! | `place` | `place` | `dynsys::design::place` *(issue 14)* | |
//! | `lqr` | `lqr` | `dynsys::design::lqr` *(issue 14)* | |
//!
//! ## Conventions that differ
//!
//! - **DC gain is a limit.** [`dc_gain`](crate::TransferFunction::dc_gain) cancels common
//!   factors `s` first (`s / s` has gain 1, where evaluating at 0 gives NaN) and gives `±∞`
//!   for an integrator, the sign of `G(0+)`. [`StateSpace::dc_gain`](crate::StateSpace::dc_gain)
//!   does the same entry by entry where A is singular: the dc motor's speed has a finite gain
//!   although its A has an eigenvalue 0.
//! - **Step figures are interpolated.** python-control snaps the rise and settling times and
//!   the peak to samples; dynsys interpolates between samples (linearly at level crossings, a
//!   parabola at extrema), so its figures converge to the continuous response's as the step
//!   shrinks ([`sim::step_info`](crate::sim::step_info)). python-control's `step_info(sys)`
//!   takes the dc gain as the final value; [`Response::step_info`](crate::sim::Response::step_info)
//!   takes the last sample unless you pass the final value.
//! - **Simulation integrates.** python-control's LTI responses use the matrix exponential on
//!   the time grid; dynsys integrates with RK4 at the step `h` you choose (the error falls as
//!   `h⁴`), the same integrator for LTI, nonlinear and delayed models, and lands exactly on
//!   `t_end`. Choose `h` well below the fastest time constant (the dc motor's 0.5 ms needs
//!   `h ≤ 1e-4`).
//! - **Coefficients highest power first** (as in both); **indices from 0, `(output, input)`**
//!   (python-control's order).
//! - **Inputs are functions of time**, not arrays on a grid: any `Fn(f64) -> f64` for one
//!   input, [`FnInputs`](crate::sim::FnInputs) for several, [`Sampled`](crate::sim::Sampled)
//!   for measured data.
//! - **Numbers print as written** ([`format`](mod@crate::format)): `6e-7 s^3 + 0.002045 s^2`,
//!   poles as `-0.1 ± 0.995j`; `{:.4}` means 4 significant digits, as MATLAB's `format short`.
//!
//! ## What dynsys has that they lack
//!
//! - **Exact Jacobians** of nonlinear models by automatic differentiation: a model's state
//!   function is written once, generic over the scalar, for simulation and linearisation
//!   ([`Dynamics`](crate::sim::Dynamics)); [`check_jacobians`](crate::linearize::check_jacobians)
//!   compares them with finite differences.
//! - **How far a linearisation holds**: [`compare_linear`](crate::linearize::compare_linear)
//!   runs the nonlinear model and its linearisation side by side; Jacobians along a trajectory
//!   ([`linearize_trajectory`](crate::linearize::linearize_trajectory)).
//! - **Exact delays in time simulation** and in interconnections
//!   ([`DelayedSystem`](crate::delay::DelayedSystem), `connect_delayed`): python-control
//!   simulates delays only through Padé approximations.
//! - **Signal-flow graphs and Mason's gain formula** with every path, loop and cofactor
//!   ([`sfg`](crate::sfg)).
//! - **Transport-lag tools**: `Td = d / v`, Maclaurin approximations, the Padé order for a
//!   phase tolerance ([`delay`](crate::delay)).
//! - **Runs that allocate nothing** per step, streamed or decimated ([`Record`](crate::sim::Record)),
//!   and batches of parameter variants on a thread pool (feature `rayon`).
//! - **The chapter's models** with their states, inputs and outputs documented
//!   ([`models`](crate::models)).
//!
//! ## The same session in both
//!
//! python-control:
//! ```text
//! g = control.tf([9], [0.002, 0.7224, 0])          # fin servo, La neglected, K = 1
//! cl = control.feedback(g, 1)
//! info = control.step_info(cl)                      # final value: the dc gain
//! p = control.pade(0.1, 3)
//! ```
//! dynsys:
//! ```
//! use dynsys::prelude::*;
//! use dynsys::sim::StepInfoOptions;
//! let g = TransferFunction::new(&[9.0], &[0.002, 0.7224, 0.0])?;
//! let cl = g.feedback(&TransferFunction::gain(1.0))?;
//! let r = Rk4::new(1e-4)?.step_response(&cl.to_state_space()?, 0, 0.5)?;
//! let info = r.step_info_with(0, Some(cl.dc_gain()), &StepInfoOptions::default())?;
//! assert_eq!(info.overshoot, 0.0);                   // zeta = 2.69: overdamped (4-S-4)
//! assert!((cl.dc_gain() - 1.0).abs() < 1e-12);       // a type-1 loop follows a step
//! let (num, den) = { let p = pade(0.1, 3)?; (p.num().clone(), p.den().clone()) };
//! assert_eq!(num.degree(), 3);
//! assert_eq!(den.coeffs()[0], 1.0);
//! println!("{cl}\n{info:.4}");
//! # Ok::<(), dynsys::Error>(())
//! ```
//!
//! A nonlinear model, its equilibrium and its exact linearisation (python-control's
//! `find_eqpt` and `linearize`, with finite differences there):
//! ```
//! use dynsys::prelude::*;
//! use dynsys::models::maglev::Maglev;
//! let ball = Maglev::default();
//! // hold y at 10 mm: find the speed, the current and the voltage
//! let free = [Unknown::State(1), Unknown::State(2), Unknown::Input(0)];
//! let eq = equilibrium(&ball, &[0.01, 0.0, 1.0], &[0.0], &free)?;
//! let lin = eq.linearization.state_space();
//! let unstable = lin.poles()?.iter().map(|p| p.re).fold(f64::MIN, f64::max);
//! let g = ball.params().g;
//! assert!((unstable - (g / 0.01).sqrt()).abs() < 1e-9 * unstable);  // +sqrt(g / y0)
//! # Ok::<(), dynsys::Error>(())
//! ```
//!
//! A plot (feature `plot`), as `step_response(sys).plot()`:
//! ```
//! # #[cfg(feature = "plot")] {
//! use dynsys::prelude::*;
//! let g = TransferFunction::new(&[1.0], &[1.0, 0.2, 1.0])?.to_state_space()?;
//! let r = Rk4::new(1e-2)?.step_response(&g, 0, 40.0)?;
//! let svg = r.plot().y_label("y").to_svg()?;        // or .save_svg(path)?
//! assert!(svg.starts_with("<svg"));
//! # }
//! # Ok::<(), dynsys::Error>(())
//! ```
