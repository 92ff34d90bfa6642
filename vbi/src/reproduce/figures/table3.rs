//! Table 3: DAF per span of the 15-span viaduct on the smooth road, ours beside the paper's,
//! as Markdown and as `table3.csv`.

use std::fmt::Write as _;
use std::path::Path;

use super::super::ReproduceError;
use super::super::data::Data;
use super::super::paper::{LABELS, TABLE3, VEHICLES};
use super::super::studies::{base_hog, base_hog_mm, known, num};
use super::super::table3_set::table3_rms;

/// The speed, km/h, and hog, mm, of our Table 3: the base scenario of `viaduct_speed` (the
/// paper states neither).
pub(crate) fn table3_setting() -> (f64, f64) {
    let st = known("viaduct_speed");
    (st.base.speed_kmh, base_hog_mm(&st))
}

/// Our Table 3 (rows as [`TABLE3`]) from `viaduct_speed` and `single_speed_hog`, at
/// [`table3_setting`]; NaN where the data have no row.
pub(crate) fn table3_ours(data: &Data) -> [[f64; 3]; 16] {
    let (speed, hog) = table3_setting();
    let via = &data["viaduct_speed"];
    let single = &data["single_speed_hog"];
    let mut ours = [[f64::NAN; 3]; 16];
    for (vi, v) in VEHICLES.iter().enumerate() {
        for r in single.iter().filter(|r| {
            r.vehicle == *v
                && r.rough == "none"
                && (r.speed - speed).abs() < 1e-9
                && (r.hog - hog).abs() < 1e-9
        }) {
            ours[0][vi] = r.daf;
        }
        for r in via.iter().filter(|r| {
            r.vehicle == *v && r.rough == "none" && (r.speed - speed).abs() < 1e-9 && r.span < 16
        }) {
            ours[r.span][vi] = r.daf;
        }
    }
    ours
}

fn row_name(k: usize) -> String {
    if k == 0 {
        "single".into()
    } else {
        k.to_string()
    }
}

/// Table 3: the report section; writes `out/table3.csv`.
pub(crate) fn table3(data: &Data, out: &Path) -> Result<String, ReproduceError> {
    let ours = table3_ours(data);
    let (speed, _) = table3_setting();
    let via = known("viaduct_speed");
    let mut md = format!(
        "## Table 3: DAF per span of the {}-span viaduct (smooth road)\n\nThe paper states \
         neither the speed nor the hog behind Table 3; we use the base scenario of the \
         `viaduct_speed` study, {} km/h and hog {} (rows from `data/viaduct_speed.csv` and \
         `data/single_speed_hog.csv`). The assumptions that match the paper best were found by a \
         separate parameter search, not by this run: see `docs/validation.md` (Table 3) and \
         `docs/reproduction-notes.md`.\n\n| span |",
        via.base.spans,
        num(speed),
        base_hog(&via)
    );
    for l in LABELS {
        let _ = write!(md, " {l} ours | paper |");
    }
    md.push_str("\n|---|---|---|---|---|---|---|\n");
    for (k, row) in ours.iter().enumerate() {
        let _ = write!(md, "| {} ", row_name(k));
        for vi in 0..3 {
            let _ = write!(md, "| {:.3} | {:.3} ", row[vi], TABLE3[k][vi]);
        }
        md.push_str("|\n");
    }
    let _ = writeln!(
        md,
        "\nRMS difference over the 48 entries: {:.4}.",
        table3_rms(&ours)
    );
    let mut csv = String::from("span,b_double,b_double_paper,sa6,sa6_paper,sa5,sa5_paper\n");
    for (k, row) in ours.iter().enumerate() {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{}",
            row_name(k),
            row[0],
            TABLE3[k][0],
            row[1],
            TABLE3[k][1],
            row[2],
            TABLE3[k][2]
        );
    }
    let path = out.join("table3.csv");
    vbi_solver::files::write_atomic(&path, csv.as_bytes())?;
    Ok(md)
}
