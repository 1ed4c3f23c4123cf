//! The `hybridnav` binary: a thin clap front over the library. Exit status: 0 success,
//! 1 a run that did not succeed (a value, not an error), 2 bad input or usage.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(code) => code,
        Err(e) => {
            // One line, nothing in it that acts on the terminal (names come from files).
            eprintln!("hybridnav: error: {}", hybridnav::escape::printable(&format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}
