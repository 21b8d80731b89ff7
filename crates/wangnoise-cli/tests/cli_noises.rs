//! End-to-end tests of every noise through the `wangnoise` binary: `generate` with each noise's
//! parameters, the sidecar's `noise` object, `plane --from` against direct evaluation, `sample`,
//! and refusals of bad parameter values.

mod common;

use common::*;

use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise_io::{read_image, read_map, Format, ValueRange};

/// The bandwidth whose kernel radius is 8 pixels, written to full precision.
const A_FOR_8: &str = "0.12206371280964806";

/// Every noise with non-default values for each of its parameters, and what the sidecar's
/// `noise` object must then say.
fn cases() -> Vec<(&'static str, Vec<&'static str>, serde_json::Value)> {
    use serde_json::json;
    vec![
        ("perlin", vec!["--table", "reference"], json!({"kind": "perlin", "table": "reference"})),
        ("perlin-xor", vec![], json!({"kind": "perlin-xor"})),
        ("perlin-hash", vec![], json!({"kind": "perlin-hash"})),
        ("olano", vec!["--modulus", "101"], json!({"kind": "olano", "modulus": 101})),
        (
            "gabor",
            vec!["--magnitude", "2", "--a", A_FOR_8, "--f0", "0.1", "--omega0", "-0.5", "--impulses", "12"],
            json!({"kind": "gabor", "magnitude": 2.0, "a": 0.12206371280964806, "f0": 0.1, "omega0": -0.5,
                   "impulses": 12.0}),
        ),
        (
            "gabor-isotropic",
            vec!["--f0", "0.05", "--impulses", "8"],
            json!({"kind": "gabor-isotropic", "magnitude": 1.0, "a": null, "f0": 0.05, "impulses": 8.0}),
        ),
        (
            "worley",
            // Reach 1 (4 fixed points, Chebyshev): 3 cells a tile suffice, and the map has 4.
            vec!["--points", "4", "--fixed-count", "--metric", "chebyshev", "--worley-output", "f2-f1"],
            json!({"kind": "worley", "points": 4.0, "poisson": false, "metric": "chebyshev", "output": "f2-f1"}),
        ),
        ("better-gradient", vec![], json!({"kind": "better-gradient"})),
    ]
}

const GEOMETRY: [&str; 6] = ["--tile-size", "32", "--cell-size", "8", "--seed", "5"];

fn with<'a>(head: &[&'a str], tail: &[&'a str]) -> Vec<&'a str> {
    head.iter().chain(tail).copied().collect()
}

#[test]
fn every_noise_generates_reads_back_and_records_its_parameters() {
    let d = tmp("gen");
    for (name, flags, want) in cases() {
        let npy = d.join(format!("{name}.npy"));
        ok(&with(&with(&["generate", name, "-o", npy.to_str().unwrap()], &GEOMETRY), &flags));
        let map = read_map(d.join(format!("{name}.json"))).unwrap();
        assert_eq!((map.image.width, map.image.height, map.image.channels), (128, 128, 1), "{name}");
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join(format!("{name}.json"))).unwrap()).unwrap();
        let noise = &json["noise"];
        for (k, v) in want.as_object().unwrap() {
            assert_eq!(&noise[k], v, "{name}: sidecar noise.{k}");
        }
        // The sidecar alone reproduces the map: the library renders the same values from it.
        let kind: NoiseKind = serde_json::from_value(noise.clone()).unwrap();
        assert_eq!(kind.name(), name);
        let spec = NoiseSpec::new(kind, 8, 5);
        let t = TilingSpec { colors: 2, tile_size: 32, band: None, ..TilingSpec::default() };
        let f = Field::new(&spec, &Addressing::WangMap(t)).unwrap();
        let want = wangnoise::raster::render_map(&f, &t, RenderPath::Default, None);
        assert!(map.image.data.iter().zip(&want).all(|(a, b)| a.to_bits() == b.to_bits()), "{name}: map differs");
        let (lo, hi) = spec.noise.nominal_range();
        assert_eq!((json["value"]["min"].as_f64(), json["value"]["max"].as_f64()), (Some(lo as f64), Some(hi as f64)));
        // A 16-bit PNG of the same map holds the same values to its quantisation step.
        let png = d.join(format!("{name}-16.png"));
        ok(&with(&with(&["generate", name, "-o", png.to_str().unwrap()], &GEOMETRY), &flags));
        let p = read_map(d.join(format!("{name}-16.json"))).unwrap();
        let step = (hi - lo) / 65535.0;
        assert!(p.image.data.iter().zip(&want).all(|(a, b)| (a - b.clamp(lo, hi)).abs() <= step), "{name}: PNG16");
    }
}

