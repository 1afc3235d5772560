//! The block-triangular structure of a square matrix: its diagonal blocks under a symmetric
//! permutation, from the strongly connected components of the graph of its non-zero entries
//! (Tarjan's algorithm, without recursion).
//!
//! The eigenvalues of a matrix are those of its diagonal blocks, exactly: a series connection
//! (`A = [[A1, 0], [B2 C1, A2]]`), a model whose angle integrates its speed, a triangular
//! matrix — each block is solved on its own, at its own scale, and a 1×1 block is an eigenvalue
//! without rounding.

use nalgebra::DMatrix;

/// The index sets of the diagonal blocks of `m` (each sorted; together a partition of
/// `0..n`): the strongly connected components of the graph with an edge `j → i` for every
/// off-diagonal `m[(i, j)] ≠ 0`.
pub(crate) fn diagonal_blocks(m: &DMatrix<f64>) -> Vec<Vec<usize>> {
    let n = m.nrows();
    const NONE: usize = usize::MAX;
    let succ = |v: usize, k: usize| -> Option<usize> {
        // the k-th candidate successor of v (an edge v → i exists when m[(i, v)] ≠ 0)
        (k < n).then_some(k).filter(|&i| i != v && m[(i, v)] != 0.0)
    };
    let mut index = vec![NONE; n];
    let mut low = vec![0usize; n];
    let mut on_stack = vec![false; n];
    let mut stack: Vec<usize> = Vec::with_capacity(n);
    let mut blocks: Vec<Vec<usize>> = Vec::new();
    // explicit call stack of (vertex, next candidate successor)
    let mut calls: Vec<(usize, usize)> = Vec::with_capacity(n);
    let mut next_index = 0;
    for root in 0..n {
        if index[root] != NONE {
            continue;
        }
        calls.push((root, 0));
        index[root] = next_index;
        low[root] = next_index;
        next_index += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut k)) = calls.last_mut() {
            if *k < n {
                let cand = *k;
                *k += 1;
                let Some(w) = succ(v, cand) else { continue };
                if index[w] == NONE {
                    index[w] = next_index;
                    low[w] = next_index;
                    next_index += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    calls.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            calls.pop();
            if let Some(&(parent, _)) = calls.last() {
                low[parent] = low[parent].min(low[v]);
            }
            if low[v] == index[v] {
                let mut block = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    block.push(w);
                    if w == v {
                        break;
                    }
                }
                block.sort_unstable();
                blocks.push(block);
            }
        }
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn series_connection_splits_into_its_parts() {
        // [[A1, 0], [B2 C1, A2]] with A1 2×2 (a cycle) and A2 1×1
        let m = dmatrix![-1.0, 2.0, 0.0; -3.0, -4.0, 0.0; 0.0, 1.0, -5.0];
        let mut b = diagonal_blocks(&m);
        b.sort();
        assert_eq!(b, vec![vec![0, 1], vec![2]]);
        // triangular: every entry its own block
        let t = dmatrix![1.0, 2.0, 3.0; 0.0, 4.0, 5.0; 0.0, 0.0, 6.0];
        assert_eq!(diagonal_blocks(&t).len(), 3);
        // a companion matrix with a non-zero constant coefficient is one block
        let c = dmatrix![-6.0, -11.0, -6.0; 1.0, 0.0, 0.0; 0.0, 1.0, 0.0];
        assert_eq!(diagonal_blocks(&c), vec![vec![0, 1, 2]]);
    }

    #[test]
    fn a_long_chain_is_one_block() {
        // a cycle through every state: one block (found with an explicit stack)
        let n = 1_000;
        let mut m = DMatrix::zeros(n, n);
        for i in 0..n {
            m[((i + 1) % n, i)] = 1.0;
        }
        assert_eq!(diagonal_blocks(&m).len(), 1);
    }
}
