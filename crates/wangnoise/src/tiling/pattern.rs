//! Statistics of a tile mapping's pattern: tile frequencies and the measured period.

use super::mapping::TileMapping;
use super::placement::Placement;

/// How often each tile (by map position, `row * K^2 + col`) appears in a `width x height`
/// window of tiles starting at `(x0, y0)`.
pub fn tile_counts(mapping: &TileMapping, x0: i32, y0: i32, width: u32, height: u32) -> Vec<u64> {
    let placement = Placement::new(super::TileKind::Edge, mapping.colors()).expect("valid colors");
    placed_tile_counts(&placement, mapping, x0, y0, width, height)
}

/// [`tile_counts`] for either kind of tile and any number of variants: each map position
/// (`row * V K^2 + col`) counted where `placement` puts the tile `mapping` lays.
pub fn placed_tile_counts(
    placement: &Placement,
    mapping: &TileMapping,
    x0: i32,
    y0: i32,
    width: u32,
    height: u32,
) -> Vec<u64> {
    let side = mapping.colors() * mapping.colors();
    let columns = placement.variants() * side;
    let mut counts = vec![0u64; (columns * side) as usize];
    for ty in 0..height as i32 {
        for tx in 0..width as i32 {
            let (col, row) = placement.map_tile(mapping, x0 + tx, y0 + ty);
            counts[(row * columns + col) as usize] += 1;
        }
    }
    counts
}

/// Pearson's chi-square statistic of counts against a uniform distribution.
pub fn chi_square_uniform(counts: &[u64]) -> f64 {
    let total: u64 = counts.iter().sum();
    let expected = total as f64 / counts.len() as f64;
    counts.iter().map(|&c| (c as f64 - expected).powi(2) / expected).sum()
}

/// Upper quantile of the chi-square distribution with `df` degrees of freedom for the standard
/// normal quantile `z` (Wilson-Hilferty approximation; z = 3.09 gives p = 0.001).
pub fn chi_square_quantile(df: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * df);
    df * (1.0 - a + z * a.sqrt()).powi(3)
}

/// Whether the pattern in a `window x window` square at the origin equals itself shifted by
/// `(dx, dy)` tiles.
pub fn repeats_with(mapping: &TileMapping, dx: i32, dy: i32, window: u32) -> bool {
    let w = window as i32;
    (0..w).all(|y| (0..w).all(|x| mapping.tile(x, y) == mapping.tile(x + dx, y + dy)))
}

/// The smallest shift `p` in `1..=max` along x (with `dy = 0`) and along y (with `dx = 0`)
/// under which the pattern repeats over a `window`-tile square, measured, not assumed.
pub fn measure_period(mapping: &TileMapping, max: u32, window: u32) -> (Option<u32>, Option<u32>) {
    let px = (1..=max).find(|&p| repeats_with(mapping, p as i32, 0, window));
    let py = (1..=max).find(|&p| repeats_with(mapping, 0, p as i32, window));
    (px, py)
}
