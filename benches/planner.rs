//! Benchmarks: skyroute's planner side by side with the `pathfinding`
//! crate's `astar` on the same problems, in the same run.
//!
//! - `movingai/*`: the Moving AI maps in `tests/data/movingai/` (8 moves, no
//!   corner cutting), a fixed sample of each map's queries. The peer gets
//!   its best setup: `usize` cell ids, fixed-point `u64` costs (1e6 per
//!   cell), the octile heuristic (rounded down, so still admissible), and
//!   successors as an iterator over a fixed array (no allocation).
//! - `headings/*`: 256 x 256 and 1024 x 1024 grids with 20 % random
//!   restricted cells (fixed seeds), 16 directions, Amax 45, a Dmax
//!   corridor, turn and deviation weights; the peer searches the same
//!   (cell, heading) states with the same successor function
//!   (`Rules::check`), costs (fixed-point, 1e9 per nmi) and H (the least
//!   cost around the static obstacles, `skyroute_core::heuristic::around_obstacles`, which both
//!   work out as lazily).
//! - `traffic/*`: one full replan of the paper's case 1, and of a 30 x 30
//!   case with 20 crossing aircraft and moving weather: the search alone,
//!   and (`* hotkey`) all that the Amax hotkey does (new rules, the search
//!   run to the end, the plan).
//! - `render/*`: one frame of the TUI at 120 x 40 into a TestBackend.
//! - `polygon/*`: the simple-polygon test of a wavy star of 10^4 and 10^5
//!   vertices, and compiling a 512 x 512 airspace with one restricted
//!   polygon of 10^4 vertices (the scenario checked again, then the
//!   obstacle masks).
//!
//! Every benchmark first checks its answers (the optimal lengths, the same
//! cost as the peer) and panics on any mismatch. Before the timed runs it
//! prints a table of expansions per query, ns per expansion and the ratio
//! to the peer, from its own median-of-runs timing.

use criterion::{Criterion, criterion_group, criterion_main};
use pathfinding::prelude::astar;
use skyroute_core::heuristic::around_obstacles::ReverseDistance;
use skyroute_core::movingai::{self, Query, Runner};
use skyroute_core::rules::Rules;
use skyroute_core::scenario::Scenario;
use skyroute_core::search::{JumpPoints, Search, SearchOptions};
use std::cell::{Cell, RefCell};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn movingai_data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/movingai")
        .join(name)
}

/// Median wall time of `runs` calls of `f`.
fn median(runs: usize, mut f: impl FnMut()) -> Duration {
    let mut t: Vec<Duration> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed()
        })
        .collect();
    t.sort();
    t[runs / 2]
}

fn report(bench: &str, who: &str, per_query: Duration, expansions: f64, peer: Option<Duration>) {
    let ns = per_query.as_nanos() as f64 / expansions.max(1.0);
    let ratio = peer.map_or(String::new(), |p| {
        format!(
            "  {:.2}x faster than pathfinding",
            p.as_secs_f64() / per_query.as_secs_f64()
        )
    });
    eprintln!(
        "{bench:<30} {who:<13} {:>10.3} ms/query {:>10.0} exp/query {:>7.1} ns/exp {:>6.1} M exp/s{ratio}",
        per_query.as_secs_f64() * 1e3,
        expansions,
        ns,
        1e3 / ns
    );
}

// ---------------------------------------------------------------------------
// Moving AI maps.

const SCALE_MAI: f64 = 1e6;
const STRAIGHT: u64 = 1_000_000;
const DIAGONAL: u64 = 1_414_214; // sqrt(2) * 1e6, rounded up
const DIAGONAL_H: u64 = 1_414_213; // rounded down, for the heuristic

struct MaiGrid {
    w: usize,
    h: usize,
    free: Vec<bool>,
}

impl MaiGrid {
    fn of(runner: &Runner) -> MaiGrid {
        let g = runner.grid();
        let (w, h) = (g.cols as usize, g.rows as usize);
        let free = (0..w * h)
            .map(|i| !runner.is_blocked((i % w) as u32, (i / w) as u32))
            .collect();
        MaiGrid { w, h, free }
    }

