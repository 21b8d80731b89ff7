// ---------------------------------------------------------------------------------------------
// tiling.wgsl: Wei's (2004) layout and the tile mappings of crates/wangnoise/src/tiling/.
//
// Parameters are read from the parameter blob through wn_u32(i) (defined by the data module:
// a storage buffer in the runner, a constant array in an exported include). A tile mapping
// occupies 7 words at offset `mo`:
//   [0] kind: 0 pcg, 1 md5, 2 perm:N, 3 bbs:OFFSET:MODULUS, 4 stochastic:WxH
//   [1] K, colours per edge          [2] seed
//   [3] perm: N | bbs: OFFSET (already reduced mod MODULUS) | stochastic: W
//   [4] bbs: MODULUS | stochastic: H
//   [5] perm/stochastic: blob offset of the vertical-edge table (N or W*H words)
//   [6] perm/stochastic: blob offset of the horizontal-edge table
// ---------------------------------------------------------------------------------------------

const WN_MAPPING_PCG: u32 = 0u;
const WN_MAPPING_MD5: u32 = 1u;
const WN_MAPPING_PERM: u32 = 2u;
const WN_MAPPING_BBS: u32 = 3u;
const WN_MAPPING_STOCHASTIC: u32 = 4u;

fn wn_f32(i: u32) -> f32 {
    return bitcast<f32>(wn_u32(i));
}

// Wei's index of the ordered colour pair (a, b).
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

// A colour from the high 16 bits of a 32-bit hash, by multiply-shift.
fn wn_hash_colour(h: u32, k: u32) -> u32 {
    return ((h >> 16u) * k) >> 16u;
}

// Colour of an edge of the plane under the mapping at `mo`: axis 0 is v(tx, ty), the vertical
// edge at x = tx*S beside tile row ty; axis 1 is h(tx, ty), the horizontal edge at y = ty*S
// above tile column tx.
fn wn_edge(mo: u32, tx: i32, ty: i32, axis: u32) -> u32 {
    let kind = wn_u32(mo);
    let k = wn_u32(mo + 1u);
    let seed = wn_u32(mo + 2u);
    let ux = bitcast<u32>(tx);
    let uy = bitcast<u32>(ty);
    switch kind {
        case 0u: {
            let o = wn_pcg3d(vec3<u32>(ux, uy, seed));
            return wn_hash_colour(select(o.x, o.y, axis == 1u), k);
        }
        case 1u: {
            return wn_hash_colour(wn_md5_words(vec4<u32>(ux, uy, axis, seed)).x, k);
        }
        case 2u: {
            let n = wn_u32(mo + 3u);
            if axis == 0u {
                let vo = wn_u32(mo + 5u);
                let a = wn_u32(vo + wn_wrap(tx, n));
                return wn_u32(vo + (a + wn_wrap(ty, n)) % n) % k;
            }
            let ho = wn_u32(mo + 6u);
            let a = wn_u32(ho + wn_wrap(ty, n));
            return wn_u32(ho + (a + wn_wrap(tx, n)) % n) % k;
        }
        case 3u: {
            let offset = wn_u32(mo + 3u);
            let m = wn_u32(mo + 4u);
            let x = (wn_wrap(tx, m) * 2u + axis + offset + seed % m) % m;
            let y = (wn_wrap(ty, m) + offset) % m;
            return wn_bbs((wn_bbs(x, m) + y) % m, m) % k;
        }
        default: {
            let w = wn_u32(mo + 3u);
            let h = wn_u32(mo + 4u);
            let i = wn_wrap(ty, h) * w + wn_wrap(tx, w);
            return wn_u32(wn_u32(mo + 5u + axis) + i);
        }
    }
}

// The tile laid at (tx, ty): its colours (W, E, N, S).
fn wn_tile(mo: u32, tx: i32, ty: i32) -> vec4<u32> {
    return vec4<u32>(wn_edge(mo, tx, ty, 0u), wn_edge(mo, tx + 1, ty, 0u), wn_edge(mo, tx, ty, 1u), wn_edge(mo, tx, ty + 1, 1u));
}

// Map position (column, row) of a tile in Wei's layout.
fn wn_tile_position(t: vec4<u32>) -> vec2<u32> {
    return vec2<u32>(wn_pair_index(t.x, t.y), wn_pair_index(t.z, t.w));
}
