//! The application state, and the operations that keep it whole (planning,
//! stepping the search, noting what it rejected). `update` changes it in
//! reply to actions; nothing here draws, reads the terminal or does I/O.

use crate::error::Error;
use skyroute_core::model::airspace::{CellId, Weather};
use skyroute_core::model::geometry::Vec2;
use skyroute_core::plan::{NoRoute, Plan, PlanOutcome};
use skyroute_core::relax::{RelaxOptions, Relaxations, relaxations};
use skyroute_core::rules::{CompiledAirspace, Rules};
use skyroute_core::scenario::Scenario;
use skyroute_core::search::{JumpPoints, Outcome, Search, SearchOptions, Step};
use skyroute_core::simulation::Simulator;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// What the keys do at the moment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// The map and the plan; arrows pan.
    Normal,
    /// A cursor on the map: arrows move it, the panel describes its cell,
    /// and the gates and restricted cells can be edited.
    Inspect,
    /// The help screen.
    Help,
}

impl Mode {
    pub(in crate::ui) fn name(self) -> &'static str {
        match self {
            Mode::Normal => "map",
            Mode::Inspect => "inspector",
            Mode::Help => "help",
        }
    }
}

/// A plan as the panel shows it: the plan, and when there is no route the
/// relaxations that would give one.
#[derive(Clone, Debug)]
pub struct PlanView {
    pub plan: Plan,
    pub relax: Option<Relaxations>,
}

/// What the search knows of one cell.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CellNote {
    /// Moves into this cell rejected, by rule
    /// ([`skyroute_core::rules::Rule::ALL`] order).
    pub rejected: [u32; 5],
}

/// The view onto the grid: fit, or a zoom level and the grid cell at the
/// top left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct View {
    /// Grid rows per terminal row: 1, 2, 4, ...; `None` fits the grid.
    pub zoom: Option<u32>,
    /// Grid column and row (from the north) at the top-left corner.
    pub origin: (u32, u32),
}

impl View {
    /// The whole grid, fitted to the map.
    pub const FIT: View = View {
        zoom: None,
        origin: (0, 0),
    };
}

/// Flight playback.
pub struct Playback {
    pub(in crate::ui) sim: Simulator,
    pub(in crate::ui) playing: bool,
    /// Simulated seconds per wall-clock second.
    pub(in crate::ui) speed: f64,
    /// The route flown before the latest replan in flight.
    pub(in crate::ui) ghost: Option<Vec<CellId>>,
}

/// The whole state of the application. Its fields are the UI's own (the
/// update handlers and the widgets read and write them); outside the UI, it
/// is read through the methods below.
pub struct App {
    pub(in crate::ui) scenario: Scenario,
    /// The file the scenario came from, for reloading.
    pub(in crate::ui) source: Option<PathBuf>,
    /// Where `w` saves.
    pub(in crate::ui) save_path: PathBuf,
    pub(in crate::ui) mode: Mode,
    /// How far the help screen is scrolled.
    pub(in crate::ui) help_scroll: u16,
    /// The mode the help was opened from, which closing it returns to.
    pub(in crate::ui) help_return: Mode,
    pub(in crate::ui) rules: Rules,
    /// The stepping search: the one planner, stepped.
    pub(in crate::ui) search: Search,
    /// Expansions made by the stepping search so far.
    pub(in crate::ui) steps: u64,
    /// What the search has rejected where, for the inspector. A replan
    /// outside the inspector runs the search without noting (the cheaper
    /// way); the inspector then notes it again (`ensure_notes`).
    pub(in crate::ui) notes: Vec<CellNote>,
    /// Whether `notes` are those of the search as far as it has run.
    pub(in crate::ui) notes_current: bool,
    /// The latest finished plan, and the one before it (drawn as a ghost).
    pub(in crate::ui) plan: PlanView,
    pub(in crate::ui) ghost: Option<PlanView>,
    pub(in crate::ui) animating: bool,
    /// Whether the open and closed sets stay drawn once the search ended.
    pub(in crate::ui) show_sets: bool,
    pub(in crate::ui) playback: Option<Playback>,
    pub(in crate::ui) cursor: (u32, u32),
    pub(in crate::ui) view: View,
    /// The event log, newest last.
    pub(in crate::ui) events: Vec<Event>,
    /// A message for the status line (errors, saves).
    pub(in crate::ui) message: Option<String>,
    /// Dmax to restore when the limit is switched back on.
    pub(in crate::ui) dmax_off: Option<f64>,
    pub(in crate::ui) seed: u64,
    /// Show wall-clock timings (off for `render` and tests, whose frames
    /// must not depend on the machine).
    pub(in crate::ui) show_timings: bool,
    /// The terminal size of the last frame (the event loop sets it; 80 x 24
    /// until then), so that zooming and panning work from what is shown.
    pub(in crate::ui) viewport: (u16, u16),
}

/// What an event of the log is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// A plan, a replan, a save.
    Info,
    /// A rule the flight broke: drawn as an alarm.
    Conflict,
}

