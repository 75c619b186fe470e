//! `mshgnn`: parses the command line and reports errors; the work happens in the library.

use clap::Parser;
use mshgnn_trainer::cli::Cli;
use mshgnn_trainer::output::error_message;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.run().and_then(|()| mshgnn_trainer::output::flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error_message(&e));
            ExitCode::FAILURE
        }
    }
}
