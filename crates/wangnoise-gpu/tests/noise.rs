//! Invariant 8 (docs/design.md), values: every noise, under every addressing, and fBm, evaluated on
//! the GPU equals the CPU within 1e-5 (f32) at random points; the GPU map equals the CPU map;
//! a region of the plane evaluated directly on the GPU equals the CPU's. Each on the specialised
//! module `wangnoise shader` exports (constants, tables from a texture).

mod common;
use common::{gpu, Rng};
use wangnoise::field::{Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::noise::{Gradients2, PerlinTable, WorleyMetric, WorleyOutput};
use wangnoise::raster::{render_map, render_region};
use wangnoise::tiling::MappingSpec;
use wangnoise_gpu::{lower, GpuAddressing, MappingParams};

const TOL: f32 = 1e-5;

fn kinds() -> Vec<(&'static str, NoiseKind)> {
    let worley = |points, poisson, metric, output| NoiseKind::Worley { points, poisson, metric, output };
    vec![
        ("perlin", NoiseKind::Perlin { table: PerlinTable::Seeded, gradients: Gradients2::Isotropic }),
        ("perlin-cube", NoiseKind::Perlin { table: PerlinTable::Seeded, gradients: Gradients2::Cube }),
        ("perlin-xor", NoiseKind::by_name("perlin-xor").unwrap()),
        ("olano", NoiseKind::by_name("olano").unwrap()),
        ("perlin-hash", NoiseKind::PerlinHash),
        ("better-gradient", NoiseKind::BetterGradient),
        ("gabor", NoiseKind::by_name("gabor").unwrap()),
        ("gabor-isotropic", NoiseKind::by_name("gabor-isotropic").unwrap()),
        ("worley", NoiseKind::by_name("worley").unwrap()),
        ("worley manhattan f2", worley(3.0, true, WorleyMetric::Manhattan, WorleyOutput::F2)),
        ("worley chebyshev f2-f1 fixed", worley(2.0, false, WorleyMetric::Chebyshev, WorleyOutput::F2MinusF1)),
        ("worley f4", worley(2.5, true, WorleyMetric::Euclidean, WorleyOutput::F4)),
        // Sparse points: the rings beyond the 3x3 cells (reach 5 and 4).
        ("worley sparse f2", worley(0.3, true, WorleyMetric::Euclidean, WorleyOutput::F2)),
        ("worley sparse chebyshev f1", worley(0.3, true, WorleyMetric::Chebyshev, WorleyOutput::F1)),
    ]
}

/// Tiles of at least 4 cells of `cell` pixels, and as many as the noise's reach needs (its
/// band along both edges and a cell between).
fn tiling_for(kind: &NoiseKind, cell: u32) -> TilingSpec {
    TilingSpec::edge(2, cell * (2 * kind.reach().min_band() + 1).max(4))
}

fn addressings(kind: &NoiseKind) -> Vec<(&'static str, GpuAddressing)> {
    let t = tiling_for(kind, 16);
    vec![
        ("unbounded", GpuAddressing::Unbounded),
        ("periodic 256", GpuAddressing::Periodic { period: 256 }),
        ("wang map", GpuAddressing::WangMap(t)),
        ("wang plane", GpuAddressing::WangPlane(t)),
    ]
}

/// Largest |GPU - CPU| of the field at `n` random points within `r` pixels of the origin, on
/// the specialised module.
fn max_error(spec: &NoiseSpec, a: &GpuAddressing, m: &MappingParams, n: usize, r: f32, seed: u64) -> (f32, usize) {
    let g = gpu().unwrap();
    let program = lower(spec, a, m).unwrap();
    let field = Field::new(spec, &a.cpu(&m.build().unwrap())).unwrap();
    let mut rng = Rng::new(seed);
    let pts: Vec<[f32; 2]> = (0..n).map(|_| [(rng.unit() * 2.0 - 1.0) * r, (rng.unit() * 2.0 - 1.0) * r]).collect();
    let specialised = g.points_specialised(&g.specialised(&program), &pts);
    let mut worst = (0.0f32, 0);
    for (i, p) in pts.iter().enumerate() {
        let e = (specialised[i] - field.sample(p[0] as f64, p[1] as f64)).abs();
        if !(e <= worst.0) {
            worst = (e, i);
        }
    }
    (worst.0, worst.1)
}

#[test]
fn every_noise_under_every_addressing_at_random_points() {
    if gpu().is_none() {
        return;
    }
    let mut rng = Rng::new(77);
    let mut report = Vec::new();
    for (name, kind) in kinds() {
        for (aname, a) in addressings(&kind) {
            let seed = rng.u32();
            let spec = NoiseSpec::new(kind.clone(), 16, seed);
            let mapping = MappingParams::new(MappingSpec::Pcg, 2, rng.u32());
            let (e, at) = max_error(&spec, &a, &mapping, 4000, 3000.0, rng.next_u64());
            report.push(format!("{name:30} {aname:12} max |GPU - CPU| = {e:.2e} (point {at})"));
            assert!(e <= TOL, "{name}, {aname}, seed {seed}: max |GPU - CPU| = {e} > {TOL}");
        }
    }
    eprintln!("{}", report.join("\n"));
}

#[test]
fn cell_ids_agree_except_at_ties() {
    if gpu().is_none() {
        return;
    }
    // A discontinuous output: a tie between two nearest points may resolve either way under
    // f32 rounding, so a handful of points may differ; the rest agree exactly.
    let kind =
        NoiseKind::Worley { points: 2.0, poisson: true, metric: WorleyMetric::Euclidean, output: WorleyOutput::CellId };
    let a = GpuAddressing::WangPlane(tiling_for(&kind, 16));
    let spec = NoiseSpec::new(kind, 16, 5);
    let m = MappingParams::new(MappingSpec::Md5, 2, 3);
    let g = gpu().unwrap();
    let program = lower(&spec, &a, &m).unwrap();
    let field = Field::new(&spec, &a.cpu(&m.build().unwrap())).unwrap();
    let mut rng = Rng::new(8);
    let pts: Vec<[f32; 2]> = (0..20000).map(|_| [(rng.unit() - 0.5) * 4000.0, (rng.unit() - 0.5) * 4000.0]).collect();
    let got = g.points_specialised(&g.specialised(&program), &pts);
    let bad = pts.iter().zip(&got).filter(|(p, v)| field.sample(p[0] as f64, p[1] as f64) != **v).count();
    assert!(bad <= 4, "{bad} of 20000 cell ids differ");
}

#[test]
fn every_mapping_and_color_count_on_the_plane() {
    if gpu().is_none() {
        return;
    }
    let mappings = [
        MappingSpec::Pcg,
        MappingSpec::Md5,
        MappingSpec::Perm { n: 48 },
        MappingSpec::Bbs { offset: 3, modulus: 209 },
        MappingSpec::Stochastic { width: 9, height: 7 },
    ];
    let mut rng = Rng::new(5);
    for (i, ms) in mappings.into_iter().enumerate() {
        for (k, kind) in [
            (3, NoiseKind::by_name("perlin-xor").unwrap()),
            (4, NoiseKind::BetterGradient),
            (2, NoiseKind::by_name("worley").unwrap()),
        ] {
            let band = kind.reach().min_band().max(1) + i as u32 % 2;
            let t = TilingSpec { colors: k, tile_size: 64, band: Some(band), ..TilingSpec::default() };
            let spec = NoiseSpec::new(kind.clone(), 8, rng.u32());
            let m = MappingParams::new(ms.clone(), k, rng.u32());
            let (e, _) = max_error(&spec, &GpuAddressing::WangPlane(t), &m, 3000, 2000.0, rng.next_u64());
            assert!(e <= TOL, "{ms} K={k} {kind:?}: {e}");
        }
    }
}

#[test]
fn fbm_and_turbulence() {
    if gpu().is_none() {
        return;
    }
    let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
    for (mode, kind, cell) in [
        (FractalMode::Fbm, NoiseKind::by_name("perlin").unwrap(), 32),
        (FractalMode::Turbulence, NoiseKind::by_name("perlin-xor").unwrap(), 32),
        (FractalMode::Fbm, NoiseKind::by_name("gabor").unwrap(), 32),
        (FractalMode::Fbm, NoiseKind::BetterGradient, 16),
    ] {
        let mut spec = NoiseSpec::new(kind.clone(), cell, 9);
        spec.fractal = Fractal { mode, octaves: 3, lacunarity: 2, gain: 0.6 };
        for a in [GpuAddressing::Unbounded, GpuAddressing::WangPlane(t)] {
            let m = MappingParams::new(MappingSpec::Pcg, 2, 1);
            let (e, _) = max_error(&spec, &a, &m, 3000, 2000.0, 3);
            assert!(e <= TOL, "{mode:?} {kind:?} {a:?}: {e}");
        }
    }
}

/// Cell sizes that are not powers of two: the GPU splits coordinates in f32, the CPU in f64.
#[test]
fn non_power_of_two_cells_within_tolerance() {
    if gpu().is_none() {
        return;
    }
    let t = TilingSpec { colors: 2, tile_size: 96, band: None, ..TilingSpec::default() };
    for kind in [NoiseKind::by_name("perlin-xor").unwrap(), NoiseKind::BetterGradient] {
        let spec = NoiseSpec::new(kind.clone(), 12, 4);
        let m = MappingParams::new(MappingSpec::Pcg, 2, 1);
        let (e, _) = max_error(&spec, &GpuAddressing::WangPlane(t), &m, 3000, 1000.0, 4);
        assert!(e <= TOL, "{kind:?}: {e}");
    }
}

/// The GPU map (compute shader) equals the CPU map; a plane region evaluated directly on the
/// GPU equals the CPU's.
#[test]
fn gpu_map_and_plane_region_equal_the_cpu() {
    let Some(g) = gpu() else { return };
    for (name, kind) in kinds() {
        let t = tiling_for(&kind, 8);
        let spec = NoiseSpec::new(kind, 8, 42);
        let m = MappingParams::new(MappingSpec::Pcg, 2, 42);
        let a = GpuAddressing::WangMap(t);
        let cpu = render_map(&Field::new(&spec, &a.cpu(&m.build().unwrap())).unwrap(), &t, RenderPath::Optimized, None);
        let side = t.map_side() as u32;
        let gpu_map = g.region_specialised(&g.specialised(&lower(&spec, &a, &m).unwrap()), 0, 0, side, side);
        let e = cpu.iter().zip(&gpu_map).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert_eq!(cpu.len(), gpu_map.len());
        assert!(e <= TOL, "{name}: map differs by {e}");

        let a = GpuAddressing::WangPlane(t);
        let field = Field::new(&spec, &a.cpu(&m.build().unwrap())).unwrap();
        let (x0, y0, w, h) = (-150, 77, 96, 64);
        let cpu = render_region(&field, x0, y0, w, h, RenderPath::Optimized, None);
        let program = lower(&spec, &a, &m).unwrap();
        let gpu_plane = g.region_specialised(&g.specialised(&program), x0 as i32, y0 as i32, w as u32, h as u32);
        let e = cpu.iter().zip(&gpu_plane).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(e <= TOL, "{name}: plane region differs by {e}");
    }
}

/// The CPU's Wang-plane region of 96x64 pixels from (-150, 77) and the specialised module's
/// largest difference from it.
fn plane_region(g: &wangnoise_gpu::Gpu, spec: &NoiseSpec, t: TilingSpec, m: &MappingParams) -> (Vec<f32>, f32) {
    let a = GpuAddressing::WangPlane(t);
    let field = Field::new(spec, &a.cpu(&m.build().unwrap())).unwrap();
    let cpu = render_region(&field, -150, 77, 96, 64, RenderPath::Optimized, None);
    let program = lower(spec, &a, m).unwrap();
    let gpu_plane = g.region_specialised(&g.specialised(&program), -150, 77, 96, 64);
    let e = cpu.iter().zip(&gpu_plane).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
    (cpu, e)
}

/// Corner tiles (issue 16): the GPU's keys of corner zones (by vertex color) and edges (by
/// corner pair) equal the CPU's, for the four kinds of key use (the Perlin family's four keys
/// a cell from its tile, better gradient's per-key lookups, the cell noises' nine keys from the
/// four tiles around their cell), K = 2 and 3, at random points, a plane region, and the whole
/// K = 2 corner map.
#[test]
fn corner_tiles_equal_the_cpu() {
    let Some(g) = gpu() else { return };
    let mut rng = Rng::new(16);
    for name in ["perlin", "better-gradient", "gabor", "worley"] {
        let kind = NoiseKind::by_name(name).unwrap();
        for (k, ms) in [(2u32, MappingSpec::Pcg), (3, MappingSpec::Md5)] {
            let t = TilingSpec { colors: k, kind: wangnoise::tiling::TileKind::Corner, ..tiling_for(&kind, 8) };
            let spec = NoiseSpec::new(kind.clone(), 8, rng.u32());
            let m = MappingParams::new(ms, k, rng.u32());
            for a in [GpuAddressing::WangMap(t), GpuAddressing::WangPlane(t)] {
                let (e, at) = max_error(&spec, &a, &m, 2000, 1500.0, rng.next_u64());
                assert!(e <= TOL, "{name} K={k} {a:?}: max |GPU - CPU| = {e} (point {at})");
            }
            // The whole map for K = 2 (Gabor's K = 3 map alone takes minutes on lavapipe).
            if k == 2 {
                let a = GpuAddressing::WangMap(t);
                let f = Field::new(&spec, &a.cpu(&m.build().unwrap())).unwrap();
                let cpu = render_map(&f, &t, RenderPath::Optimized, None);
                let (w, h) = (t.map_width() as u32, t.map_side() as u32);
                let gpu_map = g.region_specialised(&g.specialised(&lower(&spec, &a, &m).unwrap()), 0, 0, w, h);
                let e = cpu.iter().zip(&gpu_map).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
                assert!(cpu.len() == gpu_map.len() && e <= TOL, "{name} K={k}: corner map differs by {e}");
            }
            let (cpu, e) = plane_region(g, &spec, t, &m);
            assert!(e <= TOL, "{name} K={k}: corner plane region differs by {e}");
            // Non-trivial: the edge-tile field differs on the same region.
            let edge = Field::new(
                &spec,
                &GpuAddressing::WangPlane(TilingSpec { kind: Default::default(), ..t }).cpu(&m.build().unwrap()),
            )
            .unwrap();
            assert!(render_region(&edge, -150, 77, 96, 64, RenderPath::Optimized, None) != cpu);
        }
    }
}

/// Tile variants (issue 16): the GPU's inner keys over the `V K^2` map columns (the map's own,
/// and the plane's from the mapping's variant) equal the CPU's, at random points,
/// for a whole map of two copies, and for a plane region; edge and corner tiles, the Perlin
/// family's keys from the tile and better gradient's per-key lookups (the cell noises' path;
/// they cost minutes on lavapipe).
#[test]
fn tile_variants_equal_the_cpu() {
    let Some(g) = gpu() else { return };
    let mut rng = Rng::new(17);
    for (name, tk, k, v, ms) in [
        ("perlin", wangnoise::tiling::TileKind::Edge, 2u32, 2u32, MappingSpec::Pcg),
        ("better-gradient", wangnoise::tiling::TileKind::Corner, 3, 2, MappingSpec::Md5),
        ("perlin-xor", wangnoise::tiling::TileKind::Corner, 2, 4, MappingSpec::Stochastic { width: 5, height: 3 }),
    ] {
        let kind = NoiseKind::by_name(name).unwrap();
        let t = TilingSpec { colors: k, kind: tk, variants: v, ..tiling_for(&kind, 8) };
        let spec = NoiseSpec::new(kind.clone(), 8, rng.u32());
        let m = MappingParams::new(ms, k, rng.u32());
        for a in [GpuAddressing::WangMap(t), GpuAddressing::WangPlane(t)] {
            let (e, at) = max_error(&spec, &a, &m, 1000, 1500.0, rng.next_u64());
            assert!(e <= TOL, "{name} V={v} {a:?}: max |GPU - CPU| = {e} (point {at})");
        }
        let (_, e) = plane_region(g, &spec, t, &m);
        assert!(e <= TOL, "{name} V={v}: plane region differs by {e}");
        // The whole map once.
        if name == "perlin" {
            let a = GpuAddressing::WangMap(t);
            let f = Field::new(&spec, &a.cpu(&m.build().unwrap())).unwrap();
            let cpu = render_map(&f, &t, RenderPath::Optimized, None);
            let (w, h) = (t.map_width() as u32, t.map_side() as u32);
            let gpu_map = g.region_specialised(&g.specialised(&lower(&spec, &a, &m).unwrap()), 0, 0, w, h);
            let e = cpu.iter().zip(&gpu_map).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
            assert!(cpu.len() == gpu_map.len() && e <= TOL, "{name}: variant map differs by {e}");
        }
    }
}
