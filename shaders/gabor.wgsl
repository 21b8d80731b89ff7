// ---------------------------------------------------------------------------------------------
// gabor.wgsl: Gabor noise (Lagae et al. 2009) of crates/wangnoise/src/noise/gabor.rs. Cells of
// the kernel radius; a point reads its cell and the 8 around it. Each cell's impulses come
// from the reference's generator seeded with morton(key) + offset (0 replaced by 1), the LCG
// x *= 3039177861 mod 2^32, a Poisson count by Knuth's product method (in exact f64, see
// hash.wgsl), then per impulse position, weight and (isotropic) orientation.
//
// Noise words: [0] 3  [1] [2] exp(-mean) as f64 bits (high, low)  [3] env = pi a^2 w^2 (f32)
//   [4] [5] orientation frequency vector (f32)  [6] 2 pi F0 w (f32)  [7] isotropic (0/1)
//   [8] offset (a hash of the seed)  [9] scale K / sigma (f32)
// ---------------------------------------------------------------------------------------------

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

// A uniform number x / 2^32 rounded to f32, as the CPU's (x as f64 / 2^32) as f32.
fn wn_unit_f32(x: u32) -> f32 {
    return f32(x) * 2.3283064365386963e-10;
}

// The 3x3 neighbours in the CPU's order: rows dj = -1, 0, 1, columns di = -1, 0, 1.
fn wn_gabor(no: u32, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let g = vec2<u32>(wn_u32(no + 1u), wn_u32(no + 2u));
    let env = wn_f32(no + 3u);
    let freq = vec2<f32>(wn_f32(no + 4u), wn_f32(no + 5u));
    let freq_norm = wn_f32(no + 6u);
    let isotropic = wn_u32(no + 7u) != 0u;
    let offset = wn_u32(no + 8u);
    let scale = wn_f32(no + 9u);
    var acc = 0.0;
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            let key = wn_key(a, cell.x + di, cell.y + dj);
            let x = f.x - f32(di);
            let y = f.y - f32(dj);
            var s = wn_morton(bitcast<u32>(key.x), bitcast<u32>(key.y)) + offset;
            if s == 0u {
                s = 1u;
            }
            // Knuth: n = number of factors before the product falls to exp(-mean) or below.
            s *= 3039177861u;
            var t = wn_f64_unit(s);
            var n = 0u;
            while wn_f64_gt(t, g) && n < 4096u {
                n += 1u;
                s *= 3039177861u;
                t = wn_f64_mul(t, wn_f64_unit(s));
            }
            for (var q = 0u; q < n; q++) {
                s *= 3039177861u;
                let ix = wn_unit_f32(s);
                s *= 3039177861u;
                let iy = wn_unit_f32(s);
                s *= 3039177861u;
                // (u * 2 - 1) exactly: (s - 2^31) / 2^31.
                let weight = f32(bitcast<i32>(s ^ 0x80000000u)) * 4.656612873077393e-10;
                var fr = freq;
                if isotropic {
                    s *= 3039177861u;
                    let w = wn_unit_f32(s) * 6.283185307179586;
                    fr = vec2<f32>(freq_norm * cos(w), freq_norm * sin(w));
                }
                let dx = x - ix;
                let dy = y - iy;
                let d2 = dx * dx + dy * dy;
                if d2 < 1.0 {
                    acc += weight * exp(-env * d2) * cos(fr.x * dx + fr.y * dy);
                }
            }
        }
    }
    return acc * scale;
}
