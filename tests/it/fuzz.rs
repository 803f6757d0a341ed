//! Fuzzing, as property tests over bytes (cargo-fuzz's libFuzzer needs a
//! nightly toolchain; proptest runs in the default suite): the TOML
//! scenario loader, the Moving AI `.map` and `.map.scen` loaders, opening
//! files of both formats, and the keys and terminal bytes the UI reads.
//!
//! # Inputs
//! Each loader gets three kinds of input, so that the fuzzing reaches past
//! the first line of the parsers:
//! - raw bytes, and printable ASCII;
//! - token soup: the format's keys, punctuation and extreme numbers
//!   ([`NUMBERS`]: `1e308`, `-0`, `nan`, `inf`, integers past every width)
//!   strung together at random;
//! - mutations of real inputs ([`Edit`]): the shipped scenarios
//!   (`scenarios/*.toml`), the small vendored Moving AI files (arena,
//!   rmtst01) and the seeds of `tests/data/fuzz/` (every part of the TOML
//!   format in one file, a tiny map and its queries), with runs of bytes
//!   inserted, deleted or overwritten, lines repeated (duplicate keys),
//!   dropped or spliced from another seed, numbers replaced by extreme
//!   values, and very long runs of one token.
//!
//! The UI gets key sequences sent to an [`App`] as the event loop sends
//! them (with the ticks of animation and playback, the scenario file
//! rewritten with a mutation before `L` reads it again, `w` saving into a
//! temporary folder), with frames drawn at sizes from 0 x 0 and 1 x 1 to
//! 300 x 100 and beyond; and raw terminal bytes, at random times, through
//! the key decoder into an app.
//!
//! # What must hold
//! Nothing panics. An error has a message with no control character,
//! names the file it is about, and when it claims a line (and a column)
//! they are within that file's text. A scenario that loads writes out as
//! TOML that reads back equal, gets its rules, and when its state space is
//! small ([`MAX_CELLS`], [`MAX_STATES`]: planning is bounded so that a
//! case stays short) plans without error, a route found running from the
//! start to the goal at a finite cost. In the UI: `q` and Ctrl-C quit in
//! every mode, the cursor stays on the grid, every frame draws its rows
//! (and something in them), and every Ctrl-C byte sent comes out of the
//! decoder as a Ctrl-C key, so that the app quits.
//!
//! # Tiers
//! 48 to 384 inputs per target by default (about 1,400, a few seconds in
//! all), 768 to 8,192 in the full tier (about 28,000, well under a minute
//! on two cores); `PROPTEST_CASES=n` for a longer hunt. With `--nocapture`
//! each target prints how many inputs it ran, how long it took, how far
//! they got (loaded, planned; keys bound, frames drawn) and its slowest
//! input.

use crate::support::{TempDir, movingai_data, proptest_config};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{TestCaseError, TestRunner};
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::layout::Rect;
use skyroute::ui::app::App;
use skyroute::ui::input::Decoder;
use skyroute::ui::keymap::{BINDINGS, Key, lookup};
use skyroute::ui::render::{buffer_text, render};
use skyroute::ui::theme::{ColorMode, Look};
use skyroute::ui::{Action, MAX_TICK, dispatch, render_frame};
use skyroute_core::movingai::{parse_map, parse_scen};
use skyroute_core::{Error, PlanOutcome, Rules, Scenario, Search, SearchOptions, plan};
use std::cell::{Cell, RefCell};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The largest grid whose rules are compiled, in cells.
const MAX_CELLS: usize = 1 << 16;
/// The largest state space planned, in states.
const MAX_STATES: usize = 1 << 18;

// ---------------------------------------------------------------------
// The runner.

/// Runs a fuzz target: `cases` (default and full tier) inputs from
/// `strategy` through `test`, failing with the smallest failing input
/// proptest finds, and printing (seen with `--nocapture`) how many inputs
/// ran, for how long, and the slowest.
fn fuzz<S>(name: &str, cases: (u32, u32), strategy: S, test: impl Fn(&S::Value) -> TestCaseResult)
where
    S: Strategy,
    S::Value: fmt::Debug,
{
    // No file of failing seeds: a seed names an input only for the
    // strategies of the day; what the fuzzing found is pinned by the
    // tests at the end of this file instead.
    let mut config = proptest_config(cases.0, cases.1);
    config.failure_persistence = None;
    let mut runner = TestRunner::new(config);
    let inputs = Cell::new(0u64);
    let slowest = RefCell::new((Duration::ZERO, String::new()));
    let t0 = Instant::now();
    let result = runner.run(&strategy, |v| {
        inputs.set(inputs.get() + 1);
        let t = Instant::now();
        let r = test(&v);
        let dt = t.elapsed();
        if dt > slowest.borrow().0 {
            let mut shown = format!("{v:?}");
            if shown.len() > 300 {
                shown.truncate(shown.floor_char_boundary(300));
                shown.push_str("...");
            }
            *slowest.borrow_mut() = (dt, shown);
        }
        r
    });
    let (dt, shown) = slowest.into_inner();
    let reached = REACHED.with_borrow_mut(std::mem::take);
    let reached: Vec<String> = reached.iter().map(|(k, n)| format!("{n} {k}")).collect();
    eprintln!(
        "fuzz {name}: {} inputs in {:.1} s ({}); the slowest, {:.1} ms: {shown}",
        inputs.get(),
        t0.elapsed().as_secs_f64(),
        reached.join(", "),
        dt.as_secs_f64() * 1e3,
    );
    if let Err(e) = result {
        panic!("fuzz {name}: {e}");
    }
}

type TestCaseResult = Result<(), TestCaseError>;

thread_local! {
    /// How far the inputs of the target running on this thread got (how
    /// many loaded, planned, ...), for its summary.
    static REACHED: RefCell<std::collections::BTreeMap<&'static str, u64>> = RefCell::default();
}

