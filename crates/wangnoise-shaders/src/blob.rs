//! The field lowered for the GPU ([`GpuProgram`]): the tile mapping, every octave's cell size,
//! amplitude, addressing and noise as the parameter structs of the WGSL library (`WnMapping`,
//! `WnAddr`, `WnPermHash`, `WnGabor`, ...), and one store of tables (permutations, gradients,
//! mapping tables) the structs point into. It is read from the CPU field's lowered form
//! (`Field::lowered`: octave cells and amplitudes, key zones, every noise's constants and tables,
//! read from the CPU's own instances), so the GPU evaluates exactly the CPU's function and
//! nothing is derived twice.
//!
//! Two writers print it: [`GpuProgram::blob`], the runner's parameter blob of `u32` words
//! (layout at the top of `shaders/interpret.wgsl`), and `crate::specialise`, a WGSL data module
//! with every parameter a constant.

use wangnoise::field::{Addressing, AnyNoise, Field, FractalMode, LoweredAddress, LoweredField, NoiseSpec, TilingSpec};
use wangnoise::noise::{GradientNoise, LatticeHash, WorleyMetric, WorleyOutput};
use wangnoise::tiling::{CornerLayout, MappingSpec, TileKind, TileMapping};
use wangnoise::{Error, Result};

/// The tags the shader library dispatches on, each named once here with the WGSL constant
/// that must hold the same value (checked by `tests::tags_match_the_wgsl_constants`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Tag {
    NoisePerlin = 0,
    NoisePerlinXor = 1,
    NoiseOlano = 2,
    NoiseGabor = 3,
    NoiseWorley = 4,
    NoiseBetterGradient = 5,
    NoisePerlinHash = 6,
    AddrUnbounded = 100,
    AddrPeriodic = 101,
    AddrWangMap = 102,
    AddrWangPlane = 103,
    MappingPcg = 200,
    MappingMd5 = 201,
    MappingPerm = 202,
    MappingBbs = 203,
    MappingStochastic = 204,
}

impl Tag {
    /// Every tag with its WGSL constant.
    #[cfg(test)]
    pub(crate) const ALL: [(Tag, &'static str); 16] = [
        (Tag::NoisePerlin, "WN_NOISE_PERLIN"),
        (Tag::NoisePerlinXor, "WN_NOISE_PERLIN_XOR"),
        (Tag::NoiseOlano, "WN_NOISE_OLANO"),
        (Tag::NoiseGabor, "WN_NOISE_GABOR"),
        (Tag::NoiseWorley, "WN_NOISE_WORLEY"),
        (Tag::NoiseBetterGradient, "WN_NOISE_BETTER_GRADIENT"),
        (Tag::NoisePerlinHash, "WN_NOISE_PERLIN_HASH"),
        (Tag::AddrUnbounded, "WN_ADDR_UNBOUNDED"),
        (Tag::AddrPeriodic, "WN_ADDR_PERIODIC"),
        (Tag::AddrWangMap, "WN_ADDR_WANG_MAP"),
        (Tag::AddrWangPlane, "WN_ADDR_WANG_PLANE"),
        (Tag::MappingPcg, "WN_MAPPING_PCG"),
        (Tag::MappingMd5, "WN_MAPPING_MD5"),
        (Tag::MappingPerm, "WN_MAPPING_PERM"),
        (Tag::MappingBbs, "WN_MAPPING_BBS"),
        (Tag::MappingStochastic, "WN_MAPPING_STOCHASTIC"),
    ];

    /// The word the blob holds: the tag within its group (the hundreds only keep groups apart).
    fn word(self) -> u32 {
        self as u32 % 100
    }

    /// The WGSL function a specialised shader calls for this noise (with its parameter struct,
    /// an addressing, a cell and an offset) or tile mapping (with a `WnMapping`, tx, ty, axis).
    pub fn function(self) -> &'static str {
        match self {
            Tag::NoisePerlin => "wn_perlin_perm",
            Tag::NoisePerlinXor => "wn_perlin_xor",
            Tag::NoiseOlano => "wn_olano",
            Tag::NoiseGabor => "wn_gabor",
            Tag::NoiseWorley => "wn_worley",
            Tag::NoiseBetterGradient => "wn_better_gradient",
            Tag::NoisePerlinHash => "wn_perlin_hash",
            Tag::MappingPcg => "wn_edge_pcg",
            Tag::MappingMd5 => "wn_edge_md5",
            Tag::MappingPerm => "wn_edge_perm",
            Tag::MappingBbs => "wn_edge_bbs",
            Tag::MappingStochastic => "wn_edge_stochastic",
            Tag::AddrUnbounded | Tag::AddrPeriodic | Tag::AddrWangMap | Tag::AddrWangPlane => "wn_key",
        }
    }
}

