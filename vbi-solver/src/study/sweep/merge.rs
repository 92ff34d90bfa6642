//! Joining sweep files (shards, or repeated runs) into one, checking that they are parts of one
//! study and saying which of its cases are missing.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::journal::{Held, check};
use super::summary::{remove_summary, summary, summary_path};
use super::table::{
    CASE, CASE_ID, COLUMNS, ERROR, HEADER, RESULTS, SPAN, SPANS, STUDY_CASES, STUDY_ID, SweepTable,
    header_mismatch,
};
use super::{MAX_SWEEP_FILE_BYTES, SweepError};
use super::{VehicleResolver, named_cases};
use crate::study::Study;

/// What a merge found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MergeReport {
    /// Cases with every span row, none failed.
    pub cases: usize,
    /// Cases of the study.
    pub total: usize,
    /// Indices of the cases missing or failed.
    pub missing: Vec<usize>,
}

/// [`merge_with`], refusing an incomplete set of files.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<MergeReport, SweepError> {
    merge_with(inputs, out, false)
}

/// [`merge_checked`] without the study: the rows are checked for their form, their study and
/// their identities, not for what the study says of each case.
pub fn merge_with(
    inputs: &[PathBuf],
    out: &Path,
    allow_incomplete: bool,
) -> Result<MergeReport, SweepError> {
    merge_checked(inputs, out, allow_incomplete, None)
}

