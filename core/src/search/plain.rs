//! The plain search ([`Rules::is_plain`]): states are cells, a move is
//! judged by the static obstacle masks alone and costs its length, and all
//! arithmetic is in whole quanta of the move table.

use super::bits::{ColRow, bits, ones};
use super::labels::{CellRec, Labels};
use super::{Outcome, START, Search, StateId, Stats, Status, Successor};
use crate::heuristic::closed_form::GoalDistance;
use crate::model::airspace::CellId;
use crate::queue::DialQueue;
use crate::rules::{MoveTable, Rule, Rules, StaticObstacles};

/// [`Labels`] as a plain expansion relaxes them ([`Labels::plain`]).
pub(super) struct PlainLabels<'a> {
    pub(super) cells: &'a mut [u64],
    pub(super) open: &'a mut DialQueue<StateId>,
    pub(super) generation: u64,
    pub(super) to_goal: Option<GoalDistance>,
    pub(super) stats: &'a mut Stats,
}

impl Labels {
    /// The parts of the labels that a plain expansion writes, borrowed
    /// apart so that its loop keeps them in registers (through `&mut self`
    /// they would be read again after every push).
    #[inline(always)]
    pub(super) fn plain(&mut self) -> PlainLabels<'_> {
        PlainLabels {
            cells: &mut self.cells,
            open: &mut self.dial,
            generation: self.cell_generation,
            to_goal: self.to_goal,
            stats: &mut self.stats,
        }
    }
}

/// What a plain expansion reads besides the labels: the moves, the static
/// obstacles and the grid.
pub(super) struct PlainGrid<'a> {
    table: &'a MoveTable,
    obstacles: &'a StaticObstacles,
    col_row: ColRow,
    cols: u32,
    rows: u32,
    /// Whether the table has the 8 moves ([`PlainLabels::relax_all_eight`]).
    eight: bool,
}

impl PlainGrid<'_> {
    pub(super) fn of(rules: &Rules, col_row: ColRow) -> PlainGrid<'_> {
        PlainGrid {
            table: rules.table(),
            obstacles: rules.static_obstacles(),
            col_row,
            cols: rules.grid().cols,
            rows: rules.grid().rows,
            eight: rules.moves().len() == 8,
        }
    }

    /// The column and row of `cell`, the moves from it that stay inside
    /// the grid, and those of them that the static areas and the static
    /// weather block.
    #[inline(always)]
    pub(super) fn judge(&self, cell: CellId) -> Verdicts {
        let (c, r) = self.col_row.of(cell);
        let inside = self.table.inside_mask(c, r, self.cols, self.rows);
        let masks = self.obstacles.masks(cell);
        let restricted = masks as u32 & inside;
        let weather = (masks >> 32) as u32 & inside & !restricted;
        Verdicts {
            at: (c, r),
            inside,
            restricted,
            weather,
        }
    }

    /// The move `dir` from `cell` (at column and row `at`) reached at cost
    /// `g`: the cell it reaches, its record's move in (from [`START`] if
    /// `start`), its cost and its column and row.
    #[inline(always)]
    pub(super) fn move_to(
        &self,
        cell: CellId,
        at: (u32, u32),
        dir: usize,
        g: u64,
        start: bool,
    ) -> PlainMove {
        let step = self.table.step(dir);
        let to = (cell as isize + step.id_delta) as CellId;
        let from = if start {
            CellRec::FROM_START
        } else {
            dir as u64 + 1
        };
        let at = (at.0 as i64 + step.dx as i64, at.1 as i64 + step.dy as i64);
        PlainMove {
            to,
            from,
            g: g + step.quanta,
            at,
        }
    }
}

/// The moves from one cell of a plain search as the static obstacles judge
/// them ([`PlainGrid::judge`]), as masks of directions.
#[derive(Clone, Copy)]
pub(super) struct Verdicts {
    /// The cell's column and row.
    pub(super) at: (u32, u32),
    /// The moves that end inside the grid.
    pub(super) inside: u32,
    /// Those of them that touch a static area.
    pub(super) restricted: u32,
    /// Those of them, not restricted, that touch static weather.
    pub(super) weather: u32,
}

/// One move of a plain search ([`PlainGrid::move_to`]).
#[derive(Clone, Copy)]
pub(super) struct PlainMove {
    /// The cell it reaches.
    pub(super) to: CellId,
    /// The move into `to` as its record has it ([`CellRec::FROM`]).
    pub(super) from: u64,
    /// G at `to`, in quanta.
    pub(super) g: u64,
    /// The column and row of `to`.
    pub(super) at: (i64, i64),
}

