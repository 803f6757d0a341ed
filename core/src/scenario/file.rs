//! The file format: serde types that mirror the TOML scenario file (unknown
//! keys and wrong types are errors), and the conversion of a scenario back
//! to them for writing.

use super::Scenario;
use crate::model::airspace::{AreaKind, Motion, Traffic, Weather};
use crate::model::geometry::{Shape, Vec2};
use serde::{Deserialize, Serialize};

pub(super) type P2 = [f64; 2];

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileScenario {
    pub(super) name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) description: Option<String>,
    pub(super) grid: FileGrid,
    pub(super) aircraft: FileAircraft,
    pub(super) limits: FileLimits,
    #[serde(default)]
    pub(super) cost: FileCost,
    #[serde(default)]
    pub(super) search: FileSearch,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) restricted: Vec<FileArea>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) weather: Vec<FileWeather>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) traffic: Vec<FileTraffic>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) update: Vec<FileUpdate>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileGrid {
    pub(super) cols: u32,
    pub(super) rows: u32,
    pub(super) cell_nmi: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) map: Option<String>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileAircraft {
    pub(super) start: P2,
    pub(super) goal: P2,
    pub(super) speed_kt: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) initial_heading_deg: Option<f64>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileLimits {
    pub(super) amax_deg: f64,
    /// A number, or absent for no limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) dmax_nmi: Option<f64>,
    #[serde(default = "default_separation")]
    pub(super) separation_nmi: f64,
}

pub(super) fn default_separation() -> f64 {
    5.0
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileCost {
    #[serde(default = "default_turn_weight")]
    pub(super) turn_weight: f64,
    #[serde(default = "default_deviation_weight")]
    pub(super) deviation_weight: f64,
}

pub(super) fn default_turn_weight() -> f64 {
    0.01
}
pub(super) fn default_deviation_weight() -> f64 {
    0.02
}

impl Default for FileCost {
    fn default() -> Self {
        FileCost {
            turn_weight: default_turn_weight(),
            deviation_weight: default_deviation_weight(),
        }
    }
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileSearch {
    #[serde(default = "default_neighborhood")]
    pub(super) neighborhood: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) time_step_s: Option<f64>,
    #[serde(default = "default_time_slots")]
    pub(super) time_slots: u32,
}

pub(super) fn default_neighborhood() -> u32 {
    16
}
pub(super) fn default_time_slots() -> u32 {
    8
}

impl Default for FileSearch {
    fn default() -> Self {
        FileSearch {
            neighborhood: default_neighborhood(),
            time_step_s: None,
            time_slots: default_time_slots(),
        }
    }
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileRect {
    pub(super) min: P2,
    pub(super) max: P2,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileCircle {
    pub(super) center: P2,
    pub(super) radius_nmi: f64,
}

/// The four ways to give a shape, as written out; exactly one is present.
#[derive(Default)]
pub(super) struct FileShapeFields {
    pub(super) rect: Option<FileRect>,
    pub(super) circle: Option<FileCircle>,
    pub(super) polygon: Option<Vec<P2>>,
    pub(super) cells: Option<Vec<[u32; 2]>>,
}

// The shape fields are written out in each table that has a shape, rather
// than flattened from one struct: serde's `flatten` does not work with
// `deny_unknown_fields`, and unknown keys must be errors.
#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileArea {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) name: Option<String>,
    #[serde(default = "default_kind")]
    pub(super) kind: AreaKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) rect: Option<FileRect>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) circle: Option<FileCircle>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) polygon: Option<Vec<P2>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) cells: Option<Vec<[u32; 2]>>,
}

pub(super) fn default_kind() -> AreaKind {
    AreaKind::Restricted
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileWeather {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) rect: Option<FileRect>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) circle: Option<FileCircle>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) polygon: Option<Vec<P2>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) cells: Option<Vec<[u32; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) velocity_kt: Option<P2>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) margin_nmi: Option<f64>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileTraffic {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) callsign: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) position: Option<P2>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) velocity_kt: Option<P2>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) track: Option<Vec<[f64; 3]>>,
}

#[derive(Serialize, Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct FileUpdate {
    pub(super) at_s: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) weather: Option<Vec<FileWeather>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) traffic: Option<Vec<FileTraffic>>,
}

// Writing.

/// Turns the sub-tables of a table (`[restricted.circle]`) into inline ones.
pub(super) fn inline_subtables(t: &mut toml_edit::Table) {
    let keys: Vec<String> = t
        .iter()
        .filter(|(_, v)| v.is_table())
        .map(|(k, _)| k.to_string())
        .collect();
    for k in keys {
        if let Some(item) = t.get_mut(&k) {
            let sub = std::mem::take(item);
            *item = match sub.into_table() {
                Ok(table) => toml_edit::value(table.into_inline_table()),
                Err(other) => other,
            };
        }
        if let Some(mut key) = t.key_mut(&k) {
            key.leaf_decor_mut().set_suffix(" ");
        }
    }
}

