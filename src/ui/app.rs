//! The application state, the actions that change it, and `update`, which
//! applies an action to the state. Nothing here draws or reads the terminal:
//! the tests drive it with actions alone.

use skyroute_core::model::airspace::{Area, AreaKind, CellId};
use skyroute_core::model::geometry::{Shape, Vec2};
use skyroute_core::plan::{Plan, Relaxations, relaxations};
use skyroute_core::random::{RandomSpec, random_scenario};
use skyroute_core::rules::{Rule, Rules};
use skyroute_core::scenario::Scenario;
use skyroute_core::search::{JumpPoints, Outcome, Search, Step};
use skyroute_core::simulation::Simulator;
use std::path::PathBuf;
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
    pub fn name(self) -> &'static str {
        match self {
            Mode::Normal => "map",
            Mode::Inspect => "inspector",
            Mode::Help => "help",
        }
    }
}

/// A compass direction for the cursor and panning.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dir {
    North,
    South,
    East,
    West,
}

/// Everything the user can ask for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Quit,
    ToggleHelp,
    Step,
    StepMany,
    StepBack,
    ToggleRun,
    RunToEnd,
    Restart,
    /// Show the search's open and closed sets once it has ended.
    ToggleSets,
    /// Scroll the help screen by this many lines.
    HelpScroll(i16),
    /// Change Amax by this many degrees and replan.
    Amax(f64),
    /// Change Dmax by this many nmi and replan.
    Dmax(f64),
    DmaxToggle,
    /// Change the separation limit by this many nmi and replan.
    Separation(f64),
    TogglePlay,
    /// Move the flight's clock by this many seconds.
    Scrub(f64),
    /// Multiply the playback speed.
    Speed(f64),
    Rewind,
    ToggleInspect,
    Move(Dir),
    /// Zoom in (`true`) or out.
    Zoom(bool),
    Fit,
    SetStart,
    SetGoal,
    ToggleCell,
    Random,
    Save,
    Reload,
    /// Wall-clock time has passed (animation and playback).
    Tick(Duration),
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
    /// Moves into this cell rejected, by rule ([`Rule::ALL`] order).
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

/// Flight playback.
pub struct Playback {
    pub sim: Simulator,
    pub playing: bool,
    /// Simulated seconds per wall-clock second.
    pub speed: f64,
    /// The route flown before the latest replan in flight.
    pub ghost: Option<Vec<CellId>>,
}

/// The whole state of the application.
pub struct App {
    pub scenario: Scenario,
    /// The file the scenario came from, for reloading.
    pub source: Option<PathBuf>,
    /// Where `w` saves.
    pub save_path: PathBuf,
    pub mode: Mode,
    /// How far the help screen is scrolled.
    pub help_scroll: u16,
    pub rules: Rules,
    /// The stepping search: the one planner, stepped.
    pub search: Search,
    /// Expansions made by the stepping search so far.
    pub steps: u64,
    /// What the search has rejected where, for the inspector. A replan
    /// outside the inspector runs the search without noting (the cheaper
    /// way); the inspector then notes it again ([`App::ensure_notes`]).
    pub notes: Vec<CellNote>,
    /// Whether `notes` are those of the search as far as it has run.
    pub notes_current: bool,
    /// The latest finished plan, and the one before it (drawn as a ghost).
    pub plan: PlanView,
    pub ghost: Option<PlanView>,
    pub animating: bool,
    /// Whether the open and closed sets stay drawn once the search ended.
    pub show_sets: bool,
    pub playback: Option<Playback>,
    pub cursor: (u32, u32),
    pub view: View,
    /// The event log, newest last.
    pub events: Vec<String>,
    /// A message for the status line (errors, saves).
    pub message: Option<String>,
    /// Dmax to restore when the limit is switched back on.
    pub dmax_off: Option<f64>,
    pub seed: u64,
    /// Show wall-clock timings (off for `render` and tests, whose frames
    /// must not depend on the machine).
    pub show_timings: bool,
    /// The terminal size of the last frame (the event loop sets it; 80 x 24
    /// until then), so that zooming and panning work from what is shown.
    pub viewport: (u16, u16),
    pub quit: bool,
}

