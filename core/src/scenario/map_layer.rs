//! The map layer of a scenario file: rows of `.`, `#` and `~` drawn as text,
//! read into the cells of the restricted area and of the weather they mark.

use super::path::{At, Invalid};
use crate::model::airspace::Grid;

/// Reads the map layer: rows of `.`, `#` and `~`, northernmost first. Blank
/// lines are skipped and text after white space on a row is a comment.
/// Returns the `#` cells and the `~` cells, as `[col, row]`.
pub(super) fn parse_map(at: &At, map: &str, grid: &Grid) -> Result<[Vec<[u32; 2]>; 2], Invalid> {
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
