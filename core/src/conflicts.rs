//! The conflicts of a flown track, measured against the world in force at
//! each instant (and its closest approach to other aircraft, [`closest`]): every loss of separation, every entry into weather (grown
//! by its margin) and every entry into a static area, each with when it
//! began and ended and how bad it got.
//!
//! Each test on a segment of the track is the exact one the rules use (the
//! closest approach of linear motions, the distance to a shape in its own
//! frame); where a segment breaks a rule, the instants it begins and ends
//! are found by bisection on those exact tests, to a millisecond.

use crate::model::airspace::{Area, Traffic, Weather};
use crate::model::geometry::{TOUCH_EPS, Vec2};
use crate::plan::Separation;
use crate::rules::LIMIT_EPS;

/// What a conflict is with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ConflictKind {
    /// Another aircraft came closer than the separation minimum.
    Separation,
    /// The track touched weather grown by its margin.
    Weather,
    /// The track touched a static area.
    Area,
}

impl ConflictKind {
    /// `"separation"`, `"weather"` or `"area"`, as reports print it.
    pub fn as_str(self) -> &'static str {
        match self {
            ConflictKind::Separation => "separation",
            ConflictKind::Weather => "weather",
            ConflictKind::Area => "area",
        }
    }
}

/// One rule broken by a flown track, over one stretch of time.
#[derive(Clone, Debug, PartialEq)]
pub struct Conflict {
    /// What kind of rule.
    pub kind: ConflictKind,
    /// The aircraft's callsign, or the weather's or the area's name.
    pub with: String,
    /// When it began, seconds.
    pub from_s: f64,
    /// When it ended, seconds.
    pub to_s: f64,
    /// How bad it got, nmi: for separation the closest distance; for
    /// weather the closest distance to the weather itself (without its
    /// margin; 0 inside it); for an area 0 (the track is in it).
    pub worst_nmi: f64,
    /// When it was worst, seconds (the first such instant).
    pub at_s: f64,
}

/// The weather and traffic in force from a time on: the forecast at t = 0,
/// then each update from its `at_s`.
#[derive(Clone, Copy, Debug)]
pub struct InForce<'a> {
    /// From when, seconds.
    pub from_s: f64,
    /// The weather in force.
    pub weather: &'a [Weather],
    /// The traffic in force.
    pub traffic: &'a [Traffic],
}

/// Bisection steps: 2^-40 of a leg, well under a millisecond.
const STEPS: u32 = 40;

