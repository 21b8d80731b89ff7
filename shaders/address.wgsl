// ---------------------------------------------------------------------------------------------
// address.wgsl: the addressing of crates/wangnoise/src/address.rs, the function from a lattice
// point or grid cell (i, j) to the integer key its random content is hashed from.
//
// An addressing is a WnAddr (8 words in the runner's blob, in this order):
//   kind: 0 unbounded, 1 periodic, 2 Wang map, 3 Wang plane (under the plane's tile mapping,
//         wn_plane_edge of the data module)
//   n: periodic: the period N in cells | Wang: c, cells (lattice steps) per tile
//   lo: Wang: local indices < lo are in the zone of the tile's own west/north edge line
//   hi: Wang: local indices >= c - hi are in the zone of the next edge line
//   k: Wang: K, colors per edge
//   corner: 1 for corner tiles (tiling/corner.rs): a corner zone is keyed by its vertex color
//         q, (q c + d_x mod c, d_y mod c), and an edge by the pair of its corner colors a K + b
//         in place of an edge color; 0 for edge tiles
//   ct: corner tiles: wn_table offset of the corner layout (CornerLayout::table): the K^4
//         vertex colors A(x, y) row by row, then each tile's map position col | row << 16 at
//         ((nw K + ne) K + sw) K + se
//   v: tile variants V (1: none): the map holds V copies of the tile set side by side; an inner
//         key's column runs over all V K^2 (the plane's copy: the mapping's wn_plane_variant)
// For lattice noise with band r, lo = r + 1 and hi = r; for cell noise lo = hi = r.
// ---------------------------------------------------------------------------------------------

struct WnAddr {
    kind: u32,
    n: u32,
    lo: i32,
    hi: i32,
    k: u32,
    corner: u32,
    ct: u32,
    v: u32,
}

const WN_ADDR_UNBOUNDED: u32 = 0u;
const WN_ADDR_PERIODIC: u32 = 1u;
const WN_ADDR_WANG_MAP: u32 = 2u;
const WN_ADDR_WANG_PLANE: u32 = 3u;

// Corner tiles: color of tile vertex (ex, ey): the map's vertex array, or the plane mapping's
// vertical-edge hash at the vertex. 0 with edge tiles (their corners are all alike).
fn wn_addr_corner(a: WnAddr, ex: i32, ey: i32) -> u32 {
    // wn:if corner-tiles
    if a.corner != 0u {
        // wn:if wang-map
        if a.kind == WN_ADDR_WANG_MAP {
            let side = a.k * a.k;
            return wn_table(a.ct + wn_wrap(ey, side) * side + wn_wrap(ex, side));
        }
        // wn:end
        return wn_plane_edge(ex, ey, 0u);
    }
    // wn:end
    return 0u;
}

// Corner tiles: map position of the tile with these corners.
fn wn_corner_position(a: WnAddr, q: vec4<u32>) -> vec2<u32> {
    let p = wn_table(a.ct + a.k * a.k * a.k * a.k + ((q.x * a.k + q.y) * a.k + q.z) * a.k + q.w);
    return vec2<u32>(p & 0xffffu, p >> 16u);
}

// Corner tiles: the corners (NW, NE, SW, SE) of tile (tx, ty).
fn wn_addr_corners(a: WnAddr, tx: i32, ty: i32) -> vec4<u32> {
    return vec4<u32>(
        wn_addr_corner(a, tx, ty),
        wn_addr_corner(a, tx + 1, ty),
        wn_addr_corner(a, tx, ty + 1),
        wn_addr_corner(a, tx + 1, ty + 1),
    );
}

// Color of the vertical edge line ex beside tile row ty (corner tiles: its corner pair).
fn wn_addr_v(a: WnAddr, ex: i32, ty: i32) -> u32 {
    // wn:if corner-tiles
    if a.corner != 0u {
        return wn_addr_corner(a, ex, ty) * a.k + wn_addr_corner(a, ex, ty + 1);
    }
    // wn:end
    // wn:if wang-map
    if a.kind == WN_ADDR_WANG_MAP {
        return wn_pair_at(wn_wrap(ex, a.k * a.k)).x;
    }
    // wn:end
    return wn_plane_edge(ex, ty, 0u);
}

