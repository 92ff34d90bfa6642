//! Running a [`Study`]: in parallel (rayon), streaming each finished group of cases to a CSV
//! file that is also the journal of the run, resumable after any interruption, shardable across
//! machines, and merged back with [`merge()`].
//!
//! The file: one header line, then one row per case and span with every input in its own
//! column ([`HEADER`]). Rows of one group are written with one `write` as soon as the group is
//! done (so `kill -9` loses at most the groups still running) and `fsync`ed at most every
//! [`SYNC_INTERVAL`] (a power cut loses at most that much); an interruption leaves at most one
//! incomplete tail, which a failed write (a full disk) cuts back. One sweep at a time holds the
//! file (an advisory lock); another is refused. On start, an existing file is read back: a case
//! counts as done only if all its span rows are there, valid (every input column what the case
//! says, every result a finite number) and carry the identity of the case the study now
//! defines. Rows of cases the study does not define are refused (the file is kept) unless
//! [`SweepOptions::discard_stale`]; the kept rows are renumbered to the study's grid and
//! rewritten atomically, and only the missing cases run. When every case of the shard is done,
//! the file is rewritten sorted by case and span (atomic rename), so the final file does not
//! depend on thread count, on interruptions or on the grid an earlier run had.
//!
//! A case's identity covers what changes its numbers: the scenario, the content of the files
//! it refers to, [`crate::study::NUMERICS_VERSION`] and how the sweep computes it
//! (superposition, direct, or a branch of a longer viaduct), so a resumed file equals a fresh
//! one byte for byte.
//!
//! The parts: [`table`] is the file format, `journal` holds, reads back and rewrites the file,
//! [`summary`](mod@summary) condenses realizations, [`merge`](mod@merge) joins shards; this module schedules the work.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::RecvTimeoutError;
use std::time::{Duration, Instant};

use kane_core::StaticLoads;
use kane_core::numeric::LinearVehicle;
use rayon::prelude::*;

use crate::crossing::integrate::IntegrationError;
use crate::crossing::load_sharing::{AxleSet, GroupSharing, LoadSharing, axle_sets};
use crate::crossing::response::{CrossError, TyreForces, cross_observed};
use crate::crossing::scenario::{MAX_STEP_HALVINGS, STEP_CHECK_TOLERANCE, Scenario};
use crate::crossing::torsion::SpanTorsion;
use crate::files::FileError;
use crate::study::batch::{
    BatchError, GroupResult, Mode, Stepping, cost, plan, prefix_viaducts_many, run_group,
    superpose_many,
};
use crate::study::{Case, FileDigests, Study, StudyError, case_identity, groups, stable_id};

mod journal;
pub mod merge;
pub mod summary;
pub mod table;

use journal::{Journal, resume};
pub use merge::{MergeReport, merge, merge_checked, merge_with};
pub use summary::{quantile, summary, summary_path};
use table::sorted;
pub use table::{CaseOutcome, HEADER, StudyMark, SweepTable, failed_rows, rows};

/// Most worker threads a sweep starts: beyond the cores of any one machine, each thread only
/// adds its stack and a share of the memory of the crossings in flight.
pub const MAX_THREADS: usize = 1024;

/// Size limit of a sweep file read back (resume, merge): a million cases of two spans are
/// about 0.6 GB.
pub const MAX_SWEEP_FILE_BYTES: u64 = 2 << 30;

/// Why a sweep failed.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The study is invalid.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A vehicle cannot be resolved.
    #[error("vehicle `{name}`")]
    Vehicle {
        /// The vehicle as the study names it.
        name: String,
        /// The resolver's error.
        #[source]
        source: ResolveError,
    },
    /// A case failed.
    #[error("case {index} ({id})")]
    Case {
        /// Case index.
        index: usize,
        /// Case identity.
        id: String,
        /// The cause.
        #[source]
        source: BatchError,
    },
    /// A file does not look like a sweep file.
    #[error("`{path}`: {reason}")]
    Format {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// Another sweep holds the output file.
    #[error(
        "`{path}` is being written by another sweep (it holds the file's lock); wait for it to \
         finish, or choose another --out"
    )]
    Busy {
        /// The file.
        path: String,
    },
    /// The output file holds rows of cases the study does not define.
    #[error(
        "`{path}` holds {rows} rows of cases this study does not define ({why}); the file is \
         kept as it is. Choose another --out, or pass --discard-stale to drop those rows"
    )]
    Stale {
        /// The file.
        path: String,
        /// Rows of other cases.
        rows: usize,
        /// Why, as far as the rows tell.
        why: String,
    },
    /// A thread count outside `1..=MAX_THREADS`.
    #[error("--threads {requested}: need 1 to {MAX_THREADS}")]
    Threads {
        /// The count asked for.
        requested: usize,
    },
    /// Shards that do not make one complete study.
    #[error(
        "{} of the study's {total} cases are missing or failed ({}); the merged file would \
         be incomplete. Run or resume the missing shards, or pass --allow-incomplete",
        .missing.len(), list_cases(.missing)
    )]
    Incomplete {
        /// Indices of the missing or failed cases.
        missing: Vec<usize>,
        /// Cases of the study.
        total: usize,
    },
    /// Cases failed in a sweep that went on ([`SweepOptions::keep_going`]).
    #[error(
        "{failed} cases failed (their rows in `{path}` give the reason in the `error` column); \
         running the same command again retries them"
    )]
    Failed {
        /// Cases that failed.
        failed: usize,
        /// The sweep file.
        path: String,
    },
    /// A file could not be read or written.
    #[error(transparent)]
    File(Box<FileError>),
    /// Input/output.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

impl From<FileError> for SweepError {
    fn from(e: FileError) -> SweepError {
        SweepError::File(Box::new(e))
    }
}

