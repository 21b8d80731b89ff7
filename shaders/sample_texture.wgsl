// ---------------------------------------------------------------------------------------------
// sample_texture.wgsl: the Wang sampler with the call shape of WGSL's own: swap
// textureSample(t, s, uv) for wn_texture_sample(t, s, uv). (WGSL only: the other languages
// get the same three functions written in their own syntax around wn_map_uv.)
// ---------------------------------------------------------------------------------------------

// Fragment stage: derivatives of the plane uv, so mip selection sees the true footprint.
fn wn_texture_sample(t: texture_2d<f32>, s: sampler, uv: vec2<f32>) -> vec4<f32> {
    let ddx = dpdx(uv);
    let ddy = dpdy(uv);
    return textureSampleGrad(t, s, wn_map_uv(uv), ddx, ddy);
}

// Any stage: explicit plane-uv derivatives.
fn wn_texture_sample_grad(t: texture_2d<f32>, s: sampler, uv: vec2<f32>, ddx: vec2<f32>, ddy: vec2<f32>) -> vec4<f32> {
    return textureSampleGrad(t, s, wn_map_uv(uv), ddx, ddy);
}

// Any stage: an explicit mip level.
fn wn_texture_sample_level(t: texture_2d<f32>, s: sampler, uv: vec2<f32>, level: f32) -> vec4<f32> {
    return textureSampleLevel(t, s, wn_map_uv(uv), level);
}
