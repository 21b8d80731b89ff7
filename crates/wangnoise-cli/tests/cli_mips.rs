//! `generate --mips` into engine textures, `plane --level`, `analyze`'s levels: the command's
//! faces of the mip chains (docs/design.md, "Mip chains"). Outside readers of the files:
//! python/tests/test_engine_files.py and crates/wangnoise-io/tests/engine.rs.

mod common;

use common::*;
use wangnoise_io::{read_sidecar, Format, ValueRange};

fn npy(path: &std::path::Path) -> Vec<f32> {
    wangnoise_io::read_image(path, Format::Npy, ValueRange::new(0.0, 1.0).unwrap()).unwrap().data
}

/// Level L of the plane read from a float map through its chain equals the direct plane
/// reduced L times, for K = 2 and 3, two mappings, and a map of 2 tile variants (twice as wide
/// as high, its chain too).
#[test]
fn plane_level_from_the_map_equals_the_reduced_direct_plane() {
    let d = tmp("mips-plane");
    for (k, mapping, v) in [("2", "pcg", "1"), ("3", "md5", "1"), ("2", "md5", "2")] {
        let map = d.join(format!("m{k}-{v}.exr"));
        let args = ["--colors", k, "--tile-size", "64", "--cell-size", "16", "--seed", "5", "--variants", v];
        ok(&[&["generate", "perlin-xor"][..], &args, &["-o", map.to_str().unwrap()]].concat());
        for level in ["0", "2", "6"] {
            let a = d.join(format!("a{k}-{v}-{level}.npy"));
            let b = d.join(format!("b{k}-{v}-{level}.npy"));
            let side = map.with_extension("json");
            let common = ["--tiles", "6x5", "--origin", "-3,2", "--mapping", mapping, "--level", level];
            ok(&[&["plane", "--from", side.to_str().unwrap()][..], &common, &["-o", a.to_str().unwrap()]].concat());
            ok(&[&["plane", "perlin-xor"][..], &args, &common, &["-o", b.to_str().unwrap()]].concat());
            let (va, vb) = (npy(&a), npy(&b));
            let tile = 64usize >> level.parse::<u32>().unwrap();
            assert_eq!(va.len(), 6 * 5 * tile * tile, "K={k} V={v} level {level}");
            assert!(va == vb, "K={k} V={v} {mapping} level {level}: the map's chain differs from the reduced plane");
        }
    }
}

#[test]
fn generate_mips_writes_the_chain_and_its_sidecar() {
    let d = tmp("mips-generate");
    for (out, fmt, levels) in [("p.ktx2", "bc4", 7u64), ("q.dds", "r32f", 7)] {
        let path = d.join(out);
        ok(&[
            "generate",
            "perlin",
            "--tile-size",
            "64",
            "--mips",
            "--texture-format",
            fmt,
            "-o",
            path.to_str().unwrap(),
        ]);
        let s = read_sidecar(path.with_extension("json")).unwrap();
        assert_eq!(s.extra["mips"]["levels"].as_u64(), Some(levels));
        assert_eq!(s.extra["texture"]["format"].as_str(), Some(fmt));
    }
    let path = d.join("few.ktx2");
    ok(&["generate", "perlin", "--mips", "--mip-levels", "3", "-o", path.to_str().unwrap()]);
    assert_eq!(read_sidecar(path.with_extension("json")).unwrap().extra["mips"]["levels"].as_u64(), Some(3));
    // Tile variants: V copies side by side, every level V times as wide as high (KTX2
    // pixelWidth, pixelHeight and levelCount at bytes 20, 24 and 40; DDS dwHeight, dwWidth and
    // dwMipMapCount at 12, 16 and 28), the sidecar's width V K^2 S.
    let u32_at = |b: &[u8], o: usize| u32::from_le_bytes(b[o..o + 4].try_into().unwrap());
    for (out, offsets) in [("v.ktx2", [20, 24, 40]), ("w.dds", [16, 12, 28])] {
        let path = d.join(out);
        ok(&["generate", "perlin", "--variants", "3", "--tile-size", "32", "--mips", "-o", path.to_str().unwrap()]);
        let s = read_sidecar(path.with_extension("json")).unwrap();
        assert_eq!((s.variants, s.width, s.height, s.extra["mips"]["levels"].as_u64()), (3, 384, 128, Some(6)));
        let b = std::fs::read(&path).unwrap();
        assert_eq!(offsets.map(|o| u32_at(&b, o)), [384, 128, 6], "{out}");
    }
    // Without --mips a texture holds level 0.
    let path = d.join("one.dds");
    ok(&["generate", "--recipe", "marble", "--texture-format", "bc7", "-o", path.to_str().unwrap()]);
    assert_eq!(read_sidecar(path.with_extension("json")).unwrap().extra["mips"]["levels"].as_u64(), Some(1));
    // Commands that read images refuse a texture's with a message that says what to do.
    let e = run(&["plane", "--from", d.join("p.json").to_str().unwrap(), "-o", d.join("x.png").to_str().unwrap()]);
    assert_eq!(e.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&e.stderr).contains("engine texture"), "{}", String::from_utf8_lossy(&e.stderr));
}

#[test]
fn refusals_name_the_value_and_write_nothing() {
    let d = tmp("mips-refused");
    let o = |n: &str| d.join(n).to_str().unwrap().to_string();
    refused(&["generate", "perlin", "--mips", "-o", &o("m.png")], &["--mips", "needs a .ktx2 or .dds output"]);
    refused(&["generate", "perlin", "--mips", "--mip-levels", "0", "-o", &o("m.ktx2")], &["--mip-levels 0", "1 to 8"]);
    refused(
        &["generate", "perlin", "--tile-size", "96", "--mips", "--mip-levels", "7", "-o", &o("m.ktx2")],
        &["1 to 6"],
    );
    refused(&["generate", "perlin", "--texture-format", "bc6h", "-o", &o("m.dds")], &["bc6h", "0 or more"]);
    refused(&["generate", "--recipe", "marble", "--texture-format", "r16", "-o", &o("m.ktx2")], &["rgba8, bc7"]);
    refused(&["generate", "perlin", "--format", "exr", "-o", &o("m.ktx2")], &["--texture-format"]);
    refused(&["generate", "perlin", "--mips", "--max-memory-mib", "1", "-o", &o("m.ktx2")], &["mip level"]);
    refused(&["plane", "perlin", "--level", "8", "-o", &o("p.png")], &["--level 8", "0 to 7"]);
    assert!(files_in(&d).is_empty(), "{:?}", files_in(&d));
}

#[test]
fn analyze_reports_the_seams_of_every_level() {
    let d = tmp("mips-analyze");
    let map = d.join("m.exr");
    ok(&["generate", "perlin", "--tile-size", "64", "--cell-size", "16", "-o", map.to_str().unwrap()]);
    let out = d.join("an");
    ok(&["analyze", map.with_extension("json").to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let levels = report["levels"].as_array().unwrap();
    // Levels 0 to 5 keep at least 2 pixels a tile (64 >> 5 = 2).
    assert_eq!(levels.iter().map(|l| l["level"].as_u64().unwrap()).collect::<Vec<_>>(), vec![0, 1, 2, 3, 4, 5]);
    for l in levels {
        let r = l["seams"]["mean_ratio"].as_f64().unwrap();
        assert!(r > 0.5 && r < 1.5, "level {}: mean ratio {r}", l["level"]);
    }
}
