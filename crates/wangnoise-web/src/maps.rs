//! The textures the viewer shows: the Wang map with its mip chain, and beside it the periodic
//! texture of equal memory (the same noise, `period` = the map's side, repeated plainly) with
//! its chain. Both come from the core exactly as `wangnoise generate --mips` makes them.

use crate::request::Plan;
use wangnoise::field::{Addressing, Field, RenderPath};
use wangnoise::raster::{mip_level_count, render_map, render_region, MipChain};

/// Both chains, each level `side >> l` texels square, one float a texel, levels concatenated.
pub struct Maps {
    pub side: usize,
    pub levels: u32,
    pub wang: Vec<f32>,
    pub periodic: Vec<f32>,
    /// Measured min and max of the Wang map's level 0 (the page scales the view to it).
    pub range: (f32, f32),
}

/// The Wang map of `plan` (every K^4 tile in Wei's layout), as `wangnoise generate` renders it.
pub fn wang_map(plan: &Plan) -> Result<Vec<f32>, String> {
    let field = Field::new(&plan.spec, &Addressing::WangMap(plan.tiling)).map_err(|e| e.to_string())?;
    Ok(render_map(&field, &plan.tiling, RenderPath::Optimized, None))
}

/// The periodic texture of the same noise and size: repeats every `side` pixels.
pub fn periodic_map(plan: &Plan) -> Result<Vec<f32>, String> {
    let side = plan.side() as usize;
    let field = Field::new(&plan.spec, &Addressing::Periodic { period: side as u32 }).map_err(|e| e.to_string())?;
    Ok(render_region(&field, 0, 0, side, side, RenderPath::Optimized, None))
}

fn concat(chain: MipChain) -> Vec<f32> {
    chain.into_levels().concat()
}

/// Both textures with all their levels (`wangnoise generate --mips` makes the same chain).
pub fn build(plan: &Plan) -> Result<Maps, String> {
    let side = plan.side() as usize;
    let levels = mip_level_count(plan.tiling.tile_size);
    let wang = wang_map(plan)?;
    let periodic = periodic_map(plan)?;
    if let Some(i) = wang.iter().chain(&periodic).position(|v| !v.is_finite()) {
        return Err(format!("the noise wrote a non-finite value (sample {i}); nothing to show"));
    }
    let range = wang.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let wang = concat(MipChain::new(wang, 1, &plan.tiling, Some(levels)).map_err(|e| e.to_string())?);
    // The periodic chain is the same box reduction: a box level of a texture that repeats
    // every `side` texels repeats every `side >> l`.
    let periodic = concat(MipChain::new(periodic, 1, &plan.tiling, Some(levels)).map_err(|e| e.to_string())?);
    Ok(Maps { side, levels, wang, periodic, range })
}
