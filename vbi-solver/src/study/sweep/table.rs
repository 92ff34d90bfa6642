//! The sweep file format: one header line, then one row per case and span with every input in
//! its own column, the results, the error of a failed case, and the study the row belongs to.
//! Numbers print in Rust's shortest round-trip form, so a value read back is bit-identical.

use std::fmt::Write as _;
use std::path::Path;

use super::SweepError;
use crate::bridge::profile::RoughnessTracks;
use crate::crossing::load_sharing::GroupSharing;
use crate::crossing::response::{SpanResult, TyreForces};
use crate::crossing::scenario::BridgeModel;
use crate::crossing::torsion::SpanTorsion;
use crate::study::Case;

/// Columns of a sweep file.
pub const HEADER: &str = "case,case_id,bridge_id,vehicle,static_loads,bridge,bridge_file,spans,span_length_m,mass_per_length_kg_m,flexural_rigidity_nm2,modes,damping_ratio,speed_kmh,hog_mm,hog_csv,roughness,roughness_joints,realization,seed,profile_csv,approach_m,departure_m,dt_s,static_method,span,daf,daf_deflection,max_total_moment_nm,max_static_moment_nm,max_total_deflection_m,max_static_deflection_m,max_abs_acceleration_ms2,error,study_id,study_cases,platoon,gap_m,lane_offset_m,torsional_rigidity_nm2,polar_inertia_kg_m,roughness_tracks,max_abs_twist_rad,max_static_abs_twist_rad,max_left_edge_moment_nm,left_edge_daf,max_right_edge_moment_nm,right_edge_daf,lsc_max,peak_dlsc_max,load_sharing,min_tyre_force_ratio,lift_off,step_daf_change";

/// The header before the bridge columns (`bridge_id`, `bridge`, `bridge_file`) and per-span
/// properties: recognized only to say why such a file is refused.
const HEADER_BEFORE_BRIDGES: &str = "case,case_id,vehicle,static_loads,spans,span_length_m,mass_per_length_kg_m,flexural_rigidity_nm2,modes,damping_ratio,speed_kmh,hog_mm,hog_csv,roughness,roughness_joints,realization,seed,profile_csv,approach_m,departure_m,dt_s,static_method,span,daf,daf_deflection,max_total_moment_nm,max_static_moment_nm,max_total_deflection_m,max_static_deflection_m,max_abs_acceleration_ms2,error,study_id,study_cases";

/// The header before the traffic columns (`platoon`, `gap_m`): recognized only to say why
/// such a file is refused.
const HEADER_BEFORE_TRAFFIC: &str = "case,case_id,bridge_id,vehicle,static_loads,bridge,bridge_file,spans,span_length_m,mass_per_length_kg_m,flexural_rigidity_nm2,modes,damping_ratio,speed_kmh,hog_mm,hog_csv,roughness,roughness_joints,realization,seed,profile_csv,approach_m,departure_m,dt_s,static_method,span,daf,daf_deflection,max_total_moment_nm,max_static_moment_nm,max_total_deflection_m,max_static_deflection_m,max_abs_acceleration_ms2,error,study_id,study_cases";

/// The header before the deck columns (lane offset, torsion, wheel tracks) and the load
/// sharing: recognized only to say why such a file is refused.
const HEADER_BEFORE_DECK: &str = "case,case_id,bridge_id,vehicle,static_loads,bridge,bridge_file,spans,span_length_m,mass_per_length_kg_m,flexural_rigidity_nm2,modes,damping_ratio,speed_kmh,hog_mm,hog_csv,roughness,roughness_joints,realization,seed,profile_csv,approach_m,departure_m,dt_s,static_method,span,daf,daf_deflection,max_total_moment_nm,max_static_moment_nm,max_total_deflection_m,max_static_deflection_m,max_abs_acceleration_ms2,error,study_id,study_cases,platoon,gap_m";

