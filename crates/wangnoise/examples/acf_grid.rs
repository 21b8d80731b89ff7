//! Where a Wang plane's autocorrelation grid sits (docs/analysis.md, "The grid in the corner
//! K = 3 autocorrelation"): on Fig. 8's set-up (Perlin fBm, 4 octaves from 16 px, seed 11,
//! 2048x1024, pcg with mapping seed 1), the mean correlation r(dx, dy) over offsets that are
//! multiples of the tile size S on both axes, over multiples of the 16-px lattice that are not,
//! and over all others (offsets beyond 32 px, |dx| <= 960, |dy| <= 480); and the expected r at
//! the tile period from the tiles' shared content. Run:
//! `cargo run --release -p wangnoise --example acf_grid`
use wangnoise::analysis::{autocorrelations, ImageRef};
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_map, render_region, WangSampler};
use wangnoise::tiling::{MappingSpec, TileKind, TileMapping};

/// The fraction of Fig. 8's fBm variance in each octave (amplitudes 1, 1/2, 1/4, 1/8).
const VARIANCE: [f64; 4] = [0.753, 0.188, 0.047, 0.012];

/// Expected r at a multiple of the tile size, if a pixel correlated as the mean over a tile's
/// lattice points of the chance that both tiles give a point the same key: 1/K for a corner
/// zone of corner tiles (1 for edge tiles), 1/K^2 (1/K) for an edge point, 1/K^4 inside.
fn expected(kind: TileKind, k: f64, s: u32) -> f64 {
    let (corner, edge) = match kind {
        TileKind::Corner => (1.0 / k, 1.0 / (k * k)),
        TileKind::Edge => (1.0, 1.0 / k),
    };
    (0..4)
        .map(|o| {
            let c = (s / (16 >> o)) as f64;
            VARIANCE[o] * (corner + 2.0 * (c - 1.0) * edge + (c - 1.0) * (c - 1.0) / k.powi(4)) / (c * c)
        })
        .sum()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin")?, 16, 11);
    spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: 4, lacunarity: 2, gain: 0.5 };
    let (w, h) = (2048usize, 1024usize);
    let mut surfaces = vec![];
    for (kind, k, s) in [(TileKind::Corner, 3u32, 48u32), (TileKind::Corner, 3, 112), (TileKind::Edge, 3, 48)] {
        let t = TilingSpec { colors: k, tile_size: s, band: None, kind, variants: 1 };
        let map = render_map(&Field::new(&spec, &Addressing::WangMap(t))?, &t, RenderPath::Optimized, None);
        let m = TileMapping::new(&MappingSpec::Pcg, k, 1)?;
        let plane = WangSampler::new(&map, 1, &t, &m)?.region(0, 0, w, h);
        surfaces.push((format!("{kind} tiles, K = {k}, S = {s}"), s as i64, Some(expected(kind, k as f64, s)), plane));
    }
    let unbounded = Field::new(&spec, &Addressing::Unbounded)?;
    surfaces.push(("unbounded".into(), 48, None, render_region(&unbounded, 0, 0, w, h, RenderPath::Optimized, None)));
    let imgs: Vec<ImageRef> = surfaces.iter().map(|s| ImageRef::new(&s.3, w, h)).collect::<Result<_, _>>()?;
    for ((name, s, want, _), a) in surfaces.iter().zip(autocorrelations(&imgs, 1024, 512)?) {
        let mut sums = [(0.0, 0u32); 3];
        for dy in -480i64..=480 {
            for dx in -960i64..=960 {
                if dx.abs().max(dy.abs()) >= 32 {
                    let class =
                        if dx % s == 0 && dy % s == 0 { 0 } else { (dx % 16 != 0 || dy % 16 != 0) as usize + 1 };
                    sums[class].0 += a.at(dx, dy);
                    sums[class].1 += 1;
                }
            }
        }
        let [tile, lattice, other] = sums.map(|(r, n)| r / n as f64);
        let want = want.map_or(String::new(), |e| format!(" (expected {e:.3})"));
        println!(
            "{name}: mean r at multiples of {s} px {tile:.4}{want}, of 16 px only {lattice:.4}, others {other:.4}"
        );
    }
    Ok(())
}
