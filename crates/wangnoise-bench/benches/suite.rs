//! `cargo bench -p wangnoise-bench`: the same suite as `wangnoise bench`, printed as text.
//!
//! Environment: `WANGNOISE_BENCH_SIZE` (image side, a multiple of 64; default 2048),
//! `WANGNOISE_BENCH_REPS` (5), `WANGNOISE_BENCH_WARMUP` (2), `WANGNOISE_BENCH_FILTER` (only
//! groups whose name contains the text), `WANGNOISE_BENCH_THREADS` (the larger thread count;
//! default all), `WANGNOISE_BENCH_JSON` (a file for the JSON report). Without `--bench` (as
//! under `cargo test --benches`) a 128^2 smoke run, once, without warm-up.

use std::process::ExitCode;
use wangnoise_bench::{run, text, Options, Step};

fn env_usize(name: &str, default: usize) -> Result<usize, String> {
    match std::env::var(name) {
        Ok(v) => v.trim().parse().map_err(|_| format!("{name}={v}: expected a whole number")),
        Err(_) => Ok(default),
    }
}

fn options() -> Result<Options, String> {
    let bench = std::env::args().any(|a| a == "--bench");
    Ok(Options {
        size: env_usize("WANGNOISE_BENCH_SIZE", if bench { 2048 } else { 128 })?,
        reps: env_usize("WANGNOISE_BENCH_REPS", if bench { 5 } else { 1 })?,
        warmup: env_usize("WANGNOISE_BENCH_WARMUP", if bench { 2 } else { 0 })?,
        filter: std::env::var("WANGNOISE_BENCH_FILTER").ok().filter(|f| !f.is_empty()),
        threads: std::env::var("WANGNOISE_BENCH_THREADS")
            .ok()
            .map(|_| env_usize("WANGNOISE_BENCH_THREADS", 1))
            .transpose()?,
        ..Options::default()
    })
}

fn main() -> ExitCode {
    let result = options().and_then(|o| {
        wangnoise_bench::validate(&o).map_err(|b| {
            format!("invalid WANGNOISE_BENCH_{} {}: {}", b.option.to_uppercase().replace('-', "_"), b.value, b.accepted)
        })?;
        run(&o, &mut |s: Step| eprintln!("  [{}/{}] {}", s.index + 1, s.total, s.label))
    });
    match result {
        Ok(report) => {
            print!("{}", text(&report));
            if let Ok(path) = std::env::var("WANGNOISE_BENCH_JSON") {
                let json = serde_json::to_string_pretty(&report).expect("serializable report");
                if let Err(e) = std::fs::write(&path, json + "\n") {
                    eprintln!("error: cannot write {path}: {e}");
                    return ExitCode::from(2);
                }
            }
            if report.all_checks_pass {
                ExitCode::SUCCESS
            } else {
                eprintln!("error: consistency checks failed (see the report)");
                ExitCode::from(1)
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
