//! The moves laid on one grid: cell id steps and lengths rounded to a
//! power-of-two quantum, so that sums of lengths are exact.

use crate::model::airspace::Grid;
use crate::model::moves::Moves;

/// The most moves a neighbourhood has (32 directions), the bits of a move
/// mask.
pub const MAX_MOVES: usize = 32;

/// One move laid on a grid.
#[derive(Clone, Copy, Debug, Default)]
pub struct MoveStep {
    /// Columns moved, east positive.
    pub dx: i32,
    /// Rows moved, north positive.
    pub dy: i32,
    /// The change of cell id.
    pub id_delta: isize,
    /// The length, rounded up to a multiple of the table's quantum.
    pub length_nmi: f64,
    /// The length in quanta (0 where the table has no quantum).
    pub quanta: u64,
}

/// The moves laid on one grid: for each direction, the change of cell id
/// and the length, so that the hot loop does no division.
///
/// Lengths are rounded up to a multiple of a power of two, the quantum,
/// chosen per grid so that no sum of lengths a search forms (at most one
/// move per state and the distance to go) reaches 2^49 quanta
/// ([`G_BITS`]): those sums are then exact, in any order. Routes of equal
/// length cost exactly the same (a tie, not a rounding difference), and
/// A* on plain rules adds and compares costs as whole numbers of quanta
/// (G in 49 bits of an 8-byte record, H in quanta: the octile distance
/// exactly, the straight line rounded down,
/// [`GoalDistance::at_quanta`](crate::heuristic::closed_form::GoalDistance::at_quanta);
/// F exact, `crate::queue::RadixHeap::set_exact`). The quantum is below
/// 2^-22 of a cell's width on the largest grid (4096 x 4096, 32
/// directions; below 2^-29 on a 512 x 512 map of 8 directions), and
/// rounding up keeps every H that is a straight-line distance admissible.
#[derive(Debug)]
pub struct MoveTable {
    /// Indexed by direction; the first `len` are the neighbourhood's.
    steps: [MoveStep; MAX_MOVES],
    len: usize,
    /// The longest step along either axis: a cell at least this far from
    /// every edge has all its moves inside the grid.
    pub reach: u32,
    /// The power of two that lengths are multiples of, nmi (see above).
    quantum_nmi: f64,
    cell_nmi: f64,
    /// The longest step's length, nmi.
    longest_nmi: f64,
}

impl MoveTable {
    pub(super) fn new(grid: &Grid, moves: &Moves) -> MoveTable {
        assert!(moves.len() <= MAX_MOVES, "a move mask has 32 bits");
        let cols = grid.cols as isize;
        let longest = moves.moves.iter().map(|m| m.len).fold(1.0, f64::max);
        let mut t = MoveTable {
            steps: [MoveStep::default(); MAX_MOVES],
            len: moves.len(),
            reach: 0,
            quantum_nmi: length_quantum(grid, longest),
            cell_nmi: grid.cell_nmi,
            longest_nmi: 0.0,
        };
        for i in 0..moves.len() {
            let m = &moves.moves[i];
            let length_nmi = t.length_nmi(m.len);
            t.steps[i] = MoveStep {
                dx: m.dx,
                dy: m.dy,
                id_delta: m.dy as isize * cols + m.dx as isize,
                length_nmi,
                quanta: t.quanta(length_nmi),
            };
            t.reach = t.reach.max(m.dx.unsigned_abs()).max(m.dy.unsigned_abs());
            t.longest_nmi = t.longest_nmi.max(length_nmi);
        }
        t
    }

    /// The longest step's length, nmi.
    pub fn longest_nmi(&self) -> f64 {
        self.longest_nmi
    }

    /// The power of two that the lengths are multiples of, nmi (0 where
    /// the grid is too fine for one).
    pub fn quantum_nmi(&self) -> f64 {
        self.quantum_nmi
    }

