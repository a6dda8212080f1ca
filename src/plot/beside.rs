//! Two figures side by side in one image: `stow plot run` of a scenario with 3-D cargo draws
//! its time histories on the left and the top view on the right.
//!
//! Each figure draws itself, title and all, on its part of the image; the parts' widths are
//! in the ratio of the figures' default widths, and the image is as tall as the taller.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::canvas::{Figure, Format};
use super::error::PlotError;

/// `left` and `right` in one image.
#[derive(Debug, Clone, PartialEq)]
pub struct Beside<L, R> {
    /// The figure on the left.
    pub left: L,
    /// The figure on the right.
    pub right: R,
}

impl<L: Figure, R: Figure> Beside<L, R> {
    /// Where the right figure starts, px from the left edge of an image `width` wide.
    pub fn split_at(&self, width: u32) -> u32 {
        let (l, r) = (self.left.default_size().0, self.right.default_size().0);
        let share = f64::from(l) / f64::from((l + r).max(1));
        (f64::from(width) * share).round() as u32
    }
}

impl<L: Figure, R: Figure> Figure for Beside<L, R> {
    fn default_size(&self) -> (u32, u32) {
        let (l, r) = (self.left.default_size(), self.right.default_size());
        (l.0 + r.0, l.1.max(r.1))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, format: Format) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let (width, _) = root.dim_in_pixel();
        let (left, right) = root.split_horizontally(self.split_at(width));
        self.left.draw(&left, format)?;
        self.right.draw(&right, format)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{CargoView, ParticlePath, Series, TimeHistoryFigure, TopViewFigure, render_svg};

    #[test]
    fn both_figures_are_drawn_in_widths_of_their_default_ratio() {
        let times: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.02).collect();
        let history = TimeHistoryFigure {
            title: "the histories".into(),
            series: vec![Series { name: "y".into(), unit: "m".into(), values: times.clone(), times }],
            events: vec![],
            window: None,
        };
        let top = TopViewFigure {
            title: "the top view".into(),
            cargos: vec![CargoView {
                caption: "cargo c in box".into(),
                walls: Some([-0.3, 0.3, -0.2, 0.2]),
                paths: vec![ParticlePath {
                    name: "body".into(),
                    points: vec![(0.0, 0.0), (0.1, 0.2)],
                    strikes: vec![],
                }],
            }],
        };
        let both = Beside { left: history.clone(), right: top.clone() };
        let (w, h) = both.default_size();
        assert_eq!(w, history.default_size().0 + top.default_size().0);
        assert_eq!(h, history.default_size().1.max(top.default_size().1));
        assert_eq!(both.split_at(2100), 1200);
        let svg = render_svg(&both, None).expect("drawn");
        assert!(svg.contains("the histories") && svg.contains("the top view"), "both titles");
    }
}
