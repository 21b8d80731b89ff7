// ---------------------------------------------------------------------------------------------
// better_gradient.wgsl: Kensler, Knoll & Shirley's (2008) better gradient noise, 2D, as in
// crates/wangnoise/src/noise/better_gradient.rs: xor hash Px[x] ^ Py[y], radius-2 kernel
// w(t) = t^4 (4t - 3), t = 1 - r^2/4, over the 4x4 nearest lattice points, scaled by 0.83.
//
// Parameters (WnBetterGradient): mask; px, py: wn_table offsets of the x and y tables; grads:
// offset of the 256 gradients (x, y as f32 bits).
// ---------------------------------------------------------------------------------------------

const WN_BETTER_GRADIENT_SCALE: f32 = 0.83;

fn wn_bg_kernel(d2: f32) -> f32 {
    if d2 < 4.0 {
        let t = 1.0 - 0.25 * d2;
        let t2 = t * t;
        return t2 * t2 * (4.0 * t - 3.0);
    }
    return 0.0;
}

struct WnBetterGradient {
    mask: u32,
    px: u32,
    py: u32,
    grads: u32,
}

fn wn_bg_gradient(n: WnBetterGradient, key: vec2<i32>) -> vec2<f32> {
    let h = wn_table(n.px + (bitcast<u32>(key.x) & n.mask)) ^ wn_table(n.py + (bitcast<u32>(key.y) & n.mask));
    return wn_gradient_at(n.grads, h & 255u);
}

fn wn_better_gradient(n: WnBetterGradient, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    var acc = 0.0;
    for (var dj = -1; dj <= 2; dj++) {
        let dy = f.y - f32(dj);
        for (var di = -1; di <= 2; di++) {
            let g = wn_bg_gradient(n, wn_key(a, cell.x + di, cell.y + dj));
            let dx = f.x - f32(di);
            // w (g . d) as gx (w dx) + gy (w dy), the CPU's order.
            let w = wn_bg_kernel(dx * dx + dy * dy);
            acc += g.x * (w * dx) + g.y * (w * dy);
        }
    }
    return acc * WN_BETTER_GRADIENT_SCALE;
}
