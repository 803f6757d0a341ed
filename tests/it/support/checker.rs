//! An independent checker of the route rules, written from the contract and
//! not from `skyroute_core::rules` / `skyroute_core::model::geometry`.
//!
//! Geometry is its own: every polygonal shape (rectangle, polygon, each cell
//! of a cell set) is a closed polygon tested by a winding number and exact
//! orientation tests, a circle by the distance of its centre to the segment.
//! A moving weather is tested in its own frame, where the flown segment is
//! again a straight segment. Separation is the exact minimum of a quadratic
//! (relative motion is linear on every piece between the plane's nodes and
//! the track's points).
//!
//! Tolerances (more lenient than the planner's, so that the planner's own
//! safety margins never make the checker reject a good route): a limit is
//! broken only when exceeded by more than [`LIMIT_TOL`]; an obstacle is
//! touched when the distance is at most [`TOUCH_TOL`].

use skyroute_core::model::airspace::{CellId, Grid, Motion, Traffic, Weather};
use skyroute_core::model::geometry::{Shape, Vec2};
use skyroute_core::scenario::Scenario;
use std::fmt;
use std::ops::{Add, Mul, Sub};

/// A limit (turn, deviation, separation) is broken when passed by more than this.
pub const LIMIT_TOL: f64 = 1e-7;
/// A distance to an obstacle at most this counts as touching.
pub const TOUCH_TOL: f64 = 1e-12;

// ---------------------------------------------------------------------------
// Plane geometry, our own.

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct P {
    pub x: f64,
    pub y: f64,
}

pub fn p(x: f64, y: f64) -> P {
    P { x, y }
}

impl From<Vec2> for P {
    fn from(v: Vec2) -> P {
        P { x: v.x, y: v.y }
    }
}

impl Add for P {
    type Output = P;
    fn add(self, o: P) -> P {
        p(self.x + o.x, self.y + o.y)
    }
}

impl Sub for P {
    type Output = P;
    fn sub(self, o: P) -> P {
        p(self.x - o.x, self.y - o.y)
    }
}

impl Mul<f64> for P {
    type Output = P;
    fn mul(self, k: f64) -> P {
        p(self.x * k, self.y * k)
    }
}

fn dot(a: P, b: P) -> f64 {
    a.x * b.x + a.y * b.y
}

fn cross(a: P, b: P) -> f64 {
    a.x * b.y - a.y * b.x
}

fn norm(a: P) -> f64 {
    dot(a, a).sqrt()
}

/// Distance from `q` to the closed segment `a`-`b`.
pub fn dist_point_seg(q: P, a: P, b: P) -> f64 {
    let ab = b - a;
    let l2 = dot(ab, ab);
    if l2 == 0.0 {
        return norm(q - a);
    }
    let u = dot(q - a, ab) / l2;
    if u <= 0.0 {
        norm(q - a)
    } else if u >= 1.0 {
        norm(q - b)
    } else {
        // Perpendicular distance, by the cross product.
        cross(ab, q - a).abs() / l2.sqrt()
    }
}

fn sign(x: f64) -> i32 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

fn within_box(a: P, b: P, q: P) -> bool {
    q.x >= a.x.min(b.x) && q.x <= a.x.max(b.x) && q.y >= a.y.min(b.y) && q.y <= a.y.max(b.y)
}

/// Whether the closed segments `a`-`b` and `c`-`d` share a point.
pub fn segs_meet(a: P, b: P, c: P, d: P) -> bool {
    let o1 = sign(cross(b - a, c - a));
    let o2 = sign(cross(b - a, d - a));
    let o3 = sign(cross(d - c, a - c));
    let o4 = sign(cross(d - c, b - c));
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    (o1 == 0 && within_box(a, b, c))
        || (o2 == 0 && within_box(a, b, d))
        || (o3 == 0 && within_box(c, d, a))
        || (o4 == 0 && within_box(c, d, b))
}

/// Distance between the closed segments `a`-`b` and `c`-`d`.
pub fn dist_seg_seg(a: P, b: P, c: P, d: P) -> f64 {
    if segs_meet(a, b, c, d) {
        return 0.0;
    }
    dist_point_seg(a, c, d)
        .min(dist_point_seg(b, c, d))
        .min(dist_point_seg(c, a, b))
        .min(dist_point_seg(d, a, b))
}

