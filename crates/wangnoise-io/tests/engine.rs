//! Engine textures read back by Khronos' libktx (KTX2) and the ddsfile crate (DDS): the
//! levels, formats and bytes written, and the sidecar beside them; our KTX2 writer against the
//! file libktx writes of the same levels. (Outside decoders of the BC blocks:
//! python/tests/test_engine_files.py.)

use std::io::Cursor;
use std::sync::{Arc, Mutex};

use serde_json::json;
use wangnoise::field::TilingSpec;
use wangnoise::raster::MipChain;
use wangnoise_io::engine::{
    encode_levels, ktx2_bytes, ktx2_volume_bytes, read_ktx2_volume, write_texture_map, TextureFormat,
};
use wangnoise_io::{read_sidecar, Format, Sidecar, ValueRange};

/// A chain of `variants` copies of the tile set (a map `variants` times as wide as high).
fn chain(k: u32, tile: u32, channels: usize, variants: u32) -> (TilingSpec, MipChain) {
    let t = TilingSpec { colors: k, tile_size: tile, band: None, variants, ..TilingSpec::default() };
    let (width, side) = (t.map_width() as usize, t.map_side() as usize);
    // A smooth test pattern in [-1, 1].
    let data: Vec<f32> = (0..width * side * channels)
        .map(|i| {
            let (p, c) = (i / channels, i % channels);
            let (x, y) = ((p % width) as f32, (p / width) as f32);
            ((x * 0.05 + c as f32).sin() * (y * 0.03).cos()).clamp(-1.0, 1.0)
        })
        .collect();
    let c = MipChain::new(data, channels, &t, None).unwrap();
    (t, c)
}

/// What Khronos' libktx reads from a KTX2 file: (vkFormat, width, height, the bytes of each
/// level).
fn libktx_read(bytes: &[u8]) -> (u32, u32, u32, Vec<Vec<u8>>) {
    let (vk, [w, h, _], _, levels) = libktx_read3(bytes);
    (vk, w, h, levels)
}

/// What libktx reads, with the depth and the number of dimensions.
fn libktx_read3(bytes: &[u8]) -> (u32, [u32; 3], u32, Vec<Vec<u8>>) {
    use libktx_rs::sources::StreamSource;
    use libktx_rs::{RustKtxStream, Texture, TextureCreateFlags};
    let stream = RustKtxStream::new(Box::new(Cursor::new(bytes.to_vec()))).unwrap();
    let source = StreamSource::new(Arc::new(Mutex::new(stream)), TextureCreateFlags::LOAD_IMAGE_DATA);
    let mut tex = Texture::new(source).expect("libktx reads the file");
    let (size, dims, n) = unsafe {
        let t = &*tex.handle();
        ([t.baseWidth, t.baseHeight, t.baseDepth], t.numDimensions, t.numLevels)
    };
    let vk = tex.ktx2().expect("a KTX2 file").vk_format();
    let levels = (0..n)
        .map(|l| {
            let off = tex.get_image_offset(l, 0, 0).unwrap();
            // libktx's image of a 3D level is one depth slice of it.
            let size = tex.get_image_size(l).unwrap() * (size[2] >> l).max(1) as usize;
            tex.data()[off..off + size].to_vec()
        })
        .collect();
    (vk, size, dims, levels)
}

/// The KTX2 file libktx writes of the same levels (its descriptor derived from the vkFormat).
fn libktx_write(levels: &[Vec<u8>], (width, height): (u32, u32), format: TextureFormat) -> Vec<u8> {
    libktx_write3(levels, [width, height, 1], 2, format)
}

/// The same for a texture of `size` (depth 1 for 2D) in `dims` dimensions.
fn libktx_write3(levels: &[Vec<u8>], size: [u32; 3], dims: u32, format: TextureFormat) -> Vec<u8> {
    use libktx_rs::sinks::StreamSink;
    use libktx_rs::sources::{CommonCreateInfo, Ktx2CreateInfo};
    use libktx_rs::{CreateStorage, RustKtxStream, Texture};
    let info = Ktx2CreateInfo {
        vk_format: format.vk_format(),
        dfd: None,
        common: CommonCreateInfo {
            create_storage: CreateStorage::AllocStorage,
            base_width: size[0],
            base_height: size[1],
            base_depth: size[2],
            num_dimensions: dims,
            num_levels: levels.len() as u32,
            num_layers: 1,
            num_faces: 1,
            is_array: false,
            generate_mipmaps: false,
        },
    };
    let mut tex = Texture::new(info).unwrap();
    for (l, bytes) in levels.iter().enumerate() {
        let off = tex.get_image_offset(l as u32, 0, 0).unwrap();
        let slices = (size[2] >> l).max(1) as usize;
        assert_eq!(tex.get_image_size(l as u32).unwrap() * slices, bytes.len(), "libktx's size of level {l}");
        tex.data_mut()[off..off + bytes.len()].copy_from_slice(bytes);
    }
    let stream = Arc::new(Mutex::new(RustKtxStream::new(Box::new(Cursor::new(Vec::<u8>::new()))).unwrap()));
    let mut sink = StreamSink::new(stream.clone());
    tex.write_to(&mut sink).unwrap();
    drop(sink);
    drop(tex);
    let stream = Arc::try_unwrap(stream).ok().unwrap();
    stream.into_inner().unwrap().into_inner().into_inner()
}

