//! End-to-end tests: run the built `wangnoise` binary on real files and read its outputs back.

mod common;

use common::*;

#[test]
fn generate_writes_map_and_sidecar_with_the_design_fields() {
    let d = tmp("gen");
    let out = d.join("perlin.png");
    ok(&["generate", "perlin", "--tile-size", "64", "--cell-size", "16", "--seed", "7", "-o", out.to_str().unwrap()]);
    assert_eq!(files_in(&d), vec!["perlin.json", "perlin.png"]);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("perlin.json")).unwrap()).unwrap();
    for key in [
        "format",
        "version",
        "noise",
        "seed",
        "colors",
        "tile_size",
        "cell_size",
        "band",
        "layout",
        "width",
        "height",
        "value",
        "tiles",
    ] {
        assert!(json.get(key).is_some(), "sidecar lacks {key}");
    }
    assert_eq!(json["format"], "wangnoise-map");
    assert_eq!(json["layout"], "wei2004");
    assert_eq!(json["width"], 256);
    assert_eq!(json["seed"], 7);
    assert_eq!(json["noise"]["kind"], "perlin");
    assert_eq!(json["value"]["encoding"], "png16");
    assert_eq!(json["tiles"].as_array().unwrap().len(), 16);
    // The written map reads back and matches the library's own render within PNG16 quantisation.
    let map = wangnoise_io::read_map(d.join("perlin.json")).unwrap();
    let spec = wangnoise::field::NoiseSpec::new(wangnoise::field::NoiseKind::by_name("perlin").unwrap(), 16, 7);
    let t = wangnoise::field::TilingSpec {
        colors: 2,
        tile_size: 64,
        band: None,
        ..wangnoise::field::TilingSpec::default()
    };
    let f = wangnoise::field::Field::new(&spec, &wangnoise::field::Addressing::WangMap(t)).unwrap();
    let want = wangnoise::raster::render_map(&f, &t, wangnoise::field::RenderPath::Default, None);
    let step = 2.0 / 65535.0;
    assert!(map.image.data.iter().zip(&want).all(|(a, b)| (a - b).abs() <= step), "PNG16 map differs from the render");
}

#[test]
fn float_formats_hold_raw_values_and_both_paths_agree() {
    let d = tmp("float");
    let (exr, npy) = (d.join("a.exr"), d.join("b.npy"));
    let common =
        ["--colors", "3", "--tile-size", "32", "--cell-size", "8", "--fractal", "fbm", "--octaves", "3", "--seed", "4"];
    let mut a = vec!["generate", "perlin-xor", "-o", exr.to_str().unwrap(), "--path", "default"];
    a.extend(common);
    ok(&a);
    let mut b = vec!["generate", "perlin-xor", "-o", npy.to_str().unwrap(), "--path", "optimized"];
    b.extend(common);
    ok(&b);
    let ea = wangnoise_io::read_map(d.join("a.json")).unwrap();
    let nb = wangnoise_io::read_map(d.join("b.json")).unwrap();
    assert_eq!(ea.image.width, 288);
    assert!(ea.image.data == nb.image.data, "EXR (default path) and NPY (optimized path) differ");
}

#[test]
fn plane_from_map_equals_direct_plane() {
    let d = tmp("plane");
    let map = d.join("m.exr");
    let args = ["--tile-size", "32", "--cell-size", "8", "--seed", "3", "--band", "1"];
    let mut g = vec!["generate", "olano", "-o", map.to_str().unwrap()];
    g.extend(args);
    ok(&g);
    let (p1, p2) = (d.join("from.npy"), d.join("direct.npy"));
    ok(&[
        "plane",
        "--from",
        d.join("m.json").to_str().unwrap(),
        "--tiles",
        "5x3",
        "--origin",
        "-2,1",
        "--mapping",
        "md5",
        "-o",
        p1.to_str().unwrap(),
    ]);
    let mut p =
        vec!["plane", "olano", "--tiles", "5x3", "--origin", "-2,1", "--mapping", "md5", "-o", p2.to_str().unwrap()];
    p.extend(args);
    ok(&p);
    let r = wangnoise_io::ValueRange::new(-1.0, 1.0).unwrap();
    let a = wangnoise_io::read_image(&p1, wangnoise_io::Format::Npy, r).unwrap();
    let b = wangnoise_io::read_image(&p2, wangnoise_io::Format::Npy, r).unwrap();
    assert_eq!((a.width, a.height), (160, 96));
    assert!(a.data == b.data, "plane read from the map differs from direct evaluation");
    // --show-edges writes an RGB PNG.
    let e = d.join("edges.png");
    ok(&[
        "plane",
        "--from",
        d.join("m.json").to_str().unwrap(),
        "--tiles",
        "2x2",
        "--show-edges",
        "-o",
        e.to_str().unwrap(),
    ]);
    assert!(e.exists());
}

