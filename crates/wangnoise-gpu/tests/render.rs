//! The plane rendered by a fragment shader that reads the Wang map through the tile mapping
//! (nearest and bilinear; edge and corner tiles) equals the CPU's `WangSampler`; the explicit plane-uv gradients give
//! every fragment the mip level of its true footprint, at tile borders too; direct evaluation
//! in a fragment shader equals the CPU's plane.

mod common;
use common::gpu;
use wangnoise::field::{Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_map, render_region, WangSampler};
use wangnoise::tiling::{MappingSpec, TileKind};
use wangnoise_gpu::{downsample, lower, Filter, Fragment, Gpu, GpuAddressing, GpuProgram, MappingParams, View};

struct Case {
    tiling: TilingSpec,
    mapping: MappingParams,
    map: Vec<f32>,
    program: GpuProgram,
}

/// `frag` rendered over the specialised render module of `program` (what an export runs).
fn render(g: &Gpu, frag: Fragment, program: &GpuProgram, map: &wgpu::Texture, side: u32, view: &View) -> Vec<f32> {
    g.render_plane_specialised(&g.specialised_render(program), frag, map, side, view, 0.0)
}

fn case(k: u32, tile: u32, mapping: MappingSpec, seed: u32) -> Case {
    case_of(TileKind::Edge, k, tile, mapping, seed)
}

fn case_of(kind: TileKind, k: u32, tile: u32, mapping: MappingSpec, seed: u32) -> Case {
    let tiling = TilingSpec { colors: k, tile_size: tile, band: None, kind, ..TilingSpec::default() };
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 8, seed);
    let mapping = MappingParams::new(mapping, k, seed ^ 0x55);
    let a = GpuAddressing::WangMap(tiling);
    let field = Field::new(&spec, &a.cpu(&mapping.build().unwrap())).unwrap();
    let map = render_map(&field, &tiling, RenderPath::Optimized, None);
    let program = lower(&spec, &GpuAddressing::WangPlane(tiling), &mapping).unwrap();
    Case { tiling, mapping, map, program }
}

/// A view of `width x height` plane pixels from `(x0, y0)`, one a target pixel, nearest.
fn nearest_view(x0: i32, y0: i32, width: u32, height: u32) -> View {
    View { origin: [x0 as f32, y0 as f32], scale: 1.0, width, height, filter: Filter::Nearest, samples: 1 }
}

#[test]
fn nearest_plane_equals_the_cpu_for_every_mapping() {
    let Some(g) = gpu() else { return };
    let (edge, corner) = (TileKind::Edge, TileKind::Corner);
    for (kind, k, tile, m) in [
        (edge, 2, 32, MappingSpec::Pcg),
        (edge, 2, 32, MappingSpec::Md5),
        (edge, 2, 16, MappingSpec::Perm { n: 16 }),
        (edge, 2, 16, MappingSpec::Bbs { offset: 3, modulus: 201 }),
        (edge, 2, 16, MappingSpec::Stochastic { width: 5, height: 3 }),
        (edge, 3, 16, MappingSpec::Pcg),
        // Corner tiles: the vertex colors' tile in the corner layout.
        (corner, 2, 16, MappingSpec::Pcg),
        (corner, 2, 16, MappingSpec::Md5),
        (corner, 3, 16, MappingSpec::Pcg),
        (corner, 3, 16, MappingSpec::Md5),
    ] {
        let c = case_of(kind, k, tile, m.clone(), 3);
        let side = c.tiling.map_side() as u32;
        let tex = g.map_texture(&c.map, side, 1);
        let (x0, y0) = (-5 * tile as i32 - 7, 3 * tile as i32 + 5);
        let view = nearest_view(x0, y0, 160, 96);
        let got = render(g, Fragment::Wang, &c.program, &tex, side, &view);
        let cpu_mapping = c.mapping.build().unwrap();
        let s = WangSampler::new(&c.map, 1, &c.tiling, &cpu_mapping).unwrap();
        let want = s.region(x0 as i64, y0 as i64, 160, 96);
        let bad = got.iter().zip(&want).filter(|(a, b)| a != b).count();
        assert_eq!(bad, 0, "{kind} {m} K={k}: {bad} of {} pixels differ", want.len());
    }
}

#[test]
fn bilinear_plane_equals_the_cpu() {
    let Some(g) = gpu() else { return };
    assert!(g.filterable_f32(), "adapter {} cannot filter R32Float", g.adapter_name());
    for (kind, k) in [(TileKind::Edge, 2), (TileKind::Corner, 2), (TileKind::Corner, 3)] {
        bilinear_case(g, case_of(kind, k, 32, MappingSpec::Pcg, 11));
    }
}

