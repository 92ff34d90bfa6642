//! Running a [`Study`]: in parallel (rayon), streaming each finished group of cases to a CSV
//! file that is also the journal of the run, resumable after any interruption, shardable across
//! machines, and merged back with [`merge`].
//!
//! The file: one header line, then one row per case and span with every input in its own
//! column ([`HEADER`]). Rows of one group are written with one `write` as soon as the group is
//! done (so `kill -9` loses at most the groups still running) and `fsync`ed at most every
//! [`SYNC_INTERVAL`] (a power cut loses at most that much); an interruption leaves at most one
//! incomplete tail. On start, an existing file is read back: a case counts as done only if all
//! its span rows are there, complete and carry the identity of the case the study now defines;
//! anything else is dropped (the kept rows are rewritten atomically), and only the missing cases
//! run. When every case of the shard is done, the file is rewritten sorted by case and span
//! (atomic rename), so the final file does not depend on thread count or on interruptions.
//!
//! Numbers print in Rust's shortest round-trip form: a value read back is bit-identical.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use kane_core::numeric::LinearVehicle;
use rayon::prelude::*;

use crate::batch::{BatchError, GroupResult, Mode, cost, plan, run_group};
use crate::response::SpanResult;
use crate::study::{Case, Study, StudyError, groups};

/// Columns of a sweep file.
pub const HEADER: &str = "case,case_id,vehicle,static_loads,spans,span_length_m,mass_per_length_kg_m,flexural_rigidity_nm2,modes,damping_ratio,speed_kmh,hog_mm,roughness,realization,seed,approach_m,departure_m,dt_s,static_method,span,daf,daf_deflection,max_total_moment_nm,max_static_moment_nm,max_total_deflection_m,max_static_deflection_m,max_abs_acceleration_ms2";

/// Input columns that identify a Monte Carlo cell (all inputs but realization and seed).
const CELL_COLUMNS: [&str; 16] = [
    "vehicle",
    "static_loads",
    "spans",
    "span_length_m",
    "mass_per_length_kg_m",
    "flexural_rigidity_nm2",
    "modes",
    "damping_ratio",
    "speed_kmh",
    "hog_mm",
    "roughness",
    "approach_m",
    "departure_m",
    "dt_s",
    "static_method",
    "span",
];

/// Why a sweep failed.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The study is invalid.
    #[error("{0}")]
    Study(#[from] StudyError),
    /// A vehicle cannot be resolved.
    #[error("{0}")]
    Vehicle(String),
    /// A case failed.
    #[error("case {index} ({id}): {source}")]
    Case {
        /// Case index.
        index: usize,
        /// Case identity.
        id: String,
        /// The cause.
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
    /// Input/output.
    #[error("{0}")]
    Io(#[from] std::io::Error),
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
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let (a, b) = s
            .split_once('/')
            .ok_or_else(|| format!("`{s}` is not K/N"))?;
        let k: usize = a
            .trim()
            .parse()
            .map_err(|_| format!("`{a}` is not a number"))?;
        let n: usize = b
            .trim()
            .parse()
            .map_err(|_| format!("`{b}` is not a number"))?;
        if n == 0 || k == 0 || k > n {
            return Err(format!("`{s}`: need 1 <= K <= N"));
        }
        Ok(Shard { k, n })
    }
}

/// Longest time written rows wait for `fsync`.
pub const SYNC_INTERVAL: std::time::Duration = std::time::Duration::from_secs(2);

/// Options of [`sweep`].
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Output CSV (also the journal).
    pub out: PathBuf,
    /// Run only this part of the grid (whole groups, group `g` in part `g mod n + 1`).
    pub shard: Option<Shard>,
    /// Worker threads (`None`: rayon's default).
    pub threads: Option<usize>,
    /// Show a progress bar (terminal) or progress lines (otherwise).
    pub progress: bool,
    /// Stop after this many groups (for tests of interruption).
    pub max_groups: Option<usize>,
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
    /// Whether every case of the shard is in the file.
    pub complete: bool,
}

