// ---------------------------------------------------------------------------------------------
// render.wgsl: render-pass entry points of the runner: a full-screen triangle, the plane read
// from a Wang map (or the plain texture repeated), and direct evaluation per fragment.
// ---------------------------------------------------------------------------------------------

struct WnView {
    // Plane pixel coordinates of the target's top-left corner.
    origin: vec2<f32>,
    // Plane pixels per target pixel.
    scale: f32,
    // 1 / map side in pixels: plane pixels to plane uv.
    inv_side: f32,
    // Texture reads per fragment (performance runs).
    samples: u32,
    // Plane pixels per target pixel down (f32 bits; 0: `scale`), for anisotropic views.
    scale_y: u32,
    pad1: u32,
    pad2: u32,
}

@group(0) @binding(1) var<uniform> wn_view: WnView;
@group(0) @binding(2) var wn_map_texture: texture_2d<f32>;
@group(0) @binding(3) var wn_map_sampler: sampler;

@vertex
fn wn_fullscreen_vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32((i << 1u) & 2u);
    let y = f32(i & 2u);
    return vec4<f32>(x * 2.0 - 1.0, 1.0 - y * 2.0, 0.0, 1.0);
}

fn wn_view_uv(pos: vec4<f32>) -> vec2<f32> {
    return (wn_view.origin + pos.xy * wn_view.scale) * wn_view.inv_side;
}

// The plane through the Wang sampler.
@fragment
fn wn_wang_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = wn_view_uv(pos);
    return wn_texture_sample(wn_map_texture, wn_map_sampler, uv);
}

// The plane through the tile-aware chain sampler, with the view's exact derivatives.
@fragment
fn wn_wang_mips_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    var sy = bitcast<f32>(wn_view.scale_y);
    if (sy == 0.0) {
        sy = wn_view.scale;
    }
    let p = wn_view.origin + vec2<f32>(pos.x * wn_view.scale, pos.y * sy);
    let uv = p * wn_view.inv_side;
    let ddx = vec2<f32>(wn_view.scale * wn_view.inv_side, 0.0);
    let ddy = vec2<f32>(0.0, sy * wn_view.inv_side);
    return wn_texture_sample_mips_grad(wn_map_texture, uv, ddx, ddy);
}

// The plain texture, repeated.
@fragment
fn wn_plain_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = wn_view_uv(pos);
    return textureSample(wn_map_texture, wn_map_sampler, uv);
}

// `samples` reads per fragment at small offsets: the Wang sampler.
@fragment
fn wn_wang_multi_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = wn_view_uv(pos);
    let ddx = dpdx(uv);
    let ddy = dpdy(uv);
    var acc = vec4<f32>(0.0);
    for (var i = 0u; i < wn_view.samples; i++) {
        let o = vec2<f32>(f32(i & 3u), f32(i >> 2u)) * (wn_view.inv_side * 3.0);
        acc += wn_texture_sample_grad(wn_map_texture, wn_map_sampler, uv + o, ddx, ddy);
    }
    return acc;
}

// The same reads as wn_wang_multi_fs through one tile block (the 2x2 tiles around the first
// tap mapped once; every tap lies within 9 map texels of it).
@fragment
fn wn_wang_multi_block_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = wn_view_uv(pos);
    let ddx = dpdx(uv);
    let ddy = dpdy(uv);
    let block = wn_tile_block(uv);
    var acc = vec4<f32>(0.0);
    for (var i = 0u; i < wn_view.samples; i++) {
        let o = vec2<f32>(f32(i & 3u), f32(i >> 2u)) * (wn_view.inv_side * 3.0);
        acc += wn_texture_sample_grad_block(wn_map_texture, wn_map_sampler, block, uv + o, ddx, ddy);
    }
    return acc;
}

// The plain texture, repeated, with explicit derivatives (what the Wang sampler does).
@fragment
fn wn_plain_grad_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = wn_view_uv(pos);
    return textureSampleGrad(wn_map_texture, wn_map_sampler, uv, dpdx(uv), dpdy(uv));
}

// `samples` reads per fragment at small offsets: the plain texture, explicit derivatives as
// wn_wang_multi_fs.
@fragment
fn wn_plain_multi_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let uv = wn_view_uv(pos);
    let ddx = dpdx(uv);
    let ddy = dpdy(uv);
    var acc = vec4<f32>(0.0);
    for (var i = 0u; i < wn_view.samples; i++) {
        let o = vec2<f32>(f32(i & 3u), f32(i >> 2u)) * (wn_view.inv_side * 3.0);
        acc += textureSampleGrad(wn_map_texture, wn_map_sampler, uv + o, ddx, ddy);
    }
    return acc;
}

// Direct evaluation of the baked field at the fragment's plane pixel.
@fragment
fn wn_noise_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(floor(wn_view.origin + pos.xy * wn_view.scale));
    return vec4<f32>(wn_noise_pixel(p), 0.0, 0.0, 1.0);
}
