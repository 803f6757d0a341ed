//! Honest flights: `fly`'s report against the independent checker, on the
//! flown track and the world in force at each instant (the forecast, then
//! each update from its time). A flight that exits 0 broke no rule; every
//! rule the checker finds broken is in `conflicts`, and every conflict
//! listed is one the checker finds.

use crate::support::checker::{LIMIT_TOL, Obstacle, P, TOUCH_TOL, traffic_min_dist};
use crate::support::proptest_config;
use crate::support::scengen::dynamic_spec;
use proptest::prelude::*;
use skyroute_core::model::airspace::{Motion, Traffic, Weather};
use skyroute_core::model::geometry::{Rect, Shape, v2};
use skyroute_core::scenario::{Scenario, Update};
use skyroute_core::search::SearchOptions;
use skyroute_core::{ConflictKind, FlightStatus, fly};
use std::collections::BTreeSet;
use std::process::Command;

/// What the checker finds broken on a flown track: (kind, with whom).
fn broken(s: &Scenario, track: &[(skyroute_core::Vec2, f64)]) -> BTreeSet<(ConflictKind, String)> {
    // The world in force: (from, weather, traffic).
    let mut epochs = vec![(0.0, s.weather.clone(), s.traffic.clone())];
    for u in &s.updates {
        let (_, w, t) = epochs.last().expect("one").clone();
        epochs.push((
            u.at_s,
            u.weather.clone().unwrap_or(w),
            u.traffic.clone().unwrap_or(t),
        ));
    }
    let mut out = BTreeSet::new();
    let legs: Vec<_> = if track.len() == 1 {
        vec![(track[0], track[0])]
    } else {
        track.windows(2).map(|w| (w[0], w[1])).collect()
    };
    for ((a, ta), (b, tb)) in legs {
        let (a, b) = (P::from(a), P::from(b));
        let at = |t: f64| {
            if tb > ta {
                a + (b - a) * ((t - ta) / (tb - ta))
            } else {
                a
            }
        };
        for area in &s.restricted {
            if Obstacle::of(&area.shape).dist(a, b) <= TOUCH_TOL {
                out.insert((ConflictKind::Area, area.name.clone()));
            }
        }
        for (k, (from, weather, traffic)) in epochs.iter().enumerate() {
            let end = epochs.get(k + 1).map_or(f64::INFINITY, |e| e.0);
            let (lo, hi) = (ta.max(*from), tb.min(end));
            if lo > hi || (lo == hi && tb > ta && hi == end) {
                continue;
            }
            let (pa, pb) = (at(lo), at(hi));
            for w in weather {
                if weather_dist(w, pa, lo, pb, hi) <= w.margin_nmi + TOUCH_TOL {
                    out.insert((ConflictKind::Weather, w.name.clone()));
                }
            }
            for x in traffic {
                if let Some(d) = traffic_min_dist(x, pa, lo, pb, hi)
                    && d < s.limits.separation_nmi - LIMIT_TOL
                {
                    out.insert((ConflictKind::Separation, x.callsign.clone()));
                }
            }
        }
    }
    out
}

/// Distance of a segment flown from `a` at `ta` to `b` at `tb` to moving
/// weather (without its margin), in the weather's frame.
fn weather_dist(w: &Weather, a: P, ta: f64, b: P, tb: f64) -> f64 {
    let off = |t: f64| P::from(w.velocity_kt) * ((t - w.epoch_s) / 3600.0);
    Obstacle::of(&w.shape).dist(a - off(ta), b - off(tb))
}

/// `s` with an update at `at_s` that turns its traffic round and moves its
/// weather the other way: a world that changes in flight.
fn with_update(mut s: Scenario, at_s: f64) -> Scenario {
    let traffic = s
        .traffic
        .iter()
        .filter_map(|x| {
            let here = x.position_at(at_s)?;
            Some(Traffic {
                callsign: x.callsign.clone(),
                motion: match &x.motion {
                    Motion::Linear { velocity_kt, .. } => Motion::Linear {
                        position: here,
                        velocity_kt: -velocity_kt,
                        epoch_s: at_s,
                    },
                    Motion::Track(_) => Motion::Linear {
                        position: here,
                        velocity_kt: v2(0.0, 0.0),
                        epoch_s: at_s,
                    },
                },
            })
        })
        .collect();
    let weather = s
        .weather
        .iter()
        .map(|w| match moved(&w.shape, w.offset_at(at_s)) {
            Some(shape) => Weather {
                velocity_kt: -w.velocity_kt,
                epoch_s: at_s,
                shape,
                ..w.clone()
            },
            None => Weather {
                epoch_s: at_s,
                ..w.clone()
            },
        })
        .collect();
    s.updates = vec![Update {
        at_s,
        weather: Some(weather),
        traffic: Some(traffic),
    }];
    s
}

