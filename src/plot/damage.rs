//! Damage and life per fatigue case and location (the seed paper's figure 23): for each
//! fatigue block, one row of two panels. Left, the damage per duty cycle as bars, grouped by
//! case, one bar per location, each marked with its change against the first case; right,
//! the life in duty cycles at the critical location with the safety factor's range as a
//! whisker, and a line at one duty cycle.
//!
//! The numbers come from `run::fatigue`; this file draws them and computes nothing.

use plotters::coord::Shift;
use plotters::element::{DashedPathElement, EmptyElement};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::axis::{extent, tick};
use super::canvas::{Figure, Format};
use super::draw::{captioned, draw_legend, styled_mesh, text_at};
use super::error::PlotError;
use super::style::{EVENT, NOTE_SIZE, TICK_SIZE, series_style};

/// One case of a block.
#[derive(Debug, Clone, PartialEq)]
pub struct DamageCase {
    /// The case's name.
    pub name: String,
    /// Damage per duty cycle at each location (the block's location order).
    pub damage_by_location: Vec<f64>,
    /// Life at the critical location, duty cycles (infinite without damage).
    pub life: f64,
    /// Life with the safety factors, `(life / hi, life / lo)`.
    pub life_safety: Option<(f64, f64)>,
    /// Damage against the first case, percent.
    pub change_pct: Option<f64>,
}

/// One fatigue block.
#[derive(Debug, Clone, PartialEq)]
pub struct DamageBlock {
    /// The block's name.
    pub name: String,
    /// The material as written, if any.
    pub material: Option<String>,
    /// The location names.
    pub locations: Vec<String>,
    /// The critical location.
    pub critical: String,
    /// The cases, the reference first.
    pub cases: Vec<DamageCase>,
}

/// Damage and life of every fatigue block of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct DamageFigure {
    /// The figure's title.
    pub title: String,
    /// The blocks.
    pub blocks: Vec<DamageBlock>,
}

impl Figure for DamageFigure {
    fn default_size(&self) -> (u32, u32) {
        (1400, (110 + 560 * self.blocks.len().max(1) as u32).min(3000))
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _format: Format,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        if self.blocks.is_empty() || self.blocks.iter().any(|b| b.cases.is_empty()) {
            return Err(PlotError::NoData { what: "no fatigue cases".into() });
        }
        let body = super::draw::titled(root, &self.title)?;
        let rows = body.split_evenly((self.blocks.len(), 1));
        for (row, block) in rows.iter().zip(&self.blocks) {
            let (width, _) = row.dim_in_pixel();
            let (left, right) = row.split_horizontally(width * 55 / 100);
            draw_damage(&left, block)?;
            draw_life(&right, block)?;
        }
        Ok(())
    }
}

/// The x position of bar `location` of case `case` among `n_locations` bars per case.
fn bar_span(case: usize, location: usize, n_locations: usize) -> (f64, f64) {
    let width = 0.7 / n_locations as f64;
    let left = case as f64 - 0.35 + width * location as f64;
    (left + 0.06 * width, left + 0.94 * width)
}

fn block_caption(block: &DamageBlock, what: &str) -> String {
    match &block.material {
        Some(m) => format!("{}: {what} ({m})", block.name),
        None => format!("{}: {what}", block.name),
    }
}

fn draw_damage<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    block: &DamageBlock,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let n_cases = block.cases.len();
    let n_locations = block.locations.len().max(1);
    let all = block.cases.iter().flat_map(|c| c.damage_by_location.iter().copied());
    let (_, high) = extent(all)
        .ok_or_else(|| PlotError::NoData { what: format!("`{}` has no damage values", block.name) })?;
    if high < 0.0 {
        return Err(PlotError::NotFinite { what: format!("the damage of `{}`", block.name) });
    }
    // Room above the tallest bar for its labels, and the failure line in view when near.
    let top = (if high > 0.0 { high * 1.5 } else { 1.0 }).max(if high > 0.6 { 1.2 } else { 0.0 });
    let mut chart = captioned(area, block_caption(block, "damage per duty cycle"), 96)
        .build_cartesian_2d(-0.5..(n_cases as f64 - 0.5), 0.0..top)?;
    styled_mesh(&mut chart)
        .disable_x_mesh()
        .x_labels(0)
        .x_desc("case")
        .y_desc("damage per duty cycle [-]")
        .y_label_formatter(&|v| tick(*v))
        .draw()?;
    for l in 0..n_locations {
        let s = series_style(2 * l + 1);
        let fill = s.color;
        let name = block.locations.get(l).cloned().unwrap_or_default();
        let bars: Vec<[(f64, f64); 2]> = block
            .cases
            .iter()
            .enumerate()
            .map(|(c, case)| {
                let (x0, x1) = bar_span(c, l, n_locations);
                [(x0, 0.0), (x1, case.damage_by_location.get(l).copied().unwrap_or(0.0))]
            })
            .collect();
        let label = if name == block.critical { format!("{name} (critical)") } else { name };
        chart
            .draw_series(bars.iter().map(|b| Rectangle::new(*b, fill.mix(0.8).filled())))?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x + 6, y - 9), (x + 40, y + 9)], fill.mix(0.8).filled()));
        chart.draw_series(bars.iter().map(|b| Rectangle::new(*b, BLACK.stroke_width(1))))?;
        for (bar, case) in bars.iter().zip(&block.cases) {
            let damage = bar[1].1;
            let change = case.change_pct.map(|p| format!("  {p:+.0}%")).unwrap_or_default();
            let centre = 0.5 * (bar[0].0 + bar[1].0);
            text_at(
                area,
                &chart,
                (centre, damage),
                (0, -6),
                &format!("{}{change}", tick(damage)),
                NOTE_SIZE + 2.0,
                (HPos::Center, VPos::Bottom),
            )?;
        }
    }
    if top >= 1.0 {
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                vec![(-0.5, 1.0), (n_cases as f64 - 0.5, 1.0)],
                10,
                6,
                EVENT.stroke_width(2),
            )))?
            .label("failure: damage 1 per duty cycle")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 44, y)], EVENT.stroke_width(2)));
    }
    for (c, case) in block.cases.iter().enumerate() {
        text_at(area, &chart, (c as f64, 0.0), (0, 12), &case.name, TICK_SIZE, (HPos::Center, VPos::Top))?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
}

