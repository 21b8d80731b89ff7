//! Adapters for the peer libraries, all at the same feature size (frequency 1 / cell per
//! pixel) and driven by the same parallel loops as our noises ([`crate::fill`]), into reused
//! buffers:
//!
//! - `noise` 0.9 (noise-rs): `Perlin`, `Fbm<Perlin>`, `Worley` (distance);
//! - `fastnoise-lite` 1.1: Perlin, Perlin with FBm, Cellular (Euclidean distance);
//! - `simdnoise` 3.1 (x86_64): its AVX2 functions, 8 pixels a call (scalar functions without
//!   AVX2). It has no Perlin noise: its simplex noise and its fBm of simplex noise stand beside
//!   our Perlin and Perlin fBm, labelled as such; its cellular noise (distance, one jittered
//!   point per cell) beside our Worley F1;
//! - `fastnoise2` 0.3.2 (FastNoise2 C++ 0.10, its own AVX-512/AVX2/SSE runtime dispatch), only
//!   with the `fastnoise2` feature: Perlin, FractalFBm of Perlin, CellularDistance (F1). Its grid
//!   call samples at `(x_start + i) * frequency`, whole pixels rather than pixel centres; for
//!   points it takes positions already scaled by the frequency (scaled once, untimed).
//!
//! Cellular peers place one jittered point per cell and return F1, so they compare most closely
//! with our Worley F1 at exactly one point per cell.

use crate::cases::{Case, Points, Role};
use crate::fill;
use std::sync::Arc;

/// Which noise a peer computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Noise {
    Perlin,
    /// fBm with lacunarity 2 and gain 0.5.
    Fbm {
        octaves: u32,
    },
    /// Cellular (Worley) F1, Euclidean.
    Cellular,
}

/// A peer library as the report names it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PeerInfo {
    pub name: &'static str,
    pub version: &'static str,
    /// SIMD level or other detail of this build; `None` if not compiled in.
    pub detail: String,
    pub enabled: bool,
}

/// The peers, with what this build and CPU use.
pub fn list() -> Vec<PeerInfo> {
    vec![
        PeerInfo { name: "noise-rs", version: "noise 0.9", detail: "scalar f64".into(), enabled: true },
        PeerInfo { name: "fastnoise-lite", version: "fastnoise-lite 1.1", detail: "scalar f32".into(), enabled: true },
        PeerInfo {
            name: "simdnoise",
            version: "simdnoise 3.1",
            detail: simd::level().to_string(),
            enabled: cfg!(target_arch = "x86_64"),
        },
        PeerInfo {
            name: "fastnoise2",
            version: "fastnoise2 0.3.2 (FastNoise2 C++ 0.10)",
            detail: fn2::detail(),
            enabled: cfg!(feature = "fastnoise2"),
        },
    ]
}

fn case(variant: String, implementation: &str, samples: usize, render: crate::cases::Render) -> Case {
    Case { variant, implementation: implementation.into(), role: Role::Peer, samples, render }
}

