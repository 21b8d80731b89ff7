//! Corner tiles (issue 16) end to end: the invariants of docs/design.md for maps of the complete
//! corner tile set and planes laid from them, every noise, K = 2 and 3.

mod common;

use common::*;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_region, WangSampler};
use wangnoise::tiling::pattern::{chi_square_quantile, chi_square_uniform, placed_tile_counts};
use wangnoise::tiling::{CornerLayout, MappingSpec, Placement, TileKind, TileMapping};

fn corner(colors: u32, tile_size: u32, band: Option<u32>) -> TilingSpec {
    TilingSpec { colors, tile_size, band, kind: TileKind::Corner, variants: 1 }
}

/// Every noise kind with default parameters (Gabor with fewer impulses, to keep this quick).
fn kinds() -> Vec<NoiseKind> {
    NoiseKind::NAMES
        .iter()
        .map(|n| match NoiseKind::by_name(n).unwrap() {
            NoiseKind::Gabor { magnitude, a, f0, omega0, .. } => {
                NoiseKind::Gabor { magnitude, a, f0, omega0, impulses: 24.0 }
            }
            NoiseKind::GaborIsotropic { magnitude, a, f0, .. } => {
                NoiseKind::GaborIsotropic { magnitude, a, f0, impulses: 24.0 }
            }
            k => k,
        })
        .collect()
}

/// Invariant 1: the plane assembled from the corner map's tiles equals the directly evaluated
/// corner plane bit for bit, for every noise, K = 2 and 3, every mapping, both render paths,
/// at the smallest band and a wider one, single octaves and fBm.
#[test]
fn map_equals_plane() {
    let mut case = 0u32;
    for kind in kinds() {
        let min = kind.reach().min_band();
        for k in [2u32, 3] {
            for band in [min, min + 1] {
                case += 1;
                let t = corner(k, 8 * (2 * band + 2).max(6), Some(band));
                let mut s = NoiseSpec::new(kind.clone(), 8, case * 7919);
                if case % 3 == 0 {
                    s.fractal = Fractal { mode: FractalMode::Fbm, octaves: 2, lacunarity: 2, gain: 0.5 };
                }
                let maps = mappings(k);
                for spec in [&maps[case as usize % maps.len()], &MappingSpec::Pcg] {
                    let m = TileMapping::new(spec, k, case).unwrap();
                    let path = if case % 2 == 0 { RenderPath::Default } else { RenderPath::Optimized };
                    let (assembled, direct) = plane_both(&s, &t, &m, (-3, -2, 5, 4), path);
                    assert!(assembled == direct, "{kind:?} K={k} band={band} {spec} octaves {}", s.fractal.octaves);
                }
            }
        }
    }
}

/// Invariant 2: seams of the assembled corner plane are like the inside of tiles, for every
/// mapping; an unbounded texture of map size fails the same test.
#[test]
fn seamless_and_wrong_maps_are_caught() {
    for name in ["perlin", "better-gradient", "worley"] {
        for k in [2u32, 3] {
            let t = corner(k, 32, None);
            let s = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 4, 11);
            let m = map(&s, &t);
            let (w, h) = (32 * 12, 32 * 10);
            for spec in mappings(k) {
                let mapping = TileMapping::new(&spec, k, 5).unwrap();
                let plane = WangSampler::new(&m, 1, &t, &mapping).unwrap().region(-64, 32, w, h);
                let st = seam_stats(&plane, w, h, 32);
                assert!(seamless(&st), "{name} K={k} {spec}: {st:?}");
            }
            let mapping = TileMapping::new(&MappingSpec::Pcg, k, 5).unwrap();
            let f = Field::new(&s, &Addressing::Unbounded).unwrap();
            let side = t.map_side() as usize;
            let unbounded = render_region(&f, 0, 0, side, side, RenderPath::Optimized, None);
            // (The edge-tile map read as corner tiles is wrong too, but its seams are only
            // 1.36 x the inside, within this test's 1.5; map_equals_plane catches it exactly.)
            for (what, broken) in [("unbounded texture", unbounded)] {
                let st = seam_stats(&WangSampler::new(&broken, 1, &t, &mapping).unwrap().region(0, 0, w, h), w, h, 32);
                assert!(!seamless(&st), "{name} K={k}: the {what} passed the seam test: {st:?}");
            }
        }
    }
}

