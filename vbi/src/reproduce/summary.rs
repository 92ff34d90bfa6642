//! The summary of agreement: each statement computed from the data of the run and set beside
//! the paper's number from [`super::paper`]. A statement whose data sets were not part of the
//! run is left out.

use std::fmt::Write as _;

use vbi_solver::study::sweep::SweepReport;

use super::data::{Data, Row, sel};
use super::figures::{table3_ours, vaf_by_n};
use super::paper::{
    FIG5_B_DOUBLE_CRITICAL_KMH, FIG5_SA5_HOG_LOWERS_KMH, FIG5_SA6_HOG_MOST_KMH,
    FIG8_B_DOUBLE_LATER_KMH, FIG8_B_DOUBLE_SPAN1_KMH, FIG11, FIG11_SPEED_STEP_KMH,
    FIG12_SETTLING_N, FIG12_SPLIT_M, LABELS, TABLE3, VEHICLES,
};
use super::peaks::{MIN_PEAK_SPEED_KMH, SETTLING_TOL, settling, speed_peaks};
use super::studies::{known, num, step};

/// DAF over speed of one vehicle's smooth-road rows at hog `h`, mm.
fn over_speed(rows: &[&Row], h: f64) -> Vec<(f64, f64)> {
    rows.iter()
        .filter(|r| (r.hog - h).abs() < 1e-9)
        .map(|r| (r.speed, r.daf))
        .collect()
}

/// The two largest peaks over speed, in order of speed.
fn two_peaks(p: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut pk: Vec<(f64, f64)> = speed_peaks(p).into_iter().take(2).collect();
    pk.sort_by(|a, b| a.0.total_cmp(&b.0));
    pk
}

/// The speeds of peaks as `74 and 115 km/h`, or that there is none.
fn speeds(p: &[(f64, f64)]) -> String {
    if p.is_empty() {
        return format!("no peak above {} km/h", num(MIN_PEAK_SPEED_KMH));
    }
    let v: Vec<String> = p.iter().map(|p| format!("{:.0}", p.0)).collect();
    format!("{} km/h", v.join(" and "))
}

fn at(p: &[(f64, f64)], x: f64) -> f64 {
    p.iter()
        .find(|p| (p.0 - x).abs() < 1e-9)
        .map_or(f64::NAN, |p| p.1)
}

fn raises(d: f64) -> &'static str {
    if d > 0.0 { "raises" } else { "lowers" }
}

