//! Why a figure could not be drawn. Every message text is in the one `Display` impl.

use std::fmt;

/// A figure that could not be drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum PlotError {
    /// The figure has nothing to draw: no series, or series without samples.
    NoData {
        /// What is missing, e.g. "the run recorded no samples".
        what: String,
    },
    /// A value needed for an axis is not finite.
    NotFinite {
        /// Which quantity.
        what: String,
    },
    /// The requested size is outside what can be drawn.
    BadSize {
        /// Width asked for, px.
        width: u32,
        /// Height asked for, px.
        height: u32,
    },
    /// The drawing library failed (should not happen with the built-in backends).
    Drawing {
        /// Its message.
        message: String,
    },
    /// Encoding the PNG failed.
    Encoding {
        /// The encoder's message.
        message: String,
    },
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlotError::NoData { what } => write!(f, "nothing to plot: {what}"),
            PlotError::NotFinite { what } => write!(f, "cannot plot {what}: it is not a finite number"),
            PlotError::BadSize { width, height } => write!(
                f,
                "a figure of {width} × {height} px cannot be drawn: each side must be from {} to {} px",
                super::MIN_SIDE,
                super::MAX_SIDE
            ),
            PlotError::Drawing { message } => write!(f, "drawing the figure failed: {message}"),
            PlotError::Encoding { message } => write!(f, "encoding the PNG failed: {message}"),
        }
    }
}

impl std::error::Error for PlotError {}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        PlotError::Drawing { message: e.to_string() }
    }
}
