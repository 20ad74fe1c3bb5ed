//! Errors of the raster layer. Nothing in this crate panics on user input: non-finite or
//! out-of-range values come back as a [`RasterError`].

use std::fmt;

/// What went wrong in a raster call.
#[derive(Debug, Clone, PartialEq)]
pub enum RasterError {
    /// A coordinate or parameter was NaN or infinite.
    NonFinite(&'static str),
    /// A canvas of zero width or height.
    EmptyCanvas,
    /// A canvas larger than [`crate::MAX_PIXELS`] pixels.
    CanvasTooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// A parameter outside its documented range.
    OutOfRange(String),
    /// The input would need more work than a stated limit (for exact coverage,
    /// [`crate::MAX_SWEEP_WORK`] edge-band steps); nothing was drawn. Supersampling the
    /// same input stays within its bounds.
    WorkLimit(String),
    /// Writing an image failed.
    Io(String),
}

impl fmt::Display for RasterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RasterError::NonFinite(what) => write!(f, "{what} is NaN or infinite"),
            RasterError::EmptyCanvas => write!(f, "canvas width and height must be at least 1"),
            RasterError::CanvasTooLarge { width, height } => write!(
                f,
                "canvas {width}x{height} exceeds the limit of {} pixels",
                crate::MAX_PIXELS
            ),
            RasterError::OutOfRange(msg) | RasterError::WorkLimit(msg) => write!(f, "{msg}"),
            RasterError::Io(msg) => write!(f, "{msg}"),
        }
    }
}

impl std::error::Error for RasterError {}
