//! Perlin-family noise at arbitrary points: the keys of every point's four corners at once,
//! gradients by vectorised table lookups (gathers), then the interpolation across points.

use super::{fade, hash_gradient, interpolate};
use crate::hash::lattice_hash;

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

/// Unbounded `perlin-hash` at every point in one pass: the keys are the corners themselves, so
/// hashes, gradients and the interpolation run lane-wise with nothing stored between them (the
/// same operations as [`arith_gradients`] then [`interpolate_points`], so the same bits).
#[inline(always)]
fn arith_unbounded_kernel(seed: u32, cx: &[i32], cy: &[i32], fx: &[f32], fy: &[f32], out: &mut [f32]) {
    let n = out.len();
    let (cx, cy, fx, fy) = (&cx[..n], &cy[..n], &fx[..n], &fy[..n]);
    let g = |i: i32, j: i32| hash_gradient(lattice_hash(i, j, 0, seed) >> 28);
    for k in 0..n {
        let (i, j) = (cx[k], cy[k]);
        let (i1, j1) = (i.wrapping_add(1), j.wrapping_add(1));
        let corners = [g(i, j), g(i1, j), g(i, j1), g(i1, j1)];
        out[k] = interpolate(corners, fx[k], fy[k], fade(fx[k]), fade(fy[k]));
    }
}

crate::multiversion!(pub(super) fn arith_unbounded => arith_unbounded_kernel(
    seed: u32, cx: &[i32], cy: &[i32], fx: &[f32], fy: &[f32], out: &mut [f32],
));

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
