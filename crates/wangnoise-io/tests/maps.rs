//! Round trips, sidecar checks and failure behaviour of map files on disk.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

use serde_json::{json, Value};
use wangnoise_io::*;

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        static N: AtomicU32 = AtomicU32::new(0);
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
        let dir = std::env::temp_dir().join(format!(
            "wangnoise-io-test-{name}-{}-{}-{nanos}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    fn names(&self) -> BTreeSet<String> {
        fs::read_dir(&self.0).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|s| s.to_string()).collect()
}

/// K = 2, S = 8, w = 4: a 32x32 map.
const SIDE: usize = 32;

fn sidecar(format: Format, range: ValueRange) -> Sidecar {
    Sidecar::new(
        json!({"kind": "perlin", "variant": "improved", "frequency": 0.25}),
        7,
        2,
        8,
        4,
        1,
        SIDE as u32,
        SIDE as u32,
        format,
        range,
    )
    .unwrap()
}

fn nominal() -> ValueRange {
    ValueRange::new(-1.0, 1.0).unwrap()
}

/// Deterministic values spread over [lo, hi].
fn values(n: usize, lo: f32, hi: f32, seed: u32) -> Vec<f32> {
    let mut x = seed.wrapping_mul(2654435761) | 1;
    (0..n)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            lo + (hi - lo) * (x as f32 / u32::MAX as f32)
        })
        .collect()
}

fn image(channels: usize, seed: u32) -> MapImage {
    MapImage::new(SIDE, SIDE, channels, values(SIDE * SIDE * channels, -1.0, 1.0, seed)).unwrap()
}

fn check_quantised(format: Format, channels: usize) {
    let dir = TempDir::new(&format!("q-{format}-{channels}"));
    let img = image(channels, 3);
    let range = nominal();
    let path = dir.path("perlin.png");
    write_map(&path, &img, &sidecar(format, range), format).unwrap();
    assert_eq!(dir.names(), set(&["perlin.png", "perlin.json"]));
    for p in [dir.path("perlin.json"), path] {
        let map = read_map(&p).unwrap();
        assert_eq!((map.image.width, map.image.height, map.image.channels), (SIDE, SIDE, channels));
        let step = (range.max() - range.min()) / format.levels().unwrap() as f64;
        let worst =
            img.data.iter().zip(&map.image.data).map(|(a, b)| (*a as f64 - *b as f64).abs()).fold(0.0, f64::max);
        // Rounding to the nearest level errs by half a step; allow f32 rounding on top.
        assert!(worst <= step / 2.0 + 1e-6, "{format}: error {worst}, step {step}");
    }
}

#[test]
fn png16_round_trips_within_a_step() {
    check_quantised(Format::Png16, 1);
    check_quantised(Format::Png16, 3);
}

#[test]
fn png8_round_trips_within_a_step() {
    check_quantised(Format::Png8, 1);
    check_quantised(Format::Png8, 3);
}

fn special_values(channels: usize) -> MapImage {
    let mut img = image(channels, 11);
    let specials = [0.0, -0.0, 1e-40, -3.3e38, 7.25, f32::INFINITY, f32::NEG_INFINITY, f32::NAN];
    img.data[..specials.len()].copy_from_slice(&specials);
    img
}

fn check_raw(format: Format, channels: usize) {
    let dir = TempDir::new(&format!("raw-{format}-{channels}"));
    let img = special_values(channels);
    let name = format!("gabor.{}", format.extension());
    write_map(dir.path(&name), &img, &sidecar(format, nominal()), format).unwrap();
    assert_eq!(dir.names(), set(&[&name, "gabor.json"]));
    let map = read_map(dir.path("gabor.json")).unwrap();
    assert_eq!(map.image.channels, channels);
    let bits = |d: &[f32]| d.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&map.image.data), bits(&img.data), "{format} must be bit-exact");
    assert_eq!(map.image_path, dir.path(&name));
}

#[test]
fn exr_round_trips_bit_exact() {
    check_raw(Format::Exr, 1);
    check_raw(Format::Exr, 3);
}

#[test]
fn npy_round_trips_bit_exact() {
    check_raw(Format::Npy, 1);
    check_raw(Format::Npy, 3);
}

