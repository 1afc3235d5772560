//! Equilibria by damped Newton with the exact Jacobian: the maglev current (4-284) for any
//! ball position, other unknown sets, the root chosen by the guess, and the clear errors.
use dynsys::Error;
use dynsys::linearize::{EquilibriumOptions, Unknown, equilibrium, equilibrium_with};
use dynsys::models::maglev::Maglev;
use dynsys::models::nonlinear_examples::QuadraticSystem;
use dynsys::sim::{Dynamics, Scalar};

use crate::common::nl_models::*;

#[test]
fn maglev_current_from_a_far_guess() {
    let ball = Maglev::default();
    let free = [Unknown::State(1), Unknown::State(2), Unknown::Input(0)];
    for x01 in [0.002, 0.01, 0.1] {
        for guess in [0.01, 1.0, 30.0] {
            let eq = equilibrium(&ball, &[x01, 5.0, guess], &[-3.0], &free).unwrap();
            let i0 = i0(&ball, x01);
            assert!(
                rel(eq.state[2], i0) < 1e-14,
                "x01 = {x01}, guess {guess}: {}",
                eq.state[2]
            );
            assert!(eq.residual <= 1e-12);
            assert!(eq.iterations < 50);
            assert!(eq.linearization.is_equilibrium(1e-12));
        }
    }
    // a negative guess finds the other root, -sqrt(M g x01)
    let eq = equilibrium(&ball, &[0.01, 0.0, -1.0], &[0.0], &free).unwrap();
    assert!(rel(eq.state[2], -i0(&ball, 0.01)) < 1e-14);
}

#[test]
fn position_from_a_given_current() {
    // hold the current and voltage, find position and speed: x01 = i0² / (M g)
    let ball = Maglev::default();
    let i0 = 0.1;
    let free = [Unknown::State(0), Unknown::State(1), Unknown::Input(0)];
    let eq = equilibrium(&ball, &[0.05, 0.0, i0], &[0.0], &free).unwrap();
    assert!(rel(eq.state[0], i0 * i0 / (ball.params().m * ball.params().g)) < 1e-13);
    assert!(rel(eq.input[0], ball.params().r * i0) < 1e-14);
}

#[test]
fn example_4_230_with_the_input_held() {
    // x1 + x2² = 0, x1 + r = 0 with r = 4: x1 = -4, x2 = ±2 (the guess picks the sign)
    let free = [Unknown::State(0), Unknown::State(1)];
    let eq = equilibrium(&QuadraticSystem, &[0.0, 0.5], &[4.0], &free).unwrap();
    assert!((eq.state[0] + 4.0).abs() < 1e-13 && (eq.state[1] - 2.0).abs() < 1e-13);
    assert_eq!(eq.input, vec![4.0]);
    let eq = equilibrium(&QuadraticSystem, &[0.0, -3.0], &[4.0], &free).unwrap();
    assert!((eq.state[1] + 2.0).abs() < 1e-13);
    // the linearisation there: A* = [[1, 2 x02], [1, 0]]
    assert!((eq.linearization.a()[(0, 1)] + 4.0).abs() < 1e-12);
}

#[test]
fn pendulum_rest_points() {
    let p = pendulum();
    let free = [Unknown::State(0), Unknown::State(1)];
    let eq = equilibrium(&p, &[2.5, 1.0], &[0.0], &free).unwrap();
    assert!((eq.state[0] - std::f64::consts::PI).abs() < 1e-12);
    // a constant torque tilts the rest point: sin θ0 = u l / g
    let eq = equilibrium(&p, &[0.1, 0.0], &[2.0], &free).unwrap();
    assert!((eq.state[0] - (2.0 / p.params().g).asin()).abs() < 1e-14);
}

/// x' = x² + 1 + u: no real equilibrium for u = 0.
struct NoRoot;
impl Dynamics for NoRoot {
    fn n_states(&self) -> usize {
        1
    }
    fn n_inputs(&self) -> usize {
        1
    }
    fn derivatives<T: Scalar>(&self, _t: f64, x: &[T], u: &[T], dx: &mut [T]) {
        dx[0] = x[0] * x[0] + 1.0 + u[0];
    }
}

