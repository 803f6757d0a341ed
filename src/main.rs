use clap::Parser;
use skyroute::cli::{Cli, Command};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The terminal UI checks for a terminal before it touches one: without
    // one it is a usage error (exit 2), and it says what to run instead.
    if matches!(cli.command, None | Some(Command::Tui(_)))
        && let Err(e) = skyroute::ui::check_terminal()
    {
        eprintln!("skyroute: {e}");
        return ExitCode::from(2);
    }
    skyroute::cli::run(cli)
}
