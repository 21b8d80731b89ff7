//! The analysis module on constructed cases, the repetition index, and invariant 6 (docs/design.md,
//! "Invariants"): the Wang map keeps the spectrum and the histogram of the unbounded noise, within
//! thresholds derived in `docs/analysis.md`, and a wrong addressing fails the same check.

use wangnoise::address::{Address2, EdgeColors, MapColors, Wang};
use wangnoise::analysis::*;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::hash::SplitMix64;
use wangnoise::noise::{BetterGradientNoise, GaborNoise, GaborParams, Grid, Noise2, WorleyNoise};
use wangnoise::raster::{render_map, render_region, WangSampler};
use wangnoise::tiling::{MappingSpec, TileMapping, WeiLayout};

fn white(w: usize, h: usize, seed: u64) -> Vec<f32> {
    let mut r = SplitMix64::new(seed);
    (0..w * h).map(|_| (r.next_u64() >> 40) as f32 / (1u64 << 24) as f32 - 0.5).collect()
}

fn img(d: &[f32], w: usize, h: usize) -> ImageRef<'_> {
    ImageRef::new(d, w, h).unwrap()
}

#[test]
fn periodogram_keeps_parseval_and_finds_a_sinusoid() {
    let (w, h) = (64usize, 48usize);
    // 5 cycles along x, 3 along y.
    let d: Vec<f32> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            (std::f64::consts::TAU * (5.0 * x / w as f64 + 3.0 * y / h as f64)).cos() as f32 + 0.25
        })
        .collect();
    let p = Periodogram::new(img(&d, w, h), Window::None);
    let mean = d.iter().map(|&v| v as f64).sum::<f64>() / d.len() as f64;
    let ss: f64 = d.iter().map(|&v| (v as f64 - mean).powi(2)).sum();
    assert!((p.total() - ss).abs() < 1e-6 * ss, "Parseval: {} vs {ss}", p.total());
    assert!(p.power[0] < 1e-9, "the mean is removed");
    // All power at (5, 3) and its mirror (-5, -3).
    let at = |kx: usize, ky: usize| p.power[ky * w + kx];
    assert!((at(5, 3) + at(w - 5, h - 3) - ss).abs() < 1e-6 * ss);
    // Centred: DC at (w/2, h/2), so (5, 3) sits at (w/2 + 5, h/2 + 3).
    let c = p.centred();
    assert_eq!(c[(h / 2 + 3) * w + w / 2 + 5], at(5, 3));
    // The radial peak is at |(5/64, 3/48)| cycles per pixel, within a ring.
    let r = p.radial();
    let f = ((5.0f64 / 64.0).powi(2) + (3.0f64 / 48.0).powi(2)).sqrt();
    assert!((r.peak_freq() - f).abs() <= 0.5 / 48.0 + 1e-12, "{} vs {f}", r.peak_freq());
    assert_eq!(r.count[0], 1, "ring 0 is DC alone");
    assert!(r.count.iter().sum::<u64>() as usize <= w * h);
}

