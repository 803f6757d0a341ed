//! Drawing: a pure function of the state into a ratatui Buffer. It lays
//! out the regions (see [`layout`](super::layout)) and draws a widget in
//! each: the map, beside the panel, above the footer, and the help over
//! them when it is open.

use super::app::{App, Mode};
use super::layout::{MIN_HEIGHT, MIN_WIDTH, MapLayout, map_layout};
use super::theme::Look;
use super::widgets::{Footer, Help, MapView, Panel};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::{Paragraph, Widget, Wrap};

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
    MapView { app, look, scale }.render(map, buf);
    Panel { app, look, scale }.render(panel, buf);
    Footer { app, look }.render(footer, buf);
    if app.mode == Mode::Help {
        Help {
            look,
            scroll: app.help_scroll,
        }
        .render(area, buf);
    }
    ascii_guard(look, area, buf);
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
pub(in crate::ui) fn render_to_string(app: &App, look: Look, w: u16, h: u16) -> String {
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
