//! What is measured: the groups of cases that are compared with each other in one interleaved
//! run, and the consistency checks on their outputs.
//!
//! Every map case renders `width x rows` samples at pixel centres into a buffer that the timing
//! loop allocates once per group (before its warm-up) and hands to every run, except
//! "wang optimized, fresh buffer", which allocates its output in every run
//! (`raster::render_region`) so that the cost of first-touch page faults stays visible.

use crate::fill::BLOCK_ROWS;
use crate::lagae::LagaeGabor;
use crate::peers::{self, Noise};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Arc;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::hash::SplitMix64;
use wangnoise::noise::{WorleyMetric, WorleyOutput};
use wangnoise::raster::{render_map, render_region, render_region_into, sample_points, WangSampler};
use wangnoise::tiling::{MappingSpec, TileMapping};

/// The seed of every noise in the suite.
pub const SEED: u32 = 7;

/// The smallest density the library accepts is any positive one; at `1e-12` impulses per kernel
/// every cell has exactly zero: Knuth's method draws one uniform, at most `1 - 2^-32`, and
/// stops because it is below `exp(-1e-12 / pi)`. The work is then what a density of exactly 0
/// costs: the key, the generator's seed, one draw and one comparison per cell (checked: every
/// value is 0).
pub const ZERO_IMPULSES: f64 = 1e-12;

/// The default density of Gabor noise (impulses per kernel).
pub const DEFAULT_IMPULSES: f64 = 64.0;

/// One run's work: fills (or, for the fresh-buffer case, replaces) the buffer.
pub type Render = Box<dyn Fn(&mut Vec<f32>) + Sync + Send>;

/// Whose implementation a case runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    /// wangnoise.
    Ours,
    /// A peer library.
    Peer,
    /// A reference implementation written for the comparison (per-pixel Lagae Gabor).
    Reference,
}

pub struct Case {
    /// What varies within a group: "unbounded default", "wang optimized", "noise-rs Perlin", ...
    pub variant: String,
    /// "wangnoise", a peer's name, or "reference".
    pub implementation: String,
    pub role: Role,
    /// Samples one run computes (the buffer's length).
    pub samples: usize,
    pub render: Render,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum GroupKind {
    /// A `width x rows` image at pixel centres.
    Map,
    /// Values at a fixed set of pseudo-random points.
    Points,
}

/// A consistency check's result.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    pub group: String,
    pub what: String,
    pub pass: bool,
    /// Largest absolute difference of the two outputs compared (absent for other checks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_abs_diff: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bit_identical: Option<bool>,
}

/// Outputs of a group's cases after timing, by variant.
pub struct Outputs<'a> {
    pub variants: Vec<&'a str>,
    pub data: &'a [Vec<f32>],
}

impl Outputs<'_> {
    pub fn get(&self, variant: &str) -> Option<&[f32]> {
        self.variants.iter().position(|v| *v == variant).map(|i| self.data[i].as_slice())
    }
}

/// A check that needs more than the outputs (e.g. the field, to evaluate point by point).
pub type ExtraCheck = Box<dyn Fn(&Outputs) -> Option<Check> + Sync + Send>;

pub struct Group {
    /// e.g. "perlin" or "points: worley F1, Poisson mean 2".
    pub name: String,
    pub kind: GroupKind,
    /// Map groups: image width and rows timed; point groups: 0 and the number of points.
    pub width: usize,
    pub rows: usize,
    pub cases: Vec<Case>,
    pub extra_checks: Vec<ExtraCheck>,
}

/// Tolerance of "default path equals optimized path" (the Perlin fast path may round
/// differently from the per-pixel one; everything else is bit-identical).
pub const PATH_TOLERANCE: f64 = 1e-5;

/// The image and its Wang map: `size x size`, K = 2, tiles of `size / 4`, cell 32 px (less for
/// small images: the largest of 32, 16, 8, 4, 2 that divides the tile with 5 cells at least:
/// Worley at 2 points per cell reaches 2 cells, and its tile must hold 2 x 2 + 1).
#[derive(Debug, Clone, Copy)]
pub struct Setup {
    pub size: usize,
    pub cell: u32,
    pub tiling: TilingSpec,
}

impl Setup {
    pub fn new(size: usize) -> Setup {
        let tile = (size / 4) as u32;
        let cell = [32, 16, 8, 4, 2].into_iter().find(|&c| tile % c == 0 && c * 5 <= tile).unwrap_or(1);
        Setup { size, cell, tiling: TilingSpec { colors: 2, tile_size: tile, band: None, ..TilingSpec::default() } }
    }

