//! Perlin-family noise at arbitrary points: the keys of every point's four corners at once,
//! gradients by vectorised table lookups (gathers), then the interpolation across points.

use super::{fade, hash_gradient, interpolate};
use crate::address::{tile_relative_key, TileBatch};
use crate::hash::lattice_hash;
use crate::noise::{CoordSplit, Lane};
use crate::simd::Level;

/// A cell's corners in the order [`interpolate`] takes them.
pub(super) const CORNERS: [[i32; 2]; 4] = [[0, 0], [1, 0], [0, 1], [1, 1]];

/// [`GradientNoise::gradient2`] with Perlin's hash (`z = 0`) at every key: `tables` are the
/// permutation and [`GradientNoise::last_lookups`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn perm_gradients_kernel(
    tables: [&Vec<u32>; 2],
    mask: u32,
    grad: &[Vec<f32>; 2],
    kx: &[i32],
    ky: &[i32],
    gx: &mut [f32],
    gy: &mut [f32],
) {
    let n = kx.len();
    let gm = grad[0].len() - 1;
    let (tx, ty) = (&grad[0][..=gm], &grad[1][..=gm]);
    let (p, last) = (&tables[0][..=mask as usize], &tables[1][..=mask as usize]);
    let (ky, gx, gy) = (&ky[..n], &mut gx[..n], &mut gy[..n]);
    for k in 0..n {
        let a = p[(kx[k] as u32 & mask) as usize];
        let h = last[(a.wrapping_add(ky[k] as u32) & mask) as usize] as usize & gm;
        (gx[k], gy[k]) = (tx[h], ty[h]);
    }
}

crate::multiversion!(pub(super) fn perm_gradients => perm_gradients_kernel(
    tables: [&Vec<u32>; 2], mask: u32, grad: &[Vec<f32>; 2], kx: &[i32], ky: &[i32], gx: &mut [f32], gy: &mut [f32],
));

/// [`GradientNoise::gradient2`] with Kensler's hash (`z = 0`, so `Pz[0]`) at every key.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn xor_gradients_kernel(
    pxy: [&Vec<u32>; 2],
    pz0: u32,
    mask: u32,
    grad: &[Vec<f32>; 2],
    kx: &[i32],
    ky: &[i32],
    gx: &mut [f32],
    gy: &mut [f32],
) {
    let n = kx.len();
    let gm = grad[0].len() - 1;
    let (tx, ty) = (&grad[0][..=gm], &grad[1][..=gm]);
    let (px, py) = (&pxy[0][..=mask as usize], &pxy[1][..=mask as usize]);
    let (ky, gx, gy) = (&ky[..n], &mut gx[..n], &mut gy[..n]);
    for k in 0..n {
        let h = (px[(kx[k] as u32 & mask) as usize] ^ py[(ky[k] as u32 & mask) as usize] ^ pz0) as usize & gm;
        (gx[k], gy[k]) = (tx[h], ty[h]);
    }
}

crate::multiversion!(pub(super) fn xor_gradients => xor_gradients_kernel(
    pxy: [&Vec<u32>; 2], pz0: u32, mask: u32, grad: &[Vec<f32>; 2], kx: &[i32], ky: &[i32], gx: &mut [f32], gy: &mut [f32],
));

/// [`GradientNoise::gradient2`] with the arithmetic hash (`perlin-hash`) at every key: no
/// table, so the loop is lane-wise multiplies, shifts and selects (no gathers).
#[inline(always)]
fn arith_gradients_kernel(seed: u32, kx: &[i32], ky: &[i32], gx: &mut [f32], gy: &mut [f32]) {
    let n = kx.len();
    let (ky, gx, gy) = (&ky[..n], &mut gx[..n], &mut gy[..n]);
    for k in 0..n {
        [gx[k], gy[k]] = hash_gradient(lattice_hash(kx[k], ky[k], 0, seed) >> 28);
    }
}

crate::multiversion!(pub(super) fn arith_gradients => arith_gradients_kernel(
    seed: u32, kx: &[i32], ky: &[i32], gx: &mut [f32], gy: &mut [f32],
));

/// `perlin-hash` at offset `(fx, fy)` inside the cell whose corners have keys `k` (in
/// [`CORNERS`]' order): `eval`'s operations.
#[inline(always)]
fn arith_value(seed: u32, k: [[i32; 2]; 4], fx: f32, fy: f32) -> f32 {
    let g = |[i, j]: [i32; 2]| hash_gradient(lattice_hash(i, j, 0, seed) >> 28);
    interpolate([g(k[0]), g(k[1]), g(k[2]), g(k[3])], fx, fy, fade(fx), fade(fy))
}

