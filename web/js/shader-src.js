// The viewer's own shader code, written after the include that `wangnoise shader` exports for
// the same parameters (GLSL ES 3.00 for WebGL2, WGSL for WebGPU). The Wang panel reads the map
// only through the include: `wn_level_texel` (nearest) and the chain sampler
// `wn_texture_mips_grad` / `wn_texture_sample_mips_grad` (filtered, every mip level). The
// periodic panel reads its texture with the same filters over plainly wrapped texels, so the
// two panels differ only in the addressing.
//
// Screen: pixel (fx, fy) from the top left, centres at +0.5. The canvas holds the Wang panel
// from x = 0 and the periodic one from x = split (split >= width: the Wang panel only). In a
// panel of `panel` pixels, local pixel q shows plane point p = centre + (q - panel / 2) * scale
// (plane pixels, rows growing downward as in `wangnoise plane`).

export const PALETTE = [
  [0.95, 0.3, 0.25], [0.2, 0.6, 1.0], [0.3, 0.85, 0.3], [1.0, 0.8, 0.15],
  [0.75, 0.35, 0.95], [0.1, 0.85, 0.85], [1.0, 0.5, 0.7], [0.6, 0.6, 0.6],
];

const glslPalette = PALETTE.map((c) => `vec3(${c.map((v) => v.toFixed(2)).join(", ")})`).join(",\n    ");
const wgslPalette = PALETTE.map((c) => `vec3<f32>(${c.map((v) => v.toFixed(2)).join(", ")})`).join(",\n    ");

export const GLSL_VERTEX = `#version 300 es
void main() {
    // One triangle over the whole viewport.
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
`;

export const GLSL_PRELUDE = `#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;
`;

