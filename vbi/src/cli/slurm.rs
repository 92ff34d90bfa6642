//! `vbi slurm`: the script that runs a study on a Slurm cluster as a job array of shards and
//! merges them (docs/studies.md, "Slurm job array"). It only writes text: what runs on the
//! cluster is `vbi sweep --shard K/N` and `vbi merge`, so the merged file is the one a single
//! `vbi sweep` writes, byte for byte (`scripts/slurm-demo.sh` checks it on a real Slurm).
//!
//! Retries: a Slurm array does not rerun a task that failed. Each task requeues itself
//! (`scontrol requeue`, which sets `SLURM_RESTART_COUNT`) when its sweep fails in a way another
//! attempt may not (exit 1: an output that could not be written; a signal), at most
//! `--retries` times; bad input (2) and numerical failure (3) would fail again and are not
//! retried. `--requeue` also lets Slurm requeue a task whose node fails. Every attempt resumes
//! the task's part file. The merge is a job that depends on the array with `afterany`, so it
//! runs even when a shard failed for good and says which cases are missing (`afterok` would
//! leave it pending for ever, saying nothing).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;

use super::args::whole_in;
use super::{CliError, count};
use vbi_solver::study::{FileDigests, Study, case_identity, groups};

/// The end of `vbi slurm --help`.
const SLURM_HELP: &str = "The script submits two jobs when run on a login node (`bash \
job.sh`): the array, one `vbi sweep --shard K/N` per task into DIR/part-K-of-N.csv, and a \
merge job that runs once every task has ended and writes FILE.csv (or names the missing cases \
and exits 2). A task that fails with exit 1 or a signal requeues itself, at most --retries \
times, and resumes its part; submitting the script again resumes every part.

Examples:
  vbi slurm --study fig5.ron --shards 16 --cpus-per-task 8 --time 01:00:00 --out fig5.csv > fig5.sh
  bash fig5.sh
  vbi sweep --speed-kmh 20:140:1 --spans 1:15:1 --dry-run --out x.csv > study.ron   # a study file
  vbi slurm --study study.ron --shards 32 --out all.csv --sbatch=--partition=short > job.sh";

/// Arguments of `vbi slurm`.
#[derive(Debug, Args)]
#[command(after_help = SLURM_HELP)]
pub struct SlurmArgs {
    /// Study file (RON), as for `vbi sweep --study`; paths inside it are relative to the
    /// working directory, which the jobs share.
    #[arg(long, value_name = "FILE.ron")]
    study: PathBuf,
    /// Array tasks, each one shard of the study (at most its number of groups).
    #[arg(long, value_name = "N", value_parser = shards)]
    shards: usize,
    /// The merged CSV the merge job writes.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// Directory of the part files and the jobs' logs [default: FILE.parts beside --out].
    #[arg(long, value_name = "DIR")]
    parts_dir: Option<PathBuf>,
    /// CPUs of each task, the threads of its sweep.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = cpus)]
    cpus_per_task: usize,
    /// Time limit of each task in Slurm's format (`MM`, `HH:MM:SS`, `D-HH`) [default: the
    /// partition's].
    #[arg(long, value_name = "TIME")]
    time: Option<String>,
    /// Times a failed task requeues itself (exit 1 or a signal; not bad input or a numerical
    /// failure, which would fail again).
    #[arg(long, value_name = "N", default_value_t = 2, value_parser = retries)]
    retries: usize,
    /// At most this many tasks running at once (`--array=1-N%M`) [default: no limit].
    #[arg(long, value_name = "M", value_parser = shards)]
    max_running: Option<usize>,
    /// Name of the array job; the merge job adds `-merge` [default: the study's name].
    #[arg(long, value_name = "NAME")]
    job_name: Option<String>,
    /// A further sbatch option for both jobs, as one word (`--sbatch=--partition=short`);
    /// repeatable.
    #[arg(long = "sbatch", value_name = "OPTION", allow_hyphen_values = true)]
    sbatch: Vec<String>,
    /// The `vbi` the jobs run [default: this binary].
    #[arg(long, value_name = "PATH")]
    vbi: Option<PathBuf>,
}

/// Slurm's largest array index (its `MaxArraySize` is at most 4,000,001).
const MAX_ARRAY_INDEX: usize = 4_000_000;

fn shards(s: &str) -> Result<usize, String> {
    whole_in(s, 1, MAX_ARRAY_INDEX, "Slurm's largest array index")
}

fn cpus(s: &str) -> Result<usize, String> {
    whole_in(s, 1, 1024, "the limit of `vbi sweep --threads`")
}

fn retries(s: &str) -> Result<usize, String> {
    whole_in(s, 0, 100, "each retry reruns the failing part of the shard")
}

