//! When there is no route: the smallest change of one limit, or the least
//! departure delay, that gives one. Every value offered has been planned
//! with and gave a route; the search for them stops at a time budget and
//! says so.
//!
//! The separation minimum is never offered lower: no controller may lower
//! it to make a plan work. Where other aircraft or weather move, a later
//! departure is offered instead.

use crate::error::Error;
use crate::model::airspace::CellId;
use crate::rules::Rules;
use crate::search::{Search, SearchOptions};
use std::time::{Duration, Instant};

/// The departure delays tried, seconds: multiples of this ...
pub const DELAY_STEP_S: f64 = 15.0;
/// ... up to this (30 minutes).
pub const MAX_DELAY_S: f64 = 1800.0;
/// The time budget of [`relaxations`] unless told otherwise, seconds.
pub const DEFAULT_BUDGET_S: f64 = 5.0;

/// How [`relaxations`] searches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RelaxOptions {
    /// How each plan is searched.
    pub search: SearchOptions,
    /// Wall-clock time for the whole search of relaxations; when it runs
    /// out, what was found so far is returned, with [`Relaxations::stopped`]
    /// saying where it stopped.
    pub budget: Duration,
}

impl Default for RelaxOptions {
    fn default() -> RelaxOptions {
        RelaxOptions {
            search: SearchOptions::default(),
            budget: Duration::from_secs_f64(DEFAULT_BUDGET_S),
        }
    }
}

/// What [`relaxations`] searches, in the order it searches them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relaxable {
    /// A larger Amax.
    Amax,
    /// A larger Dmax, or none.
    Dmax,
    /// A later departure from the start gate.
    DepartureDelay,
}

impl Relaxable {
    /// The name reports print: `"amax"`, `"dmax"`, `"departure_delay"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Relaxable::Amax => "amax",
            Relaxable::Dmax => "dmax",
            Relaxable::DepartureDelay => "departure_delay",
        }
    }
}

/// The changes, each alone, that give a route; each was planned with and
/// gave one.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Relaxations {
    /// The least Amax, degrees, with which a route exists, among the turn
    /// angles the moves make above the current Amax.
    pub amax_deg: Option<f64>,
    /// The least Dmax with which a route exists, among the deviations of
    /// the cells: `Some(None)` when only removing the limit gives one;
    /// `None` when not even that does, or the rules have no Dmax.
    pub dmax_nmi: Option<Option<f64>>,
    /// The least departure delay, seconds, a multiple of [`DELAY_STEP_S`]
    /// up to [`MAX_DELAY_S`], with which a route exists (only where
    /// something moves, so that time matters).
    pub departure_delay_s: Option<f64>,
    /// Where the budget ran out, if it did: that search and those after it
    /// were not finished, so their values (if any) are routes found, but
    /// not shown to be the least.
    pub stopped: Option<Relaxable>,
}

