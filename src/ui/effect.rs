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

/// Writes a file atomically, never through a link, and only over a
/// regular file the user may write; on any failure the file that was there
/// is left as it was, and the error names the path.
///
/// - The text goes to a new temporary file beside the target, created
///   new-only (`O_EXCL`: a planted file or link at its name is an error,
///   never followed) under an unpredictable name, by `tempfile`; it is
///   synced, then renamed over the target (a rename replaces a name, and
///   never writes through a link put there meanwhile).
/// - A target that is a symbolic link is refused: writing through it is
///   what a link planted in a shared folder would ask for. Save to the file
///   it names, or to another name.
/// - A target that is read-only (no write permission in its mode, even for
///   root) or that the user may not write is refused; so is a directory, a
///   FIFO, a device or a socket.
/// - The new file keeps the mode of the one it replaces; a new file gets
///   the mode `File::create` gives (0666 less the umask).
pub fn save_atomic(path: &Path, text: &str) -> io::Result<()> {
    save(path, text).map_err(|e| io::Error::new(e.kind(), format!("{}: {e}", path.display())))
}

/// [`save_atomic`], with errors that do not name the path yet.
fn save(path: &Path, text: &str) -> io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(io::ErrorKind::InvalidInput, "the save path names no file")
    })?;
    let permissions = match std::fs::symlink_metadata(path) {
        Ok(meta) => Some(writable_target(path, &meta)?),
        Err(e) if e.kind() == io::ErrorKind::NotFound => None,
        Err(e) => return Err(e),
    };
    let mut builder = tempfile::Builder::new();
    let prefix = format!(".{}.", name.to_string_lossy());
    builder.prefix(&prefix).suffix(".tmp");
    // The temporary file is the owner's only (tempfile's 0600) until it has
    // the mode of the file it replaces; a new file is created as
    // `File::create` would (0666 less the umask).
    #[cfg(unix)]
    if permissions.is_none() {
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(|e| {
        io::Error::new(
            e.kind(),
            format!("cannot create a temporary file beside it: {e}"),
        )
    })?;
    // Dropped on any error below, `tmp` removes itself.
    tmp.write_all(text.as_bytes())?;
    if let Some(p) = permissions {
        tmp.as_file().set_permissions(p)?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    // The rename is durable once the folder is synced; the save has
    // happened either way, so a folder that cannot be synced is no error.
    #[cfg(unix)]
    let _ = std::fs::File::open(dir).and_then(|d| d.sync_all());
    Ok(())
}

/// Checks that an existing target may be replaced, and returns its
/// permissions for the new file: a regular file, not a link, not read-only,
/// that the user may open for writing. The file is opened (without
/// following a link, without waiting on a FIFO, and without changing it)
/// so that the OS answers whether it may be written, and so that the type
/// and mode are those of the file opened, not of what the name held
/// before.
fn writable_target(path: &Path, meta: &std::fs::Metadata) -> io::Result<std::fs::Permissions> {
    let refuse = |why: String| io::Error::new(io::ErrorKind::InvalidInput, why);
    if meta.file_type().is_symlink() {
        let to = std::fs::read_link(path).map_or(String::new(), |t| format!(" to {}", t.display()));
        return Err(refuse(format!(
            "is a symbolic link{to}, which a save does not follow: save to the file it names, or to another name"
        )));
    }
    let regular = |meta: &std::fs::Metadata| {
        if meta.is_file() {
            Ok(())
        } else {
            Err(refuse(format!(
                "is {}, not a regular file: save to another name",
                skyroute_core::load::file_kind(meta.file_type())
            )))
        }
    };
    regular(meta)?;
    if meta.permissions().readonly() {
        return Err(io::Error::new(
            io::ErrorKind::PermissionDenied,
            "is read-only: make it writable, or save to another name",
        ));
    }
    let mut options = std::fs::OpenOptions::new();
    options.write(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
    }
    let opened = options.open(path).map_err(|e| match e.kind() {
        io::ErrorKind::PermissionDenied => io::Error::new(
            e.kind(),
            "cannot be written by this user: save to another name",
        ),
        _ => e,
    })?;
    let meta = opened.metadata()?;
    regular(&meta)?;
    Ok(meta.permissions())
}
