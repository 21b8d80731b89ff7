//! Atomic file writes: write a temporary file in the target's directory, then rename it into
//! place. A reader sees the old file or the complete new one, never a half-written one.
//!
//! On Linux the temporary file is unnamed (`O_TMPFILE`): it gets a name only for the instant
//! between `linkat` and `rename`, so even SIGKILL leaves nothing behind. Elsewhere (or where
//! the file system lacks `O_TMPFILE`) it is a hidden named file, removed on error, on panic and,
//! once [`remove_temps_on_signals`] is installed, on SIGINT, SIGTERM and SIGHUP.
//!
//! Outputs that are not regular files are refused (a device, FIFO, socket or directory would be
//! replaced by the rename); a symlink is followed, so the file it points to is replaced and the
//! link stays.

use std::ffi::OsString;
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use crate::error::{IoError, Result};

/// Named temporary files alive right now, removed by the signal handler.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Environment variable that forces named temporary files (tests of the fallback).
pub const NAMED_TEMP_ENV: &str = "WANGNOISE_NAMED_TEMP";

pub(crate) fn register(p: &Path) {
    LIVE.lock().unwrap_or_else(|e| e.into_inner()).push(p.to_path_buf());
}

pub(crate) fn unregister(p: &Path) {
    LIVE.lock().unwrap_or_else(|e| e.into_inner()).retain(|q| q != p);
}

/// Remove the named temporary files of this process on SIGINT, SIGTERM and SIGHUP, then die
/// of the signal as usual. Call once, early in `main`.
pub fn remove_temps_on_signals() -> Result<()> {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
            .map_err(|e| IoError::io(Path::new("signal handlers"), "install", e))?;
        std::thread::Builder::new()
            .name("temp-cleanup".into())
            .spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    for p in LIVE.lock().unwrap_or_else(|e| e.into_inner()).drain(..) {
                        // A temporary file, or a staged folder (StagedDir, a Zarr store's): a
                        // folder is renamed first, so writers still running create nothing more
                        // in it (they address their files by the folder's name, and create no
                        // parents).
                        if fs::remove_file(&p).is_err() {
                            let mut dead = p.clone().into_os_string();
                            dead.push(".dead");
                            let dead = PathBuf::from(dead);
                            let gone = if fs::rename(&p, &dead).is_ok() { dead } else { p };
                            let _ = fs::remove_dir_all(gone);
                        }
                    }
                    let _ = signal_hook::low_level::emulate_default_handler(sig);
                    std::process::exit(128 + sig);
                }
            })
            .map_err(|e| IoError::io(Path::new("signal handler thread"), "start", e))?;
    }
    Ok(())
}

/// Check before any work that `target` can be written: a regular file, a new name, or a
/// symlink to a regular file (refused: devices, FIFOs, sockets, folders, dangling links).
pub fn check_output(target: impl AsRef<Path>) -> Result<()> {
    resolve_output(target.as_ref()).map(|_| ())
}

/// What to write to: the target itself, or the file a symlink points to. Anything that is
/// not a regular file (or a new name) is refused.
pub(crate) fn resolve_output(target: &Path) -> Result<PathBuf> {
    if target.file_name().is_none() {
        return Err(IoError::invalid("output path", target.display(), "accepted: a path that ends in a file name"));
    }
    let meta = match fs::symlink_metadata(target) {
        Ok(m) => m,
        Err(_) => return Ok(target.to_path_buf()), // a new file (a missing folder is reported later)
    };
    let real = if meta.file_type().is_symlink() {
        fs::canonicalize(target).map_err(|_| {
            IoError::invalid(
                "output",
                target.display(),
                "it is a symlink to a missing file; accepted: a regular file, a new name, or a symlink to a regular file",
            )
        })?
    } else {
        target.to_path_buf()
    };
    let meta = fs::metadata(&real).map_err(|e| IoError::io(target, "inspect the output", e))?;
    if !meta.is_file() {
        return Err(IoError::invalid(
            "output",
            target.display(),
            format!(
                "it is {}; accepted: a regular file or a new name (the output is written to a temporary file and renamed, which would replace it)",
                kind_of(&meta)
            ),
        ));
    }
    Ok(real)
}

