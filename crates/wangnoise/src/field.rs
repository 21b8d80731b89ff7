//! What to render: a noise with its parameters, optionally summed over octaves (fBm or
//! turbulence), under one addressing. A [`Field`] is built once from a [`NoiseSpec`] and an
//! [`Addressing`] and then evaluated at points or filled into rows of pixels.
//!
//! Each octave `o` has cell size `w / lacunarity^o` and obeys the Wang rule at its own cell
//! size, so an fBm of Wang maps is itself a Wang map with the same layout.

use crate::address::MapColors;
use crate::address::{
    Address2, BatchKeys, Periodic, PlaneColors, Reach, TileBatch, Unbounded, Wang, WangMap, WangPlane,
};
use crate::error::{Error, Param, Result};
use crate::hash::{mix_seed, pcg3d};
use crate::noise::perlin::OLANO_MODULUS;
pub use crate::noise::Coordinate;
use crate::noise::{
    accumulate_octave, fill_rows_per_pixel, split_coord, GradientNoise, Gradients2, Grid, Noise2, Octave, PerlinTable,
};
use crate::noise::{
    worley, worley_search, BetterGradientNoise, Coords, GaborNoise, GaborParams, Points, WorleyMetric, WorleyNoise,
    WorleyOutput,
};
use crate::tiling::{CornerLayout, MappingSpec, Placement, TileKind, TileMapping, WeiLayout};
use serde::{Deserialize, Serialize};

/// A noise function and the parameters that shape its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum NoiseKind {
    /// Improved Perlin noise (Perlin 2002) with this permutation table; `gradients` is the 2D
    /// gradient set (3D noise always uses Perlin's cube set; isotropic where a description
    /// leaves it out).
    Perlin {
        /// Perlin's reference permutation or a seeded one.
        table: PerlinTable,
        /// The 2D gradient set.
        #[serde(default)]
        gradients: Gradients2,
    },
    /// Perlin noise with Kensler's xor hash (Kensler et al. 2008).
    PerlinXor {
        /// The 2D gradient set.
        #[serde(default)]
        gradients: Gradients2,
    },
    /// Improved Perlin noise with an arithmetic lattice hash and 16 gradients, no tables
    /// (`crate::hash::lattice_hash`): what a shader evaluates with nothing bound.
    PerlinHash,
    /// Olano's modified noise (Olano 2005), BBS hash with this modulus.
    Olano {
        /// The modulus `M` of the hash `t^2 mod M`, 2 to 65535: its period in lattice points.
        modulus: u32,
        /// The 2D gradient set.
        #[serde(default)]
        gradients: Gradients2,
    },
    /// Anisotropic Gabor noise (Lagae et al. 2009) with unit variance: kernel magnitude
    /// `magnitude` (K, default 1), bandwidth `a` per pixel (default `None`: derived from the
    /// cell size, which is the kernel radius; an explicit `a` must match it), frequency `f0`
    /// in cycles per pixel (0.0625), orientation `omega0` in radians (pi/4), mean `impulses`
    /// per kernel (64). `a` and `f0` are the first octave's; later octaves scale both with
    /// the cell size.
    Gabor {
        /// Kernel magnitude `K`.
        magnitude: f64,
        /// Bandwidth per pixel; `None` derives it from the cell size.
        a: Option<f64>,
        /// Frequency in cycles per pixel, 0 to 0.5.
        f0: f64,
        /// Orientation in radians.
        omega0: f64,
        /// Mean number of impulses per kernel area.
        impulses: f64,
    },
    /// Isotropic Gabor noise: as `Gabor`, with an orientation drawn per impulse.
    GaborIsotropic {
        /// Kernel magnitude `K`.
        magnitude: f64,
        /// Bandwidth per pixel; `None` derives it from the cell size.
        a: Option<f64>,
        /// Frequency in cycles per pixel, 0 to 0.5.
        f0: f64,
        /// Mean number of impulses per kernel area.
        impulses: f64,
    },
    /// Worley's cellular basis (Worley 1996), distances in cell units: `points` per cell
    /// (a Poisson mean if `poisson`, else the exact count; default Poisson, mean 2), `metric`
    /// (euclidean), `output` (f1).
    Worley {
        /// Feature points per cell: a Poisson mean, or the exact count.
        points: f64,
        /// Whether the count per cell is Poisson-distributed (else exactly `points`).
        poisson: bool,
        /// The distance metric.
        metric: WorleyMetric,
        /// Which distances make the value.
        output: WorleyOutput,
    },
    /// Better gradient noise (Kensler et al. 2008): xor hash, radius-2 kernel over 4x4 points.
    BetterGradient,
}

