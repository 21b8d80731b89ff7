//! `plane ... -o out.zarr`: the store holds the same values as the same plane written as .npy,
//! for every chunking and thread count (the same bytes); its metadata is Zarr v3 with the
//! plane's parameters; it is written atomically; bad requests are refused before any work.
//! (tests/test_dask.py reads these stores with the Python `zarr` package.)

mod common;

use common::*;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A store's array, decoded here from its zarr.json and zstd chunks: (width, height, values).
fn read_store(dir: &Path) -> (usize, usize, Vec<f32>, Value) {
    let meta: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("zarr.json")).unwrap()).unwrap();
    assert_eq!(meta["zarr_format"], 3);
    assert_eq!(meta["node_type"], "array");
    assert_eq!(meta["data_type"], "float32");
    assert_eq!(meta["codecs"][0]["name"], "bytes");
    assert_eq!(meta["codecs"][0]["configuration"]["endian"], "little");
    assert_eq!(meta["codecs"][1]["name"], "zstd");
    let shape: Vec<usize> = serde_json::from_value(meta["shape"].clone()).unwrap();
    let chunk: Vec<usize> = serde_json::from_value(meta["chunk_grid"]["configuration"]["chunk_shape"].clone()).unwrap();
    let (h, w, ch, cw) = (shape[0], shape[1], chunk[0], chunk[1]);
    let mut out = vec![f32::NAN; w * h];
    for r in 0..h.div_ceil(ch) {
        for c in 0..w.div_ceil(cw) {
            let bytes = std::fs::read(dir.join(format!("c/{r}/{c}"))).unwrap();
            let raw = zstd::decode_all(&bytes[..]).unwrap();
            assert_eq!(raw.len(), ch * cw * 4, "chunks are stored whole");
            for y in 0..ch.min(h - r * ch) {
                for x in 0..cw.min(w - c * cw) {
                    let k = (y * cw + x) * 4;
                    out[(r * ch + y) * w + c * cw + x] = f32::from_le_bytes(raw[k..k + 4].try_into().unwrap());
                }
            }
        }
    }
    (w, h, out, meta)
}

