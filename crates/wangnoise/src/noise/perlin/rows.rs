//! Perlin-family noise on a regular grid (the paper's "optimized" path): gradients looked up
//! once per lattice point of a block, four column terms once per column and lattice row, then
//! two products and three sums per pixel in loops that vectorise at full width.

use super::{column_terms, combine_rows, fade, GradientNoise};
use crate::address::Address2;
use crate::noise::{split_pixel, Grid, Octave};

impl GradientNoise {
    /// [`Noise2::fill_rows`] (`step` None) or [`Noise2::add_octave_rows`].
    pub(super) fn rows_on_grid<A: Address2>(
        &self,
        addr: &A,
        grid: &Grid,
        y: i64,
        out: &mut [f32],
        step: Option<Octave>,
    ) {
        let rows = out.len() / grid.width;
        if rows == 0 {
            return;
        }
        let runs = CellRuns::new(grid);
        let cy0 = split_pixel(y, grid.cell).0;
        let cy1 = split_pixel(y + rows as i64 - 1, grid.cell).0;
        let lattice = BlockLattice::new(self, addr, runs.first_cell, runs.cells + 1, cy0, (cy1 - cy0 + 2) as usize);
        let mut terms = ColumnTerms::with_width(grid.width);
        let level = crate::simd::level();
        let mut r = 0;
        while r < rows {
            // Rows r..band_end share lattice row cy.
            let (cy, _) = split_pixel(y + r as i64, grid.cell);
            let mut band_end = r + 1;
            while band_end < rows && split_pixel(y + band_end as i64, grid.cell).0 == cy {
                band_end += 1;
            }
            let j = (cy - cy0) as usize;
            match runs.small_cells() {
                Some(2) => fill_column_terms_2(level, &mut terms, &lattice, j, &runs),
                Some(4) => fill_column_terms_4(level, &mut terms, &lattice, j, &runs),
                Some(8) => fill_column_terms_8(level, &mut terms, &lattice, j, &runs),
                _ => fill_column_terms(level, &mut terms, &lattice, j, &runs),
            }
            for rr in r..band_end {
                let (_, fy) = split_pixel(y + rr as i64, grid.cell);
                let row = &mut out[rr * grid.width..(rr + 1) * grid.width];
                match step {
                    None => combine_row(level, row, &terms, fy, fade(fy)),
                    Some(step) => add_combined_row(level, row, &terms, fy, fade(fy), step),
                }
            }
            r = band_end;
        }
    }
}

/// The columns of a regular grid as runs that share a lattice cell, with the per-cell offsets
/// and fades (a cell of `w` pixels has only `w` distinct ones).
struct CellRuns {
    first_cell: i32,
    /// Number of lattice cells the grid's columns touch.
    cells: usize,
    /// `(cell - first_cell, first column, first in-cell pixel, length)`.
    runs: Vec<(usize, usize, usize, usize)>,
    fx: Vec<f32>,
    u: Vec<f32>,
}

impl CellRuns {
    fn new(grid: &Grid) -> Self {
        let w = grid.cell as usize;
        let (first_cell, _) = split_pixel(grid.x0, grid.cell);
        let mut runs = Vec::with_capacity(grid.width / w + 2);
        // The first run starts inside its cell; the others start cells.
        let (mut col, mut m) = (0, grid.x0.rem_euclid(w as i64) as usize);
        while col < grid.width {
            let len = (w - m).min(grid.width - col);
            runs.push((runs.len(), col, m, len));
            (col, m) = (col + len, 0);
        }
        let fx: Vec<f32> = (0..w).map(|m| split_pixel(m as i64, grid.cell).1).collect();
        let u = fx.iter().map(|&f| fade(f)).collect();
        CellRuns { first_cell, cells: runs.len(), runs, fx, u }
    }

    /// The cell size when it is 2, 4 or 8 pixels and every run is a whole cell: then the column
    /// terms are computed across cells, `w` columns at a time, instead of run by run.
    fn small_cells(&self) -> Option<usize> {
        let w = self.fx.len();
        let whole = self.runs.iter().all(|r| r.2 == 0 && r.3 == w);
        (matches!(w, 2 | 4 | 8) && whole).then_some(w)
    }
}

