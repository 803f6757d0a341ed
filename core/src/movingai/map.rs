//! `.map` files: a Moving AI map read as a scenario.

use super::{FormatError, SPEED_KT, err, lines, load_scen, read_text};
use crate::error::Error;
use crate::model::airspace::{Area, AreaKind, CellId, Grid};
use crate::model::geometry::{Shape, v2};
use crate::model::moves::Neighborhood;
use crate::scenario::{Aircraft, CostWeights, Limits, MAX_GRID_SIDE, Scenario, SearchSettings};
use std::path::{Path, PathBuf};

/// Whether a map character is passable: `.` and `G`; everything else
/// (`@`, `O`, `T`, `S`, `W`, ...) is blocked.
pub fn is_passable(ch: char) -> bool {
    matches!(ch, '.' | 'G')
}

/// The grid cell of the Moving AI cell `(x, y)` (`y` from the top).
/// `(x, y)` must be inside the grid.
#[inline]
pub fn cell_of(grid: &Grid, x: u32, y: u32) -> CellId {
    grid.id(x, grid.rows - 1 - y)
}

/// The Moving AI `(x, y)` of a grid cell.
#[inline]
pub fn xy_of(grid: &Grid, cell: CellId) -> (u32, u32) {
    let (c, r) = grid.col_row(cell);
    (c, grid.rows - 1 - r)
}

/// Reads a `.map` file into a scenario (see [`parse_map`]).
pub fn load_map(path: &Path) -> Result<Scenario, Error> {
    let (name, text) = read_text(path)?;
    let stem = path
        .file_name()
        .map(|f| f.to_string_lossy().trim_end_matches(".map").to_string())
        .unwrap_or_else(|| name.clone());
    let mut s = parse_map(&name, &text)?;
    s.name = stem;
    Ok(s)
}

/// Reads a `.map` file as a scenario, with its gates from the last (the
/// longest) query of the `.map.scen` beside it that has a path, if there is
/// one (else both gates on the first free cell).
pub fn load_map_with_gates(path: &Path) -> Result<Scenario, Error> {
    let mut s = load_map(path)?;
    let scen = PathBuf::from(format!("{}.scen", path.display()));
    if scen.exists() {
        let queries = load_scen(&scen)?;
        if let Some(q) = queries.iter().rev().find(|q| !q.expects_no_path()) {
            let g = s.grid;
            let blocked = blocked_cells(&s);
            q.check(&g, |x, y| blocked[cell_of(&g, x, y) as usize])
                .map_err(|e| FormatError {
                    file: scen.display().to_string(),
                    line: q.line,
                    field: Some(e.field.to_string()),
                    message: e.message,
                })?;
            s.aircraft.start = g.centre(cell_of(&g, q.start_x, q.start_y));
            s.aircraft.goal = g.centre(cell_of(&g, q.goal_x, q.goal_y));
            s.description = Some(format!(
                "{} line {}: optimal length {}",
                scen.display(),
                q.line,
                q.optimal
            ));
        }
    }
    Ok(s)
}

/// Whether each cell (by id) is blocked, in a scenario read from a map.
fn blocked_cells(s: &Scenario) -> Vec<bool> {
    let mut blocked = vec![false; s.grid.cell_count()];
    for a in &s.restricted {
        if let Shape::Cells { cells, .. } = &a.shape {
            for &[c, r] in cells {
                blocked[s.grid.id(c, r) as usize] = true;
            }
        }
    }
    blocked
}

