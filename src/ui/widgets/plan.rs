//! The panel's route section: the plan's cost, length, flight time and
//! separation, each beside its change from the previous plan; or, with no
//! route, what the search rejected and the relaxations that would give one.

use super::{head, mmss, text};
use crate::ui::app::{App, PlanView};
use crate::ui::theme::{Look, dim, warn};
use ratatui::text::{Line, Span};
use skyroute_core::rules::Rule;

pub(super) fn plan_lines(
    app: &App,
    look: Look,
    view: &PlanView,
    ghost: Option<&PlanView>,
    lines: &mut Vec<Line<'_>>,
) {
    let plan = &view.plan;
    let ghost = ghost.map(|g| &g.plan);
    match (plan.route(), plan.terms()) {
        (Some(_), Some(t)) => {
            let g = ghost.and_then(|g| g.terms().copied());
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
            let sep = plan.min_separation();
            lines.push(Line::from(vec![
                head(""),
                Span::raw(format!(
                    "min sep {}{}",
                    sep.map_or("- (no traffic)".into(), |s| format!(
                        "{:.2} nmi",
                        s.distance_nmi
                    )),
                    match (sep, ghost.and_then(|g| g.min_separation())) {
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
                // Rounded up, so that the value shown gives the route.
                let up = |x: f64| (x * 10.0).ceil() / 10.0;
                if let Some(a) = x.amax_deg {
                    opts.push(text(look, &format!("Amax {:.1}°", up(a))));
                }
                match x.dmax_nmi {
                    Some(Some(d)) => opts.push(format!("Dmax {:.1} nmi", up(d))),
                    Some(None) => opts.push("Dmax off".into()),
                    None => {}
                }
                if let Some(d) = x.departure_delay_s {
                    opts.push(format!("depart {d:.0} s later"));
                }
                lines.push(Line::from(vec![
                    head(""),
                    Span::raw(match (opts.is_empty(), x.stopped.is_some()) {
                        (true, false) => "no single change helps".to_string(),
                        (true, true) => "no change found in time".to_string(),
                        (false, stopped) => format!(
                            "route with: {}{}",
                            opts.join(" or "),
                            if stopped { " (search cut short)" } else { "" }
                        ),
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

fn fmt_delta(now: f64, before: Option<f64>, unit: &str, places: usize) -> String {
    match before {
        Some(b) if (now - b).abs() >= 0.5 * 10f64.powi(-(places as i32)) => {
            format!(" ({:+.*}{unit})", places, now - b)
        }
        _ => String::new(),
    }
}
