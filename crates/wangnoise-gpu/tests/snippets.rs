//! Every shader snippet of docs/shaders.md marked `test=` compiles with an exported include in
//! front: WGSL by naga, GLSL ES and HLSL by glslangValidator. (The browser tests,
//! tests/browser/test_snippets.py, run the three.js, GLSL ES and WGSL ones and compare pixels.)
//! The WGSL (Bevy/wgpu) one also runs here on lavapipe as a material: pixels against the CPU plane.

mod common;
use std::process::Command;
use wangnoise::field::{Addressing, Field, RenderPath};
use wangnoise::field::{NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::raster::{render_map, render_region};
use wangnoise::tiling::MappingSpec;
use wangnoise_shaders::{export, plane_options, validate_wgsl, Lang, MappingParams, Tables};

fn snippets() -> Vec<(String, String)> {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/shaders.md")).unwrap();
    let mut out = Vec::new();
    let mut lines = doc.lines();
    while let Some(l) = lines.next() {
        if let Some(tag) = l.strip_prefix("```").and_then(|i| i.split_once(" test=")).map(|(_, t)| t.to_string()) {
            let body: Vec<&str> = lines.by_ref().take_while(|l| !l.starts_with("```")).collect();
            out.push((tag, body.join("\n") + "\n"));
        }
    }
    out
}

fn include(lang: Lang) -> String {
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 0);
    let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
    let m = MappingParams::new(MappingSpec::Pcg, 2, 0);
    let opts = plane_options(&spec, t, &m, "pcg", "the docs test", Tables::Texture { group: 2, binding: 2 }).unwrap();
    export(lang, &opts).unwrap()
}

fn glslang(name: &str, src: &str, args: &[&str]) {
    if Command::new("glslangValidator").arg("--version").output().is_err() {
        if std::env::var("WANGNOISE_GPU_TESTS").as_deref() == Ok("skip") {
            return;
        }
        panic!("glslangValidator not found: apt-get install glslang-tools (scripts/test.sh does), or set WANGNOISE_GPU_TESTS=skip");
    }
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("shader-snippets");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, src).unwrap();
    let spv = dir.join(format!("{name}.spv"));
    let mut cmd = Command::new("glslangValidator");
    cmd.args(args).arg(&path);
    if args.contains(&"-D") {
        cmd.arg("-V").arg("-o").arg(&spv);
    }
    let o = cmd.output().unwrap();
    assert!(
        o.status.success(),
        "{name}:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn every_marked_snippet_compiles() {
    let s = snippets();
    assert!(s.len() >= 6, "expected the setup, three.js, GLSL ES, WGSL, Unity and Unreal snippets, found {}", s.len());
    for (i, (tag, body)) in s.iter().enumerate() {
        match tag.as_str() {
            "wgsl" => {
                validate_wgsl(&format!("{}\n{body}", include(Lang::Wgsl))).unwrap();
            }
            "glsl-es" => {
                let src = format!(
                    "#version 300 es\nprecision highp float;\nprecision highp int;\n{}\n{body}",
                    include(Lang::GlslEs)
                );
                glslang(&format!("snippet{i}.frag"), &src, &[]);
            }
            "hlsl" => {
                let src = format!(
                    "{}\n{body}\nTexture2D<float4> m : register(t0);\nSamplerState s : register(s0);\nfloat4 main(float4 p : SV_Position) : SV_Target {{\n    float n; float4 c;\n    WangNoise_float(p.xy / 512.0, n);\n    WangSample_float(m, s, p.xy / 512.0, c);\n    return c + n;\n}}\n",
                    include(Lang::Hlsl)
                );
                glslang(&format!("snippet{i}.hlsl"), &src, &["-D", "-S", "frag", "-e", "main"]);
            }
            "hlsl-unreal-body" => {
                let src = format!(
                    "{}\nfloat CustomExpression0(float2 UV) {{\n{body}}}\nfloat4 main(float4 p : SV_Position) : SV_Target {{\n    return CustomExpression0(p.xy / 512.0);\n}}\n",
                    include(Lang::Hlsl)
                );
                glslang(&format!("snippet{i}.hlsl"), &src, &["-D", "-S", "frag", "-e", "main"]);
            }
            // A fragment body reading `map` at `uv` into `sum`.
            "glsl-es-body" => {
                let src = format!(
                    "#version 300 es\nprecision highp float;\nprecision highp int;\n{}\nuniform sampler2D map;\nin vec2 uv;\nout vec4 color;\nvoid main() {{\n{body}    color = sum;\n}}\n",
                    include(Lang::GlslEs)
                );
                glslang(&format!("snippet{i}.frag"), &src, &[]);
            }
            // Run by tests/browser: the setup commands and the three.js page.
            "setup" | "threejs" => {}
            other => panic!("unknown snippet test '{other}'"),
        }
    }
}

/// The WGSL snippet as a material's fragment shader on lavapipe: a full-screen triangle whose
/// uv covers one plane pixel a fragment (the snippet shows uv * 4.0 map widths), the float map
/// at group 2, nearest. Equal to the CPU plane up to the snippet's display mapping 0.5 + 0.5 v
/// (inverted here: within one rounding, 6e-8).
#[test]
fn wgsl_snippet_renders_the_cpus_plane() {
    let Some(g) = common::gpu() else { return };
    let wgsl = &snippets().into_iter().find(|(t, _)| t == "wgsl").expect("the wgsl snippet").1;
    let spec = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 16, 0);
    let t = TilingSpec { colors: 2, tile_size: 128, band: None, ..TilingSpec::default() };
    let m = MappingParams::new(MappingSpec::Pcg, 2, 0);
    let side = t.map_side() as u32;
    let (tx, ty, n) = (3i32, -7i32, 256u32);
    let uv0 = [tx as f32 * 128.0 / (4 * side) as f32, ty as f32 * 128.0 / (4 * side) as f32];
    let span = n as f32 / (4 * side) as f32;
    let vertex = format!(
        "
struct WnTestVs {{ @builtin(position) pos: vec4<f32>, @location(2) uv: vec2<f32> }}
@vertex fn wn_test_vs(@builtin(vertex_index) i: u32) -> WnTestVs {{
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    let uv = vec2<f32>({:?}, {:?}) + p * {span:?};
    return WnTestVs(vec4<f32>(p.x * 2.0 - 1.0, 1.0 - p.y * 2.0, 0.0, 1.0), uv);
}}
",
        uv0[0], uv0[1]
    );
    let src = format!("{}\n{wgsl}{vertex}", include(Lang::Wgsl));
    let field = Field::new(&spec, &Addressing::WangMap(t)).unwrap();
    let map = render_map(&field, &t, RenderPath::Optimized, None);
    let tex = g.map_texture(&map, side, 1);
    let got = g.render_material(&src, "wn_test_vs", "fragment", &tex, n, n);
    let plane = Field::new(&spec, &Addressing::WangPlane(t, m.build().unwrap())).unwrap();
    let want =
        render_region(&plane, tx as i64 * 128, ty as i64 * 128, n as usize, n as usize, RenderPath::Optimized, None);
    let worst = got.iter().zip(&want).map(|(c, w)| ((*c as f64 - 0.5) * 2.0 - *w as f64).abs()).fold(0.0, f64::max);
    assert!(worst <= 1.2e-7, "the WGSL snippet differs from the CPU plane by {worst}");
}
