//! Property tests of the planner against an independent rule checker and
//! brute-force reference searches (see `support`).
//!
//! - Every route the planner returns passes the checker, and the checker's
//!   own cost equals the planner's terms (and the route's cost).
//! - Static scenarios: the planner's cost is the exact optimum found by an
//!   exhaustive Bellman-Ford relaxation; it finds a route iff one exists.
//! - Dynamic scenarios (traffic, moving weather): the planner's cost equals
//!   a naive Dijkstra's over the same (cell, heading, slot) state space with
//!   the same "cheapest label per state" rule.
//! - A* and Dijkstra mode give the same cost.
//! - Every move the planner considers while stepping is judged alike by the
//!   checker (rejected for the same rule, or allowed).
//!
//! Two planner bugs found this way (no separation check for a route of no
//! moves; one-point tracks ignored) are fixed, and pinned by plain tests;
//! so is one of the reference's (it flew exact move lengths, not the
//! planner's, and put arrivals on a slot's edge in the slot before).

use crate::support::brute::{Slots, bellman_ford, naive_dijkstra};
use crate::support::checker::{Broken, Checker};
use crate::support::proptest_config;
use crate::support::scengen::{Spec, dynamic_spec, static_spec};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use skyroute_core::model::airspace::CellId;
use skyroute_core::plan::{Plan, plan};
use skyroute_core::rules::{Rule, Rules};
use skyroute_core::scenario::Scenario;
use skyroute_core::search::{Heuristic, SearchOptions};
use skyroute_core::search::{Outcome, Search, Step};

const COST_TOL: f64 = 1e-6;

fn load(spec: &Spec) -> Option<(String, Scenario)> {
    let text = spec.to_toml();
    let s = Scenario::from_toml("prop", &text).ok()?;
    Some((text, s))
}

fn run(s: &Scenario, heuristic: Heuristic) -> Plan {
    let options = SearchOptions {
        heuristic,
        ..SearchOptions::default()
    };
    plan(&Rules::for_scenario(s).unwrap(), options).expect("small state space")
}

