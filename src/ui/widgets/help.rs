//! The help region: a popup over the whole screen listing every key
//! binding once, grouped by the modes it works in, generated from the key
//! table; in two columns, scrolled together, when one is not tall enough.

use super::{frame_block, text};
use crate::ui::app::Mode;
use crate::ui::keymap::BINDINGS;
use crate::ui::theme::{Look, strong};
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget};

/// The help screen, scrolled this many lines.
pub(in crate::ui) struct Help {
    pub look: Look,
    pub scroll: u16,
}

impl Widget for Help {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Help { look, scroll } = self;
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
}