fn kind_of(meta: &fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// Whether two paths name the same existing file (device and inode, through symlinks).
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::metadata(a), fs::metadata(b)) {
        #[cfg(unix)]
        (Ok(x), Ok(y)) => {
            use std::os::unix::fs::MetadataExt;
            x.dev() == y.dev() && x.ino() == y.ino()
        }
        #[cfg(not(unix))]
        (Ok(_), Ok(_)) => fs::canonicalize(a).ok().is_some_and(|p| fs::canonicalize(b).ok() == Some(p)),
        _ => false,
    }
}

/// A hidden name beside the target, `.<name>.<pid>.<n>.tmp`: pid and counter keep concurrent
/// writers (threads or processes) apart, and the pid tells [`sweep_stale`] whose it is.
pub(crate) fn temp_name(target: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut name = OsString::from(".");
    name.push(target.file_name().unwrap_or_default());
    name.push(format!(".{}.{n}.tmp", std::process::id()));
    target.with_file_name(name)
}

/// The writer's pid in a temporary name made by [`temp_name`] or [`StagedDir`] for a target
/// named `name`: `.<name>.<pid>.<n>.tmp` or `.<name>.<pid>.tmp`.
fn temp_owner(entry: &str, name: &str) -> Option<u32> {
    let rest = entry.strip_prefix('.')?.strip_prefix(name)?.strip_prefix('.')?.strip_suffix(".tmp")?;
    let pid = rest.split('.').next()?;
    let counter_ok = rest.split('.').skip(1).all(|c| !c.is_empty() && c.bytes().all(|b| b.is_ascii_digit()));
    (rest.split('.').count() <= 2 && counter_ok).then(|| pid.parse().ok()).flatten()
}

/// Whether a process with this pid exists (a pid that cannot be checked counts as alive).
fn process_alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else { return true };
        // SAFETY: signal 0 only checks that the process exists; nothing is sent.
        if unsafe { libc::kill(pid, 0) } == 0 {
            return true;
        }
        std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// Remove the temporary files and folders of `target` left by writers that no longer run: a
/// process killed with SIGKILL cannot clean up after itself, so the next writer of the same
/// output does. Best effort; the temporaries of running writers are never touched.
fn sweep_stale(target: &Path) {
    let Some(name) = target.file_name().and_then(|n| n.to_str()) else { return };
    let Ok(entries) = fs::read_dir(parent_dir(target)) else { return };
    let me = std::process::id();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(owner) = file_name.to_str().and_then(|e| temp_owner(e, name)) else { continue };
        if owner == me || process_alive(owner) {
            continue;
        }
        let path = entry.path();
        let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
        let _ = if is_dir { fs::remove_dir_all(&path) } else { fs::remove_file(&path) };
    }
}

/// How the temporary file exists until commit.
#[derive(Debug)]
enum Temp {
    /// An `O_TMPFILE` file without a name, kept open.
    #[cfg(target_os = "linux")]
    Unnamed(File),
    /// A named file (registered for removal on signals).
    Named(PathBuf),
}

/// A complete temporary file waiting to be renamed onto its target.
#[derive(Debug)]
pub(crate) struct Staged {
    temp: Option<Temp>,
    target: PathBuf,
}

