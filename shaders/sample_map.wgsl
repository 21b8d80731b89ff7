// ---------------------------------------------------------------------------------------------
// sample_map.wgsl: reading a Wang map through the tile mapping (paper §4-§5, Wei 2004).
//
// Plane uv is measured in map widths: the plain texture sampled at uv repeats every 1.0, the
// Wang plane at the same uv shows tiles of the same size in a non-periodic arrangement. Plane
// uv -> tile (tx, ty) = floor(uv K^2) -> edge colours from the mapping -> Wei position
// (col, row) -> map uv = ((col, row) + fract(uv K^2)) / K^2. The map uv is the plane uv plus
// a piecewise constant offset, so its true derivatives equal the plane uv's: sampling with
// those (textureSampleGrad) lets mip selection and anisotropic filtering see the footprint,
// not the jump at tile borders. (With plane coordinates in other units, scale the derivatives
// by the same factor as the coordinates.)
// ---------------------------------------------------------------------------------------------

// Map uv of plane uv under the tile mapping at `mo` with K colours.
fn wn_map_uv_with(mo: u32, k: u32, uv: vec2<f32>) -> vec2<f32> {
    let side = f32(k * k);
    let t = uv * side;
    let tile = floor(t);
    let local = t - tile;
    let pos = wn_tile_position(wn_tile(mo, i32(tile.x), i32(tile.y)));
    return (vec2<f32>(pos) + local) / side;
}

// Map uv of plane uv under the baked mapping.
fn wn_map_uv(uv: vec2<f32>) -> vec2<f32> {
    return wn_map_uv_with(wn_u32(1u), wn_u32(2u), uv);
}

// The tile (W, E, N, S) at tile coordinates (tx, ty) of the plane under the baked mapping.
fn wn_plane_tile(t: vec2<i32>) -> vec4<u32> {
    return wn_tile(wn_u32(1u), t.x, t.y);
}