/// The unbounded keys of cell `(i, j)`'s corners: the corners themselves.
#[inline(always)]
fn corner_keys(i: i32, j: i32) -> [[i32; 2]; 4] {
    let (i1, j1) = (i.wrapping_add(1), j.wrapping_add(1));
    [[i, j], [i1, j], [i, j1], [i1, j1]]
}

/// Unbounded `perlin-hash` at every point in one pass: the keys are the corners themselves, so
/// hashes, gradients and the interpolation run lane-wise with nothing stored between them (the
/// same operations as [`arith_gradients`] then [`interpolate_points`], so the same bits).
#[inline(always)]
fn arith_unbounded_kernel(seed: u32, cx: &[i32], cy: &[i32], fx: &[f32], fy: &[f32], out: &mut [f32]) {
    let n = out.len();
    let (cx, cy, fx, fy) = (&cx[..n], &cy[..n], &fx[..n], &fy[..n]);
    for k in 0..n {
        out[k] = arith_value(seed, corner_keys(cx[k], cy[k]), fx[k], fy[k]);
    }
}

crate::multiversion!(pub(super) fn arith_unbounded => arith_unbounded_kernel(
    seed: u32, cx: &[i32], cy: &[i32], fx: &[f32], fy: &[f32], out: &mut [f32],
));

/// Unbounded `perlin-hash` from plane coordinates in one pass over blocks of points: the split
/// ([`CoordSplit`], as `Points::split`) and the coordinate check (`within` becomes false where
/// one is outside `±limit`) into arrays on the stack, then [`arith_unbounded`]'s operations
/// (`VEC`: [`AVX512`], 16 points at a time by [`wide::values`]; [`AVX2`], 8 at a time by
/// [`wide8::values`]; [`PORTABLE`], LLVM's own vectorization). Two loops, not one:
/// LLVM sizes a loop's vectors by its widest type, so a single loop ran the 32-bit hashing at
/// half width beside the f64 split.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn arith_unbounded_coords_kernel<C: Lane, const VEC: u8>(
    seed: u32,
    xs: &[C],
    ys: &[C],
    w: f64,
    limit: f64,
    out: &mut [f32],
    within: &mut bool,
) {
    #[inline(always)]
    fn run<C: Lane, const EXACT: bool, const VEC: u8>(
        s: CoordSplit,
        seed: u32,
        xs: &[C],
        ys: &[C],
        limit: f64,
        out: &mut [f32],
    ) -> bool {
        const BLOCK: usize = 128;
        let (mut ok, limit) = (true, C::limit(limit));
        for ((out, xs), ys) in out.chunks_mut(BLOCK).zip(xs.chunks(BLOCK)).zip(ys.chunks(BLOCK)) {
            let n = out.len();
            let (xs, ys) = (&xs[..n], &ys[..n]);
            let (mut ci, mut cj, mut fx, mut fy) = ([0i32; BLOCK], [0i32; BLOCK], [0f32; BLOCK], [0f32; BLOCK]);
            let (ci, cj, fx, fy) = (&mut ci[..n], &mut cj[..n], &mut fx[..n], &mut fy[..n]);
            for k in 0..n {
                let (x, y) = (xs[k], ys[k]);
                ok &= x.within(limit) & y.within(limit);
                ((ci[k], fx[k]), (cj[k], fy[k])) = (x.split_lane::<EXACT>(s), y.split_lane::<EXACT>(s));
            }
            // SAFETY: VEC is AVX512 or AVX2 only where the CPU has it (checked at dispatch).
            #[cfg(target_arch = "x86_64")]
            let done = match VEC {
                AVX512 => unsafe { wide::values(seed, ci, cj, fx, fy, out) },
                AVX2 => unsafe { wide8::values(seed, ci, cj, fx, fy, out) },
                _ => 0,
            };
            #[cfg(not(target_arch = "x86_64"))]
            let done = 0;
            for k in done..n {
                out[k] = arith_value(seed, corner_keys(ci[k], cj[k]), fx[k], fy[k]);
            }
        }
        ok
    }
    let s = CoordSplit::new(w);
    *within = if s.exact() {
        run::<C, true, VEC>(s, seed, xs, ys, limit, out)
    } else {
        run::<C, false, VEC>(s, seed, xs, ys, limit, out)
    };
}

