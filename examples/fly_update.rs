//! Flies a scenario with a forecast update (`scenarios/update.toml`: a
//! storm cell builds on the route at t = 120 s), replanning from the next
//! waypoint when the update comes, and prints each replan and the outcome.
//!
//! `cargo run --release --example fly_update`

use skyroute_core::scenario::Scenario;
use skyroute_core::search::SearchOptions;
use skyroute_core::simulation::fly;

const UPDATE_TOML: &str = include_str!("../scenarios/update.toml");

fn main() -> Result<(), skyroute_core::error::Error> {
    let scenario = Scenario::from_toml("update.toml", UPDATE_TOML)?;
    let flight = fly(&scenario, SearchOptions::default())?;
    println!("{}", scenario.name);
    for r in &flight.replans {
        let cost = r
            .cost
            .map_or("no route".to_string(), |c| format!("cost {c:.2}"));
        println!(
            "t = {:6.1} s: {} -> replan from t = {:.1} s: {cost}",
            r.at_s, r.reason, r.from_s
        );
    }
    let status = if flight.arrived {
        "arrived"
    } else {
        "did not arrive"
    };
    println!(
        "{status}: {:.1} nmi flown in {} legs",
        flight.distance_nmi,
        flight.track.len().saturating_sub(1)
    );
    if let Some(s) = &flight.min_separation {
        println!(
            "closest approach: {:.2} nmi from {} at t = {:.1} s",
            s.distance_nmi, s.callsign, s.time_s
        );
    }
    println!("status: {}", flight.status().as_str());
    for c in &flight.conflicts {
        println!(
            "conflict: {} with {} from t = {:.1} to {:.1} s, worst {:.2} nmi",
            c.kind.as_str(),
            c.with,
            c.from_s,
            c.to_s,
            c.worst_nmi
        );
    }
    Ok(())
}
