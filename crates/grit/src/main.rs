//! The `grit` command: see `grit --help` and the crate documentation.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::Parser;
use grit::cli::Cli;
use tracing_subscriber::EnvFilter;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => "warn",
        1 => "info",
        2 => "debug",
        _ => "trace",
    };
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(level));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .init();
    // SIGINT/SIGTERM: the first one stops the run after the current step (final snapshot and
    // checkpoint written); a second one ends the process at once.
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    if let Err(e) = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            eprintln!("grit: second interrupt: exiting now (the last complete checkpoint stays)");
            std::process::exit(130);
        }
        eprintln!("grit: interrupt: stopping after the current step (again to quit at once)");
    }) {
        tracing::warn!("no SIGINT/SIGTERM handler ({e}): an interrupt ends the run at once");
    }
    match grit::commands::dispatch_until_stopped(&cli, &stop) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ grit::commands::CliError::Interrupted { .. }) => {
            eprintln!("grit: {e}");
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("grit: {e}");
            ExitCode::FAILURE
        }
    }
}
