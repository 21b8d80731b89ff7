// ---------------------------------------------------------------------------------------------
// perlin.wgsl: the Perlin family of crates/wangnoise/src/noise/perlin.rs, 2D (the z = 0 slice
// of the 3D noise): improved Perlin noise (Perlin 2002, permutation hash), Perlin noise with
// Kensler's xor hash, Olano's modified noise (Blum Blum Shub hash).
//
// Each hash is a struct of values (a specialised shader passes constants; interpret.wgsl loads
// them from the runner's blob); tables are read through wn_table. Common fields: grads, the
// wn_table offset of the 2D gradient table (entry h's x and y components at 2h and 2h + 1, f32
// bits: the isotropic or the cube set, docs/noises.md), and gm, the gradient count n - 1
// (n = 256 or 16).
//   perlin (kind 0):     mask (table size - 1), p: offset of the permutation table
//   perlin-xor (kind 1): mask, px, py, pz: offsets of the x, y, z tables
//   olano (kind 2):      m, the modulus; o, the offset (from the mixed seed, mod m)
//   perlin-hash (kind 6): seed, the mixed seed; no table: the hash is arithmetic and the 16
//                        gradients are built from four literals (wn_hash_gradient)
// ---------------------------------------------------------------------------------------------

const WN_NOISE_PERLIN: u32 = 0u;
const WN_NOISE_PERLIN_XOR: u32 = 1u;
const WN_NOISE_OLANO: u32 = 2u;
const WN_NOISE_GABOR: u32 = 3u;
const WN_NOISE_WORLEY: u32 = 4u;
const WN_NOISE_BETTER_GRADIENT: u32 = 5u;
const WN_NOISE_PERLIN_HASH: u32 = 6u;

struct WnPermHash {
    grads: u32,
    gm: u32,
    mask: u32,
    p: u32,
}

struct WnXorHash {
    grads: u32,
    gm: u32,
    mask: u32,
    px: u32,
    py: u32,
    pz: u32,
}

struct WnArithHash {
    seed: u32,
}

struct WnBbsHash {
    grads: u32,
    gm: u32,
    m: u32,
    o: u32,
}

// Index into the gradient table of the lattice key (x, y, 0), per hash.
fn wn_index_perm(h: WnPermHash, key: vec2<i32>) -> u32 {
    let a = wn_table(h.p + (bitcast<u32>(key.x) & h.mask));
    let b = wn_table(h.p + ((a + bitcast<u32>(key.y)) & h.mask));
    return wn_table(h.p + (b & h.mask)) & h.gm;
}

fn wn_index_xor(h: WnXorHash, key: vec2<i32>) -> u32 {
    let x = wn_table(h.px + (bitcast<u32>(key.x) & h.mask));
    let y = wn_table(h.py + (bitcast<u32>(key.y) & h.mask));
    return (x ^ y ^ wn_table(h.pz)) & h.gm;
}

// Olano: bbs(bbs(bbs(z + o) + y + o) + x + o), z = 0; the index from the top of the range,
// n h / m (below 2^24: m < 2^16, n <= 256).
fn wn_index_bbs(h: WnBbsHash, key: vec2<i32>) -> u32 {
    let m = h.m;
    let a = wn_bbs(h.o % m, m);
    let b = wn_bbs((a + wn_wrap(key.y, m) + h.o) % m, m);
    let c = wn_bbs((b + wn_wrap(key.x, m) + h.o) % m, m);
    return c * (h.gm + 1u) / m;
}

// perlin-hash: lattice_hash of crates/wangnoise/src/hash.rs at (x, y, 0): each coordinate
// times an odd constant, xor the seed, then MurmurHash3's finalizer.
fn wn_lattice_hash(key: vec2<i32>, seed: u32) -> u32 {
    var h = (bitcast<u32>(key.x) * 0x8da6b343u) ^ (bitcast<u32>(key.y) * 0xd8163841u) ^ seed;
    h ^= h >> 16u;
    h *= 0x85ebca6bu;
    h ^= h >> 13u;
    h *= 0xc2b2ae35u;
    return h ^ (h >> 16u);
}

