use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    skyroute::cli::run(skyroute::cli::Cli::parse())
}
