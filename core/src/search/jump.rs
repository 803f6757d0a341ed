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
//!
//! Straight jumps test 64 cells at a time ([`JumpBits`]): the free cells of
//! a line and of the lines beside it are 64-bit words, and the first cell
//! that ends the jump (blocked, the goal, or with a forced neighbour) is
//! the lowest set bit of a few word operations (Harabor and Grastien's
//! block-based jump point search). Diagonal jumps step cell by cell and
//! make two straight jumps at each.

use crate::model::airspace::{CellId, Grid};
use crate::rules::JumpBits;
pub use crate::rules::OPEN_SHARE_TO_JUMP;
use crate::search::labels::Label;
use crate::search::{START, Search, StateId};

/// The grid as jump point search sees it: free and blocked cells, and the
/// goal.
pub(crate) struct JumpGrid<'a> {
    pub(crate) grid: Grid,
    pub(crate) bits: &'a JumpBits,
    pub(crate) goal: (i64, i64),
}

impl JumpGrid<'_> {
    #[inline]
    fn free(&self, c: i64, r: i64) -> bool {
        self.bits.free(c, r)
    }

    /// The directions to jump in from `(c, r)`, reached moving `(dx, dy)`
    /// (each -1, 0 or 1; `None` at the start: every direction), pruned as
    /// the search needs them. At most 8, written into `out`.
    pub(crate) fn directions(
        &self,
        c: i64,
        r: i64,
        from: Option<(i64, i64)>,
        out: &mut Vec<(i64, i64)>,
    ) {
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
    pub(crate) fn jump(&self, c: i64, r: i64, dx: i64, dy: i64) -> Option<(i64, i64)> {
        let (gx, gy) = self.goal;
        if dy == 0 {
            let goal = (gy == r).then_some(gx);
            return self.bits.straight(true, c, r, dx, goal).map(|x| (x, r));
        }
        if dx == 0 {
            let goal = (gx == c).then_some(gy);
            return self.bits.straight(false, c, r, dy, goal).map(|y| (c, y));
        }
        let (mut x, mut y) = (c + dx, r + dy);
        loop {
            if !self.free(x, y) {
                return None;
            }
            if (x, y) == self.goal {
                return Some((x, y));
            }
            if self.jump(x, y, dx, 0).is_some() || self.jump(x, y, 0, dy).is_some() {
                return Some((x, y));
            }
            // Onwards only without cutting a corner.
            if !(self.free(x + dx, y) && self.free(x, y + dy)) {
                return None;
            }
            x += dx;
            y += dy;
        }
    }

    pub(crate) fn id(&self, c: i64, r: i64) -> CellId {
        self.grid.id(c as u32, r as u32)
    }
}

