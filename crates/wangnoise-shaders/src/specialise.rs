//! Specialised data modules: the one field of a [`GpuProgram`] as WGSL with every parameter a
//! constant. The noise function, the tile mapping's edge function and the octaves are chosen
//! here, at generation time; the parameter structs are written as constructors of literals at
//! each call, so a compiler sees constants only. Tables (permutations, gradients, mapping
//! tables) are read from a bound `texture_2d<u32>` of [`TABLE_WIDTH`] texels a row, or from
//! constant arrays in the code; a field and mapping without tables (Gabor and Worley under the
//! pcg, md5 or bbs mappings) binds nothing. (Olano's noise has an arithmetic hash, but its
//! gradients are a table.)
//!
//! The module defines what the library asks of a data module: `wn_table`, `wn_plane_edge`,
//! `wn_plane_variant`, `wn_plane_colors`, `wn_plane_layout`, `wn_plane_map_tile`, `wn_noise` and
//! `wn_noise_pixel`.

use crate::blob::{GpuProgram, GpuStruct, Tag, Word};
use std::fmt::Write as _;

/// Texels a row of the table texture (a power of two: the shader splits an index with a mask
/// and a shift). 2^20 words (the largest permutation table) make 1024 rows, within every
/// WebGL2 limit.
pub const TABLE_WIDTH: u32 = 1024;

/// Where a specialised module reads its tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tables {
    /// An R32Uint `texture_2d<u32>` at this group and binding, word `i` at texel
    /// `(i % TABLE_WIDTH, i / TABLE_WIDTH)` ([`table_texels`]).
    Texture { group: u32, binding: u32 },
    /// Constant arrays in the code: nothing to bind, but large tables (a few hundred words and
    /// more) compile slowly. `private` writes a WGSL `var<private>` array (naga and drivers
    /// copy a dynamically indexed WGSL `const` array at every use), otherwise a `const` one
    /// (what the translated languages get).
    Inline { private: bool },
}

/// The table texture's texels, padded with zeros to whole rows, and its height.
pub fn table_texels(p: &GpuProgram) -> (Vec<u32>, u32) {
    let rows = (p.tables.len() as u32).div_ceil(TABLE_WIDTH).max(1);
    let mut t = p.tables.clone();
    t.resize((rows * TABLE_WIDTH) as usize, 0);
    (t, rows)
}

fn u32_lit(v: u32) -> String {
    format!("{v}u")
}

/// An f32 literal that parses back to the same bits (Rust prints the shortest such decimal).
fn f32_lit(v: f32) -> String {
    let s = format!("{v:?}");
    debug_assert_eq!(s.parse::<f32>().map(f32::to_bits), Ok(v.to_bits()));
    format!("{s}f")
}

fn word_lit(w: Word) -> String {
    match w {
        Word::U(v) => u32_lit(v),
        Word::I(v) => format!("{v}i"),
        Word::F(v) => f32_lit(v),
    }
}

/// `Name(lit, lit, ...)`.
fn constructor(s: &GpuStruct) -> String {
    let args: Vec<String> = s.fields.iter().map(|(_, w)| word_lit(*w)).collect();
    format!("{}({})", s.name, args.join(", "))
}

/// `Name: field value, ...` for a comment.
fn described(s: &GpuStruct) -> String {
    let fields: Vec<String> = s
        .fields
        .iter()
        .map(|(n, w)| match w {
            Word::U(v) => format!("{n} {v}"),
            Word::I(v) => format!("{n} {v}"),
            Word::F(v) => format!("{n} {v:?}"),
        })
        .collect();
    format!("{}: {}", s.name, fields.join(", "))
}

