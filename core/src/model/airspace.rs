//! The airspace: the static areas (prohibited, restricted, danger) and
//! adverse weather that moves with its forecast, over the grid
//! ([`super::grid`]), beside other aircraft ([`super::traffic`]).

pub use super::grid::{CellId, Grid};
pub use super::traffic::{Motion, Traffic, TrafficBound};

use crate::model::geometry::{Shape, TOUCH_EPS, Vec2, certainly_beyond};
use serde::{Deserialize, Serialize};

/// The kind of a static area, as charted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AreaKind {
    /// A prohibited area (`prohibited` in a file).
    Prohibited,
    /// A restricted area (`restricted`, the default in a file).
    Restricted,
    /// A danger area (`danger`).
    Danger,
}

impl AreaKind {
    /// The kind as a scenario file writes it: `prohibited`, `restricted` or
    /// `danger`.
    pub fn as_str(self) -> &'static str {
        match self {
            AreaKind::Prohibited => "prohibited",
            AreaKind::Restricted => "restricted",
            AreaKind::Danger => "danger",
        }
    }
}

/// A static area that no point of a route may touch.
#[derive(Clone, Debug, PartialEq)]
pub struct Area {
    /// The name shown in reports (`area N` when a file gives none).
    pub name: String,
    /// What the chart calls it; every kind is equally closed to a route.
    pub kind: AreaKind,
    /// Where it is, nmi.
    pub shape: Shape,
}

/// Adverse weather: a shape that moves at constant velocity from where it
/// was at `epoch_s`, grown by a margin.
#[derive(Clone, Debug, PartialEq)]
pub struct Weather {
    /// The name shown in reports (`weather N` when a file gives none).
    pub name: String,
    /// The shape at `epoch_s`, nmi.
    pub shape: Shape,
    /// Forecast motion, knots (east, north).
    pub velocity_kt: Vec2,
    /// How far around the shape a route must also keep clear, nmi (0 or
    /// more).
    pub margin_nmi: f64,
    /// The time at which `shape` is where it is given, seconds.
    pub epoch_s: f64,
}

impl Weather {
    /// Whether the velocity is not zero. Still weather is compiled into the
    /// static obstacles; moving weather is tested in time.
    pub fn is_moving(&self) -> bool {
        self.velocity_kt != Vec2::zeros()
    }

    /// Where the shape's reference point has moved by time `t`, nmi.
    /// `t` is in seconds; the offset, (east, north), is from where the shape
    /// is at `epoch_s`.
    pub fn offset_at(&self, t: f64) -> Vec2 {
        self.velocity_kt * ((t - self.epoch_s) / 3600.0)
    }

    /// Clearance between the weather (with its margin) and a segment flown
    /// at constant speed from `a` at time `ta` to `b` at time `tb`; zero or
    /// less means the segment touches it. In the shape's own frame the flown
    /// segment is again a straight segment, from `a - offset(ta)` to
    /// `b - offset(tb)`, so one static distance test is exact.
    ///
    /// Points in nmi, times in seconds; the clearance is in nmi.
    pub fn clearance(&self, a: Vec2, ta: f64, b: Vec2, tb: f64) -> f64 {
        let (a, b) = (self.in_own_frame(a, ta), self.in_own_frame(b, tb));
        self.shape.segment_distance(a, b) - self.margin_nmi
    }

    /// The point `p` at time `t` in the shape's own frame, where the shape
    /// stands still.
    #[inline]
    fn in_own_frame(&self, p: Vec2, t: f64) -> Vec2 {
        p - self.offset_at(t)
    }

    /// What [`Weather::may_touch`] needs to know, computed once.
    pub fn bound(&self) -> WeatherBound {
        let (centre, radius) = self.shape.bounding_circle();
        // A polygon's exact test finds crossings by the signs of cross
        // products, which rounding can get wrong for a segment nearly in
        // line with an edge however far from it: the exact test may then
        // say "touches" where a cull would say "clear", so it is not culled.
        let radius = match self.shape {
            Shape::Polygon(_) => f64::INFINITY,
            _ => radius + self.margin_nmi,
        };
        WeatherBound {
            centre,
            radius,
            speed_nmi_s: self.velocity_kt.norm() / 3600.0,
            scale_nmi: centre.amax() + radius,
        }
    }

