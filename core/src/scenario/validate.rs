//! Validation: every value of a scenario file checked against what it must
//! be, and the domain types built from the file types. A check that fails
//! names the field by its path ([`At`]).

use super::file::*;
use super::map_layer::parse_map;
use super::path::{At, Invalid};
use super::{
    Aircraft, CostWeights, Limits, MAX_CELL_NMI, MAX_EXTENT_NMI, MAX_GRID_SIDE, MAX_SPEED_KT,
    MAX_TIME_SLOTS, MAX_WEIGHT, MIN_CELL_NMI, Scenario, SearchSettings, Update,
};
use crate::model::airspace::{Area, AreaKind, Grid, Motion, Traffic, Weather};
use crate::model::geometry::{Rect, Shape, Vec2, polygon_area, v2};
use crate::model::moves::Neighborhood;
use crate::model::polygon::polygon_self_intersects;

/// A number as a message shows it: in full where that is short, else in
/// scientific notation (1e300, not 301 digits).
fn shown(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-6..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

pub(super) fn finite(at: &At, x: f64) -> Result<f64, Invalid> {
    if x.is_finite() {
        Ok(x)
    } else {
        at.err(format!("expected a finite number, found {}", shown(x)))
    }
}

pub(super) fn positive(at: &At, x: f64) -> Result<f64, Invalid> {
    finite(at, x)?;
    if x > 0.0 {
        Ok(x)
    } else {
        at.err(format!(
            "expected a number greater than 0, found {}",
            shown(x)
        ))
    }
}

pub(super) fn non_negative(at: &At, x: f64) -> Result<f64, Invalid> {
    finite(at, x)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        at.err(format!(
            "expected a number of at least 0, found {}",
            shown(x)
        ))
    }
}

pub(super) fn point(at: &At, p: P2) -> Result<Vec2, Invalid> {
    finite(&at.index(0), p[0])?;
    finite(&at.index(1), p[1])?;
    Ok(v2(p[0], p[1]))
}

pub(super) struct ShapeIn<'a> {
    rect: &'a Option<FileRect>,
    circle: &'a Option<FileCircle>,
    polygon: &'a Option<Vec<P2>>,
    cells: &'a Option<Vec<[u32; 2]>>,
}

pub(super) fn shape(at: &At, s: ShapeIn<'_>, grid: &Grid) -> Result<Shape, Invalid> {
    let given: Vec<&str> = [
        ("rect", s.rect.is_some()),
        ("circle", s.circle.is_some()),
        ("polygon", s.polygon.is_some()),
        ("cells", s.cells.is_some()),
    ]
    .into_iter()
    .filter_map(|(k, present)| present.then_some(k))
    .collect();
    match given[..] {
        [] => {
            return at.err("expected one shape (rect, circle, polygon or cells), found none");
        }
        [_] => {}
        [first, second, ..] => {
            return at.key(second).err(format!(
                "expected one shape (rect, circle, polygon or cells), found both {first} and {second}"
            ));
        }
    }
    if let Some(r) = s.rect {
        let at = at.key("rect");
        let min = point(&at.key("min"), r.min)?;
        let max = point(&at.key("max"), r.max)?;
        if !(max.x > min.x && max.y > min.y) {
            return at.key("max").err(format!(
                "expected max greater than min on both axes, found min [{}, {}] and max [{}, {}]",
                min.x, min.y, max.x, max.y
            ));
        }
        return Ok(Shape::Rect(Rect { min, max }));
    }
    if let Some(c) = s.circle {
        let at = at.key("circle");
        let center = point(&at.key("center"), c.center)?;
        let radius = positive(&at.key("radius_nmi"), c.radius_nmi)?;
        return Ok(Shape::Circle { center, radius });
    }
    if let Some(poly) = s.polygon {
        let at = at.key("polygon");
        if poly.len() < 3 {
            return at.err(format!(
                "expected a polygon of at least 3 points, found {}",
                poly.len()
            ));
        }
        let pts = poly
            .iter()
            .enumerate()
            .map(|(i, p)| point(&at.index(i), *p))
            .collect::<Result<Vec<_>, _>>()?;
        if polygon_area(&pts).abs() <= 1e-12 {
            return at
                .err("expected a polygon with an area, found one whose points are all on a line");
        }
        if polygon_self_intersects(&pts) {
            return at.err("expected a simple polygon, found one whose edges cross");
        }
        return Ok(Shape::Polygon(pts));
    }
    let cells = s.cells.as_ref().expect("one shape is given");
    let at = at.key("cells");
    if cells.is_empty() {
        return at.err("expected at least one [col, row] cell, found none");
    }
    for (i, c) in cells.iter().enumerate() {
        if c[0] >= grid.cols || c[1] >= grid.rows {
            return at.index(i).err(format!(
                "expected a cell [col, row] with col < {} and row < {}, found [{}, {}]",
                grid.cols, grid.rows, c[0], c[1]
            ));
        }
    }
    Ok(Shape::Cells {
        cells: cells.clone(),
        cell_nmi: grid.cell_nmi,
    })
}

