//! The paper's Table 3 and Figs. 5, 7-12 as studies ([`Study`]), their data (sweep CSVs,
//! resumable), figures (PNG + SVG, [`crate::plot`]) and a Markdown report that sets our numbers
//! beside the paper's stated ones.
//!
//! One job per module: [`paper`] holds what the paper publishes, [`studies`] the study behind
//! each data set, `data` reads sweep files back, [`peaks`] finds peaks and settling, `figures`
//! builds one section and figure per target, `summary` compares ours with the paper's, `report`
//! writes the Markdown, and [`reproduce`] here schedules them. The assumptions the report states
//! are read from the studies, so they are what ran; the prose that cannot be computed is in
//! `docs/reproduction-notes.md`.

mod data;
mod error;
mod figures;
mod flags;
pub mod paper;
pub mod peaks;
mod report;
pub mod studies;
mod summary;
pub mod table3_set;

use std::path::Path;
use std::time::Instant;

use vbi_solver::study::Study;
use vbi_solver::study::sweep::{HEADER, SweepOptions, SweepReport, VehicleResolver, sweep};

pub use error::ReproduceError;
pub use paper::{LABELS, TABLE3, TARGETS, VEHICLES};
pub use studies::{DATA_SETS, data_study};
pub use table3_set::{Table3Set, paper_vehicles, table3_at, table3_rms};

/// The targets `what` names: [`TARGETS`] for `all`, else the one target.
fn targets(what: &str) -> Result<Vec<&'static str>, ReproduceError> {
    if what == "all" {
        return Ok(TARGETS.to_vec());
    }
    TARGETS
        .iter()
        .find(|t| **t == what)
        .map(|t| vec![*t])
        .ok_or_else(|| ReproduceError::UnknownTarget {
            target: what.into(),
        })
}

/// The largest tyre damping of the paper's vehicles, N s/m, as `resolve` gives them.
fn tyre_damping(names: &[&str], resolve: &VehicleResolver<'_>) -> Result<f64, ReproduceError> {
    let mut c = 0.0_f64;
    for v in VEHICLES {
        let loads = names
            .first()
            .map_or(Some(kane_core::StaticLoads::Given), |n| {
                studies::known(n).base.static_loads
            });
        let (lv, _) = resolve(v, loads).map_err(|reason| ReproduceError::Vehicle {
            vehicle: v.into(),
            reason: reason.to_string(),
        })?;
        c = lv.tyres.iter().map(|t| t.tyre_damping).fold(c, f64::max);
    }
    Ok(c)
}

