//! `wangnoise bench`: tiny runs of the whole suite (no timed assertion: only that every case
//! was timed, the report's shape, and that the consistency checks hold), and its refusals.

mod common;

use common::*;
use serde_json::Value;

fn positive(v: &Value, what: &str) {
    let x = v.as_f64().unwrap_or_else(|| panic!("{what} is not a number: {v}"));
    assert!(x.is_finite() && x > 0.0, "{what} = {x}");
}

#[test]
fn json_report_of_the_whole_suite_has_every_case_timed_and_every_check_passing() {
    let out = ok(&["bench", "--json", "--size", "64", "--reps", "1", "--warmup", "0", "--threads", "2"]);
    let r: Value = serde_json::from_str(&out).expect("stdout is JSON");
    assert_eq!(r["format"], "wangnoise-bench");
    assert_eq!(r["version"], 1);
    let m = &r["machine"];
    for key in ["cpu", "arch", "wangnoise_simd", "logical_cpus", "rayon_threads", "load_average_start", "build"] {
        assert!(m.get(key).is_some(), "machine lacks {key}");
    }
    for f in ["avx512f", "avx2", "fma"] {
        assert!(m["features"][f].is_boolean(), "features.{f}");
    }
    assert_eq!(r["settings"]["size"], 64);
    assert_eq!(r["settings"]["threads"], serde_json::json!([1, 2]));
    let peers: Vec<&str> = r["peers"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(peers, ["noise-rs", "fastnoise-lite", "simdnoise", "fastnoise2"]);

    let groups = r["groups"].as_array().unwrap();
    let names: Vec<&str> = groups.iter().map(|g| g["name"].as_str().unwrap()).collect();
    for want in ["perlin", "better-gradient", "gabor, 0 impulses", "gabor, 64 impulses", "points: perlin"] {
        assert!(names.contains(&want), "no group {want}: {names:?}");
    }
    assert!(names.iter().any(|n| n.starts_with("perlin fbm")), "{names:?}");
    assert!(names.iter().any(|n| n.starts_with("worley F1")), "{names:?}");
    for g in groups {
        let cases = g["cases"].as_array().unwrap();
        assert!(!cases.is_empty(), "{}", g["name"]);
        for c in cases {
            let what = format!("{} / {}", g["name"], c["variant"]);
            let t = c["timings"].as_array().unwrap();
            assert_eq!(t.len(), 2, "{what}");
            for t in t {
                positive(&t["median_ns_per_sample"], &what);
                positive(&t["min_ns_per_sample"], &what);
                positive(&t["msamples_per_s"], &what);
            }
            positive(&c["speedup"], &what);
        }
        for q in g["ratios"].as_array().unwrap() {
            for v in q["values"].as_array().unwrap() {
                positive(&v["ratio"], &format!("{} / {}", g["name"], q["label"]));
            }
        }
    }
    let perlin = groups.iter().find(|g| g["name"] == "perlin").unwrap();
    let variants: Vec<&str> =
        perlin["cases"].as_array().unwrap().iter().map(|c| c["variant"].as_str().unwrap()).collect();
    for v in
        ["unbounded default", "unbounded optimized", "wang default", "wang optimized", "wang optimized, fresh buffer"]
    {
        assert!(variants.contains(&v), "perlin lacks {v}: {variants:?}");
    }
    assert!(variants.contains(&"noise-rs Perlin") && variants.contains(&"fastnoise-lite Perlin"), "{variants:?}");

    let checks = r["checks"].as_array().unwrap();
    assert!(checks.len() >= 20, "{} checks", checks.len());
    for c in checks {
        assert_eq!(c["pass"], true, "check failed: {c}");
    }
    assert!(checks.iter().any(|c| c["what"].as_str().unwrap().contains("per-pixel Lagae")));
    assert!(checks.iter().any(|c| c["what"].as_str().unwrap().contains("sample_many")));
    assert_eq!(r["all_checks_pass"], true);
    assert!(r["scaling"].is_null() && r["rss"].is_null());
}

#[test]
fn text_report_with_scaling_and_memory_and_the_json_file() {
    let d = tmp("bench");
    let file = d.join("bench.json");
    let args = [
        "bench",
        "--size",
        "64",
        "--reps",
        "1",
        "--warmup",
        "0",
        "--filter",
        "points: perlin",
        "--threads",
        "1",
        "--scaling",
        "--scaling-max",
        "512",
        "--rss",
        "--rss-size",
        "512",
        "-o",
        file.to_str().unwrap(),
    ];
    let text = ok(&args);
    for needle in [
        "# wangnoise bench",
        "CPU features: avx512f",
        "wangnoise SIMD level",
        "## points: perlin",
        "all checks pass: true",
    ] {
        assert!(text.contains(needle), "text lacks {needle:?}:\n{text}");
    }
    assert!(text.contains("Least-squares fit") && text.contains("peak RSS"), "{text}");
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(r["groups"].as_array().unwrap().len(), 1);
    assert_eq!(r["settings"]["threads"], serde_json::json!([1]));
    let s = &r["scaling"];
    assert_eq!(s["sizes"].as_array().unwrap().len(), 2);
    // The slope is a timing: on a loaded machine two one-rep runs can even give a negative one,
    // so only its presence as a number is a property of the report.
    assert!(s["slope_ns_per_pixel"].as_f64().unwrap().is_finite(), "slope {}", s["slope_ns_per_pixel"]);
    assert!(s["r2"].as_f64().unwrap().is_finite());
    let m = &r["rss"];
    assert_eq!(m["output_bytes"], 512 * 512 * 4);
    positive(&m["peak_rss_bytes"], "peak RSS");
    positive(&m["peak_over_output"], "peak / output");
}

#[test]
fn refuses_bad_values_naming_them() {
    refused(&["bench", "--size", "100"], &["--size 100", "multiple of 64"]);
    refused(&["bench", "--size", "16384"], &["--size 16384", "8192"]);
    refused(&["bench", "--reps", "0"], &["--reps 0", "1 to 1000"]);
    refused(&["bench", "--threads", "0"], &["--threads 0", "1 to 1024"]);
    refused(&["bench", "--filter", "nope"], &["'nope'", "groups: perlin"]);
    refused(&["bench", "--scaling", "--scaling-max", "300"], &["300", "power of two"]);
    refused(&["bench", "--rss", "--rss-size", "40000"], &["40000", "multiple of 64", "memory limit"]);
    refused(&["bench", "--size", "abc"], &["abc"]);
}