#[test]
fn white_noise_has_a_flat_spectrum_and_the_sampling_floor_holds() {
    let n = 256;
    let a = white(n, n, 1);
    let b = white(n, n, 2);
    let ra = Periodogram::new(img(&a, n, n), Window::None).radial();
    let rb = Periodogram::new(img(&b, n, n), Window::None).radial();
    // Variance of U(-0.5, 0.5) is 1/12: flat at 1/12 in every ring (beyond the few-bin ones).
    // Each ring is within 5 of its standard errors, sqrt(2 / count), of 1/12.
    for (i, (&p, &c)) in ra.power.iter().zip(&ra.count).enumerate().skip(2) {
        assert!((p * 12.0 - 1.0).abs() < 5.0 * (2.0 / c as f64).sqrt(), "ring {i}: {p}");
    }
    // Two independent white-noise periodograms differ by the derived sampling floor.
    let d = ra.relative_l2(&rb).unwrap();
    let e = rb.expected_sampling_l2(1);
    assert!(d > 0.7 * e && d < 1.3 * e, "measured {d}, expected {e}");
    assert!((ra.log_distance_db(&ra, 1e-10).unwrap()).abs() < 1e-12);
    assert_eq!(ra.relative_l2(&ra).unwrap(), 0.0);
    let m = RadialSpectrum::mean(&[ra.clone(), rb.clone()]).unwrap();
    assert!((m.power[20] - 0.5 * (ra.power[20] + rb.power[20])).abs() < 1e-15);
    // A Hann window keeps the level of white noise.
    let h = Periodogram::new(img(&a, n, n), Window::Hann).radial();
    let mean: f64 = h.power[8..].iter().sum::<f64>() / (h.power.len() - 8) as f64;
    assert!((mean * 12.0 - 1.0).abs() < 0.05, "{mean}");
}

#[test]
fn histogram_distances_and_table_2_normalisations() {
    let a: Vec<f32> = (0..1000).map(|i| (i % 100) as f32 / 100.0).collect();
    let b: Vec<f32> = a.iter().map(|v| v + 2.0).collect();
    let (ha, hb) = Histogram::pair(&a, &b, 32).unwrap();
    assert_eq!(ha.total_variation(&ha).unwrap(), 0.0);
    assert!((ha.total_variation(&hb).unwrap() - 1.0).abs() < 1e-12, "disjoint: 1");
    assert_eq!(ha.total(), 1000);
    // Out-of-range values count: a histogram over [0, 0.5] puts half of `a` in `over`.
    let h = Histogram::new(&a, 10, 0.0, 0.495).unwrap();
    assert_eq!(h.over, 500);
    // A skewed copy: every normalisation lies in [-1, 1]; the normalised difference reaches 1.
    let c: Vec<f32> = a.iter().map(|v| v * v).collect();
    let (ha, hc) = Histogram::pair(&a, &c, 20).unwrap();
    for norm in DiffNorm::ALL {
        let d = ha.difference(&hc, norm).unwrap();
        assert!(d.iter().all(|v| (-1.0..=1.0).contains(v)), "{norm:?}");
        let m = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if norm == DiffNorm::LargestDifference {
            assert!((m - 1.0).abs() < 1e-12, "{norm:?} {m}");
        }
    }
    // Per bin: a bin only one histogram has is +-1.
    let d = ha.difference(&hc, DiffNorm::PerBin).unwrap();
    let pc = hc.probabilities();
    for (v, q) in d.iter().zip(&pc) {
        if *q == 0.0 {
            assert_eq!(*v, 1.0);
        }
    }
    assert!(Histogram::new(&a, 0, 0.0, 1.0).is_err());
    assert!(ha.total_variation(&Histogram::new(&a, 7, 0.0, 1.0).unwrap()).is_err());
}

#[test]
fn seam_statistics_tell_seams_from_insides() {
    // A smooth ramp inside each 8-pixel tile that restarts at every seam.
    let (w, h) = (32usize, 16usize);
    let d: Vec<f32> = (0..w * h).map(|i| ((i % w) % 8) as f32 * 0.1 + ((i / w) % 8) as f32 * 0.01).collect();
    let s = seam_stats(img(&d, w, h), 8, 0, 0).unwrap();
    assert!((s.inner_max - 0.1).abs() < 1e-6);
    assert!((s.seam_max - 0.7).abs() < 1e-6);
    assert!(!s.seamless(1.5) && s.max_ratio() > 6.0);
    // Shifting the tile grid by 4 pixels makes the real seams count as insides.
    let t = seam_stats(img(&d, w, h), 8, 4, 4).unwrap();
    assert!(t.inner_max > 0.6);
    assert!(seam_stats(img(&d, w, h), 64, 0, 0).is_err());
}

