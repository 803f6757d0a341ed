//! Bad scenario files: each gets an error naming the file, the line and
//! column of the offending key or value, the field's path, and what was
//! expected. Nothing panics, whatever the bytes.
//!
//! Expected positions are computed from each test's own text (the line that
//! holds a marker, the column where the marker starts), so that the tests
//! follow the text when it is edited.

use crate::support::proptest_config;
use proptest::prelude::*;
use skyroute_core::scenario::{CASE1_TOML, LoadError, Scenario};

/// A small valid scenario: a 10 x 10 grid of 2 nmi cells, start at the
/// south-west corner cell, goal at the north-east one.
const BASE: &str = r#"name = "test"

[grid]
cols = 10
rows = 10
cell_nmi = 2.0

[aircraft]
start = [1.0, 1.0]
goal = [19.0, 19.0]
speed_kt = 450.0

[limits]
amax_deg = 45.0
"#;

const FILE: &str = "bad.toml";

/// `BASE` with one piece of text replaced (which must be there).
fn with(old: &str, new: &str) -> String {
    assert!(BASE.contains(old), "`{old}` is not in BASE");
    BASE.replacen(old, new, 1)
}

/// `BASE` with text appended.
fn plus(extra: &str) -> String {
    format!("{BASE}{extra}")
}

/// The line and column (1-based, in characters) of byte `offset`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// Where `marker` first occurs in `text`.
fn at(text: &str, marker: &str) -> (usize, usize) {
    let i = text
        .find(marker)
        .unwrap_or_else(|| panic!("`{marker}` is not in the text"));
    line_col(text, i)
}

/// Where `marker` first occurs after the first occurrence of `after`.
fn at_after(text: &str, after: &str, marker: &str) -> (usize, usize) {
    let a = text
        .find(after)
        .unwrap_or_else(|| panic!("`{after}` is not in the text"));
    let i = text[a..]
        .find(marker)
        .unwrap_or_else(|| panic!("`{marker}` is not after `{after}`"));
    line_col(text, a + i)
}

fn load_err(text: &str) -> LoadError {
    match Scenario::from_toml(FILE, text) {
        Ok(_) => panic!("expected an error, the scenario loaded:\n{text}"),
        Err(e) => e,
    }
}

/// Loads `text`, expects an error for `field` at `pos` whose message says
/// what was expected, and returns it.
#[track_caller]
fn check(text: &str, field: Option<&str>, pos: (usize, usize)) -> LoadError {
    let e = load_err(text);
    assert_eq!(e.file, FILE, "{e}");
    assert_eq!(e.field.as_deref(), field, "{e}");
    assert_eq!((e.line, e.column), pos, "{e}\n{text}");
    assert!(e.message.contains("expected"), "{e}");
    assert!(!e.to_string().contains('\n'), "{e}");
    e
}