/// One line of the event log.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// What it is.
    pub kind: EventKind,
    /// What it says.
    pub text: String,
}

/// How long a replan without a route may search for changes that would
/// give one ([`relaxations`]); the UI waits for it.
pub const RELAX_BUDGET: Duration = Duration::from_secs(1);

/// Expansions per frame when the search is animated.
pub const ANIMATION_STEPS: u64 = 25;

impl App {
    /// A new app on a scenario, planned at once.
    pub fn new(scenario: Scenario, source: Option<PathBuf>) -> Result<App, Error> {
        let rules = Rules::for_scenario(&scenario).map_err(skyroute_core::Error::from)?;
        let mut search = Search::new(rules.clone(), SearchOptions::default())?;
        // The map shows what a step shows: every state A* expands.
        search.set_jump_points(JumpPoints::Off);
        let n = scenario.grid.cell_count();
        let start = scenario.grid.cell_at(scenario.aircraft.start).unwrap_or(0);
        let save_path = source
            .as_ref()
            .map(|p| p.with_extension("saved.toml"))
            .unwrap_or_else(|| PathBuf::from("skyroute-scenario.toml"));
        let mut app = App {
            cursor: scenario.grid.col_row(start),
            scenario,
            source,
            save_path,
            mode: Mode::Normal,
            help_scroll: 0,
            help_return: Mode::Normal,
            rules: rules.clone(),
            search,
            steps: 0,
            notes: vec![CellNote::default(); n],
            notes_current: true,
            plan: empty_plan(),
            ghost: None,
            animating: false,
            show_sets: false,
            playback: None,
            view: View::FIT,
            events: Vec::new(),
            message: None,
            dmax_off: None,
            seed: 0,
            show_timings: true,
            viewport: (80, 24),
        };
        app.replan_with(rules, "plan");
        Ok(app)
    }

    /// Replans with `rules`, the rules of the scenario as it is: the
    /// stepping search is run to the end (noting what it rejected where, in
    /// the inspector).
    pub(in crate::ui) fn replan_with(&mut self, rules: Rules, why: &str) {
        if let Err(e) = Search::states_needed(&rules) {
            // Callers check with `rules_for` first; this keeps the state
            // whole if one does not.
            self.message = Some(e.to_string());
            return;
        }
        self.rules = rules;
        self.playback = None;
        self.animating = false;
        let t = Instant::now();
        if let Err(e) = self.restart_search() {
            self.message = Some(e);
            return;
        }
        if self.mode == Mode::Inspect {
            self.step_to_end();
        } else {
            // The same search as stepping it to the end (see
            // `Search::run`), without a record of each expansion.
            self.search.run();
            self.steps = self.search.stats().expanded;
            self.notes_current = false;
        }
        let plan = Plan::of_search(&self.search, t.elapsed());
        let relax = if plan.found() {
            None
        } else {
            // A short budget: the UI waits for it.
            let options = RelaxOptions {
                budget: RELAX_BUDGET,
                ..RelaxOptions::default()
            };
            relaxations(&self.rules, options).ok()
        };
        let old = std::mem::replace(&mut self.plan, PlanView { plan, relax });
        if old.plan.stats.expanded > 0 {
            self.ghost = Some(old);
        }
        let summary = match self.plan.plan.terms() {
            Some(t) => format!("{why}: cost {:.2}", t.total),
            None => format!("{why}: no route"),
        };
        self.log(summary);
    }

    pub(in crate::ui) fn restart_search(&mut self) -> Result<(), String> {
        self.search
            .reset(self.rules.clone())
            .map_err(|e| e.to_string())?;
        self.steps = 0;
        self.notes.iter_mut().for_each(|n| *n = CellNote::default());
        self.notes_current = true;
        Ok(())
    }

    /// Steps the search to its end, noting rejections.
    pub(in crate::ui) fn step_to_end(&mut self) {
        while !self.search.is_done() {
            self.step_once();
        }
    }

    /// Makes `notes` those of the search as far as it has run, stepping it
    /// again from the start if a replan ran it without noting.
    pub(in crate::ui) fn ensure_notes(&mut self) {
        if self.notes_current {
            return;
        }
        let expanded = self.steps;
        if self.restart_search().is_ok() {
            self.step_to_end();
        }
        debug_assert_eq!(self.steps, expanded, "the same search");
    }

    /// One expansion of the stepping search, noting rejections per cell.
    pub(in crate::ui) fn step_once(&mut self) {
        if let Step::Expanded(e) = self.search.step() {
            for s in &e.successors {
                if let Outcome::Rejected(rule) = s.outcome {
                    self.notes[s.to as usize].rejected[rule as usize] += 1;
                }
            }
            self.steps += 1;
        }
    }

    pub(in crate::ui) fn log(&mut self, s: String) {
        self.log_event(Event {
            kind: EventKind::Info,
            text: s,
        });
    }

