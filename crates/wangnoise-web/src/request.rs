//! What the page asks for: one JSON object naming the noise, the tile set and the tile mapping,
//! in the words of a map's sidecar (docs/formats.md) so that a viewer setting reads like the
//! sidecar of the map it shows.

use serde::Deserialize;
use wangnoise::field::{Fractal, NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::tiling::{MappingSpec, TileMapping};
use wangnoise_shaders::MappingParams;

/// The largest map side the page may ask for (a 4096^2 float map is 64 MiB, its chain 85 MiB,
/// and the periodic texture as much again).
pub const MAX_SIDE: u64 = 4096;

/// The request as the page writes it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// The sidecar's `noise` object: `{"kind": "perlin", "table": "seeded", ...,
    /// "fractal": {"mode": "fbm", "octaves": 4, "lacunarity": 2, "gain": 0.5}}`.
    pub noise: serde_json::Value,
    pub cell_size: u32,
    pub seed: u32,
    pub colors: u32,
    pub tile_size: u32,
    #[serde(default)]
    pub band: Option<u32>,
    /// A mapping as `wangnoise plane --mapping` takes it: pcg, md5, perm:N, bbs[:O:M],
    /// stochastic[:WxH].
    #[serde(default = "default_mapping")]
    pub mapping: String,
    /// Default: the noise seed (as `wangnoise plane --from` does).
    #[serde(default)]
    pub mapping_seed: Option<u32>,
}

fn default_mapping() -> String {
    "pcg".into()
}

/// A request checked and turned into the core's types.
#[derive(Debug, Clone)]
pub struct Plan {
    pub spec: NoiseSpec,
    pub tiling: TilingSpec,
    pub mapping_name: String,
    pub mapping: MappingParams,
}

impl Plan {
    pub fn side(&self) -> u64 {
        self.tiling.map_side()
    }

    /// The CPU's tile mapping.
    pub fn tile_mapping(&self) -> Result<TileMapping, String> {
        self.mapping.build().map_err(|e| e.to_string())
    }
}

/// Parses and checks a request; every error says which field and what is accepted.
pub fn parse(json: &str) -> Result<Plan, String> {
    let r: Request = serde_json::from_str(json).map_err(|e| format!("request: {e}"))?;
    let kind: NoiseKind = serde_json::from_value(r.noise.clone()).map_err(|e| {
        format!("noise: a known noise (\"kind\": one of {}) with its parameters ({e})", NoiseKind::NAMES.join(", "))
    })?;
    let fractal: Fractal = match r.noise.get("fractal") {
        Some(f) => serde_json::from_value(f.clone()).map_err(|e| {
            format!("noise.fractal: an object {{\"mode\", \"octaves\", \"lacunarity\", \"gain\"}} ({e})")
        })?,
        None => Fractal::default(),
    };
    let spec = NoiseSpec { noise: kind, cell_size: r.cell_size, seed: r.seed, fractal };
    let tiling = TilingSpec { colors: r.colors, tile_size: r.tile_size, band: r.band, ..TilingSpec::default() };
    tiling.layout().map_err(|e| e.to_string())?;
    if r.tile_size == 0 {
        return Err("tile_size 0: accepted: at least 1 pixel, a multiple of the cell size".into());
    }
    let side = tiling.map_side();
    if side > MAX_SIDE {
        return Err(format!(
            "a map of {side} x {side} pixels (K = {}, tile size {}) is more than the viewer's {MAX_SIDE} x {MAX_SIDE}: fewer colors or smaller tiles",
            r.colors, r.tile_size
        ));
    }
    let mapping_spec: MappingSpec = r.mapping.parse().map_err(|e: wangnoise::Error| e.to_string())?;
    let mapping = MappingParams::new(mapping_spec, r.colors, r.mapping_seed.unwrap_or(r.seed));
    let plan = Plan { spec, tiling, mapping_name: r.mapping, mapping };
    plan.tile_mapping()?;
    Ok(plan)
}

/// What the page builds its controls from: every noise with its default parameters (the
/// sidecar's `noise` object of `wangnoise generate NAME`), and the accepted words of each
/// parameter that takes one.
pub fn catalog() -> serde_json::Value {
    use wangnoise::noise::{WorleyMetric, WorleyOutput};
    let noises: serde_json::Map<String, serde_json::Value> = NoiseKind::NAMES
        .iter()
        .map(|n| {
            let kind = NoiseKind::by_name(n).expect("named noises exist");
            (n.to_string(), serde_json::to_value(kind).expect("noise kinds serialise"))
        })
        .collect();
    serde_json::json!({
        "noises": noises,
        "choices": {
            "table": ["seeded", "reference"],
            "gradients": ["isotropic", "cube"],
            "metric": WorleyMetric::NAMES,
            "output": WorleyOutput::NAMES,
            "mode": ["none", "fbm", "turbulence"],
        },
        "mappings": ["pcg", "md5", "perm:16", "bbs", "stochastic:16x16"],
        "max_side": MAX_SIDE,
    })
}
