//! The tile-aware chain sampler (`wn_texture_sample_mips_grad`, shaders/sample_texture.wgsl)
//! on lavapipe, edge tiles K = 2, 3 and corner tiles K = 2: strongly minified (trilinear) and
//! anisotropic views of the Wang plane equal the CPU reference of the same footprint
//! (`ChainSampler::sample_grad`), and show no seam lines at the tile borders of any level
//! (seam/inner jump ratios within 1.25).

mod common;
use common::gpu;
use wangnoise::field::{Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_map, ChainSampler, MipChain};
use wangnoise::tiling::{MappingSpec, TileKind};
use wangnoise_gpu::{lower, Filter, Fragment, GpuAddressing, MappingParams, View};

/// Jumps between neighbouring target pixels whose plane positions lie in different tiles
/// (seams) against those in one tile.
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
    fn ratios(&self) -> (f64, f64) {
        ((self.seam.0 / self.seam.1 as f64) / (self.inner.0 / self.inner.1 as f64), self.seam.2 / self.inner.2)
    }
}

#[test]
fn minified_and_anisotropic_views_equal_the_cpu_and_show_no_seams() {
    let Some(g) = gpu() else { return };
    let (w, h) = (192u32, 160u32);
    // (plane px per target px across, down): lod 3, 3.5 (trilinear), 5, and 4:1 and 6:1
    // anisotropic footprints (4 and 6 taps).
    let views = [(8.0f32, 8.0f32), (11.3, 11.3), (32.0, 32.0), (16.0, 4.0), (3.0, 18.0)];
    let mut worst = 0.0f32;
    // Corner tiles: the chain read through the corner layout (K = 2, one seed: small and quick;
    // the render tests place K = 3 too).
    for (kind, k, seeds) in [(TileKind::Edge, 2u32, 3u32), (TileKind::Edge, 3, 3), (TileKind::Corner, 2, 1)] {
        // Tiles of 128 px keep 4 texels a tile at 32x minification (level 5): with fewer, a tile
        // holds too few distinct inner pairs for the largest jumps to compare.
        let tiling = TilingSpec { colors: k, tile_size: 128, band: None, kind, ..TilingSpec::default() };
        let side = tiling.map_side() as u32;
        let mut pooled: Vec<Jumps> = views.iter().map(|_| Jumps::default()).collect();
        for seed in 0..seeds {
            let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 4, 40 + seed);
            spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: 2, lacunarity: 2, gain: 0.5 };
            let mapping = MappingParams::new(MappingSpec::Pcg, k, 7 + seed);
            let cpu_mapping = mapping.build().unwrap();
            let field = Field::new(&spec, &GpuAddressing::WangMap(tiling).cpu(&cpu_mapping)).unwrap();
            let map = render_map(&field, &tiling, RenderPath::Optimized, None);
            let chain = MipChain::new(map, 1, &tiling, None).unwrap();
            let shader = g.specialised_render(&lower(&spec, &GpuAddressing::WangPlane(tiling), &mapping).unwrap());
            let tex = g.chain_texture(chain.levels(), side, side);
            let sampler = ChainSampler::new(&chain, &cpu_mapping).unwrap();
            for (v, &(sx, sy)) in views.iter().enumerate() {
                let origin = [-1000.0f32 - 37.0 * seed as f32, 517.0];
                let view = View { origin, scale: sx, width: w, height: h, filter: Filter::Nearest, samples: 1 };
                let got = g.render_plane_specialised(&shader, Fragment::WangMips, &tex, side, &view, sy);
                let pos = |i: u32, j: u32| (origin[0] + (i as f32 + 0.5) * sx, origin[1] + (j as f32 + 0.5) * sy);
                for j in 0..h {
                    for i in 0..w {
                        let (x, y) = pos(i, j);
                        let want = sampler.sample_grad(x, y, (sx, 0.0), (0.0, sy), 0);
                        worst = worst.max((got[(j * w + i) as usize] - want).abs());
                    }
                }
                let tile_of = |c: f32| (c / 128.0).floor() as i64;
                for j in 0..h {
                    for i in 0..w {
                        let (x, y) = pos(i, j);
                        let here = got[(j * w + i) as usize] as f64;
                        if i + 1 < w {
                            let (x1, _) = pos(i + 1, j);
                            pooled[v]
                                .add(tile_of(x) != tile_of(x1), (got[(j * w + i + 1) as usize] as f64 - here).abs());
                        }
                        if j + 1 < h {
                            let (_, y1) = pos(i, j + 1);
                            pooled[v]
                                .add(tile_of(y) != tile_of(y1), (got[((j + 1) * w + i) as usize] as f64 - here).abs());
                        }
                    }
                }
            }
        }
        eprintln!("{kind} K={k}: largest GPU - CPU difference so far {worst:e}");
        for (v, &(sx, sy)) in views.iter().enumerate() {
            let (mean, max) = pooled[v].ratios();
            eprintln!("{kind} K={k} view {sx}x{sy} px per pixel: seam/inner jump ratios mean {mean:.3}, max {max:.3}");
            assert!(mean <= 1.25 && max <= 1.25, "{kind} K={k} view {sx}x{sy}: seam ratios {mean:.3}, {max:.3}");
        }
    }
    eprintln!("largest GPU - CPU difference {worst:e}");
    assert!(worst <= 1e-4, "the GPU chain sampler differs from the CPU reference by {worst}");
}

