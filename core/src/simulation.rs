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

use crate::conflicts::{Conflict, InForce, closest, conflicts};
use crate::error::Error;
use crate::model::airspace::{CellId, Traffic, Weather};
use crate::model::geometry::{Vec2, heading_deg};
use crate::plan::{Separation, plan_with};
use crate::rules::{CompiledAirspace, Rules};
use crate::scenario::{Scenario, Update};
use crate::search::{Search, SearchOptions};
use std::time::Duration;

/// One planning event of a flight.
#[derive(Clone, Debug, PartialEq)]
pub struct Replan {
    /// When the forecast that caused it became known, seconds.
    pub at_s: f64,
    /// The time of the node the new route starts from.
    pub from_s: f64,
    /// What caused it, for reports (the initial plan, or which update).
    pub reason: String,
    /// Whether a route was found; if not, the flight keeps the route it had.
    pub found: bool,
    /// The cost G + A + D of the route found, from the node at `from_s` to
    /// the end gate; `None` when none was.
    pub cost: Option<f64>,
    /// Wall-clock time of the planning.
    pub elapsed: Duration,
}

/// A flight from the start gate to the end gate.
#[derive(Clone, Debug, PartialEq)]
pub struct Flight {
    /// The flown cells and, with them, positions and times.
    pub cells: Vec<CellId>,
    /// The cells' centres, nmi, with the times they are reached, seconds.
    pub track: Vec<(Vec2, f64)>,
    /// Every planning event, the initial plan first.
    pub replans: Vec<Replan>,
    /// The closest any aircraft came, measured against the traffic in force
    /// at each moment (the forecast, then each update from its time on).
    pub min_separation: Option<Separation>,
    /// Every rule the flown track broke, measured against the world in
    /// force at each instant ([`crate::conflicts`]): losses of separation,
    /// weather and static areas entered. In order of beginning.
    pub conflicts: Vec<Conflict>,
    /// Whether the initial plan found a route, so that the airplane flies to
    /// the end gate (true even before [`Simulator::advance`] has reached the
    /// arrival); false leaves it at the start gate.
    pub arrived: bool,
    /// The times of the forecast updates that came at or after the
    /// arrival (or with no route to fly): not applied.
    pub late_updates: Vec<f64>,
    /// The length of the track, nmi.
    pub distance_nmi: f64,
}

/// How a flight ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlightStatus {
    /// At the end gate, with no rule broken on the way.
    Arrived,
    /// At the end gate, but the track broke a rule ([`Flight::conflicts`]).
    ArrivedWithConflicts,
    /// No route at t = 0: the airplane did not leave the start gate.
    NoRoute,
}

impl FlightStatus {
    /// `"arrived"`, `"arrived_with_conflicts"` or `"no_path"`, as the JSON
    /// report has it.
    pub fn as_str(self) -> &'static str {
        match self {
            FlightStatus::Arrived => "arrived",
            FlightStatus::ArrivedWithConflicts => "arrived_with_conflicts",
            FlightStatus::NoRoute => "no_path",
        }
    }

    /// Whether the flight arrived and broke no rule.
    pub fn is_clean(self) -> bool {
        self == FlightStatus::Arrived
    }
}

impl Flight {
    /// How the flight ended (or is going, before the arrival).
    pub fn status(&self) -> FlightStatus {
        match (self.arrived, self.conflicts.is_empty()) {
            (false, _) => FlightStatus::NoRoute,
            (true, true) => FlightStatus::Arrived,
            (true, false) => FlightStatus::ArrivedWithConflicts,
        }
    }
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

/// A flight in progress: the route it is on, the forecast in force, and the
/// replans so far. [`Simulator::advance`] moves simulated time on, replanning
/// at each update whose time comes; [`fly`] is that run to the end.
pub struct Simulator {
    scenario: Scenario,
    search: Search,
    epochs: Vec<Epoch>,
    next_update: usize,
    /// The route being flown: cells and the times it reaches them.
    cells: Vec<CellId>,
    times: Vec<f64>,
    replans: Vec<Replan>,
    now: f64,
    found: bool,
}

impl Simulator {
    /// Plans the scenario (with its limits as they are) at t = 0.
    /// Fails only when the state space is too large for the search.
    pub fn new(s: &Scenario, options: SearchOptions) -> Result<Simulator, Error> {
        let rules = Rules::for_scenario(s)?;
        let mut search = Search::new(rules.clone(), options)?;
        let first = plan_with(&mut search, rules.clone())?;
        let replans = vec![Replan {
            at_s: 0.0,
            from_s: 0.0,
            reason: "initial plan with the forecast at t = 0".into(),
            found: first.found(),
            cost: first.terms().copied().map(|t| t.total),
            elapsed: first.elapsed,
        }];
        let found = first.found();
        let (cells, times) = match first.into_route() {
            Some(r) => (r.cells, r.times),
            None => (vec![rules.start], vec![0.0]),
        };
        Ok(Simulator {
            scenario: s.clone(),
            search,
            epochs: vec![Epoch {
                from_s: 0.0,
                weather: s.weather.clone(),
                traffic: s.traffic.clone(),
            }],
            next_update: 0,
            cells,
            times,
            replans,
            now: 0.0,
            found,
        })
    }

    /// Whether a route was found at t = 0.
    pub fn has_route(&self) -> bool {
        self.found
    }

    /// The simulated time reached, seconds: never past the arrival, and
    /// never going back.
    pub fn now(&self) -> f64 {
        self.now
    }

    /// When the airplane reaches the end gate.
    /// Seconds; 0 when there is no route (the airplane stays at the start).
    pub fn arrival_s(&self) -> f64 {
        *self.times.last().expect("a route has a node")
    }

