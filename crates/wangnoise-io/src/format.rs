//! The image formats a map can be stored in, and their names on the command line, in file
//! extensions and in the sidecar's `value.encoding`.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use crate::error::{IoError, Result};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// 8-bit PNG: values quantised over the sidecar's range to 0..=255.
    Png8,
    /// 16-bit PNG: values quantised over the sidecar's range to 0..=65535.
    Png16,
    /// OpenEXR, 32-bit float channels "Y" (grey) or "R", "G", "B": raw values.
    Exr,
    /// NumPy `.npy` v1.0, little-endian float32, shape (h, w) or (h, w, 3): raw values.
    Npy,
}

/// The accepted format names, for error and help messages.
pub const FORMAT_NAMES: &str = "png8, png16, exr, npy";

impl Format {
    pub const ALL: [Format; 4] = [Format::Png8, Format::Png16, Format::Exr, Format::Npy];

    /// The name used on the command line and by `FromStr`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Png8 => "png8",
            Format::Png16 => "png16",
            Format::Exr => "exr",
            Format::Npy => "npy",
        }
    }

    /// Peak bytes per sample of writing an image in this format: the float buffer (4) and what
    /// the encoder adds (PNG: rows only, NPY: a byte copy, EXR: a planar copy and its
    /// compressed chunks), rounded up; measured in tests/cli_memory.rs of the CLI.
    pub fn bytes_per_sample(self) -> u64 {
        match self {
            Format::Png8 | Format::Png16 | Format::Npy => 8,
            Format::Exr => 12,
        }
    }

    /// File extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png8 | Format::Png16 => "png",
            Format::Exr => "exr",
            Format::Npy => "npy",
        }
    }

    /// The sidecar's `value.encoding` for files of this format.
    pub fn encoding(self) -> &'static str {
        match self {
            Format::Png8 => "png8",
            Format::Png16 => "png16",
            Format::Exr => "exr-f32",
            Format::Npy => "npy-f32",
        }
    }

    /// Inverse of [`encoding`](Self::encoding).
    pub fn from_encoding(encoding: &str) -> Result<Format> {
        Format::ALL.into_iter().find(|f| f.encoding() == encoding).ok_or_else(|| {
            IoError::invalid(
                "value encoding",
                format!("{encoding:?}"),
                "accepted: \"png8\", \"png16\", \"exr-f32\", \"npy-f32\"",
            )
        })
    }

    /// The largest quantised level for PNG (255 or 65535); `None` for raw float formats.
    pub fn levels(self) -> Option<u32> {
        match self {
            Format::Png8 => Some(255),
            Format::Png16 => Some(65535),
            Format::Exr | Format::Npy => None,
        }
    }

    /// The format a file name asks for. `.png` means 16-bit: noise needs the precision, and
    /// 8-bit must be asked for by name.
    pub fn from_path(path: &Path) -> Result<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Format::Png16),
            Some("exr") => Ok(Format::Exr),
            Some("npy") => Ok(Format::Npy),
            _ => Err(IoError::invalid(
                "image file name",
                path.display(),
                "accepted extensions: .png (16-bit; name the format png8 for 8-bit), .exr, .npy",
            )),
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Format {
    type Err = IoError;

    fn from_str(s: &str) -> Result<Format> {
        let lower = s.to_ascii_lowercase();
        Format::ALL
            .into_iter()
            .find(|f| f.name() == lower)
            .ok_or_else(|| IoError::invalid("image format", format!("{s:?}"), format!("accepted: {FORMAT_NAMES}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for f in Format::ALL {
            assert_eq!(f.name().parse::<Format>().unwrap(), f);
            assert_eq!(f.to_string(), f.name());
            assert_eq!(Format::from_encoding(f.encoding()).unwrap(), f);
        }
        assert_eq!("PNG16".parse::<Format>().unwrap(), Format::Png16);
    }

    #[test]
    fn bad_names_say_what_is_accepted() {
        let e = "tiff".parse::<Format>().unwrap_err().to_string();
        assert!(e.contains("\"tiff\"") && e.contains("png8, png16, exr, npy"), "{e}");
        let e = Format::from_encoding("f16").unwrap_err().to_string();
        assert!(e.contains("\"f16\"") && e.contains("exr-f32"), "{e}");
    }

    #[test]
    fn from_path() {
        assert_eq!(Format::from_path(Path::new("a/perlin.png")).unwrap(), Format::Png16);
        assert_eq!(Format::from_path(Path::new("x.EXR")).unwrap(), Format::Exr);
        assert_eq!(Format::from_path(Path::new("x.npy")).unwrap(), Format::Npy);
        let e = Format::from_path(Path::new("x.tif")).unwrap_err().to_string();
        assert!(e.contains("x.tif") && e.contains(".exr"), "{e}");
        assert!(Format::from_path(Path::new("noext")).is_err());
    }
}
