//! Hostile and careless input (issue 12): never a crash, a hang, a lie or a destroyed file.

mod common;

use common::*;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small map `stem.png` + `stem.json` in `d`.
fn small_map(d: &Path, stem: &str, seed: &str) -> std::path::PathBuf {
    let out = d.join(format!("{stem}.png"));
    ok(&["generate", "perlin", "--tile-size", "32", "--cell-size", "8", "--seed", seed, "-o", s(&out)]);
    out
}

/// The values of a map rendered by the library from what its sidecar records.
fn render_from_sidecar(map: &wangnoise_io::LoadedMap) -> Vec<f32> {
    let sc = &map.sidecar;
    let spec = wangnoise_io::spec_from_sidecar(sc).unwrap();
    let t = sc.tiling();
    let f = wangnoise::field::Field::new(&spec, &wangnoise::field::Addressing::WangMap(t)).unwrap();
    wangnoise::raster::render_map(&f, &t, wangnoise::field::RenderPath::Optimized, None)
}

#[test]
fn concurrent_writers_leave_a_matching_pair() {
    let d = tmp("race");
    let out = d.join("m.png");
    for round in 0..10 {
        let spawn = |seed: &str| {
            bin()
                .args(["generate", "perlin", "--tile-size", "32", "--cell-size", "8", "--seed", seed, "-o", s(&out)])
                .stdout(Stdio::null())
                .spawn()
                .unwrap()
        };
        let (mut a, mut b) = (spawn("1"), spawn("2"));
        assert!(a.wait().unwrap().success() && b.wait().unwrap().success());
        let map = wangnoise_io::read_map(d.join("m.json")).unwrap();
        let want = render_from_sidecar(&map);
        let step = 2.0 / 65535.0;
        assert!(
            map.image.data.iter().zip(&want).all(|(a, b)| (a - b).abs() <= step),
            "round {round}: the image is not the one its sidecar (seed {}) describes",
            map.sidecar.seed
        );
        assert_eq!(files_in(&d), vec!["m.json", "m.png"], "round {round}");
    }
}

#[test]
fn an_output_that_is_an_input_is_refused() {
    let d = tmp("self");
    let png = small_map(&d, "m", "1");
    let before = std::fs::read(&png).unwrap();
    let json = d.join("m.json");
    refused(&["plane", "--from", s(&json), "--tiles", "1x1", "-o", s(&png)], &["m.png", "is the input"]);
    std::os::unix::fs::symlink(&png, d.join("alias.png")).unwrap();
    let alias = d.join("alias.png");
    refused(&["plane", "--from", s(&json), "--tiles", "1x1", "-o", s(&alias)], &["is the input"]);
    refused(&["shader", "--from", s(&json), "-o", s(&json)], &["m.json", "is the input"]);
    let recipe = d.join("r.toml");
    std::fs::write(&recipe, "name = \"r\"\noutput = \"0.5\"\n").unwrap();
    let as_json = d.join("r.json");
    std::fs::copy(&recipe, &as_json).unwrap();
    refused(&["generate", "--recipe", s(&as_json), "-o", s(&d.join("r.png"))], &["is the input"]);
    assert_eq!(std::fs::read(&png).unwrap(), before, "the map's image changed");
    assert!(wangnoise_io::read_map(&json).is_ok());
}