/// Format one case's rows.
pub fn rows(case: &Case, dt: f64, spans: &[SpanResult]) -> String {
    let s = &case.scenario;
    let lengths = s.lengths();
    let mut out = String::new();
    for r in spans {
        let k = r.index - 1;
        let hog = s.hog_mm.unwrap_or(lengths[k] / 400.0 * 1000.0);
        let _ = writeln!(
            out,
            "{},{},{},{:?},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:?},{},{},{},{},{},{},{},{}",
            case.index,
            case.id,
            s.vehicle.replace(',', ";"),
            s.static_loads,
            lengths.len(),
            lengths[k],
            s.mass_per_length_kg_m,
            s.flexural_rigidity_nm2,
            s.modes,
            s.damping_ratio,
            s.speed_kmh,
            hog,
            s.roughness.map_or("none".to_string(), |c| format!("{c:?}")),
            case.realization,
            if s.roughness.is_some() { s.seed } else { 0 },
            s.approach_m,
            s.departure_m,
            dt,
            s.static_method,
            r.index,
            r.daf,
            r.daf_deflection,
            r.max_total_moment_nm,
            r.max_static_moment_nm,
            r.max_total_deflection_m,
            r.max_static_deflection_m,
            r.max_abs_acceleration,
        );
    }
    out
}

/// A parsed sweep file: header and rows (each row's text without newline).
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows as field lists.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Index of column `name`.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Read a sweep (or summary) CSV; incomplete last line dropped.
    pub fn read(path: &Path) -> Result<Table, SweepError> {
        let text = std::fs::read_to_string(path)?;
        let mut lines = text.split_inclusive('\n');
        let head = lines.next().unwrap_or("");
        let columns: Vec<String> = head.trim_end().split(',').map(str::to_string).collect();
        let rows = lines
            .filter(|l| l.ends_with('\n'))
            .map(|l| {
                l.trim_end()
                    .split(',')
                    .map(str::to_string)
                    .collect::<Vec<_>>()
            })
            .filter(|r| r.len() == columns.len())
            .collect();
        Ok(Table { columns, rows })
    }

    /// Column `name` of every row as numbers (NaN where not a number).
    pub fn f64s(&self, name: &str) -> Vec<f64> {
        let c = self.col(name).expect("column");
        self.rows
            .iter()
            .map(|r| r[c].parse().unwrap_or(f64::NAN))
            .collect()
    }
}

/// Read what an existing file holds: the complete cases among `want` (id -> expected span
/// count), and the kept text. Rows of unknown or incomplete cases are dropped.
fn resume_state(
    path: &Path,
    want: &HashMap<String, usize>,
) -> Result<Option<(HashSet<String>, String)>, SweepError> {
    let text = match std::fs::read(path) {
        Ok(t) => String::from_utf8_lossy(&t).into_owned(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e.into()),
    };
    if text.is_empty() {
        return Ok(None);
    }
    let mut lines = text.split_inclusive('\n');
    let head = lines.next().unwrap_or("");
    if head.trim_end() != HEADER {
        if !head.ends_with('\n') && HEADER.starts_with(head) {
            return Ok(None);
        }
        return Err(SweepError::Format {
            path: path.display().to_string(),
            reason: "exists and is not a sweep file of this version (different header); \
                     choose another --out"
                .into(),
        });
    }
    let ncol = HEADER.split(',').count();
    // id -> (rows, distinct spans)
    let mut by_case: BTreeMap<String, (Vec<&str>, HashSet<String>)> = BTreeMap::new();
    for l in lines {
        if !l.ends_with('\n') {
            continue;
        }
        let f: Vec<&str> = l.trim_end().split(',').collect();
        if f.len() != ncol {
            continue;
        }
        let e = by_case.entry(f[1].to_string()).or_default();
        if e.1.insert(f[19].to_string()) {
            e.0.push(l);
        }
    }
    let mut done = HashSet::new();
    let mut kept = String::from(HEADER);
    kept.push('\n');
    for (id, (rows, spans)) in by_case {
        if want.get(&id) == Some(&spans.len()) {
            for r in rows {
                kept.push_str(r);
            }
            done.insert(id);
        }
    }
    Ok(Some((done, kept)))
}