impl NoiseKind {
    /// The names accepted on the command line.
    pub const NAMES: &'static [&'static str] =
        &["perlin", "perlin-xor", "perlin-hash", "olano", "gabor", "gabor-isotropic", "worley", "better-gradient"];

    /// The kind with default parameters, by name.
    pub fn by_name(name: &str) -> Result<Self> {
        Ok(match name {
            "perlin" => NoiseKind::Perlin { table: PerlinTable::Seeded, gradients: Gradients2::Isotropic },
            "perlin-xor" => NoiseKind::PerlinXor { gradients: Gradients2::Isotropic },
            "perlin-hash" => NoiseKind::PerlinHash,
            "olano" => NoiseKind::Olano { modulus: OLANO_MODULUS, gradients: Gradients2::Isotropic },
            "gabor" | "gabor-isotropic" => {
                let d = GaborParams::default();
                if name == "gabor" {
                    NoiseKind::Gabor {
                        magnitude: d.magnitude,
                        a: d.a,
                        f0: d.f0,
                        omega0: d.omega0,
                        impulses: d.impulses,
                    }
                } else {
                    NoiseKind::GaborIsotropic { magnitude: d.magnitude, a: d.a, f0: d.f0, impulses: d.impulses }
                }
            }
            "worley" => NoiseKind::Worley {
                points: 2.0,
                poisson: true,
                metric: WorleyMetric::Euclidean,
                output: WorleyOutput::F1,
            },
            "better-gradient" => NoiseKind::BetterGradient,
            _ => {
                return Err(Error::invalid(
                    "noise",
                    format!("'{name}'"),
                    format!("accepted: {}", Self::NAMES.join(", ")),
                ))
            }
        })
    }

    /// The kind's name, one of [`NoiseKind::NAMES`].
    pub fn name(&self) -> &'static str {
        match self {
            NoiseKind::Perlin { .. } => "perlin",
            NoiseKind::PerlinXor { .. } => "perlin-xor",
            NoiseKind::PerlinHash => "perlin-hash",
            NoiseKind::Olano { .. } => "olano",
            NoiseKind::Gabor { .. } => "gabor",
            NoiseKind::GaborIsotropic { .. } => "gabor-isotropic",
            NoiseKind::Worley { .. } => "worley",
            NoiseKind::BetterGradient => "better-gradient",
        }
    }

    /// The Perlin family's noise of these parameters (2D and 3D share it), or `None`.
    pub fn gradient_noise(&self, seed: u32, key_extent: Option<u32>) -> Result<GradientNoise> {
        match *self {
            NoiseKind::Perlin { table, gradients } => GradientNoise::perlin(table, gradients, seed, key_extent),
            NoiseKind::PerlinXor { gradients } => GradientNoise::kensler_xor(gradients, seed, key_extent),
            NoiseKind::Olano { modulus, gradients } => GradientNoise::olano(gradients, seed, modulus, key_extent),
            NoiseKind::PerlinHash => Ok(GradientNoise::perlin_hash(seed)),
            _ => Err(Error::invalid("noise", self.name(), "not of the Perlin family")),
        }
    }

    /// How far the noise reaches across a tile edge: the smallest legal band.
    pub fn reach(&self) -> Reach {
        match self {
            NoiseKind::Perlin { .. }
            | NoiseKind::PerlinXor { .. }
            | NoiseKind::PerlinHash
            | NoiseKind::Olano { .. } => Reach::Lattice { rows: 0 },
            NoiseKind::Gabor { .. } | NoiseKind::GaborIsotropic { .. } => Reach::Cells { cells: 1 },
            NoiseKind::Worley { points, poisson, metric, .. } => {
                Reach::Cells { cells: worley_search::reach(*points, *poisson, *metric) }
            }
            NoiseKind::BetterGradient => Reach::Lattice { rows: 1 },
        }
    }

    /// The range the values are documented to lie in (PNG encodes it to [0, 1]). Gabor noise
    /// has unit variance and no hard bound: +-3 holds 99.7 % of its values. Worley: see
    /// [`worley::nominal_range`].
    pub fn nominal_range(&self) -> (f32, f32) {
        match *self {
            NoiseKind::Gabor { .. } | NoiseKind::GaborIsotropic { .. } => (-3.0, 3.0),
            NoiseKind::Worley { points, poisson, metric, output } => {
                worley::nominal_range(output, metric, points, poisson)
            }
            _ => (-1.0, 1.0),
        }
    }

    /// The noise of one octave: `cell` pixels per cell, `zoom` = the first octave's cell size
    /// divided by this one's.
    fn build(&self, seed: u32, key_extent: Option<u32>, cell: u32, zoom: u32) -> Result<AnyNoise> {
        let gabor = |magnitude, a, f0, omega0, impulses, isotropic| -> Result<AnyNoise> {
            let p = GaborParams { magnitude, a, f0, omega0, impulses, isotropic };
            Ok(AnyNoise::Gabor(GaborNoise::new(&p, seed, key_extent, cell, zoom)?))
        };
        Ok(match *self {
            NoiseKind::Perlin { .. }
            | NoiseKind::PerlinXor { .. }
            | NoiseKind::PerlinHash
            | NoiseKind::Olano { .. } => AnyNoise::Gradient(self.gradient_noise(seed, key_extent)?),
            NoiseKind::Gabor { magnitude, a, f0, omega0, impulses } => {
                gabor(magnitude, a, f0, omega0, impulses, false)?
            }
            NoiseKind::GaborIsotropic { magnitude, a, f0, impulses } => gabor(magnitude, a, f0, 0.0, impulses, true)?,
            NoiseKind::Worley { points, poisson, metric, output } => {
                AnyNoise::Worley(WorleyNoise::new(points, poisson, metric, output, seed)?)
            }
            NoiseKind::BetterGradient => AnyNoise::BetterGradient(BetterGradientNoise::new(seed, key_extent)?),
        })
    }
}

/// One concrete noise of any kind; dispatches to the generic implementations.
#[derive(Debug, Clone)]
pub enum AnyNoise {
    /// The Perlin family (Perlin, Perlin with xor hash, Olano).
    Gradient(GradientNoise),
    /// Gabor noise, anisotropic or isotropic.
    Gabor(GaborNoise),
    /// Worley's cellular noise.
    Worley(WorleyNoise),
    /// Kensler's better gradient noise.
    BetterGradient(BetterGradientNoise),
}

