//! Gabor noise in 3D (Lagae, Lefebvre, Drettakis & Dutré 2009 define it in any dimension):
//! sparse convolution of `g(x) = K exp(-pi a^2 |x|^2) cos(2 pi F0 (x . w))` over impulses
//! scattered in cubic cells, anisotropic (`w = (cos w0, sin w0, 0)`, one orientation in the xy
//! plane) or isotropic (a direction drawn uniformly on the sphere per impulse).
//!
//! The 2D noise's rules, one axis up: the kernel is truncated where its envelope falls to 5 %,
//! at the cell size `r`; a point reads its cell and the 26 around it (`Reach::Cells { cells: 1 }`);
//! each cell's impulses come from the reference's LCG, seeded by `pcg4d(key, offset)` (3D keys
//! do not fit a 32-bit Morton code without aliasing), a Poisson count of mean `lambda r^3` with
//! `lambda = impulses / (4/3 pi r^3)` (`impulses` per kernel volume), then per impulse its
//! position, weight in `[-1, 1]` and, isotropic only, `z = 2u - 1` and `phi = 2 pi v`.
//! Values are divided by the analytic standard deviation,
//! `sigma^2 = lambda / 3 * K^2 / 2 * (2 a^2)^(-3/2) * (1 + exp(-2 pi F0^2 / a^2))`
//! (the 2D formula's `1 / (4 a^2)` is `(2 a^2)^(-d/2) / 2` for `d = 2`), so they have unit
//! variance but for the truncation. The parameters and their checks are the 2D noise's.

use super::gabor::{a_for_cell, cos_f32, exp_f32, poisson, sin_f32, GaborNoise, GaborParams, Lcg};
use super::Noise3;
use crate::address::{Address3, Reach};
use crate::error::Result;
use crate::hash::pcg4d;
use std::f64::consts::PI;

/// One impulse in its cell's units.
#[derive(Debug, Clone, Copy)]
struct Impulse3 {
    p: [f32; 3],
    weight: f32,
    /// Angular frequency vector in radians per cell unit.
    f: [f32; 3],
}

/// Gabor noise on a grid of cubic `cell`-voxel cells.
#[derive(Debug, Clone)]
pub struct GaborNoise3 {
    exp_neg_mean: f64,
    /// `pi a^2 cell^2`: the envelope exponent per squared cell unit.
    env: f32,
    /// Orientation frequency vector (anisotropic), radians per cell unit.
    freq: [f32; 3],
    /// `2 pi F0 cell` (isotropic impulses turn it to their own direction).
    freq_norm: f32,
    isotropic: bool,
    offset: u32,
    /// `K / sigma`.
    scale: f32,
}

impl GaborNoise3 {
    /// The noise of `p` for an octave of `cell`-voxel cells, `zoom` times smaller than the
    /// first octave's; refuses what [`GaborNoise::new`] refuses, with its messages.
    pub fn new(p: &GaborParams, seed: u32, cell: u32, zoom: u32) -> Result<Self> {
        GaborNoise::new(p, seed, None, cell, zoom)?;
        let (w, zoom) = (cell as f64, zoom as f64);
        let a = p.a.map_or(a_for_cell(w), |a0| a0 * zoom);
        let f0 = p.f0 * zoom;
        let mean = 3.0 * p.impulses / (4.0 * PI);
        let lambda = mean / (w * w * w);
        let variance = lambda / 3.0 * p.magnitude * p.magnitude / 2.0
            * (2.0 * a * a).powf(-1.5)
            * (1.0 + (-2.0 * PI * f0 * f0 / (a * a)).exp());
        let freq_norm = 2.0 * PI * f0 * w;
        Ok(GaborNoise3 {
            exp_neg_mean: (-mean).exp(),
            env: (PI * a * a * w * w) as f32,
            freq: [(freq_norm * p.omega0.cos()) as f32, (freq_norm * p.omega0.sin()) as f32, 0.0],
            freq_norm: freq_norm as f32,
            isotropic: p.isotropic,
            offset: pcg4d([seed, 0x6761_626f, 0x7233, 3])[0],
            scale: (p.magnitude / variance.sqrt()) as f32,
        })
    }

    /// The numbers the evaluation reads (`shaders/solid.wgsl`'s `WnSolidGabor`): Knuth's
    /// threshold, `pi a^2 cell^2`, the orientation frequency vector, `2 pi F0 cell`, isotropic,
    /// the hash offset, `K / sigma`.
    pub fn constants(&self) -> (f64, f32, [f32; 3], f32, bool, u32, f32) {
        (self.exp_neg_mean, self.env, self.freq, self.freq_norm, self.isotropic, self.offset, self.scale)
    }