impl Search {
    /// Expands a state by jump points: its successors are the jump points
    /// in the pruned directions, each a straight run of moves away.
    pub(super) fn expand_jump(&mut self, state: StateId, cell: CellId, g: f64) {
        let (c, r) = self.begin_expansion(state, cell, g, f64::NAN);
        let (c, r) = (c as i64, r as i64);
        let Search {
            rules,
            labels,
            jump_dirs,
            ..
        } = self;
        let grid = rules.grid();
        let from = (state != START).then(|| {
            let p = labels.recs[state as usize].parent;
            let pc = if p == START { rules.start } else { p };
            let (pcc, pcr) = grid.col_row(pc);
            ((c - pcc as i64).signum(), (r - pcr as i64).signum())
        });
        let (gc, gr) = grid.col_row(rules.goal);
        let jg = crate::search::jump::JumpGrid {
            grid: *grid,
            bits: rules.static_obstacles().jump_bits(),
            goal: (gc as i64, gr as i64),
        };
        jg.directions(c, r, from, jump_dirs);
        let (straight, diagonal) = rules.table().octile_lengths();
        for &(dx, dy) in jump_dirs.iter() {
            let Some((jx, jy)) = jg.jump(c, r, dx, dy) else {
                continue;
            };
            // The moves' lengths as the table has them: exact multiples of
            // its quantum, so the same G as the moves one by one.
            let steps = (jx - c).abs().max((jy - r).abs()) as f64;
            let unit = if dx != 0 && dy != 0 {
                diagonal
            } else {
                straight
            };
            let label = Label {
                cost_so_far: g + steps * unit,
                t: None,
                parent: state,
                at: (jx, jy),
            };
            labels.relax(rules, jg.id(jx, jy), label);
        }
        labels.end();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The straight jump cell by cell, as the definition reads.
    fn straight_by_cells(
        b: &JumpBits,
        c: i64,
        r: i64,
        dx: i64,
        dy: i64,
        goal: (i64, i64),
    ) -> Option<(i64, i64)> {
        let (mut x, mut y) = (c + dx, r + dy);
        loop {
            if !b.free(x, y) {
                return None;
            }
            if (x, y) == goal {
                return Some((x, y));
            }
            let forced = if dx != 0 {
                (b.free(x, y + 1) && !b.free(x - dx, y + 1))
                    || (b.free(x, y - 1) && !b.free(x - dx, y - 1))
            } else {
                (b.free(x + 1, y) && !b.free(x + 1, y - dy))
                    || (b.free(x - 1, y) && !b.free(x - 1, y - dy))
            };
            if forced {
                return Some((x, y));
            }
            x += dx;
            y += dy;
        }
    }

    #[test]
    fn word_jumps_and_open_cells_match_the_cell_by_cell_definition() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rand = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let mut grids = 0;
        // Sizes around the word length, densities from open to cluttered.
        for (cols, rows, per_mille) in [
            (1, 1, 0),
            (63, 5, 50),
            (64, 64, 300),
            (65, 3, 10),
            (130, 70, 100),
            (200, 129, 5),
        ] {
            let mut cells = Vec::new();
            for r in 0..rows {
                for c in 0..cols {
                    if rand() % 1000 < per_mille {
                        cells.push(format!("[{c}, {r}]"));
                    }
                }
            }
            let area = if cells.is_empty() {
                String::new()
            } else {
                format!(
                    "[[restricted]]\nname = \"r\"\ncells = [{}]\n",
                    cells.join(", ")
                )
            };
            let text = format!(
                "name = \"w\"\n[grid]\ncols = {cols}\nrows = {rows}\ncell_nmi = 1.0\n\
                 [aircraft]\nstart = [0.5, 0.5]\ngoal = [0.5, 0.5]\nspeed_kt = 450.0\n\
                 [limits]\namax_deg = 180.0\n[cost]\nturn_weight = 0.0\ndeviation_weight = 0.0\n\
                 [search]\nneighborhood = 8\n{area}"
            );
            let s = match Scenario::from_toml("w", &text) {
                Ok(s) => s,
                Err(e) if e.to_string().contains("blocked") => continue,
                Err(e) => panic!("{e}"),
            };
            grids += 1;
            let rules = crate::rules::Rules::for_scenario(&s).unwrap();
            let bits = JumpBits::new(&s.grid, |c| rules.static_obstacles().is_blocked_cell(c));
            // The free and the open cells, cell by cell.
            let (mut free, mut open) = (0, 0);
            for r in 0..rows as i64 {
                for c in 0..cols as i64 {
                    if bits.free(c, r) {
                        free += 1;
                        let all = |dy| (-1..=1).all(|dx| bits.free(c + dx, r + dy));
                        open += usize::from((-1..=1).all(all));
                    }
                }
            }
            assert_eq!(bits.count_open(), (free, open), "{cols}x{rows}");
            for _ in 0..3000 {
                let (c, r) = ((rand() % cols) as i64, (rand() % rows) as i64);
                let goal = ((rand() % cols) as i64, (rand() % rows) as i64);
                let jg = JumpGrid {
                    grid: s.grid,
                    bits: &bits,
                    goal,
                };
                for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                    assert_eq!(
                        jg.jump(c, r, dx, dy),
                        straight_by_cells(&bits, c, r, dx, dy, goal),
                        "{cols}x{rows}: from ({c}, {r}) by ({dx}, {dy}), goal {goal:?}"
                    );
                }
            }
        }
        assert!(grids >= 5, "only {grids} grids had a free gate");
    }
}
