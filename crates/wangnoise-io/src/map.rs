//! Maps on disk: an image plus its JSON sidecar with the same stem (`perlin.png` +
//! `perlin.json`), written atomically and read back with every fact cross-checked.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::atomic::{write_atomic, Staged};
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

/// Read one image of a known format without a sidecar; `range` turns PNG levels into values
/// and is ignored by the float formats.
pub fn read_image(path: impl AsRef<Path>, format: Format, range: ValueRange) -> Result<MapImage> {
    let path = path.as_ref();
    let bytes = fs::read(path).map_err(|e| IoError::io(path, "read", e))?;
    decode(&bytes, path, format, range)
}

fn decode(bytes: &[u8], path: &Path, format: Format, range: ValueRange) -> Result<MapImage> {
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
            let levels = png::decode(bytes, path)?;
            let bits = if format == Format::Png8 { 8 } else { 16 };
            if levels.bits != bits {
                return Err(IoError::bad_file(
                    path,
                    format!("PNG has {}-bit samples, but its encoding {format} means {bits}-bit", levels.bits),
                ));
            }
            levels.into_image(range)
        }
        Format::Exr => openexr::decode(bytes, path),
        Format::Npy => npy::decode(bytes, path),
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
    let json = sidecar.to_json_string()?;
    let json_path = sidecar_path_for(image_path);

    let staged_image = Staged::write(image_path, |out| encode(out, image_path, img, format, range))?;
    let staged_json = Staged::write(&json_path, |out| {
        out.write_all(json.as_bytes()).map_err(|e| IoError::io(&json_path, "write", e))
    })?;
    staged_image.commit()?;
    if let Err(e) = staged_json.commit() {
        // A new image beside an old sidecar would decode with the wrong range: better none.
        let _ = fs::remove_file(image_path);
        return Err(e);
    }
    Ok(())
}

/// Read and check a sidecar file.
pub fn read_sidecar(path: impl AsRef<Path>) -> Result<Sidecar> {
    let path = path.as_ref();
    let text = fs::read_to_string(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::InvalidData {
            IoError::bad_file(path, "sidecar is not UTF-8 text")
        } else {
            IoError::io(path, "read sidecar", e)
        }
    })?;
    let value: Value =
        serde_json::from_str(&text).map_err(|e| IoError::bad_file(path, format!("sidecar is not JSON: {e}")))?;
    let sidecar = Sidecar::from_json_value(value).map_err(|e| e.in_file(path))?;
    sidecar.validate().map_err(|e| e.in_file(path))?;
    Ok(sidecar)
}

/// Read a map given either its `.json` sidecar or its image file, and check the image
/// against the sidecar: file type, encoding, bit depth, size and channels.
pub fn read_map(path: impl AsRef<Path>) -> Result<LoadedMap> {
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
    let sidecar = read_sidecar(&sidecar_path)?;
    let format = sidecar.value.format().map_err(|e| e.in_file(&sidecar_path))?;
    let range = sidecar.value.range().map_err(|e| e.in_file(&sidecar_path))?;

    let (image_path, how) = match (&given_image, &sidecar.image) {
        (Some(p), _) => (p.clone(), "given"),
        (None, Some(name)) => (sidecar_path.with_file_name(name), "named by its `image` field"),
        (None, None) => (sidecar_path.with_extension(format.extension()), "same stem, extension of its encoding"),
    };
    let bytes = fs::read(&image_path).map_err(|e| {
        IoError::bad_file(&sidecar_path, format!("cannot read its image {} ({how}): {e}", image_path.display()))
    })?;
    let image = decode(&bytes, &image_path, format, range)?;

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
    Ok(LoadedMap { image, sidecar, image_path, sidecar_path })
}
