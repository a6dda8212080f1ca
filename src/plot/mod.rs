//! Figures: values in, SVG or PNG bytes out. No file or terminal IO happens here; the CLI
//! (`stow plot`, `stow report`) reads the runs and writes the bytes.
//!
//! One file per figure kind, each a type that implements [`Figure`]:
//!
//! - `time_history.rs`: output time histories of a run, overlaid per unit, one panel per
//!   unit, events marked ([`TimeHistoryFigure`]; the seed paper's figures 15, 19–22).
//! - `material.rs`: cyclic stress–strain, strain–life and Smith–Watson–Topper curves of a
//!   material ([`MaterialFigure`]; figures 5–7).
//! - `rainflow.rs`: range histogram and range–mean matrix of counted cycles
//!   ([`RainflowFigure`]).
//! - `damage.rs`: damage and life per fatigue case and location ([`DamageFigure`]; figure 23).
//! - `top_view.rs`: 3-D cargos' boxes from above, the particles' paths inside the walls, their
//!   starts and wall strikes marked, on one scale across and up ([`TopViewFigure`]).
//! - `beside.rs`: two figures side by side in one image ([`Beside`]: time histories and the
//!   top view).
//!
//! Shared pieces: `canvas.rs` renders a figure to SVG text or PNG bytes ([`render`]),
//! `style.rs` holds the series styles (colour, line width, dash and marker, so series stay
//! distinguishable in greyscale) and text sizes, `font.rs` the embedded font, `decimate.rs`
//! the min/max reduction of long series to what a pixel column can show, `axis.rs` the
//! axis ranges and tick labels.
//!
//! Architecture invariants:
//!
//! - Pure: no IO, no clock, no environment. The same values give byte-identical SVG and
//!   PNG output.
//! - Text in PNGs is drawn with the font compiled into the binary (DejaVu Sans,
//!   `assets/fonts/`), never with system font libraries; SVGs name `sans-serif` and leave
//!   the glyphs to the viewer.
//! - No panics on user data: empty or non-finite series, degenerate ranges and impossible
//!   sizes are [`PlotError`]s.

mod axis;
mod beside;
mod canvas;
mod damage;
mod decimate;
mod draw;
mod error;
mod font;
mod material;
mod rainflow;
mod style;
mod time_history;
mod top_view;

pub use beside::Beside;
pub use canvas::{DEFAULT_SIZE, Figure, Format, MAX_SIDE, MIN_SIDE, render, render_svg};
pub use damage::{DamageBlock, DamageCase, DamageFigure};
pub use decimate::min_max_decimate;
pub use error::PlotError;
pub use material::MaterialFigure;
pub use rainflow::RainflowFigure;
pub use style::{Dash, Marker, SeriesStyle, series_style};
pub use time_history::{EventMark, EventMarkKind, Series, TimeHistoryFigure};
pub use top_view::{
    CargoView, ParticlePath, Ranges, TopViewFigure, WALL, equal_scale, thin_path, view_extent,
};
