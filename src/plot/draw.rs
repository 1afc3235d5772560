//! Drawing primitives of the renderer, in pixels: strokes in a style's dash pattern, markers,
//! the legend box, text metrics for layout (SVG has none), and the axis type handed to
//! plotters (a linear map with the ticks of [`super::axis`]).

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::Ticks;
use super::geometry::Rect;
use super::style::{Colour, Dash, LineStyle, MARKER_SIZE, Marker};
use crate::error::{Error, Result};

/// The drawing area of a figure (pixels, origin top left).
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

pub(crate) const FONT: &str = "sans-serif";
pub(crate) const TITLE_PX: u32 = 20;
pub(crate) const LABEL_PX: u32 = 14;
pub(crate) const LEGEND_PX: u32 = 14;
pub(crate) const CAPTION_PX: u32 = 14;
/// Average width of a character of the sans-serif font, as a fraction of its size (for
/// laying out legends and captions: SVG has no text metrics).
pub(crate) const CHAR_WIDTH: f64 = 0.56;
pub(crate) const LEGEND_LINE_PX: i32 = 20;
pub(crate) const LEGEND_SAMPLE_PX: i32 = 40;
/// Gap kept between the legend and any curve, and between the legend and the frame.
pub(crate) const LEGEND_GAP_PX: f64 = 6.0;

/// An axis for plotters: a linear map of `lo ..= hi` (plotting coordinates) with the ticks
/// of [`super::axis`] as bold and light grid lines.
pub(crate) struct Keyed {
    pub lo: f64,
    pub hi: f64,
    pub ticks: Ticks,
}

impl Keyed {
    /// The pixel of `v` between the pixel ends `limit` (as [`Ranged::map`], unrounded).
    fn pixel(&self, v: f64, limit: (f64, f64)) -> f64 {
        limit.0 + (v - self.lo) / (self.hi - self.lo) * (limit.1 - limit.0)
    }
}

impl Ranged for Keyed {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.pixel(*v, (limit.0 as f64, limit.1 as f64)).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.ticks.light.clone()
        } else {
            self.ticks.positions()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

pub(crate) fn draw_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> Error {
    Error::Io {
        path: "SVG".into(),
        reason: format!("drawing failed: {e}"),
    }
}

pub(crate) fn text_width(text: &str, px: u32) -> f64 {
    text.chars().count() as f64 * CHAR_WIDTH * px as f64
}

/// Lines of at most `width` pixels of text.
pub(crate) fn wrap(text: &str, width: f64, px: u32) -> Vec<String> {
    let max = ((width / (CHAR_WIDTH * px as f64)) as usize).max(10);
    let mut lines = Vec::new();
    for para in text.lines() {
        let mut line = String::new();
        for word in para.split_whitespace() {
            if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > max {
                lines.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        lines.push(line);
    }
    lines
}

pub(crate) fn rgb(c: Colour) -> RGBColor {
    c.rgb()
}

pub(crate) fn px(p: (f64, f64)) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

/// Draws a polyline (pixels) in a style's colour, width and dash pattern.
pub(crate) fn stroke(root: &Area, line: &[(f64, f64)], style: &LineStyle) -> Result<()> {
    if line.len() < 2 || style.dash == Dash::None {
        return Ok(());
    }
    let shape: ShapeStyle = rgb(style.colour).stroke_width(style.width.round().max(1.0) as u32);
    let pts: Vec<(i32, i32)> = line.iter().map(|&p| px(p)).collect();
    match style.dash.pattern() {
        None => root.draw(&PathElement::new(pts, shape)),
        Some((on, off)) => root.draw(&DashedPathElement::new(pts, on as i32, off as i32, shape)),
    }
    .map_err(draw_error)
}

/// Draws a marker centred at `at` (pixels).
pub(crate) fn marker(root: &Area, at: (f64, f64), m: Marker, colour: Colour) -> Result<()> {
    let (x, y) = px(at);
    let s = MARKER_SIZE;
    let c = rgb(colour);
    let line = c.stroke_width(2);
    match m {
        Marker::Circle => root.draw(&Circle::new((x, y), s, line)),
        Marker::Square => root.draw(&Rectangle::new([(x - s, y - s), (x + s, y + s)], line)),
        Marker::Triangle => {
            let pts = vec![(x, y - s - 1), (x - s - 1, y + s), (x + s + 1, y + s)];
            root.draw(&Polygon::new(pts, c.filled()))
        }
        Marker::Cross => {
            root.draw(&PathElement::new(
                vec![(x - s, y - s), (x + s, y + s)],
                line,
            ))
            .map_err(draw_error)?;
            root.draw(&PathElement::new(
                vec![(x - s, y + s), (x + s, y - s)],
                line,
            ))
        }
        Marker::Plus => {
            root.draw(&PathElement::new(
                vec![(x - s - 1, y), (x + s + 1, y)],
                line,
            ))
            .map_err(draw_error)?;
            root.draw(&PathElement::new(
                vec![(x, y - s - 1), (x, y + s + 1)],
                line,
            ))
        }
    }
    .map_err(draw_error)
}

pub(crate) fn marker_box(at: (f64, f64)) -> Rect {
    let s = MARKER_SIZE as f64 + 1.0;
    Rect {
        x0: at.0 - s,
        x1: at.0 + s,
        y0: at.1 - s,
        y1: at.1 + s,
    }
}

/// Drops points less than half a pixel from the last one kept (keeps the last point).
pub(crate) fn thin(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut pending = None;
    for p in points {
        match out.last() {
            Some(q) if (p.0 - q.0).abs() < 0.5 && (p.1 - q.1).abs() < 0.5 => pending = Some(p),
            _ => {
                out.push(p);
                pending = None;
            }
        }
    }
    if let Some(p) = pending {
        out.push(p);
    }
    out
}

/// The legend box with its top-left corner at `at` (pixels): a sample of each style (line,
/// dash pattern and marker) and its label.
pub(crate) fn draw_legend(
    root: &Area,
    at: (f64, f64),
    (w, h): (f64, f64),
    entries: &[(String, LineStyle)],
) -> Result<()> {
    let (x, y) = px(at);
    let (w, h) = (w.round() as i32, h.round() as i32);
    root.draw(&Rectangle::new([(x, y), (x + w, y + h)], WHITE.filled()))
        .map_err(draw_error)?;
    root.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        RGBColor(150, 150, 150).stroke_width(1),
    ))
    .map_err(draw_error)?;
    for (i, (label, style)) in entries.iter().enumerate() {
        let cy = y + 5 + LEGEND_LINE_PX / 2 + i as i32 * LEGEND_LINE_PX;
        let (sx0, sx1) = (x + 8, x + 8 + LEGEND_SAMPLE_PX);
        stroke(
            root,
            &[(sx0 as f64, cy as f64), (sx1 as f64, cy as f64)],
            style,
        )?;
        if let Some(m) = style.marker {
            marker(root, ((sx0 + sx1) as f64 / 2.0, cy as f64), m, style.colour)?;
        }
        let font = (FONT, LEGEND_PX)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        root.draw(&Text::new(label.clone(), (sx1 + 8, cy), font))
            .map_err(draw_error)?;
    }
    Ok(())
}
