//! [`NyquistPlot`]: `G(jω)` in the complex plane, its mirror image for negative frequencies,
//! the critical point −1 marked.

use std::path::{Path, PathBuf};

use num_complex::Complex64;

use super::axis::{Axis, Scale};
use super::frame::{Frame, MIN_HEIGHT, SIZE, write_svg};
use super::render::{Curve, Figure, Mark, Panel};
use super::style::{Colour, Dash, LineStyle, Marker};
use crate::error::{Error, Result};
use crate::freq::{FrequencyDomain, Nyquist, nyquist};
use crate::tf::TransferFunction;

/// Default [`NyquistPlot::max_magnitude`]: the view spans the curve where `|G| ≤ 10`.
const MAX_MAGNITUDE: f64 = 10.0;

/// The view's height over width in the data, for round circles in a picture of the default
/// size (its plot area is about 800 × 420 pixels).
const ASPECT: f64 = 420.0 / 800.0;

/// A Nyquist plot (python-control `nyquist_plot`, MATLAB `nyquist`): `G(jω)` for ω > 0 in
/// each system's style, the mirror image (ω < 0) as a thin line of the same colour, and the
/// point −1 marked. The view shows the curves where `|G| ≤`
/// [`max_magnitude`](NyquistPlot::max_magnitude) (and −1 and the origin), with equal scales on
/// both axes; what lies beyond is clipped.
///
/// [`system`](NyquistPlot::system) draws the curve [`freq::nyquist`](crate::freq::nyquist)
/// computes (along the Nyquist contour, indented around poles on the imaginary axis) and
/// labels it with the criterion's count: `N` encirclements of −1, `P` open-loop and `Z`
/// closed-loop poles in the right half-plane.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::plot::NyquistPlot;
/// let l = TransferFunction::new(&[2.0], &[1.0, 2.0, 2.0, 1.0])?;   // 2 / (s + 1)^3 -ish
/// let svg = NyquistPlot::new("Nyquist plot").system("L(s)", &l).to_svg()?;
/// assert!(svg.contains("L(s): N = 0, P = 0, Z = 0") && svg.contains("−1"));
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct NyquistPlot {
    frame: Frame,
    curves: Vec<(String, Vec<Complex64>)>,
    max_magnitude: f64,
}

impl NyquistPlot {
    /// An empty Nyquist plot with a title.
    pub fn new(title: impl Into<String>) -> NyquistPlot {
        NyquistPlot {
            frame: Frame::new(title),
            curves: Vec::new(),
            max_magnitude: MAX_MAGNITUDE,
        }
    }

    /// Adds a frequency response `G(jω)` at increasing positive frequencies.
    pub fn add(mut self, label: impl Into<String>, response: &[Complex64]) -> NyquistPlot {
        self.curves.push((label.into(), response.to_vec()));
        self
    }

    /// Adds the Nyquist data of a loop ([`freq::nyquist`](crate::freq::nyquist)): its curve
    /// along the contour, labelled with the count `N`, `P`, `Z`.
    pub fn nyquist(self, label: impl Into<String>, n: &Nyquist) -> NyquistPlot {
        let label = format!(
            "{}: N = {}, P = {}, Z = {}",
            label.into(),
            n.encirclements,
            n.open_loop_unstable,
            n.closed_loop_unstable
        );
        self.add(label, &n.response)
    }

    /// Adds a SISO loop (a [`TransferFunction`], a one-by-one
    /// [`StateSpace`](crate::StateSpace), a [`DelayedSystem`](crate::delay::DelayedSystem) with its
    /// exact delays) as [`nyquist`](NyquistPlot::nyquist) draws it.
    pub fn system<M: FrequencyDomain + ?Sized>(
        mut self,
        label: impl Into<String>,
        l: &M,
    ) -> NyquistPlot {
        match nyquist(l) {
            Ok(n) => self.nyquist(label, &n),
            Err(e) => {
                self.frame.fail(e);
                self
            }
        }
    }

