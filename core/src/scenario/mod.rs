//! Scenario files: the TOML format (serde), its validation, and the errors
//! that say where (file, line, column, field) and what was expected.
//!
//! Loading goes in two passes. serde reads the text into the `File*` types,
//! which mirror the format and reject unknown keys and wrong types; then
//! [`Scenario::from_file`] checks every value and builds the domain types.
//! A check that fails names the field by its path (`restricted[2].circle`),
//! and the path is looked up in the parsed document to give the line and
//! column.

use crate::model::airspace::{Area, AreaKind, Grid, Motion, Traffic, Weather};
use crate::model::geometry::{
    Rect, Shape, TOUCH_EPS, Vec2, polygon_area, polygon_self_intersects, v2,
};
use crate::model::moves::Neighborhood;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// The largest number of cells along either side of the grid.
pub const MAX_GRID_SIDE: u32 = 4096;
/// The most time slots a (cell, heading) may have.
pub const MAX_TIME_SLOTS: u32 = 64;

/// The paper's case 1, embedded so that `skyroute` runs from any folder.
pub const CASE1_TOML: &str = include_str!("../../../scenarios/case1.toml");

// ---------------------------------------------------------------------------
// The domain.

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub name: String,
    pub description: Option<String>,
    pub grid: Grid,
    pub aircraft: Aircraft,
    pub limits: Limits,
    pub cost: CostWeights,
    pub search: SearchSettings,
    /// Static areas. Cells marked `#` in the map layer are one area named
    /// `map` of kind restricted.
    pub restricted: Vec<Area>,
    /// Weather as forecast at t = 0. Cells marked `~` in the map layer are
    /// one static weather named `map`.
    pub weather: Vec<Weather>,
    pub traffic: Vec<Traffic>,
    /// Forecast updates, by time.
    pub updates: Vec<Update>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Aircraft {
    /// The start gate as given, nmi (the route starts at its cell's centre).
    pub start: Vec2,
    /// The end gate as given, nmi.
    pub goal: Vec2,
    pub speed_kt: f64,
    /// 0 = north, clockwise, in `[0, 360)`; limits the first turn.
    pub initial_heading_deg: Option<f64>,
}

/// The hard limits a route must obey.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest turn at any waypoint, degrees, `0..=180`.
    pub amax_deg: f64,
    /// Largest distance of any node from the reference route; `None` = no limit.
    pub dmax_nmi: Option<f64>,
    /// Smallest distance to any other aircraft at every instant, nmi.
    pub separation_nmi: f64,
}

/// The weights of the soft terms of the cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostWeights {
    /// nmi-equivalent per degree turned.
    pub turn_weight: f64,
    /// nmi-equivalent per nmi flown per nmi off the reference route.
    pub deviation_weight: f64,
}

/// How the search discretises the problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchSettings {
    pub neighborhood: Neighborhood,
    /// Width of a time slot, seconds (only where something moves).
    pub time_step_s: f64,
    /// Time slots per (cell, heading), only where something moves.
    pub time_slots: u32,
}

/// A forecast update, known from `at_s` on. Shapes and positions in it are
/// where things are at `at_s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Update {
    pub at_s: f64,
    /// Replaces the weather list (map `~` cells included), if given.
    pub weather: Option<Vec<Weather>>,
    /// Replaces the traffic list, if given.
    pub traffic: Option<Vec<Traffic>>,
}

impl Scenario {
    /// Whether the given point lies in a static area; the first one found.
    pub fn area_at(&self, p: Vec2) -> Option<&Area> {
        self.restricted
            .iter()
            .find(|a| a.shape.point_distance(p) <= TOUCH_EPS)
    }

    /// Default width of a time slot: the time to fly half a cell.
    pub fn default_time_step_s(cell_nmi: f64, speed_kt: f64) -> f64 {
        0.5 * cell_nmi / speed_kt * 3600.0
    }

