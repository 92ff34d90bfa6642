//! Command-line front end: argument types and dispatch. Each subcommand lives in its own module.

use clap::{Parser, Subcommand};

mod args;
mod bench;
mod bridge;
mod codegen;
mod merge;
mod reproduce;
mod run;
mod shell;
mod slurm;
mod sweep;
mod vehicle;

/// The top-level about text: what the tool does, not the crate's description.
const ABOUT: &str = "Trucks crossing multi-span bridges: the dynamic amplification (DAF) of every \
span's midspan moment and the viaduct amplification (VAF), with vehicle models derived by \
Kane's method, hogged spans and ISO 8608 road roughness.";

/// Examples shown after the options of `vbi --help`.
const EXAMPLES: &str = "Examples:
  vbi run                                        the default crossing (B-double, 15 x 28 m, 100 km/h)
  vbi run --vehicle sa6 --spans 5 --speed-kmh 80 --roughness B
  vbi run --scenario s.ron --json > run.json     the result as JSON (docs/json.md)
  vbi vehicle list                               the built-in vehicles
  vbi vehicle matrices b-double --json           M, C, K and the tyres as JSON
  vbi bridge modes --scenario s.ron --json       the bridge's frequencies and mode shapes
  vbi sweep --speed-kmh 60:120:10 --spans 1,5,15 --out sweep.csv
  vbi completions bash > ~/.local/share/bash-completion/completions/vbi
  vbi man > vbi.1

Exit codes: 0 success, 1 an output could not be written, 2 bad input, 3 numerical failure, 130 interrupted.";

/// Vehicle-bridge interaction by Kane's method.
#[derive(Debug, Parser)]
#[command(name = "vbi", version, about = ABOUT, after_help = EXAMPLES)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