/// The header before the tyre-force and step-check columns (`min_tyre_force_ratio`,
/// `lift_off`, `step_daf_change`): recognized only to say why such a file is refused.
const HEADER_BEFORE_CONTACT: &str = "case,case_id,bridge_id,vehicle,static_loads,bridge,bridge_file,spans,span_length_m,mass_per_length_kg_m,flexural_rigidity_nm2,modes,damping_ratio,speed_kmh,hog_mm,hog_csv,roughness,roughness_joints,realization,seed,profile_csv,approach_m,departure_m,dt_s,static_method,span,daf,daf_deflection,max_total_moment_nm,max_static_moment_nm,max_total_deflection_m,max_static_deflection_m,max_abs_acceleration_ms2,error,study_id,study_cases,platoon,gap_m,lane_offset_m,torsional_rigidity_nm2,polar_inertia_kg_m,roughness_tracks,max_abs_twist_rad,max_static_abs_twist_rad,max_left_edge_moment_nm,left_edge_daf,max_right_edge_moment_nm,right_edge_daf,lsc_max,peak_dlsc_max,load_sharing";

/// Why a file whose first line is `head` (not [`HEADER`]) is not a sweep file of this version.
pub(super) fn header_mismatch(head: &str) -> String {
    if head.trim_end() == HEADER_BEFORE_CONTACT {
        "is a sweep file of an older vbi, without the tyre-force and step-check columns \
         (min_tyre_force_ratio, lift_off, step_daf_change): its rows cannot say whether a tyre \
         lifted off the road. Run the study again into a new file"
            .into()
    } else if head.trim_end() == HEADER_BEFORE_BRIDGES {
        "is a sweep file of an older vbi, without the bridge columns (bridge_id, bridge, \
         bridge_file; mass, rigidity and damping of each span's own): its rows cannot say \
         what bridge they are. Run the study again into a new file"
            .into()
    } else if head.trim_end() == HEADER_BEFORE_DECK {
        "is a sweep file of an older vbi, without the deck, torsion and load-sharing columns \
         (lane_offset_m, torsional_rigidity_nm2, polar_inertia_kg_m, roughness_tracks, \
         max_abs_twist_rad, ..., lsc_max, peak_dlsc_max, load_sharing). Run the study again \
         into a new file"
            .into()
    } else if head.trim_end() == HEADER_BEFORE_TRAFFIC {
        "is a sweep file of an older vbi, without the traffic columns (platoon, gap_m). Run \
         the study again into a new file"
            .into()
    } else {
        "is not a sweep file of this version (its header differs)".into()
    }
}

/// Number of columns of [`HEADER`].
pub const COLUMNS: usize = 54;
/// Column of the case index.
pub(super) const CASE: usize = 0;
/// Column of the case identity.
pub(super) const CASE_ID: usize = 1;
/// Column of the number of spans.
pub(super) const SPANS: usize = 7;
/// Column of the time step.
pub(super) const DT: usize = 23;
/// Column of the span index.
pub(super) const SPAN: usize = 25;
/// The result columns.
pub(super) const RESULTS: std::ops::Range<usize> = 26..33;
/// Column of the error of a failed case (empty when it ran).
pub(super) const ERROR: usize = 33;
/// Column of the study identity.
pub(super) const STUDY_ID: usize = 34;
/// Column of the number of cases of the study.
pub(super) const STUDY_CASES: usize = 35;
/// The traffic columns, appended after the study's: the platoon's vehicle count and gap
/// (empty without a platoon).
pub(super) const TRAFFIC: std::ops::Range<usize> = 36..38;
/// The deck columns, after the traffic's: lane offset, torsion data (empty where the spans
/// do not twist) and how the wheel tracks' roughness relates (empty on a smooth road).
pub(super) const DECK: std::ops::Range<usize> = 38..42;
/// The torsional result columns of the span: its largest midspan twist and static twist, and
/// its edge girders' largest moments and DAF (empty where the scenario has no torsion data
/// or girders, [`has_deck_results`]).
pub(super) const TORSION: std::ops::Range<usize> = 42..48;
/// The load-sharing result columns (empty unless the study asks for them, and for a vehicle
/// without axle groups).
pub(super) const SHARING: std::ops::Range<usize> = 48..51;
/// The tyre-force columns, last: the least tyre force over its static load of any tyre over
/// the crossing, and the tyres that lifted off (empty when none did; always empty with
/// separating tyres, which leave the road instead). Empty for a failed case.
pub(super) const CONTACT: std::ops::Range<usize> = TYRE_RATIO..LIFT_OFF + 1;
/// Column of the least tyre force over its static load ([`CONTACT`]).
pub(super) const TYRE_RATIO: usize = 51;
/// Column of the tyres that lifted off ([`CONTACT`]).
pub(super) const LIFT_OFF: usize = 52;
/// The step-check column, last: the largest change of a span's DAF between the case's step
/// and twice it (empty unless the study checks the step, and for a failed case).
pub(super) const STEP: usize = 53;

