//! The airspace: the grid, the static areas (prohibited, restricted, danger),
//! adverse weather that moves with its forecast, and other aircraft.

use crate::geometry::{Rect, Shape, TOUCH_EPS, Vec2, closest_approach, v2};
use serde::{Deserialize, Serialize};

/// The grid over the area. Cell `(col, row)` covers
/// `[col*s, (col+1)*s] x [row*s, (row+1)*s]` nmi; row 0 is southernmost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub cols: u32,
    pub rows: u32,
    pub cell_nmi: f64,
}

/// A cell index, `row * cols + col`.
pub type CellId = u32;

impl Grid {
    pub fn cell_count(&self) -> usize {
        self.cols as usize * self.rows as usize
    }

    #[inline]
    pub fn id(&self, col: u32, row: u32) -> CellId {
        row * self.cols + col
    }

    #[inline]
    pub fn col_row(&self, id: CellId) -> (u32, u32) {
        (id % self.cols, id / self.cols)
    }

    /// The cell at signed coordinates, if inside the grid.
    #[inline]
    pub fn checked_id(&self, col: i64, row: i64) -> Option<CellId> {
        if col >= 0 && row >= 0 && col < self.cols as i64 && row < self.rows as i64 {
            Some(self.id(col as u32, row as u32))
        } else {
            None
        }
    }

    /// Centre of a cell, nmi.
    #[inline]
    pub fn centre(&self, id: CellId) -> Vec2 {
        let (c, r) = self.col_row(id);
        v2(
            (c as f64 + 0.5) * self.cell_nmi,
            (r as f64 + 0.5) * self.cell_nmi,
        )
    }

    /// The area covered by the grid.
    pub fn bounds(&self) -> Rect {
        Rect {
            min: v2(0.0, 0.0),
            max: v2(
                self.cols as f64 * self.cell_nmi,
                self.rows as f64 * self.cell_nmi,
            ),
        }
    }

    /// The cell a point lies in (a point on the east or north edge of the
    /// area belongs to the last cell), if inside the area.
    pub fn cell_at(&self, p: Vec2) -> Option<CellId> {
        if !self.bounds().contains(p) {
            return None;
        }
        let c = ((p.x / self.cell_nmi).floor() as u32).min(self.cols - 1);
        let r = ((p.y / self.cell_nmi).floor() as u32).min(self.rows - 1);
        Some(self.id(c, r))
    }
}

/// The kind of a static area, as charted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AreaKind {
    Prohibited,
    Restricted,
    Danger,
}

impl AreaKind {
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
    pub name: String,
    pub kind: AreaKind,
    pub shape: Shape,
}

/// Adverse weather: a shape that moves at constant velocity from where it
/// was at `epoch_s`, grown by a margin.
#[derive(Clone, Debug, PartialEq)]
pub struct Weather {
    pub name: String,
    pub shape: Shape,
    /// Forecast motion, knots (east, north).
    pub velocity_kt: Vec2,
    pub margin_nmi: f64,
    /// The time at which `shape` is where it is given, seconds.
    pub epoch_s: f64,
}

impl Weather {
    pub fn is_moving(&self) -> bool {
        self.velocity_kt != Vec2::zeros()
    }

    /// Where the shape's reference point has moved by time `t`, nmi.
    pub fn offset_at(&self, t: f64) -> Vec2 {
        self.velocity_kt * ((t - self.epoch_s) / 3600.0)
    }

    /// Clearance between the weather (with its margin) and a segment flown
    /// at constant speed from `a` at time `ta` to `b` at time `tb`; zero or
    /// less means the segment touches it. In the shape's own frame the flown
    /// segment is again a straight segment, from `a - offset(ta)` to
    /// `b - offset(tb)`, so one static distance test is exact.
    pub fn clearance(&self, a: Vec2, ta: f64, b: Vec2, tb: f64) -> f64 {
        let a = a - self.offset_at(ta);
        let b = b - self.offset_at(tb);
        self.shape.segment_distance(a, b) - self.margin_nmi
    }

