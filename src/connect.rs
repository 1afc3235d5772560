//! Block diagrams: interconnection of blocks by named signals.
//!
//! The chapter builds every closed loop of its case studies from a block diagram — the dc motor
//! (Fig. 4-72), the fin servo (Fig. 4-79), the sun tracker (Fig. 4-83), the active quarter car
//! (Fig. 4-86). Here a diagram is a list of [`Block`]s, each a [`StateSpace`] model (or a
//! transfer function, a gain, a summing junction) whose inputs and outputs carry **signal
//! names**. A signal is driven by exactly one block output (or is an external input) and may be
//! read by any number of block inputs. [`connect`] returns the interconnected [`StateSpace`]
//! from the external inputs to the outputs you choose, as MATLAB's `connect` and
//! python-control's `interconnect` do.
//!
//! # Method
//! Stack the blocks block-diagonally (states are the blocks' states in block order) and write
//! the wiring as one static map from the block outputs `y` and the external inputs `w` to the
//! block inputs `u`: `u = M y + N w`, where `M`, `N` hold a 1 where an input reads a signal;
//! the chosen outputs select rows of `y` or of `w`. The interconnection is then solved once in
//! state space (the crate's one interconnection routine: `F = (I − D M)⁻¹`,
//! `A = A_d + B_d M F C_d`, …; an algebraic loop of direct feedthroughs has a unique solution
//! exactly when `I − D M` is regular).
//!
//! ```
//! use dynsys::prelude::*;
//! use dynsys::connect::{connect, Block};
//! // unity negative feedback around G = 4500 / (s (s + 361.2)), the fin servo with La
//! // neglected and K = 1 (4-S-2); the closed loop is s^2 + 361.2 s + 4500 (4-S-5)
//! let g = TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?;
//! let cl = connect(
//!     &[Block::sum(&["r", "-y"], "e")?, Block::from_tf(&g, "e", "y")?],
//!     &["r"],
//!     &["y", "e"],
//! )?;
//! let t = cl.transfer_function(0, 0)?;
//! assert!(t.approx_eq(&TransferFunction::new(&[4500.0], &[1.0, 361.2, 4500.0])?, 1e-12));
//! # Ok::<(), dynsys::Error>(())
//! ```

use std::collections::HashMap;

use nalgebra::DMatrix;

use crate::delay::DelayedSystem;
use crate::error::{Error, Result, check_finite};
use crate::interconnect::{Wiring, append, close, common_domain};
use crate::sfg::SignalFlowGraph;
use crate::ss::StateSpace;
use crate::tf::TransferFunction;

/// One block of a diagram: an LTI model whose inputs and outputs are named signals.
///
/// The names are single scalar signals; a MIMO block lists one name per input and per output,
/// in the order of its model's inputs and outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    sys: StateSpace,
    inputs: Vec<String>,
    outputs: Vec<String>,
    /// The exact gains `[output][input]` when the block was made from them (transfer
    /// function, gain, summing junction), for [`BlockDiagram::to_signal_flow_graph`].
    gains: Option<Vec<Vec<TransferFunction>>>,
    /// The delays of a delayed block (`sys` is then the core of its delay model, whose last
    /// inputs and outputs are the delay channels); empty otherwise.
    delays: Vec<f64>,
}

fn check_name(what: &str, name: &str) -> Result<String> {
    let n = name.trim();
    if n.is_empty() {
        return Err(Error::Invalid {
            what: format!("{what}: a signal name is empty (given `{name}`)"),
        });
    }
    Ok(n.to_string())
}