/// Case indices for a message, the first ten shown: `cases 3, 7, 12 and 40 more`.
pub fn list_cases(cases: &[usize]) -> String {
    let shown: Vec<String> = cases.iter().take(10).map(usize::to_string).collect();
    let more = cases.len().saturating_sub(10);
    format!(
        "case{} {}{}",
        if cases.len() == 1 { "" } else { "s" },
        shown.join(", "),
        if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        }
    )
}

/// Why a `K/N` shard is unusable.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// No `/`.
    #[error("`{0}` is not K/N")]
    NotAFraction(String),
    /// A part that is not a number.
    #[error("`{0}` is not a number")]
    NotANumber(String),
    /// `K` outside `1..=N`.
    #[error("`{0}`: need 1 <= K <= N")]
    OutOfRange(String),
}

/// A shard: part `k` (1-based) of `n`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This part, 1..=n.
    pub k: usize,
    /// Number of parts.
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = ShardError;
    fn from_str(s: &str) -> Result<Shard, ShardError> {
        let (a, b) = s
            .split_once('/')
            .ok_or_else(|| ShardError::NotAFraction(s.to_string()))?;
        let number = |p: &str| {
            p.trim()
                .parse::<usize>()
                .map_err(|_| ShardError::NotANumber(p.to_string()))
        };
        let (k, n) = (number(a)?, number(b)?);
        if n == 0 || k == 0 || k > n {
            return Err(ShardError::OutOfRange(s.to_string()));
        }
        Ok(Shard { k, n })
    }
}

/// Longest time written rows wait for `fsync`.
pub const SYNC_INTERVAL: std::time::Duration = std::time::Duration::from_secs(2);

/// Options of [`sweep`].
#[derive(Clone, Debug, Default)]
pub struct SweepOptions {
    /// Output CSV (also the journal).
    pub out: PathBuf,
    /// Run only this part of the grid (whole groups, group `g` in part `g mod n + 1`).
    pub shard: Option<Shard>,
    /// Worker threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// Stop after this many groups (for tests of interruption).
    pub max_groups: Option<usize>,
    /// Record a case that fails (with its reason, in the `error` column) and go on, instead of
    /// stopping at the first; the report counts them and a resume retries them.
    pub keep_going: bool,
    /// Drop the rows of cases the study does not define from an existing file (the
    /// `--discard-stale` option), instead of refusing the file.
    pub discard_stale: bool,
}

/// What a sweep did.
#[derive(Clone, Debug, Default)]
pub struct SweepReport {
    /// Cases in this shard.
    pub cases: usize,
    /// Cases found done in the file.
    pub resumed: usize,
    /// Cases computed now.
    pub computed: usize,
    /// Crossings integrated now (component crossings count one each).
    pub crossings: usize,
    /// Time steps integrated now.
    pub steps: u64,
    /// Wall time, s.
    pub seconds: f64,
    /// Cases that failed now (with [`SweepOptions::keep_going`]).
    pub failed: usize,
    /// Whole rows found in the file that were not valid (their cases ran again).
    pub rejected_rows: usize,
    /// Rows of cases the study does not define, dropped ([`SweepOptions::discard_stale`]).
    pub discarded_rows: usize,
    /// Whether every case of the shard is in the file, none failed.
    pub complete: bool,
    /// Cases in the file on which a glued tyre lifted off the road (their rows name the tyres
    /// in `lift_off`): their DAFs are those of a model that held the tyre to the road, and
    /// should not be taken at face value.
    pub lifted_cases: usize,
    /// Cases in the file whose step check (a study with `check_step`) moved a span's DAF by
    /// more than [`STEP_CHECK_TOLERANCE`] (column `step_daf_change`) at the step they kept (the
    /// study's own `dt_s`, or the default halved [`MAX_STEP_HALVINGS`] times): their step is
    /// too coarse for these numbers.
    pub step_failed_cases: usize,
    /// What `vbi run` warns of about the study's vehicles themselves, once each (given axle
    /// loads that do not carry the vehicle's mass, [`crate::vehicle::load_warnings`]): every
    /// case of that vehicle and those loads shares it.
    pub warnings: Vec<crate::warning::Warning>,
}

/// The error of a [`VehicleResolver`]: whatever the caller's resolver reports.
pub type ResolveError = Box<dyn std::error::Error + Send + Sync>;

/// Turns a vehicle of a study into its linear model, once per distinct vehicle and static-load
/// choice. `loads` is the case's [`Scenario::static_loads`] (`None`: the vehicle's own
/// choice); the resolver returns the model and the static loads it carries, which the sweep
/// records in each case (so its `static_loads` column and identity say what ran).
/// [`resolve_vehicle`] is the resolver of names and files of [`crate::vehicle`].
pub type VehicleResolver<'a> = dyn Fn(&str, Option<StaticLoads>) -> Result<(LinearVehicle, StaticLoads), ResolveError>
    + Sync
    + 'a;

/// The [`VehicleResolver`] of built-in names and vehicle files ([`crate::vehicle`]), with the
/// description's own static-load choice where `loads` is `None`.
pub fn resolve_vehicle(
    name: &str,
    loads: Option<StaticLoads>,
) -> Result<(LinearVehicle, StaticLoads), ResolveError> {
    Ok(crate::vehicle::resolve(name, loads)?)
}

/// Told how far a sweep has got, so that a front end can show it; the library prints nothing.
pub trait Progress {
    /// The sweep is about to compute `cases` cases (those not resumed from the file).
    fn start(&mut self, cases: u64) {
        let _ = cases;
    }
    /// `cases` more cases are written.
    fn advance(&mut self, cases: u64) {
        let _ = cases;
    }
    /// The sweep has stopped (done, interrupted by `max_groups`, or failed).
    fn finish(&mut self) {}
}

/// Progress that nobody watches.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Progress for Silent {}

/// Run `study` into `opts.out`, resuming whatever the file already holds.
pub fn sweep(
    study: &Study,
    opts: &SweepOptions,
    resolve: &VehicleResolver<'_>,
) -> Result<SweepReport, SweepError> {
    sweep_with_progress(study, opts, resolve, &mut Silent)
}

