//! Jump point search against the plain search it stands in for: on random
//! cell grids (the case where `Search::run` jumps), the same least cost,
//! and a route of single, allowed moves.

use crate::support::proptest_config;
use proptest::prelude::*;
use skyroute_core::rules::Rules;
use skyroute_core::scenario::Scenario;
use skyroute_core::search::SearchOptions;
use skyroute_core::search::{JumpPoints, Search};

fn scenario(
    cols: u32,
    rows: u32,
    blocked: &[bool],
    start: (u32, u32),
    goal: (u32, u32),
) -> Option<Scenario> {
    let cells: Vec<String> = (0..rows * cols)
        .filter(|&i| blocked[i as usize])
        .map(|i| format!("[{}, {}]", i % cols, i / cols))
        .collect();
    let area = if cells.is_empty() {
        String::new()
    } else {
        format!("[[restricted]]\ncells = [{}]\n", cells.join(", "))
    };
    let text = format!(
        "name = \"jump\"\n[grid]\ncols = {cols}\nrows = {rows}\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [{}.5, {}.5]\ngoal = [{}.5, {}.5]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 180.0\n[cost]\nturn_weight = 0.0\ndeviation_weight = 0.0\n\
         [search]\nneighborhood = 8\n{area}",
        start.0, start.1, goal.0, goal.1
    );
    Scenario::from_toml("jump", &text).ok()
}

/// Jump point search and the plain search on one random grid: the same
/// least cost, and a route of single, allowed moves.
fn same_as_plain(
    cols: u32,
    rows: u32,
    density: f64,
    seed: u64,
    s: (u32, u32),
    g: (u32, u32),
) -> Result<(), TestCaseError> {
    let mut x = seed | 1;
    let blocked: Vec<bool> = (0..cols * rows)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 1000) as f64 / 1000.0 < density
        })
        .collect();
    let (start, goal) = ((s.0 % cols, s.1 % rows), (g.0 % cols, g.1 % rows));
    let Some(sc) = scenario(cols, rows, &blocked, start, goal) else {
        return Err(TestCaseError::reject("a gate on a blocked cell"));
    };
    let rules = Rules::for_scenario(&sc).unwrap();
    let mut plain = Search::new(rules.clone(), SearchOptions::default()).unwrap();
    plain.set_jump_points(JumpPoints::Off);
    let mut jumping = Search::new(rules.clone(), SearchOptions::default()).unwrap();
    jumping.set_jump_points(JumpPoints::On);
    prop_assert!(jumping.will_jump());
    let a = plain.run();
    let b = jumping.run();
    prop_assert_eq!(a.is_some(), b.is_some());
    if let (Some(a), Some(b)) = (a, b) {
        // Move lengths are exact multiples of one quantum, so the two
        // least costs are one number, not two that differ by rounding.
        prop_assert_eq!(a.cost, b.cost, "plain vs jumping");
        // The filled-in route is a run of single, allowed moves.
        prop_assert_eq!(b.cells[0], rules.start);
        prop_assert_eq!(*b.cells.last().unwrap(), rules.goal);
        for w in b.cells.windows(2) {
            let ((c0, r0), (c1, r1)) = (sc.grid.col_row(w[0]), sc.grid.col_row(w[1]));
            let dir = rules
                .moves()
                .index_of(c1 as i32 - c0 as i32, r1 as i32 - r0 as i32);
            prop_assert!(
                dir.is_some(),
                "not one move: {:?} -> {:?}",
                (c0, r0),
                (c1, r1)
            );
            prop_assert!(rules.check(w[0], None, dir.unwrap(), w[1], 0.0).is_ok());
        }
        prop_assert_eq!(rules.terms(&b.cells).total, b.cost);
        prop_assert_eq!(b.times.len(), b.cells.len());
    }
    Ok(())
}