#[test]
fn measured_and_constant_ranges() {
    let dir = TempDir::new("measured");
    let data = values(SIDE * SIDE, -0.3, 0.7, 5);
    let range = ValueRange::measure(&data).unwrap();
    let img = MapImage::grey(SIDE, SIDE, data).unwrap();
    write_map(dir.path("m.png"), &img, &sidecar(Format::Png16, range), Format::Png16).unwrap();
    let map = read_map(dir.path("m.png")).unwrap();
    let step = (range.max() - range.min()) / 65535.0;
    for (a, b) in img.data.iter().zip(&map.image.data) {
        assert!(((*a - *b) as f64).abs() <= step / 2.0 + 1e-7);
    }
    assert_eq!((map.sidecar.value.min, map.sidecar.value.max), (range.min(), range.max()));

    // A constant image: no division by zero, values come back exactly.
    let img = MapImage::grey(SIDE, SIDE, vec![0.375; SIDE * SIDE]).unwrap();
    let range = ValueRange::measure(&img.data).unwrap();
    write_map(dir.path("c.png"), &img, &sidecar(Format::Png8, range), Format::Png8).unwrap();
    assert_eq!(read_map(dir.path("c.json")).unwrap().image, img);
}

#[test]
fn png_clamps_values_outside_the_range() {
    let dir = TempDir::new("clamp");
    let mut img = image(1, 9);
    img.data[0] = -5.0;
    img.data[1] = 5.0;
    write_map(dir.path("p.png"), &img, &sidecar(Format::Png16, nominal()), Format::Png16).unwrap();
    let back = read_map(dir.path("p.json")).unwrap().image;
    assert_eq!((back.data[0], back.data[1]), (-1.0, 1.0));
}

#[test]
fn sidecar_json_has_the_design_field_names() {
    let dir = TempDir::new("fields");
    let mut sc = sidecar(Format::Png16, nominal());
    sc.extra.insert("fractal".into(), json!("fbm"));
    write_map(dir.path("perlin.png"), &image(1, 1), &sc, Format::Png16).unwrap();
    let v: Value = serde_json::from_str(&fs::read_to_string(dir.path("perlin.json")).unwrap()).unwrap();
    let keys: BTreeSet<String> = v.as_object().unwrap().keys().cloned().collect();
    let design = [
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
    ];
    // The design's fields, the image's name, and the extras: nothing else.
    let mut want = set(&design);
    want.extend(set(&["image", "image_crc32", "channels", "fractal"]));
    assert_eq!(keys, want);
    assert_eq!(v["format"], "wangnoise-map");
    assert_eq!(v["version"], 2);
    assert_eq!(v["layout"], "wei2004");
    assert_eq!(v["image"], "perlin.png");
    let png = std::fs::read(dir.path("perlin.png")).unwrap();
    assert_eq!(v["image_crc32"], crc32fast::hash(&png), "the sidecar's CRC-32 is not its image's");
    assert_eq!(v["channels"], 1);
    assert_eq!((v["seed"].clone(), v["colors"].clone()), (json!(7), json!(2)));
    assert_eq!((v["tile_size"].clone(), v["cell_size"].clone(), v["band"].clone()), (json!(8), json!(4), json!(1)));
    assert_eq!((v["width"].clone(), v["height"].clone()), (json!(32), json!(32)));
    assert_eq!(v["noise"]["kind"], "perlin");
    let value_keys: BTreeSet<String> = v["value"].as_object().unwrap().keys().cloned().collect();
    assert_eq!(value_keys, set(&["encoding", "min", "max"]));
    assert_eq!(v["value"], json!({"encoding": "png16", "min": -1.0, "max": 1.0}));
    let tiles = v["tiles"].as_array().unwrap();
    assert_eq!(tiles.len(), 16);
    for t in tiles {
        let k: BTreeSet<String> = t.as_object().unwrap().keys().cloned().collect();
        assert_eq!(k, set(&["col", "row", "w", "e", "n", "s"]));
    }
    let encodings = [(Format::Png8, "png8"), (Format::Exr, "exr-f32"), (Format::Npy, "npy-f32")];
    for (f, name) in encodings {
        assert_eq!(sidecar(f, nominal()).value.encoding, name);
    }
}

