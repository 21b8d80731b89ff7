//! Argument groups shared by the subcommands.
//!
//! Every parameter of every noise has a flag named as its field in the sidecar's `noise`
//! object (`--magnitude`, `--a`, `--f0`, `--omega0`, `--impulses`, `--points`, `--poisson`,
//! `--metric`), except Worley's `output`, which is `--worley-output` because `-o/--output`
//! names the output file. A flag given for a noise that does not have that parameter is
//! refused rather than ignored; values are checked by the library, and its messages are
//! reported with the flag's name.

use clap::builder::PossibleValuesParser;
use clap::parser::ValueSource;
use clap::{ArgMatches, Args, ValueEnum};
use std::sync::RwLock;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::noise::{Gradients2, PerlinTable, WorleyMetric, WorleyOutput};
use wangnoise::tiling::{MappingSpec, TileMapping};

use crate::CliError;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum FractalArg {
    None,
    Fbm,
    Turbulence,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum TableArg {
    /// A permutation drawn from the seed, as large as the key range needs.
    Seeded,
    /// Perlin's own 256-entry table (period 256; reproduces his reference implementation).
    Reference,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GradientsArg {
    /// 256 directions evenly spread, in a seeded order: no preferred direction.
    Isotropic,
    /// The z = 0 slice of Perlin's 12 cube-edge directions (10 of 16 along an axis: bars).
    Cube,
}

/// Help heading of the per-noise parameters.
const NOISE_PARAMS: &str = "Noise parameters (each applies to the noises named; refused for others)";

/// The noise and every parameter that shapes its values.
#[derive(Debug, Clone, Args)]
pub struct NoiseArgs {
    /// Lattice spacing / grid cell of the first octave, in pixels (gabor: the kernel radius;
    /// worley: the cell that holds --points feature points).
    #[arg(long, default_value_t = 16)]
    pub cell_size: u32,
    /// Seed of the noise (u32).
    #[arg(long, default_value_t = 0)]
    pub seed: u32,
    /// How octaves combine.
    #[arg(long, value_enum, default_value_t = FractalArg::None)]
    pub fractal: FractalArg,
    /// Number of octaves (with --fractal fbm or turbulence).
    #[arg(long, default_value_t = 4)]
    pub octaves: u32,
    /// Cell-size ratio between octaves (a whole number).
    #[arg(long, default_value_t = 2)]
    pub lacunarity: u32,
    /// Amplitude ratio between octaves.
    #[arg(long, default_value_t = 0.5)]
    pub gain: f32,
    /// perlin: permutation table [default: seeded].
    #[arg(long, value_enum, help_heading = NOISE_PARAMS)]
    pub table: Option<TableArg>,
    /// perlin, perlin-xor, olano: the 2D gradient set [default: isotropic; cube with
    /// --table reference, so that 2D reference noise is the z = 0 slice of Perlin's]. 3D points
    /// always use Perlin's cube set.
    #[arg(long, value_enum, help_heading = NOISE_PARAMS)]
    pub gradients: Option<GradientsArg>,
    /// olano: modulus M of the Blum Blum Shub hash x^2 mod M, 2..=65535, at least the key range
    /// [default: 59989 = 251 * 239].
    #[arg(long, help_heading = NOISE_PARAMS)]
    pub modulus: Option<u32>,
    /// gabor, gabor-isotropic: kernel magnitude K, > 0 [default: 1]. Values are normalised to
    /// unit variance, so K cancels out of them.
    #[arg(long, value_name = "K", allow_negative_numbers = true, help_heading = NOISE_PARAMS)]
    pub magnitude: Option<f64>,
    /// gabor, gabor-isotropic: bandwidth a per pixel [default: derived from the cell size,
    /// a = sqrt(-ln 0.05 / pi) / cell size, so that the kernel radius is the cell size]. An
    /// explicit a must give that radius (e.g. a = 0.0488 for --cell-size 20).
    #[arg(long = "a", value_name = "A", allow_negative_numbers = true, help_heading = NOISE_PARAMS)]
    pub a: Option<f64>,
    /// gabor, gabor-isotropic: frequency F0 in cycles per pixel, >= 0 [default: 0.0625].
    #[arg(long, value_name = "F0", allow_negative_numbers = true, help_heading = NOISE_PARAMS)]
    pub f0: Option<f64>,
    /// gabor: orientation omega0 in radians, any finite angle [default: pi/4 = 0.7853981633974483].
    #[arg(long, value_name = "RADIANS", allow_negative_numbers = true, help_heading = NOISE_PARAMS)]
    pub omega0: Option<f64>,
    /// gabor, gabor-isotropic: mean number of impulses per kernel area pi r^2, greater than 0,
    /// at most 1000 [default: 64].
    #[arg(long, value_name = "N", allow_negative_numbers = true, help_heading = NOISE_PARAMS)]
    pub impulses: Option<f64>,
    /// worley: feature points per cell, 0.01 to 64: the Poisson mean, or the
    /// exact (whole) count with --poisson false [default: 2].
    #[arg(long = "points", id = "worley_points", value_name = "N", allow_negative_numbers = true, help_heading = NOISE_PARAMS)]
    pub points: Option<f64>,
    /// worley: Poisson-distributed point counts (true) or exactly --points per cell (false)
    /// [default: true].
    #[arg(long, value_name = "BOOL", help_heading = NOISE_PARAMS)]
    pub poisson: Option<bool>,
    /// worley: the same as --poisson false.
    #[arg(long, conflicts_with = "poisson", help_heading = NOISE_PARAMS)]
    pub fixed_count: bool,
    /// worley: distance metric [default: euclidean].
    #[arg(long, value_parser = PossibleValuesParser::new(WorleyMetric::NAMES), help_heading = NOISE_PARAMS)]
    pub metric: Option<String>,
    /// worley: what the noise returns, the sidecar's "output": F1..F4 (distance to the n-th
    /// nearest feature point, in cell units), F2 - F1, or a hash of the nearest point in [0, 1)
    /// [default: f1].
    #[arg(long, value_parser = PossibleValuesParser::new(WorleyOutput::NAMES), help_heading = NOISE_PARAMS)]
    pub worley_output: Option<String>,
}

/// The running subcommand's parsed arguments, to tell given flags from defaults (replaced by
/// each [`crate::run`]).
static MATCHES: RwLock<Option<ArgMatches>> = RwLock::new(None);

pub fn remember_matches(m: Option<ArgMatches>) {
    *MATCHES.write().unwrap_or_else(|e| e.into_inner()) = m;
}

/// Whether the argument with this id was given on the command line (not left at its default).
pub fn given(id: &str) -> bool {
    MATCHES
        .read()
        .unwrap_or_else(|e| e.into_inner())
        .as_ref()
        .is_some_and(|m| m.ids().any(|i| i.as_str() == id) && m.value_source(id) == Some(ValueSource::CommandLine))
}

/// The flag of an argument id, for messages.
fn flag_name(id: &str) -> String {
    match id {
        "worley_points" => "--points".into(),
        "a" => "--a".into(),
        _ => format!("--{}", id.replace('_', "-")),
    }
}

/// Refuse the flags among `ids` that were given, saying why they would do nothing.
pub fn refuse_given(ids: &[&str], why: &str) -> Result<(), CliError> {
    let given: Vec<String> = ids.iter().filter(|id| given(id)).map(|id| flag_name(id)).collect();
    if given.is_empty() {
        return Ok(());
    }
    let verb = if given.len() == 1 { "has" } else { "have" };
    Err(CliError(format!(
        "{} {verb} no effect {why}; leave {} out",
        given.join(", "),
        if given.len() == 1 { "it" } else { "them" }
    )))
}

/// Ids of the flags that shape a noise's values (besides the per-noise parameters).
pub const NOISE_BASICS: &[&str] = &["cell_size", "seed", "fractal", "octaves", "lacunarity", "gain"];
/// Ids of the tiling flags.
pub const TILING_FLAGS: &[&str] = &["colors", "tile_size", "band"];
/// Ids of the tile mapping flags.
pub const MAPPING_FLAGS: &[&str] = &["mapping", "mapping_seed"];

/// The flag of a noise parameter and the noises that have it.
struct ParamFlag {
    flag: &'static str,
    noises: &'static [&'static str],
    given: bool,
}

const GABORS: &[&str] = &["gabor", "gabor-isotropic"];
const PERLIN_FAMILY: &[&str] = &["perlin", "perlin-xor", "olano"];

/// The flag that sets each parameter the core names (exhaustive: a new one must be named).
fn flag_of(p: wangnoise::Param) -> &'static str {
    use wangnoise::Param::*;
    match p {
        GaborMagnitude => "--magnitude",
        GaborBandwidth => "--a",
        GaborFrequency => "--f0",
        GaborOrientation => "--omega0",
        GaborImpulses => "--impulses",
        WorleyPoints => "--points",
        OlanoModulus => "--modulus",
        Octaves => "--octaves",
        Lacunarity => "--lacunarity",
        Gain => "--gain",
        CellSize => "--cell-size",
    }
}

