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
//! | `tf(num, den, dt)`, `ss(A, B, C, D, dt)` | `tf(num, den, Ts)` | [`TransferFunction::new_discrete`](crate::TransferFunction::new_discrete), [`StateSpace::new_discrete`](crate::StateSpace::new_discrete) | a model knows its [`TimeDomain`](crate::TimeDomain); mixing domains is an `Err` naming both; prints in `z` |
//! | `c2d(sys, Ts, method)`, `sample_system` | `c2d(sys, Ts, method)` | [`TransferFunction::c2d`](crate::TransferFunction::c2d)`(ts, C2d::Zoh)`, [`StateSpace::c2d`](crate::StateSpace::c2d) | [`C2d`](crate::discrete::C2d): zoh, foh, tustin, prewarp, matched, impulse, Euler forward and backward, gbt |
//! | `d2c` (MATLAB) | `d2c` | [`TransferFunction::d2c`](crate::TransferFunction::d2c), [`StateSpace::d2c`](crate::StateSpace::d2c) | [`D2c`](crate::discrete::D2c): zoh (matrix logarithm), tustin |
//! | `forced_response` of a sampled model | `lsim` | any method's runs ([`Simulator`](crate::sim::Simulator)) | a discrete model runs its own recursion on its samples; [`Zoh`](crate::sim::Zoh), [`Foh`](crate::sim::Foh) step continuous LTI models exactly |
//! | `frequency_response`, `bode(sys, plot=False)` | `bode` data, `freqresp` | [`freq::bode`](crate::freq::bode), [`TransferFunction::bode`](crate::TransferFunction::bode), [`freq::frequency_grid`](crate::freq::frequency_grid) | magnitude in dB, phase in degrees continuous from `ω → 0+` whatever the grid |
//! | `bode_plot` | `bode`, `margin` (plot) | [`plot::BodePlot`](crate::plot::BodePlot) (feature `plot`) | SVG; [`margins`](crate::plot::BodePlot::margins) from `stability_margins` marked |
//! | `margin`, `stability_margins` | `margin`, `allmargin` | [`freq::stability_margins`](crate::freq::stability_margins) | every crossover by root finding, never a grid point; delay margins, exact delays ([`DelayedSystem`](crate::delay::DelayedSystem)) |
//! | `nyquist_response` | `nyquist` data | [`freq::nyquist`](crate::freq::nyquist) | the count `N`, `P`, `Z` along an indented contour |
//! | `nyquist_plot` | `nyquist` | [`plot::NyquistPlot`](crate::plot::NyquistPlot) | the legend carries the count |
//! | `bandwidth` | `bandwidth` | [`freq::bandwidth`](crate::freq::bandwidth), [`bandwidth_with_drop`](crate::freq::bandwidth_with_drop) | |
//! | `linfnorm`, `norm(sys, inf)` | `hinfnorm`, `getPeakGain` | [`freq::hinf_norm`](crate::freq::hinf_norm), [`peak_gain`](crate::freq::peak_gain) | Bruinsma–Steinbuch level sets; the frequency too |
//! | `norm(sys, 2)` | `norm(sys, 2)` | [`freq::h2_norm`](crate::freq::h2_norm) | |
//! | `gangof4_response` | `loopsens` | [`freq::sensitivity`](crate::freq::sensitivity), [`complementary_sensitivity`](crate::freq::complementary_sensitivity), [`gang_of_four`](crate::freq::gang_of_four) | |
//! | `root_locus_map`, `root_locus(plot=False)` | `rlocus` data | [`freq::root_locus`](crate::freq::root_locus), [`closed_loop_poles`](crate::freq::closed_loop_poles) | adaptive gains; breakaway points, critical gains, stable gain ranges |
//! | `root_locus`, `root_locus_plot` | `rlocus` | [`plot::RootLocusPlot`](crate::plot::RootLocusPlot) | breakaway points and axis crossings marked with their gains |
//! | (interactive click) | `rlocfind` | [`freq::gain_for_pole`](crate::freq::gain_for_pole) | the gain and whether the point is on the locus |
//! | `pzmap`, `pole_zero_plot` | `pzmap` | [`plot::PoleZeroMap`](crate::plot::PoleZeroMap) | |
//! | `step_response(...).plot()`, `time_response_plot` | `step` (plot) | [`Response::plot`](crate::sim::Response::plot), [`plot::Plot`](crate::plot::Plot) | several runs overlaid, a difference panel on request |
//! | `zpk(z, p, k)` | `zpk` | [`structure::Zpk`](crate::structure::Zpk), [`TransferFunction::to_zpk`](crate::TransferFunction::to_zpk) | `k` is the ratio of leading coefficients, as in both; prints factored |
//! | `zeros(ss)`, `tzero` | `tzero` | [`StateSpace::zeros`](crate::StateSpace::zeros), [`transmission_zeros`](crate::StateSpace::transmission_zeros) | invariant zeros (Emami-Naeini–Van Dooren) |
//! | `minreal` | `minreal` | [`TransferFunction::minreal`](crate::TransferFunction::minreal), [`StateSpace::minreal`](crate::StateSpace::minreal) | returns what was cancelled or removed too |
//! | `ctrb`, `obsv` | `ctrb`, `obsv`, `ctrbf` | [`structure::ctrb`](crate::structure::ctrb), [`obsv`](crate::structure::obsv), [`controllable_staircase`](crate::structure::controllable_staircase), [`pbh`](crate::structure::pbh) | ranks numerically, with margins |
//! | `lyap`, `dlyap`, `gram` | `lyap`, `dlyap`, `gram` | [`structure::lyap`](crate::structure::lyap), [`dlyap`](crate::structure::dlyap), [`gram`](crate::structure::gram) | |
//! | `care`, `dare` | `icare`, `idare` | [`structure::care`](crate::structure::care), [`dare`](crate::structure::dare) | residual and stability checked; an `Err` says why no stabilising solution exists |
//! | `hsvd`, `balred`, `balreal` | `hsvd`, `balred`, `balreal` | [`structure::hsvd`](crate::structure::hsvd), [`balred`](crate::structure::balred), [`balreal`](crate::structure::balreal) | the error bound `2 Σ σᵢ` with the result; unstable part kept |
//! | `place`, `acker` | `place`, `acker` | [`design::place`](crate::design::place), [`acker`](crate::design::acker) | `u = −K x` |
//! | `lqr`, `dlqr`, `lqe`, `dlqe` | `lqr`, `dlqr`, `lqe`, `dlqe` | [`design::lqr`](crate::design::lqr), [`dlqr`](crate::design::dlqr), [`lqe`](crate::design::lqe), [`dlqe`](crate::design::dlqe) | `lqr_cross` for the cross weight N |
//! | `create_statefbk_iosystem` | `ss(A - B*K, B, C, D)` | [`design::state_feedback`](crate::design::state_feedback); [`StateFeedback`](crate::design::StateFeedback) around a nonlinear model | |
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
//! - **Margins of loops with exact delays** and every crossover found by root finding
//!   ([`freq::stability_margins`](crate::freq::stability_margins) of a
//!   [`DelayedSystem`](crate::delay::DelayedSystem)); python-control evaluates delays only as
//!   Padé approximations.
//! - **Exact holds as integrators**: [`Zoh`](crate::sim::Zoh) and [`Foh`](crate::sim::Foh) run
//!   continuous LTI models on the same surface as RK4, the step for a stiff model.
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
//! Frequency analysis, sampling and design (python-control's `margin`, `c2d`, `rlocus`,
//! `place`, `lqr`, `minreal`, `balred`):
//! ```
//! use dynsys::prelude::*;
//! use dynsys::{design, freq, structure};
//! // fin servo loop with La neglected, K = 10 (4-S-2): 45000 / (s (s + 361.2))
//! let l = TransferFunction::new(&[45000.0], &[1.0, 361.2, 0.0])?;
//! let m = freq::stability_margins(&l)?;                // margin(L)
//! assert!(m.gain_margin.is_infinite() && m.phase_margin > 60.0);
//! let rl = freq::root_locus(&l)?;                       // rlocus: meet at -180.6
//! assert!((rl.breakaway[0].s.re + 180.6).abs() < 1e-9);
//! let ld = l.c2d(1e-3, C2d::Zoh)?;                      // c2d(L, 1e-3, 'zoh')
//! assert_eq!(ld.sample_time(), Some(1e-3));
//! let cl = l.feedback(&TransferFunction::gain(1.0))?.to_state_space()?;
//! let hinf = freq::hinf_norm(&cl)?;                     // hinfnorm: the resonance peak
//! assert!(hinf.value >= 1.0);
//! // a double integrator: poles placed at -1 ± j, then LQR with Q = I, R = 1
//! let (a, b) = (DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]), DMatrix::from_row_slice(2, 1, &[0.0, 1.0]));
//! let k = design::place(&a, &b, &[Complex64::new(-1.0, 1.0), Complex64::new(-1.0, -1.0)])?;
//! assert!((k[(0, 0)] - 2.0).abs() < 1e-12 && (k[(0, 1)] - 2.0).abs() < 1e-12);  // s² + 2s + 2
//! let lq = design::lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1))?;
//! assert!((lq.gain[(0, 1)] - 3f64.sqrt()).abs() < 1e-12);
//! // a model with a cancelling pair, reduced by minreal and balred
//! let g = TransferFunction::new(&[1.0, 1.0], &[1.0, 3.0, 2.0])?.to_state_space()?; // (s+1)/((s+1)(s+2))
//! assert_eq!(g.minreal()?.system.n_states(), 1);
//! let fast = TransferFunction::new(&[1.0, 101.0], &[1.0, 101.0, 100.0])?.to_state_space()?;
//! let red = structure::balred(&fast, 1, structure::Reduction::Truncate)?;
//! assert_eq!(red.system.n_states(), 1);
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
