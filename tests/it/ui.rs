//! The terminal UI without a terminal: snapshots of rendered frames on
//! ratatui's TestBackend, the colours that matter, the update logic driven
//! by actions, and the key table.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::style::Color;
use skyroute::ui::app::{App, Mode};
use skyroute::ui::keymap::{BINDINGS, Key, bindings_of, lookup, parse_keys};
use skyroute::ui::render::{buffer_text, render};
use skyroute::ui::theme::{ColorMode, Layer, Look, RESTRICTED_RGB, ROUTE_RGB, WEATHER_RGB};
use skyroute::ui::{Action, Dir, Effect, dispatch, save_atomic, update};
use skyroute_core::scenario::Scenario;
use skyroute_core::search::SearchOptions;
use std::path::{Path, PathBuf};

fn path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name)
}

fn app(name: &str) -> App {
    let s = Scenario::load(&path(name)).unwrap_or_else(|e| panic!("{e}"));
    let mut a = App::new(s, Some(path(name))).unwrap();
    a.set_show_timings(false);
    a
}

/// Moves the inspector's cursor to a cell, as the arrow keys do.
fn cursor_to(a: &mut App, (c, r): (u32, u32)) {
    while a.cursor() != (c, r) {
        let (x, y) = a.cursor();
        let dir = if x < c {
            Dir::East
        } else if x > c {
            Dir::West
        } else if y < r {
            Dir::North
        } else {
            Dir::South
        };
        update(a, Action::Move(dir));
    }
}

fn keys(a: &mut App, k: &str) {
    skyroute::ui::replay(a, &parse_keys(k).unwrap());
}

const UNICODE: Look = Look {
    ascii: false,
    color: ColorMode::True,
};

fn terminal(a: &App, look: Look, w: u16, h: u16) -> Terminal<TestBackend> {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| render(a, look, f.area(), f.buffer_mut()))
        .unwrap();
    t
}

fn frame(a: &App, w: u16, h: u16) -> String {
    buffer_text(terminal(a, UNICODE, w, h).backend().buffer())
}

/// Snapshots of one state at both required sizes.
macro_rules! snap {
    ($name:literal, $app:expr) => {{
        let a = $app;
        insta::assert_snapshot!(concat!($name, "_80x24"), frame(&a, 80, 24));
        insta::assert_snapshot!(concat!($name, "_120x40"), frame(&a, 120, 40));
    }};
}

#[test]
fn snapshot_opening_view_of_case1() {
    snap!("opening_case1", app("case1.toml"));
}

#[test]
fn snapshot_mid_search() {
    let mut a = app("case1.toml");
    // About half of the search (126 expansions with H around the static
    // obstacles).
    keys(&mut a, &"n".repeat(60));
    assert_eq!(a.steps(), 60);
    assert!(!a.search().is_done());
    snap!("mid_search", a);
}

#[test]
fn snapshot_after_amax_change() {
    let mut a = app("case1.toml");
    keys(&mut a, "a");
    assert_eq!(a.scenario().limits.amax_deg, 40.0);
    snap!("amax_replan", a);
}

#[test]
fn snapshot_no_route() {
    snap!("no_route", app("no_route.toml"));
}

#[test]
fn snapshot_help() {
    let mut a = app("case1.toml");
    keys(&mut a, "?");
    snap!("help", &a);
    // Scrolled to the end at 80 x 24, the last rows show.
    keys(&mut a, "jjjjjjjjjjjjjjjjjjjj");
    let f = frame(&a, 80, 24);
    assert!(f.contains("scroll the help up"), "{f}");
    insta::assert_snapshot!("help_scrolled_80x24", f);
}

#[test]
fn snapshot_mid_playback_after_update_replan() {
    let mut a = app("update.toml");
    keys(&mut a, "...............");
    let p = a.playback().unwrap();
    assert_eq!(p.sim().now(), 150.0);
    assert_eq!(p.sim().replans().len(), 2, "replanned at the update");
    snap!("playback_replan", a);
}

#[test]
fn snapshot_too_small() {
    let a = app("case1.toml");
    let f = frame(&a, 50, 12);
    assert!(
        f.starts_with("terminal too small: 50 x 12, need 60 x 18"),
        "{f}"
    );
    insta::assert_snapshot!("too_small", f);
}

#[test]
fn snapshot_ascii_and_inspector() {
    let mut a = app("case1.toml");
    keys(&mut a, "illlllllllljjjjjjj");
    let look = Look {
        ascii: true,
        color: ColorMode::None,
    };
    let f = buffer_text(terminal(&a, look, 80, 24).backend().buffer());
    assert!(f.is_ascii(), "{f}");
    insta::assert_snapshot!("ascii_inspector_80x24", f);
}

