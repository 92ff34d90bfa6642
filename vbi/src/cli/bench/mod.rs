//! `vbi bench derive`: how long Kane's method takes, and how the cost grows with the number of
//! trailers. `vbi bench crossing`: the two crossing targets with both builds of the
//! step. `vbi bench traffic`: four trucks against one. `vbi bench lanes`: crossings alone
//! against crossings in SIMD lanes ([`lanes`]). `vbi bench startup`: the whole `vbi run`
//! and `vbi vehicle list` processes against the crossing itself. `vbi bench stock`: a sample of
//! a bridge-stock study, and the wall time of the whole study on 1 to 512 cores ([`stock`]).
//! Timings are medians (and minima) of repeated runs, so compare rows of one
//! run; the divan benchmarks (`cargo bench -p vbi-solver`) are the reference.

use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Subcommand;

use super::CliError;
use super::args::{whole, whole_in};

mod lanes;
mod stock;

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

/// `--bridges` of a generated stock: its study within the cases of one sweep.
fn generated_bridges(s: &str) -> Result<usize, String> {
    whole_in(
        s,
        1,
        stock::MAX_GENERATED,
        "the study of a larger stock passes the million cases of one sweep",
    )
}

/// `--sample`, at most [`stock::MAX_SAMPLE`].
fn sample(s: &str) -> Result<usize, String> {
    whole_in(
        s,
        1,
        stock::MAX_SAMPLE,
        "a larger sample runs for hours and sharpens no timing on a shared machine",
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
    /// B-double over 15 spans at 100 km/h (target 20 ms), with the AVX2+FMA and portable builds.
    Crossing {
        /// Repetitions per case (median and fastest are reported), 1 to 1000.
        #[arg(long, value_name = "N", default_value_t = 30, allow_negative_numbers = true, value_parser = repeat)]
        repeat: usize,
    },
    /// Traffic against one truck at dt 1 ms: the B-double over 15 spans at 100 km/h alone,
    /// four in a platoon 10 m apart, and two each way meeting on the bridge.
    Traffic {
        /// Repetitions per case (median and fastest are reported), 1 to 1000.
        #[arg(long, value_name = "N", default_value_t = 10, allow_negative_numbers = true, value_parser = repeat)]
        repeat: usize,
    },
    /// Crossings one at a time against the same crossings stepped together in SIMD lanes, on
    /// one thread: Table 3's and Fig. 5's grids, and the gain by modes, spans, tyres and the
    /// number of crossings sharing the lanes (each row checks both give the same numbers).
    Lanes {
        /// Rounds per row, each running both ways (the median is reported), 1 to 1000.
        #[arg(long, value_name = "N", default_value_t = 3, allow_negative_numbers = true, value_parser = repeat)]
        repeat: usize,
    },
    /// Whole processes of this binary (`vbi run` of the default case, `vbi vehicle list`,
    /// `vbi --version`) against the default case's crossing and run in this process: what
    /// start-up, the step check and the single span add (targets: 2 ms over the crossing,
    /// `vehicle list` under 5 ms).
    Startup {
        /// Repetitions per case, taken in turn (median and fastest are reported), 1 to 1000.
        #[arg(long, value_name = "N", default_value_t = 30, allow_negative_numbers = true, value_parser = repeat)]
        repeat: usize,
    },
    /// A bridge stock (generated, or `--stock FILE.csv`) x 3 vehicles x 61 speeds: a random
    /// sample of its crossings, run as the sweep runs them, gives crossings and steps per
    /// second per core, the cost by number of spans, and the projected wall time of the whole
    /// study and of a 10,000-bridge stock on 1, 2, 64 and 512 cores.
    Stock {
        /// Bridges of the generated stock, 1 to 5464 (its study within one sweep's million
        /// cases).
        #[arg(long, value_name = "N", default_value_t = 1000, allow_negative_numbers = true, value_parser = generated_bridges)]
        bridges: usize,
        /// Seed of the generated stock and of the sample.
        #[arg(long, value_name = "N", default_value_t = 1, allow_negative_numbers = true, value_parser = whole::<u64>)]
        seed: u64,
        /// Crossings of the sample, drawn at random from the study's, 1 to 10000.
        #[arg(long, value_name = "N", default_value_t = 200, allow_negative_numbers = true, value_parser = sample)]
        sample: usize,
        /// Worker threads, 1 to 1024 (default: all cores).
        #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = super::reproduce::threads)]
        threads: Option<usize>,
        /// A stock file to sample instead of a generated stock (docs/studies.md, "A bridge
        /// stock").
        #[arg(long, value_name = "FILE.csv", conflicts_with = "bridges")]
        stock: Option<PathBuf>,
        /// Write the generated stock to this file and stop (nothing is timed).
        #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["stock", "sample", "threads"])]
        write_stock: Option<PathBuf>,
    },
}

/// Most a whole `vbi run` of the default case may take beyond its crossing (issue 14).
const STARTUP_OVER_CROSSING_MS: f64 = 2.0;
/// Most a whole `vbi vehicle list` may take (issue 14).
const VEHICLE_LIST_MS: f64 = 5.0;

/// `vbi bench startup`: each case once per round, `repeat` rounds, so that a change in the
/// machine's load moves every row alike.
fn startup(repeat: usize, out: &mut impl Write) -> Result<(), CliError> {
    use vbi_solver::crossing::integrate::{FastStepper, default_dt};
    use vbi_solver::crossing::response::run as drive;
    use vbi_solver::crossing::scenario::Scenario;
    let exe = std::env::current_exe()?;
    let process = |args: &[&str]| -> Result<Duration, CliError> {
        let s = Instant::now();
        let status = std::process::Command::new(&exe)
            .args(args)
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()?;
        let t = s.elapsed();
        if !status.success() {
            return Err(CliError::Input(format!(
                "`vbi {}` failed ({status})",
                args.join(" ")
            )));
        }
        Ok(t)
    };
    let scenario = Scenario::default();
    let sys = scenario.system()?;
    let dt = default_dt(&sys);
    let opts = scenario.options(false);
    let crossing = || -> Result<Duration, CliError> {
        let s = Instant::now();
        let mut st = FastStepper::new(&sys, opts.newmark, dt)?;
        drive(&sys, &mut st, &opts)?;
        Ok(s.elapsed())
    };
    let in_process = || -> Result<Duration, CliError> {
        let s = Instant::now();
        scenario.run(false)?;
        Ok(s.elapsed())
    };
    let mut t: [Vec<Duration>; 5] = Default::default();
    for _ in 0..repeat {
        t[0].push(crossing()?);
        t[1].push(in_process()?);
        t[2].push(process(&["run"])?);
        t[3].push(process(&["--version"])?);
        t[4].push(process(&["vehicle", "list"])?);
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let mut median = [0.0; 5];
    writeln!(
        out,
        "{:<58} {:>12} {:>12}",
        "case", "median (ms)", "fastest (ms)"
    )?;
    for (k, name) in [
        "crossing of the default case (B-double, 15 x 28 m, dt 1 ms)",
        "Scenario::run of it (step check, single span, VAF)",
        "vbi run (whole process)",
        "vbi --version (whole process: start, parser, exit)",
        "vbi vehicle list (whole process)",
    ]
    .iter()
    .enumerate()
    {
        t[k].sort();
        median[k] = ms(t[k][t[k].len() / 2]);
        writeln!(out, "{name:<58} {:>12.2} {:>12.2}", median[k], ms(t[k][0]))?;
    }
    let over = median[2] - median[0];
    let verdict = |met: bool| if met { "met" } else { "missed" };
    writeln!(
        out,
        "\nvbi run over its crossing: {over:.2} ms (target at most {STARTUP_OVER_CROSSING_MS} ms: {})",
        verdict(over <= STARTUP_OVER_CROSSING_MS)
    )?;
    writeln!(
        out,
        "vbi vehicle list: {:.2} ms (target at most {VEHICLE_LIST_MS} ms: {})",
        median[4],
        verdict(median[4] <= VEHICLE_LIST_MS)
    )?;
    Ok(())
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
                    "AVX2+FMA"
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
            "\n(this CPU lacks AVX2 or FMA: both rows ran the portable build)"
        )?;
    }
    Ok(())
}

