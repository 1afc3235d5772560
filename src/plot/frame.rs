//! What every plot builder holds besides its data — the title, the caption, the picture's
//! size and the first error met while building — and the steps every plot ends with: the
//! checks before drawing, the [`Figure`], the SVG file.

use std::path::{Path, PathBuf};

use super::render::{Figure, Panel};
use crate::error::{Error, Result};

/// Default size of a picture, pixels.
pub(crate) const SIZE: (u32, u32) = (900, 540);
/// Default size with a second panel below the first.
pub(crate) const SIZE_TWO_PANELS: (u32, u32) = (900, 720);
/// Smallest width a builder's `size` accepts, pixels: room for the axis labels and ticks.
const MIN_WIDTH: u32 = 200;
/// Smallest height a builder's `size` accepts for one panel, pixels.
pub(crate) const MIN_HEIGHT: u32 = 150;
/// Smallest height a builder's `size` accepts for two panels, pixels.
pub(crate) const MIN_HEIGHT_TWO_PANELS: u32 = 200;

/// The title, caption, size and first error of a plot builder.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Frame {
    title: String,
    caption: Option<String>,
    size: Option<(u32, u32)>,
    error: Option<Error>,
}

impl Frame {
    /// A frame with a title, no caption, the default size and no error.
    pub(crate) fn new(title: impl Into<String>) -> Frame {
        Frame {
            title: title.into(),
            caption: None,
            size: None,
            error: None,
        }
    }

    /// Keeps `e` unless an error was met before (a builder reports the first one).
    pub(crate) fn fail(&mut self, e: Error) {
        self.error.get_or_insert(e);
    }

    /// The note printed under the plot.
    pub(crate) fn set_caption(&mut self, text: String) {
        self.caption = Some(text);
    }

    /// The picture's size in pixels, at least [`MIN_WIDTH`] × `min_height`.
    pub(crate) fn set_size(&mut self, width: u32, height: u32, min_height: u32) {
        self.size = Some((width.max(MIN_WIDTH), height.max(min_height)));
    }

    /// The error met while building, else [`Error::Empty`] when the plot has nothing to draw
    /// (`empty`): "`{kind}` `{title}` (`{lacking}`)".
    pub(crate) fn check(&self, empty: bool, kind: &str, lacking: &str) -> Result<()> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        if empty {
            return Err(Error::Empty {
                what: format!("{kind} `{}` ({lacking})", self.title),
            });
        }
        Ok(())
    }

    /// The figure of `panels`: the caption given, else `default_caption`; the size given, else
    /// `default_size`.
    pub(crate) fn figure(
        &self,
        panels: Vec<Panel>,
        default_size: (u32, u32),
        default_caption: Option<&str>,
    ) -> Figure {
        Figure {
            title: self.title.clone(),
            caption: self
                .caption
                .clone()
                .or_else(|| default_caption.map(str::to_owned)),
            size: self.size.unwrap_or(default_size),
            panels,
        }
    }
}

/// Checks a range for an axis (finite, `lo < hi`, positive on a log axis).
pub(crate) fn check_range(what: &str, lo: f64, hi: f64, log: bool) -> Option<Error> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) || (log && lo <= 0.0) {
        return Some(Error::Invalid {
            what: format!(
                "{what} range {lo} .. {hi}: needs finite ends with lo < hi{}",
                if log { ", lo > 0 on a log axis" } else { "" }
            ),
        });
    }
    None
}

/// Writes an SVG document to `path`; returns the path written.
pub(crate) fn write_svg(svg: &str, path: &Path) -> Result<PathBuf> {
    std::fs::write(path, svg).map_err(|e| Error::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    Ok(path.to_path_buf())
}
