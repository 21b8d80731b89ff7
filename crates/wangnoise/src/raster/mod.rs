//! Filling image buffers: maps, regions of the plane, and planes assembled from a map through a
//! tile mapping. Rows are filled in parallel blocks; every pixel depends only on its own
//! coordinates, so the bytes are the same on any thread count.

use crate::error::{Error, Result};
use crate::field::{Coordinate, Field, RenderPath, TilingSpec};
use crate::tiling::{Placement, TileMapping};
use rayon::prelude::*;
use std::mem::MaybeUninit;

pub mod mips;
pub use mips::{mip_level_count, ChainSampler, MipChain};

/// Rows per parallel work item.
const BLOCK_ROWS: usize = 32;

/// Default refusal threshold for a single request (see `docs/usage.md`).
pub const DEFAULT_MEMORY_LIMIT: u64 = 4 << 30;

/// Bytes a `width x height` render with `channels` channels needs: the f32 buffer plus the
/// encoder's copy (at most 4 bytes a sample).
pub fn estimate_bytes(width: u64, height: u64, channels: u64) -> u64 {
    width.saturating_mul(height).saturating_mul(channels).saturating_mul(8)
}

/// Refuse a request whose estimate exceeds `limit`, before any work starts.
pub fn check_memory(what: &str, width: u64, height: u64, channels: u64, limit: u64) -> Result<()> {
    let bytes = estimate_bytes(width, height, channels);
    if bytes > limit {
        return Err(Error::TooLarge { what: format!("{what} of {width}x{height} pixels"), bytes, limit });
    }
    Ok(())
}

/// Cells of the finest octave per axis within which coordinates are exact: half the 32-bit
/// range of cell indices, leaving room for the neighbours a noise reads and for sums of them.
pub const EXACT_CELLS: u64 = 1 << 30;

/// The largest |x| or |y| (pixels) at which `field` gives exact values: [`EXACT_CELLS`] cells
/// of its finest octave. Farther out, 32-bit cell indices would wrap or saturate.
pub fn coordinate_limit(field: &Field) -> f64 {
    let finest = field.octave_cells().into_iter().min().unwrap_or(1).max(1);
    (EXACT_CELLS * finest as u64) as f64
}