/// Reads the text of a `.map` file (`file` names it in errors, and names
/// the scenario) into a scenario: 1 nmi cells, the blocked cells as one
/// restricted area named `map`, 8 directions, Amax = 180, no Dmax, no turn
/// or deviation cost, no weather or traffic. The aircraft's gates are put
/// at the first free cell; a query sets its own start and goal on the rules.
pub fn parse_map(file: &str, text: &str) -> Result<Scenario, Error> {
    let mut it = lines(text);
    let mut kind: Option<(usize, String)> = None;
    let mut height: Option<u32> = None;
    let mut width: Option<u32> = None;
    let mut map_line = None;
    let mut last_line = 0;
    for (n, line) in it.by_ref() {
        last_line = n;
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else {
            continue;
        };
        let value = words.next();
        if key == "map" && value.is_none() {
            map_line = Some(n);
            break;
        }
        let Some(value) = value else {
            return err(
                file,
                n,
                format!(
                    "expected a header line `type`, `height`, `width` or `map`, found `{line}`"
                ),
            );
        };
        if let Some(extra) = words.next() {
            return err(
                file,
                n,
                format!("expected one value after `{key}`, found also `{extra}`"),
            );
        }
        let side = |what: &str| -> Result<u32, FormatError> {
            match value.parse::<u32>() {
                Ok(v) if (1..=MAX_GRID_SIDE).contains(&v) => Ok(v),
                _ => err(
                    file,
                    n,
                    format!(
                        "expected the {what} in cells, a whole number from 1 to {MAX_GRID_SIDE}, found `{value}`"
                    ),
                ),
            }
        };
        match key {
            "type" if kind.is_none() => kind = Some((n, value.to_string())),
            "height" if height.is_none() => height = Some(side("height")?),
            "width" if width.is_none() => width = Some(side("width")?),
            "type" | "height" | "width" => {
                return err(file, n, format!("expected one `{key}` line, found another"));
            }
            _ => {
                return err(
                    file,
                    n,
                    format!(
                        "expected a header line `type`, `height`, `width` or `map`, found `{key}`"
                    ),
                );
            }
        }
    }
    let Some(map_line) = map_line else {
        return err(
            file,
            last_line.max(1),
            "expected a `map` line after the header, found the end of the file",
        );
    };
    match &kind {
        Some((_, t)) if t == "octile" => {}
        Some((n, t)) => {
            return err(
                file,
                *n,
                format!("expected `type octile`, found `type {t}`"),
            );
        }
        None => return err(file, map_line, "expected a `type octile` line before `map`"),
    }
    let Some(height) = height else {
        return err(file, map_line, "expected a `height` line before `map`");
    };
    let Some(width) = width else {
        return err(file, map_line, "expected a `width` line before `map`");
    };
    let grid = Grid {
        cols: width,
        rows: height,
        cell_nmi: 1.0,
    };
    let mut blocked = Vec::new();
    let mut first_free = None;
    let mut y = 0u32;
    last_line = map_line;
    for (n, line) in it.by_ref() {
        last_line = n;
        let mut x = 0u32;
        for ch in line.chars() {
            if x < width {
                let row = height - 1 - y;
                if is_passable(ch) {
                    first_free.get_or_insert((x, row));
                } else {
                    blocked.push([x, row]);
                }
            }
            x += 1;
        }
        if x != width {
            return err(
                file,
                n,
                format!(
                    "expected {width} cells in map row {} (width), found {x}",
                    y + 1
                ),
            );
        }
        y += 1;
        if y == height {
            break;
        }
    }
    if y < height {
        // At the end of the file: the line after the last one if that ends
        // in a line end, else the last one.
        let end = last_line + usize::from(text.ends_with('\n'));
        return err(
            file,
            end,
            format!("expected {height} map rows (height), found {y}"),
        );
    }
    for (n, line) in it {
        if !line.trim().is_empty() {
            return err(
                file,
                n,
                format!(
                    "expected the end of the map after {height} rows (height), found more text"
                ),
            );
        }
    }
    let Some((fc, fr)) = first_free else {
        return err(
            file,
            map_line + 1,
            "expected at least one free cell ('.' or 'G') for the gates, found none",
        );
    };
    let gate = v2(fc as f64 + 0.5, fr as f64 + 0.5);
    let mut restricted = Vec::new();
    if !blocked.is_empty() {
        restricted.push(Area {
            name: "map".into(),
            kind: AreaKind::Restricted,
            shape: Shape::Cells {
                cells: blocked,
                cell_nmi: grid.cell_nmi,
            },
        });
    }
    Ok(Scenario {
        name: file.to_string(),
        description: Some(format!("Moving AI Lab map {file}")),
        grid,
        aircraft: Aircraft {
            start: gate,
            goal: gate,
            speed_kt: SPEED_KT,
            initial_heading_deg: None,
        },
        limits: Limits {
            amax_deg: 180.0,
            dmax_nmi: None,
            separation_nmi: 0.0,
        },
        cost: CostWeights {
            turn_weight: 0.0,
            deviation_weight: 0.0,
        },
        search: SearchSettings {
            neighborhood: Neighborhood::N8,
            time_step_s: Scenario::default_time_step_s(grid.cell_nmi, SPEED_KT),
            time_slots: 1,
        },
        restricted,
        weather: Vec::new(),
        traffic: Vec::new(),
        updates: Vec::new(),
    })
}
