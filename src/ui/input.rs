//! The keys in the bytes a terminal sends: a decoder that cannot wedge.
//!
//! A terminal sends a key as one byte (`q`, Ctrl-C is 0x03), a UTF-8
//! character, or an escape sequence (an arrow is `ESC [ A`). The decoder
//! reads the sequences by their grammar (ECMA-48: after `ESC [` come
//! parameter bytes 0x30 to 0x3F, intermediate bytes 0x20 to 0x2F, then one
//! final byte 0x40 to 0x7E), not by a list of the sequences it knows, so
//! that every sequence ends where the grammar says, known or not. What it
//! holds of an unfinished sequence is bounded in time and in size:
//!
//! - it is dropped [`ESCAPE_TIMEOUT`] after its last byte arrived, when no
//!   more has come (a lone `ESC` is then the Esc key);
//! - a control byte inside it (Ctrl-C, Enter) is the key it is, at once,
//!   and the sequence goes on (as a terminal treats controls inside one);
//!   `ESC` starts a new sequence, CAN (0x18) and SUB (0x1A) cancel it, a
//!   byte no sequence has (0x80 and up) ends it and is read afresh;
//! - past [`MAX_SEQUENCE`] bytes the rest is read but not kept.
//!
//! Complete sequences that are no key (a mouse report, a reply to a query,
//! a paste marker: the UI turns on none of them) are dropped whole, so
//! their bytes never come out as keys.
//!
//! It replaces crossterm 0.29's parser, which after `ESC [ <`, `ESC [ ?`
//! or `ESC [ 200 ~` waits, with no timeout, for the byte that ends the
//! report it expects (`m` or `M`, `u` or `c`, `ESC [ 201 ~`), and
//! swallows every key until then, Ctrl-C included.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// How long the decoder waits for the rest of an unfinished sequence after
/// its last byte: a terminal writes a key's sequence at once, and over a
/// slow link its bytes come well within this of each other. It is also
/// how long a lone Esc takes to count (vim's `ttimeoutlen`, tmux's
/// `escape-time`).
pub const ESCAPE_TIMEOUT: Duration = Duration::from_millis(50);

/// The most bytes of a sequence's parameters and intermediates kept; the
/// longest key sequence a terminal sends has about a dozen.
pub const MAX_SEQUENCE: usize = 32;

/// Where the decoder is in the grammar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    /// Between keys.
    Ground,
    /// After `ESC`.
    Escape,
    /// After `ESC [`: parameters and intermediates go to `seq`.
    Csi,
    /// Inside a control sequence that is no key or is too long: read to
    /// its final byte, and dropped.
    CsiIgnore,
    /// After `ESC O`: one more byte (`ESC O A` is an arrow in some modes).
    Ss3,
    /// Inside a UTF-8 character, `need` bytes more to come.
    Utf8 { need: u8 },
}

/// The decoder: feed it bytes as they are read, take the keys out; call
/// [`Decoder::expire`] at [`Decoder::deadline`] so that an unfinished
/// sequence ends.
#[derive(Debug)]
pub struct Decoder {
    state: State,
    /// The parameter and intermediate bytes of a control sequence, or the
    /// bytes of a UTF-8 character so far (at most [`MAX_SEQUENCE`]).
    seq: Vec<u8>,
    /// When the last byte of an unfinished sequence arrived.
    last: Option<Instant>,
    keys: VecDeque<KeyEvent>,
}

impl Default for Decoder {
    fn default() -> Self {
        Decoder::new()
    }
}

impl Decoder {
    pub fn new() -> Decoder {
        Decoder {
            state: State::Ground,
            seq: Vec::with_capacity(MAX_SEQUENCE),
            last: None,
            keys: VecDeque::new(),
        }
    }

    /// Decodes bytes that arrived at `now`. An unfinished sequence whose
    /// time was up before `now` ends first, as [`Decoder::expire`] ends it.
    pub fn feed(&mut self, bytes: &[u8], now: Instant) {
        self.expire(now);
        if bytes.is_empty() {
            return;
        }
        for &b in bytes {
            self.byte(b);
        }
        self.last = (self.state != State::Ground).then_some(now);
    }

    /// The next key decoded, oldest first.
    pub fn next_key(&mut self) -> Option<KeyEvent> {
        self.keys.pop_front()
    }

    /// When the unfinished sequence held ends if no byte comes first; `None`
    /// when there is none.
    pub fn deadline(&self) -> Option<Instant> {
        self.last.map(|t| t + ESCAPE_TIMEOUT)
    }

