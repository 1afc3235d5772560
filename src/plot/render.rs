//! The one renderer behind every plot: a figure of stacked panels (title, panels sharing the
//! width, a caption) drawn into an SVG string with plotters.
//!
//! plotters draws the frame, the grid and the tick labels (ticks chosen by [`super::axis`]);
//! curves, markers, marks and the legend are drawn here in pixels after clipping to the plot
//! area, so that the legend can be placed where no curve and no mark passes — tried at the
//! corners and edge midpoints of the first panel, else outside, right of the panels.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{Axis, Ticks, ticks};
use super::draw::{
    Area, CAPTION_PX, FONT, Keyed, LABEL_PX, LEGEND_GAP_PX, LEGEND_LINE_PX, LEGEND_PX,
    LEGEND_SAMPLE_PX, TITLE_PX, draw_error, draw_legend, marker, marker_box, px, stroke,
    text_width, thin, wrap,
};
use super::geometry::{Rect, along, clip_polyline, finite_runs};
use super::style::{Colour, Dash, LineStyle, MARKER_SPACING, Marker};
use crate::error::Result;

/// A curve of a panel.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Curve {
    /// Legend text; `None` keeps the curve out of the legend.
    pub label: Option<String>,
    /// Data points (data units; non-finite values leave gaps).
    pub points: Vec<(f64, f64)>,
    pub style: LineStyle,
    /// Where along the line the first marker sits, as a fraction of [`MARKER_SPACING`].
    pub marker_phase: f64,
}

/// Something marked on a panel besides its curves.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Mark {
    /// A vertical line at `x` across the panel, with a note at its top.
    VLine { x: f64, text: String },
    /// A horizontal line at `y` across the panel, with a note at its right end.
    HLine { y: f64, text: String },
    /// A marker at a point, with a note beside it.
    Point {
        at: (f64, f64),
        marker: Marker,
        colour: Colour,
        text: String,
    },
    /// A segment between two points, with a note beside its middle.
    Segment {
        from: (f64, f64),
        to: (f64, f64),
        colour: Colour,
        text: String,
    },
}

/// One panel: axes, curves, marks, and whether the figure's legend lists its curves.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Panel {
    pub x: Axis,
    pub y: Axis,
    pub curves: Vec<Curve>,
    pub marks: Vec<Mark>,
    pub legend: bool,
    /// Share of the figure's height.
    pub weight: f64,
}

impl Panel {
    pub fn new(x: Axis, y: Axis) -> Panel {
        Panel {
            x,
            y,
            curves: Vec::new(),
            marks: Vec::new(),
            legend: true,
            weight: 1.0,
        }
    }

    /// Data bounds (data units) of the curves and marks along one axis.
    fn bounds(&self, pick: impl Fn((f64, f64)) -> f64, axis: &Axis) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let mut take = |v: f64| {
            if axis.to_plot(v).is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        };
        for c in &self.curves {
            for &p in &c.points {
                if p.0.is_finite() && p.1.is_finite() {
                    take(pick(p));
                }
            }
        }
        for m in &self.marks {
            match m {
                Mark::Point { at, .. } => take(pick(*at)),
                Mark::Segment { from, to, .. } => {
                    take(pick(*from));
                    take(pick(*to));
                }
                Mark::VLine { .. } | Mark::HLine { .. } => {}
            }
        }
        (lo, hi)
    }
}

/// A whole picture.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Figure {
    pub title: String,
    pub caption: Option<String>,
    pub size: (u32, u32),
    pub panels: Vec<Panel>,
}

/// Where the curves, markers and marks of a panel went, in pixels (the legend avoids them).
#[derive(Default)]
struct Drawn {
    lines: Vec<Vec<(f64, f64)>>,
    boxes: Vec<Rect>,
    /// The plot area.
    area: Option<Rect>,
}

impl Figure {
    /// The figure as an SVG document.
    pub fn to_svg(&self) -> Result<String> {
        match self.render(false)? {
            Some(svg) => Ok(svg),
            // no free place inside the first panel: the legend goes right of the panels
            None => Ok(self.render(true)?.unwrap_or_default()),
        }
    }

