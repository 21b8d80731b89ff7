//! `wangnoise cube-map` and `wangnoise volume`: the map of the complete Wang cube set with its
//! sidecar, and blocks of the infinite Wang solid, read from a cube map through a cube mapping
//! or evaluated directly (docs/usage.md, "Solid noise").

use crate::args::{refuse_given, LimitArgs, MappingArgs, NoiseArgs, MAPPING_FLAGS};
use crate::output::{check_finite, create_parent, refuse_inputs};
use crate::CliError;
use clap::builder::PossibleValuesParser;
use clap::Args;
use std::path::{Path, PathBuf};
use wangnoise::field::{AddressingName, NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::noise::worley3::reach3;
use wangnoise::solid::volume::{check_volume_memory, render_cube_map, render_volume, CubeSampler};
use wangnoise::solid::{reach3_of, Addressing3, Field3};
use wangnoise::tiling::CubeMapping;
use wangnoise_io::{CubeSidecar, ValueRange, Volume};

/// The cube set: colors, cube size, band (cubes are smaller than tiles by default: a cube of
/// 32 voxels holds as many as a tile of 181 pixels).
#[derive(Debug, Clone, Args)]
pub struct CubeTilingArgs {
    /// Face colors K (the map holds K^6 cubes in a K^2 x K^2 x K^2 grid).
    #[arg(long, default_value_t = 2)]
    pub colors: u32,
    /// Cube side in voxels (a multiple of the cell size).
    #[arg(long, default_value_t = 32)]
    pub tile_size: u32,
    /// Band width in cells along each face (default: the least the noise needs).
    #[arg(long)]
    pub band: Option<u32>,
}

impl CubeTilingArgs {
    fn spec(&self) -> Result<TilingSpec, CliError> {
        let t = TilingSpec { colors: self.colors, tile_size: self.tile_size, band: self.band, ..TilingSpec::default() };
        t.layout()?;
        if self.tile_size == 0 {
            return Err(CliError("invalid tile size 0 (--tile-size): accepted: at least 1 voxel".into()));
        }
        Ok(t)
    }
}

#[derive(Debug, Args)]
#[command(after_help = "Examples:
  wangnoise cube-map perlin --tile-size 16 --cell-size 4 -o cubes.npy   # 64^3 voxels + cubes.json
  wangnoise cube-map worley --tile-size 20 --cell-size 4 -o worley-cubes.npy
  wangnoise cube-map perlin --tile-size 16 --cell-size 4 -o cubes.ktx2  # a 3D texture for engines")]
pub struct CubeMapArgs {
    /// The noise: perlin, perlin-xor, perlin-hash, olano, better-gradient or worley (parameters: see "Noise
    /// parameters" below).
    #[arg(value_parser = PossibleValuesParser::new(NoiseKind::NAMES))]
    pub noise: String,
    #[command(flatten)]
    pub noise_args: NoiseArgs,
    #[command(flatten)]
    pub tiling: CubeTilingArgs,
    /// Output volume: .npy (float32 of shape (z, y, x)) or .ktx2 (a 3D R32_SFLOAT texture); the
    /// sidecar goes beside it as .json.
    #[arg(short, long, default_value = "cubes.npy")]
    pub output: PathBuf,
    #[command(flatten)]
    pub limit: LimitArgs,
}

#[derive(Debug, Args)]
#[command(after_help = "Examples:
  wangnoise volume perlin --tile-size 16 --cell-size 4 --cubes 4x4x2 -o solid.npy
  wangnoise cube-map perlin --tile-size 16 --cell-size 4 -o cubes.npy
  wangnoise volume --from cubes.json --cubes 4x4x2 --mapping md5 -o from-map.npy
  wangnoise volume perlin --addressing periodic:64 --tile-size 16 --cell-size 4 --cubes 8x8x1 -o periodic.npy")]
pub struct VolumeArgs {
    /// Noise to evaluate directly (perlin, perlin-xor, perlin-hash, olano, better-gradient, worley,
    /// gabor, gabor-isotropic); omit
    /// with --from.
    #[arg(value_parser = PossibleValuesParser::new(NoiseKind::NAMES))]
    pub noise: Option<String>,
    /// Read this cube map (its .json sidecar or its volume) instead of evaluating the noise.
    #[arg(long, conflicts_with = "noise")]
    pub from: Option<PathBuf>,
    /// wang-solid (the infinite solid laid by --mapping), wang-map (the cube map, a torus),
    /// unbounded, periodic:P (P voxels).
    #[arg(long, default_value = "wang-solid")]
    pub addressing: String,
    #[command(flatten)]
    pub noise_args: NoiseArgs,
    #[command(flatten)]
    pub tiling: CubeTilingArgs,
    /// Cube mapping: pcg, md5 or perm:N (bbs and stochastic have no 3D form).
    #[command(flatten)]
    pub mapping: MappingArgs,
    /// Block size in cubes, WxHxD.
    #[arg(long, default_value = "2x2x2")]
    pub cubes: String,
    /// Cube coordinates of the block's first cube, TX,TY,TZ (may be negative).
    #[arg(long, default_value = "0,0,0", allow_hyphen_values = true)]
    pub origin: String,
    /// Output volume: .npy (float32 of shape (z, y, x)) or .ktx2 (a 3D R32_SFLOAT texture).
    #[arg(short, long, default_value = "volume.npy")]
    pub output: PathBuf,
    #[command(flatten)]
    pub limit: LimitArgs,
}

/// Volumes are written as NPY or KTX2 (3D texture): refuse other outputs before any work.
fn check_volume_output(path: &Path) -> Result<(), CliError> {
    wangnoise_io::check_output(path)?;
    if wangnoise_io::check_volume_output(path).is_err() {
        return Err(CliError(format!(
            "output {}: {}; other formats hold planes",
            path.display(),
            wangnoise_io::VOLUME_FORMATS_HELP
        )));
    }
    Ok(())
}

/// The range the values are documented to lie in: the noise's own, Worley's `[0, R]` in 3D
/// (every distance is clamped at its 3D reach; the cell id in `[0, 1)`).
fn nominal_range3(spec: &NoiseSpec) -> Result<ValueRange, CliError> {
    let (lo, hi) = match spec.noise {
        NoiseKind::Worley { points, poisson, metric, output } => match output {
            wangnoise::noise::WorleyOutput::CellId => (0.0, 1.0),
            _ => (0.0, reach3(points, poisson, metric) as f64),
        },
        ref n => {
            let (lo, hi) = n.nominal_range();
            (lo as f64, hi as f64)
        }
    };
    Ok(ValueRange::new(lo, hi)?)
}

pub fn run_cube_map(a: &CubeMapArgs) -> Result<(), CliError> {
    let spec = a.noise_args.spec(&a.noise)?;
    reach3_of(&spec.noise)?;
    let tiling = a.tiling.spec()?;
    check_volume_output(&a.output)?;
    let side = tiling.map_side();
    check_volume_memory("a cube map", [side; 3], a.limit.bytes())?;
    let field = Field3::new(&spec, Addressing3::WangMap(tiling))?;
    let band = tiling.band.unwrap_or(reach3_of(&spec.noise)?.min_band());
    let data = render_cube_map(&field, &tiling);
    check_finite(&data, "the cube map")?;
    let range = nominal_range3(&spec)?;
    let noise = wangnoise_io::noise_json(&spec);
    let sidecar = CubeSidecar::new(noise, spec.seed, tiling.colors, tiling.tile_size, spec.cell_size, band, range)?;
    let volume = Volume::new([side as usize; 3], data)?;
    create_parent(&a.output)?;
    let json = wangnoise_io::write_cube_map(&a.output, &volume, &sidecar)?;
    say!("wrote {} and {}", a.output.display(), json.display())?;
    Ok(())
}

/// `--cubes WxHxD` and `--origin TX,TY,TZ`.
fn block(a: &VolumeArgs) -> Result<([u32; 3], [i32; 3]), CliError> {
    let bad_cubes =
        || CliError(format!("invalid --cubes '{}': expected WxHxD, three whole numbers >= 1, e.g. 4x4x2", a.cubes));
    let n: Vec<u32> =
        a.cubes.split('x').map(|s| s.trim().parse().map_err(|_| bad_cubes())).collect::<Result<_, _>>()?;
    let n: [u32; 3] = n.try_into().map_err(|_| bad_cubes())?;
    if n.contains(&0) {
        return Err(bad_cubes());
    }
    let bad_origin =
        || CliError(format!("invalid --origin '{}': expected TX,TY,TZ, three 32-bit integers, e.g. -4,2,0", a.origin));
    let o: Vec<i32> =
        a.origin.split(',').map(|s| s.trim().parse().map_err(|_| bad_origin())).collect::<Result<_, _>>()?;
    let o: [i32; 3] = o.try_into().map_err(|_| bad_origin())?;
    for k in 0..3 {
        if o[k] as i64 + n[k] as i64 - 1 > i32::MAX as i64 {
            return Err(CliError(format!(
                "invalid --origin '{}' with --cubes {}: the block's last cube is past {}, the largest 32-bit cube index",
                a.origin,
                a.cubes,
                i32::MAX
            )));
        }
    }
    Ok((n, o))
}

pub fn run_volume(a: &VolumeArgs) -> Result<(), CliError> {
    let (n, o) = block(a)?;
    check_volume_output(&a.output)?;
    let (data, size) = match (&a.from, &a.noise) {
        (Some(from), _) => {
            let mut given = a.noise_args.given_flags();
            if crate::args::given("addressing") {
                given.push("--addressing".into());
            }
            if !given.is_empty() {
                return Err(CliError(format!(
                    "--from {} reads a cube map: its noise, tiling and addressing are the map's (given: {})",
                    from.display(),
                    given.join(", ")
                )));
            }
            refuse_given(&["colors", "tile_size", "band"], "with --from (the cube map's own)")?;
            let (s, map) = wangnoise_io::read_cube_map(from, a.limit.bytes())?;
            refuse_inputs(&[&a.output], &[from, &from.with_file_name(&s.image)])?;
            let _ = spec_from_sidecar_cubes(&s, from)?;
            let t = s.tile_size as u64;
            let size = n.map(|c| c as u64 * t);
            check_volume_memory("a volume", size, a.limit.bytes())?;
            let tiling =
                TilingSpec { colors: s.colors, tile_size: s.tile_size, band: Some(s.band), ..TilingSpec::default() };
            let spec: wangnoise::MappingSpec = a.mapping.mapping.parse()?;
            let m = CubeMapping::new(&spec, s.colors, a.mapping.mapping_seed.unwrap_or(s.seed))?;
            let sampler = CubeSampler::new(&map.data, &tiling, &m)?;
            let size = size.map(|v| v as usize);
            (sampler.block(o.map(|v| v as i64 * t as i64), size), size)
        }
        (None, Some(noise)) => {
            let spec = a.noise_args.spec(noise)?;
            reach3_of(&spec.noise)?;
            let tiling = a.tiling.spec()?;
            let name = Addressing3::parse_volume_name(&a.addressing)?;
            if name != AddressingName::WangPlane {
                refuse_given(MAPPING_FLAGS, &format!("with --addressing {} (no cube mapping)", a.addressing))?;
            }
            let t = tiling.tile_size as u64;
            let size = n.map(|c| c as u64 * t);
            check_volume_memory("a volume", size, a.limit.bytes())?;
            let mapping: wangnoise::MappingSpec = a.mapping.mapping.parse()?;
            let seed = a.mapping.mapping_seed.unwrap_or(spec.seed);
            let addressing = Addressing3::for_name(name, tiling, Some((&mapping, seed)))?;
            let field = Field3::new(&spec, addressing)?;
            let size = size.map(|v| v as usize);
            (render_volume(&field, o.map(|v| v as i64 * t as i64), size), size)
        }
        (None, None) => return Err(CliError("volume needs a noise or --from CUBES.json".into())),
    };
    check_finite(&data, "the volume")?;
    create_parent(&a.output)?;
    wangnoise_io::write_volume(&a.output, &Volume::new(size, data)?)?;
    let [x, y, z] = size;
    say!("wrote {} ({x}x{y}x{z} voxels)", a.output.display())?;
    Ok(())
}

/// The noise a cube map's sidecar records (checked, for the record).
fn spec_from_sidecar_cubes(s: &CubeSidecar, path: &Path) -> Result<NoiseSpec, CliError> {
    wangnoise_io::spec_from_json(&s.noise, s.cell_size, s.seed)
        .map_err(|e| CliError(format!("{}: {e}", path.display())))
}