/// `vbi bench traffic`: whole crossings (recovery and static peaks included) of one B-double
/// and of four over the paper's 15 spans, each case's time per step against one truck's.
fn traffic(repeat: usize, out: &mut impl Write) -> Result<(), CliError> {
    use vbi_solver::crossing::response::{CrossingOptions, cross};
    use vbi_solver::crossing::scenario::{Platoon, Scenario, TrafficVehicle};
    use vbi_solver::crossing::traffic::Direction;
    let opts = CrossingOptions {
        dt: Some(1.0e-3),
        ..Default::default()
    };
    let base = Scenario::default();
    let way = |start_m, direction| TrafficVehicle {
        vehicle: "b-double".into(),
        start_m,
        speed_kmh: 100.0,
        accel_ms2: 0.0,
        direction,
        static_loads: None,
    };
    // Two from each end, 40 m apart: they meet over spans 7-8.
    let length: f64 = base.lengths().iter().sum();
    let meeting = vec![
        way(0.0, Direction::Forward),
        way(-40.0, Direction::Forward),
        way(length, Direction::Backward),
        way(length + 40.0, Direction::Backward),
    ];
    let cases = [
        ("1 B-double", base.clone()),
        (
            "4 B-doubles, platoon 10 m apart",
            Scenario {
                platoon: Some(Platoon {
                    vehicles: 4,
                    gap_m: 10.0,
                }),
                ..base.clone()
            },
        ),
        (
            "4 B-doubles, 2 each way",
            Scenario {
                traffic: Some(meeting),
                ..base.clone()
            },
        ),
    ];
    writeln!(
        out,
        "{:<34} {:>6} {:>8} {:>12} {:>12} {:>10} {:>10}",
        "case (15 x 28 m, 100 km/h)",
        "tyres",
        "steps",
        "median (ms)",
        "fastest (ms)",
        "per step",
        "vs 1 truck"
    )?;
    let mut one = None;
    for (name, s) in cases {
        let sys = s.system()?;
        let mut steps = 0;
        let mut failed = None;
        let (median, fastest) = times(repeat, || match cross(&sys, &opts) {
            Ok(c) => steps = c.steps,
            Err(e) => failed = Some(e),
        });
        if let Some(e) = failed {
            return Err(e.into());
        }
        let per_step = median.as_secs_f64() * 1e6 / steps.max(1) as f64;
        let base = *one.get_or_insert(per_step);
        writeln!(
            out,
            "{name:<34} {:>6} {steps:>8} {:>12.2} {:>12.2} {:>7.2} µs {:>9.2}x",
            sys.tyres(),
            median.as_secs_f64() * 1e3,
            fastest.as_secs_f64() * 1e3,
            per_step,
            per_step / base
        )?;
    }
    Ok(())
}

pub(crate) fn run(cmd: BenchCommand) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match cmd {
        BenchCommand::Crossing { repeat } => crossing(repeat, &mut out)?,
        BenchCommand::Traffic { repeat } => traffic(repeat, &mut out)?,
        BenchCommand::Lanes { repeat } => lanes::run(repeat, &mut out)?,
        BenchCommand::Startup { repeat } => startup(repeat, &mut out)?,
        BenchCommand::Stock {
            bridges,
            seed,
            sample,
            threads,
            stock,
            write_stock,
        } => stock::run(
            stock::StockBench {
                bridges,
                seed,
                sample,
                threads,
                stock,
                write_stock,
            },
            &mut out,
        )?,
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
