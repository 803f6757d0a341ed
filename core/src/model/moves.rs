//! The move set of the grid: the 8, 16 or 32 directions a route may take from
//! a cell centre, their lengths, headings and turn angles, and the exact set
//! of cells each move's segment touches (its footprint).

use crate::model::geometry::{angle_between_deg, heading_deg, v2};
use serde::{Deserialize, Serialize};

/// How many move directions the search may use: all `(dx, dy)` with
/// `gcd(|dx|, |dy|) = 1` and `max(|dx|, |dy|) <= 1, 2 or 3`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "u32", into = "u32")]
pub enum Neighborhood {
    /// 8 directions, `max(|dx|, |dy|) = 1`: the four axes and the diagonals.
    N8,
    /// 16 directions, `max(|dx|, |dy|) <= 2`: adds the knight's moves.
    N16,
    /// 32 directions, `max(|dx|, |dy|) <= 3`.
    N32,
}

impl Neighborhood {
    /// The number of directions: 8, 16 or 32 (as a file writes it).
    pub fn count(self) -> usize {
        match self {
            Neighborhood::N8 => 8,
            Neighborhood::N16 => 16,
            Neighborhood::N32 => 32,
        }
    }

    fn reach(self) -> i32 {
        match self {
            Neighborhood::N8 => 1,
            Neighborhood::N16 => 2,
            Neighborhood::N32 => 3,
        }
    }
}

impl TryFrom<u32> for Neighborhood {
    type Error = String;
    fn try_from(n: u32) -> Result<Self, String> {
        match n {
            8 => Ok(Neighborhood::N8),
            16 => Ok(Neighborhood::N16),
            32 => Ok(Neighborhood::N32),
            _ => Err(format!("expected 8, 16 or 32 move directions, found {n}")),
        }
    }
}

impl From<Neighborhood> for u32 {
    fn from(n: Neighborhood) -> u32 {
        n.count() as u32
    }
}

/// One move direction.
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// Columns moved, east positive.
    pub dx: i32,
    /// Rows moved, north positive.
    pub dy: i32,
    /// Length in cells.
    pub len: f64,
    /// Heading in degrees, 0 = north, clockwise.
    pub heading_deg: f64,
    /// The cells other than the origin that the closed segment from the
    /// origin cell's centre to the target cell's centre touches, target
    /// included, as offsets. A segment that only touches a corner of a cell
    /// touches it, so a diagonal move needs both cells beside it free (the
    /// Moving AI "no corner cutting" rule).
    /// Offsets are `(dcol, drow)`, as `dx` and `dy`.
    pub footprint: Vec<(i32, i32)>,
}

/// The moves of a neighbourhood, ordered clockwise from north, with the turn
/// angle between every pair.
#[derive(Clone, Debug)]
pub struct Moves {
    /// The neighbourhood the moves are of.
    pub neighborhood: Neighborhood,
    /// The moves, by increasing heading from 0 (north); a direction's
    /// index in it is the one the search and [`Moves::turn`] use.
    pub moves: Vec<Move>,
    /// `turn[a * n + b]`: degrees turned when a move `b` follows a move `a`.
    turn: Vec<f64>,
}

fn gcd(a: i32, b: i32) -> i32 {
    if b == 0 { a.abs() } else { gcd(b, a % b) }
}

impl Moves {
    /// The moves of a neighbourhood, with their footprints and turn table.
    pub fn new(neighborhood: Neighborhood) -> Moves {
        let k = neighborhood.reach();
        let mut moves = Vec::new();
        for dx in -k..=k {
            for dy in -k..=k {
                if (dx, dy) != (0, 0) && gcd(dx, dy) == 1 {
                    let d = v2(dx as f64, dy as f64);
                    moves.push(Move {
                        dx,
                        dy,
                        len: d.norm(),
                        heading_deg: heading_deg(d),
                        footprint: footprint(dx, dy),
                    });
                }
            }
        }
        moves.sort_by(|a, b| a.heading_deg.total_cmp(&b.heading_deg));
        debug_assert_eq!(moves.len(), neighborhood.count());
        let n = moves.len();
        let mut turn = vec![0.0; n * n];
        for a in 0..n {
            for b in 0..n {
                let da = v2(moves[a].dx as f64, moves[a].dy as f64);
                let db = v2(moves[b].dx as f64, moves[b].dy as f64);
                turn[a * n + b] = if a == b {
                    0.0
                } else {
                    angle_between_deg(da, db)
                };
            }
        }
        Moves {
            neighborhood,
            moves,
            turn,
        }
    }

    /// The number of moves (8, 16 or 32).
    pub fn len(&self) -> usize {
        self.moves.len()
    }

    /// Whether there are no moves (never, for a set made by [`Moves::new`]).
    pub fn is_empty(&self) -> bool {
        self.moves.is_empty()
    }

    /// Degrees turned when move `b` follows move `a`.
    #[inline]
    pub fn turn(&self, a: usize, b: usize) -> f64 {
        self.turn[a * self.moves.len() + b]
    }

