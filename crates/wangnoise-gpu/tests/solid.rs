//! Invariant 8 in 3D (issue 17): `shaders/solid.wgsl` computes the CPU's cube-face colors and
//! Wang-solid keys bit for bit (pcg4d, MD5 and perm:N mappings, the cube map) and its 3D noises
//! of the Wang solid (Perlin, better gradient, Worley, Gabor) within 1e-5, over a block of voxels that
//! crosses cube faces, edges and corners at negative and positive coordinates.

mod common;
use common::gpu;
use wangnoise::address::{Address3, Reach};
use wangnoise::address3::{CubeMapColors, FaceColors, SolidColors, Wang3};
use wangnoise::field::{NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::noise::worley3::WorleyNoise3;
use wangnoise::noise::{
    BetterGradientNoise, GradientNoise, Gradients2, LatticeHash, Noise3, PerlinTable, WorleyMetric, WorleyOutput,
};
use wangnoise::solid::volume::{render_cube_map, trilinear, CubeSampler};
use wangnoise::solid::{Addressing3, Field3};
use wangnoise::tiling::{CubeLayout, CubeMapping, MappingSpec};
use wangnoise_shaders::solid_library;

const SIZE: [i32; 3] = [32, 32, 8];
const ORIGIN: [i32; 3] = [-37, 1000, -5];
const CELL: i32 = 4;
const TOL: f32 = 1e-5;

/// The library's solid part (`solid_library`) over a data module of one inline table, and a
/// kernel that binds `s` (the solid), `v` (the voxel) and the `prelude`'s names, and writes the
/// `outputs` (u32 expressions) of each voxel.
fn module(table: &[u32], prelude: &str, outputs: &[&str]) -> String {
    let words: Vec<String> = table.iter().map(|w| format!("{w}u")).collect();
    let n = table.len().max(1);
    let m = outputs.len();
    let writes: String =
        outputs.iter().enumerate().map(|(i, e)| format!("    out[{m}u * k + {i}u] = {e};\n")).collect();
    format!(
        "var<private> WN_TABLES: array<u32, {n}> = array<u32, {n}>({});
fn wn_table(i: u32) -> u32 {{
    return WN_TABLES[i];
}}
fn wn_plane_edge(tx: i32, ty: i32, axis: u32) -> u32 {{
    return 0u;
}}
fn wn_plane_colors() -> u32 {{
    return 2u;
}}
fn wn_plane_variant(tx: i32, ty: i32, v: u32) -> u32 {{
    return 0u;
}}
{}
@group(0) @binding(0) var<storage, read_write> out: array<u32>;
@compute @workgroup_size(8, 8, 1)
fn solid_main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let v = vec3<i32>(id) + vec3<i32>({}, {}, {});
    let k = (id.z * {}u + id.y) * {}u + id.x;
{prelude}
{writes}}}
",
        if words.is_empty() { "0u".to_string() } else { words.join(", ") },
        solid_library(),
        ORIGIN[0],
        ORIGIN[1],
        ORIGIN[2],
        SIZE[1],
        SIZE[0],
    )
}

/// The WGSL constructor of the solid `w` (K = 2) under mapping kind `mapping` (solid.wgsl's
/// WN_SOLID_*), perm:N tables at wn_table offset `tp`.
fn solid<C: FaceColors>(w: &Wang3<C>, mapping: u32, seed: u32, n: usize, tp: usize) -> String {
    let (lo, hi) = w.zone_bounds();
    let c = w.cells_per_tile();
    format!("    let s = WnSolid(2u, {seed}u, {c}, {lo}, {hi}, {mapping}u, {n}u, {tp}u);")
}

/// Runs a kernel of `m` outputs a voxel over the block; `each(voxel, outputs)` checks one.
fn run(src: &str, m: usize, mut each: impl FnMut([i32; 3], &[u32])) -> bool {
    let Some(g) = gpu() else { return false };
    let n = (SIZE[0] * SIZE[1] * SIZE[2]) as usize;
    let got = g.run_custom(src, "solid_main", m * n, [SIZE[0] as u32 / 8, SIZE[1] as u32 / 8, SIZE[2] as u32], None);
    for (k, v) in block() {
        each(v, &got[m * k..m * (k + 1)]);
    }
    true
}

/// The block's voxels with their index (x fastest), as the kernels write them.
fn block() -> impl Iterator<Item = (usize, [i32; 3])> {
    let [nx, ny, nz] = SIZE;
    (0..nz)
        .flat_map(move |z| (0..ny).flat_map(move |y| (0..nx).map(move |x| (x, y, z))))
        .map(move |(x, y, z)| (((z * ny + y) * nx + x) as usize, [x + ORIGIN[0], y + ORIGIN[1], z + ORIGIN[2]]))
}