/// Invariant 3 for corner tiles: with band r, the `r`-cell square at each corner of a tile
/// depends only on that corner's color, and the strip along an edge (away from the corners)
/// only on the edge's two corner colors: bit-identical in every map tile that shares them,
/// and different for different colors (edge tiles' corners are all alike, which is what
/// corner tiles change).
#[test]
fn corner_and_edge_identity() {
    for name in ["perlin", "olano", "better-gradient"] {
        for k in [2u32, 3] {
            let band = 2u32;
            let (w, c) = (4usize, 10usize);
            let t = corner(k, (w * c) as u32, Some(band));
            let s = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), w as u32, 3);
            let reach = s.noise.reach().min_band() as usize;
            let m = &map(&s, &t);
            let layout = CornerLayout::new(k).unwrap();
            let (side, ts) = (t.map_side() as usize, t.tile_size as usize);
            // Pixels within `r` of a line read only lattice points in its zone.
            let r = (band as usize - reach) * w;
            let block = |col: u32, row: u32, x0: usize, y0: usize, xs: usize, ys: usize| -> Vec<f32> {
                let (ox, oy) = (col as usize * ts + x0, row as usize * ts + y0);
                (0..ys).flat_map(|y| (0..xs).map(move |x| m[(oy + y) * side + ox + x])).collect()
            };
            let along = (band as usize + 1) * w..(c - band as usize - 1) * w;
            let mut corners: Vec<Vec<(u32, Vec<f32>)>> = vec![Vec::new(); 4];
            let mut edges: Vec<Vec<(u32, Vec<f32>)>> = vec![Vec::new(); 4];
            for row in 0..layout.side() {
                for col in 0..layout.side() {
                    let tile = layout.tile_at(col, row);
                    let far = ts - r;
                    for (i, (color, x0, y0)) in
                        [(tile.nw, 0, 0), (tile.ne, far, 0), (tile.sw, 0, far), (tile.se, far, far)]
                            .into_iter()
                            .enumerate()
                    {
                        corners[i].push((color, block(col, row, x0, y0, r, r)));
                    }
                    let (a0, n) = (along.start, along.len());
                    let pair = |a: u32, b: u32| a * k + b;
                    for (i, (color, x0, y0, xs, ys)) in [
                        (pair(tile.nw, tile.sw), 0, a0, r, n),
                        (pair(tile.ne, tile.se), far, a0, r, n),
                        (pair(tile.nw, tile.ne), a0, 0, n, r),
                        (pair(tile.sw, tile.se), a0, far, n, r),
                    ]
                    .into_iter()
                    .enumerate()
                    {
                        edges[i].push((color, block(col, row, x0, y0, xs, ys)));
                    }
                }
            }
            for (what, groups, count) in [("corner", &corners, k), ("edge", &edges, k * k)] {
                for (i, list) in groups.iter().enumerate() {
                    let mut first: Vec<Option<&Vec<f32>>> = vec![None; count as usize];
                    for (color, v) in list {
                        match first[*color as usize] {
                            None => first[*color as usize] = Some(v),
                            Some(f) => assert!(f == v, "{name} K={k} {what} {i} color {color}: differs"),
                        }
                    }
                    let distinct: std::collections::HashSet<Vec<u32>> =
                        first.iter().map(|v| v.unwrap().iter().map(|x| x.to_bits()).collect()).collect();
                    assert_eq!(distinct.len(), count as usize, "{name} K={k} {what} {i}: colors alike");
                }
            }
        }
    }
}

/// Invariant 4 for corner tiles: every one of the K^4 tiles is laid with frequency K^-4
/// (chi-square at p = 0.001) by pcg, md5 and the stochastic mapping; bbs and perm are biased
/// (recorded).
#[test]
fn corner_tiles_are_uniform_for_every_mapping() {
    for k in [2u32, 3] {
        let placement = Placement::new(TileKind::Corner, k).unwrap();
        for spec in mappings(k) {
            let m = TileMapping::new(&spec, k, 77).unwrap();
            let (w, h) = counting_region(&spec);
            let counts = placed_tile_counts(&placement, &m, -50, 17, w, h);
            assert!(counts.iter().all(|&c| c > 0), "{spec} K={k}: a tile never laid");
            let chi = chi_square_uniform(&counts);
            let limit = chi_square_quantile((k.pow(4) - 1) as f64, 3.09);
            if matches!(spec, MappingSpec::Bbs { .. } | MappingSpec::Perm { .. }) {
                // bbs: biased as for edge tiles. perm: a vertex column walks one table, so a
                // tile's west and east corner pairs are pairs of one fixed sequence at a fixed
                // shift, and the pair counts of that one sequence are not uniform (measured in
                // docs/design.md, "Known limitations").
                eprintln!("corner {spec} K={k}: chi-square {chi:.1} vs limit {limit:.1}");
            } else {
                assert!(chi < limit, "{spec} K={k}: chi-square {chi:.1} >= {limit:.1}");
            }
        }
    }
}

/// Corner tiles need a layout: K = 4 (even, above 2) is refused by name where the field is
/// built, not with a panic.
#[test]
fn unsupported_corner_counts_are_refused() {
    let s = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 8, 1);
    for k in [4u32, 6] {
        let e = Field::new(&s, &Addressing::WangMap(corner(k, 32, None))).unwrap_err().to_string();
        assert!(e.contains(&format!("corner color count {k}")) && e.contains("2 or an odd count"), "{e}");
        assert!(corner(k, 32, None).layout().is_err());
    }
}
