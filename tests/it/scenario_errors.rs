//! Bad scenario files: each gets an error naming the file, the line and
//! column of the offending key or value, the field's path, and what was
//! expected. Nothing panics, whatever the bytes.
//!
//! The bad files are a table, [`CASES`]: each case edits [`BASE`], names
//! the field the error must name, marks the place it must point at, and
//! lists words its message must hold. One checker, [`check`], runs every
//! case and the test reports each one that fails, by name. Places are
//! computed from each case's own text (the line that holds a marker, the
//! column where the marker starts), so that they follow the text when it
//! is edited.
//!
//! The error is read in one place, [`Failure::of`]; `Scenario::from_toml`
//! is called in one place, [`parse`].

use crate::support::proptest_config;
use proptest::prelude::*;
use skyroute_core::error::Error;
use skyroute_core::scenario::{CASE1_TOML, Scenario};
use skyroute_core::search::SearchOptions;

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

// ---------------------------------------------------------------------------
// Reading scenarios and their errors.

/// What a failed load says, as this file reads it.
#[derive(Debug)]
struct Failure {
    file: String,
    /// 1-based; 0 when the error is not about a place in the text.
    line: usize,
    /// 1-based, in characters.
    column: usize,
    field: Option<String>,
    message: String,
    /// The error's Display.
    display: String,
}

impl Failure {
    /// The one place that reads the error type: a scenario error, or a
    /// file that could not be read (no place in a text, no field).
    #[track_caller]
    fn of(e: &Error) -> Failure {
        match e {
            Error::Scenario(l) => Failure {
                file: l.file.clone(),
                line: l.line,
                column: l.column,
                field: l.field.clone(),
                message: l.message.clone(),
                display: e.to_string(),
            },
            Error::Read { path, source } => Failure {
                file: path.display().to_string(),
                line: 0,
                column: 0,
                field: None,
                message: source.to_string(),
                display: e.to_string(),
            },
            other => panic!("expected a scenario error, found {other}"),
        }
    }
}

/// The one place that calls `Scenario::from_toml`.
fn parse(file: &str, text: &str) -> Result<Scenario, Failure> {
    Scenario::from_toml(file, text).map_err(|e| Failure::of(&e))
}

/// `bytes` as a file's contents (which need not be UTF-8).
fn parse_bytes(file: &str, bytes: &[u8]) -> Result<Scenario, Failure> {
    Scenario::from_bytes(file, bytes).map_err(|e| Failure::of(&e))
}

/// `text`, which must load.
fn load(text: &str) -> Scenario {
    parse(FILE, text).unwrap_or_else(|e| panic!("{}\n{text}", e.display))
}

/// `text`, which must not load.
fn load_err(text: &str) -> Failure {
    match parse(FILE, text) {
        Ok(_) => panic!("expected an error, the scenario loaded:\n{text}"),
        Err(e) => e,
    }
}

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

/// A free row of the 10-column grid.
const FREE: &str = "..........";

// ---------------------------------------------------------------------------
// The table of bad files.