/// A KTX2 file's parts, parsed by the specification (header, level index, descriptor, key/value
/// data, each level with its offset).
#[derive(Debug)]
struct Parts {
    header: Vec<u32>,
    dfd: Vec<u8>,
    kvd: Vec<u8>,
    levels: Vec<(u64, Vec<u8>)>,
    file_len: usize,
}

fn parts(f: &[u8]) -> Parts {
    let u32_at = |o: usize| u32::from_le_bytes(f[o..o + 4].try_into().unwrap());
    let u64_at = |o: usize| u64::from_le_bytes(f[o..o + 8].try_into().unwrap());
    assert_eq!(&f[..12], b"\xABKTX 20\xBB\r\n\x1A\n");
    let header: Vec<u32> = (0..9).map(|i| u32_at(12 + 4 * i)).collect();
    let (dfd_at, dfd_len, kvd_at, kvd_len) =
        (u32_at(48) as usize, u32_at(52) as usize, u32_at(56) as usize, u32_at(60) as usize);
    assert_eq!((u64_at(64), u64_at(72)), (0, 0), "supercompression global data");
    let levels = (0..header[7] as usize)
        .map(|l| {
            let (at, len, raw) = (u64_at(80 + 24 * l), u64_at(88 + 24 * l), u64_at(96 + 24 * l));
            assert_eq!(len, raw, "uncompressed length of level {l}");
            (at, f[at as usize..(at + len) as usize].to_vec())
        })
        .collect();
    Parts {
        header,
        dfd: f[dfd_at..dfd_at + dfd_len].to_vec(),
        kvd: f[kvd_at..kvd_at + kvd_len].to_vec(),
        levels,
        file_len: f.len(),
    }
}

/// Our writer against Khronos': the same header, the same data format descriptor byte for byte,
/// the same levels, smallest first and aligned as the specification asks, and libktx reads our
/// file back to the bytes written.
#[test]
fn ktx2_files_match_what_libktx_writes() {
    let range = ValueRange::new(-1.0, 1.0).unwrap();
    // With tile variants (V > 1) the levels are V times as wide as high, down to V K^2 x K^2.
    for (k, tile, channels, v, formats) in [
        (2, 32, 1, 1, vec![TextureFormat::R16, TextureFormat::R32f, TextureFormat::Rgba8, TextureFormat::Bc4]),
        (3, 24, 1, 1, vec![TextureFormat::Bc6h, TextureFormat::Bc7]),
        (2, 16, 3, 1, vec![TextureFormat::Rgba8, TextureFormat::Bc7]),
        (2, 16, 1, 3, vec![TextureFormat::R16, TextureFormat::Bc4, TextureFormat::Bc6h]),
        (2, 16, 3, 2, vec![TextureFormat::Bc7]),
    ] {
        let (t, c) = chain(k, tile, channels, v);
        let (width, side) = (t.map_width() as u32, t.map_side() as u32);
        // BC6H holds non-negative values only.
        let levels: Vec<Vec<f32>> = c.levels().iter().map(|l| l.iter().map(|v| v.abs()).collect()).collect();
        for f in formats {
            let encoded = encode_levels(&levels, width as usize, side as usize, channels, f, range).unwrap();
            let ours = ktx2_bytes(&encoded, width, side, f).unwrap();
            let theirs = libktx_write(&encoded, (width, side), f);
            let (a, b) = (parts(&ours), parts(&theirs));
            assert_eq!(a.header, b.header, "{f:?} header");
            assert_eq!(a.dfd, b.dfd, "{f:?} data format descriptor");
            assert_eq!(a.levels.len(), encoded.len());
            // lcm(bytes of a texel block, 4), as the specification asks of every level.
            let align = match f {
                TextureFormat::R16 | TextureFormat::R32f | TextureFormat::Rgba8 => 4,
                TextureFormat::Bc4 => 8,
                TextureFormat::Bc6h | TextureFormat::Bc7 => 16,
            };
            for (l, ((at, bytes), (_, their_bytes))) in a.levels.iter().zip(&b.levels).enumerate() {
                assert_eq!(bytes, &encoded[l], "{f:?} level {l}");
                assert_eq!(bytes, their_bytes, "{f:?} level {l} in libktx's file");
                assert_eq!(at % align, 0, "{f:?} level {l} at {at}, not a multiple of {align}");
                if l > 0 {
                    assert!(*at < a.levels[l - 1].0, "{f:?}: level {l} is stored before level {}", l - 1);
                }
            }
            assert_eq!(a.file_len as u64, a.levels[0].0 + encoded[0].len() as u64, "{f:?}: the file ends at level 0");
            let writer = String::from_utf8_lossy(&a.kvd).into_owned();
            assert!(writer.contains("KTXwriter\0wangnoise "), "{writer:?}");
            let (vk, w, h, read) = libktx_read(&ours);
            assert_eq!((vk, w, h), (f.vk_format(), width, side), "{f:?} V={v}");
            assert!(read == encoded, "{f:?} V={v}: libktx reads other bytes from our file");
        }
    }
}

