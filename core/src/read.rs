//! Reading the files the library loads, with an error that names them:
//! regular files only, and no more than the input limit (the rules are
//! documented, and the constants re-exported, in [`crate::load`]).

use crate::error::Error;
use std::ffi::OsStr;
use std::fs::{File, FileType, Metadata};
use std::io::Read;
use std::path::Path;

/// The most a file the library reads may hold, in MiB, unless
/// [`MAX_INPUT_MIB_VAR`] says otherwise.
pub const DEFAULT_MAX_INPUT_MIB: u64 = 64;

/// The environment variable that sets the input limit: a whole number of
/// MiB from 1 to [`MAX_INPUT_MIB_CEILING`], read at each file.
pub const MAX_INPUT_MIB_VAR: &str = "SKYROUTE_MAX_INPUT_MIB";

/// The largest input limit [`MAX_INPUT_MIB_VAR`] may set, in MiB (1 TiB).
pub const MAX_INPUT_MIB_CEILING: u64 = 1 << 20;

const MIB: u64 = 1 << 20;

/// Reads a file whole, if it is a regular file no larger than the input
/// limit; the error names it.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, Error> {
    read_within(path, input_limit()?)
}

/// The input limit in bytes: [`MAX_INPUT_MIB_VAR`] MiB, else the default.
fn input_limit() -> Result<u64, Error> {
    let mib = match std::env::var_os(MAX_INPUT_MIB_VAR) {
        None => DEFAULT_MAX_INPUT_MIB,
        Some(v) => parse_mib(&v)?,
    };
    Ok(mib * MIB)
}

/// A value of [`MAX_INPUT_MIB_VAR`]: a whole number from 1 to the ceiling.
fn parse_mib(v: &OsStr) -> Result<u64, Error> {
    v.to_str()
        .and_then(|s| s.parse::<u64>().ok())
        .filter(|n| (1..=MAX_INPUT_MIB_CEILING).contains(n))
        .ok_or_else(|| Error::InputLimit {
            value: v.to_string_lossy().into_owned(),
            max_mib: MAX_INPUT_MIB_CEILING,
        })
}

/// Reads a file of at most `limit` bytes. Its kind and size are checked
/// before it is opened (opening a FIFO would wait for a writer), and again
/// on the opened file (the name may have been replaced in between); then at
/// most `limit + 1` bytes are read, for a file that grows or says it is
/// smaller than it is.
fn read_within(path: &Path, limit: u64) -> Result<Vec<u8>, Error> {
    let read_error = |source| Error::Read {
        path: path.to_path_buf(),
        source,
    };
    check(path, &std::fs::metadata(path).map_err(read_error)?, limit)?;
    let file = open(path).map_err(read_error)?;
    let meta = file.metadata().map_err(read_error)?;
    check(path, &meta, limit)?;
    // The size was checked against the limit, so it fits in memory.
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(read_error)?;
    if bytes.len() as u64 > limit {
        return Err(Error::TooLarge {
            path: path.to_path_buf(),
            size: None,
            limit,
        });
    }
    Ok(bytes)
}

/// Opens a file for reading without waiting: on unix with `O_NONBLOCK`, so
/// that a FIFO put in the checked file's place opens at once (and is then
/// refused); a regular file reads the same with or without it.
fn open(path: &Path) -> std::io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    options.open(path)
}

/// A regular file of at most `limit` bytes, or the error that says what it is.
fn check(path: &Path, meta: &Metadata, limit: u64) -> Result<(), Error> {
    if !meta.is_file() {
        return Err(Error::NotAFile {
            path: path.to_path_buf(),
            kind: file_kind(meta.file_type()),
        });
    }
    if meta.len() > limit {
        return Err(Error::TooLarge {
            path: path.to_path_buf(),
            size: Some(meta.len()),
            limit,
        });
    }
    Ok(())
}