    /// Octaves of the fBm groups: 4 (cells 32, 16, 8, 4), fewer where the cell is smaller.
    pub fn fbm_octaves(&self) -> u32 {
        (self.cell.trailing_zeros() + 1).min(4)
    }

    /// Points of the point groups: `size^2 / 4` (1 Mi at 2048).
    pub fn points(&self) -> usize {
        (self.size * self.size / 4).max(1)
    }
}

/// A fixed pseudo-random set of points in `[0, size)^2`, pixel coordinates, in f64 and
/// rounded to f32 (the f32 entry point's points).
pub struct Points {
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub xs32: Vec<f32>,
    pub ys32: Vec<f32>,
}

impl Points {
    pub fn new(n: usize, size: usize, seed: u64) -> Points {
        let mut rng = SplitMix64::new(seed);
        let mut unit = || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64) * size as f64;
        let (mut xs, mut ys) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            xs.push(unit());
            ys.push(unit());
        }
        let (xs32, ys32) = (xs.iter().map(|&x| x as f32).collect(), ys.iter().map(|&y| y as f32).collect());
        Points { xs, ys, xs32, ys32 }
    }
}

fn ours_case(variant: String, samples: usize, render: Render) -> Case {
    Case { variant, implementation: "wangnoise".into(), role: Role::Ours, samples, render }
}

/// Our map cases of one noise: unbounded and Wang map, default and optimized path; with
/// `fresh`, also the Wang optimized render into a fresh buffer every run.
fn ours(s: &Setup, spec: &NoiseSpec, rows: usize, fresh: bool) -> Vec<Case> {
    let mut v = Vec::new();
    let width = s.size;
    for (aname, addressing) in [("unbounded", Addressing::Unbounded), ("wang", Addressing::WangMap(s.tiling))] {
        let field = Arc::new(Field::new(spec, &addressing).expect("valid benchmark field"));
        for (pname, path) in [("default", RenderPath::Default), ("optimized", RenderPath::Optimized)] {
            let f = field.clone();
            v.push(ours_case(
                format!("{aname} {pname}"),
                width * rows,
                Box::new(move |out| render_region_into(&f, 0, 0, width, out, path, None)),
            ));
        }
        if fresh && aname == "wang" {
            let f = field.clone();
            v.push(ours_case(
                "wang optimized, fresh buffer".into(),
                width * rows,
                Box::new(move |out| *out = render_region(&f, 0, 0, width, rows, RenderPath::Optimized, None)),
            ));
        }
    }
    v
}

fn map_group(s: &Setup, name: &str, rows: usize, cases: Vec<Case>) -> Group {
    Group { name: name.into(), kind: GroupKind::Map, width: s.size, rows, cases, extra_checks: Vec::new() }
}

fn gabor(impulses: f64) -> NoiseKind {
    NoiseKind::Gabor { magnitude: 1.0, a: None, f0: 0.0625, omega0: std::f64::consts::FRAC_PI_4, impulses }
}

fn worley(points: f64, poisson: bool) -> NoiseKind {
    NoiseKind::Worley { points, poisson, metric: WorleyMetric::Euclidean, output: WorleyOutput::F1 }
}

/// The per-pixel Lagae Gabor noise as a case.
fn lagae(s: &Setup, impulses: f64, rows: usize) -> Case {
    // The noise's own seed: the user seed as the library mixes it for octave 0.
    let seed = wangnoise::NoiseSpec::new(NoiseKind::by_name("gabor").expect("gabor"), s.cell, SEED).octave_seed(0);
    let g = Arc::new(LagaeGabor::new(s.cell, impulses, seed));
    let width = s.size;
    Case {
        variant: "per-pixel Lagae".into(),
        implementation: "reference".into(),
        role: Role::Reference,
        samples: width * rows,
        render: Box::new(move |out| crate::fill::pixels(out, width, || (), |_, x, y| g.noise(x, y))),
    }
}

