//! The panel region: the scenario's name and limits, the route, the
//! search and the state it is expanding, the inspector's cell, the flight,
//! the event log, the status message and the legend.

use super::inspector::inspector_lines;
use super::legend::legend_lines;
use super::plan::plan_lines;
use super::{frame_block, head, mmss, text};
use crate::ui::app::{App, EventKind, Mode, Playback};
use crate::ui::layout::Scale;
use crate::ui::theme::{Look, dim, strong, warn};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget, Wrap};

/// The panel of an app; the scale is for the legend's scale bar.
pub(in crate::ui) struct Panel<'a> {
    pub app: &'a App,
    pub look: Look,
    pub scale: Scale,
}

impl Widget for Panel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Panel { app, look, scale } = self;
        let mut lines: Vec<Line> = Vec::new();
        let l = &app.scenario.limits;
        lines.push(Line::from(Span::styled(
            app.scenario.name.clone(),
            strong(),
        )));
        lines.push(Line::from(vec![
            head("Limits"),
            Span::raw(text(
                look,
                &format!(
                    "Amax {}°  Dmax {}  Sep {}",
                    l.amax_deg,
                    l.dmax_nmi.map_or("off".to_string(), |d| format!("{d}")),
                    l.separation_nmi
                ),
            )),
            Span::styled(" nmi", dim(look.color)),
        ]));
        plan_lines(app, look, &app.plan, app.ghost.as_ref(), &mut lines);
        search_lines(app, &mut lines);
        if app.mode == Mode::Inspect {
            inspector_lines(app, &mut lines);
        }
        if let Some(p) = app.playback.as_ref() {
            flight_lines(p, look, &mut lines);
        }
        // Events.
        if !app.events.is_empty() {
            lines.push(Line::from(head("Events")));
            let room = (area.height as usize)
                .saturating_sub(lines.len() + 5)
                .clamp(1, 6);
            for e in app.events.iter().rev().take(room).rev() {
                let style = match e.kind {
                    EventKind::Info => dim(look.color),
                    EventKind::Conflict => warn(look.color),
                };
                lines.push(Line::from(Span::styled(format!("  {}", e.text), style)));
            }
        }
        if let Some(m) = &app.message {
            lines.push(Line::from(Span::styled(m.clone(), warn(look.color))));
        }
        legend_lines(app, look, scale, &mut lines);
        let block = frame_block(look, " skyroute ");
        Paragraph::new(lines)
            .block(block)
            .wrap(Wrap { trim: false })
            .render(area, buf);
    }
}

/// The search: the algorithm, how far it got, and the state it expands.
fn search_lines(app: &App, lines: &mut Vec<Line<'_>>) {
    let st = app.search.stats();
    let state = if app.search.is_done() {
        if app.search.route().is_some() {
            "done: found"
        } else {
            "done: no route"
        }
    } else if app.animating {
        "running"
    } else if app.steps == 0 {
        "ready"
    } else {
        "paused"
    };
    lines.push(Line::from(vec![
        head("Search"),
        Span::raw(format!(
            "{} {}  expanded {}  open {}",
            if app.search.is_dijkstra() {
                "Dijkstra"
            } else {
                "A*"
            },
            state,
            st.expanded,
            app.search.open_len()
        )),
    ]));
    if app.steps > 0 && !app.search.is_done() {
        let e = app.search.last_expansion();
        // The start has no move behind it: its terms are all zero.
        let t = app
            .search
            .cost_of(e.state)
            .map(|c| c.terms)
            .unwrap_or_default();
        let (c, r) = app.scenario.grid.col_row(e.cell);
        lines.push(Line::from(vec![
            head("Node"),
            Span::raw(format!(
                "({c},{r}) F {:.2} = G {:.2} + H {:.2} + A {:.2} + D {:.2}",
                e.cost_so_far + e.h,
                t.distance_nmi,
                e.h,
                t.turn_cost,
                t.deviation_cost
            )),
        ]));
    }
}

/// The flight: its clock, its speed, and the separation now and at least.
fn flight_lines(p: &Playback, look: Look, lines: &mut Vec<Line<'_>>) {
    let now = p.sim.now();
    let (pos, _) = p.sim.position_at(now);
    let (_, traffic) = p.sim.forecast();
    let cur = traffic
        .iter()
        .filter_map(|x| x.position_at(now).map(|q| (q - pos).norm()))
        .fold(f64::INFINITY, f64::min);
    let f = p.sim.flight();
    lines.push(Line::from(vec![
        head("Flight"),
        Span::raw(format!(
            "t {} / {}  x{}  {}",
            mmss(now),
            mmss(p.sim.arrival_s()),
            p.speed,
            if p.playing { "playing" } else { "paused" }
        )),
    ]));
    // The route being flown: after an in-flight replan, not the t = 0 plan
    // of the route block above.
    let last = p.sim.replans().last().filter(|r| r.at_s > 0.0 && r.found);
    lines.push(Line::from(vec![
        head(""),
        Span::raw(format!(
            "flying {:.1} nmi to {}{}",
            f.distance_nmi,
            mmss(p.sim.arrival_s()),
            last.map_or(String::new(), |r| format!(", replan {}", mmss(r.from_s)))
        )),
    ]));
    let begun = f.conflicts.iter().filter(|c| c.from_s <= now).count();
    let ahead = f.conflicts.len() - begun;
    if !f.conflicts.is_empty() {
        lines.push(Line::from(vec![
            head(""),
            Span::styled(
                format!("conflicts {begun}, {ahead} ahead on this route"),
                warn(look.color),
            ),
        ]));
    }
    lines.push(Line::from(vec![
        head(""),
        Span::raw(format!(
            "sep now {}  min {}",
            if cur.is_finite() {
                format!("{cur:.1} nmi")
            } else {
                "-".into()
            },
            f.min_separation.as_ref().map_or("-".into(), |m| format!(
                "{:.2} nmi ({})",
                m.distance_nmi, m.callsign
            ))
        )),
    ]));
}
