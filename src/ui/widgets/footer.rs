//! The footer region: the mode, and the hints of its most used keys,
//! generated from the key table.

use super::text;
use crate::ui::app::App;
use crate::ui::keymap::bindings_of;
use crate::ui::theme::{Look, dim, strong};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

/// The footer of an app.
pub(in crate::ui) struct Footer<'a> {
    pub app: &'a App,
    pub look: Look,
}

impl Widget for Footer<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Footer { app, look } = self;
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
}
