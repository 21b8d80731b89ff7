//! Helpers shared by the invariant tests (docs/design.md, "Invariants").
#![allow(dead_code)]

use wangnoise::field::{Addressing, Field, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_map, render_region, WangSampler};
use wangnoise::tiling::{MappingSpec, TileMapping};

/// Every hash mapping plus the stochastic one, with a permutation size legal for `k`.
pub fn mappings(k: u32) -> Vec<MappingSpec> {
    vec![
        MappingSpec::Pcg,
        MappingSpec::Md5,
        MappingSpec::Perm { n: 64 * k },
        bbs_for(k),
        MappingSpec::Stochastic { width: 61, height: 47 },
    ]
}

/// The paper's BBS constants where they are legal (201 = 3 * 67 is not coprime to K = 3).
pub fn bbs_for(k: u32) -> MappingSpec {
    MappingSpec::Bbs { offset: 3, modulus: if k % 3 == 0 { 209 } else { 201 } }
}

/// Plane tiles (W, H) over which to count tile frequencies for mapping `spec`: one whole period
/// where it has one, so the frequencies are those of the pattern itself (more periods only
/// scale the statistic), else 256 x 256.
pub fn counting_region(spec: &MappingSpec) -> (u32, u32) {
    match *spec {
        MappingSpec::Perm { n } => (n, n),
        MappingSpec::Stochastic { width, height } => (width, height),
        MappingSpec::Bbs { modulus, .. } => (modulus * 2, modulus),
        _ => (256, 256),
    }
}

pub fn map(spec: &NoiseSpec, t: &TilingSpec) -> Vec<f32> {
    let f = Field::new(spec, &Addressing::WangMap(*t)).expect("map field");
    render_map(&f, t, RenderPath::Optimized, None)
}

/// A plane region (in tiles) assembled from the map through the mapping, and the same region
/// evaluated directly with Wang-plane addressing.
pub fn plane_both(
    spec: &NoiseSpec,
    t: &TilingSpec,
    mapping: &TileMapping,
    tiles: (i64, i64, usize, usize),
    path: RenderPath,
) -> (Vec<f32>, Vec<f32>) {
    let m = map(spec, t);
    let s = t.tile_size as i64;
    let (x0, y0, w, h) = (tiles.0 * s, tiles.1 * s, tiles.2 * s as usize, tiles.3 * s as usize);
    let sampler = WangSampler::new(&m, 1, t, mapping).expect("sampler");
    let assembled = sampler.region(x0, y0, w, h);
    let f = Field::new(spec, &Addressing::WangPlane(*t, mapping.clone())).expect("plane field");
    let direct = render_region(&f, x0, y0, w, h, path, None);
    (assembled, direct)
}

/// Mean and max of |neighbour jumps| across tile seams and inside tiles, both axes.
#[derive(Debug)]
pub struct Seams {
    pub seam_mean: f64,
    pub seam_max: f64,
    pub inner_mean: f64,
    pub inner_max: f64,
}

pub fn seam_stats(img: &[f32], width: usize, height: usize, tile: usize) -> Seams {
    let (mut s_sum, mut s_n, mut s_max) = (0.0f64, 0u64, 0.0f64);
    let (mut i_sum, mut i_n, mut i_max) = (0.0f64, 0u64, 0.0f64);
    let mut add = |seam: bool, d: f64| {
        if seam {
            s_sum += d;
            s_n += 1;
            s_max = s_max.max(d);
        } else {
            i_sum += d;
            i_n += 1;
            i_max = i_max.max(d);
        }
    };
    for y in 0..height {
        for x in 0..width {
            let v = img[y * width + x] as f64;
            if x + 1 < width {
                add((x + 1) % tile == 0, (img[y * width + x + 1] as f64 - v).abs());
            }
            if y + 1 < height {
                add((y + 1) % tile == 0, (img[(y + 1) * width + x] as f64 - v).abs());
            }
        }
    }
    Seams { seam_mean: s_sum / s_n as f64, seam_max: s_max, inner_mean: i_sum / i_n as f64, inner_max: i_max }
}

/// The seam test of invariant 2: jumps across seams are distributed like jumps inside tiles.
pub fn seamless(s: &Seams) -> bool {
    s.seam_mean <= 1.5 * s.inner_mean && s.seam_max <= 1.5 * s.inner_max
}
