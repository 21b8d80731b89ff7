// ---------------------------------------------------------------------------------------------
// interpret.wgsl: the runner's data module (crates/wangnoise-gpu). One compiled pipeline
// serves every noise, seed and mapping: every parameter is read at run time from the
// parameter blob (wn_u32, a storage buffer: data_storage.wgsl), written by
// crates/wangnoise-shaders/src/blob.rs. Exports do not use it: `wangnoise shader` writes a
// specialised data module instead (crates/wangnoise-shaders/src/specialise.rs), with every
// parameter a constant and the noise, tile mapping and octaves chosen at generation time.
//
// Blob header:  [0] offset of the field   [1] offset of the tile mapping
//               [2] K, colors per edge   [3] S, tile size in pixels
//               [4 ..] the tables (wn_table(i) is word 4 + i)
// Tile mapping: the 7 fields of WnMapping (tiling.wgsl), in order, then the plane's tiling
//               (wn_plane_layout): the 8 fields of a WnAddr (address.wgsl) of kind Wang plane.
// Field:        [0] L, number of layers (octaves)  [1] mode: 0 none, 1 fBm, 2 turbulence
//               [2] norm (f32)  [3 .. 3 + L] offsets of the layers
// Layer:        [0] cell size w in pixels  [1] amp (f32)  [2 .. 10] the 8 fields of WnAddr
//               [10] the noise kind (WN_NOISE_*)  [11 ..] the fields of its parameter struct
// ---------------------------------------------------------------------------------------------

const WN_TABLE_BASE: u32 = 4u;

fn wn_f32(i: u32) -> f32 {
    return bitcast<f32>(wn_u32(i));
}

fn wn_table(i: u32) -> u32 {
    return wn_u32(WN_TABLE_BASE + i);
}

fn wn_mapping_load(o: u32) -> WnMapping {
    return WnMapping(wn_u32(o), wn_u32(o + 1u), wn_u32(o + 2u), wn_u32(o + 3u), wn_u32(o + 4u), wn_u32(o + 5u), wn_u32(o + 6u));
}

fn wn_plane_edge(tx: i32, ty: i32, axis: u32) -> u32 {
    return wn_edge(wn_mapping_load(wn_u32(1u)), tx, ty, axis);
}

fn wn_plane_variant(tx: i32, ty: i32, v: u32) -> u32 {
    return wn_variant(wn_mapping_load(wn_u32(1u)), tx, ty, v);
}

fn wn_plane_colors() -> u32 {
    return wn_u32(2u);
}

fn wn_addr_load(o: u32) -> WnAddr {
    return WnAddr(wn_u32(o), wn_u32(o + 1u), i32(wn_u32(o + 2u)), i32(wn_u32(o + 3u)), wn_u32(o + 4u), wn_u32(o + 5u), wn_u32(o + 6u), wn_u32(o + 7u));
}

fn wn_plane_layout() -> WnAddr {
    return wn_addr_load(wn_u32(1u) + 7u);
}

fn wn_plane_map_tile(tx: i32, ty: i32) -> vec2<u32> {
    return wn_addr_map_tile(wn_plane_layout(), tx, ty);
}

// Value of the noise at `no` (its kind, then its fields) at offset f inside cell `cell`.
fn wn_noise_eval(no: u32, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let o = no + 1u;
    switch wn_u32(no) {
        case 0u: {
            return wn_perlin_perm(WnPermHash(wn_u32(o), wn_u32(o + 1u), wn_u32(o + 2u), wn_u32(o + 3u)), a, cell, f);
        }
        case 1u: {
            return wn_perlin_xor(WnXorHash(wn_u32(o), wn_u32(o + 1u), wn_u32(o + 2u), wn_u32(o + 3u), wn_u32(o + 4u), wn_u32(o + 5u)), a, cell, f);
        }
        case 2u: {
            return wn_olano(WnBbsHash(wn_u32(o), wn_u32(o + 1u), wn_u32(o + 2u), wn_u32(o + 3u)), a, cell, f);
        }
        case 3u: {
            return wn_gabor(WnGabor(wn_u32(o), wn_u32(o + 1u), wn_f32(o + 2u), wn_f32(o + 3u), wn_f32(o + 4u), wn_f32(o + 5u), wn_u32(o + 6u), wn_u32(o + 7u), wn_f32(o + 8u)), a, cell, f);
        }
        case 4u: {
            return wn_worley(WnWorley(wn_f32(o), wn_u32(o + 1u), wn_u32(o + 2u), wn_u32(o + 3u), wn_u32(o + 4u), wn_u32(o + 5u), wn_u32(o + 6u)), a, cell, f);
        }
        case 6u: {
            return wn_perlin_hash(WnArithHash(wn_u32(o)), a, cell, f);
        }
        default: {
            return wn_better_gradient(WnBetterGradient(wn_u32(o), wn_u32(o + 1u), wn_u32(o + 2u), wn_u32(o + 3u)), a, cell, f);
        }
    }
}

// The field at `fo` at plane pixel coordinates p (pixel centres at +0.5).
fn wn_field_at(fo: u32, p: vec2<f32>) -> f32 {
    let layers = wn_u32(fo);
    let mode = wn_u32(fo + 1u);
    var acc = 0.0;
    for (var l = 0u; l < layers; l++) {
        let lo = wn_u32(fo + 3u + l);
        let c = wn_pos_at(p, wn_u32(lo));
        acc += wn_f32(lo + 1u) * wn_shape(mode, wn_noise_eval(lo + 10u, wn_addr_load(lo + 2u), c.cell, c.f));
    }
    return acc * wn_f32(fo + 2u);
}

// The field at `fo` at the centre of plane pixel px: what the CPU's maps and planes hold.
fn wn_field_pixel(fo: u32, px: vec2<i32>) -> f32 {
    let layers = wn_u32(fo);
    let mode = wn_u32(fo + 1u);
    var acc = 0.0;
    for (var l = 0u; l < layers; l++) {
        let lo = wn_u32(fo + 3u + l);
        let c = wn_pos_pixel(px, wn_u32(lo));
        acc += wn_f32(lo + 1u) * wn_shape(mode, wn_noise_eval(lo + 10u, wn_addr_load(lo + 2u), c.cell, c.f));
    }
    return acc * wn_f32(fo + 2u);
}

// The blob's field at plane pixel coordinates p.
fn wn_noise(p: vec2<f32>) -> f32 {
    return wn_field_at(wn_u32(0u), p);
}

// The blob's field at the centre of plane pixel px.
fn wn_noise_pixel(px: vec2<i32>) -> f32 {
    return wn_field_pixel(wn_u32(0u), px);
}
