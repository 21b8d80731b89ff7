//! `wangnoise sample`: values at points, for scripts and cross-checks.

use crate::args::{refuse_given, MappingArgs, NoiseArgs, TilingArgs, MAPPING_FLAGS, TILING_FLAGS};
use crate::CliError;
use clap::builder::PossibleValuesParser;
use clap::Args;
use std::io::{BufRead, BufReader, Read, Write};
use wangnoise::field::{AddressingName, Field, NoiseKind, TilingSpec};
use wangnoise::solid::{Addressing3, Field3};

#[derive(Debug, Args)]
#[command(after_help = "Points are in pixels: the noise's lattice spacing is --cell-size pixels.
A map's pixel (px, py) is the point (px + 0.5, py + 0.5).

Examples:
  wangnoise sample perlin --table reference --cell-size 1 3.14,42,7
  wangnoise sample perlin --addressing wang-map --tile-size 64 --cell-size 16 10.5,3.5
  printf '0.5,0.5\\n1000.5,-20.5\\n' | wangnoise sample olano --addressing wang-plane --mapping md5
  wangnoise sample perlin --addressing wang-plane --tile-size 32 --cell-size 8 4.5,7.5,100.5   # the Wang solid")]
pub struct SampleArgs {
    /// The noise (parameters: see "Noise parameters" below). 3D points: perlin, perlin-xor,
    /// olano, better-gradient and worley (with wang-map the cube map, with wang-plane the Wang
    /// solid laid by --mapping: pcg, md5 or perm:N).
    #[arg(value_parser = PossibleValuesParser::new(NoiseKind::NAMES))]
    pub noise: String,
    /// Points `x,y` or `x,y,z`; read from stdin (one a line) when none are given.
    #[arg(allow_hyphen_values = true)]
    pub points: Vec<String>,
    /// unbounded, periodic:P (P pixels), wang-map, wang-plane.
    #[arg(long, default_value = "unbounded")]
    pub addressing: String,
    #[command(flatten)]
    pub noise_args: NoiseArgs,
    #[command(flatten)]
    pub tiling: TilingArgs,
    #[command(flatten)]
    pub mapping: MappingArgs,
}

/// Longest input line read (a point needs under 100 bytes).
const MAX_LINE: u64 = 4096;

fn write_error(e: std::io::Error) -> CliError {
    CliError(format!("writing to stdout: {e}"))
}

/// 2D points awaiting evaluation.
#[derive(Default)]
struct Batch {
    xs: Vec<f64>,
    ys: Vec<f64>,
}

impl Batch {
    const MAX: usize = 1 << 16;

    fn flush(&mut self, field: &Field, out: &mut impl Write) -> Result<(), CliError> {
        let mut values = vec![0.0f32; self.xs.len()];
        wangnoise::raster::sample_points(field, &self.xs, &self.ys, &mut values)?;
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(CliError(format!(
                "the noise gave {} at ({}, {}); no value is written (a bug: please report it with the command)",
                values[i], self.xs[i], self.ys[i]
            )));
        }
        for v in values {
            writeln!(out, "{v}").map_err(write_error)?;
        }
        out.flush().map_err(write_error)?;
        self.xs.clear();
        self.ys.clear();
        Ok(())
    }
}

/// Longest part of a bad input line quoted in its error.
const QUOTE_MAX: usize = 80;

/// `s` cut to [`QUOTE_MAX`] characters for a message, saying how long it was.
fn quote(s: &str) -> String {
    match s.char_indices().nth(QUOTE_MAX) {
        None => s.to_string(),
        Some((at, _)) => format!("{}... ({} bytes in all)", &s[..at], s.len()),
    }
}

fn parse_point(s: &str, limit: f64) -> Result<Vec<f64>, CliError> {
    let v: Result<Vec<f64>, _> = s.split(',').map(|t| t.trim().parse::<f64>()).collect();
    match v {
        Ok(v) if (v.len() == 2 || v.len() == 3) && v.iter().all(|x| x.is_finite()) => {
            if let Some(x) = v.iter().find(|x| x.abs() > limit) {
                return Err(CliError(format!(
                    "invalid point '{}': coordinate {x:e} is outside -{limit}..{limit} pixels, where this noise's 32-bit cell indices are exact (docs/usage.md, Limits)",
                    quote(s)
                )));
            }
            Ok(v)
        }
        _ => Err(CliError(format!("invalid point '{}': expected x,y or x,y,z with finite numbers", quote(s)))),
    }
}