/// The identity of case `c` of `study` computed by `m`: what ran (static loads resolved) and
/// how.
fn case_id(
    c: &Case,
    m: Method,
    study: &Study,
    digests: &mut FileDigests,
) -> Result<String, SweepError> {
    Ok(computed_by(
        &case_identity(&c.scenario, digests)?,
        c,
        m,
        study,
    ))
}

/// The identity of case `c` of `study`, whose [`case_identity`] is `what`, computed by `m`.
fn computed_by(what: &str, c: &Case, m: Method, study: &Study) -> String {
    // A stock's bridge id is part of the identity: two bridges of one stock may be alike.
    let bridge = c
        .bridge_id
        .as_ref()
        .map_or(String::new(), |b| format!(" bridge {b}"));
    // Measuring the load sharing watches every step (no span retires early).
    let sharing = if study.load_sharing {
        " load_sharing"
    } else {
        ""
    };
    // A checked step adds a column.
    let step = if study.check_step { " check_step" } else { "" };
    stable_id(&format!("{what} {m:?}{bridge}{sharing}{step}"))
}

/// How many of the rows of other cases (`foreign`: their identities, with their rows) are
/// rows of `cases` computed in another way than `how` says: the identity of the case by
/// another [`Method`]. Growing an axis changes the way (a spans axis's longest viaduct, a hog
/// axis that superposes from three hogs), which the refusal should say rather than suggest an
/// edited input. Only on the way to that refusal: each case's scenario is written out once,
/// and hashed once per way.
fn computed_otherwise(
    cases: &[Case],
    how: &[Method],
    study: &Study,
    foreign: &HashMap<String, usize>,
    digests: &mut FileDigests,
) -> Result<usize, SweepError> {
    let longest = cases.iter().map(|c| c.scenario.spans).max().unwrap_or(0);
    let mut found = 0;
    let mut seen = HashSet::new();
    for (c, m) in cases.iter().zip(how) {
        let what = case_identity(&c.scenario, digests)?;
        let ways = [Method::Superpose, Method::Direct]
            .into_iter()
            .chain((2..=longest.max(MAX_OLD_PREFIX)).map(Method::Prefix));
        for w in ways.filter(|w| w != m) {
            let id = computed_by(&what, c, w, study);
            if let Some(&rows) = foreign.get(&id)
                && seen.insert(id)
            {
                found += rows;
            }
        }
    }
    Ok(found)
}

/// Longest viaduct of an older grid's spans axis that [`computed_otherwise`] looks for
/// beyond the grid's own: a grid cut from 1..=15 spans to fewer still names its rows.
const MAX_OLD_PREFIX: usize = 15;

/// How the sweep computes a case; part of its identity, since the ways agree to about 1e-12
/// but not bit for bit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Method {
    /// Superposition of the crossings of its group.
    Superpose,
    /// One crossing of its own.
    Direct,
    /// A branch of one crossing of a viaduct of this many equal spans.
    Prefix(usize),
}

/// The key of cases that differ only in their number of equal spans.
fn prefix_key(s: &Scenario) -> Option<String> {
    if s.span_lengths_m.is_some()
        || s.span_properties.is_some()
        || !s.bridge.is_simple()
        || s.has_traffic()
        || table::has_deck_results(s)
    {
        return None;
    }
    let mut k = s.clone();
    k.spans = 0;
    Some(k.to_ron())
}

/// Whether superposition ([`crate::study::batch`]) computes every column of `s`'s rows: its
/// component crossings run in the case's lane and on its wheel tracks' roads, but record the
/// midspans only, so cases whose rows carry torsional results ([`table::has_deck_results`])
/// run directly.
fn superposable(s: &Scenario) -> bool {
    !table::has_deck_results(s)
}

/// How each case of `cases` (grid order) is computed. Decided on whole groups and the whole
/// study, so that shards and resumed runs compute each case the same way. A study that
/// measures load sharing runs every case directly: its coefficients come from the tyre
/// forces of every step of the case's own crossing.
fn methods(cases: &[Case], load_sharing: bool) -> Vec<Method> {
    let mut out = vec![Method::Direct; cases.len()];
    if load_sharing {
        return out;
    }
    // Viaducts of 1..=n_max equal spans that differ only in the number of spans run as one
    // long crossing with branches ([`crate::study::batch::prefix_viaducts`]).
    let mut prefix: BTreeMap<String, (usize, HashSet<usize>)> = BTreeMap::new();
    let mut direct = Vec::new();
    for r in groups(cases) {
        let full: Vec<_> = cases[r.clone()]
            .iter()
            .map(|c| c.scenario.clone())
            .collect();
        if plan(&full) == Mode::Direct || !full.iter().all(superposable) {
            for c in &cases[r] {
                direct.push(c.index);
                if let Some(k) = prefix_key(&c.scenario) {
                    let e = prefix.entry(k).or_default();
                    e.0 = e.0.max(c.scenario.spans);
                    e.1.insert(c.scenario.spans);
                }
            }
        } else {
            for c in &cases[r] {
                out[c.index] = Method::Superpose;
            }
        }
    }
    prefix.retain(|_, e| e.1.len() > 1);
    for i in direct {
        if let Some(e) = prefix_key(&cases[i].scenario).and_then(|k| prefix.get(&k)) {
            out[i] = Method::Prefix(e.0);
        }
    }
    out
}

/// An error and its causes on one line.
pub(crate) fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        s += &format!(": {c}");
        cur = c.source();
    }
    s
}

/// A study's cases as its sweep names them: each case's static loads resolved (the vehicle's
/// choice where the case leaves it open), its identity (what runs and how), and the study's
/// mark; with the vehicles resolved on the way and the digests of the files read.
pub(super) struct Named {
    pub(super) cases: Vec<Case>,
    how: Vec<Method>,
    pub(super) mark: StudyMark,
    vehicles: HashMap<(String, String), LinearVehicle>,
    digests: FileDigests,
}