#[test]
fn another_maps_sidecar_or_a_foreign_json_is_not_replaced_without_force() {
    let d = tmp("orphan");
    small_map(&d, "c", "1");
    let json = std::fs::read(d.join("c.json")).unwrap();
    let npy = d.join("c.npy");
    refused(
        &["generate", "perlin", "--tile-size", "32", "--cell-size", "8", "-o", s(&npy)],
        &["c.json is the sidecar of c.png", "--force"],
    );
    assert_eq!(std::fs::read(d.join("c.json")).unwrap(), json);
    // Writing the same map again is fine; --force says what it replaces.
    small_map(&d, "c", "2");
    let o = run(&["generate", "perlin", "--tile-size", "32", "--cell-size", "8", "-o", s(&npy), "--force"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("c.png"));
    std::fs::write(d.join("notes.json"), "{\"mine\": true}").unwrap();
    refused(&["generate", "perlin", "-o", s(&d.join("notes.png"))], &["not a wangnoise sidecar"]);
    assert_eq!(std::fs::read_to_string(d.join("notes.json")).unwrap(), "{\"mine\": true}");
}

#[test]
fn device_fifo_and_symlink_outputs() {
    let d = tmp("special");
    let fifo = d.join("f.png");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    refused(&["plane", "perlin", "--tiles", "1x1", "-o", s(&fifo)], &["f.png", "FIFO"]);
    let dev = d.join("null.png");
    std::os::unix::fs::symlink("/dev/null", &dev).unwrap();
    refused(&["plane", "perlin", "--tiles", "1x1", "-o", s(&dev)], &["device"]);
    refused(&["shader", "-o", s(&d.join("f.png"))], &["FIFO"]);
    refused(&["bench", "--size", "64", "--reps", "1", "--warmup", "0", "-o", s(&fifo)], &["FIFO"]);
    // A symlink to a regular file: the file is replaced, the link stays a link.
    let real = d.join("real.png");
    std::fs::write(&real, b"old").unwrap();
    let link = d.join("link.png");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    ok(&["plane", "perlin", "--tiles", "1x1", "--tile-size", "32", "--cell-size", "8", "-o", s(&link)]);
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert!(std::fs::read(&real).unwrap().starts_with(b"\x89PNG"));
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(std::os::unix::fs::FileTypeExt::is_fifo(&kind), "the FIFO was replaced");
}

/// A PNG of only a header declaring `w x h` 16-bit grey pixels (valid CRCs, no data).
fn png_header_only(w: u32, h: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in bytes {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xedb8_8320 ^ (c >> 1) } else { c >> 1 };
            }
        }
        !c
    }
    let chunk = |kind: &[u8], data: &[u8]| {
        let mut v = (data.len() as u32).to_be_bytes().to_vec();
        let body: Vec<u8> = kind.iter().chain(data).copied().collect();
        v.extend(&body);
        v.extend(crc32(&body).to_be_bytes());
        v
    };
    let mut ihdr = w.to_be_bytes().to_vec();
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([16, 0, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(chunk(b"IHDR", &ihdr));
    png.extend(chunk(b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]));
    png.extend(chunk(b"IEND", &[]));
    png
}

#[test]
fn png_size_bombs_are_refused_before_decoding() {
    let d = tmp("bomb");
    let bomb = d.join("bomb.png");
    std::fs::write(&bomb, png_header_only(1 << 30, 1 << 30)).unwrap();
    refused(&["analyze", s(&bomb), "-o", s(&d.join("out"))], &["bomb.png", "needs about", "--max-memory-mib"]);
    // The same header behind a sidecar, for plane --from.
    let png = small_map(&d, "m", "1");
    std::fs::write(&png, png_header_only(1 << 30, 1 << 30)).unwrap();
    refused(&["plane", "--from", s(&d.join("m.json")), "-o", s(&d.join("p.png"))], &["m.png"]);
    // A real, highly compressed picture whose decoded size exceeds a small limit.
    let zeros = d.join("zeros.png");
    wangnoise_io::write_png_grey8(&zeros, 4096, 4096, &vec![0u8; 4096 * 4096]).unwrap();
    assert!(std::fs::metadata(&zeros).unwrap().len() < 1 << 20);
    refused(&["analyze", s(&zeros), "--max-memory-mib", "64", "-o", s(&d.join("out"))], &["needs about"]);
    assert!(!d.join("out").exists());
}

