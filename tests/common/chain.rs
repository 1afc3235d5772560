//! The model the allocation tests run at every size.
use dynsys::StateSpace;
use nalgebra::DMatrix;

/// A stable chain of `n` states (−1 on the diagonal, 0.5 above it), `m` inputs and `p`
/// outputs, all-ones B and C: the model the allocation tests run at every size.
pub fn chain(n: usize, m: usize, p: usize) -> StateSpace {
    let a = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            -1.0
        } else if j == i + 1 {
            0.5
        } else {
            0.0
        }
    });
    StateSpace::new(
        a,
        DMatrix::from_element(n, m, 1.0),
        DMatrix::from_element(p, n, 1.0),
        DMatrix::zeros(p, m),
    )
    .unwrap()
}