/// Write `text` to `path` atomically (temporary file, fsync, rename).
pub fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension("csv.tmp");
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// Sort the rows of sweep text by case index then span index.
fn sorted(text: &str) -> String {
    let mut lines = text.split_inclusive('\n');
    let head = lines.next().unwrap_or("").to_string();
    let mut rows: Vec<(usize, usize, &str)> = lines
        .filter(|l| l.ends_with('\n'))
        .map(|l| {
            let mut f = l.split(',');
            let c = f.next().and_then(|x| x.parse().ok()).unwrap_or(usize::MAX);
            let s = l
                .split(',')
                .nth(19)
                .and_then(|x| x.parse().ok())
                .unwrap_or(usize::MAX);
            (c, s, l)
        })
        .collect();
    rows.sort_by_key(|r| (r.0, r.1));
    let mut out = head;
    for r in rows {
        out.push_str(r.2);
    }
    out
}

/// Resolve each distinct vehicle of the cases once.
pub type VehicleResolver<'a> =
    dyn Fn(&str, kane_core::StaticLoads) -> Result<LinearVehicle, String> + Sync + 'a;

/// Run `study` into `opts.out`, resuming whatever the file already holds.
pub fn sweep(
    study: &Study,
    opts: &SweepOptions,
    resolve: &VehicleResolver<'_>,
) -> Result<SweepReport, SweepError> {
    let t0 = Instant::now();
    let cases = study.cases()?;
    let all_groups = groups(&cases);
    let mine: Vec<std::ops::Range<usize>> = all_groups
        .into_iter()
        .enumerate()
        .filter(|(g, _)| opts.shard.is_none_or(|s| g % s.n == s.k - 1))
        .map(|(_, r)| r)
        .collect();
    let want: HashMap<String, usize> = mine
        .iter()
        .flat_map(|r| cases[r.clone()].iter())
        .map(|c| (c.id.clone(), c.scenario.lengths().len()))
        .collect();
    let ncases = want.len();
    let (done, kept) = match resume_state(&opts.out, &want)? {
        Some((d, k)) => (d, k),
        None => (HashSet::new(), format!("{HEADER}\n")),
    };
    write_atomic(&opts.out, &kept)?;
    let resumed = done.len();
    // Work items: (mode from the full group, remaining cases).
    // Work items: (mode, cases, n_max); n_max > 0 marks viaducts of 1..=n_max equal spans that
    // differ only in the number of spans, run as one long crossing with branches
    // ([`crate::batch::prefix_viaducts`]); n_max comes from the whole study.
    let prefix_key = |s: &crate::scenario::Scenario| -> Option<String> {
        if s.span_lengths_m.is_some() {
            return None;
        }
        let mut k = s.clone();
        k.spans = 0;
        Some(k.to_ron())
    };
    let mut prefix: BTreeMap<String, (usize, HashSet<usize>)> = BTreeMap::new();
    for r in groups(&cases) {
        let full: Vec<_> = cases[r.clone()]
            .iter()
            .map(|c| c.scenario.clone())
            .collect();
        if plan(&full) == Mode::Direct {
            for c in &cases[r] {
                if let Some(k) = prefix_key(&c.scenario) {
                    let e = prefix.entry(k).or_default();
                    e.0 = e.0.max(c.scenario.spans);
                    e.1.insert(c.scenario.spans);
                }
            }
        }
    }
    prefix.retain(|_, e| e.1.len() > 1);
    let mut held: BTreeMap<String, Vec<&Case>> = BTreeMap::new();
    let mut work: Vec<(Mode, Vec<&Case>, usize)> = Vec::new();
    for r in &mine {
        let full: Vec<_> = cases[r.clone()]
            .iter()
            .map(|c| c.scenario.clone())
            .collect();
        let mode = plan(&full);
        let rest: Vec<&Case> = cases[r.clone()]
            .iter()
            .filter(|c| !done.contains(&c.id))
            .collect();
        if rest.is_empty() {
            continue;
        }
        match mode {
            Mode::Superpose => work.push((mode, rest, 0)),
            Mode::Direct => {
                for c in rest {
                    match prefix_key(&c.scenario).filter(|k| prefix.contains_key(k)) {
                        Some(k) => held.entry(k).or_default().push(c),
                        None => work.push((mode, vec![c], 0)),
                    }
                }
            }
        }
    }
    for (k, cs) in held {
        work.push((Mode::Direct, cs, prefix[&k].0));
    }
    if let Some(m) = opts.max_groups {
        work.truncate(m);
    }
    // Vehicles, once each.
    let mut vehicles: HashMap<(String, String), LinearVehicle> = HashMap::new();
    for (_, cs, _) in &work {
        let s = &cs[0].scenario;
        let key = (s.vehicle.clone(), format!("{:?}", s.static_loads));
        if let std::collections::hash_map::Entry::Vacant(e) = vehicles.entry(key) {
            e.insert(resolve(&s.vehicle, s.static_loads).map_err(SweepError::Vehicle)?);
        }
    }
    let todo: usize = work.iter().map(|w| w.1.len()).sum();
    let expected_crossings: usize = work
        .iter()
        .map(|(m, cs, _)| {
            let sc: Vec<_> = cs.iter().map(|c| c.scenario.clone()).collect();
            cost(&sc, *m).0
        })
        .sum();
    let mut file = std::fs::OpenOptions::new().append(true).open(&opts.out)?;
    let mut bar = progress_bar(opts.progress, todo as u64);
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = opts.threads {
            b = b.num_threads(t);
        }
        b.build()
            .map_err(|e| std::io::Error::other(e.to_string()))?
    };
    type Msg = Result<(String, usize, usize, u64), SweepError>;
    let (tx, rx) = std::sync::mpsc::channel::<Msg>();
    let mut report = SweepReport {
        cases: ncases,
        resumed,
        ..Default::default()
    };
    let mut first_error = None;
    let mut last_sync = Instant::now();
    std::thread::scope(|scope| {
        let work = &work;
        let vehicles = &vehicles;
        scope.spawn(move || {
            pool.install(|| {
                work.par_iter().for_each_with(tx, |tx, (mode, cs, n_max)| {
                    let s0 = &cs[0].scenario;
                    let v = &vehicles[&(s0.vehicle.clone(), format!("{:?}", s0.static_loads))];
                    let sc: Vec<_> = cs.iter().map(|c| c.scenario.clone()).collect();
                    let result = if *n_max > 0 {
                        crate::batch::prefix_viaducts(s0, v, *n_max).map(|g| GroupResult {
                            dt: g.dt,
                            spans: cs
                                .iter()
                                .map(|c| g.spans[c.scenario.spans - 1].clone())
                                .collect(),
                        })
                    } else {
                        run_group(&sc, v, *mode)
                    };
                    let msg = match result {
                        Ok(GroupResult { dt, spans }) => {
                            let mut text = String::new();
                            let mut steps = 0u64;
                            let dur = |s: &crate::scenario::Scenario| -> f64 {
                                let l: f64 =
                                    s.lengths().iter().sum::<f64>() + s.approach_m + s.departure_m;
                                l / s.speed_ms()
                            };
                            for (c, sp) in cs.iter().zip(&spans) {
                                text.push_str(&rows(c, dt, sp));
                            }
                            let n = if *n_max > 0 { 1 } else { cost(&sc, *mode).0 };
                            if dt > 0.0 {
                                let long = crate::scenario::Scenario {
                                    spans: (*n_max).max(1),
                                    ..s0.clone()
                                };
                                let d = if *n_max > 0 { dur(&long) } else { dur(s0) };
                                steps = (n as f64 * d / dt) as u64;
                            }
                            Ok((text, cs.len(), n, steps))
                        }
                        Err(source) => Err(SweepError::Case {
                            index: cs[0].index,
                            id: cs[0].id.clone(),
                            source,
                        }),
                    };
                    let _ = tx.send(msg);
                });
            });
        });
        for msg in rx {
            match msg {
                Ok((text, n, crossings, steps)) => {
                    if first_error.is_some() {
                        continue;
                    }
                    // Written at once (survives kill -9); flushed to disk at most every
                    // SYNC_INTERVAL (survives a power cut except for the last interval).
                    let synced = file.write_all(text.as_bytes()).and_then(|_| {
                        if last_sync.elapsed() >= SYNC_INTERVAL {
                            last_sync = Instant::now();
                            file.sync_data()
                        } else {
                            Ok(())
                        }
                    });
                    if let Err(e) = synced {
                        first_error = Some(SweepError::Io(e));
                        continue;
                    }
                    report.computed += n;
                    report.crossings += crossings;
                    report.steps += steps;
                    bar.inc(n as u64);
                }
                Err(e) => {
                    if first_error.is_none() {
                        first_error = Some(e);
                    }
                }
            }
        }
    });
    bar.finish();
    file.sync_data()?;
    if let Some(e) = first_error {
        return Err(e);
    }
    let _ = expected_crossings;
    report.complete = report.resumed + report.computed == ncases;
    if report.complete {
        let text = std::fs::read_to_string(&opts.out)?;
        write_atomic(&opts.out, &sorted(&text))?;
        if study.realizations > 1 {
            write_atomic(&summary_path(&opts.out), &summary(&Table::read(&opts.out)?))?;
        }
    }
    report.seconds = t0.elapsed().as_secs_f64();
    Ok(report)
}

