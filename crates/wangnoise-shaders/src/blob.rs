//! The parameter blob: every number the shader library reads, as `u32` words (floats as their
//! bits). Layouts are documented at the top of each WGSL file; this module writes them from the
//! CPU library's own parameter types, building the permutation tables from the same seeds, so
//! the GPU evaluates exactly the CPU's function.
//!
//! ```text
//! [0] field offset  [1] mapping offset  [2] K  [3] S    header (fbm.wgsl)
//! mapping (7 words, tiling.wgsl), its tables
//! field: [L, mode, norm, layer offsets...]; each layer: [cell, amp, addressing (6), noise...]
//! ```

use std::f64::consts::PI;
use wangnoise::address::Reach;
use wangnoise::field::{Addressing, Field, FractalMode, NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::hash::pcg3d;
use wangnoise::noise::gabor::{a_for_cell, GaborNoise, GaborParams};
use wangnoise::noise::{BetterGradientNoise, GradientNoise, LatticeHash, WorleyMetric, WorleyNoise, WorleyOutput};
use wangnoise::tiling::{MappingSpec, TileMapping};
use wangnoise::{Error, Result};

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
    // The CPU's own validation of every parameter.
    Field::new(spec, &addressing.cpu(&cpu_mapping))?;

    let mut w = Words(vec![0; 4]);
    let (k, s) = addressing.tiling().map(|t| (t.colours, t.tile_size)).unwrap_or((mapping.colours, 0));
    w.0[2] = k;
    w.0[3] = s;
    w.0[1] = write_mapping(&mut w, mapping, &cpu_mapping);
    let mapping_at = w.0[1];
    w.0[0] = write_field(&mut w, spec, addressing, mapping_at)?;
    Ok(w.0)
}

fn write_mapping(w: &mut Words, m: &MappingParams, cpu: &TileMapping) -> u32 {
    let (kind, a, b, tv, th) = match m.spec {
        MappingSpec::Pcg => (0, 0, 0, None, None),
        MappingSpec::Md5 => (1, 0, 0, None, None),
        MappingSpec::Perm { n } => {
            let (v, h) = cpu.perm_tables().expect("a perm mapping has tables");
            (2, n, 0, Some(v.to_vec()), Some(h.to_vec()))
        }
        MappingSpec::Bbs { offset, modulus } => (3, offset % modulus, modulus, None, None),
        MappingSpec::Stochastic { width, height } => {
            let mut v = Vec::with_capacity((width * height) as usize);
            let mut h = Vec::with_capacity((width * height) as usize);
            for ty in 0..height as i32 {
                for tx in 0..width as i32 {
                    v.push(cpu.v(tx, ty));
                    h.push(cpu.h(tx, ty));
                }
            }
            (4, width, height, Some(v), Some(h))
        }
    };
    let ov = tv.map(|t| w.table(&t)).unwrap_or(0);
    let oh = th.map(|t| w.table(&t)).unwrap_or(0);
    let at = w.at();
    for x in [kind, m.colours, cpu.hash_seed(), a, b, ov, oh] {
        w.push(x);
    }
    at
}

fn write_field(w: &mut Words, spec: &NoiseSpec, addressing: &GpuAddressing, mapping_at: u32) -> Result<u32> {
    let cells = spec.octave_cells()?;
    let reach = spec.noise.reach();
    let mut layers = Vec::new();
    let mut amp = 1.0f32;
    let mut total = 0.0f32;
    for (o, &cell) in cells.iter().enumerate() {
        // Tables first (they are referenced by offset), then the layer words.
        let seed = spec.octave_seed(o as u32);
        let (addr, extent) = address_words(addressing, cell, reach, mapping_at);
        let noise = noise_words(w, &spec.noise, seed, extent, cell, cells[0] / cell)?;
        let at = w.at();
        w.push(cell);
        w.f32(amp);
        for x in addr {
            w.push(x);
        }
        for x in noise {
            w.push(x);
        }
        layers.push(at);
        total += amp;
        amp *= spec.fractal.gain;
    }
    let mode = match spec.fractal.mode {
        FractalMode::Fbm if cells.len() == 1 => 0,
        FractalMode::None => 0,
        FractalMode::Fbm => 1,
        FractalMode::Turbulence => 2,
    };
    let at = w.at();
    w.push(layers.len() as u32);
    w.push(mode);
    w.f32(1.0 / total);
    for l in layers {
        w.push(l);
    }
    Ok(at)
}

