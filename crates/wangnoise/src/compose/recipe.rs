//! Recipes: textures composed of maps that share one Wang layout (the paper's §6 and Fig. 7).
//!
//! A recipe names noises (each with its own kind, cell size, fractal sum and parameters),
//! periodic patterns, color ramps and intermediate values, and gives the result as an
//! expression of them ([`super::expr`]). Every noise is rendered with the recipe's colors and
//! tile size, every pattern's period divides the tile size, and every operation is pointwise,
//! so the result is itself a Wang map with the same layout: read through a tile mapping it
//! equals the recipe evaluated directly on the plane (invariant 1), and it is seamless
//! (invariant 2). The file format (TOML) is described in `docs/recipes.md`; this module takes the
//! parsed structure.

use super::expr::{parse_hex, BinOp, Expr, FUNCTIONS};
use super::pattern::Pattern;
use crate::error::{Error, Result};
use crate::field::{Addressing, Field, NoiseSpec, RenderPath, TilingSpec};
use crate::hash::pcg3d;
use crate::params::{Given, Keys, ParamValue};
use crate::raster::render_region;
use crate::tiling::TileMapping;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};

/// A recipe as written in its file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recipe {
    /// The recipe's name.
    pub name: String,
    /// What it makes, in words (optional).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Seed of the whole recipe; each noise's seed derives from it.
    #[serde(default)]
    pub seed: u32,
    /// The result: an expression giving a scalar (a grey map) or a color (an RGB map).
    pub output: String,
    /// The value range a PNG stores, `[min, max]` (default `[0, 1]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// The tile set every map shares (default: 2 colors, 128-pixel tiles).
    #[serde(default)]
    pub tiling: RecipeTiling,
    /// The noise maps, by the names expressions read them by.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub noises: BTreeMap<String, NoiseLayer>,
    /// The periodic patterns, by name.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub patterns: BTreeMap<String, Pattern>,
    /// The color ramps, by the names expressions call them by.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub ramps: BTreeMap<String, Ramp>,
    /// Named intermediate expressions.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub values: BTreeMap<String, String>,
}

/// The tile set every map of the recipe shares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecipeTiling {
    /// Edge colors per direction (default 2).
    #[serde(default = "default_colors")]
    pub colors: u32,
    /// Side of a tile in pixels (default 128).
    #[serde(default = "default_tile")]
    pub tile_size: u32,
}

fn default_colors() -> u32 {
    TilingSpec::default().colors
}
fn default_tile() -> u32 {
    TilingSpec::default().tile_size
}

impl Default for RecipeTiling {
    fn default() -> Self {
        RecipeTiling { colors: default_colors(), tile_size: default_tile() }
    }
}

/// One noise of a recipe: the kind, its cell size and any parameters of the core's parameter
/// table (`crate::params::PARAMS`: fractal, octaves, lacunarity, gain and the kind's own), each
/// refused for a kind that lacks it; absent ones take the kind's defaults.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct NoiseLayer {
    /// The noise's name (one of [`crate::NoiseKind::NAMES`]).
    pub noise: String,
    /// The first octave's cell size in pixels; must divide the tile size.
    pub cell_size: u32,
    /// Mixed with the recipe's seed (default: a hash of the layer's name).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u32>,
    /// Band in cells (default: the least the noise needs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band: Option<u32>,
    /// The other parameters, by their table keys (unknown keys are refused by the table).
    #[serde(flatten)]
    pub params: Given,
}

/// A color ramp: piecewise-linear between stops, constant beyond the first and last.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ramp {
    /// The stops, at least one, in increasing order of position.
    pub stops: Vec<Stop>,
}

/// One stop of a [`Ramp`]: the color at a value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stop {
    /// The value (the ramp's argument) where the color applies.
    pub at: f64,
    /// `#rrggbb`.
    pub color: String,
}

fn fnv1a(s: &str) -> u32 {
    s.bytes().fold(0x811c_9dc5u32, |h, b| (h ^ b as u32).wrapping_mul(0x0100_0193))
}

fn recipe_err(what: &'static str, name: &str, msg: impl Into<String>) -> Error {
    Error::invalid(what, format!("'{name}'"), msg)
}

