//! [`BodePlot`]: magnitude (dB) and phase (degrees) over a logarithmic frequency axis, several
//! systems overlaid, stability margins marked.

use std::path::{Path, PathBuf};

use super::axis::{Axis, Scale};
use super::frame::{Frame, MIN_HEIGHT_TWO_PANELS, SIZE_TWO_PANELS, write_svg};
use super::geometry::interpolate;
use super::render::{Curve, Figure, Mark, Panel};
use super::style::{Colour, LineStyle};
use crate::error::{Error, Result};
use crate::format::number;
use crate::freq::{Bode, FrequencyDomain, Margins, bode, frequency_grid, stability_margins};
use crate::tf::TransferFunction;

/// Stability margins to mark on a Bode plot, as python-control's `stability_margins` returns
/// them: gain margin as a ratio, phase margin in degrees, and their frequencies. A figure
/// that is not finite is not drawn (no crossover: an infinite margin).
///
/// Made from [`freq::stability_margins`](crate::freq::stability_margins) (`From<&Margins>`:
/// [`BodePlot::margins`] takes either), or from your own numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginMarks {
    /// Gain margin `1 / |L(jω_pc)|` (a ratio; drawn in dB).
    pub gain_margin: f64,
    /// Phase margin `180° + arg L(jω_gc)` in degrees.
    pub phase_margin: f64,
    /// Phase crossover `ω_pc` (rad/s), where the phase is −180°.
    pub phase_crossover: f64,
    /// Gain crossover `ω_gc` (rad/s), where `|L| = 1`.
    pub gain_crossover: f64,
}

impl From<&Margins> for MarginMarks {
    /// The summary margins (the gain margin closest to 0 dB, the smallest phase margin).
    fn from(m: &Margins) -> MarginMarks {
        MarginMarks {
            gain_margin: m.gain_margin,
            phase_margin: m.phase_margin,
            phase_crossover: m.phase_crossover,
            gain_crossover: m.gain_crossover,
        }
    }
}

impl From<Margins> for MarginMarks {
    fn from(m: Margins) -> MarginMarks {
        MarginMarks::from(&m)
    }
}

/// A Bode plot (python-control `bode_plot`, MATLAB `bode` / `margin`): `20 log10 |G(jω)|`
/// above, `arg G(jω)` (degrees, continuous from `ω → 0+` as [`freq::bode`](crate::freq::bode)
/// computes it) below, over a logarithmic ω; each system in its own style
/// ([`LineStyle::nth`]), a legend where it covers no data, and margins marked with
/// [`margins`](BodePlot::margins).
///
/// ```
/// use dynsys::prelude::*;
/// use dynsys::freq::stability_margins;
/// use dynsys::plot::BodePlot;
/// // fin servo loop with La neglected, K = 1 (4-S-2): 4500 / (s (s + 361.2))
/// let l = TransferFunction::new(&[4500.0], &[1.0, 361.2, 0.0])?;
/// // |L(jω)| = 1 at ω² = (√(361.2⁴ + 4·4500²) − 361.2²)/2, ω = 12.45 rad/s:
/// // PM = 90° − atan(ω / 361.2) = 88.03°, and no phase crossover
/// let m = stability_margins(&l)?;
/// let svg = BodePlot::new("fin servo loop, K = 1")
///     .system("L(s)", &l)                      // on freq::frequency_grid
///     .margins(&m)
///     .to_svg()?;
/// assert!(svg.contains("L(s)") && svg.contains("PM = 88"));
/// # Ok::<(), dynsys::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BodePlot {
    frame: Frame,
    systems: Vec<(String, Bode)>,
    margins: Vec<(usize, MarginMarks)>,
}

impl BodePlot {
    /// An empty Bode plot with a title.
    pub fn new(title: impl Into<String>) -> BodePlot {
        BodePlot {
            frame: Frame::new(title),
            systems: Vec::new(),
            margins: Vec::new(),
        }
    }

