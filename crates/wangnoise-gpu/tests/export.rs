//! Every export validates: naga's validator (inside `export`), glslangValidator for GLSL,
//! GLSL ES and (as a smoke test) HLSL, each included in a small shader that calls the whole
//! API, with the tables bound and inline; and the WGSL include, pasted into a user's compute
//! shader with its table texture bound, gives the CPU's plane for every noise.

mod common;
use common::gpu;
use std::path::PathBuf;
use std::process::Command;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_region, WangSampler};
use wangnoise::tiling::{MappingSpec, TileKind};
use wangnoise_shaders::export::plane_program;
use wangnoise_shaders::{export, plane_options, Lang, MappingParams, Tables};

/// The table texture at binding 1 of group 0, where `Gpu::run_custom` binds it.
const TEXTURE: Tables = Tables::Texture { group: 0, binding: 1 };
const INLINE: Tables = Tables::Inline { private: false };

fn include_with(lang: Lang, spec: &NoiseSpec, t: TilingSpec, m: &MappingParams, tables: Tables) -> String {
    export(lang, &plane_options(spec, t, m, &m.spec.to_string(), "a test", tables).unwrap()).unwrap()
}

fn include(lang: Lang, spec: &NoiseSpec, t: TilingSpec, m: &MappingParams) -> String {
    include_with(lang, spec, t, m, TEXTURE)
}

/// Few table words (a perm:30 mapping's two tables): inline arrays compile slowly (docs/shaders.md).
fn inline_case() -> (NoiseSpec, TilingSpec, MappingParams) {
    (
        NoiseSpec::new(NoiseKind::by_name("worley").unwrap(), 16, 3),
        TilingSpec { colors: 3, tile_size: 96, band: None, ..TilingSpec::default() },
        MappingParams::new(MappingSpec::Perm { n: 30 }, 3, 1),
    )
}

/// Corner tiles: the map samplers read the corner layout's table too.
fn corner_case() -> (NoiseSpec, TilingSpec, MappingParams) {
    (
        NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 2),
        TilingSpec { colors: 3, tile_size: 64, band: None, kind: TileKind::Corner, ..TilingSpec::default() },
        MappingParams::new(MappingSpec::Pcg, 3, 2),
    )
}

/// The default case with its tables in a texture, the inline case, and corner tiles.
fn table_cases() -> [(&'static str, Tables, (NoiseSpec, TilingSpec, MappingParams)); 3] {
    [("texture", TEXTURE, default_case()), ("inline", INLINE, inline_case()), ("corner", TEXTURE, corner_case())]
}

fn default_case() -> (NoiseSpec, TilingSpec, MappingParams) {
    let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 16, 7);
    spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: 3, lacunarity: 2, gain: 0.5 };
    (
        spec,
        TilingSpec { colors: 2, tile_size: 64, band: None, ..TilingSpec::default() },
        MappingParams::new(MappingSpec::Md5, 2, 7),
    )
}

/// glslangValidator, or a clear failure (unless WANGNOISE_GPU_TESTS=skip).
fn glslang() -> Option<&'static str> {
    if Command::new("glslangValidator").arg("--version").output().is_ok() {
        return Some("glslangValidator");
    }
    if std::env::var("WANGNOISE_GPU_TESTS").as_deref() == Ok("skip") {
        eprintln!("glslangValidator not found: shader export checks skipped (WANGNOISE_GPU_TESTS=skip)");
        return None;
    }
    panic!("glslangValidator not found: apt-get install glslang-tools (scripts/test.sh does), or set WANGNOISE_GPU_TESTS=skip");
}

