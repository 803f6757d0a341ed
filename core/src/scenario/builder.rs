//! Scenarios built in code: [`ScenarioBuilder`], whose
//! [`build`](ScenarioBuilder::build) runs the checks a scenario file gets,
//! so that code cannot make a scenario that the planner would reject later.

use super::file::{self, FileScenario};
use super::{Aircraft, CostWeights, Limits, Scenario, SearchSettings, Update};
use crate::error::Error;
use crate::model::airspace::{Area, Grid, Traffic, Weather};
use crate::model::geometry::Vec2;
use crate::model::moves::Neighborhood;
use crate::scenario::LoadError;

/// Builds a [`Scenario`] in code. Start from [`Scenario::builder`] (the
/// defaults of a scenario file) or [`Scenario::to_builder`] (an existing
/// scenario), set what differs, and [`build`](ScenarioBuilder::build): it
/// validates everything as the file loader does, and names the field that
/// is wrong.
///
/// Shapes and positions of weather and traffic are where things are at
/// t = 0 (in an [`Update`], at its `at_s`), as in a file.
///
/// ```
/// use skyroute_core::model::airspace::{Area, AreaKind, Grid};
/// use skyroute_core::model::geometry::{Shape, v2};
/// use skyroute_core::scenario::Scenario;
///
/// let grid = Grid { cols: 30, rows: 30, cell_nmi: 2.0 };
/// let scenario = Scenario::builder("west to east", grid, v2(1.0, 31.0), v2(59.0, 31.0))
///     .amax_deg(45.0)
///     .area(Area {
///         name: "R-1".into(),
///         kind: AreaKind::Restricted,
///         shape: Shape::Circle { center: v2(30.0, 30.0), radius: 6.0 },
///     })
///     .build()
///     .unwrap();
/// assert_eq!(scenario.restricted.len(), 1);
///
/// // A gate outside the grid is refused, naming the field.
/// let bad = Scenario::builder("bad", grid, v2(-1.0, 31.0), v2(59.0, 31.0)).build();
/// assert!(bad.unwrap_err().to_string().contains("aircraft.start"));
/// ```
#[derive(Clone, Debug)]
pub struct ScenarioBuilder {
    scenario: Scenario,
    /// The time slot width, if set; else the default for the cell size and
    /// speed, worked out when built.
    time_step_s: Option<f64>,
}

impl Scenario {
    /// A builder for a scenario over `grid`, from the gate `start` to the
    /// gate `goal` (nmi from the south-west corner), with the defaults of a
    /// scenario file: 450 kt, Amax 180 degrees, no Dmax, a separation of
    /// 5 nmi, turn weight 0.01, deviation weight 0.02, 16 directions and 8
    /// time slots; no areas, weather, traffic or updates.
    pub fn builder(
        name: impl Into<String>,
        grid: Grid,
        start: Vec2,
        goal: Vec2,
    ) -> ScenarioBuilder {
        ScenarioBuilder {
            scenario: Scenario {
                name: name.into(),
                description: None,
                grid,
                aircraft: Aircraft {
                    start,
                    goal,
                    speed_kt: 450.0,
                    initial_heading_deg: None,
                },
                limits: Limits {
                    amax_deg: 180.0,
                    dmax_nmi: None,
                    separation_nmi: file::default_separation(),
                },
                // The file's defaults, where a file may leave a value out.
                cost: CostWeights {
                    turn_weight: file::default_turn_weight(),
                    deviation_weight: file::default_deviation_weight(),
                },
                search: SearchSettings {
                    // `file::default_neighborhood()`, as a type (the test
                    // `defaults_are_those_of_a_file` holds them equal).
                    neighborhood: Neighborhood::N16,
                    // Worked out in `build` from the cell size and speed.
                    time_step_s: 0.0,
                    time_slots: file::default_time_slots(),
                },
                restricted: Vec::new(),
                weather: Vec::new(),
                traffic: Vec::new(),
                updates: Vec::new(),
            },
            time_step_s: None,
        }
    }

    /// A builder that starts from this scenario, to change some of it and
    /// validate the result. A time slot width that is the default for the
    /// cell size and speed stays the default: it follows a new speed.
    pub fn to_builder(&self) -> ScenarioBuilder {
        let default_step =
            Scenario::default_time_step_s(self.grid.cell_nmi, self.aircraft.speed_kt);
        ScenarioBuilder {
            scenario: self.clone(),
            time_step_s: (self.search.time_step_s != default_step)
                .then_some(self.search.time_step_s),
        }
    }
}

impl ScenarioBuilder {
    /// A line or two on what the scenario shows.
    pub fn description(mut self, text: impl Into<String>) -> Self {
        self.scenario.description = Some(text.into());
        self
    }

    /// The airplane's speed, kt (greater than 0).
    pub fn speed_kt(mut self, kt: f64) -> Self {
        self.scenario.aircraft.speed_kt = kt;
        self
    }

    /// The heading at the start gate (0 = north, clockwise), which limits
    /// the first turn.
    pub fn initial_heading_deg(mut self, deg: f64) -> Self {
        self.scenario.aircraft.initial_heading_deg = Some(deg);
        self
    }

    /// All the hard limits at once.
    pub fn limits(mut self, limits: Limits) -> Self {
        self.scenario.limits = limits;
        self
    }

    /// The largest turn at any waypoint, degrees (0 to 180).
    pub fn amax_deg(mut self, deg: f64) -> Self {
        self.scenario.limits.amax_deg = deg;
        self
    }

