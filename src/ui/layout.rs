//! The layout: where the map, the panel and the footer go in a terminal of
//! a given size, and how grid cells map to terminal cells. Rendering draws
//! into it; `update` reads it too, to zoom and pan from what is on the
//! screen. It depends on the state alone.

use super::app::App;
use ratatui::layout::{Constraint, Layout, Rect};

/// The narrowest the side panel gets.
const PANEL_MIN: u16 = 40;

/// The smallest terminal the UI draws in.
pub(in crate::ui) const MIN_WIDTH: u16 = 60;
pub(in crate::ui) const MIN_HEIGHT: u16 = 18;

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
/// rest, the footer the last row.
pub(in crate::ui) fn map_layout(app: &App, area: Rect) -> MapLayout {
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
fn scale_for(app: &App, zoom: Option<u32>, w: u16, h: u16) -> Scale {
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

impl App {
    /// The layout of the last drawn frame (80 x 24 before the first).
    pub fn layout(&self) -> MapLayout {
        let (w, h) = self.viewport;
        map_layout(self, Rect::new(0, 0, w, h))
    }
}