/// What [`PlainLabels::pop`] took off the open list.
pub(super) enum Popped {
    /// A cell to expand, and its G in quanta; it is closed now.
    Open(CellId, u64),
    /// The goal.
    Goal(CellId),
    /// Nothing: the open list is empty.
    Empty,
}

impl PlainLabels<'_> {
    /// [`Labels::relax`] in a plain search, in whole quanta of the move
    /// table: the label of `cell` at cost `g` (quanta), reached by the move
    /// `from` (a direction plus one, or [`CellRec::FROM_START`]). The open
    /// list's key is F in quanta, exact.
    #[inline(always)]
    pub(super) fn relax(&mut self, cell: CellId, from: u64, g: u64, at: (i64, i64)) -> Outcome {
        let r = self.cells[cell as usize];
        if g >= self.below(r) {
            return if r & CellRec::CLOSED != 0 {
                Outcome::Closed(cell)
            } else {
                Outcome::NotBetter(cell)
            };
        }
        self.open_label(cell, from, g, at);
        Outcome::kept(cell, r & CellRec::GENERATION != self.generation)
    }

    /// The cost a label must be below to be kept by a cell whose record is
    /// `r`, worked out without branches (so that [`Self::relax`] has one,
    /// not three): any for a record of an earlier query, none for a closed
    /// cell, else its G.
    #[inline(always)]
    pub(super) fn below(&self, r: u64) -> u64 {
        let fresh = r & CellRec::GENERATION != self.generation;
        let closed = r & CellRec::CLOSED != 0;
        std::hint::select_unpredictable(
            fresh,
            u64::MAX,
            std::hint::select_unpredictable(closed, 0, r >> CellRec::G_SHIFT),
        )
    }

    /// Keeps the label of `cell` at cost `g` (quanta), reached by the move
    /// `from`, and opens the cell.
    #[inline(always)]
    pub(super) fn open_label(&mut self, cell: CellId, from: u64, g: u64, at: (i64, i64)) {
        self.cells[cell as usize] = g << CellRec::G_SHIFT | self.generation | from;
        let h = self.to_goal.map_or(0, |d| d.at_quanta(at.0, at.1));
        self.open.push(g + h, cell);
        self.stats.pushed += 1;
    }

    /// Takes the least F off the open list, skipping the entries of cells
    /// expanded already, and closes it unless it is the goal.
    #[inline(always)]
    pub(super) fn pop(&mut self, goal: CellId) -> Popped {
        while let Some((_, cell)) = self.open.pop() {
            let r = self.cells[cell as usize];
            if r & CellRec::CLOSED != 0 {
                continue; // an entry of a cell expanded already
            }
            if cell == goal {
                return Popped::Goal(cell);
            }
            self.cells[cell as usize] = r | CellRec::CLOSED;
            return Popped::Open(cell, r >> CellRec::G_SHIFT);
        }
        Popped::Empty
    }

    /// Expands `cell` at cost `g` (quanta) without recording the moves'
    /// outcomes: counts it and its blocked moves, and relaxes the others.
    /// `start`: whether this is the start, whose moves come from
    /// [`START`].
    #[inline(always)]
    pub(super) fn expand(&mut self, grid: &PlainGrid, cell: CellId, g: u64, start: bool) {
        let Verdicts {
            at,
            inside,
            restricted,
            weather,
        } = grid.judge(cell);
        self.stats.expanded += 1;
        self.stats.rejected[Rule::Restricted as usize] += ones(restricted);
        self.stats.rejected[Rule::Weather as usize] += ones(weather);
        let free = inside & !restricted & !weather;
        if grid.eight && inside == 0xff && !start {
            self.relax_all_eight(grid, cell, at, g, free);
        } else {
            for dir in bits(free) {
                let m = grid.move_to(cell, at, dir, g, start);
                self.relax(m.to, m.from, m.g, m.at);
            }
        }
        self.stats.max_open = self.stats.max_open.max(self.open.len());
    }

    /// The relaxes of [`Self::expand`] from a cell (not the start) whose 8
    /// moves all stay inside the grid, `free` those no obstacle blocks:
    /// first every move is judged without a branch (a blocked one too,
    /// whose target is read and its verdict dropped), then the kept ones
    /// are written and pushed, in the same order as one by one. The loop
    /// over the free moves and the branch on each one's verdict mispredict
    /// (their counts and outcomes are the data's); this way only the loop
    /// over the kept ones does: fewer mispredicted branches an expansion,
    /// for a few more instructions.
    #[inline(always)]
    pub(super) fn relax_all_eight(
        &mut self,
        grid: &PlainGrid,
        cell: CellId,
        at: (u32, u32),
        g: u64,
        free: u32,
    ) {
        let mut kept = 0u32;
        for dir in 0..8 {
            let to = (cell as isize + grid.table.step(dir).id_delta) as CellId;
            let g2 = g + grid.table.step(dir).quanta;
            let keep = (free >> dir & 1 == 1) & (g2 < self.below(self.cells[to as usize]));
            kept |= (keep as u32) << dir;
        }
        for dir in bits(kept) {
            let m = grid.move_to(cell, at, dir, g, false);
            self.open_label(m.to, m.from, m.g, m.at);
        }
    }
}

