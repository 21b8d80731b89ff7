//! How time grows with the number of pixels: the Perlin Wang map (optimized path, reused
//! buffer, all threads of the run) at sizes 256^2, 512^2, ... up to a maximum (8192^2 by
//! default), and a least-squares line `time = a + b * pixels` through the medians.

use crate::cases::SEED;
use crate::timing::time_one;
use serde::Serialize;
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::render_region_into;

/// Cell size of the series, in pixels.
const CELL: u32 = 32;

/// A least-squares line `y = intercept + slope * x` and its coefficient of determination.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fit {
    pub slope: f64,
    pub intercept: f64,
    /// 1 - SS_res / SS_tot (1 for a perfect fit; 1 as well when every y is equal and fitted).
    pub r2: f64,
}

/// Ordinary least squares through `(x, y)` pairs; `None` for fewer than 2 distinct x.
pub fn fit_line(x: &[f64], y: &[f64]) -> Option<Fit> {
    let n = x.len();
    if n < 2 || n != y.len() {
        return None;
    }
    let mx = x.iter().sum::<f64>() / n as f64;
    let my = y.iter().sum::<f64>() / n as f64;
    let sxx: f64 = x.iter().map(|&v| (v - mx) * (v - mx)).sum();
    if sxx == 0.0 {
        return None;
    }
    let sxy: f64 = x.iter().zip(y).map(|(&a, &b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ss_tot: f64 = y.iter().map(|&v| (v - my) * (v - my)).sum();
    let ss_res: f64 = x.iter().zip(y).map(|(&a, &b)| (b - (intercept + slope * a)).powi(2)).sum();
    let r2 = if ss_tot == 0.0 {
        if ss_res == 0.0 {
            1.0
        } else {
            0.0
        }
    } else {
        1.0 - ss_res / ss_tot
    };
    Some(Fit { slope, intercept, r2 })
}

#[derive(Debug, Clone, Serialize)]
pub struct SizePoint {
    pub size: usize,
    pub pixels: u64,
    pub median_s: f64,
    pub min_s: f64,
    pub ns_per_sample: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ScalingReport {
    pub what: String,
    pub threads: usize,
    pub sizes: Vec<SizePoint>,
    /// Slope of the fit through the medians, in ns per pixel.
    pub slope_ns_per_pixel: f64,
    /// Intercept of the fit, in milliseconds (fixed cost per render; may come out negative).
    pub intercept_ms: f64,
    pub r2: f64,
}

/// The sizes measured: 256, 512, ... up to `max` (a power of two, at least 256).
pub fn sizes(max: usize) -> Vec<usize> {
    std::iter::successors(Some(256usize), |&s| Some(s * 2)).take_while(|&s| s <= max).collect()
}

/// Measures every size on `pool`; `progress(size)` before each.
pub fn run(
    pool: &rayon::ThreadPool,
    max: usize,
    warmup: usize,
    reps: usize,
    progress: &mut dyn FnMut(usize),
) -> ScalingReport {
    let mut points = Vec::new();
    for size in sizes(max) {
        progress(size);
        // Cell 32 at every size (tiles of 64 px at 256^2 hold 2 cells).
        let tiling = TilingSpec { colors: 2, tile_size: (size / 4) as u32, band: None, ..TilingSpec::default() };
        let spec = NoiseSpec::new(NoiseKind::by_name("perlin").expect("perlin"), CELL, SEED);
        let field = Field::new(&spec, &Addressing::WangMap(tiling)).expect("valid benchmark field");
        let mut buf = vec![0.0f32; size * size];
        let m = time_one(pool, warmup, reps, || {
            render_region_into(&field, 0, 0, size, &mut buf, RenderPath::Optimized, None);
            std::hint::black_box(&mut buf);
        });
        let pixels = (size * size) as u64;
        points.push(SizePoint {
            size,
            pixels,
            median_s: m.median_s,
            min_s: m.min_s,
            ns_per_sample: m.median_s * 1e9 / pixels as f64,
        });
    }
    let x: Vec<f64> = points.iter().map(|p| p.pixels as f64).collect();
    let y: Vec<f64> = points.iter().map(|p| p.median_s).collect();
    let fit = fit_line(&x, &y).unwrap_or(Fit { slope: f64::NAN, intercept: f64::NAN, r2: f64::NAN });
    ScalingReport {
        what: "perlin, Wang map (K = 2, tiles of size/4, cell 32 px), optimized path, reused buffer".into(),
        threads: pool.current_num_threads(),
        sizes: points,
        slope_ns_per_pixel: fit.slope * 1e9,
        intercept_ms: fit.intercept * 1e3,
        r2: fit.r2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_line_has_its_slope_and_r2_one() {
        let x: Vec<f64> = [65536.0, 262144.0, 1048576.0, 4194304.0].to_vec();
        let y: Vec<f64> = x.iter().map(|&p| 2e-4 + 1.5e-9 * p).collect();
        let f = fit_line(&x, &y).unwrap();
        assert!((f.slope - 1.5e-9).abs() < 1e-18, "{f:?}");
        assert!((f.intercept - 2e-4).abs() < 1e-12, "{f:?}");
        assert!((f.r2 - 1.0).abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn noisy_line_is_fitted_by_least_squares() {
        // y = 1 + 2x with residuals +1, -1, -1, +1 at x = 0..3: the residuals are orthogonal to
        // 1 and x, so the fit is exactly y = 1 + 2x; SS_res = 4, SS_tot = 24.
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [2.0, 2.0, 4.0, 8.0];
        let f = fit_line(&x, &y).unwrap();
        assert!((f.slope - 2.0).abs() < 1e-12 && (f.intercept - 1.0).abs() < 1e-12, "{f:?}");
        let my = 4.0;
        let ss_tot: f64 = y.iter().map(|v| (v - my) * (v - my)).sum();
        assert!((f.r2 - (1.0 - 4.0 / ss_tot)).abs() < 1e-12, "{f:?}");
    }

    #[test]
    fn too_few_points_give_no_fit() {
        assert!(fit_line(&[1.0], &[2.0]).is_none());
        assert!(fit_line(&[1.0, 1.0], &[2.0, 3.0]).is_none());
    }

    #[test]
    fn sizes_double_from_256() {
        assert_eq!(sizes(8192), vec![256, 512, 1024, 2048, 4096, 8192]);
        assert_eq!(sizes(256), vec![256]);
    }
}
