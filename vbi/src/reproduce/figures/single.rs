//! Figs. 5 and 7: DAF of the single span over speed and hog, and over span length and hog.

use std::fmt::Write as _;
use std::path::Path;

use crate::plot::{Heatmap, Panel};

use super::super::ReproduceError;
use super::super::data::{Data, ROADS, Row, grid, sel};
use super::super::flags::road_cell;
use super::super::paper::{FIG5, FIG7, LABELS, VEHICLES};
use super::super::peaks::{
    LENGTH_WINDOW, MIN_PEAK_SPEED_KMH, SPEED_WINDOW, list, peaks, speed_peaks,
};
use super::super::studies::{axis, known, num, step};
use super::save;

/// Peaks listed per cell of the Fig. 5 and Fig. 7 tables.
const SHOWN: usize = 3;

/// A panel of vehicle `vi` on the road named `road` ([`road_cell`]).
fn heatmap(vi: usize, road: &str, x_label: &str, y_label: &str, g: GridXyz) -> Panel {
    let (xs, ys, z) = g;
    Panel::Heatmap(Heatmap {
        title: format!("{}, {road}", LABELS[vi]),
        x_label: x_label.into(),
        y_label: y_label.into(),
        z_label: "DAF".into(),
        xs,
        ys,
        z,
    })
}

type GridXyz = (Vec<f64>, Vec<f64>, Vec<f64>);

/// Fig. 5 from `single_speed_hog`.
pub(crate) fn fig5(data: &Data, out: &Path) -> Result<String, ReproduceError> {
    let name = "single_speed_hog";
    let st = known(name);
    let rows = &data[name];
    let (h0, h1) = (
        st.hog_mm.first().copied().unwrap_or(0.0),
        st.hog_mm.last().copied().unwrap_or(0.0),
    );
    let dv = step(&st.speed_kmh).unwrap_or(1.0);
    let mut panels = Vec::new();
    let mut md = format!(
        "## Fig. 5: DAF over speed and hog, single {} m span\n\n",
        num(st.base.span_length_m)
    );
    let _ = write!(
        md,
        "Data `data/{name}.csv` (speeds {}, hog {}). Peaks of DAF over speed (local maxima \
         within +-{} km/h, above {} km/h) at hog {} and {} mm:\n\n",
        axis(&st.speed_kmh, "km/h"),
        axis(&st.hog_mm, "mm"),
        num(SPEED_WINDOW as f64 * dv),
        num(MIN_PEAK_SPEED_KMH),
        num(h0),
        num(h1)
    );
    let _ = write!(
        md,
        "| vehicle | road | peaks at hog {} (km/h: DAF) | peaks at hog {} mm | paper |\n\
         |---|---|---|---|---|\n",
        num(h0),
        num(h1)
    );
    for (vi, v) in VEHICLES.iter().enumerate() {
        for road in ROADS {
            let r = sel(rows, |r| r.vehicle == *v && r.rough == road);
            let line = |h: f64| -> String {
                let p: Vec<(f64, f64)> = r
                    .iter()
                    .filter(|r| (r.hog - h).abs() < 1e-9)
                    .map(|r| (r.speed, r.daf))
                    .collect();
                list(&speed_peaks(&p), SHOWN)
            };
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} |",
                LABELS[vi],
                road_cell(road, &r),
                line(h0),
                line(h1),
                FIG5.get(vi, road)
            );
            panels.push(heatmap(
                vi,
                &road_cell(road, &r),
                "speed (km/h)",
                "hog h0 (mm)",
                grid(&r, |r| r.speed, |r| r.hog),
            ));
        }
    }
    save(out, "fig5", &panels, 2, (620, 380))?;
    md.push_str("\n![Fig. 5](fig5.png)\n");
    Ok(md)
}

/// `x` L/400 as text: `0`, `L/400`, `0.5 L/400`.
fn of_l400(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x == 1.0 {
        "L/400".into()
    } else {
        format!("{} L/400", num(x))
    }
}

/// Fig. 7 from `single_length_hog`.
pub(crate) fn fig7(data: &Data, out: &Path) -> Result<String, ReproduceError> {
    let name = "single_length_hog";
    let st = known(name);
    let rows = &data[name];
    let top = st.hog_l400.last().copied().unwrap_or(1.0);
    let hog_text = match (st.hog_l400.first(), step(&st.hog_l400)) {
        (Some(a), Some(s)) => format!(
            "hog {} to {} by L/{:.0}",
            of_l400(*a),
            of_l400(top),
            400.0 / s
        ),
        _ => format!("hog {} x L/400", axis(&st.hog_l400, "")),
    };
    let mut panels = Vec::new();
    let mut md = format!(
        "## Fig. 7: DAF over span length and hog at {} km/h\n\n",
        num(st.base.speed_kmh)
    );
    let _ = write!(
        md,
        "Data `data/{name}.csv` ({}, {hog_text}). Span lengths of the largest (local maxima \
         within +-{} grid points) and smallest DAF at hog {}:\n\n",
        axis(&st.span_length_m, "m"),
        LENGTH_WINDOW,
        of_l400(top)
    );
    md.push_str(
        "| vehicle | road | peaks (m: DAF) | lowest (m: DAF) | DAF range over hog at the top peak | paper |\n\
         |---|---|---|---|---|---|\n",
    );
    for (vi, v) in VEHICLES.iter().enumerate() {
        for road in ROADS {
            let r = sel(rows, |r| r.vehicle == *v && r.rough == road);
            let full: Vec<(f64, f64)> = r
                .iter()
                .filter(|r| (r.hog - top * r.length / 0.4).abs() < 1e-6)
                .map(|r| (r.length, r.daf))
                .collect();
            let pk = peaks(&full, LENGTH_WINDOW);
            let low = full.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
            let spread = pk.first().map_or(String::new(), |p| {
                let (a, b) = r
                    .iter()
                    .filter(|r| (r.length - p.0).abs() < 1e-9)
                    .map(|r| r.daf)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                        (a.min(x), b.max(x))
                    });
                format!("{a:.3}-{b:.3}")
            });
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {spread} | {} |",
                LABELS[vi],
                road_cell(road, &r),
                list(&pk, SHOWN),
                low.map_or(String::new(), |l| format!("{:.0}: {:.3}", l.0, l.1)),
                FIG7.get(vi, road)
            );
            let y = |r: &Row| r.hog / (r.length / 400.0 * 1000.0);
            panels.push(heatmap(
                vi,
                &road_cell(road, &r),
                "span length L (m)",
                "hog h0 / (L/400)",
                grid(&r, |r| r.length, y),
            ));
        }
    }
    save(out, "fig7", &panels, 2, (620, 380))?;
    md.push_str("\n![Fig. 7](fig7.png)\n");
    Ok(md)
}
