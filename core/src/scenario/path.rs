//! The field paths that validation reports ([`At`], [`Invalid`]), and how
//! messages write them; the error itself is [`crate::error::LoadError`].

#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Seg {
    Key(String),
    Index(usize),
}

/// A path as messages write it, `restricted[2].circle.radius_nmi`; a key
/// that is not a bare TOML key is quoted.
pub(super) fn format_path(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                let bare = !k.is_empty()
                    && k.chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
                if bare {
                    s.push_str(k);
                } else {
                    s.push_str(&format!("{k:?}"));
                }
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// The most characters of a message: the input it quotes is cut.
pub(crate) const MAX_MESSAGE_CHARS: usize = 300;

/// A message on one line that shows what it quotes (of a file, a key):
/// control characters escaped (`\n`, `\u{0}`), invisible ones too (a
/// byte-order mark, zero-width and direction marks), and cut after
/// [`MAX_MESSAGE_CHARS`] characters. Every loader's messages go through it.
pub(crate) fn one_line(message: &str) -> String {
    let invisible = |c: char| matches!(c, '\u{feff}' | '\u{200b}'..='\u{200f}' | '\u{2028}'..='\u{202e}' | '\u{2060}'..='\u{2064}');
    let mut s = String::new();
    for (i, c) in message.trim().chars().enumerate() {
        if i == MAX_MESSAGE_CHARS {
            s.push_str("...");
            break;
        }
        if c.is_control() {
            s.extend(c.escape_default());
        } else if invisible(c) {
            s.extend(c.escape_unicode());
        } else {
            s.push(c);
        }
    }
    s
}

/// A value that broke a rule: which field, and what was expected.
pub(super) struct Invalid {
    pub(super) path: Vec<Seg>,
    /// Byte offset inside the field's string value, for errors inside a map
    /// layer.
    pub(super) in_string: Option<usize>,
    pub(super) message: String,
}

/// The path of fields being checked, for error messages.
#[derive(Clone, Default)]
pub(super) struct At(pub(super) Vec<Seg>);

impl At {
    pub(super) fn key(&self, k: &str) -> At {
        let mut p = self.0.clone();
        p.push(Seg::Key(k.to_string()));
        At(p)
    }
    pub(super) fn index(&self, i: usize) -> At {
        let mut p = self.0.clone();
        p.push(Seg::Index(i));
        At(p)
    }
    pub(super) fn err<T>(&self, message: impl Into<String>) -> Result<T, Invalid> {
        Err(Invalid {
            path: self.0.clone(),
            in_string: None,
            message: message.into(),
        })
    }
}