    /// The route being flown, as it stands.
    pub fn route(&self) -> (&[CellId], &[f64]) {
        (&self.cells, &self.times)
    }

    /// The planning events so far, the initial plan first.
    pub fn replans(&self) -> &[Replan] {
        &self.replans
    }

    /// The weather and traffic in force at the current time.
    pub fn forecast(&self) -> (&[Weather], &[Traffic]) {
        let e = self.epochs.last().expect("one epoch at least");
        (&e.weather, &e.traffic)
    }

    /// The airplane's position and heading (degrees) at time `t` on the
    /// current route.
    /// The heading is the leg's; before the first move it is the scenario's
    /// initial heading, which may be `None`.
    pub fn position_at(&self, t: f64) -> (Vec2, Option<f64>) {
        let g = &self.scenario.grid;
        let i = self.times.partition_point(|&x| x <= t);
        if i == 0 || self.cells.len() == 1 {
            return (
                g.centre(self.cells[0]),
                self.scenario.aircraft.initial_heading_deg,
            );
        }
        if i >= self.cells.len() {
            let n = self.cells.len();
            let d = g.centre(self.cells[n - 1]) - g.centre(self.cells[n - 2]);
            return (g.centre(self.cells[n - 1]), Some(heading_deg(d)));
        }
        let (a, b) = (g.centre(self.cells[i - 1]), g.centre(self.cells[i]));
        let (ta, tb) = (self.times[i - 1], self.times[i]);
        (
            a + (b - a) * ((t - ta) / (tb - ta)),
            Some(heading_deg(b - a)),
        )
    }

    /// Moves simulated time on to `t` (at most to the arrival), replanning at
    /// each update whose time has come. Returns the replans it made.
    ///
    /// `t` in seconds. Nothing is replanned when the initial plan found no
    /// route, nor for an update that comes at or after the arrival. Fails
    /// only when the state space is too large for the search.
    pub fn advance(&mut self, t: f64) -> Result<&[Replan], Error> {
        let before = self.replans.len();
        while self.found {
            let Some(u) = self.scenario.updates.get(self.next_update) else {
                break;
            };
            if u.at_s > t || u.at_s >= self.arrival_s() {
                break;
            }
            let u = u.clone();
            self.next_update += 1;
            self.apply(&u)?;
        }
        self.now = t.min(self.arrival_s()).max(self.now);
        Ok(&self.replans[before..])
    }

    fn apply(&mut self, u: &Update) -> Result<(), Error> {
        let mut e = self.epochs.last().expect("one epoch at least").clone();
        e.from_s = u.at_s;
        if let Some(w) = &u.weather {
            e.weather = w.clone();
        }
        if let Some(t) = &u.traffic {
            e.traffic = t.clone();
        }
        self.epochs.push(e.clone());
        // The node the airplane reaches next (or is at).
        let i = self.times.partition_point(|&t| t < u.at_s);
        if i + 1 >= self.cells.len() {
            return Ok(());
        }
        // The world in force: the scenario with the forecast replaced.
        let world = Scenario {
            weather: e.weather.clone(),
            traffic: e.traffic.clone(),
            ..self.scenario.clone()
        };
        let airspace = CompiledAirspace::reuse_or_compile(self.search.rules().airspace(), &world)?;
        let mut r = Rules::on(airspace, &world)?;
        r.start = self.cells[i];
        r.t0 = self.times[i];
        if i > 0 {
            let d = r.grid().centre(self.cells[i]) - r.grid().centre(self.cells[i - 1]);
            r.initial_heading_deg = Some(heading_deg(d));
        }
        let p = plan_with(&mut self.search, r)?;
        self.replans.push(Replan {
            at_s: u.at_s,
            from_s: self.times[i],
            reason: describe(u),
            found: p.found(),
            cost: p.terms().copied().map(|t| t.total),
            elapsed: p.elapsed,
        });
        if let Some(new) = p.into_route() {
            self.cells.truncate(i);
            self.times.truncate(i);
            self.cells.extend_from_slice(&new.cells);
            self.times.extend_from_slice(&new.times);
        }
        Ok(())
    }

    /// The flight as flown so far (to the arrival, after `advance(inf)`).
    pub fn flight(&self) -> Flight {
        let grid = self.scenario.grid;
        let track: Vec<(Vec2, f64)> = self
            .cells
            .iter()
            .zip(&self.times)
            .map(|(&c, &t)| (grid.centre(c), t))
            .collect();
        let in_force: Vec<InForce<'_>> = self
            .epochs
            .iter()
            .map(|e| InForce {
                from_s: e.from_s,
                weather: &e.weather,
                traffic: &e.traffic,
            })
            .collect();
        let min_separation = closest(&track, &in_force);
        let conflicts = conflicts(
            &track,
            &self.scenario.restricted,
            &in_force,
            self.scenario.limits.separation_nmi,
        );
        let late_updates = if self.now >= self.arrival_s() || !self.found {
            self.scenario.updates[self.next_update..]
                .iter()
                .map(|u| u.at_s)
                .collect()
        } else {
            Vec::new()
        };
        // + 0.0: an empty sum of f64 is -0.0, which prints as "-0.00".
        let distance_nmi = track
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).norm())
            .sum::<f64>()
            + 0.0;
        Flight {
            cells: self.cells.clone(),
            track,
            replans: self.replans.clone(),
            min_separation,
            conflicts,
            arrived: self.found,
            late_updates,
            distance_nmi,
        }
    }
}

/// Flies the scenario: plans at t = 0, then replans at each update.
/// Fails only when the state space is too large for the search.
pub fn fly(s: &Scenario, options: SearchOptions) -> Result<Flight, Error> {
    let mut sim = Simulator::new(s, options)?;
    sim.advance(f64::INFINITY)?;
    Ok(sim.flight())
}
