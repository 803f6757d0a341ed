//! The plan and flight reports the commands print: text for people, JSON and
//! GeoJSON for scripts.

use serde_json::{Value, json};
use skyroute_core::ConflictKind;
use skyroute_core::plan::{Plan, Separation};
use skyroute_core::relax::Relaxations;
use skyroute_core::rules::{Rule, Rules};
use skyroute_core::simulation::{Flight, FlightStatus};
use std::fmt::Write;

fn round(x: f64, places: i32) -> f64 {
    let k = 10f64.powi(places);
    (x * k).round() / k
}

fn limits_json(rules: &Rules) -> Value {
    json!({
        "amax_deg": rules.limits.amax_deg,
        "dmax_nmi": rules.limits.dmax_nmi,
        "separation_nmi": rules.limits.separation_nmi,
    })
}

fn rejected_json(plan: &Plan) -> Value {
    let mut m = serde_json::Map::new();
    for r in Rule::ALL {
        m.insert(r.as_str().into(), json!(plan.stats.rejected_by(r)));
    }
    Value::Object(m)
}

fn relax_json(relax: &Relaxations) -> Value {
    json!({
        "amax_deg": relax.amax_deg,
        "dmax_nmi": match relax.dmax_nmi {
            Some(Some(d)) => json!(d),
            Some(None) => json!("none"),
            None => Value::Null,
        },
        "departure_delay_s": relax.departure_delay_s,
        "stopped": relax.stopped.map(|r| r.as_str()),
    })
}

/// The plan as the JSON object documented in the README.
pub fn plan_json(rules: &Rules, plan: &Plan, relax: Option<&Relaxations>, name: &str) -> Value {
    let g = &rules.grid();
    let start = g.centre(rules.start);
    let goal = g.centre(rules.goal);
    let mut v = json!({
        "scenario": name,
        "status": if plan.found() { "found" } else { "no_path" },
        "start": [start.x, start.y],
        "goal": [goal.x, goal.y],
        "waypoints": plan.route().map_or(Vec::new(), |r| {
            r.waypoints(rules).map(|w| json!({
                "x_nmi": w.position.x, "y_nmi": w.position.y, "t_s": round(w.t_s, 3),
            })).collect()
        }),
        "cost": plan.terms().copied().map(|t| json!({
            "total": t.total,
            "distance_nmi": t.distance_nmi,
            "turn_deg": t.turn_deg,
            "deviation": t.deviation,
            "turn_cost": t.turn_cost,
            "deviation_cost": t.deviation_cost,
        })),
        "min_separation_nmi": plan.min_separation().map(|s| s.distance_nmi),
        "limits": limits_json(rules),
        "neighborhood": rules.moves().len(),
        "search": {
            "expanded": plan.stats.expanded,
            "pushed": plan.stats.pushed,
            "h_expanded": plan.h_expanded,
            "elapsed_ms": round(plan.elapsed.as_secs_f64() * 1e3, 3),
            "rejected": rejected_json(plan),
            "algorithm": "astar",
        },
    });
    if let Some(r) = relax {
        v["why"] = json!({
            "rejected": rejected_json(plan),
            "relaxations": relax_json(r),
        });
    }
    v
}

/// The route as a GeoJSON LineString Feature (x, y in nmi, not degrees).
pub fn plan_geojson(rules: &Rules, plan: &Plan, relax: Option<&Relaxations>, name: &str) -> Value {
    let mut props = plan_json(rules, plan, relax, name);
    let coords: Vec<Value> = props["waypoints"]
        .as_array()
        .map(|w| w.iter().map(|p| json!([p["x_nmi"], p["y_nmi"]])).collect())
        .unwrap_or_default();
    if let Some(o) = props.as_object_mut() {
        o.remove("waypoints");
        o.insert(
            "coordinates_unit".into(),
            json!(
                "nmi: x east, y north, from the area's south-west corner (not longitude/latitude)"
            ),
        );
    }
    json!({
        "type": "Feature",
        "geometry": if coords.is_empty() { Value::Null } else { json!({"type": "LineString", "coordinates": coords}) },
        "properties": props,
    })
}