fn out_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("shader-export");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Compiles `src` with glslangValidator and `args`; panics with its output on failure.
pub fn glslang_check(name: &str, src: &str, args: &[&str]) {
    let Some(tool) = glslang() else { return };
    let path = out_dir().join(name);
    std::fs::write(&path, src).unwrap();
    let out = Command::new(tool).args(args).arg(&path).output().unwrap();
    assert!(
        out.status.success(),
        "{name} does not compile:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

const GLSL_MAIN: &str = "
uniform sampler2D wn_map;
out vec4 color;
void main() {
    vec2 p = gl_FragCoord.xy;
    float n = wn_noise(p) + wn_noise_pixel(ivec2(p));
    vec2 uv = p / float(WN_MAP_SIDE);
    uvec4 t = wn_plane_tile(ivec2(p) / int(WN_TILE_SIZE));
    color = vec4(n) + wn_texture(wn_map, uv) + wn_texture_lod(wn_map, uv, 0.0)
        + wn_texture_grad(wn_map, uv, dFdx(uv), dFdy(uv)) + vec4(wn_map_uv(uv), float(t.x), 1.0)
        + wn_texture_grad_block(wn_map, wn_tile_block(uv), uv, dFdx(uv), dFdy(uv));
}
";

#[test]
fn glsl_compiles() {
    for (name, tables, (spec, t, m)) in table_cases() {
        let src = format!("#version 330 core\n{}{GLSL_MAIN}", include_with(Lang::Glsl, &spec, t, &m, tables));
        glslang_check(&format!("wangnoise_glsl_{name}.frag"), &src, &[]);
    }
    // A vertex shader can include it too, without the derivative-based function.
    let (spec, t, m) = default_case();
    let vs = format!(
        "#version 330 core\n#define WN_NO_DERIVATIVES\n{}\nvoid main() {{ gl_Position = vec4(wn_noise(vec2(float(gl_VertexID))), 0.0, 0.0, 1.0); }}\n",
        include(Lang::Glsl, &spec, t, &m)
    );
    glslang_check("wangnoise_glsl.vert", &vs, &[]);
}

#[test]
fn glsl_es_compiles() {
    for (name, tables, (spec, t, m)) in table_cases() {
        let src = format!(
            "#version 300 es\nprecision highp float;\nprecision highp int;\n{}{}",
            include_with(Lang::GlslEs, &spec, t, &m, tables),
            GLSL_MAIN.replace("uniform sampler2D", "uniform highp sampler2D")
        );
        glslang_check(&format!("wangnoise_es_{name}.frag"), &src, &[]);
    }
}

/// A pixel shader around an HLSL include: every entry point once, or (`noise` false) only the
/// tile and map functions.
fn hlsl_main(include: String, noise: bool) -> String {
    let noise = if noise { "wn_noise(pos.xy) + wn_noise_pixel(int2(pos.xy)) + " } else { "" };
    format!(
        "{include}
Texture2D<float4> wn_map : register(t0);
SamplerState wn_sampler : register(s0);
float4 main(float4 pos : SV_Position) : SV_Target {{
    float2 uv = pos.xy / float(WN_MAP_SIDE);
    uint4 t = wn_plane_tile(int2(pos.xy) / int(WN_TILE_SIZE));
    return {noise}wn_sample(wn_map, wn_sampler, uv)
        + wn_sample_level(wn_map, wn_sampler, uv, 0.0) + wn_sample_grad(wn_map, wn_sampler, uv, ddx(uv), ddy(uv))
        + float4(wn_map_uv(uv), float(t.x), 1.0) + wn_sample_grad_block(wn_map, wn_sampler, wn_tile_block(uv), uv, ddx(uv), ddy(uv));
}}
"
    )
}

#[test]
fn hlsl_compiles_as_a_smoke_test() {
    // glslang's HLSL front end inlines every call: the md5 mapping (64 unrolled rounds) in each
    // octave's tile lookups grew the fBm noise functions to 1 MB of SPIR-V and a minute of
    // compiling. So the md5 case compiles its mapping through the tile and map functions, and
    // its fBm (two octaves: each is its own inlined copy) compiles under pcg.
    let (mut spec, t, _) = default_case();
    spec.fractal.octaves = 2;
    let fbm_pcg = ("fbm_pcg", TEXTURE, (spec, t, MappingParams::new(MappingSpec::Pcg, 2, 7)));
    for (name, tables, (spec, t, m)) in table_cases().into_iter().chain([fbm_pcg]) {
        let noise = m.spec != MappingSpec::Md5;
        let src = hlsl_main(include_with(Lang::Hlsl, &spec, t, &m, tables), noise);
        let spv = out_dir().join(format!("wangnoise_hlsl_{name}.spv"));
        glslang_check(
            &format!("wangnoise_{name}.hlsl"),
            &src,
            &["-D", "-V", "-S", "frag", "-e", "main", "-o", spv.to_str().unwrap()],
        );
    }
}

#[test]
fn msl_and_wgsl_export_through_naga() {
    let (spec, t, m) = default_case();
    let msl = include(Lang::Msl, &spec, t, &m);
    assert!(msl.contains("#include <metal_stdlib>") && msl.contains("wn_sample("));
    let wgsl = include(Lang::Wgsl, &spec, t, &m);
    // The WGSL include keeps the library's comments.
    assert!(wgsl.contains("// hash.wgsl: the integer hashes"));
}

/// A user's compute shader around the WGSL include: `body` runs for each invocation `id` of an
/// 8x8 grid, writing `out`.
fn user_kernel(include: &str, body: &str) -> String {
    format!(
        "{include}
@group(0) @binding(0) var<storage, read_write> out: array<u32>;
@compute @workgroup_size(8, 8)
fn user_main(@builtin(global_invocation_id) id: vec3<u32>) {{
    {body}
}}
"
    )
}

/// The WGSL include pasted into a user's compute shader renders the CPU's plane (what
/// `wangnoise plane` writes), for several noises, mappings and color counts.
#[test]
fn wgsl_include_in_a_users_shader_gives_the_cpus_plane() {
    let Some(g) = gpu() else { return };
    let cases = [
        (
            NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 11),
            TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() },
            MappingParams::new(MappingSpec::Pcg, 2, 11),
        ),
        (
            NoiseSpec::new(NoiseKind::by_name("better-gradient").unwrap(), 16, 4),
            TilingSpec { colors: 2, tile_size: 96, band: None, ..TilingSpec::default() },
            MappingParams::new(MappingSpec::Stochastic { width: 5, height: 3 }, 2, 4),
        ),
        {
            let mut spec = NoiseSpec::new(NoiseKind::by_name("olano").unwrap(), 16, 7);
            spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: 3, lacunarity: 2, gain: 0.5 };
            (
                spec,
                TilingSpec { colors: 2, tile_size: 64, band: None, ..TilingSpec::default() },
                MappingParams::new(MappingSpec::Md5, 2, 7),
            )
        },
        (
            NoiseSpec::new(NoiseKind::by_name("worley").unwrap(), 16, 3),
            // 6 cells a tile: Worley at 2 points per cell reaches 2 (5 at least).
            TilingSpec { colors: 3, tile_size: 96, band: None, ..TilingSpec::default() },
            MappingParams::new(MappingSpec::Perm { n: 30 }, 3, 1),
        ),
        (
            NoiseSpec::new(NoiseKind::by_name("gabor").unwrap(), 16, 5),
            TilingSpec { colors: 2, tile_size: 32, band: Some(1), ..TilingSpec::default() },
            MappingParams::new(MappingSpec::Bbs { offset: 3, modulus: 201 }, 2, 2),
        ),
        // The arithmetic hash under pcg reads no table at all.
        (
            NoiseSpec::new(NoiseKind::PerlinHash, 16, 9),
            TilingSpec { colors: 3, tile_size: 64, band: None, ..TilingSpec::default() },
            MappingParams::new(MappingSpec::Pcg, 3, 9),
        ),
        // Tile variants: the include calls its mapping's own variant function (md5's, pcg's).
        (
            NoiseSpec::new(NoiseKind::PerlinHash, 16, 6),
            TilingSpec { colors: 2, tile_size: 32, band: None, variants: 2, ..TilingSpec::default() },
            MappingParams::new(MappingSpec::Md5, 2, 6),
        ),
        (
            NoiseSpec::new(NoiseKind::PerlinHash, 16, 8),
            TilingSpec { colors: 2, tile_size: 32, band: None, variants: 3, ..TilingSpec::default() },
            MappingParams::new(MappingSpec::Pcg, 2, 8),
        ),
    ];
    // Worley reads its mapping's two 30-word tables from constant arrays instead (nothing
    // bound), and perlin-hash has none. Inline tables compile slowly: the olano fBm's 1,536
    // words took 121 s on lavapipe.
    for (i, (spec, t, m)) in cases.into_iter().enumerate() {
        let tables = if i == 3 || spec.noise == NoiseKind::PerlinHash { INLINE } else { TEXTURE };
        if spec.noise == NoiseKind::PerlinHash {
            let program = plane_program(&spec, t, &m).unwrap();
            assert!(program.tables.is_empty(), "perlin-hash under pcg lowers with tables: {}", program.tables.len());
        }
        let t0 = std::time::Instant::now();
        let (x0, y0, w, h) = (-77i32, 130i32, 64u32, 48u32);
        let src = user_kernel(
            &include_with(Lang::Wgsl, &spec, t, &m, tables),
            &format!("out[id.y * {w}u + id.x] = bitcast<u32>(wn_noise_pixel(vec2<i32>({x0} + i32(id.x), {y0} + i32(id.y))));"),
        );
        let program = plane_program(&spec, t, &m).unwrap();
        let got = g.run_custom(
            &src,
            "user_main",
            (w * h) as usize,
            [w / 8, h / 8, 1],
            (tables == TEXTURE).then_some(&program),
        );
        let field = Field::new(&spec, &Addressing::WangPlane(t, m.build().unwrap())).unwrap();
        let want = render_region(&field, x0 as i64, y0 as i64, w as usize, h as usize, RenderPath::Optimized, None);
        let worst = got.iter().zip(&want).map(|(a, b)| (f32::from_bits(*a) - b).abs()).fold(0.0f32, f32::max);
        assert!(worst <= 1e-5, "{:?}: include differs from the CPU plane by {worst}", spec.noise);
        eprintln!("{:?} ({tables:?}): {:?}", spec.noise, t0.elapsed());
    }
}