#[test]
fn recipe_expressions_are_bounded() {
    let d = tmp("deep");
    let cases = [
        format!("{}0.5{}", "(".repeat(10_000), ")".repeat(10_000)),
        format!("{}0.5{}", "sin(".repeat(20_000), ")".repeat(20_000)),
        vec!["0.001"; 20_000].join(" + "),
    ];
    for (i, out) in cases.iter().enumerate() {
        let r = d.join(format!("r{i}.toml"));
        std::fs::write(&r, format!("name = \"deep\"\noutput = \"{out}\"\n")).unwrap();
        let o = run(&["generate", "--recipe", s(&r), "-o", s(&d.join("r.png"))]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "case {i}: {err}");
        assert!(
            err.contains("levels deep") || err.contains("tokens") || err.contains("longer than"),
            "case {i}: {err}"
        );
        assert!(err.len() < 1000, "case {i}: the message echoes the whole expression");
    }
}

#[test]
fn recipes_never_write_inf_or_nan() {
    let d = tmp("recipe-inf");
    let write = |name: &str, output: &str| {
        let r = d.join(format!("{name}.toml"));
        std::fs::write(
            &r,
            format!(
                "name = \"{name}\"\noutput = \"{output}\"\n[tiling]\ntile_size = 32\n[noises.t]\nnoise = \"perlin\"\ncell_size = 8\n"
            ),
        )
        .unwrap();
        r
    };
    refused(&["generate", "--recipe", s(&write("div", "t / 0")), "-o", s(&d.join("a.png"))], &["non-finite"]);
    refused(&["generate", "--recipe", s(&write("big", "1e99 * t")), "-o", s(&d.join("b.png"))], &["1e99", "32-bit"]);
    refused(&["generate", "--recipe", s(&write("times", "t × 2")), "-o", s(&d.join("c.png"))], &["'×'", "use *"]);
    assert!(files_in(&d).iter().all(|f| f.ends_with(".toml")), "{:?}", files_in(&d));
}

#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let o = bin().args(["shader", "--lang", "wgsl"]).stdout(full).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("standard output") && !err.contains("panicked"), "{err}");
}

