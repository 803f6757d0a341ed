//! The map region: the grid drawn at the layout's scale, a block of grid
//! cells per terminal cell, each showing its most common fill or its
//! highest marker, and the cursor in the inspector.

use super::frame_block;
use super::layers::layers;
use crate::ui::app::{App, Mode};
use crate::ui::layout::Scale;
use crate::ui::theme::{Layer, Look, cursor_style, layer_style};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

/// The map of an app, at a scale.
pub(in crate::ui) struct MapView<'a> {
    pub app: &'a App,
    pub look: Look,
    pub scale: Scale,
}

/// The layers that fill cells, in rising priority.
const FILLS: [Layer; 4] = [
    Layer::Free,
    Layer::OutsideCorridor,
    Layer::Weather,
    Layer::Restricted,
];

impl Widget for MapView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let MapView { app, look, scale } = self;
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
}
