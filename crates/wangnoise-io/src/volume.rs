//! Volumes (3D float32 arrays) as NumPy `.npy` files of shape `(z, y, x)` or KTX2 3D textures
//! (R32_SFLOAT, `pixelDepth` > 0; feature `engine`), and the cube map: a volume with a JSON
//! sidecar of its own format, `wangnoise-cubes` (docs/formats.md, "Cube maps"). The extension
//! chooses the encoding. Written through temp file + rename; read with the sizes checked before
//! any voxel is decoded.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;
use wangnoise::tiling::CubeLayout;

use crate::atomic::{write_bytes_atomic, write_text_atomic};
use crate::error::{IoError, Result};
use crate::npy::{header_with_shape, read_header, show, Lit};
use crate::value::ValueRange;

/// A block of voxels, x fastest, then y, then z.
#[derive(Debug, Clone, PartialEq)]
pub struct Volume {
    /// Voxels along x, y and z.
    pub size: [usize; 3],
    /// `size[0] * size[1] * size[2]` values.
    pub data: Vec<f32>,
}

impl Volume {
    /// A volume of `size` voxels holding `data`.
    pub fn new(size: [usize; 3], data: Vec<f32>) -> Result<Self> {
        let n = size.iter().try_fold(1usize, |a, &b| a.checked_mul(b));
        if n != Some(data.len()) {
            let [x, y, z] = size;
            return Err(IoError::invalid("volume data", data.len(), format!("{x}x{y}x{z} = the voxel count")));
        }
        Ok(Volume { size, data })
    }
}

/// The volume as a complete `.npy` file: float32, shape `(z, y, x)`.
pub fn encode_volume(v: &Volume) -> Vec<u8> {
    let [x, y, z] = v.size;
    let mut out = header_with_shape("<f4", &format!("({z}, {y}, {x})"));
    out.reserve(v.data.len() * 4);
    out.extend(v.data.iter().flat_map(|f| f.to_le_bytes()));
    out
}

/// Writes the volume as `.npy` through a temp file and a rename.
pub fn write_volume_npy(path: impl AsRef<Path>, v: &Volume) -> Result<()> {
    write_bytes_atomic(path, &encode_volume(v))
}

/// The volume encodings, by extension, for messages.
pub const VOLUME_FORMATS_HELP: &str =
    "accepted for volumes: .npy (float32, shape (z, y, x)), .ktx2 (a 3D R32_SFLOAT texture)";

/// A volume file's encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum VolumeFile {
    Npy,
    Ktx2,
}

fn volume_file(path: &Path) -> Result<VolumeFile> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("npy") => Ok(VolumeFile::Npy),
        Some("ktx2") => Ok(VolumeFile::Ktx2),
        _ => Err(IoError::invalid("volume file", path.display(), VOLUME_FORMATS_HELP)),
    }
}

/// Checks that `path` names a volume encoding (before any work) and can be written.
pub fn check_volume_output(path: &Path) -> Result<()> {
    crate::check_output(path)?;
    volume_file(path).map(|_| ())
}

/// The volume encoded as `path`'s extension asks.
fn encode_volume_as(path: &Path, v: &Volume) -> Result<Vec<u8>> {
    match volume_file(path)? {
        VolumeFile::Npy => Ok(encode_volume(v)),
        VolumeFile::Ktx2 => ktx2_volume(v),
    }
}

#[cfg(feature = "engine")]
fn ktx2_volume(v: &Volume) -> Result<Vec<u8>> {
    let size = v.size.map(|n| u32::try_from(n).unwrap_or(u32::MAX));
    crate::ktx2::ktx2_volume_bytes(&v.data, size)
}

#[cfg(not(feature = "engine"))]
fn ktx2_volume(_: &Volume) -> Result<Vec<u8>> {
    Err(no_ktx2())
}

#[cfg(not(feature = "engine"))]
fn no_ktx2() -> IoError {
    IoError::invalid("volume file", ".ktx2", "KTX2 needs wangnoise-io's `engine` feature (the CLI has it); .npy")
}

/// Writes the volume as `.npy` or `.ktx2` (by `path`'s extension) through a temp file and a
/// rename.
pub fn write_volume(path: impl AsRef<Path>, v: &Volume) -> Result<()> {
    let path = path.as_ref();
    write_bytes_atomic(path, &encode_volume_as(path, v)?)
}

