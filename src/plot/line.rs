//! [`Plot`]: curves over a common x axis — time responses above all, several runs overlaid —
//! with an optional difference panel below, marks and a caption.

use std::path::{Path, PathBuf};

use super::axis::{Axis, Scale};
use super::frame::{Frame, MIN_HEIGHT, SIZE, SIZE_TWO_PANELS, check_range, write_svg};
use super::geometry::interpolate;
use super::render::{Curve, Figure, Mark, Panel};
use super::style::{Colour, LineStyle, Marker};
use crate::error::{Error, Result};
use crate::sim::Response;

/// A signal of a [`Response`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    /// Output `i` (`y[i]`).
    Output(usize),
    /// State `i` (`x[i]`).
    State(usize),
}

/// One series as given.
#[derive(Debug, Clone, PartialEq)]
struct Series {
    label: String,
    points: Vec<(f64, f64)>,
    style: Option<LineStyle>,
}

/// A line plot: curves `y(x)` (time responses, above all), overlaid with distinguishable
/// default styles ([`LineStyle::nth`]), a legend where it covers no data, clean ticks, and
/// optionally a panel with each curve's difference to a reference curve.
///
/// Building never fails; what was wrong (a length mismatch, a bad signal index, a bad range)
/// is returned by [`to_svg`](Plot::to_svg) and [`save_svg`](Plot::save_svg). Non-finite
/// values leave gaps in a curve.
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::plot::{Plot, Signal};
/// use dynsys::models::dc_motor::DcMotor;
/// let motor = DcMotor::default().voltage_to_speed();          // ea [V] -> wm [rad/s]
/// let sim = Rk4::new(1e-4)?;
/// let one = sim.step_response(&motor, 0, 0.5)?;
/// let half = sim.forced_response(&motor, &Constant(vec![0.5]), &[0.0; 3], 0.5)?;
/// let svg = Plot::new("dc motor: speed under a voltage step")
///     .x_label("time t (s)")
///     .y_label("speed ωm (rad/s)")
///     .response("ea = 1 V", &one, Signal::Output(0))
///     .response("ea = 0.5 V", &half, Signal::Output(0))
///     .difference(0, "ωm(0.5 V) − ωm(1 V) (rad/s)")
///     .caption("Half the voltage, half the speed: the motor is linear.")
///     .to_svg()?;
/// assert!(svg.contains("ea = 0.5 V") && svg.contains("speed ωm (rad/s)"));
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    frame: Frame,
    x: Axis,
    y: Axis,
    series: Vec<Series>,
    marks: Vec<Mark>,
    /// Reference curve, y label, and whether the panel shows |difference| on a log axis.
    difference: Option<(usize, String, bool)>,
}

impl Plot {
    /// An empty plot with a title; x axis `time t (s)` until [`x_label`](Plot::x_label)
    /// says otherwise.
    pub fn new(title: impl Into<String>) -> Plot {
        Plot {
            frame: Frame::new(title),
            x: Axis::new("time t (s)", Scale::Linear, 0.0),
            y: Axis::new("", Scale::Linear, 0.05),
            series: Vec::new(),
            marks: Vec::new(),
            difference: None,
        }
    }

    fn fail(mut self, e: Error) -> Plot {
        self.frame.fail(e);
        self
    }

    /// The x axis's description, with its unit: `time t (s)`.
    pub fn x_label(mut self, label: impl Into<String>) -> Plot {
        self.x.label = label.into();
        self
    }

    /// The y axis's description, with its unit: `speed ωm (rad/s)`.
    pub fn y_label(mut self, label: impl Into<String>) -> Plot {
        self.y.label = label.into();
        self
    }

    /// Shows `lo ..= hi` of the x axis only (the curves are clipped to it).
    pub fn x_range(mut self, lo: f64, hi: f64) -> Plot {
        match check_range("x", lo, hi, self.x.scale == Scale::Log) {
            Some(e) => self.fail(e),
            None => {
                self.x.range = Some((lo, hi));
                self
            }
        }
    }

