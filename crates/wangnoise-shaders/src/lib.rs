//! # wangnoise-shaders
//!
//! The WGSL shader library of wangnoise, kept in `shaders/` at the repository root (the single
//! source of truth), assembled here into modules in a fixed order (WGSL has no `#include`),
//! with the *data modules* that configure it and the export to GLSL, GLSL ES, HLSL and MSL
//! through naga. This crate needs naga only; `wangnoise-gpu` runs the same sources on wgpu.
//!
//! Every function of the library takes its parameters as values (structs such as `WnGabor`,
//! `WnAddr`, `WnMapping`) and reads tables through `wn_table(i)`; a data module defines the
//! field (`wn_noise`, `wn_noise_pixel`), the plane's tile mapping and `wn_table`. Both are
//! printed from one lowering of the CPU's field ([`blob::lower`]):
//! - a specialised module ([`specialise`]): the one noise, fractal and mapping, every parameter
//!   a constant, tables from a bound texture (or constant arrays); what `wangnoise shader`
//!   exports, and what the runner's field kernels run;
//! - the blob (`shaders/interpret.wgsl` over a storage buffer): the tables, mapping and
//!   addressing read at run time, for the runner's hash kernel (one pipeline for every
//!   mapping).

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

/// The hash kernel's data module: the blob's loaders over [`DATA_STORAGE`].
pub const INTERPRET: Source = source!("interpret.wgsl");

/// The runner's compute job and buffers.
pub const KERNELS_IO: Source = source!("kernels_io.wgsl");
/// The runner's field kernels (over a specialised data module).
pub const KERNELS: Source = source!("kernels.wgsl");
/// The runner's hash kernel (over [`INTERPRET`]).
pub const KERNELS_HASH: Source = source!("kernels_hash.wgsl");
/// The runner's render entry points.
pub const RENDER: Source = source!("render.wgsl");

/// Concatenates sources in order, each preceded by a line naming its file.
pub fn concat<'a>(sources: impl IntoIterator<Item = &'a Source>) -> String {
    concat_for(sources, Uses::ALL)
}

/// The parts of the library a specialised module's field and plane can reach. The sources mark
/// the code of each part with a line `// wn:if NAME` before it and `// wn:end` after it
/// (regions may nest); [`concat_for`] leaves out the regions of the parts not used. A branch
/// on a literal is dead code to a compiler, but SwiftShader (Chromium's software WebGL2)
/// compiles it before it folds it: the corner-tile branches alone took a third of a Worley
/// plane's first draw (docs/PERFORMANCE.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Uses {
    /// `corner-tiles`: the plane or a layer has corner tiles.
    pub corner_tiles: bool,
    /// `wang-map`: a layer is addressed as the Wang map itself (map generation).
    pub wang_map: bool,
    /// `unbounded-or-periodic`: a layer is addressed unbounded or periodically.
    pub unbounded_or_periodic: bool,
}

impl Uses {
    /// Every part: the runner's hash kernel, which chooses at run time.
    pub const ALL: Uses = Uses { corner_tiles: true, wang_map: true, unbounded_or_periodic: true };

    /// What `p` reaches.
    pub fn of(p: &GpuProgram) -> Uses {
        let field = |s: &blob::GpuStruct, name: &str| s.fields.iter().find(|f| f.0 == name).map(|f| f.1.bits());
        let kinds: Vec<u32> = p.layers.iter().filter_map(|l| field(&l.address, "kind")).collect();
        let corner = std::iter::once(&p.layout)
            .chain(p.layers.iter().map(|l| &l.address))
            .any(|s| field(s, "corner") == Some(1));
        Uses { corner_tiles: corner, wang_map: kinds.contains(&2), unbounded_or_periodic: kinds.iter().any(|&k| k < 2) }
    }

    fn keeps(&self, part: &str) -> bool {
        match part {
            "corner-tiles" => self.corner_tiles,
            "wang-map" => self.wang_map,
            "unbounded-or-periodic" => self.unbounded_or_periodic,
            other => panic!("shaders/: unknown region `// wn:if {other}`"),
        }
    }

    /// `text` without the regions of the parts not used (every marker line dropped).
    pub fn strip(&self, text: &str) -> String {
        let mut out = String::with_capacity(text.len());
        // The enclosing regions: whether each is kept.
        let mut open: Vec<bool> = Vec::new();
        for line in text.lines() {
            let marker = line.trim_start();
            if let Some(part) = marker.strip_prefix("// wn:if ") {
                open.push(self.keeps(part.trim()));
            } else if marker == "// wn:end" {
                open.pop().expect("shaders/: `// wn:end` without its `// wn:if`");
            } else if open.iter().all(|&k| k) {
                out.push_str(line);
                out.push('\n');
            }
        }
        assert!(open.is_empty(), "shaders/: a `// wn:if` region is not closed");
        out
    }
}