    fn successors(&self, n: usize) -> impl Iterator<Item = (usize, u64)> + '_ {
        const D: [(i64, i64); 8] = [
            (0, -1),
            (1, -1),
            (1, 0),
            (1, 1),
            (0, 1),
            (-1, 1),
            (-1, 0),
            (-1, -1),
        ];
        let (x, y) = ((n % self.w) as i64, (n / self.w) as i64);
        let free = move |x: i64, y: i64| {
            x >= 0
                && y >= 0
                && (x as usize) < self.w
                && (y as usize) < self.h
                && self.free[y as usize * self.w + x as usize]
        };
        D.into_iter().filter_map(move |(dx, dy)| {
            let (nx, ny) = (x + dx, y + dy);
            if !free(nx, ny) {
                return None;
            }
            if dx != 0 && dy != 0 {
                // No corner cutting.
                if !free(x + dx, y) || !free(x, y + dy) {
                    return None;
                }
                Some((ny as usize * self.w + nx as usize, DIAGONAL))
            } else {
                Some((ny as usize * self.w + nx as usize, STRAIGHT))
            }
        })
    }

    fn octile(&self, a: usize, b: usize) -> u64 {
        let dx = ((a % self.w) as i64 - (b % self.w) as i64).unsigned_abs();
        let dy = ((a / self.w) as i64 - (b / self.w) as i64).unsigned_abs();
        let (lo, hi) = (dx.min(dy), dx.max(dy));
        (hi - lo) * STRAIGHT + lo * DIAGONAL_H
    }

    /// The peer's length for a query, and its expansions.
    fn peer(&self, q: &Query) -> (Option<f64>, u64) {
        let (s, g) = (
            q.start_y as usize * self.w + q.start_x as usize,
            q.goal_y as usize * self.w + q.goal_x as usize,
        );
        let expanded = Cell::new(0u64);
        let r = astar(
            &s,
            |&n| {
                expanded.set(expanded.get() + 1);
                self.successors(n)
            },
            |&n| self.octile(n, g),
            |&n| n == g,
        );
        (r.map(|(_, c)| c as f64 / SCALE_MAI), expanded.get())
    }
}

fn movingai_bench(c: &mut Criterion, map: &str, every: usize) {
    let scenario = movingai::load_map(&movingai_data(&format!("{map}.map"))).expect("map");
    let queries: Vec<Query> = movingai::load_scen(&movingai_data(&format!("{map}.map.scen")))
        .expect("scen")
        .into_iter()
        .step_by(every)
        .filter(|q| !q.expects_no_path())
        .collect();
    let mut runner = Runner::new(&scenario, SearchOptions::default()).expect("runner");
    let grid = MaiGrid::of(&runner);
    // All three must give the optimal lengths.
    let mut theirs = 0u64;
    for q in &queries {
        let (len, exp) = grid.peer(q);
        let len = len.expect("the peer finds a route");
        assert!(
            movingai::within_tolerance(q.optimal, len),
            "pathfinding on {map} line {}: {len} vs {}",
            q.line,
            q.optimal
        );
        theirs += exp;
    }
    let n = queries.len() as u32;
    let t_peer = median(5, || {
        for q in &queries {
            black_box(grid.peer(q));
        }
    }) / n;
    let name = format!("movingai/{map} ({} q)", queries.len());
    report(&name, "pathfinding", t_peer, theirs as f64 / n as f64, None);
    runner.set_jump_points(JumpPoints::Auto);
    let plans = if runner.search().will_jump() {
        "skyroute JPS"
    } else {
        "skyroute A*"
    };
    println!("{name:<30} plans use {plans}");
    let mut g = c.benchmark_group(format!("movingai/{map}"));
    g.sample_size(10);
    for (who, jump) in [("skyroute A*", false), ("skyroute JPS", true)] {
        runner.set_jump_points(if jump {
            JumpPoints::On
        } else {
            JumpPoints::Off
        });
        let mut ours = 0u64;
        for q in &queries {
            let r = runner.run(q).expect("query fits the map");
            assert!(r.ok, "{who}: {}", r.describe(map));
            ours += r.expanded;
        }
        let t = median(5, || {
            for q in &queries {
                black_box(runner.run(q).unwrap());
            }
        }) / n;
        report(&name, who, t, ours as f64 / n as f64, Some(t_peer));
        g.bench_function(who, |b| {
            b.iter(|| {
                for q in &queries {
                    black_box(runner.run(q).unwrap());
                }
            })
        });
    }
    g.bench_function("pathfinding", |b| {
        b.iter(|| {
            for q in &queries {
                black_box(grid.peer(q));
            }
        })
    });
    g.finish();
}

