//! OpenEXR: raw 32-bit float values, channel "Y" for grey and "R", "G", "B" for color.
//! (Named `openexr` so the module does not shadow the `exr` crate.)

use std::io::{Cursor, Seek, Write};
use std::path::Path;

use exr::prelude::*;

use crate::error::{IoError, Result};
use crate::image::MapImage;
use crate::map::SizeCheck;

/// ZIP over 16 scan lines: lossless, read by every EXR reader, and written in increasing line
/// order so the bytes do not depend on thread timing.
const ENCODING: Encoding = Encoding::SMALL_LOSSLESS;

/// Files below this many bytes are decoded without a thread pool.
const SMALL_FILE: usize = 1 << 20;

pub(crate) fn encode(w: impl Write + Seek, path: &Path, img: &MapImage) -> Result<()> {
    img.check()?;
    let names: &[&str] = if img.channels == 1 { &["Y"] } else { &["R", "G", "B"] };
    let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = names
        .iter()
        .enumerate()
        .map(|(c, name)| {
            // EXR stores channels planar: pick every `channels`-th value.
            let plane = img.data.iter().skip(c).step_by(img.channels).copied().collect();
            AnyChannel::new(*name, FlatSamples::F32(plane))
        })
        .collect();
    let layer = Layer::new((img.width, img.height), LayerAttributes::default(), ENCODING, AnyChannels::sort(channels));
    Image::from_layer(layer)
        .write()
        .to_buffered(w)
        .map_err(|e| IoError::bad_file(path, format!("cannot encode EXR: {e}")))
}

pub(crate) fn decode(bytes: &[u8], size: &SizeCheck) -> Result<MapImage> {
    let path = size.path;
    // The declared sizes first, before the decoder allocates for them.
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false)
        .map_err(|e| IoError::bad_file(path, format!("not a readable EXR: {e}")))?;
    let header = meta.headers.first().ok_or_else(|| IoError::bad_file(path, "EXR has no layer"))?;
    let samples: u64 = meta.headers.iter().map(|h| h.layer_size.area() as u64 * h.channels.list.len() as u64).sum();
    let (w, h) = (header.layer_size.width() as u64, header.layer_size.height() as u64);
    size.check(w, h, samples / (w * h).max(1))?;
    let reader = read().no_deep_data().largest_resolution_level().all_channels().first_valid_layer().all_attributes();
    // Small files decode on this thread: a thread pool for them costs more than it saves.
    let reader = if bytes.len() < SMALL_FILE { reader.non_parallel() } else { reader };
    let image = reader
        .from_buffered(Cursor::new(bytes))
        .map_err(|e| IoError::bad_file(path, format!("not a readable EXR: {e}")))?;
    let layer = image.layer_data;
    let list = &layer.channel_data.list;
    let find = |name: &str| list.iter().find(|c| c.name.eq(name));
    let planes: Vec<&AnyChannel<FlatSamples>> = match (find("R"), find("G"), find("B"), find("Y")) {
        (Some(r), Some(g), Some(b), _) => vec![r, g, b],
        (_, _, _, Some(y)) => vec![y],
        _ => {
            let names: Vec<String> = list.iter().map(|c| c.name.to_string()).collect();
            return Err(IoError::bad_file(
                path,
                format!("EXR has channels [{}]; accepted: \"Y\" (grey) or \"R\", \"G\", \"B\"", names.join(", ")),
            ));
        }
    };
    let (width, height) = (layer.size.width(), layer.size.height());
    let mut data = vec![0.0f32; width * height * planes.len()];
    for (c, ch) in planes.iter().enumerate() {
        let FlatSamples::F32(values) = &ch.sample_data else {
            return Err(IoError::bad_file(
                path,
                format!(
                    "EXR channel \"{}\" holds {} samples; accepted: 32-bit float",
                    ch.name,
                    sample_kind(&ch.sample_data)
                ),
            ));
        };
        for (d, &v) in data.iter_mut().skip(c).step_by(planes.len()).zip(values) {
            *d = v;
        }
    }
    MapImage::new(width, height, planes.len(), data)
}

fn sample_kind(s: &FlatSamples) -> &'static str {
    match s {
        FlatSamples::F16(_) => "16-bit float",
        FlatSamples::F32(_) => "32-bit float",
        FlatSamples::U32(_) => "32-bit integer",
    }
}
