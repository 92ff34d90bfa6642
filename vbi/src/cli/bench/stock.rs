//! `vbi bench stock`: what a bridge-stock study costs. The study is a stock (generated, or a
//! file) crossed with the paper's three vehicles and 61 speeds; a random sample of its
//! crossings runs as the sweep runs them (each case one direct crossing: one hog, one road),
//! timed one by one on a thread pool. From the sample: crossings and steps per second per core,
//! the cost by number of spans and by continuity, and the wall time of the whole study, and of
//! a 10,000-bridge stock, on 1 to 512 cores. The projection is linear in the number of
//! crossings: the crossings of a study are independent, so shards on N cores take 1/N of the
//! time of one core.
//!
//! Each crossing's coupled system is built twice, in the same run: first with its girder's
//! model built afresh (what every crossing paid before the sweep kept them), then with the
//! model kept from that build ([`vbi_solver::bridge::girder_cache`]), as every crossing of a
//! bridge but its first finds it in a sweep. The two give both projections, with the model
//! counted once per bridge in the second. A continuous girder's static peaks are timed apart
//! too (computed before the crossing, which then finds them kept with the girder's lines): a
//! sweep computes them once per bridge and vehicle, for all its speeds.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use rayon::prelude::*;
use vbi_solver::bridge::girder_cache;
use vbi_solver::crossing::response::{StaticMethod, cross, span_statics};
use vbi_solver::crossing::scenario::{BridgeModel, Scenario};
use vbi_solver::study::stock::generate::{Draws, SPAN_LENGTH_M, SPANS, generate};
use vbi_solver::study::stock::{read_stock, stock_csv};
use vbi_solver::study::{MAX_CASES, Study};

use super::CliError;

/// The vehicles of the study: the paper's three.
pub(crate) const VEHICLES: [&str; 3] = ["b-double", "sa6", "sa5"];
/// The speeds of the study: 61 from 20 km/h by 2 km/h, the paper's range 20 to 140 km/h.
const SPEEDS: usize = 61;
/// Most bridges of a generated stock: its study must stay within the cases of one sweep.
pub(crate) const MAX_GENERATED: usize = MAX_CASES / (VEHICLES.len() * SPEEDS);
/// Most crossings of a sample: 10,000 is some minutes of one core; more adds no precision a
/// shared machine's timings have.
pub(crate) const MAX_SAMPLE: usize = 10_000;
/// The size of "a real stock" in the projection.
const REAL_STOCK: usize = 10_000;
/// The core counts of the projection.
const CORES: [usize; 4] = [1, 2, 64, 512];

/// What `vbi bench stock` was asked for.
pub(crate) struct StockBench {
    pub bridges: usize,
    pub seed: u64,
    pub sample: usize,
    pub threads: Option<usize>,
    pub stock: Option<PathBuf>,
    pub write_stock: Option<PathBuf>,
}

/// One timed crossing of the sample: the CPU time of its thread where the system has that
/// clock (what other tenants of a shared machine take does not count), else wall time.
struct Timed {
    spans: usize,
    continuous: bool,
    /// The coupled system with the girder's model built afresh.
    setup_s: f64,
    /// The same with the model kept from that build.
    kept_setup_s: f64,
    /// A continuous girder's static peaks by its exact lines, which a sweep keeps (zero
    /// otherwise: the crossing computes its own, simple spans by closed forms).
    statics_s: f64,
    /// The crossing (a continuous girder's with its static peaks kept).
    integrate_s: f64,
    /// Wall time on its thread.
    wall_s: f64,
    steps: usize,
}

impl Timed {
    /// The crossing with its girder's model built afresh.
    fn seconds(&self) -> f64 {
        self.setup_s + self.statics_s + self.integrate_s
    }

    /// The crossing with its girder's model kept, the model's build shared by the
    /// `per_bridge` crossings of its bridge and its static peaks by those of its vehicle.
    fn kept_seconds(&self, per_bridge: f64) -> f64 {
        let per_vehicle = per_bridge / VEHICLES.len() as f64;
        self.kept_setup_s
            + self.integrate_s
            + (self.setup_s - self.kept_setup_s) / per_bridge
            + self.statics_s / per_vehicle
    }
}