/// Expansions per frame when the search is animated.
pub const ANIMATION_STEPS: u64 = 25;

impl App {
    /// A new app on a scenario, planned at once.
    pub fn new(scenario: Scenario, source: Option<PathBuf>) -> Result<App, String> {
        let rules = Rules::for_scenario(&scenario);
        let mut search = Search::new(rules.clone(), false).map_err(|e| e.to_string())?;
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
            view: View {
                zoom: None,
                origin: (0, 0),
            },
            events: Vec::new(),
            message: None,
            dmax_off: None,
            seed: 0,
            show_timings: true,
            viewport: (80, 24),
            quit: false,
        };
        app.replan_with(rules, "plan");
        Ok(app)
    }

    /// Replans with the scenario as it is: the stepping search is run to
    /// the end, recording what it rejected where.
    pub fn replan(&mut self, why: &str) {
        // Compiled afresh: `scenario` may have been edited in place, so
        // what the current rules were compiled from is not known.
        self.replan_with(Rules::for_scenario(&self.scenario), why);
    }

    /// Replans with `rules`, the rules of the scenario as it is.
    fn replan_with(&mut self, rules: Rules, why: &str) {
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
        let relax = match plan.route {
            Some(_) => None,
            None => relaxations(&self.rules, false).ok(),
        };
        let old = std::mem::replace(&mut self.plan, PlanView { plan, relax });
        if old.plan.stats.expanded > 0 {
            self.ghost = Some(old);
        }
        let summary = match &self.plan.plan.terms {
            Some(t) => format!("{why}: cost {:.2}", t.total),
            None => format!("{why}: no route"),
        };
        self.log(summary);
    }

    fn restart_search(&mut self) -> Result<(), String> {
        self.search
            .reset(self.rules.clone())
            .map_err(|e| e.to_string())?;
        self.steps = 0;
        self.notes.iter_mut().for_each(|n| *n = CellNote::default());
        self.notes_current = true;
        Ok(())
    }

    /// Steps the search to its end, noting rejections.
    fn step_to_end(&mut self) {
        while !self.search.is_done() {
            self.step_once();
        }
    }

    /// Makes `notes` those of the search as far as it has run, stepping it
    /// again from the start if a replan ran it without noting.
    pub fn ensure_notes(&mut self) {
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
    fn step_once(&mut self) {
        if let Step::Expanded(e) = self.search.step() {
            for s in &e.successors {
                if let Outcome::Rejected(rule) = s.outcome {
                    self.notes[s.to as usize].rejected[rule as usize] += 1;
                }
            }
            self.steps += 1;
        }
    }

    fn log(&mut self, s: String) {
        self.events.push(s);
        if self.events.len() > 200 {
            self.events.remove(0);
        }
    }

    /// The layout of the last drawn frame (see [`App::viewport`]).
    pub fn layout(&self) -> crate::ui::render::MapLayout {
        let (w, h) = self.viewport;
        crate::ui::render::map_layout(self, ratatui::layout::Rect::new(0, 0, w, h))
    }

    /// How many grid columns and rows the map shows at `sy` grid rows per
    /// terminal row.
    fn visible_cells(&self, lay: &crate::ui::render::MapLayout, sy: u32) -> (u32, u32) {
        let inner_w = lay.map.width.saturating_sub(2).max(1) as u32;
        let inner_h = lay.map.height.saturating_sub(2).max(1) as u32;
        ((inner_w * sy / 2).max(1), (inner_h * sy).max(1))
    }

    /// Pans a zoomed view so that the cursor is on the map.
    fn follow_cursor(&mut self, lay: &crate::ui::render::MapLayout) {
        let Some(sy) = self.view.zoom else { return };
        let g = self.scenario.grid;
        let (vw, vh) = self.visible_cells(lay, sy);
        let (c, row_n) = (self.cursor.0, g.rows - 1 - self.cursor.1);
        let (ox, oy) = &mut self.view.origin;
        if c < *ox {
            *ox = c;
        } else if c >= *ox + vw {
            *ox = c + 1 - vw;
        }
        if row_n < *oy {
            *oy = row_n;
        } else if row_n >= *oy + vh {
            *oy = row_n + 1 - vh;
        }
    }

    /// The grid cell under the cursor.
    pub fn cursor_cell(&self) -> CellId {
        self.scenario.grid.id(self.cursor.0, self.cursor.1)
    }

    /// The time the map shows: the flight's clock, or 0.
    pub fn display_time(&self) -> f64 {
        self.playback.as_ref().map_or(0.0, |p| p.sim.now())
    }

    /// Whether animation or playback needs frames without input.
    pub fn is_animating(&self) -> bool {
        self.animating || self.playback.as_ref().is_some_and(|p| p.playing)
    }

    fn set_limit(&mut self, why: String, f: impl FnOnce(&mut Scenario)) {
        let mut s = self.scenario.clone();
        f(&mut s);
        if s.limits == self.scenario.limits {
            return;
        }
        if let Some(rules) = self.rules_for(&s) {
            self.scenario = s;
            self.replan_with(rules, &why);
        }
    }

    /// The rules of a scenario that is to replace the current one, if the
    /// planner can search it (its state space fits); if not, says why and
    /// the caller keeps what it has. What the two scenarios share of the
    /// airspace is not compiled again ([`Rules::for_scenario_after`]).
    fn rules_for(&mut self, s: &Scenario) -> Option<Rules> {
        let rules = Rules::for_scenario_after(s, (&self.scenario, &self.rules));
        match Search::states_needed(&rules) {
            Ok(_) => Some(rules),
            Err(e) => {
                self.message = Some(format!("{e} (kept the current scenario)"));
                None
            }
        }
    }

    fn ensure_playback(&mut self) -> Option<&mut Playback> {
        if self.playback.is_none() {
            match Simulator::new(&self.scenario, false) {
                Ok(sim) => {
                    if !sim.has_route() {
                        self.message = Some("no route to fly".into());
                        return None;
                    }
                    self.playback = Some(Playback {
                        sim,
                        playing: false,
                        speed: 8.0,
                        ghost: None,
                    });
                }
                Err(e) => {
                    self.message = Some(e.to_string());
                    return None;
                }
            }
        }
        self.playback.as_mut()
    }

    /// Moves the flight's clock to `t`, logging any replans.
    fn fly_to(&mut self, t: f64) {
        let t = t.max(0.0);
        if self.playback.as_ref().is_some_and(|p| t < p.sim.now()) {
            // Time only runs forward in the simulator: fly again from 0.
            let playing = self.playback.as_ref().is_some_and(|p| p.playing);
            self.playback = None;
            if let Some(p) = self.ensure_playback() {
                p.playing = playing;
            }
        }
        let Some(p) = self.ensure_playback() else {
            return;
        };
        let before_route = p.sim.route().0.to_vec();
        let logs: Vec<String> = match p.sim.advance(t) {
            Ok(replans) => replans
                .iter()
                .map(|r| {
                    format!(
                        "t={:.0}s {}: {}",
                        r.from_s,
                        r.reason,
                        r.cost.map_or("no route".into(), |c| format!("cost {c:.2}"))
                    )
                })
                .collect(),
            Err(e) => vec![e.to_string()],
        };
        if p.sim.now() >= p.sim.arrival_s() {
            p.playing = false;
        }
        if p.sim.route().0 != before_route.as_slice() {
            // The route flown before the update is the ghost now.
            p.ghost = Some(before_route);
        }
        for l in logs {
            self.log(l);
        }
    }
}