/// The cells of a buffer showing a glyph, with their foreground colours.
#[test]
fn the_inspector_notes_what_a_replan_rejected_however_it_ran() {
    // `a` replans outside the inspector (the search run, nothing noted),
    // `b` inside it (stepped, noting each rejection).
    let (mut a, mut b) = (app("case1.toml"), app("case1.toml"));
    update(&mut b, Action::ToggleInspect);
    for x in [&mut a, &mut b] {
        update(x, Action::Amax(-10.0));
        update(x, Action::Separation(1.0));
    }
    assert!(!a.notes_current() && b.notes_current());
    update(&mut a, Action::ToggleInspect);
    assert!(a.notes_current());
    assert_eq!(a.steps(), b.steps());
    assert_eq!(a.steps(), a.search().stats().expanded);
    assert_eq!(a.notes(), b.notes());
    let rejected: u32 = a.notes().iter().flat_map(|n| n.rejected).sum();
    assert!(rejected > 1000, "{rejected}");
    assert_eq!(frame(&a, 120, 40), frame(&b, 120, 40));
    // Stepping notes as it goes, wherever the replan ran.
    update(&mut a, Action::ToggleInspect);
    update(&mut a, Action::Amax(5.0));
    update(&mut a, Action::Step);
    assert!(a.notes_current() && a.steps() == 1);
}

#[test]
fn a_scenario_loaded_is_compiled_afresh_where_it_differs() {
    use skyroute_core::model::airspace::{Area, AreaKind};
    use skyroute_core::model::geometry::{Rect, Shape, v2};
    let mut a = app("case1.toml");
    let before = a.plan().plan.route().cloned().expect("a route");
    // A wall across the grid between the gates, but for a gap at the top.
    let mut s = a.scenario().clone();
    s.restricted.push(Area {
        name: "wall".into(),
        kind: AreaKind::Prohibited,
        shape: Shape::Rect(Rect {
            min: v2(10.0, 0.0),
            max: v2(12.0, 50.0),
        }),
    });
    update(&mut a, Action::Loaded(Ok(Box::new(s))));
    let rules = skyroute_core::rules::Rules::for_scenario(a.scenario()).unwrap();
    let fresh = skyroute_core::plan::plan(&rules, SearchOptions::default()).expect("plans");
    assert_eq!(
        a.plan().plan.route().map(|r| &r.cells),
        fresh.route().map(|r| &r.cells)
    );
    assert_ne!(a.plan().plan.route(), Some(&before), "the wall matters");
}

fn colours_of(t: &Terminal<TestBackend>, glyph: char) -> Vec<Color> {
    let buf = t.backend().buffer();
    buf.content()
        .iter()
        .filter(|c| c.symbol() == glyph.to_string())
        .map(|c| c.fg)
        .collect()
}

#[test]
fn obstacles_are_red_and_the_route_black() {
    let a = app("case1.toml");
    let rgb = |c: (u8, u8, u8)| Color::Rgb(c.0, c.1, c.2);
    for (mode, restricted, weather, route) in [
        (
            ColorMode::True,
            rgb(RESTRICTED_RGB),
            rgb(WEATHER_RGB),
            rgb(ROUTE_RGB),
        ),
        (
            ColorMode::Indexed,
            Color::Indexed(160),
            Color::Indexed(88),
            Color::Indexed(16),
        ),
        (ColorMode::Basic, Color::LightRed, Color::Red, Color::Black),
        (ColorMode::None, Color::Reset, Color::Reset, Color::Reset),
    ] {
        let look = Look {
            ascii: false,
            color: mode,
        };
        let t = terminal(&a, look, 120, 40);
        // The legend shows each glyph once too; every one must be coloured.
        let r = colours_of(&t, Layer::Restricted.glyph(false));
        let w = colours_of(&t, Layer::Weather.glyph(false));
        let p = colours_of(&t, Layer::Route.glyph(false));
        assert!(r.len() > 20 && w.len() > 10 && p.len() > 20, "{mode:?}");
        assert!(r.iter().all(|c| *c == restricted), "{mode:?}: {r:?}");
        assert!(w.iter().all(|c| *c == weather), "{mode:?}");
        assert!(p.iter().all(|c| *c == route), "{mode:?}");
        // Restricted areas and weather differ in shade wherever there is colour.
        if mode != ColorMode::None {
            assert_ne!(restricted, weather);
        }
    }
}

#[test]
fn frames_are_deterministic() {
    let run = || {
        let mut a = app("case1.toml");
        keys(&mut a, "NnnaASi<Right><Down>..");
        frame(&a, 120, 40)
    };
    assert_eq!(run(), run());
}

#[test]
fn no_size_makes_it_panic() {
    let mut a = app("case1.toml");
    keys(&mut a, "Nz");
    for (w, h) in [
        (0, 0),
        (1, 1),
        (0, 30),
        (200, 0),
        (59, 18),
        (60, 17),
        (60, 18),
        (300, 100),
    ] {
        let _ = frame(&a, w, h);
    }
    // A resize storm, zoomed and panned.
    for i in 0..200u16 {
        let (w, h) = ((i * 37) % 260, (i * 11) % 90);
        let _ = frame(&a, w, h);
        if i % 20 == 0 {
            keys(&mut a, "zl");
        }
    }
}

