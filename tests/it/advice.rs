//! Advice that holds: every change `relaxations` offers when there is no
//! route gives a route when it is made, and the separation minimum is
//! never offered lower.

use crate::support::checker::Checker;
use crate::support::proptest_config;
use crate::support::scengen::{dynamic_spec, static_spec};
use proptest::prelude::*;
use skyroute_core::plan::plan;
use skyroute_core::relax::{RelaxOptions, Relaxations, relaxations};
use skyroute_core::rules::Rules;
use skyroute_core::scenario::Scenario;
use skyroute_core::search::SearchOptions;
use std::time::Duration;

/// The rules of `s` with a later departure.
fn departing(s: &Scenario, delay_s: f64) -> Rules {
    let mut r = Rules::for_scenario(s).expect("valid");
    r.t0 = delay_s;
    r
}

/// Checks each change offered: made, it plans a route, which the
/// independent checker accepts where it can judge it (a departure at t = 0).
fn each_change_gives_a_route(s: &Scenario, offered: &Relaxations) -> Result<(), TestCaseError> {
    let found = |r: &Rules| {
        plan(r, SearchOptions::default())
            .expect("fits")
            .into_route()
    };
    if let Some(a) = offered.amax_deg {
        let mut t = s.clone();
        t.limits.amax_deg = a;
        let route = found(&Rules::for_scenario(&t).expect("valid"));
        prop_assert!(route.is_some(), "Amax {a} was offered and gives no route");
        let c = Checker::new(&t).check_route(&route.unwrap().cells);
        prop_assert!(c.ok(), "Amax {a}: {:?}", c.violations);
    }
    if let Some(d) = offered.dmax_nmi {
        let mut t = s.clone();
        t.limits.dmax_nmi = d;
        let route = found(&Rules::for_scenario(&t).expect("valid"));
        prop_assert!(route.is_some(), "Dmax {d:?} was offered and gives no route");
        let c = Checker::new(&t).check_route(&route.unwrap().cells);
        prop_assert!(c.ok(), "Dmax {d:?}: {:?}", c.violations);
    }
    if let Some(d) = offered.departure_delay_s {
        prop_assert!(d > 0.0);
        prop_assert!(
            found(&departing(s, d)).is_some(),
            "a departure {d} s later was offered and gives no route"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(proptest_config(96, 1024))]

    /// On random scenarios without a route, static and with things that
    /// move, every change offered gives a route.
    #[test]
    fn every_change_offered_gives_a_route(
        spec in prop_oneof![static_spec(), dynamic_spec()]
    ) {
        let s = Scenario::from_toml("random", &spec.to_toml());
        // The generator may draw what a file may not hold (a polygon whose
        // edges cross): not a scenario.
        prop_assume!(s.is_ok());
        let s = s.expect("checked");
        let rules = Rules::for_scenario(&s).expect("valid");
        let p = plan(&rules, SearchOptions::default()).expect("fits");
        prop_assume!(!p.found());
        let options = RelaxOptions {
            budget: Duration::from_secs(3600),
            ..RelaxOptions::default()
        };
        let offered = relaxations(&rules, options).expect("fits");
        prop_assert_eq!(offered.stopped, None);
        each_change_gives_a_route(&s, &offered)?;
    }
}

/// A budget too small to finish stops the search and says where, and what
/// it offers still plans.
#[test]
fn a_budget_that_runs_out_says_where_it_stopped() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/no_route.toml"
    ))
    .expect("scenario");
    let s = Scenario::from_toml("no_route.toml", &text).expect("valid");
    let rules = Rules::for_scenario(&s).expect("valid");
    let stopped = relaxations(
        &rules,
        RelaxOptions {
            budget: Duration::ZERO,
            ..RelaxOptions::default()
        },
    )
    .expect("fits");
    assert!(stopped.stopped.is_some(), "{stopped:?}");
    each_change_gives_a_route(&s, &stopped).expect("what it offers plans");
    let full = relaxations(&rules, RelaxOptions::default()).expect("fits");
    assert_eq!(full.stopped, None);
    assert!(full.dmax_nmi.is_some(), "{full:?}");
}
