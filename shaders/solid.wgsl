// ---------------------------------------------------------------------------------------------
// solid.wgsl: solid noise on Wang cubes (issue 17), the CPU's crates/wangnoise/src/tiling/cube.rs
// (cube mappings pcg, md5 and perm:N, the cube map), address3.rs (the 3D key scheme), the 3D
// noises of noise/perlin.rs (Perlin's improved noise with his 16 cube gradients, permutation
// hash), noise/better_gradient.rs (Kensler et al.'s 4x4x4 kernel sum), noise/worley3.rs
// (Worley's cells in 3D) and noise/gabor3.rs (Gabor noise in 3D). Needs hash.wgsl, tiling.wgsl,
// better_gradient.wgsl, gabor.wgsl and worley.wgsl before it and wn_table from a data module;
// the cube map's 3D-texture samplers are in solid_texture.wgsl.
// ---------------------------------------------------------------------------------------------

// The solid's addressing: K colors, the mapping's mixed seed, c cells per cube side, the zone
// bounds lo/hi of Wang3::new, what colors the faces (0 pcg, 1 md5, 2 the cube map, 3 perm:N),
// and for perm:N its N and the wn_table offset of its x-, y- and z-face tables (N words each,
// one after the other).
struct WnSolid {
    k: u32,
    seed: u32,
    c: i32,
    lo: i32,
    hi: i32,
    mapping: u32,
    n: u32,
    tp: u32,
}

const WN_SOLID_PCG: u32 = 0u;
const WN_SOLID_MD5: u32 = 1u;
const WN_SOLID_MAP: u32 = 2u;
const WN_SOLID_PERM: u32 = 3u;

// pcg4d of Jarzynski & Olano (2020).
fn wn_pcg4d(v_in: vec4<u32>) -> vec4<u32> {
    var v = v_in * 1664525u + vec4<u32>(1013904223u);
    v.x = v.x + v.y * v.w;
    v.y = v.y + v.z * v.x;
    v.z = v.z + v.x * v.y;
    v.w = v.w + v.y * v.z;
    v = v ^ (v >> vec4<u32>(16u));
    v.x = v.x + v.y * v.w;
    v.y = v.y + v.z * v.x;
    v.z = v.z + v.x * v.y;
    v.w = v.w + v.y * v.z;
    return v;
}

// Color of the face across `axis` at face line p[axis], beside cube p on the other axes.
fn wn_solid_face(s: WnSolid, axis: u32, p: vec3<i32>) -> u32 {
    if s.mapping == WN_SOLID_MAP {
        return wn_pair_at(wn_wrap(p[axis], s.k * s.k)).x;
    }
    if s.mapping == WN_SOLID_PERM {
        // Wei's lookup nested once more, first along `axis` (tiling/cube.rs).
        let t = s.tp + axis * s.n;
        let first = wn_table(t + wn_wrap(p[axis], s.n));
        let second = wn_table(t + (first + wn_wrap(p[(axis + 1u) % 3u], s.n)) % s.n);
        return wn_table(t + (second + wn_wrap(p[(axis + 2u) % 3u], s.n)) % s.n) % s.k;
    }
    let w = vec4<u32>(bitcast<vec3<u32>>(p), s.seed);
    var h: vec4<u32>;
    if s.mapping == WN_SOLID_PCG {
        h = wn_pcg4d(w);
    } else {
        h = wn_md5_words(w);
    }
    return wn_hash_color(h[axis], s.k);
}

// Map position of cube t: (P(W, E), P(N, S), P(F, B)).
fn wn_solid_cube_position(s: WnSolid, t: vec3<i32>) -> vec3<u32> {
    let side = s.k * s.k;
    if s.mapping == WN_SOLID_MAP {
        return vec3<u32>(wn_wrap(t.x, side), wn_wrap(t.y, side), wn_wrap(t.z, side));
    }
    var pos = vec3<u32>(0u);
    for (var a = 0u; a < 3u; a = a + 1u) {
        var q = t;
        q[a] = q[a] + 1;
        pos[a] = wn_pair_index(wn_solid_face(s, a, t), wn_solid_face(s, a, q));
    }
    return pos;
}

