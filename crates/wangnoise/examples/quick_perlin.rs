//! Rough timing of the Perlin map paths (for development; the benchmark suite is `wangnoise bench`).
use std::time::Instant;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::render_region_into;

fn main() {
    let t = TilingSpec { colours: 2, tile_size: 512, band: None };
    let s = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 32, 1);
    for (name, a) in [("unbounded", Addressing::Unbounded), ("wang", Addressing::WangMap(t))] {
        let f = Field::new(&s, &a).unwrap();
        for path in [RenderPath::Default, RenderPath::Optimized] {
            for threads in [1, 2] {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
                let mut best = f64::MAX;
                let mut buf = vec![0.0f32; 2048 * 2048];
                for _ in 0..5 {
                    let t0 = Instant::now();
                    pool.install(|| render_region_into(&f, 0, 0, 2048, &mut buf, path, None));
                    best = best.min(t0.elapsed().as_secs_f64());
                    std::hint::black_box(&buf);
                }
                println!(
                    "{name:10} {path:?} {threads}t: {:.3} ns/sample ({:?})",
                    best * 1e9 / (2048.0 * 2048.0),
                    wangnoise::simd::level()
                );
            }
        }
    }
}
