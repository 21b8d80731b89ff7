//! Gabor, Worley and better gradient noise: their own statistics, the default and optimized
//! paths, and the invariants (docs/design.md) 1, 2, 3 and 7 for each.

mod common;

use common::*;
use std::f64::consts::PI;
use wangnoise::address::{Address2, MapColors, Reach, Wang};
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::noise::{
    BetterGradientNoise, GaborNoise, GaborParams, Grid, Noise2, WorleyMetric, WorleyNoise, WorleyOutput,
};
use wangnoise::raster::{render_region, WangSampler};
use wangnoise::tiling::{MappingSpec, TileMapping, WeiLayout};

fn gabor(impulses: f64) -> NoiseKind {
    NoiseKind::Gabor { magnitude: 1.0, a: None, f0: 0.0625, omega0: PI / 4.0, impulses }
}

fn gabor_iso(impulses: f64) -> NoiseKind {
    NoiseKind::GaborIsotropic { magnitude: 1.0, a: None, f0: 0.0625, impulses }
}

fn worley(output: WorleyOutput, metric: WorleyMetric) -> NoiseKind {
    NoiseKind::Worley { points: 2.0, poisson: true, metric, output }
}

/// One of each kind (Gabor with fewer impulses, to keep the tests quick).
fn cell_kinds() -> Vec<NoiseKind> {
    vec![
        gabor(24.0),
        gabor_iso(24.0),
        worley(WorleyOutput::F1, WorleyMetric::Euclidean),
        worley(WorleyOutput::F2MinusF1, WorleyMetric::Manhattan),
        NoiseKind::BetterGradient,
    ]
}

fn variance(v: &[f32]) -> f64 {
    let n = v.len() as f64;
    let mean = v.iter().map(|&x| x as f64).sum::<f64>() / n;
    v.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / n
}

// ---------------------------------------------------------------- a small FFT and periodogram

/// In-place radix-2 FFT (length a power of two).
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

/// Periodogram `|DFT|^2` of an `n x n` image (mean removed), indexed `[ky * n + kx]`.
fn periodogram(img: &[f32], n: usize) -> Vec<f64> {
    let mean = img.iter().map(|&v| v as f64).sum::<f64>() / img.len() as f64;
    let mut re: Vec<f64> = img.iter().map(|&v| v as f64 - mean).collect();
    let mut im = vec![0.0; n * n];
    for r in 0..n {
        fft(&mut re[r * n..(r + 1) * n], &mut im[r * n..(r + 1) * n]);
    }
    let (mut cr, mut ci) = (vec![0.0; n], vec![0.0; n]);
    for c in 0..n {
        for r in 0..n {
            cr[r] = re[r * n + c];
            ci[r] = im[r * n + c];
        }
        fft(&mut cr, &mut ci);
        for r in 0..n {
            re[r * n + c] = cr[r];
            im[r * n + c] = ci[r];
        }
    }
    re.iter().zip(&im).map(|(a, b)| a * a + b * b).collect()
}

/// Signed frequency of DFT index `k`, in cycles per pixel.
fn freq(k: usize, n: usize) -> f64 {
    if k < n / 2 {
        k as f64 / n as f64
    } else {
        k as f64 / n as f64 - 1.0
    }
}

#[test]
fn fft_matches_a_direct_dft() {
    let n = 16;
    let x: Vec<f64> = (0..n).map(|i| ((i * 7 + 3) % 11) as f64 - 4.0).collect();
    let (mut re, mut im) = (x.clone(), vec![0.0; n]);
    fft(&mut re, &mut im);
    for k in 0..n {
        let (mut sr, mut si) = (0.0, 0.0);
        for (t, &v) in x.iter().enumerate() {
            let a = -2.0 * PI * (k * t) as f64 / n as f64;
            sr += v * a.cos();
            si += v * a.sin();
        }
        assert!((sr - re[k]).abs() < 1e-9 && (si - im[k]).abs() < 1e-9);
    }
}

// ---------------------------------------------------------------- Gabor statistics

