//! Mip chains (docs/design.md, "Mip chains"): every level of every noise's chain is the box
//! reduction of the assembled plane, tile by tile, and seamless under every tile mapping; the
//! tile-aware sampler filters across tile borders without seams at every level, where a GPU
//! filter reading the map's neighbour does not.

mod common;

use common::*;
use std::f64::consts::PI;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::noise::{WorleyMetric, WorleyOutput};
use wangnoise::raster::mips::{reduce_box, reduce_box_rect};
use wangnoise::raster::{mip_level_count, render_region, ChainSampler, MipChain};
use wangnoise::tiling::{MappingSpec, TileKind, TileMapping};

/// Every noise of the issue: the Perlin family, better gradient, Gabor, Worley, and fBm.
fn kinds() -> Vec<(NoiseKind, u32)> {
    let perlin = NoiseKind::by_name("perlin").unwrap();
    vec![
        (perlin.clone(), 1),
        (NoiseKind::by_name("perlin-xor").unwrap(), 1),
        (NoiseKind::by_name("olano").unwrap(), 1),
        (NoiseKind::BetterGradient, 1),
        (NoiseKind::Gabor { magnitude: 1.0, a: None, f0: 0.0625, omega0: PI / 4.0, impulses: 24.0 }, 1),
        (
            NoiseKind::Worley { points: 2.0, poisson: true, metric: WorleyMetric::Euclidean, output: WorleyOutput::F1 },
            1,
        ),
        (perlin, 3),
    ]
}

fn spec(kind: &NoiseKind, cell: u32, seed: u32, octaves: u32) -> NoiseSpec {
    let mut s = NoiseSpec::new(kind.clone(), cell, seed);
    if octaves > 1 {
        s.fractal = Fractal { mode: FractalMode::Fbm, octaves, lacunarity: 2, gain: 0.5 };
    }
    s
}

/// A power-of-two tile size that holds the kind's band on both sides with room inside.
fn tile_for(kind: &NoiseKind, cell: u32) -> u32 {
    (cell * (2 * kind.reach().min_band() + 2)).next_power_of_two().max(32)
}

fn chain_of(s: &NoiseSpec, t: &TilingSpec) -> MipChain {
    MipChain::new(map(s, t), 1, t, None).unwrap()
}

/// Level `l` of the chain laid through the mapping equals the level-`l` box reduction of the
/// plane evaluated directly with Wang-plane addressing, bit for bit, for every level down to
/// one texel per tile.
#[test]
fn every_level_is_the_reduction_of_the_plane() {
    let mut case = 0u32;
    for (kind, octaves) in kinds() {
        for k in [2u32, 3] {
            for mapping in mappings(k) {
                case += 1;
                let cell = 4;
                let t = TilingSpec::edge(k, tile_for(&kind, cell));
                let s = spec(&kind, cell, case * 131, octaves);
                let chain = chain_of(&s, &t);
                assert_eq!(chain.level_count(), mip_level_count(t.tile_size));
                let m = TileMapping::new(&mapping, k, case).unwrap();
                let sampler = ChainSampler::new(&chain, &m).unwrap();
                let f = Field::new(&s, &Addressing::WangPlane(t, m.clone())).unwrap();
                // 4 x 4 tiles with corners at negative tiles.
                let ts = t.tile_size as i64;
                let n = 4 * ts as usize;
                let mut plane = render_region(&f, -2 * ts, -ts, n, n, RenderPath::Optimized, None);
                for l in 0..chain.level_count() {
                    let side = n >> l;
                    if l > 0 {
                        plane = reduce_box(&plane, side * 2, 1);
                    }
                    let s_l = chain.tile(l) as i64;
                    let from_chain = sampler.region(l, -2 * s_l, -s_l, side, side);
                    assert!(
                        from_chain == plane,
                        "{} octaves={octaves} K={k} {mapping}: level {l} differs",
                        kind.name()
                    );
                }
            }
        }
    }
}