    /// The largest distance of a node from the reference route, nmi;
    /// `None` for no limit.
    pub fn dmax_nmi(mut self, nmi: Option<f64>) -> Self {
        self.scenario.limits.dmax_nmi = nmi;
        self
    }

    /// The separation minimum from every other aircraft, nmi.
    pub fn separation_nmi(mut self, nmi: f64) -> Self {
        self.scenario.limits.separation_nmi = nmi;
        self
    }

    /// The weights of the turning and deviation terms of the cost.
    pub fn cost(mut self, weights: CostWeights) -> Self {
        self.scenario.cost = weights;
        self
    }

    /// The move directions: 8, 16 or 32.
    pub fn neighborhood(mut self, n: Neighborhood) -> Self {
        self.scenario.search.neighborhood = n;
        self
    }

    /// The width of a time slot, seconds (where something moves).
    pub fn time_step_s(mut self, s: f64) -> Self {
        self.time_step_s = Some(s);
        self
    }

    /// The time slots per (cell, heading), where something moves.
    pub fn time_slots(mut self, n: u32) -> Self {
        self.scenario.search.time_slots = n;
        self
    }

    /// Adds a static area (prohibited, restricted or danger).
    pub fn area(mut self, area: Area) -> Self {
        self.scenario.restricted.push(area);
        self
    }

    /// Adds weather, as forecast at t = 0.
    pub fn weather(mut self, weather: Weather) -> Self {
        self.scenario.weather.push(weather);
        self
    }

    /// Adds another aircraft.
    pub fn traffic(mut self, traffic: Traffic) -> Self {
        self.scenario.traffic.push(traffic);
        self
    }

    /// Adds a forecast update.
    pub fn update(mut self, update: Update) -> Self {
        self.scenario.updates.push(update);
        self
    }

    /// The scenario, validated by the checks a scenario file gets; the
    /// error names the field (as a path such as `restricted[0].circle`)
    /// and what was expected.
    pub fn build(self) -> Result<Scenario, Error> {
        let mut file = FileScenario::from(&self.scenario);
        file.search.time_step_s = self.time_step_s;
        Scenario::from_file(file).map_err(|inv| {
            LoadError {
                file: format!("scenario `{}` (built in code)", self.scenario.name),
                line: 0,
                column: 0,
                field: Some(super::path::format_path(&inv.path)),
                message: super::path::one_line(&inv.message),
            }
            .into()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::airspace::AreaKind;
    use crate::model::geometry::{Shape, v2};
    use crate::scenario::CASE1_TOML;

    fn grid() -> Grid {
        Grid {
            cols: 10,
            rows: 10,
            cell_nmi: 2.0,
        }
    }

    #[test]
    fn an_existing_scenario_builds_back_to_itself() {
        let case1 = Scenario::from_toml("case1", CASE1_TOML).unwrap();
        assert_eq!(case1.to_builder().build().unwrap(), case1);
    }

    #[test]
    fn a_default_time_step_follows_the_speed_and_a_set_one_stays() {
        let case1 = Scenario::from_toml("case1", CASE1_TOML).unwrap();
        let slower = case1.to_builder().speed_kt(225.0).build().unwrap();
        let want = Scenario::default_time_step_s(case1.grid.cell_nmi, 225.0);
        assert_eq!(slower.search.time_step_s, want);
        assert_ne!(want, case1.search.time_step_s);
        let set = case1.to_builder().time_step_s(3.0).build().unwrap();
        let kept = set.to_builder().speed_kt(225.0).build().unwrap();
        assert_eq!(kept.search.time_step_s, 3.0);
    }

    #[test]
    fn defaults_are_those_of_a_file() {
        let built = Scenario::builder("t", grid(), v2(1.0, 1.0), v2(19.0, 19.0))
            .build()
            .unwrap();
        let text = "name = \"t\"\n[grid]\ncols = 10\nrows = 10\ncell_nmi = 2.0\n\
                    [aircraft]\nstart = [1.0, 1.0]\ngoal = [19.0, 19.0]\nspeed_kt = 450.0\n\
                    [limits]\namax_deg = 180.0\n";
        assert_eq!(built, Scenario::from_toml("t", text).unwrap());
    }

    #[test]
    fn bad_values_name_their_field() {
        let b = || Scenario::builder("t", grid(), v2(1.0, 1.0), v2(19.0, 19.0));
        let cases: [(ScenarioBuilder, &str, &str); 5] = [
            (b().amax_deg(200.0), "limits.amax_deg", "from 0 to 180"),
            (b().speed_kt(0.0), "aircraft.speed_kt", "greater than 0"),
            (
                b().separation_nmi(f64::NAN),
                "limits.separation_nmi",
                "finite",
            ),
            (b().time_slots(0), "search.time_slots", "time slots"),
            (
                b().area(Area {
                    name: "over the gate".into(),
                    kind: AreaKind::Prohibited,
                    shape: Shape::Circle {
                        center: v2(1.0, 1.0),
                        radius: 3.0,
                    },
                }),
                "aircraft.start",
                "outside every area",
            ),
        ];
        for (builder, field, says) in cases {
            let e = builder.build().unwrap_err();
            let Error::Scenario(l) = &e else {
                panic!("expected a scenario error, found {e}");
            };
            assert_eq!(l.field.as_deref(), Some(field), "{e}");
            assert!(l.message.contains(says), "{e}");
            assert!(e.to_string().contains("built in code"), "{e}");
        }
    }
}
