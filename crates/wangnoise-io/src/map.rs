//! Maps on disk: an image plus its JSON sidecar with the same stem (`perlin.png` +
//! `perlin.json`), written atomically and read back with every fact cross-checked.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::atomic::{dir_of, write_atomic, DirLock, Staged};
use crate::error::{IoError, Result};
use crate::format::Format;
use crate::image::MapImage;
use crate::sidecar::Sidecar;
use crate::value::ValueRange;
use crate::{npy, openexr, png};

/// A map read back from disk.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedMap {
    pub image: MapImage,
    pub sidecar: Sidecar,
    pub image_path: PathBuf,
    pub sidecar_path: PathBuf,
}

/// The sidecar's path for an image path: same stem, `.json`.
pub fn sidecar_path_for(image_path: &Path) -> PathBuf {
    image_path.with_extension("json")
}

fn encode(out: &mut BufWriter<fs::File>, path: &Path, img: &MapImage, format: Format, range: ValueRange) -> Result<()> {
    match format {
        Format::Png8 => png::encode_map(out, path, img, range, 8),
        Format::Png16 => png::encode_map(out, path, img, range, 16),
        Format::Exr => openexr::encode(out, path, img),
        Format::Npy => npy::encode(out, path, img),
    }
}

/// Write one image atomically, without a sidecar. `range` is used by PNG only.
pub fn write_image(path: impl AsRef<Path>, img: &MapImage, format: Format, range: ValueRange) -> Result<()> {
    let path = path.as_ref();
    write_atomic(path, |out| encode(out, path, img, format, range))
}

/// Memory the readers may use by default (the CLI's default `--max-memory-mib`).
pub const DEFAULT_READ_LIMIT: u64 = wangnoise::raster::DEFAULT_MEMORY_LIMIT;

/// Peak bytes of reading an image of `samples` values from a file of `file_len` bytes: the
/// file, the decoder's buffer and the float values (at most 8 bytes a sample together).
pub fn read_estimate(file_len: u64, samples: u64) -> u64 {
    file_len.saturating_add(samples.saturating_mul(8))
}

/// Checks an image's declared size before any pixel is decoded: against the memory limit and,
/// for a map, against its sidecar.
pub(crate) struct SizeCheck<'a> {
    pub path: &'a Path,
    pub file_len: u64,
    pub limit: u64,
    pub expect: Option<(usize, usize)>,
}

impl SizeCheck<'_> {
    pub(crate) fn check(&self, width: u64, height: u64, channels: u64) -> Result<()> {
        if let Some((w, h)) = self.expect {
            if (width, height) != (w as u64, h as u64) {
                return Err(IoError::bad_file(
                    self.path,
                    format!("image is {width}x{height} pixels, but its sidecar says {w}x{h}"),
                ));
            }
        }
        let bytes = read_estimate(self.file_len, width.saturating_mul(height).saturating_mul(channels));
        if bytes > self.limit {
            return Err(IoError::TooLarge {
                path: self.path.to_path_buf(),
                what: format!("its {width}x{height} image of {channels} channel(s)"),
                bytes,
                limit: self.limit,
            });
        }
        Ok(())
    }
}

/// Read one image of a known format without a sidecar; `range` turns PNG levels into values
/// and is ignored by the float formats.
pub fn read_image(path: impl AsRef<Path>, format: Format, range: ValueRange) -> Result<MapImage> {
    read_image_within(path, format, range, DEFAULT_READ_LIMIT)
}

/// [`read_image`] refusing images whose reading needs more than `limit` bytes
/// ([`read_estimate`]), checked from the header before decoding.
pub fn read_image_within(path: impl AsRef<Path>, format: Format, range: ValueRange, limit: u64) -> Result<MapImage> {
    let path = path.as_ref();
    let bytes = read_file(path, limit)?;
    decode(&bytes, &SizeCheck { path, file_len: bytes.len() as u64, limit, expect: None }, format, range)
}

/// Read a whole regular file whose size is within `limit`.
fn read_file(path: &Path, limit: u64) -> Result<Vec<u8>> {
    let meta = fs::metadata(path).map_err(|e| IoError::io(path, "read", e))?;
    if !meta.is_file() {
        return Err(IoError::bad_file(path, "is not a regular file; accepted: an image file"));
    }
    if meta.len() > limit {
        return Err(IoError::TooLarge { path: path.to_path_buf(), what: "the file".into(), bytes: meta.len(), limit });
    }
    fs::read(path).map_err(|e| IoError::io(path, "read", e))
}