impl Search {
    /// [`Search::expand`] where the rules are plain ([`Rules::is_plain`]):
    /// a move is allowed unless the static obstacles block it, and costs
    /// its length, so one load of the cell's obstacle masks judges all its
    /// moves. Costs are in whole quanta of the move table (`g` too), so
    /// the labels are compared and the open list ordered by integers.
    pub(super) fn expand_plain(&mut self, state: StateId, cell: CellId, g: u64) {
        if !self.record {
            let grid = PlainGrid::of(&self.rules, self.col_row);
            self.labels.plain().expand(&grid, cell, g, state == START);
            return;
        }
        let g_nmi = self.labels.nmi(g);
        self.begin_expansion(state, cell, g_nmi, f64::NAN);
        let Search {
            rules,
            labels,
            last,
            col_row,
            ..
        } = self;
        let grid = PlainGrid::of(rules, *col_row);
        let v = grid.judge(cell);
        labels.stats.rejected[Rule::Restricted as usize] += ones(v.restricted);
        labels.stats.rejected[Rule::Weather as usize] += ones(v.weather);
        let mut plain = labels.plain();
        for dir in bits(v.inside) {
            let m = grid.move_to(cell, v.at, dir, g, state == START);
            let outcome = if v.restricted >> dir & 1 == 1 {
                Outcome::Rejected(Rule::Restricted)
            } else if v.weather >> dir & 1 == 1 {
                Outcome::Rejected(Rule::Weather)
            } else {
                plain.relax(m.to, m.from, m.g, m.at)
            };
            last.successors.push(Successor {
                dir: dir as u8,
                to: m.to,
                outcome,
            });
        }
        labels.end();
    }

    /// [`Search::step`] to the end in a plain search by cells, without
    /// recording: one loop over [`PlainLabels::pop`] and
    /// [`PlainLabels::expand`], which `step` runs one at a time, so that
    /// what they read stays in registers from one expansion to the next.
    pub(super) fn run_plain(&mut self) {
        debug_assert!(self.compact() && !self.record && self.status == Status::Running);
        let goal = self.rules.goal;
        let grid = PlainGrid::of(&self.rules, self.col_row);
        let mut plain = self.labels.plain();
        self.status = loop {
            match plain.pop(goal) {
                Popped::Open(cell, g) => plain.expand(&grid, cell, g, false),
                Popped::Goal(cell) => break Status::Found(cell),
                Popped::Empty => break Status::Exhausted,
            }
        };
    }
}

#[cfg(test)]
mod tests {
    use crate::rules::Rules;
    use crate::search::{Heuristic, JumpPoints, Search, SearchOptions, Step};

    /// Plain rules on a 40 x 40 grid of 1 nmi cells with a wall across
    /// the middle (a gap at its east end), start and goal as given.
    fn walled(start: (u32, u32), goal: (u32, u32)) -> Rules {
        let wall: Vec<String> = (0..39).map(|c| format!("[{c}, 20]")).collect();
        let text = format!(
            "name = \"walled\"\n[grid]\ncols = 40\nrows = 40\ncell_nmi = 1.0\n\
             [aircraft]\nstart = [0.5, 0.5]\ngoal = [39.5, 39.5]\nspeed_kt = 450.0\n\
             [limits]\namax_deg = 180.0\n[cost]\nturn_weight = 0.0\ndeviation_weight = 0.0\n\
             [search]\nneighborhood = 8\n[[restricted]]\nname = \"wall\"\ncells = [{}]\n",
            wall.join(", ")
        );
        let s = crate::scenario::Scenario::from_toml("walled", &text).unwrap();
        let mut rules = Rules::for_scenario(&s).unwrap();
        rules.start = s.grid.id(start.0, start.1);
        rules.goal = s.grid.id(goal.0, goal.1);
        rules.reference = (s.grid.centre(rules.start), s.grid.centre(rules.goal));
        rules
    }