fn movingai_all(c: &mut Criterion) {
    for (map, every) in [
        ("arena", 1),
        ("rmtst01", 1),
        ("random512-25-0", 5),
        ("brc202d", 50),
        ("maze512-4-0", 500),
    ] {
        movingai_bench(c, map, every);
    }
}

// ---------------------------------------------------------------------------
// Headings: Amax, Dmax and the turn and deviation weights.

const SCALE_H: f64 = 1e9;

fn headings_scenario(n: u32, seed: u64) -> Scenario {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mid = n / 2;
    let mut cells = Vec::new();
    for r in 0..n {
        for c in 0..n {
            let near_gate = (c < 3 || c + 3 >= n) && r.abs_diff(mid) < 3;
            if !near_gate && rng.random_bool(0.2) {
                cells.push(format!("[{c}, {r}]"));
            }
        }
    }
    let text = format!(
        "name = \"headings {n}\"\n[grid]\ncols = {n}\nrows = {n}\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [0.5, {m}.5]\ngoal = [{e}.5, {m}.5]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 45.0\ndmax_nmi = {d}.0\n\
         [cost]\nturn_weight = 0.01\ndeviation_weight = 0.02\n\
         [search]\nneighborhood = 16\n\
         [[restricted]]\nname = \"random\"\ncells = [{cells}]\n",
        m = mid,
        e = n - 1,
        d = n / 8,
        cells = cells.join(", ")
    );
    Scenario::from_toml("headings", &text).expect("the headings scenario is valid")
}

/// The peer over the same (cell, heading) states, successor function and
/// H (the same reverse search, run as lazily as ours, in fixed point). As
/// our search does for rules with the same static costs, it goes on with
/// the reverse search of its last query, unless `afresh`.
fn headings_peer(
    rules: &Rules,
    reverse: &RefCell<ReverseDistance>,
    afresh: bool,
) -> (Option<f64>, u64) {
    // A state: the cell and the index of the move that reached it (D for
    // the start, which has none).
    let d = rules.moves().len() as u8;
    let expanded = Cell::new(0u64);
    if afresh {
        reverse.borrow_mut().reset(rules);
    }
    // No way on from a cell: any H will do, as no route passes there.
    let h = |cell| match reverse.borrow_mut().at(rules, cell) {
        h if h.is_finite() => (h * SCALE_H).floor() as u64,
        _ => u64::MAX / 4,
    };
    let r = astar(
        &(rules.start, d),
        |&(cell, incoming)| {
            expanded.set(expanded.get() + 1);
            let incoming = (incoming < d).then_some(incoming as usize);
            (0..d as usize).filter_map(move |dir| {
                let to = rules.target(cell, dir)?;
                let m = rules.check(cell, incoming, dir, to, 0.0).ok()?;
                Some(((to, dir as u8), (m.cost * SCALE_H).round() as u64))
            })
        },
        |&(cell, _)| h(cell),
        |&(cell, _)| cell == rules.goal,
    );
    (r.map(|(_, c)| c as f64 / SCALE_H), expanded.get())
}