macro_rules! with_noise {
    ($any:expr, $n:ident => $body:expr) => {
        match $any {
            AnyNoise::Gradient($n) => $body,
            AnyNoise::Gabor($n) => $body,
            AnyNoise::Worley($n) => $body,
            AnyNoise::BetterGradient($n) => $body,
        }
    };
}

impl Noise2 for AnyNoise {
    fn reach(&self) -> Reach {
        with_noise!(self, n => n.reach())
    }
    #[inline]
    fn eval<A: Address2>(&self, addr: &A, cell: [i32; 2], frac: [f32; 2]) -> f32 {
        with_noise!(self, n => n.eval(addr, cell, frac))
    }
    fn fill_rows<A: Address2>(&self, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        with_noise!(self, n => n.fill_rows(addr, grid, y, out))
    }
    fn add_octave_rows<A: Address2>(
        &self,
        addr: &A,
        grid: &Grid,
        y: i64,
        out: &mut [f32],
        scratch: &mut [f32],
        step: Octave,
    ) {
        with_noise!(self, n => n.add_octave_rows(addr, grid, y, out, scratch, step))
    }
    fn eval_many<A: Address2>(&self, addr: &A, p: &Points, out: &mut [f32]) {
        with_noise!(self, n => n.eval_many(addr, p, out))
    }
    fn eval_coords<A: Address2, C: Coordinate>(
        &self,
        addr: &A,
        c: Coords<C>,
        points: &mut Points,
        out: &mut [f32],
    ) -> bool {
        with_noise!(self, n => n.eval_coords(addr, c, points, out))
    }
}

/// How octaves combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FractalMode {
    /// A single octave.
    None,
    /// Fractional Brownian motion: `sum gain^o * n_o / sum gain^o`.
    Fbm,
    /// Turbulence: `sum gain^o * |n_o| / sum gain^o`.
    Turbulence,
}

/// How many octaves a field sums and how they scale.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fractal {
    /// How the octaves combine.
    pub mode: FractalMode,
    /// The number of octaves, 1 to [`MAX_OCTAVES`] (1 is used when `mode` is `None`).
    pub octaves: u32,
    /// Integer, so every octave's cell size stays a whole number of pixels.
    /// Each octave's cell size is the previous one's divided by it, 2 to 16.
    pub lacunarity: u32,
    /// Each octave's amplitude is the previous one's times it, greater than 0, at most 4.
    pub gain: f32,
}

impl Default for Fractal {
    fn default() -> Self {
        Fractal { mode: FractalMode::None, octaves: 1, lacunarity: 2, gain: 0.5 }
    }
}

/// The most octaves a fractal may sum.
pub const MAX_OCTAVES: u32 = 16;

/// Everything that shapes the values of a noise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NoiseSpec {
    /// The noise function and its own parameters.
    pub noise: NoiseKind,
    /// Lattice spacing or grid cell of the first octave, in pixels.
    pub cell_size: u32,
    /// The seed; each octave derives its own ([`NoiseSpec::octave_seed`]).
    pub seed: u32,
    /// The octaves (one by default).
    pub fractal: Fractal,
}

impl NoiseSpec {
    /// One octave of `noise` with `cell_size`-pixel cells and this seed.
    pub fn new(noise: NoiseKind, cell_size: u32, seed: u32) -> Self {
        NoiseSpec { noise, cell_size, seed, fractal: Fractal::default() }
    }

    /// Cell size of every octave; refuses fractional ones.
    pub fn octave_cells(&self) -> Result<Vec<u32>> {
        let f = &self.fractal;
        if self.cell_size == 0 {
            return Err(Error::param(Param::CellSize, 0, "accepted: a whole number of pixels >= 1"));
        }
        let octaves = if f.mode == FractalMode::None { 1 } else { f.octaves };
        if !(1..=MAX_OCTAVES).contains(&octaves) {
            return Err(Error::param(Param::Octaves, octaves, format!("accepted: 1 to {MAX_OCTAVES}")));
        }
        if octaves > 1 && !(2..=16).contains(&f.lacunarity) {
            return Err(Error::param(Param::Lacunarity, f.lacunarity, "accepted: a whole number 2 to 16"));
        }
        if !(f.gain > 0.0 && f.gain <= 4.0) {
            return Err(Error::param(Param::Gain, f.gain, "accepted: greater than 0, at most 4"));
        }
        let mut cells = Vec::new();
        let mut w = self.cell_size as u64;
        for o in 0..octaves {
            if o > 0 {
                if w % f.lacunarity as u64 != 0 {
                    return Err(Error::param(
                        Param::Octaves,
                        octaves,
                        format!(
                            "octave {o} would have a cell size of {}/{} pixels, not a whole number; with cell size {} and lacunarity {} at most {} octaves fit",
                            w,
                            f.lacunarity,
                            self.cell_size,
                            f.lacunarity,
                            o
                        ),
                    ));
                }
                w /= f.lacunarity as u64;
            }
            cells.push(w as u32);
        }
        Ok(cells)
    }

    /// The seed octave `o`'s noise is built with: the user seed through [`mix_seed`] (so that no
    /// seed is special), each octave its own. The shader blob and 3D points take it from here.
    pub fn octave_seed(&self, o: u32) -> u32 {
        mix_seed(pcg3d([self.seed, o, 0x6f63_7476])[0] ^ self.seed)
    }
}

