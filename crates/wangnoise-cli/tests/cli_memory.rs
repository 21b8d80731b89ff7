//! Each command's memory estimate (what --max-memory-mib is compared with) covers its real
//! peak: the peak resident memory of the child, read by wait4, is at most the estimate plus the
//! program's own baseline (a tiny run's peak).

mod common;

use common::*;
use std::path::Path;
use std::process::Stdio;

/// Peak resident memory in MiB and whether the run succeeded.
fn peak_mib(args: &[&str]) -> (f64, bool) {
    let child = bin().args(args).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let mut status = 0;
    // SAFETY: plain wait4 on our own child, with zeroed out-parameters.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    assert_eq!(r, child.id() as i32);
    (usage.ru_maxrss as f64 / 1024.0, libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0)
}

/// The estimate in MiB of a refusal's message, if the request was refused for memory.
fn refused_estimate(args: &[&str], limit: &str) -> Option<f64> {
    let o = run(&[args, &["--max-memory-mib", limit]].concat());
    let err = String::from_utf8_lossy(&o.stderr);
    let at = err.find("needs about ")? + 12;
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    err[at..].split(' ').next()?.parse().ok()
}

/// Runs `args` under a limit of its own estimate (rounded up) and checks its peak. Some
/// commands check in steps (reading an input, then the work): the limit is raised to each
/// estimate reported until the request passes.
fn covered(args: &[&str], base: f64) {
    let mut est = refused_estimate(args, "1").unwrap_or_else(|| panic!("{args:?}: no estimate under 1 MiB"));
    // Messages round to 0.1 MiB: the next whole MiB above that is the limit to try.
    let above = |e: f64| (e + 0.1).ceil().to_string();
    while let Some(e) = refused_estimate(args, &above(est)) {
        assert!(e > est, "{args:?}: refused at its own estimate {est} MiB");
        est = e;
    }
    let limit = above(est);
    let (peak, ok) = peak_mib(&[args, &["--max-memory-mib", &limit]].concat());
    assert!(ok, "{args:?} failed under its own estimate {est} MiB");
    eprintln!("{args:?}: peak {peak:.1} MiB, estimate {est:.1} MiB, baseline {base:.1} MiB");
    assert!(peak <= est + base, "{args:?}: peak {peak:.1} MiB over the estimate {est:.1} MiB + baseline {base:.1} MiB");
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn estimates_cover_the_measured_peaks() {
    let d = tmp("memory");
    let (base, ok) =
        peak_mib(&["generate", "perlin", "--tile-size", "8", "--cell-size", "4", "-o", s(&d.join("t.png"))]);
    assert!(ok);
    let big = ["--tile-size", "512", "--cell-size", "16"];
    for ext in ["png", "exr", "npy"] {
        let out = d.join(format!("g.{ext}"));
        covered(&[&["generate", "perlin", "-o", s(&out), "--force"][..], &big].concat(), base);
    }
    covered(
        &["generate", "perlin", "--format", "png8", "-o", s(&d.join("g8.png")), "--force", "--tile-size", "512"],
        base,
    );
    // Engine textures: the map, its chain in f32 and the encoded levels.
    for (fmt, name) in [("r32f", "t.ktx2"), ("bc7", "t.dds")] {
        covered(
            &[&["generate", "perlin", "--mips", "--texture-format", fmt, "-o", s(&d.join(name)), "--force"][..], &big]
                .concat(),
            base,
        );
    }
    // plane --from: the map read in and the plane.
    let map = d.join("m.png");
    ok_quiet(&["generate", "perlin", "--tile-size", "256", "-o", s(&map)]);
    covered(&["plane", "--from", s(&d.join("m.json")), "--tiles", "6x6", "-o", s(&d.join("p.png"))], base);
    covered(
        &["plane", "--from", s(&d.join("m.json")), "--tiles", "12x12", "--level", "1", "-o", s(&d.join("pl.png"))],
        base,
    );
    covered(&["plane", "perlin", "--tiles", "6x6", "--tile-size", "256", "-o", s(&d.join("q.exr"))], base);
    // A Zarr store streamed in chunks: the estimate (and the peak) is per chunk in flight, not
    // the plane's 36 MiB.
    covered(&["plane", "perlin", "--tiles", "24x24", "--chunk", "256x256", "-o", s(&d.join("z.zarr"))], base);
    covered(
        &[
            "plane",
            "--from",
            s(&d.join("m.json")),
            "--tiles",
            "12x12",
            "--chunk",
            "300x200",
            "-o",
            s(&d.join("y.zarr")),
        ],
        base,
    );
    // analyze: a map with its plane, and a plain image against another.
    covered(&["analyze", s(&d.join("m.json")), "--plane-tiles", "4x4", "-o", s(&d.join("a1"))], base);
    ok_quiet(&["plane", "perlin", "--tiles", "8x8", "--tile-size", "64", "-o", s(&d.join("x.npy"))]);
    covered(&["analyze", s(&d.join("x.npy")), "--against", s(&d.join("x.npy")), "-o", s(&d.join("a2"))], base);
    // A recipe of 64 noises.
    let terms: Vec<String> = (0..64).map(|i| format!("n{i}")).collect();
    let mut recipe = format!(
        "name = \"many\"\noutput = \"({}) / 64\"\nrange = [-1, 1]\n[tiling]\ntile_size = 128\n",
        terms.join(" + ")
    );
    for t in &terms {
        recipe += &format!("[noises.{t}]\nnoise = \"perlin\"\ncell_size = 16\n");
    }
    std::fs::write(d.join("many.toml"), recipe).unwrap();
    covered(&["generate", "--recipe", s(&d.join("many.toml")), "-o", s(&d.join("many.png"))], base);
}

fn ok_quiet(args: &[&str]) {
    let _ = ok(args);
}
