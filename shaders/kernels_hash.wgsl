// ---------------------------------------------------------------------------------------------
// kernels_hash.wgsl: the runner's hash kernel (after kernels_io.wgsl, whose bindings it uses),
// over the blob's loaders (interpret.wgsl): every hash, mapping and key function on input
// arrays.
// ---------------------------------------------------------------------------------------------

// Four words in, four words out per item; `mode` picks the function.
@compute @workgroup_size(64)
fn wn_hash_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x + gid.y * wn_job.row_stride;
    if i >= wn_job.count {
        return;
    }
    let a = vec4<u32>(wn_input[4u * i], wn_input[4u * i + 1u], wn_input[4u * i + 2u], wn_input[4u * i + 3u]);
    var r = vec4<u32>(0u);
    switch wn_job.mode {
        case 0u: {
            r = vec4<u32>(wn_pcg3d(a.xyz), 0u);
        }
        case 1u: {
            r = vec4<u32>(wn_pcg2d(a.xy), 0u, 0u);
        }
        case 2u: {
            r = wn_md5_words(a);
        }
        case 3u: {
            r = vec4<u32>(wn_bbs(a.x, a.y), wn_wrap(bitcast<i32>(a.z), a.w), wn_hash_color(a.x, a.w), 0u);
        }
        case 4u: {
            // Edge colors of the baked mapping, and the tile's Wei position; with a.w > 0 the
            // tile's variant among a.w in place of the edge color.
            let tx = bitcast<i32>(a.x);
            let ty = bitcast<i32>(a.y);
            let t = wn_plane_tile_at(tx, ty);
            let p = wn_tile_position(t);
            let last = select(wn_plane_edge(tx, ty, a.z), wn_plane_variant(tx, ty, a.w), a.w > 0u);
            r = vec4<u32>(t.x | (t.y << 8u) | (t.z << 16u) | (t.w << 24u), p.x, p.y, last);
        }
        case 5u: {
            r = vec4<u32>(wn_pair_index(a.x, a.y), wn_pair_at(a.z).x, wn_pair_at(a.z).y, 0u);
        }
        case 6u: {
            // Exact f64: x/2^32, and the product of two such.
            let p = wn_f64_mul(wn_f64_unit(a.x), wn_f64_unit(a.y));
            let u = wn_f64_unit(a.z);
            r = vec4<u32>(p, u);
        }
        case 8u: {
            var state = a.x;
            var n = 0u;
            if a.w == 0u {
                n = wn_gabor_count(a.yz, &state);
            } else {
                n = wn_worley_count(WnWorley(bitcast<f32>(a.y), 1u, 0u, 0u, 0u, 0u, 0u), &state);
            }
            r = vec4<u32>(n, state, 0u, 0u);
        }
        default: {
            let k = wn_key(wn_addr_load(wn_u32(wn_u32(0u) + 3u) + 2u), bitcast<i32>(a.x), bitcast<i32>(a.y));
            r = vec4<u32>(bitcast<u32>(k.x), bitcast<u32>(k.y), 0u, 0u);
        }
    }
    wn_output[4u * i] = r.x;
    wn_output[4u * i + 1u] = r.y;
    wn_output[4u * i + 2u] = r.z;
    wn_output[4u * i + 3u] = r.w;
}

