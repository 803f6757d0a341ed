//! Jump point search (Harabor and Grastien), for the plain case: 8
//! directions, no turn or deviation terms, nothing that moves, and obstacles
//! that are all cells. There every shortest route can be found among routes
//! that change direction only at "jump points", so the search expands those
//! and jumps straight over the cells between them, an order of magnitude
//! fewer expansions on open maps, with the same optimal cost.
//!
//! The variant is the one without corner cutting (a diagonal move needs
//! both cells beside it free, the Moving AI rule): straight jumps stop at a
//! cell with a forced neighbour (a free cell beside it whose counterpart
//! beside the previous cell is blocked); diagonal jumps stop where a
//! straight jump from them would stop; diagonal moves have no forced
//! neighbours.

use crate::airspace::{CellId, Grid};
use crate::rules::StaticObstacles;

/// The grid as jump point search sees it: free and blocked cells.
pub struct JumpGrid<'a> {
    pub grid: Grid,
    pub obstacles: &'a StaticObstacles,
    pub goal: (i64, i64),
}

impl JumpGrid<'_> {
    #[inline]
    fn free(&self, c: i64, r: i64) -> bool {
        c >= 0
            && r >= 0
            && c < self.grid.cols as i64
            && r < self.grid.rows as i64
            && !self
                .obstacles
                .is_blocked_cell(self.grid.id(c as u32, r as u32))
    }

    /// The directions to jump in from `(c, r)`, reached moving `(dx, dy)`
    /// (each -1, 0 or 1; `None` at the start: every direction), pruned as
    /// the search needs them. At most 8, written into `out`.
    pub fn directions(&self, c: i64, r: i64, from: Option<(i64, i64)>, out: &mut Vec<(i64, i64)>) {
        out.clear();
        let Some((dx, dy)) = from else {
            for (dx, dy) in [
                (0, 1),
                (1, 1),
                (1, 0),
                (1, -1),
                (0, -1),
                (-1, -1),
                (-1, 0),
                (-1, 1),
            ] {
                let ok = if dx != 0 && dy != 0 {
                    self.free(c + dx, r) && self.free(c, r + dy) && self.free(c + dx, r + dy)
                } else {
                    self.free(c + dx, r + dy)
                };
                if ok {
                    out.push((dx, dy));
                }
            }
            return;
        };
        if dx != 0 && dy != 0 {
            let (fx, fy) = (self.free(c + dx, r), self.free(c, r + dy));
            if fy {
                out.push((0, dy));
            }
            if fx {
                out.push((dx, 0));
            }
            if fx && fy {
                out.push((dx, dy));
            }
        } else if dx != 0 {
            let next = self.free(c + dx, r);
            let (up, down) = (self.free(c, r + 1), self.free(c, r - 1));
            if next {
                out.push((dx, 0));
                if up {
                    out.push((dx, 1));
                }
                if down {
                    out.push((dx, -1));
                }
            }
            if up {
                out.push((0, 1));
            }
            if down {
                out.push((0, -1));
            }
        } else {
            let next = self.free(c, r + dy);
            let (right, left) = (self.free(c + 1, r), self.free(c - 1, r));
            if next {
                out.push((0, dy));
                if right {
                    out.push((1, dy));
                }
                if left {
                    out.push((-1, dy));
                }
            }
            if right {
                out.push((1, 0));
            }
            if left {
                out.push((-1, 0));
            }
        }
    }

    /// The jump point reached by going `(dx, dy)` from `(c, r)` (the first
    /// step included), if any.
    pub fn jump(&self, c: i64, r: i64, dx: i64, dy: i64) -> Option<(i64, i64)> {
        let (mut x, mut y) = (c + dx, r + dy);
        loop {
            if !self.free(x, y) {
                return None;
            }
            if (x, y) == self.goal {
                return Some((x, y));
            }
            if dx != 0 && dy != 0 {
                if self.jump(x, y, dx, 0).is_some() || self.jump(x, y, 0, dy).is_some() {
                    return Some((x, y));
                }
                // Onwards only without cutting a corner.
                if !(self.free(x + dx, y) && self.free(x, y + dy)) {
                    return None;
                }
            } else if dx != 0 {
                if (self.free(x, y + 1) && !self.free(x - dx, y + 1))
                    || (self.free(x, y - 1) && !self.free(x - dx, y - 1))
                {
                    return Some((x, y));
                }
            } else if (self.free(x + 1, y) && !self.free(x + 1, y - dy))
                || (self.free(x - 1, y) && !self.free(x - 1, y - dy))
            {
                return Some((x, y));
            }
            x += dx;
            y += dy;
        }
    }

    pub fn id(&self, c: i64, r: i64) -> CellId {
        self.grid.id(c as u32, r as u32)
    }
}