/// Unit variance by the analytic normalisation: measured over 512x512 unbounded pixels at the
/// reference parameters (cell 20, so a = 0.0488 ~ the reference 0.05), and at other ones.
#[test]
fn gabor_variance_matches_the_analytic_one() {
    let cases = [
        (gabor(64.0), 20),
        (gabor_iso(64.0), 20),
        (
            NoiseKind::Gabor {
                magnitude: 2.5,
                a: Some(wangnoise::noise::gabor::a_for_cell(12.0)),
                f0: 0.1,
                omega0: 1.0,
                impulses: 16.0,
            },
            12,
        ),
    ];
    // One 512x512 render's variance scatters by about 4 % (16 seeds: mean 0.991, sd 0.037
    // anisotropic; 0.999, 0.026 isotropic), so each case averages several seeds.
    for (kind, cell) in cases {
        let mut ratios = Vec::new();
        for seed in [1u32, 2, 3, 4] {
            let f = Field::new(&NoiseSpec::new(kind.clone(), cell, seed), &Addressing::Unbounded).unwrap();
            let v = render_region(&f, -256, -256, 512, 512, RenderPath::Optimized, None);
            ratios.push(variance(&v));
        }
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        eprintln!("{kind:?} cell {cell}: measured / analytic variance {ratios:.4?}, mean {mean:.4}");
        assert!((mean - 1.0).abs() < 0.05, "{kind:?}: {ratios:?}");
    }
}