/// The route of a plan, if any, passes the checker, and the figures agree.
fn assert_route_valid(ck: &Checker, p: &Plan, text: &str, mode: &str) -> Result<(), TestCaseError> {
    let Some(route) = p.route() else {
        prop_assert!(
            p.terms().copied().is_none(),
            "{mode}: terms without a route"
        );
        return Ok(());
    };
    let terms = p.terms().copied().expect("a route has terms");
    let c = ck.check_route(&route.cells);
    prop_assert!(
        c.ok(),
        "{mode}: the planner's route {:?} breaks rules:\n{}\nscenario:\n{text}",
        route.cells,
        c.violations
            .iter()
            .map(|v| format!("  {v}"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    prop_assert!(
        (c.cost - terms.total).abs() <= COST_TOL,
        "{mode}: checker cost {} != planner terms.total {} for {:?}\nscenario:\n{text}",
        c.cost,
        terms.total,
        route.cells
    );
    prop_assert!(
        (route.cost - terms.total).abs() <= COST_TOL,
        "{mode}: route.cost {} != terms.total {}\nscenario:\n{text}",
        route.cost,
        terms.total
    );
    prop_assert!((c.distance_nmi - terms.distance_nmi).abs() <= COST_TOL);
    prop_assert!(
        (c.turn_deg - terms.turn_deg).abs() <= COST_TOL,
        "{mode}: checker turns {} deg != planner {} deg\nscenario:\n{text}",
        c.turn_deg,
        terms.turn_deg
    );
    prop_assert!((c.deviation - terms.deviation).abs() <= COST_TOL);
    prop_assert_eq!(route.times.len(), route.cells.len());
    for (i, (a, b)) in route.times.iter().zip(&c.times).enumerate() {
        prop_assert!(
            (a - b).abs() <= 1e-6,
            "{mode}: node {i} reached at {a} s by the planner, {b} s by the checker"
        );
    }
    Ok(())
}

fn costs_equal(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(x), Some(y)) => (x - y).abs() <= COST_TOL,
        _ => false,
    }
}

fn cost_of(p: &Plan) -> Option<f64> {
    p.route().map(|r| r.cost)
}

fn cells_of(p: &Plan) -> Option<&[CellId]> {
    p.route().map(|r| r.cells.as_slice())
}

proptest! {
    #![proptest_config(proptest_config(256, 8192))]

    /// Static scenarios: every route found (A* and Dijkstra mode) passes
    /// the checker with the same cost figures.
    #[test]
    fn static_routes_pass_the_checker(spec in static_spec()) {
        let Some((text, s)) = load(&spec) else { return Err(TestCaseError::reject("does not load")) };
        let ck = Checker::new(&s);
        assert_route_valid(&ck, &run(&s, Heuristic::Best), &text, "A*")?;
        assert_route_valid(&ck, &run(&s, Heuristic::Dijkstra), &text, "Dijkstra")?;
    }

    /// Static scenarios: the planner's cost is the exhaustive optimum, and it
    /// finds a route iff there is one; A* and Dijkstra mode agree.
    #[test]
    fn static_cost_is_the_bellman_ford_optimum(spec in static_spec()) {
        let Some((text, s)) = load(&spec) else { return Err(TestCaseError::reject("does not load")) };
        let ck = Checker::new(&s);
        let best = bellman_ford(&ck);
        let astar = run(&s, Heuristic::Best);
        let dijkstra = run(&s, Heuristic::Dijkstra);
        prop_assert!(
            costs_equal(cost_of(&astar), best),
            "A* cost {:?} (route {:?}) != Bellman-Ford optimum {:?}\nscenario:\n{text}",
            cost_of(&astar), cells_of(&astar), best
        );
        prop_assert!(
            costs_equal(cost_of(&dijkstra), cost_of(&astar)),
            "Dijkstra-mode cost {:?} != A* cost {:?}\nscenario:\n{text}",
            cost_of(&dijkstra), cost_of(&astar)
        );
    }
}

proptest! {
    #![proptest_config(proptest_config(160, 8192))]

    /// Dynamic scenarios: every route found passes the checker (continuous
    /// separation, weather where it is when flown) with the same figures.
    #[test]
    fn dynamic_routes_pass_the_checker(spec in dynamic_spec()) {
        let Some((text, s)) = load(&spec) else { return Err(TestCaseError::reject("does not load")) };
        let ck = Checker::new(&s);
        prop_assert!(ck.timed());
        assert_route_valid(&ck, &run(&s, Heuristic::Best), &text, "A*")?;
        assert_route_valid(&ck, &run(&s, Heuristic::Dijkstra), &text, "Dijkstra")?;
    }

    /// Dynamic scenarios: the planner's cost equals a naive Dijkstra's over
    /// the documented state space; A* and Dijkstra mode agree.
    #[test]
    fn dynamic_cost_matches_naive_dijkstra(spec in dynamic_spec()) {
        let Some((text, s)) = load(&spec) else { return Err(TestCaseError::reject("does not load")) };
        let ck = Checker::new(&s);
        let slots = Slots {
            step_s: s.search.time_step_s,
            slots: s.search.time_slots as usize,
            quantum_nmi: Rules::for_scenario(&s).unwrap().table().quantum_nmi(),
        };
        let reference = naive_dijkstra(&ck, slots);
        let ref_cost = reference.as_ref().map(|r| r.cost);
        if let Some(r) = &reference {
            // The reference's own route is a valid route of that cost.
            let c = ck.check_route(&r.cells);
            prop_assert!(c.ok(), "reference route breaks rules: {:?}", c.violations);
            prop_assert!((c.cost - r.cost).abs() <= COST_TOL);
        }
        let astar = run(&s, Heuristic::Best);
        let dijkstra = run(&s, Heuristic::Dijkstra);
        prop_assert!(
            costs_equal(cost_of(&dijkstra), ref_cost),
            "Dijkstra-mode cost {:?} (route {:?}) != naive Dijkstra {:?} (route {:?})\nscenario:\n{text}",
            cost_of(&dijkstra), cells_of(&dijkstra), ref_cost, reference.as_ref().map(|r| &r.cells)
        );
        prop_assert!(
            costs_equal(cost_of(&astar), ref_cost),
            "A* cost {:?} (route {:?}) != naive Dijkstra {:?} (route {:?})\nscenario:\n{text}",
            cost_of(&astar), cells_of(&astar), ref_cost, reference.as_ref().map(|r| &r.cells)
        );
    }
}

/// The checker's rule for each of the planner's.
fn broken_of(rule: Rule) -> Broken {
    match rule {
        Rule::Amax => Broken::Amax,
        Rule::Dmax => Broken::Dmax,
        Rule::Restricted => Broken::Restricted,
        Rule::Weather => Broken::Weather,
        Rule::Separation => Broken::Separation,
    }
}

/// Steps the A* search and judges every move it considers with the
/// checker: a move it rejects breaks that rule (and no rule the planner
/// checks before it), a move it accepts breaks none.
fn assert_move_verdicts(s: &Scenario, text: &str) -> Result<(), TestCaseError> {
    let ck = Checker::new(s);
    let rules = Rules::for_scenario(s).unwrap();
    let dirs: Vec<(i32, i32)> = rules.moves().moves.iter().map(|m| (m.dx, m.dy)).collect();
    let mut search = Search::new(rules, SearchOptions::default()).expect("small state space");
    let mut steps = 0;
    while let Step::Expanded(e) = search.step() {
        steps += 1;
        prop_assert!(steps <= 1_000_000);
        let e = e.clone();
        let (_, heading, _) = search.decode(e.state);
        let incoming = heading.map(|h| dirs[h]);
        let a = ck.centre(e.cell);
        for succ in &e.successors {
            let d = dirs[succ.dir as usize];
            let facts = ck.static_facts(e.cell, d).expect("a target in the grid");
            prop_assert_eq!(facts.to, succ.to);
            let mut broken: Vec<Broken> = facts.broken.iter().map(|b| b.0).collect();
            if !ck.turn_ok(ck.turn(incoming, d)) {
                broken.push(Broken::Amax);
            }
            if ck.timed() {
                let t2 = e.t + facts.len / ck.speed_nmi_s;
                broken.extend(
                    ck.timed_broken(a, e.t, ck.centre(facts.to), t2)
                        .iter()
                        .map(|b| b.0),
                );
            }
            broken.sort();
            match succ.outcome {
                Outcome::Rejected(rule) => {
                    let r = broken_of(rule);
                    prop_assert!(
                        broken.first() == Some(&r),
                        "the planner rejects move {d:?} from cell {} at t = {} (incoming {incoming:?}) for {rule:?}; the checker finds {broken:?}\nscenario:\n{text}",
                        e.cell,
                        e.t
                    );
                }
                _ => prop_assert!(
                    broken.is_empty(),
                    "the planner allows move {d:?} from cell {} at t = {} (incoming {incoming:?}); the checker finds {broken:?}\nscenario:\n{text}",
                    e.cell,
                    e.t
                ),
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(proptest_config(96, 4096))]

    /// Every move the planner considers, in static and dynamic scenarios, is
    /// judged the same way by the checker (which rule, or none).
    #[test]
    fn planner_move_verdicts_match_the_checker(spec in prop_oneof![static_spec(), dynamic_spec()]) {
        let Some((text, s)) = load(&spec) else { return Err(TestCaseError::reject("does not load")) };
        assert_move_verdicts(&s, &text)?;
    }
}

// ---------------------------------------------------------------------------
// The checker catches what it should.

/// A scenario from a few lines of TOML under a common header.
/// A case proptest found: arrivals that fall exactly on a slot's edge (a
/// slot is half a cell's flight here) land in the planner's slot only if
/// the reference flies the planner's rounded-up move lengths; with exact
/// lengths it put one in the slot before, kept a cheaper label there, and
/// missed the planner's route (29.73 against 27.81). Pins `Slots::flown`.
#[test]
fn the_reference_flies_the_planners_move_lengths_at_slot_edges() {
    let s = scenario(
        r#"[grid]
cols = 7
rows = 7
cell_nmi = 1.0
map = """
#######
#######
#######
##.#..#
##.....
##.....
#####..
"""
[aircraft]
start = [5.5, 0.5]
goal = [2.5, 3.5]
speed_kt = 299.86641293420917
[limits]
amax_deg = 135.0
dmax_nmi = 1.5
separation_nmi = 1.239045984514765
[cost]
turn_weight = 0.05
deviation_weight = 0.0
[search]
neighborhood = 16
time_slots = 8
[[weather]]
circle = { center = [3.2919385842253646, 2.0249026560458914], radius_nmi = 1.1876838458363275 }
velocity_kt = [0.0, 82.0036781242647]
[[traffic]]
position = [4.33528974193028, 1.9279562137009258]
velocity_kt = [0.0, -216.80381807538544]"#,
    );
    let ck = Checker::new(&s);
    let rules = Rules::for_scenario(&s).unwrap();
    let slots = Slots {
        step_s: s.search.time_step_s,
        slots: s.search.time_slots as usize,
        quantum_nmi: rules.table().quantum_nmi(),
    };
    let reference = naive_dijkstra(&ck, slots).expect("a route");
    let planned = plan(&rules, SearchOptions::default())
        .expect("fits")
        .into_route()
        .expect("a route");
    assert!(
        (reference.cost - planned.cost).abs() <= COST_TOL,
        "reference {} {:?} vs planner {} {:?}",
        reference.cost,
        reference.cells,
        planned.cost,
        planned.cells
    );
    assert!(ck.check_route(&planned.cells).ok());
}

fn scenario(extra: &str) -> Scenario {
    let text = format!("name = \"hand\"\n{extra}");
    Scenario::from_toml("hand", &text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn ids(s: &Scenario, cr: &[(u32, u32)]) -> Vec<CellId> {
    cr.iter().map(|&(c, r)| s.grid.id(c, r)).collect()
}

const GRID3: &str = "[grid]\ncols = 3\nrows = 3\ncell_nmi = 1.0\n";

#[test]
fn checker_catches_a_cut_corner_of_a_restricted_cell() {
    for area in [
        "cells = [[1, 0]]",
        "rect = { min = [1.0, 0.0], max = [2.0, 1.0] }",
        "polygon = [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]",
    ] {
        let s = scenario(&format!(
            "{GRID3}[aircraft]\nstart = [0.5, 0.5]\ngoal = [1.5, 1.5]\nspeed_kt = 450.0\n\
             [limits]\namax_deg = 180.0\n[search]\nneighborhood = 8\n\
             [[restricted]]\n{area}\n"
        ));
        let ck = Checker::new(&s);
        // The diagonal passes through the corner (1, 1) of cell (1, 0).
        let c = ck.check_route(&ids(&s, &[(0, 0), (1, 1)]));
        assert!(
            c.has(Broken::Restricted, Some(0)),
            "{area}: {:?}",
            c.violations
        );
        assert_eq!(c.rules(), vec![Broken::Restricted], "{area}");
        // Round the corner instead.
        let c = ck.check_route(&ids(&s, &[(0, 0), (0, 1), (1, 1)]));
        assert!(c.ok(), "{area}: {:?}", c.violations);
        // The planner agrees: it goes round (cost 2 + deviation terms).
        let p = run(&s, Heuristic::Best);
        let r = p.into_route().expect("a route round the corner");
        assert_eq!(r.cells.len(), 3, "{area}");
        assert!(ck.check_route(&r.cells).ok());
    }
    // A segment that only touches a circle tangentially touches it.
    let s = scenario(&format!(
        "{GRID3}[aircraft]\nstart = [0.5, 0.5]\ngoal = [2.5, 0.5]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 180.0\n[search]\nneighborhood = 8\n\
         [[restricted]]\ncircle = {{ center = [1.5, 1.25], radius_nmi = 0.75 }}\n"
    ));
    let ck = Checker::new(&s);
    let c = ck.check_route(&ids(&s, &[(0, 0), (1, 0), (2, 0)]));
    assert!(c.has(Broken::Restricted, Some(0)) && c.has(Broken::Restricted, Some(1)));
}

#[test]
fn checker_catches_a_turn_over_amax() {
    let s = scenario(&format!(
        "{GRID3}[aircraft]\nstart = [0.5, 0.5]\ngoal = [1.5, 1.5]\nspeed_kt = 450.0\n\
         initial_heading_deg = 0.0\n\
         [limits]\namax_deg = 45.0\n[search]\nneighborhood = 8\n"
    ));
    let ck = Checker::new(&s);
    // North (no turn from the initial heading), then east: 90 degrees at node 1.
    let c = ck.check_route(&ids(&s, &[(0, 0), (0, 1), (1, 1)]));
    assert_eq!(c.rules(), vec![Broken::Amax]);
    assert!(c.has(Broken::Amax, Some(1)), "{:?}", c.violations);
    assert!((c.turn_deg - 90.0).abs() < 1e-9);
    // East first: 90 degrees from the initial heading north.
    let c = ck.check_route(&ids(&s, &[(0, 0), (1, 0), (1, 1)]));
    assert!(c.has(Broken::Amax, Some(0)) && c.has(Broken::Amax, Some(1)));
    // The diagonal: 45 degrees, allowed.
    let c = ck.check_route(&ids(&s, &[(0, 0), (1, 1)]));
    assert!(c.ok(), "{:?}", c.violations);
    assert!((c.turn_deg - 45.0).abs() < 1e-9);
    // Cost: 1.414 nmi + 0.01 * 45 deg (default weights) + no deviation.
    assert!((c.cost - (2f64.sqrt() + 0.45)).abs() < 1e-9, "{}", c.cost);
}

#[test]
fn checker_catches_a_node_beyond_dmax() {
    let s = scenario(&format!(
        "{GRID3}[aircraft]\nstart = [0.5, 0.5]\ngoal = [2.5, 0.5]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 180.0\ndmax_nmi = 0.5\n[cost]\nturn_weight = 0.0\n\
         deviation_weight = 0.5\n[search]\nneighborhood = 8\n"
    ));
    let ck = Checker::new(&s);
    // Node (1, 1) is 1 nmi off the reference route y = 0.5.
    let c = ck.check_route(&ids(&s, &[(0, 0), (1, 1), (2, 0)]));
    assert_eq!(c.rules(), vec![Broken::Dmax]);
    assert!(c.has(Broken::Dmax, Some(0)), "{:?}", c.violations);
    // Deviation cost: sqrt 2 * 1.0 for the first move's end, 0 for the second.
    assert!((c.deviation - 2f64.sqrt()).abs() < 1e-12);
    assert!((c.cost - (2.0 * 2f64.sqrt() + 0.5 * 2f64.sqrt())).abs() < 1e-12);
    let c = ck.check_route(&ids(&s, &[(0, 0), (1, 0), (2, 0)]));
    assert!(c.ok());
}

#[test]
fn checker_catches_loss_of_separation_between_nodes() {
    // The plane flies east along y = 1.5 at 0.5 nmi/s, nodes at x = 0.5,
    // 1.5, ... (t = 0, 2, ...). The other aircraft flies north along x = 1
    // at 0.5 nmi/s and is at (1, 1.5) at t = 1 s, exactly where the plane
    // is then: between nodes. At every node it is at least 0.707 nmi away.
    let header = "[grid]\ncols = 5\nrows = 3\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [0.5, 1.5]\ngoal = [4.5, 1.5]\nspeed_kt = 1800.0\n\
         [limits]\namax_deg = 180.0\nseparation_nmi = 0.6\n[search]\nneighborhood = 8\n";
    for traffic in [
        "position = [1.0, 1.0]\nvelocity_kt = [0.0, 1800.0]",
        "track = [[1.0, 0.0, -2.0], [1.0, 2.0, 2.0], [1.0, 9.0, 16.0]]",
    ] {
        let s = scenario(&format!("{header}[[traffic]]\n{traffic}\n"));
        let ck = Checker::new(&s);
        let route = ids(&s, &[(0, 1), (1, 1), (2, 1), (3, 1), (4, 1)]);
        // At the nodes (t = 0, 2, 4, ...) separation holds.
        let x = &s.traffic[0];
        for (k, &cell) in route.iter().enumerate() {
            let other = x.position_at(2.0 * k as f64).expect("exists");
            assert!((s.grid.centre(cell) - other).norm() > 0.7, "node {k}");
        }
        let c = ck.check_route(&route);
        assert_eq!(c.rules(), vec![Broken::Separation], "{traffic}");
        assert!(c.has(Broken::Separation, Some(0)), "{:?}", c.violations);
        assert_eq!(c.violations.len(), 1, "{:?}", c.violations);
    }
    // An aircraft flying alongside, 0.7 nmi off: never closer than the
    // limit, even when the limit is exactly that distance.
    for sep in ["0.6", "0.7"] {
        let h = header.replace("separation_nmi = 0.6", &format!("separation_nmi = {sep}"));
        let s = scenario(&format!(
            "{h}[[traffic]]\nposition = [0.5, 0.8]\nvelocity_kt = [1800.0, 0.0]\n"
        ));
        let c = Checker::new(&s).check_route(&ids(&s, &[(0, 1), (1, 1), (2, 1), (3, 1), (4, 1)]));
        assert!(c.ok(), "sep {sep}: {:?}", c.violations);
    }
    // A track that only starts after the plane has passed does not count.
    let s = scenario(&format!(
        "{header}[[traffic]]\ntrack = [[1.0, 1.5, 20.0], [1.0, 2.0, 22.0]]\n"
    ));
    let c = Checker::new(&s).check_route(&ids(&s, &[(0, 1), (1, 1), (2, 1), (3, 1), (4, 1)]));
    assert!(c.ok(), "{:?}", c.violations);
}

#[test]
fn checker_catches_moving_weather_where_it_is_when_flown() {
    // A storm of radius 0.3 moving west at 0.5 nmi/s from (3.5, 1.5) at t =
    // 0: the plane flying east at 0.5 nmi/s meets it around t = 2.8 s, on the
    // second segment, although at t = 0 the whole route is clear of it.
    let s = scenario(
        "[grid]\ncols = 5\nrows = 3\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [0.5, 1.5]\ngoal = [4.5, 2.5]\nspeed_kt = 1800.0\n\
         [limits]\namax_deg = 180.0\n[search]\nneighborhood = 8\n\
         [[weather]]\ncircle = { center = [3.5, 1.5], radius_nmi = 0.3 }\nvelocity_kt = [-1800.0, 0.0]\n",
    );
    let ck = Checker::new(&s);
    let c = ck.check_route(&ids(&s, &[(0, 1), (1, 1), (2, 1), (3, 1), (4, 2)]));
    assert_eq!(c.rules(), vec![Broken::Weather]);
    assert!(c.has(Broken::Weather, Some(1)), "{:?}", c.violations);
    // Flying the row above avoids it.
    let c = ck.check_route(&ids(&s, &[(0, 1), (1, 2), (2, 2), (3, 2), (4, 2)]));
    assert!(c.ok(), "{:?}", c.violations);
}

#[test]
fn checker_catches_a_route_that_is_not_a_route() {
    let s = scenario(&format!(
        "{GRID3}[aircraft]\nstart = [0.5, 0.5]\ngoal = [2.5, 2.5]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 180.0\n[search]\nneighborhood = 8\n"
    ));
    let ck = Checker::new(&s);
    // A jump of (2, 2) is not a move; nor does (1, 1) end at the goal.
    assert!(
        ck.check_route(&ids(&s, &[(0, 0), (2, 2)]))
            .has(Broken::Structure, Some(0))
    );
    assert!(
        ck.check_route(&ids(&s, &[(0, 0), (1, 1)]))
            .has(Broken::Structure, None)
    );
    assert!(ck.check_route(&ids(&s, &[(0, 0), (1, 1), (2, 2)])).ok());
}

/// Planner bug: a route whose start is its goal is flown at t = 0, and the
/// contract asks for separation "at every instant until arrival", t = 0
/// included; the planner returns the one-node route without checking it.
#[test]
fn planner_checks_separation_when_start_is_goal() {
    let s = scenario(
        "[grid]\ncols = 3\nrows = 3\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [1.5, 1.5]\ngoal = [1.2, 1.8]\nspeed_kt = 120.0\n\
         [limits]\namax_deg = 180.0\nseparation_nmi = 1.0\n\
         [[traffic]]\nposition = [2.0, 1.5]\nvelocity_kt = [0.0, 0.0]\n",
    );
    let ck = Checker::new(&s);
    assert_eq!(ck.start, ck.goal);
    let c = ck.check_route(&[ck.start]);
    assert!(c.has(Broken::Separation, None), "{:?}", c.violations);
    let p = run(&s, Heuristic::Best);
    assert!(
        p.route().is_none(),
        "the planner returns {:?}, 0.5 nmi from the traffic at t = 0 (limit 1 nmi)",
        p.into_route().map(|r| r.cells)
    );
}

/// Planner bug: a track of one point is an aircraft that exists at one
/// instant (its first and last time); the planner's closest approach works
/// on pairs of track points, so it never sees it.
#[test]
fn planner_checks_a_one_point_track() {
    let s = scenario(
        "[grid]\ncols = 3\nrows = 1\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [0.5, 0.5]\ngoal = [2.5, 0.5]\nspeed_kt = 1800.0\n\
         [limits]\namax_deg = 180.0\nseparation_nmi = 1.0\n\
         [[traffic]]\ntrack = [[1.5, 0.5, 2.0]]\n",
    );
    let ck = Checker::new(&s);
    // The only route flies through (1.5, 0.5) at t = 2 s, where the other
    // aircraft is then.
    let only = ids(&s, &[(0, 0), (1, 0), (2, 0)]);
    assert!(ck.check_route(&only).has(Broken::Separation, Some(0)));
    let p = run(&s, Heuristic::Best);
    assert!(
        p.route().is_none(),
        "the planner returns {:?} through the one-point track",
        p.into_route().map(|r| r.cells)
    );
}

proptest! {
    #![proptest_config(proptest_config(256, 8192))]

    /// The checker's closed-form closest approach agrees with dense sampling.
    #[test]
    fn closest_approach_matches_sampling(
        r0 in (-5.0..5.0f64, -5.0..5.0f64),
        w in (-3.0..3.0f64, -3.0..3.0f64),
        dur in 0.0..4.0f64,
    ) {
        use crate::support::checker::{min_dist_linear, p};
        let (r0, w) = (p(r0.0, r0.1), p(w.0, w.1));
        let exact = min_dist_linear(r0, w, dur);
        let n = 2000;
        let sampled = (0..=n)
            .map(|i| {
                let q = r0 + w * (dur * i as f64 / n as f64);
                q.x.hypot(q.y)
            })
            .fold(f64::INFINITY, f64::min);
        let speed = w.x.hypot(w.y);
        prop_assert!(exact <= sampled + 1e-12);
        prop_assert!(exact >= sampled - speed * dur / n as f64 - 1e-12);
    }

    /// The checker's segment-to-polygon distance agrees with dense sampling
    /// of the segment against the polygon's edges and interior.
    #[test]
    fn segment_polygon_distance_matches_sampling(
        poly in prop::collection::vec((-3.0..3.0f64, -3.0..3.0f64), 3..=3),
        a in (-4.0..4.0f64, -4.0..4.0f64),
        b in (-4.0..4.0f64, -4.0..4.0f64),
    ) {
        use crate::support::checker::{dist_point_seg, dist_seg_polygon, in_polygon, p};
        let poly: Vec<_> = poly.into_iter().map(|q| p(q.0, q.1)).collect();
        let (a, b) = (p(a.0, a.1), p(b.0, b.1));
        let exact = dist_seg_polygon(&poly, a, b);
        let n = 2000;
        let sampled = (0..=n)
            .map(|i| {
                let q = a + (b - a) * (i as f64 / n as f64);
                if in_polygon(&poly, q) {
                    0.0
                } else {
                    (0..3)
                        .map(|k| dist_point_seg(q, poly[k], poly[(k + 1) % 3]))
                        .fold(f64::INFINITY, f64::min)
                }
            })
            .fold(f64::INFINITY, f64::min);
        let step = (b - a).x.hypot((b - a).y) / n as f64;
        prop_assert!(exact <= sampled + 1e-12);
        prop_assert!(exact >= sampled - step - 1e-12, "exact {exact}, sampled {sampled}");
    }
}
