//! The shipped scenarios: each plans (or, for `no_route`, explains why not),
//! and each shows the rule it was made for binding: the route with the limit
//! differs from, and costs more than, the route without it.

use skyroute_core::plan::{Plan, plan};
use skyroute_core::relax::{RelaxOptions, relaxations};
use skyroute_core::rules::Rules;
use skyroute_core::scenario::Scenario;
use skyroute_core::search::SearchOptions;
use skyroute_core::simulation::fly;
use std::path::Path;

fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn plan_of(s: &Scenario) -> Plan {
    plan(&Rules::for_scenario(s).unwrap(), SearchOptions::default()).expect("search set-up")
}

fn cost(p: &Plan) -> f64 {
    p.terms().copied().expect("a route").total
}

/// The largest turn at any waypoint of a plan's route, initial heading included.
fn max_turn(s: &Scenario, p: &Plan) -> f64 {
    use skyroute_core::model::geometry::{angle_between_deg, heading_vec};
    let cells = &p.route().unwrap().cells;
    let mut dirs: Vec<_> = s
        .aircraft
        .initial_heading_deg
        .map(heading_vec)
        .into_iter()
        .collect();
    dirs.extend(
        cells
            .windows(2)
            .map(|w| s.grid.centre(w[1]) - s.grid.centre(w[0])),
    );
    dirs.windows(2)
        .map(|d| angle_between_deg(d[0], d[1]))
        .fold(0.0, f64::max)
}

#[test]
fn case1_plans_and_keeps_separation_from_sia318() {
    let s = load("case1.toml");
    assert_eq!(
        s,
        Scenario::from_toml("embedded", skyroute_core::scenario::CASE1_TOML).unwrap()
    );
    let p = plan_of(&s);
    let sep = p.min_separation().expect("case 1 has traffic");
    assert_eq!(sep.callsign, "SIA318");
    assert!(sep.distance_nmi >= 5.0, "{sep:?}");
    // Without the separation limit the route is cheaper: the traffic binds.
    let mut free = s.clone();
    free.limits.separation_nmi = 0.0;
    assert!(cost(&plan_of(&free)) < cost(&p) - 1e-6);
}

#[test]
fn case2_plans_around_weather_and_prohibited_areas() {
    let s = load("case2.toml");
    assert!(s.traffic.is_empty());
    let p = plan_of(&s);
    let route = p.route().expect("case 2 has a route");
    let (c0, r0) = s.grid.col_row(route.cells[0]);
    let (c1, r1) = s.grid.col_row(*route.cells.last().unwrap());
    assert_eq!((c0, r0), (0, 29), "starts top left");
    assert_eq!((c1, r1), (29, 0), "ends lower right");
    // The obstacles lie across the direct line: the route is longer than it.
    let direct =
        (s.grid.centre(route.cells[0]) - s.grid.centre(*route.cells.last().unwrap())).norm();
    assert!(p.terms().copied().unwrap().distance_nmi > direct + 1.0);
}

#[test]
fn tight_amax_binds() {
    let s = load("tight_amax.toml");
    let p = plan_of(&s);
    assert!(max_turn(&s, &p) <= 30.0 + 1e-9);
    let mut free = s.clone();
    free.limits.amax_deg = 180.0;
    let q = plan_of(&free);
    assert!(
        max_turn(&free, &q) > 30.0,
        "without the limit it turns sharply"
    );
    assert!(cost(&q) < cost(&p) - 1e-6);
}

#[test]
fn tight_dmax_binds() {
    let s = load("tight_dmax.toml");
    let rules = Rules::for_scenario(&s).unwrap();
    let max_dev = |p: &Plan| {
        p.route()
            .unwrap()
            .cells
            .iter()
            .map(|&c| rules.deviation(c))
            .fold(0.0, f64::max)
    };
    let p = plan_of(&s);
    assert!(max_dev(&p) <= 10.0 + 1e-9);
    let mut free = s.clone();
    free.limits.dmax_nmi = None;
    let q = plan_of(&free);
    assert!(max_dev(&q) > 10.0);
    assert!(cost(&q) < cost(&p) - 1e-6);
}

