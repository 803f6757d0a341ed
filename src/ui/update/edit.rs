//! Editing the scenario: the gates and restricted cells at the cursor, a
//! random scenario, and saving and reloading, which `update` hands to the
//! event loop as effects and finishes when their outcome comes back.

use crate::ui::action::Effect;
use crate::ui::app::{App, View};
use skyroute_core::model::airspace::{Area, AreaKind};
use skyroute_core::model::geometry::Shape;
use skyroute_core::random::{RandomSpec, random_scenario};
use skyroute_core::scenario::Scenario;
use std::path::Path;

pub(super) fn set_start(app: &mut App) {
    let mut s = app.scenario.clone();
    s.aircraft.start = app.scenario.grid.centre(app.cursor_cell());
    try_scenario(app, s, "start moved");
}

pub(super) fn set_goal(app: &mut App) {
    let mut s = app.scenario.clone();
    s.aircraft.goal = app.scenario.grid.centre(app.cursor_cell());
    try_scenario(app, s, "end gate moved");
}

pub(super) fn toggle_cell(app: &mut App) {
    let (c, r) = app.cursor;
    let mut s = app.scenario.clone();
    toggle_map_cell(&mut s, [c, r]);
    try_scenario(app, s, "cell toggled");
}

/// A random scenario from the next seed.
pub(super) fn random(app: &mut App) {
    app.seed += 1;
    let spec = RandomSpec {
        seed: app.seed,
        ..RandomSpec::default()
    };
    match random_scenario(&spec) {
        Ok(s) => {
            app.source = None;
            app.ghost = None;
            let why = format!("random seed {}", app.seed);
            load_scenario(app, s, &why);
        }
        Err(e) => app.message = Some(format!("seed {}: {e}", app.seed)),
    }
}

/// Asks for the scenario to be written to the save path.
pub(super) fn save(app: &App) -> Effect {
    Effect::Save(app.save_path.clone(), app.scenario.to_toml())
}

/// Says how the save went.
pub(super) fn saved(app: &mut App, path: &Path, result: Result<(), String>) {
    match result {
        Ok(()) => {
            let msg = format!("saved {}", path.display());
            app.log(msg.clone());
            app.message = Some(msg);
        }
        Err(e) => app.message = Some(format!("save failed, nothing written: {e}")),
    }
}

/// Asks for the scenario's file to be read again, if it came from one.
pub(super) fn reload(app: &mut App) -> Option<Effect> {
    match &app.source {
        Some(path) => Some(Effect::Reload(path.clone())),
        None => {
            app.message = Some("no file to reload (the scenario is embedded or random)".into());
            None
        }
    }
}

/// Takes the scenario read again, or says why there is none and keeps the
/// current one.
pub(super) fn loaded(app: &mut App, result: Result<Box<Scenario>, String>) {
    match result {
        Ok(s) => load_scenario(app, *s, "reloaded"),
        Err(e) => {
            let msg = format!("{e} (kept the current scenario)");
            app.log(msg.clone());
            app.message = Some(msg);
        }
    }
}

/// Replaces the scenario (a file read again, a random one) and replans.
fn load_scenario(app: &mut App, s: Scenario, why: &str) {
    let Some(rules) = app.rules_for(&s) else {
        return;
    };
    app.notes = vec![Default::default(); s.grid.cell_count()];
    let start = s.grid.cell_at(s.aircraft.start).unwrap_or(0);
    app.cursor = s.grid.col_row(start);
    app.view = View::FIT;
    app.scenario = s;
    app.ghost = None;
    app.replan_with(rules, why);
}

/// Takes an edited scenario if it is valid (rebuilt by
/// [`Scenario::to_builder`], so the checks of a file apply), else says why
/// and keeps the old.
fn try_scenario(app: &mut App, s: Scenario, why: &str) {
    match s.to_builder().build() {
        Ok(s) => {
            if let Some(rules) = app.rules_for(&s) {
                app.scenario = s;
                app.replan_with(rules, why);
            }
        }
        Err(skyroute_core::error::Error::Scenario(e)) => {
            app.message = Some(format!("not applied: {}", e.message))
        }
        Err(e) => app.message = Some(format!("not applied: {e}")),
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
