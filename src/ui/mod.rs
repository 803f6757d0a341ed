//! The terminal UI, on top of the planning core, in the Elm shape: the
//! state in [`app`], the messages in [`Action`], `update` in [`update()`]
//! (which returns an [`Effect`] instead of doing I/O), the effects
//! performed by [`dispatch`], the key table in [`keymap`], a pure
//! [`render`](mod@render) of the state into a Buffer, and the look of each
//! layer in [`theme`]. This module runs the event loop; `terminal.rs` holds
//! the terminal (set up, read through the key decoder of [`input`], and
//! restored on every exit path: a quit, an error, a panic, a signal).

mod action;
pub mod app;
mod effect;
pub mod input;
pub mod keymap;
pub mod layout;
pub mod render;
mod terminal;
pub mod theme;
mod update;
mod widgets;

pub use action::{Action, Dir, Effect};
pub use effect::save_atomic;
pub use terminal::{NoTerminal, check_terminal};
pub use update::update;

use crate::error::Error;
use app::App;
use ratatui::crossterm::event::KeyEventKind;
use render::render;
use std::io;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};
use terminal::{Input, Session};
use theme::Look;

/// A frame while animating: about 30 per second.
pub const FRAME: Duration = Duration::from_millis(33);

/// The most time one tick carries: a stall (a long replan, a suspended
/// process) slows the animation down rather than making it jump.
pub const MAX_TICK: Duration = Duration::from_millis(264);

/// The time each animation tick covers: the time since the tick before
/// while the app animates, and none of the time it sat idle (paused, or
/// waiting for a key), so that a flight started or resumed after a wait
/// starts where it was.
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameClock {
    /// When the last tick was, while animating.
    last: Option<Instant>,
}

impl FrameClock {
    /// The tick's time at `now`, if the app animates: none for the first
    /// tick of an animation, then the time since the tick before, at most
    /// [`MAX_TICK`]. Not animating forgets the last tick.
    pub fn tick(&mut self, animating: bool, now: Instant) -> Option<Duration> {
        if !animating {
            self.last = None;
            return None;
        }
        let dt = self.last.map_or(Duration::ZERO, |t| {
            now.saturating_duration_since(t).min(MAX_TICK)
        });
        self.last = Some(now);
        Some(dt)
    }
}

/// Runs the UI until the user quits. It needs a terminal
/// ([`check_terminal`]), which is restored whatever happens: on a panic
/// (before it is reported), and on SIGTERM, SIGHUP, SIGINT or SIGQUIT,
/// after which the process ends as the signal would have ended it (so this
/// does not return then).
pub fn run(app: App, look: Look) -> Result<(), Error> {
    check_terminal().map_err(|e| Error::Terminal(io::Error::other(e)))?;
    let mut session = Session::open().map_err(Error::Terminal)?;
    let result = event_loop(&mut session, app, look);
    if let Some(signal) = session.close() {
        terminal::die_of(signal);
    }
    result.map_err(Error::Terminal)
}

fn event_loop(session: &mut Session, mut app: App, look: Look) -> io::Result<()> {
    let mut clock = FrameClock::default();
    let mut quit = false;
    loop {
        let frame = session
            .terminal()
            .draw(|f| render(&app, look, f.area(), f.buffer_mut()))?;
        app.viewport = (frame.area.width, frame.area.height);
        if quit {
            return Ok(());
        }
        // Idle, wait for input (no CPU); animating, wake for the next frame.
        let deadline = app.is_animating().then(|| Instant::now() + FRAME);
        match session.next(deadline)? {
            Some(Input::Key(k)) => {
                if k.kind == KeyEventKind::Press
                    && let Some(a) = keymap::lookup(app.mode, keymap::key_of(&k))
                {
                    quit |= dispatch(&mut app, a).is_break();
                }
            }
            // Leave through `run`, which gives the terminal back.
            Some(Input::Signal(_)) => return Ok(()),
            Some(Input::Closed) => {
                return Err(io::Error::new(
                    io::ErrorKind::UnexpectedEof,
                    "the terminal closed",
                ));
            }
            // A new size is drawn by the next frame.
            Some(Input::Resized) | None => {}
        }
        if let Some(dt) = clock.tick(app.is_animating(), Instant::now()) {
            quit |= dispatch(&mut app, Action::Tick(dt)).is_break();
        }
    }
}

/// Applies an action as the event loop does: `update`, then each effect it
/// asks for performed and its outcome fed back to `update`, until none is
/// left. Breaks when the user quits.
pub fn dispatch(app: &mut App, action: Action) -> ControlFlow<()> {
    let mut action = action;
    while let Some(effect) = update(app, action) {
        action = effect::perform(effect)?;
    }
    ControlFlow::Continue(())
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

/// Sends keys to an app as a person would type them, performing their
/// effects as the event loop does. A key with no binding in the current
/// mode does nothing; the keys after one that quits are not sent.
pub fn replay(app: &mut App, keys: &[keymap::Key]) {
    for &k in keys {
        if let Some(a) = keymap::lookup(app.mode, k)
            && dispatch(app, a).is_break()
        {
            break;
        }
    }
}
