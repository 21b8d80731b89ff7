//! Corner tiles through the command (issue 16): `generate --tiles-kind corner` writes the
//! corner map and a sidecar that lists every corner tile with its corner colors; `plane` from
//! that map equals the plane evaluated directly, and `sample` gives the plane's values.

mod common;

use common::*;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::tiling::{CornerLayout, TileKind};

fn npy(p: &std::path::Path) -> wangnoise_io::MapImage {
    wangnoise_io::read_image(p, wangnoise_io::Format::Npy, wangnoise_io::ValueRange::new(-1.0, 1.0).unwrap()).unwrap()
}

#[test]
fn corner_map_sidecar_plane_and_sample() {
    let d = tmp("corner");
    for (k, noise) in [(2u32, "perlin"), (3, "worley")] {
        let map = d.join(format!("m{k}.npy"));
        let ks = k.to_string();
        let tiling =
            ["--colors", &ks, "--tile-size", "64", "--cell-size", "8", "--seed", "5", "--tiles-kind", "corner"];
        let mut g = vec!["generate", noise, "-o", map.to_str().unwrap()];
        g.extend(tiling);
        ok(&g);
        let loaded = wangnoise_io::read_map(d.join(format!("m{k}.json"))).unwrap();
        let s = &loaded.sidecar;
        assert_eq!((s.tile_kind, s.layout.as_str()), (TileKind::Corner, "corner-torus"));
        // Every corner tile once, at the place the corner layout gives it.
        let layout = CornerLayout::new(k).unwrap();
        let mut seen = std::collections::HashSet::new();
        for t in &s.tiles {
            let c = t.corners.expect("corner colors");
            let want = layout.tile_at(t.col, t.row);
            assert_eq!([c.nw, c.ne, c.sw, c.se], [want.nw, want.ne, want.sw, want.se], "K={k} {t}");
            assert!(seen.insert([c.nw, c.ne, c.sw, c.se]));
        }
        assert_eq!(seen.len(), k.pow(4) as usize);
        // The image is the library's corner map.
        let spec = NoiseSpec::new(NoiseKind::by_name(noise).unwrap(), 8, 5);
        let t = TilingSpec { colors: k, tile_size: 64, band: None, kind: TileKind::Corner, variants: 1 };
        let f = Field::new(&spec, &Addressing::WangMap(t)).unwrap();
        assert!(loaded.image.data == wangnoise::raster::render_map(&f, &t, RenderPath::Optimized, None), "K={k}");
        // The edge map of the same noise differs (the corners carry colors now).
        let edge = Field::new(&spec, &Addressing::WangMap(TilingSpec { kind: TileKind::Edge, ..t })).unwrap();
        assert!(loaded.image.data != wangnoise::raster::render_map(&edge, &t, RenderPath::Optimized, None));

        // plane --from the map = plane evaluated directly (invariant 1 through the command).
        let (p1, p2) = (d.join(format!("from{k}.npy")), d.join(format!("direct{k}.npy")));
        let sidecar = d.join(format!("m{k}.json"));
        let region = ["--tiles", "5x3", "--origin", "-2,7", "--mapping", "md5"];
        let mut a = vec!["plane", "--from", sidecar.to_str().unwrap(), "-o", p1.to_str().unwrap()];
        a.extend(region);
        ok(&a);
        let mut b = vec!["plane", noise, "-o", p2.to_str().unwrap()];
        b.extend(tiling);
        b.extend(region);
        ok(&b);
        let (from, direct) = (npy(&p1), npy(&p2));
        assert!(from.data == direct.data, "K={k}: plane --from differs from the direct plane");
        // An edge-tile plane of the same noise is another surface.
        let p3 = d.join(format!("edge{k}.npy"));
        let mut c = vec!["plane", noise, "-o", p3.to_str().unwrap(), "--tiles-kind", "edge"];
        c.extend(&tiling[..8]);
        c.extend(region);
        ok(&c);
        assert!(npy(&p3).data != direct.data);

        // sample on the corner plane: pixel (x, y) of the region is the point (x0 + x + 0.5, ...).
        let (x, y) = (17usize, 101usize);
        let point = format!("{},{}", -2.0 * 64.0 + x as f64 + 0.5, 7.0 * 64.0 + y as f64 + 0.5);
        let mut sm = vec!["sample", noise, "--addressing", "wang-plane", "--mapping", "md5"];
        sm.extend(tiling);
        sm.push(&point);
        let got: f32 = ok(&sm).trim().parse().unwrap();
        assert_eq!(got, direct.data[y * direct.width + x], "K={k}");
    }
}

#[test]
fn corner_tiles_refused_where_they_do_not_apply() {
    let d = tmp("corner-refused");
    let out = d.join("x.npy");
    let o = out.to_str().unwrap();
    refused(
        &["generate", "perlin", "--tiles-kind", "corner", "--colors", "4", "-o", o],
        &["corner color count 4", "2 or an odd count", "--tiles-kind corner"],
    );
    refused(&["generate", "perlin", "--tiles-kind", "corners", "-o", o], &["'corners'", "edge, corner"]);
    refused(&["sample", "perlin", "--tiles-kind", "corner", "1,2"], &["--tiles-kind", "no effect"]);
}

#[test]
fn shader_from_a_corner_map() {
    let d = tmp("corner-shader");
    let out = d.join("x.npy");
    let o = out.to_str().unwrap();
    // The exported map samplers place corner tiles: `shader --from` takes a corner map and
    // bakes in its tile kind and the corner layout's table.
    ok(&["generate", "perlin", "--tiles-kind", "corner", "--colors", "3", "--tile-size", "32", "-o", o]);
    let sidecar = d.join("x.json");
    let tables = d.join("t.npy");
    let s = ok(&["shader", "--from", sidecar.to_str().unwrap(), "--tables-out", tables.to_str().unwrap()]);
    assert!(s.contains("corner tiles, K = 3 colors") && s.contains("fn wn_plane_layout() -> WnAddr"), "{s}");
    assert!(s.contains("WnAddr(3u, 0u, 0i, 0i, 3u, 1u, "), "the layout is a corner plane's: {s}");
}
