//! `vbi merge`: join sweep files (shards) into one, each case once.

use std::path::PathBuf;

use clap::Args;

use super::CliError;

/// Arguments of `vbi merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Output CSV.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// Write the merged file even if cases of the study are missing or failed (they are
    /// listed on stderr); without it, an incomplete set of files is refused.
    #[arg(long)]
    allow_incomplete: bool,
    /// Sweep files to join (e.g. the shards of one study).
    #[arg(required = true, value_name = "FILE.csv")]
    inputs: Vec<PathBuf>,
}

/// `vbi merge`.
pub(crate) fn run(args: MergeArgs) -> Result<(), CliError> {
    let r = vbi_solver::study::sweep::merge_with(&args.inputs, &args.out, args.allow_incomplete)?;
    let file = args.out.display();
    if !r.missing.is_empty() {
        note!(
            "warning: {file} is incomplete: {} of {} cases missing or failed ({}; \
             --allow-incomplete)",
            r.missing.len(),
            r.total,
            vbi_solver::study::sweep::list_cases(&r.missing)
        );
    }
    note!("{file}: {} of {} cases", r.cases, r.total);
    Ok(())
}
