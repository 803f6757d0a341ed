//! The Moving AI Lab grid benchmarks: `.map` files read as scenarios,
//! `.map.scen` files read as queries with their optimal lengths, and a
//! runner that plans every query with the search and compares.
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

use crate::model::airspace::{Area, AreaKind, CellId, Grid};
use crate::model::geometry::{Shape, v2};
use crate::model::moves::Neighborhood;
use crate::rules::Rules;
use crate::scenario::{Aircraft, CostWeights, Limits, MAX_GRID_SIDE, Scenario, SearchSettings};
use crate::search::{JumpPoints, Search, SearchOptions, SetupError};
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The speed given to the aircraft of a benchmark scenario (any positive
/// value would do: nothing moves).
pub const SPEED_KT: f64 = 450.0;

/// Relative tolerance on a length, for lengths printed with 5 or 6
/// significant digits.
pub const REL_TOLERANCE: f64 = 1e-3;
/// Absolute tolerance on a length.
pub const ABS_TOLERANCE: f64 = 0.01;

// ---------------------------------------------------------------------------
// Errors.

/// Bad benchmark input: the file, the line and, for a query, the field.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    pub file: String,
    /// 1-based; 0 when the error is not about a place in the text.
    pub line: usize,
    /// The field of a query line, such as `start_x`.
    pub field: Option<String>,
    pub message: String,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
        }
        if let Some(field) = &self.field {
            write!(f, ": field `{field}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for Error {}

fn err<T>(file: &str, line: usize, message: impl Into<String>) -> Result<T, Error> {
    Err(Error {
        file: file.to_string(),
        line,
        field: None,
        message: message.into(),
    })
}

fn read_text(path: &Path) -> Result<(String, String), Error> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| Error {
        file: name.clone(),
        line: 0,
        field: None,
        message: format!("cannot read the file: {e}"),
    })?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok((name, text)),
        Err(e) => {
            let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
            err(&name, line, "the file is not valid UTF-8 text")
        }
    }
}

/// The lines of a text, 1-based, without their line ends.
fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l))
}

// ---------------------------------------------------------------------------
// Maps.

/// Whether a map character is passable: `.` and `G`; everything else
/// (`@`, `O`, `T`, `S`, `W`, ...) is blocked.
pub fn is_passable(ch: char) -> bool {
    matches!(ch, '.' | 'G')
}

/// The grid cell of the Moving AI cell `(x, y)` (`y` from the top).
/// `(x, y)` must be inside the grid.
#[inline]
pub fn cell_of(grid: &Grid, x: u32, y: u32) -> CellId {
    grid.id(x, grid.rows - 1 - y)
}

/// The Moving AI `(x, y)` of a grid cell.
#[inline]
pub fn xy_of(grid: &Grid, cell: CellId) -> (u32, u32) {
    let (c, r) = grid.col_row(cell);
    (c, grid.rows - 1 - r)
}

/// Reads a `.map` file into a scenario (see [`parse_map`]).
pub fn load_map(path: &Path) -> Result<Scenario, Error> {
    let (name, text) = read_text(path)?;
    let stem = path
        .file_name()
        .map(|f| f.to_string_lossy().trim_end_matches(".map").to_string())
        .unwrap_or_else(|| name.clone());
    let mut s = parse_map(&name, &text)?;
    s.name = stem;
    Ok(s)
}

/// Reads a `.map` file as a scenario, with its gates from the last (the
/// longest) query of the `.map.scen` beside it that has a path, if there is
/// one (else both gates on the first free cell).
pub fn load_map_with_gates(path: &Path) -> Result<Scenario, Error> {
    let mut s = load_map(path)?;
    let scen = PathBuf::from(format!("{}.scen", path.display()));
    if scen.exists() {
        let queries = load_scen(&scen)?;
        if let Some(q) = queries.iter().rev().find(|q| !q.expects_no_path()) {
            let g = s.grid;
            s.aircraft.start = g.centre(cell_of(&g, q.start_x, q.start_y));
            s.aircraft.goal = g.centre(cell_of(&g, q.goal_x, q.goal_y));
            s.description = Some(format!(
                "{} line {}: optimal length {}",
                scen.display(),
                q.line,
                q.optimal
            ));
        }
    }
    Ok(s)
}

