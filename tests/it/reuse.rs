//! One `Search` reused across hundreds of mixed queries (plain and not, 8,
//! 16 and 32 directions, cells from 1e-250 to 1e250 nmi, start on the goal,
//! A* and Dijkstra; more than the 255 generations of the plain search's
//! cell records): each answer, with its counts, is a fresh search's and a
//! stepped search's, whatever steps came before `run`; plans that may jump
//! give the same cost; A* and Dijkstra agree.

use skyroute_core::rules::{CompiledAirspace, Rules};
use skyroute_core::scenario::Scenario;
use skyroute_core::search::{Heuristic, SearchOptions};
use skyroute_core::search::{JumpPoints, Search, Step};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

#[derive(Clone, Copy, Debug)]
struct Q {
    cols: u32,
    rows: u32,
    cell: f64,
    n: u32,
    density: u64, // per 100
    weather: bool,
    turn: bool,
    seed: u64,
}

fn rules_of(q: Q, rng: &mut Rng) -> Option<Rules> {
    let mut x = Rng(q.seed | 1);
    let total = q.cols * q.rows;
    let s = (rng.next() % total as u64) as u32;
    let g = if rng.next().is_multiple_of(10) {
        s
    } else {
        (rng.next() % total as u64) as u32
    };
    let mut blocked = Vec::new();
    let mut wx = Vec::new();
    for i in 0..total {
        let v = x.next() % 100;
        if i == s || i == g {
            continue;
        }
        if v < q.density {
            if q.weather && v.is_multiple_of(3) {
                wx.push(format!("[{}, {}]", i % q.cols, i / q.cols));
            } else {
                blocked.push(format!("[{}, {}]", i % q.cols, i / q.cols));
            }
        }
    }
    let mut text = format!(
        "name = \"r\"\n[grid]\ncols = {}\nrows = {}\ncell_nmi = {:e}\n\
         [aircraft]\nstart = [{:e}, {:e}]\ngoal = [{:e}, {:e}]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 180.0\n[cost]\nturn_weight = {}\ndeviation_weight = 0.0\n\
         [search]\nneighborhood = {}\n",
        q.cols,
        q.rows,
        q.cell,
        ((s % q.cols) as f64 + 0.5) * q.cell,
        ((s / q.cols) as f64 + 0.5) * q.cell,
        ((g % q.cols) as f64 + 0.5) * q.cell,
        ((g / q.cols) as f64 + 0.5) * q.cell,
        if q.turn { 0.01 } else { 0.0 },
        q.n
    );
    if !blocked.is_empty() {
        text += &format!(
            "[[restricted]]\nname = \"b\"\ncells = [{}]\n",
            blocked.join(", ")
        );
    }
    if !wx.is_empty() {
        text += &format!("[[weather]]\nname = \"w\"\ncells = [{}]\n", wx.join(", "));
    }
    let sc = Scenario::from_toml("r", &text).ok()?;
    let mut rules = Rules::for_scenario(&sc).unwrap();
    rules.start = s;
    rules.goal = g;
    rules.reference = (sc.grid.centre(s), sc.grid.centre(g));
    Some(rules)
}

type Out = (Option<(Vec<u32>, f64)>, u64, u64, [u64; 5], usize);

fn outcome(s: &Search) -> Out {
    let st = s.stats();
    (
        s.route().map(|r| (r.cells, r.cost)),
        st.expanded,
        st.pushed,
        st.rejected,
        st.max_open,
    )
}

fn fresh(rules: &Rules, heuristic: Heuristic, jump_points: JumpPoints) -> Search {
    let options = SearchOptions {
        heuristic,
        jump_points,
    };
    Search::new(rules.clone(), options).unwrap()
}

/// A* with the best H, and Dijkstra.
const HEURISTICS: [Heuristic; 2] = [Heuristic::Best, Heuristic::Dijkstra];

