//! Export: one self-contained include per shading language, specialised to one map's field.
//!
//! WGSL is the library's own source (comments kept) after the specialised data module
//! (`crate::specialise`: the map's noise, fractal and tile mapping, every parameter a
//! constant); the other languages are translated by naga from the same module and stripped of
//! the dummy entry point naga needs to write GLSL, then given the Wang sampler in their own
//! syntax (textures cannot pass through naga's GLSL functions). Every export is checked by
//! naga's validator here, and by glslangValidator in the tests of `wangnoise-gpu`.

use crate::specialise::{specialise, table_texels, Tables, TABLE_WIDTH};
use crate::{concat_for, library_without_textures, lower, GpuAddressing, GpuProgram, MappingParams, Uses, LIBRARY};
use naga::back::{glsl, hlsl, msl};
use naga::valid::{Capabilities, ValidationFlags, Validator};
use std::fmt;
use std::fmt::Write as _;
use wangnoise::field::{NoiseSpec, TilingSpec};

/// A target shading language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lang {
    Wgsl,
    /// Desktop GLSL 3.30 core.
    Glsl,
    /// GLSL ES 3.00 (WebGL2, three.js; Godot's shading language is close to it).
    GlslEs,
    /// HLSL shader model 5.0 (Unity, Unreal, D3D11/12).
    Hlsl,
    /// Metal Shading Language 2.0.
    Msl,
}

impl Lang {
    pub const NAMES: &'static [&'static str] = &["wgsl", "glsl", "glsl-es", "hlsl", "msl"];

    pub fn by_name(s: &str) -> Result<Lang, String> {
        Ok(match s {
            "wgsl" => Lang::Wgsl,
            "glsl" => Lang::Glsl,
            "glsl-es" => Lang::GlslEs,
            "hlsl" => Lang::Hlsl,
            "msl" => Lang::Msl,
            _ => return Err(format!("unknown shading language '{s}'; accepted: {}", Lang::NAMES.join(", "))),
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Lang::Wgsl => "wgsl",
            Lang::Glsl => "glsl",
            Lang::GlslEs => "glsl-es",
            Lang::Hlsl => "hlsl",
            Lang::Msl => "msl",
        }
    }
}

impl fmt::Display for Lang {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What an export bakes in.
#[derive(Debug, Clone)]
pub struct ExportOptions {
    /// The field and mapping (see [`crate::blob`]).
    pub program: GpuProgram,
    /// Where the exported code reads its tables. For [`Tables::Inline`] the export chooses
    /// `private` itself (WGSL: yes).
    pub tables: Tables,
    /// Lines describing where the constants came from (written as comments).
    pub description: Vec<String>,
    /// Named `u32` constants (colors, tile size, map side...), as `WN_NAME`.
    pub constants: Vec<(String, u32)>,
}

/// Parses and validates a WGSL module with naga.
pub fn validate_wgsl(src: &str) -> Result<(naga::Module, naga::valid::ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(src).map_err(|e| e.emit_to_string(src))?;
    let info = Validator::new(ValidationFlags::all(), Capabilities::all())
        .validate(&module)
        .map_err(|e| e.emit_to_string(src))?;
    Ok((module, info))
}

/// The data module: the named constants, then the specialised field.
fn data_module(lang: Lang, opts: &ExportOptions) -> String {
    let mut s = String::new();
    s.push_str("// ===== baked constants =====\n");
    for (name, v) in &opts.constants {
        let _ = writeln!(s, "const WN_{name}: u32 = {v}u;");
    }
    let tables = match opts.tables {
        Tables::Inline { .. } => Tables::Inline { private: lang == Lang::Wgsl },
        t => t,
    };
    s.push_str(&specialise(&opts.program, tables));
    s
}

const API: &str = "\
API (plane pixel coordinates: tile (tx, ty) covers [tx S, (tx+1) S) x [ty S, (ty+1) S); pixel
centres at +0.5; rows grow downward):
  wn_noise(p: vec2 float) -> float        the baked noise at plane pixel coordinates p, evaluated
                                          directly (Wang-plane addressing: the same non-repeating
                                          plane the CLI renders with `wangnoise plane`)
  wn_noise_pixel(px: vec2 int) -> float   the same at the centre of pixel px (bit-exact keys)
  wn_map_uv(uv: vec2 float) -> vec2 float plane uv (in map heights) -> uv in the Wang map texture
  wn_tile_block(uv) -> WnTileBlock        the 2x2 tiles nearest to uv, mapped once (many taps
                                          near one point); wn_block_map_uv(block, tap) equals
                                          wn_map_uv(tap) for taps within half a tile of uv
  wn_plane_tile(t: vec2 int) -> uvec4     colors of plane tile t: edge tiles (W, E, N, S), corner
                                          tiles (NW, NE, SW, SE)