/// Name the cases of `study` ([`Named`]).
pub(super) fn named_cases(
    study: &Study,
    resolve: &VehicleResolver<'_>,
) -> Result<Named, SweepError> {
    let mut cases = study.cases()?;
    // Vehicles, once each, keyed by name and static loads. Cases that leave the static loads
    // to the vehicle get the vehicle's choice first, so that each case records what runs.
    let mut vehicles: HashMap<(String, String), LinearVehicle> = HashMap::new();
    let mut own: HashMap<String, StaticLoads> = HashMap::new();
    for c in &mut cases {
        if c.scenario.static_loads.is_some() {
            continue;
        }
        let name = c.scenario.vehicle.clone();
        let loads = match own.get(&name) {
            Some(&l) => l,
            None => {
                let (v, l) = resolve(&name, None).map_err(|source| SweepError::Vehicle {
                    name: name.clone(),
                    source,
                })?;
                own.insert(name.clone(), l);
                vehicles.insert((name, format!("{:?}", Some(l))), v);
                l
            }
        };
        c.scenario.static_loads = Some(loads);
    }
    // Identities: what ran (static loads resolved) and how.
    let how = methods(&cases, study.load_sharing);
    let mut digests = FileDigests::default();
    for (c, m) in cases.iter_mut().zip(&how) {
        c.id = case_id(c, *m, study, &mut digests)?;
    }
    let mark = StudyMark {
        id: stable_id(
            &cases
                .iter()
                .map(|c| c.id.as_str())
                .collect::<Vec<_>>()
                .join(","),
        ),
        cases: cases.len(),
    };
    Ok(Named {
        cases,
        how,
        mark,
        vehicles,
        digests,
    })
}