/// The peers' renders of `width x rows` pixels at pixel centres.
pub fn map_cases(noise: Noise, width: usize, rows: usize, cell: u32, seed: u32) -> Vec<Case> {
    use fastnoise_lite::{CellularDistanceFunction, CellularReturnType, FastNoiseLite, FractalType, NoiseType};
    use noise::{MultiFractal, NoiseFn};
    let freq = 1.0 / cell as f64;
    let n = width * rows;
    let mut v = Vec::new();
    // noise-rs
    match noise {
        Noise::Perlin => {
            let p = noise::Perlin::new(seed);
            v.push(case(
                "noise-rs Perlin".into(),
                "noise-rs",
                n,
                Box::new(move |out| fill::pixels(out, width, || (), |_, x, y| p.get([x * freq, y * freq]) as f32)),
            ));
        }
        Noise::Fbm { octaves } => {
            let f = noise::Fbm::<noise::Perlin>::new(seed)
                .set_octaves(octaves as usize)
                .set_frequency(freq)
                .set_lacunarity(2.0)
                .set_persistence(0.5);
            v.push(case(
                "noise-rs Fbm<Perlin>".into(),
                "noise-rs",
                n,
                Box::new(move |out| fill::pixels(out, width, || (), |_, x, y| f.get([x, y]) as f32)),
            ));
        }
        Noise::Cellular => {
            v.push(case(
                "noise-rs Worley".into(),
                "noise-rs",
                n,
                Box::new(move |out| {
                    // `Worley` holds an `Rc` (not `Sync`): one per task.
                    let make = || noise::Worley::new(seed).set_return_type(noise::core::worley::ReturnType::Distance);
                    fill::pixels(out, width, make, |w, x, y| w.get([x * freq, y * freq]) as f32)
                }),
            ));
        }
    }
    // fastnoise-lite
    let mut lite = FastNoiseLite::with_seed(seed as i32);
    lite.set_frequency(Some(freq as f32));
    let label = match noise {
        Noise::Perlin => {
            lite.set_noise_type(Some(NoiseType::Perlin));
            "fastnoise-lite Perlin"
        }
        Noise::Fbm { octaves } => {
            lite.set_noise_type(Some(NoiseType::Perlin));
            lite.set_fractal_type(Some(FractalType::FBm));
            lite.set_fractal_octaves(Some(octaves as i32));
            lite.set_fractal_lacunarity(Some(2.0));
            lite.set_fractal_gain(Some(0.5));
            "fastnoise-lite Perlin FBm"
        }
        Noise::Cellular => {
            lite.set_noise_type(Some(NoiseType::Cellular));
            lite.set_cellular_distance_function(Some(CellularDistanceFunction::Euclidean));
            lite.set_cellular_return_type(Some(CellularReturnType::Distance));
            "fastnoise-lite Cellular"
        }
    };
    v.push(case(
        label.into(),
        "fastnoise-lite",
        n,
        Box::new(move |out| fill::pixels(out, width, || (), |_, x, y| lite.get_noise_2d(x as f32, y as f32))),
    ));
    // simdnoise
    if let Some(kind) = simd::Kind::of(noise) {
        let f = freq as f32;
        v.push(case(
            format!("simdnoise {}", kind.label()),
            "simdnoise",
            n,
            Box::new(move |out| {
                fill::blocks(
                    out,
                    width,
                    || (),
                    |_, y0, block| {
                        for (r, row) in block.chunks_mut(width).enumerate() {
                            simd::row(kind, f, ((y0 + r) as f32 + 0.5) * f, row, seed as i32);
                        }
                    },
                )
            }),
        ));
    }
    // fastnoise2
    if let Some(node) = fn2::Node::new(noise) {
        let f = freq as f32;
        v.push(case(
            format!("fastnoise2 {}", fn2::label(noise)),
            "fastnoise2",
            n,
            Box::new(move |out| {
                fill::blocks(out, width, || (), |_, y0, block| node.grid(block, width, y0, f, seed as i32))
            }),
        ));
    }
    v
}

