//! The command line: the TUI (the default), `plan`, `fly`, `random` and
//! `render`.
//!
//! Exit codes: 0 success, 2 bad input or usage, 3 no route.

pub mod movingai;
pub mod report;

use crate::error::Error;
use clap::{Parser, Subcommand, ValueEnum};
use skyroute_core::RandomError;
use skyroute_core::plan::plan;
use skyroute_core::random::{RandomSpec, random_scenario};
use skyroute_core::relax::{RelaxOptions, relaxations};
use skyroute_core::rules::Rules;
use skyroute_core::scenario::Scenario;
use skyroute_core::search::{Heuristic, SearchOptions};
use skyroute_core::simulation::fly;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

#[derive(Parser, Debug)]
#[command(
    name = "skyroute",
    version,
    about = "Safe, fuel-efficient routes for a civil airplane: constrained A* (Xie and Zhong) over a gridded airspace"
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// With no command: the terminal UI.
    #[command(flatten)]
    pub tui: TuiArgs,
}

/// What the terminal UI opens.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct TuiArgs {
    /// A scenario file; without one, the paper's case 1 (embedded).
    pub file: Option<PathBuf>,
    /// Open a random scenario from this seed instead.
    #[arg(long, conflicts_with = "file")]
    pub random: Option<u64>,
    /// Draw with ASCII only, for terminals without Unicode.
    #[arg(long)]
    pub ascii: bool,
    /// Where `w` saves the scenario (default: beside the file, or
    /// skyroute-scenario.toml).
    #[arg(long)]
    pub save: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Open the terminal UI (also what `skyroute` or `skyroute FILE` does).
    Tui(TuiArgs),
    /// Draw one frame of the UI, after replaying keys, to stdout as text.
    Render {
        file: PathBuf,
        /// Terminal size, columns x rows.
        #[arg(long, default_value = "80x24")]
        size: String,
        // The help is given as a string: rustdoc would read `<Enter>` in a
        // doc comment as an HTML tag.
        #[arg(
            long,
            default_value = "",
            help = "Keys to replay first: characters, and <Enter>, <Esc>, <Space>, <Left>, <Right>, <Up>, <Down>, <C-c>"
        )]
        keys: String,
        #[arg(long)]
        ascii: bool,
    },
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
        /// Depart from the start gate this many seconds after t = 0 (what
        /// traffic and moving weather are timed from), 0 to 86400.
        #[arg(long, value_name = "SECONDS")]
        delay: Option<f64>,
        /// Use Dijkstra's algorithm (H = 0) instead of A*.
        #[arg(long)]
        dijkstra: bool,
        /// Wall-clock seconds for the search of changes that would give a
        /// route, when there is none.
        #[arg(long, value_name = "SECONDS", default_value_t = skyroute_core::relax::DEFAULT_BUDGET_S)]
        relax_budget: f64,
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
    /// Run every query of a Moving AI benchmark scenario file and check the
    /// optimal lengths (exit 1 on any mismatch).
    Movingai(movingai::MovingAiArgs),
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

/// The search options of the `--dijkstra` flag: Dijkstra's algorithm
/// (H = 0), or A* with the best H; jump points as by default.
fn search_options(dijkstra: bool) -> SearchOptions {
    SearchOptions {
        heuristic: if dijkstra {
            Heuristic::Dijkstra
        } else {
            Heuristic::Best
        },
        ..SearchOptions::default()
    }
}

/// Runs `work`; when stderr is a terminal and it takes over a second, says
/// on stderr what is being done until it ends (the line is then cleared).
fn with_progress<T>(what: &str, work: impl FnOnce() -> T) -> T {
    use std::io::IsTerminal;
    use std::sync::mpsc;
    if !std::io::stderr().is_terminal() {
        return work();
    }
    let (done, wait) = mpsc::channel::<()>();
    let what = what.to_string();
    let shown = std::thread::spawn(move || {
        if wait.recv_timeout(Duration::from_secs(1)).is_err() {
            eprint!("skyroute: {what}...");
            let _ = wait.recv();
            eprint!("\r\x1b[2K");
        }
    });
    let out = work();
    let _ = done.send(());
    let _ = shown.join();
    out
}

fn usage_error(msg: String) -> ExitCode {
    eprintln!("skyroute: {msg}");
    ExitCode::from(2)
}

/// Prints an error of the UI; bad input exits 2, a terminal that fails 1.
fn ui_error(e: Error) -> ExitCode {
    eprintln!("skyroute: {e}");
    match e {
        Error::Keys { .. } | Error::Core(_) => ExitCode::from(2),
        Error::Terminal(_) => ExitCode::from(1),
    }
}

