// ---------------------------------------------------------------------------------------------
// kernels.wgsl: compute entry points of the runner (crates/wangnoise-gpu): the field at
// points, and regions of pixels (the Wang map itself, or any region of the plane by direct
// evaluation), over a specialised data module; their job and buffers are in kernels_io.wgsl,
// the hash kernel in kernels_hash.wgsl.
// ---------------------------------------------------------------------------------------------

// The field at points (x, y) in pixels, given as f32 bits.
@compute @workgroup_size(64)
fn wn_points_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x + gid.y * wn_job.row_stride;
    if i >= wn_job.count {
        return;
    }
    let p = vec2<f32>(bitcast<f32>(wn_input[2u * i]), bitcast<f32>(wn_input[2u * i + 1u]));
    wn_output[i] = bitcast<u32>(wn_noise(p));
}

// A width x height region of pixels whose top-left pixel is `origin`: the Wang map when the
// blob's field has Wang map addressing and origin (0, 0).
@compute @workgroup_size(8, 8)
fn wn_region_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    if gid.x >= wn_job.width || gid.y >= wn_job.height {
        return;
    }
    let px = wn_job.origin + vec2<i32>(gid.xy);
    wn_output[gid.y * wn_job.width + gid.x] = bitcast<u32>(wn_noise_pixel(px));
}