    /// A multiple of the quantum, in quanta (0 where there is none).
    pub fn quanta(&self, nmi: f64) -> u64 {
        if self.quantum_nmi == 0.0 {
            return 0;
        }
        (nmi / self.quantum_nmi) as u64
    }

    /// The lengths of a straight and a diagonal move of one cell, as the
    /// table has them (for the octile distance and for jumps).
    pub fn octile_lengths(&self) -> (f64, f64) {
        (
            self.length_nmi(1.0),
            self.length_nmi(std::f64::consts::SQRT_2),
        )
    }

    /// The length of a move of `cells` cell widths, as the table has it
    /// (rounded up to a multiple of the quantum).
    pub fn length_nmi(&self, cells: f64) -> f64 {
        let q = self.quantum_nmi;
        let exact = cells * self.cell_nmi;
        if q == 0.0 {
            return exact;
        }
        (exact / q).ceil() * q
    }

    /// The move `dir` (below [`MAX_MOVES`]; the index wraps, so that the
    /// hot loops need no bounds check).
    #[inline(always)]
    pub fn step(&self, dir: usize) -> &MoveStep {
        &self.steps[dir % MAX_MOVES]
    }

    /// Bit `dir` set for every move from `(c, r)` that ends inside a grid of
    /// `cols x rows`.
    #[inline]
    pub fn inside_mask(&self, c: u32, r: u32, cols: u32, rows: u32) -> u32 {
        let k = self.reach;
        if c >= k && r >= k && c + k < cols && r + k < rows {
            return (1u64 << self.len).wrapping_sub(1) as u32;
        }
        let (c, r) = (c as i64, r as i64);
        (0..self.len)
            .filter(|&d| {
                let s = &self.steps[d];
                let (nc, nr) = (c + s.dx as i64, r + s.dy as i64);
                nc >= 0 && nr >= 0 && nc < cols as i64 && nr < rows as i64
            })
            .fold(0, |m, d| m | 1 << d)
    }
}

/// The bits of G in quanta: sums below `2^G_BITS` quanta are exact in an
/// `f64` (up to 2^53), and fit the 49 bits a plain search's 8-byte record
/// has for G.
pub const G_BITS: u32 = 49;

