//! Zarr v3 stores of planes (docs/formats.md, "Zarr stores"): the attributes that describe a
//! plane (shared by the CLI and the Python package), and, with the `zarr` feature, a writer of
//! the one kind of store the CLI writes: a 2D float32 array in a regular grid of chunks, each
//! chunk little-endian bytes compressed with zstd.
//!
//! The writer fills a hidden folder beside the target and renames it into place when every
//! chunk is written, so a half-written store never appears under the final name; an existing
//! store under that name is swapped out atomically (Linux `renameat2(RENAME_EXCHANGE)`) and
//! removed. A store is a folder this module creates; the folder it goes in must exist.

use serde_json::{json, Map, Value};
use wangnoise::field::{NoiseSpec, TilingSpec};
use wangnoise::tiling::TileKind;

use crate::noise_spec::noise_json;

/// The `format` of the `wangnoise` attribute object of a store.
pub const ZARR_ATTRS_FORMAT: &str = "wangnoise-zarr";
/// Its version: readers refuse larger ones.
pub const ZARR_ATTRS_VERSION: u32 = 1;

/// What a store holds, for its `wangnoise` attribute: enough to render any region again.
#[derive(Debug, Clone)]
pub struct PlaneRecord {
    pub spec: NoiseSpec,
    /// `unbounded`, `periodic:P`, `wang-map` or `wang-plane`, as the faces spell it.
    pub addressing: String,
    /// The tiling with its band resolved (`Some`), with Wang addressing.
    pub tiling: Option<TilingSpec>,
    /// Tile mapping and its seed, with `wang-plane`.
    pub mapping: Option<(String, u32)>,
    /// Plane pixel (x, y) of the array's element [0, 0].
    pub origin: (i64, i64),
    /// Value range (min, max) and how it was found: `nominal` or `measured`.
    pub value: (f64, f64, &'static str),
    /// The map the plane was read from (its image name and encoding), if any.
    pub map: Option<Value>,
}

impl PlaneRecord {
    /// The store's attributes: `{"wangnoise": {...}}`.
    pub fn attributes(&self) -> Value {
        let mut m = Map::new();
        m.insert("format".into(), json!(ZARR_ATTRS_FORMAT));
        m.insert("version".into(), json!(ZARR_ATTRS_VERSION));
        m.insert("generator".into(), json!(concat!("wangnoise ", env!("CARGO_PKG_VERSION"))));
        m.insert("noise".into(), noise_json(&self.spec));
        m.insert("seed".into(), json!(self.spec.seed));
        m.insert("cell_size".into(), json!(self.spec.cell_size));
        m.insert("addressing".into(), json!(self.addressing));
        if let Some(t) = self.tiling {
            m.insert("colors".into(), json!(t.colors));
            m.insert("tile_size".into(), json!(t.tile_size));
            m.insert("band".into(), json!(t.band));
            if t.kind != TileKind::Edge {
                m.insert("tile_kind".into(), json!(t.kind.name()));
            }
        }
        if let Some((mapping, seed)) = &self.mapping {
            m.insert("mapping".into(), json!(mapping));
            m.insert("mapping_seed".into(), json!(seed));
        }
        m.insert("origin".into(), json!([self.origin.0, self.origin.1]));
        m.insert("pixel_center".into(), json!(0.5));
        m.insert("value".into(), json!({"min": self.value.0, "max": self.value.1, "range": self.value.2}));
        m.insert("map".into(), self.map.clone().unwrap_or(Value::Null));
        json!({ "wangnoise": Value::Object(m) })
    }
}

/// The `zarr.json` of a 2D float32 array of `shape = [height, width]` in chunks of
/// `chunk = [rows, columns]`, zstd at `level`, with `attributes`.
pub fn zarr_array_json(shape: [u64; 2], chunk: [u32; 2], level: i32, attributes: &Value) -> Value {
    json!({
        "zarr_format": 3,
        "node_type": "array",
        "shape": shape,
        "data_type": "float32",
        "chunk_grid": {"name": "regular", "configuration": {"chunk_shape": chunk}},
        "chunk_key_encoding": {"name": "default", "configuration": {"separator": "/"}},
        "fill_value": 0.0,
        "codecs": [
            {"name": "bytes", "configuration": {"endian": "little"}},
            {"name": "zstd", "configuration": {"level": level, "checksum": false}}
        ],
        "attributes": attributes,
        "dimension_names": ["y", "x"],
        "storage_transformers": []
    })
}

#[cfg(feature = "zarr")]
pub use writer::{check_store_output, ZarrWriter};

#[cfg(feature = "zarr")]
mod writer {
    use std::fs;
    use std::path::{Path, PathBuf};

