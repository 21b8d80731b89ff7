//! Helpers shared by the end-to-end tests: run the built binary, temporary folders, refusals.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wangnoise"))
}

/// A fresh folder for one test (unique per process and name).
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wangnoise-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run wangnoise")
}

/// Runs a request that must succeed; returns its standard output.
pub fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?} failed: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

/// Runs a request that must be refused: exit code 2, a message containing every needle.
pub fn refused(args: &[&str], needles: &[&str]) {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?} should exit 2; stderr: {err}");
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: stderr lacks {needle:?}: {err}");
    }
}

pub fn files_in(d: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}
