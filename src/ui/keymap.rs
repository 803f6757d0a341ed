//! The key bindings, as a table of data: one row per key, with the modes it
//! works in, the action it sends and a description. The help screen and the
//! footer are generated from this table, and a test checks that no two rows
//! of one mode share a key.

use super::action::{Action, Dir};
use super::app::Mode;
use crate::error::Error;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// A key: a code and whether Ctrl is held (Shift is in the character).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Key {
    pub code: KeyCode,
    pub ctrl: bool,
}

const fn ch(c: char) -> Key {
    Key {
        code: KeyCode::Char(c),
        ctrl: false,
    }
}

const fn code(code: KeyCode) -> Key {
    Key { code, ctrl: false }
}

const fn ctrl(c: char) -> Key {
    Key {
        code: KeyCode::Char(c),
        ctrl: true,
    }
}

/// One row of the table.
#[derive(Clone, Debug)]
pub struct Binding {
    pub keys: &'static [Key],
    /// How the keys are written in the help and footer.
    pub label: &'static str,
    pub modes: &'static [Mode],
    pub action: Action,
    pub description: &'static str,
    /// The footer's text for this row (keys and a word or two), which shows
    /// the most used keys of the mode; empty for keys left to the help.
    pub hint: &'static str,
}

const fn bind(
    keys: &'static [Key],
    label: &'static str,
    modes: &'static [Mode],
    action: Action,
    description: &'static str,
    hint: &'static str,
) -> Binding {
    Binding {
        keys,
        label,
        modes,
        action,
        description,
        hint,
    }
}

const MAP: &[Mode] = &[Mode::Normal, Mode::Inspect];
const NORMAL: &[Mode] = &[Mode::Normal];
const INSPECT: &[Mode] = &[Mode::Inspect];
const HELP: &[Mode] = &[Mode::Help];
const ALL: &[Mode] = &[Mode::Normal, Mode::Inspect, Mode::Help];

/// Every key binding: keys, label, modes, action, description, footer hint.
#[rustfmt::skip]
pub const BINDINGS: &[Binding] = &[
    bind(&[ch('q'), ctrl('c')], "q", ALL, Action::Quit, "quit", "q quit"),
    bind(&[code(KeyCode::Esc)], "Esc", NORMAL, Action::Quit, "quit", ""),
    bind(&[ch('?')], "?", MAP, Action::ToggleHelp, "help: this screen", "? help"),
    bind(&[ch('?'), code(KeyCode::Esc)], "?/Esc", HELP, Action::ToggleHelp, "close the help", "?/Esc close"),
    bind(&[code(KeyCode::Down), ch('j')], "↓/j", HELP, Action::HelpScroll(1), "scroll the help down", "j/k scroll"),
    bind(&[code(KeyCode::Up), ch('k')], "↑/k", HELP, Action::HelpScroll(-1), "scroll the help up", ""),
    // The search.
    bind(&[ch('n')], "n", MAP, Action::Step, "search: expand one state", "n step"),
    bind(&[ch('N')], "N", MAP, Action::StepMany, "search: expand 100 states", ""),
    bind(&[ch('b')], "b", MAP, Action::StepBack, "search: step back one expansion", ""),
    bind(&[ch('r')], "r", MAP, Action::ToggleRun, "search: run animated / pause", "r run"),
    bind(&[ch('e'), code(KeyCode::Enter)], "e/Enter", MAP, Action::RunToEnd, "search: run to the end", ""),
    bind(&[ch('x')], "x", MAP, Action::ToggleSets, "show the open and closed sets after the search", ""),
    bind(&[ch('c')], "c", MAP, Action::Restart, "search: restart from the start gate", ""),
    // Live limits.
    bind(&[ch('a')], "a", MAP, Action::Amax(-5.0), "Amax -5 deg, replan", ""),
    bind(&[ch('A')], "A", MAP, Action::Amax(5.0), "Amax +5 deg, replan", "a/A Amax"),
    bind(&[ch('d')], "d", MAP, Action::Dmax(-2.0), "Dmax -2 nmi, replan", ""),
    bind(&[ch('D')], "D", MAP, Action::Dmax(2.0), "Dmax +2 nmi, replan", "d/D Dmax"),
    bind(&[ch('o')], "o", MAP, Action::DmaxToggle, "Dmax off / back on, replan", ""),
    bind(&[ch('s')], "s", MAP, Action::Separation(-0.5), "separation -0.5 nmi, replan", ""),
    bind(&[ch('S')], "S", MAP, Action::Separation(0.5), "separation +0.5 nmi, replan", "s/S sep"),
    // Flight playback.
    bind(&[ch(' ')], "Space", MAP, Action::TogglePlay, "flight: play / pause", "Space fly"),
    bind(&[ch('.')], ".", MAP, Action::Scrub(10.0), "flight: forward 10 s", ""),
    bind(&[ch(',')], ",", MAP, Action::Scrub(-10.0), "flight: back 10 s", ""),
    bind(&[ch('>')], ">", MAP, Action::Speed(2.0), "flight: play twice as fast", ""),
    bind(&[ch('<')], "<", MAP, Action::Speed(0.5), "flight: play half as fast", ""),
    bind(&[ch('0')], "0", MAP, Action::Rewind, "flight: back to t = 0", ""),
    // The view.
    bind(&[ch('i')], "i", MAP, Action::ToggleInspect, "inspector: cursor on / off", "i inspect"),
    bind(&[code(KeyCode::Esc)], "Esc", INSPECT, Action::ToggleInspect, "leave the inspector", ""),
    bind(&[code(KeyCode::Left), ch('h')], "←/h", MAP, Action::Move(Dir::West), "move the cursor (inspector) or pan west", ""),
    bind(&[code(KeyCode::Down), ch('j')], "↓/j", MAP, Action::Move(Dir::South), "move the cursor or pan south", ""),
    bind(&[code(KeyCode::Up), ch('k')], "↑/k", MAP, Action::Move(Dir::North), "move the cursor or pan north", ""),
    bind(&[code(KeyCode::Right), ch('l')], "→/l", MAP, Action::Move(Dir::East), "move the cursor or pan east", ""),
    bind(&[ch('z')], "z", MAP, Action::Zoom(true), "zoom in", ""),
    bind(&[ch('Z')], "Z", MAP, Action::Zoom(false), "zoom out", ""),
    bind(&[ch('f')], "f", MAP, Action::Fit, "fit the whole grid", ""),
    // Editing.
    bind(&[ch('g')], "g", INSPECT, Action::SetStart, "put the start gate at the cursor, replan", "g start"),
    bind(&[ch('G')], "G", INSPECT, Action::SetGoal, "put the end gate at the cursor, replan", "G goal"),
    bind(&[ch('t')], "t", INSPECT, Action::ToggleCell, "toggle a restricted cell at the cursor, replan", "t cell"),
    bind(&[ch('R')], "R", MAP, Action::Random, "new random scenario (next seed)", ""),
    bind(&[ch('w')], "w", MAP, Action::Save, "save the scenario (atomic write)", ""),
    bind(&[ch('L')], "L", MAP, Action::Reload, "reload the scenario file", ""),
];

