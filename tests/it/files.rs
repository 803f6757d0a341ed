//! The files the program reads and writes, as a careless or hostile user
//! leaves them (issue 19): the UI's save against planted symlinks,
//! read-only files, FIFOs and directories; the reader against FIFOs,
//! devices, directories and files over the input limit.
//!
//! A test that a regression could leave blocked (a FIFO opened for reading)
//! runs under a watchdog, which fails it after a minute instead of hanging
//! the suite; nothing is timed.

use skyroute::ui::app::App;
use skyroute::ui::{Action, dispatch, save_atomic};
use skyroute_core::load::MAX_INPUT_MIB_VAR;
use skyroute_core::scenario::Scenario;
use std::os::unix::fs::{FileTypeExt, PermissionsExt, symlink};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::mpsc;
use std::time::Duration;

/// How long the watchdog waits before it calls a call blocked.
const WATCHDOG: Duration = Duration::from_secs(60);

/// A fresh, empty folder for one test.
fn fresh_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("skyroute-files-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn case1_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/case1.toml"))
        .unwrap()
}

/// A new FIFO in `dir`.
fn mkfifo(dir: &Path, name: &str) -> PathBuf {
    let path = dir.join(name);
    let status = Command::new("mkfifo").arg(&path).status();
    assert!(
        status.expect("mkfifo runs").success(),
        "mkfifo {}",
        path.display()
    );
    path
}

/// A file that holds `old\n`, with this mode.
fn old_file(dir: &Path, name: &str, mode: u32) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, "old\n").unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(mode)).unwrap();
    p
}

fn mode(path: &Path) -> u32 {
    std::fs::symlink_metadata(path)
        .unwrap()
        .permissions()
        .mode()
        & 0o7777
}

/// The names of a folder's entries, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs `f` on a thread of its own; fails if it has not returned within
/// the watchdog's minute (a call blocked on a FIFO, say), and passes on a
/// panic of `f`.
fn within_watchdog<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    let thread = std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(v) => v,
        Err(mpsc::RecvTimeoutError::Disconnected) => match thread.join() {
            Err(panic) => std::panic::resume_unwind(panic),
            Ok(()) => unreachable!("the thread sends before it ends"),
        },
        Err(mpsc::RecvTimeoutError::Timeout) => {
            panic!("{what} has not returned after {WATCHDOG:?}: it blocks")
        }
    }
}

/// The binary, run from the repository's root, with `env` set; killed and
/// failed if it has not exited within the watchdog's minute.
fn skyroute(args: &[&str], env: &[(&str, &str)]) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_skyroute"))
        .args(args)
        .env_remove(MAX_INPUT_MIB_VAR)
        .envs(env.iter().copied())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let pid = child.id();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(out) => out.unwrap(),
        Err(_) => {
            let _ = Command::new("kill").arg("-9").arg(pid.to_string()).status();
            panic!("skyroute {args:?} has not exited after {WATCHDOG:?}: it blocks");
        }
    }
}

/// Asserts that a message names the path and says what was wrong.
#[track_caller]
fn says(msg: &str, path: &Path, what: &str) {
    assert!(
        msg.contains(&path.display().to_string()),
        "no path in: {msg}"
    );
    assert!(msg.contains(what), "no `{what}` in: {msg}");
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

// Saving.

#[test]
fn a_save_cannot_be_turned_against_a_file_elsewhere_by_planted_links() {
    // A shared folder the attacker can write, and the victim's file elsewhere.
    let root = fresh_dir("attack");
    let shared = root.join("shared");
    let home = root.join("home");
    std::fs::create_dir_all(&shared).unwrap();
    std::fs::create_dir_all(&home).unwrap();
    let victim = home.join("precious");
    std::fs::write(&victim, "the victim's data\n").unwrap();

    // The attacker plants a link at every temporary name the old scheme
    // (`.NAME.tmpPID`) predicted for this process and the ones around it.
    let target = shared.join("scenario.saved.toml");
    let me = std::process::id();
    for pid in me.saturating_sub(50)..=me + 50 {
        symlink(
            &victim,
            shared.join(format!(".scenario.saved.toml.tmp{pid}")),
        )
        .unwrap();
    }
    let planted = names(&shared);

    let text = case1_text();
    save_atomic(&target, &text).expect("the save goes to a fresh name");
    assert_eq!(
        std::fs::read_to_string(&victim).unwrap(),
        "the victim's data\n",
        "the victim's file was overwritten through a planted link"
    );
    assert!(std::fs::symlink_metadata(&target).unwrap().is_file());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), text);
    // The links are the attacker's to remove; the save left nothing else.
    let mut expected = planted.clone();
    expected.push("scenario.saved.toml".into());
    expected.sort();
    assert_eq!(names(&shared), expected, "a temporary file was left");

    // The attacker now makes the target itself a link to the victim's file:
    // the save is refused, naming the path; the link and the file stay.
    std::fs::remove_file(&target).unwrap();
    symlink(&victim, &target).unwrap();
    let e = save_atomic(&target, &text).unwrap_err().to_string();
    says(&e, &target, "symbolic link");
    assert_eq!(
        std::fs::read_to_string(&victim).unwrap(),
        "the victim's data\n"
    );
    assert!(std::fs::symlink_metadata(&target).unwrap().is_symlink());
    assert_eq!(std::fs::read_link(&target).unwrap(), victim);
}