/// An array of tables as an inline array of inline tables, one per line.
pub(super) fn inline_array(a: toml_edit::ArrayOfTables) -> toml_edit::Array {
    let mut arr = toml_edit::Array::new();
    for mut t in a.into_iter() {
        inline_subtables(&mut t);
        let mut it = t.into_inline_table();
        it.fmt();
        arr.push(it);
    }
    for v in arr.iter_mut() {
        v.decor_mut().set_prefix("\n  ");
    }
    arr.set_trailing("\n");
    arr.set_trailing_comma(true);
    arr
}

pub(super) fn p2(v: Vec2) -> P2 {
    [v.x, v.y]
}

pub(super) fn shape_fields(s: &Shape) -> FileShapeFields {
    let mut f = FileShapeFields::default();
    match s {
        Shape::Rect(r) => {
            f.rect = Some(FileRect {
                min: p2(r.min),
                max: p2(r.max),
            })
        }
        Shape::Circle { center, radius } => {
            f.circle = Some(FileCircle {
                center: p2(*center),
                radius_nmi: *radius,
            })
        }
        Shape::Polygon(pts) => f.polygon = Some(pts.iter().map(|p| p2(*p)).collect()),
        Shape::Cells { cells, .. } => f.cells = Some(cells.clone()),
    }
    f
}

pub(super) fn file_weather(w: &Weather) -> FileWeather {
    let s = shape_fields(&w.shape);
    FileWeather {
        name: Some(w.name.clone()),
        rect: s.rect,
        circle: s.circle,
        polygon: s.polygon,
        cells: s.cells,
        velocity_kt: w.is_moving().then(|| p2(w.velocity_kt)),
        margin_nmi: (w.margin_nmi != 0.0).then_some(w.margin_nmi),
    }
}

pub(super) fn file_traffic(t: &Traffic) -> FileTraffic {
    match &t.motion {
        Motion::Linear {
            position,
            velocity_kt,
            ..
        } => FileTraffic {
            callsign: Some(t.callsign.clone()),
            position: Some(p2(*position)),
            velocity_kt: Some(p2(*velocity_kt)),
            track: None,
        },
        Motion::Track(pts) => FileTraffic {
            callsign: Some(t.callsign.clone()),
            position: None,
            velocity_kt: None,
            track: Some(pts.iter().map(|(p, t)| [p.x, p.y, *t]).collect()),
        },
    }
}

impl From<&Scenario> for FileScenario {
    fn from(s: &Scenario) -> FileScenario {
        FileScenario {
            name: s.name.clone(),
            description: s.description.clone(),
            grid: FileGrid {
                cols: s.grid.cols,
                rows: s.grid.rows,
                cell_nmi: s.grid.cell_nmi,
                map: None,
            },
            aircraft: FileAircraft {
                start: p2(s.aircraft.start),
                goal: p2(s.aircraft.goal),
                speed_kt: s.aircraft.speed_kt,
                initial_heading_deg: s.aircraft.initial_heading_deg,
            },
            limits: FileLimits {
                amax_deg: s.limits.amax_deg,
                dmax_nmi: s.limits.dmax_nmi,
                separation_nmi: s.limits.separation_nmi,
            },
            cost: FileCost {
                turn_weight: s.cost.turn_weight,
                deviation_weight: s.cost.deviation_weight,
            },
            search: FileSearch {
                neighborhood: s.search.neighborhood.into(),
                time_step_s: Some(s.search.time_step_s),
                time_slots: s.search.time_slots,
            },
            restricted: s
                .restricted
                .iter()
                .map(|a| {
                    let f = shape_fields(&a.shape);
                    FileArea {
                        name: Some(a.name.clone()),
                        kind: a.kind,
                        rect: f.rect,
                        circle: f.circle,
                        polygon: f.polygon,
                        cells: f.cells,
                    }
                })
                .collect(),
            weather: s.weather.iter().map(file_weather).collect(),
            traffic: s.traffic.iter().map(file_traffic).collect(),
            update: s
                .updates
                .iter()
                .map(|u| FileUpdate {
                    at_s: u.at_s,
                    weather: u
                        .weather
                        .as_ref()
                        .map(|ws| ws.iter().map(file_weather).collect()),
                    traffic: u
                        .traffic
                        .as_ref()
                        .map(|ts| ts.iter().map(file_traffic).collect()),
                })
                .collect(),
        }
    }
}