    /// Whether the airplane flying from `a` at `ta` to `b` at `tb` may
    /// come near enough the weather for [`Weather::clearance`] to say it
    /// touches; false only when that certainly says "clear", so the exact
    /// test can be skipped. `bound` is [`Weather::bound`].
    ///
    /// In the shape's frame the airplane starts at `a'` and flies a
    /// segment no longer than `|b - a|` plus the weather's drift
    /// `speed * (tb - ta)`; every point of it is at least `|a' - centre| -
    /// that length - radius` from the shape grown by its margin.
    #[inline]
    pub fn may_touch(&self, bound: &WeatherBound, a: Vec2, ta: f64, b: Vec2, tb: f64) -> bool {
        self.may_touch_from(bound, a, ta, (b - a).norm(), tb)
    }

    /// [`Weather::may_touch`] for every move from `a` at `ta` no longer
    /// than `len` that ends by `tb` (the cull grows with both, so false
    /// here is false for each of them).
    #[inline]
    pub fn may_touch_from(
        &self,
        bound: &WeatherBound,
        a: Vec2,
        ta: f64,
        len: f64,
        tb: f64,
    ) -> bool {
        let a_own = self.in_own_frame(a, ta);
        let reach = bound.radius + TOUCH_EPS + len + bound.speed_nmi_s * (tb - ta).abs();
        let scale = a.amax() + a_own.amax() + bound.scale_nmi;
        !certainly_beyond(a_own - bound.centre, reach, scale)
    }

    /// Whether the point `p` is in the weather (with its margin) at time `t`.
    pub fn covers(&self, p: Vec2, t: f64) -> bool {
        self.clearance(p, t, p, t) <= TOUCH_EPS
    }
}

