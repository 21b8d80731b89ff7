//! Every example of `wangnoise --help` and of each subcommand's `--help`, and the README's "A
//! taste", works as written: a page's examples run in order, literally, through `sh -c` in an
//! empty folder with this build's `wangnoise` first on PATH, and every `-o` they name exists
//! afterwards.

mod common;

use common::*;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Examples too long for a test, each with the reason; their parts run elsewhere.
const NOT_RUN: [(&str, &str); 4] = [
    ("wangnoise bench", "the whole suite at 2048^2 takes minutes; tests/cli_bench.rs runs it small"),
    ("wangnoise demo -o demo-out", "tests/cli.rs and tests/cli_analysis.rs run the demo and check its page"),
    ("wangnoise view", "serves until stopped; tests/cli_view.rs starts it, fetches its files and stops it"),
    ("wangnoise view --port 0 --no-open", "serves until stopped; tests/cli_view.rs runs it"),
];

/// The indented lines under a heading such as "Commands:" or "Examples:".
fn section<'a>(help: &'a str, heading: &'a str) -> impl Iterator<Item = &'a str> {
    help.lines().skip_while(move |l| l.trim() != heading).skip(1).take_while(|l| l.starts_with("  "))
}

/// The subcommands listed under "Commands:" in `wangnoise --help`.
fn subcommands(help: &str) -> Vec<String> {
    section(help, "Commands:")
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect()
}

/// The example lines under "Examples:".
fn examples(help: &str) -> Vec<String> {
    section(help, "Examples:").map(|l| l.trim().to_string()).collect()
}

/// The command of an example line, without its trailing comment.
fn command_part(example: &str) -> &str {
    example.split(" #").next().unwrap_or(example).trim()
}

/// Paths an example names with `-o`.
fn outputs(example: &str) -> Vec<String> {
    let words: Vec<&str> = command_part(example).split_whitespace().collect();
    words.windows(2).filter(|w| w[0] == "-o").map(|w| w[1].to_string()).collect()
}

fn help_of(page: &[&str]) -> String {
    let mut args: Vec<&str> = page.to_vec();
    args.push("--help");
    ok(&args)
}

/// Runs one example in `dir`; returns (exit code, stderr).
fn run_example(example: &str, dir: &Path) -> (Option<i32>, String) {
    let bin_dir = PathBuf::from(env!("CARGO_BIN_EXE_wangnoise")).parent().unwrap().to_path_buf();
    let path = std::env::join_paths(
        std::iter::once(bin_dir).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())),
    )
    .unwrap();
    let o = Command::new("sh").arg("-c").arg(example).current_dir(dir).env("PATH", path).output().expect("run sh");
    (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
}

fn check_page(page: &[&str]) -> usize {
    let name = if page.is_empty() { "main" } else { page[0] };
    run_all(&format!("`wangnoise {}`", page.join(" ")), &tmp(&format!("help-{name}")), examples(&help_of(page)))
}

/// Runs `lines` in order in `dir`; returns how many ran (and had to succeed).
fn run_all(what: &str, dir: &Path, lines: Vec<String>) -> usize {
    let mut ran = 0;
    for example in lines {
        let cmd = command_part(&example);
        if NOT_RUN.iter().any(|(skip, _)| *skip == cmd) {
            continue;
        }
        let (code, err) = run_example(&example, dir);
        if !cfg!(feature = "bench") && cmd.starts_with("wangnoise bench") {
            // Without the feature the command says how to get the suite.
            assert_eq!(code, Some(2), "{example}: {err}");
            assert!(err.contains("--features bench"), "{example}: {err}");
            continue;
        }
        assert_eq!(code, Some(0), "{what} example failed: {example}\n{err}");
        for out in outputs(&example) {
            assert!(dir.join(&out).exists(), "{example}: {out} was not written");
        }
        ran += 1;
    }
    ran
}

#[test]
fn every_help_example_runs_as_written_in_an_empty_folder() {
    let main = help_of(&[]);
    let subs = subcommands(&main);
    assert!(subs.iter().any(|s| s == "generate"), "no subcommands parsed from: {main}");
    let ran = check_page(&[]);
    assert!(ran > 0, "the main help has no example that ran");
    for sub in &subs {
        check_page(&[sub.as_str()]);
    }
    // Every skipped example still exists, so the list cannot go stale.
    let all: Vec<String> =
        std::iter::once(main).chain(subs.iter().map(|s| help_of(&[s.as_str()]))).flat_map(|h| examples(&h)).collect();
    for (skip, why) in NOT_RUN {
        let present = all.iter().any(|e| command_part(e) == skip);
        let bench_absent = !cfg!(feature = "bench") && skip.starts_with("wangnoise bench");
        assert!(present || bench_absent, "NOT_RUN lists `{skip}` ({why}), which no help page shows");
    }
}

#[test]
fn the_readme_taste_runs_as_written() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap();
    let block: Vec<String> = readme
        .lines()
        .skip_while(|l| l.trim() != "## A taste")
        .skip_while(|l| !l.starts_with("```"))
        .skip(1)
        .take_while(|l| !l.starts_with("```"))
        .map(str::to_string)
        .collect();
    assert!(block.iter().any(|l| l.starts_with("wangnoise generate")), "no taste block in README.md");
    assert!(run_all("README.md's", &tmp("readme-taste"), block) > 0);
}

#[test]
fn outputs_of_an_example_line_are_its_dash_o_paths() {
    assert_eq!(outputs("wangnoise generate perlin -o maps/perlin.png   # a -o b"), ["maps/perlin.png"]);
    assert_eq!(command_part("wangnoise demo -o demo-out # note"), "wangnoise demo -o demo-out");
    assert_eq!(examples("x\nExamples:\n  a b\n  c\n\nmore\n  d"), ["a b", "c"]);
}

#[test]
fn recipes_are_built_in_by_name_and_a_path_still_works() {
    let dir = tmp("builtin-recipes");
    let out = dir.join("out/cobblestone.png");
    ok(&["generate", "--recipe", "cobblestone", "-o", out.to_str().unwrap()]);
    assert!(out.exists() && dir.join("out/cobblestone.json").exists());
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../recipes/cobblestone.toml");
    let from_file = dir.join("from-file.png");
    ok(&["generate", "--recipe", file.to_str().unwrap(), "-o", from_file.to_str().unwrap()]);
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&from_file).unwrap(), "built-in != file");
    refused(
        &["generate", "--recipe", "no-such-recipe", "-o", "x.png"],
        &["no-such-recipe", "marble, bricks, cobblestone"],
    );
}
