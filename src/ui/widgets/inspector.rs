//! The panel's inspector section: what is at the cursor's cell (areas,
//! weather), the best label the search holds there, and which rules
//! rejected moves into it.

use super::head;
use crate::ui::app::{App, CellNote};
use ratatui::text::{Line, Span};
use skyroute_core::model::airspace::CellId;
use skyroute_core::model::geometry::{TOUCH_EPS, cell_rect};
use skyroute_core::rules::Rule;
use skyroute_core::search::{START, Search, StateId};

pub(super) fn inspector_lines(app: &App, lines: &mut Vec<Line<'_>>) {
    let g = app.scenario.grid;
    let cell = app.cursor_cell();
    let (c, r) = app.cursor;
    let p = g.centre(cell);
    let mut what: Vec<String> = app
        .scenario
        .restricted
        .iter()
        .filter(|a| {
            a.shape
                .meets_rect(&cell_rect(c, r, g.cell_nmi).grown(-1e-6))
                || a.shape.point_distance(p) <= TOUCH_EPS
        })
        .map(|a| format!("{} {}", a.kind.as_str(), a.name))
        .collect();
    let t = app.display_time();
    what.extend(
        app.weather_in_force()
            .iter()
            .filter(|w| w.covers(p, t))
            .map(|w| format!("weather {}", w.name)),
    );
    lines.push(Line::from(vec![
        head("Cursor"),
        Span::raw(format!(
            "({c},{r}) at {:.0},{:.0} nmi: {}",
            p.x,
            p.y,
            if what.is_empty() {
                "clear".into()
            } else {
                what.join(", ")
            }
        )),
    ]));
    match best_label(&app.search, cell) {
        Some((state, g_cost, closed)) => {
            let t = app.rules.terms(&app.search.route_to(state).cells);
            let h = app.search.h(cell).map_or("-".into(), |h| format!("{h:.2}"));
            lines.push(Line::from(vec![
                head(""),
                Span::raw(format!(
                    "{}: G {:.2} H {} A {:.2} D {:.2} (g {:.2})",
                    if closed { "expanded" } else { "open" },
                    t.distance_nmi,
                    h,
                    t.turn_cost,
                    t.deviation_cost,
                    g_cost
                )),
            ]));
        }
        None => lines.push(Line::from(vec![head(""), Span::raw("not reached")])),
    }
    let rej = rejections(&app.notes[cell as usize]);
    if !rej.is_empty() {
        let s: Vec<String> = rej
            .iter()
            .map(|(r, n)| format!("{} {n}", r.as_str()))
            .collect();
        lines.push(Line::from(vec![
            head(""),
            Span::raw(format!("moves into it rejected: {}", s.join(", "))),
        ]));
    }
}

/// The rules that rejected moves into a cell, most frequent first.
fn rejections(note: &CellNote) -> Vec<(Rule, u32)> {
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
fn best_label(search: &Search, cell: CellId) -> Option<(StateId, f64, bool)> {
    if cell == search.rules().start
        && let Some((g, closed)) = search.label(START)
    {
        return Some((START, g, closed));
    }
    let per_cell = search.states_per_cell();
    let base = cell as usize * per_cell;
    (base..base + per_cell)
        .filter_map(|s| {
            let id = s as StateId;
            search.label(id).map(|(g, closed)| (id, g, closed))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}
