//! The graph itself: named nodes, directed branches with transfer-function gains, lookups.

use std::collections::HashMap;

use crate::error::{Error, Result};
use crate::tf::TransferFunction;

/// A directed branch `from → to` with a transfer-function gain.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub(super) from: usize,
    pub(super) to: usize,
    pub(super) gain: TransferFunction,
}

impl Branch {
    /// Index of the start node.
    pub fn from(&self) -> usize {
        self.from
    }
    /// Index of the end node.
    pub fn to(&self) -> usize {
        self.to
    }
    /// The branch gain.
    pub fn gain(&self) -> &TransferFunction {
        &self.gain
    }
}

/// A signal-flow graph: named nodes, directed branches with transfer-function gains.
///
/// Nodes are created by [`add_branch`](Self::add_branch) (or [`add_node`](Self::add_node)) in
/// order of first mention; that order is the node index, and the order of the states in
/// [`to_state_space`](Self::to_state_space). Parallel branches and self-loops are allowed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SignalFlowGraph {
    pub(super) names: Vec<String>,
    pub(super) index: HashMap<String, usize>,
    pub(super) branches: Vec<Branch>,
}

impl SignalFlowGraph {
    /// An empty graph.
    pub fn new() -> SignalFlowGraph {
        SignalFlowGraph::default()
    }

    /// The index of node `name`, creating it if it does not exist.
    ///
    /// # Errors
    /// [`Error::Invalid`] for an empty name.
    pub fn add_node(&mut self, name: &str) -> Result<usize> {
        let n = name.trim();
        if n.is_empty() {
            return Err(Error::Invalid {
                what: format!("signal-flow graph: empty node name `{name}`"),
            });
        }
        if let Some(&i) = self.index.get(n) {
            return Ok(i);
        }
        self.names.push(n.to_string());
        self.index.insert(n.to_string(), self.names.len() - 1);
        Ok(self.names.len() - 1)
    }

    /// Adds a branch `from → to` with the given gain (a number or a [`TransferFunction`]),
    /// creating the nodes as needed; returns the branch index.
    ///
    /// # Errors
    /// [`Error::Invalid`] for an empty node name or a gain with non-finite coefficients or a
    /// zero denominator.
    pub fn add_branch(
        &mut self,
        from: &str,
        to: &str,
        gain: impl Into<TransferFunction>,
    ) -> Result<usize> {
        let gain = gain.into();
        if !gain.is_finite() {
            return Err(Error::Invalid {
                what: format!(
                    "signal-flow graph: branch `{from}` → `{to}` has a non-finite gain {gain:?}"
                ),
            });
        }
        let from = self.add_node(from)?;
        let to = self.add_node(to)?;
        self.branches.push(Branch { from, to, gain });
        Ok(self.branches.len() - 1)
    }

    /// Node names, by index.
    pub fn nodes(&self) -> &[String] {
        &self.names
    }

    /// The branches, by index.
    pub fn branches(&self) -> &[Branch] {
        &self.branches
    }

    /// Index of a node.
    ///
    /// # Errors
    /// [`Error::UnknownSignal`] if there is no such node.
    pub fn node_index(&self, name: &str) -> Result<usize> {
        self.index
            .get(name.trim())
            .copied()
            .ok_or_else(|| Error::UnknownSignal {
                name: name.to_string(),
            })
    }

    pub(super) fn outgoing(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.names.len()];
        for (e, b) in self.branches.iter().enumerate() {
            out[b.from].push(e);
        }
        out
    }

    /// The incoming neighbours of every node (one list per node).
    pub(super) fn incoming(&self) -> Vec<Vec<usize>> {
        let mut incoming = vec![Vec::new(); self.names.len()];
        for b in &self.branches {
            incoming[b.to].push(b.from);
        }
        incoming
    }

    /// Marks in `ok` the nodes (with index >= `lowest`) from which `target` can be reached
    /// through nodes with index >= `lowest`, given the [`incoming`](Self::incoming) lists;
    /// `ok` must be all false on entry, and `touched` receives the nodes marked (so that the
    /// caller can clear them in time proportional to them). Returns the nodes visited.
    pub(super) fn mark_reaching(
        incoming: &[Vec<usize>],
        target: usize,
        lowest: usize,
        ok: &mut [bool],
        touched: &mut Vec<usize>,
    ) -> usize {
        ok[target] = true;
        touched.push(target);
        let mut stack = vec![target];
        let mut visited = 0;
        while let Some(v) = stack.pop() {
            for &u in &incoming[v] {
                visited += 1;
                if u >= lowest && !ok[u] {
                    ok[u] = true;
                    touched.push(u);
                    stack.push(u);
                }
            }
        }
        visited
    }
}
