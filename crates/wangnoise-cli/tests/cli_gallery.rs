//! End-to-end test of the demo's gallery page: every picture it shows exists, grey pictures run
//! from black to white over the range their captions state, and the README's pictures are the
//! ones the demo writes.

mod common;

use common::*;
use std::collections::BTreeSet;
use std::path::Path;
use wangnoise_io::{read_image, read_map, Format, ValueRange};

/// `(src, href, caption)` of every `<figure>` on the page.
fn figures(html: &str) -> Vec<(String, String, String)> {
    html.split("<figure")
        .skip(1)
        .map(|f| {
            let attr = |name: &str| {
                let i = f.find(name).unwrap_or_else(|| panic!("figure without {name}: {f}")) + name.len();
                f[i..i + f[i..].find('"').unwrap()].to_string()
            };
            let cap = &f[f.find("<figcaption>").unwrap() + "<figcaption>".len()..f.find("</figcaption>").unwrap()];
            (attr("src=\""), attr("href=\""), cap.to_string())
        })
        .collect()
}

/// The black and white values a caption states ("grey: black LO to white HI (why)").
fn stated_range(caption: &str) -> Option<(f64, f64, String)> {
    let rest = &caption[caption.find("grey: black ")? + "grey: black ".len()..];
    let w: Vec<&str> = rest.split_whitespace().collect();
    let why = &rest[rest.find('(')? + 1..rest.find(')')?];
    Some((w[0].parse().ok()?, w.get(3)?.parse().ok()?, why.to_string()))
}

/// The files under `docs/images/` that README.md shows.
fn readme_pictures() -> BTreeSet<String> {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap();
    readme.split("](docs/images/").skip(1).map(|s| s[..s.find(')').unwrap()].to_string()).collect()
}

#[test]
fn the_gallery_shows_every_picture_over_its_stated_range_and_writes_the_readme_pictures() {
    let d = tmp("gallery");
    ok(&["demo", "-o", d.to_str().unwrap()]);
    let html = std::fs::read_to_string(d.join("index.html")).unwrap();
    assert!(html.contains("fig8/wang-plane.png") && html.contains("maps/perlin.png"));
    assert!(read_map(d.join("maps/perlin.json")).is_ok());
    // The link to the browser viewer (`wangnoise view`) with the showcase's parameters.
    assert!(html.contains("<code>wangnoise view</code>"), "no viewer link");
    assert!(html.contains("http://127.0.0.1:8765/?noise=perlin&amp;cell_size=32"), "viewer link parameters");

    let unit = ValueRange::new(0.0, 1.0).unwrap();
    let (mut grey, mut previews) = (Vec::new(), Vec::new());
    for (src, href, caption) in figures(&html) {
        assert!(d.join(&src).is_file() && d.join(&href).is_file(), "{src} or {href} missing");
        let img = read_image(d.join(&src), Format::Png8, unit).unwrap();
        if img.channels != 1 {
            continue;
        }
        // A grey picture spans (nearly) black to white and says over which values.
        let lo = img.data.iter().cloned().fold(f32::INFINITY, f32::min);
        let hi = img.data.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
        assert!(lo <= 0.05 && hi >= 0.95, "{src} spans only levels {lo}..{hi}");
        let (black, white, why) = stated_range(&caption).unwrap_or_else(|| panic!("{src}: no range in {caption:?}"));
        assert!(black < white, "{src}: {caption}");
        grey.push(src.clone());
        // A map's preview links to the 16-bit map: its stated min and max are the map's.
        if href != src && why == "this image's min and max" {
            let map = read_map(d.join(&href)).unwrap();
            let (mlo, mhi) = map.image.data.iter().fold((f32::MAX, f32::MIN), |(a, b), &v| (a.min(v), b.max(v)));
            let r = map.sidecar.value.range().unwrap();
            let tol = 6e-4 + (r.max() - r.min()) / 65535.0;
            assert!(
                (mlo as f64 - black).abs() <= tol && (mhi as f64 - white).abs() <= tol,
                "{src}: caption says {black}..{white}, the map holds {mlo}..{mhi}"
            );
            previews.push(src);
        }
    }
    // Maps, planes and unbounded images of 9 noises and fractals, the first section, Fig. 8.
    assert!(grey.len() >= 31, "{} grey pictures: {grey:?}", grey.len());
    assert!(previews.iter().any(|p| p == "maps/perlin-turbulence-preview.png"), "{previews:?}");
    assert!(previews.len() >= 7, "{previews:?}");

    // The README shows exactly the pictures of readme/, and docs/images holds them all.
    let shown = readme_pictures();
    let written: BTreeSet<String> = files_in(&d.join("readme")).into_iter().collect();
    assert_eq!(shown, written);
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/images");
    for f in &shown {
        assert!(docs.join(f).is_file(), "docs/images/{f} missing: cp demo-out/readme/*.png docs/images/");
    }
}
