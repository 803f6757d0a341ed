//! The live limits: Amax, Dmax (and switching it off) and the separation,
//! each changed by a hotkey and replanned at once.

use crate::ui::app::App;
use skyroute_core::scenario::Scenario;

pub(super) fn amax(app: &mut App, d: f64) {
    set_limit(app, format!("Amax {:+}", d), |s| {
        s.limits.amax_deg = (s.limits.amax_deg + d).clamp(0.0, 180.0);
    });
}

pub(super) fn dmax(app: &mut App, d: f64) {
    let grid = app.scenario.grid;
    let max = grid.cols.max(grid.rows) as f64 * grid.cell_nmi;
    match app.scenario.limits.dmax_nmi {
        Some(x) => set_limit(app, format!("Dmax {:+}", d), |s| {
            s.limits.dmax_nmi = Some((x + d).clamp(0.0, max));
        }),
        None => app.message = Some("Dmax is off: o switches it on".into()),
    }
}

/// Switches Dmax off, or back on at the value it had (10 nmi if it never
/// had one).
pub(super) fn toggle_dmax(app: &mut App) {
    let cur = app.scenario.limits.dmax_nmi;
    let restore = app.dmax_off.unwrap_or(10.0);
    app.dmax_off = cur;
    set_limit(
        app,
        if cur.is_some() {
            "Dmax off".into()
        } else {
            "Dmax on".into()
        },
        |s| s.limits.dmax_nmi = if cur.is_some() { None } else { Some(restore) },
    );
}

pub(super) fn separation(app: &mut App, d: f64) {
    set_limit(app, format!("separation {:+}", d), |s| {
        s.limits.separation_nmi = (s.limits.separation_nmi + d).clamp(0.0, 50.0);
    });
}

/// Changes the limits of a copy of the scenario, and replans with it if
/// they changed and the planner can search it.
fn set_limit(app: &mut App, why: String, f: impl FnOnce(&mut Scenario)) {
    let mut s = app.scenario.clone();
    f(&mut s);
    if s.limits == app.scenario.limits {
        return;
    }
    if let Some(rules) = app.rules_for(&s) {
        app.scenario = s;
        app.replan_with(rules, &why);
    }
}