/// Tile variants (issue 16): the chain of a map of `V` copies of the tile set (`V K^2 S` wide,
/// `K^2 S` high), laid through the mapping, is at every level the box reduction of the plane
/// evaluated directly, bit for bit, for edge and corner tiles; the region reads every copy.
/// Bad buffer lengths and variant counts are refused by name.
#[test]
fn variant_chains_are_the_reduction_of_the_plane() {
    let perlin = NoiseKind::by_name("perlin").unwrap();
    let cases = [
        (TileKind::Edge, 2u32, 2u32, MappingSpec::Pcg),
        (TileKind::Corner, 2, 3, MappingSpec::Md5),
        (TileKind::Edge, 3, 2, MappingSpec::Perm { n: 63 }),
    ];
    for (case, (tk, k, v, mapping)) in cases.into_iter().enumerate() {
        let cell = 4;
        let t = TilingSpec { colors: k, tile_size: tile_for(&perlin, cell), band: None, kind: tk, variants: v };
        let s = spec(&perlin, cell, 71 + case as u32, 2);
        let chain = chain_of(&s, &t);
        assert_eq!(chain.level_count(), mip_level_count(t.tile_size));
        let last = chain.level_count() - 1;
        assert_eq!((chain.width(last), chain.side(last)), ((v * k * k) as usize, (k * k) as usize), "{tk} V={v}");
        let m = TileMapping::new(&mapping, k, 9 + case as u32).unwrap();
        let sampler = ChainSampler::new(&chain, &m).unwrap();
        let f = Field::new(&s, &Addressing::WangPlane(t, m.clone())).unwrap();
        // 6 x 4 tiles with corners at negative tiles.
        let ts = t.tile_size as i64;
        let (nx, ny) = (6 * ts as usize, 4 * ts as usize);
        let copies: std::collections::BTreeSet<u32> =
            (-2..4).flat_map(|tx| (-1..3).map(move |ty| (tx, ty))).map(|(tx, ty)| m.variant(tx, ty, v)).collect();
        assert!(copies.len() > 1, "{tk} V={v} {mapping}: the region reads one copy only: {copies:?}");
        let mut plane = render_region(&f, -2 * ts, -ts, nx, ny, RenderPath::Optimized, None);
        for l in 0..chain.level_count() {
            let (w, h) = (nx >> l, ny >> l);
            if l > 0 {
                plane = reduce_box_rect(&plane, w * 2, h * 2, 1);
            }
            let s_l = chain.tile(l) as i64;
            let from_chain = sampler.region(l, -2 * s_l, -s_l, w, h);
            assert!(from_chain == plane, "{tk} K={k} V={v} {mapping}: level {l} differs");
        }
    }
    let t = TilingSpec { colors: 2, tile_size: 16, band: None, kind: TileKind::Edge, variants: 2 };
    let square = t.map_side() as usize * t.map_side() as usize;
    let e = MipChain::new(vec![0.0; square], 1, &t, None).unwrap_err().to_string();
    assert!(e.contains("map buffer length") && e.contains(&square.to_string()) && e.contains("128x64x1"), "{e}");
    let e = MipChain::from_levels(vec![vec![0.0; 2 * square], vec![0.0; square / 4]], 1, &t).unwrap_err().to_string();
    assert!(e.contains("mip level length") && e.contains("64x32x1 for level 1"), "{e}");
    let bad = TilingSpec { variants: 0, ..t };
    let e = MipChain::new(vec![], 1, &bad, None).unwrap_err().to_string();
    assert!(e.contains("tile variant count 0"), "{e}");
}

