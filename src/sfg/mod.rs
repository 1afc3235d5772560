//! Signal-flow graphs and Mason's gain formula (the chapter's "SFG gain formula").
//!
//! A [`SignalFlowGraph`] has named nodes (signals) and directed branches whose gains are
//! [`TransferFunction`]s; each node's value is the sum of its incoming branches' gains times
//! their start nodes' values. The chapter derives (4-209), (4-300), (4-301) and (4-306) from
//! such graphs — state diagrams (Fig. 4-71, 4-10 a) and block diagrams drawn as graphs — with
//! **Mason's gain formula**: from an input node to any node,
//!
//! `M = Σ_k P_k Δ_k / Δ`, `Δ = 1 − Σ L_i + Σ L_i L_j − Σ L_i L_j L_k + …`
//!
//! where `P_k` are the forward paths' gains, the sums in `Δ` run over the loops and over the
//! sets of two, three, … mutually non-touching loops (no node in common), and the cofactor
//! `Δ_k` is `Δ` of the loops that do not touch path `k`. [`SignalFlowGraph::mason`] returns
//! every ingredient for inspection ([`MasonGain`]: paths, loops, non-touching sets, `Δ`,
//! cofactors, gain), with a readable `Display`.
//!
//! # Exact arithmetic
//! Gains stay transfer functions; nothing cancels. Every term of `Δ` and of `Σ P_k Δ_k` is a
//! product of distinct branch gains (non-touching loops and a path with its non-touching loops
//! share no branch), so both are written over the one denominator `Π d_e` of the branches
//! involved: the result of a state diagram with `n` integrators `1/s` has degree `n`, not the
//! degree of a product of all the terms' denominators. Coefficients below the rounding error
//! of these sums (bounded by the same sums of absolute values) are set to zero, so an exact
//! cancellation such as `K/M − K/M` in Fig. 4-10 (a) leaves no spurious tiny coefficient.
//!
//! # Layout
//! [`graph`](SignalFlowGraph) (nodes and branches) ← `paths` (forward paths and loops, one
//! depth-first search) ← `mason` (non-touching loop sets, `Δ`, cofactors, the gain);
//! `state_diagram` (to and from [`StateSpace`]); `display` (the one-line form of gains and
//! the printed reports). Block diagrams become graphs in
//! [`BlockDiagram::to_signal_flow_graph`](crate::connect::BlockDiagram::to_signal_flow_graph).
//!
//! # Limits
//! Loops and paths of a graph can be exponentially many, and so can the terms of `Δ`. The
//! formula stops with [`Error::TooComplex`] beyond [`MAX_LOOPS`] loops, [`MAX_FORWARD_PATHS`]
//! forward paths, [`MAX_LOOP_SETS`] sets of non-touching loops, [`MAX_LOOP_SET_ENTRIES`]
//! entries stored for them (memory), [`MAX_SEARCH_STEPS`] steps of the searches, or
//! [`MAX_GAIN_WORK`] multiply-adds of its polynomial arithmetic (estimated before it starts),
//! instead of running for hours or exhausting memory: time and memory are bounded, not only
//! the counts. Every search uses an explicit stack, never recursion, so no graph overflows
//! the call stack. A product of gains that overflows f64 is [`Error::NonFinite`].
//!
//! # State diagrams
//! A graph whose branches are constants and integrators `k/s` is a state diagram:
//! [`SignalFlowGraph::to_state_space`] turns it into a [`StateSpace`] whose states are the
//! output nodes of the integrator branches, and [`SignalFlowGraph::from_state_space`] draws the
//! state diagram of a model.
//!
//! ```
//! use dynsys::prelude::*;
//! use dynsys::sfg::SignalFlowGraph;
//! // mass-spring-friction, Fig. 4-10 (a), drawn from (4-294) and (4-295)
//! let (m, b, k) = (2.0, 3.0, 5.0);
//! let s1 = TransferFunction::integrator();
//! let mut g = SignalFlowGraph::new();
//! g.add_branch("F", "y1", 1.0 / k)?;              // y1 = y2 + f / K  (4-294)
//! g.add_branch("y2", "y1", 1.0)?;
//! g.add_branch("y1", "a", k / m)?;                // y2'' = K/M (y1 − y2) − B/M y2'  (4-295)
//! g.add_branch("y2", "a", -k / m)?;
//! g.add_branch("v", "a", -b / m)?;
//! g.add_branch("a", "v", s1.clone())?;            // y2'' → y2'
//! g.add_branch("v", "y2", s1)?;                   // y2' → y2
//! let y2 = g.mason("F", "y2")?;
//! assert_eq!((y2.forward_paths().len(), y2.loops().len()), (1, 3));
//! let want = TransferFunction::new(&[1.0], &[m, b, 0.0])?;           // (4-300)
//! assert!(y2.gain().approx_eq(&want, 1e-12));
//! let y1 = g.gain("F", "y1")?;
//! let want = TransferFunction::new(&[m, b, k], &[k * m, k * b, 0.0])?; // (4-301)
//! assert!(y1.approx_eq(&want, 1e-12));
//! # Ok::<(), dynsys::Error>(())
//! ```

mod display;
mod graph;
mod limits;
mod mason;
mod paths;
mod state_diagram;

pub use display::one_line;
pub use graph::{Branch, SignalFlowGraph};
pub use limits::{
    MAX_FORWARD_PATHS, MAX_GAIN_WORK, MAX_LOOP_SET_ENTRIES, MAX_LOOP_SETS, MAX_LOOPS,
    MAX_SEARCH_STEPS,
};
pub use mason::MasonGain;
pub use paths::Path;

#[cfg(doc)]
use crate::error::Error;
#[cfg(doc)]
use crate::ss::StateSpace;
#[cfg(doc)]
use crate::tf::TransferFunction;
