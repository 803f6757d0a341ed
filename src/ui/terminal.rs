//! The terminal while the UI holds it: set up, read, and given back the
//! same way on every exit.
//!
//! - [`Session::open`] puts the terminal in raw mode on the alternate
//!   screen, and [`Session::close`] puts it back: the normal screen, the
//!   cursor shown, the modes it had (`icanon echo isig` for a shell). So
//!   do the session's drop and the panic hook (before the panic is
//!   reported), whichever comes first; the others then have nothing to do.
//! - [`Session::next`] waits on the terminal and on a self-pipe of the
//!   signals with one `poll(2)`, reads what the terminal has with one
//!   `read(2)` (so it never blocks in a read), and decodes keys with
//!   [`Decoder`], which cannot wedge.
//! - SIGWINCH (noted by a `signal-hook` handler) wakes the loop to redraw
//!   at the new size.

use super::input::Decoder;
use ratatui::DefaultTerminal;
use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;
use ratatui::crossterm::event::KeyEvent;
use ratatui::crossterm::terminal::{
    EnterAlternateScreen, LeaveAlternateScreen, disable_raw_mode, enable_raw_mode,
};
use ratatui::crossterm::{cursor, execute};
use rustix::event::{PollFd, PollFlags, Timespec, poll};
use rustix::io::Errno;
use signal_hook::consts::SIGWINCH;
use signal_hook::{flag, low_level};
use std::io::{self, Read};
use std::os::unix::net::UnixStream;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, Once, OnceLock};
use std::time::Instant;

/// What [`Session::next`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Input {
    Key(KeyEvent),
    /// The terminal's size changed.
    Resized,
    /// The terminal is gone (end of input: a hangup).
    Closed,
}

/// The signal handlers' state, set up once per process.
struct Signals {
    resized: Arc<AtomicBool>,
    /// The self-pipe's reading end: a byte for each signal, to wake `poll`.
    wake: UnixStream,
}

impl Signals {
    /// The handlers, registered the first time.
    fn get() -> io::Result<&'static Signals> {
        static SIGNALS: OnceLock<Signals> = OnceLock::new();
        static REGISTERING: Mutex<()> = Mutex::new(());
        let _one_at_a_time = REGISTERING.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(s) = SIGNALS.get() {
            return Ok(s);
        }
        let s = Signals::register()?;
        Ok(SIGNALS.get_or_init(|| s))
    }

    fn register() -> io::Result<Signals> {
        let (wake, write) = UnixStream::pair()?;
        wake.set_nonblocking(true)?;
        let s = Signals {
            resized: Arc::new(AtomicBool::new(false)),
            wake,
        };
        flag::register(SIGWINCH, s.resized.clone())?;
        low_level::pipe::register(SIGWINCH, write)?;
        Ok(s)
    }

    /// Empties the self-pipe (before the flags are read, so that no
    /// signal is missed).
    fn drain(&self) {
        let mut buf = [0u8; 64];
        while matches!((&self.wake).read(&mut buf), Ok(n) if n > 0) {}
    }
}

/// Whether the terminal is set up for the UI (for [`restore`], which the
/// panic hook calls too).
static ACTIVE: AtomicBool = AtomicBool::new(false);

/// Gives the terminal back, once: the normal screen, the cursor shown, the
/// modes it had before raw mode. Best effort: a terminal that is gone
/// cannot be written to.
fn restore() {
    if ACTIVE.swap(false, Ordering::SeqCst) {
        let _ = execute!(io::stdout(), LeaveAlternateScreen, cursor::Show);
        let _ = disable_raw_mode();
    }
}

/// Restores the terminal before a panic is reported (set once; it chains
/// to the hook before it).
fn install_panic_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore();
            previous(info);
        }));
    });
}

/// The terminal, held by the UI.
pub(super) struct Session {
    terminal: DefaultTerminal,
    signals: &'static Signals,
    decoder: Decoder,
    buf: [u8; 1024],
    /// Whether the terminal was given back.
    closed: bool,
}

impl Session {
    /// Registers the signal handlers, then sets the terminal up: raw mode
    /// and the alternate screen. What it did is undone if it fails.
    pub(super) fn open() -> io::Result<Session> {
        let signals = Signals::get()?;
        install_panic_hook();
        signals.drain();
        signals.resized.store(false, Ordering::SeqCst);
        ACTIVE.store(true, Ordering::SeqCst);
        let setup = (|| {
            enable_raw_mode()?;
            execute!(io::stdout(), EnterAlternateScreen)?;
            Terminal::new(CrosstermBackend::new(io::stdout()))
        })();
        match setup {
            Ok(terminal) => Ok(Session {
                terminal,
                signals,
                decoder: Decoder::new(),
                buf: [0; 1024],
                closed: false,
            }),
            Err(e) => {
                restore();
                Err(e)
            }
        }
    }

    pub(super) fn terminal(&mut self) -> &mut DefaultTerminal {
        &mut self.terminal
    }

    /// The next input, waiting for it until `deadline` (`None` when it
    /// is reached; no deadline waits as long as it takes, using no CPU).
    /// A resize comes first, then keys in the order typed.
    pub(super) fn next(&mut self, deadline: Option<Instant>) -> io::Result<Option<Input>> {
        let stdin = io::stdin();
        loop {
            if self.signals.resized.swap(false, Ordering::SeqCst) {
                return Ok(Some(Input::Resized));
            }
            let now = Instant::now();
            self.decoder.expire(now);
            if let Some(k) = self.decoder.next_key() {
                return Ok(Some(Input::Key(k)));
            }
            if deadline.is_some_and(|d| d <= now) {
                return Ok(None);
            }
            let until = deadline.into_iter().chain(self.decoder.deadline()).min();
            let timeout = until
                .map(|t| Timespec::try_from(t.saturating_duration_since(now)))
                .transpose()
                .map_err(|_| io::Error::other("a wait too long for poll"))?;
            let mut fds = [
                PollFd::new(&stdin, PollFlags::IN),
                PollFd::new(&self.signals.wake, PollFlags::IN),
            ];
            match poll(&mut fds, timeout.as_ref()) {
                Ok(_) => {}
                Err(Errno::INTR) => continue,
                Err(e) => return Err(e.into()),
            }
            let (tty, wake) = (fds[0].revents(), fds[1].revents());
            if wake.contains(PollFlags::IN) {
                self.signals.drain();
            }
            if tty.intersects(PollFlags::IN | PollFlags::HUP | PollFlags::ERR) {
                // One read: poll said there is something, so it does not
                // block (a second one could).
                match rustix::io::read(&stdin, &mut self.buf) {
                    Ok(0) | Err(Errno::IO) => return Ok(Some(Input::Closed)),
                    Ok(n) => self.decoder.feed(&self.buf[..n], Instant::now()),
                    Err(Errno::INTR | Errno::AGAIN) => {}
                    Err(e) => return Err(e.into()),
                }
            } else if tty.contains(PollFlags::NVAL) {
                return Err(io::Error::other("standard input was closed"));
            }
        }
    }

    /// Gives the terminal back.
    pub(super) fn close(mut self) {
        self.finish();
    }

    fn finish(&mut self) {
        if !self.closed {
            self.closed = true;
            // Shown through ratatui too, so that its drop has nothing to do.
            let _ = self.terminal.show_cursor();
            restore();
        }
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        self.finish();
    }
}
