//! The parameter blob: every number the shader library reads, as `u32` words (floats as their
//! bits). Layouts are documented at the top of each WGSL file; this module only serialises the
//! CPU field's lowered form (`Field::lowered`: octave cells and amplitudes, key zones, every
//! noise's constants and tables, read from the CPU's own instances), so the GPU evaluates
//! exactly the CPU's function and nothing is derived twice.
//!
//! ```text
//! [0] field offset  [1] mapping offset  [2] K  [3] S    header (fbm.wgsl)
//! mapping (7 words, tiling.wgsl), its tables
//! field: [L, mode, norm, layer offsets...]; each layer: [cell, amp, addressing (6), noise...]
//! ```

use wangnoise::field::{Addressing, AnyNoise, Field, FractalMode, LoweredAddress, LoweredField, NoiseSpec, TilingSpec};
use wangnoise::noise::{GradientNoise, LatticeHash, WorleyMetric, WorleyOutput};
use wangnoise::tiling::{MappingSpec, TileMapping};
use wangnoise::{Error, Result};

/// The tags the shader library dispatches on, each named once here with the WGSL constant
/// that must hold the same value (checked by `tests::tags_match_the_wgsl_constants`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
enum Tag {
    NoisePerlin = 0,
    NoisePerlinXor = 1,
    NoiseOlano = 2,
    NoiseGabor = 3,
    NoiseWorley = 4,
    NoiseBetterGradient = 5,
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
    const ALL: [(Tag, &'static str); 15] = [
        (Tag::NoisePerlin, "WN_NOISE_PERLIN"),
        (Tag::NoisePerlinXor, "WN_NOISE_PERLIN_XOR"),
        (Tag::NoiseOlano, "WN_NOISE_OLANO"),
        (Tag::NoiseGabor, "WN_NOISE_GABOR"),
        (Tag::NoiseWorley, "WN_NOISE_WORLEY"),
        (Tag::NoiseBetterGradient, "WN_NOISE_BETTER_GRADIENT"),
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
}

/// The tile mapping of the plane: what `TileMapping::new` is built from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MappingParams {
    pub spec: MappingSpec,
    pub colours: u32,
    pub seed: u32,
}

impl MappingParams {
    pub fn new(spec: MappingSpec, colours: u32, seed: u32) -> Self {
        MappingParams { spec, colours, seed }
    }
    /// The CPU's mapping.
    pub fn build(&self) -> Result<TileMapping> {
        TileMapping::new(&self.spec, self.colours, self.seed)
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

struct Words(Vec<u32>);

impl Words {
    fn at(&self) -> u32 {
        self.0.len() as u32
    }
    fn push(&mut self, w: u32) {
        self.0.push(w);
    }
    fn f32(&mut self, v: f32) {
        self.0.push(v.to_bits());
    }
    /// Appends a table and returns its offset.
    fn table(&mut self, t: &[u32]) -> u32 {
        let at = self.at();
        self.0.extend_from_slice(t);
        at
    }
}

/// The blob for `spec` under `addressing`, with `mapping` as the plane's tile mapping (used by
/// Wang-plane addressing and by map sampling). Refuses what the CPU refuses, with its errors.
pub fn build_blob(spec: &NoiseSpec, addressing: &GpuAddressing, mapping: &MappingParams) -> Result<Vec<u32>> {
    let cpu_mapping = mapping.build()?;
    if let Some(t) = addressing.tiling() {
        if t.colours != mapping.colours {
            return Err(Error::invalid(
                "tile mapping colour count",
                mapping.colours,
                format!("must equal the map's colour count {}", t.colours),
            ));
        }
    }
    // The CPU's own field: its validation refuses what the CPU refuses, and its lowered form
    // holds every number the shaders read.
    let field = Field::new(spec, &addressing.cpu(&cpu_mapping))?;

    let mut w = Words(vec![0; 4]);
    let (k, s) = addressing.tiling().map(|t| (t.colours, t.tile_size)).unwrap_or((mapping.colours, 0));
    w.0[2] = k;
    w.0[3] = s;
    w.0[1] = write_mapping(&mut w, mapping, &cpu_mapping);
    let mapping_at = w.0[1];
    w.0[0] = write_field(&mut w, &field.lowered(), mapping_at);
    Ok(w.0)
}

fn write_mapping(w: &mut Words, m: &MappingParams, cpu: &TileMapping) -> u32 {
    let (kind, a, b, tv, th) = match m.spec {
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
    let ov = tv.map(|t| w.table(&t)).unwrap_or(0);
    let oh = th.map(|t| w.table(&t)).unwrap_or(0);
    let at = w.at();
    for x in [kind.word(), m.colours, cpu.hash_seed(), a, b, ov, oh] {
        w.push(x);
    }
    at
}

fn write_field(w: &mut Words, field: &LoweredField, mapping_at: u32) -> u32 {
    let mut layers = Vec::new();
    for layer in &field.layers {
        // Tables first (they are referenced by offset), then the layer words.
        let noise = noise_words(w, layer.noise);
        let at = w.at();
        w.push(layer.cell);
        w.f32(layer.amp);
        for x in address_words(layer.address, mapping_at) {
            w.push(x);
        }
        for x in noise {
            w.push(x);
        }
        layers.push(at);
    }
    let mode = match field.mode {
        FractalMode::None => 0,
        FractalMode::Fbm => 1,
        FractalMode::Turbulence => 2,
    };
    let at = w.at();
    w.push(layers.len() as u32);
    w.push(mode);
    w.f32(field.norm);
    for l in layers {
        w.push(l);
    }
    at
}

/// The addressing's six words (address.wgsl).
fn address_words(a: LoweredAddress, mapping_at: u32) -> [u32; 6] {
    match a {
        LoweredAddress::Unbounded => [Tag::AddrUnbounded.word(), 0, 0, 0, 0, 0],
        LoweredAddress::Periodic { cells } => [Tag::AddrPeriodic.word(), cells, 0, 0, 0, 0],
        LoweredAddress::Wang { plane, cells_per_tile, zone_lo, zone_hi, colours } => {
            let tag = if plane { Tag::AddrWangPlane } else { Tag::AddrWangMap };
            [tag.word(), cells_per_tile, zone_lo, zone_hi, colours, mapping_at]
        }
    }
}

/// The noise's words (tables appended to `w` first), read from the CPU noise itself.
fn noise_words(w: &mut Words, noise: &AnyNoise) -> Vec<u32> {
    let f64_words = |v: f64| [(v.to_bits() >> 32) as u32, v.to_bits() as u32];
    match noise {
        AnyNoise::Gradient(n) => gradient_words(w, n),
        AnyNoise::BetterGradient(n) => {
            let (px, py, g2) = n.tables2();
            let (px, py) = (w.table(px), w.table(py));
            let g: Vec<u32> = g2.iter().flat_map(|g| [g[0].to_bits(), g[1].to_bits()]).collect();
            let g = w.table(&g);
            vec![Tag::NoiseBetterGradient.word(), n.period() - 1, px, py, g]
        }
        AnyNoise::Gabor(n) => {
            let c = n.constants();
            let [g_hi, g_lo] = f64_words(c.exp_neg_mean);
            vec![
                Tag::NoiseGabor.word(),
                g_hi,
                g_lo,
                c.envelope.to_bits(),
                c.frequency[0].to_bits(),
                c.frequency[1].to_bits(),
                c.frequency_norm.to_bits(),
                c.isotropic as u32,
                c.offset,
                c.scale.to_bits(),
            ]
        }
        AnyNoise::Worley(n) => {
            let c = n.constants();
            let [g_hi, g_lo] = f64_words(c.exp_neg_mean.unwrap_or(0.0));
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
            let poisson = c.exp_neg_mean.is_some() as u32;
            vec![Tag::NoiseWorley.word(), g_hi, g_lo, poisson, c.count, metric, output, c.seed, c.reach]
        }
    }
}

fn gradient_words(w: &mut Words, n: &GradientNoise) -> Vec<u32> {
    // The 2D gradient table, entry h's x and y at 2h and 2h + 1, as f32 bits.
    let [tx, ty] = n.gradient_table();
    let grads: Vec<u32> = tx.iter().zip(ty).flat_map(|(x, y)| [x.to_bits(), y.to_bits()]).collect();
    let g = w.table(&grads);
    let gm = tx.len() as u32 - 1;
    match n.hash() {
        LatticeHash::Perm { p, mask } => {
            let t = w.table(p);
            vec![Tag::NoisePerlin.word(), g, gm, *mask, t]
        }
        LatticeHash::Xor { px, py, pz, mask } => {
            let (x, y, z) = (w.table(px), w.table(py), w.table(pz));
            vec![Tag::NoisePerlinXor.word(), g, gm, *mask, x, y, z]
        }
        LatticeHash::Bbs { m, offset } => vec![Tag::NoiseOlano.word(), g, gm, *m, *offset],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wangnoise::field::NoiseKind;

    #[test]
    fn header_points_at_field_and_mapping() {
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 3);
        let t = TilingSpec { colours: 2, tile_size: 128, band: None };
        let m = MappingParams::new(MappingSpec::Perm { n: 32 }, 2, 5);
        let b = build_blob(&spec, &GpuAddressing::WangPlane(t), &m).unwrap();
        let (fo, mo) = (b[0] as usize, b[1] as usize);
        assert_eq!(&b[2..4], &[2, 128]);
        // The mapping's words carry its mixed seed, as the CPU mapping hashes with it.
        assert_eq!(&b[mo..mo + 4], &[2, 2, wangnoise::hash::mix_seed(5), 32]);
        assert_eq!(b[fo], 1); // one layer
        let lo = b[fo + 3] as usize;
        assert_eq!(&b[lo..lo + 8], &[16, 1f32.to_bits(), 3, 8, 1, 0, 2, mo as u32]);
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
        let t = TilingSpec { colours: 2, tile_size: 128, band: None };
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
