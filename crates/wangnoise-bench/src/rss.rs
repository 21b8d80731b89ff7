//! Peak memory of generating a large map: a child process (the current executable with a
//! hidden argument) renders the `size x size` Perlin Wang map with `raster::render_region` on
//! all threads and prints its peak resident set (`VmHWM` of /proc/self/status); the parent
//! reports it relative to the output's size (16384^2 f32 = 1 GiB). A fresh process, so that
//! nothing else the suite allocated counts.

use crate::cases::{Setup, SEED};
use serde::Serialize;
use std::ffi::OsString;
use std::process::Command;
use std::time::Instant;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath};
use wangnoise::raster::{check_memory, render_region, DEFAULT_MEMORY_LIMIT};

/// The line the child prints, before its `key=value` fields.
const TAG: &str = "wangnoise-bench-rss";

#[derive(Debug, Clone, Serialize)]
pub struct RssReport {
    pub size: usize,
    /// `size^2 * 4` bytes.
    pub output_bytes: u64,
    /// The child's peak resident set after rendering.
    pub peak_rss_bytes: u64,
    /// Its resident set before rendering (the executable, libraries, the thread pool).
    pub baseline_rss_bytes: u64,
    /// `peak_rss_bytes / output_bytes`.
    pub peak_over_output: f64,
    /// Wall time of the render in the child.
    pub render_s: f64,
}

fn status_kib(field: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Refuses sizes the library would refuse (the estimate with the default 4 GiB limit).
pub fn check(size: usize) -> Result<(), String> {
    check_memory("benchmark map", size as u64, size as u64, 1, DEFAULT_MEMORY_LIMIT).map_err(|e| e.to_string())
}

/// The child's work: render, then print the tagged line on stdout.
pub fn child(size: usize) -> Result<(), String> {
    check(size)?;
    let s = Setup::new(size);
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin").expect("perlin"), s.cell, SEED);
    let field = Field::new(&spec, &Addressing::WangMap(s.tiling)).map_err(|e| e.to_string())?;
    rayon::broadcast(|_| ()); // start the pool's threads before the baseline
    let before = status_kib("VmRSS:").unwrap_or(0);
    let start = Instant::now();
    let map = render_region(&field, 0, 0, size, size, RenderPath::Optimized, None);
    let secs = start.elapsed().as_secs_f64();
    std::hint::black_box(&map);
    let hwm = status_kib("VmHWM:").ok_or("no VmHWM in /proc/self/status (Linux only)")?;
    println!("{TAG} size={size} baseline_kib={before} vmhwm_kib={hwm} render_s={secs}");
    Ok(())
}

/// Runs `command` followed by the size (e.g. `wangnoise bench --rss-child`) and reads its line.
pub fn measure(size: usize, command: &[OsString]) -> Result<RssReport, String> {
    check(size)?;
    let (program, args) = command.split_first().ok_or("no command for the memory measurement")?;
    let out = Command::new(program)
        .args(args)
        .arg(size.to_string())
        .output()
        .map_err(|e| format!("could not start {program:?} for the memory measurement: {e}"))?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!(
            "the memory measurement ({program:?} {args:?} {size}) failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let line = stdout.lines().find(|l| l.starts_with(TAG)).ok_or_else(|| format!("no '{TAG}' line in: {stdout}"))?;
    let field = |k: &str| -> Result<f64, String> {
        line.split_whitespace()
            .find_map(|t| t.strip_prefix(k).and_then(|v| v.strip_prefix('=')))
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| format!("no {k} in '{line}'"))
    };
    let output_bytes = (size * size * 4) as u64;
    let peak = field("vmhwm_kib")? as u64 * 1024;
    Ok(RssReport {
        size,
        output_bytes,
        peak_rss_bytes: peak,
        baseline_rss_bytes: field("baseline_kib")? as u64 * 1024,
        peak_over_output: peak as f64 / output_bytes as f64,
        render_s: field("render_s")?,
    })
}
