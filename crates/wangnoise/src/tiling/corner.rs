//! Corner tiles (Lagae & Dutré 2006): tiles whose four corners carry colors, and their layout
//! in one `K^2 x K^2` map.
//!
//! A corner tile is `(NW, NE, SW, SE)`; its edges are the pairs of corners they join, so an
//! edge's content depends on two corner colors and a corner's on one. The complete set has
//! `K^4` tiles. On the plane, each tile vertex takes a color from a hash of its coordinates
//! (a tile mapping's vertical-edge hash at the vertex), and a tile's corners are the colors
//! of its four vertices.
//!
//! **The layout.** Map tile `(col, row)` has the corners `A(col, row)`, `A(col + 1, row)`,
//! `A(col, row + 1)`, `A(col + 1, row + 1)` of a *vertex array* `A` on the `K^2 x K^2` torus, so
//! neighbouring map tiles share the vertices, and so the edges and corners, between them: a
//! filter reading across a tile border (or the map's wrap-around) reads a valid neighbour, as
//! in Wei's layout of edge tiles. Every tile appears once exactly when every 2x2 window of `A`
//! (cyclically) is different: `A` is a de Bruijn torus with 2x2 windows over `K` symbols.
//! - Odd `K`: `A(x, y) = d((x + y (y - 1) / 2) mod K^2)`, with `d` a de Bruijn sequence of order
//!   2 (every ordered pair of colors once, cyclically). A window's top pair sits at position
//!   `p = x + y (y - 1) / 2` of `d` and its bottom pair at `p + y`; `(p, y)` runs over every
//!   pair of positions and shifts, and the shifts `0 + 1 + ... + (K^2 - 1)` sum to a multiple
//!   of `K^2` when `K` is odd, which closes the torus along `y`.
//! - `K = 2`: that sum is 6, not a multiple of 4, so the array is the 4x4 torus below (found by
//!   an exhaustive search; the test checks its windows).
//!
//! Other even `K` have no array here yet and are refused.

use crate::error::{Error, Result};

/// A 4x4 de Bruijn torus with 2x2 windows over two symbols, row by row.
const TORUS_2: [u8; 16] = [0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 1, 1, 0, 1, 1, 1];

/// The four corner colors of a tile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CornerTile {
    /// North-west corner color.
    pub nw: u32,
    /// North-east corner color.
    pub ne: u32,
    /// South-west corner color.
    pub sw: u32,
    /// South-east corner color.
    pub se: u32,
}

/// The vertex array of the complete corner tile set for `K` colors, and its inverse.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CornerLayout {
    k: u32,
    /// `A(x, y)` at `y * K^2 + x`.
    vertex: Vec<u8>,
    /// Map position of each tile, at index `((nw K + ne) K + sw) K + se`.
    position: Vec<(u32, u32)>,
}

/// The de Bruijn sequence of order 2 over `k` symbols: every ordered pair once, cyclically
/// (Martin's "prefer the largest" greedy rule).
fn de_bruijn_pairs(k: u32) -> Vec<u8> {
    let n = (k * k) as usize;
    let mut seq = vec![0u8];
    let mut seen = vec![false; n];
    // Pair (0, 0) closes the cycle: the greedy rule ends the sequence on k-1 ... and wraps to 0.
    while seq.len() < n {
        let last = *seq.last().expect("not empty") as u32;
        let next = (0..k).rev().find(|&s| !seen[(last * k + s) as usize]).expect("Martin's rule never sticks");
        seen[(last * k + next) as usize] = true;
        seq.push(next as u8);
    }
    seq
}

impl CornerLayout {
    /// The layout for `colors` corner colors: 2 or an odd number up to 15.
    pub fn new(colors: u32) -> Result<Self> {
        let k = colors;
        if !(k == 2 || (k % 2 == 1 && (3..=15).contains(&k))) {
            return Err(Error::invalid(
                "corner color count",
                k,
                "accepted: 2 or an odd count from 3 to 15 (no corner-tile layout for other even counts yet)",
            ));
        }
        let side = (k * k) as usize;
        let vertex = if k == 2 {
            TORUS_2.to_vec()
        } else {
            let d = de_bruijn_pairs(k);
            let mut a = vec![0u8; side * side];
            for y in 0..side {
                let shift = y * y.saturating_sub(1) / 2;
                for x in 0..side {
                    a[y * side + x] = d[(x + shift) % side];
                }
            }
            a
        };
        let mut layout = CornerLayout { k, vertex, position: vec![(u32::MAX, u32::MAX); side * side] };
        for row in 0..side as u32 {
            for col in 0..side as u32 {
                let i = layout.index(layout.tile_at(col, row));
                assert_eq!(layout.position[i].0, u32::MAX, "K = {k}: tile {:?} twice", layout.tile_at(col, row));
                layout.position[i] = (col, row);
            }
        }
        Ok(layout)
    }

