//! The planner against the Moving AI Lab benchmarks: every query's length
//! must be the optimal one the scenario file gives. The full tier runs
//! every query; the default one every query of the small maps and every
//! 10th of the big ones ([`big_map_every`]).

use crate::support::{big_map_every, full_tier};
use skyroute_core::error::Error;
use skyroute_core::movingai::{
    Query, RunOptions, Runner, ScenRun, load_map, load_scen, run_queries, run_scen,
};
use skyroute_core::search::JumpPoints;
use skyroute_core::search::{Heuristic, SearchOptions};
use std::path::{Path, PathBuf};

/// A* state by state, without jump points.
const PLAIN: SearchOptions = SearchOptions {
    heuristic: Heuristic::Best,
    jump_points: JumpPoints::Off,
};

fn data() -> PathBuf {
    let d = crate::support::movingai_data();
    assert!(
        d.join("arena.map").is_file(),
        "the vendored Moving AI data is missing: expected it in {}",
        d.display()
    );
    d
}

/// Runs the queries of `name` that `keep` keeps by jump point search (on
/// every map, also where plans search state by state); fails listing
/// every mismatch.
fn check(name: &str, heuristic: Heuristic, keep: impl Fn(usize, &Query) -> bool) -> ScenRun {
    let options = SearchOptions {
        heuristic,
        jump_points: JumpPoints::On,
    };
    check_with(name, options, keep)
}

/// [`check`], searching as `options` say.
fn check_with(name: &str, options: SearchOptions, keep: impl Fn(usize, &Query) -> bool) -> ScenRun {
    let dir = data();
    let map = load_map(&dir.join(format!("{name}.map"))).unwrap();
    let scen = dir.join(format!("{name}.map.scen"));
    let queries = load_scen(&scen).unwrap();
    let chosen: Vec<&Query> = queries
        .iter()
        .enumerate()
        .filter(|(i, q)| keep(*i, q))
        .map(|(_, q)| q)
        .collect();
    assert!(!chosen.is_empty(), "{name}: no query chosen");
    let mut runner = Runner::new(&map, options).unwrap();
    let run = run_queries(&mut runner, &scen.display().to_string(), chosen).unwrap();
    let algo = if options.heuristic == Heuristic::Dijkstra {
        "Dijkstra"
    } else {
        "A*"
    };
    let by = if options.jump_points == JumpPoints::On {
        " by jump points"
    } else {
        ""
    };
    println!("{name} ({algo}{by}): {}", run.summary);
    assert_eq!(
        run.summary.mismatches,
        0,
        "{name}: {} of {} queries differ from the optimal length:\n{}",
        run.summary.mismatches,
        run.summary.queries,
        run.mismatch_report()
    );
    run
}

#[test]
fn arena_every_query_is_optimal() {
    let run = check("arena", Heuristic::Best, |_, _| true);
    assert_eq!(run.summary.queries, 160);
}

#[test]
fn rmtst01_every_query_is_optimal_and_no_path_means_no_route() {
    let run = check("rmtst01", Heuristic::Best, |_, _| true);
    assert_eq!(run.summary.queries, 470);
    let no_path: Vec<usize> = run
        .results
        .iter()
        .filter(|r| r.query.expects_no_path())
        .map(|r| r.query.line)
        .collect();
    assert!(!no_path.is_empty(), "rmtst01 has queries without a path");
    assert_eq!(run.summary.no_route, no_path.len());
}

#[test]
fn random512_every_query_is_optimal() {
    let run = check("random512-25-0", Heuristic::Best, |_, _| true);
    assert_eq!(run.summary.queries, 100);
}

/// The queries of a big map the tier runs are optimal: all `total` of
/// them, or every [`big_map_every`]th.
fn check_big_map(name: &str, total: usize) {
    let every = big_map_every();
    let run = check(name, Heuristic::Best, |i, _| i % every == 0);
    assert_eq!(run.summary.queries, total.div_ceil(every), "{name}");
    let listed = load_scen(&data().join(format!("{name}.map.scen"))).unwrap();
    assert_eq!(listed.len(), total, "{name}: queries in the file");
}