/// The tile mapping of the plane: what `TileMapping::new` is built from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MappingParams {
    pub spec: MappingSpec,
    pub colors: u32,
    pub seed: u32,
}

impl MappingParams {
    pub fn new(spec: MappingSpec, colors: u32, seed: u32) -> Self {
        MappingParams { spec, colors, seed }
    }
    /// The CPU's mapping.
    pub fn build(&self) -> Result<TileMapping> {
        TileMapping::new(&self.spec, self.colors, self.seed)
    }
}

/// Boundary handling of a field on the GPU (the CPU's [`Addressing`], with the plane's mapping
/// given separately as [`MappingParams`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GpuAddressing {
    Unbounded,
    Periodic { period: u32 },
    WangMap(TilingSpec),
    WangPlane(TilingSpec),
}

impl GpuAddressing {
    /// The CPU's addressing for the same field.
    pub fn cpu(&self, mapping: &TileMapping) -> Addressing {
        match *self {
            GpuAddressing::Unbounded => Addressing::Unbounded,
            GpuAddressing::Periodic { period } => Addressing::Periodic { period },
            GpuAddressing::WangMap(t) => Addressing::WangMap(t),
            GpuAddressing::WangPlane(t) => Addressing::WangPlane(t, mapping.clone()),
        }
    }
    fn tiling(&self) -> Option<TilingSpec> {
        match *self {
            GpuAddressing::WangMap(t) | GpuAddressing::WangPlane(t) => Some(t),
            _ => None,
        }
    }
}

/// One field of a WGSL parameter struct.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Word {
    U(u32),
    I(i32),
    F(f32),
}

impl Word {
    /// The blob's word: the value's bits.
    pub fn bits(self) -> u32 {
        match self {
            Word::U(v) => v,
            Word::I(v) => v as u32,
            Word::F(v) => v.to_bits(),
        }
    }
    /// The WGSL type of the field.
    pub fn wgsl_type(self) -> &'static str {
        match self {
            Word::U(_) => "u32",
            Word::I(_) => "i32",
            Word::F(_) => "f32",
        }
    }
}

/// A value of a WGSL parameter struct: its name and fields in declaration order.
#[derive(Debug, Clone, PartialEq)]
pub struct GpuStruct {
    pub name: &'static str,
    pub fields: Vec<(&'static str, Word)>,
}

impl GpuStruct {
    fn new(name: &'static str, fields: Vec<(&'static str, Word)>) -> GpuStruct {
        GpuStruct { name, fields }
    }
}

/// A noise or tile mapping: what it is (the function a specialised shader calls) and its
/// parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GpuPart {
    pub tag: Tag,
    pub params: GpuStruct,
}

/// One octave.
#[derive(Debug, Clone, PartialEq)]
pub struct GpuLayer {
    /// Cell size (lattice spacing) in pixels.
    pub cell: u32,
    pub amp: f32,
    /// A `WnAddr`.
    pub address: GpuStruct,
    pub noise: GpuPart,
}

/// A field and the plane's tile mapping, lowered for the GPU (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GpuProgram {
    /// K, colors per edge.
    pub colors: u32,
    /// S, tile size in pixels (0 without Wang addressing).
    pub tile_size: u32,
    pub mapping: GpuPart,
    /// The plane's tiling as a `WnAddr` of kind Wang plane (its K, tile kind and corner
    /// layout): what the map samplers place tiles by (`wn_plane_layout`, `wn_addr_map_tile`).
    pub layout: GpuStruct,
    /// 0 none, 1 fBm, 2 turbulence.
    pub mode: u32,
    /// `1 / sum amp`.
    pub norm: f32,
    pub layers: Vec<GpuLayer>,
    /// Every table, at the offsets the structs hold (read through `wn_table(i)`).
    pub tables: Vec<u32>,
}