    /// Opens any scenario file: TOML, or a Moving AI `.map` (see
    /// [`crate::movingai::load_map_with_gates`]). The error says where.
    pub fn open(path: &Path) -> Result<Scenario, String> {
        if path.extension().is_some_and(|x| x == "map") {
            crate::movingai::load_map_with_gates(path).map_err(|e| e.to_string())
        } else {
            Scenario::load(path).map_err(|e| e.to_string())
        }
    }

    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, LoadError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| LoadError {
            file: name.clone(),
            line: 0,
            column: 0,
            field: None,
            message: format!("cannot read the file: {e}"),
        })?;
        Scenario::from_bytes(&name, &bytes)
    }

    /// Validates scenario text; `file` names it in errors.
    pub fn from_bytes(file: &str, bytes: &[u8]) -> Result<Scenario, LoadError> {
        match std::str::from_utf8(bytes) {
            Ok(text) => Scenario::from_toml(file, text),
            Err(e) => {
                let good = &bytes[..e.valid_up_to()];
                // The prefix is valid UTF-8 by construction.
                let (line, column) = line_col(&String::from_utf8_lossy(good), good.len());
                Err(LoadError {
                    file: file.to_string(),
                    line,
                    column,
                    field: None,
                    message: format!(
                        "expected UTF-8 text, found the byte 0x{:02X}, which is not",
                        bytes[e.valid_up_to()]
                    ),
                })
            }
        }
    }

    /// Validates scenario text; `file` names it in errors.
    pub fn from_toml(file: &str, text: &str) -> Result<Scenario, LoadError> {
        let raw: FileScenario = toml::from_str(text).map_err(|e| serde_error(file, text, &e))?;
        Scenario::from_file(raw).map_err(|inv| invalid_error(file, text, inv))
    }

    /// The scenario as TOML that [`Scenario::from_toml`] reads back to an
    /// equal scenario.
    pub fn to_toml(&self) -> String {
        let f = FileScenario::from(self);
        let text = toml::to_string(&f).expect("a scenario always serialises");
        // Write shapes, points and update lists inline, as people write them.
        let mut doc: toml_edit::DocumentMut = text.parse().expect("toml writes valid TOML");
        for key in ["restricted", "weather", "traffic"] {
            if let Some(tables) = doc.get_mut(key).and_then(|i| i.as_array_of_tables_mut()) {
                tables.iter_mut().for_each(inline_subtables);
            }
        }
        if let Some(updates) = doc
            .get_mut("update")
            .and_then(|i| i.as_array_of_tables_mut())
        {
            for u in updates.iter_mut() {
                for key in ["weather", "traffic"] {
                    if let Some(item) = u.get_mut(key) {
                        let list = std::mem::take(item);
                        *item = match list.into_array_of_tables() {
                            Ok(a) => toml_edit::value(inline_array(a)),
                            Err(other) => other,
                        };
                    }
                }
            }
        }
        doc.to_string()
    }
}

// ---------------------------------------------------------------------------
// Errors.

