//! Polygons of many vertices: whether one is simple, by a sweep line in
//! O(n log n) ([`polygon_self_intersects`]), and its edges bucketed by
//! place ([`EdgeIndex`]), so that a test near a point or a segment looks
//! at the edges near it only.

use super::geometry::{Rect, Vec2, orient, segments_intersect, v2};
use std::cmp::Ordering;
use std::collections::BTreeSet;
use std::ops::Bound;

/// Whether two edges of a polygon (its vertices in order, the last joined
/// to the first) share a point, other than two neighbouring edges at the
/// vertex they share: touching and collinear overlap count, a triangle
/// never does. The answer of testing every two edges that are not
/// neighbours with [`segments_intersect`], in O(n log n): Shamos and
/// Hoey's sweep line, in the exact arithmetic of [`segments_intersect`]
/// (which the sweep's order needs to be consistent). A non-finite
/// coordinate is not a simple polygon.
pub fn polygon_self_intersects(pts: &[Vec2]) -> bool {
    let n = pts.len();
    if pts.iter().any(|p| !p.x.is_finite() || !p.y.is_finite()) {
        return true;
    }
    if n < 4 {
        // Every two edges of a triangle are neighbours.
        return false;
    }
    // -0.0 and 0.0 are one coordinate: the sweep orders points by
    // `total_cmp`, which tells them apart.
    let pts: Vec<Vec2> = pts.iter().map(|p| v2(p.x + 0.0, p.y + 0.0)).collect();
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.sort_unstable_by(|&i, &j| lex(pts[i as usize], pts[j as usize]));
    // A point that is two vertices: the edges from them meet there, and
    // with 4 vertices or more two of those are not neighbours (an edge of
    // length 0 has neighbours that meet).
    if order
        .windows(2)
        .any(|w| pts[w[0] as usize] == pts[w[1] as usize])
    {
        return true;
    }
    // Neighbouring edges that fold back along each other (a spike): the
    // shorter one's far end lies on the longer, where the edge after it
    // (or before) starts, and that edge is not a neighbour of the longer.
    for i in 0..n {
        let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
        if orient(a, b, c) == 0.0 && lex(a, b) == lex(c, b) {
            return true;
        }
    }
    // From here on, neighbouring edges meet at their shared vertex only,
    // so the sweep needs to compare the others alone.
    let seg = |e: usize| {
        let (p, q) = (pts[e], pts[(e + 1) % n]);
        if lex(p, q) == Ordering::Less {
            Seg::new(p, q, e as u32)
        } else {
            Seg::new(q, p, e as u32)
        }
    };
    let neighbours = |i: u32, j: u32| (i + 1) % n as u32 == j || (j + 1) % n as u32 == i;
    let meet = |s: &Seg, t: &Seg| !neighbours(s.id, t.id) && segments_intersect(s.l, s.r, t.l, t.r);
    let mut status: BTreeSet<Seg> = BTreeSet::new();
    for &v in &order {
        let v = v as usize;
        let p = pts[v];
        let mut starting: [Option<Seg>; 2] = [None, None];
        for (k, e) in [(v + n - 1) % n, v].into_iter().enumerate() {
            let s = seg(e);
            if s.r == p {
                status.remove(&s);
            } else {
                starting[k] = Some(s);
            }
        }
        // An edge through the vertex: it meets the edges from it, one of
        // which at least is not its neighbour.
        let probe = Seg::probe(p);
        let above = status.range(probe..).next().copied();
        if above.is_some_and(|t| orient(t.l, t.r, p) == 0.0) {
            return true;
        }
        let below = status.range(..probe).next_back().copied();
        if starting.iter().all(Option::is_none) {
            // The edges ending here leave their neighbours next to each other.
            if let (Some(b), Some(a)) = (below, above)
                && meet(&b, &a)
            {
                return true;
            }
            continue;
        }
        for s in starting.into_iter().flatten() {
            status.insert(s);
            let lower = status.range(..s).next_back();
            let upper = status.range((Bound::Excluded(s), Bound::Unbounded)).next();
            if lower.is_some_and(|t| meet(&s, t)) || upper.is_some_and(|t| meet(&s, t)) {
                return true;
            }
        }
    }
    false
}

/// Points in the sweep's order: by x, then by y.
fn lex(a: Vec2, b: Vec2) -> Ordering {
    a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y))
}

/// An edge in the sweep's status, from its first point in the sweep's
/// order (`l`) to its last (`r`); or, with the id [`Seg::PROBE`], a point
/// to look up.
#[derive(Clone, Copy, Debug)]
struct Seg {
    l: Vec2,
    r: Vec2,
    id: u32,
}