/// Counts an input that got this far.
fn reached(what: &'static str) {
    REACHED.with_borrow_mut(|r| *r.entry(what).or_default() += 1);
}

fn fail(message: impl Into<String>) -> TestCaseError {
    TestCaseError::fail(message.into())
}

/// Bytes, shown as a byte string (so that a failing input can be pasted
/// into a test).
#[derive(Clone, PartialEq)]
struct Bytes(Vec<u8>);

impl fmt::Debug for Bytes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "b\"{}\"", self.0.escape_ascii())
    }
}

// ---------------------------------------------------------------------
// The seeds.

/// What kind of text a seed is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Toml,
    Map,
    Scen,
}

/// A real input: its file name and bytes.
struct Seed {
    name: String,
    bytes: Vec<u8>,
}

fn read_seed(path: &Path) -> Seed {
    Seed {
        name: path.file_name().unwrap().to_string_lossy().into_owned(),
        bytes: std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    }
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The seeds of a kind, read once.
fn seeds(kind: Kind) -> &'static [Seed] {
    static SEEDS: OnceLock<[Vec<Seed>; 3]> = OnceLock::new();
    let all = SEEDS.get_or_init(|| {
        let mut toml: Vec<Seed> = std::fs::read_dir(repo("scenarios"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| read_seed(&p))
            .collect();
        toml.sort_by(|a, b| a.name.cmp(&b.name));
        toml.push(read_seed(&repo("tests/data/fuzz/kitchen.toml")));
        let ma = movingai_data();
        let fz = repo("tests/data/fuzz");
        let maps = ["tiny.map", "arena.map", "rmtst01.map"];
        let dirs = [&fz, &ma, &ma];
        let map = maps
            .iter()
            .zip(dirs)
            .map(|(m, d)| read_seed(&d.join(m)))
            .collect();
        let scen = maps
            .iter()
            .zip(dirs)
            .map(|(m, d)| read_seed(&d.join(format!("{m}.scen"))))
            .collect();
        [toml, map, scen]
    });
    match kind {
        Kind::Toml => &all[0],
        Kind::Map => &all[1],
        Kind::Scen => &all[2],
    }
}

// ---------------------------------------------------------------------
// Mutations.

/// Tokens of the TOML format, to insert and to string together.
#[rustfmt::skip]
const TOML_TOKENS: &[&str] = &[
    "[", "]", "[[", "]]", "{", "}", "=", " = ", ",", "\"", "'", "\"\"\"", "'''", "#", "\n", "\r\n",
    "\r", " ", "\t", ".", "-", "+", "_", "e", ":", "\\", "\\u0000", "\\U0010FFFF", "\u{feff}",
    "\0", "\x1b", "é", "✈", "\u{202e}", "grid", "cols", "rows", "cell_nmi", "map", "aircraft",
    "start", "goal", "speed_kt", "initial_heading_deg", "limits", "amax_deg", "dmax_nmi",
    "separation_nmi", "cost", "turn_weight", "deviation_weight", "search", "neighborhood",
    "time_step_s", "time_slots", "restricted", "weather", "traffic", "update", "name",
    "description", "kind", "prohibited", "danger", "rect", "min", "max", "circle", "center",
    "radius_nmi", "polygon", "cells", "velocity_kt", "margin_nmi", "callsign", "position", "track",
    "at_s", "true", "false", "1979-05-27T07:32:00Z", "[grid]\n", "[[restricted]]\n",
    "[[weather]]\n", "[[traffic]]\n", "[[update]]\n", "[1.0, 2.0]", "[[0, 0]]", "[]", "{}", "#.~",
];

/// Tokens of the Moving AI formats.
#[rustfmt::skip]
const MOVINGAI_TOKENS: &[&str] = &[
    "type", "octile", "height", "width", "map", "version", ".", "@", "G", "T", "O", "S", "W", "#",
    "\n", "\r\n", "\r", " ", "\t", "\0", "\x1b", "\u{feff}", "é", "tiny.map", "arena.map",
    "type octile\n", "height 4\n", "width 6\n", "map\n", "version 1\n", "......\n", "@@@@@@\n",
];

/// Numbers, extreme and malformed, for the numbers of a seed.
#[rustfmt::skip]
const NUMBERS: &[&str] = &[
    "0", "1", "-1", "2", "3", "8", "16", "32", "64", "65", "4096", "4097", "0.0", "-0", "-0.0",
    "+0.0", "0.5", "1e-3", "9.99e-4", "1e3", "2000", "2000.0001", "1e6", "1000001", "1e20",
    "1e155", "1e308", "-1e308", "1.7976931348623157e308", "5e-324", "1e-308", "nan", "+nan",
    "-nan", "inf", "+inf", "-inf", "4294967295", "4294967296", "-2147483649",
    "9223372036854775807", "9223372036854775808", "18446744073709551615", "18446744073709551616",
    "340282366920938463463374607431768211456", "1_000", "0x10", "0o17", "0b101", "1.", ".5", "1e",
    "1e+", "00", "007", "360", "359.99999999999994", "180", "180.00000000000003", "21600",
    "21600.000000000004", "1e-9", "0.1", "-5", "99999999999999999999999999999",
];

/// One edit of a seed; positions are fractions of the length
/// ([`Index`]), so that proptest can shrink them.
#[derive(Clone, Debug)]
enum Edit {
    /// Inserts bytes at a place.
    Insert(Index, Vec<u8>),
    /// Inserts a token of the format at a place.
    Token(Index, &'static str),
    /// Overwrites the bytes at a place.
    Overwrite(Index, Vec<u8>),
    /// Overwrites one byte, not a line end, with a byte of the format
    /// (a map cell, a digit): the shape of the text stays.
    Byte(Index, u8),
    /// Deletes a run of bytes.
    Delete(Index, usize),
    /// Replaces one of the numbers with another.
    Number(Index, &'static str),
    /// Copies a line before another (a key written twice, a row more).
    DupLine(Index, Index),
    /// Removes a line.
    DropLine(Index),
    /// Copies a line of another seed of the same kind before a line.
    Splice(Index, Index, Index),
    /// Inserts a token repeated many times (a very long line or file).
    Repeat(Index, &'static str, usize),
    /// Cuts the text at a place.
    Truncate(Index),
}

fn edit(tokens: &'static [&'static str]) -> impl Strategy<Value = Edit> {
    let bytes = || prop::collection::vec(any::<u8>(), 1..8);
    // The bytes of both formats that keep a text's shape.
    const SAME_SHAPE: &[u8] = b".@TGOSW#~0123456789-+e_ \t";
    prop_oneof![
        3 => (any::<Index>(), prop::sample::select(SAME_SHAPE)).prop_map(|(i, c)| Edit::Byte(i, c)),
        2 => (any::<Index>(), bytes()).prop_map(|(i, b)| Edit::Insert(i, b)),
        3 => (any::<Index>(), prop::sample::select(tokens)).prop_map(|(i, t)| Edit::Token(i, t)),
        2 => (any::<Index>(), bytes()).prop_map(|(i, b)| Edit::Overwrite(i, b)),
        2 => (any::<Index>(), 1usize..40).prop_map(|(i, n)| Edit::Delete(i, n)),
        6 => (any::<Index>(), prop::sample::select(NUMBERS)).prop_map(|(i, n)| Edit::Number(i, n)),
        2 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Edit::DupLine(a, b)),
        2 => any::<Index>().prop_map(Edit::DropLine),
        1 => (any::<Index>(), any::<Index>(), any::<Index>())
            .prop_map(|(s, l, t)| Edit::Splice(s, l, t)),
        1 => (
            any::<Index>(),
            prop::sample::select(tokens),
            prop_oneof![1usize..64, 64usize..20_000]
        )
            .prop_map(|(i, t, n)| Edit::Repeat(i, t, n)),
        1 => any::<Index>().prop_map(Edit::Truncate),
    ]
}

/// A place in `0..=len`.
fn at(i: &Index, len: usize) -> usize {
    i.index(len + 1)
}

/// The byte ranges of the lines of a text, each with its `\n`.
fn line_ranges(b: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push(start..i + 1);
            start = i + 1;
        }
    }
    if start < b.len() {
        out.push(start..b.len());
    }
    out
}