/// Whether a shape has any point in the rectangle.
/// A heading in `[0, 360)` degrees (`rem_euclid` alone may give 360 for
/// a tiny negative heading).
fn heading_in_circle(h: f64) -> f64 {
    let h = h.rem_euclid(360.0);
    if h >= 360.0 { 0.0 } else { h }
}

/// Checks a grid's values: sides of 1 to [`MAX_GRID_SIDE`] cells, cells of
/// [`MIN_CELL_NMI`] to [`MAX_CELL_NMI`], an area at most
/// [`MAX_EXTENT_NMI`] across. Shared by the file's validation and
/// [`crate::rules::CompiledAirspace::compile`], for a grid set in code.
pub(super) fn grid_values(root: &At, grid: &Grid) -> Result<(), Invalid> {
    let g = root.key("grid");
    for (k, v) in [("cols", grid.cols), ("rows", grid.rows)] {
        if !(1..=MAX_GRID_SIDE).contains(&v) {
            return g.key(k).err(format!(
                "expected a whole number of cells from 1 to {MAX_GRID_SIDE}, found {v}"
            ));
        }
    }
    let cell = finite(&g.key("cell_nmi"), grid.cell_nmi)?;
    if !(MIN_CELL_NMI..=MAX_CELL_NMI).contains(&cell) {
        return g.key("cell_nmi").err(format!(
            "expected a cell size from {MIN_CELL_NMI} to {MAX_CELL_NMI} nmi, found {}",
            shown(cell)
        ));
    }
    let across = grid.cols.max(grid.rows) as f64 * cell;
    if across > MAX_EXTENT_NMI {
        return g.key("cell_nmi").err(format!(
            "expected an area at most {MAX_EXTENT_NMI} nmi across (the Earth's circumference), \
             found {} cells of {cell} nmi = {across} nmi",
            grid.cols.max(grid.rows)
        ));
    }
    Ok(())
}

