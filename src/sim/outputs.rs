//! The samples of a lane group's steps: a lane's state `X + x̃`, its outputs `C x + D u`,
//! and handing them to a sink (module `lanes`, which steps the group).

use super::plumbing::Sink;
use super::split::Cols;

/// What the samples of a lane group are made of besides the state: the rows of `C`, the
/// lanes' `D u`, a scratch row for the outputs and the live lanes. Borrowed from the stepper
/// once per stretch of steps, so a stepping loop holds them in registers instead of
/// reloading them from the stepper after every sample (a sink's stores may alias it); one
/// output's row and `D u` are copied, as the loop would otherwise reload them through the
/// references (callgrind, dc motor streamed: 73.3 → 66.4 instructions a step with the
/// copies of `Lanes::held_each`).
pub(super) struct Outputs<'a, const N: usize, const L: usize> {
    c: &'a [Cols<N, L>],
    du: &'a [[f64; L]],
    /// the row of `C` and the `D u` of a model with one output (the common case)
    one: Option<(Cols<N, L>, [f64; L])>,
    /// (the vector, not a slice of it: its address is read only for several outputs)
    y_out: &'a mut Vec<f64>,
    pub(super) live: &'a [bool; L],
}

impl<'a, const N: usize, const L: usize> Outputs<'a, N, L> {
    #[inline(always)]
    pub(super) fn new(
        c: &'a [Cols<N, L>],
        du: &'a [[f64; L]],
        y_out: &'a mut Vec<f64>,
        live: &'a [bool; L],
    ) -> Self {
        let one = match (c, du) {
            ([row], [d]) => Some((*row, *d)),
            _ => None,
        };
        Outputs {
            c,
            du,
            one,
            y_out,
            live,
        }
    }

    /// Hands the live lanes' samples `(t, X + x̃, C (X + x̃) + D u)` to `sink`.
    #[inline(always)]
    pub(super) fn emit<K: Sink>(
        &mut self,
        xhi: &Cols<N, L>,
        xlo: &Cols<N, L>,
        sink: &mut K,
        t: f64,
    ) {
        for l in 0..L {
            // (one lane: a single run, which ends when its lane fails)
            if L == 1 || self.live[l] {
                let x = lane_state(xhi, xlo, l);
                if let Some((row, d)) = &self.one {
                    // sizes known to the compiler
                    sink.record_lane(l, t, &x, &[row_times(row, &x, l) + d[l]]);
                    continue;
                }
                let (c, du) = (self.c, self.du);
                for r in 0..self.y_out.len().min(c.len()).min(du.len()) {
                    self.y_out[r] = row_times(&c[r], &x, l) + du[r][l];
                }
                sink.record_lane(l, t, &x, &*self.y_out);
            }
        }
    }
}

/// Lane `l`'s state `X + x̃`, as every sample and every output makes it.
#[inline(always)]
pub(super) fn lane_state<const N: usize, const L: usize>(
    xhi: &Cols<N, L>,
    xlo: &Cols<N, L>,
    l: usize,
) -> [f64; N] {
    std::array::from_fn(|i| xhi[i][l] + xlo[i][l])
}

/// Lane `l`'s `c x` for the output row `row` (`D u` not added), summed in increasing `j`:
/// one definition for every path that makes an output, so they give the same bits.
#[inline(always)]
pub(super) fn row_times<const N: usize, const L: usize>(
    row: &Cols<N, L>,
    x: &[f64; N],
    l: usize,
) -> f64 {
    let mut acc = row[0][l] * x[0];
    for j in 1..N {
        acc += row[j][l] * x[j];
    }
    acc
}