/// A library error, with the flag that set the offending value where there is one.
pub fn with_flag(e: wangnoise::Error) -> CliError {
    match &e {
        wangnoise::Error::InvalidParameter { name, param: Some(p), value, accepted } => {
            CliError(format!("invalid {name} {value} ({}): {accepted}", flag_of(*p)))
        }
        _ => e.into(),
    }
}

impl NoiseArgs {
    fn param_flags(&self) -> Vec<ParamFlag> {
        let p = |flag, noises, given| ParamFlag { flag, noises, given };
        vec![
            p("--table", &["perlin"], self.table.is_some()),
            p("--gradients", PERLIN_FAMILY, self.gradients.is_some()),
            p("--modulus", &["olano"], self.modulus.is_some()),
            p("--magnitude", GABORS, self.magnitude.is_some()),
            p("--a", GABORS, self.a.is_some()),
            p("--f0", GABORS, self.f0.is_some()),
            p("--omega0", &["gabor"], self.omega0.is_some()),
            p("--impulses", GABORS, self.impulses.is_some()),
            p("--points", &["worley"], self.points.is_some()),
            p("--poisson", &["worley"], self.poisson.is_some()),
            p("--fixed-count", &["worley"], self.fixed_count),
            p("--metric", &["worley"], self.metric.is_some()),
            p("--worley-output", &["worley"], self.worley_output.is_some()),
        ]
    }