#[test]
fn crossing_intruder_binds_between_waypoints() {
    let s = load("crossing.toml");
    let p = plan_of(&s);
    assert!(p.min_separation().unwrap().distance_nmi >= 5.0);
    let mut free = s.clone();
    free.limits.separation_nmi = 0.0;
    let q = plan_of(&free);
    // The straight route would meet DLH401.
    assert!(q.min_separation().unwrap().distance_nmi < 1.0);
    assert!(cost(&q) < cost(&p) - 1e-6);
}

#[test]
fn no_route_says_why_and_what_would_help() {
    let s = load("no_route.toml");
    let rules = Rules::for_scenario(&s).unwrap();
    let p = plan(&rules, SearchOptions::default()).unwrap();
    assert!(!p.found());
    assert!(p.stats.rejected_by(skyroute_core::rules::Rule::Dmax) > 0);
    let r = relaxations(&rules, RelaxOptions::default()).unwrap();
    let d = r
        .dmax_nmi
        .expect("a looser Dmax helps")
        .expect("a finite one");
    assert!(d > 4.0);
    // That relaxation really gives a route, and a hair less does not.
    let mut looser = s.clone();
    looser.limits.dmax_nmi = Some(d);
    assert!(plan_of(&looser).found());
    looser.limits.dmax_nmi = Some(d - 0.01);
    assert!(!plan_of(&looser).found());
    assert_eq!(r.amax_deg, None, "turning more does not get past the area");
}

#[test]
fn fly_replans_on_the_update_and_keeps_separation() {
    let s = load("update.toml");
    let f = fly(&s, SearchOptions::default()).unwrap();
    assert!(f.arrived);
    assert_eq!(f.replans.len(), 2, "{:?}", f.replans);
    let r = &f.replans[1];
    assert!(r.found && r.at_s == 120.0 && r.from_s >= 120.0);
    // The initial route was straight through where Cb 2 builds; the flown
    // track is not, and touches no weather in force.
    let initial = plan_of(&s);
    assert_ne!(initial.into_route().unwrap().cells, f.cells);
    assert!(f.conflicts.is_empty(), "{:?}", f.conflicts);
    assert_eq!(f.status(), skyroute_core::FlightStatus::Arrived);
    let sep = f
        .min_separation
        .as_ref()
        .expect("AFR22 comes in the update");
    assert!(sep.distance_nmi >= s.limits.separation_nmi, "{sep:?}");
    // Up to the replan the track is the initial route.
    assert!(
        f.track
            .iter()
            .take_while(|w| w.1 <= 120.0)
            .all(|w| w.0.y == 31.0)
    );
}

#[test]
fn every_shipped_scenario_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_some_and(|x| x == "toml") {
            Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 7);
}

/// No other aircraft of a shipped scenario flies through a prohibited area
/// (in its first hour): as a controller would have it.
#[test]
fn no_shipped_traffic_flies_through_a_prohibited_area() {
    use skyroute_core::model::airspace::AreaKind;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let s = Scenario::load(&path).unwrap();
        let mut lists = vec![s.traffic.clone()];
        lists.extend(s.updates.iter().filter_map(|u| u.traffic.clone()));
        for x in lists.iter().flatten() {
            // Sampled each second: the aircraft moves under 0.2 nmi a step.
            for t in 0..3600 {
                let Some(p) = x.position_at(t as f64) else {
                    continue;
                };
                for a in s
                    .restricted
                    .iter()
                    .filter(|a| a.kind == AreaKind::Prohibited)
                {
                    assert!(
                        a.shape.point_distance(p) > 0.0,
                        "{}: {} is in {} at t = {t} s",
                        path.display(),
                        x.callsign,
                        a.name
                    );
                }
            }
        }
    }
}
