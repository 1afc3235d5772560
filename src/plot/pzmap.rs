//! [`PoleZeroMap`]: poles (×) and zeros (○) in the s-plane, several systems in their colours.

use std::path::{Path, PathBuf};

use num_complex::Complex64;

use super::axis::{Axis, Scale};
use super::frame::{Frame, MIN_HEIGHT, SIZE, write_svg};
use super::render::{Curve, Figure, Mark, Panel};
use super::style::{Colour, LineStyle, Marker};
use crate::error::Result;
use crate::ss::StateSpace;
use crate::structure::Zpk;
use crate::tf::TransferFunction;

/// Padding around the poles and zeros, a fraction of their spread.
const PAD: f64 = 0.12;

/// Roots in the plot's coordinates.
fn points(r: &[Complex64]) -> Vec<(f64, f64)> {
    r.iter().map(|z| (z.re, z.im)).collect()
}

/// The view around roots: their bounding box and the origin, padded.
pub(crate) fn view(all: &[Complex64]) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for z in all.iter().filter(|z| z.re.is_finite() && z.im.is_finite()) {
        x0 = x0.min(z.re);
        x1 = x1.max(z.re);
        y0 = y0.min(z.im);
        y1 = y1.max(z.im);
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-12);
    let (px, py) = (PAD * span, PAD * span);
    ((x0 - px, x1 + px), (y0 - py, y1 + py))
}

/// The s-plane's axes, as marks.
pub(crate) fn axes(panel: &mut Panel) {
    panel.marks.push(Mark::HLine {
        y: 0.0,
        text: String::new(),
    });
    panel.marks.push(Mark::VLine {
        x: 0.0,
        text: String::new(),
    });
}

/// A pole-zero map (python-control's `pzmap`): each system's poles as `×` and zeros as `○`
/// in its colour, the axes through the origin, a legend where it covers no root.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::plot::PoleZeroMap;
/// let g = TransferFunction::new(&[1.0, 2.0], &[1.0, 0.2, 1.0])?;   // zero −2, poles −0.1 ± 0.995j
/// let svg = PoleZeroMap::new("poles and zeros").transfer_function("G", &g).to_svg()?;
/// assert!(svg.contains("G: poles") && svg.contains("G: zeros"));
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PoleZeroMap {
    frame: Frame,
    systems: Vec<(String, Vec<Complex64>, Vec<Complex64>)>,
}

impl PoleZeroMap {
    /// An empty map with a title.
    pub fn new(title: impl Into<String>) -> PoleZeroMap {
        PoleZeroMap {
            frame: Frame::new(title),
            systems: Vec::new(),
        }
    }

    /// Adds a system's poles and zeros.
    pub fn add(
        mut self,
        label: impl Into<String>,
        poles: &[Complex64],
        zeros: &[Complex64],
    ) -> PoleZeroMap {
        self.systems
            .push((label.into(), poles.to_vec(), zeros.to_vec()));
        self
    }

    /// Adds a transfer function's poles and zeros.
    pub fn transfer_function(
        mut self,
        label: impl Into<String>,
        g: &TransferFunction,
    ) -> PoleZeroMap {
        match (g.poles(), g.zeros()) {
            (Ok(p), Ok(z)) => self.add(label, &p, &z),
            (Err(e), _) | (_, Err(e)) => {
                self.frame.fail(e);
                self
            }
        }
    }

    /// Adds a state-space model's poles and invariant zeros
    /// ([`StateSpace::zeros`](crate::StateSpace::zeros)).
    pub fn state_space(mut self, label: impl Into<String>, g: &StateSpace) -> PoleZeroMap {
        match (g.poles(), g.zeros()) {
            (Ok(p), Ok(z)) => self.add(label, &p, &z),
            (Err(e), _) | (_, Err(e)) => {
                self.frame.fail(e);
                self
            }
        }
    }

    /// Adds a zero-pole-gain model's poles and zeros.
    pub fn zpk(self, label: impl Into<String>, g: &Zpk) -> PoleZeroMap {
        self.add(label, g.poles(), g.zeros())
    }

    /// A note printed under the plot.
    pub fn caption(mut self, text: impl Into<String>) -> PoleZeroMap {
        self.frame.set_caption(text.into());
        self
    }

    /// The picture's size in pixels (default 900 × 540).
    pub fn size(mut self, width: u32, height: u32) -> PoleZeroMap {
        self.frame.set_size(width, height, MIN_HEIGHT);
        self
    }

    fn figure(&self) -> Result<Figure> {
        self.frame
            .check(self.systems.is_empty(), "pole-zero map", "no systems")?;
        let mut panel = Panel::new(
            Axis::new("real part σ (1/s)", Scale::Linear, 0.0),
            Axis::new("imaginary part ω (rad/s)", Scale::Linear, 0.0),
        );
        let mut all = Vec::new();
        for (k, (label, poles, zeros)) in self.systems.iter().enumerate() {
            let colour = Colour::nth(k);
            for (roots, marker, what) in [
                (poles, Marker::Cross, "poles"),
                (zeros, Marker::Circle, "zeros"),
            ] {
                if roots.is_empty() {
                    continue;
                }
                all.extend_from_slice(roots);
                panel.curves.push(Curve {
                    label: Some(format!("{label}: {what}")),
                    points: points(roots),
                    style: LineStyle::markers(colour, marker),
                    marker_phase: 0.0,
                });
            }
        }
        let (x, y) = view(&all);
        panel.x.range = Some(x);
        panel.y.range = Some(y);
        axes(&mut panel);
        Ok(self.frame.figure(vec![panel], SIZE, None))
    }

    /// The map as an SVG document.
    ///
    /// # Errors
    /// [`Error::Empty`](crate::Error::Empty) without systems; the errors of the poles and
    /// zeros of a system added.
    pub fn to_svg(&self) -> Result<String> {
        self.figure()?.to_svg()
    }

    /// Writes the map as an SVG file; returns the path written.
    ///
    /// # Errors
    /// As [`to_svg`](PoleZeroMap::to_svg); [`Error::Io`](crate::Error::Io) if the file cannot
    /// be written.
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<PathBuf> {
        write_svg(&self.to_svg()?, path.as_ref())
    }
}
