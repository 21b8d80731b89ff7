//! Solid (3D) noise: the Perlin family (improved noise with Perlin's 12 cube gradients), better
//! gradient noise, Worley noise and Gabor noise at points and voxels of space, unbounded,
//! periodic, on the Wang cube map or on the infinite Wang solid ([`crate::address3`]),
//! optionally fractal. Volumes: [`volume`].

pub mod volume;

use crate::address::{Address3, Periodic, Reach, Unbounded};
use crate::address3::{CubeMapColors, SolidColors, Wang3, WangCubeMap, WangSolid};
use crate::error::{Error, Result};
use crate::field::{AddressingName, FractalMode, NoiseKind, NoiseSpec, TilingSpec};
use crate::noise::gabor3::GaborNoise3;
use crate::noise::perlin::eval3_with_gradients;
use crate::noise::worley3::reach3;
use crate::noise::{split_coord, split_pixel, BetterGradientNoise, GaborParams, GradientNoise, Noise3, WorleyNoise3};
use crate::tiling::{CubeLayout, CubeMapping, MappingSpec};

/// 3D boundary handling.
#[derive(Debug, Clone)]
pub enum Addressing3 {
    /// Space without bounds.
    Unbounded,
    /// Repeats every `period` pixels along each axis.
    Periodic {
        /// The period in pixels; every octave's cell size must divide it.
        period: u32,
    },
    /// The `K^2 x K^2 x K^2` map of the complete cube set (cubes of `tile_size` voxels a side).
    WangMap(TilingSpec),
    /// The infinite solid laid by a cube mapping, evaluated directly.
    WangSolid(TilingSpec, CubeMapping),
}

impl Addressing3 {
    /// The infinite solid of `tiling`'s cubes laid by `mapping` (seeded with `seed`).
    pub fn wang_solid(tiling: TilingSpec, mapping: &MappingSpec, seed: u32) -> Result<Self> {
        Ok(Addressing3::WangSolid(tiling, CubeMapping::new(mapping, tiling.colors, seed)?))
    }

    /// The 3D addressing of a face's addressing name: `wang-map` is the cube map, `wang-plane`
    /// the Wang solid laid by `mapping` (its spec and seed, which must be given there).
    pub fn for_name(name: AddressingName, tiling: TilingSpec, mapping: Option<(&MappingSpec, u32)>) -> Result<Self> {
        Ok(match name {
            AddressingName::Unbounded => Addressing3::Unbounded,
            AddressingName::Periodic(period) => Addressing3::Periodic { period },
            AddressingName::WangMap => Addressing3::WangMap(tiling),
            AddressingName::WangPlane => match mapping {
                Some((spec, seed)) => Addressing3::wang_solid(tiling, spec, seed)?,
                None => return Err(Error::invalid("addressing", "wang-plane", "needs a tile mapping")),
            },
        })
    }

    /// What [`Addressing3::parse_volume_name`] accepts, for messages.
    pub const VOLUME_HELP: &'static str = "accepted: wang-solid, wang-map, unbounded, periodic:P (P voxels)";

    /// The faces' volume addressing names: `wang-solid` (the Wang solid: [`AddressingName::WangPlane`]'s
    /// 3D form), `wang-map`, `unbounded`, `periodic:P`.
    pub fn parse_volume_name(text: &str) -> Result<AddressingName> {
        Ok(match text {
            "wang-solid" => AddressingName::WangPlane,
            "wang-map" => AddressingName::WangMap,
            t => match t.parse::<AddressingName>() {
                Ok(n @ (AddressingName::Unbounded | AddressingName::Periodic(_))) => n,
                _ => return Err(Error::invalid("addressing", format!("'{t}'"), Self::VOLUME_HELP)),
            },
        })
    }

    /// The tiling of the cube map or the solid.
    pub fn tiling(&self) -> Option<&TilingSpec> {
        match self {
            Addressing3::WangMap(t) | Addressing3::WangSolid(t, _) => Some(t),
            _ => None,
        }
    }

