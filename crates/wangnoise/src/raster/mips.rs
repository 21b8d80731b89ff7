//! Mip chains of Wang maps and the tile-aware sampler that reads them (docs/design.md, "Mip
//! chains").
//!
//! Level `l` of a chain is the 2x2 box reduction of level `l - 1`, computed on the map. A box
//! block never straddles a tile border while `2^l` divides the tile size `S`, so level `l` of
//! the map, laid out through a tile mapping, is exactly (bit for bit) the level-`l` box
//! reduction of the assembled plane, tile by tile: each level is itself a Wang map of tiles of
//! `S / 2^l` texels. The chain therefore stops at the level where a tile is one texel (or at the
//! last level `S` is divisible by, [`mip_level_count`]).
//!
//! A filter that reads across a tile border at level `l` must not read the map's neighbour:
//! the map's neighbour shares only the edge color with the plane's neighbour, so their texels
//! agree only within the band identity strip (`band - reach` cells of level-0 pixels), which a
//! level-`l` texel outgrows as soon as `2^l` exceeds it. [`ChainSampler`] therefore addresses
//! every texel through the tile mapping (the plane's texel, not the map's), which makes
//! bilinear, trilinear and anisotropic filtering of the chain equal to the same filters applied
//! to the reduced plane. The shaders' Wang sampler (`shaders/sample_texture.wgsl`) computes the
//! same function; [`ChainSampler::sample_grad`] is its reference.

use crate::error::{Error, Result};
use crate::field::TilingSpec;
use crate::tiling::{Placement, TileMapping};
use rayon::prelude::*;

/// How many levels a chain of tiles of `tile_size` pixels has: level 0 and every halving that
/// keeps a whole number of texels per tile (`trailing_zeros(S) + 1`; 8 for S = 128, whose last
/// level has one texel per tile).
pub fn mip_level_count(tile_size: u32) -> u32 {
    if tile_size == 0 {
        return 0;
    }
    tile_size.trailing_zeros() + 1
}

/// Samples (all channels) of every level of a chain of `levels` levels over a `width x height`
/// map (tile variants: `V K^2 S x K^2 S`): `width height (1 + 1/4 + ...)`.
pub fn chain_samples(width: u64, height: u64, channels: u64, levels: u32) -> u64 {
    (0..levels.min(63))
        .map(|l| (width >> l).saturating_mul(height >> l))
        .fold(0u64, |a, b| a.saturating_add(b))
        .saturating_mul(channels)
}

/// The 2x2 box reduction of a `side x side` image with `channels` interleaved channels:
/// `((a + b) + (c + d)) * 0.25` in f32, a and b the upper pair. `side` must be even.
pub fn reduce_box(data: &[f32], side: usize, channels: usize) -> Vec<f32> {
    reduce_box_rect(data, side, side, channels)
}

/// [`reduce_box`] of a `width x height` image (both even).
pub fn reduce_box_rect(data: &[f32], width: usize, height: usize, channels: usize) -> Vec<f32> {
    let (half, half_h, side) = (width / 2, height / 2, width);
    let mut out = vec![0.0f32; half * half_h * channels];
    if half == 0 || half_h == 0 {
        return out;
    }
    out.par_chunks_mut(half * channels).enumerate().for_each(|(y, row)| {
        let top = &data[(2 * y) * side * channels..(2 * y + 1) * side * channels];
        let bottom = &data[(2 * y + 1) * side * channels..(2 * y + 2) * side * channels];
        for x in 0..half {
            for c in 0..channels {
                let i = 2 * x * channels + c;
                let (a, b) = (top[i], top[i + channels]);
                let (d0, d1) = (bottom[i], bottom[i + channels]);
                row[x * channels + c] = ((a + b) + (d0 + d1)) * 0.25;
            }
        }
    });
    out
}

/// A Wang map and its box-reduced levels.
#[derive(Debug, Clone)]
pub struct MipChain {
    levels: Vec<Vec<f32>>,
    channels: usize,
    /// Level 0's width (`V K^2 S`: the variants' copies side by side) and height (`K^2 S`).
    width: usize,
    side: usize,
    tiling: TilingSpec,
}

