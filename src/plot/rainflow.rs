//! Counted cycles of a signal, side by side: the range histogram (cycles per range bin)
//! and the range–mean matrix (cycles per range and mean bin, shaded, with a scale).
//!
//! The bins are `crate::fatigue`'s ([`RangeHistogram`], [`RangeMeanMatrix`]), so the figure
//! agrees with `stow rainflow`'s table. Shades run from white to a dark blue with lightness
//! falling monotonically, so the matrix reads the same in greyscale; with few enough cells
//! each carries its count as a number too.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::axis::{padded, round_ticks, tick};
use super::canvas::{Figure, Format};
use super::draw::{captioned, draw_legend, styled_mesh, text_at};
use super::error::PlotError;
use super::style::{self, GRID, LABEL_SIZE, NOTE_SIZE, TICK_SIZE};
use crate::fatigue::{BinEdges, Cycle, RangeHistogram, RangeMeanMatrix};

/// Cells carry their count as text up to this many bins per matrix axis.
const NUMBERED_CELLS_UP_TO: usize = 14;

/// The cycles of one signal.
#[derive(Debug, Clone, PartialEq)]
pub struct RainflowFigure {
    /// The figure's title.
    pub title: String,
    /// What was counted, for the axes: `contact [N]`.
    pub quantity: String,
    /// The cycles.
    pub cycles: Vec<Cycle>,
    /// Bins of the histogram and of each matrix axis (at least 1).
    pub bins: usize,
}

/// The shade of a cell holding `fraction` (0 to 1) of the largest count.
pub fn shade(fraction: f64) -> RGBColor {
    // From near-white through a mid blue to a dark navy; each channel falls monotonically,
    // so lightness does too.
    let f = fraction.clamp(0.0, 1.0);
    let stops = [(247.0, 251.0, 255.0), (107.0, 174.0, 214.0), (8.0, 48.0, 107.0)];
    let (a, b, t) = if f < 0.5 { (stops[0], stops[1], f * 2.0) } else { (stops[1], stops[2], f * 2.0 - 1.0) };
    let mix = |x: f64, y: f64| (x + (y - x) * t).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl RainflowFigure {
    fn bins(&self) -> Result<(RangeHistogram, RangeMeanMatrix), PlotError> {
        if self.cycles.is_empty() {
            return Err(PlotError::NoData {
                what: format!("`{}` has no cycles (is it constant?)", self.quantity),
            });
        }
        if self.bins == 0 {
            return Err(PlotError::NoData { what: "0 bins were asked for".into() });
        }
        let bad = |_| PlotError::NotFinite { what: "the cycle ranges".into() };
        let max_range = self.cycles.iter().map(|c| c.range).fold(0.0, f64::max);
        let max_range = if max_range > 0.0 { max_range } else { 1.0 };
        let histogram = RangeHistogram::uniform(self.bins, max_range, &self.cycles).map_err(bad)?;
        let (mean_low, mean_high) = self
            .cycles
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| (lo.min(c.mean), hi.max(c.mean)));
        let (mean_low, mean_high) = if mean_high > mean_low {
            (mean_low, mean_high)
        } else {
            padded(mean_low, mean_high, 0.0, "the means")?
        };
        let range_bins = BinEdges::uniform(self.bins, 0.0, max_range).map_err(bad)?;
        let mean_bins = BinEdges::uniform(self.bins, mean_low, mean_high).map_err(bad)?;
        let mut matrix = RangeMeanMatrix::new(range_bins, mean_bins);
        matrix.add_all(&self.cycles);
        Ok((histogram, matrix))
    }
}

impl Figure for RainflowFigure {
    fn default_size(&self) -> (u32, u32) {
        (1500, 720)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _format: Format,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let (histogram, matrix) = self.bins()?;
        let body = super::draw::titled(root, &self.title)?;
        let (width, _) = body.dim_in_pixel();
        let (left, right) = body.split_horizontally(width * 45 / 100);
        self.draw_histogram(&left, &histogram)?;
        self.draw_matrix(&right, &matrix)
    }
}

