//! Tile variants through the command (issue 16): `generate --variants V` writes a map of V
//! copies of the tile set side by side and a sidecar that lists every copy's tiles; `plane`
//! from that map equals the plane evaluated directly; bad counts are refused by name;
//! `shader --from` bakes the variants in (engine textures of variant maps: cli_mips.rs).

mod common;

use common::*;

fn npy(p: &std::path::Path) -> Vec<f32> {
    let r = wangnoise_io::ValueRange::new(-1.0, 1.0).unwrap();
    wangnoise_io::read_image(p, wangnoise_io::Format::Npy, r).unwrap().data
}

#[test]
fn variant_map_sidecar_and_plane() {
    let d = tmp("variants");
    for (kind, k) in [("edge", "2"), ("corner", "3")] {
        let map = d.join(format!("m-{kind}.npy"));
        let tiling = ["--colors", k, "--tile-size", "48", "--cell-size", "8", "--tiles-kind", kind, "--variants", "2"];
        let mut g = vec!["generate", "worley", "--seed", "4", "-o", map.to_str().unwrap()];
        g.extend(tiling);
        ok(&g);
        let loaded = wangnoise_io::read_map(d.join(format!("m-{kind}.json"))).unwrap();
        let s = &loaded.sidecar;
        let side = s.height;
        assert_eq!((s.variants, s.width, loaded.image.width), (2, 2 * side, 2 * side as usize), "{kind}");
        // Every tile of both copies once, the second copy's columns after the first's.
        let k: u32 = k.parse().unwrap();
        assert_eq!(s.tiles.len() as u32, 2 * k.pow(4));
        let per_copy = side / s.tile_size;
        for t in &s.tiles {
            assert_eq!(t.variant, t.col / per_copy, "{kind} {t}");
        }

        // plane --from the map = plane evaluated directly (invariant 1 through the command), and
        // another surface than the plane of one variant.
        let (p1, p2, p3) =
            (d.join(format!("from-{kind}.npy")), d.join(format!("direct-{kind}.npy")), d.join("one.npy"));
        let region = ["--tiles", "6x4", "--origin", "-3,5", "--mapping", "md5"];
        let sidecar = d.join(format!("m-{kind}.json"));
        let mut a = vec!["plane", "--from", sidecar.to_str().unwrap(), "-o", p1.to_str().unwrap()];
        a.extend(region);
        ok(&a);
        let mut b = vec!["plane", "worley", "--seed", "4", "-o", p2.to_str().unwrap()];
        b.extend(tiling);
        b.extend(region);
        ok(&b);
        assert!(npy(&p1) == npy(&p2), "{kind}: plane --from differs from the direct plane");
        let mut c = vec!["plane", "worley", "--seed", "4", "-o", p3.to_str().unwrap()];
        c.extend(&tiling[..8]);
        c.extend(region);
        ok(&c);
        assert!(npy(&p3) != npy(&p2), "{kind}: variants changed nothing");
    }
}

#[test]
fn bad_variant_counts_are_refused_and_shaders_take_variants() {
    let d = tmp("variants-refused");
    let o = d.join("x.npy");
    let o = o.to_str().unwrap();
    for v in ["0", "65"] {
        refused(
            &["generate", "perlin", "--variants", v, "-o", o],
            &[&format!("tile variant count {v}"), "accepted: 1 to 64", "--variants"],
        );
    }
    // Huge: refused by the memory estimate before any work, naming the size.
    refused(
        &["generate", "perlin", "--variants", "64", "--colors", "8", "--tile-size", "1024", "-o", o],
        &["a Wang map of 4194304x65536 pixels", "--max-memory-mib"],
    );
    ok(&["generate", "perlin", "--variants", "2", "--tile-size", "32", "-o", o]);
    // The shader library places variants too: the export bakes their count in.
    let wgsl = ok(&["shader", "--from", d.join("x.json").to_str().unwrap()]);
    assert!(wgsl.contains("const WN_VARIANTS: u32 = 2u;") && wgsl.contains("fn wn_plane_variant("), "{wgsl}");
}