/// The anisotropic spectrum peaks at F0 along w0; the isotropic one on the ring |f| = F0 with
/// its power spread evenly over angle.
#[test]
fn gabor_spectra_peak_at_f0() {
    let n = 512;
    let (f0, w0) = (0.0625, PI / 4.0);
    // Anisotropic: the power centroid over the half-plane f . u > 0.
    let f = Field::new(&NoiseSpec::new(gabor(64.0), 20, 3), &Addressing::Unbounded).unwrap();
    let p = periodogram(&render_region(&f, 0, 0, n, n, RenderPath::Optimized, None), n);
    let u = (w0.cos(), w0.sin());
    let (mut sx, mut sy, mut sp) = (0.0, 0.0, 0.0);
    let (mut along, mut across) = (0.0, 0.0);
    let sigma = wangnoise::noise::gabor::a_for_cell(20.0) / (2.0 * PI.sqrt()); // the spectral width of the Gaussian bump
    for ky in 0..n {
        for kx in 0..n {
            let (fx, fy) = (freq(kx, n), freq(ky, n));
            let pw = p[ky * n + kx];
            if fx * u.0 + fy * u.1 > 0.0 {
                sx += pw * fx;
                sy += pw * fy;
                sp += pw;
            }
            if (fx - f0 * u.0).hypot(fy - f0 * u.1) < 2.0 * sigma {
                along += pw;
            }
            if (fx + f0 * u.1).hypot(fy - f0 * u.0) < 2.0 * sigma {
                across += pw;
            }
        }
    }
    let (cx, cy) = (sx / sp, sy / sp);
    let (r, ang) = (cx.hypot(cy), cy.atan2(cx));
    eprintln!(
        "anisotropic: peak centroid ({cx:.4}, {cy:.4}) cycles/px: |f| = {r:.4} (F0 {f0}), angle {:.2} deg (w0 45), along/across power {:.0}",
        ang.to_degrees(),
        along / across
    );
    assert!((r - f0).abs() < 0.1 * f0, "|f| {r}");
    assert!((ang - w0).abs() < 0.1, "angle {ang}");
    assert!(along > 50.0 * across, "{along} vs {across}");

    // Isotropic: the annulus-averaged power peaks at F0; four angular sectors hold alike power.
    let f = Field::new(&NoiseSpec::new(gabor_iso(64.0), 20, 3), &Addressing::Unbounded).unwrap();
    let p = periodogram(&render_region(&f, 0, 0, n, n, RenderPath::Optimized, None), n);
    let mut ring = vec![(0.0, 0u32); n / 2];
    let mut sectors = [0.0; 4];
    for ky in 0..n {
        for kx in 0..n {
            let (fx, fy) = (freq(kx, n), freq(ky, n));
            let rho = fx.hypot(fy);
            let b = (rho * n as f64).round() as usize;
            if b < n / 2 {
                ring[b].0 += p[ky * n + kx];
                ring[b].1 += 1;
            }
            if (rho - f0).abs() < 2.0 * sigma {
                // Angle folded to [0, pi): the periodogram is symmetric under f -> -f.
                let a = fy.atan2(fx).rem_euclid(PI);
                sectors[((a / (PI / 4.0)) as usize).min(3)] += p[ky * n + kx];
            }
        }
    }
    let profile: Vec<f64> = ring.iter().map(|&(s, c)| if c > 0 { s / c as f64 } else { 0.0 }).collect();
    // Smooth over 3 bins against the periodogram's per-bin scatter.
    let peak = (1..n / 2 - 1)
        .max_by(|&a, &b| {
            let s = |i: usize| profile[i - 1] + profile[i] + profile[i + 1];
            s(a).partial_cmp(&s(b)).unwrap()
        })
        .unwrap();
    let fpeak = peak as f64 / n as f64;
    let (smin, smax) = sectors.iter().fold((f64::MAX, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
    eprintln!("isotropic: radial peak at {fpeak:.4} cycles/px (F0 {f0}); sector power max/min {:.3}", smax / smin);
    assert!((fpeak - f0).abs() < 0.1 * f0, "peak {fpeak}");
    assert!(smax / smin < 1.3, "{sectors:?}");
}

// ---------------------------------------------------------------- Worley

#[test]
fn worley_distances_are_ordered() {
    // 16 cells a tile: the reach at 0.5 points per cell is up to 5 cells.
    let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
    for metric in [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev] {
        for (points, poisson) in [(0.5, true), (2.0, true), (1.0, false)] {
            for addressing in [Addressing::Unbounded, Addressing::WangMap(t)] {
                let render = |output| {
                    let kind = NoiseKind::Worley { points, poisson, metric, output };
                    let f = Field::new(&NoiseSpec::new(kind, 8, 5), &addressing).unwrap();
                    render_region(&f, -40, -24, 128, 128, RenderPath::Optimized, None)
                };
                let f: Vec<Vec<f32>> = [WorleyOutput::F1, WorleyOutput::F2, WorleyOutput::F3, WorleyOutput::F4]
                    .into_iter()
                    .map(render)
                    .collect();
                let diff = render(WorleyOutput::F2MinusF1);
                let reach_f4 =
                    NoiseKind::Worley { points, poisson, metric, output: WorleyOutput::F4 }.reach().min_band() as f32;
                let id = render(WorleyOutput::CellId);
                for i in 0..f[0].len() {
                    assert!(
                        0.0 <= f[0][i] && f[0][i] <= f[1][i] && f[1][i] <= f[2][i] && f[2][i] <= f[3][i],
                        "{metric:?} {points} {poisson}: {} {} {} {}",
                        f[0][i],
                        f[1][i],
                        f[2][i],
                        f[3][i]
                    );
                    assert!(f[3][i] <= reach_f4, "F4 {} above the reach {reach_f4}", f[3][i]);
                    assert_eq!(
                        diff[i],
                        f[1][i] - f[0][i],
                        "{metric:?} {points} {poisson} {addressing:?} pixel {i}: {} {}",
                        f[0][i],
                        f[1][i]
                    );
                    assert!((0.0..1.0).contains(&id[i]));
                }
            }
        }
    }
}

// ---------------------------------------------------------------- better gradient noise

/// Fraction of periodogram energy above `fc` cycles per pixel.
fn energy_above(p: &[f64], n: usize, fc: f64) -> f64 {
    let (mut hi, mut all) = (0.0, 0.0);
    for ky in 0..n {
        for kx in 0..n {
            let e = p[ky * n + kx];
            all += e;
            if freq(kx, n).hypot(freq(ky, n)) > fc {
                hi += e;
            }
        }
    }
    hi / all
}

/// Kensler's kernel band-limits better than Perlin's interpolation at the same lattice
/// spacing: less of the energy lies above the lattice frequency.
#[test]
fn better_gradient_is_better_band_limited_than_perlin() {
    let (n, cell) = (256, 8);
    let frac = |kind: NoiseKind, fc: f64| {
        let mut e = 0.0;
        for seed in [1u32, 2] {
            let f = Field::new(&NoiseSpec::new(kind.clone(), cell, seed), &Addressing::Unbounded).unwrap();
            e += energy_above(&periodogram(&render_region(&f, 0, 0, n, n, RenderPath::Optimized, None), n), n, fc);
        }
        e / 2.0
    };
    // Above 3/4 of the lattice frequency less energy; above the lattice frequency under half.
    // (Below it the kernel's negative lobe moves energy up from low frequencies, so the
    // fraction above 1/2 is larger for better gradient noise; far above, pixel sampling
    // dominates both and they are alike.)
    for (fc, factor) in [(0.75, 0.8), (1.0, 0.5)] {
        let fc = fc / cell as f64;
        let bgn = frac(NoiseKind::BetterGradient, fc);
        let perlin = frac(NoiseKind::by_name("perlin").unwrap(), fc);
        let xor = frac(NoiseKind::by_name("perlin-xor").unwrap(), fc);
        eprintln!("energy above {fc:.4} cycles/px: better gradient {bgn:.5}, perlin {perlin:.5}, perlin-xor {xor:.5}");
        assert!(bgn < factor * perlin && bgn < factor * xor, "{bgn} vs {perlin} / {xor}");
    }
}

// ---------------------------------------------------------------- paths and invariants

/// The default and the optimized paths give identical output under every addressing, with
/// octaves.
#[test]
fn default_and_optimized_paths_agree() {
    // 8 cells a tile: Manhattan Worley at 2 points per cell reaches 3 (7 at least).
    let t = TilingSpec { colors: 3, tile_size: 64, band: None, ..TilingSpec::default() };
    let mapping = TileMapping::new(&MappingSpec::Pcg, 3, 2).unwrap();
    let mut kinds = cell_kinds();
    kinds.push(worley(WorleyOutput::CellId, WorleyMetric::Chebyshev));
    kinds.push(NoiseKind::Worley {
        points: 1.0,
        poisson: false,
        metric: WorleyMetric::Euclidean,
        output: WorleyOutput::F4,
    });
    for kind in kinds {
        for octaves in [1, 2] {
            let mut s = NoiseSpec::new(kind.clone(), 8, 4);
            if octaves > 1 {
                s.fractal = Fractal { mode: FractalMode::Fbm, octaves, lacunarity: 2, gain: 0.5 };
            }
            for a in [
                Addressing::Unbounded,
                Addressing::Periodic { period: 96 },
                Addressing::WangMap(t),
                Addressing::WangPlane(t, mapping.clone()),
            ] {
                let f = Field::new(&s, &a).unwrap();
                let d = render_region(&f, -30, -7, 100, 70, RenderPath::Default, None);
                let o = render_region(&f, -30, -7, 100, 70, RenderPath::Optimized, None);
                assert!(d == o, "{kind:?} octaves {octaves} {a:?}");
            }
        }
    }
}

/// Invariant 1: the plane read from the map equals direct evaluation on the plane, bit for
/// bit, at the smallest band and a wider one, K in {2, 3}, several mappings.
#[test]
fn map_equals_plane() {
    let mut case = 0u32;
    for kind in cell_kinds() {
        let min = kind.reach().min_band();
        for k in [2u32, 3] {
            for band in [min, min + 1] {
                case += 1;
                // At least 6 cells a tile, and room for both bands and a cell between.
                let t = TilingSpec {
                    colors: k,
                    tile_size: 8 * (2 * band + 1).max(6),
                    band: Some(band),
                    ..TilingSpec::default()
                };
                let s = NoiseSpec::new(kind.clone(), 8, case * 7919);
                let maps = mappings(k);
                let m = TileMapping::new(&maps[case as usize % maps.len()], k, case).unwrap();
                let path = if case % 2 == 0 { RenderPath::Default } else { RenderPath::Optimized };
                let (assembled, direct) = plane_both(&s, &t, &m, (-3, -2, 5, 4), path);
                assert!(assembled == direct, "{kind:?} K={k} band={band}");
            }
        }
    }
}

/// The whole map rendered with a hand-built addressing (to construct what the public
/// `Field` API refuses: a band narrower than the noise needs).
fn render_with<N: Noise2, A: Address2>(noise: &N, addr: &A, side: usize, cell: u32) -> Vec<f32> {
    let mut out = vec![0.0f32; side * side];
    for (b, block) in out.chunks_mut(side * 32).enumerate() {
        let grid = Grid { x0: 0, y0: (b * 32) as i64, width: side, cell };
        noise.fill_rows(addr, &grid, grid.y0, block);
    }
    out
}

/// Invariant 2 and its mutation test: a plane assembled from the map is seamless; a map whose
/// band is one cell (lattice row) too narrow is not.
#[test]
fn seamless_and_a_band_too_narrow_is_caught() {
    for kind in cell_kinds() {
        for k in [2u32, 3] {
            let cell = 16u32;
            let tile = cell * (2 * kind.reach().min_band() + 1).max(4);
            let t = TilingSpec { colors: k, tile_size: tile, band: None, ..TilingSpec::default() };
            let s = NoiseSpec::new(kind.clone(), cell, 11);
            let mapping = TileMapping::new(&MappingSpec::Pcg, k, 5).unwrap();
            let (w, h) = (tile as usize * 10, tile as usize * 8);
            let good = map(&s, &t);
            let sampler = WangSampler::new(&good, 1, &t, &mapping).unwrap();
            let ok = seam_stats(&sampler.region(0, 0, w, h), w, h, tile as usize);

            // Mutation: the same noise keyed with band 0 and the reach it does not have.
            let layout = WeiLayout::new(k).unwrap();
            let c = tile / cell;
            let side = t.map_side() as usize;
            let broken = match &kind {
                NoiseKind::BetterGradient => {
                    let addr = Wang::new(MapColors::new(layout), c, 0, Reach::Lattice { rows: 0 }).unwrap();
                    let n = BetterGradientNoise::new(11, addr.key_extent()).unwrap();
                    render_with(&n, &addr, side, cell)
                }
                _ => {
                    let addr = Wang::new(MapColors::new(layout), c, 0, Reach::Cells { cells: 0 }).unwrap();
                    match kind {
                        NoiseKind::Gabor { impulses, omega0, .. } => {
                            let p = GaborParams { impulses, omega0, ..GaborParams::default() };
                            render_with(
                                &GaborNoise::new(&p, 11, addr.key_extent(), cell, 1).unwrap(),
                                &addr,
                                side,
                                cell,
                            )
                        }
                        NoiseKind::GaborIsotropic { impulses, .. } => {
                            let p = GaborParams { impulses, isotropic: true, ..GaborParams::default() };
                            render_with(
                                &GaborNoise::new(&p, 11, addr.key_extent(), cell, 1).unwrap(),
                                &addr,
                                side,
                                cell,
                            )
                        }
                        NoiseKind::Worley { points, poisson, metric, output } => render_with(
                            &WorleyNoise::new(points, poisson, metric, output, 11).unwrap(),
                            &addr,
                            side,
                            cell,
                        ),
                        _ => unreachable!(),
                    }
                }
            };
            let sampler = WangSampler::new(&broken, 1, &t, &mapping).unwrap();
            let bad = seam_stats(&sampler.region(0, 0, w, h), w, h, tile as usize);
            eprintln!(
                "{} K={k}: seam/inner max jump {:.2} (band ok), {:.2} (band too narrow); means {:.2}, {:.2}",
                kind.name(),
                ok.seam_max / ok.inner_max,
                bad.seam_max / bad.inner_max,
                ok.seam_mean / ok.inner_mean,
                bad.seam_mean / bad.inner_mean
            );
            assert!(seamless(&ok), "{kind:?} K={k}: {ok:?}");
            assert!(!seamless(&bad), "{kind:?} K={k}: a band too narrow passed: {bad:?}");
            assert!(bad.seam_max > 2.0 * ok.seam_max, "{kind:?} K={k}: {ok:?} vs {bad:?}");
        }
    }
}

/// Invariant 3: with band r around reach q, pixels in a strip of r - q cells along each edge
/// (their whole footprint inside the band) are bit-identical in every map tile sharing that
/// edge's color, along the whole edge (near corners the footprint's other keys are corner
/// keys, the same in every tile); the next cell inward is not. At the minimal band r = q
/// the strip is empty.
#[test]
fn band_identity() {
    let w = 4usize;
    for kind in cell_kinds() {
        let q = kind.reach().min_band() as usize;
        // Room for inner cells beside the widest band (q + 2).
        let c = (2 * q + 6).max(8);
        // Worley reads ring R only where the rings within it leave F_n open (rarely), so its
        // identical strip is practically wider than band - R cells: beyond the band it differs.
        let worley = matches!(kind, NoiseKind::Worley { .. });
        for k in [2u32, 3] {
            for band in q..q + 3 {
                let t = TilingSpec {
                    colors: k,
                    tile_size: (w * c) as u32,
                    band: Some(band as u32),
                    ..TilingSpec::default()
                };
                let m = map(&NoiseSpec::new(kind.clone(), w as u32, 3), &t);
                let layout = WeiLayout::new(k).unwrap();
                let (side, ts) = (t.map_side() as usize, t.tile_size as usize);
                // Pixels at depths `depths` from edge `edge`, along the whole edge.
                let strip = |col: u32, row: u32, edge: usize, depths: std::ops::Range<usize>| {
                    let (ox, oy) = (col as usize * ts, row as usize * ts);
                    let mut v = Vec::new();
                    for a in 0..ts {
                        for d in depths.clone() {
                            let (x, y) = match edge {
                                0 => (d, a),
                                1 => (ts - 1 - d, a),
                                2 => (a, d),
                                _ => (a, ts - 1 - d),
                            };
                            v.push(m[(oy + y) * side + ox + x]);
                        }
                    }
                    v
                };
                let inside = 0..(band - q) * w;
                let far = if worley { band } else { band - q };
                let beyond = far * w..(far + 1) * w;
                for edge in 0..4 {
                    let mut first: Vec<Option<(Vec<f32>, Vec<f32>)>> = vec![None; k as usize];
                    let mut beyond_differs = false;
                    for (col, row, tile) in layout.tiles() {
                        let color = [tile.w, tile.e, tile.n, tile.s][edge] as usize;
                        let (a, b) = (strip(col, row, edge, inside.clone()), strip(col, row, edge, beyond.clone()));
                        match &first[color] {
                            None => first[color] = Some((a, b)),
                            Some((fa, fb)) => {
                                assert!(fa == &a, "{kind:?} K={k} band={band} edge {edge} color {color}");
                                beyond_differs |= fb != &b;
                            }
                        }
                    }
                    assert!(beyond_differs, "{kind:?} K={k} band={band} edge {edge}: the strip is wider than r - q");
                    assert!(
                        inside.is_empty() || first[0].as_ref().unwrap().0 != first[1].as_ref().unwrap().0,
                        "{kind:?} edge {edge}: colors alike"
                    );
                }
            }
        }
    }
}

/// Invariant 7: the same bytes on one thread and on many.
#[test]
fn deterministic_across_thread_counts() {
    let mapping = TileMapping::new(&MappingSpec::Md5, 2, 3).unwrap();
    for kind in cell_kinds() {
        let band = kind.reach().min_band().max(2);
        let t =
            TilingSpec { colors: 2, tile_size: 8 * (2 * band + 1).max(6), band: Some(band), ..TilingSpec::default() };
        let s = NoiseSpec::new(kind.clone(), 8, 9);
        let run = || {
            let a = map(&s, &t);
            let f = Field::new(&s, &Addressing::WangPlane(t, mapping.clone())).unwrap();
            let b = render_region(&f, -100, 37, 200, 100, RenderPath::Optimized, None);
            (a, b)
        };
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(run);
        let many = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap().install(run);
        assert!(one == many, "{kind:?}");
    }
}

#[test]
fn kinds_are_named_and_checked() {
    for &name in NoiseKind::NAMES {
        assert_eq!(NoiseKind::by_name(name).unwrap().name(), name);
    }
    // An explicit a must make the kernel radius the cell size.
    let kind = NoiseKind::Gabor { magnitude: 1.0, a: Some(0.05), f0: 0.0625, omega0: 0.5, impulses: 64.0 };
    let e = Field::new(&NoiseSpec::new(kind, 16, 0), &Addressing::Unbounded).unwrap_err().to_string();
    assert!(e.contains("cell size 20"), "{e}");
    // Better gradient noise needs band 1.
    let t = TilingSpec { colors: 2, tile_size: 32, band: Some(0), ..TilingSpec::default() };
    assert!(Field::new(&NoiseSpec::new(NoiseKind::BetterGradient, 8, 0), &Addressing::WangMap(t)).is_err());
}
