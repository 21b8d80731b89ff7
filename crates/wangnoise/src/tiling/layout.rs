//! Wei's (2004) layout of the complete Wang tile set in one `K^2 x K^2` map.
//!
//! Column `P(W, E)`, row `P(N, S)`, where `P` numbers the `K^2` ordered color pairs along a
//! cycle in which each pair's second color is the next pair's first. Neighbouring tiles in the
//! map therefore match, across the wrap-around too.

use crate::error::{Error, Result};

/// Largest color count accepted (the map grows as `K^4` tiles).
pub const MAX_COLORS: u32 = 16;

/// The four edge colors of a tile: west, east, north, south.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Tile {
    /// West edge color.
    pub w: u32,
    /// East edge color.
    pub e: u32,
    /// North edge color.
    pub n: u32,
    /// South edge color.
    pub s: u32,
}

/// Wei's pair numbering for `K` colors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WeiLayout {
    k: u32,
}

impl WeiLayout {
    /// The layout for `colors` edge colors, 2 to [`MAX_COLORS`].
    pub fn new(colors: u32) -> Result<Self> {
        if !(2..=MAX_COLORS).contains(&colors) {
            return Err(Error::invalid("color count", colors, format!("accepted: 2 to {MAX_COLORS} edge colors")));
        }
        Ok(WeiLayout { k: colors })
    }

    /// Edge colors `K`.
    pub fn colors(&self) -> u32 {
        self.k
    }

    /// Tiles per map side: `K^2`.
    pub fn side(&self) -> u32 {
        self.k * self.k
    }

    /// Wei's index of the ordered color pair `(a, b)`.
    pub fn pair_index(&self, a: u32, b: u32) -> u32 {
        debug_assert!(a < self.k && b < self.k);
        if a == 0 && b == 0 {
            0
        } else if a == b {
            (a + 1) * (a + 1) - 2
        } else if a > b && b > 0 {
            a * a + 2 * b - 1
        } else if a > b {
            (a + 1) * (a + 1) - 1
        } else {
            2 * a + b * b
        }
    }

    /// The pair at index `p` (inverse of [`pair_index`](Self::pair_index)).
    pub fn pair_at(&self, p: u32) -> (u32, u32) {
        debug_assert!(p < self.side());
        // b*b <= p < (b+1)^2 selects the "shell" max(a, b) = s.
        let s = (p as f64).sqrt() as u32;
        let s = if (s + 1) * (s + 1) <= p {
            s + 1
        } else if s * s > p {
            s - 1
        } else {
            s
        };
        // Within shell s (pairs with max = s), indices s^2 .. (s+1)^2 - 1.
        let r = p - s * s;
        if s == 0 {
            return (0, 0);
        }
        // 2a + s^2 for a < s (b = s): r = 2a, even r < 2s.
        if r % 2 == 0 && r < 2 * s {
            return (r / 2, s);
        }
        if r == 2 * s - 1 {
            return (s, s);
        }
        if r == 2 * s {
            return (s, 0);
        }
        // a = s > b > 0: r = 2b - 1, odd.
        (s, (r + 1) / 2)
    }

    /// Map position `(col, row)` of a tile.
    pub fn position(&self, t: Tile) -> (u32, u32) {
        (self.pair_index(t.w, t.e), self.pair_index(t.n, t.s))
    }

    /// The tile at map position `(col, row)`.
    pub fn tile_at(&self, col: u32, row: u32) -> Tile {
        let (w, e) = self.pair_at(col);
        let (n, s) = self.pair_at(row);
        Tile { w, e, n, s }
    }

    /// Every tile of the complete set, row by row.
    pub fn tiles(&self) -> Vec<(u32, u32, Tile)> {
        let side = self.side();
        (0..side)
            .flat_map(|row| (0..side).map(move |col| (col, row)))
            .map(|(col, row)| (col, row, self.tile_at(col, row)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k2_order_is_00_01_11_10() {
        let l = WeiLayout::new(2).unwrap();
        let order: Vec<_> = (0..4).map(|p| l.pair_at(p)).collect();
        assert_eq!(order, vec![(0, 0), (0, 1), (1, 1), (1, 0)]);
    }

    #[test]
    fn numbering_is_a_bijection_and_a_cycle() {
        for k in 2..=MAX_COLORS {
            let l = WeiLayout::new(k).unwrap();
            let mut seen = vec![false; (k * k) as usize];
            for a in 0..k {
                for b in 0..k {
                    let p = l.pair_index(a, b);
                    assert!(p < k * k);
                    assert!(!seen[p as usize], "K={k}: index {p} twice");
                    seen[p as usize] = true;
                    assert_eq!(l.pair_at(p), (a, b));
                }
            }
            // Each pair's second color is the next pair's first, cyclically.
            for p in 0..k * k {
                let (_, b) = l.pair_at(p);
                let (a2, _) = l.pair_at((p + 1) % (k * k));
                assert_eq!(b, a2, "K={k}: cycle breaks after index {p}");
            }
        }
    }

    #[test]
    fn complete_set_once_each() {
        for k in 2..=4 {
            let l = WeiLayout::new(k).unwrap();
            let tiles = l.tiles();
            assert_eq!(tiles.len() as u32, k.pow(4));
            let set: std::collections::HashSet<_> = tiles.iter().map(|t| t.2).collect();
            assert_eq!(set.len() as u32, k.pow(4));
            for (col, row, t) in tiles {
                assert_eq!(l.position(t), (col, row));
            }
        }
    }

    #[test]
    fn rejects_bad_color_counts() {
        assert!(WeiLayout::new(1).unwrap_err().to_string().contains("color count 1"));
        assert!(WeiLayout::new(17).is_err());
    }
}