/// A circle that holds a weather shape grown by its margin, in the shape's
/// frame, and how fast the shape drifts: for [`Weather::may_touch`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeatherBound {
    centre: Vec2,
    /// Infinite where the shape's test may not be culled.
    radius: f64,
    speed_nmi_s: f64,
    /// The size of the shape's coordinates, for the rounding margin.
    scale_nmi: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::{Rect, v2};

    #[test]
    fn cell_lookup_and_centres() {
        let g = Grid {
            cols: 30,
            rows: 30,
            cell_nmi: 2.0,
        };
        assert_eq!(g.cell_at(v2(1.0, 45.0)), Some(g.id(0, 22)));
        assert_eq!(g.cell_at(v2(60.0, 60.0)), Some(g.id(29, 29)));
        assert_eq!(g.cell_at(v2(60.1, 1.0)), None);
        assert_eq!(g.centre(g.id(0, 22)), v2(1.0, 45.0));
    }

    #[test]
    fn moving_weather_is_tested_in_its_own_frame() {
        let w = Weather {
            name: "cb".into(),
            shape: Shape::Circle {
                center: v2(10.0, 0.0),
                radius: 1.0,
            },
            velocity_kt: v2(-3600.0, 0.0), // 1 nmi/s west
            margin_nmi: 0.0,
            epoch_s: 0.0,
        };
        // Standing at x = 5 the cell arrives after 4 s (touching at 4 s).
        assert!(!w.covers(v2(5.0, 0.0), 3.9));
        assert!(w.covers(v2(5.0, 0.0), 4.0));
        // Flying north at x = 5 from t = 0 to 3 s never meets it.
        assert!(w.clearance(v2(5.0, -3.0), 0.0, v2(5.0, 3.0), 3.0) > 0.0);
        // Nor flying east at 1 nmi/s while it comes west... it does: they close at 2 nmi/s.
        assert!(w.clearance(v2(0.0, 0.0), 0.0, v2(5.0, 0.0), 5.0) <= 0.0);
    }

    #[test]
    fn track_traffic_exists_only_on_its_track() {
        let t = Traffic {
            callsign: "X".into(),
            motion: Motion::Track(vec![(v2(0.0, 0.0), 10.0), (v2(10.0, 0.0), 20.0)]),
        };
        assert_eq!(t.position_at(5.0), None);
        assert_eq!(t.position_at(15.0), Some(v2(5.0, 0.0)));
        // Plane parked at (5, 3) from 0 to 100 s: closest 3 nmi at 15 s.
        let (d, at) = t
            .closest_approach(v2(5.0, 3.0), 0.0, v2(5.0, 3.0), 100.0)
            .unwrap();
        assert!((d - 3.0).abs() < 1e-12 && (at - 15.0).abs() < 1e-9);
        assert!(
            t.closest_approach(v2(5.0, 3.0), 0.0, v2(5.0, 3.0), 5.0)
                .is_none()
        );
    }

    fn linear(position: Vec2, velocity_kt: Vec2, epoch_s: f64) -> Traffic {
        Traffic {
            callsign: "L".into(),
            motion: Motion::Linear {
                position,
                velocity_kt,
                epoch_s,
            },
        }
    }

    fn track(pts: Vec<(Vec2, f64)>) -> Traffic {
        Traffic {
            callsign: "T".into(),
            motion: Motion::Track(pts),
        }
    }

    #[test]
    fn far_traffic_is_culled_and_near_traffic_is_not() {
        // 420 kt westbound along y = 30; a 450 kt move of 20 s covers 2.5 nmi.
        let x = linear(v2(60.0, 30.0), v2(-420.0, 0.0), 0.0);
        let bound = x.bound();
        let (a, b) = (v2(1.0, 45.0), v2(3.5, 45.0));
        // At t = 0 it is 61 nmi away: certainly clear.
        assert!(!x.may_come_within(&bound, 5.0, a, 0.0, b, 20.0));
        // When it passes below (x = 2 at ~497 s), 15 nmi off: still clear by 5.
        assert!(!x.may_come_within(&bound, 5.0, a, 490.0, b, 510.0));
        // With a separation of 15 nmi it may not be.
        assert!(x.may_come_within(&bound, 15.0, a, 490.0, b, 510.0));
        let t = track(vec![(v2(0.0, 0.0), 10.0), (v2(10.0, 0.0), 20.0)]);
        let tb = t.bound();
        // Before and after its life: clear whatever the distance.
        let p = v2(5.0, 0.5);
        assert!(!t.may_come_within(&tb, 5.0, p, 0.0, p, 9.0));
        assert!(!t.may_come_within(&tb, 5.0, p, 21.0, p, 30.0));
        assert!(t.may_come_within(&tb, 5.0, p, 0.0, p, 10.0));
        assert!(!t.may_come_within(&tb, 5.0, v2(50.0, 0.0), 0.0, v2(50.0, 0.0), 30.0));
        // A track that jumps has no speed bound: never culled while it exists.
        let j = track(vec![(v2(0.0, 0.0), 10.0), (v2(900.0, 0.0), 10.0)]);
        assert!(j.may_come_within(&j.bound(), 5.0, p, 0.0, p, 10.0));
        assert!(j.may_come_within(&j.bound(), 5.0, p, 5.0, p, 10.0));
    }

    #[test]
    fn far_weather_is_culled_and_polygons_are_not() {
        let mut w = Weather {
            name: "cb".into(),
            shape: Shape::Circle {
                center: v2(34.0, 40.0),
                radius: 5.0,
            },
            velocity_kt: v2(-20.0, 0.0),
            margin_nmi: 1.0,
            epoch_s: 0.0,
        };
        let (a, b) = (v2(1.0, 45.0), v2(3.0, 45.0));
        assert!(!w.may_touch(&w.bound(), a, 0.0, b, 16.0));
        // After 5000 s the cell has drifted 27.8 nmi west, onto the move.
        assert!(w.may_touch(&w.bound(), a, 5000.0, b, 5016.0));
        assert!(w.clearance(a, 5000.0, b, 5016.0) <= TOUCH_EPS);
        w.shape = Shape::Polygon(vec![v2(30.0, 40.0), v2(38.0, 40.0), v2(34.0, 44.0)]);
        assert!(w.may_touch(&w.bound(), a, 0.0, b, 16.0));
    }

    use proptest::prelude::*;

    fn point() -> impl Strategy<Value = Vec2> {
        (-40.0..40.0f64, -40.0..40.0f64).prop_map(|(x, y)| v2(x, y))
    }

    fn any_traffic() -> impl Strategy<Value = Traffic> {
        prop_oneof![
            (point(), point(), -100.0..100.0f64).prop_map(|(p, v, e)| linear(p, v * 20.0, e)),
            prop::collection::vec((point(), 0.1..60.0f64), 1..5).prop_map(|pts| {
                let mut t = -50.0;
                track(
                    pts.into_iter()
                        .map(|(p, dt)| {
                            t += dt;
                            (p, t)
                        })
                        .collect(),
                )
            }),
        ]
    }

    fn any_shape() -> impl Strategy<Value = Shape> {
        prop_oneof![
            (point(), 0.1..10.0f64).prop_map(|(center, radius)| Shape::Circle { center, radius }),
            (point(), 0.1..10.0f64, 0.1..10.0f64).prop_map(|(min, w, h)| Shape::Rect(Rect {
                min,
                max: min + v2(w, h)
            })),
            prop::collection::vec((0..20u32, 0..20u32), 1..6).prop_map(|cells| Shape::Cells {
                cells: cells.into_iter().map(|(c, r)| [c, r]).collect(),
                cell_nmi: 2.0,
            }),
        ]
    }

    proptest! {
        // A failure is turned into a plain test below, not kept in a file.
        #![proptest_config(ProptestConfig {
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Whenever the cull says "clear", the exact closest approach is at
        /// least the separation; the samples are drawn near the boundary
        /// (the separation is the cull's reach less a little).
        #[test]
        fn traffic_cull_says_clear_only_when_it_is(
            x in any_traffic(),
            a in point(),
            step in point(),
            ta in -100.0..200.0f64,
            dur in 0.0..40.0f64,
            shrink in 0.0..1.0f64,
        ) {
            let b = a + step / 8.0;
            let bound = x.bound();
            let exact = x.closest_approach(a, ta, b, ta + dur);
            for sep in [1.0, 5.0, 20.0] {
                if !x.may_come_within(&bound, sep, a, ta, b, ta + dur) {
                    prop_assert!(exact.is_none_or(|(d, _)| d >= sep), "{exact:?} < {sep}");
                }
            }
            // The largest separation the cull still clears, less `shrink`.
            if let Some((d, _)) = exact {
                let sep = d * (1.0 - shrink * 1e-3);
                if !x.may_come_within(&bound, sep, a, ta, b, ta + dur) {
                    prop_assert!(d >= sep);
                }
            }
        }

        /// Whenever the weather cull says "clear", the exact clearance is
        /// above the touching tolerance.
        #[test]
        fn weather_cull_says_clear_only_when_it_is(
            shape in any_shape(),
            velocity in point(),
            margin in 0.0..3.0f64,
            a in point(),
            step in point(),
            ta in -100.0..2000.0f64,
            dur in 0.0..40.0f64,
        ) {
            let w = Weather {
                name: "w".into(),
                shape,
                velocity_kt: velocity,
                margin_nmi: margin,
                epoch_s: 10.0,
            };
            let b = a + step / 8.0;
            if !w.may_touch(&w.bound(), a, ta, b, ta + dur) {
                prop_assert!(w.clearance(a, ta, b, ta + dur) > TOUCH_EPS);
            }
        }
    }

    /// A case the weather property once failed on (a move of no duration
    /// through a still circle): the cull must not clear it.
    #[test]
    fn weather_cull_on_a_move_of_no_duration() {
        let w = Weather {
            name: "w".into(),
            shape: Shape::Circle {
                center: v2(28.439728193705356, 21.225331883272666),
                radius: 2.596677394153146,
            },
            velocity_kt: v2(0.0, 0.0),
            margin_nmi: 2.586418628860481,
            epoch_s: 10.0,
        };
        let a = v2(35.049393226745046, 13.117367794373155);
        let b = a + v2(-30.86295273917994, 35.15377139854511) / 8.0;
        // The segment passes through the grown circle...
        assert!(w.clearance(a, 0.0, b, 0.0) <= TOUCH_EPS);
        // ...so the cull must leave it to the exact test.
        assert!(w.may_touch(&w.bound(), a, 0.0, b, 0.0));
    }

    #[test]
    fn a_track_of_one_point_is_there_at_its_instant() {
        let t = Traffic {
            callsign: "X".into(),
            motion: Motion::Track(vec![(v2(1.0, 2.0), 5.0)]),
        };
        assert_eq!(t.position_at(5.0), Some(v2(1.0, 2.0)));
        assert_eq!(t.position_at(4.0), None);
        assert_eq!(t.position_at(6.0), None);
    }
}
