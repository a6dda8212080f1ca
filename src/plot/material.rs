//! A material's curves (the seed paper's figures 5–7): the cyclic stress–strain curve
//! (Ramberg–Osgood) with the elastic line, the strain–life curve with its elastic and
//! plastic parts (log–log, against reversals 2N), the Smith–Watson–Topper curve (log–log),
//! and a table of the constants, in a 2 × 2 grid.
//!
//! The curves are evaluated with `crate::fatigue`'s own functions, so the figure shows what
//! the damage calculation uses. This file draws; it computes no life.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{decades, log_tick, tick};
use super::canvas::{Figure, Format};
use super::draw::{captioned, draw_curve, draw_legend, styled_mesh};
use super::error::PlotError;
use super::style::{self, EVENT, LABEL_SIZE, LEGEND_SIZE, series_style};
use crate::fatigue::{Material, cyclic_stress, strain_amplitude, swt_parameter};

/// Points per curve: smooth at any size.
const CURVE_POINTS: usize = 240;

/// The largest strain of the cyclic stress–strain panel.
const STRAIN_MAX: f64 = 0.01;

/// Reversals 2N from 10⁰ to this on the life panels.
const REVERSALS_MAX: f64 = 1e8;

/// A material's curves and constants.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialFigure {
    /// The figure's title.
    pub title: String,
    /// The constants (valid: see `Material::validate`).
    pub material: Material,
}

impl Figure for MaterialFigure {
    fn default_size(&self) -> (u32, u32) {
        (1400, 1100)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        _format: Format,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        self.material.validate().map_err(|e| PlotError::NotFinite { what: format!("the material: {e}") })?;
        let body = super::draw::titled(root, &self.title)?;
        let areas = body.split_evenly((2, 2));
        self.draw_cyclic(&areas[0])?;
        self.draw_strain_life(&areas[1])?;
        self.draw_swt(&areas[2])?;
        self.draw_constants(&areas[3])?;
        Ok(())
    }
}

/// `n` points from `low` to `high`, evenly spaced in the logarithm.
fn log_space(low: f64, high: f64, n: usize) -> impl Iterator<Item = f64> {
    let (a, b) = (low.ln(), high.ln());
    (0..n).map(move |k| (a + (b - a) * k as f64 / (n - 1) as f64).exp())
}