/// Where the blob's tables start (`WN_TABLE_BASE` of interpret.wgsl).
const TABLE_BASE: u32 = 4;

impl GpuProgram {
    /// The runner's parameter blob (layout: shaders/interpret.wgsl).
    pub fn blob(&self) -> Vec<u32> {
        let mut w = vec![0u32; TABLE_BASE as usize];
        w[2] = self.colors;
        w[3] = self.tile_size;
        w.extend_from_slice(&self.tables);
        w[1] = w.len() as u32;
        w.extend(self.mapping.params.fields.iter().map(|f| f.1.bits()));
        w.extend(self.layout.fields.iter().map(|f| f.1.bits()));
        let mut layers = Vec::new();
        for l in &self.layers {
            layers.push(w.len() as u32);
            w.push(l.cell);
            w.push(l.amp.to_bits());
            w.extend(l.address.fields.iter().map(|f| f.1.bits()));
            w.push(l.noise.tag.word());
            w.extend(l.noise.params.fields.iter().map(|f| f.1.bits()));
        }
        w[0] = w.len() as u32;
        w.push(layers.len() as u32);
        w.push(self.mode);
        w.push(self.norm.to_bits());
        w.extend(layers);
        w
    }
}

/// The table store being written.
struct Tables(Vec<u32>);

impl Tables {
    /// Appends a table and returns its offset.
    fn add(&mut self, t: &[u32]) -> Word {
        let at = self.0.len() as u32;
        self.0.extend_from_slice(t);
        Word::U(at)
    }
}

/// The blob for `spec` under `addressing`, with `mapping` as the plane's tile mapping (used by
/// Wang-plane addressing and by map sampling). Refuses what the CPU refuses, with its errors.
pub fn build_blob(spec: &NoiseSpec, addressing: &GpuAddressing, mapping: &MappingParams) -> Result<Vec<u32>> {
    Ok(lower(spec, addressing, mapping)?.blob())
}

/// `spec` under `addressing`, with `mapping` as the plane's tile mapping, lowered for the GPU.
/// Refuses what the CPU refuses, with its errors.
pub fn lower(spec: &NoiseSpec, addressing: &GpuAddressing, mapping: &MappingParams) -> Result<GpuProgram> {
    let cpu_mapping = mapping.build()?;
    if let Some(t) = addressing.tiling() {
        if t.colors != mapping.colors {
            return Err(Error::invalid(
                "tile mapping color count",
                mapping.colors,
                format!("must equal the map's color count {}", t.colors),
            ));
        }
    }
    // The CPU's own field: its validation refuses what the CPU refuses, and its lowered form
    // holds every number the shaders read.
    let field = Field::new(spec, &addressing.cpu(&cpu_mapping))?;
    let lowered = field.lowered();
    let mut tables = Tables(Vec::new());
    let tile_size = addressing.tiling().map(|t| t.tile_size).unwrap_or(0);
    let mapping_part = lower_mapping(&mut tables, mapping, &cpu_mapping);
    // One corner layout serves every octave (all have the same K).
    let corners = match addressing.tiling() {
        Some(t) if t.kind == TileKind::Corner => tables.add(&CornerLayout::new(t.colors)?.table()),
        _ => Word::U(0),
    };
    let kind = addressing.tiling().map(|t| t.kind).unwrap_or_default();
    let variants = addressing.tiling().map_or(1, |t| t.variants);
    let layout = lower_address(
        LoweredAddress::Wang {
            plane: true,
            cells_per_tile: 0,
            zone_lo: 0,
            zone_hi: 0,
            colors: mapping.colors,
            corner: kind == TileKind::Corner,
        },
        corners,
        variants,
    );
    let layers = lowered
        .layers
        .iter()
        .map(|l| GpuLayer {
            cell: l.cell,
            amp: l.amp,
            address: lower_address(l.address, corners, variants),
            noise: lower_noise(&mut tables, l.noise),
        })
        .collect();
    Ok(GpuProgram {
        colors: mapping.colors,
        tile_size,
        mapping: mapping_part,
        layout,
        mode: fractal_mode(&lowered),
        norm: lowered.norm,
        layers,
        tables: tables.0,
    })
}

