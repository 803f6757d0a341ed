//! The widgets, one per screen region: the map, the panel (with its route,
//! inspector and legend sections), the footer and the help. Each is a small
//! view borrowing the state, drawn by ratatui's `Widget`; this module holds
//! what they share (the frame, the headings, ASCII text).

mod footer;
mod help;
mod inspector;
mod layers;
mod legend;
mod map;
mod panel;
mod plan;

pub(super) use footer::Footer;
pub(super) use help::Help;
pub(super) use map::MapView;
pub(super) use panel::Panel;

use super::theme::{Look, strong};
use ratatui::text::Span;
use ratatui::widgets::{Block, Borders};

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

/// A heading in the panel's first column.
fn head(s: &str) -> Span<'static> {
    Span::styled(format!("{s:<8}"), strong())
}

fn mmss(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    format!("{}:{:02}", s / 60, s % 60)
}