#[test]
fn saving_to_a_symlink_is_refused_and_leaves_link_and_file() {
    let dir = fresh_dir("symlink");
    let real = dir.join("real.toml");
    std::fs::write(&real, "old\n").unwrap();
    let link = dir.join("link.toml");
    symlink("real.toml", &link).unwrap();
    let e = save_atomic(&link, "new\n").unwrap_err();
    let msg = e.to_string();
    says(&msg, &link, "symbolic link");
    assert_eq!(std::fs::read_to_string(&real).unwrap(), "old\n");
    assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("real.toml"));
    assert_eq!(names(&dir), ["link.toml", "real.toml"]);
}

#[test]
fn saving_over_a_read_only_file_is_refused_and_leaves_it() {
    let dir = fresh_dir("readonly");
    let target = old_file(&dir, "ro.toml", 0o444);
    // Refused even for root, who could write it: the mode says read-only.
    let msg = save_atomic(&target, "new\n").unwrap_err().to_string();
    says(&msg, &target, "read-only");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
    assert_eq!(mode(&target), 0o444);
    assert_eq!(names(&dir), ["ro.toml"], "a temporary file was left");
}

#[test]
fn saving_to_a_fifo_or_a_folder_is_refused_naming_the_path() {
    let dir = fresh_dir("special");
    let fifo = mkfifo(&dir, "pipe.toml");
    let target = fifo.clone();
    let msg = within_watchdog("saving to a FIFO", move || {
        save_atomic(&target, "new\n").unwrap_err().to_string()
    });
    says(&msg, &fifo, "FIFO");
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );

    let folder = dir.join("folder.toml");
    std::fs::create_dir(&folder).unwrap();
    let msg = save_atomic(&folder, "new\n").unwrap_err().to_string();
    says(&msg, &folder, "directory");
    assert!(folder.is_dir());

    let dev = Path::new("/dev/null");
    let msg = save_atomic(dev, "new\n").unwrap_err().to_string();
    says(&msg, dev, "device");
    assert_eq!(names(&dir), ["folder.toml", "pipe.toml"]);
}

#[test]
fn a_save_keeps_the_permissions_of_the_file_it_replaces() {
    let dir = fresh_dir("perms");
    let target = old_file(&dir, "team.toml", 0o640);
    save_atomic(&target, "new\n").unwrap();
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "new\n");
    assert_eq!(mode(&target), 0o640);

    // A new file gets what `File::create` gives (the umask's), not the
    // temporary file's owner-only mode.
    let fresh = dir.join("fresh.toml");
    save_atomic(&fresh, "new\n").unwrap();
    let reference = dir.join("reference");
    std::fs::File::create(&reference).unwrap();
    assert_eq!(mode(&fresh), mode(&reference));
}