/// [`sweep`], telling `progress` how far it has got.
pub fn sweep_with_progress(
    study: &Study,
    opts: &SweepOptions,
    resolve: &VehicleResolver<'_>,
    progress: &mut dyn Progress,
) -> Result<SweepReport, SweepError> {
    let t0 = Instant::now();
    if let Some(t) = opts.threads
        && !(1..=MAX_THREADS).contains(&t)
    {
        return Err(SweepError::Threads { requested: t });
    }
    let Named {
        cases,
        how,
        mark,
        mut vehicles,
        mut digests,
    } = named_cases(study, resolve)?;
    let key = |s: &Scenario| (s.vehicle.clone(), format!("{:?}", s.static_loads));
    let mine: Vec<std::ops::Range<usize>> = groups(&cases)
        .into_iter()
        .enumerate()
        .filter(|(g, _)| opts.shard.is_none_or(|s| g % s.n == s.k - 1))
        .map(|(_, r)| r)
        .collect();
    let want: HashMap<String, &Case> = mine
        .iter()
        .flat_map(|r| cases[r.clone()].iter())
        .map(|c| (c.id.clone(), c))
        .collect();
    let ncases = want.len();

    let (mut journal, text) = Journal::open(&opts.out)?;
    let state = resume(
        &opts.out,
        &text,
        &want,
        &mark,
        study.load_sharing,
        study.check_step,
    )?;
    if state.foreign > 0 && !opts.discard_stale {
        let regrouped = computed_otherwise(&cases, &how, study, &state.foreign_ids, &mut digests)?;
        let why = match regrouped {
            0 => "other parameters, another vehicle or table content, another shard, or an \
                  older solver"
                .to_string(),
            n if n == state.foreign => "they are cases of this grid computed another way: \
                 a longer spans axis branches each viaduct off a longer one, and a hog axis of \
                 three or more superposes its crossings; the ways agree to about 1e-12 but not \
                 bit for bit"
                .to_string(),
            n => format!(
                "{n} of them are cases of this grid computed another way (a longer spans axis \
                 branches each viaduct off a longer one, and a hog axis of three or more \
                 superposes its crossings), the others of other parameters, another vehicle \
                 or table content, another shard, or an older solver"
            ),
        };
        return Err(SweepError::Stale {
            path: opts.out.display().to_string(),
            rows: state.foreign,
            why,
        });
    }
    summary::remove_summary(&opts.out)?;
    if state.kept != text {
        journal.replace(&state.kept)?;
    }
    let done = state.done;
    let mut report = SweepReport {
        cases: ncases,
        resumed: done.len(),
        rejected_rows: state.rejected,
        discarded_rows: state.foreign,
        ..Default::default()
    };

    // Work items: (mode, cases, n_max); n_max > 0 marks a branch of a viaduct of n_max spans.
    let mut held: BTreeMap<String, (usize, Vec<&Case>)> = BTreeMap::new();
    let mut work: Vec<(Mode, Vec<&Case>, usize)> = Vec::new();
    for r in &mine {
        let rest: Vec<&Case> = cases[r.clone()]
            .iter()
            .filter(|c| !done.contains(&c.id))
            .collect();
        if rest.is_empty() {
            continue;
        }
        if how[r.start] == Method::Superpose {
            work.push((Mode::Superpose, rest, 0));
            continue;
        }
        for c in rest {
            match (how[c.index], prefix_key(&c.scenario)) {
                (Method::Prefix(n_max), Some(k)) => {
                    let e = held.entry(k).or_default();
                    e.0 = n_max;
                    e.1.push(c);
                }
                _ => work.push((Mode::Direct, vec![c], 0)),
            }
        }
    }
    for (_, (n_max, cs)) in held {
        work.push((Mode::Direct, cs, n_max));
    }
    if let Some(m) = opts.max_groups {
        work.truncate(m);
    }
    for (_, cs, _) in &work {
        let s = &cs[0].scenario;
        if let std::collections::hash_map::Entry::Vacant(e) = vehicles.entry(key(s)) {
            let (v, _) =
                resolve(&s.vehicle, s.static_loads).map_err(|source| SweepError::Vehicle {
                    name: s.vehicle.clone(),
                    source,
                })?;
            e.insert(v);
        }
    }
    // The axle groups of each vehicle whose load sharing the study measures.
    let mut sets: HashMap<String, Vec<AxleSet>> = HashMap::new();
    if study.load_sharing {
        for (_, cs, _) in &work {
            let name = &cs[0].scenario.vehicle;
            if !sets.contains_key(name) {
                let d = crate::vehicle::description(name).map_err(|e| SweepError::Vehicle {
                    name: name.clone(),
                    source: Box::new(e),
                })?;
                sets.insert(name.clone(), axle_sets(&d));
            }
        }
    }
    // Consecutive items of one kind (one-case direct, superposed, prefix viaducts) and one
    // vehicle (not watched for load sharing) go together, so that their crossings share SIMD
    // lanes (`run_bundle`).
    let bundles = bundle(&work, |s| (key(s), sets.contains_key(&s.vehicle)));
    // The vehicles' own warnings, in the order of the grid (every case's, resumed or not).
    let mut warned = HashSet::new();
    for c in want.values() {
        let s = &c.scenario;
        if let Some(loads) = s.static_loads
            && warned.insert(key(s))
        {
            report
                .warnings
                .extend(crate::vehicle::load_warnings(&s.vehicle, loads));
        }
    }
    report.warnings.sort_by(|a, b| a.subject.cmp(&b.subject));
    report.warnings.dedup();
    let todo: usize = work.iter().map(|w| w.1.len()).sum();
    progress.start(todo as u64);
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = opts.threads {
            b = b.num_threads(t);
        }
        b.build()
            .map_err(|e| std::io::Error::other(e.to_string()))?
    };
    // (work item, its rows, crossings, steps) or the item's failure.
    type Msg = (usize, Result<(String, usize, u64), BatchError>);
    let (tx, rx) = std::sync::mpsc::channel::<Msg>();
    let stop = AtomicBool::new(false);
    let mut first_error = None;
    std::thread::scope(|scope| {
        let (work, bundles) = (&work, &bundles);
        let vehicles = &vehicles;
        let sets = &sets;
        let (stop, mark) = (&stop, &mark);
        let check = study.check_step;
        scope.spawn(move || {
            pool.install(|| {
                bundles.par_iter().for_each_with(tx, |tx, b| {
                    if stop.load(Ordering::Relaxed) {
                        return;
                    }
                    let items = &work[b.clone()];
                    let s0 = &items[0].1[0].scenario;
                    let v = &vehicles[&key(s0)];
                    let mut results = match (sets.get(&s0.vehicle), items) {
                        (Some(sets), [(_, cs, _)]) => vec![run_sharing(cs, v, sets)],
                        (_, [(mode, cs, n_max)]) => vec![run_item(*mode, cs, *n_max, v)],
                        _ => run_bundle(items, v),
                    };
                    if check {
                        let sets = sets.get(&s0.vehicle).map(Vec::as_slice);
                        check_steps(items, &mut results, v, sets);
                    }
                    for ((w, (_, cs, _)), result) in b.clone().zip(items).zip(results) {
                        let msg = result.map(|r| {
                            let mut text = String::new();
                            for (i, (c, sp)) in cs.iter().zip(&r.spans).enumerate() {
                                let got = CaseOutcome {
                                    spans: sp,
                                    torsion: r.torsion.get(i).map_or(&[][..], Vec::as_slice),
                                    sharing: r.sharing.get(i).map(Vec::as_slice),
                                    tyres: &r.tyres[i],
                                    step_change: r.step_change.get(i).copied(),
                                };
                                text.push_str(&rows(c, mark, r.dt, &got));
                            }
                            (text, r.crossings, r.steps)
                        });
                        let _ = tx.send((w, msg));
                    }
                });
            });
        });
        // The writer: appends each group's rows as it comes, and syncs on a timer, whether or
        // not more rows come (a slow group does not hold back the sync of the rows before it).
        let mut last_sync = Instant::now();
        let mut dirty = false;
        loop {
            let wait = if dirty {
                SYNC_INTERVAL.saturating_sub(last_sync.elapsed())
            } else {
                Duration::from_secs(3600)
            };
            match rx.recv_timeout(wait) {
                Ok((w, msg)) if first_error.is_none() => {
                    let cs = &work[w].1;
                    let (text, computed, crossings, steps) = match msg {
                        Ok((text, crossings, steps)) => (text, cs.len(), crossings, steps),
                        Err(source) if opts.keep_going => {
                            let why = chain(&source);
                            let text: String =
                                cs.iter().map(|c| failed_rows(c, mark, &why)).collect();
                            report.failed += cs.len();
                            (text, 0, 0, 0)
                        }
                        Err(source) => {
                            first_error = Some(SweepError::Case {
                                index: cs[0].index,
                                id: cs[0].id.clone(),
                                source,
                            });
                            stop.store(true, Ordering::Relaxed);
                            continue;
                        }
                    };
                    if let Err(e) = journal.append(&text) {
                        first_error = Some(e);
                        stop.store(true, Ordering::Relaxed);
                        continue;
                    }
                    dirty = true;
                    report.computed += computed;
                    report.crossings += crossings;
                    report.steps += steps;
                    progress.advance(cs.len() as u64);
                }
                Ok(_) | Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => break,
            }
            if dirty && last_sync.elapsed() >= SYNC_INTERVAL && first_error.is_none() {
                if let Err(e) = journal.sync() {
                    first_error = Some(e);
                    stop.store(true, Ordering::Relaxed);
                }
                last_sync = Instant::now();
                dirty = false;
            }
        }
    });
    progress.finish();
    if let Some(e) = first_error {
        // The whole rows written so far are kept for a resume.
        let _ = journal.sync();
        return Err(e);
    }
    journal.sync()?;
    report.complete = report.resumed + report.computed == ncases;
    let text = journal.text()?;
    (report.lifted_cases, report.step_failed_cases) = flagged_cases(&text);
    if report.resumed + report.computed + report.failed == ncases {
        journal.replace(&sorted(&text))?;
        if report.complete && study.realizations > 1 {
            let text = summary(&SweepTable::parse(&journal.text()?));
            crate::files::write_atomic(&summary_path(&opts.out), text.as_bytes())?;
        }
    }
    report.seconds = t0.elapsed().as_secs_f64();
    Ok(report)
}