/// Brute-force Pearson correlation of the overlap at `(dx, dy)`.
fn pearson(d: &[f32], w: usize, h: usize, dx: i64, dy: i64) -> f64 {
    let (mut a, mut b) = (vec![], vec![]);
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let (x2, y2) = (x + dx, y + dy);
            if (0..w as i64).contains(&x2) && (0..h as i64).contains(&y2) {
                a.push(d[(y * w as i64 + x) as usize] as f64);
                b.push(d[(y2 * w as i64 + x2) as usize] as f64);
            }
        }
    }
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(&b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

#[test]
fn autocorrelation_is_the_overlap_pearson_correlation() {
    let (w, h) = (23usize, 17usize);
    // Smooth-ish data: white noise plus a ramp, so overlap means matter.
    let d: Vec<f32> = white(w, h, 5).iter().enumerate().map(|(i, v)| v + (i % w) as f32 * 0.05).collect();
    let a = autocorrelation(img(&d, w, h), 9, 7).unwrap();
    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (-3, 2), (9, 7), (-9, -7), (5, -6)] {
        let want = pearson(&d, w, h, dx, dy);
        assert!((a.at(dx, dy) - want).abs() < 1e-5, "({dx},{dy}): {} vs {want}", a.at(dx, dy));
    }
    // Two images at once (the shared FFT) give the same as one at a time.
    let e = white(w, h, 6);
    let both = autocorrelations(&[img(&d, w, h), img(&e, w, h)], 9, 7).unwrap();
    let single = autocorrelation(img(&e, w, h), 9, 7).unwrap();
    for (x, y) in both[1].r.iter().zip(&single.r) {
        assert!((x - y).abs() < 1e-5);
    }
    assert!(autocorrelation(img(&d, w, h), 23, 1).is_err());
}

#[test]
fn repetition_index_of_constructed_cases() {
    // A periodic image: a 64x48 block of white noise repeated over 256x192 scores 1 at a
    // multiple of the period.
    let block = white(64, 48, 9);
    let (w, h) = (256usize, 192usize);
    let tiled: Vec<f32> = (0..w * h).map(|i| block[(i / w % 48) * 64 + i % w % 64]).collect();
    let p = RepetitionParams::half_window(w, h, 8.0);
    let r = repetition_index(img(&tiled, w, h), p).unwrap();
    assert!(r.index > 0.9999, "{r:?}");
    assert!(r.offset.0 % 64 == 0 && r.offset.1 % 48 == 0, "{r:?}");
    // White noise scores about 4.5 / sqrt(overlap).
    let wn = white(w, h, 10);
    let r = repetition_index(img(&wn, w, h), p).unwrap();
    assert!(r.index < 0.05, "{r:?}");
    assert!(r.index > 0.0);
    // A constant image has no defined correlation anywhere.
    assert!(repetition_index(img(&vec![1.0; w * h], w, h), p).is_err());
    // The feature size must be at least a pixel.
    assert!(repetition_index(img(&wn, w, h), RepetitionParams { min_offset: 0.5, ..p }).is_err());
}

#[test]
fn repetition_index_orders_periodic_wang_and_unbounded_noise() {
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 8, 3);
    let (w, h) = (512usize, 256usize);
    let p = RepetitionParams::half_window(w, h, 16.0);
    let periodic = render_region(
        &Field::new(&spec, &Addressing::Periodic { period: 128 }).unwrap(),
        0,
        0,
        w,
        h,
        RenderPath::Optimized,
        None,
    );
    let unbounded =
        render_region(&Field::new(&spec, &Addressing::Unbounded).unwrap(), 0, 0, w, h, RenderPath::Optimized, None);
    let t = TilingSpec { colors: 2, tile_size: 32, band: None, ..TilingSpec::default() };
    let m = render_map(&Field::new(&spec, &Addressing::WangMap(t)).unwrap(), &t, RenderPath::Optimized, None);
    let mapping = TileMapping::new(&MappingSpec::Pcg, 2, 1).unwrap();
    let wang = WangSampler::new(&m, 1, &t, &mapping).unwrap().region(0, 0, w, h);
    let r = repetition_indices(&[img(&periodic, w, h), img(&wang, w, h), img(&unbounded, w, h)], p).unwrap();
    assert!(r[0].index > 0.9999 && r[0].offset == (128, 0), "the shortest offset of the period: {:?}", r[0]);
    assert!(r[1].index < 0.6 && r[1].offset.0 % 32 == 0 && r[1].offset.1 % 32 == 0, "{:?}", r[1]);
    assert!(r[2].index < r[1].index && r[2].index < 0.25, "{:?}", r[2]);
}

