//! Entry points of the fuzz targets (`fuzz/`, run with cargo-fuzz on nightly) and of their
//! stable replay in `cargo test` (`tests/fuzz_corpus.rs`). Each takes arbitrary bytes and
//! must return, never panic, abort or allocate beyond its limit.

use std::path::Path;

use crate::format::Format;
use crate::map::{decode, SizeCheck};
use crate::value::ValueRange;

/// Memory the fuzzed readers may use: small, so that a size bomb shows as a refusal and each
/// run stays fast.
pub const LIMIT: u64 = 1 << 20;

/// The sidecar parser and checker on arbitrary text.
pub fn sidecar(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(s) = crate::parse_sidecar(text) {
            // A sidecar that parses writes back and parses again to the same.
            let again = crate::parse_sidecar(&s.to_json_string().expect("a valid sidecar serialises"));
            assert_eq!(again.ok().as_ref(), Some(&s), "sidecar did not round-trip");
        }
    }
}

/// The PNG, EXR and NPY readers on arbitrary bytes (each format tried).
pub fn image(data: &[u8]) {
    let range = ValueRange::new(-1.0, 1.0).expect("a valid range");
    let size = SizeCheck { path: Path::new("fuzz"), file_len: data.len() as u64, limit: LIMIT, expect: None };
    for format in [Format::Png8, Format::Png16, Format::Exr, Format::Npy] {
        if let Ok(img) = decode(data, &size, format, range) {
            img.check().expect("a decoded image is well-formed");
        }
    }
}
