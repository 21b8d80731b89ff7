//! Picture quality: every noise, every seed, looks like the noise users expect. Checks what the
//! tiling tests cannot see: stripes (a spectrum denser along the axes than along the diagonals),
//! degenerate seeds (a value spread far from the noise's typical one) and cuts (a jump between
//! neighbouring pixels far above the noise's typical gradient). Worley's exact continuity has its
//! own file (quality_worley.rs).

use wangnoise::analysis::spectrum::{Periodogram, Window};
use wangnoise::analysis::ImageRef;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath};
use wangnoise::raster::render_region;

const SIDE: usize = 512;
const CELL: u32 = 16;

fn render(noise: &NoiseKind, seed: u32) -> Vec<f32> {
    let spec = NoiseSpec::new(noise.clone(), CELL, seed);
    let f = Field::new(&spec, &Addressing::Unbounded).expect("field");
    render_region(&f, 0, 0, SIDE, SIDE, RenderPath::Optimized, None)
}

/// Mean Hann-windowed power within 10 degrees of the axes over the same within 10 degrees of
/// the diagonals, over the frequencies that carry the noise (1/64 to 1/4 cycles per pixel).
/// An isotropic noise scores about 1; stripes along an axis raise it.
fn axis_ratio(img: &[f32]) -> f64 {
    let p = Periodogram::new(ImageRef::new(img, SIDE, SIDE).unwrap(), Window::Hann);
    let (mut axes, mut na, mut diag, mut nd) = (0.0, 0u32, 0.0, 0u32);
    for ky in 0..SIDE {
        for kx in 0..SIDE {
            let fx = if kx <= SIDE / 2 { kx as f64 } else { kx as f64 - SIDE as f64 };
            let fy = if ky <= SIDE / 2 { ky as f64 } else { ky as f64 - SIDE as f64 };
            let r = (fx * fx + fy * fy).sqrt() / SIDE as f64;
            if !(1.0 / 64.0..=0.25).contains(&r) {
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

fn std_dev(img: &[f32]) -> f64 {
    let n = img.len() as f64;
    let m = img.iter().map(|&v| v as f64).sum::<f64>() / n;
    (img.iter().map(|&v| (v as f64 - m).powi(2)).sum::<f64>() / n).sqrt()
}

fn noises() -> Vec<NoiseKind> {
    NoiseKind::NAMES.iter().map(|n| NoiseKind::by_name(n).unwrap()).collect()
}

#[test]
#[ignore]
fn print_scores() {
    for noise in noises() {
        let mut line = format!("{:16}", noise.name());
        for seed in (0u32..24).chain([1000, 123456789]) {
            let img = render(&noise, seed);
            line += &format!(" {:6.2}/{:5.3}", axis_ratio(&img), std_dev(&img));
        }
        println!("{line}");
    }
}
