//! The panel's legend: each layer's glyph in its colour, and a scale bar
//! ten map columns long.

use super::head;
use crate::ui::app::App;
use crate::ui::layout::Scale;
use crate::ui::theme::{Layer, Look, layer_style};
use ratatui::text::{Line, Span};

pub(super) fn legend_lines(app: &App, look: Look, scale: Scale, lines: &mut Vec<Line<'_>>) {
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
    let mut spans = vec![head("Legend")];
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
        head("Scale"),
        Span::raw(if look.ascii {
            "|--------| "
        } else {
            "├────────┤ "
        }),
        Span::raw(format!("{nmi} nmi")),
    ]));
}