/// An edit of the text, applied in order from `BASE`.
#[derive(Clone, Copy, Debug)]
enum Edit {
    /// Replace the first `.0` (which must be there) by `.1`.
    Replace(&'static str, &'static str),
    /// Replace every `.0` by `.1`.
    ReplaceAll(&'static str, &'static str),
    /// Append the text.
    Append(&'static str),
    /// The whole text instead.
    Whole(&'static str),
    /// A map layer (`grid.map`) of `rows` free rows but row `row`, which is
    /// `is`.
    Map {
        rows: usize,
        row: usize,
        is: &'static str,
    },
    /// Overwrite the first byte of the first `.0` with the byte `.1` (not
    /// UTF-8: the text is then loaded as bytes, and markers find it as
    /// U+FFFD, one character as the byte is one column).
    Byte(&'static str, u8),
}
use Edit::{Append, Byte, Map, Replace, ReplaceAll, Whole};

/// Where the error must point.
#[derive(Clone, Copy, Debug)]
enum At {
    /// Where the first `.0` starts.
    Marker(&'static str),
    /// Where the first `.1` after the first `.0` starts.
    After(&'static str, &'static str),
    /// This line and column.
    LineCol(usize, usize),
    /// The line of the first `.0`, whatever the column.
    LineOf(&'static str),
}
use At::{After, LineCol, LineOf, Marker};

/// A bad file and what its error must say.
#[derive(Clone, Copy, Debug)]
struct Case {
    name: &'static str,
    edits: &'static [Edit],
    /// The field's path, `None` when it cannot be known (the document does
    /// not parse).
    field: Option<&'static str>,
    at: At,
    /// Words the message must hold, besides `expected`.
    says: &'static [&'static str],
}

#[rustfmt::skip]
const CASES: &[Case] = &[
    // Syntax.
    // Also the Display without a field: `file:line:column: message`.
    Case { name: "syntax_error_points_at_the_bad_token",
        edits: &[Replace("cols = 10", "cols = = 10")],
        field: None, at: After("cols =", "= 10"), says: &[] },
    Case { name: "unclosed_table_header", edits: &[Replace("[limits]", "[limits")],
        field: None, at: After("[limits", "\n"), says: &["`]`"] },
    // The line; the column is where the parser gives up.
    Case { name: "unclosed_inline_table",
        edits: &[Append("\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [6.0, 6.0]\n")],
        field: None, at: LineOf("rect ="), says: &[] },
    Case { name: "duplicate_key_names_the_key", edits: &[Append("amax_deg = 30.0\n")],
        field: Some("limits.amax_deg"), at: Marker("amax_deg = 30.0"), says: &["`amax_deg`"] },
    Case { name: "duplicate_key_in_an_array_of_tables",
        edits: &[Append(concat!(
            "\n[[restricted]]\nname = \"A\"\ncells = [[4, 4]]\n",
            "\n[[restricted]]\nname = \"B\"\ncells = [[5, 5]]\ncells = [[6, 6]]\n",
        ))],
        field: Some("restricted[1].cells"), at: Marker("cells = [[6"), says: &[] },
    Case { name: "duplicate_dotted_key",
        edits: &[Append("\n[cost]\nturn_weight = 0.1\n\n[search]\nx.y = 1\nx.y = 2\n")],
        field: Some("search.x.y"), at: After("x.y = 2", "y"), says: &[] },
    Case { name: "duplicate_table", edits: &[Append("\n[grid]\n")],
        field: Some("grid"), at: After("45.0", "grid"), says: &[] },
    // The document does not parse, so the field is not known.
    Case { name: "duplicate_key_in_an_inline_table",
        edits: &[Append(
            "\n[[restricted]]\ncircle = { center = [9.0, 9.0], center = [1.0, 1.0] }\n",
        )],
        field: None, at: Marker("center = [1.0"), says: &[] },
    Case { name: "empty_file_lacks_the_name", edits: &[Whole("")],
        field: Some("name"), at: LineCol(1, 1), says: &["`name`"] },
    Case { name: "non_utf8_bytes_are_placed", edits: &[Byte("st\"", 0xFF)],
        field: None, at: Marker("\u{FFFD}"), says: &["expected UTF-8", "0xFF"] },
    Case { name: "control_character_in_a_string",
        edits: &[Replace("name = \"test\"", "name = \"te\u{1}st\"")],
        field: None, at: Marker("\u{1}"), says: &[] },

    // Keys and types (the serde pass).
    Case { name: "misspelled_top_level_key",
        edits: &[Replace("name = \"test\"", "nmae = \"test\"")],
        field: Some("nmae"), at: Marker("nmae"), says: &["`name`"] },
    Case { name: "misspelled_key_in_a_table", edits: &[Replace("amax_deg", "amax_dg")],
        field: Some("limits.amax_dg"), at: Marker("amax_dg"), says: &["`amax_deg`"] },
    Case { name: "misspelled_key_in_an_inline_table",
        edits: &[Append("\n[[restricted]]\ncircle = { centre = [5.0, 5.0], radius_nmi = 2.0 }\n")],
        field: Some("restricted[0].circle.centre"), at: Marker("centre"), says: &["`center`"] },
    Case { name: "misspelled_key_in_the_second_of_an_array_of_tables",
        edits: &[Append(concat!(
            "\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
            "\n[[restricted]]\nshape = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
        ))],
        field: Some("restricted[1].shape"), at: Marker("shape ="), says: &[] },
    Case { name: "misspelled_key_in_an_update_weather",
        edits: &[Append(concat!(
            "\n[[update]]\nat_s = 60.0\n",
            "\n[[update.weather]]\ncircle = { center = [9.0, 9.0], radius_nmi = 1.0 }\nvelocity = [1.0, 0.0]\n",
        ))],
        field: Some("update[0].weather[0].velocity"), at: Marker("velocity ="), says: &["`velocity_kt`"] },
    Case { name: "wrong_type", edits: &[Replace("speed_kt = 450.0", "speed_kt = \"fast\"")],
        field: Some("aircraft.speed_kt"), at: Marker("\"fast\""), says: &[] },
    Case { name: "wrong_type_in_an_array",
        edits: &[Replace("start = [1.0, 1.0]", "start = [1.0, \"one\"]")],
        field: Some("aircraft.start[1]"), at: Marker("\"one\""), says: &[] },
    Case { name: "wrong_type_in_an_inline_table",
        edits: &[Append(
            "\n[[restricted]]\ncircle = { center = [5.0, 5.0], radius_nmi = \"two\" }\n",
        )],
        field: Some("restricted[0].circle.radius_nmi"), at: Marker("\"two\""), says: &[] },
    Case { name: "wrong_type_in_a_track_point",
        edits: &[Append("\n[[traffic]]\ntrack = [[0.0, 0.0, 0.0], [1.0, 1.0, \"late\"]]\n")],
        field: Some("traffic[0].track[1][2]"), at: Marker("\"late\""), says: &[] },
    Case { name: "point_of_the_wrong_length",
        edits: &[Replace("start = [1.0, 1.0]", "start = [1.0]")],
        field: Some("aircraft.start"), at: Marker("[1.0]"), says: &["length 2"] },
    Case { name: "fractional_cell_count", edits: &[Replace("cols = 10", "cols = 10.5")],
        field: Some("grid.cols"), at: Marker("10.5"), says: &[] },
    Case { name: "unknown_area_kind",
        edits: &[Append(
            "\n[[restricted]]\nkind = \"forbidden\"\nrect = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
        )],
        field: Some("restricted[0].kind"), at: Marker("\"forbidden\""), says: &["`prohibited`"] },
    Case { name: "missing_field_in_a_table", edits: &[Replace("cell_nmi = 2.0\n", "")],
        field: Some("grid.cell_nmi"), at: Marker("[grid]"), says: &["`cell_nmi`"] },
    Case { name: "missing_table", edits: &[Replace("[limits]\namax_deg = 45.0\n", "")],
        field: Some("limits"), at: LineCol(1, 1), says: &[] },
    Case { name: "missing_field_in_an_inline_table",
        edits: &[Append("\n[[restricted]]\ncircle = { center = [5.0, 5.0] }\n")],
        field: Some("restricted[0].circle.radius_nmi"), at: Marker("{ center"), says: &[] },
    Case { name: "missing_field_in_an_array_of_tables",
        edits: &[Append("\n[[update]]\nat_s = 60.0\n\n[[update]]\ntraffic = []\n")],
        field: Some("update[1].at_s"), at: After("at_s = 60.0", "[[update]]"), says: &[] },
    // The checker asks every Display to be one line.
    Case { name: "quoted_key_stays_on_one_line",
        edits: &[Replace("[limits]", "[limits]\n\"amax\\ndeg\" = 1.0")],
        field: Some("limits.\"amax\\ndeg\""), at: Marker("\"amax"), says: &[] },

    // Values (the validation pass).
    Case { name: "nan_speed", edits: &[Replace("speed_kt = 450.0", "speed_kt = nan")],
        field: Some("aircraft.speed_kt"), at: Marker("nan"), says: &["finite"] },
    Case { name: "infinite_turn_limit", edits: &[Replace("amax_deg = 45.0", "amax_deg = inf")],
        field: Some("limits.amax_deg"), at: Marker("inf"), says: &[] },
    Case { name: "nan_in_an_inline_table_array",
        edits: &[Append("\n[[restricted]]\ncircle = { center = [1.0, nan], radius_nmi = 2.0 }\n")],
        field: Some("restricted[0].circle.center[1]"), at: Marker("nan"), says: &[] },
    Case { name: "infinite_track_coordinate",
        edits: &[Append("\n[[traffic]]\ntrack = [[0.0, 0.0, 0.0], [-inf, 1.0, 10.0]]\n")],
        field: Some("traffic[0].track[1][0]"), at: Marker("-inf"), says: &[] },
    Case { name: "nan_in_a_gate", edits: &[Replace("goal = [19.0, 19.0]", "goal = [nan, 19.0]")],
        field: Some("aircraft.goal[0]"), at: Marker("nan"), says: &[] },
    Case { name: "zero_cell_size", edits: &[Replace("cell_nmi = 2.0", "cell_nmi = 0.0")],
        field: Some("grid.cell_nmi"), at: Marker("0.0"), says: &["from 0.001 to 1000 nmi", "found 0"] },
    Case { name: "huge_cell_size", edits: &[Replace("cell_nmi = 2.0", "cell_nmi = 1e155")],
        field: Some("grid.cell_nmi"), at: Marker("1e155"), says: &["from 0.001 to 1000 nmi"] },
    Case { name: "area_wider_than_the_earth", edits: &[Replace("cols = 10", "cols = 4096"), Replace("cell_nmi = 2.0", "cell_nmi = 10.0")],
        field: Some("grid.cell_nmi"), at: Marker("10.0"), says: &["at most 21600 nmi across", "40960 nmi"] },
    Case { name: "absurd_speed", edits: &[Replace("speed_kt = 450.0", "speed_kt = 1e300")],
        field: Some("aircraft.speed_kt"), at: Marker("1e300"), says: &["at most 2000 kt"] },
    Case { name: "huge_turn_weight", edits: &[Append("\n[cost]\nturn_weight = 1e20\n")],
        field: Some("cost.turn_weight"), at: Marker("1e20"), says: &["from 0 to 1e6", "1e20"] },
    Case { name: "overflowing_deviation_weight", edits: &[Append("\n[cost]\ndeviation_weight = 1e308\n")],
        field: Some("cost.deviation_weight"), at: Marker("1e308"), says: &["from 0 to 1e6"] },
    Case { name: "zero_columns", edits: &[Replace("cols = 10", "cols = 0")],
        field: Some("grid.cols"), at: Marker("0\n"), says: &[] },
    Case { name: "negative_rows", edits: &[Replace("rows = 10", "rows = -3")],
        field: Some("grid.rows"), at: Marker("-3"), says: &[] },
    Case { name: "negative_speed", edits: &[Replace("speed_kt = 450.0", "speed_kt = -450.0")],
        field: Some("aircraft.speed_kt"), at: Marker("-450.0"), says: &[] },
    Case { name: "zero_radius",
        edits: &[Append("\n[[restricted]]\ncircle = { center = [9.0, 9.0], radius_nmi = 0.0 }\n")],
        field: Some("restricted[0].circle.radius_nmi"), at: After("radius_nmi", "0.0"), says: &[] },
    Case { name: "negative_radius_in_an_update",
        edits: &[Append(concat!(
            "\n[[update]]\nat_s = 60.0\n",
            "\n[[update.weather]]\ncircle = { center = [9.0, 9.0], radius_nmi = -2.0 }\n",
        ))],
        field: Some("update[0].weather[0].circle.radius_nmi"), at: Marker("-2.0"), says: &[] },
    Case { name: "negative_margin",
        edits: &[Append(
            "\n[[weather]]\ncircle = { center = [9.0, 9.0], radius_nmi = 1.0 }\nmargin_nmi = -1.0\n",
        )],
        field: Some("weather[0].margin_nmi"), at: Marker("-1.0"), says: &[] },
    Case { name: "zero_time_step", edits: &[Append("\n[search]\ntime_step_s = 0.0\n")],
        field: Some("search.time_step_s"), at: After("time_step_s", "0.0"), says: &[] },
    Case { name: "turn_limit_above_180", edits: &[Replace("amax_deg = 45.0", "amax_deg = 180.5")],
        field: Some("limits.amax_deg"), at: Marker("180.5"), says: &["0 to 180"] },
    Case { name: "turn_limit_below_0", edits: &[Replace("amax_deg = 45.0", "amax_deg = -1.0")],
        field: Some("limits.amax_deg"), at: Marker("-1.0"), says: &[] },
    Case { name: "bad_neighborhood", edits: &[Append("\n[search]\nneighborhood = 12\n")],
        field: Some("search.neighborhood"), at: Marker("12"), says: &["8, 16 or 32"] },
    Case { name: "too_many_time_slots", edits: &[Append("\n[search]\ntime_slots = 1000\n")],
        field: Some("search.time_slots"), at: Marker("1000"), says: &[] },
    Case { name: "oversized_grid", edits: &[Replace("cols = 10", "cols = 5000")],
        field: Some("grid.cols"), at: Marker("5000"), says: &["4096"] },
    Case { name: "grid_side_beyond_u32", edits: &[Replace("rows = 10", "rows = 99999999999")],
        field: Some("grid.rows"), at: Marker("99999999999"), says: &[] },

    // Shapes.
    Case { name: "rect_entirely_outside_the_area",
        edits: &[Append(concat!(
            "\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
            "\n[[restricted]]\nname = \"far\"\nrect = { min = [50.0, 50.0], max = [60.0, 60.0] }\n",
        ))],
        field: Some("restricted[1]"), at: After("max = [6.0", "[[restricted]]"), says: &["outside"] },
    Case { name: "circle_entirely_outside_the_area",
        edits: &[Append(
            "\n[[restricted]]\ncircle = { center = [-5.0, 10.0], radius_nmi = 4.0 }\n",
        )],
        field: Some("restricted[0]"), at: Marker("[[restricted]]"), says: &[] },
    Case { name: "polygon_entirely_outside_the_area",
        edits: &[Append("\n[[restricted]]\npolygon = [[30.0, 0.0], [40.0, 0.0], [35.0, 5.0]]\n")],
        field: Some("restricted[0]"), at: Marker("[[restricted]]"), says: &[] },
    Case { name: "polygon_of_two_points",
        edits: &[Append("\n[[restricted]]\npolygon = [[5.0, 5.0], [8.0, 8.0]]\n")],
        field: Some("restricted[0].polygon"), at: Marker("[[5.0"), says: &["at least 3"] },
    Case { name: "polygon_on_a_line",
        edits: &[Append("\n[[restricted]]\npolygon = [[5.0, 5.0], [6.0, 6.0], [8.0, 8.0]]\n")],
        field: Some("restricted[0].polygon"), at: Marker("[[5.0"), says: &[] },
    Case { name: "polygon_whose_edges_cross",
        edits: &[Append(
            "\n[[restricted]]\npolygon = [[5.0, 5.0], [8.0, 8.0], [8.0, 5.0], [5.0, 8.0]]\n",
        )],
        field: Some("restricted[0].polygon"), at: Marker("[[5.0"), says: &[] },
    Case { name: "rect_with_max_not_above_min",
        edits: &[Append("\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [8.0, 5.0] }\n")],
        field: Some("restricted[0].rect.max"), at: Marker("[8.0"), says: &["greater than min"] },
    Case { name: "cells_entry_outside_the_grid",
        edits: &[Append("\n[[restricted]]\ncells = [[4, 4], [10, 3]]\n")],
        field: Some("restricted[0].cells[1]"), at: Marker("[10, 3]"), says: &["col < 10"] },
    Case { name: "no_cells", edits: &[Append("\n[[restricted]]\ncells = []\n")],
        field: Some("restricted[0].cells"), at: Marker("[]"), says: &[] },
    Case { name: "two_shapes_at_once",
        edits: &[Append(concat!(
            "\n[[restricted]]\nrect = { min = [5.0, 5.0], max = [6.0, 6.0] }\n",
            "circle = { center = [9.0, 9.0], radius_nmi = 1.0 }\n",
        ))],
        field: Some("restricted[0].circle"), at: After("circle =", "{"), says: &["rect and circle"] },
    Case { name: "no_shape", edits: &[Append("\n[[restricted]]\nname = \"nothing\"\n")],
        field: Some("restricted[0]"), at: Marker("[[restricted]]"), says: &["found none"] },
    Case { name: "error_in_an_inline_array_of_tables",
        edits: &[Replace(
            "name = \"test\"\n",
            concat!(
                "name = \"test\"\n",
                "restricted = [\n",
                "  { rect = { min = [5.0, 5.0], max = [6.0, 6.0] } },\n",
                "  { circle = { center = [9.0, inf], radius_nmi = 1.0 } },\n",
                "]\n",
            ),
        )],
        field: Some("restricted[1].circle.center[1]"), at: Marker("inf"), says: &[] },
    Case { name: "columns_count_characters",
        edits: &[Replace(
            "name = \"test\"\n",
            "name = \"test\"\ntraffic = [{ callsign = \"ÆØÅ\", position = [1.0, nan] }]\n",
        )],
        field: Some("traffic[0].position[1]"), at: Marker("nan"), says: &[] },

    // Gates.
    Case { name: "gate_outside_the_area",
        edits: &[Replace("goal = [19.0, 19.0]", "goal = [25.0, 1.0]")],
        field: Some("aircraft.goal"), at: Marker("[25.0"), says: &["inside the area"] },
    Case { name: "start_inside_an_obstacle",
        edits: &[Append(
            "\n[[restricted]]\nname = \"P-1\"\nrect = { min = [0.0, 0.0], max = [3.0, 3.0] }\n",
        )],
        field: Some("aircraft.start"), at: Marker("[1.0, 1.0]"), says: &["`P-1`"] },
    Case { name: "goal_inside_a_map_obstacle",
        edits: &[Map { rows: 10, row: 0, is: ".........#" }],
        field: Some("aircraft.goal"), at: Marker("[19.0, 19.0]"), says: &["`map`"] },
    Case { name: "gate_in_weather_at_t0",
        edits: &[Append(
            "\n[[weather]]\nname = \"Cb\"\ncircle = { center = [2.0, 2.0], radius_nmi = 3.0 }\n",
        )],
        field: Some("aircraft.start"), at: Marker("[1.0, 1.0]"), says: &["weather `Cb`"] },

    // Weather and traffic.
    Case { name: "weather_entirely_outside",
        edits: &[Append("\n[[weather]]\ncircle = { center = [40.0, 40.0], radius_nmi = 3.0 }\n")],
        field: Some("weather[0]"), at: Marker("[[weather]]"), says: &["outside"] },
    Case { name: "track_times_that_do_not_increase",
        edits: &[Append(concat!(
            "\n[[traffic]]\nposition = [5.0, 5.0]\nvelocity_kt = [0.0, 100.0]\n",
            "\n[[traffic]]\ntrack = [[0.0, 0.0, 0.0], [1.0, 1.0, 10.0], [2.0, 2.0, 5.0]]\n",
        ))],
        field: Some("traffic[1].track[2][2]"), at: Marker("5.0]]"), says: &["increase"] },
    Case { name: "track_times_that_repeat",
        edits: &[Append("\n[[traffic]]\ntrack = [[0.0, 0.0, 10.0], [1.0, 1.0, 10.0]]\n")],
        field: Some("traffic[0].track[1][2]"), at: Marker("10.0]]"), says: &[] },
    Case { name: "track_error_in_an_update",
        edits: &[Append(concat!(
            "\n[[update]]\nat_s = 60.0\n",
            "traffic = [{ callsign = \"X\", track = [[0.0, 0.0, 70.0], [1.0, 1.0, 65.0]] }]\n",
        ))],
        field: Some("update[0].traffic[0].track[1][2]"), at: Marker("65.0"), says: &[] },
    Case { name: "empty_track", edits: &[Append("\n[[traffic]]\ntrack = []\n")],
        field: Some("traffic[0].track"), at: Marker("[]"), says: &[] },
    Case { name: "traffic_with_position_and_track",
        edits: &[Append("\n[[traffic]]\nposition = [5.0, 5.0]\ntrack = [[0.0, 0.0, 0.0]]\n")],
        field: Some("traffic[0].track"), at: Marker("[[0.0"), says: &["both"] },
    Case { name: "traffic_with_neither_position_nor_track",
        edits: &[Append("\n[[traffic]]\ncallsign = \"X\"\n")],
        field: Some("traffic[0]"), at: Marker("[[traffic]]"), says: &[] },
    Case { name: "traffic_with_a_track_and_a_velocity",
        edits: &[Append("\n[[traffic]]\ntrack = [[0.0, 0.0, 0.0]]\nvelocity_kt = [1.0, 0.0]\n")],
        field: Some("traffic[0].velocity_kt"), at: Marker("[1.0, 0.0]"), says: &[] },
    Case { name: "negative_update_time", edits: &[Append("\n[[update]]\nat_s = -5.0\n")],
        field: Some("update[0].at_s"), at: Marker("-5.0"), says: &[] },

    // The map layer.
    Case { name: "map_bad_character", edits: &[Map { rows: 10, row: 2, is: "....x....." }],
        field: Some("grid.map"), at: Marker("x....."), says: &["`x`"] },
    Case { name: "map_bad_character_with_crlf_line_ends",
        edits: &[Map { rows: 10, row: 3, is: "...?......" }, ReplaceAll("\n", "\r\n")],
        field: Some("grid.map"), at: Marker("?"), says: &[] },
    Case { name: "map_bad_character_after_a_multibyte_one",
        edits: &[Map { rows: 10, row: 4, is: "é........." }],
        field: Some("grid.map"), at: Marker("é"), says: &["`é`"] },
    Case { name: "map_in_a_literal_string",
        edits: &[Map { rows: 10, row: 1, is: "...*......" }, ReplaceAll("\"\"\"", "'''")],
        field: Some("grid.map"), at: Marker("*"), says: &[] },
    Case { name: "map_with_too_few_rows", edits: &[Map { rows: 9, row: 0, is: FREE }],
        field: Some("grid.map"), at: After(FREE, "\"\"\""), says: &["expected 10 map rows"] },
    Case { name: "map_with_too_many_rows", edits: &[Map { rows: 11, row: 10, is: "#........." }],
        field: Some("grid.map"), at: Marker("#"), says: &["found 11"] },
    Case { name: "map_row_too_long", edits: &[Map { rows: 10, row: 5, is: "..........#" }],
        field: Some("grid.map"), at: Marker("#"), says: &["map row 6"] },
    Case { name: "map_row_too_short", edits: &[Map { rows: 10, row: 6, is: "........#" }],
        field: Some("grid.map"), at: After("........#", "\n"), says: &["found 9"] },
];

// ---------------------------------------------------------------------------
// The checker.

impl Case {
    /// The case's file: `BASE` with its edits.
    fn bytes(&self) -> Result<Vec<u8>, String> {
        let mut bytes = BASE.as_bytes().to_vec();
        for edit in self.edits {
            let text = String::from_utf8(bytes).map_err(|_| "an edit after `Byte`")?;
            bytes = match *edit {
                Replace(old, new) if text.contains(old) => text.replacen(old, new, 1).into(),
                Replace(old, _) => return Err(format!("`{old}` is not in the text")),
                ReplaceAll(old, new) => text.replace(old, new).into(),
                Append(extra) => (text + extra).into(),
                Whole(whole) => whole.into(),
                Map { rows, row, is } => {
                    let mut layer = vec![FREE; rows];
                    layer[row] = is;
                    with_map(&layer).into()
                }
                Byte(marker, byte) => {
                    let i = text
                        .find(marker)
                        .ok_or_else(|| format!("`{marker}` is not in the text"))?;
                    let mut b = text.into_bytes();
                    b[i] = byte;
                    b
                }
            };
        }
        Ok(bytes)
    }
}

impl At {
    /// The line and (unless [`At::LineOf`]) the column in `text`.
    fn place(&self, text: &str) -> Result<(usize, Option<usize>), String> {
        let find = |from: usize, marker: &str| {
            text[from..]
                .find(marker)
                .map(|i| from + i)
                .ok_or_else(|| format!("`{marker}` is not in the text"))
        };
        let offset = match *self {
            LineCol(line, column) => return Ok((line, Some(column))),
            Marker(m) | LineOf(m) => find(0, m)?,
            After(after, m) => find(find(0, after)?, m)?,
        };
        let (line, column) = line_col(text, offset);
        Ok((line, (!matches!(self, LineOf(_))).then_some(column)))
    }
}

/// Loads the case's file and checks its error: the file, the field, the
/// place, `expected` and the case's words in the message, and a Display of
/// one line without control characters, of the form
/// "file:line:column: field `path`: message" (or without the field).
/// `Err` lists what is wrong.
fn check(case: &Case) -> Result<(), String> {
    let bytes = case.bytes()?;
    let text = String::from_utf8_lossy(&bytes);
    let loaded = match std::str::from_utf8(&bytes) {
        Ok(utf8) => parse(FILE, utf8),
        Err(_) => parse_bytes(FILE, &bytes),
    };
    let Err(e) = loaded else {
        return Err(format!("the scenario loaded:\n{text}"));
    };
    let mut wrong = Vec::new();
    if e.file != FILE {
        wrong.push(format!("names the file `{}`", e.file));
    }
    if e.field.as_deref() != case.field {
        wrong.push(format!(
            "names the field {:?}, not {:?}",
            e.field, case.field
        ));
    }
    let (line, column) = case.at.place(&text)?;
    if e.line != line || column.is_some_and(|c| c != e.column) {
        let want = column.map_or(format!("line {line}"), |c| format!("{line}:{c}"));
        wrong.push(format!("points at {}:{}, not {want}", e.line, e.column));
    }
    for word in std::iter::once(&"expected").chain(case.says) {
        if !e.message.contains(word) {
            wrong.push(format!("the message does not say `{word}`"));
        }
    }
    let field = e
        .field
        .as_ref()
        .map_or(String::new(), |f| format!("field `{f}`: "));
    let display = format!("{FILE}:{}:{}: {field}{}", e.line, e.column, e.message);
    if e.display != display {
        wrong.push(format!("displays as `{}`, not `{display}`", e.display));
    }
    if e.display.chars().any(char::is_control) {
        wrong.push("the Display holds control characters".into());
    }
    if wrong.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{}\n  error: {}\n  text:\n{text}",
            wrong.join("; "),
            e.display
        ))
    }
}

#[test]
fn bad_files_are_errors_naming_file_place_field_and_what_was_expected() {
    let mut names: Vec<&str> = CASES.iter().map(|c| c.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), CASES.len(), "case names must be unique");
    let failures: Vec<String> = CASES
        .iter()
        .filter_map(|case| {
            let outcome = std::panic::catch_unwind(|| check(case))
                .unwrap_or_else(|_| Err("the load panicked".into()));
            outcome.err().map(|why| format!("{}: {why}", case.name))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases fail:\n{}",
        failures.len(),
        CASES.len(),
        failures.join("\n")
    );
}

/// The checker fails a case whose file loads, or whose error is not the one
/// described: another field, place or word.
#[test]
fn the_checker_fails_wrong_expectations() {
    let good = CASES
        .iter()
        .find(|c| c.name == "nan_in_an_inline_table_array")
        .unwrap();
    assert_eq!(check(good), Ok(()));
    let wrong = [
        Case {
            edits: &[],
            ..*good
        },
        Case {
            field: Some("restricted[0].circle.center[0]"),
            ..*good
        },
        Case {
            field: None,
            ..*good
        },
        Case {
            at: Marker("center"),
            ..*good
        },
        Case {
            at: LineOf("[[restricted]]"),
            ..*good
        },
        Case {
            says: &["infinite"],
            ..*good
        },
        Case {
            edits: &[Replace("no such text", "")],
            ..*good
        },
    ];
    for case in wrong {
        assert!(check(&case).is_err(), "{case:?} passes");
    }
}

// ---------------------------------------------------------------------------
// Files that load.

#[test]
fn integers_are_numbers() {
    let s = load(&with("amax_deg = 45.0", "amax_deg = 45"));
    assert_eq!(s.limits.amax_deg, 45.0);
}

#[test]
fn turn_limits_0_and_180_are_fine() {
    load(&with("amax_deg = 45.0", "amax_deg = 0.0"));
    load(&with("amax_deg = 45.0", "amax_deg = 180.0"));
}

#[test]
fn shape_on_the_edge_of_the_area_is_fine() {
    let s = load(&plus(
        "\n[[restricted]]\ncircle = { center = [24.0, 10.0], radius_nmi = 4.0 }\n",
    ));
    assert_eq!(s.restricted.len(), 1);
}

#[test]
fn start_equal_to_goal_is_a_zero_length_route() {
    let s = load(&with("goal = [19.0, 19.0]", "goal = [1.0, 1.0]"));
    assert_eq!(s.aircraft.start, s.aircraft.goal);
    let rules = skyroute_core::rules::Rules::for_scenario(&s).unwrap();
    let plan = skyroute_core::plan::plan(&rules, SearchOptions::default()).expect("a small grid");
    let route = plan.into_route().expect("a route");
    assert_eq!(route.cells.len(), 1);
    assert_eq!(route.cost, 0.0);
}

#[test]
fn moving_weather_outside_may_drift_in() {
    let s = load(&plus(
        "\n[[weather]]\ncircle = { center = [40.0, 10.0], radius_nmi = 3.0 }\nvelocity_kt = [-30.0, 0.0]\n",
    ));
    assert_eq!(s.weather.len(), 1);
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

// ---------------------------------------------------------------------------
// The error's Display and files.

/// One Display word for word (the checker asks every case's for its form,
/// "file:line:column: field `path`: message").
#[test]
fn display_is_one_line() {
    let text = plus("\n[[restricted]]\ncircle = { center = [1.0, nan], radius_nmi = 2.0 }\n");
    let e = load_err(&text);
    let (line, col) = line_col(&text, text.find("nan").unwrap());
    assert_eq!(
        e.display,
        format!(
            "bad.toml:{line}:{col}: field `restricted[0].circle.center[1]`: expected a finite number, found NaN"
        )
    );
}

#[test]
fn load_names_the_path() {
    let dir = std::env::temp_dir().join(format!("skyroute-scenario-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, with("amax_deg = 45.0", "amax_deg = 200.0")).unwrap();
    let e = Failure::of(&Scenario::load(&path).unwrap_err());
    assert_eq!(e.file, path.display().to_string());
    assert_eq!(e.field.as_deref(), Some("limits.amax_deg"));
    assert!(
        e.display.starts_with(&format!("{}:", path.display())),
        "{e:?}"
    );

    let missing = dir.join("missing.toml");
    let e = Failure::of(&Scenario::load(&missing).unwrap_err());
    assert_eq!((e.line, e.column, e.field.as_deref()), (0, 0, None));
    assert!(
        e.display.starts_with(&format!("{}: ", missing.display())),
        "{e:?}"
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
    let again = parse("again.toml", &s.to_toml())
        .unwrap_or_else(|e| panic!("{}\n{}", e.display, s.to_toml()));
    assert_eq!(again, s);
}

#[test]
fn round_trip_case1() {
    let s = load(CASE1_TOML);
    let again = parse("again.toml", &s.to_toml())
        .unwrap_or_else(|e| panic!("{}\n{}", e.display, s.to_toml()));
    assert_eq!(again, s);
}

// ---------------------------------------------------------------------------
// Nothing panics.

fn lines_of(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b == b'\n').count() + 1
}

/// Loads arbitrary bytes; an error must lie within the text.
fn load_anything(bytes: &[u8]) -> Result<(), TestCaseError> {
    match parse_bytes(FILE, bytes) {
        Ok(_) => {}
        Err(e) => {
            prop_assert_eq!(&e.file, FILE);
            prop_assert!(e.line >= 1, "{}", e.display);
            prop_assert!(e.line <= lines_of(bytes) + 1, "{}", e.display);
            prop_assert!(e.column >= 1, "{}", e.display);
            prop_assert!(!e.message.is_empty());
            prop_assert!(!e.display.contains('\n'), "{}", e.display);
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
