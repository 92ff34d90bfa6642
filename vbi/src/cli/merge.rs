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
    /// The study the files were swept from (`vbi sweep --study FILE.ron`): every row is then
    /// checked as a resumed sweep checks it, so a row edited by hand is refused.
    #[arg(long, value_name = "FILE.ron")]
    study: Option<PathBuf>,
    /// Sweep files to join (e.g. the shards of one study).
    #[arg(required = true, value_name = "FILE.csv")]
    inputs: Vec<PathBuf>,
}

/// `vbi merge`.
pub(crate) fn run(args: MergeArgs) -> Result<(), CliError> {
    let study = match &args.study {
        Some(p) => Some(vbi_solver::study::Study::from_ron(&super::sweep::read(
            "study", p,
        )?)?),
        None => None,
    };
    let resolve = vbi_solver::study::sweep::resolve_vehicle;
    let r = vbi_solver::study::sweep::merge_checked(
        &args.inputs,
        &args.out,
        args.allow_incomplete,
        study.as_ref().map(|s| {
            (
                s,
                &resolve as &vbi_solver::study::sweep::VehicleResolver<'_>,
            )
        }),
    )?;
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