fn fig5(data: &Data) -> Option<String> {
    let name = "single_speed_hog";
    let rows = data.get(name)?;
    let st = known(name);
    let (h0, h1) = (*st.hog_mm.first()?, *st.hog_mm.last()?);
    let smooth = |vi: usize| sel(rows, |r| r.vehicle == VEHICLES[vi] && r.rough == "none");
    let bd = smooth(0);
    let (p0, p1) = (over_speed(&bd, h0), over_speed(&bd, h1));
    let pk = two_peaks(&p1);
    let changes: Vec<String> = pk
        .iter()
        .map(|p| {
            format!(
                "{:.3} to {:.3} at {:.0} km/h",
                at(&p0, p.0),
                at(&p1, p.0),
                p.0
            )
        })
        .collect();
    let mut s = format!(
        "- Fig. 5, {}, smooth road, hog {} mm: critical speeds {} against the paper's {}; \
         hog {} mm against {} mm changes the DAF from {}.",
        LABELS[0],
        num(h1),
        speeds(&pk),
        FIG5_B_DOUBLE_CRITICAL_KMH.map(num).join(" and "),
        num(h1),
        num(h0),
        changes.join(" and ")
    );
    let sa6 = smooth(1);
    let (q0, q1) = (over_speed(&sa6, h0), over_speed(&sa6, h1));
    let most = q1
        .iter()
        .map(|p| (p.0, p.1 - at(&q0, p.0)))
        .filter(|d| d.1.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((v, d)) = most {
        let _ = write!(
            s,
            " {}: hog raises DAF most at {:.0} km/h (by {d:.3}; the paper: near {}).",
            LABELS[1],
            v,
            num(FIG5_SA6_HOG_MOST_KMH)
        );
    }
    let sa5 = smooth(2);
    let (r0, r1) = (over_speed(&sa5, h0), over_speed(&sa5, h1));
    let v = FIG5_SA5_HOG_LOWERS_KMH;
    let (a, b) = (at(&r0, v), at(&r1, v));
    if a.is_finite() && b.is_finite() {
        let _ = write!(
            s,
            " {}: at {} km/h hog {} DAF from {a:.3} to {b:.3} (the paper: lowers).",
            LABELS[2],
            num(v),
            raises(b - a)
        );
    }
    Some(s)
}

fn fig8(data: &Data) -> Option<String> {
    let name = "viaduct_speed";
    let rows = data.get(name)?;
    let st = known(name);
    let bd = sel(rows, |r| r.vehicle == VEHICLES[0] && r.rough == "none");
    let span = |k: usize| -> Vec<(f64, f64)> {
        bd.iter()
            .filter(|r| r.span == k)
            .map(|r| (r.speed, r.daf))
            .collect()
    };
    let first = two_peaks(&span(1));
    let (mut lo, mut hi) = (Vec::new(), Vec::new());
    for k in 2..=st.base.spans {
        let p = two_peaks(&span(k));
        if p.len() == 2 {
            lo.push(p[0].0);
            hi.push(p[1].0);
        }
    }
    let band = |v: &[f64]| {
        let (a, b) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        if a == b {
            format!("{a:.0}")
        } else {
            format!("{a:.0}-{b:.0}")
        }
    };
    let later = if lo.is_empty() {
        "no two peaks".to_string()
    } else {
        format!("{} and {} km/h", band(&lo), band(&hi))
    };
    Some(format!(
        "- Fig. 8, {}, smooth road: span 1 peaks at {} (the paper: {}); spans 2-{} at {} \
         (the paper: {}).",
        LABELS[0],
        speeds(&first),
        FIG8_B_DOUBLE_SPAN1_KMH.map(num).join(" and "),
        st.base.spans,
        later,
        FIG8_B_DOUBLE_LATER_KMH.map(num).join(" and ")
    ))
}

fn table3(data: &Data) -> Option<String> {
    if !(data.contains_key("viaduct_speed") && data.contains_key("single_speed_hog")) {
        return None;
    }
    let t = table3_ours(data);
    let span1 = (0..3)
        .map(|c| (t[1][c] - t[0][c]).abs())
        .fold(0.0, f64::max);
    let settle = (0..3)
        .map(|c| {
            let v: Vec<f64> = (4..16).map(|k| t[k][c]).collect();
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().copied().fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    let diff: Vec<String> = (0..3)
        .map(|c| {
            let d: Vec<f64> = (2..16).map(|k| t[k][c] - TABLE3[k][c]).collect();
            let a = d.iter().copied().fold(f64::INFINITY, f64::min);
            let b = d.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            format!("{} {a:+.3} to {b:+.3}", LABELS[c])
        })
        .collect();
    let (speed, hog) = super::figures::table3_setting();
    Some(format!(
        "- Table 3 at {} km/h / {} mm: span 1 differs from the single span by at most {span1:.1e} \
         and spans 4-15 of each vehicle lie within {settle:.4} of each other (the paper: span 1 \
         equals the single span, later spans settle); ours - paper over spans 2-15: {}; RMS over \
         the 48 entries {:.4}.",
        num(speed),
        num(hog),
        diff.join(", "),
        super::table3_set::table3_rms(&t)
    ))
}

fn nspan(data: &Data) -> Option<String> {
    let mut parts = Vec::new();
    if let Some(rows) = data.get("nspan_speed") {
        let n = known("nspan_speed").spans.iter().copied().max()?;
        let v: Vec<String> = (0..3)
            .map(|vi| {
                let vaf = vaf_by_n(rows, VEHICLES[vi]);
                let last = vaf.last().map_or(f64::NAN, |x| x.1);
                format!(
                    "{} VAF({n}) {last:.3}, settled from N = {} (the paper: {})",
                    LABELS[vi],
                    settling(&vaf, SETTLING_TOL),
                    FIG11[vi]
                )
            })
            .collect();
        parts.push(format!("Fig. 11: {}", v.join("; ")));
    }
    if let Some(rows) = data.get("nspan_length") {
        let v: Vec<String> = (0..3)
            .map(|vi| {
                let curves = super::figures::curves_by_length(rows, VEHICLES[vi]);
                let [short, _] = super::figures::median_settling(&curves);
                let paper =
                    FIG12_SETTLING_N[vi].map_or("not stated".into(), |n| format!("about {n}"));
                format!(
                    "{} {} (the paper: {paper})",
                    LABELS[vi],
                    short.map_or("-".into(), |n| n.to_string())
                )
            })
            .collect();
        parts.push(format!(
            "Fig. 12, median settling N for L <= {} m: {}",
            num(FIG12_SPLIT_M),
            v.join(", ")
        ));
    }
    (!parts.is_empty()).then(|| format!("- {}.", parts.join(". ")))
}

/// What the paper's finer speed step would cost, from the run of `nspan_speed`.
fn cost(runs: &[(String, SweepReport)]) -> Option<String> {
    let (_, r) = runs.iter().find(|(n, _)| n == "nspan_speed")?;
    if r.computed == 0 || r.seconds <= 0.0 {
        return None;
    }
    let st = known("nspan_speed");
    let s = step(&st.speed_kmh)?;
    let ours = st.speed_kmh.len() as f64;
    let (a, b) = (*st.speed_kmh.first()?, *st.speed_kmh.last()?);
    let finer = ((b - a) / FIG11_SPEED_STEP_KMH + 1e-9).floor() + 1.0;
    if s <= FIG11_SPEED_STEP_KMH {
        return None;
    }
    // The crossings of a sweep scale with the number of speeds (spans are branches of one
    // crossing), so the time scales with it too; counted in crossings, since the data sets run
    // at the same time and one's wall time is not its own.
    // (Of the whole data set: a resumed run computed only some of its cases.)
    let full = r.crossings as f64 * r.cases as f64 / r.computed as f64;
    let crossings = full * finer / ours;
    Some(format!(
        "- Fig. 11 uses speeds by {} km/h (the paper: {} km/h); by {} km/h `nspan_speed` would cross \
         {finer:.0} speeds instead of {ours:.0}, {crossings:.0} long crossings instead of {full:.0} \
         ({:.2} s for its {} cases here, beside the other data sets).",
        num(s),
        num(FIG11_SPEED_STEP_KMH),
        num(FIG11_SPEED_STEP_KMH),
        r.seconds,
        r.cases
    ))
}

/// The summary section, from the data and runs of this run.
pub(crate) fn summary(data: &Data, runs: &[(String, SweepReport)]) -> String {
    let items: Vec<String> = [
        fig5(data),
        fig8(data),
        table3(data),
        nspan(data),
        cost(runs),
    ]
    .into_iter()
    .flatten()
    .collect();
    if items.is_empty() {
        return String::new();
    }
    let mut md = String::from(
        "## Summary of agreement\n\nEvery number below is computed from the data of this run \
         (the paper's from its text, `vbi/src/reproduce/paper.rs`); why they differ is \
         discussed in `docs/reproduction-notes.md`, written by hand.\n\n",
    );
    for i in items {
        md.push_str(&i);
        md.push('\n');
    }
    md
}