/// Whether a case's rows carry the torsional results: simple spans with torsion data or the
/// deck's girders (such cases run directly, the one way that computes them).
pub fn has_deck_results(s: &crate::crossing::scenario::Scenario) -> bool {
    s.bridge.is_simple() && (s.torsional_rigidity_nm2.is_some() || s.deck_girders.is_some())
}

/// The torsional result columns ([`TORSION`]) of one span (`None`: empty).
pub(super) fn torsion_columns(t: Option<&SpanTorsion>) -> [String; 6] {
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| x.to_string());
    match t {
        None => Default::default(),
        Some(t) => {
            let edge = |e: &Option<crate::crossing::torsion::EdgeMoment>| {
                e.as_ref().map_or([String::new(), String::new()], |e| {
                    [e.max_total_moment_nm.to_string(), e.daf.to_string()]
                })
            };
            let ([ml, dl], [mr, dr]) = (edge(&t.left_edge), edge(&t.right_edge));
            [
                opt(t.max_abs_twist_rad),
                opt(t.max_static_abs_twist_rad),
                ml,
                dl,
                mr,
                dr,
            ]
        }
    }
}

/// The study a row belongs to: its identity (a hash of every case identity in grid order) and
/// its number of cases, so that `merge` can tell shards of one study and name missing cases.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StudyMark {
    /// 16 hex digits.
    pub id: String,
    /// Cases of the whole study (every shard).
    pub cases: usize,
}

/// Text safe in one CSV field: no separators or line ends.
pub(super) fn field_text(s: &str) -> String {
    s.replace(',', ";").replace(['\n', '\r'], " ")
}

/// The input columns of `case` for span `k` (1-based), `case` to `span`, with time step `dt`
/// (empty when unknown, as for a failed case).
pub(super) fn inputs(case: &Case, k: usize, dt: Option<f64>) -> Vec<String> {
    let s = &case.scenario;
    let lengths = s.lengths();
    let length = lengths[k - 1];
    // The span's own properties (`span_properties` where given), so that a row says what the
    // span was, not what the base scenario's single values were.
    let own = s
        .span_properties
        .as_ref()
        .and_then(|p| p.get(k - 1))
        .copied();
    let (mass, rigidity) = own.map_or((s.mass_per_length_kg_m, s.flexural_rigidity_nm2), |p| {
        (p.0, p.1)
    });
    let (bridge, bridge_file) = match &s.bridge {
        BridgeModel::Simple => ("Simple", String::new()),
        BridgeModel::Continuous => ("Continuous", String::new()),
        BridgeModel::Modal { file } => ("Modal", field_text(&file.display().to_string())),
    };
    let path = |p: &Option<std::path::PathBuf>| {
        p.as_ref()
            .map_or(String::new(), |p| field_text(&p.display().to_string()))
    };
    vec![
        case.index.to_string(),
        case.id.clone(),
        case.bridge_id.as_deref().map_or(String::new(), field_text),
        field_text(&s.vehicle),
        // What ran: the sweep resolves every case's static loads before it runs them.
        s.static_loads.map_or(String::new(), |l| format!("{l:?}")),
        bridge.to_string(),
        bridge_file,
        lengths.len().to_string(),
        length.to_string(),
        mass.to_string(),
        rigidity.to_string(),
        s.modes.to_string(),
        // A full damping model (per mode, Rayleigh) is not one ratio: left empty.
        match own {
            Some(p) => p.2.to_string(),
            None if s.damping.is_some() => String::new(),
            None => s.damping_ratio.to_string(),
        },
        s.speed_kmh.to_string(),
        // A hog table is not one height: `hog_mm` is empty and `hog_csv` names the table.
        if s.hog_csv.is_some() {
            String::new()
        } else {
            s.hog_mm.unwrap_or(length / 400.0 * 1000.0).to_string()
        },
        path(&s.hog_csv),
        s.roughness.map_or("none".to_string(), |c| format!("{c:?}")),
        // How the road meets the supports; empty on a smooth road, where it means nothing.
        s.roughness
            .map_or(String::new(), |_| format!("{:?}", s.roughness_joints)),
        case.realization.to_string(),
        (if s.roughness.is_some() { s.seed } else { 0 }).to_string(),
        path(&s.profile_csv),
        s.approach_m.to_string(),
        s.departure_m.to_string(),
        dt.map_or(String::new(), |d| d.to_string()),
        format!("{:?}", s.static_method),
        k.to_string(),
    ]
}