/// Reads the text of a `.map` file (`file` names it in errors, and names
/// the scenario) into a scenario: 1 nmi cells, the blocked cells as one
/// restricted area named `map`, 8 directions, Amax = 180, no Dmax, no turn
/// or deviation cost, no weather or traffic. The aircraft's gates are put
/// at the first free cell; a query sets its own start and goal on the rules.
pub fn parse_map(file: &str, text: &str) -> Result<Scenario, Error> {
    let mut it = lines(text);
    let mut kind: Option<(usize, String)> = None;
    let mut height: Option<u32> = None;
    let mut width: Option<u32> = None;
    let mut map_line = None;
    let mut last_line = 0;
    for (n, line) in it.by_ref() {
        last_line = n;
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else {
            continue;
        };
        let value = words.next();
        if key == "map" && value.is_none() {
            map_line = Some(n);
            break;
        }
        let Some(value) = value else {
            return err(
                file,
                n,
                format!(
                    "expected a header line `type`, `height`, `width` or `map`, found `{line}`"
                ),
            );
        };
        if let Some(extra) = words.next() {
            return err(
                file,
                n,
                format!("expected one value after `{key}`, found also `{extra}`"),
            );
        }
        let side = |what: &str| -> Result<u32, Error> {
            match value.parse::<u32>() {
                Ok(v) if (1..=MAX_GRID_SIDE).contains(&v) => Ok(v),
                _ => err(
                    file,
                    n,
                    format!(
                        "expected the {what} in cells, a whole number from 1 to {MAX_GRID_SIDE}, found `{value}`"
                    ),
                ),
            }
        };
        match key {
            "type" if kind.is_none() => kind = Some((n, value.to_string())),
            "height" if height.is_none() => height = Some(side("height")?),
            "width" if width.is_none() => width = Some(side("width")?),
            "type" | "height" | "width" => {
                return err(file, n, format!("expected one `{key}` line, found another"));
            }
            _ => {
                return err(
                    file,
                    n,
                    format!(
                        "expected a header line `type`, `height`, `width` or `map`, found `{key}`"
                    ),
                );
            }
        }
    }
    let Some(map_line) = map_line else {
        return err(
            file,
            last_line.max(1),
            "expected a `map` line after the header, found the end of the file",
        );
    };
    match &kind {
        Some((_, t)) if t == "octile" => {}
        Some((n, t)) => {
            return err(
                file,
                *n,
                format!("expected `type octile`, found `type {t}`"),
            );
        }
        None => return err(file, map_line, "expected a `type octile` line before `map`"),
    }
    let Some(height) = height else {
        return err(file, map_line, "expected a `height` line before `map`");
    };
    let Some(width) = width else {
        return err(file, map_line, "expected a `width` line before `map`");
    };
    let grid = Grid {
        cols: width,
        rows: height,
        cell_nmi: 1.0,
    };
    let mut blocked = Vec::new();
    let mut first_free = None;
    let mut y = 0u32;
    last_line = map_line;
    for (n, line) in it.by_ref() {
        last_line = n;
        let mut x = 0u32;
        for ch in line.chars() {
            if x < width {
                let row = height - 1 - y;
                if is_passable(ch) {
                    first_free.get_or_insert((x, row));
                } else {
                    blocked.push([x, row]);
                }
            }
            x += 1;
        }
        if x != width {
            return err(
                file,
                n,
                format!(
                    "expected {width} cells in map row {} (width), found {x}",
                    y + 1
                ),
            );
        }
        y += 1;
        if y == height {
            break;
        }
    }
    if y < height {
        return err(
            file,
            last_line + 1,
            format!("expected {height} map rows (height), found {y}"),
        );
    }
    for (n, line) in it {
        if !line.trim().is_empty() {
            return err(
                file,
                n,
                format!(
                    "expected the end of the map after {height} rows (height), found more text"
                ),
            );
        }
    }
    let (fc, fr) = first_free.unwrap_or((0, 0));
    let gate = v2(fc as f64 + 0.5, fr as f64 + 0.5);
    let mut restricted = Vec::new();
    if !blocked.is_empty() {
        restricted.push(Area {
            name: "map".into(),
            kind: AreaKind::Restricted,
            shape: Shape::Cells {
                cells: blocked,
                cell_nmi: grid.cell_nmi,
            },
        });
    }
    Ok(Scenario {
        name: file.to_string(),
        description: Some(format!("Moving AI Lab map {file}")),
        grid,
        aircraft: Aircraft {
            start: gate,
            goal: gate,
            speed_kt: SPEED_KT,
            initial_heading_deg: None,
        },
        limits: Limits {
            amax_deg: 180.0,
            dmax_nmi: None,
            separation_nmi: 0.0,
        },
        cost: CostWeights {
            turn_weight: 0.0,
            deviation_weight: 0.0,
        },
        search: SearchSettings {
            neighborhood: Neighborhood::N8,
            time_step_s: Scenario::default_time_step_s(grid.cell_nmi, SPEED_KT),
            time_slots: 1,
        },
        restricted,
        weather: Vec::new(),
        traffic: Vec::new(),
        updates: Vec::new(),
    })
}

