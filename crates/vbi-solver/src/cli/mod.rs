//! Command-line front end: argument types and dispatch. Each subcommand lives in its own module.

use clap::{Parser, Subcommand};

mod vehicle;

/// Vehicle-bridge interaction by Kane's method.
#[derive(Debug, Parser)]
#[command(name = "vbi", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Inspect vehicle models: list, matrices, frequencies.
    #[command(subcommand)]
    Vehicle(vehicle::VehicleCommand),
}

/// Errors of the command line, each with its exit code.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: files, models, scenarios, arguments.
    #[error("{0}")]
    Input(String),
    /// Numerical failure.
    #[error("{0}")]
    Numerical(String),
    /// Output could not be written.
    #[error("writing output: {0}")]
    Io(#[from] std::io::Error),
}

impl CliError {
    /// Process exit code: 2 bad input, 3 numerical failure, 1 other.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Numerical(_) => 3,
            CliError::Io(_) => 1,
        }
    }
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Vehicle(cmd) => vehicle::run(cmd),
    }
}
