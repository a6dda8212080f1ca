//! Helpers for the figure and report tests: a scratch folder per test, running the binary,
//! and reading SVG and PNG files back (well-formed XML, decoded pixels).
//!
//! Nothing here decides what is right: the tests that use it do.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::crate_root;

/// A fresh, empty scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("stow-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the temp folder is writable");
    dir
}

/// Runs `stow` in the crate root.
pub fn stow(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stow"))
        .args(args)
        .current_dir(crate_root())
        .env_remove("NO_COLOR")
        .output()
        .expect("the stow binary runs")
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// What an SVG file holds, as far as the tests look.
#[derive(Debug)]
pub struct SvgSummary {
    /// `width`, `height` of the root.
    pub size: (u32, u32),
    /// The text of every `<text>` element, trimmed.
    pub texts: Vec<String>,
    /// The `stroke` colour and the number of points of every `<polyline>`.
    pub polylines: Vec<(String, usize)>,
    /// The `fill` colour of every `<rect>`.
    pub rect_fills: Vec<String>,
}

/// Parses an SVG document (it must be well-formed XML with an `<svg>` root).
pub fn parse_svg(text: &str) -> SvgSummary {
    let doc =
        roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("the SVG is not well-formed XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "the root element is not <svg>");
    let size = |a: &str| root.attribute(a).and_then(|v| v.parse().ok()).unwrap_or(0);
    let texts = root
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    let polylines = root
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let stroke = n.attribute("stroke").unwrap_or("").to_string();
            (stroke, n.attribute("points").map_or(0, |p| p.split_whitespace().count()))
        })
        .collect();
    let rect_fills = root
        .descendants()
        .filter(|n| n.has_tag_name("rect"))
        .filter_map(|n| n.attribute("fill").map(str::to_string))
        .collect();
    SvgSummary { size: (size("width"), size("height")), texts, polylines, rect_fills }
}

impl SvgSummary {
    /// Whether some `<text>` is exactly `text`.
    pub fn has_text(&self, text: &str) -> bool {
        self.texts.iter().any(|t| t == text)
    }

    /// The polylines of this stroke colour with more than `points` points (a series, not a
    /// legend entry or a marker outline).
    pub fn long_polylines(&self, stroke: &str, points: usize) -> usize {
        self.polylines.iter().filter(|(s, n)| s == stroke && *n > points).count()
    }
}

/// A decoded PNG: its size and its RGB pixels.
pub struct Picture {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// RGB, row by row.
    pub rgb: Vec<u8>,
}

impl Picture {
    /// The number of distinct colours.
    pub fn colours(&self) -> usize {
        let mut seen: Vec<[u8; 3]> = self.rgb.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
        seen.sort_unstable();
        seen.dedup();
        seen.len()
    }

    /// The share of pixels that are not white.
    pub fn ink(&self) -> f64 {
        let total = self.rgb.len() / 3;
        let inked = self.rgb.chunks_exact(3).filter(|p| p != &[255, 255, 255]).count();
        inked as f64 / total as f64
    }

    /// Whether some pixel has exactly this colour.
    pub fn has_colour(&self, rgb: [u8; 3]) -> bool {
        self.rgb.chunks_exact(3).any(|p| p == rgb)
    }
}

/// Decodes a PNG file (signature, header and data are checked by the decoder), as RGB.
pub fn read_png(path: &Path) -> Picture {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    decode_png(&bytes)
}

/// Decodes PNG bytes as RGB (RGBA loses its alpha).
pub fn decode_png(bytes: &[u8]) -> Picture {
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG signature");
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().expect("a valid PNG header");
    let mut buffer = vec![0; reader.output_buffer_size().expect("a PNG of a sane size")];
    let info = reader.next_frame(&mut buffer).expect("valid PNG data");
    let data = &buffer[..info.buffer_size()];
    let rgb = match info.color_type {
        png::ColorType::Rgb => data.to_vec(),
        png::ColorType::Rgba => data.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect(),
        png::ColorType::Grayscale => data.iter().flat_map(|&g| [g, g, g]).collect(),
        png::ColorType::GrayscaleAlpha => data.chunks_exact(2).flat_map(|p| [p[0], p[0], p[0]]).collect(),
        other => panic!("unexpected PNG colour type {other:?}"),
    };
    Picture { width: info.width, height: info.height, rgb }
}
