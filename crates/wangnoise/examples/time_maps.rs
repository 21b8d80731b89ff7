//! Quick timing of a few map configurations into a reused buffer (development aid; the
//! benchmark suite is `wangnoise bench`). Usage: time_maps [noise] [octaves] [threads]
use std::time::Instant;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let noise = a.get(1).map(String::as_str).unwrap_or("perlin");
    let octaves: u32 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let threads: usize = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let n = 2048usize;
    let t = TilingSpec { colours: 2, tile_size: 512, band: None };
    let mut s = NoiseSpec::new(NoiseKind::by_name(noise).unwrap(), 32, 1);
    if octaves > 1 {
        s.fractal = Fractal { mode: FractalMode::Fbm, octaves, lacunarity: 2, gain: 0.5 };
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    for (name, addr) in [("unbounded", Addressing::Unbounded), ("wang", Addressing::WangMap(t))] {
        let f = Field::new(&s, &addr).unwrap();
        pool.install(|| {
            // Several buffers in turn, so each render writes memory that is no longer cached (as
            // when an application renders many textures).
            let mut bufs: Vec<Vec<f32>> = (0..6).map(|_| vec![0.0f32; n * n]).collect();
            let mut best = f64::MAX;
            for i in 0..12 {
                let buf = &mut bufs[i % 6];
                let t0 = Instant::now();
                wangnoise::raster::render_region_into(&f, 0, 0, n, buf, RenderPath::Optimized, None);
                if i >= 2 {
                    best = best.min(t0.elapsed().as_secs_f64());
                }
            }
            println!(
                "{noise} octaves {octaves} {name} threads {threads}: {:.3} ns/sample",
                best * 1e9 / (n * n) as f64
            );
        });
    }
}
