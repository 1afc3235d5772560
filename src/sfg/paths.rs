//! Forward paths and loops of a graph (the `P_k` and `L_i` of Mason's formula), both found by
//! one depth-first search of simple paths.

use crate::error::{Error, Result};
use crate::tf::TransferFunction;

use super::graph::SignalFlowGraph;
use super::limits::{MAX_FORWARD_PATHS, MAX_LOOPS, MAX_SEARCH_STEPS, too_complex};

/// A forward path (source to sink, no node twice) or a loop (a closed path, no node twice),
/// with its node names and gain (the product of its branch gains).
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pub(super) nodes: Vec<usize>,
    pub(super) names: Vec<String>,
    pub(super) branches: Vec<usize>,
    pub(super) gain: TransferFunction,
    pub(super) closed: bool,
}

impl Path {
    /// Node names in order. A loop lists each node once, starting at its node of smallest
    /// index (its last branch returns to the first node).
    pub fn nodes(&self) -> &[String] {
        &self.names
    }
    /// Node indices, as [`nodes`](Self::nodes).
    pub fn node_indices(&self) -> &[usize] {
        &self.nodes
    }
    /// Indices of the branches traversed, in order (into [`SignalFlowGraph::branches`]).
    pub fn branches(&self) -> &[usize] {
        &self.branches
    }
    /// Product of the branch gains (the path gain `P_k` or the loop gain `L_i`).
    pub fn gain(&self) -> &TransferFunction {
        &self.gain
    }
    /// True for a loop.
    pub fn is_loop(&self) -> bool {
        self.closed
    }
    /// True if the two share a node.
    pub fn touches(&self, other: &Path) -> bool {
        self.nodes.iter().any(|n| other.nodes.contains(n))
    }
}

/// What reaching a node means to [`SignalFlowGraph::simple_paths`].
enum Reached {
    /// Not on any path searched for.
    Skip,
    /// Go on through it (unless it is already on the path).
    Descend,
    /// A path (or loop) ends here.
    Found,
}

impl SignalFlowGraph {
    fn make_path(&self, nodes: Vec<usize>, branches: Vec<usize>, closed: bool) -> Path {
        let mut gain = TransferFunction::gain(1.0);
        for &e in &branches {
            // the operator: branches of different time domains leave a gain that remembers
            // it, and Mason's formula then returns that error
            gain = &gain * &self.branches[e].gain;
        }
        Path {
            names: nodes.iter().map(|&i| self.names[i].clone()).collect(),
            nodes,
            branches,
            gain,
            closed,
        }
    }

    /// The one depth-first search behind [`loops`](Self::loops) and
    /// [`forward_paths`](Self::forward_paths): every simple path (no node twice) from `start`,
    /// branches tried in the order they were added, reaching node `w` meaning what `reached(w)`
    /// says. `found(nodes, branches, w)` gets each path ending at a `Found` node `w`: the nodes
    /// before `w` and the branches including the last. `steps` counts the branches tried,
    /// across calls.
    ///
    /// # Errors
    /// [`Error::TooComplex`] beyond [`MAX_SEARCH_STEPS`] steps (`what` names the search); any
    /// error of `found`.
    fn simple_paths(
        &self,
        out: &[Vec<usize>],
        start: usize,
        steps: &mut usize,
        what: &str,
        reached: impl Fn(usize) -> Reached,
        mut found: impl FnMut(&[usize], &[usize], usize) -> Result<()>,
    ) -> Result<()> {
        let mut on = vec![false; self.names.len()];
        let mut nodes = vec![start];
        let mut edges: Vec<usize> = Vec::new();
        // explicit DFS stack: (node, next outgoing position)
        let mut stack = vec![(start, 0usize)];
        on[start] = true;
        while let Some(&mut (v, ref mut pos)) = stack.last_mut() {
            if *pos < out[v].len() {
                let e = out[v][*pos];
                *pos += 1;
                *steps += 1;
                if *steps > MAX_SEARCH_STEPS {
                    return Err(too_complex(what, MAX_SEARCH_STEPS));
                }
                let w = self.branches[e].to;
                match reached(w) {
                    Reached::Found => {
                        edges.push(e);
                        found(&nodes, &edges, w)?;
                        edges.pop();
                    }
                    Reached::Descend if !on[w] => {
                        on[w] = true;
                        nodes.push(w);
                        edges.push(e);
                        stack.push((w, 0));
                    }
                    Reached::Descend | Reached::Skip => {}
                }
            } else {
                stack.pop();
                on[v] = false;
                if !stack.is_empty() {
                    nodes.pop();
                    edges.pop();
                }
            }
        }
        Ok(())
    }

