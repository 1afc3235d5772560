//! Mason's gain formula: the sets of mutually non-touching loops, the determinant `Δ`, the
//! path cofactors `Δ_k` and the gain `Σ P_k Δ_k / Δ`, in exact transfer-function arithmetic
//! over one common denominator (see the [module docs](super)).

use crate::error::{Error, Result};
use crate::poly::Poly;
use crate::tf::TransferFunction;

use super::graph::SignalFlowGraph;
#[cfg(doc)]
use super::limits::{MAX_FORWARD_PATHS, MAX_LOOPS};
use super::limits::{
    MAX_GAIN_WORK, MAX_LOOP_SET_ENTRIES, MAX_LOOP_SETS, MAX_SEARCH_STEPS, too_complex,
};
use super::paths::Path;

/// Everything Mason's gain formula used to find the gain from `source` to `sink`.
#[derive(Debug, Clone, PartialEq)]
pub struct MasonGain {
    pub(super) source: String,
    pub(super) sink: String,
    pub(super) paths: Vec<Path>,
    pub(super) loops: Vec<Path>,
    pub(super) loop_sets: Vec<Vec<usize>>,
    pub(super) untouched: Vec<Vec<usize>>,
    pub(super) delta: TransferFunction,
    pub(super) cofactors: Vec<TransferFunction>,
    pub(super) gain: TransferFunction,
}

impl MasonGain {
    /// Name of the input node.
    pub fn source(&self) -> &str {
        &self.source
    }
    /// Name of the output node.
    pub fn sink(&self) -> &str {
        &self.sink
    }
    /// The forward paths `P_k`.
    pub fn forward_paths(&self) -> &[Path] {
        &self.paths
    }
    /// Every loop `L_i` of the graph.
    pub fn loops(&self) -> &[Path] {
        &self.loops
    }
    /// Every set of two or more mutually non-touching loops (indices into
    /// [`loops`](Self::loops)), by size, then in lexicographic order.
    pub fn non_touching_loop_sets(&self) -> &[Vec<usize>] {
        &self.loop_sets
    }
    /// For each forward path, the loops that do not touch it (indices into
    /// [`loops`](Self::loops)); its cofactor is `Δ` of these.
    pub fn untouched_loops(&self) -> &[Vec<usize>] {
        &self.untouched
    }
    /// The graph determinant `Δ = 1 − Σ L_i + Σ L_i L_j − …`, over the product of the
    /// denominators of the branches in loops.
    pub fn delta(&self) -> &TransferFunction {
        &self.delta
    }
    /// The path cofactors `Δ_k`, one per forward path.
    pub fn cofactors(&self) -> &[TransferFunction] {
        &self.cofactors
    }
    /// The gain `Σ P_k Δ_k / Δ`.
    pub fn gain(&self) -> &TransferFunction {
        &self.gain
    }
    /// The gain, consuming the report.
    pub fn into_gain(self) -> TransferFunction {
        self.gain
    }
}

/// A growable bit set over node indices.
#[derive(Clone, PartialEq)]
struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Bits {
        Bits(vec![0; n.div_ceil(64).max(1)])
    }
    fn set(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }
    fn disjoint(&self, o: &Bits) -> bool {
        self.0.iter().zip(&o.0).all(|(a, b)| a & b == 0)
    }
    fn union(&self, o: &Bits) -> Bits {
        Bits(self.0.iter().zip(&o.0).map(|(a, b)| a | b).collect())
    }
}

impl SignalFlowGraph {
    /// Every set of two or more mutually non-touching loops, as indices into
    /// [`loops`](Self::loops); by size, then lexicographic.
    ///
    /// # Errors
    /// As [`loops`](Self::loops); [`Error::TooComplex`] beyond [`MAX_LOOP_SETS`] sets.
    pub fn non_touching_loop_sets(&self) -> Result<Vec<Vec<usize>>> {
        let loops = self.loops()?;
        let masks = self.masks(&loops);
        let sets = independent_sets(&masks)?;
        Ok(sorted_multi(sets))
    }

    fn masks(&self, paths: &[Path]) -> Vec<Bits> {
        paths
            .iter()
            .map(|p| {
                let mut b = Bits::new(self.names.len());
                for &i in &p.nodes {
                    b.set(i);
                }
                b
            })
            .collect()
    }

