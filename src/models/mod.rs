//! The chapter's component models (SPEC section 5), one file per component.
//!
//! Each model has a parameter struct whose `Default` holds the chapter's numbers where it gives
//! them, validation that names the culprit, its state order and units in the docs, its state
//! equations as a [`StateSpace`](crate::StateSpace) and its transfer functions as
//! [`TransferFunction`](crate::TransferFunction)s, and, when it is nonlinear, a
//! [`Dynamics`](crate::sim::Dynamics) implementation written once (generic over the scalar, so
//! Jacobians are exact) plus its closed-form linearisation.
//!
//! | model | chapter | module |
//! |---|---|---|
//! | armature-controlled dc motor | 4-200 … 4-217, Fig. 4-70 … 4-72 | [`dc_motor`] |
//! | pendulum | Examples 4-9-1, 4-9-2 (4-241 … 4-265) | [`pendulum`] |
//! | saturation nonlinearity | supplementary example (4-S1 … 4-S9) | [`saturation`] |
//! | example nonlinear systems | (4-230), (4-231); Example 4-9-3 (4-266 … 4-275) | [`nonlinear_examples`] |
//! | magnetic-levitation ball | Example 4-9-4 (4-276 … 4-286) | [`maglev`] |
//! | mechanical, fluid, thermal ↔ electrical analogies | 4-287 … 4-291, Table 4-8 | [`analogies`] |
//! | mass-spring-friction, force at the spring's end | Example 4-10-2, 4-292 … 4-301 | [`mass_spring`] |
//! | pneumatic and liquid-level tanks | Examples 4-10-3, 4-10-4, 4-302 … 4-304 | [`tanks`] |
//! | fly-by-wire fin position servo | Example 4-11-1, 4-305 … 4-S-5 | [`fin_servo`] |
//! | sun tracker | Fig. 4-80 … 4-83 (4-309 … 4-321) | [`sun_tracker`] |
//! | quarter-car suspension, passive, active, 2-DOF | Example 4-11-3, 4-322 … 4-329 | [`quarter_car`] |

pub mod analogies;
pub mod dc_motor;
pub mod fin_servo;
pub mod maglev;
pub mod mass_spring;
pub mod nonlinear_examples;
pub mod pendulum;
pub mod quarter_car;
pub mod saturation;
pub mod sun_tracker;
pub mod tanks;
