//! Long fixed-step runs do not drift by rounding: the LTI fast path against closed forms and
//! the matrix exponential with small steps, where RK4's truncation error is far below the
//! rounding of the state (so what is measured is rounding).
use dynsys::prelude::*;
use dynsys::sim::OnInput;
use nalgebra::DMatrix;

use crate::common::lti::{Rng, exact_constant_input, random_stable};

/// ControlSystems.jl's own tolerance in its test of this step response
/// (`lib/ControlSystemsBase/test/test_timeresp.jl`, "Step ss": `@test x ≈ xreal atol=1e-14`,
/// Julia's `isapprox` on arrays: the 2-norm of the difference over all states, samples and
/// both inputs). Its samples come from the exact ZOH discretisation; ours from RK4, whose
/// truncation error at these steps (below (h·2)⁴/120 · t ≈ 3e-17 at h = 1e-4) is negligible.
const CONTROLSYSTEMS_ATOL: f64 = 1e-14;

/// The system of that test: `[−1 0 0; 0 −2 −1; 0 1 0]`, `B = [1 0; 0 1; 0 0]`: a first-order
/// lag on input 1 and a double pole at −1 (2 states) on input 2.
fn controlsystems_sysss() -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(3, 3, &[-1.0, 0.0, 0.0, 0.0, -2.0, -1.0, 0.0, 1.0, 0.0]),
        DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
        DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, -1.0]),
        DMatrix::zeros(2, 2),
    )
    .unwrap()
}

/// The closed forms of that test: input 1 gives `x1 = 1 − e^−t`, input 2 gives
/// `x2 = t e^−t`, `x3 = 1 − e^−t (t + 1)`.
fn closed_form(input: usize, t: f64) -> [f64; 3] {
    let e = (-t).exp();
    if input == 0 {
        [1.0 - e, 0.0, 0.0]
    } else {
        [0.0, t * e, 1.0 - e * (t + 1.0)]
    }
}

#[test]
fn controlsystems_step_response_is_within_its_own_tolerance_for_small_steps() {
    let sys = controlsystems_sysss();
    // t = 0:0.05:2 as in the test, the samples every 0.05 s of runs with smaller steps
    for h in [1e-4f64, 2e-5, 5e-6] {
        let every = (0.05 / h).round() as usize;
        let sim = Rk4::new(h).unwrap();
        let mut sq = 0.0;
        for input in 0..2 {
            let r = sim
                .run(
                    &sys,
                    &OnInput {
                        signal: StepInput::unit(),
                        index: input,
                        n: 2,
                    },
                    &[0.0; 3],
                    2.0,
                    Record::every(every),
                )
                .unwrap();
            assert_eq!(r.n_samples(), 41);
            for (k, t) in r.times().iter().enumerate() {
                let want = closed_form(input, *t);
                for (i, w) in want.iter().enumerate() {
                    sq += (r.state(i)[k] - w).powi(2);
                }
            }
        }
        let err = sq.sqrt();
        println!("h = {h:e}: ‖x − xreal‖ = {err:.2e}");
        assert!(err <= CONTROLSYSTEMS_ATOL, "h = {h}: {err:e}");
    }
}

/// The state after many small steps against the augmented matrix exponential (nalgebra's
/// Padé `exp`), on the fixed-size stepper (4 states) and the general one (24 states). The
/// error must not grow as the step shrinks (stored as `x⁺ = M x + …` it grew like the number
/// of steps). Tolerance: 2e-14 relative, about 100 roundings of the state — the reference
/// itself (a Padé approximant of a 5 × 5 or 25 × 25 exponential) is good to a few 1e-15.
#[test]
fn many_small_steps_match_the_matrix_exponential() {
    const REL: f64 = 2e-14;
    let mut rng = Rng::new(16);
    for n in [4, 24] {
        let sys = random_stable(&mut rng, n, 1, 1, 0.5);
        let x0: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        let t_end = 2.0;
        let want = exact_constant_input(&sys, &x0, &[1.0], t_end);
        let mut errs = Vec::new();
        for h in [1e-3, 1e-4, 1e-5] {
            let r = Rk4::new(h)
                .unwrap()
                .run(&sys, &StepInput::unit(), &x0, t_end, Record::every(1 << 20))
                .unwrap();
            let got = nalgebra::DVector::from_fn(n, |i, _| *r.state(i).last().unwrap());
            errs.push((got - &want).norm() / want.norm());
        }
        println!("n = {n}: relative errors at h = 1e-3, 1e-4, 1e-5: {errs:?}");
        for (e, h) in errs.iter().zip(["1e-3", "1e-4", "1e-5"]).skip(1) {
            assert!(*e <= REL, "n = {n}, h = {h}: {e:e}");
        }
    }
}