impl Seg {
    const PROBE: u32 = u32::MAX;

    fn new(l: Vec2, r: Vec2, id: u32) -> Seg {
        Seg { l, r, id }
    }

    fn probe(p: Vec2) -> Seg {
        Seg::new(p, p, Seg::PROBE)
    }

    /// Where `p` is against the edge `self`, which the sweep line at `p`
    /// crosses: `Greater` above it, `Equal` on it.
    fn side(&self, p: Vec2) -> Ordering {
        orient(self.l, self.r, p)
            .partial_cmp(&0.0)
            .unwrap_or(Ordering::Equal)
    }
}

impl Ord for Seg {
    /// The order from below to above on the sweep line, of edges that it
    /// crosses and that do not cross each other before it: the one that
    /// starts later is placed by where it starts against the other's line,
    /// or where it ends when it starts on it (two edges from one vertex).
    fn cmp(&self, o: &Seg) -> Ordering {
        if self.id == o.id {
            return Ordering::Equal;
        }
        if self.id == Seg::PROBE {
            return o.side(self.l);
        }
        if o.id == Seg::PROBE {
            return self.side(o.l).reverse();
        }
        let (base, other, flip) = if lex(o.l, self.l) != Ordering::Greater {
            (o, self, false)
        } else {
            (self, o, true)
        };
        let at = match base.side(other.l) {
            Ordering::Equal => base.side(other.r),
            s => s,
        };
        // Collinear overlapping edges, which the sweep stops before: any
        // consistent order will do.
        let at = at.then(other.id.cmp(&base.id));
        if flip { at.reverse() } else { at }
    }
}

impl PartialOrd for Seg {
    fn partial_cmp(&self, o: &Seg) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl PartialEq for Seg {
    fn eq(&self, o: &Seg) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}

impl Eq for Seg {}

/// A polygon's edges bucketed by place: a uniform grid of square buckets
/// over the polygon's bounding box, each listing the edges that pass
/// through it (a long edge in every bucket along it), so that
/// [`EdgeIndex::any_near`] looks at the edges near a rectangle only.
#[derive(Debug)]
pub struct EdgeIndex<'a> {
    pts: &'a [Vec2],
    grid: Buckets,
    /// The edges of bucket `i` are `edges[start[i]..start[i + 1]]`, buckets
    /// row by row.
    start: Vec<u32>,
    edges: Vec<u32>,
    /// The edges already visited by the current query: `seen[e] == stamp`.
    seen: Vec<u32>,
    stamp: u32,
}

