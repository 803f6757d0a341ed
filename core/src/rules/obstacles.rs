//! The static obstacles compiled once per grid and neighbourhood: for every
//! cell, a bit per move that touches a static area or static weather.

use super::{JumpBits, Rule};
use crate::model::airspace::{CellId, Grid, Weather};
use crate::model::geometry::{Shape, TOUCH_EPS};
use crate::model::moves::Moves;

/// A fixed-size set of bits.
#[derive(Clone, Debug, Default)]
struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Bits {
        Bits(vec![0; n.div_ceil(64)])
    }
    #[inline]
    fn get(&self, i: usize) -> bool {
        self.0[i >> 6] >> (i & 63) & 1 == 1
    }
    fn set(&mut self, i: usize) {
        self.0[i >> 6] |= 1 << (i & 63);
    }
}

/// Everything static about the obstacles, compiled once per scenario and
/// neighbourhood: for every cell, a bit per direction saying whether the
/// move that way touches a static area, and another for static weather, so
/// that judging a move against them is one load and one bit test.
#[derive(Debug)]
pub struct StaticObstacles {
    restricted_cells: Bits,
    /// Obstacle cells of both layers (restricted and weather).
    blocked_cells: Bits,
    /// Whether every static obstacle is a set of cells (no shapes, no
    /// margins), so that a move is blocked exactly when a cell of its
    /// footprint is: what jump point search needs.
    cells_only: bool,
    /// For every cell, a bit per move that touches a static area (an
    /// obstacle cell in its footprint, or a shape) and, above those, a bit
    /// per move that touches static weather (grown by its margin): one
    /// load judges every move from a cell. As narrow as the neighbourhood
    /// allows, to keep the array small (see [`Self::masks`]).
    masks: Masks,
    /// The free cells as bits, for jump point search, made when first
    /// asked for.
    jump_bits: std::sync::OnceLock<JumpBits>,
    /// The grid they were compiled for.
    grid: Grid,
}

impl StaticObstacles {
    /// Compiles the static areas, and the weather that does not move.
    pub fn compile<'a>(
        grid: &Grid,
        moves: &Moves,
        areas: impl Iterator<Item = &'a Shape>,
        static_weather: impl Iterator<Item = &'a Weather>,
    ) -> StaticObstacles {
        let n = grid.cell_count();
        let mut restricted_cells = Bits::new(n);
        let mut weather_cells = Bits::new(n);
        let mut restricted = vec![0u32; n];
        let mut weather = vec![0u32; n];
        let mut cells_only = true;
        for shape in areas {
            match shape {
                Shape::Cells { cells, .. } => {
                    for c in cells {
                        restricted_cells.set(grid.id(c[0], c[1]) as usize);
                    }
                }
                other => {
                    cells_only = false;
                    mark_moves(grid, moves, other, 0.0, &mut restricted)
                }
            }
        }
        for w in static_weather {
            match &w.shape {
                Shape::Cells { cells, .. } if w.margin_nmi == 0.0 => {
                    for c in cells {
                        weather_cells.set(grid.id(c[0], c[1]) as usize);
                    }
                }
                other => {
                    cells_only = false;
                    mark_moves(grid, moves, other, w.margin_nmi, &mut weather)
                }
            }
        }
        mark_cell_moves(grid, moves, &restricted_cells, &mut restricted);
        mark_cell_moves(grid, moves, &weather_cells, &mut weather);
        let mut blocked_cells = restricted_cells.clone();
        for (b, w) in blocked_cells.0.iter_mut().zip(&weather_cells.0) {
            *b |= w;
        }
        let masks = Masks::new(moves.len(), &restricted, &weather);
        StaticObstacles {
            blocked_cells,
            cells_only,
            restricted_cells,
            masks,
            jump_bits: std::sync::OnceLock::new(),
            grid: *grid,
        }
    }

    /// The free cells as bits ([`JumpBits`]) of the grid
    /// these obstacles were compiled for.
    pub fn jump_bits(&self) -> &JumpBits {
        self.jump_bits
            .get_or_init(|| JumpBits::new(&self.grid, |c| self.is_blocked_cell(c)))
    }

    /// Whether a cell is an obstacle cell of the restricted layer.
    pub fn is_restricted_cell(&self, cell: CellId) -> bool {
        self.restricted_cells.get(cell as usize)
    }

    /// Whether a cell is an obstacle cell of either layer.
    #[inline]
    pub fn is_blocked_cell(&self, cell: CellId) -> bool {
        self.blocked_cells.get(cell as usize)
    }

    /// Whether every static obstacle is a set of cells.
    pub fn cells_only(&self) -> bool {
        self.cells_only
    }

    /// The moves from `cell` that touch a static area (bit `dir`), and
    /// those that touch static weather (bit `32 + dir`): [`Self::blocks`]
    /// for every move at once.
    #[inline]
    pub fn masks(&self, cell: CellId) -> u64 {
        self.masks.get(cell as usize)
    }

    /// The static rule the move `dir` from `cell` breaks, if any.
    #[inline]
    pub fn blocks(&self, cell: CellId, dir: usize) -> Option<Rule> {
        StaticObstacles::blocked_by(self.masks(cell), dir)
    }

    /// [`Self::blocks`] from the cell's [`Self::masks`].
    #[inline]
    pub fn blocked_by(m: u64, dir: usize) -> Option<Rule> {
        if m >> dir & 1 == 1 {
            Some(Rule::Restricted)
        } else if m >> (32 + dir) & 1 == 1 {
            Some(Rule::Weather)
        } else {
            None
        }
    }
}