/// Whether `q` is inside or on the closed simple polygon (winding number).
pub fn in_polygon(poly: &[P], q: P) -> bool {
    let n = poly.len();
    let mut wn = 0i32;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let o = cross(b - a, q - a);
        if o == 0.0 && within_box(a, b, q) {
            return true; // on the boundary
        }
        if a.y <= q.y {
            if b.y > q.y && o > 0.0 {
                wn += 1;
            }
        } else if b.y <= q.y && o < 0.0 {
            wn -= 1;
        }
    }
    wn != 0
}

/// Distance from the closed segment `a`-`b` to the closed polygon.
pub fn dist_seg_polygon(poly: &[P], a: P, b: P) -> f64 {
    if in_polygon(poly, a) || in_polygon(poly, b) {
        return 0.0;
    }
    let n = poly.len();
    let mut d = f64::INFINITY;
    for i in 0..n {
        d = d.min(dist_seg_seg(a, b, poly[i], poly[(i + 1) % n]));
    }
    d
}

/// A shape as the checker sees it.
#[derive(Clone, Debug)]
pub enum Obstacle {
    /// A union of closed simple polygons.
    Polygons(Vec<Vec<P>>),
    Disc {
        c: P,
        r: f64,
    },
}

impl Obstacle {
    pub fn of(shape: &Shape) -> Obstacle {
        match shape {
            Shape::Rect(r) => {
                let (x0, y0, x1, y1) = (r.min.x, r.min.y, r.max.x, r.max.y);
                Obstacle::Polygons(vec![vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)]])
            }
            Shape::Circle { center, radius } => Obstacle::Disc {
                c: (*center).into(),
                r: *radius,
            },
            Shape::Polygon(pts) => {
                Obstacle::Polygons(vec![pts.iter().map(|&v| P::from(v)).collect()])
            }
            Shape::Cells { cells, cell_nmi } => {
                let s = *cell_nmi;
                Obstacle::Polygons(
                    cells
                        .iter()
                        .map(|c| {
                            let (x0, y0) = (c[0] as f64 * s, c[1] as f64 * s);
                            let (x1, y1) = ((c[0] + 1) as f64 * s, (c[1] + 1) as f64 * s);
                            vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)]
                        })
                        .collect(),
                )
            }
        }
    }

    /// Distance from the closed segment `a`-`b` (0 when it touches).
    pub fn dist(&self, a: P, b: P) -> f64 {
        match self {
            Obstacle::Polygons(ps) => ps
                .iter()
                .map(|poly| dist_seg_polygon(poly, a, b))
                .fold(f64::INFINITY, f64::min),
            Obstacle::Disc { c, r } => (dist_point_seg(*c, a, b) - r).max(0.0),
        }
    }
}

/// Smallest `|r0 + w * tau|` for `tau` in `[0, dur]`: the minimum of a
/// convex quadratic, at an end or at its vertex.
pub fn min_dist_linear(r0: P, w: P, dur: f64) -> f64 {
    let mut best = norm(r0).min(norm(r0 + w * dur));
    let w2 = dot(w, w);
    if w2 > 0.0 {
        let tau = -dot(r0, w) / w2;
        if tau > 0.0 && tau < dur {
            best = best.min(norm(r0 + w * tau));
        }
    }
    best
}

/// Compass heading of a direction, degrees (0 = north, clockwise).
pub fn heading(dx: f64, dy: f64) -> f64 {
    dx.atan2(dy).to_degrees()
}

/// Unsigned difference of two headings, degrees in `[0, 180]`.
pub fn heading_diff(h1: f64, h2: f64) -> f64 {
    let d = (h1 - h2).rem_euclid(360.0);
    d.min(360.0 - d)
}

// ---------------------------------------------------------------------------
// The rules.

/// Which rule a route breaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Broken {
    /// Not a route: wrong ends, a step that is not a move, or leaving the grid.
    Structure,
    Amax,
    Dmax,
    Restricted,
    Weather,
    Separation,
}

/// One rule broken by a route.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub rule: Broken,
    /// The move concerned, `cells[segment]` to `cells[segment + 1]`. For
    /// Amax, the move whose turn (from the previous move, or from the
    /// initial heading for move 0) is too large; for Dmax, the move whose
    /// end node is too far; `None` for the route as a whole (its ends, or a
    /// single-node route).
    pub segment: Option<usize>,
    pub detail: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.rule)?;
        if let Some(s) = self.segment {
            write!(f, " at segment {s}")?;
        }
        write!(f, ": {}", self.detail)
    }
}

