//! Embedding: a game's height field from the infinite Wang plane. The chunk around the player
//! (far from the origin by default) is sampled as a batch of points with 4-octave fBm and
//! printed as ASCII relief. Run: `cargo run --release -p wangnoise --example terrain [X Y]`
use wangnoise::raster::sample_points;
use wangnoise::{Addressing, Field, Fractal, FractalMode, MappingSpec, NoiseKind, NoiseSpec, TilingSpec};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse()).collect::<Result<_, _>>()?;
    let (x0, y0) = match args[..] {
        [x, y] => (x, y),
        [] => (1.0e6, -2.5e5),
        _ => return Err("usage: terrain [X Y] (pixel coordinates of the chunk's corner)".into()),
    };

    // One field for the whole world: 64-pixel cells, tiles of 256 pixels, 2 edge colors.
    let mut noise = NoiseSpec::new(NoiseKind::by_name("perlin")?, 64, 2024);
    noise.fractal = Fractal { mode: FractalMode::Fbm, octaves: 4, lacunarity: 2, gain: 0.5 };
    let tiling = TilingSpec { tile_size: 256, ..TilingSpec::default() };
    let field = Field::new(&noise, &Addressing::wang_plane(tiling, &MappingSpec::Pcg, 2024)?)?;

    // A chunk of 72 x 24 characters, 8 pixels a column and 16 a row (characters are tall).
    let (w, h) = (72usize, 24usize);
    let xs: Vec<f64> = (0..w * h).map(|i| x0 + (i % w) as f64 * 8.0).collect();
    let ys: Vec<f64> = (0..w * h).map(|i| y0 + (i / w) as f64 * 16.0).collect();
    let mut heights = vec![0.0f32; w * h];
    sample_points(&field, &xs, &ys, &mut heights)?; // all threads, same values as field.sample

    const RELIEF: &[u8] = b"~~-.:=+*#%@"; // water, shore, hills, peaks
    for row in heights.chunks(w) {
        let line: String = row
            .iter()
            .map(|v| {
                let t = ((v * 1.5 + 1.0) / 2.0).clamp(0.0, 0.999); // fBm rarely leaves [-2/3, 2/3]
                RELIEF[(t * RELIEF.len() as f32) as usize] as char
            })
            .collect();
        println!("{line}");
    }
    Ok(())
}