/// The cases of sweep text `text` whose rows flag them, in one pass: those on which a tyre
/// lifted off (`lift_off` names a tyre), and those whose step check failed
/// (`step_daf_change` beyond [`STEP_CHECK_TOLERANCE`]).
fn flagged_cases(text: &str) -> (usize, usize) {
    let (mut lifted, mut coarse) = (HashSet::new(), HashSet::new());
    for l in text.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != table::COLUMNS {
            continue;
        }
        if !f[table::LIFT_OFF].is_empty() {
            lifted.insert(f[table::CASE_ID]);
        }
        if f[table::STEP]
            .parse::<f64>()
            .is_ok_and(|x| x > STEP_CHECK_TOLERANCE)
        {
            coarse.insert(f[table::CASE_ID]);
        }
    }
    (lifted.len(), coarse.len())
}

/// The step check of a bundle's work items `items`, which gave `results`, made as `vbi run`
/// makes it ([`crate::crossing::scenario::StepCheck`]): each item crossed again at twice its
/// step, and per case the largest change of a span's DAF between the two; while a case moves
/// by more than [`STEP_CHECK_TOLERANCE`] and the step is the default rule's (no `dt_s` of the
/// study's own), the step is halved and the item computed again, at most
/// [`MAX_STEP_HALVINGS`] times. A doubled step that the integration refuses is compared with
/// the halved one instead, and a halving it refuses stops, as in `vbi run`. Each result
/// becomes the one at its last step, with each case's change against twice it and the
/// crossings and steps of every run. The reruns go the way the items went (superposed,
/// branched or direct, all cases of an item at one step), those of the bundle's items that
/// run again together sharing the lanes (`run_bundle`, bit for bit the items alone); an item
/// measured for load sharing (`sets`) is watched again.
fn check_steps(
    items: &[(Mode, Vec<&Case>, usize)],
    results: &mut [Result<ItemResult, BatchError>],
    v: &LinearVehicle,
    sets: Option<&[AxleSet]>,
) {
    // The items `list` (index, step) computed again at those steps.
    let rerun = |list: &[(usize, f64)]| -> Vec<Result<ItemResult, BatchError>> {
        if list.is_empty() {
            return Vec::new();
        }
        let owned: Vec<Vec<Case>> = (list.iter())
            .map(|&(i, dt)| {
                (items[i].1.iter())
                    .map(|c| {
                        let mut c = (*c).clone();
                        c.scenario.dt_s = Some(dt);
                        c
                    })
                    .collect()
            })
            .collect();
        let at: Vec<(Mode, Vec<&Case>, usize)> = (list.iter().zip(&owned))
            .map(|(&(i, _), cs)| (items[i].0, cs.iter().collect(), items[i].2))
            .collect();
        match (sets, at.as_slice()) {
            (Some(sets), _) => (at.iter())
                .map(|(_, cs, _)| run_sharing(cs, v, sets))
                .collect(),
            (None, [(mode, cs, n_max)]) => vec![run_item(*mode, cs, *n_max, v)],
            (None, _) => run_bundle(&at, v),
        }
    };
    let changes = |fine: &ItemResult, coarse: &ItemResult| -> Vec<f64> {
        (fine.spans.iter().zip(&coarse.spans))
            .map(|(a, b)| {
                (a.iter().zip(b))
                    .map(|(a, b)| (a.daf - b.daf).abs())
                    .fold(0.0, f64::max)
            })
            .collect()
    };
    // A step the integration refuses (twice a step near the quarter period of the highest
    // frequency; half one near the most steps a crossing may take).
    let refused = |e: &BatchError| {
        matches!(
            e,
            BatchError::Integration(IntegrationError::Parameter { field: "dt", .. })
        )
    };
    let fails = |moved: &[f64]| moved.iter().any(|&x| x > STEP_CHECK_TOLERANCE);
    let own_step = |i: usize| items[i].1[0].scenario.dt_s.is_some();
    /// One item's check so far: the runs' crossings and steps, the halvings, the last
    /// changes, and whether a halving was refused.
    struct Check {
        crossings: usize,
        steps: u64,
        halvings: usize,
        moved: Vec<f64>,
        stopped: bool,
    }
    impl Check {
        /// Count the crossings and steps of another run `r`.
        fn add(&mut self, r: &ItemResult) {
            self.crossings += r.crossings;
            self.steps += r.steps;
        }
    }
    let mut checks: Vec<Option<Check>> = (results.iter())
        .map(|r| {
            r.as_ref().ok().map(|g| Check {
                crossings: g.crossings,
                steps: g.steps,
                halvings: 0,
                moved: Vec::new(),
                stopped: false,
            })
        })
        .collect();
    let dt = |results: &[Result<ItemResult, BatchError>], i: usize| {
        results[i].as_ref().map_or(0.0, |g| g.dt)
    };
    // Twice each step; where refused, half of it.
    let list: Vec<(usize, f64)> = (0..items.len())
        .filter(|&i| checks[i].is_some())
        .map(|i| (i, 2.0 * dt(results, i)))
        .collect();
    let mut halves = Vec::new();
    for (&(i, _), r) in list.iter().zip(rerun(&list)) {
        match r {
            Ok(coarse) => {
                let (c, got) = (checks[i].as_mut().expect("checked"), &results[i]);
                c.add(&coarse);
                c.moved = changes(got.as_ref().expect("checked"), &coarse);
            }
            Err(e) if refused(&e) => halves.push((i, dt(results, i) / 2.0)),
            Err(e) => (results[i], checks[i]) = (Err(e), None),
        }
    }
    for (&(i, _), r) in halves.iter().zip(rerun(&halves)) {
        match r {
            Ok(finer) => {
                let c = checks[i].as_mut().expect("checked");
                c.add(&finer);
                c.moved = changes(&finer, results[i].as_ref().expect("checked"));
                if !own_step(i) && fails(&c.moved) {
                    results[i] = Ok(finer);
                    c.halvings += 1;
                }
            }
            Err(e) => (results[i], checks[i]) = (Err(e), None),
        }
    }
    // Halve the default steps that fail, together, until they pass.
    loop {
        let list: Vec<(usize, f64)> = (0..items.len())
            .filter(|&i| {
                checks[i].as_ref().is_some_and(|c| {
                    !own_step(i) && !c.stopped && c.halvings < MAX_STEP_HALVINGS && fails(&c.moved)
                })
            })
            .map(|i| (i, dt(results, i) / 2.0))
            .collect();
        if list.is_empty() {
            break;
        }
        for (&(i, _), r) in list.iter().zip(rerun(&list)) {
            let c = checks[i].as_mut().expect("checked");
            match r {
                Ok(finer) => {
                    c.add(&finer);
                    c.moved = changes(&finer, results[i].as_ref().expect("checked"));
                    results[i] = Ok(finer);
                    c.halvings += 1;
                }
                // No finer step is admitted: the step is kept, and the case flagged.
                Err(e) if refused(&e) => c.stopped = true,
                Err(e) => (results[i], checks[i]) = (Err(e), None),
            }
        }
    }
    for (r, c) in results.iter_mut().zip(checks) {
        if let (Ok(got), Some(c)) = (r, c) {
            got.step_change = c.moved;
            got.crossings = c.crossings;
            got.steps = c.steps;
        }
    }
}