    use serde_json::Value;

    use super::zarr_array_json;
    use crate::atomic::{dir_of, register, temp_name, unregister};
    use crate::error::{IoError, Result};

    /// Check before any work that a store can be written at `target`: a new name, or an
    /// existing Zarr v3 store (a folder with a `zarr.json`), which the new one replaces.
    pub fn check_store_output(target: &Path) -> Result<()> {
        if target.file_name().is_none() {
            return Err(IoError::invalid("output path", target.display(), "accepted: a path that ends in a name"));
        }
        let meta = match fs::symlink_metadata(target) {
            Ok(m) => m,
            Err(_) => return Ok(()),
        };
        let accepted =
            "accepted: a new name, or an existing Zarr v3 store (a folder with a zarr.json), which is replaced";
        if !meta.is_dir() {
            let what = if meta.file_type().is_symlink() { "a symlink" } else { "a file" };
            return Err(IoError::invalid("output", target.display(), format!("it is {what}; {accepted}")));
        }
        let is_v3 = fs::read_to_string(target.join("zarr.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<Value>(&t).ok())
            .is_some_and(|v| v.get("zarr_format") == Some(&Value::from(3)));
        if !is_v3 {
            return Err(IoError::invalid(
                "output",
                target.display(),
                format!("it is a folder that is not a Zarr v3 store; {accepted}"),
            ));
        }
        Ok(())
    }

    /// A store being written: chunks go into a hidden folder beside the target, and
    /// [`ZarrWriter::finish`] writes `zarr.json` and moves the folder into place. Dropped
    /// unfinished, the folder is removed.
    #[derive(Debug)]
    pub struct ZarrWriter {
        target: PathBuf,
        temp: PathBuf,
        shape: [u64; 2],
        chunk: [u32; 2],
        level: i32,
        done: bool,
    }

    impl ZarrWriter {
        /// Start a store of `shape = [height, width]` float32 in chunks of `chunk = [rows,
        /// columns]`, zstd at `level`.
        pub fn create(target: &Path, shape: [u64; 2], chunk: [u32; 2], level: i32) -> Result<ZarrWriter> {
            check_store_output(target)?;
            if chunk[0] == 0 || chunk[1] == 0 {
                return Err(IoError::invalid(
                    "chunk shape",
                    format!("{}x{}", chunk[1], chunk[0]),
                    "accepted: at least 1x1",
                ));
            }
            let temp = temp_name(target);
            register(&temp);
            if let Err(e) = fs::create_dir(&temp) {
                unregister(&temp);
                let dir = dir_of(target);
                if !dir.is_dir() {
                    return Err(IoError::bad_file(
                        target,
                        format!("cannot write: directory {} does not exist", dir.display()),
                    ));
                }
                return Err(IoError::io(target, "create a temporary folder to write", e));
            }
            let w = ZarrWriter { target: target.to_path_buf(), temp, shape, chunk, level, done: false };
            fs::create_dir(w.temp.join("c")).map_err(|e| IoError::io(target, "create the chunk folder of", e))?;
            Ok(w)
        }

        /// Chunks per axis: (rows of chunks, columns of chunks).
        pub fn grid(&self) -> (u64, u64) {
            (self.shape[0].div_ceil(self.chunk[0] as u64), self.shape[1].div_ceil(self.chunk[1] as u64))
        }

        /// Compress and write chunk (`row`, `col`): `data` is the whole chunk, `rows x columns`
        /// samples in row order (edge chunks padded, as Zarr stores them); `scratch` is reused
        /// for the compressed bytes. Returns the bytes written.
        pub fn write_chunk(&self, row: u64, col: u64, data: &[f32], scratch: &mut Vec<u8>) -> Result<u64> {
            let n = self.chunk[0] as usize * self.chunk[1] as usize;
            assert_eq!(data.len(), n, "a chunk is written whole");
            let bytes = le_bytes(data);
            scratch.clear();
            scratch.reserve(zstd::zstd_safe::compress_bound(bytes.len()));
            zstd::bulk::Compressor::new(self.level)
                .and_then(|mut c| c.compress_to_buffer(&bytes[..], scratch))
                .map_err(|e| IoError::io(&self.target, "compress a chunk of", e))?;
            // Never create_dir_all: a folder removed under us (a signal) must not come back.
            let dir = self.temp.join("c").join(row.to_string());
            match fs::create_dir(&dir) {
                Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => {
                    return Err(IoError::io(&self.target, "create a chunk folder of", e))
                }
                _ => {}
            }
            fs::write(dir.join(col.to_string()), &scratch[..])
                .map_err(|e| IoError::io(&self.target, "write a chunk of", e))?;
            Ok(scratch.len() as u64)
        }

        /// Write `zarr.json` with `attributes`, flush everything to disk and move the store
        /// into place (swapping out an existing store, which is then removed).
        pub fn finish(mut self, attributes: &Value) -> Result<()> {
            let meta = zarr_array_json(self.shape, self.chunk, self.level, attributes);
            let text = serde_json::to_string_pretty(&meta).expect("JSON values serialise");
            fs::write(self.temp.join("zarr.json"), text)
                .map_err(|e| IoError::io(&self.target, "write zarr.json of", e))?;
            sync_folder(&self.temp);
            if fs::symlink_metadata(&self.target).is_ok() {
                check_store_output(&self.target)?;
                if exchange(&self.temp, &self.target) {
                    // The old store now lies under the temporary name.
                    let _ = fs::remove_dir_all(&self.temp);
                    unregister(&self.temp);
                    self.done = true;
                    return Ok(());
                }
                // No atomic exchange: move the old store aside, the new one in, remove the old.
                let old = temp_name(&self.target);
                register(&old);
                fs::rename(&self.target, &old)
                    .map_err(|e| IoError::io(&self.target, "move the old store aside at", e))?;
                let r = fs::rename(&self.temp, &self.target);
                let _ = fs::remove_dir_all(&old);
                unregister(&old);
                r.map_err(|e| IoError::io(&self.target, "move the finished store into place at", e))?;
            } else {
                fs::rename(&self.temp, &self.target)
                    .map_err(|e| IoError::io(&self.target, "move the finished store into place at", e))?;
            }
            unregister(&self.temp);
            self.done = true;
            Ok(())
        }
    }

    impl Drop for ZarrWriter {
        fn drop(&mut self) {
            if !self.done {
                let _ = fs::remove_dir_all(&self.temp);
                unregister(&self.temp);
            }
        }
    }

    /// Samples as little-endian bytes (a view on little-endian machines).
    fn le_bytes(data: &[f32]) -> std::borrow::Cow<'_, [u8]> {
        #[cfg(target_endian = "little")]
        {
            // SAFETY: f32 has no padding and any byte is a valid u8; the view lives as long as
            // `data`.
            std::borrow::Cow::Borrowed(unsafe {
                std::slice::from_raw_parts(data.as_ptr() as *const u8, std::mem::size_of_val(data))
            })
        }
        #[cfg(not(target_endian = "little"))]
        std::borrow::Cow::Owned(data.iter().flat_map(|v| v.to_le_bytes()).collect())
    }

    /// Flush the file system the store is on (one call for every chunk, rather than one
    /// `fsync` each). Best effort.
    fn sync_folder(dir: &Path) {
        #[cfg(target_os = "linux")]
        if let Ok(f) = fs::File::open(dir) {
            use std::os::unix::io::AsRawFd;
            // SAFETY: syncfs on a descriptor we own.
            unsafe { libc::syncfs(f.as_raw_fd()) };
        }
        #[cfg(not(target_os = "linux"))]
        let _ = dir;
    }

    /// Swap two paths atomically (Linux `renameat2` with `RENAME_EXCHANGE`); false where the
    /// kernel or file system cannot.
    fn exchange(a: &Path, b: &Path) -> bool {
        #[cfg(target_os = "linux")]
        {
            use std::ffi::CString;
            use std::os::unix::ffi::OsStrExt;
            let (Ok(ca), Ok(cb)) = (CString::new(a.as_os_str().as_bytes()), CString::new(b.as_os_str().as_bytes()))
            else {
                return false;
            };
            const RENAME_EXCHANGE: libc::c_uint = 2;
            // SAFETY: both are valid NUL-terminated paths; the call only reads them.
            let rc = unsafe {
                libc::syscall(
                    libc::SYS_renameat2,
                    libc::AT_FDCWD,
                    ca.as_ptr(),
                    libc::AT_FDCWD,
                    cb.as_ptr(),
                    RENAME_EXCHANGE,
                )
            };
            rc == 0
        }
        #[cfg(not(target_os = "linux"))]
        {
            let _ = (a, b);
            false
        }
    }
}