impl Block {
    /// A block of any [`StateSpace`] model; `inputs[j]` names its input `j`, `outputs[i]` its
    /// output `i`.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if the number of names differs from the model's number of
    /// inputs or outputs; [`Error::Invalid`] for an empty name.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// use dynsys::connect::Block;
    /// use nalgebra::dmatrix;
    /// // J ω' + B ω = T, θ' = ω: one input, two outputs (θ, ω)
    /// let (j, b) = (2e-4, 0.015);
    /// let mech = StateSpace::new(
    ///     dmatrix![0.0, 1.0; 0.0, -b / j],
    ///     dmatrix![0.0; 1.0 / j],
    ///     dmatrix![1.0, 0.0; 0.0, 1.0],
    ///     dmatrix![0.0; 0.0],
    /// )?;
    /// let block = Block::new(mech, &["T"], &["theta", "omega"])?;
    /// assert_eq!(block.outputs(), ["theta", "omega"]);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn new(sys: StateSpace, inputs: &[&str], outputs: &[&str]) -> Result<Block> {
        if inputs.len() != sys.n_inputs() {
            return Err(Error::LengthMismatch {
                what: "block input names (one per input of the model)".into(),
                expected: sys.n_inputs(),
                found: inputs.len(),
            });
        }
        if outputs.len() != sys.n_outputs() {
            return Err(Error::LengthMismatch {
                what: "block output names (one per output of the model)".into(),
                expected: sys.n_outputs(),
                found: outputs.len(),
            });
        }
        let inputs = inputs
            .iter()
            .map(|n| check_name("block input", n))
            .collect::<Result<Vec<_>>>()?;
        let outputs = outputs
            .iter()
            .map(|n| check_name("block output", n))
            .collect::<Result<Vec<_>>>()?;
        Ok(Block {
            sys,
            inputs,
            outputs,
            gains: None,
            delays: vec![],
        })
    }

    /// A block of a delay model ([`DelayedSystem`]): delays anywhere in a diagram, interconnected
    /// by [`connect_delayed`]; `inputs[j]` names its input `j`, `outputs[i]` its output `i`.
    ///
    /// # Errors
    /// As [`Block::new`].
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// use dynsys::connect::{connect_delayed, Block};
    /// // a loop with a 0.2 s delay in its forward path and 0.1 s in its feedback path
    /// let g = TransferFunction::new(&[2.0], &[1.0, 1.0])?;
    /// let cl = connect_delayed(
    ///     &[
    ///         Block::sum(&["r", "-m"], "e")?,
    ///         Block::delayed(&DelayedSystem::pure_delay(0.2, 1)?, &["e"], &["ed"])?,
    ///         Block::from_tf(&g, "ed", "y")?,
    ///         Block::delayed(&DelayedSystem::pure_delay(0.1, 1)?, &["y"], &["m"])?,
    ///     ],
    ///     &["r"],
    ///     &["y"],
    /// )?;
    /// let s = Complex64::new(0.0, 1.5);
    /// let l = g.eval(s) * (-0.2 * s).exp();
    /// assert!((cl.eval(s)[(0, 0)] - l / (1.0 + l * (-0.1 * s).exp())).norm() < 1e-14);
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn delayed(sys: &DelayedSystem, inputs: &[&str], outputs: &[&str]) -> Result<Block> {
        let (m, p) = (sys.n_inputs(), sys.n_outputs());
        let names = |what: &str, given: usize, want: usize| -> Result<()> {
            if given != want {
                return Err(Error::LengthMismatch {
                    what: format!("delayed block {what} names (one per {what} of the model)"),
                    expected: want,
                    found: given,
                });
            }
            Ok(())
        };
        names("input", inputs.len(), m)?;
        names("output", outputs.len(), p)?;
        Ok(Block {
            sys: sys.core().clone(),
            inputs: inputs
                .iter()
                .map(|n| check_name("block input", n))
                .collect::<Result<Vec<_>>>()?,
            outputs: outputs
                .iter()
                .map(|n| check_name("block output", n))
                .collect::<Result<Vec<_>>>()?,
            gains: None,
            delays: sys.delays().to_vec(),
        })
    }

    /// The delays of a block made by [`Block::delayed`] (empty for the others).
    pub fn delays(&self) -> &[f64] {
        &self.delays
    }

    fn with_gains(mut self, gains: Vec<Vec<TransferFunction>>) -> Block {
        self.gains = Some(gains);
        self
    }

    /// A SISO block of a proper transfer function (realised by
    /// [`TransferFunction::to_state_space`]).
    ///
    /// # Errors
    /// [`Error::Improper`] for an improper transfer function (it has no state-space
    /// realisation: write `K_b s θ` as `K_b ω` with ω an output of the mechanical block);
    /// [`Error::Invalid`] for an empty name.
    pub fn from_tf(g: &TransferFunction, input: &str, output: &str) -> Result<Block> {
        Ok(Block::new(g.to_state_space()?, &[input], &[output])?.with_gains(vec![vec![g.clone()]]))
    }

    /// A static gain `output = k · input`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] if `k` is not finite; [`Error::Invalid`] for an empty name.
    pub fn gain(k: f64, input: &str, output: &str) -> Result<Block> {
        check_finite("block gain", &[k])?;
        Ok(Block::new(
            StateSpace::from_gain(DMatrix::from_element(1, 1, k))?,
            &[input],
            &[output],
        )?
        .with_gains(vec![vec![TransferFunction::gain(k)]]))
    }

    /// A summing junction `output = ± in1 ± in2 …`: each term is a signal name with an optional
    /// leading `+` or `-` (`+` if none), e.g. `Block::sum(&["r", "-y"], "e")` for `e = r − y`.
    ///
    /// # Errors
    /// [`Error::Empty`] for no terms; [`Error::Invalid`] for a term without a name.
    pub fn sum(terms: &[&str], output: &str) -> Result<Block> {
        if terms.is_empty() {
            return Err(Error::Empty {
                what: format!("terms of the summing junction `{output}`"),
            });
        }
        let mut names = Vec::with_capacity(terms.len());
        let mut signs = Vec::with_capacity(terms.len());
        for t in terms {
            let t = t.trim();
            let (sign, rest) = if let Some(r) = t.strip_prefix('-') {
                (-1.0, r)
            } else if let Some(r) = t.strip_prefix('+') {
                (1.0, r)
            } else {
                (1.0, t)
            };
            let name = rest.trim();
            if name.is_empty() {
                return Err(Error::Invalid {
                    what: format!("summing junction `{output}`: term `{t}` has no signal name"),
                });
            }
            names.push(name);
            signs.push(sign);
        }
        let d = DMatrix::from_row_slice(1, signs.len(), &signs);
        let gains = vec![signs.iter().map(|&g| TransferFunction::gain(g)).collect()];
        Ok(Block::new(StateSpace::from_gain(d)?, &names, &[output])?.with_gains(gains))
    }

    /// The block's model (for a block made by [`Block::delayed`], the core of its delay model,
    /// whose last inputs and outputs are the delay channels).
    pub fn system(&self) -> &StateSpace {
        &self.sys
    }

    /// Names of the block's inputs, in the model's input order.
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }

    /// Names of the block's outputs, in the model's output order.
    pub fn outputs(&self) -> &[String] {
        &self.outputs
    }
}

