//! Output time histories of a run: every series against time, series of one unit overlaid
//! in one panel, one panel per unit stacked on a shared time axis, events marked (the seed
//! paper's figures 15, 19–22: the drop test's contact force; quasi-static against particle
//! load on the course).
//!
//! Events are drawn as vertical lines when there are few of them in the window (at most
//! [`EVENT_LINES_UP_TO`]) and as ticks along the top edge of every panel when there are
//! more, so a course with a hundred impacts stays readable. Long series are reduced per
//! pixel column with [`min_max_decimate`], which keeps every peak.
//!
//! This file does not know runs or systems: the CLI turns a run record into [`Series`] and
//! [`EventMark`]s.

use plotters::coord::Shift;
use plotters::element::{DashedPathElement, EmptyElement, PathElement, Polygon};
use plotters::prelude::*;

use super::axis::{extent, padded, tick};
use super::canvas::{Figure, Format};
use super::decimate::min_max_decimate;
use super::draw;
use super::error::PlotError;
use super::style::{self, EVENT, series_style};

/// With at most this many events in the window they are drawn as vertical lines; with more,
/// as ticks along the top edge.
pub const EVENT_LINES_UP_TO: usize = 30;

/// Markers along each series (a series is told apart in greyscale by them).
const MARKERS_PER_SERIES: usize = 10;

/// One series: a name, its unit as it should appear on the axis, and its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The name in the legend: `contact`.
    pub name: String,
    /// The unit on the axis: `N`, `MPa`, `-`.
    pub unit: String,
    /// Sample times, s, non-decreasing.
    pub times: Vec<f64>,
    /// Values, in `unit`.
    pub values: Vec<f64>,
}

/// What kind of event a mark shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventMarkKind {
    /// A touchdown: the cargo lands on the shelf.
    Impact,
    /// The cargo leaves the shelf.
    LiftOff,
}

/// An event at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventMark {
    /// When, s.
    pub time: f64,
    /// What happened.
    pub kind: EventMarkKind,
}

/// Time histories, one panel per unit.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeHistoryFigure {
    /// The figure's title.
    pub title: String,
    /// The series, in legend order.
    pub series: Vec<Series>,
    /// The events to mark.
    pub events: Vec<EventMark>,
    /// The time window to show, s; `None` for every sample.
    pub window: Option<(f64, f64)>,
}

/// Where a panel sits: the first carries the events' legend, the bottom one the time axis
/// label; and which backend draws it.
#[derive(Debug, Clone, Copy)]
struct PanelPlace {
    first: bool,
    bottom: bool,
    format: Format,
}

/// Series that share a unit, drawn in one panel.
struct Panel<'a> {
    unit: &'a str,
    members: Vec<usize>,
}

impl TimeHistoryFigure {
    fn panels(&self) -> Vec<Panel<'_>> {
        let mut panels: Vec<Panel<'_>> = Vec::new();
        for (i, s) in self.series.iter().enumerate() {
            match panels.iter_mut().find(|p| p.unit == s.unit) {
                Some(p) => p.members.push(i),
                None => panels.push(Panel { unit: &s.unit, members: vec![i] }),
            }
        }
        panels
    }

    /// The time window: as asked, or from the first to the last sample of any series.
    fn time_window(&self) -> Result<(f64, f64), PlotError> {
        if let Some((from, to)) = self.window {
            if !(from.is_finite() && to.is_finite()) {
                return Err(PlotError::NotFinite { what: "the time window".into() });
            }
            if to <= from {
                return Err(PlotError::NoData {
                    what: format!("the time window {from} s to {to} s is empty"),
                });
            }
            return Ok((from, to));
        }
        let (from, to) = extent(self.series.iter().flat_map(|s| s.times.iter().copied()))
            .ok_or_else(|| PlotError::NoData { what: "the series have no samples".into() })?;
        if to > from { Ok((from, to)) } else { padded(from, to, 0.0, "the time axis") }
    }
}