/// [`arith_unbounded_coords_kernel`] at `level`: AVX-512 with [`wide::values`], AVX2 with
/// [`wide8::values`], the baseline portable; f64 or f32 coordinates (as `multiversion!`, which
/// takes no generic kernels).
#[allow(clippy::too_many_arguments)]
pub(super) fn arith_unbounded_coords<C: Lane>(
    level: Level,
    seed: u32,
    xs: &[C],
    ys: &[C],
    w: f64,
    limit: f64,
    out: &mut [f32],
    within: &mut bool,
) {
    #[cfg(target_arch = "x86_64")]
    match level {
        // SAFETY: the level never exceeds what this CPU has.
        Level::Avx512 => return unsafe { wide::unbounded_coords(seed, xs, ys, w, limit, out, within) },
        Level::Avx2 => return unsafe { wide8::unbounded_coords(seed, xs, ys, w, limit, out, within) },
        Level::Baseline => {}
    }
    // Elsewhere (wasm32) every level runs the portable kernel.
    #[cfg(not(target_arch = "x86_64"))]
    let _ = level;
    arith_unbounded_coords_kernel::<C, PORTABLE>(seed, xs, ys, w, limit, out, within)
}

/// Which vector form [`arith_unbounded_coords_kernel`] is compiled for.
const PORTABLE: u8 = 0;
/// See [`PORTABLE`].
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
const AVX2: u8 = 1;
/// See [`PORTABLE`].
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
const AVX512: u8 = 2;

/// The AVX-512 form of [`arith_value`], 16 points a step, where LLVM's own vectorization of it
/// does not reach: each gradient is one in-register table lookup (`vpermps` over the 16
/// [`hash_gradient`]s) instead of selects on the hash's bits. The same IEEE operations in the
/// same order (no fused multiply-adds), so the same bits.
#[cfg(target_arch = "x86_64")]
mod wide {
    use super::super::hash_gradient;
    use super::{arith_unbounded_coords_kernel, Lane};
    use std::arch::x86_64::*;

