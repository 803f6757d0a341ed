//! One-shot planning (the stepper run to the end), the figures of a route,
//! and, when there is no route, why: the moves each rule rejected (the
//! changes that would give a route are [`crate::relax`]).

use crate::error::Error;
use crate::rules::{Rule, Rules, Terms};
use crate::search::{Route, Search, SearchOptions, Stats};
use std::time::{Duration, Instant};

/// The closest another aircraft came.
#[derive(Clone, Debug, PartialEq)]
pub struct Separation {
    /// The smallest distance between the airplane and the aircraft, nmi.
    pub distance_nmi: f64,
    /// When it occurred, seconds (the scenario's clock: t = 0 at the start
    /// gate).
    pub time_s: f64,
    /// The aircraft's callsign.
    pub callsign: String,
}

/// The outcome of one plan: a route or none, with what the search counted.
#[derive(Clone, Debug)]
pub struct Plan {
    /// A route and its figures, or why there is none.
    pub outcome: PlanOutcome,
    /// The counts of the search: expansions, pushes, moves rejected by rule.
    pub stats: Stats,
    /// Cells the reverse search behind H closed for this plan
    /// ([`Search::reverse_expanded`]).
    pub h_expanded: u64,
    /// Wall-clock time of the planning (in [`plan_with`], the reset and the
    /// search).
    pub elapsed: Duration,
}

/// A route found, or none.
#[derive(Clone, Debug)]
pub enum PlanOutcome {
    /// The least-cost route under the rules.
    Found(FoundRoute),
    /// No route obeys the rules.
    NoRoute(NoRoute),
}

/// A route found and its figures.
#[derive(Clone, Debug)]
pub struct FoundRoute {
    /// The route: its cells and the times it reaches them.
    pub route: Route,
    /// Its cost terms, G, A and D.
    pub terms: Terms,
    /// The closest approach of any traffic along it; `None` when no
    /// aircraft is in the airspace while it is flown.
    pub min_separation: Option<Separation>,
}

/// Why there is no route: the rules that rejected moves, with how many,
/// most first (the smallest change that would give a route is
/// [`crate::relax::relaxations`], a search of its own).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NoRoute {
    /// The rules that rejected moves and how many, most first.
    pub rejected: Vec<(Rule, u64)>,
}

impl Plan {
    /// The plan a search that has ended holds; `elapsed` is how long it took.
    pub fn of_search(search: &Search, elapsed: Duration) -> Plan {
        let rules = search.rules();
        let stats = *search.stats();
        let outcome = match search.route() {
            Some(route) => PlanOutcome::Found(FoundRoute {
                terms: rules.terms(&route.cells),
                min_separation: min_separation(rules, &route),
                route,
            }),
            None => PlanOutcome::NoRoute(NoRoute {
                rejected: Rule::by_count(&stats.rejected),
            }),
        };
        Plan {
            outcome,
            stats,
            h_expanded: search.reverse_expanded(),
            elapsed,
        }
    }

    /// Whether a route was found.
    pub fn found(&self) -> bool {
        matches!(self.outcome, PlanOutcome::Found(_))
    }

    /// The route found and its figures, if any.
    pub fn found_route(&self) -> Option<&FoundRoute> {
        match &self.outcome {
            PlanOutcome::Found(f) => Some(f),
            PlanOutcome::NoRoute(_) => None,
        }
    }

    /// The route found, if any.
    pub fn route(&self) -> Option<&Route> {
        self.found_route().map(|f| &f.route)
    }

    /// The route found, if any, taken out of the plan.
    pub fn into_route(self) -> Option<Route> {
        match self.outcome {
            PlanOutcome::Found(f) => Some(f.route),
            PlanOutcome::NoRoute(_) => None,
        }
    }

    /// The cost terms of the route found, if any.
    pub fn terms(&self) -> Option<&Terms> {
        self.found_route().map(|f| &f.terms)
    }