    /// Mason's gain formula from the input node `source` to node `sink`, with every
    /// ingredient for inspection.
    ///
    /// # Errors
    /// [`Error::UnknownSignal`] for an unknown node; [`Error::Invalid`] if `source == sink` or
    /// `source` has incoming branches (the formula holds between an *input* node and another
    /// node: add a new input node with a unit branch into it); [`Error::TooComplex`] as
    /// [`loops`](Self::loops), [`forward_paths`](Self::forward_paths) and
    /// [`non_touching_loop_sets`](Self::non_touching_loop_sets), and beyond [`MAX_GAIN_WORK`]
    /// multiply-adds of the gain's arithmetic; [`Error::NonFinite`] when a product of gains
    /// overflows f64; [`Error::ZeroDenominator`] if `Δ` is identically zero (the graph's
    /// equations have no unique solution).
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// use dynsys::sfg::SignalFlowGraph;
    /// // r → e → y with loop y → e of gain −1 around G = 1/(s+1): y/r = 1/(s+2)
    /// let mut g = SignalFlowGraph::new();
    /// g.add_branch("r", "e", 1.0)?;
    /// g.add_branch("e", "y", TransferFunction::new(&[1.0], &[1.0, 1.0])?)?;
    /// g.add_branch("y", "e", -1.0)?;
    /// let m = g.mason("r", "y")?;
    /// assert_eq!(m.loops()[0].nodes(), ["e", "y"]);
    /// assert!(m.gain().approx_eq(&TransferFunction::new(&[1.0], &[1.0, 2.0])?, 1e-12));
    /// println!("{m}");
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn mason(&self, source: &str, sink: &str) -> Result<MasonGain> {
        let src = self.node_index(source)?;
        let dst = self.node_index(sink)?;
        if let Some(b) = self.branches.iter().find(|b| b.to == src) {
            return Err(Error::Invalid {
                what: format!(
                    "Mason's gain formula needs an input node: `{}` has an incoming branch from \
                     `{}`; add a new input node with a unit branch into it",
                    self.names[src], self.names[b.from]
                ),
            });
        }
        let paths = self.forward_paths(source, sink)?;
        let loops = self.loops()?;
        let masks = self.masks(&loops);
        let sets = independent_sets(&masks)?;
        let path_masks = self.masks(&paths);
        if paths.len().saturating_mul(sets.len() + 1) > MAX_SEARCH_STEPS {
            return Err(too_complex(
                "(forward path, loop set) pairs of the cofactors",
                MAX_SEARCH_STEPS,
            ));
        }

        let set_branches = |set: &[usize]| -> Vec<usize> {
            set.iter()
                .flat_map(|&i| loops[i].branches.iter().copied())
                .collect()
        };
        let loop_branches = sorted_unique(loops.iter().flat_map(|l| l.branches.clone()));
        let sign = |set: &[usize]| if set.len() % 2 == 1 { -1.0 } else { 1.0 };

        // Δ: 1 (the empty set) and the signed products of every non-touching set
        let mut delta_terms = vec![(1.0, Vec::new())];
        delta_terms.extend(sets.iter().map(|(s, _)| (sign(s), set_branches(s))));
        let mut work = 0.0;
        let delta = self.sum_terms(&delta_terms, &loop_branches, &mut work)?;

        let mut untouched = Vec::with_capacity(paths.len());
        let mut cofactors = Vec::with_capacity(paths.len());
        let mut num_terms: Vec<(f64, Vec<usize>)> = Vec::new();
        for (k, p) in paths.iter().enumerate() {
            let free: Vec<usize> = (0..loops.len())
                .filter(|&i| masks[i].disjoint(&path_masks[k]))
                .collect();
            let mut terms = vec![(1.0, Vec::new())];
            for (s, m) in &sets {
                if m.disjoint(&path_masks[k]) {
                    terms.push((sign(s), set_branches(s)));
                }
            }
            if num_terms.len() + terms.len() > MAX_LOOP_SETS {
                return Err(too_complex("terms of Σ P_k Δ_k", MAX_LOOP_SETS));
            }
            let rel = sorted_unique(free.iter().flat_map(|&i| loops[i].branches.clone()));
            cofactors.push(self.sum_terms(&terms, &rel, &mut work)?);
            for (sg, t) in terms {
                let mut t = t;
                t.extend(p.branches.iter().copied());
                num_terms.push((sg, t));
            }
            untouched.push(free);
        }
        let all = sorted_unique(
            loop_branches
                .iter()
                .copied()
                .chain(paths.iter().flat_map(|p| p.branches.clone())),
        );
        let num = self.sum_terms(&num_terms, &all, &mut work)?;
        let den = self.sum_terms(&delta_terms, &all, &mut work)?;
        // both are over the same Π d_e of `all`: the gain is the ratio of their numerators
        if den.num().is_zero() {
            return Err(Error::ZeroDenominator);
        }
        let gain = TransferFunction::from_polys(num.num().clone(), den.num().clone())?;
        let loop_sets = sorted_multi(sets);
        Ok(MasonGain {
            source: self.names[src].clone(),
            sink: self.names[dst].clone(),
            paths,
            loops,
            loop_sets,
            untouched,
            delta,
            cofactors,
            gain,
        })
    }