/// Invariant 2 at every level with at least two texels per tile: jumps across tile seams are
/// like jumps inside tiles, for every noise, K = 2 and 3 and every mapping; a map made without
/// Wang addressing fails at the levels where it is visible (level 0 and 1).
#[test]
fn every_level_is_seamless_and_a_broken_map_is_caught() {
    for (kind, octaves) in kinds() {
        for k in [2u32, 3] {
            let cell = 4;
            let t = TilingSpec::edge(k, tile_for(&kind, cell));
            let s = spec(&kind, cell, 17, octaves);
            let chain = chain_of(&s, &t);
            let tiles = 24usize;
            for mapping in mappings(k) {
                let m = TileMapping::new(&mapping, k, 5).unwrap();
                let sampler = ChainSampler::new(&chain, &m).unwrap();
                for l in 0..chain.level_count() {
                    let tl = chain.tile(l);
                    if tl < 2 {
                        continue;
                    }
                    // At least 384 texels a side: coarse levels need many tiles for a stable max.
                    let n = (tiles * tl).max(384 / tl * tl);
                    let img = sampler.region(l, -3 * tl as i64, 0, n, n);
                    let p = phase(cell, l);
                    let (mean, max) = seam_ratios(&img, n, n, (tl, tl), (p, p));
                    // With fewer than 4 texels a tile, a tile holds a handful of distinct inner
                    // pairs while seams combine tiles freely: their largest jumps come from
                    // populations of different sizes, and only the means compare.
                    assert!(
                        mean <= 1.25 && (tl < 4 || max <= 1.5),
                        "{} octaves={octaves} K={k} {mapping} level {l}: mean ratio {mean:.3}, max ratio {max:.3}",
                        kind.name()
                    );
                }
            }
            // Mutation: the same noise rendered as an ordinary texture of the map's size, with
            // cells of 16 px so that levels 0 to 2 keep 4 texels or more a cell (coarser texels
            // average over whole cells, where no seam can show).
            let cell = 16;
            let t = TilingSpec::edge(k, tile_for(&kind, cell));
            let f = Field::new(&spec(&kind, cell, 17, octaves), &Addressing::Unbounded).unwrap();
            let side = t.map_side() as usize;
            let broken =
                MipChain::new(render_region(&f, 0, 0, side, side, RenderPath::Optimized, None), 1, &t, None).unwrap();
            let m = TileMapping::new(&MappingSpec::Pcg, k, 5).unwrap();
            let sampler = ChainSampler::new(&broken, &m).unwrap();
            for l in 0..3 {
                let tl = broken.tile(l);
                let n = tiles * tl;
                let p = phase(cell, l);
                let (mean, max) = seam_ratios(&sampler.region(l, 0, 0, n, n), n, n, (tl, tl), (p, p));
                assert!(
                    mean > 1.25,
                    "{} K={k}: a broken map passed at level {l}: ratios {mean:.3} {max:.3}",
                    kind.name()
                );
            }
        }
    }
}

/// Seam/inner ratios of mean and largest neighbour jumps in an image with seams every `tx`
/// columns and `ty` rows, comparing seam pairs with the inner pairs at the same lattice phase:
/// only inner pairs that also straddle a lattice line (every `px` columns, `py` rows) count.
/// Tile borders are lattice lines, and gradient noise jumps more across a lattice line than
/// inside a cell, so with cells of few texels an all-pairs ratio would be above 1 without any
/// seam (Perlin, cell 2 texels: 1.32); at the same phase it is 1 wherever seams are invisible.
fn seam_ratios(img: &[f32], w: usize, h: usize, tiles: (usize, usize), lattice: (usize, usize)) -> (f64, f64) {
    jumps(img, w, h, tiles, lattice).ratios()
}

/// Sums of neighbour jumps across seams and inside tiles (see [`seam_ratios`]), poolable over
/// several planes.
#[derive(Default)]
struct Jumps {
    seam: (f64, u64, f64),
    inner: (f64, u64, f64),
}

impl Jumps {
    fn add(&mut self, seam: bool, d: f64) {
        let t = if seam { &mut self.seam } else { &mut self.inner };
        t.0 += d;
        t.1 += 1;
        t.2 = t.2.max(d);
    }
    fn merge(&mut self, o: &Jumps) {
        for (a, b) in [(&mut self.seam, &o.seam), (&mut self.inner, &o.inner)] {
            a.0 += b.0;
            a.1 += b.1;
            a.2 = a.2.max(b.2);
        }
    }
    /// (seam mean / inner mean, seam max / inner max).
    fn ratios(&self) -> (f64, f64) {
        ((self.seam.0 / self.seam.1 as f64) / (self.inner.0 / self.inner.1 as f64), self.seam.2 / self.inner.2)
    }
}

fn jumps(img: &[f32], w: usize, h: usize, (tx, ty): (usize, usize), (px, py): (usize, usize)) -> Jumps {
    let mut j = Jumps::default();
    for y in 0..h {
        for x in 0..w {
            let v = img[y * w + x] as f64;
            if x + 1 < w && (x + 1) % px == 0 {
                j.add((x + 1) % tx == 0, (img[y * w + x + 1] as f64 - v).abs());
            }
            if y + 1 < h && (y + 1) % py == 0 {
                j.add((y + 1) % ty == 0, (img[(y + 1) * w + x] as f64 - v).abs());
            }
        }
    }
    j
}

/// Lattice period of level `l` in texels for a first-octave cell of `cell` pixels.
fn phase(cell: u32, l: u32) -> usize {
    ((cell >> l) as usize).max(1)
}

