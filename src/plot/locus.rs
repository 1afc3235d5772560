//! [`RootLocusPlot`]: the closed-loop poles of `1 + K L(s) = 0` as the gain K runs, branch by
//! branch, with the open-loop poles (×) and zeros (○) and chosen gains marked.
//!
//! The plot takes branches from elsewhere ([`RootLocusPlot::branches`]) or computes them on a
//! gain grid of your choice ([`RootLocusPlot::transfer_function`]): the roots of
//! `den + K num` at each gain, each root joined to the nearest end of a branch (greedy
//! nearest matching, closest pairs first). The grid decides the resolution; an adaptive grid,
//! breakaway points and asymptotes are frequency-analysis work, not the plot's.

use std::path::{Path, PathBuf};

use num_complex::Complex64;

use super::axis::{Axis, Scale};
use super::line::{SIZE, write_svg};
use super::pzmap::{axes, view};
use super::render::{Curve, Figure, Mark, Panel};
use super::style::{Colour, LineStyle, Marker};
use crate::error::{Error, Result};
use crate::tf::TransferFunction;

/// The view spans the open-loop poles and zeros and the marked poles, and the branches
/// within this many times the largest of their magnitudes.
const VIEW_REACH: f64 = 1.5;

/// One locus as drawn.
#[derive(Debug, Clone, PartialEq)]
struct Locus {
    label: String,
    /// Branch-major: `branches[i]` is one closed-loop pole over the gains.
    branches: Vec<Vec<Complex64>>,
    poles: Vec<Complex64>,
    zeros: Vec<Complex64>,
    /// The loop, for marking gains.
    loop_tf: Option<TransferFunction>,
    /// Closed-loop poles at chosen gains, with a note.
    marks: Vec<(Vec<Complex64>, String)>,
}

/// The closed-loop poles `den + k num = 0`.
fn closed_loop_poles(l: &TransferFunction, k: f64) -> Result<Vec<Complex64>> {
    (l.den() + &l.num().scale(k)).roots()
}

/// Orders `next` so that `next[i]` continues the branch ending at `prev[i]`: closest pairs
/// first.
fn track(prev: &[Complex64], next: &[Complex64]) -> Vec<Complex64> {
    let mut pairs: Vec<(f64, usize, usize)> = prev
        .iter()
        .enumerate()
        .flat_map(|(i, p)| {
            next.iter()
                .enumerate()
                .map(move |(j, q)| ((p - q).norm(), i, j))
        })
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = vec![Complex64::new(f64::NAN, f64::NAN); prev.len()];
    let (mut used_i, mut used_j) = (vec![false; prev.len()], vec![false; next.len()]);
    for (_, i, j) in pairs {
        if !used_i[i] && !used_j[j] {
            out[i] = next[j];
            used_i[i] = true;
            used_j[j] = true;
        }
    }
    out
}

/// A root-locus plot (python-control's `root_locus_plot`): each branch a line in the
/// locus's style, the open-loop poles `×` and zeros `○`, marked gains as squares with notes.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::plot::RootLocusPlot;
/// // L(s) = 1 / (s (s + 2)): the branches meet at -1 (K = 1) and leave the real axis
/// let l = TransferFunction::new(&[1.0], &[1.0, 2.0, 0.0])?;
/// let gains: Vec<f64> = (0..=200).map(|k| k as f64 * 0.05).collect();
/// let svg = RootLocusPlot::new("root locus")
///     .transfer_function("L", &l, &gains)
///     .mark_gain(1.0, "K = 1: double pole")
///     .to_svg()?;
/// assert!(svg.contains("K = 1: double pole"));
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RootLocusPlot {
    title: String,
    loci: Vec<Locus>,
    caption: Option<String>,
    size: Option<(u32, u32)>,
    error: Option<Error>,
}