    /// How far it reaches: one cell.
    pub fn reach(&self) -> Reach {
        Reach::Cells { cells: 1 }
    }

    /// Calls `f` with each impulse of the cell with this key, in generation order.
    #[inline]
    fn impulses(&self, key: [i32; 3], mut f: impl FnMut(Impulse3)) {
        let h = pcg4d([key[0] as u32, key[1] as u32, key[2] as u32, self.offset])[0];
        let mut rng = Lcg(h.max(1));
        let n = poisson(&mut rng, self.exp_neg_mean);
        for _ in 0..n {
            let p = [rng.uniform() as f32, rng.uniform() as f32, rng.uniform() as f32];
            let weight = (rng.uniform() * 2.0 - 1.0) as f32;
            let f3 = if self.isotropic {
                let z = (rng.uniform() * 2.0 - 1.0) as f32;
                let phi = rng.uniform() as f32 * std::f32::consts::TAU;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let n = self.freq_norm;
                [n * r * cos_f32(phi), n * r * sin_f32(phi), n * z]
            } else {
                self.freq
            };
            f(Impulse3 { p, weight, f: f3 });
        }
    }

    /// One impulse's contribution at `x` in its cell's units; zero beyond the radius.
    #[inline]
    fn kernel(&self, imp: &Impulse3, x: [f32; 3]) -> f32 {
        let d = [x[0] - imp.p[0], x[1] - imp.p[1], x[2] - imp.p[2]];
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if d2 < 1.0 {
            let phase = imp.f[0] * d[0] + imp.f[1] * d[1] + imp.f[2] * d[2];
            imp.weight * exp_f32(-self.env * d2) * cos_f32(phase)
        } else {
            0.0
        }
    }
}

impl Noise3 for GaborNoise3 {
    fn eval3<A: Address3>(&self, addr: &A, cell: [i32; 3], frac: [f32; 3]) -> f32 {
        let mut acc = 0.0f32;
        for dk in -1..=1 {
            for dj in -1..=1 {
                for di in -1..=1 {
                    let key = addr.key(cell[0] + di, cell[1] + dj, cell[2] + dk);
                    let x = [frac[0] - di as f32, frac[1] - dj as f32, frac[2] - dk as f32];
                    self.impulses(key, |imp| acc += self.kernel(&imp, x));
                }
            }
        }
        acc * self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::address::Unbounded;
    use crate::hash::SplitMix64;

    /// Unit variance (the analytic sigma, less the truncation) and mean 0, for both kinds, over
    /// points a kernel radius apart or more (so nearly independent); the kernel vanishes at
    /// its radius.
    #[test]
    fn values_have_unit_variance_and_vanish_beyond_the_radius() {
        for isotropic in [false, true] {
            let p = GaborParams { isotropic, ..GaborParams::default() };
            let n = GaborNoise3::new(&p, 7, 16, 1).unwrap();
            let mut rng = SplitMix64::new(3);
            let m = 4000;
            let (mut sum, mut sq) = (0.0f64, 0.0f64);
            for i in 0..m {
                let cell = [(i % 20) as i32 * 2, (i / 20 % 20) as i32 * 2, (i / 400) as i32 * 2];
                let frac = [0, 1, 2].map(|_| (rng.next_u64() >> 40) as f32 / 16777216.0);
                let v = n.eval3(&Unbounded, cell, frac) as f64;
                sum += v;
                sq += v * v;
            }
            let (mean, var) = (sum / m as f64, sq / m as f64 - (sum / m as f64).powi(2));
            assert!(
                mean.abs() < 0.1 && (0.85..1.1).contains(&var),
                "isotropic {isotropic}: mean {mean}, variance {var}"
            );
            eprintln!("gabor 3D, isotropic {isotropic}: mean {mean:.4}, variance {var:.4} over {m} points");
            let imp = Impulse3 { p: [0.5; 3], weight: 1.0, f: [0.0; 3] };
            assert_eq!(n.kernel(&imp, [1.5, 0.5, 0.5]), 0.0);
            assert_eq!(n.kernel(&imp, [0.5, 0.5, 0.5]), 1.0);
        }
    }

    #[test]
    fn refuses_what_the_2d_noise_refuses() {
        let p = GaborParams { f0: 0.7, ..GaborParams::default() };
        let e = GaborNoise3::new(&p, 0, 16, 1).unwrap_err().to_string();
        assert!(e.contains("0.7") && e.contains("Nyquist"), "{e}");
    }
}
