//! The `vbi` command line and what only a person looking at results needs: the progress display
//! of sweeps, plots, and the reproduction of the paper's tables and figures with its report.
//!
//! Everything numerical is in `vbi-solver`; this crate parses, prints and draws. It is a crate of
//! its own so that a simulator embedding the solver compiles none of clap, indicatif and plotters.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

/// A message on stderr: like `eprintln!`, which panics when stderr is closed, but ignoring a
/// failed write (there is nowhere left to report it).
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

pub mod cli;
pub mod plot;
pub mod progress;
pub mod reproduce;