    /// Every loop of the graph, each once: a loop is found from its node of smallest index,
    /// through nodes of larger index only. Ordered by that smallest node, then by the search
    /// order of the branches (the order they were added).
    ///
    /// # Errors
    /// [`Error::TooComplex`] beyond [`MAX_LOOPS`] loops or [`MAX_SEARCH_STEPS`] search steps.
    pub fn loops(&self) -> Result<Vec<Path>> {
        let out = self.outgoing();
        let incoming = self.incoming();
        let mut loops = Vec::new();
        let mut steps = 0usize;
        let mut ok = vec![false; self.names.len()];
        let mut touched = Vec::new();
        for start in 0..self.names.len() {
            for &v in &touched {
                ok[v] = false;
            }
            touched.clear();
            steps += SignalFlowGraph::mark_reaching(&incoming, start, start, &mut ok, &mut touched);
            if steps > MAX_SEARCH_STEPS {
                return Err(too_complex(
                    "search steps of the loop enumeration",
                    MAX_SEARCH_STEPS,
                ));
            }
            let ok = &ok;
            let reached = |w: usize| {
                if w == start {
                    Reached::Found
                } else if w > start && ok[w] {
                    Reached::Descend
                } else {
                    Reached::Skip
                }
            };
            let what = "search steps of the loop enumeration";
            self.simple_paths(&out, start, &mut steps, what, reached, |nodes, edges, _| {
                loops.push(self.make_path(nodes.to_vec(), edges.to_vec(), true));
                if loops.len() > MAX_LOOPS {
                    return Err(too_complex("loops of the signal-flow graph", MAX_LOOPS));
                }
                Ok(())
            })?;
        }
        Ok(loops)
    }

    /// Every forward path from `source` to `sink` (no node twice), in depth-first order of the
    /// branches.
    ///
    /// # Errors
    /// [`Error::UnknownSignal`] for an unknown node; [`Error::Invalid`] if `source == sink`;
    /// [`Error::TooComplex`] beyond [`MAX_FORWARD_PATHS`] paths or [`MAX_SEARCH_STEPS`] steps.
    pub fn forward_paths(&self, source: &str, sink: &str) -> Result<Vec<Path>> {
        let src = self.node_index(source)?;
        let dst = self.node_index(sink)?;
        if src == dst {
            return Err(Error::Invalid {
                what: format!("forward paths: source and sink are the same node `{source}`"),
            });
        }
        let mut ok = vec![false; self.names.len()];
        SignalFlowGraph::mark_reaching(&self.incoming(), dst, 0, &mut ok, &mut Vec::new());
        let mut paths = Vec::new();
        if !ok[src] {
            return Ok(paths);
        }
        let reached = |w: usize| {
            if !ok[w] {
                Reached::Skip
            } else if w == dst {
                Reached::Found
            } else {
                Reached::Descend
            }
        };
        let (out, mut steps) = (self.outgoing(), 0usize);
        let what = "search steps of the forward-path enumeration";
        self.simple_paths(&out, src, &mut steps, what, reached, |nodes, edges, w| {
            let mut ns = nodes.to_vec();
            ns.push(w);
            paths.push(self.make_path(ns, edges.to_vec(), false));
            if paths.len() > MAX_FORWARD_PATHS {
                return Err(too_complex("forward paths", MAX_FORWARD_PATHS));
            }
            Ok(())
        })?;
        Ok(paths)
    }
}
