//! `.map.scen` files: Moving AI queries with their optimal lengths.

use super::{FormatError, err, lines, read_text};
use crate::error::Error;
use crate::model::airspace::Grid;
use std::path::{Path, PathBuf};

/// One query of a `.map.scen` file.
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// The line of the query in its file, 1-based.
    pub line: usize,
    /// The bucket the file puts the query in (queries grouped by optimal
    /// length).
    pub bucket: u32,
    /// The map as the file names it.
    pub map: String,
    /// The width of the map the query is for, cells (at least 1).
    pub width: u32,
    /// The height of the map the query is for, cells (at least 1).
    pub height: u32,
    /// The start's column, from the left (0 to `width - 1`).
    pub start_x: u32,
    /// The start's row, from the top (0 to `height - 1`): Moving AI y grows
    /// downwards.
    pub start_y: u32,
    /// The goal's column, from the left (0 to `width - 1`).
    pub goal_x: u32,
    /// The goal's row, from the top (0 to `height - 1`).
    pub goal_y: u32,
    /// The optimal length, in cells (a straight move 1, a diagonal
    /// sqrt(2)), 0 or more.
    /// 0 with start != goal means there is no path.
    pub optimal: f64,
}

impl Query {
    /// Whether the start and the goal are the same cell.
    pub fn same_cell(&self) -> bool {
        (self.start_x, self.start_y) == (self.goal_x, self.goal_y)
    }

    /// Whether the file says there is no path (optimal 0, start != goal).
    pub fn expects_no_path(&self) -> bool {
        self.optimal == 0.0 && !self.same_cell()
    }

    /// Checks that the query fits a map of `grid` whose blocked cells (in
    /// Moving AI `(x, y)`, y down) `is_blocked` tells: its size is the
    /// map's, and its start and goal are free cells inside the map.
    /// Fails naming the field.
    pub fn check(
        &self,
        grid: &Grid,
        is_blocked: impl Fn(u32, u32) -> bool,
    ) -> Result<(), QueryError> {
        for (field, v, side, what) in [
            ("width", self.width, grid.cols, "width"),
            ("height", self.height, grid.rows, "height"),
        ] {
            if v != side {
                return Err(QueryError {
                    field,
                    message: format!("expected the map's {what}, {side}, found {v}"),
                });
            }
        }
        for (fields, x, y) in [
            (("start_x", "start_y"), self.start_x, self.start_y),
            (("goal_x", "goal_y"), self.goal_x, self.goal_y),
        ] {
            let outside = |field, v, side| QueryError {
                field,
                message: format!(
                    "expected a cell inside the map (0 to {}), found {v}",
                    side - 1
                ),
            };
            if x >= grid.cols {
                return Err(outside(fields.0, x, grid.cols));
            }
            if y >= grid.rows {
                return Err(outside(fields.1, y, grid.rows));
            }
            if is_blocked(x, y) {
                return Err(QueryError {
                    field: fields.0,
                    message: format!("expected a free cell, found ({x}, {y}) blocked"),
                });
            }
        }
        Ok(())
    }
}

/// A query that does not fit the map.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QueryError {
    /// One of [`QUERY_FIELDS`].
    pub field: &'static str,
    /// What was expected, and what was found.
    pub message: String,
}

/// The names of the nine fields of a query line, in order.
pub const QUERY_FIELDS: [&str; 9] = [
    "bucket", "map", "width", "height", "start_x", "start_y", "goal_x", "goal_y", "optimal",
];

/// Reads a `.map.scen` file (see [`parse_scen`]).
pub fn load_scen(path: &Path) -> Result<Vec<Query>, Error> {
    let (name, text) = read_text(path)?;
    parse_scen(&name, &text)
}

/// Reads the text of a `.map.scen` file: `version 1`, then one query per
/// line, nine tab-separated fields (white-space separated if the line has
/// no tab). Blank lines are skipped. `file` names it in errors.
pub fn parse_scen(file: &str, text: &str) -> Result<Vec<Query>, Error> {
    let mut it = lines(text).filter(|(_, l)| !l.trim().is_empty());
    match it.next() {
        None => return err(file, 1, "expected `version 1`, found an empty file"),
        Some((n, l)) => {
            let mut w = l.split_whitespace();
            let ok = w.next() == Some("version")
                && w.next().and_then(|v| v.parse::<f64>().ok()) == Some(1.0)
                && w.next().is_none();
            if !ok {
                return err(
                    file,
                    n,
                    format!("expected `version 1`, found `{}`", l.trim()),
                );
            }
        }
    }
    let mut out = Vec::new();
    for (n, line) in it {
        let fields: Vec<&str> = if line.contains('\t') {
            line.split('\t').map(str::trim).collect()
        } else {
            line.split_whitespace().collect()
        };
        if fields.len() != QUERY_FIELDS.len() {
            return err(
                file,
                n,
                format!(
                    "expected 9 tab-separated fields ({}), found {}",
                    QUERY_FIELDS.join(" "),
                    fields.len()
                ),
            );
        }
        let bad = |k: usize, message: String| FormatError {
            file: file.to_string(),
            line: n,
            field: Some(QUERY_FIELDS[k].to_string()),
            message: crate::scenario::one_line(&message),
        };
        let int = |k: usize| -> Result<u32, FormatError> {
            fields[k]
                .parse::<u32>()
                .map_err(|_| bad(k, format!("expected a whole number, found `{}`", fields[k])))
        };
        let bucket = int(0)?;
        let map = fields[1].to_string();
        let width = int(2)?;
        let height = int(3)?;
        for (k, v) in [(2, width), (3, height)] {
            if v == 0 {
                return Err(bad(k, "expected at least 1 cell, found 0".into()).into());
            }
        }
        let [start_x, start_y, goal_x, goal_y] = [int(4)?, int(5)?, int(6)?, int(7)?];
        for (k, v, side, what) in [
            (4, start_x, width, "width"),
            (5, start_y, height, "height"),
            (6, goal_x, width, "width"),
            (7, goal_y, height, "height"),
        ] {
            if v >= side {
                return Err(bad(
                    k,
                    format!(
                        "expected a coordinate from 0 to {} ({what} {side}), found {v}",
                        side - 1
                    ),
                )
                .into());
            }
        }
        let optimal = match fields[8].parse::<f64>() {
            Ok(v) if v.is_finite() && v >= 0.0 => v,
            _ => {
                return Err(bad(
                    8,
                    format!(
                        "expected a length, a number 0 or greater, found `{}`",
                        fields[8]
                    ),
                )
                .into());
            }
        };
        out.push(Query {
            line: n,
            bucket,
            map,
            width,
            height,
            start_x,
            start_y,
            goal_x,
            goal_y,
            optimal,
        });
    }
    Ok(out)
}

/// The map file of a scenario file: the scenario path without `.scen`
/// (`arena.map.scen` -> `arena.map`) if that file exists, else the file
/// name the first query gives (`maps/dao/arena.map` -> `arena.map`) beside
/// the scenario file.
pub fn map_path_for(scen: &Path, queries: &[Query]) -> PathBuf {
    let s = scen.to_string_lossy();
    if let Some(stripped) = s.strip_suffix(".scen") {
        let p = PathBuf::from(stripped);
        if p.is_file() {
            return p;
        }
    }
    let dir = scen.parent().unwrap_or(Path::new(""));
    match queries
        .first()
        .and_then(|q| Path::new(&q.map).file_name().map(|f| f.to_os_string()))
    {
        Some(f) => dir.join(f),
        None => PathBuf::from(s.trim_end_matches(".scen")),
    }
}
