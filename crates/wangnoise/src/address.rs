//! Addressing: the function from a lattice point or grid cell `(i, j)` to the integer *key* its
//! random content is hashed from. Boundary handling is nothing but this function; noise
//! functions are written once, generic over it (docs/design.md, "The key scheme").
//!
//! # Wang keys
//! Along each axis an index is either in the *zone* of an edge line (within the band) or
//! *inner*. With `c` cells (or lattice steps) per tile and local index `l = i mod c`:
//! lattice noise with band `r` puts `l <= r` in the zone of the tile's own west/north edge line
//! and `l >= c - r` in the zone of the next one (offset `d` from the line in `-r..=r`); cell
//! noise with band `r >= 1` puts `l < r` and `l >= c - r` there (`d` in `-r..r`). Then:
//!
//! | x \ y | zone (offset dy) | inner (local jt) |
//! |---|---|---|
//! | zone (dx) | corner: `(dx mod c, dy mod c)` | vertical edge of color k: `(dx mod c, k*c + jt)` |
//! | inner (it) | horizontal edge of color k: `(k*c + it, dy mod c)` | inner: `(col*c + it, row*c + jt)` |
//!
//! `(col, row)` is the map position of the tile whose colors the plane gives here, so inner
//! points of the plane share keys with the same positions in the map. Edge groups live at local
//! coordinates inner points never use, so no two groups share a key; every key lies in
//! `[0, K^2 c)^2`. For lattice noise with band 0 this is exactly the paper's `T_PerlinW` with
//! all offsets 0 and `o_h = o_v = c`.

use crate::error::{Error, Result};
use crate::hash::Divisor;
use crate::tiling::{CornerLayout, CornerTile, TileMapping, WeiLayout};
use std::sync::Arc;

/// How far a noise reaches from a lattice point or cell, which decides the band it needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reach {
    /// Values are interpolated from lattice points; values on an edge line depend on lattice
    /// points up to `rows` lines away from it (Perlin: 0; better gradient noise: 1).
    Lattice {
        /// Lattice lines beyond an edge line that its values read.
        rows: u32,
    },
    /// Values in a cell depend on the cells up to `cells` away (Gabor: 1; Worley: its search
    /// radius, 1 to 33 by density, metric and output).
    Cells {
        /// Cells around a cell that its values read.
        cells: u32,
    },
}

impl Reach {
    /// The smallest band (in lattice lines or cells) the Wang rule allows for this reach.
    pub fn min_band(&self) -> u32 {
        match *self {
            Reach::Lattice { rows } => rows,
            Reach::Cells { cells } => cells,
        }
    }
}

/// Addressing of a 2D noise.
pub trait Address2: Sync + Send {
    /// Whether every key is its lattice point or cell itself ([`Unbounded`]): a noise may then
    /// compute keys in place instead of asking for them.
    const IDENTITY: bool = false;
    /// The key of lattice point or cell `(i, j)`.
    fn key(&self, i: i32, j: i32) -> [i32; 2];
    /// Every key lies in `[0, extent)` per axis, when bounded.
    fn key_extent(&self) -> Option<u32>;

    /// Calls `f(a, b, key(i0 + a, j0 + b))` for the `width x height` block of lattice points or
    /// cells, row by row: the same keys as [`Address2::key`], for precomputation on regular grids
    /// (an addressing may classify each column and row once instead of at every point).
    #[inline]
    fn for_each_key(&self, i0: i32, width: usize, j0: i32, height: usize, mut f: impl FnMut(usize, usize, [i32; 2])) {
        for b in 0..height {
            for a in 0..width {
                f(a, b, self.key(i0 + a as i32, j0 + b as i32));
            }
        }
    }

    /// [`Address2::for_each_key`] by runs along the rows: `f(a, b, len, key)` for runs of `len`
    /// points from `(i0 + a, j0 + b)` whose keys are `key` plus `(t, 0)` for `t < len`, so a
    /// caller can fill a run's keys in a loop that vectorizes. Runs of one point unless the
    /// addressing knows longer ones.
    #[inline]
    fn for_each_key_run(
        &self,
        i0: i32,
        width: usize,
        j0: i32,
        height: usize,
        mut f: impl FnMut(usize, usize, usize, [i32; 2]),
    ) {
        self.for_each_key(i0, width, j0, height, |a, b, key| f(a, b, 1, key))
    }

    /// The keys of the lattice points or cells at `offsets` from each point `(i[k], j[k])`
    /// ([`BatchKeys`]); the same keys as [`Address2::key`]. Offsets within the noise's reach.
    fn keys_around(&self, i: &[i32], j: &[i32], offsets: &[[i32; 2]], out: &mut BatchKeys) {
        keys_around_per_point(self, i, j, offsets, out)
    }

    /// Where the addressing has a tile-relative form for these points and offsets (Wang
    /// addressing, see [`TileBatch`]): calls `f` with it and returns true, so that a noise can
    /// compute the keys in its own loop ([`tile_relative_key`]); otherwise returns false.
    fn with_tiles(&self, _i: &[i32], _j: &[i32], _offsets: &[[i32; 2]], _f: impl FnOnce(TileBatch<'_>)) -> bool {
        false
    }
}

/// A batch of points relative to their tiles ([`Address2::with_tiles`]): the key of point `k`
/// at offset `d` is `tile_relative_key(lx[k], ly[k], packed[k], d, band)`.
#[derive(Debug, Clone, Copy)]
pub struct TileBatch<'a> {
    /// Each point's tile-local index along x.
    pub lx: &'a [i32],
    /// Each point's tile-local index along y.
    pub ly: &'a [i32],
    /// Each point's tile context: its W, E, N, S colors (4 bits each), then its map column
    /// and row (8 bits each).
    pub packed: &'a [u32],
    /// `[c, lo, hi]` of the Wang addressing.
    pub band: [i32; 3],
}

/// [`Address2::keys_around`] by [`Address2::key`] at every point and offset.
fn keys_around_per_point<A: Address2 + ?Sized>(a: &A, i: &[i32], j: &[i32], offsets: &[[i32; 2]], out: &mut BatchKeys) {
    let n = i.len();
    out.resize(n * offsets.len());
    for (o, d) in offsets.iter().enumerate() {
        for k in 0..n {
            let key = a.key(i[k].wrapping_add(d[0]), j[k].wrapping_add(d[1]));
            (out.x[o * n + k], out.y[o * n + k]) = (key[0], key[1]);
        }
    }
}

/// The keys around a batch of points: `out.x[o * n + k], out.y[o * n + k]` is the key of
/// `(i[k] + offsets[o][0], j[k] + offsets[o][1])`, `n` points. Structure of arrays, so noises
/// evaluate many points at once in vector registers.
#[derive(Debug, Default, Clone)]
pub struct BatchKeys {
    /// The keys' x components.
    pub x: Vec<i32>,
    /// The keys' y components.
    pub y: Vec<i32>,
}

impl BatchKeys {
    fn resize(&mut self, len: usize) {
        self.x.resize(len, 0);
        self.y.resize(len, 0);
    }
}

/// Addressing of a 3D noise (Wang cubes: [`crate::address3`]).
pub trait Address3: Sync + Send {
    /// The key of lattice point `(i, j, k)`.
    fn key(&self, i: i32, j: i32, k: i32) -> [i32; 3];
    /// Every key lies in `[0, extent)` per axis, when bounded.
    fn key_extent(&self) -> Option<u32>;
}

/// Ordinary noise: the key is the index itself.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unbounded;

impl Address2 for Unbounded {
    const IDENTITY: bool = true;
    #[inline]
    fn key(&self, i: i32, j: i32) -> [i32; 2] {
        [i, j]
    }
    fn key_extent(&self) -> Option<u32> {
        None
    }
    fn keys_around(&self, i: &[i32], j: &[i32], offsets: &[[i32; 2]], out: &mut BatchKeys) {
        let n = i.len();
        out.resize(n * offsets.len());
        for (o, d) in offsets.iter().enumerate() {
            let (x, y) = (&mut out.x[o * n..(o + 1) * n], &mut out.y[o * n..(o + 1) * n]);
            for k in 0..n {
                (x[k], y[k]) = (i[k].wrapping_add(d[0]), j[k].wrapping_add(d[1]));
            }
        }
    }
    /// Each row is one run.
    fn for_each_key_run(
        &self,
        i0: i32,
        width: usize,
        j0: i32,
        height: usize,
        mut f: impl FnMut(usize, usize, usize, [i32; 2]),
    ) {
        for b in 0..height {
            f(0, b, width, [i0, j0 + b as i32]);
        }
    }
}