/// A voxel's lattice cell and offset, as the CPU's volumes split it.
fn split(v: [i32; 3], cell: i32) -> ([i32; 3], [f32; 3]) {
    let s = v.map(|q| wangnoise::noise::split_pixel(q as i64, cell as u32));
    (s.map(|s| s.0), s.map(|s| s.1))
}

fn check<C: FaceColors>(name: &str, mapping: u32, seed: u32, colors: C, perm: &[u32]) {
    let cells = 16 / CELL as u32;
    let w = Wang3::new(colors, cells, 0, Reach::Lattice { rows: 0 }).unwrap();
    let noise = GradientNoise::perlin(PerlinTable::Seeded, Gradients2::Isotropic, 9, w.key_extent()).unwrap();
    let LatticeHash::Perm { p, .. } = noise.hash() else { panic!("seeded perlin has a perm hash") };
    let table = [p, perm].concat();
    // The key bound once: each call of wn_solid_key inlines its hashes (slow to compile).
    let prelude = format!("{}\n    let key = wn_solid_key(s, v);", solid(&w, mapping, seed, perm.len() / 3, p.len()));
    let perlin = format!("bitcast<u32>(wn_solid_perlin_voxel(s, 0u, {}u, {CELL}, v))", p.len() - 1);
    let outputs =
        ["bitcast<u32>(key.x)", "bitcast<u32>(key.y)", "bitcast<u32>(key.z)", "wn_solid_face(s, 0u, v)", &perlin];
    let src = module(&table, &prelude, &outputs);
    let (mut keys, mut worst) = (0, 0.0f32);
    let ran = run(&src, outputs.len(), |v, got| {
        let gpu_key = [got[0], got[1], got[2]].map(|u| u as i32);
        assert_eq!(gpu_key, w.key(v[0], v[1], v[2]), "{name}: key of {v:?}");
        assert_eq!(got[3], w.colors().face(0, v), "{name}: face at {v:?}");
        keys += 1;
        let (c, f) = split(v, CELL);
        worst = worst.max((f32::from_bits(got[4]) - noise.eval3(&w, c, f)).abs());
    });
    if ran {
        assert!(worst <= TOL, "{name}: 3D Perlin differs from the CPU by {worst}");
        eprintln!("{name}: {keys} keys equal, Perlin within {worst:e}");
    }
}

#[test]
fn solid_keys_faces_and_perlin_equal_the_cpu() {
    let m = CubeMapping::new(&MappingSpec::Pcg, 2, 4).unwrap();
    check("pcg", 0, m.hash_seed(), SolidColors::new(m.clone()), &[]);
    let m = CubeMapping::new(&MappingSpec::Md5, 2, 5).unwrap();
    check("md5", 1, m.hash_seed(), SolidColors::new(m.clone()), &[]);
    check("cube map", 2, 0, CubeMapColors::new(CubeLayout::new(2).unwrap()), &[]);
    // perm:N with N small enough that the block crosses a period (N cubes of 16 voxels).
    let m = CubeMapping::new(&MappingSpec::Perm { n: 4 }, 2, 6).unwrap();
    let tables = m.perm_tables().unwrap().concat();
    check("perm:4", 3, m.hash_seed(), SolidColors::new(m.clone()), &tables);
}

/// The noise `want` of voxels of the pcg solid (cubes of `cells` cells, reach `reach`) against
/// the GPU's `expr` (an f32 expression of `s`, `q` (the split voxel) and the prelude's names).
fn check_noise(
    name: &str,
    cells: u32,
    reach: Reach,
    table: &[u32],
    prelude: &str,
    expr: &str,
    want: impl Fn(&Wang3<SolidColors>, [i32; 3], [f32; 3]) -> f32,
) {
    let m = CubeMapping::new(&MappingSpec::Pcg, 2, 11).unwrap();
    let w = Wang3::new(SolidColors::new(m.clone()), cells, reach.min_band(), reach).unwrap();
    let prelude = format!("{}\n    let q = wn_solid_split({CELL}, v);\n{prelude}", solid(&w, 0, m.hash_seed(), 0, 0));
    let out = format!("bitcast<u32>({expr})");
    let src = module(table, &prelude, &[&out]);
    let (mut worst, mut n) = (0.0f32, 0);
    let ran = run(&src, 1, |v, got| {
        let (c, f) = split(v, CELL);
        let cpu = want(&w, c, f);
        let d = (f32::from_bits(got[0]) - cpu).abs();
        assert!(d.is_finite(), "{name}: GPU {} against {cpu} at {v:?}", f32::from_bits(got[0]));
        worst = worst.max(d);
        n += 1;
    });
    if ran {
        assert!(worst <= TOL, "{name}: differs from the CPU by {worst}");
        eprintln!("{name}: {n} voxels within {worst:e}");
    }
}