/// The addressing's six words and its key extent, for one octave.
fn address_words(a: &GpuAddressing, cell: u32, reach: Reach, mapping_at: u32) -> ([u32; 6], Option<u32>) {
    match *a {
        GpuAddressing::Unbounded => ([0, 0, 0, 0, 0, 0], None),
        GpuAddressing::Periodic { period } => ([1, period / cell, 0, 0, 0, 0], Some(period / cell)),
        GpuAddressing::WangMap(t) | GpuAddressing::WangPlane(t) => {
            let c = t.tile_size / cell;
            let band = t.band.unwrap_or(reach.min_band());
            let (lo, hi) = match reach {
                Reach::Lattice { .. } => (band + 1, band),
                Reach::Cells { .. } => (band, band),
            };
            let kind = if matches!(a, GpuAddressing::WangMap(_)) { 2 } else { 3 };
            ([kind, c, lo, hi, t.colours, mapping_at], Some(t.colours * t.colours * c))
        }
    }
}

/// The noise's words (tables appended to `w` first).
fn noise_words(
    w: &mut Words,
    kind: &NoiseKind,
    seed: u32,
    extent: Option<u32>,
    cell: u32,
    zoom: u32,
) -> Result<Vec<u32>> {
    Ok(match *kind {
        NoiseKind::Perlin { .. } | NoiseKind::PerlinXor { .. } | NoiseKind::Olano { .. } => {
            gradient_words(w, &kind.gradient_noise(seed, extent)?)
        }
        NoiseKind::BetterGradient => {
            // The CPU noise's own tables, so the shader hashes exactly as it does.
            let n = BetterGradientNoise::new(seed, extent)?;
            let (px, py, g2) = n.tables2();
            let (px, py) = (w.table(px), w.table(py));
            let g: Vec<u32> = g2.iter().flat_map(|g| [g[0].to_bits(), g[1].to_bits()]).collect();
            let g = w.table(&g);
            vec![5, n.period() - 1, px, py, g]
        }
        NoiseKind::Gabor { magnitude, a, f0, omega0, impulses } => gabor_words(
            &GaborParams { magnitude, a, f0, omega0, impulses, isotropic: false },
            seed,
            extent,
            cell,
            zoom,
        )?,
        NoiseKind::GaborIsotropic { magnitude, a, f0, impulses } => gabor_words(
            &GaborParams { magnitude, a, f0, omega0: 0.0, impulses, isotropic: true },
            seed,
            extent,
            cell,
            zoom,
        )?,
        NoiseKind::Worley { points, poisson, metric, output } => {
            let reach = WorleyNoise::new(points, poisson, metric, output, seed)?.reach_cells();
            let g = if poisson { (-points).exp() } else { 0.0 };
            let gb = g.to_bits();
            let metric_w = match metric {
                WorleyMetric::Euclidean => 0,
                WorleyMetric::Manhattan => 1,
                WorleyMetric::Chebyshev => 2,
            };
            let output_w = match output {
                WorleyOutput::F1 => 0,
                WorleyOutput::F2 => 1,
                WorleyOutput::F3 => 2,
                WorleyOutput::F4 => 3,
                WorleyOutput::F2MinusF1 => 4,
                WorleyOutput::CellId => 5,
            };
            vec![4, (gb >> 32) as u32, gb as u32, poisson as u32, points as u32, metric_w, output_w, seed, reach]
        }
    })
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
            vec![0, g, gm, *mask, t]
        }
        LatticeHash::Xor { px, py, pz, mask } => {
            let (x, y, z) = (w.table(px), w.table(py), w.table(pz));
            vec![1, g, gm, *mask, x, y, z]
        }
        LatticeHash::Bbs { m, offset } => vec![2, g, gm, *m, *offset],
    }
}

/// The words of gabor.wgsl: the same derivation as `GaborNoise::new` (which validates).
fn gabor_words(p: &GaborParams, seed: u32, extent: Option<u32>, cell: u32, zoom: u32) -> Result<Vec<u32>> {
    GaborNoise::new(p, seed, extent, cell, zoom)?;
    let zoom = zoom as f64;
    let wc = cell as f64;
    let a = match p.a {
        None => a_for_cell(wc),
        Some(a0) => a0 * zoom,
    };
    let f0 = p.f0 * zoom;
    let mean = p.impulses / PI;
    let lambda = p.impulses / (PI * wc * wc);
    let variance =
        lambda / 3.0 * p.magnitude * p.magnitude / (4.0 * a * a) * (1.0 + (-2.0 * PI * f0 * f0 / (a * a)).exp());
    let freq_norm = 2.0 * PI * f0 * wc;
    let g = (-mean).exp().to_bits();
    Ok(vec![
        3,
        (g >> 32) as u32,
        g as u32,
        ((PI * a * a * wc * wc) as f32).to_bits(),
        ((freq_norm * p.omega0.cos()) as f32).to_bits(),
        ((freq_norm * p.omega0.sin()) as f32).to_bits(),
        (freq_norm as f32).to_bits(),
        p.isotropic as u32,
        pcg3d([seed, 0x6761_626f, 0x7221])[0],
        ((p.magnitude / variance.sqrt()) as f32).to_bits(),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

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