/// Our point cases of one noise (unbounded and Wang plane through the pcg mapping, f64 and f32
/// coordinates), the peers' and a check that the batch call equals per-point `sample`.
fn point_group(s: &Setup, name: &str, kind: NoiseKind, pts: &Arc<Points>, peer: Option<Noise>) -> Group {
    let spec = NoiseSpec::new(kind, s.cell, SEED);
    let mapping = TileMapping::new(&MappingSpec::Pcg, s.tiling.colors, SEED).expect("pcg mapping");
    let n = pts.xs.len();
    let mut cases = Vec::new();
    let mut extra_checks: Vec<ExtraCheck> = Vec::new();
    for (variant, addressing) in
        [("unbounded", Addressing::Unbounded), ("wang plane", Addressing::WangPlane(s.tiling, mapping))]
    {
        let field = Arc::new(Field::new(&spec, &addressing).expect("valid benchmark field"));
        for f32_coordinates in [false, true] {
            let variant = if f32_coordinates { format!("{variant}, f32 coordinates") } else { variant.to_string() };
            let (f, p) = (field.clone(), pts.clone());
            cases.push(ours_case(
                variant.clone(),
                n,
                Box::new(move |out| {
                    if f32_coordinates {
                        sample_points(&f, &p.xs32, &p.ys32, out).expect("equal lengths")
                    } else {
                        sample_points(&f, &p.xs, &p.ys, out).expect("equal lengths")
                    }
                }),
            ));
            let (p, group, field) = (pts.clone(), name.to_string(), field.clone());
            extra_checks.push(Box::new(move |o: &Outputs| {
                let got = o.get(&variant)?;
                let want: Vec<f32> = if f32_coordinates {
                    p.xs32.iter().zip(&p.ys32).map(|(&x, &y)| field.sample(x as f64, y as f64)).collect()
                } else {
                    p.xs.iter().zip(&p.ys).map(|(&x, &y)| field.sample(x, y)).collect()
                };
                let (bits, diff) = compare(got, &want);
                Some(Check {
                    group: group.clone(),
                    what: format!("{variant}: sample_many (raster::sample_points) equals per-point sample"),
                    pass: bits,
                    max_abs_diff: Some(diff),
                    bit_identical: Some(bits),
                })
            }));
        }
    }
    if let Some(noise) = peer {
        cases.extend(peers::point_cases(noise, pts, s.cell, SEED));
    }
    Group { name: name.into(), kind: GroupKind::Points, width: 0, rows: n, cases, extra_checks }
}

/// The fBm group's name (it says the octaves and their cells).
fn fbm_name(s: &Setup) -> String {
    let octaves = s.fbm_octaves();
    let cells: Vec<String> = (0..octaves).map(|o| (s.cell >> o).to_string()).collect();
    format!("perlin fbm, {octaves} octaves (cells {})", cells.join(","))
}

/// The group of `plane --from`: a plane region assembled from a Perlin map.
const PLANE_FROM_MAP: &str = "plane from a map (perlin)";

/// `plane --from`'s work, a `size x size` region of the Wang plane (pcg mapping) copied tile
/// by tile from the map into a fresh buffer (`WangSampler::region`) and into the reused one
/// (`region_into`), beside its write bound (a copy of as many samples into a fresh buffer made
/// and filled the same way, and into the reused one, both on all threads) and the same region
/// evaluated directly; the assembled planes must equal the direct one bit for bit (invariant 1).
fn plane_from_map(s: &Setup, spec: &NoiseSpec) -> Group {
    let n = s.size;
    let mapping = TileMapping::new(&MappingSpec::Pcg, s.tiling.colors, SEED).expect("valid benchmark mapping");
    let map_field = Field::new(spec, &Addressing::WangMap(s.tiling)).expect("valid benchmark field");
    let map = Arc::new(render_map(&map_field, &s.tiling, RenderPath::Optimized, None));
    let plane = Arc::new(Field::new(spec, &Addressing::WangPlane(s.tiling, mapping.clone())).expect("valid field"));
    let source = Arc::new(vec![0.5f32; n * n]);
    let (tiling, m) = (s.tiling, Arc::new(mapping));
    let mut cases = Vec::new();
    let (map2, m2) = (map.clone(), m.clone());
    cases.push(ours_case(
        "assembled from the map".into(),
        n * n,
        Box::new(move |out| {
            let sampler = WangSampler::new(&map2, 1, &tiling, &m2).expect("benchmark map");
            *out = sampler.region(0, 0, n, n);
        }),
    ));
    let src = source.clone();
    // Like the assembled plane (and `to_vec`): a new buffer left uninitialised, rows copied in
    // parallel.
    cases.push(ours_case(
        "copy into a fresh buffer".into(),
        n * n,
        Box::new(move |out| {
            let mut fresh = Vec::with_capacity(n * n);
            fresh.spare_capacity_mut()[..n * n].par_chunks_mut(n).zip(src.par_chunks(n)).for_each(|(d, s)| {
                d.iter_mut().zip(s).for_each(|(d, &s)| {
                    d.write(s);
                })
            });
            // SAFETY: the rows above wrote all `n * n` samples.
            unsafe { fresh.set_len(n * n) };
            *out = fresh;
        }),
    ));
    let (map3, m3) = (map.clone(), m.clone());
    cases.push(ours_case(
        "assembled into the reused buffer".into(),
        n * n,
        Box::new(move |out| {
            let sampler = WangSampler::new(&map3, 1, &tiling, &m3).expect("benchmark map");
            sampler.region_into(0, 0, n, out);
        }),
    ));
    let src = source.clone();
    // A memcpy on all threads: blocks of rows in parallel, like the renders.
    cases.push(ours_case(
        "copy into the reused buffer".into(),
        n * n,
        Box::new(move |out| {
            out.par_chunks_mut(n * BLOCK_ROWS)
                .zip(src.par_chunks(n * BLOCK_ROWS))
                .for_each(|(d, s)| d.copy_from_slice(s))
        }),
    ));
    let f = plane.clone();
    cases.push(ours_case(
        "evaluated directly".into(),
        n * n,
        Box::new(move |out| render_region_into(&f, 0, 0, n, out, RenderPath::Optimized, None)),
    ));
    map_group(s, PLANE_FROM_MAP, n, cases)
}