#[test]
fn amax_change_replans_and_keeps_a_ghost() {
    let mut a = app("case1.toml");
    let before = a.plan().plan.terms().copied().unwrap().total;
    update(&mut a, Action::Amax(-5.0));
    assert_eq!(a.scenario().limits.amax_deg, 40.0);
    let after = a.plan().plan.terms().copied().unwrap().total;
    assert!(after > before, "a tighter Amax cannot be cheaper");
    let ghost = a.ghost().expect("the previous plan is kept");
    assert!((ghost.plan.terms().copied().unwrap().total - before).abs() < 1e-12);
    // The same planner as the command line.
    let p = skyroute_core::plan::plan(
        &skyroute_core::rules::Rules::for_scenario(a.scenario()).unwrap(),
        SearchOptions::default(),
    )
    .unwrap();
    assert_eq!(
        p.into_route().unwrap().cells,
        a.plan().plan.route().unwrap().cells
    );
    // Limits clamp to their ranges.
    for _ in 0..50 {
        update(&mut a, Action::Amax(5.0));
    }
    assert_eq!(a.scenario().limits.amax_deg, 180.0);
}

#[test]
fn dmax_toggles_off_and_back_and_separation_moves() {
    let mut a = app("case1.toml");
    update(&mut a, Action::DmaxToggle);
    assert_eq!(a.scenario().limits.dmax_nmi, None);
    update(&mut a, Action::Dmax(2.0));
    assert_eq!(a.scenario().limits.dmax_nmi, None, "no change while off");
    update(&mut a, Action::DmaxToggle);
    assert_eq!(a.scenario().limits.dmax_nmi, Some(20.0));
    update(&mut a, Action::Dmax(-2.0));
    assert_eq!(a.scenario().limits.dmax_nmi, Some(18.0));
    update(&mut a, Action::Separation(0.5));
    assert_eq!(a.scenario().limits.separation_nmi, 5.5);
    let sep = a.plan().plan.min_separation().unwrap().distance_nmi;
    assert!(sep >= 5.5);
}

#[test]
fn stepping_forward_and_back_replays_the_same_search() {
    let mut a = app("case1.toml");
    assert!(a.search().is_done(), "the app opens on a finished plan");
    update(&mut a, Action::Step);
    assert_eq!(a.steps(), 1, "stepping a finished search starts it over");
    for _ in 0..9 {
        update(&mut a, Action::Step);
    }
    let tenth = a.search().last_expansion().clone();
    update(&mut a, Action::Step);
    update(&mut a, Action::StepBack);
    assert_eq!(a.steps(), 10);
    let again = a.search().last_expansion();
    assert_eq!(
        (again.state, again.cost_so_far, again.successors.len()),
        (tenth.state, tenth.cost_so_far, tenth.successors.len())
    );
    update(&mut a, Action::RunToEnd);
    assert!(a.search().is_done());
    assert_eq!(
        a.search().route().unwrap().cells,
        a.plan().plan.route().unwrap().cells
    );
    // Animation steps on ticks and stops at the end.
    update(&mut a, Action::ToggleRun);
    assert!(a.is_animating() && a.steps() == 0);
    update(&mut a, Action::Tick(std::time::Duration::from_millis(33)));
    assert_eq!(a.steps(), skyroute::ui::app::ANIMATION_STEPS);
}

#[test]
fn inspector_moves_the_cursor_and_edits() {
    let mut a = app("tight_amax.toml");
    update(&mut a, Action::ToggleInspect);
    assert_eq!(a.mode(), Mode::Inspect);
    let (c, r) = a.cursor();
    update(&mut a, Action::Move(Dir::East));
    update(&mut a, Action::Move(Dir::North));
    assert_eq!(a.cursor(), (c + 1, r + 1));
    // Put a restricted cell on the route: the replan avoids it.
    let route = a.plan().plan.route().cloned().unwrap();
    let on_route = route.cells[route.cells.len() / 2];
    let cell = a.scenario().grid.col_row(on_route);
    cursor_to(&mut a, cell);
    update(&mut a, Action::ToggleCell);
    assert!(a.rules().static_obstacles().is_restricted_cell(on_route));
    assert!(!a.plan().plan.route().unwrap().cells.contains(&on_route));
    update(&mut a, Action::ToggleCell);
    assert!(!a.rules().static_obstacles().is_restricted_cell(on_route));
    // Move the end gate.
    cursor_to(&mut a, (20, 20));
    update(&mut a, Action::SetGoal);
    assert_eq!(a.rules().goal, a.scenario().grid.id(20, 20));
    assert_eq!(
        *a.plan().plan.route().unwrap().cells.last().unwrap(),
        a.rules().goal
    );
    // An obstacle on a gate, or a gate in an obstacle, is refused with a
    // message, and nothing changes.
    let before = a.scenario().clone();
    update(&mut a, Action::ToggleCell);
    assert_eq!(*a.scenario(), before);
    assert!(
        a.message().unwrap().contains("not applied"),
        "{:?}",
        a.message()
    );
    cursor_to(&mut a, (5, 5));
    update(&mut a, Action::ToggleCell);
    let with_cell = a.scenario().clone();
    assert_ne!(with_cell, before);
    update(&mut a, Action::SetStart);
    assert_eq!(*a.scenario(), with_cell);
    assert!(
        a.message().unwrap().contains("not applied"),
        "{:?}",
        a.message()
    );
    update(&mut a, Action::ToggleInspect);
    assert_eq!(a.mode(), Mode::Normal);
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("skyroute-ui-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn saving_writes_a_file_that_plan_loads_back() {
    let dir = temp_dir("save");
    let mut a = app("case1.toml");
    a.set_save_path(dir.join("saved.toml"));
    update(&mut a, Action::Amax(-5.0));
    // `update` does no I/O: it asks for the save.
    let effect = update(&mut a, Action::Save);
    assert_eq!(
        effect,
        Some(Effect::Save(
            a.save_path().to_path_buf(),
            a.scenario().to_toml()
        ))
    );
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    let _ = dispatch(&mut a, Action::Save);
    let back = Scenario::load(a.save_path()).unwrap();
    assert_eq!(back, *a.scenario());
    assert!(
        std::fs::read_dir(&dir).unwrap().count() == 1,
        "no temporary file left"
    );
}

#[test]
fn a_failed_save_leaves_what_was_there() {
    let dir = temp_dir("failsave");
    // The target is a non-empty directory: the rename fails.
    let target = dir.join("taken");
    std::fs::create_dir_all(target.join("inside")).unwrap();
    assert!(save_atomic(&target, "x").is_err());
    assert!(target.join("inside").is_dir());
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        names,
        vec![std::ffi::OsString::from("taken")],
        "no temporary file left"
    );
    let mut a = app("case1.toml");
    a.set_save_path(target);
    let _ = dispatch(&mut a, Action::Save);
    assert!(a.message().unwrap().contains("save failed"));
}

