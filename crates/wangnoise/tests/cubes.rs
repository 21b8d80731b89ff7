//! The invariants in 3D, on Wang cubes (issue 17): the solid read from the cube map equals the
//! direct Wang solid (1), it is seamless where unmatched cubes are not (2), the face band
//! identity (3), the unbounded noise's statistics kept (6) and determinism (7).

use wangnoise::field::{Fractal, FractalMode, NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::hash::SplitMix64;
use wangnoise::noise::{PerlinTable, WorleyMetric, WorleyOutput};
use wangnoise::solid::volume::{render_cube_map, render_volume, CubeSampler};
use wangnoise::solid::{Addressing3, Field3};
use wangnoise::tiling::{CubeLayout, CubeMapping, MappingSpec};

fn spec(noise: &str, cell: u32, seed: u32) -> NoiseSpec {
    NoiseSpec::new(NoiseKind::by_name(noise).unwrap(), cell, seed)
}

/// The noises with a 3D form at sizes their cubes hold: (spec, tile size). Only a face's inner
/// part (`c - 2 band - 1` lattice lines or `c - 2 band` cells square) depends on its color; the
/// rest of it lies in cube edges, alike everywhere, so the tiles hold a few inner lines.
fn cases() -> Vec<(NoiseSpec, u32)> {
    let mut fbm = spec("perlin", 8, 4);
    fbm.fractal = Fractal { mode: FractalMode::Fbm, octaves: 3, lacunarity: 2, gain: 0.5 };
    // Dense points reach one cell, so a cube of 5 cells has 3 colored ones across each face.
    let mut worley = spec("worley", 4, 5);
    worley.noise =
        NoiseKind::Worley { points: 8.0, poisson: true, metric: WorleyMetric::Euclidean, output: WorleyOutput::F1 };
    // Gabor (issue 17's 3D form) with few impulses, so that its 27 cells stay cheap.
    let mut gabor = spec("gabor-isotropic", 4, 6);
    if let NoiseKind::GaborIsotropic { impulses, .. } = &mut gabor.noise {
        *impulses = 8.0;
    }
    vec![
        (spec("perlin", 4, 1), 16),
        (spec("olano", 4, 2), 16),
        (spec("better-gradient", 4, 3), 24),
        (worley, 20),
        (fbm, 16),
        (gabor, 16),
    ]
}

fn map_of(s: &NoiseSpec, tiling: TilingSpec) -> Vec<f32> {
    render_cube_map(&Field3::new(s, Addressing3::WangMap(tiling)).unwrap(), &tiling)
}

/// Invariant 1 in 3D: a block of the solid read from the cube map through a cube mapping equals
/// the noise evaluated directly with Wang-solid addressing, bit for bit: every noise with a 3D
/// form, fBm, every mapping with a 3D form; K = 3 once.
#[test]
fn the_solid_read_from_the_map_is_the_direct_solid() {
    let mut runs = Vec::new();
    for (s, tile) in cases() {
        runs.push((s, TilingSpec { colors: 2, tile_size: tile, band: None, ..TilingSpec::default() }));
    }
    runs.push((spec("perlin", 4, 9), TilingSpec { colors: 3, tile_size: 8, band: None, ..TilingSpec::default() }));
    for (s, tiling) in runs {
        let map = map_of(&s, tiling);
        for mapping in ["pcg".to_string(), "md5".into(), format!("perm:{}", 8 * tiling.colors)] {
            let m = CubeMapping::new(&mapping.parse().unwrap(), tiling.colors, 7).unwrap();
            let solid = Field3::new(&s, Addressing3::WangSolid(tiling, m.clone())).unwrap();
            let (origin, size) = ([-13, 2 * tiling.tile_size as i64 - 5, -1000], [40, 37, 33]);
            let direct = render_volume(&solid, origin, size);
            let read = CubeSampler::new(&map, &tiling, &m).unwrap().block(origin, size);
            let differ = direct.iter().zip(&read).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
            assert_eq!(differ, 0, "{} K={} {mapping}: {differ} voxels differ", s.noise.name(), tiling.colors);
        }
    }
}

/// Mean absolute jumps between neighbouring voxels along every axis: across cube faces (those
/// `face(axis, voxel past the face)` keeps), and across lattice planes inside cubes (the same
/// lattice phase: a face is a lattice plane, and gradient noise jumps more there than inside a
/// cell); and the largest jump across the faces kept.
fn jumps(
    v: &dyn Fn(i64, i64, i64) -> f32,
    n: i64,
    tile: i64,
    cell: i64,
    face: &dyn Fn(usize, [i64; 3]) -> bool,
) -> (f64, f64, f64) {
    let (mut across, mut inner, mut largest) = ((0.0, 0u64), (0.0, 0u64), 0.0f64);
    for a in 0..3 {
        for p in 0..n {
            for q in 0..n {
                for i in (cell..n).step_by(cell as usize) {
                    let at = |t: i64| match a {
                        0 => [t, p, q],
                        1 => [p, t, q],
                        _ => [p, q, t],
                    };
                    let (u, w) = (at(i - 1), at(i));
                    let d = (v(w[0], w[1], w[2]) - v(u[0], u[1], u[2])).abs() as f64;
                    let slot = if i % tile != 0 {
                        &mut inner
                    } else if face(a, w) {
                        largest = largest.max(d);
                        &mut across
                    } else {
                        continue;
                    };
                    slot.0 += d;
                    slot.1 += 1;
                }
            }
        }
    }
    (across.0 / across.1 as f64, inner.0 / inner.1 as f64, largest)
}

/// Invariant 2 in 3D: across the faces of a solid assembled from the map's cubes by a cube
/// mapping, jumps between neighbouring voxels are like those inside cubes (mean within 15 %,
/// pooled over 4 seeds: with K = 2 a face orientation has two contents, so one seed samples
/// few); the same maps with each cube drawn at random jump at least 25 % more across the
/// faces whose colors differ (the control). Worley F1 is 1-Lipschitz, so its jumps are bounded
/// by a voxel's width in cells (its mean jump hides a seam, its largest does not): the matched
/// faces keep the bound and the control breaks it.
#[test]
fn the_assembled_solid_is_seamless_and_unmatched_cubes_are_not() {
    for (s, tile) in cases() {
        let tiling = TilingSpec { colors: 2, tile_size: tile, band: None, ..TilingSpec::default() };
        let (t, cell, n) = (tile as i64, s.cell_size as i64, 5 * tile as i64);
        let (mut matched, mut unmatched) = ([0.0; 3], [0.0; 3]);
        let add = |acc: &mut [f64; 3], (f, i, m): (f64, f64, f64)| *acc = [acc[0] + f, acc[1] + i, acc[2].max(m)];
        for seed in 0..4 {
            let mut sp = s.clone();
            sp.seed += 10 * seed;
            let map = map_of(&sp, tiling);
            let m = CubeMapping::new(&MappingSpec::Pcg, 2, 11 + seed).unwrap();
            let sampler = CubeSampler::new(&map, &tiling, &m).unwrap();
            add(&mut matched, jumps(&|x, y, z| sampler.voxel(x, y, z), n, t, cell, &|_, _| true));
            // Control: cubes of the complete set placed without regard to their faces.
            let side = 4 * t;
            let mut rng = SplitMix64::new(3 + seed as u64);
            let picks: Vec<[u32; 3]> = (0..125).map(|_| [0; 3].map(|_| rng.below(4))).collect();
            let random = |x: i64, y: i64, z: i64| {
                let c = (x / t + 5 * (y / t) + 25 * (z / t)) as usize;
                let p = picks[c].map(|q| q as i64 * t);
                map[(((p[2] + z % t) * side + p[1] + y % t) * side + p[0] + x % t) as usize]
            };
            // Only the faces whose two colors differ (with K = 2, half of them).
            let layout = CubeLayout::new(2).unwrap();
            let unmatched_face = |a: usize, w: [i64; 3]| {
                let cube = |p: [i64; 3]| layout.cube_at(picks[(p[0] / t + 5 * (p[1] / t) + 25 * (p[2] / t)) as usize]);
                let mut u = w;
                u[a] -= 1;
                cube(u).faces(a).1 != cube(w).faces(a).0
            };
            add(&mut unmatched, jumps(&random, n, t, cell, &unmatched_face));
        }
        let (ratio, control) = (matched[0] / matched[1], unmatched[0] / unmatched[1]);
        let name = s.noise.name();
        eprintln!(
            "{name}: face/inner jumps {ratio:.3}, largest {:.3}; unmatched control {control:.3}, largest {:.3}",
            matched[2], unmatched[2]
        );
        assert!((0.85..1.15).contains(&ratio), "{name}: face/inner jumps {ratio:.3}");
        if name == "worley" {
            let bound = 1.0 / cell as f64 + 1e-5;
            assert!(matched[2] <= bound, "{name}: a jump of {:.4} across a face", matched[2]);
            assert!(unmatched[2] > 1.5 * bound, "{name}: the control must fail: largest {:.4}", unmatched[2]);
        } else {
            assert!(control > 1.25, "{name}: the control must fail: face/inner {control:.3}");
        }
    }
}

/// Invariant 3 in 3D: with band `r` above the reach `q`, the slab of `r - q` cells along a face
/// is bit-identical in every cube of the map with that face color, on all six faces; the slab
/// one cell thicker is not.
#[test]
fn face_band_identity() {
    for (noise, band, reach, tile) in
        [("perlin", 2u32, 0u32, 24u32), ("better-gradient", 2, 1, 24), ("worley", 3, 2, 28)]
    {
        let s = spec(noise, 4, 8);
        let tiling = TilingSpec { colors: 2, tile_size: tile, band: Some(band), ..TilingSpec::default() };
        let map = map_of(&s, tiling);
        let (t, side) = (tile as usize, 4 * tile as usize);
        let layout = CubeLayout::new(2).unwrap();
        let strip = ((band - reach) * 4) as usize;
        // The slab of `w` voxels along face `high` of axis `a` of the cube at map position p.
        let slab = |p: [u32; 3], a: usize, high: bool, w: usize| -> Vec<u32> {
            let mut v = Vec::new();
            for k in 0..t {
                for j in 0..t {
                    for i in 0..w {
                        let d = if high { t - 1 - i } else { i };
                        let local = match a {
                            0 => [d, j, k],
                            1 => [j, d, k],
                            _ => [j, k, d],
                        };
                        let at = |b: usize| p[b] as usize * t + local[b];
                        v.push(map[(at(2) * side + at(1)) * side + at(0)].to_bits());
                    }
                }
            }
            v
        };
        for a in 0..3 {
            for high in [false, true] {
                for color in 0..2 {
                    let cubes: Vec<[u32; 3]> = layout
                        .cubes()
                        .into_iter()
                        .filter(|(_, c)| if high { c.faces(a).1 } else { c.faces(a).0 } == color)
                        .map(|(p, _)| p)
                        .collect();
                    let first = slab(cubes[0], a, high, strip);
                    assert!(cubes.iter().all(|&p| slab(p, a, high, strip) == first), "{noise} axis {a} {high}");
                    // Worley's search rarely reads its whole reach, so its strip looks wider.
                    let more = strip + 4 * reach.max(1) as usize;
                    let thicker = slab(cubes[0], a, high, more);
                    assert!(cubes.iter().any(|&p| slab(p, a, high, more) != thicker), "{noise}: a thicker slab");
                }
            }
        }
    }
}

/// Mean, standard deviation and the correlation at lags 1, 2, 4 and 8 voxels along x.
fn stats(v: &[f32], n: usize) -> Vec<f64> {
    let mean = v.iter().map(|&x| x as f64).sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / v.len() as f64;
    let mut out = vec![mean, var.sqrt()];
    for lag in [1, 2, 4, 8] {
        let (mut acc, mut count) = (0.0, 0);
        for row in v.chunks(n) {
            for i in lag..n {
                acc += (row[i] as f64 - mean) * (row[i - lag] as f64 - mean);
                count += 1;
            }
        }
        out.push(acc / count as f64 / var);
    }
    out
}

/// Invariant 6 in 3D: the Wang solid keeps the unbounded noise's mean (within 3 % of its
/// standard deviation), standard deviation (within 6 %) and correlations
/// at lags 1 to 8 voxels (within 0.04), pooled over 3 seeds, with cubes of 8 cells or more
/// (smaller ones are mostly face zones, whose two contents per orientation repeat); a periodic block of one cell (every
/// lattice point alike, a wrong addressing) fails the same check.
#[test]
fn the_wang_solid_keeps_the_unbounded_statistics() {
    for (s, tile) in cases() {
        let n = 64usize;
        let pooled = |a: &dyn Fn(u32) -> Addressing3| {
            let mut all = Vec::new();
            for seed in 0..3 {
                let mut sp = s.clone();
                sp.seed = 100 + seed;
                all.extend(render_volume(&Field3::new(&sp, a(seed)).unwrap(), [-7, 3, 50], [n; 3]));
            }
            stats(&all, n)
        };
        let tiling = TilingSpec { colors: 2, tile_size: 2 * tile, band: None, ..TilingSpec::default() };
        let free = pooled(&|_| Addressing3::Unbounded);
        let wang = pooled(&|seed| Addressing3::wang_solid(tiling, &MappingSpec::Pcg, seed).unwrap());
        let close = |st: &[f64]| {
            (st[0] - free[0]).abs() < 0.03 * free[1]
                && (st[1] / free[1] - 1.0).abs() < 0.06
                && st[2..].iter().zip(&free[2..]).all(|(a, b)| (a - b).abs() < 0.04)
        };
        assert!(close(&wang), "{}: wang {wang:.3?} vs unbounded {free:.3?}", s.noise.name());
        let cell = s.cell_size;
        let bad = pooled(&|_| Addressing3::Periodic { period: cell });
        assert!(!close(&bad), "{}: the control must fail: {bad:.3?}", s.noise.name());
    }
}

/// Invariant 7 in 3D: one thread and many give the same bytes.
#[test]
fn volumes_are_the_same_on_any_thread_count() {
    let tiling = TilingSpec { colors: 2, tile_size: 20, band: None, ..TilingSpec::default() };
    let s = spec("worley", 4, 3);
    let f = Field3::new(&s, Addressing3::wang_solid(tiling, &MappingSpec::Md5, 1).unwrap()).unwrap();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let a = one.install(|| render_volume(&f, [5, -9, 1], [33, 17, 29]));
    let b = render_volume(&f, [5, -9, 1], [33, 17, 29]);
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
}

/// Perlin's reference table (period 256) takes the Wang solid where its keys fit (K^2 c <=
/// 256), and refuses larger key ranges with a message that says why.
#[test]
fn the_reference_table_fits_small_cube_sets() {
    let mut s = spec("perlin", 4, 0);
    s.noise =
        NoiseKind::Perlin { table: PerlinTable::Reference, gradients: PerlinTable::Reference.default_gradients() };
    let ok = TilingSpec { colors: 2, tile_size: 256, band: None, ..TilingSpec::default() };
    assert!(Field3::new(&s, Addressing3::wang_solid(ok, &MappingSpec::Pcg, 1).unwrap()).is_ok());
    let big = TilingSpec { colors: 2, tile_size: 264, band: None, ..TilingSpec::default() };
    let e = Field3::new(&s, Addressing3::wang_solid(big, &MappingSpec::Pcg, 1).unwrap()).unwrap_err();
    assert!(e.to_string().contains("264"), "{e}");
}