fn draw_life<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, block: &DamageBlock) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let n_cases = block.cases.len();
    let finite = block.cases.iter().flat_map(|c| {
        let safety = c.life_safety.map_or([f64::NAN, f64::NAN], |(a, b)| [a, b]);
        [c.life, safety[0], safety[1]]
    });
    let high = extent(finite).map_or(1.0, |(_, h)| h).max(1.0);
    let top = high * 1.5;
    let mut chart = captioned(area, format!("life at {}", block.critical), 96)
        .build_cartesian_2d(-0.5..(n_cases as f64 - 0.5), 0.0..top)?;
    styled_mesh(&mut chart)
        .disable_x_mesh()
        .x_labels(0)
        .x_desc("case")
        .y_desc("life [duty cycles]")
        .y_label_formatter(&|v| tick(*v))
        .draw()?;
    let s = series_style(5);
    let fill = s.color;
    let bars: Vec<(usize, [(f64, f64); 2])> = block
        .cases
        .iter()
        .enumerate()
        .filter(|(_, c)| c.life.is_finite())
        .map(|(i, c)| (i, [(i as f64 - 0.25, 0.0), (i as f64 + 0.25, c.life)]))
        .collect();
    chart
        .draw_series(bars.iter().map(|(_, b)| Rectangle::new(*b, fill.mix(0.45).filled())))?
        .label("life")
        .legend(move |(x, y)| Rectangle::new([(x + 6, y - 9), (x + 40, y + 9)], fill.mix(0.45).filled()));
    chart.draw_series(bars.iter().map(|(_, b)| Rectangle::new(*b, BLACK.stroke_width(1))))?;
    let whiskers: Vec<(f64, f64, f64)> = block
        .cases
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            c.life_safety.filter(|(a, b)| a.is_finite() && b.is_finite()).map(|(a, b)| (i as f64, a, b))
        })
        .collect();
    if !whiskers.is_empty() {
        // Separate two-point segments: `plotters` fills a thick path that turns back on
        // itself badly in a bitmap.
        let pen = BLACK.stroke_width(3);
        let segments = |x: f64, a: f64, b: f64| {
            [[(x - 0.08, a), (x + 0.08, a)], [(x, a), (x, b)], [(x - 0.08, b), (x + 0.08, b)]]
        };
        chart
            .draw_series(
                whiskers
                    .iter()
                    .flat_map(|&(x, a, b)| segments(x, a, b))
                    .map(|s| PathElement::new(s.to_vec(), pen)),
            )?
            .label("with the safety factor")
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(16, -9), (28, -9)], pen)
                    + PathElement::new(vec![(22, -9), (22, 9)], pen)
                    + PathElement::new(vec![(16, 9), (28, 9)], pen)
            });
    }
    chart
        .draw_series(std::iter::once(DashedPathElement::new(
            vec![(-0.5, 1.0), (n_cases as f64 - 0.5, 1.0)],
            10,
            6,
            EVENT.stroke_width(2),
        )))?
        .label("one duty cycle")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 44, y)], EVENT.stroke_width(2)));
    for (i, case) in block.cases.iter().enumerate() {
        text_at(area, &chart, (i as f64, 0.0), (0, 12), &case.name, TICK_SIZE, (HPos::Center, VPos::Top))?;
        let life = if case.life.is_finite() {
            tick(case.life)
        } else if case.life.is_nan() {
            "no life (pseudo-damage)".into()
        } else {
            "infinite".into()
        };
        let text = match case.life_safety {
            Some((a, b)) if a.is_finite() && b.is_finite() => format!("{life} ({} .. {})", tick(a), tick(b)),
            _ => life,
        };
        let y = if case.life.is_finite() { case.life } else { 0.0 };
        text_at(area, &chart, (i as f64, y), (0, -6), &text, NOTE_SIZE + 2.0, (HPos::Center, VPos::Bottom))?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_of_a_case_sit_side_by_side_inside_its_slot() {
        for n in 1..5 {
            let mut previous = -0.35;
            for l in 0..n {
                let (a, b) = bar_span(2, l, n);
                assert!(a >= 2.0 - 0.35 && b <= 2.0 + 0.35);
                assert!(a >= previous && b > a);
                previous = b;
            }
        }
    }

    #[test]
    fn no_cases_is_an_error() {
        let figure = DamageFigure { title: "t".into(), blocks: vec![] };
        assert!(matches!(super::super::render_svg(&figure, None), Err(PlotError::NoData { .. })));
    }
}