    /// [`arith_unbounded_coords_kernel`] compiled for AVX-512 with the wide values.
    #[target_feature(enable = "avx512f,avx2")]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn unbounded_coords<C: Lane>(
        seed: u32,
        xs: &[C],
        ys: &[C],
        w: f64,
        limit: f64,
        out: &mut [f32],
        within: &mut bool,
    ) {
        arith_unbounded_coords_kernel::<C, { super::AVX512 }>(seed, xs, ys, w, limit, out, within)
    }

    /// `lattice_hash(x, y, 0, seed) >> 28` in each lane (`(h ^ h >> 16) >> 28` is `h >> 28`).
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn gradient_index(x: __m512i, y: __m512i, seed: __m512i) -> __m512i {
        let h = _mm512_xor_si512(
            _mm512_xor_si512(
                _mm512_mullo_epi32(x, _mm512_set1_epi32(0x8da6_b343u32 as i32)),
                _mm512_mullo_epi32(y, _mm512_set1_epi32(0xd816_3841u32 as i32)),
            ),
            seed,
        );
        let h = _mm512_xor_si512(h, _mm512_srli_epi32::<16>(h));
        let h = _mm512_mullo_epi32(h, _mm512_set1_epi32(0x85eb_ca6bu32 as i32));
        let h = _mm512_xor_si512(h, _mm512_srli_epi32::<13>(h));
        let h = _mm512_mullo_epi32(h, _mm512_set1_epi32(0xc2b2_ae35u32 as i32));
        _mm512_srli_epi32::<28>(h)
    }

    /// The 16 [`hash_gradient`]s' x and y components, one register each (for `vpermps`).
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn gradient_tables() -> (__m512, __m512) {
        let (mut tx, mut ty) = ([0f32; 16], [0f32; 16]);
        for k in 0..16 {
            [tx[k], ty[k]] = hash_gradient(k as u32);
        }
        // SAFETY: 16 f32s each.
        unsafe { (_mm512_loadu_ps(tx.as_ptr()), _mm512_loadu_ps(ty.as_ptr())) }
    }

    /// The gradient at keys `(a, b)` in each lane: the hash's index into the tables.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn gradient(a: __m512i, b: __m512i, seed: __m512i, t: (__m512, __m512)) -> (__m512, __m512) {
        let h = gradient_index(a, b, seed);
        (_mm512_permutexvar_ps(h, t.0), _mm512_permutexvar_ps(h, t.1))
    }

    /// [`super::interpolate`] of the corners' gradients `g` (in `CORNERS`' order) at offsets
    /// `(x, y)`: `column_terms`, then `combine_rows`, operation for operation.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn value(g: [(__m512, __m512); 4], x: __m512, y: __m512) -> __m512 {
        let (f1, f6, f15, f10) = (_mm512_set1_ps(1.0), _mm512_set1_ps(6.0), _mm512_set1_ps(15.0), _mm512_set1_ps(10.0));
        let fade = |t: __m512| {
            // t * t * t * (t * (t * 6 - 15) + 10)
            let inner = _mm512_add_ps(_mm512_mul_ps(t, _mm512_sub_ps(_mm512_mul_ps(t, f6), f15)), f10);
            _mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(t, t), t), inner)
        };
        let [(gx0, gy0), (gx1, gy1), (gx2, gy2), (gx3, gy3)] = g;
        let (u, v) = (fade(x), fade(y));
        let x1 = _mm512_sub_ps(x, f1);
        let (b0, b1) = (_mm512_mul_ps(gx0, x), _mm512_mul_ps(gx1, x1));
        let t0 = _mm512_sub_ps(_mm512_mul_ps(gx2, x), gy2);
        let t1 = _mm512_sub_ps(_mm512_mul_ps(gx3, x1), gy3);
        let lerp = |a: __m512, b: __m512| _mm512_add_ps(a, _mm512_mul_ps(u, _mm512_sub_ps(b, a)));
        let (pb, qb, pt, qt) = (lerp(b0, b1), lerp(gy0, gy1), lerp(t0, t1), lerp(gy2, gy3));
        let (c2, c3) = (_mm512_sub_ps(pt, pb), _mm512_sub_ps(qt, qb));
        let bottom = _mm512_add_ps(pb, _mm512_mul_ps(qb, y));
        _mm512_add_ps(bottom, _mm512_mul_ps(v, _mm512_add_ps(c2, _mm512_mul_ps(c3, y))))
    }

    /// `out[k] = arith_value(seed, corner_keys(i[k], j[k]), fx[k], fy[k])` for the first
    /// multiple of 16 points; returns how many.
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) fn values(seed: u32, i: &[i32], j: &[i32], fx: &[f32], fy: &[f32], out: &mut [f32]) -> usize {
        let n = out.len() / 16 * 16;
        let (i, j, fx, fy) = (&i[..n], &j[..n], &fx[..n], &fy[..n]);
        let t = gradient_tables();
        let (seed, one) = (_mm512_set1_epi32(seed as i32), _mm512_set1_epi32(1));
        for k in (0..n).step_by(16) {
            // SAFETY: k + 16 <= n for every slice.
            let (ci, cj, x, y) = unsafe {
                (
                    _mm512_loadu_si512(i.as_ptr().add(k).cast()),
                    _mm512_loadu_si512(j.as_ptr().add(k).cast()),
                    _mm512_loadu_ps(fx.as_ptr().add(k)),
                    _mm512_loadu_ps(fy.as_ptr().add(k)),
                )
            };
            let (ci1, cj1) = (_mm512_add_epi32(ci, one), _mm512_add_epi32(cj, one));
            let g = |a, b| gradient(a, b, seed, t);
            let value = value([g(ci, cj), g(ci1, cj), g(ci, cj1), g(ci1, cj1)], x, y);
            // SAFETY: k + 16 <= n.
            unsafe { _mm512_storeu_ps(out.as_mut_ptr().add(k), value) };
        }
        n
    }

    /// One axis of [`super::tile_relative_key`] at tile-local index `l` (offset included): whether it
    /// is in the far edge zone, whether in a zone at all, and its offset in the zone.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn axis(l: __m512i, c: __m512i, lo: __m512i, c_hi: __m512i) -> (__mmask16, __mmask16, __m512i) {
        let far = _mm512_cmpge_epi32_mask(l, c_hi);
        let zone = _mm512_cmplt_epi32_mask(l, lo) | far;
        let d = _mm512_mask_sub_epi32(l, far, l, c);
        let m = _mm512_mask_add_epi32(d, _mm512_cmplt_epi32_mask(d, _mm512_setzero_si512()), d, c);
        (far, zone, m)
    }

    /// [`super::arith_tiles_kernel`] for the first multiple of 16 points: the corners' keys
    /// ([`super::tile_relative_key`]'s selects, each axis's zone found once for offsets 0 and 1), then
    /// [`values`]' gradients and interpolation. Returns how many.
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) fn tile_values(seed: u32, tb: super::TileBatch<'_>, fx: &[f32], fy: &[f32], out: &mut [f32]) -> usize {
        let n = out.len() / 16 * 16;
        let (lx, ly, packed, fx, fy) = (&tb.lx[..n], &tb.ly[..n], &tb.packed[..n], &fx[..n], &fy[..n]);
        let [c, lo, hi] = tb.band;
        let t = gradient_tables();
        let (seed, one) = (_mm512_set1_epi32(seed as i32), _mm512_set1_epi32(1));
        let (vc, vlo, vc_hi) = (_mm512_set1_epi32(c), _mm512_set1_epi32(lo), _mm512_set1_epi32(c.wrapping_sub(hi)));
        let (m4, m8) = (_mm512_set1_epi32(15), _mm512_set1_epi32(255));
        for k in (0..n).step_by(16) {
            // SAFETY: k + 16 <= n for every slice.
            let (ix, iy, p, x, y) = unsafe {
                (
                    _mm512_loadu_si512(lx.as_ptr().add(k).cast()),
                    _mm512_loadu_si512(ly.as_ptr().add(k).cast()),
                    _mm512_loadu_si512(packed.as_ptr().add(k).cast()),
                    _mm512_loadu_ps(fx.as_ptr().add(k)),
                    _mm512_loadu_ps(fy.as_ptr().add(k)),
                )
            };
            // The tile's edge colors and map position, each times c where a key takes it so.
            let field = |v: __m512i, mask: __m512i| _mm512_mullo_epi32(_mm512_and_si512(v, mask), vc);
            let (wc, ec) = (field(p, m4), field(_mm512_srli_epi32::<4>(p), m4));
            let (nc, sc) = (field(_mm512_srli_epi32::<8>(p), m4), field(_mm512_srli_epi32::<12>(p), m4));
            let (colc, rowc) = (field(_mm512_srli_epi32::<16>(p), m8), field(_mm512_srli_epi32::<24>(p), m8));
            let (ix1, iy1) = (_mm512_add_epi32(ix, one), _mm512_add_epi32(iy, one));
            let (xa, ya) = ([ix, ix1], [iy, iy1]);
            let ax = [axis(ix, vc, vlo, vc_hi), axis(ix1, vc, vlo, vc_hi)];
            let ay = [axis(iy, vc, vlo, vc_hi), axis(iy1, vc, vlo, vc_hi)];
            // hcol * c along y offset b, vcol * c along x offset a.
            let hc = [0, 1].map(|b| _mm512_mask_blend_epi32(ay[b].0, nc, sc));
            let vcc = [0, 1].map(|a| _mm512_mask_blend_epi32(ax[a].0, wc, ec));
            let key = |a: usize, b: usize| {
                let ((_, zx, mx), (_, zy, my)) = (ax[a], ay[b]);
                // x: zx ? mx : zy ? hcol c + lx : col c + lx, and y likewise.
                let inner_x = _mm512_add_epi32(_mm512_mask_blend_epi32(zy, colc, hc[b]), xa[a]);
                let inner_y = _mm512_add_epi32(_mm512_mask_blend_epi32(zx, rowc, vcc[a]), ya[b]);
                (_mm512_mask_blend_epi32(zx, inner_x, mx), _mm512_mask_blend_epi32(zy, inner_y, my))
            };
            let g = |(a, b): (__m512i, __m512i)| gradient(a, b, seed, t);
            let value = value([g(key(0, 0)), g(key(1, 0)), g(key(0, 1)), g(key(1, 1))], x, y);
            // SAFETY: k + 16 <= n.
            unsafe { _mm512_storeu_ps(out.as_mut_ptr().add(k), value) };
        }
        n
    }
}