impl MipChain {
    /// The chain of `map` (`V K^2 S` wide, `K^2 S` high: square without tile variants;
    /// `channels` interleaved) with `levels` levels (`None`: all of [`mip_level_count`]). Each
    /// level halves both sides; a box block never straddles a tile border, so every copy of the
    /// tile set is reduced exactly as a map of one copy is. Refuses a level count outside
    /// `1..=mip_level_count(S)`.
    pub fn new(map: Vec<f32>, channels: usize, tiling: &TilingSpec, levels: Option<u32>) -> Result<Self> {
        crate::tiling::check_variants(tiling.variants)?;
        let (width, side) = (tiling.map_width() as usize, tiling.map_side() as usize);
        if channels == 0 || map.len() != width * side * channels {
            return Err(Error::invalid(
                "map buffer length",
                map.len(),
                format!(
                    "expected {width}x{side}x{channels} samples for {} colors, {} tile variants and tile size {}",
                    tiling.colors, tiling.variants, tiling.tile_size
                ),
            ));
        }
        let most = mip_level_count(tiling.tile_size);
        let n = levels.unwrap_or(most);
        if n == 0 || n > most {
            return Err(Error::invalid(
                "mip level count",
                n,
                format!(
                    "accepted: 1 to {most} for tile size {} (a level must keep a whole number of texels per tile; {} = 2^{} x {})",
                    tiling.tile_size,
                    tiling.tile_size,
                    most - 1,
                    tiling.tile_size >> (most - 1)
                ),
            ));
        }
        let mut levels = vec![map];
        for l in 1..n as usize {
            let next = reduce_box_rect(&levels[l - 1], width >> (l - 1), side >> (l - 1), channels);
            levels.push(next);
        }
        Ok(MipChain { levels, channels, width, side, tiling: *tiling })
    }

    /// A chain of levels made elsewhere (`levels[l]` of `(V K^2 S) >> l` by `(K^2 S) >> l`
    /// texels), e.g. evaluated level by level from band-limited noise; refuses other sizes or
    /// too many levels.
    pub fn from_levels(levels: Vec<Vec<f32>>, channels: usize, tiling: &TilingSpec) -> Result<Self> {
        crate::tiling::check_variants(tiling.variants)?;
        let (width, side) = (tiling.map_width() as usize, tiling.map_side() as usize);
        let most = mip_level_count(tiling.tile_size) as usize;
        if channels == 0 || levels.is_empty() || levels.len() > most {
            return Err(Error::invalid("mip level count", levels.len(), format!("accepted: 1 to {most}")));
        }
        for (l, d) in levels.iter().enumerate() {
            let (w, s) = (width >> l, side >> l);
            if d.len() != w * s * channels {
                return Err(Error::invalid("mip level length", d.len(), format!("{w}x{s}x{channels} for level {l}")));
            }
        }
        Ok(MipChain { levels, channels, width, side, tiling: *tiling })
    }

    /// The number of levels, level 0 (the full map) included.
    pub fn level_count(&self) -> u32 {
        self.levels.len() as u32
    }
    /// Values a texel, interleaved.
    pub fn channels(&self) -> usize {
        self.channels
    }
    /// The tiling of the map the chain reduces.
    pub fn tiling(&self) -> &TilingSpec {
        &self.tiling
    }
    /// Map side (height) of level `l` in texels: `(K^2 S) >> l`.
    pub fn side(&self, l: u32) -> usize {
        self.side >> l
    }
    /// Map width of level `l` in texels: `(V K^2 S) >> l` (the side without tile variants).
    pub fn width(&self, l: u32) -> usize {
        self.width >> l
    }
    /// Tile side of level `l` in texels.
    pub fn tile(&self, l: u32) -> usize {
        (self.tiling.tile_size >> l) as usize
    }
    /// The texels of level `l`, row-major, channels interleaved.
    pub fn level(&self, l: u32) -> &[f32] {
        &self.levels[l as usize]
    }
    /// Every level's texels, level 0 first.
    pub fn levels(&self) -> &[Vec<f32>] {
        &self.levels
    }
    /// The levels' texels, level 0 first, without a copy.
    pub fn into_levels(self) -> Vec<Vec<f32>> {
        self.levels
    }
}

/// Reads a chain as the plane a tile mapping lays from it, at any level, with the filters of a
/// GPU sampler but every texel addressed through the mapping (the texel of the plane, never the
/// map's neighbour across a tile border).
pub struct ChainSampler<'a> {
    chain: &'a MipChain,
    placement: Placement,
    mapping: &'a TileMapping,
}