/// A progress display: indicatif bar on a terminal, a plain line every 10 % otherwise.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    plain: Option<(u64, u64, Instant)>,
}

impl Progress {
    /// Count `n` more cases done.
    pub fn inc(&mut self, n: u64) {
        if let Some(b) = &self.bar {
            b.inc(n);
        }
        if let Some((done, total, t0)) = &mut self.plain {
            let before = *done * 10 / (*total).max(1);
            *done += n;
            let after = *done * 10 / (*total).max(1);
            if after > before {
                let el = t0.elapsed().as_secs_f64();
                let eta = el / *done as f64 * (*total - *done) as f64;
                eprintln!("{done}/{total} cases, {el:.1} s elapsed, ETA {eta:.1} s");
            }
        }
    }

    /// Finish the display.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}

fn progress_bar(show: bool, total: u64) -> Progress {
    if !show || total == 0 {
        return Progress {
            bar: None,
            plain: None,
        };
    }
    if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(total);
        if let Ok(st) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} cases  {per_sec}  elapsed {elapsed}  ETA {eta}",
        ) {
            b.set_style(st);
        }
        Progress {
            bar: Some(b),
            plain: None,
        }
    } else {
        Progress {
            bar: None,
            plain: Some((0, total, Instant::now())),
        }
    }
}

