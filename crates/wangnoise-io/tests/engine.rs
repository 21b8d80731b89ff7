//! Engine textures read back by Khronos' libktx (KTX2) and the ddsfile crate (DDS): the
//! levels, formats and bytes written, and the sidecar beside them. (Outside decoders of the BC
//! blocks: python/tests/test_engine_files.py.)

use serde_json::json;
use wangnoise::field::TilingSpec;
use wangnoise::raster::MipChain;
use wangnoise_io::engine::{encode_levels, ktx2_read, write_texture_map, TextureFormat};
use wangnoise_io::{read_sidecar, Format, Sidecar, ValueRange};

fn chain(k: u32, tile: u32, channels: usize) -> (TilingSpec, MipChain) {
    let t = TilingSpec { colors: k, tile_size: tile, band: None, ..TilingSpec::default() };
    let side = t.map_side() as usize;
    // A smooth test pattern in [-1, 1].
    let data: Vec<f32> = (0..side * side * channels)
        .map(|i| {
            let (p, c) = (i / channels, i % channels);
            let (x, y) = ((p % side) as f32, (p / side) as f32);
            ((x * 0.05 + c as f32).sin() * (y * 0.03).cos()).clamp(-1.0, 1.0)
        })
        .collect();
    let c = MipChain::new(data, channels, &t, None).unwrap();
    (t, c)
}

fn sidecar(t: &TilingSpec) -> Sidecar {
    let side = t.map_side() as u32;
    let range = ValueRange::new(-1.0, 1.0).unwrap();
    Sidecar::new(json!({"kind": "test"}), 1, t.colors, t.tile_size, 8, 0, side, side, Format::Npy, range).unwrap()
}

#[test]
fn ktx2_and_dds_hold_every_level_in_their_format() {
    let dir = std::env::temp_dir().join(format!("wangnoise-engine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let range = ValueRange::new(-1.0, 1.0).unwrap();
    for (k, tile, channels, formats) in [
        (2, 32, 1, vec![TextureFormat::R16, TextureFormat::R32f, TextureFormat::Rgba8, TextureFormat::Bc4]),
        (3, 24, 1, vec![TextureFormat::Bc4, TextureFormat::R32f]),
        (2, 16, 3, vec![TextureFormat::Rgba8, TextureFormat::Bc7]),
    ] {
        let (t, c) = chain(k, tile, channels);
        let side = t.map_side() as u32;
        for f in formats {
            let encoded = encode_levels(c.levels(), side as usize, channels, f, range).unwrap();
            for (l, e) in encoded.iter().enumerate() {
                assert_eq!(e.len() as u64, f.level_bytes((side >> l) as u64), "{f:?} level {l}");
            }
            let ktx = dir.join(format!("m{k}_{}.ktx2", f.name()));
            write_texture_map(&ktx, c.levels(), channels, &sidecar(&t), f, range).unwrap();
            let (vk, w, h, levels) = ktx2_read(&std::fs::read(&ktx).unwrap()).unwrap();
            assert_eq!((vk, w, h), (f.vk_format(), side, side), "{f:?}");
            assert_eq!(levels, encoded, "{f:?}: libktx reads other bytes than were written");
            if f == TextureFormat::R32f {
                for (l, bytes) in levels.iter().enumerate() {
                    let v: Vec<f32> = bytes.chunks(4).map(|b| f32::from_le_bytes(b.try_into().unwrap())).collect();
                    assert_eq!(v, c.level(l as u32), "level {l}");
                }
            }
            let s = read_sidecar(dir.join(format!("m{k}_{}.json", f.name()))).unwrap();
            assert_eq!(s.value.encoding, f.encoding());
            assert_eq!(s.extra["mips"], json!({"levels": c.level_count(), "filter": "box"}));
            assert_eq!(s.extra["texture"]["format"], json!(f.name()));

            let dds = dir.join(format!("d{k}_{}.dds", f.name()));
            write_texture_map(&dds, c.levels(), channels, &sidecar(&t), f, range).unwrap();
            let d = ddsfile::Dds::read(std::fs::File::open(&dds).unwrap()).unwrap();
            assert_eq!((d.get_width(), d.get_height(), d.get_num_mipmap_levels()), (side, side, c.level_count()));
            assert_eq!(d.get_dxgi_format().map(|x| x as u32), Some(f.dxgi_format()));
            assert_eq!(d.data, encoded.concat(), "{f:?}: ddsfile reads other bytes");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn refusals_name_the_value() {
    let range = ValueRange::new(-1.0, 1.0).unwrap();
    let (t, c) = chain(2, 16, 1);
    let side = t.map_side() as usize;
    let e = encode_levels(c.levels(), side, 1, TextureFormat::Bc6h, range).unwrap_err().to_string();
    assert!(e.contains("bc6h") && e.contains("0 or more"), "{e}");
    let e = encode_levels(c.levels(), side, 1, TextureFormat::Bc7, range).map(|_| ()).err();
    assert!(e.is_none(), "grey in BC7 is accepted (replicated)");
    let (t3, c3) = chain(2, 16, 3);
    let e = encode_levels(c3.levels(), t3.map_side() as usize, 3, TextureFormat::Bc4, range).unwrap_err().to_string();
    assert!(e.contains("rgba8, bc7"), "{e}");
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
        let (t, c) = chain(3, 32, channels);
        let side = t.map_side() as usize;
        let run = || encode_levels(c.levels(), side, channels, f, range).unwrap();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(run);
        let many = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap().install(run);
        assert!(one == many, "{f:?}");
    }
}
