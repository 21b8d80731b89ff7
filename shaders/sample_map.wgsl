// ---------------------------------------------------------------------------------------------
// sample_map.wgsl: reading a Wang map through the tile mapping (paper §4-§5, Wei 2004).
//
// Plane uv is measured in map heights (the map's widths without tile variants): the plain
// texture sampled at uv repeats every 1.0, the Wang plane at the same uv shows tiles of the
// same size in a non-periodic arrangement. Plane uv -> tile (tx, ty) = floor(uv K^2) -> the
// tile's colors from the mapping (edge tiles: its edges, Wei's layout; corner tiles: its four
// vertices, the corner layout: the data module's wn_plane_map_tile, in the variant's copy) ->
// map position (col, row) -> map uv = ((col, row) + fract(uv K^2)) / K^2. The map uv is the
// plane uv plus a piecewise constant offset, so its true derivatives equal the plane uv's:
// sampling with those (textureSampleGrad) lets mip selection and anisotropic filtering see the
// footprint, not the jump at tile borders. (With plane coordinates in other units, scale the
// derivatives by the same factor as the coordinates.) With V tile variants the map is V copies
// of the layout side by side, V times as wide as high, so map uv.x and its derivatives
// (wn_map_grad) are divided by V.
// ---------------------------------------------------------------------------------------------

// Map uv of plane uv under the plane's tile mapping.
fn wn_map_uv(uv: vec2<f32>) -> vec2<f32> {
    let a = wn_plane_layout();
    let side = f32(a.k * a.k);
    let t = uv * side;
    let tile = floor(t);
    let local = t - tile;
    let pos = wn_plane_map_tile(i32(tile.x), i32(tile.y));
    return (vec2<f32>(pos) + local) / vec2<f32>(side * f32(a.v), side);
}

// ---- Many taps near one point: four tiles mapped once. --------------------------------------
// A filter that reads several taps around one point (a blur, a normal from heights, a small
// convolution) reads within a few texels of it. wn_tile_block maps the 2x2 tiles around the
// tile corner nearest to its uv once; wn_block_map_uv gives the map uv of any tap within half a
// tile of that uv (|tap - uv| < 1 / (2 K^2) map heights on each axis) with selects alone: no
// branch, no hash, and the same arithmetic as wn_map_uv, so the same bits. A tap farther away
// reads one of the four tiles instead of its own: not the Wang plane.

// The block's top-left tile (in tiles) and each of its tiles' map positions (in tiles).
struct WnTileBlock {
    tile: vec2<f32>,
    p00: vec2<f32>,
    p10: vec2<f32>,
    p01: vec2<f32>,
    p11: vec2<f32>,
}

fn wn_tile_position_at(tile: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(wn_plane_map_tile(i32(tile.x), i32(tile.y)));
}

// The block of taps near plane uv `uv`.
fn wn_tile_block(uv: vec2<f32>) -> WnTileBlock {
    let a = wn_plane_layout();
    let b = floor(uv * f32(a.k * a.k) + 0.5) - 1.0;
    let x = vec2<f32>(1.0, 0.0);
    let y = vec2<f32>(0.0, 1.0);
    return WnTileBlock(b, wn_tile_position_at(b), wn_tile_position_at(b + x), wn_tile_position_at(b + y), wn_tile_position_at(b + x + y));
}

// Map uv of plane uv `uv` (wn_map_uv) for a tap within half a tile of the block's uv.
fn wn_block_map_uv(b: WnTileBlock, uv: vec2<f32>) -> vec2<f32> {
    let a = wn_plane_layout();
    let side = f32(a.k * a.k);
    let t = uv * side;
    let tile = floor(t);
    let local = t - tile;
    let right = tile.x > b.tile.x;
    let pos = select(select(b.p00, b.p10, right), select(b.p01, b.p11, right), tile.y > b.tile.y);
    return (pos + local) / vec2<f32>(side * f32(a.v), side);
}

// Map-uv derivatives of plane-uv derivatives `d` (equal without tile variants).
fn wn_map_grad(d: vec2<f32>) -> vec2<f32> {
    return d / vec2<f32>(f32(wn_plane_layout().v), 1.0);
}

// The colors of the tile at tile coordinates (tx, ty) of the plane: edge tiles (W, E, N, S),
// corner tiles (NW, NE, SW, SE).
fn wn_plane_tile(t: vec2<i32>) -> vec4<u32> {
    // wn:if corner-tiles
    if wn_plane_layout().corner != 0u {
        let x1 = t.x + 1;
        let y1 = t.y + 1;
        return vec4<u32>(wn_plane_edge(t.x, t.y, 0u), wn_plane_edge(x1, t.y, 0u), wn_plane_edge(t.x, y1, 0u), wn_plane_edge(x1, y1, 0u));
    }
    // wn:end
    return wn_plane_tile_at(t.x, t.y);
}

// ---- Mip chains (docs/design.md, "Mip chains"): the tile-aware sampler's helpers. ----------
// Level l of a chain is a Wang map of tiles of S / 2^l texels; a filter must read each texel
// of the *plane* through the mapping (the map's neighbour across a border shares only the edge
// color). These two functions carry the arithmetic; each language's texture functions around
// them only load texels (WGSL: sample_texture.wgsl; others: the exported include).

// Map texel, in a level of `side` texels high (K^2 tiles; V K^2 tiles wide with V tile
// variants, the copy picked by wn_plane_map_tile), of plane texel `p` of that level under the
// baked mapping.
fn wn_level_texel(side: i32, p: vec2<i32>) -> vec2<i32> {
    let k = i32(wn_plane_colors());
    let s = side / (k * k);
    let q = p / s;
    // Floor division: one less where the truncated remainder is negative.
    let t = q - vec2<i32>((p - q * s) < vec2<i32>(0));
    let pos = vec2<i32>(wn_plane_map_tile(t.x, t.y));
    return pos * s + (p - t * s);
}

// The footprint of a sample whose plane uv has screen derivatives `ddx`, `ddy`, on a chain of
// `side0` texels high at level 0 (plane uv is in map heights): (taps, level of detail, major axis in uv). n = min(ceil(major /
// minor - 0.01), 16) taps along the major axis at lod = log2(major / n) (texels of level 0).
fn wn_footprint(ddx: vec2<f32>, ddy: vec2<f32>, side0: f32) -> vec4<f32> {
    let dx = ddx * side0;
    let dy = ddy * side0;
    let lx = sqrt(dx.x * dx.x + dx.y * dx.y);
    let ly = sqrt(dy.x * dy.x + dy.y * dy.y);
    var major = lx;
    var minor = ly;
    var axis = ddx;
    if (ly > lx) {
        major = ly;
        minor = lx;
        axis = ddy;
    }
    let ratio = major / max(minor, 1e-20);
    let n = clamp(ceil(ratio - 0.01), 1.0, 16.0);
    let lod = log2(max(major / n, 1e-20));
    return vec4<f32>(n, lod, axis);
}