/// Refuse points outside `±coordinate_limit(field)` (or not finite), naming the first.
pub fn check_coordinates<C: Coordinate>(field: &Field, xs: &[C], ys: &[C]) -> Result<()> {
    let limit = coordinate_limit(field);
    for (&x, &y) in xs.iter().zip(ys) {
        for v in [x, y] {
            if !crate::noise::within_limit(v.into(), limit) {
                let v: f64 = v.into();
                return Err(Error::invalid(
                    "coordinate",
                    v,
                    format!(
                        "accepted: finite, from -{limit} to {limit} pixels ({EXACT_CELLS} cells of the finest octave, {} px, each way), where 32-bit cell indices are exact",
                        limit / EXACT_CELLS as f64
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Refuse a region that reaches outside `±coordinate_limit(field)`.
pub fn check_region(field: &Field, x0: i64, y0: i64, width: usize, height: usize) -> Result<()> {
    let x1 = x0.saturating_add(width as i64);
    let y1 = y0.saturating_add(height as i64);
    check_coordinates(field, &[x0 as f64, x1 as f64], &[y0 as f64, y1 as f64])
}

/// Render `width x height` pixels whose top-left pixel is plane pixel `(x0, y0)`.
/// `progress` is called with the number of rows just finished.
pub fn render_region(
    field: &Field,
    x0: i64,
    y0: i64,
    width: usize,
    height: usize,
    path: RenderPath,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Vec<f32> {
    let len = width * height;
    if width == 0 || len * 4 < STREAM_BYTES {
        let mut out = alloc_output(len);
        render_region_into(field, x0, y0, width, &mut out, path, progress);
        return out;
    }
    // Large images are streamed out of a cached block anyway, so the output need not be zeroed
    // first: left uninitialised, a buffer the allocator hands back from an earlier free is
    // reused as it is, where `calloc` would clear it again (that clearing, or the kernel's
    // zeroing of new pages, is what made a fresh buffer cost up to twice a reused one).
    let mut out = Vec::with_capacity(len);
    let spare = &mut out.spare_capacity_mut()[..len];
    advise_huge_pages(spare.as_mut_ptr() as usize, std::mem::size_of_val(spare));
    render_streamed(field, x0, y0, width, spare, path, progress);
    // SAFETY: `render_streamed` wrote all `len` samples (its blocks cover the slice and each
    // block's stream copy writes every sample of it).
    unsafe { out.set_len(len) };
    out
}

/// A zeroed buffer of `len` samples for an image about to be filled in parallel. Large ones are
/// advised to the kernel as transparent huge pages before their first touch: a fresh 16 MiB
/// image otherwise takes 4096 page faults, which cost more than rendering Perlin noise into it.
pub fn alloc_output(len: usize) -> Vec<f32> {
    // Calloc'd memory of this size is fresh, untouched zero pages from mmap.
    let mut out = vec![0.0f32; len];
    advise_huge_pages(out.as_mut_ptr() as usize, std::mem::size_of_val(&out[..]));
    out
}

/// Advise the whole 2 MiB pages inside `bytes` bytes from `start` as transparent huge pages.
#[cfg(target_os = "linux")]
fn advise_huge_pages(start: usize, bytes: usize) {
    const HUGE: usize = 2 << 20;
    let end = start + bytes;
    let first = start.next_multiple_of(HUGE);
    if end >= first + HUGE {
        let len = (end - first) / HUGE * HUGE;
        // SAFETY: the range lies inside the caller's allocation; MADV_HUGEPAGE changes only how
        // the kernel backs it, never its contents. A refusal (THP disabled) is harmless.
        unsafe { libc::madvise(first as *mut libc::c_void, len, libc::MADV_HUGEPAGE) };
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge_pages(_start: usize, _bytes: usize) {}

/// [`render_region`] into a caller's buffer of `width * rows` samples (a reused buffer skips
/// the page faults of fresh memory, which cost more than the noise on this machine).
pub fn render_region_into(
    field: &Field,
    x0: i64,
    y0: i64,
    width: usize,
    out: &mut [f32],
    path: RenderPath,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) {
    if width == 0 {
        return;
    }
    // Large images leave the cache anyway: render each block into a per-thread buffer that stays
    // in L2, then write it out with streaming stores, which skip reading the destination's
    // cache lines first (half the memory traffic). Same values either way.
    if std::mem::size_of_val(out) >= STREAM_BYTES {
        render_streamed(field, x0, y0, width, as_uninit(out), path, progress);
        return;
    }
    out.par_chunks_mut(width * BLOCK_ROWS).enumerate().for_each(|(b, block)| {
        field.fill_rows(x0, width, y0 + (b * BLOCK_ROWS) as i64, block, path);
        if let Some(p) = progress {
            p((block.len() / width) as u64);
        }
    });
}

/// The blocks of [`render_region_into`] for large images: each rendered into a per-thread
/// buffer in L2 and stream-copied out, so `out` may start uninitialised; all of it is written.
fn render_streamed(
    field: &Field,
    x0: i64,
    y0: i64,
    width: usize,
    out: &mut [MaybeUninit<f32>],
    path: RenderPath,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) {
    out.par_chunks_mut(width * BLOCK_ROWS).enumerate().for_each(|(b, block)| {
        thread_local!(static BLOCK: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) });
        BLOCK.with_borrow_mut(|scratch| {
            scratch.resize(block.len(), 0.0);
            field.fill_rows(x0, width, y0 + (b * BLOCK_ROWS) as i64, scratch, path);
            stream_copy(block, scratch);
        });
        if let Some(p) = progress {
            p((block.len() / width) as u64);
        }
    });
}

/// `out` seen as possibly uninitialised samples, for the writers that accept either.
fn as_uninit(out: &mut [f32]) -> &mut [MaybeUninit<f32>] {
    // SAFETY: same layout; the writers given this slice store only initialised f32 values, so
    // `out` stays initialised.
    unsafe { std::slice::from_raw_parts_mut(out.as_mut_ptr().cast(), out.len()) }
}

/// Images from this size on are written with streaming stores (see [`render_region_into`]).
const STREAM_BYTES: usize = 8 << 20;

/// `dst.copy_from_slice(src)` with non-temporal stores where the CPU has them, fenced.
fn stream_copy(dst: &mut [MaybeUninit<f32>], src: &[f32]) {
    stream_copy_unfenced(dst, src);
    store_fence();
}

/// [`stream_copy`] without the fence: several copies may share one [`store_fence`]. Writes all
/// of `dst`, which may start uninitialised.
fn stream_copy_unfenced(dst: &mut [MaybeUninit<f32>], src: &[f32]) {
    assert_eq!(dst.len(), src.len());
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_loadu_ps, _mm_stream_ps};
        // Unaligned head and tail by plain stores, the 16-byte aligned middle streamed.
        let head = dst.as_ptr().align_offset(16).min(dst.len());
        let body = (dst.len() - head) / 4 * 4;
        copy_plain(&mut dst[..head], &src[..head]);
        for k in (head..head + body).step_by(4) {
            // SAFETY: `k + 4 <= dst.len() == src.len()`, `dst[k]` is 16-byte aligned, and SSE
            // is part of the x86_64 baseline.
            unsafe { _mm_stream_ps(dst.as_mut_ptr().add(k).cast(), _mm_loadu_ps(src.as_ptr().add(k))) };
        }
        copy_plain(&mut dst[head + body..], &src[head + body..]);
    }
    #[cfg(not(target_arch = "x86_64"))]
    copy_plain(dst, src);
}

/// `dst.copy_from_slice(src)` for a destination that may start uninitialised.
fn copy_plain(dst: &mut [MaybeUninit<f32>], src: &[f32]) {
    assert_eq!(dst.len(), src.len());
    // SAFETY: equal lengths, and a `&mut` destination cannot overlap the shared source.
    unsafe { std::ptr::copy_nonoverlapping(src.as_ptr(), dst.as_mut_ptr().cast(), src.len()) };
}

/// Streaming stores are weakly ordered: fence before another thread may read what they wrote.
fn store_fence() {
    // SAFETY: a plain store fence (SSE, part of the x86_64 baseline).
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_sfence()
    };
}

/// Points per parallel work item of [`sample_points`].
const POINT_CHUNK: usize = 4096;

/// [`Field::sample_many`] over all threads: `out[i]` is the value at `(xs[i], ys[i])`, the
/// coordinates f64 or f32.
pub fn sample_points<C: Coordinate>(field: &Field, xs: &[C], ys: &[C], out: &mut [f32]) -> Result<()> {
    if xs.len() != ys.len() || xs.len() != out.len() {
        // Same check and message as the per-thread call.
        return field.sample_many(xs, ys, out);
    }
    // Each chunk checks its own coordinates on its thread (a branch-free fold in the pass that
    // splits them, `Noise2::eval_coords`); if any is out of range, the serial check names the
    // first, so the error does not depend on the threads.
    let limit = coordinate_limit(field);
    let evaluated = out.par_chunks_mut(POINT_CHUNK).enumerate().try_for_each(|(c, o)| {
        let (xs, ys) = (&xs[c * POINT_CHUNK..][..o.len()], &ys[c * POINT_CHUNK..][..o.len()]);
        match field.sample_many_within(xs, ys, limit, o) {
            Ok(true) => Ok(()),
            Ok(false) => Err(None),
            Err(e) => Err(Some(e)),
        }
    });
    match evaluated {
        Ok(()) => Ok(()),
        Err(Some(e)) => Err(e),
        Err(None) => check_coordinates(field, xs, ys),
    }
}

/// Render the whole Wang map (`field` built with `Addressing::WangMap(tiling)`).
pub fn render_map(
    field: &Field,
    tiling: &TilingSpec,
    path: RenderPath,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Vec<f32> {
    let (width, height) = (tiling.map_width() as usize, tiling.map_side() as usize);
    render_region(field, 0, 0, width, height, path, progress)
}

/// Reads a Wang map through a tile mapping: the plane assembled from the map's tiles.
#[derive(Debug, Clone)]
pub struct WangSampler<'a> {
    map: &'a [f32],
    channels: usize,
    tile: i64,
    /// The map's width (`V K^2 S`, the row stride) and height (`K^2 S`) in pixels.
    width: i64,
    height: i64,
    placement: Placement,
    mapping: &'a TileMapping,
}

impl<'a> WangSampler<'a> {
    /// `map` is `V K^2 S x K^2 S` pixels with `channels` interleaved channels.
    pub fn new(map: &'a [f32], channels: usize, tiling: &TilingSpec, mapping: &'a TileMapping) -> Result<Self> {
        let placement = tiling.placement()?;
        let (width, height) = (tiling.map_width() as i64, tiling.map_side() as i64);
        if channels == 0 || map.len() as i64 != width * height * channels as i64 {
            return Err(Error::invalid(
                "map buffer length",
                map.len(),
                format!(
                    "expected {width}x{height}x{channels} samples for {} colors, {} variant(s) and tile size {}",
                    tiling.colors, tiling.variants, tiling.tile_size
                ),
            ));
        }
        if mapping.colors() != tiling.colors {
            return Err(Error::invalid(
                "tile mapping color count",
                mapping.colors(),
                format!("must equal the map's color count {}", tiling.colors),
            ));
        }
        Ok(WangSampler { map, channels, tile: tiling.tile_size as i64, width, height, placement, mapping })
    }

    /// Map pixel that plane pixel `(x, y)` reads (nearest).
    #[inline]
    pub fn map_pixel(&self, x: i64, y: i64) -> (i64, i64) {
        let (tx, lx) = (x.div_euclid(self.tile), x.rem_euclid(self.tile));
        let (ty, ly) = (y.div_euclid(self.tile), y.rem_euclid(self.tile));
        let (col, row) = self.placement.map_tile(self.mapping, tx as i32, ty as i32);
        (col as i64 * self.tile + lx, row as i64 * self.tile + ly)
    }

    /// Channel `ch` of plane pixel `(x, y)`, nearest.
    #[inline]
    pub fn nearest(&self, x: i64, y: i64, ch: usize) -> f32 {
        let (mx, my) = self.map_pixel(x, y);
        self.map[((my * self.width + mx) as usize) * self.channels + ch]
    }

    /// Channel `ch` bilinearly filtered at plane pixel coordinates `(x, y)` the way a GPU
    /// filters inside the map: the tile and its position come from the sample point, and the
    /// four texels are read around the mapped point with the map's wrap-around. Wei's layout
    /// (and the corner tiles' torus) makes the texel across a tile border in the map a valid
    /// neighbour on the plane; the variants' copies, side by side, agree on their borders, so
    /// across a copy's east edge the next copy's first column reads as its own would.
    pub fn bilinear(&self, x: f64, y: f64, ch: usize) -> f32 {
        let (tx, ty) = ((x / self.tile as f64).floor() as i64, (y / self.tile as f64).floor() as i64);
        let (col, row) = self.placement.map_tile(self.mapping, tx as i32, ty as i32);
        let mx = x - (tx * self.tile) as f64 + (col as i64 * self.tile) as f64 - 0.5;
        let my = y - (ty * self.tile) as f64 + (row as i64 * self.tile) as f64 - 0.5;
        let (x0, y0) = (mx.floor(), my.floor());
        let (fx, fy) = ((mx - x0) as f32, (my - y0) as f32);
        let at = |i: i64, j: i64| {
            let (i, j) = (i.rem_euclid(self.width), j.rem_euclid(self.height));
            self.map[((j * self.width + i) as usize) * self.channels + ch]
        };
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = at(x0, y0) + fx * (at(x0 + 1, y0) - at(x0, y0));
        let bottom = at(x0, y0 + 1) + fx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
        top + fy * (bottom - top)
    }

    /// A `width x height` region of the plane with top-left pixel `(x0, y0)`, nearest, all
    /// channels (into a fresh buffer; [`WangSampler::region_into`] fills a caller's).
    pub fn region(&self, x0: i64, y0: i64, width: usize, height: usize) -> Vec<f32> {
        let len = width * height * self.channels;
        // Every sample is copied from the map, so the buffer need not be zeroed first (see
        // `render_region`): an allocation the allocator reuses is then not cleared again.
        let mut out = Vec::with_capacity(len);
        let spare = &mut out.spare_capacity_mut()[..len];
        advise_huge_pages(spare.as_mut_ptr() as usize, std::mem::size_of_val(spare));
        self.copy_runs(x0, y0, width, spare, false);
        // SAFETY: `copy_runs` wrote all `len` samples: its rows cover the buffer, and each row's
        // runs cover the row.
        unsafe { out.set_len(len) };
        out
    }

    /// [`WangSampler::region`] into a caller's buffer of `width * rows * channels` samples (a
    /// reused buffer skips the kernel's zeroing of fresh pages, which costs more than the copy).
    /// Rows in parallel; each tile's part of a row is one contiguous run of a map row, so it is
    /// copied whole (one tile lookup a run, not a pixel), with streaming stores for large
    /// outputs as in [`render_region_into`].
    pub fn region_into(&self, x0: i64, y0: i64, width: usize, out: &mut [f32]) {
        let row = width * self.channels;
        assert!(
            row == 0 || out.len() % row == 0,
            "region_into: a buffer of {} samples is not whole rows of {width} pixels x {} channels",
            out.len(),
            self.channels
        );
        let stream = std::mem::size_of_val(out) >= STREAM_BYTES;
        self.copy_runs(x0, y0, width, as_uninit(out), stream);
    }

    /// The runs of [`WangSampler::region_into`], with streaming stores or without (`region`'s
    /// fresh buffer keeps plain stores, as before `region_into`). Writes all of `out`, which
    /// may start uninitialised.
    fn copy_runs(&self, x0: i64, y0: i64, width: usize, out: &mut [MaybeUninit<f32>], stream: bool) {
        let ch = self.channels;
        if width == 0 {
            return;
        }
        out.par_chunks_mut(width * ch * BLOCK_ROWS).enumerate().for_each(|(b, block)| {
            for (r, row) in block.chunks_mut(width * ch).enumerate() {
                let y = y0 + (b * BLOCK_ROWS + r) as i64;
                let mut c = 0;
                while c < width {
                    let x = x0 + c as i64;
                    let run = ((self.tile - x.rem_euclid(self.tile)) as usize).min(width - c);
                    let (mx, my) = self.map_pixel(x, y);
                    let at = ((my * self.width + mx) as usize) * ch;
                    let src = &self.map[at..][..run * ch];
                    // The run below in the map (the next row's, inside the same tile), a row
                    // ahead: the hardware prefetcher does not follow a jump to another tile's
                    // run, and on the AVX2 host the copy waited on it (1.3-1.8x a memcpy).
                    if let Some(next) = self.map.get(at + self.width as usize * ch..) {
                        crate::simd::prefetch(&next[..next.len().min(run * ch)]);
                    }
                    let dst = &mut row[c * ch..(c + run) * ch];
                    if stream {
                        stream_copy_unfenced(dst, src);
                    } else {
                        copy_plain(dst, src);
                    }
                    c += run;
                }
            }
            if stream {
                store_fence();
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::{Addressing, NoiseKind, NoiseSpec};

    /// Out-of-range points in several chunks: the error names the first of them whatever the
    /// thread count, and in-range batches equal the per-point values.
    #[test]
    fn sample_points_in_f64_and_f32_and_the_first_bad_coordinate_on_any_thread_count() {
        let f = Field::new(&NoiseSpec::new(NoiseKind::by_name("perlin-hash").unwrap(), 16, 3), &Addressing::Unbounded)
            .unwrap();
        let n = 5 * POINT_CHUNK + 17;
        let xs: Vec<f64> = (0..n).map(|i| i as f64 * 0.37 - 900.0).collect();
        let ys: Vec<f64> = (0..n).map(|i| 50.0 - i as f64 * 0.11).collect();
        let mut out = vec![0.0; n];
        sample_points(&f, &xs, &ys, &mut out).unwrap();
        assert!((0..n).all(|i| out[i].to_bits() == f.sample(xs[i], ys[i]).to_bits()));
        // f32 coordinates: the values of the same points in f64.
        let (xs32, ys32): (Vec<f32>, Vec<f32>) = xs.iter().zip(&ys).map(|(&x, &y)| (x as f32, y as f32)).unzip();
        sample_points(&f, &xs32, &ys32, &mut out).unwrap();
        assert!((0..n).all(|i| out[i].to_bits() == f.sample(xs32[i] as f64, ys32[i] as f64).to_bits()));
        let limit = coordinate_limit(&f);
        let (mut bad_x, mut bad_y) = (xs.clone(), ys.clone());
        bad_x[4 * POINT_CHUNK + 3] = f64::NAN;
        bad_y[POINT_CHUNK + 5] = -3.0 * limit;
        bad_x[3 * POINT_CHUNK] = 2.0 * limit;
        for threads in [1, 2, 4] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let e = pool.install(|| sample_points(&f, &bad_x, &bad_y, &mut out)).unwrap_err().to_string();
            assert!(e.contains(&format!("{}", -3.0 * limit)) && e.contains("accepted: finite"), "{threads}: {e}");
        }
    }

    /// A region large enough for streaming stores (and a width that leaves unaligned heads and
    /// tails in every row block) equals the same region rendered in strips small enough not to.
    #[test]
    fn streamed_regions_equal_cached_ones() {
        let t = TilingSpec { colors: 2, tile_size: 64, band: None, ..TilingSpec::default() };
        let f =
            Field::new(&NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 3), &Addressing::WangMap(t)).unwrap();
        let (w, h) = (1537, 1400);
        assert!(w * h * 4 >= STREAM_BYTES);
        // `render_region` leaves large buffers uninitialised: free one of NaNs first, which the
        // allocator likely hands back, so a sample left unwritten would show as a NaN.
        drop(std::hint::black_box(vec![f32::NAN; w * h]));
        let whole = render_region(&f, -5, 3, w, h, RenderPath::Optimized, None);
        let strips = 4;
        for s in 0..strips {
            let (r0, r1) = (s * h / strips, (s + 1) * h / strips);
            assert!((r1 - r0) * w * 4 < STREAM_BYTES);
            let part = render_region(&f, -5, 3 + r0 as i64, w, r1 - r0, RenderPath::Optimized, None);
            assert!(part.iter().zip(&whole[r0 * w..r1 * w]).all(|(a, b)| a.to_bits() == b.to_bits()), "strip {s}");
        }
    }

    /// A region copied in tile runs equals the plane read pixel by pixel, for origins and sizes
    /// that cut tiles anywhere, one and three channels.
    #[test]
    fn region_equals_nearest_pixel_by_pixel() {
        use crate::tiling::{MappingSpec, TileMapping};
        let t = TilingSpec::edge(3, 8);
        let side = t.map_side() as usize;
        let mapping = TileMapping::new(&MappingSpec::Pcg, 3, 5).unwrap();
        for ch in [1, 3] {
            let map: Vec<f32> = (0..side * side * ch).map(|k| k as f32).collect();
            let sampler = WangSampler::new(&map, ch, &t, &mapping).unwrap();
            for (x0, y0, w, h) in [(0, 0, 16, 8), (-13, 5, 37, 3), (7, -9, 1, 2), (-1, 0, 3, 1)] {
                let got = sampler.region(x0, y0, w, h);
                for (k, v) in got.iter().enumerate() {
                    let (p, c) = (k / ch, k % ch);
                    let want = sampler.nearest(x0 + (p % w) as i64, y0 + (p / w) as i64, c);
                    assert_eq!(*v, want, "channels {ch}, region {x0},{y0} {w}x{h}, sample {k}");
                }
            }
        }
    }

    /// A region large enough for streaming stores, into a reused buffer, equals the fresh one
    /// (plain stores), which equals the plane read pixel by pixel (above).
    #[test]
    fn streamed_region_into_equals_region() {
        use crate::tiling::{MappingSpec, TileMapping};
        let t = TilingSpec::edge(2, 24);
        let side = t.map_side() as usize;
        let mapping = TileMapping::new(&MappingSpec::Pcg, 2, 5).unwrap();
        let map: Vec<f32> = (0..side * side).map(|k| k as f32).collect();
        let sampler = WangSampler::new(&map, 1, &t, &mapping).unwrap();
        let (w, h) = (1537, 1400);
        assert!(w * h * 4 >= STREAM_BYTES);
        // As in `streamed_regions_equal_cached_ones`: freed NaNs would show unwritten samples.
        drop(std::hint::black_box(vec![f32::NAN; w * h]));
        let fresh = sampler.region(-7, 11, w, h);
        let mut reused = vec![f32::NAN; w * h];
        sampler.region_into(-7, 11, w, &mut reused);
        assert!(fresh.iter().zip(&reused).all(|(a, b)| a.to_bits() == b.to_bits()));
        for k in (0..w * h).step_by(997) {
            assert_eq!(fresh[k], sampler.nearest(-7 + (k % w) as i64, 11 + (k / w) as i64, 0), "sample {k}");
        }
    }

    #[test]
    fn stream_copy_copies_every_length_and_offset() {
        let src: Vec<f32> = (0..100).map(|k| k as f32 * 0.5 - 7.0).collect();
        for start in 0..5 {
            for len in 0..40 {
                let mut dst = vec![f32::NAN; 100];
                stream_copy(as_uninit(&mut dst[start..start + len]), &src[start..start + len]);
                assert_eq!(&dst[start..start + len], &src[start..start + len]);
                assert!(dst[..start].iter().chain(&dst[start + len..]).all(|v| v.is_nan()));
            }
        }
    }
}
