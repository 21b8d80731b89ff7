//! Argument groups shared by the subcommands.

use clap::{Args, ValueEnum};
use wangnoise::field::{Fractal, FractalMode, NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::noise::PerlinTable;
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

/// The noise and every parameter that shapes its values.
#[derive(Debug, Clone, Args)]
pub struct NoiseArgs {
    /// Lattice spacing / grid cell of the first octave, in pixels.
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
    /// perlin: permutation table.
    #[arg(long, value_enum, default_value_t = TableArg::Seeded)]
    pub table: TableArg,
    /// olano: modulus of the Blum Blum Shub hash (2..=65535).
    #[arg(long)]
    pub modulus: Option<u32>,
}

impl NoiseArgs {
    pub fn spec(&self, name: &str) -> Result<NoiseSpec, CliError> {
        let mut kind = NoiseKind::by_name(name)?;
        match &mut kind {
            NoiseKind::Perlin { table } => {
                *table = match self.table {
                    TableArg::Seeded => PerlinTable::Seeded,
                    TableArg::Reference => PerlinTable::Reference,
                }
            }
            NoiseKind::Olano { modulus } => {
                if let Some(m) = self.modulus {
                    *modulus = m;
                }
            }
            _ => {}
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
        spec.octave_cells()?;
        Ok(spec)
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