/// The byte ranges of the numbers of a text: a digit not inside a word,
/// with a sign before it, and the letters, digits, dots, signs and
/// underscores after it.
fn number_ranges(b: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.';
        if b[i].is_ascii_digit() && (i == 0 || !word(b[i - 1])) {
            let start = if i > 0 && (b[i - 1] == b'-' || b[i - 1] == b'+') {
                i - 1
            } else {
                i
            };
            let mut end = i;
            while end < b.len() && (word(b[end]) || b"+-".contains(&b[end])) {
                end += 1;
            }
            out.push(start..end);
            i = end;
        } else {
            i += 1;
        }
    }
    out
}

/// Applies edits, in order, to a seed of a kind.
fn mutate(kind: Kind, seed: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for e in edits {
        match e {
            Edit::Insert(i, bytes) => {
                let p = at(i, b.len());
                b.splice(p..p, bytes.iter().copied());
            }
            Edit::Token(i, t) => {
                let p = at(i, b.len());
                b.splice(p..p, t.bytes());
            }
            Edit::Overwrite(i, bytes) => {
                let p = at(i, b.len());
                let end = (p + bytes.len()).min(b.len());
                b.splice(p..end, bytes.iter().copied());
            }
            Edit::Byte(i, c) => {
                let spots: Vec<usize> = (0..b.len()).filter(|&k| b[k] != b'\n').collect();
                if !spots.is_empty() {
                    b[spots[i.index(spots.len())]] = *c;
                }
            }
            Edit::Delete(i, n) => {
                let p = at(i, b.len());
                b.drain(p..(p + n).min(b.len()));
            }
            Edit::Number(i, n) => {
                let nums = number_ranges(&b);
                if !nums.is_empty() {
                    let r = nums[i.index(nums.len())].clone();
                    b.splice(r, n.bytes());
                }
            }
            Edit::DupLine(from, to) => {
                let lines = line_ranges(&b);
                if !lines.is_empty() {
                    let mut line = b[lines[from.index(lines.len())].clone()].to_vec();
                    if line.last() != Some(&b'\n') {
                        line.push(b'\n');
                    }
                    let p = lines[to.index(lines.len())].start;
                    b.splice(p..p, line);
                }
            }
            Edit::DropLine(i) => {
                let lines = line_ranges(&b);
                if !lines.is_empty() {
                    b.drain(lines[i.index(lines.len())].clone());
                }
            }
            Edit::Splice(s, l, to) => {
                let all = seeds(kind);
                let other = &all[s.index(all.len())].bytes;
                let theirs = line_ranges(other);
                if !theirs.is_empty() {
                    let line = &other[theirs[l.index(theirs.len())].clone()];
                    let ours = line_ranges(&b);
                    let p = ours
                        .get(to.index(ours.len() + 1))
                        .map_or(b.len(), |r| r.start);
                    b.splice(p..p, line.iter().copied());
                }
            }
            Edit::Repeat(i, t, n) => {
                let p = at(i, b.len());
                b.splice(p..p, t.repeat(*n).into_bytes());
            }
            Edit::Truncate(i) => {
                let p = at(i, b.len());
                b.truncate(p);
            }
        }
    }
    b
}