/// Checks the values of a query that the rules rely on: gates inside the
/// grid, a speed above 0 and at most [`MAX_SPEED_KT`], a finite initial
/// heading, Amax from 0 to 180 degrees, Dmax and the separation at least
/// 0, weights from 0 to [`MAX_WEIGHT`], a time step above 0 and 1 to
/// [`MAX_TIME_SLOTS`] time slots. With these bounds every route cost is a
/// finite number far from overflow, and the rounding of a turn or a
/// deviation costs well under 1e-6. Shared by the file's validation and
/// [`crate::rules::Rules::on`], for a scenario changed in code.
pub(super) fn query_values(
    root: &At,
    grid: &Grid,
    aircraft: &Aircraft,
    limits: &Limits,
    cost: &CostWeights,
    search: &SearchSettings,
) -> Result<(), Invalid> {
    let a = root.key("aircraft");
    for (k, p) in [("start", aircraft.start), ("goal", aircraft.goal)] {
        finite(&a.key(k).index(0), p.x)?;
        finite(&a.key(k).index(1), p.y)?;
        if grid.cell_at(p).is_none() {
            let b = grid.bounds();
            return a.key(k).err(format!(
                "expected a gate inside the area [0, {}] x [0, {}] nmi, found [{}, {}]",
                b.max.x, b.max.y, p.x, p.y
            ));
        }
    }
    let speed = positive(&a.key("speed_kt"), aircraft.speed_kt)?;
    if speed > MAX_SPEED_KT {
        return a.key("speed_kt").err(format!(
            "expected a speed above 0 and at most {MAX_SPEED_KT} kt, found {}",
            shown(speed)
        ));
    }
    if let Some(h) = aircraft.initial_heading_deg {
        finite(&a.key("initial_heading_deg"), h)?;
    }
    let l = root.key("limits");
    let amax_deg = finite(&l.key("amax_deg"), limits.amax_deg)?;
    if !(0.0..=180.0).contains(&amax_deg) {
        return l.key("amax_deg").err(format!(
            "expected a turn limit from 0 to 180 degrees, found {}",
            shown(amax_deg)
        ));
    }
    if let Some(d) = limits.dmax_nmi {
        non_negative(&l.key("dmax_nmi"), d)?;
    }
    non_negative(&l.key("separation_nmi"), limits.separation_nmi)?;
    let c = root.key("cost");
    for (k, w) in [
        ("turn_weight", cost.turn_weight),
        ("deviation_weight", cost.deviation_weight),
    ] {
        non_negative(&c.key(k), w)?;
        if w > MAX_WEIGHT {
            return c.key(k).err(format!(
                "expected a weight from 0 to {MAX_WEIGHT:e}, found {w:e}"
            ));
        }
    }
    let s = root.key("search");
    positive(&s.key("time_step_s"), search.time_step_s)?;
    if !(1..=MAX_TIME_SLOTS).contains(&search.time_slots) {
        return s.key("time_slots").err(format!(
            "expected from 1 to {MAX_TIME_SLOTS} time slots, found {}",
            search.time_slots
        ));
    }
    Ok(())
}

pub(super) fn shape_meets_rect(s: &Shape, r: &Rect) -> bool {
    if !s.bbox().intersects(r) {
        return false;
    }
    let corners = [r.min, v2(r.max.x, r.min.y), r.max, v2(r.min.x, r.max.y)];
    let edge_touch = (0..4).any(|i| s.segment_distance(corners[i], corners[(i + 1) % 4]) <= 0.0);
    let inner_point = match s {
        Shape::Rect(x) => x.min,
        Shape::Circle { center, .. } => *center,
        Shape::Polygon(p) => p[0],
        Shape::Cells { .. } => return true, // validated to lie in the grid
    };
    edge_touch || r.contains(inner_point)
}

pub(super) fn weather(
    at: &At,
    w: &FileWeather,
    grid: &Grid,
    epoch_s: f64,
    n: usize,
) -> Result<Weather, Invalid> {
    let shape = shape(
        at,
        ShapeIn {
            rect: &w.rect,
            circle: &w.circle,
            polygon: &w.polygon,
            cells: &w.cells,
        },
        grid,
    )?;
    let velocity_kt = match w.velocity_kt {
        Some(v) => point(&at.key("velocity_kt"), v)?,
        None => Vec2::zeros(),
    };
    let margin_nmi = match w.margin_nmi {
        Some(m) => non_negative(&at.key("margin_nmi"), m)?,
        None => 0.0,
    };
    if velocity_kt == Vec2::zeros() && !shape_meets_rect(&shape, &grid.bounds().grown(margin_nmi)) {
        return at.err(
            "expected weather that reaches the area, found a static shape entirely outside it",
        );
    }
    Ok(Weather {
        name: w
            .name
            .clone()
            .unwrap_or_else(|| format!("weather {}", n + 1)),
        shape,
        velocity_kt,
        margin_nmi,
        epoch_s,
    })
}