    fn for_octave(&self, cell: u32, reach: Reach) -> Result<Address3Any> {
        let cells_per = |t: &TilingSpec| -> Result<u32> {
            if t.tile_size == 0 || t.tile_size % cell != 0 {
                return Err(Error::invalid(
                    "tile size",
                    t.tile_size,
                    format!("a cube must hold a whole number of cells: not a multiple of the cell size {cell}"),
                ));
            }
            let c = t.tile_size / cell;
            // As 2D Worley (`worley_search::check_tile`): with no cell between the bands every
            // cell is a face, edge or corner cell and all cubes are alike.
            let band = t.band.unwrap_or(reach.min_band());
            if let Reach::Cells { cells } = reach {
                if c < 2 * band.max(cells) + 1 {
                    return Err(Error::invalid(
                        "cells per tile",
                        c,
                        format!(
                            "this noise reaches {cells} cell(s) across a cube face, so a cube must hold at least {} \
                             cells (its band of {} on both faces and one between; tile size / cell size)",
                            2 * band.max(cells) + 1,
                            band.max(cells)
                        ),
                    ));
                }
            }
            Ok(c)
        };
        Ok(match self {
            Addressing3::Unbounded => Address3Any::Unbounded(Unbounded),
            Addressing3::Periodic { period } => {
                if *period == 0 || period % cell != 0 {
                    return Err(Error::invalid(
                        "period",
                        period,
                        format!("must be a positive multiple of every octave's cell size ({cell} pixels here)"),
                    ));
                }
                Address3Any::Periodic(Periodic::new(period / cell)?)
            }
            Addressing3::WangMap(t) => {
                let colors = CubeMapColors::new(CubeLayout::new(t.colors)?);
                Address3Any::Map(Wang3::new(colors, cells_per(t)?, t.band.unwrap_or(reach.min_band()), reach)?)
            }
            Addressing3::WangSolid(t, m) => {
                if m.colors() != t.colors {
                    return Err(Error::invalid(
                        "tile mapping color count",
                        m.colors(),
                        format!("must equal the cubes' color count {}", t.colors),
                    ));
                }
                let colors = SolidColors::new(m.clone());
                Address3Any::Solid(Wang3::new(colors, cells_per(t)?, t.band.unwrap_or(reach.min_band()), reach)?)
            }
        })
    }
}

#[derive(Debug, Clone)]
enum Address3Any {
    Unbounded(Unbounded),
    Periodic(Periodic),
    Map(WangCubeMap),
    Solid(WangSolid),
}

impl Address3 for Address3Any {
    #[inline]
    fn key(&self, i: i32, j: i32, k: i32) -> [i32; 3] {
        match self {
            Address3Any::Unbounded(a) => a.key(i, j, k),
            Address3Any::Periodic(a) => a.key(i, j, k),
            Address3Any::Map(a) => a.key(i, j, k),
            Address3Any::Solid(a) => a.key(i, j, k),
        }
    }
    fn key_extent(&self) -> Option<u32> {
        match self {
            Address3Any::Unbounded(a) => Address3::key_extent(a),
            Address3Any::Periodic(a) => Address3::key_extent(a),
            Address3Any::Map(a) => a.key_extent(),
            Address3Any::Solid(a) => a.key_extent(),
        }
    }
}

/// The noises that have a 3D form.
#[derive(Debug, Clone)]
enum Noise3Any {
    Gradient(GradientNoise),
    BetterGradient(BetterGradientNoise),
    Worley(WorleyNoise3),
    Gabor(GaborNoise3),
}

impl Noise3Any {
    #[inline]
    fn eval3<A: Address3>(&self, addr: &A, cell: [i32; 3], frac: [f32; 3]) -> f32 {
        match self {
            Noise3Any::Gradient(n) => n.eval3(addr, cell, frac),
            Noise3Any::BetterGradient(n) => n.eval3(addr, cell, frac),
            Noise3Any::Worley(n) => n.eval3(addr, cell, frac),
            Noise3Any::Gabor(n) => n.eval3(addr, cell, frac),
        }
    }
}