/// Points on stdin are evaluated in batches: more than one batch, with 3D points between 2D
/// ones, gives one value a line, in order, equal to the points given one at a time.
#[test]
fn sample_batches_keep_input_order() {
    let n = 70_000;
    let mut input = String::new();
    for k in 0..n {
        if k % 25_000 == 7 {
            input.push_str(&format!("{}.25,-3.5,{}\n", k, k % 5));
        } else {
            input.push_str(&format!("{}.5,{}.125\n", k * 37 % 9001, k % 1234));
        }
    }
    let mut child = bin()
        .args(["sample", "perlin", "--cell-size", "16"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()).unwrap());
    let o = child.wait_with_output().unwrap();
    writer.join().unwrap();
    assert!(o.status.success());
    let lines: Vec<String> = String::from_utf8(o.stdout).unwrap().lines().map(String::from).collect();
    assert_eq!(lines.len(), n);
    for k in [0, 6, 7, 8, 25_006, 25_007, 32_768, 65_535, 65_536, 69_999] {
        let p = if k % 25_000 == 7 {
            format!("{}.25,-3.5,{}", k, k % 5)
        } else {
            format!("{}.5,{}.125", k * 37 % 9001, k % 1234)
        };
        assert_eq!(ok(&["sample", "perlin", "--cell-size", "16", &p]).trim(), lines[k], "line {k}: {p}");
    }
}