/// A block diagram under construction: blocks added one by one, then [`connect`](Self::connect)ed.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::connect::{Block, BlockDiagram};
/// // dc motor, Fig. 4-72: back emf Kb ω fed back to the armature voltage
/// let (ra, la, ki, kb, jm, bm) = (1.2, 0.002, 0.05, 0.05, 5e-5, 1e-4);
/// let s = TransferFunction::s();
/// let mut diagram = BlockDiagram::new();
/// diagram
///     .add(Block::sum(&["ea", "-eb"], "v")?)
///     .add(Block::from_tf(&(1.0 / (la * &s + ra)), "v", "ia")?)
///     .add(Block::gain(ki, "ia", "tm")?)
///     .add(Block::sum(&["tm", "-tl"], "t")?)
///     .add(Block::from_tf(&(1.0 / (jm * &s + bm)), "t", "wm")?)
///     .add(Block::from_tf(&TransferFunction::integrator(), "wm", "theta")?)
///     .add(Block::gain(kb, "wm", "eb")?);
/// let motor = diagram.connect(&["ea", "tl"], &["theta"])?;
/// let want = TransferFunction::new(              // (4-209)
///     &[ki],
///     &[la * jm, ra * jm + bm * la, kb * ki + ra * bm, 0.0],
/// )?;
/// assert!(motor.transfer_function(0, 0)?.approx_eq(&want, 1e-9));
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BlockDiagram {
    blocks: Vec<Block>,
}