#[test]
fn reloading_a_bad_file_keeps_the_scenario_and_says_why() {
    let dir = temp_dir("reload");
    let file = dir.join("s.toml");
    let text = std::fs::read_to_string(path("case1.toml")).unwrap();
    std::fs::write(&file, &text).unwrap();
    let s = Scenario::load(&file).unwrap();
    let mut a = App::new(s.clone(), Some(file.clone())).unwrap();
    std::fs::write(&file, text.replace("speed_kt = 450.0", "speed_kt = -1.0")).unwrap();
    // `update` does no I/O: it asks for the file to be read.
    assert_eq!(
        update(&mut a, Action::Reload),
        Some(Effect::Reload(file.clone()))
    );
    let _ = dispatch(&mut a, Action::Reload);
    assert_eq!(*a.scenario(), s);
    let m = a.message().unwrap().to_string();
    assert!(
        m.contains("aircraft.speed_kt") && m.contains("kept the current scenario"),
        "{m}"
    );
    std::fs::write(&file, text.replace("amax_deg = 45.0", "amax_deg = 60.0")).unwrap();
    let _ = dispatch(&mut a, Action::Reload);
    assert_eq!(a.scenario().limits.amax_deg, 60.0);
}

#[test]
fn playback_moves_on_ticks_and_replans_at_the_update() {
    let mut a = app("update.toml");
    update(&mut a, Action::TogglePlay);
    assert!(a.is_animating());
    update(&mut a, Action::Tick(std::time::Duration::from_secs(10)));
    let p = a.playback().unwrap();
    assert_eq!(p.sim().now(), 80.0, "10 s at x8");
    assert_eq!(p.sim().replans().len(), 1);
    update(&mut a, Action::Tick(std::time::Duration::from_secs(10)));
    let p = a.playback().unwrap();
    assert_eq!(p.sim().replans().len(), 2, "the update at 120 s replanned");
    assert!(p.ghost().is_some());
    assert!(
        a.events()
            .iter()
            .any(|e| e.text.contains("forecast update at 120 s")),
        "{:?}",
        a.events()
    );
    update(&mut a, Action::Scrub(-100.0));
    assert_eq!(a.playback().unwrap().sim().now(), 60.0);
    update(&mut a, Action::Rewind);
    assert!(a.playback().is_none());
}

#[test]
fn random_scenarios_are_seeded() {
    let mut a = app("case1.toml");
    update(&mut a, Action::Random);
    let first = a.scenario().clone();
    assert!(a.plan().plan.route().is_some());
    let mut b = app("case1.toml");
    update(&mut b, Action::Random);
    assert_eq!(*b.scenario(), first, "same seed, same scenario");
}

#[test]
fn no_two_bindings_of_a_mode_share_a_key() {
    for mode in [Mode::Normal, Mode::Inspect, Mode::Help] {
        let mut seen: Vec<(Key, &str)> = Vec::new();
        for b in bindings_of(mode) {
            for k in b.keys {
                if let Some((_, other)) = seen.iter().find(|(x, _)| x == k) {
                    panic!(
                        "{mode:?}: {k:?} is bound to both `{other}` and `{}`",
                        b.description
                    );
                }
                seen.push((*k, b.description));
            }
        }
    }
}

