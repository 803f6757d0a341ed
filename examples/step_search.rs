//! Steps the search of case 1 one expansion at a time, as the terminal UI
//! does, and prints what each of the first expansions did with its moves.
//!
//! `cargo run --release --example step_search`

use skyroute_core::rules::{Rule, Rules};
use skyroute_core::scenario::{CASE1_TOML, Scenario};
use skyroute_core::search::{Outcome, Search, SearchOptions, Step};

fn main() -> Result<(), skyroute_core::error::Error> {
    let scenario = Scenario::from_toml("case1.toml", CASE1_TOML)?;
    let rules = Rules::for_scenario(&scenario)?;
    let grid = *rules.grid();
    let mut search = Search::new(rules, SearchOptions::default())?;
    let mut n = 0;
    loop {
        match search.step() {
            Step::Expanded(e) => {
                n += 1;
                if n <= 5 {
                    let (col, row) = grid.col_row(e.cell);
                    let opened = e
                        .successors
                        .iter()
                        .filter(|s| matches!(s.outcome, Outcome::Opened(_)))
                        .count();
                    // How many moves each rule rejected.
                    let rejected: Vec<String> = Rule::ALL
                        .iter()
                        .filter_map(|&rule| {
                            let k = e
                                .successors
                                .iter()
                                .filter(|s| s.outcome == Outcome::Rejected(rule))
                                .count();
                            (k > 0).then(|| format!("{} {k}", rule.as_str()))
                        })
                        .collect();
                    println!(
                        "expansion {n}: cell ({col}, {row}) at t = {:.1} s, cost so far {:.2}, H {:.2}; \
                         {opened} moves opened, rejected: [{}]",
                        e.t,
                        e.cost_so_far,
                        e.h,
                        rejected.join(", ")
                    );
                }
            }
            Step::Found => {
                let route = search.route().expect("found");
                println!(
                    "found after {n} expansions: {} waypoints",
                    route.cells.len()
                );
                break;
            }
            Step::Exhausted => {
                println!("no route after {n} expansions");
                break;
            }
        }
    }
    Ok(())
}