/// A few edits: mostly one (more than one at a time reach the checks
/// behind the first error less often, but find what one edit cannot).
fn edits(tokens: &'static [&'static str]) -> impl Strategy<Value = Vec<Edit>> {
    prop_oneof![
        4 => prop::collection::vec(edit(tokens), 1..2),
        2 => prop::collection::vec(edit(tokens), 2..4),
        1 => prop::collection::vec(edit(tokens), 4..10),
    ]
}

/// A seed of a kind, edited.
fn mutation(kind: Kind, tokens: &'static [&'static str]) -> impl Strategy<Value = Bytes> {
    (any::<Index>(), edits(tokens)).prop_map(move |(s, edits)| {
        let all = seeds(kind);
        Bytes(mutate(kind, &all[s.index(all.len())].bytes, &edits))
    })
}

/// Raw bytes, printable ASCII, or token soup.
fn noise(tokens: &'static [&'static str]) -> impl Strategy<Value = Bytes> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..256),
        prop::collection::vec(0x20u8..0x7f, 0..256),
        prop::collection::vec(
            prop_oneof![
                3 => prop::sample::select(tokens),
                1 => prop::sample::select(NUMBERS),
            ],
            0..64
        )
        .prop_map(|t| t.concat().into_bytes()),
    ]
    .prop_map(Bytes)
}

/// The text of bytes for the loaders that take text: invalid UTF-8
/// replaced.
fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

// ---------------------------------------------------------------------
// What must hold.

/// That an error of a loader says what the module docs ask: a message with
/// no control character, the name of a file it read (`texts`: each file's
/// name and bytes), and a line (and column) within that file.
fn error_holds(e: &Error, texts: &[(&str, &[u8])]) -> TestCaseResult {
    let shown = e.to_string();
    let (file, line, column, field, message) = match e {
        Error::Scenario(le) => (&le.file, le.line, Some(le.column), &le.field, &le.message),
        Error::MovingAi(fe) => (&fe.file, fe.line, None, &fe.field, &fe.message),
        other => return Err(fail(format!("an error of another kind: {other:?}"))),
    };
    if message.trim().is_empty() {
        return Err(fail(format!("an error with no message: {e:?}")));
    }
    if field.as_ref().is_some_and(|f| f.is_empty()) {
        return Err(fail(format!("an error with an empty field: {e:?}")));
    }
    if let Some(c) = shown.chars().find(|c| c.is_control()) {
        return Err(fail(format!(
            "the message holds the control character {:?}: {shown:?}",
            c
        )));
    }
    let Some((_, bytes)) = texts.iter().find(|(n, _)| n == file) else {
        return Err(fail(format!("the error names another file: {e:?}")));
    };
    if !shown.starts_with(file.as_str()) {
        return Err(fail(format!(
            "the message does not start with the file: {shown}"
        )));
    }
    if line == 0 {
        return Ok(());
    }
    // Lines end at `\n`; a text of n of them has n + 1 lines (the last
    // perhaps empty: the end of the file).
    let text = text(bytes);
    let lines: Vec<&str> = text.split('\n').collect();
    let Some(l) = lines.get(line - 1) else {
        return Err(fail(format!(
            "line {line}, of a text of {} lines: {shown}",
            lines.len()
        )));
    };
    if let Some(column) = column {
        let width = l.chars().count();
        if column == 0 || column > width + 1 {
            return Err(fail(format!(
                "column {column} of line {line}, of {width} characters: {shown}"
            )));
        }
    }
    Ok(())
}

/// That a scenario that loaded writes out and reads back equal, gets its
/// rules, and (when small) plans.
fn scenario_holds(s: &Scenario) -> TestCaseResult {
    reached("loaded");
    let written = s.to_toml();
    match Scenario::from_toml("written", &written) {
        Ok(back) if back == *s => {}
        Ok(back) => {
            return Err(fail(format!(
                "written out and read back, the scenario differs:\n{written}\n{s:?}\n{back:?}"
            )));
        }
        Err(e) => {
            return Err(fail(format!(
                "written out, the scenario does not read back: {e}\n{written}"
            )));
        }
    }
    if s.grid.cell_count() > MAX_CELLS {
        return Ok(());
    }
    let rules = Rules::for_scenario(s)
        .map_err(|e| fail(format!("a scenario that loaded gets no rules: {e}")))?;
    match Search::states_needed(&rules) {
        Ok((states, ..)) if states <= MAX_STATES => {}
        Ok(_) => return Ok(()),
        Err(e) => {
            return if e.to_string().trim().is_empty() {
                Err(fail("an error with no message"))
            } else {
                Ok(())
            };
        }
    }
    let p = plan(&rules, SearchOptions::default())
        .map_err(|e| fail(format!("a small scenario does not plan: {e}")))?;
    reached(if p.found() {
        "routes found"
    } else {
        "planned, no route"
    });
    if let PlanOutcome::Found(f) = &p.outcome {
        let cells = &f.route.cells;
        if cells.first() != Some(&rules.start) || cells.last() != Some(&rules.goal) {
            return Err(fail(format!(
                "a route from {:?} to {:?}, for {} to {}",
                cells.first(),
                cells.last(),
                rules.start,
                rules.goal
            )));
        }
        if !f.terms.total.is_finite() {
            return Err(fail(format!(
                "a route found at a cost of {}",
                f.terms.total
            )));
        }
    }
    Ok(())
}

fn scenario_from_bytes(b: &Bytes) -> TestCaseResult {
    let name = "fuzz.toml";
    match Scenario::from_bytes(name, &b.0) {
        Ok(s) => scenario_holds(&s),
        Err(e) => error_holds(&e, &[(name, &b.0)]),
    }
}

fn map_from_text(b: &Bytes) -> TestCaseResult {
    let name = "fuzz.map";
    let t = text(&b.0);
    match parse_map(name, &t) {
        Ok(s) => scenario_holds(&s),
        Err(e) => error_holds(&e, &[(name, t.as_bytes())]),
    }
}

