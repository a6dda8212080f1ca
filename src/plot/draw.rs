//! Drawing helpers every figure shares: a styled curve with its markers and legend entry,
//! the legend itself, category labels under a bar chart, and text placed in pixels.

use plotters::chart::MeshStyle;
use plotters::coord::Shift;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::element::{ComposedElement, DashedPathElement, EmptyElement, PathElement, Polygon, Text};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::canvas::Format;
use super::error::PlotError;
use super::style::{self, LABEL_SIZE, LEGEND_SIZE, SeriesStyle, TICK_SIZE};

/// Markers along a smooth curve.
const MARKERS_PER_CURVE: usize = 7;

/// A legend entry: a line, then a marker on it, in pixel offsets.
pub type LegendLine<DB> =
    ComposedElement<(i32, i32), DB, PathElement<(i32, i32)>, style::MarkerElement<(i32, i32), DB>>;

/// A legend entry: a short line with the series' marker on it, starting at `(x, y)`.
pub fn legend_line<DB: DrawingBackend>(x: i32, y: i32, s: &SeriesStyle) -> LegendLine<DB> {
    let vertices: Vec<(i32, i32)> = s.marker.vertices(13).into_iter().map(|(dx, dy)| (dx + 22, dy)).collect();
    let mut outline = vertices.clone();
    if let Some(&first) = vertices.first() {
        outline.push(first);
    }
    let fill = if s.marker.filled() { s.color } else { WHITE };
    EmptyElement::at((x, y))
        + PathElement::new(vec![(0, 0), (44, 0)], style::line_style(s))
        + Polygon::new(vertices, fill.filled())
        + PathElement::new(outline, s.color.stroke_width(2))
}

/// Draws a dense polyline (a time history), without a legend entry. In an SVG it is one
/// `<polyline>`; in a PNG each segment is drawn on its own, because `plotters` fills a
/// thick path as one polygon, which leaves gaps and spikes wherever a dense signal turns
/// back on itself.
pub fn draw_trace<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    points: &[(f64, f64)],
    s: SeriesStyle,
    format: Format,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let line = style::line_style(&s);
    match format {
        Format::Svg => chart.draw_series(std::iter::once(PathElement::new(points.to_vec(), line)))?,
        Format::Png => {
            chart.draw_series(points.windows(2).map(|w| PathElement::new(vec![w[0], w[1]], line)))?
        }
    };
    Ok(())
}

/// Adds a legend entry for a series drawn elsewhere: its line, with its marker if asked.
pub fn legend_entry<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    s: SeriesStyle,
    label: &str,
    with_marker: bool,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let line = style::line_style(&s);
    let annotation = chart.draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?;
    if with_marker {
        annotation.label(label).legend(move |(x, y)| legend_line(x, y, &s));
    } else {
        annotation.label(label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 44, y)], line));
    }
    Ok(())
}

/// Draws a smooth curve (a few hundred points) with its dash pattern, markers spread along
/// it, and a legend entry.
pub fn draw_curve<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    points: &[(f64, f64)],
    s: SeriesStyle,
    label: &str,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let line = style::line_style(&s);
    let annotation = match s.dash.pattern() {
        None => chart.draw_series(std::iter::once(PathElement::new(points.to_vec(), line)))?,
        Some((dash, gap)) => chart.draw_series(std::iter::once(DashedPathElement::new(
            points.iter().copied(),
            dash,
            gap,
            line,
        )))?,
    };
    annotation.label(label).legend(move |(x, y)| legend_line(x, y, &s));
    let n = points.len();
    if n > 0 {
        let marks =
            (0..MARKERS_PER_CURVE).map(|k| points[((2 * k + 1) * n / (2 * MARKERS_PER_CURVE)).min(n - 1)]);
        chart.draw_series(marks.map(|p| style::marker_element(p, &s, 13)))?;
    }
    Ok(())
}

/// The chart builder of a captioned panel: its caption, and the margin and label areas the
/// panels of every figure share (`y_label_area` px for the value axis).
pub fn captioned<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: impl AsRef<str>,
    y_label_area: u32,
) -> ChartBuilder<'a, 'b, DB> {
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(caption, style::text(LABEL_SIZE + 2.0))
        .margin(14)
        .x_label_area_size(64)
        .y_label_area_size(y_label_area);
    builder
}

/// The mesh every panel draws: white minor lines, the grey grid, the axis style and the
/// text sizes. Callers add their descriptions and tick formats, then `draw`.
pub fn styled_mesh<'a, 'b, DB, XT, YT, X, Y>(
    chart: &'b mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
) -> MeshStyle<'a, 'b, X, Y, DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = XT> + ValueFormatter<XT>,
    Y: Ranged<ValueType = YT> + ValueFormatter<YT>,
{
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(WHITE)
        .bold_line_style(style::GRID)
        .axis_style(style::AXIS)
        .label_style(style::text(TICK_SIZE))
        .axis_desc_style(style::text(LABEL_SIZE));
    mesh
}

/// Draws the legend of a chart at `position`.
pub fn draw_legend<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged,
    Y: Ranged,
{
    chart
        .configure_series_labels()
        .position(position)
        .legend_area_size(56)
        .margin(12)
        .label_font(style::text(LEGEND_SIZE))
        .background_style(WHITE.mix(0.92))
        .border_style(style::AXIS)
        .draw()?;
    Ok(())
}

/// Draws `text` on `area` at the pixel position of the chart coordinate `at`, moved by
/// `offset` px, anchored as given.
pub fn text_at<'a, DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &ChartContext<'a, DB, Cartesian2d<X, Y>>,
    at: (X::ValueType, Y::ValueType),
    offset: (i32, i32),
    text: &str,
    size: f64,
    anchor: (HPos, VPos),
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged,
    Y: Ranged,
{
    let (x, y) = chart.backend_coord(&at);
    let (base_x, base_y) = area.get_base_pixel();
    let font = style::text(size).pos(Pos::new(anchor.0, anchor.1));
    area.draw(&Text::new(text.to_string(), (x - base_x + offset.0, y - base_y + offset.1), font))?;
    Ok(())
}

/// Draws the figure's title at the top of `root`, and returns the area below it.
pub fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError>
where
    DB::ErrorType: 'static,
{
    Ok(root.margin(14, 6, 0, 0).titled(title, style::text(style::TITLE_SIZE))?)
}
