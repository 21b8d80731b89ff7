//! Gabor noise written the straightforward way, after Lagae et al.'s reference implementation
//! (2009, `noise.cpp`): for each pixel, the 3x3 cells around it; per cell a generator seeded with
//! `morton(i, j) + offset`, a Poisson number of impulses, each impulse drawn and its kernel summed
//! where it reaches. Unbounded only. Written with the same f32 operations in the same order as
//! the library, so that it must equal the library's unbounded default path bit for bit (the suite
//! checks it in every run); its cosine and exponential are the library's `cos_f32` (the f32
//! polynomial the shaders share) and `exp_f32` (an f32 polynomial, docs/noises.md), where the
//! reference calls `cos` and `exp`.

use wangnoise::noise::gabor::{cos_f32, exp_f32};

/// The per-pixel reference Gabor noise (anisotropic, K = 1, F0 = 0.0625, w0 = pi/4).
pub struct LagaeGabor {
    radius: f32,
    exp_neg_mean: f64,
    env: f32,
    freq: [f32; 2],
    offset: u32,
    scale: f32,
}

impl LagaeGabor {
    /// `cell` is the kernel radius in pixels, `impulses` the mean count per kernel area.
    pub fn new(cell: u32, impulses: f64, seed: u32) -> Self {
        use std::f64::consts::PI;
        let (k, f0, omega0) = (1.0f64, 0.0625f64, PI / 4.0);
        let w = cell as f64;
        let a = (-(0.05f64.ln()) / PI).sqrt() / w;
        let lambda = impulses / (PI * w * w);
        let variance = lambda / 3.0 * k * k / (4.0 * a * a) * (1.0 + (-2.0 * PI * f0 * f0 / (a * a)).exp());
        let fw = 2.0 * PI * f0 * w;
        LagaeGabor {
            radius: cell as f32,
            exp_neg_mean: (-impulses / PI).exp(),
            env: (PI * a * a * w * w) as f32,
            freq: [(fw * omega0.cos()) as f32, (fw * omega0.sin()) as f32],
            offset: wangnoise::hash::pcg3d([seed, 0x6761_626f, 0x7221])[0],
            scale: (k / variance.sqrt()) as f32,
        }
    }

    /// The reference's Morton code: a bit loop (the library uses the shift-and-mask spread).
    fn morton(x: u32, y: u32) -> u32 {
        let mut z = 0;
        for b in 0..16 {
            z |= ((x >> b) & 1) << (2 * b) | ((y >> b) & 1) << (2 * b + 1);
        }
        z
    }

    /// Adds cell `(i, j)`'s impulses at `(x, y)` (in the cell's units) to `noise`.
    fn cell(&self, i: i32, j: i32, x: f32, y: f32, noise: &mut f32) {
        let mut s = Self::morton(i as u32, j as u32).wrapping_add(self.offset);
        if s == 0 {
            s = 1;
        }
        let mut uniform = || {
            s = s.wrapping_mul(3039177861);
            s as f64 / 4294967296.0
        };
        // Knuth's Poisson method.
        let mut n = 0;
        let mut t = uniform();
        while t > self.exp_neg_mean && n < 4096 {
            n += 1;
            t *= uniform();
        }
        for _ in 0..n {
            let xi = uniform() as f32;
            let yi = uniform() as f32;
            let wi = (uniform() * 2.0 - 1.0) as f32;
            let (dx, dy) = (x - xi, y - yi);
            let d2 = dx * dx + dy * dy;
            if d2 < 1.0 {
                *noise += wi * exp_f32(-self.env * d2) * cos_f32(self.freq[0] * dx + self.freq[1] * dy);
            }
        }
    }

    /// The value at plane pixel coordinates `(x, y)`.
    pub fn noise(&self, x: f64, y: f64) -> f32 {
        let (x, y) = (x as f32 / self.radius, y as f32 / self.radius);
        let (ix, iy) = (x.floor(), y.floor());
        let (fx, fy) = (x - ix, y - iy);
        let (i, j) = (ix as i32, iy as i32);
        let mut noise = 0.0f32;
        for dj in -1..=1 {
            for di in -1..=1 {
                self.cell(i + di, j + dj, fx - di as f32, fy - dj as f32, &mut noise);
            }
        }
        noise * self.scale
    }
}
