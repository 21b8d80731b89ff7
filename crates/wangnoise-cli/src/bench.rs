//! `wangnoise bench`: the benchmark suite of `crates/wangnoise-bench` (the same one as
//! `cargo bench -p wangnoise-bench`), as text or JSON.

use crate::{progress, CliError};
use clap::Args;
use std::ffi::OsString;
use std::path::PathBuf;
use wangnoise_bench::{Options, RssRun, Step, RSS_SIZE, SCALING_MAX};

#[derive(Debug, Args)]
#[command(after_help = "Groups: Perlin and its 4-octave fBm (Wang map, unbounded, peers), better gradient
noise, Gabor noise at ~0 and 64 impulses beside a per-pixel Lagae implementation, Worley F1
beside the peers' cellular noises, and point evaluation (Perlin, Worley F1, better gradient).
Every case runs on 1 thread and on --threads; ratios and consistency checks in the same run.
Needs a release build with the bench feature: cargo run --release -p wangnoise-cli --features bench -- bench

Examples:
  wangnoise bench                                # the whole suite at 2048^2 (minutes)
  wangnoise bench --size 256 --reps 1 --warmup 0 # a smoke run (seconds)
  wangnoise bench --filter perlin --size 512 --json -o perlin.json
  wangnoise bench --filter gabor --size 256 --reps 1 --scaling --scaling-max 1024 --rss --rss-size 2048")]
pub struct BenchArgs {
    /// Print the report as JSON instead of text (schema: docs/PERFORMANCE.md).
    #[arg(long)]
    pub json: bool,
    /// Write the JSON report to this file as well.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Image side in pixels, a multiple of 64 (the Wang map has K = 2 and tiles of size/4).
    #[arg(long, default_value_t = 2048)]
    pub size: usize,
    /// Timed rounds per case (the report gives their median and minimum).
    #[arg(long, default_value_t = 5)]
    pub reps: usize,
    /// Untimed runs per case and thread count before the rounds.
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Only groups whose name contains this text, or one of several separated by `|` (e.g. perlin, gabor, worley, points, "perlin|better-gradient").
    #[arg(long, value_name = "TEXT")]
    pub filter: Option<String>,
    /// The larger thread count measured beside 1 thread [default: all logical CPUs].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Also time the Perlin Wang map at 256^2, 512^2, ... up to --scaling-max and fit a line
    /// through time against pixels.
    #[arg(long)]
    pub scaling: bool,
    /// Largest side of --scaling, a power of two.
    #[arg(long, default_value_t = SCALING_MAX, requires = "scaling")]
    pub scaling_max: usize,
    /// Also measure the peak resident memory of rendering a --rss-size map in a child process,
    /// against its output size.
    #[arg(long)]
    pub rss: bool,
    /// Side of the --rss map (16384: 1 GiB of f32 output).
    #[arg(long, default_value_t = RSS_SIZE, requires = "rss")]
    pub rss_size: usize,
    /// Internal: the child process of --rss.
    #[arg(long, hide = true, value_name = "SIZE")]
    pub rss_child: Option<usize>,
}

/// Runs the suite; `Ok(false)` when a consistency check failed (the report says which).
pub fn run(a: &BenchArgs) -> Result<bool, CliError> {
    if let Some(size) = a.rss_child {
        wangnoise_bench::rss::child(size).map_err(CliError)?;
        return Ok(true);
    }
    let rss = if a.rss {
        let exe =
            std::env::current_exe().map_err(|e| CliError(format!("cannot find this executable for --rss: {e}")))?;
        Some(RssRun {
            size: a.rss_size,
            command: vec![exe.into(), OsString::from("bench"), OsString::from("--rss-child")],
        })
    } else {
        None
    };
    let o = Options {
        size: a.size,
        reps: a.reps,
        warmup: a.warmup,
        filter: a.filter.clone(),
        threads: a.threads,
        scaling_max: a.scaling.then_some(a.scaling_max),
        rss,
    };
    if let Some(path) = &a.output {
        wangnoise_io::check_output(path)?;
    }
    wangnoise_bench::validate(&o)
        .map_err(|b| CliError(format!("invalid --{} {}: {}", b.option, b.value, b.accepted)))?;
    let bar = progress::steps("bench");
    let report = wangnoise_bench::run(&o, &mut |s: Step| {
        bar.set_length(s.total as u64);
        bar.set_position(s.index as u64);
        bar.set_message(s.label.to_string());
    })
    .map_err(CliError)?;
    bar.finish_and_clear();
    let json = serde_json::to_string_pretty(&report).map_err(|e| CliError(format!("JSON report: {e}")))?;
    if let Some(path) = &a.output {
        crate::output::create_parent(path)?;
        wangnoise_io::write_text_atomic(path, &format!("{json}\n"))?;
    }
    if a.json {
        say!("{json}")?;
    } else {
        crate::out::text(&wangnoise_bench::text(&report))?;
        if let Some(path) = &a.output {
            say!("wrote {}", path.display())?;
        }
    }
    if !report.all_checks_pass {
        let failed: Vec<String> =
            report.checks.iter().filter(|c| !c.pass).map(|c| format!("{}: {}", c.group, c.what)).collect();
        eprintln!("error: consistency checks failed: {}", failed.join("; "));
    }
    Ok(report.all_checks_pass)
}