/// The explicit-gradient sampler's anisotropy limit (taps along the footprint's major axis),
/// the same in `shaders/sample_texture.wgsl`.
pub const MAX_ANISOTROPY: u32 = 16;

impl<'a> ChainSampler<'a> {
    /// The sampler of `chain` laid by `mapping`; refuses a mapping of another color count.
    pub fn new(chain: &'a MipChain, mapping: &'a TileMapping) -> Result<Self> {
        if mapping.colors() != chain.tiling.colors {
            return Err(Error::invalid(
                "tile mapping color count",
                mapping.colors(),
                format!("must equal the map's color count {}", chain.tiling.colors),
            ));
        }
        Ok(ChainSampler { chain, placement: chain.tiling.placement()?, mapping })
    }

    /// Index (first channel) of plane texel `(x, y)` of level `l` in that level's buffer.
    #[inline]
    fn index(&self, l: u32, x: i64, y: i64) -> usize {
        let s = self.chain.tile(l) as i64;
        let (tx, lx) = (x.div_euclid(s), x.rem_euclid(s));
        let (ty, ly) = (y.div_euclid(s), y.rem_euclid(s));
        let (col, row) = self.placement.map_tile(self.mapping, tx as i32, ty as i32);
        let (mx, my) = (col as i64 * s + lx, row as i64 * s + ly);
        (my as usize * self.chain.width(l) + mx as usize) * self.chain.channels
    }

    /// Channel `ch` of plane texel `(x, y)` of level `l` (nearest).
    #[inline]
    pub fn texel(&self, l: u32, x: i64, y: i64, ch: usize) -> f32 {
        self.chain.levels[l as usize][self.index(l, x, y) + ch]
    }

    /// A `width x height` region of the plane at level `l` (texels), top-left texel `(x0, y0)`,
    /// all channels.
    pub fn region(&self, l: u32, x0: i64, y0: i64, width: usize, height: usize) -> Vec<f32> {
        let ch = self.chain.channels;
        let mut out = vec![0.0f32; width * height * ch];
        if width == 0 {
            return out;
        }
        let data = &self.chain.levels[l as usize];
        let s = self.chain.tile(l) as i64;
        out.par_chunks_mut(width * ch).enumerate().for_each(|(r, row)| {
            // One tile lookup per run of texels inside a tile.
            let mut c = 0usize;
            while c < width {
                let x = x0 + c as i64;
                let run = ((s - x.rem_euclid(s)) as usize).min(width - c);
                let i = self.index(l, x, y0 + r as i64);
                row[c * ch..(c + run) * ch].copy_from_slice(&data[i..i + run * ch]);
                c += run;
            }
        });
        out
    }

