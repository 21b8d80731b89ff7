//! The report: one serde structure, printed as text (Markdown tables) or JSON. The JSON schema
//! is documented in docs/PERFORMANCE.md.

use crate::cases::{Check, Group, GroupKind, Role};
use crate::machine::Machine;
use crate::peers::PeerInfo;
use crate::rss::RssReport;
use crate::scaling::ScalingReport;
use crate::timing::Measured;
use crate::Settings;
use serde::Serialize;
use std::fmt::Write;

#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Always "wangnoise-bench".
    pub format: &'static str,
    /// Schema version (1).
    pub version: u32,
    pub machine: Machine,
    pub peers: Vec<PeerInfo>,
    pub settings: Settings,
    pub groups: Vec<GroupReport>,
    pub checks: Vec<Check>,
    pub all_checks_pass: bool,
    pub scaling: Option<ScalingReport>,
    pub rss: Option<RssReport>,
}

#[derive(Debug, Clone, Serialize)]
pub struct GroupReport {
    pub name: String,
    pub kind: GroupKind,
    /// Map groups: image width and rows timed; point groups: width 0, rows = points.
    pub width: usize,
    pub rows: usize,
    pub cases: Vec<CaseReport>,
    pub ratios: Vec<Ratio>,
}

#[derive(Debug, Clone, Serialize)]
pub struct CaseReport {
    pub variant: String,
    pub implementation: String,
    pub role: Role,
    /// Samples per run.
    pub samples: usize,
    /// One per thread count, ascending.
    pub timings: Vec<Timing>,
    /// Median time on 1 thread / median time on the most threads (above 1: faster with more
    /// threads); absent when only 1 thread was measured.
    pub speedup: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Timing {
    pub threads: usize,
    pub median_ns_per_sample: f64,
    pub min_ns_per_sample: f64,
    /// From the median.
    pub msamples_per_s: f64,
}

impl Timing {
    pub fn new(threads: usize, samples: usize, m: Measured) -> Timing {
        let per = |s: f64| s * 1e9 / samples as f64;
        Timing {
            threads,
            median_ns_per_sample: per(m.median_s),
            min_ns_per_sample: per(m.min_s),
            msamples_per_s: samples as f64 / m.median_s / 1e6,
        }
    }
}

/// `numerator / denominator` of median times per sample (below 1: the numerator is faster).
#[derive(Debug, Clone, Serialize)]
pub struct Ratio {
    pub label: String,
    pub numerator: String,
    pub denominator: String,
    pub values: Vec<RatioValue>,
}

#[derive(Debug, Clone, Serialize)]
pub struct RatioValue {
    pub threads: usize,
    pub ratio: f64,
}

/// A group's cases with their timings, and the ratios that apply to it.
pub fn group_report(g: &Group, timings: Vec<Vec<Timing>>) -> GroupReport {
    let cases: Vec<CaseReport> = g
        .cases
        .iter()
        .zip(timings)
        .map(|(c, t)| {
            let speedup = match (t.first(), t.last()) {
                (Some(a), Some(b)) if t.len() > 1 => Some(a.median_ns_per_sample / b.median_ns_per_sample),
                _ => None,
            };
            CaseReport {
                variant: c.variant.clone(),
                implementation: c.implementation.clone(),
                role: c.role,
                samples: c.samples,
                timings: t,
                speedup,
            }
        })
        .collect();
    let ratios = ratios(g.kind, &cases);
    GroupReport { name: g.name.clone(), kind: g.kind, width: g.width, rows: g.rows, cases, ratios }
}

fn ratios(kind: GroupKind, cases: &[CaseReport]) -> Vec<Ratio> {
    let mut rules: Vec<(String, String, String)> = Vec::new();
    let mut rule = |label: &str, a: &str, b: &str| rules.push((label.into(), a.into(), b.into()));
    let peers: Vec<&str> = cases.iter().filter(|c| c.role == Role::Peer).map(|c| c.variant.as_str()).collect();
    match kind {
        GroupKind::Map => {
            rule("Wang / unbounded, default path", "wang default", "unbounded default");
            rule("Wang / unbounded, optimized path", "wang optimized", "unbounded optimized");
            rule("Wang optimized / unbounded default", "wang optimized", "unbounded default");
            rule("optimized / default, unbounded", "unbounded optimized", "unbounded default");
            rule("optimized / default, Wang", "wang optimized", "wang default");
            rule("fresh buffer / reused buffer, Wang optimized", "wang optimized, fresh buffer", "wang optimized");
            rule(
                "assembled from the map / copy into a fresh buffer",
                "assembled from the map",
                "copy into a fresh buffer",
            );
            rule(
                "assembled from the map / copy into the reused buffer",
                "assembled from the map",
                "copy into the reused buffer",
            );
            rule(
                "assembled into the reused buffer / copy into the reused buffer",
                "assembled into the reused buffer",
                "copy into the reused buffer",
            );
            rule("assembled from the map / evaluated directly", "assembled from the map", "evaluated directly");
            rule("our unbounded default / per-pixel Lagae", "unbounded default", "per-pixel Lagae");
            rule("our Wang optimized / per-pixel Lagae", "wang optimized", "per-pixel Lagae");
            for p in &peers {
                rule(&format!("our Wang optimized / {p}"), "wang optimized", p);
                rule(&format!("our unbounded optimized / {p}"), "unbounded optimized", p);
            }
        }
        GroupKind::Points => {
            rule("Wang plane / unbounded", "wang plane", "unbounded");
            for p in &peers {
                rule(&format!("our Wang plane / {p}"), "wang plane", p);
                rule(&format!("our unbounded / {p}"), "unbounded", p);
            }
        }
    }
    let find = |v: &str| cases.iter().find(|c| c.variant == v);
    rules
        .into_iter()
        .filter_map(|(label, a, b)| {
            let (ca, cb) = (find(&a)?, find(&b)?);
            let values = ca
                .timings
                .iter()
                .zip(&cb.timings)
                .map(|(ta, tb)| RatioValue {
                    threads: ta.threads,
                    ratio: ta.median_ns_per_sample / tb.median_ns_per_sample,
                })
                .collect();
            Some(Ratio { label, numerator: a, denominator: b, values })
        })
        .collect()
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

fn loads(v: &[f64]) -> String {
    if v.is_empty() {
        "unknown".into()
    } else {
        v.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>().join(" ")
    }
}

/// The report as text: a header with the machine, then per group a Markdown table and its
/// ratios, then the checks, scaling and memory.
pub fn text(r: &Report) -> String {
    let mut s = String::new();
    let m = &r.machine;
    let st = &r.settings;
    let _ = writeln!(s, "# wangnoise bench");
    let _ = writeln!(s);
    let _ = writeln!(s, "- CPU: {} ({} {}), {} logical CPUs", m.cpu, m.os, m.arch, m.logical_cpus);
    let _ = writeln!(
        s,
        "- CPU features: avx512f {}, avx2 {}, fma {}; wangnoise SIMD level: {}",
        yes(m.features.avx512f),
        yes(m.features.avx2),
        yes(m.features.fma),
        m.wangnoise_simd
    );
    let _ = writeln!(
        s,
        "- build: {}; wangnoise {}; rayon global pool {} threads; measured on {} thread(s)",
        m.build,
        m.wangnoise_version,
        m.rayon_threads,
        st.threads.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(" and ")
    );
    let _ = writeln!(
        s,
        "- load average (1, 5, 15 min): {} at start, {} at end",
        loads(&m.load_average_start),
        loads(&m.load_average_end)
    );
    let _ = writeln!(
        s,
        "- image {0}x{0} f32, cell {1} px, Wang map K = {2} with tiles of {3} px; fBm {4} octaves; {5} points; \
         median (min) of {6} interleaved rounds after {7} warm-up runs{8}",
        st.size,
        st.cell,
        st.colors,
        st.tile_size,
        st.fbm_octaves,
        st.points,
        st.reps,
        st.warmup,
        st.filter.as_ref().map(|f| format!("; filter '{f}'")).unwrap_or_default()
    );
    let peers: Vec<String> = r
        .peers
        .iter()
        .map(|p| if p.enabled { format!("{} ({})", p.version, p.detail) } else { format!("{}: {}", p.name, p.detail) })
        .collect();
    let _ = writeln!(s, "- peers: {}", peers.join("; "));
    if m.build == "debug" {
        let _ = writeln!(s, "- WARNING: a debug build; timings mean little (use --release)");
    }
    let _ = writeln!(s);

    for g in &r.groups {
        match g.kind {
            GroupKind::Map => {
                let _ = writeln!(s, "## {} (map, {} x {} samples a run)", g.name, g.width, g.rows);
            }
            GroupKind::Points => {
                let _ = writeln!(s, "## {} ({} points a run)", g.name, g.rows);
            }
        }
        let _ = writeln!(s);
        let mut head = String::from("| implementation |");
        let mut rule = String::from("|---|");
        for t in &st.threads {
            let _ = write!(head, " ns/sample, {t} thr (min) | Msamples/s, {t} thr |");
            rule.push_str("---|---|");
        }
        let nmax = *st.threads.last().unwrap_or(&1);
        if st.threads.len() > 1 {
            let _ = write!(head, " speed-up, {nmax} thr / 1 thr |");
            rule.push_str("---|");
        }
        let _ = writeln!(s, "{head}");
        let _ = writeln!(s, "{rule}");
        for c in &g.cases {
            let _ = write!(s, "| {} |", c.variant);
            for t in &c.timings {
                let _ = write!(
                    s,
                    " {:.2} ({:.2}) | {:.1} |",
                    t.median_ns_per_sample, t.min_ns_per_sample, t.msamples_per_s
                );
            }
            if let Some(x) = c.speedup {
                let _ = write!(s, " {x:.2} |");
            }
            let _ = writeln!(s);
        }
        if !g.ratios.is_empty() {
            let _ = writeln!(s);
            let _ = writeln!(s, "Ratios of median time per sample (below 1: the first is faster):");
            for q in &g.ratios {
                let vals: Vec<String> =
                    q.values.iter().map(|v| format!("{:.2} ({} thr)", v.ratio, v.threads)).collect();
                let _ = writeln!(s, "- {}: {}", q.label, vals.join(", "));
            }
        }
        let _ = writeln!(s);
    }

    let _ = writeln!(s, "## Checks (same run)");
    let _ = writeln!(s);
    for c in &r.checks {
        let diff = match (c.bit_identical, c.max_abs_diff) {
            (Some(true), _) => " (bit-identical)".to_string(),
            (Some(false), Some(d)) => format!(" (max abs difference {d:.3e})"),
            _ => String::new(),
        };
        let _ = writeln!(s, "- {}: {}: {}{}", c.group, c.what, if c.pass { "pass" } else { "FAIL" }, diff);
    }
    let _ = writeln!(s, "- all checks pass: {}", r.all_checks_pass);
    let _ = writeln!(s);

    if let Some(sc) = &r.scaling {
        let _ = writeln!(s, "## Scaling with pixels ({}, {} threads)", sc.what, sc.threads);
        let _ = writeln!(s);
        let _ = writeln!(s, "| size | pixels | median ms (min) | ns/sample |");
        let _ = writeln!(s, "|---|---|---|---|");
        for p in &sc.sizes {
            let _ = writeln!(
                s,
                "| {0}^2 | {1} | {2:.3} ({3:.3}) | {4:.3} |",
                p.size,
                p.pixels,
                p.median_s * 1e3,
                p.min_s * 1e3,
                p.ns_per_sample
            );
        }
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "Least-squares fit time = a + b * pixels: b = {:.4} ns/pixel, a = {:.4} ms, R^2 = {:.5}",
            sc.slope_ns_per_pixel, sc.intercept_ms, sc.r2
        );
        let _ = writeln!(s);
    }
    if let Some(m) = &r.rss {
        let mib = |b: u64| b as f64 / 1048576.0;
        let _ = writeln!(s, "## Peak memory ({0}^2 Perlin Wang map, raster::render_region, child process)", m.size);
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "peak RSS {:.1} MiB for {:.1} MiB of output: {:.3}x (RSS before rendering {:.1} MiB; render {:.2} s)",
            mib(m.peak_rss_bytes),
            mib(m.output_bytes),
            m.peak_over_output,
            mib(m.baseline_rss_bytes),
            m.render_s
        );
        let _ = writeln!(s);
    }
    s
}
