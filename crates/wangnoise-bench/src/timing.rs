//! Interleaved timing: the cases of one group run round by round, so that a change of the
//! machine's load during the group affects all of them alike and the ratios within a group stay
//! robust. Plain `std::time::Instant`, no statistics crate.

use crate::cases::Case;
use std::hint::black_box;
use std::time::Instant;

/// Seconds per run of one case.
#[derive(Debug, Clone, Copy)]
pub struct Measured {
    pub median_s: f64,
    pub min_s: f64,
}

/// Median (the upper one of an even count) and minimum of `times`.
pub fn summarize(times: &mut [f64]) -> Measured {
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    Measured { median_s: times[times.len() / 2], min_s: times[0] }
}

/// Times `cases` on `pool`: `warmup` runs of each, then `reps` rounds in which every case runs
/// once. `bufs[k]` is case `k`'s output buffer, allocated by the caller once for the group and
/// reused by every run (its contents after the call are the last run's output).
pub fn time_group(
    pool: &rayon::ThreadPool,
    cases: &[Case],
    bufs: &mut [Vec<f32>],
    warmup: usize,
    reps: usize,
) -> Vec<Measured> {
    assert_eq!(cases.len(), bufs.len());
    let reps = reps.max(1);
    pool.install(|| {
        for (c, buf) in cases.iter().zip(bufs.iter_mut()) {
            for _ in 0..warmup {
                (c.render)(buf);
                black_box(&mut *buf);
            }
        }
        let mut times: Vec<Vec<f64>> = vec![Vec::with_capacity(reps); cases.len()];
        for _ in 0..reps {
            for (k, c) in cases.iter().enumerate() {
                let start = Instant::now();
                (c.render)(&mut bufs[k]);
                black_box(&mut bufs[k]);
                times[k].push(start.elapsed().as_secs_f64());
            }
        }
        times.iter_mut().map(|t| summarize(t)).collect()
    })
}

/// Times one closure the same way (warm-up runs, then the median and minimum of `reps`).
pub fn time_one(pool: &rayon::ThreadPool, warmup: usize, reps: usize, mut f: impl FnMut() + Send) -> Measured {
    pool.install(|| {
        for _ in 0..warmup {
            f();
        }
        let mut t: Vec<f64> = (0..reps.max(1))
            .map(|_| {
                let start = Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .collect();
        summarize(&mut t)
    })
}