    fn legend_entries(&self) -> Vec<(String, LineStyle)> {
        self.panels
            .iter()
            .filter(|p| p.legend)
            .flat_map(|p| &p.curves)
            .filter_map(|c| c.label.clone().map(|l| (l, c.style)))
            .collect()
    }

    fn legend_size(&self) -> (f64, f64) {
        let entries = self.legend_entries();
        let w = entries
            .iter()
            .map(|(l, _)| text_width(l, LEGEND_PX))
            .fold(0.0, f64::max);
        (
            w + LEGEND_SAMPLE_PX as f64 + 24.0,
            entries.len() as f64 * LEGEND_LINE_PX as f64 + 10.0,
        )
    }

    /// Renders; `None` if the legend should go outside but `outside` is false.
    fn render(&self, outside: bool) -> Result<Option<String>> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, self.size).into_drawing_area();
            root.fill(&WHITE).map_err(draw_error)?;
            let body = root
                .titled(&self.title, (FONT, TITLE_PX))
                .map_err(draw_error)?;
            let (w, h) = body.dim_in_pixel();
            let caption_lines = self
                .caption
                .as_deref()
                .map(|c| wrap(c, w as f64 - 40.0, CAPTION_PX))
                .unwrap_or_default();
            let caption_h = caption_lines.len() as u32 * (CAPTION_PX + 5)
                + if caption_lines.is_empty() { 0 } else { 8 };
            let (panels_area, caption_area) = body.split_vertically(h.saturating_sub(caption_h));
            let entries = self.legend_entries();
            let (lw, lh) = self.legend_size();
            let (panels_area, legend_strip) = if outside && !entries.is_empty() {
                let strip = (lw + 2.0 * LEGEND_GAP_PX) as u32;
                let (a, b) = panels_area.split_horizontally(w.saturating_sub(strip));
                (a, Some(b))
            } else {
                (panels_area, None)
            };
            let total: f64 = self.panels.iter().map(|p| p.weight).sum();
            let (_, ph) = panels_area.dim_in_pixel();
            let mut rest = panels_area;
            let mut first_drawn = None;
            let layouts: Vec<Layout> = self.panels.iter().map(Panel::layout).collect();
            let y_area = (layouts.iter().map(y_labels_width).fold(0.0, f64::max) + 40.0) as u32;
            for (k, (panel, layout)) in self.panels.iter().zip(layouts).enumerate() {
                let area = if k + 1 == self.panels.len() {
                    rest.clone()
                } else {
                    let hk = (ph as f64 * panel.weight / total).round() as u32;
                    let (a, b) = rest.split_vertically(hk);
                    rest = b;
                    a
                };
                let drawn = draw_panel(&root, &area, panel, layout, y_area)?;
                if k == 0 {
                    first_drawn = Some(drawn);
                }
            }
            if !entries.is_empty() {
                let drawn = first_drawn.unwrap_or_default();
                let at = match legend_strip {
                    Some(strip) => {
                        let (x, _) = strip.get_base_pixel();
                        let top = drawn.area.map_or(0.0, |a| a.y0);
                        Some((x as f64 + LEGEND_GAP_PX, top))
                    }
                    None => free_place(&drawn, lw, lh),
                };
                let Some(at) = at else {
                    return Ok(None);
                };
                draw_legend(&root, at, (lw, lh), &entries)?;
            }
            let (cx, cy) = caption_area.get_base_pixel();
            for (i, line) in caption_lines.iter().enumerate() {
                root.draw(&Text::new(
                    line.clone(),
                    (cx + 20, cy + 4 + i as i32 * (CAPTION_PX as i32 + 5)),
                    (FONT, CAPTION_PX).into_font().color(&RGBColor(60, 60, 60)),
                ))
                .map_err(draw_error)?;
            }
            root.present().map_err(draw_error)?;
        }
        Ok(Some(svg))
    }
}