/// Decodes a volume file's bytes by its extension.
fn decode_volume_file(bytes: &[u8], path: &Path) -> Result<Volume> {
    match volume_file(path)? {
        VolumeFile::Npy => decode_volume(bytes, path),
        #[cfg(feature = "engine")]
        VolumeFile::Ktx2 => {
            let (size, data) = crate::ktx2::read_ktx2_volume(bytes).map_err(|e| IoError::bad_file(path, e))?;
            Volume::new(size.map(|n| n as usize), data)
        }
        #[cfg(not(feature = "engine"))]
        VolumeFile::Ktx2 => Err(no_ktx2()),
    }
}

/// Peak bytes of reading a volume file of `file_len` bytes: the file and its values.
pub fn volume_read_estimate(file_len: u64) -> u64 {
    file_len.saturating_mul(2)
}

/// Reads a `.npy` volume (float32, shape `(z, y, x)`, row-major), refusing files whose reading
/// would need more than `limit` bytes before reading them.
pub fn read_volume_npy(path: impl AsRef<Path>, limit: u64) -> Result<Volume> {
    let path = path.as_ref();
    let len = std::fs::metadata(path).map_err(|e| IoError::io(path, "read", e))?.len();
    let need = volume_read_estimate(len);
    if need > limit {
        return Err(IoError::TooLarge { path: path.into(), what: "a volume".into(), bytes: need, limit });
    }
    let bytes = std::fs::read(path).map_err(|e| IoError::io(path, "read", e))?;
    decode_volume(&bytes, path)
}

fn decode_volume(bytes: &[u8], path: &Path) -> Result<Volume> {
    let bad = |problem: String| IoError::bad_file(path, problem);
    let (dict, end) = read_header(bytes, path)?;
    let get = |key: &str| dict.iter().find(|(k, _)| k == key).map(|(_, v)| v);
    if !matches!(get("descr"), Some(Lit::Str(d)) if d == "<f4") {
        return Err(bad(format!("NPY dtype {}; accepted: '<f4' (little-endian float32)", show(get("descr")))));
    }
    if !matches!(get("fortran_order"), Some(Lit::Bool(false))) {
        return Err(bad(format!("NPY fortran_order {}; accepted: False", show(get("fortran_order")))));
    }
    let shape: Option<Vec<u64>> = match get("shape") {
        Some(Lit::Tuple(items)) => items.iter().map(|i| if let Lit::Int(n) = i { Some(*n) } else { None }).collect(),
        _ => None,
    };
    let Some(&[z, y, x]) = shape.as_deref() else {
        return Err(bad(format!("NPY shape {}; accepted: (z, y, x), a volume", show(get("shape")))));
    };
    let data = &bytes[end..];
    let want = x.checked_mul(y).and_then(|n| n.checked_mul(z)).and_then(|n| n.checked_mul(4));
    if want != Some(data.len() as u64) {
        return Err(bad(format!("NPY shape ({z}, {y}, {x}) needs {want:?} data bytes, the file holds {}", data.len())));
    }
    let values = data.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
    Volume::new([x as usize, y as usize, z as usize], values)
}

/// The `format` of a cube map's sidecar.
pub const CUBE_SIDECAR_FORMAT: &str = "wangnoise-cubes";
/// Its version.
pub const CUBE_SIDECAR_VERSION: u32 = 1;
/// The cube layout: Wei's pair numbering along every axis.
pub const LAYOUT_WEI2004_3D: &str = "wei2004-3d";

/// One cube of the complete set at its map position.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CubeEntry {
    /// Map position along x, y and z, in cubes.
    pub at: [u32; 3],
    /// Face colors W, E, N, S, F, B.
    pub faces: [u32; 6],
}

/// Every cube of the complete set at its place in the 3D layout, x fastest.
pub fn cube_entries(layout: &CubeLayout) -> Vec<CubeEntry> {
    layout.cubes().into_iter().map(|(at, c)| CubeEntry { at, faces: [c.w, c.e, c.n, c.s, c.f, c.b] }).collect()
}

/// Value range of a cube map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CubeValues {
    /// Always `f32` (the voxels are stored as float32).
    pub encoding: String,
    /// Least value the noise is documented to take.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

