//! Plans the paper's case 1 (embedded in the library) and reads the route:
//! its waypoints with their positions and times, the cost terms, and the
//! closest approach of the crossing traffic.
//!
//! `cargo run --release --example plan_case1`

use skyroute_core::plan::{PlanOutcome, plan};
use skyroute_core::rules::Rules;
use skyroute_core::scenario::{CASE1_TOML, Scenario};
use skyroute_core::search::SearchOptions;

fn main() -> Result<(), skyroute_core::error::Error> {
    let scenario = Scenario::from_toml("case1.toml", CASE1_TOML)?;
    let rules = Rules::for_scenario(&scenario)?;
    let p = plan(&rules, SearchOptions::default())?;
    let found = match &p.outcome {
        PlanOutcome::Found(found) => found,
        PlanOutcome::NoRoute(why) => {
            let rejected: Vec<String> = why
                .rejected
                .iter()
                .map(|(rule, n)| format!("{} {n}", rule.as_str()))
                .collect();
            println!(
                "{}: no route; moves rejected: {}",
                scenario.name,
                rejected.join(", ")
            );
            return Ok(());
        }
    };
    let route = &found.route;
    println!("{}", scenario.name);
    println!("waypoint      x nmi    y nmi      t s");
    for (i, w) in route.waypoints(&rules).enumerate() {
        println!(
            "{i:8} {:10.2} {:8.2} {:8.1}",
            w.position.x, w.position.y, w.t_s
        );
    }
    let t = found.terms;
    println!(
        "cost {:.3} = distance {:.3} + turn {:.3} + deviation {:.3}",
        t.total, t.distance_nmi, t.turn_cost, t.deviation_cost
    );
    if let Some(s) = &found.min_separation {
        println!(
            "closest approach: {:.2} nmi from {} at t = {:.1} s (minimum {} nmi)",
            s.distance_nmi, s.callsign, s.time_s, scenario.limits.separation_nmi
        );
    }
    println!("{} states expanded", p.stats.expanded);
    Ok(())
}