Wang map sampler, the same call shape as the language's own texture read (fragment stage; uses
the plane uv's derivatives so mip selection and anisotropic filtering see the true footprint):";

const SOLID_API: &str = "\
Solid noise on Wang cubes (docs/shaders.md, \"Solid noise\"; parameters as values; with
`wangnoise shader --cube-map` the cube map's solid is baked in as WN_SOLID_*, see above):
  WnSolid(k, seed, c, lo, hi, mapping, n, tp)   the Wang solid: mapping 0 pcg, 1 md5, 2 the cube map, 3 perm:N
  wn_solid_key(s, i), wn_solid_face, wn_solid_cube_position, wn_solid_split(cell_size, voxel)
  wn_solid_perlin(s, p, mask, cell, f), wn_solid_better_gradient(WnSolidBetterGradient, s, cell, f),
  wn_solid_worley(WnWorley, s, cell, f), wn_solid_gabor(WnSolidGabor, s, cell, f)
  (tables through wn_table: perm tables at your offsets)
";

const SOLID_TEXTURE_API: &str = "\
  wn_solid_texture_sample(map, smp, s, tile, pos, ddx, ddy)   the cube map (texture_3d) as the solid
  wn_solid_texture_trilinear(map, s, tile, pos)               trilinear, seamless across cube faces
";

fn sampler_api(lang: Lang) -> &'static str {
    match lang {
        Lang::Wgsl => {
            "  wn_texture_sample(t, s, uv)            in place of textureSample(t, s, uv)
  wn_texture_sample_grad(t, s, uv, ddx, ddy), wn_texture_sample_level(t, s, uv, level)
  wn_texture_sample_grad_block(t, s, block, uv, ddx, ddy)   through a wn_tile_block
Seamless at every mip level (tile-aware: texels loaded through the mapping; docs/shaders.md):
  wn_texture_sample_mips(t, uv), wn_texture_sample_mips_grad(t, uv, ddx, ddy)"
        }
        Lang::Glsl | Lang::GlslEs => {
            "  wn_texture(map, uv)                    in place of texture(map, uv)
  wn_texture_grad(map, uv, ddx, ddy), wn_texture_lod(map, uv, lod)
  wn_texture_grad_block(map, block, uv, ddx, ddy)   through a wn_tile_block
  (#define WN_NO_DERIVATIVES before the include in stages without dFdx: vertex, compute)
Seamless at every mip level (tile-aware: texels fetched through the mapping; docs/shaders.md):
  wn_texture_mips(map, levels, uv), wn_texture_mips_grad(map, levels, uv, ddx, ddy)"
        }
        Lang::Hlsl => {
            "  wn_sample(tex, samp, uv)               in place of tex.Sample(samp, uv)
  wn_sample_grad(tex, samp, uv, ddx, ddy), wn_sample_level(tex, samp, uv, lod)
  wn_sample_grad_block(tex, samp, block, uv, ddx, ddy)   through a wn_tile_block
Seamless at every mip level (tile-aware: texels loaded through the mapping; docs/shaders.md):
  wn_sample_mips(tex, uv), wn_sample_mips_grad(tex, uv, ddx, ddy)"
        }
        Lang::Msl => {
            "  wn_sample(tex, samp, uv)               in place of tex.sample(samp, uv)
  wn_sample_grad(tex, samp, uv, ddx, ddy), wn_sample_level(tex, samp, uv, lod)
  wn_sample_grad_block(tex, samp, block, uv, ddx, ddy)   through a wn_tile_block
Seamless at every mip level (tile-aware: texels read through the mapping; docs/shaders.md):
  wn_sample_mips(tex, uv), wn_sample_mips_grad(tex, uv, ddx, ddy)"
        }
    }
}