/// Colors, tile size and band of a Wang map or plane, and which tiles it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TilingSpec {
    /// Colors `K`, 2 to [`crate::tiling::MAX_COLORS`] (corner tiles: 2 or odd, at most 15): the
    /// map holds `K^4` tiles.
    pub colors: u32,
    /// Side of a tile in pixels; every octave's cell size must divide it.
    pub tile_size: u32,
    /// Band width in cells of each octave; `None` takes the noise's minimum.
    pub band: Option<u32>,
    /// Edge tiles (the default) or corner tiles.
    #[serde(default)]
    pub kind: TileKind,
    /// Tile variants `V` (1 to [`crate::tiling::MAX_VARIANTS`]): the map holds `V` copies of the
    /// tile set side by side along x, alike on their edges and corners, different inside.
    #[serde(default = "one_variant")]
    pub variants: u32,
}

fn one_variant() -> u32 {
    1
}

/// The command's defaults: 2 colors (16 tiles), tiles of 128 pixels, the noise's minimum band,
/// edge tiles.
impl Default for TilingSpec {
    fn default() -> Self {
        TilingSpec { colors: 2, tile_size: 128, band: None, kind: TileKind::Edge, variants: 1 }
    }
}

impl TilingSpec {
    /// Edge tiles of `colors` colors and `tile_size` pixels, the noise's minimum band.
    pub const fn edge(colors: u32, tile_size: u32) -> Self {
        TilingSpec { colors, tile_size, band: None, kind: TileKind::Edge, variants: 1 }
    }

    /// Wei's layout for this color count: the map's side in tiles (`K^2`) for either kind of
    /// tile, and the edge tiles' places. Refuses a color count the tile kind has no layout for.
    pub fn layout(&self) -> Result<WeiLayout> {
        let layout = WeiLayout::new(self.colors)?;
        crate::tiling::check_variants(self.variants)?;
        if self.kind == TileKind::Corner {
            CornerLayout::new(self.colors)?;
        }
        Ok(layout)
    }

    /// Where a mapping's tiles sit in the map, for this kind of tile.
    pub fn placement(&self) -> Result<Placement> {
        WeiLayout::new(self.colors)?;
        Placement::with_variants(self.kind, self.colors, self.variants)
    }
    /// Side of the map in pixels: `K^2 * S` (its height; with variants its width is
    /// [`TilingSpec::map_width`]).
    pub fn map_side(&self) -> u64 {
        self.colors as u64 * self.colors as u64 * self.tile_size as u64
    }
    /// Width of the map in pixels: `V K^2 S`, the variants' copies side by side.
    pub fn map_width(&self) -> u64 {
        self.variants.max(1) as u64 * self.map_side()
    }
}

/// Boundary handling of a field.
#[derive(Debug, Clone)]
pub enum Addressing {
    /// The plane without bounds or tiles (noise repeats only where its hash does).
    Unbounded,
    /// Repeats every `period` pixels (each octave's cell size must divide it).
    Periodic {
        /// The period in pixels.
        period: u32,
    },
    /// The `K^2 x K^2` tile map.
    WangMap(TilingSpec),
    /// The infinite plane laid by a tile mapping, evaluated directly.
    WangPlane(TilingSpec, TileMapping),
}

impl Addressing {
    /// The infinite plane of `tiling`'s tiles laid by `mapping` (seeded with `seed`): the color
    /// count is taken from the tiling, so it is given once.
    pub fn wang_plane(tiling: TilingSpec, mapping: &MappingSpec, seed: u32) -> Result<Self> {
        Ok(Addressing::WangPlane(tiling, TileMapping::new(mapping, tiling.colors, seed)?))
    }
}

/// An addressing by name, as the faces take it: `unbounded`, `periodic:P` (P pixels),
/// `wang-map`, `wang-plane`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AddressingName {
    /// `unbounded`: [`Addressing::Unbounded`].
    Unbounded,
    /// `periodic:P`: [`Addressing::Periodic`] with a period of `P` pixels.
    Periodic(u32),
    /// `wang-map`: [`Addressing::WangMap`].
    WangMap,
    /// `wang-plane`: [`Addressing::WangPlane`].
    WangPlane,
}

impl AddressingName {
    /// What the names accept, for messages.
    pub const HELP: &'static str = "accepted: unbounded, periodic:P (P a period in pixels), wang-map, wang-plane";

    /// Whether the addressing has tiles (a tiling applies).
    pub fn has_tiles(self) -> bool {
        matches!(self, AddressingName::WangMap | AddressingName::WangPlane)
    }

    /// Whether the addressing lays tiles on the plane (a tile mapping applies).
    pub fn has_mapping(self) -> bool {
        self == AddressingName::WangPlane
    }

    /// The 2D addressing, and the 3D one where it exists (no Wang cubes yet). `tiling` is used
    /// by the Wang addressings, `mapping` by the plane (it must be given there).
    pub fn build(
        self,
        tiling: TilingSpec,
        mapping: Option<TileMapping>,
    ) -> Result<(Addressing, Option<crate::solid::Addressing3>)> {
        use crate::solid::Addressing3;
        Ok(match self {
            AddressingName::Unbounded => (Addressing::Unbounded, Some(Addressing3::Unbounded)),
            AddressingName::Periodic(period) => {
                (Addressing::Periodic { period }, Some(Addressing3::Periodic { period }))
            }
            AddressingName::WangMap => (Addressing::WangMap(tiling), None),
            AddressingName::WangPlane => match mapping {
                Some(m) => (Addressing::WangPlane(tiling, m), None),
                None => return Err(Error::invalid("addressing", "wang-plane", "needs a tile mapping")),
            },
        })
    }
}

