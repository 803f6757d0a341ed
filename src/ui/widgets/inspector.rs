//! The panel's inspector section: what is at the cursor's cell (areas,
//! weather), the best label the search holds there, and which rules
//! rejected moves into it.

use super::head;
use crate::ui::app::App;
use ratatui::text::{Line, Span};
use skyroute_core::model::geometry::{TOUCH_EPS, cell_rect};
use skyroute_core::rules::Rule;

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
    // The cell's best label, and F = G + H + A + D of its state, as the
    // search gives them.
    match app
        .search
        .best_label(cell)
        .and_then(|l| Some((l, app.search.cost_of(l.state)?)))
    {
        Some((label, cost)) => {
            let t = cost.terms;
            let h = cost.h.map_or("-".into(), |h| format!("{h:.2}"));
            lines.push(Line::from(vec![
                head(""),
                Span::raw(format!(
                    "{}: G {:.2} H {} A {:.2} D {:.2} (g {:.2})",
                    if label.closed { "expanded" } else { "open" },
                    t.distance_nmi,
                    h,
                    t.turn_cost,
                    t.deviation_cost,
                    label.cost_so_far
                )),
            ]));
        }
        None => lines.push(Line::from(vec![head(""), Span::raw("not reached")])),
    }
    let rej = Rule::by_count(&app.notes[cell as usize].rejected);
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