impl Address3 for Unbounded {
    #[inline]
    fn key(&self, i: i32, j: i32, k: i32) -> [i32; 3] {
        [i, j, k]
    }
    fn key_extent(&self) -> Option<u32> {
        None
    }
}

/// Plain repetition with a period of `n` lattice steps or cells.
#[derive(Debug, Clone, Copy)]
pub struct Periodic {
    n: u32,
    div: Divisor,
}

impl Periodic {
    /// Period `n` lattice steps or cells, 1 to 2^24.
    pub fn new(n: u32) -> Result<Self> {
        if !(1..=1 << 24).contains(&n) {
            return Err(Error::invalid("period", n, "accepted: 1 to 16777216 cells"));
        }
        Ok(Periodic { n, div: Divisor::new(n) })
    }
    /// The period in lattice steps or cells.
    pub fn period(&self) -> u32 {
        self.n
    }
}

impl Address2 for Periodic {
    #[inline]
    fn key(&self, i: i32, j: i32) -> [i32; 2] {
        [self.div.div_rem(i).1, self.div.div_rem(j).1]
    }
    fn key_extent(&self) -> Option<u32> {
        Some(self.n)
    }
}

impl Address3 for Periodic {
    #[inline]
    fn key(&self, i: i32, j: i32, k: i32) -> [i32; 3] {
        [self.div.div_rem(i).1, self.div.div_rem(j).1, self.div.div_rem(k).1]
    }
    fn key_extent(&self) -> Option<u32> {
        Some(self.n)
    }
}

/// Where edge colors come from: the map's own layout, or a tile mapping of the plane.
pub trait EdgeColors: Sync + Send {
    /// Color of the vertical edge line `ex` beside tile row `ty`.
    fn v(&self, ex: i32, ty: i32) -> u32;
    /// Color of the horizontal edge line `ey` above tile column `tx`.
    fn h(&self, tx: i32, ey: i32) -> u32;
    /// Map position of the tile at `(tx, ty)`.
    fn map_tile(&self, tx: i32, ty: i32) -> (u32, u32);
    /// The edge-tile layout of `K` colors (its color count and map side).
    fn layout(&self) -> WeiLayout;
    /// Tile columns of the map: `V K^2` with `V` tile variants side by side (inner keys run
    /// over them; edges and corners do not depend on the variant).
    fn map_columns(&self) -> u32 {
        self.layout().side()
    }
    /// Color of the tile vertex `(ex, ey)` with corner tiles; 0 with edge tiles, whose corners
    /// are all alike.
    #[inline]
    fn corner(&self, _ex: i32, _ey: i32) -> u32 {
        0
    }
    /// Whether the tiles are corner tiles ([`crate::tiling::corner`]): then an edge's "color"
    /// is the pair of its corner colors, `a K + b`, in `0..K^2`.
    fn corner_tiles(&self) -> bool {
        false
    }

    /// Everything keys near tile `(tx, ty)` need: `[W, E, N, S, map column, map row]`.
    fn tile_context(&self, tx: i32, ty: i32) -> [i32; 6] {
        let (col, row) = self.map_tile(tx, ty);
        [self.v(tx, ty), self.v(tx.wrapping_add(1), ty), self.h(tx, ty), self.h(tx, ty.wrapping_add(1)), col, row]
            .map(|c| c as i32)
    }
}

/// The Wang map itself: tile `(tx, ty)` of the map is the tile at map position
/// `(tx mod K^2, ty mod K^2)`.
#[derive(Debug, Clone)]
pub struct MapColors {
    layout: WeiLayout,
    /// First color of each pair, by Wei index: W of a column, N of a row.
    first: Vec<u32>,
    /// Division by the map's side in tiles.
    side: Divisor,
    /// With corner tiles, their layout (then `first` is unused).
    corners: Option<Arc<CornerLayout>>,
    /// Tile variants `V`, and division by the map's `V K^2` tile columns.
    variants: u32,
    columns: Divisor,
}

impl MapColors {
    /// The map of the complete edge tile set in Wei's layout.
    pub fn new(layout: WeiLayout) -> Self {
        let first = (0..layout.side()).map(|p| layout.pair_at(p).0).collect();
        let side = Divisor::new(layout.side());
        MapColors { layout, first, side, corners: None, variants: 1, columns: side }
    }

    /// The map of `variants` copies of the tile set side by side along x (tile column `tx`
    /// holds variant `tx / K^2`).
    pub fn with_variants(self, variants: u32) -> Result<Self> {
        crate::tiling::check_variants(variants)?;
        Ok(MapColors { variants, columns: Divisor::new(variants * self.layout.side()), ..self })
    }

    /// The map of the complete corner tile set in `corners`' layout.
    pub fn corner_tiles(corners: CornerLayout) -> Result<Self> {
        let layout = WeiLayout::new(corners.colors())?;
        Ok(MapColors { corners: Some(Arc::new(corners)), ..MapColors::new(layout) })
    }

    #[inline]
    fn wrap(&self, t: i32) -> u32 {
        self.side.div_rem(t).1 as u32
    }
}

impl EdgeColors for MapColors {
    #[inline]
    fn v(&self, ex: i32, ty: i32) -> u32 {
        match &self.corners {
            None => self.first[self.wrap(ex) as usize],
            Some(l) => l.vertex(ex, ty) * l.colors() + l.vertex(ex, ty.wrapping_add(1)),
        }
    }
    #[inline]
    fn h(&self, tx: i32, ey: i32) -> u32 {
        match &self.corners {
            None => self.first[self.wrap(ey) as usize],
            Some(l) => l.vertex(tx, ey) * l.colors() + l.vertex(tx.wrapping_add(1), ey),
        }
    }
    #[inline]
    fn corner(&self, ex: i32, ey: i32) -> u32 {
        self.corners.as_ref().map_or(0, |l| l.vertex(ex, ey))
    }
    fn corner_tiles(&self) -> bool {
        self.corners.is_some()
    }
    #[inline]
    fn map_tile(&self, tx: i32, ty: i32) -> (u32, u32) {
        (self.columns.div_rem(tx).1 as u32, self.wrap(ty))
    }
    fn layout(&self) -> WeiLayout {
        self.layout
    }
    fn map_columns(&self) -> u32 {
        self.variants * self.layout.side()
    }
}

/// The infinite plane, colored by a tile mapping.
#[derive(Debug, Clone)]
pub struct PlaneColors {
    layout: WeiLayout,
    mapping: TileMapping,
    /// With corner tiles, their layout: vertex `(x, y)` then takes the color the mapping
    /// gives the vertical edge line `x` beside tile row `y`.
    corners: Option<Arc<CornerLayout>>,
    /// Tile variants `V`: the mapping's variant of a tile picks its copy in the map.
    variants: u32,
}

impl PlaneColors {
    /// The plane of edge tiles laid by `mapping`.
    pub fn new(mapping: TileMapping) -> Self {
        let layout = WeiLayout::new(mapping.colors()).expect("mapping has a valid color count");
        PlaneColors { layout, mapping, corners: None, variants: 1 }
    }

    /// The plane laid from a map of `variants` copies of the tile set.
    pub fn with_variants(self, variants: u32) -> Result<Self> {
        crate::tiling::check_variants(variants)?;
        Ok(PlaneColors { variants, ..self })
    }

    /// Map column of variant `variant`'s copy of the tile at copy column `col`.
    #[inline]
    fn in_copy(&self, tx: i32, ty: i32, col: u32) -> u32 {
        self.mapping.variant(tx, ty, self.variants) * self.layout.side() + col
    }