#[test]
fn validate_rejects_each_kind_of_bad_sidecar() {
    let good = sidecar(Format::Png16, nominal());
    assert!(good.validate().is_ok());
    type Edit = fn(&mut Sidecar);
    let cases: Vec<(Edit, &[&str])> = vec![
        (|s| s.format = "png".into(), &["`format`", "\"png\"", "wangnoise-map"]),
        (|s| s.version = 1, &["`version` is 1", "generate it again"]),
        (|s| s.layout = "cohen".into(), &["`layout`", "\"cohen\"", "wei2004"]),
        (|s| s.colors = 1, &["`colors` is 1", "2 to 16"]),
        (|s| s.colors = 17, &["`colors` is 17"]),
        (|s| s.width = 64, &["`width` is 64", "= 32"]),
        (|s| s.height = 31, &["`height` is 31", "= 32"]),
        (|s| s.cell_size = 3, &["`cell_size` is 3", "divisor of tile_size 8"]),
        (|s| s.cell_size = 0, &["`cell_size` is 0"]),
        (|s| s.tile_size = 0, &["`tile_size` is 0"]),
        (|s| s.band = 2, &["`band` is 2", "at most 1"]),
        (|s| s.noise = json!("perlin"), &["`noise`", "object"]),
        (|s| s.value.encoding = "jpeg".into(), &["`value.encoding`", "\"jpeg\"", "png16"]),
        (|s| s.value.min = f64::NAN, &["`value.min` is NaN", "finite"]),
        (|s| s.value.max = -2.0, &["`value.max` is -2", "at least value.min -1"]),
        (|s| s.image = Some("/abs/x.png".into()), &["`image`", "relative"]),
        (
            |s| {
                s.extra.insert("seed".into(), json!(1));
            },
            &["`seed`", "twice"],
        ),
        (
            |s| {
                s.tiles.pop();
            },
            &["`tiles`", "15 entries", "16 entries"],
        ),
        (|s| s.tiles[5].e ^= 1, &["`tiles[5]`", "Wei 2004"]),
        (|s| s.tiles[2].col = 4, &["`tiles[2]`", "below 4"]),
        (|s| s.tiles[3] = s.tiles[2], &["`tiles[3]`", "once"]),
    ];
    for (edit, words) in cases {
        let mut s = good.clone();
        edit(&mut s);
        let e = s.validate().unwrap_err().to_string();
        for w in words {
            assert!(e.contains(w), "message {e:?} lacks {w:?}");
        }
    }
    // A shuffled but complete tile list is fine: entries say where they are.
    let mut s = good.clone();
    s.tiles.reverse();
    assert!(s.validate().is_ok());
}

#[test]
fn read_map_rejects_a_mismatched_image_size() {
    let dir = TempDir::new("size");
    write_map(dir.path("p.png"), &image(1, 2), &sidecar(Format::Png16, nominal()), Format::Png16).unwrap();
    let small = MapImage::grey(16, 16, vec![0.0; 256]).unwrap();
    write_image(dir.path("p.png"), &small, Format::Png16, nominal()).unwrap();
    let e = read_map(dir.path("p.json")).unwrap_err().to_string();
    assert!(e.contains("p.png") && e.contains("16x16") && e.contains("32x32"), "{e}");
}

#[test]
fn read_map_names_each_problem() {
    let dir = TempDir::new("problems");
    let sc = sidecar(Format::Png16, nominal());
    write_map(dir.path("p.png"), &image(1, 2), &sc, Format::Png16).unwrap();
    let json_path = dir.path("p.json");
    let text = fs::read_to_string(&json_path).unwrap();
    let err = |p: &Path| read_map(p).unwrap_err().to_string();

    // Missing files.
    let e = err(&dir.path("none.json"));
    assert!(e.contains("none.json") && e.contains("cannot read"), "{e}");
    let e = err(&dir.path("none.png"));
    assert!(e.contains("none.png"), "{e}");
    fs::copy(dir.path("p.png"), dir.path("orphan.png")).unwrap();
    let e = err(&dir.path("orphan.png"));
    assert!(e.contains("orphan.json") && e.contains("sidecar"), "{e}");

    // Not JSON; a wrong field; an invalid fact.
    fs::write(&json_path, "{ not json").unwrap();
    let e = err(&json_path);
    assert!(e.contains("p.json") && e.contains("not JSON"), "{e}");
    fs::write(&json_path, text.replace("\"seed\": 7", "\"seed\": \"seven\"")).unwrap();
    let e = err(&json_path);
    assert!(e.contains("p.json") && e.contains("`seed`") && e.contains("\"seven\""), "{e}");
    fs::write(&json_path, text.replace("\"width\": 32", "\"width\": 33")).unwrap();
    let e = err(&json_path);
    assert!(e.contains("p.json") && e.contains("`width` is 33"), "{e}");

    // The image is named by the sidecar but missing.
    fs::write(&json_path, text.replace("\"image\": \"p.png\"", "\"image\": \"gone.png\"")).unwrap();
    let e = err(&json_path);
    assert!(e.contains("gone.png") && e.contains("`image` field"), "{e}");

    // Encoding against the file type and bit depth.
    fs::write(&json_path, text.replace("\"png16\"", "\"exr-f32\"")).unwrap();
    let e = err(&json_path);
    assert!(e.contains("p.png") && e.contains("expected an EXR file") && e.contains("PNG"), "{e}");
    fs::write(&json_path, text.replace("\"png16\"", "\"png8\"")).unwrap();
    let e = err(&json_path);
    assert!(e.contains("16-bit") && e.contains("png8"), "{e}");

    // Channels.
    fs::write(&json_path, text.replace("\"channels\": 1", "\"channels\": 3")).unwrap();
    let e = err(&json_path);
    assert!(e.contains("1 channel(s)") && e.contains("channels 3"), "{e}");

    // Without an `image` field the image is found by stem and encoding.
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v.as_object_mut().unwrap().remove("image");
    fs::write(&json_path, v.to_string()).unwrap();
    assert_eq!(read_map(&json_path).unwrap().image_path, dir.path("p.png"));
}