// The fragment code after the GLSL ES include; `filtered` picks the chain sampler (else the
// nearest texel of the level the zoom calls for). One program a mode: a driver compiles only
// the sampler the program uses.
export function glslMain(filtered) {
  return `
// ===== the viewer (web/js/shader-src.js) =====
#define WN_VIEW_FILTERED ${filtered ? 1 : 0}
uniform highp sampler2D u_wang;
uniform highp sampler2D u_periodic;
uniform vec2 u_centre;
uniform vec2 u_panel;
uniform vec2 u_range;
uniform float u_scale;
uniform float u_split;
uniform float u_height;
uniform int u_edges;
uniform int u_raw;
uniform int u_levels;
out vec4 out_color;

const vec3 WN_VIEW_PALETTE[8] = vec3[8](
    ${glslPalette}
);

// p mod side for |p| < 2^24 (the float quotient is corrected by one either way).
ivec2 wn_view_wrap(ivec2 p, int side) {
    ivec2 r = p - side * ivec2(floor(vec2(p) / float(side)));
    r += side * ivec2(lessThan(r, ivec2(0)));
    r -= side * ivec2(greaterThanEqual(r, ivec2(side)));
    return r;
}

int wn_view_level(float scale) {
    return clamp(int(floor(log2(max(scale, 1.0)) + 0.5)), 0, u_levels - 1);
}

vec4 wn_view_per_bilinear(vec2 uv, int l) {
    int side = textureSize(u_periodic, l).x;
    vec2 q = uv * float(side) - 0.5;
    vec2 b = floor(q);
    vec2 f = q - b;
    ivec2 i = ivec2(b);
    vec4 a = texelFetch(u_periodic, wn_view_wrap(i, side), l);
    vec4 bx = texelFetch(u_periodic, wn_view_wrap(i + ivec2(1, 0), side), l);
    vec4 c = texelFetch(u_periodic, wn_view_wrap(i + ivec2(0, 1), side), l);
    vec4 d = texelFetch(u_periodic, wn_view_wrap(i + ivec2(1, 1), side), l);
    vec4 top = a + f.x * (bx - a);
    vec4 bottom = c + f.x * (d - c);
    return top + f.y * (bottom - top);
}

vec4 wn_view_per_trilinear(vec2 uv, float lod, float last) {
    float lc = clamp(lod, 0.0, last);
    float l0 = floor(lc);
    float w = lc - l0;
    vec4 a = wn_view_per_bilinear(uv, int(l0));
    if (w == 0.0 || l0 + 1.0 > last) {
        return a;
    }
    return a + w * (wn_view_per_bilinear(uv, int(l0) + 1) - a);
}

// The chain sampler's filter (wn_texture_mips_grad) on the plainly repeated texture.
vec4 wn_view_per_mips_grad(vec2 uv, vec2 ddx, vec2 ddy) {
    vec4 fp = wn_footprint(ddx, ddy, float(textureSize(u_periodic, 0).x));
    int n = int(fp.x);
    vec4 sum = vec4(0.0);
    for (int i = 0; i < n; i++) {
        float s = (float(i) + 0.5) / fp.x - 0.5;
        sum += wn_view_per_trilinear(uv + fp.zw * s, fp.y, float(u_levels) - 1.0);
    }
    return sum / fp.x;
}

float wn_view_wang(vec2 p) {
    float side0 = float(WN_MAP_SIDE);
#if WN_VIEW_FILTERED
    vec2 d = vec2(u_scale / side0, 0.0);
    return wn_texture_mips_grad(u_wang, u_levels, p / side0, d, d.yx).r;
#else
    int l = wn_view_level(u_scale);
    ivec2 px = ivec2(floor(p / exp2(float(l))));
    return texelFetch(u_wang, wn_level_texel(int(WN_MAP_SIDE) >> l, px), l).r;
#endif
}

float wn_view_periodic(vec2 p) {
    float side0 = float(WN_MAP_SIDE);
#if WN_VIEW_FILTERED
    vec2 d = vec2(u_scale / side0, 0.0);
    return wn_view_per_mips_grad(p / side0, d, d.yx).r;
#else
    int l = wn_view_level(u_scale);
    ivec2 px = ivec2(floor(p / exp2(float(l))));
    return texelFetch(u_periodic, wn_view_wrap(px, int(WN_MAP_SIDE) >> l), l).r;
#endif
}

// Tile edges: a strip along each border in the color of that edge (W, E, N, S).
vec3 wn_view_edges(vec2 p, vec3 c) {
    float s = float(WN_TILE_SIZE);
    float w = 3.0 * u_scale;
    if (w > s / 6.0) {
        return c;
    }
    vec2 t = floor(p / s);
    vec2 q = p - t * s;
    uvec4 e = wn_plane_tile(ivec2(t));
    if (q.x < w) return WN_VIEW_PALETTE[e.x % 8u];
    if (q.x >= s - w) return WN_VIEW_PALETTE[e.y % 8u];
    if (q.y < w) return WN_VIEW_PALETTE[e.z % 8u];
    if (q.y >= s - w) return WN_VIEW_PALETTE[e.w % 8u];
    return c;
}

void main() {
    vec2 f = vec2(gl_FragCoord.x, u_height - gl_FragCoord.y);
    bool wang = f.x < u_split;
    vec2 q = wang ? f : f - vec2(u_split, 0.0);
    vec2 p = u_centre + (q - 0.5 * u_panel) * u_scale;
    float v = wang ? wn_view_wang(p) : wn_view_periodic(p);
    if (u_raw != 0) {
        out_color = vec4(v, 0.0, 0.0, 1.0);
        return;
    }
    vec3 c = vec3(clamp((v - u_range.x) / (u_range.y - u_range.x), 0.0, 1.0));
    if (u_edges != 0) {
        if (wang) {
            c = wn_view_edges(p, c);
        } else {
            vec2 r = abs(p - float(WN_MAP_SIDE) * floor(p / float(WN_MAP_SIDE) + 0.5));
            if (min(r.x, r.y) < 1.5 * u_scale) c = vec3(1.0, 0.25, 0.2);
        }
    }
    if (!wang && q.x < 2.0) c = vec3(0.0);
    out_color = vec4(c, 1.0);
}
`;
}