/// The values of an .npy the CLI wrote (float32, C order, a header of 128 bytes or more).
fn read_npy(p: &Path) -> Vec<f32> {
    let b = std::fs::read(p).unwrap();
    let header = u16::from_le_bytes([b[8], b[9]]) as usize + 10;
    b[header..].chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect()
}

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.insert(p.strip_prefix(root).unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

#[test]
fn store_equals_the_plane_for_every_chunking() {
    let d = tmp("zarr-equal");
    let plane = ["plane", "worley", "--cell-size", "8", "--tile-size", "40", "--tiles", "5x3", "--origin", "-3,9"];
    let npy = d.join("p.npy");
    ok(&[&plane[..], &["-o", s(&npy)]].concat());
    let want = read_npy(&npy);
    for chunk in ["64x64", "200x120", "7x120", "1000x1000", "1x1"] {
        let out = d.join(format!("c{chunk}.zarr"));
        let said = ok(&[&plane[..], &["--chunk", chunk, "-o", s(&out)]].concat());
        assert!(said.contains(&format!("chunks of {chunk}")), "{said}");
        let (w, h, got, meta) = read_store(&out);
        assert_eq!((w, h), (200, 120));
        assert!(got.iter().zip(&want).all(|(a, b)| a.to_bits() == b.to_bits()), "chunk {chunk}");
        let a = &meta["attributes"]["wangnoise"];
        assert_eq!(a["format"], "wangnoise-zarr");
        assert_eq!(a["origin"], serde_json::json!([-120, 360]));
        assert_eq!(a["noise"]["kind"], "worley");
        assert_eq!((a["tile_size"].as_u64(), a["cell_size"].as_u64()), (Some(40), Some(8)));
        assert_eq!(meta["dimension_names"], serde_json::json!(["y", "x"]));
    }
    // --range measured: the whole store's min and max, found while streaming.
    let out = d.join("measured.zarr");
    ok(&[&plane[..], &["--chunk", "64x64", "--range", "measured", "-o", s(&out)]].concat());
    let (_, _, got, meta) = read_store(&out);
    let v = &meta["attributes"]["wangnoise"]["value"];
    let lo = got.iter().fold(f32::INFINITY, |a, &b| a.min(b)) as f64;
    let hi = got.iter().fold(f32::NEG_INFINITY, |a, &b| a.max(b)) as f64;
    assert_eq!((v["min"].as_f64(), v["max"].as_f64(), v["range"].as_str()), (Some(lo), Some(hi), Some("measured")));
    // From a map: the same values as plane --from writes to .npy.
    ok(&["generate", "perlin", "--cell-size", "8", "--tile-size", "32", "-o", s(&d.join("m.exr"))]);
    let side = d.join("m.json");
    let from = ["plane", "--from", s(&side), "--tiles", "7x2", "--mapping", "md5"];
    ok(&[&from[..], &["-o", s(&d.join("f.npy"))]].concat());
    ok(&[&from[..], &["--chunk", "50x30", "-o", s(&d.join("f.zarr"))]].concat());
    let (_, _, got, meta) = read_store(&d.join("f.zarr"));
    assert_eq!(got, read_npy(&d.join("f.npy")));
    assert_eq!(meta["attributes"]["wangnoise"]["map"]["encoding"], "exr-f32");
    assert_eq!(meta["attributes"]["wangnoise"]["mapping"], "md5");
}

#[test]
fn store_bytes_do_not_depend_on_threads() {
    let d = tmp("zarr-threads");
    let mut stores = Vec::new();
    for n in ["1", "2", "3"] {
        let out = d.join(format!("t{n}.zarr"));
        let o = bin()
            .args(["plane", "gabor", "--tiles", "3x2", "--chunk", "100x100", "-o", s(&out)])
            .env("RAYON_NUM_THREADS", n)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        stores.push(files(&out));
    }
    assert_eq!(stores[0].len(), 1 + 4 * 3);
    assert!(stores.iter().all(|st| *st == stores[0]));
}

#[test]
fn store_is_written_atomically_and_replaces_a_store() {
    let d = tmp("zarr-atomic");
    let out = d.join("a.zarr");
    ok(&["plane", "perlin", "--tiles", "2x2", "--chunk", "64x64", "-o", s(&out)]);
    ok(&["plane", "worley", "--tiles", "1x1", "--chunk", "100x100", "-o", s(&out)]);
    let (w, h, _, meta) = read_store(&out);
    assert_eq!((w, h), (128, 128));
    assert_eq!(meta["attributes"]["wangnoise"]["noise"]["kind"], "worley");
    assert_eq!(files(&out).len(), 1 + 4, "nothing of the old store is left in the new one");
    assert_eq!(files_in(&d), vec!["a.zarr"]);
    // Stopped half way (SIGTERM), the store never appears and its temporary folder is removed.
    let big = d.join("big.zarr");
    let mut child = bin()
        .args(["plane", "gabor", "--tiles", "64x64", "--chunk", "256x256", "-o", s(&big)])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait until chunks are being written into the hidden folder.
    let t0 = std::time::Instant::now();
    while !files_in(&d).iter().any(|f| f.starts_with(".big.zarr")) && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // SAFETY: signalling our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert_eq!(files_in(&d), vec!["a.zarr"], "no store and no temporary folder after SIGTERM");
}

#[test]
fn bad_requests_are_refused_before_any_work() {
    let d = tmp("zarr-refused");
    let out = d.join("o.zarr");
    let o = s(&out);
    refused(&["plane", "perlin", "--chunk", "0x64", "-o", o], &["invalid --chunk '0x64'", "from 1 to 65536"]);
    refused(&["plane", "perlin", "--chunk", "64", "-o", o], &["invalid --chunk '64'", "WxH"]);
    refused(&["plane", "perlin", "--chunk", "100000x64", "-o", o], &["--chunk", "65536"]);
    refused(
        &["plane", "perlin", "--chunk", "64x64", "-o", s(&d.join("p.png"))],
        &["--chunk 64x64 applies to a Zarr store only"],
    );
    refused(&["plane", "perlin", "--show-edges", "-o", o], &["--show-edges", "not a Zarr store"]);
    refused(&["plane", "perlin", "--tiles", "4x4", "--level", "2", "-o", o], &["--level 2", "Zarr store"]);
    refused(&["plane", "perlin", "--format", "npy", "-o", o], &["--format npy does not apply"]);
    refused(
        &["plane", "perlin", "--chunk", "4096x4096", "--max-memory-mib", "16", "-o", o],
        &["needs about", "chunks of 4096x4096", "--max-memory-mib"],
    );
    refused(&["plane", "perlin", "--tiles", "2000000x2000000", "-o", o], &["on disk", "free"]);
    refused(&["plane", "perlin", "--tiles", "8x8", "--origin", "200000000,0", "-o", o], &["--origin", "coordinate"]);
    // What the store would replace must be a store.
    std::fs::create_dir(d.join("dir.zarr")).unwrap();
    std::fs::write(d.join("dir.zarr/keep.txt"), "mine").unwrap();
    std::fs::write(d.join("file.zarr"), "mine").unwrap();
    refused(&["plane", "perlin", "-o", s(&d.join("dir.zarr"))], &["not a Zarr v3 store"]);
    refused(&["plane", "perlin", "-o", s(&d.join("file.zarr"))], &["it is a file"]);
    assert_eq!(std::fs::read_to_string(d.join("dir.zarr/keep.txt")).unwrap(), "mine");
    assert_eq!(files_in(&d), vec!["dir.zarr", "file.zarr"]);
}
