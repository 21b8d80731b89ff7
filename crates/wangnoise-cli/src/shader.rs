//! `wangnoise shader`: the shader library as one self-contained include for WGSL, GLSL,
//! GLSL ES, HLSL or MSL (translated by naga), specialised to one map's noise, fractal and tile
//! mapping (every parameter a constant), and the table texture it reads.

use crate::args::MappingArgs;
use crate::output::spec_from_sidecar;
use crate::CliError;
use clap::Args;
use std::path::PathBuf;
use wangnoise::address3::{CubeMapColors, Wang3};
use wangnoise::field::{NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::solid::reach3_of;
use wangnoise::tiling::{CubeLayout, CubeMapping, MappingSpec};
use wangnoise_shaders::specialise::table_texels;
use wangnoise_shaders::{bake_solid, export, plane_options, Lang, MappingParams, Tables, TABLE_WIDTH};

#[derive(Debug, Args)]
#[command(after_help = "Examples:
  wangnoise shader --lang wgsl > wangnoise.wgsl                     # defaults of `generate perlin`
  wangnoise generate perlin --seed 7 -o maps/perlin.png              # a map whose constants to bake in
  wangnoise shader --lang hlsl --from maps/perlin.json -o wangnoise.hlsl
  wangnoise shader --lang glsl-es --from maps/perlin.json --mapping md5 -o wangnoise.glsl --tables-out tables.npy
  wangnoise shader --lang wgsl --from maps/perlin.json --tables-binding 2:2 -o wangnoise.wgsl
  wangnoise shader --lang glsl-es --from maps/perlin.json --tables inline   # nothing to bind, slower to compile
  wangnoise cube-map perlin --tile-size 16 --cell-size 4 -o cubes.ktx2
  wangnoise shader --lang wgsl --cube-map cubes.json --mapping perm:8 -o solid.wgsl  # + WN_SOLID_*
See docs/shaders.md for engine snippets (Unity, Unreal, Godot, Bevy/wgpu, three.js).")]
pub struct ShaderArgs {
    /// Shading language: wgsl, glsl, glsl-es, hlsl, msl.
    #[arg(long, default_value = "wgsl")]
    pub lang: String,
    /// Bake in the constants of this map (its .json sidecar); default: the defaults of
    /// `wangnoise generate perlin`.
    #[arg(long)]
    pub from: Option<PathBuf>,
    #[command(flatten)]
    pub mapping: MappingArgs,
    /// Where the code reads its tables (permutations, gradients, mapping tables): `texture`, a
    /// bound R32Uint texture (--tables-out writes it); `inline`, constant arrays in the code
    /// (nothing to bind; slow to compile for the permutation noises).
    #[arg(long, default_value = "texture")]
    pub tables: String,
    /// GROUP:BINDING of the table texture (WGSL; HLSL's register space and slot).
    #[arg(long, default_value = "0:0")]
    pub tables_binding: String,
    /// Write the table texture's texels here, as a uint32 .npy array of rows x 1024.
    #[arg(long)]
    pub tables_out: Option<PathBuf>,
    /// Also bake in the Wang solid of this cube map (its .json sidecar, from `cube-map`):
    /// `WN_SOLID_*` constants for `WnSolid` under --mapping (pcg, md5 or perm:N; its tables join
    /// the others) and the cube size, for the 3D samplers of the cube map; the include's plane
    /// noise is the cube map's. Not with --from.
    #[arg(long, conflicts_with = "from")]
    pub cube_map: Option<PathBuf>,
    /// Write the include here instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// `--tables` and `--tables-binding` as a [`Tables`].
fn tables(a: &ShaderArgs) -> Result<Tables, CliError> {
    let binding = || -> Option<(u32, u32)> {
        let (g, b) = a.tables_binding.split_once(':')?;
        Some((g.parse().ok()?, b.parse().ok()?))
    };
    match a.tables.as_str() {
        "texture" => {
            let (group, binding) = binding().ok_or_else(|| {
                CliError(format!(
                    "--tables-binding '{}': expected GROUP:BINDING, two whole numbers such as 0:0",
                    a.tables_binding
                ))
            })?;
            Ok(Tables::Texture { group, binding })
        }
        "inline" => Ok(Tables::Inline { private: false }),
        other => Err(CliError(format!("--tables '{other}': accepted: texture, inline"))),
    }
}

pub fn run(a: &ShaderArgs) -> Result<(), CliError> {
    let lang = Lang::by_name(&a.lang).map_err(CliError)?;
    let tables = tables(a)?;
    for p in a.output.iter().chain(&a.tables_out) {
        wangnoise_io::check_output(p)?;
    }
    let cube = match &a.cube_map {
        Some(path) => {
            let (s, _) = wangnoise_io::read_cube_map(path, wangnoise_io::DEFAULT_READ_LIMIT)?;
            let spec = wangnoise_io::spec_from_json(&s.noise, s.cell_size, s.seed)
                .map_err(|e| CliError(format!("{}: {e}", path.display())))?;
            Some((s, spec, path))
        }
        None => None,
    };
    let (spec, tiling, source) = match (&a.from, &cube) {
        (_, Some((s, spec, path))) => {
            let t = TilingSpec { colors: s.colors, tile_size: s.tile_size, band: None, ..TilingSpec::default() };
            (spec.clone(), t, format!("cube map {} (volume {})", path.display(), s.image))
        }
        (Some(path), None) => {
            let s = wangnoise_io::read_sidecar(path)?;
            let spec = spec_from_sidecar(&s, path)?;
            let t = s.tiling();
            let image = s.image.clone().unwrap_or_else(|| "the image beside it".into());
            (spec, t, format!("map {} (image {image})", path.display()))
        }
        (None, None) => (
            NoiseSpec::new(NoiseKind::by_name("perlin")?, 16, 0),
            TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() },
            "the defaults of `wangnoise generate perlin`".to_string(),
        ),
    };
    let mapping_seed = a.mapping.mapping_seed.unwrap_or(spec.seed);
    let mapping_spec: MappingSpec = a.mapping.mapping.parse()?;
    let mapping = MappingParams::new(mapping_spec.clone(), tiling.colors, mapping_seed);
    let mut opts = plane_options(&spec, tiling, &mapping, &a.mapping.mapping, &source, tables).map_err(CliError)?;
    if let Some((s, spec, _)) = &cube {
        let cubes = CubeMapping::new(&mapping_spec, s.colors, mapping_seed)?;
        let cells = s.tile_size / s.cell_size;
        let layout = CubeLayout::new(s.colors)?;
        let w = Wang3::new(CubeMapColors::new(layout), cells, s.band, reach3_of(&spec.noise)?)?;
        bake_solid(&mut opts, s.tile_size, cells, w.zone_bounds(), &mapping_spec, &cubes).map_err(CliError)?;
    }
    let text = export(lang, &opts).map_err(CliError)?;
    if let Some(p) = &a.tables_out {
        let program = &opts.program;
        let (texels, rows) = table_texels(program);
        crate::output::create_parent(p)?;
        if let Some(from) = a.from.as_ref().or(a.cube_map.as_ref()) {
            crate::output::refuse_inputs(&[p], &[from])?;
        }
        wangnoise_io::write_bytes_atomic(p, &wangnoise_io::npy_u32(rows as usize, TABLE_WIDTH as usize, &texels))?;
        say!("wrote {} ({} table words, {rows} x {TABLE_WIDTH} uint32)", p.display(), program.tables.len())?;
    }
    match &a.output {
        Some(p) => {
            crate::output::create_parent(p)?;
            if let Some(from) = a.from.as_ref().or(a.cube_map.as_ref()) {
                crate::output::refuse_inputs(&[p], &[from])?;
            }
            wangnoise_io::write_text_atomic(p, &text)?;
            say!("wrote {} ({lang}, {} lines)", p.display(), text.lines().count())?;
        }
        None => crate::out::text(&text)?,
    }
    Ok(())
}