/// The peers' values at the points of `pts` (pixel coordinates).
pub fn point_cases(noise: Noise, pts: &Arc<Points>, cell: u32, seed: u32) -> Vec<Case> {
    use fastnoise_lite::{CellularDistanceFunction, CellularReturnType, FastNoiseLite, NoiseType};
    use noise::NoiseFn;
    let freq = 1.0 / cell as f64;
    let n = pts.xs.len();
    let mut v = Vec::new();
    match noise {
        Noise::Perlin => {
            let p = noise::Perlin::new(seed);
            let pts = pts.clone();
            v.push(case(
                "noise-rs Perlin".into(),
                "noise-rs",
                n,
                Box::new(move |out| {
                    fill::points(&pts.xs, &pts.ys, out, || (), |_, x, y| p.get([x * freq, y * freq]) as f32)
                }),
            ));
        }
        Noise::Cellular => {
            let pts = pts.clone();
            v.push(case(
                "noise-rs Worley".into(),
                "noise-rs",
                n,
                Box::new(move |out| {
                    let make = || noise::Worley::new(seed).set_return_type(noise::core::worley::ReturnType::Distance);
                    fill::points(&pts.xs, &pts.ys, out, make, |w, x, y| w.get([x * freq, y * freq]) as f32)
                }),
            ));
        }
        Noise::Fbm { .. } => {}
    }
    let mut lite = FastNoiseLite::with_seed(seed as i32);
    lite.set_frequency(Some(freq as f32));
    let label = match noise {
        Noise::Cellular => {
            lite.set_noise_type(Some(NoiseType::Cellular));
            lite.set_cellular_distance_function(Some(CellularDistanceFunction::Euclidean));
            lite.set_cellular_return_type(Some(CellularReturnType::Distance));
            "fastnoise-lite Cellular"
        }
        _ => {
            lite.set_noise_type(Some(NoiseType::Perlin));
            "fastnoise-lite Perlin"
        }
    };
    if !matches!(noise, Noise::Fbm { .. }) {
        let pts = pts.clone();
        v.push(case(
            label.into(),
            "fastnoise-lite",
            n,
            Box::new(move |out| {
                fill::points(&pts.xs, &pts.ys, out, || (), |_, x, y| lite.get_noise_2d(x as f32, y as f32))
            }),
        ));
    }
    if let Some(kind) = simd::Kind::of(noise) {
        let (pts, f) = (pts.clone(), freq as f32);
        v.push(case(
            format!("simdnoise {}", kind.label()),
            "simdnoise",
            n,
            Box::new(move |out| {
                fill::point_chunks(
                    &pts.xs,
                    &pts.ys,
                    out,
                    || (),
                    |_, xs, ys, o| simd::points(kind, f, xs, ys, o, seed as i32),
                )
            }),
        ));
    }
    if let Some(node) = fn2::Node::new(noise) {
        // FastNoise2 takes f32 positions in noise units: scaled once here, not timed.
        let xs: Arc<Vec<f32>> = Arc::new(pts.xs.iter().map(|&x| (x * freq) as f32).collect());
        let ys: Arc<Vec<f32>> = Arc::new(pts.ys.iter().map(|&y| (y * freq) as f32).collect());
        v.push(case(
            format!("fastnoise2 {}", fn2::label(noise)),
            "fastnoise2",
            n,
            Box::new(move |out| {
                fill::chunks(
                    out,
                    || (),
                    |_, at, o| node.positions(o, &xs[at..at + o.len()], &ys[at..at + o.len()], seed as i32),
                )
            }),
        ));
    }
    v
}

// ------------------------------------------------------------------------------ simdnoise

#[cfg(target_arch = "x86_64")]
mod simd {
    use super::Noise;
    use simdnoise::{CellDistanceFunction, CellReturnType};
    use std::arch::x86_64::*;

    /// simdnoise's default jitter of the cellular feature points.
    const JITTER: f32 = 0.25;

    #[derive(Debug, Clone, Copy)]
    pub enum Kind {
        Simplex,
        Fbm(u8),
        Cellular,
    }

