//! Flying a planned route in simulated time, and replanning when a forecast
//! update comes.
//!
//! The airplane flies its route at constant speed. When an update's time
//! comes it is in the middle of a move (or at a node); it finishes that move,
//! since a grid route can only turn at nodes, and the route is replanned from
//! that next node, at the time it reaches it, with the heading it arrives
//! on, under the new forecast. The reference route stays the one between the
//! scenario's gates. If no route exists under the new forecast, it keeps the
//! route it has and the flight report says so.

use crate::airspace::{CellId, Traffic, Weather};
use crate::geometry::{TOUCH_EPS, Vec2, heading_deg};
use crate::plan::{Separation, plan_with};
use crate::rules::Rules;
use crate::scenario::{Scenario, Update};
use crate::search::{Search, SetupError};
use std::time::Duration;

/// One planning event of a flight.
#[derive(Clone, Debug, PartialEq)]
pub struct Replan {
    /// When the forecast that caused it became known, seconds.
    pub at_s: f64,
    /// The time of the node the new route starts from.
    pub from_s: f64,
    pub reason: String,
    pub found: bool,
    pub cost: Option<f64>,
    pub elapsed: Duration,
}

/// A flight from the start gate to the end gate.
#[derive(Clone, Debug, PartialEq)]
pub struct Flight {
    /// The flown cells and, with them, positions and times.
    pub cells: Vec<CellId>,
    pub track: Vec<(Vec2, f64)>,
    pub replans: Vec<Replan>,
    /// The closest any aircraft came, measured against the traffic in force
    /// at each moment (the forecast, then each update from its time on).
    pub min_separation: Option<Separation>,
    /// Whether any flown segment touched weather in force at the time.
    pub weather_conflict: bool,
    pub arrived: bool,
    pub distance_nmi: f64,
}

/// The forecast in force from a time on.
#[derive(Clone)]
struct Epoch {
    from_s: f64,
    weather: Vec<Weather>,
    traffic: Vec<Traffic>,
}

fn describe(u: &Update) -> String {
    let mut parts = Vec::new();
    if let Some(w) = &u.weather {
        parts.push(format!("{} weather", w.len()));
    }
    if let Some(t) = &u.traffic {
        parts.push(format!("{} traffic", t.len()));
    }
    format!("forecast update at {} s ({})", u.at_s, parts.join(", "))
}

/// Flies the scenario: plans at t = 0, then replans at each update.
pub fn fly(s: &Scenario, dijkstra: bool) -> Result<Flight, SetupError> {
    let mut epochs = vec![Epoch {
        from_s: 0.0,
        weather: s.weather.clone(),
        traffic: s.traffic.clone(),
    }];
    let rules = Rules::for_scenario(s);
    let mut search = Search::new(rules.clone(), dijkstra)?;
    let first = plan_with(&mut search, rules.clone())?;
    let mut replans = vec![Replan {
        at_s: 0.0,
        from_s: 0.0,
        reason: "initial plan with the forecast at t = 0".into(),
        found: first.found(),
        cost: first.terms.map(|t| t.total),
        elapsed: first.elapsed,
    }];
    let Some(mut route) = first.route else {
        return Ok(Flight {
            cells: vec![rules.start],
            track: vec![(rules.grid.centre(rules.start), 0.0)],
            replans,
            min_separation: None,
            weather_conflict: false,
            arrived: false,
            distance_nmi: 0.0,
        });
    };
    for u in &s.updates {
        let arrival = *route.times.last().expect("a route has a node");
        if u.at_s >= arrival {
            break;
        }
        let mut e = epochs.last().expect("one epoch at least").clone();
        e.from_s = u.at_s;
        if let Some(w) = &u.weather {
            e.weather = w.clone();
        }
        if let Some(t) = &u.traffic {
            e.traffic = t.clone();
        }
        epochs.push(e.clone());
        // The node the airplane reaches next (or is at).
        let i = route.times.partition_point(|&t| t < u.at_s);
        if i + 1 >= route.cells.len() {
            break;
        }
        let mut r = Rules::with_forecast(s, &e.weather, &e.traffic, s.search.neighborhood);
        r.start = route.cells[i];
        r.t0 = route.times[i];
        if i > 0 {
            let d = r.grid.centre(route.cells[i]) - r.grid.centre(route.cells[i - 1]);
            r.initial_heading_deg = Some(heading_deg(d));
        }
        let p = plan_with(&mut search, r)?;
        replans.push(Replan {
            at_s: u.at_s,
            from_s: route.times[i],
            reason: describe(u),
            found: p.found(),
            cost: p.terms.map(|t| t.total),
            elapsed: p.elapsed,
        });
        if let Some(new) = p.route {
            route.cells.truncate(i);
            route.times.truncate(i);
            route.cells.extend_from_slice(&new.cells);
            route.times.extend_from_slice(&new.times);
        }
    }
    let grid = rules.grid;
    let track: Vec<(Vec2, f64)> = route
        .cells
        .iter()
        .zip(&route.times)
        .map(|(&c, &t)| (grid.centre(c), t))
        .collect();
    let (min_separation, weather_conflict) = judge(&track, &epochs);
    let distance_nmi = track.windows(2).map(|w| (w[1].0 - w[0].0).norm()).sum();
    Ok(Flight {
        cells: route.cells,
        track,
        replans,
        min_separation,
        weather_conflict,
        arrived: true,
        distance_nmi,
    })
}

/// Measures a flown track against the forecast in force at each moment.
fn judge(track: &[(Vec2, f64)], epochs: &[Epoch]) -> (Option<Separation>, bool) {
    let mut best: Option<Separation> = None;
    let mut conflict = false;
    for w in track.windows(2) {
        let ((a, ta), (b, tb)) = (w[0], w[1]);
        let at = |t: f64| a + (b - a) * ((t - ta) / (tb - ta));
        for (k, e) in epochs.iter().enumerate() {
            let end = epochs.get(k + 1).map_or(f64::INFINITY, |n| n.from_s);
            let lo = ta.max(e.from_s);
            let hi = tb.min(end);
            if lo > hi {
                continue;
            }
            let (pa, pb) = (at(lo), at(hi));
            for x in &e.traffic {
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
            conflict |= e
                .weather
                .iter()
                .any(|x| x.clearance(pa, lo, pb, hi) <= TOUCH_EPS);
        }
    }
    (best, conflict)
}
