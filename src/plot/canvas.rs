//! Rendering a [`Figure`] to SVG text or PNG bytes, in memory.
//!
//! The figure draws itself on a `plotters` drawing area; this file picks the backend, checks
//! the size, and encodes the bitmap as an 8-bit RGB PNG with the `png` crate. It does not
//! write files.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::error::PlotError;
use super::font;

/// The size of a figure when none is asked for, px: wide enough for a report page, with
/// text that stays legible when shown at half size.
pub const DEFAULT_SIZE: (u32, u32) = (1200, 800);

/// The smallest side of a figure, px.
pub const MIN_SIDE: u32 = 200;

/// The largest side of a figure, px (a 10,000 × 10,000 PNG needs 300 MB while drawn).
pub const MAX_SIDE: u32 = 10_000;

/// The file formats a figure renders to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (text as text).
    Svg,
    /// A PNG bitmap (text drawn with the embedded font).
    Png,
}

impl Format {
    /// The format named by a file name's extension (`.svg`, `.png`, any case).
    pub fn from_file_name(name: &str) -> Option<Format> {
        let extension = name.rsplit_once('.')?.1.to_ascii_lowercase();
        match extension.as_str() {
            "svg" => Some(Format::Svg),
            "png" => Some(Format::Png),
            _ => None,
        }
    }
}

/// Something that can draw itself on a drawing area of any backend.
pub trait Figure {
    /// The size to draw at when none is asked for, px.
    fn default_size(&self) -> (u32, u32) {
        DEFAULT_SIZE
    }

    /// Draws the whole figure (title, panels, legends) on `root`, which is blank white.
    /// `format` says which backend `root` is, for the few things the two draw differently
    /// (see [`super::draw::draw_trace`]).
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        format: Format,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static;
}

fn checked_size(size: (u32, u32)) -> Result<(u32, u32), PlotError> {
    let ok = |side: u32| (MIN_SIDE..=MAX_SIDE).contains(&side);
    if ok(size.0) && ok(size.1) {
        Ok(size)
    } else {
        Err(PlotError::BadSize { width: size.0, height: size.1 })
    }
}

fn font_ready() -> Result<(), PlotError> {
    if font::ensure_registered() {
        Ok(())
    } else {
        Err(PlotError::Drawing { message: "the embedded font cannot be read".into() })
    }
}

/// Renders `figure` as an SVG document, at `size` or its default size.
pub fn render_svg<F: Figure>(figure: &F, size: Option<(u32, u32)>) -> Result<String, PlotError> {
    font_ready()?;
    let size = checked_size(size.unwrap_or_else(|| figure.default_size()))?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root, Format::Svg)?;
        root.present()?;
    }
    Ok(text)
}

/// Renders `figure` as PNG bytes, at `size` or its default size.
pub fn render_png<F: Figure>(figure: &F, size: Option<(u32, u32)>) -> Result<Vec<u8>, PlotError> {
    font_ready()?;
    let (width, height) = checked_size(size.unwrap_or_else(|| figure.default_size()))?;
    let mut pixels = vec![255u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        figure.draw(&root, Format::Png)?;
        root.present()?;
    }
    encode_png(&pixels, width, height)
}

/// Renders `figure` in `format`: SVG text as UTF-8 bytes, or PNG bytes.
pub fn render<F: Figure>(figure: &F, format: Format, size: Option<(u32, u32)>) -> Result<Vec<u8>, PlotError> {
    match format {
        Format::Svg => render_svg(figure, size).map(String::into_bytes),
        Format::Png => render_png(figure, size),
    }
}

/// Encodes 8-bit RGB pixels (row by row, top first) as a PNG.
fn encode_png(pixels: &[u8], width: u32, height: u32) -> Result<Vec<u8>, PlotError> {
    let fail = |e: png::EncodingError| PlotError::Encoding { message: e.to_string() };
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(fail)?;
        writer.write_image_data(pixels).map_err(fail)?;
        writer.finish().map_err(fail)?;
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_follows_the_extension() {
        assert_eq!(Format::from_file_name("a/b.svg"), Some(Format::Svg));
        assert_eq!(Format::from_file_name("B.PNG"), Some(Format::Png));
        assert_eq!(Format::from_file_name("b.pdf"), None);
        assert_eq!(Format::from_file_name("svg"), None);
    }

    #[test]
    fn sizes_outside_the_limits_are_errors() {
        assert!(checked_size((1200, 800)).is_ok());
        assert_eq!(checked_size((0, 800)), Err(PlotError::BadSize { width: 0, height: 800 }));
        assert!(checked_size((800, MAX_SIDE + 1)).is_err());
    }
}
