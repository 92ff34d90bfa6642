//! Figs. 8 and 9: DAF per span of the 15-span viaduct over speed and over span length.

use std::fmt::Write as _;
use std::path::Path;

use crate::plot::{Heatmap, Panel};

use super::super::ReproduceError;
use super::super::data::{Data, ROADS, Row, grid, sel};
use super::super::flags::road_cell;
use super::super::paper::{FIG8, FIG9, LABELS, Statements, VEHICLES};
use super::super::peaks::{LENGTH_WINDOW, MIN_PEAK_SPEED_KMH, SPEED_WINDOW, list, peaks};
use super::super::studies::{base_hog, known, num, step};
use super::save;

/// The spans whose peaks the tables list.
pub(crate) const SHOWN_SPANS: [usize; 4] = [1, 2, 8, 15];

/// Peaks listed per cell.
const SHOWN: usize = 2;

/// Fig. 8 from `viaduct_speed`.
pub(crate) fn fig8(data: &Data, out: &Path) -> Result<String, ReproduceError> {
    let name = "viaduct_speed";
    let st = known(name);
    let dv = step(&st.speed_kmh).unwrap_or(1.0);
    let md = format!(
        "## Fig. 8: DAF per span of the {}-span viaduct over speed\n\nData `data/{name}.csv` \
         ({} m spans, hog {}). Peaks of DAF over speed (local maxima within +-{} km/h, above {} \
         km/h):\n\n",
        st.base.spans,
        num(st.base.span_length_m),
        base_hog(&st),
        num(SPEED_WINDOW as f64 * dv),
        num(MIN_PEAK_SPEED_KMH)
    );
    span_heatmaps(data, out, name, "fig8", true, &FIG8, md)
}

/// Fig. 9 from `viaduct_length`.
pub(crate) fn fig9(data: &Data, out: &Path) -> Result<String, ReproduceError> {
    let name = "viaduct_length";
    let st = known(name);
    let md = format!(
        "## Fig. 9: DAF per span of the {}-span viaduct over span length at {} km/h\n\nData \
         `data/{name}.csv` (hog {}). Span lengths of the largest DAF (local maxima within +-{} \
         grid points):\n\n",
        st.base.spans,
        num(st.base.speed_kmh),
        if st.base.hog_mm.is_none() {
            "L/400".to_string()
        } else {
            base_hog(&st)
        },
        LENGTH_WINDOW
    );
    span_heatmaps(data, out, name, "fig9", false, &FIG9, md)
}

/// Peaks of DAF of span `k` over speed (`by_speed`) or span length, largest first.
pub(crate) fn span_peaks(r: &[&Row], k: usize, by_speed: bool) -> Vec<(f64, f64)> {
    let p: Vec<(f64, f64)> = r
        .iter()
        .filter(|r| r.span == k)
        .map(|r| (if by_speed { r.speed } else { r.length }, r.daf))
        .collect();
    let w = if by_speed {
        SPEED_WINDOW
    } else {
        LENGTH_WINDOW
    };
    peaks(&p, w)
        .into_iter()
        .filter(|p| !by_speed || p.0 > MIN_PEAK_SPEED_KMH)
        .collect()
}

fn span_heatmaps(
    data: &Data,
    out: &Path,
    name: &str,
    fig: &'static str,
    by_speed: bool,
    paper: &Statements,
    mut md: String,
) -> Result<String, ReproduceError> {
    let rows = &data[name];
    let unit = if by_speed { "km/h" } else { "m" };
    let _ = write!(
        md,
        "| vehicle | road | span {} ({unit}: DAF) |",
        SHOWN_SPANS[0]
    );
    for k in &SHOWN_SPANS[1..] {
        let _ = write!(md, " span {k} |");
    }
    md.push_str(" paper |\n|---|---|");
    for _ in 0..=SHOWN_SPANS.len() {
        md.push_str("---|");
    }
    md.push('\n');
    let mut panels = Vec::new();
    for (vi, v) in VEHICLES.iter().enumerate() {
        for road in ROADS {
            let r = sel(rows, |r| r.vehicle == *v && r.rough == road);
            let fx = |r: &Row| if by_speed { r.speed } else { r.length };
            let (xs, ys, z) = grid(&r, fx, |r| r.span as f64);
            let named = road_cell(road, &r);
            let _ = write!(md, "| {} | {named} |", LABELS[vi]);
            for k in SHOWN_SPANS {
                let _ = write!(md, " {} |", list(&span_peaks(&r, k, by_speed), SHOWN));
            }
            let _ = writeln!(md, " {} |", paper.get(vi, road));
            panels.push(Panel::Heatmap(Heatmap {
                title: format!("{}, {named}", LABELS[vi]),
                x_label: if by_speed {
                    "speed (km/h)".into()
                } else {
                    "span length L (m)".into()
                },
                y_label: "span index".into(),
                z_label: "DAF".into(),
                xs,
                ys,
                z,
            }));
        }
    }
    save(out, fig, &panels, 2, (620, 380))?;
    let _ = writeln!(md, "\n![{fig}]({fig}.png)");
    Ok(md)
}
