//! The RK4 step of an LTI model in split form, for `L` lanes of `N` states
//! (`[state][lane]`; one lane for a single run): the state, the step's kernel, the quick
//! finiteness test and the folds. The stepper that runs them is `lanes`.
//!
//! With `P = M − I` (computed directly by the stage kernel, see [`LtiPropagator`]) and
//! `g = N0 u(t) + N1 u(t + h/2) + N2 u(t + h)` the RK4 step is the increment
//! `x⁺ = x + P x + g`. The state is kept as a sum `x = X + x̃` of a part `X` that changes
//! every [`FOLD_EVERY`] steps only and a small part `x̃` that takes the increments:
//! ```text
//! x̃⁺ = P x̃ + ((g + q) + x̃),    q = P X   (computed when X changes)
//! ```
//! Every [`FOLD_EVERY`] steps `X` absorbs `x̃` exactly (`X + x̃ = X' + x̃'` by Knuth's two-sum)
//! and `q` is recomputed. The folds of a lane are counted from the step its state leaves
//! exact rest (`x = 0`, if it starts there), so a run from rest whose input starts later is
//! the earlier run shifted, to the bit (what exact delays of whole steps rely on); each lane
//! of a group keeps its own count. The increments are rounded at the scale of `x̃` — a few steps' worth
//! of change — instead of the scale of `x`, so long runs with small steps do not drift by
//! rounding (the step as `x⁺ = M x + …` loses the digits of `hA` in `M`'s entries near 1, the
//! plain increment form rounds at `|x|` every step); and the step costs the same as `M x + g`
//! on the critical path: `x̃` joins the sum as a leaf next to `g + q`, not after it. The
//! sum over `j` of `P_ij x̃_j` and that leaf is a fixed tree (up to four partial sums of every
//! fourth column, then pairs), the same in every lane.
//!
//! [`LtiPropagator`]: super::lti::LtiPropagator

/// Steps between two folds of the small part of the state into the large one (the small
/// part then holds at most this many increments, so its rounding stays that many times
/// below the state's; a fold costs a matrix–vector product).
pub(crate) const FOLD_EVERY: usize = 64;

/// `a + b = s + e` exactly, `s = fl(a + b)` (Knuth's two-sum, any order of magnitudes).
#[inline(always)]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// The state of a lane group (what a replay restores).
#[derive(Clone, Copy)]
pub(super) struct State<const N: usize, const L: usize> {
    /// the large part `X` of the state
    pub(super) xhi: [[f64; L]; N],
    /// the small part `x̃`
    pub(super) xlo: [[f64; L]; N],
    /// `q = P X`
    pub(super) q: [[f64; L]; N],
    /// `g + q` of a held input
    pub(super) gq: [[f64; L]; N],
    /// steps done
    pub(super) steps: usize,
    /// the step after which lane `l` folds next, and the earliest of them
    pub(super) fold_at: [usize; L],
    pub(super) next_fold: usize,
    /// lanes still exactly at rest since the start (their fold count has not begun)
    pub(super) resting: [bool; L],
    pub(super) any_resting: bool,
}

impl<const N: usize, const L: usize> State<N, L> {
    /// The steps before the next fold that need nothing but the kernel: the steps up to the
    /// one whose end is the next fold (which the general loop does), none when that is the
    /// next step. (Meaningful for a group that is not resting, whose folds are counted.)
    #[inline(always)]
    pub(super) fn plain_steps(&self) -> usize {
        self.next_fold.saturating_sub(self.steps).saturating_sub(1)
    }
}

/// `N` rows of `L` lanes: a column of a matrix, or a vector, across the lanes.
pub(super) type Cols<const N: usize, const L: usize> = [[f64; L]; N];

/// `a + b`, elementwise (over rows and lanes alike: one dimension for the vectoriser).
#[inline(always)]
pub(super) fn add<const N: usize, const L: usize>(a: &Cols<N, L>, b: &Cols<N, L>) -> Cols<N, L> {
    std::array::from_fn(|i| std::array::from_fn(|l| a[i][l] + b[i][l]))
}

/// `col · x`: the column `col` of every lane times that lane's scalar `x`.
#[inline(always)]
pub(super) fn scale<const N: usize, const L: usize>(col: &Cols<N, L>, x: &[f64; L]) -> Cols<N, L> {
    std::array::from_fn(|i| std::array::from_fn(|l| col[i][l] * x[l]))
}

/// `P x̃ + (gq + x̃)`, the new small part: up to four partial sums of the columns
/// `j ≡ c (mod 4)` (each in increasing `j`), then pairs with the leaf `gq + x̃` (module docs).
/// Whole columns at a time, so the same operations vectorise over the rows of one lane and
/// over the lanes of a group.
///
/// Three states pair `(p0 + p1) + (p2 + leaf)`: a single run's vectoriser then pairs rows 0
/// and 1 and sums row 2 with scalar additions, 10 cycles of dependent operations a step.
/// The earlier pairing `(p0 + p2) + (p1 + leaf)` made it sum row 2 in a vector
/// with a horizontal addition, 11 cycles, and ran the dc motor's reused-storage loop about
/// 10 % slower (5.5–5.6 against 4.8–5.1 ns a step, default target, the same 60.1
/// instructions a step). Lane groups vectorise over the lanes, where any pairing costs the
/// same.
#[inline(always)]
pub(super) fn kernel<const N: usize, const L: usize>(
    p: &[Cols<N, L>; N],
    x: &Cols<N, L>,
    gq: &Cols<N, L>,
) -> Cols<N, L> {
    let k = if N < 4 { N } else { 4 };
    let part = |c: usize| part_sum(p, x, c, k);
    let leaf = add(gq, x);
    match k {
        1 => add(&part(0), &leaf),
        2 => add(&add(&part(0), &leaf), &part(1)),
        3 => add(&add(&part(0), &part(1)), &add(&part(2), &leaf)),
        _ => add(
            &add(&add(&part(0), &part(3)), &part(2)),
            &add(&part(1), &leaf),
        ),
    }
}