/// One action of every kind but the clock's; the match makes the compiler
/// name any new action this list misses.
fn every_user_action() -> Vec<Action> {
    let all = vec![
        Action::Quit,
        Action::ToggleHelp,
        Action::Step,
        Action::StepMany,
        Action::StepBack,
        Action::ToggleRun,
        Action::RunToEnd,
        Action::Restart,
        Action::ToggleSets,
        Action::HelpScroll(1),
        Action::Amax(1.0),
        Action::Dmax(1.0),
        Action::DmaxToggle,
        Action::Separation(1.0),
        Action::TogglePlay,
        Action::Scrub(1.0),
        Action::Speed(1.0),
        Action::Rewind,
        Action::ToggleInspect,
        Action::Move(Dir::North),
        Action::Zoom(true),
        Action::Fit,
        Action::SetStart,
        Action::SetGoal,
        Action::ToggleCell,
        Action::Random,
        Action::Save,
        Action::Reload,
    ];
    for a in &all {
        match a {
            Action::Quit
            | Action::ToggleHelp
            | Action::Step
            | Action::StepMany
            | Action::StepBack
            | Action::ToggleRun
            | Action::RunToEnd
            | Action::Restart
            | Action::ToggleSets
            | Action::HelpScroll(_)
            | Action::Amax(_)
            | Action::Dmax(_)
            | Action::DmaxToggle
            | Action::Separation(_)
            | Action::TogglePlay
            | Action::Scrub(_)
            | Action::Speed(_)
            | Action::Rewind
            | Action::ToggleInspect
            | Action::Move(_)
            | Action::Zoom(_)
            | Action::Fit
            | Action::SetStart
            | Action::SetGoal
            | Action::ToggleCell
            | Action::Random
            | Action::Save
            | Action::Reload => {}
            Action::Tick(_) | Action::Saved(..) | Action::Loaded(_) => unreachable!(),
        }
    }
    all
}

#[test]
fn every_action_has_a_described_key_and_shows_in_help() {
    let mut a = app("case1.toml");
    keys(&mut a, "?");
    let help = frame(&a, 120, 40);
    for action in every_user_action() {
        let d = std::mem::discriminant(&action);
        let b = BINDINGS
            .iter()
            .find(|b| std::mem::discriminant(&b.action) == d)
            .unwrap_or_else(|| panic!("{action:?} has no key"));
        assert!(!b.description.is_empty() && !b.keys.is_empty());
        let shown = b.description.chars().take(30).collect::<String>();
        assert!(help.contains(&shown), "help lacks `{shown}`");
    }
    // q, Esc and Ctrl-C quit; arrows and hjkl both move.
    let ctrl_c = Key {
        code: ratatui::crossterm::event::KeyCode::Char('c'),
        ctrl: true,
    };
    assert_eq!(lookup(Mode::Normal, ctrl_c), Some(Action::Quit));
    assert_eq!(lookup(Mode::Help, ctrl_c), Some(Action::Quit));
    for (arrow, letter) in [
        ("<Left>", "h"),
        ("<Down>", "j"),
        ("<Up>", "k"),
        ("<Right>", "l"),
    ] {
        let x = parse_keys(arrow).unwrap()[0];
        let y = parse_keys(letter).unwrap()[0];
        assert_eq!(lookup(Mode::Inspect, x), lookup(Mode::Inspect, y));
    }
    for q in ["q", "<Esc>"] {
        assert_eq!(
            lookup(Mode::Normal, parse_keys(q).unwrap()[0]),
            Some(Action::Quit)
        );
    }
}

#[test]
fn quitting_is_an_effect_and_replay_stops_there() {
    let mut a = app("case1.toml");
    assert_eq!(update(&mut a, Action::Quit), Some(Effect::Quit));
    assert!(dispatch(&mut a, Action::Quit).is_break());
    // The keys after the one that quits are not sent.
    keys(&mut a, "qa");
    assert_eq!(a.scenario().limits.amax_deg, 45.0);
    keys(&mut a, "a");
    assert_eq!(a.scenario().limits.amax_deg, 40.0);
}

#[test]
fn the_footer_shows_the_keys_of_the_mode() {
    let mut a = app("case1.toml");
    let last = |a: &App| frame(a, 120, 40).lines().last().unwrap().to_string();
    assert!(last(&a).contains("map") && last(&a).contains("n step"));
    update(&mut a, Action::ToggleInspect);
    assert!(last(&a).contains("inspector") && last(&a).contains("g start"));
    update(&mut a, Action::ToggleHelp);
    assert!(last(&a).contains("?/Esc close"));
}

#[test]
fn the_readme_lists_every_key() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    for b in BINDINGS {
        assert!(
            readme.contains(&format!("| {} |", b.description)),
            "README.md's keys table lacks `{}` ({})",
            b.description,
            b.label
        );
    }
}

#[test]
fn a_large_map_zoomed_out_shows_its_density_and_pans() {
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/movingai/random512-25-0.map");
    let s = skyroute_core::movingai::load_map(&map).unwrap();
    let mut a = App::new(s, None).unwrap();
    a.set_show_timings(false);
    let f = frame(&a, 120, 40);
    let map_text: String = f
        .lines()
        .skip(1)
        .take(37)
        .map(|l| l.split('│').nth(1).unwrap_or(""))
        .collect();
    let solid = map_text.chars().filter(|&c| c == '█').count();
    let total = map_text.chars().count();
    // 25 % of the cells are blocked, spread evenly: a block of 16 x 8 cells
    // is mostly free, and is drawn so.
    assert!(
        total > 1000 && solid * 4 < total,
        "{solid} of {total} solid:\n{f}"
    );
    assert!(f.contains("512 x 512 cells"));
    // Zoom in and pan: the view moves, nothing panics.
    keys(&mut a, "zz");
    let zoomed = frame(&a, 120, 40);
    keys(&mut a, "llll");
    assert_ne!(zoomed, frame(&a, 120, 40));
    assert!(
        zoomed.matches('█').count() > solid,
        "zoomed in, the blocked cells show"
    );
}