fn fractal_mode(f: &LoweredField) -> u32 {
    match f.mode {
        FractalMode::None => 0,
        FractalMode::Fbm => 1,
        FractalMode::Turbulence => 2,
    }
}

fn lower_mapping(tables: &mut Tables, m: &MappingParams, cpu: &TileMapping) -> GpuPart {
    let (tag, a, b, tv, th) = match m.spec {
        MappingSpec::Pcg => (Tag::MappingPcg, 0, 0, None, None),
        MappingSpec::Md5 => (Tag::MappingMd5, 0, 0, None, None),
        MappingSpec::Perm { n } => {
            let (v, h) = cpu.perm_tables().expect("a perm mapping has tables");
            (Tag::MappingPerm, n, 0, Some(v.to_vec()), Some(h.to_vec()))
        }
        MappingSpec::Bbs { offset, modulus } => (Tag::MappingBbs, offset % modulus, modulus, None, None),
        MappingSpec::Stochastic { width, height } => {
            let mut v = Vec::with_capacity((width * height) as usize);
            let mut h = Vec::with_capacity((width * height) as usize);
            for ty in 0..height as i32 {
                for tx in 0..width as i32 {
                    v.push(cpu.v(tx, ty));
                    h.push(cpu.h(tx, ty));
                }
            }
            (Tag::MappingStochastic, width, height, Some(v), Some(h))
        }
    };
    let tv = tv.map(|t| tables.add(&t)).unwrap_or(Word::U(0));
    let th = th.map(|t| tables.add(&t)).unwrap_or(Word::U(0));
    let params = GpuStruct::new(
        "WnMapping",
        vec![
            ("kind", Word::U(tag.word())),
            ("k", Word::U(m.colors)),
            ("seed", Word::U(cpu.hash_seed())),
            ("a", Word::U(a)),
            ("b", Word::U(b)),
            ("tv", tv),
            ("th", th),
        ],
    );
    GpuPart { tag, params }
}

/// The addressing as a `WnAddr` (address.wgsl).
/// `corners`: the wn_table offset of the corner layout's table (`CornerLayout::table`);
/// `variants`: the tiling's tile variants (1 without tiles).
fn lower_address(a: LoweredAddress, corners: Word, variants: u32) -> GpuStruct {
    let (tag, n, lo, hi, k, corner) = match a {
        LoweredAddress::Unbounded => (Tag::AddrUnbounded, 0, 0, 0, 0, false),
        LoweredAddress::Periodic { cells } => (Tag::AddrPeriodic, cells, 0, 0, 0, false),
        LoweredAddress::Wang { plane, cells_per_tile, zone_lo, zone_hi, colors, corner } => {
            let tag = if plane { Tag::AddrWangPlane } else { Tag::AddrWangMap };
            (tag, cells_per_tile, zone_lo as i32, zone_hi as i32, colors, corner)
        }
    };
    GpuStruct::new(
        "WnAddr",
        vec![
            ("kind", Word::U(tag.word())),
            ("n", Word::U(n)),
            ("lo", Word::I(lo)),
            ("hi", Word::I(hi)),
            ("k", Word::U(k)),
            ("corner", Word::U(corner as u32)),
            ("ct", if corner { corners } else { Word::U(0) }),
            ("v", Word::U(variants)),
        ],
    )
}