/// The checker's verdict on a route, with its own cost figures.
#[derive(Clone, Debug)]
pub struct Checked {
    pub violations: Vec<Violation>,
    pub distance_nmi: f64,
    pub turn_deg: f64,
    /// Sum over moves of length * deviation of the end node.
    pub deviation: f64,
    pub cost: f64,
    /// The time each node is reached, s.
    pub times: Vec<f64>,
}

impl Checked {
    pub fn ok(&self) -> bool {
        self.violations.is_empty()
    }

    pub fn has(&self, rule: Broken, segment: Option<usize>) -> bool {
        self.violations
            .iter()
            .any(|v| v.rule == rule && v.segment == segment)
    }

    pub fn rules(&self) -> Vec<Broken> {
        let mut r: Vec<Broken> = self.violations.iter().map(|v| v.rule).collect();
        r.sort();
        r.dedup();
        r
    }
}

/// The figures of one move, and the rules (other than Amax, which needs
/// the incoming direction) it breaks.
#[derive(Clone, Debug)]
pub struct MoveFacts {
    pub to: CellId,
    pub len: f64,
    /// Deviation of the end node from the reference route.
    pub dev: f64,
    pub broken: Vec<(Broken, String)>,
}

/// The rules of one scenario.
pub struct Checker {
    pub grid: Grid,
    pub start: CellId,
    pub goal: CellId,
    pub ref_a: P,
    pub ref_b: P,
    /// Largest |dx|, |dy| of a move.
    pub reach: i32,
    pub amax: f64,
    pub dmax: Option<f64>,
    pub sep: f64,
    pub turn_weight: f64,
    pub deviation_weight: f64,
    pub initial_heading: Option<f64>,
    pub speed_nmi_s: f64,
    restricted: Vec<(String, Obstacle)>,
    /// Weather that does not move: (name, shape, margin).
    static_weather: Vec<(String, Obstacle, f64)>,
    moving_weather: Vec<(String, Obstacle, Weather)>,
    traffic: Vec<Traffic>,
}