/// CPU time of the calling thread, s (`CLOCK_THREAD_CPUTIME_ID`).
#[cfg(unix)]
fn thread_cpu_seconds() -> Option<f64> {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    Some(t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9)
}

/// No thread CPU clock here: the sample is timed by wall time.
#[cfg(not(unix))]
fn thread_cpu_seconds() -> Option<f64> {
    None
}

fn speeds() -> Vec<f64> {
    (0..SPEEDS).map(|k| 20.0 + 2.0 * k as f64).collect()
}

/// A wall time to read: seconds, minutes, hours or days.
fn duration(s: f64) -> String {
    if s < 1.0 {
        format!("{:.0} ms", s * 1e3)
    } else if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else if s < 2.0 * 86400.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} d", s / 86400.0)
    }
}

/// The generated stock's text, with a comment that says how to make it again.
fn generated_csv(bridges: usize, seed: u64) -> Result<String, CliError> {
    let (lo, hi) = SPAN_LENGTH_M;
    let comment = format!(
        "{bridges} generated bridges (vbi bench stock --bridges {bridges} --seed {seed}): \
         {} to {} spans of {lo} to {hi} m",
        SPANS.start(),
        SPANS.end()
    );
    stock_csv(&comment, &generate(bridges, seed)).map_err(|e| CliError::Input(e.to_string()))
}

pub(crate) fn run(b: StockBench, out: &mut impl Write) -> Result<(), CliError> {
    if let Some(path) = &b.write_stock {
        let text = generated_csv(b.bridges, b.seed)?;
        vbi_solver::files::write_atomic(path, text.as_bytes())?;
        note!(
            "{}: {} generated bridges (seed {})",
            path.display(),
            b.bridges,
            b.seed
        );
        return Ok(());
    }
    let scratch;
    let (path, label): (PathBuf, String) = match &b.stock {
        Some(p) => (p.clone(), format!("stock `{}`", p.display())),
        None => {
            scratch = tempfile::tempdir().map_err(|source| CliError::Write {
                path: std::env::temp_dir().display().to_string(),
                source,
            })?;
            let p = scratch.path().join("stock.csv");
            vbi_solver::files::write_atomic(&p, generated_csv(b.bridges, b.seed)?.as_bytes())?;
            (
                p,
                format!("{} generated bridges (seed {})", b.bridges, b.seed),
            )
        }
    };
    let bridges = read_stock(&path).map_err(vbi_solver::study::StudyError::from)?;
    let speeds = speeds();
    let study = Study {
        name: "stock benchmark".into(),
        base: Scenario::default(),
        bridges: Some(path.clone()),
        vehicle: VEHICLES.iter().map(|v| v.to_string()).collect(),
        speed_kmh: speeds.clone(),
        ..Study::default()
    };
    let t = Instant::now();
    let cases = study.cases()?;
    let grid_s = t.elapsed().as_secs_f64();
    let continuous = bridges
        .iter()
        .filter(|x| x.bridge == BridgeModel::Continuous)
        .count();
    let spans: Vec<usize> = bridges.iter().map(|x| x.span_lengths_m.len()).collect();
    writeln!(
        out,
        "bridge stock: {label}: {} bridges of {} to {} spans, {continuous} continuous",
        bridges.len(),
        spans.iter().min().unwrap_or(&0),
        spans.iter().max().unwrap_or(&0),
    )?;
    writeln!(
        out,
        "study: {} bridges x {} vehicles ({}) x {} speeds ({} to {} km/h) = {} crossings; \
         its grid built in {grid_s:.2} s (once per shard)",
        bridges.len(),
        VEHICLES.len(),
        VEHICLES.join(", "),
        speeds.len(),
        speeds[0],
        speeds[speeds.len() - 1],
        cases.len()
    )?;
    // The vehicles, once each with their own static loads, as the sweep resolves them
    // (`study::sweep::resolve_vehicle`).
    let mut vehicles = Vec::new();
    for name in VEHICLES {
        vehicles.push((name, vbi_solver::vehicle::resolve(name, None)?));
    }
    let picked = Draws::new(!b.seed).sample(cases.len(), b.sample);
    let pool = {
        let mut p = rayon::ThreadPoolBuilder::new();
        if let Some(t) = b.threads {
            p = p.num_threads(t);
        }
        p.build()
            .map_err(|e| std::io::Error::other(e.to_string()))?
    };
    let threads = pool.current_num_threads();
    let t = Instant::now();
    let timed: Vec<Timed> = pool.install(|| {
        picked
            .par_iter()
            .map(|&i| -> Result<Timed, CliError> {
                let mut s = cases[i].scenario.clone();
                let (_, (v, loads)) = vehicles
                    .iter()
                    .find(|(n, _)| *n == s.vehicle)
                    .expect("a vehicle of the study");
                s.static_loads = Some(*loads);
                // The two halves of the sweep's direct crossing (`study::batch::direct`):
                // the coupled system (bridge modes, road, vehicle), then the integration;
                // the system first with the girder's model built afresh, then kept.
                let w0 = Instant::now();
                let c0 = thread_cpu_seconds();
                girder_cache::clear_thread();
                let afresh = s.clone().system_with(v.clone())?;
                let (w1, c1) = (w0.elapsed().as_secs_f64(), thread_cpu_seconds());
                let sys = s.clone().system_with(v.clone())?;
                let (w2, c2) = (w0.elapsed().as_secs_f64(), thread_cpu_seconds());
                drop(afresh);
                let continuous = s.bridge == BridgeModel::Continuous;
                // Where the crossing will find them kept (a girder's exact lines).
                if continuous && s.static_method == StaticMethod::Exact {
                    span_statics(&sys, s.static_method);
                }
                let (w3, c3) = (w0.elapsed().as_secs_f64(), thread_cpu_seconds());
                let c = cross(&sys, &s.options(false))?;
                let (w4, c4) = (w0.elapsed().as_secs_f64(), thread_cpu_seconds());
                let (setup_s, kept_setup_s, statics_s, integrate_s) = match (c0, c1, c2, c3, c4) {
                    (Some(a), Some(b), Some(c), Some(d), Some(e)) => (b - a, c - b, d - c, e - d),
                    _ => (w1, w2 - w1, w3 - w2, w4 - w3),
                };
                Ok(Timed {
                    spans: s.lengths().len(),
                    continuous,
                    setup_s,
                    kept_setup_s,
                    statics_s,
                    integrate_s,
                    wall_s: w4,
                    steps: c.steps,
                })
            })
            .collect::<Result<_, _>>()
    })?;
    let sample = Sample {
        timed,
        threads,
        wall_s: t.elapsed().as_secs_f64(),
        cpu_clock: thread_cpu_seconds().is_some(),
    };
    sample.report(cases.len(), bridges.len(), out)
}