/// The conflicts of `track` (positions with the times they are reached,
/// flown in straight lines between them), against the static `areas` and
/// the weather and traffic of `epochs` (in time order, the first from the
/// track's start), with `separation_nmi` as the minimum. In order of
/// beginning; a conflict that goes on across legs is one.
pub fn conflicts(
    track: &[(Vec2, f64)],
    areas: &[Area],
    epochs: &[InForce<'_>],
    separation_nmi: f64,
) -> Vec<Conflict> {
    let mut out: Vec<Conflict> = Vec::new();
    let mut add = |c: Conflict| {
        // The same conflict going on from the leg before.
        if let Some(prev) = out
            .iter_mut()
            .rev()
            .find(|p| p.kind == c.kind && p.with == c.with)
            && c.from_s <= prev.to_s + 1e-6
        {
            prev.to_s = prev.to_s.max(c.to_s);
            if c.worst_nmi < prev.worst_nmi {
                prev.worst_nmi = c.worst_nmi;
                prev.at_s = c.at_s;
            }
            return;
        }
        out.push(c);
    };
    let legs: Vec<_> = if track.len() == 1 {
        vec![(track[0], track[0])]
    } else {
        track.windows(2).map(|w| (w[0], w[1])).collect()
    };
    for ((a, ta), (b, tb)) in legs {
        let at = |t: f64| {
            if tb > ta {
                a + (b - a) * ((t - ta) / (tb - ta))
            } else {
                a
            }
        };
        for area in areas {
            let d = |t0: f64, t1: f64| area.shape.segment_distance(at(t0), at(t1));
            if let Some((from, to)) = stretch(ta, tb, |t0, t1| d(t0, t1) <= TOUCH_EPS) {
                add(Conflict {
                    kind: ConflictKind::Area,
                    with: area.name.clone(),
                    from_s: from,
                    to_s: to,
                    worst_nmi: 0.0,
                    at_s: from,
                });
            }
        }
        for (lo, hi, end, e) in in_force_during(ta, tb, epochs) {
            // An instant at the end of an epoch belongs to the next one.
            if lo == hi && tb > ta && hi == end {
                continue;
            }
            for w in e.weather {
                let clear = |t0: f64, t1: f64| w.clearance(at(t0), t0, at(t1), t1);
                if let Some((from, to)) = stretch(lo, hi, |t0, t1| clear(t0, t1) <= TOUCH_EPS) {
                    let worst = (clear(from, to) + w.margin_nmi).max(0.0);
                    let when = first_reaching(from, to, |t| clear(from, t) + w.margin_nmi, worst);
                    add(Conflict {
                        kind: ConflictKind::Weather,
                        with: w.name.clone(),
                        from_s: from,
                        to_s: to,
                        worst_nmi: worst,
                        at_s: when,
                    });
                }
            }
            for x in e.traffic {
                let near = |t0: f64, t1: f64| x.closest_approach(at(t0), t0, at(t1), t1);
                let lost = |t0: f64, t1: f64| {
                    near(t0, t1).is_some_and(|(d, _)| d < separation_nmi - LIMIT_EPS)
                };
                if let Some((from, to)) = stretch(lo, hi, lost)
                    && let Some((d, t)) = near(from, to)
                {
                    add(Conflict {
                        kind: ConflictKind::Separation,
                        with: x.callsign.clone(),
                        from_s: from,
                        to_s: to,
                        worst_nmi: d,
                        at_s: t,
                    });
                }
            }
        }
    }
    out.sort_by(|a, b| a.from_s.total_cmp(&b.from_s));
    out
}

/// The closest approach of the traffic in force at each instant to a flown
/// track (positions with the times they are reached): the distance, when,
/// and with whom; `None` when no aircraft is there while it is flown.
pub fn closest(track: &[(Vec2, f64)], epochs: &[InForce<'_>]) -> Option<Separation> {
    let mut best: Option<Separation> = None;
    for w in track.windows(2) {
        let ((a, ta), (b, tb)) = (w[0], w[1]);
        let at = |t: f64| a + (b - a) * ((t - ta) / (tb - ta));
        for (lo, hi, _, e) in in_force_during(ta, tb, epochs) {
            let (pa, pb) = (at(lo), at(hi));
            for x in e.traffic {
                if let Some((d, t)) = x.closest_approach(pa, lo, pb, hi)
                    && best.as_ref().is_none_or(|b| d < b.distance_nmi)
                {
                    best = Some(Separation {
                        distance_nmi: d,
                        time_s: t,
                        callsign: x.callsign.clone(),
                    });
                }
            }
        }
    }
    best
}

/// The part `[lo, hi]` of the leg flown from `ta` to `tb` that each epoch
/// is in force for, with the time that epoch ends: `(lo, hi, end, epoch)`.
fn in_force_during<'e, 'a>(
    ta: f64,
    tb: f64,
    epochs: &'e [InForce<'a>],
) -> impl Iterator<Item = (f64, f64, f64, &'e InForce<'a>)> {
    epochs.iter().enumerate().filter_map(move |(k, e)| {
        let end = epochs.get(k + 1).map_or(f64::INFINITY, |n| n.from_s);
        let (lo, hi) = (ta.max(e.from_s), tb.min(end));
        (lo <= hi).then_some((lo, hi, end, e))
    })
}

/// Where on `[lo, hi]` a rule is broken: `broken(t0, t1)` says whether it
/// is at some instant of `[t0, t1]` (so it is monotone in both ends). The
/// first and last such instants, found by bisection; `None` if never.
fn stretch(lo: f64, hi: f64, broken: impl Fn(f64, f64) -> bool) -> Option<(f64, f64)> {
    if !broken(lo, hi) {
        return None;
    }
    // The first instant: the least t with a break in [lo, t].
    let (mut a, mut b) = (lo, hi);
    if broken(lo, lo) {
        b = lo;
    }
    for _ in 0..STEPS {
        if b - a <= 0.0 {
            break;
        }
        let m = 0.5 * (a + b);
        if broken(lo, m) { b = m } else { a = m }
    }
    let from = b;
    // The last instant: the greatest t with a break in [t, hi].
    let (mut a, mut b) = (from, hi);
    if broken(hi, hi) {
        a = hi;
    }
    for _ in 0..STEPS {
        if b - a <= 0.0 {
            break;
        }
        let m = 0.5 * (a + b);
        if broken(m, hi) { a = m } else { b = m }
    }
    Some((from, a))
}

/// The first instant of `[lo, hi]` by which `least_to(t)` (the least of a
/// measure over `[lo, t]`, so non-increasing in `t`) has come down to
/// `worst`.
fn first_reaching(lo: f64, hi: f64, least_to: impl Fn(f64) -> f64, worst: f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    for _ in 0..STEPS {
        let m = 0.5 * (a + b);
        if least_to(m) <= worst + 1e-9 {
            b = m
        } else {
            a = m
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::airspace::{AreaKind, Motion};
    use crate::model::geometry::{Shape, v2};

    fn eastward(t_end: f64) -> Vec<(Vec2, f64)> {
        // 0.1 nmi/s east along y = 0, from x = 0 at t = 0.
        vec![(v2(0.0, 0.0), 0.0), (v2(0.1 * t_end, 0.0), t_end)]
    }

    #[test]
    fn a_head_on_aircraft_is_a_loss_of_separation_from_entry_to_exit() {
        // The other flies west at 0.1 nmi/s from x = 20: they meet at
        // x = 10, t = 100, and are under 5 nmi apart from t = 75 to 125.
        let other = Traffic {
            callsign: "HEAD1".into(),
            motion: Motion::Linear {
                position: v2(20.0, 0.0),
                velocity_kt: v2(-360.0, 0.0),
                epoch_s: 0.0,
            },
        };
        let track = eastward(200.0);
        let epochs = [InForce {
            from_s: 0.0,
            weather: &[],
            traffic: std::slice::from_ref(&other),
        }];
        let c = conflicts(&track, &[], &epochs, 5.0);
        assert_eq!(c.len(), 1, "{c:?}");
        let c = &c[0];
        assert_eq!(
            (c.kind, c.with.as_str()),
            (ConflictKind::Separation, "HEAD1")
        );
        assert!(
            (c.from_s - 75.0).abs() < 1e-3 && (c.to_s - 125.0).abs() < 1e-3,
            "{c:?}"
        );
        assert!(c.worst_nmi < 1e-9 && (c.at_s - 100.0).abs() < 1e-6, "{c:?}");
        // At exactly the minimum, no conflict; just under, one.
        let passing = Traffic {
            callsign: "ABEAM".into(),
            motion: Motion::Linear {
                position: v2(10.0, 5.0),
                velocity_kt: v2(0.0, 0.0),
                epoch_s: 0.0,
            },
        };
        for (sep, n) in [(5.0, 0), (5.01, 1)] {
            let epochs = [InForce {
                from_s: 0.0,
                weather: &[],
                traffic: std::slice::from_ref(&passing),
            }];
            assert_eq!(conflicts(&track, &[], &epochs, sep).len(), n, "{sep}");
        }
    }

    #[test]
    fn weather_and_areas_are_found_where_and_when_the_track_is_in_them() {
        let track = eastward(200.0);
        // A wall of weather from x = 8 to 12 known from t = 50 only.
        let wall = Weather {
            name: "WALL".into(),
            shape: Shape::Rect(crate::model::geometry::Rect {
                min: v2(8.0, -5.0),
                max: v2(12.0, 5.0),
            }),
            velocity_kt: v2(0.0, 0.0),
            margin_nmi: 1.0,
            epoch_s: 0.0,
        };
        let epochs = [
            InForce {
                from_s: 0.0,
                weather: &[],
                traffic: &[],
            },
            InForce {
                from_s: 50.0,
                weather: std::slice::from_ref(&wall),
                traffic: &[],
            },
        ];
        let c = conflicts(&track, &[], &epochs, 5.0);
        assert_eq!(c.len(), 1, "{c:?}");
        let c = &c[0];
        assert_eq!(c.kind, ConflictKind::Weather);
        // In the margin from x = 7 (t = 70) to x = 13 (t = 130); in the
        // weather itself from t = 80.
        assert!(
            (c.from_s - 70.0).abs() < 1e-3 && (c.to_s - 130.0).abs() < 1e-3,
            "{c:?}"
        );
        assert!(c.worst_nmi < 1e-9 && (c.at_s - 80.0).abs() < 1e-3, "{c:?}");
        // Known only from t = 150: the track has passed.
        let late = [InForce {
            from_s: 150.0,
            weather: std::slice::from_ref(&wall),
            traffic: &[],
        }];
        assert!(conflicts(&track, &[], &late, 5.0).is_empty());
        // A static area across the track.
        let area = Area {
            name: "P-1".into(),
            kind: AreaKind::Prohibited,
            shape: Shape::Circle {
                center: v2(15.0, 0.0),
                radius: 2.0,
            },
        };
        let c = conflicts(&track, std::slice::from_ref(&area), &[], 5.0);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!((c[0].from_s - 130.0).abs() < 1e-3 && (c[0].to_s - 170.0).abs() < 1e-3);
        // A conflict across two legs is one.
        let bent = vec![
            (v2(0.0, 0.0), 0.0),
            (v2(15.0, 0.0), 150.0),
            (v2(30.0, 0.0), 300.0),
        ];
        let c = conflicts(&bent, std::slice::from_ref(&area), &[], 5.0);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!((c[0].from_s - 130.0).abs() < 1e-3 && (c[0].to_s - 170.0).abs() < 1e-3);
    }
}
