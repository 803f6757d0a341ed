//! Performing effects: the UI's file I/O, done for `update` by the event
//! loop (and by `replay`, the same way), with the outcome sent back as an
//! action.

use super::action::{Action, Effect};
use std::io::{self, Write};
use std::ops::ControlFlow;
use std::path::Path;

/// Does what an effect asks, and returns the action that tells `update` how
/// it went; [`Effect::Quit`] breaks instead.
pub(super) fn perform(effect: Effect) -> ControlFlow<(), Action> {
    ControlFlow::Continue(match effect {
        Effect::Save(path, text) => {
            let result = save_atomic(&path, &text).map_err(|e| e.to_string());
            Action::Saved(path, result)
        }
        Effect::Reload(path) => Action::Loaded(
            skyroute_core::load::open(&path)
                .map(Box::new)
                .map_err(|e| e.to_string()),
        ),
        Effect::Quit => return ControlFlow::Break(()),
    })
}

/// Writes a file atomically: a temporary file beside it, then a rename, so
/// a failed save never damages the file that was there.
pub fn save_atomic(path: &Path, text: &str) -> io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::other("the save path names no file"))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
