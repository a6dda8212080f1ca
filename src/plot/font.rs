//! The font every figure's text is measured and (in PNGs) drawn with: DejaVu Sans, compiled
//! into the binary from `assets/fonts/DejaVuSans.ttf` (its licence is beside it).
//!
//! `plotters` keeps registered fonts in a process-wide table; [`ensure_registered`] fills it
//! once. That table is the one piece of global state here, and it is written once with the
//! same bytes, so it cannot make two renders differ.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

/// The family name figures ask for; SVG viewers substitute their own sans-serif font.
pub const FAMILY: &str = "sans-serif";

/// DejaVu Sans, Book.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font with `plotters` (once per process). `false` if the font
/// could not be parsed, which would be a broken build.
pub fn ensure_registered() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED.get_or_init(|| register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_embedded_font_parses() {
        assert!(super::ensure_registered());
        assert!(super::ensure_registered(), "registering twice is harmless");
    }
}