impl<'a> EdgeIndex<'a> {
    /// Buckets the edges of the polygon `pts` (edge `i` from `pts[i]` to
    /// `pts[i + 1]`, the last to `pts[0]`) into squares of side `side`, or
    /// larger ones where those would be more than some four per edge or
    /// 4,096 along an axis, or would list the edges more than some 16
    /// times each over (long edges through many buckets). An edge is
    /// listed in every bucket that it comes within `slack` of, which
    /// should exceed the rounding of the coordinates (a few ulps of the
    /// largest).
    pub fn new(pts: &'a [Vec2], side: f64, slack: f64) -> EdgeIndex<'a> {
        let n = pts.len();
        let budget = 16 * n as u64 + (1 << 20);
        let mut side = side;
        // Each edge's buckets once: `last[i]` is the last edge listed in
        // bucket `i` (an edge's pieces share buckets).
        let mut last = Vec::new();
        let (grid, mut start) = loop {
            let grid = Buckets::over(pts, side, slack);
            let buckets = grid.cols * grid.rows;
            last.clear();
            last.resize(buckets, u32::MAX);
            let mut start = vec![0u32; buckets + 1];
            let mut total = 0u64;
            for e in 0..n {
                grid.of_edge(pts, e, slack, |i| {
                    if last[i] != e as u32 {
                        last[i] = e as u32;
                        start[i + 1] += 1;
                        total += 1;
                    }
                });
            }
            if total <= budget || buckets == 1 {
                break (grid, start);
            }
            side = grid.side * 2.0;
        };
        for i in 1..start.len() {
            start[i] += start[i - 1];
        }
        let mut fill = start.clone();
        let mut edges = vec![0u32; start[start.len() - 1] as usize];
        last.fill(u32::MAX);
        for e in 0..n {
            grid.of_edge(pts, e, slack, |i| {
                if last[i] != e as u32 {
                    last[i] = e as u32;
                    edges[fill[i] as usize] = e as u32;
                    fill[i] += 1;
                }
            });
        }
        EdgeIndex {
            pts,
            grid,
            start,
            edges,
            seen: vec![0; n],
            stamp: 0,
        }
    }

    /// Whether `f` holds for an edge `(pts[i], pts[i + 1])` whose box
    /// meets `r`: `f` is called on every edge with a point in `r` (and
    /// maybe others whose box meets it; each edge once), until it says
    /// yes.
    pub fn any_near(&mut self, r: &Rect, mut f: impl FnMut(Vec2, Vec2) -> bool) -> bool {
        let Some((c0, c1, r0, r1)) = self.grid.of_rect(r) else {
            return false;
        };
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.seen.fill(0);
            self.stamp = 1;
        }
        let n = self.pts.len();
        for row in r0..=r1 {
            for col in c0..=c1 {
                let i = row * self.grid.cols + col;
                for &e in &self.edges[self.start[i] as usize..self.start[i + 1] as usize] {
                    let e = e as usize;
                    if self.seen[e] == self.stamp {
                        continue;
                    }
                    self.seen[e] = self.stamp;
                    let (a, b) = (self.pts[e], self.pts[(e + 1) % n]);
                    let boxed = Rect {
                        min: a.inf(&b),
                        max: a.sup(&b),
                    };
                    if boxed.intersects(r) && f(a, b) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// The buckets of an [`EdgeIndex`]: `cols` x `rows` squares of side
/// `side` from `origin`, the last of each axis holding all beyond it.
#[derive(Clone, Copy, Debug)]
struct Buckets {
    origin: Vec2,
    side: f64,
    cols: usize,
    rows: usize,
}

impl Buckets {
    const MOST_PER_AXIS: usize = 1 << 12;

    fn over(pts: &[Vec2], side: f64, slack: f64) -> Buckets {
        let mut b = Rect {
            min: v2(f64::INFINITY, f64::INFINITY),
            max: v2(f64::NEG_INFINITY, f64::NEG_INFINITY),
        };
        for p in pts {
            b.min = b.min.inf(p);
            b.max = b.max.sup(p);
        }
        let b = b.grown(slack);
        let (w, h) = (b.max.x - b.min.x, b.max.y - b.min.y);
        let most = (4 * pts.len() + 16) as f64;
        let side = side
            .max((w * h / most).sqrt())
            .max(w.max(h) / Self::MOST_PER_AXIS as f64);
        if !(side.is_finite() && side > 0.0 && b.min.x.is_finite() && b.min.y.is_finite()) {
            // No polygon, or one too large for buckets: a single one.
            return Buckets {
                origin: Vec2::zeros(),
                side: f64::INFINITY,
                cols: 1,
                rows: 1,
            };
        }
        // Enough buckets from `b.min` to pass `b.max`, within the most.
        let count = |len: f64| {
            ((len / side) as usize)
                .saturating_add(1)
                .min(Self::MOST_PER_AXIS)
        };
        Buckets {
            origin: b.min,
            side,
            cols: count(w),
            rows: count(h),
        }
    }

    /// The buckets `lo..=hi` along an axis of `count` from `origin` that
    /// the interval `[x0, x1]` meets; the map from a coordinate to its
    /// bucket is monotone, so that the buckets of a point within an
    /// interval are among the interval's.
    fn axis(&self, x0: f64, x1: f64, origin: f64, count: usize) -> Option<(usize, usize)> {
        if count == 1 {
            return (x0 <= x1).then_some((0, 0));
        }
        let at = |x: f64| ((x - origin) / self.side).floor();
        let (lo, hi) = (at(x0), at(x1));
        if !(hi >= 0.0 && lo < count as f64 && lo <= hi) {
            return None;
        }
        Some((lo.max(0.0) as usize, (hi as usize).min(count - 1)))
    }

    /// The buckets `(c0, c1, r0, r1)` that `r` meets, if any.
    fn of_rect(&self, r: &Rect) -> Option<(usize, usize, usize, usize)> {
        let (c0, c1) = self.axis(r.min.x, r.max.x, self.origin.x, self.cols)?;
        let (r0, r1) = self.axis(r.min.y, r.max.y, self.origin.y, self.rows)?;
        Some((c0, c1, r0, r1))
    }

    /// Calls `f` on every bucket that the edge `e` of `pts` comes within
    /// `slack` of (and some more about it): the edge is cut into pieces
    /// no longer than a bucket, each listed in the buckets its box, grown
    /// by `slack`, meets. A bucket may be called more than once, for the
    /// pieces that meet in it.
    fn of_edge(&self, pts: &[Vec2], e: usize, slack: f64, mut f: impl FnMut(usize)) {
        let (a, b) = (pts[e], pts[(e + 1) % pts.len()]);
        let d = b - a;
        let pieces = (d.x.abs().max(d.y.abs()) / self.side).ceil();
        let pieces = if pieces >= 1.0 {
            (pieces as usize).min(2 * Self::MOST_PER_AXIS)
        } else {
            1
        };
        let mut p = a;
        for k in 1..=pieces {
            let q = if k == pieces {
                b
            } else {
                a + d * (k as f64 / pieces as f64)
            };
            let r = Rect {
                min: p.inf(&q),
                max: p.sup(&q),
            }
            .grown(slack);
            p = q;
            if let Some((c0, c1, r0, r1)) = self.of_rect(&r) {
                for row in r0..=r1 {
                    for col in c0..=c1 {
                        f(row * self.cols + col);
                    }
                }
            }
        }
    }
}

/// Points sorted by their angle about `c`: a star-shaped polygon about
/// it, simple but where points line up with `c` (for the tests).
#[cfg(test)]
pub(crate) fn sort_by_angle(pts: &mut [Vec2], c: Vec2) {
    pts.sort_by(|a, b| {
        let (a, b) = (a - c, b - c);
        a.y.atan2(a.x).total_cmp(&b.y.atan2(b.x))
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The quadratic test that the sweep replaces (every two edges that
    /// are not neighbours): the reference of the properties below.
    fn pairwise(pts: &[Vec2]) -> bool {
        let n = pts.len();
        for i in 0..n {
            for j in i + 1..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                if adjacent {
                    continue;
                }
                if segments_intersect(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n]) {
                    return true;
                }
            }
        }
        false
    }

    fn poly(c: &[(f64, f64)]) -> Vec<Vec2> {
        c.iter().map(|&(x, y)| v2(x, y)).collect()
    }

    /// A star-shaped polygon of `n` vertices about `(cx, cy)`, simple.
    fn star(n: usize, cx: f64, cy: f64, r: f64) -> Vec<Vec2> {
        (0..n)
            .map(|k| {
                let t = k as f64 / n as f64 * std::f64::consts::TAU;
                let rr = r * (1.0 + 0.3 * (7.0 * t).sin() + 0.1 * (k % 3) as f64);
                v2(cx + rr * t.cos(), cy + rr * t.sin())
            })
            .collect()
    }

    #[test]
    fn known_polygons() {
        let comb = [
            (0.0, 0.0),
            (5.0, 0.0),
            (5.0, 3.0),
            (4.0, 3.0),
            (4.0, 1.0),
            (3.0, 1.0),
            (3.0, 3.0),
            (2.0, 3.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 3.0),
            (0.0, 3.0),
        ];
        let mut reaching = comb;
        reaching[6] = (4.0, 2.0);
        let cases: &[(&[(f64, f64)], bool)] = &[
            // A square, and one with a vertex on a straight side.
            (&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)], false),
            (
                &[(0.0, 0.0), (2.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)],
                false,
            ),
            // A bow tie.
            (&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)], true),
            // Triangles, even flat ones, have only neighbouring edges.
            (&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)], false),
            (&[(0.0, 0.0), (3.0, 0.0), (1.0, 2.0)], false),
            // A vertex on an edge that is not its neighbour.
            (&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (2.0, 0.0)], true),
            // Two vertices at one point (a figure eight touching itself).
            (
                &[
                    (0.0, 0.0),
                    (2.0, 2.0),
                    (4.0, 0.0),
                    (4.0, 4.0),
                    (2.0, 2.0),
                    (0.0, 4.0),
                ],
                true,
            ),
            // A repeated vertex, an edge of length 0.
            (&[(0.0, 0.0), (4.0, 0.0), (4.0, 0.0), (0.0, 4.0)], true),
            // A spike: the edge folds back along the one before.
            (&[(0.0, 0.0), (4.0, 0.0), (2.0, 0.0), (2.0, 3.0)], true),
            // Collinear overlap of edges that are not neighbours.
            (
                &[
                    (0.0, 0.0),
                    (3.0, 0.0),
                    (3.0, 1.0),
                    (1.0, 1.0),
                    (1.0, 0.0),
                    (2.0, -1.0),
                ],
                true,
            ),
            // A comb of vertical edges, and a tooth that reaches the next.
            (&comb, false),
            (&reaching, true),
            // Two long edges that cross, kept apart on the sweep line by a
            // wedge until it ends: they are compared when it does.
            (
                &[
                    (0.0, 0.0),
                    (20.0, 10.0),
                    (20.0, 0.0),
                    (0.0, 10.0),
                    (2.0, 6.0),
                    (5.0, 5.0),
                    (2.0, 4.0),
                ],
                true,
            ),
            // -0.0 and 0.0 are one point.
            (&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-0.0, 0.0)], true),
        ];
        for (pts, want) in cases {
            let pts = poly(pts);
            assert_eq!(pairwise(&pts), *want, "reference on {pts:?}");
            assert_eq!(polygon_self_intersects(&pts), *want, "{pts:?}");
        }
        assert!(polygon_self_intersects(&[
            v2(0.0, 0.0),
            v2(1.0, f64::NAN),
            v2(1.0, 1.0)
        ]));
    }

    #[test]
    fn large_polygons() {
        let mut pts = star(5000, 10.0, -3.0, 50.0);
        assert!(!pairwise(&pts));
        assert!(!polygon_self_intersects(&pts));
        // One vertex pulled across the polygon.
        pts[1234] = pts[3000];
        pts[1234].x += 1e-3;
        assert!(pairwise(&pts));
        assert!(polygon_self_intersects(&pts));
    }

    #[test]
    fn an_index_of_long_edges_stays_within_its_budget() {
        // 20,000 spikes across the whole polygon: in buckets of the side
        // asked for, each would be listed in a hundred or more.
        let n = 20_000;
        let pts: Vec<Vec2> = (0..n)
            .map(|k| {
                let t = k as f64 / n as f64 * std::f64::consts::TAU;
                let r = if k % 2 == 0 { 100.0 } else { 1.0 };
                v2(r * t.cos(), r * t.sin())
            })
            .collect();
        let mut index = EdgeIndex::new(&pts, 1e-3, 1e-9);
        assert!(
            index.edges.len() <= 16 * n + (1 << 20),
            "{}",
            index.edges.len()
        );
        assert!(index.grid.cols > 1);
        for k in 0..40 {
            let c = v2((k * 37 % 200) as f64 - 100.0, (k * 53 % 200) as f64 - 100.0);
            let r = Rect {
                min: c,
                max: c + v2(0.5 + k as f64 % 3.0, 0.25),
            };
            let mut visited = vec![false; n];
            index.any_near(&r, |a, _| {
                visited[pts.iter().position(|&p| p == a).unwrap()] = true;
                false
            });
            for e in 0..n {
                if r.meets_segment(pts[e], pts[(e + 1) % n]) {
                    assert!(visited[e], "edge {e} meets {r:?}");
                }
            }
        }
    }

    /// Integer points (ties everywhere), each polygon a random walk of
    /// them, or the same points sorted by angle about a centre (mostly
    /// simple, with collinear vertices, touches and spikes), or either
    /// with a vertex repeated, or put on another edge.
    fn int_polygon(side: i32, most: usize) -> impl Strategy<Value = Vec<Vec2>> {
        (
            prop::collection::vec((0..=side, 0..=side), 3..most),
            0..4u8,
            any::<prop::sample::Index>(),
            any::<prop::sample::Index>(),
            0..=8i32,
        )
            .prop_map(move |(p, how, i, j, t)| {
                let mut pts: Vec<Vec2> = p.iter().map(|&(x, y)| v2(x as f64, y as f64)).collect();
                let c = v2(side as f64 / 2.0 + 0.25, side as f64 / 2.0 + 0.125);
                if how >= 1 {
                    sort_by_angle(&mut pts, c);
                }
                let n = pts.len();
                let (i, j) = (i.index(n), j.index(n));
                match how {
                    2 => {
                        let v = pts[j];
                        pts.insert(i, v);
                    }
                    3 => {
                        // A point of edge j, a multiple of an eighth along
                        // it (so on it exactly when its coordinates come
                        // out whole, or halves...), as vertex i.
                        let (a, b) = (pts[j], pts[(j + 1) % n]);
                        pts.insert(i, a + (b - a) * (t as f64 / 8.0));
                    }
                    _ => {}
                }
                pts
            })
    }

    /// Rectilinear polygons: a histogram of columns of heights 0 to 3
    /// (vertical edges, collinear runs, columns of height 0 that touch the
    /// base), then maybe one vertex moved to a random integer point.
    fn orthogonal() -> impl Strategy<Value = Vec<Vec2>> {
        (
            prop::collection::vec(0..4i32, 1..12),
            any::<Option<(prop::sample::Index, (i32, i32))>>(),
        )
            .prop_map(|(h, moved)| {
                let mut pts = vec![v2(0.0, -1.0)];
                for (x, &y) in h.iter().enumerate() {
                    pts.push(v2(x as f64, y as f64));
                    pts.push(v2(x as f64 + 1.0, y as f64));
                }
                pts.push(v2(h.len() as f64, -1.0));
                if let Some((i, (x, y))) = moved {
                    let i = i.index(pts.len());
                    pts[i] = v2(x.rem_euclid(13) as f64, y.rem_euclid(5) as f64 - 1.0);
                }
                pts
            })
    }

    /// Points anywhere: a random walk (crossing itself, mostly), or sorted
    /// by angle about their mean (simple, mostly).
    fn float_polygon() -> impl Strategy<Value = Vec<Vec2>> {
        prop::collection::vec((-100.0..100.0f64, -100.0..100.0f64), 3..40).prop_map(|p| {
            let mut pts: Vec<Vec2> = p.iter().map(|&(x, y)| v2(x, y)).collect();
            let c = pts.iter().sum::<Vec2>() / pts.len() as f64;
            if pts.len().is_multiple_of(2) {
                sort_by_angle(&mut pts, c);
            }
            pts
        })
    }

    proptest! {
        // A failure is turned into a plain test above, not kept in a file.
        #![proptest_config(ProptestConfig {
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        #[test]
        fn sweep_agrees_with_pairwise_on_small_integer_polygons(pts in int_polygon(4, 10)) {
            prop_assert_eq!(polygon_self_intersects(&pts), pairwise(&pts), "{:?}", pts);
        }

        #[test]
        fn sweep_agrees_with_pairwise_on_larger_integer_polygons(pts in int_polygon(40, 120)) {
            prop_assert_eq!(polygon_self_intersects(&pts), pairwise(&pts), "{:?}", pts);
        }

        #[test]
        fn sweep_agrees_with_pairwise_on_rectilinear_polygons(pts in orthogonal()) {
            prop_assert_eq!(polygon_self_intersects(&pts), pairwise(&pts), "{:?}", pts);
        }

        /// Scaled by powers of two the ties stay exact; by decimals they
        /// round (points in line in decimals are not quite in binary).
        #[test]
        fn sweep_agrees_with_pairwise_on_scaled_integer_polygons(
            pts in int_polygon(12, 30),
            scale in prop::sample::select(vec![0.25, 1024.0, 0.1, 0.7, 1e-3, 3e5]),
        ) {
            let pts: Vec<Vec2> = pts.iter().map(|p| p * scale - v2(1.5, 1.5)).collect();
            prop_assert_eq!(polygon_self_intersects(&pts), pairwise(&pts), "{:?}", pts);
        }

        #[test]
        fn sweep_agrees_with_pairwise_on_float_polygons(pts in float_polygon()) {
            prop_assert_eq!(polygon_self_intersects(&pts), pairwise(&pts), "{:?}", pts);
        }

        /// Every edge with a point in the rectangle is visited, once.
        #[test]
        fn edge_index_finds_every_edge_near(
            pts in prop_oneof![int_polygon(40, 60), float_polygon()],
            side in prop::sample::select(vec![0.1, 1.0, 7.0, 1000.0]),
            corner in (-110.0..110.0f64, -110.0..110.0f64),
            size in (0.0..30.0f64, 0.0..30.0f64),
        ) {
            let mut index = EdgeIndex::new(&pts, side, 1e-6);
            let r = Rect { min: v2(corner.0, corner.1), max: v2(corner.0 + size.0, corner.1 + size.1) };
            let mut visited = Vec::new();
            index.any_near(&r, |a, b| {
                visited.push((a, b));
                false
            });
            let n = pts.len();
            for e in 0..n {
                let (a, b) = (pts[e], pts[(e + 1) % n]);
                let times = visited.iter().filter(|&&v| v == (a, b)).count();
                let repeats = (0..n).filter(|&k| (pts[k], pts[(k + 1) % n]) == (a, b)).count();
                prop_assert!(times <= repeats, "edge {} visited {} times", e, times);
                if r.meets_segment(a, b) {
                    prop_assert!(times >= 1, "edge {} ({:?}, {:?}) meets {:?}, not visited", e, a, b, r);
                }
            }
        }
    }
}