/// The closest approach, for people.
fn closest_line(s: &mut String, sep: Option<&Separation>) {
    let _ = match sep {
        Some(m) => writeln!(
            s,
            "closest:  {:.2} nmi from {} at t = {:.1} s",
            m.distance_nmi, m.callsign, m.time_s
        ),
        None => writeln!(s, "closest:  no traffic"),
    };
}

/// Points of a route or track with their times, one per line.
fn track_lines(
    s: &mut String,
    what: &str,
    pts: impl Iterator<Item = (skyroute_core::model::geometry::Vec2, f64)>,
) {
    let _ = writeln!(s, "{what} (x nmi, y nmi, t s):");
    for (p, t) in pts {
        let _ = writeln!(s, "  {:6.1} {:6.1} {:8.1}", p.x, p.y, t);
    }
}

/// The plan for people.
pub fn plan_text(rules: &Rules, plan: &Plan, relax: Option<&Relaxations>, name: &str) -> String {
    let mut s = String::new();
    let g = &rules.grid();
    let (sc, sr) = g.col_row(rules.start);
    let (gc, gr) = g.col_row(rules.goal);
    let _ = writeln!(s, "scenario: {name}");
    let _ = writeln!(
        s,
        "limits:   Amax {} deg, Dmax {}, separation {} nmi, {} directions",
        rules.limits.amax_deg,
        rules
            .limits
            .dmax_nmi
            .map_or("none".to_string(), |d| format!("{d} nmi")),
        rules.limits.separation_nmi,
        rules.moves().len()
    );
    let _ = writeln!(s, "from cell ({sc}, {sr}) to cell ({gc}, {gr})");
    match (plan.route(), plan.terms()) {
        (Some(route), Some(t)) => {
            let _ = writeln!(
                s,
                "route:    found, {} waypoints, {:.2} nmi, {:.1} s",
                route.cells.len(),
                t.distance_nmi,
                route.times.last().copied().unwrap_or(0.0) - route.times[0]
            );
            let _ = writeln!(
                s,
                "cost:     {:.3} = distance {:.3} + turn {:.3} ({:.1} deg) + deviation {:.3}",
                t.total, t.distance_nmi, t.turn_cost, t.turn_deg, t.deviation_cost
            );
            closest_line(&mut s, plan.min_separation());
            track_lines(
                &mut s,
                "waypoints",
                route.waypoints(rules).map(|w| (w.position, w.t_s)),
            );
        }
        _ => {
            let _ = writeln!(s, "route:    none");
            let _ = writeln!(s, "moves rejected by rule:");
            for r in Rule::ALL {
                let _ = writeln!(s, "  {:<11} {}", r.as_str(), plan.stats.rejected_by(r));
            }
            if let Some(x) = relax {
                // Rounded up, so that the value shown gives the route.
                let up = |x: f64| (x * 100.0).ceil() / 100.0;
                let _ = writeln!(s, "changes that give a route (each alone, each planned):");
                let _ = writeln!(
                    s,
                    "  Amax:       {}",
                    x.amax_deg.map_or("none works".into(), |a| format!(
                        "{:.2} deg (--amax {a})",
                        up(a)
                    ))
                );
                let _ = writeln!(
                    s,
                    "  Dmax:       {}",
                    match x.dmax_nmi {
                        Some(Some(d)) => format!("{:.2} nmi (--dmax {d})", up(d)),
                        Some(None) => "only no limit (--dmax none)".into(),
                        None if rules.limits.dmax_nmi.is_none() => "not limited".into(),
                        None => "none works".into(),
                    }
                );
                let _ = writeln!(
                    s,
                    "  departure:  {}",
                    match x.departure_delay_s {
                        Some(d) => format!("{d:.0} s later (--delay {d})"),
                        None if rules.time.is_none() => "n/a (nothing moves)".into(),
                        None => format!(
                            "no delay up to {:.0} min works",
                            skyroute_core::relax::MAX_DELAY_S / 60.0
                        ),
                    }
                );
                let _ = writeln!(
                    s,
                    "  separation: never lowered ({:.2} nmi is the minimum)",
                    rules.limits.separation_nmi
                );
                if let Some(r) = x.stopped {
                    let _ = writeln!(
                        s,
                        "  (the search stopped at its time budget while trying {}: what it \
                         shows planned, but may not be the least; raise --relax-budget)",
                        r.as_str()
                    );
                }
            }
        }
    }
    let _ = writeln!(
        s,
        "search:   {} expanded, {} pushed, {:.3} ms{}",
        plan.stats.expanded,
        plan.stats.pushed,
        plan.elapsed.as_secs_f64() * 1e3,
        match plan.h_expanded {
            0 => String::new(),
            n => format!(" (H: {n} cells around the static obstacles)"),
        }
    );
    s
}

