//! The top view of 3-D cargos (docs/physics.md §8): each cargo's box seen from above, the
//! mount frame's e1 (forward) to the right and e2 up, so e3 points at the reader, on one
//! scale in both directions; the walls' rectangle, each particle's path in its own style
//! with its start marked, and where it struck a wall.
//!
//! One panel per cargo, stacked. A path is thinned to the points that move at least half a
//! pixel from the last one kept ([`thin_path`]), so a long run stays a small file and
//! looks the same. Without walls the panel spans the paths.
//!
//! This file does not know runs or systems: the CLI turns a run record into [`CargoView`]s
//! (the paths are recorded outputs, the strikes its wall touchdowns).

use plotters::coord::Shift;
use plotters::element::{EmptyElement, PathElement};
use plotters::prelude::*;

use super::axis::{extent, padded, tick};
use super::canvas::{Figure, Format};
use super::draw;
use super::error::PlotError;
use super::style::{self, series_style};

/// The walls' outline: darker and wider than the grid, lighter than the paths.
pub const WALL: RGBColor = RGBColor(90, 90, 90);

/// The size of the start markers, px.
const START_MARKER: i32 = 17;

/// Half the arm of a wall-strike cross, px.
const STRIKE_ARM: i32 = 7;

/// A range along x and one along y, m: `((x_lo, x_hi), (y_lo, y_hi))`.
pub type Ranges = ((f64, f64), (f64, f64));

/// One particle's path across the floor.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticlePath {
    /// The name in the legend: `body`.
    pub name: String,
    /// Its positions along e1 and e2, m, in time order (the first is the start).
    pub points: Vec<(f64, f64)>,
    /// Where it struck a wall, m.
    pub strikes: Vec<(f64, f64)>,
}

/// One 3-D cargo's box from above.
#[derive(Debug, Clone, PartialEq)]
pub struct CargoView {
    /// The panel's caption: `cargo c in box`.
    pub caption: String,
    /// The walls `x_lo, x_hi, y_lo, y_hi`, m, when the box has them.
    pub walls: Option<[f64; 4]>,
    /// Its particles' paths, in legend order.
    pub paths: Vec<ParticlePath>,
}

/// The top view of a run's 3-D cargos, one panel per cargo.
#[derive(Debug, Clone, PartialEq)]
pub struct TopViewFigure {
    /// The figure's title.
    pub title: String,
    /// The cargos.
    pub cargos: Vec<CargoView>,
}

impl Figure for TopViewFigure {
    fn default_size(&self) -> (u32, u32) {
        let panels = self.cargos.len().max(1) as u32;
        (900, (160 + 640 * panels).min(1700))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, format: Format) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        if self.cargos.is_empty() {
            return Err(PlotError::NoData { what: "no 3-D cargo was given".into() });
        }
        let body = draw::titled(root, &self.title)?;
        let areas = body.split_evenly((self.cargos.len(), 1));
        for (area, cargo) in areas.iter().zip(&self.cargos) {
            draw_cargo(area, cargo, format)?;
        }
        Ok(())
    }
}

/// The rectangle of the walls, or else of the paths, m: `(x_lo, x_hi), (y_lo, y_hi)`, with
/// the paths' points always inside (a particle presses a little into a wall).
pub fn view_extent(cargo: &CargoView) -> Result<Ranges, PlotError> {
    let points = || cargo.paths.iter().flat_map(|p| p.points.iter().chain(&p.strikes));
    let xs = extent(points().map(|p| p.0));
    let ys = extent(points().map(|p| p.1));
    if let Some(w) = cargo.walls {
        if !w.iter().all(|v| v.is_finite()) {
            return Err(PlotError::NotFinite { what: format!("the walls of {}", cargo.caption) });
        }
        let widen = |range: Option<(f64, f64)>, lo: f64, hi: f64| match range {
            Some((a, b)) => (a.min(lo), b.max(hi)),
            None => (lo, hi),
        };
        return Ok((widen(xs, w[0], w[1]), widen(ys, w[2], w[3])));
    }
    match (xs, ys) {
        (Some(x), Some(y)) => Ok((x, y)),
        _ => Err(PlotError::NoData { what: format!("{} has neither walls nor a path", cargo.caption) }),
    }
}

