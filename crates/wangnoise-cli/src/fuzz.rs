//! The argument fuzzer's harness (docs/fuzzing.md): arbitrary bytes read as a command line and
//! run by [`crate::run_code`] in-process, in a scratch folder of small fixture files.
//!
//! An input is UTF-8 text, one argument a line; the first line is the subcommand. Each run
//! must end with exit 0 or 2 (a panic, another code or a hang is a finding), and must leave no
//! temporary file behind. Paths stay inside the scratch folder: an input with an absolute path,
//! a `..` component, a NUL byte or a subcommand that writes outside it (`demo`, `bench`) is
//! skipped. Small defaults are added where the input gives none (`--max-memory-mib 8`, a
//! 16 px tile of 4 px cells, 2x2 plane tiles), so that a run takes microseconds, not seconds;
//! an input that gives its own value tests that value (a memory limit above 16 MiB is skipped).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Subcommands run by the harness (`demo` writes a gallery, `bench` times for minutes, `view`
/// serves until stopped).
const RUN: [&str; 5] = ["generate", "plane", "sample", "analyze", "shader"];

/// The scratch folder and its fixtures' bytes, made once a process.
struct Scratch {
    dir: PathBuf,
    fixtures: BTreeMap<String, Vec<u8>>,
}

static SCRATCH: OnceLock<Scratch> = OnceLock::new();

/// The fixtures an input can name: a map in each format, a plain image, a recipe, bad files.
fn make_fixtures(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let old = std::env::current_dir().expect("a current directory");
    std::env::set_current_dir(dir).expect("the scratch folder");
    let small = ["--tile-size", "16", "--cell-size", "4"];
    for (noise, out) in [("perlin", "m.png"), ("gabor", "g.npy"), ("worley", "w.exr")] {
        let tile = if noise == "worley" { ["--tile-size", "32", "--cell-size", "4"] } else { small };
        let args = [&["wangnoise", "generate", noise][..], &tile, &["-o", out]].concat();
        assert_eq!(quietly(|| crate::run_code(args)), 0, "fixture {out}");
    }
    let plane = ["wangnoise", "plane", "perlin", "--tile-size", "16", "--cell-size", "4", "--tiles", "4x4"];
    // The same size as m.png, so that `analyze m.json --against p.npy` can compare them.
    assert_eq!(quietly(|| crate::run_code([&plane[..], &["-o", "p.npy"]].concat())), 0);
    std::fs::write("r.toml", crate::recipe::builtin("marble").expect("the marble recipe ships")).unwrap();
    std::fs::write("empty.png", b"").unwrap();
    std::fs::write("junk.json", b"{\"format\": \"wangnoise-map\", \"version\": 2}").unwrap();
    std::env::set_current_dir(old).expect("back to the first directory");
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap()))
        .collect()
}

fn scratch() -> &'static Scratch {
    SCRATCH.get_or_init(|| {
        // tmpfs where there is one: every output is synced to disk, which would dominate a run.
        let base = if Path::new("/dev/shm").is_dir() { PathBuf::from("/dev/shm") } else { std::env::temp_dir() };
        sweep_dead_scratch(&base);
        let dir = base.join(format!("{SCRATCH_PREFIX}{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        redirect_stdin_to_null();
        let fixtures = make_fixtures(&dir);
        Scratch { dir, fixtures }
    })
}

const SCRATCH_PREFIX: &str = "wangnoise-fuzz-cli-";

/// Remove the scratch folders of harness processes that no longer run.
fn sweep_dead_scratch(base: &Path) {
    #[cfg(unix)]
    for e in std::fs::read_dir(base).into_iter().flatten().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = name.strip_prefix(SCRATCH_PREFIX).and_then(|p| p.parse::<i32>().ok()) else { continue };
        // SAFETY: signal 0 only checks that the process exists.
        let dead =
            unsafe { libc::kill(pid, 0) } != 0 && std::io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH);
        if dead {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// Remove this process's scratch folder (the stable replay calls it when done).
pub fn remove_scratch() {
    if let Some(s) = SCRATCH.get() {
        let _ = std::fs::remove_dir_all(&s.dir);
    }
}

/// `sample` without points reads stdin: give it an empty one, so it answers and ends.
fn redirect_stdin_to_null() {
    #[cfg(unix)]
    {
        use std::os::unix::io::AsRawFd;
        let null = std::fs::File::open("/dev/null").expect("/dev/null");
        // SAFETY: dup2 onto fd 0 of two descriptors we own; `null` is closed afterwards.
        unsafe { libc::dup2(null.as_raw_fd(), 0) };
    }
}

/// Run `f` with stdout and stderr sent to /dev/null (the commands' reports would drown a
/// test's output), restoring both after.
pub fn quietly<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(unix)]
    {
        use std::io::Write;
        use std::os::unix::io::AsRawFd;
        let _ = std::io::stdout().flush();
        let null = std::fs::OpenOptions::new().write(true).open("/dev/null").expect("/dev/null");
        // SAFETY: dup/dup2 on descriptors 1 and 2 and ones we own; the saved copies are put back.
        let saved = unsafe { [libc::dup(1), libc::dup(2)] };
        unsafe {
            libc::dup2(null.as_raw_fd(), 1);
            libc::dup2(null.as_raw_fd(), 2);
        }
        let r = f();
        let _ = std::io::stdout().flush();
        unsafe {
            libc::dup2(saved[0], 1);
            libc::dup2(saved[1], 2);
            libc::close(saved[0]);
            libc::close(saved[1]);
        }
        r
    }
    #[cfg(not(unix))]
    f()
}

