//! Hostile files (issue 12): size bombs, empty files, sidecars that point out of their folder.

use std::path::PathBuf;
use wangnoise_io::{read_image_within, read_map, write_image, Format, IoError, MapImage, ValueRange};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wangnoise-io-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn unit() -> ValueRange {
    ValueRange::new(0.0, 1.0).unwrap()
}

#[test]
fn declared_sizes_are_checked_against_the_limit_before_decoding() {
    let d = tmp("limit");
    let p = d.join("a.npy");
    write_image(&p, &MapImage::grey(256, 256, vec![0.5; 1 << 16]).unwrap(), Format::Npy, unit()).unwrap();
    let need = wangnoise_io::read_estimate(std::fs::metadata(&p).unwrap().len(), 1 << 16);
    assert!(read_image_within(&p, Format::Npy, unit(), need).is_ok());
    match read_image_within(&p, Format::Npy, unit(), need - 1) {
        Err(e @ IoError::TooLarge { .. }) => assert!(e.to_string().contains("256x256"), "{e}"),
        other => panic!("expected a refusal, got {other:?}"),
    }
    let png = d.join("z.png");
    wangnoise_io::write_png_grey8(&png, 2048, 2048, &vec![0; 2048 * 2048]).unwrap();
    let e = read_image_within(&png, Format::Png8, unit(), 16 << 20).unwrap_err().to_string();
    assert!(e.contains("2048x2048") && e.contains("needs about"), "{e}");
}

#[test]
fn empty_files_are_called_empty() {
    let d = tmp("empty");
    for (name, f) in [("e.png", Format::Png8), ("e.exr", Format::Exr), ("e.npy", Format::Npy)] {
        std::fs::write(d.join(name), b"").unwrap();
        let e = read_image_within(d.join(name), f, unit(), 1 << 20).unwrap_err().to_string();
        assert!(e.contains("empty (0 bytes)") && !e.contains("png8"), "{e}");
    }
}

#[test]
fn a_sidecar_image_outside_its_folder_is_refused() {
    let d = tmp("climb");
    let sub = d.join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    let map = sub.join("m.npy");
    let img = MapImage::grey(4, 4, vec![0.0; 16]).unwrap();
    let sidecar =
        wangnoise_io::Sidecar::new(serde_json::json!({"kind": "perlin"}), 0, 2, 1, 1, 0, 4, 4, Format::Npy, unit())
            .unwrap();
    wangnoise_io::write_map(&map, &img, &sidecar, Format::Npy).unwrap();
    std::fs::copy(&map, d.join("outside.npy")).unwrap();
    let json = sub.join("m.json");
    for bad in ["../outside.npy", "/etc/passwd", "sub/../m.npy", ".."] {
        let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        v["image"] = serde_json::Value::from(bad);
        let other = sub.join("bad.json");
        std::fs::write(&other, v.to_string()).unwrap();
        let e = read_map(&other).unwrap_err().to_string();
        assert!(e.contains("image") && e.contains("plain file name"), "{bad}: {e}");
    }
    assert!(read_map(&json).is_ok());
}

#[test]
fn same_file_sees_through_symlinks() {
    let d = tmp("same");
    let a = d.join("a");
    std::fs::write(&a, b"x").unwrap();
    std::os::unix::fs::symlink(&a, d.join("b")).unwrap();
    std::fs::write(d.join("c"), b"x").unwrap();
    assert!(wangnoise_io::same_file(&a, &d.join("b")));
    assert!(!wangnoise_io::same_file(&a, &d.join("c")));
    assert!(!wangnoise_io::same_file(&a, &d.join("missing")));
}