    impl Kind {
        pub fn of(noise: Noise) -> Option<Kind> {
            Some(match noise {
                Noise::Perlin => Kind::Simplex,
                Noise::Fbm { octaves } => Kind::Fbm(octaves as u8),
                Noise::Cellular => Kind::Cellular,
            })
        }
        pub fn label(self) -> &'static str {
            match self {
                Kind::Simplex => "simplex (not Perlin)",
                Kind::Fbm(_) => "fbm of simplex (not Perlin)",
                Kind::Cellular => "cellular",
            }
        }
    }

    pub fn avx2() -> bool {
        is_x86_feature_detected!("avx2")
    }

    pub fn level() -> &'static str {
        if avx2() {
            "AVX2 functions, 8 lanes a call"
        } else {
            "scalar functions (no AVX2)"
        }
    }

    #[target_feature(enable = "avx2")]
    unsafe fn eval8(kind: Kind, x: __m256, y: __m256, seed: i32) -> __m256 {
        match kind {
            Kind::Simplex => simdnoise::avx2::simplex_2d(x, y, seed),
            Kind::Fbm(o) => simdnoise::avx2::fbm_2d(x, y, _mm256_set1_ps(2.0), _mm256_set1_ps(0.5), o, seed),
            Kind::Cellular => simdnoise::avx2::cellular_2d(
                x,
                y,
                CellDistanceFunction::Euclidean,
                CellReturnType::Distance,
                _mm256_set1_ps(JITTER),
                seed,
            ),
        }
    }

    fn eval1(kind: Kind, x: f32, y: f32, seed: i32) -> f32 {
        // SAFETY: the scalar functions have no CPU requirement.
        unsafe {
            match kind {
                Kind::Simplex => simdnoise::scalar::simplex_2d(x, y, seed),
                Kind::Fbm(o) => simdnoise::scalar::fbm_2d(x, y, 2.0, 0.5, o, seed),
                Kind::Cellular => simdnoise::scalar::cellular_2d(
                    x,
                    y,
                    CellDistanceFunction::Euclidean,
                    CellReturnType::Distance,
                    JITTER,
                    seed,
                ),
            }
        }
    }

    #[target_feature(enable = "avx2")]
    unsafe fn row_avx2(kind: Kind, freq: f32, y: f32, out: &mut [f32], seed: i32) {
        let f = _mm256_set1_ps(freq);
        let yv = _mm256_set1_ps(y);
        let lanes = _mm256_setr_ps(0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5);
        let mut i = 0;
        while i < out.len() {
            let x = _mm256_mul_ps(_mm256_add_ps(_mm256_set1_ps(i as f32), lanes), f);
            let v = eval8(kind, x, yv, seed);
            if i + 8 <= out.len() {
                _mm256_storeu_ps(out.as_mut_ptr().add(i), v);
            } else {
                let mut tmp = [0.0f32; 8];
                _mm256_storeu_ps(tmp.as_mut_ptr(), v);
                let rest = out.len() - i;
                out[i..].copy_from_slice(&tmp[..rest]);
            }
            i += 8;
        }
    }

    #[target_feature(enable = "avx2")]
    unsafe fn points_avx2(kind: Kind, freq: f32, xs: &[f64], ys: &[f64], out: &mut [f32], seed: i32) {
        let mut i = 0;
        while i < out.len() {
            let k = (out.len() - i).min(8);
            let (mut x, mut y) = ([0.0f32; 8], [0.0f32; 8]);
            for j in 0..k {
                x[j] = xs[i + j] as f32 * freq;
                y[j] = ys[i + j] as f32 * freq;
            }
            let v = eval8(kind, _mm256_loadu_ps(x.as_ptr()), _mm256_loadu_ps(y.as_ptr()), seed);
            let mut tmp = [0.0f32; 8];
            _mm256_storeu_ps(tmp.as_mut_ptr(), v);
            out[i..i + k].copy_from_slice(&tmp[..k]);
            i += 8;
        }
    }

    /// One row: pixel centres `x = i + 0.5` scaled by `freq`, at noise-space `y`.
    pub fn row(kind: Kind, freq: f32, y: f32, out: &mut [f32], seed: i32) {
        if avx2() {
            // SAFETY: AVX2 was detected.
            unsafe { row_avx2(kind, freq, y, out, seed) }
        } else {
            for (i, o) in out.iter_mut().enumerate() {
                *o = eval1(kind, (i as f32 + 0.5) * freq, y, seed);
            }
        }
    }

    /// Values at pixel coordinates `(xs[i], ys[i])`.
    pub fn points(kind: Kind, freq: f32, xs: &[f64], ys: &[f64], out: &mut [f32], seed: i32) {
        if avx2() {
            // SAFETY: AVX2 was detected.
            unsafe { points_avx2(kind, freq, xs, ys, out, seed) }
        } else {
            for ((o, &x), &y) in out.iter_mut().zip(xs).zip(ys) {
                *o = eval1(kind, x as f32 * freq, y as f32 * freq, seed);
            }
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod simd {
    use super::Noise;

    #[derive(Debug, Clone, Copy)]
    pub enum Kind {}

    impl Kind {
        pub fn of(_: Noise) -> Option<Kind> {
            None
        }
        pub fn label(self) -> &'static str {
            match self {}
        }
    }

    pub fn level() -> &'static str {
        "not built (x86_64 only)"
    }

    pub fn row(kind: Kind, _: f32, _: f32, _: &mut [f32], _: i32) {
        match kind {}
    }

    pub fn points(kind: Kind, _: f32, _: &[f64], _: &[f64], _: &mut [f32], _: i32) {
        match kind {}
    }
}