/// The noise names that [`Field3`] accepts.
pub const NAMES_3D: &[&str] =
    &["perlin", "perlin-xor", "perlin-hash", "olano", "better-gradient", "worley", "gabor", "gabor-isotropic"];

/// How far a noise reaches across a cube face in 3D (Worley's 3D reach differs from its 2D one).
pub fn reach3_of(noise: &NoiseKind) -> Result<Reach> {
    Ok(match *noise {
        NoiseKind::Perlin { .. } | NoiseKind::PerlinXor { .. } | NoiseKind::PerlinHash | NoiseKind::Olano { .. } => {
            Reach::Lattice { rows: 0 }
        }
        NoiseKind::BetterGradient => Reach::Lattice { rows: 1 },
        NoiseKind::Worley { points, poisson, metric, .. } => Reach::Cells { cells: reach3(points, poisson, metric) },
        NoiseKind::Gabor { .. } | NoiseKind::GaborIsotropic { .. } => Reach::Cells { cells: 1 },
    })
}

#[derive(Debug, Clone)]
struct Layer3 {
    noise: Noise3Any,
    addr: Address3Any,
    cell: u32,
    amp: f32,
}

/// A 3D noise field, evaluated at points in pixel (voxel) units.
#[derive(Debug, Clone)]
pub struct Field3 {
    layers: Vec<Layer3>,
    turbulence: bool,
    norm: f32,
}

impl Field3 {
    /// The field of `spec` under `addressing`; refuses noises without a 3D form (see
    /// [`NAMES_3D`]), periods that are not a multiple of every octave's cell size, and tilings
    /// whose cubes cannot hold the noise's band (the 2D rules, [`Wang3::new`]).
    pub fn new(spec: &NoiseSpec, addressing: Addressing3) -> Result<Self> {
        let reach = reach3_of(&spec.noise)?;
        let cells = spec.octave_cells()?;
        let mut layers = Vec::new();
        let (mut amp, mut total) = (1.0f32, 0.0f32);
        for (o, &cell) in cells.iter().enumerate() {
            let addr = addressing.for_octave(cell, reach)?;
            let extent = addr.key_extent();
            let seed = spec.octave_seed(o as u32);
            let noise = match spec.noise {
                NoiseKind::BetterGradient => Noise3Any::BetterGradient(BetterGradientNoise::new(seed, extent)?),
                NoiseKind::Worley { points, poisson, metric, output } => {
                    Noise3Any::Worley(WorleyNoise3::new(points, poisson, metric, output, seed)?)
                }
                NoiseKind::Gabor { magnitude, a, f0, omega0, impulses } => {
                    let p = GaborParams { magnitude, a, f0, omega0, impulses, isotropic: false };
                    Noise3Any::Gabor(GaborNoise3::new(&p, seed, cell, cells[0] / cell)?)
                }
                NoiseKind::GaborIsotropic { magnitude, a, f0, impulses } => {
                    let p = GaborParams { magnitude, a, f0, omega0: 0.0, impulses, isotropic: true };
                    Noise3Any::Gabor(GaborNoise3::new(&p, seed, cell, cells[0] / cell)?)
                }
                // reach3_of refused the others.
                _ => Noise3Any::Gradient(spec.noise.gradient_noise(seed, extent)?),
            };
            layers.push(Layer3 { noise, addr, cell, amp });
            total += amp;
            amp *= spec.fractal.gain;
        }
        Ok(Field3 { layers, turbulence: spec.fractal.mode == FractalMode::Turbulence, norm: 1.0 / total })
    }

    /// The finest octave's cell size in pixels.
    pub fn finest_cell(&self) -> u32 {
        self.layers.iter().map(|l| l.cell).min().unwrap_or(1)
    }

    #[inline]
    fn sum(&self, split: impl Fn(u32) -> ([i32; 3], [f32; 3])) -> f32 {
        let mut acc = 0.0f32;
        for l in &self.layers {
            let (cell, frac) = split(l.cell);
            let v = l.noise.eval3(&l.addr, cell, frac);
            acc += l.amp * if self.turbulence { v.abs() } else { v };
        }
        acc * self.norm
    }

