//! The shader sources for a plan: `wangnoise shader --lang wgsl` and `--lang glsl-es` of the same
//! parameters, so the page's sampler reads the map it generated with the same constants.

use crate::request::Plan;
use wangnoise_shaders::{export_plane, Lang};

/// The include for `lang` that `wangnoise shader --lang LANG` prints for these parameters
/// (with `--from` a sidecar of the same map, the description line names that source instead).
pub fn include(plan: &Plan, lang: Lang) -> Result<String, String> {
    export_plane(lang, &plan.spec, plan.tiling, &plan.mapping, &plan.mapping_name, "the viewer's parameters")
}
