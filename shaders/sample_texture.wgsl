// ---------------------------------------------------------------------------------------------
// sample_texture.wgsl: the Wang sampler with the call shape of WGSL's own: swap
// textureSample(t, s, uv) for wn_texture_sample(t, s, uv). (WGSL only: the other languages
// get the same three functions written in their own syntax around wn_map_uv.)
// ---------------------------------------------------------------------------------------------

// Fragment stage: derivatives of the plane uv, so mip selection sees the true footprint.
fn wn_texture_sample(t: texture_2d<f32>, s: sampler, uv: vec2<f32>) -> vec4<f32> {
    let ddx = dpdx(uv);
    let ddy = dpdy(uv);
    return textureSampleGrad(t, s, wn_map_uv(uv), wn_map_grad(ddx), wn_map_grad(ddy));
}

// Any stage: explicit plane-uv derivatives.
fn wn_texture_sample_grad(t: texture_2d<f32>, s: sampler, uv: vec2<f32>, ddx: vec2<f32>, ddy: vec2<f32>) -> vec4<f32> {
    return textureSampleGrad(t, s, wn_map_uv(uv), wn_map_grad(ddx), wn_map_grad(ddy));
}

// Any stage: explicit derivatives, through a tile block (wn_tile_block, sample_map.wgsl) for
// many taps near one point.
fn wn_texture_sample_grad_block(t: texture_2d<f32>, s: sampler, b: WnTileBlock, uv: vec2<f32>, ddx: vec2<f32>, ddy: vec2<f32>) -> vec4<f32> {
    return textureSampleGrad(t, s, wn_block_map_uv(b, uv), wn_map_grad(ddx), wn_map_grad(ddy));
}

// Any stage: an explicit mip level.
fn wn_texture_sample_level(t: texture_2d<f32>, s: sampler, uv: vec2<f32>, level: f32) -> vec4<f32> {
    return textureSampleLevel(t, s, wn_map_uv(uv), level);
}

// ---- The tile-aware chain sampler: seamless at every mip level. ------------------------------
// Reads the texels itself (textureLoad), each through the mapping, so bilinear, trilinear and
// anisotropic filtering equal the same filters on the box-reduced plane (docs/design.md, "Mip
// chains"); the sampler argument of the functions above is not needed. Bind the chain with
// all its levels; 4 loads a bilinear tap, 8 trilinear, times the anisotropic taps (up to 16).

// Bilinear filtering of level `l` at plane uv `uv` (in map heights: the level's height is its
// side; with V tile variants the level is V times as wide).
fn wn_chain_bilinear(t: texture_2d<f32>, uv: vec2<f32>, l: i32) -> vec4<f32> {
    let side = i32(textureDimensions(t, l).y);
    let q = uv * f32(side) - 0.5;
    let b = floor(q);
    let f = q - b;
    let i = vec2<i32>(b);
    let a = textureLoad(t, wn_level_texel(side, i), l);
    let bx = textureLoad(t, wn_level_texel(side, i + vec2<i32>(1, 0)), l);
    let c = textureLoad(t, wn_level_texel(side, i + vec2<i32>(0, 1)), l);
    let d = textureLoad(t, wn_level_texel(side, i + vec2<i32>(1, 1)), l);
    let top = a + f.x * (bx - a);
    let bottom = c + f.x * (d - c);
    return top + f.y * (bottom - top);
}

// Trilinear filtering at level of detail `lod` (clamped to the chain).
fn wn_chain_trilinear(t: texture_2d<f32>, uv: vec2<f32>, lod: f32) -> vec4<f32> {
    let last = f32(textureNumLevels(t)) - 1.0;
    let lc = clamp(lod, 0.0, last);
    let l0 = floor(lc);
    let w = lc - l0;
    let a = wn_chain_bilinear(t, uv, i32(l0));
    if (w == 0.0 || l0 + 1.0 > last) {
        return a;
    }
    return a + w * (wn_chain_bilinear(t, uv, i32(l0) + 1) - a);
}

// Any stage: explicit plane-uv derivatives; anisotropic taps along the footprint's major axis.
fn wn_texture_sample_mips_grad(t: texture_2d<f32>, uv: vec2<f32>, ddx: vec2<f32>, ddy: vec2<f32>) -> vec4<f32> {
    let fp = wn_footprint(ddx, ddy, f32(textureDimensions(t, 0).y));
    let n = i32(fp.x);
    var sum = vec4<f32>(0.0);
    for (var i = 0; i < n; i++) {
        let s = (f32(i) + 0.5) / fp.x - 0.5;
        sum += wn_chain_trilinear(t, uv + fp.zw * s, fp.y);
    }
    return sum / fp.x;
}

// Fragment stage: derivatives of the plane uv.
fn wn_texture_sample_mips(t: texture_2d<f32>, uv: vec2<f32>) -> vec4<f32> {
    return wn_texture_sample_mips_grad(t, uv, dpdx(uv), dpdy(uv));
}