impl BlockDiagram {
    /// An empty diagram.
    pub fn new() -> BlockDiagram {
        BlockDiagram::default()
    }

    /// Adds a block; returns the diagram for chaining.
    pub fn add(&mut self, block: Block) -> &mut BlockDiagram {
        self.blocks.push(block);
        self
    }

    /// The blocks, in the order added (the order of the interconnection's states).
    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    /// A diagram of the given blocks.
    pub fn from_blocks(blocks: Vec<Block>) -> BlockDiagram {
        BlockDiagram { blocks }
    }

    /// The diagram as a signal-flow graph, for Mason's gain formula (the chapter applies it
    /// to the block diagram of Fig. 4-79 to get (4-306)): one node per signal, and for each
    /// block one branch per (input, output) pair, from the input's signal to the output's,
    /// with the block's transfer function as gain. Blocks made by [`Block::from_tf`],
    /// [`Block::gain`] and [`Block::sum`] keep their exact gains (zero gains included, so a
    /// tachometer with Kt = 0 still shows as a loop of gain 0); blocks made by [`Block::new`]
    /// contribute [`StateSpace::transfer_function`] of each pair, and pairs whose transfer
    /// function is zero get no branch. Nodes are created in block order.
    ///
    /// # Errors
    /// As [`StateSpace::transfer_function`] for [`Block::new`] blocks.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?;
    /// let mut d = BlockDiagram::new();
    /// d.add(Block::sum(&["r", "-y"], "e")?).add(Block::from_tf(&g, "e", "y")?);
    /// let m = d.to_signal_flow_graph()?.mason("r", "y")?;
    /// assert_eq!(m.loops().len(), 1);
    /// let want = TransferFunction::new(&[4500.0], &[1.0, 361.2, 4500.0])?;   // (4-S-5)
    /// assert!(m.gain().approx_eq(&want, 1e-12));
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn to_signal_flow_graph(&self) -> Result<SignalFlowGraph> {
        if let Some(k) = self.blocks.iter().position(|b| !b.delays.is_empty()) {
            return Err(Error::Invalid {
                what: format!(
                    "block {k} has delays: a signal-flow graph holds rational gains only (use \
                     connect_delayed for the exact interconnection)"
                ),
            });
        }
        let mut g = SignalFlowGraph::new();
        for b in &self.blocks {
            for name in b.inputs.iter().chain(&b.outputs) {
                g.add_node(name)?;
            }
            for (i, out) in b.outputs.iter().enumerate() {
                for (j, inp) in b.inputs.iter().enumerate() {
                    match &b.gains {
                        Some(gains) => {
                            g.add_branch(inp, out, gains[i][j].clone())?;
                        }
                        None => {
                            let t = b.sys.transfer_function(i, j)?;
                            if !t.num().is_zero() {
                                g.add_branch(inp, out, t)?;
                            }
                        }
                    }
                }
            }
        }
        Ok(g)
    }

    /// The interconnected model from `inputs` to `outputs`; see [`connect`].
    ///
    /// # Errors
    /// As [`connect`].
    pub fn connect(&self, inputs: &[&str], outputs: &[&str]) -> Result<StateSpace> {
        connect(&self.blocks, inputs, outputs)
    }

    /// The interconnected delay model from `inputs` to `outputs`; see [`connect_delayed`].
    ///
    /// # Errors
    /// As [`connect_delayed`].
    pub fn connect_delayed(&self, inputs: &[&str], outputs: &[&str]) -> Result<DelayedSystem> {
        connect_delayed(&self.blocks, inputs, outputs)
    }
}

#[derive(Clone, Copy)]
enum Driver {
    External(usize),
    Block(usize),
}

