//! Stable replay of the argument fuzzer's corpus (`fuzz/corpus/cli`, grown by cargo-fuzz on
//! nightly, docs/fuzzing.md) and of seeded line-level mutations of it, through the same harness
//! as the fuzz target: every run ends with exit 0 or 2 and leaves no temporary file.
//!
//! The replay is one test: the harness changes the process's working directory and stdin.

use std::path::PathBuf;
use wangnoise_cli::fuzz::{command_line, quietly, remove_scratch, run_input};

fn corpus() -> Vec<Vec<u8>> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/cli");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(!files.is_empty(), "no corpus in {}", dir.display());
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

/// Values a careless or hostile user types, for the mutations.
const VALUES: &[&str] =
    &["0", "-1", "1", "3", "17", "4294967296", "1e300", "-1e300", "NaN", "inf", "", "x", "0x0", "1,1", "1e40,1e40"];

/// `n` mutations of the corpus: a line replaced by a hostile value or by a line of another
/// input, dropped, or repeated.
fn mutations(seeds: &[Vec<u8>], n: usize) -> Vec<Vec<u8>> {
    let mut rng = wangnoise::hash::SplitMix64::new(0x636c_695f_6675_7a7a);
    let lines: Vec<Vec<String>> =
        seeds.iter().map(|s| String::from_utf8_lossy(s).split('\n').map(String::from).collect()).collect();
    let all: Vec<&String> = lines.iter().flatten().collect();
    (0..n)
        .map(|_| {
            let mut v = lines[rng.below(lines.len() as u32) as usize].clone();
            for _ in 0..1 + rng.below(3) {
                // Line 0 (the subcommand) stays: a run needs one the harness runs.
                let at = 1 + rng.below(v.len().max(2) as u32 - 1) as usize;
                let at = at.min(v.len());
                match rng.below(4) {
                    0 => v.insert(at, VALUES[rng.below(VALUES.len() as u32) as usize].to_string()),
                    1 => v.insert(at, all[rng.below(all.len() as u32) as usize].clone()),
                    2 if at < v.len() => {
                        v.remove(at);
                    }
                    _ if at < v.len() => {
                        let line = v[at].clone();
                        v.insert(at, line);
                    }
                    _ => {}
                }
            }
            v.join("\n").into_bytes()
        })
        .collect()
}

#[test]
fn the_cli_corpus_and_its_mutations_end_in_exit_0_or_2() {
    let seeds = corpus();
    let runnable = seeds.iter().filter(|s| command_line(s).is_some()).count();
    assert!(
        runnable * 10 >= seeds.len() * 9,
        "the harness skips {} of {} corpus inputs",
        seeds.len() - runnable,
        seeds.len()
    );
    let inputs: Vec<Vec<u8>> = seeds.iter().cloned().chain(mutations(&seeds, 300)).collect();
    // Each input's command line goes in the message of a failed run (the harness asserts).
    let codes: Vec<Option<u8>> = quietly(|| inputs.iter().map(|i| run_input(i)).collect());
    remove_scratch();
    let count = |c: u8| codes.iter().filter(|&&x| x == Some(c)).count();
    // Both outcomes are exercised: runs that work, and refusals.
    let (worked, refused) = (count(0), count(2));
    let n = inputs.len();
    assert!(worked * 10 >= n && refused * 10 >= n, "{worked} runs exited 0 and {refused} exited 2 of {n}");
}

#[test]
fn the_harness_keeps_runs_inside_its_folder_and_small() {
    assert_eq!(command_line(b"demo\n-o\nx"), None);
    assert_eq!(command_line(b"generate\nperlin\n-o\n/etc/x.png"), None);
    assert_eq!(command_line(b"generate\nperlin\n-o\nmaps/../../x.png"), None);
    assert_eq!(command_line(b"generate\nperlin\n--output=../x.png"), None);
    let line = command_line(b"plane\nperlin\n--tile-size\n64\n-o\np.png").unwrap();
    assert_eq!(line[..2], ["wangnoise", "plane"]);
    assert!(line.windows(2).any(|w| w == ["--max-memory-mib", "8"]));
    assert_eq!(command_line(b"generate\nperlin\n--max-memory-mib\n4096\n-o\nx.png"), None);
    assert!(line.windows(2).any(|w| w == ["--tiles", "2x2"]));
    assert!(
        line.windows(2).any(|w| w == ["--tile-size", "64"]) && line.iter().filter(|a| *a == "--tile-size").count() == 1
    );
    let from = command_line(b"plane\n--from\nm.json\n-o\np.png").unwrap();
    assert!(!from.iter().any(|a| a == "--tile-size" || a == "--cell-size"), "{from:?}");
}