impl std::str::FromStr for AddressingName {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        Ok(match s {
            "unbounded" => AddressingName::Unbounded,
            "wang-map" => AddressingName::WangMap,
            "wang-plane" => AddressingName::WangPlane,
            _ => match s.strip_prefix("periodic:").map(str::parse::<u32>) {
                Some(Ok(p)) => AddressingName::Periodic(p),
                _ => return Err(Error::invalid("addressing", format!("'{s}'"), Self::HELP)),
            },
        })
    }
}

/// One addressing of any kind.
#[derive(Debug, Clone)]
pub(crate) enum AnyAddress {
    Unbounded(Unbounded),
    Periodic(Periodic),
    Map(WangMap),
    Plane(WangPlane),
}

macro_rules! with_address {
    ($any:expr, $a:ident => $body:expr) => {
        match $any {
            AnyAddress::Unbounded($a) => $body,
            AnyAddress::Periodic($a) => $body,
            AnyAddress::Map($a) => $body,
            AnyAddress::Plane($a) => $body,
        }
    };
}

impl Address2 for AnyAddress {
    #[inline]
    fn key(&self, i: i32, j: i32) -> [i32; 2] {
        with_address!(self, a => a.key(i, j))
    }
    fn for_each_key(&self, i0: i32, width: usize, j0: i32, height: usize, f: impl FnMut(usize, usize, [i32; 2])) {
        with_address!(self, a => a.for_each_key(i0, width, j0, height, f))
    }
    fn for_each_key_run(
        &self,
        i0: i32,
        width: usize,
        j0: i32,
        height: usize,
        f: impl FnMut(usize, usize, usize, [i32; 2]),
    ) {
        with_address!(self, a => a.for_each_key_run(i0, width, j0, height, f))
    }
    fn keys_around(&self, i: &[i32], j: &[i32], offsets: &[[i32; 2]], out: &mut BatchKeys) {
        with_address!(self, a => a.keys_around(i, j, offsets, out))
    }
    fn with_tiles(&self, i: &[i32], j: &[i32], offsets: &[[i32; 2]], f: impl FnOnce(TileBatch<'_>)) -> bool {
        with_address!(self, a => a.with_tiles(i, j, offsets, f))
    }
    fn key_extent(&self) -> Option<u32> {
        with_address!(self, a => a.key_extent())
    }
}

impl Addressing {
    /// The tiling of a Wang map or plane.
    pub fn tiling(&self) -> Option<&TilingSpec> {
        match self {
            Addressing::WangMap(t) | Addressing::WangPlane(t, _) => Some(t),
            _ => None,
        }
    }

    fn for_octave(&self, cell: u32, reach: Reach) -> Result<AnyAddress> {
        let cells_per = |t: &TilingSpec| -> Result<u32> {
            if t.tile_size == 0 || t.tile_size % cell != 0 {
                return Err(Error::invalid(
                    "tile size",
                    t.tile_size,
                    format!(
                        "a tile must hold a whole number of cells: {} is not a multiple of the cell size {cell}",
                        t.tile_size
                    ),
                ));
            }
            Ok(t.tile_size / cell)
        };
        Ok(match self {
            Addressing::Unbounded => AnyAddress::Unbounded(Unbounded),
            Addressing::Periodic { period } => {
                if *period == 0 || period % cell != 0 {
                    return Err(Error::invalid(
                        "period",
                        period,
                        format!("must be a positive multiple of every octave's cell size ({cell} pixels here)"),
                    ));
                }
                AnyAddress::Periodic(Periodic::new(period / cell)?)
            }
            Addressing::WangMap(t) => {
                let band = t.band.unwrap_or(reach.min_band());
                let colors = match t.kind {
                    TileKind::Edge => MapColors::new(t.layout()?),
                    TileKind::Corner => MapColors::corner_tiles(CornerLayout::new(t.colors)?)?,
                }
                .with_variants(t.variants)?;
                AnyAddress::Map(Wang::new(colors, cells_per(t)?, band, reach)?)
            }
            Addressing::WangPlane(t, mapping) => {
                if mapping.colors() != t.colors {
                    return Err(Error::invalid(
                        "tile mapping color count",
                        mapping.colors(),
                        format!("must equal the map's color count {}", t.colors),
                    ));
                }
                let band = t.band.unwrap_or(reach.min_band());
                let colors = match t.kind {
                    TileKind::Edge => PlaneColors::new(mapping.clone()),
                    TileKind::Corner => PlaneColors::corner_tiles(mapping.clone(), CornerLayout::new(t.colors)?)?,
                }
                .with_variants(t.variants)?;
                AnyAddress::Plane(Wang::new(colors, cells_per(t)?, band, reach)?)
            }
        })
    }
}

/// Which implementation fills pixels (the paper's §7.2 "default" and "optimized").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RenderPath {
    /// Addressing applied at every lattice lookup of every pixel.
    Default,
    /// Noise-specific precomputation on the regular grid (identical output).
    #[default]
    Optimized,
}

#[derive(Debug, Clone)]
struct Layer {
    noise: AnyNoise,
    addr: AnyAddress,
    cell: u32,
    amp: f32,
}

/// A noise (possibly fractal) under an addressing, ready to evaluate.
#[derive(Debug, Clone)]
pub struct Field {
    layers: Vec<Layer>,
    mode: FractalMode,
    norm: f32,
}

