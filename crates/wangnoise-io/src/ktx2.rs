//! KTX 2.0 containers (Khronos' KTX File Format Specification 2.0) of one 2D texture's mip
//! levels, uncompressed or block-compressed, or of one 3D R32f texture (a volume: `pixelDepth`
//! > 0), without supercompression; and the reader of such volumes.
//!
//! Written here rather than through Khronos' libktx: the container is a fixed header, a level
//! index, one basic data format descriptor (Khronos Data Format Specification 1.3) and the
//! levels, while libktx is a C++ library whose build from source took three of the four
//! minutes of a fresh `cargo build` of the CLI. Khronos' libktx stays the reference: the tests
//! (`tests/engine.rs`) read every file back with it and compare header, descriptor and levels
//! with the file libktx writes itself.
//!
//! Layout of a file, every offset from its start:
//! - identifier (12 bytes), header (9 x u32), index (4 x u32, 2 x u64), level index
//!   (`levels` x 3 x u64, level 0 first);
//! - the data format descriptor (its total size, then one basic block);
//! - key/value data: `KTXwriter` only, each entry padded to 4 bytes;
//! - the levels, the smallest first, each aligned to lcm(texel block bytes, 4).

use crate::engine::TextureFormat;
use crate::error::{IoError, Result};

/// The file identifier: `«KTX 20»\r\n\x1A\n`.
const IDENTIFIER: [u8; 12] = [0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A];
const HEADER_BYTES: usize = 12 + 9 * 4 + 4 * 4 + 2 * 8;
const LEVEL_INDEX_ENTRY_BYTES: usize = 3 * 8;

/// One sample of a basic descriptor block: bits `offset..offset + length` of a texel block
/// hold channel `channel` (with the FLOAT / SIGNED qualifier bits), whose values `lower` and
/// `upper` map to 0 and 1 (or -1 and 1 for signed floats).
struct Sample {
    bit_offset: u16,
    bit_length: u8,
    channel: u8,
    lower: u32,
    upper: u32,
}

/// Channel type qualifiers of a sample (KDFS 1.3, 5.6.8).
const FLOAT: u8 = 0x80;
const SIGNED: u8 = 0x40;
/// Channel ids of the RGBSDA model; compressed models use channel 0 for their data.
const RED: u8 = 0;
const GREEN: u8 = 1;
const BLUE: u8 = 2;
const ALPHA: u8 = 15;

/// The descriptor of a format: color model, texel block side (1 or 4), bytes per block, its
/// samples (as libktx's `vk2dfd` derives them).
fn descriptor(format: TextureFormat) -> (u8, u8, u8, Vec<Sample>) {
    const RGBSDA: u8 = 1;
    const BC4: u8 = 131;
    const BC6H: u8 = 133;
    const BC7: u8 = 134;
    let one = |bit_length, channel, lower, upper| Sample { bit_offset: 0, bit_length, channel, lower, upper };
    match format {
        TextureFormat::R16 => (RGBSDA, 1, 2, vec![one(15, RED, 0, 0xFFFF)]),
        TextureFormat::R32f => {
            (RGBSDA, 1, 4, vec![one(31, RED | FLOAT | SIGNED, (-1.0f32).to_bits(), 1.0f32.to_bits())])
        }
        TextureFormat::Rgba8 => {
            let byte = |i: u16, channel| Sample { bit_offset: 8 * i, bit_length: 7, channel, lower: 0, upper: 0xFF };
            (RGBSDA, 1, 4, vec![byte(0, RED), byte(1, GREEN), byte(2, BLUE), byte(3, ALPHA)])
        }
        TextureFormat::Bc4 => (BC4, 4, 8, vec![one(63, 0, 0, u32::MAX)]),
        TextureFormat::Bc6h => (BC6H, 4, 16, vec![one(127, FLOAT, 0, 1.0f32.to_bits())]),
        TextureFormat::Bc7 => (BC7, 4, 16, vec![one(127, 0, 0, u32::MAX)]),
    }
}