impl NoiseLayer {
    /// The noise spec of this layer in a recipe with seed `recipe_seed`.
    pub fn spec(&self, name: &str, recipe_seed: u32) -> Result<NoiseSpec> {
        let layer_err = |e: Error| recipe_err("recipe noise", name, crate::params::message(&e, &Keys));
        // `cell_size` and `seed` are fields of their own, so serde never puts them in `params`.
        let mut given = self.params.clone();
        given.insert("cell_size".into(), ParamValue::Int(self.cell_size as i64));
        let mut spec = crate::params::noise_spec(&self.noise, &given).map_err(layer_err)?;
        spec.seed = pcg3d([recipe_seed, self.seed.unwrap_or_else(|| fnv1a(name)), 0x7265_6369])[0];
        Ok(spec)
    }
}

/// A ramp ready to apply.
#[derive(Debug, Clone)]
struct CompiledRamp {
    at: Vec<f32>,
    color: Vec<[f32; 3]>,
}

impl CompiledRamp {
    fn new(name: &str, r: &Ramp) -> Result<Self> {
        if r.stops.is_empty() {
            return Err(recipe_err("recipe ramp", name, "needs at least one stop"));
        }
        let mut at = Vec::new();
        let mut color = Vec::new();
        for s in &r.stops {
            if !s.at.is_finite() || at.last().is_some_and(|&p| (s.at as f32) < p) {
                return Err(recipe_err("recipe ramp", name, "stop positions must be finite and in increasing order"));
            }
            let c = s
                .color
                .strip_prefix('#')
                .and_then(parse_hex)
                .ok_or_else(|| recipe_err("recipe ramp", name, format!("color \"{}\" is not #rrggbb", s.color)))?;
            at.push(s.at as f32);
            color.push(c);
        }
        Ok(CompiledRamp { at, color })
    }

    fn apply(&self, t: f32) -> [f32; 3] {
        let n = self.at.len();
        if t.is_nan() || t <= self.at[0] {
            return self.color[0];
        }
        if t >= self.at[n - 1] {
            return self.color[n - 1];
        }
        let i = self.at.partition_point(|&p| p <= t).clamp(1, n - 1);
        let (a, b) = (self.at[i - 1], self.at[i]);
        let f = if b > a { (t - a) / (b - a) } else { 1.0 };
        let (c0, c1) = (self.color[i - 1], self.color[i]);
        [c0[0] + (c1[0] - c0[0]) * f, c0[1] + (c1[1] - c0[1]) * f, c0[2] + (c1[2] - c0[2]) * f]
    }
}

/// Where a recipe is evaluated.
#[derive(Debug, Clone, Copy)]
pub enum Target<'a> {
    /// The `K^2 S` square Wang map.
    Map,
    /// A region of the plane, every noise evaluated with Wang-plane addressing under `mapping`.
    Plane {
        /// The tile mapping; its color count must be the recipe's.
        mapping: &'a TileMapping,
        /// Plane pixel column of the region's left edge.
        x0: i64,
        /// Plane pixel row of the region's top edge.
        y0: i64,
        /// Width in pixels.
        width: usize,
        /// Height in pixels.
        height: usize,
    },
    /// A region of the same texture without tiling (every noise unbounded).
    Unbounded {
        /// Pixel column of the region's left edge.
        x0: i64,
        /// Pixel row of the region's top edge.
        y0: i64,
        /// Width in pixels.
        width: usize,
        /// Height in pixels.
        height: usize,
    },
}

/// An evaluated recipe: `channels` (1 or 3) interleaved values a pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Composed {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Values a pixel: 1 (scalar) or 3 (RGB).
    pub channels: usize,
    /// `width * height * channels` values, row by row.
    pub data: Vec<f32>,
}

/// Values during evaluation: `n` pixels (1 = a constant) of `ch` channels (1 or 3).
#[derive(Debug, Clone)]
struct Val {
    n: usize,
    ch: usize,
    d: Vec<f32>,
}

