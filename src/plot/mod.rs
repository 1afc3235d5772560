//! Plots as SVG (feature `plot`): time responses, Bode, Nyquist, pole-zero maps, root loci.
//!
//! | python-control | dynsys | what it draws |
//! |---|---|---|
//! | `step_response(sys).plot()`, `time_response_plot` | [`Response::plot`](crate::sim::Response::plot), [`Plot`] | a [`Response`](crate::sim::Response)'s signals, or any curves |
//! | `bode_plot` | [`BodePlot`] | [`freq::bode`](crate::freq::bode) on [`freq::frequency_grid`](crate::freq::frequency_grid), margins from [`freq::stability_margins`](crate::freq::stability_margins) |
//! | `nyquist_plot` | [`NyquistPlot`] | [`freq::nyquist`](crate::freq::nyquist)'s contour, with its count |
//! | `pzmap`, `pole_zero_plot` | [`PoleZeroMap`] | poles and zeros of a transfer function, state-space model or [`Zpk`](crate::structure::Zpk) |
//! | `root_locus_plot` | [`RootLocusPlot`] | [`freq::root_locus`](crate::freq::root_locus): branches, breakaway points, critical gains |
//!
//! Each frequency-domain plot takes any SISO model the analysis takes
//! ([`TransferFunction`](crate::TransferFunction), [`StateSpace`](crate::StateSpace),
//! [`DelayedSystem`](crate::delay::DelayedSystem) where the analysis allows delays) through its
//! `system` method, or the analysis's result itself (`add`, `nyquist`, `locus`).
//!
//! Every plot is a builder: add curves, label the axes with their units, then
//! [`save_svg`](Plot::save_svg) (or [`to_svg`](Plot::to_svg) for the document as a string).
//! The defaults are made to be read:
//! - **series stay distinguishable** where they overlap: each has its own colour *and* dash
//!   pattern (markers too from the fourth on), only the first is solid ([`LineStyle::nth`]);
//! - **the legend covers no data**: it goes to the first corner or edge midpoint of the plot
//!   that no curve or mark passes through, else outside, right of the plot;
//! - **clean ticks**: round values labelled `150`, `0.25`, `1e-5` — never `150.0` or `-0.0`;
//! - **a difference panel** on request ([`Plot::difference`]): each curve minus a reference,
//!   the difference that matters when curves coincide to the eye;
//! - **a caption** ([`Plot::caption`]) for what the picture is meant to show.
//!
//! SVG only: PNG would need a font rasteriser (a font file to ship, or a native font library
//! through plotters' `ttf` feature); SVG opens in any browser and converts with
//! `rsvg-convert`.

mod axis;
mod bode;
mod draw;
mod frame;
mod geometry;
mod line;
mod locus;
mod nyquist;
mod pzmap;
mod render;
mod style;

pub use bode::{BodePlot, MarginMarks};
pub use line::{Plot, Signal};
pub use locus::RootLocusPlot;
pub use nyquist::NyquistPlot;
pub use pzmap::PoleZeroMap;
pub use style::{Colour, Dash, LineStyle, MARKER_SPACING, Marker};