#[test]
fn maze512_queries_are_optimal() {
    check_big_map("maze512-4-0", 10510);
}

#[test]
fn brc202d_queries_are_optimal() {
    check_big_map("brc202d", 2550);
}

#[test]
fn plans_jump_on_every_map_but_the_cluttered_one() {
    // Jump points pay where enough free cells are open (their eight
    // neighbours free); random512-25-0 has a tenth of them, the others
    // half or more.
    for (name, jumps) in [
        ("arena", true),
        ("rmtst01", true),
        ("random512-25-0", false),
        ("brc202d", true),
        ("maze512-4-0", true),
    ] {
        let map = load_map(&data().join(format!("{name}.map"))).unwrap();
        let runner = Runner::new(&map, SearchOptions::default()).unwrap();
        let share = runner
            .search()
            .rules()
            .static_obstacles()
            .jump_bits()
            .open_share();
        assert_eq!(
            runner.search().will_jump(),
            jumps,
            "{name}: open share {share}"
        );
        assert!(runner.search().can_jump(), "{name}: jump points are exact");
    }
}

/// The plain search, state by state, where plans would jump: samples of
/// the three maps of the 512 x 512 class (brc202d is 530 x 481), the
/// longest queries of maze512 among them; larger samples in the full tier.
#[test]
fn plain_search_samples_are_optimal() {
    let (random, brc) = if full_tier() { (1, 10) } else { (10, 50) };
    check_with("random512-25-0", PLAIN, |i, _| i % random == 0);
    check_with("brc202d", PLAIN, |i, _| i % brc == 0);
    let queries = load_scen(&data().join("maze512-4-0.map.scen")).unwrap();
    let last = queries.iter().map(|q| q.bucket).max().unwrap();
    let run = check_with("maze512-4-0", PLAIN, |_, q| q.bucket == last);
    assert_eq!(run.summary.queries, 10);
}

#[test]
fn dijkstra_gives_the_same_lengths_on_arena() {
    let astar = check("arena", Heuristic::Best, |_, _| true);
    let dijkstra = check("arena", Heuristic::Dijkstra, |_, _| true);
    assert_eq!(dijkstra.heuristic, Heuristic::Dijkstra);
    for (a, d) in astar.results.iter().zip(&dijkstra.results) {
        let (la, ld) = (a.length.unwrap(), d.length.unwrap());
        // Exact sums (see `MoveTable`): one least length, to the bit.
        assert_eq!(la, ld, "line {}: A* and Dijkstra", a.query.line);
        assert!(d.expanded >= a.expanded, "line {}", a.query.line);
    }
    assert!(dijkstra.summary.expanded > astar.summary.expanded);
}

#[test]
fn run_scen_finds_the_map_and_samples() {
    let opts = RunOptions {
        every: 4,
        ..RunOptions::default()
    };
    let run = run_scen(&data().join("arena.map.scen"), None, opts).unwrap();
    assert_eq!(run.summary.queries, 40);
    assert_eq!(run.summary.mismatches, 0, "{}", run.mismatch_report());
}

// ---------------------------------------------------------------------------
// Bad input.

