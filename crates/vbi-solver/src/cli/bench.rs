//! `vbi bench derive`: how long Kane's method takes, and how the cost grows with the number of
//! trailers. Timings are medians of repeated runs in this process, so compare rows of one run.

use std::io::Write;
use std::time::{Duration, Instant};

use clap::Subcommand;

use super::CliError;

#[derive(Debug, Subcommand)]
pub(crate) enum BenchCommand {
    /// Derive + linearize the B-double and tractor + N-trailer B-trains (N = 1..=max).
    Derive {
        /// Largest number of trailers.
        #[arg(long, default_value_t = 16)]
        max_trailers: usize,
        /// Repetitions per vehicle (the median is reported).
        #[arg(long, default_value_t = 5)]
        repeat: usize,
    },
}

/// Median wall time of `repeat` runs of `f`.
fn median_time(repeat: usize, mut f: impl FnMut()) -> Duration {
    let mut times: Vec<Duration> = (0..repeat.max(1))
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .collect();
    times.sort();
    times[times.len() / 2]
}

pub(crate) fn run(cmd: BenchCommand) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match cmd {
        BenchCommand::Derive {
            max_trailers,
            repeat,
        } => {
            writeln!(
                out,
                "{:<16} {:>5} {:>12} {:>10} {:>12}",
                "vehicle", "DOFs", "derive (ms)", "nodes", "tape flops"
            )?;
            let mut cases = vec![(
                "b-double".to_string(),
                vehicles::lookup("b-double").map_err(|e| CliError::Input(e.to_string()))?,
            )];
            for n in 1..=max_trailers {
                cases.push((format!("b-train N={n}"), vehicles::btrain(n)));
            }
            let mut points = Vec::new();
            for (name, v) in &cases {
                let mut last = None;
                let t = median_time(repeat, || {
                    last = Some(kane_core::derive(v));
                });
                let d = last
                    .expect("ran at least once")
                    .map_err(|e| CliError::Input(e.to_string()))?;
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
