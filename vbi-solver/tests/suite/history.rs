//! Time histories streamed as they are computed equal, byte for byte, the CSV of the
//! in-memory history written by the writer this crate had before streaming.

use vbi_solver::crossing::history::{History, HistoryCsv};
use vbi_solver::crossing::scenario::Scenario;

/// The CSV writer of `History` before streaming, verbatim: the reference.
fn reference_csv(h: &History, w: &mut impl std::io::Write) -> std::io::Result<()> {
    let mut head = vec!["t_s".to_string()];
    for k in 0..h.moment.len() {
        head.push(format!("M{}_nm", k + 1));
        head.push(format!("y{}_m", k + 1));
        head.push(format!("a{}_ms2", k + 1));
    }
    for (i, n) in h.tyre_names.iter().enumerate() {
        head.push(format!("F{}_{}_n", i + 1, n));
    }
    head.extend(h.vehicle_names.iter().cloned());
    writeln!(w, "{}", head.join(","))?;
    for n in 0..h.time.len() {
        let mut row = vec![format!("{}", h.time[n])];
        for k in 0..h.moment.len() {
            row.push(format!("{:e}", h.moment[k][n]));
            row.push(format!("{:e}", h.deflection[k][n]));
            row.push(format!("{:e}", h.acceleration[k][n]));
        }
        for f in &h.tyre_force {
            row.push(format!("{:e}", f[n]));
        }
        for q in &h.vehicle {
            row.push(format!("{:e}", q[n]));
        }
        writeln!(w, "{}", row.join(","))?;
    }
    Ok(())
}

#[test]
fn streamed_history_equals_the_in_memory_csv_byte_for_byte() {
    let s = Scenario {
        vehicle: "sa5".into(),
        spans: 3,
        hog_mm: Some(30.0),
        ..Scenario::default()
    };
    let run = s.run(true).unwrap();
    assert_eq!(run.step_check.halvings, 0, "one recorded run");
    let h = run.crossing.history.as_ref().unwrap();
    assert_eq!(h.time.len(), run.crossing.steps + 1);
    let mut want = Vec::new();
    reference_csv(h, &mut want).unwrap();
    let mut csv = HistoryCsv::new(Vec::new());
    let streamed = s.run_observed(&mut csv).unwrap();
    let got = csv.into_inner();
    assert_eq!(streamed.crossing.max_daf(), run.crossing.max_daf());
    assert!(got == want, "streamed CSV differs");
    let mut again = Vec::new();
    h.write_csv(&mut again).unwrap();
    assert!(again == want, "History::write_csv differs");
}

/// The column `name` of the sections' (and twist's) columns of `h`.
fn extra<'h>(h: &'h History, name: &str) -> &'h [f64] {
    let i = h
        .section_names
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", h.section_names));
    &h.sections[i]
}

/// The twist of a span that twists and its edge girders' moments are history columns, after
/// the sections', and their extremes are the run's: the largest |twist| of each span and the
/// largest moment of each edge girder, bit for bit (both are the same evaluation of the same
/// state, one kept as a peak, one as a column). The streamed CSV carries the same columns.
#[test]
fn the_history_carries_the_twist_and_the_edge_girders_with_the_runs_extremes() {
    use vbi_solver::bridge::deck::DeckGirders;
    let s = Scenario {
        vehicle: "sa5-3d".into(),
        spans: 2,
        span_length_m: 16.0,
        modes: 4,
        lane_offset_m: 1.5,
        torsional_rigidity_nm2: Some(2.0e9),
        polar_inertia_kg_m: Some(1.5e5),
        deck_girders: Some(DeckGirders {
            count: 4,
            spacing_m: 2.5,
        }),
        sections_m: Some(vec![8.0]),
        ..Scenario::default()
    };
    let run = s.run(true).unwrap();
    let h = run.crossing.history.as_ref().unwrap();
    assert_eq!(
        h.section_names,
        [
            "M_x8_nm",
            "V_x8_n",
            "y_x8_m",
            "a_x8_ms2",
            "R1_n",
            "R2_n",
            "R3_n",
            "theta1_rad",
            "theta2_rad",
            "Mleft1_nm",
            "Mright1_nm",
            "Mleft2_nm",
            "Mright2_nm"
        ]
    );
    let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let max_abs = |v: &[f64]| v.iter().map(|x| x.abs()).fold(0.0, f64::max);
    assert_eq!(run.crossing.torsion.len(), 2);
    for t in &run.crossing.torsion {
        let k = t.index;
        let twist = t.max_abs_twist_rad.unwrap();
        assert!(twist > 0.0, "span {k} twists");
        assert_eq!(
            max_abs(extra(h, &format!("theta{k}_rad"))),
            twist,
            "span {k}"
        );
        let (l, r) = (
            t.left_edge.as_ref().unwrap(),
            t.right_edge.as_ref().unwrap(),
        );
        assert_eq!(
            max(extra(h, &format!("Mleft{k}_nm"))),
            l.max_total_moment_nm
        );
        assert_eq!(
            max(extra(h, &format!("Mright{k}_nm"))),
            r.max_total_moment_nm
        );
    }
    // The vehicle 1.5 m left of the centre line loads the left edge girder more.
    let t = &run.crossing.torsion[0];
    assert!(
        t.left_edge.as_ref().unwrap().max_total_moment_nm
            > t.right_edge.as_ref().unwrap().max_total_moment_nm
    );
    let mut csv = HistoryCsv::new(Vec::new());
    s.run_observed(&mut csv).unwrap();
    let text = String::from_utf8(csv.into_inner()).unwrap();
    let head = text.lines().next().unwrap();
    assert!(
        head.ends_with(",theta1_rad,theta2_rad,Mleft1_nm,Mright1_nm,Mleft2_nm,Mright2_nm"),
        "{head}"
    );
    let mut again = Vec::new();
    h.write_csv(&mut again).unwrap();
    assert_eq!(String::from_utf8(again).unwrap(), text);
}

/// A deck that does not twist, without girders, adds no columns.
#[test]
fn a_deck_without_torsion_adds_no_twist_columns() {
    let s = Scenario {
        vehicle: "sa5".into(),
        spans: 1,
        span_length_m: 16.0,
        modes: 4,
        ..Scenario::default()
    };
    let run = s.run(true).unwrap();
    assert!(
        run.crossing
            .history
            .as_ref()
            .unwrap()
            .section_names
            .is_empty()
    );
}
