//! H in closed form, for a plain search: the octile distance with 8
//! directions, else the straight line.

use crate::model::moves::Neighborhood;
use crate::rules::Rules;

/// H(n) of a plain search ([`GoalDistance::of`]), for cells given by
/// column and row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalDistance {
    goal: (i64, i64),
    cell_nmi: f64,
    /// For the octile distance: the lengths of a straight and a diagonal
    /// move as the move table has them, so that H is exact like G.
    octile: Option<(f64, f64)>,
    /// The same in quanta of the move table.
    octile_quanta: Option<(u64, u64)>,
    quantum_nmi: f64,
}

impl GoalDistance {
    /// H of a plain search ([`Rules::is_plain`]), a lower bound on the cost
    /// from a cell to the goal: the straight-line distance, or with 8
    /// directions the octile distance (the length of the shortest
    /// 8-direction path on an open grid), which is tighter and still never
    /// more than any route's cost. Both are consistent: a move costs at
    /// least the drop in H it makes. For cells given by column and row (no
    /// division, no lookups). Other rules go round the static obstacles
    /// ([`crate::heuristic::around_obstacles`]; [`crate::search::Search::h`] gives the H a
    /// search uses).
    pub fn of(rules: &Rules) -> GoalDistance {
        let (gc, gr) = rules.grid().col_row(rules.goal);
        let t = &rules.table();
        let octile = (rules.moves().neighborhood == Neighborhood::N8).then(|| t.octile_lengths());
        GoalDistance {
            goal: (gc as i64, gr as i64),
            cell_nmi: rules.grid().cell_nmi,
            octile,
            octile_quanta: octile.map(|(s, d)| (t.quanta(s), t.quanta(d))),
            quantum_nmi: t.quantum_nmi(),
        }
    }

    /// H at the cell `(c, r)`, nmi.
    #[inline]
    pub fn at(&self, c: i64, r: i64) -> f64 {
        let dx = (c - self.goal.0).abs() as f64;
        let dy = (r - self.goal.1).abs() as f64;
        if let Some((straight, diagonal)) = self.octile {
            let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
            return (hi - lo) * straight + lo * diagonal;
        }
        (dx * dx + dy * dy).sqrt() * self.cell_nmi
    }

    /// H at the cell `(c, r)` in quanta of the move table, for a search
    /// whose G is in quanta (where the table has a quantum). The octile
    /// distance is a whole number of quanta, exactly [`GoalDistance::at`];
    /// the straight line is rounded down, and one quantum less against
    /// the rounding of the square root, so it stays admissible and
    /// consistent (G is whole quanta: if `h(a) <= c + h(b)` then
    /// `floor(h(a)) <= c + floor(h(b))`).
    #[inline]
    pub fn at_quanta(&self, c: i64, r: i64) -> u64 {
        let dx = (c - self.goal.0).unsigned_abs();
        let dy = (r - self.goal.1).unsigned_abs();
        if let Some((straight, diagonal)) = self.octile_quanta {
            let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
            return (hi - lo) * straight + lo * diagonal;
        }
        ((self.at(c, r) / self.quantum_nmi) as u64).saturating_sub(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::airspace::CellId;
    use crate::model::moves::Neighborhood;
    use crate::rules::rules_on;

    #[test]
    fn the_octile_distance_is_the_exact_cost_of_a_free_path() {
        let mut rules = rules_on(512, 512, 1.0, Neighborhood::N8);
        rules.goal = rules.grid().id(500, 3);
        let h = GoalDistance::of(&rules);
        let (straight, diagonal) = (
            rules.table().step(2).length_nmi,
            rules.table().step(1).length_nmi,
        );
        assert_eq!(
            (rules.moves().moves[2].dx, rules.moves().moves[2].dy),
            (1, 0)
        );
        assert_eq!(rules.moves().moves[1].dx.abs(), 1);
        assert_eq!(rules.moves().moves[1].dy.abs(), 1);
        for (c, r) in [(0i64, 511i64), (17, 400), (499, 3), (500, 3), (3, 3)] {
            let (dx, dy) = ((500 - c).abs(), (3 - r).abs());
            // Diagonal moves first, then straight ones, added one by one.
            let mut g = 0.0;
            for _ in 0..dx.min(dy) {
                g += diagonal;
            }
            for _ in 0..(dx - dy).abs() {
                g += straight;
            }
            assert_eq!(h.at(c, r), g, "({c}, {r})");
        }
    }

    #[test]
    fn h_in_quanta_is_exact_for_8_moves_and_consistent_for_all() {
        for n in [Neighborhood::N8, Neighborhood::N16, Neighborhood::N32] {
            let mut rules = rules_on(64, 48, 2.0, n);
            rules.goal = rules.grid().id(41, 7);
            let h = GoalDistance::of(&rules);
            let q = rules.table().quantum_nmi();
            for cell in 0..rules.grid().cell_count() as CellId {
                let (c, r) = rules.grid().col_row(cell);
                let (c, r) = (c as i64, r as i64);
                let hq = h.at_quanta(c, r);
                if n == Neighborhood::N8 {
                    assert_eq!(hq as f64 * q, h.at(c, r), "({c}, {r})");
                } else {
                    assert!(hq as f64 * q <= h.at(c, r), "({c}, {r}) {n:?}");
                }
                // Consistent: no move lowers G + H.
                for d in 0..rules.moves().len() {
                    let s = rules.table().step(d);
                    let (c2, r2) = (c + s.dx as i64, r + s.dy as i64);
                    if (0..64).contains(&c2) && (0..48).contains(&r2) {
                        assert!(
                            hq <= s.quanta + h.at_quanta(c2, r2),
                            "({c}, {r}) dir {d} {n:?}"
                        );
                    }
                }
            }
        }
    }
}
