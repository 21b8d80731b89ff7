//! PNG: values quantised over a range to 8 or 16 bits, grey or RGB; and plain 8-bit pictures
//! for the gallery.

use std::io::{Cursor, Write};
use std::path::Path;

use image::codecs::png::{PngDecoder, PngEncoder};
use image::{ColorType, ExtendedColorType, ImageDecoder, ImageEncoder};

use crate::atomic::write_atomic;
use crate::error::{IoError, Result};
use crate::image::MapImage;
use crate::map::SizeCheck;
use crate::value::ValueRange;

/// Encode `img` quantised to `bits` (8 or 16) over `range`, one row at a time: no copy of the
/// whole image is made (the memory estimate of docs/usage.md counts the float image only once
/// more), and the compressed stream goes out as it is made.
pub(crate) fn encode_map(w: impl Write, path: &Path, img: &MapImage, range: ValueRange, bits: u32) -> Result<()> {
    img.check()?;
    let (width, height) = dims_u32(path, img.width, img.height)?;
    let fail = |e: png::EncodingError| IoError::bad_file(path, format!("cannot encode PNG: {e}"));
    let mut enc = png::Encoder::new(w, width, height);
    enc.set_color(if img.channels == 1 { png::ColorType::Grayscale } else { png::ColorType::Rgb });
    enc.set_depth(if bits == 8 { png::BitDepth::Eight } else { png::BitDepth::Sixteen });
    enc.set_compression(png::Compression::Balanced);
    enc.set_filter(png::Filter::Adaptive);
    let mut writer = enc.write_header().map_err(fail)?;
    let mut stream = writer.stream_writer().map_err(fail)?;
    let row_len = img.width * img.channels;
    let mut row = Vec::with_capacity(row_len * (bits as usize / 8));
    let io = |e: std::io::Error| IoError::io(path, "write", e);
    for values in img.data.chunks_exact(row_len) {
        row.clear();
        if bits == 8 {
            row.extend(values.iter().map(|&v| range.quantise(v, 255) as u8));
        } else {
            // PNG stores 16-bit samples big-endian.
            row.extend(values.iter().flat_map(|&v| (range.quantise(v, 65535) as u16).to_be_bytes()));
        }
        stream.write_all(&row).map_err(io)?;
    }
    stream.finish().map_err(fail)
}

fn encode_raw(
    w: impl Write,
    path: &Path,
    bytes: &[u8],
    width: u32,
    height: u32,
    color: ExtendedColorType,
) -> Result<()> {
    PngEncoder::new(w)
        .write_image(bytes, width, height, color)
        .map_err(|e| IoError::bad_file(path, format!("cannot encode PNG: {e}")))
}

fn dims_u32(path: &Path, width: usize, height: usize) -> Result<(u32, u32)> {
    match (u32::try_from(width), u32::try_from(height)) {
        (Ok(w), Ok(h)) => Ok((w, h)),
        _ => Err(IoError::invalid(
            "PNG size",
            format!("{width}x{height} for {}", path.display()),
            "accepted: sides up to 4294967295 pixels",
        )),
    }
}

/// Stored levels of a grey or RGB PNG, before any value range is applied.
#[derive(Debug)]
pub(crate) struct PngLevels {
    pub width: usize,
    pub height: usize,
    pub channels: usize,
    /// 8 or 16.
    pub bits: u32,
    pub samples: Vec<u16>,
}

impl PngLevels {
    pub(crate) fn into_image(self, range: ValueRange) -> Result<MapImage> {
        let levels = if self.bits == 8 { 255 } else { 65535 };
        let data = self.samples.iter().map(|&q| range.dequantise(q as u32, levels)).collect();
        MapImage::new(self.width, self.height, self.channels, data)
    }
}

pub(crate) fn decode(bytes: &[u8], size: &SizeCheck) -> Result<PngLevels> {
    let path = size.path;
    let bad = |e: image::ImageError| IoError::bad_file(path, format!("not a readable PNG: {e}"));
    // The decoder's own allocations stay within the limit too (its row buffers, chunks).
    let mut limits = image::Limits::no_limits();
    limits.max_alloc = Some(size.limit);
    let decoder = PngDecoder::with_limits(Cursor::new(bytes), limits).map_err(bad)?;
    let (width, height) = decoder.dimensions();
    let (channels, bits) = match decoder.color_type() {
        ColorType::L8 => (1, 8),
        ColorType::Rgb8 => (3, 8),
        ColorType::L16 => (1, 16),
        ColorType::Rgb16 => (3, 16),
        other => {
            return Err(IoError::bad_file(
                path,
                format!("PNG holds {other:?} pixels; accepted: grey or RGB, 8 or 16 bits, no alpha"),
            ))
        }
    };
    // Before allocating: a 74-byte header may declare a picture of terabytes.
    size.check(width as u64, height as u64, channels as u64)?;
    let mut buf = vec![0u8; decoder.total_bytes() as usize];
    decoder.read_image(&mut buf).map_err(bad)?;
    let samples = if bits == 8 {
        buf.iter().map(|&b| b as u16).collect()
    } else {
        // The decoder hands 16-bit samples back in native byte order.
        buf.chunks_exact(2).map(|c| u16::from_ne_bytes([c[0], c[1]])).collect()
    };
    Ok(PngLevels { width: width as usize, height: height as usize, channels, bits, samples })
}

/// Write an 8-bit RGB picture (`width * height * 3` bytes) atomically.
pub fn write_png_rgb8(path: impl AsRef<Path>, width: usize, height: usize, rgb: &[u8]) -> Result<()> {
    write_png8(path.as_ref(), width, height, rgb, 3)
}

/// Write an 8-bit grey picture (`width * height` bytes) atomically.
pub fn write_png_grey8(path: impl AsRef<Path>, width: usize, height: usize, grey: &[u8]) -> Result<()> {
    write_png8(path.as_ref(), width, height, grey, 1)
}

fn write_png8(path: &Path, width: usize, height: usize, bytes: &[u8], channels: usize) -> Result<()> {
    let want = width.checked_mul(height).and_then(|n| n.checked_mul(channels));
    if want != Some(bytes.len()) || width == 0 || height == 0 {
        return Err(IoError::invalid(
            "picture data length",
            bytes.len(),
            format!(
                "a {width}x{height} picture of {channels} channel(s) needs width * height * {channels} bytes, at least 1x1, for {}",
                path.display()
            ),
        ));
    }
    let (w, h) = dims_u32(path, width, height)?;
    let color = if channels == 1 { ExtendedColorType::L8 } else { ExtendedColorType::Rgb8 };
    write_atomic(path, |out| encode_raw(out, path, bytes, w, h, color))
}