fn load(text: &str) -> Scenario {
    Scenario::from_toml(FILE, text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

// ---------------------------------------------------------------------------
// Syntax.

#[test]
fn syntax_error_points_at_the_bad_token() {
    let text = with("cols = 10", "cols = = 10");
    check(&text, None, at_after(&text, "cols =", "= 10"));
}

#[test]
fn unclosed_table_header() {
    let text = with("[limits]", "[limits");
    let e = check(&text, None, at_after(&text, "[limits", "\n"));
    assert!(e.message.contains("`]`"), "{e}");
}

#[test]
fn unclosed_inline_table() {
    let text = plus("\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [6.0, 6.0]\n");
    let e = load_err(&text);
    assert_eq!(e.line, at(&text, "rect =").0, "{e}");
    assert!(e.message.contains("expected"), "{e}");
}

#[test]
fn duplicate_key_names_the_key() {
    let text = plus("amax_deg = 30.0\n");
    let e = check(&text, Some("limits.amax_deg"), at(&text, "amax_deg = 30.0"));
    assert!(e.message.contains("`amax_deg`"), "{e}");
}

#[test]
fn duplicate_key_in_an_array_of_tables() {
    let text = plus(concat!(
        "\n[[restricted]]\nname = \"A\"\ncells = [[4, 4]]\n",
        "\n[[restricted]]\nname = \"B\"\ncells = [[5, 5]]\ncells = [[6, 6]]\n",
    ));
    check(&text, Some("restricted[1].cells"), at(&text, "cells = [[6"));
}

#[test]
fn duplicate_dotted_key() {
    let text = plus("\n[cost]\nturn_weight = 0.1\n\n[search]\nx.y = 1\nx.y = 2\n");
    let e = load_err(&text);
    assert_eq!(e.field.as_deref(), Some("search.x.y"), "{e}");
    assert_eq!(e.line, at(&text, "x.y = 2").0, "{e}");
}

#[test]
fn duplicate_table() {
    let text = plus("\n[grid]\n");
    check(&text, Some("grid"), at_after(&text, "45.0", "grid"));
}

#[test]
fn duplicate_key_in_an_inline_table() {
    let text = plus("\n[[restricted]]\ncircle = { center = [9.0, 9.0], center = [1.0, 1.0] }\n");
    // The document does not parse, so the field is not known.
    check(&text, None, at(&text, "center = [1.0"));
}

#[test]
fn empty_file_lacks_the_name() {
    let e = check("", Some("name"), (1, 1));
    assert!(e.message.contains("`name`"), "{e}");
}

#[test]
fn non_utf8_bytes_are_placed() {
    let mut bytes = BASE.as_bytes().to_vec();
    let i = BASE.find("test").unwrap() + 2;
    bytes[i] = 0xFF;
    let e = Scenario::from_bytes(FILE, &bytes).unwrap_err();
    assert_eq!(e.file, FILE);
    assert_eq!(e.field, None);
    assert_eq!((e.line, e.column), line_col(BASE, i), "{e}");
    assert!(e.message.contains("expected UTF-8"), "{e}");
    assert!(e.message.contains("0xFF"), "{e}");
}

#[test]
fn control_character_in_a_string() {
    let text = with("name = \"test\"", "name = \"te\u{1}st\"");
    let e = load_err(&text);
    assert_eq!(e.line, 1, "{e}");
    assert!(e.message.contains("expected"), "{e}");
    assert!(!e.to_string().contains('\u{1}'), "{e}");
}

// ---------------------------------------------------------------------------
// Keys and types (the serde pass).

#[test]
fn misspelled_top_level_key() {
    let text = with("name = \"test\"", "nmae = \"test\"");
    let e = check(&text, Some("nmae"), at(&text, "nmae"));
    assert!(e.message.contains("`name`"), "{e}");
}

#[test]
fn misspelled_key_in_a_table() {
    let text = with("amax_deg", "amax_dg");
    let e = check(&text, Some("limits.amax_dg"), at(&text, "amax_dg"));
    assert!(e.message.contains("`amax_deg`"), "{e}");
}

#[test]
fn misspelled_key_in_an_inline_table() {
    let text = plus("\n[[restricted]]\ncircle = { centre = [5.0, 5.0], radius_nmi = 2.0 }\n");
    let e = check(
        &text,
        Some("restricted[0].circle.centre"),
        at(&text, "centre"),
    );
    assert!(e.message.contains("`center`"), "{e}");
}

#[test]
fn misspelled_key_in_the_second_of_an_array_of_tables() {
    let text = plus(concat!(
        "\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
        "\n[[restricted]]\nshape = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
    ));
    check(&text, Some("restricted[1].shape"), at(&text, "shape ="));
}

#[test]
fn misspelled_key_in_an_update_weather() {
    let text = plus(concat!(
        "\n[[update]]\nat_s = 60.0\n",
        "\n[[update.weather]]\ncircle = { center = [9.0, 9.0], radius_nmi = 1.0 }\nvelocity = [1.0, 0.0]\n",
    ));
    let e = check(
        &text,
        Some("update[0].weather[0].velocity"),
        at(&text, "velocity ="),
    );
    assert!(e.message.contains("`velocity_kt`"), "{e}");
}

#[test]
fn wrong_type() {
    let text = with("speed_kt = 450.0", "speed_kt = \"fast\"");
    check(&text, Some("aircraft.speed_kt"), at(&text, "\"fast\""));
}

#[test]
fn wrong_type_in_an_array() {
    let text = with("start = [1.0, 1.0]", "start = [1.0, \"one\"]");
    check(&text, Some("aircraft.start[1]"), at(&text, "\"one\""));
}

#[test]
fn wrong_type_in_an_inline_table() {
    let text = plus("\n[[restricted]]\ncircle = { center = [5.0, 5.0], radius_nmi = \"two\" }\n");
    check(
        &text,
        Some("restricted[0].circle.radius_nmi"),
        at(&text, "\"two\""),
    );
}

#[test]
fn wrong_type_in_a_track_point() {
    let text = plus("\n[[traffic]]\ntrack = [[0.0, 0.0, 0.0], [1.0, 1.0, \"late\"]]\n");
    check(&text, Some("traffic[0].track[1][2]"), at(&text, "\"late\""));
}

#[test]
fn point_of_the_wrong_length() {
    let text = with("start = [1.0, 1.0]", "start = [1.0]");
    let e = check(&text, Some("aircraft.start"), at(&text, "[1.0]"));
    assert!(e.message.contains("length 2"), "{e}");
}

#[test]
fn fractional_cell_count() {
    let text = with("cols = 10", "cols = 10.5");
    check(&text, Some("grid.cols"), at(&text, "10.5"));
}

#[test]
fn unknown_area_kind() {
    let text = plus(
        "\n[[restricted]]\nkind = \"forbidden\"\nrect = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
    );
    let e = check(
        &text,
        Some("restricted[0].kind"),
        at(&text, "\"forbidden\""),
    );
    assert!(e.message.contains("`prohibited`"), "{e}");
}

#[test]
fn integers_are_numbers() {
    let s = load(&with("amax_deg = 45.0", "amax_deg = 45"));
    assert_eq!(s.limits.amax_deg, 45.0);
}

#[test]
fn missing_field_in_a_table() {
    let text = with("cell_nmi = 2.0\n", "");
    let e = check(&text, Some("grid.cell_nmi"), at(&text, "[grid]"));
    assert!(e.message.contains("`cell_nmi`"), "{e}");
}

#[test]
fn missing_table() {
    let text = with("[limits]\namax_deg = 45.0\n", "");
    check(&text, Some("limits"), (1, 1));
}

#[test]
fn missing_field_in_an_inline_table() {
    let text = plus("\n[[restricted]]\ncircle = { center = [5.0, 5.0] }\n");
    check(
        &text,
        Some("restricted[0].circle.radius_nmi"),
        at(&text, "{ center"),
    );
}

#[test]
fn missing_field_in_an_array_of_tables() {
    let text = plus("\n[[update]]\nat_s = 60.0\n\n[[update]]\ntraffic = []\n");
    check(
        &text,
        Some("update[1].at_s"),
        at_after(&text, "at_s = 60.0", "[[update]]"),
    );
}

#[test]
fn quoted_key_stays_on_one_line() {
    let text = with("[limits]", "[limits]\n\"amax\\ndeg\" = 1.0");
    let e = check(&text, Some("limits.\"amax\\ndeg\""), at(&text, "\"amax"));
    assert!(!e.to_string().contains('\n'), "{e}");
}

// ---------------------------------------------------------------------------
// Values (the validation pass).

#[test]
fn nan_speed() {
    let text = with("speed_kt = 450.0", "speed_kt = nan");
    let e = check(&text, Some("aircraft.speed_kt"), at(&text, "nan"));
    assert!(e.message.contains("finite"), "{e}");
}

#[test]
fn infinite_turn_limit() {
    let text = with("amax_deg = 45.0", "amax_deg = inf");
    check(&text, Some("limits.amax_deg"), at(&text, "inf"));
}

#[test]
fn nan_in_an_inline_table_array() {
    let text = plus("\n[[restricted]]\ncircle = { center = [1.0, nan], radius_nmi = 2.0 }\n");
    check(
        &text,
        Some("restricted[0].circle.center[1]"),
        at(&text, "nan"),
    );
}

#[test]
fn infinite_track_coordinate() {
    let text = plus("\n[[traffic]]\ntrack = [[0.0, 0.0, 0.0], [-inf, 1.0, 10.0]]\n");
    check(&text, Some("traffic[0].track[1][0]"), at(&text, "-inf"));
}

#[test]
fn nan_in_a_gate() {
    let text = with("goal = [19.0, 19.0]", "goal = [nan, 19.0]");
    check(&text, Some("aircraft.goal[0]"), at(&text, "nan"));
}

#[test]
fn zero_cell_size() {
    let text = with("cell_nmi = 2.0", "cell_nmi = 0.0");
    let e = check(&text, Some("grid.cell_nmi"), at(&text, "0.0"));
    assert!(e.message.contains("greater than 0"), "{e}");
}

#[test]
fn zero_columns() {
    let text = with("cols = 10", "cols = 0");
    check(&text, Some("grid.cols"), at(&text, "0\n"));
}

#[test]
fn negative_rows() {
    let text = with("rows = 10", "rows = -3");
    check(&text, Some("grid.rows"), at(&text, "-3"));
}

#[test]
fn negative_speed() {
    let text = with("speed_kt = 450.0", "speed_kt = -450.0");
    check(&text, Some("aircraft.speed_kt"), at(&text, "-450.0"));
}

#[test]
fn zero_radius() {
    let text = plus("\n[[restricted]]\ncircle = { center = [9.0, 9.0], radius_nmi = 0.0 }\n");
    check(
        &text,
        Some("restricted[0].circle.radius_nmi"),
        at_after(&text, "radius_nmi", "0.0"),
    );
}

#[test]
fn negative_radius_in_an_update() {
    let text = plus(concat!(
        "\n[[update]]\nat_s = 60.0\n",
        "\n[[update.weather]]\ncircle = { center = [9.0, 9.0], radius_nmi = -2.0 }\n",
    ));
    check(
        &text,
        Some("update[0].weather[0].circle.radius_nmi"),
        at(&text, "-2.0"),
    );
}

#[test]
fn negative_margin() {
    let text = plus(
        "\n[[weather]]\ncircle = { center = [9.0, 9.0], radius_nmi = 1.0 }\nmargin_nmi = -1.0\n",
    );
    check(&text, Some("weather[0].margin_nmi"), at(&text, "-1.0"));
}

#[test]
fn zero_time_step() {
    let text = plus("\n[search]\ntime_step_s = 0.0\n");
    check(
        &text,
        Some("search.time_step_s"),
        at_after(&text, "time_step_s", "0.0"),
    );
}

#[test]
fn turn_limit_above_180() {
    let text = with("amax_deg = 45.0", "amax_deg = 180.5");
    let e = check(&text, Some("limits.amax_deg"), at(&text, "180.5"));
    assert!(e.message.contains("0 to 180"), "{e}");
}

#[test]
fn turn_limit_below_0() {
    let text = with("amax_deg = 45.0", "amax_deg = -1.0");
    check(&text, Some("limits.amax_deg"), at(&text, "-1.0"));
}

#[test]
fn turn_limits_0_and_180_are_fine() {
    load(&with("amax_deg = 45.0", "amax_deg = 0.0"));
    load(&with("amax_deg = 45.0", "amax_deg = 180.0"));
}

#[test]
fn bad_neighborhood() {
    let text = plus("\n[search]\nneighborhood = 12\n");
    let e = check(&text, Some("search.neighborhood"), at(&text, "12"));
    assert!(e.message.contains("8, 16 or 32"), "{e}");
}

#[test]
fn too_many_time_slots() {
    let text = plus("\n[search]\ntime_slots = 1000\n");
    check(&text, Some("search.time_slots"), at(&text, "1000"));
}

#[test]
fn oversized_grid() {
    let text = with("cols = 10", "cols = 5000");
    let e = check(&text, Some("grid.cols"), at(&text, "5000"));
    assert!(e.message.contains("4096"), "{e}");
}

#[test]
fn grid_side_beyond_u32() {
    let text = with("rows = 10", "rows = 99999999999");
    check(&text, Some("grid.rows"), at(&text, "99999999999"));
}

// ---------------------------------------------------------------------------
// Shapes.

#[test]
fn rect_entirely_outside_the_area() {
    let text = plus(concat!(
        "\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
        "\n[[restricted]]\nname = \"far\"\nrect = { min = [50.0, 50.0], max = [60.0, 60.0] }\n",
    ));
    let e = check(
        &text,
        Some("restricted[1]"),
        at_after(&text, "max = [6.0", "[[restricted]]"),
    );
    assert!(e.message.contains("outside"), "{e}");
}

#[test]
fn circle_entirely_outside_the_area() {
    let text = plus("\n[[restricted]]\ncircle = { center = [-5.0, 10.0], radius_nmi = 4.0 }\n");
    check(&text, Some("restricted[0]"), at(&text, "[[restricted]]"));
}

#[test]
fn polygon_entirely_outside_the_area() {
    let text = plus("\n[[restricted]]\npolygon = [[30.0, 0.0], [40.0, 0.0], [35.0, 5.0]]\n");
    check(&text, Some("restricted[0]"), at(&text, "[[restricted]]"));
}

#[test]
fn shape_on_the_edge_of_the_area_is_fine() {
    let s = load(&plus(
        "\n[[restricted]]\ncircle = { center = [24.0, 10.0], radius_nmi = 4.0 }\n",
    ));
    assert_eq!(s.restricted.len(), 1);
}

#[test]
fn polygon_of_two_points() {
    let text = plus("\n[[restricted]]\npolygon = [[5.0, 5.0], [8.0, 8.0]]\n");
    let e = check(&text, Some("restricted[0].polygon"), at(&text, "[[5.0"));
    assert!(e.message.contains("at least 3"), "{e}");
}

#[test]
fn polygon_on_a_line() {
    let text = plus("\n[[restricted]]\npolygon = [[5.0, 5.0], [6.0, 6.0], [8.0, 8.0]]\n");
    check(&text, Some("restricted[0].polygon"), at(&text, "[[5.0"));
}

#[test]
fn polygon_whose_edges_cross() {
    let text =
        plus("\n[[restricted]]\npolygon = [[5.0, 5.0], [8.0, 8.0], [8.0, 5.0], [5.0, 8.0]]\n");
    check(&text, Some("restricted[0].polygon"), at(&text, "[[5.0"));
}

#[test]
fn rect_with_max_not_above_min() {
    let text = plus("\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [8.0, 5.0] }\n");
    let e = check(&text, Some("restricted[0].rect.max"), at(&text, "[8.0"));
    assert!(e.message.contains("greater than min"), "{e}");
}

#[test]
fn cells_entry_outside_the_grid() {
    let text = plus("\n[[restricted]]\ncells = [[4, 4], [10, 3]]\n");
    let e = check(&text, Some("restricted[0].cells[1]"), at(&text, "[10, 3]"));
    assert!(e.message.contains("col < 10"), "{e}");
}

#[test]
fn no_cells() {
    let text = plus("\n[[restricted]]\ncells = []\n");
    check(&text, Some("restricted[0].cells"), at(&text, "[]"));
}

#[test]
fn two_shapes_at_once() {
    let text = plus(concat!(
        "\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
        "circle = { center = [9.0, 9.0], radius_nmi = 1.0 }\n",
    ));
    let e = check(
        &text,
        Some("restricted[0].circle"),
        at_after(&text, "circle =", "{"),
    );
    assert!(e.message.contains("rect and circle"), "{e}");
}

#[test]
fn no_shape() {
    let text = plus("\n[[restricted]]\nname = \"nothing\"\n");
    let e = check(&text, Some("restricted[0]"), at(&text, "[[restricted]]"));
    assert!(e.message.contains("found none"), "{e}");
}

#[test]
fn error_in_an_inline_array_of_tables() {
    let text = BASE.replacen(
        "name = \"test\"\n",
        concat!(
            "name = \"test\"\n",
            "restricted = [\n",
            "  { rect = { min = [5.0, 5.0], max = [6.0, 6.0] } },\n",
            "  { circle = { center = [9.0, inf], radius_nmi = 1.0 } },\n",
            "]\n",
        ),
        1,
    );
    check(
        &text,
        Some("restricted[1].circle.center[1]"),
        at(&text, "inf"),
    );
}

#[test]
fn columns_count_characters() {
    let text = BASE.replacen(
        "name = \"test\"\n",
        "name = \"test\"\ntraffic = [{ callsign = \"ÆØÅ\", position = [1.0, nan] }]\n",
        1,
    );
    check(&text, Some("traffic[0].position[1]"), at(&text, "nan"));
}

// ---------------------------------------------------------------------------
// Gates.

#[test]
fn gate_outside_the_area() {
    let text = with("goal = [19.0, 19.0]", "goal = [25.0, 1.0]");
    let e = check(&text, Some("aircraft.goal"), at(&text, "[25.0"));
    assert!(e.message.contains("inside the area"), "{e}");
}

#[test]
fn start_inside_an_obstacle() {
    let text =
        plus("\n[[restricted]]\nname = \"P-1\"\nrect = { min = [0.0, 0.0], max = [3.0, 3.0] }\n");
    let e = check(&text, Some("aircraft.start"), at(&text, "[1.0, 1.0]"));
    assert!(e.message.contains("`P-1`"), "{e}");
}

#[test]
fn goal_inside_a_map_obstacle() {
    let text = with(
        "cell_nmi = 2.0\n",
        "cell_nmi = 2.0\nmap = \"\"\"\n.........#\n..........\n..........\n..........\n..........\n..........\n..........\n..........\n..........\n..........\n\"\"\"\n",
    );
    let e = check(&text, Some("aircraft.goal"), at(&text, "[19.0, 19.0]"));
    assert!(e.message.contains("`map`"), "{e}");
}

#[test]
fn gate_in_weather_at_t0() {
    let text =
        plus("\n[[weather]]\nname = \"Cb\"\ncircle = { center = [2.0, 2.0], radius_nmi = 3.0 }\n");
    let e = check(&text, Some("aircraft.start"), at(&text, "[1.0, 1.0]"));
    assert!(e.message.contains("weather `Cb`"), "{e}");
}

#[test]
fn start_equal_to_goal_is_a_zero_length_route() {
    let s = load(&with("goal = [19.0, 19.0]", "goal = [1.0, 1.0]"));
    assert_eq!(s.aircraft.start, s.aircraft.goal);
    let rules = skyroute_core::rules::Rules::for_scenario(&s);
    let plan = skyroute_core::plan::plan(&rules, false).expect("a small grid");
    let route = plan.route.expect("a route");
    assert_eq!(route.cells.len(), 1);
    assert_eq!(route.cost, 0.0);
}

// ---------------------------------------------------------------------------
// Weather and traffic.

#[test]
fn weather_entirely_outside() {
    let text = plus("\n[[weather]]\ncircle = { center = [40.0, 40.0], radius_nmi = 3.0 }\n");
    let e = check(&text, Some("weather[0]"), at(&text, "[[weather]]"));
    assert!(e.message.contains("outside"), "{e}");
}

#[test]
fn moving_weather_outside_may_drift_in() {
    let s = load(&plus(
        "\n[[weather]]\ncircle = { center = [40.0, 10.0], radius_nmi = 3.0 }\nvelocity_kt = [-30.0, 0.0]\n",
    ));
    assert_eq!(s.weather.len(), 1);
}

#[test]
fn track_times_that_do_not_increase() {
    let text = plus(concat!(
        "\n[[traffic]]\nposition = [5.0, 5.0]\nvelocity_kt = [0.0, 100.0]\n",
        "\n[[traffic]]\ntrack = [[0.0, 0.0, 0.0], [1.0, 1.0, 10.0], [2.0, 2.0, 5.0]]\n",
    ));
    let e = check(&text, Some("traffic[1].track[2][2]"), at(&text, "5.0]]"));
    assert!(e.message.contains("increase"), "{e}");
}

#[test]
fn track_times_that_repeat() {
    let text = plus("\n[[traffic]]\ntrack = [[0.0, 0.0, 10.0], [1.0, 1.0, 10.0]]\n");
    check(&text, Some("traffic[0].track[1][2]"), at(&text, "10.0]]"));
}

#[test]
fn track_error_in_an_update() {
    let text = plus(concat!(
        "\n[[update]]\nat_s = 60.0\n",
        "traffic = [{ callsign = \"X\", track = [[0.0, 0.0, 70.0], [1.0, 1.0, 65.0]] }]\n",
    ));
    check(
        &text,
        Some("update[0].traffic[0].track[1][2]"),
        at(&text, "65.0"),
    );
}

#[test]
fn empty_track() {
    let text = plus("\n[[traffic]]\ntrack = []\n");
    check(&text, Some("traffic[0].track"), at(&text, "[]"));
}

#[test]
fn traffic_with_position_and_track() {
    let text = plus("\n[[traffic]]\nposition = [5.0, 5.0]\ntrack = [[0.0, 0.0, 0.0]]\n");
    let e = check(&text, Some("traffic[0].track"), at(&text, "[[0.0"));
    assert!(e.message.contains("both"), "{e}");
}

#[test]
fn traffic_with_neither_position_nor_track() {
    let text = plus("\n[[traffic]]\ncallsign = \"X\"\n");
    check(&text, Some("traffic[0]"), at(&text, "[[traffic]]"));
}

#[test]
fn traffic_with_a_track_and_a_velocity() {
    let text = plus("\n[[traffic]]\ntrack = [[0.0, 0.0, 0.0]]\nvelocity_kt = [1.0, 0.0]\n");
    check(
        &text,
        Some("traffic[0].velocity_kt"),
        at(&text, "[1.0, 0.0]"),
    );
}

#[test]
fn negative_update_time() {
    let text = plus("\n[[update]]\nat_s = -5.0\n");
    check(&text, Some("update[0].at_s"), at(&text, "-5.0"));
}

// ---------------------------------------------------------------------------
// The map layer.

/// `BASE` with a map layer of the given rows (each followed by a newline).
fn with_map(rows: &[&str]) -> String {
    let mut map = String::from("cell_nmi = 2.0\nmap = \"\"\"\n");
    for r in rows {
        map.push_str(r);
        map.push('\n');
    }
    map.push_str("\"\"\"\n");
    with("cell_nmi = 2.0\n", &map)
}

const FREE: &str = "..........";

#[test]
fn map_bad_character() {
    let mut rows = [FREE; 10];
    rows[2] = "....x.....";
    let text = with_map(&rows);
    let e = check(&text, Some("grid.map"), at(&text, "x....."));
    assert!(e.message.contains("`x`"), "{e}");
}

#[test]
fn map_bad_character_with_crlf_line_ends() {
    let mut rows = [FREE; 10];
    rows[3] = "...?......";
    let text = with_map(&rows).replace('\n', "\r\n");
    check(&text, Some("grid.map"), at(&text, "?"));
}

#[test]
fn map_bad_character_after_a_multibyte_one() {
    let mut rows = [FREE; 10];
    rows[4] = "é.........";
    let text = with_map(&rows);
    let e = check(&text, Some("grid.map"), at(&text, "é"));
    assert!(e.message.contains("`é`"), "{e}");
}

#[test]
fn map_indented_rows_and_comments_are_fine() {
    let mut rows = [FREE; 10];
    rows[0] = "  #......... north edge";
    rows[9] = "  .........~";
    let s = load(&with_map(&rows));
    assert_eq!(s.restricted.len(), 1);
    assert_eq!(s.weather.len(), 1);
}

#[test]
fn map_in_a_literal_string() {
    let mut rows = [FREE; 10];
    rows[1] = "...*......";
    let text = with_map(&rows).replace("\"\"\"", "'''");
    check(&text, Some("grid.map"), at(&text, "*"));
}

#[test]
fn map_with_too_few_rows() {
    let text = with_map(&[FREE; 9]);
    let e = check(&text, Some("grid.map"), at_after(&text, FREE, "\"\"\""));
    assert!(e.message.contains("expected 10 map rows"), "{e}");
}

#[test]
fn map_with_too_many_rows() {
    let mut rows = vec![FREE; 10];
    rows.push("#.........");
    let text = with_map(&rows);
    let e = check(&text, Some("grid.map"), at(&text, "#"));
    assert!(e.message.contains("found 11"), "{e}");
}

#[test]
fn map_row_too_long() {
    let mut rows = [FREE; 10];
    rows[5] = "..........#";
    let text = with_map(&rows);
    let e = check(&text, Some("grid.map"), at(&text, "#"));
    assert!(e.message.contains("map row 6"), "{e}");
}

#[test]
fn map_row_too_short() {
    let mut rows = [FREE; 10];
    rows[6] = "........#";
    let text = with_map(&rows);
    let e = check(&text, Some("grid.map"), at_after(&text, "........#", "\n"));
    assert!(e.message.contains("found 9"), "{e}");
}

// ---------------------------------------------------------------------------
// The error's Display and files.

#[test]
fn display_is_one_line() {
    let text = plus("\n[[restricted]]\ncircle = { center = [1.0, nan], radius_nmi = 2.0 }\n");
    let e = load_err(&text);
    let (line, col) = at(&text, "nan");
    assert_eq!(
        e.to_string(),
        format!(
            "bad.toml:{line}:{col}: field `restricted[0].circle.center[1]`: expected a finite number, found NaN"
        )
    );
}

#[test]
fn display_without_a_field() {
    let text = with("cols = 10", "cols = = 10");
    let e = load_err(&text);
    let (line, col) = at_after(&text, "cols =", "= 10");
    assert_eq!(
        e.to_string(),
        format!("bad.toml:{line}:{col}: {}", e.message)
    );
}

#[test]
fn load_names_the_path() {
    let dir = std::env::temp_dir().join(format!("skyroute-scenario-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, with("amax_deg = 45.0", "amax_deg = 200.0")).unwrap();
    let e = Scenario::load(&path).unwrap_err();
    assert_eq!(e.file, path.display().to_string());
    assert_eq!(e.field.as_deref(), Some("limits.amax_deg"));
    assert!(
        e.to_string().starts_with(&format!("{}:", path.display())),
        "{e}"
    );

    let missing = dir.join("missing.toml");
    let e = Scenario::load(&missing).unwrap_err();
    assert_eq!((e.line, e.column, e.field.as_deref()), (0, 0, None));
    assert!(
        e.to_string()
            .starts_with(&format!("{}: ", missing.display())),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------
// Round trips.

/// A scenario with every shape kind, a map layer, moving weather, linear and
/// track traffic, and forecast updates.
const FULL: &str = r#"name = "full"
description = """
Every feature of the format."""

[grid]
cols = 10
rows = 8
cell_nmi = 2.5
map = """
..........
....#.....
....#.....
..........
.......~~.
..........
..........
..........
"""

[aircraft]
start = [1.0, 1.0]
goal = [24.0, 19.0]
speed_kt = 420.0
initial_heading_deg = -90.0

[limits]
amax_deg = 60.0
dmax_nmi = 12.5
separation_nmi = 3.0

[cost]
turn_weight = 0.015
deviation_weight = 0.1

[search]
neighborhood = 32
time_step_s = 7.5
time_slots = 12

[[restricted]]
name = "P-1"
kind = "prohibited"
rect = { min = [5.0, 12.0], max = [8.0, 14.0] }

[[restricted]]
kind = "danger"
circle = { center = [18.0, 5.0], radius_nmi = 1.5 }

[[restricted]]
name = "R-3"
polygon = [[12.0, 2.0], [15.0, 2.5], [13.0, 6.0]]

[[restricted]]
name = "cells"
cells = [[0, 7], [1, 7]]

[[weather]]
name = "Cb"
circle = { center = [30.0, 10.0], radius_nmi = 2.0 }
velocity_kt = [-25.0, 0.0]
margin_nmi = 0.5

[[weather]]
polygon = [[20.0, 15.0], [22.0, 15.0], [21.0, 17.0]]

[[traffic]]
callsign = "AB123"
position = [25.0, 10.0]
velocity_kt = [-400.0, 0.0]

[[traffic]]
track = [[0.0, 20.0, 0.0], [12.0, 20.0, 100.0], [25.0, 8.0, 250.0]]

[[update]]
at_s = 300.0
traffic = []

[[update]]
at_s = 120.0

[[update.weather]]
name = "Cb"
circle = { center = [28.0, 10.0], radius_nmi = 2.5 }
velocity_kt = [-30.0, 1.0]

[[update.traffic]]
callsign = "AB123"
track = [[20.0, 10.0, 120.0], [10.0, 10.0, 200.0]]
"#;

#[test]
fn full_scenario_loads() {
    let s = load(FULL);
    // Map `#` cells, then the four areas; map `~` cells, then two weathers.
    assert_eq!(s.restricted.len(), 5);
    assert_eq!(s.weather.len(), 3);
    assert_eq!(s.traffic.len(), 2);
    assert_eq!(s.updates.len(), 2);
    assert_eq!(s.updates[0].at_s, 120.0);
    assert_eq!(s.aircraft.initial_heading_deg, Some(270.0));
}

#[test]
fn round_trip_full() {
    let s = load(FULL);
    let again = Scenario::from_toml("again.toml", &s.to_toml())
        .unwrap_or_else(|e| panic!("{e}\n{}", s.to_toml()));
    assert_eq!(again, s);
}

#[test]
fn round_trip_case1() {
    let s = load(CASE1_TOML);
    let again = Scenario::from_toml("again.toml", &s.to_toml())
        .unwrap_or_else(|e| panic!("{e}\n{}", s.to_toml()));
    assert_eq!(again, s);
}

// ---------------------------------------------------------------------------
// Nothing panics.

fn lines_of(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b == b'\n').count() + 1
}

/// Loads arbitrary bytes; an error must lie within the text.
fn load_anything(bytes: &[u8]) -> Result<(), TestCaseError> {
    match Scenario::from_bytes(FILE, bytes) {
        Ok(_) => {}
        Err(e) => {
            prop_assert_eq!(&e.file, FILE);
            prop_assert!(e.line >= 1, "{}", e);
            prop_assert!(e.line <= lines_of(bytes) + 1, "{}", e);
            prop_assert!(e.column >= 1, "{}", e);
            prop_assert!(!e.message.is_empty());
            prop_assert!(!e.to_string().contains('\n'), "{}", e);
        }
    }
    Ok(())
}

#[derive(Clone, Debug)]
enum Mutation {
    Flip(usize, u8),
    Delete(usize, usize),
    Insert(usize, u8),
    DuplicateLine(usize),
    DeleteLine(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Flip(i, b)),
        (any::<usize>(), 1usize..8).prop_map(|(i, n)| Mutation::Delete(i, n)),
        (
            any::<usize>(),
            prop::sample::select(b"[]{}=,\"'.#~\n -0123456789naif".to_vec())
        )
            .prop_map(|(i, b)| Mutation::Insert(i, b)),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        any::<usize>().prop_map(Mutation::DeleteLine),
    ]
}

fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
    if bytes.is_empty() {
        return;
    }
    let n = bytes.len();
    let line_range = |bytes: &[u8], k: usize| {
        let starts: Vec<usize> = std::iter::once(0)
            .chain(
                bytes
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| **b == b'\n')
                    .map(|(i, _)| i + 1),
            )
            .filter(|&i| i < bytes.len())
            .collect();
        let s = starts[k % starts.len()];
        let e = bytes[s..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |p| s + p + 1);
        s..e
    };
    match *m {
        Mutation::Flip(i, b) => bytes[i % n] ^= b,
        Mutation::Delete(i, k) => {
            let s = i % n;
            bytes.drain(s..(s + k).min(n));
        }
        Mutation::Insert(i, b) => bytes.insert(i % (n + 1), b),
        Mutation::DuplicateLine(k) => {
            let r = line_range(bytes, k);
            let line = bytes[r.clone()].to_vec();
            bytes.splice(r.end..r.end, line);
        }
        Mutation::DeleteLine(k) => {
            let r = line_range(bytes, k);
            bytes.drain(r);
        }
    }
}

proptest! {
    #![proptest_config(proptest_config(256, 16384))]
    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        load_anything(&bytes)?;
    }

    #[test]
    fn arbitrary_text_never_panics(text in "[a-z_\\[\\]{}=,.\"' \n0-9#~-]{0,300}") {
        load_anything(text.as_bytes())?;
    }

    #[test]
    fn mutated_scenarios_never_panic(
        base in prop::sample::select(vec![FULL, CASE1_TOML, BASE]),
        mutations in prop::collection::vec(mutation(), 1..6),
    ) {
        let mut bytes = base.as_bytes().to_vec();
        for m in &mutations {
            apply(&mut bytes, m);
        }
        load_anything(&bytes)?;
    }
}
