//! Plane geometry in nautical miles: points, obstacle shapes, and the exact
//! distance tests the rules are built on (segment to shape, closest point of
//! approach of two linearly moving points).
//!
//! Coordinates: x east, y north, origin at the south-west corner of the area.
//! Headings: degrees, 0 = north, clockwise.

use nalgebra::Vector2;

/// A point or a vector in the plane, nautical miles (or knots for velocities).
pub type Vec2 = Vector2<f64>;

/// Tolerance used where an exact comparison of floats would decide a rule:
/// a distance at most `TOUCH_EPS` counts as touching. It errs on the side of
/// safety (a route that passes 1e-9 nmi from an obstacle is rejected).
pub const TOUCH_EPS: f64 = 1e-9;

/// Shorthand constructor.
pub fn v2(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

/// Heading in degrees (0 = north, clockwise, in `[0, 360)`) of a direction.
pub fn heading_deg(d: Vec2) -> f64 {
    let h = d.x.atan2(d.y).to_degrees();
    if h < 0.0 { h + 360.0 } else { h }
}

/// Unit vector of a heading in degrees (0 = north, clockwise).
pub fn heading_vec(deg: f64) -> Vec2 {
    let r = deg.to_radians();
    v2(r.sin(), r.cos())
}

/// Angle in degrees, in `[0, 180]`, between two non-zero directions.
pub fn angle_between_deg(a: Vec2, b: Vec2) -> f64 {
    let cross = a.x * b.y - a.y * b.x;
    let dot = a.dot(&b);
    cross.abs().atan2(dot).to_degrees()
}

/// Distance from point `p` to the closed segment `a`-`b`.
pub fn point_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// `(b - a) x (c - a)` with its sign exact (Shewchuk's adaptive
/// predicate, the `robust` crate): above 0 when `a`, `b`, `c` turn
/// counter-clockwise, 0 exactly when they lie on one line. Exact for
/// coordinates of 0 or of magnitude from 2^-300 to 2^400 (no product of
/// their differences overflows or underflows).
pub(crate) fn orient(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    let p = |v: Vec2| robust::Coord { x: v.x, y: v.y };
    robust::orient2d(p(a), p(b), p(c))
}

fn on_segment_bbox(a: Vec2, b: Vec2, p: Vec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether the closed segments `a`-`b` and `c`-`d` share a point: touching
/// counts, with no tolerance. The signs of the cross products are exact
/// (Shewchuk's adaptive predicates, for coordinates of 0 or of magnitude
/// from 2^-300 to 2^400): rounded ones can make two segments nearly in
/// line cross however far apart they are.
pub fn segments_intersect(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment_bbox(c, d, a))
        || (d2 == 0.0 && on_segment_bbox(c, d, b))
        || (d3 == 0.0 && on_segment_bbox(a, b, c))
        || (d4 == 0.0 && on_segment_bbox(a, b, d))
}

/// Distance between the closed segments `a`-`b` and `c`-`d` (0 when they meet).
pub fn segment_segment_distance(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// Smallest distance over `tau` in `[0, duration]` of the relative position
/// `r0 + w * tau` of two points moving at constant velocity: the closest
/// point of approach, clamped to the interval. Returns `(distance, tau)`.
pub fn closest_approach(r0: Vec2, w: Vec2, duration: f64) -> (f64, f64) {
    let w2 = w.norm_squared();
    let tau = if w2 == 0.0 {
        0.0
    } else {
        (-r0.dot(&w) / w2).clamp(0.0, duration.max(0.0))
    };
    ((r0 + w * tau).norm(), tau)
}

/// The relative margin of the conservative culls ([`certainly_beyond`]):
/// some seven orders of magnitude above the rounding errors of the exact
/// tests they stand in for (a few ulps, 1e-16, of the magnitudes those
/// compute with), so that a cull skips a test only where its answer is
/// certainly "clear".
pub const CULL_EPS: f64 = 1e-9;

/// Whether `|r0| > reach` with room to spare: by `CULL_EPS * (1 + reach +
/// scale)`, where `scale` bounds the coordinates that the exact test this
/// stands in for computes with. Compares squares (no square root); false
/// when anything is NaN.
///
/// The culls use it for a thing at `r0` from the airplane at the start of
/// a move, where `reach` bounds how much nearer the two can get during it.
#[inline]
pub fn certainly_beyond(r0: Vec2, reach: f64, scale: f64) -> bool {
    let bound = reach + CULL_EPS * (1.0 + reach + scale);
    r0.norm_squared() > bound * bound
}

/// An axis-aligned rectangle, closed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// The south-west corner, nmi.
    pub min: Vec2,
    /// The north-east corner, nmi.
    pub max: Vec2,
}

impl Rect {
    /// Whether `p` lies inside the rectangle or on its boundary.
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// The rectangle grown by `m` on every side.
    pub fn grown(&self, m: f64) -> Rect {
        Rect {
            min: self.min - v2(m, m),
            max: self.max + v2(m, m),
        }
    }

    /// Whether the two closed rectangles share a point (touching counts).
    pub fn intersects(&self, o: &Rect) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }

    fn corners(&self) -> [Vec2; 4] {
        [
            self.min,
            v2(self.max.x, self.min.y),
            self.max,
            v2(self.min.x, self.max.y),
        ]
    }

    /// Whether the closed segment `a`-`b` meets the closed rectangle
    /// (Liang-Barsky clipping).
    pub fn meets_segment(&self, a: Vec2, b: Vec2) -> bool {
        let d = b - a;
        let mut t0: f64 = 0.0;
        let mut t1: f64 = 1.0;
        for (p, q) in [
            (-d.x, a.x - self.min.x),
            (d.x, self.max.x - a.x),
            (-d.y, a.y - self.min.y),
            (d.y, self.max.y - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }

    /// Distance from the closed segment `a`-`b` to the rectangle.
    pub fn segment_distance(&self, a: Vec2, b: Vec2) -> f64 {
        if self.meets_segment(a, b) {
            return 0.0;
        }
        let c = self.corners();
        let mut d = self.point_distance(a).min(self.point_distance(b));
        for p in c {
            d = d.min(point_segment_distance(p, a, b));
        }
        d
    }

    /// Distance from the point `p` to the rectangle, nmi (0 inside or on
    /// the boundary).
    pub fn point_distance(&self, p: Vec2) -> f64 {
        let dx = (self.min.x - p.x).max(0.0).max(p.x - self.max.x);
        let dy = (self.min.y - p.y).max(0.0).max(p.y - self.max.y);
        dx.hypot(dy)
    }
}

/// An obstacle shape in nautical miles. All shapes are closed: their boundary
/// belongs to them.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// An axis-aligned rectangle.
    Rect(Rect),
    /// A disc.
    Circle {
        /// The centre, nmi.
        center: Vec2,
        /// The radius, nmi (greater than 0 in a validated scenario).
        radius: f64,
    },
    /// A simple polygon (not self-intersecting), vertices in order.
    Polygon(Vec<Vec2>),
    /// A union of grid cells given as `[col, row]`, each the closed square
    /// `[c*s, (c+1)*s] x [r*s, (r+1)*s]` for the cell side `s`.
    Cells {
        /// The cells, `[col, row]`, row 0 southernmost.
        cells: Vec<[u32; 2]>,
        /// The cell side `s`, nmi (the grid's).
        cell_nmi: f64,
    },
}

impl Shape {
    /// The bounding box of the shape.
    pub fn bbox(&self) -> Rect {
        match self {
            Shape::Rect(r) => *r,
            Shape::Circle { center, radius } => Rect {
                min: center - v2(*radius, *radius),
                max: center + v2(*radius, *radius),
            },
            Shape::Polygon(pts) => bbox_of(pts.iter().copied()),
            Shape::Cells { cells, cell_nmi } => {
                let s = *cell_nmi;
                let mut r = bbox_of(cells.iter().map(|c| v2(c[0] as f64 * s, c[1] as f64 * s)));
                r.max += v2(s, s);
                r
            }
        }
    }

    /// A circle that holds the shape: `(centre, radius)`. The radius may
    /// fall short of the farthest point by rounding (a few ulps).
    pub fn bounding_circle(&self) -> (Vec2, f64) {
        match self {
            Shape::Circle { center, radius } => (*center, *radius),
            Shape::Polygon(pts) => {
                let b = self.bbox();
                let c = (b.min + b.max) / 2.0;
                (c, pts.iter().map(|p| (p - c).norm()).fold(0.0, f64::max))
            }
            Shape::Rect(_) | Shape::Cells { .. } => {
                let b = self.bbox();
                ((b.min + b.max) / 2.0, (b.max - b.min).norm() / 2.0)
            }
        }
    }

    /// Distance from the closed segment `a`-`b` to the shape: 0 when the
    /// segment touches or crosses it.
    pub fn segment_distance(&self, a: Vec2, b: Vec2) -> f64 {
        match self {
            Shape::Rect(r) => r.segment_distance(a, b),
            Shape::Circle { center, radius } => {
                (point_segment_distance(*center, a, b) - radius).max(0.0)
            }
            Shape::Polygon(pts) => polygon_segment_distance(pts, a, b),
            Shape::Cells { cells, cell_nmi } => {
                let mut d = f64::INFINITY;
                for c in cells {
                    let r = cell_rect(c[0], c[1], *cell_nmi);
                    d = d.min(r.segment_distance(a, b));
                    if d == 0.0 {
                        break;
                    }
                }
                d
            }
        }
    }

    /// Whether the shape has a point in the closed rectangle `r`.
    pub fn meets_rect(&self, r: &Rect) -> bool {
        if !self.bbox().intersects(r) {
            return false;
        }
        match self {
            Shape::Rect(x) => x.intersects(r),
            Shape::Circle { center, radius } => r.point_distance(*center) <= *radius,
            Shape::Polygon(pts) => {
                let c = r.corners();
                (0..4).any(|i| self.segment_distance(c[i], c[(i + 1) % 4]) <= 0.0)
                    || r.contains(pts[0])
            }
            Shape::Cells { cells, cell_nmi } => cells
                .iter()
                .any(|c| cell_rect(c[0], c[1], *cell_nmi).intersects(r)),
        }
    }

    /// Distance from a point to the shape (0 inside or on the boundary).
    pub fn point_distance(&self, p: Vec2) -> f64 {
        self.segment_distance(p, p)
    }
}

/// The closed square of cell `(col, row)` for the cell side `s`.
pub fn cell_rect(col: u32, row: u32, s: f64) -> Rect {
    Rect {
        min: v2(col as f64 * s, row as f64 * s),
        max: v2((col + 1) as f64 * s, (row + 1) as f64 * s),
    }
}

fn bbox_of(pts: impl Iterator<Item = Vec2>) -> Rect {
    let mut r = Rect {
        min: v2(f64::INFINITY, f64::INFINITY),
        max: v2(f64::NEG_INFINITY, f64::NEG_INFINITY),
    };
    for p in pts {
        r.min = r.min.inf(&p);
        r.max = r.max.sup(&p);
    }
    r
}

/// Whether `p` lies inside or on the boundary of the polygon.
pub fn polygon_contains(pts: &[Vec2], p: Vec2) -> bool {
    let n = pts.len();
    let mut inside = false;
    for i in 0..n {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        if point_segment_distance(p, a, b) == 0.0 {
            return true;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn polygon_segment_distance(pts: &[Vec2], a: Vec2, b: Vec2) -> f64 {
    if polygon_contains(pts, a) || polygon_contains(pts, b) {
        return 0.0;
    }
    let n = pts.len();
    let mut d = f64::INFINITY;
    for i in 0..n {
        d = d.min(segment_segment_distance(a, b, pts[i], pts[(i + 1) % n]));
        if d == 0.0 {
            break;
        }
    }
    d
}

/// Signed area of a polygon (positive when counter-clockwise).
pub fn polygon_area(pts: &[Vec2]) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|i| {
            let a = pts[i];
            let b = pts[(i + 1) % n];
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headings_follow_compass_convention() {
        assert!((heading_deg(v2(0.0, 1.0)) - 0.0).abs() < 1e-12);
        assert!((heading_deg(v2(1.0, 0.0)) - 90.0).abs() < 1e-12);
        assert!((heading_deg(v2(0.0, -1.0)) - 180.0).abs() < 1e-12);
        assert!((heading_deg(v2(-1.0, 0.0)) - 270.0).abs() < 1e-12);
        let v = heading_vec(90.0);
        assert!((v - v2(1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn angle_between_is_unsigned() {
        assert!((angle_between_deg(v2(1.0, 0.0), v2(1.0, 1.0)) - 45.0).abs() < 1e-12);
        assert!((angle_between_deg(v2(1.0, 0.0), v2(1.0, -1.0)) - 45.0).abs() < 1e-12);
        assert!((angle_between_deg(v2(1.0, 0.0), v2(-1.0, 0.0)) - 180.0).abs() < 1e-12);
    }

    #[test]
    fn segment_touching_rect_corner_touches() {
        let r = Rect {
            min: v2(1.0, 1.0),
            max: v2(2.0, 2.0),
        };
        assert_eq!(r.segment_distance(v2(0.0, 0.0), v2(1.0, 1.0)), 0.0);
        assert_eq!(r.segment_distance(v2(0.0, 2.0), v2(2.0, 0.0)), 0.0);
        assert!((r.segment_distance(v2(0.0, 0.0), v2(0.0, 5.0)) - 1.0).abs() < 1e-12);
        // Parallel to an edge, just outside.
        assert!(r.segment_distance(v2(0.0, 2.5), v2(3.0, 2.5)) > 0.49);
    }

    #[test]
    fn segments_nearly_in_line_cross_only_when_they_meet() {
        // On one line in decimals (cells of 0.7 nmi), 12 nmi apart: the
        // rounded cross products had opposite signs on both sides.
        let p = |m: i32, k: i32| v2(m as f64 * 0.5 * 0.7, k as f64 * 0.5 * 0.7);
        let (a, b, c, d) = (p(3, 1), p(7, 7), p(43, 61), p(27, 37));
        assert!(!segments_intersect(a, b, c, d));
        assert!(segment_segment_distance(a, b, c, d) > 12.0);
        // Touching at an end, and overlapping in line, still meet.
        assert!(segments_intersect(a, b, b, c));
        assert!(segments_intersect(p(0, 0), p(4, 0), p(2, 0), p(6, 0)));
        assert!(!segments_intersect(p(0, 0), p(4, 0), p(5, 0), p(6, 0)));
    }

    #[test]
    fn polygon_distance_and_containment() {
        let tri = vec![v2(0.0, 0.0), v2(4.0, 0.0), v2(0.0, 4.0)];
        assert!(polygon_contains(&tri, v2(1.0, 1.0)));
        assert!(polygon_contains(&tri, v2(2.0, 2.0))); // on the hypotenuse
        assert!(!polygon_contains(&tri, v2(3.0, 3.0)));
        let s = Shape::Polygon(tri);
        assert_eq!(s.segment_distance(v2(-1.0, 1.0), v2(5.0, 1.0)), 0.0);
        assert!((s.segment_distance(v2(-2.0, -1.0), v2(-2.0, 5.0)) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn bounding_circles_hold_their_shapes() {
        let shapes = [
            Shape::Circle {
                center: v2(3.0, 4.0),
                radius: 2.0,
            },
            Shape::Rect(Rect {
                min: v2(1.0, 1.0),
                max: v2(4.0, 2.0),
            }),
            Shape::Polygon(vec![v2(0.0, 0.0), v2(4.0, 0.0), v2(0.0, 4.0)]),
            Shape::Cells {
                cells: vec![[0, 0], [3, 1]],
                cell_nmi: 2.0,
            },
        ];
        for s in shapes {
            let (c, r) = s.bounding_circle();
            let b = s.bbox();
            for p in [b.min, b.max, v2(b.min.x, b.max.y), v2(b.max.x, b.min.y)] {
                if s.point_distance(p) == 0.0 {
                    assert!((p - c).norm() <= r + 1e-12, "{s:?}");
                }
            }
            // Nothing beyond the circle is in the shape.
            assert!(s.point_distance(c + v2(r + 1e-6, 0.0)) > 0.0);
        }
        assert!(certainly_beyond(v2(3.0, 4.0), 4.9, 100.0));
        assert!(!certainly_beyond(v2(3.0, 4.0), 5.0, 0.0));
        assert!(!certainly_beyond(v2(3.0, 4.0), f64::NAN, 0.0));
    }

    #[test]
    fn closest_approach_is_clamped_to_the_interval() {
        // Head-on, meeting at tau = 5.
        let (d, t) = closest_approach(v2(10.0, 1.0), v2(-2.0, 0.0), 10.0);
        assert!((d - 1.0).abs() < 1e-12 && (t - 5.0).abs() < 1e-12);
        // Interval ends before the meeting.
        let (d, t) = closest_approach(v2(10.0, 0.0), v2(-2.0, 0.0), 2.0);
        assert!((d - 6.0).abs() < 1e-12 && (t - 2.0).abs() < 1e-12);
    }
}