// perlin-hash's gradient of hash h, as hash_gradient of perlin.rs builds it from its top 4
// bits k: bit 0 picks the first-octant direction (pi / 16 or 3 pi / 16; the four literals are
// HASH_GRADIENT_COS), bit 1 swaps x and y, bits 2 and 3 flip the signs of x and y. Selects and
// a sign-bit xor only: a dynamically indexed vector cost SwiftShader more than the hash.
fn wn_hash_gradient(h: u32) -> vec2<f32> {
    let k = h >> 28u;
    let odd = (k & 1u) != 0u;
    let a = select(1.3870399, 1.17587554, odd);
    let b = select(0.27589938, 0.785694957, odd);
    let swap = (k & 2u) != 0u;
    let g = vec2<f32>(select(a, b, swap), select(b, a, swap));
    return bitcast<vec2<f32>>(bitcast<vec2<u32>>(g) ^ vec2<u32>((k & 4u) << 29u, (k & 8u) << 28u));
}

fn wn_gradient_at(grads: u32, index: u32) -> vec2<f32> {
    let t = grads + 2u * index;
    return vec2<f32>(bitcast<f32>(wn_table(t)), bitcast<f32>(wn_table(t + 1u)));
}

// Perlin's quintic fade 6t^5 - 15t^4 + 10t^3, in his operation order.
fn wn_fade(t: f32) -> f32 {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

fn wn_lerp(t: f32, a: f32, b: f32) -> f32 {
    return a + t * (b - a);
}

// Value at offset f inside a lattice cell from the gradients at its corners (00, 10, 01, 11).
fn wn_perlin_mix(g00: vec2<f32>, g10: vec2<f32>, g01: vec2<f32>, g11: vec2<f32>, f: vec2<f32>) -> f32 {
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

// Value at offset f inside lattice cell `cell`, under addressing a, one function per hash.
fn wn_perlin_perm(h: WnPermHash, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let k = wn_corner_keys(a, cell);
    return wn_perlin_mix(
        wn_gradient_at(h.grads, wn_index_perm(h, k[0])),
        wn_gradient_at(h.grads, wn_index_perm(h, k[1])),
        wn_gradient_at(h.grads, wn_index_perm(h, k[2])),
        wn_gradient_at(h.grads, wn_index_perm(h, k[3])),
        f,
    );
}

fn wn_perlin_xor(h: WnXorHash, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let k = wn_corner_keys(a, cell);
    return wn_perlin_mix(
        wn_gradient_at(h.grads, wn_index_xor(h, k[0])),
        wn_gradient_at(h.grads, wn_index_xor(h, k[1])),
        wn_gradient_at(h.grads, wn_index_xor(h, k[2])),
        wn_gradient_at(h.grads, wn_index_xor(h, k[3])),
        f,
    );
}

fn wn_olano(h: WnBbsHash, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let k = wn_corner_keys(a, cell);
    return wn_perlin_mix(
        wn_gradient_at(h.grads, wn_index_bbs(h, k[0])),
        wn_gradient_at(h.grads, wn_index_bbs(h, k[1])),
        wn_gradient_at(h.grads, wn_index_bbs(h, k[2])),
        wn_gradient_at(h.grads, wn_index_bbs(h, k[3])),
        f,
    );
}

fn wn_perlin_hash(h: WnArithHash, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let k = wn_corner_keys(a, cell);
    return wn_perlin_mix(
        wn_hash_gradient(wn_lattice_hash(k[0], h.seed)),
        wn_hash_gradient(wn_lattice_hash(k[1], h.seed)),
        wn_hash_gradient(wn_lattice_hash(k[2], h.seed)),
        wn_hash_gradient(wn_lattice_hash(k[3], h.seed)),
        f,
    );
}