#[test]
fn a_scenario_too_big_to_search_is_refused_and_the_current_one_kept() {
    let mut a = app("case1.toml");
    let before = a.scenario().clone();
    let big = Scenario::from_toml(
        "big",
        "name = \"big\"\n[grid]\ncols = 363\nrows = 363\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [0.5, 0.5]\ngoal = [300.5, 300.5]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 45.0\n[search]\nneighborhood = 32\ntime_slots = 64\n\
         [[traffic]]\nposition = [100.0, 100.0]\n",
    )
    .unwrap();
    update(&mut a, Action::Loaded(Ok(Box::new(big))));
    assert_eq!(*a.scenario(), before);
    assert!(a.message().unwrap().contains("states"), "{:?}", a.message());
    // Everything still draws, the inspector included.
    keys(&mut a, "i");
    assert!(frame(&a, 80, 24).contains("Case 1"));
}

#[test]
fn reload_reads_a_moving_ai_map_again() {
    let dir = temp_dir("reloadmap");
    let file = dir.join("t.map");
    std::fs::write(
        &file,
        "type octile\nheight 4\nwidth 6\nmap\n......\n......\n......\n......\n",
    )
    .unwrap();
    let s = skyroute_core::load::open(&file).unwrap();
    let mut a = App::new(s, Some(file.clone())).unwrap();
    std::fs::write(
        &file,
        "type octile\nheight 4\nwidth 6\nmap\n..@...\n..@...\n..@...\n......\n",
    )
    .unwrap();
    let _ = dispatch(&mut a, Action::Reload);
    assert!(a.message().is_none(), "{:?}", a.message());
    assert!(
        a.rules()
            .static_obstacles()
            .is_restricted_cell(a.scenario().grid.id(2, 3))
    );
}

#[test]
fn zoom_and_pan_start_from_the_fitted_scale_and_the_view_follows_the_cursor() {
    let mut a = app("case1.toml");
    let fit = a.layout().fit_sy;
    assert_eq!(fit, 2, "30 rows in 80 x 24: two grid rows per terminal row");
    update(&mut a, Action::Move(Dir::East));
    assert_eq!(a.view().zoom, Some(fit), "panning does not zoom");
    update(&mut a, Action::Fit);
    update(&mut a, Action::Zoom(false));
    assert_eq!(
        a.view().zoom,
        None,
        "zooming out of the fitted view stays fitted"
    );
    update(&mut a, Action::Zoom(true));
    assert_eq!(a.view().zoom, Some(1));
    update(&mut a, Action::ToggleInspect);
    for _ in 0..29 {
        update(&mut a, Action::Move(Dir::East));
    }
    let lay = a.layout();
    let vis_cols = (lay.map.width as u32 - 2) / 2;
    let (ox, _) = a.view().origin;
    assert!(
        ox <= a.cursor().0 && a.cursor().0 < ox + vis_cols,
        "cursor {:?} outside from {ox}",
        a.cursor()
    );
}

#[test]
fn the_inspector_knows_the_start_gate() {
    let mut a = app("case1.toml");
    keys(&mut a, "i");
    let f = frame(&a, 120, 40);
    assert!(f.contains("expanded: G 0.00"), "{f}");
}