impl Figure for TimeHistoryFigure {
    fn default_size(&self) -> (u32, u32) {
        let panels = self.panels().len().max(1) as u32;
        (1200, (160 + 380 * panels).min(1700))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, format: Format) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        if self.series.is_empty() {
            return Err(PlotError::NoData { what: "no series were given".into() });
        }
        let window = self.time_window()?;
        let body = super::draw::titled(root, &self.title)?;
        let panels = self.panels();
        let areas = body.split_evenly((panels.len(), 1));
        let events: Vec<EventMark> =
            self.events.iter().copied().filter(|e| e.time >= window.0 && e.time <= window.1).collect();
        for (k, (area, panel)) in areas.iter().zip(&panels).enumerate() {
            let bottom = k + 1 == panels.len();
            let place = PanelPlace { first: k == 0, bottom, format };
            self.draw_panel(area, panel, window, &events, place)?;
        }
        Ok(())
    }
}

impl TimeHistoryFigure {
    fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        panel: &Panel<'_>,
        window: (f64, f64),
        events: &[EventMark],
        place: PanelPlace,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let (width, _) = area.dim_in_pixel();
        let buckets = width as usize;
        let reduced: Vec<Vec<(f64, f64)>> = panel
            .members
            .iter()
            .map(|&i| {
                let s = &self.series[i];
                min_max_decimate(&s.times, &s.values, window.0, window.1, buckets)
            })
            .collect();
        let names: Vec<&str> = panel.members.iter().map(|&i| self.series[i].name.as_str()).collect();
        let (low, high) = extent(reduced.iter().flatten().map(|p| p.1)).ok_or_else(|| PlotError::NoData {
            what: format!("{} has no samples in the time window", names.join(", ")),
        })?;
        let y = padded(low, high, 0.06, "the value axis")?;
        let mut chart = ChartBuilder::on(area)
            .margin_top(8)
            .margin_right(36)
            .margin_left(12)
            .x_label_area_size(if place.bottom { 74 } else { 44 })
            .y_label_area_size(118)
            .build_cartesian_2d(window.0..window.1, y.0..y.1)?;
        let unit = if panel.unit.is_empty() { "-" } else { panel.unit };
        let y_desc = format!("{} [{unit}]", quantity(&names));
        draw::styled_mesh(&mut chart)
            .x_desc(if place.bottom { "time [s]" } else { "" })
            .y_desc(y_desc)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .x_labels(10)
            .y_labels(6)
            .draw()?;

        draw_events(&mut chart, events, y, place.first)?;

        // Markers tell overlaid series apart in greyscale; a series alone needs none.
        let with_markers = panel.members.len() > 1;
        // The first series (thin, black: the reference) is drawn last so the others do not
        // hide it; the legend still lists the series in order.
        for (slot, (&i, points)) in panel.members.iter().zip(&reduced).enumerate().rev() {
            let s = series_style(i);
            draw::draw_trace(&mut chart, points, s, place.format)?;
            if with_markers {
                let marks = marker_points(points, window, slot, panel.members.len());
                chart.draw_series(marks.into_iter().map(|p| style::marker_element(p, &s, 13)))?;
            }
        }
        for &i in &panel.members {
            draw::legend_entry(&mut chart, series_style(i), &self.series[i].name, with_markers)?;
        }
        draw::draw_legend(&mut chart, quietest_corner(&reduced, window, y))
    }
}

/// The corner of the plot where the legend hides the fewest samples: of a box a third of
/// the width wide and two fifths of the height high in each corner, the one with the fewest
/// points inside (ties: upper right, upper left, lower right, lower left). The peaks a
/// reader looks for are seldom in all four.
fn quietest_corner(series: &[Vec<(f64, f64)>], window: (f64, f64), y: (f64, f64)) -> SeriesLabelPosition {
    let (x_span, y_span) = (window.1 - window.0, y.1 - y.0);
    let left = |x: f64| x < window.0 + x_span / 3.0;
    let right = |x: f64| x > window.1 - x_span / 3.0;
    let low = |v: f64| v < y.0 + 0.4 * y_span;
    let high = |v: f64| v > y.1 - 0.4 * y_span;
    let count =
        |inside: &dyn Fn(f64, f64) -> bool| series.iter().flatten().filter(|&&(x, v)| inside(x, v)).count();
    let corners: [(SeriesLabelPosition, usize); 4] = [
        (SeriesLabelPosition::UpperRight, count(&|x, v| right(x) && high(v))),
        (SeriesLabelPosition::UpperLeft, count(&|x, v| left(x) && high(v))),
        (SeriesLabelPosition::LowerRight, count(&|x, v| right(x) && low(v))),
        (SeriesLabelPosition::LowerLeft, count(&|x, v| left(x) && low(v))),
    ];
    // `min_by_key` keeps the first of equal counts.
    corners.into_iter().min_by_key(|&(_, n)| n).map_or(SeriesLabelPosition::UpperRight, |(p, _)| p)
}