    /// Shows `lo ..= hi` of the y axis only (the curves are clipped to it).
    pub fn y_range(mut self, lo: f64, hi: f64) -> Plot {
        match check_range("y", lo, hi, self.y.scale == Scale::Log) {
            Some(e) => self.fail(e),
            None => {
                self.y.range = Some((lo, hi));
                self
            }
        }
    }

    /// A logarithmic x axis (values ≤ 0 are not drawn).
    pub fn log_x(mut self) -> Plot {
        self.x.scale = Scale::Log;
        self.x.pad = 0.0;
        self
    }

    /// A logarithmic y axis (values ≤ 0 are not drawn).
    pub fn log_y(mut self) -> Plot {
        self.y.scale = Scale::Log;
        self.y.pad = 0.0;
        self
    }

    /// Adds the curve `y(x)` with a legend label, in the next default style.
    pub fn line(self, label: impl Into<String>, x: &[f64], y: &[f64]) -> Plot {
        self.add(label.into(), x, y, None)
    }

    /// Adds the curve `y(x)` in a style of your choice.
    pub fn line_with(
        self,
        label: impl Into<String>,
        x: &[f64],
        y: &[f64],
        style: LineStyle,
    ) -> Plot {
        self.add(label.into(), x, y, Some(style))
    }

    fn add(mut self, label: String, x: &[f64], y: &[f64], style: Option<LineStyle>) -> Plot {
        if x.len() != y.len() {
            return self.fail(Error::DimensionMismatch {
                what: format!("y values of `{label}` (one per x value)"),
                expected: (x.len(), 1),
                found: (y.len(), 1),
            });
        }
        self.series.push(Series {
            label,
            points: x.iter().copied().zip(y.iter().copied()).collect(),
            style,
        });
        self
    }

    /// Adds one signal of a run over its times.
    pub fn response(self, label: impl Into<String>, r: &Response, signal: Signal) -> Plot {
        let (values, what, len) = match signal {
            Signal::Output(i) => (r.output(i), "output", r.n_outputs()),
            Signal::State(i) => (r.state(i), "state", r.n_states()),
        };
        let index = match signal {
            Signal::Output(i) | Signal::State(i) => i,
        };
        if index >= len {
            return self.fail(Error::IndexOutOfRange {
                what: format!("{what} of the response plotted"),
                index,
                len,
            });
        }
        self.line(label, r.times(), values)
    }

    /// A vertical line at `x` with a note (a time of interest, a critical value).
    pub fn vline(mut self, x: f64, text: impl Into<String>) -> Plot {
        self.marks.push(Mark::VLine {
            x,
            text: text.into(),
        });
        self
    }

    /// A horizontal line at `y` with a note (a set point, a limit).
    pub fn hline(mut self, y: f64, text: impl Into<String>) -> Plot {
        self.marks.push(Mark::HLine {
            y,
            text: text.into(),
        });
        self
    }

    /// A marked point with a note (a peak, an equilibrium).
    pub fn point(mut self, x: f64, y: f64, text: impl Into<String>) -> Plot {
        self.marks.push(Mark::Point {
            at: (x, y),
            marker: Marker::Plus,
            colour: Colour(200, 0, 0),
            text: text.into(),
        });
        self
    }

    /// A second panel below: every curve minus curve `reference` (0 for the first added),
    /// interpolated linearly at the curve's x values; `y_label` describes it with its unit
    /// (`ωm − ωm,full (rad/s)`).
    pub fn difference(mut self, reference: usize, y_label: impl Into<String>) -> Plot {
        self.difference = Some((reference, y_label.into(), false));
        self
    }

    /// As [`difference`](Plot::difference), the magnitude of the difference on a log axis:
    /// differences of many sizes at once (the errors of Padé approximations of growing
    /// order); where a curve equals the reference it has a gap.
    pub fn difference_magnitude(mut self, reference: usize, y_label: impl Into<String>) -> Plot {
        self.difference = Some((reference, y_label.into(), true));
        self
    }

    /// A note printed under the plot (what to look at, what is surprising).
    pub fn caption(mut self, text: impl Into<String>) -> Plot {
        self.frame.set_caption(text.into());
        self
    }

