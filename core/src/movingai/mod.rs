//! The Moving AI Lab grid benchmarks: `.map` files read as scenarios,
//! `.map.scen` files read as queries with their optimal lengths, and a
//! runner that plans every query with the search and compares: the formats
//! in [`map`] and [`scen`], the errors in [`FormatError`], the runner in
//! [`runner`].
//!
//! The benchmarks assume 8 moves, a straight move costing 1 and a diagonal
//! one sqrt(2), and no corner cutting. A map becomes a scenario with 1 nmi
//! cells, the blocked cells as one restricted area of cells, 8 directions,
//! Amax = 180 and no soft terms, so that the route cost is its length. The
//! planner's rules make a diagonal move touch the two orthogonal cells
//! beside it, which is exactly the benchmarks' "no corner cutting".
//!
//! Moving AI coordinates have `(0, 0)` at the top-left cell and y growing
//! downwards; the scenario grid's row 0 is the southernmost, so the map row
//! `y` is the grid row `height - 1 - y`.
//!
//! [`map`]: parse_map
//! [`scen`]: parse_scen
//! [`runner`]: Runner

mod map;
mod runner;
mod scen;

pub use map::{cell_of, is_passable, load_map, load_map_with_gates, parse_map, xy_of};
pub use runner::{
    QueryResult, RunOptions, Runner, ScenRun, Summary, run_queries, run_scen, within_tolerance,
};
pub use scen::{QUERY_FIELDS, Query, QueryError, load_scen, map_path_for, parse_scen};

pub use crate::error::FormatError;

use crate::error::Error;
use crate::scenario::one_line;
use std::path::Path;

/// The speed given to the aircraft of a benchmark scenario (any positive
/// value would do: nothing moves).
pub const SPEED_KT: f64 = 450.0;

/// Relative tolerance on a length, for lengths printed with 5 or 6
/// significant digits.
pub const REL_TOLERANCE: f64 = 1e-3;
/// Absolute tolerance on a length.
pub const ABS_TOLERANCE: f64 = 0.01;

/// A [`FormatError`] at a line of a file; control characters the message
/// quotes from the file are escaped.
fn err<T, E: From<FormatError>>(
    file: &str,
    line: usize,
    message: impl Into<String>,
) -> Result<T, E> {
    Err(FormatError {
        file: file.to_string(),
        line,
        field: None,
        message: one_line(&message.into()),
    }
    .into())
}

/// A file's name (for errors) and its text.
fn read_text(path: &Path) -> Result<(String, String), Error> {
    let name = path.display().to_string();
    let bytes = crate::read::read_file(path)?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok((name, text)),
        Err(e) => {
            let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
            err(&name, line, "the file is not valid UTF-8 text")
        }
    }
}

/// The lines of a text, 1-based, without their line ends (nor a
/// byte-order mark at the start, which a TOML scenario may have too).
fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.strip_prefix('\u{feff}')
        .unwrap_or(text)
        .lines()
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_byte_order_mark_is_read_past_as_in_toml() {
        let text = "\u{feff}type octile\nheight 1\nwidth 2\nmap\n..\n";
        let s = parse_map("bom.map", text).expect("a map with a byte-order mark");
        assert_eq!((s.grid.cols, s.grid.rows), (2, 1));
        let scen = "\u{feff}version 1\n0\tbom.map\t2\t1\t0\t0\t1\t0\t1\n";
        assert_eq!(parse_scen("bom.map.scen", scen).expect("a scen").len(), 1);
    }

    #[test]
    fn messages_show_invisible_characters_and_cut_long_quotes() {
        let e = parse_map("x.map", "type\u{200b} octile\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("\\u{200b}") && !e.contains('\u{200b}'), "{e}");
        let nul_line = format!(
            "type octile\nheight 1\nwidth 2\nmap\n{}\n",
            "\0".repeat(1 << 20)
        );
        let e = parse_map("nul.map", &nul_line).unwrap_err().to_string();
        assert!(
            e.len() < 4 * crate::scenario::MAX_MESSAGE_CHARS,
            "{} bytes",
            e.len()
        );
        assert!(!e.contains('\0'), "{e:?}");
    }
}