/// The first legend position (top-left corner, pixels) at a corner or edge midpoint of the
/// plot area that no curve, marker or mark passes through.
fn free_place(drawn: &Drawn, w: f64, h: f64) -> Option<(f64, f64)> {
    let a = drawn.area?;
    let g = LEGEND_GAP_PX + 4.0;
    let (left, right) = (a.x0 + g, a.x1 - g - w);
    let (top, bottom) = (a.y0 + g, a.y1 - g - h);
    let (mid_x, mid_y) = (0.5 * (a.x0 + a.x1 - w), 0.5 * (a.y0 + a.y1 - h));
    let candidates = [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (mid_x, top),
        (mid_x, bottom),
        (right, mid_y),
        (left, mid_y),
    ];
    candidates.into_iter().find(|&(x, y)| {
        if x < a.x0 || y < a.y0 {
            return false;
        }
        let r = Rect {
            x0: x,
            x1: x + w,
            y0: y,
            y1: y + h,
        }
        .grown(LEGEND_GAP_PX);
        !drawn.lines.iter().any(|l| r.hit_by(l))
            && !drawn
                .boxes
                .iter()
                .any(|b| b.x0 <= r.x1 && b.x1 >= r.x0 && b.y0 <= r.y1 && b.y1 >= r.y0)
    })
}

/// The box a note's text takes when anchored at `at` in the position `pos`.
fn note_box(text: &str, at: (f64, f64), pos: Pos) -> Rect {
    let w = text_width(text, LABEL_PX);
    let h = LABEL_PX as f64 + 2.0;
    let x0 = match pos.h_pos {
        HPos::Left => at.0,
        HPos::Center => at.0 - 0.5 * w,
        HPos::Right => at.0 - w,
    };
    let y0 = match pos.v_pos {
        VPos::Top => at.1,
        VPos::Center => at.1 - 0.5 * h,
        VPos::Bottom => at.1 - h,
    };
    Rect {
        x0,
        x1: x0 + w,
        y0,
        y1: y0 + h,
    }
}

fn note(root: &Area, text: &str, at: (f64, f64), pos: Pos, drawn: &mut Drawn) -> Result<()> {
    if text.is_empty() {
        return Ok(());
    }
    drawn.boxes.push(note_box(text, at, pos));
    let style = (FONT, LABEL_PX)
        .into_font()
        .color(&RGBColor(40, 40, 40))
        .pos(pos);
    root.draw(&Text::new(text.to_string(), px(at), style))
        .map_err(draw_error)
}

/// A panel's plotting ranges and ticks.
struct Layout {
    x: (f64, f64),
    y: (f64, f64),
    xt: Ticks,
    yt: Ticks,
}

impl Panel {
    fn layout(&self) -> Layout {
        let (xlo, xhi) = self.bounds(|p| p.0, &self.x);
        let (ylo, yhi) = self.bounds(|p| p.1, &self.y);
        let x = self.x.resolve(xlo, xhi);
        let y = self.y.resolve(ylo, yhi);
        Layout {
            xt: ticks(self.x.scale, x.0, x.1, 8),
            yt: ticks(self.y.scale, y.0, y.1, 6),
            x,
            y,
        }
    }
}

/// Width of the y tick labels of a layout, pixels.
fn y_labels_width(l: &Layout) -> f64 {
    l.yt.bold
        .iter()
        .map(|(_, t)| text_width(t, LABEL_PX))
        .fold(0.0, f64::max)
}