#[test]
fn every_noise_plane_from_its_map_equals_the_direct_plane() {
    let d = tmp("plane");
    for (name, flags, _) in cases() {
        let map = d.join(format!("{name}.exr"));
        ok(&with(&with(&["generate", name, "-o", map.to_str().unwrap()], &GEOMETRY), &flags));
        let (from, direct) = (d.join(format!("{name}-from.npy")), d.join(format!("{name}-direct.npy")));
        let region = ["--tiles", "5x3", "--origin", "-2,1", "--mapping", "md5"];
        ok(&with(
            &with(
                &["plane", "--from", d.join(format!("{name}.json")).to_str().unwrap(), "-o", from.to_str().unwrap()],
                &region,
            ),
            &[],
        ));
        ok(&with(&with(&with(&["plane", name, "-o", direct.to_str().unwrap()], &region), &GEOMETRY), &flags));
        let r = ValueRange::new(-1.0, 1.0).unwrap();
        let a = read_image(&from, Format::Npy, r).unwrap();
        let b = read_image(&direct, Format::Npy, r).unwrap();
        assert_eq!((a.width, a.height), (160, 96), "{name}");
        assert!(
            a.data.iter().zip(&b.data).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}: the plane read from the map differs from direct evaluation"
        );
        // Edge overlays work for every noise.
        let e = d.join(format!("{name}-edges.png"));
        ok(&with(
            &with(&["plane", name, "--show-edges", "--tiles", "2x2", "-o", e.to_str().unwrap()], &GEOMETRY),
            &flags,
        ));
        assert!(e.exists());
    }
}

#[test]
fn every_noise_samples_its_map_pixels_and_3d_points_where_it_has_them() {
    let d = tmp("sample");
    for (name, flags, _) in cases() {
        let npy = d.join(format!("{name}.npy"));
        ok(&with(&with(&["generate", name, "-o", npy.to_str().unwrap()], &GEOMETRY), &flags));
        let m = read_map(d.join(format!("{name}.json"))).unwrap();
        let pts = [(0usize, 0usize), (31, 5), (100, 77), (127, 127)];
        let points: Vec<String> = pts.iter().map(|(x, y)| format!("{x}.5,{y}.5")).collect();
        let mut args = with(&with(&["sample", name, "--addressing", "wang-map"], &GEOMETRY), &flags);
        args.extend(points.iter().map(|s| s.as_str()));
        let out = ok(&args);
        for (line, (x, y)) in out.lines().zip(pts) {
            let v: f32 = line.parse().unwrap();
            assert_eq!(v, m.image.data[y * 128 + x], "{name} ({x},{y})");
        }
    }
    // Better gradient noise in 3D: bounded, periodic with a periodic addressing.
    let out = ok(&["sample", "better-gradient", "--addressing", "periodic:64", "3.5,-7.25,10", "67.5,56.75,-54"]);
    let v: Vec<f32> = out.lines().map(|l| l.parse().unwrap()).collect();
    assert_eq!(v.len(), 2);
    assert_eq!(v[0], v[1]);
    assert!(v[0].abs() <= 1.0 && v[0] != 0.0, "{v:?}");
    // Gabor has a 3D form too (issue 17): periodic with a periodic addressing.
    let out = ok(&["sample", "gabor", "--addressing", "periodic:64", "3.5,-7.25,10", "67.5,56.75,-54"]);
    let v: Vec<f32> = out.lines().map(|l| l.parse().unwrap()).collect();
    assert_eq!(v.len(), 2);
    assert_eq!(v[0], v[1]);
    assert!(v[0].is_finite() && v[0] != 0.0, "{v:?}");
    // Worley has a 3D form (issue 17): distances within its 3D reach (2 cells by default).
    let v: f32 = ok(&["sample", "worley", "1,2,3"]).trim().parse().unwrap();
    assert!(v > 0.0 && v <= 2.0, "{v}");
}