#[test]
fn no_root_is_not_converged() {
    let e = equilibrium(&NoRoot, &[0.7], &[0.0], &[Unknown::State(0)]).unwrap_err();
    assert!(matches!(e, Error::NotConverged { .. }), "{e}");
    assert!(e.to_string().contains("Newton equilibrium search"), "{e}");
}

#[test]
fn iteration_limit_is_not_converged() {
    let ball = Maglev::default();
    let free = [Unknown::State(1), Unknown::State(2), Unknown::Input(0)];
    let opts = EquilibriumOptions {
        max_iterations: 1,
        ..EquilibriumOptions::default()
    };
    let e = equilibrium_with(&ball, &[0.01, 0.0, 30.0], &[0.0], &free, &opts).unwrap_err();
    assert!(
        matches!(e, Error::NotConverged { iterations: 1, .. }),
        "{e}"
    );
}

#[test]
fn singular_jacobians_are_errors() {
    // at x = 0, d(x² + 1 + u)/dx = 0
    let e = equilibrium(&NoRoot, &[0.0], &[0.0], &[Unknown::State(0)]).unwrap_err();
    assert!(matches!(e, Error::Singular { .. }), "{e}");
    // the pendulum's f does not depend on its input through f1: solving for (x2, u) with θ
    // held leaves f1 = x2 independent of u, f2 independent of x2 -> fine; but solving for
    // (x1, u) leaves f1 = x2 untouched by both: singular
    let p = pendulum();
    let e = equilibrium(
        &p,
        &[0.3, 0.0],
        &[0.0],
        &[Unknown::State(0), Unknown::Input(0)],
    )
    .unwrap_err();
    assert!(matches!(e, Error::Singular { .. }), "{e}");
    assert!(e.to_string().contains("State(0)"), "{e}");
}

#[test]
fn bad_unknowns_and_guesses() {
    let ball = Maglev::default();
    let x = [0.01, 0.0, 0.07];
    let two = [Unknown::State(1), Unknown::State(2)];
    assert!(matches!(
        equilibrium(&ball, &x, &[0.0], &two),
        Err(Error::LengthMismatch {
            expected: 3,
            found: 2,
            ..
        })
    ));
    let oob = [Unknown::State(1), Unknown::State(3), Unknown::Input(0)];
    assert!(matches!(
        equilibrium(&ball, &x, &[0.0], &oob),
        Err(Error::IndexOutOfRange {
            index: 3,
            len: 3,
            ..
        })
    ));
    let oob_u = [Unknown::State(1), Unknown::State(2), Unknown::Input(1)];
    assert!(matches!(
        equilibrium(&ball, &x, &[0.0], &oob_u),
        Err(Error::IndexOutOfRange {
            index: 1,
            len: 1,
            ..
        })
    ));
    let dup = [Unknown::State(1), Unknown::State(1), Unknown::Input(0)];
    assert!(matches!(
        equilibrium(&ball, &x, &[0.0], &dup),
        Err(Error::Invalid { .. })
    ));
    let free = [Unknown::State(1), Unknown::State(2), Unknown::Input(0)];
    assert!(matches!(
        equilibrium(&ball, &[0.01, 0.0], &[0.0], &free),
        Err(Error::LengthMismatch { .. })
    ));
    assert!(matches!(
        equilibrium(&ball, &[0.01, f64::NAN, 0.07], &[0.0], &free),
        Err(Error::NonFinite { index: 1, .. })
    ));
    // f infinite at the guess: the ball at the magnet, x01 = 0
    let e = equilibrium(&ball, &[0.0, 0.0, 0.07], &[0.0], &free).unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }), "{e}");
    let bad_tol = EquilibriumOptions {
        tolerance: 0.0,
        ..EquilibriumOptions::default()
    };
    assert!(matches!(
        equilibrium_with(&ball, &x, &[0.0], &free, &bad_tol),
        Err(Error::InvalidParameter { .. })
    ));
}
