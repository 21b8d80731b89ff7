//! The shader sources for a plan: `wangnoise shader --lang wgsl` and `--lang glsl-es` of the same
//! parameters, so the page's sampler reads the map it generated with the same constants.

use crate::request::Plan;
use wangnoise_shaders::export::plane_program;
use wangnoise_shaders::{export, plane_options, Lang, Tables};

/// Where the viewer binds the table texture: group 1, binding 0 (group 0 holds the view's
/// uniforms and textures). The CLI's `--tables-binding 1:0` gives the same include.
pub const TABLES: Tables = Tables::Texture { group: 1, binding: 0 };

/// The include for `lang` that `wangnoise shader --lang LANG --tables-binding 1:0` prints for
/// these parameters (with `--from` a sidecar of the same map, the description line names that
/// source instead).
pub fn include(plan: &Plan, lang: Lang) -> Result<String, String> {
    let opts =
        plane_options(&plan.spec, plan.tiling, &plan.mapping, &plan.mapping_name, "the viewer's parameters", TABLES)?;
    export(lang, &opts)
}

/// The table texture's texels (rows of [`wangnoise_shaders::TABLE_WIDTH`] uint32) and its
/// row count: what `--tables-out` writes.
pub fn tables(plan: &Plan) -> Result<(Vec<u32>, u32), String> {
    Ok(wangnoise_shaders::specialise::table_texels(&plane_program(&plan.spec, plan.tiling, &plan.mapping)?))
}