impl Field {
    /// The field of `spec` under `addressing`: checks the parameters and builds every octave's
    /// noise and addressing.
    pub fn new(spec: &NoiseSpec, addressing: &Addressing) -> Result<Self> {
        let cells = spec.octave_cells()?;
        let reach = spec.noise.reach();
        let mut layers = Vec::with_capacity(cells.len());
        let mut amp = 1.0f32;
        let mut total = 0.0f32;
        for (o, &cell) in cells.iter().enumerate() {
            if let (NoiseKind::Worley { points, poisson, metric, .. }, Some(t)) = (&spec.noise, addressing.tiling()) {
                worley_search::check_tile(*points, *poisson, *metric, t.tile_size, cell, t.band)?;
            }
            let addr = addressing.for_octave(cell, reach)?;
            let noise = spec.noise.build(spec.octave_seed(o as u32), addr.key_extent(), cell, cells[0] / cell)?;
            layers.push(Layer { noise, addr, cell, amp });
            total += amp;
            amp *= spec.fractal.gain;
        }
        let mode = if cells.len() == 1 && spec.fractal.mode == FractalMode::Fbm {
            FractalMode::None
        } else {
            spec.fractal.mode
        };
        Ok(Field { layers, mode, norm: 1.0 / total })
    }

    /// How octave `o` enters the sum: one definition of the order of operations for
    /// [`Field::sample`], [`Field::sample_many`] and [`Field::fill_rows`].
    fn octave(&self, o: usize) -> Octave {
        Octave {
            amp: self.layers[o].amp,
            abs: self.mode == FractalMode::Turbulence,
            first: o == 0,
            norm: (o == self.layers.len() - 1).then_some(self.norm),
        }
    }

    /// Whether the field is one layer whose octave step ([`Octave::apply`]) is `0 + 1 v`,
    /// times 1: its values are the noise's own, up to the sign of zero (`0 + -0` is `+0`).
    fn lone_layer(&self) -> bool {
        let step = self.octave(0);
        self.layers.len() == 1 && !step.abs && step.amp == 1.0 && step.norm.is_none_or(|n| n == 1.0)
    }

    /// Value at plane pixel coordinates `(x, y)` (pixel centres are at `+0.5`).
    pub fn sample(&self, x: f64, y: f64) -> f32 {
        let mut acc = 0.0f32;
        for (o, l) in self.layers.iter().enumerate() {
            let (cx, fx) = split_coord(x, l.cell as f64);
            let (cy, fy) = split_coord(y, l.cell as f64);
            acc = self.octave(o).apply(acc, l.noise.eval(&l.addr, [cx, cy], [fx, fy]));
        }
        acc
    }

    /// Values at many points: `out[i] = self.sample(xs[i], ys[i])`, bit for bit, on this thread
    /// (callers split large batches across threads; see `raster::sample_points`). Coordinates
    /// are f64 or f32 ([`Coordinate`]; f32 points as their exact f64 values).
    pub fn sample_many<C: Coordinate>(&self, xs: &[C], ys: &[C], out: &mut [f32]) -> Result<()> {
        self.sample_many_within(xs, ys, f64::INFINITY, out).map(|_| ())
    }

    /// [`Field::sample_many`], and whether every coordinate is within `±limit` (NaN is not;
    /// an infinite limit checks nothing and answers true). Where one is not, the values are
    /// unspecified (some may be unwritten).
    pub(crate) fn sample_many_within<C: Coordinate>(
        &self,
        xs: &[C],
        ys: &[C],
        limit: f64,
        out: &mut [f32],
    ) -> Result<bool> {
        if xs.len() != ys.len() || xs.len() != out.len() {
            return Err(Error::invalid(
                "point batch lengths",
                format!("x {}, y {}, out {}", xs.len(), ys.len(), out.len()),
                "x, y and output slices of equal length",
            ));
        }
        // Batches of points: split once per octave (in the noise's own pass where it has one),
        // evaluated together, summed in `sample`'s order (Octave::apply), so every value equals
        // `sample`'s bit for bit. The first octave checks the coordinates.
        const BATCH: usize = 256;
        let mut points = Points::default();
        let mut values = [0.0f32; BATCH];
        let (all_xs, all_ys) = (xs, ys);
        let single = self.lone_layer();
        for (b, ((out, xs), ys)) in out.chunks_mut(BATCH).zip(xs.chunks(BATCH)).zip(ys.chunks(BATCH)).enumerate() {
            // The next batch's coordinates, while this one computes (they come from memory).
            let next = ((b + 1) * BATCH).min(all_xs.len());
            let end = (next + BATCH).min(all_xs.len());
            crate::simd::prefetch(&all_xs[next..end]);
            crate::simd::prefetch(&all_ys[next..end]);
            if single {
                // The noise writes `out` itself; `+ 0.0` gives `sample`'s +0 for its -0.
                let l = &self.layers[0];
                let c = Coords { xs, ys, cell: l.cell as f64, limit };
                if !with_address!(&l.addr, a => l.noise.eval_coords(a, c, &mut points, out)) {
                    return Ok(false);
                }
                out.iter_mut().for_each(|v| *v += 0.0);
                continue;
            }
            for (o, l) in self.layers.iter().enumerate() {
                let values = &mut values[..out.len()];
                let limit = if o == 0 { limit } else { f64::INFINITY };
                let c = Coords { xs, ys, cell: l.cell as f64, limit };
                if !with_address!(&l.addr, a => l.noise.eval_coords(a, c, &mut points, values)) {
                    return Ok(false);
                }
                accumulate_octave(crate::simd::level(), out, values, self.octave(o));
            }
        }
        Ok(true)
    }