impl RootLocusPlot {
    /// An empty root-locus plot with a title.
    pub fn new(title: impl Into<String>) -> RootLocusPlot {
        RootLocusPlot {
            title: title.into(),
            loci: Vec::new(),
            caption: None,
            size: None,
            error: None,
        }
    }

    fn fail(mut self, e: Error) -> RootLocusPlot {
        self.error.get_or_insert(e);
        self
    }

    /// Adds the locus of the loop `l` (closed loop `1 + K l = 0`) over the gains given
    /// (finite, not negative, in the order to draw).
    pub fn transfer_function(
        self,
        label: impl Into<String>,
        l: &TransferFunction,
        gains: &[f64],
    ) -> RootLocusPlot {
        if let Some((index, &value)) = gains
            .iter()
            .enumerate()
            .find(|(_, k)| !(k.is_finite() && **k >= 0.0))
        {
            return self.fail(Error::InvalidParameter {
                name: format!("gain {index} of the root locus"),
                value,
                reason: "must be finite and not negative".into(),
            });
        }
        let (poles, zeros) = match (l.poles(), l.zeros()) {
            (Ok(p), Ok(z)) => (p, z),
            (Err(e), _) | (_, Err(e)) => return self.fail(e),
        };
        let mut branches: Vec<Vec<Complex64>> = Vec::new();
        let mut last: Option<Vec<Complex64>> = None;
        for &k in gains {
            let r = match closed_loop_poles(l, k) {
                Ok(r) => r,
                Err(e) => return self.fail(e),
            };
            let r = match &last {
                Some(prev) if prev.len() == r.len() => track(prev, &r),
                _ => r,
            };
            if branches.len() != r.len() {
                branches = vec![Vec::new(); r.len()];
            }
            for (b, z) in branches.iter_mut().zip(&r) {
                b.push(*z);
            }
            last = Some(r);
        }
        let mut me = self;
        me.loci.push(Locus {
            label: label.into(),
            branches,
            poles,
            zeros,
            loop_tf: Some(l.clone()),
            marks: Vec::new(),
        });
        me
    }

    /// Adds a locus computed elsewhere: `branches[i]` is one closed-loop pole along the
    /// gains; the open-loop poles and zeros are marked.
    pub fn branches(
        mut self,
        label: impl Into<String>,
        branches: &[Vec<Complex64>],
        poles: &[Complex64],
        zeros: &[Complex64],
    ) -> RootLocusPlot {
        self.loci.push(Locus {
            label: label.into(),
            branches: branches.to_vec(),
            poles: poles.to_vec(),
            zeros: zeros.to_vec(),
            loop_tf: None,
            marks: Vec::new(),
        });
        self
    }

    /// Marks the closed-loop poles at gain `k` of the locus added last (one added with
    /// [`transfer_function`](RootLocusPlot::transfer_function)), with a note at the pole of
    /// greatest imaginary part.
    pub fn mark_gain(mut self, k: f64, text: impl Into<String>) -> RootLocusPlot {
        let Some(locus) = self.loci.last_mut() else {
            return self.fail(Error::Invalid {
                what: "root locus: a gain marked before any locus was added".into(),
            });
        };
        let Some(l) = &locus.loop_tf else {
            return self.fail(Error::Invalid {
                what: "root locus: gains can be marked on a locus from a transfer function only"
                    .into(),
            });
        };
        match closed_loop_poles(l, k) {
            Ok(p) => {
                locus.marks.push((p, text.into()));
                self
            }
            Err(e) => self.fail(e),
        }
    }

    /// A note printed under the plot.
    pub fn caption(mut self, text: impl Into<String>) -> RootLocusPlot {
        self.caption = Some(text.into());
        self
    }

    /// The picture's size in pixels (default 900 × 540).
    pub fn size(mut self, width: u32, height: u32) -> RootLocusPlot {
        self.size = Some((width.max(200), height.max(150)));
        self
    }

