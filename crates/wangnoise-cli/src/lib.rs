//! `wangnoise`: Wang tile maps of procedural noise, planes laid from them, samples, and the demo
//! gallery. A thin layer over the `wangnoise` library and its file formats.
//!
//! The command is a library with one entry point, [`run`], so that the argument fuzzer
//! (`fuzz/fuzz_targets/cli.rs`, docs/fuzzing.md) drives the real command in-process; the
//! `wangnoise` binary only calls it. Nothing else here is a public API.

#[macro_use]
mod out;
mod analyze;
mod args;
#[cfg(feature = "bench")]
mod bench;
mod demo;
mod generate;
mod output;
mod plane;
mod plane_zarr;
mod plot;
mod progress;
mod recipe;
mod sample;
mod shader;
mod texture;
mod view;
mod volume;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

#[doc(hidden)]
pub mod fuzz;
use std::fmt;
use std::process::ExitCode;

/// Exit code for every refused request: bad input, unreadable files, too large.
pub const EXIT_BAD_INPUT: u8 = 2;

/// Exit code of `wangnoise bench` when a consistency check of its run failed.
#[cfg(feature = "bench")]
const EXIT_CHECKS_FAILED: u8 = 1;

#[derive(Debug)]
pub struct CliError(pub String);

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// How a refusal for memory says to raise the limit, in this face's spelling.
const RAISE_MEMORY: &str = "(raise it with --max-memory-mib)";

impl From<wangnoise::Error> for CliError {
    fn from(e: wangnoise::Error) -> Self {
        match e {
            wangnoise::Error::TooLarge { .. } => CliError(format!("{e} {RAISE_MEMORY}")),
            // Parameters named by their flags.
            e => CliError(wangnoise::params::message(&e, &args::Flags)),
        }
    }
}

impl From<wangnoise_io::IoError> for CliError {
    fn from(e: wangnoise_io::IoError) -> Self {
        match e {
            wangnoise_io::IoError::TooLarge { .. } => CliError(format!("{e} {RAISE_MEMORY}")),
            e => CliError(e.to_string()),
        }
    }
}

const ABOUT: &str = "Non-periodic procedural noise from Wang tile maps (Kirillov 2018).

Noise functions write the complete set of K^4 Wang tiles into one texture in Wei's layout;
a tile mapping lays them on the infinite plane without repetition.";

const EXAMPLES: &str = "Examples:
  wangnoise generate perlin -o maps/perlin.png
  wangnoise generate perlin-xor --fractal fbm --octaves 4 --cell-size 32 --colors 3 -o fbm.exr
  wangnoise plane --from maps/perlin.json --tiles 16x8 --mapping md5 -o plane.png
  wangnoise plane perlin --tiles 8x8 --show-edges -o direct.png
  wangnoise plane perlin --tiles 4x4 -o maps/perlin-plane.npy
  wangnoise sample perlin --table reference --cell-size 1 3.14,42,7
  wangnoise volume perlin --tile-size 16 --cell-size 4 --cubes 2x2x2 -o solid.npy   # solid noise
  wangnoise analyze maps/perlin.json --against maps/perlin-plane.npy -o perlin-analysis
  wangnoise generate --recipe marble -o marble.png
  wangnoise demo -o demo-out
  wangnoise view                                   # the browser viewer (./scripts/build-web.sh first)
  wangnoise bench --size 256 --reps 1 --warmup 0   # in a build with --features bench

Output folders are created as needed.";

#[derive(Debug, Parser)]
#[command(name = "wangnoise", version, about = ABOUT, after_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Write a Wang map (all K^4 tiles, in Wei's layout or as corner tiles) and its JSON sidecar.
    Generate(generate::GenerateArgs),
    /// Render a region of the infinite plane, from a map or by direct evaluation.
    Plane(plane::PlaneArgs),
    /// Evaluate a noise at points given as arguments or on stdin (`x,y[,z]` a line).
    Sample(sample::SampleArgs),
    /// Write the map of all K^6 Wang cubes (Wei's layout on each axis) as a volume and its sidecar.
    CubeMap(volume::CubeMapArgs),
    /// Render a block of the infinite Wang solid (solid noise), from a cube map or directly.
    Volume(volume::VolumeArgs),
    /// Periodogram, radial spectrum, histogram, seams and repetition index of a map or plane,
    /// and its differences against a second image (the paper's Tables 1 and 2).
    Analyze(analyze::AnalyzeArgs),
    /// The main job: maps, planes and comparisons for every noise, and an index.html gallery.
    Demo(demo::DemoArgs),
    /// Print the shader library (wgsl, glsl, glsl-es, hlsl, msl) with a map's constants baked in.
    Shader(shader::ShaderArgs),
    /// Serve the browser viewer on localhost (pan and zoom over the plane, every parameter, the
    /// periodic texture of equal memory beside it) and open it in a browser.
    View(view::ViewArgs),
    /// Run the benchmark suite: ns/sample, Msamples/s and ratios against peer libraries, with
    /// the machine's CPU features in the header (text or --json).
    #[cfg(feature = "bench")]
    Bench(bench::BenchArgs),
    /// Run the benchmark suite (not in this build: it needs `--features bench`).
    #[cfg(not(feature = "bench"))]
    Bench {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
        args: Vec<std::ffi::OsString>,
    },
}

