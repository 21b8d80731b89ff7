//! Argument groups shared by the subcommands.
//!
//! The noise flags are generated from the core's parameter table
//! (`wangnoise::params::PARAMS`): one flag for each parameter, named by its `flag` (the
//! sidecar's key with dashes; Worley's `output` is `--worley-output` because `-o/--output`
//! names the output file), with its type, default and doc. Values are checked by the core, and
//! its refusals are shown with the flags' names ([`Flags`]).

use clap::builder::PossibleValuesParser;
use clap::parser::ValueSource;
use clap::{Arg, ArgAction, ArgMatches, Args, Command, FromArgMatches};
use std::sync::RwLock;
use wangnoise::field::{NoiseSpec, TilingSpec};
use wangnoise::params::{self, Given, ParamDef, ParamType, ParamValue, Spelling, PARAMS};
use wangnoise::tiling::{CornerLayout, MappingSpec, TileKind, TileMapping, WeiLayout};

use crate::CliError;

/// Help heading of the per-noise parameters.
const NOISE_PARAMS: &str = "Noise parameters (each applies to the noises named; refused for others)";

/// The CLI's spelling of a parameter: its flag.
pub struct Flags;

impl Spelling for Flags {
    fn name(&self, d: &ParamDef) -> String {
        format!("--{}", d.flag)
    }
}

/// The noise parameters given on the command line, by the table's keys; the others take the
/// core's defaults.
#[derive(Debug, Clone, Default)]
pub struct NoiseArgs {
    pub given: Given,
}

/// The clap id of a parameter's flag (prefixed: `points` and `output` are other arguments' ids).
fn id_of(d: &ParamDef) -> String {
    format!("noise.{}", d.key)
}

const FIXED_COUNT: &str = "noise.fixed_count";

/// The flag of one parameter, from its table entry.
fn flag_arg(d: &'static ParamDef) -> Arg {
    let help = match d.noises {
        [] if d.needs_fractal => format!("{}, with --fractal fbm or turbulence [default: {}]", d.doc, d.default_text()),
        [] => format!("{} [default: {}]", d.doc, d.default_text()),
        owners => format!("{}: {} [default: {}]", owners.join(", "), d.doc, d.default_text()),
    };
    let arg = Arg::new(id_of(d)).long(d.flag).value_name(d.value_name).help(help).action(ArgAction::Set);
    let arg = if d.noises.is_empty() { arg } else { arg.help_heading(NOISE_PARAMS) };
    match d.ty {
        ParamType::Bool => arg.value_parser(clap::value_parser!(bool)),
        ParamType::Int { .. } => arg.value_parser(clap::value_parser!(i64)).allow_negative_numbers(true),
        ParamType::Float | ParamType::OptionalFloat => {
            arg.value_parser(clap::value_parser!(f64)).allow_negative_numbers(true)
        }
        ParamType::Choice(names) => arg.value_parser(PossibleValuesParser::new(names)),
    }
}

impl Args for NoiseArgs {
    fn augment_args(cmd: Command) -> Command {
        let cmd = PARAMS.iter().fold(cmd, |cmd, d| cmd.arg(flag_arg(d)));
        cmd.arg(
            Arg::new(FIXED_COUNT)
                .long("fixed-count")
                .action(ArgAction::SetTrue)
                .conflicts_with("noise.poisson")
                .help("worley: the same as --poisson false")
                .help_heading(NOISE_PARAMS),
        )
    }

    fn augment_args_for_update(cmd: Command) -> Command {
        Self::augment_args(cmd)
    }
}

