//! Tile variants (issue 16): a map of `V` copies of the tile set side by side, alike on their
//! edges and corners and different inside, and planes laid from it with the mapping's variant
//! of each tile. The invariants of docs/design.md for edge and corner tiles, every noise.

mod common;

use common::*;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::WangSampler;
use wangnoise::tiling::pattern::{chi_square_quantile, chi_square_uniform, placed_tile_counts};
use wangnoise::tiling::{MappingSpec, Placement, TileKind, TileMapping};

fn tiling(kind: TileKind, colors: u32, tile_size: u32, band: Option<u32>, variants: u32) -> TilingSpec {
    TilingSpec { colors, tile_size, band, kind, variants }
}

/// Invariant 1: the plane assembled from a map with variants equals the directly evaluated
/// plane bit for bit, for every noise, edge and corner tiles, V = 2 (and 3), both render paths.
#[test]
fn map_equals_plane_with_variants() {
    for (case, name) in NoiseKind::NAMES.iter().enumerate() {
        let kind = NoiseKind::by_name(name).unwrap();
        let band = kind.reach().min_band();
        let tile_kind = if case % 2 == 0 { TileKind::Edge } else { TileKind::Corner };
        let variants = if case % 3 == 2 { 3 } else { 2 };
        let t = tiling(tile_kind, 2, 8 * (2 * band + 2).max(6), None, variants);
        let mut s = NoiseSpec::new(kind, 8, case as u32 * 31 + 1);
        if case % 4 == 0 {
            s.fractal = Fractal { mode: FractalMode::Fbm, octaves: 2, lacunarity: 2, gain: 0.5 };
        }
        for spec in [MappingSpec::Pcg, MappingSpec::Md5, MappingSpec::Stochastic { width: 5, height: 3 }] {
            let m = TileMapping::new(&spec, 2, case as u32).unwrap();
            let path = if case % 2 == 0 { RenderPath::Default } else { RenderPath::Optimized };
            let (assembled, direct) = plane_both(&s, &t, &m, (-3, -2, 5, 4), path);
            assert!(assembled == direct, "{name} {tile_kind} V={variants} {spec}");
        }
    }
}

/// Invariant 2: seams of the assembled plane are like the inside of tiles.
#[test]
fn seamless_with_variants() {
    for (name, kind) in [("perlin", TileKind::Edge), ("better-gradient", TileKind::Corner), ("worley", TileKind::Edge)]
    {
        let t = tiling(kind, 2, 32, None, 2);
        let s = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 4, 9);
        let m = map(&s, &t);
        let (w, h) = (32 * 12, 32 * 10);
        let mapping = TileMapping::new(&MappingSpec::Pcg, 2, 5).unwrap();
        let plane = WangSampler::new(&m, 1, &t, &mapping).unwrap().region(-64, 32, w, h);
        let st = seam_stats(&plane, w, h, 32);
        assert!(seamless(&st), "{name} {kind}: {st:?}");
    }
}

/// Invariant 3 with variants: pixels within the band of a tile's edges (edges and corners)
/// are bit-identical in every copy of the tile, so seams match whichever variant lies on
/// either side; the insides of the copies differ.
#[test]
fn variants_share_their_borders_and_differ_inside() {
    for (name, kind) in [("perlin", TileKind::Edge), ("olano", TileKind::Corner), ("better-gradient", TileKind::Edge)] {
        let (w, c, band) = (4usize, 10usize, 2u32);
        let t = tiling(kind, 2, (w * c) as u32, Some(band), 3);
        let s = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), w as u32, 3);
        let m = map(&s, &t);
        let (width, side, ts) = (t.map_width() as usize, t.map_side() as usize, t.tile_size as usize);
        // Pixels within `r` of an edge line read only lattice points in its zone.
        let r = (band as usize - s.noise.reach().min_band() as usize) * w;
        let inner = (band as usize + 2) * w..(c - band as usize - 1) * w;
        let (mut border, mut inside_same, mut inside) = (0usize, 0usize, 0usize);
        for y in 0..side {
            for x in 0..side {
                let (lx, ly) = (x % ts, y % ts);
                let edge = lx < r || ly < r || lx >= ts - r || ly >= ts - r;
                let middle = inner.contains(&lx) && inner.contains(&ly);
                for v in 1..3 {
                    let (a, b) = (m[y * width + x], m[y * width + v * side + x]);
                    if edge {
                        border += 1;
                        assert!(a == b, "{name} {kind}: variant {v} differs at border pixel ({x}, {y})");
                    } else if middle {
                        inside += 1;
                        inside_same += (a == b) as usize;
                    }
                }
            }
        }
        assert!(border > 0 && inside > 0);
        assert!(
            inside_same * 100 < inside,
            "{name} {kind}: {inside_same} of {inside} inner pixels alike across variants"
        );
    }
}

/// Invariant 4 with variants: each of the `V K^4` tiles is laid with frequency `1 / (V K^4)`
/// (chi-square at p = 0.001) by pcg, md5 and the stochastic mapping, edge and corner tiles.
#[test]
fn variants_are_laid_uniformly() {
    for (kind, k, v) in
        [(TileKind::Edge, 2u32, 2u32), (TileKind::Edge, 3, 4), (TileKind::Corner, 2, 4), (TileKind::Corner, 3, 2)]
    {
        let placement = Placement::with_variants(kind, k, v).unwrap();
        for spec in [MappingSpec::Pcg, MappingSpec::Md5, MappingSpec::Stochastic { width: 256, height: 256 }] {
            let m = TileMapping::new(&spec, k, 41).unwrap();
            let counts = placed_tile_counts(&placement, &m, -70, 13, 256, 256);
            assert_eq!(counts.len() as u32, v * k.pow(4));
            assert!(counts.iter().all(|&c| c > 0), "{kind} K={k} V={v} {spec}: a tile never laid");
            let chi = chi_square_uniform(&counts);
            let limit = chi_square_quantile((v * k.pow(4) - 1) as f64, 3.09);
            assert!(chi < limit, "{kind} K={k} V={v} {spec}: chi-square {chi:.1} >= {limit:.1}");
        }
    }
}

/// A variant count outside 1 to 64 is refused by name where the field is built.
#[test]
fn bad_variant_counts_are_refused() {
    let s = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 8, 1);
    for v in [0u32, 65, u32::MAX] {
        let t = tiling(TileKind::Edge, 2, 32, None, v);
        let m = TileMapping::new(&MappingSpec::Pcg, 2, 1).unwrap();
        for a in [Addressing::WangMap(t), Addressing::WangPlane(t, m)] {
            let e = Field::new(&s, &a).unwrap_err().to_string();
            assert!(e.contains(&format!("tile variant count {v}")) && e.contains("accepted: 1 to 64"), "{e}");
        }
    }
}