    #[test]
    fn cell_records_of_earlier_queries_never_leak_into_later_ones() {
        // One search, hundreds of queries: more than the 255 generations a
        // cell record tells apart. When a generation comes round again,
        // the records of the query that had it must be gone, and every
        // answer must be what a new search gives.
        let north = walled((0, 39), (12, 39));
        let south = walled((30, 5), (32, 6));
        let fresh = |rules: &Rules| {
            let mut s = Search::new(rules.clone(), SearchOptions::default()).unwrap();
            s.set_jump_points(JumpPoints::Off);
            let route = s.run().expect("a route");
            (route.cells, route.cost, s.stats().expanded)
        };
        let run = |s: &mut Search| {
            assert!(s.plain, "plain rules: cell records");
            let route = s.run().expect("a route");
            (route.cells, route.cost, s.stats().expanded)
        };
        let (want_north, want_south) = (fresh(&north), fresh(&south));
        let mut reused = Search::new(north.clone(), SearchOptions::default()).unwrap();
        reused.set_jump_points(JumpPoints::Off);
        assert_eq!(run(&mut reused), want_north);
        let first = reused.labels.cell_generation;
        let mut came_round = 0;
        for i in 1..600 {
            reused.reset(south.clone()).unwrap();
            if reused.labels.cell_generation == first {
                came_round += 1;
                for &c in &want_north.0 {
                    assert_eq!(reused.label(c), None, "query {i}, cell {c}");
                }
            }
            assert_eq!(run(&mut reused), want_south, "query {i}");
        }
        assert!(came_round >= 2, "the generations wrapped twice");
        reused.reset(north).unwrap();
        assert_eq!(run(&mut reused), want_north);
    }

    /// Plain rules on a 48 x 48 grid of 2 nmi cells, a fifth of them
    /// restricted (by a fixed seed), with `neighborhood` moves.
    fn scattered(neighborhood: u32, seed: u64) -> Rules {
        let mut x = seed | 1;
        let mut cells = Vec::new();
        for r in 0..48 {
            for c in 0..48 {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                if x.is_multiple_of(5) && (c, r) != (1, 1) && (c, r) != (46, 40) {
                    cells.push(format!("[{c}, {r}]"));
                }
            }
        }
        let text = format!(
            "name = \"scattered\"\n[grid]\ncols = 48\nrows = 48\ncell_nmi = 2.0\n\
             [aircraft]\nstart = [3.0, 3.0]\ngoal = [93.0, 81.0]\nspeed_kt = 450.0\n\
             [limits]\namax_deg = 180.0\n[cost]\nturn_weight = 0.0\ndeviation_weight = 0.0\n\
             [search]\nneighborhood = {neighborhood}\n[[restricted]]\nname = \"scatter\"\ncells = [{}]\n",
            cells.join(", ")
        );
        let s = crate::scenario::Scenario::from_toml("scattered", &text).unwrap();
        Rules::for_scenario(&s).unwrap()
    }

    #[test]
    fn running_a_plain_search_is_stepping_it_to_the_end() {
        // `run` loops over the plain search's pop and expansion without
        // recording; `step` records each move. Both, and any mix of them,
        // must expand the same cells in the same order: the same route,
        // cost and counts.
        let outcome = |s: &Search| {
            let route = s.route().map(|r| (r.cells, r.cost));
            let st = s.stats();
            (route, st.expanded, st.pushed, st.rejected, st.max_open)
        };
        let mut queries = vec![walled((0, 39), (12, 39)), walled((3, 2), (3, 30))];
        for n in [8, 16, 32] {
            for seed in [7, 0x9e37_79b9_7f4a_7c15] {
                queries.push(scattered(n, seed));
            }
        }
        for rules in queries {
            for heuristic in [
                Heuristic::Best,
                Heuristic::Dijkstra,
                Heuristic::StraightLine,
            ] {
                let options = SearchOptions {
                    heuristic,
                    ..SearchOptions::default()
                };
                let search = || {
                    let mut s = Search::new(rules.clone(), options).unwrap();
                    s.set_jump_points(JumpPoints::Off);
                    assert!(s.plain, "plain rules");
                    s
                };
                let mut ran = search();
                ran.run();
                let want = outcome(&ran);
                assert!(want.0.is_some(), "a route");
                let mut stepped = search();
                while let Step::Expanded(_) = stepped.step() {}
                assert_eq!(outcome(&stepped), want, "stepped, {heuristic:?}");
                for k in [1, 2, 17] {
                    let mut mixed = search();
                    for _ in 0..k {
                        mixed.step();
                    }
                    mixed.run();
                    assert_eq!(outcome(&mixed), want, "{k} steps then run");
                }
            }
        }
    }
}