/// Why `wangnoise bench` is missing from a build without the `bench` feature, and how to get it.
#[cfg(not(feature = "bench"))]
const NO_BENCH: &str = "this wangnoise was built without the benchmark suite (it links the peer \
libraries only when asked): run it with `cargo run --release -p wangnoise-cli --features bench -- bench`, \
or install with `cargo install --path crates/wangnoise-cli --locked --features bench`";

/// Run the command with `args` (the first is the program name, as in `std::env::args_os`) and
/// return its exit code: 0, [`EXIT_BAD_INPUT`] for every refused request, clap's code for a
/// malformed command line (after printing its message), 1 for failed bench checks.
pub fn run<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    ExitCode::from(run_code(args))
}

/// [`run`], with the exit code as a number.
pub fn run_code<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    // A negative number after a flag is read as its value, so `--seed -5` is told what the
    // flag accepts instead of clap's tip to write `-- -5`.
    let command = Cli::command().mut_subcommands(|s| {
        s.mut_args(|a| if a.get_action().takes_values() { a.allow_negative_numbers(true) } else { a })
    });
    let parsed = command.try_get_matches_from(args).and_then(|m| Cli::from_arg_matches(&m).map(|c| (m, c)));
    let (matches, cli) = match parsed {
        Ok(p) => p,
        Err(e) => {
            // Help and version go to stdout with code 0, errors to stderr with code 2.
            let _ = e.print();
            return e.exit_code().clamp(0, 255) as u8;
        }
    };
    args::remember_matches(matches.subcommand().map(|(_, sub)| sub.clone()));
    match cli.start() {
        Ok(()) => {}
        Err(e) => return fail(e),
    }
    let result = match cli.command {
        Command::Generate(a) => generate::run(&a),
        Command::Plane(a) => plane::run(&a),
        Command::Sample(a) => sample::run(&a),
        Command::CubeMap(a) => volume::run_cube_map(&a),
        Command::Volume(a) => volume::run_volume(&a),
        Command::Analyze(a) => analyze::run(&a),
        Command::Demo(a) => demo::run(&a),
        Command::Shader(a) => shader::run(&a),
        Command::View(a) => view::run(&a),
        #[cfg(feature = "bench")]
        Command::Bench(a) => match bench::run(&a) {
            // The report is printed; a failed consistency check is not a refused request.
            Ok(false) => return EXIT_CHECKS_FAILED,
            other => other.map(|_| ()),
        },
        #[cfg(not(feature = "bench"))]
        Command::Bench { .. } => Err(CliError(NO_BENCH.into())),
    };
    match result {
        Ok(()) => 0,
        Err(e) => fail(e),
    }
}

fn fail(e: CliError) -> u8 {
    eprintln!("error: {e}");
    EXIT_BAD_INPUT
}

impl Cli {
    /// What every command needs before it starts: temporary files removed on signals, and the
    /// thread pool (a pool that cannot start is reported, not a panic at the first parallel loop).
    /// Done once a process: [`run`] may be called again (the fuzzer does).
    fn start(&self) -> Result<(), CliError> {
        static STARTED: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
        STARTED
            .get_or_init(|| {
                wangnoise_io::remove_temps_on_signals().map_err(|e| e.to_string())?;
                rayon::ThreadPoolBuilder::new().build_global().map_err(|e| {
                    format!(
                        "cannot start the worker threads ({e}); set RAYON_NUM_THREADS to fewer threads (e.g. 1) or raise the process limits"
                    )
                })
            })
            .clone()
            .map_err(CliError)
    }
}
