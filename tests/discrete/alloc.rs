//! No heap allocation inside the stepping loop of the exact holds and the discrete
//! recursion: with a counting global allocator, the allocations of a run do not depend on its
//! number of steps (fixed-size and general steppers, reused responses and streams), and
//! reusing a response of the right size allocates the same as streaming.
use dynsys::prelude::*;

use crate::common::alloc::allocs_of;
use crate::common::chain::chain as system;

/// Allocations of a run of `t_end` into a response reused (sized by a first run), and of a
/// streamed run.
fn counts<M: Simulator<StateSpace>>(m: &M, g: &StateSpace, t_end: f64) -> (usize, usize) {
    let x0 = vec![0.0; g.n_states()];
    let u = OnInput {
        signal: StepInput::unit(),
        index: 0,
        n: g.n_inputs(),
    };
    let mut r = Response::default();
    m.run(g, &u, &x0, t_end, Record::all().reuse(&mut r))
        .unwrap();
    let reused = allocs_of(|| {
        m.run(g, &u, &x0, t_end, Record::all().reuse(&mut r))
            .unwrap();
    });
    let mut sum = 0.0;
    let streamed = allocs_of(|| {
        m.run(
            g,
            &u,
            &x0,
            t_end,
            Record::all().stream(|_, _, y| sum += y[0]),
        )
        .unwrap();
    });
    assert!(sum.is_finite());
    (reused, streamed)
}

#[test]
fn holds_and_the_recursion_allocate_nothing_per_step() {
    // fixed-size (3 states) and general (9 states) steppers
    for (n, m, p) in [(3, 1, 1), (9, 2, 3)] {
        let g = system(n, m, p);
        let d = g.c2d(0.01, C2d::Zoh).unwrap();
        let zoh = Zoh::new(0.01).unwrap();
        let foh = Foh::new(0.01).unwrap();
        let rk4 = Rk4::new(0.01).unwrap();
        for (what, short, long) in [
            ("zoh", counts(&zoh, &g, 1.0), counts(&zoh, &g, 100.0)),
            ("foh", counts(&foh, &g, 1.0), counts(&foh, &g, 100.0)),
            ("recursion", counts(&rk4, &d, 1.0), counts(&rk4, &d, 100.0)),
        ] {
            // 100 against 10 000 steps: the same allocations (the matrices, built once)
            assert_eq!(
                short, long,
                "{what} {n} states: (reused, streamed) allocations"
            );
        }
    }
}
