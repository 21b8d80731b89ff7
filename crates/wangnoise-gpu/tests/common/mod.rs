//! Shared by the GPU tests: the device, or a clear failure.
#![allow(dead_code)]

use wangnoise_gpu::Gpu;

/// The shared device. Without an adapter the tests fail with the reason, unless
/// `WANGNOISE_GPU_TESTS=skip` asks explicitly to skip them.
pub fn gpu() -> Option<&'static Gpu> {
    match Gpu::shared() {
        Ok(g) => {
            static ONCE: std::sync::Once = std::sync::Once::new();
            ONCE.call_once(|| eprintln!("GPU tests on {}", g.adapter_name()));
            Some(g)
        }
        Err(e) => {
            if std::env::var("WANGNOISE_GPU_TESTS").as_deref() == Ok("skip") {
                eprintln!("GPU test skipped (WANGNOISE_GPU_TESTS=skip): {e}");
                None
            } else {
                panic!("{e}\nThe GPU tests need an adapter (lavapipe will do); set WANGNOISE_GPU_TESTS=skip to skip them explicitly.");
            }
        }
    }
}

/// A small deterministic generator for test inputs: the core's SplitMix64 plus test helpers.
pub struct Rng(wangnoise::hash::SplitMix64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(wangnoise::hash::SplitMix64::new(seed))
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }
    pub fn u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }
    pub fn below(&mut self, n: u32) -> u32 {
        self.0.below(n)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: i32, hi: i32) -> i32 {
        lo + self.below((hi - lo) as u32) as i32
    }
    pub fn unit(&mut self) -> f32 {
        (self.u32() >> 8) as f32 / 16777216.0
    }
}