impl Cli {
    /// For `vbi run`, the scenario it would run (file or default, options applied, validated)
    /// without running it; `None` for other subcommands. Lets tests throw argument vectors at
    /// the option handling in-process.
    pub fn run_scenario(
        &self,
    ) -> Option<Result<vbi_solver::crossing::scenario::Scenario, CliError>> {
        match &self.command {
            Command::Run(args) => Some(args.scenario()),
            _ => None,
        }
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Inspect vehicle models: list, matrices, frequencies.
    #[command(subcommand)]
    Vehicle(vehicle::VehicleCommand),
    /// Inspect a scenario's bridge: `vbi bridge modes`.
    #[command(subcommand)]
    Bridge(bridge::BridgeCommand),
    /// Benchmarks: `vbi bench derive`, `crossing`, `startup`, `stock`.
    #[command(subcommand)]
    Bench(bench::BenchCommand),
    /// Drive a vehicle over a viaduct: DAF per span and VAF.
    Run(Box<run::RunArgs>),
    /// A grid of crossings to a resumable CSV (parallel, shardable).
    Sweep(Box<sweep::SweepArgs>),
    /// Join sweep files (shards) into one.
    Merge(merge::MergeArgs),
    /// Write the script that runs a study as a Slurm job array of shards and merges them.
    Slurm(Box<slurm::SlurmArgs>),
    /// Reproduce the paper's table and figures: data, PNG/SVG plots and a report.
    Reproduce(reproduce::ReproduceArgs),
    /// Print a shell completion script: bash, zsh or fish.
    Completions(shell::CompletionsArgs),
    /// Print the manual page, vbi(1), in roff: `vbi man > vbi.1`.
    Man,
}

/// Errors of the command line, each with its exit code. The library's errors are carried as
/// they are, so the binary prints their whole chain of causes.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input that the command line itself finds (files, options).
    #[error("{0}")]
    Input(String),
    /// An option's value that the library refuses.
    #[error("option `--{name}`")]
    Axis {
        /// The option, without `--`.
        name: String,
        /// The cause.
        #[source]
        source: vbi_solver::study::AxisError,
    },
    /// A file given on the command line cannot be read, or an output cannot be written.
    #[error(transparent)]
    File(#[from] vbi_solver::files::FileError),
    /// A file cannot be written.
    #[error("cannot write `{path}`")]
    Write {
        /// The file or directory as given.
        path: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// Numerical failure found by the command line (a vehicle model that cannot be exported).
    #[error("vehicle `{name}`")]
    Numerical {
        /// The vehicle.
        name: String,
        /// The cause.
        #[source]
        source: kane_core::numeric::NumericError,
    },
    /// A vehicle could not be resolved or derived (bad input).
    #[error(transparent)]
    Vehicle(#[from] vbi_solver::vehicle::VehicleError),
    /// A vehicle description is unusable (bad input).
    #[error(transparent)]
    Model(#[from] kane_core::ModelError),
    /// A scenario is unusable (bad input).
    #[error(transparent)]
    Scenario(#[from] vbi_solver::crossing::scenario::ScenarioError),
    /// A crossing failed: bad input, or numerically.
    #[error(transparent)]
    Run(#[from] vbi_solver::crossing::scenario::RunError),
    /// A study is unusable (bad input).
    #[error(transparent)]
    Study(#[from] vbi_solver::study::StudyError),
    /// A sweep failed: bad input, a case numerically, or input/output.
    #[error(transparent)]
    Sweep(#[from] vbi_solver::study::sweep::SweepError),
    /// The stepper refused its parameters or the integration failed.
    #[error(transparent)]
    Integration(#[from] vbi_solver::crossing::integrate::IntegrationError),
    /// The reproduction of the paper failed: bad input, numerically, or writing its files.
    #[error(transparent)]
    Reproduce(Box<crate::reproduce::ReproduceError>),
    /// Standard output could not be written (a full disk, a closed pipe). Data go to stdout
    /// through `writeln!(..)?`, which lands here; files have their own variants, which name them.
    #[error("cannot write to stdout")]
    Io(#[from] std::io::Error),
}

impl From<crate::reproduce::ReproduceError> for CliError {
    fn from(e: crate::reproduce::ReproduceError) -> CliError {
        CliError::Reproduce(Box::new(e))
    }
}

impl CliError {
    /// True when the reader of stdout has gone away (`vbi run | head -1`): the binary then
    /// ends quietly with exit 0, as other Unix tools do. (Rust ignores `SIGPIPE`, so a write
    /// to a closed pipe returns `EPIPE` instead of ending the process.)
    pub fn is_closed_stdout(&self) -> bool {
        matches!(self, CliError::Io(e) if e.kind() == std::io::ErrorKind::BrokenPipe)
    }

    /// Process exit code: 2 bad input, 3 numerical failure, 1 other.
    pub fn exit_code(&self) -> u8 {
        use vbi_solver::crossing::integrate::IntegrationError;
        use vbi_solver::crossing::scenario::RunError;
        use vbi_solver::study::sweep::SweepError;
        let integration = |e: &IntegrationError| match e {
            IntegrationError::Parameter { .. } => 2,
            _ => 3,
        };
        match self {
            CliError::Input(_)
            | CliError::Axis { .. }
            | CliError::Vehicle(_)
            | CliError::Model(_)
            | CliError::Scenario(_)
            | CliError::Study(_) => 2,
            CliError::File(e) if e.is_input() => 2,
            CliError::File(_) => 1,
            CliError::Numerical { .. } => 3,
            CliError::Run(RunError::Scenario(_)) => 2,
            CliError::Run(RunError::History(_)) => 1,
            CliError::Run(RunError::Integration(e)) | CliError::Integration(e) => integration(e),
            CliError::Sweep(SweepError::Case { .. } | SweepError::Failed { .. }) => 3,
            CliError::Sweep(SweepError::Io(_) | SweepError::Busy { .. }) => 1,
            CliError::Sweep(SweepError::File(e)) if !e.is_input() => 1,
            CliError::Sweep(_) => 2,
            CliError::Reproduce(e) if e.is_input() => 2,
            CliError::Reproduce(e) if e.is_numerical() => 3,
            CliError::Write { .. } | CliError::Io(_) | CliError::Reproduce(_) => 1,
        }
    }
}

/// `n thing` or `n things`, for messages.
pub(crate) fn count(n: usize, thing: &str) -> String {
    format!("{n} {thing}{}", if n == 1 { "" } else { "s" })
}

/// The description of a vehicle given on the command line (file or built-in name).
pub(crate) fn load_vehicle(spec: &str) -> Result<kane_core::Vehicle, CliError> {
    Ok(vbi_solver::vehicle::description(spec)?)
}

/// The linear model of a vehicle, with an optional override of its static-load choice.
pub(crate) fn load_linear_vehicle(
    spec: &str,
    loads: Option<kane_core::StaticLoads>,
) -> Result<kane_core::numeric::LinearVehicle, CliError> {
    Ok(vbi_solver::vehicle::linear(spec, loads)?)
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Vehicle(cmd) => vehicle::run(cmd),
        Command::Bridge(cmd) => bridge::run(cmd),
        Command::Bench(cmd) => bench::run(cmd),
        Command::Run(args) => run::run(*args),
        Command::Sweep(args) => sweep::run(*args),
        Command::Merge(args) => merge::run(args),
        Command::Slurm(args) => slurm::run(*args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Completions(args) => shell::completions(&args),
        Command::Man => shell::man(),
    }
}
