//! A parametric study: a base [`Scenario`] and axes over any of bridge model, vehicle,
//! roughness class, number of spans, span length, damping, the deck's torsion (`GJ`, `I_p`),
//! lane offset, speed, platoon size and gap, hog and roughness realization; the grid of cases
//! it spans, each with a stable identity and a seed derived from its own parameters.
//!
//! Order of the grid (outermost first): bridge of a stock ([`crate::study::stock`]), bridge
//! model, vehicle, roughness, spans, span length, damping ratio, torsional rigidity, polar
//! inertia, lane offset, speed, platoon, gap, hog, realization. Consecutive cases that differ only in hog and realization form a
//! *group*, the unit of work of a sweep (one shared sequence of system matrices,
//! [`crate::study::batch`]).
//!
//! Seeds: realization `j` of roughness class `c` uses `derive_seed(study.seed, c, j)`, whatever
//! the vehicle, speed, hog or span layout. The road is a property of the realization, as on a
//! real bridge: every vehicle, speed and hog of a realization meets the same road (common random
//! numbers), so differences across the grid are not sampling noise, and a case's numbers never
//! depend on thread count, order or sharding.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use kane_core::digits::Sig;
use kane_core::parse::ParseChoiceError;

use crate::bridge::profile::{IsoClass, parse_surface, segment_seed};
use crate::crossing::scenario::{BridgeModel, Platoon, Scenario, ScenarioError};
use crate::ron_input::RonError;
use crate::study::stock::{StockBridge, read_stock};

/// Why a study is unusable.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A bad field or axis.
    #[error("study field `{field}`: {reason}")]
    Field {
        /// Field name.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The RON text does not parse.
    #[error("study: {0}")]
    Parse(RonError),
    /// A file the cases refer to (vehicle, hog or profile table) cannot be read for its
    /// identity.
    #[error(transparent)]
    File(#[from] Box<crate::files::FileError>),
    /// More cases than one sweep holds in memory.
    #[error(
        "the study has {} cases, more than the {} one sweep holds in memory; split it into \
         several studies along an axis (for example two ranges of `speed_kmh`), each with its \
         own output file",
        .cases.map_or("more than 2^64".to_string(), |n| n.to_string()), MAX_CASES
    )]
    TooManyCases {
        /// The number of cases (`None`: more than `u64` counts).
        cases: Option<u64>,
    },
    /// The bridge stock file is unusable.
    #[error(transparent)]
    Stock(#[from] crate::study::stock::StockError),
    /// A case's scenario is invalid.
    #[error("study case {index}")]
    Case {
        /// Case index.
        index: usize,
        /// The cause.
        #[source]
        source: ScenarioError,
    },
}

/// Why an axis given as text (`START:STOP:STEP`, `a,b,c`, one value) is unusable.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AxisError {
    /// A range without exactly three parts.
    #[error("`{0}` is not START:STOP:STEP")]
    NotARange(String),
    /// A value that is not a number.
    #[error("`{word}`{} is not a number", .within.as_ref().map_or(String::new(), |t| format!(" in `{t}`")))]
    NotANumber {
        /// The value.
        word: String,
        /// The range it is part of, if any.
        within: Option<String>,
    },
    /// A range running backwards, or with a step that is not positive and finite.
    #[error("`{0}`: need START <= STOP and a positive STEP")]
    Backwards(String),
    /// A range of more than ten million values.
    #[error("`{0}` has too many values")]
    TooLong(String),
    /// A range whose STOP is not START plus a whole number of steps: both ends are included,
    /// so the range would silently end short of the STOP it names.
    #[error(
        "`{text}`: STOP is not START plus a whole number of steps (the last value would be \
         {last}); give a STOP on the steps ({last} or {next}) or another STEP"
    )]
    OffStep {
        /// The range.
        text: String,
        /// The last value of the range below STOP, and the next one above it.
        last: f64,
        /// See `last`.
        next: f64,
    },
    /// A roughness that is neither `none` nor a class.
    #[error(transparent)]
    Surface(#[from] ParseChoiceError),
}

fn field(field: &'static str, reason: impl Into<String>) -> StudyError {
    StudyError::Field {
        field,
        reason: reason.into(),
    }
}