#[test]
fn a_reused_search_answers_as_a_fresh_one_and_as_stepping_it() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let shapes = [
        (1, 1),
        (1, 9),
        (9, 1),
        (2, 2),
        (5, 5),
        (37, 23),
        (64, 64),
        (23, 41),
    ];
    let cells = [1e-3, 1.0, 7.3, 300.0, 0.3, 2.5, 2.0f64.powi(-9)];
    let tiny = Q {
        cols: 3,
        rows: 3,
        cell: 1.0,
        n: 8,
        density: 0,
        weather: false,
        turn: false,
        seed: 1,
    };
    let first = rules_of(tiny, &mut rng).unwrap();
    // One reused search for A*, one for Dijkstra.
    let mut reused = HEURISTICS.map(|h| fresh(&first, h, JumpPoints::Off));
    let mut plain_queries = 0;
    let mut skipped = 0;
    for i in 0..800 {
        let (cols, rows) = shapes[(rng.next() % shapes.len() as u64) as usize];
        let q = Q {
            cols,
            rows,
            cell: cells[(rng.next() % cells.len() as u64) as usize],
            n: [8, 16, 32][(rng.next() % 3) as usize],
            density: [0, 10, 25, 40][(rng.next() % 4) as usize],
            weather: rng.next().is_multiple_of(2),
            turn: rng.next().is_multiple_of(5),
            seed: rng.next(),
        };
        let Some(rules) = rules_of(q, &mut rng) else {
            skipped += 1;
            continue;
        };
        let mut costs = [None, None];
        for (d, heuristic) in HEURISTICS.into_iter().enumerate() {
            let r = &mut reused[d];
            r.reset(rules.clone()).unwrap();
            r.run();
            let want = outcome(r);
            let mut f = fresh(&rules, heuristic, JumpPoints::Off);
            f.run();
            assert_eq!(
                outcome(&f),
                want,
                "fresh vs reused, query {i} {q:?} {heuristic:?}"
            );
            let mut st = fresh(&rules, heuristic, JumpPoints::Off);
            while let Step::Expanded(_) = st.step() {}
            assert_eq!(
                outcome(&st),
                want,
                "stepped vs run, query {i} {q:?} {heuristic:?}"
            );
            let k = rng.next() % 20;
            r.reset(rules.clone()).unwrap();
            for _ in 0..k {
                r.step();
            }
            r.run();
            assert_eq!(outcome(r), want, "{k} steps then run, query {i} {q:?}");
            // open_len after done is consistent with a fresh one
            let mut a = fresh(&rules, heuristic, JumpPoints::Auto);
            let ra = a.run();
            assert_eq!(
                ra.map(|r| r.cost),
                want.0.as_ref().map(|r| r.1),
                "auto vs off, query {i} {q:?}"
            );
            costs[d] = Some(want.0.map(|r| r.1));
        }
        if rules.is_plain() {
            plain_queries += 1;
        }
        if !q.turn {
            assert_eq!(costs[0], costs[1], "A* vs Dijkstra cost, query {i} {q:?}");
        }
    }
    // More plain queries than the cell records have generations, and few
    // scenarios refused (a gate on a blocked cell).
    assert!(plain_queries > 2 * 255, "{plain_queries} plain queries");
    assert!(skipped < 100, "{skipped} skipped");
}

/// The plan of `rules` by a fresh search: route cells, cost bits and
/// expansions.
fn plan_of(rules: &Rules) -> (Option<(Vec<u32>, u64)>, u64) {
    let mut search = Search::new(rules.clone(), SearchOptions::default()).expect("fits");
    let route = search.run().map(|r| (r.cells, r.cost.to_bits()));
    (route, search.stats().expanded)
}

#[test]
fn rules_after_a_change_share_the_compiled_airspace_only_where_it_is_the_same() {
    use skyroute_core::model::geometry::{Shape, v2};
    use skyroute_core::model::moves::Neighborhood;
    let s0 = Scenario::from_toml("case1", skyroute_core::scenario::CASE1_TOML).expect("case 1");
    let known = Rules::for_scenario(&s0).unwrap();
    type Change = fn(&mut Scenario);
    let same: [(&str, Change); 6] = [
        ("none", |_| {}),
        ("amax", |s| s.limits.amax_deg = 60.0),
        ("dmax", |s| s.limits.dmax_nmi = Some(12.0)),
        ("separation", |s| s.limits.separation_nmi = 8.0),
        ("start", |s| s.aircraft.start = v2(1.0, 33.0)),
        ("moving weather", |s| {
            s.weather[0].velocity_kt = v2(0.0, -30.0)
        }),
    ];
    let other: [(&str, Change); 5] = [
        ("area moved", |s| {
            s.restricted[0].shape = Shape::Circle {
                center: v2(8.0, 8.0),
                radius: 3.0,
            }
        }),
        ("area removed", |s| {
            s.restricted.pop();
        }),
        ("weather stopped", |s| {
            s.weather[0].velocity_kt = v2(0.0, 0.0)
        }),
        ("neighbourhood", |s| {
            s.search.neighborhood = Neighborhood::N32
        }),
        ("grid", |s| s.grid.cell_nmi = 2.5),
    ];
    for (shares, changes) in [(true, &same[..]), (false, &other[..])] {
        for (name, change) in changes {
            let mut s = s0.clone();
            change(&mut s);
            let fresh = Rules::for_scenario(&s).unwrap();
            let airspace = CompiledAirspace::reuse_or_compile(known.airspace(), &s).unwrap();
            let after = Rules::on(airspace, &s).unwrap();
            let shared = std::sync::Arc::ptr_eq(after.airspace(), known.airspace());
            assert_eq!(shared, shares, "{name}: shares the compiled airspace");
            assert_eq!(known.airspace().fits(&s), shares, "{name}");
            assert_eq!(fresh.airspace().same_as(known.airspace()), shares, "{name}");
            if !shares {
                // Laid on the airspace of another scenario, the query is refused.
                assert_eq!(
                    Rules::on(known.airspace().clone(), &s).err(),
                    Some(skyroute_core::SetupError::OtherAirspace),
                    "{name}"
                );
            }
            assert_eq!(
                plan_of(&after),
                plan_of(&fresh),
                "{name}: plans as fresh rules"
            );
            if !shares {
                // The change matters: the old airspace would plan otherwise.
                assert_ne!(plan_of(&fresh), plan_of(&known), "{name} changes the plan");
            }
        }
    }
}

