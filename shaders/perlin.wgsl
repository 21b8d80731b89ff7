// ---------------------------------------------------------------------------------------------
// perlin.wgsl: the Perlin family of crates/wangnoise/src/noise/perlin.rs, 2D (the z = 0 slice
// of the 3D noise): improved Perlin noise (Perlin 2002, permutation hash), Perlin noise with
// Kensler's xor hash, Olano's modified noise (Blum Blum Shub hash).
//
// A noise occupies words of the blob from offset `no`; word [0] is the noise kind, [1] the offset
// of its 2D gradient table (entry h's x and y components at 2h and 2h + 1, f32 bits: the
// isotropic or the cube set, docs/noises.md), [2] the gradient count n - 1 (n = 256 or 16):
//   0 perlin:     [3] mask (table size - 1)  [4] offset of the permutation table
//   1 perlin-xor: [3] mask  [4] [5] [6] offsets of the x, y, z tables
//   2 olano:      [3] modulus m  [4] offset (from the mixed seed, mod m)
// ---------------------------------------------------------------------------------------------

const WN_NOISE_PERLIN: u32 = 0u;
const WN_NOISE_PERLIN_XOR: u32 = 1u;
const WN_NOISE_OLANO: u32 = 2u;
const WN_NOISE_GABOR: u32 = 3u;
const WN_NOISE_WORLEY: u32 = 4u;
const WN_NOISE_BETTER_GRADIENT: u32 = 5u;

// Index into the gradient table of the lattice key (x, y, 0).
fn wn_gradient_index(no: u32, key: vec2<i32>) -> u32 {
    let kind = wn_u32(no);
    let gm = wn_u32(no + 2u);
    let x = bitcast<u32>(key.x);
    let y = bitcast<u32>(key.y);
    if kind == WN_NOISE_PERLIN {
        let m = wn_u32(no + 3u);
        let p = wn_u32(no + 4u);
        let a = wn_u32(p + (x & m));
        let b = wn_u32(p + ((a + y) & m));
        return wn_u32(p + (b & m)) & gm;
    }
    if kind == WN_NOISE_PERLIN_XOR {
        let m = wn_u32(no + 3u);
        let h = wn_u32(wn_u32(no + 4u) + (x & m)) ^ wn_u32(wn_u32(no + 5u) + (y & m)) ^ wn_u32(wn_u32(no + 6u));
        return h & gm;
    }
    // Olano: bbs(bbs(bbs(z + o) + y + o) + x + o), z = 0; the index from the top of the range,
    // n h / m (below 2^24: m < 2^16, n <= 256).
    let m = wn_u32(no + 3u);
    let o = wn_u32(no + 4u);
    let a = wn_bbs(o % m, m);
    let b = wn_bbs((a + wn_wrap(key.y, m) + o) % m, m);
    let h = wn_bbs((b + wn_wrap(key.x, m) + o) % m, m);
    return h * (gm + 1u) / m;
}

fn wn_gradient2(no: u32, key: vec2<i32>) -> vec2<f32> {
    let t = wn_u32(no + 1u) + 2u * wn_gradient_index(no, key);
    return vec2<f32>(wn_f32(t), wn_f32(t + 1u));
}

// Perlin's quintic fade 6t^5 - 15t^4 + 10t^3, in his operation order.
fn wn_fade(t: f32) -> f32 {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

fn wn_lerp(t: f32, a: f32, b: f32) -> f32 {
    return a + t * (b - a);
}

// Value at offset f inside lattice cell `cell`, under addressing a.
fn wn_perlin(no: u32, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let g00 = wn_gradient2(no, wn_key(a, cell.x, cell.y));
    let g10 = wn_gradient2(no, wn_key(a, cell.x + 1, cell.y));
    let g01 = wn_gradient2(no, wn_key(a, cell.x, cell.y + 1));
    let g11 = wn_gradient2(no, wn_key(a, cell.x + 1, cell.y + 1));
    let x = f.x;
    let y = f.y;
    let x1 = x - 1.0;
    let y1 = y - 1.0;
    let n00 = g00.x * x + g00.y * y;
    let n10 = g10.x * x1 + g10.y * y;
    let n01 = g01.x * x + g01.y * y1;
    let n11 = g11.x * x1 + g11.y * y1;
    let u = wn_fade(x);
    let v = wn_fade(y);
    return wn_lerp(v, wn_lerp(u, n00, n10), wn_lerp(u, n01, n11));
}
