//! Seeded random scenarios, reproducible across machines (ChaCha8).
//!
//! As in the paper's random cases, obstacles are placed uniformly at random
//! over the area: static areas as rectangles, circles and triangles of
//! random size, weather cells as drifting circles, and traffic entering
//! from a random edge and crossing the area. The start gate is on the west
//! edge and the end gate on the east edge. A draw that has no route, or
//! whose gates fall in an obstacle, is discarded and the next one is drawn
//! from the same seed, so every seed gives a scenario that plans.

use crate::error::{Error, RandomError, SetupError};
use crate::model::airspace::{Area, AreaKind, Grid, Motion, Traffic, Weather};
use crate::model::geometry::{Rect, Shape, Vec2, v2};
use crate::model::moves::Neighborhood;
use crate::plan::plan;
use crate::rules::Rules;
use crate::scenario::{Aircraft, CostWeights, Limits, Scenario, SearchSettings};
use crate::search::SearchOptions;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomSpec {
    /// The seed: the same spec gives the same scenario on every machine.
    pub seed: u64,
    /// Grid columns, of 2 nmi cells (0 is taken as 1).
    pub cols: u32,
    /// Grid rows, of 2 nmi cells (0 is taken as 1).
    pub rows: u32,
    /// The number of static areas (rectangles, circles and triangles; their
    /// kinds prohibited, restricted and danger in turn).
    pub restricted: usize,
    /// The number of weather cells: circles drifting at up to 30 kt on
    /// each axis.
    pub weather: usize,
    /// The number of other aircraft: straight lines at 350 to 480 kt, each
    /// from a point on an edge at t = 0 towards a point inside.
    pub traffic: usize,
}

impl Default for RandomSpec {
    fn default() -> Self {
        RandomSpec {
            seed: 0,
            cols: 30,
            rows: 30,
            restricted: 4,
            weather: 2,
            traffic: 2,
        }
    }
}

/// How many draws to try before giving up.
pub const MAX_DRAWS: u64 = 1000;

/// The most static areas, weather cells or aircraft of a random scenario.
pub const MAX_ITEMS: usize = 10_000;

/// A random scenario with a route.
///
/// Fails when the spec asks for more than [`MAX_ITEMS`] of anything, when
/// the grid's state space is too large for the search (a grid side above
/// [`MAX_GRID_SIDE`](crate::scenario::MAX_GRID_SIDE) too), found before any
/// draw is planned, or when no draw of the first [`MAX_DRAWS`] has a route
/// (only for very crowded specs). A draw that fails validation counts as
/// one without a route.
pub fn random_scenario(spec: &RandomSpec) -> Result<Scenario, RandomError> {
    for (what, count) in [
        ("restricted", spec.restricted),
        ("weather", spec.weather),
        ("traffic", spec.traffic),
    ] {
        if count > MAX_ITEMS {
            return Err(RandomError::TooMany {
                what,
                count,
                max: MAX_ITEMS,
            });
        }
    }
    if spec.cols.max(spec.rows) > crate::scenario::MAX_GRID_SIDE {
        return Err(RandomError::Setup(SetupError::Invalid {
            field: "grid".into(),
            message: format!(
                "expected sides of 1 to {} cells, found {} x {}",
                crate::scenario::MAX_GRID_SIDE,
                spec.cols,
                spec.rows
            ),
        }));
    }
    for draw in 0..MAX_DRAWS {
        let s = draw_scenario(spec, draw);
        // Round-trip through the file format so that what is printed is
        // exactly what `plan` will read, and the gates are validated.
        let Ok(s) = Scenario::from_toml("random", &s.to_toml()) else {
            continue;
        };
        let Ok(rules) = Rules::for_scenario(&s) else {
            continue;
        };
        match plan(&rules, SearchOptions::default()) {
            Ok(p) if p.found() => return Ok(s),
            Ok(_) => {}
            // The state space depends on the grid, the moves and the time
            // slots alone: every draw would fail the same way.
            Err(Error::Setup(e)) => return Err(RandomError::Setup(e)),
            Err(_) => {}
        }
    }
    Err(RandomError::NoRoute { draws: MAX_DRAWS })
}