/// Gradients of the lattice points under a block of rows, x and y components apart.
struct BlockLattice {
    gx: Vec<f32>,
    gy: Vec<f32>,
    width: usize,
}

impl BlockLattice {
    /// The block's keys first, a run at a time ([`Address2::for_each_key_run`]), then their
    /// gradients in one vectorised pass (the per-key hash was most of a small octave's set-up).
    fn new<A: Address2>(n: &GradientNoise, addr: &A, i0: i32, width: usize, j0: i32, height: usize) -> Self {
        let (mut kx, mut ky) = (vec![0; width * height], vec![0; width * height]);
        addr.for_each_key_run(i0, width, j0, height, |a, b, len, [x, y]| {
            let at = b * width + a;
            for (t, k) in kx[at..at + len].iter_mut().enumerate() {
                *k = x + t as i32;
            }
            ky[at..at + len].fill(y);
        });
        let mut l = BlockLattice { gx: Vec::new(), gy: Vec::new(), width };
        n.gradients_many(&kx, &ky, &mut l.gx, &mut l.gy);
        l
    }

    /// `[g00, g10, g01, g11]` components of cell `i` of lattice row `j`.
    #[inline(always)]
    fn cell(&self, i: usize, j: usize) -> [[f32; 4]; 2] {
        let (a, b) = (j * self.width + i, (j + 1) * self.width + i);
        [
            [self.gx[a], self.gx[a + 1], self.gx[b], self.gx[b + 1]],
            [self.gy[a], self.gy[a + 1], self.gy[b], self.gy[b + 1]],
        ]
    }
}

/// [`column_terms`] of every column of a row band, one array per term.
struct ColumnTerms {
    t: [Vec<f32>; 4],
}

impl ColumnTerms {
    fn with_width(width: usize) -> Self {
        ColumnTerms { t: std::array::from_fn(|_| vec![0.0; width]) }
    }
}

#[inline(always)]
fn fill_column_terms_kernel(terms: &mut ColumnTerms, lattice: &BlockLattice, j: usize, runs: &CellRuns) {
    let [t0, t1, t2, t3] = &mut terms.t;
    for &(cell, col, m, len) in &runs.runs {
        let [gx, gy] = lattice.cell(cell, j);
        let (fx, u) = (&runs.fx[m..m + len], &runs.u[m..m + len]);
        let (t0, t1, t2, t3) =
            (&mut t0[col..col + len], &mut t1[col..col + len], &mut t2[col..col + len], &mut t3[col..col + len]);
        for k in 0..len {
            let c = column_terms(gx, gy, fx[k], u[k]);
            (t0[k], t1[k], t2[k], t3[k]) = (c[0], c[1], c[2], c[3]);
        }
    }
}

crate::multiversion!(fn fill_column_terms => fill_column_terms_kernel(
    terms: &mut ColumnTerms, lattice: &BlockLattice, j: usize, runs: &CellRuns,
));

/// [`fill_column_terms_kernel`] for runs of exactly `W` whole cells: the loop runs over cells,
/// with the `W` offsets and fades constant, so it vectorizes across cells.
#[inline(always)]
fn fill_column_terms_fixed<const W: usize>(terms: &mut ColumnTerms, lattice: &BlockLattice, j: usize, runs: &CellRuns) {
    let cells = runs.cells;
    let fx: [f32; W] = std::array::from_fn(|m| runs.fx[m]);
    let u: [f32; W] = std::array::from_fn(|m| runs.u[m]);
    let lw = lattice.width;
    let (gx0, gx1) = (&lattice.gx[j * lw..j * lw + cells + 1], &lattice.gx[(j + 1) * lw..(j + 1) * lw + cells + 1]);
    let (gy0, gy1) = (&lattice.gy[j * lw..j * lw + cells + 1], &lattice.gy[(j + 1) * lw..(j + 1) * lw + cells + 1]);
    let [t0, t1, t2, t3] = &mut terms.t;
    let n = cells * W;
    let (t0, t1, t2, t3) = (&mut t0[..n], &mut t1[..n], &mut t2[..n], &mut t3[..n]);
    for c in 0..cells {
        let gx = [gx0[c], gx0[c + 1], gx1[c], gx1[c + 1]];
        let gy = [gy0[c], gy0[c + 1], gy1[c], gy1[c + 1]];
        for m in 0..W {
            let k = column_terms(gx, gy, fx[m], u[m]);
            (t0[c * W + m], t1[c * W + m], t2[c * W + m], t3[c * W + m]) = (k[0], k[1], k[2], k[3]);
        }
    }
}

