//! Profiling loop for Worley F1 points (not part of the suite): the bench's points (256 Ki
//! random points in a 1024^2 region, cells of 32 px), unbounded and on the Wang plane, 1 thread.
//! `cargo run --release -p wangnoise --example worley_prof -- [reps] [case] [points] [fixed]
//! [region]` (a region of `region` px a side instead of 1024: sparse points, few shared cells).
use std::time::Instant;
use wangnoise::hash::SplitMix64;
use wangnoise::noise::{WorleyMetric, WorleyOutput};
use wangnoise::raster::sample_points;
use wangnoise::{Addressing, Field, MappingSpec, NoiseKind, NoiseSpec, TilingSpec};

fn main() -> wangnoise::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let reps: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(20);
    let only = args.get(2).cloned().unwrap_or_default();
    let points: f64 = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(2.0);
    let poisson = args.get(4).map(|a| a != "fixed").unwrap_or(true);
    let region: f64 = args.get(5).and_then(|a| a.parse().ok()).unwrap_or(1024.0);
    let n = 1 << 18;
    let mut rng = SplitMix64::new(7);
    let xs: Vec<f64> = (0..n).map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * region).collect();
    let ys: Vec<f64> = (0..n).map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * region).collect();
    let kind = NoiseKind::Worley { points, poisson, metric: WorleyMetric::Euclidean, output: WorleyOutput::F1 };
    let spec = NoiseSpec::new(kind, 32, 1);
    let tiling = TilingSpec { colors: 2, tile_size: 256, ..TilingSpec::default() };
    let mut out = vec![0.0f32; n];
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    for (name, addressing) in
        [("unbounded", Addressing::Unbounded), ("wang plane", Addressing::wang_plane(tiling, &MappingSpec::Pcg, 1)?)]
    {
        if !only.is_empty() && name != only {
            continue;
        }
        let field = Field::new(&spec, &addressing)?;
        let mut times = Vec::new();
        for _ in 0..reps {
            let t = Instant::now();
            pool.install(|| sample_points(&field, &xs, &ys, &mut out))?;
            times.push(t.elapsed().as_secs_f64() * 1e9 / n as f64);
        }
        times.sort_by(f64::total_cmp);
        let sum: f64 = out.iter().map(|&v| v as f64).sum();
        println!("{name}: median {:.2} min {:.2} ns/point (sum {sum})", times[reps / 2], times[0]);
    }
    Ok(())
}