#[test]
fn a_thread_pool_that_cannot_start_is_reported() {
    // 2000 threads of 2 MiB stacks cannot fit 146 MiB of address space; one malloc arena keeps
    // the threads that did start from taking the rest of it.
    let script =
        format!("ulimit -v 150000; exec {} generate perlin -o /dev/null/x.png", env!("CARGO_BIN_EXE_wangnoise"));
    let o = Command::new("sh")
        .args(["-c", &script])
        .env("RAYON_NUM_THREADS", "2000")
        .env("MALLOC_ARENA_MAX", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot start the worker threads") && !err.contains("panicked"), "{err}");
}

#[test]
fn sample_answers_a_line_while_stdin_stays_open() {
    let mut child = bin()
        .args(["sample", "perlin"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    writeln!(stdin, "1.5,2.5").unwrap();
    stdin.flush().unwrap();
    let stdout = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = BufReader::new(stdout).read_line(&mut line);
        let _ = tx.send(line);
    });
    // A deadlock shows as no answer at all while stdin is held open; the wait is generous.
    let answer = rx.recv_timeout(Duration::from_secs(20));
    drop(stdin);
    let _ = child.kill();
    let _ = child.wait();
    let answer = answer.expect("no answer while stdin stayed open: sample waits for the end of input");
    let want = ok(&["sample", "perlin", "1.5,2.5"]);
    assert_eq!(answer, want);
}

#[test]
fn gabor_parameters_outside_the_arithmetic_are_refused() {
    for (flag, value) in
        [("--impulses", "1e-300"), ("--f0", "1e300"), ("--magnitude", "1e-300"), ("--magnitude", "1e300")]
    {
        refused(&["generate", "gabor", flag, value, "-o", "/nonexistent/x.png"], &[flag]);
    }
    // The bench's "no impulses" density and the edges of each range still work and are finite.
    for (flag, value) in [("--impulses", "1e-12"), ("--f0", "0.5"), ("--magnitude", "1e100")] {
        let out = ok(&["sample", "gabor", flag, value, "3.5,4.5", "100.5,7.25"]);
        assert!(out.lines().all(|l| l.parse::<f32>().unwrap().is_finite()), "{flag} {value}: {out}");
    }
}

#[test]
fn far_coordinates_are_refused_or_exact() {
    refused(&["sample", "perlin", "1e40,1e40"], &["1e40", "32-bit"]);
    refused(&["sample", "perlin", "--cell-size", "1", "3e9,0.5"], &["3e9"]);
    // Cell 8, tile 32: exact to 2^30 cells = 2^33 px = 2^28 tiles.
    let edge = (1i64 << 28) - 4;
    let far = (1i64 << 28) + 4;
    let d = tmp("far");
    let t = ["--tile-size", "32", "--cell-size", "8"];
    refused(
        &[&["plane", "perlin", "--origin", &format!("{far},0"), "-o", s(&d.join("x.npy"))][..], &t].concat(),
        &["coordinate"],
    );
    refused(
        &["plane", "perlin", "--origin", "2147483647,0", "--tiles", "2x1", "-o", s(&d.join("x.npy"))],
        &["32-bit tile index"],
    );
    // Just inside the range, the direct plane equals the plane read from the map, bit for bit.
    let map = d.join("m.npy");
    ok(&[&["generate", "perlin", "-o", s(&map)][..], &t].concat());
    let origin = format!("{edge},-{edge}");
    let (direct, from) = (d.join("direct.npy"), d.join("from.npy"));
    ok(&[&["plane", "perlin", "--tiles", "3x2", "--origin", &origin, "-o", s(&direct)][..], &t].concat());
    ok(&["plane", "--from", s(&d.join("m.json")), "--tiles", "3x2", "--origin", &origin, "-o", s(&from)]);
    assert_eq!(std::fs::read(&direct).unwrap(), std::fs::read(&from).unwrap());
}

#[test]
fn flags_that_would_do_nothing_are_refused() {
    let d = tmp("noop");
    let png = small_map(&d, "m", "1");
    let json = d.join("m.json");
    let o = s(&d.join("o.png")).to_string();
    refused(&["generate", "perlin", "--octaves", "3", "-o", &o], &["--octaves", "--fractal"]);
    refused(&["generate", "perlin", "--fractal", "none", "--gain", "0.6", "-o", &o], &["--gain"]);
    for flag in
        [["--tile-size", "64"], ["--colors", "3"], ["--cell-size", "4"], ["--seed", "3"], ["--range", "measured"]]
    {
        refused(&["plane", "--from", s(&json), flag[0], flag[1], "-o", &o], &[flag[0], "--from"]);
    }
    refused(&["analyze", s(&json), "--zoom", "0", "-o", s(&d.join("a"))], &["--zoom 0"]);
    refused(&["analyze", s(&json), "--tile-size", "32", "-o", s(&d.join("a"))], &["--tile-size"]);
    refused(&["analyze", s(&json), "--range", "-1,1", "-o", s(&d.join("a"))], &["--range"]);
    refused(&["sample", "perlin", "--tile-size", "64", "1,2"], &["--tile-size", "unbounded"]);
    refused(&["sample", "perlin", "--addressing", "wang-map", "--mapping", "md5", "1,2"], &["--mapping"]);
    assert!(png.exists());
}

#[test]
fn refused_analyses_leave_no_files() {
    let d = tmp("analyze-refused");
    let json = {
        small_map(&d, "m", "1");
        d.join("m.json")
    };
    let out = d.join("out");
    let before = files_in(&d);
    for extra in [
        &["--zoom", "0"][..],
        &["--bins", "0"],
        &["--plane-tiles", "0x3"],
        &["--mapping", "perm:3"],
        &["--feature", "1e9"],
        &["--decades", "-1"],
        &["--max-memory-mib", "1"],
        &["--against", "/nonexistent.npy"],
    ] {
        let o = run(&[&["analyze", s(&json), "-o", s(&out)][..], extra].concat());
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(files_in(&d), before, "{extra:?} left files");
    }
    // Constant and non-finite images are named as such.
    let flat = d.join("flat.npy");
    wangnoise_io::write_image(
        &flat,
        &wangnoise_io::MapImage::grey(64, 64, vec![0.25; 4096]).unwrap(),
        wangnoise_io::Format::Npy,
        wangnoise_io::ValueRange::new(0.0, 1.0).unwrap(),
    )
    .unwrap();
    refused(&["analyze", s(&flat), "-o", s(&out)], &["every value is 0.25"]);
    let mut v = vec![0.5f32; 4096];
    v[7] = f32::NAN;
    let nan = d.join("nan.npy");
    wangnoise_io::write_image(
        &nan,
        &wangnoise_io::MapImage::grey(64, 64, v).unwrap(),
        wangnoise_io::Format::Npy,
        wangnoise_io::ValueRange::new(0.0, 1.0).unwrap(),
    )
    .unwrap();
    refused(&["analyze", s(&nan), "-o", s(&out)], &["NaN or infinite"]);
    assert!(!out.exists());
    // A successful run appears whole.
    ok(&["analyze", s(&json), "--plane-tiles", "4x2", "-o", s(&out)]);
    assert!(out.join("report.json").is_file());
    assert!(files_in(&d).iter().all(|f| !f.starts_with('.')), "{:?}", files_in(&d));
}

/// Whether `d` holds a hidden temporary file.
fn has_temp(d: &Path) -> bool {
    files_in(d).iter().any(|f| f.starts_with('.') && f.ends_with(".tmp"))
}

/// Send `signal` (a `kill` name: INT, TERM, HUP, KILL) to `child` as soon as `caught` holds,
/// polling for up to 10 s; false if the child ended first.
fn signal_when(child: &mut std::process::Child, signal: &str, caught: impl Fn() -> bool) -> bool {
    for _ in 0..5000 {
        if caught() {
            Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().unwrap();
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    false
}

#[test]
fn signals_leave_no_temporary_files() {
    let d = tmp("signals");
    let out = d.join("big.png");
    let args = ["generate", "perlin", "--tile-size", "1024", "--cell-size", "16", "-o", s(&out)];
    // Named temporary files (the fallback): caught while one exists, then signalled.
    let mut caught_any = false;
    for signal in ["TERM", "INT", "HUP"] {
        let mut child = bin().args(args).env(wangnoise_io::NAMED_TEMP_ENV, "1").stdout(Stdio::null()).spawn().unwrap();
        let caught = signal_when(&mut child, signal, || has_temp(&d));
        let status = child.wait().unwrap();
        caught_any |= caught;
        assert!(!has_temp(&d), "SIG{signal} left {:?} (caught mid-write: {caught}, {status})", files_in(&d));
    }
    assert!(caught_any, "no run was caught while its temporary file existed");
    // Unnamed temporary files: even SIGKILL at any moment leaves nothing hidden behind.
    for delay in [50, 150, 300, 600] {
        let mut child = bin().args(args).stdout(Stdio::null()).spawn().unwrap();
        std::thread::sleep(Duration::from_millis(delay));
        let _ = child.kill();
        let _ = child.wait();
        assert!(!has_temp(&d), "SIGKILL after {delay} ms left {:?}", files_in(&d));
    }
}

#[test]
fn messages_are_short_and_name_the_problem() {
    let d = tmp("messages");
    // A huge bad line is cut in the message.
    let mut child = bin()
        .args(["sample", "perlin"])
        .stdin(Stdio::piped())
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    {
        let mut stdin = child.stdin.take().unwrap();
        let _ = stdin.write_all(&vec![b'x'; 10 << 20]);
    }
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(err.len() < 400 && err.contains("xxxx"), "{} bytes: {}", err.len(), &err[..err.len().min(400)]);
    refused(&["generate", "perlin", "--seed", "-5"], &["--seed -5", "from 0 to 4294967295"]);
    refused(&["generate", "perlin", "--tile-size", "0"], &["tile size 0", "at least 1"]);
    let empty = d.join("empty.png");
    std::fs::write(&empty, b"").unwrap();
    refused(&["analyze", s(&empty), "-o", s(&d.join("a"))], &["empty"]);
}

/// SIGKILL at any moment of writing a map, then a reader: it reads the map its sidecar
/// describes, or refuses the pair as broken; never values decoded with another run's sidecar.
/// (That the reader notices a broken pair is proved in wangnoise-io's `tests/maps.rs`; the
/// kills here land wherever they land.)
#[test]
fn sigkill_while_writing_a_map_never_gives_wrong_values() {
    let d = tmp("kill-pair");
    let out = d.join("m.png");
    let json = d.join("m.json");
    // Every run writes a map of the same size, so that only the sidecar's CRC-32 can tell a
    // broken pair.
    let args = |seed: &str| {
        let o = s(&out).to_string();
        ["generate", "perlin", "--tile-size", "64", "--cell-size", "8", "--seed", seed, "-o", &o].map(String::from)
    };
    let write = |seed: &str| ok(&args(seed).iter().map(String::as_str).collect::<Vec<_>>());
    write("100");
    let step = 2.0 / 65535.0;
    for i in 0..24u32 {
        let mut child = bin().args(args(&i.to_string())).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
        // Delays spread over the run (about 20-60 ms here), so the kill lands in every phase.
        std::thread::sleep(Duration::from_micros(2500 * i as u64));
        let _ = child.kill();
        let _ = child.wait();
        match wangnoise_io::read_map(&json) {
            Ok(map) => {
                let want = render_from_sidecar(&map);
                assert!(
                    map.image.data.iter().zip(&want).all(|(a, b)| (a - b).abs() <= step),
                    "kill {i}: the image is not the one its sidecar (seed {}) describes",
                    map.sidecar.seed
                );
            }
            Err(e) => {
                let e = e.to_string();
                assert!(e.contains("CRC-32") || e.contains("no sidecar"), "kill {i}: {e}");
                write("100");
            }
        }
    }
    // Whatever the kills left hidden, the next writer of the same map sweeps it away.
    write("100");
    assert_eq!(files_in(&d), vec!["m.json", "m.png"]);
}

/// An analysis stopped by a signal leaves no hidden folder; one killed with SIGKILL (which no
/// process can catch) leaves one that the next analysis into the same folder removes.
#[test]
fn an_interrupted_analysis_leaves_nothing_behind() {
    let d = tmp("kill-analyze");
    let map = d.join("m.png");
    ok(&["generate", "perlin", "--tile-size", "512", "--cell-size", "16", "-o", s(&map)]);
    let out = d.join("a");
    let staged = |d: &Path| files_in(d).into_iter().filter(|f| f.starts_with(".a.") && f.ends_with(".tmp")).count();
    let mut caught_any = false;
    for signal in ["INT", "TERM", "KILL"] {
        let mut child = bin()
            .args(["analyze", s(&d.join("m.json")), "-o", s(&out)])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let caught = signal_when(&mut child, signal, || staged(&d) > 0);
        let status = child.wait().unwrap();
        caught_any |= caught;
        if signal != "KILL" {
            assert_eq!(staged(&d), 0, "SIG{signal} left {:?} (caught: {caught}, {status})", files_in(&d));
        }
    }
    assert!(caught_any, "no analysis was caught while it was writing");
    ok(&["analyze", s(&d.join("m.json")), "-o", s(&out)]);
    assert_eq!(staged(&d), 0, "the next analysis left {:?}", files_in(&d));
    assert!(out.join("report.json").is_file());
}
