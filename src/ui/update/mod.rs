//! `update`: applies an action to the state, and returns the [`Effect`]
//! (file I/O, quitting) that the event loop is to perform for it, so that
//! `update` itself does no I/O. One file per concern: the search, the
//! limits, the flight, the view and the edits; this one routes to them.

mod edit;
mod flight;
mod limits;
mod search;
mod view;

use super::action::{Action, Effect};
use super::app::App;

/// Applies an action to the state; what it needs done outside, if anything,
/// comes back as an effect.
pub fn update(app: &mut App, action: Action) -> Option<Effect> {
    app.message = None;
    match action {
        Action::Quit => return Some(Effect::Quit),
        Action::Step => search::step(app, 1),
        Action::StepMany => search::step(app, 100),
        Action::StepBack => search::step_back(app),
        Action::ToggleRun => search::toggle_run(app),
        Action::RunToEnd => search::run_to_end(app),
        Action::Restart => search::restart(app),
        Action::Amax(d) => limits::amax(app, d),
        Action::Dmax(d) => limits::dmax(app, d),
        Action::DmaxToggle => limits::toggle_dmax(app),
        Action::Separation(d) => limits::separation(app, d),
        Action::TogglePlay => flight::toggle_play(app),
        Action::Scrub(dt) => flight::scrub(app, dt),
        Action::Speed(k) => flight::speed(app, k),
        Action::Rewind => flight::rewind(app),
        Action::ToggleHelp => view::toggle_help(app),
        Action::HelpScroll(d) => view::help_scroll(app, d),
        Action::ToggleSets => view::toggle_sets(app),
        Action::ToggleInspect => view::toggle_inspect(app),
        Action::Move(dir) => view::step_cursor_or_pan(app, dir),
        Action::Zoom(inward) => view::zoom(app, inward),
        Action::Fit => view::fit(app),
        Action::SetStart => edit::set_start(app),
        Action::SetGoal => edit::set_goal(app),
        Action::ToggleCell => edit::toggle_cell(app),
        Action::Random => edit::random(app),
        Action::Save => return Some(edit::save(app)),
        Action::Reload => return edit::reload(app),
        Action::Saved(path, result) => edit::saved(app, &path, result),
        Action::Loaded(result) => edit::loaded(app, result),
        Action::Tick(dt) => {
            search::tick(app);
            flight::tick(app, dt);
        }
    }
    None
}