fn scen_from_text(b: &Bytes) -> TestCaseResult {
    let name = "fuzz.map.scen";
    let t = text(&b.0);
    match parse_scen(name, &t) {
        Ok(queries) => {
            reached("loaded");
            let lines = t.split('\n').count();
            for q in &queries {
                if q.line == 0 || q.line > lines || q.width == 0 || q.height == 0 {
                    return Err(fail(format!("a query out of place: {q:?}")));
                }
                if q.start_x >= q.width
                    || q.goal_x >= q.width
                    || q.start_y >= q.height
                    || q.goal_y >= q.height
                    || !(q.optimal.is_finite() && q.optimal >= 0.0)
                {
                    return Err(fail(format!("a query out of its map: {q:?}")));
                }
            }
            Ok(())
        }
        Err(e) => error_holds(&e, &[(name, t.as_bytes())]),
    }
}

// ---------------------------------------------------------------------
// The loaders.

#[test]
fn scenario_loader_on_noise() {
    fuzz(
        "scenario loader, noise",
        (192, 4096),
        noise(TOML_TOKENS),
        scenario_from_bytes,
    );
}

#[test]
fn scenario_loader_on_mutated_scenarios() {
    fuzz(
        "scenario loader, mutations",
        (384, 8192),
        mutation(Kind::Toml, TOML_TOKENS),
        scenario_from_bytes,
    );
}

#[test]
fn map_loader_on_noise_and_mutated_maps() {
    fuzz(
        "map loader",
        (256, 6144),
        prop_oneof![
            1 => noise(MOVINGAI_TOKENS),
            3 => mutation(Kind::Map, MOVINGAI_TOKENS),
        ],
        map_from_text,
    );
}

#[test]
fn scen_loader_on_noise_and_mutated_queries() {
    fuzz(
        "scen loader",
        (256, 4096),
        prop_oneof![
            1 => noise(MOVINGAI_TOKENS),
            3 => mutation(Kind::Scen, MOVINGAI_TOKENS),
        ],
        scen_from_text,
    );
}

/// A file to open: its name, its bytes, and for a `.map` perhaps a
/// `.map.scen` beside it.
#[derive(Clone, Debug)]
struct Files {
    name: &'static str,
    bytes: Bytes,
    scen: Option<Bytes>,
}

fn files() -> impl Strategy<Value = Files> {
    let toml = prop_oneof![
        3 => mutation(Kind::Toml, TOML_TOKENS),
        1 => noise(TOML_TOKENS),
    ];
    let toml_named = (
        prop::sample::select(&["f.toml", "f", "f.txt", "f.MAP"][..]),
        toml,
    )
        .prop_map(|(name, bytes)| Files {
            name,
            bytes,
            scen: None,
        });
    // A map and its queries: the pair of a seed, each side edited or not.
    let pair = (
        any::<Index>(),
        prop::collection::vec(edit(MOVINGAI_TOKENS), 0..4),
        prop::option::weighted(0.8, prop::collection::vec(edit(MOVINGAI_TOKENS), 0..4)),
    )
        .prop_map(|(s, map_edits, scen_edits)| {
            let k = s.index(seeds(Kind::Map).len());
            Files {
                name: "f.map",
                bytes: Bytes(mutate(Kind::Map, &seeds(Kind::Map)[k].bytes, &map_edits)),
                scen: scen_edits
                    .map(|e| Bytes(mutate(Kind::Scen, &seeds(Kind::Scen)[k].bytes, &e))),
            }
        });
    // A `.map` that holds something else.
    let other = prop_oneof![
        mutation(Kind::Toml, TOML_TOKENS),
        noise(MOVINGAI_TOKENS),
        Just(Bytes(
            b"\xef\xbb\xbftype octile\nheight 1\nwidth 1\nmap\n.\n".to_vec()
        )),
    ]
    .prop_map(|bytes| Files {
        name: "f.map",
        bytes,
        scen: None,
    });
    prop_oneof![2 => toml_named, 3 => pair, 1 => other]
}

#[test]
fn open_on_files_of_both_formats() {
    let dir = TempDir::new("fuzz-open");
    fuzz("open", (160, 3072), files(), |f| {
        let path = dir.path().join(f.name);
        let scen_path = dir.path().join(format!("{}.scen", f.name));
        std::fs::write(&path, &f.bytes.0).unwrap();
        match &f.scen {
            Some(s) => std::fs::write(&scen_path, &s.0).unwrap(),
            None => {
                let _ = std::fs::remove_file(&scen_path);
            }
        }
        let (name, scen_name) = (path.display().to_string(), scen_path.display().to_string());
        match skyroute_core::open(&path) {
            Ok(s) => scenario_holds(&s),
            Err(e) => {
                let scen_bytes = f.scen.as_ref().map_or(&[][..], |s| &s.0[..]);
                error_holds(&e, &[(&name, &f.bytes.0), (&scen_name, scen_bytes)])
            }
        }
    });
}

// ---------------------------------------------------------------------
// The UI.

/// Something that happens to the app.
#[derive(Clone, Debug)]
enum Event {
    /// A key pressed.
    Key(Key),
    /// Time passing (at most what the event loop gives one tick).
    Tick(Duration),
    /// A frame drawn at a size, in a look.
    Frame(u16, u16, Look),
    /// The scenario file rewritten: its first bytes with these edits.
    Rewrite(Vec<Edit>),
}

const fn key(code: KeyCode) -> Key {
    Key { code, ctrl: false }
}

fn is_quit_key(k: Key) -> bool {
    k == key(KeyCode::Char('q'))
        || k == Key {
            code: KeyCode::Char('c'),
            ctrl: true,
        }
}

