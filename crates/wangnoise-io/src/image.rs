//! The in-memory map image every encoder takes and every decoder returns.

use crate::error::{IoError, Result};

/// A grey (1 channel) or RGB (3 channels) float image, rows top to bottom, channels interleaved.
#[derive(Debug, Clone, PartialEq)]
pub struct MapImage {
    pub width: usize,
    pub height: usize,
    /// 1 grey or 3 RGB.
    pub channels: usize,
    /// `width * height * channels` values, row-major, channels interleaved.
    pub data: Vec<f32>,
}

impl MapImage {
    pub fn new(width: usize, height: usize, channels: usize, data: Vec<f32>) -> Result<MapImage> {
        check_shape(width, height, channels, data.len())?;
        Ok(MapImage { width, height, channels, data })
    }

    pub fn grey(width: usize, height: usize, data: Vec<f32>) -> Result<MapImage> {
        MapImage::new(width, height, 1, data)
    }

    pub fn rgb(width: usize, height: usize, data: Vec<f32>) -> Result<MapImage> {
        MapImage::new(width, height, 3, data)
    }

    /// The channel values of pixel `(x, y)`. Panics outside the image, like slice indexing.
    pub fn pixel(&self, x: usize, y: usize) -> &[f32] {
        let i = (y * self.width + x) * self.channels;
        &self.data[i..i + self.channels]
    }

    /// Re-check the invariants: the fields are public, so encoders must not trust them.
    pub fn check(&self) -> Result<()> {
        check_shape(self.width, self.height, self.channels, self.data.len())
    }
}

fn check_shape(width: usize, height: usize, channels: usize, len: usize) -> Result<()> {
    if channels != 1 && channels != 3 {
        return Err(IoError::invalid("channel count", channels, "accepted: 1 (grey) or 3 (RGB)"));
    }
    if width == 0 || height == 0 {
        return Err(IoError::invalid("image size", format!("{width}x{height}"), "accepted: at least 1x1 pixels"));
    }
    let want = width.checked_mul(height).and_then(|n| n.checked_mul(channels));
    if want != Some(len) {
        let want = want.map_or("more than fits in memory".to_string(), |n| n.to_string());
        return Err(IoError::invalid(
            "image data length",
            len,
            format!("a {width}x{height} image of {channels} channel(s) holds {want} values"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validates_length_and_channels() {
        assert!(MapImage::grey(2, 3, vec![0.0; 6]).is_ok());
        let e = MapImage::rgb(2, 3, vec![0.0; 6]).unwrap_err().to_string();
        assert!(e.contains("length 6") && e.contains("18 values"), "{e}");
        let e = MapImage::new(2, 2, 4, vec![0.0; 16]).unwrap_err().to_string();
        assert!(e.contains("channel count 4"), "{e}");
        assert!(MapImage::grey(0, 0, vec![]).is_err());
        assert!(MapImage::grey(usize::MAX, 2, vec![]).is_err());
    }

    #[test]
    fn pixel_indexing() {
        let img = MapImage::rgb(2, 1, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        assert_eq!(img.pixel(1, 0), &[4.0, 5.0, 6.0]);
    }
}