    fn figure(&self) -> Result<Figure> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        if self.loci.is_empty() {
            return Err(Error::Empty {
                what: format!("root-locus plot `{}` (no loci)", self.title),
            });
        }
        let mut panel = Panel::new(
            Axis::new("real part σ (1/s)", Scale::Linear, 0.0),
            Axis::new("imaginary part ω (rad/s)", Scale::Linear, 0.0),
        );
        let mut anchors = Vec::new();
        for (k, locus) in self.loci.iter().enumerate() {
            let style = LineStyle::nth(k);
            let colour = style.colour;
            for (i, b) in locus.branches.iter().enumerate() {
                panel.curves.push(Curve {
                    label: (i == 0).then(|| locus.label.clone()),
                    points: b.iter().map(|z| (z.re, z.im)).collect(),
                    style,
                    marker_phase: k as f64 / self.loci.len() as f64,
                });
            }
            for (roots, marker, what) in [
                (&locus.poles, Marker::Cross, "open-loop poles"),
                (&locus.zeros, Marker::Circle, "open-loop zeros"),
            ] {
                if !roots.is_empty() {
                    panel.curves.push(Curve {
                        label: Some(format!("{}: {what}", locus.label)),
                        points: roots.iter().map(|z| (z.re, z.im)).collect(),
                        style: LineStyle::markers(colour, marker),
                        marker_phase: 0.0,
                    });
                }
            }
            anchors.extend_from_slice(&locus.poles);
            anchors.extend_from_slice(&locus.zeros);
            for (poles, text) in &locus.marks {
                anchors.extend_from_slice(poles);
                let top = poles
                    .iter()
                    .enumerate()
                    .max_by(|a, b| a.1.im.total_cmp(&b.1.im))
                    .map(|(i, _)| i);
                for (i, p) in poles.iter().enumerate() {
                    panel.marks.push(Mark::Point {
                        at: (p.re, p.im),
                        marker: Marker::Square,
                        colour: Colour(200, 0, 0),
                        text: if Some(i) == top {
                            text.clone()
                        } else {
                            String::new()
                        },
                    });
                }
            }
        }
        let reach = VIEW_REACH
            * anchors
                .iter()
                .map(|z| z.norm())
                .filter(|m| m.is_finite())
                .fold(0.0, f64::max);
        let mut all = anchors.clone();
        for locus in &self.loci {
            for b in &locus.branches {
                all.extend(b.iter().filter(|z| reach == 0.0 || z.norm() <= reach));
            }
        }
        let (x, y) = view(&all);
        panel.x.range = Some(x);
        panel.y.range = Some(y);
        axes(&mut panel);
        Ok(Figure {
            title: self.title.clone(),
            caption: self.caption.clone(),
            size: self.size.unwrap_or(SIZE),
            panels: vec![panel],
        })
    }

    /// The plot as an SVG document.
    ///
    /// # Errors
    /// [`Error::Empty`] without loci; [`Error::InvalidParameter`] for a negative or
    /// non-finite gain; [`Error::Invalid`] for a gain marked before a locus or on a locus of
    /// given branches; the errors of the roots computed.
    pub fn to_svg(&self) -> Result<String> {
        self.figure()?.to_svg()
    }

    /// Writes the plot as an SVG file; returns the path written.
    ///
    /// # Errors
    /// As [`to_svg`](RootLocusPlot::to_svg); [`Error::Io`] if the file cannot be written.
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<PathBuf> {
        write_svg(&self.to_svg()?, path.as_ref())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracking_follows_the_nearest_root() {
        let c = |re: f64, im: f64| Complex64::new(re, im);
        let prev = [c(-1.0, 0.1), c(-1.0, -0.1), c(-5.0, 0.0)];
        let next = [c(-5.1, 0.0), c(-1.0, -0.2), c(-1.0, 0.2)];
        assert_eq!(
            track(&prev, &next),
            [c(-1.0, 0.2), c(-1.0, -0.2), c(-5.1, 0.0)]
        );
    }
}