// ----------------------------------------------------------------------------- fastnoise2

#[cfg(feature = "fastnoise2")]
mod fn2 {
    use super::Noise;
    use fastnoise2::generator::cellular::CellularDistanceReturnType;
    use fastnoise2::generator::prelude::*;
    use fastnoise2::generator::DistanceFunction;
    use fastnoise2::SafeNode;

    pub struct Node(SafeNode);

    impl Node {
        pub fn new(noise: Noise) -> Option<Node> {
            let node = match noise {
                Noise::Perlin => perlin().build(),
                Noise::Fbm { octaves } => perlin().fbm(0.5, 0.0, octaves as i32, 2.0).build(),
                Noise::Cellular => {
                    cellular_distance(1.0, DistanceFunction::Euclidean, 0, 1, CellularDistanceReturnType::Index0)
                        .build()
                }
            };
            Some(Node(node.0))
        }

        /// Rows `y0..` of a grid `width` wide into `block`.
        pub fn grid(&self, block: &mut [f32], width: usize, y0: usize, freq: f32, seed: i32) {
            let rows = block.len() / width;
            self.0.gen_uniform_grid_2d(block, 0, y0 as i32, width as i32, rows as i32, freq, seed);
        }

        /// Values at positions already in noise units.
        pub fn positions(&self, out: &mut [f32], xs: &[f32], ys: &[f32], seed: i32) {
            self.0.gen_position_array_2d(out, xs, ys, 0.0, 0.0, seed);
        }
    }

    pub fn label(noise: Noise) -> &'static str {
        match noise {
            Noise::Perlin => "Perlin",
            Noise::Fbm { .. } => "FractalFBm<Perlin>",
            Noise::Cellular => "CellularDistance",
        }
    }

    pub fn detail() -> String {
        let level = perlin().build().0.get_simd_level();
        // FastSIMD's level bit flags (FastSIMD.h of FastNoise2 0.10).
        let name = match level {
            l if l >= 1 << 16 => "NEON",
            l if l >= 1 << 9 => "AVX-512",
            l if l >= 1 << 8 => "AVX2",
            l if l >= 1 << 7 => "AVX",
            l if l >= 1 << 5 => "SSE4.1/4.2",
            l if l >= 1 << 2 => "SSE2/SSE3/SSSE3",
            _ => "scalar",
        };
        format!("FastSIMD level {level} ({name}), runtime dispatch")
    }
}

#[cfg(not(feature = "fastnoise2"))]
mod fn2 {
    use super::Noise;

    pub enum Node {}

    impl Node {
        pub fn new(_: Noise) -> Option<Node> {
            None
        }
        pub fn grid(&self, _: &mut [f32], _: usize, _: usize, _: f32, _: i32) {
            match *self {}
        }
        pub fn positions(&self, _: &mut [f32], _: &[f32], _: &[f32], _: i32) {
            match *self {}
        }
    }

    pub fn label(_: Noise) -> &'static str {
        ""
    }

    pub fn detail() -> String {
        "not built (cargo feature `fastnoise2` of wangnoise-bench; see docs/PERFORMANCE.md)".into()
    }
}
