//! What a shell and `man` need from the command line: completion scripts and a manual page,
//! both generated from the parser itself so they never list an option that does not exist.

use std::io::Write;

use clap::{Args, CommandFactory, ValueEnum};

/// A shell with a completion script.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum Shell {
    /// Bash: `source <(vbi completions bash)`.
    Bash,
    /// Zsh: write it as `_vbi` in a directory of `$fpath`.
    Zsh,
    /// Fish: write it to `~/.config/fish/completions/vbi.fish`.
    Fish,
}

/// Arguments of `vbi completions`.
#[derive(Debug, Args)]
pub(crate) struct CompletionsArgs {
    /// The shell to complete in.
    #[arg(value_enum, ignore_case = true)]
    shell: Shell,
}

/// Print the completion script of `args.shell` on stdout.
pub(crate) fn completions(args: &CompletionsArgs) -> Result<(), super::CliError> {
    let shell = match args.shell {
        Shell::Bash => clap_complete::Shell::Bash,
        Shell::Zsh => clap_complete::Shell::Zsh,
        Shell::Fish => clap_complete::Shell::Fish,
    };
    // Generated into memory first: `generate` panics on a failed write (a closed pipe), and
    // a full disk must end with the exit code of every other output.
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut super::Cli::command(), "vbi", &mut script);
    std::io::stdout().lock().write_all(&script)?;
    Ok(())
}

/// Print the manual page `vbi(1)` (roff) on stdout: `vbi man > vbi.1; man ./vbi.1`.
pub(crate) fn man() -> Result<(), super::CliError> {
    let mut page = Vec::new();
    clap_mangen::Man::new(super::Cli::command()).render(&mut page)?;
    std::io::stdout().lock().write_all(&page)?;
    Ok(())
}
