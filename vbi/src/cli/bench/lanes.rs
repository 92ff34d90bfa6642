//! `vbi bench lanes`: crossings one at a time (`cross`) against the same crossings stepped
//! together in SIMD lanes (`cross_lockstep`), on one thread, for the paper's grids and for
//! how the gain grows with modes, spans, tyres and the number of crossings sharing the lanes.
//! Every row also checks that both ways give the same numbers (`==` on every span and tyre
//! result): a row that differs is an error, not a timing.

use std::io::Write;
use std::time::Instant;

use vbi_solver::crossing::coupling::CoupledSystem;
use vbi_solver::crossing::integrate::LOCKSTEP_WIDTH;
use vbi_solver::crossing::response::{Crossing, CrossingOptions, cross, cross_lockstep};
use vbi_solver::crossing::scenario::Scenario;

use super::CliError;

/// One row: a named set of crossings.
struct Row {
    name: String,
    /// What the row varies, for the reader.
    axis: &'static str,
    scenarios: Vec<Scenario>,
}

fn scenario(vehicle: &str, spans: usize, kmh: f64, modes: usize, rough: bool) -> Scenario {
    Scenario {
        vehicle: vehicle.into(),
        spans,
        speed_kmh: kmh,
        modes,
        roughness: rough.then_some(vbi_solver::bridge::profile::IsoClass::B),
        ..Scenario::default()
    }
}

/// Speeds `from..=to` by `by` km/h.
fn speeds(from: f64, to: f64, by: f64) -> impl Iterator<Item = f64> {
    let n = ((to - from) / by).round() as usize;
    (0..=n).map(move |k| from + by * k as f64)
}

fn rows() -> Vec<Row> {
    let row = |name: String, axis, scenarios| Row {
        name,
        axis,
        scenarios,
    };
    let mut out = Vec::new();
    for (name, rough) in [
        (
            "Table 3: B-double, 15 x 28 m, 20-140 km/h by 8, smooth",
            false,
        ),
        ("Table 3: the same on a Class B road", true),
    ] {
        out.push(row(
            name.into(),
            "grid",
            speeds(20.0, 140.0, 8.0)
                .map(|v| scenario("b-double", 15, v, 10, rough))
                .collect(),
        ));
    }
    out.push(row(
        "Fig. 5 speeds: B-double, 1 x 28 m, 20-140 km/h by 4".into(),
        "grid",
        speeds(20.0, 140.0, 4.0)
            .map(|v| scenario("b-double", 1, v, 10, false))
            .collect(),
    ));
    for modes in [5, 10, 20] {
        out.push(row(
            format!("B-double, 3 x 28 m, 8 speeds 88-116 km/h, {modes} modes"),
            "modes",
            speeds(88.0, 116.0, 4.0)
                .map(|v| scenario("b-double", 3, v, modes, false))
                .collect(),
        ));
    }
    for spans in [1, 5, 15] {
        out.push(row(
            format!("B-double, {spans} x 28 m, 8 speeds 88-116 km/h"),
            "spans",
            speeds(88.0, 116.0, 4.0)
                .map(|v| scenario("b-double", spans, v, 10, false))
                .collect(),
        ));
    }
    for vehicle in ["sa5", "sa6", "b-double"] {
        out.push(row(
            format!("{vehicle}, 3 x 28 m, 8 speeds 88-116 km/h"),
            "tyres",
            speeds(88.0, 116.0, 4.0)
                .map(|v| scenario(vehicle, 3, v, 10, false))
                .collect(),
        ));
    }
    for width in 1..=LOCKSTEP_WIDTH {
        out.push(row(
            format!("B-double, 3 x 28 m, {width} crossing(s) 100-103 km/h"),
            "width",
            (0..width)
                .map(|k| scenario("b-double", 3, 100.0 + k as f64, 10, false))
                .collect(),
        ));
    }
    out
}

/// Whether two crossings are the same numbers.
fn same(a: &Crossing, b: &Crossing) -> bool {
    a.span_results == b.span_results && a.tyres == b.tyres && a.steps == b.steps
}

pub(super) fn run(repeat: usize, out: &mut impl Write) -> Result<(), CliError> {
    writeln!(
        out,
        "{:<58} {:>6} {:>3} {:>8} {:>10} {:>10} {:>8} {:>8} {:>8} {:>8} {:>6}",
        "crossings (one thread)",
        "axis",
        "n",
        "steps",
        "alone ms",
        "lanes ms",
        "alone/s",
        "lanes/s",
        "µs/step",
        "µs/step",
        "ratio"
    )?;
    for r in rows() {
        let systems: Vec<CoupledSystem> = r
            .scenarios
            .iter()
            .map(Scenario::system)
            .collect::<Result<_, _>>()?;
        let opts: Vec<CrossingOptions> = r.scenarios.iter().map(|s| s.options(false)).collect();
        let cases: Vec<(&CoupledSystem, &CrossingOptions)> = systems.iter().zip(&opts).collect();
        // Rounds alternate the two ways, so that a change in the machine's load moves both.
        let (mut alone, mut lanes) = (Vec::new(), Vec::new());
        let mut steps = 0;
        for _ in 0..repeat {
            let t = Instant::now();
            let one: Vec<Crossing> = cases
                .iter()
                .map(|(s, o)| cross(s, o))
                .collect::<Result<_, _>>()?;
            alone.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            let together: Vec<Crossing> = cross_lockstep(&cases)
                .into_iter()
                .collect::<Result<_, _>>()?;
            lanes.push(t.elapsed().as_secs_f64());
            if !one.iter().zip(&together).all(|(a, b)| same(a, b)) {
                return Err(CliError::Input(format!(
                    "`{}`: the crossings in lanes differ from the crossings run alone (a defect \
                     of the lanes: please report it)",
                    r.name
                )));
            }
            steps = one.iter().map(|c| c.steps).sum::<usize>();
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (a, l) = (median(&mut alone), median(&mut lanes));
        let n = cases.len() as f64;
        writeln!(
            out,
            "{:<58} {:>6} {:>3} {:>8} {:>10.1} {:>10.1} {:>8.1} {:>8.1} {:>8.3} {:>8.3} {:>5.2}x",
            r.name,
            r.axis,
            cases.len(),
            steps,
            a * 1e3,
            l * 1e3,
            n / a,
            n / l,
            a * 1e6 / steps as f64,
            l * 1e6 / steps as f64,
            a / l
        )?;
    }
    writeln!(
        out,
        "\nalone/s, lanes/s: crossings per second on this one thread; µs/step: per crossing's \
         step, alone then in lanes (recording, retirement and static peaks included); every \
         row's results are the same numbers both ways."
    )?;
    Ok(())
}
