//! # wangnoise
//!
//! Procedural noise that covers the infinite plane without repeating, from a small texture: the
//! noise functions write the complete set of `K^4` Wang tiles into one map in Wei's layout, and
//! a tile mapping lays those tiles on the plane (Kirillov 2018, "Non-periodic Tiling of
//! Procedural Noise Functions").
//!
//! Data flows one way: parameters -> [`address`] -> [`noise`] -> [`raster`] -> image buffer.
//! This crate does no I/O.
//!
//! # Sampling the infinite plane
//!
//! A game asks for noise at any point; the Wang plane answers without seams or a period:
//!
//! ```
//! use wangnoise::{Addressing, Field, MappingSpec, NoiseKind, NoiseSpec, TilingSpec};
//!
//! let noise = NoiseSpec::new(NoiseKind::by_name("perlin")?, 32, 7); // 32-pixel cells, seed 7
//! let plane = Addressing::wang_plane(TilingSpec::default(), &MappingSpec::Pcg, 7)?;
//! let field = Field::new(&noise, &plane)?;
//! let height = field.sample(1_000_000.5, -42.5); // pixel coordinates, as f64
//! assert!(height.is_finite());
//! # Ok::<(), wangnoise::Error>(())
//! ```
//!
//! # The texture a shader reads
//!
//! The same values come from one small map holding every tile (Wei's layout), read through the
//! tile mapping: on the CPU with [`raster::WangSampler`], on the GPU with the shader library.
//! Map pixel `(x, y)` is the point `(x + 0.5, y + 0.5)`, and both agree bit for bit:
//!
//! ```
//! use wangnoise::raster::{render_map, WangSampler};
//! use wangnoise::tiling::TileMapping;
//! use wangnoise::{Addressing, Field, MappingSpec, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
//!
//! let (noise, tiling) = (NoiseSpec::new(NoiseKind::by_name("perlin")?, 32, 7), TilingSpec::default());
//! let map = render_map(&Field::new(&noise, &Addressing::WangMap(tiling))?, &tiling, RenderPath::Optimized, None);
//! assert_eq!(map.len(), 512 * 512); // 16 tiles of 128 x 128 pixels
//! let mapping = TileMapping::new(&MappingSpec::Pcg, tiling.colors, 7)?;
//! let texture = WangSampler::new(&map, 1, &tiling, &mapping)?;
//! let direct = Field::new(&noise, &Addressing::WangPlane(tiling, mapping.clone()))?;
//! assert_eq!(texture.nearest(1_000_000, -43, 0), direct.sample(1_000_000.5, -42.5));
//! # Ok::<(), wangnoise::Error>(())
//! ```
//!
//! Features (both on by default): `analysis` (spectra, histograms, repetition; pulls rustfft)
//! and `recipes` (the `compose` module). `default-features = false` leaves the noise.

#![warn(missing_docs)]

pub mod address;
pub mod address3;
#[cfg(feature = "analysis")]
pub mod analysis;
#[cfg(feature = "recipes")]
pub mod compose;
pub mod error;
pub mod hash;
pub mod noise;
pub mod params;
pub mod tiling;

pub use error::{Error, Param, Result};
pub mod field;
pub mod raster;
pub mod simd;
pub mod solid;

pub use field::{
    Addressing, AddressingName, Field, Fractal, FractalMode, LoweredAddress, LoweredField, LoweredLayer, NoiseKind,
    NoiseSpec, RenderPath, TilingSpec,
};
pub use tiling::MappingSpec;