/// Ranges around `x` and `y` (each padded by `fraction` of the larger span) that show one
/// metre as the same number of pixels across and up on a plot of `pixels` (width, height).
pub fn equal_scale(
    x: (f64, f64),
    y: (f64, f64),
    pixels: (u32, u32),
    fraction: f64,
) -> Result<Ranges, PlotError> {
    let span = (x.1 - x.0).max(y.1 - y.0);
    let x = padded(x.0, x.1, 0.0, "the x axis")?;
    let y = padded(y.0, y.1, 0.0, "the y axis")?;
    let span = if span > 0.0 { span } else { (x.1 - x.0).max(y.1 - y.0) };
    let (width, height) = (f64::from(pixels.0.max(1)), f64::from(pixels.1.max(1)));
    // Metres per pixel: the larger of what each direction needs, with the padding.
    let scale =
        ((x.1 - x.0 + 2.0 * fraction * span) / width).max((y.1 - y.0 + 2.0 * fraction * span) / height);
    let around = |(lo, hi): (f64, f64), pixels: f64| {
        let middle = 0.5 * (lo + hi);
        (middle - 0.5 * scale * pixels, middle + 0.5 * scale * pixels)
    };
    let ranges = (around(x, width), around(y, height));
    let finite = [ranges.0.0, ranges.0.1, ranges.1.0, ranges.1.1].iter().all(|v| v.is_finite());
    if finite && ranges.0.0 < ranges.0.1 && ranges.1.0 < ranges.1.1 {
        Ok(ranges)
    } else {
        Err(PlotError::NotFinite { what: "the top view's scale".into() })
    }
}

/// The points of `points` that move more than `tolerance` from the last point kept, with the
/// first and the last always kept.
pub fn thin_path(points: &[(f64, f64)], tolerance: f64) -> Vec<(f64, f64)> {
    let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len().min(4096));
    for (i, &p) in points.iter().enumerate() {
        if !(p.0.is_finite() && p.1.is_finite()) {
            continue;
        }
        let far = match kept.last() {
            None => true,
            Some(&q) => (p.0 - q.0).hypot(p.1 - q.1) > tolerance,
        };
        if far || i + 1 == points.len() {
            kept.push(p);
        }
    }
    kept
}

fn draw_cargo<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cargo: &CargoView,
    format: Format,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (x, y) = view_extent(cargo)?;
    let area = area.titled(&cargo.caption, style::text(style::LABEL_SIZE + 2.0))?;
    let builder = |area| {
        let mut b = ChartBuilder::on(area);
        b.margin_top(8)
            .margin_right(36)
            .margin_left(12)
            .margin_bottom(8)
            .x_label_area_size(74)
            .y_label_area_size(118);
        b
    };
    // The plot's size in pixels, from a chart that draws nothing, for the scale.
    let pixels = builder(&area).build_cartesian_2d(0.0..1.0, 0.0..1.0)?.plotting_area().dim_in_pixel();
    let (x, y) = equal_scale(x, y, pixels, 0.05)?;
    let mut chart = builder(&area).build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    draw::styled_mesh(&mut chart)
        .x_desc("x (e1, forward) [m]")
        .y_desc("y (e2) [m]")
        .x_label_formatter(&|v| tick(snap_zero(*v, x.1 - x.0)))
        .y_label_formatter(&|v| tick(snap_zero(*v, y.1 - y.0)))
        .x_labels(8)
        .y_labels(8)
        .draw()?;
    if let Some(w) = cargo.walls {
        let outline = vec![(w[0], w[2]), (w[1], w[2]), (w[1], w[3]), (w[0], w[3]), (w[0], w[2])];
        chart
            .draw_series(std::iter::once(PathElement::new(outline, WALL.stroke_width(3))))?
            .label("walls")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 44, y)], WALL.stroke_width(3)));
    }
    let metres_per_pixel = (x.1 - x.0) / f64::from(pixels.0.max(1));
    for (i, path) in cargo.paths.iter().enumerate() {
        let s = series_style(i);
        let points = thin_path(&path.points, 0.5 * metres_per_pixel);
        draw::draw_trace(&mut chart, &points, s, format)?;
        if let Some(&start) = points.first() {
            chart.draw_series(std::iter::once(style::marker_element(start, &s, START_MARKER)))?;
        }
        chart.draw_series(path.strikes.iter().map(|&at| EmptyElement::at(at) + cross(s.color)))?;
    }
    for (i, path) in cargo.paths.iter().enumerate() {
        draw::legend_entry(&mut chart, series_style(i), &format!("{} (marker: start)", path.name), true)?;
    }
    let strikes: usize = cargo.paths.iter().map(|p| p.strikes.len()).sum();
    if strikes > 0 {
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(format!("wall strike ({strikes})"))
            .legend(|(x, y)| EmptyElement::at((x + 22, y)) + cross(style::AXIS));
    }
    draw::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