/// Options that the script sets itself and that an `--sbatch` option must not override,
/// with what to use instead.
const OWN_OPTIONS: [(&str, &str); 8] = [
    ("--array", "--shards and --max-running"),
    ("-a", "--shards and --max-running"),
    (
        "--dependency",
        "nothing: the merge job depends on the array",
    ),
    ("-d", "nothing: the merge job depends on the array"),
    ("--output", "--parts-dir"),
    ("-o", "--parts-dir"),
    (
        "--open-mode",
        "nothing: logs are appended, so a retry keeps the failure",
    ),
    ("--no-requeue", "--retries 0"),
];

/// A value written into the script: UTF-8, without control characters (a newline would end a
/// directive or the quoted document the job is written in).
fn text<'a>(option: &str, value: &'a str) -> Result<&'a str, CliError> {
    if value.chars().any(char::is_control) {
        return Err(CliError::Input(format!(
            "option `--{option}`: {value:?} contains a control character, which a job script \
             cannot hold"
        )));
    }
    Ok(value)
}

/// A path as text for the script: made absolute (the jobs may start elsewhere) and checked by
/// [`text`].
fn path_text(option: &str, p: &Path) -> Result<String, CliError> {
    let abs = std::path::absolute(p)
        .map_err(|e| CliError::Input(format!("option `--{option}`: `{}`: {e}", p.display())))?;
    let s = abs.to_str().ok_or_else(|| {
        CliError::Input(format!(
            "option `--{option}`: `{}` is not valid UTF-8, which a job script cannot hold",
            p.display()
        ))
    })?;
    Ok(text(option, s)?.to_string())
}

/// The working directory, where the jobs start: paths inside the study are relative to it.
fn workdir() -> Result<String, CliError> {
    let d = std::env::current_dir()
        .map_err(|e| CliError::Input(format!("cannot find the working directory: {e}")))?;
    match d.to_str() {
        Some(s) if !s.chars().any(char::is_control) => Ok(s.to_string()),
        _ => Err(CliError::Input(format!(
            "the working directory `{}` is not UTF-8 without control characters, which a job \
             script cannot hold",
            d.display()
        ))),
    }
}