    /// Bilinear filtering of level `l` at `(u, v)` in that level's texel units (texel centres at
    /// `k + 0.5`), every texel the plane's.
    pub fn bilinear(&self, l: u32, u: f32, v: f32, ch: usize) -> f32 {
        let (qx, qy) = (u - 0.5, v - 0.5);
        let (x0, y0) = (qx.floor(), qy.floor());
        let (fx, fy) = (qx - x0, qy - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let t = |x: i64, y: i64| self.texel(l, x, y, ch);
        let (a, b) = (t(x0, y0), t(x0 + 1, y0));
        let (c, d) = (t(x0, y0 + 1), t(x0 + 1, y0 + 1));
        let top = a + fx * (b - a);
        let bottom = c + fx * (d - c);
        top + fy * (bottom - top)
    }

    /// What a GPU's bilinear filter reads at level `l` when the map itself is bound with
    /// Repeat addressing: the tile comes from the sample point and the four texels from around
    /// the mapped point, so across a border they belong to the map's neighbour. Kept to measure
    /// that error (docs/design.md, "Mip chains"); not what the Wang sampler does.
    pub fn bilinear_in_map(&self, l: u32, u: f32, v: f32, ch: usize) -> f32 {
        let s = self.chain.tile(l) as i64;
        let (width, side) = (self.chain.width(l) as i64, self.chain.side(l) as i64);
        let (tx, ty) = ((u as f64 / s as f64).floor() as i64, (v as f64 / s as f64).floor() as i64);
        let (col, row) = self.placement.map_tile(self.mapping, tx as i32, ty as i32);
        let mx = u - (tx * s) as f32 + (col as i64 * s) as f32 - 0.5;
        let my = v - (ty * s) as f32 + (row as i64 * s) as f32 - 0.5;
        let (x0, y0) = (mx.floor(), my.floor());
        let (fx, fy) = (mx - x0, my - y0);
        let data = &self.chain.levels[l as usize];
        let at = |i: i64, j: i64| {
            let (i, j) = (i.rem_euclid(width), j.rem_euclid(side));
            data[(j * width + i) as usize * self.chain.channels + ch]
        };
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = at(x0, y0) + fx * (at(x0 + 1, y0) - at(x0, y0));
        let bottom = at(x0, y0 + 1) + fx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
        top + fy * (bottom - top)
    }

    /// Trilinear filtering at plane pixel `(x, y)` (level-0 units) and level of detail `lod`
    /// (clamped to the chain): bilinear at `floor(lod)` and the next level, mixed.
    pub fn trilinear(&self, x: f32, y: f32, lod: f32, ch: usize) -> f32 {
        let last = (self.chain.level_count() - 1) as f32;
        let lod = lod.clamp(0.0, last);
        let l0 = lod.floor();
        let t = lod - l0;
        let l0 = l0 as u32;
        let at = |l: u32| {
            let scale = (1u32 << l) as f32;
            self.bilinear(l, x / scale, y / scale, ch)
        };
        let a = at(l0);
        if t == 0.0 || l0 + 1 >= self.chain.level_count() {
            return a;
        }
        a + t * (at(l0 + 1) - a)
    }

    /// The Wang sampler's explicit-gradient filtering, the reference for
    /// `wn_texture_sample_grad` in `shaders/sample_texture.wgsl`: at plane pixel `(x, y)` with
    /// screen derivatives `d/dx = (dx.0, dx.1)` and `d/dy = (dy.0, dy.1)` (plane pixels per
    /// screen pixel), `n = min(ceil(major / minor - 0.01), MAX_ANISOTROPY)` trilinear taps spread
    /// evenly along the major axis of the footprint, at `lod = log2(major / n)`.
    pub fn sample_grad(&self, x: f32, y: f32, dx: (f32, f32), dy: (f32, f32), ch: usize) -> f32 {
        let (n, lod, axis) = footprint(dx, dy);
        let mut sum = 0.0f32;
        for i in 0..n {
            let s = (i as f32 + 0.5) / n as f32 - 0.5;
            sum += self.trilinear(x + axis.0 * s, y + axis.1 * s, lod, ch);
        }
        sum / n as f32
    }
}

/// Taps, level of detail and major axis of a footprint with screen derivatives `dx`, `dy`
/// (plane pixels per screen pixel), as [`ChainSampler::sample_grad`] and the shaders use it.
pub fn footprint(dx: (f32, f32), dy: (f32, f32)) -> (u32, f32, (f32, f32)) {
    let lx = (dx.0 * dx.0 + dx.1 * dx.1).sqrt();
    let ly = (dy.0 * dy.0 + dy.1 * dy.1).sqrt();
    let (major, minor, axis) = if lx >= ly { (lx, ly, dx) } else { (ly, lx, dy) };
    let ratio = major / minor.max(1e-20);
    // Less a hundredth, so that a ratio of exactly n (4:1) gives n taps on every GPU too.
    let n = (ratio - 0.01).ceil().clamp(1.0, MAX_ANISOTROPY as f32) as u32;
    let lod = (major / n as f32).max(1e-20).log2();
    (n, lod, axis)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_counts() {
        assert_eq!(mip_level_count(128), 8);
        assert_eq!(mip_level_count(96), 6);
        assert_eq!(mip_level_count(7), 1);
        assert_eq!(chain_samples(8, 8, 1, 4), 64 + 16 + 4 + 1);
    }

    #[test]
    fn box_reduction_averages_blocks() {
        let d: Vec<f32> = (0..16).map(|v| v as f32).collect();
        let r = reduce_box(&d, 4, 1);
        assert_eq!(r, vec![2.5, 4.5, 10.5, 12.5]);
    }

    #[test]
    fn refuses_levels_beyond_a_texel_per_tile() {
        let t = TilingSpec { colors: 2, tile_size: 12, band: None, ..TilingSpec::default() };
        let side = t.map_side() as usize;
        let e = MipChain::new(vec![0.0; side * side], 1, &t, Some(4)).unwrap_err().to_string();
        assert!(e.contains("1 to 3"), "{e}");
        assert!(MipChain::new(vec![0.0; side * side], 1, &t, Some(3)).is_ok());
    }
}
