//! The chapter's component models (SPEC section 5), one module each. Every model is a
//! parameter struct whose `Default` is the chapter's numbers where it prints them, with a
//! `validate()` that names a bad parameter, and methods building its state equations
//! ([`crate::StateSpace`]) and transfer functions ([`crate::TransferFunction`]).
//!
//! | model | chapter | module |
//! |---|---|---|
//! | armature-controlled dc motor | 4-200 … 4-217, Fig. 4-70 … 4-72 | [`dc_motor`] |
//! | fly-by-wire fin position servo | Example 4-11-1, 4-305 … 4-S-5 | [`fin_servo`] |
//! | mass-spring-friction, force at the spring's end | Example 4-10-2, 4-292 … 4-301 | [`mass_spring`] |
//! | pneumatic and liquid-level tanks | Examples 4-10-3, 4-10-4, 4-302 … 4-304 | [`tanks`] |
//! | mechanical, fluid, thermal ↔ electrical analogies | 4-287 … 4-291, Table 4-8 | [`analogies`] |
//! | quarter-car suspension, passive, active, 2-DOF | Example 4-11-3, 4-322 … 4-329 | [`quarter_car`] |

pub mod analogies;
pub mod dc_motor;
pub mod fin_servo;
pub mod mass_spring;
pub mod quarter_car;
pub mod tanks;
