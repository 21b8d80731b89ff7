// The peer of the benchmark: glsl-noise's classic 2D Perlin noise `cnoise` (npm package
// glsl-noise 0.0.0, classic/2d.glsl: Stefan Gustavson 2011, MIT license,
// https://github.com/ashima/webgl-noise), transliterated line for line from GLSL to WGSL so
// wgpu can run it. The browser benchmark (tests/browser/bench.js) runs the GLSL original.

fn peer_mod289(x: vec4<f32>) -> vec4<f32> {
    return x - floor(x * (1.0 / 289.0)) * 289.0;
}

fn peer_permute(x: vec4<f32>) -> vec4<f32> {
    return peer_mod289(((x * 34.0) + 1.0) * x);
}

fn peer_taylor_inv_sqrt(r: vec4<f32>) -> vec4<f32> {
    return 1.79284291400159 - 0.85373472095314 * r;
}

fn peer_fade(t: vec2<f32>) -> vec2<f32> {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

fn cnoise(P: vec2<f32>) -> f32 {
    var Pi = floor(P.xyxy) + vec4<f32>(0.0, 0.0, 1.0, 1.0);
    let Pf = fract(P.xyxy) - vec4<f32>(0.0, 0.0, 1.0, 1.0);
    Pi = peer_mod289(Pi);
    let ix = Pi.xzxz;
    let iy = Pi.yyww;
    let fx = Pf.xzxz;
    let fy = Pf.yyww;
    let i = peer_permute(peer_permute(ix) + iy);
    var gx = fract(i * (1.0 / 41.0)) * 2.0 - 1.0;
    let gy = abs(gx) - 0.5;
    let tx = floor(gx + 0.5);
    gx = gx - tx;
    var g00 = vec2<f32>(gx.x, gy.x);
    var g10 = vec2<f32>(gx.y, gy.y);
    var g01 = vec2<f32>(gx.z, gy.z);
    var g11 = vec2<f32>(gx.w, gy.w);
    let norm = peer_taylor_inv_sqrt(vec4<f32>(dot(g00, g00), dot(g01, g01), dot(g10, g10), dot(g11, g11)));
    g00 *= norm.x;
    g01 *= norm.y;
    g10 *= norm.z;
    g11 *= norm.w;
    let n00 = dot(g00, vec2<f32>(fx.x, fy.x));
    let n10 = dot(g10, vec2<f32>(fx.y, fy.y));
    let n01 = dot(g01, vec2<f32>(fx.z, fy.z));
    let n11 = dot(g11, vec2<f32>(fx.w, fy.w));
    let fade_xy = peer_fade(Pf.xy);
    let n_x = mix(vec2<f32>(n00, n01), vec2<f32>(n10, n11), fade_xy.x);
    let n_xy = mix(n_x.x, n_x.y, fade_xy.y);
    return 2.3 * n_xy;
}
