//! `wangnoise cube-map`, `wangnoise volume` and `sample` on the Wang solid, end to end.

mod common;

use common::*;

fn s(p: &std::path::Path) -> &str {
    p.to_str().unwrap()
}

/// A block of the solid read from the cube map (`volume --from`) equals the same block
/// evaluated directly, byte for byte, for every mapping with a 3D form (invariant 1); the
/// sidecar describes the map; `sample` at a voxel's centre gives the volume's value.
#[test]
fn the_solid_from_the_cube_map_is_the_direct_solid() {
    let d = tmp("volume-map");
    for noise in ["perlin", "better-gradient", "worley"] {
        let (tile, cell) = if noise == "worley" { ("20", "4") } else { ("16", "4") };
        let map = d.join(format!("{noise}.npy"));
        ok(&["cube-map", noise, "--tile-size", tile, "--cell-size", cell, "--seed", "3", "-o", s(&map)]);
        let (side, vol) = wangnoise_io::read_cube_map(&map, 1 << 30).unwrap();
        assert_eq!((side.side, side.colors, side.cubes.len()), (4 * tile.parse::<u32>().unwrap(), 2, 64));
        assert_eq!(vol.size, [side.side as usize; 3]);
        for mapping in ["pcg", "md5", "perm:8"] {
            let (a, b) = (d.join("a.npy"), d.join("b.npy"));
            let block = ["--cubes", "3x2x2", "--origin", "-1,5,-7", "--mapping", mapping];
            let json = map.with_extension("json");
            ok(&[&["volume", "--from", s(&json)][..], &block, &["-o", s(&a)]].concat());
            let direct = [noise, "--tile-size", tile, "--cell-size", cell, "--seed", "3"];
            ok(&[&["volume"][..], &direct, &block, &["-o", s(&b)]].concat());
            assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), "{noise} {mapping}");
        }
    }
    // sample: voxel (x, y, z) of the block is the point at its centre (cells of 4 voxels split
    // exactly, so the values are equal).
    let v = d.join("v.npy");
    ok(&[
        "volume",
        "perlin",
        "--tile-size",
        "16",
        "--cell-size",
        "4",
        "--cubes",
        "2x2x2",
        "--mapping",
        "md5",
        "-o",
        s(&v),
    ]);
    let vol = wangnoise_io::read_volume_npy(&v, 1 << 30).unwrap();
    let out = ok(&[
        "sample",
        "perlin",
        "--addressing",
        "wang-plane",
        "--tile-size",
        "16",
        "--cell-size",
        "4",
        "--mapping",
        "md5",
        "0.5,0.5,0.5",
        "20.5,3.5,9.5",
        "31.5,17.5,30.5",
    ]);
    let got: Vec<f32> = out.lines().map(|l| l.parse().unwrap()).collect();
    let at = |x: usize, y: usize, z: usize| vol.data[(z * 32 + y) * 32 + x];
    assert_eq!(got, vec![at(0, 0, 0), at(20, 3, 9), at(31, 17, 30)]);
    // The cube map through sample's wang-map is the cube map's voxels.
    let map = wangnoise_io::read_cube_map(d.join("perlin.json"), 1 << 30).unwrap().1;
    let out = ok(&[
        "sample",
        "perlin",
        "--addressing",
        "wang-map",
        "--tile-size",
        "16",
        "--cell-size",
        "4",
        "--seed",
        "3",
        "5.5,40.5,63.5",
    ]);
    assert_eq!(out.trim().parse::<f32>().unwrap(), map.data[(63 * 64 + 40) * 64 + 5]);
    let _ = std::fs::remove_dir_all(&d);
}

