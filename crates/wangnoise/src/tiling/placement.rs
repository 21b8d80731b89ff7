//! Tile kinds, and where the plane's tiles sit in the map.

use super::corner::{CornerLayout, CornerTile};
use super::layout::WeiLayout;
use super::mapping::TileMapping;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Which tiles a map holds: Wang tiles with colored edges, or corner tiles with colored corners
/// ([`crate::tiling::corner`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TileKind {
    /// Edge colors (W, E, N, S), Wei's layout; every tile's corners are alike.
    #[default]
    Edge,
    /// Corner colors (NW, NE, SW, SE), the de Bruijn torus layout; K = 2 or odd.
    Corner,
}

impl TileKind {
    /// The names the faces accept.
    pub const NAMES: [&'static str; 2] = ["edge", "corner"];

    /// The kind's name, one of [`TileKind::NAMES`].
    pub fn name(self) -> &'static str {
        match self {
            TileKind::Edge => "edge",
            TileKind::Corner => "corner",
        }
    }
}

impl std::str::FromStr for TileKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "edge" => Ok(TileKind::Edge),
            "corner" => Ok(TileKind::Corner),
            _ => Err(Error::invalid("tile kind", format!("'{s}'"), "accepted: edge, corner")),
        }
    }
}

impl std::fmt::Display for TileKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The most tile variants a map may hold (`--variants`).
pub const MAX_VARIANTS: u32 = 64;

/// Refuses a variant count outside `1..=MAX_VARIANTS`, naming it.
pub fn check_variants(variants: u32) -> Result<()> {
    if !(1..=MAX_VARIANTS).contains(&variants) {
        return Err(Error::invalid(
            "tile variant count",
            variants,
            format!("accepted: 1 to {MAX_VARIANTS} (the map holds that many copies of the complete tile set)"),
        ));
    }
    Ok(())
}

/// The tile layout of one kind.
#[derive(Debug, Clone)]
enum Layout {
    Edge(WeiLayout),
    Corner(Arc<CornerLayout>),
}

/// The map position of the tile a mapping lays at each plane tile: through Wei's layout of
/// its edge colors, or the corner layout of its vertex colors (corner tiles: vertex `(x, y)`
/// takes the color the mapping gives the vertical edge line `x` beside tile row `y`, as
/// `address::PlaneColors` does). With `V` tile variants the map holds `V` copies of that
/// layout side by side along x, and the mapping's [`TileMapping::variant`] of the plane tile
/// picks the copy.
#[derive(Debug, Clone)]
pub struct Placement {
    layout: Layout,
    variants: u32,
    /// Tiles per side of one copy: `K^2`.
    side: u32,
}

impl Placement {
    /// The placement of `kind` tiles of `colors` colors, one variant.
    pub fn new(kind: TileKind, colors: u32) -> Result<Self> {
        Self::with_variants(kind, colors, 1)
    }

    /// The placement of `variants` variants of `kind` tiles of `colors` colors.
    pub fn with_variants(kind: TileKind, colors: u32, variants: u32) -> Result<Self> {
        check_variants(variants)?;
        let layout = match kind {
            TileKind::Edge => Layout::Edge(WeiLayout::new(colors)?),
            TileKind::Corner => Layout::Corner(Arc::new(CornerLayout::new(colors)?)),
        };
        Ok(Placement { layout, variants, side: colors * colors })
    }

    /// Tile variants `V`.
    pub fn variants(&self) -> u32 {
        self.variants
    }

    /// The corner tile `mapping` lays at `(tx, ty)`.
    #[inline]
    pub fn corner_tile(mapping: &TileMapping, tx: i32, ty: i32) -> CornerTile {
        let (x1, y1) = (tx.wrapping_add(1), ty.wrapping_add(1));
        CornerTile { nw: mapping.v(tx, ty), ne: mapping.v(x1, ty), sw: mapping.v(tx, y1), se: mapping.v(x1, y1) }
    }

    /// Map position `(col, row)` of the tile `mapping` lays at plane tile `(tx, ty)`.
    #[inline]
    pub fn map_tile(&self, mapping: &TileMapping, tx: i32, ty: i32) -> (u32, u32) {
        let (col, row) = match &self.layout {
            Layout::Edge(l) => l.position(mapping.tile(tx, ty)),
            Layout::Corner(l) => l.position(Self::corner_tile(mapping, tx, ty)),
        };
        (mapping.variant(tx, ty, self.variants) * self.side + col, row)
    }

    /// The tile kind.
    pub fn kind(&self) -> TileKind {
        match self.layout {
            Layout::Edge(_) => TileKind::Edge,
            Layout::Corner(_) => TileKind::Corner,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tiling::MappingSpec;

    #[test]
    fn variant_counts_outside_the_range_are_refused_by_name() {
        for v in [0, MAX_VARIANTS + 1] {
            let e = Placement::with_variants(TileKind::Edge, 2, v).unwrap_err().to_string();
            assert!(e.contains(&format!("tile variant count {v}")) && e.contains("accepted: 1 to 64"), "{e}");
        }
    }

    #[test]
    fn kinds_parse_print_and_refuse_by_name() {
        for name in TileKind::NAMES {
            assert_eq!(name.parse::<TileKind>().unwrap().name(), name);
        }
        let e = "corners".parse::<TileKind>().unwrap_err().to_string();
        assert!(e.contains("tile kind 'corners'") && e.contains("accepted: edge, corner"), "{e}");
    }

    /// A corner placement puts each plane tile where the corner layout holds the tile with the
    /// plane's four vertex colors; an edge placement where Wei's layout holds its edges.
    #[test]
    fn placements_find_the_laid_tile() {
        let m = TileMapping::new(&MappingSpec::Md5, 3, 4).unwrap();
        let (edge, corner) = (Placement::new(TileKind::Edge, 3).unwrap(), Placement::new(TileKind::Corner, 3).unwrap());
        let variants = Placement::with_variants(TileKind::Corner, 3, 4).unwrap();
        let layout = CornerLayout::new(3).unwrap();
        for (tx, ty) in [(0, 0), (-7, 3), (100, -100)] {
            let (col, row) = corner.map_tile(&m, tx, ty);
            let t = layout.tile_at(col, row);
            assert_eq!([t.nw, t.ne, t.sw, t.se], [m.v(tx, ty), m.v(tx + 1, ty), m.v(tx, ty + 1), m.v(tx + 1, ty + 1)]);
            assert_eq!(edge.map_tile(&m, tx, ty), WeiLayout::new(3).unwrap().position(m.tile(tx, ty)));
            // With variants: the same tile in the copy the mapping's variant picks.
            let (vc, vr) = variants.map_tile(&m, tx, ty);
            assert_eq!((vc % 9, vc / 9, vr), (col, m.variant(tx, ty, 4), row));
        }
    }
}