impl Val {
    fn constant(v: &[f32]) -> Val {
        Val { n: 1, ch: v.len(), d: v.to_vec() }
    }
    #[inline]
    fn get(&self, i: usize, c: usize) -> f32 {
        let i = if self.n == 1 { 0 } else { i };
        let c = if self.ch == 1 { 0 } else { c };
        self.d[i * self.ch + c]
    }
    fn map(&self, f: impl Fn(f32) -> f32) -> Val {
        Val { n: self.n, ch: self.ch, d: self.d.iter().map(|&v| f(v)).collect() }
    }
    fn zip(args: &[&Val], f: impl Fn(&[f32]) -> f32) -> Val {
        let n = args.iter().map(|a| a.n).max().unwrap_or(1);
        let ch = args.iter().map(|a| a.ch).max().unwrap_or(1);
        let mut d = Vec::with_capacity(n * ch);
        let mut buf = vec![0.0; args.len()];
        for i in 0..n {
            for c in 0..ch {
                for (b, a) in buf.iter_mut().zip(args) {
                    *b = a.get(i, c);
                }
                d.push(f(&buf));
            }
        }
        Val { n, ch, d }
    }
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    if e1 == e0 {
        return if x < e0 { 0.0 } else { 1.0 };
    }
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Deepest chain of values that read values (their expressions are evaluated recursively).
pub const MAX_VALUE_NESTING: usize = 32;

/// Whether a value has one channel or three.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ty {
    Scalar,
    Color,
}

/// A recipe checked and ready to evaluate.
#[derive(Debug, Clone)]
pub struct Composer {
    recipe: Recipe,
    tiling: TilingSpec,
    noises: BTreeMap<String, (NoiseSpec, Option<u32>)>,
    ramps: HashMap<String, CompiledRamp>,
    values: HashMap<String, Expr>,
    output: Expr,
    channels: usize,
    /// Types of the values, each worked out once (a chain of values reading values twice each
    /// would otherwise take exponential time).
    types: RefCell<HashMap<String, Ty>>,
}

fn valid_name(n: &str) -> bool {
    let mut c = n.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic() || f == '_') && c.all(|f| f.is_ascii_alphanumeric() || f == '_')
}

