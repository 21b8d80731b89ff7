//! End-to-end tests of `analyze`, `generate --recipe` and the paper's part of the demo page.

mod common;

use common::*;

use std::path::Path;

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn recipe(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../recipes")
        .join(format!("{name}.toml"))
        .to_str()
        .unwrap()
        .to_string()
}

#[test]
fn analyze_a_map_and_compare_it() {
    let d = tmp("map");
    let (a, b) = (d.join("a.exr"), d.join("b.exr"));
    ok(&["generate", "perlin", "--seed", "5", "-o", s(&a)]);
    ok(&["generate", "perlin", "--seed", "6", "-o", s(&b)]);
    let out = d.join("an");
    let text = ok(&["analyze", s(&d.join("a.json")), "--against", s(&b), "--window", "hann", "-o", s(&out)]);
    assert!(text.contains("repetition index") && text.contains("relative L2"), "{text}");
    for f in [
        "periodogram.png",
        "periodogram-zoom.png",
        "periodogram-against.png",
        "periodogram-diff.png",
        "histogram-diff.png",
        "histogram-diff-normalized.png",
        "histogram-diff-per-bin.png",
        "radial.svg",
        "histogram.svg",
        "autocorrelation.png",
        "report.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let r = json(&out.join("report.json"));
    let against = &r["against"];
    let l2 = against["radial_relative_l2"].as_f64().unwrap();
    let tv = against["histogram_total_variation"].as_f64().unwrap();
    assert!(l2 > 0.0 && l2 < 1.0 && tv > 0.0 && tv < 0.2, "{against}");
    // Two seeds of one noise differ by sampling: within a few times the floor.
    assert!(l2 < 5.0 * against["radial_sampling_floor_l2"].as_f64().unwrap());
    assert_eq!(against["histogram_differences"].as_object().unwrap().len(), 3);
    // A map: seams of the map itself and of a 16x8-tile plane laid from it, and its repetition.
    assert!(r["map_seams"]["seamless_1_5"].as_bool().unwrap());
    assert!(r["seams"]["seamless_1_5"].as_bool().unwrap());
    assert_eq!(r["plane"]["size"], serde_json::json!([2048, 1024]));
    let rep = r["repetition"]["index"].as_f64().unwrap();
    assert!(rep > 0.05 && rep < 0.6, "{rep}");
    let off = &r["repetition"]["offset"];
    assert!(off[0].as_i64().unwrap() % 128 == 0 && off[1].as_i64().unwrap() % 128 == 0, "a tile offset: {off}");
    assert_eq!(r["repetition"]["params"]["min_offset"], 32.0);
    // An image without a sidecar (the map image copied away from its sidecar) is a plane.
    let lone = d.join("lone.exr");
    std::fs::copy(&a, &lone).unwrap();
    let out2 = d.join("an2");
    ok(&["analyze", s(&lone), "--tile-size", "128", "--feature", "20", "-o", s(&out2)]);
    let r2 = json(&out2.join("report.json"));
    assert!(r2.get("plane").is_none() && r2["seams"].is_object());
    assert_eq!(r2["repetition"]["params"]["max_dx"], 256);
}

#[test]
fn analyze_refuses_what_it_cannot_compare() {
    let d = tmp("refuse");
    let (a, b) = (d.join("a.npy"), d.join("b.npy"));
    ok(&["generate", "perlin", "-o", s(&a)]);
    ok(&["generate", "perlin", "--tile-size", "64", "-o", s(&b)]);
    refused(&["analyze", s(&a), "--against", s(&b), "-o", s(&d.join("x"))], &["comparisons need equal sizes"]);
    refused(&["analyze", s(&a), "--range", "1", "-o", s(&d.join("x"))], &["--range"]);
    refused(&["analyze", s(&a), "--plane-tiles", "0x3", "-o", s(&d.join("x"))], &["--plane-tiles"]);
    refused(&["analyze", s(&d.join("missing.json")), "-o", s(&d.join("x"))], &["missing.json"]);
}

#[test]
fn generate_a_recipe_writes_an_rgb_wang_map_with_its_sidecar() {
    let d = tmp("recipe");
    for name in ["marble", "bricks", "cobblestone"] {
        let out = d.join(format!("{name}.png"));
        let text = ok(&["generate", "--recipe", &recipe(name), "-o", s(&out)]);
        assert!(text.contains("RGB"), "{text}");
        let j = json(&d.join(format!("{name}.json")));
        assert_eq!(j["channels"], 3);
        assert_eq!(j["noise"]["kind"], "recipe");
        assert_eq!(j["noise"]["name"], name);
        assert_eq!(j["noise"]["recipe"]["name"], name);
        assert!(j["noise"]["layers"].as_object().unwrap().values().all(|l| l["noise"]["kind"].is_string()));
        assert_eq!((j["width"].as_u64(), j["tiles"].as_array().unwrap().len()), (Some(512), 16));
    }
    // The RGB map analyses through its luma; its plane is seamless.
    let out = d.join("an");
    ok(&["analyze", s(&d.join("bricks.json")), "-o", s(&out)]);
    assert!(json(&out.join("report.json"))["seams"]["seamless_1_5"].as_bool().unwrap());
    // EXR keeps the float values.
    ok(&["generate", "--recipe", &recipe("marble"), "-o", s(&d.join("m.exr"))]);
    assert_eq!(json(&d.join("m.json"))["value"]["encoding"], "exr-f32");
}

#[test]
fn generate_recipe_refusals() {
    let d = tmp("recipe-bad");
    refused(
        &["generate", "perlin", "--recipe", &recipe("marble"), "-o", s(&d.join("x.png"))],
        &["cannot be used with"],
    );
    refused(
        &["generate", "--recipe", &recipe("marble"), "--tile-size", "64", "-o", s(&d.join("x.png"))],
        &["cannot be used with"],
    );
    refused(&["generate", "-o", s(&d.join("x.png"))], &["required"]);
    let bad = d.join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\noutput = \"q\"\n").unwrap();
    refused(&["generate", "--recipe", s(&bad), "-o", s(&d.join("x.png"))], &["bad.toml"]);
    std::fs::write(&bad, "name = \"x\"\noutput = \"p\"\n[patterns.p]\nkind = \"checker\"\nsize = 48\n").unwrap();
    refused(&["generate", "--recipe", s(&bad), "-o", s(&d.join("x.png"))], &["does not divide the tile size 128"]);
    refused(&["generate", "--recipe", s(&d.join("none.toml")), "-o", s(&d.join("x.png"))], &["none.toml"]);
}