fn empty_plan() -> PlanView {
    PlanView {
        plan: Plan {
            route: None,
            terms: None,
            min_separation: None,
            stats: Default::default(),
            h_expanded: 0,
            elapsed: Duration::ZERO,
        },
        relax: None,
    }
}

/// Applies an action to the state.
pub fn update(app: &mut App, action: Action) {
    app.message = None;
    let grid = app.scenario.grid;
    match action {
        Action::Quit => app.quit = true,
        Action::ToggleHelp => {
            app.help_scroll = 0;
            app.mode = if app.mode == Mode::Help {
                Mode::Normal
            } else {
                Mode::Help
            }
        }
        Action::Step | Action::StepMany => {
            app.animating = false;
            // Stepping a search that has ended starts it over, to watch it.
            if app.search.is_done() && app.restart_search().is_err() {
                return;
            }
            let n = if action == Action::Step { 1 } else { 100 };
            for _ in 0..n {
                app.step_once();
            }
        }
        Action::StepBack => {
            app.animating = false;
            let target = app.steps.saturating_sub(1);
            if app.restart_search().is_ok() {
                while app.steps < target && !app.search.is_done() {
                    app.step_once();
                }
            }
        }
        Action::ToggleRun => {
            if app.search.is_done() {
                let _ = app.restart_search();
            }
            app.animating = !app.animating;
        }
        Action::RunToEnd => {
            app.animating = false;
            app.step_to_end();
        }
        Action::ToggleSets => app.show_sets = !app.show_sets,
        Action::HelpScroll(d) => {
            app.help_scroll = (app.help_scroll as i32 + d as i32).clamp(0, 200) as u16;
        }
        Action::Restart => {
            app.animating = false;
            if let Err(e) = app.restart_search() {
                app.message = Some(e);
            }
        }
        Action::Amax(d) => app.set_limit(format!("Amax {:+}", d), |s| {
            s.limits.amax_deg = (s.limits.amax_deg + d).clamp(0.0, 180.0);
        }),
        Action::Dmax(d) => {
            let cur = app.scenario.limits.dmax_nmi;
            let max = grid.cols.max(grid.rows) as f64 * grid.cell_nmi;
            match cur {
                Some(x) => app.set_limit(format!("Dmax {:+}", d), |s| {
                    s.limits.dmax_nmi = Some((x + d).clamp(0.0, max));
                }),
                None => app.message = Some("Dmax is off: o switches it on".into()),
            }
        }
        Action::DmaxToggle => {
            let cur = app.scenario.limits.dmax_nmi;
            let restore = app.dmax_off.unwrap_or(10.0);
            app.dmax_off = cur;
            app.set_limit(
                if cur.is_some() {
                    "Dmax off".into()
                } else {
                    "Dmax on".into()
                },
                |s| s.limits.dmax_nmi = if cur.is_some() { None } else { Some(restore) },
            );
        }
        Action::Separation(d) => app.set_limit(format!("separation {:+}", d), |s| {
            s.limits.separation_nmi = (s.limits.separation_nmi + d).clamp(0.0, 50.0);
        }),
        Action::TogglePlay => {
            if let Some(p) = app.ensure_playback() {
                if p.sim.now() >= p.sim.arrival_s() {
                    app.playback = None;
                    if let Some(p) = app.ensure_playback() {
                        p.playing = true;
                    }
                } else {
                    p.playing = !p.playing;
                }
            }
        }
        Action::Scrub(dt) => {
            let t = app.display_time() + dt;
            app.fly_to(t);
        }
        Action::Speed(k) => {
            if let Some(p) = app.playback.as_mut() {
                p.speed = (p.speed * k).clamp(1.0, 256.0);
            } else {
                app.message = Some("Space starts the flight".into());
            }
        }
        Action::Rewind => {
            app.playback = None;
        }
        Action::ToggleInspect => {
            app.mode = if app.mode == Mode::Inspect {
                Mode::Normal
            } else {
                app.ensure_notes();
                Mode::Inspect
            }
        }
        Action::Move(dir) => {
            let (dx, dy): (i64, i64) = match dir {
                Dir::North => (0, 1),
                Dir::South => (0, -1),
                Dir::East => (1, 0),
                Dir::West => (-1, 0),
            };
            let lay = app.layout();
            if app.mode == Mode::Inspect {
                let c = (app.cursor.0 as i64 + dx).clamp(0, grid.cols as i64 - 1);
                let r = (app.cursor.1 as i64 + dy).clamp(0, grid.rows as i64 - 1);
                app.cursor = (c as u32, r as u32);
                app.follow_cursor(&lay);
            } else {
                // Pan a quarter of the view; from the fitted view, at the
                // fitted scale (panning does not zoom).
                let sy = app.view.zoom.unwrap_or(lay.fit_sy);
                app.view.zoom = Some(sy);
                let (vw, vh) = app.visible_cells(&lay, sy);
                let (ox, oy) = app.view.origin;
                let x = (ox as i64 + dx * (vw as i64 / 4).max(1)).clamp(0, grid.cols as i64 - 1);
                let y = (oy as i64 - dy * (vh as i64 / 4).max(1)).clamp(0, grid.rows as i64 - 1);
                app.view.origin = (x as u32, y as u32);
            }
        }
        Action::Zoom(inward) => {
            let lay = app.layout();
            let z = app.view.zoom.unwrap_or(lay.fit_sy);
            let z = if inward { (z / 2).max(1) } else { z * 2 };
            if z >= lay.fit_sy && !inward {
                app.view = View {
                    zoom: None,
                    origin: (0, 0),
                };
            } else {
                app.view.zoom = Some(z);
                // Keep the cursor (the start gate, unless moved) in the middle.
                let (vw, vh) = app.visible_cells(&lay, z);
                let row_n = grid.rows - 1 - app.cursor.1;
                app.view.origin = (
                    app.cursor.0.saturating_sub(vw / 2),
                    row_n.saturating_sub(vh / 2),
                );
            }
        }
        Action::Fit => {
            app.view = View {
                zoom: None,
                origin: (0, 0),
            }
        }
        Action::SetStart | Action::SetGoal => {
            let p = grid.centre(app.cursor_cell());
            let mut s = app.scenario.clone();
            if action == Action::SetStart {
                s.aircraft.start = p;
            } else {
                s.aircraft.goal = p;
            }
            app.try_scenario(
                s,
                if action == Action::SetStart {
                    "start moved"
                } else {
                    "end gate moved"
                },
            );
        }
        Action::ToggleCell => {
            let (c, r) = app.cursor;
            let mut s = app.scenario.clone();
            toggle_map_cell(&mut s, [c, r]);
            app.try_scenario(s, "cell toggled");
        }
        Action::Random => {
            app.seed += 1;
            let spec = RandomSpec {
                seed: app.seed,
                ..RandomSpec::default()
            };
            match random_scenario(&spec) {
                Some(s) => {
                    app.source = None;
                    app.ghost = None;
                    app.load_scenario(s, &format!("random seed {}", app.seed));
                }
                None => app.message = Some(format!("seed {} gave no scenario", app.seed)),
            }
        }
        Action::Save => match save_atomic(&app.save_path, &app.scenario.to_toml()) {
            Ok(()) => {
                let msg = format!("saved {}", app.save_path.display());
                app.log(msg.clone());
                app.message = Some(msg);
            }
            Err(e) => app.message = Some(format!("save failed, nothing written: {e}")),
        },
        Action::Reload => match &app.source {
            Some(path) => match skyroute_core::load::open(path) {
                Ok(s) => app.load_scenario(s, "reloaded"),
                Err(e) => {
                    let msg = format!("{e} (kept the current scenario)");
                    app.log(msg.clone());
                    app.message = Some(msg);
                }
            },
            None => {
                app.message = Some("no file to reload (the scenario is embedded or random)".into())
            }
        },
        Action::Tick(dt) => {
            if app.animating {
                for _ in 0..ANIMATION_STEPS {
                    app.step_once();
                }
                if app.search.is_done() {
                    app.animating = false;
                }
            }
            if let Some(p) = app.playback.as_ref()
                && p.playing
            {
                let t = p.sim.now() + dt.as_secs_f64() * p.speed;
                app.fly_to(t);
            }
        }
    }
}