    /// Value at `(x, y, z)` in pixels.
    pub fn sample(&self, x: f64, y: f64, z: f64) -> f32 {
        self.sum(|w| {
            let w = w as f64;
            let ((cx, fx), (cy, fy), (cz, fz)) = (split_coord(x, w), split_coord(y, w), split_coord(z, w));
            ([cx, cy, cz], [fx, fy, fz])
        })
    }

    /// The voxels `(x0 + i, y, z)` of a row into `out`, each equal bit for bit to
    /// [`Field3::sample_voxel`]: octave by octave into the row (the sum's order per voxel is
    /// kept), and for the Perlin family the corner gradients once per lattice cell of the row
    /// rather than once per voxel, the 4 a cell shares with the one before it taken over (their
    /// keys hash the cubes' faces: most of a voxel's cost).
    pub fn fill_row(&self, x0: i64, y: i64, z: i64, out: &mut [f32]) {
        out.fill(0.0);
        for l in &self.layers {
            let ((cy, fy), (cz, fz)) = (split_pixel(y, l.cell), split_pixel(z, l.cell));
            let mut cached: Option<(i32, [[f32; 3]; 8])> = None;
            for (i, acc) in out.iter_mut().enumerate() {
                let (cx, fx) = split_pixel(x0 + i as i64, l.cell);
                let v = match &l.noise {
                    Noise3Any::Gradient(n) => {
                        let g = match cached {
                            Some((c, g)) if c == cx => g,
                            Some((c, g)) if c.checked_add(1) == Some(cx) => {
                                n.next_corner_gradients3(&l.addr, &g, [cx, cy, cz])
                            }
                            _ => n.corner_gradients3(&l.addr, [cx, cy, cz]),
                        };
                        cached = Some((cx, g));
                        eval3_with_gradients(&g, [fx, fy, fz])
                    }
                    noise => noise.eval3(&l.addr, [cx, cy, cz], [fx, fy, fz]),
                };
                *acc += l.amp * if self.turbulence { v.abs() } else { v };
            }
        }
        for v in out.iter_mut() {
            *v *= self.norm;
        }
    }

