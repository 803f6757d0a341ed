//! What the map shows in each grid cell: the highest of the layers that
//! fall in it (the corridor, the search, obstacles, routes, traffic, the
//! gates and the airplane), at the time the map shows.

use crate::ui::app::App;
use crate::ui::theme::Layer;
use skyroute_core::model::airspace::CellId;
use skyroute_core::model::geometry::{Rect as NmiRect, cell_rect, point_segment_distance};

/// The layer of every grid cell, at the time the map shows.
pub(super) fn layers(app: &App) -> Vec<Layer> {
    let g = app.scenario.grid;
    let n = g.cell_count();
    let mut out = vec![Layer::Free; n];
    let rules = &app.rules;
    let t = app.display_time();
    let put = |out: &mut Vec<Layer>, c: CellId, l: Layer| {
        let x = &mut out[c as usize];
        if l > *x {
            *x = l;
        }
    };
    // The corridor and the reference route.
    let (ra, rb) = rules.reference;
    for c in 0..n as CellId {
        let p = g.centre(c);
        if rules.beyond_dmax(c) {
            put(&mut out, c, Layer::OutsideCorridor);
        }
        if point_segment_distance(p, ra, rb) <= g.cell_nmi * 0.5 {
            put(&mut out, c, Layer::Reference);
        }
    }
    // The search: expanded and open states, while it is being stepped, when
    // it found no route (to show how far it got), or when asked for.
    if app.show_sets || !app.search.is_done() || app.search.route().is_none() {
        for (s, _, closed) in app.search.reached() {
            let (c, _, _) = app.search.decode(s);
            put(
                &mut out,
                c,
                if closed { Layer::Closed } else { Layer::Open },
            );
        }
    }
    // Obstacles: a cell shows one when the shape meets the cell's inside.
    let shrink = |r: NmiRect| r.grown(-1e-6);
    let weather = app.weather_in_force();
    for c in 0..n as CellId {
        let (col, row) = g.col_row(c);
        let r = shrink(cell_rect(col, row, g.cell_nmi));
        if rules.static_obstacles().is_restricted_cell(c)
            || app.scenario.restricted.iter().any(|a| {
                !matches!(a.shape, skyroute_core::model::geometry::Shape::Cells { .. })
                    && a.shape.meets_rect(&r)
            })
        {
            put(&mut out, c, Layer::Restricted);
            continue;
        }
        for w in weather {
            let off = w.offset_at(t);
            let moved = NmiRect {
                min: r.min - off,
                max: r.max - off,
            };
            if w.shape.meets_rect(&moved.grown(w.margin_nmi)) {
                put(&mut out, c, Layer::Weather);
                break;
            }
        }
    }
    // Routes: the previous one faint, the current one on top.
    let route_cells: Option<Vec<CellId>> = match app.playback.as_ref() {
        Some(p) => Some(p.sim.route().0.to_vec()),
        None => app.plan.plan.route().map(|r| r.cells.clone()),
    };
    let ghost_cells: Option<Vec<CellId>> = match app.playback.as_ref() {
        Some(p) => p.ghost.clone(),
        None => app
            .ghost
            .as_ref()
            .and_then(|g| g.plan.route())
            .map(|r| r.cells.clone()),
    };
    if let Some(cells) = ghost_cells {
        for c in trace(app, &cells) {
            put(&mut out, c, Layer::Ghost);
        }
    }
    if let Some(cells) = route_cells {
        for c in trace(app, &cells) {
            put(&mut out, c, Layer::Route);
        }
    }
    if !app.search.is_done() && app.steps > 0 {
        put(&mut out, app.search.last_expansion().cell, Layer::Current);
    }
    // Traffic and its separation ring.
    let traffic: Vec<skyroute_core::model::airspace::Traffic> = match app.playback.as_ref() {
        Some(p) => p.sim.forecast().1.to_vec(),
        None => app.scenario.traffic.clone(),
    };
    let sep = rules.limits.separation_nmi;
    for x in &traffic {
        let Some(p) = x.position_at(t) else { continue };
        if sep > 0.0 {
            for c in 0..n as CellId {
                let d = (g.centre(c) - p).norm();
                if (d - sep).abs() <= g.cell_nmi * 0.5 {
                    put(&mut out, c, Layer::Ring);
                }
            }
        }
        if let Some(c) = g.cell_at(p) {
            put(&mut out, c, Layer::Traffic);
        }
    }
    put(&mut out, rules.start, Layer::Start);
    put(&mut out, rules.goal, Layer::Goal);
    if let Some((p, _)) = app.airplane()
        && let Some(c) = g.cell_at(p)
    {
        put(&mut out, c, Layer::Airplane);
    }
    out
}

/// The cells a route's segments pass over, for drawing it as a line.
fn trace(app: &App, cells: &[CellId]) -> Vec<CellId> {
    let g = app.scenario.grid;
    let mut out = Vec::new();
    for w in cells.windows(2) {
        let (a, b) = (g.centre(w[0]), g.centre(w[1]));
        let steps = ((b - a).norm() / g.cell_nmi * 4.0).ceil().max(1.0) as usize;
        for k in 0..=steps {
            if let Some(c) = g.cell_at(a + (b - a) * (k as f64 / steps as f64)) {
                out.push(c);
            }
        }
    }
    if cells.len() == 1 {
        out.push(cells[0]);
    }
    out
}
