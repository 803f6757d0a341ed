//! A scenario changed in code after it was built is checked where the
//! rules are made ([`Rules::for_scenario`], [`Rules::on`]): whatever its
//! fields hold, the result is rules that plan or an error naming a field,
//! never a panic later.

use crate::support::proptest_config;
use proptest::prelude::*;
use skyroute_core::model::geometry::{Shape, v2};
use skyroute_core::model::moves::Neighborhood;
use skyroute_core::rules::Rules;
use skyroute_core::scenario::{CASE1_TOML, Scenario};
use skyroute_core::search::SearchOptions;
use skyroute_core::{SetupError, plan};

/// Numbers a careless program may put in a field: the usual, the
/// boundaries, and the ones no scenario file may hold.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(1e-300),
        Just(1e155),
        Just(1e308),
        0.0..100.0f64,
    ]
}

#[derive(Clone, Debug)]
enum Change {
    Cols(u32),
    Rows(u32),
    Cell(f64),
    Start(f64, f64),
    Goal(f64, f64),
    Speed(f64),
    Heading(f64),
    Amax(f64),
    Dmax(f64),
    Separation(f64),
    TurnWeight(f64),
    DeviationWeight(f64),
    TimeStep(f64),
    Slots(u32),
    Neighborhood(usize),
    Circle(f64, f64, f64),
}

fn change() -> impl Strategy<Value = Change> {
    let side = prop_oneof![Just(0u32), Just(1), Just(7), Just(4097), Just(u32::MAX)];
    prop_oneof![
        side.clone().prop_map(Change::Cols),
        side.prop_map(Change::Rows),
        number().prop_map(Change::Cell),
        (number(), number()).prop_map(|(x, y)| Change::Start(x, y)),
        (number(), number()).prop_map(|(x, y)| Change::Goal(x, y)),
        number().prop_map(Change::Speed),
        number().prop_map(Change::Heading),
        number().prop_map(Change::Amax),
        number().prop_map(Change::Dmax),
        number().prop_map(Change::Separation),
        number().prop_map(Change::TurnWeight),
        number().prop_map(Change::DeviationWeight),
        number().prop_map(Change::TimeStep),
        prop_oneof![Just(0u32), Just(1), Just(64), Just(65)].prop_map(Change::Slots),
        (0usize..3).prop_map(Change::Neighborhood),
        (number(), number(), number()).prop_map(|(x, y, r)| Change::Circle(x, y, r)),
    ]
}

fn apply(s: &mut Scenario, c: &Change) {
    match *c {
        Change::Cols(n) => s.grid.cols = n,
        Change::Rows(n) => s.grid.rows = n,
        Change::Cell(x) => s.grid.cell_nmi = x,
        Change::Start(x, y) => s.aircraft.start = v2(x, y),
        Change::Goal(x, y) => s.aircraft.goal = v2(x, y),
        Change::Speed(x) => s.aircraft.speed_kt = x,
        Change::Heading(x) => s.aircraft.initial_heading_deg = Some(x),
        Change::Amax(x) => s.limits.amax_deg = x,
        Change::Dmax(x) => s.limits.dmax_nmi = Some(x),
        Change::Separation(x) => s.limits.separation_nmi = x,
        Change::TurnWeight(x) => s.cost.turn_weight = x,
        Change::DeviationWeight(x) => s.cost.deviation_weight = x,
        Change::TimeStep(x) => s.search.time_step_s = x,
        Change::Slots(n) => s.search.time_slots = n,
        Change::Neighborhood(i) => {
            s.search.neighborhood = [Neighborhood::N8, Neighborhood::N16, Neighborhood::N32][i]
        }
        Change::Circle(x, y, radius) => {
            s.restricted[0].shape = Shape::Circle {
                center: v2(x, y),
                radius,
            }
        }
    }
}

proptest! {
    #![proptest_config(proptest_config(256, 4096))]

    /// Rules of a changed scenario plan, or the change is refused with the
    /// field it broke; a refused scenario is one its file would not give.
    #[test]
    fn a_scenario_changed_in_code_plans_or_is_refused_never_panics(
        changes in proptest::collection::vec(change(), 1..4)
    ) {
        let mut s = Scenario::from_toml("case1", CASE1_TOML).expect("case 1");
        for c in &changes {
            apply(&mut s, c);
        }
        // What a file of this scenario says: the reference answer.
        let as_file = Scenario::from_toml("changed", &s.to_toml());
        match Rules::for_scenario(&s) {
            Ok(rules) => {
                // Planning may fail only for a state space too large.
                match plan(&rules, SearchOptions::default()) {
                    Ok(p) => {
                        if let Some(t) = p.terms() {
                            prop_assert!(t.total.is_finite(), "{changes:?}: cost {}", t.total);
                        }
                    }
                    Err(e) => prop_assert!(
                        matches!(e, skyroute_core::Error::Setup(SetupError::TooManyStates { .. })),
                        "{changes:?}: {e}"
                    ),
                }
            }
            Err(SetupError::Invalid { field, message }) => {
                prop_assert!(!message.is_empty());
                prop_assert!(
                    as_file.is_err(),
                    "{changes:?}: refused ({field}: {message}) but its file loads"
                );
            }
            Err(e) => prop_assert!(false, "{changes:?}: {e}"),
        }
    }
}