/// Whether a line (or more) is waiting on stdin beyond `buf`, without blocking.
fn more_waiting(buf: &[u8]) -> bool {
    if buf.contains(&b'\n') {
        return true;
    }
    #[cfg(unix)]
    {
        let mut p = libc::pollfd { fd: 0, events: libc::POLLIN, revents: 0 };
        // SAFETY: one valid pollfd, zero timeout.
        unsafe { libc::poll(&mut p, 1, 0) > 0 }
    }
    #[cfg(not(unix))]
    false
}

pub fn run(a: &SampleArgs) -> Result<(), CliError> {
    let spec = a.noise_args.spec(&a.noise)?;
    let name: AddressingName = a
        .addressing
        .parse()
        .map_err(|_| CliError(format!("invalid --addressing '{}': {}", a.addressing, AddressingName::HELP)))?;
    if !name.has_tiles() {
        let why = format!("with --addressing {} (no tiles)", a.addressing);
        refuse_given(&[TILING_FLAGS, MAPPING_FLAGS].concat(), &why)?;
    } else if !name.has_mapping() {
        refuse_given(MAPPING_FLAGS, "with --addressing wang-map (no tile mapping)")?;
    }
    let tiling = if name.has_tiles() { a.tiling.spec()? } else { TilingSpec::default() };
    let mapping = if name.has_mapping() { Some(a.mapping.build(tiling.colors, spec.seed)?) } else { None };
    let (addressing, _) = name.build(tiling, mapping.as_ref().map(|m| m.1.clone()))?;
    // 3D points: wang-map is the cube map, wang-plane the Wang solid laid by the same mapping
    // (built at the first 3D point, so a 2D-only mapping such as bbs is refused only then).
    let mapping_seed = a.mapping.mapping_seed.unwrap_or(spec.seed);
    let addressing3 = || Addressing3::for_name(name, tiling, mapping.as_ref().map(|m| (&m.0, mapping_seed)));
    let field = Field::new(&spec, &addressing)?;
    let limit = wangnoise::raster::coordinate_limit(&field);
    let mut field3: Option<Field3> = None;
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    // 2D points wait in a batch (evaluated together on all threads); a 3D point, a full batch,
    // the end of the input or stdin running dry (an interactive caller awaits the answers)
    // flushes it, so values come out in input order.
    let mut batch = Batch::default();
    let mut emit = |line: Option<&str>, dry: bool| -> Result<(), CliError> {
        let p = match line {
            Some(line) => match parse_point(line, limit) {
                Ok(p) => Some(p),
                Err(e) => {
                    batch.flush(&field, &mut out)?;
                    return Err(e);
                }
            },
            None => None,
        };
        match p {
            Some(p) if p.len() == 2 => {
                batch.xs.push(p[0]);
                batch.ys.push(p[1]);
                if batch.xs.len() >= Batch::MAX || dry {
                    batch.flush(&field, &mut out)?;
                }
            }
            Some(p) => {
                batch.flush(&field, &mut out)?;
                if field3.is_none() {
                    field3 = Some(Field3::new(&spec, addressing3()?)?);
                }
                let v = field3.as_ref().expect("built above").sample(p[0], p[1], p[2]);
                if !v.is_finite() {
                    return Err(CliError(format!(
                        "the noise gave {v} at ({}, {}, {}); no value is written",
                        p[0], p[1], p[2]
                    )));
                }
                writeln!(out, "{v}").map_err(write_error)?;
                if dry {
                    out.flush().map_err(write_error)?;
                }
            }
            None => batch.flush(&field, &mut out)?,
        }
        Ok(())
    };
    if a.points.is_empty() {
        // Our own buffer, larger than the one inside Stdin (which its reads then bypass), so
        // what is buffered can be seen: a line waiting there is not "stdin ran dry".
        let mut stdin = BufReader::with_capacity(1 << 16, std::io::stdin());
        let mut line = String::new();
        loop {
            line.clear();
            let n = (&mut stdin)
                .take(MAX_LINE + 1)
                .read_line(&mut line)
                .map_err(|e| CliError(format!("reading stdin: {e}")))?;
            if n == 0 {
                break;
            }
            if n as u64 > MAX_LINE {
                emit(None, true)?;
                return Err(CliError(format!(
                    "invalid point '{}': a line longer than {MAX_LINE} bytes; expected x,y or x,y,z",
                    quote(&line)
                )));
            }
            if !line.trim().is_empty() {
                let dry = !more_waiting(stdin.buffer());
                emit(Some(line.trim()), dry)?;
            }
        }
    } else {
        for p in &a.points {
            emit(Some(p), false)?;
        }
    }
    emit(None, true)?;
    Ok(())
}