    /// The plane of corner tiles laid by `mapping`'s hash of each tile vertex.
    pub fn corner_tiles(mapping: TileMapping, corners: CornerLayout) -> Result<Self> {
        if corners.colors() != mapping.colors() {
            return Err(Error::invalid(
                "corner color count",
                corners.colors(),
                format!("the tile mapping has {} colors", mapping.colors()),
            ));
        }
        Ok(PlaneColors { corners: Some(Arc::new(corners)), ..PlaneColors::new(mapping) })
    }

    /// The corner tile laid at `(tx, ty)`.
    #[inline]
    pub fn corner_tile(&self, tx: i32, ty: i32) -> CornerTile {
        crate::tiling::Placement::corner_tile(&self.mapping, tx, ty)
    }
    /// The tile mapping that lays the plane.
    pub fn mapping(&self) -> &TileMapping {
        &self.mapping
    }
}

impl EdgeColors for PlaneColors {
    #[inline]
    fn v(&self, ex: i32, ty: i32) -> u32 {
        match &self.corners {
            None => self.mapping.v(ex, ty),
            Some(_) => self.mapping.v(ex, ty) * self.layout.colors() + self.mapping.v(ex, ty.wrapping_add(1)),
        }
    }
    #[inline]
    fn h(&self, tx: i32, ey: i32) -> u32 {
        match &self.corners {
            None => self.mapping.h(tx, ey),
            Some(_) => self.mapping.v(tx, ey) * self.layout.colors() + self.mapping.v(tx.wrapping_add(1), ey),
        }
    }
    #[inline]
    fn map_tile(&self, tx: i32, ty: i32) -> (u32, u32) {
        let (col, row) = match &self.corners {
            None => self.layout.position(self.mapping.tile(tx, ty)),
            Some(l) => l.position(self.corner_tile(tx, ty)),
        };
        (self.in_copy(tx, ty, col), row)
    }
    fn layout(&self) -> WeiLayout {
        self.layout
    }
    fn map_columns(&self) -> u32 {
        self.variants * self.layout.side()
    }
    #[inline]
    fn corner(&self, ex: i32, ey: i32) -> u32 {
        if self.corners.is_some() {
            self.mapping.v(ex, ey)
        } else {
            0
        }
    }
    fn corner_tiles(&self) -> bool {
        self.corners.is_some()
    }
    fn tile_context(&self, tx: i32, ty: i32) -> [i32; 6] {
        if self.corners.is_some() {
            let (col, row) = self.map_tile(tx, ty);
            let (x1, y1) = (tx.wrapping_add(1), ty.wrapping_add(1));
            return [self.v(tx, ty), self.v(x1, ty), self.h(tx, ty), self.h(tx, y1), col, row].map(|c| c as i32);
        }
        let t = self.mapping.tile(tx, ty);
        let (col, row) = self.layout.position(t);
        [t.w, t.e, t.n, t.s, self.in_copy(tx, ty, col), row].map(|c| c as i32)
    }
}

/// Where an index lies along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AxisPos {
    /// In the zone of edge line `line`, `d` steps from it.
    Zone { line: i32, d: i32 },
    /// Inside tile `tile`, at local index `l`.
    Inner { tile: i32, l: i32 },
}

/// Wang addressing: the map when `C = MapColors`, the plane when `C = PlaneColors`.
#[derive(Debug, Clone)]
pub struct Wang<C> {
    c: i32,
    /// Local indices `< lo` are in the zone of the tile's own (west/north) edge line.
    lo: i32,
    /// Local indices `>= c - hi` are in the zone of the next edge line.
    hi: i32,
    band: u32,
    colors: C,
    /// Division by `c`.
    div: Divisor,
    /// Names these (immutable) colors for the per-thread tile cache of `keys_around`, which
    /// then lives across calls; clones share it.
    cache_id: u64,
}

/// The next [`Wang::cache_id`].
static NEXT_CACHE_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// Wang addressing of the map itself.
pub type WangMap = Wang<MapColors>;
/// Wang addressing of the infinite plane.
pub type WangPlane = Wang<PlaneColors>;

impl<C: EdgeColors> Wang<C> {
    /// The key zones' widths in cells: local indices `< lo` take their key from the tile's own
    /// (west/north) edge line, those `>= cells_per_tile - hi` from the next one.
    pub fn zone_bounds(&self) -> (u32, u32) {
        (self.lo as u32, self.hi as u32)
    }

    /// `cells_per_tile` lattice steps or cells per tile side; `band` as in the module docs.
    pub fn new(colors: C, cells_per_tile: u32, band: u32, reach: Reach) -> Result<Self> {
        let c = cells_per_tile;
        if c == 0 || c > 1 << 20 {
            return Err(Error::invalid("cells per tile", c, "accepted: 1 to 1048576 (tile size / cell size)"));
        }
        let need = reach.min_band();
        if band < need {
            return Err(Error::invalid(
                "band",
                band,
                format!("this noise reaches {need} cell(s) across a tile edge, so the band must be at least {need}"),
            ));
        }
        let (lo, hi, width) = match reach {
            Reach::Lattice { .. } => (band + 1, band, 2 * band + 1),
            Reach::Cells { .. } => (band, band, 2 * band),
        };
        if width > c && band == need {
            // The noise's own reach does not fit, whatever the band: say what would.
            return Err(Error::invalid(
                "cells per tile",
                c,
                format!(
                    "this noise reaches {need} cell(s) across a tile edge (its smallest band), so a tile must hold \
                     at least {width} cells (tile size / cell size); use a larger tile or a smaller cell size \
                     (Worley: more points per cell reach less, docs/noises.md)"
                ),
            ));
        }
        if width > c {
            return Err(Error::invalid(
                "band",
                band,
                format!(
                    "the bands of opposite edges would overlap: a tile of {c} cells fits a band of at most {}",
                    match reach {
                        Reach::Lattice { .. } => (c - 1) / 2,
                        Reach::Cells { .. } => c / 2,
                    }
                ),
            ));
        }
        let extent = colors.map_columns() as u64 * c as u64;
        if extent > i32::MAX as u64 {
            return Err(Error::invalid("cells per tile", c, "accepted: V K^2 * cells per tile below 2^31"));
        }
        let cache_id = NEXT_CACHE_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Ok(Wang { c: c as i32, lo: lo as i32, hi: hi as i32, band, colors, div: Divisor::new(c), cache_id })
    }

    /// Lattice steps or cells per tile side.
    pub fn cells_per_tile(&self) -> u32 {
        self.c as u32
    }
    /// The band in lattice lines or cells.
    pub fn band(&self) -> u32 {
        self.band
    }
    /// Where the edge colors come from.
    pub fn colors(&self) -> &C {
        &self.colors
    }

    #[inline(always)]
    fn axis(&self, i: i32) -> AxisPos {
        let (tile, l) = self.div.div_rem(i);
        self.classify(tile, l)
    }

    /// [`Wang::axis`] of `i0, i0 + 1, ...`, `n` of them, stepping through the tiles instead of
    /// dividing each.
    fn axes(&self, i0: i32, n: usize) -> Vec<AxisPos> {
        let (mut tile, mut l) = self.div.div_rem(i0);
        (0..n)
            .map(|_| {
                let a = self.classify(tile, l);
                l += 1;
                if l == self.c {
                    (tile, l) = (tile + 1, 0);
                }
                a
            })
            .collect()
    }

    /// The class of local index `l` of tile `tile` ([`Wang::axis`]).
    #[inline(always)]
    fn classify(&self, tile: i32, l: i32) -> AxisPos {
        if l < self.lo {
            AxisPos::Zone { line: tile, d: l }
        } else if l >= self.c - self.hi {
            AxisPos::Zone { line: tile + 1, d: l - self.c }
        } else {
            AxisPos::Inner { tile, l }
        }
    }
}

/// Edge colors and tile positions, looked up through `C` (the per-point path) or through a
/// [`ColorMemo`] of the last answers (blocks of points, where neighbours share tiles).
trait Colors {
    fn v(&mut self, ex: i32, ty: i32) -> u32;
    fn h(&mut self, tx: i32, ey: i32) -> u32;
    fn map_tile(&mut self, tx: i32, ty: i32) -> (u32, u32);
    fn corner(&mut self, ex: i32, ey: i32) -> u32;
}

struct Direct<'a, C>(&'a C);