/// Decode a file already in memory, checking its declared size first.
pub(crate) fn decode(bytes: &[u8], size: &SizeCheck, format: Format, range: ValueRange) -> Result<MapImage> {
    let path = size.path;
    if bytes.is_empty() {
        return Err(IoError::bad_file(
            path,
            format!("the file is empty (0 bytes); expected {} file", kind(format.extension())),
        ));
    }
    let found = sniff(bytes);
    if found != Some(format.extension()) {
        let found = found.map_or("neither PNG, EXR nor NPY".to_string(), |f| format!("{} file", kind(f)));
        return Err(IoError::bad_file(
            path,
            format!("expected {} file ({format}), found {found}", kind(format.extension())),
        ));
    }
    match format {
        Format::Png8 | Format::Png16 => {
            let levels = png::decode(bytes, size)?;
            let bits = if format == Format::Png8 { 8 } else { 16 };
            if levels.bits != bits {
                return Err(IoError::bad_file(
                    path,
                    format!("PNG has {}-bit samples, but its encoding {format} means {bits}-bit", levels.bits),
                ));
            }
            levels.into_image(range)
        }
        Format::Exr => openexr::decode(bytes, size),
        Format::Npy => npy::decode(bytes, size),
    }
}

/// "a PNG", "an EXR", "an NPY", for messages.
fn kind(ext: &str) -> String {
    let article = if ext == "png" { "a" } else { "an" };
    format!("{article} {}", ext.to_uppercase())
}

/// The file type by its magic bytes, as the extension name.
fn sniff(bytes: &[u8]) -> Option<&'static str> {
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        Some("png")
    } else if bytes.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
        Some("exr")
    } else if bytes.starts_with(npy::MAGIC) {
        Some("npy")
    } else {
        None
    }
}

/// Write `img` to `image_path` in `format` and the sidecar beside it (same stem, `.json`).
///
/// The sidecar must be valid and agree with the image and format; the written copy also
/// records the image's file name (`image`) and channel count (`channels`). Both files are
/// complete on disk before either is renamed into place, so an error leaves neither a
/// half-written file nor a temporary one.
pub fn write_map(image_path: impl AsRef<Path>, img: &MapImage, sidecar: &Sidecar, format: Format) -> Result<()> {
    let image_path = image_path.as_ref();
    img.check()?;
    let ext = image_path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if ext.as_deref() != Some(format.extension()) {
        // Also keeps the image from colliding with its own `.json` sidecar.
        return Err(IoError::invalid(
            "image path",
            image_path.display(),
            format!("format {format} writes files ending in .{}", format.extension()),
        ));
    }
    sidecar.validate()?;
    if sidecar.value.encoding != format.encoding() {
        return Err(IoError::invalid(
            "format",
            format,
            format!(
                "the sidecar's value.encoding is {:?}; format {format} needs {:?}",
                sidecar.value.encoding,
                format.encoding()
            ),
        ));
    }
    if (img.width, img.height) != (sidecar.width as usize, sidecar.height as usize) {
        return Err(IoError::invalid(
            "image size",
            format!("{}x{}", img.width, img.height),
            format!("the sidecar says {}x{}", sidecar.width, sidecar.height),
        ));
    }
    let mut sidecar = sidecar.clone();
    match sidecar.extra.get("channels") {
        Some(c) if c.as_u64() != Some(img.channels as u64) => {
            return Err(IoError::invalid(
                "sidecar field channels",
                c,
                format!("the image has {} channel(s)", img.channels),
            ))
        }
        _ => {}
    }
    sidecar.extra.insert("channels".into(), Value::from(img.channels as u64));
    sidecar.image = image_path.file_name().and_then(|n| n.to_str()).map(String::from);
    let range = sidecar.value.range()?;
    let json_path = sidecar_path_for(image_path);

    let staged_image = Staged::write(image_path, |out| encode(out, image_path, img, format, range))?;
    // The sidecar names its image's bytes, so a reader can tell a broken pair (SIGKILL between
    // the two renames below leaves the new image beside the old sidecar) from a map.
    sidecar.image_crc32 = Some(staged_image.crc32()?);
    let json = sidecar.to_json_string()?;
    let staged_json = Staged::write(&json_path, |out| {
        out.write_all(json.as_bytes()).map_err(|e| IoError::io(&json_path, "write", e))
    })?;
    // Renamed as a pair under the folder's lock: two writers of the same map cannot leave one's
    // image beside the other's sidecar (the last complete pair wins).
    let _lock = DirLock::exclusive(dir_of(staged_image.target()));
    let image_target = staged_image.target().to_path_buf();
    staged_image.commit()?;
    if let Err(e) = staged_json.commit() {
        // A new image beside an old sidecar would decode with the wrong range: better none.
        let _ = fs::remove_file(image_target);
        return Err(e);
    }
    Ok(())
}

/// Largest sidecar read (a K = 16 sidecar with all its tiles is under 10 MiB).
const MAX_SIDECAR_BYTES: u64 = 64 << 20;

/// Read and check a sidecar file.
pub fn read_sidecar(path: impl AsRef<Path>) -> Result<Sidecar> {
    let path = path.as_ref();
    let meta = fs::metadata(path).map_err(|e| IoError::io(path, "read sidecar", e))?;
    if !meta.is_file() || meta.len() > MAX_SIDECAR_BYTES {
        return Err(IoError::bad_file(
            path,
            format!("is not a sidecar: accepted: a regular JSON file of at most {} MiB", MAX_SIDECAR_BYTES >> 20),
        ));
    }
    let text = fs::read_to_string(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::InvalidData {
            IoError::bad_file(path, "sidecar is not UTF-8 text")
        } else {
            IoError::io(path, "read sidecar", e)
        }
    })?;
    let value: Value =
        serde_json::from_str(&text).map_err(|e| IoError::bad_file(path, format!("sidecar is not JSON: {e}")))?;
    parse_sidecar_value(value).map_err(|e| e.in_file(path))
}

