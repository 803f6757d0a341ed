//! Drawing: a pure function of the state into a ratatui Buffer. The map is
//! a grid of layers (each with its own glyph and colour), beside a panel of
//! figures, above a footer generated from the key table.

use super::app::{App, Mode, PlanView, airplane, best_label, rejections};
use super::keymap::{BINDINGS, bindings_of};
use super::theme::{ColorMode, Layer, cursor_style, dim, layer_style, strong, warn};
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Widget, Wrap};
use skyroute_core::model::airspace::CellId;
use skyroute_core::model::geometry::{
    Rect as NmiRect, TOUCH_EPS, cell_rect, point_segment_distance,
};
use skyroute_core::rules::Rule;

/// The narrowest the side panel gets.
const PANEL_MIN: u16 = 40;

/// The smallest terminal the UI draws in.
pub const MIN_WIDTH: u16 = 60;
pub const MIN_HEIGHT: u16 = 18;

/// Drawing options that come from the terminal, not the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Look {
    pub ascii: bool,
    pub color: ColorMode,
}

/// Draws the whole UI into `buf` over `area`.
pub fn render(app: &App, look: Look, area: Rect, buf: &mut Buffer) {
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        let msg = format!(
            "terminal too small: {} x {}, need {} x {}",
            area.width, area.height, MIN_WIDTH, MIN_HEIGHT
        );
        Paragraph::new(msg)
            .wrap(Wrap { trim: true })
            .render(area, buf);
        return;
    }
    let MapLayout {
        map,
        panel,
        footer,
        scale,
        ..
    } = map_layout(app, area);
    render_map(app, look, map, scale, buf);
    render_panel(app, look, panel, scale, buf);
    render_footer(app, look, footer, buf);
    if app.mode == Mode::Help {
        render_help(look, app.help_scroll, area, buf);
    }
    ascii_guard(look, area, buf);
}

/// Where things go in a terminal of a given size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapLayout {
    pub map: Rect,
    pub panel: Rect,
    pub footer: Rect,
    pub scale: Scale,
    /// Grid rows per terminal row when the whole grid is fitted.
    pub fit_sy: u32,
}

/// The layout of the UI over `area`: the map takes the width it needs at
/// its scale (leaving the panel at least PANEL_MIN columns), the panel the
/// rest, the footer the last row. `update` uses it too, to zoom and pan
/// from what is on the screen.
pub fn map_layout(app: &App, area: Rect) -> MapLayout {
    let [body, footer] = Layout::vertical([Constraint::Min(1), Constraint::Length(1)]).areas(area);
    let avail = body.width.saturating_sub(PANEL_MIN).max(12);
    let (w, h) = (avail - 2, body.height.saturating_sub(2));
    let scale = scale_for(app, app.view.zoom, w, h);
    let fit_sy = scale_for(app, None, w, h).sy;
    let g = app.scenario.grid;
    let natural = (g.cols as f64 / scale.sx).ceil().min(u16::MAX as f64) as u16 + 2;
    let map_w = natural.clamp(12, avail);
    let [map, panel] =
        Layout::horizontal([Constraint::Length(map_w), Constraint::Min(1)]).areas(body);
    MapLayout {
        map,
        panel,
        footer,
        scale,
        fit_sy,
    }
}

/// How grid cells map to terminal cells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Grid columns per terminal column (0.5: a cell is two columns wide).
    pub sx: f64,
    /// Grid rows per terminal row.
    pub sy: u32,
    /// Grid column and row-from-the-north at the top left.
    pub origin: (u32, u32),
}

/// The scale that fits the grid into `w x h` terminal cells (terminal cells
/// being about twice as tall as wide), or the view's zoom.
pub fn scale_for(app: &App, zoom: Option<u32>, w: u16, h: u16) -> Scale {
    let g = app.scenario.grid;
    let (w, h) = (w.max(1) as f64, h.max(1) as f64);
    // Square cells: a terminal cell is about twice as tall as wide, so a
    // terminal row holds `sy` grid rows and a column `sy / 2` grid columns.
    let sy = match zoom {
        Some(z) => z.max(1),
        None => {
            let mut sy = 1u32;
            while sy < 1 << 20
                && ((g.rows as f64 / sy as f64).ceil() > h
                    || (g.cols as f64 / (sy as f64 / 2.0)).ceil() > w)
            {
                sy *= 2;
            }
            sy
        }
    };
    let sx = sy as f64 / 2.0;
    let origin = if zoom.is_none() {
        (0, 0)
    } else {
        app.view.origin
    };
    Scale { sx, sy, origin }
}

