//! The wangnoise benchmark suite, one implementation behind `wangnoise bench [--json]` and
//! `cargo bench -p wangnoise-bench`: Wang maps against unbounded noise and peer libraries on the
//! same image, fBm, point evaluation, Gabor noise against a straightforward per-pixel
//! implementation, Worley noise, scaling with the pixel count, peak memory, 1 thread against
//! all. Ratios and throughput, side by side in one run; consistency checks on the outputs in
//! the same run. No timed assertion anywhere.
//!
//! - [`cases`]: what is measured; [`peers`]: adapters for the peers; [`lagae`]: the per-pixel
//!   Gabor reference; [`fill`]: the shared parallel loops;
//! - [`timing`]: interleaved rounds; [`machine`]: the header's facts; [`report`]: text and JSON;
//! - [`scaling`]: time against pixels with a least-squares fit; [`rss`]: peak resident memory.

pub mod cases;
pub mod fill;
pub mod lagae;
pub mod machine;
pub mod peers;
pub mod report;
pub mod rss;
pub mod scaling;
pub mod timing;

use cases::{Check, Outputs, Setup};
use serde::Serialize;
use std::ffi::OsString;

pub use report::{text, Report};

/// What to run.
#[derive(Debug, Clone)]
pub struct Options {
    /// Image side, a multiple of 64 (default 2048).
    pub size: usize,
    /// Timed rounds per case (default 5).
    pub reps: usize,
    /// Warm-up runs per case and thread count (default 2).
    pub warmup: usize,
    /// Only groups whose name contains this text (or one of several separated by `|`).
    pub filter: Option<String>,
    /// The larger thread count (default: all logical CPUs); 1 thread is always measured.
    pub threads: Option<usize>,
    /// Run the scaling series up to this side (a power of two; `None`: not run).
    pub scaling_max: Option<usize>,
    /// Measure the peak memory of a map of this side in a child process.
    pub rss: Option<RssRun>,
}

/// The memory measurement: the side, and the command that runs [`rss::child`] when the side is
/// appended (e.g. `["/path/wangnoise", "bench", "--rss-child"]`).
#[derive(Debug, Clone)]
pub struct RssRun {
    pub size: usize,
    pub command: Vec<OsString>,
}

impl Default for Options {
    fn default() -> Self {
        Options { size: 2048, reps: 5, warmup: 2, filter: None, threads: None, scaling_max: None, rss: None }
    }
}

/// Default largest side of the scaling series.
pub const SCALING_MAX: usize = 8192;
/// Default side of the memory measurement (1 GiB of f32 output).
pub const RSS_SIZE: usize = 16384;
/// Largest image side of the suite (its buffers are allocated per group).
pub const MAX_SIZE: usize = 8192;

/// A refused option: which, the value, what is accepted (callers name it as their flag or
/// variable).
#[derive(Debug, Clone, PartialEq)]
pub struct BadOption {
    pub option: &'static str,
    pub value: String,
    pub accepted: String,
}

/// Checks every option before any work starts.
pub fn validate(o: &Options) -> Result<(), BadOption> {
    let bad = |option, value: &dyn std::fmt::Display, accepted: String| {
        Err(BadOption { option, value: value.to_string(), accepted })
    };
    if o.size < 64 || o.size % 64 != 0 || o.size > MAX_SIZE {
        return bad("size", &o.size, format!("accepted: a multiple of 64 from 64 to {MAX_SIZE}"));
    }
    if !(1..=1000).contains(&o.reps) {
        return bad("reps", &o.reps, "accepted: 1 to 1000".into());
    }
    if o.warmup > 100 {
        return bad("warmup", &o.warmup, "accepted: 0 to 100".into());
    }
    if let Some(t) = o.threads {
        if !(1..=1024).contains(&t) {
            return bad("threads", &t, "accepted: 1 to 1024".into());
        }
    }
    if let Some(m) = o.scaling_max {
        if !(256..=16384).contains(&m) || !m.is_power_of_two() {
            return bad("scaling-max", &m, "accepted: a power of two from 256 to 16384".into());
        }
    }
    if let Some(r) = &o.rss {
        let max = max_rss_size();
        if r.size < 64 || r.size % 64 != 0 || rss::check(r.size).is_err() {
            return bad(
                "rss-size",
                &r.size,
                format!("accepted: a multiple of 64 from 64 to {max} (the largest map within the library's default memory limit of 4096 MiB)"),
            );
        }
    }
    if let Some(f) = &o.filter {
        let s = Setup::new(o.size);
        let names: Vec<String> = cases::group_names(&s);
        if !names.iter().any(|n| filter_matches(f, n)) {
            return bad(
                "filter",
                &format!("'{f}'"),
                format!("no group's name contains it; groups: {}", names.join("; ")),
            );
        }
    }
    Ok(())
}

/// Whether group `name` contains one of the filter's `|`-separated texts (so that groups to be
/// compared run side by side: `perlin|better-gradient`).
fn filter_matches(filter: &str, name: &str) -> bool {
    filter.split('|').any(|f| name.contains(f))
}

