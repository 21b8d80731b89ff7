//! Random combinations of the CLI's arguments (issue 12's argument fuzzing, as a stable test):
//! every run must exit 0 or 2 with a message, within its time limit, and never panic.

mod common;

use common::*;

/// Flags with plausible and hostile values, mixed at random.
const FLAGS: &[&[&str]] = &[
    &["--colors", "2", "3", "0", "17", "-1", "4294967296"],
    &["--tile-size", "16", "32", "0", "7", "-8", "99999999"],
    &["--cell-size", "4", "8", "0", "3", "65536"],
    &["--band", "0", "1", "2", "1000"],
    &["--seed", "0", "7", "-5", "x"],
    &["--fractal", "none", "fbm", "turbulence", "bogus"],
    &["--octaves", "1", "2", "3", "0", "40"],
    &["--lacunarity", "2", "3", "1", "0"],
    &["--gain", "0.5", "0", "-1", "nan", "inf", "1e300"],
    &["--mapping", "pcg", "md5", "perm:4", "perm:3", "bbs", "bbs:0:0", "stochastic:2x2", "stochastic:0x0", "x"],
    &["--mapping-seed", "1", "-1"],
    &["--tiles", "1x1", "2x1", "0x1", "x", "1x", "99999x99999"],
    &["--origin", "0,0", "-3,2", "2147483647,0", "-2147483648,-2147483648", "1e9,0", ","],
    &["--format", "png8", "png16", "exr", "npy", "tiff"],
    &["--range", "nominal", "measured", "0,1", "1,0"],
    &["--magnitude", "1", "0", "-1", "1e-300", "nan"],
    &["--f0", "0.1", "0.6", "-0.1", "inf"],
    &["--impulses", "8", "0", "1e-300", "2000"],
    &["--points", "1", "0", "65", "2.5"],
    &["--metric", "euclidean", "manhattan", "bogus"],
    &["--worley-output", "f1", "f2", "f2-f1", "bogus"],
    &["--table", "seeded", "reference"],
    &["--modulus", "2", "1", "65536", "59989"],
    &["--addressing", "unbounded", "periodic:64", "periodic:0", "periodic:-1", "wang-map", "wang-plane", "x"],
    &["--path", "optimized", "default"],
    &["--show-edges"],
    &["--force"],
];

const NOISES: &[&str] =
    &["perlin", "perlin-xor", "olano", "better-gradient", "gabor", "gabor-isotropic", "worley", "nope"];
const POINTS: &[&str] = &["1,2", "0.5,-3.25,7", "1e40,0", "nan,1", "1,2,3,4", "", "-0,-0"];

#[test]
fn random_argument_combinations_never_crash() {
    let d = tmp("argfuzz");
    // The core's seeded generator (not a hash the inputs meet), uniform in 0..n.
    let mut rng = wangnoise::hash::SplitMix64::new(0x2545_f491_4f6c_dd1du64);
    let mut next = move |n: usize| rng.below(n as u32) as usize;
    for round in 0..160 {
        let cmd = ["generate", "plane", "sample"][next(3)];
        let out = d.join(format!("o{round}.{}", ["png", "exr", "npy", "json", "txt"][next(5)]));
        let mut args: Vec<String> = vec![cmd.into()];
        if next(8) != 0 {
            args.push(NOISES[next(NOISES.len())].into());
        }
        for _ in 0..next(5) {
            let f = FLAGS[next(FLAGS.len())];
            args.push(f[0].into());
            if f.len() > 1 {
                args.push(f[1 + next(f.len() - 1)].into());
            }
        }
        if cmd == "sample" {
            args.push(POINTS[next(POINTS.len())].into());
        } else {
            args.extend(["--max-memory-mib".into(), "64".into(), "-o".into(), out.to_str().unwrap().into()]);
        }
        let o = std::process::Command::new("timeout")
            .arg("60")
            .arg(env!("CARGO_BIN_EXE_wangnoise"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        let code = o.status.code();
        assert!(code == Some(0) || code == Some(2), "{args:?}: exit {code:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        if code == Some(2) {
            assert!(err.contains("error"), "{args:?}: exit 2 without a message: {err}");
        }
    }
    assert!(files_in(&d).iter().all(|f| !f.starts_with('.')), "temporary files left: {:?}", files_in(&d));
}
