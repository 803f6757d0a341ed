//! How each map layer looks: a glyph of its own (so the view reads without
//! colour, and text snapshots mean something), an ASCII glyph for terminals
//! without Unicode, and a colour that degrades from true colour to 256 and
//! 16 colours, or to none under NO_COLOR; and the [`Look`], those drawing
//! options that come from the terminal.

use ratatui::style::{Color, Modifier, Style};

/// Drawing options that come from the terminal, not the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Look {
    pub ascii: bool,
    pub color: ColorMode,
}

/// The colours a terminal can show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorMode {
    /// 24-bit colour (COLORTERM=truecolor or 24bit).
    True,
    /// The xterm 256-colour palette (TERM contains 256).
    Indexed,
    /// The 16 ANSI colours: what SSH sessions without COLORTERM get.
    Basic,
    /// No colour at all (NO_COLOR is set).
    None,
}

impl ColorMode {
    /// The mode the environment asks for.
    pub fn detect() -> ColorMode {
        let var = |k: &str| std::env::var(k).unwrap_or_default();
        if !var("NO_COLOR").is_empty() {
            ColorMode::None
        } else if matches!(var("COLORTERM").as_str(), "truecolor" | "24bit") {
            ColorMode::True
        } else if var("TERM").contains("256") {
            ColorMode::Indexed
        } else {
            ColorMode::Basic
        }
    }
}

/// The layers of the map, lowest priority first: where several fall in one
/// terminal cell, the highest is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Layer {
    Free,
    /// Outside the Dmax corridor.
    OutsideCorridor,
    /// On the reference route (the straight line between the gates).
    Reference,
    /// On the search's open list (and not expanded at any heading).
    Open,
    /// Expanded by the search.
    Closed,
    /// The previous route (under the obstacles, which it must not hide).
    Ghost,
    Weather,
    Restricted,
    /// The separation ring around another aircraft.
    Ring,
    Route,
    /// The state being expanded.
    Current,
    Start,
    Goal,
    Traffic,
    Airplane,
}

impl Layer {
    /// The glyph, Unicode or ASCII.
    pub fn glyph(self, ascii: bool) -> char {
        let (u, a) = match self {
            Layer::Free => (' ', ' '),
            Layer::OutsideCorridor => ('░', ','),
            Layer::Reference => ('·', '.'),
            Layer::Closed => ('∘', ':'),
            Layer::Open => ('+', '+'),
            Layer::Weather => ('▓', '~'),
            Layer::Restricted => ('█', '#'),
            Layer::Ring => ('○', 'o'),
            Layer::Ghost => ('╌', '='),
            Layer::Route => ('●', '*'),
            Layer::Current => ('◎', 'X'),
            Layer::Start => ('S', 'S'),
            Layer::Goal => ('G', 'G'),
            Layer::Traffic => ('◆', '@'),
            Layer::Airplane => ('✈', 'A'),
        };
        if ascii { a } else { u }
    }

    /// Whether the glyph fills its cell (and so repeats across a cell two
    /// columns wide) rather than marking a point.
    pub(in crate::ui) fn is_fill(self) -> bool {
        matches!(
            self,
            Layer::Free | Layer::OutsideCorridor | Layer::Weather | Layer::Restricted
        )
    }
}

/// An RGB colour with its 256- and 16-colour stand-ins.
#[derive(Clone, Copy)]
struct Tint {
    rgb: (u8, u8, u8),
    indexed: u8,
    basic: Color,
}

const fn tint(rgb: (u8, u8, u8), indexed: u8, basic: Color) -> Tint {
    Tint {
        rgb,
        indexed,
        basic,
    }
}

/// The light map background.
const MAP_BG: Tint = tint((242, 240, 232), 255, Color::White);
/// Black, for the route.
pub const ROUTE_RGB: (u8, u8, u8) = (0, 0, 0);
/// Red, for restricted areas.
pub const RESTRICTED_RGB: (u8, u8, u8) = (204, 32, 32);
/// A darker red, for weather.
pub const WEATHER_RGB: (u8, u8, u8) = (128, 16, 40);

fn layer_tint(l: Layer) -> Tint {
    match l {
        Layer::Free => MAP_BG,
        Layer::OutsideCorridor => tint((200, 198, 190), 250, Color::Gray),
        Layer::Reference => tint((130, 130, 130), 244, Color::DarkGray),
        Layer::Closed => tint((70, 130, 180), 67, Color::Blue),
        Layer::Open => tint((30, 150, 60), 28, Color::Green),
        Layer::Weather => tint(WEATHER_RGB, 88, Color::Red),
        Layer::Restricted => tint(RESTRICTED_RGB, 160, Color::LightRed),
        Layer::Ring => tint((40, 80, 200), 26, Color::Blue),
        Layer::Ghost => tint((150, 150, 150), 246, Color::DarkGray),
        Layer::Route => tint(ROUTE_RGB, 16, Color::Black),
        Layer::Current => tint((200, 0, 200), 164, Color::Magenta),
        Layer::Start => tint((0, 110, 0), 22, Color::Green),
        Layer::Goal => tint((0, 110, 0), 22, Color::Green),
        Layer::Traffic => tint((20, 40, 160), 19, Color::Blue),
        Layer::Airplane => tint((0, 0, 0), 16, Color::Black),
    }
}

fn color(t: Tint, mode: ColorMode) -> Color {
    match mode {
        ColorMode::True => Color::Rgb(t.rgb.0, t.rgb.1, t.rgb.2),
        ColorMode::Indexed => Color::Indexed(t.indexed),
        ColorMode::Basic => t.basic,
        ColorMode::None => Color::Reset,
    }
}

/// The style of a map cell of a layer.
pub(in crate::ui) fn layer_style(l: Layer, mode: ColorMode) -> Style {
    if mode == ColorMode::None {
        return match l {
            Layer::Route | Layer::Airplane | Layer::Current => {
                Style::default().add_modifier(Modifier::BOLD)
            }
            _ => Style::default(),
        };
    }
    let bg = color(MAP_BG, mode);
    let fg = color(layer_tint(l), mode);
    let s = Style::default().fg(fg).bg(bg);
    match l {
        Layer::Route | Layer::Airplane | Layer::Traffic | Layer::Start | Layer::Goal => {
            s.add_modifier(Modifier::BOLD)
        }
        _ => s,
    }
}

/// The style of the cursor cell: the layer's, reversed.
pub(in crate::ui) fn cursor_style(l: Layer, mode: ColorMode) -> Style {
    layer_style(l, mode).add_modifier(Modifier::REVERSED)
}

/// Dim text in the panel.
pub(in crate::ui) fn dim(mode: ColorMode) -> Style {
    match mode {
        ColorMode::None => Style::default(),
        _ => Style::default().add_modifier(Modifier::DIM),
    }
}

/// Emphasised text in the panel.
pub(in crate::ui) fn strong() -> Style {
    Style::default().add_modifier(Modifier::BOLD)
}

/// Text that reports a problem.
pub(in crate::ui) fn warn(mode: ColorMode) -> Style {
    match mode {
        ColorMode::None => Style::default().add_modifier(Modifier::BOLD),
        m => Style::default()
            .fg(color(tint(RESTRICTED_RGB, 160, Color::LightRed), m))
            .add_modifier(Modifier::BOLD),
    }
}