/// The AVX2 form of [`arith_value`], 8 points a step. Each gradient is an in-register table
/// lookup as in [`wide`], over 8 entries: the x component of [`hash_gradient`] depends on the
/// index's low 3 bits only, and so does y up to its sign, which is the index's bit 3 (the
/// hash's bit 31), so one `vpermps` gives x and one `vpermps` and a sign flip give y, where
/// LLVM's vectorization of [`hash_gradient`] selects on each bit. The same IEEE operations in
/// the same order (no fused multiply-adds; a flipped sign bit is an exact negation), so the
/// same bits.
#[cfg(target_arch = "x86_64")]
mod wide8 {
    use super::super::hash_gradient;
    use super::{arith_unbounded_coords_kernel, Lane};
    use std::arch::x86_64::*;

    /// [`arith_unbounded_coords_kernel`] compiled for AVX2 with the 8-lane values.
    #[target_feature(enable = "avx2")]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn unbounded_coords<C: Lane>(
        seed: u32,
        xs: &[C],
        ys: &[C],
        w: f64,
        limit: f64,
        out: &mut [f32],
        within: &mut bool,
    ) {
        arith_unbounded_coords_kernel::<C, { super::AVX2 }>(seed, xs, ys, w, limit, out, within)
    }

    /// `lattice_hash(x, y, 0, seed)` in each lane, less its last xor-shift (which changes
    /// neither bit 31 nor `>> 28`, all that the gradient takes).
    #[inline]
    #[target_feature(enable = "avx2")]
    fn hash(x: __m256i, y: __m256i, seed: __m256i) -> __m256i {
        let h = _mm256_xor_si256(
            _mm256_xor_si256(
                _mm256_mullo_epi32(x, _mm256_set1_epi32(0x8da6_b343u32 as i32)),
                _mm256_mullo_epi32(y, _mm256_set1_epi32(0xd816_3841u32 as i32)),
            ),
            seed,
        );
        let h = _mm256_xor_si256(h, _mm256_srli_epi32::<16>(h));
        let h = _mm256_mullo_epi32(h, _mm256_set1_epi32(0x85eb_ca6bu32 as i32));
        let h = _mm256_xor_si256(h, _mm256_srli_epi32::<13>(h));
        _mm256_mullo_epi32(h, _mm256_set1_epi32(0xc2b2_ae35u32 as i32))
    }

    /// [`hash_gradient`] of indices 0 to 7, x and y components, one register each.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn gradient_tables() -> (__m256, __m256) {
        let (mut tx, mut ty) = ([0f32; 8], [0f32; 8]);
        for k in 0..8 {
            [tx[k], ty[k]] = hash_gradient(k as u32);
        }
        // SAFETY: 8 f32s each.
        unsafe { (_mm256_loadu_ps(tx.as_ptr()), _mm256_loadu_ps(ty.as_ptr())) }
    }

    /// The gradient at keys `(a, b)` in each lane: `hash_gradient(h >> 28)` by the tables.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn gradient(a: __m256i, b: __m256i, seed: __m256i, t: (__m256, __m256)) -> (__m256, __m256) {
        let h = hash(a, b, seed);
        let index = _mm256_srli_epi32::<28>(h);
        let sign = _mm256_castsi256_ps(_mm256_and_si256(h, _mm256_set1_epi32(i32::MIN)));
        (_mm256_permutevar8x32_ps(t.0, index), _mm256_xor_ps(_mm256_permutevar8x32_ps(t.1, index), sign))
    }

    /// [`super::interpolate`] of the corners' gradients `g` (in `CORNERS`' order) at offsets
    /// `(x, y)`, operation for operation as `wide::value`.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn value(g: [(__m256, __m256); 4], x: __m256, y: __m256) -> __m256 {
        let (f1, f6, f15, f10) = (_mm256_set1_ps(1.0), _mm256_set1_ps(6.0), _mm256_set1_ps(15.0), _mm256_set1_ps(10.0));
        let fade = |t: __m256| {
            // t * t * t * (t * (t * 6 - 15) + 10)
            let inner = _mm256_add_ps(_mm256_mul_ps(t, _mm256_sub_ps(_mm256_mul_ps(t, f6), f15)), f10);
            _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(t, t), t), inner)
        };
        let [(gx0, gy0), (gx1, gy1), (gx2, gy2), (gx3, gy3)] = g;
        let (u, v) = (fade(x), fade(y));
        let x1 = _mm256_sub_ps(x, f1);
        let (b0, b1) = (_mm256_mul_ps(gx0, x), _mm256_mul_ps(gx1, x1));
        let t0 = _mm256_sub_ps(_mm256_mul_ps(gx2, x), gy2);
        let t1 = _mm256_sub_ps(_mm256_mul_ps(gx3, x1), gy3);
        let lerp = |a: __m256, b: __m256| _mm256_add_ps(a, _mm256_mul_ps(u, _mm256_sub_ps(b, a)));
        let (pb, qb, pt, qt) = (lerp(b0, b1), lerp(gy0, gy1), lerp(t0, t1), lerp(gy2, gy3));
        let (c2, c3) = (_mm256_sub_ps(pt, pb), _mm256_sub_ps(qt, qb));
        let bottom = _mm256_add_ps(pb, _mm256_mul_ps(qb, y));
        _mm256_add_ps(bottom, _mm256_mul_ps(v, _mm256_add_ps(c2, _mm256_mul_ps(c3, y))))
    }

    /// `out[k] = arith_value(seed, corner_keys(i[k], j[k]), fx[k], fy[k])` for the first
    /// multiple of 8 points; returns how many.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn values(seed: u32, i: &[i32], j: &[i32], fx: &[f32], fy: &[f32], out: &mut [f32]) -> usize {
        let n = out.len() / 8 * 8;
        let (i, j, fx, fy) = (&i[..n], &j[..n], &fx[..n], &fy[..n]);
        let t = gradient_tables();
        let (seed, one) = (_mm256_set1_epi32(seed as i32), _mm256_set1_epi32(1));
        for k in (0..n).step_by(8) {
            // SAFETY: k + 8 <= n for every slice.
            let (ci, cj, x, y) = unsafe {
                (
                    _mm256_loadu_si256(i.as_ptr().add(k).cast()),
                    _mm256_loadu_si256(j.as_ptr().add(k).cast()),
                    _mm256_loadu_ps(fx.as_ptr().add(k)),
                    _mm256_loadu_ps(fy.as_ptr().add(k)),
                )
            };
            let (ci1, cj1) = (_mm256_add_epi32(ci, one), _mm256_add_epi32(cj, one));
            let g = |a, b| gradient(a, b, seed, t);
            let value = value([g(ci, cj), g(ci1, cj), g(ci, cj1), g(ci1, cj1)], x, y);
            // SAFETY: k + 8 <= n.
            unsafe { _mm256_storeu_ps(out.as_mut_ptr().add(k), value) };
        }
        n
    }

    /// One axis of [`super::tile_relative_key`] at tile-local index `l` (offset included), as
    /// lane masks: whether it is in the far edge zone, whether in a zone at all, and its
    /// offset in the zone.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn axis(l: __m256i, c: __m256i, lo: __m256i, c_hi_1: __m256i) -> (__m256i, __m256i, __m256i) {
        let far = _mm256_cmpgt_epi32(l, c_hi_1);
        let zone = _mm256_or_si256(_mm256_cmpgt_epi32(lo, l), far);
        let d = _mm256_sub_epi32(l, _mm256_and_si256(far, c));
        let m = _mm256_add_epi32(d, _mm256_and_si256(_mm256_srai_epi32::<31>(d), c));
        (far, zone, m)
    }

    /// `mask ? b : a` in each lane (`mask` all ones or all zeros per lane).
    #[inline]
    #[target_feature(enable = "avx2")]
    fn select(mask: __m256i, a: __m256i, b: __m256i) -> __m256i {
        _mm256_blendv_epi8(a, b, mask)
    }

    /// [`super::arith_tiles_kernel`] for the first multiple of 8 points, as `wide::tile_values`
    /// with lane masks in registers for the mask registers. Returns how many.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn tile_values(seed: u32, tb: super::TileBatch<'_>, fx: &[f32], fy: &[f32], out: &mut [f32]) -> usize {
        let n = out.len() / 8 * 8;
        let (lx, ly, packed, fx, fy) = (&tb.lx[..n], &tb.ly[..n], &tb.packed[..n], &fx[..n], &fy[..n]);
        let [c, lo, hi] = tb.band;
        let t = gradient_tables();
        let (seed, one) = (_mm256_set1_epi32(seed as i32), _mm256_set1_epi32(1));
        // `l >= c - hi` as `l > c - hi - 1` (AVX2 compares by greater-than only).
        let (vc, vlo, vc_hi_1) =
            (_mm256_set1_epi32(c), _mm256_set1_epi32(lo), _mm256_set1_epi32(c.wrapping_sub(hi).wrapping_sub(1)));
        let (m4, m8) = (_mm256_set1_epi32(15), _mm256_set1_epi32(255));
        for k in (0..n).step_by(8) {
            // SAFETY: k + 8 <= n for every slice.
            let (ix, iy, p, x, y) = unsafe {
                (
                    _mm256_loadu_si256(lx.as_ptr().add(k).cast()),
                    _mm256_loadu_si256(ly.as_ptr().add(k).cast()),
                    _mm256_loadu_si256(packed.as_ptr().add(k).cast()),
                    _mm256_loadu_ps(fx.as_ptr().add(k)),
                    _mm256_loadu_ps(fy.as_ptr().add(k)),
                )
            };
            // The tile's edge colors and map position, each times c where a key takes it so.
            let field = |v: __m256i, mask: __m256i| _mm256_mullo_epi32(_mm256_and_si256(v, mask), vc);
            let (wc, ec) = (field(p, m4), field(_mm256_srli_epi32::<4>(p), m4));
            let (nc, sc) = (field(_mm256_srli_epi32::<8>(p), m4), field(_mm256_srli_epi32::<12>(p), m4));
            let (colc, rowc) = (field(_mm256_srli_epi32::<16>(p), m8), field(_mm256_srli_epi32::<24>(p), m8));
            let (ix1, iy1) = (_mm256_add_epi32(ix, one), _mm256_add_epi32(iy, one));
            let (xa, ya) = ([ix, ix1], [iy, iy1]);
            let ax = [axis(ix, vc, vlo, vc_hi_1), axis(ix1, vc, vlo, vc_hi_1)];
            let ay = [axis(iy, vc, vlo, vc_hi_1), axis(iy1, vc, vlo, vc_hi_1)];
            // hcol * c along y offset b, vcol * c along x offset a.
            let hc = [0, 1].map(|b| select(ay[b].0, nc, sc));
            let vcc = [0, 1].map(|a| select(ax[a].0, wc, ec));
            let key = |a: usize, b: usize| {
                let ((_, zx, mx), (_, zy, my)) = (ax[a], ay[b]);
                // x: zx ? mx : zy ? hcol c + lx : col c + lx, and y likewise.
                let inner_x = _mm256_add_epi32(select(zy, colc, hc[b]), xa[a]);
                let inner_y = _mm256_add_epi32(select(zx, rowc, vcc[a]), ya[b]);
                (select(zx, inner_x, mx), select(zy, inner_y, my))
            };
            let g = |(a, b): (__m256i, __m256i)| gradient(a, b, seed, t);
            let value = value([g(key(0, 0)), g(key(1, 0)), g(key(0, 1)), g(key(1, 1))], x, y);
            // SAFETY: k + 8 <= n.
            unsafe { _mm256_storeu_ps(out.as_mut_ptr().add(k), value) };
        }
        n
    }
}
/// `perlin-hash` on Wang addressing in one pass over the points' tile-relative form
/// ([`TileBatch`]): each corner's key ([`tile_relative_key`]), its hash and gradient, and the
/// interpolation, lane-wise with nothing stored between them.
#[inline(always)]
fn arith_tiles_kernel(seed: u32, t: TileBatch<'_>, fx: &[f32], fy: &[f32], out: &mut [f32]) {
    let n = out.len();
    let (lx, ly, packed, fx, fy) = (&t.lx[..n], &t.ly[..n], &t.packed[..n], &fx[..n], &fy[..n]);
    let band = t.band;
    for k in 0..n {
        // (No closure here: LLVM kept one out of line, so the loop stayed scalar.)
        let (i, j, p) = (lx[k], ly[k], packed[k]);
        let keys = [
            tile_relative_key(i, j, p, CORNERS[0], band),
            tile_relative_key(i, j, p, CORNERS[1], band),
            tile_relative_key(i, j, p, CORNERS[2], band),
            tile_relative_key(i, j, p, CORNERS[3], band),
        ];
        out[k] = arith_value(seed, keys, fx[k], fy[k]);
    }
}