/// Keys: mostly the bound ones (the keys that quit seldom, so that a
/// sequence goes on), and any character, Ctrl and a letter, and keys
/// bound to nothing.
fn any_key() -> impl Strategy<Value = Key> {
    let mut bound: Vec<Key> = BINDINGS
        .iter()
        .flat_map(|b| b.keys.iter().copied())
        .collect();
    bound.sort_by_key(|k| format!("{k:?}"));
    bound.dedup();
    let (quits, bound): (Vec<Key>, Vec<Key>) = bound
        .into_iter()
        .partition(|&k| is_quit_key(k) || k == key(KeyCode::Esc));
    let other = [
        KeyCode::Tab,
        KeyCode::BackTab,
        KeyCode::Backspace,
        KeyCode::Delete,
        KeyCode::Insert,
        KeyCode::Home,
        KeyCode::End,
        KeyCode::PageUp,
        KeyCode::PageDown,
        KeyCode::F(1),
        KeyCode::F(12),
        KeyCode::Null,
        KeyCode::CapsLock,
        KeyCode::Menu,
    ];
    prop_oneof![
        40 => prop::sample::select(bound),
        2 => prop::sample::select(quits),
        4 => any::<char>().prop_map(|c| key(KeyCode::Char(c))),
        2 => (any::<char>(), prop::sample::select(&['c', 'z', 'd', '[', ' '][..]))
            .prop_map(|(c, d)| Key {
                code: KeyCode::Char(if c.is_ascii_lowercase() { c } else { d }),
                ctrl: true,
            }),
        2 => prop::sample::select(other.to_vec()).prop_map(key),
    ]
}

/// The frame sizes worth drawing: none, one cell, each side of the
/// smallest the UI draws in, the usual, large; and any.
fn size() -> impl Strategy<Value = (u16, u16)> {
    const SIZES: &[(u16, u16)] = &[
        (0, 0),
        (1, 1),
        (0, 24),
        (80, 0),
        (1, 80),
        (80, 1),
        (59, 18),
        (60, 17),
        (60, 18),
        (61, 19),
        (80, 24),
        (120, 40),
        (300, 100),
        (1000, 300),
    ];
    prop_oneof![
        3 => prop::sample::select(SIZES),
        1 => (0u16..400, 0u16..150),
    ]
}

fn look() -> impl Strategy<Value = Look> {
    (
        any::<bool>(),
        prop::sample::select(
            &[
                ColorMode::True,
                ColorMode::Indexed,
                ColorMode::Basic,
                ColorMode::None,
            ][..],
        ),
    )
        .prop_map(|(ascii, color)| Look { ascii, color })
}

fn event() -> impl Strategy<Value = Event> {
    prop_oneof![
        30 => any_key().prop_map(Event::Key),
        3 => (0u64..=MAX_TICK.as_millis() as u64)
            .prop_map(|ms| Event::Tick(Duration::from_millis(ms))),
        3 => (size(), look()).prop_map(|((w, h), l)| Event::Frame(w, h, l)),
        1 => prop::collection::vec(edit(TOML_TOKENS), 0..4).prop_map(Event::Rewrite),
    ]
}

/// The scenario files the app opens: every TOML seed and the tiny map.
fn app_seed() -> impl Strategy<Value = (Kind, usize)> {
    let toml = seeds(Kind::Toml).len();
    prop_oneof![
        6 => (0..toml).prop_map(|i| (Kind::Toml, i)),
        1 => Just((Kind::Map, 0)),
    ]
}