// ---------------------------------------------------------------------------
// Scenarios (queries).

/// One query of a `.map.scen` file.
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// The line of the query in its file, 1-based.
    pub line: usize,
    pub bucket: u32,
    /// The map as the file names it.
    pub map: String,
    pub width: u32,
    pub height: u32,
    pub start_x: u32,
    pub start_y: u32,
    pub goal_x: u32,
    pub goal_y: u32,
    /// 0 with start != goal means there is no path.
    pub optimal: f64,
}

impl Query {
    pub fn same_cell(&self) -> bool {
        (self.start_x, self.start_y) == (self.goal_x, self.goal_y)
    }

    /// Whether the file says there is no path (optimal 0, start != goal).
    pub fn expects_no_path(&self) -> bool {
        self.optimal == 0.0 && !self.same_cell()
    }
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
        let bad = |k: usize, message: String| Error {
            file: file.to_string(),
            line: n,
            field: Some(QUERY_FIELDS[k].to_string()),
            message,
        };
        let int = |k: usize| -> Result<u32, Error> {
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
                return Err(bad(k, "expected at least 1 cell, found 0".into()));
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
                ));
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
                ));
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

// ---------------------------------------------------------------------------
// Running queries.

/// Whether a length found matches the optimal one: within the relative
/// tolerance or the absolute one.
pub fn within_tolerance(optimal: f64, found: f64) -> bool {
    let d = (found - optimal).abs();
    d <= ABS_TOLERANCE || d <= REL_TOLERANCE * optimal.abs()
}

/// The outcome of one query.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryResult {
    pub query: Query,
    /// The length of the route found (its distance), `None` for no route.
    pub length: Option<f64>,
    /// States expanded.
    pub expanded: u64,
    /// Time of the reset and the search.
    pub elapsed: Duration,
    /// Whether the result agrees with the file: no route where it says
    /// there is no path, else a route of the optimal length.
    pub ok: bool,
}

impl QueryResult {
    /// `file:line: expected ..., found ...`, for reports of mismatches.
    pub fn describe(&self, file: &str) -> String {
        let q = &self.query;
        let expected = if q.expects_no_path() {
            "no path".to_string()
        } else {
            format!("{}", q.optimal)
        };
        let found = match self.length {
            Some(l) => format!("{l:.6}"),
            None => "no route".to_string(),
        };
        format!(
            "{file}:{}: ({}, {}) -> ({}, {}): expected {expected}, found {found} ({} expanded)",
            q.line, q.start_x, q.start_y, q.goal_x, q.goal_y, self.expanded
        )
    }
}

/// A query that does not fit the map.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QueryError {
    /// One of [`QUERY_FIELDS`].
    pub field: &'static str,
    pub message: String,
}

/// Plans the queries of one map: the rules are built once, and one search
/// is reused (its buffers kept) for every query.
pub struct Runner {
    rules: Rules,
    search: Search,
}

impl Runner {
    /// A runner for the map `scenario` (from [`parse_map`]), searching as
    /// `options` say.
    pub fn new(
        scenario: &Scenario,
        options: impl Into<SearchOptions>,
    ) -> Result<Runner, SetupError> {
        let rules = Rules::for_scenario(scenario);
        let search = Search::new(rules.clone(), options)?;
        Ok(Runner { rules, search })
    }

    pub fn grid(&self) -> &Grid {
        &self.rules.grid
    }

    pub fn is_dijkstra(&self) -> bool {
        self.search.is_dijkstra()
    }

