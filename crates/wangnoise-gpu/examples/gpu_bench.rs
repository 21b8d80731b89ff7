//! GPU performance of what the paper's §7.2 measured, on whatever adapter wgpu finds (lavapipe
//! in this project's CI): sampling a Wang map against a plain texture, once and 16 times per
//! pixel; direct evaluation of each modified (Wang-plane) noise against the unmodified
//! (unbounded) one. Wall time of submit + wait, median of the runs after a warm-up.
//!
//! Usage: cargo run --release -p wangnoise-gpu --example gpu_bench [-- --size 1024 --eval-size 256 --runs 7]

use std::time::Duration;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::render_map;
use wangnoise::tiling::MappingSpec;
use wangnoise_gpu::{build_blob, Filter, Fragment, Gpu, GpuAddressing, MappingParams, View};

fn arg(name: &str, default: u32) -> u32 {
    let args: Vec<String> = std::env::args().collect();
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn ns_per_pixel(d: Duration, pixels: u32) -> f64 {
    d.as_secs_f64() * 1e9 / pixels as f64
}

fn main() {
    let size = arg("--size", 1024);
    let eval = arg("--eval-size", 256);
    let runs = arg("--runs", 7);
    let gpu = Gpu::new().unwrap_or_else(|e| panic!("{e}"));
    println!("adapter: {}", gpu.adapter_name());
    println!("target {size}x{size} for sampling, {eval}x{eval} for direct evaluation; median of {runs} runs after 2 warm-ups\n");

    // A 512 x 512 Perlin map (K = 2, 128-pixel tiles), mipmapped, bilinear + linear mips.
    let tiling = TilingSpec { colours: 2, tile_size: 128, band: None };
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 1);
    let mapping = MappingParams::new(MappingSpec::Pcg, 2, 1);
    let field = Field::new(&spec, &Addressing::WangMap(tiling)).unwrap();
    let map = render_map(&field, &tiling, RenderPath::Optimized, None);
    let side = tiling.map_side() as u32;
    let tex = gpu.map_texture(&map, side, side.trailing_zeros() + 1);
    let blob = build_blob(&spec, &GpuAddressing::WangPlane(tiling), &mapping).unwrap();
    let filter = if gpu.filterable_f32() { Filter::Bilinear } else { Filter::Nearest };

    println!("| map sampling ({filter:?}, mipmapped 512x512 R32Float) | plain ns/px | Wang ns/px | Wang / plain |");
    println!("|---|---|---|---|");
    for samples in [1u32, 16] {
        let view = View { origin: [-3000.0, 1700.0], scale: 0.75, width: size, height: size, filter, samples };
        let (p, w) =
            if samples == 1 { (Fragment::Plain, Fragment::Wang) } else { (Fragment::PlainMulti, Fragment::WangMulti) };
        let tp = gpu.time_render(p, &blob, &tex, side, &view, 2, runs);
        let tw = gpu.time_render(w, &blob, &tex, side, &view, 2, runs);
        let (a, b) = (ns_per_pixel(tp, size * size), ns_per_pixel(tw, size * size));
        println!("| {samples} read(s) per pixel | {a:.2} | {b:.2} | {:.2} |", b / a);
    }

    println!("\n| direct evaluation (compute) | unmodified (unbounded) ns/px | modified (Wang plane) ns/px | modified / unmodified |");
    println!("|---|---|---|---|");
    for name in ["perlin", "perlin-xor", "olano", "better-gradient", "gabor", "worley"] {
        let spec = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 16, 1);
        let time = |a: GpuAddressing| {
            let blob = build_blob(&spec, &a, &mapping).unwrap();
            gpu.time_region(&blob, eval, eval, 2, runs)
        };
        let tu = time(GpuAddressing::Unbounded);
        let tw = time(GpuAddressing::WangPlane(tiling));
        let (a, b) = (ns_per_pixel(tu, eval * eval), ns_per_pixel(tw, eval * eval));
        println!("| {name} | {a:.1} | {b:.1} | {:.2} |", b / a);
    }
}