/// The WGSL include's map samplers place corner tiles where the CPU's `WangSampler` does: the
/// map texel `wn_level_texel` gives each plane pixel is `map_pixel`'s, for K = 2 and 3 under
/// pcg and md5 (the same tile placement `wn_map_uv` uses).
#[test]
fn wgsl_include_places_corner_tiles_as_the_cpu() {
    let Some(g) = gpu() else { return };
    for (k, m) in [(2, MappingSpec::Pcg), (3, MappingSpec::Md5)] {
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 4, 1);
        let t = TilingSpec { colors: k, tile_size: 16, band: None, kind: TileKind::Corner, ..TilingSpec::default() };
        let m = MappingParams::new(m, k, 9);
        let side = t.map_side() as i32;
        let (x0, y0, w, h) = (-203i32, 77i32, 64u32, 64u32);
        let src = user_kernel(
            &include_with(Lang::Wgsl, &spec, t, &m, TEXTURE),
            &format!(
                "let q = wn_level_texel({side}, vec2<i32>({x0} + i32(id.x), {y0} + i32(id.y)));
    out[id.y * {w}u + id.x] = u32(q.x) | (u32(q.y) << 16u);"
            ),
        );
        let program = plane_program(&spec, t, &m).unwrap();
        let got = g.run_custom(&src, "user_main", (w * h) as usize, [w / 8, h / 8, 1], Some(&program));
        let map = vec![0.0f32; (side * side) as usize];
        let mapping = m.build().unwrap();
        let s = WangSampler::new(&map, 1, &t, &mapping).unwrap();
        let mut bad = 0;
        for j in 0..h as i64 {
            for i in 0..w as i64 {
                let (mx, my) = s.map_pixel(x0 as i64 + i, y0 as i64 + j);
                bad += (got[(j * w as i64 + i) as usize] != (mx as u32 | (my as u32) << 16)) as usize;
            }
        }
        assert_eq!(bad, 0, "corner K={k} {}: {bad} of {} plane pixels read another map texel", m.spec, w * h);
    }
}