/// The noise's parameter struct (its tables appended to `tables`), read from the CPU noise.
fn lower_noise(tables: &mut Tables, noise: &AnyNoise) -> GpuPart {
    let f64_words = |v: f64| [Word::U((v.to_bits() >> 32) as u32), Word::U(v.to_bits() as u32)];
    let (tag, name, fields) = match noise {
        AnyNoise::Gradient(n) => return lower_gradient(tables, n),
        AnyNoise::BetterGradient(n) => {
            let (px, py, g2) = n.tables2();
            let (px, py) = (tables.add(px), tables.add(py));
            let g: Vec<u32> = g2.iter().flat_map(|g| [g[0].to_bits(), g[1].to_bits()]).collect();
            let g = tables.add(&g);
            (
                Tag::NoiseBetterGradient,
                "WnBetterGradient",
                vec![("mask", Word::U(n.period() - 1)), ("px", px), ("py", py), ("grads", g)],
            )
        }
        AnyNoise::Gabor(n) => {
            let c = n.constants();
            let [g_hi, g_lo] = f64_words(c.exp_neg_mean);
            (
                Tag::NoiseGabor,
                "WnGabor",
                vec![
                    ("g_hi", g_hi),
                    ("g_lo", g_lo),
                    ("env", Word::F(c.envelope)),
                    ("fx", Word::F(c.frequency[0])),
                    ("fy", Word::F(c.frequency[1])),
                    ("freq_norm", Word::F(c.frequency_norm)),
                    ("isotropic", Word::U(c.isotropic as u32)),
                    ("offset", Word::U(c.offset)),
                    ("scale", Word::F(c.scale)),
                ],
            )
        }
        AnyNoise::Worley(n) => {
            let c = n.constants();
            let metric = match c.metric {
                WorleyMetric::Euclidean => 0,
                WorleyMetric::Manhattan => 1,
                WorleyMetric::Chebyshev => 2,
            };
            let output = match c.output {
                WorleyOutput::F1 => 0,
                WorleyOutput::F2 => 1,
                WorleyOutput::F3 => 2,
                WorleyOutput::F4 => 3,
                WorleyOutput::F2MinusF1 => 4,
                WorleyOutput::CellId => 5,
            };
            (
                Tag::NoiseWorley,
                "WnWorley",
                vec![
                    ("threshold", Word::F(c.exp_neg_mean.unwrap_or(0.0))),
                    ("poisson", Word::U(c.exp_neg_mean.is_some() as u32)),
                    ("count", Word::U(c.count)),
                    ("metric", Word::U(metric)),
                    ("output", Word::U(output)),
                    ("seed", Word::U(c.seed)),
                    ("reach", Word::U(c.reach)),
                ],
            )
        }
    };
    GpuPart { tag, params: GpuStruct::new(name, fields) }
}

