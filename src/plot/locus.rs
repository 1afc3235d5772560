//! [`RootLocusPlot`]: the closed-loop poles of `1 + K L(s) = 0` as the gain K runs, branch by
//! branch, with the open-loop poles (×) and zeros (○), the breakaway points and the critical
//! gains (crossings of the imaginary axis) marked, and chosen gains marked.
//!
//! The branches are [`freq::root_locus`](crate::freq::root_locus)'s (an adaptive gain grid,
//! each branch continuous), or given ([`RootLocusPlot::branches`]).

use std::path::{Path, PathBuf};

use num_complex::Complex64;

use super::axis::{Axis, Scale};
use super::frame::{Frame, MIN_HEIGHT, SIZE, check_range, write_svg};
use super::pzmap::{axes, view};
use super::render::{Curve, Figure, Mark, Panel};
use super::style::{Colour, LineStyle, Marker};
use crate::error::{Error, Result};
use crate::format::number;
use crate::freq::{FrequencyDomain, RootLocus, closed_loop_poles, root_locus};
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
    /// Points the locus analysis found, with their gains: breakaway points, axis crossings.
    special: Vec<(Complex64, String)>,
}

/// A root-locus plot (python-control's `root_locus_plot`, MATLAB `rlocus`): each branch a
/// line in the locus's style, the open-loop poles `×` and zeros `○`, breakaway points and
/// axis crossings as triangles with their gains, marked gains as squares with notes.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::plot::RootLocusPlot;
/// // L(s) = 1 / (s (s + 2)): the branches meet at -1 (K = 1) and leave the real axis
/// let l = TransferFunction::new(&[1.0], &[1.0, 2.0, 0.0])?;
/// let svg = RootLocusPlot::new("root locus")
///     .system("L", &l)
///     .mark_gain(5.0, "K = 5")
///     .to_svg()?;
/// assert!(svg.contains("K = 1") && svg.contains("K = 5"));
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RootLocusPlot {
    frame: Frame,
    loci: Vec<Locus>,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
}

impl RootLocusPlot {
    /// An empty root-locus plot with a title.
    pub fn new(title: impl Into<String>) -> RootLocusPlot {
        RootLocusPlot {
            frame: Frame::new(title),
            loci: Vec::new(),
            x_range: None,
            y_range: None,
        }
    }

    fn fail(mut self, e: Error) -> RootLocusPlot {
        self.frame.fail(e);
        self
    }

    /// Adds the root locus of the SISO loop `l` (closed loop `1 + K l = 0`) as
    /// [`freq::root_locus`](crate::freq::root_locus) computes it: branches, open-loop poles and
    /// zeros, breakaway points and the critical gains where branches cross the imaginary axis.
    pub fn system<M: FrequencyDomain + ?Sized>(
        self,
        label: impl Into<String>,
        l: &M,
    ) -> RootLocusPlot {
        let rl = match root_locus(l) {
            Ok(rl) => rl,
            Err(e) => return self.fail(e),
        };
        let loop_tf = l
            .freq_model()
            .and_then(|m| m.siso("root locus plot"))
            .ok()
            .and_then(|ch| ch.rational().cloned());
        let mut me = self.locus(label, &rl);
        if let Some(locus) = me.loci.last_mut() {
            locus.loop_tf = loop_tf;
        }
        me
    }

    /// Adds a transfer function's root locus (as [`system`](RootLocusPlot::system)).
    pub fn transfer_function(
        self,
        label: impl Into<String>,
        l: &TransferFunction,
    ) -> RootLocusPlot {
        self.system(label, l)
    }

    /// Adds a root locus computed by [`freq::root_locus`](crate::freq::root_locus) (gains can be
    /// marked on it only when added with [`system`](RootLocusPlot::system)).
    pub fn locus(mut self, label: impl Into<String>, rl: &RootLocus) -> RootLocusPlot {
        let branches = (0..rl.n_branches()).map(|b| rl.branch(b)).collect();
        let mut special: Vec<(Complex64, String)> = rl
            .breakaway
            .iter()
            .map(|b| (b.s, format!("K = {:.4}", number(b.gain))))
            .collect();
        for c in &rl.crossings {
            // on the imaginary axis, or on the unit circle for a discrete loop
            let place = if c.point.re == 0.0 {
                "axis"
            } else {
                "unit circle"
            };
            let text = format!("K = {:.4} ({place})", number(c.gain));
            special.push((c.point, text.clone()));
            if c.point.im != 0.0 {
                special.push((c.point.conj(), String::new()));
            }
        }
        self.loci.push(Locus {
            label: label.into(),
            branches,
            poles: rl.poles.clone(),
            zeros: rl.zeros.clone(),
            loop_tf: None,
            marks: Vec::new(),
            special,
        });
        self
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
            special: Vec::new(),
        });
        self
    }

    /// Marks the closed-loop poles at gain `k` of the locus added last (one added with
    /// [`system`](RootLocusPlot::system)), with a note at the pole of greatest imaginary part.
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
        match closed_loop_poles(l, &[k]) {
            Ok(mut p) => {
                locus.marks.push((p.pop().unwrap_or_default(), text.into()));
                self
            }
            Err(e) => self.fail(e),
        }
    }

    /// Shows `lo ..= hi` of the real axis only (python-control's `xlim`; the branches are
    /// clipped to it). By default the view spans the open-loop poles and zeros.
    pub fn x_range(mut self, lo: f64, hi: f64) -> RootLocusPlot {
        match check_range("x", lo, hi, false) {
            Some(e) => self.fail(e),
            None => {
                self.x_range = Some((lo, hi));
                self
            }
        }
    }

    /// Shows `lo ..= hi` of the imaginary axis only (python-control's `ylim`).
    pub fn y_range(mut self, lo: f64, hi: f64) -> RootLocusPlot {
        match check_range("y", lo, hi, false) {
            Some(e) => self.fail(e),
            None => {
                self.y_range = Some((lo, hi));
                self
            }
        }
    }

    /// A note printed under the plot.
    pub fn caption(mut self, text: impl Into<String>) -> RootLocusPlot {
        self.frame.set_caption(text.into());
        self
    }

    /// The picture's size in pixels (default 900 × 540).
    pub fn size(mut self, width: u32, height: u32) -> RootLocusPlot {
        self.frame.set_size(width, height, MIN_HEIGHT);
        self
    }

    fn figure(&self) -> Result<Figure> {
        self.frame
            .check(self.loci.is_empty(), "root-locus plot", "no loci")?;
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
            for (at, text) in &locus.special {
                anchors.push(*at);
                panel.marks.push(Mark::Point {
                    at: (at.re, at.im),
                    marker: Marker::Triangle,
                    colour,
                    text: text.clone(),
                });
            }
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
        panel.x.range = Some(self.x_range.unwrap_or(x));
        panel.y.range = Some(self.y_range.unwrap_or(y));
        axes(&mut panel);
        Ok(self.frame.figure(vec![panel], SIZE, None))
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