fn header(lang: Lang, opts: &ExportOptions) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "wangnoise shader library ({lang}): non-periodic Wang-tile noise (Kirillov 2018).");
    s.push_str("Generated by `wangnoise shader`");
    if lang != Lang::Wgsl {
        s.push_str(", translated from the WGSL sources in shaders/ by naga 30");
    }
    s.push_str(". Self-contained: paste or include it.\n");
    for d in &opts.description {
        let _ = writeln!(s, "  {d}");
    }
    s.push_str(&tables_note(lang, opts));
    s.push_str(API);
    s.push('\n');
    s.push_str(sampler_api(lang));
    s.push('\n');
    s.push_str(SOLID_API);
    if lang == Lang::Wgsl {
        s.push_str(SOLID_TEXTURE_API);
    }
    let mut out = String::new();
    for line in s.lines() {
        if line.is_empty() {
            out.push_str("//\n");
        } else {
            let _ = writeln!(out, "// {line}");
        }
    }
    out.push('\n');
    out
}

/// What the code needs bound for its tables, in the language's terms.
fn tables_note(lang: Lang, opts: &ExportOptions) -> String {
    let p = &opts.program;
    if p.tables.is_empty() {
        return "Tables: none (this noise and tile mapping need nothing bound).\n".into();
    }
    let Tables::Texture { group, binding } = opts.tables else {
        return format!("Tables: {} words, as constant arrays in the code (nothing to bind).\n", p.tables.len());
    };
    let rows = table_texels(p).1;
    let declared = match lang {
        Lang::Wgsl => format!("declared here as @group({group}) @binding({binding}) var wn_tables: texture_2d<u32>"),
        Lang::Glsl | Lang::GlslEs => "declared here as `uniform highp usampler2D wn_tables`".into(),
        Lang::Hlsl => format!("declared here as `Texture2D<uint4> wn_tables : register(t{binding}, space{group})`"),
        Lang::Msl => "passed as the last argument `wn_tables` (texture2d<uint>) of every function that reads it".into(),
    };
    format!(
        "Tables: {} words; bind them as an unsigned-integer texture (R32Uint / R32UI, nearest, no mips) of\n  {TABLE_WIDTH} x {rows} texels, word i at texel (i % {TABLE_WIDTH}, i / {TABLE_WIDTH}): `wangnoise shader --tables-out tables.npy`\n  writes them (uint32, {rows} x {TABLE_WIDTH}); {declared}.\n",
        p.tables.len()
    )
}