fn tables_module(p: &GpuProgram, tables: Tables) -> String {
    let mut s = String::new();
    if p.tables.is_empty() {
        s.push_str("// This noise and tile mapping read no tables: nothing to bind.\n");
        s.push_str("fn wn_table(i: u32) -> u32 {\n    return 0u;\n}\n");
        return s;
    }
    match tables {
        Tables::Texture { group, binding } => {
            let _ = writeln!(
                s,
                "// The tables ({} words): bind an R32Uint texture of {TABLE_WIDTH} x {} texels holding them, word i at\n// texel (i % {TABLE_WIDTH}, i / {TABLE_WIDTH}) (`wangnoise shader --tables-out`).",
                p.tables.len(),
                table_texels(p).1
            );
            let _ = writeln!(s, "@group({group}) @binding({binding}) var wn_tables: texture_2d<u32>;");
            let _ = writeln!(
                s,
                "fn wn_table(i: u32) -> u32 {{\n    return textureLoad(wn_tables, vec2<u32>(i & {}u, i >> {}u), 0).x;\n}}",
                TABLE_WIDTH - 1,
                TABLE_WIDTH.trailing_zeros()
            );
        }
        Tables::Inline { private } => {
            let n = p.tables.len();
            let _ = writeln!(s, "// The tables ({n} words), in the code: nothing to bind.");
            if private {
                let _ = writeln!(s, "var<private> WN_TABLES: array<u32, {n}> = array<u32, {n}>(");
            } else {
                let _ = writeln!(s, "const WN_TABLES = array<u32, {n}>(");
            }
            let words: Vec<String> = p.tables.iter().map(|&w| u32_lit(w)).collect();
            for chunk in words.chunks(12) {
                let _ = writeln!(s, "    {},", chunk.join(", "));
            }
            s.push_str(");\n\nfn wn_table(i: u32) -> u32 {\n    return WN_TABLES[i];\n}\n");
        }
    }
    s
}

fn mapping_module(p: &GpuProgram) -> String {
    let m = &p.mapping;
    // The tile kind is chosen here, so a sampler of edge tiles reads no table (the corner
    // layout's is a table: with corner tiles even a pcg sampler binds the tables).
    let corner = p.layout.fields.iter().any(|f| *f == ("corner", Word::U(1)));
    let place = if corner {
        "wn_corner_position(a, wn_addr_corners(a, tx, ty))"
    } else {
        "wn_tile_position(wn_plane_tile_at(tx, ty))"
    };
    let map_tile = format!(
        "// Map position of the tile laid at plane tile (tx, ty), in its variant's copy.\nfn wn_plane_map_tile(tx: i32, ty: i32) -> vec2<u32> {{\n    let a = wn_plane_layout();\n    return wn_addr_copy(a, tx, ty, {place});\n}}\n"
    );
    // Only the variant function the plane needs (none for one variant): the general one holds
    // md5, whose code SwiftShader takes a second to compile even where it never runs.
    let variants = p.layout.fields.iter().find(|f| f.0 == "v").map_or(1, |f| if let Word::U(v) = f.1 { v } else { 1 });
    let variant = match (variants, m.tag) {
        (0 | 1, _) => "0u".to_string(),
        (_, Tag::MappingMd5) => format!("wn_variant_md5({}, tx, ty, v)", constructor(&m.params)),
        _ => format!("wn_variant_pcg({}, tx, ty, v)", constructor(&m.params)),
    };
    map_tile
        + &format!(
        "// The plane's tile mapping ({}).\nfn wn_plane_edge(tx: i32, ty: i32, axis: u32) -> u32 {{\n    return {}({}, tx, ty, axis);\n}}\n\nfn wn_plane_variant(tx: i32, ty: i32, v: u32) -> u32 {{\n    return {variant};\n}}\n\nfn wn_plane_colors() -> u32 {{\n    return {};\n}}\n\n// The plane's tiling, where the map samplers place tiles ({}).\nfn wn_plane_layout() -> WnAddr {{\n    return {};\n}}\n",
        described(&m.params),
        m.tag.function(),
        constructor(&m.params),
        u32_lit(p.colors),
        described(&p.layout),
        constructor(&p.layout)
    )
}