    /// The index of the move `(dx, dy)`, if it is one of this set.
    pub fn index_of(&self, dx: i32, dy: i32) -> Option<usize> {
        self.moves.iter().position(|m| m.dx == dx && m.dy == dy)
    }

    /// The distinct turn angles between moves, ascending: the only values
    /// of Amax at which the set of allowed routes changes.
    pub fn distinct_turns(&self) -> Vec<f64> {
        let mut t: Vec<f64> = self.turn.clone();
        t.sort_by(f64::total_cmp);
        t.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        t
    }
}

/// Exact footprint of the move `(dx, dy)`: in half-cell units the segment
/// runs from `(1, 1)` to `(1 + 2dx, 1 + 2dy)` and cell `(i, j)` is the square
/// `[2i, 2i + 2] x [2j, 2j + 2]`; the closed segment meets the closed square
/// iff the parameter intervals of the two axes overlap inside `[0, 1]`.
/// Every comparison is between integers, so corner touches are exact.
fn footprint(dx: i32, dy: i32) -> Vec<(i32, i32)> {
    // A parameter interval as fractions num/den with den > 0.
    fn interval(d: i32, i: i32) -> Option<((i64, i64), (i64, i64))> {
        // Need 2i <= 1 + 2 d t <= 2i + 2.
        if d == 0 {
            return if 2 * i <= 1 && 1 <= 2 * i + 2 {
                Some(((0, 1), (1, 1)))
            } else {
                None
            };
        }
        let (mut lo, mut hi) = (
            ((2 * i - 1) as i64, (2 * d) as i64),
            ((2 * i + 1) as i64, (2 * d) as i64),
        );
        if d < 0 {
            lo = (-lo.0, -lo.1);
            hi = (-hi.0, -hi.1);
            std::mem::swap(&mut lo, &mut hi);
        }
        Some((lo, hi))
    }
    fn le(a: (i64, i64), b: (i64, i64)) -> bool {
        a.0 * b.1 <= b.0 * a.1
    }
    fn max(a: (i64, i64), b: (i64, i64)) -> (i64, i64) {
        if le(a, b) { b } else { a }
    }
    fn min(a: (i64, i64), b: (i64, i64)) -> (i64, i64) {
        if le(a, b) { a } else { b }
    }
    let mut out = Vec::new();
    for i in dx.min(0) - 1..=dx.max(0) + 1 {
        for j in dy.min(0) - 1..=dy.max(0) + 1 {
            if (i, j) == (0, 0) {
                continue;
            }
            let (Some(ix), Some(iy)) = (interval(dx, i), interval(dy, j)) else {
                continue;
            };
            let lo = max(max(ix.0, iy.0), (0, 1));
            let hi = min(min(ix.1, iy.1), (1, 1));
            if le(lo, hi) {
                out.push((i, j));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbourhoods_have_the_documented_sizes() {
        for n in [Neighborhood::N8, Neighborhood::N16, Neighborhood::N32] {
            let m = Moves::new(n);
            assert_eq!(m.len(), n.count());
            // Clockwise from north.
            assert_eq!((m.moves[0].dx, m.moves[0].dy), (0, 1));
            for w in m.moves.windows(2) {
                assert!(w[0].heading_deg < w[1].heading_deg);
            }
        }
    }

    #[test]
    fn footprints_are_exact() {
        let f = |dx, dy| {
            let mut v = footprint(dx, dy);
            v.sort();
            v
        };
        assert_eq!(f(1, 0), vec![(1, 0)]);
        // A diagonal touches both cells beside it at the corner.
        assert_eq!(f(1, 1), vec![(0, 1), (1, 0), (1, 1)]);
        // (2, 1) passes through the edge midpoint between (1, 0) and (1, 1).
        assert_eq!(f(2, 1), vec![(1, 0), (1, 1), (2, 1)]);
        // (3, 1) from (0.5, 0.5) to (3.5, 1.5) passes through the grid
        // corner (2, 1), which four cells share.
        assert_eq!(f(3, 1), vec![(1, 0), (1, 1), (2, 0), (2, 1), (3, 1)]);
        assert_eq!(f(-1, -1), vec![(-1, -1), (-1, 0), (0, -1)]);
    }

    #[test]
    fn turn_table_is_symmetric_and_reversal_is_180() {
        let m = Moves::new(Neighborhood::N16);
        let n = m.len();
        for a in 0..n {
            for b in 0..n {
                assert!((m.turn(a, b) - m.turn(b, a)).abs() < 1e-12);
            }
            let rev = m.index_of(-m.moves[a].dx, -m.moves[a].dy).unwrap();
            assert!((m.turn(a, rev) - 180.0).abs() < 1e-9);
        }
        let t = m.distinct_turns();
        assert_eq!(t[0], 0.0);
        assert!((t[t.len() - 1] - 180.0).abs() < 1e-9);
    }
}
