//! `vbi vehicle ...`: list built-in vehicles, print matrices and natural frequencies.

use clap::Subcommand;

use super::CliError;

#[derive(Debug, Subcommand)]
pub(crate) enum VehicleCommand {
    /// List the built-in vehicles.
    List,
}

pub(crate) fn run(cmd: VehicleCommand) -> Result<(), CliError> {
    match cmd {
        VehicleCommand::List => Ok(()),
    }
}