#[test]
fn write_map_checks_its_inputs() {
    let dir = TempDir::new("inputs");
    let sc = sidecar(Format::Png16, nominal());
    let img = image(1, 4);
    let e = write_map(dir.path("p.exr"), &img, &sc, Format::Png16).unwrap_err().to_string();
    assert!(e.contains("p.exr") && e.contains(".png"), "{e}");
    let e = write_map(dir.path("p.json"), &img, &sc, Format::Png16).unwrap_err().to_string();
    assert!(e.contains("p.json"), "{e}");
    let e = write_map(dir.path("p.exr"), &img, &sc, Format::Exr).unwrap_err().to_string();
    assert!(e.contains("\"png16\"") && e.contains("\"exr-f32\""), "{e}");
    let small = MapImage::grey(16, 16, vec![0.0; 256]).unwrap();
    let e = write_map(dir.path("p.png"), &small, &sc, Format::Png16).unwrap_err().to_string();
    assert!(e.contains("16x16") && e.contains("32x32"), "{e}");
    let mut bad = img.clone();
    bad.data.pop(); // the fields are public: the writer re-checks them
    assert!(write_map(dir.path("p.png"), &bad, &sc, Format::Png16).is_err());
    let mut sc3 = sc.clone();
    sc3.extra.insert("channels".into(), json!(3));
    assert!(write_map(dir.path("p.png"), &img, &sc3, Format::Png16).is_err());
    assert!(dir.names().is_empty(), "{:?}", dir.names());
}

#[test]
fn failed_writes_leave_no_file_behind() {
    let dir = TempDir::new("failed");
    let sc = sidecar(Format::Npy, nominal());
    let img = image(1, 6);

    // Into a directory that does not exist.
    let missing = dir.path("no-such-dir");
    let e = write_map(missing.join("p.npy"), &img, &sc, Format::Npy).unwrap_err().to_string();
    assert!(e.contains("no-such-dir") && e.contains("p.npy"), "{e}");
    assert!(!missing.exists());
    assert!(write_png_rgb8(missing.join("g.png"), 1, 1, &[1, 2, 3]).is_err());
    assert!(write_text_atomic(missing.join("t.txt"), "x").is_err());

    // The sidecar cannot be moved into place (a directory has its name): the image, already
    // complete, is taken back out, and no temporary file remains.
    fs::create_dir(dir.path("p.json")).unwrap();
    assert!(write_map(dir.path("p.npy"), &img, &sc, Format::Npy).is_err());
    assert_eq!(dir.names(), set(&["p.json"]));

    // Wrong data lengths for the gallery helpers write nothing.
    let e = write_png_rgb8(dir.path("g.png"), 2, 2, &[0; 11]).unwrap_err().to_string();
    assert!(e.contains("11") && e.contains("g.png"), "{e}");
    assert!(write_png_grey8(dir.path("g.png"), 2, 2, &[0; 5]).is_err());
    assert_eq!(dir.names(), set(&["p.json"]));
}