impl App {
    /// Replaces the scenario (a new file, a random one) and replans.
    pub fn load_scenario(&mut self, s: Scenario, why: &str) {
        let Some(rules) = self.rules_for(&s) else {
            return;
        };
        self.notes = vec![CellNote::default(); s.grid.cell_count()];
        let start = s.grid.cell_at(s.aircraft.start).unwrap_or(0);
        self.cursor = s.grid.col_row(start);
        self.view = View {
            zoom: None,
            origin: (0, 0),
        };
        self.scenario = s;
        self.ghost = None;
        self.replan_with(rules, why);
    }

    /// Takes an edited scenario if it is valid (re-read through the file
    /// format, so the same checks apply), else says why and keeps the old.
    fn try_scenario(&mut self, s: Scenario, why: &str) {
        match s.to_builder().build() {
            Ok(s) => {
                if let Some(rules) = self.rules_for(&s) {
                    self.scenario = s;
                    self.replan_with(rules, why);
                }
            }
            Err(skyroute_core::error::Error::Scenario(e)) => {
                self.message = Some(format!("not applied: {}", e.message))
            }
            Err(e) => self.message = Some(format!("not applied: {e}")),
        }
    }
}

/// Toggles a cell of the restricted map layer (the area named `map`).
fn toggle_map_cell(s: &mut Scenario, cell: [u32; 2]) {
    let idx = s
        .restricted
        .iter()
        .position(|a| a.name == "map" && matches!(a.shape, Shape::Cells { .. }));
    match idx {
        Some(i) => {
            if let Shape::Cells { cells, .. } = &mut s.restricted[i].shape {
                match cells.iter().position(|c| *c == cell) {
                    Some(k) => {
                        cells.remove(k);
                    }
                    None => cells.push(cell),
                }
                if cells.is_empty() {
                    s.restricted.remove(i);
                }
            }
        }
        None => s.restricted.push(Area {
            name: "map".into(),
            kind: AreaKind::Restricted,
            shape: Shape::Cells {
                cells: vec![cell],
                cell_nmi: s.grid.cell_nmi,
            },
        }),
    }
}