/// A study: base scenario and axes. An empty axis keeps the base value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Study {
    /// Name (used in reports).
    pub name: String,
    /// Every field not swept.
    pub base: Scenario,
    /// A bridge stock file (CSV, [`crate::study::stock`]): every bridge of it, crossed with the
    /// other axes, replacing the base's spans, span lengths, properties and bridge model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bridges: Option<PathBuf>,
    /// Bridge models (`Simple`, `Continuous`, `Modal(file: ...)`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bridge: Vec<BridgeModel>,
    /// Vehicle names or files.
    pub vehicle: Vec<String>,
    /// Roughness classes; `None` is the smooth road.
    pub roughness: Vec<Option<IsoClass>>,
    /// Numbers of equal spans.
    pub spans: Vec<usize>,
    /// Span lengths, m.
    pub span_length_m: Vec<f64>,
    /// Bridge damping ratios.
    pub damping_ratio: Vec<f64>,
    /// Torsional rigidities `GJ` of every span, N m^2 (the spans twist: with a
    /// `polar_inertia_kg_m` axis or the base's).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub torsional_rigidity_nm2: Vec<f64>,
    /// Polar mass moments of inertia per length of every span, kg m (with a
    /// `torsional_rigidity_nm2` axis or the base's).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub polar_inertia_kg_m: Vec<f64>,
    /// Lane offsets of the vehicle from the deck's centre line, m (positive to the left).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub lane_offset_m: Vec<f64>,
    /// Speeds, km/h.
    pub speed_kmh: Vec<f64>,
    /// Hog heights at midspan, mm.
    pub hog_mm: Vec<f64>,
    /// Hog heights as fractions of L/400 of each span (exclusive with `hog_mm`).
    pub hog_l400: Vec<f64>,
    /// Platoon sizes: each case runs that many copies of its vehicle
    /// ([`crate::crossing::scenario::Platoon`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub platoon: Vec<usize>,
    /// Platoon gaps from the rear axle of one vehicle to the front axle of the next, m.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub gap_m: Vec<f64>,
    /// Roughness realizations per grid cell (Monte Carlo); only for rough roads.
    pub realizations: usize,
    /// Study seed from which every realization's seed is derived.
    pub seed: u64,
    /// Also measure how each vehicle's axle groups share their load
    /// ([`crate::crossing::load_sharing`]): the sweep file's `lsc_max`, `peak_dlsc_max` and
    /// `load_sharing` columns. Every case then runs directly, watched step by step.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub load_sharing: bool,
    /// Also check each case's time step as `vbi run` does: every case crossed again at twice
    /// its step, and where a span's DAF moves by more than
    /// [`crate::crossing::scenario::STEP_CHECK_TOLERANCE`] the default step halved until two
    /// steps agree (a `dt_s` of the study's own is kept). The sweep file's `step_daf_change`
    /// column gives the last change (empty when not checked); one still beyond the tolerance
    /// flags the case. Costs about half again, and twice more for each halving.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub check_step: bool,
}

impl Default for Study {
    fn default() -> Self {
        Study {
            name: "study".into(),
            base: Scenario::default(),
            bridges: None,
            bridge: Vec::new(),
            vehicle: Vec::new(),
            roughness: Vec::new(),
            spans: Vec::new(),
            span_length_m: Vec::new(),
            damping_ratio: Vec::new(),
            torsional_rigidity_nm2: Vec::new(),
            polar_inertia_kg_m: Vec::new(),
            lane_offset_m: Vec::new(),
            speed_kmh: Vec::new(),
            hog_mm: Vec::new(),
            hog_l400: Vec::new(),
            platoon: Vec::new(),
            gap_m: Vec::new(),
            realizations: 1,
            seed: 1,
            load_sharing: false,
            check_step: false,
        }
    }
}

/// One case of the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Position in the grid, 0-based.
    pub index: usize,
    /// Realization index, 0-based (0 on a smooth road).
    pub realization: usize,
    /// The full scenario of the case (seed resolved).
    pub scenario: Scenario,
    /// The id of the bridge of a bridge stock the case runs on (`None` outside a stock).
    pub bridge_id: Option<String>,
    /// Stable identity: 16 hex digits of a hash of everything that changes the case's numbers
    /// ([`case_identity`]).
    pub id: String,
}