/// A 3D texture (a volume, issue 17): libktx reads our file as a 3D R32_SFLOAT texture of the
/// volume's size and voxels, our file's header and descriptor are those of the file libktx
/// writes of the same volume, and our reader reads libktx's file back to the voxels; the reader
/// refuses a 2D texture.
#[test]
fn ktx2_volumes_match_what_libktx_writes() {
    let size = [5u32, 4, 3];
    let data: Vec<f32> = (0..60).map(|i| (i as f32 * 0.37).sin()).collect();
    let ours = ktx2_volume_bytes(&data, size).unwrap();
    let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
    let (vk, got_size, dims, levels) = libktx_read3(&ours);
    assert_eq!((vk, got_size, dims), (TextureFormat::R32f.vk_format(), size, 3));
    assert!(levels == [bytes.clone()], "libktx reads other voxels from our file");
    let theirs = libktx_write3(&[bytes], size, 3, TextureFormat::R32f);
    let (a, b) = (parts(&ours), parts(&theirs));
    assert_eq!(a.header, b.header, "header");
    assert_eq!(a.dfd, b.dfd, "data format descriptor");
    assert_eq!(read_ktx2_volume(&theirs).unwrap(), (size, data.clone()));
    let flat = ktx2_bytes(&[vec![0; 16]], 2, 2, TextureFormat::R32f).unwrap();
    let e = read_ktx2_volume(&flat).unwrap_err();
    assert!(e.contains("depth 0") && e.contains("depth > 0"), "{e}");
    assert!(ktx2_volume_bytes(&data, [5, 4, 0]).is_err() && ktx2_volume_bytes(&data, [5, 4, 4]).is_err());
}

fn sidecar(t: &TilingSpec) -> Sidecar {
    let side = t.map_side() as u32;
    let range = ValueRange::new(-1.0, 1.0).unwrap();
    Sidecar::new(json!({"kind": "test"}), 1, t.colors, t.tile_size, 8, 0, side, side, Format::Npy, range)
        .unwrap()
        .with_variants(t.variants)
        .unwrap()
}