    /// The noise-parameter flags given on the command line.
    pub fn given_noise_flags(&self) -> Vec<&'static str> {
        self.param_flags().iter().filter(|f| f.given).map(|f| f.flag).collect()
    }

    pub fn spec(&self, name: &str) -> Result<NoiseSpec, CliError> {
        let mut kind = NoiseKind::by_name(name)?;
        for f in self.param_flags() {
            if f.given && !f.noises.contains(&name) {
                return Err(CliError(format!(
                    "{} is a parameter of {}, not of {name}; parameters of {name}: {}",
                    f.flag,
                    f.noises.join(", "),
                    params_of(name)
                )));
            }
        }
        let named_gradients = self.gradients.map(|g| match g {
            GradientsArg::Isotropic => Gradients2::Isotropic,
            GradientsArg::Cube => Gradients2::Cube,
        });
        match &mut kind {
            NoiseKind::Perlin { table, gradients } => {
                if let Some(t) = self.table {
                    *table = match t {
                        TableArg::Seeded => PerlinTable::Seeded,
                        TableArg::Reference => PerlinTable::Reference,
                    }
                }
                *gradients = named_gradients.unwrap_or(table.default_gradients());
            }
            NoiseKind::PerlinXor { gradients } => set(gradients, named_gradients),
            NoiseKind::Olano { modulus, gradients } => {
                if let Some(m) = self.modulus {
                    *modulus = m;
                }
                set(gradients, named_gradients);
            }
            NoiseKind::Gabor { magnitude, a, f0, omega0, impulses } => {
                set(magnitude, self.magnitude);
                *a = self.a.or(*a);
                set(f0, self.f0);
                set(omega0, self.omega0);
                set(impulses, self.impulses);
            }
            NoiseKind::GaborIsotropic { magnitude, a, f0, impulses } => {
                set(magnitude, self.magnitude);
                *a = self.a.or(*a);
                set(f0, self.f0);
                set(impulses, self.impulses);
            }
            NoiseKind::Worley { points, poisson, metric, output } => {
                set(points, self.points);
                set(poisson, self.poisson);
                if self.fixed_count {
                    *poisson = false;
                }
                if let Some(m) = &self.metric {
                    *metric = WorleyMetric::by_name(m)?;
                }
                if let Some(o) = &self.worley_output {
                    *output = WorleyOutput::by_name(o)?;
                }
            }
            NoiseKind::BetterGradient => {}
        }
        let mode = match self.fractal {
            FractalArg::None => FractalMode::None,
            FractalArg::Fbm => FractalMode::Fbm,
            FractalArg::Turbulence => FractalMode::Turbulence,
        };

        let mut spec = NoiseSpec::new(kind, self.cell_size, self.seed);
        spec.fractal = Fractal {
            mode,
            octaves: if mode == FractalMode::None { 1 } else { self.octaves },
            lacunarity: self.lacunarity,
            gain: self.gain,
        };
        // Builds the noise once without tiling (cheap), so bad parameter values are reported
        // with their flags before any tiling checks or work.
        Field::new(&spec, &Addressing::Unbounded).map_err(with_flag)?;
        // After the values' own checks, so a bad value gets the library's message.
        if mode == FractalMode::None {
            refuse_given(&["octaves", "lacunarity", "gain"], "without --fractal fbm or --fractal turbulence")?;
        }
        Ok(spec)
    }
}

