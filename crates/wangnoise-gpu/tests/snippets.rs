//! Every shader snippet of docs/shaders.md marked `test=` compiles with an exported include in
//! front: WGSL by naga, GLSL ES and HLSL by glslangValidator. (The browser tests,
//! tests/browser/test_snippets.py, run the three.js, GLSL ES and WGSL ones and compare pixels.)

use std::process::Command;
use wangnoise::field::{NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::tiling::MappingSpec;
use wangnoise_shaders::{export_plane, validate_wgsl, Lang, MappingParams, Tables};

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
    let t = TilingSpec { colours: 2, tile_size: 128, band: None };
    export_plane(
        lang,
        &spec,
        t,
        &MappingParams::new(MappingSpec::Pcg, 2, 0),
        "pcg",
        "the docs test",
        Tables::Texture { group: 2, binding: 2 },
    )
    .unwrap()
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
            // Run by tests/browser: the setup commands and the three.js page.
            "setup" | "threejs" => {}
            other => panic!("unknown snippet test '{other}'"),
        }
    }
}