/// The timed sample.
struct Sample {
    timed: Vec<Timed>,
    threads: usize,
    wall_s: f64,
    /// Whether the crossings are timed by their threads' CPU clock.
    cpu_clock: bool,
}

/// Means over a group of timed crossings: `(steps, ms, setup ms, µs per step)`.
fn means(v: &[&Timed]) -> (f64, f64, f64, f64) {
    let k = v.len().max(1) as f64;
    let steps: f64 = v.iter().map(|t| t.steps as f64).sum();
    let secs: f64 = v.iter().map(|t| t.seconds()).sum();
    (
        steps / k,
        secs / k * 1e3,
        v.iter().map(|t| t.setup_s).sum::<f64>() / k * 1e3,
        secs * 1e6 / steps.max(1.0),
    )
}

/// Least-squares slope and intercept of `ln y` on `ln x`: `y = c x^p` as `(c, p)`, `None`
/// with fewer than two distinct `x`.
fn power_law(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    if points.iter().all(|p| p.0 == points[0].0) {
        return None;
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    let n = logs.len() as f64;
    let mx = logs.iter().map(|p| p.0).sum::<f64>() / n;
    let my = logs.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let p = logs.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum::<f64>() / sxx;
    Some(((my - p * mx).exp(), p))
}

impl Sample {
    fn report(
        &self,
        crossings: usize,
        bridges: usize,
        out: &mut impl Write,
    ) -> Result<(), CliError> {
        let timed = &self.timed;
        let n = timed.len() as f64;
        let busy: f64 = timed.iter().map(Timed::seconds).sum();
        let steps: usize = timed.iter().map(|t| t.steps).sum();
        let mean = busy / n;
        let sd = (timed
            .iter()
            .map(|t| (t.seconds() - mean).powi(2))
            .sum::<f64>()
            / (n - 1.0).max(1.0))
        .sqrt();
        let mut sorted: Vec<f64> = timed.iter().map(Timed::seconds).collect();
        sorted.sort_by(f64::total_cmp);
        let setup: f64 = timed.iter().map(|t| t.setup_s).sum::<f64>() / n;
        let kept_setup: f64 = timed.iter().map(|t| t.kept_setup_s).sum::<f64>() / n;
        let statics: f64 = timed.iter().map(|t| t.statics_s).sum::<f64>() / n;
        // Each bridge is crossed by the same grid of vehicles and speeds.
        let per_bridge = crossings as f64 / bridges as f64;
        let kept_busy: f64 = timed.iter().map(|t| t.kept_seconds(per_bridge)).sum();
        let kept_mean = kept_busy / n;
        let plural = if self.threads == 1 { "" } else { "s" };
        writeln!(
            out,
            "sample: {} crossings drawn at random, {} thread{plural}, {:.2} s wall\n",
            timed.len(),
            self.threads,
            self.wall_s,
        )?;
        let clock = if self.cpu_clock { "CPU" } else { "wall" };
        writeln!(
            out,
            "per core (each crossing's {clock} time on its thread):\n  \
             crossings per second per core  {:>10.2}\n  \
             steps per second per core      {:>10.3e}\n  \
             time per crossing              {:>10.2} ms mean (standard error {:.1} %), {:.2} ms median\n    \
             coupled system (modes, road) {:>10.2} ms\n    \
               of which the girder models {:>10.2} ms\n    \
             girders' static peaks        {:>10.2} ms\n    \
             integration                  {:>10.2} ms",
            n / busy,
            steps as f64 / busy,
            mean * 1e3,
            100.0 * sd / n.sqrt() / mean,
            sorted[sorted.len() / 2] * 1e3,
            setup * 1e3,
            (setup - kept_setup) * 1e3,
            statics * 1e3,
            (mean - setup - statics) * 1e3
        )?;
        writeln!(
            out,
            "with each girder's model kept for the {per_bridge:.0} crossings of its bridge and its \
             static peaks for the {:.0} of each vehicle (computed once, as a sweep does):\n  \
             crossings per second per core  {:>10.2}\n  \
             time per crossing              {:>10.2} ms mean ({:.2} x the crossing building its own)",
            per_bridge / VEHICLES.len() as f64,
            n / kept_busy,
            kept_mean * 1e3,
            kept_mean / mean,
        )?;
        if self.cpu_clock {
            // Wall time beyond CPU time on a thread is time the core ran something else.
            let wall: f64 = timed.iter().map(|t| t.wall_s).sum();
            let cpu: f64 = busy + timed.iter().map(|t| t.kept_setup_s).sum::<f64>();
            writeln!(
                out,
                "  the crossings' wall time on their threads: {:.2} x their CPU time (above 1: the \
                 cores were shared)",
                wall / cpu
            )?;
        }
        writeln!(
            out,
            "the whole pool: {:.2} crossings per second (wall, {} thread{plural}, each system built \
             twice)\n",
            n / self.wall_s,
            self.threads,
        )?;
        writeln!(
            out,
            "cost by number of spans (sample, {clock} time on its thread):"
        )?;
        writeln!(
            out,
            "{:>5} | {:>6} {:>8} {:>9} {:>8} | {:>10} {:>8} {:>9} {:>9} {:>9} {:>8}",
            "spans",
            "simple",
            "steps",
            "ms",
            "µs/step",
            "continuous",
            "steps",
            "ms",
            "setup ms",
            "kept ms",
            "µs/step"
        )?;
        let max_spans = timed.iter().map(|t| t.spans).max().unwrap_or(0);
        for s in 1..=max_spans {
            let of = |continuous: bool| -> Vec<&Timed> {
                timed
                    .iter()
                    .filter(|t| t.spans == s && t.continuous == continuous)
                    .collect()
            };
            let (simple, cont) = (of(false), of(true));
            if simple.is_empty() && cont.is_empty() {
                continue;
            }
            let left = if simple.is_empty() {
                format!("{:>6} {:>8} {:>9} {:>8}", 0, "", "", "")
            } else {
                let (st, ms, _, us) = means(&simple);
                format!("{:>6} {st:>8.0} {ms:>9.2} {us:>8.3}", simple.len())
            };
            let right = if cont.is_empty() {
                format!("{:>10}", 0)
            } else {
                let (st, ms, setup, us) = means(&cont);
                let kept =
                    cont.iter().map(|t| t.kept_setup_s).sum::<f64>() * 1e3 / cont.len() as f64;
                format!(
                    "{:>10} {st:>8.0} {ms:>9.2} {setup:>9.2} {kept:>9.2} {us:>8.3}",
                    cont.len()
                )
            };
            writeln!(out, "{s:>5} | {left} | {right}")?;
        }
        for (name, continuous) in [("simple spans", false), ("continuous girders", true)] {
            let points: Vec<(f64, f64)> = timed
                .iter()
                .filter(|t| t.continuous == continuous)
                .map(|t| (t.spans as f64, t.seconds() * 1e3))
                .collect();
            if points.is_empty() {
                continue;
            }
            let of: Vec<&Timed> = timed
                .iter()
                .filter(|t| t.continuous == continuous)
                .collect();
            let time: f64 = of.iter().map(|t| t.seconds()).sum();
            let setup: f64 = of.iter().map(|t| t.setup_s).sum();
            writeln!(
                out,
                "{name}: {:.0} % of the crossings, {:.0} % of the time ({:.0} % in their coupled \
                 systems)",
                100.0 * of.len() as f64 / n,
                100.0 * time / busy,
                100.0 * setup / busy
            )?;
            if let Some((c, p)) = power_law(&points) {
                writeln!(
                    out,
                    "  time per crossing about {c:.2} ms x spans^{p:.2} (log-log least squares)"
                )?;
            }
        }
        writeln!(
            out,
            "\nprojected wall time (a core's time per crossing above times the crossings, over the \
             cores: linear in\nthe crossings, which are independent, so shards on N cores take \
             1/N of one core's time):"
        )?;
        write!(out, "{:<64} {:>10}", "study", "crossings")?;
        for c in CORES {
            write!(
                out,
                " {:>10}",
                format!("{c} core{}", if c == 1 { "" } else { "s" })
            )?;
        }
        writeln!(out)?;
        for (name, count) in [
            (format!("this stock ({bridges} bridges)"), crossings as f64),
            (
                format!("{REAL_STOCK} bridges of the same mix"),
                per_bridge * REAL_STOCK as f64,
            ),
        ] {
            for (how, time) in [
                ("each crossing builds its model", mean),
                ("models and static peaks kept", kept_mean),
            ] {
                write!(out, "{:<64} {count:>10.0}", format!("{name}, {how}"))?;
                for c in CORES {
                    write!(out, " {:>10}", duration(count * time / c as f64))?;
                }
                writeln!(out)?;
            }
        }
        if per_bridge * REAL_STOCK as f64 > MAX_CASES as f64 {
            writeln!(
                out,
                "(one study holds at most {MAX_CASES} cases: {REAL_STOCK} bridges run as several \
                 stock files, each sharded)"
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exact power law is found exactly; one span count fits nothing.
    #[test]
    fn power_law_fits_a_power_law() {
        let points: Vec<(f64, f64)> = (1..=15)
            .map(|s| (s as f64, 2.5 * (s as f64).powf(2.2)))
            .collect();
        let (c, p) = power_law(&points).unwrap();
        assert!(
            (c - 2.5).abs() < 1e-12 && (p - 2.2).abs() < 1e-12,
            "{c} {p}"
        );
        assert_eq!(power_law(&[(4.0, 1.0), (4.0, 3.0)]), None);
    }

    #[test]
    fn durations_read_in_their_unit() {
        assert_eq!(duration(0.0123), "12 ms");
        assert_eq!(duration(32.3), "32.3 s");
        assert_eq!(duration(258.0), "4.3 min");
        assert_eq!(duration(16_560.0), "4.6 h");
        assert_eq!(duration(3.0 * 86400.0), "3.0 d");
    }

    /// The study's axes: 61 speeds, 20 to 140 km/h by 2.
    #[test]
    fn the_study_has_the_papers_speed_range() {
        let v = speeds();
        assert_eq!((v.len(), v[0], v[60]), (61, 20.0, 140.0));
        assert_eq!(MAX_GENERATED, 5464);
    }
}