// Color of the horizontal edge line ey above tile column tx (corner tiles: its corner pair).
fn wn_addr_h(a: WnAddr, tx: i32, ey: i32) -> u32 {
    // wn:if corner-tiles
    if a.corner != 0u {
        return wn_addr_corner(a, tx, ey) * a.k + wn_addr_corner(a, tx + 1, ey);
    }
    // wn:end
    // wn:if wang-map
    if a.kind == WN_ADDR_WANG_MAP {
        return wn_pair_at(wn_wrap(ey, a.k * a.k)).x;
    }
    // wn:end
    return wn_plane_edge(tx, ey, 1u);
}

// Map position of the tile whose colors the map or the plane gives at (tx, ty).
fn wn_addr_map_tile(a: WnAddr, tx: i32, ty: i32) -> vec2<u32> {
    // wn:if wang-map
    if a.kind == WN_ADDR_WANG_MAP {
        return wn_addr_copy(a, tx, ty, vec2<u32>(0u));
    }
    // wn:end
    // wn:if corner-tiles
    if a.corner != 0u {
        return wn_addr_copy(a, tx, ty, wn_corner_position(a, wn_addr_corners(a, tx, ty)));
    }
    // wn:end
    return wn_addr_copy(a, tx, ty, wn_tile_position(wn_plane_tile_at(tx, ty)));
}

// Map position of plane tile (tx, ty) whose tile sits at `pos` of one copy of the layout: in
// the copy the mapping's variant picks. Map tile (tx, ty) itself: on the V K^2 x K^2 torus.
fn wn_addr_copy(a: WnAddr, tx: i32, ty: i32, pos: vec2<u32>) -> vec2<u32> {
    let side = a.k * a.k;
    // wn:if wang-map
    if a.kind == WN_ADDR_WANG_MAP {
        return vec2<u32>(wn_wrap(tx, side * a.v), wn_wrap(ty, side));
    }
    // wn:end
    return vec2<u32>(wn_plane_variant(tx, ty, a.v) * side + pos.x, pos.y);
}

// The key of lattice point or cell (i, j).
//
// Wang keys (see address.rs): along each axis an index is in the zone of an edge line (offset
// d from it) or inner (local index l in tile t). Corner: (d_x mod c, d_y mod c); vertical edge
// of color k: (d_x mod c, k c + l_y); horizontal edge: (k c + l_x, d_y mod c); inner: the key
// of the same position in the map tile with the plane's colors.
fn wn_key(a: WnAddr, i: i32, j: i32) -> vec2<i32> {
    // wn:if unbounded-or-periodic
    if a.kind == WN_ADDR_UNBOUNDED {
        return vec2<i32>(i, j);
    }
    if a.kind == WN_ADDR_PERIODIC {
        return vec2<i32>(i32(wn_wrap(i, a.n)), i32(wn_wrap(j, a.n)));
    }
    // wn:end
    let c = i32(a.n);
    let ti = wn_floor_div(i, c);
    let li = i - ti * c;
    let tj = wn_floor_div(j, c);
    let lj = j - tj * c;
    // Zone or inner, per axis: line and offset d for zones.
    let zi = li < a.lo || li >= c - a.hi;
    let zj = lj < a.lo || lj >= c - a.hi;
    let line_i = select(ti + 1, ti, li < a.lo);
    let line_j = select(tj + 1, tj, lj < a.lo);
    let di = select(li - c, li, li < a.lo);
    let dj = select(lj - c, lj, lj < a.lo);
    let mi = select(di, di + c, di < 0);
    let mj = select(dj, dj + c, dj < 0);
    if zi && zj {
        let q = i32(wn_addr_corner(a, line_i, line_j));
        return vec2<i32>(q * c + mi, mj);
    }
    if zi {
        let k = i32(wn_addr_v(a, line_i, tj));
        return vec2<i32>(mi, k * c + lj);
    }
    if zj {
        let k = i32(wn_addr_h(a, ti, line_j));
        return vec2<i32>(k * c + li, mj);
    }
    let p = wn_addr_map_tile(a, ti, tj);
    return vec2<i32>(i32(p.x) * c + li, i32(p.y) * c + lj);
}

