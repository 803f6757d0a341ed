//! Once its buffers exist, a search allocates nothing per query: the state
//! array, the open list and the expansion record are reused by `reset`.
//! A counting allocator watches a second run of the same queries.
//!
//! Its own test binary, not a module of `tests/it`: a `#[global_allocator]`
//! serves the whole binary it is linked into, so in `it` every allocation
//! of every other test (the property tests make millions) would go through
//! this counter, and the planner would be tested there under an allocator
//! that is not the one it ships with.

use skyroute_core::rules::Rules;
use skyroute_core::scenario::{CASE1_TOML, Scenario};
use skyroute_core::search::SearchOptions;
use skyroute_core::search::{JumpPoints, Search, Step};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread: the test harness allocates in
    /// threads of its own (starting the other tests, printing) meanwhile.
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    ALLOCS.with(|a| a.set(a.get() + 1));
}

fn allocs() -> usize {
    ALLOCS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

/// Steps a search to its end (without building the route, which is output).
fn search_to_end(search: &mut Search, rules: &Rules) -> u64 {
    search.reset(rules.clone()).unwrap();
    while let Step::Expanded(_) = search.step() {}
    search.stats().expanded
}

#[test]
fn replanning_allocates_nothing_once_the_buffers_exist() {
    let case1 = Scenario::from_toml("case1", CASE1_TOML).unwrap();
    let mut tighter = case1.clone();
    tighter.limits.amax_deg = 30.0;
    let queries = [
        Rules::for_scenario(&case1).unwrap(),
        Rules::for_scenario(&tighter).unwrap(),
    ];
    let mut search = Search::new(queries[0].clone(), SearchOptions::default()).unwrap();
    // The first round sizes the buffers.
    let mut first = Vec::with_capacity(2);
    let mut again = Vec::with_capacity(2);
    for r in &queries {
        first.push(search_to_end(&mut search, r));
    }
    // The second round, watched query by query.
    let mut made = 0;
    for r in &queries {
        let before = allocs();
        let expanded = search_to_end(&mut search, r);
        made += allocs() - before;
        again.push(expanded);
    }
    assert_eq!(first, again, "the same queries expand the same states");
    assert!(again.iter().all(|&e| e > 100));
    // `rules.clone()` copies only reference counts, and the search reuses
    // its arrays, open list and expansion record.
    assert_eq!(made, 0, "{made} allocations in the second round");
}

/// A one-shot plan, by jump points and state by state, on a cell map like
/// the Moving AI ones: after a first round, `run` allocates nothing but
/// the route it returns.
#[test]
fn plans_allocate_only_their_routes_once_the_buffers_exist() {
    let mut cells = Vec::new();
    for r in 0..96u32 {
        for c in 0..96u32 {
            if (c * 7 + r * 13) % 11 == 0 && (c, r) != (0, 0) && (c, r) != (95, 95) {
                cells.push(format!("[{c}, {r}]"));
            }
        }
    }
    let text = format!(
        "name = \"cells\"\n[grid]\ncols = 96\nrows = 96\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [0.5, 0.5]\ngoal = [95.5, 95.5]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 180.0\n[cost]\nturn_weight = 0.0\ndeviation_weight = 0.0\n\
         [search]\nneighborhood = 8\n[[restricted]]\nname = \"dots\"\ncells = [{}]\n",
        cells.join(", ")
    );
    let s = Scenario::from_toml("cells", &text).unwrap();
    let rules = Rules::for_scenario(&s).unwrap();
    for jump in [true, false] {
        let mut search = Search::new(rules.clone(), SearchOptions::default()).unwrap();
        search.set_jump_points(if jump {
            JumpPoints::On
        } else {
            JumpPoints::Off
        });
        assert_eq!(search.will_jump(), jump);
        let first = search.run().expect("a route");
        search.reset(rules.clone()).unwrap();
        let before = allocs();
        let again = search.run().expect("a route");
        let made = allocs() - before;
        assert_eq!(first, again);
        // The route: the states on it, their cells (and those filled in
        // between jump points) and the times.
        let most = if jump { 4 } else { 3 };
        assert!(made <= most, "jump points {jump}: {made} allocations");
    }
}
