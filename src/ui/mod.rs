//! The terminal UI, on top of the planning core: the Elm shape, with the
//! state and its `update` in [`app`], the key table in [`keymap`], a pure
//! [`render`] of the state into a Buffer, and the look of each layer in
//! [`theme`]. This module owns the terminal: it sets it up, runs the event
//! loop, and restores it on every exit path, a panic included.

pub mod app;
pub mod keymap;
pub mod render;
pub mod theme;

use app::{Action, App, update};
use ratatui::crossterm::event::{self, Event, KeyEventKind};
use render::{Look, render};
use std::io;
use std::time::{Duration, Instant};

/// A frame while animating: about 30 per second.
const FRAME: Duration = Duration::from_millis(33);

/// Runs the UI until the user quits. The terminal is restored whatever
/// happens (ratatui's panic hook restores it before a panic is reported).
pub fn run(app: App, look: Look) -> io::Result<()> {
    let mut terminal = match ratatui::try_init() {
        Ok(t) => t,
        Err(e) => {
            // It may have got as far as raw mode: undo what it did.
            ratatui::restore();
            return Err(e);
        }
    };
    let result = event_loop(&mut terminal, app, look);
    ratatui::restore();
    result
}

fn event_loop(terminal: &mut ratatui::DefaultTerminal, mut app: App, look: Look) -> io::Result<()> {
    let mut last = Instant::now();
    loop {
        let frame = terminal.draw(|f| render(&app, look, f.area(), f.buffer_mut()))?;
        app.viewport = (frame.area.width, frame.area.height);
        if app.quit {
            return Ok(());
        }
        // Idle, block on input (no CPU); animating, wake for the next frame.
        let ev = if app.is_animating() {
            if event::poll(FRAME)? {
                Some(event::read()?)
            } else {
                None
            }
        } else {
            Some(event::read()?)
        };
        if let Some(Event::Key(k)) = ev
            && k.kind == KeyEventKind::Press
            && let Some(a) = keymap::lookup(app.mode, keymap::key_of(&k))
        {
            update(&mut app, a);
        }
        let now = Instant::now();
        if app.is_animating() {
            update(&mut app, Action::Tick(now - last));
        }
        last = now;
    }
}

/// Replays keys into a new app and renders one frame as text, as `skyroute
/// render` prints it. Timings are hidden so that the frame depends only on
/// the scenario and the keys.
pub fn render_frame(mut app: App, keys: &[keymap::Key], look: Look, w: u16, h: u16) -> String {
    app.show_timings = false;
    app.viewport = (w, h);
    replay(&mut app, keys);
    render::render_to_string(&app, look, w, h)
}

/// Sends keys to an app as a person would type them. A key with no binding
/// in the current mode does nothing.
pub fn replay(app: &mut App, keys: &[keymap::Key]) {
    for &k in keys {
        if let Some(a) = keymap::lookup(app.mode, k) {
            update(app, a);
        }
        if app.quit {
            break;
        }
    }
}