    /// Fill `out` with pixel rows `y..` of the grid whose first column is plane pixel `x0`.
    pub fn fill_rows(&self, x0: i64, width: usize, y: i64, out: &mut [f32], path: RenderPath) {
        let render = |l: &Layer, target: &mut [f32]| {
            let grid = Grid { x0, y0: y, width, cell: l.cell };
            with_address!(&l.addr, a => match path {
                RenderPath::Default => fill_rows_per_pixel(&l.noise, a, &grid, y, target),
                RenderPath::Optimized => l.noise.fill_rows(a, &grid, y, target),
            });
        };
        if self.lone_layer() {
            return render(&self.layers[0], out);
        }
        // One scratch block per thread, reused: a fresh one per call costs page faults.
        thread_local!(static SCRATCH: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) });
        SCRATCH.with_borrow_mut(|scratch| {
            scratch.resize(out.len(), 0.0);
            let scratch = &mut scratch[..out.len()];
            for (o, l) in self.layers.iter().enumerate() {
                let step = self.octave(o);
                let grid = Grid { x0, y0: y, width, cell: l.cell };
                with_address!(&l.addr, a => match path {
                    RenderPath::Default => {
                        fill_rows_per_pixel(&l.noise, a, &grid, y, scratch);
                        accumulate_octave(crate::simd::level(), out, scratch, step);
                    }
                    RenderPath::Optimized => l.noise.add_octave_rows(a, &grid, y, out, scratch, step),
                });
            }
        });
    }

    /// Cell sizes of the octaves, first to last.
    pub fn octave_cells(&self) -> Vec<u32> {
        self.layers.iter().map(|l| l.cell).collect()
    }

    /// The field as the numbers its evaluation reads, after every derivation from the
    /// parameters (octave cells, seeds, amplitudes, key zones, noise constants and tables).
    /// The shader library's parameter blob is written from this, so no face re-derives the
    /// core (docs/architecture.md).
    pub fn lowered(&self) -> LoweredField<'_> {
        LoweredField {
            mode: self.mode,
            norm: self.norm,
            layers: self
                .layers
                .iter()
                .map(|l| LoweredLayer { cell: l.cell, amp: l.amp, address: l.addr.lowered(), noise: &l.noise })
                .collect(),
        }
    }
}

/// A [`Field`] lowered to the numbers its evaluation reads ([`Field::lowered`]).
#[derive(Debug, Clone)]
pub struct LoweredField<'a> {
    /// How the layers combine; [`FractalMode::None`] for a single octave of fBm.
    pub mode: FractalMode,
    /// `1 / sum amp`.
    pub norm: f32,
    /// The octaves, first (largest cells) to last.
    pub layers: Vec<LoweredLayer<'a>>,
}

/// One octave of a [`LoweredField`].
#[derive(Debug, Clone)]
pub struct LoweredLayer<'a> {
    /// Cell size (lattice spacing) in pixels.
    pub cell: u32,
    /// Amplitude `gain^o`.
    pub amp: f32,
    /// The octave's addressing.
    pub address: LoweredAddress,
    /// The octave's noise, built with its own seed and key extent; its constants and tables
    /// are read through its accessors (`GradientNoise::gradient_table`,
    /// `GaborNoise::constants`, ...).
    pub noise: &'a AnyNoise,
}

/// An octave's addressing as numbers. (A Wang plane's tile mapping is the field's
/// [`Addressing::WangPlane`] mapping, the same for every octave.)
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoweredAddress {
    /// Keys are the cell indices.
    Unbounded,
    /// Keys wrap every `cells` cells.
    Periodic {
        /// The period in cells.
        cells: u32,
    },
    /// Wang map (`plane: false`) or Wang plane.
    Wang {
        /// A Wang plane (true) or a Wang map (false).
        plane: bool,
        /// Cells along a tile's side.
        cells_per_tile: u32,
        /// Key zones: local indices `< zone_lo` belong to the tile's own edge line, those
        /// `>= cells_per_tile - zone_hi` to the next one.
        zone_lo: u32,
        /// See `zone_lo`.
        zone_hi: u32,
        /// Edge colors per direction `K`.
        colors: u32,
        /// Corner tiles: corner zones keyed by their vertex color, edges by their corner pair.
        corner: bool,
    },
}

impl AnyAddress {
    fn lowered(&self) -> LoweredAddress {
        match self {
            AnyAddress::Unbounded(_) => LoweredAddress::Unbounded,
            AnyAddress::Periodic(p) => LoweredAddress::Periodic { cells: p.period() },
            AnyAddress::Map(w) => wang_lowered(w, false),
            AnyAddress::Plane(w) => wang_lowered(w, true),
        }
    }
}