/// Version of the solver's numerics recorded in every case identity. Bump it with any change
/// that changes a number a sweep writes (integration, recovery, bridge or vehicle models), so
/// that a resumed sweep recomputes the rows an older solver wrote instead of mixing them with
/// new ones. The test `numerics_pin` holds the bits of one crossing with the version: a change
/// that moves one fails it until the version is raised and the new bits pinned. Version 2: the
/// step's fused multiply-adds and its `L D L^T` contact solve (round-off, about 1e-11).
/// Version 3: a rough road reaches every tyre (`RoadProfile::covering`), where tyres behind
/// the approach or beyond the departure stood on a flat road and met the roughness as a step.
pub const NUMERICS_VERSION: u32 = 3;

/// Most cases one study may have: the grid is held in memory (a million cases take about
/// 360 MB and 9 s to build and validate), and a sweep keeps a few more copies of each case's
/// identity.
pub const MAX_CASES: usize = 1_000_000;

/// Content digests of the files cases refer to, read once per path.
#[derive(Debug, Default)]
pub struct FileDigests(HashMap<PathBuf, String>);

impl FileDigests {
    /// The digest of the content of `path` (a bounded read; errors name the file as `what`).
    pub fn of(&mut self, path: &Path, what: &'static str) -> Result<String, StudyError> {
        if let Some(d) = self.0.get(path) {
            return Ok(d.clone());
        }
        let text =
            crate::files::read_text(path, what, crate::files::MAX_TABLE_BYTES).map_err(Box::new)?;
        let d = stable_id(&text);
        self.0.insert(path.to_path_buf(), d.clone());
        Ok(d)
    }
}

/// The identity of a case: a hash of its scenario's RON text, of the content (not the path) of
/// every file it refers to (a vehicle description, each of its traffic's, `hog_csv`,
/// `profile_csv`, a modal file) and of [`NUMERICS_VERSION`]. Editing a vehicle file, or a
/// solver that computes differently, gives new identities, so a resumed sweep never keeps rows
/// computed with what no longer holds.
pub fn case_identity(s: &Scenario, files: &mut FileDigests) -> Result<String, StudyError> {
    let mut text = format!("numerics {NUMERICS_VERSION}\n{}", s.to_ron());
    if crate::vehicle::is_file(&s.vehicle) {
        text += &format!(
            "\nvehicle {}",
            files.of(Path::new(&s.vehicle), "vehicle file")?
        );
    }
    // Each vehicle of a traffic may be a file of its own.
    for t in s.traffic.iter().flatten() {
        if crate::vehicle::is_file(&t.vehicle) {
            text += &format!(
                "\ntraffic vehicle {}",
                files.of(Path::new(&t.vehicle), "traffic vehicle file")?
            );
        }
    }
    if let Some(p) = &s.hog_csv {
        text += &format!("\nhog_csv {}", files.of(p, "hog_csv")?);
    }
    if let Some(p) = &s.profile_csv {
        text += &format!("\nprofile_csv {}", files.of(p, "profile_csv")?);
    }
    if let crate::crossing::scenario::BridgeModel::Modal { file } = &s.bridge {
        text += &format!("\nbridge {}", files.of(file, "bridge")?);
    }
    Ok(stable_id(&text))
}

/// The first value of `values` that appears twice, as text.
fn repeated<T: PartialEq>(values: &[T], show: impl Fn(&T) -> String) -> Option<String> {
    values
        .iter()
        .enumerate()
        .find(|(i, v)| values[..*i].contains(v))
        .map(|(_, v)| show(v))
}

/// Seed of realization `j` of `class` in a study with seed `seed` (SplitMix64 mixing).
pub fn derive_seed(seed: u64, class: IsoClass, j: usize) -> u64 {
    segment_seed(segment_seed(seed, class as u64 + 0x5EED), j as u64 + 0x1000)
}

