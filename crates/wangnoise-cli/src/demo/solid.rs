//! The gallery's solid noise section (issue 17): slices of turbulence on the Wang solid, and a
//! marble block carved from it beside the same marble carved from a periodic block of equal
//! memory (both read from their stored volumes, 8 MiB each).

use super::gallery::Section;
use super::picture::Shown;
use super::{note, Ctx};
use crate::CliError;
use wangnoise::analysis::{repetition_indices, ImageRef, RepetitionParams};
use wangnoise::field::{Fractal, FractalMode, NoiseKind, NoiseSpec, TilingSpec};
use wangnoise::solid::volume::{render_cube_map, render_volume, CubeSampler};
use wangnoise::solid::{Addressing3, Field3};
use wangnoise::tiling::{CubeMapping, MappingSpec};

/// 64 cubes of 32 voxels: a 128^3 cube map, as much memory as a 128^3 periodic block.
const TILING: TilingSpec = TilingSpec::edge(2, 32);
/// Each slice: 512 x 512 voxels, 4 x 4 periods of the periodic block.
const N: usize = 512;

/// Pixels a voxel: each cut is drawn at twice the voxel resolution, 256 voxels across.
const SCALE: f32 = 2.0;

/// Marble (Perlin 1985): stripes along x bent by turbulence, as white stone with grey veins.
fn marble(x: usize, t: f32) -> [u8; 3] {
    let s = (std::f32::consts::TAU * (x as f32 / 96.0 + 1.2 * t)).sin();
    let v = (0.5 + 0.5 * s).powf(0.35);
    let (light, vein) = ([236.0, 232.0, 224.0], [72.0, 78.0, 96.0]);
    [0, 1, 2].map(|c| (vein[c] + (light[c] - vein[c]) * v) as u8)
}

/// The value at point `p` (voxels; voxel `i` has its centre at `i + 0.5`) interpolated
/// trilinearly from the voxels `v` gives.
fn trilinear(v: &dyn Fn(i64, i64, i64) -> f32, p: [f32; 3]) -> f32 {
    let q = p.map(|c| c - 0.5);
    let i = q.map(|c| c.floor());
    let f = [0, 1, 2].map(|a| q[a] - i[a]);
    let i = i.map(|c| c as i64);
    let mut acc = 0.0;
    for corner in 0..8 {
        let d = [corner & 1, corner >> 1 & 1, corner >> 2 & 1];
        let w: f32 = (0..3).map(|a| if d[a] == 1 { f[a] } else { 1.0 - f[a] }).product();
        acc += w * v(i[0] + d[0] as i64, i[1] + d[1] as i64, i[2] + d[2] as i64);
    }
    acc
}