const GLSL_SAMPLER: &str = "
// ---- Wang map sampler: the same call shape as texture(map, uv) ----
vec4 wn_texture_grad(sampler2D map, vec2 uv, vec2 ddx, vec2 ddy) {
    return textureGrad(map, wn_map_uv(uv), wn_map_grad(ddx), wn_map_grad(ddy));
}
vec4 wn_texture_grad_block(sampler2D map, WnTileBlock b, vec2 uv, vec2 ddx, vec2 ddy) {
    return textureGrad(map, wn_block_map_uv(b, uv), wn_map_grad(ddx), wn_map_grad(ddy));
}
vec4 wn_texture_lod(sampler2D map, vec2 uv, float lod) {
    return textureLod(map, wn_map_uv(uv), lod);
}
#ifndef WN_NO_DERIVATIVES
vec4 wn_texture(sampler2D map, vec2 uv) {
    vec2 ddx = dFdx(uv);
    vec2 ddy = dFdy(uv);
    return textureGrad(map, wn_map_uv(uv), wn_map_grad(ddx), wn_map_grad(ddy));
}
#endif
// ---- Tile-aware chain sampler: seamless at every mip level (texelFetch through the mapping) ----
vec4 wn_chain_bilinear(sampler2D map, vec2 uv, int l) {
    int side = textureSize(map, l).y; // the height: V times as wide with V tile variants
    vec2 q = uv * float(side) - 0.5;
    vec2 b = floor(q);
    vec2 f = q - b;
    ivec2 i = ivec2(b);
    vec4 a = texelFetch(map, wn_level_texel(side, i), l);
    vec4 bx = texelFetch(map, wn_level_texel(side, i + ivec2(1, 0)), l);
    vec4 c = texelFetch(map, wn_level_texel(side, i + ivec2(0, 1)), l);
    vec4 d = texelFetch(map, wn_level_texel(side, i + ivec2(1, 1)), l);
    vec4 top = a + f.x * (bx - a);
    vec4 bottom = c + f.x * (d - c);
    return top + f.y * (bottom - top);
}
vec4 wn_chain_trilinear(sampler2D map, vec2 uv, float lod, float last) {
    float lc = clamp(lod, 0.0, last);
    float l0 = floor(lc);
    float w = lc - l0;
    vec4 a = wn_chain_bilinear(map, uv, int(l0));
    if (w == 0.0 || l0 + 1.0 > last) {
        return a;
    }
    return a + w * (wn_chain_bilinear(map, uv, int(l0) + 1) - a);
}
// `levels`: the chain's level count (GLSL ES 3.00 has no textureQueryLevels).
vec4 wn_texture_mips_grad(sampler2D map, int levels, vec2 uv, vec2 ddx, vec2 ddy) {
    vec4 fp = wn_footprint(ddx, ddy, float(textureSize(map, 0).y));
    int n = int(fp.x);
    vec4 sum = vec4(0.0);
    for (int i = 0; i < n; i++) {
        float s = (float(i) + 0.5) / fp.x - 0.5;
        sum += wn_chain_trilinear(map, uv + fp.zw * s, fp.y, float(levels) - 1.0);
    }
    return sum / fp.x;
}
#ifndef WN_NO_DERIVATIVES
vec4 wn_texture_mips(sampler2D map, int levels, vec2 uv) {
    return wn_texture_mips_grad(map, levels, uv, dFdx(uv), dFdy(uv));
}
#endif
";

const HLSL_SAMPLER: &str = "
// ---- Wang map sampler: the same call shape as tex.Sample(samp, uv) ----
float4 wn_sample_grad(Texture2D<float4> tex, SamplerState samp, float2 uv, float2 dx, float2 dy) {
    return tex.SampleGrad(samp, wn_map_uv(uv), wn_map_grad(dx), wn_map_grad(dy));
}
float4 wn_sample_grad_block(Texture2D<float4> tex, SamplerState samp, WnTileBlock b, float2 uv, float2 dx, float2 dy) {
    return tex.SampleGrad(samp, wn_block_map_uv(b, uv), wn_map_grad(dx), wn_map_grad(dy));
}
float4 wn_sample_level(Texture2D<float4> tex, SamplerState samp, float2 uv, float lod) {
    return tex.SampleLevel(samp, wn_map_uv(uv), lod);
}
float4 wn_sample(Texture2D<float4> tex, SamplerState samp, float2 uv) {
    return tex.SampleGrad(samp, wn_map_uv(uv), wn_map_grad(ddx(uv)), wn_map_grad(ddy(uv)));
}
// ---- Tile-aware chain sampler: seamless at every mip level (Load through the mapping) ----
float4 wn_chain_bilinear(Texture2D<float4> tex, float2 uv, int l) {
    uint w, h, n;
    tex.GetDimensions(uint(l), w, h, n);
    int side = int(h); // the height: V times as wide with V tile variants
    float2 q = uv * float(side) - 0.5;
    float2 b = floor(q);
    float2 f = q - b;
    int2 i = int2(b);
    float4 a = tex.Load(int3(wn_level_texel(side, i), l));
    float4 bx = tex.Load(int3(wn_level_texel(side, i + int2(1, 0)), l));
    float4 c = tex.Load(int3(wn_level_texel(side, i + int2(0, 1)), l));
    float4 d = tex.Load(int3(wn_level_texel(side, i + int2(1, 1)), l));
    float4 top = a + f.x * (bx - a);
    float4 bottom = c + f.x * (d - c);
    return top + f.y * (bottom - top);
}
float4 wn_chain_trilinear(Texture2D<float4> tex, float2 uv, float lod) {
    uint w, h, levels;
    tex.GetDimensions(0u, w, h, levels);
    float last = float(levels) - 1.0;
    float lc = clamp(lod, 0.0, last);
    float l0 = floor(lc);
    float t = lc - l0;
    float4 a = wn_chain_bilinear(tex, uv, int(l0));
    if (t == 0.0 || l0 + 1.0 > last) {
        return a;
    }
    return a + t * (wn_chain_bilinear(tex, uv, int(l0) + 1) - a);
}
float4 wn_sample_mips_grad(Texture2D<float4> tex, float2 uv, float2 dx, float2 dy) {
    uint w, h, levels;
    tex.GetDimensions(0u, w, h, levels);
    float4 fp = wn_footprint(dx, dy, float(h));
    int n = int(fp.x);
    float4 sum = float4(0.0, 0.0, 0.0, 0.0);
    for (int i = 0; i < n; i++) {
        float s = (float(i) + 0.5) / fp.x - 0.5;
        sum += wn_chain_trilinear(tex, uv + fp.zw * s, fp.y);
    }
    return sum / fp.x;
}
float4 wn_sample_mips(Texture2D<float4> tex, float2 uv) {
    return wn_sample_mips_grad(tex, uv, ddx(uv), ddy(uv));
}
";