    /// Value at the centre of voxel `(x, y, z)`, split as a pixel of the plane is (docs/design.md,
    /// "Points are split into cell + offset"): a voxel of the solid and the same voxel of its map
    /// cube get bit-identical offsets, so the solid read from the map equals the direct solid.
    pub fn sample_voxel(&self, x: i64, y: i64, z: i64) -> f32 {
        self.sum(|w| {
            let ((cx, fx), (cy, fy), (cz, fz)) = (split_pixel(x, w), split_pixel(y, w), split_pixel(z, w));
            ([cx, cy, cz], [fx, fy, fz])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn better_gradient_has_a_3d_form() {
        let spec = NoiseSpec::new(NoiseKind::BetterGradient, 8, 3);
        let f = Field3::new(&spec, Addressing3::Periodic { period: 64 }).unwrap();
        let n = BetterGradientNoise::new(spec.octave_seed(0), Some(8)).unwrap();
        let p = Periodic::new(8).unwrap();
        let (x, y, z) = (13.25, -7.5, 100.125);
        let ((cx, fx), (cy, fy), (cz, fz)) = (split_coord(x, 8.0), split_coord(y, 8.0), split_coord(z, 8.0));
        assert_eq!(f.sample(x, y, z), n.eval3(&p, [cx, cy, cz], [fx, fy, fz]));
        assert_eq!(f.sample(x, y, z), f.sample(x + 64.0, y - 128.0, z + 64.0));
        assert_ne!(f.sample(x, y, z), f.sample(x, y, z + 3.0));
    }

    /// Gabor noise has a 3D form (issue 17): periodic addressing repeats it, it varies along z,
    /// and the field is the octave's noise.
    #[test]
    fn gabor_has_a_3d_form() {
        for kind in ["gabor", "gabor-isotropic"] {
            let spec = NoiseSpec::new(NoiseKind::by_name(kind).unwrap(), 16, 3);
            let f = Field3::new(&spec, Addressing3::Periodic { period: 64 }).unwrap();
            let (x, y, z) = (13.25, -7.5, 100.125);
            assert_eq!(f.sample(x, y, z), f.sample(x + 64.0, y - 128.0, z + 64.0), "{kind}");
            assert_ne!(f.sample(x, y, z), f.sample(x, y, z + 3.0), "{kind}");
        }
    }

    /// The row path (`fill_row`: Perlin's corner gradients once per cell of the row) equals
    /// per-voxel evaluation bit for bit: every 3D noise, fBm and turbulence, under every
    /// addressing, rows from unaligned starts across cube faces at negative coordinates.
    #[test]
    fn rows_equal_voxels_bit_for_bit() {
        let t = TilingSpec { colors: 2, tile_size: 40, band: None, ..TilingSpec::default() };
        let addressings = [
            Addressing3::Unbounded,
            Addressing3::Periodic { period: 80 },
            Addressing3::WangMap(t),
            Addressing3::wang_solid(t, &MappingSpec::Pcg, 4).unwrap(),
            Addressing3::wang_solid(t, &MappingSpec::Perm { n: 8 }, 4).unwrap(),
        ];
        let mut specs: Vec<NoiseSpec> =
            ["perlin", "perlin-xor", "perlin-hash", "olano", "better-gradient", "worley", "gabor"]
                .iter()
                .map(|n| NoiseSpec::new(NoiseKind::by_name(n).unwrap(), 8, 5))
                .collect();
        let mut fbm = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 20, 2);
        fbm.fractal.octaves = 2;
        specs.push(fbm.clone());
        fbm.fractal.mode = FractalMode::Turbulence;
        specs.push(fbm);
        let mut rows = 0;
        for spec in &specs {
            for a in &addressings {
                let Ok(f) = Field3::new(spec, a.clone()) else { continue };
                for (x0, y, z) in [(-53, -41, 7), (3, 39, -1)] {
                    let mut row = vec![0.0f32; 97];
                    f.fill_row(x0, y, z, &mut row);
                    for (i, v) in row.iter().enumerate() {
                        let want = f.sample_voxel(x0 + i as i64, y, z);
                        assert_eq!(v.to_bits(), want.to_bits(), "{} {a:?} at x {}", spec.noise.name(), x0 + i as i64);
                    }
                    rows += 1;
                }
            }
        }
        assert!(rows >= 60, "{rows} rows checked");
    }

    /// The cube map repeats every `K^2 S` voxels along each axis (it is a torus, as the 2D map),
    /// and refuses cubes that cannot hold the band, naming the tile size or band.
    #[test]
    fn the_cube_map_is_a_torus_and_refuses_small_cubes() {
        for noise in ["perlin", "better-gradient", "worley", "gabor-isotropic"] {
            let spec = NoiseSpec::new(NoiseKind::by_name(noise).unwrap(), 8, 3);
            let t = TilingSpec { colors: 2, tile_size: 48, band: None, ..TilingSpec::default() };
            let f = Field3::new(&spec, Addressing3::WangMap(t)).unwrap();
            for (x, y, z) in [(3, 5, 7), (47, 48, 0), (100, 191, 2)] {
                let v = f.sample_voxel(x, y, z);
                assert_eq!(v, f.sample_voxel(x + 192, y - 192, z + 384), "{noise}");
            }
        }
        let spec = NoiseSpec::new(NoiseKind::by_name("worley").unwrap(), 8, 3);
        let t = TilingSpec { colors: 2, tile_size: 32, band: None, ..TilingSpec::default() };
        let e = Field3::new(&spec, Addressing3::WangMap(t)).unwrap_err().to_string();
        assert!(e.contains("cells per tile 4") && e.contains("at least 5"), "{e}");
        let e = Addressing3::wang_solid(t, &MappingSpec::Bbs { offset: 3, modulus: 201 }, 1).unwrap_err();
        assert!(e.to_string().contains("Wang cubes"), "{e}");
    }
}