/// The names of [`groups`], in run order, without building them.
pub fn group_names(s: &Setup) -> Vec<String> {
    let mut v: Vec<String> = vec!["perlin".into(), fbm_name(s)];
    v.extend(
        [
            "better-gradient",
            PLANE_FROM_MAP,
            "gabor, 0 impulses",
            "gabor, 64 impulses",
            "worley F1, Poisson mean 2",
            "worley F1, 1 point/cell",
            "points: perlin",
            "points: table-free perlin-hash",
            "points: worley F1, Poisson mean 2",
            "points: worley F1, 1 point/cell",
            "points: better-gradient",
        ]
        .map(String::from),
    );
    v
}

/// Every group of the suite, in run order.
pub fn groups(s: &Setup) -> Vec<Group> {
    let full = s.size;
    // Gabor at the default density: the first eighth of the rows (256 of 2048) keeps it short.
    let part = (s.size / 8).max(BLOCK_ROWS).min(s.size);
    let spec = |kind: NoiseKind| NoiseSpec::new(kind, s.cell, SEED);
    let perlin = NoiseKind::by_name("perlin").expect("perlin");
    let mut v = Vec::new();

    let mut c = ours(s, &spec(perlin.clone()), full, true);
    c.extend(peers::map_cases(Noise::Perlin, s.size, full, s.cell, SEED));
    v.push(map_group(s, "perlin", full, c));

    let octaves = s.fbm_octaves();
    let mut fbm = spec(perlin.clone());
    fbm.fractal = Fractal { mode: FractalMode::Fbm, octaves, lacunarity: 2, gain: 0.5 };
    let name = fbm_name(s);
    let mut c = ours(s, &fbm, full, false);
    c.extend(peers::map_cases(Noise::Fbm { octaves }, s.size, full, s.cell, SEED));
    v.push(map_group(s, &name, full, c));

    v.push(map_group(s, "better-gradient", full, ours(s, &spec(NoiseKind::BetterGradient), full, false)));
    v.push(plane_from_map(s, &spec(perlin.clone())));

    for (impulses, name, rows) in
        [(ZERO_IMPULSES, "gabor, 0 impulses", full), (DEFAULT_IMPULSES, "gabor, 64 impulses", part)]
    {
        let mut c = ours(s, &spec(gabor(impulses)), rows, false);
        c.push(lagae(s, impulses, rows));
        v.push(map_group(s, name, rows, c));
    }

    for (kind, name) in
        [(worley(2.0, true), "worley F1, Poisson mean 2"), (worley(1.0, false), "worley F1, 1 point/cell")]
    {
        let mut c = ours(s, &spec(kind), full, false);
        c.extend(peers::map_cases(Noise::Cellular, s.size, full, s.cell, SEED));
        v.push(map_group(s, name, full, c));
    }

    let pts = Arc::new(Points::new(s.points(), s.size, 0x706f_696e_7473));
    v.push(point_group(s, "points: perlin", perlin, &pts, Some(Noise::Perlin)));
    // The arithmetic hash: no gathers, FastNoise2's way of hashing.
    v.push(point_group(s, "points: table-free perlin-hash", NoiseKind::PerlinHash, &pts, Some(Noise::Perlin)));
    v.push(point_group(s, "points: worley F1, Poisson mean 2", worley(2.0, true), &pts, Some(Noise::Cellular)));
    v.push(point_group(s, "points: worley F1, 1 point/cell", worley(1.0, false), &pts, Some(Noise::Cellular)));
    v.push(point_group(s, "points: better-gradient", NoiseKind::BetterGradient, &pts, None));
    v
}

