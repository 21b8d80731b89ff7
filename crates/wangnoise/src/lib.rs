//! # wangnoise
//!
//! Procedural noise that covers the infinite plane without repeating, from a small texture: the
//! noise functions write the complete set of `K^4` Wang tiles into one map in Wei's layout, and
//! a tile mapping lays those tiles on the plane (Kirillov 2018, "Non-periodic Tiling of
//! Procedural Noise Functions").
//!
//! Data flows one way: parameters -> [`address`] -> [`noise`] -> [`raster`] -> image buffer.
//! This crate does no I/O.

pub mod address;
#[cfg(feature = "analysis")]
pub mod analysis;
#[cfg(feature = "recipes")]
pub mod compose;
pub mod error;
pub mod hash;
pub mod noise;
pub mod tiling;

pub use error::{Error, Result};
pub mod field;
pub mod raster;
pub mod simd;
pub mod solid;

pub use field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
