//! Map benchmarks, all side by side in one run (the paper's §7.2 CPU tests and peers):
//!
//! - a `SIZE`^2 image (default 2048^2) of each noise, cell 32 px, unbounded and as the Wang map
//!   (K = 2, tile `SIZE / 4`), on the default path (addressing at every lookup) and the
//!   optimized one (per-block precomputation), on 1 thread and on all threads;
//! - Gabor noise with zero impulses per cell (the paper's test of the addressing overhead) and
//!   typical densities, and a straightforward per-pixel Gabor noise written after Lagae et al.'s
//!   reference code, which must give our default path's values bit for bit;
//! - peers from crates.io at the same image and feature size: `noise` (noise-rs 0.9: Perlin,
//!   Worley) and `fastnoise-lite` 1.1 (Perlin, Cellular).
//!
//! Every case allocates its output and fills it in blocks of 32 rows with rayon, as
//! `wangnoise::raster` does. Each timing is the median (and the minimum) of `REPS` runs after
//! `WARMUP` runs; the cases of one noise run interleaved, round by round.
//!
//! `cargo bench -p wangnoise --bench maps` (without `--bench`, as under `cargo test --benches`,
//! a 128^2 smoke run); environment:
//! `WANGNOISE_BENCH_SIZE` (image side, a multiple of 64; default 2048; 256 for a smoke run),
//! `WANGNOISE_BENCH_REPS` (default 5), `WANGNOISE_BENCH_WARMUP` (default 2),
//! `WANGNOISE_BENCH_FILTER` (run only cases whose noise label contains this text).

use rayon::prelude::*;
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::noise::{WorleyMetric, WorleyOutput};
use wangnoise::raster::render_region;

const BLOCK_ROWS: usize = 32;
const SEED: u32 = 7;

fn env_usize(name: &str, default: usize) -> usize {
    match std::env::var(name) {
        Ok(v) => v.trim().parse().unwrap_or_else(|_| panic!("{name}={v}: expected a whole number")),
        Err(_) => default,
    }
}

/// Fills `width x rows` pixels by `f(x, y)` at pixel centres, in parallel blocks of rows; `init`
/// makes one per-task state (peers whose noise objects are not `Sync`).
fn fill_image<S, I, F>(width: usize, rows: usize, init: I, f: F) -> Vec<f32>
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, f64, f64) -> f32 + Sync + Send,
{
    let mut out = vec![0.0f32; width * rows];
    out.par_chunks_mut(width * BLOCK_ROWS).enumerate().for_each_init(init, |s, (b, block)| {
        for (r, row) in block.chunks_mut(width).enumerate() {
            let y = (b * BLOCK_ROWS + r) as f64 + 0.5;
            for (x, o) in row.iter_mut().enumerate() {
                *o = f(s, x as f64 + 0.5, y);
            }
        }
    });
    out
}

// ------------------------------------------------------------ Gabor after Lagae et al. 2009

/// Gabor noise as in the reference implementation (Lagae et al. 2009, `noise.cpp`): for each
/// pixel, the 3x3 cells around it; per cell a generator seeded with `morton(i, j) + offset`,
/// a Poisson number of impulses, each impulse drawn and its kernel summed where it reaches.
/// Unbounded only. Written with the same f32 operations in the same order as the library, so
/// that it must equal the library's default path exactly.
struct LagaeGabor {
    radius: f32,
    exp_neg_mean: f64,
    env: f32,
    freq: [f32; 2],
    offset: u32,
    scale: f32,
}