/// The obstacle masks of [`StaticObstacles`]: `d` bits for the restricted
/// moves, then `d` for the weather, `d` the number of moves (8, 16 or 32).
#[derive(Debug)]
enum Masks {
    D8(Vec<u16>),
    D16(Vec<u32>),
    D32(Vec<u64>),
}

impl Masks {
    fn new(moves: usize, restricted: &[u32], weather: &[u32]) -> Masks {
        let pairs = restricted.iter().zip(weather);
        match moves {
            0..=8 => Masks::D8(pairs.map(|(&r, &w)| (r | w << 8) as u16).collect()),
            9..=16 => Masks::D16(pairs.map(|(&r, &w)| r | w << 16).collect()),
            _ => Masks::D32(pairs.map(|(&r, &w)| r as u64 | (w as u64) << 32).collect()),
        }
    }

    /// The masks of cell `i`, the restricted moves in bits 0..32 and the
    /// weather in bits 32..64.
    #[inline]
    fn get(&self, i: usize) -> u64 {
        match self {
            Masks::D8(m) => {
                let x = m[i] as u64;
                x & 0xff | (x >> 8) << 32
            }
            Masks::D16(m) => {
                let x = m[i] as u64;
                x & 0xffff | (x >> 16) << 32
            }
            Masks::D32(m) => m[i],
        }
    }
}

/// Marks every move whose footprint holds an obstacle cell: for each
/// obstacle cell and each footprint offset, the move from the cell that
/// far back (work in proportion to the obstacle cells, not the grid).
fn mark_cell_moves(grid: &Grid, moves: &Moves, cells: &Bits, masks: &mut [u32]) {
    for (w, &word) in cells.0.iter().enumerate() {
        let mut bits = word;
        while bits != 0 {
            let x = w * 64 + bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let (cx, cy) = grid.col_row(x as CellId);
            for (d, m) in moves.moves.iter().enumerate() {
                for &(fx, fy) in &m.footprint {
                    let (ox, oy) = (cx as i64 - fx as i64, cy as i64 - fy as i64);
                    let (Some(origin), Some(_)) = (
                        grid.checked_id(ox, oy),
                        grid.checked_id(ox + m.dx as i64, oy + m.dy as i64),
                    ) else {
                        continue;
                    };
                    masks[origin as usize] |= 1 << d;
                }
            }
        }
    }
}

/// Marks every move that passes within `margin` of `shape`.
fn mark_moves(grid: &Grid, moves: &Moves, shape: &Shape, margin: f64, masks: &mut [u32]) {
    let reach = moves.moves.iter().map(|m| m.len).fold(0.0, f64::max) * grid.cell_nmi;
    let b = shape.bbox().grown(margin + reach + grid.cell_nmi);
    let s = grid.cell_nmi;
    let c0 = (b.min.x / s).floor().max(0.0) as i64;
    let r0 = (b.min.y / s).floor().max(0.0) as i64;
    let c1 = ((b.max.x / s).ceil() as i64).min(grid.cols as i64 - 1);
    let r1 = ((b.max.y / s).ceil() as i64).min(grid.rows as i64 - 1);
    for r in r0..=r1 {
        for c in c0..=c1 {
            let from = grid.id(c as u32, r as u32);
            let a = grid.centre(from);
            for (k, m) in moves.moves.iter().enumerate() {
                let Some(to) = grid.checked_id(c + m.dx as i64, r + m.dy as i64) else {
                    continue;
                };
                if shape.segment_distance(a, grid.centre(to)) <= margin + TOUCH_EPS {
                    masks[from as usize] |= 1 << k;
                }
            }
        }
    }
}