/// Interconnects `blocks` by their signal names and returns the [`StateSpace`] model from the
/// external `inputs` to the `outputs` (computed in state space, MIMO; see the
/// [module docs](self) for the method).
///
/// * Every signal is driven once: by one block output or by being an external input.
/// * Every block input must read a driven signal.
/// * An output may be any signal (a block output or an external input); names may repeat.
/// * The states are the blocks' states, block after block in the order given.
///
/// # Errors
/// * [`Error::DuplicateSignal`] if a signal is driven twice (two block outputs of that name,
///   or a block output that is also listed as an external input);
/// * [`Error::DuplicateInput`] if an external input is listed twice;
/// * [`Error::UnknownSignal`] if a block input or a requested output names a signal nobody
///   drives, or an external input is read by no block and is no requested output (a typo);
/// * [`Error::AlgebraicLoop`] if `I − D_d M` is singular: a loop of direct feedthroughs
///   without a unique solution; the message lists the signals on algebraic loops;
/// * [`Error::Invalid`] for an empty name;
/// * [`Error::TimeDomainMismatch`] naming two blocks of different time domains (continuous
///   and discrete, or two sample times; static gains such as [`Block::sum`] join either).
///
/// Size mismatches between a block's model and its names are caught by [`Block::new`]
/// ([`Error::LengthMismatch`]).
///
/// ```
/// use dynsys::prelude::*;
/// // a loop with a reference r and a load disturbance d: two inputs, two outputs
/// let plant = TransferFunction::new(&[1.0], &[1.0, 2.0, 0.0])?;   // 1 / (s (s + 2))
/// let cl = connect(
///     &[
///         Block::sum(&["r", "-y"], "e")?,
///         Block::gain(8.0, "e", "u")?,
///         Block::sum(&["u", "-d"], "f")?,
///         Block::from_tf(&plant, "f", "y")?,
///     ],
///     &["r", "d"],
///     &["y", "e"],
/// )?;
/// assert_eq!((cl.n_inputs(), cl.n_outputs(), cl.n_states()), (2, 2, 2));
/// // y/r = 8 / (s² + 2 s + 8), y/d = −1 / (s² + 2 s + 8)
/// let den = [1.0, 2.0, 8.0];
/// assert!(cl.transfer_function(0, 0)?.approx_eq(&TransferFunction::new(&[8.0], &den)?, 1e-12));
/// assert!(cl.transfer_function(0, 1)?.approx_eq(&TransferFunction::new(&[-1.0], &den)?, 1e-12));
/// assert!(cl.dc_gain()?[(1, 0)].abs() < 1e-12);                  // no steady-state error
/// # Ok::<(), dynsys::Error>(())
/// ```
pub fn connect(blocks: &[Block], inputs: &[&str], outputs: &[&str]) -> Result<StateSpace> {
    if let Some(k) = blocks.iter().position(|b| !b.delays.is_empty()) {
        return Err(Error::Invalid {
            what: format!(
                "block {k} has delays: interconnect with connect_delayed, which returns a \
                 DelayedSystem"
            ),
        });
    }
    connect_core(blocks, inputs, outputs)
}

/// [`connect`] for diagrams with delayed blocks ([`Block::delayed`]): the interconnection as a
/// [`DelayedSystem`] whose delays are the blocks' delays, block after block. Without delayed
/// blocks it is [`connect`]'s model with no delays.
///
/// # Errors
/// As [`connect`] (an algebraic loop is one of direct feedthroughs that no delay breaks).
pub fn connect_delayed(
    blocks: &[Block],
    inputs: &[&str],
    outputs: &[&str],
) -> Result<DelayedSystem> {
    let core = connect_core(blocks, inputs, outputs)?;
    let delays: Vec<f64> = blocks.iter().flat_map(|b| b.delays.clone()).collect();
    DelayedSystem::from_parts(core, inputs.len(), outputs.len(), delays)
}