const MSL_SAMPLER: &str = "
// ---- Wang map sampler: the same call shape as tex.sample(samp, uv) ----
float4 wn_sample_grad(metal::texture2d<float> tex, metal::sampler samp, metal::float2 uv, metal::float2 dx, metal::float2 dy) {
    return tex.sample(samp, wn_map_uv(uv), metal::gradient2d(wn_map_grad(dx), wn_map_grad(dy)));
}
float4 wn_sample_grad_block(metal::texture2d<float> tex, metal::sampler samp, WnTileBlock b, metal::float2 uv, metal::float2 dx, metal::float2 dy) {
    return tex.sample(samp, wn_block_map_uv(b, uv), metal::gradient2d(wn_map_grad(dx), wn_map_grad(dy)));
}
float4 wn_sample_level(metal::texture2d<float> tex, metal::sampler samp, metal::float2 uv, float lod) {
    return tex.sample(samp, wn_map_uv(uv), metal::level(lod));
}
float4 wn_sample(metal::texture2d<float> tex, metal::sampler samp, metal::float2 uv) {
    return tex.sample(samp, wn_map_uv(uv), metal::gradient2d(wn_map_grad(metal::dfdx(uv)), wn_map_grad(metal::dfdy(uv))));
}
// ---- Tile-aware chain sampler: seamless at every mip level (read through the mapping) ----
float4 wn_chain_bilinear(metal::texture2d<float> tex, metal::float2 uv, int l) {
    int side = int(tex.get_height(uint(l))); // the height: V times as wide with V tile variants
    metal::float2 q = uv * float(side) - 0.5;
    metal::float2 b = metal::floor(q);
    metal::float2 f = q - b;
    metal::int2 i = metal::int2(b);
    float4 a = tex.read(metal::uint2(wn_level_texel(side, i)), uint(l));
    float4 bx = tex.read(metal::uint2(wn_level_texel(side, i + metal::int2(1, 0))), uint(l));
    float4 c = tex.read(metal::uint2(wn_level_texel(side, i + metal::int2(0, 1))), uint(l));
    float4 d = tex.read(metal::uint2(wn_level_texel(side, i + metal::int2(1, 1))), uint(l));
    float4 top = a + f.x * (bx - a);
    float4 bottom = c + f.x * (d - c);
    return top + f.y * (bottom - top);
}
float4 wn_chain_trilinear(metal::texture2d<float> tex, metal::float2 uv, float lod) {
    float last = float(tex.get_num_mip_levels()) - 1.0;
    float lc = metal::clamp(lod, 0.0, last);
    float l0 = metal::floor(lc);
    float t = lc - l0;
    float4 a = wn_chain_bilinear(tex, uv, int(l0));
    if (t == 0.0 || l0 + 1.0 > last) {
        return a;
    }
    return a + t * (wn_chain_bilinear(tex, uv, int(l0) + 1) - a);
}
float4 wn_sample_mips_grad(metal::texture2d<float> tex, metal::float2 uv, metal::float2 dx, metal::float2 dy) {
    metal::float4 fp = wn_footprint(dx, dy, float(tex.get_height(0)));
    int n = int(fp.x);
    float4 sum = float4(0.0);
    for (int i = 0; i < n; i++) {
        float s = (float(i) + 0.5) / fp.x - 0.5;
        sum += wn_chain_trilinear(tex, uv + fp.zw * s, fp.y);
    }
    return sum / fp.x;
}
float4 wn_sample_mips(metal::texture2d<float> tex, metal::float2 uv) {
    return wn_sample_mips_grad(tex, uv, metal::dfdx(uv), metal::dfdy(uv));
}
";

