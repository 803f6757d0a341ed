//! The errors of loading a scenario: [`LoadError`], which says where (file,
//! line, column, field) and what was expected, and the field paths that
//! validation reports ([`At`], [`Invalid`]).

/// A scenario that could not be loaded: where, and what was expected.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{file}{}{}: {message}", place(*line, *column), field_part(field.as_deref()))]
pub struct LoadError {
    /// The file as it was named, or ``scenario `NAME` (built in code)``.
    pub file: String,
    /// 1-based; 0 when the error is not about a place in the text.
    pub line: usize,
    /// 1-based, in characters.
    pub column: usize,
    /// The field's path, such as `restricted[1].circle.radius_nmi`.
    pub field: Option<String>,
    /// What was expected, and what was found.
    pub message: String,
}

/// `:line:column`, or nothing when the error is not about a place in the text.
pub(super) fn place(line: usize, column: usize) -> String {
    if line > 0 {
        format!(":{line}:{column}")
    } else {
        String::new()
    }
}

/// `: field `path``, or nothing.
pub(super) fn field_part(field: Option<&str>) -> String {
    field.map_or(String::new(), |f| format!(": field `{f}`"))
}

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

/// A message on one line: control characters (of a quoted key, say) escaped.
pub(super) fn one_line(message: &str) -> String {
    let mut s = String::new();
    for c in message.trim().chars() {
        if c.is_control() {
            s.extend(c.escape_default());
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
