// ---------------------------------------------------------------------------------------------
// gabor.wgsl: Gabor noise (Lagae et al. 2009) of crates/wangnoise/src/noise/gabor.rs. Cells of
// the kernel radius; a point reads its cell and the 8 around it. Each cell's impulses come
// from the reference's generator seeded with morton(key) + offset (0 replaced by 1), the LCG
// x *= 3039177861 mod 2^32, a Poisson count by Knuth's product method (in exact f64, see
// hash.wgsl), then per impulse position, weight and (isotropic) orientation. Cosines and sines
// are wn_cos / wn_sin below, the CPU's own f32 arithmetic (noise/gabor.rs, cos_f32): a GPU's
// cos is only bounded to 2^-11 absolute, within [-pi, pi] (Vulkan, WebGPU), so the builtin
// would break the 1e-5 promise on some conforming GPUs (SwiftShader errs 1.9e-4).
//
// Parameters (WnGabor): g_hi, g_lo: exp(-mean) as f64 bits; env = pi a^2 w^2; fx, fy: the
// orientation frequency vector; freq_norm = 2 pi F0 w; isotropic (0/1); offset (a hash of the
// seed); scale = K / sigma.
// ---------------------------------------------------------------------------------------------

struct WnGabor {
    g_hi: u32,
    g_lo: u32,
    env: f32,
    fx: f32,
    fy: f32,
    freq_norm: f32,
    isotropic: u32,
    offset: u32,
    scale: f32,
}

// cos(x) in f32 from + and * only: x - n 2 pi (Cody-Waite: n * 6.28125 is exact, so is the
// first difference), then the Taylor polynomial to r^16 on [-pi, pi] (within 1e-6 of cos).
fn wn_cos(x: f32) -> f32 {
    let n = floor(x * 0.15915494 + 0.5);
    let r = (x - n * 6.28125) - n * 0.0019353072;
    let z = r * r;
    var c = 4.7794773e-14;
    c = c * z - 1.1470746e-11;
    c = c * z + 2.0876757e-9;
    c = c * z - 2.7557319e-7;
    c = c * z + 2.4801587e-5;
    c = c * z - 0.0013888889;
    c = c * z + 0.041666668;
    c = c * z - 0.5;
    return c * z + 1.0;
}

fn wn_sin(x: f32) -> f32 {
    return wn_cos(x - 1.5707964);
}

// Interleaves the low 16 bits of x (even bits) and y (odd bits).
fn wn_morton_spread(v_in: u32) -> u32 {
    var v = v_in & 0xffffu;
    v = (v | (v << 8u)) & 0x00ff00ffu;
    v = (v | (v << 4u)) & 0x0f0f0f0fu;
    v = (v | (v << 2u)) & 0x33333333u;
    return (v | (v << 1u)) & 0x55555555u;
}

fn wn_morton(x: u32, y: u32) -> u32 {
    return wn_morton_spread(x) | (wn_morton_spread(y) << 1u);
}

// Knuth's Poisson count from the LCG state s (hash.wgsl, wn_poisson_count).
fn wn_gabor_count(g: vec2<u32>, s: ptr<function, u32>) -> u32 {
    return wn_poisson_count(g, s, 4096u);
}

// Adds the impulses of the cell at offset (di, dj), whose key is `key`, to `acc` one by one
// (the CPU's order of additions).
fn wn_gabor_cell(p: WnGabor, key: vec2<i32>, f: vec2<f32>, di: i32, dj: i32, acc: ptr<function, f32>) {
    let g = vec2<u32>(p.g_hi, p.g_lo);
    let x = f.x - f32(di);
    let y = f.y - f32(dj);
    var s = wn_morton(bitcast<u32>(key.x), bitcast<u32>(key.y)) + p.offset;
    if s == 0u {
        s = 1u;
    }
    let n = wn_gabor_count(g, &s);
    for (var q = 0u; q < n; q++) {
        s *= 3039177861u;
        let ix = wn_unit_f32(s);
        s *= 3039177861u;
        let iy = wn_unit_f32(s);
        s *= 3039177861u;
        // (u * 2 - 1) exactly: (s - 2^31) / 2^31.
        let weight = f32(bitcast<i32>(s ^ 0x80000000u)) * 4.656612873077393e-10;
        var fr = vec2<f32>(p.fx, p.fy);
        if p.isotropic != 0u {
            s *= 3039177861u;
            let w = wn_unit_f32(s) * 6.2831855;
            fr = vec2<f32>(p.freq_norm * wn_cos(w), p.freq_norm * wn_sin(w));
        }
        let dx = x - ix;
        let dy = y - iy;
        let d2 = dx * dx + dy * dy;
        if d2 < 1.0 {
            *acc += weight * exp(-p.env * d2) * wn_cos(fr.x * dx + fr.y * dy);
        }
    }
}

// Gabor noise at offset f in cell `cell`: the 3x3 neighbours in the CPU's order (rows dj = -1,
// 0, 1, columns di = -1, 0, 1), their keys from one lookup of the tiles around the cell
// (address.wgsl, wn_cell_tiles).
fn wn_gabor(p: WnGabor, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    var acc = 0.0;
    let tiles = wn_cell_tiles(a, cell);
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            wn_gabor_cell(p, wn_cell_key(a, tiles, cell, di, dj), f, di, dj, &acc);
        }
    }
    return acc * p.scale;
}