/// A view of level `l` at its own resolution shifted by a quarter texel, so that every sample
/// blends four texels and those at a tile's first texel reach across the border: through the
/// tile-aware sampler, and through a GPU filter reading the map (the map's neighbour).
fn quarter_view(sampler: &ChainSampler, l: u32, tl: usize, tiles: usize, in_map: bool) -> Vec<f32> {
    let n = tiles * tl;
    let mut out = vec![0.0f32; n * n];
    for y in 0..n {
        for x in 0..n {
            let (u, v) = (x as f32 + 0.25, y as f32 + 0.25);
            out[y * n + x] = if in_map { sampler.bilinear_in_map(l, u, v, 0) } else { sampler.bilinear(l, u, v, 0) };
        }
    }
    out
}

/// The measurement of docs/design.md, "Mip chains": per level, the seam/inner jump ratios of
/// a filtered view through the tile-aware sampler and through the GPU's own filter on the map
/// (default band, and a band four cells wider), and the largest difference between the two.
/// The tile-aware sampler is seamless at every level; the map's filter is not at coarse levels.
#[test]
fn tile_aware_filtering_is_seamless_where_the_map_filter_is_not() {
    let tiles = 24usize;
    for (kind, octaves) in [(NoiseKind::by_name("perlin").unwrap(), 1), (NoiseKind::BetterGradient, 1)] {
        for extra in [0u32, 1] {
            let cell = 16;
            let band = kind.reach().min_band() + extra;
            let t = TilingSpec { colors: 2, tile_size: 128, band: Some(band), ..TilingSpec::default() };
            let s = spec(&kind, cell, 3, octaves);
            let chain = chain_of(&s, &t);
            let m = TileMapping::new(&MappingSpec::Pcg, 2, 9).unwrap();
            let sampler = ChainSampler::new(&chain, &m).unwrap();
            for l in 0..chain.level_count() {
                let tl = chain.tile(l);
                if tl < 2 {
                    continue;
                }
                let n = tiles * tl;
                let exact = quarter_view(&sampler, l, tl, tiles, false);
                let hw = quarter_view(&sampler, l, tl, tiles, true);
                let p = phase(cell, l);
                let (em, ex) = seam_ratios(&exact, n, n, (tl, tl), (p, p));
                let (hm, hx) = seam_ratios(&hw, n, n, (tl, tl), (p, p));
                let err = exact.iter().zip(&hw).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
                eprintln!(
                    "{} oct={octaves} band={band} level {l} ({tl} texels/tile): tile-aware mean {em:.3} max {ex:.3}; map filter mean {hm:.3} max {hx:.3}, max |diff| {err:.4}",
                    kind.name()
                );
                assert!(em <= 1.25 && ex <= 1.25, "{} level {l}: tile-aware ratios {em:.3} {ex:.3}", kind.name());
                // The map's filter is exact while a texel fits in the band identity strip
                // (invariant 3: `band - reach` cells) and wrong beyond it.
                let strip = (band - kind.reach().min_band()) * cell;
                if 1 << l <= strip {
                    assert_eq!(err, 0.0, "{} band {band} level {l}: inside the strip", kind.name());
                } else if 1 << l > strip.max(cell / 2) {
                    assert!(err > 0.01, "{} band {band} level {l}: the map's filter erred by only {err}", kind.name());
                }
            }
        }
    }
}