#[test]
fn without_a_terminal_the_ui_says_so_and_points_to_plan_and_render() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_skyroute"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(std::process::Stdio::null())
        .output()
        .expect("the binary runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("needs a terminal"), "{err}");
    assert!(
        err.contains("skyroute plan") && err.contains("skyroute render"),
        "{err}"
    );
    assert!(
        !out.stdout.contains(&0x1b) && !out.stderr.contains(&0x1b),
        "escape codes: {:?} {err:?}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn a_tick_carries_the_time_spent_animating_not_the_time_idle() {
    use skyroute::ui::{FRAME, FrameClock, MAX_TICK};
    use std::time::{Duration, Instant};
    let t0 = Instant::now();
    let at = |s: f64| t0 + Duration::from_secs_f64(s);
    let mut clock = FrameClock::default();
    // Idle for 85 s: no ticks.
    assert_eq!(clock.tick(false, at(0.0)), None);
    assert_eq!(clock.tick(false, at(85.0)), None);
    // Space: the first tick carries nothing, the next a frame.
    assert_eq!(clock.tick(true, at(85.0)), Some(Duration::ZERO));
    assert_eq!(clock.tick(true, at(85.0) + FRAME), Some(FRAME));
    // Paused for 20 s, resumed: nothing again.
    assert_eq!(clock.tick(false, at(86.0)), None);
    assert_eq!(clock.tick(true, at(106.0)), Some(Duration::ZERO));
    // A stall while animating is cut to MAX_TICK.
    assert_eq!(clock.tick(true, at(116.0)), Some(MAX_TICK));

    // Through the app: idle, then Space and the loop's first tick; the
    // flight starts at t = 0.
    let mut a = app("case1.toml");
    let mut clock = FrameClock::default();
    assert_eq!(clock.tick(a.is_animating(), at(0.0)), None);
    update(&mut a, Action::TogglePlay);
    let dt = clock.tick(a.is_animating(), at(20.0)).expect("playing");
    update(&mut a, Action::Tick(dt));
    assert_eq!(a.playback().unwrap().sim().now(), 0.0);
    let dt = clock.tick(a.is_animating(), at(21.0)).unwrap();
    update(&mut a, Action::Tick(dt));
    let t = a.playback().unwrap().sim().now();
    assert!(t > 0.0 && t <= 8.0 * MAX_TICK.as_secs_f64(), "{t}");
}

/// A decoded key as the key table has it (Ctrl held or not).
fn key_of(k: &ratatui::crossterm::event::KeyEvent) -> Key {
    Key {
        code: k.code,
        ctrl: k
            .modifiers
            .contains(ratatui::crossterm::event::KeyModifiers::CONTROL),
    }
}

/// The keys a decoder gives for bytes fed at `t`.
fn decode(d: &mut skyroute::ui::input::Decoder, bytes: &[u8], t: std::time::Instant) -> Vec<Key> {
    d.feed(bytes, t);
    let mut keys = Vec::new();
    while let Some(k) = d.next_key() {
        keys.push(key_of(&k));
    }
    keys
}

#[test]
fn unfinished_sequences_end_after_the_escape_timeout_and_swallow_no_key() {
    use ratatui::crossterm::event::KeyCode;
    use skyroute::ui::input::{Decoder, ESCAPE_TIMEOUT};
    use std::time::Instant;
    let q = Key {
        code: KeyCode::Char('q'),
        ctrl: false,
    };
    let ctrl_c = Key {
        code: KeyCode::Char('c'),
        ctrl: true,
    };
    let esc = Key {
        code: KeyCode::Esc,
        ctrl: false,
    };
    // The three that wedged crossterm's parser (the paste marker is a
    // whole sequence: dropped at once), and a few more.
    for seq in [
        &b"\x1b[<"[..],
        b"\x1b[?",
        b"\x1b[200~",
        b"\x1b[<35;10",
        b"\x1b[1;",
        b"\xe2\x82",
    ] {
        let t = Instant::now();
        let later = t + ESCAPE_TIMEOUT;
        let mut d = Decoder::new();
        assert!(decode(&mut d, seq, t).is_empty(), "{seq:?}");
        let whole = seq == b"\x1b[200~";
        assert_eq!(d.deadline(), (!whole).then_some(later), "{seq:?}");
        // A control inside is the key it is, at once.
        assert_eq!(decode(&mut d, b"\x03", t), [ctrl_c], "{seq:?}");
        // A key after the timeout is that key.
        assert_eq!(decode(&mut d, b"q", later), [q], "{seq:?}");
        assert!(!d.is_pending() && d.deadline().is_none(), "{seq:?}");
        // Esc inside starts a new sequence, a lone Esc is Esc in time.
        assert!(decode(&mut d, seq, t).is_empty());
        assert!(decode(&mut d, b"\x1b", t).is_empty());
        d.expire(later);
        assert_eq!(d.next_key().map(|k| key_of(&k)), Some(esc), "{seq:?}");
    }
}

#[test]
fn the_byte_of_ctrl_c_quits_in_every_mode() {
    // Raw mode turns isig off: Ctrl-C is the byte 0x03, not SIGINT.
    let t = std::time::Instant::now();
    let keys = decode(&mut skyroute::ui::input::Decoder::new(), b"\x03", t);
    for mode in [Mode::Normal, Mode::Inspect, Mode::Help] {
        assert_eq!(lookup(mode, keys[0]), Some(Action::Quit), "{mode:?}");
    }
}

#[test]
fn keys_decode_and_sequences_that_are_no_key_are_dropped_whole() {
    use ratatui::crossterm::event::KeyCode;
    use skyroute::ui::input::Decoder;
    use std::time::Instant;
    let code = |code| Key { code, ctrl: false };
    let ch = |c| code(KeyCode::Char(c));
    let t = Instant::now();
    let mut d = Decoder::new();
    assert_eq!(
        decode(
            &mut d,
            b"aQ \r\x1b[A\x1bOB\x1b[1;5C\x1b[D\x1b[3~\x1b[15~\x03",
            t
        ),
        [
            ch('a'),
            ch('Q'),
            ch(' '),
            code(KeyCode::Enter),
            code(KeyCode::Up),
            code(KeyCode::Down),
            Key {
                code: KeyCode::Right,
                ctrl: true
            },
            code(KeyCode::Left),
            code(KeyCode::Delete),
            code(KeyCode::F(5)),
            Key {
                code: KeyCode::Char('c'),
                ctrl: true
            },
        ]
    );
    // A mouse report, a device report, a paste marker, a colour query's
    // reply form with an intermediate: nothing, and `q` after each.
    assert_eq!(
        decode(
            &mut d,
            b"\x1b[<0;12;7Mq\x1b[?2026;2$yq\x1b[200~q\x1b[201~q\x1b[2 qq",
            t
        ),
        [ch('q'), ch('q'), ch('q'), ch('q'), ch('q')]
    );
    // UTF-8, whole or split across reads; a stray continuation byte is
    // dropped.
    assert_eq!(decode(&mut d, "é".as_bytes(), t), [ch('é')]);
    assert!(decode(&mut d, b"\xe2\x9c", t).is_empty());
    assert_eq!(decode(&mut d, b"\x88\x80q", t), [ch('✈'), ch('q')]);
    // Two Escs in a row: one now, one in time.
    assert_eq!(decode(&mut d, b"\x1b\x1b", t), [code(KeyCode::Esc)]);
    assert!(d.is_pending());
}

#[test]
fn a_long_sequence_is_read_to_its_end_without_being_kept() {
    use skyroute::ui::input::{Decoder, MAX_SEQUENCE};
    use std::time::Instant;
    let t = Instant::now();
    let mut d = Decoder::new();
    let mut bytes = b"\x1b[".to_vec();
    bytes.extend(std::iter::repeat_n(b'1', 100 * MAX_SEQUENCE));
    bytes.extend(b"Aq");
    let keys = decode(&mut d, &bytes, t);
    assert_eq!(keys.len(), 1, "{keys:?}");
    assert_eq!(keys[0].code, ratatui::crossterm::event::KeyCode::Char('q'));
}

proptest::proptest! {
    #![proptest_config(crate::support::proptest_config(512, 8192))]

    /// Whatever bytes came before, Ctrl-C comes out at once, and after the
    /// escape timeout the decoder holds nothing and `q` is `q`.
    #[test]
    fn no_bytes_wedge_the_decoder(bytes in proptest::collection::vec(
        // Any byte, or one that means something in a sequence.
        proptest::prop_oneof![
            proptest::prelude::any::<u8>(),
            proptest::sample::select(b"\x1b[O<?;:0129~ $AMmu\x03\x18\x1a\x7f\xe2\x82".to_vec()),
        ],
        0..64,
    )) {
        use ratatui::crossterm::event::KeyCode;
        use skyroute::ui::input::{Decoder, ESCAPE_TIMEOUT};
        use std::time::Instant;
        let t = Instant::now();
        let mut d = Decoder::new();
        decode(&mut d, &bytes, t);
        let keys = decode(&mut d, b"\x03", t);
        proptest::prop_assert_eq!(
            keys.last().copied(),
            Some(Key { code: KeyCode::Char('c'), ctrl: true }),
            "{:?}", keys
        );
        d.expire(t + ESCAPE_TIMEOUT);
        while d.next_key().is_some() {}
        proptest::prop_assert!(!d.is_pending() && d.deadline().is_none());
        let keys = decode(&mut d, b"q", t + ESCAPE_TIMEOUT);
        proptest::prop_assert_eq!(keys, vec![Key { code: KeyCode::Char('q'), ctrl: false }]);
    }
}

#[test]
fn playback_logs_each_conflict_in_red_when_it_begins() {
    use skyroute::ui::app::EventKind;
    let mut a = app("head_on.toml");
    update(&mut a, Action::TogglePlay);
    // 25 s at x8: t = 200, before the loss of separation (242 s).
    update(&mut a, Action::Tick(std::time::Duration::from_secs(25)));
    assert!(
        a.events().iter().all(|e| e.kind != EventKind::Conflict),
        "{:?}",
        a.events()
    );
    // 10 s more: t = 280, in it.
    update(&mut a, Action::Tick(std::time::Duration::from_secs(10)));
    let conflicts: Vec<_> = a
        .events()
        .iter()
        .filter(|e| e.kind == EventKind::Conflict)
        .collect();
    assert_eq!(conflicts.len(), 1, "{:?}", a.events());
    assert!(
        conflicts[0].text.contains("separation HEAD1"),
        "{:?}",
        conflicts[0]
    );
    // Drawn in the alarm colour, in the log and in the flight's block.
    let t = terminal(&a, UNICODE, 120, 40);
    let buf = t.backend().buffer();
    let text = buffer_text(buf);
    let red = Color::Rgb(RESTRICTED_RGB.0, RESTRICTED_RGB.1, RESTRICTED_RGB.2);
    for needle in ["conflict: separation HEAD1", "conflicts 1, 0 ahead"] {
        let (row, line) = text
            .lines()
            .enumerate()
            .find(|(_, l)| l.contains(needle))
            .unwrap_or_else(|| panic!("no `{needle}` in\n{text}"));
        let col = line[..line.find(needle).unwrap()].chars().count() as u16;
        assert_eq!(buf[(col, row as u16)].fg, red, "{needle}");
    }
}

#[test]
fn closing_the_help_returns_to_the_mode_it_was_opened_from() {
    for (keys, back) in [("?", Mode::Normal), ("i?", Mode::Inspect)] {
        let mut a = app("case1.toml");
        skyroute::ui::replay(&mut a, &parse_keys(keys).unwrap());
        assert_eq!(a.mode(), Mode::Help, "{keys}");
        for close in ["?", "<esc>"] {
            let mut b = app("case1.toml");
            skyroute::ui::replay(&mut b, &parse_keys(&format!("{keys}{close}")).unwrap());
            assert_eq!(b.mode(), back, "{keys} then {close}");
        }
    }
}
