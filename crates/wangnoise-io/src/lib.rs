//! # wangnoise-io
//!
//! File formats of wangnoise maps (docs/formats.md): an image (8/16-bit PNG quantised over a
//! value range, or raw float32 OpenEXR / NumPy `.npy`) plus a JSON sidecar with the same stem
//! that tells a consumer everything needed to use the map without this program.
//!
//! Every file is written atomically (temporary file in the same directory, then rename), and
//! every read is checked against the sidecar; errors name the file and what is wrong.
//!
//! ```no_run
//! use wangnoise_io::{read_map, write_map, Format, MapImage, Sidecar, ValueRange};
//! # fn main() -> wangnoise_io::Result<()> {
//! let img = MapImage::grey(512, 512, vec![0.0; 512 * 512])?;
//! let range = ValueRange::new(-1.0, 1.0)?; // the noise's nominal range
//! let noise = serde_json::json!({"kind": "perlin"});
//! let sidecar = Sidecar::new(noise, 7, 2, 128, 16, 0, 512, 512, Format::Png16, range)?;
//! write_map("perlin.png", &img, &sidecar, Format::Png16)?; // perlin.png + perlin.json
//! let map = read_map("perlin.json")?;
//! # Ok(()) }
//! ```

mod atomic;
#[cfg(feature = "engine")]
pub mod engine;
mod error;
mod format;
#[doc(hidden)]
pub mod fuzz;
mod image;
#[cfg(feature = "engine")]
mod ktx2;
mod map;
mod noise_spec;
mod npy;
pub use npy::encode_u32 as npy_u32;
mod openexr;
mod png;
mod sidecar;
mod value;
mod volume;
mod zarr;

pub use atomic::{
    check_output, remove_temps_on_signals, same_file, write_bytes_atomic, write_text_atomic, StagedDir, NAMED_TEMP_ENV,
};
pub use error::{IoError, Result};
pub use format::{Format, FORMAT_NAMES};
pub use image::MapImage;
pub use map::{
    map_read_estimate, parse_sidecar, read_estimate, read_image, read_image_within, read_map, read_map_within,
    read_sidecar, sidecar_path_for, write_image, write_map, LoadedMap, DEFAULT_READ_LIMIT,
};
pub use noise_spec::{noise_json, spec_from_json, spec_from_sidecar};
pub use png::{write_png_grey8, write_png_rgb8};
pub use sidecar::{
    corner_tile_entries, tile_entries, CornerColors, Sidecar, TileEntry, ValueInfo, LAYOUT_CORNER_TORUS,
    LAYOUT_WEI2004, SIDECAR_FORMAT, SIDECAR_VERSION, STANDARD_FIELDS,
};
pub use value::ValueRange;
pub use volume::{
    check_volume_output, cube_entries, cube_sidecar_path, encode_volume, read_cube_map, read_volume_npy,
    volume_read_estimate, write_cube_map, write_volume, write_volume_npy, CubeEntry, CubeSidecar, CubeValues, Volume,
    CUBE_SIDECAR_FORMAT, CUBE_SIDECAR_VERSION, LAYOUT_WEI2004_3D, VOLUME_FORMATS_HELP,
};
#[cfg(feature = "zarr")]
pub use zarr::{check_store_output, ZarrWriter};
pub use zarr::{zarr_array_json, PlaneRecord, ZARR_ATTRS_FORMAT, ZARR_ATTRS_VERSION};
