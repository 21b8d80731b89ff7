// ---------------------------------------------------------------------------------------------
// tiling.wgsl: Wei's (2004) layout and the tile mappings of crates/wangnoise/src/tiling/.
//
// Parameters arrive as values (a specialised shader passes constants; the runner's hash kernel
// loads them from its blob, interpret.wgsl); tables are read through wn_table(i), defined by
// the data module (a bound texture, a constant array or the runner's storage buffer). A tile
// mapping is a WnMapping:
//   kind: 0 pcg, 1 md5, 2 perm:N, 3 bbs:OFFSET:MODULUS, 4 stochastic:WxH
//   k: K, colors per edge           seed: the mixed seed
//   a: perm: N | bbs: OFFSET (already reduced mod MODULUS) | stochastic: W
//   b: bbs: MODULUS | stochastic: H
//   tv, th: perm/stochastic: wn_table offsets of the vertical- and horizontal-edge tables
// The data module also defines the plane's own mapping: wn_plane_edge(tx, ty, axis),
// wn_plane_variant(tx, ty, v) and wn_plane_colors().
// ---------------------------------------------------------------------------------------------

struct WnMapping {
    kind: u32,
    k: u32,
    seed: u32,
    a: u32,
    b: u32,
    tv: u32,
    th: u32,
}

const WN_MAPPING_PCG: u32 = 0u;
const WN_MAPPING_MD5: u32 = 1u;
const WN_MAPPING_PERM: u32 = 2u;
const WN_MAPPING_BBS: u32 = 3u;
const WN_MAPPING_STOCHASTIC: u32 = 4u;

// Wei's index of the ordered color pair (a, b).
fn wn_pair_index(a: u32, b: u32) -> u32 {
    if a == 0u && b == 0u {
        return 0u;
    } else if a == b {
        return (a + 1u) * (a + 1u) - 2u;
    } else if a > b && b > 0u {
        return a * a + 2u * b - 1u;
    } else if a > b {
        return (a + 1u) * (a + 1u) - 1u;
    }
    return 2u * a + b * b;
}

// The pair at Wei index p (inverse of wn_pair_index).
fn wn_pair_at(p: u32) -> vec2<u32> {
    var s = u32(sqrt(f32(p)));
    if (s + 1u) * (s + 1u) <= p {
        s += 1u;
    } else if s * s > p {
        s -= 1u;
    }
    let r = p - s * s;
    if s == 0u {
        return vec2<u32>(0u, 0u);
    }
    if r % 2u == 0u && r < 2u * s {
        return vec2<u32>(r / 2u, s);
    }
    if r == 2u * s - 1u {
        return vec2<u32>(s, s);
    }
    if r == 2u * s {
        return vec2<u32>(s, 0u);
    }
    return vec2<u32>(s, (r + 1u) / 2u);
}

// A color from the high 16 bits of a 32-bit hash, by multiply-shift.
fn wn_hash_color(h: u32, k: u32) -> u32 {
    return ((h >> 16u) * k) >> 16u;
}

// Color of an edge of the plane under mapping m: axis 0 is v(tx, ty), the vertical edge at
// x = tx*S beside tile row ty; axis 1 is h(tx, ty), the horizontal edge at y = ty*S above tile
// column tx. One function per kind (a specialised shader calls its own; wn_edge dispatches).
fn wn_edge_pcg(m: WnMapping, tx: i32, ty: i32, axis: u32) -> u32 {
    let o = wn_pcg3d(vec3<u32>(bitcast<u32>(tx), bitcast<u32>(ty), m.seed));
    return wn_hash_color(select(o.x, o.y, axis == 1u), m.k);
}

fn wn_edge_md5(m: WnMapping, tx: i32, ty: i32, axis: u32) -> u32 {
    return wn_hash_color(wn_md5_words(vec4<u32>(bitcast<u32>(tx), bitcast<u32>(ty), axis, m.seed)).x, m.k);
}

