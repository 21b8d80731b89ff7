//! Solid (3D) noise at arbitrary points: the Perlin family and better gradient noise, with
//! unbounded or periodic addressing, optionally fractal. Wang cubes are not built yet, so Wang
//! addressing is 2D only; Gabor and Worley noise are 2D only.

use crate::address::Address3;
use crate::address::{Periodic, Unbounded};
use crate::error::{Error, Result};
use crate::field::{FractalMode, NoiseKind, NoiseSpec};
use crate::noise::{split_coord, BetterGradientNoise, GradientNoise, Noise3};

/// 3D boundary handling.
#[derive(Debug, Clone, Copy)]
pub enum Addressing3 {
    /// Space without bounds.
    Unbounded,
    /// Repeats every `period` pixels along each axis.
    Periodic {
        /// The period in pixels; every octave's cell size must divide it.
        period: u32,
    },
}

#[derive(Debug, Clone)]
enum Address3Any {
    Unbounded(Unbounded),
    Periodic(Periodic),
}

/// The noises that have a 3D form.
#[derive(Debug, Clone)]
enum Noise3Any {
    Gradient(GradientNoise),
    BetterGradient(BetterGradientNoise),
}

impl Noise3Any {
    #[inline]
    fn eval3<A: Address3>(&self, addr: &A, cell: [i32; 3], frac: [f32; 3]) -> f32 {
        match self {
            Noise3Any::Gradient(n) => n.eval3(addr, cell, frac),
            Noise3Any::BetterGradient(n) => n.eval3(addr, cell, frac),
        }
    }
}

/// The noise names that [`Field3`] accepts.
pub const NAMES_3D: &[&str] = &["perlin", "perlin-xor", "olano", "better-gradient"];

/// A 3D noise field, evaluated at points in pixel units.
#[derive(Debug, Clone)]
pub struct Field3 {
    layers: Vec<(Noise3Any, Address3Any, u32, f32)>,
    turbulence: bool,
    norm: f32,
}

impl Field3 {
    /// The field of `spec` under `addressing`; refuses noises without a 3D form (see
    /// [`NAMES_3D`]) and periods that are not a multiple of every octave's cell size.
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
            let seed = spec.octave_seed(o as u32);
            let noise = match spec.noise {
                NoiseKind::Perlin { .. } | NoiseKind::PerlinXor { .. } | NoiseKind::Olano { .. } => {
                    Noise3Any::Gradient(spec.noise.gradient_noise(seed, extent)?)
                }
                NoiseKind::BetterGradient => Noise3Any::BetterGradient(BetterGradientNoise::new(seed, extent)?),
                NoiseKind::Gabor { .. } | NoiseKind::GaborIsotropic { .. } | NoiseKind::Worley { .. } => {
                    return Err(Error::invalid(
                        "noise",
                        format!("{} for 3D points", spec.noise.name()),
                        format!("3D points are available for {}", NAMES_3D.join(", ")),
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
        for kind in ["gabor", "worley"] {
            let e = Field3::new(&NoiseSpec::new(NoiseKind::by_name(kind).unwrap(), 8, 0), Addressing3::Unbounded);
            assert!(e.unwrap_err().to_string().contains("better-gradient"));
        }
    }
}
