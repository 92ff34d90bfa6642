//! The Monte Carlo summary of a sweep over roughness realizations.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::table::SweepTable;
use crate::crossing::scenario::STEP_CHECK_TOLERANCE;
use crate::files::{self, FileError};

/// Input columns that identify a Monte Carlo cell (all inputs but realization and seed).
const CELL_COLUMNS: [&str; 28] = [
    "bridge_id",
    "vehicle",
    "static_loads",
    "bridge",
    "bridge_file",
    "spans",
    "span_length_m",
    "mass_per_length_kg_m",
    "flexural_rigidity_nm2",
    "modes",
    "damping_ratio",
    "speed_kmh",
    "hog_mm",
    "hog_csv",
    "roughness",
    "roughness_joints",
    "approach_m",
    "departure_m",
    "profile_csv",
    "dt_s",
    "static_method",
    "span",
    "platoon",
    "gap_m",
    "lane_offset_m",
    "torsional_rigidity_nm2",
    "polar_inertia_kg_m",
    "roughness_tracks",
];

/// Path of the Monte Carlo summary next to a sweep file: `X.csv` -> `X.summary.csv`.
pub fn summary_path(out: &Path) -> PathBuf {
    out.with_extension("summary.csv")
}

/// Remove the summary beside sweep file `out` if there is one, before a sweep or a merge
/// changes the file's rows: the summary describes the rows as they were, and is written again
/// only once the new ones are whole (a study of one realization, an interrupted run or an
/// incomplete merge writes none), so a summary never outlives the rows it condenses.
pub(super) fn remove_summary(out: &Path) -> Result<(), FileError> {
    let path = summary_path(out);
    let target = files::output_target(&path)?;
    let err = |source| FileError::Write {
        path: path.clone(),
        source,
    };
    match std::fs::remove_file(&target) {
        Ok(()) => files::sync_parent_dir(&target).map_err(err),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(err(e)),
    }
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
/// the moment DAF, the mean deflection DAF, how many of the realizations had a tyre lift off
/// (`lift_off_realizations`: where it is not 0, the statistics include DAFs of a model that
/// held a tyre to the road), and how many failed their step check
/// (`step_failed_realizations`: DAFs not converged in the step).
pub fn summary(t: &SweepTable) -> String {
    let cols: Vec<usize> = CELL_COLUMNS.iter().filter_map(|c| t.col(c)).collect();
    let (cd, cy, cl) = (t.col("daf"), t.col("daf_deflection"), t.col("lift_off"));
    let cs = t.col("step_daf_change");
    // Per cell: its first case index, DAFs, deflection DAFs, realizations that lifted off and
    // that failed the step check.
    type Cell = (usize, Vec<f64>, Vec<f64>, usize, usize);
    let mut cells: BTreeMap<Vec<String>, Cell> = BTreeMap::new();
    let ci = t.col("case");
    for r in &t.rows {
        let key: Vec<String> = cols.iter().map(|&c| r[c].clone()).collect();
        let e = cells
            .entry(key)
            .or_insert((usize::MAX, Vec::new(), Vec::new(), 0, 0));
        let idx = ci.and_then(|c| r[c].parse().ok()).unwrap_or(usize::MAX);
        e.0 = e.0.min(idx);
        e.1.push(cd.map_or(f64::NAN, |c| r[c].parse().unwrap_or(f64::NAN)));
        e.2.push(cy.map_or(f64::NAN, |c| r[c].parse().unwrap_or(f64::NAN)));
        e.3 += usize::from(cl.is_some_and(|c| !r[c].is_empty()));
        let coarse = |c: usize| r[c].parse::<f64>().is_ok_and(|x| x > STEP_CHECK_TOLERANCE);
        e.4 += usize::from(cs.is_some_and(coarse));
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
        "{},realizations,daf_mean,daf_sd,daf_p95,daf_max,daf_deflection_mean,lift_off_realizations,step_failed_realizations",
        head.join(",")
    );
    for (key, (_, mut d, y, lifted, coarse)) in rows {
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
            "{},{n},{mean},{sd},{},{},{ym},{lifted},{coarse}",
            key.join(","),
            quantile(&d, 0.95),
            d[n - 1]
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Realizations of two lanes (or two decks) are two Monte Carlo cells, not one: every
    /// input but realization and seed tells cells apart.
    #[test]
    fn cells_differ_by_lane_and_deck() {
        let text = "case,vehicle,span,realization,seed,lane_offset_m,torsional_rigidity_nm2,daf,daf_deflection,lift_off,step_daf_change\n\
                    0,sa6-3d,1,0,11,0,2e9,1.1,1.0,,0.001\n\
                    1,sa6-3d,1,1,12,0,2e9,1.3,1.0,,0.02\n\
                    2,sa6-3d,1,0,11,1.75,2e9,1.2,1.0,steer,\n\
                    3,sa6-3d,1,1,12,1.75,2e9,1.4,1.0,,0.004\n\
                    4,sa6-3d,1,0,11,1.75,3e9,1.5,1.0,steer;drive,0.01\n";
        let out = summary(&SweepTable::parse(text));
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 1 + 3, "{out}");
        // Cells in grid order, each with the mean of its own realizations: (1.1 + 1.3) / 2.
        assert!(lines[1].starts_with("sa6-3d,1,0,2e9,2,1.2"), "{out}");
        assert!(lines[3].starts_with("sa6-3d,1,1.75,3e9,1,1.5"), "{out}");
        // Realizations with a tyre that lifted off (once per realization, whatever the number
        // of its tyres) and with a failed step check (beyond 5e-3; empty: unchecked), per cell:
        // the last two columns, read backwards.
        let flags: Vec<Vec<&str>> = (lines[1..].iter())
            .map(|l| l.rsplit(',').take(2).collect())
            .collect();
        assert_eq!(flags, [["1", "0"], ["0", "1"], ["1", "1"]], "{out}");
    }
}
