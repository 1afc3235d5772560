//! The chapter's component models (SPEC section 5), one file per component.
//!
//! Each model has a parameter struct whose `Default` holds the chapter's numbers where it gives
//! them, validation that names the culprit, its state order and units in the docs, and, when it
//! is nonlinear, a [`Dynamics`](crate::sim::Dynamics) implementation written once (generic over
//! the scalar, so Jacobians are exact) plus its closed-form linearisation as a
//! [`StateSpace`](crate::StateSpace).
//!
//! | model | chapter | module |
//! |---|---|---|
//! | pendulum | Examples 4-9-1, 4-9-2 (4-241 … 4-265) | [`pendulum`] |
//! | saturation nonlinearity | supplementary example (4-S1 … 4-S9) | [`saturation`] |
//! | example nonlinear systems | (4-230), (4-231); Example 4-9-3 (4-266 … 4-275) | [`nonlinear_examples`] |
//! | magnetic-levitation ball | Example 4-9-4 (4-276 … 4-286) | [`maglev`] |
//! | sun tracker | Fig. 4-80 … 4-83 (4-309 … 4-321) | [`sun_tracker`] |

pub mod maglev;
pub mod nonlinear_examples;
pub mod pendulum;
pub mod saturation;
pub mod sun_tracker;