impl FromArgMatches for NoiseArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let mut given = Given::new();
        for d in PARAMS {
            let id = id_of(d);
            let v = match d.ty {
                ParamType::Bool => m.get_one::<bool>(&id).map(|b| ParamValue::Bool(*b)),
                ParamType::Int { .. } => m.get_one::<i64>(&id).map(|n| ParamValue::Int(*n)),
                ParamType::Float | ParamType::OptionalFloat => m.get_one::<f64>(&id).map(|x| ParamValue::Float(*x)),
                ParamType::Choice(_) => m.get_one::<String>(&id).map(|s| ParamValue::Text(s.clone())),
            };
            if let Some(v) = v {
                given.insert(d.key.to_string(), v);
            }
        }
        if m.get_flag(FIXED_COUNT) {
            given.insert("poisson".into(), ParamValue::Bool(false));
        }
        Ok(NoiseArgs { given })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl NoiseArgs {
    /// The flags of the noise parameters given, for refusals.
    pub fn given_flags(&self) -> Vec<String> {
        let mut flags: Vec<String> = PARAMS
            .iter()
            .filter(|d| self.given.contains_key(d.key) && !(d.key == "poisson" && given(FIXED_COUNT)))
            .map(|d| Flags.name(d))
            .collect();
        if given(FIXED_COUNT) {
            flags.push("--fixed-count".into());
        }
        flags
    }

    /// The noise spec of the noise named, with the flags given (checked by the core).
    pub fn spec(&self, name: &str) -> Result<NoiseSpec, CliError> {
        Ok(params::noise_spec(name, &self.given)?)
    }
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

/// Refuse the flags among `ids` that were given, saying why they would do nothing.
pub fn refuse_given(ids: &[&str], why: &str) -> Result<(), CliError> {
    let given: Vec<String> =
        ids.iter().filter(|id| given(id)).map(|id| format!("--{}", id.replace('_', "-"))).collect();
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

/// Ids of the tiling flags.
pub const TILING_FLAGS: &[&str] = &["colors", "tile_size", "band", "tiles_kind", "variants"];
/// Ids of the tile mapping flags.
pub const MAPPING_FLAGS: &[&str] = &["mapping", "mapping_seed"];

/// The Wang tile set: colors, tile size, band.
#[derive(Debug, Clone, Args)]
pub struct TilingArgs {
    /// Edge colors K (the map holds K^4 tiles in a K^2 x K^2 grid).
    #[arg(long, default_value_t = TilingSpec::default().colors)]
    pub colors: u32,
    /// Tile side in pixels (a multiple of the cell size).
    #[arg(long, default_value_t = TilingSpec::default().tile_size)]
    pub tile_size: u32,
    /// Band width in cells along each edge (default: the least the noise needs).
    #[arg(long)]
    pub band: Option<u32>,
    /// Tile kind: edge (colored edges, Wei's layout) or corner (colored corners: K = 2 or odd).
    #[arg(long, value_name = "KIND", default_value = "edge", value_parser = clap::builder::PossibleValuesParser::new(TileKind::NAMES))]
    pub tiles_kind: String,
    /// Tile variants V (1 to 64): the map holds V copies of the tile set side by side, alike on
    /// their edges and corners, different inside; the mapping picks one per tile.
    #[arg(long, default_value_t = 1)]
    pub variants: u32,
}

impl TilingArgs {
    pub fn spec(&self) -> Result<TilingSpec, CliError> {
        let kind = self.tiles_kind.parse().map_err(|e: wangnoise::Error| CliError(format!("{e} (--tiles-kind)")))?;
        let t = TilingSpec {
            colors: self.colors,
            tile_size: self.tile_size,
            band: self.band,
            kind,
            variants: self.variants,
        };
        WeiLayout::new(t.colors)?;
        wangnoise::tiling::check_variants(t.variants).map_err(|e| CliError(format!("{e} (--variants)")))?;
        if t.kind == TileKind::Corner {
            CornerLayout::new(t.colors).map_err(|e| CliError(format!("{e} (--colors with --tiles-kind corner)")))?;
        }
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
    #[arg(long, default_value_t = MappingSpec::default().to_string())]
    pub mapping: String,
    /// Seed of the tile mapping (default: the noise seed, or the map's seed with --from).
    #[arg(long)]
    pub mapping_seed: Option<u32>,
}

impl MappingArgs {
    pub fn build(&self, colors: u32, default_seed: u32) -> Result<(MappingSpec, TileMapping), CliError> {
        let spec: MappingSpec = self.mapping.parse()?;
        let m = TileMapping::new(&spec, colors, self.mapping_seed.unwrap_or(default_seed))?;
        Ok((spec, m))
    }
}

/// Memory guard.
#[derive(Debug, Clone, Args)]
pub struct LimitArgs {
    /// Refuse requests whose memory estimate exceeds this many MiB.
    #[arg(long, default_value_t = wangnoise::raster::DEFAULT_MEMORY_LIMIT >> 20)]
    pub max_memory_mib: u64,
}

impl LimitArgs {
    pub fn bytes(&self) -> u64 {
        self.max_memory_mib.saturating_mul(1 << 20)
    }
}