/// What a file of this type is, as a noun phrase, the way
/// [`Error::NotAFile`] names it: `a regular file`, `a directory`, `a
/// symbolic link`, `a FIFO (named pipe)`, `a character device`, `a block
/// device`, `a socket`, or else `a special file`.
pub fn file_kind(t: FileType) -> &'static str {
    let mut kinds = vec![
        (t.is_file(), "a regular file"),
        (t.is_dir(), "a directory"),
        (t.is_symlink(), "a symbolic link"),
    ];
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        kinds.extend([
            (t.is_fifo(), "a FIFO (named pipe)"),
            (t.is_char_device(), "a character device"),
            (t.is_block_device(), "a block device"),
            (t.is_socket(), "a socket"),
        ]);
    }
    kinds
        .into_iter()
        .find_map(|(is, kind)| is.then_some(kind))
        .unwrap_or("a special file")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn fresh_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("skyroute-read-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_file_at_the_limit_reads_and_one_byte_more_does_not() {
        let dir = fresh_dir("limit");
        let p = dir.join("f");
        std::fs::write(&p, [b'x'; 100]).unwrap();
        assert_eq!(read_within(&p, 100).unwrap().len(), 100);
        let e = read_within(&p, 99).unwrap_err();
        assert!(
            matches!(
                e,
                Error::TooLarge {
                    size: Some(100),
                    limit: 99,
                    ..
                }
            ),
            "{e:?}"
        );
        let msg = e.to_string();
        assert!(msg.starts_with(&format!("{}: ", p.display())), "{msg}");
        assert!(
            msg.contains("100 bytes") && msg.contains(MAX_INPUT_MIB_VAR),
            "{msg}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A file that says it is empty and is not (as the files of /proc do)
    /// is read no further than the limit.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_file_that_understates_its_size_is_cut_at_the_limit() {
        let p = Path::new("/proc/self/status");
        assert_eq!(std::fs::metadata(p).unwrap().len(), 0);
        let e = read_within(p, 10).unwrap_err();
        assert!(
            matches!(
                e,
                Error::TooLarge {
                    size: None,
                    limit: 10,
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(read_within(p, 1 << 20).unwrap().len() > 10);
    }

    /// What `read_within` refused `p` as, with an error that names it.
    fn refused_as(p: &Path) -> &'static str {
        match read_within(p, MIB) {
            Err(e @ Error::NotAFile { kind, .. }) => {
                assert!(e.to_string().starts_with(&format!("{}: ", p.display())));
                kind
            }
            other => panic!("{}: expected NotAFile, found {other:?}", p.display()),
        }
    }

    #[test]
    fn directories_and_devices_are_refused_as_what_they_are() {
        let dir = fresh_dir("kinds");
        assert_eq!(refused_as(&dir), "a directory");
        #[cfg(unix)]
        {
            assert_eq!(refused_as(Path::new("/dev/zero")), "a character device");
            let fifo = dir.join("fifo");
            let made = std::process::Command::new("mkfifo").arg(&fifo).status();
            assert!(made.unwrap().success());
            // Refused before it is opened: with no writer, an open would wait.
            assert_eq!(refused_as(&fifo), "a FIFO (named pipe)");
            // And opened without waiting, had it been put there after the
            // check (a minute's watchdog fails the test, should it wait).
            let (tx, rx) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let is_file = open(&fifo).and_then(|f| f.metadata()).map(|m| m.is_file());
                let _ = tx.send(is_file);
            });
            let opened = rx.recv_timeout(std::time::Duration::from_secs(60));
            assert!(!opened.expect("the open waits").unwrap());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_limit_variable_takes_a_whole_number_of_mib() {
        assert_eq!(parse_mib(OsStr::new("1")).unwrap(), 1);
        assert_eq!(
            parse_mib(OsStr::new("1048576")).unwrap(),
            MAX_INPUT_MIB_CEILING
        );
        for bad in ["", "0", "-3", "1.5", "lots", " 2", "1048577"] {
            let e = parse_mib(OsStr::new(bad)).unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.starts_with(&format!("{MAX_INPUT_MIB_VAR}: "))
                    && msg.contains(&format!("`{bad}`")),
                "{msg}"
            );
        }
    }

    #[test]
    fn a_missing_file_is_a_read_error_that_names_it() {
        let p = Path::new("no/such/file.toml");
        let e = read_within(p, MIB).unwrap_err();
        assert!(matches!(e, Error::Read { .. }), "{e:?}");
        assert!(e.to_string().starts_with("no/such/file.toml: "));
    }
}
