//! The command line: `plan`, `fly` and `random`.
//!
//! Exit codes: 0 success, 2 bad input or usage, 3 no route.

use crate::plan::{plan, relaxations};
use crate::random::{RandomSpec, random_scenario};
use crate::report;
use crate::rules::Rules;
use crate::scenario::Scenario;
use crate::simulation::fly;
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "skyroute",
    version,
    about = "Safe, fuel-efficient routes for a civil airplane: constrained A* (Xie and Zhong) over a gridded airspace"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Plan a route with the forecast known at t = 0.
    Plan {
        /// The scenario file (TOML).
        file: PathBuf,
        /// Largest turn at any waypoint, degrees (0 to 180).
        #[arg(long)]
        amax: Option<f64>,
        /// Largest distance from the reference route, nmi, or `none`.
        #[arg(long)]
        dmax: Option<String>,
        /// Separation minimum, nmi.
        #[arg(long)]
        sep: Option<f64>,
        /// Move directions: 8, 16 or 32.
        #[arg(long)]
        neighborhood: Option<u32>,
        /// Use Dijkstra's algorithm (H = 0) instead of A*.
        #[arg(long)]
        dijkstra: bool,
        #[arg(long, value_enum, default_value_t = PlanFormat::Text)]
        format: PlanFormat,
    },
    /// Fly the planned route in simulated time, replanning on each forecast update.
    Fly {
        file: PathBuf,
        #[arg(long)]
        dijkstra: bool,
        #[arg(long, value_enum, default_value_t = FlyFormat::Text)]
        format: FlyFormat,
    },
    /// Print a random scenario (seeded, reproducible) that has a route.
    Random {
        #[arg(long)]
        seed: u64,
        #[arg(long, default_value_t = 30)]
        cols: u32,
        #[arg(long, default_value_t = 30)]
        rows: u32,
        /// Number of static areas.
        #[arg(long, default_value_t = 4)]
        restricted: usize,
        /// Number of weather cells.
        #[arg(long, default_value_t = 2)]
        weather: usize,
        /// Number of other aircraft.
        #[arg(long, default_value_t = 2)]
        traffic: usize,
    },
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum PlanFormat {
    Text,
    Json,
    Geojson,
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum FlyFormat {
    Text,
    Json,
}

fn usage_error(msg: String) -> ExitCode {
    eprintln!("skyroute: {msg}");
    ExitCode::from(2)
}

fn load(file: &PathBuf) -> Result<Scenario, ExitCode> {
    Scenario::load(file).map_err(|e| {
        eprintln!("skyroute: {e}");
        ExitCode::from(2)
    })
}

/// Applies the command-line overrides of the limits to a scenario.
fn apply_overrides(
    s: &mut Scenario,
    amax: Option<f64>,
    dmax: Option<&str>,
    sep: Option<f64>,
    neighborhood: Option<u32>,
) -> Result<(), String> {
    if let Some(a) = amax {
        if !(a.is_finite() && (0.0..=180.0).contains(&a)) {
            return Err(format!("--amax: expected degrees from 0 to 180, found {a}"));
        }
        s.limits.amax_deg = a;
    }
    if let Some(d) = dmax {
        s.limits.dmax_nmi = if d.eq_ignore_ascii_case("none") {
            None
        } else {
            match d.parse::<f64>() {
                Ok(x) if x.is_finite() && x >= 0.0 => Some(x),
                _ => {
                    return Err(format!(
                        "--dmax: expected a distance of at least 0 nmi or `none`, found `{d}`"
                    ));
                }
            }
        };
    }
    if let Some(x) = sep {
        if !(x.is_finite() && x >= 0.0) {
            return Err(format!(
                "--sep: expected a distance of at least 0 nmi, found {x}"
            ));
        }
        s.limits.separation_nmi = x;
    }
    if let Some(n) = neighborhood {
        s.search.neighborhood = n.try_into().map_err(|e| format!("--neighborhood: {e}"))?;
    }
    Ok(())
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Plan {
            file,
            amax,
            dmax,
            sep,
            neighborhood,
            dijkstra,
            format,
        } => {
            let mut s = match load(&file) {
                Ok(s) => s,
                Err(code) => return code,
            };
            if let Err(e) = apply_overrides(&mut s, amax, dmax.as_deref(), sep, neighborhood) {
                return usage_error(e);
            }
            let rules = Rules::for_scenario(&s);
            let p = match plan(&rules, dijkstra) {
                Ok(p) => p,
                Err(e) => return usage_error(e.to_string()),
            };
            let relax = if p.found() {
                None
            } else {
                match relaxations(&rules, dijkstra) {
                    Ok(r) => Some(r),
                    Err(e) => return usage_error(e.to_string()),
                }
            };
            let mut out = match format {
                PlanFormat::Text => report::plan_text(&rules, &p, relax.as_ref(), &s.name),
                PlanFormat::Json => {
                    let mut v = report::plan_json(&rules, &p, relax.as_ref(), &s.name);
                    if dijkstra {
                        v["search"]["algorithm"] = "dijkstra".into();
                    }
                    serde_json::to_string_pretty(&v).expect("json")
                }
                PlanFormat::Geojson => serde_json::to_string_pretty(&report::plan_geojson(
                    &rules,
                    &p,
                    relax.as_ref(),
                    &s.name,
                ))
                .expect("json"),
            };
            if !out.ends_with('\n') {
                out.push('\n');
            }
            print!("{out}");
            if p.found() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(3)
            }
        }
        Command::Fly {
            file,
            dijkstra,
            format,
        } => {
            let s = match load(&file) {
                Ok(s) => s,
                Err(code) => return code,
            };
            let f = match fly(&s, dijkstra) {
                Ok(f) => f,
                Err(e) => return usage_error(e.to_string()),
            };
            match format {
                FlyFormat::Text => print!("{}", report::flight_text(&f, &s.name)),
                FlyFormat::Json => println!(
                    "{}",
                    serde_json::to_string_pretty(&report::flight_json(&f, &s.name)).expect("json")
                ),
            }
            if f.arrived {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(3)
            }
        }
        Command::Random {
            seed,
            cols,
            rows,
            restricted,
            weather,
            traffic,
        } => {
            if !(1..=crate::scenario::MAX_GRID_SIDE).contains(&cols)
                || !(1..=crate::scenario::MAX_GRID_SIDE).contains(&rows)
            {
                return usage_error(format!(
                    "--cols and --rows: expected 1 to {} cells",
                    crate::scenario::MAX_GRID_SIDE
                ));
            }
            let spec = RandomSpec {
                seed,
                cols,
                rows,
                restricted,
                weather,
                traffic,
            };
            match random_scenario(&spec) {
                Some(s) => {
                    print!("{}", s.to_toml());
                    ExitCode::SUCCESS
                }
                None => {
                    eprintln!(
                        "skyroute: no draw of {} for seed {seed} had a route; use fewer obstacles",
                        crate::random::MAX_DRAWS
                    );
                    ExitCode::from(3)
                }
            }
        }
    }
}