    /// Adds a system's Bode data ([`freq::bode`](crate::freq::bode),
    /// [`TransferFunction::bode`], [`Bode::from_response`] for measured samples).
    pub fn add(mut self, label: impl Into<String>, bode: &Bode) -> BodePlot {
        let label = label.into();
        let n = bode.w.len();
        if bode.magnitude_db.len() != n || bode.phase_deg.len() != n {
            self.frame.fail(Error::DimensionMismatch {
                what: format!("magnitude and phase of `{label}` (one per frequency)"),
                expected: (n, 1),
                found: (bode.magnitude_db.len().min(bode.phase_deg.len()), 1),
            });
            return self;
        }
        self.systems.push((label, bode.clone()));
        self
    }

    /// Adds a transfer function at the frequencies `w` (rad/s).
    pub fn transfer_function(
        self,
        label: impl Into<String>,
        g: &TransferFunction,
        w: &[f64],
    ) -> BodePlot {
        self.system_on(label, g, w)
    }

    /// Adds a SISO model (a [`TransferFunction`], a one-by-one
    /// [`StateSpace`](crate::StateSpace), a [`DelayedSystem`](crate::delay::DelayedSystem) with its
    /// exact delays) on the grid [`freq::frequency_grid`](crate::freq::frequency_grid) picks
    /// for it (every pole and zero resolved).
    ///
    /// The grid is widened, at its density, to a decade beyond the loop's gain and phase
    /// crossovers ([`freq::stability_margins`](crate::freq::stability_margins)) so that
    /// [`margins`](BodePlot::margins) can mark them.
    pub fn system<M: FrequencyDomain + ?Sized>(
        self,
        label: impl Into<String>,
        sys: &M,
    ) -> BodePlot {
        let mut w = match frequency_grid(sys) {
            Ok(w) => w,
            Err(e) => return self.fail(e),
        };
        if let (Ok(m), Some(&lo), Some(&hi)) = (stability_margins(sys), w.first(), w.last()) {
            let crossings = [m.gain_crossover, m.phase_crossover];
            let finite = crossings.iter().filter(|w| w.is_finite() && **w > 0.0);
            let want_lo = finite.clone().fold(lo, |a, &w| a.min(w / 10.0));
            let want_hi = finite.fold(hi, |a, &w| a.max(w * 10.0));
            // points per decade of the automatic grid
            let density = (w.len().max(2) - 1) as f64 / (hi / lo).log10().max(1e-3);
            let points = |a: f64, b: f64| ((b / a).log10() * density).ceil() as usize;
            if want_lo < lo {
                let mut below = crate::analysis::log_points(
                    want_lo.log10(),
                    lo.log10(),
                    points(want_lo, lo) + 1,
                );
                below.pop();
                below.extend_from_slice(&w);
                w = below;
            }
            if want_hi > hi {
                let above = crate::analysis::log_points(
                    hi.log10(),
                    want_hi.log10(),
                    points(hi, want_hi) + 1,
                );
                w.extend(above.into_iter().skip(1));
            }
        }
        self.system_on(label, sys, &w)
    }

    /// Adds a SISO model at the frequencies `w` (rad/s).
    pub fn system_on<M: FrequencyDomain + ?Sized>(
        self,
        label: impl Into<String>,
        sys: &M,
        w: &[f64],
    ) -> BodePlot {
        let label = label.into();
        match bode(sys, w) {
            Ok(b) if (b.n_outputs(), b.n_inputs()) != (1, 1) => {
                self.fail(Error::DimensionMismatch {
                    what: format!(
                        "Bode plot of `{label}` (one input and one output: pick a channel)"
                    ),
                    expected: (1, 1),
                    found: (b.n_outputs(), b.n_inputs()),
                })
            }
            Ok(b) => match b.channel(0, 0) {
                Ok(ch) => self.add(label, ch),
                Err(e) => self.fail(e),
            },
            Err(e) => self.fail(e),
        }
    }

    fn fail(mut self, e: Error) -> BodePlot {
        self.frame.fail(e);
        self
    }

    /// Marks the margins of the system added last (from
    /// [`freq::stability_margins`](crate::freq::stability_margins) or a [`MarginMarks`]): the
    /// gain margin as a segment from the magnitude at `ω_pc` up to 0 dB, the phase margin as a
    /// segment from −180° (on the phase curve's branch) to the phase at `ω_gc`, each with its
    /// value.
    pub fn margins(mut self, m: impl Into<MarginMarks>) -> BodePlot {
        let m = m.into();
        match self.systems.len() {
            0 => {
                self.frame.fail(Error::Invalid {
                    what: "Bode plot: margins marked before any system was added".into(),
                });
            }
            n => self.margins.push((n - 1, m)),
        }
        self
    }