    /// When jump point search is used ([`JumpPoints::Auto`] by default,
    /// as in every plan; the benchmarks time the plain search and jump
    /// points apart).
    pub fn set_jump_points(&mut self, when: JumpPoints) {
        self.search.set_jump_points(when);
    }

    /// The search, as left by the last query (its route, stats, ...).
    pub fn search(&self) -> &Search {
        &self.search
    }

    /// Whether the Moving AI cell `(x, y)` is blocked.
    pub fn is_blocked(&self, x: u32, y: u32) -> bool {
        self.rules
            .static_obstacles()
            .is_restricted_cell(cell_of(&self.rules.grid, x, y))
    }

    /// Plans one query.
    pub fn run(&mut self, q: &Query) -> Result<QueryResult, QueryError> {
        let grid = self.rules.grid;
        for (field, v, side, what) in [
            ("width", q.width, grid.cols, "width"),
            ("height", q.height, grid.rows, "height"),
        ] {
            if v != side {
                return Err(QueryError {
                    field,
                    message: format!("expected the map's {what}, {side}, found {v}"),
                });
            }
        }
        for (field, x, y) in [
            ("start_x", q.start_x, q.start_y),
            ("goal_x", q.goal_x, q.goal_y),
        ] {
            if x >= grid.cols || y >= grid.rows {
                return Err(QueryError {
                    field,
                    message: format!("expected a cell inside the map, found ({x}, {y})"),
                });
            }
            if self.is_blocked(x, y) {
                return Err(QueryError {
                    field,
                    message: format!("expected a free cell, found ({x}, {y}) blocked"),
                });
            }
        }
        let start = cell_of(&grid, q.start_x, q.start_y);
        let goal = cell_of(&grid, q.goal_x, q.goal_y);
        let mut rules = self.rules.clone();
        rules.start = start;
        rules.goal = goal;
        rules.reference = (grid.centre(start), grid.centre(goal));
        let t = Instant::now();
        self.search
            .reset(rules)
            .expect("the map's state space fitted when the runner was made");
        let route = self.search.run();
        let elapsed = t.elapsed();
        let length = route
            .as_ref()
            .map(|r| self.rules.terms(&r.cells).distance_nmi);
        let ok = match length {
            None => q.expects_no_path(),
            Some(l) => !q.expects_no_path() && within_tolerance(q.optimal, l),
        };
        Ok(QueryResult {
            query: q.clone(),
            length,
            expanded: self.search.stats().expanded,
            elapsed,
            ok,
        })
    }
}

/// Totals over the queries run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    pub queries: usize,
    /// Queries whose result disagrees with the file.
    pub mismatches: usize,
    /// Queries with no route found.
    pub no_route: usize,
    pub expanded: u64,
    pub elapsed: Duration,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.queries.max(1) as f64;
        write!(
            f,
            "{} queries, {} mismatches, {} without route, {} expansions ({:.0} per query), {:.3} s ({:.3} ms per query)",
            self.queries,
            self.mismatches,
            self.no_route,
            self.expanded,
            self.expanded as f64 / n,
            self.elapsed.as_secs_f64(),
            self.elapsed.as_secs_f64() * 1e3 / n
        )
    }
}

/// The results of a scenario file's queries.
#[derive(Clone, Debug)]
pub struct ScenRun {
    /// The scenario file, as named in reports.
    pub scen: String,
    pub dijkstra: bool,
    /// Whether the queries were searched by jump points (a query where
    /// they find no route is searched again state by state, for the counts
    /// of rejected moves).
    pub jump_points: bool,
    pub results: Vec<QueryResult>,
    pub summary: Summary,
}

impl ScenRun {
    pub fn mismatches(&self) -> impl Iterator<Item = &QueryResult> {
        self.results.iter().filter(|r| !r.ok)
    }

    /// One line per mismatch (see [`QueryResult::describe`]).
    pub fn mismatch_report(&self) -> String {
        self.mismatches()
            .map(|r| r.describe(&self.scen) + "\n")
            .collect()
    }
}

