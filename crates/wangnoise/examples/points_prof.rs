//! Profiling loop for point evaluation (not part of the suite): `perlin-hash` at 1 Mi random
//! points in a 2048^2 region, unbounded and on the Wang plane, f64 and f32, 1 thread.
//! `cargo run --release -p wangnoise --example points_prof -- [reps] [case]`.
use std::time::Instant;
use wangnoise::hash::SplitMix64;
use wangnoise::raster::sample_points;
use wangnoise::{Addressing, Field, MappingSpec, NoiseKind, NoiseSpec, TilingSpec};

fn main() -> wangnoise::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let reps: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(20);
    let only = args.get(2).cloned().unwrap_or_default();
    let n = 1 << 20;
    let mut rng = SplitMix64::new(7);
    let xs: Vec<f64> = (0..n).map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2048.0).collect();
    let ys: Vec<f64> = (0..n).map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2048.0).collect();
    let (xs32, ys32): (Vec<f32>, Vec<f32>) =
        (xs.iter().map(|&v| v as f32).collect(), ys.iter().map(|&v| v as f32).collect());
    let spec = NoiseSpec::new(NoiseKind::PerlinHash, 32, 1);
    let tiling = TilingSpec { colors: 2, tile_size: 512, ..TilingSpec::default() };
    let mut out = vec![0.0f32; n];
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    for (name, addressing) in
        [("unbounded", Addressing::Unbounded), ("wang plane", Addressing::wang_plane(tiling, &MappingSpec::Pcg, 1)?)]
    {
        let field = Field::new(&spec, &addressing)?;
        for f32c in [false, true] {
            let case = format!("{name}{}", if f32c { ", f32" } else { "" });
            if !only.is_empty() && case != only {
                continue;
            }
            let mut times = Vec::new();
            for _ in 0..reps {
                let t = Instant::now();
                pool.install(|| {
                    if f32c {
                        sample_points(&field, &xs32, &ys32, &mut out)
                    } else {
                        sample_points(&field, &xs, &ys, &mut out)
                    }
                })?;
                times.push(t.elapsed().as_secs_f64() * 1e9 / n as f64);
            }
            times.sort_by(f64::total_cmp);
            println!("{case}: median {:.2} min {:.2} ns/point", times[reps / 2], times[0]);
        }
    }
    Ok(())
}