impl RainflowFigure {
    fn draw_histogram<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        h: &RangeHistogram,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let edges = h.bins().edges();
        let counts = h.counts();
        let top = counts.iter().copied().fold(0.0, f64::max).max(0.5) * 1.15;
        let x = (edges[0], edges[edges.len() - 1]);
        let mut chart = captioned(area, "Range histogram", 90).build_cartesian_2d(x.0..x.1, 0.0..top)?;
        styled_mesh(&mut chart)
            .x_desc(format!("range of {}", self.quantity))
            .y_desc("cycles")
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()?;
        let fill = style::series_style(5).color;
        let total: f64 = counts.iter().sum();
        chart
            .draw_series(counts.iter().enumerate().map(|(i, &n)| {
                Rectangle::new([(edges[i], 0.0), (edges[i + 1], n)], fill.mix(0.85).filled())
            }))?
            .label(format!("{} cycles in {} bins", tick(total), counts.len()))
            .legend(move |(x, y)| Rectangle::new([(x + 6, y - 8), (x + 38, y + 8)], fill.mix(0.85).filled()));
        chart.draw_series(
            counts
                .iter()
                .enumerate()
                .map(|(i, &n)| Rectangle::new([(edges[i], 0.0), (edges[i + 1], n)], BLACK.stroke_width(1))),
        )?;
        if counts.len() <= 2 * NUMBERED_CELLS_UP_TO {
            for (i, &n) in counts.iter().enumerate() {
                if n > 0.0 {
                    let centre = 0.5 * (edges[i] + edges[i + 1]);
                    text_at(
                        area,
                        &chart,
                        (centre, n),
                        (0, -4),
                        &tick(n),
                        NOTE_SIZE,
                        (HPos::Center, VPos::Bottom),
                    )?;
                }
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    }

    fn draw_matrix<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        m: &RangeMeanMatrix,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let (width, _) = area.dim_in_pixel();
        let (plot_area, scale_area) = area.split_horizontally(width.saturating_sub(150));
        let ranges = m.range_bins().edges();
        let means = m.mean_bins().edges();
        let n_range = m.range_bins().n_bins();
        let n_mean = m.mean_bins().n_bins();
        let largest = m.counts().iter().copied().fold(0.0, f64::max);
        let mut chart = captioned(&plot_area, "Range–mean matrix", 100)
            .build_cartesian_2d(means[0]..means[n_mean], ranges[0]..ranges[n_range])?;
        styled_mesh(&mut chart)
            .disable_mesh()
            .x_desc(format!("mean of {}", self.quantity))
            .y_desc(format!("range of {}", self.quantity))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()?;
        let cell = |r: usize, c: usize| [(means[c], ranges[r]), (means[c + 1], ranges[r + 1])];
        let cells: Vec<(usize, usize, f64)> = (0..n_range)
            .flat_map(|r| (0..n_mean).map(move |c| (r, c)))
            .map(|(r, c)| (r, c, m.count(r, c)))
            .collect();
        chart.draw_series(cells.iter().filter(|x| x.2 > 0.0).map(|&(r, c, n)| {
            let fraction = if largest > 0.0 { n / largest } else { 0.0 };
            // An occupied cell is never as light as an empty one.
            Rectangle::new(cell(r, c), shade(0.12 + 0.88 * fraction).filled())
        }))?;
        chart.draw_series(cells.iter().map(|&(r, c, _)| Rectangle::new(cell(r, c), GRID.stroke_width(1))))?;
        if n_range.max(n_mean) <= NUMBERED_CELLS_UP_TO {
            for &(r, c, n) in cells.iter().filter(|x| x.2 > 0.0) {
                let centre = (0.5 * (means[c] + means[c + 1]), 0.5 * (ranges[r] + ranges[r + 1]));
                let fraction = if largest > 0.0 { n / largest } else { 0.0 };
                let colour = if 0.12 + 0.88 * fraction > 0.55 { WHITE } else { BLACK };
                let (x, y) = chart.backend_coord(&centre);
                let (bx, by) = plot_area.get_base_pixel();
                let font = style::text(NOTE_SIZE)
                    .color(&colour)
                    .pos(plotters::style::text_anchor::Pos::new(HPos::Center, VPos::Center));
                plot_area.draw(&Text::new(tick(n), (x - bx, y - by), font))?;
            }
        }
        draw_scale(&scale_area, largest)
    }
}

/// The colour scale beside the matrix: the shades from few to most cycles, with counts.
fn draw_scale<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, largest: f64) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (_, height) = area.dim_in_pixel();
    let (top, bottom) = (90i32, height as i32 - 110);
    let (left, right) = (14i32, 44i32);
    let steps = 40;
    for k in 0..steps {
        let f0 = k as f64 / steps as f64;
        let y0 = bottom - ((bottom - top) as f64 * f0) as i32;
        let y1 = bottom - ((bottom - top) as f64 * (k + 1) as f64 / steps as f64) as i32;
        area.draw(&Rectangle::new([(left, y1), (right, y0)], shade(0.12 + 0.88 * f0).filled()))?;
    }
    area.draw(&Rectangle::new([(left, top), (right, bottom)], style::AXIS.stroke_width(1)))?;
    let font = style::text(TICK_SIZE).pos(plotters::style::text_anchor::Pos::new(HPos::Left, VPos::Center));
    for value in round_ticks(largest, 4) {
        let f = if largest > 0.0 { value / largest } else { 0.0 };
        let y = bottom - ((bottom - top) as f64 * f) as i32;
        area.draw(&PathElement::new(vec![(right, y), (right + 6, y)], style::AXIS.stroke_width(1)))?;
        area.draw(&Text::new(tick(value), (right + 10, y), font.clone()))?;
    }
    let title = style::text(LABEL_SIZE).pos(plotters::style::text_anchor::Pos::new(HPos::Left, VPos::Bottom));
    area.draw(&Text::new("cycles", (left, top - 12), title))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shades_darken_monotonically() {
        let lightness = |c: RGBColor| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        let mut previous = u32::MAX;
        for k in 0..=20 {
            let l = lightness(shade(k as f64 / 20.0));
            assert!(l < previous, "shade {k} is not darker than the one before");
            previous = l;
        }
    }

    #[test]
    fn no_cycles_is_an_error() {
        let figure = RainflowFigure { title: "t".into(), quantity: "x".into(), cycles: vec![], bins: 10 };
        assert!(matches!(super::super::render_svg(&figure, None), Err(PlotError::NoData { .. })));
    }
}
