//! Rough timing of the Worley F1 map paths (development aid; the suite is `wangnoise bench`).
use std::time::Instant;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::render_region_into;

fn main() {
    let t = TilingSpec { colours: 2, tile_size: 512, band: None };
    let s = NoiseSpec::new(NoiseKind::by_name("worley").unwrap(), 32, 1);
    let f = Field::new(&s, &Addressing::WangMap(t)).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let mut buf = vec![0.0f32; 2048 * 2048];
    for path in [RenderPath::Default, RenderPath::Optimized] {
        let mut best = f64::MAX;
        for _ in 0..3 {
            let t0 = Instant::now();
            pool.install(|| render_region_into(&f, 0, 0, 2048, &mut buf, path, None));
            best = best.min(t0.elapsed().as_secs_f64());
        }
        println!("worley F1 {path:?} 1t: {:.3} ns/sample", best * 1e9 / (2048.0 * 2048.0));
    }
}