#[test]
fn bad_noise_parameters_are_refused_naming_the_value_and_leave_no_file() {
    let d = tmp("bad");
    let o = d.join("x.png");
    let o = o.to_str().unwrap();
    // Gabor's kernel radius must be the cell size: the message names both ways out.
    refused(&["generate", "gabor", "--a", "0.05", "--cell-size", "16", "-o", o], &["0.05", "--a", "cell size 20"]);
    refused(&["generate", "gabor", "--impulses", "0", "-o", o], &["impulses", " 0 ", "--impulses"]);
    refused(&["generate", "gabor-isotropic", "--impulses", "5000", "-o", o], &["5000", "at most 1000"]);
    refused(&["generate", "gabor", "--f0", "-1", "-o", o], &["-1", "--f0"]);
    refused(&["generate", "gabor", "--magnitude", "nan", "-o", o], &["NaN", "--magnitude"]);
    refused(&["generate", "gabor-isotropic", "--omega0", "1", "-o", o], &["--omega0", "gabor-isotropic"]);
    // Worley.
    refused(&["generate", "worley", "--points", "0", "-o", o], &["points per cell 0", "--points"]);
    refused(&["generate", "worley", "--points", "65", "-o", o], &["65", "at most 64"]);
    refused(&["generate", "worley", "--points", "0.005", "-o", o], &["0.005", "at least 0.01", "larger cell size"]);
    // The exact search reaches 2 cells at 2 points per cell: a tile of 4 cells cannot hold it.
    refused(
        &["generate", "worley", "--tile-size", "64", "--cell-size", "16", "-o", o],
        &["tile size 64", "reaches 2 cells", "5 cells", "at least 80 px", "at most 12 px"],
    );
    refused(&["generate", "worley", "--points", "2.5", "--fixed-count", "-o", o], &["2.5", "whole number"]);
    refused(&["generate", "worley", "--points", "2.5", "--poisson", "false", "-o", o], &["2.5", "whole number"]);
    refused(&["generate", "worley", "--metric", "taxicab", "-o", o], &["'taxicab'", "euclidean, manhattan, chebyshev"]);
    refused(&["generate", "worley", "--worley-output", "f5", "-o", o], &["'f5'", "f2-f1"]);
    refused(&["generate", "worley", "--poisson", "maybe", "-o", o], &["'maybe'"]);
    refused(&["plane", "worley", "--fixed-count", "--poisson", "true", "-o", o], &["--fixed-count", "--poisson"]);
    // Parameters of another noise are refused, not ignored.
    refused(&["generate", "perlin", "--f0", "0.1", "-o", o], &["--f0", "not of perlin", "--table"]);
    refused(&["generate", "worley", "--modulus", "7", "-o", o], &["--modulus", "olano"]);
    refused(&["generate", "better-gradient", "--points", "3", "-o", o], &["--points", "not of better-gradient"]);
    refused(&["generate", "gabor", "--table", "reference", "-o", o], &["--table", "not of gabor"]);
    refused(&["sample", "olano", "--modulus", "1", "0,0"], &["olano modulus 1", "--modulus"]);
    // Unknown noises list the known ones.
    refused(&["generate", "simplex", "-o", o], &["'simplex'", "better-gradient"]);
    // The map fixes the noise: parameter flags with --from are refused.
    refused(&["plane", "--from", d.join("m.json").to_str().unwrap(), "--f0", "0.2", "-o", o], &["--f0", "--from"]);
    assert!(files_in(&d).is_empty(), "refused requests left files: {:?}", files_in(&d));
}

#[test]
fn help_lists_every_noise_and_parameter() {
    let h = ok(&["generate", "--help"]);
    for name in NoiseKind::NAMES {
        assert!(h.contains(name), "generate --help lacks {name}");
    }
    for flag in [
        "--table",
        "--modulus",
        "--magnitude",
        "--a <A>",
        "--f0",
        "--omega0",
        "--impulses",
        "--points",
        "--poisson",
        "--fixed-count",
        "--metric",
        "--worley-output",
    ] {
        assert!(h.contains(flag), "generate --help lacks {flag}");
    }
    for cmd in ["plane", "sample"] {
        let h = ok(&[cmd, "--help"]);
        assert!(NoiseKind::NAMES.iter().all(|n| h.contains(n)) && h.contains("--worley-output"), "{cmd} --help");
    }
}