/// A tick's value, 0 when it is 0 but for rounding (`-5.55e-17` on an axis of 0.6 m).
fn snap_zero(value: f64, span: f64) -> f64 {
    if value.abs() < 1e-9 * span.abs() { 0.0 } else { value }
}

/// A wall strike's cross, in pixel offsets.
fn cross(color: RGBColor) -> PathElement<(i32, i32)> {
    let a = STRIKE_ARM;
    PathElement::new(vec![(-a, -a), (a, a), (0, 0), (a, -a), (-a, a)], color.stroke_width(3))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cargo(walls: Option<[f64; 4]>, points: Vec<(f64, f64)>) -> CargoView {
        CargoView {
            caption: "cargo c in box".into(),
            walls,
            paths: vec![ParticlePath { name: "body".into(), points, strikes: vec![] }],
        }
    }

    #[test]
    fn the_extent_is_the_walls_unless_a_path_leaves_them() {
        let walls = [-0.3, 0.3, -0.2, 0.2];
        let inside = cargo(Some(walls), vec![(0.0, 0.0), (0.1, 0.19)]);
        assert_eq!(view_extent(&inside).unwrap(), ((-0.3, 0.3), (-0.2, 0.2)));
        let pressing = cargo(Some(walls), vec![(0.0, 0.0), (0.1, 0.2004)]);
        assert_eq!(view_extent(&pressing).unwrap(), ((-0.3, 0.3), (-0.2, 0.2004)));
        let open = cargo(None, vec![(0.5, -1.0), (0.7, 2.0)]);
        assert_eq!(view_extent(&open).unwrap(), ((0.5, 0.7), (-1.0, 2.0)));
        assert!(view_extent(&cargo(None, vec![])).is_err());
        assert!(view_extent(&cargo(Some([0.0, f64::NAN, 0.0, 1.0]), vec![])).is_err());
    }

    #[test]
    fn one_metre_is_as_many_pixels_across_as_up() {
        for (x, y, pixels) in [
            ((-0.3, 0.3), (-0.2, 0.2), (700, 500)),
            ((0.0, 0.1), (-2.0, 2.0), (700, 500)),
            ((1.0, 1.0), (0.0, 0.0), (300, 900)),
        ] {
            let (rx, ry) = equal_scale(x, y, pixels, 0.05).unwrap();
            let across = (rx.1 - rx.0) / f64::from(pixels.0);
            let up = (ry.1 - ry.0) / f64::from(pixels.1);
            assert!((across - up).abs() <= 1e-12 * across, "{across} against {up}");
            assert!(rx.0 <= x.0 && rx.1 >= x.1 && ry.0 <= y.0 && ry.1 >= y.1, "{rx:?} {ry:?}");
        }
        // The limiting direction gets exactly its padding: 0.6 m + 2 × 5% of 0.6 m across.
        let (rx, _) = equal_scale((-0.3, 0.3), (-0.1, 0.1), (600, 600), 0.05).unwrap();
        assert!((rx.1 - rx.0 - 0.66).abs() < 1e-12, "{rx:?}");
    }

    #[test]
    fn thinning_keeps_the_ends_and_every_move_larger_than_the_tolerance() {
        let points: Vec<(f64, f64)> = (0..=1000).map(|i| (i as f64 * 1e-4, 0.0)).collect();
        let thin = thin_path(&points, 1e-3);
        assert_eq!(thin.first(), Some(&(0.0, 0.0)));
        assert_eq!(thin.last(), points.last());
        assert!(thin.windows(2).all(|w| w[1].0 - w[0].0 > 1e-3 - 1e-12 || w[1] == *points.last().unwrap()));
        assert!(thin.len() < 120, "{}", thin.len());
        let corner = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)];
        assert_eq!(thin_path(&corner, 0.1), corner.to_vec());
    }

    #[test]
    fn a_figure_without_cargos_is_an_error() {
        let figure = TopViewFigure { title: "t".into(), cargos: vec![] };
        assert!(matches!(super::super::render_svg(&figure, None), Err(PlotError::NoData { .. })));
    }
}