fn lower_gradient(tables: &mut Tables, n: &GradientNoise) -> GpuPart {
    // The arithmetic hash builds its gradients in the shader: no table at all.
    if let LatticeHash::Arith { seed } = n.hash() {
        return GpuPart {
            tag: Tag::NoisePerlinHash,
            params: GpuStruct::new("WnArithHash", vec![("seed", Word::U(*seed))]),
        };
    }
    // The 2D gradient table, entry h's x and y at 2h and 2h + 1, as f32 bits.
    let [tx, ty] = n.gradient_table();
    let grads: Vec<u32> = tx.iter().zip(ty).flat_map(|(x, y)| [x.to_bits(), y.to_bits()]).collect();
    let g = tables.add(&grads);
    let gm = Word::U(tx.len() as u32 - 1);
    let (tag, name, fields) = match n.hash() {
        LatticeHash::Perm { p, mask } => {
            let t = tables.add(p);
            (Tag::NoisePerlin, "WnPermHash", vec![("grads", g), ("gm", gm), ("mask", Word::U(*mask)), ("p", t)])
        }
        LatticeHash::Xor { px, py, pz, mask } => {
            let (x, y, z) = (tables.add(px), tables.add(py), tables.add(pz));
            (
                Tag::NoisePerlinXor,
                "WnXorHash",
                vec![("grads", g), ("gm", gm), ("mask", Word::U(*mask)), ("px", x), ("py", y), ("pz", z)],
            )
        }
        LatticeHash::Bbs { m, offset } => {
            (Tag::NoiseOlano, "WnBbsHash", vec![("grads", g), ("gm", gm), ("m", Word::U(*m)), ("o", Word::U(*offset))])
        }
        LatticeHash::Arith { .. } => unreachable!("lowered above"),
    };
    GpuPart { tag, params: GpuStruct::new(name, fields) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wangnoise::field::NoiseKind;

    /// Corner tiles lower with the corner layout's table (the CPU's own, `CornerLayout::table`)
    /// and each octave's `WnAddr` pointing at it; edge tiles carry no table.
    #[test]
    fn corner_tiles_carry_their_layout() {
        let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 1);
        spec.fractal = wangnoise::field::Fractal { mode: FractalMode::Fbm, octaves: 2, lacunarity: 2, gain: 0.5 };
        let m = MappingParams::new(MappingSpec::Pcg, 3, 1);
        let t = TilingSpec { colors: 3, kind: TileKind::Corner, ..TilingSpec::default() };
        let want = CornerLayout::new(3).unwrap().table();
        for a in [GpuAddressing::WangMap(t), GpuAddressing::WangPlane(t)] {
            let p = lower(&spec, &a, &m).unwrap();
            for l in &p.layers {
                let field = |n: &str| l.address.fields.iter().find(|f| f.0 == n).unwrap().1;
                assert_eq!(field("corner"), Word::U(1));
                let Word::U(ct) = field("ct") else { panic!("ct is a u32") };
                assert_eq!(&p.tables[ct as usize..ct as usize + want.len()], &want[..]);
            }
        }
        let p = lower(&spec, &GpuAddressing::WangPlane(TilingSpec { colors: 3, ..TilingSpec::default() }), &m).unwrap();
        assert!(p.layers.iter().all(|l| l.address.fields.iter().any(|f| *f == ("corner", Word::U(0)))));
    }

    #[test]
    fn header_points_at_field_and_mapping() {
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 3);
        let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
        let m = MappingParams::new(MappingSpec::Perm { n: 32 }, 2, 5);
        let p = lower(&spec, &GpuAddressing::WangPlane(t), &m).unwrap();
        let b = p.blob();
        let (fo, mo) = (b[0] as usize, b[1] as usize);
        assert_eq!(&b[2..4], &[2, 128]);
        // The tables follow the header; the mapping's words carry its mixed seed, as the CPU
        // mapping hashes with it, and the offsets of its two 32-word tables.
        assert_eq!(mo, 4 + p.tables.len());
        assert_eq!(&b[mo..mo + 7], &[2, 2, wangnoise::hash::mix_seed(5), 32, 0, 0, 32]);
        assert_eq!(b[fo], 1); // one layer
        let lo = b[fo + 3] as usize;
        assert_eq!(&b[lo..lo + 8], &[16, 1f32.to_bits(), 3, 8, 1, 0, 2, 0]);
    }

    /// The fields of every parameter struct, in order and type, are those of the WGSL struct
    /// of the same name (the specialised modules construct them in this order), and the blob's
    /// loaders of the mapping and the addressing (interpret.wgsl) read them in that order.
    #[test]
    fn parameter_structs_match_the_wgsl() {
        let wgsl = crate::compute_module();
        let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
        let m = MappingParams::new(MappingSpec::Perm { n: 32 }, 2, 5);
        let mut seen = Vec::new();
        for name in NoiseKind::NAMES {
            let spec = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 16, 3);
            let p = lower(&spec, &GpuAddressing::WangPlane(t), &m).unwrap();
            let loaded = [&p.mapping.params, &p.layers[0].address];
            for s in [&p.mapping.params, &p.layers[0].address, &p.layers[0].noise.params] {
                let decl = wgsl_struct(&wgsl, s.name);
                let ours: Vec<(String, String)> =
                    s.fields.iter().map(|(n, w)| (n.to_string(), w.wgsl_type().to_string())).collect();
                assert_eq!(ours, decl, "struct {}", s.name);
                seen.push(s.name);
                if !loaded.iter().any(|l| std::ptr::eq(*l, s)) {
                    continue;
                }
                let loads = loader_reads(&wgsl, s.name);
                let want: Vec<&str> = s
                    .fields
                    .iter()
                    .map(|(_, w)| match w {
                        Word::F(_) => "wn_f32",
                        Word::I(_) => "i32(wn_u32",
                        Word::U(_) => "wn_u32",
                    })
                    .collect();
                assert_eq!(loads, want, "interpret.wgsl's loader of {}", s.name);
            }
        }
        for s in ["WnPermHash", "WnXorHash", "WnBbsHash", "WnArithHash", "WnGabor", "WnWorley", "WnBetterGradient"] {
            assert!(seen.contains(&s), "{s} not lowered by any noise");
        }
    }

    /// `name: type` of each field of WGSL struct `name`.
    fn wgsl_struct(wgsl: &str, name: &str) -> Vec<(String, String)> {
        let start = wgsl.find(&format!("struct {name} {{")).unwrap_or_else(|| panic!("no struct {name}"));
        let body = &wgsl[start..];
        let body = &body[body.find('{').unwrap() + 1..body.find('}').unwrap()];
        body.split(',')
            .filter_map(|f| f.split_once(':'))
            .map(|(n, t)| (n.trim().to_string(), t.trim().to_string()))
            .collect()
    }

    /// The reads, in order, of the constructor call `name(` in interpret.wgsl.
    fn loader_reads(wgsl: &str, name: &str) -> Vec<&'static str> {
        let interp = &wgsl[wgsl.find("interpret.wgsl =====").unwrap()..];
        let at = interp.find(&format!("{name}(wn_")).unwrap_or_else(|| panic!("no loader of {name}"));
        let mut depth = 0;
        let mut end = at;
        for (i, c) in interp[at..].char_indices() {
            match c {
                '(' => depth += 1,
                ')' => {
                    depth -= 1;
                    if depth == 0 {
                        end = at + i;
                        break;
                    }
                }
                _ => {}
            }
        }
        let call = &interp[at + name.len() + 1..end];
        call.split(", ")
            .map(|a| {
                if a.starts_with("i32(wn_u32") {
                    "i32(wn_u32"
                } else if a.starts_with("wn_f32") {
                    "wn_f32"
                } else {
                    assert!(a.starts_with("wn_u32"), "unexpected argument {a} of {name}");
                    "wn_u32"
                }
            })
            .collect()
    }

    /// `wn_hash_gradient` writes `HASH_GRADIENT_COS` as literals: they must parse to its bits.
    #[test]
    fn hash_gradient_literals_are_the_cpus() {
        let wgsl = crate::compute_module();
        let at = wgsl.find("fn wn_hash_gradient").expect("wn_hash_gradient in the library");
        let body = &wgsl[at..at + wgsl[at..].find("\n}").unwrap()];
        let mut got: Vec<u32> = body
            .split("select(")
            .skip(1)
            .take(2)
            .flat_map(|call| call.split(", ").take(2).map(|v| v.parse::<f32>().unwrap().to_bits()).collect::<Vec<_>>())
            .collect();
        got.sort();
        let mut want: Vec<u32> = wangnoise::noise::perlin::HASH_GRADIENT_COS.iter().map(|v| v.to_bits()).collect();
        want.sort();
        assert_eq!(got, want, "{body}");
    }

    #[test]
    fn tags_match_the_wgsl_constants() {
        let wgsl = crate::compute_module();
        for (tag, name) in Tag::ALL {
            let decl = format!("const {name}: u32 = {}u;", tag.word());
            assert!(wgsl.contains(&decl), "the WGSL library lacks `{decl}`");
        }
        // Every tag constant of the WGSL is one of ours.
        let declared = wgsl
            .lines()
            .filter(|l| ["const WN_NOISE_", "const WN_ADDR_", "const WN_MAPPING_"].iter().any(|p| l.starts_with(p)));
        assert_eq!(declared.count(), Tag::ALL.len());
    }

    #[test]
    fn refuses_what_the_cpu_refuses() {
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 12, 3);
        let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
        let m = MappingParams::new(MappingSpec::Pcg, 2, 5);
        let e = build_blob(&spec, &GpuAddressing::WangMap(t), &m).unwrap_err().to_string();
        assert!(e.contains("tile size 128"), "{e}");
        let m3 = MappingParams::new(MappingSpec::Pcg, 3, 5);
        assert!(build_blob(
            &NoiseSpec::new(NoiseKind::by_name("perlin-xor").unwrap(), 16, 0),
            &GpuAddressing::WangPlane(t),
            &m3
        )
        .is_err());
    }
}
