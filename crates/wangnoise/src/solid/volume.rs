//! Volumes: blocks of voxels of a [`Field3`] filled in parallel, the whole cube map, and the
//! solid read back from the map through a cube mapping ([`CubeSampler`], invariant 1's CPU
//! side in 3D). Voxels are stored x fastest, then y, then z (an array of shape `(z, y, x)`).

use super::Field3;
use crate::error::{Error, Result};
use crate::field::TilingSpec;
use crate::tiling::{CubeLayout, CubeMapping};
use rayon::prelude::*;

/// Bytes a volume of `size` voxels needs: the f32 buffer plus the encoder's copy (as
/// [`crate::raster::estimate_bytes`] for planes).
pub fn estimate_volume_bytes(size: [u64; 3]) -> u64 {
    size.iter().fold(8u64, |acc, &n| acc.saturating_mul(n))
}

/// Refuse a volume whose estimate exceeds `limit`, before any work starts.
pub fn check_volume_memory(what: &str, size: [u64; 3], limit: u64) -> Result<()> {
    let bytes = estimate_volume_bytes(size);
    if bytes > limit {
        let [x, y, z] = size;
        return Err(Error::TooLarge { what: format!("{what} of {x}x{y}x{z} voxels"), bytes, limit });
    }
    Ok(())
}

/// Side of the cube map in voxels: `K^2 S`.
pub fn cube_map_side(tiling: &TilingSpec) -> u64 {
    tiling.map_side()
}

/// The `size` block of voxels from `origin`, row by row ([`Field3::fill_row`], each voxel equal
/// to [`Field3::sample_voxel`]): each depends only on its own coordinates, so any thread count
/// gives the same values.
pub fn render_volume(field: &Field3, origin: [i64; 3], size: [usize; 3]) -> Vec<f32> {
    let [nx, ny, nz] = size;
    let mut out = vec![0.0f32; nx * ny * nz];
    if nx == 0 {
        return out;
    }
    out.par_chunks_mut(nx).enumerate().for_each(|(r, row)| {
        let (y, z) = (origin[1] + (r % ny.max(1)) as i64, origin[2] + (r / ny.max(1)) as i64);
        field.fill_row(origin[0], y, z, row);
    });
    out
}

/// The whole cube map (`field` built with [`super::Addressing3::WangMap`] of `tiling`).
pub fn render_cube_map(field: &Field3, tiling: &TilingSpec) -> Vec<f32> {
    let side = cube_map_side(tiling) as usize;
    render_volume(field, [0; 3], [side; 3])
}

/// Reads a cube map through a cube mapping: the solid assembled from the map's cubes.
#[derive(Debug, Clone)]
pub struct CubeSampler<'a> {
    map: &'a [f32],
    side: i64,
    tile: i64,
    layout: CubeLayout,
    mapping: &'a CubeMapping,
}

impl<'a> CubeSampler<'a> {
    /// `map` holds the `K^2 S` cube map of `tiling` (x fastest); `mapping` lays its cubes.
    pub fn new(map: &'a [f32], tiling: &TilingSpec, mapping: &'a CubeMapping) -> Result<Self> {
        let side = cube_map_side(tiling);
        if map.len() as u64 != side.pow(3) {
            return Err(Error::invalid(
                "cube map length",
                map.len(),
                format!("a map of {0}^3 voxels ({0} = K^2 x tile size)", side),
            ));
        }
        if mapping.colors() != tiling.colors {
            return Err(Error::invalid(
                "tile mapping color count",
                mapping.colors(),
                format!("must equal the map's color count {}", tiling.colors),
            ));
        }
        let layout = CubeLayout::new(tiling.colors)?;
        Ok(CubeSampler { map, side: side as i64, tile: tiling.tile_size as i64, layout, mapping })
    }

    /// The voxel `(x, y, z)` of the solid: the same voxel of its cube's map position.
    #[inline]
    pub fn voxel(&self, x: i64, y: i64, z: i64) -> f32 {
        let p = [x, y, z];
        let t = p.map(|q| q.div_euclid(self.tile) as i32);
        let pos = self.layout.position(self.mapping.cube(t));
        let at = |a: usize| pos[a] as i64 * self.tile + p[a].rem_euclid(self.tile);
        self.map[((at(2) * self.side + at(1)) * self.side + at(0)) as usize]
    }

    /// The `size` block from `origin`, read from the map.
    pub fn block(&self, origin: [i64; 3], size: [usize; 3]) -> Vec<f32> {
        let [nx, ny, nz] = size;
        let mut out = Vec::with_capacity(nx * ny * nz);
        for z in 0..nz as i64 {
            for y in 0..ny as i64 {
                for x in 0..nx as i64 {
                    out.push(self.voxel(origin[0] + x, origin[1] + y, origin[2] + z));
                }
            }
        }
        out
    }
}

/// Trilinear reconstruction at point `p` (voxels, centres at `+0.5`) of the volume whose voxel
/// `(x, y, z)` is `voxel(x, y, z)`: the 8 voxels around `p`, blended along x, then y, then z
/// (`a + t (b - a)`), the order of `shaders/solid_texture.wgsl`'s seamless sampler.
pub fn trilinear(voxel: impl Fn(i64, i64, i64) -> f32, p: [f32; 3]) -> f32 {
    let q = p.map(|v| v - 0.5);
    let b = q.map(f32::floor);
    let t = [q[0] - b[0], q[1] - b[1], q[2] - b[2]];
    let i = b.map(|v| v as i64);
    let lerp = |t: f32, a: f32, b: f32| a + t * (b - a);
    let c = |dx: i64, dy: i64, dz: i64| voxel(i[0] + dx, i[1] + dy, i[2] + dz);
    let y0 = lerp(t[1], lerp(t[0], c(0, 0, 0), c(1, 0, 0)), lerp(t[0], c(0, 1, 0), c(1, 1, 0)));
    let y1 = lerp(t[1], lerp(t[0], c(0, 0, 1), c(1, 0, 1)), lerp(t[0], c(0, 1, 1), c(1, 1, 1)));
    lerp(t[2], y0, y1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Voxel centres give the voxel; between them a linear function is reproduced.
    #[test]
    fn trilinear_interpolates_between_voxel_centres() {
        let f = |x: i64, y: i64, z: i64| (x + 2 * y - 3 * z) as f32;
        assert_eq!(trilinear(f, [4.5, -2.5, 7.5]), f(4, -3, 7));
        let got = trilinear(f, [4.75, -2.25, 7.0]);
        let want = (4.25 + 2.0 * -2.75 - 3.0 * 6.5) as f32;
        assert!((got - want).abs() < 1e-5, "{got} against {want}");
    }

    #[test]
    fn refuses_volumes_over_the_limit_with_their_estimate() {
        let e = check_volume_memory("a volume", [1024, 1024, 1024], 4 << 30).unwrap_err();
        let Error::TooLarge { bytes, .. } = &e else { panic!("{e}") };
        assert_eq!(*bytes, 8 << 30);
        assert!(e.to_string().contains("1024x1024x1024 voxels"), "{e}");
        assert!(check_volume_memory("a volume", [512, 512, 512], 4 << 30).is_ok());
        assert_eq!(estimate_volume_bytes([u64::MAX, 2, 2]), u64::MAX);
    }
}