const ENTRY: &str = "wn_export_entry";

/// What the include for the Wang plane of `spec` on `tiling` under `mapping` bakes in (what
/// `wangnoise shader` prints: `export(lang, &plane_options(..)?)`), for a caller that may add
/// to it ([`bake_solid`]). `source` says where the parameters came from (a comment).
pub fn plane_options(
    spec: &NoiseSpec,
    tiling: TilingSpec,
    mapping: &MappingParams,
    mapping_name: &str,
    source: &str,
    tables: Tables,
) -> Result<ExportOptions, String> {
    let program = plane_program(spec, tiling, mapping)?;
    let side = tiling.map_side() as u32;
    let band = tiling.band.unwrap_or(spec.noise.reach().min_band());
    let octaves = program.layers.len();
    let description = vec![
        format!("Specialised to {source}:"),
        format!(
            "  noise {}, seed {}, cell size {} px, {octaves} octave(s); {} tiles, K = {} colors, tile size S = {} px, band {band}, map {side} x {side} px",
            spec.noise.name(),
            spec.seed,
            spec.cell_size,
            tiling.kind,
            tiling.colors,
            tiling.tile_size,
        ),
        format!("  tile mapping {mapping_name}, seed {}", mapping.seed),
        "Every parameter is a constant in the code below; regenerate it for another noise, seed or mapping.".into(),
        "Sample the map image with Repeat addressing; plane uv is in map heights (uv = pixel / WN_MAP_SIDE; the map is WN_VARIANTS times as wide).".into(),
    ];
    let constants = vec![
        ("COLORS".to_string(), tiling.colors),
        ("TILE_SIZE".to_string(), tiling.tile_size),
        ("MAP_SIDE".to_string(), side),
        ("VARIANTS".to_string(), tiling.variants),
        ("CELL_SIZE".to_string(), spec.cell_size),
        ("SEED".to_string(), spec.seed),
        ("MAPPING_SEED".to_string(), mapping.seed),
    ];
    Ok(ExportOptions { program, tables, description, constants })
}

/// Bakes the Wang solid of a cube map into `opts` (issue 17): `WN_SOLID_*` constants for
/// `WnSolid` (K, the mapping's hash seed, cells per cube, the zone bounds, the mapping kind of
/// solid.wgsl, N and the table offset of perm:N) and the cube size `WN_SOLID_TILE` in voxels;
/// perm:N's three face tables are appended to the program's tables.
pub fn bake_solid(
    opts: &mut ExportOptions,
    tile: u32,
    cells: u32,
    zone: (u32, u32),
    spec: &wangnoise::tiling::MappingSpec,
    mapping: &wangnoise::tiling::CubeMapping,
) -> Result<(), String> {
    use wangnoise::tiling::MappingSpec;
    let kind = match spec {
        MappingSpec::Pcg => 0,
        MappingSpec::Md5 => 1,
        MappingSpec::Perm { .. } => 3,
        other => return Err(format!("invalid tile mapping '{other}': accepted for Wang cubes: pcg, md5, perm:N")),
    };
    let (n, tp) = match mapping.perm_tables() {
        Some(t) => {
            let tp = opts.program.tables.len() as u32;
            opts.program.tables.extend(t.iter().flatten());
            (t[0].len() as u32, tp)
        }
        None => (0, 0),
    };
    let constants = [
        ("SOLID_K", mapping.colors()),
        ("SOLID_SEED", mapping.hash_seed()),
        ("SOLID_CELLS", cells),
        ("SOLID_LO", zone.0),
        ("SOLID_HI", zone.1),
        ("SOLID_MAPPING", kind),
        ("SOLID_N", n),
        ("SOLID_TP", tp),
        ("SOLID_TILE", tile),
    ];
    opts.constants.extend(constants.iter().map(|(k, v)| (k.to_string(), *v)));
    opts.description.push(format!("The Wang solid of the cube map (cubes of {tile} voxels) under mapping {spec}:"));
    opts.description.push(
        "  WnSolid(WN_SOLID_K, WN_SOLID_SEED, i32(WN_SOLID_CELLS), i32(WN_SOLID_LO), i32(WN_SOLID_HI), WN_SOLID_MAPPING, WN_SOLID_N, WN_SOLID_TP)"
            .into(),
    );
    Ok(())
}

