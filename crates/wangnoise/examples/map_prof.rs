//! Profiling loop for maps (not part of the suite): a 2048^2 Wang map (K = 2, tiles of 512 px,
//! cells of 32 px) rendered repeatedly into one buffer on 1 thread, the optimized path, for the
//! noises named on the command line (default: perlin and better-gradient; `NAME:fbmN` for N
//! octaves of fBm, `:cellN` for cells of N px, `:unbounded` for the unbounded plane); prints ns a sample
//! (median, minimum) and each noise's ratio to the first one's minimum.
//! `cargo run --release -p wangnoise --example map_prof -- [reps] [noise ...]`; `THREADS=n` sets
//! the thread count, `FRESH=1` renders into a fresh buffer every round, `SIZE=n` makes the map
//! `n^2` (tiles of `n / 4`).
use std::time::Instant;
use wangnoise::raster::{render_region, render_region_into};
use wangnoise::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};

fn main() -> wangnoise::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let reps: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(30);
    let names: Vec<String> =
        if args.len() > 2 { args[2..].to_vec() } else { vec!["perlin".into(), "better-gradient".into()] };
    let size: usize = std::env::var("SIZE").ok().and_then(|v| v.parse().ok()).unwrap_or(2048);
    let tiling = TilingSpec { colors: 2, tile_size: size as u32 / 4, ..TilingSpec::default() };
    let threads: usize = std::env::var("THREADS").ok().and_then(|v| v.parse().ok()).unwrap_or(1);
    let fresh = std::env::var_os("FRESH").is_some();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let mut out = vec![0.0f32; size * size];
    let mut first = None;
    for name in &names {
        // `NAME:fbmN` for N octaves of fBm (lacunarity 2, gain 0.5); `NAME:unbounded` (or
        // `NAME:fbmN:unbounded`) for the unbounded plane instead of the Wang map.
        let mut parts = name.split(':');
        let mut spec = NoiseSpec::new(NoiseKind::by_name(parts.next().unwrap_or_default())?, 32, 1);
        let mut addressing = Addressing::WangMap(tiling);
        for part in parts {
            if let Some(n) = part.strip_prefix("fbm").and_then(|n| n.parse().ok()) {
                spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: n, lacunarity: 2, gain: 0.5 };
            } else if let Some(c) = part.strip_prefix("cell").and_then(|c| c.parse().ok()) {
                spec.cell_size = c;
            } else if part == "unbounded" {
                addressing = Addressing::Unbounded;
            }
        }
        let field = Field::new(&spec, &addressing)?;
        let mut times = Vec::new();
        for _ in 0..reps {
            let t = Instant::now();
            if fresh {
                out = pool.install(|| render_region(&field, 0, 0, size, size, RenderPath::Optimized, None));
            } else {
                pool.install(|| render_region_into(&field, 0, 0, size, &mut out, RenderPath::Optimized, None));
            }
            times.push(t.elapsed().as_secs_f64() * 1e9 / (size * size) as f64);
        }
        times.sort_by(f64::total_cmp);
        let min = times[0];
        let base = *first.get_or_insert(min);
        let sum = out.iter().fold(0u64, |h, v| (h ^ v.to_bits() as u64).wrapping_mul(0x100000001b3));
        println!(
            "{name}: median {:.3} min {:.3} ns/sample, {:.2}x the first (bits {sum:016x})",
            times[reps / 2],
            min,
            min / base
        );
    }
    Ok(())
}