fn headings_all(c: &mut Criterion) {
    for (n, seed) in [(256u32, 1u64), (1024, 2)] {
        let s = headings_scenario(n, seed);
        let rules = Rules::for_scenario(&s).unwrap();
        let mut search = Search::new(rules.clone(), SearchOptions::default()).expect("search");
        let ours = search.run().expect("a route");
        let our_exp = search.stats().expanded;
        let reverse = RefCell::new(ReverseDistance::new());
        let (peer_cost, peer_exp) = headings_peer(&rules, &reverse, true);
        let peer_cost = peer_cost.expect("the peer finds a route");
        assert!(
            (ours.cost - peer_cost).abs() <= 1e-6 * ours.cost.max(1.0),
            "headings {n}: skyroute {} vs pathfinding {peer_cost}",
            ours.cost
        );
        let runs = if n > 300 { 3 } else { 5 };
        // H afresh, as for a new scenario (what the reverse search costs
        // is in both).
        let t_peer_afresh = median(runs, || {
            black_box(headings_peer(&rules, &reverse, true));
        });
        let t_afresh = median(runs, || {
            search.forget_h();
            search.reset(rules.clone()).unwrap();
            black_box(search.run());
        });
        // And a replan whose static costs are those of the last one (as
        // after an Amax or a separation hotkey): H goes on where it was.
        let t_peer = median(runs, || {
            black_box(headings_peer(&rules, &reverse, false));
        });
        let t_ours = median(runs, || {
            search.reset(rules.clone()).unwrap();
            black_box(search.run());
        });
        let name = format!("headings/{n}x{n}");
        let afresh = format!("{name} H afresh");
        report(&afresh, "pathfinding", t_peer_afresh, peer_exp as f64, None);
        report(
            &afresh,
            "skyroute",
            t_afresh,
            our_exp as f64,
            Some(t_peer_afresh),
        );
        report(&name, "pathfinding", t_peer, peer_exp as f64, None);
        report(&name, "skyroute", t_ours, our_exp as f64, Some(t_peer));
        let mut g = c.benchmark_group(name);
        g.sample_size(10);
        g.bench_function("skyroute", |b| {
            b.iter(|| {
                search.reset(rules.clone()).unwrap();
                black_box(search.run())
            })
        });
        g.bench_function("pathfinding", |b| {
            b.iter(|| black_box(headings_peer(&rules, &reverse, false)))
        });
        g.finish();
    }
}

// ---------------------------------------------------------------------------
// Traffic: a full replan, as a hotkey does.

fn crowded() -> Scenario {
    let spec = skyroute_core::random::RandomSpec {
        seed: 20,
        cols: 30,
        rows: 30,
        restricted: 3,
        weather: 3,
        traffic: 20,
    };
    skyroute_core::random::random_scenario(&spec).expect("a crowded scenario with a route")
}

fn traffic_all(c: &mut Criterion) {
    use skyroute::ui::{Action, app::App, update};
    let case1 = Scenario::from_toml("case1", skyroute_core::scenario::CASE1_TOML).unwrap();
    for (name, s) in [("traffic/case1", case1), ("traffic/20-aircraft", crowded())] {
        let rules = Rules::for_scenario(&s).unwrap();
        let mut search = Search::new(rules.clone(), SearchOptions::default()).expect("search");
        assert!(search.run().is_some(), "{name} has a route");
        let exp = search.stats().expanded;
        let t = median(21, || {
            search.reset(rules.clone()).unwrap();
            black_box(search.run());
        });
        report(name, "skyroute", t, exp as f64, None);
        c.bench_function(name, |b| {
            b.iter(|| {
                search.reset(rules.clone()).unwrap();
                black_box(search.run())
            })
        });
        // What a hotkey does: Amax up (and, the next time, down again)
        // through `update`, which makes the new rules (sharing the compiled
        // airspace) and replans: the search run to the end, the plan and
        // its terms.
        let hotkey = format!("{name} hotkey");
        let mut app = App::new(s, None).expect("app");
        let mut up = true;
        let mut press = || {
            update(&mut app, Action::Amax(if up { 5.0 } else { -5.0 }));
            up = !up;
            app.search().stats().expanded
        };
        let exp = press() + press();
        let t = median(21, || {
            press();
        });
        report(&hotkey, "skyroute", t, exp as f64 / 2.0, None);
        c.bench_function(&hotkey, |b| b.iter(&mut press));
    }
}

// ---------------------------------------------------------------------------
// Render.

fn render_all(c: &mut Criterion) {
    use ratatui::{Terminal, backend::TestBackend};
    use skyroute::ui::{
        app::App,
        render::render,
        theme::{ColorMode, Look},
    };
    let s = Scenario::from_toml("case1", skyroute_core::scenario::CASE1_TOML).unwrap();
    let app = App::new(s, None).unwrap();
    let look = Look {
        ascii: false,
        color: ColorMode::True,
    };
    let mut term = Terminal::new(TestBackend::new(120, 40)).unwrap();
    let t = median(51, || {
        term.draw(|f| render(&app, look, f.area(), f.buffer_mut()))
            .unwrap();
    });
    eprintln!(
        "{:<28} {:<12} {:>10.3} ms/frame",
        "render/case1 120x40",
        "skyroute",
        t.as_secs_f64() * 1e3
    );
    c.bench_function("render/case1 120x40", |b| {
        b.iter(|| {
            term.draw(|f| render(&app, look, f.area(), f.buffer_mut()))
                .unwrap();
        })
    });
}

