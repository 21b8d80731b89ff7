//! GPU performance on whatever adapter wgpu finds (lavapipe in this project's CI), ratios in
//! one run: sampling a Wang map against `textureSample` and `textureSampleGrad` of the plain
//! texture, once and 16 times per pixel; direct evaluation of each noise on the Wang plane by the
//! specialised module `wangnoise shader` exports, with its compile time; our exported Perlin against a hand-written peer (glsl-noise's
//! classic 2D `cnoise`, transliterated to WGSL: examples/peer_cnoise.wgsl) in the same compute
//! harness. Wall time of submit + wait, median of the runs after a warm-up.
//!
//! Usage: cargo run --release -p wangnoise-gpu --example gpu_bench [-- --size 1024 --eval-size 256 --runs 7]

use std::time::Duration;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::render_map;
use wangnoise::tiling::MappingSpec;
use wangnoise_gpu::{lower, Filter, Fragment, Gpu, GpuAddressing, MappingParams, View};
use wangnoise_shaders::{export, plane_options, Lang, Tables};

fn arg(name: &str, default: u32) -> u32 {
    let args: Vec<String> = std::env::args().collect();
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn ns_per_pixel(d: Duration, pixels: u32) -> f64 {
    d.as_secs_f64() * 1e9 / pixels as f64
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// A compute kernel writing `value` (WGSL over `p`, plane pixel coordinates) for a size x size region.
fn region_kernel(size: u32, value: &str) -> String {
    format!(
        "
@group(0) @binding(0) var<storage, read_write> bench_out: array<f32>;
@compute @workgroup_size(8, 8)
fn bench_main(@builtin(global_invocation_id) id: vec3<u32>) {{
    if id.x < {size}u && id.y < {size}u {{
        let p = vec2<f32>(-3000.0, 1700.0) + (vec2<f32>(id.xy) + 0.5) * 0.75;
        bench_out[id.y * {size}u + id.x] = {value};
    }}
}}
"
    )
}

fn main() {
    let size = arg("--size", 1024);
    let eval = arg("--eval-size", 256);
    let runs = arg("--runs", 7);
    let gpu = Gpu::new().unwrap_or_else(|e| panic!("{e}"));
    println!("adapter: {}", gpu.adapter_name());
    println!("target {size}x{size} for sampling, {eval}x{eval} for direct evaluation; median of {runs} runs after 2 warm-ups\n");

    // A 512 x 512 Perlin map (K = 2, 128-pixel tiles), mipmapped, bilinear + linear mips.
    let tiling = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 1);
    let mapping = MappingParams::new(MappingSpec::Pcg, 2, 1);
    let field = Field::new(&spec, &Addressing::WangMap(tiling)).unwrap();
    let map = render_map(&field, &tiling, RenderPath::Optimized, None);
    let side = tiling.map_side() as u32;
    let tex = gpu.map_texture(&map, side, side.trailing_zeros() + 1);
    let program = lower(&spec, &GpuAddressing::WangPlane(tiling), &mapping).unwrap();
    let filter = if gpu.filterable_f32() { Filter::Bilinear } else { Filter::Nearest };

    println!("| map sampling ({filter:?}, mipmapped 512x512 R32Float) | textureSample ns/px | textureSampleGrad ns/px | Wang sampler ns/px | Wang / textureSampleGrad |");
    println!("|---|---|---|---|---|");
    for samples in [1u32, 16] {
        let view = View { origin: [-3000.0, 1700.0], scale: 0.75, width: size, height: size, filter, samples };
        let px = size * size;
        // Over the specialised module (what an export runs), as every row.
        let time = |f| ns_per_pixel(gpu.time_render_specialised(&program, f, &tex, side, &view, 2, runs).1, px);
        if samples == 1 {
            let (plain, grad, wang) = (time(Fragment::Plain), time(Fragment::PlainGrad), time(Fragment::Wang));
            println!("| 1 read per pixel | {plain:.2} | {grad:.2} | {wang:.2} | {:.2} |", wang / grad);
        } else {
            let (grad, wang, frame) =
                (time(Fragment::PlainMulti), time(Fragment::WangMulti), time(Fragment::WangMultiBlock));
            println!("| {samples} reads per pixel | | {grad:.2} | {wang:.2} | {:.2} |", wang / grad);
            println!("| {samples} reads per pixel, one tile block | | {grad:.2} | {frame:.2} | {:.2} |", frame / grad);
        }
    }

    println!("\n| direct evaluation on the Wang plane (compute) | ns/px | compile ms |");
    println!("|---|---|---|");
    for name in ["perlin", "perlin-xor", "perlin-hash", "olano", "better-gradient", "gabor", "worley"] {
        let spec = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 16, 1);
        let program = lower(&spec, &GpuAddressing::WangPlane(tiling), &mapping).unwrap();
        let s = gpu.specialised(&program);
        let ts = gpu.time_region_specialised(&s, eval, eval, 2, runs);
        println!("| {name} | {:.1} | {:.0} |", ns_per_pixel(ts, eval * eval), ms(s.compile));
    }

    // Our exported WGSL include against the peer, in the same user-shader harness.
    println!("\n| in a user's compute shader ({eval}x{eval}) | compile ms | ns/px |");
    println!("|---|---|---|");
    let groups = [eval.div_ceil(8), eval.div_ceil(8), 1];
    let n = (eval * eval) as usize;
    let tables = Tables::Texture { group: 0, binding: 1 };
    let ours =
        export(Lang::Wgsl, &plane_options(&spec, tiling, &mapping, "pcg", "the benchmark", tables).unwrap()).unwrap();
    // perlin-hash: the arithmetic hash, nothing bound (no tables under pcg).
    let hash_spec = NoiseSpec::new(NoiseKind::PerlinHash, 16, 1);
    let inline = Tables::Inline { private: true };
    let ours_hash =
        export(Lang::Wgsl, &plane_options(&hash_spec, tiling, &mapping, "pcg", "the benchmark", inline).unwrap())
            .unwrap();
    let peer = include_str!("peer_cnoise.wgsl");
    let mut rows = Vec::new();
    for (what, src, with_tables) in [
        (
            "our Perlin (WGSL export, Wang plane)",
            format!("{ours}{}", region_kernel(eval, "wn_noise(p)")),
            Some(&program),
        ),
        (
            "our perlin-hash (WGSL export, Wang plane, nothing bound)",
            format!("{ours_hash}{}", region_kernel(eval, "wn_noise(p)")),
            None,
        ),
        (
            "glsl-noise cnoise (WGSL transliteration)",
            format!("{peer}{}", region_kernel(eval, "cnoise(p / 16.0)")),
            None,
        ),
    ] {
        let (c, t) = gpu.time_custom(&src, "bench_main", n, groups, with_tables, 2, runs);
        let per = ns_per_pixel(t, eval * eval);
        rows.push(per);
        println!("| {what} | {:.0} | {per:.1} |", ms(c));
    }
    println!("\nour Perlin / peer: {:.2}; our perlin-hash / peer: {:.2}", rows[0] / rows[2], rows[1] / rows[2]);
}
