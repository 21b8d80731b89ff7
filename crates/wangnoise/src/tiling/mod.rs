//! Edge colours, Wei's layout and tile mappings.

pub mod layout;
pub mod mapping;
pub mod pattern;

pub use layout::{Tile, WeiLayout, MAX_COLOURS};
pub use mapping::{MappingSpec, TileMapping, MAPPING_HELP};
