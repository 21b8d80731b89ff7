//! Quick timing of `Field::sample_many` on random points, one thread (development aid; the
//! benchmark suite is `wangnoise bench`). Usage: time_points [noise] [threads]
use std::time::Instant;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::tiling::{MappingSpec, TileMapping};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let noise = a.get(1).map(String::as_str).unwrap_or("perlin");
    let threads: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let n = 1 << 20;
    let mut rng = wangnoise::hash::SplitMix64::new(5);
    let xs: Vec<f64> = (0..n).map(|_| rng.below(2048 * 1024) as f64 / 1024.0).collect();
    let ys: Vec<f64> = (0..n).map(|_| rng.below(2048 * 1024) as f64 / 1024.0).collect();
    let t = TilingSpec { colours: 2, tile_size: 512, band: None };
    let s = NoiseSpec::new(NoiseKind::by_name(noise).unwrap(), 32, 1);
    let mapping = TileMapping::new(&MappingSpec::Pcg, 2, 3).unwrap();
    for (name, addr) in [("unbounded", Addressing::Unbounded), ("wang plane", Addressing::WangPlane(t, mapping))] {
        let f = Field::new(&s, &addr).unwrap();
        let mut out = vec![0.0f32; n];
        let mut best = f64::MAX;
        for i in 0..6 {
            let t0 = Instant::now();
            pool.install(|| wangnoise::raster::sample_points(&f, &xs, &ys, &mut out)).unwrap();
            if i >= 1 {
                best = best.min(t0.elapsed().as_secs_f64());
            }
        }
        println!("{noise} {name}, {threads} thread(s): {:.2} ns/point", best * 1e9 / n as f64);
    }
}