/// Draws one panel into `area` (frame, grid, ticks by plotters; the rest in pixels on
/// `root`); `y_area` is the width of the y label area, the same for every panel so that
/// stacked panels align.
fn draw_panel(
    root: &Area,
    area: &Area,
    panel: &Panel,
    layout: Layout,
    y_area: u32,
) -> Result<Drawn> {
    let Layout {
        x: (x0, x1),
        y: (y0, y1),
        xt,
        yt,
    } = layout;
    let x_area = if panel.x.tick_labels { 48 } else { 10 };
    let mut chart = ChartBuilder::on(area)
        .margin_top(10)
        .margin_bottom(6)
        .margin_left(10)
        .margin_right(24)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(
            Keyed {
                lo: x0,
                hi: x1,
                ticks: xt.clone(),
            },
            Keyed {
                lo: y0,
                hi: y1,
                ticks: yt.clone(),
            },
        )
        .map_err(draw_error)?;
    let fx = |v: &f64| xt.label(*v, x1 - x0);
    let fy = |v: &f64| yt.label(*v, y1 - y0);
    let hide = |_: &f64| String::new();
    let mut mesh = chart.configure_mesh();
    mesh.y_desc(panel.y.label.clone())
        .y_label_formatter(&fy)
        .label_style((FONT, LABEL_PX))
        .axis_desc_style((FONT, LABEL_PX + 1))
        .bold_line_style(RGBColor(200, 200, 200))
        .light_line_style(RGBColor(236, 236, 236));
    if panel.x.tick_labels {
        mesh.x_desc(panel.x.label.clone()).x_label_formatter(&fx);
    } else {
        mesh.x_label_formatter(&hide);
    }
    mesh.draw().map_err(draw_error)?;

    let (px_x, px_y) = chart.plotting_area().get_pixel_range();
    let area_px = Rect {
        x0: px_x.start as f64,
        x1: px_x.end as f64,
        y0: px_y.start as f64,
        y1: px_y.end as f64,
    };
    // plotting coordinates -> pixels, as plotters maps them (y grows downwards)
    let to_px = |(x, y): (f64, f64)| {
        (
            area_px.x0 + (x - x0) / (x1 - x0) * (area_px.x1 - area_px.x0),
            area_px.y1 - (y - y0) / (y1 - y0) * (area_px.y1 - area_px.y0),
        )
    };
    let plot_rect = Rect { x0, x1, y0, y1 };
    let mut drawn = Drawn {
        area: Some(area_px),
        ..Drawn::default()
    };
    let to_plot = |p: (f64, f64)| (panel.x.to_plot(p.0), panel.y.to_plot(p.1));

    // where the curves will run (pixels), so that the marks' notes keep off them
    let mut curve_lines: Vec<Vec<(f64, f64)>> = Vec::new();
    for curve in panel.curves.iter().filter(|c| c.style.dash != Dash::None) {
        let pts: Vec<(f64, f64)> = curve.points.iter().map(|&p| to_plot(p)).collect();
        for run in finite_runs(&pts) {
            for part in clip_polyline(&run, &plot_rect) {
                curve_lines.push(part.into_iter().map(to_px).collect());
            }
        }
    }
    let places = Places {
        plot: &plot_rect,
        area: &area_px,
        curves: &curve_lines,
    };
    for m in &panel.marks {
        draw_mark(root, m, &to_plot, &to_px, &places, &mut drawn)?;
    }
    for curve in &panel.curves {
        let pts: Vec<(f64, f64)> = curve.points.iter().map(|&p| to_plot(p)).collect();
        for run in finite_runs(&pts) {
            // markers without a line are points, each drawn where it lies or not at all (a
            // polyline clipped to the frame would put one on the frame)
            let parts = if curve.style.dash == Dash::None {
                run.iter()
                    .filter(|p| plot_rect.contains(**p))
                    .map(|p| vec![*p])
                    .collect()
            } else {
                clip_polyline(&run, &plot_rect)
            };
            for part in parts {
                let line: Vec<(f64, f64)> = thin(part.into_iter().map(to_px));
                stroke(root, &line, &curve.style)?;
                if let Some(m) = curve.style.marker {
                    let spacing = if curve.style.dash == Dash::None {
                        0.0
                    } else {
                        MARKER_SPACING
                    };
                    let spots = if spacing == 0.0 || line.len() == 1 {
                        line.iter().map(|&p| (p, 0.0)).collect()
                    } else {
                        along(&line, spacing, curve.marker_phase * spacing)
                    };
                    for (at, _direction) in spots {
                        marker(root, at, m, curve.style.colour)?;
                        drawn.boxes.push(marker_box(at));
                    }
                }
                drawn.lines.push(line);
            }
        }
    }
    Ok(drawn)
}

/// What a mark's note must keep to and keep off.
struct Places<'a> {
    /// The panel's window in plotting coordinates.
    plot: &'a Rect,
    /// The plot area in pixels.
    area: &'a Rect,
    /// The curves in pixels.
    curves: &'a [Vec<(f64, f64)>],
}