/// Whether two outputs are bit-identical, and their largest absolute difference (infinite for
/// different lengths or a NaN on one side only).
pub fn compare(a: &[f32], b: &[f32]) -> (bool, f64) {
    if a.len() != b.len() {
        return (false, f64::INFINITY);
    }
    let mut bits = true;
    let mut max = 0.0f64;
    for (&x, &y) in a.iter().zip(b) {
        if x.to_bits() != y.to_bits() {
            bits = false;
            let d = (x as f64 - y as f64).abs();
            max = if d.is_nan() { f64::INFINITY } else { max.max(d) };
        }
    }
    (bits, max)
}

/// The checks of one group, on the outputs of its last timed runs.
pub fn checks(g: &Group, o: &Outputs) -> Vec<Check> {
    let mut v = Vec::new();
    let check = |what: String, a: &[f32], b: &[f32], exact: bool| {
        let (bits, diff) = compare(a, b);
        Check {
            group: g.name.clone(),
            what,
            pass: if exact { bits } else { diff <= PATH_TOLERANCE },
            max_abs_diff: Some(diff),
            bit_identical: Some(bits),
        }
    };
    for a in ["unbounded", "wang"] {
        if let (Some(d), Some(p)) = (o.get(&format!("{a} default")), o.get(&format!("{a} optimized"))) {
            v.push(check(
                format!("{a}: optimized path equals default path (max abs difference <= {PATH_TOLERANCE:e})"),
                p,
                d,
                false,
            ));
        }
    }
    if let (Some(f), Some(r)) = (o.get("wang optimized, fresh buffer"), o.get("wang optimized")) {
        v.push(check("wang optimized: fresh buffer equals reused buffer, bit for bit".into(), f, r, true));
    }
    for (case, what) in [
        ("assembled from the map", "the plane assembled from the map"),
        ("assembled into the reused buffer", "the plane assembled into the reused buffer"),
    ] {
        if let (Some(a), Some(d)) = (o.get(case), o.get("evaluated directly")) {
            v.push(check(format!("{what} equals the plane evaluated directly, bit for bit"), a, d, true));
        }
    }
    if let (Some(l), Some(d)) = (o.get("per-pixel Lagae"), o.get("unbounded default")) {
        v.push(check("per-pixel Lagae equals our unbounded default path, bit for bit".into(), l, d, true));
    }
    if g.name.starts_with("gabor, 0") {
        if let Some(d) = o.get("unbounded default") {
            v.push(Check {
                group: g.name.clone(),
                what: "every value is 0 (no impulse in any cell)".into(),
                pass: d.iter().all(|&x| x == 0.0),
                max_abs_diff: None,
                bit_identical: None,
            });
        }
    }
    for e in &g.extra_checks {
        v.extend(e(o));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn group_names_are_the_groups_names() {
        for size in [64, 128, 256, 576, 2048] {
            let s = Setup::new(size);
            let names: Vec<String> = groups(&s).into_iter().map(|g| g.name).collect();
            assert_eq!(names, group_names(&s), "size {size}");
        }
    }

    #[test]
    fn setup_cells_divide_tiles() {
        for size in (64..=4096).step_by(64) {
            let s = Setup::new(size);
            assert_eq!(s.tiling.tile_size % s.cell, 0, "size {size}");
            assert!(s.cell * 5 <= s.tiling.tile_size, "size {size}");
        }
        assert_eq!(Setup::new(2048).cell, 32);
        assert_eq!(Setup::new(2048).fbm_octaves(), 4);
    }
}