fn draw_scenario(spec: &RandomSpec, draw: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    rng.set_stream(draw);
    let cell_nmi = 2.0;
    let grid = Grid {
        cols: spec.cols.max(1),
        rows: spec.rows.max(1),
        cell_nmi,
    };
    let (w, h) = (grid.cols as f64 * cell_nmi, grid.rows as f64 * cell_nmi);
    let round = |x: f64| (x * 10.0).round() / 10.0;
    let pt = |rng: &mut ChaCha8Rng| {
        v2(
            round(rng.random_range(0.0..w)),
            round(rng.random_range(0.0..h)),
        )
    };
    let start = v2(cell_nmi / 2.0, round(rng.random_range(0.0..h)));
    let goal = v2(w - cell_nmi / 2.0, round(rng.random_range(0.0..h)));
    let scale = w.min(h);
    let mut restricted = Vec::new();
    for i in 0..spec.restricted {
        let c = pt(&mut rng);
        let size = round(rng.random_range(0.05..0.15) * scale).max(0.5);
        let shape = match rng.random_range(0..3) {
            0 => {
                let aspect = rng.random_range(0.5..2.0);
                let hw = round(size * aspect / 2.0).max(0.5);
                let hh = round(size / aspect / 2.0).max(0.5);
                Shape::Rect(Rect {
                    min: v2(round(c.x - hw), round(c.y - hh)),
                    max: v2(round(c.x + hw), round(c.y + hh)),
                })
            }
            1 => Shape::Circle {
                center: c,
                radius: (size / 2.0).max(0.5),
            },
            _ => {
                let a0: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                Shape::Polygon(
                    (0..3)
                        .map(|k| {
                            let a = a0 + k as f64 * std::f64::consts::TAU / 3.0;
                            let p = c + v2(size * a.cos(), size * a.sin());
                            v2(round(p.x), round(p.y))
                        })
                        .collect(),
                )
            }
        };
        let kind = [AreaKind::Prohibited, AreaKind::Restricted, AreaKind::Danger][i % 3];
        restricted.push(Area {
            name: format!("{}-{}", &kind.as_str()[..1].to_uppercase(), i + 1),
            kind,
            shape,
        });
    }
    let weather = (0..spec.weather)
        .map(|i| Weather {
            name: format!("Cb {}", i + 1),
            shape: Shape::Circle {
                center: pt(&mut rng),
                radius: round(rng.random_range(0.04..0.1) * scale).max(0.5),
            },
            velocity_kt: v2(
                round(rng.random_range(-30.0..30.0)),
                round(rng.random_range(-30.0..30.0)),
            ),
            margin_nmi: 0.0,
            epoch_s: 0.0,
        })
        .collect();
    let traffic = (0..spec.traffic)
        .map(|i| {
            // Enter from a random edge, aim at a random point inside.
            let entry = match rng.random_range(0..4) {
                0 => v2(0.0, round(rng.random_range(0.0..h))),
                1 => v2(w, round(rng.random_range(0.0..h))),
                2 => v2(round(rng.random_range(0.0..w)), 0.0),
                _ => v2(round(rng.random_range(0.0..w)), h),
            };
            let aim = pt(&mut rng);
            let speed = round(rng.random_range(350.0..480.0));
            let dir: Vec2 = (aim - entry).try_normalize(1e-9).unwrap_or(v2(1.0, 0.0));
            Traffic {
                callsign: format!("RND{}", 100 + i),
                motion: Motion::Linear {
                    position: entry,
                    velocity_kt: v2(round(dir.x * speed), round(dir.y * speed)),
                    epoch_s: 0.0,
                },
            }
        })
        .collect();
    let speed_kt = 450.0;
    Scenario {
        name: format!("Random scenario, seed {} (draw {draw})", spec.seed),
        description: Some(format!(
            "skyroute random --seed {} --cols {} --rows {} --restricted {} --weather {} --traffic {}",
            spec.seed, spec.cols, spec.rows, spec.restricted, spec.weather, spec.traffic
        )),
        grid,
        aircraft: Aircraft {
            start,
            goal,
            speed_kt,
            initial_heading_deg: Some(90.0),
        },
        limits: Limits {
            amax_deg: 45.0,
            dmax_nmi: None,
            separation_nmi: 5.0,
        },
        cost: CostWeights {
            turn_weight: 0.01,
            deviation_weight: 0.02,
        },
        search: SearchSettings {
            neighborhood: Neighborhood::N16,
            time_step_s: Scenario::default_time_step_s(cell_nmi, speed_kt),
            time_slots: 8,
        },
        restricted,
        weather,
        traffic,
        updates: Vec::new(),
    }
}