/// The layer of every grid cell, at the time the map shows.
pub fn layers(app: &App) -> Vec<Layer> {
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
        if let Some(d) = rules.limits.dmax_nmi
            && rules.deviation(c) > d + 1e-9
        {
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
    let weather = weather_in_force(app);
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
        None => app.plan.plan.route.as_ref().map(|r| r.cells.clone()),
    };
    let ghost_cells: Option<Vec<CellId>> = match app.playback.as_ref() {
        Some(p) => p.ghost.clone(),
        None => app
            .ghost
            .as_ref()
            .and_then(|g| g.plan.route.as_ref())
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
    if let Some((p, _)) = airplane(app)
        && let Some(c) = g.cell_at(p)
    {
        put(&mut out, c, Layer::Airplane);
    }
    out
}

/// The weather the map shows: the flight's forecast in force, or the
/// scenario's at t = 0.
fn weather_in_force(app: &App) -> &[skyroute_core::model::airspace::Weather] {
    match app.playback.as_ref() {
        Some(p) => p.sim.forecast().0,
        None => &app.scenario.weather,
    }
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

/// The layers that fill cells, in rising priority.
const FILLS: [Layer; 4] = [
    Layer::Free,
    Layer::OutsideCorridor,
    Layer::Weather,
    Layer::Restricted,
];

fn render_map(app: &App, look: Look, area: Rect, scale: Scale, buf: &mut Buffer) {
    let g = app.scenario.grid;
    let title = format!(" {} x {} cells of {} nmi ", g.cols, g.rows, g.cell_nmi);
    let block = frame_block(look, &title);
    let inner = block.inner(area);
    block.render(area, buf);
    if inner.width == 0 || inner.height == 0 {
        return;
    }
    let layers = layers(app);
    let cursor = (app.mode == Mode::Inspect).then_some(app.cursor);
    for ty in 0..inner.height {
        let r0 = scale.origin.1 as u64 + ty as u64 * scale.sy as u64;
        if r0 >= g.rows as u64 {
            break;
        }
        for tx in 0..inner.width {
            let c0 = scale.origin.0 as f64 + tx as f64 * scale.sx;
            if c0 >= g.cols as f64 {
                break;
            }
            let c_lo = c0.floor() as u32;
            let c_hi = ((c0 + scale.sx).ceil() as u32).clamp(c_lo + 1, g.cols);
            let r_hi = (r0 + scale.sy as u64).min(g.rows as u64) as u32;
            // A block of grid cells shows its most common fill (ties go to
            // the higher layer), or the highest marker in it if higher.
            let mut marker: Option<Layer> = None;
            let mut fills = [0u32; FILLS.len()];
            let mut has_cursor = false;
            for rn in r0 as u32..r_hi {
                let row = g.rows - 1 - rn;
                for col in c_lo..c_hi {
                    let l = layers[g.id(col, row) as usize];
                    match FILLS.iter().position(|f| *f == l) {
                        Some(i) => fills[i] += 1,
                        None => marker = marker.max(Some(l)),
                    }
                    has_cursor |= cursor == Some((col, row));
                }
            }
            let fill = (0..FILLS.len())
                .filter(|&i| fills[i] > 0)
                .max_by_key(|&i| (fills[i], i))
                .map_or(Layer::Free, |i| FILLS[i]);
            // Faint markers (airway, search, previous route) stay under an
            // obstacle fill; the route, gates and aircraft go over it.
            let best = marker.map_or(fill, |m| m.max(fill));
            // The second column of a cell two columns wide repeats a fill
            // and leaves a point marker alone.
            let second_half = scale.sx < 1.0 && c0.fract() > 0.0;
            let glyph = if second_half && !best.is_fill() {
                ' '
            } else {
                best.glyph(look.ascii)
            };
            let style = if has_cursor {
                cursor_style(best, look.color)
            } else {
                layer_style(best, look.color)
            };
            let cell = &mut buf[(inner.x + tx, inner.y + ty)];
            cell.set_char(if has_cursor && glyph == ' ' {
                if look.ascii { '+' } else { '┼' }
            } else {
                glyph
            });
            cell.set_style(style);
        }
    }
}

fn fmt_delta(now: f64, before: Option<f64>, unit: &str, places: usize) -> String {
    match before {
        Some(b) if (now - b).abs() >= 0.5 * 10f64.powi(-(places as i32)) => {
            format!(" ({:+.*}{unit})", places, now - b)
        }
        _ => String::new(),
    }
}

fn mmss(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    format!("{}:{:02}", s / 60, s % 60)
}

fn render_panel(app: &App, look: Look, area: Rect, scale: Scale, buf: &mut Buffer) {
    let mut lines: Vec<Line> = Vec::new();
    let l = &app.scenario.limits;
    let head = |s: &'static str| Span::styled(format!("{s:<8}"), strong());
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
    // The search.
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
        let t = if e.state == skyroute_core::search::START {
            skyroute_core::rules::Terms::default()
        } else {
            app.rules.terms(&app.search.route_to(e.state).cells)
        };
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
    if app.mode == Mode::Inspect {
        inspector_lines(app, &mut lines);
    }
    // The flight.
    if let Some(p) = app.playback.as_ref() {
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
    // Events.
    if !app.events.is_empty() {
        lines.push(Line::from(head("Events")));
        let room = (area.height as usize)
            .saturating_sub(lines.len() + 5)
            .clamp(1, 6);
        for e in app.events.iter().rev().take(room).rev() {
            lines.push(Line::from(Span::styled(format!("  {e}"), dim(look.color))));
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

fn plan_lines(
    app: &App,
    look: Look,
    view: &PlanView,
    ghost: Option<&PlanView>,
    lines: &mut Vec<Line<'_>>,
) {
    let plan = &view.plan;
    let ghost = ghost.map(|g| &g.plan);
    let head = |s: &'static str| Span::styled(format!("{s:<8}"), strong());
    match (&plan.route, &plan.terms) {
        (Some(_), Some(t)) => {
            let g = ghost.and_then(|g| g.terms);
            lines.push(Line::from(vec![
                head("Route"),
                Span::raw(format!(
                    "cost {:.2}{}",
                    t.total,
                    fmt_delta(t.total, g.map(|x| x.total), "", 2)
                )),
            ]));
            let ft = plan.flight_time_s().unwrap_or(0.0);
            lines.push(Line::from(vec![
                head(""),
                Span::raw(format!(
                    "{:.1} nmi{}  {}{}",
                    t.distance_nmi,
                    fmt_delta(t.distance_nmi, g.map(|x| x.distance_nmi), " nmi", 1),
                    mmss(ft),
                    fmt_delta(ft, ghost.and_then(|g| g.flight_time_s()), " s", 0),
                )),
            ]));
            let sep = plan.min_separation.as_ref();
            lines.push(Line::from(vec![
                head(""),
                Span::raw(format!(
                    "min sep {}{}",
                    sep.map_or("- (no traffic)".into(), |s| format!(
                        "{:.2} nmi",
                        s.distance_nmi
                    )),
                    match (sep, ghost.and_then(|g| g.min_separation.as_ref())) {
                        (Some(a), Some(b)) =>
                            fmt_delta(a.distance_nmi, Some(b.distance_nmi), " nmi", 2),
                        _ => String::new(),
                    }
                )),
            ]));
        }
        _ => {
            lines.push(Line::from(vec![
                head("Route"),
                Span::styled("none", warn(look.color)),
            ]));
            let why: Vec<String> = Rule::ALL
                .iter()
                .filter(|&&r| plan.stats.rejected[r as usize] > 0)
                .map(|&r| format!("{} {}", r.as_str(), plan.stats.rejected[r as usize]))
                .collect();
            lines.push(Line::from(vec![
                head(""),
                Span::raw(format!("rejected: {}", why.join(", "))),
            ]));
            if let Some(x) = &view.relax {
                let mut opts = Vec::new();
                if let Some(a) = x.amax_deg {
                    opts.push(text(look, &format!("Amax {a:.1}°")));
                }
                match x.dmax_nmi {
                    Some(Some(d)) => opts.push(format!("Dmax {d:.1} nmi")),
                    Some(None) => opts.push("Dmax off".into()),
                    None => {}
                }
                if let Some(s) = x.separation_nmi {
                    opts.push(format!("sep {s:.2} nmi"));
                }
                lines.push(Line::from(vec![
                    head(""),
                    Span::raw(if opts.is_empty() {
                        "no single relaxation helps".to_string()
                    } else {
                        format!("route with: {}", opts.join(" or "))
                    }),
                ]));
            }
        }
    }
    lines.push(Line::from(vec![
        head(""),
        Span::styled(
            if app.show_timings {
                format!(
                    "replan {:.2} ms, {} expanded",
                    plan.elapsed.as_secs_f64() * 1e3,
                    plan.stats.expanded
                )
            } else {
                format!("replan: {} expanded", plan.stats.expanded)
            },
            dim(look.color),
        ),
    ]));
}

fn inspector_lines(app: &App, lines: &mut Vec<Line<'_>>) {
    let g = app.scenario.grid;
    let cell = app.cursor_cell();
    let (c, r) = app.cursor;
    let p = g.centre(cell);
    let head = |s: &'static str| Span::styled(format!("{s:<8}"), strong());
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
        weather_in_force(app)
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

fn legend_lines(app: &App, look: Look, scale: Scale, lines: &mut Vec<Line<'_>>) {
    let items = [
        (Layer::Restricted, "area"),
        (Layer::Weather, "weather"),
        (Layer::Route, "route"),
        (Layer::Ghost, "previous"),
        (Layer::Traffic, "traffic"),
        (Layer::Ring, "sep ring"),
        (Layer::Airplane, "own"),
        (Layer::Start, "start"),
        (Layer::Goal, "end"),
        (Layer::Open, "open"),
        (Layer::Closed, "expanded"),
        (Layer::Reference, "airway"),
        (Layer::OutsideCorridor, "out of Dmax"),
    ];
    let mut spans = vec![Span::styled(format!("{:<8}", "Legend"), strong())];
    for (l, name) in items {
        spans.push(Span::styled(
            l.glyph(look.ascii).to_string(),
            layer_style(l, look.color),
        ));
        spans.push(Span::raw(format!(" {name}  ")));
    }
    lines.push(Line::from(spans));
    // A scale bar ten map columns long.
    let nmi = app.scenario.grid.cell_nmi * scale.sx * 10.0;
    lines.push(Line::from(vec![
        Span::styled(format!("{:<8}", "Scale"), strong()),
        Span::raw(if look.ascii {
            "|--------| "
        } else {
            "├────────┤ "
        }),
        Span::raw(format!("{nmi} nmi")),
    ]));
}

fn render_footer(app: &App, look: Look, area: Rect, buf: &mut Buffer) {
    let mut spans = vec![Span::styled(
        format!(" {} ", app.mode.name()),
        strong().add_modifier(ratatui::style::Modifier::REVERSED),
    )];
    for b in bindings_of(app.mode).filter(|b| !b.hint.is_empty()) {
        let hint = text(look, b.hint);
        let (keys, words) = hint.split_once(' ').unwrap_or((&hint, ""));
        spans.push(Span::styled(format!(" {keys}"), strong()));
        spans.push(Span::styled(format!(" {words}"), dim(look.color)));
    }
    Paragraph::new(Line::from(spans)).render(area, buf);
}

fn render_help(look: Look, scroll: u16, area: Rect, buf: &mut Buffer) {
    let w = area.width.saturating_sub(4).min(118);
    let h = area.height.saturating_sub(2);
    let popup = Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + 1,
        width: w,
        height: h,
    };
    Clear.render(popup, buf);
    // Each binding once, under the modes it works in.
    let groups: [(&str, &[Mode]); 5] = [
        ("everywhere", &[Mode::Normal, Mode::Inspect, Mode::Help]),
        ("map and inspector", &[Mode::Normal, Mode::Inspect]),
        ("map", &[Mode::Normal]),
        ("inspector", &[Mode::Inspect]),
        ("help", &[Mode::Help]),
    ];
    let mut lines: Vec<Line> = Vec::new();
    for (name, modes) in groups {
        let rows: Vec<_> = BINDINGS.iter().filter(|b| b.modes == modes).collect();
        if rows.is_empty() {
            continue;
        }
        lines.push(Line::from(Span::styled(name.to_string(), strong())));
        for b in rows {
            lines.push(Line::from(vec![
                Span::styled(format!("  {:<8}", text(look, b.label)), strong()),
                Span::raw(b.description),
            ]));
        }
    }
    let block = frame_block(look, " keys (? or Esc closes) ");
    let inner = block.inner(popup);
    block.render(popup, buf);
    // Two columns when one is not tall enough, scrolled together (j/k)
    // when two are not either.
    if lines.len() <= inner.height as usize {
        Paragraph::new(lines).render(inner, buf);
    } else {
        let [left, right] = Layout::horizontal([Constraint::Fill(1), Constraint::Fill(1)])
            .spacing(2)
            .areas(inner);
        let rest = lines.split_off(lines.len().div_ceil(2));
        let max = (rest.len().max(lines.len()) as u16).saturating_sub(inner.height);
        let off = scroll.min(max);
        Paragraph::new(lines).scroll((off, 0)).render(left, buf);
        Paragraph::new(rest).scroll((off, 0)).render(right, buf);
    }
}

/// A bordered block, with ASCII borders where asked.
fn frame_block(look: Look, title: &str) -> Block<'static> {
    let b = Block::default()
        .borders(Borders::ALL)
        .title(title.to_string());
    if look.ascii {
        b.border_set(ratatui::symbols::border::Set {
            top_left: "+",
            top_right: "+",
            bottom_left: "+",
            bottom_right: "+",
            vertical_left: "|",
            vertical_right: "|",
            horizontal_top: "-",
            horizontal_bottom: "-",
        })
    } else {
        b
    }
}

/// Text as the look allows: arrows and symbols spelled out in ASCII.
fn text(look: Look, s: &str) -> String {
    if !look.ascii {
        return s.to_string();
    }
    s.replace('←', "Left")
        .replace('→', "Right")
        .replace('↑', "Up")
        .replace('↓', "Down")
        .replace('°', " deg")
        .replace('±', "+-")
}

/// In ASCII mode, anything the text left that is not ASCII becomes `?`,
/// so that the frame is ASCII whatever a name holds.
fn ascii_guard(look: Look, area: Rect, buf: &mut Buffer) {
    if !look.ascii {
        return;
    }
    for y in area.y..area.y + area.height {
        for x in area.x..area.x + area.width {
            let cell = &mut buf[(x, y)];
            if !cell.symbol().is_ascii() {
                cell.set_char('?');
            }
        }
    }
}

/// Renders the UI into a fresh buffer of `w x h` and returns it as text,
/// one line per row, trailing spaces trimmed.
pub fn render_to_string(app: &App, look: Look, w: u16, h: u16) -> String {
    let area = Rect::new(0, 0, w, h);
    let mut buf = Buffer::empty(area);
    render(app, look, area, &mut buf);
    buffer_text(&buf)
}

/// The text of a buffer, one line per row, trailing spaces trimmed.
pub fn buffer_text(buf: &Buffer) -> String {
    let a = buf.area;
    let mut out = String::new();
    for y in a.y..a.y + a.height {
        let mut line = String::new();
        for x in a.x..a.x + a.width {
            line.push_str(buf[(x, y)].symbol());
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}