impl<C: EdgeColors> Colors for Direct<'_, C> {
    #[inline]
    fn v(&mut self, ex: i32, ty: i32) -> u32 {
        self.0.v(ex, ty)
    }
    #[inline]
    fn h(&mut self, tx: i32, ey: i32) -> u32 {
        self.0.h(tx, ey)
    }
    #[inline]
    fn map_tile(&mut self, tx: i32, ty: i32) -> (u32, u32) {
        self.0.map_tile(tx, ty)
    }
    #[inline]
    fn corner(&mut self, ex: i32, ey: i32) -> u32 {
        self.0.corner(ex, ey)
    }
}

/// The last answer of each lookup: along a row of lattice points, runs of points share their
/// tile and edge line, so most lookups (hashes or integer divisions) are skipped.
struct ColorMemo<'a, C> {
    colors: &'a C,
    v: Option<((i32, i32), u32)>,
    h: Option<((i32, i32), u32)>,
    tile: Option<((i32, i32), (u32, u32))>,
}

#[inline]
fn memo<K: PartialEq + Copy, V: Copy>(slot: &mut Option<(K, V)>, key: K, f: impl FnOnce() -> V) -> V {
    match *slot {
        Some((k, v)) if k == key => v,
        _ => {
            let v = f();
            *slot = Some((key, v));
            v
        }
    }
}

impl<C: EdgeColors> Colors for ColorMemo<'_, C> {
    #[inline]
    fn v(&mut self, ex: i32, ty: i32) -> u32 {
        let c = self.colors;
        memo(&mut self.v, (ex, ty), || c.v(ex, ty))
    }
    #[inline]
    fn h(&mut self, tx: i32, ey: i32) -> u32 {
        let c = self.colors;
        memo(&mut self.h, (tx, ey), || c.h(tx, ey))
    }
    #[inline]
    fn map_tile(&mut self, tx: i32, ty: i32) -> (u32, u32) {
        let c = self.colors;
        memo(&mut self.tile, (tx, ty), || c.map_tile(tx, ty))
    }
    #[inline]
    fn corner(&mut self, ex: i32, ey: i32) -> u32 {
        self.colors.corner(ex, ey)
    }
}

/// Per-thread buffers of [`Wang::keys_around`]: each point's tile, its local index, and the
/// tile's context packed in one word ([`pack_context`]).
#[derive(Default)]
struct TileScratch {
    tx: Vec<i32>,
    ty: Vec<i32>,
    lx: Vec<i32>,
    ly: Vec<i32>,
    packed: Vec<u32>,
    /// The tiles met so far by the last few addressings (their `cache_id`s): a fractal's
    /// octaves take turns on every batch, each with its own tiles.
    caches: Vec<(u64, TileCache)>,
}

/// Addressings whose tile caches a thread keeps (a fractal sum's octaves, up to 8).
const TILE_CACHES: usize = 8;

/// The tile cache of the addressing `id` among a thread's `caches`: kept from earlier calls, or
/// a new one in place of the longest kept.
fn tile_cache(caches: &mut Vec<(u64, TileCache)>, id: u64) -> &mut TileCache {
    let at = match caches.iter().position(|c| c.0 == id) {
        Some(at) => at,
        None => {
            if caches.len() == TILE_CACHES {
                caches.remove(0);
            }
            caches.push((id, TileCache::new()));
            caches.len() - 1
        }
    };
    &mut caches[at].1
}

impl TileScratch {
    fn resize(&mut self, n: usize) {
        for v in [&mut self.tx, &mut self.ty, &mut self.lx, &mut self.ly] {
            v.resize(n, 0);
        }
        self.packed.resize(n, 0);
    }
}

/// `[W, E, N, S, map column, map row]` in one word: colors below 16 take 4 bits each, map
/// positions below 256 (`K^2`, K <= 16) 8 bits each.
fn pack_context(ctx: [i32; 6]) -> u32 {
    let [w, e, n, s, col, row] = ctx.map(|v| v as u32);
    w | e << 4 | n << 8 | s << 12 | col << 16 | row << 24
}

/// Tile and local index of each point along both axes (`[tx, ty, lx, ly]`), and the least and
/// largest tile along each (`[x0, x1, y0, y1]`; for no points an empty range, `x0 > x1`).
#[inline(always)]
fn split_tiles_kernel(i: &[i32], j: &[i32], c: i32, [tx, ty, lx, ly]: [&mut [i32]; 4], bounds: &mut [i32; 4]) {
    let n = i.len();
    let (j, tx, ty, lx, ly) = (&j[..n], &mut tx[..n], &mut ty[..n], &mut lx[..n], &mut ly[..n]);
    let (mut x0, mut x1, mut y0, mut y1) = (i32::MAX, i32::MIN, i32::MAX, i32::MIN);
    if (c as u32).is_power_of_two() {
        // Floor division by a power of two is an arithmetic shift, its remainder a mask: at
        // the full 32-bit width (the reciprocal below runs in f64, at half of it).
        let (shift, mask) = (c.trailing_zeros(), c - 1);
        for k in 0..n {
            (tx[k], ty[k], lx[k], ly[k]) = (i[k] >> shift, j[k] >> shift, i[k] & mask, j[k] & mask);
            (x0, x1, y0, y1) = (x0.min(tx[k]), x1.max(tx[k]), y0.min(ty[k]), y1.max(ty[k]));
        }
    } else {
        let div = Divisor::new(c as u32);
        for k in 0..n {
            let ((a, la), (b, lb)) = (div.div_rem(i[k]), div.div_rem(j[k]));
            (tx[k], ty[k], lx[k], ly[k]) = (a, b, la, lb);
            (x0, x1, y0, y1) = (x0.min(a), x1.max(a), y0.min(b), y1.max(b));
        }
    }
    *bounds = [x0, x1, y0, y1];
}

crate::multiversion!(fn split_tiles => split_tiles_kernel(
    i: &[i32], j: &[i32], c: i32, tiles: [&mut [i32]; 4], bounds: &mut [i32; 4],
));

/// Keys at offset `d` from points at tile-local indices `(lx, ly)` of tiles with context
/// `packed` ([`pack_context`]); `band = [c, lo, hi]` of the Wang addressing. Branch-free, so it
/// vectorizes across points.
#[inline(always)]
fn tile_relative_keys_kernel(
    lx: &[i32],
    ly: &[i32],
    packed: &[u32],
    d: [i32; 2],
    band: [i32; 3],
    x: &mut [i32],
    y: &mut [i32],
) {
    let n = x.len();
    let (lx, ly, packed, y) = (&lx[..n], &ly[..n], &packed[..n], &mut y[..n]);
    for k in 0..n {
        [x[k], y[k]] = tile_relative_key(lx[k], ly[k], packed[k], d, band);
    }
}

/// The key at offset `d` from the point at tile-local indices `(lx, ly)` of the tile with
/// context `p` ([`TileBatch::packed`]); `band = [c, lo, hi]` of the Wang addressing. Branch-free, so
/// a loop over points vectorizes.
#[inline(always)]
pub fn tile_relative_key(lx: i32, ly: i32, p: u32, d: [i32; 2], band: [i32; 3]) -> [i32; 2] {
    let [c, lo, hi] = band;
    let field = |shift: u32, bits: u32| (p >> shift & ((1 << bits) - 1)) as i32;
    let (w, e, nn, s, col, row) = (field(0, 4), field(4, 4), field(8, 4), field(12, 4), field(16, 8), field(24, 8));
    let (lx, ly) = (lx + d[0], ly + d[1]);
    // Zone of the tile's own edge line, or of the next one (far).
    let (far_x, far_y) = (lx >= c - hi, ly >= c - hi);
    let (zx, zy) = (lx < lo || far_x, ly < lo || far_y);
    let (dx, dy) = (if far_x { lx - c } else { lx }, if far_y { ly - c } else { ly });
    let (mx, my) = (if dx < 0 { dx + c } else { dx }, if dy < 0 { dy + c } else { dy });
    let vcol = if far_x { e } else { w };
    let hcol = if far_y { s } else { nn };
    let x = if zx {
        mx
    } else if zy {
        hcol * c + lx
    } else {
        col * c + lx
    };
    let y = if zy {
        my
    } else if zx {
        vcol * c + ly
    } else {
        row * c + ly
    };
    [x, y]
}