#[test]
fn analysis_is_the_same_on_one_thread() {
    let (w, h) = (200usize, 120usize);
    let d = white(w, h, 3);
    let p = RepetitionParams::half_window(w, h, 4.0);
    let (a, b) = (Periodogram::new(img(&d, w, h), Window::Hann), repetition_index(img(&d, w, h), p).unwrap());
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let (a1, b1) =
        pool.install(|| (Periodogram::new(img(&d, w, h), Window::Hann), repetition_index(img(&d, w, h), p).unwrap()));
    assert!(a == a1 && b == b1);
}

// ---- Invariant 6 ------------------------------------------------------------------------

/// The paper's setting: K = 2, 16 tiles of 128 pixels, cell 16, a 512^2 map.
const T: TilingSpec = TilingSpec::edge(2, 128);
const SIDE: usize = 512;
const CELL: u32 = 16;
/// Seeds of the maps and of the independent unbounded references: arbitrary large values.
/// (Olano's BBS hash leaves small keys badly mixed when the seed is small, below about 250:
/// see `docs/analysis.md`.)
const MAP_SEEDS: [u32; 4] = [0x2545_f491, 0x9e37_79b9, 0x7f4a_7c15, 0x6a09_e667];
const REF_SEEDS: [u32; 4] = [0xbb67_ae85, 0x3c6e_f372, 0xa54f_f53a, 0x510e_527f];

/// Thresholds of invariant 6, derived in `docs/analysis.md`.
const L2_FACTOR: f64 = 5.0;
const MAX_LOG_DB: f64 = 1.8;
const MAX_TV: f64 = 0.06;
const BINS: usize = 64;

fn kind(name: &str) -> NoiseKind {
    let mut k = NoiseKind::by_name(name).unwrap();
    // Fewer Gabor impulses keep the test fast; both sides of every comparison use the same.
    if let NoiseKind::Gabor { impulses, .. } | NoiseKind::GaborIsotropic { impulses, .. } = &mut k {
        *impulses = 16.0;
    }
    k
}

/// Map colors taken from the wrong tile: the zone of each edge line is keyed by the color of
/// the next line over. The map is still a continuous noise image, but its edges no longer
/// carry the colors Wei's layout says, so a plane laid from it has seams.
struct WrongTile(MapColors);

impl EdgeColors for WrongTile {
    fn v(&self, ex: i32, ty: i32) -> u32 {
        self.0.v(ex + 1, ty)
    }
    fn h(&self, tx: i32, ey: i32) -> u32 {
        self.0.h(tx, ey + 1)
    }
    fn map_tile(&self, tx: i32, ty: i32) -> (u32, u32) {
        self.0.map_tile(tx, ty)
    }
    fn layout(&self) -> WeiLayout {
        self.0.layout()
    }
}