#[test]
fn sample_reproduces_perlins_reference_and_matches_maps() {
    let out = ok(&["sample", "perlin", "--table", "reference", "--cell-size", "1", "3.14,42,7", "-4.2,10,6"]);
    let v: Vec<f64> = out.lines().map(|l| l.parse().unwrap()).collect();
    // f32 evaluation of the reference values 0.136919958784 and 0.142080000000.
    assert!((v[0] - 0.13691995878400012).abs() < 1e-6 && (v[1] - 0.14208000000000043).abs() < 1e-6, "{v:?}");
    // A map pixel is the sample at the pixel's centre.
    let d = tmp("sample");
    let npy = d.join("m.npy");
    ok(&["generate", "perlin", "--tile-size", "32", "--cell-size", "8", "--seed", "9", "-o", npy.to_str().unwrap()]);
    let m = wangnoise_io::read_map(d.join("m.json")).unwrap();
    let mut child = bin()
        .args(["sample", "perlin", "--addressing", "wang-map", "--tile-size", "32", "--cell-size", "8", "--seed", "9"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    let pts = [(0usize, 0usize), (31, 5), (100, 77), (127, 127)];
    let input: String = pts.iter().map(|(x, y)| format!("{}.5,{}.5\n", x, y)).collect();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    for (line, (x, y)) in String::from_utf8(o.stdout).unwrap().lines().zip(pts) {
        let v: f32 = line.parse().unwrap();
        assert!((v - m.image.data[y * 128 + x]).abs() < 1e-6, "({x},{y}): {v}");
    }
}

#[test]
fn bad_input_is_refused_with_exit_2_and_no_file() {
    let d = tmp("bad");
    let o = d.join("x.png");
    let o = o.to_str().unwrap();
    refused(&["generate", "perlin", "--tile-size", "100", "--cell-size", "16", "-o", o], &["tile size 100"]);
    refused(&["generate", "perlin", "--colors", "1", "-o", o], &["color count 1"]);
    refused(&["generate", "nope", "-o", o], &["'nope'"]);
    refused(&["generate", "perlin", "--fractal", "fbm", "--octaves", "6", "--cell-size", "16", "-o", o], &["octave 5"]);
    refused(&["generate", "perlin", "--tile-size", "65536", "--cell-size", "16", "-o", o], &["MiB"]);
    refused(&["generate", "perlin", "--band", "9", "--tile-size", "64", "-o", o], &["band 9"]);
    refused(
        &[
            "generate",
            "perlin",
            "--table",
            "reference",
            "--colors",
            "4",
            "--tile-size",
            "256",
            "--cell-size",
            "4",
            "-o",
            o,
        ],
        &["256"],
    );
    refused(&["plane", "perlin", "--mapping", "perm:33", "-o", o], &["multiple of the color count"]);
    refused(&["plane", "perlin", "--mapping", "zigzag", "-o", o], &["'zigzag'"]);
    refused(&["plane", "--from", d.join("missing.json").to_str().unwrap(), "-o", o], &["missing.json"]);
    refused(&["plane", "perlin", "--tiles", "0x3", "-o", o], &["--tiles"]);
    refused(&["sample", "perlin", "1,2,3,4"], &["invalid point"]);
    // 3D points take the Wang solid (issue 17), with a cube mapping only.
    refused(&["sample", "perlin", "--addressing", "wang-plane", "--mapping", "bbs", "1,2,3"], &["bbs", "Wang cubes"]);
    // A corrupt sidecar and an image that does not match its sidecar.
    std::fs::write(d.join("bad.json"), "{not json").unwrap();
    refused(&["plane", "--from", d.join("bad.json").to_str().unwrap(), "-o", o], &["bad.json"]);
    assert!(files_in(&d).iter().all(|f| f == "bad.json"), "refused requests left files: {:?}", files_in(&d));
}

/// `shader` writes a specialised include (constants, no blob) and the table texture it reads:
/// `--tables-out` holds exactly the lowered program's tables, padded to rows of 1024; `--tables
/// inline` binds nothing; bad table flags are refused naming the value and what is accepted.
#[test]
fn shader_writes_a_specialised_include_and_its_tables() {
    let d = tmp("shader");
    let map = d.join("m.png");
    ok(&["generate", "perlin", "--tile-size", "64", "--cell-size", "16", "--seed", "3", "-o", map.to_str().unwrap()]);
    let json = d.join("m.json");
    let (inc, npy) = (d.join("w.glsl"), d.join("t.npy"));
    ok(&[
        "shader",
        "--lang",
        "glsl-es",
        "--from",
        json.to_str().unwrap(),
        "-o",
        inc.to_str().unwrap(),
        "--tables-out",
        npy.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&inc).unwrap();
    assert!(
        text.contains("uniform highp usampler2D wn_tables;") && text.contains("wn_perlin_perm(WnPermHash("),
        "{text}"
    );
    assert!(!text.contains("wn_u32") && !text.contains("WN_BLOB"));
    let bytes = std::fs::read(&npy).unwrap();
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
    assert!(header.contains("'descr': '<u4'") && header.contains("'shape': (1, 1024)"), "{header}");
    let words: Vec<u32> =
        bytes[10 + header_len..].chunks(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
    let spec = wangnoise::field::NoiseSpec::new(wangnoise::field::NoiseKind::by_name("perlin").unwrap(), 16, 3);
    let t = wangnoise::field::TilingSpec {
        colors: 2,
        tile_size: 64,
        band: Some(0),
        ..wangnoise::field::TilingSpec::default()
    };
    let m = wangnoise_shaders::MappingParams::new(wangnoise::tiling::MappingSpec::Pcg, 2, 3);
    let tables = wangnoise_shaders::export::plane_program(&spec, t, &m).unwrap().tables;
    assert_eq!(&words[..tables.len()], &tables[..]);
    assert!(words[tables.len()..].iter().all(|&w| w == 0) && words.len() == 1024);

    let inline = ok(&["shader", "--lang", "wgsl", "--from", json.to_str().unwrap(), "--tables", "inline"]);
    assert!(inline.contains("var<private> WN_TABLES") && !inline.contains("wn_tables"));
    refused(&["shader", "--tables", "buffer"], &["--tables 'buffer'", "texture, inline"]);
    refused(&["shader", "--tables-binding", "2"], &["--tables-binding '2'", "GROUP:BINDING"]);
}
