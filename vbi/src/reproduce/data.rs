//! Sweep files read back into the rows the figures use, and the selections and grids built
//! from them.

use std::collections::BTreeMap;
use std::path::Path;

use vbi_solver::study::sweep::SweepTable;

use super::ReproduceError;

/// One row of a sweep file (one span of one case), the fields the figures use.
#[derive(Clone, Debug)]
pub(crate) struct Row {
    pub vehicle: String,
    pub rough: String,
    pub spans: usize,
    pub length: f64,
    pub speed: f64,
    pub hog: f64,
    pub span: usize,
    pub daf: f64,
    /// Whether a glued tyre of the case lifted off (the sweep's `lift_off` names tyres).
    pub lift_off: bool,
    /// The case's least tyre force over static load (`min_tyre_force_ratio`).
    pub min_force_ratio: f64,
    /// The case's step check (`step_daf_change`; NaN where not checked).
    pub step_change: f64,
}

/// The rows of each data set read in this run, by data-set name.
pub(crate) type Data = BTreeMap<String, Vec<Row>>;

/// The roughness values of the sweep files, smooth road first.
pub(crate) const ROADS: [&str; 2] = ["none", "B"];

/// How the report names a road.
pub(crate) fn road_label(r: &str) -> &'static str {
    if r == "none" {
        "smooth road"
    } else {
        "Class B road"
    }
}

/// Read the rows of a sweep file.
pub(crate) fn load(path: &Path) -> Result<Vec<Row>, ReproduceError> {
    let t = SweepTable::read(path).map_err(|source| ReproduceError::Read {
        path: path.to_path_buf(),
        source: Box::new(source),
    })?;
    let c = |column: &'static str| {
        t.col(column).ok_or_else(|| ReproduceError::Column {
            path: path.to_path_buf(),
            column,
        })
    };
    let (cv, cr, cn, cl, cs, ch, ck, cd) = (
        c("vehicle")?,
        c("roughness")?,
        c("spans")?,
        c("span_length_m")?,
        c("speed_kmh")?,
        c("hog_mm")?,
        c("span")?,
        c("daf")?,
    );
    let (clo, cratio, cstep) = (
        c("lift_off")?,
        c("min_tyre_force_ratio")?,
        c("step_daf_change")?,
    );
    let num = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
    Ok(t.rows
        .iter()
        .map(|r| Row {
            vehicle: r[cv].clone(),
            rough: r[cr].clone(),
            spans: r[cn].parse().unwrap_or(0),
            length: num(&r[cl]),
            speed: num(&r[cs]),
            hog: num(&r[ch]),
            span: r[ck].parse().unwrap_or(0),
            daf: num(&r[cd]),
            lift_off: !r[clo].is_empty(),
            min_force_ratio: num(&r[cratio]),
            step_change: num(&r[cstep]),
        })
        .collect())
}

/// The rows that pass `f`.
pub(crate) fn sel(rows: &[Row], f: impl Fn(&Row) -> bool) -> Vec<&Row> {
    rows.iter().filter(|r| f(r)).collect()
}

/// A grid key for a value read from a file (micro-units).
pub(crate) fn key(x: f64) -> i64 {
    (x * 1e6).round() as i64
}

/// Grid of a heatmap from rows: x and y extractors; `z` row-major by y, NaN where missing.
pub(crate) fn grid(
    rows: &[&Row],
    fx: impl Fn(&Row) -> f64,
    fy: impl Fn(&Row) -> f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut m: BTreeMap<(i64, i64), f64> = BTreeMap::new();
    let mut xs: BTreeMap<i64, f64> = BTreeMap::new();
    let mut ys: BTreeMap<i64, f64> = BTreeMap::new();
    for r in rows {
        let (x, y) = (fx(r), fy(r));
        xs.insert(key(x), x);
        ys.insert(key(y), y);
        m.insert((key(y), key(x)), r.daf);
    }
    let xs: Vec<f64> = xs.into_values().collect();
    let ys: Vec<f64> = ys.into_values().collect();
    let mut z = Vec::with_capacity(xs.len() * ys.len());
    for &y in &ys {
        for &x in &xs {
            z.push(*m.get(&(key(y), key(x))).unwrap_or(&f64::NAN));
        }
    }
    (xs, ys, z)
}

/// Max over spans of DAF per (number of spans N, key of x) for one vehicle: `(x, DAF)`.
pub(crate) fn max_over_spans(
    rows: &[Row],
    v: &str,
    fx: impl Fn(&Row) -> f64,
) -> BTreeMap<(usize, i64), (f64, f64)> {
    let mut m: BTreeMap<(usize, i64), (f64, f64)> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.vehicle == v) {
        let x = fx(r);
        let e = m.entry((r.spans, key(x))).or_insert((x, f64::NEG_INFINITY));
        e.1 = e.1.max(r.daf);
    }
    m
}
