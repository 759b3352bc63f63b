//! `swarm-hh`: run the facade-cleaning swarm, reproduce the paper's experiments, retarget the
//! swarm to rendezvous.

mod cli;
mod tune;
mod view;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::execute(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