/// What one work item gives: its time step, each case's span results and tyre forces (and
/// load sharing, when measured), the crossings it took and the time steps integrated.
struct ItemResult {
    dt: f64,
    spans: Vec<Vec<crate::crossing::response::SpanResult>>,
    tyres: Vec<Vec<TyreForces>>,
    /// Each case's step check when the study makes it ([`check_steps`]; empty otherwise).
    step_change: Vec<f64>,
    /// Each case's torsional results where its crossing was its own (empty otherwise).
    torsion: Vec<Vec<SpanTorsion>>,
    sharing: Vec<Vec<GroupSharing>>,
    crossings: usize,
    steps: u64,
}

/// Compute the cases `cs` (one vehicle) one crossing each, watched by a [`LoadSharing`] of
/// the vehicle's groups `sets`: the crossing `vbi run --load-sharing` makes at the case's
/// step (its own `dt_s`, else the default rule).
fn run_sharing(
    cs: &[&Case],
    v: &LinearVehicle,
    sets: &[AxleSet],
) -> Result<ItemResult, BatchError> {
    let mut out = ItemResult {
        dt: 0.0,
        spans: Vec::with_capacity(cs.len()),
        tyres: Vec::with_capacity(cs.len()),
        step_change: Vec::new(),
        torsion: Vec::with_capacity(cs.len()),
        sharing: Vec::with_capacity(cs.len()),
        crossings: 0,
        steps: 0,
    };
    for c in cs {
        let sys = c.scenario.couple(v.clone())?;
        let mut obs = LoadSharing::new(sets.to_vec());
        let r =
            cross_observed(&sys, &c.scenario.options(false), &mut obs).map_err(|e| match e {
                CrossError::Integration(e) => BatchError::Integration(e),
                // The load-sharing observer keeps sums in memory and never fails.
                CrossError::History(e) => unreachable!("load sharing: {e}"),
            })?;
        out.dt = r.dt;
        out.crossings += 1;
        out.steps += r.steps as u64;
        out.spans.push(r.span_results);
        out.tyres.push(r.tyres);
        out.torsion.push(r.torsion);
        out.sharing.push(obs.result());
    }
    Ok(out)
}

/// Compute one work item.
fn run_item(
    mode: Mode,
    cs: &[&Case],
    n_max: usize,
    v: &LinearVehicle,
) -> Result<ItemResult, BatchError> {
    let s0 = &cs[0].scenario;
    let sc: Vec<_> = cs.iter().map(|c| c.scenario.clone()).collect();
    let mut torsion = Vec::new();
    let g = if n_max == 0 && mode == Mode::Direct {
        // One crossing per case, as `run_group` runs them, keeping the torsional results.
        let mut dt = 0.0;
        let (mut spans, mut tyres) = (Vec::new(), Vec::new());
        for c in cs {
            let r = crate::study::batch::direct(&c.scenario, v)?;
            dt = r.dt;
            spans.push(r.span_results);
            tyres.push(r.tyres);
            torsion.push(r.torsion);
        }
        GroupResult {
            dt,
            case_results: spans,
            tyres,
        }
    } else if n_max > 0 {
        prefix_cases(cs, crate::study::batch::prefix_viaducts(s0, v, n_max)?)
    } else {
        run_group(&sc, v, mode)?
    };
    Ok(item_result(mode, cs, n_max, g, torsion))
}

/// What a bundle holds: items of one kind, whose crossings are stepped together in SIMD
/// lanes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// One-case direct items (`batch::direct_many`).
    Direct,
    /// Superposed groups (`batch::superpose_many`).
    Superpose,
    /// Prefix viaducts (`batch::prefix_viaducts_many`).
    Prefix,
}

impl Kind {
    /// The kind of the work item `w`, if it can share a bundle.
    fn of(w: &(Mode, Vec<&Case>, usize)) -> Option<Kind> {
        match w {
            (Mode::Superpose, _, 0) => Some(Kind::Superpose),
            (Mode::Direct, cs, 0) if cs.len() == 1 => Some(Kind::Direct),
            (Mode::Direct, _, n_max) if *n_max > 0 => Some(Kind::Prefix),
            _ => None,
        }
    }

