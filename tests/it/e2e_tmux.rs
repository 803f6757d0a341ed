//! The real binary in a real terminal, as a person uses it: tmux runs a
//! shell, the shell runs `skyroute`, keys are sent and the pane is read.
//! CI installs tmux (`.ci/run`); without it these tests fail and say so.

use std::process::Command;
use std::thread::sleep;
use std::time::{Duration, Instant};

struct Session(String);

impl Session {
    fn tmux(&self, args: &[&str]) -> String {
        let out = Command::new("tmux")
            .arg("-u")
            .args(args)
            .output()
            .expect("tmux runs");
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    fn send(&self, keys: &[&str]) {
        let mut args = vec!["send-keys", "-t", &self.0];
        args.extend_from_slice(keys);
        self.tmux(&args);
    }

    fn screen(&self) -> String {
        self.tmux(&["capture-pane", "-p", "-t", &self.0])
    }

    /// Waits until the pane shows `what` and has stopped changing (a frame
    /// reaches tmux in pieces: the first may show before the rest is
    /// drawn), and returns the pane.
    fn wait_for(&self, what: &str) -> String {
        self.wait_until(&format!("showed `{what}`"), |s| s.contains(what))
    }

    /// Waits until the pane no longer shows `what` and has stopped
    /// changing.
    fn wait_gone(&self, what: &str) -> String {
        self.wait_until(&format!("stopped showing `{what}`"), |s| !s.contains(what))
    }

    fn wait_until(&self, said: &str, done: impl Fn(&str) -> bool) -> String {
        let t = Instant::now();
        let mut last = String::new();
        loop {
            let s = self.screen();
            if done(&s) && s == last {
                return s;
            }
            last = s.clone();
            if t.elapsed() > Duration::from_secs(20) {
                panic!("the pane never {said}; it shows:\n{s}");
            }
            sleep(Duration::from_millis(100));
        }
    }

    /// A tmux format of the pane, such as `#{alternate_on}`.
    fn format(&self, f: &str) -> String {
        self.tmux(&["display-message", "-p", "-t", &self.0, f])
            .trim()
            .to_string()
    }

    /// Waits until the pane shows `what`, changing or not (an animated
    /// frame never stops changing), and returns the pane.
    fn wait_seen(&self, what: &str) -> String {
        let t = Instant::now();
        loop {
            let s = self.screen();
            if s.contains(what) {
                return s;
            }
            if t.elapsed() > Duration::from_secs(20) {
                panic!("the pane never showed `{what}`; it shows:\n{s}");
            }
            sleep(Duration::from_millis(50));
        }
    }

    /// Sends bytes as the terminal would (`send-keys -H`, in hex).
    fn send_bytes(&self, bytes: &[u8]) {
        let hex: Vec<String> = bytes.iter().map(|b| format!("{b:02x}")).collect();
        let mut args = vec!["send-keys", "-t", &self.0, "-H"];
        args.extend(hex.iter().map(String::as_str));
        self.tmux(&args);
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .args(["kill-session", "-t", &self.0])
            .output();
    }
}

/// The inside of the map's frame: the columns between the first two `│`
/// of each row.
fn map_of(screen: &str) -> String {
    screen
        .lines()
        .filter_map(|l| {
            let mut parts = l.split('│');
            parts.next()?;
            parts.next().map(|m| format!("{m}\n"))
        })
        .collect()
}

/// A shell in a new tmux session, 100 x 32.
fn shell(tag: &str) -> Session {
    if Command::new("tmux").arg("-V").output().is_err() {
        panic!("tmux is not installed: `apt-get install -y tmux` (CI's .ci/run does)");
    }
    let name = format!("skyroute-e2e-{tag}-{}", std::process::id());
    let s = Session(name.clone());
    s.tmux(&[
        "new-session",
        "-d",
        "-s",
        &name,
        "-x",
        "100",
        "-y",
        "32",
        "-e",
        "LANG=C.UTF-8",
        "-e",
        "PS1=$ ",
        "bash",
        "--norc",
        "--noprofile",
    ]);
    s.wait_for("$");
    s
}

#[test]
fn a_person_opens_changes_amax_and_quits() {
    let s = shell("amax");
    let bin = env!("CARGO_BIN_EXE_skyroute");
    // From another folder: the default scenario is embedded.
    s.send(&[&format!("cd / && {bin}"), "Enter"]);
    let first = s.wait_for("Amax 45°");
    // The map is there: the gates, an area and the route.
    assert!(first.contains("30 x 30 cells of 2 nmi"), "{first}");
    for glyph in ['S', 'G', '█', '▓', '●'] {
        assert!(first.contains(glyph), "no `{glyph}` on the map:\n{first}");
    }
    let map_before = map_of(&first);
    assert!(map_before.contains('●') && !map_before.contains('╌'));
    // Amax -5 twice: a new value, a replan, a new route (at 40 degrees
    // the route changes too little to show at this size).
    s.send(&["a"]);
    s.wait_for("Amax 40°");
    s.send(&["a"]);
    let after = s.wait_for("Amax 35°");
    assert!(
        after.contains("Amax -5: cost"),
        "the replan is logged:\n{after}"
    );
    let map_after = map_of(&after);
    assert_ne!(map_before, map_after, "the route changed:\n{after}");
    assert!(
        map_after.contains('╌'),
        "the previous route is drawn faintly:\n{after}"
    );
    // q quits and the shell is back, the screen restored. (What is typed
    // before the terminal is the shell's again may go to the UI, or be
    // dropped as the terminal leaves raw mode: wait for the UI to go.)
    s.send(&["q"]);
    s.wait_gone("30 x 30 cells");
    s.send(&["echo shell-is-back-$?", "Enter"]);
    let end = s.wait_for("shell-is-back-0");
    assert!(
        !end.contains("30 x 30 cells"),
        "the alternate screen was left:\n{end}"
    );
}

/// The terminal UI of case 1 with its notes emptied, so that the first
/// use of the inspector indexes past their end and panics: run by
/// [`a_panic_in_the_ui_gives_the_terminal_back`] in tmux (ignored
/// otherwise).
#[test]
#[ignore = "run in a terminal by a_panic_in_the_ui_gives_the_terminal_back"]
fn panicking_ui() {
    let s =
        skyroute_core::scenario::Scenario::from_toml("case1", skyroute_core::scenario::CASE1_TOML)
            .expect("case 1");
    let mut app = skyroute::ui::app::App::new(s, None).expect("an app");
    app.forget_notes();
    let look = skyroute::ui::theme::Look {
        ascii: false,
        color: skyroute::ui::theme::ColorMode::None,
    };
    skyroute::ui::run(app, look).expect("the terminal");
    unreachable!("the inspector panics first");
}

/// The terminal's line editing and echo as `stty` has them: `icanon echo`
/// in a shell's usual (cooked) mode, `-icanon -echo` in raw mode.
fn modes(s: &Session, tag: &str) -> String {
    let cmd = format!(
        r"stty -a | grep -Eo -- '(^| )-?(icanon|echo)( |;|$)' | tr -d ' ;\n'; echo ' <-modes-{tag}'"
    );
    s.send(&[&cmd, "Enter"]);
    // (The output's line ends with the tag; the typed command's with a quote.)
    let pane = s.wait_for(&format!("<-modes-{tag}\n"));
    let line = pane
        .lines()
        .find(|l| l.ends_with(&format!(" <-modes-{tag}")))
        .unwrap_or_else(|| panic!("no modes in:\n{pane}"));
    let got = line.trim_end_matches(&format!(" <-modes-{tag}"));
    got.replace("icanon", "icanon ").trim().to_string()
}

#[test]
fn a_panic_in_the_ui_gives_the_terminal_back() {
    let s = shell("panic");
    let me = std::env::current_exe().expect("the test binary");
    let before = modes(&s, "before");
    assert_eq!(before, "icanon echo", "a shell's terminal to begin with");
    s.send(&["clear", "Enter"]);
    let run = format!(
        "{} --ignored --exact e2e_tmux::panicking_ui --nocapture",
        me.display()
    );
    s.send(&[&run, "Enter"]);
    s.wait_for("Amax 45°");
    s.send(&["i"]);
    let end = s.wait_for("panicked");
    assert!(
        !end.contains("Amax 45°"),
        "the alternate screen was left:\n{end}"
    );
    // Cooked mode and echo are back: what is typed shows, Enter runs it.
    assert_eq!(modes(&s, "after"), "icanon echo", "raw mode was left");
}

/// The UI of case 1, started in the session's shell from `/`.
fn open_case1(s: &Session) -> String {
    let bin = env!("CARGO_BIN_EXE_skyroute");
    s.send(&[&format!("cd / && {bin}"), "Enter"]);
    s.wait_for("Amax 45°")
}

/// Sends `key` until the UI is gone (a key that arrives within the
/// escape timeout of an unfinished sequence may end it, as a terminal's
/// key would), at most five times; then [`shell_is_back`].
fn quit_with(s: &Session, key: &str) {
    let mut gone = false;
    for _ in 0..5 {
        sleep(Duration::from_millis(300));
        s.send(&[key]);
        let t = Instant::now();
        while t.elapsed() < Duration::from_secs(2) {
            if !s.screen().contains("30 x 30 cells") {
                gone = true;
                break;
            }
            sleep(Duration::from_millis(100));
        }
        if gone {
            break;
        }
    }
    assert!(gone, "`{key}` never quit:\n{}", s.screen());
    shell_is_back(s);
}

/// Checks that the shell is back, off the alternate screen, and that the
/// UI exited 0.
fn shell_is_back(s: &Session) {
    s.send(&["echo shell-is-back-$?", "Enter"]);
    s.wait_for("shell-is-back-0");
    assert_eq!(
        s.format("#{alternate_on}"),
        "0",
        "the alternate screen is still on"
    );
}

/// The first line of the pane that holds `prefix`, from it on.
fn line_of(screen: &str, prefix: &str) -> Option<String> {
    screen
        .lines()
        .find_map(|l| l.find(prefix).map(|i| l[i..].trim_end().to_string()))
}

#[test]
fn an_unfinished_mouse_report_neither_swallows_q_nor_stops_the_flight() {
    let s = shell("wedge-mouse");
    open_case1(&s);
    s.send(&["Space"]);
    s.wait_seen("playing");
    // The start of an SGR mouse report (ESC [ <), and no more of it.
    s.send_bytes(b"\x1b[<");
    // The flight goes on: the clock moves.
    sleep(Duration::from_millis(200));
    let clock = line_of(&s.wait_seen("playing"), "Flight");
    sleep(Duration::from_millis(600));
    let later = s.wait_seen("playing");
    assert_ne!(
        line_of(&later, "Flight"),
        clock,
        "the flight stopped:\n{later}"
    );
    quit_with(&s, "q");
}

/// Opens case 1, sends `bytes` as the terminal would, and quits with `key`.
fn after_bytes_quit_with(tag: &str, bytes: &[u8], key: &str) {
    let s = shell(tag);
    open_case1(&s);
    s.send_bytes(bytes);
    quit_with(&s, key);
}

#[test]
fn an_unfinished_private_report_does_not_swallow_ctrl_c() {
    // The start of a DEC private report (ESC [ ?), as a storm of keys
    // typed it.
    after_bytes_quit_with("wedge-private", b"\x1b[?", "C-c");
}

#[test]
fn a_paste_that_never_ends_does_not_swallow_esc() {
    // A bracketed paste's start marker (ESC [ 200 ~), without its end.
    after_bytes_quit_with("wedge-paste", b"\x1b[200~", "Escape");
}

#[test]
fn ctrl_c_inside_an_unfinished_sequence_quits_at_once() {
    let s = shell("wedge-ctrl-c");
    open_case1(&s);
    // ESC [ < then Ctrl-C, in one write: the control is not part of the
    // sequence.
    s.send_bytes(b"\x1b[<\x03");
    s.wait_gone("30 x 30 cells");
    shell_is_back(&s);
}

/// A folder of its own for a test's files.
fn scratch(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("skyroute-e2e-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The process whose parent is `parent`, from /proc.
fn child_of(parent: u32) -> Option<u32> {
    std::fs::read_dir("/proc").ok()?.find_map(|e| {
        let pid: u32 = e.ok()?.file_name().to_str()?.parse().ok()?;
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
        // pid (comm) state ppid ...: comm may hold spaces, so split after ')'.
        let ppid: u32 = stat
            .rsplit_once(')')?
            .1
            .split_whitespace()
            .nth(1)?
            .parse()
            .ok()?;
        (ppid == parent).then_some(pid)
    })
}

/// Starts case 1 under a shell script that notes the terminal's modes,
/// plays the flight, sends `signal` to the UI while it animates, and
/// checks what the terminal got back: the same modes (`stty -g`), the
/// normal screen, the cursor shown, and the exit of a process the signal
/// ended (128 + its number, as the shell reports it).
fn a_signal_while_animating_gives_the_terminal_back(signal: &str, number: i32) {
    let tag = format!("signal-{}", signal.to_lowercase());
    let s = shell(&tag);
    let dir = scratch(&tag);
    let bin = env!("CARGO_BIN_EXE_skyroute");
    let script = format!(
        r#"ulimit -c 0
echo $$ > "{dir}/pid"
before=$(stty -g)
"{bin}"
rc=$?
after=$(stty -g)
if [ "$before" = "$after" ]; then same=same; else same=changed; fi
echo "left-ui exit=$rc modes-$same $(stty -a | tr ' ;' '\n\n' | grep -Ex -- '-?(icanon|echo|isig)' | tr '\n' ' ')"
"#,
        dir = dir.display()
    );
    std::fs::write(dir.join("run.sh"), script).unwrap();
    s.send(&[&format!("cd {} && sh run.sh", dir.display()), "Enter"]);
    s.wait_for("Amax 45°");
    s.send(&["Space"]);
    s.wait_seen("playing");
    assert_eq!(
        s.format("#{alternate_on}"),
        "1",
        "the UI is on the alternate screen"
    );
    let sh: u32 = std::fs::read_to_string(dir.join("pid"))
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let ui = child_of(sh).expect("the UI's process");
    let killed = Command::new("kill")
        .args([&format!("-{signal}"), &ui.to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let pane = s.wait_for("left-ui exit=");
    let line = line_of(&pane, "left-ui").unwrap();
    let words: Vec<&str> = line.split_whitespace().collect();
    assert!(
        words.contains(&"modes-same")
            && ["icanon", "echo", "isig"].iter().all(|m| words.contains(m)),
        "the terminal's modes are not those it had: {line}\n{pane}"
    );
    assert!(
        line.contains(&format!("exit={}", 128 + number)),
        "not the exit of a process the signal ended: {line}"
    );
    assert_eq!(
        s.format("#{alternate_on}"),
        "0",
        "the alternate screen is still on:\n{pane}"
    );
    assert_eq!(s.format("#{cursor_flag}"), "1", "the cursor is hidden");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigterm_while_animating_gives_the_terminal_back() {
    a_signal_while_animating_gives_the_terminal_back("TERM", 15);
}

#[test]
fn sighup_while_animating_gives_the_terminal_back() {
    a_signal_while_animating_gives_the_terminal_back("HUP", 1);
}

#[test]
fn sigint_while_animating_gives_the_terminal_back() {
    a_signal_while_animating_gives_the_terminal_back("INT", 2);
}

#[test]
fn sigquit_while_animating_gives_the_terminal_back() {
    a_signal_while_animating_gives_the_terminal_back("QUIT", 3);
}

#[test]
fn without_a_terminal_for_its_output_the_ui_says_so_and_exits_2() {
    let s = shell("no-tty-out");
    let dir = scratch("no-tty-out");
    let bin = env!("CARGO_BIN_EXE_skyroute");
    s.send(&[
        &format!("cd {} && {bin} > out; echo ui-exit-$?", dir.display()),
        "Enter",
    ]);
    let pane = s.wait_for("ui-exit-");
    assert!(pane.contains("ui-exit-2"), "{pane}");
    assert!(pane.contains("needs a terminal"), "{pane}");
    let out = std::fs::read(dir.join("out")).unwrap();
    assert!(out.is_empty(), "it wrote to stdout: {out:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_flight_starts_from_zero_however_long_the_ui_sat_idle() {
    let s = shell("idle");
    open_case1(&s);
    // Idle, then play and pause at once: the flight has barely moved.
    sleep(Duration::from_secs(3));
    s.send(&["Space", "Space"]);
    let pane = s.wait_for("x8  paused");
    let clock = line_of(&pane, "Flight").expect("the flight's line");
    assert!(
        clock.starts_with("Flight  t 0:00 /"),
        "the idle time went into the flight: {clock}"
    );
    quit_with(&s, "q");
}
