//! Atomic file writes: write a temporary file in the target's directory, then rename it into
//! place. A reader sees the old file or the complete new one, never a half-written one, and an
//! error (or a panic) removes the temporary file.

use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{IoError, Result};

/// A complete temporary file waiting to be renamed onto its target.
#[derive(Debug)]
pub(crate) struct Staged {
    tmp: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl Staged {
    /// Write a temporary file beside `target` with `fill`, flushed and synced to disk.
    pub(crate) fn write<F>(target: &Path, fill: F) -> Result<Staged>
    where
        F: FnOnce(&mut BufWriter<File>) -> Result<()>,
    {
        let name = target.file_name().ok_or_else(|| {
            IoError::invalid("output path", target.display(), "accepted: a path that ends in a file name")
        })?;
        // Same directory, so the rename cannot cross file systems; pid and counter keep
        // concurrent writers (threads or processes) from sharing a temporary name.
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".{}.{n}.tmp", std::process::id()));
        let tmp = target.with_file_name(tmp_name);

        let file = OpenOptions::new().write(true).create_new(true).open(&tmp).map_err(|e| match target.parent() {
            // The usual cause, said plainly rather than as a bare "not found".
            Some(dir) if e.kind() == std::io::ErrorKind::NotFound && !dir.as_os_str().is_empty() && !dir.is_dir() => {
                IoError::bad_file(target, format!("cannot write: directory {} does not exist", dir.display()))
            }
            _ => IoError::io(target, "create a temporary file to write", e),
        })?;
        // From here on the guard removes the temporary file on every early return.
        let staged = Staged { tmp, target: target.to_path_buf(), committed: false };
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| IoError::io(target, "write", e.into_error()))?;
        file.sync_all().map_err(|e| IoError::io(target, "write", e))?;
        Ok(staged)
    }

    /// Rename the temporary file onto the target.
    pub(crate) fn commit(mut self) -> Result<()> {
        fs::rename(&self.tmp, &self.target)
            .map_err(|e| IoError::io(&self.target, "move the finished file into place at", e))?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.tmp); // best effort: the error being reported matters more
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
            Err(IoError::bad_file(&p, "encoder gave up"))
        });
        assert!(r.is_err());
        assert_eq!(fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn missing_directory_is_named() {
        let p = std::env::temp_dir().join(format!("wangnoise-io-no-such-dir-{}", std::process::id())).join("a.txt");
        let e = write_text_atomic(&p, "x").unwrap_err().to_string();
        assert!(e.contains("a.txt") && e.contains("does not exist"), "{e}");
    }
}