    /// Adds a transfer function at the frequencies `w` (rad/s, increasing, positive).
    pub fn transfer_function(
        self,
        label: impl Into<String>,
        g: &TransferFunction,
        w: &[f64],
    ) -> NyquistPlot {
        self.add(label, &g.freq_response(w))
    }

    /// The view spans the curves where `|G| ≤ m` (default 10).
    pub fn max_magnitude(mut self, m: f64) -> NyquistPlot {
        if m.is_finite() && m > 0.0 {
            self.max_magnitude = m;
        } else {
            self.frame.fail(Error::InvalidParameter {
                name: "max_magnitude".into(),
                value: m,
                reason: "must be finite and positive".into(),
            });
        }
        self
    }

    /// A note printed under the plot.
    pub fn caption(mut self, text: impl Into<String>) -> NyquistPlot {
        self.frame.set_caption(text.into());
        self
    }

    /// The picture's size in pixels (default 900 × 540).
    pub fn size(mut self, width: u32, height: u32) -> NyquistPlot {
        self.frame.set_size(width, height, MIN_HEIGHT);
        self
    }

    fn figure(&self) -> Result<Figure> {
        self.frame
            .check(self.curves.is_empty(), "Nyquist plot", "no curves")?;
        let mut panel = Panel::new(
            Axis::new("real part Re G(jω)", Scale::Linear, 0.0),
            Axis::new("imaginary part Im G(jω)", Scale::Linear, 0.0),
        );
        let (mut x0, mut x1, mut y0, mut y1) = (-1.0f64, 0.0f64, 0.0f64, 0.0f64);
        let n = self.curves.len();
        for (k, (label, h)) in self.curves.iter().enumerate() {
            for z in h.iter().filter(|z| z.norm() <= self.max_magnitude) {
                x0 = x0.min(z.re);
                x1 = x1.max(z.re);
                y0 = y0.min(z.im.min(-z.im));
                y1 = y1.max(z.im.max(-z.im));
            }
            let style = LineStyle::nth(k);
            panel.curves.push(Curve {
                label: Some(format!("{label} (ω > 0)")),
                points: h.iter().map(|z| (z.re, z.im)).collect(),
                style,
                marker_phase: k as f64 / n as f64,
            });
            panel.curves.push(Curve {
                label: None,
                points: h.iter().map(|z| (z.re, -z.im)).collect(),
                style: style
                    .with_dash(Dash::DashedShort)
                    .with_width(1.0)
                    .with_marker(None),
                marker_phase: 0.0,
            });
        }
        // pad, then widen the narrower side for equal scales
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let (mut hw, mut hh) = (0.55 * (x1 - x0).max(0.2), 0.55 * (y1 - y0).max(0.2));
        if hh < hw * ASPECT {
            hh = hw * ASPECT;
        } else {
            hw = hh / ASPECT;
        }
        panel.x.range = Some((cx - hw, cx + hw));
        panel.y.range = Some((cy - hh, cy + hh));
        panel.marks.push(Mark::HLine {
            y: 0.0,
            text: String::new(),
        });
        panel.marks.push(Mark::VLine {
            x: 0.0,
            text: String::new(),
        });
        panel.marks.push(Mark::Point {
            at: (-1.0, 0.0),
            marker: Marker::Plus,
            colour: Colour(200, 0, 0),
            text: "−1".into(),
        });
        Ok(self.frame.figure(
            vec![panel],
            SIZE,
            Some("Thin dashed lines: negative frequencies (the mirror image)."),
        ))
    }

    /// The plot as an SVG document.
    ///
    /// # Errors
    /// [`Error::Empty`] without curves; [`Error::InvalidParameter`] for a bad
    /// [`max_magnitude`](NyquistPlot::max_magnitude).
    pub fn to_svg(&self) -> Result<String> {
        self.figure()?.to_svg()
    }

    /// Writes the plot as an SVG file; returns the path written.
    ///
    /// # Errors
    /// As [`to_svg`](NyquistPlot::to_svg); [`Error::Io`] if the file cannot be written.
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<PathBuf> {
        write_svg(&self.to_svg()?, path.as_ref())
    }
}
