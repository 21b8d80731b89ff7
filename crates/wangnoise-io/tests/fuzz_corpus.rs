//! Stable replay of the fuzz corpus (`fuzz/corpus`, grown by cargo-fuzz on nightly, see
//! docs/fuzzing.md) and of seeded random mutations of it: the readers must return, never panic.

use std::path::PathBuf;

fn corpus(target: &str) -> Vec<Vec<u8>> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(!files.is_empty(), "no corpus in {}", dir.display());
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

/// `n` mutations of the corpus: bytes overwritten, spans cut or repeated, ends truncated.
pub fn mutations(seeds: &[Vec<u8>], n: usize, seed: u64) -> Vec<Vec<u8>> {
    // The core's seeded generator, uniform in 0..n (0 for n = 0).
    let mut rng = wangnoise::hash::SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            let mut v = seeds[rng.below(seeds.len() as u32) as usize].clone();
            for _ in 0..1 + rng.below(4) as usize {
                let at = rng.below(v.len() as u32) as usize;
                match rng.below(4) as usize {
                    0 if !v.is_empty() => v[at] = rng.next_u64() as u8,
                    1 => v.truncate(at),
                    2 if !v.is_empty() => {
                        let end = (at + rng.below(64) as usize).min(v.len());
                        v.drain(at..end);
                    }
                    _ => {
                        let end = (at + rng.below(16) as usize).min(v.len());
                        let span = v[at..end].to_vec();
                        v.splice(at..at, span);
                    }
                }
            }
            v
        })
        .collect()
}

#[test]
fn sidecar_corpus_and_mutations() {
    let seeds = corpus("sidecar");
    for data in seeds.iter().chain(&mutations(&seeds, 3000, 1)) {
        wangnoise_io::fuzz::sidecar(data);
    }
}

#[test]
fn image_corpus_and_mutations() {
    let seeds = corpus("image");
    for data in seeds.iter().chain(&mutations(&seeds, 1500, 2)) {
        wangnoise_io::fuzz::image(data);
    }
    let mut rng = wangnoise::hash::SplitMix64::new(3);
    for _ in 0..500 {
        let len = rng.below(256) as usize;
        let data: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
        wangnoise_io::fuzz::image(&data);
    }
}
