//! Composition of maps that share one Wang layout (the paper's §6): a function of the pixel
//! values of Wang maps, or of the pixel position with a period that divides the tile size, is
//! again a Wang map with the same layout. Recipes ([`recipe`]) name noises (fBm and turbulence
//! included), periodic patterns ([`pattern`]), colour ramps and arithmetic ([`expr`]) on them.

pub mod expr;
pub mod pattern;
pub mod recipe;

pub use expr::Expr;
pub use pattern::Pattern;
pub use recipe::{Composed, Composer, NoiseLayer, Ramp, Recipe, RecipeTiling, Stop, Target};
