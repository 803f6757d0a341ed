//! The static obstacles compiled once per grid and neighbourhood: for every
//! cell, a bit per move that touches a static area or static weather.

use super::{JumpBits, Rule};
use crate::model::airspace::{CellId, Grid, Weather};
use crate::model::geometry::{CULL_EPS, Rect, Shape, TOUCH_EPS, Vec2, segment_segment_distance};
use crate::model::moves::{Move, Moves};
use crate::model::polygon::EdgeIndex;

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

/// The cells `(c0, c1, r0, r1)` (inclusive, clamped to the grid) whose
/// moves may pass within `margin` of `shape`: its box grown by the margin,
/// the longest move and a cell.
fn cells_near(grid: &Grid, moves: &Moves, shape: &Shape, margin: f64) -> (i64, i64, i64, i64) {
    let reach = moves.moves.iter().map(|m| m.len).fold(0.0, f64::max) * grid.cell_nmi;
    let b = shape.bbox().grown(margin + reach + grid.cell_nmi);
    let s = grid.cell_nmi;
    let c0 = (b.min.x / s).floor().max(0.0) as i64;
    let r0 = (b.min.y / s).floor().max(0.0) as i64;
    let c1 = ((b.max.x / s).ceil() as i64).min(grid.cols as i64 - 1);
    let r1 = ((b.max.y / s).ceil() as i64).min(grid.rows as i64 - 1);
    (c0, c1, r0, r1)
}

/// Marks every move that passes within `margin` of `shape`.
fn mark_moves(grid: &Grid, moves: &Moves, shape: &Shape, margin: f64, masks: &mut [u32]) {
    if let Shape::Polygon(pts) = shape {
        return mark_polygon_moves(grid, moves, pts, shape, margin, masks);
    }
    mark_moves_one_by_one(grid, moves, shape, margin, masks);
}