    /// A note printed under the plot.
    pub fn caption(mut self, text: impl Into<String>) -> BodePlot {
        self.frame.set_caption(text.into());
        self
    }

    /// The picture's size in pixels (default 900 × 720).
    pub fn size(mut self, width: u32, height: u32) -> BodePlot {
        self.frame.set_size(width, height, MIN_HEIGHT_TWO_PANELS);
        self
    }

    fn figure(&self) -> Result<Figure> {
        self.frame
            .check(self.systems.is_empty(), "Bode plot", "no systems")?;
        let w_axis = || Axis::new("frequency ω (rad/s)", Scale::Log, 0.0);
        let mut mag = Panel::new(
            w_axis(),
            Axis::new("magnitude |G(jω)| (dB)", Scale::Linear, 0.05),
        );
        mag.x.tick_labels = false;
        let mut phase = Panel::new(
            w_axis(),
            Axis::new("phase arg G(jω) (°)", Scale::Degrees, 0.05),
        );
        phase.legend = false;
        let n = self.systems.len();
        for (k, (label, b)) in self.systems.iter().enumerate() {
            let curve = |values: &[f64], label: Option<String>| Curve {
                label,
                points: b.w.iter().copied().zip(values.iter().copied()).collect(),
                style: LineStyle::nth(k),
                marker_phase: k as f64 / n as f64,
            };
            mag.curves.push(curve(&b.magnitude_db, Some(label.clone())));
            phase.curves.push(curve(&b.phase_deg, None));
        }
        for &(k, m) in &self.margins {
            mark_margins(&self.systems[k].1, m, Colour::nth(k), &mut mag, &mut phase);
        }
        Ok(self.frame.figure(vec![mag, phase], SIZE_TWO_PANELS, None))
    }

    /// The plot as an SVG document.
    ///
    /// # Errors
    /// [`Error::Empty`] without systems; [`Error::DimensionMismatch`] for Bode data whose
    /// magnitude or phase has not one value per frequency; [`Error::Invalid`] for margins
    /// given before a system.
    pub fn to_svg(&self) -> Result<String> {
        self.figure()?.to_svg()
    }

    /// Writes the plot as an SVG file; returns the path written.
    ///
    /// # Errors
    /// As [`to_svg`](BodePlot::to_svg); [`Error::Io`] if the file cannot be written.
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<PathBuf> {
        write_svg(&self.to_svg()?, path.as_ref())
    }
}

/// The value of Bode data at `w`, interpolated linearly in log ω.
fn at(b: &Bode, values: &[f64], w: f64) -> f64 {
    let lw: Vec<f64> = b.w.iter().map(|w| w.log10()).collect();
    interpolate(&lw, values, w.log10())
}

fn mark_margins(b: &Bode, m: MarginMarks, colour: Colour, mag: &mut Panel, phase: &mut Panel) {
    let gm_db = 20.0 * m.gain_margin.log10();
    if gm_db.is_finite() && m.phase_crossover > 0.0 && m.phase_crossover.is_finite() {
        let w = m.phase_crossover;
        let y = at(b, &b.magnitude_db, w);
        if y.is_finite() {
            mag.marks.push(Mark::Segment {
                from: (w, y),
                to: (w, y + gm_db),
                colour,
                text: format!("GM = {:.3} dB at ω = {:.3} rad/s", number(gm_db), number(w)),
            });
            mag.marks.push(Mark::HLine {
                y: y + gm_db,
                text: "0 dB".into(),
            });
        }
    }
    if m.phase_margin.is_finite() && m.gain_crossover > 0.0 && m.gain_crossover.is_finite() {
        let w = m.gain_crossover;
        let y = at(b, &b.phase_deg, w);
        if y.is_finite() {
            phase.marks.push(Mark::Segment {
                from: (w, y - m.phase_margin),
                to: (w, y),
                colour,
                text: format!(
                    "PM = {:.3}° at ω = {:.3} rad/s",
                    number(m.phase_margin),
                    number(w)
                ),
            });
            phase.marks.push(Mark::HLine {
                y: y - m.phase_margin,
                text: format!("{:.4}°", number(y - m.phase_margin)),
            });
        }
    }
}
