//! Picture quality: every noise, every seed, looks like the noise users expect. These check what
//! the tiling tests cannot see, on the unbounded noise and on its Wang map, for seeds 0..64 and a
//! few large ones:
//! - stripes: the power spectrum denser near the axes than near the diagonals
//!   ([`axis_ratio`]), against the isotropic Gabor noise as the reference;
//! - degenerate seeds: a value spread (standard deviation) far from the noise's typical one;
//! - cuts: a jump between neighbouring pixels far above the noise's own typical jump.
//!
//! Each check is shown to be sharp by a mutant that must fail it. Worley's exact continuity (its
//! 1-Lipschitz bound) has its own file, quality_worley.rs.

use std::sync::OnceLock;
use wangnoise::analysis::spectrum::{Periodogram, Window};
use wangnoise::analysis::ImageRef;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::noise::perlin::OLANO_MODULUS;
use wangnoise::noise::{Gradients2, Grid, Noise2};
use wangnoise::raster::{render_map, render_region};

/// 512^2 pixels at 16 px per cell, where the unmixed Olano noise showed its bars. (At 8 px per
/// cell the seed-to-seed spread of the axis ratio is smaller, but the mutant's bars, confined
/// to the lattice rows near the origin, fill less of the picture and it passes.)
const SIDE: usize = 512;
const CELL: u32 = 16;

