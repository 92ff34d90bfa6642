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