type TimeChart<'a, DB> = ChartContext<
    'a,
    DB,
    plotters::coord::cartesian::Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::types::RangedCoordf64,
    >,
>;

/// Draws the events: vertical lines if few, ticks at the top if many; with legend entries
/// when `legend` is set.
fn draw_events<'a, DB: DrawingBackend + 'a>(
    chart: &mut TimeChart<'a, DB>,
    events: &[EventMark],
    y: (f64, f64),
    legend: bool,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let lines = events.len() <= EVENT_LINES_UP_TO;
    for kind in [EventMarkKind::Impact, EventMarkKind::LiftOff] {
        let times: Vec<f64> = events.iter().filter(|e| e.kind == kind).map(|e| e.time).collect();
        if times.is_empty() {
            continue;
        }
        let label = match kind {
            EventMarkKind::Impact => format!("impact ({})", times.len()),
            EventMarkKind::LiftOff => format!("lift-off ({})", times.len()),
        };
        let line = EVENT.stroke_width(1);
        let annotation = if lines {
            match kind {
                EventMarkKind::Impact => chart
                    .draw_series(times.iter().map(|&t| PathElement::new(vec![(t, y.0), (t, y.1)], line)))?,
                EventMarkKind::LiftOff => chart.draw_series(
                    times.iter().map(|&t| DashedPathElement::new(vec![(t, y.0), (t, y.1)], 6, 6, line)),
                )?,
            }
        } else {
            // Small triangles along the top edge: impacts pointing down in the first row,
            // lift-offs pointing up in a second row, so the two kinds never overlap.
            let row = if kind == EventMarkKind::Impact { 2 } else { 15 };
            chart.draw_series(times.iter().map(|&t| {
                EmptyElement::at((t, y.1)) + Polygon::new(tick_vertices(kind, 0, row), EVENT.filled())
            }))?
        };
        if legend {
            let entry = annotation.label(label);
            let line = EVENT.stroke_width(2);
            match (lines, kind) {
                (true, EventMarkKind::Impact) => entry
                    .legend(move |(x, y)| PathElement::new(vec![(x + 22, y - 11), (x + 22, y + 11)], line)),
                (true, EventMarkKind::LiftOff) => entry.legend(move |(x, y)| {
                    DashedPathElement::new(vec![(x + 22, y - 11), (x + 22, y + 11)], 5, 4, line)
                }),
                (false, _) => entry.legend(move |(x, y)| {
                    EmptyElement::at((x, y)) + Polygon::new(tick_vertices(kind, 22, -5), EVENT.filled())
                }),
            };
        }
    }
    Ok(())
}

/// The vertices of an event tick, moved by `(dx, dy)` px.
fn tick_vertices(kind: EventMarkKind, dx: i32, dy: i32) -> Vec<(i32, i32)> {
    match kind {
        EventMarkKind::Impact => vec![(dx - 6, dy), (dx + 6, dy), (dx, dy + 11)],
        EventMarkKind::LiftOff => vec![(dx - 6, dy + 11), (dx + 6, dy + 11), (dx, dy)],
    }
}

/// The quantity a panel's axis names: the series' name when alone; for several, the last
/// part of their dotted names when they share it (`bolt_hole.quasi_static.stress` and
/// `bolt_hole.particle.stress` are a `stress`), else their names if short, else `value`.
fn quantity(names: &[&str]) -> String {
    match names {
        [] => "value".into(),
        [one] => one.to_string(),
        [first, rest @ ..] => {
            let last = first.rsplit('.').next().unwrap_or(first);
            if first.contains('.')
                && rest.iter().all(|n| n.contains('.') && n.rsplit('.').next() == Some(last))
            {
                last.to_string()
            } else {
                let joined = names.join(", ");
                if joined.chars().count() <= 32 { joined } else { "value".into() }
            }
        }
    }
}

