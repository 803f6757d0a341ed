//! Polygons of many vertices: whether one is simple, by a sweep line in
//! O(n log n) ([`polygon_self_intersects`]).

use super::geometry::{Vec2, orient, segments_intersect, v2};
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

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The quadratic test that the sweep replaces, as it was: the
    /// reference of the properties below.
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
            (
                &[
                    (0.0, 0.0),
                    (5.0, 0.0),
                    (5.0, 3.0),
                    (4.0, 3.0),
                    (4.0, 1.0),
                    (3.0, 1.0),
                ]
                .iter()
                .chain(&[(3.0, 3.0), (2.0, 3.0), (2.0, 1.0), (1.0, 1.0), (1.0, 3.0)])
                .chain(&[(0.0, 3.0)])
                .copied()
                .collect::<Vec<_>>(),
                false,
            ),
            (
                &[
                    (0.0, 0.0),
                    (5.0, 0.0),
                    (5.0, 3.0),
                    (4.0, 3.0),
                    (4.0, 1.0),
                    (3.0, 1.0),
                ]
                .iter()
                .chain(&[(4.0, 2.0), (2.0, 3.0), (2.0, 1.0), (1.0, 1.0), (1.0, 3.0)])
                .chain(&[(0.0, 3.0)])
                .copied()
                .collect::<Vec<_>>(),
                true,
            ),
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
                ]
                .iter()
                .chain(&[(2.0, 4.0)])
                .copied()
                .collect::<Vec<_>>(),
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
                    pts.sort_by(|a, b| {
                        let (a, b) = (a - c, b - c);
                        a.y.atan2(a.x).total_cmp(&b.y.atan2(b.x))
                    });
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
                pts.sort_by(|a, b| {
                    let (a, b) = (a - c, b - c);
                    a.y.atan2(a.x).total_cmp(&b.y.atan2(b.x))
                });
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
    }
}