fn set<T: Copy>(field: &mut T, v: Option<T>) {
    if let Some(v) = v {
        *field = v;
    }
}

/// The parameter flags a noise takes, for messages.
fn params_of(name: &str) -> &'static str {
    match name {
        "perlin" => "--gradients, --table",
        "perlin-xor" => "--gradients",
        "olano" => "--modulus, --gradients",
        "gabor" => "--magnitude, --a, --f0, --omega0, --impulses",
        "gabor-isotropic" => "--magnitude, --a, --f0, --impulses",
        "worley" => "--points, --poisson (or --fixed-count), --metric, --worley-output",
        _ => "none besides --cell-size, --seed and the fractal flags",
    }
}

/// The Wang tile set: colours, tile size, band.
#[derive(Debug, Clone, Args)]
pub struct TilingArgs {
    /// Edge colours K (the map holds K^4 tiles in a K^2 x K^2 grid).
    #[arg(long, default_value_t = 2)]
    pub colors: u32,
    /// Tile side in pixels (a multiple of the cell size).
    #[arg(long, default_value_t = 128)]
    pub tile_size: u32,
    /// Band width in cells along each edge (default: the least the noise needs).
    #[arg(long)]
    pub band: Option<u32>,
}

impl TilingArgs {
    pub fn spec(&self) -> Result<TilingSpec, CliError> {
        let t = TilingSpec { colours: self.colors, tile_size: self.tile_size, band: self.band };
        t.layout()?;
        if self.tile_size == 0 {
            return Err(CliError(
                "invalid tile size 0 (--tile-size): accepted: at least 1 pixel, a multiple of the cell size".into(),
            ));
        }
        Ok(t)
    }
}

/// A tile mapping of the plane.
#[derive(Debug, Clone, Args)]
pub struct MappingArgs {
    /// Tile mapping: pcg, md5, perm:N, bbs[:OFFSET:MODULUS], stochastic[:WxH].
    #[arg(long, default_value = "pcg")]
    pub mapping: String,
    /// Seed of the tile mapping (default: the noise seed, or the map's seed with --from).
    #[arg(long)]
    pub mapping_seed: Option<u32>,
}

impl MappingArgs {
    pub fn build(&self, colours: u32, default_seed: u32) -> Result<(MappingSpec, TileMapping), CliError> {
        let spec: MappingSpec = self.mapping.parse()?;
        let m = TileMapping::new(&spec, colours, self.mapping_seed.unwrap_or(default_seed))?;
        Ok((spec, m))
    }
}

/// Memory guard.
#[derive(Debug, Clone, Args)]
pub struct LimitArgs {
    /// Refuse requests whose memory estimate exceeds this many MiB.
    #[arg(long, default_value_t = 4096)]
    pub max_memory_mib: u64,
}

impl LimitArgs {
    pub fn bytes(&self) -> u64 {
        self.max_memory_mib.saturating_mul(1 << 20)
    }
}