// The key of lattice point or cell i (address3.rs): per axis h c + l, h the cube's map position
// (inner), the face color on the two in-face axes (one zone axis), or 0 (cube edges, corners).
fn wn_solid_key(s: WnSolid, i: vec3<i32>) -> vec3<i32> {
    var at = vec3<i32>(0);
    var l = vec3<i32>(0);
    var zones = 0u;
    var za = 0u;
    for (var a = 0u; a < 3u; a = a + 1u) {
        let t = wn_floor_div(i[a], s.c);
        let r = i[a] - t * s.c;
        l[a] = r;
        at[a] = t;
        if r < s.lo {
            zones = zones + 1u;
            za = a;
        } else if r >= s.c - s.hi {
            at[a] = t + 1;
            zones = zones + 1u;
            za = a;
        }
    }
    var high = vec3<i32>(0);
    if zones == 0u {
        high = vec3<i32>(wn_solid_cube_position(s, at));
    } else if zones == 1u {
        high = vec3<i32>(i32(wn_solid_face(s, za, at)));
        high[za] = 0;
    }
    return high * s.c + l;
}

// Perlin's 2002 gradient rule as vectors (noise/perlin.rs GRADIENTS).
fn wn_grad3(i: u32) -> vec3<f32> {
    switch i {
        case 0u, 12u: { return vec3<f32>(1.0, 1.0, 0.0); }
        case 1u, 14u: { return vec3<f32>(-1.0, 1.0, 0.0); }
        case 2u: { return vec3<f32>(1.0, -1.0, 0.0); }
        case 3u: { return vec3<f32>(-1.0, -1.0, 0.0); }
        case 4u: { return vec3<f32>(1.0, 0.0, 1.0); }
        case 5u: { return vec3<f32>(-1.0, 0.0, 1.0); }
        case 6u: { return vec3<f32>(1.0, 0.0, -1.0); }
        case 7u: { return vec3<f32>(-1.0, 0.0, -1.0); }
        case 8u: { return vec3<f32>(0.0, 1.0, 1.0); }
        case 9u, 13u: { return vec3<f32>(0.0, -1.0, 1.0); }
        case 10u: { return vec3<f32>(0.0, 1.0, -1.0); }
        default: { return vec3<f32>(0.0, -1.0, -1.0); }
    }
}

// P[(P[(P[x] + y) & m] + z) & m] & 15, the table at wn_table offset p of mask + 1 entries.
fn wn_perm3_index(p: u32, mask: u32, key: vec3<i32>) -> u32 {
    let k = bitcast<vec3<u32>>(key);
    let a = wn_table(p + (k.x & mask));
    let b = wn_table(p + ((a + k.y) & mask));
    return wn_table(p + ((b + k.z) & mask)) & 15u;
}

fn wn_solid_corner(s: WnSolid, p: u32, mask: u32, cell: vec3<i32>, d: vec3<i32>, f: vec3<f32>) -> f32 {
    let g = wn_grad3(wn_perm3_index(p, mask, wn_solid_key(s, cell + d)));
    let q = f - vec3<f32>(d);
    // The CPU's order: (gx x + gy y) + gz z.
    return (g.x * q.x + g.y * q.y) + g.z * q.z;
}