// ---------------------------------------------------------------------------
// Polygons: the simple-polygon test, and compiling a polygon area.

/// A star-shaped polygon of `n` vertices about `(cx, cy)`, so simple: a
/// wavy radius about `r`, each vertex jittered by up to half a nmi
/// (a fixed hash of its index).
fn wavy_polygon(n: usize, cx: f64, cy: f64, r: f64) -> Vec<skyroute_core::Vec2> {
    (0..n)
        .map(|k| {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            let jitter = ((k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11) as f64
                / (1u64 << 53) as f64
                - 0.5;
            let rr = r * (1.0 + 0.15 * (9.0 * t).sin()) + jitter;
            skyroute_core::v2(cx + rr * t.cos(), cy + rr * t.sin())
        })
        .collect()
}

/// A 512 x 512 grid of 1 nmi cells with one restricted polygon of `n`
/// vertices over most of it.
fn polygon_scenario(n: usize) -> Scenario {
    let pts: Vec<String> = wavy_polygon(n, 256.0, 256.0, 200.0)
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p.x, p.y))
        .collect();
    let text = format!(
        "name = \"polygon {n}\"\n[grid]\ncols = 512\nrows = 512\ncell_nmi = 1.0\n\
         [aircraft]\nstart = [1.5, 1.5]\ngoal = [510.5, 510.5]\nspeed_kt = 450.0\n\
         [limits]\namax_deg = 45.0\n\
         [[restricted]]\nname = \"wavy\"\npolygon = [{}]\n",
        pts.join(", ")
    );
    Scenario::from_toml("polygon", &text).expect("the polygon scenario is valid")
}

fn polygon_all(c: &mut Criterion) {
    use skyroute_core::CompiledAirspace;
    use skyroute_core::model::geometry::TOUCH_EPS;
    use skyroute_core::model::polygon::polygon_self_intersects;
    let mut g = c.benchmark_group("polygon");
    g.sample_size(10);
    for n in [10_000, 100_000] {
        let pts = wavy_polygon(n, 256.0, 256.0, 200.0);
        assert!(!polygon_self_intersects(&pts), "the wavy polygon is simple");
        let mut crossed = pts.clone();
        crossed[n / 3] = pts[2 * n / 3];
        assert!(polygon_self_intersects(&crossed), "a vertex moved across");
        let t = median(5, || {
            black_box(polygon_self_intersects(&pts));
        });
        let name = format!("polygon/simple {n}");
        eprintln!(
            "{name:<30} skyroute      {:>10.3} ms",
            t.as_secs_f64() * 1e3
        );
        g.bench_function(format!("simple {n}"), |b| {
            b.iter(|| polygon_self_intersects(black_box(&pts)))
        });
    }
    // Compiling checks the whole scenario again (the simple test included),
    // then marks every move that touches the polygon.
    let s = polygon_scenario(10_000);
    let compiled = CompiledAirspace::compile(&s).expect("compiles");
    // Its masks, on a sample of moves across the boundary, are what the
    // shape's distance says.
    let shape = &s.restricted[0].shape;
    let (grid, moves) = (compiled.grid(), compiled.moves());
    for k in 0..4000u32 {
        let (col, row) = (56 + k % 400, 40 + (k * 7919) % 432);
        let from = grid.id(col, row);
        for (dir, m) in moves.moves.iter().enumerate() {
            let to = grid.id((col as i32 + m.dx) as u32, (row as i32 + m.dy) as u32);
            let touches = shape.segment_distance(grid.centre(from), grid.centre(to)) <= TOUCH_EPS;
            assert_eq!(
                compiled.obstacles().blocks(from, dir).is_some(),
                touches,
                "move {dir} from ({col}, {row})"
            );
        }
    }
    let t = median(3, || {
        black_box(CompiledAirspace::compile(&s).unwrap());
    });
    let name = "polygon/compile 10k 512x512";
    eprintln!(
        "{name:<30} skyroute      {:>10.3} ms",
        t.as_secs_f64() * 1e3
    );
    g.bench_function("compile 10k 512x512", |b| {
        b.iter(|| CompiledAirspace::compile(black_box(&s)).unwrap())
    });
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = config();
    targets = movingai_all, headings_all, traffic_all, render_all, polygon_all
}
criterion_main!(benches);