fn gcd(a: i32, b: i32) -> i32 {
    let (mut a, mut b) = (a.abs(), b.abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// All moves of a reach (1, 2 or 3 for 8, 16, 32 directions).
pub fn moves_of_reach(reach: i32) -> Vec<(i32, i32)> {
    let mut v = Vec::new();
    for dx in -reach..=reach {
        for dy in -reach..=reach {
            if (dx, dy) != (0, 0) && gcd(dx, dy) == 1 {
                v.push((dx, dy));
            }
        }
    }
    v
}

impl Checker {
    pub fn new(s: &Scenario) -> Checker {
        let grid = s.grid;
        let start = grid
            .cell_at(s.aircraft.start)
            .expect("start gate in the grid");
        let goal = grid
            .cell_at(s.aircraft.goal)
            .expect("goal gate in the grid");
        let reach = match s.search.neighborhood.count() {
            8 => 1,
            16 => 2,
            32 => 3,
            n => panic!("unknown neighbourhood {n}"),
        };
        let mut static_weather = Vec::new();
        let mut moving_weather = Vec::new();
        for w in &s.weather {
            if w.velocity_kt.x == 0.0 && w.velocity_kt.y == 0.0 {
                static_weather.push((w.name.clone(), Obstacle::of(&w.shape), w.margin_nmi));
            } else {
                moving_weather.push((w.name.clone(), Obstacle::of(&w.shape), w.clone()));
            }
        }
        Checker {
            grid,
            start,
            goal,
            ref_a: grid.centre(start).into(),
            ref_b: grid.centre(goal).into(),
            reach,
            amax: s.limits.amax_deg,
            dmax: s.limits.dmax_nmi,
            sep: s.limits.separation_nmi,
            turn_weight: s.cost.turn_weight,
            deviation_weight: s.cost.deviation_weight,
            initial_heading: s.aircraft.initial_heading_deg,
            speed_nmi_s: s.aircraft.speed_kt / 3600.0,
            restricted: s
                .restricted
                .iter()
                .map(|a| (a.name.clone(), Obstacle::of(&a.shape)))
                .collect(),
            static_weather,
            moving_weather,
            traffic: s.traffic.clone(),
        }
    }

    /// Whether anything moves (so that time matters).
    pub fn timed(&self) -> bool {
        !self.moving_weather.is_empty() || !self.traffic.is_empty()
    }

    pub fn moves(&self) -> Vec<(i32, i32)> {
        moves_of_reach(self.reach)
    }

    pub fn centre(&self, c: CellId) -> P {
        self.grid.centre(c).into()
    }

    /// Distance of a point from the reference route.
    pub fn deviation(&self, q: P) -> f64 {
        dist_point_seg(q, self.ref_a, self.ref_b)
    }

    /// The cell one move `d` from `from`, if in the grid.
    pub fn target(&self, from: CellId, d: (i32, i32)) -> Option<CellId> {
        let (c, r) = self.grid.col_row(from);
        self.grid
            .checked_id(c as i64 + d.0 as i64, r as i64 + d.1 as i64)
    }

    /// The turn, degrees, of the move `d` after the move `incoming`, or after
    /// the initial heading (0 without one) at the start.
    pub fn turn(&self, incoming: Option<(i32, i32)>, d: (i32, i32)) -> f64 {
        let h = heading(d.0 as f64, d.1 as f64);
        match incoming {
            Some(i) => heading_diff(heading(i.0 as f64, i.1 as f64), h),
            None => self.initial_heading.map_or(0.0, |h0| heading_diff(h0, h)),
        }
    }

    pub fn turn_ok(&self, turn: f64) -> bool {
        turn <= self.amax + LIMIT_TOL
    }

    /// The cost of a move of length `len` with turn `turn` and end deviation `dev`.
    pub fn move_cost(&self, len: f64, turn: f64, dev: f64) -> f64 {
        len + self.turn_weight * turn + self.deviation_weight * len * dev
    }

    /// The rules of a move that depend neither on the incoming heading nor
    /// on time: Dmax, static areas and static weather. `None` when the
    /// move leaves the grid.
    pub fn static_facts(&self, from: CellId, d: (i32, i32)) -> Option<MoveFacts> {
        let to = self.target(from, d)?;
        let a = self.centre(from);
        let b = self.centre(to);
        let len = norm(b - a);
        let dev = self.deviation(b);
        let mut broken = Vec::new();
        if let Some(dmax) = self.dmax
            && dev > dmax + LIMIT_TOL
        {
            broken.push((
                Broken::Dmax,
                format!("end node {dev} nmi off, limit {dmax}"),
            ));
        }
        for (name, o) in &self.restricted {
            let dist = o.dist(a, b);
            if dist <= TOUCH_TOL {
                broken.push((Broken::Restricted, format!("touches area `{name}`")));
            }
        }
        for (name, o, margin) in &self.static_weather {
            let dist = o.dist(a, b);
            if dist <= margin + TOUCH_TOL {
                broken.push((
                    Broken::Weather,
                    format!("{dist} nmi from static weather `{name}`, margin {margin}"),
                ));
            }
        }
        Some(MoveFacts {
            to,
            len,
            dev,
            broken,
        })
    }

    /// The rules that depend on time, for the straight segment `a` at `ta`
    /// to `b` at `tb`: moving weather and separation.
    pub fn timed_broken(&self, a: P, ta: f64, b: P, tb: f64) -> Vec<(Broken, String)> {
        let mut out = Vec::new();
        for (name, o, w) in &self.moving_weather {
            let off = |t: f64| -> P { P::from(w.velocity_kt) * ((t - w.epoch_s) / 3600.0) };
            let dist = o.dist(a - off(ta), b - off(tb));
            if dist <= w.margin_nmi + TOUCH_TOL {
                out.push((
                    Broken::Weather,
                    format!(
                        "{dist} nmi from moving weather `{name}`, margin {}",
                        w.margin_nmi
                    ),
                ));
            }
        }
        for x in &self.traffic {
            if let Some(d) = self.traffic_min_dist(x, a, ta, b, tb)
                && d < self.sep - LIMIT_TOL
            {
                out.push((
                    Broken::Separation,
                    format!("{} comes within {d} nmi, limit {}", x.callsign, self.sep),
                ));
            }
        }
        out
    }

    /// The closest another aircraft comes to the plane flying from `a` at
    /// `ta` to `b` at `tb` ([`traffic_min_dist`]).
    pub fn traffic_min_dist(&self, x: &Traffic, a: P, ta: f64, b: P, tb: f64) -> Option<f64> {
        traffic_min_dist(x, a, ta, b, tb)
    }

    /// Checks a whole route given by its cells, flown from t = 0.
    pub fn check_route(&self, cells: &[CellId]) -> Checked {
        let mut out = Checked {
            violations: Vec::new(),
            distance_nmi: 0.0,
            turn_deg: 0.0,
            deviation: 0.0,
            cost: 0.0,
            times: vec![0.0],
        };
        let flag = |out: &mut Checked, rule, segment, detail: String| {
            out.violations.push(Violation {
                rule,
                segment,
                detail,
            })
        };
        if cells.first() != Some(&self.start) || cells.last() != Some(&self.goal) {
            flag(
                &mut out,
                Broken::Structure,
                None,
                format!(
                    "route {:?} does not run from the start {} to the goal {}",
                    cells, self.start, self.goal
                ),
            );
        }
        let n = self.grid.cell_count() as CellId;
        if let Some(bad) = cells.iter().find(|&&c| c >= n) {
            flag(
                &mut out,
                Broken::Structure,
                None,
                format!("cell {bad} is not in the grid"),
            );
            return out;
        }
        if cells.len() == 1 {
            // Arrived at t = 0: the start node itself must be clear.
            let a = self.centre(cells[0]);
            for (rule, detail) in self.timed_broken(a, 0.0, a, 0.0) {
                flag(&mut out, rule, None, detail);
            }
        }
        let moves = self.moves();
        let mut incoming: Option<(i32, i32)> = None;
        let mut t = 0.0;
        for (i, w) in cells.windows(2).enumerate() {
            let (c0, r0) = self.grid.col_row(w[0]);
            let (c1, r1) = self.grid.col_row(w[1]);
            let d = (c1 as i32 - c0 as i32, r1 as i32 - r0 as i32);
            if !moves.contains(&d) {
                flag(
                    &mut out,
                    Broken::Structure,
                    Some(i),
                    format!("step {d:?} is not one of the {} moves", moves.len()),
                );
            }
            let facts = self
                .static_facts(w[0], d)
                .expect("both cells are in the grid");
            let turn = self.turn(incoming, d);
            if !self.turn_ok(turn) {
                flag(
                    &mut out,
                    Broken::Amax,
                    Some(i),
                    format!("turn of {turn} deg, limit {}", self.amax),
                );
            }
            for (rule, detail) in facts.broken {
                flag(&mut out, rule, Some(i), detail);
            }
            let t2 = t + facts.len / self.speed_nmi_s;
            let (a, b) = (self.centre(w[0]), self.centre(w[1]));
            for (rule, detail) in self.timed_broken(a, t, b, t2) {
                flag(&mut out, rule, Some(i), detail);
            }
            out.distance_nmi += facts.len;
            out.turn_deg += turn;
            out.deviation += facts.len * facts.dev;
            out.cost += self.move_cost(facts.len, turn, facts.dev);
            out.times.push(t2);
            t = t2;
            incoming = Some(d);
        }
        out
    }
}

/// The closest another aircraft comes to the plane flying from `a` at
/// `ta` to `b` at `tb`, over the times it exists; `None` if it never
/// does in `[ta, tb]`.
pub fn traffic_min_dist(x: &Traffic, a: P, ta: f64, b: P, tb: f64) -> Option<f64> {
    let vp = if tb > ta {
        (b - a) * (1.0 / (tb - ta))
    } else {
        p(0.0, 0.0)
    };
    let plane = |t: f64| a + vp * (t - ta);
    match &x.motion {
        Motion::Linear {
            position,
            velocity_kt,
            epoch_s,
        } => {
            let v = P::from(*velocity_kt) * (1.0 / 3600.0);
            let other = P::from(*position) + v * (ta - epoch_s);
            Some(min_dist_linear(a - other, vp - v, tb - ta))
        }
        Motion::Track(pts) => {
            let mut best: Option<f64> = None;
            let mut take = |d: f64| best = Some(best.map_or(d, |b: f64| b.min(d)));
            if pts.len() == 1 {
                // It exists at one instant only.
                let (q, t) = pts[0];
                if t >= ta && t <= tb {
                    take(norm(plane(t) - q.into()));
                }
            }
            for w in pts.windows(2) {
                let (q0, t0) = (P::from(w[0].0), w[0].1);
                let (q1, t1) = (P::from(w[1].0), w[1].1);
                let lo = ta.max(t0);
                let hi = tb.min(t1);
                if lo > hi {
                    continue;
                }
                let v = (q1 - q0) * (1.0 / (t1 - t0));
                let other = q0 + v * (lo - t0);
                take(min_dist_linear(plane(lo) - other, vp - v, hi - lo));
            }
            best
        }
    }
}
