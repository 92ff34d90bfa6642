//! `vbi bench derive`: how long Kane's method takes, and how the cost grows with the number of
//! trailers. `vbi bench crossing`: the two crossing targets with both builds of the
//! step. Timings are medians (and minima) of repeated runs in this process, so compare rows of
//! one run; the divan benchmarks (`cargo bench -p vbi-solver`) are the reference.

use std::io::Write;
use std::time::{Duration, Instant};

use clap::Subcommand;

use super::CliError;
use super::args::whole_in;

/// Most repetitions of a timing: a median of 1,000 runs is as good as it gets, and more only
/// makes a typo (`--repeat 1000000`) run for hours.
pub(crate) const MAX_REPEAT: usize = 1000;

/// `--max-trailers`: the B-train (a tractor and its trailers) within the unit limit.
fn trailers(s: &str) -> Result<usize, String> {
    let max = kane_core::validate::MAX_UNITS - 1;
    whole_in(
        s,
        1,
        max,
        &format!(
            "a vehicle has at most {} units, the tractor one of them",
            max + 1
        ),
    )
}

/// `--repeat`, at most [`MAX_REPEAT`].
fn repeat(s: &str) -> Result<usize, String> {
    whole_in(s, 1, MAX_REPEAT, "more repetitions do not sharpen a median")
}

#[derive(Debug, Subcommand)]
pub(crate) enum BenchCommand {
    /// Derive + linearize the B-double and tractor + N-trailer B-trains (N = 1..=max).
    Derive {
        /// Largest number of trailers (the B-train must stay within the vehicle unit limit).
        #[arg(long, value_name = "N", default_value_t = 16, allow_negative_numbers = true, value_parser = trailers)]
        max_trailers: usize,
        /// Repetitions per vehicle (the median is reported), 1 to 1000.
        #[arg(long, value_name = "N", default_value_t = 5, allow_negative_numbers = true, value_parser = repeat)]
        repeat: usize,
    },
    /// Whole crossings at dt 1 ms: SA5 over one 28 m span at 80 km/h (target 2 ms) and the
    /// B-double over 15 spans at 100 km/h (target 20 ms), with the AVX2 and portable builds.
    Crossing {
        /// Repetitions per case (median and fastest are reported), 1 to 1000.
        #[arg(long, value_name = "N", default_value_t = 30, allow_negative_numbers = true, value_parser = repeat)]
        repeat: usize,
    },
}

/// Median and fastest wall time of `repeat` runs of `f`.
fn times(repeat: usize, mut f: impl FnMut()) -> (Duration, Duration) {
    let mut t: Vec<Duration> = (0..repeat.max(1))
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed()
        })
        .collect();
    t.sort();
    (t[t.len() / 2], t[0])
}

fn crossing(repeat: usize, out: &mut impl Write) -> Result<(), CliError> {
    use vbi_solver::crossing::integrate::{FastStepper, Newmark};
    use vbi_solver::crossing::response::{CrossingOptions, run};
    use vbi_solver::crossing::scenario::Scenario;
    let opts = CrossingOptions {
        dt: Some(1.0e-3),
        ..Default::default()
    };
    writeln!(
        out,
        "{:<34} {:>8} {:>8} {:>12} {:>12} {:>10} {:>8}",
        "case", "build", "steps", "median (ms)", "fastest (ms)", "per step", "target"
    )?;
    let mut wide = false;
    for (vehicle, spans, kmh, target_ms) in [("sa5", 1, 80.0, 2.0), ("b-double", 15, 100.0, 20.0)] {
        let s = Scenario {
            vehicle: vehicle.into(),
            spans,
            speed_kmh: kmh,
            ..Scenario::default()
        };
        let sys = s.system()?;
        wide = FastStepper::new(&sys, Newmark::default(), 1.0e-3)?.uses_avx2();
        for portable in [false, true] {
            let mut steps = 0;
            let mut failed = None;
            let (median, fastest) = times(repeat, || {
                let st = FastStepper::new(&sys, Newmark::default(), 1.0e-3);
                let r = st.and_then(|st| {
                    let mut st = if portable { st.portable() } else { st };
                    run(&sys, &mut st, &opts)
                });
                match r {
                    Ok(c) => steps = c.steps,
                    Err(e) => failed = Some(e),
                }
            });
            if let Some(e) = failed {
                return Err(e.into());
            }
            let ms = median.as_secs_f64() * 1e3;
            writeln!(
                out,
                "{:<34} {:>8} {:>8} {:>12.2} {:>12.2} {:>8.2} µs {:>5} {}",
                format!("{vehicle}, {spans} x 28 m, {kmh} km/h"),
                if portable || !wide {
                    "portable"
                } else {
                    "AVX2"
                },
                steps,
                ms,
                fastest.as_secs_f64() * 1e3,
                ms * 1e3 / steps.max(1) as f64,
                target_ms,
                if ms < target_ms { "met" } else { "missed" }
            )?;
        }
    }
    if !wide {
        writeln!(
            out,
            "\n(this CPU has no AVX2: both rows ran the portable build)"
        )?;
    }
    Ok(())
}

pub(crate) fn run(cmd: BenchCommand) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match cmd {
        BenchCommand::Crossing { repeat } => crossing(repeat, &mut out)?,
        BenchCommand::Derive {
            max_trailers,
            repeat,
        } => {
            writeln!(
                out,
                "{:<16} {:>5} {:>12} {:>10} {:>12}",
                "vehicle", "DOFs", "derive (ms)", "nodes", "tape flops"
            )?;
            let mut cases = vec![("b-double".to_string(), vehicles::lookup("b-double")?)];
            for n in 1..=max_trailers {
                cases.push((format!("b-train N={n}"), vehicles::btrain(n)));
            }
            // The parser bounds the trailers by the unit limit; the check says it before an
            // hour of derivations rather than after, should a B-train grow more units.
            if let Some((_, v)) = cases.last() {
                v.check().map_err(|e| {
                    CliError::Input(format!("option `--max-trailers` {max_trailers}: {e}"))
                })?;
            }
            let mut points = Vec::new();
            for (name, v) in &cases {
                let mut last = None;
                let (t, _) = times(repeat, || {
                    last = Some(kane_core::derive(v));
                });
                let d = last.expect("ran at least once")?;
                writeln!(
                    out,
                    "{:<16} {:>5} {:>12.3} {:>10} {:>12}",
                    name,
                    d.dofs.len(),
                    t.as_secs_f64() * 1e3,
                    d.arena.len(),
                    d.tape.flops()
                )?;
                if name.starts_with("b-train") {
                    points.push((d.dofs.len() as f64, t.as_secs_f64()));
                }
            }
            if points.len() >= 4 {
                // Least-squares slope of log(time) on log(DOFs) over the larger half.
                let tail = &points[points.len() / 2..];
                let (xs, ys): (Vec<f64>, Vec<f64>) =
                    tail.iter().map(|(n, t)| (n.ln(), t.ln())).unzip();
                let (mx, my) = (
                    xs.iter().sum::<f64>() / xs.len() as f64,
                    ys.iter().sum::<f64>() / ys.len() as f64,
                );
                let slope = xs
                    .iter()
                    .zip(&ys)
                    .map(|(x, y)| (x - mx) * (y - my))
                    .sum::<f64>()
                    / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
                writeln!(out, "\ncost grows as DOFs^{slope:.2} over the larger half")?;
            }
        }
    }
    Ok(())
}