    /// How much of a bundle's [`room`](Kind::room) the item `w` takes.
    fn size(self, w: &(Mode, Vec<&Case>, usize)) -> usize {
        match self {
            Kind::Direct | Kind::Prefix => 1,
            Kind::Superpose => {
                let sc: Vec<_> = w.1.iter().map(|c| c.scenario.clone()).collect();
                cost(&sc, Mode::Superpose).0
            }
        }
    }

    /// Most of a bundle: sixteen crossings (four lanes refilled three times, enough to keep
    /// the lanes full as crossings of different lengths end, few enough to spread a sweep's
    /// work over the threads), or four long crossings of prefix viaducts, one a lane, whose
    /// branches take the lanes as they come.
    fn room(self) -> usize {
        match self {
            Kind::Direct | Kind::Superpose => 16,
            Kind::Prefix => 4,
        }
    }
}

/// The work items in bundles: runs of consecutive items of one [`Kind`] whose `group` (the
/// vehicle, and whether its load sharing is watched) is one and is not watched, as many as
/// the kind's room takes (an item bigger than it alone); every other item alone.
fn bundle<K: PartialEq>(
    work: &[(Mode, Vec<&Case>, usize)],
    group: impl Fn(&Scenario) -> (K, bool),
) -> Vec<std::ops::Range<usize>> {
    let kind = |w: &(Mode, Vec<&Case>, usize)| {
        let (_, watched) = group(&w.1[0].scenario);
        Kind::of(w).filter(|_| !watched)
    };
    let mut out: Vec<std::ops::Range<usize>> = Vec::new();
    // The kind of the last bundle and the room it has used.
    let mut used = 0;
    for (i, w) in work.iter().enumerate() {
        let k = kind(w);
        let size = k.map_or(0, |k| k.size(w));
        // Every item ends the last bundle, so the one before this is the last bundle's last.
        let joins = i > 0
            && k.is_some_and(|k| {
                let prev = &work[i - 1];
                kind(prev) == Some(k)
                    && used + size <= k.room()
                    && group(&prev.1[0].scenario).0 == group(&w.1[0].scenario).0
            });
        match out.last_mut() {
            Some(b) if joins => {
                b.end = i + 1;
                used += size;
            }
            _ => {
                out.push(i..i + 1);
                used = size;
            }
        }
    }
    out
}

/// A bundle of items of one [`Kind`] and one vehicle, their crossings stepped together.
fn run_bundle(
    items: &[(Mode, Vec<&Case>, usize)],
    v: &LinearVehicle,
) -> Vec<Result<ItemResult, BatchError>> {
    match Kind::of(&items[0]) {
        Some(Kind::Direct) => {
            let scenarios: Vec<&Scenario> =
                items.iter().map(|(_, cs, _)| &cs[0].scenario).collect();
            let crossed = crate::study::batch::direct_many(&scenarios, v);
            items
                .iter()
                .zip(crossed)
                .map(|((mode, cs, n_max), r)| {
                    let r = r?;
                    let g = GroupResult {
                        dt: r.dt,
                        case_results: vec![r.span_results],
                        tyres: vec![r.tyres],
                    };
                    Ok(item_result(*mode, cs, *n_max, g, vec![r.torsion]))
                })
                .collect()
        }
        Some(Kind::Superpose) => {
            let groups: Vec<Vec<Scenario>> = (items.iter())
                .map(|(_, cs, _)| cs.iter().map(|c| c.scenario.clone()).collect())
                .collect();
            let groups: Vec<&[Scenario]> = groups.iter().map(Vec::as_slice).collect();
            let crossed = superpose_many(&groups, v, Stepping::Lanes);
            (items.iter().zip(crossed))
                .map(|((mode, cs, n_max), g)| Ok(item_result(*mode, cs, *n_max, g?, Vec::new())))
                .collect()
        }
        Some(Kind::Prefix) => {
            let cells: Vec<(&Scenario, usize)> = (items.iter())
                .map(|(_, cs, n_max)| (&cs[0].scenario, *n_max))
                .collect();
            let crossed = prefix_viaducts_many(&cells, v, Stepping::Lanes);
            (items.iter().zip(crossed))
                .map(|((mode, cs, n_max), g)| {
                    let g = prefix_cases(cs, g?);
                    Ok(item_result(*mode, cs, *n_max, g, Vec::new()))
                })
                .collect()
        }
        None => unreachable!("bundles of more than one item have a kind"),
    }
}

/// The results of the cases `cs` from their prefix item's viaducts `g` (one a viaduct).
fn prefix_cases(cs: &[&Case], g: GroupResult) -> GroupResult {
    let n = |c: &&Case| c.scenario.spans - 1;
    GroupResult {
        dt: g.dt,
        case_results: cs.iter().map(|c| g.case_results[n(c)].clone()).collect(),
        tyres: cs.iter().map(|c| g.tyres[n(c)].clone()).collect(),
    }
}

/// An item's result from its cases' results `g`: the crossings it took and the steps they
/// integrated.
fn item_result(
    mode: Mode,
    cs: &[&Case],
    n_max: usize,
    g: GroupResult,
    torsion: Vec<Vec<SpanTorsion>>,
) -> ItemResult {
    let dt = g.dt;
    let s0 = &cs[0].scenario;
    let sc: Vec<_> = cs.iter().map(|c| c.scenario.clone()).collect();
    let dur = |s: &Scenario| -> f64 {
        let l: f64 = s.lengths().iter().sum::<f64>() + s.approach_m + s.departure_m;
        l / s.speed_ms()
    };
    let n = if n_max > 0 { 1 } else { cost(&sc, mode).0 };
    let mut steps = 0;
    if dt > 0.0 {
        let d = if n_max > 0 {
            dur(&Scenario {
                spans: n_max,
                ..s0.clone()
            })
        } else {
            dur(s0)
        };
        steps = (n as f64 * d / dt) as u64;
    }
    ItemResult {
        dt,
        spans: g.case_results,
        tyres: g.tyres,
        step_change: Vec::new(),
        torsion,
        sharing: Vec::new(),
        crossings: n,
        steps,
    }
}