/// The quantum of a grid's move lengths (see [`MoveTable`]): the least
/// power of two `q` with `bound < 2^G_BITS q`, where `bound` exceeds every sum
/// a search forms (a path through every cell once plus the distance to go,
/// with moves of `longest` cell widths), so `q <= bound / 2^(G_BITS - 1)`.
/// 0 (no rounding) where that is not a normal number (or the bound is not
/// finite: cells of some 1e300 nmi).
fn length_quantum(grid: &Grid, longest: f64) -> f64 {
    let moves = grid.cell_count() as f64 + grid.cols as f64 + grid.rows as f64;
    let bound = moves * longest * grid.cell_nmi;
    if !bound.is_normal() {
        return 0.0;
    }
    // floor(log2(bound)), exactly: the binary exponent of a normal number.
    let exponent = ((bound.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let q = 2f64.powi(exponent + 1 - G_BITS as i32);
    if q.is_normal() { q } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::airspace::Grid;
    use crate::model::moves::Neighborhood;
    use crate::rules::{Rules, rules_on};
    use crate::scenario::Scenario;

    #[test]
    fn move_lengths_are_multiples_of_the_quantum_and_sum_exactly() {
        for (cols, cell_nmi, n) in [
            (30, 2.0, Neighborhood::N8),
            (512, 1.0, Neighborhood::N8),
            (512, 1.9, Neighborhood::N8),
            (300, 0.3, Neighborhood::N16),
            (4096, 1.0, Neighborhood::N32),
            (4096, 1.3, Neighborhood::N32),
            (4096, 1.99, Neighborhood::N32),
        ] {
            let rules = rules_on(cols, cols, cell_nmi, n);
            let t = &rules.table();
            let q = t.quantum_nmi;
            assert!(
                q > 0.0 && q == 2f64.powi(q.log2() as i32),
                "{q} is a power of two"
            );
            // The bound on the sums a search forms is below 2^49 quanta,
            // and the quantum the least power of two that makes it so.
            let longest = rules
                .moves()
                .moves
                .iter()
                .map(|m| m.len)
                .fold(1.0, f64::max);
            let bound = (cols as f64 * cols as f64 + 2.0 * cols as f64) * longest * cell_nmi;
            assert!(bound < 2f64.powi(G_BITS as i32) * q && bound >= 2f64.powi(48) * q);
            let most = if cols == 4096 { -22 } else { -29 };
            assert!(
                q < 2f64.powi(most) * cell_nmi,
                "{q} nmi for {cols} cells of {cell_nmi}"
            );
            let lengths: Vec<f64> = (0..t.len).map(|d| t.step(d).length_nmi).collect();
            for (d, &len) in lengths.iter().enumerate() {
                let exact = rules.moves().moves[d].len * cell_nmi;
                assert_eq!(
                    (len / q).fract(),
                    0.0,
                    "dir {d}: {len} is a multiple of {q}"
                );
                assert!(
                    len >= exact && len - exact < q,
                    "dir {d}: {len} rounds {exact} up"
                );
            }
            // A long walk, summed in two orders: the same bits (with the
            // lengths as they were, the orders differ in the last bits).
            let walk: Vec<f64> = (0..20_000)
                .map(|i| lengths[(i * 7 + i / 3) % t.len])
                .collect();
            let forward: f64 = walk.iter().sum();
            let backward: f64 = walk.iter().rev().sum();
            assert_eq!(forward.to_bits(), backward.to_bits(), "{cols} cells, {n:?}");
        }
    }

    /// Case 1 on a free grid of `side` x `side` cells of `cell_nmi`, from
    /// the centre of cell (0, 0) to that of cell `(side - 1, side / 2)`.
    fn free_grid(side: u32, cell_nmi: f64) -> Scenario {
        let mut s = Scenario::from_toml("case1.toml", crate::scenario::CASE1_TOML).unwrap();
        s.grid = Grid {
            cols: side,
            rows: side,
            cell_nmi,
        };
        let centre = |c: u32, r: u32| {
            crate::model::geometry::v2((c as f64 + 0.5) * cell_nmi, (r as f64 + 0.5) * cell_nmi)
        };
        s.aircraft.start = centre(0, 0);
        s.aircraft.goal = centre(side - 1, side / 2);
        (s.restricted, s.weather, s.traffic, s.updates) = Default::default();
        s.limits.dmax_nmi = None;
        s.aircraft.initial_heading_deg = None;
        s
    }

    #[test]
    fn grids_outside_the_bounds_of_a_scenario_are_refused_not_planned() {
        // Cells of 1e155 nmi made costs overflow to a route "found" at an
        // infinite cost; the rules refuse them, naming the field.
        for cell_nmi in [1e308, 1e155, 1e-300, 0.0, f64::NAN] {
            let s = free_grid(2, cell_nmi);
            let e = Rules::for_scenario(&s).unwrap_err();
            assert!(
                e.to_string().starts_with("grid.cell_nmi: expected"),
                "{cell_nmi}: {e}"
            );
        }
        // The extremes a scenario may have plan with a quantum.
        for cell_nmi in [crate::scenario::MIN_CELL_NMI, crate::scenario::MAX_CELL_NMI] {
            let s = free_grid(21, cell_nmi);
            let r = Rules::for_scenario(&s).unwrap();
            assert!(r.table().quantum_nmi() > 0.0, "{cell_nmi}");
            let mut search =
                crate::search::Search::new(r.clone(), crate::search::SearchOptions::default())
                    .unwrap();
            let route = search.run().expect("a route on a free grid");
            assert_eq!(*route.cells.last().unwrap(), r.goal);
        }
    }
}