impl Places<'_> {
    /// The first of the candidate note boxes inside the plot area that no curve, note or
    /// marker covers; else the first inside; else the first.
    fn pick(&self, boxes: &[Rect], drawn: &Drawn) -> usize {
        let a = self.area;
        let fits = |r: &Rect| r.x0 >= a.x0 && r.x1 <= a.x1 && r.y0 >= a.y0 && r.y1 <= a.y1;
        let free = |r: &Rect| {
            !self.curves.iter().any(|l| r.hit_by(l))
                && !drawn
                    .boxes
                    .iter()
                    .any(|b| b.x0 < r.x1 && b.x1 > r.x0 && b.y0 < r.y1 && b.y1 > r.y0)
        };
        (0..boxes.len())
            .find(|&i| fits(&boxes[i]) && free(&boxes[i]))
            .or_else(|| (0..boxes.len()).find(|&i| fits(&boxes[i])))
            .unwrap_or(0)
    }
}

fn draw_mark(
    root: &Area,
    m: &Mark,
    to_plot: &impl Fn((f64, f64)) -> (f64, f64),
    to_px: &impl Fn((f64, f64)) -> (f64, f64),
    places: &Places<'_>,
    drawn: &mut Drawn,
) -> Result<()> {
    let (plot_rect, a) = (places.plot, places.area);
    let grey = LineStyle {
        colour: Colour(90, 90, 90),
        dash: Dash::Dashed,
        marker: None,
        width: 1.0,
    };
    match m {
        Mark::VLine { x, text } => {
            let (xp, _) = to_plot((*x, 1.0));
            if !(xp >= plot_rect.x0 && xp <= plot_rect.x1) {
                return Ok(());
            }
            let (xpx, _) = to_px((xp, plot_rect.y0));
            let line = [(xpx, a.y0), (xpx, a.y1)];
            stroke(root, &line, &grey)?;
            // a reference line without a note (the axes of the complex plane) is as a grid
            // line: the legend may cover it
            if !text.is_empty() {
                drawn.lines.push(line.to_vec());
            }
            note(
                root,
                text,
                (xpx + 4.0, a.y0 + 4.0),
                Pos::new(HPos::Left, VPos::Top),
                drawn,
            )
        }
        Mark::HLine { y, text } => {
            let (_, yp) = to_plot((1.0, *y));
            if !(yp >= plot_rect.y0 && yp <= plot_rect.y1) {
                return Ok(());
            }
            let (_, ypx) = to_px((plot_rect.x0, yp));
            let line = [(a.x0, ypx), (a.x1, ypx)];
            stroke(root, &line, &grey)?;
            // a reference line without a note (the axes of the complex plane) is as a grid
            // line: the legend may cover it
            if !text.is_empty() {
                drawn.lines.push(line.to_vec());
            }
            note(
                root,
                text,
                (a.x1 - 4.0, ypx - 3.0),
                Pos::new(HPos::Right, VPos::Bottom),
                drawn,
            )
        }
        Mark::Point {
            at,
            marker: mk,
            colour,
            text,
        } => {
            let p = to_plot(*at);
            if !plot_rect.contains(p) {
                return Ok(());
            }
            let q = to_px(p);
            marker(root, q, *mk, *colour)?;
            // the first of above right, below right, above left, below left that stays in the
            // plot and covers no other note or marker (else the first that stays in the plot)
            let candidates = [
                ((q.0 + 8.0, q.1 - 6.0), Pos::new(HPos::Left, VPos::Bottom)),
                ((q.0 + 8.0, q.1 + 6.0), Pos::new(HPos::Left, VPos::Top)),
                ((q.0 - 8.0, q.1 - 6.0), Pos::new(HPos::Right, VPos::Bottom)),
                ((q.0 - 8.0, q.1 + 6.0), Pos::new(HPos::Right, VPos::Top)),
            ];
            let boxes = candidates.map(|(at, pos)| note_box(text, at, pos));
            let (at, pos) = candidates[places.pick(&boxes, drawn)];
            drawn.boxes.push(marker_box(q));
            note(root, text, at, pos, drawn)
        }
        Mark::Segment {
            from,
            to,
            colour,
            text,
        } => {
            let seg = [to_plot(*from), to_plot(*to)];
            let style = LineStyle {
                colour: *colour,
                dash: Dash::Solid,
                marker: None,
                width: 2.0,
            };
            for part in clip_polyline(&seg, plot_rect) {
                let line: Vec<(f64, f64)> = part.into_iter().map(to_px).collect();
                stroke(root, &line, &style)?;
                let mid = (
                    0.5 * (line[0].0 + line[line.len() - 1].0),
                    0.5 * (line[0].1 + line[line.len() - 1].1),
                );
                drawn.lines.push(line);
                // right of the segment's middle, else left of it: where no curve passes
                let candidates = [
                    ((mid.0 + 6.0, mid.1), Pos::new(HPos::Left, VPos::Center)),
                    ((mid.0 - 6.0, mid.1), Pos::new(HPos::Right, VPos::Center)),
                ];
                let boxes = candidates.map(|(at, pos)| note_box(text, at, pos));
                let (at, pos) = candidates[places.pick(&boxes, drawn)];
                note(root, text, at, pos, drawn)?;
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::axis::Scale;

    fn area() -> Drawn {
        Drawn {
            area: Some(Rect {
                x0: 100.0,
                x1: 900.0,
                y0: 50.0,
                y1: 450.0,
            }),
            ..Drawn::default()
        }
    }

    #[test]
    fn the_legend_goes_where_no_curve_passes() {
        let mut d = area();
        assert_eq!(
            free_place(&d, 200.0, 60.0),
            Some((900.0 - 10.0 - 200.0, 60.0))
        );
        // a curve across the top: the legend goes to a lower corner
        d.lines.push(vec![(100.0, 80.0), (900.0, 80.0)]);
        let (_, y) = free_place(&d, 200.0, 60.0).unwrap();
        assert!(y > 300.0, "{y}");
        // a mark's note in the lower right: lower left
        d.boxes.push(Rect {
            x0: 850.0,
            x1: 890.0,
            y0: 420.0,
            y1: 440.0,
        });
        assert_eq!(
            free_place(&d, 200.0, 60.0),
            Some((110.0, 450.0 - 10.0 - 60.0))
        );
        // a zigzag through the whole area: no place inside
        d.lines.push(
            (0..=40)
                .map(|k| {
                    (
                        100.0 + 20.0 * k as f64,
                        if k % 2 == 0 { 50.0 } else { 450.0 },
                    )
                })
                .collect(),
        );
        assert_eq!(free_place(&d, 200.0, 60.0), None);
    }

    #[test]
    fn a_legend_without_room_goes_right_of_the_panel() {
        let x: Vec<f64> = (0..=400).map(|k| k as f64).collect();
        let points: Vec<(f64, f64)> = x
            .iter()
            .map(|&x| (x, if (x as i64) % 8 < 4 { 0.0 } else { 1.0 }))
            .collect();
        let mut panel = Panel::new(
            Axis::new("x", Scale::Linear, 0.0),
            Axis::new("y", Scale::Linear, 0.0),
        );
        panel.curves.push(Curve {
            label: Some("square wave".into()),
            points,
            style: LineStyle::nth(0),
            marker_phase: 0.0,
        });
        let fig = Figure {
            title: "full".into(),
            caption: None,
            size: (900, 540),
            panels: vec![panel],
        };
        assert_eq!(fig.render(false).unwrap(), None);
        let svg = fig.to_svg().unwrap();
        let at = svg
            .find(">\nsquare wave")
            .or_else(|| svg.find(">square wave"))
            .unwrap();
        let tag = &svg[svg[..at].rfind("<text").unwrap()..at];
        let x: f64 = tag
            .split("x=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let (lw, _) = fig.legend_size();
        assert!(
            x > 900.0 - lw - 2.0 * LEGEND_GAP_PX,
            "legend text at x = {x}"
        );
    }
}