/// Path of the Monte Carlo summary next to a sweep file: `X.csv` -> `X.summary.csv`.
pub fn summary_path(out: &Path) -> PathBuf {
    out.with_extension("summary.csv")
}

/// Value at quantile `q` (0..1) of sorted data by linear interpolation (Hyndman-Fan type 7).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Monte Carlo summary of a sweep table: per cell (all inputs but realization and seed) and
/// span, the number of realizations, mean, standard deviation, 95th percentile and maximum of
/// the moment DAF, and the mean deflection DAF.
pub fn summary(t: &Table) -> String {
    let cols: Vec<usize> = CELL_COLUMNS.iter().filter_map(|c| t.col(c)).collect();
    let (cd, cy) = (t.col("daf"), t.col("daf_deflection"));
    let mut cells: BTreeMap<Vec<String>, (usize, Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let ci = t.col("case");
    for r in &t.rows {
        let key: Vec<String> = cols.iter().map(|&c| r[c].clone()).collect();
        let e = cells
            .entry(key)
            .or_insert((usize::MAX, Vec::new(), Vec::new()));
        let idx = ci.and_then(|c| r[c].parse().ok()).unwrap_or(usize::MAX);
        e.0 = e.0.min(idx);
        e.1.push(cd.map_or(f64::NAN, |c| r[c].parse().unwrap_or(f64::NAN)));
        e.2.push(cy.map_or(f64::NAN, |c| r[c].parse().unwrap_or(f64::NAN)));
    }
    let mut rows: Vec<_> = cells.into_iter().collect();
    rows.sort_by(|a, b| (a.1.0, &a.0).cmp(&(b.1.0, &b.0)));
    let mut out = String::new();
    let head: Vec<&str> = CELL_COLUMNS
        .iter()
        .copied()
        .filter(|c| t.col(c).is_some())
        .collect();
    let _ = writeln!(
        out,
        "{},realizations,daf_mean,daf_sd,daf_p95,daf_max,daf_deflection_mean",
        head.join(",")
    );
    for (key, (_, mut d, y)) in rows {
        let n = d.len();
        let mean = d.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        d.sort_by(f64::total_cmp);
        let ym = y.iter().sum::<f64>() / n as f64;
        let _ = writeln!(
            out,
            "{},{n},{mean},{sd},{},{},{ym}",
            key.join(","),
            quantile(&d, 0.95),
            d[n - 1]
        );
    }
    out
}

/// Join sweep files (shards, or repeated runs) into `out`, sorted by case and span. A row that
/// appears in several files must be identical in all; files must share the header.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<usize, SweepError> {
    let mut rows: BTreeMap<(usize, usize), String> = BTreeMap::new();
    let mut ids: HashMap<usize, String> = HashMap::new();
    for p in inputs {
        let text = std::fs::read_to_string(p)?;
        let mut lines = text.split_inclusive('\n');
        let head = lines.next().unwrap_or("");
        if head.trim_end() != HEADER {
            return Err(SweepError::Format {
                path: p.display().to_string(),
                reason: "not a sweep file (header differs)".into(),
            });
        }
        for l in lines.filter(|l| l.ends_with('\n')) {
            let f: Vec<&str> = l.trim_end().split(',').collect();
            if f.len() != HEADER.split(',').count() {
                continue;
            }
            let bad = |reason: String| SweepError::Format {
                path: p.display().to_string(),
                reason,
            };
            let c: usize = f[0]
                .parse()
                .map_err(|_| bad(format!("bad case `{}`", f[0])))?;
            let s: usize = f[19]
                .parse()
                .map_err(|_| bad(format!("bad span `{}`", f[19])))?;
            if let Some(id) = ids.get(&c)
                && id != f[1]
            {
                return Err(bad(format!(
                    "case {c} has identity {} here and {id} elsewhere: the files come from different studies",
                    f[1]
                )));
            }
            ids.insert(c, f[1].to_string());
            if let Some(old) = rows.get(&(c, s))
                && old != l
            {
                return Err(bad(format!("case {c} span {s} differs between files")));
            }
            rows.insert((c, s), l.to_string());
        }
    }
    let mut text = format!("{HEADER}\n");
    for r in rows.values() {
        text.push_str(r);
    }
    write_atomic(out, &text)?;
    let t = Table::read(out)?;
    let multi = t
        .col("realization")
        .is_some_and(|c| t.rows.iter().any(|r| r[c] != "0"));
    if multi {
        write_atomic(&summary_path(out), &summary(&t))?;
    }
    Ok(ids.len())
}
