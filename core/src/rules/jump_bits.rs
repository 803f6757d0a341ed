//! The free cells of a grid as 64-bit words, by rows and by columns: what
//! jump point search ([`crate::search::jump`]) reads to jump 64 cells at a
//! time. Built from the static obstacles, and cached with them
//! ([`StaticObstacles::jump_bits`](super::StaticObstacles::jump_bits)).

use crate::model::airspace::{CellId, Grid};

/// The free cells of a grid as bits, by rows and by columns, each line
/// padded with a blocked word at both ends and with a blocked line beyond
/// each edge, so that a window of 64 cells can be read anywhere a jump
/// looks.
#[derive(Debug)]
pub struct JumpBits {
    cols: i64,
    rows: i64,
    /// Words per row line (padding included).
    row_words: usize,
    /// Row `r` (from -1 to `rows`) at `(r + 1) * row_words`; bit `x + 64` of
    /// a line is the cell `x`.
    by_row: Vec<u64>,
    col_words: usize,
    /// Column `c` likewise, bit `y + 64` the cell `(c, y)`.
    by_col: Vec<u64>,
    /// The share of the free cells whose eight neighbours are all free
    /// ([`JumpBits::pays`]).
    open_share: f64,
}

/// The least share of open cells (free, with eight free neighbours) at
/// which jump point search beats the plain search ([`JumpBits::pays`]).
pub const OPEN_SHARE_TO_JUMP: f64 = 0.25;

impl JumpBits {
    /// The free cells of `grid`: those that `blocked` does not say are
    /// blocked ([`super::StaticObstacles::is_blocked_cell`]).
    pub(crate) fn new(grid: &Grid, blocked: impl Fn(CellId) -> bool) -> JumpBits {
        let (cols, rows) = (grid.cols as usize, grid.rows as usize);
        let row_words = cols.div_ceil(64) + 2;
        let col_words = rows.div_ceil(64) + 2;
        let mut by_row = vec![0u64; (rows + 2) * row_words];
        let mut by_col = vec![0u64; (cols + 2) * col_words];
        for r in 0..rows {
            for c in 0..cols {
                if !blocked(grid.id(c as u32, r as u32)) {
                    let x = c + 64;
                    by_row[(r + 1) * row_words + x / 64] |= 1 << (x % 64);
                    let y = r + 64;
                    by_col[(c + 1) * col_words + y / 64] |= 1 << (y % 64);
                }
            }
        }
        let mut bits = JumpBits {
            cols: cols as i64,
            rows: rows as i64,
            row_words,
            by_row,
            col_words,
            by_col,
            open_share: 0.0,
        };
        let (free, open) = bits.count_open();
        bits.open_share = if free == 0 {
            0.0
        } else {
            open as f64 / free as f64
        };
        bits
    }

    /// The free cells, and those of them whose eight neighbours are free
    /// too, a word of 64 cells at a time.
    pub(crate) fn count_open(&self) -> (usize, usize) {
        let (mut free, mut open) = (0, 0);
        let n = self.row_words;
        // A word of a line and the words of its cells' left and right
        // neighbours (the padding words and lines are blocked).
        let around = |line: &[u64], w: usize| {
            let x = line[w];
            (x, x << 1 | line[w - 1] >> 63, x >> 1 | line[w + 1] << 63)
        };
        for r in 1..=self.rows as usize {
            let (below, at, above) = (
                &self.by_row[(r - 1) * n..r * n],
                &self.by_row[r * n..(r + 1) * n],
                &self.by_row[(r + 1) * n..(r + 2) * n],
            );
            for w in 1..n - 1 {
                let (x, left, right) = around(at, w);
                let (b, bl, br) = around(below, w);
                let (a, al, ar) = around(above, w);
                free += x.count_ones() as usize;
                open += (x & left & right & b & bl & br & a & al & ar).count_ones() as usize;
            }
        }
        (free, open)
    }

    /// The share of the free cells whose eight neighbours are all free.
    pub fn open_share(&self) -> f64 {
        self.open_share
    }

    /// Whether jump point search is worth it on this grid: whether at
    /// least [`OPEN_SHARE_TO_JUMP`] of its free cells are open (their eight
    /// neighbours free). Where fewer are, forced neighbours end most jumps
    /// within a few cells: jump points save few expansions, and each costs
    /// several of the plain search's. On the Moving AI maps jump points beat
    /// the plain search where most free cells are open (the city and game
    /// maps, and the maze), and lose to it on the random map, where few are.
    pub fn pays(&self) -> bool {
        self.open_share >= OPEN_SHARE_TO_JUMP
    }

    /// Whether the cell `(c, r)` is inside the grid and free.
    #[inline]
    pub(crate) fn free(&self, c: i64, r: i64) -> bool {
        c >= 0 && r >= 0 && c < self.cols && r < self.rows && {
            let x = (c + 64) as usize;
            self.by_row[(r as usize + 1) * self.row_words + x / 64] >> (x % 64) & 1 == 1
        }
    }

    /// 64 cells of line `line` (a row if `horizontal`, else a column; -1 and
    /// the line past the last are blocked) from position `p` on: bit `i` is
    /// the cell `p + i`. `p` must be at least -64 and at most the line's
    /// length.
    #[inline]
    fn window(&self, horizontal: bool, line: i64, p: i64) -> u64 {
        let (bits, words, lines) = if horizontal {
            (&self.by_row, self.row_words, self.rows)
        } else {
            (&self.by_col, self.col_words, self.cols)
        };
        if line < -1 || line > lines {
            return 0;
        }
        let at = (line + 1) as usize * words;
        let x = (p + 64) as usize;
        let (w, o) = (at + x / 64, x % 64);
        if o == 0 {
            bits[w]
        } else {
            bits[w] >> o | bits[w + 1] << (64 - o)
        }
    }

    /// The straight jump from `(x, y)` one way along a row (`horizontal`,
    /// `step` the sign of dx) or a column (`step` the sign of dy), the
    /// first step included: the position along the line of the jump point
    /// it ends at, or `None` if it runs into a blocked cell first. `goal` is
    /// the goal's position on this line, if it lies on it.
    pub(crate) fn straight(
        &self,
        horizontal: bool,
        x: i64,
        y: i64,
        step: i64,
        goal: Option<i64>,
    ) -> Option<i64> {
        // Along the line: position `p`; across it: lines `q - 1` and `q + 1`.
        let (mut p, q) = if horizontal { (x, y) } else { (y, x) };
        let len = if horizontal { self.cols } else { self.rows };
        loop {
            // The 64 cells after (or before) `p`, ordered so that bit 0 is
            // the next cell along the jump.
            let (lo, ahead) = if step > 0 {
                (p + 1, true)
            } else {
                (p - 64, false)
            };
            if lo > len || lo + 63 < -1 {
                return None;
            }
            let cur = self.window(horizontal, q, lo);
            let side = |line: i64| {
                let here = self.window(horizontal, line, lo);
                // The cell one step back along the jump, beside `line`.
                let back = self.window(horizontal, line, lo - step);
                here & !back
            };
            let forced = side(q - 1) | side(q + 1);
            let mut stop = !cur | forced;
            if let Some(g) = goal
                && (lo..lo + 64).contains(&g)
            {
                stop |= 1 << (g - lo);
            }
            if stop != 0 {
                let i = if ahead {
                    stop.trailing_zeros() as i64
                } else {
                    63 - stop.leading_zeros() as i64
                };
                return (cur >> i & 1 == 1).then_some(lo + i);
            }
            p = if ahead { lo + 63 } else { lo };
        }
    }
}