/// The sidecar of a cube map (docs/formats.md, "Cube maps").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CubeSidecar {
    /// [`CUBE_SIDECAR_FORMAT`].
    pub format: String,
    /// [`CUBE_SIDECAR_VERSION`].
    pub version: u32,
    /// The volume's file name, relative to the sidecar.
    pub image: String,
    /// CRC-32 of the volume file's bytes.
    pub image_crc32: u32,
    /// The noise object ([`crate::noise_json`]).
    pub noise: Value,
    /// The noise seed.
    pub seed: u32,
    /// Face colors `K`.
    pub colors: u32,
    /// Voxels per cube side.
    pub tile_size: u32,
    /// The noise's cell size in voxels.
    pub cell_size: u32,
    /// The band in cells of each octave.
    pub band: u32,
    /// [`LAYOUT_WEI2004_3D`].
    pub layout: String,
    /// Voxels per map side (`K^2 * tile_size`, along x, y and z).
    pub side: u32,
    /// The value range.
    pub value: CubeValues,
    /// Every cube at its map position.
    pub cubes: Vec<CubeEntry>,
}

impl CubeSidecar {
    /// The sidecar of a cube map with these parameters (the CRC is filled when written).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        noise: Value,
        seed: u32,
        colors: u32,
        tile_size: u32,
        cell_size: u32,
        band: u32,
        range: ValueRange,
    ) -> Result<Self> {
        let layout = CubeLayout::new(colors).map_err(|e| IoError::field("colors", colors, e.to_string()))?;
        let s = CubeSidecar {
            format: CUBE_SIDECAR_FORMAT.into(),
            version: CUBE_SIDECAR_VERSION,
            image: String::new(),
            image_crc32: 0,
            noise,
            seed,
            colors,
            tile_size,
            cell_size,
            band,
            layout: LAYOUT_WEI2004_3D.into(),
            side: (colors * colors).saturating_mul(tile_size),
            value: CubeValues { encoding: "f32".into(), min: range.min(), max: range.max() },
            cubes: cube_entries(&layout),
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks every fact a reader relies on; errors name the field.
    pub fn validate(&self) -> Result<()> {
        if self.format != CUBE_SIDECAR_FORMAT {
            return Err(IoError::field("format", &self.format, format!("\"{CUBE_SIDECAR_FORMAT}\"")));
        }
        if self.version != CUBE_SIDECAR_VERSION {
            return Err(IoError::field("version", self.version, CUBE_SIDECAR_VERSION.to_string()));
        }
        let layout = CubeLayout::new(self.colors).map_err(|e| IoError::field("colors", self.colors, e.to_string()))?;
        if self.layout != LAYOUT_WEI2004_3D {
            return Err(IoError::field("layout", &self.layout, format!("\"{LAYOUT_WEI2004_3D}\"")));
        }
        if self.cell_size == 0 || self.tile_size == 0 || self.tile_size % self.cell_size != 0 {
            return Err(IoError::field(
                "tile_size",
                self.tile_size,
                format!("a multiple of cell_size {}", self.cell_size),
            ));
        }
        let side = self.colors as u64 * self.colors as u64 * self.tile_size as u64;
        if self.side as u64 != side {
            return Err(IoError::field("side", self.side, format!("colors^2 x tile_size = {side}")));
        }
        if self.value.encoding != "f32" || !(self.value.min < self.value.max) {
            return Err(IoError::field("value", format!("{:?}", self.value), "encoding \"f32\" and min < max"));
        }
        if self.cubes != cube_entries(&layout) {
            return Err(IoError::field(
                "cubes",
                "a different list",
                format!("the {} cubes of the 3D layout", self.colors.pow(6)),
            ));
        }
        Ok(())
    }
}

/// The sidecar's path beside a volume (same stem, `.json`).
pub fn cube_sidecar_path(volume: &Path) -> PathBuf {
    volume.with_extension("json")
}

/// Writes the cube map (`path`, a `.npy` or `.ktx2`) and its sidecar (same stem, `.json`), each through a
/// temp file and a rename; the sidecar records the volume's name and CRC.
pub fn write_cube_map(path: impl AsRef<Path>, v: &Volume, sidecar: &CubeSidecar) -> Result<PathBuf> {
    let path = path.as_ref();
    let side = sidecar.side as usize;
    if v.size != [side; 3] {
        return Err(IoError::invalid("cube map size", format!("{:?}", v.size), format!("{side} voxels a side")));
    }
    let bytes = encode_volume_as(path, v)?;
    let mut s = sidecar.clone();
    s.image = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    s.image_crc32 = crc32fast::hash(&bytes);
    write_bytes_atomic(path, &bytes)?;
    let json_path = cube_sidecar_path(path);
    let text = serde_json::to_string_pretty(&s).map_err(|e| IoError::bad_file(&json_path, e.to_string()))?;
    write_text_atomic(&json_path, &(text + "\n"))?;
    Ok(json_path)
}

/// Reads a cube map by its sidecar or its volume, checked against each other (size and CRC).
pub fn read_cube_map(path: impl AsRef<Path>, limit: u64) -> Result<(CubeSidecar, Volume)> {
    let path = path.as_ref();
    let json = cube_sidecar_path(path);
    let text = std::fs::read_to_string(&json).map_err(|e| IoError::io(&json, "read", e))?;
    let s: CubeSidecar = serde_json::from_str(&text)
        .map_err(|e| IoError::bad_file(&json, format!("not a cube map sidecar ({CUBE_SIDECAR_FORMAT}): {e}")))?;
    s.validate().map_err(|e| e.in_file(&json))?;
    let image = json.with_file_name(&s.image);
    let len = std::fs::metadata(&image).map_err(|e| IoError::io(&image, "read", e))?.len();
    if volume_read_estimate(len) > limit {
        return Err(IoError::TooLarge {
            path: image,
            what: "a cube map".into(),
            bytes: volume_read_estimate(len),
            limit,
        });
    }
    let bytes = std::fs::read(&image).map_err(|e| IoError::io(&image, "read", e))?;
    if crc32fast::hash(&bytes) != s.image_crc32 {
        return Err(IoError::bad_file(
            &image,
            "its CRC-32 is not the one its sidecar records (replaced or half written)",
        ));
    }
    let v = decode_volume_file(&bytes, &image)?;
    let side = s.side as usize;
    if v.size != [side; 3] {
        return Err(IoError::bad_file(
            &image,
            format!("volume is {:?} voxels, its sidecar says {side} a side", v.size),
        ));
    }
    Ok((s, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volumes_and_cube_maps_round_trip() {
        let dir = std::env::temp_dir().join(format!("wangnoise-io-volume-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let v = Volume::new([3, 2, 4], (0..24).map(|i| i as f32 * 0.5 - 3.0).collect()).unwrap();
        let p = dir.join("v.npy");
        write_volume_npy(&p, &v).unwrap();
        assert_eq!(read_volume_npy(&p, 1 << 20).unwrap(), v);
        let e = read_volume_npy(&p, 100).unwrap_err().to_string();
        assert!(e.contains("limit"), "{e}");

        let range = ValueRange::new(-1.0, 1.0).unwrap();
        let s = CubeSidecar::new(serde_json::json!({"kind": "perlin"}), 3, 2, 2, 1, 0, range).unwrap();
        let side = s.side as usize;
        let m = Volume::new([side; 3], (0..side.pow(3)).map(|i| i as f32).collect()).unwrap();
        let p = dir.join("cubes.npy");
        let json = write_cube_map(&p, &m, &s).unwrap();
        let (back, vol) = read_cube_map(&json, 1 << 20).unwrap();
        assert_eq!((back.image.as_str(), &vol), ("cubes.npy", &m));
        assert_eq!(back.cubes.len(), 64);
        // The same cube map as a KTX2 3D texture reads back to the same voxels.
        #[cfg(feature = "engine")]
        {
            let k = dir.join("texture.ktx2");
            let json = write_cube_map(&k, &m, &s).unwrap();
            let (back, vol) = read_cube_map(&json, 1 << 20).unwrap();
            assert_eq!((back.image.as_str(), &vol), ("texture.ktx2", &m));
            write_volume(&k, &v).unwrap();
            assert!(read_cube_map(&k, 1 << 20).unwrap_err().to_string().contains("CRC"));
        }
        let e = write_volume(dir.join("v.png"), &v).unwrap_err().to_string();
        assert!(e.contains("v.png") && e.contains(".npy") && e.contains(".ktx2"), "{e}");
        // A replaced volume is refused by its CRC.
        write_volume_npy(&p, &Volume::new([side; 3], vec![0.0; side.pow(3)]).unwrap()).unwrap();
        assert!(read_cube_map(&p, 1 << 20).unwrap_err().to_string().contains("CRC"));
        // A 2D array is not a volume.
        std::fs::write(&p, crate::npy_u32(2, 2, &[0; 4])).unwrap();
        let e = decode_volume(&std::fs::read(&p).unwrap(), &p).unwrap_err().to_string();
        assert!(e.contains("dtype") || e.contains("shape"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn sidecar_fields_are_checked() {
        let range = ValueRange::new(-1.0, 1.0).unwrap();
        let mut s = CubeSidecar::new(serde_json::json!({}), 0, 2, 16, 4, 0, range).unwrap();
        s.side = 63;
        assert!(s.validate().unwrap_err().to_string().contains("`side`"));
        assert!(CubeSidecar::new(serde_json::json!({}), 0, 2, 15, 4, 0, range).is_err());
    }
}
