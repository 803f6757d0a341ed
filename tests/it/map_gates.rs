//! A `.map` planned on its own takes its gates from the last query of the
//! `.scen` beside it: a query that does not fit the map, or whose start or
//! goal is blocked, is an error naming the `.scen` line and field (exit 2),
//! never a panic or a route that starts inside a wall; so is a map with no
//! free cell.

use crate::support::TempDir;
use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skyroute"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

/// A 4 x 4 map with one wall cell at (1, 1), and a `.scen` of one query.
fn map_with_query(dir: &Path, rows: [&str; 4], query: &str) {
    let map = format!("type octile\nheight 4\nwidth 4\nmap\n{}\n", rows.join("\n"));
    std::fs::write(dir.join("tiny.map"), map).unwrap();
    std::fs::write(dir.join("tiny.map.scen"), format!("version 1\n{query}\n")).unwrap();
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn a_query_that_does_not_fit_the_map_is_an_error_naming_the_scen_line() {
    let dir = TempDir::new("map-gates");
    let rows = ["....", ".@..", "....", "...."];
    let cases = [
        // The .scen says the map is 100 x 100, with a start at (50, 50).
        (
            "0\ttiny.map\t100\t100\t50\t50\t2\t2\t3.0",
            "width",
            "expected the map's width, 4",
        ),
        (
            "0\ttiny.map\t4\t4\t0\t7\t2\t2\t3.0",
            "start_y",
            "from 0 to 3 (height 4), found 7",
        ),
        (
            "0\ttiny.map\t4\t4\t0\t0\t9\t2\t3.0",
            "goal_x",
            "from 0 to 3 (width 4), found 9",
        ),
        // A start on the wall.
        (
            "0\ttiny.map\t4\t4\t1\t1\t3\t3\t2.8",
            "start_x",
            "expected a free cell, found (1, 1) blocked",
        ),
    ];
    for (query, field, says) in cases {
        map_with_query(dir.path(), rows, query);
        for command in ["plan", "render"] {
            let out = run(&[command, "tiny.map"], dir.path());
            let err = stderr(&out);
            assert_eq!(out.status.code(), Some(2), "{command} {query}: {err}");
            assert!(
                err.contains("tiny.map.scen:2") && err.contains(field) && err.contains(says),
                "{command} {query}: {err}"
            );
            assert!(!err.contains("panicked"), "{err}");
        }
    }
    // A query that fits plans.
    map_with_query(
        dir.path(),
        rows,
        "0\ttiny.map\t4\t4\t0\t0\t3\t3\t4.242640687",
    );
    let out = run(&["plan", "tiny.map"], dir.path());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn a_map_with_no_free_cell_or_a_nul_cell_under_a_gate_is_refused() {
    let dir = TempDir::new("map-gates");
    // No free cell: the gates have nowhere to go.
    std::fs::write(
        dir.path().join("walls.map"),
        "type octile\nheight 2\nwidth 2\nmap\n@@\n@@\n",
    )
    .unwrap();
    let out = run(&["plan", "walls.map"], dir.path());
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("walls.map:"), "{err}");
    assert!(err.contains("expected at least one free cell"), "{err}");
    // A NUL byte where the query starts.
    let text = b"type octile\nheight 2\nwidth 3\nmap\n\0..\n...\n";
    std::fs::write(dir.path().join("nul.map"), text).unwrap();
    std::fs::write(
        dir.path().join("nul.map.scen"),
        "version 1\n0\tnul.map\t3\t2\t0\t0\t2\t1\t2.414213562\n",
    )
    .unwrap();
    let out = run(&["plan", "nul.map"], dir.path());
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