#[test]
fn solid_better_gradient_equals_the_cpu() {
    let noise = BetterGradientNoise::new(13, None).unwrap();
    let (px, py, pz, g) = noise.tables3();
    let grads: Vec<u32> = g.iter().flat_map(|g| g.map(f32::to_bits)).collect();
    let table = [px, py, pz, &grads].concat();
    let len = px.len();
    let prelude =
        format!("    let bg = WnSolidBetterGradient({}u, 0u, {len}u, {}u, {}u);", noise.period() - 1, 2 * len, 3 * len);
    // Cubes of 6 cells (24 voxels): faces with inner lines, band 1 (the kernel's reach).
    let expr = "wn_solid_better_gradient(bg, s, q.cell, q.f)";
    check_noise("better gradient", 6, Reach::Lattice { rows: 1 }, &table, &prelude, expr, |w, c, f| {
        noise.eval3(w, c, f)
    });
}

#[test]
fn solid_worley_equals_the_cpu() {
    use WorleyMetric::*;
    use WorleyOutput::*;
    // Poisson (Knuth's count in f32, exact) and fixed counts, every metric, several outputs.
    for (points, poisson, metric, output) in
        [(2.0, true, Euclidean, F1), (3.0, false, Manhattan, F2MinusF1), (1.5, true, Chebyshev, CellId)]
    {
        let noise = WorleyNoise3::new(points, poisson, metric, output, 21).unwrap();
        let c = noise.constants();
        let bits = c.exp_neg_mean.unwrap_or(0.0).to_bits();
        let prelude = format!(
            "    let wy = WnWorley(bitcast<f32>({bits}u), {}u, {}u, {}u, {}u, {}u, {}u);",
            poisson as u32, c.count, metric as u32, output as u32, c.seed, c.reach
        );
        let reach = noise.reach();
        let Reach::Cells { cells } = reach else { panic!("Worley reaches cells") };
        let name = format!("worley {points} {metric:?} {output:?}");
        let expr = "wn_solid_worley(wy, s, q.cell, q.f)";
        check_noise(&name, 2 * cells + 1, reach, &[], &prelude, expr, |w, c, f| noise.eval3(w, c, f));
    }
}

#[test]
fn solid_gabor_equals_the_cpu() {
    use wangnoise::noise::gabor3::GaborNoise3;
    use wangnoise::noise::GaborParams;
    // Few impulses keep the 27 cells cheap on a software rasterizer.
    for isotropic in [false, true] {
        let p = GaborParams { impulses: 4.0, isotropic, ..GaborParams::default() };
        let noise = GaborNoise3::new(&p, 17, CELL as u32, 1).unwrap();
        let (g, env, f, norm, iso, offset, scale) = noise.constants();
        let bits = g.to_bits();
        let prelude = format!(
            "    let gb = WnSolidGabor({}u, {}u, bitcast<f32>({}u), bitcast<f32>({}u), bitcast<f32>({}u),              bitcast<f32>({}u), bitcast<f32>({}u), {}u, {offset}u, bitcast<f32>({}u));",
            (bits >> 32) as u32,
            bits as u32,
            env.to_bits(),
            f[0].to_bits(),
            f[1].to_bits(),
            f[2].to_bits(),
            norm.to_bits(),
            iso as u32,
            scale.to_bits()
        );
        let expr = "wn_solid_gabor(gb, s, q.cell, q.f)";
        let name = format!("gabor isotropic {isotropic}");
        check_noise(&name, 4, noise.reach(), &[], &prelude, expr, |w, c, f| noise.eval3(w, c, f));
    }
}

/// The cube map (K = 2, cubes of 16 voxels, cells of 4) of `noise` seeded `seed`.
fn cube_map(noise: &str, seed: u32) -> (TilingSpec, Vec<f32>) {
    let tiling = TilingSpec::edge(2, 16);
    let spec = NoiseSpec::new(NoiseKind::by_name(noise).unwrap(), 4, seed);
    (tiling, render_cube_map(&Field3::new(&spec, Addressing3::WangMap(tiling)).unwrap(), &tiling))
}

