//! Where an error lies in the text: the line and column of a field's key or
//! value, found from its path in the parsed document (`toml_edit`), and the
//! field at a byte offset, for the errors of the serde pass.

use super::path::{Invalid, Seg, format_path, one_line};
use crate::error::LoadError;

/// The error of the serde pass. The toml crate gives the span of the
/// offending key or value and says what was expected; the field is the path
/// at that place in the document.
pub(super) fn serde_error(file: &str, text: &str, e: &toml::de::Error) -> LoadError {
    let span = e.span().unwrap_or(0..0);
    let (line, column) = line_col(text, span.start);
    let doc = document(text);
    let mut path = doc.as_ref().and_then(|d| path_at(d.as_table(), span.start));
    let mut message = one_line(e.message());
    if let Some(key) = e
        .message()
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'))
    {
        // The span is that of the table that lacks the key, empty for the
        // top level.
        let mut p = if span.is_empty() {
            Vec::new()
        } else {
            path.unwrap_or_default()
        };
        p.push(Seg::Key(key.to_string()));
        path = Some(p);
        message = format!("expected a value for `{key}`, found none (the field is required)");
    } else if e.message() == "duplicate key" {
        path = duplicate_key_path(text, span.clone());
        let key = text.get(span).unwrap_or_default();
        message = format!(
            "expected each key once in a table, found `{}` again",
            one_line(key)
        );
    }
    LoadError {
        file: file.to_string(),
        line,
        column,
        field: path.filter(|p| !p.is_empty()).map(|p| format_path(&p)),
        message,
    }
}

/// The path of a key (`key_span`) or table header that repeats one before
/// it. The document does not parse, but the text before the key's line
/// usually does, and its last table is the key's.
pub(super) fn duplicate_key_path(text: &str, key_span: std::ops::Range<usize>) -> Option<Vec<Seg>> {
    let line_start = text.get(..key_span.start)?.rfind('\n').map_or(0, |i| i + 1);
    let written = text.get(line_start..key_span.end)?.trim();
    let (header, written) = match written.strip_prefix('[') {
        Some(rest) => (true, rest.trim_start_matches('[')),
        None => (false, written),
    };
    // Only a plain (maybe dotted) key on its own line, not one inside an
    // inline table.
    let keyish = |c: char| c.is_alphanumeric() || " _-.\"'".contains(c);
    if written.is_empty() || !written.chars().all(keyish) {
        return None;
    }
    let mut path = if header {
        Vec::new()
    } else {
        let before = document(&text[..line_start])?;
        path_at(before.as_table(), line_start).unwrap_or_default()
    };
    if written.contains(['"', '\'']) {
        path.push(Seg::Key(written.to_string()));
    } else {
        path.extend(written.split('.').map(|k| Seg::Key(k.trim().to_string())));
    }
    Some(path)
}

/// The parsed document of a text, if it is TOML. toml_edit (0.25.21)
/// panics on some text that is not ("setting a key should set a prefix":
/// `a = {x,x,...}` with 162 keys and no `=`, then `[` at the end), so it
/// is given only text that the toml crate reads as TOML: on any other, it
/// gave an error (or that panic) anyway.
fn document(text: &str) -> Option<toml_edit::Document<String>> {
    toml::from_str::<toml::Table>(text).ok()?;
    text.parse().ok()
}

/// The error of the validation pass, placed at the field's value (at the
/// character, inside a map layer), or at the nearest enclosing key that is
/// written.
pub(super) fn invalid_error(file: &str, text: &str, inv: Invalid) -> LoadError {
    let doc = document(text);
    let offset = doc.as_ref().map_or(0, |d| {
        let (key, node) = span_of(d.as_table(), &inv.path);
        let value = node.and_then(|n| n.span());
        let inside = match (inv.in_string, node, &value) {
            (Some(off), Some(Node::Value(toml_edit::Value::String(s))), Some(span)) => {
                string_offset(text, span.clone(), s.value(), off)
            }
            _ => None,
        };
        inside.or(value.map(|v| v.start)).or(key).unwrap_or(0)
    });
    let (line, column) = line_col(text, offset);
    LoadError {
        file: file.to_string(),
        line,
        column,
        field: Some(format_path(&inv.path)),
        message: one_line(&inv.message),
    }
}

/// Where byte `off` of a string value lies in the text, if the string is
/// written without escapes (as a map layer is).
pub(super) fn string_offset(
    text: &str,
    span: std::ops::Range<usize>,
    value: &str,
    off: usize,
) -> Option<usize> {
    let raw = text.get(span.clone())?;
    let quotes = ["\"\"\"", "'''", "\"", "'"]
        .into_iter()
        .find(|q| raw.starts_with(q))?;
    let mut start = quotes.len();
    if quotes.len() == 3 {
        // TOML drops a newline right after the opening quotes.
        let rest = &raw[start..];
        start += if rest.starts_with("\r\n") {
            2
        } else {
            usize::from(rest.starts_with('\n'))
        };
    }
    (raw.get(start..start + value.len()) == Some(value))
        .then_some(span.start + start + off.min(value.len()))
}