    /// Whether the point `p` is in the weather (with its margin) at time `t`.
    pub fn covers(&self, p: Vec2, t: f64) -> bool {
        self.clearance(p, t, p, t) <= TOUCH_EPS
    }
}

/// How another aircraft moves.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// Constant velocity (knots) from `position` at `epoch_s`, for all time.
    Linear {
        position: Vec2,
        velocity_kt: Vec2,
        epoch_s: f64,
    },
    /// A track of `(position, time_s)` points with increasing times, flown
    /// linearly between them. The aircraft exists only from the first time
    /// to the last (before and after, it is not in this airspace).
    Track(Vec<(Vec2, f64)>),
}

/// Another aircraft, a point.
#[derive(Clone, Debug, PartialEq)]
pub struct Traffic {
    pub callsign: String,
    pub motion: Motion,
}

impl Traffic {
    /// Position at time `t`, if the aircraft is there then.
    pub fn position_at(&self, t: f64) -> Option<Vec2> {
        match &self.motion {
            Motion::Linear {
                position,
                velocity_kt,
                epoch_s,
            } => Some(position + velocity_kt * ((t - epoch_s) / 3600.0)),
            Motion::Track(pts) => {
                let first = pts.first()?;
                let last = pts.last()?;
                if t < first.1 || t > last.1 {
                    return None;
                }
                if pts.len() == 1 {
                    return Some(first.0); // seen at one instant, `t`
                }
                let i = pts.partition_point(|p| p.1 <= t).max(1).min(pts.len() - 1);
                let (p0, t0) = pts[i - 1];
                let (p1, t1) = pts[i];
                if t1 == t0 {
                    return Some(p1);
                }
                Some(p0 + (p1 - p0) * ((t - t0) / (t1 - t0)))
            }
        }
    }

    /// The closest approach to an airplane flying in a straight line from
    /// `a` at time `ta` to `b` at time `tb` (`tb >= ta`): `(distance, time)`,
    /// or `None` if this aircraft is not in the airspace at any time of it.
    /// Exact: both move linearly on each piece of the track.
    pub fn closest_approach(&self, a: Vec2, ta: f64, b: Vec2, tb: f64) -> Option<(f64, f64)> {
        let dur = tb - ta;
        let plane_v = if dur > 0.0 {
            (b - a) / dur
        } else {
            Vec2::zeros()
        };
        let plane_at = |t: f64| a + plane_v * (t - ta);
        match &self.motion {
            Motion::Linear {
                position,
                velocity_kt,
                epoch_s,
            } => {
                let v = velocity_kt / 3600.0;
                let other_a = position + v * (ta - epoch_s);
                let (d, tau) = closest_approach(a - other_a, plane_v - v, dur);
                Some((d, ta + tau))
            }
            Motion::Track(pts) => {
                let mut best: Option<(f64, f64)> = None;
                // A track of one point is an aircraft seen at one instant.
                if let [(p, t)] = pts.as_slice() {
                    return (ta <= *t && *t <= tb).then(|| ((plane_at(*t) - p).norm(), *t));
                }
                for w in pts.windows(2) {
                    let (p0, t0) = w[0];
                    let (p1, t1) = w[1];
                    let lo = t0.max(ta);
                    let hi = t1.min(tb);
                    if lo > hi {
                        continue;
                    }
                    let v = if t1 > t0 {
                        (p1 - p0) / (t1 - t0)
                    } else {
                        Vec2::zeros()
                    };
                    let other_lo = p0 + v * (lo - t0);
                    let (d, tau) = closest_approach(plane_at(lo) - other_lo, plane_v - v, hi - lo);
                    if best.is_none_or(|b| d < b.0) {
                        best = Some((d, lo + tau));
                    }
                }
                best
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
