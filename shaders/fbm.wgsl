// ---------------------------------------------------------------------------------------------
// fbm.wgsl: a field of crates/wangnoise/src/field.rs: one noise, or octaves summed as fBm or
// turbulence. Octave o has cell size w / lacunarity^o, its own seed (NoiseSpec::octave_seed:
// the user seed mixed, docs/design.md "Seeds"; baked into its tables by the CPU) and its own addressing (each octave
// obeys the Wang rule at its own cell size); value = (sum amp_o shape(n_o)) * norm with
// shape = identity (fBm) or abs (turbulence), amp_o = gain^o and norm = 1 / sum amp_o.
//
// The data module defines the field itself, wn_noise(p) and wn_noise_pixel(px), from the
// helpers below: a specialised shader unrolls its octaves with constant parameters.
// ---------------------------------------------------------------------------------------------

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

// Cell and in-cell offset of plane pixel coordinates p for cell size w.
struct WnCellPos {
    cell: vec2<i32>,
    f: vec2<f32>,
}

fn wn_pos_at(p: vec2<f32>, w: u32) -> WnCellPos {
    let sx = wn_split_coord(p.x, f32(w));
    let sy = wn_split_coord(p.y, f32(w));
    return WnCellPos(vec2<i32>(sx.cell, sy.cell), vec2<f32>(sx.f, sy.f));
}

// The same at the centre of plane pixel px.
fn wn_pos_pixel(px: vec2<i32>, w: u32) -> WnCellPos {
    let sx = wn_split_pixel(px.x, w);
    let sy = wn_split_pixel(px.y, w);
    return WnCellPos(vec2<i32>(sx.cell, sy.cell), vec2<f32>(sx.f, sy.f));
}
