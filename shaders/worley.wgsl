// ---------------------------------------------------------------------------------------------
// worley.wgsl: Worley's cellular basis (Worley 1996) of crates/wangnoise/src/noise/worley.rs.
// A cell's feature points come from an LCG with PCG's RXS-M-XS output seeded with
// pcg3d(key.x, key.y, seed).x; a Poisson count (Knuth, exact f64) or a fixed count; the 3x3
// cells around the point are searched for the four nearest.
//
// Noise words: [0] 4  [1] [2] exp(-mean) as f64 bits  [3] poisson (0/1)  [4] fixed count
//   [5] metric: 0 euclidean, 1 manhattan, 2 chebyshev
//   [6] output: 0 F1, 1 F2, 2 F3, 3 F4, 4 F2-F1, 5 cell id   [7] seed
//   [8] the search limit (f32): the largest distance the 3x3 region holds
// ---------------------------------------------------------------------------------------------

fn wn_worley_next(state: ptr<function, u32>) -> u32 {
    *state = *state * 747796405u + 2891336453u;
    let s = *state;
    let word = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (word >> 22u) ^ word;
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

fn wn_worley(no: u32, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let g = vec2<u32>(wn_u32(no + 1u), wn_u32(no + 2u));
    let poisson = wn_u32(no + 3u) != 0u;
    let count = wn_u32(no + 4u);
    let metric = wn_u32(no + 5u);
    let output = wn_u32(no + 6u);
    let seed = wn_u32(no + 7u);
    let limit = wn_f32(no + 8u);
    var d = vec4<f32>(limit);
    var id = 0.0;
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            let key = wn_key(a, cell.x + di, cell.y + dj);
            let x = f.x - f32(di);
            let y = f.y - f32(dj);
            let h = wn_pcg3d(vec3<u32>(bitcast<u32>(key.x), bitcast<u32>(key.y), seed));
            var state = h.x;
            var n = count;
            if poisson {
                n = 0u;
                var t = wn_f64_unit(wn_worley_next(&state));
                while wn_f64_gt(t, g) && n < 1024u {
                    n += 1u;
                    t = wn_f64_mul(t, wn_f64_unit(wn_worley_next(&state)));
                }
            }
            for (var k = 0u; k < n; k++) {
                let px = f32(wn_worley_next(&state) >> 8u) * 5.9604644775390625e-8;
                let py = f32(wn_worley_next(&state) >> 8u) * 5.9604644775390625e-8;
                let dist = wn_worley_dist(metric, x - px, y - py);
                // Insertion into the four nearest, ascending; the nearest point's id.
                if dist < d.w {
                    if dist < d.x {
                        d = vec4<f32>(dist, d.x, d.y, d.z);
                        id = f32(wn_pcg2d(vec2<u32>(h.y, k)).x >> 8u) * 5.9604644775390625e-8;
                    } else if dist < d.y {
                        d = vec4<f32>(d.x, dist, d.y, d.z);
                    } else if dist < d.z {
                        d = vec4<f32>(d.x, d.y, dist, d.z);
                    } else {
                        d.w = dist;
                    }
                }
            }
        }
    }
    switch output {
        case 0u: { return d.x; }
        case 1u: { return d.y; }
        case 2u: { return d.z; }
        case 3u: { return d.w; }
        case 4u: { return d.y - d.x; }
        default: { return id; }
    }
}