    /// Adds an event of a kind to the log.
    pub(in crate::ui) fn log_event(&mut self, e: Event) {
        self.events.push(e);
        if self.events.len() > 200 {
            self.events.remove(0);
        }
    }

    /// The grid cell under the cursor.
    pub(in crate::ui) fn cursor_cell(&self) -> CellId {
        self.scenario.grid.id(self.cursor.0, self.cursor.1)
    }

    /// The time the map shows: the flight's clock, or 0.
    pub(in crate::ui) fn display_time(&self) -> f64 {
        self.playback.as_ref().map_or(0.0, |p| p.sim.now())
    }

    /// The weather the map shows: the flight's forecast in force, or the
    /// scenario's at t = 0.
    pub(in crate::ui) fn weather_in_force(&self) -> &[Weather] {
        match self.playback.as_ref() {
            Some(p) => p.sim.forecast().0,
            None => &self.scenario.weather,
        }
    }

    /// The position of the airplane, if the flight is playing or paused.
    pub(in crate::ui) fn airplane(&self) -> Option<(Vec2, Option<f64>)> {
        self.playback
            .as_ref()
            .map(|p| p.sim.position_at(p.sim.now()))
    }

    /// Whether animation or playback needs frames without input.
    pub fn is_animating(&self) -> bool {
        self.animating || self.playback.as_ref().is_some_and(|p| p.playing)
    }

    /// The rules of a scenario that is to replace the current one, if the
    /// planner can search it (its state space fits); if not, says why and
    /// the caller keeps what it has. When the airspace is the same (a limit
    /// changed, a gate moved), the compiled one is shared, not compiled
    /// again ([`CompiledAirspace::reuse_or_compile`]).
    pub(in crate::ui) fn rules_for(&mut self, s: &Scenario) -> Option<Rules> {
        let rules = CompiledAirspace::reuse_or_compile(self.rules.airspace(), s)
            .and_then(|airspace| Rules::on(airspace, s))
            .map_err(skyroute_core::Error::from)
            .and_then(|rules| Search::states_needed(&rules).map(|_| rules));
        match rules {
            Ok(rules) => Some(rules),
            Err(e) => {
                self.message = Some(format!("{e} (kept the current scenario)"));
                None
            }
        }
    }
}

fn empty_plan() -> PlanView {
    PlanView {
        plan: Plan {
            outcome: PlanOutcome::NoRoute(NoRoute {
                rejected: Vec::new(),
            }),
            stats: Default::default(),
            h_expanded: 0,
            elapsed: Duration::ZERO,
        },
        relax: None,
    }
}

impl Playback {
    /// The simulator flying the route.
    pub fn sim(&self) -> &Simulator {
        &self.sim
    }

    /// The route flown before the latest replan in flight, if one changed it.
    pub fn ghost(&self) -> Option<&[CellId]> {
        self.ghost.as_deref()
    }
}

/// Reading the state, and the few settings the command line and the tests
/// make.
impl App {
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The rules compiled from the scenario as it is.
    pub fn rules(&self) -> &Rules {
        &self.rules
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The stepping search, as far as it has run.
    pub fn search(&self) -> &Search {
        &self.search
    }

    /// Expansions made by the stepping search so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// What the search rejected where, one note per grid cell.
    pub fn notes(&self) -> &[CellNote] {
        &self.notes
    }

    /// Whether the notes are those of the search as far as it has run (a
    /// replan outside the inspector does not note).
    pub fn notes_current(&self) -> bool {
        self.notes_current
    }

    /// The latest finished plan.
    pub fn plan(&self) -> &PlanView {
        &self.plan
    }

    /// The plan before the latest one.
    pub fn ghost(&self) -> Option<&PlanView> {
        self.ghost.as_ref()
    }

    /// The flight, once it has been started.
    pub fn playback(&self) -> Option<&Playback> {
        self.playback.as_ref()
    }

    /// The inspector's cursor: grid column and row.
    pub fn cursor(&self) -> (u32, u32) {
        self.cursor
    }

    pub fn view(&self) -> View {
        self.view
    }

    /// The event log, newest last.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The status line's message, if the last action left one.
    pub fn message(&self) -> Option<&str> {
        self.message.as_deref()
    }

    /// Where `w` saves.
    pub fn save_path(&self) -> &Path {
        &self.save_path
    }

    pub fn set_save_path(&mut self, path: PathBuf) {
        self.save_path = path;
    }

    /// The seed of the random scenario shown; `R` goes on to the next.
    pub fn set_seed(&mut self, seed: u64) {
        self.seed = seed;
    }

    /// Whether the panel shows wall-clock timings (frames that must not
    /// depend on the machine hide them).
    pub fn set_show_timings(&mut self, show: bool) {
        self.show_timings = show;
    }

    /// Empties the notes without marking them stale, so that the first use
    /// of the inspector indexes past their end and panics: how the e2e test
    /// checks that a panic inside the UI gives the terminal back. Nothing
    /// else has a use for it.
    #[doc(hidden)]
    pub fn forget_notes(&mut self) {
        self.notes.clear();
    }
}