fn temp_dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("skyroute-movingai-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The error's text names the file and the line (and the field if given).
#[track_caller]
fn assert_names(e: &Error, file: &Path, line: usize, field: Option<&str>, says: &str) {
    let text = e.to_string();
    let Error::MovingAi(e) = e else {
        panic!("expected a Moving AI format error, found {text}");
    };
    assert_eq!(e.file, file.display().to_string(), "{text}");
    assert_eq!(e.line, line, "{text}");
    assert_eq!(e.field.as_deref(), field, "{text}");
    assert!(
        text.starts_with(&format!("{}:{line}: ", file.display())),
        "{text}"
    );
    if let Some(f) = field {
        assert!(text.contains(&format!("`{f}`")), "{text}");
    }
    assert!(text.contains(says), "expected `{says}` in: {text}");
}

#[test]
fn malformed_maps_are_errors_naming_file_and_line() {
    let dir = temp_dir("map");
    let cases: [(&str, usize, &str); 7] = [
        // A short row.
        (
            "type octile\nheight 3\nwidth 4\nmap\n....\n...\n....\n",
            6,
            "expected 4 cells in map row 2 (width), found 3",
        ),
        // Too few rows.
        (
            "type octile\nheight 3\nwidth 4\nmap\n....\n....\n",
            7,
            "expected 3 map rows (height), found 2",
        ),
        // Too many rows.
        (
            "type octile\nheight 1\nwidth 2\nmap\n..\n..\n",
            6,
            "expected the end of the map",
        ),
        // A bad height.
        ("type octile\nheight -3\nwidth 4\nmap\n", 2, "found `-3`"),
        // No width.
        (
            "type octile\nheight 1\nmap\n..\n",
            3,
            "expected a `width` line",
        ),
        // Another map type.
        (
            "type hex\nheight 1\nwidth 2\nmap\n..\n",
            1,
            "expected `type octile`",
        ),
        // No map line.
        (
            "type octile\nheight 1\nwidth 2\n",
            3,
            "expected a `map` line",
        ),
    ];
    for (i, (text, line, says)) in cases.iter().enumerate() {
        let p = write(&dir, &format!("bad{i}.map"), text);
        let e = load_map(&p).unwrap_err();
        assert_names(&e, &p, *line, None, says);
    }
    // A missing file.
    let missing = dir.join("missing.map");
    let e = load_map(&missing).unwrap_err();
    assert!(e.to_string().contains("missing.map"), "{e}");
    assert!(e.to_string().contains("cannot read"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_scenarios_are_errors_naming_file_line_and_field() {
    let dir = temp_dir("scen");
    let ok = "0\tt.map\t4\t3\t0\t0\t3\t0\t3";
    let cases: [(String, usize, Option<&str>, &str); 6] = [
        (
            format!("version 1\n{ok}\n0\tt.map\t4\t3\tx\t0\t3\t0\t3\n"),
            3,
            Some("start_x"),
            "expected a whole number, found `x`",
        ),
        (
            format!("version 1\n{ok}\n0\tt.map\t4\t3\t0\t0\t3\t0\n"),
            3,
            None,
            "expected 9 tab-separated fields",
        ),
        (
            format!("version 1\n{ok}\n0\tt.map\t4\t3\t0\t0\t3\t3\t3\n"),
            3,
            Some("goal_y"),
            "expected a coordinate from 0 to 2",
        ),
        (
            "version 1\n0\tt.map\t4\t3\t0\t0\t3\t0\t-1\n".to_string(),
            2,
            Some("optimal"),
            "found `-1`",
        ),
        (
            "version 1\n0\tt.map\t4\t0\t0\t0\t3\t0\t3\n".to_string(),
            2,
            Some("height"),
            "expected at least 1 cell",
        ),
        (format!("{ok}\n"), 1, None, "expected `version 1`"),
    ];
    for (i, (text, line, field, says)) in cases.iter().enumerate() {
        let p = write(&dir, &format!("bad{i}.map.scen"), text);
        let e = load_scen(&p).unwrap_err();
        assert_names(&e, &p, *line, *field, says);
    }
    // Queries that do not fit their map: the error names the scenario file.
    let map = write(
        &dir,
        "t.map",
        "type octile\nheight 3\nwidth 4\nmap\n....\n.@..\n....\n",
    );
    for (text, field, says) in [
        (
            format!("version 1\n{ok}\n0\tt.map\t4\t3\t1\t1\t3\t0\t3\n"),
            "start_x",
            "blocked",
        ),
        (
            format!("version 1\n{ok}\n0\tt.map\t5\t3\t1\t1\t3\t0\t3\n"),
            "width",
            "expected the map's width, 4, found 5",
        ),
    ] {
        let scen = write(&dir, "t.map.scen", &text);
        let e = run_scen(&scen, Some(&map), RunOptions::default()).unwrap_err();
        assert_names(&e, &scen, 3, Some(field), says);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