    /// The gain from input node `source` to node `sink` by Mason's formula
    /// ([`mason`](Self::mason) without the report).
    ///
    /// # Errors
    /// As [`mason`](Self::mason).
    pub fn gain(&self, source: &str, sink: &str) -> Result<TransferFunction> {
        Ok(self.mason(source, sink)?.into_gain())
    }

    /// `Σ sign_t Π_{e∈t} g_e` written over `Π_{e∈rel} d_e`: numerator
    /// `Σ sign_t Π_{e∈t} n_e Π_{e∈rel∖t} d_e`, with rounding noise zeroed.
    ///
    /// Its polynomial arithmetic is estimated first — `terms · Σ_e (deg_e + 1) · (D + 1)`
    /// multiply-adds, `deg_e` the larger degree of a branch's numerator and denominator, `D`
    /// their sum — and added to `work`, refused beyond [`MAX_GAIN_WORK`].
    ///
    /// # Errors
    /// [`Error::TooComplex`] beyond the work limit; [`Error::NonFinite`] when a term's
    /// coefficients overflow f64 (they were zeroed as rounding noise before issue 11).
    fn sum_terms(
        &self,
        terms: &[(f64, Vec<usize>)],
        rel: &[usize],
        work: &mut f64,
    ) -> Result<TransferFunction> {
        let degree = |e: usize| {
            let g = &self.branches[e].gain;
            g.num().degree().max(g.den().degree())
        };
        let total: usize = rel.iter().map(|&e| degree(e)).sum();
        let per_term: f64 =
            rel.iter().map(|&e| (degree(e) + 1) as f64).sum::<f64>() * (total + 1) as f64;
        *work += terms.len() as f64 * per_term;
        if *work > MAX_GAIN_WORK as f64 {
            return Err(too_complex(
                "coefficient multiply-adds of the gain's polynomial arithmetic",
                MAX_GAIN_WORK,
            ));
        }
        let abs = |p: &Poly| Poly::from_vec_unchecked(p.coeffs().iter().map(|c| c.abs()).collect());
        let mut den = Poly::constant(1.0);
        for &e in rel {
            den = &den * self.branches[e].gain.den();
        }
        // each relevant branch's numerator and denominator, with their absolute values
        let factors = |part: fn(&TransferFunction) -> &Poly| -> Vec<(&Poly, Poly)> {
            rel.iter()
                .map(|&e| {
                    let p = part(&self.branches[e].gain);
                    (p, abs(p))
                })
                .collect()
        };
        let (nums, dens) = (
            factors(TransferFunction::num),
            factors(TransferFunction::den),
        );
        let mut in_term = vec![false; self.branches.len()];
        let mut acc: Vec<f64> = Vec::new(); // low power first
        let mut mag: Vec<f64> = Vec::new();
        for (sg, t) in terms {
            for &e in t {
                in_term[e] = true;
            }
            let mut p = Poly::constant(*sg);
            let mut q = Poly::constant(1.0);
            for (k, &e) in rel.iter().enumerate() {
                let (f, fa) = if in_term[e] { &nums[k] } else { &dens[k] };
                if f.degree() > 0 || f.coeff(0) != 1.0 {
                    p = &p * *f;
                    q = &q * fa;
                }
            }
            for &e in t {
                in_term[e] = false;
            }
            if !(p.is_finite() && q.is_finite()) {
                let (index, value) = p
                    .coeffs()
                    .iter()
                    .chain(q.coeffs())
                    .enumerate()
                    .find(|(_, v)| !v.is_finite())
                    .map_or((0, f64::INFINITY), |(i, v)| (i, *v));
                return Err(Error::NonFinite {
                    what: "a term of Mason's gain formula (a product of loop and path gains \
                           overflows f64; rescale the gains)"
                        .into(),
                    index,
                    value,
                });
            }
            let deg = p.degree().max(q.degree());
            if acc.len() <= deg {
                acc.resize(deg + 1, 0.0);
                mag.resize(deg + 1, 0.0);
            }
            for k in 0..=deg {
                acc[k] += p.coeff(k);
                mag[k] += q.coeff(k);
            }
        }
        crate::error::check_finite(
            "the sum of the terms of Mason's gain formula (it overflows f64)",
            &acc,
        )?;
        let tol = (rel.len() + terms.len() + 1) as f64 * f64::EPSILON;
        for (a, m) in acc.iter_mut().zip(&mag) {
            if a.abs() <= tol * m {
                *a = 0.0;
            }
        }
        acc.reverse();
        TransferFunction::from_polys(Poly::new(&acc)?, den)
    }
}