export const WGSL_MAIN = `
// ===== the viewer (web/js/shader-src.js) =====
struct WnView {
    centre: vec2<f32>,
    panel: vec2<f32>,
    range: vec2<f32>,
    scale: f32,
    split: f32,
    edges: u32,
    raw: u32,
    levels: u32,
    pad: u32,
}

@group(0) @binding(0) var<uniform> wn_view: WnView;
@group(0) @binding(1) var wn_wang: texture_2d<f32>;
@group(0) @binding(2) var wn_periodic: texture_2d<f32>;

const WN_VIEW_PALETTE = array<vec3<f32>, 8>(
    ${wgslPalette}
);

@vertex
fn wn_view_vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}

fn wn_view_wrap(p: vec2<i32>, side: i32) -> vec2<i32> {
    var r = p - side * vec2<i32>(floor(vec2<f32>(p) / f32(side)));
    r += side * vec2<i32>(r < vec2<i32>(0));
    r -= side * vec2<i32>(r >= vec2<i32>(side));
    return r;
}

fn wn_view_level(scale: f32) -> i32 {
    return clamp(i32(floor(log2(max(scale, 1.0)) + 0.5)), 0, i32(wn_view.levels) - 1);
}

fn wn_view_per_bilinear(uv: vec2<f32>, l: i32) -> vec4<f32> {
    let side = i32(textureDimensions(wn_periodic, l).x);
    let q = uv * f32(side) - 0.5;
    let b = floor(q);
    let f = q - b;
    let i = vec2<i32>(b);
    let a = textureLoad(wn_periodic, wn_view_wrap(i, side), l);
    let bx = textureLoad(wn_periodic, wn_view_wrap(i + vec2<i32>(1, 0), side), l);
    let c = textureLoad(wn_periodic, wn_view_wrap(i + vec2<i32>(0, 1), side), l);
    let d = textureLoad(wn_periodic, wn_view_wrap(i + vec2<i32>(1, 1), side), l);
    let top = a + f.x * (bx - a);
    let bottom = c + f.x * (d - c);
    return top + f.y * (bottom - top);
}

fn wn_view_per_trilinear(uv: vec2<f32>, lod: f32, last: f32) -> vec4<f32> {
    let lc = clamp(lod, 0.0, last);
    let l0 = floor(lc);
    let w = lc - l0;
    let a = wn_view_per_bilinear(uv, i32(l0));
    if (w == 0.0 || l0 + 1.0 > last) {
        return a;
    }
    return a + w * (wn_view_per_bilinear(uv, i32(l0) + 1) - a);
}

fn wn_view_per_mips_grad(uv: vec2<f32>, ddx: vec2<f32>, ddy: vec2<f32>) -> vec4<f32> {
    let fp = wn_footprint(ddx, ddy, f32(textureDimensions(wn_periodic, 0).x));
    let n = i32(fp.x);
    var sum = vec4<f32>(0.0);
    for (var i = 0; i < n; i++) {
        let s = (f32(i) + 0.5) / fp.x - 0.5;
        sum += wn_view_per_trilinear(uv + fp.zw * s, fp.y, f32(wn_view.levels) - 1.0);
    }
    return sum / fp.x;
}

fn wn_view_level_px(p: vec2<f32>) -> vec3<i32> {
    let l = wn_view_level(wn_view.scale);
    return vec3<i32>(vec2<i32>(floor(p / exp2(f32(l)))), l);
}

fn wn_view_wang_nearest(p: vec2<f32>) -> f32 {
    let t = wn_view_level_px(p);
    return textureLoad(wn_wang, wn_level_texel(i32(WN_MAP_SIDE) >> u32(t.z), t.xy), t.z).r;
}

fn wn_view_periodic_nearest(p: vec2<f32>) -> f32 {
    let t = wn_view_level_px(p);
    return textureLoad(wn_periodic, wn_view_wrap(t.xy, i32(WN_MAP_SIDE) >> u32(t.z)), t.z).r;
}

fn wn_view_wang_filtered(p: vec2<f32>) -> f32 {
    let side0 = f32(WN_MAP_SIDE);
    let d = vec2<f32>(wn_view.scale / side0, 0.0);
    return wn_texture_sample_mips_grad(wn_wang, p / side0, d, d.yx).r;
}

fn wn_view_periodic_filtered(p: vec2<f32>) -> f32 {
    let side0 = f32(WN_MAP_SIDE);
    let d = vec2<f32>(wn_view.scale / side0, 0.0);
    return wn_view_per_mips_grad(p / side0, d, d.yx).r;
}

fn wn_view_edges(p: vec2<f32>, c: vec3<f32>) -> vec3<f32> {
    let s = f32(WN_TILE_SIZE);
    let w = 3.0 * wn_view.scale;
    if (w > s / 6.0) {
        return c;
    }
    let t = floor(p / s);
    let q = p - t * s;
    let e = wn_plane_tile(vec2<i32>(t));
    if (q.x < w) { return WN_VIEW_PALETTE[e.x % 8u]; }
    if (q.x >= s - w) { return WN_VIEW_PALETTE[e.y % 8u]; }
    if (q.y < w) { return WN_VIEW_PALETTE[e.z % 8u]; }
    if (q.y >= s - w) { return WN_VIEW_PALETTE[e.w % 8u]; }
    return c;
}

// Which panel a pixel is in, its local pixel q and plane point p.
struct WnViewPixel {
    wang: bool,
    q: vec2<f32>,
    p: vec2<f32>,
}

fn wn_view_pixel(f: vec2<f32>) -> WnViewPixel {
    let wang = f.x < wn_view.split;
    var q = f;
    if (!wang) {
        q = f - vec2<f32>(wn_view.split, 0.0);
    }
    return WnViewPixel(wang, q, wn_view.centre + (q - 0.5 * wn_view.panel) * wn_view.scale);
}

// One entry point a mode, so a pipeline holds only the sampler it uses.
@fragment
fn wn_view_fs_nearest(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let x = wn_view_pixel(pos.xy);
    var v: f32;
    if (x.wang) {
        v = wn_view_wang_nearest(x.p);
    } else {
        v = wn_view_periodic_nearest(x.p);
    }
    return wn_view_shade(x, v);
}

@fragment
fn wn_view_fs_filtered(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let x = wn_view_pixel(pos.xy);
    var v: f32;
    if (x.wang) {
        v = wn_view_wang_filtered(x.p);
    } else {
        v = wn_view_periodic_filtered(x.p);
    }
    return wn_view_shade(x, v);
}

fn wn_view_shade(x: WnViewPixel, v: f32) -> vec4<f32> {
    let wang = x.wang;
    let p = x.p;
    let q = x.q;
    if (wn_view.raw != 0u) {
        return vec4<f32>(v, 0.0, 0.0, 1.0);
    }
    var c = vec3<f32>(clamp((v - wn_view.range.x) / (wn_view.range.y - wn_view.range.x), 0.0, 1.0));
    if (wn_view.edges != 0u) {
        if (wang) {
            c = wn_view_edges(p, c);
        } else {
            let side = f32(WN_MAP_SIDE);
            let r = abs(p - side * floor(p / side + 0.5));
            if (min(r.x, r.y) < 1.5 * wn_view.scale) {
                c = vec3<f32>(1.0, 0.25, 0.2);
            }
        }
    }
    if (!wang && q.x < 2.0) {
        c = vec3<f32>(0.0);
    }
    return vec4<f32>(c, 1.0);
}
`;