/// The tile block (`wn_tile_block`, `wn_block_map_uv`) gives every tap within half a tile of
/// its uv the map uv `wn_map_uv` gives it, bit for bit: 25 taps a point on a grid out to 0.499
/// tiles on each axis, around 4096 points over several tiles, edge tiles under pcg, corner
/// tiles under md5, and tile variants.
#[test]
fn wgsl_tile_block_equals_the_mapping_near_its_point() {
    let Some(g) = gpu() else { return };
    let spec = NoiseSpec::new(NoiseKind::PerlinHash, 4, 1);
    let cases = [
        (TilingSpec { colors: 2, tile_size: 32, band: None, ..TilingSpec::default() }, MappingSpec::Pcg),
        (
            TilingSpec { colors: 3, tile_size: 16, band: None, kind: TileKind::Corner, ..TilingSpec::default() },
            MappingSpec::Md5,
        ),
        (TilingSpec { colors: 2, tile_size: 32, band: None, variants: 3, ..TilingSpec::default() }, MappingSpec::Pcg),
    ];
    for (t, m) in cases {
        let m = MappingParams::new(m, t.colors, 5);
        let src = user_kernel(
            &include_with(Lang::Wgsl, &spec, t, &m, TEXTURE),
            "let a = wn_plane_layout();
    let tile = 1.0 / f32(a.k * a.k);
    let uv = vec2<f32>(-3.7, 1.3) + vec2<f32>(f32(id.x), f32(id.y)) * (tile * 0.37);
    let b = wn_tile_block(uv);
    var bad = 0u;
    var crossed = 0u;
    for (var i = 0; i < 25; i++) {
        let f = vec2<f32>(f32(i % 5), f32(i / 5)) * 0.2495 - 0.499;
        let tap = uv + f * tile;
        let want = bitcast<vec2<u32>>(wn_map_uv(tap));
        bad += u32(any(bitcast<vec2<u32>>(wn_block_map_uv(b, tap)) != want));
        crossed += u32(any(floor(tap / tile) != floor(uv / tile)));
    }
    out[id.y * 64u + id.x] = bad | (crossed << 16u);",
        );
        let program = plane_program(&spec, t, &m).unwrap();
        let got = g.run_custom(&src, "user_main", 64 * 64, [8, 8, 1], (!program.tables.is_empty()).then_some(&program));
        let bad: u32 = got.iter().map(|w| w & 0xffff).sum();
        let crossed: u32 = got.iter().map(|w| w >> 16).sum();
        eprintln!(
            "{:?} K={} V={}: {crossed} of {} taps in another tile than their point's",
            t.kind,
            t.colors,
            t.variants,
            25 * 4096
        );
        assert!(crossed > 25 * 4096 / 4, "too few taps cross a tile border: {crossed}");
        assert_eq!(bad, 0, "{:?} K={} V={}: {bad} taps differ from wn_map_uv", t.kind, t.colors, t.variants);
    }
}