/// A sidecar from JSON text, checked (the fuzz target of the sidecar parser).
pub fn parse_sidecar(text: &str) -> Result<Sidecar> {
    let value: Value =
        serde_json::from_str(text).map_err(|e| IoError::invalid("sidecar", "text", format!("not JSON: {e}")))?;
    parse_sidecar_value(value)
}

fn parse_sidecar_value(value: Value) -> Result<Sidecar> {
    let sidecar = Sidecar::from_json_value(value)?;
    sidecar.validate()?;
    Ok(sidecar)
}

/// Peak bytes of reading the map a sidecar describes from an image file of `file_len` bytes.
pub fn map_read_estimate(sidecar: &Sidecar, file_len: u64) -> u64 {
    let channels = sidecar.extra.get("channels").and_then(Value::as_u64).unwrap_or(3);
    read_estimate(file_len, sidecar.width as u64 * sidecar.height as u64 * channels)
}

/// Read a map given either its `.json` sidecar or its image file, and check the image
/// against the sidecar: file type, encoding, bit depth, size and channels.
pub fn read_map(path: impl AsRef<Path>) -> Result<LoadedMap> {
    read_map_within(path, DEFAULT_READ_LIMIT)
}

/// [`read_map`] refusing maps whose reading needs more than `limit` bytes ([`read_estimate`]),
/// checked from the sidecar and the image's header before decoding.
pub fn read_map_within(path: impl AsRef<Path>, limit: u64) -> Result<LoadedMap> {
    let path = path.as_ref();
    let is_json = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let (sidecar_path, given_image) = if is_json {
        (path.to_path_buf(), None)
    } else {
        if !path.is_file() {
            return Err(IoError::io(
                path,
                "read map image",
                std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            ));
        }
        (sidecar_path_for(path), Some(path.to_path_buf()))
    };
    if given_image.is_some() && !sidecar_path.is_file() {
        return Err(IoError::bad_file(
            path,
            format!(
                "no sidecar {} beside it; a map image needs its JSON sidecar with the same stem",
                sidecar_path.display()
            ),
        ));
    }
    // Shared lock: a writer renaming a new pair waits until both files are read.
    let _lock = DirLock::shared(dir_of(&sidecar_path));
    let sidecar = read_sidecar(&sidecar_path)?;
    let format = sidecar.value.format().map_err(|e| e.in_file(&sidecar_path))?;
    let range = sidecar.value.range().map_err(|e| e.in_file(&sidecar_path))?;

    let (image_path, how) = match (&given_image, &sidecar.image) {
        (Some(p), _) => (p.clone(), "given"),
        (None, Some(name)) => (sidecar_path.with_file_name(name), "named by its `image` field"),
        (None, None) => (sidecar_path.with_extension(format.extension()), "same stem, extension of its encoding"),
    };
    let bytes = read_file(&image_path, limit).map_err(|e| match e {
        IoError::TooLarge { .. } => e,
        e => IoError::bad_file(&sidecar_path, format!("cannot read its image {} ({how}): {e}", image_path.display())),
    })?;
    let expect = Some((sidecar.width as usize, sidecar.height as usize));
    let size = SizeCheck { path: &image_path, file_len: bytes.len() as u64, limit, expect };
    let image = decode(&bytes, &size, format, range)?;

    if (image.width, image.height) != (sidecar.width as usize, sidecar.height as usize) {
        return Err(IoError::bad_file(
            &image_path,
            format!(
                "image is {}x{} pixels, but its sidecar {} says {}x{}",
                image.width,
                image.height,
                sidecar_path.display(),
                sidecar.width,
                sidecar.height
            ),
        ));
    }
    if let Some(c) = sidecar.extra.get("channels") {
        if c.as_u64() != Some(image.channels as u64) {
            return Err(IoError::bad_file(
                &image_path,
                format!(
                    "image has {} channel(s), but its sidecar {} says channels {c}",
                    image.channels,
                    sidecar_path.display()
                ),
            ));
        }
    }
    // Last, so that a wrong size or channel count is reported as such.
    if let Some(expected) = sidecar.image_crc32 {
        let found = crc32fast::hash(&bytes);
        if found != expected {
            return Err(IoError::bad_file(
                &image_path,
                format!(
                    "is not the image its sidecar {} was written with (CRC-32 {found:08x}, the sidecar says {expected:08x}): \
                     the pair was broken (a writer killed between writing the two files, or one file replaced); write the map again",
                    sidecar_path.display()
                ),
            ));
        }
    }
    Ok(LoadedMap { image, sidecar, image_path, sidecar_path })
}