    /// Corner colors `K`.
    pub fn colors(&self) -> u32 {
        self.k
    }

    /// Tiles per map side: `K^2`.
    pub fn side(&self) -> u32 {
        self.k * self.k
    }

    /// The color of map vertex `(x, y)` (the north-west corner of map tile `(x, y)`), on the
    /// torus: any integers.
    #[inline]
    pub fn vertex(&self, x: i32, y: i32) -> u32 {
        let side = self.side() as i32;
        self.vertex[(y.rem_euclid(side) * side + x.rem_euclid(side)) as usize] as u32
    }

    /// The tile at map position `(col, row)`.
    pub fn tile_at(&self, col: u32, row: u32) -> CornerTile {
        let (x, y) = (col as i32, row as i32);
        CornerTile {
            nw: self.vertex(x, y),
            ne: self.vertex(x + 1, y),
            sw: self.vertex(x, y + 1),
            se: self.vertex(x + 1, y + 1),
        }
    }

    fn index(&self, t: CornerTile) -> usize {
        let k = self.k;
        (((t.nw * k + t.ne) * k + t.sw) * k + t.se) as usize
    }

    /// The layout as one table for the shaders: the `K^4` vertex colors `A(x, y)` row by row,
    /// then each tile's map position `col | row << 16` at index `((nw K + ne) K + sw) K + se`.
    pub fn table(&self) -> Vec<u32> {
        let vertices = self.vertex.iter().map(|&v| v as u32);
        vertices.chain(self.position.iter().map(|&(c, r)| c | r << 16)).collect()
    }

    /// Map position `(col, row)` of a tile.
    #[inline]
    pub fn position(&self, t: CornerTile) -> (u32, u32) {
        self.position[self.index(t)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn every_tile_once_and_neighbours_share_their_corners() {
        for k in [2, 3, 5, 7, 9, 15] {
            let l = CornerLayout::new(k).unwrap();
            let side = l.side();
            let tiles: HashSet<CornerTile> =
                (0..side).flat_map(|r| (0..side).map(move |c| (c, r))).map(|(c, r)| l.tile_at(c, r)).collect();
            assert_eq!(tiles.len() as u32, k.pow(4), "K = {k}: the complete set");
            for row in 0..side {
                for col in 0..side {
                    let (t, e, s) =
                        (l.tile_at(col, row), l.tile_at((col + 1) % side, row), l.tile_at(col, (row + 1) % side));
                    // Across the east border (and the wrap-around) the neighbour's west edge is
                    // this tile's east edge; across the south border likewise.
                    assert_eq!((t.ne, t.se), (e.nw, e.sw), "K = {k} ({col}, {row}) east");
                    assert_eq!((t.sw, t.se), (s.nw, s.ne), "K = {k} ({col}, {row}) south");
                    assert_eq!(l.position(t), (col, row));
                }
            }
        }
    }

    #[test]
    fn de_bruijn_sequences_hold_every_pair_once() {
        for k in [2, 3, 4, 5, 9] {
            let d = de_bruijn_pairs(k);
            let n = d.len();
            let pairs: HashSet<(u8, u8)> = (0..n).map(|i| (d[i], d[(i + 1) % n])).collect();
            assert_eq!(pairs.len(), n, "k = {k}");
        }
    }

    #[test]
    fn other_even_counts_are_refused_by_name() {
        for k in [0, 1, 4, 6, 16, 17] {
            let e = CornerLayout::new(k).unwrap_err().to_string();
            assert!(e.contains(&format!("corner color count {k}")) && e.contains("accepted: 2 or an odd count"), "{e}");
        }
    }
}
