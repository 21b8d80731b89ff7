// ---------------------------------------------------------------------------------------------
// data_storage.wgsl: the parameter blob as a storage buffer (the runner's choice: one compiled
// pipeline serves every noise, seed and mapping). An exported include replaces this module
// with a constant array.
// ---------------------------------------------------------------------------------------------

@group(0) @binding(0) var<storage, read> wn_blob: array<u32>;

fn wn_u32(i: u32) -> u32 {
    return wn_blob[i];
}