#[cfg(test)]
#[test]
fn filters_separated_by_bars() {
    assert!(filter_matches("perlin|better-gradient", "better-gradient"));
    assert!(filter_matches("perlin|better-gradient", "points: perlin"));
    assert!(!filter_matches("perlin|better-gradient", "gabor, 64 impulses"));
    assert!(filter_matches("gabor, 64", "gabor, 64 impulses"));
}

/// The largest multiple of 64 that `raster::check_memory` accepts with its default limit.
pub fn max_rss_size() -> usize {
    let mut s = 64;
    while rss::check(s + 64).is_ok() {
        s += 64;
    }
    s
}

/// Progress: step `index` of `total` is starting; `label` says what.
pub struct Step<'a> {
    pub index: usize,
    pub total: usize,
    pub label: &'a str,
}

#[derive(Debug, Clone, Serialize)]
pub struct Settings {
    pub size: usize,
    pub cell: u32,
    pub colors: u32,
    pub tile_size: u32,
    pub fbm_octaves: u32,
    pub points: usize,
    pub reps: usize,
    pub warmup: usize,
    pub filter: Option<String>,
    /// Thread counts measured, ascending (1 first).
    pub threads: Vec<usize>,
}

/// Runs the suite. Errors: a refused option (see [`validate`]), a failed thread pool or memory
/// child. The consistency checks' results are in the report (`all_checks_pass`).
pub fn run(o: &Options, progress: &mut dyn FnMut(Step)) -> Result<Report, String> {
    validate(o).map_err(|b| format!("invalid {} {}: {}", b.option, b.value, b.accepted))?;
    let mut machine = machine::detect();
    let setup = Setup::new(o.size);
    let all = o.threads.unwrap_or(machine.logical_cpus);
    let counts: Vec<usize> = if all > 1 { vec![1, all] } else { vec![1] };
    let pools: Vec<rayon::ThreadPool> = counts
        .iter()
        .map(|&n| rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(|e| format!("thread pool: {e}")))
        .collect::<Result<_, _>>()?;
    let groups: Vec<cases::Group> = cases::groups(&setup)
        .into_iter()
        .filter(|g| o.filter.as_ref().map_or(true, |f| filter_matches(f, &g.name)))
        .collect();
    let scaling_sizes = o.scaling_max.map(scaling::sizes).unwrap_or_default();
    let total = groups.len() * pools.len() + scaling_sizes.len() + o.rss.is_some() as usize;
    let mut step = 0;

    let mut reports = Vec::new();
    let mut checks: Vec<Check> = Vec::new();
    for g in &groups {
        // Every case's buffer, allocated once before its warm-up and reused by every run.
        let mut bufs: Vec<Vec<f32>> = g.cases.iter().map(|c| vec![0.0f32; c.samples]).collect();
        let mut timings: Vec<Vec<report::Timing>> = vec![Vec::new(); g.cases.len()];
        for (pool, &n) in pools.iter().zip(&counts) {
            let label = format!("{} ({n} thr)", g.name);
            progress(Step { index: step, total, label: &label });
            step += 1;
            for (k, m) in timing::time_group(pool, &g.cases, &mut bufs, o.warmup, o.reps).into_iter().enumerate() {
                timings[k].push(report::Timing::new(n, g.cases[k].samples, m));
            }
        }
        let outputs = Outputs { variants: g.cases.iter().map(|c| c.variant.as_str()).collect(), data: &bufs };
        checks.extend(cases::checks(g, &outputs));
        let finite = g.cases.iter().zip(&bufs).filter(|(_, b)| b.iter().any(|v| !v.is_finite()));
        let bad: Vec<&str> = finite.map(|(c, _)| c.variant.as_str()).collect();
        checks.push(Check {
            group: g.name.clone(),
            what: if bad.is_empty() {
                "every case's output is finite".into()
            } else {
                format!("every case's output is finite (not: {})", bad.join(", "))
            },
            pass: bad.is_empty(),
            max_abs_diff: None,
            bit_identical: None,
        });
        reports.push(report::group_report(g, timings));
    }

    let scaling = match o.scaling_max {
        Some(max) => {
            let pool = pools.last().expect("a pool");
            Some(scaling::run(pool, max, o.warmup, o.reps, &mut |size| {
                let label = format!("scaling, {size}^2");
                progress(Step { index: step, total, label: &label });
                step += 1;
            }))
        }
        None => None,
    };
    let rss = match &o.rss {
        Some(r) => {
            let label = format!("peak memory, {}^2 map (child process)", r.size);
            progress(Step { index: step, total, label: &label });
            Some(rss::measure(r.size, &r.command)?)
        }
        None => None,
    };
    machine.load_average_end = machine::load_average();
    let all_checks_pass = checks.iter().all(|c| c.pass);
    Ok(Report {
        format: "wangnoise-bench",
        version: 1,
        machine,
        peers: peers::list(),
        settings: Settings {
            size: setup.size,
            cell: setup.cell,
            colors: setup.tiling.colors,
            tile_size: setup.tiling.tile_size,
            fbm_octaves: setup.fbm_octaves(),
            points: setup.points(),
            reps: o.reps,
            warmup: o.warmup,
            filter: o.filter.clone(),
            threads: counts,
        },
        groups: reports,
        checks,
        all_checks_pass,
        scaling,
        rss,
    })
}
