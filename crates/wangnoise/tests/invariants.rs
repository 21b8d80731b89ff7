//! The invariants of docs/design.md for the Perlin family, every mapping and K in {2, 3, 4}.

mod common;

use common::*;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::noise::{Gradients2, PerlinTable};
use wangnoise::raster::{render_region, WangSampler};
use wangnoise::tiling::pattern::{chi_square_quantile, chi_square_uniform, measure_period, repeats_with, tile_counts};
use wangnoise::tiling::{MappingSpec, TileMapping, WeiLayout};

fn perlin_family() -> Vec<NoiseKind> {
    vec![
        NoiseKind::Perlin { table: PerlinTable::Seeded, gradients: Gradients2::Isotropic },
        NoiseKind::Perlin { table: PerlinTable::Seeded, gradients: Gradients2::Cube },
        NoiseKind::Perlin { table: PerlinTable::Reference, gradients: Gradients2::Cube },
        NoiseKind::PerlinXor { gradients: Gradients2::Isotropic },
        NoiseKind::Olano { modulus: 59989, gradients: Gradients2::Isotropic },
    ]
}

fn spec(kind: &NoiseKind, cell: u32, seed: u32, octaves: u32) -> NoiseSpec {
    let mut s = NoiseSpec::new(kind.clone(), cell, seed);
    if octaves > 1 {
        s.fractal = Fractal { mode: FractalMode::Fbm, octaves, lacunarity: 2, gain: 0.5 };
    }
    s
}

/// Invariant 1: the plane read from the map through a tile mapping equals direct evaluation
/// on the plane, bit for bit (both paths evaluate the same keys with the same offsets).
#[test]
fn map_equals_plane() {
    let mut case = 0u32;
    for kind in perlin_family() {
        for k in 2..=4u32 {
            for mapping in mappings(k) {
                for (band, octaves) in [(0, 1), (1, 2)] {
                    case += 1;
                    let t = TilingSpec { colors: k, tile_size: 32, band: Some(band), ..TilingSpec::default() };
                    let s = spec(&kind, 8, case * 7919, octaves);
                    let m = TileMapping::new(&mapping, k, case).unwrap();
                    let path = if case % 2 == 0 { RenderPath::Default } else { RenderPath::Optimized };
                    let (assembled, direct) = plane_both(&s, &t, &m, (-3, -2, 5, 4), path);
                    assert!(assembled == direct, "{kind:?} K={k} {mapping} band={band} octaves={octaves}");
                }
            }
        }
    }
}

/// Invariant 2: across tile seams of a plane assembled from the map, neighbour jumps are like
/// those inside tiles; a map made without Wang addressing fails the same test.
#[test]
fn seamless_and_a_broken_map_is_caught() {
    for kind in perlin_family() {
        for k in 2..=4u32 {
            let t = TilingSpec { colors: k, tile_size: 32, band: None, ..TilingSpec::default() };
            let s = spec(&kind, 4, 11, 1);
            let m = map(&s, &t);
            let (w, h) = (32 * 12, 32 * 10);
            for spec in mappings(k) {
                let mapping = TileMapping::new(&spec, k, 5).unwrap();
                let sampler = WangSampler::new(&m, 1, &t, &mapping).unwrap();
                let plane = sampler.region(-64, 32, w, h);
                let st = seam_stats(&plane, w, h, 32);
                assert!(seamless(&st), "{kind:?} K={k} {spec}: {st:?}");
            }
            let mapping = TileMapping::new(&MappingSpec::Pcg, k, 5).unwrap();

            // Mutation: the same noise rendered as an ordinary (unbounded) texture of map size.
            let f = Field::new(&s, &Addressing::Unbounded).unwrap();
            let side = t.map_side() as usize;
            let broken = render_region(&f, 0, 0, side, side, RenderPath::Optimized, None);
            let sampler = WangSampler::new(&broken, 1, &t, &mapping).unwrap();
            let st = seam_stats(&sampler.region(0, 0, w, h), w, h, 32);
            assert!(!seamless(&st), "{kind:?} K={k}: broken map passed the seam test: {st:?}");
        }
    }
}