crate::multiversion!(fn tile_relative_keys => tile_relative_keys_kernel(
    lx: &[i32], ly: &[i32], packed: &[u32], d: [i32; 2], band: [i32; 3], x: &mut [i32], y: &mut [i32],
));

/// A direct-mapped cache of [`EdgeColors::tile_context`]: a batch of points touches few tiles.
/// A slot never filled holds a tile that maps to another slot, so no lookup can match it.
struct TileCache {
    tag_x: [i32; 64],
    tag_y: [i32; 64],
    packed: [u32; 64],
    window: TileWindow,
}

/// The contexts of a rectangle of tiles, `w x h` from tile `(x0, y0)`, tile `(x0 + a, y0 + b)`
/// at `packed[a + (b << shift)]` (rows a power of two apart, at most [`WINDOW_TILES`] entries
/// in all; empty, `w = 0`, until a batch fits one).
struct TileWindow {
    x0: i32,
    y0: i32,
    w: i32,
    h: i32,
    shift: u32,
    packed: [u32; WINDOW_TILES],
}

/// The entries of a [`TileWindow`]: two AVX2 registers, so a lookup is two in-register
/// permutes and a select. A batch that leaves the window makes it anew from the cache, one
/// lookup a tile, few enough that this stays cheap when batches alternate between windows.
const WINDOW_TILES: usize = 16;

/// The slot of tile `(tx, ty)` in a [`TileCache`].
#[inline(always)]
fn tile_slot(tx: i32, ty: i32) -> usize {
    (((tx as u32).wrapping_mul(0x9e37_79b1) ^ (ty as u32).wrapping_mul(0x85eb_ca77)) >> 26) as usize
}

impl TileCache {
    fn new() -> Self {
        let (mut tag_x, tag_y) = ([0; 64], [0; 64]);
        for (s, t) in tag_x.iter_mut().enumerate() {
            *t = (0..).find(|&t| tile_slot(t, 0) != s).expect("some tile maps elsewhere");
        }
        let window = TileWindow { x0: 0, y0: 0, w: 0, h: 0, shift: 0, packed: [0; WINDOW_TILES] };
        TileCache { tag_x, tag_y, packed: [0; 64], window }
    }

    /// Every point's packed context from the window of tiles, where the batch's tiles fit in
    /// one (points near each other, the usual case): one lookup a point, with no tag to compare
    /// (the probe of the cache takes 3 gathers and a compare). The window is kept while
    /// batches fall inside it and made anew for one that does not but fits in
    /// [`WINDOW_TILES`]; false (nothing written) for a batch spread wider. `bounds` are the
    /// batch's tiles' (`split_tiles`).
    fn window_contexts<C: EdgeColors>(
        &mut self,
        level: crate::simd::Level,
        [tx, ty]: [&[i32]; 2],
        bounds: [i32; 4],
        packed: &mut [u32],
        colors: &C,
    ) -> bool {
        let [x0, x1, y0, y1] = bounds.map(i64::from);
        let w = &self.window;
        let inside =
            x0 >= w.x0 as i64 && y0 >= w.y0 as i64 && x1 < w.x0 as i64 + w.w as i64 && y1 < w.y0 as i64 + w.h as i64;
        if !inside {
            let (wd, ht) = (x1 - x0 + 1, y1 - y0 + 1);
            if wd > WINDOW_TILES as i64 {
                return false;
            }
            let shift = (wd as u64).next_power_of_two().trailing_zeros();
            if ht << shift > WINDOW_TILES as i64 {
                return false;
            }
            let mut table = [0; WINDOW_TILES];
            for b in 0..ht {
                for a in 0..wd {
                    table[(a + (b << shift)) as usize] = self.get((x0 + a) as i32, (y0 + b) as i32, colors);
                }
            }
            let (x0, y0, w, h) = (x0 as i32, y0 as i32, wd as i32, ht as i32);
            self.window = TileWindow { x0, y0, w, h, shift, packed: table };
        }
        window_lookup(level, &self.window, tx, ty, packed);
        true
    }

    /// [`pack_context`] of tile `(tx, ty)`.
    #[inline]
    fn get<C: EdgeColors>(&mut self, tx: i32, ty: i32, colors: &C) -> u32 {
        let s = tile_slot(tx, ty);
        if (self.tag_x[s], self.tag_y[s]) != (tx, ty) {
            (self.tag_x[s], self.tag_y[s]) = (tx, ty);
            self.packed[s] = pack_context(colors.tile_context(tx, ty));
        }
        self.packed[s]
    }
}

/// `packed[k]` is the context of tile `(tx[k], ty[k])` from window `w`'s table, every tile
/// inside the window (so the mask, which keeps the index in bounds, changes none).
#[inline(always)]
fn window_lookup_kernel(w: &TileWindow, tx: &[i32], ty: &[i32], packed: &mut [u32]) {
    let n = packed.len();
    let (tx, ty) = (&tx[..n], &ty[..n]);
    for k in 0..n {
        let at = tx[k].wrapping_sub(w.x0) + (ty[k].wrapping_sub(w.y0) << w.shift);
        packed[k] = w.packed[at as usize & (WINDOW_TILES - 1)];
    }
}

crate::multiversion!(fn window_lookup_portable => window_lookup_kernel(
    w: &TileWindow, tx: &[i32], ty: &[i32], packed: &mut [u32],
));

/// [`window_lookup_kernel`] at `level`: on AVX2 and AVX-512 the table is two registers and each
/// lookup two `vpermd` and a select by the index's bit 3 (LLVM's form loads lane by lane).
fn window_lookup(level: crate::simd::Level, w: &TileWindow, tx: &[i32], ty: &[i32], packed: &mut [u32]) {
    #[cfg(target_arch = "x86_64")]
    if level >= crate::simd::Level::Avx2 {
        // SAFETY: AVX2 is part of both levels, which never exceed what this CPU has.
        let done = unsafe { window_lookup_avx2(w, tx, ty, packed) };
        return window_lookup_portable(level, w, &tx[done..], &ty[done..], &mut packed[done..]);
    }
    window_lookup_portable(level, w, tx, ty, packed)
}

/// The first multiple of 8 points of [`window_lookup_kernel`] in AVX2; returns how many.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn window_lookup_avx2(w: &TileWindow, tx: &[i32], ty: &[i32], packed: &mut [u32]) -> usize {
    use std::arch::x86_64::*;
    let n = packed.len() / 8 * 8;
    let (tx, ty) = (&tx[..n], &ty[..n]);
    // SAFETY: 8 entries each, and `k + 8 <= n` for every slice below.
    unsafe {
        let (lo, hi) =
            (_mm256_loadu_si256(w.packed.as_ptr().cast()), _mm256_loadu_si256(w.packed[8..].as_ptr().cast()));
        let (x0, y0) = (_mm256_set1_epi32(w.x0), _mm256_set1_epi32(w.y0));
        let count = _mm_cvtsi32_si128(w.shift as i32);
        for k in (0..n).step_by(8) {
            let a = _mm256_sub_epi32(_mm256_loadu_si256(tx.as_ptr().add(k).cast()), x0);
            let b = _mm256_sub_epi32(_mm256_loadu_si256(ty.as_ptr().add(k).cast()), y0);
            let at = _mm256_add_epi32(a, _mm256_sll_epi32(b, count));
            let (l, h) = (_mm256_permutevar8x32_epi32(lo, at), _mm256_permutevar8x32_epi32(hi, at));
            // Bit 3 of the index into the sign bit, which `blendv` selects by.
            let upper = _mm256_castsi256_ps(_mm256_slli_epi32::<28>(at));
            let v = _mm256_blendv_ps(_mm256_castsi256_ps(l), _mm256_castsi256_ps(h), upper);
            _mm256_storeu_si256(packed.as_mut_ptr().add(k).cast(), _mm256_castps_si256(v));
        }
    }
    n
}