fn seeds() -> Vec<u32> {
    (0..64).chain([1000, 65535, 123_456_789, u32::MAX]).collect()
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Surface {
    Unbounded,
    /// The K = 2 map of 128 px tiles (16 cells per tile), 512^2 pixels.
    WangMap,
}

fn render(noise: &NoiseKind, seed: u32, surface: Surface) -> Vec<f32> {
    let spec = NoiseSpec::new(noise.clone(), CELL, seed);
    match surface {
        Surface::Unbounded => {
            let f = Field::new(&spec, &Addressing::Unbounded).expect("field");
            render_region(&f, 0, 0, SIDE, SIDE, RenderPath::Optimized, None)
        }
        Surface::WangMap => {
            let t = TilingSpec { colors: 2, tile_size: SIDE as u32 / 4, band: None, ..TilingSpec::default() };
            let f = Field::new(&spec, &Addressing::WangMap(t)).expect("map field");
            render_map(&f, &t, RenderPath::Optimized, None)
        }
    }
}

/// Mean Hann-windowed power within 10 degrees of the axes over the same within 10 degrees of
/// the diagonals, over the frequencies that carry the noise (1/4 to 2 cycles per cell). An
/// isotropic noise scores about 1; stripes along an axis raise it (Olano's noise with the seed
/// as a plain offset scored up to 12).
fn axis_ratio(img: &[f32]) -> f64 {
    let p = Periodogram::new(ImageRef::new(img, SIDE, SIDE).unwrap(), Window::Hann);
    let signed = |k: usize| if k <= SIDE / 2 { k as f64 } else { k as f64 - SIDE as f64 };
    let (mut axes, mut na, mut diag, mut nd) = (0.0, 0u32, 0.0, 0u32);
    for ky in 0..SIDE {
        for kx in 0..SIDE {
            let (fx, fy) = (signed(kx), signed(ky));
            let r = (fx * fx + fy * fy).sqrt() / SIDE as f64 * CELL as f64;
            if !(0.25..=2.0).contains(&r) {
                continue;
            }
            // Angle folded into [0, 45] degrees: 0 on an axis, 45 on a diagonal.
            let a = fy.abs().atan2(fx.abs()).to_degrees();
            let a = a.min(90.0 - a);
            let v = p.power[ky * SIDE + kx];
            if a <= 10.0 {
                axes += v;
                na += 1;
            } else if a >= 35.0 {
                diag += v;
                nd += 1;
            }
        }
    }
    (axes / na as f64) / (diag / nd as f64)
}

#[derive(Debug, Clone, Copy)]
struct Stats {
    axis_ratio: f64,
    std_dev: f64,
    /// Largest |difference| between horizontally or vertically neighbouring pixels.
    max_jump: f64,
    /// Root mean square of the same differences: the noise's typical gradient times a pixel.
    rms_jump: f64,
}

fn stats(img: &[f32]) -> Stats {
    let n = img.len() as f64;
    let mean = img.iter().map(|&v| v as f64).sum::<f64>() / n;
    let std_dev = (img.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / n).sqrt();
    let (mut max_jump, mut sq, mut count) = (0.0f64, 0.0f64, 0u64);
    for y in 0..SIDE {
        for x in 0..SIDE {
            let v = img[y * SIDE + x] as f64;
            let mut add = |w: f32| {
                let d = (w as f64 - v).abs();
                max_jump = max_jump.max(d);
                sq += d * d;
                count += 1;
            };
            if x + 1 < SIDE {
                add(img[y * SIDE + x + 1]);
            }
            if y + 1 < SIDE {
                add(img[(y + 1) * SIDE + x]);
            }
        }
    }
    Stats { axis_ratio: axis_ratio(img), std_dev, max_jump, rms_jump: (sq / count as f64).sqrt() }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// How far a ratio `a` lies from `m`, as a factor of at least 1.
fn deviation(a: f64, m: f64) -> f64 {
    (a / m).max(m / a)
}

/// The isotropic reference: isotropic Gabor noise (unbounded), which has no preferred direction
/// by construction (Lagae et al.). Returns the median of its axis ratio over the seeds and its
/// worst seed's deviation from that median: the spread a finite picture shows by chance (about
/// 1.25 here).
fn reference() -> (f64, f64) {
    static REFERENCE: OnceLock<(f64, f64)> = OnceLock::new();
    *REFERENCE.get_or_init(|| {
        let gabor = NoiseKind::by_name("gabor-isotropic").unwrap();
        let r: Vec<f64> = seeds().iter().map(|&s| axis_ratio(&render(&gabor, s, Surface::Unbounded))).collect();
        let m = median(r.clone());
        let worst = r.iter().map(|&a| deviation(a, m)).fold(1.0, f64::max);
        assert!(
            (0.8..1.25).contains(&m) && worst < 1.6,
            "isotropic Gabor noise scores {m} ({worst}): the measure is off"
        );
        (m, worst)
    })
}

/// Seeds whose axis ratio deviates from the reference's median more than twice as far as the
/// reference's own worst seed does.
fn striped(ratios: &[(u32, f64)]) -> Vec<(u32, f64)> {
    let (m, worst) = reference();
    ratios.iter().copied().filter(|&(_, a)| deviation(a, m) > 2.0 * worst).collect()
}

/// Largest neighbour jump allowed, in units of the image's own RMS jump. Measured over every
/// seed here, on both surfaces: the lattice noises at most 3.7, Worley 1.5, Gabor 6.0 (its
/// truncated kernels); a cut through the picture (the mutant below) exceeds the limit.
const JUMP_LIMIT: f64 = 10.0;

/// Every check for one noise on both surfaces; returns the failures, one line each.
fn failures(noise: &NoiseKind, isotropic: bool) -> Vec<String> {
    let mut out = Vec::new();
    for surface in [Surface::Unbounded, Surface::WangMap] {
        let all: Vec<(u32, Stats)> = seeds().into_iter().map(|s| (s, stats(&render(noise, s, surface)))).collect();
        // 10 % on the unbounded noise. A 4x4-tile map holds fewer independent cells (its edge
        // bands are shared between tiles: Worley's band of 2 cells keys half of each 8-cell
        // tile by color), so its spread over seeds is wider: 15 % (measured up to 13 %).
        let spread = if surface == Surface::Unbounded { 0.10 } else { 0.15 };
        out.extend(judge(&format!("{} on the {surface:?}", noise.name()), &all, isotropic, spread));
    }
    out
}

/// The failures of one set of pictures, one line each. `spread` is the largest relative
/// distance of a seed's standard deviation from the median over seeds.
fn judge(name: &str, all: &[(u32, Stats)], isotropic: bool, spread: f64) -> Vec<String> {
    let mut out = Vec::new();
    {
        if isotropic {
            let ratios: Vec<(u32, f64)> = all.iter().map(|(s, st)| (*s, st.axis_ratio)).collect();
            for (s, a) in striped(&ratios) {
                out.push(format!(
                    "{name}: seed {s} is striped: axis ratio {a:.2} (reference {:.2}, worst {:.2}x)",
                    reference().0,
                    reference().1
                ));
            }
        }
        let typical = median(all.iter().map(|(_, st)| st.std_dev).collect());
        for (s, st) in all {
            if (st.std_dev - typical).abs() > spread * typical {
                out.push(format!(
                    "{name}: seed {s} has std dev {:.4}, the median over seeds is {typical:.4}",
                    st.std_dev
                ));
            }
            if st.max_jump > JUMP_LIMIT * st.rms_jump {
                out.push(format!(
                    "{name}: seed {s} has a cut: a neighbour jump of {:.4} = {:.1}x its RMS jump {:.4}",
                    st.max_jump,
                    st.max_jump / st.rms_jump,
                    st.rms_jump
                ));
            }
        }
    }
    out
}

fn check(name: &str, isotropic: bool) {
    let f = failures(&NoiseKind::by_name(name).unwrap(), isotropic);
    assert!(f.is_empty(), "{}", f.join("\n"));
}

#[test]
fn perlin_looks_right_for_every_seed() {
    check("perlin", true);
}

#[test]
fn perlin_xor_looks_right_for_every_seed() {
    check("perlin-xor", true);
}

#[test]
fn perlin_hash_looks_right_for_every_seed() {
    check("perlin-hash", true);
}

#[test]
fn olano_looks_right_for_every_seed() {
    check("olano", true);
}

#[test]
fn better_gradient_looks_right_for_every_seed() {
    check("better-gradient", true);
}

#[test]
fn isotropic_gabor_looks_right_for_every_seed() {
    check("gabor-isotropic", true);
}

/// Anisotropic Gabor noise is oriented by design (omega0 = pi/4): no isotropy check.
#[test]
fn anisotropic_gabor_looks_right_for_every_seed() {
    check("gabor", false);
}

#[test]
fn worley_looks_right_for_every_seed() {
    check("worley", true);
}

/// The mutant of the seed checks: Olano's noise as it was before seeds were mixed (the user seed
/// entering its hash as a plain offset, Perlin's cube gradients in their fixed order). For small
/// seeds its pictures are a regular grid of identical cells with bars (the hash does not wrap for
/// small inputs), and the checks must say so.
#[test]
fn olano_with_the_seed_as_a_plain_offset_fails_the_checks() {
    let kind = NoiseKind::Olano { modulus: OLANO_MODULUS, gradients: Gradients2::Cube };
    let all: Vec<(u32, Stats)> = (0..4)
        .map(|seed| {
            // The noise built straight from the raw seed, bypassing the mixer.
            let noise = kind.gradient_noise(seed, None).unwrap();
            let grid = Grid { x0: 0, y0: 0, width: SIDE, cell: CELL };
            let mut img = vec![0.0; SIDE * SIDE];
            noise.fill_rows(&wangnoise::address::Unbounded, &grid, 0, &mut img);
            (seed, stats(&img))
        })
        .collect();
    let f = judge("unmixed olano", &all, true, 0.10);
    println!("{}", f.join("\n"));
    assert!(!f.is_empty(), "the checks pass the unmixed seeds: {all:?}");
}

/// The mutant of the cut check: two seeds' pictures spliced along a row.
#[test]
fn a_cut_through_the_picture_fails_the_jump_check() {
    for name in ["perlin", "better-gradient", "gabor-isotropic"] {
        let kind = NoiseKind::by_name(name).unwrap();
        let (a, b) = (render(&kind, 1, Surface::Unbounded), render(&kind, 2, Surface::Unbounded));
        let cut: Vec<f32> = a[..SIDE * SIDE / 2].iter().chain(&b[SIDE * SIDE / 2..]).copied().collect();
        let st = stats(&cut);
        assert!(st.max_jump > JUMP_LIMIT * st.rms_jump, "{name}: a cut of {} passes ({})", st.max_jump, st.rms_jump);
    }
}
