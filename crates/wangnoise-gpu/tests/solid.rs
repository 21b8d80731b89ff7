//! Invariant 8 in 3D (issue 17): `shaders/solid.wgsl` computes the CPU's cube-face colors and
//! Wang-solid keys bit for bit (pcg4d and MD5 mappings, the cube map) and its 3D Perlin noise of
//! the Wang solid within 1e-5, over a block of lattice points that crosses cube faces, edges and
//! corners at negative and positive coordinates.

mod common;
use common::gpu;
use wangnoise::address::{Address3, Reach};
use wangnoise::address3::{CubeMapColors, FaceColors, SolidColors, Wang3};
use wangnoise::noise::{GradientNoise, Gradients2, LatticeHash, Noise3, PerlinTable};
use wangnoise::tiling::{CubeLayout, CubeMapping, MappingSpec};
use wangnoise_shaders::{concat, LIBRARY, SOLID};

const SIZE: [i32; 3] = [32, 32, 8];
const ORIGIN: [i32; 3] = [-37, 1000, -5];
const CELL: i32 = 4;

/// hash.wgsl, tiling.wgsl and solid.wgsl over a data module of one inline table (the perm
/// table), and a kernel writing each voxel's key, its x-face color and its Perlin value.
fn module(table: &[u32], mapping: u32, seed: u32, c: i32, lo: u32, hi: u32) -> String {
    let words: Vec<String> = table.iter().map(|w| format!("{w}u")).collect();
    let n = table.len();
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
{}
@group(0) @binding(0) var<storage, read_write> out: array<u32>;
@compute @workgroup_size(8, 8, 1)
fn solid_main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let s = WnSolid(2u, {seed}u, {c}, {lo}, {hi}, {mapping}u);
    let v = vec3<i32>(id) + vec3<i32>({}, {}, {});
    let k = (id.z * {}u + id.y) * {}u + id.x;
    let key = wn_solid_key(s, v);
    out[5u * k] = bitcast<u32>(key.x);
    out[5u * k + 1u] = bitcast<u32>(key.y);
    out[5u * k + 2u] = bitcast<u32>(key.z);
    out[5u * k + 3u] = wn_solid_face(s, 0u, v);
    out[5u * k + 4u] = bitcast<u32>(wn_solid_perlin_voxel(s, 0u, {}u, {CELL}, v));
}}
",
        words.join(", "),
        concat([&LIBRARY[0], &LIBRARY[1], &SOLID]),
        ORIGIN[0],
        ORIGIN[1],
        ORIGIN[2],
        SIZE[1],
        SIZE[0],
        n - 1,
    )
}

fn check<C: FaceColors>(name: &str, mapping: u32, seed: u32, colors: C) {
    let Some(g) = gpu() else { return };
    let cells = 16 / CELL as u32;
    let w = Wang3::new(colors, cells, 0, Reach::Lattice { rows: 0 }).unwrap();
    let (lo, hi) = w.zone_bounds();
    let noise = GradientNoise::perlin(PerlinTable::Seeded, Gradients2::Isotropic, 9, w.key_extent()).unwrap();
    let LatticeHash::Perm { p, .. } = noise.hash() else { panic!("seeded perlin has a perm hash") };
    let src = module(p, mapping, seed, cells as i32, lo, hi);
    let n = (SIZE[0] * SIZE[1] * SIZE[2]) as usize;
    let t0 = std::time::Instant::now();
    let got = g.run_custom(&src, "solid_main", 5 * n, [SIZE[0] as u32 / 8, SIZE[1] as u32 / 8, SIZE[2] as u32], None);
    let (mut keys, mut worst) = (0, 0.0f32);
    for z in 0..SIZE[2] {
        for y in 0..SIZE[1] {
            for x in 0..SIZE[0] {
                let k = ((z * SIZE[1] + y) * SIZE[0] + x) as usize;
                let v = [x + ORIGIN[0], y + ORIGIN[1], z + ORIGIN[2]];
                let key = w.key(v[0], v[1], v[2]);
                let gpu_key = [got[5 * k], got[5 * k + 1], got[5 * k + 2]].map(|u| u as i32);
                assert_eq!(gpu_key, key, "{name}: key of {v:?}");
                assert_eq!(got[5 * k + 3], w.colors().face(0, v), "{name}: face at {v:?}");
                keys += 1;
                let split = v.map(|q| wangnoise::noise::split_pixel(q as i64, CELL as u32));
                let want = noise.eval3(&w, split.map(|s| s.0), split.map(|s| s.1));
                worst = worst.max((f32::from_bits(got[5 * k + 4]) - want).abs());
            }
        }
    }
    assert!(worst <= 1e-5, "{name}: 3D Perlin differs from the CPU by {worst}");
    eprintln!("{name}: {keys} keys equal, Perlin within {worst:e} ({:?})", t0.elapsed());
}