/// Refusals name the value and what is accepted, before any work: huge volumes with their
/// memory estimate and the flag that raises the limit, outputs that are not volumes, mappings
/// without a 3D form, cubes too small for the band, bad block sizes.
#[test]
fn refusals_are_clear() {
    let d = tmp("volume-refusals");
    let out = d.join("x.npy");
    refused(
        &["volume", "perlin", "--cubes", "1000x1000x1000", "-o", s(&out)],
        &["32000x32000x32000 voxels", "MiB", "--max-memory-mib"],
    );
    refused(
        &["cube-map", "perlin", "--colors", "4", "--tile-size", "64", "-o", s(&out)],
        &["1024x1024x1024 voxels", "--max-memory-mib"],
    );
    refused(&["volume", "perlin", "-o", s(&d.join("x.png"))], &["x.png", ".npy"]);
    refused(&["volume", "perlin", "--mapping", "bbs", "-o", s(&out)], &["bbs", "Wang cubes", "pcg, md5, perm:N"]);
    refused(
        &["sample", "perlin", "--addressing", "wang-plane", "--mapping", "stochastic", "1,2,3"],
        &["stochastic", "Wang cubes"],
    );
    refused(&["volume", "gabor", "-o", s(&out)], &["cells per tile 2", "at least 3"]);
    refused(&["volume", "worley", "-o", s(&out)], &["cells per tile 2", "at least 5"]);
    refused(&["volume", "perlin", "--cubes", "2x0x2", "-o", s(&out)], &["--cubes '2x0x2'", "WxHxD"]);
    refused(&["volume", "perlin", "--addressing", "wang-plane", "-o", s(&out)], &["wang-plane", "wang-solid"]);
    refused(&["volume", "perlin", "--addressing", "unbounded", "--mapping", "md5", "-o", s(&out)], &["--mapping"]);
    let map = d.join("m.npy");
    ok(&["cube-map", "perlin", "--tile-size", "8", "--cell-size", "4", "-o", s(&map)]);
    let json = map.with_extension("json");
    refused(&["volume", "--from", s(&json), "--cell-size", "8", "-o", s(&out)], &["--from", "given: --cell-size"]);
    refused(&["volume", "--from", s(&json), "--addressing", "unbounded", "-o", s(&out)], &["given: --addressing"]);
    refused(&["volume", "--from", s(&json), "--colors", "3", "-o", s(&out)], &["--colors"]);
    // A volume replaced under its sidecar is refused by the recorded CRC.
    std::fs::write(&map, std::fs::read(&map).unwrap().iter().map(|b| b ^ 1).collect::<Vec<u8>>()).unwrap();
    refused(&["volume", "--from", s(&json), "-o", s(&out)], &["CRC"]);
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// KTX2 3D textures (issue 17): a cube map written as `.ktx2` holds the voxels of the `.npy`
/// one, with its sidecar beside it, and `volume --from` reads it to the block read from the
/// `.npy` map; a volume written as `.ktx2` holds the `.npy` volume's voxels.
#[test]
fn cube_maps_and_volumes_as_ktx2_hold_the_npy_voxels() {
    let d = tmp("volume-ktx2");
    let noise = ["perlin", "--tile-size", "16", "--cell-size", "4", "--seed", "5"];
    let (npy, ktx) = (d.join("n/cubes.npy"), d.join("k/cubes.ktx2"));
    for p in [&npy, &ktx] {
        ok(&[&["cube-map"][..], &noise, &["-o", s(p)]].concat());
    }
    let (_, a) = wangnoise_io::read_cube_map(&npy, 1 << 30).unwrap();
    let (side, b) = wangnoise_io::read_cube_map(d.join("k/cubes.json"), 1 << 30).unwrap();
    assert_eq!((side.image.as_str(), &b), ("cubes.ktx2", &a));
    let block = ["--cubes", "2x2x1", "--origin", "3,-2,1", "--mapping", "md5"];
    let (x, y, z) = (d.join("x.npy"), d.join("y.npy"), d.join("z.ktx2"));
    ok(&[&["volume", "--from", s(&npy.with_extension("json"))][..], &block, &["-o", s(&x)]].concat());
    ok(&[&["volume", "--from", s(&d.join("k/cubes.json"))][..], &block, &["-o", s(&y)]].concat());
    assert_eq!(std::fs::read(&x).unwrap(), std::fs::read(&y).unwrap());
    ok(&[&["volume"][..], &noise, &block, &["-o", s(&z)]].concat());
    let (size, voxels) = wangnoise_io::engine::read_ktx2_volume(&std::fs::read(&z).unwrap()).unwrap();
    let direct = wangnoise_io::read_volume_npy(&x, 1 << 30).unwrap();
    assert_eq!((size.map(|n| n as usize), voxels), (direct.size, direct.data));
}

/// `shader --cube-map` bakes the Wang solid in: `WN_SOLID_*` constants of the mapping (its hash
/// seed, the map's cells per cube and zone bounds, perm:N's kind, N and table offset) and
/// perm:N's three face tables in the table texture at that offset (what solid.wgsl reads;
/// `crates/wangnoise-gpu/tests/solid.rs` runs such an include); it refuses --from with it and
/// mappings without a 3D form.
#[test]
fn shader_bakes_the_solid_of_a_cube_map() {
    let d = tmp("shader-cubes");
    let map = d.join("cubes.ktx2");
    ok(&["cube-map", "perlin", "--tile-size", "16", "--cell-size", "4", "--seed", "6", "-o", s(&map)]);
    let (json, inc, npy) = (d.join("cubes.json"), d.join("s.wgsl"), d.join("t.npy"));
    let args = ["shader", "--cube-map", s(&json), "--mapping", "perm:8", "-o", s(&inc), "--tables-out", s(&npy)];
    ok(&args);
    let text = std::fs::read_to_string(&inc).unwrap();
    let constant = |name: &str| -> u32 {
        let at = text.find(&format!("const WN_{name}: u32 = ")).unwrap_or_else(|| panic!("WN_{name} in the include"));
        let rest = &text[at..];
        rest[rest.find('=').unwrap() + 2..rest.find("u;").unwrap()].parse().unwrap()
    };
    let m = wangnoise::tiling::CubeMapping::new(&wangnoise::tiling::MappingSpec::Perm { n: 8 }, 2, 6).unwrap();
    assert_eq!([constant("SOLID_K"), constant("SOLID_SEED"), constant("SOLID_MAPPING")], [2, m.hash_seed(), 3]);
    assert_eq!([constant("SOLID_CELLS"), constant("SOLID_LO"), constant("SOLID_HI")], [4, 1, 0]);
    assert_eq!([constant("SOLID_N"), constant("SOLID_TILE")], [8, 16]);
    let bytes = std::fs::read(&npy).unwrap();
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let words: Vec<u32> =
        bytes[10 + header_len..].chunks(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
    let tp = constant("SOLID_TP") as usize;
    assert_eq!(&words[tp..tp + 24], &m.perm_tables().unwrap().concat()[..]);
    refused(&["shader", "--cube-map", s(&json), "--from", s(&json)], &["--from", "--cube-map"]);
    refused(&["shader", "--cube-map", s(&json), "--mapping", "bbs"], &["bbs", "Wang cubes"]);
}