fn wn_edge_perm(m: WnMapping, tx: i32, ty: i32, axis: u32) -> u32 {
    let n = m.a;
    if axis == 0u {
        let a = wn_table(m.tv + wn_wrap(tx, n));
        return wn_table(m.tv + (a + wn_wrap(ty, n)) % n) % m.k;
    }
    let a = wn_table(m.th + wn_wrap(ty, n));
    return wn_table(m.th + (a + wn_wrap(tx, n)) % n) % m.k;
}

fn wn_edge_bbs(m: WnMapping, tx: i32, ty: i32, axis: u32) -> u32 {
    let offset = m.a;
    let md = m.b;
    let x = (wn_wrap(tx, md) * 2u + axis + offset + m.seed % md) % md;
    let y = (wn_wrap(ty, md) + offset) % md;
    return wn_bbs((wn_bbs(x, md) + y) % md, md) % m.k;
}

fn wn_edge_stochastic(m: WnMapping, tx: i32, ty: i32, axis: u32) -> u32 {
    let i = wn_wrap(ty, m.b) * m.a + wn_wrap(tx, m.a);
    return wn_table(select(m.tv, m.th, axis == 1u) + i);
}

fn wn_edge(m: WnMapping, tx: i32, ty: i32, axis: u32) -> u32 {
    switch m.kind {
        case 0u: {
            return wn_edge_pcg(m, tx, ty, axis);
        }
        case 1u: {
            return wn_edge_md5(m, tx, ty, axis);
        }
        case 2u: {
            return wn_edge_perm(m, tx, ty, axis);
        }
        case 3u: {
            return wn_edge_bbs(m, tx, ty, axis);
        }
        default: {
            return wn_edge_stochastic(m, tx, ty, axis);
        }
    }
}

// Which of `v` tile variants mapping m lays at tile (tx, ty) (TileMapping::variant): md5's word
// for axis 2, otherwise pcg3d's third output at the tile position (modulo the mapping's period
// where it has one: perm N x N, bbs M (M/2 for even M) x M, stochastic W x H); 0 for one. (A
// specialised shader calls the one of the two its mapping needs, or none: md5 alone costs
// SwiftShader a second of compiling.)
fn wn_variant(m: WnMapping, tx: i32, ty: i32, v: u32) -> u32 {
    if v <= 1u {
        return 0u;
    }
    if m.kind == WN_MAPPING_MD5 {
        return wn_variant_md5(m, tx, ty, v);
    }
    return wn_variant_pcg(m, tx, ty, v);
}

fn wn_variant_md5(m: WnMapping, tx: i32, ty: i32, v: u32) -> u32 {
    return wn_hash_color(wn_md5_words(vec4<u32>(bitcast<u32>(tx), bitcast<u32>(ty), 2u, m.seed)).x, v);
}

fn wn_variant_pcg(m: WnMapping, tx: i32, ty: i32, v: u32) -> u32 {
    var x = bitcast<u32>(tx);
    var y = bitcast<u32>(ty);
    switch m.kind {
        case 2u: {
            x = wn_wrap(tx, m.a);
            y = wn_wrap(ty, m.a);
        }
        case 3u: {
            x = wn_wrap(tx, select(m.b / 2u, m.b, m.b % 2u == 1u));
            y = wn_wrap(ty, m.b);
        }
        case 4u: {
            x = wn_wrap(tx, m.a);
            y = wn_wrap(ty, m.b);
        }
        default: {}
    }
    return wn_hash_color(wn_pcg3d(vec3<u32>(x, y, m.seed)).z, v);
}

// The tile laid at (tx, ty) of the plane: its colors (W, E, N, S).
fn wn_plane_tile_at(tx: i32, ty: i32) -> vec4<u32> {
    return vec4<u32>(wn_plane_edge(tx, ty, 0u), wn_plane_edge(tx + 1, ty, 0u), wn_plane_edge(tx, ty, 1u), wn_plane_edge(tx, ty + 1, 1u));
}

// Map position (column, row) of a tile in Wei's layout.
fn wn_tile_position(t: vec4<u32>) -> vec2<u32> {
    return vec2<u32>(wn_pair_index(t.x, t.y), wn_pair_index(t.z, t.w));
}
