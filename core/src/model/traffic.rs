//! Other aircraft: their motion (a constant velocity, or a track of timed
//! points), where they are at an instant, and their closest approach to a
//! move.

use crate::model::geometry::{Vec2, certainly_beyond, closest_approach};

/// How another aircraft moves.
#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    /// Constant velocity (knots) from `position` at `epoch_s`, for all time.
    Linear {
        /// Where the aircraft is at `epoch_s`, nmi.
        position: Vec2,
        /// Its velocity, knots (east, north).
        velocity_kt: Vec2,
        /// The time of `position`, seconds.
        epoch_s: f64,
    },
    /// A track of `(position, time_s)` points with increasing times, flown
    /// linearly between them. The aircraft exists only from the first time
    /// to the last (before and after, it is not in this airspace).
    Track(Vec<(Vec2, f64)>),
}

/// Where an aircraft in linear motion is at time `t`, and its velocity in
/// nmi/s: the start of [`Traffic::closest_approach`].
#[inline]
fn linear_at(position: &Vec2, velocity_kt: &Vec2, epoch_s: f64, t: f64) -> (Vec2, Vec2) {
    let v = velocity_kt / 3600.0;
    (position + v * (t - epoch_s), v)
}

/// How fast another aircraft can move and how large its track's
/// coordinates are: what [`Traffic::may_come_within`] needs to know,
/// computed once by [`Traffic::bound`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrafficBound {
    /// The greatest speed, nmi/s; infinite for a track that jumps (two
    /// points at one time).
    max_speed_nmi_s: f64,
    /// The largest coordinate of a track, nmi, for the rounding margin (0
    /// for linear motion, whose start the cull computes as the exact test
    /// does).
    scale_nmi: f64,
}

/// Another aircraft, a point.
#[derive(Clone, Debug, PartialEq)]
pub struct Traffic {
    /// The name shown in reports (`TFC1`, `TFC2`, ... when a file gives
    /// none).
    pub callsign: String,
    /// How it moves.
    pub motion: Motion,
}

impl Traffic {
    /// Position at time `t`, if the aircraft is there then.
    /// `t` in seconds, the position in nmi; always `Some` for linear motion.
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
    ///
    /// Points in nmi, times in seconds; the distance is in nmi and the time
    /// (absolute, not from `ta`) lies in `[ta, tb]`.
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
                let (other_a, v) = linear_at(position, velocity_kt, *epoch_s, ta);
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

    /// What [`Traffic::may_come_within`] needs to know, computed once.
    pub fn bound(&self) -> TrafficBound {
        match &self.motion {
            Motion::Linear { velocity_kt, .. } => TrafficBound {
                max_speed_nmi_s: velocity_kt.norm() / 3600.0,
                scale_nmi: 0.0,
            },
            Motion::Track(pts) => TrafficBound {
                max_speed_nmi_s: pts
                    .windows(2)
                    .map(|w| {
                        let ((p0, t0), (p1, t1)) = (w[0], w[1]);
                        if t1 > t0 {
                            (p1 - p0).norm() / (t1 - t0)
                        } else {
                            f64::INFINITY
                        }
                    })
                    .fold(0.0, f64::max),
                scale_nmi: pts.iter().map(|(p, _)| p.amax()).fold(0.0, f64::max),
            },
        }
    }

    /// Whether this aircraft may come closer than `sep` to an airplane
    /// flying from `a` at `ta` to `b` at `tb`: false only when
    /// [`Traffic::closest_approach`] certainly finds no distance below
    /// `sep`, so that the exact test can be skipped. `bound` is
    /// [`Traffic::bound`].
    ///
    /// Where the aircraft is at `ta` (or, on a track, at the time of its
    /// life nearest `ta`), it is `r0` from `a`; during the move the
    /// airplane flies `|b - a|` and the aircraft at most `max_speed * (tb -
    /// ta)`, so they stay at least `|r0|` minus those apart.
    #[inline]
    pub fn may_come_within(
        &self,
        bound: &TrafficBound,
        sep: f64,
        a: Vec2,
        ta: f64,
        b: Vec2,
        tb: f64,
    ) -> bool {
        self.may_come_within_from(bound, sep, a, ta, (b - a).norm(), tb)
    }

    /// [`Traffic::may_come_within`] for every move from `a` at `ta` no
    /// longer than `len` that ends by `tb` (the cull grows with both, so
    /// false here is false for each of them).
    #[inline]
    pub fn may_come_within_from(
        &self,
        bound: &TrafficBound,
        sep: f64,
        a: Vec2,
        ta: f64,
        len: f64,
        tb: f64,
    ) -> bool {
        let other = match &self.motion {
            Motion::Linear {
                position,
                velocity_kt,
                epoch_s,
            } => linear_at(position, velocity_kt, *epoch_s, ta).0,
            Motion::Track(pts) => {
                let (Some(&(_, first)), Some(&(_, last))) = (pts.first(), pts.last()) else {
                    return false; // never in the airspace
                };
                if tb < first || ta > last {
                    return false; // not in the airspace during the move
                }
                self.position_at(ta.clamp(first, last))
                    .expect("a time of the track's life")
            }
        };
        let reach = sep + len + bound.max_speed_nmi_s * (tb - ta).abs();
        let scale = a.amax() + bound.scale_nmi;
        !certainly_beyond(a - other, reach, scale)
    }
}
