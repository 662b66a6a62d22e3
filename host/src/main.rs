//! `cet`: the Character Evolution Tool.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = cet::cli::Cli::parse();
    match cet::cli::run(cli) {
        Ok(code) => code,
        Err(message) => {
            eprintln!("cet: error: {message}");
            ExitCode::FAILURE
        }
    }
}
