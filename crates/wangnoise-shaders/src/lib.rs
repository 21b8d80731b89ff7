//! # wangnoise-shaders
//!
//! The WGSL shader library of wangnoise, kept in `shaders/` at the repository root (the single
//! source of truth), assembled here into modules in a fixed order (WGSL has no `#include`),
//! with the *data modules* that configure it and the export to GLSL, GLSL ES, HLSL and MSL
//! through naga. This crate needs naga only; `wangnoise-gpu` runs the same sources on wgpu.
//!
//! Every function of the library takes its parameters as values (structs such as `WnGabor`,
//! `WnAddr`, `WnMapping`) and reads tables through `wn_table(i)`; a data module defines the
//! field (`wn_noise`, `wn_noise_pixel`), the plane's tile mapping and `wn_table`. Two exist,
//! both printed from one lowering of the CPU's field ([`blob::lower`]):
//! - the runner's interpreter (`shaders/interpret.wgsl` over a storage-buffer blob): one
//!   compiled pipeline serves every noise, seed and mapping;
//! - a specialised module ([`specialise`]): the one noise, fractal and mapping, every parameter
//!   a constant, tables from a bound texture (or constant arrays); what `wangnoise shader`
//!   exports.

pub mod blob;
pub mod export;
pub mod specialise;

pub use blob::{build_blob, lower, GpuAddressing, GpuProgram, MappingParams};
pub use export::{bake_solid, export, plane_options, validate_wgsl, ExportOptions, Lang};
pub use specialise::{specialise, Tables, TABLE_WIDTH};

/// One WGSL source file of `shaders/`.
#[derive(Debug, Clone, Copy)]
pub struct Source {
    pub name: &'static str,
    pub text: &'static str,
}

macro_rules! source {
    ($name:literal) => {
        Source { name: $name, text: include_str!(concat!("../../../shaders/", $name)) }
    };
}

/// The parameter blob as a storage buffer at `@group(0) @binding(0)` (the runner).
pub const DATA_STORAGE: Source = source!("data_storage.wgsl");

/// Solid noise on Wang cubes (issue 17): cube mappings, the 3D key scheme and the 3D noises
/// (Perlin, better gradient, Worley) on the Wang solid. After `worley.wgsl`.
pub const SOLID: Source = source!("solid.wgsl");

/// The cube map's 3D-texture samplers (after [`SOLID`]).
pub const SOLID_TEXTURE: Source = source!("solid_texture.wgsl");

/// The library proper, in dependency order: every function, no entry points, no bindings.
pub const LIBRARY: [Source; 12] = [
    source!("hash.wgsl"),
    source!("tiling.wgsl"),
    source!("address.wgsl"),
    source!("perlin.wgsl"),
    source!("better_gradient.wgsl"),
    source!("gabor.wgsl"),
    source!("worley.wgsl"),
    SOLID,
    source!("fbm.wgsl"),
    source!("sample_map.wgsl"),
    source!("sample_texture.wgsl"),
    SOLID_TEXTURE,
];

/// The library without the texture-taking functions of `sample_texture.wgsl` and
/// `solid_texture.wgsl` (the non-WGSL exports write the 2D sampler in their own syntax).
pub fn library_without_textures() -> impl Iterator<Item = &'static Source> {
    LIBRARY.iter().filter(|s| s.name != "sample_texture.wgsl" && s.name != SOLID_TEXTURE.name)
}

/// The library's functions that need no field from a data module (only `wn_table` and the
/// plane's mapping): through [`SOLID`], then [`SOLID_TEXTURE`]; what tests of the solid run.
pub fn solid_library() -> String {
    let through_solid = LIBRARY.iter().take_while(|s| s.name != "fbm.wgsl");
    concat(through_solid.chain([&SOLID_TEXTURE]))
}

/// The runner's interpreter: the data module over the blob of [`DATA_STORAGE`].
pub const INTERPRET: Source = source!("interpret.wgsl");

/// The runner's compute entry points (over any data module).
pub const KERNELS: Source = source!("kernels.wgsl");
/// The runner's hash kernel (over the interpreter).
pub const KERNELS_HASH: Source = source!("kernels_hash.wgsl");
/// The runner's render entry points.
pub const RENDER: Source = source!("render.wgsl");

/// Concatenates sources in order, each preceded by a line naming its file.
pub fn concat<'a>(sources: impl IntoIterator<Item = &'a Source>) -> String {
    let mut out = String::new();
    for s in sources {
        out.push_str(&format!("// ===== shaders/{} =====\n", s.name));
        out.push_str(s.text);
        if !s.text.ends_with('\n') {
            out.push('\n');
        }
    }
    out
}

/// The runner's compute module: blob in a storage buffer, the library, the interpreter, the
/// kernels.
pub fn compute_module() -> String {
    concat([&DATA_STORAGE].into_iter().chain(LIBRARY.iter()).chain([&INTERPRET, &KERNELS, &KERNELS_HASH]))
}

/// The runner's render module: blob in a storage buffer, the library, the interpreter, the
/// render entries.
pub fn render_module() -> String {
    concat([&DATA_STORAGE].into_iter().chain(LIBRARY.iter()).chain([&INTERPRET, &RENDER]))
}

/// A compute module over a specialised data module (`data`, from [`specialise`] with its
/// tables at `@group(0) @binding(0)`): the library and the point and region kernels.
pub fn specialised_compute_module(data: &str) -> String {
    format!("{data}\n{}", concat(LIBRARY.iter().chain([&KERNELS])))
}

/// A render module over a specialised data module: the library and the render entries.
pub fn specialised_render_module(data: &str) -> String {
    format!("{data}\n{}", concat(LIBRARY.iter().chain([&RENDER])))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runner_modules_validate() {
        validate_wgsl(&compute_module()).unwrap();
        validate_wgsl(&render_module()).unwrap();
    }
}