/// Runs `body` (which sets `out[k]` from `s`, the solid of cube mapping kind `kind` seeded
/// `seed`, and `v`, the voxel) over the block, the 64^3 `map` bound as `cubes` with a nearest
/// sampler `nearest`.
fn run_volume(kind: u32, seed: u32, map: &[f32], body: &str) -> Option<Vec<u32>> {
    let g = gpu()?;
    let src = format!(
        "{}
fn wn_table(i: u32) -> u32 {{
    return 0u;
}}
fn wn_plane_edge(tx: i32, ty: i32, axis: u32) -> u32 {{
    return 0u;
}}
fn wn_plane_colors() -> u32 {{
    return 2u;
}}
fn wn_plane_variant(tx: i32, ty: i32, v: u32) -> u32 {{
    return 0u;
}}
@group(0) @binding(0) var<storage, read_write> out: array<u32>;
@group(0) @binding(1) var cubes: texture_3d<f32>;
@group(0) @binding(2) var nearest: sampler;
@compute @workgroup_size(8, 8, 1)
fn volume_main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let s = WnSolid(2u, {seed}u, 4, 1, 0, {kind}u, 0u, 0u);
    let v = vec3<i32>(id) + vec3<i32>({}, {}, {});
    let k = (id.z * {}u + id.y) * {}u + id.x;
{body}
}}
",
        solid_library(),
        ORIGIN[0],
        ORIGIN[1],
        ORIGIN[2],
        SIZE[1],
        SIZE[0],
    );
    let n = (SIZE[0] * SIZE[1] * SIZE[2]) as usize;
    Some(g.run_custom_volume(&src, "volume_main", n, [SIZE[0] as u32 / 8, SIZE[1] as u32 / 8, SIZE[2] as u32], map, 64))
}

/// The 3D-texture sampler: the cube map (CPU) as a texture, sampled at voxel centres of the
/// solid with explicit (zero) gradients and a nearest sampler, equals the CPU's solid read from
/// the map (`CubeSampler`) bit for bit, across cube faces at negative and positive coordinates;
/// and so the direct Wang solid (invariant 1, tests/cubes.rs).
#[test]
fn the_cube_map_texture_sampler_reads_the_solid() {
    let (tiling, map) = cube_map("better-gradient", 2);
    let m = CubeMapping::new(&MappingSpec::Pcg, 2, 8).unwrap();
    let body = "    let zero = vec3<f32>(0.0);
    out[k] = bitcast<u32>(wn_solid_texture_sample(cubes, nearest, s, 16.0, vec3<f32>(v) + 0.5, zero, zero).x);";
    let Some(got) = run_volume(0, m.hash_seed(), &map, body) else { return };
    let sampler = CubeSampler::new(&map, &tiling, &m).unwrap();
    let mut differ = 0;
    for (k, v) in block() {
        let want = sampler.voxel(v[0] as i64, v[1] as i64, v[2] as i64);
        differ += (got[k] != want.to_bits()) as u32;
    }
    assert_eq!(differ, 0, "{differ} of {} voxels differ from the CPU's solid read from the map", got.len());
}

/// The seamless trilinear sampler: the cube map as a texture, filtered at points between voxel
/// centres (offsets in steps of 1/8, so the points are exact in f32 on both sides) over a
/// block that crosses cube faces, edges and corners, equals the CPU's trilinear reconstruction
/// of the solid assembled from the map within 1e-5. A control: the map's own trilinear filter
/// at the same place in the point's cube (what a hardware filter reads) differs across faces.
#[test]
fn the_trilinear_cube_map_sampler_is_seamless_across_faces() {
    let (tiling, map) = cube_map("perlin", 3);
    let m = CubeMapping::new(&MappingSpec::Md5, 2, 8).unwrap();
    let offset = |v: [i32; 3]| -> [f32; 3] {
        let o = |a: i32| (a.rem_euclid(8)) as f32 / 8.0;
        [o(v[0] * 3 + v[2]), o(v[1] * 5 + v[0]), o(v[2] * 7 + v[1])]
    };
    let body = "    let o = vec3<f32>(bitcast<vec3<u32>>(v * vec3<i32>(3, 5, 7) + v.zxy) & vec3<u32>(7u)) / 8.0;
    out[k] = bitcast<u32>(wn_solid_texture_trilinear(cubes, s, 16, vec3<f32>(v) + o));";
    let Some(got) = run_volume(1, m.hash_seed(), &map, body) else { return };
    let sampler = CubeSampler::new(&map, &tiling, &m).unwrap();
    let solid = |x: i64, y: i64, z: i64| sampler.voxel(x, y, z);
    let (mut worst, mut across, mut control) = (0.0f32, 0, 0);
    for (k, v) in block() {
        let o = offset(v);
        let p = [0, 1, 2].map(|a| v[a] as f32 + o[a]);
        let want = trilinear(solid, p);
        worst = worst.max((f32::from_bits(got[k]) - want).abs());
        // Footprints that cross a cube face: voxels floor(p - 0.5) and the next in
        // different cubes along some axis.
        let i = p.map(|q| (q - 0.5).floor() as i64);
        if i.iter().any(|&q| (q + 1).rem_euclid(16) == 0) {
            across += 1;
            // The map's filter around the point's own cube position (wrapping in the map).
            let t = i.map(|q| q.div_euclid(16) as i32);
            let at = CubeLayout::new(2).unwrap().position(m.cube(t));
            let base = [0, 1, 2].map(|a| at[a] as i64 * 16 - t[a] as i64 * 16);
            let in_map = |x: i64, y: i64, z: i64| {
                let w = |q: i64| q.rem_euclid(64);
                map[((w(z + base[2]) * 64 + w(y + base[1])) * 64 + w(x + base[0])) as usize]
            };
            control += ((trilinear(in_map, p) - want).abs() > 1e-3) as u32;
        }
    }
    assert!(worst <= TOL, "the seamless sampler differs from the CPU's trilinear solid by {worst}");
    assert!(
        across > 1000 && control > across / 4,
        "{across} face footprints, {control} where the map's filter differs"
    );
    eprintln!(
        "trilinear: {} points within {worst:e}; {across} cross a face, the map's own filter differs at {control}",
        got.len()
    );
}