/// The field: one function per octave, and `wn_noise` / `wn_noise_pixel` summing them in the
/// CPU's order (`acc += amp * shape(v)`, then `acc * norm`).
fn field_module(p: &GpuProgram) -> String {
    let mut s = String::new();
    for (i, l) in p.layers.iter().enumerate() {
        let _ = writeln!(
            s,
            "// Octave {i}: cell {} px, amplitude {:?}; {}; {}.",
            l.cell,
            l.amp,
            described(&l.noise.params),
            described(&l.address)
        );
        let _ = writeln!(
            s,
            "fn wn_octave_{i}(c: WnCellPos) -> f32 {{\n    return {}({}, {}, c.cell, c.f);\n}}\n",
            l.noise.tag.function(),
            constructor(&l.noise.params),
            constructor(&l.address)
        );
    }
    let shape = |v: String| if p.mode == 2 { format!("abs({v})") } else { v };
    for (name, arg, pos) in
        [("wn_noise", "p: vec2<f32>", "wn_pos_at(p, "), ("wn_noise_pixel", "px: vec2<i32>", "wn_pos_pixel(px, ")]
    {
        let _ = writeln!(s, "fn {name}({arg}) -> f32 {{\n    var acc = 0.0f;");
        for (i, l) in p.layers.iter().enumerate() {
            let v = shape(format!("wn_octave_{i}({pos}{}))", u32_lit(l.cell)));
            let _ = writeln!(s, "    acc += {} * {v};", f32_lit(l.amp));
        }
        let _ = writeln!(s, "    return acc * {};\n}}\n", f32_lit(p.norm));
    }
    s
}

/// The specialised data module of `p`, reading its tables as `tables` says.
pub fn specialise(p: &GpuProgram, tables: Tables) -> String {
    let mut s = String::from("// ===== specialised data module (crates/wangnoise-shaders/src/specialise.rs) =====\n");
    s.push_str(&tables_module(p, tables));
    s.push('\n');
    s.push_str(&mapping_module(p));
    s.push('\n');
    s.push_str(&field_module(p));
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blob::{lower, GpuAddressing, MappingParams};
    use crate::validate_wgsl;
    use wangnoise::field::{Fractal, FractalMode, NoiseKind, NoiseSpec, TilingSpec};
    use wangnoise::tiling::MappingSpec;

    fn program(name: &str, mapping: MappingSpec) -> GpuProgram {
        let mut spec = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 16, 3);
        spec.fractal = Fractal { mode: FractalMode::Turbulence, octaves: 2, lacunarity: 2, gain: 0.5 };
        let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
        lower(&spec, &GpuAddressing::WangPlane(t), &MappingParams::new(mapping, 2, 5)).unwrap()
    }

    #[test]
    fn every_noise_specialises_to_valid_wgsl_without_the_interpreter() {
        for name in NoiseKind::NAMES {
            for tables in [Tables::Texture { group: 0, binding: 0 }, Tables::Inline { private: true }] {
                let p = program(name, MappingSpec::Perm { n: 16 });
                let data = specialise(&p, tables);
                let src = crate::specialised_compute_module(&data, crate::Uses::of(&p));
                validate_wgsl(&src).unwrap_or_else(|e| panic!("{name}: {e}"));
                assert!(!src.contains("wn_u32"), "{name}: the specialised module reads a blob");
                // Only this noise's function is called, with constants.
                assert!(data.contains(&format!("return {}(", p.layers[0].noise.tag.function())), "{name}");
                assert!(data.contains("abs(wn_octave_1("), "{name}: turbulence");
            }
        }
    }

    #[test]
    fn tables_are_bound_only_when_there_are_some() {
        let olano = program("olano", MappingSpec::Pcg);
        // Olano's hash is arithmetic, but its gradients are a table.
        assert!(specialise(&olano, Tables::Texture { group: 1, binding: 4 })
            .contains("@group(1) @binding(4) var wn_tables: texture_2d<u32>;"));
        let gabor = program("gabor", MappingSpec::Md5);
        let s = specialise(&gabor, Tables::Texture { group: 1, binding: 4 });
        assert!(!s.contains("@binding") && s.contains("nothing to bind"), "{s}");
        let (texels, rows) = table_texels(&olano);
        assert_eq!(texels.len() as u32, rows * TABLE_WIDTH);
        assert_eq!(&texels[..olano.tables.len()], &olano.tables[..]);
    }

    #[test]
    fn float_literals_keep_their_bits() {
        for v in [0.6f32, 1.0, 1e-5, -0.0013888889, 4.7794773e-14, 0.99999994, 3.4e38] {
            let l = f32_lit(v);
            assert_eq!(l.trim_end_matches('f').parse::<f32>().unwrap().to_bits(), v.to_bits(), "{l}");
        }
    }
}
