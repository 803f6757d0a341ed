//! The grid over the area: cells of a fixed size in nmi, their ids, centres
//! and bounds.

use crate::model::geometry::{Rect, Vec2, v2};

/// The grid over the area. Cell `(col, row)` covers
/// `[col*s, (col+1)*s] x [row*s, (row+1)*s]` nmi; row 0 is southernmost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Cells west to east (1 to
    /// [`MAX_GRID_SIDE`](crate::scenario::MAX_GRID_SIDE) in a scenario).
    pub cols: u32,
    /// Cells south to north (1 to
    /// [`MAX_GRID_SIDE`](crate::scenario::MAX_GRID_SIDE) in a scenario).
    pub rows: u32,
    /// The side of a cell, nmi (greater than 0 in a scenario).
    pub cell_nmi: f64,
}

/// A cell index, `row * cols + col`.
pub type CellId = u32;

impl Grid {
    /// The number of cells, `cols * rows`.
    pub fn cell_count(&self) -> usize {
        self.cols as usize * self.rows as usize
    }

    /// The id of cell `(col, row)`; neither is checked against the grid.
    #[inline]
    pub fn id(&self, col: u32, row: u32) -> CellId {
        row * self.cols + col
    }

    /// The `(col, row)` of a cell id.
    #[inline]
    pub fn col_row(&self, id: CellId) -> (u32, u32) {
        (id % self.cols, id / self.cols)
    }

    /// The cell at signed coordinates, if inside the grid.
    #[inline]
    pub fn checked_id(&self, col: i64, row: i64) -> Option<CellId> {
        if col >= 0 && row >= 0 && col < self.cols as i64 && row < self.rows as i64 {
            Some(self.id(col as u32, row as u32))
        } else {
            None
        }
    }

    /// Centre of a cell, nmi.
    #[inline]
    pub fn centre(&self, id: CellId) -> Vec2 {
        let (c, r) = self.col_row(id);
        v2(
            (c as f64 + 0.5) * self.cell_nmi,
            (r as f64 + 0.5) * self.cell_nmi,
        )
    }

    /// The area covered by the grid.
    pub fn bounds(&self) -> Rect {
        Rect {
            min: v2(0.0, 0.0),
            max: v2(
                self.cols as f64 * self.cell_nmi,
                self.rows as f64 * self.cell_nmi,
            ),
        }
    }

    /// The cell a point lies in (a point on the east or north edge of the
    /// area belongs to the last cell), if inside the area.
    pub fn cell_at(&self, p: Vec2) -> Option<CellId> {
        if !self.bounds().contains(p) {
            return None;
        }
        let c = ((p.x / self.cell_nmi).floor() as u32).min(self.cols - 1);
        let r = ((p.y / self.cell_nmi).floor() as u32).min(self.rows - 1);
        Some(self.id(c, r))
    }
}