#[test]
fn every_save_failure_names_the_path_and_the_ui_says_so() {
    let dir = fresh_dir("names");
    let missing = dir.join("no-such-folder").join("s.toml");
    let msg = save_atomic(&missing, "x").unwrap_err().to_string();
    assert!(msg.contains(&missing.display().to_string()), "{msg}");

    let target = old_file(&dir, "ro.toml", 0o400);
    let s = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/case1.toml"))
        .unwrap();
    let mut a = App::new(s, None).unwrap();
    a.set_save_path(target.clone());
    let _ = dispatch(&mut a, Action::Save);
    let shown = a.message().unwrap();
    says(shown, &target, "save failed");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "old\n");
}

// Reading.

/// Runs the binary and asserts bad input: exit code 2, and a message that
/// names the path and says `what`.
#[track_caller]
fn refused(args: &[&str], env: &[(&str, &str)], path: &Path, what: &str) {
    let out = skyroute(args, env);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    says(&err, path, what);
}

#[test]
fn a_fifo_as_the_scenario_is_refused_at_once() {
    let dir = fresh_dir("readfifo");
    let fifo = mkfifo(&dir, "fifo");
    refused(&["plan", fifo.to_str().unwrap()], &[], &fifo, "FIFO");
    // A `.map` goes through the same reader.
    let map = mkfifo(&dir, "fifo.map");
    refused(&["plan", map.to_str().unwrap()], &[], &map, "FIFO");
}

#[test]
fn reloading_a_fifo_in_the_ui_says_why_and_does_not_freeze() {
    let dir = fresh_dir("reloadfifo");
    let fifo = mkfifo(&dir, "s.toml");
    let source = fifo.clone();
    let shown = within_watchdog("`L` on a FIFO", move || {
        let s = Scenario::from_toml("case1.toml", skyroute_core::CASE1_TOML).unwrap();
        let mut a = App::new(s, Some(source)).unwrap();
        let _ = dispatch(&mut a, Action::Reload);
        a.message().unwrap().to_string()
    });
    says(&shown, &fifo, "FIFO");
    assert!(shown.contains("kept the current scenario"), "{shown}");
}

#[test]
fn devices_and_folders_as_the_scenario_are_refused() {
    // /dev/zero would be read until memory ran out.
    let zero = Path::new("/dev/zero");
    refused(&["plan", "/dev/zero"], &[], zero, "character device");
    refused(
        &["render", "scenarios"],
        &[],
        Path::new("scenarios"),
        "directory",
    );
}

#[test]
fn a_file_over_the_input_limit_is_refused_before_it_is_read() {
    let dir = fresh_dir("big");
    let sparse = |name: &str, mib: u64| {
        let p = dir.join(name);
        let f = std::fs::File::create(&p).unwrap();
        f.set_len(mib * 1024 * 1024).unwrap();
        p
    };
    // 65 MiB that take no disk: the size, the limit and how to raise it.
    let big = sparse("big.toml", 65);
    let args = ["plan", big.to_str().unwrap()];
    refused(&args, &[], &big, "has 68157440 bytes (65.0 MiB)");
    refused(&args, &[], &big, "more than the input limit of 64 MiB");
    refused(
        &args,
        &[],
        &big,
        "set SKYROUTE_MAX_INPUT_MIB to a larger number",
    );

    // The variable moves the limit: case 1 with a comment of 2 MiB is
    // refused at 1 MiB and plans at 3; a `.map` is held to it too.
    let padded = dir.join("padded.toml");
    let comment = "x".repeat(2 * 1024 * 1024);
    std::fs::write(&padded, format!("{}\n# {comment}\n", case1_text())).unwrap();
    let args = ["plan", padded.to_str().unwrap()];
    refused(
        &args,
        &[(MAX_INPUT_MIB_VAR, "1")],
        &padded,
        "limit of 1 MiB",
    );
    let out = skyroute(&args, &[(MAX_INPUT_MIB_VAR, "3")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let map = sparse("big.map", 2);
    let args = ["plan", map.to_str().unwrap()];
    refused(&args, &[(MAX_INPUT_MIB_VAR, "1")], &map, "limit of 1 MiB");

    // A value that is not a number of MiB is bad input, and says so.
    for bad in ["0", "-1", "lots", "1.5"] {
        let out = skyroute(
            &["plan", "scenarios/case1.toml"],
            &[(MAX_INPUT_MIB_VAR, bad)],
        );
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains(&format!("{MAX_INPUT_MIB_VAR}: ")), "{err}");
        assert!(err.contains(&format!("`{bad}`")), "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