/// The Wang plane of `spec` on `tiling` under `mapping`, lowered for the GPU: what
/// [`plane_options`] specialises to, and whose `tables` its table texture holds.
pub fn plane_program(spec: &NoiseSpec, tiling: TilingSpec, mapping: &MappingParams) -> Result<GpuProgram, String> {
    lower(spec, &GpuAddressing::WangPlane(tiling), mapping).map_err(|e| e.to_string())
}

/// The include for `lang` with `opts` baked in.
pub fn export(lang: Lang, opts: &ExportOptions) -> Result<String, String> {
    let data = data_module(lang, opts);
    if lang == Lang::Wgsl {
        let body = format!("{data}\n{}", concat_for(LIBRARY.iter(), Uses::of(&opts.program)));
        validate_wgsl(&body)?;
        return Ok(format!("{}{body}", header(lang, opts)));
    }
    let mut src = format!("{data}\n{}", concat_for(library_without_textures(), Uses::of(&opts.program)));
    // GLSL needs an entry point to write anything; it is cut out again below. It reads the
    // tables, so that GLSL declares their texture (naga writes only the globals the entry point
    // uses).
    let reads = if matches!(opts.tables, Tables::Texture { .. }) && !opts.program.tables.is_empty() {
        "f32(wn_table(0u))"
    } else {
        "0.0"
    };
    let _ = write!(src, "\n@fragment\nfn {ENTRY}() -> @location(0) vec4<f32> {{\n    return vec4<f32>({reads});\n}}\n");
    let (module, info) = validate_wgsl(&src)?;
    let text = match lang {
        Lang::Glsl | Lang::GlslEs => {
            let version = if lang == Lang::Glsl {
                glsl::Version::Desktop(330)
            } else {
                glsl::Version::Embedded { version: 300, is_webgl: true }
            };
            let options = glsl::Options { version, writer_flags: glsl::WriterFlags::empty(), ..Default::default() };
            let pipeline = glsl::PipelineOptions {
                shader_stage: naga::ShaderStage::Fragment,
                entry_point: ENTRY.into(),
                multiview: None,
            };
            let mut out = String::new();
            let mut w = glsl::Writer::new(&mut out, &module, &info, &options, &pipeline, Default::default())
                .map_err(|e| format!("GLSL: {e}"))?;
            let reflection = w.write().map_err(|e| format!("GLSL: {e}"))?;
            let mut body = strip_glsl(&out)?;
            // naga names the table texture after its binding; the include calls it wn_tables.
            for name in reflection.texture_mapping.keys() {
                body = body.replace(name.as_str(), "wn_tables");
            }
            body + GLSL_SAMPLER
        }
        Lang::Hlsl => {
            let options = hlsl::Options {
                shader_model: hlsl::ShaderModel::V5_0,
                force_loop_bounding: false,
                ..Default::default()
            };
            let pipeline = hlsl::PipelineOptions { entry_point: None };
            let mut out = String::new();
            let mut w = hlsl::Writer::new(&mut out, &options, &pipeline);
            w.write(&module, &info, None).map_err(|e| format!("HLSL: {e}"))?;
            hlsl_plain_array(&strip_after(&out, &format!("float4 {ENTRY}("), "HLSL")?) + HLSL_SAMPLER
        }
        Lang::Msl => {
            let options = msl::Options { lang_version: (2, 0), force_loop_bounding: false, ..Default::default() };
            let pipeline = msl::PipelineOptions { entry_point: None, ..Default::default() };
            let (out, _) = msl::write_string(&module, &info, &options, &pipeline).map_err(|e| format!("MSL: {e}"))?;
            strip_msl(&out)? + MSL_SAMPLER
        }
        Lang::Wgsl => unreachable!(),
    };
    Ok(format!("{}{text}", header(lang, opts)))
}