/// An app on a seed, written to a file in `dir` so that `L` reads it again
/// and `w` saves beside it.
fn app_on(dir: &Path, (kind, i): (Kind, usize)) -> (App, PathBuf) {
    let seed = &seeds(kind)[i];
    let path = dir.join(&seed.name);
    std::fs::write(&path, &seed.bytes).unwrap();
    if kind == Kind::Map {
        let scen = &seeds(Kind::Scen)[i];
        std::fs::write(dir.join(&scen.name), &scen.bytes).unwrap();
    }
    let s = skyroute_core::open(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut app = App::new(s, Some(path.clone())).unwrap_or_else(|e| panic!("{e}"));
    app.set_show_timings(false);
    app.set_save_path(dir.join("saved.toml"));
    (app, path)
}

/// That the app is whole: the cursor on the grid, a note per cell.
fn app_holds(app: &App) -> TestCaseResult {
    let g = app.scenario().grid;
    let (c, r) = app.cursor();
    if c >= g.cols || r >= g.rows {
        return Err(fail(format!(
            "the cursor at ({c}, {r}), off a grid of {} x {}",
            g.cols, g.rows
        )));
    }
    if app.notes().len() != g.cell_count() {
        return Err(fail(format!(
            "{} notes for {} cells",
            app.notes().len(),
            g.cell_count()
        )));
    }
    Ok(())
}

/// That a frame of `w x h` drew: `h` rows of at most `w` characters, and
/// something in them.
fn frame_holds(text: &str, w: u16, h: u16) -> TestCaseResult {
    let rows: Vec<&str> = text.lines().collect();
    if text.matches('\n').count() != h as usize {
        return Err(fail(format!("{} rows in a frame of {w} x {h}", rows.len())));
    }
    if let Some(row) = rows.iter().find(|r| r.chars().count() > w as usize) {
        return Err(fail(format!("a row wider than {w}: {row:?}")));
    }
    if w > 0 && h > 0 && text.trim().is_empty() {
        return Err(fail(format!("a blank frame of {w} x {h}")));
    }
    Ok(())
}

/// Sends a key as the event loop does, with the tick that follows while
/// animating; breaks when the app quits. The keys that quit must quit in
/// every mode.
fn press(app: &mut App, k: Key) -> Result<bool, TestCaseError> {
    let action = lookup(app.mode(), k);
    reached(if action.is_some() {
        "bound keys"
    } else {
        "unbound keys"
    });
    if is_quit_key(k) && action != Some(Action::Quit) {
        return Err(fail(format!(
            "{k:?} sends {action:?} in {:?}, not Quit",
            app.mode()
        )));
    }
    if let Some(a) = action
        && dispatch(app, a).is_break()
    {
        reached("quits");
        return Ok(true);
    }
    if app.is_animating() && dispatch(app, Action::Tick(Duration::from_millis(33))).is_break() {
        return Ok(true);
    }
    app_holds(app)?;
    Ok(false)
}

#[test]
fn keys_into_the_app_and_frames_at_any_size() {
    let dir = TempDir::new("fuzz-keys");
    let strategy = (
        app_seed(),
        prop::collection::vec(event(), 0..40),
        prop::collection::vec(any_key(), 0..8),
        size(),
        look(),
    );
    fuzz(
        "keys",
        (48, 768),
        strategy,
        |(seed, events, last, (w, h), look)| {
            let (mut app, path) = app_on(dir.path(), *seed);
            let original = std::fs::read(&path).unwrap();
            let mut quit = false;
            for e in events {
                match e {
                    Event::Key(k) if !quit => quit = press(&mut app, *k)?,
                    Event::Key(_) => {}
                    Event::Tick(dt) => {
                        if !quit && dispatch(&mut app, Action::Tick(*dt)).is_break() {
                            quit = true;
                        }
                    }
                    Event::Frame(w, h, look) => {
                        let area = Rect::new(0, 0, *w, *h);
                        let mut buf = Buffer::empty(area);
                        render(&app, *look, area, &mut buf);
                        reached("frames");
                        frame_holds(&buffer_text(&buf), *w, *h)?;
                    }
                    Event::Rewrite(edits) => {
                        std::fs::write(&path, mutate(seed.0, &original, edits)).unwrap();
                    }
                }
            }
            app_holds(&app)?;
            // The last frame as `skyroute render` draws it, the last keys
            // sent with the viewport at its size.
            let frame = render_frame(app, last, *look, *w, *h);
            frame_holds(&frame, *w, *h)
        },
    );
}

/// Pieces of what a terminal sends: any byte, the bytes that matter to
/// the decoder, and whole or partial sequences.
fn terminal_piece() -> impl Strategy<Value = Vec<u8>> {
    const SEQUENCES: &[&[u8]] = &[
        b"\x1b",
        b"\x1b[",
        b"\x1b[<",
        b"\x1b[?",
        b"\x1b[200~",
        b"\x1b[201~",
        b"\x1bO",
        b"\x1b[1;5",
        b"\x1b[A",
        b"\x1b[1;2D",
        b"\x1b[3~",
        b"\x1b[15~",
        b"\x1b[<0;12;7M",
        b"\x1b[?2026;2$y",
        b"\x1b[2 q",
        b"\x1b[99999999999999999999A",
        b"\x1b[1:3;5:1A",
        b"\x1bOA",
        b"\x1b\x1b",
        "é".as_bytes(),
        "✈".as_bytes(),
        "\u{10ffff}".as_bytes(),
        b"\xe2\x82",
        b"\xc0\xaf",
        b"\xed\xa0\x80",
        b"\xf4\x90\x80\x80",
    ];
    const BYTES: &[u8] = b"\x1b[O;:0123456789<=>?~ $ABCDFHPQRSZM mqQ\x03\x18\x1a\x7f\r\t\n\0\x80\xbf\xc2\xe2\xf0\xff";
    prop_oneof![
        2 => any::<u8>().prop_map(|b| vec![b]),
        4 => prop::sample::select(BYTES).prop_map(|b| vec![b]),
        3 => prop::sample::select(SEQUENCES).prop_map(|s| s.to_vec()),
    ]
}

/// What a terminal sends: reads of a few pieces each, each after a gap of
/// up to 120 ms (the decoder's escape timeout is 50).
fn terminal_reads() -> impl Strategy<Value = Vec<(Bytes, u64)>> {
    prop::collection::vec(
        (
            prop::collection::vec(terminal_piece(), 0..12).prop_map(|p| Bytes(p.concat())),
            prop_oneof![Just(0u64), 0u64..120],
        ),
        0..24,
    )
}

/// The key of a decoded key event, as the event loop reads it.
fn key_of(e: &KeyEvent) -> Key {
    let code = match e.code {
        KeyCode::Char(c) if e.modifiers.contains(KeyModifiers::SHIFT) => {
            KeyCode::Char(c.to_ascii_uppercase())
        }
        c => c,
    };
    Key {
        code,
        ctrl: e.modifiers.contains(KeyModifiers::CONTROL),
    }
}

#[test]
fn terminal_bytes_through_the_decoder_into_the_app() {
    let dir = TempDir::new("fuzz-bytes");
    fuzz(
        "terminal bytes",
        (96, 1536),
        (app_seed(), terminal_reads()),
        |(seed, reads)| {
            let (mut app, _) = app_on(dir.path(), *seed);
            let mut d = Decoder::new();
            let t0 = Instant::now();
            let mut now = t0;
            let (mut quit, mut ctrl_c_keys) = (false, 0);
            let mut take = |d: &mut Decoder, app: &mut App, quit: &mut bool| {
                while let Some(k) = d.next_key() {
                    let k = key_of(&k);
                    if k == (Key {
                        code: KeyCode::Char('c'),
                        ctrl: true,
                    }) {
                        ctrl_c_keys += 1;
                    }
                    if !*quit {
                        *quit = press(app, k)?;
                    }
                }
                Ok::<(), TestCaseError>(())
            };
            for (bytes, gap) in reads {
                now += Duration::from_millis(*gap);
                // The event loop wakes at the decoder's deadline.
                if let Some(deadline) = d.deadline().filter(|&t| t <= now) {
                    d.expire(deadline);
                    take(&mut d, &mut app, &mut quit)?;
                }
                d.feed(&bytes.0, now);
                if d.deadline().is_some() != d.is_pending() {
                    return Err(fail(
                        "a deadline without a sequence pending, or none with one",
                    ));
                }
                take(&mut d, &mut app, &mut quit)?;
            }
            d.expire(now + Duration::from_secs(1));
            take(&mut d, &mut app, &mut quit)?;
            if d.is_pending() || d.deadline().is_some() {
                return Err(fail("a sequence still pending after its time"));
            }
            let sent = reads
                .iter()
                .map(|(b, _)| b.0.iter().filter(|&&c| c == 0x03).count())
                .sum::<usize>();
            if ctrl_c_keys != sent {
                return Err(fail(format!(
                    "{sent} Ctrl-C bytes sent, {ctrl_c_keys} Ctrl-C keys decoded"
                )));
            }
            if sent > 0 && !quit {
                return Err(fail("Ctrl-C sent, and the app did not quit"));
            }
            app_holds(&app)
        },
    );
}

// ---------------------------------------------------------------------
// What the fuzzing found, each as the smallest input that showed it.

/// toml_edit 0.25.21 panicked ("setting a key should set a prefix", in its
/// `document::on_table`) on this text, when the loader parsed it again to
/// place the toml crate's error: its recursion guard counts keys until an
/// `=` and, past 80, turns keys into errors, so after these 162 the `[` at
/// the end gets no key. The loader now asks toml_edit only about text that
/// is TOML.
#[test]
fn keys_without_values_then_a_table_at_the_end_are_an_error_not_a_panic() {
    let text = format!("a = {{{}}}\n[", "x,".repeat(162));
    let e = Scenario::from_bytes("fuzz.toml", text.as_bytes()).unwrap_err();
    error_holds(&e, &[("fuzz.toml", text.as_bytes())]).unwrap();
    let Error::Scenario(e) = e else {
        panic!("{e:?}")
    };
    assert_eq!((e.line, e.column), (1, 7), "{e}");
    // The same where toml_edit would place a duplicate key.
    let text = format!("a = {{{}}}\n[\ncols = 1\ncols = 2\n", "x,".repeat(162));
    let e = Scenario::from_bytes("fuzz.toml", text.as_bytes()).unwrap_err();
    error_holds(&e, &[("fuzz.toml", text.as_bytes())]).unwrap();
}

/// The Moving AI loaders quoted the file's text in their messages as it
/// was: a NUL, or an escape sequence that a terminal would obey.
#[test]
fn movingai_errors_escape_the_control_characters_they_quote() {
    let scen_query = "version 1\n0\tm\t1\t1\t0\t0\t0\t0\t1\x1b[2J\n";
    for (e, text, quoted) in [
        (parse_map("fuzz.map", "\0"), "\0", "found `\\u{0}`"),
        (
            parse_map("fuzz.map", "type octile\nheight \x1b[31m\n"),
            "type octile\nheight \x1b[31m\n",
            "found `\\u{1b}[31m`",
        ),
        (
            parse_scen("fuzz.map", "\u{e}\0\0").map(|_| unreachable!()),
            "\u{e}\0\0",
            "found `\\u{e}\\u{0}\\u{0}`",
        ),
        (
            parse_scen("fuzz.map", scen_query).map(|_| unreachable!()),
            scen_query,
            "found `1\\u{1b}[2J`",
        ),
    ] {
        let e = e.unwrap_err();
        error_holds(&e, &[("fuzz.map", text.as_bytes())]).unwrap();
        assert!(e.to_string().contains(quoted), "{e}");
    }
}

/// A map short of rows was an error at the line after the last, which a
/// file that does not end in a line end does not have.
#[test]
fn a_map_short_of_rows_is_an_error_at_the_end_of_the_file() {
    for (text, line) in [
        ("type octile\nheight 3\nwidth 1\nmap\n.\n.", 6),
        ("type octile\nheight 3\nwidth 1\nmap\n.\n.\n", 7),
        ("type octile\nheight 3\nwidth 1\nmap", 4),
        ("type octile\nheight 3\nwidth 1\nmap\n", 5),
    ] {
        let e = parse_map("fuzz.map", text).unwrap_err();
        error_holds(&e, &[("fuzz.map", text.as_bytes())]).unwrap();
        let Error::MovingAi(e) = e else {
            panic!("{e:?}")
        };
        assert_eq!(e.line, line, "{text:?}: {e}");
        assert!(e.message.contains("expected 3 map rows"), "{e}");
    }
}

/// A speed so small (5e-324 kt, the least f64) that the default time step
/// is infinite loaded, and wrote out as `time_step_s = inf`, which does
/// not read back (the rules refused it too). It is refused at the speed;
/// with a time step given, it loads, writes out and reads back.
#[test]
fn a_speed_whose_default_time_step_is_infinite_is_refused_at_the_speed() {
    let text = std::fs::read_to_string(repo("scenarios/update.toml")).unwrap();
    let slow = text.replace("speed_kt = 450.0", "speed_kt = 5e-324");
    assert_ne!(slow, text);
    let e = Scenario::from_bytes("fuzz.toml", slow.as_bytes()).unwrap_err();
    error_holds(&e, &[("fuzz.toml", slow.as_bytes())]).unwrap();
    let Error::Scenario(e) = e else {
        panic!("{e:?}")
    };
    assert_eq!(e.field.as_deref(), Some("aircraft.speed_kt"), "{e}");
    let line = slow
        .lines()
        .position(|l| l.starts_with("speed_kt"))
        .unwrap()
        + 1;
    assert_eq!(e.line, line, "{e}");
    assert!(e.message.contains("5e-324"), "{e}");
    let stepped = slow.replace("[search]\n", "[search]\ntime_step_s = 30.0\n");
    let s = Scenario::from_bytes("fuzz.toml", stepped.as_bytes()).unwrap();
    scenario_holds(&s).unwrap();
}