#[test]
fn npy_file_follows_the_format_rules() {
    let dir = TempDir::new("npy");
    for (channels, shape) in [(1, "(32, 32)"), (3, "(32, 32, 3)")] {
        let img = image(channels, 8);
        write_map(dir.path("n.npy"), &img, &sidecar(Format::Npy, nominal()), Format::Npy).unwrap();
        let bytes = fs::read(dir.path("n.npy")).unwrap();
        assert_eq!(&bytes[..6], b"\x93NUMPY");
        assert_eq!((bytes[6], bytes[7]), (1, 0));
        let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + len) % 64, 0, "data must start at a multiple of 64");
        let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
        assert!(header.ends_with('\n'));
        assert_eq!(header.trim_end(), format!("{{'descr': '<f4', 'fortran_order': False, 'shape': {shape}, }}"));
        let data = &bytes[10 + len..];
        assert_eq!(data.len(), img.data.len() * 4);
        // Row-major, channels interleaved, little-endian.
        let i = (5 * SIDE + 7) * channels;
        assert_eq!(&data[i * 4..i * 4 + 4], &img.data[i].to_le_bytes());
    }
}

#[test]
fn same_inputs_give_the_same_bytes() {
    let dir = TempDir::new("determinism");
    // 256x256 RGB gives the EXR writer many blocks to compress in parallel.
    let big = MapImage::rgb(256, 256, values(256 * 256 * 3, -1.0, 1.0, 2)).unwrap();
    for f in Format::ALL {
        let a = dir.path(&format!("a.{}", f.extension()));
        let b = dir.path(&format!("b.{}", f.extension()));
        write_image(&a, &big, f, nominal()).unwrap();
        write_image(&b, &big, f, nominal()).unwrap();
        assert_eq!(fs::read(&a).unwrap(), fs::read(&b).unwrap(), "{f}");
        let back = read_image(&a, f, nominal()).unwrap();
        assert_eq!((back.width, back.height, back.channels), (256, 256, 3));
    }
}

#[test]
fn gallery_helpers() {
    let dir = TempDir::new("gallery");
    let rgb: Vec<u8> = (0..4 * 3 * 3).map(|i| (i * 7) as u8).collect();
    write_png_rgb8(dir.path("c.png"), 4, 3, &rgb).unwrap();
    let grey: Vec<u8> = (0..12).map(|i| (i * 20) as u8).collect();
    write_png_grey8(dir.path("g.png"), 4, 3, &grey).unwrap();
    // Over the range [0, 255] an 8-bit level reads back as itself.
    let bytes = ValueRange::new(0.0, 255.0).unwrap();
    let back = read_image(dir.path("c.png"), Format::Png8, bytes).unwrap();
    assert_eq!((back.width, back.height, back.channels), (4, 3, 3));
    assert_eq!(back.data, rgb.iter().map(|&b| b as f32).collect::<Vec<_>>());
    let back = read_image(dir.path("g.png"), Format::Png8, bytes).unwrap();
    assert_eq!(back.data, grey.iter().map(|&b| b as f32).collect::<Vec<_>>());
    write_text_atomic(dir.path("index.html"), "<html></html>").unwrap();
    assert_eq!(fs::read_to_string(dir.path("index.html")).unwrap(), "<html></html>");
    assert_eq!(dir.names(), set(&["c.png", "g.png", "index.html"]));
}

/// A writer killed between renaming the image and renaming its sidecar leaves the new image
/// beside the old sidecar. Same size, same format: only the sidecar's CRC-32 tells them apart,
/// and the reader must refuse rather than decode the values with the wrong range.
#[test]
fn a_broken_pair_is_refused_not_decoded() {
    let dir = TempDir::new("pair");
    for format in [Format::Png16, Format::Exr, Format::Npy] {
        let ext = format.extension();
        let (old, new) = (dir.path(&format!("m.{ext}")), dir.path(&format!("n.{ext}")));
        write_map(&old, &image(1, 1), &sidecar(format, nominal()), format).unwrap();
        assert!(read_map(&old).is_ok());
        write_map(&new, &image(1, 2), &sidecar(format, ValueRange::new(-3.0, 3.0).unwrap()), format).unwrap();
        fs::copy(&new, &old).unwrap(); // the first rename of a pair, without the second
        let e = read_map(dir.path("m.json")).unwrap_err().to_string();
        assert!(e.contains(&format!("m.{ext}")) && e.contains("CRC-32") && e.contains("write the map again"), "{e}");
        // A complete pair written again reads back.
        write_map(&old, &image(1, 1), &sidecar(format, nominal()), format).unwrap();
        assert!(read_map(&old).is_ok());
    }
}
