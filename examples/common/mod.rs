//! Shared helpers of the examples: where output goes and fast mode. The plots themselves are
//! the library's (`dynsys::plot`, feature `plot`).
#![allow(dead_code)]

use std::path::PathBuf;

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

/// Prints where a picture went.
pub fn wrote(path: &std::path::Path) {
    println!("wrote {}", path.display());
}

/// One curve of a [`plot`]: a legend label and its samples.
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

/// Draws the curves with the library's [`dynsys::plot::Plot`] (its styles, legend placement
/// and ticks) into `dir/file`, with a title and axis labels (with units). Returns the path.
#[cfg(feature = "plot")]
pub fn plot(
    dir: &std::path::Path,
    file: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series<'_>],
) -> Result<PathBuf, dynsys::Error> {
    let mut p = dynsys::plot::Plot::new(title)
        .x_label(x_label)
        .y_label(y_label);
    for s in series {
        p = p.line(s.label.clone(), s.x, s.y);
    }
    p.save_svg(dir.join(file))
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

/// The pictures side by side, `columns` to a row, as one SVG document (each picture nested at
/// its place, at its own size; a row as high as its highest picture).
pub fn svg_grid(pictures: &[&String], columns: usize) -> String {
    let size = |svg: &str| -> (f64, f64) {
        let attr = |name: &str| {
            let key = format!("{name}=\"");
            svg.find(&key)
                .and_then(|i| {
                    let rest = &svg[i + key.len()..];
                    rest[..rest.find('"')?].trim_end_matches("px").parse().ok()
                })
                .unwrap_or(600.0)
        };
        (attr("width"), attr("height"))
    };
    let columns = columns.max(1);
    let (mut body, mut y, mut width) = (String::new(), 0.0f64, 0.0f64);
    for row in pictures.chunks(columns) {
        let (mut x, mut height) = (0.0f64, 0.0f64);
        for svg in row {
            let (w, h) = size(svg);
            // the nested document without its XML declaration, placed at (x, y)
            let start = svg.find("<svg").unwrap_or(0);
            let nested = svg[start..].replacen("<svg", &format!("<svg x=\"{x}\" y=\"{y}\""), 1);
            body.push_str(&nested);
            body.push('\n');
            x += w;
            height = height.max(h);
        }
        width = width.max(x);
        y += height;
    }
    format!(
        "<svg width=\"{width}\" height=\"{y}\" viewBox=\"0 0 {width} {y}\" \
         xmlns=\"http://www.w3.org/2000/svg\">\n<rect width=\"100%\" height=\"100%\" \
         fill=\"white\"/>\n{body}</svg>\n"
    )
}