impl Composer {
    /// Check every part of the recipe: names, noises (against the tiling), patterns (their
    /// periods divide the tile size), ramps, and the expressions' names and types.
    pub fn new(recipe: &Recipe) -> Result<Composer> {
        let t = recipe.tiling;
        let tiling = TilingSpec { colors: t.colors, tile_size: t.tile_size, band: None, ..TilingSpec::default() };
        tiling.layout()?;
        if t.tile_size == 0 {
            return Err(Error::invalid("recipe tile size", 0, "accepted: at least 1 pixel"));
        }
        let mut seen: HashMap<&str, &str> = HashMap::new();
        let groups: [(&str, Vec<&String>); 4] = [
            ("noise", recipe.noises.keys().collect()),
            ("pattern", recipe.patterns.keys().collect()),
            ("ramp", recipe.ramps.keys().collect()),
            ("value", recipe.values.keys().collect()),
        ];
        for (group, names) in &groups {
            for n in names {
                if !valid_name(n) {
                    return Err(recipe_err(
                        "recipe name",
                        n,
                        "names are letters, digits and _, not starting with a digit",
                    ));
                }
                if FUNCTIONS.iter().any(|(f, _)| f == n) {
                    return Err(recipe_err("recipe name", n, "is a built-in function"));
                }
                if let Some(other) = seen.insert(n.as_str(), group) {
                    return Err(recipe_err("recipe name", n, format!("names both a {other} and a {group}")));
                }
            }
        }
        let mut noises = BTreeMap::new();
        for (name, layer) in &recipe.noises {
            let spec = layer.spec(name, recipe.seed)?;
            // Building the map field checks the cell sizes against the tile and the band.
            let t = TilingSpec { band: layer.band, ..tiling };
            Field::new(&spec, &Addressing::WangMap(t)).map_err(|e| recipe_err("recipe noise", name, e.to_string()))?;
            noises.insert(name.clone(), (spec, layer.band));
        }
        for (name, p) in &recipe.patterns {
            p.check(name, t.tile_size)?;
        }
        let mut ramps = HashMap::new();
        for (name, r) in &recipe.ramps {
            ramps.insert(name.clone(), CompiledRamp::new(name, r)?);
        }
        let mut values = HashMap::new();
        for (name, src) in &recipe.values {
            values.insert(name.clone(), Expr::parse(src).map_err(|e| recipe_err("recipe value", name, e.to_string()))?);
        }
        if let Some(r) = recipe.range {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
                return Err(Error::invalid(
                    "recipe range",
                    format!("{r:?}"),
                    "accepted: [min, max], finite, min <= max",
                ));
            }
        }
        let output = Expr::parse(&recipe.output)?;
        let mut c = Composer {
            recipe: recipe.clone(),
            tiling,
            noises,
            ramps,
            values,
            output,
            channels: 1,
            types: RefCell::new(HashMap::new()),
        };
        let mut stack = Vec::new();
        for name in recipe.values.keys() {
            c.ty_of_name(name, &mut stack)?;
        }
        let out = c.output.clone();
        c.channels = match c.ty(&out, &mut stack)? {
            Ty::Scalar => 1,
            Ty::Color => 3,
        };
        Ok(c)
    }

    fn ty_of_name(&self, n: &str, stack: &mut Vec<String>) -> Result<Ty> {
        if self.noises.contains_key(n) || self.recipe.patterns.contains_key(n) {
            return Ok(Ty::Scalar);
        }
        if self.ramps.contains_key(n) {
            return Err(recipe_err("recipe expression", n, "is a ramp: call it with a scalar, e.g. ramp(t)"));
        }
        let e = self
            .values
            .get(n)
            .ok_or_else(|| recipe_err("recipe expression", n, "is not a noise, pattern or value of this recipe"))?;
        if stack.iter().any(|s| s == n) {
            return Err(recipe_err("recipe value", n, format!("depends on itself ({} -> {n})", stack.join(" -> "))));
        }
        if let Some(&t) = self.types.borrow().get(n) {
            return Ok(t);
        }
        if stack.len() >= MAX_VALUE_NESTING {
            return Err(recipe_err(
                "recipe value",
                n,
                format!(
                    "is reached through more than {MAX_VALUE_NESTING} values, one inside the other ({} -> {n})",
                    stack.join(" -> ")
                ),
            ));
        }
        stack.push(n.to_string());
        let t = self.ty(e, stack);
        stack.pop();
        if let Ok(t) = t {
            self.types.borrow_mut().insert(n.to_string(), t);
        }
        t
    }

    fn ty(&self, e: &Expr, stack: &mut Vec<String>) -> Result<Ty> {
        let join = |a: Ty, b: Ty| if a == Ty::Color || b == Ty::Color { Ty::Color } else { Ty::Scalar };
        Ok(match e {
            Expr::Num(_) => Ty::Scalar,
            Expr::Color(_) => Ty::Color,
            Expr::Name(n) => self.ty_of_name(n, stack)?,
            Expr::Neg(a) => self.ty(a, stack)?,
            Expr::Bin(_, a, b) => join(self.ty(a, stack)?, self.ty(b, stack)?),
            Expr::Call(f, args) => {
                let tys = args.iter().map(|a| self.ty(a, stack)).collect::<Result<Vec<_>>>()?;
                let arity = |n: usize| -> Result<()> {
                    if args.len() != n {
                        return Err(recipe_err(
                            "recipe expression",
                            f,
                            format!("takes {n} argument(s), not {}", args.len()),
                        ));
                    }
                    Ok(())
                };
                if self.ramps.contains_key(f) {
                    arity(1)?;
                    if tys[0] != Ty::Scalar {
                        return Err(recipe_err("recipe expression", f, "a ramp maps a scalar, not a color"));
                    }
                    return Ok(Ty::Color);
                }
                let Some(&(_, n)) = FUNCTIONS.iter().find(|(name, _)| name == f) else {
                    return Err(recipe_err(
                        "recipe expression",
                        f,
                        format!(
                            "is not a function: built-ins are {}, plus the recipe's ramps",
                            FUNCTIONS.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
                        ),
                    ));
                };
                arity(n)?;
                match f.as_str() {
                    "rgb" => {
                        if tys.iter().any(|&t| t != Ty::Scalar) {
                            return Err(recipe_err("recipe expression", f, "takes three scalars"));
                        }
                        Ty::Color
                    }
                    "luma" => {
                        if tys[0] != Ty::Color {
                            return Err(recipe_err("recipe expression", f, "takes a color"));
                        }
                        Ty::Scalar
                    }
                    _ => tys.into_iter().fold(Ty::Scalar, join),
                }
            }
        })
    }

    /// The recipe as written.
    pub fn recipe(&self) -> &Recipe {
        &self.recipe
    }
    /// The recipe's tile set (band: each noise's own).
    pub fn tiling(&self) -> TilingSpec {
        self.tiling
    }
    /// 1 for a scalar result, 3 for a color.
    pub fn channels(&self) -> usize {
        self.channels
    }
    /// The noises with their specs and bands, by name.
    pub fn noise_specs(&self) -> impl Iterator<Item = (&String, &NoiseSpec, Option<u32>)> {
        self.noises.iter().map(|(n, (s, b))| (n, s, *b))
    }
    /// The range a PNG of the result stores.
    pub fn range(&self) -> (f64, f64) {
        self.recipe.range.map_or((0.0, 1.0), |r| (r[0], r[1]))
    }
    /// The greatest common divisor of the noises' cell sizes (the tile size without noises):
    /// a lattice every layer's cells align to.
    pub fn common_cell(&self) -> u32 {
        fn gcd(a: u32, b: u32) -> u32 {
            if b == 0 {
                a
            } else {
                gcd(b, a % b)
            }
        }
        match self.noises.values().map(|(s, _)| s.cell_size).fold(0, gcd) {
            0 => self.tiling.tile_size,
            g => g,
        }
    }

    /// Bytes evaluating the recipe over `pixels` pixels and encoding the result need at most:
    /// every noise, pattern and value evaluated stays cached (one or three f32 planes each),
    /// plus the temporaries of the deepest moment of the expressions, plus the result and the
    /// encoder's copy of it.
    pub fn estimate_bytes(&self, pixels: u64) -> u64 {
        let mut cached = self.noises.len() + self.recipe.patterns.len();
        let mut tmp = 0;
        for (name, e) in &self.values {
            cached += self.planes_of_name(name);
            tmp = tmp.max(self.peak_planes(e));
        }
        tmp = tmp.max(self.peak_planes(&self.output));
        // The result is gathered while the output value is alive; then encoded alone. One plane
        // more for the allocator's slack (fresh buffers are aligned to huge pages).
        let planes = (cached + tmp + 2 * self.channels + 1) as u64;
        planes.saturating_mul(4).saturating_mul(pixels)
    }

    /// Planes (one per channel) of a name's value.
    fn planes_of_name(&self, n: &str) -> usize {
        match self.values.get(n) {
            Some(e) => self.planes(e),
            None => 1,
        }
    }

    /// Planes of an expression's value (3 for a color; constants count as full planes).
    fn planes(&self, e: &Expr) -> usize {
        match self.ty(e, &mut Vec::new()) {
            Ok(Ty::Color) => 3,
            _ => 1,
        }
    }

    /// Most planes alive at once while `e` is evaluated, its result included. A name is a
    /// clone of its cached value; its own evaluation is counted with the values.
    fn peak_planes(&self, e: &Expr) -> usize {
        let own = self.planes(e);
        match e {
            Expr::Num(_) | Expr::Color(_) | Expr::Name(_) => own,
            Expr::Neg(a) => self.peak_planes(a) + own,
            Expr::Bin(_, a, b) => {
                let pa = self.planes(a);
                self.peak_planes(a).max(pa + self.peak_planes(b)).max(pa + self.planes(b) + own)
            }
            Expr::Call(_, args) => {
                let mut held = 0;
                let mut peak = 0;
                for a in args {
                    peak = peak.max(held + self.peak_planes(a));
                    held += self.planes(a);
                }
                peak.max(held + own)
            }
        }
    }

    /// Evaluate the recipe over a target.
    pub fn evaluate(&self, target: Target<'_>) -> Result<Composed> {
        let (x0, y0, w, h) = match target {
            Target::Map => {
                let s = self.tiling.map_side() as usize;
                (0, 0, s, s)
            }
            Target::Plane { x0, y0, width, height, .. } | Target::Unbounded { x0, y0, width, height } => {
                (x0, y0, width, height)
            }
        };
        let mut ev = Eval { c: self, target, x0, y0, w, h, memo: HashMap::new() };
        let v = ev.eval(&self.output)?;
        let n = w * h;
        let mut data = Vec::with_capacity(n * self.channels);
        for i in 0..n {
            for c in 0..self.channels {
                data.push(v.get(i, c));
            }
        }
        Ok(Composed { width: w, height: h, channels: self.channels, data })
    }
}