/// The partial sum `Σ P_j x_j` over the columns `j = c, c + k, c + 2k, …` (in increasing `j`)
/// of [`kernel`]; a function of its own so it is inlined (a closure was not, measured).
#[inline(always)]
pub(super) fn part_sum<const N: usize, const L: usize>(
    p: &[Cols<N, L>; N],
    x: &Cols<N, L>,
    c: usize,
    k: usize,
) -> Cols<N, L> {
    let mut s = scale(&p[c], &x[c]);
    let mut j = c + k;
    while j < N {
        s = add(&s, &scale(&p[j], &x[j]));
        j += k;
    }
    s
}

/// Whether a live lane's state `X + x̃` may not be finite: the quick test of a step, branch-free
/// over the lanes. Each lane's sum `s = Σ_i x_i` is finite when every `x_i` is, so `s − s` is
/// 0, and NaN when some `x_i` is ±∞ or NaN; the lanes' `s − s` summed are 0 or NaN. A false
/// alarm (a sum of finite states that overflows, beyond 1e308) only sends the step to the
/// exact test per state of the callers ([`fail_now`](super::driver::fail_now)). Arithmetic instead of a test of the
/// exponent bits per state, which moves every value into an integer register: 14 instead of 28
/// instructions a step for the dc motor (callgrind).
#[inline(always)]
#[allow(clippy::eq_op)] // s − s is the test (0 or NaN)
pub(super) fn any_bad<const N: usize, const L: usize>(
    live: &[bool; L],
    xhi: &Cols<N, L>,
    xlo: &Cols<N, L>,
) -> bool {
    // sums from −0 (the identity of +: the compiler drops the first addition)
    let mut s = [-0.0; L];
    for i in 0..N {
        for l in 0..L {
            s[l] += xhi[i][l] + xlo[i][l];
        }
    }
    let mut d = -0.0;
    for l in 0..L {
        // (one lane: a single run, which ends when its lane fails)
        d += if L == 1 || live[l] { s[l] - s[l] } else { 0.0 };
    }
    // d is 0 or NaN: one self-comparison
    d.is_nan()
}

/// Folds the lanes in `due`: `X, x̃ ← two_sum(X, x̃)`, `q = P X`, `g + q`.
#[inline(always)]
pub(super) fn fold<const N: usize, const L: usize>(
    p: &[[[f64; L]; N]; N],
    g: &[[f64; L]; N],
    st: &mut State<N, L>,
    due: [bool; L],
) {
    for i in 0..N {
        for (l, &d) in due.iter().enumerate() {
            if d {
                (st.xhi[i][l], st.xlo[i][l]) = two_sum(st.xhi[i][l], st.xlo[i][l]);
            }
        }
    }
    let mut q = [[0.0; L]; N];
    for (col, xj) in p.iter().zip(&st.xhi) {
        for (qi, pij) in q.iter_mut().zip(col) {
            for l in 0..L {
                qi[l] += pij[l] * xj[l];
            }
        }
    }
    for i in 0..N {
        for l in 0..L {
            if due[l] {
                st.q[i][l] = q[i][l];
                st.gq[i][l] = g[i][l] + q[i][l];
            }
        }
    }
}

/// After a step: lanes at rest that still are restart their fold count, the others stop
/// resting; the lanes whose count is up fold. (Inlined, as all of a step: a call inside the
/// stepping loop would keep the state in memory instead of registers.)
#[inline(always)]
pub(super) fn after_step<const N: usize, const L: usize>(
    p: &[[[f64; L]; N]; N],
    g: &[[f64; L]; N],
    st: &mut State<N, L>,
) {
    let mut xlo = st.xlo;
    after_step_local(p, g, st, &mut xlo);
    st.xlo = xlo;
}

/// [`after_step`] for a stepping loop that keeps the small part `x̃` in a local of its own
/// (`xlo`, in registers): `st` sees it only for the rare part.
#[inline(always)]
pub(super) fn after_step_local<const N: usize, const L: usize>(
    p: &[[[f64; L]; N]; N],
    g: &[[f64; L]; N],
    st: &mut State<N, L>,
    xlo: &mut Cols<N, L>,
) {
    st.steps += 1;
    if st.any_resting || st.steps == st.next_fold {
        st.xlo = *xlo;
        bookkeeping(p, g, st);
        *xlo = st.xlo;
    }
}

/// The rare part of [`after_step`]: resting lanes and folds.
#[inline(always)]
pub(super) fn bookkeeping<const N: usize, const L: usize>(
    p: &[[[f64; L]; N]; N],
    g: &[[f64; L]; N],
    st: &mut State<N, L>,
) {
    if st.any_resting {
        for l in 0..L {
            if st.resting[l] {
                if (0..N).all(|i| st.xlo[i][l] == 0.0) {
                    st.fold_at[l] = st.steps + FOLD_EVERY;
                } else {
                    st.resting[l] = false;
                }
            }
        }
        st.any_resting = st.resting.iter().any(|r| *r);
        st.next_fold = st.fold_at.iter().copied().fold(usize::MAX, usize::min);
    }
    if st.steps == st.next_fold {
        let due = std::array::from_fn(|l| st.fold_at[l] == st.steps);
        for (f, d) in st.fold_at.iter_mut().zip(due) {
            if d {
                *f += FOLD_EVERY;
            }
        }
        st.next_fold = st.fold_at.iter().copied().fold(usize::MAX, usize::min);
        fold(p, g, st, due);
    }
}