crate::multiversion!(fn arith_tiles_portable => arith_tiles_kernel(
    seed: u32, t: TileBatch<'_>, fx: &[f32], fy: &[f32], out: &mut [f32],
));

/// [`arith_tiles_kernel`] at `level`; on AVX-512 16 points a step by [`wide::tile_values`]
/// (in-register gradient lookups), on AVX2 8 by [`wide8::tile_values`], the remainder portable.
pub(super) fn arith_tiles(level: Level, seed: u32, t: TileBatch<'_>, fx: &[f32], fy: &[f32], out: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    if level == Level::Avx512 {
        // SAFETY: the level never exceeds what this CPU has.
        let done = unsafe { wide::tile_values(seed, t, fx, fy, out) };
        let rest = TileBatch { lx: &t.lx[done..], ly: &t.ly[done..], packed: &t.packed[done..], band: t.band };
        return arith_tiles_portable(level, seed, rest, &fx[done..], &fy[done..], &mut out[done..]);
    }
    #[cfg(target_arch = "x86_64")]
    if level == Level::Avx2 {
        // SAFETY: the level never exceeds what this CPU has.
        let done = unsafe { wide8::tile_values(seed, t, fx, fy, out) };
        let rest = TileBatch { lx: &t.lx[done..], ly: &t.ly[done..], packed: &t.packed[done..], band: t.band };
        return arith_tiles_portable(level, seed, rest, &fx[done..], &fy[done..], &mut out[done..]);
    }
    arith_tiles_portable(level, seed, t, fx, fy, out)
}

/// [`interpolate`] at every point; corner `o`'s gradients at `o * n + k`.
#[inline(always)]
fn interpolate_points_kernel(fx: &[f32], fy: &[f32], gx: &[f32], gy: &[f32], out: &mut [f32]) {
    let n = out.len();
    let (fx, fy) = (&fx[..n], &fy[..n]);
    let (gx, gy) = (&gx[..4 * n], &gy[..4 * n]);
    let (gx0, gx1, gx2, gx3) = (&gx[..n], &gx[n..2 * n], &gx[2 * n..3 * n], &gx[3 * n..4 * n]);
    let (gy0, gy1, gy2, gy3) = (&gy[..n], &gy[n..2 * n], &gy[2 * n..3 * n], &gy[3 * n..4 * n]);
    for k in 0..n {
        let g = [[gx0[k], gy0[k]], [gx1[k], gy1[k]], [gx2[k], gy2[k]], [gx3[k], gy3[k]]];
        out[k] = interpolate(g, fx[k], fy[k], fade(fx[k]), fade(fy[k]));
    }
}

crate::multiversion!(pub(super) fn interpolate_points => interpolate_points_kernel(
    fx: &[f32], fy: &[f32], gx: &[f32], gy: &[f32], out: &mut [f32],
));
