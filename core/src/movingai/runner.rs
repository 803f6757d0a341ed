//! The runner: every query of a map planned with one search, its length
//! compared with the optimal one.

use super::{
    ABS_TOLERANCE, FormatError, Query, QueryError, REL_TOLERANCE, cell_of, load_map, load_scen,
    map_path_for,
};
use crate::error::Error;
use crate::model::airspace::Grid;
use crate::rules::Rules;
use crate::scenario::Scenario;
use crate::search::{Heuristic, JumpPoints, Search, SearchOptions};
use std::fmt;
use std::path::Path;
use std::time::{Duration, Instant};

/// Whether a length found matches the optimal one: within the relative
/// tolerance or the absolute one.
pub fn within_tolerance(optimal: f64, found: f64) -> bool {
    let d = (found - optimal).abs();
    d <= ABS_TOLERANCE || d <= REL_TOLERANCE * optimal.abs()
}

/// The outcome of one query.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryResult {
    /// The query run.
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

/// Plans the queries of one map: the rules are built once, and one search
/// is reused (its buffers kept) for every query.
pub struct Runner {
    rules: Rules,
    search: Search,
}

impl Runner {
    /// A runner for the map `scenario` (from [`parse_map`]), searching as
    /// `options` say.
    ///
    /// Fails when the map's state space is too large for the search.
    ///
    /// [`parse_map`]: super::parse_map
    pub fn new(scenario: &Scenario, options: SearchOptions) -> Result<Runner, Error> {
        let rules = Rules::for_scenario(scenario)?;
        let search = Search::new(rules.clone(), options)?;
        Ok(Runner { rules, search })
    }

    /// The map's grid (1 nmi cells, row 0 the map's bottom line).
    pub fn grid(&self) -> &Grid {
        self.rules.grid()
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
            .is_restricted_cell(cell_of(self.rules.grid(), x, y))
    }

    /// Plans one query.
    ///
    /// Fails, naming the field, when the query's size is not the map's or
    /// its start or goal is outside the map or on a blocked cell.
    pub fn run(&mut self, q: &Query) -> Result<QueryResult, QueryError> {
        let grid = *self.rules.grid();
        q.check(&grid, |x, y| self.is_blocked(x, y))?;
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
    /// Queries run.
    pub queries: usize,
    /// Queries whose result disagrees with the file.
    pub mismatches: usize,
    /// Queries with no route found.
    pub no_route: usize,
    /// States expanded, summed over the queries.
    pub expanded: u64,
    /// Time of the queries' resets and searches, summed.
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
    /// The H the queries were run with.
    pub heuristic: Heuristic,
    /// Whether the queries were searched by jump points (a query where
    /// they find no route is searched again state by state, for the counts
    /// of rejected moves).
    pub jump_points: bool,
    /// One result per query run, in file order.
    pub results: Vec<QueryResult>,
    /// Totals over `results`.
    pub summary: Summary,
}

impl ScenRun {
    /// The results that disagree with the file.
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
/// Fails at the first query that does not fit the map ([`Runner::run`]),
/// a [`FormatError`] at the query's line.
pub fn run_queries<'a>(
    runner: &mut Runner,
    scen: &str,
    queries: impl IntoIterator<Item = &'a Query>,
) -> Result<ScenRun, Error> {
    let mut results = Vec::new();
    let mut summary = Summary::default();
    for q in queries {
        let r = runner.run(q).map_err(|e| FormatError {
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
        heuristic: runner.search().options().heuristic,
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
    /// 0 is taken as 1.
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
///
/// Fails when a file cannot be read or is not valid, when a query does not
/// fit the map, or when the map's state space is too large for the search
/// (then a [`FormatError`] naming the map, at line 0).
pub fn run_scen(scen: &Path, map: Option<&Path>, opts: RunOptions) -> Result<ScenRun, Error> {
    let queries = load_scen(scen)?;
    let map_path = match map {
        Some(m) => m.to_path_buf(),
        None => map_path_for(scen, &queries),
    };
    let scenario = load_map(&map_path)?;
    let mut runner = Runner::new(&scenario, opts.search).map_err(|e| FormatError {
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
    use crate::model::geometry::Shape;
    use crate::movingai::{parse_map, xy_of};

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
        let mut r = Runner::new(&s, SearchOptions::default()).unwrap();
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