/// Every point's packed context from the cache as it is (gathers), and whether all were in it
/// (where one was not, its `packed` is wrong and [`TileCache::get`] must fill it).
#[inline(always)]
fn probe_tiles_kernel(cache: &TileCache, tx: &[i32], ty: &[i32], packed: &mut [u32], all: &mut bool) {
    let n = packed.len();
    let (tx, ty) = (&tx[..n], &ty[..n]);
    let mut hit = true;
    for k in 0..n {
        let s = tile_slot(tx[k], ty[k]) & 63;
        hit &= (cache.tag_x[s] == tx[k]) & (cache.tag_y[s] == ty[k]);
        packed[k] = cache.packed[s];
    }
    *all = hit;
}

crate::multiversion!(fn probe_tiles => probe_tiles_kernel(
    cache: &TileCache, tx: &[i32], ty: &[i32], packed: &mut [u32], all: &mut bool,
));

/// `d.rem_euclid(c)` for a zone offset `d` in `-c..c`, without a division.
#[inline(always)]
fn wrap_offset(d: i32, c: i32) -> i32 {
    debug_assert!(-c <= d && d < c);
    if d < 0 {
        d + c
    } else {
        d
    }
}

impl<C: EdgeColors> Wang<C> {
    /// The key of the point whose axes are classified as `x` and `y` (see [`Wang::axis`]).
    #[inline(always)]
    fn key_of(&self, x: AxisPos, y: AxisPos, colors: &mut impl Colors) -> [i32; 2] {
        let c = self.c;
        match (x, y) {
            // Corner tiles: a corner zone's content depends on its vertex color q (0 for edge
            // tiles, so their keys are as before).
            (AxisPos::Zone { line: ex, d: dx }, AxisPos::Zone { line: ey, d: dy }) => {
                let q = colors.corner(ex, ey) as i32;
                [q * c + wrap_offset(dx, c), wrap_offset(dy, c)]
            }
            (AxisPos::Zone { line, d }, AxisPos::Inner { tile, l }) => {
                let k = colors.v(line, tile) as i32;
                [wrap_offset(d, c), k * c + l]
            }
            (AxisPos::Inner { tile, l }, AxisPos::Zone { line, d }) => {
                let k = colors.h(tile, line) as i32;
                [k * c + l, wrap_offset(d, c)]
            }
            (AxisPos::Inner { tile: tx, l: it }, AxisPos::Inner { tile: ty, l: jt }) => {
                let (col, row) = colors.map_tile(tx, ty);
                [col as i32 * c + it, row as i32 * c + jt]
            }
        }
    }
}

impl<C: EdgeColors> Address2 for Wang<C> {
    #[inline(always)]
    fn key(&self, i: i32, j: i32) -> [i32; 2] {
        self.key_of(self.axis(i), self.axis(j), &mut Direct(&self.colors))
    }

    fn key_extent(&self) -> Option<u32> {
        Some(self.colors.map_columns() * self.c as u32)
    }

    /// Keys relative to each point's tile ([`Address2::with_tiles`]): a few branch-free integer
    /// operations, which vectorize across points; where there is no such form, per point.
    fn keys_around(&self, i: &[i32], j: &[i32], offsets: &[[i32; 2]], out: &mut BatchKeys) {
        let n = i.len();
        out.resize(n * offsets.len());
        let level = crate::simd::level();
        let relative = self.with_tiles(i, j, offsets, |t| {
            for (o, &d) in offsets.iter().enumerate() {
                let (x, y) = (&mut out.x[o * n..(o + 1) * n], &mut out.y[o * n..(o + 1) * n]);
                tile_relative_keys(level, t.lx, t.ly, t.packed, d, t.band, x, y);
            }
        });
        if !relative {
            keys_around_per_point(self, i, j, offsets, out)
        }
    }