// Gates drawn on blocked cells are rejected (`proptest_config` allows 20
// rejects a case).
proptest! {
    #![proptest_config(proptest_config(400, 16384))]
    #[test]
    fn jumping_finds_the_plain_optimum(
        cols in 2u32..24,
        rows in 2u32..24,
        density in 0.0f64..0.45,
        seed in any::<u64>(),
        s in (0u32..24, 0u32..24),
        g in (0u32..24, 0u32..24),
    ) {
        same_as_plain(cols, rows, density, seed, s, g)?;
    }
}

// Larger grids, each case some 30 times the work of the small ones.
proptest! {
    #![proptest_config(proptest_config(400, 2048))]
    // Wider than a 64-cell word, so that jumps cross words.
    #[test]
    fn jumping_finds_the_plain_optimum_across_words(
        cols in 60u32..200,
        rows in 60u32..140,
        density in 0.0f64..0.4,
        seed in any::<u64>(),
        s in (0u32..200, 0u32..140),
        g in (0u32..200, 0u32..140),
    ) {
        same_as_plain(cols, rows, density, seed, s, g)?;
    }
}

#[test]
fn jumping_is_off_where_it_would_not_be_exact() {
    let case1 = Scenario::from_toml("case1", skyroute_core::scenario::CASE1_TOML).unwrap();
    let search = Search::new(
        Rules::for_scenario(&case1).unwrap(),
        SearchOptions::default(),
    )
    .unwrap();
    assert!(!search.can_jump(), "16 directions, headings, traffic");
    let mut s = case1.clone();
    s.search.neighborhood = skyroute_core::model::moves::Neighborhood::N8;
    s.limits.amax_deg = 180.0;
    s.limits.dmax_nmi = None;
    s.cost.turn_weight = 0.0;
    s.cost.deviation_weight = 0.0;
    s.traffic.clear();
    s.weather.clear();
    // Still a rectangle and a polygon: shapes, not cells.
    assert!(
        !Search::new(Rules::for_scenario(&s).unwrap(), SearchOptions::default())
            .unwrap()
            .can_jump()
    );
}

#[test]
fn plans_jump_only_where_enough_cells_are_open() {
    // A cell is open when it and its eight neighbours are free (the grid's
    // edge is not): an empty 10 x 10 grid has its 8 x 8 inner cells open.
    let empty = scenario(10, 10, &[false; 100], (0, 0), (9, 9)).unwrap();
    let search = Search::new(
        Rules::for_scenario(&empty).unwrap(),
        SearchOptions::default(),
    )
    .unwrap();
    let bits = search.rules().static_obstacles().jump_bits();
    assert_eq!(bits.open_share(), 0.64);
    assert!(bits.pays() && search.will_jump());
    // Every third cell of every third row blocked (12 of 100 cells): every
    // free cell has a blocked neighbour, or the edge; none is open.
    let dotted: Vec<bool> = (0..100).map(|i| i % 3 == 1 && i / 10 % 3 == 1).collect();
    let sc = scenario(10, 10, &dotted, (0, 0), (9, 9)).unwrap();
    let mut search =
        Search::new(Rules::for_scenario(&sc).unwrap(), SearchOptions::default()).unwrap();
    let share = search.rules().static_obstacles().jump_bits().open_share();
    assert_eq!(share, 0.0);
    assert!(share < skyroute_core::search::jump::OPEN_SHARE_TO_JUMP);
    assert!(
        search.can_jump() && !search.will_jump(),
        "exact, but not worth it"
    );
    // Auto searches it as Off does, On by jump points: the same least
    // cost, by other expansions.
    let mut outcome = |when| {
        search.set_jump_points(when);
        let will = search.will_jump();
        search.reset(Rules::for_scenario(&sc).unwrap()).unwrap();
        let route = search.run().expect("a route");
        (will, route.cost, search.stats().expanded)
    };
    let (auto, off, on) = (
        outcome(JumpPoints::Auto),
        outcome(JumpPoints::Off),
        outcome(JumpPoints::On),
    );
    assert_eq!(auto, off);
    assert!(!off.0 && on.0);
    assert_eq!(on.1, off.1);
    assert_ne!(on.2, off.2);
}