/// The traffic columns of `case` ([`TRAFFIC`]).
pub(super) fn traffic_inputs(case: &Case) -> [String; 2] {
    match case.scenario.platoon {
        Some(p) => [p.vehicles.to_string(), p.gap_m.to_string()],
        None => [String::new(), String::new()],
    }
}

/// The deck columns of `case` ([`DECK`]).
pub(super) fn deck_inputs(case: &Case) -> [String; 4] {
    let s = &case.scenario;
    let opt = |v: Option<f64>| v.map_or(String::new(), |x| x.to_string());
    [
        s.lane_offset_m.to_string(),
        opt(s.torsional_rigidity_nm2),
        opt(s.polar_inertia_kg_m),
        s.roughness
            .map_or(String::new(), |_| match s.roughness_tracks {
                RoughnessTracks::Same => "Same".to_string(),
                RoughnessTracks::Independent => "Independent".to_string(),
                RoughnessTracks::Correlated { coherence } => format!("Correlated({coherence})"),
            }),
    ]
}

/// The load-sharing columns ([`SHARING`]) of a case's groups: the largest `LSC_i` and peak
/// `DLSC_i` of any axle of any group, and every group as `NAME LSC PEAK_DLSC` (the group's
/// largest of each), `;` between groups. Empty without a measure or without groups.
pub(super) fn sharing_columns(sharing: Option<&[GroupSharing]>) -> [String; 3] {
    match sharing {
        Some(groups) if !groups.is_empty() => {
            let max = |f: fn(&GroupSharing) -> f64| {
                groups.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
            };
            [
                max(GroupSharing::max_lsc).to_string(),
                max(GroupSharing::max_peak_dlsc).to_string(),
                groups
                    .iter()
                    .map(|g| {
                        format!(
                            "{} {} {}",
                            field_text(&g.name).replace(' ', "_"),
                            g.max_lsc(),
                            g.max_peak_dlsc()
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(";"),
            ]
        }
        _ => [String::new(), String::new(), String::new()],
    }
}

/// The tyre-force columns ([`CONTACT`]) of a case's crossing: the least `min_force_n /
/// static_load_n` of its loaded tyres, and the tyres that lifted off as `axle` (`N:axle` for
/// vehicle `N` of a traffic), `;` between them.
pub(super) fn contact_columns(tyres: &[TyreForces]) -> [String; 2] {
    let ratio = (tyres.iter())
        .filter(|t| t.static_load_n > 0.0)
        .map(|t| t.min_force_n / t.static_load_n)
        .reduce(f64::min);
    let lifted: Vec<String> = (tyres.iter().filter(|t| t.lift_off))
        .map(|t| {
            let axle = field_text(&t.axle).replace([' ', ';'], "_");
            t.vehicle_index
                .map_or(axle.clone(), |v| format!("{v}:{axle}"))
        })
        .collect();
    [
        ratio.map_or(String::new(), |r| r.to_string()),
        lifted.join(";"),
    ]
}

/// Format one case's rows: its spans' results, their torsional results (where the case
/// [`has_deck_results`]; `torsion` per span), the load sharing of its vehicle's groups
/// when measured, its tyre forces (whether a tyre lifted off: `min_tyre_force_ratio`,
/// `lift_off`) and its step check when made (`step_daf_change`).
pub fn rows(case: &Case, study: &StudyMark, dt: f64, got: &CaseOutcome<'_>) -> String {
    let mut out = String::new();
    let sharing = sharing_columns(got.sharing).join(",");
    let contact = contact_columns(got.tyres).join(",");
    let step = got.step_change.map_or(String::new(), |x| x.to_string());
    let deck = has_deck_results(&case.scenario);
    for r in got.spans {
        let t = (got.torsion.iter())
            .find(|t| t.index == r.index)
            .filter(|_| deck);
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},,{},{},{},{},{},{sharing},{contact},{step}",
            inputs(case, r.index, Some(dt)).join(","),
            r.daf,
            r.daf_deflection,
            r.max_total_moment_nm,
            r.max_static_moment_nm,
            r.max_total_deflection_m,
            r.max_static_deflection_m,
            r.max_abs_acceleration,
            study.id,
            study.cases,
            traffic_inputs(case).join(","),
            deck_inputs(case).join(","),
            torsion_columns(t).join(","),
        );
    }
    out
}

/// What a case's crossing gave, for its [`rows`].
#[derive(Clone, Copy, Debug)]
pub struct CaseOutcome<'a> {
    /// Its spans' results.
    pub spans: &'a [SpanResult],
    /// Its spans' torsional results (written where the case [`has_deck_results`]).
    pub torsion: &'a [SpanTorsion],
    /// The load sharing of its vehicle's groups, when measured.
    pub sharing: Option<&'a [GroupSharing]>,
    /// Its tyres' least and largest forces.
    pub tyres: &'a [TyreForces],
    /// Its step check, when made: the largest change of a span's DAF between its step and
    /// twice it.
    pub step_change: Option<f64>,
}