/// FNV-1a 64-bit hash as 16 hex digits.
pub fn stable_id(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Parse an axis: `START:STOP:STEP` (both ends included: STOP must be START plus a whole
/// number of steps, to 1e-9 of a step), a comma list, or one value.
pub fn parse_axis(text: &str) -> Result<Vec<f64>, AxisError> {
    let t = text.trim();
    if t.contains(':') {
        let p: Vec<&str> = t.split(':').collect();
        if p.len() != 3 {
            return Err(AxisError::NotARange(text.to_string()));
        }
        let num = |s: &str| {
            s.trim().parse::<f64>().map_err(|_| AxisError::NotANumber {
                word: s.to_string(),
                within: Some(text.to_string()),
            })
        };
        let (a, b, s) = (num(p[0])?, num(p[1])?, num(p[2])?);
        if !(s.is_finite() && s > 0.0 && a.is_finite() && b.is_finite() && b >= a) {
            return Err(AxisError::Backwards(text.to_string()));
        }
        let steps = (b - a) / s;
        if steps > 10_000_000.0 {
            return Err(AxisError::TooLong(text.to_string()));
        }
        // Values as START + i STEP, rounded to 12 significant digits so that 0.1 steps print
        // as written.
        let value = |i: usize| {
            let v = a + i as f64 * s;
            format!("{v:.12e}").parse().unwrap_or(v)
        };
        let n = (steps + 1e-9).floor() as usize;
        if steps - n as f64 > 1e-9 {
            return Err(AxisError::OffStep {
                text: text.to_string(),
                last: value(n),
                next: value(n + 1),
            });
        }
        return Ok((0..=n).map(value).collect());
    }
    t.split(',')
        .map(|s| {
            s.trim().parse::<f64>().map_err(|_| AxisError::NotANumber {
                word: s.to_string(),
                within: None,
            })
        })
        .collect()
}

/// Parse a roughness axis: comma list of `none` and ISO classes A..H
/// ([`crate::bridge::profile::parse_surface`]).
pub fn parse_roughness_axis(text: &str) -> Result<Vec<Option<IsoClass>>, AxisError> {
    text.split(',').map(|s| Ok(parse_surface(s)?)).collect()
}

impl Study {
    /// Parse RON text (missing fields take the defaults).
    pub fn from_ron(text: &str) -> Result<Study, StudyError> {
        crate::ron_input::parse(text).map_err(StudyError::Parse)
    }

    /// Pretty RON text.
    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a study always serializes")
    }

    /// The number of cases of the grid, without building it; refuses a grid of more than
    /// [`MAX_CASES`] and axes that repeat a value (a repeated value would give two cases with
    /// one identity, and a sweep that never completes).
    pub fn count(&self) -> Result<usize, StudyError> {
        if !self.hog_mm.is_empty() && !self.hog_l400.is_empty() {
            return Err(field("hog_l400", "give `hog_mm` or `hog_l400`, not both"));
        }
        if self.base.hog_csv.is_some() && !(self.hog_mm.is_empty() && self.hog_l400.is_empty()) {
            return Err(field(
                if self.hog_mm.is_empty() {
                    "hog_l400"
                } else {
                    "hog_mm"
                },
                "the base scenario's `hog_csv` sets the hog of every case; drop the hog axis \
                 or the table",
            ));
        }
        let stock = self.stock()?;
        if self.realizations == 0 {
            return Err(field("realizations", "must be at least 1"));
        }
        let platoons = self.platoon_axes()?;
        self.torsion_axes()?;
        let several = self.base.traffic.as_ref().is_some_and(|t| t.len() > 1)
            || platoons
                .iter()
                .any(|p| p.or(self.base.platoon).is_some_and(|p| p.vehicles > 1));
        if self.load_sharing && several {
            return Err(field(
                "load_sharing",
                "measures one vehicle's axle groups; the grid runs several (`traffic` or a \
                 platoon): drop the platoon or the measure",
            ));
        }
        let num = |v: &f64| Sig(*v).to_string();
        let checks: [(&'static str, Option<String>); 14] = [
            ("bridge", repeated(&self.bridge, |b| format!("{b:?}"))),
            ("vehicle", repeated(&self.vehicle, |v| format!("`{v}`"))),
            (
                "roughness",
                repeated(&self.roughness, |r| {
                    r.map_or("none".to_string(), |c| format!("{c:?}"))
                }),
            ),
            ("spans", repeated(&self.spans, usize::to_string)),
            ("span_length_m", repeated(&self.span_length_m, num)),
            ("damping_ratio", repeated(&self.damping_ratio, num)),
            (
                "torsional_rigidity_nm2",
                repeated(&self.torsional_rigidity_nm2, num),
            ),
            (
                "polar_inertia_kg_m",
                repeated(&self.polar_inertia_kg_m, num),
            ),
            ("lane_offset_m", repeated(&self.lane_offset_m, num)),
            ("speed_kmh", repeated(&self.speed_kmh, num)),
            ("hog_mm", repeated(&self.hog_mm, num)),
            ("hog_l400", repeated(&self.hog_l400, num)),
            ("platoon", repeated(&self.platoon, usize::to_string)),
            ("gap_m", repeated(&self.gap_m, num)),
        ];
        for (name, dup) in checks {
            if let Some(v) = dup {
                return Err(field(name, format!("the value {v} appears more than once")));
            }
        }
        let len = |n: usize| n.max(1) as u64;
        let real = self.realizations as u64;
        // Realizations count only on rough roads.
        let roads: Option<u64> = if self.roughness.is_empty() {
            Some(if self.base.roughness.is_some() {
                real
            } else {
                1
            })
        } else {
            self.roughness
                .iter()
                .map(|r| if r.is_some() { real } else { 1 })
                .try_fold(0u64, |a, b| a.checked_add(b))
        };
        let n = [
            len(stock.as_ref().map_or(0, Vec::len)),
            len(self.bridge.len()),
            len(self.vehicle.len()),
            len(self.spans.len()),
            len(self.span_length_m.len()),
            len(self.damping_ratio.len()),
            len(self.torsional_rigidity_nm2.len()),
            len(self.polar_inertia_kg_m.len()),
            len(self.lane_offset_m.len()),
            len(self.speed_kmh.len()),
            len(self.hog_mm.len().max(self.hog_l400.len())),
            len(self.platoon.len()),
            len(self.gap_m.len()),
        ]
        .into_iter()
        .try_fold(roads.unwrap_or(u64::MAX), |a, b| a.checked_mul(b))
        .filter(|_| roads.is_some());
        match n {
            Some(n) if n <= MAX_CASES as u64 => Ok(n as usize),
            cases => Err(StudyError::TooManyCases { cases }),
        }
    }

    /// The bridges of the stock file (`None` without one), refused with the axes and base
    /// fields it would silently replace.
    fn stock(&self) -> Result<Option<Vec<StockBridge>>, StudyError> {
        let Some(path) = &self.bridges else {
            return Ok(None);
        };
        let b = &self.base;
        let clashes: [(&'static str, bool); 8] = [
            ("bridge", !self.bridge.is_empty()),
            ("spans", !self.spans.is_empty()),
            ("span_length_m", !self.span_length_m.is_empty()),
            ("damping_ratio", !self.damping_ratio.is_empty()),
            ("base.span_lengths_m", b.span_lengths_m.is_some()),
            ("base.span_properties", b.span_properties.is_some()),
            ("base.damping", b.damping.is_some()),
            ("base.bridge", !b.bridge.is_simple()),
        ];
        if let Some((name, _)) = clashes.iter().find(|c| c.1) {
            return Err(field(
                "bridges",
                format!(
                    "the stock gives every bridge its spans, lengths, properties and \
                     continuity; drop `{name}`"
                ),
            ));
        }
        Ok(Some(read_stock(path)?))
    }

    /// The platoons of the grid: `None` keeps the base scenario's; with a platoon or gap axis,
    /// every `(vehicles, gap)` pair, the other from the base's platoon (a size of 1 needs no
    /// gap).
    fn platoon_axes(&self) -> Result<Vec<Option<Platoon>>, StudyError> {
        if self.platoon.is_empty() && self.gap_m.is_empty() {
            return Ok(vec![None]);
        }
        if self.base.traffic.is_some() {
            return Err(field(
                if self.platoon.is_empty() {
                    "gap_m"
                } else {
                    "platoon"
                },
                "the base scenario's `traffic` lists its vehicles; drop it or the platoon axes",
            ));
        }
        let base = self.base.platoon;
        let sizes = if self.platoon.is_empty() {
            vec![base.map_or(1, |p| p.vehicles)]
        } else {
            self.platoon.clone()
        };
        let gaps: Vec<Option<f64>> = if self.gap_m.is_empty() {
            vec![base.map(|p| p.gap_m)]
        } else {
            self.gap_m.iter().map(|&g| Some(g)).collect()
        };
        let mut out = Vec::with_capacity(sizes.len() * gaps.len());
        for &n in &sizes {
            for &g in &gaps {
                let gap_m = match (n, g) {
                    (_, Some(g)) => g,
                    (1, None) => 0.0,
                    (_, None) => {
                        return Err(field(
                            "gap_m",
                            format!(
                                "a platoon of {n} needs its gap (a `gap_m` axis or the base \
                                 scenario's `platoon`)"
                            ),
                        ));
                    }
                };
                out.push(Some(Platoon { vehicles: n, gap_m }));
            }
        }
        Ok(out)
    }

    /// The deck's torsion data of the grid, `(GJ, I_p)` in that nesting: `None` keeps the
    /// base scenario's; with either axis, the other from its own axis or the base (the two
    /// come together: a span twists with both).
    fn torsion_axes(&self) -> Result<Vec<Option<(f64, f64)>>, StudyError> {
        let (gj, ip) = (&self.torsional_rigidity_nm2, &self.polar_inertia_kg_m);
        if gj.is_empty() && ip.is_empty() {
            return Ok(vec![None]);
        }
        let pick = |axis: &[f64], base: Option<f64>, name: &'static str, other: &str| match (
            axis.is_empty(),
            base,
        ) {
            (false, _) => Ok(axis.to_vec()),
            (true, Some(b)) => Ok(vec![b]),
            (true, None) => Err(field(
                name,
                format!(
                    "the `{other}` axis needs `{name}` too (an axis or the base \
                     scenario's): a span twists with both"
                ),
            )),
        };
        let gjs = pick(
            gj,
            self.base.torsional_rigidity_nm2,
            "torsional_rigidity_nm2",
            "polar_inertia_kg_m",
        )?;
        let ips = pick(
            ip,
            self.base.polar_inertia_kg_m,
            "polar_inertia_kg_m",
            "torsional_rigidity_nm2",
        )?;
        Ok(gjs
            .iter()
            .flat_map(|&g| ips.iter().map(move |&i| Some((g, i))))
            .collect())
    }

    /// Every case of the grid, in grid order, each validated.
    pub fn cases(&self) -> Result<Vec<Case>, StudyError> {
        let count = self.count()?;
        let stock = self.stock()?;
        let bridges: Vec<Option<&StockBridge>> = match &stock {
            Some(s) => s.iter().map(Some).collect(),
            None => vec![None],
        };
        let mut files = FileDigests::default();
        fn axis<T: Clone>(v: &[T], base: T) -> Vec<T> {
            if v.is_empty() { vec![base] } else { v.to_vec() }
        }
        let b = &self.base;
        let vehicles = axis(&self.vehicle, b.vehicle.clone());
        let roughs = axis(&self.roughness, b.roughness);
        let spans: Vec<Option<usize>> = if self.spans.is_empty() {
            vec![None]
        } else {
            self.spans.iter().map(|&n| Some(n)).collect()
        };
        let lengths: Vec<Option<f64>> = if self.span_length_m.is_empty() {
            vec![None]
        } else {
            self.span_length_m.iter().map(|&l| Some(l)).collect()
        };
        let dampings: Vec<Option<f64>> = if self.damping_ratio.is_empty() {
            vec![None]
        } else {
            self.damping_ratio.iter().map(|&z| Some(z)).collect()
        };
        let models = axis(&self.bridge, b.bridge.clone());
        let torsions = self.torsion_axes()?;
        let lanes = axis(&self.lane_offset_m, b.lane_offset_m);
        let speeds = axis(&self.speed_kmh, b.speed_kmh);
        // Hog: `Some(Ok(mm))`, `Some(Err(fraction of L/400))`, or the base (`None`).
        let hogs: Vec<Option<Result<f64, f64>>> = if !self.hog_mm.is_empty() {
            self.hog_mm.iter().map(|&h| Some(Ok(h))).collect()
        } else if !self.hog_l400.is_empty() {
            self.hog_l400.iter().map(|&f| Some(Err(f))).collect()
        } else {
            vec![None]
        };
        let platoons = self.platoon_axes()?;
        // The axes inside the bridge, vehicle and road, each value a change to the scenario,
        // in grid order (outermost first); hog and realization are innermost below.
        type Edit<'a> = Box<dyn Fn(&mut Scenario) + 'a>;
        // One axis: each value set on the scenario by `set` (an axis the study leaves out has
        // the one value `None`, which changes nothing).
        fn edits<'a, T: Copy + 'a>(
            values: &[Option<T>],
            set: impl Fn(&mut Scenario, T) + Copy + 'a,
        ) -> Vec<Edit<'a>> {
            (values.iter())
                .map(|&x| -> Edit<'a> {
                    Box::new(move |s: &mut Scenario| {
                        if let Some(x) = x {
                            set(s, x);
                        }
                    })
                })
                .collect()
        }
        let every = |v: &[f64]| v.iter().map(|&x| Some(x)).collect::<Vec<_>>();
        let inner: Vec<Vec<Edit<'_>>> = vec![
            edits(&spans, |s, n| {
                s.spans = n;
                s.span_lengths_m = None;
            }),
            edits(&lengths, |s, l| {
                s.span_length_m = l;
                s.span_lengths_m = None;
            }),
            edits(&dampings, |s, z| {
                s.damping_ratio = z;
                s.damping = None;
            }),
            edits(&torsions, |s, (gj, ip)| {
                s.torsional_rigidity_nm2 = Some(gj);
                s.polar_inertia_kg_m = Some(ip);
            }),
            edits(&every(&lanes), |s, y| s.lane_offset_m = y),
            edits(&every(&speeds), |s, v| s.speed_kmh = v),
            edits(&platoons, |s, p| s.platoon = Some(p)),
        ];
        // Every combination of the inner axes, the last fastest.
        let combos: usize = inner.iter().map(Vec::len).product();
        let mut out = Vec::with_capacity(count);
        for &bridge in &bridges {
            for model in &models {
                for v in &vehicles {
                    for &r in &roughs {
                        let nreal = if r.is_some() { self.realizations } else { 1 };
                        for combo in 0..combos {
                            let mut cell = bridge.map_or_else(|| b.clone(), |x| x.apply(b));
                            if bridge.is_none() {
                                cell.bridge = model.clone();
                            }
                            cell.vehicle = v.clone();
                            cell.roughness = r;
                            let mut rest = combo;
                            let mut picks = vec![0; inner.len()];
                            for (i, a) in inner.iter().enumerate().rev() {
                                picks[i] = rest % a.len();
                                rest /= a.len();
                            }
                            for (a, &i) in inner.iter().zip(&picks) {
                                a[i](&mut cell);
                            }
                            for &h in &hogs {
                                for j in 0..nreal {
                                    let mut s = cell.clone();
                                    match h {
                                        Some(Ok(mm)) => s.hog_mm = Some(mm),
                                        Some(Err(f)) => {
                                            s.hog_mm = Some(f * s.lengths()[0] / 400.0 * 1000.0)
                                        }
                                        None => {}
                                    }
                                    if let Some(c) = r {
                                        s.seed = derive_seed(self.seed, c, j);
                                    }
                                    let index = out.len();
                                    s.validate()
                                        .map_err(|source| StudyError::Case { index, source })?;
                                    let mut id = case_identity(&s, &mut files)?;
                                    if let Some(x) = bridge {
                                        id = stable_id(&format!("{id} bridge {}", x.id));
                                    }
                                    out.push(Case {
                                        index,
                                        realization: j,
                                        scenario: s,
                                        bridge_id: bridge.map(|x| x.id.clone()),
                                        id,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
        Ok(out)
    }
}

/// Split cases (in grid order) into groups of consecutive cases sharing
/// [`crate::study::batch::group_key`]: index ranges into `cases`.
pub fn groups(cases: &[Case]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut key = None;
    for (i, c) in cases.iter().enumerate() {
        let k = crate::study::batch::group_key(&c.scenario);
        if key.as_ref() != Some(&k) {
            if i > start {
                out.push(start..i);
            }
            start = i;
            key = Some(k);
        }
    }
    if cases.len() > start {
        out.push(start..cases.len());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse() {
        assert_eq!(parse_axis("20:30:5").unwrap(), vec![20.0, 25.0, 30.0]);
        assert_eq!(parse_axis("0:0.3:0.1").unwrap(), vec![0.0, 0.1, 0.2, 0.3]);
        assert_eq!(parse_axis("1,2.5").unwrap(), vec![1.0, 2.5]);
        assert_eq!(parse_axis("7").unwrap(), vec![7.0]);
        assert!(parse_axis("3:1:1").is_err());
        assert_eq!(parse_axis("1:2"), Err(AxisError::NotARange("1:2".into())));
        assert_eq!(
            parse_axis("1,x").unwrap_err().to_string(),
            "`x` is not a number"
        );
        assert_eq!(
            parse_axis("1:x:1").unwrap_err().to_string(),
            "`x` in `1:x:1` is not a number"
        );
        // Both ends are included, so a STOP off the steps is refused rather than cut short
        // (60:70:3 gave 60, 63, 66, 69 without a word); a STOP reached within round-off is not.
        assert_eq!(
            parse_axis("60:70:3").unwrap_err().to_string(),
            "`60:70:3`: STOP is not START plus a whole number of steps (the last value would be \
             69); give a STOP on the steps (69 or 72) or another STEP"
        );
        assert_eq!(parse_axis("20:140:0.01").unwrap().len(), 12_001);
        assert_eq!(parse_axis("0:1:0.1").unwrap().last(), Some(&1.0));
        assert!(matches!(
            parse_roughness_axis("B,Q"),
            Err(AxisError::Surface(_))
        ));
        assert_eq!(
            parse_roughness_axis("none,B").unwrap(),
            vec![None, Some(IsoClass::B)]
        );
    }

    #[test]
    fn grid_order_ids_and_seeds() {
        let s = Study {
            speed_kmh: vec![60.0, 80.0],
            hog_mm: vec![0.0, 10.0],
            roughness: vec![None, Some(IsoClass::B)],
            realizations: 2,
            base: Scenario {
                spans: 1,
                ..Scenario::default()
            },
            ..Study::default()
        };
        let c = s.cases().unwrap();
        assert_eq!(c.len(), 2 * 2 + 2 * 2 * 2);
        // Seeds do not depend on speed or hog; ids are unique.
        assert_eq!(c[4].scenario.seed, c[6].scenario.seed);
        assert_ne!(c[4].scenario.seed, c[5].scenario.seed);
        let mut ids: Vec<_> = c.iter().map(|c| c.id.clone()).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), c.len());
        assert_eq!(groups(&c).len(), 2 + 2);
        assert_eq!(Study::from_ron(&s.to_ron()).unwrap(), s);
    }

    /// The count is the product of the axes (realizations only on rough roads), computed
    /// without building the grid: a study of 10^12 cases is refused at once instead of
    /// aborting on allocation; a repeated value is refused instead of giving two cases one
    /// identity.
    #[test]
    fn count_caps_the_grid_and_refuses_repeated_values() {
        let s = Study {
            speed_kmh: vec![60.0, 80.0, 100.0],
            hog_mm: vec![-10.0, 0.0],
            roughness: vec![None, Some(IsoClass::B)],
            realizations: 4,
            ..Study::default()
        };
        // (1 smooth + 4 rough) x 3 speeds x 2 hogs.
        assert_eq!(s.count().unwrap(), 30);
        assert_eq!(s.cases().unwrap().len(), 30);
        let huge = Study {
            realizations: 1_000_000_000_000,
            ..s.clone()
        };
        let e = huge.cases().unwrap_err();
        assert!(matches!(e, StudyError::TooManyCases { .. }), "{e}");
        assert!(e.to_string().contains("split it"), "{e}");
        let twice = Study {
            speed_kmh: vec![80.0, 80.0],
            ..Study::default()
        };
        let e = twice.count().unwrap_err().to_string();
        assert_eq!(
            e,
            "study field `speed_kmh`: the value 80 appears more than once"
        );
    }

    /// The identity of a case follows the content of its vehicle file, not its path.
    #[test]
    fn identity_hashes_file_content() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("v.ron");
        let s = Scenario {
            vehicle: p.display().to_string(),
            ..Scenario::default()
        };
        std::fs::write(&p, "one").unwrap();
        let a = case_identity(&s, &mut FileDigests::default()).unwrap();
        std::fs::write(&p, "two").unwrap();
        let b = case_identity(&s, &mut FileDigests::default()).unwrap();
        assert_ne!(a, b);
        std::fs::write(&p, "one").unwrap();
        assert_eq!(case_identity(&s, &mut FileDigests::default()).unwrap(), a);
    }
}