    /// The picture's size in pixels (default 900 × 540, 900 × 720 with a difference panel).
    pub fn size(mut self, width: u32, height: u32) -> Plot {
        self.frame.set_size(width, height, MIN_HEIGHT);
        self
    }

    fn figure(&self) -> Result<Figure> {
        self.frame
            .check(self.series.is_empty(), "plot", "no curves")?;
        let n = self.series.len();
        let style = |k: usize| self.series[k].style.unwrap_or_else(|| LineStyle::nth(k));
        let curve = |k: usize, points: Vec<(f64, f64)>, label: bool| Curve {
            label: label.then(|| self.series[k].label.clone()),
            points,
            style: style(k),
            marker_phase: k as f64 / n as f64,
        };
        let mut top = Panel::new(self.x.clone(), self.y.clone());
        top.curves = (0..n)
            .map(|k| curve(k, self.series[k].points.clone(), true))
            .collect();
        top.marks = self.marks.clone();
        let mut panels = vec![top];
        if let Some((reference, label, magnitude)) = &self.difference {
            if *reference >= n {
                return Err(Error::IndexOutOfRange {
                    what: "reference curve of the difference panel".into(),
                    index: *reference,
                    len: n,
                });
            }
            let r = &self.series[*reference].points;
            let (rx, ry): (Vec<f64>, Vec<f64>) = r.iter().copied().unzip();
            if rx
                .windows(2)
                .any(|w| w[0].partial_cmp(&w[1]) != Some(std::cmp::Ordering::Less))
            {
                return Err(Error::Invalid {
                    what: format!(
                        "difference panel: the x values of `{}` must increase",
                        self.series[*reference].label
                    ),
                });
            }
            let mut below = Panel::new(
                self.x.clone(),
                Axis::new(
                    label.clone(),
                    if *magnitude {
                        Scale::Log
                    } else {
                        Scale::Linear
                    },
                    if *magnitude { 0.0 } else { 0.05 },
                ),
            );
            below.legend = false;
            below.weight = 0.6;
            below.curves = (0..n)
                .map(|k| {
                    let pts = self.series[k]
                        .points
                        .iter()
                        .map(|&(x, y)| {
                            let d = y - interpolate(&rx, &ry, x);
                            (x, if *magnitude { d.abs() } else { d })
                        })
                        .collect();
                    curve(k, pts, false)
                })
                .collect();
            panels[0].x.tick_labels = false;
            panels.push(below);
        }
        let size = if panels.len() > 1 {
            SIZE_TWO_PANELS
        } else {
            SIZE
        };
        Ok(self.frame.figure(panels, size, None))
    }

    /// The plot as an SVG document.
    ///
    /// # Errors
    /// What the building recorded: [`Error::DimensionMismatch`] for x and y of different
    /// lengths, [`Error::IndexOutOfRange`] for a signal a response lacks or a bad reference
    /// curve, [`Error::Invalid`] for a bad range or a reference curve whose x values do not
    /// increase; [`Error::Empty`] for a plot without curves.
    pub fn to_svg(&self) -> Result<String> {
        self.figure()?.to_svg()
    }

    /// Writes the plot as an SVG file; returns the path written.
    ///
    /// # Errors
    /// As [`to_svg`](Plot::to_svg); [`Error::Io`] if the file cannot be written.
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<PathBuf> {
        write_svg(&self.to_svg()?, path.as_ref())
    }
}

impl Response {
    /// A [`Plot`] of every output over time (`y0`, `y1`, …), as python-control's
    /// `step_response(sys).plot()`; label the axes and add runs with [`Plot`]'s methods.
    ///
    /// ```
    /// use dynsys::prelude::*;
    /// let g = TransferFunction::new(&[1.0], &[1.0, 1.0, 1.0])?.to_state_space()?;
    /// let svg = Rk4::new(1e-2)?.step_response(&g, 0, 12.0)?.plot().y_label("y").to_svg()?;
    /// assert!(svg.contains("y0"));
    /// # Ok::<(), dynsys::Error>(())
    /// ```
    pub fn plot(&self) -> Plot {
        (0..self.n_outputs()).fold(Plot::new("response").y_label("output"), |p, i| {
            p.response(format!("y{i}"), self, Signal::Output(i))
        })
    }
}