/// Remove the data file `path` if it is a sweep file of another format (an older vbi's
/// columns), so that its data set is computed again: the data files are this command's own
/// store of its fixed studies, which a sweep would refuse to resume (it keeps a user's file).
fn discard_older_format(path: &Path) -> Result<(), ReproduceError> {
    use std::io::BufRead as _;
    let Ok(file) = std::fs::File::open(path) else {
        return Ok(());
    };
    let mut head = String::new();
    // An unreadable first line is left for the sweep to report.
    if std::io::BufReader::new(file).read_line(&mut head).is_err()
        || head.trim_end() == HEADER
        || !head.ends_with('\n')
    {
        return Ok(());
    }
    note!(
        "{}: a data file of another vbi's format: computed again",
        path.display()
    );
    std::fs::remove_file(path).map_err(|source| ReproduceError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Run `what` (a target of [`TARGETS`] or `all`) into `out`: data in `out/data/*.csv`
/// (resumed if present) with each data set's study in `out/data/*.ron`, figures
/// `out/<target>.png|svg`, report `out/README.md`.
pub fn reproduce(
    what: &str,
    out: &Path,
    threads: Option<usize>,
    progress: bool,
    resolve: &VehicleResolver<'_>,
) -> Result<(), ReproduceError> {
    let t0 = Instant::now();
    let targets = targets(what)?;
    // Whole files replaced atomically: a link is written through, a device or FIFO refused.
    let write = |path: &Path, text: &str| vbi_solver::files::write_atomic(path, text.as_bytes());
    let dir = out.join("data");
    std::fs::create_dir_all(&dir).map_err(|source| ReproduceError::Write {
        path: dir.clone(),
        source,
    })?;
    let mut names: Vec<&str> = Vec::new();
    for t in &targets {
        for n in studies::needs(t) {
            if !names.contains(n) {
                names.push(n);
            }
        }
    }
    // The data sets are independent sweeps: all run at once, so that neither core idles while
    // one sweep finishes its last long crossing or reads its file back (their results do not
    // depend on the threads or the order).
    let studies: Vec<Study> = names.iter().map(|n| studies::known(n)).collect();
    for (n, st) in names.iter().zip(&studies) {
        write(&dir.join(format!("{n}.ron")), &st.to_ron())?;
        if progress {
            // Counted, not built: the sweep builds the grid (51,546 cases for Fig. 5).
            let cases = st.count().map_err(|source| ReproduceError::Study {
                name: n.to_string(),
                source: Box::new(source),
            })?;
            note!("{n}: {cases} cases");
        }
    }
    let one = |n: &str, st: &Study| -> Result<(Vec<data::Row>, SweepReport), ReproduceError> {
        let path = dir.join(format!("{n}.csv"));
        discard_older_format(&path)?;
        let r = sweep(
            st,
            &SweepOptions {
                out: path.clone(),
                shard: None,
                threads,
                // The data files are this command's own store of its fixed studies: rows of
                // an older solver or study are dropped, not refused.
                discard_stale: true,
                ..SweepOptions::default()
            },
            resolve,
        )
        .map_err(|source| ReproduceError::Sweep {
            name: n.to_string(),
            source: Box::new(source),
        })?;
        if progress {
            note!(
                "{n}: {} cases ({} computed) in {:.1} s",
                r.cases,
                r.computed,
                r.seconds
            );
        }
        Ok((data::load(&path)?, r))
    };
    let done: Vec<Result<(Vec<data::Row>, SweepReport), ReproduceError>> =
        std::thread::scope(|scope| {
            let handles: Vec<_> = names
                .iter()
                .zip(&studies)
                .map(|(n, st)| scope.spawn(move || one(n, st)))
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
                .collect()
        });
    let mut data = data::Data::new();
    let mut runs = Vec::new();
    // The first failure in the order of the data sets, as when they ran one after another.
    for (n, d) in names.iter().zip(done) {
        let (rows, r) = d?;
        data.insert(n.to_string(), rows);
        runs.push((n.to_string(), r));
    }
    let t_data = t0.elapsed().as_secs_f64();
    let sections = targets
        .iter()
        .map(|t| figures::build(t, &data, out))
        .collect::<Result<Vec<_>, _>>()?;
    let assumptions = studies::assumptions(&names, tyre_damping(&names, resolve)?);
    let summary = summary::summary(&data, &runs);
    let flagged = flags::section(&data);
    let total = t0.elapsed().as_secs_f64();
    let md = report::markdown(&report::Run {
        what,
        out,
        targets: &targets,
        threads: threads.unwrap_or_else(rayon::current_num_threads),
        seconds: (t_data, total),
        assumptions,
        runs: &runs,
        flagged,
        sections,
        summary,
    });
    let readme = out.join("README.md");
    write(&readme, &md)?;
    if progress {
        note!("{}: done in {total:.1} s", readme.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::data::{Data, Row};
    use super::*;

    #[test]
    fn targets_are_all_or_one_known_target() {
        assert_eq!(targets("all").unwrap(), TARGETS.to_vec());
        assert_eq!(targets("fig7").unwrap(), vec!["fig7"]);
        let e = targets("fig6").unwrap_err();
        assert!(matches!(e, ReproduceError::UnknownTarget { .. }));
        assert!(e.is_input());
        assert!(e.to_string().contains("`fig6`"), "{e}");
    }

    #[test]
    fn every_target_needs_known_data_sets() {
        for t in TARGETS {
            assert!(!studies::needs(t).is_empty(), "{t}");
            for n in studies::needs(t) {
                assert!(DATA_SETS.contains(n), "{t} needs {n}");
                assert!(data_study(n).unwrap().cases().is_ok(), "{n}");
            }
        }
    }

    #[test]
    fn axes_print_as_the_studies_define_them() {
        let st = data_study("single_speed_hog").unwrap();
        assert_eq!(
            studies::axis(&st.speed_kmh, "km/h"),
            "20-140 km/h by 1 km/h"
        );
        let st = data_study("single_length_hog").unwrap();
        assert_eq!(studies::axis(&st.hog_l400, ""), "0-1 by 0.05");
        assert_eq!(studies::axis(&[1.0, 2.0, 4.0], "m"), "1, 2, 4 m");
        assert_eq!(studies::count_axis(&(1..=15).collect::<Vec<_>>()), "1..15");
        assert_eq!(studies::num(28.0 / 0.4), "70");
    }

    #[test]
    fn the_assumptions_are_read_from_the_studies() {
        let base = vbi_solver::crossing::scenario::Scenario::default();
        let text = studies::assumptions(&DATA_SETS, 0.0);
        let damping = format!(
            "bridge damping {} % in every mode",
            base.damping_ratio * 100.0
        );
        assert!(text.contains(&damping), "{text}");
        assert!(
            text.contains(&format!("{} modes per span", base.modes)),
            "{text}"
        );
        let band = vbi_solver::bridge::profile::Roughness::new(
            vbi_solver::bridge::profile::IsoClass::B,
            1,
        );
        assert!(
            text.contains(&format!("band {}-{} cycles/m", band.n_min, band.n_max)),
            "{text}"
        );
        // Smooth-only data sets state no roughness.
        assert!(!studies::assumptions(&["nspan_speed"], 0.0).contains("roughness"));
    }

    fn row(vehicle: &str, spans: usize, hog: f64, span: usize, daf: f64) -> Row {
        Row {
            vehicle: vehicle.into(),
            rough: "none".into(),
            spans,
            length: 28.0,
            speed: 100.0,
            hog,
            span,
            daf,
            lift_off: false,
            min_force_ratio: 0.5,
            step_change: 0.001,
        }
    }

    /// The report names the flagged cases from the rows: where tyres lift off and where the
    /// step check fails, per data set, vehicle and road the cases (a case's first span counts
    /// it once), their speeds and least force ratio or largest DAF change; a figure's row says
    /// on how many of its cases; nothing where no case is flagged.
    #[test]
    fn flagged_cases_are_counted_from_the_rows() {
        let mut data = Data::new();
        let mut rows = Vec::new();
        for (speed, lifts, ratio, step) in [
            (60.0, false, 0.4, 0.02),
            (80.0, true, -0.1, 0.001),
            (100.0, true, -0.3, 0.004),
        ] {
            for span in 1..=3 {
                rows.push(Row {
                    rough: "B".into(),
                    speed,
                    lift_off: lifts,
                    min_force_ratio: ratio,
                    step_change: step,
                    ..row("sa5", 3, 70.0, span, 1.1)
                });
            }
        }
        let smooth = row("sa5", 3, 70.0, 1, 1.0);
        rows.push(smooth.clone());
        data.insert("viaduct_speed".into(), rows.clone());
        let md = flags::section(&data);
        assert!(
            md.contains("| viaduct_speed | sa5 | Class B road | 2 | 3 | 80-100 | 28 | -0.300 |"),
            "{md}"
        );
        assert!(
            md.contains("| viaduct_speed | sa5 | Class B road | 1 | 3 | 60 | 28 | 0.020 |"),
            "{md}"
        );
        assert!(!md.contains("smooth road"), "{md}");
        let rough: Vec<&Row> = rows.iter().filter(|r| r.rough == "B").collect();
        assert_eq!(
            flags::road_cell("B", &rough),
            "Class B road (a tyre lifts off on 2 of 3 cases; step check fails on 1 of 3)"
        );
        assert_eq!(flags::road_cell("none", &[&smooth]), "smooth road");
        data.insert("viaduct_speed".into(), vec![smooth]);
        assert_eq!(flags::section(&data), "");
    }

    #[test]
    fn the_table3_summary_is_computed_from_the_rows() {
        // Our Table 3 = the paper's + 0.01 everywhere, and the single span 0.002 above span 1.
        let mut data = Data::new();
        let (mut via, mut single) = (Vec::new(), Vec::new());
        for (vi, v) in VEHICLES.iter().enumerate() {
            single.push(row(v, 1, 70.0, 1, TABLE3[0][vi] + 0.012));
            for (k, paper) in TABLE3.iter().enumerate().skip(1) {
                via.push(row(v, 15, 70.0, k, paper[vi] + 0.01));
            }
        }
        data.insert("viaduct_speed".into(), via);
        data.insert("single_speed_hog".into(), single);
        let t = figures::table3_ours(&data);
        let rms = table3_rms(&t);
        let expected = ((45.0 * 1e-4 + 3.0 * 1.44e-4) / 48.0_f64).sqrt();
        assert!((rms - expected).abs() < 1e-12, "{rms} vs {expected}");
        let s = summary::summary(&data, &[]);
        assert!(
            s.contains(&format!("RMS over the 48 entries {expected:.4}")),
            "{s}"
        );
        assert!(s.contains("by at most 2.0e-3"), "{s}");
        assert!(s.contains("B-double +0.010 to +0.010"), "{s}");
        // Without the data of a statement, the statement is left out.
        assert!(!s.contains("Fig. 11"), "{s}");
        assert!(s.contains("critical speeds no peak above 60 km/h"), "{s}");
    }
}