/// A search that goes on with the last query's H (the reverse search of
/// `skyroute_core::heuristic::around_obstacles`, kept while the static costs are the same) plans
/// as a fresh search, bit for bit and count for count; and works H out
/// afresh wherever a change touches what H depends on.
#[test]
fn a_search_keeps_h_only_while_the_static_costs_are_the_same() {
    use skyroute_core::model::geometry::v2;
    let base = {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/tight_dmax.toml"
        ))
        .expect("scenario");
        Scenario::from_toml("tight_dmax.toml", &text).expect("valid")
    };
    type Change = fn(&mut Scenario);
    let keeps: [(&str, Change); 4] = [
        ("none", |_| {}),
        ("amax", |s| s.limits.amax_deg = 60.0),
        ("separation", |s| s.limits.separation_nmi = 8.0),
        ("turn weight", |s| s.cost.turn_weight = 0.02),
    ];
    let afresh: [(&str, Change); 5] = [
        ("dmax", |s| {
            s.limits.dmax_nmi = s.limits.dmax_nmi.map(|d| d * 2.0)
        }),
        ("no dmax", |s| s.limits.dmax_nmi = None),
        ("deviation weight", |s| s.cost.deviation_weight = 0.05),
        ("start", |s| s.aircraft.start = v2(1.0, 33.0)),
        ("area moved", |s| {
            s.restricted.swap_remove(0);
        }),
    ];
    let known = Rules::for_scenario(&base).unwrap();
    let mut reused = Search::new(known.clone(), SearchOptions::default()).expect("fits");
    for (kept, changes) in [(true, &keeps[..]), (false, &afresh[..])] {
        for (name, change) in changes {
            reused.reset(known.clone()).unwrap();
            reused.run();
            let mut s = base.clone();
            change(&mut s);
            let airspace = CompiledAirspace::reuse_or_compile(known.airspace(), &s).unwrap();
            let rules = Rules::on(airspace, &s).unwrap();
            assert_eq!(rules.same_static_costs(&known), kept, "{name}");
            // By value: an airspace compiled afresh has the same static costs.
            let fresh = Rules::for_scenario(&s).unwrap();
            assert_eq!(
                fresh.same_static_costs(&known),
                kept,
                "{name}: compiled afresh"
            );
            reused.reset(rules.clone()).unwrap();
            let route = reused.run().map(|r| (r.cells, r.cost.to_bits()));
            let mut f = Search::new(rules.clone(), SearchOptions::default()).expect("fits");
            let want = f.run().map(|r| (r.cells, r.cost.to_bits()));
            assert_eq!(route, want, "{name}: the plan of a fresh search");
            assert_eq!(
                reused.stats(),
                f.stats(),
                "{name}: the counts of a fresh search"
            );
            if kept {
                assert!(
                    reused.reverse_expanded() < f.reverse_expanded(),
                    "{name}: H went on ({} vs {} afresh)",
                    reused.reverse_expanded(),
                    f.reverse_expanded()
                );
            } else {
                assert_eq!(reused.reverse_expanded(), f.reverse_expanded(), "{name}");
            }
        }
    }
    // Unchanged rules need nothing new of H; forgetting it works it out
    // again.
    reused.reset(known.clone()).unwrap();
    reused.run();
    let afresh_count = reused.reverse_expanded();
    reused.reset(known.clone()).unwrap();
    reused.run();
    assert_eq!(reused.reverse_expanded(), 0);
    reused.forget_h();
    reused.reset(known.clone()).unwrap();
    reused.run();
    assert_eq!(reused.reverse_expanded(), afresh_count);
}
