//! The search's keys: stepping it (forward, many, back), running it
//! animated or to the end, restarting it, and the animation's tick.

use crate::ui::app::{ANIMATION_STEPS, App};

/// Expands `n` states. Stepping a search that has ended starts it over, to
/// watch it.
pub(super) fn step(app: &mut App, n: u32) {
    app.animating = false;
    if app.search.is_done() && app.restart_search().is_err() {
        return;
    }
    for _ in 0..n {
        app.step_once();
    }
}

/// Runs the search again from the start to one expansion short of where
/// it was.
pub(super) fn step_back(app: &mut App) {
    app.animating = false;
    let target = app.steps.saturating_sub(1);
    if app.restart_search().is_ok() {
        while app.steps < target && !app.search.is_done() {
            app.step_once();
        }
    }
}

pub(super) fn toggle_run(app: &mut App) {
    if app.search.is_done() {
        let _ = app.restart_search();
    }
    app.animating = !app.animating;
}

pub(super) fn run_to_end(app: &mut App) {
    app.animating = false;
    app.step_to_end();
}

pub(super) fn restart(app: &mut App) {
    app.animating = false;
    if let Err(e) = app.restart_search() {
        app.message = Some(e);
    }
}

/// A frame of the animated search: [`ANIMATION_STEPS`] expansions.
pub(super) fn tick(app: &mut App) {
    if app.animating {
        for _ in 0..ANIMATION_STEPS {
            app.step_once();
        }
        if app.search.is_done() {
            app.animating = false;
        }
    }
}