fn bilinear_case(g: &wangnoise_gpu::Gpu, c: Case) {
    let side = c.tiling.map_side() as u32;
    let tex = g.map_texture(&c.map, side, 1);
    // Quarter-pixel offsets: the filter weights 1/4 and 3/4 are exact at any filter precision.
    let (x0, y0) = (-100.25f32, 37.75f32);
    let (w, h) = (192u32, 128u32);
    let view = View { origin: [x0, y0], scale: 1.0, width: w, height: h, filter: Filter::Bilinear, samples: 1 };
    let got = render(g, Fragment::Wang, &c.program, &tex, side, &view);
    let cpu_mapping = c.mapping.build().unwrap();
    let s = WangSampler::new(&c.map, 1, &c.tiling, &cpu_mapping).unwrap();
    let mut worst = 0.0f32;
    for j in 0..h {
        for i in 0..w {
            let want = s.bilinear(x0 as f64 + i as f64 + 0.5, y0 as f64 + j as f64 + 0.5, 0);
            worst = worst.max((got[(j * w + i) as usize] - want).abs());
        }
    }
    let (kind, k) = (c.tiling.kind, c.tiling.colors);
    assert!(worst <= 1e-5, "{kind} K={k}: bilinear plane differs by {worst}");
}

/// At 2 plane pixels per screen pixel every fragment must read mip level 1, including the
/// 2x2 quads that straddle a tile border (where the map uv jumps): proof that the sampler
/// hands the hardware the plane's derivatives.
#[test]
fn explicit_gradients_select_the_true_mip_level_at_tile_borders() {
    let Some(g) = gpu() else { return };
    let c = case(2, 32, MappingSpec::Md5, 5);
    let side = c.tiling.map_side() as u32;
    let levels = side.trailing_zeros() + 1;
    let tex = g.map_texture(&c.map, side, levels);
    let (x0, y0) = (-64i64, 96i64);
    let (w, h) = (96u32, 80u32);
    let view =
        View { origin: [x0 as f32, y0 as f32], scale: 2.0, width: w, height: h, filter: Filter::Nearest, samples: 1 };
    let got = render(g, Fragment::Wang, &c.program, &tex, side, &view);
    let mip1 = downsample(&c.map, side as usize);
    let cpu_mapping = c.mapping.build().unwrap();
    let s = WangSampler::new(&c.map, 1, &c.tiling, &cpu_mapping).unwrap();
    let half = side as i64 / 2;
    let mut bad = 0;
    for j in 0..h as i64 {
        for i in 0..w as i64 {
            // The fragment samples plane coordinate x0 + 2i + 1: the border of plane pixels 2i
            // and 2i + 1, inside one texel of level 1.
            let (mx, my) = s.map_pixel(x0 + 2 * i + 1, y0 + 2 * j + 1);
            let want = mip1[((my / 2) * half + mx / 2) as usize];
            if got[(j as u32 * w + i as u32) as usize] != want {
                bad += 1;
            }
        }
    }
    assert_eq!(bad, 0, "{bad} fragments read another mip level than the footprint's");
}

#[test]
fn direct_evaluation_in_a_fragment_shader_equals_the_cpu_plane() {
    let Some(g) = gpu() else { return };
    for (kind, k) in [(TileKind::Edge, 2), (TileKind::Corner, 3)] {
        let c = case_of(kind, k, 32, MappingSpec::Pcg, 8);
        let side = c.tiling.map_side() as u32;
        let tex = g.map_texture(&c.map, side, 1);
        let (x0, y0) = (-40i32, 200i32);
        let view = nearest_view(x0, y0, 128, 64);
        let got = render(g, Fragment::Noise, &c.program, &tex, side, &view);
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 8, 8);
        let field = Field::new(&spec, &GpuAddressing::WangPlane(c.tiling).cpu(&c.mapping.build().unwrap())).unwrap();
        let want = render_region(&field, x0 as i64, y0 as i64, 128, 64, RenderPath::Optimized, None);
        let worst = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(worst <= 1e-5, "{kind} K={k}: {worst}");
        // And the map read through the mapping gives the same plane (invariant 1, docs/design.md).
        let through_map = render(g, Fragment::Wang, &c.program, &tex, side, &view);
        let worst = through_map.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(worst <= 1e-5, "{kind} K={k}: map through the mapping vs direct: {worst}");
    }
}

