//! The view: the modes (map, inspector, help), the help's scroll, the
//! open and closed sets, and the cursor, panning and zoom over the map,
//! worked out from the layout of the last frame.

use crate::ui::action::Dir;
use crate::ui::app::{App, Mode, View};
use crate::ui::layout::MapLayout;

pub(super) fn toggle_help(app: &mut App) {
    app.help_scroll = 0;
    if app.mode == Mode::Help {
        app.mode = app.help_return;
    } else {
        app.help_return = app.mode;
        app.mode = Mode::Help;
    }
}

pub(super) fn help_scroll(app: &mut App, d: i16) {
    app.help_scroll = (app.help_scroll as i32 + d as i32).clamp(0, 200) as u16;
}

pub(super) fn toggle_sets(app: &mut App) {
    app.show_sets = !app.show_sets;
}

/// Enters the inspector (noting what the search rejected where, if a
/// replan ran it without noting) or leaves it.
pub(super) fn toggle_inspect(app: &mut App) {
    app.mode = if app.mode == Mode::Inspect {
        Mode::Normal
    } else {
        app.ensure_notes();
        Mode::Inspect
    }
}

/// Moves the cursor a cell in the inspector; on the map, pans a quarter of
/// the view.
pub(super) fn step_cursor_or_pan(app: &mut App, dir: Dir) {
    let grid = app.scenario.grid;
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
        follow_cursor(app, &lay);
    } else {
        // From the fitted view, at the fitted scale (panning does not zoom).
        let sy = app.view.zoom.unwrap_or(lay.fit_sy);
        app.view.zoom = Some(sy);
        let (vw, vh) = visible_cells(&lay, sy);
        let (ox, oy) = app.view.origin;
        let x = (ox as i64 + dx * (vw as i64 / 4).max(1)).clamp(0, grid.cols as i64 - 1);
        let y = (oy as i64 - dy * (vh as i64 / 4).max(1)).clamp(0, grid.rows as i64 - 1);
        app.view.origin = (x as u32, y as u32);
    }
}

/// Zooms in or out by a factor of two, about the cursor; zooming out past
/// the fitted scale fits.
pub(super) fn zoom(app: &mut App, inward: bool) {
    let grid = app.scenario.grid;
    let lay = app.layout();
    let z = app.view.zoom.unwrap_or(lay.fit_sy);
    let z = if inward { (z / 2).max(1) } else { z * 2 };
    if z >= lay.fit_sy && !inward {
        fit(app);
    } else {
        app.view.zoom = Some(z);
        // Keep the cursor (the start gate, unless moved) in the middle.
        let (vw, vh) = visible_cells(&lay, z);
        let row_n = grid.rows - 1 - app.cursor.1;
        app.view.origin = (
            app.cursor.0.saturating_sub(vw / 2),
            row_n.saturating_sub(vh / 2),
        );
    }
}

pub(super) fn fit(app: &mut App) {
    app.view = View::FIT;
}

/// How many grid columns and rows the map shows at `sy` grid rows per
/// terminal row.
fn visible_cells(lay: &MapLayout, sy: u32) -> (u32, u32) {
    let inner_w = lay.map.width.saturating_sub(2).max(1) as u32;
    let inner_h = lay.map.height.saturating_sub(2).max(1) as u32;
    ((inner_w * sy / 2).max(1), (inner_h * sy).max(1))
}

/// Pans a zoomed view so that the cursor is on the map.
fn follow_cursor(app: &mut App, lay: &MapLayout) {
    let Some(sy) = app.view.zoom else { return };
    let g = app.scenario.grid;
    let (vw, vh) = visible_cells(lay, sy);
    let (c, row_n) = (app.cursor.0, g.rows - 1 - app.cursor.1);
    let (ox, oy) = &mut app.view.origin;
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
