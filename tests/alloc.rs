//! Once its buffers exist, a search allocates nothing per query: the state
//! array, the open list and the expansion record are reused by `reset`.
//! A counting allocator watches a second run of the same queries.

use skyroute::rules::Rules;
use skyroute::scenario::{CASE1_TOML, Scenario};
use skyroute::search::{Search, Step};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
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
    let queries = [Rules::for_scenario(&case1), Rules::for_scenario(&tighter)];
    let mut search = Search::new(queries[0].clone(), false).unwrap();
    // The first round sizes the buffers.
    let mut first = Vec::with_capacity(2);
    let mut again = Vec::with_capacity(2);
    for r in &queries {
        first.push(search_to_end(&mut search, r));
    }
    // The second round, watched query by query.
    let mut allocs = 0;
    for r in &queries {
        let before = ALLOCS.load(Ordering::Relaxed);
        let expanded = search_to_end(&mut search, r);
        allocs += ALLOCS.load(Ordering::Relaxed) - before;
        again.push(expanded);
    }
    assert_eq!(first, again, "the same queries expand the same states");
    assert!(again.iter().all(|&e| e > 100));
    // `rules.clone()` copies only reference counts, and the search reuses
    // its arrays, open list and expansion record.
    assert_eq!(allocs, 0, "{allocs} allocations in the second round");
}