/// Join sweep files (shards, or repeated runs) into `out`, sorted by case and span. The files
/// must share the header and come from one study (every row carries the study's identity); a
/// row that appears in several files must be identical in all. When cases of the study are
/// missing or failed, nothing is written unless `allow_incomplete`, and the report lists them.
///
/// With `study` (the study the files were swept from, and how to resolve its vehicles), every
/// row is also checked as a resumed sweep checks it: of that study, with its case's identity,
/// every input column what the case says. A row edited by hand (another vehicle, speed or
/// span length under the case's identity) is then refused naming its line and column; without
/// the study the merge cannot tell, since a row holds its inputs but not the files behind them.
pub fn merge_checked(
    inputs: &[PathBuf],
    out: &Path,
    allow_incomplete: bool,
    study: Option<(&Study, &VehicleResolver<'_>)>,
) -> Result<MergeReport, SweepError> {
    let named = match study {
        Some((st, resolve)) => Some((st, named_cases(st, resolve)?)),
        None => None,
    };
    let mut rows: BTreeMap<(usize, usize), String> = BTreeMap::new();
    // case -> (identity, spans, failed)
    let mut cases: BTreeMap<usize, (String, usize, bool)> = BTreeMap::new();
    let mut study: Option<(String, String, &Path)> = None;
    for p in inputs {
        let text = crate::files::read_text(p, "sweep file", MAX_SWEEP_FILE_BYTES)?;
        let bad = |reason: String| SweepError::Format {
            path: p.display().to_string(),
            reason,
        };
        let mut lines = text.split_inclusive('\n');
        let head = lines.next().unwrap_or("");
        if head.trim_end() != HEADER {
            return Err(bad(header_mismatch(head)));
        }
        // A last line without its newline is the tail of an interrupted run: its case is
        // missing, as the report says.
        for (n, l) in lines.filter(|l| l.ends_with('\n')).enumerate() {
            let line = n + 2;
            let f: Vec<&str> = l.trim_end_matches(['\n', '\r']).split(',').collect();
            if f.len() != COLUMNS {
                return Err(bad(format!(
                    "line {line} has {} fields, not {COLUMNS}",
                    f.len()
                )));
            }
            match &study {
                Some((id, n, first))
                    if (id.as_str(), n.as_str()) != (f[STUDY_ID], f[STUDY_CASES]) =>
                {
                    return Err(bad(format!(
                        "line {line} belongs to study {} of {} cases, `{}` to study {id} of \
                         {n} cases: the files come from different studies",
                        f[STUDY_ID],
                        f[STUDY_CASES],
                        first.display()
                    )));
                }
                Some(_) => {}
                None => study = Some((f[STUDY_ID].into(), f[STUDY_CASES].into(), p)),
            }
            let number = |i: usize, what: &str| {
                f[i].parse::<usize>()
                    .map_err(|_| bad(format!("line {line}: {what} `{}` is not a count", f[i])))
            };
            let (c, s, spans, total) = (
                number(CASE, "case")?,
                number(SPAN, "span")?,
                number(SPANS, "spans")?,
                number(STUDY_CASES, "study_cases")?,
            );
            if c >= total || s == 0 || s > spans {
                return Err(bad(format!(
                    "line {line}: case {c} span {s} is outside the study's {total} cases of \
                     {spans} spans"
                )));
            }
            if let Some((st, n)) = &named {
                if (f[STUDY_ID], total) != (n.mark.id.as_str(), n.mark.cases) {
                    return Err(bad(format!(
                        "line {line} belongs to study {} of {total} cases, not to the study \
                         given ({} of {} cases): the file comes from another study, or the \
                         study file was edited since",
                        f[STUDY_ID], n.mark.id, n.mark.cases
                    )));
                }
                let case = &n.cases[c];
                if f[CASE_ID] != case.id {
                    return Err(bad(format!(
                        "line {line}: case {c} has identity {}, not the study's {}",
                        f[CASE_ID], case.id
                    )));
                }
                check(&f, case, st.load_sharing, st.check_step).map_err(|why| {
                    bad(format!(
                        "line {line}: case {c} span {s}: {why} is not what the study says of \
                         the case (an edited row)"
                    ))
                })?;
            }
            let failed = !f[ERROR].is_empty();
            if !failed
                && !f[RESULTS]
                    .iter()
                    .all(|x| x.parse::<f64>().is_ok_and(f64::is_finite))
            {
                return Err(bad(format!(
                    "line {line}: a result of case {c} span {s} is not a finite number"
                )));
            }
            let e = cases
                .entry(c)
                .or_insert_with(|| (f[CASE_ID].to_string(), spans, false));
            if e.0 != f[CASE_ID] {
                return Err(bad(format!(
                    "case {c} has identity {} here and {} elsewhere",
                    f[CASE_ID], e.0
                )));
            }
            e.2 |= failed;
            if let Some(old) = rows.get(&(c, s))
                && old != l
            {
                return Err(bad(format!("case {c} span {s} differs between files")));
            }
            rows.insert((c, s), l.to_string());
        }
    }
    let total: usize = study.as_ref().map_or(0, |s| s.1.parse().unwrap_or(0));
    let have = |c: usize| {
        cases.get(&c).is_some_and(|(_, spans, failed)| {
            !failed && (1..=*spans).all(|s| rows.contains_key(&(c, s)))
        })
    };
    let missing: Vec<usize> = (0..total).filter(|&c| !have(c)).collect();
    let report = MergeReport {
        cases: total - missing.len(),
        total,
        missing,
    };
    if !report.missing.is_empty() && !allow_incomplete {
        return Err(SweepError::Incomplete {
            missing: report.missing,
            total,
        });
    }
    let mut text = format!("{HEADER}\n");
    for r in rows.values() {
        text.push_str(r);
    }
    // Held as a sweep holds it: a sweep writing `out` now is refused, not written over.
    let held = Held::take(out)?;
    remove_summary(out)?;
    held.replace(out, &text)?;
    let t = SweepTable::parse(&text);
    let realizations: BTreeSet<&str> = t
        .col("realization")
        .map(|c| t.rows.iter().map(|r| r[c].as_str()).collect())
        .unwrap_or_default();
    if report.missing.is_empty() && realizations.len() > 1 {
        crate::files::write_atomic(&summary_path(out), summary(&t).as_bytes())?;
    }
    Ok(report)
}