/// Tile variants (issue 16): the chain of a map of `V` copies side by side (every level `V`
/// times as wide as high; the sampler's side is the level's height, the mapping's variant picks
/// the copy) read by the GPU's chain sampler equals the CPU reference, at trilinear and
/// anisotropic footprints, edge tiles V = 2 and corner tiles V = 3 (small: tiles of 32 px).
#[test]
fn variant_chains_equal_the_cpu() {
    let Some(g) = gpu() else { return };
    let (w, h) = (96u32, 80u32);
    let views = [(4.0f32, 4.0f32), (5.6, 5.6), (8.0, 2.0), (2.0, 9.0), (16.0, 16.0)];
    let mut worst = 0.0f32;
    for (kind, k, v, m) in [(TileKind::Edge, 2u32, 2u32, MappingSpec::Pcg), (TileKind::Corner, 2, 3, MappingSpec::Md5)]
    {
        let tiling = TilingSpec { colors: k, tile_size: 32, band: None, kind, variants: v };
        let (width, side) = (tiling.map_width() as u32, tiling.map_side() as u32);
        let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 4, 3);
        spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: 2, lacunarity: 2, gain: 0.5 };
        let mapping = MappingParams::new(m.clone(), k, 11);
        let cpu_mapping = mapping.build().unwrap();
        let field = Field::new(&spec, &GpuAddressing::WangMap(tiling).cpu(&cpu_mapping)).unwrap();
        let chain = MipChain::new(render_map(&field, &tiling, RenderPath::Optimized, None), 1, &tiling, None).unwrap();
        assert_eq!((chain.width(0), chain.side(0)), (width as usize, side as usize));
        let shader = g.specialised_render(&lower(&spec, &GpuAddressing::WangPlane(tiling), &mapping).unwrap());
        let tex = g.chain_texture(chain.levels(), width, side);
        let sampler = ChainSampler::new(&chain, &cpu_mapping).unwrap();
        for &(sx, sy) in &views {
            let origin = [-300.0f32, 141.0];
            let view = View { origin, scale: sx, width: w, height: h, filter: Filter::Nearest, samples: 1 };
            let got = g.render_plane_specialised(&shader, Fragment::WangMips, &tex, side, &view, sy);
            let mut here = 0.0f32;
            for j in 0..h {
                for i in 0..w {
                    let (x, y) = (origin[0] + (i as f32 + 0.5) * sx, origin[1] + (j as f32 + 0.5) * sy);
                    let want = sampler.sample_grad(x, y, (sx, 0.0), (0.0, sy), 0);
                    here = here.max((got[(j * w + i) as usize] - want).abs());
                }
            }
            eprintln!("{kind} K={k} V={v} view {sx}x{sy}: largest GPU - CPU difference {here:e}");
            worst = worst.max(here);
        }
    }
    assert!(worst <= 1e-4, "the GPU chain sampler of a variant map differs from the CPU reference by {worst}");
}