/// The map of `kind` under the wrong-tile addressing.
fn wrong_tile_map(kind: &NoiseKind, seed: u32) -> Vec<f32> {
    let reach = kind.reach();
    let w =
        Wang::new(WrongTile(MapColors::new(WeiLayout::new(2).unwrap())), T.tile_size / CELL, reach.min_band(), reach)
            .unwrap();
    let e = w.key_extent();
    let g = Grid { x0: 0, y0: 0, width: SIDE, cell: CELL };
    let mut out = vec![0.0; SIDE * SIDE];
    let gabor = |magnitude, a, f0, omega0, impulses, isotropic| {
        GaborNoise::new(&GaborParams { magnitude, a, f0, omega0, impulses, isotropic }, seed, e, CELL, 1).unwrap()
    };
    match kind.clone() {
        NoiseKind::Perlin { .. } | NoiseKind::PerlinXor { .. } | NoiseKind::PerlinHash | NoiseKind::Olano { .. } => {
            kind.gradient_noise(seed, e).unwrap().fill_rows(&w, &g, 0, &mut out)
        }
        NoiseKind::Gabor { magnitude, a, f0, omega0, impulses } => {
            gabor(magnitude, a, f0, omega0, impulses, false).fill_rows(&w, &g, 0, &mut out)
        }
        NoiseKind::GaborIsotropic { magnitude, a, f0, impulses } => {
            gabor(magnitude, a, f0, 0.0, impulses, true).fill_rows(&w, &g, 0, &mut out)
        }
        NoiseKind::Worley { points, poisson, metric, output } => {
            WorleyNoise::new(points, poisson, metric, output, seed).unwrap().fill_rows(&w, &g, 0, &mut out)
        }
        NoiseKind::BetterGradient => BetterGradientNoise::new(seed, e).unwrap().fill_rows(&w, &g, 0, &mut out),
    }
    out
}

/// A plane of `SIDE^2` pixels laid from `map` by a pcg mapping.
fn plane_from(map: &[f32], seed: u32) -> Vec<f32> {
    plane_of(map, &T, seed)
}

/// The same from a map of tiling `t`.
fn plane_of(map: &[f32], t: &TilingSpec, seed: u32) -> Vec<f32> {
    let mapping = TileMapping::new(&MappingSpec::Pcg, t.colors, seed).unwrap();
    WangSampler::new(map, 1, t, &mapping).unwrap().region(0, 0, SIDE, SIDE)
}

/// The unbounded noise `k` of every reference seed (`SIDE^2`), and their mean spectrum.
fn references(k: &NoiseKind) -> (Vec<Vec<f32>>, RadialSpectrum) {
    let refs: Vec<Vec<f32>> = REF_SEEDS
        .iter()
        .map(|&s| {
            let f = Field::new(&NoiseSpec::new(k.clone(), CELL, s), &Addressing::Unbounded).unwrap();
            render_region(&f, 0, 0, SIDE, SIDE, RenderPath::Optimized, None)
        })
        .collect();
    let rs = spectrum(&refs);
    (refs, rs)
}

/// Invariant 6's numbers for a set of images against the references.
#[derive(Debug)]
struct Check {
    l2: f64,
    l2_max: f64,
    log_db: f64,
    tv: f64,
}

impl Check {
    fn passes(&self) -> bool {
        self.l2 <= self.l2_max && self.log_db <= MAX_LOG_DB && self.tv <= MAX_TV
    }
}

fn spectrum(set: &[Vec<f32>]) -> RadialSpectrum {
    let r: Vec<RadialSpectrum> =
        set.iter().map(|d| Periodogram::new(img(d, SIDE, SIDE), Window::Hann).radial()).collect();
    RadialSpectrum::mean(&r).unwrap()
}

fn check(set: &[Vec<f32>], refs: &[Vec<f32>], ref_spectrum: &RadialSpectrum) -> Check {
    let s = spectrum(set);
    let (a, b): (Vec<f32>, Vec<f32>) = (set.concat(), refs.concat());
    let (ha, hb) = Histogram::pair(&a, &b, BINS).unwrap();
    Check {
        l2: s.relative_l2(ref_spectrum).unwrap(),
        l2_max: L2_FACTOR * ref_spectrum.expected_sampling_l2(set.len() as u32),
        log_db: s.log_distance_db(ref_spectrum, 1e-10).unwrap(),
        tv: ha.total_variation(&hb).unwrap(),
    }
}

