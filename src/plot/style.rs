//! How a series looks: colour, dash pattern, marker, width — and the defaults that keep
//! overlapping series apart.
//!
//! The n-th series of a plot gets the n-th [`LineStyle::nth`]: a colour of a palette made for
//! colour-blind readers (Okabe and Ito's, "Color Universal Design", 2002) *and* a dash
//! pattern, and from the fourth series on a marker as well. Only the first series is a solid
//! line; a later one drawn over it lets it show through its gaps, so curves that coincide
//! stay visible (the exact delay under its Padé(8) approximation, the 10° pendulum under the
//! linear one).

use plotters::style::RGBColor;

/// The palette: blue, vermilion, bluish green, black, reddish purple, orange, sky blue, grey.
const PALETTE: [(u8, u8, u8); 8] = [
    (0, 90, 181),
    (213, 94, 0),
    (0, 140, 70),
    (0, 0, 0),
    (170, 60, 150),
    (230, 159, 0),
    (86, 180, 233),
    (120, 120, 120),
];

/// Dash patterns (pixels on, pixels off) of the series after the first.
const DASHES: [Dash; 4] = [
    Dash::Dashed,
    Dash::Dotted,
    Dash::LongDash,
    Dash::DashedShort,
];

/// Markers of the series from the fourth on.
const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Triangle,
    Marker::Square,
    Marker::Cross,
    Marker::Plus,
];

/// A colour, red, green and blue from 0 to 255.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour(pub u8, pub u8, pub u8);

impl Colour {
    /// The `k`-th colour of the palette (cyclic).
    pub fn nth(k: usize) -> Colour {
        let (r, g, b) = PALETTE[k % PALETTE.len()];
        Colour(r, g, b)
    }

    pub(crate) fn rgb(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// A line's dash pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    /// An unbroken line.
    Solid,
    /// Dashes of 10 px, gaps of 6 px.
    Dashed,
    /// Dots: 2 px on, 5 px off.
    Dotted,
    /// Dashes of 20 px, gaps of 6 px.
    LongDash,
    /// Dashes of 5 px, gaps of 4 px.
    DashedShort,
    /// No line, markers only.
    None,
}

impl Dash {
    /// Pixels on and off, `None` for a solid line or none.
    pub(crate) fn pattern(self) -> Option<(u32, u32)> {
        match self {
            Dash::Dashed => Some((10, 6)),
            Dash::Dotted => Some((2, 5)),
            Dash::LongDash => Some((20, 6)),
            Dash::DashedShort => Some((5, 4)),
            Dash::Solid | Dash::None => None,
        }
    }
}

/// A marker drawn along a line (every [`MARKER_SPACING`] pixels) or at a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// An open circle.
    Circle,
    /// A filled triangle.
    Triangle,
    /// An open square.
    Square,
    /// A diagonal cross, `×` (poles).
    Cross,
    /// An upright cross, `+`.
    Plus,
}

/// Pixels of line between two markers of one series; the series of a plot start their
/// markers at different offsets so that markers of coinciding curves do not hide each other.
pub const MARKER_SPACING: f64 = 64.0;

/// Marker size: half its width in pixels.
pub(crate) const MARKER_SIZE: i32 = 4;

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineStyle {
    /// Line and marker colour.
    pub colour: Colour,
    /// Dash pattern ([`Dash::None`] for markers only).
    pub dash: Dash,
    /// Marker along the line, if any.
    pub marker: Option<Marker>,
    /// Line width in pixels.
    pub width: f64,
}

impl LineStyle {
    /// The default style of the `k`-th series (from 0): colour `k` of the palette; a solid
    /// line 3 px wide for the first, dashed, dotted, long dashes and short dashes (2 px) for
    /// the next, repeating; from the fourth series on a marker too (circle, triangle, square,
    /// cross, plus, repeating).
    ///
    /// ```
    /// use dynsys::plot::{Dash, LineStyle, Marker};
    /// assert_eq!(LineStyle::nth(0).dash, Dash::Solid);
    /// assert_eq!(LineStyle::nth(1).dash, Dash::Dashed);
    /// assert_eq!(LineStyle::nth(4).marker, Some(Marker::Triangle));
    /// assert_ne!(LineStyle::nth(1).colour, LineStyle::nth(2).colour);
    /// ```
    pub fn nth(k: usize) -> LineStyle {
        let colour = Colour::nth(k);
        if k == 0 {
            return LineStyle {
                colour,
                dash: Dash::Solid,
                marker: None,
                width: 3.0,
            };
        }
        LineStyle {
            colour,
            dash: DASHES[(k - 1) % DASHES.len()],
            marker: (k >= 3).then(|| MARKERS[(k - 3) % MARKERS.len()]),
            width: 2.0,
        }
    }

    /// Markers only, no line (poles and zeros).
    pub fn markers(colour: Colour, marker: Marker) -> LineStyle {
        LineStyle {
            colour,
            dash: Dash::None,
            marker: Some(marker),
            width: 2.0,
        }
    }

    /// The same style with another dash pattern.
    pub fn with_dash(mut self, dash: Dash) -> LineStyle {
        self.dash = dash;
        self
    }

    /// The same style with another width.
    pub fn with_width(mut self, width: f64) -> LineStyle {
        self.width = width;
        self
    }

    /// The same style with (or without) a marker.
    pub fn with_marker(mut self, marker: Option<Marker>) -> LineStyle {
        self.marker = marker;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_eight_series_differ_in_colour_and_in_dash_or_marker() {
        let styles: Vec<LineStyle> = (0..8).map(LineStyle::nth).collect();
        for (i, a) in styles.iter().enumerate() {
            for b in &styles[i + 1..] {
                assert_ne!(a.colour, b.colour);
                assert!(a.dash != b.dash || a.marker != b.marker, "{a:?} vs {b:?}");
            }
        }
        // only the first is solid: later ones let it show through
        assert!(styles[1..].iter().all(|s| s.dash != Dash::Solid));
    }
}
