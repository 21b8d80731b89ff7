//! Analysis of rendered maps and planes (invariants 2 and 6 of docs/design.md, the paper's §7.1):
//! periodograms and radially averaged spectra ([`spectrum`]), value histograms
//! ([`histogram`]), seam statistics ([`seams`]) and the repetition index of a surface
//! ([`repetition`]), plus pictures of them ([`picture`]). Definitions: `docs/analysis.md`.
//!
//! Everything works on single-channel `f32` images in `f64` arithmetic and is deterministic on
//! any thread count.

mod fft;
pub mod histogram;
pub mod picture;
pub mod repetition;
pub mod seams;
pub mod spectrum;

pub use fft::smooth_size;
pub use histogram::{common_range, DiffNorm, Histogram};
pub use repetition::{
    autocorrelation, autocorrelations, repetition_in, repetition_index, repetition_indices, Autocorrelation,
    Repetition, RepetitionParams,
};
pub use seams::{seam_stats, SeamStats};
pub use spectrum::{Periodogram, RadialSpectrum, Window};

use crate::error::{Error, Result};

/// A borrowed single-channel image, rows top to bottom.
#[derive(Debug, Clone, Copy)]
pub struct ImageRef<'a> {
    data: &'a [f32],
    width: usize,
    height: usize,
}

impl<'a> ImageRef<'a> {
    /// The `width x height` image in `data`; refuses an empty image or a buffer of another length.
    pub fn new(data: &'a [f32], width: usize, height: usize) -> Result<Self> {
        if width == 0 || height == 0 || width.checked_mul(height) != Some(data.len()) {
            return Err(Error::invalid(
                "image buffer",
                format!("{} values", data.len()),
                format!("a {width}x{height} image (at least 1x1) holds width * height values"),
            ));
        }
        Ok(ImageRef { data, width, height })
    }
    /// The values, `width * height` of them, row by row.
    pub fn data(&self) -> &'a [f32] {
        self.data
    }
    /// Columns, in pixels.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Rows, in pixels.
    pub fn height(&self) -> usize {
        self.height
    }
    /// The mean value, in f64.
    pub fn mean(&self) -> f64 {
        self.data.iter().map(|&v| v as f64).sum::<f64>() / self.data.len() as f64
    }
}

/// Rec. 709 luma of interleaved RGB (what the analysis of a color map reads).
pub fn luma(rgb: &[f32]) -> Vec<f32> {
    rgb.chunks_exact(3).map(|p| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]).collect()
}