fn invariant_6(name: &str) {
    let k = kind(name);
    let render = |seed: u32, addressing: &Addressing| {
        let f = Field::new(&NoiseSpec::new(k.clone(), CELL, seed), addressing).unwrap();
        render_region(&f, 0, 0, SIDE, SIDE, RenderPath::Optimized, None)
    };
    let (refs, rs) = references(&k);
    let maps: Vec<Vec<f32>> = MAP_SEEDS.iter().map(|&s| render(s, &Addressing::WangMap(T))).collect();
    let planes: Vec<Vec<f32>> = maps.iter().zip(MAP_SEEDS).map(|(m, s)| plane_from(m, s)).collect();
    let c = check(&maps, &refs, &rs);
    eprintln!("{name} map: {c:?}");
    assert!(c.passes(), "{name}: the Wang map's statistics left the thresholds: {c:?}");
    let c = check(&planes, &refs, &rs);
    eprintln!("{name} plane: {c:?}");
    assert!(c.passes(), "{name}: the plane laid from the map left the thresholds: {c:?}");

    // Mutation 1, keys from the wrong tile: the map alone still looks like the noise (it is a
    // continuous noise image), but the plane laid from it does not.
    let wrong: Vec<Vec<f32>> = MAP_SEEDS.iter().map(|&s| wrong_tile_map(&k, s)).collect();
    let c = check(&wrong.iter().zip(MAP_SEEDS).map(|(m, s)| plane_from(m, s)).collect::<Vec<_>>(), &refs, &rs);
    eprintln!("{name} wrong-tile plane: {c:?}");
    assert!(!c.passes(), "{name}: a plane from a map keyed by the wrong tiles passed: {c:?}");
    // Mutation 2: a plane assembled from an ordinary unbounded texture of map size.
    let plain: Vec<Vec<f32>> = MAP_SEEDS.iter().map(|&s| plane_from(&render(s, &Addressing::Unbounded), s)).collect();
    let c = check(&plain, &refs, &rs);
    eprintln!("{name} unbounded-texture plane: {c:?}");
    assert!(!c.passes(), "{name}: a plane from an unbounded texture passed: {c:?}");
}

#[test]
fn invariant_6_perlin() {
    invariant_6("perlin");
}
#[test]
fn invariant_6_perlin_xor() {
    invariant_6("perlin-xor");
}
#[test]
fn invariant_6_olano() {
    invariant_6("olano");
}
#[test]
fn invariant_6_gabor() {
    invariant_6("gabor");
}
#[test]
fn invariant_6_gabor_isotropic() {
    invariant_6("gabor-isotropic");
}
#[test]
fn invariant_6_worley() {
    invariant_6("worley");
}
#[test]
fn invariant_6_better_gradient() {
    invariant_6("better-gradient");
}

