//! # wangnoise-shaders
//!
//! The WGSL shader library of wangnoise, kept in `shaders/` at the repository root (the single
//! source of truth), assembled here into modules in a fixed order (WGSL has no `#include`),
//! with the *parameter blob* that configures it and the export to GLSL, GLSL ES, HLSL and MSL
//! through naga. This crate needs naga only; `wangnoise-gpu` runs the same sources on wgpu.
//!
//! Every function of the library reads its parameters (noise kind, cell sizes, octave
//! amplitudes, permutation tables, the tile mapping) from one array of `u32` words through
//! `wn_u32(i)`. The runner binds it as a storage buffer, so one compiled pipeline serves every
//! noise, seed and mapping; an exported include bakes it in as a constant array. [`blob`]
//! writes it from the same parameter types the CPU library uses, so both evaluate the same
//! function.

pub mod blob;
pub mod export;

pub use blob::{build_blob, GpuAddressing, MappingParams};
pub use export::{export, export_plane, validate_wgsl, ExportOptions, Lang};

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

/// The library proper, in dependency order: every function, no entry points, no bindings.
pub const LIBRARY: [Source; 10] = [
    source!("hash.wgsl"),
    source!("tiling.wgsl"),
    source!("address.wgsl"),
    source!("perlin.wgsl"),
    source!("better_gradient.wgsl"),
    source!("gabor.wgsl"),
    source!("worley.wgsl"),
    source!("fbm.wgsl"),
    source!("sample_map.wgsl"),
    source!("sample_texture.wgsl"),
];

/// The library without the texture-taking functions of `sample_texture.wgsl` (which the
/// non-WGSL exports write in their own syntax).
pub fn library_without_textures() -> impl Iterator<Item = &'static Source> {
    LIBRARY.iter().filter(|s| s.name != "sample_texture.wgsl")
}

/// The runner's compute entry points.
pub const KERNELS: Source = source!("kernels.wgsl");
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

/// The runner's compute module: blob in a storage buffer, the library, the kernels.
pub fn compute_module() -> String {
    concat(std::iter::once(&DATA_STORAGE).chain(LIBRARY.iter()).chain(std::iter::once(&KERNELS)))
}

/// The runner's render module: blob in a storage buffer, the library, the render entries.
pub fn render_module() -> String {
    concat(std::iter::once(&DATA_STORAGE).chain(LIBRARY.iter()).chain(std::iter::once(&RENDER)))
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