pub(super) fn solid(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin")?, 8, 11);
    spec.fractal = Fractal { mode: FractalMode::Turbulence, octaves: 3, lacunarity: 2, gain: 0.5 };
    let side = TILING.map_side() as usize;
    let map = render_cube_map(&Field3::new(&spec, Addressing3::WangMap(TILING))?, &TILING);
    let periodic =
        render_volume(&Field3::new(&spec, Addressing3::Periodic { period: side as u32 })?, [0; 3], [side; 3]);
    let mapping = CubeMapping::new(&MappingSpec::Pcg, TILING.colors, spec.seed)?;
    let wang = CubeSampler::new(&map, &TILING, &mapping)?;
    let stored = |x: usize, y: usize, z: usize| periodic[((z % side) * side + y % side) * side + x % side];

    // Two cuts through each block: the plane z = 40, and the oblique plane z = y / 2 + 7 (in
    // voxels), each point filtered trilinearly from the 8 stored voxels around it, read at their
    // own places in the solid (so the filter never reads across a face into the wrong cube).
    let cut = |v: &dyn Fn(i64, i64, i64) -> f32, oblique: bool| -> Vec<f32> {
        (0..N * N)
            .map(|k| {
                let (x, y) = ((k % N) as f32 / SCALE, (k / N) as f32 / SCALE);
                trilinear(v, [x, y, if oblique { y / 2.0 + 7.0 } else { 40.0 }])
            })
            .collect()
    };
    let s = side as i64;
    let stored =
        |x: i64, y: i64, z: i64| stored(x.rem_euclid(s) as usize, y.rem_euclid(s) as usize, z.rem_euclid(s) as usize);
    let wang_voxel = |x: i64, y: i64, z: i64| wang.voxel(x, y, z);
    let mut sec = Section::new(
        "Solid noise on Wang cubes",
        &format!(
            "Perlin turbulence ({} octaves from {} voxels, seed {}) in 3D. The Wang solid is read from the cube \
             map of all 64 cubes of {} voxels (2 face colors, {side}^3 float32 voxels, 8 MiB) through the pcg cube \
             mapping; the periodic block holds the same noise in {side}^3 voxels (8 MiB) and repeats. Each picture \
             is a {N}x{N} cut through the block, 256 voxels across (filtered trilinearly from the stored voxels): z = 40, or the oblique plane z = y/2 + 7 (which crosses cube faces \
             along x, y and z). Marble: stripes along x bent by 3 x the turbulence (Perlin 1985). The repetition \
             index is the highest correlation of a cut with a shifted copy of itself (offsets of at least 16 \
             voxels, 32 pixels; 1 = an exact repeat; docs/analysis.md).",
            spec.fractal.octaves, spec.cell_size, spec.seed, TILING.tile_size
        ),
    );
    let mut figures = Vec::new();
    for (name, oblique) in [("z40", false), ("oblique", true)] {
        let (w, p) = (cut(&wang_voxel, oblique), cut(&stored, oblique));
        let imgs = [ImageRef::new(&p, N, N)?, ImageRef::new(&w, N, N)?];
        let reps = repetition_indices(&imgs, RepetitionParams::half_window(N, N, 16.0 * SCALE as f64))?;
        for (label, data, rep) in [("periodic", &p, &reps[0]), ("wang", &w, &reps[1])] {
            let shown = Shown::measured(data)?;
            let grey = ctx.png_grey(&format!("solid/turbulence-{name}-{label}.png"), N, N, &shown.grey8(data))?;
            let rgb: Vec<u8> = (0..N * N).flat_map(|k| marble(k % N, data[k])).collect();
            let stone = ctx.png_rgb(&format!("solid/marble-{name}-{label}.png"), N, N, &rgb)?;
            let what = if label == "wang" { "Wang solid (cube map, pcg)" } else { "periodic block" };
            let index = format!("{:.3} at offset ({}, {})", rep.index, rep.offset.0, rep.offset.1);
            note(ctx, "solid noise", &format!("repetition index: {what}, cut {name}"), index.clone(), "8 MiB");
            figures.push((grey, stone, format!("{what}, cut {name}: repetition index {index}; {}", shown.note())));
        }
    }
    for pair in figures.chunks(2) {
        let row: Vec<(&str, &str)> = pair.iter().map(|(_, stone, c)| (stone.as_str(), c.as_str())).collect();
        sec.side_by_side(&row);
        let row: Vec<(&str, &str)> = pair.iter().map(|(grey, _, c)| (grey.as_str(), c.as_str())).collect();
        sec.side_by_side(&row);
    }
    sec.params(
        &serde_json::to_string_pretty(&serde_json::json!({
            "noise": wangnoise_io::noise_json(&spec), "seed": spec.seed, "cell_size": spec.cell_size,
            "colors": TILING.colors, "tile_size": TILING.tile_size, "mapping": "pcg",
            "commands": [
                "wangnoise cube-map perlin --fractal turbulence --octaves 3 --cell-size 8 --seed 11 -o cubes.npy",
                "wangnoise volume --from cubes.json --cubes 16x16x2 -o solid.npy",
            ],
        }))
        .map_err(|e| CliError(e.to_string()))?,
    );
    ctx.gallery.push(sec);
    Ok(())
}