fn wn_solid_fade(t: f32) -> f32 {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

fn wn_solid_lerp(t: f32, a: f32, b: f32) -> f32 {
    return a + t * (b - a);
}

// Improved Perlin noise of the Wang solid at offset f in lattice cell `cell` (eval3_real).
fn wn_solid_perlin(s: WnSolid, p: u32, mask: u32, cell: vec3<i32>, f: vec3<f32>) -> f32 {
    let u = wn_solid_fade(f.x);
    let v = wn_solid_fade(f.y);
    let w = wn_solid_fade(f.z);
    let n000 = wn_solid_corner(s, p, mask, cell, vec3<i32>(0, 0, 0), f);
    let n100 = wn_solid_corner(s, p, mask, cell, vec3<i32>(1, 0, 0), f);
    let n010 = wn_solid_corner(s, p, mask, cell, vec3<i32>(0, 1, 0), f);
    let n110 = wn_solid_corner(s, p, mask, cell, vec3<i32>(1, 1, 0), f);
    let n001 = wn_solid_corner(s, p, mask, cell, vec3<i32>(0, 0, 1), f);
    let n101 = wn_solid_corner(s, p, mask, cell, vec3<i32>(1, 0, 1), f);
    let n011 = wn_solid_corner(s, p, mask, cell, vec3<i32>(0, 1, 1), f);
    let n111 = wn_solid_corner(s, p, mask, cell, vec3<i32>(1, 1, 1), f);
    let z0 = wn_solid_lerp(v, wn_solid_lerp(u, n000, n100), wn_solid_lerp(u, n010, n110));
    let z1 = wn_solid_lerp(v, wn_solid_lerp(u, n001, n101), wn_solid_lerp(u, n011, n111));
    return wn_solid_lerp(w, z0, z1);
}

// A voxel centre as lattice cell and offset in it.
struct WnSolidPoint {
    cell: vec3<i32>,
    f: vec3<f32>,
}

// Voxel centre (x, y, z) split into cell and offset as the CPU's split_pixel: a voxel of the
// solid and the same voxel of its map cube get the same offsets.
fn wn_solid_split(cell_size: i32, voxel: vec3<i32>) -> WnSolidPoint {
    var q: WnSolidPoint;
    for (var a = 0u; a < 3u; a = a + 1u) {
        q.cell[a] = wn_floor_div(voxel[a], cell_size);
        q.f[a] = (f32(voxel[a] - q.cell[a] * cell_size) + 0.5) / f32(cell_size);
    }
    return q;
}

fn wn_solid_perlin_voxel(s: WnSolid, p: u32, mask: u32, cell_size: i32, voxel: vec3<i32>) -> f32 {
    let q = wn_solid_split(cell_size, voxel);
    return wn_solid_perlin(s, p, mask, q.cell, q.f);
}

// Better gradient noise in 3D (noise/better_gradient.rs): xor hash Px[x] ^ Py[y] ^ Pz[z] into
// 256 unit gradients, the radius-2 kernel over the 4x4x4 nearest lattice points, scaled by 0.5.
// Parameters: mask; px, py, pz: wn_table offsets of the three tables; grads: offset of the 256
// gradients (x, y, z as f32 bits).
struct WnSolidBetterGradient {
    mask: u32,
    px: u32,
    py: u32,
    pz: u32,
    grads: u32,
}

const WN_SOLID_BETTER_GRADIENT_SCALE: f32 = 0.5;

fn wn_solid_bg_gradient(n: WnSolidBetterGradient, key: vec3<i32>) -> vec3<f32> {
    let k = bitcast<vec3<u32>>(key) & vec3<u32>(n.mask);
    let h = wn_table(n.px + k.x) ^ wn_table(n.py + k.y) ^ wn_table(n.pz + k.z);
    let t = n.grads + 3u * (h & 255u);
    return vec3<f32>(bitcast<f32>(wn_table(t)), bitcast<f32>(wn_table(t + 1u)), bitcast<f32>(wn_table(t + 2u)));
}

fn wn_solid_better_gradient(n: WnSolidBetterGradient, s: WnSolid, cell: vec3<i32>, f: vec3<f32>) -> f32 {
    var acc = 0.0;
    for (var dk = -1; dk <= 2; dk++) {
        let dz = f.z - f32(dk);
        for (var dj = -1; dj <= 2; dj++) {
            let dy = f.y - f32(dj);
            for (var di = -1; di <= 2; di++) {
                let dx = f.x - f32(di);
                let d2 = dx * dx + dy * dy + dz * dz;
                if d2 < 4.0 {
                    let g = wn_solid_bg_gradient(n, wn_solid_key(s, cell + vec3<i32>(di, dj, dk)));
                    // The CPU's order: w ((gx dx + gy dy) + gz dz).
                    acc += wn_bg_kernel(d2) * (g.x * dx + g.y * dy + g.z * dz);
                }
            }
        }
    }
    return acc * WN_SOLID_BETTER_GRADIENT_SCALE;
}

// Folds the feature points of the cell at offset d (its points from pcg4d(key, seed)) into the
// four nearest and the nearest point's id.
fn wn_solid_worley_cell(
    w: WnWorley,
    s: WnSolid,
    cell: vec3<i32>,
    f: vec3<f32>,
    d: vec3<i32>,
    best: ptr<function, vec4<f32>>,
    id: ptr<function, f32>,
) {
    let key = wn_solid_key(s, cell + d);
    let h = wn_pcg4d(vec4<u32>(bitcast<vec3<u32>>(key), w.seed));
    let x = f - vec3<f32>(d);
    var state = h.x;
    let n = wn_worley_count(w, &state);
    for (var k = 0u; k < n; k++) {
        let px = wn_worley_unit(&state);
        let py = wn_worley_unit(&state);
        let pz = wn_worley_unit(&state);
        let q = x - vec3<f32>(px, py, pz);
        var dist: f32;
        if w.metric == 0u {
            dist = sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
        } else if w.metric == 1u {
            dist = abs(q.x) + abs(q.y) + abs(q.z);
        } else {
            dist = max(max(abs(q.x), abs(q.y)), abs(q.z));
        }
        wn_worley_insert(dist, h.y, k, best, id);
    }
}

// Worley noise in 3D (noise/worley3.rs) on the Wang solid: the point's own cell, then shell
// r = 1..=R (the cells r away, z, y, x ascending) while, from r = 2 on, the needed distance
// exceeds the shell's gap; distances start at R.
fn wn_solid_worley(w: WnWorley, s: WnSolid, cell: vec3<i32>, f: vec3<f32>) -> f32 {
    var best = vec4<f32>(f32(w.reach));
    var id = 0.0;
    wn_solid_worley_cell(w, s, cell, f, vec3<i32>(0), &best, &id);
    let nth = wn_worley_nth(w.output);
    let side = min(f, vec3<f32>(1.0) - f);
    let gap = min(side.x, min(side.y, side.z));
    for (var r = 1; r <= i32(w.reach); r++) {
        if r >= 2 && !(best[nth] > f32(r - 1) + gap - 0.0009765625) {
            break;
        }
        for (var dk = -r; dk <= r; dk++) {
            for (var dj = -r; dj <= r; dj++) {
                let step = select(2 * r, 1, abs(dk) == r || abs(dj) == r);
                for (var di = -r; di <= r; di += step) {
                    wn_solid_worley_cell(w, s, cell, f, vec3<i32>(di, dj, dk), &best, &id);
                }
            }
        }
    }
    return wn_worley_output(w.output, best, id);
}

// Gabor noise in 3D (noise/gabor3.rs): the 27 cells around the point, each cell's impulses from
// the reference's LCG seeded with pcg4d(key, offset).x (0 replaced by 1), gabor.wgsl's Poisson
// count, uniforms and wn_cos. Parameters: g_hi, g_lo: exp(-mean) as f64 bits; env = pi a^2 w^2;
// fx, fy, fz: the orientation frequency vector; freq_norm = 2 pi F0 w; isotropic (0/1);
// offset; scale = K / sigma (GaborNoise3::constants).
struct WnSolidGabor {
    g_hi: u32,
    g_lo: u32,
    env: f32,
    fx: f32,
    fy: f32,
    fz: f32,
    freq_norm: f32,
    isotropic: u32,
    offset: u32,
    scale: f32,
}

// Adds the impulses of the cell with this key at x (its cell units) to acc, one by one (the
// CPU's order of additions).
fn wn_solid_gabor_cell(p: WnSolidGabor, key: vec3<i32>, x: vec3<f32>, acc: ptr<function, f32>) {
    let g = vec2<u32>(p.g_hi, p.g_lo);
    var s = max(wn_pcg4d(vec4<u32>(bitcast<vec3<u32>>(key), p.offset)).x, 1u);
    let n = wn_gabor_count(g, &s);
    for (var q = 0u; q < n; q++) {
        var at = vec3<f32>(0.0);
        for (var a = 0u; a < 3u; a++) {
            s *= 3039177861u;
            at[a] = wn_unit_f32(s);
        }
        s *= 3039177861u;
        // (u * 2 - 1) exactly: (s - 2^31) / 2^31.
        let weight = f32(bitcast<i32>(s ^ 0x80000000u)) * 4.656612873077393e-10;
        var fr = vec3<f32>(p.fx, p.fy, p.fz);
        if p.isotropic != 0u {
            s *= 3039177861u;
            let z = f32(bitcast<i32>(s ^ 0x80000000u)) * 4.656612873077393e-10;
            s *= 3039177861u;
            let phi = wn_unit_f32(s) * 6.2831855;
            let r = sqrt(max(1.0 - z * z, 0.0));
            let m = p.freq_norm;
            fr = vec3<f32>(m * r * wn_cos(phi), m * r * wn_sin(phi), m * z);
        }
        let d = x - at;
        let d2 = d.x * d.x + d.y * d.y + d.z * d.z;
        if d2 < 1.0 {
            *acc += weight * exp(-p.env * d2) * wn_cos(fr.x * d.x + fr.y * d.y + fr.z * d.z);
        }
    }
}

// The 27 cells in the CPU's order: z, then y, then x ascending.
fn wn_solid_gabor(p: WnSolidGabor, s: WnSolid, cell: vec3<i32>, f: vec3<f32>) -> f32 {
    var acc = 0.0;
    for (var dk = -1; dk <= 1; dk++) {
        for (var dj = -1; dj <= 1; dj++) {
            for (var di = -1; di <= 1; di++) {
                let d = vec3<i32>(di, dj, dk);
                wn_solid_gabor_cell(p, wn_solid_key(s, cell + d), f - vec3<f32>(d), &acc);
            }
        }
    }
    return acc * p.scale;
}
