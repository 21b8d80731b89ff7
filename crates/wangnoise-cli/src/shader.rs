//! `wangnoise shader`: the shader library as one self-contained include for WGSL, GLSL,
//! GLSL ES, HLSL or MSL (translated by naga), with a map's constants baked in.

use crate::args::MappingArgs;
use crate::output::spec_from_sidecar;
use crate::CliError;
use clap::Args;
use std::path::PathBuf;
use wangnoise::field::{NoiseKind, NoiseSpec, TilingSpec};
use wangnoise_shaders::{export_plane, Lang, MappingParams};

#[derive(Debug, Args)]
#[command(after_help = "Examples:
  wangnoise shader --lang wgsl > wangnoise.wgsl                     # defaults of `generate perlin`
  wangnoise generate perlin --seed 7 -o maps/perlin.png              # a map whose constants to bake in
  wangnoise shader --lang hlsl --from maps/perlin.json -o wangnoise.hlsl
  wangnoise shader --lang glsl-es --from maps/perlin.json --mapping md5 -o wangnoise.glsl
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
    /// Write the include here instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

pub fn run(a: &ShaderArgs) -> Result<(), CliError> {
    let lang = Lang::by_name(&a.lang).map_err(CliError)?;
    if let Some(p) = &a.output {
        wangnoise_io::check_output(p)?;
    }
    let (spec, tiling, source) = match &a.from {
        Some(path) => {
            let s = wangnoise_io::read_sidecar(path)?;
            let spec = spec_from_sidecar(&s, path)?;
            let t = TilingSpec { colours: s.colors, tile_size: s.tile_size, band: Some(s.band) };
            let image = s.image.clone().unwrap_or_else(|| "the image beside it".into());
            (spec, t, format!("map {} (image {image})", path.display()))
        }
        None => (
            NoiseSpec::new(NoiseKind::by_name("perlin")?, 16, 0),
            TilingSpec { colours: 2, tile_size: 128, band: None },
            "the defaults of `wangnoise generate perlin`".to_string(),
        ),
    };
    let mapping_seed = a.mapping.mapping_seed.unwrap_or(spec.seed);
    let mapping = MappingParams::new(a.mapping.mapping.parse()?, tiling.colours, mapping_seed);
    let text = export_plane(lang, &spec, tiling, &mapping, &a.mapping.mapping, &source).map_err(CliError)?;
    match &a.output {
        Some(p) => {
            crate::output::create_parent(p)?;
            if let Some(from) = &a.from {
                crate::output::refuse_inputs(&[p], &[from])?;
            }
            wangnoise_io::write_text_atomic(p, &text)?;
            say!("wrote {} ({lang}, {} lines)", p.display(), text.lines().count())?;
        }
        None => crate::out::text(&text)?,
    }
    Ok(())
}