    /// The closest approach of any traffic along the route found; `None`
    /// without a route or without traffic while it is flown.
    pub fn min_separation(&self) -> Option<&Separation> {
        self.found_route().and_then(|f| f.min_separation.as_ref())
    }

    /// Flight time of the route, seconds; `None` without a route.
    pub fn flight_time_s(&self) -> Option<f64> {
        self.route()
            .map(|r| r.times.last().copied().unwrap_or(0.0) - r.times[0])
    }
}

/// Plans the query `rules` with a reusable search (its buffers are kept).
/// Fails only when the state space is too large for the search.
pub fn plan_with(search: &mut Search, rules: Rules) -> Result<Plan, Error> {
    let t = Instant::now();
    search.reset(rules)?;
    search.run();
    Ok(Plan::of_search(search, t.elapsed()))
}

/// Plans the query `rules`, searching as `options` say.
/// Fails only when the state space is too large for the search.
pub fn plan(rules: &Rules, options: SearchOptions) -> Result<Plan, Error> {
    let mut search = Search::new(rules.clone(), options)?;
    plan_with(&mut search, rules.clone())
}

/// The closest approach of any of the query's traffic to a route.
/// `None` when no aircraft is in the airspace while the route is flown.
pub fn min_separation(rules: &Rules, route: &Route) -> Option<Separation> {
    let pts = route.waypoints(rules);
    let mut best: Option<Separation> = None;
    let mut consider = |d: f64, t: f64, cs: &str| {
        if best.as_ref().is_none_or(|b| d < b.distance_nmi) {
            best = Some(Separation {
                distance_nmi: d,
                time_s: t,
                callsign: cs.to_string(),
            });
        }
    };
    for x in rules.traffic() {
        if pts.len() == 1 {
            let w = pts.clone().next().expect("one waypoint");
            if let Some(p) = x.position_at(w.t_s) {
                consider((p - w.position).norm(), w.t_s, &x.callsign);
            }
            continue;
        }
        for (a, b) in pts.clone().zip(pts.clone().skip(1)) {
            if let Some((d, t)) = x.closest_approach(a.position, a.t_s, b.position, b.t_s) {
                consider(d, t, &x.callsign);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn plan_of(toml: &str) -> Plan {
        let s = Scenario::from_toml("test", toml).unwrap();
        plan(&Rules::for_scenario(&s).unwrap(), SearchOptions::default()).unwrap()
    }

    #[test]
    fn a_plan_without_a_route_says_which_rules_rejected_moves() {
        let p = plan_of(include_str!("../../scenarios/no_route.toml"));
        let PlanOutcome::NoRoute(why) = &p.outcome else {
            panic!("no_route.toml has no route");
        };
        assert!(!p.found() && p.route().is_none() && p.terms().is_none());
        assert!(!why.rejected.is_empty());
        // Most first, and the counts are the search's.
        assert!(why.rejected.windows(2).all(|w| w[0].1 >= w[1].1));
        for (rule, n) in &why.rejected {
            assert_eq!(*n, p.stats.rejected_by(*rule));
        }
        let total: u64 = why.rejected.iter().map(|x| x.1).sum();
        assert_eq!(total, p.stats.rejected.iter().sum::<u64>());
    }

    #[test]
    fn a_plan_with_a_route_holds_its_terms_and_closest_approach() {
        let rules = Rules::for_scenario(
            &Scenario::from_toml("case1", crate::scenario::CASE1_TOML).unwrap(),
        )
        .unwrap();
        let p = plan(&rules, SearchOptions::default()).unwrap();
        let PlanOutcome::Found(found) = &p.outcome else {
            panic!("case 1 has a route");
        };
        assert_eq!(found.terms, rules.terms(&found.route.cells));
        assert_eq!(p.route(), Some(&found.route));
        let sep = found.min_separation.as_ref().expect("case 1 has traffic");
        assert_eq!(sep.callsign, "SIA318");
    }
}
