// ---------------------------------------------------------------------------------------------
// worley.wgsl: Worley's cellular basis (Worley 1996) of crates/wangnoise/src/noise/worley.rs.
// A cell's feature points come from an LCG with PCG's RXS-M-XS output seeded with
// pcg3d(key.x, key.y, seed).x; a Poisson count (Knuth's product of the generator's 24-bit
// uniforms, rounded to f32 at each step as the CPU does: exact here too) or a fixed count. The search
// (noise/worley_search.rs): the 3x3 cells around the point, then ring r = 2..=R (the cells r
// away, row by row) while the needed distance exceeds the ring's bound; every distance starts
// at R, so the value is min(F_n, R) exactly.
//
// Parameters (WnWorley): threshold: exp(-mean) rounded to f32; poisson (0/1); count, the fixed
//   count; metric: 0 euclidean, 1 manhattan, 2 chebyshev; output: 0 F1, 1 F2, 2 F3, 3 F4,
//   4 F2-F1, 5 cell id; seed; reach R in cells: the search window's half-width and the
//   distances' clamp.
// ---------------------------------------------------------------------------------------------

struct WnWorley {
    threshold: f32,
    poisson: u32,
    count: u32,
    metric: u32,
    output: u32,
    seed: u32,
    reach: u32,
}


fn wn_worley_dist(metric: u32, dx: f32, dy: f32) -> f32 {
    if metric == 0u {
        return sqrt(dx * dx + dy * dy);
    }
    if metric == 1u {
        return abs(dx) + abs(dy);
    }
    return max(abs(dx), abs(dy));
}

// The cell generator's step: an LCG, then PCG's RXS-M-XS output function.
fn wn_worley_next(state: ptr<function, u32>) -> u32 {
    *state = *state * 747796405u + 2891336453u;
    let s = *state;
    let word = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (word >> 22u) ^ word;
}

// Uniform in [0, 1), 24 bits (exact in f32).
fn wn_worley_unit(state: ptr<function, u32>) -> f32 {
    return f32(wn_worley_next(state) >> 8u) * 5.9604644775390625e-8;
}

// A cell's point count: Knuth's Poisson draw in f32 (noise/worley.rs, point_count: every
// operation exact, so the CPU's count) or the fixed count.
fn wn_worley_count(w: WnWorley, state: ptr<function, u32>) -> u32 {
    if w.poisson == 0u {
        return w.count;
    }
    var t = wn_worley_unit(state);
    var n = 0u;
    while t > w.threshold && n < 1024u {
        n += 1u;
        t *= wn_worley_unit(state);
    }
    return n;
}

// Folds point k's distance into the four nearest, ascending; the nearest point's id from the
// cell hash's second word.
fn wn_worley_insert(dist: f32, h1: u32, k: u32, d: ptr<function, vec4<f32>>, id: ptr<function, f32>) {
    let e = *d;
    if dist < e.w {
        if dist < e.x {
            *d = vec4<f32>(dist, e.x, e.y, e.z);
            *id = f32(wn_pcg2d(vec2<u32>(h1, k)).x >> 8u) * 5.9604644775390625e-8;
        } else if dist < e.y {
            *d = vec4<f32>(e.x, dist, e.y, e.z);
        } else if dist < e.z {
            *d = vec4<f32>(e.x, e.y, dist, e.z);
        } else {
            (*d).w = dist;
        }
    }
}

// The distance the output needs, as an index into the four nearest: F1 (and the cell id), F2
// (and F2 - F1), F3, F4.
fn wn_worley_nth(output: u32) -> u32 {
    return select(select(output, 1u, output == 4u), 0u, output == 5u);
}

// The output from the four nearest distances and the nearest point's id.
fn wn_worley_output(output: u32, d: vec4<f32>, id: f32) -> f32 {
    switch output {
        case 0u: { return d.x; }
        case 1u: { return d.y; }
        case 2u: { return d.z; }
        case 3u: { return d.w; }
        case 4u: { return d.y - d.x; }
        default: { return id; }
    }
}

// Folds the feature points of the cell at offset (di, dj), whose key is `key`, into the four
// nearest, ascending, and the nearest point's id.
fn wn_worley_cell(
    w: WnWorley,
    key: vec2<i32>,
    f: vec2<f32>,
    di: i32,
    dj: i32,
    d: ptr<function, vec4<f32>>,
    id: ptr<function, f32>,
) {
    let x = f.x - f32(di);
    let y = f.y - f32(dj);
    let h = wn_pcg3d(vec3<u32>(bitcast<u32>(key.x), bitcast<u32>(key.y), w.seed));
    var state = h.x;
    let n = wn_worley_count(w, &state);
    for (var k = 0u; k < n; k++) {
        let px = wn_worley_unit(&state);
        let py = wn_worley_unit(&state);
        wn_worley_insert(wn_worley_dist(w.metric, x - px, y - py), h.y, k, d, id);
    }
}

// After the 3x3 cells: the rings r = 2..=R while they can hold a nearer point, then the output.
fn wn_worley_rings(
    w: WnWorley,
    a: WnAddr,
    cell: vec2<i32>,
    f: vec2<f32>,
    d: ptr<function, vec4<f32>>,
    id: ptr<function, f32>,
) -> f32 {
    let nth = wn_worley_nth(w.output);
    let side = min(min(f.x, 1.0 - f.x), min(f.y, 1.0 - f.y));
    for (var r = 2u; r <= w.reach; r++) {
        // Ring r is at least (r - 1) + side away (less a margin for rounding).
        if !((*d)[nth] > f32(r - 1u) + side - 0.0009765625) {
            break;
        }
        let ri = i32(r);
        for (var dj = -ri; dj <= ri; dj++) {
            let step = select(2 * ri, 1, dj == -ri || dj == ri);
            for (var di = -ri; di <= ri; di += step) {
                wn_worley_cell(w, wn_key(a, cell.x + di, cell.y + dj), f, di, dj, d, id);
            }
        }
    }
    return wn_worley_output(w.output, *d, *id);
}

// Worley noise at offset f in cell `cell`: the 3x3 cells' keys from one lookup of the tiles
// around the cell (address.wgsl, wn_cell_tiles).
fn wn_worley(w: WnWorley, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    var d = vec4<f32>(f32(w.reach));
    var id = 0.0;
    let tiles = wn_cell_tiles(a, cell);
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            wn_worley_cell(w, wn_cell_key(a, tiles, cell, di, dj), f, di, dj, &d, &id);
        }
    }
    return wn_worley_rings(w, a, cell, f, &d, &id);
}
