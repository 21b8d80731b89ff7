//! The parallel loops every implementation is driven by, so that ours and the peers pay the
//! same: images in blocks of [`BLOCK_ROWS`] rows (as `wangnoise::raster::render_region_into`
//! does), points in chunks of [`POINT_CHUNK`] (as `wangnoise::raster::sample_points` does), on
//! the current rayon pool, into the caller's (reused) buffer.

use rayon::prelude::*;

/// Rows per parallel work item (the same as the library's raster loop).
pub const BLOCK_ROWS: usize = 32;

/// Points per parallel work item (the same as `wangnoise::raster::sample_points`).
pub const POINT_CHUNK: usize = 4096;

/// Fills `out` (rows of `width` pixels, row 0 at the top) by `f(state, x, y)` at pixel centres;
/// `init` makes one state per rayon task (for peers whose noise objects are not `Sync`).
pub fn pixels<S, I, F>(out: &mut [f32], width: usize, init: I, f: F)
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, f64, f64) -> f32 + Sync + Send,
{
    out.par_chunks_mut(width * BLOCK_ROWS).enumerate().for_each_init(init, |s, (b, block)| {
        for (r, row) in block.chunks_mut(width).enumerate() {
            let y = (b * BLOCK_ROWS + r) as f64 + 0.5;
            for (x, o) in row.iter_mut().enumerate() {
                *o = f(s, x as f64 + 0.5, y);
            }
        }
    });
}

/// Fills `out` block by block: `f(state, first_row, block)` fills `block`, which holds
/// `block.len() / width` rows (for peers that fill whole rows or grids at once).
pub fn blocks<S, I, F>(out: &mut [f32], width: usize, init: I, f: F)
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, &mut [f32]) + Sync + Send,
{
    out.par_chunks_mut(width * BLOCK_ROWS).enumerate().for_each_init(init, |s, (b, block)| {
        f(s, b * BLOCK_ROWS, block);
    });
}

/// `out[i] = f(state, xs[i], ys[i])`, in parallel chunks of points.
pub fn points<S, I, F>(xs: &[f64], ys: &[f64], out: &mut [f32], init: I, f: F)
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, f64, f64) -> f32 + Sync + Send,
{
    point_chunks(xs, ys, out, init, |s, xs, ys, out| {
        for ((o, &x), &y) in out.iter_mut().zip(xs).zip(ys) {
            *o = f(s, x, y);
        }
    });
}

/// `f(state, xs, ys, out)` on parallel chunks of the points (for peers with a batch call).
pub fn point_chunks<S, I, F>(xs: &[f64], ys: &[f64], out: &mut [f32], init: I, f: F)
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, &[f64], &[f64], &mut [f32]) + Sync + Send,
{
    chunks(out, init, |s, at, o| f(s, &xs[at..at + o.len()], &ys[at..at + o.len()], o));
}

/// `f(state, first_index, out_chunk)` on parallel chunks of [`POINT_CHUNK`] outputs.
pub fn chunks<S, I, F>(out: &mut [f32], init: I, f: F)
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, &mut [f32]) + Sync + Send,
{
    out.par_chunks_mut(POINT_CHUNK).enumerate().for_each_init(init, |s, (c, o)| f(s, c * POINT_CHUNK, o));
}
