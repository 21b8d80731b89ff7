//! One optimized 1024^2 Perlin Wang map, for instruction counting under callgrind.
use wangnoise::field::{Addressing, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
fn main() {
    let t = TilingSpec { colours: 2, tile_size: 256, band: None };
    let s = NoiseSpec::new(NoiseKind::by_name("perlin").unwrap(), 32, 1);
    let f = Field::new(&s, &Addressing::WangMap(t)).unwrap();
    let v = wangnoise::raster::render_region(&f, 0, 0, 1024, 1024, RenderPath::Optimized, None);
    println!("{}", v[12345]);
}