/// The data format descriptor: its total size, then one basic descriptor block.
fn data_format_descriptor(format: TextureFormat) -> Vec<u8> {
    const BT709: u8 = 1;
    const LINEAR: u8 = 1;
    let (model, block_side, block_bytes, samples) = descriptor(format);
    let block_size = 24 + 16 * samples.len();
    let mut d = Vec::with_capacity(4 + block_size);
    d.extend_from_slice(&(4 + block_size as u32).to_le_bytes());
    d.extend_from_slice(&0u32.to_le_bytes()); // vendor Khronos, descriptor type basic
    d.extend_from_slice(&2u16.to_le_bytes()); // version 1.3
    d.extend_from_slice(&(block_size as u16).to_le_bytes());
    d.extend_from_slice(&[model, BT709, LINEAR, 0]); // flags: straight alpha
    d.extend_from_slice(&[block_side - 1, block_side - 1, 0, 0]);
    d.extend_from_slice(&[block_bytes, 0, 0, 0, 0, 0, 0, 0]);
    for s in &samples {
        d.extend_from_slice(&s.bit_offset.to_le_bytes());
        d.extend_from_slice(&[s.bit_length, s.channel, 0, 0, 0, 0]);
        d.extend_from_slice(&s.lower.to_le_bytes());
        d.extend_from_slice(&s.upper.to_le_bytes());
    }
    d
}

/// The key/value data: the writer's name and version.
fn key_value_data() -> Vec<u8> {
    let entry = format!("KTXwriter\0wangnoise {}\0", env!("CARGO_PKG_VERSION"));
    let mut kv = Vec::new();
    kv.extend_from_slice(&(entry.len() as u32).to_le_bytes());
    kv.extend_from_slice(entry.as_bytes());
    kv.resize(kv.len().next_multiple_of(4), 0);
    kv
}

/// `typeSize` of the header: the size of the data type a texel's components are stored in
/// (1 for block-compressed formats).
fn type_size(format: TextureFormat) -> u32 {
    match format {
        TextureFormat::R16 => 2,
        TextureFormat::R32f => 4,
        _ => 1,
    }
}

/// A KTX2 file of the encoded levels of one 2D texture (level 0 `width` x `height`: a map
/// with tile variants is wider than high; `levels[l]` of
/// `format.level_bytes(width >> l, height >> l)` bytes).
pub fn ktx2_bytes(levels: &[Vec<u8>], width: u32, height: u32, format: TextureFormat) -> Result<Vec<u8>> {
    for (l, bytes) in levels.iter().enumerate() {
        let (w, h) = (width >> l, height >> l);
        let want = format.level_bytes(u64::from(w), u64::from(h));
        if bytes.len() as u64 != want || w == 0 || h == 0 {
            return Err(IoError::invalid(
                "KTX2 level size",
                bytes.len(),
                format!("{want} bytes for level {l} ({w}x{h}) of a {width}x{height} {} texture", format.name()),
            ));
        }
    }
    Ok(container(levels, [width, height, 0], format))
}

/// A KTX2 file of one 3D R32Float texture of `size` voxels (one level, x fastest, then y, then
/// z: KTX2's own order of a 3D image).
pub fn ktx2_volume_bytes(data: &[f32], size: [u32; 3]) -> Result<Vec<u8>> {
    let n = size.iter().try_fold(1u64, |a, &b| a.checked_mul(u64::from(b)));
    if size.contains(&0) || n != Some(data.len() as u64) {
        let [x, y, z] = size;
        return Err(IoError::invalid("KTX2 volume data", data.len(), format!("{x}x{y}x{z} voxels, none of them 0")));
    }
    let level: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
    Ok(container(&[level], size, TextureFormat::R32f))
}