struct Eval<'a> {
    c: &'a Composer,
    target: Target<'a>,
    x0: i64,
    y0: i64,
    w: usize,
    h: usize,
    memo: HashMap<String, Val>,
}

impl Eval<'_> {
    fn name(&mut self, n: &str) -> Result<Val> {
        if let Some(v) = self.memo.get(n) {
            return Ok(v.clone());
        }
        let v = if let Some((spec, band)) = self.c.noises.get(n) {
            let t = TilingSpec { band: *band, ..self.c.tiling };
            let addressing = match self.target {
                Target::Map => Addressing::WangMap(t),
                Target::Plane { mapping, .. } => Addressing::WangPlane(t, mapping.clone()),
                Target::Unbounded { .. } => Addressing::Unbounded,
            };
            let field = Field::new(spec, &addressing)?;
            let d = render_region(&field, self.x0, self.y0, self.w, self.h, RenderPath::Optimized, None);
            Val { n: self.w * self.h, ch: 1, d }
        } else if let Some(p) = self.c.recipe.patterns.get(n) {
            let mut d = Vec::with_capacity(self.w * self.h);
            for y in 0..self.h as i64 {
                for x in 0..self.w as i64 {
                    d.push(p.value(self.x0 + x, self.y0 + y));
                }
            }
            Val { n: self.w * self.h, ch: 1, d }
        } else {
            let e = self.c.values[n].clone();
            self.eval(&e)?
        };
        self.memo.insert(n.to_string(), v.clone());
        Ok(v)
    }

    fn eval(&mut self, e: &Expr) -> Result<Val> {
        Ok(match e {
            Expr::Num(v) => Val::constant(&[*v]),
            Expr::Color(c) => Val::constant(c),
            Expr::Name(n) => self.name(n)?,
            Expr::Neg(a) => self.eval(a)?.map(|v| -v),
            Expr::Bin(op, a, b) => {
                let (a, b) = (self.eval(a)?, self.eval(b)?);
                match op {
                    BinOp::Add => Val::zip(&[&a, &b], |x| x[0] + x[1]),
                    BinOp::Sub => Val::zip(&[&a, &b], |x| x[0] - x[1]),
                    BinOp::Mul => Val::zip(&[&a, &b], |x| x[0] * x[1]),
                    BinOp::Div => Val::zip(&[&a, &b], |x| x[0] / x[1]),
                }
            }
            Expr::Call(f, args) => {
                let vals = args.iter().map(|a| self.eval(a)).collect::<Result<Vec<_>>>()?;
                let v: Vec<&Val> = vals.iter().collect();
                if let Some(r) = self.c.ramps.get(f) {
                    let s = v[0];
                    let mut d = Vec::with_capacity(s.n * 3);
                    for i in 0..s.n {
                        d.extend_from_slice(&r.apply(s.get(i, 0)));
                    }
                    return Ok(Val { n: s.n, ch: 3, d });
                }
                match f.as_str() {
                    "sin" => v[0].map(f32::sin),
                    "cos" => v[0].map(f32::cos),
                    "abs" => v[0].map(f32::abs),
                    "sqrt" => v[0].map(|x| x.max(0.0).sqrt()),
                    "floor" => v[0].map(f32::floor),
                    "fract" => v[0].map(|x| x - x.floor()),
                    "min" => Val::zip(&v, |x| x[0].min(x[1])),
                    "max" => Val::zip(&v, |x| x[0].max(x[1])),
                    "pow" => Val::zip(&v, |x| x[0].max(0.0).powf(x[1])),
                    "clamp" => Val::zip(&v, |x| x[0].max(x[1]).min(x[2])),
                    "mix" => Val::zip(&v, |x| x[0] + (x[1] - x[0]) * x[2]),
                    "smoothstep" => Val::zip(&v, |x| smoothstep(x[0], x[1], x[2])),
                    "rgb" => {
                        let n = v.iter().map(|a| a.n).max().unwrap_or(1);
                        let mut d = Vec::with_capacity(n * 3);
                        for i in 0..n {
                            d.extend([v[0].get(i, 0), v[1].get(i, 0), v[2].get(i, 0)]);
                        }
                        Val { n, ch: 3, d }
                    }
                    "luma" => {
                        let a = v[0];
                        let d = (0..a.n)
                            .map(|i| 0.2126 * a.get(i, 0) + 0.7152 * a.get(i, 1) + 0.0722 * a.get(i, 2))
                            .collect();
                        Val { n: a.n, ch: 1, d }
                    }
                    _ => unreachable!("checked by Composer::new"),
                }
            }
        })
    }
}