/// Invariant 3: with band r > 0, Perlin pixels whose 2x2 lattice footprint lies in the band
/// (r cells along each edge, away from the corners) are bit-identical in every map tile that
/// shares the edge color.
#[test]
fn band_identity() {
    for kind in perlin_family() {
        for k in [2u32, 3] {
            for band in [1u32, 2] {
                let (w, c) = (4u32, 8u32);
                let t = TilingSpec { colors: k, tile_size: w * c, band: Some(band), ..TilingSpec::default() };
                let s = spec(&kind, w, 3, 1);
                let m = map(&s, &t);
                let layout = WeiLayout::new(k).unwrap();
                let side = t.map_side() as usize;
                let ts = t.tile_size as usize;
                let r = band as usize * w as usize;
                // Along-edge pixel range whose lattice rows are inner: cells band+1 ..= c-band-2.
                let along = (band as usize + 1) * w as usize..(c as usize - band as usize - 1) * w as usize;
                assert!(!along.is_empty());
                // For each edge side, a function giving (color, strip pixel values) of a tile.
                let strip = |col: u32, row: u32, edge: usize| -> (u32, Vec<f32>) {
                    let tile = layout.tile_at(col, row);
                    let (ox, oy) = (col as usize * ts, row as usize * ts);
                    let mut v = Vec::new();
                    for a in along.clone() {
                        for d in 0..r {
                            let (x, y) = match edge {
                                0 => (d, a),          // west strip
                                1 => (ts - 1 - d, a), // east strip
                                2 => (a, d),          // north strip
                                _ => (a, ts - 1 - d), // south strip
                            };
                            v.push(m[(oy + y) * side + ox + x]);
                        }
                    }
                    let color = [tile.w, tile.e, tile.n, tile.s][edge];
                    (color, v)
                };
                for edge in 0..4 {
                    let mut first: Vec<Option<Vec<f32>>> = vec![None; k as usize];
                    for (col, row, _) in layout.tiles() {
                        let (color, v) = strip(col, row, edge);
                        match &first[color as usize] {
                            None => first[color as usize] = Some(v),
                            Some(f) => assert!(f == &v, "{kind:?} K={k} band={band} edge {edge} color {color}"),
                        }
                    }
                    // Non-trivial: different colors give different strips.
                    assert!(first[0] != first[1], "{kind:?} K={k} band={band} edge {edge}: colors 0 and 1 alike");
                }
            }
        }
    }
}

/// Invariant 4: over a large plane every tile appears with frequency K^-4 (chi-square at
/// p = 0.001), for every mapping.
#[test]
fn tiles_are_uniform_for_every_mapping() {
    for k in 2..=4u32 {
        for spec in mappings(k) {
            let m = TileMapping::new(&spec, k, 77).unwrap();
            // One whole period. (Consecutive entries of a permutation differ, so W = E is
            // slightly rarer than 1/K: (N/K - 1)/(N - 1).)
            let (w, h) = counting_region(&spec);
            let counts = tile_counts(&m, -50, 17, w, h);
            let chi = chi_square_uniform(&counts);
            let df = (k.pow(4) - 1) as f64;
            let limit = chi_square_quantile(df, 3.09);
            let is_bbs = matches!(spec, MappingSpec::Bbs { .. });
            if is_bbs {
                // The paper's BBS constants (x^2 mod 201) are known to be biased: squares modulo
                // 201 are not uniform. Record it rather than hide it (docs/design.md).
                eprintln!("bbs K={k}: chi-square {chi:.1} vs limit {limit:.1} (df {df})");
            } else {
                assert!(chi < limit, "{spec} K={k}: chi-square {chi:.1} >= {limit:.1}");
            }
        }
    }
}

/// Wei's permutation hash draws the two vertical edges of a tile from distinct table entries,
/// so W = E has probability (N/K - 1)/(N - 1), slightly below 1/K: measured here over one
/// period for the paper's N = 32 (docs/design.md). Large tables make the bias negligible.
#[test]
fn permutation_mapping_bias_is_as_predicted() {
    for (n, k) in [(32u32, 2u32), (64, 2), (48, 3)] {
        let m = TileMapping::new(&MappingSpec::Perm { n }, k, 5).unwrap();
        let mut same = 0u32;
        for ty in 0..n as i32 {
            for tx in 0..n as i32 {
                let t = m.tile(tx, ty);
                same += (t.w == t.e) as u32;
            }
        }
        let measured = same as f64 / (n * n) as f64;
        let predicted = (n / k - 1) as f64 / (n - 1) as f64;
        assert!((measured - predicted).abs() < 0.03, "perm:{n} K={k}: P(W=E) {measured:.4}, predicted {predicted:.4}");
        assert!(measured < 1.0 / k as f64, "perm:{n} K={k}: {measured}");
    }
}

