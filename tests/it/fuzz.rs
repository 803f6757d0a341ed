//! What fuzzing the loaders found, each as the smallest input that
//! showed it, checked as every fuzzed input is: nothing panics, and an
//! error has a message with no control character, names the file it is
//! about, and when it claims a line (and a column) they are within that
//! file's text.

use proptest::test_runner::TestCaseError;
use skyroute_core::movingai::{parse_map, parse_scen};
use skyroute_core::{Error, PlanOutcome, Rules, Scenario, Search, SearchOptions, plan};
use std::cell::RefCell;
use std::path::{Path, PathBuf};

/// The largest grid whose rules are compiled, in cells.
const MAX_CELLS: usize = 1 << 16;
/// The largest state space planned, in states.
const MAX_STATES: usize = 1 << 18;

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

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// The text of bytes for the loaders that take text: invalid UTF-8
/// replaced.
fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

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