/// Searches, by planning, the smallest increase of Amax, of Dmax, and the
/// least departure delay (each alone) that make a route exist.
///
/// Each value is the first candidate, in increasing order, whose plan finds
/// a route (for Dmax, by bisection over the cells' deviations, every
/// bisection step a plan: a route found with a Dmax is kept as the answer
/// only when planned with that exact value). A looser limit has at least
/// the routes of a tighter one, but where time is kept in the states the
/// search's slots make this hold for routes, not exactly for the search,
/// so a value is the least the search found, and always one that plans.
pub fn relaxations(rules: &Rules, options: RelaxOptions) -> Result<Relaxations, Error> {
    let deadline = Instant::now() + options.budget;
    let mut search = Search::new(rules.clone(), options.search)?;
    // Some(found) when the plan ended, None when the budget ran out.
    let mut plans = |r: Rules| -> Result<Option<bool>, Error> {
        if Instant::now() >= deadline {
            return Ok(None);
        }
        search.reset(r)?;
        Ok(search
            .run_until(Some(deadline))
            .map(|route| route.is_some()))
    };
    let mut out = Relaxations::default();

    // Amax: the set of allowed routes changes only at the turn angles that
    // moves can make (and, for the first move, the initial heading's).
    let mut candidates = rules.moves().distinct_turns();
    if rules.initial_heading_deg.is_some() {
        candidates.extend((0..rules.moves().len()).map(|d| rules.turn(None, d)));
    }
    candidates.retain(|&a| a > rules.limits.amax_deg);
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    let with_amax = |a: f64| {
        let mut r = rules.clone();
        r.limits.amax_deg = a;
        r
    };
    let amaxes = candidates.into_iter().map(|a| a.min(180.0));
    match first_that_plans(amaxes, with_amax, &mut plans)? {
        Scan::Found(a) => out.amax_deg = Some(a),
        Scan::NoneWorks => {}
        Scan::Stopped => {
            out.stopped = Some(Relaxable::Amax);
            return Ok(out);
        }
    }

    // Dmax: only the deviations of cells matter.
    if let Some(dmax) = rules.limits.dmax_nmi {
        let mut r = rules.clone();
        r.limits.dmax_nmi = None;
        match plans(r)? {
            None => {
                out.stopped = Some(Relaxable::Dmax);
                return Ok(out);
            }
            Some(false) => {}
            Some(true) => {
                // "No limit" plans; bisect for the first deviation that
                // does. `best` is always a value that planned.
                out.dmax_nmi = Some(None);
                let mut devs: Vec<f64> = (0..rules.grid().cell_count() as CellId)
                    .map(|c| rules.deviation(c))
                    .filter(|&d| d > dmax)
                    .collect();
                devs.sort_by(f64::total_cmp);
                devs.dedup();
                let (mut lo, mut hi) = (0usize, devs.len());
                while lo < hi {
                    let mid = (lo + hi) / 2;
                    let mut r = rules.clone();
                    r.limits.dmax_nmi = Some(devs[mid]);
                    match plans(r)? {
                        Some(true) => {
                            hi = mid;
                            out.dmax_nmi = Some(Some(devs[mid]));
                        }
                        Some(false) => lo = mid + 1,
                        None => {
                            out.stopped = Some(Relaxable::Dmax);
                            return Ok(out);
                        }
                    }
                }
            }
        }
    }

    // Departure delay: where something moves, a later start meets it
    // elsewhere. Not monotone (a crossing may close a gap it opened), so
    // every step in turn.
    if rules.time.is_some() {
        let steps = (MAX_DELAY_S / DELAY_STEP_S) as u32;
        let delays = (1..=steps).map(|k| k as f64 * DELAY_STEP_S);
        let later = |delay: f64| {
            let mut r = rules.clone();
            r.t0 = rules.t0 + delay;
            r
        };
        match first_that_plans(delays, later, &mut plans)? {
            Scan::Found(d) => out.departure_delay_s = Some(d),
            Scan::NoneWorks => {}
            Scan::Stopped => out.stopped = Some(Relaxable::DepartureDelay),
        }
    }
    Ok(out)
}

/// How a scan of candidates in order ended.
enum Scan {
    /// The first candidate whose rules plan a route.
    Found(f64),
    /// None of them does.
    NoneWorks,
    /// The time budget ran out first.
    Stopped,
}

/// Plans with `rules_of(c)` for each candidate `c` in order, until one
/// gives a route; `plans` says whether a route was found, or `None` when
/// the budget ran out.
fn first_that_plans(
    candidates: impl Iterator<Item = f64>,
    rules_of: impl Fn(f64) -> Rules,
    plans: &mut impl FnMut(Rules) -> Result<Option<bool>, Error>,
) -> Result<Scan, Error> {
    for c in candidates {
        match plans(rules_of(c))? {
            Some(true) => return Ok(Scan::Found(c)),
            Some(false) => {}
            None => return Ok(Scan::Stopped),
        }
    }
    Ok(Scan::NoneWorks)
}