pub(super) fn traffic(
    at: &At,
    t: &FileTraffic,
    epoch_s: f64,
    n: usize,
) -> Result<Traffic, Invalid> {
    let callsign = t
        .callsign
        .clone()
        .unwrap_or_else(|| format!("TFC{}", n + 1));
    let motion = match (&t.position, &t.track) {
        (Some(_), Some(_)) => {
            return at
                .key("track")
                .err("expected either position (with velocity_kt) or track, found both");
        }
        (None, None) => {
            return at.err("expected position (with velocity_kt) or track, found neither");
        }
        (Some(p), None) => Motion::Linear {
            position: point(&at.key("position"), *p)?,
            velocity_kt: match t.velocity_kt {
                Some(v) => point(&at.key("velocity_kt"), v)?,
                None => Vec2::zeros(),
            },
            epoch_s,
        },
        (None, Some(track)) => {
            if t.velocity_kt.is_some() {
                return at
                    .key("velocity_kt")
                    .err("expected no velocity_kt with a track (the track gives the motion)");
            }
            let at = at.key("track");
            if track.is_empty() {
                return at.err("expected at least one [x, y, t_s] point, found none");
            }
            let mut pts = Vec::with_capacity(track.len());
            for (i, p) in track.iter().enumerate() {
                let at = at.index(i);
                for (k, x) in p.iter().enumerate() {
                    finite(&at.index(k), *x)?;
                }
                if let Some(&(_, prev)) = pts.last()
                    && p[2] <= prev
                {
                    return at.index(2).err(format!(
                        "expected track times that increase, found {} after {}",
                        p[2], prev
                    ));
                }
                pts.push((v2(p[0], p[1]), p[2]));
            }
            Motion::Track(pts)
        }
    };
    Ok(Traffic { callsign, motion })
}

impl Scenario {
    pub(super) fn from_file(f: FileScenario) -> Result<Scenario, Invalid> {
        let s = Scenario::values_from_file(f)?;
        s.gates_clear()?;
        Ok(s)
    }

