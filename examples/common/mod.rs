//! Shared helpers of the examples: where output goes, fast mode, and SVG line plots.
#![allow(dead_code)]

use std::path::PathBuf;

use plotters::prelude::*;

/// True when `DYNSYS_FAST` is set (CI runs the examples with short settings).
pub fn fast() -> bool {
    std::env::var_os("DYNSYS_FAST").is_some()
}

/// The folder an example writes into: `$DYNSYS_OUT/<name>` or `<temp dir>/dynsys/<name>`.
/// Created if needed; never inside the source tree unless DYNSYS_OUT points there.
pub fn out_dir(name: &str) -> PathBuf {
    let base = std::env::var_os("DYNSYS_OUT")
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("dynsys"));
    let dir = base.join(name);
    std::fs::create_dir_all(&dir).expect("cannot create the example's output folder");
    dir
}

/// Distinct, readable line colours (blue, vermilion, green, black, purple, orange, sky, grey).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 90, 181),
    RGBColor(213, 94, 0),
    RGBColor(0, 140, 70),
    RGBColor(0, 0, 0),
    RGBColor(150, 60, 170),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
];

/// One curve of a plot.
pub struct Series<'a> {
    /// Legend text.
    pub label: String,
    /// x values.
    pub x: &'a [f64],
    /// y values.
    pub y: &'a [f64],
}

impl<'a> Series<'a> {
    /// A curve with a legend label.
    pub fn new(label: impl Into<String>, x: &'a [f64], y: &'a [f64]) -> Series<'a> {
        Series {
            label: label.into(),
            x,
            y,
        }
    }
}

/// Draws the curves into an SVG file with a title, axis labels (with units) and a legend.
/// Returns the path written.
pub fn plot(
    dir: &std::path::Path,
    file: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<PathBuf, Box<dyn std::error::Error>> {
    let path = dir.join(file);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series {
        for (&x, &y) in s.x.iter().zip(s.y) {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if x0.partial_cmp(&x1) != Some(std::cmp::Ordering::Less) {
        x1 = x0 + 1.0;
    }
    if y0.partial_cmp(&y1) != Some(std::cmp::Ordering::Less) {
        y0 -= 0.5;
        y1 += 0.5;
    }
    let pad = 0.05 * (y1 - y0);
    let (y0, y1) = (y0 - pad, y1 + pad);
    draw(&path, title, x_label, y_label, series, (x0, x1, y0, y1))?;
    Ok(path)
}

fn draw(
    path: &std::path::Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 14))
        .draw()?;
    for (k, s) in series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()].to_rgba();
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(s.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(&x, &y)| (x, y))
                .collect();
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))?
            .label(s.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()?;
    root.present()?;
    Ok(())
}

/// Keeps at most `max` evenly spaced samples of a signal (plots need no more).
pub fn thin(x: &[f64], max: usize) -> Vec<f64> {
    if x.len() <= max || max < 2 {
        return x.to_vec();
    }
    let step = (x.len() - 1) as f64 / (max - 1) as f64;
    (0..max)
        .map(|k| x[((k as f64 * step).round() as usize).min(x.len() - 1)])
        .collect()
}