/// [`mark_moves`] by [`Shape::segment_distance`] of every move near the
/// shape: the reference for polygons, the way for the other shapes.
fn mark_moves_one_by_one(
    grid: &Grid,
    moves: &Moves,
    shape: &Shape,
    margin: f64,
    masks: &mut [u32],
) {
    let (c0, c1, r0, r1) = cells_near(grid, moves, shape, margin);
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

/// [`mark_moves_one_by_one`] for a polygon, with the same answers, in time
/// that grows with the moves near its edges rather than with the moves
/// times the edges. [`Shape::segment_distance`] of a polygon is 0 when an
/// end of the move is in it
/// ([`polygon_contains`](crate::model::geometry::polygon_contains)), else
/// the least [`segment_segment_distance`] to an edge. So a move is marked
/// when an end's cell centre is inside by the crossing count (worked out
/// once per cell, a row at a time), or when an edge near it (from an
/// [`EdgeIndex`]) is within the margin: an end on an edge, the other way
/// `polygon_contains` says yes, is at distance 0 from it by the very same
/// [`point_segment_distance`](crate::model::geometry::point_segment_distance)
/// call, which the edge's distance takes the least of. An edge farther
/// from the move's box than the margin and some slack above rounding
/// cannot be within the margin (nor meet the move: the crossing test is
/// exact), so only the edges near the box are looked at.
fn mark_polygon_moves(
    grid: &Grid,
    moves: &Moves,
    pts: &[Vec2],
    shape: &Shape,
    margin: f64,
    masks: &mut [u32],
) {
    let (c0, c1, r0, r1) = cells_near(grid, moves, shape, margin);
    if c0 > c1 || r0 > r1 {
        return;
    }
    let reach = |d: fn(&Move) -> i32| {
        moves
            .moves
            .iter()
            .map(|m| d(m).unsigned_abs() as i64)
            .max()
            .unwrap_or(0)
    };
    let (dx, dy) = (reach(|m| m.dx), reach(|m| m.dy));
    let scale = pts
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .fold(grid.bounds().max.x.max(grid.bounds().max.y), f64::max);
    let slack = CULL_EPS * (1.0 + scale);
    let limit = margin + TOUCH_EPS;
    let mut index = EdgeIndex::new(pts, grid.cell_nmi, slack);
    // Whether each cell centre of the cells near, and of those their moves
    // reach, is in the polygon.
    let w = Window {
        c0: (c0 - dx).max(0),
        c1: (c1 + dx).min(grid.cols as i64 - 1),
        r0: (r0 - dy).max(0),
        r1: (r1 + dy).min(grid.rows as i64 - 1),
    };
    let inside = centres_inside(grid, &w, pts);
    for r in r0..=r1 {
        for c in c0..=c1 {
            let from = grid.id(c as u32, r as u32);
            let a = grid.centre(from);
            let a_inside = inside[w.at(c, r)];
            for (k, m) in moves.moves.iter().enumerate() {
                let (tc, tr) = (c + m.dx as i64, r + m.dy as i64);
                let Some(to) = grid.checked_id(tc, tr) else {
                    continue;
                };
                let b = grid.centre(to);
                let near = a_inside || inside[w.at(tc, tr)] || {
                    let around = Rect {
                        min: a.inf(&b),
                        max: a.sup(&b),
                    }
                    .grown(limit * (1.0 + CULL_EPS) + slack);
                    index.any_near(&around, |p, q| {
                        segment_segment_distance(a, b, p, q) <= limit
                    })
                };
                if near {
                    masks[from as usize] |= 1 << k;
                }
            }
        }
    }
}

/// A block of cells, `c0..=c1` x `r0..=r1`, inside the grid.
struct Window {
    c0: i64,
    c1: i64,
    r0: i64,
    r1: i64,
}

impl Window {
    #[inline]
    fn at(&self, c: i64, r: i64) -> usize {
        ((r - self.r0) * (self.c1 - self.c0 + 1) + (c - self.c0)) as usize
    }
}

/// Whether the centre of every cell of the window is inside the polygon
/// by [`polygon_contains`](crate::model::geometry::polygon_contains)'s
/// crossing count: an odd count of the edges that cross the centre's row
/// east of it, the crossings' abscissas computed as it computes them and
/// sorted once per row. (Centres on an edge are left to the edge test.)
fn centres_inside(grid: &Grid, w: &Window, pts: &[Vec2]) -> Vec<bool> {
    let n = pts.len();
    let mut inside = vec![false; w.at(w.c1, w.r1) + 1];
    // The edges by their lower end, to sweep the rows northwards.
    let mut by_low: Vec<usize> = (0..n).collect();
    by_low.sort_by(|&i, &j| {
        let low = |e: usize| pts[e].y.min(pts[(e + 1) % n].y);
        low(i).total_cmp(&low(j))
    });
    let mut next = 0;
    let mut crossing: Vec<usize> = Vec::new();
    let mut xs: Vec<f64> = Vec::new();
    for r in w.r0..=w.r1 {
        let y = grid.centre(grid.id(w.c0 as u32, r as u32)).y;
        // The edges whose ends lie on either side of the row: `a.y > y`
        // for one end only.
        while next < n && pts[by_low[next]].y.min(pts[(by_low[next] + 1) % n].y) <= y {
            crossing.push(by_low[next]);
            next += 1;
        }
        crossing.retain(|&e| pts[e].y.max(pts[(e + 1) % n].y) > y);
        xs.clear();
        for &e in &crossing {
            let (a, b) = (pts[e], pts[(e + 1) % n]);
            if (a.y > y) != (b.y > y) {
                let x = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
                if !x.is_nan() {
                    xs.push(x);
                }
            }
        }
        xs.sort_by(f64::total_cmp);
        for c in w.c0..=w.c1 {
            let p = grid.centre(grid.id(c as u32, r as u32));
            let east = xs.len() - xs.partition_point(|&x| x <= p.x);
            inside[w.at(c, r)] = east % 2 == 1;
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::v2;
    use crate::model::moves::Neighborhood;
    use crate::model::polygon::sort_by_angle;
    use proptest::prelude::*;

    /// The masks of both ways for the polygon, equal bit for bit.
    fn same_masks(
        grid: &Grid,
        hood: Neighborhood,
        pts: &[Vec2],
        margin: f64,
    ) -> Result<(), String> {
        let moves = Moves::new(hood);
        let shape = Shape::Polygon(pts.to_vec());
        let mut fast = vec![0u32; grid.cell_count()];
        let mut slow = vec![0u32; grid.cell_count()];
        mark_moves(grid, &moves, &shape, margin, &mut fast);
        mark_moves_one_by_one(grid, &moves, &shape, margin, &mut slow);
        match fast.iter().zip(&slow).position(|(f, s)| f != s) {
            None => Ok(()),
            Some(i) => Err(format!(
                "cell {:?}: {:#b} by the index, {:#b} move by move",
                grid.col_row(i as CellId),
                fast[i],
                slow[i]
            )),
        }
    }

    #[test]
    fn polygon_masks_match_on_known_polygons() {
        let grid = Grid {
            cols: 24,
            rows: 20,
            cell_nmi: 1.0,
        };
        let polys: Vec<Vec<Vec2>> = vec![
            // Vertices on cell centres, edges along rows of centres.
            vec![v2(2.5, 2.5), v2(10.5, 2.5), v2(10.5, 9.5), v2(2.5, 9.5)],
            // A thin diagonal sliver between centres, and a comb.
            vec![v2(1.0, 1.0), v2(20.0, 15.0), v2(20.0, 15.2)],
            (0..8)
                .flat_map(|k| {
                    let x = 2.0 + 2.0 * k as f64;
                    [v2(x, 3.0), v2(x, 17.5), v2(x + 1.0, 17.5), v2(x + 1.0, 3.0)]
                })
                .chain([v2(18.5, 2.0), v2(2.0, 2.0)])
                .collect(),
            // Partly outside the grid, and far larger than it.
            vec![v2(-5.0, -5.0), v2(12.5, 4.5), v2(3.0, 30.0)],
            vec![v2(-1e4, -1e4), v2(1e4, -1e4), v2(0.0, 1e4)],
        ];
        for pts in &polys {
            for hood in [Neighborhood::N8, Neighborhood::N16, Neighborhood::N32] {
                for margin in [0.0, 0.5, 2.25] {
                    same_masks(&grid, hood, pts, margin).unwrap();
                }
            }
        }
        // An edge on the line of a move 12 nmi away (cells of 0.7 nmi, so
        // the points round): a crossing test that rounds its orientations
        // says they cross.
        let grid = Grid {
            cols: 30,
            rows: 40,
            cell_nmi: 0.7,
        };
        let pts =
            [(43, 61), (27, 37), (11, 1)].map(|(x, y)| v2(x as f64 * 0.5, y as f64 * 0.5) * 0.7);
        same_masks(&grid, Neighborhood::N32, &pts, 0.0).unwrap();
    }

    fn polygon(side: f64) -> impl Strategy<Value = Vec<Vec2>> {
        prop_oneof![
            // Random points on a half-cell lattice: on centres, on grid
            // lines, on each other's edges.
            prop::collection::vec(
                (-2..=(2.0 * side) as i32 + 2, -2..=(2.0 * side) as i32 + 2),
                3..30
            )
            .prop_map(|p| p
                .iter()
                .map(|&(x, y)| v2(x as f64 * 0.5, y as f64 * 0.5))
                .collect()),
            // Random points anywhere, sorted by angle about the centre
            // of the grid (mostly simple).
            prop::collection::vec((-0.1 * side..1.1 * side, -0.1 * side..1.1 * side), 3..60)
                .prop_map(move |p| {
                    let c = v2(side / 2.0, side / 2.0);
                    let mut pts: Vec<Vec2> = p.iter().map(|&(x, y)| v2(x, y)).collect();
                    sort_by_angle(&mut pts, c);
                    pts
                }),
        ]
    }

    proptest! {
        // A failure is turned into a plain test above, not kept in a file.
        #![proptest_config(ProptestConfig {
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// The index gives the masks that testing every move against the
        /// shape gives, on random polygons, grids, cells, margins and
        /// neighbourhoods.
        #[test]
        fn polygon_masks_match_move_by_move(
            (cols, rows) in (1..24u32, 1..24u32),
            cell_nmi in prop::sample::select(vec![1.0, 0.5, 0.7, 3.0]),
            unit_pts in polygon(20.0),
            margin in prop_oneof![Just(0.0), 0.0..3.0f64],
            hood in prop::sample::select(vec![Neighborhood::N8, Neighborhood::N16, Neighborhood::N32]),
        ) {
            let grid = Grid { cols, rows, cell_nmi };
            let pts: Vec<Vec2> = unit_pts.iter().map(|p| p * cell_nmi).collect();
            prop_assert_eq!(same_masks(&grid, hood, &pts, margin * cell_nmi), Ok(()));
        }
    }
}