    /// [`Scenario::from_file`] but for the gates' clearance of areas and
    /// weather: every value checked, as code that changed a scenario relies
    /// on (the world in force in flight may have weather over a gate).
    pub(super) fn values_from_file(f: FileScenario) -> Result<Scenario, Invalid> {
        let root = At::default();
        // Grid.
        let grid = Grid {
            cols: f.grid.cols,
            rows: f.grid.rows,
            cell_nmi: f.grid.cell_nmi,
        };
        grid_values(&root, &grid)?;
        let mut restricted = Vec::new();
        let mut weather_list = Vec::new();
        if let Some(map) = &f.grid.map {
            let [hash, tilde] = parse_map(&root.key("grid").key("map"), map, &grid)?;
            if !hash.is_empty() {
                restricted.push(Area {
                    name: "map".into(),
                    kind: AreaKind::Restricted,
                    shape: Shape::Cells {
                        cells: hash,
                        cell_nmi: grid.cell_nmi,
                    },
                });
            }
            if !tilde.is_empty() {
                weather_list.push(Weather {
                    name: "map".into(),
                    shape: Shape::Cells {
                        cells: tilde,
                        cell_nmi: grid.cell_nmi,
                    },
                    velocity_kt: Vec2::zeros(),
                    margin_nmi: 0.0,
                    epoch_s: 0.0,
                });
            }
        }
        // Aircraft, limits, cost, search.
        let a = root.key("aircraft");
        let aircraft = Aircraft {
            start: point(&a.key("start"), f.aircraft.start)?,
            goal: point(&a.key("goal"), f.aircraft.goal)?,
            speed_kt: f.aircraft.speed_kt,
            initial_heading_deg: f.aircraft.initial_heading_deg,
        };
        let limits = Limits {
            amax_deg: f.limits.amax_deg,
            dmax_nmi: f.limits.dmax_nmi,
            separation_nmi: f.limits.separation_nmi,
        };
        let cost = CostWeights {
            turn_weight: f.cost.turn_weight,
            deviation_weight: f.cost.deviation_weight,
        };
        let s = root.key("search");
        let neighborhood = Neighborhood::try_from(f.search.neighborhood)
            .or_else(|e| s.key("neighborhood").err(e))?;
        let given_step = f.search.time_step_s;
        let search = SearchSettings {
            neighborhood,
            time_step_s: given_step.unwrap_or(1.0),
            time_slots: f.search.time_slots,
        };
        query_values(&root, &grid, &aircraft, &limits, &cost, &search)?;
        let mut aircraft = aircraft;
        aircraft.initial_heading_deg = aircraft.initial_heading_deg.map(heading_in_circle);
        let mut search = search;
        if given_step.is_none() {
            search.time_step_s = Scenario::default_time_step_s(grid.cell_nmi, aircraft.speed_kt);
            // A speed so near 0 (5e-324 kt) that the time to fly half a
            // cell overflows to infinity.
            if !search.time_step_s.is_finite() {
                return a.key("speed_kt").err(format!(
                    "expected a speed at which half a cell takes a finite time (the default \
                     search.time_step_s), found {:e} kt",
                    aircraft.speed_kt
                ));
            }
        }
        // Obstacles.
        let area_bounds = grid.bounds();
        for (i, r) in f.restricted.iter().enumerate() {
            let at = root.key("restricted").index(i);
            let shape = shape(
                &at,
                ShapeIn {
                    rect: &r.rect,
                    circle: &r.circle,
                    polygon: &r.polygon,
                    cells: &r.cells,
                },
                &grid,
            )?;
            if !shape_meets_rect(&shape, &area_bounds) {
                return at
                    .err("expected an area that overlaps the grid, found one entirely outside it");
            }
            restricted.push(Area {
                name: r.name.clone().unwrap_or_else(|| format!("area {}", i + 1)),
                kind: r.kind,
                shape,
            });
        }
        for (i, w) in f.weather.iter().enumerate() {
            weather_list.push(weather(&root.key("weather").index(i), w, &grid, 0.0, i)?);
        }
        let traffic_list = f
            .traffic
            .iter()
            .enumerate()
            .map(|(i, t)| traffic(&root.key("traffic").index(i), t, 0.0, i))
            .collect::<Result<Vec<_>, _>>()?;
        let mut updates = Vec::new();
        for (i, u) in f.update.iter().enumerate() {
            let at = root.key("update").index(i);
            let at_s = non_negative(&at.key("at_s"), u.at_s)?;
            let weather = match &u.weather {
                Some(ws) => Some(
                    ws.iter()
                        .enumerate()
                        .map(|(k, w)| weather(&at.key("weather").index(k), w, &grid, at_s, k))
                        .collect::<Result<Vec<_>, _>>()?,
                ),
                None => None,
            };
            let traffic = match &u.traffic {
                Some(ts) => Some(
                    ts.iter()
                        .enumerate()
                        .map(|(k, t)| traffic(&at.key("traffic").index(k), t, at_s, k))
                        .collect::<Result<Vec<_>, _>>()?,
                ),
                None => None,
            };
            updates.push(Update {
                at_s,
                weather,
                traffic,
            });
        }
        updates.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
        let scenario = Scenario {
            name: f.name,
            description: f.description,
            grid,
            aircraft,
            limits,
            cost,
            search,
            restricted,
            weather: weather_list,
            traffic: traffic_list,
            updates,
        };
        Ok(scenario)
    }

    /// Whether the gates' cell centres are clear of every area, and of the
    /// weather at t = 0: the route starts and ends there.
    fn gates_clear(&self) -> Result<(), Invalid> {
        let (grid, scenario) = (self.grid, self);
        let (start, goal) = (self.aircraft.start, self.aircraft.goal);
        let root = At::default();
        let a = root.key("aircraft");
        for (k, p) in [("start", start), ("goal", goal)] {
            let centre = grid.centre(grid.cell_at(p).expect("values_from_file checked the gates"));
            if let Some(area) = scenario.area_at(centre) {
                return a.key(k).err(format!(
                    "expected a gate outside every area, found its cell centre [{}, {}] in {} area `{}`",
                    centre.x,
                    centre.y,
                    area.kind.as_str(),
                    area.name
                ));
            }
            if let Some(w) = scenario.weather.iter().find(|w| w.covers(centre, 0.0)) {
                return a.key(k).err(format!(
                    "expected a gate clear of weather at t = 0, found its cell centre [{}, {}] in weather `{}`",
                    centre.x, centre.y, w.name
                ));
            }
        }
        Ok(())
    }
}