/// A shape moved by `d`; `None` for cells, which stay on the grid.
fn moved(shape: &Shape, d: skyroute_core::Vec2) -> Option<Shape> {
    Some(match shape {
        Shape::Rect(r) => Shape::Rect(Rect {
            min: r.min + d,
            max: r.max + d,
        }),
        Shape::Circle { center, radius } => Shape::Circle {
            center: center + d,
            radius: *radius,
        },
        Shape::Polygon(pts) => Shape::Polygon(pts.iter().map(|q| q + d).collect()),
        Shape::Cells { .. } => return None,
    })
}

proptest! {
    #![proptest_config(proptest_config(128, 2048))]

    /// On random scenarios with things that move and an update in flight,
    /// the report is the checker's verdict on the flown track.
    #[test]
    fn fly_reports_every_rule_the_flown_track_broke_and_no_other(
        spec in dynamic_spec(),
        at in 0.0..1.0f64,
    ) {
        let s = Scenario::from_toml("random", &spec.to_toml());
        prop_assume!(s.is_ok());
        let s = s.expect("checked");
        let first = fly(&s, SearchOptions::default()).expect("fits");
        prop_assume!(first.arrived);
        let arrival = first.track.last().expect("a track").1;
        let s = with_update(s, at * arrival);
        let s = Scenario::from_toml("random", &s.to_toml()).expect("an update a file may hold");
        let f = fly(&s, SearchOptions::default()).expect("fits");
        let want = broken(&s, &f.track);
        let got: BTreeSet<_> = f.conflicts.iter().map(|c| (c.kind, c.with.clone())).collect();
        prop_assert_eq!(&got, &want, "{:?}", f.conflicts);
        prop_assert_eq!(f.status() == FlightStatus::Arrived, want.is_empty());
        for c in &f.conflicts {
            prop_assert!(c.from_s <= c.at_s + 1e-6 && c.at_s <= c.to_s + 1e-6, "{c:?}");
            if c.kind == ConflictKind::Separation {
                prop_assert!(c.worst_nmi < s.limits.separation_nmi, "{c:?}");
            }
        }
    }
}

fn fly_cli(file: &str) -> (Option<i32>, serde_json::Value) {
    let out = Command::new(env!("CARGO_BIN_EXE_skyroute"))
        .args(["fly", file, "--format", "json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs");
    (
        out.status.code(),
        serde_json::from_slice(&out.stdout).expect("JSON"),
    )
}

#[test]
fn a_weather_wall_no_route_avoids_is_reported_and_exits_4() {
    let (code, v) = fly_cli("scenarios/weather_wall.toml");
    assert_eq!(code, Some(4));
    assert_eq!(v["status"], "arrived_with_conflicts");
    let c = &v["conflicts"][0];
    assert_eq!(c["kind"], "weather");
    assert_eq!(c["with"], "Squall line");
    // Flown at 450 kt from x = 1: in the line from x = 40 to 44.
    assert_eq!(c["from_s"], 312.0);
    assert_eq!(c["to_s"], 344.0);
    assert_eq!(v["replans"][1]["found"], false);
}

#[test]
fn a_head_on_aircraft_is_a_loss_of_separation_and_exits_4() {
    let (code, v) = fly_cli("scenarios/head_on.toml");
    assert_eq!(code, Some(4));
    assert_eq!(v["status"], "arrived_with_conflicts");
    let c = &v["conflicts"][0];
    assert_eq!(
        (c["kind"].as_str(), c["with"].as_str()),
        (Some("separation"), Some("HEAD1"))
    );
    assert_eq!(
        (c["from_s"].as_f64(), c["to_s"].as_f64()),
        (Some(242.0), Some(282.0))
    );
    assert_eq!(
        (c["worst_nmi"].as_f64(), c["at_s"].as_f64()),
        (Some(0.0), Some(262.0))
    );
    // A clean flight exits 0 with no conflicts.
    let (code, v) = fly_cli("scenarios/update.toml");
    assert_eq!(code, Some(0));
    assert_eq!(v["status"], "arrived");
    assert_eq!(v["conflicts"], serde_json::json!([]));
}

#[test]
fn a_flight_that_cannot_leave_exits_4_and_prints_no_negative_zero() {
    let out = Command::new(env!("CARGO_BIN_EXE_skyroute"))
        .args(["fly", "scenarios/no_route.toml"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs");
    assert_eq!(out.status.code(), Some(4));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("stopped: no route, 0.00 nmi"), "{text}");
    assert!(!text.contains("-0.00"), "{text}");
}
