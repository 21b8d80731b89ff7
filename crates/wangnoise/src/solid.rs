//! Solid (3D) noise at arbitrary points: the Perlin family with unbounded or periodic
//! addressing, optionally fractal. Wang cubes are not built yet, so Wang addressing is 2D only.

use crate::address::{Periodic, Unbounded};
use crate::error::{Error, Result};
use crate::field::{FractalMode, NoiseKind, NoiseSpec};
use crate::hash::pcg3d;
use crate::noise::{split_coord, GradientNoise, Noise3};

/// 3D boundary handling.
#[derive(Debug, Clone, Copy)]
pub enum Addressing3 {
    Unbounded,
    /// Repeats every `period` pixels along each axis.
    Periodic {
        period: u32,
    },
}

#[derive(Debug, Clone)]
enum Address3Any {
    Unbounded(Unbounded),
    Periodic(Periodic),
}

/// A 3D noise field, evaluated at points in pixel units.
#[derive(Debug, Clone)]
pub struct Field3 {
    layers: Vec<(GradientNoise, Address3Any, u32, f32)>,
    turbulence: bool,
    norm: f32,
}

impl Field3 {
    pub fn new(spec: &NoiseSpec, addressing: Addressing3) -> Result<Self> {
        let cells = spec.octave_cells()?;
        let mut layers = Vec::new();
        let (mut amp, mut total) = (1.0f32, 0.0f32);
        for (o, &cell) in cells.iter().enumerate() {
            let addr = match addressing {
                Addressing3::Unbounded => Address3Any::Unbounded(Unbounded),
                Addressing3::Periodic { period } => {
                    if period == 0 || period % cell != 0 {
                        return Err(Error::invalid(
                            "period",
                            period,
                            format!("must be a positive multiple of every octave's cell size ({cell} pixels here)"),
                        ));
                    }
                    Address3Any::Periodic(Periodic::new(period / cell)?)
                }
            };
            let extent = match &addr {
                Address3Any::Periodic(p) => Some(p.period()),
                Address3Any::Unbounded(_) => None,
            };
            let seed = if o == 0 { spec.seed } else { pcg3d([spec.seed, o as u32, 0x6f63_7476])[0] };
            let noise = match spec.noise {
                NoiseKind::Perlin { table } => GradientNoise::perlin(table, seed, extent)?,
                NoiseKind::PerlinXor => GradientNoise::kensler_xor(seed, extent)?,
                NoiseKind::Olano { modulus } => GradientNoise::olano(seed, modulus, extent)?,
                #[allow(unreachable_patterns)]
                _ => {
                    return Err(Error::invalid(
                        "noise",
                        spec.noise.name(),
                        "3D points are available for perlin, perlin-xor and olano",
                    ))
                }
            };
            layers.push((noise, addr, cell, amp));
            total += amp;
            amp *= spec.fractal.gain;
        }
        Ok(Field3 { layers, turbulence: spec.fractal.mode == FractalMode::Turbulence, norm: 1.0 / total })
    }

    /// Value at `(x, y, z)` in pixels.
    pub fn sample(&self, x: f64, y: f64, z: f64) -> f32 {
        let mut acc = 0.0f32;
        for (noise, addr, cell, amp) in &self.layers {
            let w = *cell as f64;
            let ((cx, fx), (cy, fy), (cz, fz)) = (split_coord(x, w), split_coord(y, w), split_coord(z, w));
            let v = match addr {
                Address3Any::Unbounded(a) => noise.eval3(a, [cx, cy, cz], [fx, fy, fz]),
                Address3Any::Periodic(a) => noise.eval3(a, [cx, cy, cz], [fx, fy, fz]),
            };
            acc += amp * if self.turbulence { v.abs() } else { v };
        }
        acc * self.norm
    }
}