impl LagaeGabor {
    fn new(cell: u32, impulses: f64, seed: u32) -> Self {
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
                *noise += wi * (-self.env * d2).exp() * (self.freq[0] * dx + self.freq[1] * dy).cos();
            }
        }
    }

    fn noise(&self, x: f64, y: f64) -> f32 {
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

// ------------------------------------------------------------------------------ the cases

type Render = Box<dyn Fn() -> Vec<f32> + Sync + Send>;

struct Case {
    /// The noise, e.g. "perlin" or "gabor, 64 impulses".
    noise: String,
    /// What varies within a noise: "unbounded default", "wang optimized", "noise-rs", ...
    variant: String,
    rows: usize,
    render: Render,
}

struct Setup {
    size: usize,
    cell: u32,
    tiling: TilingSpec,
}

fn ours(s: &Setup, noise: &str, kind: NoiseKind, rows: usize) -> Vec<Case> {
    let spec = NoiseSpec::new(kind, s.cell, SEED);
    let mut v = Vec::new();
    for (aname, addressing) in [("unbounded", Addressing::Unbounded), ("wang", Addressing::WangMap(s.tiling))] {
        let field = Field::new(&spec, &addressing).expect("valid benchmark field");
        for (pname, path) in [("default", RenderPath::Default), ("optimized", RenderPath::Optimized)] {
            let (f, size) = (field.clone(), s.size);
            v.push(Case {
                noise: noise.into(),
                variant: format!("{aname} {pname}"),
                rows,
                render: Box::new(move || render_region(&f, 0, 0, size, rows, path, None)),
            });
        }
    }
    v
}

fn gabor(impulses: f64) -> NoiseKind {
    NoiseKind::Gabor { magnitude: 1.0, a: None, f0: 0.0625, omega0: std::f64::consts::FRAC_PI_4, impulses }
}

/// The smallest density the library accepts is any positive one; at `1e-12` impulses per kernel
/// every cell has exactly zero: Knuth's method draws one uniform, at most `1 - 2^-32`, and
/// stops because it is below `exp(-1e-12 / pi)`. The work is then what a density of exactly 0
/// costs: the key, the generator's seed, one draw and one comparison per cell.
const ZERO_IMPULSES: f64 = 1e-12;

fn cases(s: &Setup) -> Vec<Case> {
    let size = s.size;
    let full = size;
    let part = (size / 8).max(BLOCK_ROWS);
    let mut v = Vec::new();
    v.extend(ours(s, "perlin", NoiseKind::by_name("perlin").unwrap(), full));
    v.extend(ours(s, "better-gradient", NoiseKind::BetterGradient, full));
    v.extend(ours(s, "gabor, 0 impulses", gabor(ZERO_IMPULSES), full));
    for (impulses, label) in [(16.0, "gabor, 16 impulses"), (64.0, "gabor, 64 impulses")] {
        v.extend(ours(s, label, gabor(impulses), part));
    }
    for (impulses, label, rows) in [
        (ZERO_IMPULSES, "gabor, 0 impulses", full),
        (16.0, "gabor, 16 impulses", part),
        (64.0, "gabor, 64 impulses", part),
    ] {
        let g = std::sync::Arc::new(LagaeGabor::new(s.cell, impulses, SEED));
        v.push(Case {
            noise: label.into(),
            variant: "per-pixel Lagae".into(),
            rows,
            render: Box::new(move || {
                let g = g.clone();
                fill_image(size, rows, || (), move |_, x, y| g.noise(x, y))
            }),
        });
    }
    let worley = |points, poisson| NoiseKind::Worley {
        points,
        poisson,
        metric: WorleyMetric::Euclidean,
        output: WorleyOutput::F1,
    };
    v.extend(ours(s, "worley F1, Poisson mean 2", worley(2.0, true), full));
    v.extend(ours(s, "worley F1, 1 point/cell", worley(1.0, false), full));

    // Peers, feature size = our cell size.
    let freq = 1.0 / s.cell as f64;
    let peer = |noise: &str, variant: &str, render: Render| Case {
        noise: noise.into(),
        variant: variant.into(),
        rows: full,
        render,
    };
    v.push(peer(
        "perlin",
        "noise-rs Perlin",
        Box::new(move || {
            use noise::NoiseFn;
            let p = noise::Perlin::new(SEED);
            fill_image(size, full, || (), |_, x, y| p.get([x * freq, y * freq]) as f32)
        }),
    ));
    v.push(peer(
        "perlin",
        "fastnoise-lite Perlin",
        Box::new(move || {
            let mut n = fastnoise_lite::FastNoiseLite::with_seed(SEED as i32);
            n.set_noise_type(Some(fastnoise_lite::NoiseType::Perlin));
            n.set_frequency(Some(freq as f32));
            fill_image(size, full, || (), |_, x, y| n.get_noise_2d(x as f32, y as f32))
        }),
    ));
    for noise in ["worley F1, Poisson mean 2", "worley F1, 1 point/cell"] {
        v.push(peer(
            noise,
            "noise-rs Worley",
            Box::new(move || {
                use noise::NoiseFn;
                // `Worley` holds an `Rc` (not `Sync`): one per task.
                let make = || noise::Worley::new(SEED).set_return_type(noise::core::worley::ReturnType::Distance);
                fill_image(size, full, make, |w, x, y| w.get([x * freq, y * freq]) as f32)
            }),
        ));
        v.push(peer(
            noise,
            "fastnoise-lite Cellular",
            Box::new(move || {
                use fastnoise_lite::*;
                let mut n = FastNoiseLite::with_seed(SEED as i32);
                n.set_noise_type(Some(NoiseType::Cellular));
                n.set_cellular_distance_function(Some(CellularDistanceFunction::Euclidean));
                n.set_cellular_return_type(Some(CellularReturnType::Distance));
                n.set_frequency(Some(freq as f32));
                fill_image(size, full, || (), |_, x, y| n.get_noise_2d(x as f32, y as f32))
            }),
        ));
    }
    v
}

// ----------------------------------------------------------------------------- measuring

/// Times a group of cases that are compared with each other, interleaved: `warmup` runs of
/// each, then `reps` rounds in which every case runs once, so that a change in the machine's
/// load during the group affects all of them alike. Returns per case the median and the
/// minimum seconds and the last output.
fn time_group(pool: &rayon::ThreadPool, group: &[&Case], warmup: usize, reps: usize) -> Vec<(f64, f64, Vec<f32>)> {
    pool.install(|| {
        let mut outs: Vec<Vec<f32>> = vec![Vec::new(); group.len()];
        for (c, out) in group.iter().zip(outs.iter_mut()) {
            for _ in 0..warmup {
                *out = black_box((c.render)());
            }
        }
        let mut times: Vec<Vec<f64>> = vec![Vec::with_capacity(reps); group.len()];
        for _ in 0..reps {
            for (k, c) in group.iter().enumerate() {
                let start = Instant::now();
                outs[k] = black_box((c.render)());
                times[k].push(start.elapsed().as_secs_f64());
            }
        }
        times
            .into_iter()
            .zip(outs)
            .map(|(mut t, out)| {
                t.sort_by(|a, b| a.partial_cmp(b).unwrap());
                (t[t.len() / 2], t[0], out)
            })
            .collect()
    })
}

fn main() {
    // `cargo bench` passes `--bench`; without it (`cargo test --benches` or `--all-targets`)
    // this is a smoke run: a 128^2 image, once, unless the environment says otherwise.
    let bench = std::env::args().any(|a| a == "--bench");
    let size = env_usize("WANGNOISE_BENCH_SIZE", if bench { 2048 } else { 128 });
    assert!(size >= 64 && size % 64 == 0, "WANGNOISE_BENCH_SIZE={size}: expected a multiple of 64");
    let reps = env_usize("WANGNOISE_BENCH_REPS", if bench { 5 } else { 1 }).max(1);
    let warmup = env_usize("WANGNOISE_BENCH_WARMUP", if bench { 2 } else { 0 });
    let filter = std::env::var("WANGNOISE_BENCH_FILTER").unwrap_or_default();
    let tile = size / 4;
    // Cell 32 as in the paper's setting; smaller images keep 4 cells per tile at least.
    let cell = (tile / 4).min(32) as u32;
    let s = Setup { size, cell, tiling: TilingSpec { colours: 2, tile_size: tile as u32, band: None } };
    let all = std::thread::available_parallelism().map_or(1, |n| n.get());
    let counts = if all > 1 { vec![1, all] } else { vec![1] };
    let pools: Vec<(usize, rayon::ThreadPool)> = counts
        .into_iter()
        .map(|n| (n, rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("thread pool")))
        .collect();

    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap().trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("# wangnoise map benchmarks");
    println!();
    println!(
        "{size}x{size} f32 image, cell {cell} px, Wang map K = 2 with tiles of {tile} px; median of {reps} after {warmup} warm-up; \
         threads: {:?}; {cpu}; load average at start: {}",
        pools.iter().map(|p| p.0).collect::<Vec<_>>(),
        load.trim()
    );
    println!();

    // ns/sample by (noise, variant, threads).
    // (median, minimum) ns/sample by (noise, variant, threads).
    let mut ns: BTreeMap<(String, String, usize), (f64, f64)> = BTreeMap::new();
    let mut order: Vec<(String, String, usize)> = Vec::new();
    let mut outputs: BTreeMap<(String, String), Vec<f32>> = BTreeMap::new();
    let all_cases: Vec<Case> = cases(&s).into_iter().filter(|c| c.noise.contains(&filter)).collect();
    let mut groups: Vec<Vec<&Case>> = Vec::new();
    for c in &all_cases {
        match groups.iter_mut().find(|g| g[0].noise == c.noise) {
            Some(g) => g.push(c),
            None => groups.push(vec![c]),
        }
    }
    for group in &groups {
        for (n, pool) in &pools {
            for (case, (med, min, out)) in group.iter().zip(time_group(pool, group, warmup, reps)) {
                let samples = (size * case.rows) as f64;
                ns.insert((case.noise.clone(), case.variant.clone(), *n), (med * 1e9 / samples, min * 1e9 / samples));
                if *n == 1 {
                    outputs.insert((case.noise.clone(), case.variant.clone()), out);
                }
            }
        }
        for case in group {
            order.push((case.noise.clone(), case.variant.clone(), case.rows));
        }
        eprintln!("  measured {}", group[0].noise);
    }

    // Outputs that must agree bit for bit.
    println!("Checks:");
    let same = |a: &[f32], b: &[f32]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    for ((noise, variant), out) in &outputs {
        if let Some(rest) = variant.strip_suffix(" default") {
            if let Some(opt) = outputs.get(&(noise.clone(), format!("{rest} optimized"))) {
                println!("- {noise}, {rest}: default and optimized paths identical: {}", same(out, opt));
            }
        }
        if variant == "per-pixel Lagae" {
            let lib = &outputs[&(noise.clone(), "unbounded default".to_string())];
            println!(
                "- {noise}: per-pixel Lagae implementation identical to our unbounded default path: {}",
                same(out, lib)
            );
        }
        if noise.starts_with("gabor, 0") && variant == "unbounded default" {
            println!("- {noise}: every value is 0 (no impulse in any cell): {}", out.iter().all(|&v| v == 0.0));
        }
    }
    println!();

    let threads: Vec<usize> = pools.iter().map(|p| p.0).collect();
    let nmax = *threads.last().unwrap();
    print!("| noise | implementation | rows timed |");
    for n in &threads {
        print!(" ns/sample, {n} thr (min) | Msamples/s, {n} thr |");
    }
    println!(" time {nmax} thr / 1 thr |");
    print!("|---|---|---|");
    for _ in &threads {
        print!("---|---|");
    }
    println!("---|");
    for (noise, variant, rows) in &order {
        print!("| {noise} | {variant} | {rows} |");
        for n in &threads {
            let (med, min) = ns[&(noise.clone(), variant.clone(), *n)];
            print!(" {med:.2} ({min:.2}) | {:.1} |", 1e3 / med);
        }
        let r = ns[&(noise.clone(), variant.clone(), nmax)].0 / ns[&(noise.clone(), variant.clone(), 1)].0;
        println!(" {r:.2} |");
    }
    println!();

    // Ratios of times (below 1: the first is faster).
    let get = |noise: &str, variant: &str, n: usize| ns.get(&(noise.to_string(), variant.to_string(), n)).map(|v| v.0);
    println!("Ratios of median time per sample (numerator / denominator; below 1: the first is faster):");
    println!();
    print!("| noise | ratio |");
    for n in &threads {
        print!(" {n} thr |");
    }
    println!();
    print!("|---|---|");
    for _ in &threads {
        print!("---|");
    }
    println!();
    let mut noises: Vec<String> = Vec::new();
    for (noise, _, _) in &order {
        if !noises.contains(noise) {
            noises.push(noise.clone());
        }
    }
    for noise in &noises {
        let ratio = |label: &str, a: &str, b: &str| {
            let vals: Vec<Option<f64>> = threads.iter().map(|&n| Some(get(noise, a, n)? / get(noise, b, n)?)).collect();
            if vals.iter().all(|v| v.is_some()) {
                print!("| {noise} | {label} |");
                for v in vals {
                    print!(" {:.2} |", v.unwrap());
                }
                println!();
            }
        };
        ratio("Wang / unbounded, default path", "wang default", "unbounded default");
        ratio("Wang / unbounded, optimized path", "wang optimized", "unbounded optimized");
        ratio("Wang optimized / unbounded default", "wang optimized", "unbounded default");
        ratio("optimized / default, unbounded", "unbounded optimized", "unbounded default");
        ratio("optimized / default, Wang", "wang optimized", "wang default");
        ratio("our unbounded default / per-pixel Lagae", "unbounded default", "per-pixel Lagae");
        for p in ["noise-rs Perlin", "fastnoise-lite Perlin", "noise-rs Worley", "fastnoise-lite Cellular"] {
            ratio(&format!("our unbounded optimized / {p}"), "unbounded optimized", p);
            ratio(&format!("our Wang optimized / {p}"), "wang optimized", p);
        }
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!();
    println!("load average at end: {}", load.trim());
}