/// [`concat`] of the regions `uses` keeps.
pub fn concat_for<'a>(sources: impl IntoIterator<Item = &'a Source>, uses: Uses) -> String {
    let mut out = String::new();
    for s in sources {
        out.push_str(&format!("// ===== shaders/{} =====\n", s.name));
        out.push_str(&uses.strip(s.text));
    }
    out
}

/// The runner's hash module: blob in a storage buffer, the library, the blob's loaders, the
/// hash kernel.
pub fn compute_module() -> String {
    concat([&DATA_STORAGE].into_iter().chain(LIBRARY.iter()).chain([&INTERPRET, &KERNELS_IO, &KERNELS_HASH]))
}

/// A compute module over a specialised data module (`data`, from [`specialise`] with its
/// tables at `@group(0) @binding(0)`): the library (the parts `uses` keeps) and the point and
/// region kernels.
pub fn specialised_compute_module(data: &str, uses: Uses) -> String {
    format!("{data}\n{}", concat_for(LIBRARY.iter().chain([&KERNELS_IO, &KERNELS]), uses))
}

/// A render module over a specialised data module: the library and the render entries.
pub fn specialised_render_module(data: &str, uses: Uses) -> String {
    format!("{data}\n{}", concat_for(LIBRARY.iter().chain([&RENDER]), uses))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runner_modules_validate() {
        validate_wgsl(&compute_module()).unwrap();
    }

    #[test]
    fn strip_leaves_out_the_regions_of_unused_parts() {
        let text = "a\n// wn:if corner-tiles\nb\n    // wn:if wang-map\nc\n    // wn:end\nd\n// wn:end\ne\n";
        let only_corner = Uses { corner_tiles: true, wang_map: false, unbounded_or_periodic: false };
        assert_eq!(Uses::ALL.strip(text), "a\nb\nc\nd\ne\n");
        assert_eq!(only_corner.strip(text), "a\nb\nd\ne\n");
        let none = Uses { corner_tiles: false, ..only_corner };
        assert_eq!(none.strip(text), "a\ne\n");
        // Every marker in the library pairs up and names a known part.
        for s in LIBRARY.iter() {
            none.strip(s.text);
        }
    }

    #[test]
    fn each_addressing_keeps_what_it_reaches_and_validates() {
        use wangnoise::field::{NoiseKind, NoiseSpec, TilingSpec};
        use wangnoise::tiling::MappingSpec;
        use wangnoise::tiling::TileKind;
        let edge = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
        let corner = TilingSpec { kind: TileKind::Corner, colors: 3, tile_size: 96, ..edge };
        let cases = [
            (
                GpuAddressing::WangPlane(edge),
                Uses { corner_tiles: false, wang_map: false, unbounded_or_periodic: false },
            ),
            (
                GpuAddressing::WangPlane(corner),
                Uses { corner_tiles: true, wang_map: false, unbounded_or_periodic: false },
            ),
            (GpuAddressing::WangMap(edge), Uses { corner_tiles: false, wang_map: true, unbounded_or_periodic: false }),
            (GpuAddressing::WangMap(corner), Uses { corner_tiles: true, wang_map: true, unbounded_or_periodic: false }),
            (GpuAddressing::Unbounded, Uses { corner_tiles: false, wang_map: false, unbounded_or_periodic: true }),
            (
                GpuAddressing::Periodic { period: 256 },
                Uses { corner_tiles: false, wang_map: false, unbounded_or_periodic: true },
            ),
        ];
        for (addressing, want) in cases {
            for name in ["perlin", "gabor", "worley", "better-gradient"] {
                let spec = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 16, 3);
                let colors = if want.corner_tiles { 3 } else { 2 };
                let p = lower(&spec, &addressing, &MappingParams::new(MappingSpec::Pcg, colors, 5)).unwrap();
                assert_eq!(Uses::of(&p), want, "{name} {addressing:?}");
                let data = specialise(&p, Tables::Texture { group: 0, binding: 0 });
                for src in [specialised_compute_module(&data, want), specialised_render_module(&data, want)] {
                    validate_wgsl(&src).unwrap_or_else(|e| panic!("{name} {addressing:?}: {e}"));
                    assert!(!src.contains("wn:if"), "{name} {addressing:?}: a marker left in");
                    // The branches the program cannot take are left out, not only folded by a
                    // compiler (the corner select of `wn_key_in_tile` is no branch and stays).
                    for (used, branch) in [
                        (want.corner_tiles, ".corner != 0u {"),
                        (want.wang_map, "if a.kind == WN_ADDR_WANG_MAP {"),
                        (want.unbounded_or_periodic, "if a.kind == WN_ADDR_UNBOUNDED"),
                    ] {
                        assert_eq!(src.contains(branch), used, "{name} {addressing:?}: `{branch}`");
                    }
                }
            }
        }
    }
}
