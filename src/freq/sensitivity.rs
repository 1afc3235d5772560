//! Sensitivity functions of a feedback loop and the gang of four ([`gang_of_four`]).

use crate::delay::DelayedSystem;
use crate::error::{Error, Result};
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

mod sealed {
    use crate::error::Result;

    /// The interconnections the sensitivity functions need.
    pub trait LoopOps: Sized {
        /// Inputs and outputs.
        fn dims(&self) -> (usize, usize);
        /// The identity on `k` signals.
        fn identity(k: usize) -> Result<Self>;
        /// `other ∘ self` (self first).
        fn then(&self, other: &Self) -> Result<Self>;
        /// Negative feedback of `self` through `h`.
        fn closed(&self, h: &Self) -> Result<Self>;
    }
}

/// A model the sensitivity functions take: [`TransferFunction`], [`StateSpace`],
/// [`DelayedSystem`] (plant and controller of the same type). Sealed.
pub trait LoopModel: sealed::LoopOps {}

impl<T: sealed::LoopOps> LoopModel for T {}

impl sealed::LoopOps for TransferFunction {
    fn dims(&self) -> (usize, usize) {
        (1, 1)
    }
    fn identity(_: usize) -> Result<Self> {
        Ok(TransferFunction::gain(1.0))
    }
    fn then(&self, other: &Self) -> Result<Self> {
        self.series(other)
    }
    fn closed(&self, h: &Self) -> Result<Self> {
        self.feedback(h)
    }
}

impl sealed::LoopOps for StateSpace {
    fn dims(&self) -> (usize, usize) {
        (self.n_inputs(), self.n_outputs())
    }
    fn identity(k: usize) -> Result<Self> {
        StateSpace::from_gain(nalgebra::DMatrix::identity(k, k))
    }
    fn then(&self, other: &Self) -> Result<Self> {
        self.series(other)
    }
    fn closed(&self, h: &Self) -> Result<Self> {
        self.feedback(h)
    }
}

impl sealed::LoopOps for DelayedSystem {
    fn dims(&self) -> (usize, usize) {
        (self.n_inputs(), self.n_outputs())
    }
    fn identity(k: usize) -> Result<Self> {
        Ok(DelayedSystem::from(StateSpace::from_gain(
            nalgebra::DMatrix::identity(k, k),
        )?))
    }
    fn then(&self, other: &Self) -> Result<Self> {
        self.series(other)
    }
    fn closed(&self, h: &Self) -> Result<Self> {
        self.feedback(h)
    }
}

/// The four closed-loop transfer functions of a loop (see [`gang_of_four`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GangOfFour<G> {
    /// `S = (I + P C)⁻¹`: output disturbance → output.
    pub s: G,
    /// `P S = P (I + C P)⁻¹`: load disturbance → output.
    pub ps: G,
    /// `C S = C (I + P C)⁻¹`: measurement noise → control signal.
    pub cs: G,
    /// `T = P C (I + P C)⁻¹`: reference → output.
    pub t: G,
}

fn check_loop<G: LoopModel>(plant: &G, controller: &G) -> Result<()> {
    let (m, p) = plant.dims();
    let (mc, pc) = controller.dims();
    if (mc, pc) != (p, m) {
        return Err(Error::DimensionMismatch {
            what: "controller (outputs, inputs): it must take the plant's outputs and drive its \
                   inputs"
                .into(),
            expected: (m, p),
            found: (pc, mc),
        });
    }
    Ok(())
}

/// The sensitivity `S = (I + P C)⁻¹` of the loop of `plant` and `controller`.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::{sensitivity, peak_gain};
/// // the fin servo with La neglected and K = 1 (4-S-2) in unity feedback: C = 1
/// let p = TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?;
/// let s = sensitivity(&p, &TransferFunction::gain(1.0))?;   // s (s + 361.2) / (s^2 + 361.2 s + 4500)
/// assert!(s.approx_eq(&TransferFunction::new(&[1.0, 361.2, 0.0], &[1.0, 361.2, 4500.0])?, 1e-12));
/// assert!(peak_gain(&s)?.value > 1.0);                        // Ms: 1 / stability margin
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::DimensionMismatch`] unless the controller maps the plant's outputs to its inputs;
/// as the type's `feedback` (an algebraic loop of direct feedthroughs).
pub fn sensitivity<G: LoopModel>(plant: &G, controller: &G) -> Result<G> {
    check_loop(plant, controller)?;
    let (_, p) = plant.dims();
    let pc = controller.then(plant)?;
    G::identity(p)?.closed(&pc)
}

/// The complementary sensitivity `T = P C (I + P C)⁻¹`.
///
/// # Errors
/// As [`sensitivity`].
pub fn complementary_sensitivity<G: LoopModel>(plant: &G, controller: &G) -> Result<G> {
    check_loop(plant, controller)?;
    let (_, p) = plant.dims();
    let pc = controller.then(plant)?;
    pc.closed(&G::identity(p)?)
}

/// The gang of four `S`, `P S`, `C S`, `T`; python-control `gangof4_response` gives their
/// frequency responses, ControlSystems.jl `gangoffour` the four.
///
/// Sensitivity functions of a feedback loop: plant `P` and controller `C` in the loop
/// `u = C (r − y)`, `y = P u`, and the four transfer functions that say how it responds to
/// every outside signal (Åström & Murray, *Feedback Systems*, §12.1, "the gang of four"):
///
/// ```text
/// S  = (I + P C)⁻¹        output disturbance → output (sensitivity)
/// T  = P C (I + P C)⁻¹    reference → output, noise → output (complementary sensitivity)
/// PS = P (I + C P)⁻¹      load disturbance → output
/// CS = C (I + P C)⁻¹      noise → control signal
/// ```
///
/// Each is built with the interconnection of its type (`feedback`: S is the feedback of the
/// identity through `P C`, T of `P C` through the identity, PS of P through C, CS of C through
/// P), for transfer functions, state-space models (MIMO: P p×m, C m×p) and delay models (a
/// plant's delay stays exact). Nothing cancels: S and T keep the common factors of `P C`.
///
/// # Errors
/// As [`sensitivity`].
pub fn gang_of_four<G: LoopModel>(plant: &G, controller: &G) -> Result<GangOfFour<G>> {
    check_loop(plant, controller)?;
    Ok(GangOfFour {
        s: sensitivity(plant, controller)?,
        ps: plant.closed(controller)?,
        cs: controller.closed(plant)?,
        t: complementary_sensitivity(plant, controller)?,
    })
}
