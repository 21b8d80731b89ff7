//! The machine facts printed in the report's header.

use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct Features {
    pub avx512f: bool,
    pub avx2: bool,
    pub fma: bool,
}

#[derive(Debug, Clone, Serialize)]
pub struct Machine {
    /// `model name` from /proc/cpuinfo ("unknown" elsewhere).
    pub cpu: String,
    pub arch: &'static str,
    pub os: &'static str,
    /// Detected at run time (`is_x86_feature_detected!`; all false off x86_64).
    pub features: Features,
    /// The SIMD level wangnoise's kernels run at (`wangnoise::simd::level()`).
    pub wangnoise_simd: &'static str,
    /// `std::thread::available_parallelism()`.
    pub logical_cpus: usize,
    /// Threads of rayon's global pool (the suite builds its own pools of the counts measured).
    pub rayon_threads: usize,
    /// /proc/loadavg's 1, 5 and 15 minute averages when the run started and ended (empty where
    /// unavailable).
    pub load_average_start: Vec<f64>,
    pub load_average_end: Vec<f64>,
    /// "release" or "debug" (debug builds are not worth timing).
    pub build: &'static str,
    pub wangnoise_version: &'static str,
}

pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':').map(|(_, v)| v.trim().to_string()))
        })
        .unwrap_or_else(|| "unknown".into())
}

pub fn features() -> Features {
    #[cfg(target_arch = "x86_64")]
    {
        Features {
            avx512f: std::arch::is_x86_feature_detected!("avx512f"),
            avx2: std::arch::is_x86_feature_detected!("avx2"),
            fma: std::arch::is_x86_feature_detected!("fma"),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        Features { avx512f: false, avx2: false, fma: false }
    }
}

pub fn load_average() -> Vec<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).filter_map(|t| t.parse().ok()).collect())
        .unwrap_or_default()
}

pub fn logical_cpus() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The facts at the start of a run (`load_average_end` is filled in at the end).
pub fn detect() -> Machine {
    Machine {
        cpu: cpu_model(),
        arch: std::env::consts::ARCH,
        os: std::env::consts::OS,
        features: features(),
        wangnoise_simd: wangnoise::simd::level().name(),
        logical_cpus: logical_cpus(),
        rayon_threads: rayon::current_num_threads(),
        load_average_start: load_average(),
        load_average_end: Vec::new(),
        build: if cfg!(debug_assertions) { "debug" } else { "release" },
        wangnoise_version: env!("CARGO_PKG_VERSION"),
    }
}