/// Writes a file atomically: a temporary file beside it, then a rename, so
/// a failed save never damages the file that was there.
pub fn save_atomic(path: &std::path::Path, text: &str) -> std::io::Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other("the save path names no file"))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The rules that rejected moves into a cell, most frequent first.
pub fn rejections(note: &CellNote) -> Vec<(Rule, u32)> {
    let mut v: Vec<(Rule, u32)> = Rule::ALL
        .iter()
        .map(|&r| (r, note.rejected[r as usize]))
        .filter(|x| x.1 > 0)
        .collect();
    v.sort_by_key(|x| std::cmp::Reverse(x.1));
    v
}

/// The best label the search holds for a cell (over headings and slots):
/// its cost, and whether that state was expanded.
pub fn best_label(
    search: &Search,
    cell: CellId,
) -> Option<(skyroute_core::search::StateId, f64, bool)> {
    if cell == search.rules().start
        && let Some((g, closed)) = search.label(skyroute_core::search::START)
    {
        return Some((skyroute_core::search::START, g, closed));
    }
    let per_cell = search.states_per_cell();
    let base = cell as usize * per_cell;
    (base..base + per_cell)
        .filter_map(|s| {
            let id = s as skyroute_core::search::StateId;
            search.label(id).map(|(g, closed)| (id, g, closed))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The position of the airplane, if the flight is playing or paused.
pub fn airplane(app: &App) -> Option<(Vec2, Option<f64>)> {
    app.playback
        .as_ref()
        .map(|p| p.sim.position_at(p.sim.now()))
}