/// `s` quoted for the shell as one word: `'...'`, with each `'` written `'\''`.
fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"/._-+=:,@%".contains(&b))
    {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// A job name: letters, digits, `.`, `_`, `-`, which `squeue` shows and no shell or directive
/// needs to quote.
fn job_name(given: Option<&str>, study: &Study, out: &Path) -> Result<String, CliError> {
    let ok = |c: char| c.is_ascii_alphanumeric() || "._-".contains(c);
    if let Some(n) = given {
        if n.is_empty() || !n.chars().all(ok) {
            return Err(CliError::Input(format!(
                "option `--job-name`: {n:?} must be letters, digits, `.`, `_` and `-`"
            )));
        }
        return Ok(n.to_string());
    }
    let from = if study.name.is_empty() {
        out.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    } else {
        study.name.clone()
    };
    let name: String = from.chars().map(|c| if ok(c) { c } else { '-' }).collect();
    Ok(if name.is_empty() { "vbi".into() } else { name })
}

/// Everything the script says, checked and as text.
struct Plan {
    /// The command line that wrote the script, for its header.
    command: String,
    /// The working directory of the jobs.
    workdir: String,
    study: String,
    out: String,
    parts: String,
    vbi: String,
    name: String,
    shards: usize,
    max_running: Option<usize>,
    cpus: usize,
    time: Option<String>,
    retries: usize,
    extra: Vec<String>,
    cases: usize,
    groups: usize,
}

/// A `#SBATCH` line whose value may need quotes (sbatch reads `"..."` in directives).
fn directive(option: &str, value: &str) -> String {
    if value.contains([' ', '\t', '#', '\'']) {
        format!("#SBATCH {option}=\"{value}\"\n")
    } else {
        format!("#SBATCH {option}={value}\n")
    }
}

impl Plan {
    /// The submit script: two sbatch scripts as quoted here-documents (nothing in them is
    /// expanded at submission), the array's job id handed to the merge's dependency.
    fn script(&self) -> String {
        let n = self.shards;
        let q = quote;
        let part = format!("{}/\"part-$k-of-{n}.csv\"", q(&self.parts));
        // Slurm expands `%` in file names; `%%` is a literal one.
        let log = |name: &str| format!("{}/{name}", self.parts.replace('%', "%%"));
        let mut s = String::new();
        s += "#!/bin/bash\n";
        s += &format!(
            "# The study {} ({} in {}) as a Slurm job array of {n} shards,\n\
             # merged into {}; parts and logs in {}.\n\
             # Written by vbi {}: {}\n",
            self.study,
            count(self.cases, "case"),
            count(self.groups, "group"),
            self.out,
            self.parts,
            env!("CARGO_PKG_VERSION"),
            self.command,
        );
        s += "#\n\
              # Run it on a login node: `bash THIS-FILE`. It submits the array (task K runs\n\
              # `vbi sweep --shard K/N` into its own part file) and a merge job that starts once\n\
              # every task has ended (`afterany`): it writes the merged file, or names the cases\n\
              # still missing and exits 2. A task whose sweep exits 1 or is killed requeues itself\n";
        s += &format!(
            "# ({} retries at most); bad input (2) and a numerical failure (3) would fail again.\n\
             # Each attempt, and each new submission of this script, resumes the part files.\n",
            self.retries
        );
        s += "set -euo pipefail\n";
        s += &format!("cd {}\nmkdir -p {}\n", q(&self.workdir), q(&self.parts));
        s += "array=$(sbatch --parsable <<'VBI_SHARD'\n#!/bin/bash\n";
        s += &directive("--job-name", &self.name);
        s += &format!(
            "#SBATCH --array=1-{n}{}\n",
            self.max_running.map_or(String::new(), |m| format!("%{m}"))
        );
        s += &format!("#SBATCH --cpus-per-task={}\n", self.cpus);
        if let Some(t) = &self.time {
            s += &directive("--time", t);
        }
        s += &directive("--output", &log(&format!("part-%a-of-{n}.log")));
        s += "#SBATCH --open-mode=append\n#SBATCH --requeue\n";
        for e in &self.extra {
            s += &format!("#SBATCH {e}\n");
        }
        s += &format!(
            "k=$SLURM_ARRAY_TASK_ID\n\
             restarts=${{SLURM_RESTART_COUNT:-0}}\n\
             echo \"vbi slurm: shard $k/{n}, attempt $((restarts + 1)), on $(hostname) at $(date -u +%FT%TZ)\"\n\
             status=0\n\
             {} sweep --study {} --shard \"$k/{n}\" --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\" --quiet \\\n    \
             --out {part} || status=$?\n",
            q(&self.vbi),
            q(&self.study),
            self.cpus,
        );
        s += &format!(
            "case $status in\n\
             0) exit 0 ;;\n\
             2 | 3)\n    \
             echo \"vbi slurm: shard $k/{n} failed with exit $status (bad input or a numerical failure, which a retry repeats)\"\n    \
             exit \"$status\" ;;\n\
             esac\n\
             if [ \"$restarts\" -lt {r} ]; then\n    \
             echo \"vbi slurm: shard $k/{n} failed with exit $status; requeued (retry $((restarts + 1)) of {r})\"\n    \
             scontrol requeue \"${{SLURM_ARRAY_JOB_ID}}_$k\" && exit \"$status\"\n    \
             echo \"vbi slurm: scontrol requeue failed; shard $k/{n} is not retried\"\n\
             else\n    \
             echo \"vbi slurm: shard $k/{n} failed with exit $status; no retry left (--retries {r})\"\n\
             fi\n\
             exit \"$status\"\n",
            r = self.retries
        );
        s += "VBI_SHARD\n)\narray=${array%%;*}\n";
        s += "merge=$(sbatch --parsable --dependency=\"afterany:$array\" <<'VBI_MERGE'\n#!/bin/bash\n";
        s += &directive("--job-name", &format!("{}-merge", self.name));
        s += &directive("--output", &log("merge.log"));
        s += "#SBATCH --open-mode=append\n";
        for e in &self.extra {
            s += &format!("#SBATCH {e}\n");
        }
        s += &format!(
            "parts=()\n\
             for k in $(seq 1 {n}); do\n    \
             part={part}\n    \
             if [ -f \"$part\" ]; then\n        \
             parts+=(\"$part\")\n    \
             else\n        \
             echo \"vbi slurm: shard $k/{n} left no part file\"\n    \
             fi\n\
             done\n\
             if [ ${{#parts[@]}} -eq 0 ]; then echo \"vbi slurm: no shard left a part file in \"{}; exit 2; fi\n\
             exec {} merge --study {} --out {} \"${{parts[@]}}\"\n",
            q(&self.parts),
            q(&self.vbi),
            q(&self.study),
            q(&self.out),
        );
        s += "VBI_MERGE\n)\nmerge=${merge%%;*}\n";
        s += &format!(
            "echo \"array job $array: {n} shards into \"{}\"; merge job $merge: \"{}\" once they have ended\"\n",
            q(&self.parts),
            q(&self.out)
        );
        s
    }
}

/// The study, checked as `vbi sweep` would check it before running: its grid, its vehicles and
/// every file its cases name. Returns its number of cases and groups.
fn check_study(st: &Study) -> Result<(usize, usize), CliError> {
    st.count()?;
    let cases = st.cases()?;
    let mut digests = FileDigests::default();
    let mut seen = std::collections::HashSet::new();
    for c in &cases {
        if seen.insert(c.scenario.vehicle.as_str()) {
            super::load_vehicle(&c.scenario.vehicle)?;
        }
        case_identity(&c.scenario, &mut digests)?;
    }
    Ok((cases.len(), groups(&cases).len()))
}

impl SlurmArgs {
    fn plan(&self) -> Result<Plan, CliError> {
        let source = vbi_solver::files::read_text(
            &self.study,
            "study",
            vbi_solver::files::MAX_DESCRIPTION_BYTES,
        )?;
        let st = Study::from_ron(&source)?;
        let (cases, groups) = check_study(&st)?;
        if self.shards > groups {
            return Err(CliError::Input(format!(
                "option `--shards`: the study has {} (cases that differ only in hog and \
                 realization run together), so at most {groups} shards; {} would leave {} with \
                 nothing to do",
                count(groups, "group"),
                self.shards,
                count(self.shards - groups, "array task"),
            )));
        }
        if let Some(m) = self.max_running
            && m > self.shards
        {
            return Err(CliError::Input(format!(
                "option `--max-running`: {m} is more than the {} shards",
                self.shards
            )));
        }
        for e in &self.sbatch {
            text("sbatch", e)?;
            if !e.starts_with('-') {
                return Err(CliError::Input(format!(
                    "option `--sbatch`: {e:?} is not an sbatch option (write `--sbatch=--partition=short`)"
                )));
            }
            let key = e.split(['=', ' ']).next().unwrap_or(e);
            let key = if key.len() > 2 && !key.starts_with("--") {
                &key[..2]
            } else {
                key
            };
            if let Some((_, instead)) = OWN_OPTIONS.iter().find(|(o, _)| *o == key) {
                return Err(CliError::Input(format!(
                    "option `--sbatch`: {e:?}: the script sets `{key}` itself; use {instead}"
                )));
            }
        }
        if let Some(t) = &self.time
            && (t.is_empty()
                || !t
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == ':' || c == '-'))
        {
            return Err(CliError::Input(format!(
                "option `--time`: {t:?} is not a Slurm time (`MM`, `HH:MM:SS`, `D-HH:MM`)"
            )));
        }
        let vbi = match &self.vbi {
            Some(p) => {
                if !p.is_file() {
                    return Err(CliError::Input(format!(
                        "option `--vbi`: `{}` is not a file",
                        p.display()
                    )));
                }
                p.clone()
            }
            None => std::env::current_exe().map_err(|e| {
                CliError::Input(format!(
                    "cannot find this binary's path for the jobs ({e}); give it with `--vbi`"
                ))
            })?,
        };
        let out = path_text("out", &self.out)?;
        let parts = match &self.parts_dir {
            Some(d) => path_text("parts-dir", d)?,
            None => format!("{}.parts", out.strip_suffix(".csv").unwrap_or(&out)),
        };
        if parts.contains(['"', '\\']) {
            return Err(CliError::Input(format!(
                "option `--parts-dir`: {parts:?} holds a `\"` or `\\`, which an sbatch \
                 `--output` directive cannot hold"
            )));
        }
        // Only a comment: a control character in an argument becomes `?`.
        let command = std::env::args_os()
            .map(|a| quote(&a.to_string_lossy()))
            .collect::<Vec<_>>()
            .join(" ")
            .replace(|c: char| c.is_control(), "?");
        Ok(Plan {
            command,
            workdir: workdir()?,
            study: path_text("study", &self.study)?,
            out,
            parts,
            vbi: path_text("vbi", &vbi)?,
            name: job_name(self.job_name.as_deref(), &st, &self.out)?,
            shards: self.shards,
            max_running: self.max_running,
            cpus: self.cpus_per_task,
            time: self.time.clone(),
            retries: self.retries,
            extra: self.sbatch.clone(),
            cases,
            groups,
        })
    }
}

/// `vbi slurm`: the script on stdout, what it will run on stderr.
pub(crate) fn run(args: SlurmArgs) -> Result<(), CliError> {
    let plan = args.plan()?;
    write!(std::io::stdout().lock(), "{}", plan.script())?;
    let (least, most) = (plan.groups / plan.shards, plan.groups.div_ceil(plan.shards));
    note!(
        "{}: {} in {}; {} of {}; parts in {}",
        args.study.display(),
        count(plan.cases, "case"),
        count(plan.groups, "group"),
        count(plan.shards, "shard"),
        if least == most {
            format!("{} each", count(least, "group"))
        } else {
            format!("{least} to {most} groups")
        },
        plan.parts
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_keeps_plain_words_and_quotes_the_rest() {
        assert_eq!(quote("/a/b-c_1.csv"), "/a/b-c_1.csv");
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(quote("$HOME"), "'$HOME'");
        assert_eq!(quote(""), "''");
    }
}