/// Invariant 6 for corner tiles (issue 16), every noise: the K = 2 map (16 tiles of 128 px) and
/// the planes laid from it, and planes of K = 3 corner tiles of 48 px for the lattice noises
/// (the configuration of docs/analysis.md's lowest repetition index; 96 px for cell noises),
/// against the same unbounded references.
#[test]
fn invariant_6_corner_tiles_and_tile_variants() {
    use wangnoise::tiling::TileKind;
    for name in NoiseKind::NAMES {
        let k = kind(name);
        let (refs, rs) = references(&k);
        // Cell noises need more than 3 cells a tile: Gabor's 48-px planes leave the thresholds
        // with corner tiles (L2 0.49 against 0.375) and further with edge tiles (0.81);
        // Worley's reach does not fit them at all.
        let small = if matches!(k.reach(), wangnoise::address::Reach::Lattice { .. }) { 48 } else { 96 };
        let tilings = [
            TilingSpec { colors: 2, tile_size: 128, band: None, kind: TileKind::Corner, variants: 1 },
            TilingSpec { colors: 3, tile_size: small, band: None, kind: TileKind::Corner, variants: 1 },
            // Tile variants: two copies of the edge set (a 1024 x 512 map).
            TilingSpec { colors: 2, tile_size: 128, band: None, kind: TileKind::Edge, variants: 2 },
        ];
        for t in tilings {
            let what = format!("{name} {:?} K={} V={}", t.kind, t.colors, t.variants);
            let (w, h) = (t.map_width() as usize, t.map_side() as usize);
            let maps: Vec<Vec<f32>> = MAP_SEEDS
                .iter()
                .map(|&s| {
                    let f = Field::new(&NoiseSpec::new(k.clone(), CELL, s), &Addressing::WangMap(t)).unwrap();
                    render_map(&f, &t, RenderPath::Optimized, None)
                })
                .collect();
            let planes: Vec<Vec<f32>> = maps.iter().zip(MAP_SEEDS).map(|(m, s)| plane_of(m, &t, s)).collect();
            if (w, h) == (SIDE, SIDE) {
                let c = check(&maps, &refs, &rs);
                eprintln!("{what} map: {c:?}");
                assert!(c.passes(), "{what}: the map's statistics left the thresholds: {c:?}");
            }
            let c = check(&planes, &refs, &rs);
            eprintln!("{what} plane: {c:?}");
            assert!(c.passes(), "{what}: the plane's statistics left the thresholds: {c:?}");
        }
    }
}

/// The measurements behind the thresholds (docs/analysis.md): for every noise, the distance
/// between two independent unbounded sets (the null), and the map, plane and mutants against
/// the references. Run with `cargo test -p wangnoise --test analysis -- --ignored --nocapture`.
#[test]
#[ignore]
fn invariant_6_calibration() {
    const OTHER_SEEDS: [u32; 4] = [0x9b05_688c, 0x1f83_d9ab, 0x5be0_cd19, 0xcbbb_9d5d];
    for name in NoiseKind::NAMES {
        let k = kind(name);
        let render = |seed: u32, addressing: &Addressing| {
            let f = Field::new(&NoiseSpec::new(k.clone(), CELL, seed), addressing).unwrap();
            render_region(&f, 0, 0, SIDE, SIDE, RenderPath::Optimized, None)
        };
        let (refs, rs) = references(&k);
        let other: Vec<Vec<f32>> = OTHER_SEEDS.iter().map(|&s| render(s, &Addressing::Unbounded)).collect();
        let maps: Vec<Vec<f32>> = MAP_SEEDS.iter().map(|&s| render(s, &Addressing::WangMap(T))).collect();
        let planes: Vec<Vec<f32>> = maps.iter().zip(MAP_SEEDS).map(|(m, s)| plane_from(m, s)).collect();
        let wrong: Vec<Vec<f32>> = MAP_SEEDS.iter().map(|&s| plane_from(&wrong_tile_map(&k, s), s)).collect();
        let plain: Vec<Vec<f32>> =
            MAP_SEEDS.iter().map(|&s| plane_from(&render(s, &Addressing::Unbounded), s)).collect();
        for (what, set) in [
            ("null", &other),
            ("map", &maps),
            ("plane", &planes),
            ("wrong-tile", &wrong),
            ("unbounded-texture", &plain),
        ] {
            let c = check(set, &refs, &rs);
            println!(
                "{name:16} {what:18} L2 {:.3} (max {:.3}, floor {:.3})  log {:.2} dB  TV {:.4}  {}",
                c.l2,
                c.l2_max,
                rs.expected_sampling_l2(4),
                c.log_db,
                c.tv,
                if c.passes() { "pass" } else { "FAIL" }
            );
        }
    }
}
