//! How figures look: series styles that stay apart in greyscale, text sizes, and the marker
//! shapes.
//!
//! A series differs from its neighbours in four ways at once: colour (the Okabe–Ito
//! palette, ordered so neighbours differ in lightness), line width, dash pattern and marker
//! shape. A figure printed in black and white still tells its series apart by dash and
//! marker. Markers are polygons in pixel offsets, so every shape is the same element type.

use plotters::element::{ComposedElement, EmptyElement, PathElement, Polygon};
use plotters::prelude::*;

use super::font::FAMILY;

/// Title size (plotters units: the SVG font size is this divided by 1.24).
pub const TITLE_SIZE: f64 = 34.0;
/// Axis description size.
pub const LABEL_SIZE: f64 = 25.0;
/// Tick label size.
pub const TICK_SIZE: f64 = 21.0;
/// Legend text size.
pub const LEGEND_SIZE: f64 = 21.0;
/// Annotation text size (numbers on bars, matrix cells).
pub const NOTE_SIZE: f64 = 18.0;

/// The text style of a given size, black.
pub fn text(size: f64) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&BLACK)
}

/// Grid lines: light grey, thin.
pub const GRID: RGBColor = RGBColor(225, 225, 225);
/// Axis lines and frames.
pub const AXIS: RGBColor = RGBColor(60, 60, 60);
/// Event marks: a mid grey, so they do not hide the series.
pub const EVENT: RGBColor = RGBColor(120, 120, 120);

/// A line's dash pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    /// Unbroken.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Short dashes.
    ShortDashed,
}

impl Dash {
    /// `(dash length, gap)` in px, or `None` for a solid line.
    pub fn pattern(self) -> Option<(u32, u32)> {
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some((14, 7)),
            Dash::Dotted => Some((3, 5)),
            Dash::ShortDashed => Some((7, 5)),
        }
    }
}

/// A marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// A filled circle.
    Circle,
    /// A hollow square.
    Square,
    /// A filled triangle pointing up.
    TriangleUp,
    /// A hollow diamond.
    Diamond,
    /// A filled triangle pointing down.
    TriangleDown,
    /// A hollow circle.
    Ring,
}

impl Marker {
    /// Whether the shape is filled (else drawn as an outline on white).
    pub fn filled(self) -> bool {
        matches!(self, Marker::Circle | Marker::TriangleUp | Marker::TriangleDown)
    }

    /// The outline's vertices in pixel offsets from the marker's centre, for a marker
    /// about `size` px across.
    pub fn vertices(self, size: i32) -> Vec<(i32, i32)> {
        let r = size / 2;
        match self {
            Marker::Circle | Marker::Ring => (0..12)
                .map(|k| {
                    let a = f64::from(k) * std::f64::consts::PI / 6.0;
                    ((f64::from(r) * a.cos()).round() as i32, (f64::from(r) * a.sin()).round() as i32)
                })
                .collect(),
            Marker::Square => vec![(-r, -r), (r, -r), (r, r), (-r, r)],
            Marker::TriangleUp => vec![(0, -r - 1), (r + 1, r), (-r - 1, r)],
            Marker::TriangleDown => vec![(0, r + 1), (r + 1, -r), (-r - 1, -r)],
            Marker::Diamond => vec![(0, -r - 1), (r + 1, 0), (0, r + 1), (-r - 1, 0)],
        }
    }
}

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesStyle {
    /// Line and marker colour.
    pub color: RGBColor,
    /// Line width, px.
    pub width: u32,
    /// Dash pattern (curves only: a dense time history is always solid, its markers tell
    /// it apart).
    pub dash: Dash,
    /// Marker shape.
    pub marker: Marker,
}

/// Okabe–Ito colours, ordered so that neighbours differ in lightness: black, vermillion,
/// sky blue, bluish green, orange, blue, reddish purple.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 0, 0),
    RGBColor(213, 94, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 158, 115),
    RGBColor(230, 159, 0),
    RGBColor(0, 114, 178),
    RGBColor(204, 121, 167),
];

const DASHES: [Dash; 4] = [Dash::Solid, Dash::Dashed, Dash::Dotted, Dash::ShortDashed];

const MARKERS: [Marker; 6] =
    [Marker::Circle, Marker::Square, Marker::TriangleUp, Marker::Diamond, Marker::TriangleDown, Marker::Ring];

/// The style of the `index`-th series of a figure.
pub fn series_style(index: usize) -> SeriesStyle {
    SeriesStyle {
        color: PALETTE[index % PALETTE.len()],
        width: if index == 0 { 2 } else { 3 },
        dash: DASHES[index % DASHES.len()],
        marker: MARKERS[index % MARKERS.len()],
    }
}

/// A marker: its filled shape and its outline, in pixel offsets from a point of type `C`.
pub type MarkerElement<C, DB> = ComposedElement<C, DB, Polygon<(i32, i32)>, PathElement<(i32, i32)>>;

/// A marker element centred on `at` (in any coordinate system), `size` px across.
pub fn marker_element<C, DB: DrawingBackend>(at: C, style: &SeriesStyle, size: i32) -> MarkerElement<C, DB> {
    let vertices = style.marker.vertices(size);
    let fill = if style.marker.filled() { style.color } else { WHITE };
    let mut outline = vertices.clone();
    if let Some(&first) = vertices.first() {
        outline.push(first);
    }
    EmptyElement::at(at)
        + Polygon::new(vertices, fill.filled())
        + PathElement::new(outline, style.color.stroke_width(2))
}

/// The line style of a series.
pub fn line_style(style: &SeriesStyle) -> ShapeStyle {
    style.color.stroke_width(style.width)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative luminance of an sRGB colour, by the Rec. 709 weights on the linear values.
    fn luminance(c: RGBColor) -> f64 {
        let lin = |v: u8| {
            let s = f64::from(v) / 255.0;
            if s <= 0.04045 { s / 12.92 } else { ((s + 0.055) / 1.055).powf(2.4) }
        };
        0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2)
    }

    #[test]
    fn neighbouring_series_differ_in_greyscale() {
        for i in 0..12 {
            let (a, b) = (series_style(i), series_style(i + 1));
            let lightness_apart = (luminance(a.color) - luminance(b.color)).abs() > 0.08;
            assert!(lightness_apart, "series {i} and {} have similar lightness", i + 1);
            assert_ne!(a.dash, b.dash);
            assert_ne!(a.marker, b.marker);
        }
    }

    #[test]
    fn the_first_four_series_are_all_different() {
        for i in 0..4 {
            for j in 0..i {
                let (a, b) = (series_style(i), series_style(j));
                assert!(a.dash != b.dash && a.marker != b.marker && a.color != b.color);
            }
        }
    }
}