/// The action a key sends in a mode.
pub fn lookup(mode: Mode, key: Key) -> Option<Action> {
    BINDINGS
        .iter()
        .find(|b| b.modes.contains(&mode) && b.keys.contains(&key))
        .map(|b| b.action.clone())
}

/// The key of a crossterm key event.
pub(in crate::ui) fn key_of(e: &KeyEvent) -> Key {
    let ctrl = e.modifiers.contains(KeyModifiers::CONTROL);
    let code = match e.code {
        // Some terminals send Shift+letter as a lowercase char with SHIFT.
        KeyCode::Char(c) if e.modifiers.contains(KeyModifiers::SHIFT) => {
            KeyCode::Char(c.to_ascii_uppercase())
        }
        c => c,
    };
    Key { code, ctrl }
}

/// The keys written as `--keys` takes them: characters stand for
/// themselves, and `<Enter>`, `<Esc>`, `<Space>`, `<Left>`, `<Right>`,
/// `<Up>`, `<Down>`, `<Tab>` and `<C-c>` for those keys.
pub fn parse_keys(s: &str) -> Result<Vec<Key>, Error> {
    let mut out = Vec::new();
    let mut rest = s;
    while let Some(c) = rest.chars().next() {
        if c == '<'
            && let Some(end) = rest.find('>')
            && end > 1
        {
            let name = &rest[1..end];
            let key = match name.to_ascii_lowercase().as_str() {
                "enter" | "cr" => code(KeyCode::Enter),
                "esc" => code(KeyCode::Esc),
                "space" => ch(' '),
                "left" => code(KeyCode::Left),
                "right" => code(KeyCode::Right),
                "up" => code(KeyCode::Up),
                "down" => code(KeyCode::Down),
                "tab" => code(KeyCode::Tab),
                "lt" => ch('<'),
                "gt" => ch('>'),
                "c-c" => ctrl('c'),
                _ => {
                    return Err(Error::Keys {
                        name: name.to_string(),
                    });
                }
            };
            out.push(key);
            rest = &rest[end + 1..];
        } else {
            out.push(ch(c));
            rest = &rest[c.len_utf8()..];
        }
    }
    Ok(out)
}

/// The bindings of a mode, in table order.
pub fn bindings_of(mode: Mode) -> impl Iterator<Item = &'static Binding> {
    BINDINGS.iter().filter(move |b| b.modes.contains(&mode))
}
