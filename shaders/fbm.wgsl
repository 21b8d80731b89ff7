// ---------------------------------------------------------------------------------------------
// fbm.wgsl: a field of crates/wangnoise/src/field.rs: one noise, or octaves summed as fBm or
// turbulence. Octave o has cell size w / lacunarity^o, its own seed (NoiseSpec::octave_seed:
// the user seed mixed, docs/design.md "Seeds"; baked into its tables by the CPU) and its own addressing (each octave
// obeys the Wang rule at its own cell size); value = (sum amp_o shape(n_o)) * norm with
// shape = identity (fBm) or abs (turbulence), amp_o = gain^o and norm = 1 / sum amp_o.
//
// Blob header, at offset 0:   [0] offset of the field   [1] offset of the tile mapping
//                             [2] K, colours per edge   [3] S, tile size in pixels
// Field at offset fo:  [0] L, number of layers (octaves)  [1] mode: 0 none, 1 fBm, 2 turbulence
//                      [2] norm (f32)  [3 .. 3 + L] offsets of the layers
// Layer at offset lo:  [0] cell size w in pixels  [1] amp (f32)  [2 .. 8] the addressing
//                      [8 ..] the noise (kind in its first word)
// ---------------------------------------------------------------------------------------------

// Value of one noise at offset f inside cell `cell`, under addressing a.
fn wn_noise_eval(no: u32, a: WnAddr, cell: vec2<i32>, f: vec2<f32>) -> f32 {
    let kind = wn_u32(no);
    if kind <= WN_NOISE_OLANO {
        return wn_perlin(no, a, cell, f);
    }
    if kind == WN_NOISE_GABOR {
        return wn_gabor(no, a, cell, f);
    }
    if kind == WN_NOISE_WORLEY {
        return wn_worley(no, a, cell, f);
    }
    return wn_better_gradient(no, a, cell, f);
}

// A coordinate split into its cell and the offset inside it, in cell units.
struct WnSplit {
    cell: i32,
    f: f32,
}

// Cell and in-cell offset of pixel p's centre for cell size w (the CPU's split_pixel).
fn wn_split_pixel(p: i32, w: u32) -> WnSplit {
    let wi = i32(w);
    let c = wn_floor_div(p, wi);
    let m = p - c * wi;
    return WnSplit(c, (f32(m) + 0.5) / f32(w));
}

// Cell and in-cell offset of coordinate x (pixels) for cell size w (the CPU's split_coord, in
// f32: identical for power-of-two cell sizes, within an f32 rounding otherwise).
fn wn_split_coord(x: f32, w: f32) -> WnSplit {
    let u = x / w;
    let c = floor(u);
    var f = u - c;
    if f >= 1.0 {
        f = 0.99999994;
    }
    return WnSplit(i32(c), f);
}

fn wn_shape(mode: u32, v: f32) -> f32 {
    return select(v, abs(v), mode == 2u);
}

// The field at `fo` at plane pixel coordinates p (pixel centres at +0.5).
fn wn_field_at(fo: u32, p: vec2<f32>) -> f32 {
    let layers = wn_u32(fo);
    let mode = wn_u32(fo + 1u);
    var acc = 0.0;
    for (var l = 0u; l < layers; l++) {
        let lo = wn_u32(fo + 3u + l);
        let w = f32(wn_u32(lo));
        let sx = wn_split_coord(p.x, w);
        let sy = wn_split_coord(p.y, w);
        let v = wn_noise_eval(lo + 8u, wn_addr_load(lo + 2u), vec2<i32>(sx.cell, sy.cell), vec2<f32>(sx.f, sy.f));
        acc += wn_f32(lo + 1u) * wn_shape(mode, v);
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
        let w = wn_u32(lo);
        let sx = wn_split_pixel(px.x, w);
        let sy = wn_split_pixel(px.y, w);
        let v = wn_noise_eval(lo + 8u, wn_addr_load(lo + 2u), vec2<i32>(sx.cell, sy.cell), vec2<f32>(sx.f, sy.f));
        acc += wn_f32(lo + 1u) * wn_shape(mode, v);
    }
    return acc * wn_f32(fo + 2u);
}

// The baked noise of the blob's header: the field at plane pixel coordinates p.
fn wn_noise(p: vec2<f32>) -> f32 {
    return wn_field_at(wn_u32(0u), p);
}

// The baked noise at the centre of plane pixel px.
fn wn_noise_pixel(px: vec2<i32>) -> f32 {
    return wn_field_pixel(wn_u32(0u), px);
}