/// The interconnection of `blocks`, the delay channels of delayed blocks passed through as
/// extra inputs (after `inputs`) and outputs (after `outputs`), block after block.
fn connect_core(blocks: &[Block], inputs: &[&str], outputs: &[&str]) -> Result<StateSpace> {
    let mut driver: HashMap<String, Driver> = HashMap::new();
    for (j, name) in inputs.iter().enumerate() {
        let name = check_name("external input", name)?;
        if driver.insert(name.clone(), Driver::External(j)).is_some() {
            return Err(Error::DuplicateInput { name });
        }
    }
    // stacked outputs: each block's named outputs, then its delay channels
    let mut signal_names = Vec::new();
    for (k, b) in blocks.iter().enumerate() {
        for name in &b.outputs {
            if driver.contains_key(name) {
                return Err(Error::DuplicateSignal { name: name.clone() });
            }
            driver.insert(name.clone(), Driver::Block(signal_names.len()));
            signal_names.push(name.clone());
        }
        for i in 0..b.delays.len() {
            signal_names.push(format!("(delay channel {i} of block {k})"));
        }
    }
    let q: usize = blocks.iter().map(|b| b.delays.len()).sum();
    let mb: usize = blocks.iter().map(|b| b.sys.n_inputs()).sum();
    let pb = signal_names.len();
    let me = inputs.len();
    let po = outputs.len();
    let systems: Vec<&StateSpace> = blocks.iter().map(|b| &b.sys).collect();
    common_domain(&systems, |k| {
        format!("connect: block {k} (outputs {:?})", blocks[k].outputs)
    })?;
    let stacked = append(&systems)?;
    let mut w = Wiring::zeros(mb, pb, me + q, po + q);
    let mut used = vec![false; me];
    let (mut uo, mut yo, mut c) = (0, 0, 0);
    for b in blocks {
        for (j, name) in b.inputs.iter().enumerate() {
            match driver.get(name) {
                None => return Err(Error::UnknownSignal { name: name.clone() }),
                Some(Driver::Block(k)) => w.m[(uo + j, *k)] = 1.0,
                Some(Driver::External(k)) => {
                    w.n[(uo + j, *k)] = 1.0;
                    used[*k] = true;
                }
            }
        }
        let (mn, pn) = (b.inputs.len(), b.outputs.len());
        for i in 0..b.delays.len() {
            w.n[(uo + mn + i, me + c)] = 1.0;
            w.sy[(po + c, yo + pn + i)] = 1.0;
            c += 1;
        }
        uo += b.sys.n_inputs();
        yo += b.sys.n_outputs();
    }
    for (i, name) in outputs.iter().enumerate() {
        let name = check_name("requested output", name)?;
        match driver.get(&name) {
            None => return Err(Error::UnknownSignal { name }),
            Some(Driver::Block(k)) => w.sy[(i, *k)] = 1.0,
            Some(Driver::External(k)) => {
                w.sw[(i, *k)] = 1.0;
                used[*k] = true;
            }
        }
    }
    if let Some(j) = used.iter().position(|u| !u) {
        return Err(Error::UnknownSignal {
            name: format!(
                "{} (an external input that no block reads)",
                inputs[j].trim()
            ),
        });
    }
    close(&stacked, &w, |dm| {
        format!(
            "I − D M is singular in connect; signals on algebraic loops: {}",
            algebraic_loop_signals(dm, &signal_names).join(", ")
        )
    })
}

/// Names of the signals that lie on a cycle of direct feedthroughs (`DM` as an adjacency
/// matrix: `y_l` depends directly on `y_k` if `(DM)_{lk} ≠ 0`).
#[allow(clippy::needless_range_loop)] // Floyd–Warshall reads best with indices
fn algebraic_loop_signals(dm: &DMatrix<f64>, names: &[String]) -> Vec<String> {
    let p = names.len();
    let mut reach = vec![vec![false; p]; p];
    for (k, row) in reach.iter_mut().enumerate() {
        for (l, r) in row.iter_mut().enumerate() {
            *r = dm[(l, k)] != 0.0;
        }
    }
    for via in 0..p {
        for from in 0..p {
            if reach[from][via] {
                for to in 0..p {
                    if reach[via][to] {
                        reach[from][to] = true;
                    }
                }
            }
        }
    }
    (0..p)
        .filter(|&k| reach[k][k])
        .map(|k| names[k].clone())
        .collect()
}