/// Where to put the markers of the `slot`-th of `count` series: evenly along the window,
/// staggered between series so their markers do not sit on each other.
fn marker_points(points: &[(f64, f64)], window: (f64, f64), slot: usize, count: usize) -> Vec<(f64, f64)> {
    if points.is_empty() {
        return Vec::new();
    }
    let span = window.1 - window.0;
    let offset = (slot as f64 + 1.0) / (count as f64 + 1.0);
    (0..MARKERS_PER_SERIES)
        .filter_map(|k| {
            let t = window.0 + span * (k as f64 + offset) / MARKERS_PER_SERIES as f64;
            let i = points.partition_point(|p| p.0 < t);
            let nearest = match (i.checked_sub(1), points.get(i)) {
                (Some(j), Some(p)) if (t - points[j].0) < (p.0 - t) => points[j],
                (_, Some(p)) => *p,
                (Some(j), None) => points[j],
                (None, None) => return None,
            };
            Some(nearest)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_avoids_the_peak() {
        // A flat signal at 0 with one tall peak near the end: the upper right is taken.
        let mut points: Vec<(f64, f64)> = (0..100).map(|i| (i as f64 * 0.1, 0.0)).collect();
        points.extend([(9.0, 8.0), (9.1, 10.0), (9.2, 8.0)]);
        let corner = quietest_corner(&[points.clone()], (0.0, 10.0), (-1.0, 11.0));
        assert!(matches!(corner, SeriesLabelPosition::UpperLeft), "{corner:?}");
        // With nothing in any corner box, the upper right as before.
        let middle = vec![(5.0, 5.0)];
        let corner = quietest_corner(&[middle], (0.0, 10.0), (0.0, 10.0));
        assert!(matches!(corner, SeriesLabelPosition::UpperRight), "{corner:?}");
    }

    fn series(name: &str, unit: &str) -> Series {
        let times: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
        let values = times.iter().map(|t| (t * 7.0).sin()).collect();
        Series { name: name.into(), unit: unit.into(), times, values }
    }

    #[test]
    fn series_of_one_unit_share_a_panel() {
        let figure = TimeHistoryFigure {
            title: "t".into(),
            series: vec![series("a", "N"), series("b", "-"), series("c", "N")],
            events: vec![],
            window: None,
        };
        let panels = figure.panels();
        assert_eq!(panels.len(), 2);
        assert_eq!(panels[0].members, vec![0, 2]);
        assert_eq!(panels[1].members, vec![1]);
    }

    #[test]
    fn an_empty_window_is_an_error() {
        let figure = TimeHistoryFigure {
            title: "t".into(),
            series: vec![series("a", "N")],
            events: vec![],
            window: Some((0.5, 0.5)),
        };
        assert!(matches!(super::super::render_svg(&figure, None), Err(PlotError::NoData { .. })));
    }

    #[test]
    fn the_axis_names_the_shared_quantity() {
        assert_eq!(quantity(&["contact"]), "contact");
        assert_eq!(quantity(&["b.quasi_static.stress", "b.particle.stress"]), "stress");
        assert_eq!(quantity(&["contact", "quasi_static"]), "contact, quasi_static");
        assert_eq!(quantity(&["a_very_long_output_name", "another_very_long_name"]), "value");
    }

    #[test]
    fn markers_are_staggered_and_inside_the_window() {
        let points: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64, 0.0)).collect();
        let a = marker_points(&points, (0.0, 100.0), 0, 2);
        let b = marker_points(&points, (0.0, 100.0), 1, 2);
        assert_eq!(a.len(), MARKERS_PER_SERIES);
        assert!(a.iter().zip(&b).all(|(p, q)| p.0 < q.0));
        assert!(a.iter().chain(&b).all(|p| (0.0..=100.0).contains(&p.0)));
    }
}