macro_rules! fixed_width_terms {
    ($($name:ident, $kernel:ident, $w:literal;)*) => {$(
        #[inline(always)]
        fn $kernel(terms: &mut ColumnTerms, lattice: &BlockLattice, j: usize, runs: &CellRuns) {
            fill_column_terms_fixed::<$w>(terms, lattice, j, runs)
        }
        crate::multiversion!(fn $name => $kernel(
            terms: &mut ColumnTerms, lattice: &BlockLattice, j: usize, runs: &CellRuns,
        ));
    )*};
}

fixed_width_terms! {
    fill_column_terms_2, fill_column_terms_2_kernel, 2;
    fill_column_terms_4, fill_column_terms_4_kernel, 4;
    fill_column_terms_8, fill_column_terms_8_kernel, 8;
}

#[inline(always)]
fn combine_row_kernel(out: &mut [f32], terms: &ColumnTerms, fy: f32, v: f32) {
    let [t0, t1, t2, t3] = &terms.t;
    let n = out.len();
    let (t0, t1, t2, t3) = (&t0[..n], &t1[..n], &t2[..n], &t3[..n]);
    for k in 0..n {
        out[k] = combine_rows([t0[k], t1[k], t2[k], t3[k]], fy, v);
    }
}

crate::multiversion!(fn combine_row => combine_row_kernel(out: &mut [f32], terms: &ColumnTerms, fy: f32, v: f32));

#[inline(always)]
fn add_combined_row_kernel(out: &mut [f32], terms: &ColumnTerms, fy: f32, v: f32, step: Octave) {
    let [t0, t1, t2, t3] = &terms.t;
    let n = out.len();
    let (t0, t1, t2, t3) = (&t0[..n], &t1[..n], &t2[..n], &t3[..n]);
    for k in 0..n {
        out[k] = step.apply(out[k], combine_rows([t0[k], t1[k], t2[k], t3[k]], fy, v));
    }
}

crate::multiversion!(fn add_combined_row => add_combined_row_kernel(
    out: &mut [f32], terms: &ColumnTerms, fy: f32, v: f32, step: Octave,
));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::address::Unbounded;
    use crate::noise::perlin::{Gradients2, PerlinTable};
    use crate::noise::Noise2;

    #[test]
    fn every_simd_level_matches_the_per_pixel_path() {
        use crate::noise::{fill_rows_per_pixel, Grid};
        let n = GradientNoise::perlin(PerlinTable::Seeded, Gradients2::Isotropic, 8, None).unwrap();
        // Cell 13: runs of every length, a grid starting inside a cell, rows across two lattice rows.
        let grid = Grid { x0: -37, y0: 0, width: 301, cell: 13 };
        let (y, rows) = (5, 12);
        let mut want = vec![0.0; 301 * rows];
        fill_rows_per_pixel(&n, &Unbounded, &grid, y, &mut want);
        let runs = CellRuns::new(&grid);
        let lattice = BlockLattice::new(&n, &Unbounded, runs.first_cell, runs.cells + 1, 0, 3);
        for level in crate::simd::available() {
            let mut got = vec![0.0; 301 * rows];
            let mut terms = ColumnTerms::with_width(301);
            for r in 0..rows {
                let (cy, fy) = split_pixel(y + r as i64, 13);
                fill_column_terms(level, &mut terms, &lattice, cy as usize, &runs);
                combine_row(level, &mut got[r * 301..(r + 1) * 301], &terms, fy, fade(fy));
            }
            assert!(got == want, "{level:?}");
            let mut fast = vec![0.0; 301 * rows];
            n.fill_rows(&Unbounded, &grid, y, &mut fast);
            assert!(fast == want);
        }
    }
}
