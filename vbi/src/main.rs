//! The `vbi` command line. Data goes to stdout, messages to stderr.
//!
//! Exit codes: 0 success (also when the reader of stdout has gone away, as in `vbi ... | head`),
//! 2 bad input (usage, files, model or scenario errors), 3 numerical failure (instability,
//! non-finite results), 1 anything else (an output that cannot be written), 130 interrupted by a
//! signal (after removing the temporary files of the outputs being written).

#![forbid(unsafe_code)]

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

/// The end of a command line that the parser answered itself: help and version on stdout
/// (exit 0, or 1 if stdout cannot be written, unlike clap's own exit, which ignores that),
/// usage errors on stderr (exit 2).
fn parser_exit(e: &clap::Error) -> ExitCode {
    match e.print().and_then(|()| std::io::stdout().flush()) {
        Ok(()) => ExitCode::from(e.exit_code() as u8),
        Err(w) if e.use_stderr() || w.kind() == std::io::ErrorKind::BrokenPipe => {
            ExitCode::from(e.exit_code() as u8)
        }
        Err(w) => {
            let _ = writeln!(
                std::io::stderr(),
                "error: cannot write to stdout\n  caused by: {w}"
            );
            ExitCode::from(1)
        }
    }
}

fn main() -> ExitCode {
    // Ctrl-C, `kill` or a closed terminal: remove the temporary files of the outputs being
    // written (a history, a sweep's rewrite), then end as a shell reports an interrupted
    // command. A sweep's rows appended so far stay in its file for the next run to resume.
    let _ = ctrlc::set_handler(|| {
        vbi_solver::files::remove_unfinished();
        std::process::exit(130);
    });
    let cli = match vbi::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return parser_exit(&e),
    };
    match vbi::cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of stdout is gone (`vbi run | head -1`): stop quietly, as Unix tools do.
        Err(e) if e.is_closed_stdout() => ExitCode::SUCCESS,
        Err(e) => {
            // Written by hand, ignoring errors: `eprintln!` panics when stderr is a closed
            // pipe, and the exit code still tells what happened.
            let mut err = std::io::stderr().lock();
            let _ = writeln!(err, "error: {e}");
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                let _ = writeln!(err, "  caused by: {s}");
                source = s.source();
            }
            ExitCode::from(e.exit_code())
        }
    }
}
