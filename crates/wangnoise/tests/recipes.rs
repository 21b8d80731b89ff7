//! Recipes (the paper's §6): every shipped example is itself a Wang map: invariant 1 (the map
//! read through a tile mapping equals the recipe evaluated on the plane) and invariant 2
//! (seamless), for each channel. Plus the recipe checks that keep that true.

use wangnoise::analysis::{seam_stats, ImageRef};
use wangnoise::compose::{Composer, Recipe, Target};
use wangnoise::raster::WangSampler;
use wangnoise::tiling::{MappingSpec, TileMapping};

const EXAMPLES: [(&str, &str); 3] = [
    ("marble", include_str!("../../../recipes/marble.toml")),
    ("bricks", include_str!("../../../recipes/bricks.toml")),
    ("cobblestone", include_str!("../../../recipes/cobblestone.toml")),
];

fn composer(text: &str) -> Composer {
    let r: Recipe = toml::from_str(text).expect("recipe parses");
    Composer::new(&r).expect("recipe checks")
}

fn error(text: &str) -> String {
    let r: Recipe = match toml::from_str(text) {
        Ok(r) => r,
        Err(e) => return e.to_string(),
    };
    Composer::new(&r).unwrap_err().to_string()
}

#[test]
fn every_example_is_a_wang_map_invariants_1_and_2() {
    for (name, text) in EXAMPLES {
        let c = composer(text);
        assert_eq!(c.recipe().name, name);
        assert_eq!(c.channels(), 3, "{name} writes RGB");
        let t = c.tiling();
        let map = c.evaluate(Target::Map).unwrap();
        let side = t.map_side() as usize;
        assert_eq!((map.width, map.height, map.data.len()), (side, side, side * side * 3));
        assert!(map.data.iter().all(|v| v.is_finite()), "{name}");
        let s = t.tile_size as i64;
        for (spec, seed) in [(MappingSpec::Pcg, 3), (MappingSpec::Perm { n: 32 }, 4)] {
            let mapping = TileMapping::new(&spec, t.colors, seed).unwrap();
            // Invariant 1, bit for bit, on a region that straddles the origin.
            let (x0, y0, w, h) = (-3 * s, -2 * s, 6 * s as usize, 5 * s as usize);
            let assembled = WangSampler::new(&map.data, 3, &t, &mapping).unwrap().region(x0, y0, w, h);
            let direct = c.evaluate(Target::Plane { mapping: &mapping, x0, y0, width: w, height: h }).unwrap();
            assert!(assembled == direct.data, "{name} {spec}: map read through the mapping != plane");
            // Invariant 2 on every channel.
            for ch in 0..3 {
                let plane: Vec<f32> = assembled.iter().skip(ch).step_by(3).copied().collect();
                let st = seam_stats(ImageRef::new(&plane, w, h).unwrap(), s as usize, x0, y0).unwrap();
                assert!(st.seamless(1.5), "{name} {spec} channel {ch}: {st:?}");
            }
        }
        // Evaluating twice gives the same bytes (invariant 7).
        assert!(c.evaluate(Target::Map).unwrap() == map);
    }
}

#[test]
fn unbounded_target_is_the_texture_without_tiling() {
    let c = composer(EXAMPLES[0].1);
    let side = c.tiling().map_side() as usize;
    let u = c.evaluate(Target::Unbounded { x0: 0, y0: 0, width: side, height: side }).unwrap();
    let m = c.evaluate(Target::Map).unwrap();
    assert_eq!(u.data.len(), m.data.len());
    // Inner lattice points keep their own keys, so most pixels agree; the edge-keyed ones do
    // not (the map's edges are keyed by color).
    let differ = u.data.iter().zip(&m.data).filter(|(a, b)| a != b).count();
    assert!(differ > 0 && differ < u.data.len(), "{differ}");
}

const BASE: &str = r##"
name = "t"
output = "OUT"
[tiling]
colors = 2
tile_size = 64
[noises.n]
noise = "perlin"
cell_size = 16
[patterns.p]
kind = "bricks"
width = 32
height = 16
[ramps.r]
stops = [{ at = 0.0, color = "#000000" }, { at = 1.0, color = "#ffffff" }]
[values]
v = "n * 2"
"##;

fn with_output(out: &str) -> String {
    BASE.replace("OUT", out)
}

#[test]
fn expressions_are_typed_and_names_resolved() {
    let c = composer(&with_output("v + p"));
    assert_eq!(c.channels(), 1, "a scalar recipe writes grey");
    assert_eq!(composer(&with_output("r(v) * 0.5 + #102030")).channels(), 3);
    assert_eq!(composer(&with_output("luma(rgb(n, p, 1))")).channels(), 1);
    for (out, needle) in [
        ("q", "'q'"),
        ("r", "is a ramp"),
        ("r(#ffffff)", "scalar, not a color"),
        ("sin(1, 2)", "takes 1 argument"),
        ("foo(n)", "is not a function"),
        ("luma(n)", "takes a color"),
        ("n +", "ends where a value"),
    ] {
        let e = error(&with_output(out));
        assert!(e.contains(needle), "{out}: {e}");
    }
    let e = error(&with_output("v").replace("v = \"n * 2\"", "v = \"w\"\nw = \"v + 1\""));
    assert!(e.contains("depends on itself"), "{e}");
}

#[test]
fn recipes_refuse_what_would_break_the_layout() {
    // A pattern whose period does not divide the tile.
    let e = error(&with_output("p").replace("width = 32", "width = 48"));
    assert!(e.contains("'p'") && e.contains("does not divide the tile size 64"), "{e}");
    // A noise whose cells do not divide the tile.
    let e = error(&with_output("n").replace("cell_size = 16", "cell_size = 24"));
    assert!(e.contains("'n'") && e.contains("multiple of the cell size"), "{e}");
    // A parameter the noise lacks; fractal settings without a fractal.
    let e = error(&with_output("n").replace("cell_size = 16", "cell_size = 16\npoints = 3"));
    assert!(
        e.contains("points is a parameter of worley, not of perlin; parameters of perlin: table, gradients"),
        "{e}"
    );
    let e = error(&with_output("n").replace("cell_size = 16", "cell_size = 16\noctaves = 3"));
    assert!(e.contains("fractal"), "{e}");
    // Unknown fields are refused by name.
    let e = error(&with_output("n").replace("cell_size = 16", "cell_size = 16\ncellsize = 3"));
    assert!(e.contains("unknown parameter cellsize; parameters of perlin: cell_size, seed,"), "{e}");
    // Names may not shadow functions or each other.
    let e = error(&with_output("n").replace("[values]\nv", "[values]\nsin"));
    assert!(e.contains("built-in"), "{e}");
    let e = error(&with_output("n").replace("[values]\nv", "[values]\nn"));
    assert!(e.contains("names both"), "{e}");
    let e = error(&with_output("r(n)").replace("at = 1.0", "at = -1.0"));
    assert!(e.contains("increasing"), "{e}");
}

#[test]
fn seeds_derive_from_the_recipe_seed() {
    let a = composer(&with_output("n"));
    let b = composer(&with_output("n").replace("name = \"t\"", "name = \"t\"\nseed = 5"));
    let seed = |c: &Composer| c.noise_specs().next().unwrap().1.seed;
    assert_ne!(seed(&a), seed(&b));
    assert_eq!(seed(&a), seed(&composer(&with_output("n + 0"))));
}
