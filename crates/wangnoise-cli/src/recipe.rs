//! Recipes on the command line: reading the TOML file, `generate --recipe`, and the sidecar of
//! a composed map.

use crate::generate::GenerateArgs;
use crate::output::{check_finite, check_sidecar_slot, create_parent, noise_json, refuse_inputs};
use crate::CliError;
use std::path::Path;
use wangnoise::compose::{Composed, Composer, Recipe, Target};
use wangnoise_io::{Format, MapImage, Sidecar, ValueRange};

/// Parse recipe text (`what` names it in messages).
pub fn parse(text: &str, what: &str) -> Result<Composer, CliError> {
    let recipe: Recipe = toml::from_str(text).map_err(|e| CliError(format!("{what}: not a valid recipe: {e}")))?;
    Composer::new(&recipe).map_err(|e| CliError(format!("{what}: {e}")))
}

/// The recipes of `recipes/`, shipped inside the binary so `--recipe marble` works from any
/// folder.
pub const BUILTIN: [(&str, &str); 3] = [
    ("marble", include_str!("../../../recipes/marble.toml")),
    ("bricks", include_str!("../../../recipes/bricks.toml")),
    ("cobblestone", include_str!("../../../recipes/cobblestone.toml")),
];

/// The text of a built-in recipe.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, text)| *text)
}

/// Read and check a recipe: a built-in one by name (`marble`), else a TOML file.
pub fn load(arg: &Path) -> Result<Composer, CliError> {
    if let Some(text) = arg.to_str().and_then(builtin) {
        return parse(text, &format!("built-in recipe {}", arg.display()));
    }
    let text = std::fs::read_to_string(arg).map_err(|e| {
        let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
        CliError(format!(
            "--recipe {}: cannot read it as a file ({e}); accepted: a recipe file (TOML) or a built-in recipe: {}",
            arg.display(),
            names.join(", ")
        ))
    })?;
    parse(&text, &arg.display().to_string())
}

/// The sidecar's `noise` object of a composed map: `kind` "recipe", the recipe as written, and
/// every noise it renders with all of its parameters.
pub fn noise_object(c: &Composer) -> serde_json::Value {
    let layers: serde_json::Map<String, serde_json::Value> = c
        .noise_specs()
        .map(|(name, spec, band)| {
            let t = c.tiling();
            let band = band.unwrap_or(spec.noise.reach().min_band());
            let v = serde_json::json!({
                "noise": noise_json(spec), "seed": spec.seed, "cell_size": spec.cell_size, "band": band,
                "tile_size": t.tile_size, "colors": t.colors,
            });
            (name.clone(), v)
        })
        .collect();
    serde_json::json!({
        "kind": "recipe",
        "name": c.recipe().name,
        "recipe": serde_json::to_value(c.recipe()).expect("recipes serialise"),
        "layers": layers,
    })
}

/// The sidecar of a composed map in `format` with value range `range`. `cell_size` is the
/// common divisor of the noises' cells and `band` 0: each layer's own is in `noise.layers`.
pub fn sidecar(c: &Composer, format: Format, range: ValueRange) -> Result<Sidecar, CliError> {
    let t = c.tiling();
    let side = t.map_side() as u32;
    let mut s = Sidecar::new(
        noise_object(c),
        c.recipe().seed,
        t.colors,
        t.tile_size,
        c.common_cell(),
        0,
        side,
        side,
        format,
        range,
    )?;
    s.extra.insert("recipe".into(), serde_json::Value::from(c.recipe().name.clone()));
    Ok(s)
}

/// Write a composed map and its sidecar.
pub fn write(path: &Path, c: &Composer, map: Composed, format: Format, range: ValueRange) -> Result<(), CliError> {
    let img = MapImage::new(map.width, map.height, map.channels, map.data)?;
    create_parent(path)?;
    wangnoise_io::write_map(path, &img, &sidecar(c, format, range)?, format)?;
    Ok(())
}

/// `wangnoise generate --recipe FILE`.
pub fn generate(file: &Path, a: &GenerateArgs) -> Result<(), CliError> {
    let given = a.noise_args.given_flags();
    if !given.is_empty() {
        return Err(CliError(format!(
            "{} cannot be used with --recipe: the recipe sets each noise's parameters",
            given.join(", ")
        )));
    }
    let c = load(file)?;
    let texture = crate::texture::plan(&a.mip, &a.output, &c.tiling(), c.channels(), a.limit.bytes())?;
    let texture_out = crate::texture::is_texture(&a.output);
    let format = crate::texture::image_format(&a.output, a.format)?;
    refuse_inputs(&[&a.output, &wangnoise_io::sidecar_path_for(&a.output)], &[file])?;
    let note = check_sidecar_slot(&a.output, a.force)?;
    let side = c.tiling().map_side();
    // The recipe's own estimate counts an encoder copy of 4 bytes a sample; EXR needs more.
    let extra = format.bytes_per_sample().saturating_sub(8) * side * side * c.channels() as u64;
    let bytes = c.estimate_bytes(side * side).saturating_add(extra);
    if bytes > a.limit.bytes() {
        let what = format!("the composed Wang map of {side}x{side} pixels ({} noises)", c.noise_specs().count());
        return Err(wangnoise::Error::TooLarge { what, bytes, limit: a.limit.bytes() }.into());
    }
    let map = c.evaluate(Target::Map)?;
    check_finite(&map.data, &format!("recipe {}", c.recipe().name))
        .map_err(|e| CliError(format!("{e}: a division by zero, or a value too large for 32-bit floats?")))?;
    let range = match a.range {
        crate::output::RangeArg::Nominal => {
            let (lo, hi) = c.range();
            ValueRange::new(lo, hi)?
        }
        crate::output::RangeArg::Measured => ValueRange::measure(&map.data)?,
    };
    if texture_out {
        let channels = map.channels;
        let base = sidecar(&c, format, range)?;
        crate::texture::write(&a.output, map.data, channels, &c.tiling(), &base, range, &texture)?;
    } else {
        write(&a.output, &c, map, format, range)?;
    }
    if let Some(note) = note {
        eprintln!("{note}");
    }
    let channels = if c.channels() == 3 { "RGB" } else { "grey" };
    say!(
        "wrote {} ({channels}, recipe {}) and {}",
        a.output.display(),
        c.recipe().name,
        wangnoise_io::sidecar_path_for(&a.output).display()
    )?;
    Ok(())
}
