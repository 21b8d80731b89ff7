//! Composition of maps that share one Wang layout (the paper's §6): a function of the pixel
//! values of Wang maps, or of the pixel position with a period that divides the tile size, is
//! again a Wang map with the same layout. Recipes ([`recipe`]) name noises (fBm and turbulence
//! included), periodic patterns ([`pattern`]), color ramps and arithmetic ([`expr`]) on them.

pub mod expr;
pub mod pattern;
pub mod recipe;

pub use expr::Expr;
pub use pattern::Pattern;
pub use recipe::{Composed, Composer, NoiseLayer, Ramp, Recipe, RecipeTiling, Stop, Target};

/// Entry point of the recipe fuzz target (`fuzz/`) and its stable replay in `cargo test`:
/// check a recipe and, if it is accepted, evaluate it on a few pixels and estimate its memory.
/// Must return, never panic.
#[doc(hidden)]
pub fn fuzz_recipe(recipe: &Recipe) {
    if let Ok(c) = Composer::new(recipe) {
        let _ = c.estimate_bytes(1 << 20);
        if let Ok(v) = c.evaluate(Target::Unbounded { x0: -3, y0: 5, width: 4, height: 3 }) {
            assert_eq!(v.data.len(), 12 * c.channels(), "evaluated size");
        }
    }
}