fn wang_lowered<C: crate::address::EdgeColors>(w: &crate::address::Wang<C>, plane: bool) -> LoweredAddress {
    let (zone_lo, zone_hi) = w.zone_bounds();
    LoweredAddress::Wang {
        plane,
        cells_per_tile: w.cells_per_tile(),
        zone_lo,
        zone_hi,
        colors: w.colors().layout().colors(),
        corner: w.colors().corner_tiles(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_fractional_octaves() {
        let mut s = NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 16, 0);
        s.fractal = Fractal { mode: FractalMode::Fbm, octaves: 5, lacunarity: 2, gain: 0.5 };
        assert_eq!(s.octave_cells().unwrap(), vec![16, 8, 4, 2, 1]);
        s.fractal.octaves = 6;
        let e = s.octave_cells().unwrap_err().to_string();
        assert!(e.contains("octave 5") && e.contains("at most 5"), "{e}");
    }

    #[test]
    fn lowered_field_holds_what_the_evaluation_reads() {
        let mut s = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 3);
        s.fractal = Fractal { mode: FractalMode::Fbm, octaves: 3, lacunarity: 2, gain: 0.5 };
        let t = TilingSpec { colors: 3, tile_size: 64, band: Some(1), ..TilingSpec::default() };
        let f = Field::new(&s, &Addressing::WangMap(t)).unwrap();
        let l = f.lowered();
        assert_eq!(l.mode, FractalMode::Fbm);
        assert_eq!(l.norm, 1.0 / 1.75);
        assert_eq!(l.layers.iter().map(|l| (l.cell, l.amp)).collect::<Vec<_>>(), [(16, 1.0), (8, 0.5), (4, 0.25)]);
        // Perlin reads lattice points: the west/north zone is one wider than the band.
        let zones: Vec<LoweredAddress> = l.layers.iter().map(|l| l.address).collect();
        for (z, cells) in zones.iter().zip([4, 8, 16]) {
            let want = LoweredAddress::Wang {
                plane: false,
                cells_per_tile: cells,
                zone_lo: 2,
                zone_hi: 1,
                colors: 3,
                corner: false,
            };
            assert_eq!(*z, want);
        }
        // Each octave's noise is the CPU's own, with its own seed.
        for (o, layer) in l.layers.iter().enumerate() {
            let own = s.noise.build(s.octave_seed(o as u32), Some(9 * (64 / layer.cell)), layer.cell, 16 / layer.cell);
            match (layer.noise, own.unwrap()) {
                (AnyNoise::Gradient(a), AnyNoise::Gradient(b)) => {
                    assert_eq!(format!("{:?}", a.hash()), format!("{:?}", b.hash()))
                }
                other => panic!("not a gradient noise: {other:?}"),
            }
        }
        // A single octave of fBm is no fractal at all.
        s.fractal.octaves = 1;
        assert_eq!(Field::new(&s, &Addressing::Unbounded).unwrap().lowered().mode, FractalMode::None);
    }

    #[test]
    fn refuses_tiles_that_are_not_whole_cells() {
        let s = NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 12, 0);
        let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
        let e = Field::new(&s, &Addressing::WangMap(t)).unwrap_err().to_string();
        assert!(e.contains("tile size 128") && e.contains("12"), "{e}");
    }

    #[test]
    fn sample_many_equals_sample_bit_for_bit() {
        use crate::tiling::{MappingSpec, TileMapping};
        let mut rng = crate::hash::SplitMix64::new(11);
        let n = 700;
        // Points anywhere, some on cell and tile borders, some far out.
        let xs: Vec<f64> = (0..n)
            .map(|k| match k % 3 {
                0 => rng.below(4096) as f64 - 2048.0,
                1 => (rng.below(1 << 24) as f64 - 8e6) / 64.0,
                _ => rng.below(1 << 20) as f64 / 977.0 - 500.0,
            })
            .collect();
        let mut ys: Vec<f64> = (0..n).map(|_| (rng.below(1 << 24) as f64 - 8e6) / 256.0).collect();
        // Every fifth point a lattice corner of the first octave (cells of 16 px), where noises
        // give zeros of either sign; a single layer of amplitude 1 writes its noise straight
        // out, so this checks that it turns -0 into `sample`'s +0.
        let mut xs = xs;
        for k in (4..n).step_by(5) {
            (xs[k], ys[k]) = (16.0 * (rng.below(512) as f64 - 256.0), 16.0 * (rng.below(512) as f64 - 256.0));
        }
        let tiling = TilingSpec { colors: 3, tile_size: 96, band: None, ..TilingSpec::default() };
        let mapping = TileMapping::new(&MappingSpec::Md5, 3, 5).unwrap();
        for name in NoiseKind::NAMES {
            for mode in [FractalMode::None, FractalMode::Fbm, FractalMode::Turbulence] {
                let mut s = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 16, 4);
                s.fractal = Fractal { mode, octaves: 3, lacunarity: 2, gain: 0.5 };
                for addressing in [
                    Addressing::Unbounded,
                    Addressing::Periodic { period: 96 },
                    Addressing::WangMap(tiling),
                    Addressing::WangPlane(tiling, mapping.clone()),
                ] {
                    let f = Field::new(&s, &addressing).unwrap();
                    let mut got = vec![0.0; n];
                    f.sample_many(&xs, &ys, &mut got).unwrap();
                    for k in 0..n {
                        let want = f.sample(xs[k], ys[k]);
                        assert_eq!(
                            got[k].to_bits(),
                            want.to_bits(),
                            "{name} {mode:?} {addressing:?} at ({}, {})",
                            xs[k],
                            ys[k]
                        );
                    }
                }
            }
        }
        let f =
            Field::new(&NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 4), &Addressing::Unbounded).unwrap();
        let e = f.sample_many(&xs, &ys[..3], &mut vec![0.0; n]).unwrap_err().to_string();
        assert!(e.contains("x 700, y 3"), "{e}");
    }

    #[test]
    fn sample_equals_fill_rows_at_pixel_centres() {
        let mut s = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 8, 3);
        s.fractal = Fractal { mode: FractalMode::Turbulence, octaves: 3, lacunarity: 2, gain: 0.5 };
        let f = Field::new(&s, &Addressing::Unbounded).unwrap();
        let mut out = vec![0.0; 40 * 3];
        f.fill_rows(-13, 40, 5, &mut out, RenderPath::Optimized);
        for r in 0..3 {
            for c in 0..40 {
                let v = f.sample(-13.0 + c as f64 + 0.5, 5.0 + r as f64 + 0.5);
                assert!((v - out[r * 40 + c]).abs() < 1e-6);
            }
        }
    }
}
