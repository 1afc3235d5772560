//! Frequency-domain analysis: Bode and Nyquist data, stability margins, bandwidth, peak gain and
//! norms, sensitivity functions, root loci — for [`TransferFunction`], [`StateSpace`] (MIMO,
//! per channel) and [`DelayedSystem`] with its exact delays `e^{−sτ}`.
//!
//! | question | function | python-control / MATLAB |
//! |---|---|---|
//! | magnitude and phase on a grid | [`bode`] (and `bode` methods), [`Bode`], [`BodeMatrix`] | `frequency_response`, `bode_plot` / `bode` |
//! | a grid that resolves every pole and zero | [`frequency_grid`] | `_default_frequency_range` |
//! | Nyquist curve, encirclements of −1 | [`nyquist`], [`Nyquist`] | `nyquist_response` / `nyquist` |
//! | gain, phase, delay, stability margins, every crossover | [`stability_margins`], [`Margins`] | `stability_margins`, `margin` / `allmargin` |
//! | bandwidth | [`bandwidth`], [`bandwidth_with_drop`] | `bandwidth` |
//! | peak gain, H∞ norm and its frequency | [`peak_gain`], [`hinf_norm`], [`Peak`] | `linfnorm`, `norm(sys, inf)` / `getPeakGain`, `hinfnorm` |
//! | H2 norm | [`h2_norm`] | `norm(sys, 2)` |
//! | S, T, PS, CS of a loop | [`sensitivity`], [`complementary_sensitivity`], [`gang_of_four`] | `gangof4_response` / `loopsens` |
//! | root locus, breakaway points, critical gains | [`root_locus`], [`RootLocus`], [`closed_loop_poles`], [`gain_for_pole`] | `root_locus_map` / `rlocus`, `rlocfind` |
//!
//! **Nothing is read from a grid.** Crossover frequencies, the bandwidth, the distance to −1
//! and peaks are roots found by Brent's method from brackets (a scan of the response, and for
//! rational models the real roots of polynomials in ω, python-control's method), polished on
//! the response itself to rounding; the H∞ norm is the Bruinsma–Steinbuch level-set iteration.
//! The phase is continuous from `ω → 0+` whatever the grid: from the factors for rational
//! channels, by continuation with delays (the steps bisected until no turn is skipped).
//!
//! **Conventions.** ω in rad/s, ω ≥ 0; phases in degrees; gains absolute (not dB) except
//! [`Bode::magnitude_db`]; loops under negative unity feedback (`L / (1 + L)`; for positive
//! feedback pass `−L`), as python-control and MATLAB. A SISO function given a MIMO model is an
//! error naming its size: pick a channel with `select_outputs` / `select_inputs`.
//!
//! **Discrete time.** Every function takes discrete-time models ([`TimeDomain::Discrete`](crate::TimeDomain::Discrete)) too:
//! the response is `G(e^{jωTs})`, the automatic grids end at the Nyquist frequency `π/Ts`
//! (python-control's range, which stops below it), and everything found by root finding is
//! found on the Cayley (bilinear) image `G_c(s) = G((1 + s)/(1 − s))`: the map takes the unit
//! circle onto the imaginary axis, `e^{jωTs} ↦ jν`, `ν = tan(ωTs/2)`, and the outside of the
//! circle onto the right half-plane, so the crossings, the continuous phase, the
//! Bruinsma–Steinbuch iteration (on `A_c = (A + I)⁻¹(A − I)`, `B_c = √2 (A + I)⁻¹B`,
//! `C_c = √2 C(A + I)⁻¹`, `D_c = D − C(A + I)⁻¹B`) and the Nyquist count apply unchanged, and
//! each frequency found is taken back by `ω = 2 atan(ν)/Ts` and evaluated on the model itself.
//! Where a discrete analysis differs:
//! * `G(−1)` is real: when it is negative the curve crosses the negative real axis at `π/Ts`,
//!   a phase crossover and a critical gain of the root locus (a branch leaving the unit circle
//!   at `z = −1`); python-control's `stability_margins` keeps only `0 ≤ ωTs < π` and misses it.
//! * The delay margin is in seconds, `PM/ω_c` as in continuous time: on the unit circle a delay
//!   of `k` samples `z^{−k}` is `e^{−jωkTs}`, so `k Ts` equal to it puts −1 on the curve.
//!   MATLAB's `allmargin` gives it in sample periods (divide by `Ts`); python-control's
//!   `stability_margins` has no delay margin.
//! * The H2 norm is from the discrete Gramian, `‖G‖₂² = trace(D Dᵀ + C P Cᵀ)`, finite with a
//!   direct feedthrough; stability means poles inside the unit circle (H∞, H2, the Nyquist
//!   count, the root locus' stable gains).
//! * A pole at `z = −1` (infinite gain at `π/Ts`, a pole at `s = ∞` of the image) is handled
//!   explicitly: the peak gain is `∞` at `π/Ts`, the automatic grid stops just below it, a
//!   Nyquist count is an error.
//! * A discrete model is never combined with a continuous one or a delay model: the
//!   interconnections (`series`, `feedback`, the sensitivity functions) return
//!   [`Error::TimeDomainMismatch`](crate::Error::TimeDomainMismatch) naming both domains.
//!
//! ```
//! use dynsys::prelude::*;
//! use dynsys::freq::stability_margins;
//! // the same PI loop around the dc motor, sampled at 10 ms by a zero-order hold
//! let motor = TransferFunction::new(&[2.0], &[0.5, 1.0])?.c2d(0.01, C2d::Zoh)?;
//! let pi = TransferFunction::new_discrete(&[0.8, -0.78], &[1.0, -1.0], 0.01)?; // 0.8 + 0.02/(z - 1)
//! let m = stability_margins(&pi.series(&motor)?)?;
//! assert_eq!(m.stable, Some(true));
//! assert!(m.phase_margin > 60.0 && m.gain_crossover < std::f64::consts::PI / 0.01);
//! # Ok::<(), dynsys::Error>(())
//! ```
//!
//! ```
//! use dynsys::prelude::*;
//! use dynsys::freq::stability_margins;
//! // a PI controller around a dc motor's speed, 20 ms of transport delay in the loop
//! let motor = TransferFunction::new(&[2.0], &[0.5, 1.0])?;          // ω / ea
//! let pi = TransferFunction::new(&[0.8, 2.0], &[1.0, 0.0])?;         // 0.8 + 2 / s
//! let l = DelayedSystem::from_transfer_function(&pi.series(&motor)?, 0.02, 0.0)?;
//! let m = stability_margins(&l)?;
//! assert_eq!(m.stable, Some(true));
//! assert!(m.phase_margin > 60.0 && m.delay_margin > 0.2 && m.gain_margin > 10.0);
//! # Ok::<(), dynsys::Error>(())
//! ```
//!
//! ## Files
//! `model` (what is evaluated), `cayley` (the bilinear map of a discrete model), `hessenberg` (fast evaluation of a realisation), `grid` (grid checks, the automatic grid), `solve` (Brent's
//! root finding and maximisation), `phase` (continuous phase), `bode`, `crossings` (every root
//! on the frequency axis), `nyquist`, `margins`, `bandwidth`, `hinf` (peak gain, H∞), `h2`
//! (H2 from the Gramian), `sensitivity`, `root_locus`.

