//! Edge colors, Wei's layout and tile mappings; corner tiles and their layout; Wang cubes.

pub mod corner;
pub mod cube;
pub mod layout;
pub mod mapping;
pub mod pattern;
pub mod placement;

pub use corner::{CornerLayout, CornerTile};
pub use cube::{Cube, CubeLayout, CubeMapping};
pub use layout::{Tile, WeiLayout, MAX_COLORS};
pub use mapping::{MappingSpec, TileMapping, MAPPING_HELP};
pub use placement::{check_variants, Placement, TileKind, MAX_VARIANTS};