/// Loads a scenario file (TOML, or a Moving AI map), printing the error.
fn load(file: &Path) -> Result<Scenario, ExitCode> {
    skyroute_core::load::open(file).map_err(|e| {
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

/// The largest frame `render` draws: columns and rows.
pub const MAX_RENDER_SIZE: (u16, u16) = (2000, 1000);

fn parse_size(s: &str) -> Result<(u16, u16), String> {
    let (max_w, max_h) = MAX_RENDER_SIZE;
    let expected = || {
        format!(
            "--size: expected COLUMNSxROWS such as 80x24, 1 to {max_w} by 1 to {max_h}, found `{s}`"
        )
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(expected)?;
    let n = |x: &str, max: u16| match x.trim().parse::<u16>() {
        Ok(v) if (1..=max).contains(&v) => Ok(v),
        _ => Err(expected()),
    };
    Ok((n(w, max_w)?, n(h, max_h)?))
}

/// The scenario the TUI opens, loaded before the terminal is touched.
fn tui_scenario(args: &TuiArgs) -> Result<(Scenario, Option<PathBuf>), ExitCode> {
    if let Some(seed) = args.random {
        let spec = RandomSpec {
            seed,
            ..RandomSpec::default()
        };
        return random_scenario(&spec)
            .map(|s| (s, None))
            .map_err(|e| usage_error(format!("random seed {seed}: {e}")));
    }
    match &args.file {
        Some(f) => load(f).map(|s| (s, Some(f.clone()))),
        None => Ok((
            Scenario::from_toml("case1.toml (embedded)", skyroute_core::scenario::CASE1_TOML)
                .expect("the embedded case 1 is valid"),
            None,
        )),
    }
}

fn run_tui(args: TuiArgs) -> ExitCode {
    use crate::ui::{app::App, theme::ColorMode, theme::Look};
    let (scenario, source) = match tui_scenario(&args) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let mut app = match App::new(scenario, source) {
        Ok(a) => a,
        Err(e) => return ui_error(e),
    };
    if let Some(p) = args.save {
        app.set_save_path(p);
    }
    if let Some(seed) = args.random {
        // R goes on to the next seed from here.
        app.set_seed(seed);
    }
    let look = Look {
        ascii: args.ascii,
        color: ColorMode::detect(),
    };
    match crate::ui::run(app, look) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => ui_error(e),
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> ExitCode {
    let Some(command) = cli.command else {
        return run_tui(cli.tui);
    };
    match command {
        Command::Tui(args) => run_tui(args),
        Command::Movingai(args) => movingai::run_cli(&args),
        Command::Render {
            file,
            size,
            keys,
            ascii,
        } => {
            use crate::ui::{app::App, keymap::parse_keys, theme::ColorMode, theme::Look};
            let (w, h) = match parse_size(&size) {
                Ok(x) => x,
                Err(e) => return usage_error(e),
            };
            let keys = match parse_keys(&keys) {
                Ok(k) => k,
                Err(e) => return ui_error(e),
            };
            let s = match load(&file) {
                Ok(s) => s,
                Err(code) => return code,
            };
            let app = match App::new(s, Some(file)) {
                Ok(a) => a,
                Err(e) => return ui_error(e),
            };
            let look = Look {
                ascii,
                color: ColorMode::None,
            };
            print!("{}", crate::ui::render_frame(app, &keys, look, w, h));
            ExitCode::SUCCESS
        }
        Command::Plan {
            file,
            amax,
            dmax,
            sep,
            neighborhood,
            delay,
            dijkstra,
            relax_budget,
            format,
        } => {
            let budget = match relax_budget {
                b if b.is_finite() && b > 0.0 && b <= 86_400.0 => Duration::from_secs_f64(b),
                b => {
                    return usage_error(format!(
                        "--relax-budget: expected seconds above 0 and at most 86400, found {b}"
                    ));
                }
            };
            let mut s = match load(&file) {
                Ok(s) => s,
                Err(code) => return code,
            };
            if let Err(e) = apply_overrides(&mut s, amax, dmax.as_deref(), sep, neighborhood) {
                return usage_error(e);
            }
            let in_file =
                |e: &dyn std::fmt::Display| usage_error(format!("{}: {e}", file.display()));
            let mut rules = match Rules::for_scenario(&s) {
                Ok(r) => r,
                Err(e) => return in_file(&e),
            };
            match delay {
                None => {}
                Some(d) if d.is_finite() && (0.0..=86_400.0).contains(&d) => rules.t0 = d,
                Some(d) => {
                    return usage_error(format!(
                        "--delay: expected seconds from 0 to 86400, found {d}"
                    ));
                }
            }
            let p = match plan(&rules, search_options(dijkstra)) {
                Ok(p) => p,
                Err(e) => return in_file(&e),
            };
            let relax = if p.found() {
                None
            } else {
                let options = RelaxOptions {
                    search: search_options(dijkstra),
                    budget,
                };
                match with_progress("searching for changes that give a route", || {
                    relaxations(&rules, options)
                }) {
                    Ok(r) => Some(r),
                    Err(e) => return in_file(&e),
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
            let f = match fly(&s, search_options(dijkstra)) {
                Ok(f) => f,
                Err(e) => return usage_error(format!("{}: {e}", file.display())),
            };
            match format {
                FlyFormat::Text => print!("{}", report::flight_text(&f, &s.name)),
                FlyFormat::Json => println!(
                    "{}",
                    serde_json::to_string_pretty(&report::flight_json(&f, &s.name)).expect("json")
                ),
            }
            // 4: the flight broke a rule or could not arrive.
            if f.status().is_clean() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(4)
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
            if !(1..=skyroute_core::scenario::MAX_GRID_SIDE).contains(&cols)
                || !(1..=skyroute_core::scenario::MAX_GRID_SIDE).contains(&rows)
            {
                return usage_error(format!(
                    "--cols and --rows: expected 1 to {} cells",
                    skyroute_core::scenario::MAX_GRID_SIDE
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
                Ok(s) => {
                    print!("{}", s.to_toml());
                    ExitCode::SUCCESS
                }
                Err(e @ RandomError::NoRoute { .. }) => {
                    eprintln!("skyroute: seed {seed}: {e}");
                    ExitCode::from(3)
                }
                Err(e) => usage_error(format!("random: {e}")),
            }
        }
    }
}
