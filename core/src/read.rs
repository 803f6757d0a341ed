//! Reading the files the library loads, with an error that names them.

use crate::error::Error;
use std::path::Path;

/// Reads a file whole; the error names it.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, Error> {
    std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })
}
