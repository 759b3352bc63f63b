//! `swarm-hh`: run the facade-cleaning swarm, reproduce the paper's experiments, retarget the
//! swarm to rendezvous.

mod cli;
mod sbatch;
mod shell;
mod tune;
mod view;

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;

fn main() -> ExitCode {
    let result = match cli::Cli::try_parse() {
        Ok(args) => cli::execute(args),
        // Help and version as clap prints them (no subcommand: the help, exit 2).
        Err(e)
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) =>
        {
            e.exit()
        }
        Err(e) => Err(cli::CliError::usage(&e)),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.one_line());
            ExitCode::from(e.exit_code())
        }
    }
}
