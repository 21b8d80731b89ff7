//! What the cell noises (Gabor's impulses, Worley's feature points) share: each cell's items
//! generated once for a block of rows under the addressing, and the 3x3 neighbourhood order.

use super::{split_pixel, Grid};
use crate::address::Address2;

/// The 3x3 neighbours in evaluation order (shared by both paths, so sums agree bit for bit).
pub(super) const NEIGHBOURS: [(i32, i32); 9] =
    [(-1, -1), (0, -1), (1, -1), (-1, 0), (0, 0), (1, 0), (-1, 1), (0, 1), (1, 1)];

/// Per-cell item lists for a rectangle of cells, generated once for a block of rows.
#[derive(Debug)]
pub(super) struct CellBlock<T> {
    i0: i32,
    j0: i32,
    w: usize,
    start: Vec<u32>,
    items: Vec<T>,
}

impl<T> CellBlock<T> {
    /// Cells `i0 .. i0 + w` by `j0 .. j0 + h` under `addr`; `gen(key, out)` appends the items of
    /// the cell with that key (keys from [`Address2::for_each_key`], row by row).
    pub(super) fn new<A: Address2>(
        addr: &A,
        i0: i32,
        j0: i32,
        w: usize,
        h: usize,
        mut gen: impl FnMut([i32; 2], &mut Vec<T>),
    ) -> Self {
        let mut start = Vec::with_capacity(w * h + 1);
        let mut items = Vec::new();
        addr.for_each_key(i0, w, j0, h, |_, _, key| {
            start.push(items.len() as u32);
            gen(key, &mut items);
        });
        start.push(items.len() as u32);
        CellBlock { i0, j0, w, start, items }
    }

    /// The cells under `rows` pixel rows of `grid` from row `y`, with a ring of `ring` cells.
    pub(super) fn for_rows<A: Address2>(
        addr: &A,
        grid: &Grid,
        y: i64,
        rows: usize,
        ring: i32,
        gen: impl FnMut([i32; 2], &mut Vec<T>),
    ) -> Self {
        let cx0 = split_pixel(grid.x0, grid.cell).0;
        let cx1 = split_pixel(grid.x0 + grid.width as i64 - 1, grid.cell).0;
        let cy0 = split_pixel(y, grid.cell).0;
        let cy1 = split_pixel(y + rows as i64 - 1, grid.cell).0;
        let w = (cx1 - cx0 + 1 + 2 * ring) as usize;
        let h = (cy1 - cy0 + 1 + 2 * ring) as usize;
        CellBlock::new(addr, cx0 - ring, cy0 - ring, w, h, gen)
    }

    #[inline]
    pub(super) fn cell(&self, i: i32, j: i32) -> &[T] {
        let at = (j - self.j0) as usize * self.w + (i - self.i0) as usize;
        &self.items[self.start[at] as usize..self.start[at + 1] as usize]
    }
}