/// Removes the `#version` and precision lines, the entry point's output and `main`.
fn strip_glsl(s: &str) -> Result<String, String> {
    let body = strip_after(s, "void main()", "GLSL")?;
    Ok(body
        .lines()
        .filter(|l| !l.starts_with("#version") && !l.starts_with("precision ") && !l.contains("_fs2p_location0"))
        .map(|l| format!("{l}\n"))
        .collect())
}

/// naga writes inline tables as `static const uint WN_TABLES[N] = ConstructarrayN_uint_(...)` with a
/// helper function of N arguments; an initializer list is plain HLSL that every front end
/// accepts (glslang's rejects the helper), so the helper goes.
fn hlsl_plain_array(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut helper: Option<String> = None;
    let mut skipping = false;
    for line in s.lines() {
        if line.starts_with("static const uint WN_TABLES[") {
            if let (Some(a), Some(b)) = (line.find("= Construct"), line.find('(')) {
                helper = Some(line[a + 2..b].to_string());
                let args = &line[b + 1..line.rfind(')').unwrap_or(line.len())];
                out.push_str(&format!("{} = {{ {args} }};\n", &line[..a - 1]));
                continue;
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    let Some(h) = helper else { return out };
    // Drop the helper's typedef and definition.
    let mut kept = String::with_capacity(out.len());
    for line in out.lines() {
        if line.starts_with(&format!("typedef uint ret_{h}[")) {
            continue;
        }
        if line.starts_with(&format!("ret_{h} {h}(")) {
            skipping = true;
            continue;
        }
        if skipping {
            if line == "}" {
                skipping = false;
            }
            continue;
        }
        kept.push_str(line);
        kept.push('\n');
    }
    kept
}

fn strip_msl(s: &str) -> Result<String, String> {
    // The entry point's output struct and function come last.
    let cut = s.find(&format!("struct {ENTRY}Output")).ok_or("MSL: entry point not found")?;
    Ok(s[..cut].trim_end().to_string() + "\n")
}

fn strip_after(s: &str, marker: &str, what: &str) -> Result<String, String> {
    let cut = s.rfind(marker).ok_or_else(|| format!("{what}: entry point not found"))?;
    Ok(s[..cut].trim_end().to_string() + "\n")
}

#[cfg(test)]
mod tests {
    use super::*;
    use wangnoise::field::{NoiseKind, NoiseSpec, TilingSpec};
    use wangnoise::tiling::MappingSpec;

    fn export_perlin(lang: Lang, tables: Tables) -> String {
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 0);
        let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
        let m = MappingParams::new(MappingSpec::Pcg, 2, 0);
        export(lang, &plane_options(&spec, t, &m, "pcg", "a test", tables).unwrap()).unwrap()
    }

    #[test]
    fn every_language_exports_without_its_entry_point() {
        for &name in Lang::NAMES {
            let lang = Lang::by_name(name).unwrap();
            for tables in [Tables::Texture { group: 0, binding: 3 }, Tables::Inline { private: false }] {
                let s = export_perlin(lang, tables);
                assert!(s.starts_with("// wangnoise shader library"), "{name}");
                assert!(!s.contains(ENTRY) || lang == Lang::Wgsl, "{name}: entry point left in");
                assert!(s.contains("wn_noise") && s.contains("wn_map_uv"), "{name}");
                assert!(!s.contains("#version"), "{name}");
                assert!(!s.contains("wn_u32"), "{name}: reads a blob");
                let textured = matches!(tables, Tables::Texture { .. });
                assert_eq!(s.contains("wn_tables"), textured, "{name} {tables:?}");
            }
        }
        assert!(Lang::by_name("cg").unwrap_err().contains("glsl-es"));
    }

    #[test]
    fn glsl_names_the_table_texture() {
        let s = export_perlin(Lang::GlslEs, Tables::Texture { group: 0, binding: 3 });
        assert!(s.contains("uniform highp usampler2D wn_tables;"), "{s}");
        assert!(!s.contains("_group_0_binding_3"));
    }
}