fn parent_dir(target: &Path) -> &Path {
    match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

#[cfg(target_os = "linux")]
fn open_unnamed(target: &Path) -> Option<File> {
    use std::os::unix::fs::OpenOptionsExt;
    if std::env::var_os(NAMED_TEMP_ENV).is_some() {
        return None;
    }
    // Any failure (an old kernel, a file system without O_TMPFILE) falls back to a named file.
    // Read too: the sidecar takes a CRC-32 of the finished file (`Staged::crc32`).
    OpenOptions::new().read(true).write(true).mode(0o666).custom_flags(libc::O_TMPFILE).open(parent_dir(target)).ok()
}

impl Staged {
    /// Write a temporary file beside `target` with `fill`, flushed and synced to disk.
    pub(crate) fn write<F>(target: &Path, fill: F) -> Result<Staged>
    where
        F: FnOnce(&mut BufWriter<File>) -> Result<()>,
    {
        let target = resolve_output(target)?;
        sweep_stale(&target);
        let mut staged = Staged { temp: None, target: target.clone() };
        #[cfg(target_os = "linux")]
        let unnamed = open_unnamed(&target);
        #[cfg(not(target_os = "linux"))]
        let unnamed: Option<File> = None;
        let file = match unnamed {
            Some(f) => f,
            None => {
                let tmp = temp_name(&target);
                register(&tmp);
                let f = OpenOptions::new().write(true).create_new(true).open(&tmp).map_err(|e| {
                    unregister(&tmp);
                    open_error(&target, e)
                })?;
                // From here on the guard removes the temporary file on every early return.
                staged.temp = Some(Temp::Named(tmp));
                f
            }
        };
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| IoError::io(&target, "write", e.into_error()))?;
        file.sync_all().map_err(|e| IoError::io(&target, "write", e))?;
        #[cfg(target_os = "linux")]
        if staged.temp.is_none() {
            staged.temp = Some(Temp::Unnamed(file));
        }
        Ok(staged)
    }

    /// The file this will replace (the file a symlink points to).
    pub(crate) fn target(&self) -> &Path {
        &self.target
    }

    /// CRC-32 of the staged file's bytes, read back from the file (the EXR encoder seeks, so
    /// the bytes cannot be hashed on their way out).
    pub(crate) fn crc32(&self) -> Result<u32> {
        use std::io::{Read, Seek, SeekFrom};
        let mut file = match &self.temp {
            #[cfg(target_os = "linux")]
            Some(Temp::Unnamed(f)) => f.try_clone().map_err(|e| IoError::io(&self.target, "read back", e))?,
            Some(Temp::Named(p)) => File::open(p).map_err(|e| IoError::io(&self.target, "read back", e))?,
            None => unreachable!("a staged file has a temporary file until commit"),
        };
        file.seek(SeekFrom::Start(0)).map_err(|e| IoError::io(&self.target, "read back", e))?;
        let mut hasher = crc32fast::Hasher::new();
        let mut buf = vec![0u8; 1 << 16];
        loop {
            match file.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => hasher.update(&buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(IoError::io(&self.target, "read back", e)),
            }
        }
        Ok(hasher.finalize())
    }

    /// Rename the temporary file onto the target.
    pub(crate) fn commit(mut self) -> Result<()> {
        let tmp = match self.temp.take() {
            Some(Temp::Named(p)) => p,
            #[cfg(target_os = "linux")]
            Some(Temp::Unnamed(f)) => link_unnamed(&f, &self.target)?,
            None => unreachable!("a staged file has a temporary file until commit"),
        };
        let r = fs::rename(&tmp, &self.target)
            .map_err(|e| IoError::io(&self.target, "move the finished file into place at", e));
        if r.is_err() {
            let _ = fs::remove_file(&tmp);
        }
        unregister(&tmp);
        r
    }
}

/// Give an unnamed file a hidden name beside its target (registered for signal cleanup).
#[cfg(target_os = "linux")]
fn link_unnamed(f: &File, target: &Path) -> Result<PathBuf> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    use std::os::unix::io::AsRawFd;
    let tmp = temp_name(target);
    let src = CString::new(format!("/proc/self/fd/{}", f.as_raw_fd())).expect("no NUL");
    let dst = CString::new(tmp.as_os_str().as_bytes())
        .map_err(|_| IoError::invalid("output path", target.display(), "accepted: a path without NUL bytes"))?;
    register(&tmp);
    // SAFETY: both are valid NUL-terminated paths; linkat only reads them.
    let rc =
        unsafe { libc::linkat(libc::AT_FDCWD, src.as_ptr(), libc::AT_FDCWD, dst.as_ptr(), libc::AT_SYMLINK_FOLLOW) };
    if rc != 0 {
        unregister(&tmp);
        return Err(IoError::io(target, "give the finished file a name beside", std::io::Error::last_os_error()));
    }
    Ok(tmp)
}

fn open_error(target: &Path, e: std::io::Error) -> IoError {
    match target.parent() {
        // The usual cause, said plainly rather than as a bare "not found".
        Some(dir) if e.kind() == std::io::ErrorKind::NotFound && !dir.as_os_str().is_empty() && !dir.is_dir() => {
            IoError::bad_file(target, format!("cannot write: directory {} does not exist", dir.display()))
        }
        _ => IoError::io(target, "create a temporary file to write", e),
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(Temp::Named(p)) = &self.temp {
            let _ = fs::remove_file(p); // best effort: the error being reported matters more
            unregister(p);
        }
    }
}