    /// Ends the unfinished sequence if its time is up at `now`: a lone
    /// `ESC` is the Esc key, `ESC [` and `ESC O` are Alt+`[` and Alt+`O`
    /// (what a terminal sends for those keys), anything longer is dropped.
    pub fn expire(&mut self, now: Instant) {
        if self.deadline().is_none_or(|d| now < d) {
            return;
        }
        match self.state {
            State::Escape => self.key(KeyCode::Esc, KeyModifiers::NONE),
            State::Csi if self.seq.is_empty() => self.key(KeyCode::Char('['), KeyModifiers::ALT),
            State::Ss3 => self.key(KeyCode::Char('O'), KeyModifiers::ALT),
            _ => {}
        }
        self.ground();
    }

    /// Whether a sequence is unfinished.
    pub fn is_pending(&self) -> bool {
        self.state != State::Ground
    }

    fn ground(&mut self) {
        self.state = State::Ground;
        self.seq.clear();
        self.last = None;
    }

    fn key(&mut self, code: KeyCode, modifiers: KeyModifiers) {
        self.keys.push_back(KeyEvent::new(code, modifiers));
    }

    fn byte(&mut self, b: u8) {
        match self.state {
            State::Ground => self.ground_byte(b),
            State::Escape => match b {
                b'[' => self.state = State::Csi,
                b'O' => self.state = State::Ss3,
                0x1b => self.key(KeyCode::Esc, KeyModifiers::NONE),
                0x20..=0x7e => {
                    self.ground();
                    self.ground_byte(b);
                    if let Some(k) = self.keys.back_mut() {
                        k.modifiers |= KeyModifiers::ALT;
                    }
                }
                0x7f => {
                    self.ground();
                    self.key(KeyCode::Backspace, KeyModifiers::ALT);
                }
                // A control or a byte no sequence has: Esc was a key.
                _ => {
                    self.key(KeyCode::Esc, KeyModifiers::NONE);
                    self.ground();
                    self.ground_byte(b);
                }
            },
            State::Csi | State::CsiIgnore => match b {
                0x20..=0x3f => {
                    // Intermediates (0x20 to 0x2F) come after every
                    // parameter: a parameter after one breaks the grammar.
                    let misplaced = b >= 0x30 && self.seq.last().is_some_and(|&l| l <= 0x2f);
                    if self.state == State::Csi && !misplaced && self.seq.len() < MAX_SEQUENCE {
                        self.seq.push(b);
                    } else {
                        self.state = State::CsiIgnore;
                        self.seq.clear();
                    }
                }
                0x40..=0x7e => {
                    if self.state == State::Csi {
                        self.csi(b);
                    }
                    self.ground();
                }
                _ => self.inside_byte(b),
            },
            State::Ss3 => match b {
                0x40..=0x7e => {
                    let code = match b {
                        b'A' => Some(KeyCode::Up),
                        b'B' => Some(KeyCode::Down),
                        b'C' => Some(KeyCode::Right),
                        b'D' => Some(KeyCode::Left),
                        b'H' => Some(KeyCode::Home),
                        b'F' => Some(KeyCode::End),
                        b'P'..=b'S' => Some(KeyCode::F(1 + b - b'P')),
                        _ => None,
                    };
                    if let Some(c) = code {
                        self.key(c, KeyModifiers::NONE);
                    }
                    self.ground();
                }
                _ => self.inside_byte(b),
            },
            State::Utf8 { need } => {
                if b & 0xc0 == 0x80 {
                    self.seq.push(b);
                    if need == 1 {
                        // `from_utf8` refuses overlong forms and surrogates.
                        if let Some(c) = std::str::from_utf8(&self.seq)
                            .ok()
                            .and_then(|s| s.chars().next())
                        {
                            self.char_key(c);
                        }
                        self.ground();
                    } else {
                        self.state = State::Utf8 { need: need - 1 };
                    }
                } else {
                    self.ground();
                    self.ground_byte(b);
                }
            }
        }
    }

    /// A byte inside an escape or control sequence that is not part of it.
    fn inside_byte(&mut self, b: u8) {
        match b {
            0x1b => {
                self.ground();
                self.state = State::Escape;
            }
            0x18 | 0x1a => self.ground(),
            // DEL is ignored inside a sequence, as terminals do.
            0x7f => {}
            0x00..=0x1f => self.ground_byte(b),
            _ => {
                self.ground();
                self.ground_byte(b);
            }
        }
    }