/// The command line an input stands for, or None if the harness skips it.
pub fn command_line(data: &[u8]) -> Option<Vec<String>> {
    let text = std::str::from_utf8(data).ok()?;
    let mut args: Vec<String> = text.split('\n').map(str::to_string).collect();
    let sub = args.first()?.clone();
    if !RUN.contains(&sub.as_str()) || args.len() > 64 {
        return None;
    }
    for a in &args {
        let stays_inside = !a.starts_with('/') && !a.contains('\0') && !a.split(['/', '=']).any(|c| c == "..");
        if !stays_inside || a.len() > 256 {
            return None;
        }
    }
    let has = |flag: &str| args.iter().any(|a| a == flag || a.starts_with(&format!("{flag}=")));
    // Work is kept small (an instrumented build is 30x slower): an input may lower the memory
    // limit, not raise it past what a run does in milliseconds.
    let limit_too_high =
        args.windows(2).any(|w| w[0] == "--max-memory-mib" && w[1].parse::<f64>().is_ok_and(|v| v > 16.0))
            || args
                .iter()
                .any(|a| a.strip_prefix("--max-memory-mib=").is_some_and(|v| v.parse::<f64>().is_ok_and(|v| v > 16.0)));
    if limit_too_high {
        return None;
    }
    let mut extra: Vec<&str> = Vec::new();
    if sub != "shader" && sub != "sample" && !has("--max-memory-mib") {
        extra.extend(["--max-memory-mib", "8"]);
    }
    let from_file = has("--from") || has("--recipe");
    // (`sample` keeps its defaults: it evaluates points, and refuses tile flags without tiles.)
    if matches!(sub.as_str(), "generate" | "plane") && !from_file {
        if !has("--tile-size") {
            extra.extend(["--tile-size", "16"]);
        }
        if !has("--cell-size") {
            extra.extend(["--cell-size", "4"]);
        }
    }
    if sub == "plane" && !has("--tiles") {
        extra.extend(["--tiles", "2x2"]);
    }
    // After the subcommand, before the input's own arguments (a trailing `--` stays last).
    let tail = args.split_off(1);
    args.extend(extra.into_iter().map(String::from));
    args.extend(tail);
    args.insert(0, "wangnoise".into());
    Some(args)
}

/// Run one input (the fuzz target's body) and return its exit code (None if skipped). Panics
/// on a finding: an exit code other than 0 or 2, or a temporary file left in the scratch folder.
pub fn run_input(data: &[u8]) -> Option<u8> {
    let args = command_line(data)?;
    let s = scratch();
    reset(s);
    let old = std::env::current_dir().expect("a current directory");
    std::env::set_current_dir(&s.dir).expect("the scratch folder");
    let code = crate::run_code(&args);
    std::env::set_current_dir(old).expect("back to the first directory");
    assert!(code == 0 || code == crate::EXIT_BAD_INPUT, "exit code {code} for {args:?}");
    // Temporaries are hidden `.NAME.PID[.N].tmp` with this process's PID (an output the input
    // names may be hidden and end in .tmp too).
    let pid = format!(".{}.", std::process::id());
    let is_temp = |n: &String| {
        let name = n.rsplit('/').next().unwrap_or(n);
        name.starts_with('.') && name.ends_with(".tmp") && name.contains(&pid)
    };
    let left: Vec<String> = walk(&s.dir).into_iter().filter(is_temp).collect();
    assert!(left.is_empty(), "temporary files left: {left:?} by {args:?}");
    Some(code)
}

/// Every name below `dir` (files and folders), relative.
fn walk(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            out.push(p.strip_prefix(dir).unwrap_or(&p).to_string_lossy().into_owned());
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                stack.push(p);
            }
        }
    }
    out
}

/// Back to the fixtures alone: what the last run wrote is removed, a changed fixture restored.
fn reset(s: &Scratch) {
    for e in std::fs::read_dir(&s.dir).into_iter().flatten().flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let path = e.path();
        match s.fixtures.get(&name) {
            Some(bytes) if e.file_type().is_ok_and(|t| t.is_file()) => {
                if std::fs::read(&path).ok().as_deref() != Some(bytes.as_slice()) {
                    std::fs::write(&path, bytes).expect("restore a fixture");
                }
            }
            _ if e.file_type().is_ok_and(|t| t.is_dir()) => {
                let _ = std::fs::remove_dir_all(&path);
            }
            _ => {
                let _ = std::fs::remove_file(&path);
            }
        }
    }
    for (name, bytes) in &s.fixtures {
        let path = s.dir.join(name);
        if !path.is_file() {
            std::fs::write(path, bytes).expect("restore a fixture");
        }
    }
}