/// Every `src="..."` and `href="..."` of the page.
fn links(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            let end = rest.find('"').unwrap();
            out.push(rest[..end].to_string());
            rest = &rest[end..];
        }
    }
    out
}

#[test]
fn demo_reproduces_the_paper_on_a_self_contained_page() {
    let d = tmp("demo");
    ok(&["demo", "-o", s(&d)]);
    let html = std::fs::read_to_string(d.join("index.html")).unwrap();
    for needle in [
        "Table 1: periodograms",
        "Table 2: histograms",
        "Fig. 6: tile patterns",
        "Fig. 7: textures from recipes",
        "Fig. 8: equal area",
        "Every number",
        "<svg",
        "repetition index",
        "(1) Perlin noise",
        "(2) anisotropic Gabor noise",
        "(3) isotropic Gabor noise",
        "(4) better gradient noise",
    ] {
        assert!(html.contains(needle), "page lacks {needle:?}");
    }
    // Self-contained: every link is relative and names a file that exists, but the one to the
    // browser viewer, which `wangnoise view` serves on this machine.
    let l = links(&html);
    assert!(l.len() > 50, "{}", l.len());
    let viewer = l.iter().filter(|l| l.starts_with("http://127.0.0.1:8765/?")).count();
    assert_eq!(viewer, 1, "one link to the viewer");
    for link in &l {
        if link.starts_with('#') || link.starts_with("http://127.0.0.1:8765/?") {
            continue;
        }
        assert!(!link.contains("://") && !link.starts_with('/'), "not relative: {link}");
        assert!(d.join(link).is_file(), "{link} missing");
    }
    // The textures are Wang maps with sidecars.
    for name in ["marble", "bricks", "cobblestone"] {
        assert_eq!(json(&d.join(format!("textures/{name}.json")))["channels"], 3);
    }
    // Fig. 8's plain tiling repeats exactly at its period; the Wang plane does not.
    let row = |label: &str| -> String {
        let i = html.find(label).unwrap_or_else(|| panic!("no row {label}"));
        html[i..i + html[i..].find("</tr>").unwrap()].to_string()
    };
    let plain = row("<td>plain tiling of a 1024x1024 periodic texture</td>");
    assert!(plain.contains("<td>1.0000</td>") && plain.contains("(1024, 0)"), "{plain}");
    let equal = row("<td>plain tiling of a 512x512 periodic texture (equal memory)</td>");
    assert!(equal.contains("<td>1.0000</td>") && equal.contains("(512, 0)"), "{equal}");
    let wang = row("<td>Wang tiling, K = 2, 16 tiles of 128 px, pcg</td>");
    assert!(!wang.contains("<td>1.0000</td>"), "{wang}");
}
