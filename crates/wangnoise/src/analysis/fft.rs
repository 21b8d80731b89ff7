//! Two-dimensional FFTs over row-major buffers (rustfft along rows, then along columns through a
//! transpose). Rows are transformed in parallel; each row's transform is independent of the
//! thread that runs it, so results are the same on any thread count.

use rayon::prelude::*;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftNum, FftPlanner};
use std::sync::Arc;

/// Transform every row of `buf` (`width` values a row) in place.
fn rows<T: FftNum>(buf: &mut [Complex<T>], width: usize, fft: &Arc<dyn Fft<T>>) {
    let scratch = fft.get_inplace_scratch_len();
    buf.par_chunks_mut(width)
        .for_each_init(|| vec![Complex::new(T::zero(), T::zero()); scratch], |s, row| fft.process_with_scratch(row, s));
}

/// `out[x * height + y] = inp[y * width + x]`, in cache-friendly blocks.
fn transpose<T: FftNum>(inp: &[Complex<T>], out: &mut [Complex<T>], width: usize, height: usize) {
    const B: usize = 32;
    out.par_chunks_mut(height * B).enumerate().for_each(|(bx, block)| {
        let x0 = bx * B;
        let xs = block.len() / height;
        for y0 in (0..height).step_by(B) {
            for y in y0..(y0 + B).min(height) {
                let row = &inp[y * width..];
                for dx in 0..xs {
                    block[dx * height + y] = row[x0 + dx];
                }
            }
        }
    });
}

/// In-place 2D FFT of a `width x height` buffer; `inverse` transforms back without the
/// `1 / (width height)` factor (rustfft's convention).
pub fn fft2<T: FftNum>(buf: &mut [Complex<T>], width: usize, height: usize, inverse: bool) {
    debug_assert_eq!(buf.len(), width * height);
    let mut planner = FftPlanner::<T>::new();
    let (fw, fh) = if inverse {
        (planner.plan_fft_inverse(width), planner.plan_fft_inverse(height))
    } else {
        (planner.plan_fft_forward(width), planner.plan_fft_forward(height))
    };
    rows(buf, width, &fw);
    let mut t = vec![Complex::new(T::zero(), T::zero()); buf.len()];
    transpose(buf, &mut t, width, height);
    rows(&mut t, height, &fh);
    transpose(&t, buf, height, width);
}

/// The smallest `m >= n` whose only prime factors are 2, 3 and 5 (fast FFT sizes).
pub fn smooth_size(n: usize) -> usize {
    let mut m = n.max(1);
    loop {
        let mut r = m;
        for p in [2, 3, 5] {
            while r % p == 0 {
                r /= p;
            }
        }
        if r == 1 {
            return m;
        }
        m += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rustfft::num_complex::Complex64;

    #[test]
    fn matches_a_direct_dft() {
        let (w, h) = (6usize, 5usize);
        let x: Vec<Complex64> = (0..w * h).map(|i| Complex64::new((i * 7 % 11) as f64 - 5.0, 0.0)).collect();
        let mut f = x.clone();
        fft2(&mut f, w, h, false);
        for ky in 0..h {
            for kx in 0..w {
                let mut s = Complex64::new(0.0, 0.0);
                for y in 0..h {
                    for xx in 0..w {
                        let ph =
                            -2.0 * std::f64::consts::PI * ((kx * xx) as f64 / w as f64 + (ky * y) as f64 / h as f64);
                        s += x[y * w + xx] * Complex64::new(ph.cos(), ph.sin());
                    }
                }
                assert!((s - f[ky * w + kx]).norm() < 1e-9);
            }
        }
        fft2(&mut f, w, h, true);
        for (a, b) in f.iter().zip(&x) {
            assert!((a / (w * h) as f64 - b).norm() < 1e-12);
        }
    }

    #[test]
    fn smooth_sizes() {
        assert_eq!(smooth_size(7), 8);
        assert_eq!(smooth_size(1536), 1536);
        assert_eq!(smooth_size(1537), 1600);
        assert_eq!(smooth_size(0), 1);
    }
}