    /// Each point's tile is found once, and its edge colors and map position come from a small
    /// cache of tiles. Not for corner tiles (which key corners by their vertex color, which the
    /// packed context lacks), map columns past the packed context's 8 bits (many variants), or
    /// offsets that reach past the band (which no noise asks for).
    fn with_tiles(&self, i: &[i32], j: &[i32], offsets: &[[i32; 2]], f: impl FnOnce(TileBatch<'_>)) -> bool {
        let (lo, hi, c) = (self.lo, self.hi, self.c);
        if self.colors.corner_tiles()
            || self.colors.map_columns() > 256
            || offsets.iter().flatten().any(|&d| d < -hi || d > lo)
        {
            return false;
        }
        let n = i.len();
        thread_local!(static SCRATCH: std::cell::RefCell<TileScratch> = std::cell::RefCell::new(TileScratch::default()));
        SCRATCH.with_borrow_mut(|t| {
            t.resize(n);
            let level = crate::simd::level();
            let mut bounds = [0; 4];
            split_tiles(level, i, j, c, [&mut t.tx, &mut t.ty, &mut t.lx, &mut t.ly], &mut bounds);
            // Batches of points mostly meet the tiles of the batch before: keep the cache.
            let cache = tile_cache(&mut t.caches, self.cache_id);
            if !cache.window_contexts(level, [&t.tx, &t.ty], bounds, &mut t.packed, &self.colors) {
                let mut all = true;
                probe_tiles(level, cache, &t.tx, &t.ty, &mut t.packed, &mut all);
                if !all {
                    for k in 0..n {
                        t.packed[k] = cache.get(t.tx[k], t.ty[k], &self.colors);
                    }
                }
            }
            f(TileBatch { lx: &t.lx, ly: &t.ly, packed: &t.packed, band: [c, lo, hi] });
        });
        true
    }

    /// Classifies each column and each row once (two integer divisions each), not every point;
    /// by runs ([`Address2::for_each_key_run`]).
    fn for_each_key(&self, i0: i32, width: usize, j0: i32, height: usize, mut f: impl FnMut(usize, usize, [i32; 2])) {
        self.for_each_key_run(i0, width, j0, height, |a0, b, len, [kx, ky]| {
            for t in 0..len {
                f(a0 + t, b, [kx + t as i32, ky]);
            }
        })
    }

    /// The columns fall into spans of one class (one side of an edge zone, or one tile's
    /// inside), and within a span every key is the span's first plus the step along the row in
    /// x, the same in y ([`Wang::key_of`]: a zone's offset, wrapped into the tile, steps by one
    /// on each side of its line, and the colors and map position are the span's): so each row
    /// computes one key per span, and the span is a run.
    fn for_each_key_run(
        &self,
        i0: i32,
        width: usize,
        j0: i32,
        height: usize,
        mut f: impl FnMut(usize, usize, usize, [i32; 2]),
    ) {
        let xs = self.axes(i0, width);
        let same_class = |a: AxisPos, b: AxisPos| match (a, b) {
            // A zone's offset wraps from c - 1 to 0 where it crosses the line into the next tile.
            (AxisPos::Zone { line: p, d }, AxisPos::Zone { line: q, d: e }) => p == q && (d < 0) == (e < 0),
            (AxisPos::Inner { tile: p, .. }, AxisPos::Inner { tile: q, .. }) => p == q,
            _ => false,
        };
        let mut spans: Vec<(usize, usize)> = Vec::new();
        for (a, &x) in xs.iter().enumerate() {
            match spans.last_mut() {
                Some(span) if same_class(xs[span.0], x) => span.1 = a + 1,
                _ => spans.push((a, a + 1)),
            }
        }
        let mut colors = ColorMemo { colors: &self.colors, v: None, h: None, tile: None };
        for (b, y) in self.axes(j0, height).into_iter().enumerate() {
            for &(start, end) in &spans {
                f(start, b, end - start, self.key_of(xs[start], y, &mut colors));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tiling::MappingSpec;
    use std::collections::HashMap;

    /// Which group a key belongs to, told from the index itself (independently of `key`).
    fn group<C: EdgeColors>(w: &Wang<C>, i: i32, j: i32) -> String {
        match (w.axis(i), w.axis(j)) {
            (AxisPos::Zone { line: ex, d: dx }, AxisPos::Zone { line: ey, d: dy }) => {
                format!("C{}:{dx},{dy}", w.colors.corner(ex, ey))
            }
            (AxisPos::Zone { line, d }, AxisPos::Inner { tile, l }) => {
                format!("V{}:{d},{l}", w.colors.v(line, tile))
            }
            (AxisPos::Inner { tile, l }, AxisPos::Zone { line, d }) => {
                format!("H{}:{d},{l}", w.colors.h(tile, line))
            }
            (AxisPos::Inner { tile: tx, l: it }, AxisPos::Inner { tile: ty, l: jt }) => {
                let (col, row) = w.colors.map_tile(tx, ty);
                format!("I{col},{row}:{it},{jt}")
            }
        }
    }

    /// Over the whole map lattice, distinct groups get distinct keys, equal groups equal keys,
    /// and every key lies within the extent: for K 2..4, several c and every legal band.
    #[test]
    fn keys_never_collide_between_groups() {
        for k in 2..=4 {
            for c in [1u32, 2, 3, 5, 8, 9] {
                for reach in [Reach::Lattice { rows: 0 }, Reach::Cells { cells: 1 }] {
                    for band in 0..=c / 2 {
                        let layout = WeiLayout::new(k).unwrap();
                        let Ok(w) = Wang::new(MapColors::new(layout), c, band, reach) else {
                            continue;
                        };
                        let n = (k * k * c) as i32;
                        let ext = w.key_extent().unwrap() as i32;
                        let mut by_key: HashMap<[i32; 2], String> = HashMap::new();
                        for j in 0..=n {
                            for i in 0..=n {
                                let key = w.key(i, j);
                                assert!(key.iter().all(|&q| (0..ext).contains(&q)), "key {key:?} outside extent {ext}");
                                let g = group(&w, i, j);
                                if let Some(prev) = by_key.insert(key, g.clone()) {
                                    assert_eq!(prev, g, "K={k} c={c} band={band} {reach:?}: key {key:?} shared");
                                }
                            }
                        }
                        // Every group maps to a single key (the inverse direction).
                        let mut by_group: HashMap<String, [i32; 2]> = HashMap::new();
                        for (key, g) in by_key {
                            assert!(by_group.insert(g, key).is_none());
                        }
                    }
                }
            }
        }
    }

    /// Corner tiles: the same for the corner tile map (K = 2, 3), whose corner zones differ by
    /// their vertex color and whose edges are keyed by the pair of their corners.
    #[test]
    fn corner_tile_keys_never_collide_between_groups() {
        for k in [2, 3] {
            for c in [2u32, 3, 5, 8] {
                for reach in [Reach::Lattice { rows: 0 }, Reach::Cells { cells: 1 }] {
                    for band in 0..=c / 2 {
                        let colors = MapColors::corner_tiles(CornerLayout::new(k).unwrap()).unwrap();
                        let Ok(w) = Wang::new(colors, c, band, reach) else { continue };
                        let n = (k * k * c) as i32;
                        let ext = w.key_extent().unwrap() as i32;
                        let mut by_key: HashMap<[i32; 2], String> = HashMap::new();
                        let mut groups = std::collections::HashSet::new();
                        for j in 0..=n {
                            for i in 0..=n {
                                let key = w.key(i, j);
                                assert!(key.iter().all(|&q| (0..ext).contains(&q)), "key {key:?} outside extent {ext}");
                                let g = group(&w, i, j);
                                groups.insert(g.clone());
                                if let Some(prev) = by_key.insert(key, g.clone()) {
                                    assert_eq!(prev, g, "K={k} c={c} band={band} {reach:?}: key {key:?} shared");
                                }
                            }
                        }
                        assert_eq!(groups.len(), by_key.len(), "one key a group");
                    }
                }
            }
        }
    }

    /// Corner tiles on the plane: every point of a tile, out to its band, has the key of the
    /// same point of the map tile with the same corners (invariant 1's addressing side), and the
    /// batch path agrees; with a mutation (the plane's tile read at the wrong map position) the
    /// check fails.
    #[test]
    fn corner_plane_keys_are_the_map_keys() {
        for k in [2, 3] {
            for (c, band, reach) in [
                (4u32, 0, Reach::Lattice { rows: 0 }),
                (6, 1, Reach::Lattice { rows: 1 }),
                (5, 2, Reach::Cells { cells: 1 }),
            ] {
                let mapping = TileMapping::new(&MappingSpec::Pcg, k, 11).unwrap();
                let plane = PlaneColors::corner_tiles(mapping, CornerLayout::new(k).unwrap()).unwrap();
                let plane = Wang::new(plane, c, band, reach).unwrap();
                let map =
                    Wang::new(MapColors::corner_tiles(CornerLayout::new(k).unwrap()).unwrap(), c, band, reach).unwrap();
                let (c, r) = (c as i32, band as i32);
                let last = match reach {
                    Reach::Lattice { .. } => c + r,
                    Reach::Cells { .. } => c + r - 1,
                };
                let mut wrong = 0;
                for (tx, ty) in [(0, 0), (-3, 7), (1000, -999), (5, 5)] {
                    let t = plane.colors().corner_tile(tx, ty);
                    let (col, row) = map.colors().corners.as_ref().unwrap().position(t);
                    let (col, row) = (col as i32, row as i32);
                    for jt in -r..=last {
                        for it in -r..=last {
                            let p = plane.key(tx * c + it, ty * c + jt);
                            assert_eq!(p, map.key(col * c + it, row * c + jt), "K={k} tile ({tx},{ty}) at ({it},{jt})");
                            wrong += (p != map.key((col + 1) * c + it, row * c + jt)) as u32;
                        }
                    }
                }
                assert!(wrong > 0, "the mutation must be seen");
                let pts: Vec<i32> = (-40..40).collect();
                let mut got = BatchKeys::default();
                plane.keys_around(&pts, &pts.iter().map(|v| v * 3).collect::<Vec<_>>(), &[[0, 0], [1, 1]], &mut got);
                for (o, d) in [[0, 0], [1, 1]].iter().enumerate() {
                    for (p, &i) in pts.iter().enumerate() {
                        assert_eq!([got.x[o * 80 + p], got.y[o * 80 + p]], plane.key(i + d[0], 3 * i + d[1]));
                    }
                }
            }
        }
    }

    #[test]
    fn for_each_key_gives_the_keys_of_key() {
        let m = TileMapping::new(&MappingSpec::Pcg, 3, 4).unwrap();
        let plane = Wang::new(PlaneColors::new(m), 6, 1, Reach::Cells { cells: 1 }).unwrap();
        let map = Wang::new(MapColors::new(WeiLayout::new(2).unwrap()), 5, 0, Reach::Lattice { rows: 0 }).unwrap();
        let check = |a: &dyn Fn(i32, i32) -> [i32; 2], block: &dyn Fn(&mut dyn FnMut(usize, usize, [i32; 2]))| {
            let mut n = 0;
            block(&mut |x, y, k| {
                assert_eq!(k, a(-23 + x as i32, 7 - 40 + y as i32), "({x},{y})");
                n += 1;
            });
            assert_eq!(n, 61 * 37);
        };
        check(&|i, j| plane.key(i, j), &|f| plane.for_each_key(-23, 61, -33, 37, f));
        check(&|i, j| map.key(i, j), &|f| map.for_each_key(-23, 61, -33, 37, f));
        // Corner tiles (corner zones keyed by their vertex color), and a wide band.
        let corners = PlaneColors::corner_tiles(
            TileMapping::new(&MappingSpec::Pcg, 2, 5).unwrap(),
            CornerLayout::new(2).unwrap(),
        );
        let corners = Wang::new(corners.unwrap(), 7, 2, Reach::Lattice { rows: 1 }).unwrap();
        check(&|i, j| corners.key(i, j), &|f| corners.for_each_key(-23, 61, -33, 37, f));
        let wide = Wang::new(MapColors::new(WeiLayout::new(3).unwrap()), 9, 4, Reach::Lattice { rows: 1 }).unwrap();
        check(&|i, j| wide.key(i, j), &|f| wide.for_each_key(-23, 61, -33, 37, f));
        // By runs: each run's keys step along x from its first, and the runs cover the block once.
        for_each_run_check(&plane, &|i, j| plane.key(i, j));
        for_each_run_check(&corners, &|i, j| corners.key(i, j));
        for_each_run_check(&wide, &|i, j| wide.key(i, j));
        for_each_run_check(&Unbounded, &|i, j| [i, j]);
        let periodic = Periodic::new(7).unwrap();
        for_each_run_check(&periodic, &|i, j| Address2::key(&periodic, i, j));
    }

    #[test]
    fn axes_step_as_axis_divides() {
        let m = TileMapping::new(&MappingSpec::Pcg, 2, 4).unwrap();
        for (c, band) in [(6u32, 1u32), (5, 2), (1, 0), (8, 0)] {
            let w = Wang::new(PlaneColors::new(m.clone()), c, band, Reach::Lattice { rows: band.min(1) }).unwrap();
            for i0 in [-37, -6, -1, 0, 5, 1 << 20] {
                let axes = w.axes(i0, 40);
                for (k, a) in axes.iter().enumerate() {
                    assert_eq!(format!("{a:?}"), format!("{:?}", w.axis(i0 + k as i32)), "c {c} i {}", i0 + k as i32);
                }
            }
        }
    }

    fn for_each_run_check<A: Address2>(addr: &A, key: &dyn Fn(i32, i32) -> [i32; 2]) {
        let mut seen = vec![0u32; 61 * 37];
        addr.for_each_key_run(-23, 61, -33, 37, |a0, b, len, [kx, ky]| {
            for t in 0..len {
                assert_eq!([kx + t as i32, ky], key(-23 + (a0 + t) as i32, -33 + b as i32), "({},{b})", a0 + t);
                seen[b * 61 + a0 + t] += 1;
            }
        });
        assert!(seen.iter().all(|&n| n == 1));
    }

    /// The batch path gives [`Address2::key`]'s keys around random points of the plane and the
    /// map, for lattice and cell reaches, every legal band and the offsets each noise uses.
    #[test]
    fn keys_around_gives_the_keys_of_key() {
        let mut rng = crate::hash::SplitMix64::new(3);
        let offsets: Vec<[i32; 2]> = (-1..=2).flat_map(|a| (-1..=2).map(move |b| [a, b])).collect();
        for k in 2..=3 {
            for c in [3u32, 4, 7] {
                for reach in [Reach::Lattice { rows: 0 }, Reach::Lattice { rows: 1 }, Reach::Cells { cells: 1 }] {
                    for band in reach.min_band()..=c / 2 {
                        let m = TileMapping::new(&MappingSpec::Pcg, k, 9).unwrap();
                        let Ok(plane) = Wang::new(PlaneColors::new(m), c, band, reach) else { continue };
                        let map = Wang::new(MapColors::new(WeiLayout::new(k).unwrap()), c, band, reach).unwrap();
                        // Another plane over the same tiles (the per-thread tile cache must not
                        // serve one plane's colors to the other), and a clone.
                        let m2 = TileMapping::new(&MappingSpec::Pcg, k, 10).unwrap();
                        let plane2 = Wang::new(PlaneColors::new(m2), c, band, reach).unwrap();
                        let clone = plane.clone();
                        let n = 300;
                        // Points spread over many tiles (the cache's probe), then in a few tiles
                        // (a window of contexts: 4 x 4, 16 x 1 and 1 x 16 tiles, a window inside
                        // the last, one that leaves it, and one too big at 5 x 4 tiles).
                        let spans = [(2000, 2000, -1000, -1000), (4, 4, -2, 1), (16, 1, 3, -7), (1, 16, -9, 0)];
                        let spans = spans.into_iter().chain([(1, 3, -9, 4), (2, 2, 40, 40), (5, 4, 0, 0)]);
                        for (wx, wy, tx0, ty0) in spans {
                            // Spans in tiles of c points, or (the first) in points.
                            let unit = if wx == 2000 { 1 } else { c as i64 };
                            let mut pick = |w: i64, t0: i64| (rng.below((w * unit) as u32) as i64 + t0 * unit) as i32;
                            let i: Vec<i32> = (0..n).map(|_| pick(wx, tx0)).collect();
                            let j: Vec<i32> = (0..n).map(|_| pick(wy, ty0)).collect();
                            // Lattice noise reaches offsets -1..=2 with band >= 1; cells -1..=1.
                            let offs: Vec<[i32; 2]> = match reach {
                                Reach::Lattice { rows: 0 } => vec![[0, 0], [1, 0], [0, 1], [1, 1]],
                                Reach::Lattice { .. } => offsets.clone(),
                                Reach::Cells { .. } => {
                                    offsets.iter().copied().filter(|d| d[0] < 2 && d[1] < 2).collect()
                                }
                            };
                            // Offsets beyond the band take the per-point path: still key()'s keys.
                            let mut beyond = offs.clone();
                            beyond.push([3, -(band as i32) - 2]);
                            let mut got = BatchKeys::default();
                            for offs in [&offs, &beyond] {
                                for w in [&plane as &dyn Address2Dyn, &map, &plane2, &plane, &clone, &plane2] {
                                    w.keys_around_dyn(&i, &j, offs, &mut got);
                                    for (o, d) in offs.iter().enumerate() {
                                        for p in 0..n {
                                            let want = w.key_dyn(i[p] + d[0], j[p] + d[1]);
                                            let at = [got.x[o * n + p], got.y[o * n + p]];
                                            assert_eq!(at, want, "K={k} c={c} band={band} span {wx}x{wy}");
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// Object-safe view for the test above.
    trait Address2Dyn {
        fn key_dyn(&self, i: i32, j: i32) -> [i32; 2];
        fn keys_around_dyn(&self, i: &[i32], j: &[i32], offsets: &[[i32; 2]], out: &mut BatchKeys);
    }

    impl<T: Address2> Address2Dyn for T {
        fn key_dyn(&self, i: i32, j: i32) -> [i32; 2] {
            self.key(i, j)
        }
        fn keys_around_dyn(&self, i: &[i32], j: &[i32], offsets: &[[i32; 2]], out: &mut BatchKeys) {
            self.keys_around(i, j, offsets, out)
        }
    }

    #[test]
    fn band_zero_is_the_papers_t_perlin_w() {
        // T_PerlinW with c0=c1=h0=h1=v0=v1=0 and o_h = o_v = c (K = 2).
        let c = 4;
        let w = Wang::new(MapColors::new(WeiLayout::new(2).unwrap()), c as u32, 0, Reach::Lattice { rows: 0 }).unwrap();
        let layout = WeiLayout::new(2).unwrap();
        for j in 0..=16 {
            for i in 0..=16 {
                let (it, jt) = (i % c, j % c);
                let tile = layout.tile_at(((i / c) % 4) as u32, ((j / c) % 4) as u32);
                let want = match (it == 0, jt == 0) {
                    (true, true) => [0, 0],
                    (false, true) => [it + tile.n as i32 * c, 0],
                    (true, false) => [0, jt + tile.w as i32 * c],
                    (false, false) => [i, j],
                };
                assert_eq!(w.key(i, j), want, "({i},{j})");
            }
        }
    }

    #[test]
    fn plane_keys_stay_in_map_key_space() {
        let m = TileMapping::new(&MappingSpec::Pcg, 3, 4).unwrap();
        let w = Wang::new(PlaneColors::new(m), 6, 1, Reach::Cells { cells: 1 }).unwrap();
        let ext = w.key_extent().unwrap() as i32;
        for j in -100..100 {
            for i in -100..100 {
                assert!(w.key(i, j).iter().all(|&q| (0..ext).contains(&q)));
            }
        }
    }

    #[test]
    fn rejects_bad_bands() {
        let mc = || MapColors::new(WeiLayout::new(2).unwrap());
        let e = Wang::new(mc(), 4, 0, Reach::Cells { cells: 1 }).unwrap_err().to_string();
        assert!(e.contains("band 0") && e.contains("at least 1"), "{e}");
        let e = Wang::new(mc(), 4, 2, Reach::Lattice { rows: 0 }).unwrap_err().to_string();
        assert!(e.contains("band 2") && e.contains("at most 1"), "{e}");
        assert!(Wang::new(mc(), 4, 2, Reach::Cells { cells: 1 }).is_ok());
        // A reach the tile cannot hold is refused with the cells it needs.
        let e = Wang::new(mc(), 5, 3, Reach::Cells { cells: 3 }).unwrap_err().to_string();
        assert!(e.contains("cells per tile 5") && e.contains("reaches 3") && e.contains("at least 6 cells"), "{e}");
        assert!(Wang::new(mc(), 6, 3, Reach::Cells { cells: 3 }).is_ok());
    }
}