/// Tile variants (issue 16): a map of `V` copies side by side read through the mapping (the
/// variant picks the copy; map uv.x and its derivatives divided by V) equals the CPU's
/// `WangSampler`, nearest bit for bit and bilinear within 1e-5, and direct evaluation equals it.
#[test]
fn variant_maps_equal_the_cpu() {
    let Some(g) = gpu() else { return };
    for (kind, k, v, m) in [
        (TileKind::Edge, 2, 2, MappingSpec::Pcg),
        (TileKind::Corner, 3, 2, MappingSpec::Md5),
        (TileKind::Edge, 2, 3, MappingSpec::Perm { n: 16 }),
    ] {
        let tiling = TilingSpec { colors: k, tile_size: 16, band: None, kind, variants: v };
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 8, 6);
        let mapping = MappingParams::new(m.clone(), k, 21);
        let cpu_mapping = mapping.build().unwrap();
        let field = Field::new(&spec, &GpuAddressing::WangMap(tiling).cpu(&cpu_mapping)).unwrap();
        let map = render_map(&field, &tiling, RenderPath::Optimized, None);
        let program = lower(&spec, &GpuAddressing::WangPlane(tiling), &mapping).unwrap();
        let side = tiling.map_side() as u32;
        let tex = g.map_texture_rect(&map, tiling.map_width() as u32, side);
        let s = WangSampler::new(&map, 1, &tiling, &cpu_mapping).unwrap();
        let (x0, y0, w, h) = (-93i32, 41i32, 160u32, 96u32);
        let got = render(g, Fragment::Wang, &program, &tex, side, &nearest_view(x0, y0, w, h));
        let want = s.region(x0 as i64, y0 as i64, w as usize, h as usize);
        let bad = got.iter().zip(&want).filter(|(a, b)| a != b).count();
        assert_eq!(bad, 0, "{kind} K={k} V={v} {m}: {bad} of {} pixels differ", want.len());
        let direct = render(g, Fragment::Noise, &program, &tex, side, &nearest_view(x0, y0, w, h));
        let worst = direct.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(worst <= 1e-5, "{kind} K={k} V={v} {m}: direct vs the map through the mapping: {worst}");
        let view = View {
            origin: [x0 as f32 + 0.25, y0 as f32 - 0.75],
            filter: Filter::Bilinear,
            ..nearest_view(x0, y0, w, h)
        };
        let got = render(g, Fragment::Wang, &program, &tex, side, &view);
        let mut worst = 0.0f32;
        for j in 0..h {
            for i in 0..w {
                let want =
                    s.bilinear(view.origin[0] as f64 + i as f64 + 0.5, view.origin[1] as f64 + j as f64 + 0.5, 0);
                worst = worst.max((got[(j * w + i) as usize] - want).abs());
            }
        }
        assert!(worst <= 1e-5, "{kind} K={k} V={v} {m}: bilinear plane differs by {worst}");
    }
}

/// 16 taps a fragment (a 4x4 grid 3 texels apart) read through one tile block
/// (`wn_tile_block`, `wn_texture_sample_grad_block`) equal the same taps each read through the
/// mapping, bit for bit, bilinear, over views that cross many tile borders: edge tiles, corner
/// tiles, and tile variants (the specialised render module: what an export runs).
#[test]
fn taps_through_a_tile_block_equal_taps_through_the_mapping() {
    let Some(g) = gpu() else { return };
    for (kind, k, v, m) in [
        (TileKind::Edge, 2, 1, MappingSpec::Pcg),
        (TileKind::Corner, 3, 1, MappingSpec::Md5),
        (TileKind::Edge, 2, 2, MappingSpec::Pcg),
    ] {
        let tiling = TilingSpec { colors: k, tile_size: 32, band: None, kind, variants: v };
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 8, 3);
        let mapping = MappingParams::new(m.clone(), k, 17);
        let field = Field::new(&spec, &GpuAddressing::WangMap(tiling).cpu(&mapping.build().unwrap())).unwrap();
        let map = render_map(&field, &tiling, RenderPath::Optimized, None);
        let shader = g.specialised_render(&lower(&spec, &GpuAddressing::WangPlane(tiling), &mapping).unwrap());
        let side = tiling.map_side() as u32;
        let tex = g.map_texture_rect(&map, tiling.map_width() as u32, side);
        let filter = if g.filterable_f32() { Filter::Bilinear } else { Filter::Nearest };
        for scale in [0.75f32, 1.5] {
            let view = View { origin: [-211.3, 97.6], scale, width: 128, height: 96, filter, samples: 16 };
            let each = g.render_plane_specialised(&shader, Fragment::WangMulti, &tex, side, &view, 0.0);
            let block = g.render_plane_specialised(&shader, Fragment::WangMultiBlock, &tex, side, &view, 0.0);
            let bad = each.iter().zip(&block).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
            assert_eq!(bad, 0, "{kind} K={k} V={v} {m} at {scale} px a pixel: {bad} fragments differ");
        }
    }
}
