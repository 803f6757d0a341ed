//! The terminal while the UI holds it: set up, read, and given back the
//! same way on every exit.
//!
//! - [`check_terminal`] refuses to start unless standard input and output
//!   are both terminals, before anything is written.
//! - [`Session::open`] puts the terminal in raw mode on the alternate
//!   screen, and [`Session::close`] puts it back: the normal screen, the
//!   cursor shown, the modes it had (`icanon echo isig` for a shell). So
//!   do the session's drop and the panic hook (before the panic is
//!   reported), whichever comes first; the others then have nothing to do.
//! - [`Session::next`] waits on the terminal and on a self-pipe of the
//!   signals with one `poll(2)`, reads what the terminal has with one
//!   `read(2)` (so it never blocks in a read), and decodes keys with
//!   [`Decoder`], which cannot wedge.
//! - SIGTERM, SIGHUP, SIGINT and SIGQUIT are noted by their handlers
//!   (`signal-hook`) and end the event loop, which leaves through the same
//!   restore; [`die_of`] then ends the process as the signal would have
//!   (the shell sees 128 + its number). A second one while the terminal is
//!   given back ends the process at once, and outside the UI they do what
//!   they would without it. In raw mode the terminal sends Ctrl-C and
//!   Ctrl-\ as keys, not signals: these come from `kill` or a hangup.
//!   SIGWINCH wakes the loop to redraw at the new size.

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
use signal_hook::consts::{SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGWINCH};
use signal_hook::{flag, low_level};
use std::fmt;
use std::io::{self, IsTerminal, Read};
use std::os::unix::net::UnixStream;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, Once, OnceLock};
use std::time::Instant;

/// The signals that end the UI, the terminal given back first.
const ENDING_SIGNALS: [i32; 4] = [SIGTERM, SIGHUP, SIGINT, SIGQUIT];

/// Why the UI cannot start: standard input or output is not a terminal
/// (a pipe, a file, `/dev/null`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoTerminal {
    /// Which is not a terminal, as a clause: "standard input is not one".
    pub why: &'static str,
}

impl fmt::Display for NoTerminal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the terminal UI needs a terminal, and {}; without one, `skyroute plan FILE` \
             plans a route and `skyroute render FILE` draws a frame of the UI as text",
            self.why
        )
    }
}

impl std::error::Error for NoTerminal {}

/// Whether the UI can run here: standard input and output both terminals.
pub fn check_terminal() -> Result<(), NoTerminal> {
    let why = match (io::stdin().is_terminal(), io::stdout().is_terminal()) {
        (true, true) => return Ok(()),
        (false, true) => "standard input is not one",
        (true, false) => "standard output is not one",
        (false, false) => "neither standard input nor standard output is one",
    };
    Err(NoTerminal { why })
}

/// What [`Session::next`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Input {
    Key(KeyEvent),
    /// The terminal's size changed.
    Resized,
    /// One of [`ENDING_SIGNALS`] came.
    Signal(i32),
    /// The terminal is gone (end of input: a hangup).
    Closed,
}

/// The signal handlers' state, set up once per process.
struct Signals {
    /// The ending signal that came, 0 for none.
    caught: Arc<AtomicUsize>,
    resized: Arc<AtomicBool>,
    /// Whether an ending signal does what it would without the UI: outside
    /// a session, and once one has come (the second ends the process).
    uncaught: Arc<AtomicBool>,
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
            caught: Arc::new(AtomicUsize::new(0)),
            resized: Arc::new(AtomicBool::new(false)),
            // Until a session starts (and should registering fail half way),
            // the signals do what they always do.
            uncaught: Arc::new(AtomicBool::new(true)),
            wake,
        };
        for sig in ENDING_SIGNALS {
            // In this order: the default action if uncaught; else note it,
            // arm the default for a second one, and wake the loop.
            flag::register_conditional_default(sig, s.uncaught.clone())?;
            flag::register_usize(sig, s.caught.clone(), sig as usize)?;
            flag::register(sig, s.uncaught.clone())?;
            low_level::pipe::register(sig, write.try_clone()?)?;
        }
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

    fn caught(&self) -> Option<i32> {
        match self.caught.load(Ordering::SeqCst) {
            0 => None,
            s => i32::try_from(s).ok(),
        }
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
        signals.caught.store(0, Ordering::SeqCst);
        signals.resized.store(false, Ordering::SeqCst);
        ACTIVE.store(true, Ordering::SeqCst);
        signals.uncaught.store(false, Ordering::SeqCst);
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
                signals.uncaught.store(true, Ordering::SeqCst);
                Err(e)
            }
        }
    }

    pub(super) fn terminal(&mut self) -> &mut DefaultTerminal {
        &mut self.terminal
    }

    /// The next input, waiting for it until `deadline` (`None` when it
    /// is reached; no deadline waits as long as it takes, using no CPU).
    /// Signals come first, then keys in the order typed.
    pub(super) fn next(&mut self, deadline: Option<Instant>) -> io::Result<Option<Input>> {
        let stdin = io::stdin();
        loop {
            if let Some(sig) = self.signals.caught() {
                return Ok(Some(Input::Signal(sig)));
            }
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

    /// Gives the terminal back, and tells which ending signal came, if one
    /// did (for [`die_of`]). From here the signals do what they would
    /// without the UI.
    pub(super) fn close(mut self) -> Option<i32> {
        self.finish()
    }

    fn finish(&mut self) -> Option<i32> {
        if !self.closed {
            self.closed = true;
            // Shown through ratatui too, so that its drop has nothing to do.
            let _ = self.terminal.show_cursor();
            restore();
            self.signals.uncaught.store(true, Ordering::SeqCst);
        }
        self.signals.caught()
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        self.finish();
    }
}

/// Ends the process as `signal` would have had the UI not caught it (the
/// terminal given back first): the shell sees 128 + its number, and
/// SIGQUIT dumps core where the system's settings say to.
pub(super) fn die_of(signal: i32) -> ! {
    let _ = low_level::emulate_default_handler(signal);
    // Only a signal whose default does not end the process gets here.
    std::process::exit(128 + signal)
}
