//! `wangnoise sample`: values at points, for scripts and cross-checks.

use crate::args::{MappingArgs, NoiseArgs, TilingArgs};
use crate::CliError;
use clap::builder::PossibleValuesParser;
use clap::Args;
use std::io::{BufRead, Write};
use wangnoise::field::{Addressing, Field, NoiseKind};
use wangnoise::solid::{Addressing3, Field3};

#[derive(Debug, Args)]
#[command(after_help = "Points are in pixels: the noise's lattice spacing is --cell-size pixels.
A map's pixel (px, py) is the point (px + 0.5, py + 0.5).

Examples:
  wangnoise sample perlin --table reference --cell-size 1 3.14,42,7
  wangnoise sample perlin --addressing wang-map --tile-size 64 --cell-size 16 10.5,3.5
  printf '0.5,0.5\\n1000.5,-20.5\\n' | wangnoise sample olano --addressing wang-plane --mapping md5")]
pub struct SampleArgs {
    /// The noise (parameters: see "Noise parameters" below). 3D points: perlin, perlin-xor,
    /// olano and better-gradient.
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

const ADDRESSING_HELP: &str = "accepted: unbounded, periodic:P (P a period in pixels), wang-map, wang-plane";

fn parse_point(s: &str) -> Result<Vec<f64>, CliError> {
    let v: Result<Vec<f64>, _> = s.split(',').map(|t| t.trim().parse::<f64>()).collect();
    match v {
        Ok(v) if (v.len() == 2 || v.len() == 3) && v.iter().all(|x| x.is_finite()) => Ok(v),
        _ => Err(CliError(format!("invalid point '{s}': expected x,y or x,y,z with finite numbers"))),
    }
}

pub fn run(a: &SampleArgs) -> Result<(), CliError> {
    let spec = a.noise_args.spec(&a.noise)?;
    let (addressing, addressing3) = match a.addressing.as_str() {
        "unbounded" => (Addressing::Unbounded, Some(Addressing3::Unbounded)),
        "wang-map" => (Addressing::WangMap(a.tiling.spec()?), None),
        "wang-plane" => {
            let t = a.tiling.spec()?;
            let (_, m) = a.mapping.build(t.colours, spec.seed)?;
            (Addressing::WangPlane(t, m), None)
        }
        s => match s.strip_prefix("periodic:").map(str::parse::<u32>) {
            Some(Ok(p)) => (Addressing::Periodic { period: p }, Some(Addressing3::Periodic { period: p })),
            _ => return Err(CliError(format!("invalid --addressing '{s}': {ADDRESSING_HELP}"))),
        },
    };
    let field = Field::new(&spec, &addressing)?;
    let mut field3: Option<Field3> = None;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut emit = |line: &str| -> Result<(), CliError> {
        let p = parse_point(line)?;
        let v = if p.len() == 2 {
            field.sample(p[0], p[1])
        } else {
            if field3.is_none() {
                let a3 = addressing3.ok_or_else(|| {
                    CliError(format!("3D points need unbounded or periodic addressing, not {}", a.addressing))
                })?;
                field3 = Some(Field3::new(&spec, a3)?);
            }
            field3.as_ref().expect("built above").sample(p[0], p[1], p[2])
        };
        writeln!(out, "{v}").map_err(|e| CliError(format!("writing to stdout: {e}")))
    };
    if a.points.is_empty() {
        for line in std::io::stdin().lock().lines() {
            let line = line.map_err(|e| CliError(format!("reading stdin: {e}")))?;
            if !line.trim().is_empty() {
                emit(line.trim())?;
            }
        }
    } else {
        for p in &a.points {
            emit(p)?;
        }
    }
    Ok(())
}