/// An advisory lock on a directory: writers of a map hold it exclusively while they rename the
/// image and its sidecar, readers hold it shared while they read both, so a pair is never
/// mixed from two writers. Best effort: a directory that cannot be opened is not locked.
pub(crate) struct DirLock(#[allow(dead_code)] Option<File>);

impl DirLock {
    pub(crate) fn exclusive(dir: &Path) -> DirLock {
        DirLock::take(dir, true)
    }

    pub(crate) fn shared(dir: &Path) -> DirLock {
        DirLock::take(dir, false)
    }

    fn take(dir: &Path, exclusive: bool) -> DirLock {
        #[cfg(unix)]
        {
            use std::os::unix::io::AsRawFd;
            let Ok(f) = File::open(if dir.as_os_str().is_empty() { Path::new(".") } else { dir }) else {
                return DirLock(None);
            };
            let op = if exclusive { libc::LOCK_EX } else { libc::LOCK_SH };
            // SAFETY: flock on an open descriptor we own; released when the file is closed.
            loop {
                if unsafe { libc::flock(f.as_raw_fd(), op) } == 0 {
                    return DirLock(Some(f));
                }
                if std::io::Error::last_os_error().kind() != std::io::ErrorKind::Interrupted {
                    return DirLock(None);
                }
            }
        }
        #[cfg(not(unix))]
        {
            let _ = (dir, exclusive);
            DirLock(None)
        }
    }
}

/// The directory a file is in (`.` for a bare name).
pub(crate) fn dir_of(path: &Path) -> &Path {
    parent_dir(path)
}

/// A folder of outputs (`analyze -o DIR`) written into a hidden fresh folder beside it,
/// `.<name>.<pid>.tmp`, and moved into place when complete: a refused or failed run leaves
/// nothing, and a new folder appears whole. The hidden folder is removed on error, on
/// SIGINT/SIGTERM/SIGHUP (once [`remove_temps_on_signals`] is installed), and, after SIGKILL,
/// by the next run writing the same folder.
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    tmp: PathBuf,
    done: bool,
}

impl StagedDir {
    /// Create the hidden folder for `target` (which must be a folder or a new name).
    pub fn new(target: impl AsRef<Path>) -> Result<StagedDir> {
        let target = target.as_ref();
        let name = target.file_name().filter(|n| *n != "." && *n != "..").map(|n| n.to_os_string());
        let (tmp, sweep_for) = match name {
            Some(n) => {
                let mut t = OsString::from(".");
                t.push(&n);
                t.push(format!(".{}.tmp", std::process::id()));
                (target.with_file_name(t), target.to_path_buf())
            }
            // `-o .` and the like: a hidden folder inside it.
            None => {
                let inner = target.join("analysis");
                (target.join(format!(".analysis.{}.tmp", std::process::id())), inner)
            }
        };
        if target.exists() && !target.is_dir() {
            return Err(IoError::invalid(
                "output",
                target.display(),
                "it exists and is not a folder; accepted: a folder or a new name",
            ));
        }
        sweep_stale(&sweep_for);
        let _ = fs::remove_dir_all(&tmp);
        register(&tmp);
        if let Err(e) = fs::create_dir_all(&tmp) {
            unregister(&tmp);
            return Err(IoError::io(&tmp, "create the staging folder", e));
        }
        Ok(StagedDir { target: target.to_path_buf(), tmp, done: false })
    }

    /// The hidden folder to write into.
    pub fn dir(&self) -> &Path {
        &self.tmp
    }

    /// Move the files into place: the whole folder when the output is new, else file by file.
    pub fn finish(mut self) -> Result<()> {
        let moved = |e: std::io::Error| IoError::io(&self.target, "move the results into", e);
        if !self.target.exists() {
            fs::rename(&self.tmp, &self.target).map_err(moved)?;
        } else {
            for entry in fs::read_dir(&self.tmp).map_err(moved)? {
                let entry = entry.map_err(moved)?;
                fs::rename(entry.path(), self.target.join(entry.file_name())).map_err(moved)?;
            }
            fs::remove_dir(&self.tmp).map_err(moved)?;
        }
        unregister(&self.tmp);
        self.done = true;
        Ok(())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.done {
            let _ = fs::remove_dir_all(&self.tmp);
            unregister(&self.tmp);
        }
    }
}