/// A flight as JSON.
pub fn flight_json(f: &Flight, name: &str) -> Value {
    json!({
        "scenario": name,
        "status": f.status().as_str(),
        "conflicts": f.conflicts.iter().map(|c| json!({
            "kind": c.kind.as_str(),
            "with": c.with,
            "from_s": round(c.from_s, 3),
            "to_s": round(c.to_s, 3),
            "worst_nmi": round(c.worst_nmi, 3),
            "at_s": round(c.at_s, 3),
        })).collect::<Vec<_>>(),
        "late_updates_s": f.late_updates,
        "track": f.track.iter().map(|w| json!({"x_nmi": w.0.x, "y_nmi": w.0.y, "t_s": round(w.1, 3)})).collect::<Vec<_>>(),
        "replans": f.replans.iter().map(|r| json!({
            "at_s": r.at_s,
            "from_s": round(r.from_s, 3),
            "reason": r.reason,
            "found": r.found,
            "cost": r.cost,
            "elapsed_ms": round(r.elapsed.as_secs_f64() * 1e3, 3),
        })).collect::<Vec<_>>(),
        "min_separation_nmi": f.min_separation.as_ref().map(|s| s.distance_nmi),
        "min_separation": f.min_separation.as_ref().map(|s| json!({"nmi": s.distance_nmi, "t_s": s.time_s, "callsign": s.callsign})),
        "distance_nmi": f.distance_nmi,
    })
}

/// A flight for people.
pub fn flight_text(f: &Flight, name: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "scenario: {name}");
    for r in &f.replans {
        let _ = writeln!(
            s,
            "t = {:7.1} s  {}: {}",
            r.from_s,
            r.reason,
            match r.cost {
                Some(c) if r.found => format!(
                    "new route, cost {c:.3} ({:.3} ms)",
                    r.elapsed.as_secs_f64() * 1e3
                ),
                _ => "no route".into(),
            }
        );
    }
    for &at in &f.late_updates {
        let _ = writeln!(
            s,
            "t = {at:7.1} s  forecast update after the {}: not applied",
            if f.arrived { "arrival" } else { "flight ended" }
        );
    }
    let _ = writeln!(
        s,
        "flight:   {}, {:.2} nmi, {:.1} s",
        match f.status() {
            FlightStatus::Arrived => "arrived",
            FlightStatus::ArrivedWithConflicts => "arrived with conflicts",
            FlightStatus::NoRoute => "stopped: no route",
        },
        f.distance_nmi,
        f.track.last().map_or(0.0, |w| w.1)
    );
    closest_line(&mut s, f.min_separation.as_ref());
    if f.conflicts.is_empty() {
        let _ = writeln!(s, "conflicts: none");
    } else {
        let _ = writeln!(
            s,
            "conflicts: {} (every rule the track broke)",
            f.conflicts.len()
        );
        for c in &f.conflicts {
            let what = match c.kind {
                ConflictKind::Separation => format!(
                    "loss of separation with {}: closest {:.2} nmi at t = {:.1} s",
                    c.with, c.worst_nmi, c.at_s
                ),
                ConflictKind::Weather => format!(
                    "in weather {} (with its margin): closest {:.2} nmi to it at t = {:.1} s",
                    c.with, c.worst_nmi, c.at_s
                ),
                ConflictKind::Area => format!("in area {}", c.with),
            };
            let _ = writeln!(s, "  t = {:7.1} to {:7.1} s  {what}", c.from_s, c.to_s);
        }
    }
    track_lines(&mut s, "track", f.track.iter().copied());
    s
}