// ---- The four corners of a lattice cell at once (the Perlin family) ---------------------------
// Under Wang addressing every key of the corners (i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)
// of cell (i, j) follows from the four edge colors of the cell's own tile (tx, ty): a corner
// outside it has local index 0 in the next tile, which is in the zone of the next edge line
// (lo >= 1 for lattice noise), i.e. of the tile's own E or S edge. So one tile lookup serves the
// four keys, where wn_key would hash up to six edges a corner. Equal to wn_key (tests: every
// addressing, band and mapping against the CPU).

// The edge colors (W, E, N, S) of tile (tx, ty), its map position and its corner colors
// (NW, NE, SW, SE; all 0 with edge tiles).
struct WnTileEdges {
    w: u32,
    e: u32,
    n: u32,
    s: u32,
    pos: vec2<u32>,
    q: vec4<u32>,
}

fn wn_addr_tile(a: WnAddr, tx: i32, ty: i32) -> WnTileEdges {
    // wn:if corner-tiles
    if a.corner != 0u {
        let q = wn_addr_corners(a, tx, ty);
        let k = a.k;
        let cpos = wn_addr_copy(a, tx, ty, wn_corner_position(a, q));
        return WnTileEdges(q.x * k + q.z, q.y * k + q.w, q.x * k + q.y, q.z * k + q.w, cpos, q);
    }
    // wn:end
    let w = wn_addr_v(a, tx, ty);
    let e = wn_addr_v(a, tx + 1, ty);
    let n = wn_addr_h(a, tx, ty);
    let s = wn_addr_h(a, tx, ty + 1);
    let pos = wn_addr_copy(a, tx, ty, wn_tile_position(vec4<u32>(w, e, n, s)));
    return WnTileEdges(w, e, n, s, pos, vec4<u32>(0u));
}

// wn_key of lattice point (i, j) whose local indices in tile t are in [0, c] (c: the next tile's
// local 0), from the tile's edges.
fn wn_key_in_tile(a: WnAddr, t: vec2<i32>, edges: WnTileEdges, i: i32, j: i32) -> vec2<i32> {
    // Selects only, no branches and no dynamically indexed vector: SwiftShader (Chromium's
    // software WebGL2) ran the branchy form at 1.5x the cost.
    let c = i32(a.n);
    let li = i - t.x * c;
    let lj = j - t.y * c;
    let wi = li < a.lo;
    let nj = lj < a.lo;
    let zi = wi || li >= c - a.hi;
    let zj = nj || lj >= c - a.hi;
    // Offsets from the zone's line (local indices run 0..=c: c is the next line's 0).
    let mi = select(li, 0, li == c);
    let mj = select(lj, 0, lj == c);
    // Corner tiles key a corner zone by its vertex color (NW, NE, SW, SE); edge tiles' are 0.
    let qv = select(select(edges.q.w, edges.q.z, wi), select(edges.q.y, edges.q.x, wi), nj);
    let q = i32(select(0u, qv, a.corner != 0u));
    let kv = i32(select(edges.e, edges.w, wi));
    let kh = i32(select(edges.s, edges.n, nj));
    let x = select(select(i32(edges.pos.x), kh, zj) * c + li, select(mi, q * c + mi, zj), zi);
    let y = select(select(i32(edges.pos.y), kv, zi) * c + lj, mj, zj);
    return vec2<i32>(x, y);
}