/// The size and voxels of a KTX2 file of one 3D R32Float texture ([`ktx2_volume_bytes`]'s
/// files, and any other uncompressed one of that format: level 0 is read), or what is wrong.
pub fn read_ktx2_volume(f: &[u8]) -> std::result::Result<([u32; 3], Vec<f32>), String> {
    if f.len() < HEADER_BYTES + LEVEL_INDEX_ENTRY_BYTES || f[..12] != IDENTIFIER {
        return Err("not a KTX2 file (no KTX 2.0 identifier and header)".into());
    }
    let u32_at = |o: usize| u32::from_le_bytes(f[o..o + 4].try_into().expect("4 bytes"));
    let u64_at = |o: usize| u64::from_le_bytes(f[o..o + 8].try_into().expect("8 bytes"));
    let h: Vec<u32> = (0..9).map(|i| u32_at(12 + 4 * i)).collect();
    let vk = TextureFormat::R32f.vk_format();
    if h[0] != vk || h[4] == 0 || h[5] != 0 || h[6] != 1 || h[7] == 0 || h[8] != 0 {
        return Err(format!(
            "KTX2 vkFormat {}, depth {}, layers {}, faces {}, levels {}, supercompression {}; accepted: a 3D \
             texture of vkFormat {vk} (R32_SFLOAT), depth > 0, no layers, 1 face, no supercompression",
            h[0], h[4], h[5], h[6], h[7], h[8]
        ));
    }
    let size = [h[2], h[3], h[4]];
    let (at, len) = (u64_at(80), u64_at(88));
    let want = size.iter().fold(4u64, |a, &b| a.saturating_mul(u64::from(b)));
    if len != want || at.checked_add(len).is_none_or(|end| end > f.len() as u64) {
        return Err(format!(
            "KTX2 level 0 of {len} bytes at {at}: a {}x{}x{} R32_SFLOAT volume needs {want}, within the file's {}",
            size[0],
            size[1],
            size[2],
            f.len()
        ));
    }
    let bytes = &f[at as usize..(at + len) as usize];
    Ok((size, bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()))
}

/// The file: header, level index, descriptor, key/value data and the levels of a texture of
/// `size` (depth 0 for 2D), each level already checked against its size.
fn container(levels: &[Vec<u8>], size: [u32; 3], format: TextureFormat) -> Vec<u8> {
    let dfd = data_format_descriptor(format);
    let kvd = key_value_data();
    let dfd_offset = HEADER_BYTES + LEVEL_INDEX_ENTRY_BYTES * levels.len();
    let kvd_offset = dfd_offset + dfd.len();
    let (_, _, block_bytes, _) = descriptor(format);
    let align = num_lcm(usize::from(block_bytes), 4);
    // Level offsets: the smallest level first, after the key/value data.
    let mut offsets = vec![0usize; levels.len()];
    let mut end = kvd_offset + kvd.len();
    for l in (0..levels.len()).rev() {
        offsets[l] = end.next_multiple_of(align);
        end = offsets[l] + levels[l].len();
    }

    let mut f = Vec::with_capacity(end);
    f.extend_from_slice(&IDENTIFIER);
    let [w, h, d] = size;
    let header = [format.vk_format(), type_size(format), w, h, d, 0, 1, levels.len() as u32, 0];
    for v in header {
        f.extend_from_slice(&v.to_le_bytes());
    }
    for v in [dfd_offset, dfd.len(), kvd_offset, kvd.len()] {
        f.extend_from_slice(&(v as u32).to_le_bytes());
    }
    f.extend_from_slice(&[0; 16]); // no supercompression global data
    for (offset, bytes) in offsets.iter().zip(levels) {
        for v in [*offset, bytes.len(), bytes.len()] {
            f.extend_from_slice(&(v as u64).to_le_bytes());
        }
    }
    f.extend_from_slice(&dfd);
    f.extend_from_slice(&kvd);
    for l in (0..levels.len()).rev() {
        f.resize(offsets[l], 0);
        f.extend_from_slice(&levels[l]);
    }
    f
}

fn num_lcm(a: usize, b: usize) -> usize {
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    a / gcd(a, b) * b
}