#[test]
fn ktx2_and_dds_hold_every_level_in_their_format() {
    let dir = std::env::temp_dir().join(format!("wangnoise-engine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let range = ValueRange::new(-1.0, 1.0).unwrap();
    // With tile variants: V copies side by side, every level V times as wide as high.
    for (k, tile, channels, v, formats) in [
        (2, 32, 1, 1, vec![TextureFormat::R16, TextureFormat::R32f, TextureFormat::Rgba8, TextureFormat::Bc4]),
        (3, 24, 1, 1, vec![TextureFormat::Bc4, TextureFormat::R32f]),
        (2, 16, 3, 1, vec![TextureFormat::Rgba8, TextureFormat::Bc7]),
        (2, 16, 1, 2, vec![TextureFormat::R32f, TextureFormat::Bc4]),
        (3, 8, 3, 3, vec![TextureFormat::Rgba8, TextureFormat::Bc7]),
    ] {
        let (t, c) = chain(k, tile, channels, v);
        let (width, side) = (t.map_width() as u32, t.map_side() as u32);
        for f in formats {
            let encoded = encode_levels(c.levels(), width as usize, side as usize, channels, f, range).unwrap();
            for (l, e) in encoded.iter().enumerate() {
                let want = f.level_bytes((width >> l) as u64, (side >> l) as u64);
                assert_eq!(e.len() as u64, want, "{f:?} V={v} level {l}");
            }
            let ktx = dir.join(format!("m{k}_{v}_{}.ktx2", f.name()));
            write_texture_map(&ktx, c.levels(), channels, &sidecar(&t), f, range).unwrap();
            let (vk, w, h, levels) = libktx_read(&std::fs::read(&ktx).unwrap());
            assert_eq!((vk, w, h), (f.vk_format(), width, side), "{f:?} V={v}");
            assert_eq!(levels, encoded, "{f:?}: libktx reads other bytes than were written");
            if f == TextureFormat::R32f {
                for (l, bytes) in levels.iter().enumerate() {
                    let v: Vec<f32> = bytes.chunks(4).map(|b| f32::from_le_bytes(b.try_into().unwrap())).collect();
                    assert_eq!(v, c.level(l as u32), "level {l}");
                }
            }
            let s = read_sidecar(dir.join(format!("m{k}_{v}_{}.json", f.name()))).unwrap();
            assert_eq!((s.width, s.height, s.variants), (width, side, v), "{f:?}");
            assert_eq!(s.value.encoding, f.encoding());
            assert_eq!(s.extra["mips"], json!({"levels": c.level_count(), "filter": "box"}));
            assert_eq!(s.extra["texture"]["format"], json!(f.name()));

            let dds = dir.join(format!("d{k}_{v}_{}.dds", f.name()));
            write_texture_map(&dds, c.levels(), channels, &sidecar(&t), f, range).unwrap();
            let d = ddsfile::Dds::read(std::fs::File::open(&dds).unwrap()).unwrap();
            assert_eq!((d.get_width(), d.get_height(), d.get_num_mipmap_levels()), (width, side, c.level_count()));
            assert_eq!(d.get_dxgi_format().map(|x| x as u32), Some(f.dxgi_format()));
            assert_eq!(d.data, encoded.concat(), "{f:?}: ddsfile reads other bytes");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn refusals_name_the_value() {
    let range = ValueRange::new(-1.0, 1.0).unwrap();
    let (t, c) = chain(2, 16, 1, 1);
    let side = t.map_side() as usize;
    let e = encode_levels(c.levels(), side, side, 1, TextureFormat::Bc6h, range).unwrap_err().to_string();
    assert!(e.contains("bc6h") && e.contains("0 or more"), "{e}");
    let e = encode_levels(c.levels(), side, side, 1, TextureFormat::Bc7, range).map(|_| ()).err();
    assert!(e.is_none(), "grey in BC7 is accepted (replicated)");
    let (t3, c3) = chain(2, 16, 3, 1);
    let e =
        encode_levels(c3.levels(), side, t3.map_side() as usize, 3, TextureFormat::Bc4, range).unwrap_err().to_string();
    assert!(e.contains("rgba8, bc7"), "{e}");
    // A chain of a variant map against a square size, and a sidecar of another width.
    let (tv, cv) = chain(2, 16, 1, 2);
    let e = encode_levels(cv.levels(), side, side, 1, TextureFormat::R16, range).unwrap_err().to_string();
    assert!(e.contains("mip level length 8192") && e.contains("64x64x1"), "{e}");
    let e =
        write_texture_map(std::env::temp_dir().join("v.ktx2"), cv.levels(), 1, &sidecar(&t), TextureFormat::R16, range)
            .unwrap_err()
            .to_string();
    assert!(e.contains("mip chain 8192") && e.contains("64x64x1"), "{e}");
    let e = ktx2_bytes(&[vec![0; 8]], 2 * side as u32, side as u32, TextureFormat::R16).unwrap_err().to_string();
    assert!(e.contains("KTX2 level size 8") && e.contains("128x64"), "{e}");
    assert_eq!(tv.map_width(), 2 * side as u64);
    let dir = std::env::temp_dir();
    let e = write_texture_map(dir.join("x.png"), c.levels(), 1, &sidecar(&t), TextureFormat::R16, range)
        .unwrap_err()
        .to_string();
    assert!(e.contains(".ktx2 or .dds"), "{e}");
    let e = TextureFormat::from_name("bc9").unwrap_err().to_string();
    assert!(e.contains("bc9") && e.contains("bc4"), "{e}");
}

/// Invariant 7 for textures: the same bytes on one thread and on many (strips of block rows are
/// compressed in parallel).
#[test]
fn encoding_is_deterministic_across_thread_counts() {
    let range = ValueRange::new(-1.0, 1.0).unwrap();
    for (channels, f) in [(1, TextureFormat::Bc4), (3, TextureFormat::Bc7), (1, TextureFormat::R16)] {
        let (t, c) = chain(3, 32, channels, 1);
        let side = t.map_side() as usize;
        let run = || encode_levels(c.levels(), side, side, channels, f, range).unwrap();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(run);
        let many = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap().install(run);
        assert!(one == many, "{f:?}");
    }
}