// The keys of the corners 00, 10, 01, 11 of lattice cell `cell`.
fn wn_corner_keys(a: WnAddr, cell: vec2<i32>) -> array<vec2<i32>, 4> {
    // wn:if unbounded-or-periodic
    if a.kind == WN_ADDR_UNBOUNDED || a.kind == WN_ADDR_PERIODIC {
        return array<vec2<i32>, 4>(
            wn_key(a, cell.x, cell.y),
            wn_key(a, cell.x + 1, cell.y),
            wn_key(a, cell.x, cell.y + 1),
            wn_key(a, cell.x + 1, cell.y + 1),
        );
    }
    // wn:end
    let c = i32(a.n);
    let t = vec2<i32>(wn_floor_div(cell.x, c), wn_floor_div(cell.y, c));
    let edges = wn_addr_tile(a, t.x, t.y);
    return array<vec2<i32>, 4>(
        wn_key_in_tile(a, t, edges, cell.x, cell.y),
        wn_key_in_tile(a, t, edges, cell.x + 1, cell.y),
        wn_key_in_tile(a, t, edges, cell.x, cell.y + 1),
        wn_key_in_tile(a, t, edges, cell.x + 1, cell.y + 1),
    );
}

// ---- The 3x3 cells around a cell at once (cell noise: Gabor, Worley) ---------------------------
// Cell noise has band >= 1, so a neighbour (i + di, j + dj) of cell (i, j) in tile t has local
// indices in [0, c] of t (c: the next edge line's zone), except at local index 0 with di = -1
// (or dj = -1), where it is the last cell of the west (north) tile. So the tiles t, west,
// north and north-west, looked up once, serve all nine keys; wn_key hashes edges in each of its
// four branches, and SIMD rasterizers (SwiftShader, llvmpipe) run every branch some lane takes
// for each of the nine keys. Equal to wn_key (tests: every noise on the Wang plane and map,
// against the CPU).

struct WnCellTiles {
    t: vec2<i32>,
    here: WnTileEdges,
    west: WnTileEdges,
    north: WnTileEdges,
    north_west: WnTileEdges,
}

fn wn_cell_tiles(a: WnAddr, cell: vec2<i32>) -> WnCellTiles {
    // wn:if unbounded-or-periodic
    if a.kind == WN_ADDR_UNBOUNDED || a.kind == WN_ADDR_PERIODIC {
        let z = WnTileEdges(0u, 0u, 0u, 0u, vec2<u32>(0u), vec4<u32>(0u));
        return WnCellTiles(vec2<i32>(0), z, z, z, z);
    }
    // wn:end
    let c = i32(a.n);
    let t = vec2<i32>(wn_floor_div(cell.x, c), wn_floor_div(cell.y, c));
    return WnCellTiles(
        t,
        wn_addr_tile(a, t.x, t.y),
        wn_addr_tile(a, t.x - 1, t.y),
        wn_addr_tile(a, t.x, t.y - 1),
        wn_addr_tile(a, t.x - 1, t.y - 1),
    );
}

// `b` where `take_b`, else `a`, field by field (WGSL's select takes no structs).
fn wn_pick_edges(a: WnTileEdges, b: WnTileEdges, take_b: bool) -> WnTileEdges {
    return WnTileEdges(
        select(a.w, b.w, take_b),
        select(a.e, b.e, take_b),
        select(a.n, b.n, take_b),
        select(a.s, b.s, take_b),
        select(a.pos, b.pos, take_b),
        select(a.q, b.q, take_b),
    );
}

// wn_key of cell (cell.x + di, cell.y + dj), di and dj in -1..=1, from the tiles around `cell`.
fn wn_cell_key(a: WnAddr, tiles: WnCellTiles, cell: vec2<i32>, di: i32, dj: i32) -> vec2<i32> {
    // wn:if unbounded-or-periodic
    if a.kind == WN_ADDR_UNBOUNDED || a.kind == WN_ADDR_PERIODIC {
        return wn_key(a, cell.x + di, cell.y + dj);
    }
    // wn:end
    let c = i32(a.n);
    let west = di < 0 && cell.x == tiles.t.x * c;
    let north = dj < 0 && cell.y == tiles.t.y * c;
    let row = wn_pick_edges(tiles.here, tiles.west, west);
    let row_above = wn_pick_edges(tiles.north, tiles.north_west, west);
    let edges = wn_pick_edges(row, row_above, north);
    let t = tiles.t - vec2<i32>(select(0, 1, west), select(0, 1, north));
    return wn_key_in_tile(a, t, edges, cell.x + di, cell.y + dj);
}
