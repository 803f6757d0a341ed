//! The `movingai` command: run a Moving AI benchmark scenario file with the
//! planner and compare every length with the optimal one.

use skyroute_core::movingai::{RunOptions, run_scen};
use skyroute_core::search::{Heuristic, JumpPoints, SearchOptions};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of a `movingai` command: run a benchmark scenario file.
#[derive(clap::Args, Debug, Clone, PartialEq, Eq)]
pub struct MovingAiArgs {
    /// `MAP.map MAP.map.scen`, or the scenario file alone (its map is the
    /// path without `.scen`, or the map it names, beside it), or the map
    /// alone (its scenario is `MAP.map.scen` beside it).
    #[arg(required = true, num_args = 1..=2, value_name = "FILES")]
    pub files: Vec<PathBuf>,
    /// The map file, when only the scenario file is given.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Use Dijkstra's algorithm (H = 0) instead of A*.
    #[arg(long)]
    pub dijkstra: bool,
    /// Run every N-th query only.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,
    /// Search state by state, without jump point search (which the planner
    /// otherwise uses on maps open enough that it pays: same lengths, far
    /// fewer expansions).
    #[arg(long, conflicts_with = "jump_points")]
    pub no_jump_points: bool,
    /// Search by jump points even where the map is too cluttered for them
    /// to pay.
    #[arg(long)]
    pub jump_points: bool,
    /// Print every query's result.
    #[arg(long)]
    pub verbose: bool,
}

impl MovingAiArgs {
    /// The scenario file and the map file, if one is named.
    pub fn paths(&self) -> Result<(PathBuf, Option<PathBuf>), String> {
        let is_scen = |p: &Path| p.extension().is_some_and(|e| e == "scen");
        match (self.files.as_slice(), &self.map) {
            ([map, scen], None) => Ok((scen.clone(), Some(map.clone()))),
            ([_, _], Some(_)) => Err("a map twice: give `MAP SCEN` or `SCEN --map MAP`".into()),
            ([scen], map) if is_scen(scen) => Ok((scen.clone(), map.clone())),
            ([map], None) => {
                let mut scen = map.clone().into_os_string();
                scen.push(".scen");
                Ok((PathBuf::from(scen), Some(map.clone())))
            }
            ([file], Some(_)) => Err(format!(
                "expected a scenario file (.scen) with --map, found {}",
                file.display()
            )),
            _ => Err("expected MAP.map MAP.map.scen, or one of them".into()),
        }
    }
}

/// Runs a `movingai` command: prints the summary and any mismatch. Exit
/// codes: 0 every result matches, 1 some do not, 2 bad input.
pub fn run_cli(args: &MovingAiArgs) -> ExitCode {
    let (scen, map) = match args.paths() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("skyroute movingai: {e}");
            return ExitCode::from(2);
        }
    };
    let opts = RunOptions {
        search: SearchOptions {
            jump_points: match (args.no_jump_points, args.jump_points) {
                (true, _) => JumpPoints::Off,
                (false, true) => JumpPoints::On,
                (false, false) => JumpPoints::Auto,
            },
            ..super::search_options(args.dijkstra)
        },
        every: args.every as usize,
    };
    let run = match run_scen(&scen, map.as_deref(), opts) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("skyroute: {e}");
            return ExitCode::from(2);
        }
    };
    if args.verbose {
        for r in &run.results {
            let q = &r.query;
            let len = r.length.map_or("none".to_string(), |l| format!("{l:.5}"));
            println!(
                "{}\t{}\t({},{})->({},{})\toptimal {}\tfound {len}\t{} expanded\t{:.3} ms{}",
                q.line,
                q.bucket,
                q.start_x,
                q.start_y,
                q.goal_x,
                q.goal_y,
                q.optimal,
                r.expanded,
                r.elapsed.as_secs_f64() * 1e3,
                if r.ok { "" } else { "\tMISMATCH" }
            );
        }
    }
    let algo = match (run.heuristic == Heuristic::Dijkstra, run.jump_points) {
        (false, true) => "A* by jump points",
        (false, false) => "A*",
        (true, true) => "Dijkstra by jump points",
        (true, false) => "Dijkstra",
    };
    println!("{} ({algo}): {}", run.scen, run.summary);
    if run.summary.mismatches > 0 {
        eprint!("{}", run.mismatch_report());
        return ExitCode::from(1);
    }
    ExitCode::SUCCESS
}