#[test]
fn solid_keys_faces_and_perlin_equal_the_cpu() {
    let m = CubeMapping::new(&MappingSpec::Pcg, 2, 4).unwrap();
    check("pcg", 0, m.hash_seed(), SolidColors::new(m.clone()));
    let m = CubeMapping::new(&MappingSpec::Md5, 2, 5).unwrap();
    check("md5", 1, m.hash_seed(), SolidColors::new(m.clone()));
    check("cube map", 2, 0, CubeMapColors::new(CubeLayout::new(2).unwrap()));
}

/// The 3D-texture sampler: the cube map (CPU) as a texture, sampled at voxel centres of the
/// solid with explicit (zero) gradients and a nearest sampler, equals the CPU's solid read from
/// the map (`CubeSampler`) bit for bit, across cube faces at negative and positive coordinates;
/// and so the direct Wang solid (invariant 1, tests/cubes.rs).
#[test]
fn the_cube_map_texture_sampler_reads_the_solid() {
    use wangnoise::field::{NoiseKind, NoiseSpec, TilingSpec};
    use wangnoise::solid::volume::{render_cube_map, CubeSampler};
    use wangnoise::solid::{Addressing3, Field3};
    let Some(g) = gpu() else { return };
    let tiling = TilingSpec::edge(2, 16);
    let spec = NoiseSpec::new(NoiseKind::by_name("better-gradient").unwrap(), 4, 2);
    let map = render_cube_map(&Field3::new(&spec, Addressing3::WangMap(tiling)).unwrap(), &tiling);
    let m = CubeMapping::new(&MappingSpec::Pcg, 2, 8).unwrap();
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
@group(0) @binding(0) var<storage, read_write> out: array<u32>;
@group(0) @binding(1) var cubes: texture_3d<f32>;
@group(0) @binding(2) var nearest: sampler;
@compute @workgroup_size(8, 8, 1)
fn volume_main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let s = WnSolid(2u, {}u, 4, 1, 0, 0u);
    let v = vec3<i32>(id) + vec3<i32>({}, {}, {});
    let k = (id.z * {}u + id.y) * {}u + id.x;
    let zero = vec3<f32>(0.0);
    out[k] = bitcast<u32>(wn_solid_texture_sample(cubes, nearest, s, 16.0, vec3<f32>(v) + 0.5, zero, zero).x);
}}
",
        concat([&LIBRARY[0], &LIBRARY[1], &SOLID]),
        m.hash_seed(),
        ORIGIN[0],
        ORIGIN[1],
        ORIGIN[2],
        SIZE[1],
        SIZE[0],
    );
    let n = (SIZE[0] * SIZE[1] * SIZE[2]) as usize;
    let got =
        g.run_custom_volume(&src, "volume_main", n, [SIZE[0] as u32 / 8, SIZE[1] as u32 / 8, SIZE[2] as u32], &map, 64);
    let sampler = CubeSampler::new(&map, &tiling, &m).unwrap();
    let mut differ = 0;
    for z in 0..SIZE[2] {
        for y in 0..SIZE[1] {
            for x in 0..SIZE[0] {
                let k = ((z * SIZE[1] + y) * SIZE[0] + x) as usize;
                let want = sampler.voxel((x + ORIGIN[0]) as i64, (y + ORIGIN[1]) as i64, (z + ORIGIN[2]) as i64);
                differ += (got[k] != want.to_bits()) as u32;
            }
        }
    }
    assert_eq!(differ, 0, "{differ} of {n} voxels differ from the CPU's solid read from the map");
}