/// The rows of a case that failed: one per span, results empty, the reason in `error`.
pub fn failed_rows(case: &Case, study: &StudyMark, reason: &str) -> String {
    let mut out = String::new();
    for k in 1..=case.scenario.lengths().len() {
        let _ = writeln!(
            out,
            "{}{},{},{},{},{},{}{}",
            inputs(case, k, None).join(","),
            ",".repeat(RESULTS.len()),
            field_text(reason),
            study.id,
            study.cases,
            traffic_inputs(case).join(","),
            deck_inputs(case).join(","),
            ",".repeat(TORSION.len() + SHARING.len() + CONTACT.len() + 1),
        );
    }
    out
}

/// A parsed sweep file (or summary): header and rows (each row's text without newline).
#[derive(Clone, Debug, Default)]
pub struct SweepTable {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows as field lists.
    pub rows: Vec<Vec<String>>,
}

impl SweepTable {
    /// Index of column `name`.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Parse sweep (or summary) CSV text; an incomplete last line is dropped.
    pub fn parse(text: &str) -> SweepTable {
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
        SweepTable { columns, rows }
    }

    /// Read a sweep (or summary) CSV (a bounded read, [`super::MAX_SWEEP_FILE_BYTES`]).
    pub fn read(path: &Path) -> Result<SweepTable, SweepError> {
        let text = crate::files::read_text(path, "sweep file", super::MAX_SWEEP_FILE_BYTES)?;
        Ok(SweepTable::parse(&text))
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

/// Sort the rows of sweep text by case index then span index.
pub(super) fn sorted(text: &str) -> String {
    let mut lines = text.split_inclusive('\n');
    let head = lines.next().unwrap_or("").to_string();
    let key = |l: &str, c: usize| {
        l.split(',')
            .nth(c)
            .and_then(|x| x.parse().ok())
            .unwrap_or(usize::MAX)
    };
    let mut rows: Vec<(usize, usize, &str)> = lines
        .filter(|l| l.ends_with('\n'))
        .map(|l| (key(l, CASE), key(l, SPAN), l))
        .collect();
    rows.sort_by_key(|r| (r.0, r.1));
    let mut out = head;
    for r in rows {
        out.push_str(r.2);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crossing::scenario::Scenario;

    fn case(s: Scenario) -> Case {
        Case {
            index: 0,
            realization: 0,
            scenario: s,
            bridge_id: None,
            id: "id".into(),
        }
    }

    /// The column `name` of span `k`'s input fields.
    fn column(c: &Case, k: usize, name: &str) -> String {
        let at = HEADER.split(',').position(|h| h == name).unwrap();
        inputs(c, k, None)[at].clone()
    }

    /// A continuous girder with its own properties per span must not read like simple spans
    /// with the base values: each row names the bridge model and gives its span's mass,
    /// rigidity and damping as the scenario defines them (the values are the inputs, printed
    /// in round-trip form, so equality is exact).
    #[test]
    fn rows_say_what_bridge_they_are() {
        let simple = Scenario {
            spans: 2,
            span_length_m: 20.0,
            ..Scenario::default()
        };
        let girder = Scenario {
            bridge: BridgeModel::Continuous,
            span_properties: Some(vec![(15000.0, 4.0e10, 0.02), (18000.0, 5.5e10, 0.03)]),
            ..simple.clone()
        };
        let (a, b) = (case(simple.clone()), case(girder));
        for k in 1..=2 {
            assert_ne!(inputs(&a, k, None), inputs(&b, k, None), "span {k}");
        }
        assert_eq!(column(&a, 1, "bridge"), "Simple");
        assert_eq!(column(&b, 1, "bridge"), "Continuous");
        assert_eq!(column(&b, 2, "mass_per_length_kg_m"), "18000");
        assert_eq!(column(&b, 2, "flexural_rigidity_nm2"), "55000000000");
        assert_eq!(column(&b, 2, "damping_ratio"), "0.03");
        assert_eq!(column(&b, 1, "damping_ratio"), "0.02");
        assert_eq!(
            column(&a, 1, "mass_per_length_kg_m"),
            simple.mass_per_length_kg_m.to_string()
        );
        let modal = case(Scenario {
            bridge: BridgeModel::Modal {
                file: "modes.csv".into(),
            },
            ..simple
        });
        assert_eq!(
            (
                column(&modal, 1, "bridge"),
                column(&modal, 1, "bridge_file")
            ),
            ("Modal".to_string(), "modes.csv".to_string())
        );
        assert_eq!(column(&a, 1, "bridge_file"), "");
        assert_eq!(column(&a, 1, "bridge_id"), "");
    }

    /// A file of the previous version is refused with the reason, not just "header differs".
    #[test]
    fn older_files_are_refused_by_name() {
        assert!(header_mismatch(HEADER_BEFORE_BRIDGES).contains("older vbi"));
        assert!(header_mismatch(HEADER_BEFORE_CONTACT).contains("whether a tyre lifted off"));
        assert!(
            header_mismatch(HEADER_BEFORE_DECK).contains("deck, torsion and load-sharing columns")
        );
        assert!(header_mismatch("x,y").contains("header differs"));
    }

    #[test]
    fn column_constants_name_the_header() {
        let h: Vec<&str> = HEADER.split(',').collect();
        assert_eq!(h.len(), COLUMNS);
        assert_eq!(
            (h[CASE], h[CASE_ID], h[SPANS], h[DT], h[SPAN]),
            ("case", "case_id", "spans", "dt_s", "span")
        );
        assert_eq!(h[RESULTS.start], "daf");
        assert_eq!(h[RESULTS.end - 1], "max_abs_acceleration_ms2");
        assert_eq!(
            (h[ERROR], h[STUDY_ID], h[STUDY_CASES]),
            ("error", "study_id", "study_cases")
        );
        assert_eq!(&h[TRAFFIC], ["platoon", "gap_m"]);
        assert_eq!(
            &h[DECK],
            [
                "lane_offset_m",
                "torsional_rigidity_nm2",
                "polar_inertia_kg_m",
                "roughness_tracks"
            ]
        );
        assert_eq!(
            &h[TORSION],
            [
                "max_abs_twist_rad",
                "max_static_abs_twist_rad",
                "max_left_edge_moment_nm",
                "left_edge_daf",
                "max_right_edge_moment_nm",
                "right_edge_daf"
            ]
        );
        assert_eq!(&h[SHARING], ["lsc_max", "peak_dlsc_max", "load_sharing"]);
        assert_eq!(&h[CONTACT], ["min_tyre_force_ratio", "lift_off"]);
        assert_eq!(
            (h[TYRE_RATIO], h[LIFT_OFF]),
            ("min_tyre_force_ratio", "lift_off")
        );
        assert_eq!((h[STEP], STEP), ("step_daf_change", CONTACT.end));
        assert_eq!(STEP + 1, COLUMNS);
    }
}
