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

/// xorshift64*: repeatable random mutations without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// `n` mutations of the corpus: bytes overwritten, spans cut or repeated, ends truncated.
pub fn mutations(seeds: &[Vec<u8>], n: usize, seed: u64) -> Vec<Vec<u8>> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|_| {
            let mut v = seeds[rng.below(seeds.len())].clone();
            for _ in 0..1 + rng.below(4) {
                let at = rng.below(v.len());
                match rng.below(4) {
                    0 if !v.is_empty() => v[at] = rng.next() as u8,
                    1 => v.truncate(at),
                    2 if !v.is_empty() => {
                        let end = (at + rng.below(64)).min(v.len());
                        v.drain(at..end);
                    }
                    _ => {
                        let end = (at + rng.below(16)).min(v.len());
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
    let mut rng = Rng(3);
    for _ in 0..500 {
        let len = rng.below(256);
        let data: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        wangnoise_io::fuzz::image(&data);
    }
}
