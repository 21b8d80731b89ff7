// ---------------------------------------------------------------------------------------------
// solid_texture.wgsl: the cube map of solid noise (issue 17) as a 3D texture, read as the Wang
// solid (the CPU's solid::volume::CubeSampler). Needs solid.wgsl before it. WGSL only in the
// exports (textures cannot pass through naga's functions of the other languages).
// ---------------------------------------------------------------------------------------------

// The cube map (cubes of `tile` voxels, K^2 tile a side) sampled as a 3D texture at the solid's
// point `pos` (voxels), with explicit gradients in voxels per pixel: the texture coordinates of
// the point's own cube at its map position, so the hardware's filter reads the map there (as the
// 2D wn_texture_sample; exact with a nearest sampler, within a cube with a linear one: across a
// face the map's neighbour is another cube than the solid's, see wn_solid_texture_trilinear).
fn wn_solid_texture_sample(
    map: texture_3d<f32>,
    smp: sampler,
    s: WnSolid,
    tile: f32,
    pos: vec3<f32>,
    ddx: vec3<f32>,
    ddy: vec3<f32>,
) -> vec4<f32> {
    let t = floor(pos / tile);
    let at = vec3<f32>(wn_solid_cube_position(s, vec3<i32>(t)));
    let side = f32(s.k * s.k) * tile;
    let uvw = (at * tile + (pos - t * tile)) / side;
    return textureSampleGrad(map, smp, uvw, ddx / side, ddy / side);
}

// Voxel `v` of the solid, loaded from its own cube's place in the map (cubes of `tile` voxels).
fn wn_solid_texture_load(map: texture_3d<f32>, s: WnSolid, tile: i32, v: vec3<i32>) -> f32 {
    let t = vec3<i32>(wn_floor_div(v.x, tile), wn_floor_div(v.y, tile), wn_floor_div(v.z, tile));
    let at = vec3<i32>(wn_solid_cube_position(s, t));
    return textureLoad(map, at * tile + (v - t * tile), 0).x;
}

// The solid at point `pos` (voxels, centres at +0.5) filtered trilinearly, seamless across cube
// faces: each of the 8 voxels around it is loaded through the mapping from its own cube, so
// the filter reads the solid's neighbours where the map's would be another cube's (the CPU's
// solid::volume::trilinear over the assembled solid, to rounding). Works on textures that
// are not filterable (R32Float).
fn wn_solid_texture_trilinear(map: texture_3d<f32>, s: WnSolid, tile: i32, pos: vec3<f32>) -> f32 {
    let q = pos - vec3<f32>(0.5);
    let b = floor(q);
    let t = q - b;
    let i = vec3<i32>(b);
    let c000 = wn_solid_texture_load(map, s, tile, i);
    let c100 = wn_solid_texture_load(map, s, tile, i + vec3<i32>(1, 0, 0));
    let c010 = wn_solid_texture_load(map, s, tile, i + vec3<i32>(0, 1, 0));
    let c110 = wn_solid_texture_load(map, s, tile, i + vec3<i32>(1, 1, 0));
    let c001 = wn_solid_texture_load(map, s, tile, i + vec3<i32>(0, 0, 1));
    let c101 = wn_solid_texture_load(map, s, tile, i + vec3<i32>(1, 0, 1));
    let c011 = wn_solid_texture_load(map, s, tile, i + vec3<i32>(0, 1, 1));
    let c111 = wn_solid_texture_load(map, s, tile, i + vec3<i32>(1, 1, 1));
    let y0 = wn_solid_lerp(t.y, wn_solid_lerp(t.x, c000, c100), wn_solid_lerp(t.x, c010, c110));
    let y1 = wn_solid_lerp(t.y, wn_solid_lerp(t.x, c001, c101), wn_solid_lerp(t.x, c011, c111));
    return wn_solid_lerp(t.z, y0, y1);
}