fn sorted_unique(it: impl Iterator<Item = usize>) -> Vec<usize> {
    let mut v: Vec<usize> = it.collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// Every non-empty set of mutually disjoint masks, as (sorted indices, union mask), in
/// depth-first order, with an explicit stack (10 000 disjoint self-loops overflowed the call
/// stack of the recursive search).
///
/// # Errors
/// [`Error::TooComplex`] beyond [`MAX_LOOP_SETS`] sets, [`MAX_LOOP_SET_ENTRIES`] stored
/// entries or [`MAX_SEARCH_STEPS`] disjointness tests.
fn independent_sets(masks: &[Bits]) -> Result<Vec<(Vec<usize>, Bits)>> {
    let mut out = Vec::new();
    let Some(first) = masks.first() else {
        return Ok(out);
    };
    let words = first.0.len();
    let (mut entries, mut steps) = (0usize, 0usize);
    // the chosen loops, the union of their nodes after each choice, and where each level's
    // search for its next loop goes on
    let mut cur: Vec<usize> = Vec::new();
    let mut unions: Vec<Bits> = vec![Bits(vec![0; words])];
    let mut next: Vec<usize> = vec![0];
    while let (Some(&from), Some(union)) = (next.last(), unions.last()) {
        let mut found = None;
        for (j, m) in masks.iter().enumerate().skip(from) {
            steps += 1;
            if steps > MAX_SEARCH_STEPS {
                return Err(too_complex(
                    "search steps of the sets of non-touching loops",
                    MAX_SEARCH_STEPS,
                ));
            }
            if union.disjoint(m) {
                found = Some(j);
                break;
            }
        }
        match found {
            Some(j) => {
                if let Some(n) = next.last_mut() {
                    *n = j + 1;
                }
                cur.push(j);
                let u = union.union(&masks[j]);
                entries += cur.len() + words;
                if entries > MAX_LOOP_SET_ENTRIES {
                    return Err(too_complex(
                        "entries stored for the sets of non-touching loops",
                        MAX_LOOP_SET_ENTRIES,
                    ));
                }
                out.push((cur.clone(), u.clone()));
                if out.len() > MAX_LOOP_SETS {
                    return Err(too_complex("sets of non-touching loops", MAX_LOOP_SETS));
                }
                unions.push(u);
                next.push(j + 1);
            }
            None => {
                next.pop();
                unions.pop();
                cur.pop();
            }
        }
    }
    Ok(out)
}

/// The sets of two or more, by size then lexicographic.
fn sorted_multi(sets: Vec<(Vec<usize>, Bits)>) -> Vec<Vec<usize>> {
    let mut v: Vec<Vec<usize>> = sets
        .into_iter()
        .map(|(s, _)| s)
        .filter(|s| s.len() >= 2)
        .collect();
    v.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
    v
}