/// The exported include (`wangnoise shader --cube-map`): the WGSL export of a map with the
/// Wang solid baked in (`bake_solid`: `WN_SOLID_*` constants, perm:N's tables appended to the
/// inline tables) reads the cube map as the CPU's solid through the same perm:4 mapping, with
/// the seamless trilinear sampler, over the block.
#[test]
fn the_exported_include_bakes_the_solid_in() {
    use wangnoise_shaders::{bake_solid, export, plane_options, Lang, MappingParams, Tables};
    let (tiling, map) = cube_map("perlin", 4);
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 4, 4);
    let mapping_spec = MappingSpec::Perm { n: 4 };
    let m = CubeMapping::new(&mapping_spec, 2, 9).unwrap();
    let plane = MappingParams::new(mapping_spec.clone(), 2, 9);
    let mut opts = plane_options(&spec, tiling, &plane, "perm:4", "a test", Tables::Inline { private: true }).unwrap();
    let w = Wang3::new(CubeMapColors::new(CubeLayout::new(2).unwrap()), 4, 0, Reach::Lattice { rows: 0 }).unwrap();
    bake_solid(&mut opts, 16, 4, w.zone_bounds(), &mapping_spec, &m).unwrap();
    let include = export(Lang::Wgsl, &opts).unwrap();
    let src = format!(
        "{include}
@group(0) @binding(0) var<storage, read_write> out: array<u32>;
@group(0) @binding(1) var cubes: texture_3d<f32>;
@compute @workgroup_size(8, 8, 1)
fn volume_main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let s = WnSolid(WN_SOLID_K, WN_SOLID_SEED, i32(WN_SOLID_CELLS), i32(WN_SOLID_LO), i32(WN_SOLID_HI), WN_SOLID_MAPPING, WN_SOLID_N, WN_SOLID_TP);
    let v = vec3<i32>(id) + vec3<i32>({}, {}, {});
    let k = (id.z * {}u + id.y) * {}u + id.x;
    out[k] = bitcast<u32>(wn_solid_texture_trilinear(cubes, s, i32(WN_SOLID_TILE), vec3<f32>(v) + 0.375));
}}
",
        ORIGIN[0], ORIGIN[1], ORIGIN[2], SIZE[1], SIZE[0],
    );
    let Some(g) = gpu() else { return };
    let n = (SIZE[0] * SIZE[1] * SIZE[2]) as usize;
    let got =
        g.run_custom_volume(&src, "volume_main", n, [SIZE[0] as u32 / 8, SIZE[1] as u32 / 8, SIZE[2] as u32], &map, 64);
    let sampler = CubeSampler::new(&map, &tiling, &m).unwrap();
    let mut worst = 0.0f32;
    for (k, v) in block() {
        let p = v.map(|q| q as f32 + 0.375);
        let want = trilinear(|x, y, z| sampler.voxel(x, y, z), p);
        worst = worst.max((f32::from_bits(got[k]) - want).abs());
    }
    assert!(worst <= TOL, "the exported include's solid differs from the CPU's by {worst}");
}