impl MaterialFigure {
    fn draw_cyclic<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let m = &self.material;
        let cyclic: Vec<(f64, f64)> = (0..CURVE_POINTS)
            .map(|k| {
                let strain = STRAIN_MAX * k as f64 / (CURVE_POINTS - 1) as f64;
                (strain * 100.0, cyclic_stress(m, strain) / 1e6)
            })
            .collect();
        let stress_max = cyclic.iter().map(|p| p.1).fold(0.0, f64::max) * 1.25;
        // The elastic line up to where it leaves the panel.
        let elastic_end = (stress_max * 1e6 / m.modulus).min(STRAIN_MAX);
        let elastic: Vec<(f64, f64)> = (0..CURVE_POINTS / 4)
            .map(|k| {
                let strain = elastic_end * k as f64 / (CURVE_POINTS / 4 - 1) as f64;
                (strain * 100.0, strain * m.modulus / 1e6)
            })
            .collect();
        let mut chart = captioned(area, "Cyclic stress–strain", 96)
            .build_cartesian_2d(0.0..STRAIN_MAX * 100.0, 0.0..stress_max)?;
        styled_mesh(&mut chart)
            .x_desc("strain amplitude εa [%]")
            .y_desc("stress amplitude σa [MPa]")
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .draw()?;
        draw_curve(&mut chart, &cyclic, series_style(0), "cyclic curve (Ramberg–Osgood)")?;
        draw_curve(&mut chart, &elastic, series_style(1), "elastic, σ = E·ε")?;
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)
    }

    fn draw_strain_life<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let m = &self.material;
        let reversals: Vec<f64> = log_space(1.0, REVERSALS_MAX, CURVE_POINTS).collect();
        let total: Vec<(f64, f64)> = reversals.iter().map(|&r| (r, strain_amplitude(m, r / 2.0))).collect();
        let elastic: Vec<(f64, f64)> =
            reversals.iter().map(|&r| (r, m.sigma_f / m.modulus * r.powf(m.b))).collect();
        let plastic: Vec<(f64, f64)> = reversals.iter().map(|&r| (r, m.eps_f * r.powf(m.c))).collect();
        let low = total.last().map_or(1e-4, |p| p.1) * 0.5;
        let high = total.first().map_or(1.0, |p| p.1);
        let y = decades(low, high, "the strain amplitudes")?;
        // The plastic part falls far below the total at long lives: clip it at the axis.
        let plastic: Vec<(f64, f64)> = plastic.into_iter().filter(|p| p.1 >= y.0).collect();
        let mut chart = captioned(area, "Strain–life (Coffin–Manson–Basquin)", 96)
            .build_cartesian_2d((1.0..REVERSALS_MAX).log_scale(), (y.0..y.1).log_scale())?;
        styled_mesh(&mut chart)
            .x_desc("reversals to failure 2N")
            .y_desc("strain amplitude εa [-]")
            .x_label_formatter(&|v| log_tick(*v))
            .y_label_formatter(&|v| log_tick(*v))
            .draw()?;
        draw_curve(&mut chart, &total, series_style(0), "total εa")?;
        draw_curve(&mut chart, &elastic, series_style(1), "elastic (σ'f/E)(2N)^b")?;
        draw_curve(&mut chart, &plastic, series_style(2), "plastic ε'f(2N)^c")?;
        self.draw_endurance(&mut chart, y)?;
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    }

    fn draw_swt<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let m = &self.material;
        let curve: Vec<(f64, f64)> = log_space(1.0, REVERSALS_MAX, CURVE_POINTS)
            .map(|r| (r, swt_parameter(m, r / 2.0) / 1e6))
            .collect();
        let low = curve.last().map_or(1e-3, |p| p.1) * 0.5;
        let high = curve.first().map_or(1.0, |p| p.1);
        let y = decades(low, high, "the SWT parameter")?;
        let mut chart = captioned(area, "Smith–Watson–Topper", 96)
            .build_cartesian_2d((1.0..REVERSALS_MAX).log_scale(), (y.0..y.1).log_scale())?;
        styled_mesh(&mut chart)
            .x_desc("reversals to failure 2N")
            .y_desc("σmax·εa [MPa]")
            .x_label_formatter(&|v| log_tick(*v))
            .y_label_formatter(&|v| log_tick(*v))
            .draw()?;
        draw_curve(&mut chart, &curve, series_style(0), "σmax·εa = (σ'f²/E)(2N)^2b + σ'f ε'f (2N)^(b+c)")?;
        self.draw_endurance(&mut chart, y)?;
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    }

    /// A vertical line at the endurance life, when it is on the axis.
    fn draw_endurance<'a, DB, X, Y>(
        &self,
        chart: &mut ChartContext<'a, DB, plotters::coord::cartesian::Cartesian2d<X, Y>>,
        y: (f64, f64),
    ) -> Result<(), PlotError>
    where
        DB: DrawingBackend + 'a,
        DB::ErrorType: 'static,
        X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
        Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    {
        let reversals = 2.0 * self.material.endurance;
        if reversals.is_finite() && reversals > 1.0 && reversals < REVERSALS_MAX {
            chart
                .draw_series(std::iter::once(plotters::element::DashedPathElement::new(
                    vec![(reversals, y.0), (reversals, y.1)],
                    8,
                    6,
                    EVENT.stroke_width(2),
                )))?
                .label(format!("endurance 2N_D = {}", log_tick(reversals)))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 44, y)], EVENT.stroke_width(2)));
        }
        Ok(())
    }

    fn draw_constants<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let m = &self.material;
        let endurance =
            if m.endurance.is_finite() { format!("{} cycles", tick(m.endurance)) } else { "none".into() };
        let rows = [
            ("E", format!("{} MPa", tick(m.modulus / 1e6)), "Young's modulus"),
            ("σ'f", format!("{} MPa", tick(m.sigma_f / 1e6)), "fatigue strength coefficient"),
            ("b", tick(m.b), "fatigue strength exponent"),
            ("ε'f", tick(m.eps_f), "fatigue ductility coefficient"),
            ("c", tick(m.c), "fatigue ductility exponent"),
            ("K'", format!("{} MPa", tick(m.k_cyclic / 1e6)), "cyclic strength coefficient"),
            ("n'", tick(m.n_cyclic), "cyclic hardening exponent"),
            ("N_D", endurance, "endurance life"),
        ];
        let (width, height) = area.dim_in_pixel();
        let left = (width as i32) / 10;
        let top = (height as i32) / 8;
        let line = (LEGEND_SIZE * 1.6) as i32;
        let font = style::text(LABEL_SIZE + 2.0).pos(Pos::new(HPos::Left, VPos::Top));
        area.draw(&Text::new("Constants", (left, top), font))?;
        for (k, (symbol, value, meaning)) in rows.iter().enumerate() {
            let y = top + (k as i32 + 2) * line;
            let font = style::text(LEGEND_SIZE).pos(Pos::new(HPos::Left, VPos::Top));
            area.draw(&Text::new(symbol.to_string(), (left, y), font.clone()))?;
            area.draw(&Text::new(value.clone(), (left + 80, y), font.clone()))?;
            area.draw(&Text::new(meaning.to_string(), (left + 260, y), font))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_space_runs_from_end_to_end() {
        let v: Vec<f64> = log_space(1.0, 1e8, 9).collect();
        assert_eq!(v.len(), 9);
        for (k, x) in v.iter().enumerate() {
            assert!((x / 10f64.powi(k as i32) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn an_invalid_material_is_an_error() {
        let mut material = Material::steel_uml(300e6, 210e9).unwrap();
        material.b = 0.1;
        let figure = MaterialFigure { title: "bad".into(), material };
        assert!(super::super::render_svg(&figure, None).is_err());
    }
}