/// Invariant 5: each mapping's pattern has no translation symmetry below its documented period,
/// and repeats at it.
#[test]
fn periods_are_measured() {
    for k in [2u32, 3] {
        let perm = TileMapping::new(&MappingSpec::Perm { n: 12 * k }, k, 1).unwrap();
        assert_eq!(measure_period(&perm, 64, 40), (Some(12 * k), Some(12 * k)));
        let bbs = TileMapping::new(&bbs_for(k), k, 1).unwrap();
        let p = bbs.period().unwrap().0 as u32;
        assert_eq!(measure_period(&bbs, 210, 24), (Some(p), Some(p)));
        let st = TileMapping::new(&MappingSpec::Stochastic { width: 9, height: 7 }, k, 1).unwrap();
        assert_eq!(measure_period(&st, 20, 30), (Some(9), Some(7)));
        for spec in [MappingSpec::Pcg, MappingSpec::Md5] {
            let m = TileMapping::new(&spec, k, 1).unwrap();
            assert_eq!(measure_period(&m, 300, 16), (None, None), "{spec}");
            // No diagonal symmetry either, over a sample of shifts.
            for d in 1..64 {
                assert!(!repeats_with(&m, d, d, 16) && !repeats_with(&m, d, -d, 16), "{spec} shift {d}");
            }
        }
    }
}

/// Invariant 7: the same bytes on one thread and on many, for maps and planes, every variant.
#[test]
fn deterministic_across_thread_counts() {
    for kind in perlin_family() {
        for k in [2u32, 4] {
            let t = TilingSpec { colors: k, tile_size: 64, band: Some(1), ..TilingSpec::default() };
            let s = spec(&kind, 16, 9, 3);
            let mapping = TileMapping::new(&MappingSpec::Md5, k, 3).unwrap();
            let run = || {
                let a = map(&s, &t);
                let f = Field::new(&s, &Addressing::WangPlane(t, mapping.clone())).unwrap();
                let b = render_region(&f, -100, 37, 300, 200, RenderPath::Optimized, None);
                (a, b)
            };
            let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(run);
            let many = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap().install(run);
            assert!(one == many, "{kind:?} K={k}");
        }
    }
}

/// The default and the optimized map paths give identical output under every addressing.
#[test]
fn default_and_optimized_paths_agree() {
    let t = TilingSpec { colors: 3, tile_size: 24, band: Some(1), ..TilingSpec::default() };
    // Cell sizes 8, 4, 2: 3, 6 and 12 cells per tile, each fitting the band.
    let mapping = TileMapping::new(&MappingSpec::Pcg, 3, 2).unwrap();
    for kind in perlin_family() {
        for mode in [FractalMode::None, FractalMode::Fbm, FractalMode::Turbulence] {
            let mut s = spec(&kind, 8, 4, 1);
            s.fractal = Fractal { mode, octaves: 3, lacunarity: 2, gain: 0.6 };
            for a in [
                Addressing::Unbounded,
                Addressing::Periodic { period: 48 },
                Addressing::WangMap(t),
                Addressing::WangPlane(t, mapping.clone()),
            ] {
                let f = Field::new(&s, &a).unwrap();
                let d = render_region(&f, -30, -7, 100, 70, RenderPath::Default, None);
                let o = render_region(&f, -30, -7, 100, 70, RenderPath::Optimized, None);
                assert!(d == o, "{kind:?} {mode:?} {a:?}");
            }
        }
    }
}

/// A periodic texture repeats at its period and the Wang map wraps seamlessly onto itself.
#[test]
fn periodic_texture_and_map_wrap() {
    let s = spec(&NoiseKind::by_name("perlin").unwrap(), 8, 2, 2);
    let f = Field::new(&s, &Addressing::Periodic { period: 64 }).unwrap();
    let a = render_region(&f, 0, 0, 64, 64, RenderPath::Optimized, None);
    let b = render_region(&f, 64, -128, 64, 64, RenderPath::Optimized, None);
    assert!(a == b);
    // The map tiled 3x3 onto itself (torus) is seamless: Wei's layout matches across the wrap.
    let t = TilingSpec { colors: 2, tile_size: 32, band: None, ..TilingSpec::default() };
    let m = map(&s, &t);
    let side = t.map_side() as usize;
    let big: Vec<f32> = (0..3 * side)
        .flat_map(|y| (0..3 * side).map(move |x| (x, y)))
        .map(|(x, y)| m[(y % side) * side + x % side])
        .collect();
    assert!(seamless(&seam_stats(&big, 3 * side, 3 * side, 32)));
}
