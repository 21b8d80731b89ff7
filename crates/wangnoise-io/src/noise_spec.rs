//! The sidecar's `noise` object and the [`NoiseSpec`] it describes. Every face of the project
//! (the CLI, the Python package) writes and reads this object through these two functions, so
//! a map made by one is described the same way as a map made by another.
//!
//! The object is the noise kind with its parameters, exactly as `NoiseKind` serialises
//! (`{"kind": "perlin", "table": "seeded"}`), plus the fractal settings under `fractal`.
//! The cell size and seed live in the sidecar's own top-level fields.

use serde_json::Value;
use wangnoise::field::{Fractal, NoiseKind, NoiseSpec};

use crate::error::{IoError, Result};
use crate::sidecar::Sidecar;

/// The sidecar's `noise` object: the kind with its parameters and the fractal settings.
pub fn noise_json(spec: &NoiseSpec) -> Value {
    let mut v = serde_json::to_value(&spec.noise).expect("noise kinds serialise");
    if let Value::Object(m) = &mut v {
        m.insert("fractal".into(), serde_json::to_value(spec.fractal).expect("fractal serialises"));
    }
    v
}

/// The noise spec a `noise` object describes, with the sidecar's cell size and seed.
/// Errors name the field (`noise` or `noise.fractal`) and what was wrong with it.
pub fn spec_from_json(noise: &Value, cell_size: u32, seed: u32) -> Result<NoiseSpec> {
    let kind: NoiseKind = serde_json::from_value(noise.clone()).map_err(|e| {
        IoError::field(
            "noise",
            short(noise),
            format!("a known noise (\"kind\": one of {}) with its parameters ({e})", NoiseKind::NAMES.join(", ")),
        )
    })?;
    let fractal = noise.get("fractal").ok_or_else(|| {
        IoError::field("noise.fractal", "missing", "an object {\"mode\", \"octaves\", \"lacunarity\", \"gain\"}")
    })?;
    let fractal: Fractal = serde_json::from_value(fractal.clone()).map_err(|e| {
        IoError::field(
            "noise.fractal",
            short(fractal),
            format!("an object {{\"mode\", \"octaves\", \"lacunarity\", \"gain\"}} ({e})"),
        )
    })?;
    Ok(NoiseSpec { noise: kind, cell_size, seed, fractal })
}

/// The noise spec of a map, from its sidecar.
pub fn spec_from_sidecar(sidecar: &Sidecar) -> Result<NoiseSpec> {
    spec_from_json(&sidecar.noise, sidecar.cell_size, sidecar.seed)
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 80 {
        format!("{}...", s.chars().take(77).collect::<String>())
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;
    use wangnoise::field::FractalMode;

    #[test]
    fn round_trips_every_noise() {
        for name in NoiseKind::NAMES {
            let mut spec = NoiseSpec::new(NoiseKind::by_name(name).unwrap(), 8, 3);
            spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: 3, lacunarity: 2, gain: 0.5 };
            let v = noise_json(&spec);
            assert_eq!(v["kind"], json!(name));
            assert_eq!(v["fractal"]["mode"], json!("fbm"));
            assert_eq!(spec_from_json(&v, 8, 3).unwrap(), spec);
        }
    }

    #[test]
    fn errors_name_the_field() {
        let e = spec_from_json(&json!({"kind": "simplex"}), 8, 0).unwrap_err().to_string();
        assert!(e.contains("`noise`") && e.contains("simplex") && e.contains("perlin-xor"), "{e}");
        let e = spec_from_json(&json!({"kind": "perlin-xor"}), 8, 0).unwrap_err().to_string();
        assert!(e.contains("`noise.fractal` is missing"), "{e}");
        let e = spec_from_json(&json!({"kind": "perlin-xor", "fractal": {"mode": "fbm"}}), 8, 0).unwrap_err();
        assert!(e.to_string().contains("`noise.fractal`"), "{e}");
    }
}
