//! The report's section on tyres that lift off: which cases of the data sets held a glued
//! tyre to the road while it pulled on it, so that no figure drawn from them reads as if the
//! model had been valid there.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::data::{Data, Row, road_label};
use super::studies::num;

/// The section (empty when no case of `data` lifted off).
pub(crate) fn section(data: &Data) -> String {
    // Per data set, per (vehicle, road): cases, flagged cases, their speeds, least ratio.
    type Cell = (usize, usize, Vec<f64>, f64);
    type Cells<'a> = BTreeMap<(&'a str, &'a str), Cell>;
    let mut sets: Vec<(&str, Cells)> = Vec::new();
    for (name, rows) in data {
        let mut cells: BTreeMap<(&str, &str), Cell> = BTreeMap::new();
        // One row per case: its first span's (every span of a case repeats its tyre forces).
        for r in rows.iter().filter(|r| r.span == 1) {
            let c = (cells.entry((r.vehicle.as_str(), r.rough.as_str()))).or_insert((
                0,
                0,
                Vec::new(),
                f64::INFINITY,
            ));
            c.0 += 1;
            if r.lift_off {
                c.1 += 1;
                c.2.push(r.speed);
                c.3 = c.3.min(r.min_force_ratio);
            }
        }
        if cells.values().any(|c| c.1 > 0) {
            sets.push((name.as_str(), cells));
        }
    }
    if sets.is_empty() {
        return String::new();
    }
    let mut md = String::from(
        "## Tyres that lift off\n\nOn these cases a tyre's force on the road became tensile: \
         the paper's model, linear with glued tyres, then holds the tyre to the road, which a \
         real one is not, so their DAFs are the glued model's and not those of a real vehicle \
         (the sweep files name the tyres in `lift_off`; `min_tyre_force_ratio` is the least \
         force over static load, below 0 a pull). `contact: Separating` lets tyres leave the \
         road instead (docs/concepts.md, \"Contact: separating tyres\").\n\n\
         | data set | vehicle | road | cases that lift off | of | speeds, km/h | least force / static load |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for (name, cells) in &sets {
        for ((vehicle, road), (n, k, speeds, least)) in cells.iter().filter(|c| c.1.1 > 0) {
            let (lo, hi) = speeds
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| {
                    (a.0.min(v), a.1.max(v))
                });
            let _ = writeln!(
                md,
                "| {name} | {vehicle} | {} | {k} | {n} | {}-{} | {least:.3} |",
                road_label(road),
                num(lo),
                num(hi)
            );
        }
    }
    md.push_str(
        "\nThe figures' tables and panels below name the vehicle and road where such cases are \
         drawn, with their number.\n",
    );
    md
}

/// How a figure's table row and panel name `road` for the rows `rows` of one vehicle: the
/// road, and where tyres lift off on some of the cases, on how many (`rows` may hold one row
/// per span of a case: its first span's counts the case).
pub(crate) fn road_cell(road: &str, rows: &[&Row]) -> String {
    let cases = rows.iter().filter(|r| r.span == 1);
    let (n, k) = cases.fold((0, 0), |(n, k), r| (n + 1, k + usize::from(r.lift_off)));
    if k == 0 {
        road_label(road).to_string()
    } else {
        format!(
            "{} (a tyre lifts off on {k} of {n} cases)",
            road_label(road)
        )
    }
}
