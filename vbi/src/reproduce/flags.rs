//! The report's flagged cases: those on which a glued tyre pulled on the road, and those whose
//! step check failed, so that no figure drawn from them reads as if its numbers were sound.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use vbi_solver::crossing::scenario::STEP_CHECK_TOLERANCE;

use super::data::{Data, Row, road_label};
use super::studies::num;

/// Whether the step check of `r`'s case failed.
fn step_failed(r: &Row) -> bool {
    r.step_change > STEP_CHECK_TOLERANCE
}

/// Per (vehicle, road) of a data set: its cases, the flagged ones, their speeds and span
/// lengths, and the extreme of the flag's value over them.
type Cell = (usize, usize, Vec<(f64, f64)>, f64);

/// The data sets with a flagged case, each with its cells by (vehicle, road).
type Sets<'a> = Vec<(&'a str, BTreeMap<(&'a str, &'a str), Cell>)>;

/// Per data set with any case that `flagged`, per (vehicle, road): the cases, the flagged
/// ones, their speeds, and the extreme of `value` over them (`least` or largest).
fn count(
    data: &Data,
    flagged: impl Fn(&Row) -> bool,
    value: impl Fn(&Row) -> f64,
    least: bool,
) -> Sets<'_> {
    let mut sets = Vec::new();
    for (name, rows) in data {
        let mut cells: BTreeMap<(&str, &str), Cell> = BTreeMap::new();
        // One row per case: its first span's (every span of a case repeats these columns).
        for r in rows.iter().filter(|r| r.span == 1) {
            let start = if least {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            };
            let c = (cells.entry((r.vehicle.as_str(), r.rough.as_str()))).or_insert((
                0,
                0,
                Vec::new(),
                start,
            ));
            c.0 += 1;
            if flagged(r) {
                c.1 += 1;
                c.2.push((r.speed, r.length));
                c.3 = if least {
                    c.3.min(value(r))
                } else {
                    c.3.max(value(r))
                };
            }
        }
        if cells.values().any(|c| c.1 > 0) {
            sets.push((name.as_str(), cells));
        }
    }
    sets
}

/// The table rows of `sets`.
fn table(md: &mut String, sets: &Sets<'_>) {
    for (name, cells) in sets {
        for ((vehicle, road), (n, k, at, x)) in cells.iter().filter(|c| c.1.1 > 0) {
            // A range as `lo-hi`, or its one value.
            let range = |v: fn(&(f64, f64)) -> f64| {
                let (lo, hi) = (at.iter().map(v))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
                        (a.0.min(v), a.1.max(v))
                    });
                if lo == hi {
                    num(lo)
                } else {
                    format!("{}-{}", num(lo), num(hi))
                }
            };
            let _ = writeln!(
                md,
                "| {name} | {vehicle} | {} | {k} | {n} | {} | {} | {x:.3} |",
                road_label(road),
                range(|a| a.0),
                range(|a| a.1)
            );
        }
    }
}

/// The section (empty when no case of `data` is flagged).
pub(crate) fn section(data: &Data) -> String {
    let lifted = count(data, |r| r.lift_off, |r| r.min_force_ratio, true);
    let coarse = count(data, step_failed, |r| r.step_change, false);
    if lifted.is_empty() && coarse.is_empty() {
        return String::new();
    }
    let mut md = String::from("## Flagged cases\n\n");
    if !lifted.is_empty() {
        md.push_str(
            "Tyres that lift off. On these cases a tyre's force on the road became tensile: \
             the paper's model, linear with glued tyres, then holds the tyre to the road, which \
             a real one is not, so their DAFs are the glued model's and not those of a real \
             vehicle (the sweep files name the tyres in `lift_off`; `min_tyre_force_ratio` is \
             the least force over static load, below 0 a pull). `contact: Separating` lets \
             tyres leave the road instead (docs/concepts.md, \"Contact: separating tyres\").\n\n\
             | data set | vehicle | road | cases that lift off | of | speeds, km/h | span lengths, m | least force / static load |\n\
             |---|---|---|---|---|---|---|---|\n",
        );
        table(&mut md, &lifted);
        md.push('\n');
    }
    if !coarse.is_empty() {
        let _ = write!(
            md,
            "Steps too coarse. Every case's step is checked as `vbi run` checks it, by a \
             second crossing at twice the step, the default step halved until two steps agree \
             (`step_daf_change` in the sweep files); on these cases a span's DAF still moved by \
             more than {} between the two after the last halving, so their DAFs are not \
             converged to that tolerance.\n\n\
             | data set | vehicle | road | cases whose step check fails | of | speeds, km/h | span lengths, m | largest DAF change |\n\
             |---|---|---|---|---|---|---|---|\n",
            num(STEP_CHECK_TOLERANCE)
        );
        table(&mut md, &coarse);
        md.push('\n');
    }
    md.push_str(
        "The figures' tables and panels below name the vehicle and road where such cases are \
         drawn, with their number.\n",
    );
    md
}

/// How a figure's table row and panel name `road` for the rows `rows` of one vehicle: the
/// road, and where some of the cases are flagged, on how many (`rows` may hold one row per
/// span of a case: its first span's counts the case).
pub(crate) fn road_cell(road: &str, rows: &[&Row]) -> String {
    let cases: Vec<&&Row> = rows.iter().filter(|r| r.span == 1).collect();
    let n = cases.len();
    let lifted = cases.iter().filter(|r| r.lift_off).count();
    let coarse = cases.iter().filter(|r| step_failed(r)).count();
    let mut marks = Vec::new();
    if lifted > 0 {
        marks.push(format!("a tyre lifts off on {lifted} of {n} cases"));
    }
    if coarse > 0 {
        marks.push(format!("step check fails on {coarse} of {n}"));
    }
    if marks.is_empty() {
        road_label(road).to_string()
    } else {
        format!("{} ({})", road_label(road), marks.join("; "))
    }
}