use crate::delay::DelayedSystem;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

mod bandwidth;
mod bode;
mod cayley;
mod crossings;
mod grid;
mod h2;
mod hessenberg;
mod hinf;
mod margins;
pub(crate) mod model;
mod nyquist;
mod phase;
mod root_locus;
mod sensitivity;
mod solve;

pub use bandwidth::{bandwidth, bandwidth_with_drop};
pub use bode::{Bode, BodeMatrix, bode};
pub use grid::frequency_grid;
pub use h2::h2_norm;
pub use hinf::{Peak, hinf_norm, peak_gain};
pub use margins::{GainCrossover, Margins, PhaseCrossover, stability_margins};
pub use nyquist::{Nyquist, nyquist};
pub use root_locus::{
    Asymptotes, AxisCrossing, BreakPoint, LocusGain, RootLocus, closed_loop_poles, gain_for_pole,
    root_locus,
};
pub use sensitivity::{
    GangOfFour, LoopModel, complementary_sensitivity, gang_of_four, sensitivity,
};

/// A model with a frequency response: [`TransferFunction`], [`StateSpace`] and
/// [`DelayedSystem`] (exact delays `e^{−sτ}`). Sealed.
pub trait FrequencyDomain: model::FreqModel {}

impl FrequencyDomain for TransferFunction {}
impl FrequencyDomain for StateSpace {}
impl FrequencyDomain for DelayedSystem {}
