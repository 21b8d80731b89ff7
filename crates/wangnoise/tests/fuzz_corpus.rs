//! Stable replay of the recipe fuzz corpus (`fuzz/corpus/recipe`, grown by cargo-fuzz on
//! nightly, see docs/fuzzing.md) and of seeded random edits of it: checking and evaluating a
//! recipe must return, never panic or overflow the stack.

use std::path::PathBuf;

fn corpus() -> Vec<String> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/recipe");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(!files.is_empty(), "no corpus in {}", dir.display());
    files.iter().filter_map(|p| String::from_utf8(std::fs::read(p).unwrap()).ok()).collect()
}

fn replay(text: &str) {
    if let Ok(recipe) = toml::from_str::<wangnoise::compose::Recipe>(text) {
        wangnoise::compose::fuzz_recipe(&recipe);
    }
}

#[test]
fn recipe_corpus_and_edits() {
    let seeds = corpus();
    // Pieces that reach the checks: numbers at their edges, deep nesting, odd characters.
    let pieces =
        ["0", "-1", "1e38", "1e39", "65536", "4294967295", "((", "))", "sin(", "×", "/0", ",", "#zz", "\"", "t"];
    // The core's seeded generator (not a hash the inputs meet), uniform in 0..n.
    let mut rng = wangnoise::hash::SplitMix64::new(0x9e37_79b9_7f4a_7c15u64);
    let mut next = move |n: usize| rng.below(n as u32) as usize;
    for s in &seeds {
        replay(s);
        for _ in 0..150 {
            let mut t: Vec<char> = s.chars().collect();
            let at = next(t.len() + 1);
            let piece: Vec<char> = pieces[next(pieces.len())].chars().collect();
            let cut = next(4).min(t.len() - at.min(t.len()));
            t.splice(at..at + cut, piece);
            replay(&t.into_iter().collect::<String>());
        }
    }
}