pub(super) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..text.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// A place in the parsed document: a table (top level or `[header]`), an
/// array of tables, or a value (inline tables and arrays included).
#[derive(Clone, Copy)]
pub(super) enum Node<'a> {
    Table(&'a toml_edit::Table),
    Tables(&'a toml_edit::ArrayOfTables),
    Value(&'a toml_edit::Value),
}

pub(super) type Span = Option<std::ops::Range<usize>>;

impl<'a> Node<'a> {
    fn of_item(item: &'a toml_edit::Item) -> Option<Node<'a>> {
        match item {
            toml_edit::Item::Table(t) => Some(Node::Table(t)),
            toml_edit::Item::ArrayOfTables(a) => Some(Node::Tables(a)),
            toml_edit::Item::Value(v) => Some(Node::Value(v)),
            toml_edit::Item::None => None,
        }
    }

    fn span(self) -> Span {
        match self {
            Node::Table(t) => t.span(),
            Node::Tables(a) => a.span(),
            Node::Value(v) => v.span(),
        }
    }

    /// Whether this node's text may lie outside its own span (a table's
    /// span is its header; its keys follow it).
    fn is_block(self) -> bool {
        matches!(self, Node::Table(_) | Node::Tables(_))
    }

    /// Whether this is a table with a `[header]` that starts before `offset`.
    fn header_before(self, offset: usize) -> bool {
        match self {
            Node::Table(t) => !t.is_dotted() && t.span().is_some_and(|s| s.start <= offset),
            _ => false,
        }
    }

    /// The children: their path segment, the span of their key (if keyed)
    /// and the child itself.
    fn children(self) -> Vec<(Seg, Span, Node<'a>)> {
        use toml_edit::Value;
        match self {
            Node::Table(t) => t
                .iter()
                .filter_map(|(k, item)| {
                    let key_span = t.key(k).and_then(|key| key.span());
                    Node::of_item(item).map(|n| (Seg::Key(k.to_string()), key_span, n))
                })
                .collect(),
            Node::Tables(a) => a
                .iter()
                .enumerate()
                .map(|(i, t)| (Seg::Index(i), t.span(), Node::Table(t)))
                .collect(),
            Node::Value(Value::InlineTable(t)) => t
                .iter()
                .map(|(k, v)| {
                    let key_span = t.key(k).and_then(|key| key.span());
                    (Seg::Key(k.to_string()), key_span, Node::Value(v))
                })
                .collect(),
            Node::Value(Value::Array(a)) => a
                .iter()
                .enumerate()
                .map(|(i, v)| (Seg::Index(i), v.span(), Node::Value(v)))
                .collect(),
            Node::Value(_) => Vec::new(),
        }
    }
}

/// The field at `path` in the document, if written, and the start of its
/// key (or of the nearest enclosing key that is written).
pub(super) fn span_of<'a>(
    root: &'a toml_edit::Table,
    path: &[Seg],
) -> (Option<usize>, Option<Node<'a>>) {
    let mut node = Node::Table(root);
    let mut key_start = None;
    for seg in path {
        let Some((_, key_span, child)) = node.children().into_iter().find(|c| &c.0 == seg) else {
            return (key_start, None);
        };
        key_start = key_span.map(|s| s.start).or(key_start);
        node = child;
    }
    (key_start, Some(node))
}

/// The path of the deepest field whose text holds the byte `offset`, or of
/// the last table that starts before it.
pub(super) fn path_at(root: &toml_edit::Table, offset: usize) -> Option<Vec<Seg>> {
    fn holds(span: &Span, offset: usize) -> bool {
        span.as_ref()
            .is_some_and(|s| s.start <= offset && offset < s.end.max(s.start + 1))
    }
    fn walk(
        node: Node<'_>,
        offset: usize,
        path: &mut Vec<Seg>,
        last: &mut Option<Vec<Seg>>,
    ) -> bool {
        for (seg, key_span, child) in node.children() {
            path.push(seg);
            if child.header_before(offset) {
                *last = Some(path.clone());
            }
            if holds(&key_span, offset) || holds(&child.span(), offset) {
                walk(child, offset, path, last);
                return true;
            }
            if child.is_block() && walk(child, offset, path, last) {
                return true;
            }
            path.pop();
        }
        false
    }
    let mut path = Vec::new();
    let mut last = None;
    if walk(Node::Table(root), offset, &mut path, &mut last) {
        return Some(path);
    }
    last
}