/// The other way to make levels, measured for docs/design.md: each level evaluated directly
/// from band-limited noise (fBm with the octaves finer than two texels dropped), sampled at the
/// level's texel centres. It defines the levels differently (it differs from the box levels)
/// but leaves the border problem: the GPU's filter on the map still reads the map's neighbour.
#[test]
fn band_limited_levels_keep_the_border_error() {
    let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
    let (cell, octaves) = (32u32, 5u32);
    let side = t.map_side() as usize;
    let box_chain = chain_of(&spec(&NoiseKind::by_name("perlin").unwrap(), cell, 3, octaves), &t);
    let mut levels = Vec::new();
    for l in 0..mip_level_count(t.tile_size) {
        // Octave o has cells of cell >> o pixels: keep those of at least two texels.
        let kept = (0..octaves).filter(|o| (cell >> o) >= 2 << l).count() as u32;
        if kept == 0 {
            break;
        }
        let f =
            Field::new(&spec(&NoiseKind::by_name("perlin").unwrap(), cell, 3, kept), &Addressing::WangMap(t)).unwrap();
        let (s, scale) = (side >> l, (1u32 << l) as f64);
        let data: Vec<f32> =
            (0..s * s).map(|k| f.sample(((k % s) as f64 + 0.5) * scale, ((k / s) as f64 + 0.5) * scale)).collect();
        levels.push(data);
    }
    let chain = MipChain::from_levels(levels, 1, &t).unwrap();
    let m = TileMapping::new(&MappingSpec::Pcg, 2, 9).unwrap();
    let sampler = ChainSampler::new(&chain, &m).unwrap();
    let mut worst = 0.0f32;
    for l in 0..chain.level_count() {
        let tl = chain.tile(l);
        let exact = quarter_view(&sampler, l, tl, 16, false);
        let hw = quarter_view(&sampler, l, tl, 16, true);
        let err = exact.iter().zip(&hw).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        let from_box = chain.level(l).iter().zip(box_chain.level(l)).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        eprintln!("band-limited level {l}: map filter max |diff| {err:.4}; largest difference from the box level {from_box:.4}");
        if l >= 1 {
            worst = worst.max(err);
        }
    }
    assert!(worst > 0.01, "band-limited levels read through the map's filter erred by only {worst}");
}

/// The shaders' explicit-gradient sampler on strongly minified and anisotropic views: no seam
/// lines at the tile borders of any level (ratios within 1.25).
#[test]
fn minified_and_anisotropic_views_are_seamless() {
    let cell = 4u32;
    for (kind, octaves) in [(NoiseKind::by_name("perlin").unwrap(), 3), (NoiseKind::by_name("olano").unwrap(), 1)] {
        for k in [2u32, 3] {
            let t = TilingSpec { colors: k, tile_size: 64, band: None, ..TilingSpec::default() };
            // Coarse levels hold few distinct texels (K = 2: 16 tiles of 2 x 2 at level 5), so
            // the jumps are pooled over several seeds of noise and mapping.
            let chains: Vec<(MipChain, TileMapping)> = (0..4u32)
                .map(|seed| {
                    let c = chain_of(&spec(&kind, cell, 21 + seed, octaves), &t);
                    (c, TileMapping::new(&MappingSpec::Pcg, k, 2 + seed).unwrap())
                })
                .collect();
            for l in 0..chains[0].0.level_count() {
                // Isotropic 2^l and 4:1 anisotropic (2^(l+2) across, 2^l down): lod = l.
                for aniso in [1u32, 4] {
                    let (sx, sy) = (((1u32 << l) * aniso) as f32, (1u32 << l) as f32);
                    let (tx, ty) = (64.0 / sx, 64.0 / sy);
                    if tx < 2.0 || ty < 2.0 {
                        continue;
                    }
                    let (tx, ty) = (tx as usize, ty as usize);
                    let (w, h) = (16 * tx, 16 * ty);
                    let p = |sc: f32| ((cell as f32 / sc) as usize).max(1);
                    let mut pooled = Jumps::default();
                    for (chain, m) in &chains {
                        let sampler = ChainSampler::new(chain, m).unwrap();
                        let mut img = vec![0.0f32; w * h];
                        for j in 0..h {
                            for i in 0..w {
                                let (x, y) = ((i as f32 + 0.3) * sx, (j as f32 + 0.3) * sy);
                                img[j * w + i] = sampler.sample_grad(x, y, (sx, 0.0), (0.0, sy), 0);
                            }
                        }
                        pooled.merge(&jumps(&img, w, h, (tx, ty), (p(sx), p(sy))));
                    }
                    let (mean, max) = pooled.ratios();
                    assert!(
                        mean <= 1.25 && max <= 1.25,
                        "{} K={k} level {l} aniso {aniso}: ratios {mean:.3} {max:.3}",
                        kind.name()
                    );
                }
            }
        }
    }
}

/// Invariant 7 for chains: the same bytes on one thread and on many.
#[test]
fn chains_are_deterministic_across_thread_counts() {
    let t = TilingSpec { colors: 3, tile_size: 32, band: None, ..TilingSpec::default() };
    let s = spec(&NoiseKind::by_name("perlin").unwrap(), 4, 5, 3);
    let m = map(&s, &t);
    let run = || MipChain::new(m.clone(), 1, &t, None).unwrap().into_levels();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(run);
    let many = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap().install(run);
    assert!(one == many);
}