/// A scenario that could not be loaded: where, and what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadError {
    pub file: String,
    /// 1-based; 0 when the error is not about a place in the text.
    pub line: usize,
    /// 1-based, in characters.
    pub column: usize,
    /// The field's path, such as `restricted[1].circle.radius_nmi`.
    pub field: Option<String>,
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.column)?;
        }
        if let Some(field) = &self.field {
            write!(f, ": field `{field}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for LoadError {}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Seg {
    Key(String),
    Index(usize),
}

/// A path as messages write it, `restricted[2].circle.radius_nmi`; a key
/// that is not a bare TOML key is quoted.
fn format_path(path: &[Seg]) -> String {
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
fn one_line(message: &str) -> String {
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

/// The error of the serde pass. The toml crate gives the span of the
/// offending key or value and says what was expected; the field is the path
/// at that place in the document.
fn serde_error(file: &str, text: &str, e: &toml::de::Error) -> LoadError {
    let span = e.span().unwrap_or(0..0);
    let (line, column) = line_col(text, span.start);
    let doc = text.parse::<toml_edit::Document<String>>().ok();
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
fn duplicate_key_path(text: &str, key_span: std::ops::Range<usize>) -> Option<Vec<Seg>> {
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
        let before = text[..line_start]
            .parse::<toml_edit::Document<String>>()
            .ok()?;
        path_at(before.as_table(), line_start).unwrap_or_default()
    };
    if written.contains(['"', '\'']) {
        path.push(Seg::Key(written.to_string()));
    } else {
        path.extend(written.split('.').map(|k| Seg::Key(k.trim().to_string())));
    }
    Some(path)
}

/// The error of the validation pass, placed at the field's value (at the
/// character, inside a map layer), or at the nearest enclosing key that is
/// written.
fn invalid_error(file: &str, text: &str, inv: Invalid) -> LoadError {
    let doc = text.parse::<toml_edit::Document<String>>().ok();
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
fn string_offset(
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

/// A value that broke a rule: which field, and what was expected.
struct Invalid {
    path: Vec<Seg>,
    /// Byte offset inside the field's string value, for errors inside a map
    /// layer.
    in_string: Option<usize>,
    message: String,
}

/// The path of fields being checked, for error messages.
#[derive(Clone, Default)]
struct At(Vec<Seg>);

impl At {
    fn key(&self, k: &str) -> At {
        let mut p = self.0.clone();
        p.push(Seg::Key(k.to_string()));
        At(p)
    }
    fn index(&self, i: usize) -> At {
        let mut p = self.0.clone();
        p.push(Seg::Index(i));
        At(p)
    }
    fn err<T>(&self, message: impl Into<String>) -> Result<T, Invalid> {
        Err(Invalid {
            path: self.0.clone(),
            in_string: None,
            message: message.into(),
        })
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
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
enum Node<'a> {
    Table(&'a toml_edit::Table),
    Tables(&'a toml_edit::ArrayOfTables),
    Value(&'a toml_edit::Value),
}

type Span = Option<std::ops::Range<usize>>;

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
fn span_of<'a>(root: &'a toml_edit::Table, path: &[Seg]) -> (Option<usize>, Option<Node<'a>>) {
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
fn path_at(root: &toml_edit::Table, offset: usize) -> Option<Vec<Seg>> {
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

// ---------------------------------------------------------------------------
// The file format.

type P2 = [f64; 2];

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileScenario {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    description: Option<String>,
    grid: FileGrid,
    aircraft: FileAircraft,
    limits: FileLimits,
    #[serde(default)]
    cost: FileCost,
    #[serde(default)]
    search: FileSearch,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    restricted: Vec<FileArea>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    weather: Vec<FileWeather>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    traffic: Vec<FileTraffic>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    update: Vec<FileUpdate>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileGrid {
    cols: u32,
    rows: u32,
    cell_nmi: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    map: Option<String>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileAircraft {
    start: P2,
    goal: P2,
    speed_kt: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    initial_heading_deg: Option<f64>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileLimits {
    amax_deg: f64,
    /// A number, or absent for no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    dmax_nmi: Option<f64>,
    #[serde(default = "default_separation")]
    separation_nmi: f64,
}

fn default_separation() -> f64 {
    5.0
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileCost {
    #[serde(default = "default_turn_weight")]
    turn_weight: f64,
    #[serde(default = "default_deviation_weight")]
    deviation_weight: f64,
}

fn default_turn_weight() -> f64 {
    0.01
}
fn default_deviation_weight() -> f64 {
    0.02
}

impl Default for FileCost {
    fn default() -> Self {
        FileCost {
            turn_weight: default_turn_weight(),
            deviation_weight: default_deviation_weight(),
        }
    }
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileSearch {
    #[serde(default = "default_neighborhood")]
    neighborhood: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    time_step_s: Option<f64>,
    #[serde(default = "default_time_slots")]
    time_slots: u32,
}

fn default_neighborhood() -> u32 {
    16
}
fn default_time_slots() -> u32 {
    8
}

impl Default for FileSearch {
    fn default() -> Self {
        FileSearch {
            neighborhood: default_neighborhood(),
            time_step_s: None,
            time_slots: default_time_slots(),
        }
    }
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileRect {
    min: P2,
    max: P2,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileCircle {
    center: P2,
    radius_nmi: f64,
}

/// The four ways to give a shape, as written out; exactly one is present.
#[derive(Default)]
struct FileShapeFields {
    rect: Option<FileRect>,
    circle: Option<FileCircle>,
    polygon: Option<Vec<P2>>,
    cells: Option<Vec<[u32; 2]>>,
}

// The shape fields are written out in each table that has a shape, rather
// than flattened from one struct: serde's `flatten` does not work with
// `deny_unknown_fields`, and unknown keys must be errors.
#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileArea {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(default = "default_kind")]
    kind: AreaKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rect: Option<FileRect>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    circle: Option<FileCircle>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    polygon: Option<Vec<P2>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cells: Option<Vec<[u32; 2]>>,
}

fn default_kind() -> AreaKind {
    AreaKind::Restricted
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileWeather {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rect: Option<FileRect>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    circle: Option<FileCircle>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    polygon: Option<Vec<P2>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cells: Option<Vec<[u32; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    velocity_kt: Option<P2>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    margin_nmi: Option<f64>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileTraffic {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    callsign: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    position: Option<P2>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    velocity_kt: Option<P2>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    track: Option<Vec<[f64; 3]>>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct FileUpdate {
    at_s: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    weather: Option<Vec<FileWeather>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    traffic: Option<Vec<FileTraffic>>,
}

// ---------------------------------------------------------------------------
// Validation.

fn finite(at: &At, x: f64) -> Result<f64, Invalid> {
    if x.is_finite() {
        Ok(x)
    } else {
        at.err(format!("expected a finite number, found {x}"))
    }
}

fn positive(at: &At, x: f64) -> Result<f64, Invalid> {
    finite(at, x)?;
    if x > 0.0 {
        Ok(x)
    } else {
        at.err(format!("expected a number greater than 0, found {x}"))
    }
}

fn non_negative(at: &At, x: f64) -> Result<f64, Invalid> {
    finite(at, x)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        at.err(format!("expected a number of at least 0, found {x}"))
    }
}

fn point(at: &At, p: P2) -> Result<Vec2, Invalid> {
    finite(&at.index(0), p[0])?;
    finite(&at.index(1), p[1])?;
    Ok(v2(p[0], p[1]))
}

struct ShapeIn<'a> {
    rect: &'a Option<FileRect>,
    circle: &'a Option<FileCircle>,
    polygon: &'a Option<Vec<P2>>,
    cells: &'a Option<Vec<[u32; 2]>>,
}

fn shape(at: &At, s: ShapeIn<'_>, grid: &Grid) -> Result<Shape, Invalid> {
    let given: Vec<&str> = [
        ("rect", s.rect.is_some()),
        ("circle", s.circle.is_some()),
        ("polygon", s.polygon.is_some()),
        ("cells", s.cells.is_some()),
    ]
    .into_iter()
    .filter_map(|(k, present)| present.then_some(k))
    .collect();
    match given[..] {
        [] => {
            return at.err("expected one shape (rect, circle, polygon or cells), found none");
        }
        [_] => {}
        [first, second, ..] => {
            return at.key(second).err(format!(
                "expected one shape (rect, circle, polygon or cells), found both {first} and {second}"
            ));
        }
    }
    if let Some(r) = s.rect {
        let at = at.key("rect");
        let min = point(&at.key("min"), r.min)?;
        let max = point(&at.key("max"), r.max)?;
        if !(max.x > min.x && max.y > min.y) {
            return at.key("max").err(format!(
                "expected max greater than min on both axes, found min [{}, {}] and max [{}, {}]",
                min.x, min.y, max.x, max.y
            ));
        }
        return Ok(Shape::Rect(Rect { min, max }));
    }
    if let Some(c) = s.circle {
        let at = at.key("circle");
        let center = point(&at.key("center"), c.center)?;
        let radius = positive(&at.key("radius_nmi"), c.radius_nmi)?;
        return Ok(Shape::Circle { center, radius });
    }
    if let Some(poly) = s.polygon {
        let at = at.key("polygon");
        if poly.len() < 3 {
            return at.err(format!(
                "expected a polygon of at least 3 points, found {}",
                poly.len()
            ));
        }
        let pts = poly
            .iter()
            .enumerate()
            .map(|(i, p)| point(&at.index(i), *p))
            .collect::<Result<Vec<_>, _>>()?;
        if polygon_area(&pts).abs() <= 1e-12 {
            return at
                .err("expected a polygon with an area, found one whose points are all on a line");
        }
        if polygon_self_intersects(&pts) {
            return at.err("expected a simple polygon, found one whose edges cross");
        }
        return Ok(Shape::Polygon(pts));
    }
    let cells = s.cells.as_ref().expect("one shape is given");
    let at = at.key("cells");
    if cells.is_empty() {
        return at.err("expected at least one [col, row] cell, found none");
    }
    for (i, c) in cells.iter().enumerate() {
        if c[0] >= grid.cols || c[1] >= grid.rows {
            return at.index(i).err(format!(
                "expected a cell [col, row] with col < {} and row < {}, found [{}, {}]",
                grid.cols, grid.rows, c[0], c[1]
            ));
        }
    }
    Ok(Shape::Cells {
        cells: cells.clone(),
        cell_nmi: grid.cell_nmi,
    })
}

/// Whether a shape has any point in the rectangle.
fn shape_meets_rect(s: &Shape, r: &Rect) -> bool {
    if !s.bbox().intersects(r) {
        return false;
    }
    let corners = [r.min, v2(r.max.x, r.min.y), r.max, v2(r.min.x, r.max.y)];
    let edge_touch = (0..4).any(|i| s.segment_distance(corners[i], corners[(i + 1) % 4]) <= 0.0);
    let inner_point = match s {
        Shape::Rect(x) => x.min,
        Shape::Circle { center, .. } => *center,
        Shape::Polygon(p) => p[0],
        Shape::Cells { .. } => return true, // validated to lie in the grid
    };
    edge_touch || r.contains(inner_point)
}

fn weather(
    at: &At,
    w: &FileWeather,
    grid: &Grid,
    epoch_s: f64,
    n: usize,
) -> Result<Weather, Invalid> {
    let shape = shape(
        at,
        ShapeIn {
            rect: &w.rect,
            circle: &w.circle,
            polygon: &w.polygon,
            cells: &w.cells,
        },
        grid,
    )?;
    let velocity_kt = match w.velocity_kt {
        Some(v) => point(&at.key("velocity_kt"), v)?,
        None => Vec2::zeros(),
    };
    let margin_nmi = match w.margin_nmi {
        Some(m) => non_negative(&at.key("margin_nmi"), m)?,
        None => 0.0,
    };
    if velocity_kt == Vec2::zeros() && !shape_meets_rect(&shape, &grid.bounds().grown(margin_nmi)) {
        return at.err(
            "expected weather that reaches the area, found a static shape entirely outside it",
        );
    }
    Ok(Weather {
        name: w
            .name
            .clone()
            .unwrap_or_else(|| format!("weather {}", n + 1)),
        shape,
        velocity_kt,
        margin_nmi,
        epoch_s,
    })
}

fn traffic(at: &At, t: &FileTraffic, epoch_s: f64, n: usize) -> Result<Traffic, Invalid> {
    let callsign = t
        .callsign
        .clone()
        .unwrap_or_else(|| format!("TFC{}", n + 1));
    let motion = match (&t.position, &t.track) {
        (Some(_), Some(_)) => {
            return at
                .key("track")
                .err("expected either position (with velocity_kt) or track, found both");
        }
        (None, None) => {
            return at.err("expected position (with velocity_kt) or track, found neither");
        }
        (Some(p), None) => Motion::Linear {
            position: point(&at.key("position"), *p)?,
            velocity_kt: match t.velocity_kt {
                Some(v) => point(&at.key("velocity_kt"), v)?,
                None => Vec2::zeros(),
            },
            epoch_s,
        },
        (None, Some(track)) => {
            if t.velocity_kt.is_some() {
                return at
                    .key("velocity_kt")
                    .err("expected no velocity_kt with a track (the track gives the motion)");
            }
            let at = at.key("track");
            if track.is_empty() {
                return at.err("expected at least one [x, y, t_s] point, found none");
            }
            let mut pts = Vec::with_capacity(track.len());
            for (i, p) in track.iter().enumerate() {
                let at = at.index(i);
                for (k, x) in p.iter().enumerate() {
                    finite(&at.index(k), *x)?;
                }
                if let Some(&(_, prev)) = pts.last()
                    && p[2] <= prev
                {
                    return at.index(2).err(format!(
                        "expected track times that increase, found {} after {}",
                        p[2], prev
                    ));
                }
                pts.push((v2(p[0], p[1]), p[2]));
            }
            Motion::Track(pts)
        }
    };
    Ok(Traffic { callsign, motion })
}

impl Scenario {
    fn from_file(f: FileScenario) -> Result<Scenario, Invalid> {
        let root = At::default();
        // Grid.
        let g = root.key("grid");
        for (k, v) in [("cols", f.grid.cols), ("rows", f.grid.rows)] {
            if !(1..=MAX_GRID_SIDE).contains(&v) {
                return g.key(k).err(format!(
                    "expected a whole number of cells from 1 to {MAX_GRID_SIDE}, found {v}"
                ));
            }
        }
        let grid = Grid {
            cols: f.grid.cols,
            rows: f.grid.rows,
            cell_nmi: positive(&g.key("cell_nmi"), f.grid.cell_nmi)?,
        };
        let mut restricted = Vec::new();
        let mut weather_list = Vec::new();
        if let Some(map) = &f.grid.map {
            let [hash, tilde] = parse_map(&g.key("map"), map, &grid)?;
            if !hash.is_empty() {
                restricted.push(Area {
                    name: "map".into(),
                    kind: AreaKind::Restricted,
                    shape: Shape::Cells {
                        cells: hash,
                        cell_nmi: grid.cell_nmi,
                    },
                });
            }
            if !tilde.is_empty() {
                weather_list.push(Weather {
                    name: "map".into(),
                    shape: Shape::Cells {
                        cells: tilde,
                        cell_nmi: grid.cell_nmi,
                    },
                    velocity_kt: Vec2::zeros(),
                    margin_nmi: 0.0,
                    epoch_s: 0.0,
                });
            }
        }
        // Aircraft.
        let a = root.key("aircraft");
        let start = point(&a.key("start"), f.aircraft.start)?;
        let goal = point(&a.key("goal"), f.aircraft.goal)?;
        for (k, p) in [("start", start), ("goal", goal)] {
            if grid.cell_at(p).is_none() {
                let b = grid.bounds();
                return a.key(k).err(format!(
                    "expected a gate inside the area [0, {}] x [0, {}] nmi, found [{}, {}]",
                    b.max.x, b.max.y, p.x, p.y
                ));
            }
        }
        let speed_kt = positive(&a.key("speed_kt"), f.aircraft.speed_kt)?;
        let initial_heading_deg = match f.aircraft.initial_heading_deg {
            Some(h) => Some(finite(&a.key("initial_heading_deg"), h)?.rem_euclid(360.0)),
            None => None,
        };
        // Limits, cost, search.
        let l = root.key("limits");
        let amax_deg = finite(&l.key("amax_deg"), f.limits.amax_deg)?;
        if !(0.0..=180.0).contains(&amax_deg) {
            return l.key("amax_deg").err(format!(
                "expected a turn limit from 0 to 180 degrees, found {amax_deg}"
            ));
        }
        let dmax_nmi = match f.limits.dmax_nmi {
            Some(d) => Some(non_negative(&l.key("dmax_nmi"), d)?),
            None => None,
        };
        let separation_nmi = non_negative(&l.key("separation_nmi"), f.limits.separation_nmi)?;
        let c = root.key("cost");
        let cost = CostWeights {
            turn_weight: non_negative(&c.key("turn_weight"), f.cost.turn_weight)?,
            deviation_weight: non_negative(&c.key("deviation_weight"), f.cost.deviation_weight)?,
        };
        let s = root.key("search");
        let neighborhood = Neighborhood::try_from(f.search.neighborhood)
            .or_else(|e| s.key("neighborhood").err(e))?;
        let time_step_s = match f.search.time_step_s {
            Some(t) => positive(&s.key("time_step_s"), t)?,
            None => Scenario::default_time_step_s(grid.cell_nmi, speed_kt),
        };
        if !(1..=MAX_TIME_SLOTS).contains(&f.search.time_slots) {
            return s.key("time_slots").err(format!(
                "expected from 1 to {MAX_TIME_SLOTS} time slots, found {}",
                f.search.time_slots
            ));
        }
        // Obstacles.
        let area_bounds = grid.bounds();
        for (i, r) in f.restricted.iter().enumerate() {
            let at = root.key("restricted").index(i);
            let shape = shape(
                &at,
                ShapeIn {
                    rect: &r.rect,
                    circle: &r.circle,
                    polygon: &r.polygon,
                    cells: &r.cells,
                },
                &grid,
            )?;
            if !shape_meets_rect(&shape, &area_bounds) {
                return at
                    .err("expected an area that overlaps the grid, found one entirely outside it");
            }
            restricted.push(Area {
                name: r.name.clone().unwrap_or_else(|| format!("area {}", i + 1)),
                kind: r.kind,
                shape,
            });
        }
        for (i, w) in f.weather.iter().enumerate() {
            weather_list.push(weather(&root.key("weather").index(i), w, &grid, 0.0, i)?);
        }
        let traffic_list = f
            .traffic
            .iter()
            .enumerate()
            .map(|(i, t)| traffic(&root.key("traffic").index(i), t, 0.0, i))
            .collect::<Result<Vec<_>, _>>()?;
        let mut updates = Vec::new();
        for (i, u) in f.update.iter().enumerate() {
            let at = root.key("update").index(i);
            let at_s = non_negative(&at.key("at_s"), u.at_s)?;
            let weather = match &u.weather {
                Some(ws) => Some(
                    ws.iter()
                        .enumerate()
                        .map(|(k, w)| weather(&at.key("weather").index(k), w, &grid, at_s, k))
                        .collect::<Result<Vec<_>, _>>()?,
                ),
                None => None,
            };
            let traffic = match &u.traffic {
                Some(ts) => Some(
                    ts.iter()
                        .enumerate()
                        .map(|(k, t)| traffic(&at.key("traffic").index(k), t, at_s, k))
                        .collect::<Result<Vec<_>, _>>()?,
                ),
                None => None,
            };
            updates.push(Update {
                at_s,
                weather,
                traffic,
            });
        }
        updates.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
        let scenario = Scenario {
            name: f.name,
            description: f.description,
            grid,
            aircraft: Aircraft {
                start,
                goal,
                speed_kt,
                initial_heading_deg,
            },
            limits: Limits {
                amax_deg,
                dmax_nmi,
                separation_nmi,
            },
            cost,
            search: SearchSettings {
                neighborhood,
                time_step_s,
                time_slots: f.search.time_slots,
            },
            restricted,
            weather: weather_list,
            traffic: traffic_list,
            updates,
        };
        // Gates in obstacles: the route starts and ends at the gates' cell
        // centres, so those are what must be clear.
        for (k, p) in [("start", start), ("goal", goal)] {
            let centre = grid.centre(grid.cell_at(p).expect("checked above"));
            if let Some(area) = scenario.area_at(centre) {
                return a.key(k).err(format!(
                    "expected a gate outside every area, found its cell centre [{}, {}] in {} area `{}`",
                    centre.x,
                    centre.y,
                    area.kind.as_str(),
                    area.name
                ));
            }
            if let Some(w) = scenario.weather.iter().find(|w| w.covers(centre, 0.0)) {
                return a.key(k).err(format!(
                    "expected a gate clear of weather at t = 0, found its cell centre [{}, {}] in weather `{}`",
                    centre.x, centre.y, w.name
                ));
            }
        }
        Ok(scenario)
    }
}

/// Reads the map layer: rows of `.`, `#` and `~`, northernmost first. Blank
/// lines are skipped and text after white space on a row is a comment.
/// Returns the `#` cells and the `~` cells, as `[col, row]`.
fn parse_map(at: &At, map: &str, grid: &Grid) -> Result<[Vec<[u32; 2]>; 2], Invalid> {
    // The rows: where each starts in the string, and its cells.
    let mut rows: Vec<(usize, &str)> = Vec::new();
    let mut offset = 0;
    for line in map.split_inclusive('\n') {
        let body = line.trim_start();
        if let Some(token) = body.split_whitespace().next() {
            rows.push((offset + line.len() - body.len(), token));
        }
        offset += line.len();
    }
    // Errors point at the character, `off` bytes into the string.
    let fail = |off: usize, message: String| {
        Err(Invalid {
            path: at.0.clone(),
            in_string: Some(off),
            message,
        })
    };
    let (want_rows, want_cols) = (grid.rows as usize, grid.cols as usize);
    if rows.len() != want_rows {
        // At the first row too many, or at the end of the map.
        let off = rows.get(want_rows).map_or(map.len(), |r| r.0);
        return fail(
            off,
            format!(
                "expected {want_rows} map rows (grid.rows), found {}",
                rows.len()
            ),
        );
    }
    let mut hash = Vec::new();
    let mut tilde = Vec::new();
    for (k, &(off, token)) in rows.iter().enumerate() {
        let row = (want_rows - 1 - k) as u32;
        let wrong_length = |at_byte: usize| {
            fail(
                off + at_byte,
                format!(
                    "expected {want_cols} cells in map row {} (grid.cols), found {}",
                    k + 1,
                    token.chars().count()
                ),
            )
        };
        let mut col = 0;
        for (i, ch) in token.char_indices() {
            if col == want_cols {
                return wrong_length(i);
            }
            match ch {
                '.' => {}
                '#' => hash.push([col as u32, row]),
                '~' => tilde.push([col as u32, row]),
                other => {
                    return fail(
                        off + i,
                        format!(
                            "expected `.` (free), `#` (restricted) or `~` (weather) in the map, found `{other}`"
                        ),
                    );
                }
            }
            col += 1;
        }
        if col < want_cols {
            return wrong_length(token.len());
        }
    }
    Ok([hash, tilde])
}

// ---------------------------------------------------------------------------
// Writing.

/// Turns the sub-tables of a table (`[restricted.circle]`) into inline ones.
fn inline_subtables(t: &mut toml_edit::Table) {
    let keys: Vec<String> = t
        .iter()
        .filter(|(_, v)| v.is_table())
        .map(|(k, _)| k.to_string())
        .collect();
    for k in keys {
        if let Some(item) = t.get_mut(&k) {
            let sub = std::mem::take(item);
            *item = match sub.into_table() {
                Ok(table) => toml_edit::value(table.into_inline_table()),
                Err(other) => other,
            };
        }
        if let Some(mut key) = t.key_mut(&k) {
            key.leaf_decor_mut().set_suffix(" ");
        }
    }
}

/// An array of tables as an inline array of inline tables, one per line.
fn inline_array(a: toml_edit::ArrayOfTables) -> toml_edit::Array {
    let mut arr = toml_edit::Array::new();
    for mut t in a.into_iter() {
        inline_subtables(&mut t);
        let mut it = t.into_inline_table();
        it.fmt();
        arr.push(it);
    }
    for v in arr.iter_mut() {
        v.decor_mut().set_prefix("\n  ");
    }
    arr.set_trailing("\n");
    arr.set_trailing_comma(true);
    arr
}

fn p2(v: Vec2) -> P2 {
    [v.x, v.y]
}

fn shape_fields(s: &Shape) -> FileShapeFields {
    let mut f = FileShapeFields::default();
    match s {
        Shape::Rect(r) => {
            f.rect = Some(FileRect {
                min: p2(r.min),
                max: p2(r.max),
            })
        }
        Shape::Circle { center, radius } => {
            f.circle = Some(FileCircle {
                center: p2(*center),
                radius_nmi: *radius,
            })
        }
        Shape::Polygon(pts) => f.polygon = Some(pts.iter().map(|p| p2(*p)).collect()),
        Shape::Cells { cells, .. } => f.cells = Some(cells.clone()),
    }
    f
}

fn file_weather(w: &Weather) -> FileWeather {
    let s = shape_fields(&w.shape);
    FileWeather {
        name: Some(w.name.clone()),
        rect: s.rect,
        circle: s.circle,
        polygon: s.polygon,
        cells: s.cells,
        velocity_kt: w.is_moving().then(|| p2(w.velocity_kt)),
        margin_nmi: (w.margin_nmi != 0.0).then_some(w.margin_nmi),
    }
}

fn file_traffic(t: &Traffic) -> FileTraffic {
    match &t.motion {
        Motion::Linear {
            position,
            velocity_kt,
            ..
        } => FileTraffic {
            callsign: Some(t.callsign.clone()),
            position: Some(p2(*position)),
            velocity_kt: Some(p2(*velocity_kt)),
            track: None,
        },
        Motion::Track(pts) => FileTraffic {
            callsign: Some(t.callsign.clone()),
            position: None,
            velocity_kt: None,
            track: Some(pts.iter().map(|(p, t)| [p.x, p.y, *t]).collect()),
        },
    }
}

impl From<&Scenario> for FileScenario {
    fn from(s: &Scenario) -> FileScenario {
        FileScenario {
            name: s.name.clone(),
            description: s.description.clone(),
            grid: FileGrid {
                cols: s.grid.cols,
                rows: s.grid.rows,
                cell_nmi: s.grid.cell_nmi,
                map: None,
            },
            aircraft: FileAircraft {
                start: p2(s.aircraft.start),
                goal: p2(s.aircraft.goal),
                speed_kt: s.aircraft.speed_kt,
                initial_heading_deg: s.aircraft.initial_heading_deg,
            },
            limits: FileLimits {
                amax_deg: s.limits.amax_deg,
                dmax_nmi: s.limits.dmax_nmi,
                separation_nmi: s.limits.separation_nmi,
            },
            cost: FileCost {
                turn_weight: s.cost.turn_weight,
                deviation_weight: s.cost.deviation_weight,
            },
            search: FileSearch {
                neighborhood: s.search.neighborhood.into(),
                time_step_s: Some(s.search.time_step_s),
                time_slots: s.search.time_slots,
            },
            restricted: s
                .restricted
                .iter()
                .map(|a| {
                    let f = shape_fields(&a.shape);
                    FileArea {
                        name: Some(a.name.clone()),
                        kind: a.kind,
                        rect: f.rect,
                        circle: f.circle,
                        polygon: f.polygon,
                        cells: f.cells,
                    }
                })
                .collect(),
            weather: s.weather.iter().map(file_weather).collect(),
            traffic: s.traffic.iter().map(file_traffic).collect(),
            update: s
                .updates
                .iter()
                .map(|u| FileUpdate {
                    at_s: u.at_s,
                    weather: u
                        .weather
                        .as_ref()
                        .map(|ws| ws.iter().map(file_weather).collect()),
                    traffic: u
                        .traffic
                        .as_ref()
                        .map(|ts| ts.iter().map(file_traffic).collect()),
                })
                .collect(),
        }
    }
}