/// Runs queries with a runner; `scen` names their file in errors.
pub fn run_queries<'a>(
    runner: &mut Runner,
    scen: &str,
    queries: impl IntoIterator<Item = &'a Query>,
) -> Result<ScenRun, Error> {
    let mut results = Vec::new();
    let mut summary = Summary::default();
    for q in queries {
        let r = runner.run(q).map_err(|e| Error {
            file: scen.to_string(),
            line: q.line,
            field: Some(e.field.to_string()),
            message: e.message,
        })?;
        summary.queries += 1;
        summary.mismatches += usize::from(!r.ok);
        summary.no_route += usize::from(r.length.is_none());
        summary.expanded += r.expanded;
        summary.elapsed += r.elapsed;
        results.push(r);
    }
    Ok(ScenRun {
        scen: scen.to_string(),
        dijkstra: runner.is_dijkstra(),
        jump_points: runner.search().will_jump(),
        results,
        summary,
    })
}

/// How to run a scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunOptions {
    /// Which H, and when to search by jump points ([`JumpPoints::Auto`], as
    /// every plan does; [`JumpPoints::Off`] runs the plain search,
    /// expansion by expansion).
    pub search: SearchOptions,
    /// Run every `every`-th query (the first, the `every + 1`-th, ...); 1 =
    /// all.
    pub every: usize,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            search: SearchOptions::default(),
            every: 1,
        }
    }
}

/// Runs a scenario file's queries on a map; `map = None` finds the map
/// with [`map_path_for`].
pub fn run_scen(scen: &Path, map: Option<&Path>, opts: RunOptions) -> Result<ScenRun, Error> {
    let queries = load_scen(scen)?;
    let map_path = match map {
        Some(m) => m.to_path_buf(),
        None => map_path_for(scen, &queries),
    };
    let scenario = load_map(&map_path)?;
    let mut runner = Runner::new(&scenario, opts.search).map_err(|e| Error {
        file: map_path.display().to_string(),
        line: 0,
        field: None,
        message: e.to_string(),
    })?;
    let every = opts.every.max(1);
    run_queries(
        &mut runner,
        &scen.display().to_string(),
        queries.iter().step_by(every),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const MAP: &str = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n..T.\n";

    #[test]
    fn rows_are_flipped_and_blocked_cells_collected() {
        let s = parse_map("t.map", MAP).unwrap();
        assert_eq!((s.grid.cols, s.grid.rows), (4, 3));
        let Shape::Cells { cells, .. } = &s.restricted[0].shape else {
            panic!("cells expected");
        };
        // Moving AI (1, 1), (2, 1) are grid row 1; (2, 2) is grid row 0.
        assert_eq!(cells, &vec![[1, 1], [2, 1], [2, 0]]);
        assert_eq!(cell_of(&s.grid, 2, 2), s.grid.id(2, 0));
        assert_eq!(xy_of(&s.grid, s.grid.id(2, 0)), (2, 2));
    }

    #[test]
    fn a_diagonal_may_not_cut_a_corner() {
        let s = parse_map("t.map", MAP).unwrap();
        let mut r = Runner::new(&s, false).unwrap();
        let q = |sx, sy, gx, gy| Query {
            line: 2,
            bucket: 0,
            map: "t.map".into(),
            width: 4,
            height: 3,
            start_x: sx,
            start_y: sy,
            goal_x: gx,
            goal_y: gy,
            optimal: 0.0,
        };
        // (0, 2) -> (1, 1) is blocked; (0, 0) -> (1, 1) too; (1, 2) -> (0, 1)
        // passes beside (1, 1): cut, so 2.
        let res = r.run(&q(1, 2, 0, 1)).unwrap();
        assert_eq!(res.length, Some(2.0));
        // (0, 0) -> (3, 0): straight, 3.
        assert_eq!(r.run(&q(0, 0, 3, 0)).unwrap().length, Some(3.0));
        // (3, 2) -> (3, 2): zero-length route, no expansion.
        let z = r.run(&q(3, 2, 3, 2)).unwrap();
        assert_eq!((z.length, z.expanded, z.ok), (Some(0.0), 0, true));
        // A blocked start is an error naming the field.
        assert_eq!(r.run(&q(1, 1, 0, 0)).unwrap_err().field, "start_x");
    }

    #[test]
    fn tolerance_is_relative_or_absolute() {
        assert!(within_tolerance(3.41421, 2.0 + 2f64.sqrt()));
        assert!(within_tolerance(1000.0, 1000.9));
        assert!(!within_tolerance(1000.0, 1001.1));
        assert!(within_tolerance(1.0, 1.009));
        assert!(!within_tolerance(1.0, 1.02));
    }
}
