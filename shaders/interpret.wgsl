// ---------------------------------------------------------------------------------------------
// interpret.wgsl: the data module of the runner's hash kernel (crates/wangnoise-gpu,
// kernels_hash.wgsl): the tables, the tile mapping, the plane's tiling and the layers'
// addressing read at run time from the parameter blob (wn_u32, a storage buffer:
// data_storage.wgsl) written by crates/wangnoise-shaders/src/blob.rs, so that one pipeline
// tests every mapping and addressing. Fields run on specialised data modules
// (crates/wangnoise-shaders/src/specialise.rs, what `wangnoise shader` exports): an interpreter
// of the noises here, which inlined every noise into each kernel, took lavapipe minutes to
// compile (docs/PERFORMANCE.md, "Build and test times").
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
