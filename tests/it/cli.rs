//! The command line as a user runs it: exit codes, output formats, errors.

use skyroute_core::search::SearchOptions;
use std::process::{Command, Output};

fn skyroute(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skyroute"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

/// A file of the vendored Moving AI data, as an argument.
fn movingai(name: &str) -> String {
    crate::support::movingai_data()
        .join(name)
        .display()
        .to_string()
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("valid JSON on stdout")
}

#[test]
fn plan_json_has_the_documented_fields() {
    let out = skyroute(&["plan", "scenarios/case1.toml", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["status"], "found");
    assert_eq!(v["start"], serde_json::json!([1.0, 45.0]));
    assert_eq!(v["goal"], serde_json::json!([59.0, 1.0]));
    let w = v["waypoints"].as_array().unwrap();
    assert!(w.len() >= 2);
    assert_eq!(w[0]["t_s"], 0.0);
    for k in ["x_nmi", "y_nmi", "t_s"] {
        assert!(w[1][k].is_number(), "{k}");
    }
    for k in ["total", "distance_nmi", "turn_deg", "deviation"] {
        assert!(v["cost"][k].is_number(), "cost.{k}");
    }
    assert!(v["min_separation_nmi"].as_f64().unwrap() >= 5.0);
    assert_eq!(v["limits"]["amax_deg"], 45.0);
    assert_eq!(v["limits"]["dmax_nmi"], 20.0);
    assert_eq!(v["limits"]["separation_nmi"], 5.0);
    assert_eq!(v["neighborhood"], 16);
    assert!(v["search"]["expanded"].as_u64().unwrap() > 0);
    assert!(v["search"]["elapsed_ms"].is_number());
}

#[test]
fn overrides_change_the_limits() {
    let out = skyroute(&[
        "plan",
        "scenarios/case2.toml",
        "--amax",
        "90",
        "--dmax",
        "none",
        "--sep",
        "3",
        "--neighborhood",
        "32",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["limits"]["amax_deg"], 90.0);
    assert!(v["limits"]["dmax_nmi"].is_null());
    assert_eq!(v["limits"]["separation_nmi"], 3.0);
    assert_eq!(v["neighborhood"], 32);
    assert!(v["min_separation_nmi"].is_null(), "case 2 has no traffic");
}

#[test]
fn dijkstra_finds_the_same_cost_with_more_expansions() {
    let a = json(&skyroute(&[
        "plan",
        "scenarios/case2.toml",
        "--format",
        "json",
    ]));
    let d = json(&skyroute(&[
        "plan",
        "scenarios/case2.toml",
        "--format",
        "json",
        "--dijkstra",
    ]));
    let (ca, cd) = (
        a["cost"]["total"].as_f64().unwrap(),
        d["cost"]["total"].as_f64().unwrap(),
    );
    assert!((ca - cd).abs() < 1e-9, "{ca} vs {cd}");
    assert!(d["search"]["expanded"].as_u64() > a["search"]["expanded"].as_u64());
    assert_eq!(d["search"]["algorithm"], "dijkstra");
}

#[test]
fn geojson_is_a_linestring_feature_in_nmi() {
    let out = skyroute(&["plan", "scenarios/case1.toml", "--format", "geojson"]);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["type"], "Feature");
    assert_eq!(v["geometry"]["type"], "LineString");
    let c = v["geometry"]["coordinates"].as_array().unwrap();
    assert_eq!(c[0], serde_json::json!([1.0, 45.0]));
    assert!(
        v["properties"]["coordinates_unit"]
            .as_str()
            .unwrap()
            .contains("nmi")
    );
    assert!(v["properties"]["cost"]["total"].is_number());
}

#[test]
fn no_route_exits_3_and_says_why() {
    let out = skyroute(&["plan", "scenarios/no_route.toml"]);
    assert_eq!(out.status.code(), Some(3));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("route:    none"), "{text}");
    assert!(text.contains("dmax"), "{text}");
    assert!(text.contains("changes that give a route"), "{text}");
    assert!(text.contains("Dmax:       10.00 nmi (--dmax 10)"), "{text}");
    assert!(text.contains("separation: never lowered"), "{text}");
    let v = json(&skyroute(&[
        "plan",
        "scenarios/no_route.toml",
        "--format",
        "json",
    ]));
    assert_eq!(v["status"], "no_path");
    assert!(v["why"]["rejected"]["dmax"].as_u64().unwrap() > 0);
    assert!(v["why"]["relaxations"]["dmax_nmi"].as_f64().unwrap() > 4.0);
    assert!(v["why"]["relaxations"].get("separation_nmi").is_none());
    assert_eq!(v["why"]["relaxations"]["stopped"], serde_json::Value::Null);
    // The flag printed applies it: the plan finds a route.
    let out = skyroute(&["plan", "scenarios/no_route.toml", "--dmax", "10"]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn bad_input_exits_2_with_file_line_column() {
    let dir = std::env::temp_dir().join(format!("skyroute-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/case1.toml"),
    )
    .unwrap()
    .replace("amax_deg = 45.0", "amax_deg = 190.0");
    std::fs::write(&bad, &text).unwrap();
    let out = skyroute(&["plan", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    let (line, col) = text
        .lines()
        .enumerate()
        .find_map(|(i, l)| l.find("190.0").map(|c| (i + 1, c + 1)))
        .unwrap();
    assert!(err.contains(&format!("bad.toml:{line}:{col}: ")), "{err}");
    assert!(
        err.contains("limits.amax_deg") && err.contains("expected"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    // Usage errors are 2 as well.
    assert_eq!(
        skyroute(&["plan", "scenarios/case1.toml", "--amax", "200"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        skyroute(&["plan", "scenarios/case1.toml", "--dmax", "far"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(skyroute(&["plan"]).status.code(), Some(2));
    assert_eq!(
        skyroute(&["plan", "no/such/file.toml"]).status.code(),
        Some(2)
    );
}

#[test]
fn fly_prints_the_replan_and_separation() {
    let out = skyroute(&["fly", "scenarios/update.toml", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let v = json(&out);
    assert_eq!(v["status"], "arrived");
    let replans = v["replans"].as_array().unwrap();
    assert_eq!(replans.len(), 2);
    assert_eq!(replans[1]["at_s"], 120.0);
    assert!(
        replans[1]["reason"]
            .as_str()
            .unwrap()
            .contains("forecast update")
    );
    assert!(v["min_separation_nmi"].as_f64().unwrap() >= 5.0);
    let text = String::from_utf8(skyroute(&["fly", "scenarios/update.toml"]).stdout).unwrap();
    assert!(text.contains("forecast update at 120 s"), "{text}");
}

#[test]
fn random_is_reproducible_and_plannable() {
    let args = [
        "random",
        "--seed",
        "7",
        "--restricted",
        "6",
        "--weather",
        "2",
        "--traffic",
        "3",
    ];
    let a = skyroute(&args);
    let b = skyroute(&args);
    assert_eq!(a.status.code(), Some(0));
    assert_eq!(a.stdout, b.stdout, "same seed, same scenario");
    let other = skyroute(&["random", "--seed", "8"]);
    assert_ne!(a.stdout, other.stdout);
    let s = skyroute_core::scenario::Scenario::from_bytes("random", &a.stdout).unwrap();
    assert_eq!(s.restricted.len(), 6);
    assert_eq!(s.weather.len(), 2);
    assert_eq!(s.traffic.len(), 3);
    let p = skyroute_core::plan::plan(
        &skyroute_core::rules::Rules::for_scenario(&s).unwrap(),
        SearchOptions::default(),
    )
    .unwrap();
    assert!(p.found());
}

#[test]
fn movingai_takes_map_and_scenario_as_the_issue_writes_them() {
    let (map, scen) = (movingai("arena.map"), movingai("arena.map.scen"));
    let (map, scen) = (map.as_str(), scen.as_str());
    for args in [
        vec!["movingai", map, scen],
        vec!["movingai", scen],
        vec!["movingai", map],
        vec!["movingai", scen, "--map", map],
    ] {
        let out = skyroute(&args);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stdout}");
        assert!(
            stdout.contains("arena.map.scen (A* by jump points): 160 queries, 0 mismatches"),
            "{args:?}: {stdout}"
        );
    }
    let out = skyroute(&["movingai", map, scen, "--no-jump-points", "--dijkstra"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("(Dijkstra): 160 queries, 0 mismatches"));
}

#[test]
fn movingai_searches_by_jump_points_where_they_pay_unless_told() {
    let map = movingai("random512-25-0.map");
    let map = map.as_str();
    for (flag, algo) in [
        (None, "(A*)"),
        (Some("--jump-points"), "(A* by jump points)"),
        (Some("--no-jump-points"), "(A*)"),
    ] {
        let mut args = vec!["movingai", map, "--every", "25"];
        args.extend(flag);
        let out = skyroute(&args);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stdout}");
        assert!(
            stdout.contains(&format!(
                "random512-25-0.map.scen {algo}: 4 queries, 0 mismatches"
            )),
            "{args:?}: {stdout}"
        );
    }
    let out = skyroute(&["movingai", map, "--jump-points", "--no-jump-points"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot be used with"));
}

#[test]
fn movingai_refuses_two_maps_and_names_a_missing_file() {
    let (map, scen) = (movingai("arena.map"), movingai("arena.map.scen"));
    let out = skyroute(&["movingai", &map, &scen, "--map", &map]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("a map twice"));
    let out = skyroute(&["movingai", "no/such.map", "no/such.map.scen"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such.map"));
}

#[test]
fn plan_delay_starts_the_flight_later_and_bad_values_exit_2() {
    let v = json(&skyroute(&[
        "plan",
        "scenarios/crossing.toml",
        "--delay",
        "30",
        "--format",
        "json",
    ]));
    assert_eq!(v["status"], "found");
    assert_eq!(v["waypoints"][0]["t_s"], 30.0);
    assert!(v["min_separation_nmi"].as_f64().unwrap() >= 5.0);
    for args in [
        ["--delay", "nan"],
        ["--delay", "1e9"],
        ["--relax-budget", "0"],
        ["--relax-budget", "inf"],
    ] {
        let out = skyroute(&["plan", "scenarios/crossing.toml", args[0], args[1]]);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(args[0]) && err.contains("expected"), "{err}");
    }
}

#[test]
fn sizes_and_counts_beyond_their_limits_exit_2_at_once() {
    for args in [
        &["render", "scenarios/case1.toml", "--size", "65535x65535"][..],
        &["render", "scenarios/case1.toml", "--size", "0x24"],
        &[
            "random",
            "--seed",
            "1",
            "--restricted",
            "18446744073709551615",
        ],
        &["random", "--seed", "1", "--traffic", "10001"],
        // The state space is too large: said before any draw is planned.
        &["random", "--seed", "1", "--cols", "2048", "--rows", "2048"],
    ] {
        let out = skyroute(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("expected") || err.contains("more than"),
            "{args:?}: {err}"
        );
    }
}