    fn ground_byte(&mut self, b: u8) {
        let ctrl = KeyModifiers::CONTROL;
        match b {
            0x1b => self.state = State::Escape,
            b'\r' => self.key(KeyCode::Enter, KeyModifiers::NONE),
            b'\t' => self.key(KeyCode::Tab, KeyModifiers::NONE),
            0x7f => self.key(KeyCode::Backspace, KeyModifiers::NONE),
            0x00 => self.key(KeyCode::Char(' '), ctrl),
            0x01..=0x1a => self.key(KeyCode::Char((b - 1 + b'a') as char), ctrl),
            0x1c..=0x1f => self.key(KeyCode::Char((b - 0x1c + b'4') as char), ctrl),
            0x20..=0x7e => self.char_key(b as char),
            // The lead byte of a 2, 3 or 4 byte character.
            0xc2..=0xf4 => {
                self.seq.clear();
                self.seq.push(b);
                let need = match b {
                    0xc2..=0xdf => 1,
                    0xe0..=0xef => 2,
                    _ => 3,
                };
                self.state = State::Utf8 { need };
            }
            // A continuation byte alone, or a byte UTF-8 never has.
            _ => {}
        }
    }

    fn char_key(&mut self, c: char) {
        let m = if c.is_uppercase() {
            KeyModifiers::SHIFT
        } else {
            KeyModifiers::NONE
        };
        self.key(KeyCode::Char(c), m);
    }

    /// A complete control sequence `ESC [ seq final`: the key it is, if any.
    fn csi(&mut self, fin: u8) {
        // Private parameters (`<` mouse, `?` reports, `=`, `>`) and
        // intermediates belong to no key the UI reads.
        if self
            .seq
            .iter()
            .any(|&b| (0x3c..=0x3f).contains(&b) || b <= 0x2f)
        {
            return;
        }
        let Ok(text) = std::str::from_utf8(&self.seq) else {
            return;
        };
        let mut params = Vec::with_capacity(2);
        for p in text.split(';') {
            // A sub-parameter (`1:3`) keeps its first number.
            let n = p.split(':').next().unwrap_or_default();
            params.push(if n.is_empty() {
                None
            } else {
                match n.parse::<u16>() {
                    Ok(v) => Some(v),
                    Err(_) => return,
                }
            });
        }
        if params.len() > 2 {
            return;
        }
        let first = params[0];
        let modifier = params.get(1).copied().flatten();
        let modifiers = modifier.map_or(KeyModifiers::NONE, modifiers_of);
        let code = match (fin, first) {
            (b'A', None | Some(1)) => KeyCode::Up,
            (b'B', None | Some(1)) => KeyCode::Down,
            (b'C', None | Some(1)) => KeyCode::Right,
            (b'D', None | Some(1)) => KeyCode::Left,
            (b'H', None | Some(1)) => KeyCode::Home,
            (b'F', None | Some(1)) => KeyCode::End,
            (b'P'..=b'S', None | Some(1)) => KeyCode::F(1 + fin - b'P'),
            (b'Z', None | Some(1)) => {
                self.key(KeyCode::BackTab, KeyModifiers::SHIFT | modifiers);
                return;
            }
            (b'~', Some(n)) => match n {
                1 | 7 => KeyCode::Home,
                2 => KeyCode::Insert,
                3 => KeyCode::Delete,
                4 | 8 => KeyCode::End,
                5 => KeyCode::PageUp,
                6 => KeyCode::PageDown,
                11..=15 => KeyCode::F((n - 10) as u8),
                17..=21 => KeyCode::F((n - 11) as u8),
                23 | 24 => KeyCode::F((n - 12) as u8),
                // 200 and 201 mark a paste, which the UI does not ask for.
                _ => return,
            },
            _ => return,
        };
        self.key(code, modifiers);
    }
}

/// The modifiers of a key sequence's second parameter: 1 plus a mask of
/// Shift 1, Alt 2, Ctrl 4.
fn modifiers_of(p: u16) -> KeyModifiers {
    let mask = p.saturating_sub(1);
    let mut m = KeyModifiers::NONE;
    if mask & 1 != 0 {
        m |= KeyModifiers::SHIFT;
    }
    if mask & 2 != 0 {
        m |= KeyModifiers::ALT;
    }
    if mask & 4 != 0 {
        m |= KeyModifiers::CONTROL;
    }
    m
}