/// Write a file atomically with `fill`.
pub(crate) fn write_atomic<F>(path: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<()>,
{
    Staged::write(path, fill)?.commit()
}

/// Write bytes to `path` atomically.
pub fn write_bytes_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
    let path = path.as_ref();
    write_atomic(path, |w| w.write_all(bytes).map_err(|e| IoError::io(path, "write", e)))
}

/// Write text to `path` atomically (for the gallery's HTML, CSV and JSON).
pub fn write_text_atomic(path: impl AsRef<Path>, text: &str) -> Result<()> {
    write_bytes_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("wangnoise-io-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn replaces_and_leaves_no_temp() {
        let d = temp_dir("replace");
        let p = d.join("a.txt");
        write_text_atomic(&p, "one").unwrap();
        write_text_atomic(&p, "two").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "two");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn failed_fill_removes_temp_and_keeps_old() {
        let d = temp_dir("fail");
        let p = d.join("a.txt");
        write_text_atomic(&p, "old").unwrap();
        let r = write_atomic(&p, |w| {
            w.write_all(b"half").unwrap();
            // Nothing named may exist while the file is being written (O_TMPFILE).
            #[cfg(target_os = "linux")]
            assert_eq!(fs::read_dir(p.parent().unwrap()).unwrap().count(), 1);
            Err(IoError::bad_file(&p, "encoder gave up"))
        });
        assert!(r.is_err());
        assert_eq!(fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn temp_owner_reads_only_our_names() {
        assert_eq!(temp_owner(".a.png.123.4.tmp", "a.png"), Some(123));
        assert_eq!(temp_owner(".out.77.tmp", "out"), Some(77));
        assert_eq!(temp_owner(".a.png.123.tmp.x", "a.png"), None);
        assert_eq!(temp_owner(".a.png.x.4.tmp", "a.png"), None);
        assert_eq!(temp_owner(".b.png.123.4.tmp", "a.png"), None);
        assert_eq!(temp_owner(".a.png.123.4.5.tmp", "a.png"), None);
        assert_eq!(temp_owner("a.png.123.4.tmp", "a.png"), None);
    }

    #[test]
    fn stale_temps_of_dead_writers_are_swept() {
        let d = temp_dir("sweep");
        let p = d.join("a.txt");
        // A pid that cannot be running: above the kernel's pid_max (at most 2^22).
        let dead = 1u32 << 23;
        let stale_file = d.join(format!(".a.txt.{dead}.0.tmp"));
        let stale_dir = d.join(format!(".a.txt.{dead}.tmp"));
        let alive = d.join(format!(".a.txt.{}.9.tmp", std::process::id()));
        let other = d.join(format!(".b.txt.{dead}.0.tmp"));
        fs::write(&stale_file, "x").unwrap();
        fs::create_dir(&stale_dir).unwrap();
        fs::write(stale_dir.join("f"), "x").unwrap();
        fs::write(&alive, "x").unwrap();
        fs::write(&other, "x").unwrap();
        write_text_atomic(&p, "new").unwrap();
        assert!(!stale_file.exists() && !stale_dir.exists(), "stale temporaries of a dead writer stay");
        assert!(alive.exists() && other.exists(), "a live writer's or another target's temporary was removed");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn staged_dir_appears_whole_or_not_at_all() {
        let d = temp_dir("stageddir");
        let out = d.join("out");
        let s = StagedDir::new(&out).unwrap();
        fs::write(s.dir().join("a.txt"), "1").unwrap();
        assert!(!out.exists());
        s.finish().unwrap();
        assert_eq!(fs::read_to_string(out.join("a.txt")).unwrap(), "1");
        // Into an existing folder: file by file; a dropped (failed) run leaves nothing.
        let s = StagedDir::new(&out).unwrap();
        fs::write(s.dir().join("b.txt"), "2").unwrap();
        drop(s);
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        assert_eq!(fs::read_dir(&out).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn missing_directory_is_named() {
        let p = std::env::temp_dir().join(format!("wangnoise-io-no-such-dir-{}", std::process::id())).join("a.txt");
        let e = write_text_atomic(&p, "x").unwrap_err().to_string();
        assert!(e.contains("a.txt") && e.contains("does not exist"), "{e}");
    }
}
