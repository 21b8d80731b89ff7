//! Runtime CPU-feature dispatch for the hot loops.
//!
//! Kernels are written once as plain Rust loops that the compiler vectorizes; `dispatch!` calls
//! the widest instantiation this CPU supports (AVX-512, AVX2, else the baseline SSE2 build). Only
//! IEEE add, sub and mul are used and the compiler never fuses them into FMAs, so every level
//! gives bit-identical results (tested).

use std::sync::OnceLock;

/// Instruction-set level of a kernel instantiation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// The baseline x86-64 build (SSE2), or any other architecture.
    Baseline,
    /// AVX2.
    Avx2,
    /// AVX-512 (with AVX2).
    Avx512,
}

impl Level {
    /// The level in words, for reports ("AVX2").
    pub fn name(self) -> &'static str {
        match self {
            Level::Baseline => "baseline (SSE2)",
            Level::Avx2 => "AVX2",
            Level::Avx512 => "AVX-512",
        }
    }
}

/// The widest level this CPU supports (detected once). `WANGNOISE_SIMD=baseline|avx2` caps it.
pub fn level() -> Level {
    static LEVEL: OnceLock<Level> = OnceLock::new();
    *LEVEL.get_or_init(|| {
        let detected = detect();
        match std::env::var("WANGNOISE_SIMD").as_deref() {
            Ok("baseline") => Level::Baseline,
            Ok("avx2") => detected.min(Level::Avx2),
            _ => detected,
        }
    })
}

/// Every level this CPU can run, for tests that compare them.
pub fn available() -> Vec<Level> {
    let d = detect();
    [Level::Baseline, Level::Avx2, Level::Avx512].into_iter().filter(|&l| l <= d).collect()
}

fn detect() -> Level {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return Level::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return Level::Avx2;
        }
    }
    Level::Baseline
}

/// Ask for the cache lines of `v` (a hint: it never faults), ahead of a pass that will read
/// them after other work.
#[inline]
pub fn prefetch<T>(v: &[T]) {
    #[cfg(target_arch = "x86_64")]
    {
        let p = v.as_ptr().cast::<i8>();
        for line in (0..std::mem::size_of_val(v)).step_by(64) {
            // SAFETY: a prefetch is a hint and never faults; the address lies inside `v`.
            unsafe { std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p.wrapping_add(line)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = v;
}

/// A buffer of `f32` whose first element sits on a 64-byte boundary (a cache line, one AVX-512
/// vector). The allocator aligns to 16 bytes, so most 64-byte loads from a plain `Vec` straddle
/// two cache lines; kernels that read a table many times keep it here. (Measured: better
/// gradient's row tables, aligned, took its map from 1.43 to 1.13 ns a sample.)
#[derive(Debug, Default)]
pub struct AlignedVec {
    buf: Vec<f32>,
    start: usize,
    len: usize,
}

impl AlignedVec {
    /// `len` zeros.
    pub fn zeroed(len: usize) -> Self {
        let mut v = AlignedVec::default();
        v.resize_zeroed(len);
        v
    }

    /// Makes it `len` zeros (reusing the allocation where it is large enough).
    pub fn resize_zeroed(&mut self, len: usize) {
        const LANES: usize = 16;
        self.buf.clear();
        self.buf.resize(len + LANES, 0.0);
        self.start = self.buf.as_ptr().align_offset(64).min(LANES);
        self.len = len;
    }
}

impl std::ops::Deref for AlignedVec {
    type Target = [f32];
    fn deref(&self) -> &[f32] {
        &self.buf[self.start..self.start + self.len]
    }
}

impl std::ops::DerefMut for AlignedVec {
    fn deref_mut(&mut self) -> &mut [f32] {
        &mut self.buf[self.start..self.start + self.len]
    }
}

/// Define `$name(level, args...)` that runs the `#[inline(always)]` kernel `$kernel` compiled
/// for the given level.
#[macro_export]
#[doc(hidden)]
macro_rules! multiversion {
    ($vis:vis fn $name:ident => $kernel:ident ( $($arg:ident : $ty:ty),* $(,)? )) => {
        // The kernel's arguments plus the level: as many as the kernel needs.
        #[allow(clippy::too_many_arguments)]
        $vis fn $name(level: $crate::simd::Level, $($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f,avx2")]
                unsafe fn avx512($($arg: $ty),*) { $kernel($($arg),*) }
                #[target_feature(enable = "avx2")]
                unsafe fn avx2($($arg: $ty),*) { $kernel($($arg),*) }
                match level {
                    // SAFETY: `level` never exceeds what `simd::detect` found on this CPU.
                    $crate::simd::Level::Avx512 => return unsafe { avx512($($arg),*) },
                    $crate::simd::Level::Avx2 => return unsafe { avx2($($arg),*) },
                    $crate::simd::Level::Baseline => {}
                }
            }
            // Elsewhere (wasm32) every level runs the kernel as compiled.
            #[cfg(not(target_arch = "x86_64"))]
            let _ = level;
            $kernel($($arg),*)
        }
    };
}

#[cfg(test)]
mod tests {
    use super::AlignedVec;

    #[test]
    fn aligned_vec_starts_on_a_cache_line_at_every_length() {
        let mut v = AlignedVec::default();
        assert!(v.is_empty());
        for len in [1, 15, 16, 17, 1000, 40000, 3] {
            v.resize_zeroed(len);
            assert_eq!(v.len(), len);
            assert_eq!(v.as_ptr() as usize % 64, 0, "length {len}");
            assert!(v.iter().all(|&x| x == 0.0));
            v[len - 1] = 1.0;
        }
        let w = AlignedVec::zeroed(100);
        assert_eq!((w.len(), w.as_ptr() as usize % 64), (100, 0));
    }
}
